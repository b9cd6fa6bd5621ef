// rectsample-render: EXR / PNG output via OpenImageIO, written to a temporary file then renamed.
#include "image_io.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>

#include <unistd.h>

namespace rsr {

namespace {
float linear_to_srgb(float c) {
    c = std::min(std::max(c, 0.f), 1.f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.f / 2.4f) - 0.055f;
}

std::string extension(const std::string& path) {
    const auto dot = path.find_last_of('.');
    const auto slash = path.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string e = path.substr(dot + 1);
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return e;
}
}  // namespace

std::string temp_name(const std::string& final_path) {
    // keep the extension last: OpenImageIO picks the format from it
    const std::string ext = extension(final_path);
    const std::string stem = ext.empty() ? final_path : final_path.substr(0, final_path.size() - ext.size() - 1);
    return stem + ".tmp-" + std::to_string(static_cast<long>(::getpid())) + (ext.empty() ? "" : "." + ext);
}

void write_image(const std::string& path, int width, int height, const std::vector<float>& rgb, float exposure_ev) {
    const bool png = extension(path) == "png";
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw std::runtime_error(path + ": OpenImageIO cannot write this format: " + OIIO::geterror());
    OIIO::ImageSpec spec(width, height, 3, png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
    spec.attribute("Software", "rectsample-render");
    if (png) spec.attribute("oiio:ColorSpace", "sRGB");
    else spec.attribute("oiio:ColorSpace", "Linear");
    if (!out->open(path, spec)) throw std::runtime_error(path + ": cannot open for writing: " + out->geterror());
    bool ok;
    if (png) {
        const float scale = std::exp2(exposure_ev);
        std::vector<unsigned char> px(rgb.size());
        for (size_t i = 0; i < rgb.size(); ++i) {
            const float v = std::isfinite(rgb[i]) ? rgb[i] * scale : 0.f;
            px[i] = static_cast<unsigned char>(std::lround(linear_to_srgb(v) * 255.f));
        }
        ok = out->write_image(OIIO::TypeDesc::UINT8, px.data());
    } else {
        ok = out->write_image(OIIO::TypeDesc::FLOAT, rgb.data());
    }
    if (!ok) {
        const std::string e = out->geterror();
        out->close();
        throw std::runtime_error(path + ": write failed: " + e);
    }
    if (!out->close()) throw std::runtime_error(path + ": close failed: " + out->geterror());
}

void commit_file(const std::string& tmp, const std::string& final_path) {
    if (std::rename(tmp.c_str(), final_path.c_str()) != 0)
        throw std::runtime_error(final_path + ": cannot rename the temporary file into place: " + std::strerror(errno));
}

void write_text(const std::string& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
    f << text;
    f.close();
    if (!f) throw std::runtime_error(path + ": write failed");
}

}  // namespace rsr
