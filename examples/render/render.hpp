// rectsample-render: the direct-lighting integrator (Embree 3 + oneTBB).
#pragma once

#include "brdf.hpp"
#include "scene.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace rsr {

struct render_options {
    std::string method = "area";
    int width = 256, height = 256;
    int spp = 4;             ///< camera samples per pixel (jittered, box filter)
    int light_samples = 16;  ///< per light per shading point, stratified sqrt(N) x sqrt(N) where possible
    int camera = -1;         ///< index into scene::cameras, -1: the first (or framing the bounds)
    std::uint64_t seed = 0;
    int threads = 0;         ///< 0: all
    bool mis = false;
    brdf_model brdf = brdf_model::lambert;  ///< --brdf: lambert (default) or gltf (brdf.hpp)
    bool progress = false;   ///< draw a progress bar on stderr (after one second)
};

struct render_stats {
    double setup_s = 0, render_s = 0;           ///< wall clock: BVH build, image loop
    double render_cpu_s = 0;                    ///< process CPU time (user + system) of the image loop
    double light_sampling_s = 0, shading_s = 0, tracing_s = 0; ///< thread time (summed over threads)
    double thread_s = 0;                        ///< total thread time inside the image loop
    std::uint64_t camera_rays = 0, shadow_rays = 0, bsdf_rays = 0, shading_points = 0, light_samples = 0,
                  lights_culled = 0;
    int threads = 0, nx = 0, ny = 0;
    camera used_camera;  ///< the camera rendered from (the file's, or the one framing the bounds)
    float aspect = 0.f;  ///< the aspect ratio rendered with (the camera's, else width / height)
};

struct image {
    int width = 0, height = 0;
    std::vector<float> rgb;     ///< linear radiance, row 0 at the top
    std::vector<float> stderr_rgb;  ///< per-pixel standard error of the estimate
};

/// Render; throws std::runtime_error on an unknown or unavailable method.
image render(const scene& s, const render_options& opt, render_stats& stats);

/// The pseudo-method "exact-unoccluded": every hit's unoccluded direct lighting, computed
/// with analytic.hpp (no shadows, no rays towards lights): the test reference.
bool is_reference_method(const std::string& name);

}  // namespace rsr
