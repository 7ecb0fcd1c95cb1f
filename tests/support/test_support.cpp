#include "test_support.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

namespace lw::testing {
namespace fs = std::filesystem;

fs::path scratch_dir() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "no_test";
  for (char& c : name)
    if (c == '/') c = '_';
  const fs::path dir = fs::path(LINEWORK_TEST_OUTPUT_DIR) / name;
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

struct Pixels {
  int width = 0, height = 0, channels = 0;
  std::vector<unsigned char> data;
};

bool read_rgba8(const fs::path& path, Pixels& px) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) return false;
  const auto& spec = in->spec();
  px.width = spec.width;
  px.height = spec.height;
  px.channels = 4;
  std::vector<unsigned char> raw(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, raw.data())) return false;
  px.data.assign(std::size_t(spec.width) * std::size_t(spec.height) * 4, 255);
  for (std::size_t i = 0; i < std::size_t(spec.width) * std::size_t(spec.height); ++i)
    for (int c = 0; c < 4; ++c) {
      const int src = spec.nchannels >= 3 ? std::min(c, spec.nchannels - 1) : 0;
      if (c == 3 && spec.nchannels != 4 && spec.nchannels != 2) continue;
      px.data[i * 4 + std::size_t(c)] = raw[i * std::size_t(spec.nchannels) + std::size_t(c == 3 ? spec.nchannels - 1 : src)];
    }
  return true;
}

}  // namespace

CommandResult run_linework(const std::vector<std::string>& args) {
  std::string command = shell_quote(LINEWORK_BINARY);
  for (const auto& a : args) {
    command += ' ';
    command += shell_quote(a);
  }
  command += " 2>&1";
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

std::string compare_png_files(const fs::path& actual, const fs::path& expected, const ImageCompareOptions& options) {
  Pixels a, e;
  if (!read_rgba8(actual, a)) return "cannot read " + actual.string();
  if (!read_rgba8(expected, e)) return "cannot read reference " + expected.string();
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
  if (auto out = OIIO::ImageOutput::create(diff_path.string())) {
    OIIO::ImageSpec spec(a.width, a.height, 3, OIIO::TypeDesc::UINT8);
    if (out->open(diff_path.string(), spec)) {
      out->write_image(OIIO::TypeDesc::UINT8, diff.data());
      out->close();
    }
  }
  std::ostringstream msg;
  msg << actual.string() << " differs from " << expected.string() << ": mean difference " << mean
      << " (tolerance " << options.mean_tolerance << "), " << bad_fraction * 100 << "% of pixels off by more than "
      << options.pixel_tolerance << "; difference image: " << diff_path.string();
  return msg.str();
}

}  // namespace lw::testing
