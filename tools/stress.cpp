// rectsample-stress: run the stress bank on one method and print the count of every failure
// kind of stress-bank.md, as a markdown table or JSON. Exits 1 on any hard failure (NaN, Inf,
// negative pdf, NaN point, point off the rectangle), 2 on a usage error.
#include "methods.hpp"

#include <rectsample/testing/checks.hpp>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace {
void usage(std::FILE* out) {
    std::fprintf(out,
                 "usage: rectsample-stress [--method M] [--precision float|double] [--category C|all|extended|precision]\n"
                 "                         [--count N] [--samples-per-config K] [--bias-configs B] [--seed S]\n"
                 "                         [--axis-aligned] [--json] | --list-methods\n"
                 "  M: ");
    for (const auto& m : rectsample::tools::method_names()) std::fprintf(out, "%s ", m.c_str());
    std::fprintf(out,
                 "\n  C: typical glancing-outside glancing-over tiny huge (all: these five, the stress bank)\n"
                 "     elongated near-edge far far-grazing mixed (extended: these five, beyond the bank)\n"
                 "     over-interior vast (precision: these two, where the inputs' rounding decides)\n"
                 "  N: samples per category (default 1000000), drawn K per configuration (default 500)\n"
                 "  --axis-aligned: every light in a plane z = const with edges along x and y (an exact frame)\n");
}
bool parse_count(const char* s, long long& out) {
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    if (end == s || *end != '\0' || !(v >= 1) || v > 1e10) return false;
    out = static_cast<long long>(v);
    return true;
}
}  // namespace

int main(int argc, char** argv) {
    using namespace rectsample::testing;
    std::string method = "area", precision = "float", cat = "all";
    long long count = 1000000, per = 500, bias_configs = 48, seed = 1;
    bool json = false, axis_aligned = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> const char* {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "rectsample-stress: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        auto number = [&](long long& out) {
            const char* v = next();
            if (!parse_count(v, out)) {
                std::fprintf(stderr, "rectsample-stress: %s: not a positive number: %s\n", a.c_str(), v);
                std::exit(2);
            }
        };
        if (a == "--method") method = next();
        else if (a == "--precision") precision = next();
        else if (a == "--category") cat = next();
        else if (a == "--count") number(count);
        else if (a == "--samples-per-config") number(per);
        else if (a == "--bias-configs") number(bias_configs);
        else if (a == "--seed") number(seed);
        else if (a == "--json") json = true;
        else if (a == "--axis-aligned") axis_aligned = true;
        else if (a == "--help" || a == "-h") { usage(stdout); return 0; }
        else if (a == "--list-methods") {  // the registry's names, one per line (for scripts)
            for (const auto& m : rectsample::tools::method_names()) std::printf("%s\n", m.c_str());
            return 0;
        }
        else { std::fprintf(stderr, "rectsample-stress: unknown argument %s\n", a.c_str()); usage(stderr); return 2; }
    }
    std::vector<category> cats;
    if (cat == "all") cats.assign(all_categories.begin(), all_categories.end());
    else if (cat == "extended") cats.assign(extended_categories.begin(), extended_categories.end());
    else if (cat == "precision") cats.assign(precision_categories.begin(), precision_categories.end());
    else {
        category c;
        if (!parse_category(cat, c)) { std::fprintf(stderr, "rectsample-stress: unknown category %s\n", cat.c_str()); return 2; }
        cats.push_back(c);
    }
    if (precision != "float" && precision != "double") {
        std::fprintf(stderr, "rectsample-stress: --precision must be float or double\n");
        return 2;
    }
    stress_options opt;
    opt.samples = static_cast<int>(std::min<long long>(per, count));
    opt.configs = static_cast<int>((count + opt.samples - 1) / opt.samples);
    opt.bias_configs = static_cast<int>(bias_configs);
    opt.seed = static_cast<std::uint64_t>(seed);
    opt.axis_aligned = axis_aligned;
    std::vector<stress_report> reports;
    const bool known = rectsample::tools::with_method(method, [&](const auto& adapter) {
        for (category c : cats)
            reports.push_back(precision == "float" ? run_stress<float>(adapter, c, opt) : run_stress<double>(adapter, c, opt));
    });
    if (!known) {
        std::fprintf(stderr, "rectsample-stress: unknown method %s\n", method.c_str());
        usage(stderr);
        return 2;
    }
    long long hard = 0;
    for (const auto& r : reports) hard += r.hard_failures();
    if (json) {
        std::cout << "[";
        for (std::size_t i = 0; i < reports.size(); ++i) std::cout << (i ? ",\n " : "") << format_json(reports[i]);
        std::cout << "]\n";
    } else {
        std::cout << "rectsample-stress --method " << method << " --precision " << precision << " (" << opt.configs
                  << " configurations x " << opt.samples << " samples per category, seed " << seed
                  << (axis_aligned ? ", axis-aligned lights" : "") << ")\n\n"
                  << format_table(reports.data(), reports.size());
        std::cout << (hard ? "\nHARD FAILURES: " + std::to_string(hard) + "\n" : "\nno hard failures\n");
    }
    return hard ? 1 : 0;
}
