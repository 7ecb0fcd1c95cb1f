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

// The camera's projection and its rays with the per-camera terms (the inverted matrix, the
// tangent of the field of view) computed once: the one place that maps between world and
// image, used per point by the lines and per sample by the shading. The free functions below
// make one for a single call.
class Projector {
 public:
  explicit Projector(const Camera& camera);

  // Projects a world point. Points at or behind the eye (perspective) give depth <= 0 and
  // meaningless x, y: callers clip against near_plane first.
  ImagePoint project(const glm::dvec3& world) const {  // inline: the lines call it per point
    const glm::dvec3 pc = glm::dvec3(camera_from_world_ * glm::dvec4(world, 1.0));
    const double depth = -pc.z;
    double nx = pc.x * ndc_x_scale_, ny = pc.y * ndc_y_scale_;
    if (camera_.projection == Projection::perspective) nx /= depth, ny /= depth;
    return {(nx + 1.0) * 0.5 * camera_.width, (1.0 - ny) * 0.5 * camera_.height, depth};
  }

  // The world-space ray through continuous image point (x, y), starting at the eye
  // (perspective) or on the plane through the eye (orthographic), direction unit length.
  Ray ray(double x, double y) const;
  // The same ray with tmin and tmax at the near and far planes (which are distances along the
  // view axis, while the ray parameter runs along the ray).
  Ray clipped_ray(double x, double y) const;

  // Inverse of project: the world point at image (x, y) and the given depth.
  glm::dvec3 unproject(double x, double y, double depth) const;

  const Camera& camera() const { return camera_; }
  const glm::dvec3& eye() const { return eye_; }
  const glm::dvec3& forward() const { return forward_; }  // unit

 private:
  glm::dvec2 ndc_from_image(double x, double y) const;

  Camera camera_;
  glm::dmat4 camera_from_world_{1.0};
  glm::dmat3 world_from_camera_rotation_{1.0};
  glm::dvec3 eye_{0.0}, forward_{0.0, 0.0, -1.0};
  double half_width_ = 1, half_height_ = 1;  // of the image at unit depth (perspective) or in world units
  double ndc_x_scale_ = 1, ndc_y_scale_ = 1;  // ndc = camera xy * scale (/ depth for perspective)
};

ImagePoint project(const Camera& camera, const glm::dvec3& world);
Ray camera_ray(const Camera& camera, double x, double y);
Ray clipped_camera_ray(const Camera& camera, double x, double y);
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

// Unit direction from the orbit's centre towards the eye.
glm::dvec3 orbit_direction(const ViewAngles& view);
// Screen-up for an orbit view: world +Y, except looking straight down or up, where the far
// side (-Z at azimuth 0) is up for the top view, as in other modelling programs.
glm::dvec3 orbit_up(const ViewAngles& view);

// How a camera with the orientation of `oriented`, on the line through `pivot` along its view
// axis, fits the points with the margin (fraction of the image on each side), about that fixed
// axis rather than the points' own centre (so a turntable turns about one axis, and an exact
// eye keeps its target in the middle).
struct PivotFit {
  double distance = 0;      // perspective: eye distance from the pivot that fits every point
  double ortho_height = 0;  // orthographic: view height that fits every point
  double depth = 0;         // the farthest any point lies from the pivot towards the eye
};
PivotFit fit_about_pivot(std::span<const glm::vec3> points, const Camera& oriented, const glm::dvec3& pivot,
                         double margin);

// Places the camera on a sphere around the bounds so the whole mesh fits the image with the
// given margin (fraction of the smaller image side on each side), keeping intrinsics' lens.
// Sets near/far planes from the bounds. The bounds' centre stays on the view axis (views of one
// box from several sides turn about one point); the box's perspective projection is then not
// centred: frame_points centres a drawing.
Camera frame_bounds(const Bounds3& bounds, const ViewAngles& view, const Camera& intrinsics,
                    double margin = 0.05);

// Like frame_bounds, but fits the given points themselves (tighter: a sphere fills the frame
// instead of its bounding box), and centres their projection: equal margins left and right,
// top and bottom, the tighter side at the margin (perspective moves the eye across and along
// the view until it is, a few passes over the points). Used for meshes.
Camera frame_points(std::span<const glm::vec3> points, const ViewAngles& view, const Camera& intrinsics,
                    double margin = 0.05);
// The same; centre_projection false keeps the points' bounding-box centre on the view axis
// instead (the framing before issue 17, and frame_bounds').
Camera frame_points(std::span<const glm::vec3> points, const ViewAngles& view, const Camera& intrinsics,
                    double margin, bool centre_projection);

// Sets near/far to enclose the bounds as seen from the camera (for exact cameras).
void fit_clip_planes(Camera& camera, const Bounds3& bounds);

}  // namespace lw
