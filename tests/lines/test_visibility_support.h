#pragma once
// Helpers for the visibility and chaining tests: feature edges built straight from a Topology
// (independent of lines/extract.cpp), cameras, and a slow reference for visible length.
#include <cmath>
#include <span>
#include <vector>

#include "geometry/camera.h"
#include "geometry/mesh.h"
#include "geometry/polyline.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "lines/visibility.h"

namespace lw::testing {

inline FeatureEdge edge_feature(const Mesh& mesh, const Topology& topology, std::uint32_t e, LineType type) {
  const TopoEdge& edge = topology.edges[e];
  FeatureEdge f;
  f.a = mesh.position(edge.v0);
  f.b = mesh.position(edge.v1);
  f.type = type;
  f.edge = e;
  f.faces = {edge.face0, edge.face1};
  return f;
}

// Front-facing: the face's plane faces the eye (perspective) or against the view direction.
inline bool front_facing(const Mesh& mesh, const Topology& topology, const Camera& camera, std::uint32_t f) {
  const glm::dvec3 centroid = (mesh.corner(f, 0) + mesh.corner(f, 1) + mesh.corner(f, 2)) / 3.0;
  return glm::dot(topology.face_normals[f], view_direction_to(camera, centroid)) < 0.0;
}

struct TestFeatures {
  std::vector<FeatureEdge> contours, borders, creases;
  std::vector<FeatureEdge> occluders;  // contours + borders + non-manifold
  std::vector<FeatureEdge> all;        // contours, borders, creases
};

// Mesh contours (one front, one back face), borders, and creases over crease_degrees.
inline TestFeatures test_features(const Mesh& mesh, const Topology& topology, const Camera& camera,
                                  double crease_degrees = 30.0) {
  TestFeatures out;
  std::vector<char> front(mesh.triangle_count());
  for (std::uint32_t f = 0; f < mesh.triangle_count(); ++f) front[f] = front_facing(mesh, topology, camera, f);
  const double crease = crease_degrees * 3.14159265358979323846 / 180.0;
  for (std::uint32_t e = 0; e < topology.edges.size(); ++e) {
    const TopoEdge& edge = topology.edges[e];
    if (edge.is_border()) {
      out.borders.push_back(edge_feature(mesh, topology, e, LineType::border));
    } else if (edge.is_manifold()) {
      if (front[edge.face0] != front[edge.face1])
        out.contours.push_back(edge_feature(mesh, topology, e, LineType::contour));
      if (edge.dihedral > crease)
        out.creases.push_back(edge_feature(mesh, topology, e, edge.convex ? LineType::ridge : LineType::valley));
    } else {
      out.occluders.push_back(edge_feature(mesh, topology, e, LineType::nonmanifold));
    }
  }
  out.occluders.insert(out.occluders.end(), out.contours.begin(), out.contours.end());
  out.occluders.insert(out.occluders.end(), out.borders.begin(), out.borders.end());
  out.all = out.contours;
  out.all.insert(out.all.end(), out.borders.begin(), out.borders.end());
  out.all.insert(out.all.end(), out.creases.begin(), out.creases.end());
  return out;
}

inline Camera perspective_intrinsics(int width = 800, int height = 600, double fov = 40.0) {
  Camera c;
  c.projection = Projection::perspective;
  c.fov_y_degrees = fov;
  c.width = width;
  c.height = height;
  return c;
}

inline Camera ortho_intrinsics(double ortho_height, int width, int height) {
  Camera c;
  c.projection = Projection::orthographic;
  c.ortho_height = ortho_height;
  c.width = width;
  c.height = height;
  return c;
}

inline VisibilityOptions exact_all_levels() {
  VisibilityOptions o;
  o.cleanup = false;
  o.max_qi = 1000;
  return o;
}

inline glm::dvec3 point_at(const FeatureEdge& f, double t) { return f.a + t * (f.b - f.a); }

inline double image_length(const Camera& camera, const FeatureEdge& f, double t0, double t1) {
  const ImagePoint p = project(camera, point_at(f, t0)), q = project(camera, point_at(f, t1));
  return std::hypot(q.x - p.x, q.y - p.y);
}

inline double world_length(const FeatureEdge& f, const EdgePiece& p) { return glm::length(f.b - f.a) * (p.t1 - p.t0); }

// Sum of image lengths of pieces with qi in [lo, hi].
inline double pieces_px(const Camera& camera, std::span<const FeatureEdge> features, std::span<const EdgePiece> pieces,
                        int lo = 0, int hi = 0) {
  double sum = 0;
  for (const EdgePiece& p : pieces)
    if (p.qi >= lo && p.qi <= hi) sum += image_length(camera, features[p.feature], p.t0, p.t1);
  return sum;
}

// Slow reference: `samples` rays per feature edge, each standing for its 1/samples of the edge,
// ignoring the edge's own faces and every hit closer than 1e-4 of the scene radius (a simpler
// rule than the fast path's, which ignores only the vertex neighbours that near).
inline double reference_visible_px(const Mesh& mesh, const Topology& topology, const RayScene& scene,
                                   const Camera& camera, std::span<const FeatureEdge> features, int samples = 200) {
  (void)mesh;
  const glm::dvec3 eye = camera_eye(camera), forward = camera_forward(camera);
  double visible = 0;
  for (const FeatureEdge& f : features) {
    std::vector<std::uint32_t> own;
    if (f.edge != kNoEdge)
      for (const std::uint32_t face : topology.faces_of(f.edge)) own.push_back(face);
    for (const std::uint32_t face : f.faces)
      if (face != kNoFace) own.push_back(face);
    for (int k = 0; k < samples; ++k) {
      const double t0 = double(k) / samples, t1 = double(k + 1) / samples, tm = 0.5 * (t0 + t1);
      const glm::dvec3 p = point_at(f, tm);
      const ImagePoint ip = project(camera, p);
      if (ip.depth < camera.near_plane || ip.depth > camera.far_plane) continue;
      if (ip.x < 0 || ip.x > camera.width || ip.y < 0 || ip.y > camera.height) continue;
      Ray ray;
      ray.origin = p;
      double rate = 1.0;
      if (camera.projection == Projection::perspective) {
        ray.direction = glm::normalize(eye - p);
        rate = -glm::dot(ray.direction, forward);
      } else {
        ray.direction = -forward;
      }
      ray.tmin = 1e-4 * scene.scene_radius();
      ray.tmax = (ip.depth - camera.near_plane) / rate;
      if (ray.tmax > ray.tmin && scene.occluded(ray, own)) continue;
      visible += image_length(camera, f, t0, t1);
    }
  }
  return visible;
}

}  // namespace lw::testing
