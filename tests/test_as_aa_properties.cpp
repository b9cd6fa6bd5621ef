// The full property suite (every check, every stress category) on the AS and AA samplers.
#include <catch2/catch.hpp>

#include <rectsample/testing/adapters.hpp>
#include <rectsample/testing/catch2.hpp>

using namespace rectsample;
using namespace rectsample::testing;


TEST_CASE("as-progressive passes every property check (double)", "[as][properties]") {
    require_properties<double>(as_progressive_adapter{});
}
TEST_CASE("as-progressive passes every property check (float)", "[as][properties]") {
    // invert(wi, uv): near the foot of a grazing point AS's float cdf leaves a few round trips off
    // where the sample's own wi and uv would fix u (rectsample-stress, 10^6 per category: 11 in
    // glancing-over, none elsewhere); at most the 0.01% SR's issue asks of a float inverse
    expectations e = float_direction_limits();
    e.inverse_uv_off_1e3 = 1e-4;
    require_properties<float>(as_progressive_adapter{}, e);
}
// The mixture's pdf is piecewise (one piece per cell), which the quadrature of the bias and
// integral checks refines at every cell edge: fewer such configurations keep the run short.
static stress_options stratified_options() {
    stress_options o;
    o.bias_configs = 12;
    return o;
}
TEST_CASE("stratified as (4x4 mixture) passes every property check (double)", "[as][properties]") {
    require_properties<double>(as_adapter{}, expectations{}, stratified_options());
}
TEST_CASE("stratified as (4x4 mixture) passes every property check (float)", "[as][properties]") {
    // pdf by direction has to find the cell a float direction hits: within the direction's
    // rounding of a cell edge it may pick the neighbour, whose density differs
    expectations e = float_direction_limits();
    e.pdf_dir_mismatch = 1e-3;
    e.inverse_uv_off_1e3 = 1e-3;  // (the cells near the foot of a grazing point are narrower still)
    require_properties<float>(as_adapter{}, e, stratified_options());
}
TEST_CASE("aa's sampled density (uniform, for MIS) passes every property check", "[aa][properties]") {
    require_properties<double>(aa_adapter{});
    require_properties<float>(aa_adapter{}, float_direction_limits());
}
