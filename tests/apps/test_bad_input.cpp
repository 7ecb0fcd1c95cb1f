// A corpus of bad and messy inputs run through `linework render FILE -o out.png`, each its own
// test. Every case ends in one of two ways: a clear refusal (exit 2, a message naming the
// file) or a correct drawing (compared with the drawing of a clean equivalent where there is
// one). Never a crash (a signal), never a hang (each run has a time limit), and never an
// output or temporary file left behind by a refusal.
#include <gtest/gtest.h>


#include <functional>

#include "test_bad_input_run.h"
#include "test_support.h"
#include "../geometry/test_robust_inputs.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::leftover_temporaries;
using lw::testing::run_linework_limited;
using lw::testing::RunLimits;
using lw::testing::RunResult;
using lw::testing::scratch_dir;
using lw::testing::write_file;

enum class Outcome {
  refused,          // exit 2, message names the file and contains `needle`
  drawn,            // exit 0, an image with something drawn on it
  drawn_like,       // exit 0, the same image as the drawing of `reference`
  blank,            // exit 0, an all-white image (nothing there to draw)
  drawn_or_refused  // either, as long as it is clean (no surface has area: both are right)
};

struct Case {
  std::string name;
  std::function<fs::path(const fs::path& dir)> make;  // writes the input, returns what to render
  Outcome outcome = Outcome::refused;
  std::string needle;                                   // refused: part of the message
  std::function<Mesh()> reference;                      // drawn_like: the clean equivalent
  std::vector<std::string> extra_args;
  std::string output_name = "drawing.png";              // relative to the scratch folder
  std::string named;                                    // refused: the file named (default: the mesh)
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.name; }

// Writes `text` as dir/name and returns the path.
std::function<fs::path(const fs::path&)> file(std::string name, std::function<std::string()> text) {
  return [name, text](const fs::path& dir) {
    const fs::path path = dir / fs::u8path(name);
    write_file(path, text());
    return path;
  };
}

std::function<fs::path(const fs::path&)> text_file(std::string name, std::string text) {
  return file(std::move(name), [text] { return text; });
}

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

std::vector<std::string> render_args(const fs::path& mesh, const fs::path& out, const std::vector<std::string>& extra) {
  std::vector<std::string> args{"render", mesh.string(), "-o", out.string(), "--size", "120x90", "--samples", "1", "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

using lw::testing::Rgba8;

// Pixels whose colour is not the white paper.
std::size_t inked_pixels(const Rgba8& px) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < px.data.size(); i += 4)
    if (px.data[i] < 240 || px.data[i + 1] < 240 || px.data[i + 2] < 240) ++n;
  return n;
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, RefusedClearlyOrDrawnCorrectly) {
  const Case& c = GetParam();
  const fs::path dir = scratch_dir();
  const fs::path mesh = c.make(dir);
  const fs::path out = dir / fs::u8path(c.output_name);
  const RunResult run = run_linework_limited(render_args(mesh, out, c.extra_args));
  ASSERT_FALSE(run.crashed()) << run.describe();
  ASSERT_FALSE(run.timed_out) << run.describe();
  EXPECT_TRUE(leftover_temporaries(dir).empty()) << leftover_temporaries(dir).front();

  const bool refused = run.exit_code == 2;
  if (c.outcome == Outcome::refused || (c.outcome == Outcome::drawn_or_refused && refused)) {
    EXPECT_EQ(run.exit_code, 2) << run.describe();
    // The message names the file at fault: the mesh, or the output for output problems.
    const std::string named = c.named.empty() ? mesh.filename().string() : c.named;
    EXPECT_NE(run.output.find(named), std::string::npos) << "message does not name " << named << ": " << run.output;
    EXPECT_NE(run.output.find(c.needle), std::string::npos) << "expected '" << c.needle << "' in: " << run.output;
    EXPECT_LE(run.output.size(), 400u) << "a message, not a wall of text: " << run.output;
    EXPECT_FALSE(fs::is_regular_file(out)) << "a refused run left " << out;
    return;
  }

  ASSERT_EQ(run.exit_code, 0) << run.describe();
  ASSERT_TRUE(fs::exists(out));
  const Rgba8 drawing = lw::testing::read_rgba8(out);
  ASSERT_EQ(drawing.width, 120);
  ASSERT_EQ(drawing.height, 90);
  switch (c.outcome) {
    case Outcome::drawn:
    case Outcome::drawn_or_refused:
      EXPECT_GT(inked_pixels(drawing), 20u) << "nothing drawn in " << out;
      break;
    case Outcome::blank:
      EXPECT_EQ(inked_pixels(drawing), 0u) << "expected a blank image: " << out;
      break;
    case Outcome::drawn_like: {
      const fs::path reference_mesh = dir / "reference.obj";
      write_file(reference_mesh, robust::obj_text(c.reference()));
      const fs::path reference = dir / "reference.png";
      const RunResult ref = run_linework_limited(render_args(reference_mesh, reference, c.extra_args));
      ASSERT_EQ(ref.exit_code, 0) << ref.describe();
      EXPECT_GT(inked_pixels(lw::testing::read_rgba8(reference)), 20u);
      EXPECT_EQ(lw::testing::compare_png_files(out, reference), "");
      break;
    }
    case Outcome::refused:
      break;
  }
}

std::vector<Case> bad_inputs() {
  using namespace robust;
  std::vector<Case> cases;
  auto refused = [&](std::string name, std::function<fs::path(const fs::path&)> make, std::string needle) {
    Case c;
    c.name = std::move(name);
    c.make = std::move(make);
    c.needle = std::move(needle);
    cases.push_back(c);
  };
  auto drawn = [&](std::string name, std::function<fs::path(const fs::path&)> make, Outcome outcome,
                   std::function<Mesh()> reference = {}, std::vector<std::string> extra = {}) {
    Case c;
    c.name = std::move(name);
    c.make = std::move(make);
    c.outcome = outcome;
    c.reference = std::move(reference);
    c.extra_args = std::move(extra);
    cases.push_back(c);
  };

  // Empty and cut files.
  for (const char* ext : {"obj", "ply", "stl", "off"})
    refused(std::string("empty_") + ext, text_file(std::string("empty.") + ext, ""), "empty file");
  refused("truncated_binary_ply", file("cut.ply", [] {
            const std::string ply = ply_binary(make_uv_sphere({0, 0, 0}, 1, 8, 12));
            return ply.substr(0, ply.size() * 3 / 4);
          }), "truncated");
  refused("truncated_binary_stl", file("cut.stl", [] {
            const std::string stl = stl_binary(unit_box());
            return stl.substr(0, stl.size() - 70);
          }), "truncated");

  // Indices.
  refused("obj_index_out_of_range", text_file("range.obj", kTriangle + "f 1 2 4\n"), "out of range");
  refused("obj_negative_index_out_of_range", text_file("negative.obj", kTriangle + "f -1 -2 -4\n"),
          "relative vertex index");
  refused("obj_index_zero", text_file("zero.obj", kTriangle + "f 0 1 2\n"), "index 0");
  refused("obj_index_beyond_int32", text_file("huge_index.obj", kTriangle + "f 1 2 99999999999\n"), "out of range");
  refused("off_index_out_of_range", text_file("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"), "vertex 3");

  // Non-finite coordinates, in text and in binary.
  refused("obj_nan", text_file("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"), "non-finite");
  refused("obj_inf", text_file("inf.obj", "v 0 0 0\nv 1 -inf 0\nv 0 1 0\nf 1 2 3\n"), "non-finite");
  refused("obj_beyond_float", text_file("overflow.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n"), "non-finite");
  refused("off_nan", text_file("nan.off", "OFF\n3 1 0\n0 0 0\n1 NaN 0\n0 1 0\n3 0 1 2\n"), "non-finite");
  refused("ply_binary_nan", file("nan.ply", [] {
            Mesh m = one_triangle();
            m.positions[1].y = std::nanf("");
            return ply_binary(m);
          }), "non-finite");
  refused("stl_binary_inf", file("inf.stl", [] {
            Mesh m = one_triangle();
            m.positions[2].z = INFINITY;
            return stl_binary(m);
          }), "non-finite");

  // Binary garbage under every extension (fixed seeds), and text of the wrong kind.
  std::uint32_t seed = 11;
  for (const char* ext : {"obj", "ply", "stl", "off", "glb", "gltf"})
    refused(std::string("garbage_") + ext, text_file(std::string("garbage.") + ext, random_bytes(4096, seed++)), "");
  refused("obj_utf16", text_file("utf16.obj", std::string("\xfe\xff\0v\0 \0" "1\0 \0" "2\0 \0" "3\0\n", 16)), "binary");
  refused("ply_point_cloud", file("points.ply", [] {
            std::string ply = ply_binary_header(3, 0);
            for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put_le<float>(ply, v);
            return ply;
          }), "no faces");
  refused("obj_only_points_and_lines", text_file("lines.obj", kTriangle + "l 1 2 3\np 1\nf 1 2\n"), "no triangles");

  // Files that are not there, and outputs that cannot be written.
  refused("missing_mesh_non_ascii", [](const fs::path& dir) { return dir / fs::u8path("dossier é/absent ü.obj"); },
          "absent ü.obj");
  refused("folder_named_like_a_mesh", [](const fs::path& dir) {
    fs::create_directories(dir / "folder.obj");
    return dir / "folder.obj";
  }, "folder.obj");
  {
    Case c;
    c.name = "missing_output_folder";
    c.make = text_file("ok.obj", kTriangle + "f 1 2 3\n");
    c.output_name = "no such folder/out.png";
    c.named = "no such folder/out.png";
    c.needle = "does not exist";
    cases.push_back(c);
  }
  {
    Case c;
    c.name = "output_is_a_folder";
    c.make = [](const fs::path& dir) {
      fs::create_directories(dir / "taken.png");
      write_file(dir / "ok.obj", kTriangle + "f 1 2 3\n");
      return dir / "ok.obj";
    };
    c.outcome = Outcome::refused;
    c.output_name = "taken.png";
    c.named = "taken.png";
    c.needle = "it is a folder";
    cases.push_back(c);
  }

  // Extreme scales: the same drawing as at unit scale.
  drawn("scale_1e30", text_file("big.obj", obj_text(scaled(unit_box(), 1e30))), Outcome::drawn_like, unit_box);
  drawn("scale_1e-30", text_file("tiny.obj", obj_text(scaled(unit_box(), 1e-30))), Outcome::drawn_like, unit_box);
  drawn("scale_1e30_ply", text_file("big.ply", ply_binary(scaled(unit_box(), 1e30))), Outcome::drawn_like, unit_box);

  // Degenerate and minimal meshes.
  drawn("only_degenerate_triangles", text_file("degenerate.obj", obj_text(degenerate_only())), Outcome::drawn_or_refused);
  // Zero-area triangles cover no pixel: shading alone draws nothing.
  drawn("only_degenerate_triangles_shading", text_file("degenerate.obj", obj_text(degenerate_only())), Outcome::blank,
        {}, {"--lines", "none"});
  drawn("all_corners_at_one_point", text_file("point.obj", "v 1 2 3\nf 1 1 1\nf 1 1 1\n"), Outcome::blank);
  drawn("one_triangle", text_file("one.obj", obj_text(one_triangle())), Outcome::drawn);
  drawn("one_triangle_stl", text_file("one.stl", stl_binary(one_triangle())), Outcome::drawn_like, one_triangle);
  drawn("all_coplanar", text_file("plane.off", off_text(make_plane(0, 0, 0, 2, 16))), Outcome::drawn_like,
        [] { return make_plane(0, 0, 0, 2, 16); });
  drawn("coplanar_overlapping_squares", file("overlap.obj", [] {
          Mesh a = make_plane(0, 0, 0, 2, 3), b = make_plane(0.5, 0.5, 0, 2, 5);
          return obj_text(a) + "o second\n" + [&] {
            std::string s;
            for (const glm::vec3& p : b.positions)
              s += "v " + number(p.x) + " " + number(p.y) + " " + number(p.z) + "\n";
            for (const glm::uvec3& t : b.triangles) {
              const auto n = a.positions.size() + 1;
              s += "f " + std::to_string(t.x + n) + " " + std::to_string(t.y + n) + " " + std::to_string(t.z + n) + "\n";
            }
            return s;
          }();
        }), Outcome::drawn);

  // Millions of duplicate vertices: 2M copies of 3 points.
  drawn("duplicate_vertices_unused", text_file("dupes.obj", duplicate_vertices_obj(666'667)), Outcome::drawn_like,
        one_triangle);
  drawn("duplicate_triangles_stacked", text_file("stacked.obj", duplicate_triangles_obj(666'667)), Outcome::drawn);

  // Orientation: mesh contours must not depend on the winding (smooth ones do: computed
  // normals do not join faces across an edge whose windings disagree). (Creases are found too, but which
  // are ridges and which valleys depends on which side is out, which the file no longer says.)
  drawn("inconsistent_orientation", text_file("flipped.obj", obj_text(with_flipped_faces(make_torus(1, 0.4, 24, 12)))),
        Outcome::drawn_like, [] { return make_torus(1, 0.4, 24, 12); },
        {"--style", "none", "--lines", "contour", "--contours", "mesh"});
  drawn("inconsistent_orientation_hidden", text_file("flipped.obj", obj_text(with_flipped_faces(make_torus(1, 0.4, 24, 12)))),
        Outcome::drawn_like, [] { return make_torus(1, 0.4, 24, 12); },
        {"--style", "none", "--lines", "contour", "--hidden", "--contours", "mesh"});
  drawn("inverted_orientation", file("inverted.obj", [] {
          Mesh m = make_uv_sphere({0, 0, 0}, 1, 10, 16);
          for (glm::uvec3& t : m.triangles) std::swap(t.y, t.z);
          return obj_text(m);
        }), Outcome::drawn_like, [] { return make_uv_sphere({0, 0, 0}, 1, 10, 16); }, {"--style", "none"});

  // Non-manifold input: every triangle is still drawn.
  drawn("nonmanifold_edge_fan", text_file("book.obj", obj_text(nonmanifold_book(7))), Outcome::drawn);
  drawn("nonmanifold_vertex", text_file("hourglass.obj", obj_text(hourglass(12))), Outcome::drawn);
  drawn("nonmanifold_all_line_types", text_file("book.obj", obj_text(nonmanifold_book(5))), Outcome::drawn, {},
        {"--lines", "all", "--hidden"});

  // A 100000-corner concave polygon (a star): triangulated without quadratic work (a
  // constrained Delaunay triangulation above 64 corners; a fan would flip half its slivers).
  drawn("obj_huge_concave_polygon", file("star.obj", [] {
          std::string s;
          const int n = 100'000;
          for (int k = 0; k < n; ++k) {
            const double a = 2.0 * 3.14159265358979 * k / n, r = k % 2 ? 0.5 : 1.0;
            s += "v " + number(r * std::cos(a)) + " " + number(r * std::sin(a)) + " 0\n";
          }
          s += "f";
          for (int k = 1; k <= n; ++k) s.append(" ").append(std::to_string(k));
          return s + "\n";
        }), Outcome::drawn);

  // A valid mesh of the same shape: one convex 100000-gon (a CAD export's cylinder cap) is a
  // fan of slivers that all share a corner, and whose bounding boxes all overlap: the
  // intersection search skips such groups whole (and has a work budget besides).
  drawn("obj_convex_100000_gon", file("disk.obj", [] {
          std::string s;
          const int n = 100'000;
          for (int k = 0; k < n; ++k) {
            const double a = 2.0 * 3.14159265358979 * k / n;
            s += "v " + number(std::cos(a)) + " " + number(std::sin(a)) + " 0\n";
          }
          s += "f";
          for (int k = 1; k <= n; ++k) s.append(" ").append(std::to_string(k));
          return s + "\n";
        }), Outcome::drawn);

  // Line endings and paths a user really has.
  drawn("crlf_line_endings", file("crlf.obj", [] {
          std::string s;
          for (char ch : obj_text(unit_box())) s += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
          return s;
        }), Outcome::drawn_like, unit_box);
  drawn("no_final_newline", text_file("nonl.obj", kTriangle + "f 1 2 3"), Outcome::drawn);
  {
    Case c;
    c.name = "path_with_spaces_and_non_ascii";
    c.make = text_file("mes maillages/boîte ü 名前.obj", obj_text(unit_box()));
    c.outcome = Outcome::drawn_like;
    c.reference = unit_box;
    c.output_name = "sortie ä/dessin ö.png";
    c.make = [inner = c.make](const fs::path& dir) {
      fs::create_directories(dir / fs::u8path("sortie ä"));
      return inner(dir);
    };
    cases.push_back(c);
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(bad_inputs()),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           std::string name = param_info.param.name;
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

}  // namespace
}  // namespace lw
