#include "test_support.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "geometry/error.h"
#include "shading/image.h"
#include "shading/png_io.h"

namespace lw::testing {
namespace fs = std::filesystem;

fs::path test_output_dir() { return LINEWORK_TEST_OUTPUT_DIR; }
fs::path linework_binary() { return LINEWORK_BINARY; }
fs::path source_dir() { return LINEWORK_SOURCE_DIR; }

fs::path scratch_dir() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "no_test";
  for (char& c : name)
    if (c == '/') c = '_';
  const fs::path dir = test_output_dir() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_file(const fs::path& path, const std::string& text) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out.write(text.data(), std::streamsize(text.size()));
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

namespace {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

}  // namespace

Rgba8 read_rgba8(const fs::path& path) {
  Rgba8 px;
  StoredImage stored;
  try {
    stored = read_image_samples8(path);
  } catch (const InputError&) {
    return px;
  }
  px.width = stored.width;
  px.height = stored.height;
  px.file_channels = stored.channels;
  px.file_bits = stored.bits;
  px.dpi = stored.dpi;
  const std::size_t n = std::size_t(stored.width) * std::size_t(stored.height);
  const auto channels = std::size_t(stored.channels);
  px.data.assign(n * 4, 255);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char* in = stored.samples.data() + i * channels;
    unsigned char* out = px.data.data() + i * 4;
    if (channels >= 3) {
      out[0] = in[0], out[1] = in[1], out[2] = in[2];
    } else {
      out[0] = out[1] = out[2] = in[0];
    }
    if (channels == 4) out[3] = in[3];
    if (channels == 2) out[3] = in[1];
  }
  return px;
}

namespace {

CommandResult run_shell(const std::string& command);

}  // namespace

CommandResult run_linework(const std::vector<std::string>& args) {
  std::string command = shell_quote(linework_binary().string());
  for (const auto& a : args) {
    command += ' ';
    command += shell_quote(a);
  }
  return run_shell(command + " 2>&1");
}

CommandResult run_linework_piped(const std::vector<std::string>& args, const fs::path& input, const fs::path& output) {
  std::string command = shell_quote(linework_binary().string());
  for (const auto& a : args) {
    command += ' ';
    command += shell_quote(a);
  }
  // stderr to the pipe read here, stdout to the file.
  command += " < " + shell_quote(input.empty() ? std::string("/dev/null") : input.string()) + " 2>&1 > " +
             shell_quote(output.string());
  return run_shell(command);
}

namespace {

CommandResult run_shell(const std::string& command) {
  CommandResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace

std::string compare_png_files(const fs::path& actual, const fs::path& expected, const ImageCompareOptions& options) {
  const Rgba8 a = read_rgba8(actual), e = read_rgba8(expected);
  if (!a.ok()) return "cannot read " + actual.string();
  if (!e.ok()) return "cannot read reference " + expected.string();
  if (a.width != e.width || a.height != e.height)
    return "size " + std::to_string(a.width) + "x" + std::to_string(a.height) + " differs from reference " +
           std::to_string(e.width) + "x" + std::to_string(e.height);
  double sum = 0;
  std::size_t bad = 0;
  std::vector<unsigned char> diff(a.data.size() / 4 * 3, 0);
  for (std::size_t i = 0; i < a.data.size() / 4; ++i) {
    int worst = 0;
    for (int c = 0; c < 4; ++c) {
      const int d = std::abs(int(a.data[i * 4 + std::size_t(c)]) - int(e.data[i * 4 + std::size_t(c)]));
      sum += d;
      worst = std::max(worst, d);
    }
    if (worst > options.pixel_tolerance) ++bad;
    // Difference image: red where the result is off, grey copy of the reference elsewhere.
    const unsigned char grey = (unsigned char)(e.data[i * 4] / 3 + 170);
    diff[i * 3 + 0] = worst > options.pixel_tolerance ? 255 : grey;
    diff[i * 3 + 1] = worst > options.pixel_tolerance ? 0 : grey;
    diff[i * 3 + 2] = worst > options.pixel_tolerance ? 0 : grey;
  }
  const double mean = sum / double(a.data.size());
  const double bad_fraction = double(bad) / double(a.data.size() / 4);
  if (mean <= options.mean_tolerance && bad_fraction <= options.max_bad_fraction) return "";
  fs::path diff_path = actual;
  diff_path.replace_extension(".diff.png");
  RawImage diff_image;
  diff_image.width = a.width;
  diff_image.height = a.height;
  diff_image.channels = 3;
  diff_image.bytes8 = std::move(diff);
  try {
    write_png(diff_image, diff_path);
  } catch (const InputError&) {
    diff_path = "(could not be written)";
  }
  std::ostringstream msg;
  msg << actual.string() << " differs from " << expected.string() << ": mean difference " << mean
      << " (tolerance " << options.mean_tolerance << "), " << bad_fraction * 100 << "% of pixels off by more than "
      << options.pixel_tolerance << "; difference image: " << diff_path.string();
  return msg.str();
}

std::string svg_drawing(const std::string& svg) {
  std::string out;
  std::size_t at = 0;
  while (at < svg.size()) {
    const std::size_t end = std::min(svg.find('\n', at), svg.size());
    const std::string line = svg.substr(at, end - at);
    at = end + 1;
    if (line.rfind("<title>", 0) == 0 || line.rfind("<desc>", 0) == 0 || line.rfind("<metadata>", 0) == 0) continue;
    out += line + "\n";
  }
  static const std::regex prefixed_id(R"re( id="[^"]*?(layer[0-9]+-|namedview))re");
  return std::regex_replace(out, prefixed_id, " id=\"$1");
}

}  // namespace lw::testing
