// rectsample-render: image output through OpenImageIO, never in place.
#pragma once

#include <string>
#include <vector>

namespace rsr {

/// Write float RGB (3 x width x height, row 0 at the top) to `path`: linear float EXR or,
/// for .png, sRGB 8-bit after exposure and clamping. Throws std::runtime_error.
void write_image(const std::string& path, int width, int height, const std::vector<float>& rgb, float exposure_ev);

/// A sibling temporary file name for `final_path` (same directory, so rename is atomic).
std::string temp_name(const std::string& final_path);

/// Rename tmp -> final (atomic on POSIX within one file system). Throws std::runtime_error.
void commit_file(const std::string& tmp, const std::string& final_path);

/// Write text to a file. Throws std::runtime_error.
void write_text(const std::string& path, const std::string& text);

}  // namespace rsr
