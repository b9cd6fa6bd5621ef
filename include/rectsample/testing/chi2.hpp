// rectsample/testing/chi2.hpp - chi-square goodness of fit of the sampled points against the
// sampler's own pdf, in the spirit of Mitsuba 3's chi2 test: an odd resolution grid over the
// light's rectangle parameters, expected counts by adaptive quadrature of the (long double
// reference) pdf over each cell, low-count cells pooled, Sidak correction over many tests,
// and the observed/expected tables in the message on failure.
#pragma once

#include "checks.hpp"

#include <iomanip>
#include <string>
#include <vector>

namespace rectsample::testing {

struct chi2_options {
    int configs = 12;          ///< configurations per category (one test each)
    int samples = 40000;       ///< samples per test
    int resolution = 9;        ///< cells per side (odd, so no cell edge sits on the light's centre lines)
    double alpha = 0.01;       ///< family-wise significance over all the tests of a run
    int family = 0;            ///< number of tests in the family for the Sidak correction (0: configs)
    std::uint64_t seed = 7;
};

struct chi2_result {
    int tests = 0, failed = 0;
    double min_p = 1;          ///< smallest p-value met
    std::string report;        ///< tables of the failed tests
};

template <class T, class Adapter>
chi2_result run_chi2(const Adapter& adapter, category cat, const chi2_options& opt = {}) {
    chi2_result out;
    const int R = opt.resolution;
    const double level = sidak(opt.alpha, opt.family > 0 ? opt.family : opt.configs);
    pcg32 g(opt.seed * 0x2545F4914F6CDD1DULL + static_cast<std::uint64_t>(cat), 29);
    for (int ci = 0, drawn = 0; ci < opt.configs && drawn < 50 * opt.configs; ++drawn) {
        const configuration cfg = draw(cat, g);
        const typed_configuration<T> tc = convert<T>(cfg);
        rect<ld> L;
        if (!tc.ok || !detail::reference_light(tc, L)) continue;
        const vec3<ld> p = vec_cast<ld>(tc.p), nr = vec_cast<ld>(tc.receiver_normal);
        const local_frame<ld> F = make_local_frame(L, p);
        if (!F.valid || !(solid_angle(L, p) > 0)) continue;  // nothing to fit
        ++ci;
        const auto s = adapter.template make<T, T>(tc.light, tc.p, tc.receiver_normal);
        const auto ref = adapter.template make<ld, T>(L, p, nr);
        // observed
        std::vector<double> obs(static_cast<std::size_t>(R * R) + 1, 0.0);  // last: invalid samples
        for (int k = 0; k < opt.samples; ++k) {
            const auto ls = s.sample(vec2<T>{uniform01<T>(g), uniform01<T>(g)});
            if (!static_cast<bool>(ls.valid) || !(ls.pdf > T(0))) {
                obs.back() += 1;
                continue;
            }
            ld a, b, z;
            detail::light_coords(L, vec_cast<ld>(ls.point), a, b, z);
            const int i = std::min(R - 1, std::max(0, static_cast<int>(std::floor(a / L.lx * R))));
            const int j = std::min(R - 1, std::max(0, static_cast<int>(std::floor(b / L.ly * R))));
            obs[static_cast<std::size_t>(j * R + i)] += 1;
        }
        // expected: N * integral over the cell of the area density pdf_w * cos / d^2
        std::vector<double> expct(obs.size(), 0.0);
        auto dens = [&](ld aa, ld bb) -> ld {
            const vec3<ld> d = (L.ux * (aa + F.x0) + L.uy * (bb + F.y0)) - F.nf * F.h;
            const ld dist = length(d);
            const ld q = detail::pdf_at(ref, d / dist);
            return std::isfinite(q) ? q * F.h / (dist * dist * dist) : 0;
        };
        std::vector<ld> gx = graded_breaks(0, L.lx, -F.x0, F.h), gy = graded_breaks(0, L.ly, -F.y0, F.h);
        detail::add_cell_edges(ref, L, gx, gy);
        std::sort(gx.begin(), gx.end());
        std::sort(gy.begin(), gy.end());
        double total = 0;
        for (int j = 0; j < R; ++j)
            for (int i = 0; i < R; ++i) {
                const ld a0 = L.lx * i / R, a1 = L.lx * (i + 1) / R, b0 = L.ly * j / R, b1 = L.ly * (j + 1) / R;
                auto clip = [](const std::vector<ld>& br, ld lo, ld hi) {
                    std::vector<ld> r{lo};
                    for (ld v : br)
                        if (v > lo && v < hi) r.push_back(v);
                    r.push_back(hi);
                    return r;
                };
                const quadrature_result q = integrate_rectangle(dens, clip(gx, a0, a1), clip(gy, b0, b1), 1e-8L, 0, 200);
                expct[static_cast<std::size_t>(j * R + i)] = static_cast<double>(q.value) * opt.samples;
                total += static_cast<double>(q.value);
            }
        expct.back() = std::max(0.0, 1.0 - total) * opt.samples;
        // pool cells expected below 5 into one bin
        double chi2 = 0, pool_o = 0, pool_e = 0;
        int bins = 0;
        bool impossible = false;
        for (std::size_t c = 0; c < obs.size(); ++c) {
            if (expct[c] < 5) {
                pool_o += obs[c];
                pool_e += expct[c];
                continue;
            }
            chi2 += (obs[c] - expct[c]) * (obs[c] - expct[c]) / expct[c];
            ++bins;
        }
        if (pool_e > 0) {
            chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
            ++bins;
        } else if (pool_o > 0) {
            impossible = true;  // samples where the pdf says none can be
        }
        const double pval = impossible ? 0.0 : (bins > 1 ? chi2_survival(chi2, bins - 1) : 1.0);
        ++out.tests;
        out.min_p = std::min(out.min_p, pval);
        if (!(pval >= level)) {
            ++out.failed;
            std::ostringstream o;
            o << Adapter::name << " " << to_string(cat) << " config " << drawn << ": chi2 = " << chi2 << ", dof = " << bins - 1
              << ", p = " << pval << " < " << level << " (h = " << static_cast<double>(F.h) << ")\n";
            o << "observed | expected per cell (rows: b from 0 to ly):\n" << std::setprecision(5);
            for (int j = 0; j < R; ++j) {
                for (int i = 0; i < R; ++i) o << std::setw(8) << obs[static_cast<std::size_t>(j * R + i)];
                o << "   |";
                for (int i = 0; i < R; ++i) o << std::setw(9) << expct[static_cast<std::size_t>(j * R + i)];
                o << "\n";
            }
            o << "invalid samples: observed " << obs.back() << ", expected " << expct.back() << "\n";
            out.report += o.str();
        }
    }
    return out;
}

}  // namespace rectsample::testing
