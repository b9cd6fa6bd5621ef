// A/B timing of two versions of the library in one process: the working tree (namespace
// rectsample) against a git revision copied in by ab.sh (namespace rectsample_old), each run
// interleaved with the other and with the area baseline, so that the machine's slow spells land
// on both sides. Prints the 10th percentile, minimum and median ns per call over the rounds.
//   benchmarks/dev/ab.sh [REV] [ROUNDS]
#include <rectsample/area.hpp>
#include <rectsample/as.hpp>
#include <rectsample/sr.hpp>
#include <rectsample/testing/benchmark.hpp>
#include <rso/area.hpp>
#include <rso/as.hpp>
#include <rso/sr.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {
namespace N = rectsample;
namespace O = rectsample_old;
using bank = N::testing::bench_bank<float>;

template <class T> inline void keep(const T& v) { asm volatile("" : : "g"(&v) : "memory"); }

// The bank's arrays seen as the other namespace's types (the same layout: the same headers).
template <class NS> struct view {
    const bank& b;
    const typename NS::light* L(std::size_t i) const { return reinterpret_cast<const typename NS::light*>(&b.lights[i]); }
    const typename NS::point* P(std::size_t i) const { return reinterpret_cast<const typename NS::point*>(&b.points[i]); }
    const typename NS::uv* U(std::size_t i) const { return reinterpret_cast<const typename NS::uv*>(&b.u[i]); }
    const typename NS::point* D(std::size_t i) const { return reinterpret_cast<const typename NS::point*>(&b.directions[i]); }
};
struct new_types { using light = N::rect<float>; using point = N::vec3<float>; using uv = N::vec2<float>; };
struct old_types { using light = O::rect<float>; using point = O::vec3<float>; using uv = O::vec2<float>; };

template <class Types, template <class> class Sampler>
__attribute__((noinline)) void sample1(const bank& b) {
    const view<Types> v{b};
    for (std::size_t i = 0; i < b.size(); ++i) {
        const Sampler<float> s(*v.L(i), *v.P(i));
        const auto r = s.sample(*v.U(i));
        keep(r);
    }
}
template <class Types, template <class> class Sampler>
__attribute__((noinline)) void pdf(const bank& b) {
    const view<Types> v{b};
    for (std::size_t i = 0; i < b.size(); ++i) {
        const Sampler<float> s(*v.L(i), *v.P(i));
        const auto r = s.pdf(*v.D(i));
        keep(r);
    }
}
template <class Types, template <class> class Sampler>
__attribute__((noinline)) void direct_pdf(const bank& b) {  // sr_sampler<T>::pdf(light, p, wi)
    const view<Types> v{b};
    for (std::size_t i = 0; i < b.size(); ++i) {
        const auto r = Sampler<float>::pdf(*v.L(i), *v.P(i), *v.D(i));
        keep(r);
    }
}

struct row {
    const char* name;
    void (*f)(const bank&);
    bool is_pdf;
    std::vector<double> ns;
};

double quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}
}  // namespace

int main(int argc, char** argv) {
    const int rounds = argc > 1 ? std::atoi(argv[1]) : 400;
    if (rounds < 1) {
        std::fprintf(stderr, "ab: ROUNDS must be a positive number\n");
        return 2;
    }
    const bank b = N::testing::make_bench_bank<float>(N::testing::category::typical, 4096);
    std::vector<row> rows = {
        {"area sample1", sample1<new_types, N::area_sampler>, false, {}},
        {"area pdf", pdf<new_types, N::area_sampler>, true, {}},
        {"area sample1 (REV)", sample1<old_types, O::area_sampler>, false, {}},
        {"area sample1 (tree)", sample1<new_types, N::area_sampler>, false, {}},
        {"area pdf (REV)", pdf<old_types, O::area_sampler>, true, {}},
        {"area pdf (tree)", pdf<new_types, N::area_sampler>, true, {}},
        {"sr sample1 (REV)", sample1<old_types, O::sr_sampler>, false, {}},
        {"sr sample1 (tree)", sample1<new_types, N::sr_sampler>, false, {}},
        {"sr pdf (REV)", direct_pdf<old_types, O::sr_sampler>, true, {}},
        {"sr pdf (tree)", direct_pdf<new_types, N::sr_sampler>, true, {}},
        {"as-progressive sample1 (REV)", sample1<old_types, O::as_progressive_sampler>, false, {}},
        {"as-progressive sample1 (tree)", sample1<new_types, N::as_progressive_sampler>, false, {}},
        {"as-progressive pdf (REV)", pdf<old_types, O::as_progressive_sampler>, true, {}},
        {"as-progressive pdf (tree)", pdf<new_types, N::as_progressive_sampler>, true, {}},
    };
    for (int r = 0; r < rounds; ++r)
        for (row& e : rows) {
            const auto t0 = std::chrono::steady_clock::now();
            e.f(b);
            const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
            e.ns.push_back(ns / static_cast<double>(b.size()));
        }
    const double area1 = quantile(rows[0].ns, 0.1), areap = quantile(rows[1].ns, 0.1);
    std::printf("%d rounds over %zu typical configurations (float); ns per call\n\n", rounds, b.size());
    std::printf("| row | p10 | min | median | p10 / area's p10 |\n|---|---|---|---|---|\n");
    for (const row& e : rows) {
        const double p10 = quantile(e.ns, 0.1);
        std::printf("| %s | %.2f | %.2f | %.2f | %.2fx |\n", e.name, p10, quantile(e.ns, 0.0), quantile(e.ns, 0.5),
                    p10 / (e.is_pdf ? areap : area1));
    }
}
