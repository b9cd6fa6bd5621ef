// rectsample-study-analytic: the study's analytic mode (issue 6). For configurations of the
// stress bank (default: the typical and both glancing categories), every selected method's own
// estimator of the unoccluded irradiance per unit radiance (tools::estimate, so methods added
// to the registry appear here by themselves) at each sample count and repeat, against the
// exact value of analytic.hpp in long double. One tidy CSV row per estimate on stdout.
//
// The exact value is computed for the configuration *as the float sampler sees it* (the float
// light and point widened to long double), so the error is the estimator's alone.
#include "methods.hpp"

#include <rectsample/analytic.hpp>
#include <rectsample/testing/rng.hpp>
#include <rectsample/testing/stress_bank.hpp>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : s) {
        if (c == ',') {
            if (!cur.empty()) out.push_back(cur);
            cur.clear();
        } else {
            cur += c;
        }
    }
    if (!cur.empty()) out.push_back(cur);
    return out;
}

bool parse_long(const std::string& s, long lo, long hi, long& out) {
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != 0 || errno != 0 || v < lo || v > hi) return false;
    out = v;
    return true;
}

std::uint64_t mix(std::uint64_t z) {  // splitmix64 finaliser
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

void usage(std::FILE* f) {
    std::fprintf(f,
                 "usage: rectsample-study-analytic [--methods a,b,...|all] [--counts 1,4,16,...]\n"
                 "         [--categories typical,glancing-outside,glancing-over] [--configs K]\n"
                 "         [--repeats R | --repeat-index I] [--seed S] [--no-header] [--list-methods]\n"
                 "One CSV row per (method, n, repeat, configuration): method,n,repeat,config,category,\n"
                 "estimate,exact,error,rel_error,time_ns. K configurations with non-zero irradiance are\n"
                 "drawn per category (default 64); the random numbers of an estimate depend on\n"
                 "(seed, category, config, n, repeat) only, so every method sees the same ones.\n");
}

}  // namespace

int main(int argc, char** argv) {
    using namespace rectsample;
    std::vector<std::string> methods = tools::method_names();
    std::vector<long> counts{1, 4, 16, 64, 256, 1024};
    std::vector<testing::category> cats{testing::category::typical, testing::category::glancing_outside,
                                        testing::category::glancing_over};
    long configs = 64, repeats = 1, repeat_index = -1, seed = 1;
    bool header = true;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool has = i + 1 < argc;
        bool ok = true;
        if (a == "--methods" && has) {
            const std::string v = argv[++i];
            if (v != "all") methods = split(v);
            for (const auto& m : methods)
                if (!tools::with_method(m, [](const auto&) {})) {
                    std::fprintf(stderr, "rectsample-study-analytic: unknown method %s (registered:", m.c_str());
                    for (const auto& k : tools::method_names()) std::fprintf(stderr, " %s", k.c_str());
                    std::fprintf(stderr, ")\n");
                    return 2;
                }
            ok = !methods.empty();
        } else if (a == "--counts" && has) {
            counts.clear();
            for (const auto& s : split(argv[++i])) {
                long v = 0;
                if (!parse_long(s, 1, 1 << 20, v)) ok = false;
                counts.push_back(v);
            }
            ok = ok && !counts.empty();
        } else if (a == "--categories" && has) {
            cats.clear();
            for (const auto& s : split(argv[++i])) {
                testing::category c{};
                if (!testing::parse_category(s, c)) ok = false;
                cats.push_back(c);
            }
            ok = ok && !cats.empty();
        } else if (a == "--configs" && has) ok = parse_long(argv[++i], 1, 1000000, configs);
        else if (a == "--repeats" && has) ok = parse_long(argv[++i], 1, 1000000, repeats);
        else if (a == "--repeat-index" && has) ok = parse_long(argv[++i], 0, 1000000000, repeat_index);
        else if (a == "--seed" && has) ok = parse_long(argv[++i], 0, 2147483647, seed);
        else if (a == "--no-header") header = false;
        else if (a == "--list-methods") {
            for (const auto& m : tools::method_names()) std::printf("%s\n", m.c_str());
            return 0;
        } else if (a == "--help" || a == "-h") {
            usage(stdout);
            return 0;
        } else ok = false;
        if (!ok) {
            std::fprintf(stderr, "rectsample-study-analytic: bad argument %s\n", a.c_str());
            usage(stderr);
            return 2;
        }
    }
    const long r0 = repeat_index >= 0 ? repeat_index : 0;
    const long r1 = repeat_index >= 0 ? repeat_index + 1 : repeats;

    struct prepared {
        std::string id, category;
        std::uint64_t key;
        rect<float> light;
        vec3<float> p, n;
        long double exact;
    };
    std::vector<prepared> bank;
    for (testing::category c : cats) {
        testing::pcg32 g(mix(static_cast<std::uint64_t>(seed) * 977 + static_cast<std::uint64_t>(c)), 54u);
        long found = 0, tries = 0;
        while (found < configs && tries < configs * 1000) {
            ++tries;
            const testing::configuration cfg = testing::draw(c, g);
            const auto tc = testing::convert<float>(cfg);
            if (!tc.ok) continue;
            const vec3<float> nf = normalize(tc.receiver_normal);
            const long double exact =
                projected_solid_angle(rect_cast<long double>(tc.light), vec_cast<long double>(tc.p), vec_cast<long double>(nf));
            if (!(exact > 0) || !std::isfinite(static_cast<double>(exact))) continue;
            prepared pr;
            pr.category = testing::to_string(c);
            pr.id = pr.category + "-" + std::to_string(found);
            pr.key = mix(static_cast<std::uint64_t>(c) * 1000003ULL + static_cast<std::uint64_t>(found));
            pr.light = tc.light;
            pr.p = tc.p;
            pr.n = nf;
            pr.exact = exact;
            bank.push_back(pr);
            ++found;
        }
    }

    if (header) std::printf("method,n,repeat,config,category,estimate,exact,error,rel_error,time_ns\n");
    for (const std::string& m : methods)
        for (long n : counts)
            for (long r = r0; r < r1; ++r)
                for (const prepared& c : bank) {
                    testing::pcg32 g(mix(static_cast<std::uint64_t>(seed) ^ mix(c.key ^ mix(static_cast<std::uint64_t>(n) * 7919u +
                                                                                           static_cast<std::uint64_t>(r)))),
                                     0x5bd1e995u);
                    auto next = [&] { return vec2<float>{g.next_float(), g.next_float()}; };
                    const vec3<float> nf = c.n;
                    auto cosine = [&](const vec3<float>& w) { return std::max(0.0f, dot(w, nf)); };
                    double e = 0;
                    const auto t0 = std::chrono::steady_clock::now();
                    tools::estimate(m, c.light, c.p, c.n, static_cast<int>(n), cosine, next, e);
                    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
                    const long double err = static_cast<long double>(e) - c.exact;
                    std::printf("%s,%ld,%ld,%s,%s,%.17g,%.21Lg,%.17Lg,%.17Lg,%.1f\n", m.c_str(), n, r, c.id.c_str(),
                                c.category.c_str(), e, c.exact, err, err / c.exact, ns);
                }
    return std::fflush(stdout) == 0 ? 0 : 1;
}
