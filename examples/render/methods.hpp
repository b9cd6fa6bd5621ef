// rectsample-render: how the renderer draws light samples with each method of the registry.
//
// The methods themselves are rectsample/methods.hpp's entries (sampler, how to build it, how
// its estimator draws n samples); here each way of drawing fills `draws` with the nx x ny
// samples and their estimator weights (the estimate is sum over samples of f(sample) * weight).
// The shading loop (integrator.hpp) is a template over the method; a method added to the registry
// is rendered with no edit here. An unknown name is a clear error, never a silent fallback.
#pragma once

#include <rectsample/light_sample.hpp>
#include <rectsample/methods.hpp>
#include <rectsample/stratify.hpp>

#include <string>
#include <vector>

namespace rsr::methods {

using T = float;
using rect_t = rectsample::rect<T>;
using vec3_t = rectsample::vec3<T>;
using vec2_t = rectsample::vec2<T>;
using sample_t = rectsample::light_sample<T>;

// --- how samples are drawn: fill `draws` with the nx * ny samples and their estimator weights (the
//     estimate is sum over samples of f(sample) * weight); next() gives jitter in [0,1)^2

/// The samples drawn at one shading point: ls[k] with weight w[k] (0: no contribution), k < n.
/// Kept per thread and reused (no allocation per shading point).
struct draws {
    std::vector<sample_t> ls;
    std::vector<T> w;
    std::vector<vec2_t> u;  ///< scratch for batch samplers: the jittered strata
    std::size_t n = 0;
    void reserve(std::size_t m) {
        if (ls.size() < m) {
            ls.resize(m);
            w.resize(m);
            u.resize(m);
        }
    }
    void push(const sample_t& s, T weight) {
        reserve(n + 1);
        ls[n] = s;
        w[n++] = weight;
    }
};

/// sample(u) on jittered strata of the unit square: weight 1 / (N pdf). Samplers with a batch
/// entry point (sr, sr-nofix, sr-cos: SIMD across the samples of one shading point) get all the
/// strata in one call and write straight into `draws` (the same u, drawn in the same order, as
/// stratify.hpp's sample_stratified, which drives the others).
struct draw_stratified {
    template <class S, class Next>
    static void draw(const S& s, int nx, int ny, Next&& next, draws& d) {
        if constexpr (rectsample::detail::has_batch_sample<S>::value) {
            const auto m = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
            d.reserve(m);
            std::size_t k = 0;
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) d.u[k++] = rectsample::stratum(i, j, nx, ny, next());
            s.sample(d.u.data(), d.ls.data(), m);
            const T inv_n = T(1) / T(static_cast<float>(m));
            for (k = 0; k < m; ++k) d.w[k] = d.ls[k].valid ? inv_n / d.ls[k].pdf : T(0);
            d.n = m;
        } else {
            rectsample::sample_stratified(s, nx, ny, next, [&](const sample_t& ls, T w) {
                if (ls.valid) d.push(ls, w / ls.pdf);
            });
        }
    }
};
/// sample_all(next, f(ls, 1/N)): the method marches its own cells (as.hpp): weight 1 / (N pdf).
struct draw_all {
    template <class S, class Next>
    static void draw(const S& s, int, int, Next&& next, draws& d) {
        s.sample_all(next, [&](const sample_t& ls, T w) {
            if (ls.valid) d.push(ls, w / ls.pdf);
        });
    }
};
/// sample(i, j, xi) -> {light_sample ls; T weight}: the method gives its own estimator weight.
struct draw_weighted {
    template <class S, class Next>
    static void draw(const S& s, int nx, int ny, Next&& next, draws& d) {
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const auto r = s.sample(i, j, next());
                if (r.ls.valid) d.push(r.ls, r.weight);
            }
    }
};

/// The drawing of a registry entry's strata kind.
template <rectsample::methods::strata K> struct draw_for;
template <> struct draw_for<rectsample::methods::strata::jittered> { using type = draw_stratified; };
template <> struct draw_for<rectsample::methods::strata::native> { using type = draw_all; };
template <> struct draw_for<rectsample::methods::strata::weighted> { using type = draw_weighted; };

/// The renderer's view of a registry entry M, in float.
template <class M>
struct method {
    using sampler = typename M::template sampler<T>;
    static constexpr const char* name = M::name;
    static constexpr bool square_grid = M::square_grid;  ///< needs --light-samples = n * n
    static sampler make(const rect_t& l, const vec3_t& p, const vec3_t& n, int nx, int ny) {
        return M::template make<T>(l, p, n, nx, ny);
    }
    template <class Next>
    static void draw(const sampler& s, int nx, int ny, Next&& next, draws& d) {
        draw_for<M::kind>::type::draw(s, nx, ny, next, d);
    }
};

template <class M>
struct tag {
    using type = M;
};

/// Call f(tag<method<M>>{}) for the registry entry M called `name`; false if there is none.
template <class F>
bool dispatch(const std::string& name, F&& f) {
    return rectsample::methods::with_name(name, [&](auto m) { f(tag<method<decltype(m)>>{}); });
}

/// Every method name, in the registry's order (that of --help).
inline const std::vector<std::string>& all_names() {
    static const std::vector<std::string> n = rectsample::methods::names();
    return n;
}

/// Why a method name cannot be used ("" if it can).
inline std::string unavailable_reason(const std::string& name) {
    return dispatch(name, [](auto) {}) ? "" : "unknown method";
}

}  // namespace rsr::methods
