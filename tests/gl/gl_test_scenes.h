#pragma once
// Scenes and reference lines for the GL tests, built here (tests never read /work/shared).
#include <map>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/camera.h"
#include "geometry/mesh.h"
#include "geometry/polyline.h"
#include "geometry/primitives.h"
#include "geometry/topology.h"
#include "shading/gl/gl_context.h"

namespace lw::gltest {

// Makes the shared headless context current, or fails the test with EGL's reason: a machine
// without a usable EGL must not pass these tests silently.
inline bool have_context() {
  try {
    shared_headless_context();
    return true;
  } catch (const GlError& error) {
    ADD_FAILURE() << "no headless OpenGL 4.5 context: " << error.what();
    return false;
  }
}

inline Camera square_camera(int size) {
  Camera c;
  c.width = size;
  c.height = size;
  return c;
}

inline Polyline segment_line(const Camera& camera, const glm::dvec3& a, const glm::dvec3& b) {
  const ImagePoint pa = project(camera, a), pb = project(camera, b);
  Polyline line;
  line.points = {{pa.x, pa.y, pa.depth}, {pb.x, pb.y, pb.depth}};
  return line;
}

// Is triangle f front facing from the camera's eye (perspective) / direction (orthographic)?
inline bool front_facing(const Mesh& mesh, const Camera& camera, std::uint32_t f) {
  const glm::dvec3 n = glm::cross(mesh.corner(f, 1) - mesh.corner(f, 0), mesh.corner(f, 2) - mesh.corner(f, 0));
  const glm::dvec3 to_eye = camera.projection == Projection::perspective
                                ? camera_eye(camera) - mesh.corner(f, 0)
                                : -camera_forward(camera);
  return glm::dot(n, to_eye) > 0.0;
}

// The mesh contour edges (between a front- and a back-facing triangle) as vertex pairs.
inline std::vector<std::pair<std::uint32_t, std::uint32_t>> mesh_contour_edges(const Mesh& mesh, const Topology& topology,
                                                                                 const Camera& camera) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const TopoEdge& e : topology.edges) {
    if (!e.is_manifold()) continue;
    if (front_facing(mesh, camera, e.face0) != front_facing(mesh, camera, e.face1)) edges.emplace_back(e.v0, e.v1);
  }
  return edges;
}

// Edges joined at shared vertices into image-space polylines (closed loops where they close),
// as the exact path's chaining would: a reference for the tests, which cannot link lines/.
inline std::vector<Polyline> chain_edges(const Mesh& mesh, const Camera& camera,
                                         const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
  std::map<std::uint32_t, std::vector<std::size_t>> around;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    around[edges[i].first].push_back(i);
    around[edges[i].second].push_back(i);
  }
  std::vector<bool> used(edges.size(), false);
  const auto point = [&](std::uint32_t v) {
    const ImagePoint p = project(camera, mesh.position(v));
    return glm::dvec3(p.x, p.y, p.depth);
  };
  const auto walk = [&](std::size_t first, std::uint32_t from) {
    Polyline line;
    line.points.push_back(point(from));
    std::size_t e = first;
    std::uint32_t v = from;
    while (true) {
      used[e] = true;
      v = edges[e].first == v ? edges[e].second : edges[e].first;
      const std::vector<std::size_t>& next = around[v];
      std::size_t chosen = edges.size();
      if (next.size() == 2)
        for (const std::size_t n : next)
          if (!used[n]) chosen = n;
      if (v == from && next.size() == 2) {
        line.closed = true;
        break;
      }
      line.points.push_back(point(v));
      if (chosen == edges.size()) break;
      e = chosen;
    }
    return line;
  };
  std::vector<Polyline> lines;
  // Open chains from their ends (vertices not of degree 2) first, then the loops.
  for (const auto& [v, list] : around)
    if (list.size() != 2)
      for (const std::size_t e : list)
        if (!used[e]) lines.push_back(walk(e, v));
  for (std::size_t e = 0; e < edges.size(); ++e)
    if (!used[e]) lines.push_back(walk(e, edges[e].first));
  return lines;
}

inline std::vector<Polyline> mesh_contour_lines(const Mesh& mesh, const Topology& topology, const Camera& camera) {
  return chain_edges(mesh, camera, mesh_contour_edges(mesh, topology, camera));
}

}  // namespace lw::gltest
