// rectsample/testing/adapters.hpp - how a sampler plugs into the checks, the stress tool and
// the benchmarks: a small adapter type.
//
//   struct my_adapter {
//       static constexpr const char* name = "mine";
//       static constexpr bool has_inverse = false;  // invert(direction) exists
//       static constexpr bool unbiased = true;      // sample()'s pdf is exact (all of rectsample's are)
//       // A sampler computing in Compute, configured as the Target-precision sampler is
//       // (thresholds etc.): make<float, float> is what users run; make<long double, float>
//       // is the reference whose Jacobian is "the density actually sampled".
//       template <class Compute, class Target = Compute>
//       auto make(const rect<Compute>& light, const vec3<Compute>& p, const vec3<Compute>& n) const;
//   };
//
// The sampler returned needs sample(vec2) -> light_sample and pdf(vec3); invert(vec3) when
// has_inverse. docs/testing.md has a complete example for a user's own sampler.
#pragma once

#include "../area.hpp"

namespace rectsample::testing {

/// The baseline: uniform area sampling.
struct area_adapter {
    static constexpr const char* name = "area";
    static constexpr bool has_inverse = true;
    static constexpr bool unbiased = true;
    template <class Compute, class Target = Compute>
    area_sampler<Compute> make(const rect<Compute>& light, const vec3<Compute>& p, const vec3<Compute>&) const {
        return area_sampler<Compute>(light, p);
    }
};

}  // namespace rectsample::testing
