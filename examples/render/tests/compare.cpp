// rectsample-render-compare: the image checks of the renderer's tests.
//
//   compare same A.exr B.exr
//       every pixel identical (bitwise)
//   compare agree A.exr A_err.exr B.exr B_err.exr [max_outlier_fraction]
//       A and B estimate the same image: per pixel z = |A - B| / sqrt(eA^2 + eB^2) with the
//       renderer's per-pixel standard errors ("-" for a noise-free reference). Fails if more
//       than max_outlier_fraction (default 0.01) of the pixel channels have z > 4, if any has
//       z > 10, or if the image means differ by more than 4 standard errors of the mean.
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {
bool load(const std::string& path, std::vector<float>& px, int& w, int& h) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        std::fprintf(stderr, "compare: cannot open %s: %s\n", path.c_str(), OIIO::geterror().c_str());
        return false;
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.nchannels < 3) {
        std::fprintf(stderr, "compare: %s has fewer than 3 channels\n", path.c_str());
        return false;
    }
    w = spec.width;
    h = spec.height;
    std::vector<float> all(static_cast<size_t>(w) * static_cast<size_t>(h) * static_cast<size_t>(spec.nchannels));
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data())) {
        std::fprintf(stderr, "compare: cannot read %s\n", path.c_str());
        return false;
    }
    px.resize(static_cast<size_t>(w) * static_cast<size_t>(h) * 3);
    for (size_t i = 0; i < static_cast<size_t>(w) * static_cast<size_t>(h); ++i)
        for (size_t c = 0; c < 3; ++c) px[i * 3 + c] = all[i * static_cast<size_t>(spec.nchannels) + c];
    return true;
}
/// Two images of the same size (2: unreadable, 1: sizes differ, 0: loaded).
int load_pair(const char* pa, const char* pb, std::vector<float>& a, std::vector<float>& b) {
    int wa, ha, wb, hb;
    if (!load(pa, a, wa, ha) || !load(pb, b, wb, hb)) return 2;
    if (wa != wb || ha != hb) {
        std::fprintf(stderr, "compare: sizes differ\n");
        return 1;
    }
    return 0;
}
}  // namespace

int main(int argc, char** argv) {
    if (argc >= 4 && std::strcmp(argv[1], "same") == 0) {
        std::vector<float> a, b;
        if (const int rc = load_pair(argv[2], argv[3], a, b)) return rc;
        size_t diff = 0;
        for (size_t i = 0; i < a.size(); ++i)
            if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0) ++diff;
        std::printf("%zu of %zu values differ\n", diff, a.size());
        return diff == 0 ? 0 : 1;
    }
    if (argc >= 6 && std::strcmp(argv[1], "agree") == 0) {
        const double max_frac = argc >= 7 ? std::atof(argv[6]) : 0.01;
        std::vector<float> a, ea, b, eb;
        int w, h, w2, h2;
        if (!load(argv[2], a, w, h) || !load(argv[4], b, w2, h2)) return 2;
        if (w != w2 || h != h2) {
            std::fprintf(stderr, "compare: sizes differ\n");
            return 1;
        }
        if (std::strcmp(argv[3], "-") != 0 && !load(argv[3], ea, w2, h2)) return 2;
        if (std::strcmp(argv[5], "-") != 0 && !load(argv[5], eb, w2, h2)) return 2;
        if (ea.empty()) ea.assign(a.size(), 0.f);
        if (eb.empty()) eb.assign(b.size(), 0.f);
        size_t out4 = 0, out10 = 0, nonfinite = 0;
        double zmax = 0, sum_d = 0, sum_var = 0, sum_a = 0;
        for (size_t i = 0; i < a.size(); ++i) {
            if (!std::isfinite(a[i]) || !std::isfinite(b[i]) || !std::isfinite(ea[i]) || !std::isfinite(eb[i])) {
                ++nonfinite;
                continue;
            }
            const double d = double(a[i]) - double(b[i]);
            const double var = double(ea[i]) * ea[i] + double(eb[i]) * eb[i];
            // floor: float rounding of the values themselves
            const double floor_sd = 1e-5 * (std::abs(a[i]) + std::abs(b[i])) + 1e-7;
            const double z = std::abs(d) / std::sqrt(var + floor_sd * floor_sd);
            if (z > 4) ++out4;
            if (z > 10) ++out10;
            zmax = std::max(zmax, z);
            sum_d += d;
            sum_var += var;
            sum_a += a[i];
        }
        const double n = double(a.size());
        const double z_mean = std::abs(sum_d) / std::sqrt(sum_var + 1e-30);
        std::printf("pixels %dx%d: mean A %.6g, mean(A-B) %.3g (%.2f sigma), z>4: %zu (%.4f%%), z>10: %zu, max z %.2f, "
                    "non-finite %zu\n",
                    w, h, sum_a / n, sum_d / n, z_mean, out4, 100.0 * double(out4) / n, out10, zmax, nonfinite);
        const bool ok = nonfinite == 0 && out10 == 0 && double(out4) <= max_frac * n && z_mean <= 4.0;
        std::printf("%s\n", ok ? "agree" : "DISAGREE");
        return ok ? 0 : 1;
    }
    if (argc >= 4 && std::strcmp(argv[1], "close") == 0) {  // noise-free images equal up to float rounding
        const double rel = argc >= 5 ? std::atof(argv[4]) : 1e-5;
        std::vector<float> a, b;
        if (const int rc = load_pair(argv[2], argv[3], a, b)) return rc;
        size_t bad = 0;
        double worst = 0;
        for (size_t i = 0; i < a.size(); ++i) {
            const double d = std::abs(double(a[i]) - double(b[i])), tol = rel * (std::abs(a[i]) + std::abs(b[i])) + 1e-30;
            if (!(d <= tol)) ++bad;  // also counts NaN
            worst = std::max(worst, d / tol * rel);
        }
        std::printf("%zu of %zu values differ by more than %.1e relative (worst %.3g)\n", bad, a.size(), rel, worst);
        return bad == 0 ? 0 : 1;
    }
    if (argc >= 5 && std::strcmp(argv[1], "pixel") == 0) {  // compare pixel IMG X Y: print one pixel
        std::vector<float> a;
        int w, h;
        if (!load(argv[2], a, w, h)) return 2;
        const int x = std::atoi(argv[3]), y = std::atoi(argv[4]);
        if (x < 0 || y < 0 || x >= w || y >= h) return 2;
        const size_t i = (static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)) * 3;
        std::printf("%.9g %.9g %.9g\n", a[i], a[i + 1], a[i + 2]);
        return 0;
    }
    std::fprintf(stderr, "usage: compare same A.exr B.exr | compare close A.exr B.exr [rel] | compare agree A.exr A_err.exr B.exr B_err.exr [frac]\n");
    return 2;
}
