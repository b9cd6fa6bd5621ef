// rectsample/testing/stats.hpp - the few distributions the checks need: chi-square tail
// (regularized incomplete gamma), normal tail and quantile, Sidak correction.
#pragma once

#include <cmath>
#include <limits>

namespace rectsample::testing {

/// Regularized upper incomplete gamma Q(s, x) (series for x < s+1, Lentz continued fraction otherwise;
/// Numerical Recipes 3rd ed. sec. 6.2).
inline double gamma_q(double s, double x) {
    if (!(x >= 0) || !(s > 0)) return std::numeric_limits<double>::quiet_NaN();
    if (x == 0) return 1.0;
    const double lg = std::lgamma(s);
    if (x < s + 1) {
        double ap = s, sum = 1.0 / s, del = sum;
        for (int n = 0; n < 10000; ++n) {
            ap += 1;
            del *= x / ap;
            sum += del;
            if (std::abs(del) < std::abs(sum) * 1e-16) break;
        }
        return 1.0 - sum * std::exp(-x + s * std::log(x) - lg);
    }
    const double tiny = 1e-300;
    double b = x + 1 - s, c = 1 / tiny, d = 1 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        const double an = -i * (i - s);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1 / d;
        const double del = d * c;
        h *= del;
        if (std::abs(del - 1) < 1e-16) break;
    }
    return std::exp(-x + s * std::log(x) - lg) * h;
}

/// P(X >= x) for X ~ chi-square with k degrees of freedom.
inline double chi2_survival(double x, double k) { return gamma_q(0.5 * k, 0.5 * x); }

/// P(|Z| >= z) for a standard normal Z.
inline double normal_two_sided(double z) { return std::erfc(std::abs(z) / std::sqrt(2.0)); }

/// z with P(|Z| >= z) = p (bisection; p in (0, 1)).
inline double normal_two_sided_quantile(double p) {
    double lo = 0, hi = 40;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (normal_two_sided(mid) > p ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

/// Per-test level that keeps the family-wise false-positive rate at alpha over m tests.
inline double sidak(double alpha, int m) { return 1.0 - std::pow(1.0 - alpha, 1.0 / std::max(1, m)); }

}  // namespace rectsample::testing
