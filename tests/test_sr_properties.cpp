// The full property suite (every check, every stress category) on the spherical-rectangle samplers.
#include <catch2/catch.hpp>

#include <rectsample/testing/adapters.hpp>
#include <rectsample/testing/catch2.hpp>

using namespace rectsample;
using namespace rectsample::testing;


TEST_CASE("sr passes every property check (double)", "[sr][properties]") { require_properties<double>(sr_adapter{}); }
// invert(wi, uv) in float: at most the 0.01% of the round trips off by > 1e-3 where the
// sample's own wi and uv fix u (rectsample-stress: 0 of 1e6 per category for sr, 4 for sr-cos
// in glancing-over with g++; the allowance covers another compiler's rounding of the same cases)
static expectations float_uv_inverse() {
    expectations e = float_direction_limits();
    e.inverse_uv_off_1e3 = 1e-4;
    return e;
}
TEST_CASE("sr passes every property check (float)", "[sr][properties]") {
    require_properties<float>(sr_adapter{}, float_uv_inverse());
}
// sr-cos's pdf by direction inverts SR and then the warp: under a grazing point SR's inverse
// is ill-conditioned at the light's far edges (a sliver of u covers them), so pdf(direction)
// agrees with the sample's pdf to ~1e-6 there rather than to rounding; what MIS notices
// (> 1e-3) must not happen.
static expectations cos_expectations(bool is_float) {
    expectations e = is_float ? float_uv_inverse() : expectations{};
    e.pdf_dir_mismatch = 1.0;
    if (!is_float) e.pdf_dir_off_1e3 = 1e-4;
    return e;
}
TEST_CASE("sr-cos passes every property check (double)", "[sr][properties]") {
    require_properties<double>(sr_cos_adapter{}, cos_expectations(false));
}
TEST_CASE("sr-cos passes every property check (float)", "[sr][properties]") {
    require_properties<float>(sr_cos_adapter{}, cos_expectations(true));
}
TEST_CASE("sr-nofix (the textbook map): finite everywhere, its failures counted", "[sr][properties]") {
    // the memo's "Mdist 4": kept to show what the fixes do; it must still never produce NaN/Inf
    for (category c : all_categories) {
        const stress_report r = run_stress<float>(sr_nofix_adapter{}, c);
        std::cout << "[sr-nofix float " << r.category << "] " << r.samples << " samples: off-rectangle " << r.off_rect
                  << ", pdf off > 1e-2 " << r.pdf_off_1e2 << ", point off map " << r.map_off_1e3 << "\n";
        INFO(format_table(&r, 1));
        REQUIRE(r.nan_pdf + r.inf_pdf + r.negative_pdf + r.nan_point == 0);
    }
}

// Beyond the bank (docs/testing.md): points near the line of an edge. With axis-aligned lights
// (a frame every precision holds exactly) the float pdf and map must be as exact as in the bank;
// before the triangle denominators were regrouped near edge lines, 0.58% of the float samples
// had a pdf off by > 1e-2 (Omega off by up to 2.1e-2) and 0.1% of `elongated`'s.
TEST_CASE("sr, sr-cos: float pdf and map near the line of an edge (axis-aligned lights)", "[sr][properties]") {
    stress_options opt;
    opt.axis_aligned = true;
    opt.configs = 1000;
    for (category c : {category::near_edge, category::elongated}) {
        const stress_report r = run_stress<float>(sr_adapter{}, c, opt);
        const stress_report rc = run_stress<float>(sr_cos_adapter{}, c, opt);
        for (const stress_report* q : {&r, &rc}) {
            INFO(format_table(q, 1));
            std::cout << "[" << q->method << " float " << q->category << ", axis-aligned] " << q->valid_samples
                      << " valid samples: pdf off > 1e-2 " << q->pdf_off_1e2 << ", point off map " << q->map_off_1e3
                      << ", bias flags " << q->bias_flags_solid_angle + q->bias_flags_cosine + q->bias_flags_irradiance
                      << " of " << q->bias_configs << "\n";
            REQUIRE(q->valid_samples > 200000);
            REQUIRE(q->hard_failures() == 0);
            REQUIRE(q->pdf_off_1e2 == 0);
            REQUIRE(q->map_off_1e3 == 0);
            REQUIRE(q->bias_flags_solid_angle + q->bias_flags_cosine + q->bias_flags_irradiance == 0);
        }
    }
}
