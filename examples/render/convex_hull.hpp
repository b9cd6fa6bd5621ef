// rectsample-render: the 2-D convex hull of points in a plane (Andrew's monotone chain), with
// corners on the line of their neighbours dropped: how emitter extraction recognises the
// rectangle a planar piece of triangles covers.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rsr {

/// A point in the plane and the vertex it came from.
struct hull_point {
    double x, y;
    std::uint32_t v;
};

/// Twice the signed area of triangle (a, b, c): > 0 where it turns counter-clockwise.
inline double hull_turn(const hull_point& a, const hull_point& b, const hull_point& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

/// The convex hull of q (not empty), counter-clockwise, then the corners that lie within tol of
/// the line of their neighbours removed (the midpoints of a subdivided edge) while more than 3 remain.
inline std::vector<hull_point> convex_hull(std::vector<hull_point> q, double tol) {
    std::sort(q.begin(), q.end(), [](const hull_point& a, const hull_point& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    std::vector<hull_point> hull(2 * q.size());
    size_t k = 0;
    for (size_t i = 0; i < q.size(); ++i) {
        while (k >= 2 && hull_turn(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
        hull[k++] = q[i];
    }
    for (size_t i = q.size() - 1, lo = k + 1; i-- > 0;) {
        while (k >= lo && hull_turn(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
        hull[k++] = q[i];
    }
    hull.resize(k > 0 ? k - 1 : 0);
    for (bool dropped = true; dropped && hull.size() > 3;) {
        dropped = false;
        for (size_t i = 0; i < hull.size(); ++i) {
            const hull_point& a = hull[(i + hull.size() - 1) % hull.size()];
            const hull_point& c = hull[(i + 1) % hull.size()];
            const double base = std::hypot(c.x - a.x, c.y - a.y);
            if (std::abs(hull_turn(a, hull[i], c)) <= tol * base) {  // distance to the line a-c <= tol
                hull.erase(hull.begin() + static_cast<std::ptrdiff_t>(i));
                dropped = true;
                break;
            }
        }
    }
    return hull;
}

}  // namespace rsr
