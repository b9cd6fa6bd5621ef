// A user's program: C++17, no flags, no other dependency.
#include <rectsample/analytic.hpp>
#include <rectsample/area.hpp>

#include <cmath>
#include <cstdio>

int main() {
    using namespace rectsample;
    const auto light = make_rect<float>({-0.5f, -0.5f, 1.0f}, {0, 1, 0}, {1, 0, 0});
    if (!light) return 1;
    const vec3<float> p{0, 0, 0};
    const area_sampler<float> s(light.value, p);
    double e = 0;
    const int n = 64;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const auto ls = s.sample({(i + 0.5f) / n, (j + 0.5f) / n});
            if (ls.valid) e += ls.wi.z / ls.pdf / (n * n);
        }
    const double exact = projected_solid_angle(rect_cast<double>(light.value), vec3<double>{0, 0, 0}, vec3<double>{0, 0, 1});
    std::printf("irradiance/L: %.6f exact %.6f\n", e, exact);
    return std::abs(e - exact) < 1e-3 * exact ? 0 : 1;
}
