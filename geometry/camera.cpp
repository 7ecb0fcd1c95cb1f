#include "geometry/camera.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "geometry/error.h"
#include "geometry/math.h"

namespace lw {

namespace {

double tan_half_fov_y(const Camera& c) { return std::tan(0.5 * radians(c.fov_y_degrees)); }

}  // namespace

glm::dmat4 camera_from_world(const Camera& camera) { return glm::inverse(camera.world_from_camera); }

glm::dvec3 camera_eye(const Camera& camera) { return glm::dvec3(camera.world_from_camera[3]); }

glm::dvec3 camera_forward(const Camera& camera) {
  return glm::normalize(-glm::dvec3(camera.world_from_camera[2]));
}

Projector::Projector(const Camera& camera)
    : camera_(camera),
      camera_from_world_(camera_from_world(camera)),
      world_from_camera_rotation_(camera.world_from_camera),
      eye_(camera_eye(camera)),
      forward_(camera_forward(camera)) {
  half_height_ = camera.projection == Projection::perspective ? tan_half_fov_y(camera) : 0.5 * camera.ortho_height;
  half_width_ = half_height_ * camera.aspect();
  ndc_x_scale_ = 1.0 / half_width_;
  ndc_y_scale_ = 1.0 / half_height_;
}

glm::dvec2 Projector::ndc_from_image(double x, double y) const {
  return {2.0 * x / camera_.width - 1.0, 1.0 - 2.0 * y / camera_.height};
}


Ray Projector::ray(double x, double y) const {
  const glm::dvec2 ndc = ndc_from_image(x, y);
  Ray ray;
  if (camera_.projection == Projection::perspective) {
    ray.origin = eye_;
    ray.direction = glm::normalize(world_from_camera_rotation_ * glm::dvec3(ndc.x * half_width_, ndc.y * half_height_, -1.0));
  } else {
    ray.origin = eye_ + world_from_camera_rotation_ * glm::dvec3(ndc.x * half_width_, ndc.y * half_height_, 0.0);
    ray.direction = forward_;
  }
  return ray;
}

Ray Projector::clipped_ray(double x, double y) const {
  Ray r = ray(x, y);
  const double along = std::max(glm::dot(r.direction, forward_), 1e-9);
  r.tmin = camera_.near_plane / along;
  r.tmax = camera_.far_plane / along;
  return r;
}

glm::dvec3 Projector::unproject(double x, double y, double depth) const {
  const glm::dvec2 ndc = ndc_from_image(x, y);
  const double scale = camera_.projection == Projection::perspective ? depth : 1.0;
  const glm::dvec3 pc{ndc.x * half_width_ * scale, ndc.y * half_height_ * scale, -depth};
  return glm::dvec3(camera_.world_from_camera * glm::dvec4(pc, 1.0));
}

ImagePoint project(const Camera& camera, const glm::dvec3& world) { return Projector(camera).project(world); }
Ray camera_ray(const Camera& camera, double x, double y) { return Projector(camera).ray(x, y); }
Ray clipped_camera_ray(const Camera& camera, double x, double y) { return Projector(camera).clipped_ray(x, y); }
glm::dvec3 unproject(const Camera& camera, double x, double y, double depth) {
  return Projector(camera).unproject(x, y, depth);
}

glm::dvec3 view_direction_to(const Camera& camera, const glm::dvec3& p) {
  if (camera.projection == Projection::orthographic) return camera_forward(camera);
  const glm::dvec3 d = p - camera_eye(camera);
  const double len = glm::length(d);
  return len > 0.0 ? d / len : camera_forward(camera);
}

glm::dmat4 clip_from_camera(const Camera& camera) {
  const double n = camera.near_plane, f = camera.far_plane;
  glm::dmat4 m(0.0);
  if (camera.projection == Projection::perspective) {
    const double t = tan_half_fov_y(camera);
    m[0][0] = 1.0 / (t * camera.aspect());
    m[1][1] = 1.0 / t;
    m[2][2] = -(f + n) / (f - n);
    m[2][3] = -1.0;
    m[3][2] = -2.0 * f * n / (f - n);
  } else {
    const double half_h = 0.5 * camera.ortho_height;
    m[0][0] = 1.0 / (half_h * camera.aspect());
    m[1][1] = 1.0 / half_h;
    m[2][2] = -2.0 / (f - n);
    m[3][2] = -(f + n) / (f - n);
    m[3][3] = 1.0;
  }
  return m;
}

Camera look_at(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up,
               const Camera& intrinsics) {
  Camera camera = intrinsics;
  // A degenerate camera is the user's mistake, and drawn anyway it reaches Embree as NaN rays.
  const auto finite = [](const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  if (!finite(eye) || !finite(target) || !finite(up)) throw InputError("camera: --eye, --target and --up must be finite");
  glm::dvec3 forward = target - eye;
  const double distance = glm::length(forward);
  if (!(distance > 1e-12 * std::max({1.0, glm::length(eye), glm::length(target)})))
    throw InputError("camera: --eye and --target are the same point");
  if (!(glm::length(up) > 0.0)) throw InputError("camera: --up is zero: give the camera's up direction, e.g. 0,1,0");
  forward /= distance;
  glm::dvec3 right = glm::cross(forward, glm::normalize(up));
  // Up (nearly) along the view cannot orient the image. Orbit views switch their up vector
  // within 0.001 degrees of the poles (up_for_view), far outside this.
  if (!(glm::length(right) > 1e-6))
    throw InputError("camera: --up is parallel to the view direction (from --eye to --target): choose an up "
                     "vector across the view");
  right = glm::normalize(right);
  const glm::dvec3 true_up = glm::cross(right, forward);
  camera.world_from_camera = glm::dmat4(glm::dvec4(right, 0.0), glm::dvec4(true_up, 0.0),
                                        glm::dvec4(-forward, 0.0), glm::dvec4(eye, 1.0));
  return camera;
}

ViewAngles named_view(const std::string& name) {
  if (name == "front") return {0, 0};
  if (name == "back") return {180, 0};
  if (name == "right") return {90, 0};
  if (name == "left") return {-90, 0};
  if (name == "top") return {0, 90};
  if (name == "bottom") return {0, -90};
  if (name == "iso") return {45, degrees(std::atan(1.0 / std::sqrt(2.0)))};
  throw InputError("--view " + name + ": unknown view (use front, back, left, right, top, bottom or iso)");
}

glm::dvec3 orbit_direction(const ViewAngles& view) {
  const double az = radians(view.azimuth_degrees), el = radians(view.elevation_degrees);
  return {std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el)};
}

glm::dvec3 orbit_up(const ViewAngles& view) {
  if (std::abs(view.elevation_degrees) < 89.999) return {0.0, 1.0, 0.0};
  const double az = radians(view.azimuth_degrees);
  const glm::dvec3 toward_front{std::sin(az), 0.0, std::cos(az)};
  return view.elevation_degrees > 0 ? -toward_front : toward_front;
}

PivotFit fit_about_pivot(std::span<const glm::vec3> points, const Camera& oriented, const glm::dvec3& pivot,
                         double margin) {
  const glm::dmat3 axes(oriented.world_from_camera);  // right, up, back (towards the eye)
  const double aspect = oriented.aspect();
  const double usable = std::max(1e-3, 1.0 - 2.0 * margin);
  const double ty = std::tan(0.5 * radians(oriented.fov_y_degrees)) * usable, tx = ty * aspect;
  PivotFit fit;
  double half_height = 0;
  fit.depth = -1e300;
  for (const glm::vec3& p : points) {
    const glm::dvec3 q = glm::dvec3(p) - pivot;
    const double x = glm::dot(q, axes[0]), y = glm::dot(q, axes[1]), z = glm::dot(q, axes[2]);
    fit.distance = std::max({fit.distance, z + std::abs(x) / tx, z + std::abs(y) / ty});
    half_height = std::max({half_height, std::abs(y), std::abs(x) / aspect});
    fit.depth = std::max(fit.depth, z);
  }
  fit.ortho_height = std::max(2.0 * half_height / usable, 1e-30);
  return fit;
}

namespace {

// Projected extents of the points seen from `eye` (camera-oriented coordinates: x right, y up,
// z towards the eye), in units of the tangent at unit depth, with the depth of the point that
// sets each extent.
struct ProjectedExtents {
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  double lo_depth[2] = {1, 1}, hi_depth[2] = {1, 1};
  double min_depth = 1e300;
};

ProjectedExtents projected_extents(std::span<const glm::vec3> points, const glm::dmat3& camera_from_world_rotation,
                                   const glm::dvec3& eye) {
  ProjectedExtents e;
  for (const glm::vec3& p : points) {
    const glm::dvec3 c = camera_from_world_rotation * glm::dvec3(p) - eye;
    const double depth = -c.z;
    e.min_depth = std::min(e.min_depth, depth);
    const double uv[2] = {c.x / depth, c.y / depth};
    for (int k = 0; k < 2; ++k) {
      if (uv[k] < e.lo[k]) e.lo[k] = uv[k], e.lo_depth[k] = depth;
      if (uv[k] > e.hi[k]) e.hi[k] = uv[k], e.hi_depth[k] = depth;
    }
  }
  return e;
}

// Perspective auto-framing made exact: the eye moves across and along the view (its
// orientation kept) until the projected drawing is centred and its tighter side sits at the
// margin. The fit about the bounding-box centre that gives the starting eye sets the tighter
// side at the margin but not the centre: a mesh whose near part lies to one side projects
// larger there (margins of 326 px left and 78 px right on the teapot, issue 17). Each pass is
// one Newton step per unknown: moving the eye sideways by d shifts a point at depth z by d / z,
// moving it back by d scales its projection by z / (z + d); the extreme points' depths are the
// derivatives. A few passes converge (each one pass over the points); a step that would bring a
// point behind the eye is damped. Returns the starting eye when the passes do not converge.
glm::dvec3 centred_eye(std::span<const glm::vec3> points, const glm::dmat3& camera_from_world_rotation,
                       const glm::dvec3& start, double tx, double ty) {
  glm::dvec3 eye = start;
  const double t[2] = {tx, ty};
  for (int pass = 0; pass < 40; ++pass) {
    const ProjectedExtents e = projected_extents(points, camera_from_world_rotation, eye);
    if (!(e.min_depth > 0)) return start;
    double scale = 0;
    int tight = 0;
    bool done = true;
    for (int k = 0; k < 2; ++k) {
      const double offset = 0.5 * (e.hi[k] + e.lo[k]);
      // Centre: shift by the offset at the mean depth of the two extreme points.
      eye[k] += offset * 0.5 * (e.hi_depth[k] + e.lo_depth[k]);
      const double s = 0.5 * (e.hi[k] - e.lo[k]) / t[k];
      if (s > scale) scale = s, tight = k;
      done = done && std::abs(offset) < 1e-6 * t[k];
    }
    // Distance: the tighter side's extreme points at the margin (aimed a hair inside it, so
    // rounding never puts a vertex past it).
    constexpr double kTarget = 1.0 - 1e-6;
    const double depth = 0.5 * (e.hi_depth[tight] + e.lo_depth[tight]);
    double step = depth * (scale - kTarget);
    step = std::max(step, -0.5 * e.min_depth);  // never past the nearest point
    eye.z += step;
    if (done && std::abs(scale - kTarget) < 1e-7) break;
  }
  const ProjectedExtents e = projected_extents(points, camera_from_world_rotation, eye);
  const bool fits = e.min_depth > 0 && e.hi[0] <= tx * 1.001 && -e.lo[0] <= tx * 1.001 && e.hi[1] <= ty * 1.001 &&
                    -e.lo[1] <= ty * 1.001;
  return fits && std::isfinite(eye.x + eye.y + eye.z) ? eye : start;
}

}  // namespace

Camera frame_points(std::span<const glm::vec3> points, const ViewAngles& view, const Camera& intrinsics,
                    double margin) {
  return frame_points(points, view, intrinsics, margin, true);
}

Camera frame_points(std::span<const glm::vec3> points, const ViewAngles& view, const Camera& intrinsics,
                    double margin, bool centre_projection) {
  if (points.empty()) throw InputError("camera: nothing to frame (the mesh has no vertices)");
  const glm::dvec3 toward_eye = orbit_direction(view);
  Camera oriented = look_at(toward_eye, glm::dvec3(0.0), orbit_up(view), intrinsics);
  const glm::dmat3 camera_from_world_rotation = glm::transpose(glm::dmat3(oriented.world_from_camera));

  // Extents in the camera's orientation (origin at the world origin).
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const glm::vec3& p : points) {
    const glm::dvec3 c = camera_from_world_rotation * glm::dvec3(p);
    lo = glm::min(lo, c);
    hi = glm::max(hi, c);
  }
  const glm::dvec3 mid = 0.5 * (lo + hi);
  const double usable = std::max(1e-3, 1.0 - 2.0 * margin);
  const double size = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-30});
  Camera camera = oriented;
  double distance;  // from the frame's centre plane (camera-space z = mid.z) to the eye
  if (camera.projection == Projection::orthographic) {
    camera.ortho_height = std::max(hi.y - lo.y, (hi.x - lo.x) / camera.aspect()) / usable;
    if (camera.ortho_height <= 0.0) camera.ortho_height = size;
    distance = 0.5 * (hi.z - lo.z) + size;
  } else {
    const double ty = std::tan(0.5 * radians(camera.fov_y_degrees)) * usable;
    const double tx = ty * camera.aspect();
    distance = 0.0;
    for (const glm::vec3& p : points) {
      const glm::dvec3 c = camera_from_world_rotation * glm::dvec3(p) - mid;
      distance = std::max({distance, c.z + std::abs(c.x) / tx, c.z + std::abs(c.y) / ty});
    }
    distance = std::max(distance, 1e-6 * size);
  }
  glm::dvec3 eye_oriented = mid + glm::dvec3(0.0, 0.0, distance);  // camera-oriented coordinates
  if (centre_projection && camera.projection == Projection::perspective) {
    const double ty = std::tan(0.5 * radians(camera.fov_y_degrees)) * usable;
    eye_oriented = centred_eye(points, camera_from_world_rotation, eye_oriented, ty * camera.aspect(), ty);
  }
  const glm::dvec3 eye = glm::dmat3(oriented.world_from_camera) * eye_oriented;
  camera.world_from_camera[3] = glm::dvec4(eye, 1.0);
  Bounds3 bounds;
  bounds.extend(glm::dmat3(oriented.world_from_camera) * lo);
  bounds.extend(glm::dmat3(oriented.world_from_camera) * hi);
  for (const glm::vec3& p : points) bounds.extend(glm::dvec3(p));
  fit_clip_planes(camera, bounds);
  return camera;
}

Camera frame_bounds(const Bounds3& bounds, const ViewAngles& view, const Camera& intrinsics, double margin) {
  std::array<glm::vec3, 8> corners;
  for (int i = 0; i < 8; ++i)
    corners[std::size_t(i)] = glm::vec3((i & 1) ? bounds.hi.x : bounds.lo.x, (i & 2) ? bounds.hi.y : bounds.lo.y,
                                        (i & 4) ? bounds.hi.z : bounds.lo.z);
  return frame_points(corners, view, intrinsics, margin, false);
}

void fit_clip_planes(Camera& camera, const Bounds3& bounds) {
  const glm::dmat4 cw = camera_from_world(camera);
  double dmin = 1e300, dmax = -1e300;
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 p((i & 1) ? bounds.hi.x : bounds.lo.x, (i & 2) ? bounds.hi.y : bounds.lo.y,
                       (i & 4) ? bounds.hi.z : bounds.lo.z);
    const double depth = -(cw * glm::dvec4(p, 1.0)).z;
    dmin = std::min(dmin, depth);
    dmax = std::max(dmax, depth);
  }
  const double extent = std::max(glm::length(bounds.extent()), 1e-30);
  camera.far_plane = std::max(dmax, 0.0) + 0.01 * extent;
  // Perspective needs near > 0; keep the depth range within what a 24-bit GL buffer resolves.
  const double floor_near = camera.projection == Projection::perspective ? camera.far_plane * 1e-4 : 0.0;
  camera.near_plane = std::max(dmin - 0.01 * extent, floor_near);
  if (camera.projection == Projection::orthographic) camera.near_plane = std::max(dmin - 0.01 * extent, 0.0);
}

}  // namespace lw
