// rectsample-render: a decoded texture (linear RGB, optional alpha) and how a material samples
// it (glTF sampler: wrap modes and filter; KHR_texture_transform).
#pragma once

#include "vec.hpp"

#include <vector>

namespace rsr {

/// How a material samples a texture: the glTF sampler (wrap modes, magnification filter) and
/// KHR_texture_transform (uv' = M (u, v, 1), M = translation x rotation x scale).
struct texture_sampler {
    enum class wrap { repeat, clamp, mirror };
    wrap wrap_s = wrap::repeat, wrap_t = wrap::repeat;
    bool nearest = false;                        ///< magFilter NEAREST (else bilinear)
    float m[6] = {1.f, 0.f, 0.f, 0.f, 1.f, 0.f};  ///< rows (m0 m1 m2), (m3 m4 m5) of the uv transform
    v2 transform(v2 uv) const { return {m[0] * uv.x + m[1] * uv.y + m[2], m[3] * uv.x + m[4] * uv.y + m[5]}; }
};

/// Linear RGB texture (texel centres at (i + 1/2) / width), looked up through a sampler.
struct texture {
    int width = 0, height = 0;
    std::vector<float> rgb;    ///< linear, 3 floats per texel, row 0 at v = 0
    std::vector<float> alpha;  ///< 1 float per texel when the image has an alpha channel, else empty
    v3 lookup(v2 uv, const texture_sampler& smp = {}) const;
    float alpha_lookup(v2 uv, const texture_sampler& smp = {}) const;  ///< 1 without an alpha channel
};

}  // namespace rsr
