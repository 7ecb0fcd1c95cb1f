#pragma once
// Camera: a plain value. Camera space is OpenGL's: +X right, +Y up, the camera looks down -Z.
// Image space: x to the right, y down, in pixels, (0,0) the top-left corner of the top-left
// pixel, so pixel (i,j) covers [i,i+1) x [j,j+1) and its centre is (i+0.5, j+0.5).
// depth: distance in front of the camera along its view axis (camera-space -z), world units.
#include <optional>
#include <span>
#include <string>

#include <glm/glm.hpp>

#include "geometry/mesh.h"

namespace lw {

enum class Projection { perspective, orthographic };

struct Camera {
  glm::dmat4 world_from_camera{1.0};
  Projection projection = Projection::perspective;
  double fov_y_degrees = 30.0;  // perspective: full vertical field of view
  double ortho_height = 2.0;    // orthographic: world units across the image height
  int width = 1024;
  int height = 768;
  double near_plane = 0.01;     // camera-space distances; points nearer are clipped
  double far_plane = 1000.0;

  double aspect() const { return double(width) / double(height); }
};

struct Ray {
  glm::dvec3 origin{0.0};
  glm::dvec3 direction{0.0, 0.0, -1.0};  // not necessarily unit length
  double tmin = 0.0;
  double tmax = 1e300;
};

struct ImagePoint {
  double x = 0, y = 0;  // pixels
  double depth = 0;     // world units in front of the camera
};

glm::dmat4 camera_from_world(const Camera& camera);
glm::dvec3 camera_eye(const Camera& camera);
glm::dvec3 camera_forward(const Camera& camera);  // unit, world space

// Projects a world point. Points at or behind the eye (perspective) give depth <= 0 and
// meaningless x, y: callers clip against near_plane first.
ImagePoint project(const Camera& camera, const glm::dvec3& world);

// The world-space ray through continuous image point (x, y), starting at the eye (perspective)
// or on the plane through the eye (orthographic), direction unit length.
Ray camera_ray(const Camera& camera, double x, double y);

// Inverse of project: the world point at image (x, y) and the given depth.
glm::dvec3 unproject(const Camera& camera, double x, double y, double depth);

// The direction from the eye towards p (perspective) or the view direction (orthographic), unit.
glm::dvec3 view_direction_to(const Camera& camera, const glm::dvec3& p);

// OpenGL clip_from_camera matrix for the same camera (for the GL path).
glm::dmat4 clip_from_camera(const Camera& camera);

Camera look_at(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up,
               const Camera& intrinsics);

// Named views and orbit angles. Azimuth turns about +Y from the front (+Z side, 0 deg)
// towards the right (+X side, 90 deg); elevation raises the eye (90 = top).
struct ViewAngles {
  double azimuth_degrees = 0;
  double elevation_degrees = 0;
};
// front, back, left, right, top, bottom, iso; throws InputError for other names.
ViewAngles named_view(const std::string& name);

// Places the camera on a sphere around the bounds so the whole mesh fits the image with the
// given margin (fraction of the smaller image side on each side), keeping intrinsics' lens.
// Sets near/far planes from the bounds.
Camera frame_bounds(const Bounds3& bounds, const ViewAngles& view, const Camera& intrinsics,
                    double margin = 0.05);

// Like frame_bounds, but fits the given points themselves (tighter: a sphere fills the frame
// instead of its bounding box). Used for meshes: linear in the number of points.
Camera frame_points(std::span<const glm::vec3> points, const ViewAngles& view, const Camera& intrinsics,
                    double margin = 0.05);

// Sets near/far to enclose the bounds as seen from the camera (for exact cameras).
void fit_clip_planes(Camera& camera, const Bounds3& bounds);

}  // namespace lw
