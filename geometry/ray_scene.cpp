#include "geometry/ray_scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <embree3/rtcore.h>

#include "geometry/error.h"

namespace lw {

namespace {

// The one Embree error callback: Embree calls it from inside its API and cannot unwind a
// C++ exception, so it reports and aborts (an Embree error here is a programmer error: the
// mesh was validated before the scene was built).
void embree_error(void*, RTCError code, const char* message) {
  std::fprintf(stderr, "linework: internal error: Embree error %d: %s\n", int(code), message ? message : "");
  std::abort();
}

// Query context: Embree hands the filter function a pointer to the RTCIntersectContext, which
// is the first member, so the filter can reach the fields after it.
struct QueryContext {
  RTCIntersectContext embree;
  std::span<const std::uint32_t> ignore;
  // A layered scene (RayScene::layered): hits on replaced triangles of the base are passed
  // over, and the extra scene's triangle ids start at id_offset.
  const std::uint8_t* replaced = nullptr;
  std::uint32_t id_offset = 0;
  // With a check: the world ray, and scene t per world t, to hand it hits in world terms.
  const HitCheck* check = nullptr;
  const Ray* world_ray = nullptr;
  double t_scale = 1.0;
  // count_hits: distinct surfaces met so far, by distance along the ray.
  bool counting = false;
  int max_count = 0;
  int count = 0;
  double same_surface_t = 0;
  std::array<float, 32> hit_t;  // only [0, count) is read; left uninitialized on purpose (hot path)
  // count_hits_split: hits at scene t <= split_t belong to the near part, with its own faces to
  // skip, check and count (the fields above are the far part's).
  bool split = false;
  float split_t = 0.0f;
  std::span<const std::uint32_t> near_ignore;
  const HitCheck* near_check = nullptr;
  int near_count = 0;
  std::array<float, 32> near_hit_t;
};

bool is_ignored(std::span<const std::uint32_t> ignore, unsigned prim) {
  return std::find(ignore.begin(), ignore.end(), prim) != ignore.end();
}

void filter_hits(const RTCFilterFunctionNArguments* args) {
  auto* q = reinterpret_cast<QueryContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i) + q->id_offset;
    const float t = RTCRayN_tfar(args->ray, args->N, i);
    const bool near = q->split && t <= q->split_t;
    const HitCheck* check = near ? q->near_check : q->check;
    if ((q->replaced != nullptr && q->replaced[prim]) || is_ignored(near ? q->near_ignore : q->ignore, prim)) {
      args->valid[i] = 0;
      continue;
    }
    if (check != nullptr) {
      const RayHit hit{double(t) / q->t_scale, prim, double(RTCHitN_u(args->hit, args->N, i)),
                       double(RTCHitN_v(args->hit, args->N, i))};
      if (!check->accept(check->context, *q->world_ray, hit)) {
        args->valid[i] = 0;
        continue;
      }
    }
    if (!q->counting) continue;
    // Count distinct surfaces: a ray through a shared edge or vertex meets several triangles
    // at one distance, which is one surface crossing, not several.
    std::array<float, 32>& hit_t = near ? q->near_hit_t : q->hit_t;
    int& count = near ? q->near_count : q->count;
    const auto seen = hit_t.begin() + std::min(count, int(hit_t.size()));
    const bool duplicate = std::any_of(hit_t.begin(), seen, [&](float s) {
      return std::abs(double(s) - double(t)) <= q->same_surface_t;
    });
    if (!duplicate) {
      if (count < int(hit_t.size())) hit_t[std::size_t(count)] = t;
      ++count;
    }
    // Reject to keep traversing, until enough surfaces were seen.
    if (q->count + q->near_count < q->max_count) args->valid[i] = 0;
  }
}

// What filter_hits needs for one query: the faces to skip and the check with the world ray.
void set_filter_inputs(QueryContext& q, std::span<const std::uint32_t> ignore, const HitCheck& check,
                       const Ray& world_ray, double t_scale) {
  q.ignore = ignore;
  if (check.accept == nullptr) return;
  q.check = &check;
  q.world_ray = &world_ray;
  q.t_scale = t_scale;
}

// Counts the distinct surfaces q's filter accepts along `ray` (count_hits and
// count_hits_split), at most max_count: in the base scene, then in the extra layer, which goes
// on with the surfaces the base met (a ray through an edge between a base and an extra triangle
// meets one surface there, not two). A template only so that it can take RayScene::Impl.
template <typename SceneImpl>
int count_in_layers(const SceneImpl& impl, QueryContext& q, const RTCRay& ray, int max_count) {
  q.counting = true;
  q.max_count = max_count;
  // In scene units, where the scene radius is 1 (see Impl::scale).
  q.same_surface_t = RayScene::kSameSurfaceRelative;
  q.embree.filter = filter_hits;
  if (!impl.replaced.empty()) q.replaced = impl.replaced.data();
  RTCRay r = ray;
  rtcOccluded1(impl.scene, &q.embree, &r);
  if (impl.extra != nullptr && q.count + q.near_count < max_count) {
    q.replaced = nullptr;
    q.id_offset = impl.first_extra;
    r = ray;
    rtcOccluded1(impl.extra, &q.embree, &r);
  }
  return std::min(q.count + q.near_count, max_count);
}

}  // namespace

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  // Layered (see RayScene::layered): the base's replaced triangles, and the extra triangles'
  // own scene, whose ids start at first_extra.
  std::span<const std::uint8_t> replaced;  // the caller's (RayScene::layered)
  RTCScene extra = nullptr;
  std::uint32_t first_extra = 0;
  glm::dvec3 center{0.0};
  double scale = 1.0;  // scene units = (world - center) / scale

  ~Impl() {
    if (extra) rtcReleaseScene(extra);
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  // Scene-space ray with a unit direction, and k = scene t per world t: the direction is
  // normalized here because a world ray over a 1e-30 mesh would otherwise become 1e30 long in
  // scene units (Embree needs finite squared lengths).
  struct EmbreeRay {
    RTCRay ray;
    double t_scale;
  };
  EmbreeRay to_embree(const Ray& ray) const {
    RTCRay r{};
    const glm::dvec3 o = (ray.origin - center) / scale;
    const double length = glm::length(ray.direction);
    const glm::dvec3 d = length > 0.0 ? ray.direction / length : glm::dvec3(0.0, 0.0, -1.0);
    const double k = length > 0.0 ? length / scale : 1.0;
    r.org_x = float(o.x), r.org_y = float(o.y), r.org_z = float(o.z);
    r.dir_x = float(d.x), r.dir_y = float(d.y), r.dir_z = float(d.z);
    const double max_t = double(std::numeric_limits<float>::max());
    r.tnear = float(std::min(std::max(ray.tmin, 0.0) * k, max_t));
    r.tfar = float(std::min(ray.tmax * k, max_t));
    r.mask = 0xffffffffu;
    r.flags = 0;
    r.time = 0.0f;
    return {r, k};
  }
};

RayScene::RayScene(const Mesh& mesh, BvhQuality quality) : impl_(std::make_unique<Impl>()) {
  // Huge pages for the BVH: fewer page faults and TLB misses (Embree falls back when the
  // system has none).
  impl_->device = rtcNewDevice("hugepages=1");
  LW_CHECK(impl_->device != nullptr);
  rtcSetDeviceErrorFunction(impl_->device, embree_error, nullptr);

  const Bounds3 bounds = mesh_bounds(mesh);
  impl_->center = bounds.empty() ? glm::dvec3(0.0) : bounds.center();
  impl_->scale = bounds.empty() || bounds.radius() <= 0.0 ? 1.0 : bounds.radius();

  impl_->scene = rtcNewScene(impl_->device);
  // Robust: watertight traversal, so primary rays do not slip through shared edges.
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  const RTCBuildQuality build = quality == BvhQuality::low    ? RTC_BUILD_QUALITY_LOW
                                : quality == BvhQuality::high ? RTC_BUILD_QUALITY_HIGH
                                                              : RTC_BUILD_QUALITY_MEDIUM;
  rtcSetSceneBuildQuality(impl_->scene, build);
  RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(geometry, build);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), std::max<std::size_t>(mesh.positions.size(), 1)));
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::dvec3 p = (glm::dvec3(mesh.positions[i]) - impl_->center) / impl_->scale;
    vertices[3 * i + 0] = float(p.x), vertices[3 * i + 1] = float(p.y), vertices[3 * i + 2] = float(p.z);
  }
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangles.size()));
  // Stacked copies become degenerate (never hit): the first copy answers for all of them.
  const std::vector<std::uint8_t> duplicate = duplicate_triangles(mesh);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      indices[3 * f + std::size_t(k)] = duplicate[f] ? mesh.triangles[f][0] : mesh.triangles[f][k];
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(impl_->scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(impl_->scene);
}

RayScene::RayScene() : impl_(std::make_unique<Impl>()) {}

RayScene RayScene::layered(std::span<const std::uint8_t> replaced, std::span<const glm::vec3> extra_positions,
                           std::span<const glm::uvec3> extra_triangles, std::uint32_t first_extra) const {
  LW_CHECK(impl_->extra == nullptr);  // one layer over a plain scene
  RayScene out;
  Impl& o = *out.impl_;
  o.device = impl_->device;
  rtcRetainDevice(o.device);
  o.scene = impl_->scene;
  rtcRetainScene(o.scene);
  o.center = impl_->center;
  o.scale = impl_->scale;
  o.replaced = replaced;
  o.first_extra = first_extra;
  if (extra_triangles.empty()) return out;
  o.extra = rtcNewScene(o.device);
  rtcSetSceneFlags(o.extra, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  // The layer is built per view for a few thousand visibility rays: a quick build pays.
  rtcSetSceneBuildQuality(o.extra, RTC_BUILD_QUALITY_LOW);
  RTCGeometry geometry = rtcNewGeometry(o.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_LOW);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), std::max<std::size_t>(extra_positions.size(), 1)));
  // The base's map to scene units, so both layers agree to the last bit on shared vertices.
  for (std::size_t i = 0; i < extra_positions.size(); ++i) {
    const glm::dvec3 p = (glm::dvec3(extra_positions[i]) - o.center) / o.scale;
    vertices[3 * i + 0] = float(p.x), vertices[3 * i + 1] = float(p.y), vertices[3 * i + 2] = float(p.z);
  }
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), extra_triangles.size()));
  for (std::size_t f = 0; f < extra_triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      LW_CHECK(extra_triangles[f][k] < extra_positions.size());
      indices[3 * f + std::size_t(k)] = extra_triangles[f][k];
    }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(o.extra, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(o.extra);
  return out;
}

RayScene::~RayScene() = default;
RayScene::RayScene(RayScene&&) noexcept = default;
RayScene& RayScene::operator=(RayScene&&) noexcept = default;

double RayScene::scene_radius() const { return impl_->scale; }

std::optional<RayHit> RayScene::intersect(const Ray& ray, std::span<const std::uint32_t> ignore) const {
  return intersect(ray, ignore, HitCheck{});
}

std::optional<RayHit> RayScene::intersect(const Ray& ray, std::span<const std::uint32_t> ignore,
                                          const HitCheck& check) const {
  QueryContext q;
  rtcInitIntersectContext(&q.embree);
  const Impl::EmbreeRay er = impl_->to_embree(ray);
  set_filter_inputs(q, ignore, check, ray, er.t_scale);
  if (!impl_->replaced.empty()) q.replaced = impl_->replaced.data();
  if (!ignore.empty() || q.check != nullptr || q.replaced != nullptr) q.embree.filter = filter_hits;
  RTCRayHit rh{};
  rh.ray = er.ray;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &q.embree, &rh);
  std::optional<RayHit> hit;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID)
    hit = RayHit{double(rh.ray.tfar) / er.t_scale, rh.hit.primID, double(rh.hit.u), double(rh.hit.v)};
  if (impl_->extra == nullptr) return hit;
  // The extra layer, up to the base's hit: a nearer hit there wins.
  q.replaced = nullptr;
  q.id_offset = impl_->first_extra;
  q.embree.filter = (!ignore.empty() || q.check != nullptr) ? filter_hits : nullptr;
  RTCRayHit rx{};
  rx.ray = er.ray;
  rx.ray.tfar = rh.ray.tfar;
  rx.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rx.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->extra, &q.embree, &rx);
  if (rx.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  return RayHit{double(rx.ray.tfar) / er.t_scale, rx.hit.primID + impl_->first_extra, double(rx.hit.u), double(rx.hit.v)};
}

void RayScene::intersect_packet(std::span<const Ray> rays, std::span<std::optional<RayHit>> hits) const {
  LW_CHECK(rays.size() <= kPacketSize && hits.size() >= rays.size());
  LW_CHECK(impl_->extra == nullptr && impl_->replaced.empty());
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[kPacketSize];
  std::array<double, kPacketSize> t_scale{};
  for (std::size_t i = 0; i < kPacketSize; ++i) {
    valid[i] = i < rays.size() ? -1 : 0;
    const Impl::EmbreeRay er = i < rays.size() ? impl_->to_embree(rays[i]) : Impl::EmbreeRay{RTCRay{}, 1.0};
    t_scale[i] = er.t_scale;
    packet.ray.org_x[i] = er.ray.org_x, packet.ray.org_y[i] = er.ray.org_y, packet.ray.org_z[i] = er.ray.org_z;
    packet.ray.dir_x[i] = er.ray.dir_x, packet.ray.dir_y[i] = er.ray.dir_y, packet.ray.dir_z[i] = er.ray.dir_z;
    packet.ray.tnear[i] = er.ray.tnear, packet.ray.tfar[i] = er.ray.tfar;
    packet.ray.mask[i] = 0xffffffffu, packet.ray.flags[i] = 0, packet.ray.time[i] = 0.0f;
    packet.ray.id[i] = unsigned(i);
    packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect16(valid, impl_->scene, &context, &packet);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
      hits[i].reset();
      continue;
    }
    hits[i] = RayHit{double(packet.ray.tfar[i]) / t_scale[i], packet.hit.primID[i], double(packet.hit.u[i]),
                     double(packet.hit.v[i])};
  }
}

bool RayScene::occluded(const Ray& ray, std::span<const std::uint32_t> ignore) const {
  QueryContext q;
  rtcInitIntersectContext(&q.embree);
  q.ignore = ignore;
  if (!impl_->replaced.empty()) q.replaced = impl_->replaced.data();
  if (!ignore.empty() || q.replaced != nullptr) q.embree.filter = filter_hits;
  const RTCRay start = impl_->to_embree(ray).ray;
  RTCRay r = start;
  rtcOccluded1(impl_->scene, &q.embree, &r);
  if (r.tfar < 0.0f) return true;  // Embree sets tfar to -inf on a hit
  if (impl_->extra == nullptr) return false;
  q.replaced = nullptr;
  q.id_offset = impl_->first_extra;
  q.embree.filter = ignore.empty() ? nullptr : filter_hits;
  r = start;
  rtcOccluded1(impl_->extra, &q.embree, &r);
  return r.tfar < 0.0f;
}

int RayScene::count_hits(const Ray& ray, std::span<const std::uint32_t> ignore, int max_count) const {
  return count_hits(ray, ignore, max_count, HitCheck{});
}

int RayScene::count_hits(const Ray& ray, std::span<const std::uint32_t> ignore, int max_count,
                         const HitCheck& check) const {
  if (max_count <= 0) return 0;
  QueryContext q;
  rtcInitIntersectContext(&q.embree);
  const Impl::EmbreeRay er = impl_->to_embree(ray);
  set_filter_inputs(q, ignore, check, ray, er.t_scale);
  return count_in_layers(*impl_, q, er.ray, max_count);
}

int RayScene::count_hits_split(const Ray& ray, double split, std::span<const std::uint32_t> near_ignore,
                               const HitCheck& near_check, std::span<const std::uint32_t> ignore, const HitCheck& check,
                               int max_count) const {
  if (max_count <= 0) return 0;
  QueryContext q;
  rtcInitIntersectContext(&q.embree);
  const Impl::EmbreeRay er = impl_->to_embree(ray);
  set_filter_inputs(q, ignore, check, ray, er.t_scale);
  if (near_check.accept != nullptr) q.near_check = &near_check;
  q.near_ignore = near_ignore;
  q.split = true;
  // As to_embree makes the near ray's tfar and the far ray's tnear of the two-query form.
  Ray split_ray = ray;
  split_ray.tmin = split_ray.tmax = split;
  q.split_t = impl_->to_embree(split_ray).ray.tfar;
  return count_in_layers(*impl_, q, er.ray, max_count);
}

}  // namespace lw
