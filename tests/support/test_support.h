#pragma once
// Shared test helpers: a scratch folder per test, running the `linework` binary, and
// reference-image comparison that writes a difference image when it fails.
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace lw::testing {

// A fresh, empty folder for the current test: <build>/test-output/<suite>.<test>/.
std::filesystem::path scratch_dir();

// Where this build and checkout are. Functions, not macros in every test: the absolute paths
// then reach one object file only, so ccache serves the other test files to any clone.
std::filesystem::path test_output_dir();  // <build>/test-output
std::filesystem::path linework_binary();  // the built `linework`
std::filesystem::path source_dir();       // the checkout

// Writes text to a file (creating folders), for tests that build their own input files.
void write_file(const std::filesystem::path& path, const std::string& text);
std::string read_file(const std::filesystem::path& path);
// An SVG document without what names its making (title, description, metadata, and the file's
// name in ids): two files of the same drawing made by different commands compare equal.
std::string svg_drawing(const std::string& svg);

// An image file (PNG, or any format through the OpenImageIO plugin) as 8-bit RGBA rows: grey
// expanded, opaque alpha added where the file has none. Empty (ok() false) when unreadable.
struct Rgba8 {
  int width = 0, height = 0;
  int file_channels = 0;  // what the file stores: 1 to 4
  int file_bits = 0;      // 8 or 16 (for PNG/TIFF)
  double dpi = 0;         // 0 when the file does not say
  std::vector<unsigned char> data;  // width*height*4
  bool ok() const { return width > 0 && height > 0; }
  const unsigned char* at(int x, int y) const { return data.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4; }
};
Rgba8 read_rgba8(const std::filesystem::path& path);

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};
// Runs the built `linework` binary with the given arguments (each quoted for the shell).
CommandResult run_linework(const std::vector<std::string>& args);
// The same with standard input read from `input` (empty: /dev/null) and standard output
// written to `output`; the result's output is then stderr alone.
CommandResult run_linework_piped(const std::vector<std::string>& args, const std::filesystem::path& input,
                                 const std::filesystem::path& output);

// Compares two RGBA images given as 8-bit sRGB rows (as read from PNG): passes when the mean
// absolute difference is at most mean_tolerance (0..255) and at most max_bad_fraction of
// pixels differ by more than pixel_tolerance. On failure writes <name>.diff.png beside `actual`
// and returns a message; returns an empty string when the images match.
struct ImageCompareOptions {
  double mean_tolerance = 1.0;
  int pixel_tolerance = 16;
  double max_bad_fraction = 0.005;
};
std::string compare_png_files(const std::filesystem::path& actual, const std::filesystem::path& expected,
                              const ImageCompareOptions& options = {});

}  // namespace lw::testing
