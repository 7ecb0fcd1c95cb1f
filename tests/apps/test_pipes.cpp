// Pipes: `-o -` writes the one output to standard output, `-` as the mesh reads standard input.
// What comes out of a pipe must be the file the path would get (the drawing part of an SVG,
// byte for byte for PNG), and stdout must hold nothing else: messages go to stderr.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "geometry/export.h"
#include "geometry/import.h"
#include "geometry/primitives.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::read_file;
using lw::testing::run_linework;
using lw::testing::run_linework_piped;
using lw::testing::scratch_dir;
using lw::testing::svg_drawing;
using lw::testing::write_file;

const std::vector<std::string> kQuick = {"--size", "160x120", "--samples", "1"};

std::vector<std::string> args(std::vector<std::string> head, const std::vector<std::string>& tail = kQuick) {
  head.insert(head.end(), tail.begin(), tail.end());
  return head;
}

// A box and a ball side by side: contours, creases and an occlusion.
Mesh two_objects() {
  Mesh mesh = make_box({-1, -1, -1}, {1, 1, 1});
  append_mesh(mesh, make_uv_sphere({2.2, 0, 0}, 0.8, 24, 12));
  return mesh;
}

// Binary STL of the mesh (the project writes OBJ and PLY only).
std::string stl_bytes(const Mesh& mesh) {
  std::string bytes(80, ' ');
  const auto count = std::uint32_t(mesh.triangle_count());
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  for (const glm::uvec3& t : mesh.triangles) {
    float record[12] = {};
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) record[3 + 3 * k + c] = mesh.positions[t[k]][c];
    bytes.append(reinterpret_cast<const char*>(record), sizeof record);
    bytes.append(2, '\0');
  }
  return bytes;
}

std::string off_text(const Mesh& mesh) {
  std::string text = "OFF\n" + std::to_string(mesh.vertex_count()) + " " + std::to_string(mesh.triangle_count()) + " 0\n";
  for (const glm::vec3& p : mesh.positions) text += std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + "\n";
  for (const glm::uvec3& t : mesh.triangles) text += "3 " + std::to_string(t.x) + " " + std::to_string(t.y) + " " + std::to_string(t.z) + "\n";
  return text;
}

TEST(Pipes, MeshFromStdinToStdoutIsTheSameSvgAsFiles) {
  const fs::path dir = scratch_dir();
  const fs::path obj = dir / "shapes.obj";
  write_obj(obj, two_objects());
  const fs::path file_svg = dir / "file.svg", piped_svg = dir / "piped.svg";
  ASSERT_EQ(run_linework(args({"render", obj.string(), "-o", file_svg.string(), "--quiet"})).exit_code, 0);
  // Timings and line figures go to stderr: stdout must still be the SVG alone.
  const auto piped = run_linework_piped(args({"render", "-", "-o", "-", "--timings", "--line-stats"}), obj, piped_svg);
  ASSERT_EQ(piped.exit_code, 0) << piped.output;
  EXPECT_NE(piped.output.find("total"), std::string::npos) << "the timings went to stderr: " << piped.output;
  const std::string file = read_file(file_svg), pipe = read_file(piped_svg);
  ASSERT_FALSE(pipe.empty());
  EXPECT_EQ(pipe.substr(0, 5), file.substr(0, 5));
  EXPECT_EQ(pipe.size() - pipe.rfind("</svg>"), file.size() - file.rfind("</svg>")) << "stdout ends as the file";
  EXPECT_NE(file.find("<path"), std::string::npos);
  EXPECT_EQ(svg_drawing(pipe), svg_drawing(file));
  // The format named instead of sniffed, and a file output beside stdout: both the same drawing.
  const fs::path beside = dir / "beside.svg";
  const auto named = run_linework_piped(args({"render", "-", "--input-format", "obj", "-o", "-", "-o", beside.string()}),
                                        obj, piped_svg);
  ASSERT_EQ(named.exit_code, 0) << named.output;
  EXPECT_EQ(svg_drawing(read_file(piped_svg)), svg_drawing(file));
  EXPECT_EQ(svg_drawing(read_file(beside)), svg_drawing(file));
}

TEST(Pipes, PngAndPdfOnStdoutAreTheFiles) {
  const fs::path dir = scratch_dir();
  const fs::path obj = dir / "shapes.obj";
  write_obj(obj, two_objects());
  const fs::path file_png = dir / "file.png", piped_png = dir / "piped.png";
  ASSERT_EQ(run_linework(args({"render", obj.string(), "-o", file_png.string(), "--quiet"})).exit_code, 0);
  const auto png = run_linework_piped(args({"render", obj.string(), "-o", "-", "--format", "png"}), {}, piped_png);
  ASSERT_EQ(png.exit_code, 0) << png.output;
  EXPECT_EQ(read_file(piped_png), read_file(file_png)) << "PNG on stdout is byte-identical to the file";
  // The PDF's metadata names the command: the pages are compared as poppler draws them.
  const fs::path piped_pdf = dir / "piped.pdf";
  const auto pdf = run_linework_piped(args({"render", obj.string(), "-o", "-", "--format", "pdf"}), {}, piped_pdf);
  ASSERT_EQ(pdf.exit_code, 0) << pdf.output;
  const std::string bytes = read_file(piped_pdf);
  EXPECT_EQ(bytes.substr(0, 5), "%PDF-");
  EXPECT_EQ(bytes.substr(bytes.size() - 6), "%%EOF\n");
  const fs::path file_pdf = dir / "file.pdf";
  ASSERT_EQ(run_linework(args({"render", obj.string(), "-o", file_pdf.string(), "--quiet"})).exit_code, 0);
  for (const char* name : {"file", "piped"}) {
    const std::string pdf_path = (dir / (std::string(name) + ".pdf")).string(), png_stem = (dir / (std::string(name) + "-page")).string();
    ASSERT_EQ(std::system(("pdftoppm -png -r 150 -singlefile '" + pdf_path + "' '" + png_stem + "'").c_str()), 0);
  }
  EXPECT_EQ(lw::testing::compare_png_files(dir / "piped-page.png", dir / "file-page.png"), "");
}

TEST(Pipes, EveryFormatFromStdinIsSniffed) {
  const fs::path dir = scratch_dir();
  const Mesh mesh = two_objects();
  const fs::path obj = dir / "shapes.obj", ply = dir / "shapes.ply", stl = dir / "shapes.stl", off = dir / "shapes.off";
  write_obj(obj, mesh);
  write_ply(ply, mesh);
  write_file(stl, stl_bytes(mesh));
  write_file(off, off_text(mesh));
  EXPECT_EQ(sniff_mesh_format(read_file(ply).substr(0, 4096), read_file(ply).size()), "ply");
  EXPECT_EQ(sniff_mesh_format(read_file(stl), read_file(stl).size()), "stl");
  EXPECT_EQ(sniff_mesh_format(read_file(off), read_file(off).size()), "off");
  EXPECT_EQ(sniff_mesh_format("# made by hand\n\nv 0 0 0\n", 23), "obj");
  EXPECT_EQ(sniff_mesh_format("  {\"asset\": {\"version\": \"2.0\"}}", 31), "gltf");
  EXPECT_EQ(sniff_mesh_format("solid cube\n facet normal 0 0 1\n", 31), "stl");
  EXPECT_EQ(sniff_mesh_format("hello world\n", 12), "");
  for (const fs::path& mesh_file : {ply, stl, off}) {
    const fs::path file_svg = dir / (mesh_file.extension().string().substr(1) + "-file.svg");
    const fs::path piped_svg = dir / (mesh_file.extension().string().substr(1) + "-piped.svg");
    ASSERT_EQ(run_linework(args({"render", mesh_file.string(), "-o", file_svg.string(), "--quiet"})).exit_code, 0);
    const auto piped = run_linework_piped(args({"render", "-", "-o", "-"}), mesh_file, piped_svg);
    ASSERT_EQ(piped.exit_code, 0) << mesh_file << ": " << piped.output;
    EXPECT_EQ(svg_drawing(read_file(piped_svg)), svg_drawing(read_file(file_svg))) << mesh_file;
  }
}

// Bad standard input: exit 2, one line naming <stdin> and the problem, nothing on stdout and no
// file output left behind.
TEST(Pipes, BadStdinIsRefusedClearly) {
  const fs::path dir = scratch_dir();
  const fs::path out = dir / "out.svg", stdout_file = dir / "stdout.txt";
  const fs::path empty = dir / "empty", garbage = dir / "garbage", big = dir / "big.obj";
  write_file(empty, "");
  write_file(garbage, "this is not a mesh\n\x01\x02\x03");
  std::string lines;
  while (lines.size() < (3u << 20)) lines += "v 0 0 0\n";
  write_file(big, lines);
  struct Case {
    fs::path input;
    std::vector<std::string> extra;
    std::string expected;
  };
  const std::vector<Case> cases{
      {empty, {}, "<stdin>: empty input"},
      {{}, {}, "<stdin>: empty input"},
      {garbage, {}, "<stdin>: cannot tell the mesh format from its first bytes"},
      {garbage, {"--input-format", "ply"}, "<stdin>: "},
      {garbage, {"--input-format", "obj"}, "<stdin>: "},
      {garbage, {"--input-format", "glb"}, "<stdin>: "},
      {big, {"--max-triangles", "100"}, "<stdin>: more than 1074176 bytes on standard input"},
      {garbage, {"--input-format", "fbx"}, "--input-format"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> a = args({"render", "-", "-o", "-", "-o", out.string()});
    a.insert(a.end(), c.extra.begin(), c.extra.end());
    const auto run = run_linework_piped(a, c.input, stdout_file);
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in: " << run.output;
    EXPECT_EQ(read_file(stdout_file), "") << c.input;
    EXPECT_FALSE(fs::exists(out));
  }
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
}

TEST(Pipes, MisusesAreRefused) {
  const fs::path dir = scratch_dir();
  const fs::path obj = dir / "box.obj", stdout_file = dir / "stdout.txt";
  write_obj(obj, make_box({-1, -1, -1}, {1, 1, 1}));
  struct Case {
    std::vector<std::string> args;
    std::string expected;
  };
  const std::vector<Case> cases{
      {{"render", "-"}, "name the output (-o FILE, or -o - for standard output)"},
      {{"render", obj.string(), "-o", (dir / "a.svg").string(), "--format", "png"}, "--format png: only for -o -"},
      {{"render", obj.string(), "-o", "-", "-o", "-"}, "standard output can take one output only"},
      {{"render", "-", "-", "-o", "-"}, "standard input can bring one mesh only"},
      {{"render", obj.string(), "-o", "-", "--format", "jpg"}, "--format"},
  };
  for (const Case& c : cases) {
    const auto run = run_linework_piped(args(c.args), obj, stdout_file);
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in: " << run.output;
    EXPECT_EQ(read_file(stdout_file), "");
  }
  EXPECT_FALSE(fs::exists(dir / "a.svg"));
}

}  // namespace
}  // namespace lw
