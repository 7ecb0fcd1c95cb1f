// Smooth contours (Hertzmann and Zorin 2000): g = n.(eye - p) is interpolated linearly over
// each triangle from its corner normals; the contour is g's zero set, one straight segment per
// triangle whose corners change sign.
#include <array>
#include <optional>

#include <tbb/parallel_for.h>

#include "geometry/error.h"
#include "geometry/normals.h"
#include "lines/extract_detail.h"

namespace lw::detail {
namespace {

// Corner normals that differ by more than about 0.8 degrees count as a jump (hard edge).
constexpr double kSameNormalCos = 0.9999;

struct ViewField {
  bool perspective = true;
  glm::dvec3 eye{0.0};
  glm::dvec3 toward_viewer{0.0};

  explicit ViewField(const Camera& camera)
      : perspective(camera.projection == Projection::perspective),
        eye(camera_eye(camera)),
        toward_viewer(-camera_forward(camera)) {}

  double operator()(const glm::dvec3& n, const glm::dvec3& p) const {
    return glm::dot(n, perspective ? eye - p : toward_viewer);
  }
};

int corner_of(const Mesh& mesh, std::uint32_t f, std::uint32_t v) {
  const glm::uvec3& t = mesh.triangles[f];
  return t[0] == v ? 0 : (t[1] == v ? 1 : 2);
}

bool same_normal(const glm::vec3& a, const glm::vec3& b) {
  return glm::dot(glm::dvec3(a), glm::dvec3(b)) >= kSameNormalCos;
}

// Where g crosses zero on the edge between corners i and j of face f. Interpolated from the
// vertex with the smaller index, so both triangles of a smooth edge compute the same point
// bit for bit and the segments chain exactly.
glm::dvec3 zero_crossing(const Mesh& mesh, std::uint32_t f, const std::array<double, 3>& g, int i,
                         int j) {
  if (mesh.triangles[f][i] > mesh.triangles[f][j]) std::swap(i, j);
  const glm::dvec3 pi = mesh.corner(f, i), pj = mesh.corner(f, j);
  const double t = g[std::size_t(i)] / (g[std::size_t(i)] - g[std::size_t(j)]);
  return pi + t * (pj - pi);
}

std::optional<FeatureEdge> smooth_segment(const Mesh& mesh, const ViewField& field,
                                          std::span<const glm::vec3> corner_normals,
                                          std::uint32_t f) {
  std::array<double, 3> g{};
  std::array<bool, 3> positive{};
  for (int k = 0; k < 3; ++k) {
    const auto c = std::size_t(3 * std::size_t(f) + std::size_t(k));
    g[std::size_t(k)] = field(glm::dvec3(corner_normals[c]), mesh.corner(f, k));
    // g == 0 counts as negative: a curve through a vertex then ends exactly on it (t = 0).
    positive[std::size_t(k)] = g[std::size_t(k)] > 0.0;
  }
  if (positive[0] == positive[1] && positive[1] == positive[2]) return std::nullopt;
  std::array<glm::dvec3, 2> ends;
  int n = 0;
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3;
    if (positive[std::size_t(k)] != positive[std::size_t(k1)])
      ends[std::size_t(n++)] = zero_crossing(mesh, f, g, k, k1);
  }
  LW_CHECK(n == 2);
  FeatureEdge fe;
  fe.a = ends[0];
  fe.b = ends[1];
  fe.type = LineType::contour;
  fe.edge = kNoEdge;
  fe.faces = {f, kNoFace};
  return fe;
}

}  // namespace

std::vector<glm::vec3> smooth_contour_normals(const Mesh& mesh, const Topology& topology,
                                              double crease_degrees) {
  if (mesh.has_normals()) {
    LW_CHECK(mesh.corner_normals.size() == 3 * mesh.triangle_count());
    return mesh.corner_normals;
  }
  return compute_corner_normals(mesh, topology, crease_degrees);
}

std::vector<std::uint8_t> normal_seam_edges(const Mesh& mesh, const Topology& topology,
                                            std::span<const glm::vec3> corner_normals) {
  std::vector<std::uint8_t> seams(topology.edges.size(), 0);
  tbb::parallel_for(std::size_t(0), seams.size(), [&](std::size_t e) {
    const TopoEdge& edge = topology.edges[e];
    if (edge.is_border()) return;
    if (edge.is_nonmanifold()) {
      seams[e] = 1;
      return;
    }
    for (const std::uint32_t v : {edge.v0, edge.v1}) {
      const glm::vec3& n0 = corner_normals[3 * std::size_t(edge.face0) + std::size_t(corner_of(mesh, edge.face0, v))];
      const glm::vec3& n1 = corner_normals[3 * std::size_t(edge.face1) + std::size_t(corner_of(mesh, edge.face1, v))];
      if (!same_normal(n0, n1)) seams[e] = 1;
    }
  });
  return seams;
}

std::vector<FeatureEdge> find_smooth_contours(const Mesh& mesh, const Camera& camera,
                                              std::span<const glm::vec3> corner_normals) {
  LW_CHECK(corner_normals.size() == 3 * mesh.triangle_count());
  const ViewField field(camera);
  const std::size_t face_count = mesh.triangle_count();
  // Two passes (which faces, then their segments) keep face order without a #F temporary.
  std::vector<std::uint8_t> crosses(face_count, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, face_count, 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t f = r.begin(); f != r.end(); ++f)
                        crosses[f] = smooth_segment(mesh, field, corner_normals, std::uint32_t(f)).has_value();
                    });
  std::vector<std::uint32_t> faces;
  for (std::size_t f = 0; f < face_count; ++f)
    if (crosses[f]) faces.push_back(std::uint32_t(f));
  std::vector<FeatureEdge> out(faces.size());
  tbb::parallel_for(std::size_t(0), faces.size(), [&](std::size_t i) {
    out[i] = *smooth_segment(mesh, field, corner_normals, faces[i]);
  });
  return out;
}

}  // namespace lw::detail
