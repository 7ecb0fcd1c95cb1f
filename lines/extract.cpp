// Feature-line extraction on the mesh: each mesh edge is classified on its own (in parallel),
// then gathered type by type in edge order, so the output is stable and linear in #E.
#include "lines/extract.h"

#include <algorithm>
#include <atomic>
#include <array>
#include <cmath>
#include <optional>
#include <utility>

#include <tbb/parallel_for.h>

#include "geometry/error.h"
#include "geometry/math.h"
#include "geometry/normals.h"
#include "lines/extract_detail.h"

namespace lw {
namespace {


using TypeMask = std::uint16_t;  // bit t set: the edge is a feature of LineType t
static_assert(kLineTypeCount <= 16, "TypeMask holds one bit per line type");

TypeMask bit(LineType t) { return TypeMask(1u << unsigned(t)); }

// The facing of face f against a precomputed eye/view direction.
struct FacingTest {
  bool perspective = true;
  glm::dvec3 eye{0.0};
  glm::dvec3 toward_viewer{0.0};  // orthographic: minus the view direction

  explicit FacingTest(const Camera& camera)
      : perspective(camera.projection == Projection::perspective),
        eye(camera_eye(camera)),
        toward_viewer(-camera_forward(camera)) {}

  detail::Facing operator()(const Mesh& mesh, const Topology& topology, std::uint32_t f) const {
    const glm::dvec3& n = topology.face_normals[f];
    if (n == glm::dvec3(0.0)) return 0;
    // Any point of the triangle's plane gives the same n.(eye - p); corner 0 is one.
    const double s = perspective ? glm::dot(n, eye - mesh.corner(f, 0)) : glm::dot(n, toward_viewer);
    return s > 0.0 ? 1 : -1;
  }
};

// True when the faces around e do not all carry the same id (material or object).
bool ids_differ(const std::vector<std::uint32_t>& ids, std::span<const std::uint32_t> faces) {
  if (ids.empty()) return false;
  for (const std::uint32_t f : faces.subspan(1))
    if (ids[f] != ids[faces[0]]) return true;
  return false;
}

struct EdgeClassifier {
  const Mesh& mesh;
  const Topology& topology;
  LineTypeSet types;
  double crease_radians = 0.0;
  std::span<const detail::Facing> facings;  // empty unless contours are wanted

  TypeMask operator()(std::uint32_t e) const {
    const TopoEdge& edge = topology.edges[e];
    const std::span<const std::uint32_t> faces = topology.faces_of(e);
    TypeMask mask = 0;
    if (!facings.empty() && detail::is_mesh_contour(topology, e, facings))
      mask |= bit(LineType::contour);
    if (edge.is_border()) mask |= bit(LineType::border);
    if (edge.is_manifold() && edge.dihedral > crease_radians)
      mask |= bit(edge.convex ? LineType::ridge : LineType::valley);
    if (ids_differ(mesh.material_ids, faces)) mask |= bit(LineType::material);
    if (ids_differ(mesh.object_ids, faces)) mask |= bit(LineType::object);
    if (edge.is_nonmanifold()) mask |= bit(LineType::nonmanifold);
    return TypeMask(mask & types.bits);
  }
};

std::vector<TypeMask> classify_edges(const EdgeClassifier& classify, std::size_t edge_count) {
  std::vector<TypeMask> masks(edge_count);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, edge_count, 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t e = r.begin(); e != r.end(); ++e)
                        masks[e] = classify(std::uint32_t(e));
                    });
  return masks;
}

FeatureEdge mesh_feature_edge(const Mesh& mesh, const Topology& topology, std::uint32_t e,
                              LineType type) {
  const TopoEdge& edge = topology.edges[e];
  FeatureEdge fe;
  fe.a = mesh.position(edge.v0);
  fe.b = mesh.position(edge.v1);
  fe.type = type;
  fe.edge = e;
  fe.faces = {edge.face0, edge.face1};
  return fe;
}

// Appends the edges carrying `type`, in edge order.
void append_edges_of_type(const Mesh& mesh, const Topology& topology,
                          const std::vector<TypeMask>& masks, LineType type,
                          std::vector<FeatureEdge>& out) {
  const TypeMask b = bit(type);
  for (std::size_t e = 0; e < masks.size(); ++e)
    if (masks[e] & b) out.push_back(mesh_feature_edge(mesh, topology, std::uint32_t(e), type));
}

// ---- Cusp bridges (ExtractOptions::bridge_contour_cusps) ----

// A vertex where the mesh contour doubles back in the image: it has exactly two contour edges,
// and their image directions from it make an acute angle. At such a cusp the visible part of
// the contour ends (the other branch goes on hidden), so a cusp facing another across one
// edge leaves a gap in the drawn outline.
struct ContourCusp {
  std::uint32_t vertex = 0;
  glm::dvec2 at{0.0};                // image point of the vertex
  std::array<glm::dvec2, 2> arms{};  // image vectors to its two contour neighbours
};

// Image point of p, or nothing when p is not in front of a perspective eye (its projection
// then means nothing).
std::optional<glm::dvec2> image_of(const Camera& camera, const glm::dvec3& p) {
  const ImagePoint q = project(camera, p);
  if (camera.projection == Projection::perspective && !(q.depth > 0.0)) return std::nullopt;
  return glm::dvec2(q.x, q.y);
}

// The cusps of the contour edges flagged in `masks`, sorted by vertex: one pass over the flags,
// then work (a sort, one projection per vertex) only on the contour edges' ends.
std::vector<ContourCusp> contour_cusps(const Mesh& mesh, const Topology& topology, const Camera& camera,
                                       const std::vector<TypeMask>& masks) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ends;  // (vertex, contour neighbour)
  for (std::size_t e = 0; e < masks.size(); ++e)
    if (masks[e] & bit(LineType::contour)) {
      const TopoEdge& edge = topology.edges[e];
      ends.push_back({edge.v0, edge.v1});
      ends.push_back({edge.v1, edge.v0});
    }
  std::sort(ends.begin(), ends.end());
  std::vector<ContourCusp> cusps;
  for (std::size_t i = 0; i < ends.size();) {
    std::size_t j = i;
    while (j < ends.size() && ends[j].first == ends[i].first) ++j;
    if (j - i == 2) {
      const auto at = image_of(camera, mesh.position(ends[i].first));
      const auto a = image_of(camera, mesh.position(ends[i].second));
      const auto b = image_of(camera, mesh.position(ends[i + 1].second));
      if (at && a && b && glm::dot(*a - *at, *b - *at) > 0.0)
        cusps.push_back({ends[i].first, *at, {*a - *at, *b - *at}});
    }
    i = j;
  }
  return cusps;
}

// Whether the cusp's two contour edges both leave it away from `toward` (an image vector from
// the cusp): the cusp's tip then points that way.
bool points_toward(const ContourCusp& cusp, const glm::dvec2& toward) {
  return glm::dot(cusp.arms[0], toward) < 0.0 && glm::dot(cusp.arms[1], toward) < 0.0;
}

// Edges to draw as contour bridges: a consistent manifold edge, not a contour itself, between
// two front faces, whose two vertices are cusps pointing at each other along it. All tests are
// signs of image-space dot products, so no length or angle scale is involved and the rule does
// not depend on the resolution. Sorted by edge.
std::vector<std::uint32_t> bridges_contour_cusps(const Mesh& mesh, const Topology& topology, const Camera& camera,
                                                 const std::vector<TypeMask>& masks,
                                                 std::span<const detail::Facing> facings) {
  const std::vector<ContourCusp> cusps = contour_cusps(mesh, topology, camera, masks);
  auto cusp_at = [&](std::uint32_t v) -> const ContourCusp* {
    const auto it = std::lower_bound(cusps.begin(), cusps.end(), v,
                                     [](const ContourCusp& c, std::uint32_t x) { return c.vertex < x; });
    return it != cusps.end() && it->vertex == v ? &*it : nullptr;
  };
  std::vector<std::uint32_t> bridges;
  for (const ContourCusp& c : cusps) {
    // Edges are sorted by (v0, v1): those with v0 = this cusp are one run. A bridge is found
    // from its smaller vertex, so once.
    auto it = std::lower_bound(topology.edges.begin(), topology.edges.end(), c.vertex,
                               [](const TopoEdge& e, std::uint32_t v) { return e.v0 < v; });
    for (; it != topology.edges.end() && it->v0 == c.vertex; ++it) {
      const auto e = std::uint32_t(it - topology.edges.begin());
      const TopoEdge& edge = *it;
      if (!edge.is_manifold() || !edge.consistent || (masks[e] & bit(LineType::contour))) continue;
      if (!(facings[edge.face0] > 0 && facings[edge.face1] > 0)) continue;
      const ContourCusp* other = cusp_at(edge.v1);
      if (!other) continue;
      const glm::dvec2 d = other->at - c.at;
      if (points_toward(c, d) && points_toward(*other, -d)) bridges.push_back(e);
    }
  }
  std::sort(bridges.begin(), bridges.end());
  return bridges;
}

// Throws InputError naming the option unless value is a finite number >= 0.
void require_nonnegative(double value, const std::string& what, const std::string& unit) {
  if (!(value >= 0.0 && std::isfinite(value)))
    throw InputError(what + ": " + std::to_string(value) + unit + " is not a number >= 0");
}

void check_inputs(const Mesh& mesh, const Topology& topology, const ExtractOptions& options) {
  LW_CHECK(topology.face_normals.size() == mesh.triangle_count());
  LW_CHECK(topology.edge_face_offsets.size() == topology.edges.size() + 1);
  LW_CHECK(mesh.material_ids.empty() || mesh.material_ids.size() == mesh.triangle_count());
  LW_CHECK(mesh.object_ids.empty() || mesh.object_ids.size() == mesh.triangle_count());
  if (!(options.crease_degrees >= 0.0 && options.crease_degrees <= 180.0))
    throw InputError("crease angle: " + std::to_string(options.crease_degrees) +
                     " degrees is outside [0, 180]");
  require_nonnegative(options.suggestive_threshold, "suggestive contour threshold", "");
  require_nonnegative(options.suggestive_min_length_px, "suggestive contour minimum length", " px");
  require_nonnegative(options.curvature_line_threshold, "curvature line threshold", "");
  require_nonnegative(options.apparent_ridge_threshold, "apparent ridge threshold", "");
  require_nonnegative(options.apparent_min_length_px, "apparent ridge minimum length", " px");
}

}  // namespace

namespace detail {

std::vector<Facing> face_facings(const Mesh& mesh, const Topology& topology,
                                 const Camera& camera) {
  const FacingTest facing(camera);
  std::vector<Facing> out(mesh.triangle_count());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t f = r.begin(); f != r.end(); ++f)
                        out[f] = facing(mesh, topology, std::uint32_t(f));
                    });
  return out;
}

std::vector<Facing> face_facings(const Mesh& mesh, const Topology& topology, const Camera& camera,
                                 std::span<std::array<std::uint8_t, 2>> vertex_sides) {
  LW_CHECK(vertex_sides.size() == mesh.vertex_count());
  const FacingTest facing(camera);
  std::vector<Facing> out(mesh.triangle_count());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f) {
      out[f] = facing(mesh, topology, std::uint32_t(f));
      const glm::uvec3& t = mesh.triangles[f];
      // (several threads may set the same flag to 1: relaxed atomic stores, no read-modify-write)
      for (const int side : {0, 1})
        if (out[f] != (side == 0 ? -1 : 1))
          for (int k = 0; k < 3; ++k)
            std::atomic_ref<std::uint8_t>(vertex_sides[t[k]][std::size_t(side)]).store(1, std::memory_order_relaxed);
    }
  });
  return out;
}

// Manifold edges: one front and one back face, where "front" of the second face is flipped
// when the two windings disagree (so a flipped triangle in a smooth sheet draws nothing).
// Non-manifold edges: a contour when their faces include both a front and a back face; their
// windings cannot be reconciled pairwise, so this errs towards drawing (visibility hides the
// extras that lie inside). Degenerate faces have no facing and never make a contour.
bool is_mesh_contour(const Topology& topology, std::uint32_t e, std::span<const Facing> facings) {
  const TopoEdge& edge = topology.edges[e];
  if (edge.is_border()) return false;
  if (edge.is_manifold()) {
    const Facing s0 = facings[edge.face0];
    const Facing s1 = facings[edge.face1];
    if (s0 == 0 || s1 == 0) return false;
    return edge.consistent ? s0 != s1 : s0 == s1;
  }
  bool front = false, back = false;
  for (const std::uint32_t f : topology.faces_of(e)) {
    front = front || facings[f] > 0;
    back = back || facings[f] < 0;
  }
  return front && back;
}

}  // namespace detail

std::vector<glm::vec3> contour_normals(const Mesh& mesh, const Topology& topology, const ExtractOptions& options) {
  return complete_corner_normals(mesh, topology, options.contours == ContourMode::smooth ? 180.0 : options.crease_degrees);
}

bool is_front_facing(const Mesh& mesh, const Topology& topology, const Camera& camera,
                     std::uint32_t f) {
  LW_CHECK(f < mesh.triangle_count());
  return FacingTest(camera)(mesh, topology, f) > 0;
}

LineTypeSet curvature_line_types() {
  return LineTypeSet{}
      .add(LineType::suggestive)
      .add(LineType::curvature_ridge)
      .add(LineType::curvature_valley)
      .add(LineType::apparent_ridge);
}

bool needs_curvature(LineTypeSet types) { return (types.bits & curvature_line_types().bits) != 0; }

std::vector<FeatureEdge> extract_curvature_lines(const Mesh& mesh, const Topology& topology, const Camera& camera,
                                                 const ExtractOptions& options, const Curvature& curvature) {
  // Every curvature type comes after every mesh-edge type (extract_feature_lines' order).
  static_assert(LineType::suggestive > LineType::nonmanifold && LineType::suggestive < LineType::curvature_ridge &&
                LineType::curvature_ridge < LineType::curvature_valley &&
                LineType::curvature_valley < LineType::apparent_ridge);
  const LineTypeSet types = options.types;
  std::vector<FeatureEdge> out;
  const auto append = [&](const std::vector<FeatureEdge>& segments) { out.insert(out.end(), segments.begin(), segments.end()); };
  if (types.has(LineType::suggestive))
    append(detail::find_suggestive_contours(mesh, topology, camera, curvature, options.suggestive_threshold,
                                            options.suggestive_min_length_px));
  for (const LineType type : {LineType::curvature_ridge, LineType::curvature_valley})
    if (types.has(type)) append(detail::find_curvature_extrema(mesh, curvature, type, options.curvature_line_threshold));
  if (types.has(LineType::apparent_ridge))
    append(detail::find_apparent_ridges(mesh, camera, curvature, options.apparent_ridge_threshold,
                                        options.apparent_min_length_px));
  return out;
}

std::vector<FeatureEdge> extract_feature_lines(const Mesh& mesh, const Topology& topology,
                                               const Camera& camera, const ExtractOptions& options) {
  return extract_feature_lines(mesh, topology, camera, options, nullptr);
}

std::vector<FeatureEdge> extract_feature_lines(const Mesh& mesh, const Topology& topology,
                                               const Camera& camera, const ExtractOptions& options,
                                               const Curvature* curvature) {
  check_inputs(mesh, topology, options);
  const LineTypeSet types = options.types;
  const bool contours = types.has(LineType::contour);
  const bool smooth = contours && options.contours != ContourMode::mesh;

  // The field rule for smooth contours (on a view mesh, see ContourMode), the plane rule for
  // mesh contours.
  std::vector<detail::Facing> computed;
  std::span<const detail::Facing> facings;
  if (smooth && !options.facings.empty()) {
    LW_CHECK(options.facings.size() == mesh.triangle_count());
    facings = options.facings;
  } else if (smooth) {
    std::vector<glm::vec3> own;
    if (options.corner_normals.empty()) own = contour_normals(mesh, topology, options);
    const std::span<const glm::vec3> normals = options.corner_normals.empty() ? std::span<const glm::vec3>(own)
                                                                               : options.corner_normals;
    LW_CHECK(normals.size() == 3 * mesh.triangle_count());
    facings = computed = detail::field_facings(mesh, topology, camera, normals, options.faceted_faces);
  } else if (contours) {
    facings = computed = detail::face_facings(mesh, topology, camera);
  }

  EdgeClassifier classify{mesh, topology, types, radians(options.crease_degrees), facings};
  std::vector<TypeMask> masks = classify_edges(classify, topology.edges.size());
  // Cusp bridges (a serial pass, only when asked for) join mesh contours where a fold vanishes
  // for one edge; the facings decide, so flat-shaded parts get them in every mode.
  if (contours && options.bridge_contour_cusps)
    for (const std::uint32_t e : bridges_contour_cusps(mesh, topology, camera, masks, facings))
      masks[e] |= bit(LineType::contour);

  std::array<std::size_t, kLineTypeCount> counts{};
  for (const TypeMask m : masks)
    for (int t = 0; t < kLineTypeCount; ++t) counts[std::size_t(t)] += (m >> t) & 1u;
  std::size_t total = 0;
  for (const std::size_t c : counts) total += c;

  std::vector<FeatureEdge> intersections;
  if (types.has(LineType::intersection)) intersections = find_intersection_lines(mesh, topology);
  std::optional<Curvature> own_curvature;
  if (needs_curvature(types) && !curvature) curvature = &own_curvature.emplace(compute_curvature(mesh, topology));

  std::vector<FeatureEdge> out;
  out.reserve(total + intersections.size());
  for (int t = 0; t < kLineTypeCount; ++t) {
    const auto type = LineType(t);
    if (type == LineType::intersection) continue;  // not mesh edges: they come last
    if (counts[std::size_t(t)] > 0) append_edges_of_type(mesh, topology, masks, type, out);
  }
  // Lines across triangles of one type each, drawn after the mesh edges (their types come last).
  if (needs_curvature(types)) {
    const std::vector<FeatureEdge> across = extract_curvature_lines(mesh, topology, camera, options, *curvature);
    out.insert(out.end(), across.begin(), across.end());
  }
  out.insert(out.end(), intersections.begin(), intersections.end());
  return out;
}

}  // namespace lw
