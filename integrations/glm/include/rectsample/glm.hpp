// rectsample/glm.hpp - use GLM vectors with rectsample: vec3_adapter for glm::vec<3, T, Q>.
//
//   #include <rectsample/glm.hpp>
//   glm::vec3 p = ...;
//   rectsample::area_sampler<float> s(light, rectsample::to_vec3(p));
//   glm::vec3 wi = rectsample::from_vec3<glm::vec3>(s.sample(u).wi);
#pragma once

#include <rectsample/vec.hpp>

#include <glm/vec3.hpp>

namespace rectsample {

template <class T, glm::qualifier Q>
struct vec3_adapter<glm::vec<3, T, Q>> {
    using scalar = T;
    static vec3<T> to(const glm::vec<3, T, Q>& v) { return {v.x, v.y, v.z}; }
    static glm::vec<3, T, Q> from(const vec3<T>& v) { return glm::vec<3, T, Q>(v.x, v.y, v.z); }
};

}  // namespace rectsample
