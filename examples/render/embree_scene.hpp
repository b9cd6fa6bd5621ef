// rectsample-render: the Embree 3 wrapper: the scene's triangles in one BVH (glTF alpha modes
// through a hit filter), the nearest-hit query and packets of 16 shadow rays.
#pragma once

#include "scene.hpp"

#include <embree3/rtcore.h>

namespace rsr {

/// Where a ray hit: the triangle (an index into scene::triangles) and the barycentric
/// coordinates of the hit (weights of the triangle's corners 1 and 2).
struct ray_hit {
    unsigned prim;
    float u, v;
};

class embree_scene {
public:
    explicit embree_scene(const scene& s);  ///< builds the BVH (one commit); throws std::runtime_error
    ~embree_scene();
    embree_scene(const embree_scene&) = delete;
    embree_scene& operator=(const embree_scene&) = delete;

    RTCScene handle() const { return rtc_; }

    /// The nearest hit along org + t dir, t in [0, tfar].
    bool intersect(const v3& org, const v3& dir, float tfar, ray_hit& h) const {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh;
        rh.ray.org_x = org.x;
        rh.ray.org_y = org.y;
        rh.ray.org_z = org.z;
        rh.ray.dir_x = dir.x;
        rh.ray.dir_y = dir.y;
        rh.ray.dir_z = dir.z;
        rh.ray.tnear = 0.f;
        rh.ray.tfar = tfar;
        rh.ray.time = 0.f;
        rh.ray.mask = 0xffffffffu;
        rh.ray.id = 0;
        rh.ray.flags = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(rtc_, &ctx, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
        h = {rh.hit.primID, rh.hit.u, rh.hit.v};
        return true;
    }

private:
    RTCDevice device_ = nullptr;
    RTCScene rtc_ = nullptr;
};

/// Up to 16 shadow rays, each carrying the contribution it adds when unoccluded, traced together
/// with rtcOccluded16.
struct alignas(64) shadow_packet {
    RTCRay16 ray;
    int valid[16];
    v3 contribution[16];
    int n = 0;

    bool full() const { return n == 16; }

    /// Add a ray from org along unit dir, t in [0, tfar].
    void add(const v3& org, const v3& dir, float tfar, const v3& c) {
        const int k = n;
        ray.org_x[k] = org.x;
        ray.org_y[k] = org.y;
        ray.org_z[k] = org.z;
        ray.dir_x[k] = dir.x;
        ray.dir_y[k] = dir.y;
        ray.dir_z[k] = dir.z;
        ray.tnear[k] = 0.f;
        ray.tfar[k] = tfar;
        ray.time[k] = 0.f;
        ray.mask[k] = 0xffffffffu;
        ray.id[k] = static_cast<unsigned>(k);
        ray.flags[k] = 0;
        valid[k] = -1;
        contribution[k] = c;
        ++n;
    }

    /// Trace the n rays (n > 0) against es.
    void occlude(const embree_scene& es) {
        for (int k = n; k < 16; ++k) valid[k] = 0;
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        rtcOccluded16(valid, es.handle(), &ctx, &ray);
    }

    /// After occlude(): add the contributions of the unoccluded rays to acc, in order, and empty the packet.
    void accumulate(v3& acc) {
        for (int k = 0; k < n; ++k)
            if (ray.tfar[k] >= 0.f) acc = acc + contribution[k];
        n = 0;
    }
};

}  // namespace rsr
