// GLM vectors in and out of rectsample.
#include <catch2/catch.hpp>

#include <rectsample/area.hpp>
#include <rectsample/glm.hpp>

#include <glm/geometric.hpp>

using namespace rectsample;

TEST_CASE("GLM vectors adapt both ways", "[glm]") {
    const glm::vec3 corner(-0.5f, -0.5f, 1.0f), ex(0, 1, 0), ey(1, 0, 0), p(0.1f, 0.2f, 0.0f);
    const auto r = make_rect(to_vec3(corner), to_vec3(ex), to_vec3(ey));
    REQUIRE(r.ok());
    const area_sampler<float> s(r.value, to_vec3(p));
    const auto ls = s.sample({0.25f, 0.75f});
    REQUIRE(ls.valid);
    const glm::vec3 wi = from_vec3<glm::vec3>(ls.wi);
    REQUIRE(glm::length(wi) == Approx(1.0f).epsilon(1e-6));
    const glm::dvec3 wd = from_vec3<glm::dvec3>(vec_cast<double>(ls.wi));
    REQUIRE(wd.z > 0.0);
    REQUIRE(s.pdf(to_vec3(wi)) == Approx(ls.pdf).epsilon(1e-5));
#if defined(__cpp_concepts) && __cpp_concepts >= 201907L
    static_assert(vec3_like<glm::vec3>);
    static_assert(vec3_like<glm::dvec3>);
#endif
}
