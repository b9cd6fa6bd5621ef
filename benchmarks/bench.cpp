// rectsample-bench: per-sample cost of every method x operation x category x precision, with
// the area baseline in the same run, and a closing table of ratios to area.
//   rectsample-bench [--methods a,b,...] [--categories c,...] [google benchmark flags]
// --benchmark_format=json puts Google Benchmark's JSON on stdout and the ratio table on
// stderr; the context (JSON "context", the console header) names the processor (cpu_model).
// --methods also takes sr-floor, sr-floor-plain and as-floor (only when named): the cost floors
// of dev/floor.hpp (a development instrument).
#include "dev/floor.hpp"
#include "methods.hpp"

#include <rectsample/testing/benchmark.hpp>
#ifdef RECTSAMPLE_BENCH_SIMD
#include <rectsample/simd.hpp>
#endif

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {
using namespace rectsample;
using namespace rectsample::testing;

// Records the real time per sample of every run (medians over repetitions are taken at the end)
// and hands every report on to the display reporter --benchmark_format asked for.
class ratio_reporter : public benchmark::BenchmarkReporter {
public:
    explicit ratio_reporter(benchmark::BenchmarkReporter& display) : display_(display) {}
    std::map<std::string, std::vector<double>> ns;
    bool ReportContext(const Context& c) override { return display_.ReportContext(c); }
    void Finalize() override { display_.Finalize(); }
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& r : runs) {
            if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
            const std::string name = r.benchmark_name();
            const std::string base = name.substr(0, name.find("/repeats"));
            const auto it = items_per_iteration().find(base);
            if (it == items_per_iteration().end()) continue;
            const double ns_iter = r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit) * 1e9;
            ns[base].push_back(ns_iter / it->second);
        }
        display_.ReportRuns(runs);
    }

private:
    benchmark::BenchmarkReporter& display_;
};

/// The processor's name as the system reports it (/proc/cpuinfo), for the context of every output.
std::string cpu_model() {
    std::ifstream f("/proc/cpuinfo");
    for (std::string line; std::getline(f, line);)
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
        }
    return "unknown";
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string item; std::getline(ss, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

// floor.hpp's textbook maps, for their sample1, sample16 and pdf rows (not methods of the tools).
template <template <class> class Floor>
struct floor_adapter {
    static constexpr bool has_inverse = false;
    template <class Compute, class Target = Compute>
    Floor<Compute> make(const rect<Compute>& light, const vec3<Compute>& p, const vec3<Compute>&) const {
        return Floor<Compute>(light, p);
    }
};
// (aliases with exactly one parameter: clang 14 takes no defaulted extra one for a template template parameter)
template <class T> using sr_floor = bench::sr_floor_sampler<T, false>;
struct sr_floor_adapter : floor_adapter<sr_floor> {
    static constexpr const char* name = "sr-floor";
};
template <class T> using sr_floor_plain = bench::sr_floor_sampler<T, true>;
struct sr_floor_plain_adapter : floor_adapter<sr_floor_plain> {
    static constexpr const char* name = "sr-floor-plain";
};
struct as_floor_adapter : floor_adapter<bench::as_floor_sampler> {
    static constexpr const char* name = "as-floor";
};
template <class Adapter>
void register_floor(const std::vector<category>& cats) {
    for (category c : cats) {
        const bench_bank<float> bf = make_bench_bank<float>(c, 4096);
        const bench_bank<double> bd = make_bench_bank<double>(c, 4096);
        for (bench_op op : {bench_op::sample1, bench_op::sample16, bench_op::pdf}) {
            register_benchmark(Adapter{}, bf, c, op, "float");
            register_benchmark(Adapter{}, bd, c, op, "double");
        }
    }
}

#ifdef RECTSAMPLE_BENCH_SIMD
// One shading point per lane: a sampler on std::experimental::native_simd<float>.
using P = std::experimental::native_simd<float>;
template <class Sampler>
void register_simd(const char* method, category c) {
    const bench_bank<float> b = make_bench_bank<float>(c, 4096);
    const std::size_t W = P::size(), n = b.size() / W;
    std::vector<rect<P>> lights;
    std::vector<vec3<P>> pts;
    std::vector<vec2<P>> us;
    for (std::size_t i = 0; i < n; ++i) {
        lights.push_back(rect_cast<P>(b.lights[i * W]));  // lane 0's light for the packet
        vec3<P> p{};
        vec2<P> u{};
        for (std::size_t l = 0; l < W; ++l) {
            p.x[l] = b.points[i * W + l].x;
            p.y[l] = b.points[i * W + l].y;
            p.z[l] = b.points[i * W + l].z;
            u.x[l] = b.u[i * W + l].x;
            u.y[l] = b.u[i * W + l].y;
        }
        pts.push_back(p);
        us.push_back(u);
    }
    const std::string name = std::string(method) + "/sample1-simd" + std::to_string(W) + "/" + to_string(c) + "/float";
    items_per_iteration()[name] = static_cast<double>(n * W);
    const auto items = static_cast<std::int64_t>(n * W);
    benchmark::RegisterBenchmark(name.c_str(), [lights, pts, us, n, items](benchmark::State& state) {
        for (auto _ : state)
            for (std::size_t i = 0; i < n; ++i) {
                const Sampler s(lights[i], pts[i]);
                const auto ls = s.sample(us[i]);
                benchmark::DoNotOptimize(ls);
            }
        state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * items);
    });
}
#endif
}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> methods = rectsample::tools::method_names(), cats;
    for (auto c : all_categories) cats.push_back(to_string(c));
    std::vector<char*> rest{argv[0]};
    std::string format = "console";
    for (int i = 1; i < argc; ++i) {
        if (!std::strncmp(argv[i], "--methods=", 10)) methods = split(argv[i] + 10);
        else if (!std::strncmp(argv[i], "--categories=", 13)) cats = split(argv[i] + 13);
        else {
            if (!std::strncmp(argv[i], "--benchmark_format=", 19)) format = argv[i] + 19;
            rest.push_back(argv[i]);
        }
    }
    if (format != "console" && format != "json") {
        std::fprintf(stderr, "rectsample-bench: --benchmark_format must be console or json\n");
        return 2;
    }
    if (std::find(methods.begin(), methods.end(), "area") == methods.end()) methods.insert(methods.begin(), "area");
    std::vector<category> cs;
    for (const std::string& cn : cats) {
        category c;
        if (!parse_category(cn, c)) {
            std::fprintf(stderr, "rectsample-bench: unknown category %s\n", cn.c_str());
            return 2;
        }
        cs.push_back(c);
    }
    for (const std::string& m : methods)
        if (m == "sr-floor") register_floor<sr_floor_adapter>(cs);
        else if (m == "sr-floor-plain") register_floor<sr_floor_plain_adapter>(cs);
        else if (m == "as-floor") register_floor<as_floor_adapter>(cs);
        else if (!rectsample::tools::with_method(m, [&](const auto& adapter) { register_all(adapter, cs); })) {
            std::fprintf(stderr, "rectsample-bench: unknown method %s\n", m.c_str());
            return 2;
        }
#ifdef RECTSAMPLE_BENCH_SIMD
    for (category c : cs) {
        register_simd<area_sampler<P>>("area", c);
        if (std::find(methods.begin(), methods.end(), "sr") != methods.end()) register_simd<sr_sampler<P>>("sr", c);
        if (std::find(methods.begin(), methods.end(), "as-progressive") != methods.end())
            register_simd<as_progressive_sampler<P>>("as-progressive", c);
    }
#endif
    int rargc = static_cast<int>(rest.size());
    benchmark::Initialize(&rargc, rest.data());
    benchmark::AddCustomContext("cpu_model", cpu_model());
    std::unique_ptr<benchmark::BenchmarkReporter> display;
    if (format == "json") display = std::make_unique<benchmark::JSONReporter>();
    else display = std::make_unique<benchmark::ConsoleReporter>();
    ratio_reporter rep(*display);
    benchmark::RunSpecifiedBenchmarks(&rep);
    // ratio table: every row against area/<same operation>/<category>/<precision>; on stdout after
    // the console table, on stderr when stdout carries JSON
    std::FILE* out = format == "console" ? stdout : stderr;
    std::fprintf(out, "\n| benchmark | ns/sample | ratio to area |\n|---|---|---|\n");
    for (const auto& [name, v] : rep.ns) {
        const double t = median(v);
        const auto p1 = name.find('/'), p2 = name.find('/', p1 + 1);
        std::string op = name.substr(p1 + 1, p2 - p1 - 1);
        if (op.rfind("sample1-simd", 0) == 0) op = "sample1";
        if (op == "batch16") op = "sample16";  // 16 samples per point either way
        const std::string base = "area/" + op + name.substr(p2);
        const auto it = rep.ns.find(base);
        if (it != rep.ns.end()) std::fprintf(out, "| %s | %.2f | %.2fx |\n", name.c_str(), t, t / median(it->second));
        else std::fprintf(out, "| %s | %.2f | - |\n", name.c_str(), t);
    }
    benchmark::Shutdown();
    return 0;
}
