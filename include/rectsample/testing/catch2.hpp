// rectsample/testing/catch2.hpp - the whole property suite as one call inside a Catch2 v2
// TEST_CASE: every check of checks.hpp and chi2.hpp, on every stress category.
//
//   TEST_CASE("my sampler") { rectsample::testing::require_properties<float>(my_adapter{}); }
//
// Needs Catch2 v2 (catch2/catch.hpp, included here). Prints how many configurations and
// samples each category really exercised, and the full table on failure.
#pragma once

#include "checks.hpp"
#include "chi2.hpp"

#include <catch2/catch.hpp>

#include <iostream>

namespace rectsample::testing {

/// What a sampler is allowed, as fractions of the valid samples (0 = none at all).
struct expectations {
    double pdf_off_1e2 = 0;       ///< pdf vs density actually sampled, relative error > 1e-2
    double map_off_1e3 = 0;       ///< point vs the long-double map, > 1e-3 of the light's size
    double inverse_off_1e3 = 0;   ///< round trip u -> wi -> u error > 1e-3 (when has_inverse)
    double inverse_uv_off_1e3 = 0;  ///< round trip u -> (wi, uv) -> u error > 1e-3 (samplers with invert(wi, uv))
    double pdf_dir_mismatch = 0;  ///< sample().pdf vs pdf(sample().wi) beyond rounding
    double pdf_dir_off_1e3 = 0;   ///< ... by more than 1e-3
    double invalid_visible = 0;   ///< fraction of samples with no sample although the light is visible
    bool check_bias = true, check_chi2 = true;
};

/// What no float sampler can do: a float direction resolves ~6e-8 rad, so at grazing incidence
/// (its cosine to the light's plane is ~h/d) and for tiny lights far away, neither the round
/// trip u -> wi -> u nor pdf(wi) can be better than that direction allows (docs/methods/area.md).
inline expectations float_direction_limits() {
    expectations e;
    e.inverse_off_1e3 = 1.0;
    e.pdf_dir_off_1e3 = 1.0;
    return e;
}

template <class T, class Adapter>
void require_properties(const Adapter& adapter, category cat, const expectations& e = {},
                        const stress_options& so = {}, const chi2_options& co = {}) {
    const stress_report r = run_stress<T>(adapter, cat, so);
    const std::string table = format_table(&r, 1);
    std::cout << "[" << r.method << " " << r.precision << " " << r.category << "] " << r.configs << " configurations ("
              << r.configs_visible << " visible), " << r.samples << " samples (" << r.valid_samples << " valid), "
              << r.bias_configs << " unbiasedness and pdf-integral configurations\n";
    INFO(table);
    REQUIRE(r.configs_visible > 0);
    REQUIRE(r.hard_failures() == 0);
    const double nv = static_cast<double>(std::max<long long>(1, r.valid_samples));
    REQUIRE(static_cast<double>(r.pdf_off_1e2) <= e.pdf_off_1e2 * nv);
    REQUIRE(static_cast<double>(r.map_off_1e3) <= e.map_off_1e3 * nv);
    REQUIRE(static_cast<double>(r.pdf_dir_mismatch) <= e.pdf_dir_mismatch * nv);
    REQUIRE(static_cast<double>(r.pdf_dir_off_1e3) <= e.pdf_dir_off_1e3 * nv);
    REQUIRE(static_cast<double>(r.invalid_visible) <= e.invalid_visible * static_cast<double>(r.samples));
    REQUIRE(static_cast<double>(r.inverse_off_1e3) <= e.inverse_off_1e3 * static_cast<double>(std::max<long long>(1, r.inverse_tested)));
    REQUIRE(static_cast<double>(r.inverse_uv_off_1e3) <=
            e.inverse_uv_off_1e3 * static_cast<double>(std::max<long long>(1, r.inverse_uv_tested)));
    if (e.check_bias && Adapter::unbiased) {
        REQUIRE(r.bias_configs > 0);
        REQUIRE(r.bias_flags_solid_angle + r.bias_flags_cosine + r.bias_flags_irradiance == 0);
        REQUIRE(r.integral_off == 0);
        REQUIRE(r.support_gaps == 0);
    }
    if (e.check_chi2) {
        const chi2_result c = run_chi2<T>(adapter, cat, co);
        std::cout << "[" << r.method << " " << r.precision << " " << r.category << "] chi-square: " << c.tests
                  << " tests, smallest p = " << c.min_p << "\n";
        INFO(c.report);
        REQUIRE(c.tests > 0);
        REQUIRE(c.failed == 0);
    }
}

/// require_properties on all five categories.
template <class T, class Adapter>
void require_properties(const Adapter& adapter, const expectations& e = {}, const stress_options& so = {},
                        const chi2_options& co = {}) {
    for (category c : all_categories) {
        SECTION(to_string(c)) { require_properties<T>(adapter, c, e, so, co); }
    }
}

}  // namespace rectsample::testing
