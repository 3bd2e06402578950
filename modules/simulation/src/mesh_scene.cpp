// MeshScene: ray casting against a triangle mesh with Embree 3.
//
// What: for each ray of a batch, the distance to the nearest triangle within [tNear, tFar] and,
// on request, the unit geometric normal there (Embree's Ng, normalised), turned to face the ray's
// origin.
//
// How: the mesh is copied once into Embree's own vertex and index buffers (RTC_FORMAT_FLOAT3,
// RTC_FORMAT_UINT3) of one RTC_GEOMETRY_TYPE_TRIANGLE geometry, and the scene is committed once,
// with two settings that bench_scan measured:
//  - RTC_BUILD_QUALITY_HIGH (spatial splits): about 2-3 x the build time of the default, for a
//    scene that is built once and cast against millions of times;
//  - RTC_SCENE_FLAG_ROBUST: without it, Embree's fast box test (lower * rdir - org * rdir) loses
//    the rays that run exactly in a lattice plane of a voxel mesh, which is what beams from a
//    station at round coordinates do (a station at z = 1.6 m, with 5 cm voxels, sends its
//    horizontal row along the plane z = 1.6). On the test building of test_scene_agreement, 0.32 %
//    of the beams disagreed with the exact voxel traversal on hit or miss without it (0.04 % with
//    it, all through mesh vertices), and 0.10 % by more than a voxel (0.001 % with it).
// A batch is cut into chunks of 1024 rays that std::threads take in turn (parallel.h), and each
// chunk is traced as packets of 16 consecutive rays (rtcIntersect16, with the coherent-rays
// hint): the rays of a scanner batch come from one origin and neighbouring beams are
// neighbours in the batch, so the rays of a packet share most of their path through the BVH and
// Embree's packet traversal visits it once for all of them. On the apartment that is about 3 x
// the rate of rtcIntersect1 per ray, and faster than 4- and 8-wide packets (bench_scan). Chunks
// begin at multiples of 1024, so a packet holds the same rays whatever the thread count, and the
// results are identical. Embree's triangle test is watertight, so a ray does not slip between
// two triangles that share an edge; it can still miss a vertex where eight triangles meet when
// it passes exactly through it (a beam straight up from a station on a lattice line).
//
// Errors: a device error function records Embree's messages; every API call that can fail is
// followed by a check that throws std::runtime_error("MeshScene: ...") with the message.
// Throwing from inside the callback would unwind through Embree's C frames, so it only records.
//
// Cost: building is O(n log n) in the triangles on Embree's TBB threads (about 0.3-0.8 s for the
// apartment's 1 M triangles on 2 cores), memory about 100 bytes per triangle; a ray costs
// O(log n) node visits.
//
// Reference: I. Wald, S. Woop, C. Benthin, G. S. Johnson, M. Ernst, "Embree: a kernel framework
// for efficient CPU ray tracing", ACM Transactions on Graphics 33(4), 2014.

#include <voxnav/simulation/mesh_scene.h>

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include <voxnav/core/parallel.h>

namespace voxnav {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::size_t kChunk = 1024;  // rays per chunk; a multiple of every packet width
constexpr int kPacket = 16;

const char* errorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "no error";
    case RTC_ERROR_UNKNOWN: return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
  }
  return "error";
}

/// The unit normal from Embree's unnormalised geometric normal, turned against the ray.
inline Eigen::Vector3f facingNormal(float nx, float ny, float nz, const Eigen::Vector3f& dir) {
  Eigen::Vector3f n(nx, ny, nz);
  const float len = n.norm();
  if (!(len > 0.0f)) return -dir;
  n /= len;
  return n.dot(dir) > 0.0f ? Eigen::Vector3f(-n) : n;
}

}  // namespace

struct MeshScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  Eigen::AlignedBox3f box;
  std::size_t triangles = 0;

  std::mutex errorMutex;
  std::string firstError;  ///< set by the device error function, cleared by check()

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  static void onError(void* self, RTCError code, const char* message) {
    auto* impl = static_cast<Impl*>(self);
    std::lock_guard<std::mutex> lock(impl->errorMutex);
    if (impl->firstError.empty()) {
      impl->firstError = std::string(errorName(code)) + (message ? std::string(": ") + message : std::string());
    }
  }

  /// Throws when Embree reported an error since the last check.
  void check(const char* during) {
    std::string message;
    {
      std::lock_guard<std::mutex> lock(errorMutex);
      message.swap(firstError);
    }
    if (!message.empty()) throw std::runtime_error(std::string("MeshScene: Embree failed in ") + during + ": " + message);
  }

  void trace16(const RayBatch& rays, std::size_t begin, std::size_t end, RayHits& hits, bool wantNormals) const;
};

MeshScene::MeshScene(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  if (mesh.empty()) throw std::invalid_argument("MeshScene: the mesh has no triangles");
  if (mesh.vertices.size() > std::numeric_limits<unsigned>::max()) {
    throw std::invalid_argument("MeshScene: more than 2^32 - 1 vertices");
  }
  for (const Eigen::Vector3f& v : mesh.vertices) {
    if (!v.allFinite()) throw std::invalid_argument("MeshScene: a vertex is not finite");
  }
  const auto nv = static_cast<long long>(mesh.vertices.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= nv) throw std::invalid_argument("MeshScene: a triangle index is out of range");
    }
  }
  Impl& s = *impl_;
  s.device = rtcNewDevice("verbose=0");
  if (!s.device) {
    throw std::runtime_error(std::string("MeshScene: rtcNewDevice failed: ") + errorName(rtcGetDeviceError(nullptr)));
  }
  rtcSetDeviceErrorFunction(s.device, &Impl::onError, &s);

  s.scene = rtcNewScene(s.device);
  s.check("rtcNewScene");
  rtcSetSceneBuildQuality(s.scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(s.scene, RTC_SCENE_FLAG_ROBUST);

  RTCGeometry geometry = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  s.check("rtcNewGeometry");
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh.vertices.size()));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), mesh.triangles.size()));
  if (!vertices || !indices) {
    rtcReleaseGeometry(geometry);
    s.check("rtcSetNewGeometryBuffer");
    throw std::runtime_error("MeshScene: Embree could not allocate the mesh buffers");
  }
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    vertices[3 * i + 0] = mesh.vertices[i].x();
    vertices[3 * i + 1] = mesh.vertices[i].y();
    vertices[3 * i + 2] = mesh.vertices[i].z();
  }
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) indices[3 * i + static_cast<std::size_t>(k)] = static_cast<unsigned>(mesh.triangles[i][k]);
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(s.scene, geometry);
  rtcReleaseGeometry(geometry);  // the scene holds it now
  s.check("rtcCommitGeometry");
  rtcCommitScene(s.scene);
  s.check("rtcCommitScene");

  RTCBounds b;
  rtcGetSceneBounds(s.scene, &b);
  s.check("rtcGetSceneBounds");
  s.box = Eigen::AlignedBox3f(Eigen::Vector3f(b.lower_x, b.lower_y, b.lower_z), Eigen::Vector3f(b.upper_x, b.upper_y, b.upper_z));
  s.triangles = mesh.triangles.size();
}

MeshScene::~MeshScene() = default;

Eigen::AlignedBox3f MeshScene::bounds() const { return impl_->box; }
std::size_t MeshScene::triangleCount() const { return impl_->triangles; }

void MeshScene::Impl::trace16(const RayBatch& rays, std::size_t begin, std::size_t end, RayHits& hits,
                             bool wantNormals) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[kPacket];
  for (std::size_t p = begin; p < end; p += kPacket) {
    const int lanes = static_cast<int>(std::min<std::size_t>(kPacket, end - p));
    for (int k = 0; k < kPacket; ++k) {
      const bool on = k < lanes;
      valid[k] = on ? -1 : 0;
      const Eigen::Vector3f d = on ? rays.directions[p + static_cast<std::size_t>(k)] : Eigen::Vector3f(1, 0, 0);
      rh.ray.org_x[k] = rays.origin.x();
      rh.ray.org_y[k] = rays.origin.y();
      rh.ray.org_z[k] = rays.origin.z();
      rh.ray.dir_x[k] = d.x();
      rh.ray.dir_y[k] = d.y();
      rh.ray.dir_z[k] = d.z();
      rh.ray.tnear[k] = rays.tNear;
      rh.ray.tfar[k] = rays.tFar;
      rh.ray.time[k] = 0.0f;
      rh.ray.mask[k] = 0xFFFFFFFFu;
      rh.ray.id[k] = 0;
      rh.ray.flags[k] = 0;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, scene, &context, &rh);
    for (int k = 0; k < lanes; ++k) {
      const std::size_t i = p + static_cast<std::size_t>(k);
      const bool hit = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
      hits.distance[i] = hit ? rh.ray.tfar[k] : kInf;
      if (wantNormals) {
        hits.normal[i] = hit ? facingNormal(rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k], rays.directions[i])
                             : Eigen::Vector3f::Zero();
      }
    }
  }
}

void MeshScene::intersect(const RayBatch& rays, RayHits& hits, bool wantNormals, int threads) const {
  if (rays.count > 0 && rays.directions == nullptr) throw std::invalid_argument("MeshScene: the batch has no directions");
  if (!(rays.tNear >= 0.0f)) throw std::invalid_argument("MeshScene: tNear must be >= 0");
  if (std::isnan(rays.tFar)) throw std::invalid_argument("MeshScene: tFar is NaN");
  if (!rays.origin.allFinite()) throw std::invalid_argument("MeshScene: the ray origin is not finite");
  hits.distance.resize(rays.count);
  if (wantNormals) hits.normal.resize(rays.count);
  else hits.normal.clear();
  const Impl& s = *impl_;
  detail::parallelChunks(rays.count, kChunk, threads, [&](std::size_t begin, std::size_t end) {
    s.trace16(rays, begin, end, hits, wantNormals);
  });
  impl_->check("rtcIntersect16");
}

}  // namespace voxnav
