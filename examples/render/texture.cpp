// rectsample-render: texture lookups: a glTF sampler's wrap modes and magnification filter
// (bilinear or nearest) over a texture's texels, after KHR_texture_transform.
#include "texture.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace rsr {

namespace {

/// Texel index i of an axis of n texels under a wrap mode.
size_t wrap_texel(long i, long n, texture_sampler::wrap w) {
    switch (w) {
        case texture_sampler::wrap::clamp: return static_cast<size_t>(std::min(std::max(i, 0L), n - 1));
        case texture_sampler::wrap::mirror: {
            const long k = ((i % (2 * n)) + 2 * n) % (2 * n);
            return static_cast<size_t>(k < n ? k : 2 * n - 1 - k);
        }
        default: return static_cast<size_t>(((i % n) + n) % n);
    }
}
/// A coordinate brought into a small range that the wrap mode maps the same way (so that the
/// texel index fits a long whatever the uv): one period for repeat, two for mirror.
float reduce_coord(float t, texture_sampler::wrap w) {
    switch (w) {
        case texture_sampler::wrap::clamp: return std::min(std::max(t, -1.f), 2.f);
        case texture_sampler::wrap::mirror: return t - 2.f * std::floor(0.5f * t);
        default: return t - std::floor(t);
    }
}

/// The sampler's wrap and filter over texel values fetch(k) (k: texel index), `one` where the
/// lookup has no texels or a non-finite uv.
template <class V, class Fetch>
V filtered(const texture& t, v2 uv, const texture_sampler& smp, V one, Fetch fetch) {
    if (t.width <= 0 || t.height <= 0) return one;
    uv = smp.transform(uv);
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return one;
    const float x = reduce_coord(uv.x, smp.wrap_s) * float(t.width), y = reduce_coord(uv.y, smp.wrap_t) * float(t.height);
    const long w = t.width, h = t.height;
    auto at = [&](long i, long j) {
        return fetch(wrap_texel(j, h, smp.wrap_t) * static_cast<size_t>(t.width) + wrap_texel(i, w, smp.wrap_s));
    };
    if (smp.nearest) return at(static_cast<long>(std::floor(x)), static_cast<long>(std::floor(y)));
    const float fx = std::floor(x - 0.5f), fy = std::floor(y - 0.5f);
    const float tx = x - 0.5f - fx, ty = y - 0.5f - fy;
    const long ix = static_cast<long>(fx), iy = static_cast<long>(fy);
    return (at(ix, iy) * (1 - tx) + at(ix + 1, iy) * tx) * (1 - ty) + (at(ix, iy + 1) * (1 - tx) + at(ix + 1, iy + 1) * tx) * ty;
}

}  // namespace

v3 texture::lookup(v2 uv, const texture_sampler& smp) const {
    return filtered(*this, uv, smp, v3{1.f, 1.f, 1.f}, [&](size_t k) { return v3{rgb[3 * k], rgb[3 * k + 1], rgb[3 * k + 2]}; });
}

float texture::alpha_lookup(v2 uv, const texture_sampler& smp) const {
    if (alpha.empty()) return 1.f;
    return filtered(*this, uv, smp, 1.f, [&](size_t k) { return alpha[k]; });
}

}  // namespace rsr
