// libFuzzer target: the scene-file parser (apps/scene.cpp over apps/located_json.cpp) on any
// text. The contract: a Scene or an InputError naming the file and line, never a crash, a hang
// or an allocation the text does not justify (deep nesting is bounded at 64 levels).
#include <cstddef>
#include <cstdint>
#include <string>

#include "apps/scene.h"
#include "geometry/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    // Mesh files named by the scene are looked for beside it: in a folder that has none.
    (void)lw::parse_scene(std::string(reinterpret_cast<const char*>(data), size), "/nonexistent/fuzz.json");
  } catch (const lw::InputError&) {
    // a clear refusal is a correct answer
  }
  return 0;
}
