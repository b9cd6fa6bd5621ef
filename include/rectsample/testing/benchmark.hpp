// rectsample/testing/benchmark.hpp - Google Benchmark fixtures for any sampler adapter
// (testing/adapters.hpp): a bank of configurations per stress category, and the loops a
// renderer's calls follow:
//   sample1  - setup + one sample, the configuration changing at every call (next-event estimation)
//   sample16 - setup once, then 16 samples (stratified use)
//   pdf      - setup + pdf of a direction towards the light, configuration changing at every call
//   invert   - setup + invert of such a direction
// Benchmarks are named <method>/<operation>/<category>/<precision>; time is per sample.
// Needs <benchmark/benchmark.h> (link benchmark::benchmark).
#pragma once

#include "../analytic.hpp"
#include "../stratify.hpp"
#include "adapters.hpp"
#include "stress_bank.hpp"

#include <benchmark/benchmark.h>

#include <array>
#include <map>
#include <type_traits>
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

/// sample16 calls sample(u) 16 times; batch16 the sampler's batch entry point
/// sample(const vec2*, light_sample*, 16) where it has one; strata16 a whole 4 x 4 stratified
/// estimate of one integral, by the method's native strata where it has them (AS's Algorithm 1
/// march, AA's weighted cells) and by stratify.hpp driving sample() otherwise.
enum class bench_op { sample1, sample16, batch16, strata16, pdf, invert };
inline const char* to_string(bench_op o) {
    switch (o) {
        case bench_op::sample1: return "sample1";
        case bench_op::sample16: return "sample16";
        case bench_op::batch16: return "batch16";
        case bench_op::strata16: return "strata16";
        case bench_op::pdf: return "pdf";
        case bench_op::invert: return "invert";
    }
    return "?";
}

template <class S, class T, class = void> struct has_batch : std::false_type {};
template <class S, class T>
struct has_batch<S, T, std::void_t<decltype(std::declval<const S&>().sample(std::declval<const vec2<T>*>(),
                                                                            std::declval<light_sample<T>*>(), std::size_t{}))>>
    : std::true_type {};
template <class A, class T, class = void> struct has_native_estimator : std::false_type {};
template <class A, class T>
struct has_native_estimator<A, T, std::void_t<decltype(std::declval<const A&>().estimate(
                                       std::declval<const rect<T>&>(), std::declval<const vec3<T>&>(),
                                       std::declval<const vec3<T>&>(), 4, 4, std::declval<T (*)(const vec3<T>&)>(),
                                       std::declval<vec2<T> (*)()>()))>> : std::true_type {};

/// Whether `op` applies to the adapter's sampler in precision T.
template <class Adapter, class T>
bool applies(bench_op op) {
    using S = decltype(std::declval<const Adapter&>().template make<T>(std::declval<const rect<T>&>(),
                                                                       std::declval<const vec3<T>&>(),
                                                                       std::declval<const vec3<T>&>()));
    switch (op) {
        case bench_op::invert: return Adapter::has_inverse;
        case bench_op::batch16: return has_batch<S, T>::value;
        default: return true;
    }
}

/// Register `op` for `adapter` on `bank` (copied into the benchmark).
template <class T, class Adapter>
void register_benchmark(const Adapter& adapter, const bench_bank<T>& bank, category cat, bench_op op, const char* precision) {
    const std::string name = std::string(Adapter::name) + "/" + to_string(op) + "/" + to_string(cat) + "/" + precision;
    const std::size_t n = bank.size();
    if (n == 0) return;
    const bool sixteen = op == bench_op::sample16 || op == bench_op::batch16 || op == bench_op::strata16;
    items_per_iteration()[name] = static_cast<double>(sixteen ? 16 * n : n);
    benchmark::RegisterBenchmark(name.c_str(), [adapter, bank, op, n, sixteen](benchmark::State& state) {
        std::array<vec2<T>, 16> u16{};
        std::array<light_sample<T>, 16> out16{};
        for (auto _ : state) {
            for (std::size_t i = 0; i < n; ++i) {
                if (op == bench_op::strata16) {  // an estimate of the integral of wi.z from 4 x 4 strata
                    std::size_t k = 0;
                    auto next = [&] { return bank.u[(i + 257 * k++) % n]; };
                    auto g = [](const vec3<T>& w) { return w.z; };
                    double e = 0;
                    if constexpr (has_native_estimator<Adapter, T>::value) {
                        e = adapter.estimate(bank.lights[i], bank.points[i], bank.normals[i], 4, 4, g, next);
                    } else {
                        const auto s = adapter.template make<T>(bank.lights[i], bank.points[i], bank.normals[i]);
                        sample_stratified(s, 4, 4, next, [&](const light_sample<T>& ls, T w) {
                            if (ls.valid) e += static_cast<double>(w * g(ls.wi) / ls.pdf);
                        });
                    }
                    benchmark::DoNotOptimize(e);
                    continue;
                }
                if constexpr (has_direct_pdf<Adapter, T>::value) {
                    if (op == bench_op::pdf) {
                        const auto q = adapter.pdf(bank.lights[i], bank.points[i], bank.normals[i], bank.directions[i]);
                        benchmark::DoNotOptimize(q);
                        continue;
                    }
                }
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
                    case bench_op::batch16: {
                        using S = std::decay_t<decltype(s)>;
                        if constexpr (has_batch<S, T>::value) {
                            for (std::size_t k = 0; k < 16; ++k) u16[k] = bank.u[(i + k * 257) % n];
                            s.sample(u16.data(), out16.data(), 16);
                            benchmark::DoNotOptimize(out16);
                        }
                        break;
                    }
                    case bench_op::strata16: break;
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
                                static_cast<std::int64_t>(sixteen ? 16 * n : n));
    });
}

/// Every operation of `adapter` (invert only if it has one) on the given categories, float and double.
template <class Adapter>
void register_all(const Adapter& adapter, const std::vector<category>& cats, std::size_t count = 4096) {
    for (category c : cats) {
        const bench_bank<float> bf = make_bench_bank<float>(c, count);
        const bench_bank<double> bd = make_bench_bank<double>(c, count);
        for (bench_op op : {bench_op::sample1, bench_op::sample16, bench_op::batch16, bench_op::strata16, bench_op::pdf,
                            bench_op::invert}) {
            if (applies<Adapter, float>(op)) register_benchmark(adapter, bf, c, op, "float");
            if (applies<Adapter, double>(op)) register_benchmark(adapter, bd, c, op, "double");
        }
    }
}

}  // namespace rectsample::testing
