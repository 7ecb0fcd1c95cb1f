// Lines from curvature (geometry/curvature.h), one straight segment per triangle, as rtsc
// (DeCarlo and Rusinkiewicz) draws them:
//   suggestive contours (DeCarlo et al. 2003): the zero set of the radial curvature k_r, kept
//     where its derivative along the projected view direction, D_w k_r, over n.v exceeds a
//     threshold (and n.v > 0): the contours that would appear from a nearby view;
//   curvature ridges and valleys (Ohtake, Belyaev and Seidel 2004): where the larger-magnitude
//     principal curvature is extremal along its own direction, k1 > 0 for ridges, k2 < 0 for
//     valleys, kept where that curvature exceeds a threshold.
//   apparent ridges (Judd, Durand and Adelson 2007): where the view-dependent curvature q1 (how
//     fast the normal turns per unit of image distance, at most) is a maximum along its own
//     direction in the image, kept where q1 exceeds a threshold; view-dependent.
// Thresholds are over the mesh's feature size (median edge length), so they do not depend on
// the model's scale. Zero crossings on an edge are computed from its vertex of smaller index,
// so the two triangles of an edge find the same point bit for bit and the segments chain.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <optional>
#include <tuple>

#include <tbb/parallel_for.h>

#include "geometry/error.h"
#include "lines/extract_detail.h"
#include "lines/point_table.h"

namespace lw::detail {
namespace {

using glm::dvec3;

// Runs segments_of(f, out) for every face, in blocks, and joins the blocks in face order, so
// the result does not depend on the scheduling.
template <typename SegmentsOf>
std::vector<FeatureEdge> per_face_segments(std::size_t face_count, const SegmentsOf& segments_of) {
  constexpr std::size_t kBlock = 4096;
  const std::size_t blocks = (face_count + kBlock - 1) / kBlock;
  std::vector<std::vector<FeatureEdge>> parts(blocks);
  tbb::parallel_for(std::size_t(0), blocks, [&](std::size_t b) {
    const std::size_t end = std::min(face_count, (b + 1) * kBlock);
    for (std::size_t f = b * kBlock; f < end; ++f) segments_of(std::uint32_t(f), parts[b]);
  });
  std::size_t total = 0;
  for (const auto& p : parts) total += p.size();
  std::vector<FeatureEdge> out;
  out.reserve(total);
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

// Stacked copies of a triangle give the same segment bit for bit, because every end is computed
// from the face's vertices in index order, whatever their order in the face: the first face
// stands for them all (two equal segments would chain into a closed chain of two points).
// Finding equal segments is far cheaper than finding the mesh's stacked faces in every view.
void drop_repeated_segments(std::vector<FeatureEdge>& segments) {
  const auto less = [](const dvec3& p, const dvec3& q) { return std::tie(p.x, p.y, p.z) < std::tie(q.x, q.y, q.z); };
  // Each segment's ends in a fixed order, so a b-a copy of an a-b segment is the same key.
  std::vector<std::array<dvec3, 2>> ends(segments.size());
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const FeatureEdge& s = segments[i];
    ends[i] = less(s.b, s.a) ? std::array<dvec3, 2>{s.b, s.a} : std::array<dvec3, 2>{s.a, s.b};
  }
  IdTable table(segments.size());
  const auto same = [&](std::uint32_t x, std::uint32_t y) { return ends[x][0] == ends[y][0] && ends[x][1] == ends[y][1]; };
  std::size_t kept = 0;
  for (std::uint32_t i = 0; i < segments.size(); ++i) {
    const std::uint64_t h = point_hash(ends[i][0]) ^ (point_hash(ends[i][1]) * 0x9e3779b97f4a7c15ull);
    if (table.find_or_insert(h, i, same) == i) segments[kept++] = segments[i];  // the first of its copies
  }
  segments.resize(kept);
}

// Drops the segments of every connected run (segments meeting end to end, at the same point)
// shorter than min_px in the image. On a noisy or finely tessellated surface most suggestive
// contours are such runs, a few pixels long, that only add hatching-like noise, and each would
// still cost rays and chaining; a run is dropped whole, so what is kept is unchanged.
void drop_short_runs(std::vector<FeatureEdge>& segments, const Camera& camera, double min_px) {
  if (!(min_px > 0.0) || segments.empty()) return;
  const auto n = std::uint32_t(segments.size());
  std::vector<std::uint32_t> parent(n);
  for (std::uint32_t i = 0; i < n; ++i) parent[i] = i;
  const auto root = [&](std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  // End 2i is segment i's a, 2i + 1 its b; ends at one point join their segments' runs (the
  // runs, and so what is kept, do not depend on the order the joins are made in).
  const auto end_point = [&](std::uint32_t end) -> const dvec3& { return end & 1u ? segments[end / 2].b : segments[end / 2].a; };
  IdTable table(2 * std::size_t(n));
  const auto same = [&](std::uint32_t x, std::uint32_t y) { return end_point(x) == end_point(y); };
  for (std::uint32_t end = 0; end < 2 * n; ++end) {
    const std::uint32_t first = table.find_or_insert(point_hash(end_point(end)), end, same);
    if (first != end) parent[root(end / 2)] = root(first / 2);
  }
  const Projector projector(camera);
  std::vector<double> length(n, 0.0);
  for (std::uint32_t i = 0; i < n; ++i) {
    const ImagePoint a = projector.project(segments[i].a), b = projector.project(segments[i].b);
    // Behind the eye the image length means nothing: keep such runs.
    const double l = a.depth > 0.0 && b.depth > 0.0 ? std::hypot(a.x - b.x, a.y - b.y) : min_px;
    length[root(i)] += l;
  }
  std::size_t kept = 0;
  for (std::uint32_t i = 0; i < n; ++i)
    if (length[root(i)] >= min_px) segments[kept++] = segments[i];
  segments.resize(kept);
}

FeatureEdge face_segment(const dvec3& a, const dvec3& b, LineType type, std::uint32_t f) {
  FeatureEdge fe;
  fe.a = a;
  fe.b = b;
  fe.type = type;
  fe.edge = kNoEdge;
  fe.faces = {f, kNoFace};
  return fe;
}

// The parameter along the edge (from the smaller vertex index) where the linear function with
// values ga, gb at vertices a, b crosses zero.
struct EdgeCrossing {
  std::uint32_t from = 0, to = 0;
  double t = 0.0;
};
EdgeCrossing zero_on_edge(std::uint32_t a, std::uint32_t b, double ga, double gb) {
  if (a > b) {
    std::swap(a, b);
    std::swap(ga, gb);
  }
  const double d = ga - gb;
  return {a, b, d != 0.0 ? std::clamp(ga / d, 0.0, 1.0) : 0.5};
}

dvec3 point_at(const Mesh& mesh, const EdgeCrossing& x) {
  const dvec3 pa = mesh.position(x.from), pb = mesh.position(x.to);
  // Exactly the vertex at either end (pa + (pb - pa) can round off pb), so that a line through
  // vertices found from either side of an edge is the same segment bit for bit.
  return x.t == 1.0 ? pb : pa + x.t * (pb - pa);
}

template <typename Values>
double value_at(const Values& values, const EdgeCrossing& x) {
  return (1.0 - x.t) * double(values[x.from]) + x.t * double(values[x.to]);
}

// The part [s0, s1] of [0, 1] where a linear function with end values f0, f1 is positive.
struct Interval {
  double lo = 0.0, hi = 1.0;
  bool empty() const { return !(hi > lo); }
};
Interval positive_part(double f0, double f1) {
  if (f0 > 0.0 && f1 > 0.0) return {0.0, 1.0};
  if (!(f0 > 0.0) && !(f1 > 0.0)) return {0.0, 0.0};
  const double s = f0 / (f0 - f1);
  return f0 > 0.0 ? Interval{0.0, s} : Interval{s, 1.0};
}

// Per-vertex view-dependent fields of rtsc's compute_perview.
struct SuggestiveFields {
  std::vector<float> kr;    // radial curvature times sin^2(theta): its sign and zeros are k_r's
  std::vector<float> test;  // D_w k_r sin(theta)/cos(theta) less threshold n.v: > 0 keeps
  std::vector<float> ndotv;
};

// |k_r| times the feature size below this is taken as exactly zero. Flat parts of CAD meshes
// have k_r = 0 exactly; a value this small beside ordinary curvatures would put its crossing
// so close to the vertex that it rounds onto it, and two faces would give the same segment.
constexpr double kZeroRadialCurvature = 1e-9;

// The unit direction from a vertex toward the eye (orthographic: toward the viewer), the v of
// the view-dependent fields.
class ToEye {
 public:
  explicit ToEye(const Camera& camera)
      : perspective_(camera.projection == Projection::perspective),
        eye_(camera_eye(camera)),
        toward_viewer_(-camera_forward(camera)) {}
  dvec3 operator()(const Mesh& mesh, std::size_t v) const {
    const dvec3 to_eye = perspective_ ? eye_ - mesh.position(std::uint32_t(v)) : toward_viewer_;
    const double len = glm::length(to_eye);
    return len > 0.0 ? to_eye / len : toward_viewer_;
  }

 private:
  bool perspective_;
  dvec3 eye_, toward_viewer_;
};

SuggestiveFields suggestive_fields(const Mesh& mesh, const Camera& camera, const Curvature& c, double threshold) {
  const ToEye to_eye(camera);
  const double fs = c.feature_size > 0.0 ? c.feature_size : 1.0;
  const double scaled_threshold = threshold / (fs * fs);
  const std::size_t nv = c.size();
  SuggestiveFields out{std::vector<float>(nv), std::vector<float>(nv), std::vector<float>(nv)};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      const dvec3 view = to_eye(mesh, v);
      const double ndotv = glm::dot(view, dvec3(c.normals[v]));
      const double u = glm::dot(view, dvec3(c.dir1[v])), w = glm::dot(view, dvec3(c.dir2[v]));
      const double u2 = u * u, w2 = w * w;
      const double k1 = c.k1[v], k2 = c.k2[v];
      const std::array<float, 4>& d = c.dcurv[v];
      double test = -1.0;
      if (u2 + w2 > 0.0) {
        // D_w k_r (sin/cos folded in), rtsc's sctest_num: the cubic term plus the torsion term.
        const double csc2 = 1.0 / (u2 + w2);
        const double tr = (k2 - k1) * u * w * csc2;
        const double num = (u2 * (u * d[0] + 3.0 * w * d[1]) + w2 * (3.0 * u * d[2] + w * d[3])) * csc2 -
                           2.0 * ndotv * tr * tr;
        test = num - scaled_threshold * ndotv;
      }
      const double kr = k1 * u2 + k2 * w2;
      out.kr[v] = std::abs(kr) * fs < kZeroRadialCurvature ? 0.0f : float(kr);
      out.test[v] = std::isfinite(test) ? float(test) : -1.0f;
      out.ndotv[v] = float(ndotv);
    }
  });
  return out;
}

int sign_of(float x) { return (x > 0.0f) - (x < 0.0f); }

// A segment end at a vertex: an edge crossing at its start.
EdgeCrossing at_vertex(std::uint32_t v) { return {v, v, 0.0}; }

// Whether face f draws the zero set along its edge k, whose two vertices have k_r = 0 and whose
// third is positive. That edge is a zero crossing only where k_r has the other sign across it
// (not beside a flat patch, where it is zero on one side), and every positive face of the edge
// would find it: the first one draws it, once.
bool draws_zero_edge(const Mesh& mesh, const Topology& topology, const SuggestiveFields& fields, std::uint32_t f,
                     int k) {
  const std::uint32_t e = topology.face_edges[f][std::size_t(k)];
  if (e == kNoEdge) return false;
  bool negative_across = false;
  std::uint32_t first_positive = kNoFace;
  for (const std::uint32_t g : topology.faces_of(e)) {
    const int s = sign_of(fields.kr[opposite_vertex(mesh, g, topology.edges[e])]);
    negative_across = negative_across || s < 0;
    if (s > 0) first_positive = std::min(first_positive, g);
  }
  return negative_across && first_positive == f;
}

// The ends of face f's piece of the zero set of k_r, as marching triangles finds it with three
// signs (+, 0, -): the crossing on each edge whose ends have opposite signs, and each vertex
// where k_r is zero between a positive and a negative vertex. No segment lies along an edge
// unless draws_zero_edge says so, and no two ends are the same point, so no two faces give
// the same segment (two such would chain into a closed chain of two points).
std::optional<std::array<EdgeCrossing, 2>> zero_set_ends(const Mesh& mesh, const Topology& topology,
                                                        const SuggestiveFields& fields, std::uint32_t f) {
  const glm::uvec3& tri = mesh.triangles[f];
  std::array<int, 3> s{};
  int positive = 0, negative = 0;
  for (int k = 0; k < 3; ++k) {
    s[std::size_t(k)] = sign_of(fields.kr[tri[k]]);
    positive += s[std::size_t(k)] > 0;
    negative += s[std::size_t(k)] < 0;
  }
  if (positive == 0 || negative == 0) {
    // The only zero set without a sign change here: an edge between two zero vertices.
    if (positive != 1 || negative != 0) return std::nullopt;
    for (int k = 0; k < 3; ++k) {
      const int k1 = (k + 1) % 3;
      if (s[std::size_t(k)] == 0 && s[std::size_t(k1)] == 0 && draws_zero_edge(mesh, topology, fields, f, k))
        return std::array<EdgeCrossing, 2>{at_vertex(tri[k]), at_vertex(tri[k1])};
    }
    return std::nullopt;
  }
  std::array<EdgeCrossing, 2> ends;
  int n = 0;
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3;
    if (s[std::size_t(k)] == 0) ends[std::size_t(n++)] = at_vertex(tri[k]);
    else if (s[std::size_t(k)] * s[std::size_t(k1)] < 0)
      ends[std::size_t(n++)] = zero_on_edge(tri[k], tri[k1], fields.kr[tri[k]], fields.kr[tri[k1]]);
  }
  LW_CHECK(n == 2);
  // In index order, so that a stacked copy of the face trims it the same way, bit for bit.
  if (std::tie(ends[1].from, ends[1].to) < std::tie(ends[0].from, ends[0].to)) std::swap(ends[0], ends[1]);
  return ends;
}

void suggestive_segment(const Mesh& mesh, const Topology& topology, const SuggestiveFields& fields, std::uint32_t f,
                        std::vector<FeatureEdge>& out) {
  const glm::uvec3& tri = mesh.triangles[f];
  if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) return;
  // Quick rejects: no part of the face passes the derivative test, or it faces away.
  if (!(fields.test[tri[0]] > 0.0f || fields.test[tri[1]] > 0.0f || fields.test[tri[2]] > 0.0f)) return;
  if (!(fields.ndotv[tri[0]] > 0.0f || fields.ndotv[tri[1]] > 0.0f || fields.ndotv[tri[2]] > 0.0f)) return;
  const std::optional<std::array<EdgeCrossing, 2>> ends = zero_set_ends(mesh, topology, fields, f);
  if (!ends) return;
  const auto& [e0, e1] = *ends;
  // Trim to where both the derivative test and n.v are positive (rtsc's draw_face_isoline2).
  const Interval keep = positive_part(value_at(fields.test, e0), value_at(fields.test, e1));
  const Interval front = positive_part(value_at(fields.ndotv, e0), value_at(fields.ndotv, e1));
  const Interval both{std::max(keep.lo, front.lo), std::min(keep.hi, front.hi)};
  if (both.empty()) return;
  const dvec3 p = point_at(mesh, e0), q = point_at(mesh, e1);
  // Whole segments keep their exact shared end points, so they chain with their neighbours.
  const dvec3 a = both.lo == 0.0 ? p : p + both.lo * (q - p);
  const dvec3 b = both.hi == 1.0 ? q : p + both.hi * (q - p);
  if (a != b) out.push_back(face_segment(a, b, LineType::suggestive, f));
}

// Per-vertex fields of rtsc's draw_face_ridges for ridges (k1) or valleys (k2).
struct ExtremalFields {
  std::vector<std::uint8_t> eligible;  // the principal curvature of this kind dominates
  std::vector<float> k;                // its magnitude
  std::vector<float> e;                // its derivative along its own direction
  std::vector<glm::vec3> t;            // that direction times the derivative, signed to point
                                       // uphill (towards larger |k|): invariant to the
                                       // direction's arbitrary sign
};

ExtremalFields extremal_fields(const Curvature& c, bool ridge) {
  const std::size_t nv = c.size();
  ExtremalFields out{std::vector<std::uint8_t>(nv), std::vector<float>(nv), std::vector<float>(nv),
                     std::vector<glm::vec3>(nv)};
  tbb::parallel_for(std::size_t(0), nv, [&](std::size_t v) {
    const float k1 = c.k1[v], k2 = c.k2[v];
    out.eligible[v] = ridge ? (k1 > 0.0f && k1 >= -k2) : (k2 < 0.0f && -k2 >= k1);
    out.k[v] = ridge ? k1 : -k2;
    out.e[v] = ridge ? c.dcurv[v][0] : c.dcurv[v][3];
    out.t[v] = ridge ? c.dcurv[v][0] * c.dir1[v] : -c.dcurv[v][3] * c.dir2[v];
  });
  return out;
}

EdgeCrossing extremum_on_edge(const ExtremalFields& x, std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  const double ea = std::abs(double(x.e[a])), eb = std::abs(double(x.e[b]));
  return {a, b, ea + eb > 0.0 ? ea / (ea + eb) : 0.5};
}

void extremal_segments(const Mesh& mesh, const ExtremalFields& x, double threshold, LineType type, std::uint32_t f,
                       std::vector<FeatureEdge>& out) {
  // In index order, so that a stacked copy of the face gives the same segments, bit for bit
  // (the tests below do not depend on the face's orientation).
  glm::uvec3 v = mesh.triangles[f];
  if (v[0] > v[1]) std::swap(v[0], v[1]);
  if (v[1] > v[2]) std::swap(v[1], v[2]);
  if (v[0] > v[1]) std::swap(v[0], v[1]);
  if (v[0] == v[1] || v[1] == v[2]) return;
  if (!(x.eligible[v[0]] && x.eligible[v[1]] && x.eligible[v[2]])) return;
  // An extremum on edge (i, j): the uphill vectors point against each other, and at least
  // one of them points along the edge the right way (a maximum, not a minimum). Strictly: a
  // vertex exactly on a line of symmetry has a zero derivative, and a zero vector points no
  // way, so the other end decides (on a cylinder's vertex row facing the eye, a minimum of the
  // view-dependent curvature, both ends of an edge along the row have zeros: no extremum).
  std::array<bool, 3> crossed{};  // crossed[k]: on edge (v[k], v[k+1])
  int count = 0;
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t i = v[k], j = v[(k + 1) % 3];
    const dvec3 ti(x.t[i]), tj(x.t[j]);
    const dvec3 along = mesh.position(j) - mesh.position(i);
    const bool opposed = glm::dot(ti, tj) <= 0.0;
    const bool maximum = glm::dot(ti, along) > 0.0 || glm::dot(tj, along) < 0.0;
    crossed[std::size_t(k)] = opposed && maximum;
    count += crossed[std::size_t(k)];
  }
  if (count < 2) return;
  auto strong = [&](const EdgeCrossing& e) { return std::abs(value_at(x.k, e)) > threshold; };
  if (count == 2) {
    std::array<EdgeCrossing, 2> ends;
    int n = 0;
    for (int k = 0; k < 3; ++k)
      if (crossed[std::size_t(k)]) ends[std::size_t(n++)] = extremum_on_edge(x, v[k], v[(k + 1) % 3]);
    const dvec3 a = point_at(mesh, ends[0]), b = point_at(mesh, ends[1]);
    // A ridge through a vertex crosses both its edges there: a point, not a segment.
    if (a != b && (strong(ends[0]) || strong(ends[1]))) out.push_back(face_segment(a, b, type, f));
    return;
  }
  // Three crossings: each joins the centre, as in rtsc.
  const dvec3 centre = (mesh.position(v[0]) + mesh.position(v[1]) + mesh.position(v[2])) / 3.0;
  const double k_centre = (double(x.k[v[0]]) + double(x.k[v[1]]) + double(x.k[v[2]])) / 3.0;
  for (int k = 0; k < 3; ++k) {
    const EdgeCrossing e = extremum_on_edge(x, v[k], v[(k + 1) % 3]);
    if (crossed[std::size_t(k)] && (strong(e) || k_centre > threshold))
      out.push_back(face_segment(point_at(mesh, e), centre, type, f));
  }
}

// |n.v| below this is taken as this: q1 grows as 1 / |n.v| towards the contour, and a vertex
// exactly on it would make q1 infinite. 1e-4 puts q1 four orders of magnitude above the surface
// curvature, far past any threshold, and keeps the gradients finite.
constexpr double kMinViewCosine = 1e-4;

// The largest singular value of the 2x2 matrix Q = [q11 q12; q21 q22] and its right singular
// vector (x, y): the largest eigenvalue of Q^T Q, symmetric, and its eigenvector.
struct LargestSingular {
  double value = 0.0;
  glm::dvec2 vector{1.0, 0.0};
};
LargestSingular largest_singular(double q11, double q12, double q21, double q22) {
  const double m1 = q11 * q11 + q21 * q21, m12 = q11 * q12 + q21 * q22, m2 = q12 * q12 + q22 * q22;
  // (sqrt, not hypot: hypot's care for overflow took half the time of the per-vertex pass; a
  // curvature so large that this overflows gives a non-finite q1, which the caller zeroes.)
  const double half = 0.5 * (m1 - m2), root = std::sqrt(half * half + m12 * m12);
  const double lambda = 0.5 * (m1 + m2) + root;
  LargestSingular out;
  out.value = std::sqrt(std::max(lambda, 0.0));
  // Of the two forms of the eigenvector, the one without cancellation: (lambda - m2, m12) has
  // lambda - m2 = half + root, (m12, lambda - m1) has lambda - m1 = root - half.
  if (root > 0.0) {
    const glm::dvec2 e = half >= 0.0 ? glm::dvec2(half + root, m12) : glm::dvec2(m12, root - half);
    const double len = glm::length(e);
    if (len > 0.0 && std::isfinite(len)) out.vector = e / len;
  }
  // root == 0: Q^T Q is a multiple of the identity (a sphere seen head-on): any direction.
  return out;
}

// q1 and t1 at vertex v for the unit vector `view` towards the eye (extract_detail.h).
struct ViewCurvatureAt {
  double q1 = 0.0;
  dvec3 t1{0.0};
};
ViewCurvatureAt view_curvature_at(const Curvature& c, std::size_t v, const dvec3& view, double ndotv) {
  const dvec3 n(c.normals[v]), d1(c.dir1[v]), d2(c.dir2[v]);
  const double cosine = std::max(std::abs(ndotv), kMinViewCosine);
  // The tangent frame (w, w_perp): w the projected view direction, in the principal frame
  // w = a d1 + b d2; w_perp = n x w = a d2 - b d1. Head-on, w is any direction: d1.
  double a = glm::dot(view, d1), b = glm::dot(view, d2);
  const double s = std::sqrt(a * a + b * b);
  if (s > 1e-12) a /= s, b /= s;
  else a = 1.0, b = 0.0;
  const double k1 = c.k1[v], k2 = c.k2[v];
  // The shape operator in (w, w_perp), and Q = S P^-1 with P^-1 = diag(1 / |n.v|, 1) from the
  // image frame (the image of w, normalised; w_perp) to (w, w_perp).
  const double s_ww = k1 * a * a + k2 * b * b, s_pp = k1 * b * b + k2 * a * a, s_wp = (k2 - k1) * a * b;
  const LargestSingular q = largest_singular(s_ww / cosine, s_wp, s_wp / cosine, s_pp);
  const dvec3 w = a * d1 + b * d2, w_perp = a * d2 - b * d1;
  return {q.value, (q.vector.x / cosine) * w + q.vector.y * w_perp};
}

// Per vertex, the area-weighted mean of the gradients of the linearly interpolated values over
// its faces that face the eye (n.v > 0 at all three corners), and the same mean of their
// lengths: the scale below which the mean is rounding (where the faces' gradients cancel, as at
// a vertex on a maximum). A face across the contour joins two sheets of the image, folded over
// each other, with q1 peaking between them: its gradient points back into the front sheet from
// the vertex nearest the contour, which then looked like a maximum one face inside the outline.
// A face's area times its gradient is sum_i value_i (n x e_i) / 2, with e_i the edge opposite
// corner i, counter-clockwise, and n its unit normal: degenerate faces add nothing. Serial over
// the faces, so the sums (and the lines) do not depend on the scheduling.
struct VertexGradients {
  std::vector<glm::vec3> gradient;
  std::vector<float> scale;
};
bool faces_eye(const std::vector<float>& ndotv, const glm::uvec3& t) {
  return ndotv[t[0]] > 0.0f && ndotv[t[1]] > 0.0f && ndotv[t[2]] > 0.0f;
}

// needed: #V flags; the sums are complete at the flagged vertices (faces without one are skipped).
VertexGradients front_vertex_gradients(const Mesh& mesh, const std::vector<float>& values,
                                       const std::vector<float>& ndotv, const std::vector<std::uint8_t>& needed) {
  const std::size_t nv = mesh.vertex_count();
  VertexGradients out{std::vector<glm::vec3>(nv, glm::vec3(0.0f)), std::vector<float>(nv, 0.0f)};
  std::vector<float> area(nv, 0.0f);
  for (const glm::uvec3& t : mesh.triangles) {
    if (!(needed[t[0]] || needed[t[1]] || needed[t[2]]) || !faces_eye(ndotv, t)) continue;
    const dvec3 p0 = mesh.position(t[0]), p1 = mesh.position(t[1]), p2 = mesh.position(t[2]);
    const dvec3 cross = glm::cross(p1 - p0, p2 - p0);
    const double twice_area = glm::length(cross);
    if (!(twice_area > 0.0) || !std::isfinite(twice_area)) continue;
    const dvec3 n = cross / twice_area;
    const dvec3 weighted = 0.5 * (double(values[t[0]]) * glm::cross(n, p2 - p1) +
                                  double(values[t[1]]) * glm::cross(n, p0 - p2) +
                                  double(values[t[2]]) * glm::cross(n, p1 - p0));
    const double length = glm::length(weighted);
    if (!std::isfinite(length)) continue;
    for (int k = 0; k < 3; ++k) {
      out.gradient[t[k]] += glm::vec3(weighted);
      out.scale[t[k]] += float(length);
      area[t[k]] += float(0.5 * twice_area);
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
    if (area[v] > 0.0f) out.gradient[v] /= area[v], out.scale[v] /= area[v];
  return out;
}

// Derivatives below this share of the scale of their faces' gradients are rounding: zero.
constexpr double kCancelledDerivative = 1e-5;

// q1, t1 and n.v at every vertex; dq1 where a face could draw a ridge: at the vertices of the
// faces facing the eye with a vertex's q1 over min_q1 (everywhere for min_q1 = 0), 0 elsewhere.
// A face draws no segment unless q1 somewhere on it exceeds min_q1 (the threshold), and q1 on a
// face is at most its largest vertex value, so the others never need it: with a threshold, the
// gradients (a serial pass) are only summed over the few faces near such vertices, and vertices
// turned away (n.v <= 0, on no face that draws) keep q1 = 0 and t1 = 0.
ViewDependentCurvature view_fields(const Mesh& mesh, const Camera& camera, const Curvature& c, double min_q1) {
  LW_CHECK(c.size() == mesh.vertex_count());
  const ToEye to_eye(camera);
  const std::size_t nv = c.size();
  ViewDependentCurvature out{std::vector<float>(nv), std::vector<float>(nv), std::vector<float>(nv),
                             std::vector<glm::vec3>(nv)};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      const dvec3 view = to_eye(mesh, v);
      const double ndotv = glm::dot(view, dvec3(c.normals[v]));
      out.ndotv[v] = float(ndotv);
      if (min_q1 > 0.0 && !(out.ndotv[v] > 0.0f)) continue;  // (q1 0) no face with it draws
      const ViewCurvatureAt at = view_curvature_at(c, v, view, ndotv);
      const bool finite = std::isfinite(at.q1) && std::isfinite(at.t1.x + at.t1.y + at.t1.z);
      out.q1[v] = finite ? float(at.q1) : 0.0f;
      out.t1[v] = finite ? glm::vec3(at.t1) : glm::vec3(0.0f);
    }
  });
  std::vector<std::uint8_t> needed(nv, min_q1 > 0.0 ? 0 : 1);
  if (min_q1 > 0.0)
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.triangle_count(), 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t f = r.begin(); f != r.end(); ++f) {
                          const glm::uvec3& t = mesh.triangles[f];
                          if (!faces_eye(out.ndotv, t)) continue;
                          if (!(std::max({out.q1[t[0]], out.q1[t[1]], out.q1[t[2]]}) > min_q1)) continue;
                          // (several threads may set the same flag to 1: relaxed atomic stores)
                          for (int k = 0; k < 3; ++k)
                            std::atomic_ref<std::uint8_t>(needed[t[k]]).store(1, std::memory_order_relaxed);
                        }
                      });
  const VertexGradients gradients = front_vertex_gradients(mesh, out.q1, out.ndotv, needed);
  tbb::parallel_for(std::size_t(0), nv, [&](std::size_t v) {
    if (!needed[v]) return;
    const dvec3 t1(out.t1[v]);
    const double d = glm::dot(dvec3(gradients.gradient[v]), t1);
    // A vertex on a maximum (on the contour, where q1 peaks) has faces whose gradients cancel:
    // what is left is rounding, of either sign, and would break the ridge there.
    const bool cancelled = std::abs(d) <= kCancelledDerivative * double(gradients.scale[v]) * glm::length(t1);
    out.dq1[v] = std::isfinite(d) && !cancelled ? float(d) : 0.0f;
  });
  return out;
}

}  // namespace

ViewDependentCurvature view_dependent_curvature(const Mesh& mesh, const Camera& camera, const Curvature& c) {
  return view_fields(mesh, camera, c, 0.0);
}

std::vector<FeatureEdge> find_apparent_ridges(const Mesh& mesh, const Camera& camera, const Curvature& curvature,
                                              double threshold, double min_length_px) {
  const double fs = curvature.feature_size > 0.0 ? curvature.feature_size : 1.0;
  const double scaled_threshold = threshold / fs;
  const ViewDependentCurvature view = view_fields(mesh, camera, curvature, scaled_threshold);
  // The maxima of q1 along t1 are those of curvature ridges with q1 for k and t1 for the
  // principal direction: the same segments per face (extremal_segments).
  const std::size_t nv = view.q1.size();
  ExtremalFields fields{std::vector<std::uint8_t>(nv), view.q1, view.dq1, std::vector<glm::vec3>(nv)};
  tbb::parallel_for(std::size_t(0), nv, [&](std::size_t v) {
    fields.eligible[v] = view.q1[v] > 0.0f;
    fields.t[v] = view.dq1[v] * view.t1[v];
  });
  std::vector<FeatureEdge> segments =
      per_face_segments(mesh.triangle_count(), [&](std::uint32_t f, std::vector<FeatureEdge>& out) {
        // Only faces wholly facing the eye. q1 is unbounded at the contour, so every contour
        // is also an apparent ridge, found on the faces across it (rtsc draws all faces): the
        // contour line type draws it exactly, and this copy, a face off it, lies half behind
        // its own surface, so it came out as a broken second outline beside the contour.
        const glm::uvec3& t = mesh.triangles[f];
        if (!faces_eye(view.ndotv, t)) return;
        // Quick reject, as view_fields: q1 on the face stays at or below the threshold.
        if (!(std::max({view.q1[t[0]], view.q1[t[1]], view.q1[t[2]]}) > scaled_threshold)) return;
        extremal_segments(mesh, fields, scaled_threshold, LineType::apparent_ridge, f, out);
      });
  drop_repeated_segments(segments);
  drop_short_runs(segments, camera, min_length_px);
  return segments;
}

std::vector<FeatureEdge> find_suggestive_contours(const Mesh& mesh, const Topology& topology, const Camera& camera,
                                                  const Curvature& curvature, double threshold, double min_length_px) {
  LW_CHECK(curvature.size() == mesh.vertex_count());
  const SuggestiveFields fields = suggestive_fields(mesh, camera, curvature, threshold);
  std::vector<FeatureEdge> segments =
      per_face_segments(mesh.triangle_count(), [&](std::uint32_t f, std::vector<FeatureEdge>& out) {
        suggestive_segment(mesh, topology, fields, f, out);
      });
  drop_repeated_segments(segments);
  drop_short_runs(segments, camera, min_length_px);
  return segments;
}

std::vector<FeatureEdge> find_curvature_extrema(const Mesh& mesh, const Curvature& curvature, LineType type,
                                                double threshold) {
  LW_CHECK(curvature.size() == mesh.vertex_count());
  LW_CHECK(type == LineType::curvature_ridge || type == LineType::curvature_valley);
  const ExtremalFields fields = extremal_fields(curvature, type == LineType::curvature_ridge);
  const double fs = curvature.feature_size > 0.0 ? curvature.feature_size : 1.0;
  const double scaled_threshold = threshold / fs;
  std::vector<FeatureEdge> segments =
      per_face_segments(mesh.triangle_count(), [&](std::uint32_t f, std::vector<FeatureEdge>& out) {
        extremal_segments(mesh, fields, scaled_threshold, type, f, out);
      });
  drop_repeated_segments(segments);
  return segments;
}

}  // namespace lw::detail
