// libFuzzer target: one mesh format's reader, through load_mesh (which also validates, welds
// and repairs normals), on the bytes as a file. Built once per format with LW_FUZZ_EXTENSION
// set to ".obj", ".ply", ".stl" or ".off" (fuzz/CMakeLists.txt). The contract under test:
// every input gives a valid Mesh or an InputError, never a crash, a sanitizer report, a hang
// or an allocation beyond what the bytes justify (libFuzzer's -rss_limit_mb and
// -malloc_limit_mb catch those).
#include <cstddef>
#include <cstdint>

#include "fuzz_common.h"
#include "geometry/error.h"
#include "geometry/import.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path& path = lw::fuzz::write_input(LW_FUZZ_EXTENSION, data, size);
  try {
    const lw::Mesh mesh = lw::load_mesh(path, lw::fuzz::import_options());
    lw::fuzz::check_mesh(mesh);
  } catch (const lw::InputError&) {
    // a clear refusal is a correct answer
  }
  return 0;
}
