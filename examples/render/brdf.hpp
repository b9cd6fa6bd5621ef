// rectsample-render: the surface BRDF at a shading point, with its sampling and pdf for MIS.
//
// Two models (render_options::brdf):
//   lambert - base colour / pi (the default; what the renderer always did);
//   gltf    - glTF 2.0's metallic-roughness BRDF (glTF 2.0 specification, Appendix B):
//               material = mix(dielectric, metal, metallic)
//               dielectric = (1 - F_d) base / pi + F_d D V,  F_d = F_Schlick(0.04, |v.h|)
//               metal      = F_m D V,                       F_m = F_Schlick(base, |v.h|)
//             D = Trowbridge-Reitz (GGX) with alpha = roughness^2, V = Smith height-correlated
//             visibility G / (4 |n.l| |n.v|); single scattering (no multiple-scattering
//             compensation), reflection only.
// Sampling (for the BSDF half of --mis): a mixture of the cosine hemisphere and GGX half-vector
// sampling (pdf D(h) (n.h) / (4 |v.h|)), the mixture weight from the lobes' albedos at normal
// incidence; pdf() is that mixture's exact density, 0 below the shading hemisphere.
#pragma once

#include "scene.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace rsr {

enum class brdf_model { lambert, gltf };

/// The model's name on the command line and in OUT.json, and back (false for an unknown name).
inline const char* to_string(brdf_model m) { return m == brdf_model::gltf ? "gltf" : "lambert"; }
inline bool parse_brdf(const std::string& name, brdf_model& m) {
    for (brdf_model c : {brdf_model::lambert, brdf_model::gltf})
        if (name == to_string(c)) {
            m = c;
            return true;
        }
    return false;
}

struct shading_brdf {
    static constexpr float pi = 3.14159265358979323846f;
    /// alpha below this is treated as this (a perfect mirror cannot be light-sampled)
    static constexpr float min_alpha = 1e-3f;

    brdf_model model = brdf_model::lambert;
    v3 base{0.f, 0.f, 0.f};  ///< base colour (linear)
    float metallic = 0.f, alpha = 1.f;
    v3 n{0.f, 0.f, 1.f}, wo{0.f, 0.f, 1.f};  ///< shading normal, direction towards the viewer
    float nv = 1.f;                           ///< n.wo, clamped to >= 1e-4
    float p_spec = 0.f;                       ///< probability of sampling the GGX lobe

    shading_brdf() = default;
    shading_brdf(brdf_model m, const v3& base_colour, float metal, float roughness, const v3& normal, const v3& to_viewer)
        : model(m), base(base_colour), n(normal), wo(to_viewer) {
        if (model == brdf_model::lambert) return;
        metallic = std::clamp(metal, 0.f, 1.f);
        const float r = std::clamp(roughness, 0.f, 1.f);
        alpha = std::max(r * r, min_alpha);
        nv = std::max(rectsample::dot(n, wo), 1e-4f);
        // lobe albedos at normal incidence: specular F0, diffuse (1 - F0) base
        const float lum = (base.x + base.y + base.z) / 3.f;
        const float spec = (1.f - metallic) * 0.04f + metallic * std::max(lum, 0.04f);
        const float diff = (1.f - metallic) * 0.96f * lum;
        p_spec = std::clamp(spec / std::max(spec + diff, 1e-6f), 0.1f, 0.9f);
        if (metallic >= 1.f) p_spec = 1.f;  // no diffuse lobe at all
    }

    /// Nothing to reflect (the renderer skips such points).
    bool black() const { return model == brdf_model::lambert ? is_black(base) : false; }

    /// f(wo, wi), without the cosine; 0 below the shading hemisphere (gltf).
    v3 eval(const v3& wi) const {
        if (model == brdf_model::lambert) return base * (1.f / pi);
        const half_terms t = terms(wi);
        return t.ok ? eval_at(t) : v3{0.f, 0.f, 0.f};
    }

    /// Density (solid angle) of sample()'s directions.
    float pdf(const v3& wi) const {
        if (model == brdf_model::lambert) return std::max(rectsample::dot(n, wi), 0.f) / pi;
        const half_terms t = terms(wi);
        return t.ok ? pdf_at(t) : 0.f;
    }

    /// eval(wi) and pdf(wi) together (the half vector and D once), as the MIS weights need both.
    struct value {
        v3 f;
        float pdf;
    };
    value eval_pdf(const v3& wi) const {
        if (model == brdf_model::lambert) return {eval(wi), pdf(wi)};
        const half_terms t = terms(wi);
        if (!t.ok) return {{0.f, 0.f, 0.f}, 0.f};
        return {eval_at(t), pdf_at(t)};
    }

    /// A direction with density pdf(); u in [0,1)^2, u_lobe in [0,1) picks the lobe (gltf).
    /// false when the drawn direction is below the shading hemisphere (no contribution).
    bool sample(v2 u, float u_lobe, v3& wi) const {
        if (model == brdf_model::lambert || !(u_lobe < p_spec)) {
            wi = around(cosine(u));
            return rectsample::dot(n, wi) > 0.f;
        }
        // GGX half vector: cos^2 theta_h = (1 - u) / (1 + (alpha^2 - 1) u)
        const float a2 = alpha * alpha;
        const float c2 = (1.f - u.x) / (1.f + (a2 - 1.f) * u.x);
        const float ct = std::sqrt(std::max(c2, 0.f)), st = std::sqrt(std::max(1.f - c2, 0.f));
        const float phi = 2.f * pi * u.y;
        const v3 h = around({st * std::cos(phi), st * std::sin(phi), ct});
        wi = h * (2.f * rectsample::dot(wo, h)) - wo;
        const float l = rectsample::length(wi);
        if (!(l > 0.f)) return false;
        wi = wi / l;
        return rectsample::dot(n, wi) > 0.f;
    }

    /// Cosine-distributed direction about +z.
    static v3 cosine(v2 u) {
        const float r = std::sqrt(u.x), phi = 2.f * pi * u.y;
        return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.f, 1.f - u.x))};
    }
    /// A local direction (about +z) in the frame of n (Duff et al. 2017 branchless basis).
    v3 around(const v3& d) const {
        const float sign = std::copysign(1.f, n.z);
        const float a = -1.f / (sign + n.z), b = n.x * n.y * a;
        const v3 t{1.f + sign * n.x * n.x * a, sign * b, -sign * n.x};
        const v3 bt{b, sign + n.y * n.y * a, -n.y};
        return t * d.x + bt * d.y + n * d.z;
    }

private:
    /// What eval and pdf share for one wi (gltf): n.l, n.h, |v.h| and D(h); ok = above the
    /// shading hemisphere with a half vector.
    struct half_terms {
        float nl, nh, vh, d;
        bool ok;
    };
    half_terms terms(const v3& wi) const {
        half_terms t{rectsample::dot(n, wi), 0.f, 0.f, 0.f, false};
        if (!(t.nl > 0.f)) return t;
        v3 h = wi + wo;
        const float hl = rectsample::length(h);
        if (!(hl > 0.f)) return t;
        h = h / hl;
        t.nh = std::max(rectsample::dot(n, h), 0.f);
        t.vh = std::abs(rectsample::dot(wo, h));
        t.d = D(t.nh);
        t.ok = true;
        return t;
    }
    v3 eval_at(const half_terms& t) const {
        const float dv = t.d * V(t.nl);
        const float s5 = schlick5(std::min(t.vh, 1.f));
        const float fd = 0.04f + 0.96f * s5;
        const v3 fm{base.x + (1.f - base.x) * s5, base.y + (1.f - base.y) * s5, base.z + (1.f - base.z) * s5};
        const v3 dielectric = base * ((1.f - fd) / pi) + v3{1.f, 1.f, 1.f} * (fd * dv);
        return dielectric * (1.f - metallic) + fm * (metallic * dv);
    }
    float pdf_at(const half_terms& t) const {
        const float ps = t.vh > 0.f ? t.d * t.nh / (4.f * t.vh) : 0.f;
        return p_spec * ps + (1.f - p_spec) * t.nl / pi;
    }
    float D(float nh) const {
        const float a2 = alpha * alpha, d = nh * nh * (a2 - 1.f) + 1.f;
        return a2 / (pi * d * d);
    }
    float V(float nl) const {
        const float a2 = alpha * alpha;
        const float gv = nl * std::sqrt(nv * nv * (1.f - a2) + a2), gl = nv * std::sqrt(nl * nl * (1.f - a2) + a2);
        const float s = gv + gl;
        return s > 0.f ? 0.5f / s : 0.f;
    }
    static float schlick5(float vh) {
        const float m = 1.f - vh, m2 = m * m;
        return m2 * m2 * m;
    }
};

}  // namespace rsr
