// Every input the fuzzers found a problem with (fuzz/regressions/) and every seed they start
// from (fuzz/corpus/<target>/), replayed the way the fuzz targets run them: load_mesh with the
// fuzzing limits, then the Mesh and Topology invariants. A file named topology-* or sitting in
// fuzz/corpus/fuzz_topology/ starts with a byte choosing the format, as fuzz_topology reads it.
// Run under scripts/sanitize.sh, this keeps the fixed bugs fixed without clang or libFuzzer.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "geometry/error.h"
#include "geometry/import.h"
#include "geometry/topology.h"
#include "test_robust_invariants.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;

struct Replay {
  fs::path file;
  std::string extension;  // ".obj", ...
  bool format_byte = false;
};

std::vector<Replay> replays() {
  std::vector<Replay> found;
  const fs::path root = lw::testing::source_dir() / "fuzz";
  const char* extensions[] = {".obj", ".ply", ".stl", ".off"};
  auto add = [&](const fs::path& file, const std::string& kind) {
    if (kind == "topology")
      found.push_back({file, "", true});
    else
      found.push_back({file, "." + kind, false});
  };
  if (fs::is_directory(root / "regressions"))
    for (const auto& e : fs::directory_iterator(root / "regressions"))
      add(e.path(), e.path().filename().string().substr(0, e.path().filename().string().find('-')));
  for (const char* ext : extensions) {
    const fs::path dir = root / "corpus" / (std::string("fuzz_") + (ext + 1));
    if (fs::is_directory(dir))
      for (const auto& e : fs::directory_iterator(dir)) add(e.path(), ext + 1);
  }
  if (fs::is_directory(root / "corpus" / "fuzz_topology"))
    for (const auto& e : fs::directory_iterator(root / "corpus" / "fuzz_topology")) add(e.path(), "topology");
  std::sort(found.begin(), found.end(), [](const Replay& a, const Replay& b) { return a.file < b.file; });
  return found;
}

TEST(RobustFuzzRegressions, EveryFoundInputAndSeedLoadsCleanlyOrIsRefused) {
  const std::vector<Replay> inputs = replays();
  ASSERT_GE(inputs.size(), 20u) << "fuzz/corpus and fuzz/regressions should be in the source tree";
  const fs::path dir = lw::testing::scratch_dir();
  ImportOptions options;
  options.max_triangles = 20'000;  // as fuzz/fuzz_common.h
  std::size_t loaded = 0;
  ::testing::internal::CaptureStderr();
  for (const Replay& r : inputs) {
    SCOPED_TRACE(r.file.string());
    std::string bytes = lw::testing::read_file(r.file);
    std::string extension = r.extension;
    if (r.format_byte) {
      if (bytes.empty()) continue;
      const char* kinds[] = {".obj", ".ply", ".stl", ".off"};
      extension = kinds[static_cast<unsigned char>(bytes[0]) % 4];
      bytes.erase(0, 1);
    }
    const fs::path path = dir / ("input" + extension);
    lw::testing::write_file(path, bytes);
    try {
      const Mesh mesh = load_mesh(path, options);
      EXPECT_EQ(robust::mesh_violation(mesh), "");
      EXPECT_EQ(robust::topology_violation(mesh, build_topology(mesh)), "");
      ++loaded;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path.string(), 0), 0u) << e.what();
    }
  }
  ::testing::internal::GetCapturedStderr();
  EXPECT_GE(loaded, 15u) << "the seeds are valid files: most must load";
}

}  // namespace
}  // namespace lw
