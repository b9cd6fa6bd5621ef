// rectsample/testing/benchmark.hpp - Google Benchmark fixtures for any sampler adapter
// (testing/adapters.hpp): a bank of configurations per stress category, and the loops the
// peers were measured with (shared/notes/anchors.md):
//   sample1  - setup + one sample, the configuration changing at every call (next-event estimation)
//   sample16 - setup once, then 16 samples (stratified use)
//   pdf      - setup + pdf of a direction towards the light, configuration changing at every call
//   invert   - setup + invert of such a direction
// Benchmarks are named <method>/<operation>/<category>/<precision>; time is per sample.
// Needs <benchmark/benchmark.h> (link benchmark::benchmark).
#pragma once

#include "../analytic.hpp"
#include "stress_bank.hpp"

#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

namespace rectsample::testing {

/// Configurations of one category in precision T, restricted to those where the light is
/// visible (a renderer culls the others before sampling), with a u and a direction each.
template <class T>
struct bench_bank {
    std::vector<rect<T>> lights;
    std::vector<vec3<T>> points, normals, directions;
    std::vector<vec2<T>> u;
    std::size_t size() const { return lights.size(); }
};

template <class T>
bench_bank<T> make_bench_bank(category cat, std::size_t count = 4096, std::uint64_t seed = 42) {
    bench_bank<T> b;
    pcg32 g(seed, static_cast<std::uint64_t>(cat) + 3);
    for (std::size_t tries = 0; b.size() < count && tries < 100 * count; ++tries) {
        const configuration c = draw(cat, g);
        const typed_configuration<T> t = convert<T>(c);
        if (!t.ok || !(solid_angle(t.light, t.p) > T(0))) continue;
        b.lights.push_back(t.light);
        b.points.push_back(t.p);
        b.normals.push_back(t.receiver_normal);
        b.u.push_back({uniform01<T>(g), uniform01<T>(g)});
        // a direction towards a uniform point of the light
        const vec3<T> x = t.light.point(vec2<T>{uniform01<T>(g), uniform01<T>(g)});
        b.directions.push_back(normalize(x - t.p));
    }
    return b;
}

/// Items (samples) processed per iteration of each registered benchmark, by name: lets a
/// reporter turn time per iteration into time per sample.
inline std::map<std::string, double>& items_per_iteration() {
    static std::map<std::string, double> m;
    return m;
}

enum class bench_op { sample1, sample16, pdf, invert };
inline const char* to_string(bench_op o) {
    switch (o) {
        case bench_op::sample1: return "sample1";
        case bench_op::sample16: return "sample16";
        case bench_op::pdf: return "pdf";
        case bench_op::invert: return "invert";
    }
    return "?";
}

/// Register `op` for `adapter` on `bank` (copied into the benchmark).
template <class T, class Adapter>
void register_benchmark(const Adapter& adapter, const bench_bank<T>& bank, category cat, bench_op op, const char* precision) {
    const std::string name = std::string(Adapter::name) + "/" + to_string(op) + "/" + to_string(cat) + "/" + precision;
    const std::size_t n = bank.size();
    if (n == 0) return;
    items_per_iteration()[name] = static_cast<double>(op == bench_op::sample16 ? 16 * n : n);
    benchmark::RegisterBenchmark(name.c_str(), [adapter, bank, op, n](benchmark::State& state) {
        for (auto _ : state) {
            for (std::size_t i = 0; i < n; ++i) {
                const auto s = adapter.template make<T>(bank.lights[i], bank.points[i], bank.normals[i]);
                switch (op) {
                    case bench_op::sample1: {
                        const auto ls = s.sample(bank.u[i]);
                        benchmark::DoNotOptimize(ls);
                        break;
                    }
                    case bench_op::sample16:
                        for (std::size_t k = 0; k < 16; ++k) {
                            const auto ls = s.sample(bank.u[(i + k * 257) % n]);
                            benchmark::DoNotOptimize(ls);
                        }
                        break;
                    case bench_op::pdf: {
                        const auto q = s.pdf(bank.directions[i]);
                        benchmark::DoNotOptimize(q);
                        break;
                    }
                    case bench_op::invert:
                        if constexpr (Adapter::has_inverse) {
                            const auto iu = s.invert(bank.directions[i]);
                            benchmark::DoNotOptimize(iu);
                        }
                        break;
                }
            }
        }
        state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                                static_cast<std::int64_t>(op == bench_op::sample16 ? 16 * n : n));
    });
}

/// Every operation of `adapter` (invert only if it has one) on the given categories, float and double.
template <class Adapter>
void register_all(const Adapter& adapter, const std::vector<category>& cats, std::size_t count = 4096) {
    for (category c : cats) {
        const bench_bank<float> bf = make_bench_bank<float>(c, count);
        const bench_bank<double> bd = make_bench_bank<double>(c, count);
        for (bench_op op : {bench_op::sample1, bench_op::sample16, bench_op::pdf, bench_op::invert}) {
            if (op == bench_op::invert && !Adapter::has_inverse) continue;
            register_benchmark(adapter, bf, c, op, "float");
            register_benchmark(adapter, bd, c, op, "double");
        }
    }
}

}  // namespace rectsample::testing
