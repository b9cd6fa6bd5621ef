// rectsample-estimate: for one configuration given on the command line, each method's
// estimate of the unoccluded irradiance (per unit radiance), its error against the exact value
// of analytic.hpp, and its time per sample.
#include "methods.hpp"

#include <rectsample/analytic.hpp>
#include <rectsample/testing/rng.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {
bool parse3(const char* s, rectsample::vec3<double>& v) {
    char tail = 0;
    return std::sscanf(s, "%lf,%lf,%lf%c", &v.x, &v.y, &v.z, &tail) == 3 && std::isfinite(v.x) && std::isfinite(v.y) &&
           std::isfinite(v.z);
}
void usage(std::FILE* f) {
    std::fprintf(f,
                 "usage: rectsample-estimate [--corner x,y,z] [--edge-x x,y,z] [--edge-y x,y,z] [--two-sided]\n"
                 "                           [--point x,y,z] [--normal x,y,z] [--samples N] [--repeats R] [--seed S]\n"
                 "Defaults: a 1x1 light at height 1 facing down (-z) and a receiver at the origin facing up.\n");
}
}  // namespace

int main(int argc, char** argv) {
    using namespace rectsample;
    vec3<double> corner{-0.5, -0.5, 1}, ex{0, 1, 0}, ey{1, 0, 0}, p{0.3, 0.1, 0}, n{0, 0, 1};
    bool two = false;
    long samples = 16, repeats = 2000, seed = 1;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool has = i + 1 < argc;
        bool ok = true;
        if (a == "--corner" && has) ok = parse3(argv[++i], corner);
        else if (a == "--edge-x" && has) ok = parse3(argv[++i], ex);
        else if (a == "--edge-y" && has) ok = parse3(argv[++i], ey);
        else if (a == "--point" && has) ok = parse3(argv[++i], p);
        else if (a == "--normal" && has) ok = parse3(argv[++i], n);
        else if (a == "--two-sided") two = true;
        else if (a == "--samples" && has) ok = (samples = std::strtol(argv[++i], nullptr, 10)) > 0 && samples <= 1 << 20;
        else if (a == "--repeats" && has) ok = (repeats = std::strtol(argv[++i], nullptr, 10)) > 0;
        else if (a == "--seed" && has) ok = (seed = std::strtol(argv[++i], nullptr, 10)) >= 0;
        else if (a == "--help" || a == "-h") { usage(stdout); return 0; }
        else ok = false;
        if (!ok) {
            std::fprintf(stderr, "rectsample-estimate: bad argument %s\n", a.c_str());
            usage(stderr);
            return 2;
        }
    }
    const auto lr = make_rect(corner, ex, ey, two ? sidedness::two_sided : sidedness::one_sided);
    if (!lr) {
        std::fprintf(stderr, "rectsample-estimate: invalid light: %s\n", lr.message());
        return 2;
    }
    if (!(length(n) > 0)) {
        std::fprintf(stderr, "rectsample-estimate: the receiver normal must be non-zero\n");
        return 2;
    }
    n = normalize(n);
    const long double exact = projected_solid_angle(rect_cast<long double>(lr.value), vec_cast<long double>(p), vec_cast<long double>(n));
    const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(samples))));
    const bool square = side * side == samples;
    std::printf("light: corner (%g, %g, %g), edges (%g, %g, %g) x (%g, %g, %g), %s\n", corner.x, corner.y, corner.z, ex.x,
                ex.y, ex.z, ey.x, ey.y, ey.z, two ? "two-sided" : "one-sided");
    std::printf("point (%g, %g, %g), normal (%g, %g, %g); exact irradiance / L = %.9Lg\n", p.x, p.y, p.z, n.x, n.y, n.z, exact);
    std::printf("%ld samples per estimate (%s), %ld estimates per method\n\n", samples,
                square ? "stratified" : "independent", repeats);
    std::printf("%-16s %16s %12s %12s %12s %12s\n", "method", "mean estimate", "rel. bias", "rel. RMSE", "ns/sample", "vs area");
    double area_ns = 0;
    for (const std::string& name : tools::method_names()) {
        testing::pcg32 g(static_cast<std::uint64_t>(seed));
        auto next = [&] { return vec2<float>{g.next_float(), g.next_float()}; };
        const vec3<float> nf = vec_cast<float>(n);
        auto cosine = [&](const vec3<float>& w) { return std::max(0.0f, dot(w, nf)); };
        const rect<float> lf = rect_cast<float>(lr.value);
        const vec3<float> pf = vec_cast<float>(p);
        double sum = 0, sum2 = 0;
        const auto t0 = std::chrono::steady_clock::now();
        for (long r = 0; r < repeats; ++r) {
            double e = 0;
            tools::estimate(name, lf, pf, nf, static_cast<int>(samples), cosine, next, e);
            sum += e;
            sum2 += e * e;
        }
        const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() /
                          static_cast<double>(repeats * samples);
        if (name == "area") area_ns = ns;
        const double mean = sum / static_cast<double>(repeats);
        const double ex_d = static_cast<double>(exact);
        const double mse = sum2 / static_cast<double>(repeats) - 2 * mean * ex_d + ex_d * ex_d;
        std::printf("%-16s %16.9g %12.3e %12.3e %12.1f %11.2fx\n", name.c_str(), mean, ex_d > 0 ? mean / ex_d - 1 : mean,
                    ex_d > 0 ? std::sqrt(std::max(0.0, mse)) / ex_d : std::sqrt(std::max(0.0, mse)), ns,
                    area_ns > 0 ? ns / area_ns : 0.0);
    }
    return 0;
}
