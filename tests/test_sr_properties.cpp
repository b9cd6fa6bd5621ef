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
