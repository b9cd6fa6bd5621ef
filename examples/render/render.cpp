// rectsample-render: the image loop. oneTBB over 16x16 tiles, each pixel's random sequence
// depending only on (seed, pixel), so images do not depend on threads or scheduling; each
// camera sample's first hit gets its emitted radiance plus the integrator's direct lighting.
// Also the counts and timings of render_stats, and the choice of camera and method.
#include "render.hpp"

#include "embree_scene.hpp"
#include "integrator.hpp"
#include "methods.hpp"
#include "progress.hpp"
#include "reference_integrator.hpp"
#include "rng.hpp"
#include "tick_clock.hpp"

#include <rectsample/stratify.hpp>

#include <tbb/blocked_range2d.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include <sys/resource.h>

namespace rsr {

namespace {

template <class I>
image run(const scene& s, const render_options& opt, const embree_scene& es, const camera& cam, render_stats& out) {
    const I in(s, opt, es, cam);
    image img;
    img.width = opt.width;
    img.height = opt.height;
    const size_t npix = static_cast<size_t>(opt.width) * static_cast<size_t>(opt.height);
    img.rgb.assign(npix * 3, 0.f);
    img.stderr_rgb.assign(npix * 3, 0.f);
    tbb::enumerable_thread_specific<thread_stats> tstats;
    tbb::enumerable_thread_specific<typename I::scratch> tscratch([&]() { return in.new_scratch(); });
    constexpr int tile = 16;
    const int tiles_x = (opt.width + tile - 1) / tile, tiles_y = (opt.height + tile - 1) / tile;
    std::atomic<int> tiles_done{0};
    auto cpu_seconds = []() {
        rusage ru{};
        getrusage(RUSAGE_SELF, &ru);
        return double(ru.ru_utime.tv_sec) + double(ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    };
    // the worker threads are started before the clock: thread creation is not rendering
    const int threads = opt.threads > 0 ? opt.threads : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(threads);
    arena.initialize();
    arena.execute([&]() {
        tbb::parallel_for(0, threads, [&](int) { (void)tstats.local(); (void)tscratch.local(); });
    });
    const double cpu0 = cpu_seconds();
    const auto start = clock_type::now();
    const std::uint64_t tick0 = ticks();

    progress_bar bar(opt.progress, tiles_x * tiles_y, tiles_done, start);

    auto body = [&](const tbb::blocked_range2d<int>& r) {
        thread_stats& st = tstats.local();
        auto& sc = tscratch.local();
        for (int ty = r.rows().begin(); ty != r.rows().end(); ++ty)
            for (int tx = r.cols().begin(); tx != r.cols().end(); ++tx) {
                for (int y = ty * tile; y < std::min(opt.height, (ty + 1) * tile); ++y)
                    for (int x = tx * tile; x < std::min(opt.width, (tx + 1) * tile); ++x) {
                        const std::uint64_t pix = static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(opt.width) +
                                                  static_cast<std::uint64_t>(x);
                        pixel_rng cam_rng(opt.seed, pix, 1), light_rng(opt.seed, pix, 2);
                        double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
                        for (int k = 0; k < opt.spp; ++k) {
                            v3 org, dir;
                            in.camera_ray(x, y, cam_rng.uniform2(), org, dir);
                            ++st.camera_rays;
                            hit_info h;
                            v3 L{0.f, 0.f, 0.f};
                            if (in.intersect(org, dir, std::numeric_limits<float>::infinity(), h, st)) {
                                ++st.shading_points;
                                L = emitted(s, h) + in.direct(h, light_rng, sc, st);
                            }
                            const double c[3] = {L.x, L.y, L.z};
                            for (int ch = 0; ch < 3; ++ch) {
                                sum[ch] += c[ch];
                                sum2[ch] += c[ch] * c[ch];
                            }
                        }
                        const double n = opt.spp;
                        for (int ch = 0; ch < 3; ++ch) {
                            const double mean = sum[ch] / n;
                            const double var = n > 1 ? std::max(0.0, (sum2[ch] - n * mean * mean) / (n - 1)) : 0.0;
                            img.rgb[pix * 3 + static_cast<size_t>(ch)] = static_cast<float>(mean);
                            img.stderr_rgb[pix * 3 + static_cast<size_t>(ch)] = static_cast<float>(std::sqrt(var / n));
                        }
                    }
                tiles_done.fetch_add(1);
            }
    };
    arena.execute([&]() { tbb::parallel_for(tbb::blocked_range2d<int>(0, tiles_y, 1, 0, tiles_x, 1), body); });
    const double wall = std::chrono::duration<double>(clock_type::now() - start).count();
    const std::uint64_t tick_span = ticks() - tick0;
    bar.finish();
    // convert ticks to seconds with the wall clock of the whole loop
    const double sec_per_tick = tick_span > 0 ? wall / static_cast<double>(tick_span) : 0.0;
    out.render_s = wall;
    out.render_cpu_s = cpu_seconds() - cpu0;
    out.threads = threads;
    out.thread_s = wall * threads;
    out.nx = in.nx;
    out.ny = in.ny;
    for (const thread_stats& st : tstats) {
        out.camera_rays += st.camera_rays;
        out.shadow_rays += st.shadow_rays;
        out.bsdf_rays += st.bsdf_rays;
        out.shading_points += st.shading_points;
        out.light_samples += st.light_samples;
        out.lights_culled += st.lights_culled;
        out.light_sampling_s += static_cast<double>(st.sampling_ticks) * sec_per_tick;
        out.shading_s += static_cast<double>(st.shading_ticks) * sec_per_tick;
        out.tracing_s += static_cast<double>(st.tracing_ticks) * sec_per_tick;
    }
    return img;
}

}  // namespace

bool is_reference_method(const std::string& name) { return name == "exact-unoccluded"; }

image render(const scene& s, const render_options& opt, render_stats& stats) {
    if (opt.width <= 0 || opt.height <= 0 || opt.spp <= 0 || opt.light_samples <= 0)
        throw std::runtime_error("image size, --spp and --light-samples must be positive");
    camera cam;
    if (opt.camera >= 0) {
        if (static_cast<size_t>(opt.camera) >= s.cameras.size())
            throw std::runtime_error("--camera " + std::to_string(opt.camera) + ": the scene has " +
                                     std::to_string(s.cameras.size()) + " camera(s)");
        cam = s.cameras[static_cast<size_t>(opt.camera)];
    } else if (!s.cameras.empty()) {
        cam = s.cameras[0];
    } else {
        cam = frame_bounds(s, float(opt.width) / float(opt.height));
    }
    stats.used_camera = cam;
    stats.aspect = render_aspect(cam, opt);
    const auto t0 = clock_type::now();
    const embree_scene es(s);
    stats.setup_s = std::chrono::duration<double>(clock_type::now() - t0).count();
    if (is_reference_method(opt.method)) return run<reference_integrator>(s, opt, es, cam, stats);
    image img;
    const bool found = methods::dispatch(opt.method, [&](auto tag) {
        using M = typename decltype(tag)::type;
        const rectsample::strata_grid g = rectsample::strata_grid::for_count(opt.light_samples);
        if (M::square_grid && g.nx != g.ny)
            throw std::runtime_error("--method " + opt.method + " draws an n x n grid: --light-samples must be a square (" +
                                     std::to_string(opt.light_samples) + " is not)");
        img = run<integrator<M>>(s, opt, es, cam, stats);
    });
    if (!found) {
        const std::string why = methods::unavailable_reason(opt.method);
        throw std::runtime_error("--method " + opt.method + ": " + why);
    }
    return img;
}

}  // namespace rsr
