// Embree, opened on the first ray (buffy/lazy_library.h): dice does not link libembree3, so a
// process that casts no ray (most renders, every `buffy` command but render/view/farm) never
// loads it and the Embree + TBB start-up it implies. These are the Embree functions RayScene
// calls (ray_scene.cpp), each forwarding to the real one; the signatures are checked against
// <embree3/rtcore.h> by the compiler.
//
// When the library cannot be loaded, rtcNewDevice reports it once on stderr and returns null
// (as Embree does when it cannot create a device): RayScene then has no scene and every ray
// misses; nothing else of the frame is affected.
#include <embree3/rtcore.h>

#include <cstdio>
#include <string>

#include "buffy/lazy_library.h"

#define BUFFY_STR2(x) #x
#define BUFFY_STR(x) BUFFY_STR2(x)

namespace {

buffy::LazyLibrary& embree() {
  static buffy::LazyLibrary lib("Embree", {"libembree" BUFFY_STR(RTC_VERSION_MAJOR) ".so." BUFFY_STR(RTC_VERSION_MAJOR)});
  return lib;
}

}  // namespace

#define BUFFY_EMBREE(ret, name, params, args) BUFFY_LAZY_FORWARD(embree(), ret, name, params, args)

RTC_API RTCDevice rtcNewDevice(const char* config) {
  static const auto fn = [] {
    std::string error;
    auto f = reinterpret_cast<decltype(&::rtcNewDevice)>(embree().symbol("rtcNewDevice", &error));
    if (!f) std::fprintf(stderr, "buffy: %s; rays miss everything\n", error.c_str());
    return f;
  }();
  return fn ? fn(config) : nullptr;
}

BUFFY_EMBREE(void, rtcReleaseDevice, (RTCDevice device), (device))
BUFFY_EMBREE(RTCScene, rtcNewScene, (RTCDevice device), (device))
BUFFY_EMBREE(void, rtcReleaseScene, (RTCScene scene), (scene))
BUFFY_EMBREE(void, rtcSetSceneFlags, (RTCScene scene, enum RTCSceneFlags flags), (scene, flags))
BUFFY_EMBREE(void, rtcSetSceneBuildQuality, (RTCScene scene, enum RTCBuildQuality quality), (scene, quality))
BUFFY_EMBREE(void, rtcCommitScene, (RTCScene scene), (scene))
BUFFY_EMBREE(RTCGeometry, rtcNewGeometry, (RTCDevice device, enum RTCGeometryType type), (device, type))
BUFFY_EMBREE(void, rtcReleaseGeometry, (RTCGeometry geometry), (geometry))
BUFFY_EMBREE(void, rtcCommitGeometry, (RTCGeometry geometry), (geometry))
BUFFY_EMBREE(void, rtcSetGeometryTimeStepCount, (RTCGeometry geometry, unsigned int timeStepCount),
             (geometry, timeStepCount))
BUFFY_EMBREE(void, rtcAttachGeometryByID, (RTCScene scene, RTCGeometry geometry, unsigned int geomID),
             (scene, geometry, geomID))
BUFFY_EMBREE(void, rtcSetSharedGeometryBuffer,
             (RTCGeometry geometry, enum RTCBufferType type, unsigned int slot, enum RTCFormat format,
              const void* ptr, size_t byteOffset, size_t byteStride, size_t itemCount),
             (geometry, type, slot, format, ptr, byteOffset, byteStride, itemCount))
BUFFY_EMBREE(void, rtcIntersect1, (RTCScene scene, struct RTCIntersectContext* context, struct RTCRayHit* rayhit),
             (scene, context, rayhit))
BUFFY_EMBREE(void, rtcOccluded1, (RTCScene scene, struct RTCIntersectContext* context, struct RTCRay* ray),
             (scene, context, ray))
