#include "shading/gbuffer.h"
#include "shading/hash.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include "geometry/error.h"
#include "geometry/math.h"
#include "geometry/normals.h"
#include "geometry/topology.h"

namespace lw {

std::vector<glm::vec3> shading_normals(const Mesh& mesh, double crease_degrees) {
  if (has_complete_normals(mesh)) return mesh.corner_normals;
  return shading_normals(mesh, build_topology(mesh), crease_degrees);
}

std::vector<glm::vec3> shading_normals(const Mesh& mesh, const Topology& topology, double crease_degrees) {
  return complete_corner_normals(mesh, topology, crease_degrees);
}

SampleContext make_sample_context(const Mesh& mesh, const RayScene& scene, const Camera& camera,
                                  std::span<const glm::vec3> corner_normals) {
  LW_CHECK(corner_normals.size() == mesh.triangle_count() * 3);
  SampleContext context;
  context.mesh = &mesh;
  context.scene = &scene;
  context.camera = camera;
  context.projector = Projector(camera);
  context.camera_from_world = camera_from_world(camera);
  context.camera_from_world_rotation = glm::dmat3(context.camera_from_world);
  context.corner_normals = corner_normals;
  return context;
}

namespace {

// Barycentric coordinates (of corners 1 and 2) of p projected on triangle (a, b, c).
glm::dvec2 barycentrics(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                        const glm::dvec3& c) {
  const glm::dvec3 e1 = b - a, e2 = c - a, d = p - a;
  const double d11 = glm::dot(e1, e1), d12 = glm::dot(e1, e2), d22 = glm::dot(e2, e2);
  const double d1 = glm::dot(d, e1), d2 = glm::dot(d, e2);
  const double det = d11 * d22 - d12 * d12;
  if (!(std::abs(det) > 0.0)) return {0.0, 0.0};
  return {(d22 * d1 - d12 * d2) / det, (d11 * d2 - d12 * d1) / det};
}

glm::vec2 interpolate_uv(const Mesh& mesh, std::uint32_t f, const glm::dvec2& uv) {
  const glm::vec2* t = &mesh.corner_uvs[3 * std::size_t(f)];
  return float(1.0 - uv.x - uv.y) * t[0] + float(uv.x) * t[1] + float(uv.y) * t[2];
}

// Where a neighbouring ray meets the plane of the hit triangle (pbrt's ray differentials).
std::optional<glm::dvec3> hit_plane(const Ray& ray, const glm::dvec3& point, const glm::dvec3& normal) {
  const double denom = glm::dot(ray.direction, normal);
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const double t = glm::dot(point - ray.origin, normal) / denom;
  return ray.origin + t * ray.direction;
}

}  // namespace

std::optional<RayHit> hit_triangle_plane(const Mesh& mesh, const Ray& ray, std::uint32_t f) {
  const glm::dvec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
  const glm::dvec3 n = glm::cross(b - a, c - a);
  const double denom = glm::dot(ray.direction, n);
  if (std::abs(denom) < 1e-300) return std::nullopt;
  const double t = glm::dot(a - ray.origin, n) / denom;
  if (!(t >= ray.tmin && t <= ray.tmax)) return std::nullopt;
  const glm::dvec2 uv = barycentrics(ray.origin + t * ray.direction, a, b, c);
  if (uv.x < 0.0 || uv.y < 0.0 || uv.x + uv.y > 1.0) return std::nullopt;
  return RayHit{t, f, uv.x, uv.y};
}

SurfaceSample trace_sample(const SampleContext& context, double x, double y,
                           bool with_differentials) {
  const Ray ray = context.projector.clipped_ray(x, y);
  const std::optional<RayHit> hit = context.scene->intersect(ray);
  if (!hit) return {};
  return surface_from_hit(context, ray, *hit, x, y, with_differentials);
}

void trace_sample_packet(const SampleContext& context, std::span<const glm::dvec2> points,
                         std::span<SurfaceSample> out, bool with_differentials) {
  LW_CHECK(points.size() <= RayScene::kPacketSize && out.size() >= points.size());
  std::array<Ray, RayScene::kPacketSize> rays;
  std::array<std::optional<RayHit>, RayScene::kPacketSize> hits;
  for (std::size_t i = 0; i < points.size(); ++i) rays[i] = context.projector.clipped_ray(points[i].x, points[i].y);
  context.scene->intersect_packet(std::span(rays).first(points.size()), hits);
  // Copied from one constant: building SurfaceSample{} on the stack for each miss and copying
  // it out stalled on store forwarding, a sixth of a print-size toon render (mostly paper).
  static const SurfaceSample kMiss{};
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (hits[i])
      out[i] = surface_from_hit(context, rays[i], *hits[i], points[i].x, points[i].y, with_differentials);
    else
      out[i] = kMiss;
  }
}

SurfaceSample surface_from_hit(const SampleContext& context, const Ray& ray, const RayHit& hit_ref,
                               double x, double y, bool with_differentials) {
  SurfaceSample s;
  const RayHit* hit = &hit_ref;
  const Mesh& mesh = *context.mesh;
  const std::uint32_t f = hit->triangle;
  const glm::dvec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
  const double w0 = 1.0 - hit->u - hit->v;

  s.hit = true;
  s.triangle = f;
  s.object_id = mesh.object_ids.empty() ? 0u : mesh.object_ids[f];
  s.material_id = mesh.material_ids.empty() ? 0u : mesh.material_ids[f];
  s.position = ray.origin + hit->t * ray.direction;

  glm::dvec3 ng = glm::cross(b - a, c - a);
  const double ng_len = glm::length(ng);
  ng = ng_len > 0.0 ? ng / ng_len : -ray.direction;
  const glm::vec3* cn = &context.corner_normals[3 * std::size_t(f)];
  glm::dvec3 ns = w0 * glm::dvec3(cn[0]) + hit->u * glm::dvec3(cn[1]) + hit->v * glm::dvec3(cn[2]);
  const double ns_len = glm::length(ns);
  ns = ns_len > 0.0 ? ns / ns_len : ng;
  // Imported normals that disagree with the winding follow the geometry's side.
  if (glm::dot(ns, ng) < 0.0) ns = -ns;
  // Back faces seen through holes or of inside-out meshes are shaded as their visible side.
  if (glm::dot(ng, ray.direction) > 0.0) {
    ng = -ng;
    ns = -ns;
  }
  const glm::dmat3& rot = context.camera_from_world_rotation;
  s.normal = glm::vec3(glm::normalize(rot * ns));
  s.geometric_normal = glm::vec3(glm::normalize(rot * ng));
  s.view = glm::vec3(glm::normalize(rot * -ray.direction));
  // Camera-space -z: the distance along the view axis from the eye's plane.
  s.depth = float(glm::dot(s.position - context.projector.eye(), context.projector.forward()));
  if (mesh.has_uvs()) s.uv = interpolate_uv(mesh, f, {hit->u, hit->v});

  if (with_differentials) {
    const Ray rx = context.projector.clipped_ray(x + 1.0, y);
    const Ray ry = context.projector.clipped_ray(x, y + 1.0);
    const std::optional<glm::dvec3> px = hit_plane(rx, s.position, ng);
    const std::optional<glm::dvec3> py = hit_plane(ry, s.position, ng);
    if (px && py) {
      s.dpos_dx = glm::vec3(*px - s.position);
      s.dpos_dy = glm::vec3(*py - s.position);
      if (mesh.has_uvs()) {
        s.duv_dx = interpolate_uv(mesh, f, barycentrics(*px, a, b, c)) - s.uv;
        s.duv_dy = interpolate_uv(mesh, f, barycentrics(*py, a, b, c)) - s.uv;
      }
    }
  }
  return s;
}

namespace {

// PCG-style integer hash: stateless, so every tile draws the same jitter in any thread order.

}  // namespace

SamplePattern make_sample_pattern(int n, std::uint32_t seed) {
  SamplePattern p;
  p.n = std::max(n, 1);
  p.cols = int(std::ceil(std::sqrt(double(p.n))));
  p.rows = (p.n + p.cols - 1) / p.cols;
  p.inv_cols = 1.0 / p.cols;
  p.inv_rows = 1.0 / p.rows;
  p.seed_hash = mix32(seed);
  return p;
}

glm::dvec2 sample_position(int px, int py, int k, const SamplePattern& p) {
  if (p.n <= 1) return {px + 0.5, py + 0.5};
  const std::uint32_t h = mix32(std::uint32_t(px) * 0x9e3779b1u ^ std::uint32_t(py) * 0x85ebca6bu ^
                                 std::uint32_t(k) * 0xc2b2ae35u ^ p.seed_hash);
  const double jx = unit_interval(h), jy = unit_interval(mix32(h));
  const int column = k % p.cols, row = k / p.cols;
  return {px + (double(column) + jx) * p.inv_cols, py + (double(row) + jy) * p.inv_rows};
}

glm::dvec2 sample_position(int px, int py, int k, int n, std::uint32_t seed) {
  return sample_position(px, py, k, make_sample_pattern(n, seed));
}

GBuffer build_gbuffer(const Mesh& mesh, const RayScene& scene, const Camera& camera, int samples,
                      std::uint32_t seed, double crease_degrees) {
  LW_CHECK(samples >= 1);
  const std::vector<glm::vec3> normals = shading_normals(mesh, crease_degrees);
  const SampleContext context = make_sample_context(mesh, scene, camera, normals);
  GBuffer g;
  g.width = camera.width;
  g.height = camera.height;
  const std::size_t count = std::size_t(g.width) * std::size_t(g.height);
  g.depth.assign(count, std::numeric_limits<float>::infinity());
  g.normal.assign(count, glm::vec3(0.0f));
  g.uv.assign(count, glm::vec2(0.0f));
  g.triangle.assign(count, kNoSurface);
  g.object_id.assign(count, kNoSurface);
  g.material_id.assign(count, kNoSurface);
  g.coverage.assign(count, 0.0f);
  tbb::parallel_for(tbb::blocked_range2d<int>(0, g.height, 16, 0, g.width, 16),
                    [&](const tbb::blocked_range2d<int>& r) {
    for (int y = r.rows().begin(); y < r.rows().end(); ++y)
      for (int x = r.cols().begin(); x < r.cols().end(); ++x) {
        const std::size_t i = g.index(x, y);
        const SurfaceSample s = trace_sample(context, x + 0.5, y + 0.5, false);
        if (s.hit) {
          g.depth[i] = s.depth;
          g.normal[i] = s.normal;
          g.uv[i] = s.uv;
          g.triangle[i] = s.triangle;
          g.object_id[i] = s.object_id;
          g.material_id[i] = s.material_id;
        }
        if (samples == 1) {
          g.coverage[i] = s.hit ? 1.0f : 0.0f;
          continue;
        }
        int hits = 0;
        for (int k = 0; k < samples; ++k) {
          const glm::dvec2 p = sample_position(x, y, k, samples, seed);
          hits += context.scene->intersect(context.projector.clipped_ray(p.x, p.y)) ? 1 : 0;
        }
        g.coverage[i] = float(hits) / float(samples);
      }
  });
  return g;
}

}  // namespace lw
