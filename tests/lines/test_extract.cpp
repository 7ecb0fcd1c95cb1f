// Mesh-edge feature lines with known answers: contours, borders, creases, material/object
// boundaries and non-manifold edges, plus invariants over a corpus of meshes and cameras.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <set>
#include <utility>

#include "geometry/camera.h"
#include "geometry/error.h"
#include "geometry/primitives.h"
#include "lines/extract.h"
#include "lines/line_types.h"

namespace lw {
namespace {

using VertexPair = std::pair<std::uint32_t, std::uint32_t>;

Camera perspective_intrinsics() { return Camera{}; }

Camera orthographic_intrinsics(double height = 4.0) {
  Camera c;
  c.projection = Projection::orthographic;
  c.ortho_height = height;
  return c;
}

Camera view_from(const glm::dvec3& eye, const glm::dvec3& target, const Camera& intrinsics) {
  const glm::dvec3 dir = glm::normalize(target - eye);
  const glm::dvec3 up = std::abs(dir.y) > 0.99 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
  return look_at(eye, target, up, intrinsics);
}

ExtractOptions all_types() {
  ExtractOptions o;
  o.types = LineTypeSet::all();
  return o;
}

ExtractOptions only(LineType t) {
  ExtractOptions o;
  o.types = LineTypeSet{}.add(t);
  return o;
}

std::vector<FeatureEdge> of_type(const std::vector<FeatureEdge>& lines, LineType t) {
  std::vector<FeatureEdge> out;
  std::copy_if(lines.begin(), lines.end(), std::back_inserter(out),
               [&](const FeatureEdge& fe) { return fe.type == t; });
  return out;
}

std::set<VertexPair> vertex_pairs(const Topology& topo, const std::vector<FeatureEdge>& lines, LineType t) {
  std::set<VertexPair> out;
  for (const FeatureEdge& fe : lines)
    if (fe.type == t) {
      EXPECT_NE(fe.edge, kNoEdge);
      out.insert({topo.edges[fe.edge].v0, topo.edges[fe.edge].v1});
    }
  return out;
}

// Loops formed by mesh edges: number of connected components, and whether every vertex on
// them has exactly two edges (so each component is one closed loop).
struct EdgeLoops {
  int components = 0;
  bool all_degree_two = false;
};

EdgeLoops edge_loops(const Topology& topo, const std::vector<FeatureEdge>& lines) {
  std::map<std::uint32_t, std::vector<std::uint32_t>> adjacent;
  for (const FeatureEdge& fe : lines) {
    const TopoEdge& e = topo.edges[fe.edge];
    adjacent[e.v0].push_back(e.v1);
    adjacent[e.v1].push_back(e.v0);
  }
  EdgeLoops loops;
  loops.all_degree_two = !adjacent.empty();
  for (const auto& [v, around] : adjacent) loops.all_degree_two &= around.size() == 2;
  std::set<std::uint32_t> seen;
  for (const auto& [start, around] : adjacent) {
    if (seen.count(start)) continue;
    ++loops.components;
    std::vector<std::uint32_t> stack{start};
    seen.insert(start);
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      for (const std::uint32_t w : adjacent[v])
        if (seen.insert(w).second) stack.push_back(w);
    }
  }
  return loops;
}

double signed_volume(const Mesh& mesh) {
  double v = 0;
  for (std::uint32_t f = 0; f < mesh.triangle_count(); ++f)
    v += glm::dot(mesh.corner(f, 0), glm::cross(mesh.corner(f, 1), mesh.corner(f, 2))) / 6.0;
  return v;
}

// An L-shaped prism: the L (0,0) (2,0) (2,1) (1,1) (1,2) (0,2) extruded from z = 0 to 1. Its one
// concave edge is the vertical edge at the reflex corner (1,1), vertices 3 and 9.
Mesh make_l_prism() {
  Mesh m;
  const std::vector<glm::vec2> outline = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  for (int z = 0; z < 2; ++z)
    for (const glm::vec2& p : outline) m.positions.push_back({p.x, p.y, float(z)});
  const std::uint32_t top = 6;
  // Caps: a fan from the reflex corner, which sees the whole L.
  const std::vector<glm::uvec3> fan = {{3, 4, 5}, {3, 5, 0}, {3, 0, 1}, {3, 1, 2}};
  for (const glm::uvec3& t : fan) {
    m.triangles.push_back(t + glm::uvec3(top));
    m.triangles.push_back({t[0], t[2], t[1]});
  }
  for (std::uint32_t i = 0; i < 6; ++i) {
    const std::uint32_t j = (i + 1) % 6;
    m.triangles.push_back({i, j, j + top});
    m.triangles.push_back({i, j + top, i + top});
  }
  m.object_ids.assign(m.triangles.size(), 0);
  m.material_ids.assign(m.triangles.size(), 0);
  m.object_names = {"l_prism"};
  m.materials = {Material{}};
  return m;
}

Mesh unit_cube() { return make_box({0, 0, 0}, {1, 1, 1}); }

// Unit cube with a square fin in the diagonal plane x = y, spanning cube vertices 0, 3, 7, 4:
// the fin's four sides are cube edges or face diagonals, each then shared by three faces.
Mesh cube_with_fin() {
  Mesh m = unit_cube();
  m.triangles.push_back({0, 3, 7});
  m.triangles.push_back({0, 7, 4});
  m.object_ids.resize(m.triangles.size(), 0);
  m.material_ids.resize(m.triangles.size(), 0);
  return m;
}

Mesh with_flipped_triangles(Mesh m, int every) {
  for (std::size_t f = 3; f < m.triangles.size(); f += std::size_t(every)) std::swap(m.triangles[f][1], m.triangles[f][2]);
  return m;
}

const glm::dvec3 kCubeCentre{0.5, 0.5, 0.5};

TEST(ExtractCreases, CubeHasTwelveRidgesNoValleysNoBorders) {
  const Mesh cube = unit_cube();
  const Topology topo = build_topology(cube);
  const auto lines = extract_feature_lines(cube, topo, view_from({3, 2, 4}, kCubeCentre, perspective_intrinsics()), all_types());
  EXPECT_EQ(of_type(lines, LineType::ridge).size(), 12u);
  EXPECT_EQ(of_type(lines, LineType::valley).size(), 0u);
  EXPECT_EQ(of_type(lines, LineType::border).size(), 0u);
  EXPECT_EQ(of_type(lines, LineType::nonmanifold).size(), 0u);
  EXPECT_EQ(of_type(lines, LineType::material).size(), 0u);
  EXPECT_EQ(of_type(lines, LineType::object).size(), 0u);
  EXPECT_EQ(of_type(lines, LineType::intersection).size(), 0u);
  // The ridges are the cube's edges: axis-aligned, unit length (no face diagonal).
  for (const FeatureEdge& fe : of_type(lines, LineType::ridge)) EXPECT_DOUBLE_EQ(glm::length(fe.b - fe.a), 1.0);
}

TEST(ExtractCreases, LPrismHasOneValleyAtTheReflexCorner) {
  const Mesh l = make_l_prism();
  ASSERT_NEAR(signed_volume(l), 3.0, 1e-9);  // outward winding, as the test assumes
  const Topology topo = build_topology(l);
  ASSERT_EQ(topo.border_edge_count(), 0u);
  const auto lines = extract_feature_lines(l, topo, view_from({4, 5, 6}, {1, 1, 0.5}, perspective_intrinsics()), all_types());
  EXPECT_EQ(vertex_pairs(topo, lines, LineType::valley), (std::set<VertexPair>{{3, 9}}));
  EXPECT_EQ(of_type(lines, LineType::ridge).size(), 17u);  // 6 + 6 cap rims, 5 convex uprights
}

TEST(ExtractCreases, ThresholdDecidesWhichEdgesAreCreases) {
  // Closed cylinder with 8 segments: uprights bend by 45 degrees, cap rims by 90.
  const Mesh cyl = make_cylinder(1.0, 0.0, 1.0, 8, false);
  const Topology topo = build_topology(cyl);
  const Camera cam = view_from({3, 2, 4}, {0, 0.5, 0}, perspective_intrinsics());
  ExtractOptions options = only(LineType::ridge);
  EXPECT_EQ(extract_feature_lines(cyl, topo, cam, options).size(), 24u);
  options.crease_degrees = 50;
  EXPECT_EQ(extract_feature_lines(cyl, topo, cam, options).size(), 16u);
  options.crease_degrees = 95;
  EXPECT_EQ(extract_feature_lines(cyl, topo, cam, options).size(), 0u);
  options.crease_degrees = -1;
  EXPECT_THROW(extract_feature_lines(cyl, topo, cam, options), InputError);
}

TEST(ExtractCreases, CreaseSetDoesNotDependOnTheCamera) {
  for (const Mesh& mesh : {make_l_prism(), make_icosphere({0, 0, 0}, 1.0, 0), make_torus(1.0, 0.3, 12, 6)}) {
    const Topology topo = build_topology(mesh);
    ExtractOptions options;
    options.types = parse_line_types("crease");
    std::vector<FeatureEdge> first;
    for (const char* view : {"front", "top", "iso", "left"}) {
      for (const Camera& intrinsics : {perspective_intrinsics(), orthographic_intrinsics()}) {
        const Camera cam = frame_bounds(mesh_bounds(mesh), named_view(view), intrinsics);
        const auto lines = extract_feature_lines(mesh, topo, cam, options);
        if (first.empty()) {
          first = lines;
          ASSERT_FALSE(first.empty());
        }
        ASSERT_EQ(lines.size(), first.size()) << view;
        for (std::size_t i = 0; i < lines.size(); ++i) {
          EXPECT_EQ(lines[i].edge, first[i].edge);
          EXPECT_EQ(lines[i].type, first[i].type);
        }
      }
    }
  }
}

TEST(ExtractContours, CubeFromACornerHasAHexagonContour) {
  const Mesh cube = unit_cube();
  const Topology topo = build_topology(cube);
  // The six cube edges touching neither the nearest corner (7) nor the farthest (0).
  std::set<VertexPair> hexagon;
  for (const TopoEdge& e : topo.edges) {
    const bool cube_edge = std::abs(glm::length(cube.position(e.v1) - cube.position(e.v0)) - 1.0) < 1e-12;
    if (cube_edge && e.v0 != 0 && e.v1 != 7) hexagon.insert({e.v0, e.v1});
  }
  ASSERT_EQ(hexagon.size(), 6u);
  for (const Camera& intrinsics : {perspective_intrinsics(), orthographic_intrinsics()}) {
    const Camera cam = view_from(kCubeCentre + glm::dvec3(3.0), kCubeCentre, intrinsics);
    const auto lines = extract_feature_lines(cube, topo, cam, only(LineType::contour));
    EXPECT_EQ(lines.size(), 6u);
    EXPECT_EQ(vertex_pairs(topo, lines, LineType::contour), hexagon);
    const EdgeLoops loops = edge_loops(topo, lines);
    EXPECT_EQ(loops.components, 1);
    EXPECT_TRUE(loops.all_degree_two);
  }
}

TEST(ExtractContours, CubeSeenFaceOnHasItsFaceOutline) {
  // Perspective from a point on the axis in front of the +z face: the four side faces turn
  // away from that eye, so the contour is the +z face's outline of four edges.
  const Mesh cube = unit_cube();
  const Topology topo = build_topology(cube);
  const auto lines = extract_feature_lines(cube, topo, view_from({0.5, 0.5, 5}, kCubeCentre, perspective_intrinsics()),
                                           only(LineType::contour));
  ASSERT_EQ(lines.size(), 4u);
  for (const FeatureEdge& fe : lines) {
    EXPECT_EQ(fe.a.z, 1.0);
    EXPECT_EQ(fe.b.z, 1.0);
  }
}

TEST(ExtractContours, UvSphereOrthographicContourLiesOnTheGreatCircle) {
  const int rings = 32, segments = 64;
  const Mesh sphere = make_uv_sphere({0, 0, 0}, 1.0, rings, segments);
  const Topology topo = build_topology(sphere);
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.3, 0.2, 1.0));
  const Camera cam = view_from(5.0 * d, {0, 0, 0}, orthographic_intrinsics(3.0));
  const auto lines = extract_feature_lines(sphere, topo, cam, only(LineType::contour));
  // Each contour vertex belongs to a front and a back face, whose normals are within the
  // faces' angular size of its radius: so |p.d| <= sin(angular size).
  const double step = std::max(3.14159265358979 / rings, 2 * 3.14159265358979 / segments);
  const double bound = std::sin(step);
  double worst = 0, length = 0;
  for (const FeatureEdge& fe : lines) {
    worst = std::max({worst, std::abs(glm::dot(fe.a, d)), std::abs(glm::dot(fe.b, d))});
    length += glm::length(fe.b - fe.a);
  }
  EXPECT_LE(worst, bound);
  EXPECT_GT(worst, 0.0);  // the tessellation does not put vertices exactly on it
  const double two_pi = 2 * 3.14159265358979;
  EXPECT_GT(length, 0.95 * two_pi);  // a zig-zag around the whole circle, not a piece of it
  EXPECT_LT(length, 1.35 * two_pi);
  const EdgeLoops loops = edge_loops(topo, lines);
  EXPECT_EQ(loops.components, 1);
  EXPECT_TRUE(loops.all_degree_two);
}

TEST(ExtractContours, FlippedTrianglesGiveTheSameContours) {
  const Mesh sphere = make_uv_sphere({0, 0, 0}, 1.0, 16, 32);
  const Mesh flipped = with_flipped_triangles(sphere, 7);
  const Topology topo = build_topology(sphere);
  const Topology flipped_topo = build_topology(flipped);
  const auto inconsistent = std::count_if(flipped_topo.edges.begin(), flipped_topo.edges.end(),
                                          [](const TopoEdge& e) { return !e.consistent; });
  ASSERT_GT(inconsistent, 100);
  for (const char* view : {"front", "iso", "top"}) {
    for (const Camera& intrinsics : {perspective_intrinsics(), orthographic_intrinsics()}) {
      const Camera cam = frame_bounds(mesh_bounds(sphere), named_view(view), intrinsics);
      const auto expected = vertex_pairs(topo, extract_feature_lines(sphere, topo, cam, all_types()), LineType::contour);
      const auto got = vertex_pairs(flipped_topo, extract_feature_lines(flipped, flipped_topo, cam, all_types()),
                                    LineType::contour);
      ASSERT_FALSE(expected.empty());
      EXPECT_EQ(got, expected) << view;
    }
  }
}

TEST(ExtractContours, IsFrontFacingMatchesTheEyeSide) {
  const Mesh cube = unit_cube();
  const Topology topo = build_topology(cube);
  // Faces 2, 3 are +x; 0, 1 are -x (make_box's order). Perspective: an eye inside the cube
  // is behind every face's plane, so every face is back-facing.
  const Camera inside = view_from({0.9, 0.5, 0.5}, {0.0, 0.5, 0.5}, perspective_intrinsics());
  for (std::uint32_t f = 0; f < 12; ++f) EXPECT_FALSE(is_front_facing(cube, topo, inside, f)) << f;
  const Camera outside = view_from({1.5, 0.5, 0.5}, {0.0, 0.5, 0.5}, perspective_intrinsics());
  EXPECT_TRUE(is_front_facing(cube, topo, outside, 2));
  EXPECT_FALSE(is_front_facing(cube, topo, outside, 0));
  // Orthographic: only the view direction counts, not where the eye is.
  const Camera ortho = view_from({5, 0.5, 0.5}, kCubeCentre, orthographic_intrinsics());
  EXPECT_TRUE(is_front_facing(cube, topo, ortho, 2));
  EXPECT_TRUE(is_front_facing(cube, topo, ortho, 3));
  EXPECT_FALSE(is_front_facing(cube, topo, ortho, 0));
  EXPECT_FALSE(is_front_facing(cube, topo, ortho, 1));
  const Camera ortho_near = view_from({0.9, 0.5, 0.5}, {0.0, 0.5, 0.5}, orthographic_intrinsics());
  EXPECT_TRUE(is_front_facing(cube, topo, ortho_near, 2));
}

TEST(ExtractBorders, OpenCylinderHasTwoBorderLoops) {
  const int segments = 24;
  const Mesh cyl = make_cylinder(1.0, 0.0, 2.0, segments, true);
  const Topology topo = build_topology(cyl);
  const auto lines = extract_feature_lines(cyl, topo, view_from({4, 3, 5}, {0, 1, 0}, perspective_intrinsics()),
                                           only(LineType::border));
  EXPECT_EQ(lines.size(), std::size_t(2 * segments));
  const EdgeLoops loops = edge_loops(topo, lines);
  EXPECT_EQ(loops.components, 2);
  EXPECT_TRUE(loops.all_degree_two);
  for (const FeatureEdge& fe : lines) EXPECT_EQ(fe.a.y, fe.b.y);  // rims, not uprights
  const Mesh closed = make_cylinder(1.0, 0.0, 2.0, segments, false);
  const Topology closed_topo = build_topology(closed);
  EXPECT_TRUE(extract_feature_lines(closed, closed_topo, Camera{}, only(LineType::border)).empty());
}

TEST(ExtractBoundaries, MaterialAndObjectBoundariesOnATwoMaterialPlane) {
  Mesh plane = make_plane(0, 0, 0, 2.0, 4);  // 4 x 4 quads over [-1, 1]^2
  plane.materials.resize(2);
  plane.object_names = {"south", "north"};
  for (std::uint32_t f = 0; f < plane.triangle_count(); ++f) {
    const glm::dvec3 c = (plane.corner(f, 0) + plane.corner(f, 1) + plane.corner(f, 2)) / 3.0;
    plane.material_ids[f] = c.x < 0 ? 1 : 0;
    plane.object_ids[f] = c.y < 0 ? 0 : 1;
  }
  const Topology topo = build_topology(plane);
  const auto lines = extract_feature_lines(plane, topo, view_from({0, 0, 5}, {0, 0, 0}, perspective_intrinsics()), all_types());
  const auto materials = of_type(lines, LineType::material);
  const auto objects = of_type(lines, LineType::object);
  ASSERT_EQ(materials.size(), 4u);
  ASSERT_EQ(objects.size(), 4u);
  for (const FeatureEdge& fe : materials) EXPECT_TRUE(fe.a.x == 0 && fe.b.x == 0);
  for (const FeatureEdge& fe : objects) EXPECT_TRUE(fe.a.y == 0 && fe.b.y == 0);
  EXPECT_EQ(of_type(lines, LineType::border).size(), 16u);
  // Not asked for: not reported.
  EXPECT_TRUE(of_type(extract_feature_lines(plane, topo, Camera{}, ExtractOptions{}), LineType::material).empty());
}

TEST(ExtractBoundaries, MaterialBoundaryAroundABoxTop) {
  Mesh box = unit_cube();
  box.materials.resize(2);
  box.material_ids[6] = box.material_ids[7] = 1;  // make_box's +y quad
  const Topology topo = build_topology(box);
  const auto lines = extract_feature_lines(box, topo, Camera{}, only(LineType::material));
  ASSERT_EQ(lines.size(), 4u);
  for (const FeatureEdge& fe : lines) EXPECT_TRUE(fe.a.y == 1 && fe.b.y == 1);
}

TEST(ExtractNonmanifold, FinOnCubeDiagonalGivesFourNonmanifoldEdges) {
  const Mesh mesh = cube_with_fin();
  const Topology topo = build_topology(mesh);
  const Camera cam = view_from({3, 2, 4}, kCubeCentre, perspective_intrinsics());
  const auto lines = extract_feature_lines(mesh, topo, cam, all_types());
  EXPECT_EQ(vertex_pairs(topo, lines, LineType::nonmanifold),
            (std::set<VertexPair>{{0, 3}, {0, 4}, {3, 7}, {4, 7}}));
  for (const FeatureEdge& fe : of_type(lines, LineType::nonmanifold)) EXPECT_EQ(topo.edges[fe.edge].face_count, 3u);
  EXPECT_TRUE(of_type(lines, LineType::border).empty());
  EXPECT_TRUE(of_type(lines, LineType::intersection).empty());  // the fin only touches the cube
  // The non-manifold contour rule: a contour when front and back faces meet there.
  const auto facing = [&](std::uint32_t f) { return is_front_facing(mesh, topo, cam, f); };
  for (std::uint32_t e = 0; e < topo.edges.size(); ++e) {
    if (!topo.edges[e].is_nonmanifold()) continue;
    bool front = false, back = false;
    for (const std::uint32_t f : topo.faces_of(e)) (facing(f) ? front : back) = true;
    const bool reported = std::any_of(lines.begin(), lines.end(), [&](const FeatureEdge& fe) {
      return fe.type == LineType::contour && fe.edge == e;
    });
    EXPECT_EQ(reported, front && back) << "edge " << e;
  }
}

TEST(ExtractOrder, TypeByTypeInEdgeOrderWithIntersectionsLast) {
  Mesh mesh = make_box({0, 0, 0}, {1, 1, 1});
  append_mesh(mesh, make_box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}));
  append_mesh(mesh, make_plane(3, 0, 0, 1, 2));
  const Topology topo = build_topology(mesh);
  const auto lines = extract_feature_lines(mesh, topo, view_from({4, 3, 5}, {1, 1, 1}, perspective_intrinsics()), all_types());
  ASSERT_FALSE(lines.empty());
  const auto rank = [](LineType t) { return t == LineType::intersection ? 100 : int(t); };
  std::set<LineType> seen;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    seen.insert(lines[i].type);
    const int r0 = rank(lines[i - 1].type), r1 = rank(lines[i].type);
    ASSERT_LE(r0, r1) << i;
    if (r0 == r1 && lines[i].edge != kNoEdge) {
      EXPECT_LT(lines[i - 1].edge, lines[i].edge) << i;
    }
  }
  EXPECT_TRUE(seen.count(LineType::intersection));
  EXPECT_TRUE(seen.count(LineType::border));
  EXPECT_TRUE(seen.count(LineType::ridge));
}

TEST(ExtractOptionsTest, EachTypeTogglesOnItsOwn) {
  Mesh mesh = make_l_prism();
  append_mesh(mesh, make_plane(1, 1, 0.5, 3, 3));  // pierces the prism: intersections too
  mesh.material_ids[0] = 0;
  const Topology topo = build_topology(mesh);
  const Camera cam = view_from({4, 5, 6}, {1, 1, 0.5}, perspective_intrinsics());
  const auto everything = extract_feature_lines(mesh, topo, cam, all_types());
  for (int t = 0; t < kLineTypeCount; ++t) {
    const auto type = LineType(t);
    const auto alone = extract_feature_lines(mesh, topo, cam, only(type));
    const auto expected = of_type(everything, type);
    ASSERT_EQ(alone.size(), expected.size()) << line_type_name(type);
    for (std::size_t i = 0; i < alone.size(); ++i) {
      EXPECT_EQ(alone[i].type, type);
      EXPECT_EQ(alone[i].edge, expected[i].edge);
      EXPECT_EQ(alone[i].a, expected[i].a);
      EXPECT_EQ(alone[i].b, expected[i].b);
    }
  }
  ExtractOptions none;
  none.types = LineTypeSet{};
  EXPECT_TRUE(extract_feature_lines(mesh, topo, cam, none).empty());
}

// ---------------------------------------------------------------------------------------------
// Invariants over a corpus of meshes and cameras.

struct CorpusMesh {
  std::string name;
  Mesh mesh;
};

std::vector<CorpusMesh> corpus() {
  std::vector<CorpusMesh> c;
  c.push_back({"cube", unit_cube()});
  c.push_back({"uv_sphere", make_uv_sphere({0, 0, 0}, 1.0, 12, 24)});
  c.push_back({"icosphere", make_icosphere({0.2, 0, 0}, 1.0, 2)});
  c.push_back({"cylinder", make_cylinder(0.7, -1, 1, 16, false)});
  c.push_back({"open_cylinder", make_cylinder(0.7, -1, 1, 16, true)});
  c.push_back({"torus", make_torus(1.0, 0.35, 24, 12)});
  c.push_back({"plane", make_plane(0, 0, 0, 2, 5)});
  c.push_back({"l_prism", make_l_prism()});
  c.push_back({"cube_with_fin", cube_with_fin()});
  c.push_back({"blob", make_blob(4000, 3)});
  c.push_back({"flipped_sphere", with_flipped_triangles(make_uv_sphere({0, 0, 0}, 1.0, 12, 24), 5)});
  Mesh boxes = unit_cube();
  append_mesh(boxes, make_box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}));
  c.push_back({"two_boxes", boxes});
  return c;
}

std::vector<Camera> corpus_cameras(const Mesh& mesh) {
  std::vector<Camera> cams;
  for (const char* view : {"front", "iso", "top", "right"})
    for (const Camera& intrinsics : {perspective_intrinsics(), orthographic_intrinsics()})
      cams.push_back(frame_bounds(mesh_bounds(mesh), named_view(view), intrinsics));
  cams.push_back(view_from({0.31, 0.27, 4.0}, {0, 0, 0}, perspective_intrinsics()));
  return cams;
}

bool same_lines(const std::vector<FeatureEdge>& p, const std::vector<FeatureEdge>& q) {
  if (p.size() != q.size()) return false;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p[i].a != q[i].a || p[i].b != q[i].b || p[i].type != q[i].type || p[i].edge != q[i].edge ||
        p[i].faces != q[i].faces)
      return false;
  return true;
}

TEST(ExtractCorpus, InvariantsHoldForEveryMeshAndCamera) {
  for (const CorpusMesh& item : corpus()) {
    SCOPED_TRACE(item.name);
    const Mesh& mesh = item.mesh;
    const Topology topo = build_topology(mesh);
    for (const Camera& cam : corpus_cameras(mesh)) {
      const auto lines = extract_feature_lines(mesh, topo, cam, all_types());
      EXPECT_TRUE(same_lines(lines, extract_feature_lines(mesh, topo, cam, all_types())));
      std::set<std::pair<std::uint32_t, LineType>> reported;
      for (const FeatureEdge& fe : lines) {
        if (fe.edge == kNoEdge) continue;  // intersections and curvature lines cross faces
        ASSERT_LT(fe.edge, topo.edges.size());
        EXPECT_TRUE(reported.insert({fe.edge, fe.type}).second) << "edge reported twice";
        const TopoEdge& e = topo.edges[fe.edge];
        EXPECT_EQ(fe.a, mesh.position(e.v0));
        EXPECT_EQ(fe.b, mesh.position(e.v1));
        EXPECT_EQ(fe.faces[0], e.face0);
        EXPECT_EQ(fe.faces[1], e.face1);
        switch (fe.type) {
          case LineType::contour:
            if (e.is_manifold()) {
              // One front and one back face; with the second face's facing flipped when the
              // windings disagree.
              const bool f0 = is_front_facing(mesh, topo, cam, e.face0);
              const bool f1 = is_front_facing(mesh, topo, cam, e.face1);
              EXPECT_EQ(f0 != f1, e.consistent);
            }
            EXPECT_FALSE(e.is_border());
            break;
          case LineType::border: EXPECT_TRUE(e.is_border()); break;
          case LineType::ridge: EXPECT_TRUE(e.convex && e.dihedral > 30 * 3.14159265358979 / 180); break;
          case LineType::valley: EXPECT_TRUE(!e.convex && e.dihedral > 30 * 3.14159265358979 / 180); break;
          case LineType::nonmanifold: EXPECT_TRUE(e.is_nonmanifold()); break;
          default: break;
        }
      }
      // Completeness: every consistent manifold edge between a front and a back face is there.
      for (std::uint32_t e = 0; e < topo.edges.size(); ++e) {
        const TopoEdge& edge = topo.edges[e];
        if (!edge.is_manifold() || !edge.consistent) continue;
        if (topo.face_normals[edge.face0] == glm::dvec3(0.0) || topo.face_normals[edge.face1] == glm::dvec3(0.0)) continue;
        const bool contour = is_front_facing(mesh, topo, cam, edge.face0) != is_front_facing(mesh, topo, cam, edge.face1);
        EXPECT_EQ(contour, reported.count({e, LineType::contour}) == 1) << "edge " << e;
      }
      // Borders and non-manifold edges are exactly the topology's.
      std::size_t borders = 0, nonmanifold = 0;
      for (const auto& [e, type] : reported) {
        borders += type == LineType::border;
        nonmanifold += type == LineType::nonmanifold;
      }
      EXPECT_EQ(borders, topo.border_edge_count());
      EXPECT_EQ(nonmanifold, topo.nonmanifold_edge_count());
    }
  }
}

TEST(ExtractCorpus, ClosedMeshContoursFormClosedLoops) {
  // On a closed consistent manifold every vertex touches an even number of contour edges.
  for (const CorpusMesh& item : corpus()) {
    const Topology topo = build_topology(item.mesh);
    if (topo.border_edge_count() || topo.nonmanifold_edge_count()) continue;
    if (std::any_of(topo.edges.begin(), topo.edges.end(), [](const TopoEdge& e) { return !e.consistent; })) continue;
    SCOPED_TRACE(item.name);
    for (const Camera& cam : corpus_cameras(item.mesh)) {
      std::map<std::uint32_t, int> degree;
      for (const FeatureEdge& fe : extract_feature_lines(item.mesh, topo, cam, only(LineType::contour))) {
        ++degree[topo.edges[fe.edge].v0];
        ++degree[topo.edges[fe.edge].v1];
      }
      EXPECT_FALSE(degree.empty());
      for (const auto& [v, d] : degree) EXPECT_EQ(d % 2, 0) << "vertex " << v;
    }
  }
}

}  // namespace
}  // namespace lw
