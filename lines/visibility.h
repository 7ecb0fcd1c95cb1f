#pragma once
// Exact visibility of feature edges by ray casting (Bénard and Hertzmann 2019, section 7):
// visibility can only change where a curve crosses a contour or border in the image
// (T-junction), where it pierces a surface, or at the clipping planes. Every feature edge is
// split at those events, then one ray per piece, from its midpoint toward the eye, counts the
// surfaces in front of it: the quantitative invisibility (QI, 0 = visible).
//
// Pipeline (resolve_visibility):
//   1. clip     each feature to the view frustum: near and far planes and the four image
//               sides, as half-spaces in world space (exact: all are planes, so the kept part
//               of a segment is one interval [t_lo, t_hi] of its parameter)
//   2. split    at image-space crossings with every occluder segment (contours and borders:
//               found through a uniform grid over the image, so the work is near-linear), at
//               occluder end points lying on the feature, and where the segment pierces a
//               triangle (rays cast along the segment itself)
//               Crossings where the occluder is behind the feature are skipped: the sheets
//               that end at a contour or border lie at its depth, so they cannot cover it.
//               Pairs sharing an end point are not intersected (they meet only there); only
//               the collinear case, an occluder end lying on the feature, is looked for.
//               Crowded cells: a grid cell with more than 256 occluders (ordinary meshes hold
//               a handful; ~50k contour edges radiating from one vertex of a fan of slivers
//               put them all in one) is subdivided as a quadtree, squares with more than 256
//               splitting in four, but not below 1/4 pixel. So the pair tests stay near-linear:
//                 - a square all of whose occluders end at one point (a fan's hub) is not
//                   split further; a feature ending there too passes over it (no crossing but
//                   the shared point is possible; the collinear overlap case is not looked for
//                   there), any other feature is tested against all of them;
//                 - a square still crowded at 1/4 pixel is saturated: its pairs are not tested,
//                   and instead the feature is split where it enters and leaves the square, so
//                   the sub-pixel part inside gets its own ray. A crossing inside it can only
//                   misplace a visibility change by less than the square's diagonal (0.36 px).
//   3. QI       one ray per piece from its midpoint; with verify_ends, two more rays near the
//               piece's ends (9% and 91%) for pieces longer than verify_min_px, and bisection
//               where they disagree (a fallback for occluders the caller did not pass, or
//               numerical trouble); each part then takes the QI of its own midpoint ray
//   4. cleanup  (on by default) along strands of features of one type joined end to end at
//               degree-2 vertices: hidden gaps shorter than max_gap_px between visible runs
//               become visible; visible specks shorter than min_visible_px between hidden runs
//               (or free ends) become hidden, or are dropped when nothing hidden is next to them
//   5. select   pieces with min_qi <= qi <= max_qi
//
// What a visibility ray ignores (the self-occlusion rules), for a piece of feature F with
// midpoint p and the ray p + s * d, d unit toward the eye (perspective) or -view (orthographic),
// s in [origin_offset, distance to the near plane]:
//   - F's own faces: all faces around F.edge (Topology::faces_of) if F is a mesh edge, and
//     F.faces (intersection lines, smooth contours);
//   - hits at s < origin_offset = origin_offset_rel * R, R = RayScene::scene_radius(), on any
//     face: the ray starts slightly off the surface, relative to the scene size, so scaling the
//     whole scene (and camera) gives the same answer;
//   - hits at s < neighbor_ignore_rel * R on faces that share a vertex with F (the fans around
//     F's two vertices for a mesh edge, around the vertices of F.faces otherwise): a ray that
//     leaves a contour grazes the faces next to it, and such a hit says nothing about what is
//     in front. Hits on those faces farther along the ray count as usual (a zigzagging mesh
//     contour really is hidden by its neighbours there; cleanup removes the sub-pixel part).
//   - surfaces nearer than the near plane (they are clipped away when drawing).
//   - grazing rays: Embree tests triangles in float, so a ray that leaves a contour edge in the
//     plane of an edge-on face next to it can "hit" the far edge of the following face when in
//     exact terms it passes over that edge. Every hit Embree reports is checked again in double
//     precision with edge tests that are exactly antisymmetric across shared edges (so the check
//     is watertight itself): a hit that in exact terms lies past one edge of its triangle, only
//     on ignored faces or over a contour edge (outside both faces across it), is passed over.
//     Near a vertex or past a border the hit stands. No tolerance is involved, so scale does
//     not matter.
#include <cstddef>
#include <span>
#include <vector>

#include "geometry/camera.h"
#include "geometry/mesh.h"
#include "geometry/polyline.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "lines/view_surface.h"

namespace lw {

struct VisibilityOptions {
  // Cleanup of sub-pixel flicker (see the header comment); false = exact mode.
  bool cleanup = true;
  double min_visible_px = 0.5;  // visible runs shorter than this between hidden ones are specks
  double max_gap_px = 0.5;      // hidden runs shorter than this between visible ones are bridged
  // Which pieces are returned: min_qi <= qi <= max_qi. Visible only by default; hidden lines
  // too with max_qi = a large number. QI is counted exactly up to max_qi + 1: pieces deeper
  // than that are reported as max_qi + 1 internally and never returned.
  int min_qi = 0;
  int max_qi = 0;
  // Extra rays near both ends (at 9% and 91%) of every piece longer than verify_min_px,
  // bisecting where they disagree with the midpoint ray.
  bool verify_ends = true;
  double verify_min_px = 8.0;
  // Rays along each feature to find where it passes through a surface. Redundant (and can be
  // turned off to save one ray per feature) when `occluders` include all intersection lines.
  bool pierce_rays = true;
  // Self-occlusion tolerances, relative to RayScene::scene_radius() (see the header comment).
  double origin_offset_rel = 1e-5;
  double neighbor_ignore_rel = 1e-4;
  // Bound on the occluder grid's quadtrees (lines/occluder_grid.h); 0 = the default, linear in
  // the occluder count. Squares past it are resolved by rays instead of crossing tests.
  std::size_t max_quad_entries = 0;
  // Per feature (#features, or empty): 1 for a smooth contour edge of a view mesh
  // (lines/view_mesh.h). Its rays ignore the faces around its two vertices along their whole
  // length, not only near the origin, and the back-facing shortcut does not apply: the edge is
  // a chord of the smooth contour, inside the surface by its sag, so the faces next to it can
  // cover it in the image by up to that much (about a pixel) without hiding it; a real fold
  // within one ring of faces is a cusp, where visibility changes anyway.
  std::span<const std::uint8_t> smooth_features;
};

struct VisibilityStats {
  std::size_t features = 0;         // feature edges given
  std::size_t features_in_view = 0; // with a part inside the frustum and the image
  std::size_t occluders_in_view = 0;
  std::size_t crossing_tests = 0;   // feature-occluder pairs tested (found through the grid)
  std::size_t crossing_splits = 0;  // image-space T-junction splits
  std::size_t crowded_cells = 0;    // grid cells subdivided for holding too many occluders
  std::size_t crowded_cell_splits = 0;  // splits at the sides of saturated squares (see above)
  std::size_t squares_saturated_by_budget = 0;  // crowded squares left whole: occluders too dense
  std::size_t pierce_splits = 0;    // where a feature passes through a triangle
  std::size_t rays = 0;             // visibility rays cast (midpoints, verification, bisection)
  std::size_t disagreements = 0;    // pieces whose verification rays disagreed (bisected)
  std::size_t known_hidden = 0;     // features hidden without a ray (see resolve_visibility)
  std::size_t gaps_bridged = 0;
  std::size_t specks_hidden = 0;    // relabelled hidden
  std::size_t specks_dropped = 0;   // removed (no hidden neighbour)
  // Image-space lengths in pixels of everything inside the view, before and after cleanup.
  // hidden = qi >= 1 at any depth, whatever max_qi selects.
  double visible_px_exact = 0, hidden_px_exact = 0;
  double visible_px = 0, hidden_px = 0;
  // Wall-clock time of the stages: grid, fans and frustum; splitting and rays; cleanup.
  double seconds_setup = 0, seconds_split_and_rays = 0, seconds_cleanup = 0;
};

struct VisibilityResult {
  std::vector<EdgePiece> pieces;  // sorted by (feature, t0); adjacent pieces differ in qi
  VisibilityStats stats;
};

// Splits every feature edge where its visibility can change and returns the selected pieces.
// `occluders` must hold every contour and border edge of the mesh for this camera (and
// non-manifold edges, when there are any), whether or not those types are drawn: visibility
// only changes where a feature crosses one of them in the image. `features` may overlap it.
// Pieces refer to `features` by index; parts outside the frustum or the image are not returned.
// Shortcut: when only visible lines are asked for (max_qi = 0) and the mesh is closed and
// consistently wound (every edge manifold and consistent) and wholly beyond the near plane, a
// mesh edge all of whose faces face away from the eye is hidden (QI >= 1) without a ray.
VisibilityResult resolve_visibility(const Mesh& mesh, const Topology& topology, const RayScene& scene,
                                    const Camera& camera, std::span<const FeatureEdge> features,
                                    std::span<const FeatureEdge> occluders,
                                    const VisibilityOptions& options = {});
// The same on a view surface (a mesh with a view mesh's patch, lines/view_surface.h): feature
// edges and faces in its ids; `scene` must hold its faces in those ids (RayScene::layered).
VisibilityResult resolve_visibility(const ViewSurface& surface, const RayScene& scene, const Camera& camera,
                                    std::span<const FeatureEdge> features, std::span<const FeatureEdge> occluders,
                                    const VisibilityOptions& options = {});

// Length of a piece in the image (pixels): its 3D segment projects to a straight 2D segment.
double piece_length_px(const Camera& camera, const FeatureEdge& feature, const EdgePiece& piece);

}  // namespace lw
