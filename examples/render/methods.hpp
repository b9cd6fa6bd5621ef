// rectsample-render: every sampling method the renderer can use, in one place.
//
// A method is a small struct naming the library's sampler and two policies:
//   make : how to build the sampler for one light and one shading point,
//   draw : how to draw the nx x ny samples and their estimator weights into `draws`
//          (the estimate is sum over samples of f(sample) * weight).
// The shading loop (render.cpp) is a template over the method, so adding a method
// is one line here (its struct) plus one line in `dispatch`. An unknown name is a clear
// error, never a silent fallback.
#pragma once

#include <rectsample/area.hpp>
#include <rectsample/light_sample.hpp>
#include <rectsample/rect.hpp>
#include <rectsample/stratify.hpp>

#include <rectsample/sr.hpp>
#include <rectsample/sr_cosine.hpp>
#include <rectsample/as.hpp>
#include <rectsample/aa.hpp>

#include <cstring>
#include <string>
#include <vector>

namespace rsr::methods {

using T = float;
using rect_t = rectsample::rect<T>;
using vec3_t = rectsample::vec3<T>;
using vec2_t = rectsample::vec2<T>;
using sample_t = rectsample::light_sample<T>;

// --- make policies: (light, shading point p, receiver normal n, strata nx, ny) -> sampler
template <class S>
struct make_p {  // S(light, p)
    static S make(const rect_t& l, const vec3_t& p, const vec3_t&, int, int) { return S(l, p); }
};
template <class S>
struct make_p_normal {  // S(light, p, receiver normal)
    static S make(const rect_t& l, const vec3_t& p, const vec3_t& n, int, int) { return S(l, p, n); }
};
template <class S>
struct make_p_grid {  // S(light, p, nx, ny): samplers that stratify natively
    static S make(const rect_t& l, const vec3_t& p, const vec3_t&, int nx, int ny) { return S(l, p, nx, ny); }
};
template <class S>
struct make_sr_nofix {  // S(light, p, sr_params::nofix()): Urena's textbook map, neither memo fix
    static S make(const rect_t& l, const vec3_t& p, const vec3_t&, int, int) { return S(l, p, rectsample::sr_params::nofix()); }
};
template <class S>
struct make_aa {  // S(light, p, nx, ny): nx x ny equal-area cells
    static S make(const rect_t& l, const vec3_t& p, const vec3_t&, int nx, int ny) {
        return S(l, p, nx, ny, rectsample::aa_params::defaults<T>());
    }
};
template <class S>
struct make_aa_memo {  // the memo's literal disks
    static S make(const rect_t& l, const vec3_t& p, const vec3_t&, int nx, int ny) {
        return S(l, p, nx, ny, rectsample::aa_params::literal<T>());
    }
};

// --- draw policies: fill `draws` with the nx * ny samples and their estimator weights (the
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
/// sample(i, j, xi) -> light_sample (the method stratifies itself): weight 1 / (N pdf).
struct draw_indexed {
    template <class S, class Next>
    static void draw(const S& s, int nx, int ny, Next&& next, draws& d) {
        const T inv_n = T(1) / T(nx * ny);
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const sample_t ls = s.sample(i, j, next());
                if (ls.valid) d.push(ls, inv_n / ls.pdf);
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

template <class S, template <class> class Make, class Draw, bool Square = false>
struct method {
    using sampler = S;
    static constexpr bool square_grid = Square;  ///< needs --light-samples = n * n
    static S make(const rect_t& l, const vec3_t& p, const vec3_t& n, int nx, int ny) {
        return Make<S>::make(l, p, n, nx, ny);
    }
    template <class Next>
    static void draw(const S& s, int nx, int ny, Next&& next, draws& d) { Draw::draw(s, nx, ny, next, d); }
};

// --- the methods: one line each ----------------------------------------------------------
struct area_method : method<rectsample::area_sampler<T>, make_p, draw_stratified> { static constexpr const char* name = "area"; };
struct sr_method : method<rectsample::sr_sampler<T>, make_p, draw_stratified> { static constexpr const char* name = "sr"; };
struct sr_nofix_method : method<rectsample::sr_sampler<T>, make_sr_nofix, draw_stratified> { static constexpr const char* name = "sr-nofix"; };
struct sr_cos_method : method<rectsample::sr_cos_sampler<T>, make_p_normal, draw_stratified> { static constexpr const char* name = "sr-cos"; };
struct as_method : method<rectsample::as_sampler<T>, make_p_grid, draw_all> { static constexpr const char* name = "as"; };
struct as_progressive_method : method<rectsample::as_progressive_sampler<T>, make_p, draw_stratified> { static constexpr const char* name = "as-progressive"; };
struct aa_method : method<rectsample::aa_sampler<T>, make_aa, draw_weighted, true> { static constexpr const char* name = "aa"; };
struct aa_memo_method : method<rectsample::aa_sampler<T>, make_aa_memo, draw_weighted, true> { static constexpr const char* name = "aa-memo"; };

template <class M>
struct tag {
    using type = M;
};

/// Call f(tag<M>{}) for the method called `name`; false if there is none.
template <class F>
bool dispatch(const std::string& name, F&& f) {
    if (name == area_method::name) return f(tag<area_method>{}), true;
    if (name == sr_method::name) return f(tag<sr_method>{}), true;
    if (name == sr_nofix_method::name) return f(tag<sr_nofix_method>{}), true;
    if (name == sr_cos_method::name) return f(tag<sr_cos_method>{}), true;
    if (name == as_method::name) return f(tag<as_method>{}), true;
    if (name == as_progressive_method::name) return f(tag<as_progressive_method>{}), true;
    if (name == aa_method::name) return f(tag<aa_method>{}), true;
    if (name == aa_memo_method::name) return f(tag<aa_memo_method>{}), true;
    return false;
}

/// Every method name of issue 5, in the order of --help.
inline const std::vector<std::string>& all_names() {
    static const std::vector<std::string> n{"area", "aa", "aa-memo", "as", "as-progressive", "sr", "sr-nofix", "sr-cos"};
    return n;
}

/// Why a method name cannot be used ("" if it can).
inline std::string unavailable_reason(const std::string& name) {
    return dispatch(name, [](auto) {}) ? "" : "unknown method";
}

}  // namespace rsr::methods
