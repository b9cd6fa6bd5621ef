// rectsample-render: building the Embree BVH of a scene, and the hit filter that makes glTF
// alphaMode MASK / BLEND surfaces transparent where they are.
#include "embree_scene.hpp"

#include "rng.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace rsr {

namespace {

/// Embree hit filter for glTF alphaMode MASK / BLEND: a hit on a transparent point is rejected
/// (the ray goes on). BLEND's coverage is decided by a hash of the ray and the triangle, so the
/// same ray always sees the same surface (deterministic for any thread count).
void alpha_filter(const RTCFilterFunctionNArguments* args) {
    const scene& s = *static_cast<const scene*>(args->geometryUserPtr);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
        std::uint64_t hsh = prim;
        for (float c : {RTCRayN_org_x(args->ray, args->N, i), RTCRayN_org_y(args->ray, args->N, i),
                        RTCRayN_org_z(args->ray, args->N, i), RTCRayN_dir_x(args->ray, args->N, i),
                        RTCRayN_dir_y(args->ray, args->N, i), RTCRayN_dir_z(args->ray, args->N, i)}) {
            std::uint32_t b;
            std::memcpy(&b, &c, sizeof b);
            hsh = mix64(hsh ^ b);
        }
        const float xi = static_cast<float>(hsh >> 40) * 0x1p-24f;
        if (!s.stops(s.triangles[prim], RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i), xi))
            args->valid[i] = 0;
    }
}

}  // namespace

embree_scene::embree_scene(const scene& s) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("embree: cannot create a device");
    rtcSetDeviceErrorFunction(
        device_, [](void*, RTCError code, const char* msg) { std::fprintf(stderr, "embree error %d: %s\n", int(code), msg); },
        nullptr);
    rtc_ = rtcNewScene(device_);
    rtcSetSceneBuildQuality(rtc_, RTC_BUILD_QUALITY_MEDIUM);
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                           3 * sizeof(float), s.positions.size()));
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(unsigned), s.triangles.size()));
    if (!vb || !ib) throw std::runtime_error("embree: cannot allocate the geometry buffers");
    for (size_t i = 0; i < s.positions.size(); ++i) {
        vb[3 * i] = s.positions[i].x;
        vb[3 * i + 1] = s.positions[i].y;
        vb[3 * i + 2] = s.positions[i].z;
    }
    for (size_t i = 0; i < s.triangles.size(); ++i)
        for (int k = 0; k < 3; ++k) ib[3 * i + static_cast<size_t>(k)] = s.triangles[i].v[k];
    if (s.has_alpha) {  // (only then: opaque scenes pay nothing per hit)
        rtcSetGeometryUserData(g, const_cast<scene*>(&s));
        rtcSetGeometryIntersectFilterFunction(g, alpha_filter);
        rtcSetGeometryOccludedFilterFunction(g, alpha_filter);
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(rtc_, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(rtc_);
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw std::runtime_error("embree: scene build failed");
}

embree_scene::~embree_scene() {
    if (rtc_) rtcReleaseScene(rtc_);
    if (device_) rtcReleaseDevice(device_);
}

}  // namespace rsr
