#include "geometry/camera.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "geometry/error.h"

namespace lw {

namespace {

constexpr double kPi = 3.14159265358979323846;
double radians(double degrees) { return degrees * kPi / 180.0; }

double tan_half_fov_y(const Camera& c) { return std::tan(0.5 * radians(c.fov_y_degrees)); }

// Image point -> normalized device coordinates in [-1, 1], y up.
glm::dvec2 ndc_from_image(const Camera& c, double x, double y) {
  return {2.0 * x / c.width - 1.0, 1.0 - 2.0 * y / c.height};
}

glm::dvec3 direction_for_view(const ViewAngles& view) {
  const double az = radians(view.azimuth_degrees), el = radians(view.elevation_degrees);
  return {std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el)};
}

// Screen-up for an orbit view: world +Y, except looking straight down or up, where the
// far side (-Z at azimuth 0) is up for the top view, as in other modelling programs.
glm::dvec3 up_for_view(const ViewAngles& view) {
  if (std::abs(view.elevation_degrees) < 89.999) return {0.0, 1.0, 0.0};
  const double az = radians(view.azimuth_degrees);
  const glm::dvec3 toward_front{std::sin(az), 0.0, std::cos(az)};
  return view.elevation_degrees > 0 ? -toward_front : toward_front;
}

}  // namespace

glm::dmat4 camera_from_world(const Camera& camera) { return glm::inverse(camera.world_from_camera); }

glm::dvec3 camera_eye(const Camera& camera) { return glm::dvec3(camera.world_from_camera[3]); }

glm::dvec3 camera_forward(const Camera& camera) {
  return glm::normalize(-glm::dvec3(camera.world_from_camera[2]));
}

ImagePoint project(const Camera& camera, const glm::dvec3& world) {
  const glm::dvec3 pc = glm::dvec3(camera_from_world(camera) * glm::dvec4(world, 1.0));
  const double depth = -pc.z;
  glm::dvec2 ndc;
  if (camera.projection == Projection::perspective) {
    const double t = tan_half_fov_y(camera);
    ndc = {pc.x / (depth * t * camera.aspect()), pc.y / (depth * t)};
  } else {
    const double half_h = 0.5 * camera.ortho_height;
    ndc = {pc.x / (half_h * camera.aspect()), pc.y / half_h};
  }
  return {(ndc.x + 1.0) * 0.5 * camera.width, (1.0 - ndc.y) * 0.5 * camera.height, depth};
}

glm::dvec3 unproject(const Camera& camera, double x, double y, double depth) {
  const glm::dvec2 ndc = ndc_from_image(camera, x, y);
  glm::dvec3 pc;
  if (camera.projection == Projection::perspective) {
    const double t = tan_half_fov_y(camera);
    pc = {ndc.x * t * camera.aspect() * depth, ndc.y * t * depth, -depth};
  } else {
    const double half_h = 0.5 * camera.ortho_height;
    pc = {ndc.x * half_h * camera.aspect(), ndc.y * half_h, -depth};
  }
  return glm::dvec3(camera.world_from_camera * glm::dvec4(pc, 1.0));
}

Ray camera_ray(const Camera& camera, double x, double y) {
  const glm::dvec2 ndc = ndc_from_image(camera, x, y);
  const glm::dmat3 rotation(camera.world_from_camera);
  Ray ray;
  if (camera.projection == Projection::perspective) {
    const double t = tan_half_fov_y(camera);
    ray.origin = camera_eye(camera);
    ray.direction = glm::normalize(rotation * glm::dvec3(ndc.x * t * camera.aspect(), ndc.y * t, -1.0));
  } else {
    const double half_h = 0.5 * camera.ortho_height;
    ray.origin = glm::dvec3(camera.world_from_camera *
                            glm::dvec4(ndc.x * half_h * camera.aspect(), ndc.y * half_h, 0.0, 1.0));
    ray.direction = camera_forward(camera);
  }
  return ray;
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
  if (name == "iso") return {45, std::atan(1.0 / std::sqrt(2.0)) * 180.0 / kPi};
  throw InputError("--view " + name + ": unknown view (use front, back, left, right, top, bottom or iso)");
}

Camera frame_points(std::span<const glm::vec3> points, const ViewAngles& view, const Camera& intrinsics,
                    double margin) {
  if (points.empty()) throw InputError("camera: nothing to frame (the mesh has no vertices)");
  const glm::dvec3 toward_eye = direction_for_view(view);
  Camera oriented = look_at(toward_eye, glm::dvec3(0.0), up_for_view(view), intrinsics);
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
  const glm::dvec3 centre_world = glm::dmat3(oriented.world_from_camera) * mid;
  const glm::dvec3 eye = centre_world + toward_eye * distance;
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
  return frame_points(corners, view, intrinsics, margin);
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
