// Per-view refinement along the smooth contour (see view_mesh.h). Linear in the faces: one
// parallel pass finds the crossed faces, the split points are found on their edges only, and
// one pass in face order writes the view mesh.
#include "lines/view_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "geometry/error.h"
#include "lines/extract_detail.h"

namespace lw {
namespace {

// Shape factor of the Phong lift: 1/2 puts edge points on the osculating circle (view_mesh.h).
constexpr double kPhongShape = 0.5;

// A point on the contour along one input edge, parameter t from edge.v0 (the smaller index).
struct EdgeSplit {
  std::uint32_t edge = kNoEdge;
  std::uint32_t face = kNoFace;  // the face whose corner normals placed it
  double t = 0.5;
  glm::dvec3 position{0.0};
};

glm::dvec3 corner_normal(std::span<const glm::vec3> normals, std::uint32_t f, int k) {
  return glm::dvec3(normals[3 * std::size_t(f) + std::size_t(k)]);
}

int corner_of(const Mesh& mesh, std::uint32_t f, std::uint32_t v) {
  const glm::uvec3& t = mesh.triangles[f];
  return t[0] == v ? 0 : (t[1] == v ? 1 : 2);
}

// The point at t between p0 and p1, lifted toward the Phong surface of normals n0 and n1.
glm::dvec3 phong_point(const glm::dvec3& p0, const glm::dvec3& n0, const glm::dvec3& p1, const glm::dvec3& n1,
                       double t) {
  const glm::dvec3 p = (1.0 - t) * p0 + t * p1;
  const glm::dvec3 lift = (1.0 - t) * glm::dot(p0 - p, n0) * n0 + t * glm::dot(p1 - p, n1) * n1;
  return p + kPhongShape * lift;
}

// Where g = 0 along the edge (p0, n0) -> (p1, n1), g(0) and g(1) of opposite signs: the
// Illinois variant of regula falsi, which keeps the bracket and converges superlinearly.
double zero_on_edge(const detail::ViewField& field, const glm::dvec3& p0, const glm::dvec3& n0,
                    const glm::dvec3& p1, const glm::dvec3& n1, bool lifted) {
  auto g = [&](double t) {
    const glm::dvec3 n = (1.0 - t) * n0 + t * n1;
    return field(n, lifted ? phong_point(p0, n0, p1, n1, t) : (1.0 - t) * p0 + t * p1);
  };
  double a = 0.0, b = 1.0, ga = g(a), gb = g(b);
  int side = 0;
  for (int i = 0; i < 60 && b - a > 1e-13; ++i) {
    const double t = ga == gb ? 0.5 * (a + b) : std::clamp((a * gb - b * ga) / (gb - ga), a, b);
    const double gt = g(t);
    if (gt == 0.0) return t;
    if ((gt > 0.0) == (ga > 0.0)) {
      a = t, ga = gt;
      if (side == -1) gb *= 0.5;
      side = -1;
    } else {
      b = t, gb = gt;
      if (side == 1) ga *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (a + b);
}

// Whether the corner normals of the faces on both sides of e agree at both ends (a smooth
// edge of the surface, so a point on it may be lifted off the flat edge).
bool is_smooth_edge(const Mesh& mesh, const Topology& topology, std::span<const glm::vec3> normals,
                    std::uint32_t e) {
  const TopoEdge& edge = topology.edges[e];
  if (edge.is_nonmanifold()) return false;
  if (edge.is_border()) return true;
  for (const std::uint32_t v : {edge.v0, edge.v1}) {
    const glm::dvec3 a = corner_normal(normals, edge.face0, corner_of(mesh, edge.face0, v));
    const glm::dvec3 b = corner_normal(normals, edge.face1, corner_of(mesh, edge.face1, v));
    if (glm::dot(a, b) < kSameNormalCos) return false;
  }
  return true;
}

EdgeSplit place_split(const Mesh& mesh, const Topology& topology, std::span<const glm::vec3> normals,
                      const detail::ViewField& field, std::uint32_t e, std::uint32_t f) {
  const TopoEdge& edge = topology.edges[e];
  const glm::dvec3 p0 = mesh.position(edge.v0), p1 = mesh.position(edge.v1);
  const glm::dvec3 n0 = corner_normal(normals, f, corner_of(mesh, f, edge.v0));
  const glm::dvec3 n1 = corner_normal(normals, f, corner_of(mesh, f, edge.v1));
  const bool lifted = is_smooth_edge(mesh, topology, normals, e);
  EdgeSplit s;
  s.edge = e;
  s.face = f;
  s.t = zero_on_edge(field, p0, n0, p1, n1, lifted);
  s.position = lifted ? phong_point(p0, n0, p1, n1, s.t) : (1.0 - s.t) * p0 + s.t * p1;
  return s;
}

// Signs of g at the corners of f (g == 0 counts as negative, as a vertex on the curve then
// belongs to one side and the curve ends exactly on it).
std::array<bool, 3> positive_corners(const Mesh& mesh, const detail::ViewField& field,
                                     std::span<const glm::vec3> normals, std::uint32_t f) {
  std::array<bool, 3> positive{};
  for (int k = 0; k < 3; ++k) positive[std::size_t(k)] = field(corner_normal(normals, f, k), mesh.corner(f, k)) > 0.0;
  return positive;
}

// One face of the view mesh being written.
struct Corner {
  std::uint32_t vertex = 0;
  glm::vec3 normal{0.0f};
  double along = 0.0;  // a new vertex on face edge k: its parameter from corner k to k + 1
};

// A point of face f at barycentric b, on the Phong triangle of its corner normals (the same
// shape factor as on the edges, so the surface is watertight with phong_point), with the
// interpolated normal there.
struct SurfacePoint {
  glm::dvec3 position{0.0};
  glm::dvec3 normal{0.0};
};

SurfacePoint phong_triangle(const Mesh& mesh, std::span<const glm::vec3> normals, std::uint32_t f, const glm::dvec3& b) {
  std::array<glm::dvec3, 3> p, n;
  for (int k = 0; k < 3; ++k) {
    p[std::size_t(k)] = mesh.corner(f, k);
    n[std::size_t(k)] = corner_normal(normals, f, k);
  }
  SurfacePoint out;
  out.position = b[0] * p[0] + b[1] * p[1] + b[2] * p[2];
  glm::dvec3 lift(0.0);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::size_t j = (i + 1) % 3;
    lift -= b[int(i)] * b[int(j)] * (glm::dot(p[j] - p[i], n[i]) * n[i] + glm::dot(p[i] - p[j], n[j]) * n[j]);
  }
  out.position += kPhongShape * lift;
  out.normal = b[0] * n[0] + b[1] * n[1] + b[2] * n[2];
  return out;
}

// Where the smooth contour crosses the line from the midpoint of its chord (barycentric m)
// toward the apex corner a, between the opposite edge and the apex (which lie on opposite
// sides): the curve's own point between its two edge points, so the drawn chord is halved.
SurfacePoint contour_midpoint(const Mesh& mesh, std::span<const glm::vec3> normals, const detail::ViewField& field,
                              std::uint32_t f, int a, const glm::dvec3& m) {
  glm::dvec3 apex(0.0);
  apex[a] = 1.0;
  auto at = [&](double s) { return phong_triangle(mesh, normals, f, m + s * (apex - m)); };
  auto g = [&](double s) {
    const SurfacePoint q = at(s);
    return field(q.normal, q.position);
  };
  double lo = -m[a] / (1.0 - m[a]), hi = 1.0, glo = g(lo), ghi = g(hi);
  if ((glo > 0.0) == (ghi > 0.0)) return at(0.0);
  int side = 0;
  for (int i = 0; i < 60 && hi - lo > 1e-13; ++i) {
    const double s = std::clamp((lo * ghi - hi * glo) / (ghi - glo), lo, hi);
    const double gs = g(s);
    if (gs == 0.0) return at(s);
    if ((gs > 0.0) == (glo > 0.0)) {
      lo = s, glo = gs;
      if (side == -1) ghi *= 0.5;
      side = -1;
    } else {
      hi = s, ghi = gs;
      if (side == 1) glo *= 0.5;
      side = 1;
    }
  }
  return at(0.5 * (lo + hi));
}

class ViewMeshWriter {
 public:
  ViewMeshWriter(const Mesh& mesh, const detail::ViewField& field, std::span<const std::uint8_t> faceted, ViewMesh& out)
      : mesh_(mesh), field_(field), faceted_(faceted), out_(out) {}

  void emit(std::uint32_t parent, const Corner& a, const Corner& b, const Corner& c) {
    out_.mesh.triangles.emplace_back(a.vertex, b.vertex, c.vertex);
    out_.mesh.corner_normals.insert(out_.mesh.corner_normals.end(), {a.normal, b.normal, c.normal});
    if (!mesh_.object_ids.empty()) out_.mesh.object_ids.push_back(mesh_.object_ids[parent]);
    if (!mesh_.material_ids.empty()) out_.mesh.material_ids.push_back(mesh_.material_ids[parent]);
    out_.parent_faces.push_back(parent);
    out_.faceted_faces.push_back(faceted_[parent]);
  }

  glm::dvec3 position(const Corner& c) const { return glm::dvec3(out_.mesh.positions[c.vertex]); }
  Corner add_vertex(const SurfacePoint& p) {
    out_.mesh.positions.push_back(glm::vec3(p.position));
    const double len = glm::length(p.normal);
    return {std::uint32_t(out_.mesh.positions.size() - 1), glm::vec3(len > 0.0 ? p.normal / len : p.normal)};
  }

 private:
  const Mesh& mesh_;
  const detail::ViewField& field_;
  std::span<const std::uint8_t> faceted_;
  ViewMesh& out_;
};

// Writes the faces of input face f, whose edges k carry the new vertices split[k] (or none).
void write_face(const Mesh& mesh, std::span<const glm::vec3> normals, const detail::ViewField& field,
                std::uint32_t f, const std::array<std::optional<Corner>, 3>& split, ViewMeshWriter& out) {
  std::array<Corner, 3> c;
  for (int k = 0; k < 3; ++k) c[std::size_t(k)] = {mesh.triangles[f][k], normals[3 * std::size_t(f) + std::size_t(k)]};
  const int count = int(split[0].has_value()) + int(split[1].has_value()) + int(split[2].has_value());
  auto at = [](int k) { return std::size_t(k % 3); };
  if (count == 0) {
    out.emit(f, c[0], c[1], c[2]);
  } else if (count == 1) {
    const int k = split[0] ? 0 : (split[1] ? 1 : 2);
    const Corner& m = *split[at(k)];
    out.emit(f, c[at(k)], m, c[at(k + 2)]);
    out.emit(f, m, c[at(k + 1)], c[at(k + 2)]);
  } else if (count == 2) {
    // The apex a is the corner both split edges meet at: edges (a, b) and (c, a).
    const int k = split[0] && split[2] ? 0 : (split[1] && split[0] ? 1 : 2);
    const Corner &a = c[at(k)], &b = c[at(k + 1)], &cc = c[at(k + 2)];
    const Corner &p = *split[at(k)], &q = *split[at(k + 2)];
    // The contour runs p, m, q: m is its point inside the face, which halves the chord.
    glm::dvec3 mid(0.0);
    mid[k] = 1.0 - 0.5 * (p.along + (1.0 - q.along));
    mid[(k + 1) % 3] = 0.5 * p.along;
    mid[(k + 2) % 3] = 0.5 * (1.0 - q.along);
    const Corner m = out.add_vertex(contour_midpoint(mesh, normals, field, f, k, mid));
    out.emit(f, a, p, m);
    out.emit(f, a, m, q);
    out.emit(f, p, b, m);
    out.emit(f, b, cc, m);
    out.emit(f, cc, q, m);
  } else {
    const Corner &m0 = *split[0], &m1 = *split[1], &m2 = *split[2];
    out.emit(f, c[0], m0, m2);
    out.emit(f, m0, c[1], m1);
    out.emit(f, m2, m1, c[2]);
    out.emit(f, m0, m1, m2);
  }
}

// Creases, material and object lines belong to the input mesh: an edge inside one input face
// is flat, an edge along an input edge keeps that edge's dihedral angle.
void inherit_dihedrals(const Topology& input, const std::vector<std::uint32_t>& parents, Topology& topology) {
  tbb::parallel_for(std::size_t(0), topology.edges.size(), [&](std::size_t e) {
    TopoEdge& edge = topology.edges[e];
    if (!edge.is_manifold()) return;
    const std::uint32_t p0 = parents[edge.face0], p1 = parents[edge.face1];
    edge.dihedral = 0.0;
    edge.convex = true;
    if (p0 == p1) return;
    for (const std::uint32_t ie : input.face_edges[p0]) {
      if (ie == kNoEdge) continue;
      const auto faces = input.faces_of(ie);
      if (std::find(faces.begin(), faces.end(), p1) == faces.end()) continue;
      edge.dihedral = input.edges[ie].dihedral;
      edge.convex = input.edges[ie].convex;
      return;
    }
  });
}

}  // namespace

bool is_faceted(const Mesh& mesh, const Topology& topology, std::span<const glm::vec3> corner_normals,
                std::uint32_t f) {
  (void)mesh;
  const glm::dvec3& n = topology.face_normals[f];
  if (n == glm::dvec3(0.0)) return true;
  for (int k = 0; k < 3; ++k)
    if (glm::dot(corner_normal(corner_normals, f, k), n) < kSameNormalCos) return false;
  return true;
}

std::optional<ViewMesh> refine_for_view(const Mesh& mesh, const Topology& topology, const Camera& camera,
                                        std::span<const glm::vec3> corner_normals) {
  const std::size_t face_count = mesh.triangle_count();
  LW_CHECK(corner_normals.size() == 3 * face_count);
  LW_CHECK(topology.face_edges.size() == face_count);
  const detail::ViewField field(camera);

  // Crossed faces: smooth, with corners on both sides of g = 0.
  std::vector<std::uint8_t> crossed(face_count, 0), faceted(face_count, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, face_count, 4096), [&](const auto& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f) {
      const std::array<bool, 3> s = positive_corners(mesh, field, corner_normals, std::uint32_t(f));
      faceted[f] = is_faceted(mesh, topology, corner_normals, std::uint32_t(f));
      crossed[f] = !(s[0] == s[1] && s[1] == s[2]) && !faceted[f];
    }
  });
  // The edges they cross, each placed once, by its first crossed face (deterministic).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> wanted;  // (edge, face)
  std::size_t crossed_count = 0;
  for (std::uint32_t f = 0; f < face_count; ++f) {
    if (!crossed[f]) continue;
    ++crossed_count;
    const std::array<bool, 3> s = positive_corners(mesh, field, corner_normals, f);
    for (int k = 0; k < 3; ++k)
      if (s[std::size_t(k)] != s[std::size_t((k + 1) % 3)] && topology.face_edges[f][std::size_t(k)] != kNoEdge)
        wanted.emplace_back(topology.face_edges[f][std::size_t(k)], f);
  }
  if (wanted.empty()) return std::nullopt;
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end(), [](const auto& x, const auto& y) { return x.first == y.first; }),
               wanted.end());
  std::vector<EdgeSplit> splits(wanted.size());
  tbb::parallel_for(std::size_t(0), wanted.size(), [&](std::size_t i) {
    splits[i] = place_split(mesh, topology, corner_normals, field, wanted[i].first, wanted[i].second);
  });

  ViewMesh view;
  view.stats.crossed_faces = crossed_count;
  view.stats.split_edges = splits.size();
  Mesh& out = view.mesh;
  out.positions = mesh.positions;
  for (const EdgeSplit& s : splits) out.positions.push_back(glm::vec3(s.position));
  out.materials = mesh.materials;
  out.object_names = mesh.object_names;
  out.source = mesh.source;
  const std::size_t reserve = face_count + 2 * splits.size() + 16;
  out.triangles.reserve(reserve);
  out.corner_normals.reserve(3 * reserve);
  view.parent_faces.reserve(reserve);

  auto split_of = [&](std::uint32_t e) -> const EdgeSplit* {
    const auto it = std::lower_bound(splits.begin(), splits.end(), e,
                                     [](const EdgeSplit& s, std::uint32_t x) { return s.edge < x; });
    return it != splits.end() && it->edge == e ? &*it : nullptr;
  };
  view.faceted_faces.reserve(reserve);
  ViewMeshWriter writer(mesh, field, faceted, view);
  const auto first_new = std::uint32_t(mesh.positions.size());
  view.first_new_vertex = first_new;
  for (std::uint32_t f = 0; f < face_count; ++f) {
    std::array<std::optional<Corner>, 3> split;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t e = topology.face_edges[f][std::size_t(k)];
      const EdgeSplit* s = e == kNoEdge ? nullptr : split_of(e);
      if (!s) continue;
      // This face's own normal there: its corner normals interpolated along its edge k.
      const int k1 = (k + 1) % 3;
      const double along = mesh.triangles[f][k] == topology.edges[e].v0 ? s->t : 1.0 - s->t;
      const glm::dvec3 n = (1.0 - along) * corner_normal(corner_normals, f, k) + along * corner_normal(corner_normals, f, k1);
      const double len = glm::length(n);
      split[std::size_t(k)] = Corner{first_new + std::uint32_t(s - splits.data()),
                                     glm::vec3(len > 0.0 ? n / len : topology.face_normals[f]), along};
    }
    write_face(mesh, corner_normals, field, f, split, writer);
  }
  view.topology = build_topology(out);
  inherit_dihedrals(topology, view.parent_faces, view.topology);

  const std::vector<detail::Facing> by_field =
      detail::field_facings(out, view.topology, camera, out.corner_normals, view.faceted_faces);
  const std::vector<detail::Facing> by_plane = detail::face_facings(out, view.topology, camera);
  view.stats.faces = out.triangles.size();
  view.stats.inconsistent_faces = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, by_field.size(), 4096), std::size_t(0),
      [&](const auto& r, std::size_t n) {
        for (std::size_t f = r.begin(); f != r.end(); ++f) n += by_field[f] * by_plane[f] < 0;
        return n;
      },
      [](std::size_t a, std::size_t b) { return a + b; });
  return view;
}

std::vector<std::uint8_t> smooth_contour_flags(const ViewMesh& view, std::span<const FeatureEdge> features) {
  std::vector<std::uint8_t> flags(features.size(), 0);
  for (std::size_t i = 0; i < features.size(); ++i) {
    const FeatureEdge& f = features[i];
    if (f.type != LineType::contour || f.edge == kNoEdge) continue;
    const TopoEdge& e = view.topology.edges[f.edge];
    flags[i] = e.v0 >= view.first_new_vertex && e.v1 >= view.first_new_vertex;
  }
  return flags;
}

FeatureEdge input_feature(const ViewMesh& view, const Topology& input, const FeatureEdge& f) {
  FeatureEdge out = f;
  out.edge = kNoEdge;
  out.faces = {kNoFace, kNoFace};
  if (f.edge == kNoEdge) {
    for (std::size_t i = 0; i < 2; ++i)
      if (f.faces[i] != kNoFace) out.faces[i] = view.parent_faces[f.faces[i]];
    return out;
  }
  const TopoEdge& e = view.topology.edges[f.edge];
  out.faces[0] = view.parent_faces[e.face0];
  if (e.face1 != kNoFace) out.faces[1] = view.parent_faces[e.face1];
  if (e.v1 < view.first_new_vertex) {  // both ends input vertices: an input edge, unsplit
    const auto it = std::lower_bound(input.edges.begin(), input.edges.end(), std::pair(e.v0, e.v1),
                                     [](const TopoEdge& x, const std::pair<std::uint32_t, std::uint32_t>& key) {
                                       return std::pair(x.v0, x.v1) < key;
                                     });
    if (it != input.edges.end() && it->v0 == e.v0 && it->v1 == e.v1) {
      out.edge = std::uint32_t(it - input.edges.begin());
      out.faces = {it->face0, it->face1};
    }
  }
  return out;
}

}  // namespace lw
