// rectsample-render: glTF materials (pbrMetallicRoughness, alpha modes, emission with
// KHR_materials_emissive_strength, normal maps) and the textures they reference, decoded once
// per (image, transfer function) into scene::textures.
#include "gltf_materials.hpp"

#include "gltf_read.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <utility>

namespace rsr::gltf {

namespace {

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

/// The image as a texture: colour channels from sRGB (base colour, emission) or as stored (srgb
/// false: normal maps), alpha as stored.
texture decode_texture(const tinygltf::Image& img, const std::string& what, bool srgb) {
    if (img.width <= 0 || img.height <= 0 || img.component < 1 || img.component > 4 ||
        (img.bits != 8 && img.bits != 16))
        throw scene_error(what + ": image could not be decoded (unsupported format)");
    const size_t bpc = static_cast<size_t>(img.bits / 8);
    const size_t n = static_cast<size_t>(img.width) * static_cast<size_t>(img.height);
    if (img.image.size() < n * static_cast<size_t>(img.component) * bpc) throw scene_error(what + ": image data truncated");
    texture t;
    t.width = img.width;
    t.height = img.height;
    t.rgb.resize(n * 3);
    const auto comps = static_cast<size_t>(img.component);
    auto stored = [&](size_t i, size_t ch) {  // channel ch of texel i as stored, in [0, 1]
        const size_t off = (i * comps + ch) * bpc;
        if (bpc == 1) return static_cast<float>(img.image[off]) / 255.f;
        std::uint16_t x;
        std::memcpy(&x, &img.image[off], 2);
        return static_cast<float>(x) / 65535.f;
    };
    // colour through a 256-entry table for 8-bit images
    std::array<float, 256> lut{};
    auto transfer = [srgb](float x) { return srgb ? srgb_to_linear(x) : x; };
    for (int i = 0; i < 256; ++i) lut[static_cast<size_t>(i)] = transfer(static_cast<float>(i) / 255.f);
    for (size_t i = 0; i < n; ++i)
        for (size_t c = 0; c < 3; ++c) {
            // 1 or 2 components: grey (+ alpha): replicate the grey channel
            const size_t ch = comps <= 2 ? 0 : std::min(c, comps - 1);
            t.rgb[i * 3 + c] = bpc == 1 ? lut[img.image[(i * comps + ch) * bpc]] : transfer(stored(i, ch));
        }
    if (comps == 2 || comps == 4) {  // alpha is linear
        t.alpha.resize(n);
        for (size_t i = 0; i < n; ++i) t.alpha[i] = stored(i, comps - 1);
    }
    return t;
}

struct material_loader {
    const tinygltf::Model& m;
    const load_options& opt;
    scene& s;
    std::map<std::pair<int, bool>, int> texture_of_image;  ///< (image, decoded from sRGB) -> texture

    int texture_for(int tex_index, const std::string& what, bool srgb = true) {
        if (tex_index < 0) return -1;
        if (static_cast<size_t>(tex_index) >= m.textures.size())
            throw scene_error(what + ": texture index " + std::to_string(tex_index) + " out of range");
        const int src = m.textures[static_cast<size_t>(tex_index)].source;
        if (src < 0 || static_cast<size_t>(src) >= m.images.size())
            throw scene_error(what + ": texture #" + std::to_string(tex_index) + " has no valid image source");
        auto it = texture_of_image.find({src, srgb});
        if (it != texture_of_image.end()) return it->second;
        s.textures.push_back(decode_texture(m.images[static_cast<size_t>(src)], what + " image #" + std::to_string(src), srgb));
        const int id = static_cast<int>(s.textures.size()) - 1;
        texture_of_image[{src, srgb}] = id;
        return id;
    }

    /// The glTF sampler of texture reference `ti` and its KHR_texture_transform (whose texCoord,
    /// when present, overrides the reference's).
    texture_sampler sampler_for(const tinygltf::TextureInfo& ti, int& texcoord, const std::string& what) const {
        texture_sampler r;
        const int si = m.textures[static_cast<size_t>(ti.index)].sampler;
        if (si >= 0) {
            if (static_cast<size_t>(si) >= m.samplers.size())
                throw scene_error(what + ": sampler index " + std::to_string(si) + " out of range");
            const tinygltf::Sampler& smp = m.samplers[static_cast<size_t>(si)];
            auto wrap = [](int w) {
                if (w == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return texture_sampler::wrap::clamp;
                if (w == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return texture_sampler::wrap::mirror;
                return texture_sampler::wrap::repeat;
            };
            r.wrap_s = wrap(smp.wrapS);
            r.wrap_t = wrap(smp.wrapT);
            r.nearest = smp.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
        }
        auto ext = ti.extensions.find("KHR_texture_transform");
        if (ext != ti.extensions.end()) {
            const tinygltf::Value& x = ext->second;
            auto pair = [&](const char* key, double a, double b) {
                std::array<double, 2> v{a, b};
                if (x.Has(key)) {
                    const tinygltf::Value& arr = x.Get(key);
                    if (!arr.IsArray() || arr.ArrayLen() != 2 || !arr.Get(0).IsNumber() || !arr.Get(1).IsNumber())
                        throw scene_error(what + ": KHR_texture_transform." + key + " must be two numbers");
                    v = {arr.Get(0).GetNumberAsDouble(), arr.Get(1).GetNumberAsDouble()};
                }
                return v;
            };
            const std::array<double, 2> off = pair("offset", 0.0, 0.0), sc = pair("scale", 1.0, 1.0);
            const double rot = number(x, "rotation", 0.0);
            if (!std::isfinite(off[0]) || !std::isfinite(off[1]) || !std::isfinite(sc[0]) || !std::isfinite(sc[1]) ||
                !std::isfinite(rot))
                throw scene_error(what + ": KHR_texture_transform has a non-finite value");
            // the extension's matrix: translation(offset) x rotation(rotation) x scale(scale),
            // rotation = ((cos, sin), (-sin, cos)) acting on (u, v)
            const double c = std::cos(rot), sn = std::sin(rot);
            const double mm[6] = {c * sc[0], sn * sc[1], off[0], -sn * sc[0], c * sc[1], off[1]};
            for (int k = 0; k < 6; ++k) r.m[k] = static_cast<float>(mm[k]);
            if (x.Has("texCoord") && x.Get("texCoord").IsInt()) texcoord = x.Get("texCoord").GetNumberAsInt();
        }
        return r;
    }

    void load_materials() {
        for (size_t i = 0; i < m.materials.size(); ++i) {
            const tinygltf::Material& gm = m.materials[i];
            material mat;
            mat.name = gm.name.empty() ? "material #" + std::to_string(i) : gm.name;
            const auto& bc = gm.pbrMetallicRoughness.baseColorFactor;
            if (bc.size() >= 3) mat.base_color = {float(bc[0]), float(bc[1]), float(bc[2])};
            mat.base_color = vmax3(vmin3(mat.base_color, {1.f, 1.f, 1.f}), {0.f, 0.f, 0.f});
            if (bc.size() >= 4) mat.alpha_factor = std::max(0.f, std::min(1.f, float(bc[3])));
            if (!std::isfinite(mat.alpha_factor)) throw scene_error("material '" + mat.name + "': baseColorFactor alpha is not finite");
            if (gm.alphaMode == "MASK") mat.alpha = material::alpha_mode::mask;
            else if (gm.alphaMode == "BLEND") mat.alpha = material::alpha_mode::blend;
            mat.alpha_cutoff = static_cast<float>(gm.alphaCutoff);
            if (!std::isfinite(mat.alpha_cutoff)) throw scene_error("material '" + mat.name + "': alphaCutoff is not finite");
            s.has_alpha = s.has_alpha || mat.alpha != material::alpha_mode::opaque;
            const tinygltf::TextureInfo& bt = gm.pbrMetallicRoughness.baseColorTexture;
            mat.base_texture = texture_for(bt.index, "material '" + mat.name + "'");
            mat.base_texcoord = bt.texCoord;
            if (mat.base_texture >= 0)
                mat.base_sampler = sampler_for(bt, mat.base_texcoord, "material '" + mat.name + "' baseColorTexture");
            double strength = 1.0;
            auto ext = gm.extensions.find("KHR_materials_emissive_strength");
            if (ext != gm.extensions.end()) strength = number(ext->second, "emissiveStrength", 1.0);
            if (gm.emissiveFactor.size() == 3)
                mat.emission = {float(gm.emissiveFactor[0] * strength), float(gm.emissiveFactor[1] * strength),
                                float(gm.emissiveFactor[2] * strength)};
            if (!finite3(mat.emission) || !finite3(mat.base_color) || mat.emission.x < 0 || mat.emission.y < 0 ||
                mat.emission.z < 0)
                throw scene_error("material '" + mat.name + "': emission or base colour is not finite and >= 0");
            const auto& pmr = gm.pbrMetallicRoughness;
            mat.metallic = static_cast<float>(pmr.metallicFactor);
            mat.roughness = static_cast<float>(pmr.roughnessFactor);
            if (!std::isfinite(mat.metallic) || !std::isfinite(mat.roughness))
                throw scene_error("material '" + mat.name + "': metallicFactor or roughnessFactor is not finite");
            mat.metallic = std::max(0.f, std::min(1.f, mat.metallic));
            mat.roughness = std::max(0.f, std::min(1.f, mat.roughness));
            if (opt.metallic_roughness && pmr.metallicRoughnessTexture.index >= 0) {  // (linear)
                const std::string mt = "material '" + mat.name + "' metallicRoughnessTexture";
                mat.mr_texture = texture_for(pmr.metallicRoughnessTexture.index, mt, false);
                mat.mr_texcoord = pmr.metallicRoughnessTexture.texCoord;
                mat.mr_sampler = sampler_for(pmr.metallicRoughnessTexture, mat.mr_texcoord, mt);
            }
            if (gm.normalTexture.index >= 0) {  // (linear: not decoded from sRGB)
                const std::string nt = "material '" + mat.name + "' normalTexture";
                mat.normal_texture = texture_for(gm.normalTexture.index, nt, false);
                mat.normal_texcoord = gm.normalTexture.texCoord;
                tinygltf::TextureInfo ti;
                ti.index = gm.normalTexture.index;
                ti.texCoord = gm.normalTexture.texCoord;
                ti.extensions = gm.normalTexture.extensions;
                mat.normal_sampler = sampler_for(ti, mat.normal_texcoord, nt);
                mat.normal_scale = static_cast<float>(gm.normalTexture.scale);
                if (!std::isfinite(mat.normal_scale)) throw scene_error(nt + ": scale is not finite");
            }
            if (gm.emissiveTexture.index >= 0 && !is_black(mat.emission)) {  // (sRGB, like the base colour)
                mat.emissive_texture = texture_for(gm.emissiveTexture.index, "material '" + mat.name + "' emissiveTexture");
                mat.emissive_texcoord = gm.emissiveTexture.texCoord;
                mat.emissive_sampler =
                    sampler_for(gm.emissiveTexture, mat.emissive_texcoord, "material '" + mat.name + "' emissiveTexture");
            }
            mat.double_sided = gm.doubleSided;
            s.materials.push_back(mat);
        }
        // default material for primitives without one (glTF: white-ish diffuse)
        material def;
        def.name = "(default)";
        s.materials.push_back(def);
    }
};

}  // namespace

void load_materials(const tinygltf::Model& m, const load_options& opt, scene& s) {
    material_loader ld{m, opt, s, {}};
    ld.load_materials();
}

}  // namespace rsr::gltf
