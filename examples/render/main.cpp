// rectsample-render: a glTF 2.0 direct-lighting renderer for rectangular lights.
//
//   rectsample-render SCENE -o OUT.exr [--method M] [--spp N] [--light-samples N]
//                     [--width W --height H] [--camera I] [--seed S] [--threads T] [--mis]
//
// Writes OUT.exr (linear), OUT.png (sRGB) and OUT.json (counts and timings), each to a
// temporary file first, renamed into place only when everything succeeded.
#include "image_io.hpp"
#include "methods.hpp"
#include "render.hpp"
#include "scene.hpp"

#include <chrono>
#include <cerrno>
#include <cmath>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

const char* const usage_options =
    "                      exact-unoccluded: unshadowed direct light, analytic (lambert) or by\n"
    "                      quadrature (gltf): the test reference\n"
    "  --spp N             camera samples per pixel, jittered, box filter (default 4)\n"
    "  --light-samples N   samples per light per shading point (default 16)\n"
    "  --width W --height H  image size (default 256 x 256)\n"
    "  --camera I          glTF camera index (default 0; none in the file: frame the bounds)\n"
    "  --seed S            random seed (default 0)\n"
    "  --threads T         worker threads (default: all)\n"
    "  --mis               add one BSDF sample per shading point, balance heuristic\n"
    "  --brdf B            lambert (default: base colour / pi) or gltf (glTF metallic-roughness:\n"
    "                      diffuse + GGX, metallicFactor / roughnessFactor / texture)\n"
    "  --exposure EV       PNG exposure in stops (default 0)\n"
    "  --stderr-out F.exr  also write the per-pixel standard error of the estimate\n"
    "  --no-png            do not write OUT.png\n"
    "  --quiet             no warnings, no progress bar\n"
    "  --list-methods      print the method names\n";

/// The usage text, the methods listed from the registry (rectsample/methods.hpp).
std::string usage_text() {
    std::string names;
    for (const auto& n : rsr::methods::all_names()) names += (names.empty() ? "" : "|") + n;
    return "usage: rectsample-render SCENE.gltf|SCENE.glb -o OUT.exr [options]\n"
           "  --method M          " + names + " (default area)\n" + usage_options;
}

struct cli_error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

long long parse_int(const std::string& opt, const char* s, long long lo, long long hi) {
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi)
        throw cli_error(opt + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + s + "'");
    return v;
}

double parse_double(const std::string& opt, const char* s) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !std::isfinite(v)) throw cli_error(opt + ": expected a number, got '" + s + "'");
    return v;
}

std::string vec_json(const rsr::v3& v) {
    std::ostringstream o;
    o.precision(9);
    o << "[" << v.x << ", " << v.y << ", " << v.z << "]";
    return o.str();
}

std::string json_escape(const std::string& s) {
    std::string o;
    for (const char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        if (c == '"' || c == '\\') {
            o += '\\';
            o += static_cast<char>(c);
        } else if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            o += buf;
        } else {
            o += static_cast<char>(c);
        }
    }
    return o;
}

std::string ends_stripped(const std::string& path, const std::string& ext) {
    if (path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0)
        return path.substr(0, path.size() - ext.size());
    return "";
}

}  // namespace

int main(int argc, char** argv) {
    using clock_type = std::chrono::steady_clock;
    const auto t_start = clock_type::now();
    rsr::render_options opt;
    std::string scene_path, out_path, stderr_path;
    float exposure = 0.f;
    bool png = true, quiet = false;
    try {
        std::vector<std::string> args(argv + 1, argv + argc);
        if (args.empty()) throw cli_error("no scene given");
        for (size_t i = 0; i < args.size(); ++i) {
            const std::string& a = args[i];
            auto value = [&]() -> const char* {
                if (i + 1 >= args.size()) throw cli_error(a + ": missing value");
                return argv[1 + ++i];
            };
            if (a == "-h" || a == "--help") {
                std::fputs(usage_text().c_str(), stdout);
                return 0;
            } else if (a == "--list-methods") {
                for (const auto& n : rsr::methods::all_names()) {
                    const std::string why = rsr::methods::unavailable_reason(n);
                    std::printf("%-16s %s\n", n.c_str(), why.empty() ? "available" : why.c_str());
                }
                return 0;
            } else if (a == "-o" || a == "--output") out_path = value();
            else if (a == "--method") opt.method = value();
            else if (a == "--spp") opt.spp = static_cast<int>(parse_int(a, value(), 1, 1 << 20));
            else if (a == "--light-samples") opt.light_samples = static_cast<int>(parse_int(a, value(), 1, 1 << 16));
            else if (a == "--width") opt.width = static_cast<int>(parse_int(a, value(), 1, 1 << 15));
            else if (a == "--height") opt.height = static_cast<int>(parse_int(a, value(), 1, 1 << 15));
            else if (a == "--camera") opt.camera = static_cast<int>(parse_int(a, value(), 0, 1 << 20));
            else if (a == "--seed") opt.seed = static_cast<std::uint64_t>(parse_int(a, value(), 0, INT64_MAX));
            else if (a == "--threads") opt.threads = static_cast<int>(parse_int(a, value(), 1, 4096));
            else if (a == "--mis") opt.mis = true;
            else if (a == "--brdf") {
                const std::string b = value();
                if (!rsr::parse_brdf(b, opt.brdf)) throw cli_error("--brdf: expected lambert or gltf, got '" + b + "'");
            }
            else if (a == "--exposure") exposure = static_cast<float>(parse_double(a, value()));
            else if (a == "--stderr-out") stderr_path = value();
            else if (a == "--no-png") png = false;
            else if (a == "--quiet") quiet = true;
            else if (!a.empty() && a[0] == '-') throw cli_error("unknown option " + a);
            else if (scene_path.empty()) scene_path = a;
            else throw cli_error("more than one scene given ('" + scene_path + "', '" + a + "')");
        }
        if (scene_path.empty()) throw cli_error("no scene given");
        if (out_path.empty()) throw cli_error("no output given (-o OUT.exr)");
        if (ends_stripped(out_path, ".exr").empty()) throw cli_error("-o " + out_path + ": the output must end in .exr");
        if (!stderr_path.empty() && ends_stripped(stderr_path, ".exr").empty())
            throw cli_error("--stderr-out " + stderr_path + ": must end in .exr");
        if (!rsr::is_reference_method(opt.method)) {
            const std::string why = rsr::methods::unavailable_reason(opt.method);
            if (!why.empty()) throw cli_error("--method " + opt.method + ": " + why);
            bool square = false;
            rsr::methods::dispatch(opt.method, [&](auto tag) { square = decltype(tag)::type::square_grid; });
            const int n = opt.light_samples, r = static_cast<int>(std::lround(std::sqrt(double(n))));
            if (square && r * r != n)
                throw cli_error("--method " + opt.method + " draws an n x n grid: --light-samples must be a square (" +
                                std::to_string(n) + " is not)");
        }
    } catch (const cli_error& e) {
        std::fprintf(stderr, "rectsample-render: %s\n%s", e.what(), usage_text().c_str());
        return 2;
    }

    const std::string stem = ends_stripped(out_path, ".exr");
    const std::string png_path = stem + ".png", json_path = stem + ".json";
    std::vector<std::pair<std::string, std::string>> pending;  // (tmp, final)
    auto cleanup = [&]() {
        for (const auto& p : pending) std::remove(p.first.c_str());
    };
    try {
        // fail before the (long) render if the output cannot be written
        {
            const std::string probe = rsr::temp_name(out_path) + ".probe";
            std::FILE* f = std::fopen(probe.c_str(), "wb");
            if (!f) throw std::runtime_error(out_path + ": cannot write there: " + std::strerror(errno));
            std::fclose(f);
            std::remove(probe.c_str());
        }
        const auto t_load = clock_type::now();
        rsr::load_options lopt;
        lopt.metallic_roughness = opt.brdf == rsr::brdf_model::gltf;  // (its texture only when shaded)
        rsr::scene s = rsr::load_gltf(scene_path, lopt);
        const double load_s = std::chrono::duration<double>(clock_type::now() - t_load).count();
        if (!quiet)
            for (const auto& w : s.warnings) std::fprintf(stderr, "rectsample-render: warning: %s\n", w.c_str());
        if (rsr::is_reference_method(opt.method) && !quiet)
            for (const auto& L : s.lights)
                if (!L.textured_triangles.empty())
                    std::fprintf(stderr, "rectsample-render: warning: %s: exact-unoccluded integrates constant radiance: "
                                 "the light's emissive texture is taken as 1\n", L.name.c_str());
        if (rsr::is_reference_method(opt.method) && !quiet && !s.mesh_emitters.empty())
            std::fprintf(stderr, "rectsample-render: warning: exact-unoccluded integrates rectangle lights only: "
                         "%zu emissive mesh(es) that are not rectangles are left out\n", s.mesh_emitters.size());
        if (s.lights.empty() && s.mesh_emitters.empty() && s.punctual_lights.empty() && !quiet)
            std::fprintf(stderr, "rectsample-render: warning: %s has no light: only emitters seen directly%s\n",
                         scene_path.c_str(), opt.mis ? " and through BSDF samples" : "");
        opt.progress = !quiet && ::isatty(2);
        rsr::render_stats st;
        const rsr::image img = rsr::render(s, opt, st);

        // write everything to temporaries, then rename into place
        auto stage = [&](const std::string& final_path) {
            pending.emplace_back(rsr::temp_name(final_path), final_path);
            return pending.back().first;
        };
        rsr::write_image(stage(out_path), img.width, img.height, img.rgb, 0.f);
        if (png) rsr::write_image(stage(png_path), img.width, img.height, img.rgb, exposure);
        if (!stderr_path.empty()) rsr::write_image(stage(stderr_path), img.width, img.height, img.stderr_rgb, 0.f);

        const double total_s = std::chrono::duration<double>(clock_type::now() - t_start).count();
        const double thread_s = st.thread_s > 0 ? st.thread_s : 1.0;
        std::ostringstream js;
        js.precision(9);
        js << "{\n"
           << "  \"scene\": \"" << json_escape(scene_path) << "\",\n"
           << "  \"output\": \"" << json_escape(out_path) << "\",\n"
           << "  \"method\": \"" << json_escape(opt.method) << "\",\n"
           << "  \"spp\": " << opt.spp << ",\n"
           << "  \"light_samples\": " << opt.light_samples << ",\n"
           << "  \"strata\": [" << st.nx << ", " << st.ny << "],\n"
           << "  \"mis\": " << (opt.mis ? "true" : "false") << ",\n"
           << "  \"brdf\": \"" << rsr::to_string(opt.brdf) << "\",\n"
           << "  \"seed\": " << opt.seed << ",\n"
           << "  \"width\": " << opt.width << ",\n"
           << "  \"height\": " << opt.height << ",\n"
           << "  \"camera\": " << opt.camera << ",\n"
           << "  \"camera_used\": {\"position\": " << vec_json(st.used_camera.position)
           << ", \"forward\": " << vec_json(st.used_camera.forward) << ", \"up\": " << vec_json(st.used_camera.up)
           << ", \"right\": " << vec_json(st.used_camera.right) << ", \"yfov\": " << st.used_camera.yfov
           << ", \"aspect\": " << st.aspect << ", \"xmag\": " << st.used_camera.xmag << ", \"ymag\": " << st.used_camera.ymag
           << "},\n"
           << "  \"threads\": " << st.threads << ",\n"
           << "  \"triangles\": " << s.triangles.size() << ",\n"
           << "  \"rect_lights\": " << s.lights.size() << ",\n"
           << "  \"emitters_not_rectangles\": " << s.emitters_not_rectangles << ",\n"
           << "  \"mesh_emitters\": " << s.mesh_emitters.size() << ",\n"
           << "  \"punctual_lights\": " << s.punctual_lights.size() << ",\n"
           << "  \"timings_s\": {\n"
           << "    \"setup\": " << (load_s + st.setup_s) << ",\n"
           << "    \"load\": " << load_s << ",\n"
           << "    \"bvh_build\": " << st.setup_s << ",\n"
           << "    \"render\": " << st.render_s << ",\n"
           << "    \"render_cpu\": " << st.render_cpu_s << ",\n"
           << "    \"light_sampling\": " << st.light_sampling_s << ",\n"
           << "    \"shading\": " << st.shading_s << ",\n"
           << "    \"tracing\": " << st.tracing_s << ",\n"
           << "    \"total\": " << total_s << ",\n"
           << "    \"note\": \"light_sampling (method setup + draws), shading (BSDF, weights, shadow-ray "
              "setup) and tracing (Embree calls) are thread-seconds summed over threads; fractions are of render wall "
              "time x threads\"\n"
           << "  },\n"
           << "  \"fractions\": {\"light_sampling\": " << st.light_sampling_s / thread_s
           << ", \"shading\": " << st.shading_s / thread_s << ", \"tracing\": " << st.tracing_s / thread_s
           << ", \"other\": " << std::max(0.0, 1.0 - (st.light_sampling_s + st.shading_s + st.tracing_s) / thread_s)
           << "},\n"
           << "  \"rays\": {\"camera\": " << st.camera_rays << ", \"shadow\": " << st.shadow_rays
           << ", \"bsdf\": " << st.bsdf_rays << ", \"total\": " << (st.camera_rays + st.shadow_rays + st.bsdf_rays)
           << "},\n"
           << "  \"shading_points\": " << st.shading_points << ",\n"
           << "  \"light_samples_drawn\": " << st.light_samples << ",\n"
           << "  \"lights_culled\": " << st.lights_culled << ",\n"
           << "  \"shadow_rays_per_s\": " << (st.render_s > 0 ? double(st.shadow_rays) / st.render_s : 0.0) << ",\n"
           << "  \"rays_per_s\": "
           << (st.render_s > 0 ? double(st.camera_rays + st.shadow_rays + st.bsdf_rays) / st.render_s : 0.0) << ",\n"
           << "  \"warnings\": [";
        for (size_t i = 0; i < s.warnings.size(); ++i)
            js << (i ? ", " : "") << "\"" << json_escape(s.warnings[i]) << "\"";
        js << "]\n}\n";
        rsr::write_text(stage(json_path), js.str());
        for (const auto& p : pending) rsr::commit_file(p.first, p.second);
        pending.clear();
        if (!quiet)
            std::fprintf(stderr, "rectsample-render: %s: %dx%d, %s, %" PRIu64 " shadow rays in %.3f s (%.1f M/s)\n",
                         out_path.c_str(), opt.width, opt.height, opt.method.c_str(), st.shadow_rays, st.render_s,
                         st.render_s > 0 ? double(st.shadow_rays) / st.render_s * 1e-6 : 0.0);
        return 0;
    } catch (const std::exception& e) {
        cleanup();
        std::fprintf(stderr, "rectsample-render: error: %s\n", e.what());
        return 1;
    }
}
