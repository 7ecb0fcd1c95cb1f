// Rusinkiewicz 2004 curvature and curvature derivatives (see curvature.h). Five parallel
// passes, none with shared writes: vertex normals, faces fit the second fundamental form in
// their own frame, vertices gather and diagonalise it, faces fit its derivative from the
// vertices' tensors, vertices gather that. Faces store what the vertices gather, so each face
// is solved once, and each corner keeps the change between its face's and its vertex's frames,
// so each is rotated once (rotating frames was a third of the time at a million faces).
// Work is in double; results are stored as float, like the mesh's positions.
#include "geometry/curvature.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <Eigen/Dense>
#include <tbb/parallel_for.h>

#include "geometry/error.h"
#include "geometry/vertex_corners.h"

namespace lw {
namespace {

using glm::dvec3;

template <typename Body>
void for_each_index(std::size_t count, const Body& body) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 2048), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
  });
}

bool finite(const dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// A face's edges e[j] run opposite corner j: e[j] = p[j-1] - p[j+1] (indices mod 3), and its
// tangent frame is t along e[0], b = n x t.
struct FaceFrame {
  std::array<dvec3, 3> e;
  dvec3 t{0.0}, b{0.0};
  double area = 0.0;
  bool ok = false;  // false: degenerate (no plane), so no fit
};

FaceFrame face_frame(const Mesh& mesh, std::uint32_t f) {
  FaceFrame fr;
  const dvec3 p0 = mesh.corner(f, 0), p1 = mesh.corner(f, 1), p2 = mesh.corner(f, 2);
  fr.e = {p2 - p1, p0 - p2, p1 - p0};
  const dvec3 n = glm::cross(fr.e[0], fr.e[1]);
  const double twice_area = glm::length(n);
  const double longest2 = std::max({glm::dot(fr.e[0], fr.e[0]), glm::dot(fr.e[1], fr.e[1]), glm::dot(fr.e[2], fr.e[2])});
  // A relative test, so it means the same at any scale: height below 1e-7 of the longest edge.
  fr.ok = twice_area > 1e-7 * longest2 && std::isfinite(twice_area);
  if (!fr.ok) return fr;
  fr.area = 0.5 * twice_area;
  fr.t = glm::normalize(fr.e[0]);
  fr.b = glm::normalize(glm::cross(n, fr.t));
  return fr;
}

// Voronoi areas of a face's corners (Meyer et al. 2003, as trimesh2): the circumcentre split
// for acute triangles; for obtuse ones, half the area to the obtuse corner, a quarter to each
// other.
std::array<double, 3> corner_areas(const FaceFrame& fr) {
  const std::array<double, 3> l2 = {glm::dot(fr.e[0], fr.e[0]), glm::dot(fr.e[1], fr.e[1]), glm::dot(fr.e[2], fr.e[2])};
  const std::array<double, 3> bcw = {l2[0] * (l2[1] + l2[2] - l2[0]), l2[1] * (l2[2] + l2[0] - l2[1]),
                                     l2[2] * (l2[0] + l2[1] - l2[2])};
  const double a = fr.area;
  for (int j = 0; j < 3; ++j)
    if (bcw[std::size_t(j)] <= 0.0) {
      std::array<double, 3> out{};
      out[std::size_t(j)] = 0.5 * a;
      out[std::size_t((j + 1) % 3)] = 0.25 * a;
      out[std::size_t((j + 2) % 3)] = 0.25 * a;
      return out;
    }
  const double scale = 0.5 * a / (bcw[0] + bcw[1] + bcw[2]);
  return {scale * (bcw[1] + bcw[2]), scale * (bcw[2] + bcw[0]), scale * (bcw[0] + bcw[1])};
}

// Rotates the frame (u, v) about u x v onto the plane with normal n (trimesh2's rot_coord_sys):
// the smallest rotation, so a tensor carried across keeps its meaning.
void rotate_frame(dvec3& u, dvec3& v, const dvec3& n) {
  const dvec3 old_n = glm::cross(u, v);
  const double ndot = glm::dot(old_n, n);
  if (ndot <= -1.0 + 1e-12) {
    u = -u;
    v = -v;
    return;
  }
  const dvec3 perp_old = n - ndot * old_n;
  const dvec3 dperp = (old_n + n) / (1.0 + ndot);
  u -= dperp * glm::dot(u, perp_old);
  v -= dperp * glm::dot(v, perp_old);
}

// The coefficients of (new_u, new_v) in the old frame, after rotating the new frame onto the
// old plane.
struct FrameChange {
  double u1, v1, u2, v2;
};
FrameChange frame_change(const dvec3& old_u, const dvec3& old_v, dvec3 new_u, dvec3 new_v) {
  rotate_frame(new_u, new_v, glm::cross(old_u, old_v));
  return {glm::dot(new_u, old_u), glm::dot(new_u, old_v), glm::dot(new_v, old_u), glm::dot(new_v, old_v)};
}

// A second fundamental form {ku, kuv, kv} in another frame.
std::array<double, 3> change_form(const FrameChange& c, const std::array<double, 3>& k) {
  const auto [u1, v1, u2, v2] = c;
  return {k[0] * u1 * u1 + k[1] * 2.0 * u1 * v1 + k[2] * v1 * v1,
          k[0] * u1 * u2 + k[1] * (u1 * v2 + u2 * v1) + k[2] * v1 * v2,
          k[0] * u2 * u2 + k[1] * 2.0 * u2 * v2 + k[2] * v2 * v2};
}

// A symmetric cubic form {C111, C112, C122, C222} in another frame.
std::array<double, 4> change_cubic(const FrameChange& c, const std::array<double, 4>& d) {
  const auto [u1, v1, u2, v2] = c;
  return {d[0] * u1 * u1 * u1 + d[1] * 3.0 * u1 * u1 * v1 + d[2] * 3.0 * u1 * v1 * v1 + d[3] * v1 * v1 * v1,
          d[0] * u1 * u1 * u2 + d[1] * (u1 * u1 * v2 + 2.0 * u2 * u1 * v1) + d[2] * (u2 * v1 * v1 + 2.0 * u1 * v1 * v2) +
              d[3] * v1 * v1 * v2,
          d[0] * u1 * u2 * u2 + d[1] * (u2 * u2 * v1 + 2.0 * u1 * u2 * v2) + d[2] * (u1 * v2 * v2 + 2.0 * u2 * v2 * v1) +
              d[3] * v1 * v2 * v2,
          d[0] * u2 * u2 * u2 + d[1] * 3.0 * u2 * u2 * v2 + d[2] * 3.0 * u2 * v2 * v2 + d[3] * v2 * v2 * v2};
}

// What one face contributes to its vertices: its frame, corner areas and fitted tensor.
// No member initialisers: the per-face array is left uninitialised (the fits fill it in
// parallel; zeroing 56 MB first would be a serial pass at a million faces). Locals are `{}`.
struct FaceFit {
  glm::vec3 t, b;
  std::array<float, 3> areas;
  std::array<float, 4> tensor;  // 3 used for the second fundamental form, 4 for its derivative
  bool ok;
};

// Solves w x = m for the fits' normal equations, which are tridiagonal (Rusinkiewicz's 3x3
// and 4x4 systems couple only neighbouring unknowns) and symmetric positive definite, so
// elimination without pivoting is stable: a fifth of the instructions of Eigen's cofactor
// inverse, which it replaced (the fit of the derivative was the most expensive pass). Refused
// when the determinant (the product of the pivots) is tiny against the matrix's scale, as
// before: w is a sum of squared edge coordinates, so a sliver gives a nearly singular w.
template <int N>
bool solve_into(const Eigen::Matrix<double, N, N>& w, const Eigen::Matrix<double, N, 1>& m, std::array<float, 4>& out) {
  const double scale = w.diagonal().maxCoeff();
  if (!(scale > 0.0) || !std::isfinite(scale)) return false;
  double scale_n = 1e-12;  // 1e-12 scale^N
  for (int i = 0; i < N; ++i) scale_n *= scale;
  std::array<double, N> pivot{}, upper{}, y{};  // w = L U, U with unit diagonal above
  double determinant = 1.0;
  for (int i = 0; i < N; ++i) {
    const double below = i > 0 ? w(i, i - 1) : 0.0;
    pivot[std::size_t(i)] = w(i, i) - (i > 0 ? below * upper[std::size_t(i - 1)] : 0.0);
    determinant *= pivot[std::size_t(i)];
    if (!(pivot[std::size_t(i)] > 0.0)) return false;  // not positive definite: degenerate
    upper[std::size_t(i)] = i + 1 < N ? w(i, i + 1) / pivot[std::size_t(i)] : 0.0;
    y[std::size_t(i)] = (m[i] - (i > 0 ? below * y[std::size_t(i - 1)] : 0.0)) / pivot[std::size_t(i)];
  }
  if (!(determinant > scale_n)) return false;
  for (int i = N - 2; i >= 0; --i) y[std::size_t(i)] -= upper[std::size_t(i)] * y[std::size_t(i + 1)];
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(y[std::size_t(i)])) return false;
    out[std::size_t(i)] = float(y[std::size_t(i)]);
  }
  return true;
}

// Least-squares second fundamental form from the change of vertex normals along the edges.
FaceFit fit_second_form(const Mesh& mesh, const std::vector<glm::vec3>& normals, std::uint32_t f) {
  FaceFit fit{};
  const FaceFrame fr = face_frame(mesh, f);
  if (!fr.ok) return fit;
  Eigen::Matrix3d w = Eigen::Matrix3d::Zero();
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  const glm::uvec3& tri = mesh.triangles[f];
  for (int j = 0; j < 3; ++j) {
    const double u = glm::dot(fr.e[std::size_t(j)], fr.t), v = glm::dot(fr.e[std::size_t(j)], fr.b);
    w(0, 0) += u * u;
    w(0, 1) += u * v;
    w(2, 2) += v * v;
    const dvec3 dn = dvec3(normals[tri[(j + 2) % 3]]) - dvec3(normals[tri[(j + 1) % 3]]);
    const double dnu = glm::dot(dn, fr.t), dnv = glm::dot(dn, fr.b);
    m[0] += dnu * u;
    m[1] += dnu * v + dnv * u;
    m[2] += dnv * v;
  }
  w(1, 1) = w(0, 0) + w(2, 2);
  w(1, 2) = w(0, 1);
  w(1, 0) = w(0, 1);
  w(2, 1) = w(1, 2);
  if (!solve_into<3>(w, m, fit.tensor)) return fit;
  const std::array<double, 3> areas = corner_areas(fr);
  for (int j = 0; j < 3; ++j) fit.areas[std::size_t(j)] = float(areas[std::size_t(j)]);
  fit.t = glm::vec3(fr.t);
  fit.b = glm::vec3(fr.b);
  fit.ok = true;
  return fit;
}

// A face's edges e[j] = p[j-1] - p[j+1], without the frame (fit_derivative reuses the one of
// fit_second_form).
std::array<dvec3, 3> edge_vectors(const Mesh& mesh, std::uint32_t f) {
  const dvec3 p0 = mesh.corner(f, 0), p1 = mesh.corner(f, 1), p2 = mesh.corner(f, 2);
  return {p2 - p1, p0 - p2, p1 - p0};
}

// The frame change between a face and one of its vertices, kept per corner: computed once and
// used three times (two gathers and the derivative fit) instead of rotating frames each time.
// It holds frame_change(face frame, vertex frame): the vertex's axes in the face's frame.
struct CornerFrame {
  float u1, v1, u2, v2;  // uninitialised in its array, as FaceFit
  // For change_form/change_cubic of a face's tensor into the vertex's frame.
  FrameChange face_to_vertex() const { return {u1, v1, u2, v2}; }
  // Of a vertex's tensor into the face's frame: the face's axes in the vertex's frame, by the
  // inverse rotation, so the transpose.
  FrameChange vertex_to_face() const { return {u1, u2, v1, v2}; }
};

CornerFrame corner_frame(const FrameChange& c) {
  return {float(c.u1), float(c.v1), float(c.u2), float(c.v2)};
}

// The same after the vertex's frame turned in its tangent plane by the angle (cos, sin): the
// new axes are cos u + sin w and cos w - sin u.
CornerFrame turned(const CornerFrame& c, double cos_a, double sin_a) {
  return {float(cos_a * c.u1 + sin_a * c.u2), float(cos_a * c.v1 + sin_a * c.v2),
          float(cos_a * c.u2 - sin_a * c.u1), float(cos_a * c.v2 - sin_a * c.v1)};
}

// Least-squares derivative of curvature from the change of the vertices' tensors along the
// edges (the vertices' tensors expressed in the face's frame); `frames` are the face's three
// corners' (CornerFrame, in the vertices' principal frames).
FaceFit fit_derivative(const Mesh& mesh, const Curvature& c, const FaceFit& second, const CornerFrame* frames,
                       std::uint32_t f) {
  FaceFit fit = second;
  fit.ok = false;
  if (!second.ok) return fit;
  const std::array<dvec3, 3> e = edge_vectors(mesh, f);
  const dvec3 t(second.t), b(second.b);
  const glm::uvec3& tri = mesh.triangles[f];
  std::array<std::array<double, 3>, 3> fcurv;
  for (int j = 0; j < 3; ++j) {
    const std::uint32_t v = tri[j];
    fcurv[std::size_t(j)] = change_form(frames[j].vertex_to_face(), {double(c.k1[v]), 0.0, double(c.k2[v])});
  }
  Eigen::Matrix4d w = Eigen::Matrix4d::Zero();
  Eigen::Vector4d m = Eigen::Vector4d::Zero();
  for (int j = 0; j < 3; ++j) {
    const std::array<double, 3>& a = fcurv[std::size_t((j + 2) % 3)];
    const std::array<double, 3>& z = fcurv[std::size_t((j + 1) % 3)];
    const std::array<double, 3> d = {a[0] - z[0], a[1] - z[1], a[2] - z[2]};
    const double u = glm::dot(e[std::size_t(j)], t), v = glm::dot(e[std::size_t(j)], b);
    w(0, 0) += u * u;
    w(0, 1) += u * v;
    w(3, 3) += v * v;
    m[0] += u * d[0];
    m[1] += v * d[0] + 2.0 * u * d[1];
    m[2] += 2.0 * v * d[1] + u * d[2];
    m[3] += v * d[2];
  }
  w(1, 1) = 2.0 * w(0, 0) + w(3, 3);
  w(1, 2) = 2.0 * w(0, 1);
  w(2, 2) = w(0, 0) + 2.0 * w(3, 3);
  w(2, 3) = w(0, 1);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < i; ++j) w(i, j) = w(j, i);
  fit.ok = solve_into<4>(w, m, fit.tensor);
  return fit;
}

// Max's weights ("Weights for computing vertex normals from facet normals", 1999): each face's
// normal over the squared lengths of its two edges at the vertex, exact for a sphere.
dvec3 vertex_normal(const Mesh& mesh, const Topology& topology, const VertexCorners& vc, std::size_t v) {
  dvec3 sum(0.0), fallback(0.0);
  for (std::uint32_t i = vc.offsets[v]; i < vc.offsets[v + 1]; ++i) {
    const std::uint32_t f = vc.corners[i] / 3, k = vc.corners[i] % 3;
    const dvec3 p = mesh.corner(f, int(k));
    const dvec3 a = mesh.corner(f, int(k + 1) % 3) - p, b = mesh.corner(f, int(k + 2) % 3) - p;
    const double l2 = glm::dot(a, a) * glm::dot(b, b);
    if (l2 > 0.0) sum += glm::cross(a, b) / l2;
    if (fallback == dvec3(0.0)) fallback = topology.face_normals[f];
  }
  const double len = glm::length(sum);
  if (len > 0.0 && std::isfinite(len)) {
    const dvec3 n = sum / len;
    if (finite(n)) return n;
  }
  return fallback != dvec3(0.0) ? fallback : dvec3(0.0, 0.0, 1.0);
}

// Any unit vector perpendicular to n, preferring the direction of the first usable edge at v.
dvec3 tangent_seed(const Mesh& mesh, const VertexCorners& vc, std::size_t v, const dvec3& n) {
  for (std::uint32_t i = vc.offsets[v]; i < vc.offsets[v + 1]; ++i) {
    const std::uint32_t f = vc.corners[i] / 3, k = vc.corners[i] % 3;
    const dvec3 e = mesh.corner(f, int(k + 1) % 3) - mesh.corner(f, int(k));
    const dvec3 u = glm::cross(e, n);
    const double len = glm::length(u);
    if (len > 1e-9 * glm::length(e) && std::isfinite(len)) return glm::cross(n, u / len);
  }
  const dvec3 axis = std::abs(n.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
  return glm::normalize(glm::cross(axis, n));
}

// The eigen-decomposition of the symmetric form [[ku, kuv], [kuv, kv]]: k1,2 = mean +- radius
// along the axis turned by a = atan2(2 kuv, ku - kv) / 2, its cosine and sine found by the
// half-angle formulas instead (atan2, sin and cos were a fifth of the curvature's time at a
// million faces). cos a >= 0, as atan2's half angle in (-pi/2, pi/2] gives.
struct PrincipalFrame {
  double mean, radius, cos_a, sin_a;
};
PrincipalFrame diagonalise(double ku, double kuv, double kv) {
  const double half_diff = 0.5 * (ku - kv);
  const double radius = std::sqrt(half_diff * half_diff + kuv * kuv);
  PrincipalFrame out{0.5 * (ku + kv), radius, 1.0, 0.0};
  if (!(radius > 0.0) || !std::isfinite(radius)) return out;  // umbilic (or not finite): any frame
  const double cos_2a = std::clamp(half_diff / radius, -1.0, 1.0);
  out.cos_a = std::sqrt(0.5 * (1.0 + cos_2a));
  out.sin_a = std::copysign(std::sqrt(0.5 * (1.0 - cos_2a)), kuv);
  if (kuv == 0.0 && cos_2a < 0.0) out.sin_a = 1.0;  // atan2(+-0, negative) / 2 = +-pi/2: +pi/2
  return out;
}

double median_edge_length(const Mesh& mesh, const Topology& topology) {
  const std::size_t stride = std::max<std::size_t>(1, topology.edges.size() / 4096);
  std::vector<double> lengths;
  for (std::size_t e = 0; e < topology.edges.size(); e += stride) {
    const double l = glm::length(mesh.position(topology.edges[e].v1) - mesh.position(topology.edges[e].v0));
    if (l > 0.0 && std::isfinite(l)) lengths.push_back(l);
  }
  if (lengths.empty()) return 0.0;
  std::nth_element(lengths.begin(), lengths.begin() + std::ptrdiff_t(lengths.size() / 2), lengths.end());
  return lengths[lengths.size() / 2];
}

}  // namespace

Curvature compute_curvature(const Mesh& mesh, const Topology& topology) {
  LW_CHECK(topology.face_normals.size() == mesh.triangle_count());
  const std::size_t nv = mesh.vertex_count(), nf = mesh.triangle_count();
  Curvature c;
  c.normals.resize(nv);
  c.k1.assign(nv, 0.0f);
  c.k2.assign(nv, 0.0f);
  c.dir1.resize(nv);
  c.dir2.resize(nv);
  c.dcurv.assign(nv, {0.0f, 0.0f, 0.0f, 0.0f});
  c.feature_size = median_edge_length(mesh, topology);
  const VertexCorners vc = corners_by_vertex(mesh);

  for_each_index(nv, [&](std::size_t v) {
    const dvec3 n = vertex_normal(mesh, topology, vc, v);
    const dvec3 u = tangent_seed(mesh, vc, v, n);
    c.normals[v] = glm::vec3(n);
    c.dir1[v] = glm::vec3(u);
    c.dir2[v] = glm::vec3(glm::cross(n, u));
  });

  const auto fits = std::make_unique_for_overwrite<FaceFit[]>(nf);
  for_each_index(nf, [&](std::size_t f) { fits[f] = fit_second_form(mesh, c.normals, std::uint32_t(f)); });

  // Each vertex: its faces' forms in its own frame, area-weighted, then diagonalised. The
  // corner frames are kept, turned into the principal frame, for the two passes that follow.
  const auto frames = std::make_unique_for_overwrite<CornerFrame[]>(3 * nf);
  for_each_index(nv, [&](std::size_t v) {
    const dvec3 n(c.normals[v]), u(c.dir1[v]), w(c.dir2[v]);
    std::array<double, 3> sum{};
    double area = 0.0;
    for (std::uint32_t i = vc.offsets[v]; i < vc.offsets[v + 1]; ++i) {
      const std::uint32_t corner = vc.corners[i];
      const FaceFit& fit = fits[corner / 3];
      if (!fit.ok) continue;
      frames[corner] = corner_frame(frame_change(dvec3(fit.t), dvec3(fit.b), u, w));
      const double a = fit.areas[corner % 3];
      const std::array<double, 3> k =
          change_form(frames[corner].face_to_vertex(), {fit.tensor[0], fit.tensor[1], fit.tensor[2]});
      for (int j = 0; j < 3; ++j) sum[std::size_t(j)] += a * k[std::size_t(j)];
      area += a;
    }
    if (!(area > 0.0)) return;
    const double ku = sum[0] / area, kuv = sum[1] / area, kv = sum[2] / area;
    const PrincipalFrame principal = diagonalise(ku, kuv, kv);
    const double mean = principal.mean, radius = principal.radius;
    const double cos_a = principal.cos_a, sin_a = principal.sin_a;
    const dvec3 d1 = cos_a * u + sin_a * w;
    if (!std::isfinite(mean + radius) || !finite(d1)) return;
    c.k1[v] = float(mean + radius);
    c.k2[v] = float(mean - radius);
    c.dir1[v] = glm::vec3(d1);
    c.dir2[v] = glm::vec3(glm::cross(n, d1));
    for (std::uint32_t i = vc.offsets[v]; i < vc.offsets[v + 1]; ++i)
      frames[vc.corners[i]] = turned(frames[vc.corners[i]], cos_a, sin_a);
  });

  for_each_index(nf, [&](std::size_t f) {
    fits[f] = fit_derivative(mesh, c, fits[f], &frames[3 * f], std::uint32_t(f));
  });

  for_each_index(nv, [&](std::size_t v) {
    std::array<double, 4> sum{};
    double area = 0.0;
    for (std::uint32_t i = vc.offsets[v]; i < vc.offsets[v + 1]; ++i) {
      const std::uint32_t corner = vc.corners[i];
      const FaceFit& fit = fits[corner / 3];
      if (!fit.ok) continue;
      const double a = fit.areas[corner % 3];
      const std::array<double, 4> d =
          change_cubic(frames[corner].face_to_vertex(), {fit.tensor[0], fit.tensor[1], fit.tensor[2], fit.tensor[3]});
      for (int j = 0; j < 4; ++j) sum[std::size_t(j)] += a * d[std::size_t(j)];
      area += a;
    }
    if (!(area > 0.0)) return;
    std::array<float, 4> out{};
    for (int j = 0; j < 4; ++j) {
      const double x = sum[std::size_t(j)] / area;
      if (!std::isfinite(x)) return;
      out[std::size_t(j)] = float(x);
    }
    c.dcurv[v] = out;
  });
  return c;
}

float normal_curvature(const Curvature& c, std::uint32_t v, const glm::dvec3& w) {
  const double u = glm::dot(w, dvec3(c.dir1[v])), s = glm::dot(w, dvec3(c.dir2[v]));
  return float(double(c.k1[v]) * u * u + double(c.k2[v]) * s * s);
}

float curvature_derivative(const Curvature& c, std::uint32_t v, const glm::dvec3& w) {
  const double u = glm::dot(w, dvec3(c.dir1[v])), s = glm::dot(w, dvec3(c.dir2[v]));
  const std::array<float, 4>& d = c.dcurv[v];
  return float(d[0] * u * u * u + 3.0 * d[1] * u * u * s + 3.0 * d[2] * u * s * s + d[3] * s * s * s);
}

}  // namespace lw
