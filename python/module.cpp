// The Python module `linework._linework`: render(mesh, **options) -> Drawing.
//
// Options are turned into `linework render` arguments and parsed by the command's own parser
// (apps/render.cpp), so every option, default, range and error message is the command's. The
// work is the command's pipeline (apps/pipeline.h) with the drawing kept in memory; saving goes
// through the command's writers.
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "apps/pipeline.h"
#include "apps/scene.h"
#include "geometry/error.h"
#include "geometry/import.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "lines/line_types.h"
#include "shading/composite.h"
#include "shading/gbuffer.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace lw {
namespace {

// Options of the command that make no sense for a call: outputs are Drawing.save's (and with
// them standard output's --format), a mesh is a path or arrays (not standard input), and
// progress, timings and thread limits are the command's business.
bool is_command_only(const std::string& name) {
  static const char* const names[] = {"output", "quiet", "timings", "timings-json", "line-stats", "threads",
                                      "backend", "format", "input-format"};
  return std::find(std::begin(names), std::end(names), name) != std::end(names);
}

std::vector<RenderOptionInfo> python_options() {
  std::vector<RenderOptionInfo> options;
  for (const RenderOptionInfo& option : render_options())
    if (!is_command_only(option.name)) options.push_back(option);
  return options;
}

std::string text_of(const py::handle& value) { return py::str(value).cast<std::string>(); }

// A keyword's value as the command line would write it: flags by truth, sequences joined
// ("800x600" for size, "1,2,3" otherwise) or, for a repeatable option (line_set), given once
// per item, everything else as str() writes it.
std::vector<std::string> option_arguments(const RenderOptionInfo& option, const py::handle& value) {
  const std::string dashed = "--" + option.name;
  if (option.flag) {
    if (!py::isinstance<py::bool_>(value))
      throw py::type_error("render(): " + option.name + " is a flag: give True or False, not " + text_of(py::repr(value)));
    return value.cast<bool>() ? std::vector<std::string>{dashed} : std::vector<std::string>{};
  }
  if (py::isinstance<py::str>(value) || !py::isinstance<py::sequence>(value)) return {dashed, text_of(value)};
  // A repeatable option (line_set=[...]): the option once per item, as on the command line.
  if (option.multiple) {
    std::vector<std::string> out;
    for (const py::handle item : py::reinterpret_borrow<py::sequence>(value)) out.insert(out.end(), {dashed, text_of(item)});
    return out;
  }
  std::string joined;
  const char* separator = option.name == "size" ? "x" : ",";
  for (const py::handle item : py::reinterpret_borrow<py::sequence>(value))
    joined += (joined.empty() ? "" : separator) + text_of(item);
  return {dashed, joined};
}

std::vector<std::string> command_arguments(const py::kwargs& options) {
  const std::vector<RenderOptionInfo> known = python_options();
  std::vector<std::string> arguments, unknown;
  for (const auto& [key, value] : options) {
    std::string name = key.cast<std::string>();
    std::replace(name.begin(), name.end(), '_', '-');
    const auto option = std::find_if(known.begin(), known.end(), [&](const RenderOptionInfo& o) { return o.name == name; });
    if (option == known.end()) {
      unknown.push_back("'" + key.cast<std::string>() + "'");
      continue;
    }
    if (value.is_none()) continue;  // None: the default, as if not given
    const std::vector<std::string> given = option_arguments(*option, value);
    arguments.insert(arguments.end(), given.begin(), given.end());
  }
  if (!unknown.empty()) {
    std::string names;
    for (const std::string& name : unknown) names += (names.empty() ? "" : ", ") + name;
    throw py::type_error("render() got unexpected keyword argument" + std::string(unknown.size() > 1 ? "s " : " ") +
                         names + " (linework.render_options() lists the known ones)");
  }
  return arguments;
}

// A mesh from arrays: vertices #V by 3 (floats), faces #F by 3 (vertex indices), one object.
// Welded by position as a file's mesh is, then checked as one (indices, finite coordinates).
Mesh mesh_from_arrays(const py::handle& vertices_in, const py::handle& faces_in) {
  const auto vertices = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(vertices_in);
  const auto faces = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(faces_in);
  if (!vertices || vertices.ndim() != 2 || vertices.shape(1) != 3)
    throw InputError("vertices: expected an N x 3 array of numbers");
  if (!faces || faces.ndim() != 2 || faces.shape(1) != 3)
    throw InputError("faces: expected an M x 3 array of vertex indices");
  Mesh mesh;
  mesh.source = "vertices/faces arrays";
  const auto v = vertices.unchecked<2>();
  for (py::ssize_t i = 0; i < v.shape(0); ++i)
    mesh.positions.emplace_back(float(v(i, 0)), float(v(i, 1)), float(v(i, 2)));
  const auto f = faces.unchecked<2>();
  for (py::ssize_t i = 0; i < f.shape(0); ++i) {
    glm::uvec3 triangle;
    for (int k = 0; k < 3; ++k) {
      const std::int64_t index = f(i, k);
      if (index < 0 || index >= v.shape(0))
        throw InputError("faces[" + std::to_string(i) + "]: vertex index " + std::to_string(index) +
                         " is out of range (there are " + std::to_string(v.shape(0)) + " vertices)");
      triangle[k] = std::uint32_t(index);
    }
    mesh.triangles.push_back(triangle);
  }
  mesh.object_ids.assign(mesh.triangles.size(), 0);
  mesh.material_ids.assign(mesh.triangles.size(), 0);
  mesh.materials.push_back(Material{});
  mesh.object_names.push_back("mesh");
  validate_mesh(mesh);  // before welding: a NaN must be named, not merged away
  weld_by_position(mesh);
  return mesh;
}

bool is_path(const py::handle& mesh) {
  return py::isinstance<py::str>(mesh) || py::hasattr(mesh, "__fspath__");
}

// What render() made: the strokes, and the shading when a style was asked for.
struct Drawing {
  RenderSettings settings;  // outputs empty: save() names them
  Canvas canvas;
  Camera camera;  // for the files' metadata
  std::vector<Stroke> strokes;
  std::optional<Image> shading;
  std::vector<std::string> warnings;

  void save(const fs::path& path) const {
    RenderSettings one = settings;
    one.outputs = {path};
    check_outputs(one.outputs);
    RenderReport report;
    write_outputs(one, canvas, camera, shading ? *shading : Image(), shading.has_value(), strokes, report);
  }

  // Through the same writer as save(), so the text is what the file would hold.
  std::string to_svg() const {
    std::string folder_template = (fs::temp_directory_path() / "linework-svg-XXXXXX").string();
    if (!mkdtemp(folder_template.data())) throw InputError("to_svg: cannot make a temporary folder");
    const fs::path folder = folder_template;
    std::string text;
    try {
      save(folder / "drawing.svg");
      std::ifstream in(folder / "drawing.svg", std::ios::binary);
      std::ostringstream bytes;
      bytes << in.rdbuf();
      text = bytes.str();
    } catch (...) {
      fs::remove_all(folder);
      throw;
    }
    fs::remove_all(folder);
    return text;
  }

  // The shading with the strokes over it, as a PNG would show them (before the sRGB curve).
  py::object image() const {
    if (!shading) return py::none();
    Image composited = *shading;
    composite_strokes(composited, strokes, settings.output.line_blend);
    py::array_t<float> array({py::ssize_t(composited.height), py::ssize_t(composited.width), py::ssize_t(4)});
    std::copy_n(&composited.pixels[0][0], composited.pixels.size() * 4, array.mutable_data());
    return py::object(std::move(array));
  }
};

Drawing render_drawing(const py::object& mesh_in, const py::kwargs& options) {
  std::vector<std::string> arguments = command_arguments(options);
  const bool from_file = is_path(mesh_in);
  std::optional<Mesh> arrays;
  if (from_file) {
    arguments.insert(arguments.begin(), py::module_::import("os").attr("fspath")(mesh_in).cast<std::string>());
  } else {
    if (!py::isinstance<py::sequence>(mesh_in) || py::len(mesh_in) != 2)
      throw py::type_error("render(): mesh must be a file path or a (vertices, faces) pair of arrays, not " +
                           text_of(py::repr(mesh_in)));
    const auto pair = py::reinterpret_borrow<py::sequence>(mesh_in);
    arrays = mesh_from_arrays(pair[0], pair[1]);
  }
  Drawing drawing;
  drawing.settings = parse_render_options(arguments);
  drawing.settings.outputs.clear();
  RenderSettings& settings = drawing.settings;
  drawing.canvas = make_canvas(settings);
  check_image_size(drawing.canvas, settings);

  // The work holds no Python object: other Python threads run meanwhile.
  py::gil_scoped_release release;
  ShadeOptions shade = settings.shade;  // plus the file's per-object looks
  const Mesh mesh = from_file ? load_meshes(settings, shade.objects) : std::move(*arrays);
  if (!from_file && mesh.triangle_count() > settings.import.max_triangles)
    throw InputError("the arrays have " + std::to_string(mesh.triangle_count()) + " triangles, over max_triangles " +
                     std::to_string(settings.import.max_triangles));
  const Topology topology = build_topology(mesh);
  const RayScene scene(mesh);
  const Camera camera = make_camera(settings.camera, mesh, drawing.canvas.width, drawing.canvas.height);
  drawing.camera = camera;
  RenderReport report;
  if (settings.lines.enabled)
    drawing.strokes = draw_strokes(mesh, topology, scene, camera, settings.lines, drawing.canvas, {}, nullptr, report);
  if (settings.shading)
    drawing.shading =
        shade_image_with_stats(mesh, scene, camera, shade, shading_normals(mesh, topology, shade.crease_degrees)).image;
  drawing.warnings = report.warnings;
  return drawing;
}

py::array_t<double> stroke_points(const Stroke& stroke) {
  const std::vector<glm::dvec3>& points = stroke.line.points;
  py::array_t<double> array({py::ssize_t(points.size()), py::ssize_t(2)});
  auto out = array.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    out(py::ssize_t(i), 0) = points[i].x;
    out(py::ssize_t(i), 1) = points[i].y;
  }
  return array;
}

py::array_t<double> stroke_depths(const Stroke& stroke) {
  const std::vector<glm::dvec3>& points = stroke.line.points;
  py::array_t<double> array(py::ssize_t(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) array.mutable_at(py::ssize_t(i)) = points[i].z;
  return array;
}

}  // namespace
}  // namespace lw

PYBIND11_MODULE(_linework, m) {
  using namespace lw;
  m.doc() = "Linework: exact line drawings of triangle meshes (see help(linework))";
  m.attr("__version__") = LINEWORK_VERSION;
  // InputError is the user's mistake (a bad file or value): ValueError, with the same message.
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Stroke>(m, "Stroke", "One drawn line: a chain of one line type and one visibility.")
      .def_property_readonly("type", [](const Stroke& s) { return std::string(line_type_name(s.line.type)); },
                             "Line type: contour, border, ridge, valley, material, object, intersection, ...")
      .def_property_readonly("visible", [](const Stroke& s) { return s.line.visible(); })
      .def_property_readonly("qi", [](const Stroke& s) { return s.line.qi; },
                             "Quantitative invisibility: how many surfaces hide it (0 = visible)")
      .def_property_readonly("closed", [](const Stroke& s) { return s.line.closed; },
                             "The last point joins the first (which is not repeated)")
      .def_property_readonly("points", &stroke_points, "N x 2 float64: x, y in image pixels, (0, 0) the top-left corner")
      .def_property_readonly("depths", &stroke_depths, "N float64: each point's distance along the view direction")
      .def_property_readonly("width", [](const Stroke& s) { return s.style.width_px; }, "Pen width in pixels")
      .def_property_readonly("color",
                             [](const Stroke& s) {
                               return py::make_tuple(s.style.color.r, s.style.color.g, s.style.color.b, s.style.color.a);
                             },
                             "Linear RGBA")
      .def("__repr__", [](const Stroke& s) {
        return "<linework.Stroke " + std::string(line_type_name(s.line.type)) + (s.line.visible() ? " visible" : " hidden") +
               ", " + std::to_string(s.line.points.size()) + " points>";
      });

  py::class_<Drawing>(m, "Drawing", "What render() made: strokes, and the shading when a style was asked for.")
      .def_readonly("strokes", &Drawing::strokes)
      .def_property_readonly("image", &Drawing::image,
                             "H x W x 4 float32, linear RGB with premultiplied alpha, the strokes over the shading; "
                             "None with style='none'")
      .def_property_readonly("width", [](const Drawing& d) { return d.canvas.width; })
      .def_property_readonly("height", [](const Drawing& d) { return d.canvas.height; })
      .def_readonly("warnings", &Drawing::warnings)
      .def("to_svg", &Drawing::to_svg, "The layered SVG document that save('x.svg') writes")
      .def(
          "save", [](const Drawing& d, const py::object& path) {
            d.save(py::module_::import("os").attr("fspath")(path).cast<std::string>());
          },
          py::arg("path"), "Writes PNG, TIFF, EXR, JPEG, SVG or PDF, chosen by the extension, as the command does")
      .def("__repr__", [](const Drawing& d) {
        return "<linework.Drawing " + std::to_string(d.canvas.width) + "x" + std::to_string(d.canvas.height) + ", " +
               std::to_string(d.strokes.size()) + " strokes" + (d.shading ? ", shaded" : "") + ">";
      });

  m.def("render", &render_drawing, py::arg("mesh"),
        "render(mesh, **options) -> Drawing\n\nmesh: a file path, or (vertices, faces) arrays (N x 3 floats, "
        "M x 3 indices).\noptions: those of `linework render`, underscores for dashes (size=(w, h), eye, target, "
        "up, fov, azimuth, elevation, lines, style, hidden, ...).");
  m.def(
      "render_options",
      [] {
        std::vector<std::string> names;
        for (const RenderOptionInfo& option : python_options()) {
          std::string name = option.name;
          std::replace(name.begin(), name.end(), '-', '_');
          names.push_back(name);
        }
        return names;
      },
      "The keyword options render() takes");
}
