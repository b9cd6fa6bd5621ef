// rectsample-render: glTF node transforms: 4x4 matrices in double (column-major), applied to
// points, vectors and normals.
#pragma once

#include "vec.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace rsr::gltf {

using mat4 = std::array<double, 16>;  // column-major, as glTF

inline mat4 identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

inline mat4 mul(const mat4& a, const mat4& b) {
    mat4 r{};
    for (int c = 0; c < 4; ++c)
        for (int rr = 0; rr < 4; ++rr) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += a[static_cast<size_t>(k * 4 + rr)] * b[static_cast<size_t>(c * 4 + k)];
            r[static_cast<size_t>(c * 4 + rr)] = s;
        }
    return r;
}

inline v3 xform_point(const mat4& m, const v3& p) {
    return {static_cast<float>(m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12]),
            static_cast<float>(m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13]),
            static_cast<float>(m[2] * p.x + m[6] * p.y + m[10] * p.z + m[14])};
}
inline v3 xform_vector(const mat4& m, const v3& p) {
    return {static_cast<float>(m[0] * p.x + m[4] * p.y + m[8] * p.z),
            static_cast<float>(m[1] * p.x + m[5] * p.y + m[9] * p.z),
            static_cast<float>(m[2] * p.x + m[6] * p.y + m[10] * p.z)};
}
inline double det3(const mat4& m) {
    return m[0] * (m[5] * m[10] - m[9] * m[6]) - m[4] * (m[1] * m[10] - m[9] * m[2]) + m[8] * (m[1] * m[6] - m[5] * m[2]);
}
/// Inverse transpose of the upper 3x3 (up to the determinant's magnitude): transforms normals.
inline mat4 normal_matrix(const mat4& m) {
    mat4 r = identity();
    // cofactor matrix of the 3x3 = det * inverse transpose
    auto a = [&](int row, int col) { return m[static_cast<size_t>(col * 4 + row)]; };
    auto set = [&](int row, int col, double v) { r[static_cast<size_t>(col * 4 + row)] = v; };
    set(0, 0, a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1));
    set(0, 1, a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2));
    set(0, 2, a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
    set(1, 0, a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2));
    set(1, 1, a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0));
    set(1, 2, a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1));
    set(2, 0, a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1));
    set(2, 1, a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2));
    set(2, 2, a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0));
    if (det3(m) < 0)
        for (double& x : r) x = -x;
    // divided by its largest entry (only directions matter): for a node scaled by 1e10 the
    // cofactors are 1e20, and a float normal of that length overflows when normalised
    double big = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) big = std::max(big, std::abs(r[static_cast<size_t>(j * 4 + i)]));
    if (big > 0 && std::isfinite(big))
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) r[static_cast<size_t>(j * 4 + i)] /= big;
    r[15] = 1;
    return r;
}

}  // namespace rsr::gltf
