// consumer MESH OUT.svg: the mesh's visible lines as a layered SVG, seen orthographically from
// the direction (3, 2, 4) (y up), the view 1.25 bounding-box diagonals high, 400 x 400 pixels.
// Prints, per line type, the visible strokes and their length in pixels.
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "apps/pipeline.h"
#include "geometry/error.h"
#include "geometry/import.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "lines/line_types.h"
#include "lines/stylize.h"
#include "lines/svg.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s MESH OUT.svg\n", argv[0]);
    return 2;
  }
  try {
    const lw::Mesh mesh = lw::load_mesh(argv[1]);
    const lw::Topology topology = lw::build_topology(mesh);
    const lw::RayScene scene(mesh);

    const lw::Bounds3 bounds = lw::mesh_bounds(mesh);
    const double diagonal = glm::length(bounds.hi - bounds.lo);
    lw::CameraSettings view;
    view.projection = lw::Projection::orthographic;
    view.ortho_height = 1.25 * diagonal;
    view.target = bounds.center();
    view.eye = bounds.center() + glm::normalize(glm::dvec3(3.0, 2.0, 4.0)) * 2.0 * diagonal;
    const int size = 400;
    const lw::Camera camera = lw::make_camera(view, mesh, size, size);

    lw::LineSettings lines;  // contours, borders, creases and intersections, as the command draws
    lines.chain.join_distance_px = 0;  // exact chains: every visible edge whole (no tidying for drawing)
    const lw::LineDrawing drawing = lw::draw_lines(mesh, topology, scene, camera, lines);
    const std::vector<lw::Stroke> strokes = lw::stylize(drawing.chains);
    lw::SvgOptions svg;
    svg.width_px = size;
    svg.height_px = size;
    lw::write_svg(argv[2], strokes, svg);

    std::map<std::string, std::pair<int, double>> visible;  // type: strokes, length
    for (const lw::Stroke& stroke : strokes)
      if (stroke.line.visible()) {
        auto& [count, length] = visible[lw::line_type_name(stroke.line.type)];
        ++count;
        length += lw::polyline_length_2d(stroke.line);
      }
    for (const auto& [type, figures] : visible)
      std::printf("%s: %d visible strokes, %.2f px\n", type.c_str(), figures.first, figures.second);
    return 0;
  } catch (const lw::InputError& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
