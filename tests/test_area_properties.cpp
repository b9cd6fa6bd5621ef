// The full property suite on the baseline, in float and double, every stress category.
#include <catch2/catch.hpp>

#include <rectsample/testing/adapters.hpp>
#include <rectsample/testing/catch2.hpp>

using namespace rectsample;
using namespace rectsample::testing;

TEST_CASE("area sampling passes every property check (double)", "[area][properties]") {
    require_properties<double>(area_adapter{});
}

TEST_CASE("area sampling passes every property check (float)", "[area][properties]") {
    // A float direction cannot resolve better than ~6e-8 rad: the round trip through a float
    // direction is limited by that at grazing incidence and for tiny lights at distance, for
    // any sampler (docs/methods/area.md has the measurement). Everything else is exact.
    require_properties<float>(area_adapter{}, float_direction_limits());
}

TEST_CASE("float round trip is exact where the direction resolves the light", "[area][properties]") {
    const stress_report r = run_stress<float>(area_adapter{}, category::typical);
    INFO(format_table(&r, 1));
    REQUIRE(r.inverse_tested > 10000);
    REQUIRE(r.inverse_off_1e3 <= r.inverse_tested / 1000);
}
