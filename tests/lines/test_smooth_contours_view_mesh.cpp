// Smooth contours (ContourMode::smooth and automatic): the zero set of n.v interpolated from
// corner normals, as the contour of the view mesh (lines/view_mesh.h) refined along it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include "geometry/camera.h"
#include "geometry/primitives.h"
#include "geometry/normals.h"
#include "lines/extract.h"
#include "lines/view_mesh.h"

namespace lw {
namespace {

constexpr double kPi = 3.14159265358979323846;

ExtractOptions smooth_contours_only() {
  ExtractOptions o;
  o.types = LineTypeSet{}.add(LineType::contour);
  o.contours = ContourMode::smooth;
  return o;
}

Camera camera_looking_from(const glm::dvec3& eye, Projection projection) {
  Camera intrinsics;
  intrinsics.projection = projection;
  intrinsics.ortho_height = 3.0;
  return look_at(eye, {0, 0, 0}, {0, 1, 0}, intrinsics);
}

// The unit sphere with its exact normals (the positions) at every corner.
Mesh sphere_with_exact_normals(int rings, int segments) {
  Mesh m = make_uv_sphere({0, 0, 0}, 1.0, rings, segments);
  m.corner_normals.clear();
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) m.corner_normals.push_back(glm::normalize(m.positions[t[k]]));
  return m;
}

using Key = std::tuple<double, double, double>;

// Number of loops and whether every endpoint is shared by exactly two segments.
std::pair<int, bool> loops_of(const std::vector<FeatureEdge>& segments) {
  std::map<Key, std::vector<Key>> adjacent;
  for (const FeatureEdge& s : segments) {
    const Key a{s.a.x, s.a.y, s.a.z}, b{s.b.x, s.b.y, s.b.z};
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  }
  bool degree_two = !adjacent.empty();
  for (const auto& [p, around] : adjacent) degree_two &= around.size() == 2;
  std::set<Key> seen;
  int loops = 0;
  for (const auto& [start, around] : adjacent) {
    if (!seen.insert(start).second) continue;
    ++loops;
    std::vector<Key> stack{start};
    while (!stack.empty()) {
      const Key p = stack.back();
      stack.pop_back();
      for (const Key& q : adjacent[p])
        if (seen.insert(q).second) stack.push_back(q);
    }
  }
  return {loops, degree_two};
}

// The view mesh for the camera and its contour edges under the field rule (in the view
// surface's ids).
struct ViewContours {
  Mesh mesh;
  Topology topology;
  std::vector<glm::vec3> normals;
  std::optional<ViewMesh> view;
  std::vector<FeatureEdge> contours;
  ViewSurface surface() const { return view_surface(mesh, topology, *view); }
  // New vertices inside crossed faces (the rest lie on split edges).
  std::size_t midpoints() const { return view->new_positions.size() - view->stats.split_edges; }
};

ViewContours view_contours(const Mesh& mesh, const Camera& camera, ContourMode mode = ContourMode::smooth) {
  ViewContours out;
  out.mesh = mesh;
  out.topology = build_topology(mesh);
  ExtractOptions options = smooth_contours_only();
  options.contours = mode;
  out.normals = contour_normals(mesh, out.topology, options);
  out.view = refine_for_view(out.mesh, out.topology, camera, out.normals);
  if (!out.view) return out;
  options.corner_normals = out.normals;
  out.contours = extract_view_features(out.mesh, out.topology, *out.view, camera, options);
  return out;
}

// The number of faces whose interpolated n.v changes sign (the faces the contour crosses).
std::size_t crossed_faces(const Mesh& mesh, const std::vector<glm::vec3>& normals, const Camera& camera) {
  const glm::dvec3 eye = camera_eye(camera), toward = -camera_forward(camera);
  std::size_t n = 0;
  for (std::uint32_t f = 0; f < mesh.triangle_count(); ++f) {
    int positive = 0;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 v = camera.projection == Projection::perspective ? eye - mesh.corner(f, k) : toward;
      positive += glm::dot(glm::dvec3(normals[3 * f + k]), v) > 0;
    }
    n += positive == 1 || positive == 2;
  }
  return n;
}


TEST(SmoothContours, ExactSphereNormalsOrthographicGiveTheGreatCircle) {
  const Mesh sphere = sphere_with_exact_normals(24, 48);
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.3, 0.2, 1.0));
  const Camera cam = camera_looking_from(5.0 * d, Projection::orthographic);
  const ViewContours got = view_contours(sphere, cam);
  ASSERT_TRUE(got.view.has_value());
  // One contour edge per face the zero set crosses, between new vertices, and one more for
  // each face given a contour point inside (where one chord would stray 0.1 px or more).
  EXPECT_EQ(got.view->stats.crossed_faces, crossed_faces(sphere, sphere.corner_normals, cam));
  EXPECT_EQ(got.contours.size(), got.view->stats.crossed_faces + got.midpoints());
  EXPECT_GT(got.midpoints(), 0u);  // a coarse sphere: 20 px faces
  const auto first_new = std::uint32_t(sphere.vertex_count());
  const ViewSurface surface = got.surface();
  for (const FeatureEdge& s : got.contours) {
    EXPECT_EQ(s.type, LineType::contour);
    ASSERT_NE(s.edge, kNoEdge);
    EXPECT_GE(surface.edge(s.edge).v0, first_new);
    EXPECT_GE(surface.edge(s.edge).v1, first_new);
    // On the great circle p.d = 0 of the unit sphere: the Phong lift (shape 1/2) puts edge
    // points on the circle through the two ends to second order, so within a higher-order
    // term, where a flat edge's point would sit up to 5e-4 inside.
    for (const glm::dvec3& p : {s.a, s.b}) {
      EXPECT_NEAR(glm::dot(p, d), 0.0, 3e-4);  // the zero set of interpolated normals
      EXPECT_NEAR(glm::length(p), 1.0, 1e-4);
    }
  }
  const auto [loops, degree_two] = loops_of(got.contours);
  EXPECT_EQ(loops, 1);
  EXPECT_TRUE(degree_two);
}

TEST(SmoothContours, ExactSphereNormalsPerspectiveGiveTheTangentCircle) {
  // From an eye e outside the unit sphere the contour is the circle p.e = 1.
  const Mesh sphere = sphere_with_exact_normals(24, 48);
  const glm::dvec3 eye(1.2, 2.0, 3.5);
  const ViewContours got = view_contours(sphere, camera_looking_from(eye, Projection::perspective));
  ASSERT_FALSE(got.contours.empty());
  double length = 0;
  for (const FeatureEdge& s : got.contours) {
    for (const glm::dvec3& p : {s.a, s.b}) {
      EXPECT_NEAR(glm::dot(p, eye), 1.0, 1e-3);  // the zero set of interpolated normals
      EXPECT_NEAR(glm::length(p), 1.0, 1e-4);
    }
    length += glm::length(s.b - s.a);
  }
  // Chords of the circle of radius sqrt(1 - 1/|e|^2): a little shorter than it.
  const double circle = 2 * kPi * std::sqrt(1.0 - 1.0 / glm::dot(eye, eye));
  EXPECT_LT(length, circle);
  EXPECT_GT(length, 0.998 * circle);
  EXPECT_EQ(loops_of(got.contours).first, 1);
}

TEST(SmoothContours, ComputedNormalsWhenTheMeshHasNone) {
  const int rings = 24, segments_around = 48;
  const Mesh sphere = make_uv_sphere({0, 0, 0}, 1.0, rings, segments_around);
  ASSERT_FALSE(sphere.has_normals());
  const glm::dvec3 d = glm::normalize(glm::dvec3(-0.4, 0.3, 1.0));
  for (const ContourMode mode : {ContourMode::smooth, ContourMode::automatic}) {
    const ViewContours got = view_contours(sphere, camera_looking_from(5.0 * d, Projection::orthographic), mode);
    ASSERT_FALSE(got.contours.empty());
    // Averaged normals are within a face's angular size of the radius.
    const double bound = std::sin(std::max(kPi / rings, 2 * kPi / segments_around));
    for (const FeatureEdge& s : got.contours) {
      EXPECT_LT(std::abs(glm::dot(s.a, d)), bound);
      EXPECT_LT(std::abs(glm::dot(s.b, d)), bound);
    }
    const auto [loops, degree_two] = loops_of(got.contours);
    EXPECT_EQ(loops, 1);
    EXPECT_TRUE(degree_two);
  }
}

TEST(SmoothContours, HardEdgesKeepTheMeshContour) {
  // A cube's normals split at every edge: n.v is the plane's own on each face, so no face is
  // crossed, there is no view mesh, and the contour runs along the edges as in mesh mode:
  // the hexagon from a corner view.
  const Mesh cube = make_box({0, 0, 0}, {1, 1, 1});
  const Topology topo = build_topology(cube);
  const glm::dvec3 c(0.5);
  for (const Projection projection : {Projection::perspective, Projection::orthographic}) {
    Camera intrinsics;
    intrinsics.projection = projection;
    const Camera cam = look_at(c + glm::dvec3(3.0), c, {0, 1, 0}, intrinsics);
    ExtractOptions mesh_mode = smooth_contours_only();
    mesh_mode.contours = ContourMode::mesh;
    const auto expected = extract_feature_lines(cube, topo, cam, mesh_mode);
    ASSERT_EQ(expected.size(), 6u);
    for (const ContourMode mode : {ContourMode::automatic}) {
      ExtractOptions options = smooth_contours_only();
      options.contours = mode;
      EXPECT_FALSE(refine_for_view(cube, topo, cam, contour_normals(cube, topo, options)).has_value());
      const auto got = extract_feature_lines(cube, topo, cam, options);
      ASSERT_EQ(got.size(), expected.size());
      for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].edge, expected[i].edge);
    }
  }
}

TEST(SmoothContours, ForcedSmoothRoundsACube) {
  // smooth computes missing normals without creases: the cube becomes a smooth blob whose
  // contour crosses faces (automatic keeps its edges, above).
  const Mesh cube = make_box({0, 0, 0}, {1, 1, 1});
  const ViewContours got = view_contours(cube, camera_looking_from({2.0, 1.3, 3.0}, Projection::perspective));
  ASSERT_TRUE(got.view.has_value());
  EXPECT_GT(got.view->stats.crossed_faces, 0u);
  EXPECT_TRUE(loops_of(got.contours).second);
}

TEST(SmoothContours, ViewMeshIsAWatertightRefinement) {
  const Mesh torus = make_torus(1.0, 0.4, 48, 24);
  const Topology topo = build_topology(torus);
  const Camera cam = camera_looking_from({0.5, 2.5, 3.0}, Projection::perspective);
  const std::vector<glm::vec3> normals = compute_corner_normals(torus, topo);
  const std::optional<ViewMesh> view = refine_for_view(torus, topo, cam, normals);
  ASSERT_TRUE(view.has_value());
  const Mesh m = assemble_view_mesh(torus, normals, *view);
  ASSERT_EQ(m.corner_normals.size(), 3 * m.triangle_count());
  // Closed and consistently wound like the input: every edge has two faces that agree.
  for (const TopoEdge& e : build_topology(m).edges) {
    EXPECT_TRUE(e.is_manifold());
    EXPECT_TRUE(e.consistent);
  }
  // One new vertex per crossed edge, and one inside each crossed face that needs it; a crossed
  // face becomes five faces with it and three without (its neighbours across seams would
  // become two; the torus has none, so only crossed faces are replaced).
  const std::size_t crossed = view->stats.crossed_faces, inside = view->new_positions.size() - view->stats.split_edges;
  EXPECT_EQ(view->stats.replaced_faces, crossed);
  EXPECT_EQ(m.vertex_count(), torus.vertex_count() + view->stats.split_edges + inside);
  EXPECT_EQ(view->new_faces, 5 * inside + 3 * (crossed - inside));
  EXPECT_EQ(m.triangle_count(), torus.triangle_count() - crossed + view->new_faces);
  EXPECT_EQ(view->stats.faces, m.triangle_count());
  EXPECT_TRUE(std::is_sorted(view->parents.begin(), view->parents.end()));
  // Input vertices keep their places.
  for (std::size_t v = 0; v < torus.vertex_count(); ++v) EXPECT_EQ(m.positions[v], torus.positions[v]);
  // The input is smooth at this scale: no patch edge is a crease.
  for (const TopoEdge& e : view->patch_topology.edges) EXPECT_LT(e.dihedral, 30.0 * kPi / 180.0);
  // The view surface sees the same faces around every edge as the assembled mesh's topology:
  // each patch edge has two faces, and the input edges it touches have their new faces.
  const ViewSurface surface = view_surface(torus, topo, *view);
  for (const auto& [edge, local] : view->input_edges) {
    const auto faces = surface.faces_of(edge);
    ASSERT_EQ(faces.size(), 2u);
    for (const std::uint32_t f : faces) EXPECT_FALSE(surface.replaced(f));
  }
  for (std::uint32_t e = 0; e < view->edges.size(); ++e) {
    if (view->patch_edge[e] < surface.first_new_edge()) continue;
    EXPECT_EQ(surface.faces_of(view->patch_edge[e]).size(), 2u);
  }
}

TEST(SmoothContours, StableAndOnlyWhenAsked) {
  const Mesh torus = make_torus(1.0, 0.4, 48, 24);
  const Camera cam = camera_looking_from({0.5, 2.5, 3.0}, Projection::perspective);
  const ViewContours first = view_contours(torus, cam);
  const ViewContours second = view_contours(torus, cam);
  ASSERT_FALSE(first.contours.empty());
  ASSERT_EQ(first.contours.size(), second.contours.size());
  for (std::size_t i = 0; i < first.contours.size(); ++i) {
    EXPECT_EQ(first.contours[i].a, second.contours[i].a);
    EXPECT_EQ(first.contours[i].b, second.contours[i].b);
    EXPECT_EQ(first.contours[i].faces, second.contours[i].faces);
  }
  EXPECT_EQ(first.view->new_positions, second.view->new_positions);
  EXPECT_EQ(first.view->new_triangles, second.view->new_triangles);
  // On a closed smooth surface the zero set closes: every endpoint joins two segments.
  EXPECT_TRUE(loops_of(first.contours).second);
  ExtractOptions no_contours = smooth_contours_only();
  no_contours.types = LineTypeSet{}.add(LineType::border);
  no_contours.corner_normals = first.normals;
  EXPECT_TRUE(extract_view_features(first.mesh, first.topology, *first.view, cam, no_contours).empty());
}

TEST(SmoothContours, BandNormalsGiveTheSameViewMesh) {
  // Without normals of its own, a mesh drawn as lines alone gets normals computed only on the
  // faces with a corner on a mesh contour (contour_band_normals); elsewhere n.v has the
  // plane's sign. The view mesh must be the one all normals give, bit for bit.
  for (const Mesh& mesh : {make_torus(1.0, 0.4, 48, 24), make_hex_nut(1.0, 0.5, 0.6, 4), make_blob(20000, 2)}) {
    const Topology topology = build_topology(mesh);
    for (const glm::dvec3 eye : {glm::dvec3(0.5, 2.5, 3.0), glm::dvec3(-3.0, 1.2, 0.7)}) {
      const Camera cam = camera_looking_from(eye, Projection::perspective);
      const std::optional<ViewMesh> all = refine_for_view(mesh, topology, cam, compute_corner_normals(mesh, topology));
      ContourBand band;
      const std::optional<ViewMesh> near = refine_for_view(mesh, topology, cam, contour_band_normals(mesh, topology, cam, 30.0, band));
      ASSERT_EQ(all.has_value(), near.has_value());
      if (!all) continue;
      if (mesh.triangle_count() > 1000) {
        EXPECT_LT(band.faces.size(), mesh.triangle_count() / 2);  // a band, not all
      }
      EXPECT_EQ(all->new_positions, near->new_positions);
      EXPECT_EQ(all->new_triangles, near->new_triangles);
      EXPECT_EQ(all->patch.corner_normals.size(), near->patch.corner_normals.size());
      for (std::uint32_t i = 0; i < 3 * all->new_faces; ++i) EXPECT_EQ(all->patch.corner_normals[i], near->patch.corner_normals[i]);
      EXPECT_EQ(all->input_facings, near->input_facings);
      EXPECT_EQ(all->stats.crossed_faces, near->stats.crossed_faces);
      EXPECT_EQ(all->stats.inconsistent_faces, near->stats.inconsistent_faces);
    }
  }
}

}  // namespace
}  // namespace lw
