// rectsample/testing/quadrature.hpp - globally adaptive cubature over a rectangle, in long
// double: the independent ground truth for "the pdf integrates to one", second moments
// and chi-square cell probabilities. Tensor Gauss-Legendre 5x5 per cell, error from the
// embedded 3x3 rule, and the worst cell split in four until the total error is small
// (Berntsen-Espelid style global adaptivity; handles the 1/h^2 peak under a grazing point).
#pragma once

#include <algorithm>
#include <cmath>
#include <queue>
#include <vector>

namespace rectsample::testing {

struct quadrature_result {
    long double value = 0;
    long double error = 0;   ///< estimated absolute error
    int cells = 0;           ///< cells evaluated
    bool converged = false;
};

namespace detail {
struct qcell {
    long double a0, a1, b0, b1, value, error;
    bool operator<(const qcell& o) const { return error < o.error; }
};

template <class G>
qcell integrate_cell(const G& g, long double a0, long double a1, long double b0, long double b1) {
    static const long double x5[5] = {-0.906179845938663992797626878299392965L, -0.538469310105683091036314420700208805L,
                                      0.0L, 0.538469310105683091036314420700208805L,
                                      0.906179845938663992797626878299392965L};
    static const long double w5[5] = {0.236926885056189087514264040719917363L, 0.478628670499366468041291514835638192L,
                                      0.568888888888888888888888888888888889L, 0.478628670499366468041291514835638192L,
                                      0.236926885056189087514264040719917363L};
    static const long double x3[3] = {-0.774596669241483377035853079956479922L, 0.0L,
                                      0.774596669241483377035853079956479922L};
    static const long double w3[3] = {0.555555555555555555555555555555555556L, 0.888888888888888888888888888888888889L,
                                      0.555555555555555555555555555555555556L};
    const long double ca = 0.5L * (a0 + a1), ha = 0.5L * (a1 - a0), cb = 0.5L * (b0 + b1), hb = 0.5L * (b1 - b0);
    long double q5 = 0, q3 = 0, vmax = 0;
    int zeros = 0;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) {
            const long double v = g(ca + ha * x5[i], cb + hb * x5[j]);
            q5 += w5[i] * w5[j] * v;
            zeros += v == 0;
            vmax = std::max(vmax, std::abs(v));
        }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) q3 += w3[i] * w3[j] * g(ca + ha * x3[i], cb + hb * x3[j]);
    const long double jac = ha * hb;
    // a cell where the integrand vanishes at some nodes but not others straddles an edge of
    // its support (a clipped horizon, a stratum boundary): its error is its whole value
    long double err = std::abs(q5 - q3) * jac;
    if (zeros > 0 && zeros < 25) err = std::max(err, 4 * vmax * jac);
    return {a0, a1, b0, b1, q5 * jac, err};
}
}  // namespace detail

/// Breakpoints graded geometrically away from c inside [lo, hi]: c +- scale * 2^k. Pre-splitting
/// at them resolves a peak of width `scale` at c (the foot of a grazing shading point).
inline std::vector<long double> graded_breaks(long double lo, long double hi, long double c, long double scale) {
    std::vector<long double> b{lo};
    c = std::min(std::max(c, lo), hi);
    if (!(scale > 0) || !std::isfinite(scale)) scale = hi - lo;
    std::vector<long double> left, right;
    for (long double d = scale; c - d > lo; d *= 2) left.push_back(c - d);
    for (long double d = scale; c + d < hi; d *= 2) right.push_back(c + d);
    for (auto it = left.rbegin(); it != left.rend(); ++it) b.push_back(*it);
    if (c > lo && c < hi) b.push_back(c);
    for (long double v : right) b.push_back(v);
    b.push_back(hi);
    return b;
}

/// Integral of g(a, b) over the rectangle spanned by the breakpoint lists xs and ys (sorted,
/// first and last = the bounds) to relative accuracy rel_tol (or absolute abs_tol), refining
/// at most max_refinements times. g must be finite.
template <class G>
quadrature_result integrate_rectangle(const G& g, const std::vector<long double>& xs, const std::vector<long double>& ys,
                                      long double rel_tol = 1e-9L, long double abs_tol = 0, int max_refinements = 1000) {
    std::priority_queue<detail::qcell> heap;
    long double total = 0, err = 0;
    quadrature_result r;
    for (std::size_t i = 0; i + 1 < xs.size(); ++i)
        for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
            const detail::qcell c = detail::integrate_cell(g, xs[i], xs[i + 1], ys[j], ys[j + 1]);
            total += c.value;
            err += c.error;
            heap.push(c);
            ++r.cells;
        }
    const int max_cells = r.cells + 4 * max_refinements;
    while (!heap.empty() && err > std::max(abs_tol, rel_tol * std::abs(total)) && r.cells + 4 <= max_cells) {
        const detail::qcell c = heap.top();
        heap.pop();
        total -= c.value;
        err -= c.error;
        const long double am = 0.5L * (c.a0 + c.a1), bm = 0.5L * (c.b0 + c.b1);
        const detail::qcell kids[4] = {detail::integrate_cell(g, c.a0, am, c.b0, bm), detail::integrate_cell(g, am, c.a1, c.b0, bm),
                                       detail::integrate_cell(g, c.a0, am, bm, c.b1), detail::integrate_cell(g, am, c.a1, bm, c.b1)};
        for (const auto& k : kids) {
            total += k.value;
            err += k.error;
            heap.push(k);
        }
        r.cells += 4;
    }
    // re-add the errors exactly (the running sum drifts)
    long double e = 0, v = 0;
    while (!heap.empty()) {
        e += heap.top().error;
        v += heap.top().value;
        heap.pop();
    }
    r.value = v;
    r.error = e;
    r.converged = e <= std::max(abs_tol, rel_tol * std::abs(v));
    return r;
}

/// Integral of g over [a0,a1] x [b0,b1].
template <class G>
quadrature_result integrate_rectangle(const G& g, long double a0, long double a1, long double b0, long double b1,
                                      long double rel_tol = 1e-9L, long double abs_tol = 0, int max_refinements = 1000) {
    return integrate_rectangle(g, std::vector<long double>{a0, a1}, std::vector<long double>{b0, b1}, rel_tol, abs_tol,
                               max_refinements);
}

}  // namespace rectsample::testing
