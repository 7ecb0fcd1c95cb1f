// Invariants over a corpus of real meshes nobody here made: the test models Debian ships with
// assimp (assimp-testmodels: /usr/share/assimp/models, deliberately odd files among them) and
// CGAL's data sets (libcgal-demo: /usr/share/doc/libcgal-dev/data.tar.gz, unpacked once into
// the build folder). Every OBJ/OFF/PLY/STL/glTF file either imports or is refused with an
// InputError naming it, never anything else; each imported mesh satisfies the Mesh and
// Topology invariants, and, for meshes up to kMaxLineTriangles, the line drawing from three
// views satisfies the visibility and chaining invariants. The corpus is a Debian package
// away; if it is absent the test fails and says how to install it.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "../geometry/test_robust_invariants.h"
#include "apps/pipeline.h"
#include "geometry/error.h"
#include "geometry/import.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "lines/line_types.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;

const fs::path kAssimpModels = "/usr/share/assimp/models";
const fs::path kCgalData = "/usr/share/doc/libcgal-dev/data.tar.gz";
// Lines (three views each) for meshes up to this size; larger ones are imported and checked
// for Mesh/Topology invariants only, to keep the whole test near a minute on 2 cores.
constexpr std::size_t kMaxLineTriangles = 150'000;

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_mesh_file(const fs::path& p) {
  const std::string ext = lower(p.extension().string());
  return ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl" || ext == ".gltf" || ext == ".glb";
}

// CGAL's meshes, unpacked into <build>/test-output/real-mesh-corpus/cgal once.
fs::path unpack_cgal_data() {
  const fs::path dir = lw::testing::test_output_dir() / "real-mesh-corpus" / "cgal";
  const fs::path stamp = dir / ".unpacked";
  if (fs::exists(stamp)) return dir;
  fs::remove_all(dir);
  fs::create_directories(dir);
  // tar exits 2 for a pattern with no match; what counts is the files it wrote.
  const std::string command = "tar -xzf '" + kCgalData.string() + "' -C '" + dir.string() +
                              "' --wildcards '*.off' '*.ply' '*.stl' '*.OFF' '*.PLY' '*.STL' 2>/dev/null";
  [[maybe_unused]] const int status = std::system(command.c_str());
  lw::testing::write_file(stamp, "");
  return dir;
}

std::vector<fs::path> corpus_files(std::string& missing) {
  std::vector<fs::path> files;
  // (appended piece by piece: GCC 12 warns falsely about "literal" + std::string temporaries)
  if (!fs::is_directory(kAssimpModels)) missing.append(" ").append(kAssimpModels.string()).append(" (assimp-testmodels)");
  if (!fs::is_regular_file(kCgalData)) missing.append(" ").append(kCgalData.string()).append(" (libcgal-demo)");
  if (!missing.empty()) return files;
  for (const fs::path& root : {kAssimpModels, unpack_cgal_data()})
    for (const auto& entry : fs::recursive_directory_iterator(root))
      if (entry.is_regular_file() && is_mesh_file(entry.path())) files.push_back(entry.path());
  std::sort(files.begin(), files.end());  // a deterministic order (and subset, see kMaxLineTriangles)
  return files;
}

// The first violated invariant of a line drawing, or "".
std::string drawing_violation(const Topology& topo, const LineDrawing& d) {
  std::set<std::pair<std::uint32_t, LineType>> mesh_edges;
  for (const FeatureEdge& f : d.features) {
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(f.a[k]) || !std::isfinite(f.b[k])) return "a feature edge has a non-finite end";
    if (f.edge == kNoEdge) continue;
    if (f.edge >= topo.edges.size()) return "a feature edge names an edge out of range";
    if (!mesh_edges.insert({f.edge, f.type}).second)
      return std::string("edge ") + std::to_string(f.edge) + " listed twice as " + line_type_name(f.type);
  }
  const EdgePiece* previous = nullptr;
  for (const EdgePiece& p : d.visibility.pieces) {
    if (p.feature >= d.features.size()) return "a piece names a feature out of range";
    if (!(0.0 <= p.t0 && p.t0 < p.t1 && p.t1 <= 1.0))
      return "piece of feature " + std::to_string(p.feature) + " has t0 " + std::to_string(p.t0) + ", t1 " +
             std::to_string(p.t1) + " (want 0 <= t0 < t1 <= 1)";
    if (p.qi < 0) return "a piece has a negative QI";
    if (previous && previous->feature == p.feature && p.t0 < previous->t1 - 1e-12)
      return "pieces of feature " + std::to_string(p.feature) + " overlap or are not sorted";
    if (previous && previous->feature > p.feature) return "pieces not sorted by feature";
    previous = &p;
  }
  for (const Polyline& chain : d.chains) {
    for (const glm::dvec3& q : chain.points)
      if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) return "a chain has a non-finite point";
    if (chain.closed && chain.points.size() < 3) {
      std::string where;
      for (const glm::dvec3& q : chain.points) where += " (" + std::to_string(q.x) + ", " + std::to_string(q.y) + ")";
      return std::string("a closed ") + line_type_name(chain.type) + " chain (qi " + std::to_string(chain.qi) + ") has " +
             std::to_string(chain.points.size()) + " points:" + where;
    }
    if (chain.points.empty()) return "an empty chain";
    if (chain.qi < 0) return "a chain has a negative QI";
  }
  return "";
}

TEST(RealMeshCorpus, EveryMeshImportsOrIsRefusedAndItsDrawingsAreWellFormed) {
  std::string missing;
  const std::vector<fs::path> files = corpus_files(missing);
  ASSERT_TRUE(missing.empty()) << "the real-mesh corpus is missing:" << missing
                               << "; run scripts/install-deps.sh (it installs assimp-testmodels and libcgal-demo)";
  const auto start = std::chrono::steady_clock::now();
  std::size_t imported = 0, refused = 0, drawn = 0, views_checked = 0;
  LineSettings lines;
  lines.extract.types = LineTypeSet::all();
  lines.visibility.max_qi = 1000;  // hidden lines too: every piece is checked
  ::testing::internal::CaptureStderr();  // import warnings of odd files
  for (const fs::path& path : files) {
    SCOPED_TRACE(path.string());
    std::fprintf(stdout, "[corpus] %s: ", path.c_str());
    std::fflush(stdout);  // if it crashes, the log says on which file
    Mesh mesh;
    try {
      mesh = load_mesh(path);
    } catch (const InputError& e) {
      ++refused;
      const std::string message = e.what();
      std::fprintf(stdout, "refused: %s\n", message.c_str());
      EXPECT_EQ(message.rfind(path.string(), 0), 0u) << "the message must start with the file: " << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
      continue;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "threw something other than InputError: " << e.what();
      continue;
    }
    ++imported;
    std::fprintf(stdout, "%zu triangles, %zu vertices", mesh.triangle_count(), mesh.vertex_count());
    EXPECT_EQ(robust::mesh_violation(mesh), "");
    const Topology topo = build_topology(mesh);
    EXPECT_EQ(robust::topology_violation(mesh, topo), "");
    if (mesh.triangle_count() > kMaxLineTriangles) {
      std::fprintf(stdout, " (too large for the line checks)\n");
      continue;
    }
    const RayScene scene(mesh);
    Camera intrinsics;
    intrinsics.width = 320;
    intrinsics.height = 240;
    for (const ViewAngles view : {ViewAngles{30, 25}, ViewAngles{0, 0}, ViewAngles{200, -60}}) {
      const Camera camera = frame_points(mesh.positions, view, intrinsics);
      const LineDrawing drawing = draw_lines(mesh, topo, scene, camera, lines);
      EXPECT_EQ(drawing_violation(topo, drawing), "")
          << "view azimuth " << view.azimuth_degrees << ", elevation " << view.elevation_degrees;
      ++views_checked;
    }
    ++drawn;
    std::fprintf(stdout, ", lines checked from 3 views\n");
  }
  const std::string warnings = ::testing::internal::GetCapturedStderr();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stdout,
               "[corpus] checked %zu meshes in %.1f s: %zu imported (%zu with lines from %zu views), %zu refused "
               "with a message\n",
               files.size(), seconds, imported, drawn, views_checked, refused);
  ::testing::Test::RecordProperty("meshes_checked", int(files.size()));
  ::testing::Test::RecordProperty("meshes_imported", int(imported));
  // The packages hold about 250 mesh files, most of them valid: a much smaller count means the
  // corpus was not found or not unpacked, and the test would prove little.
  EXPECT_GE(files.size(), 150u);
  EXPECT_GE(imported, 120u);
  EXPECT_GE(drawn, 100u);
}

}  // namespace
}  // namespace lw
