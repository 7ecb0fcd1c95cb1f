#include "geometry/atomic_file.h"

#include <atomic>
#include <fstream>
#include <system_error>
#include <unistd.h>

#include "geometry/error.h"

namespace lw {
namespace fs = std::filesystem;

namespace {

fs::path temporary_beside(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  // Keep the extension last: writers such as OpenImageIO pick the format by it.
  fs::path tmp = target;
  std::string name = ".";
  name += target.stem().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  name += '-';
  name += std::to_string(counter++);
  name += target.extension().string();
  tmp.replace_filename(name);
  return tmp;
}

}  // namespace

void write_atomically(const fs::path& target, const std::function<void(const fs::path&)>& write) {
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(target.string() + ": cannot write: folder " + folder.string() + " does not exist");
  if (fs::is_directory(target, ec))
    throw InputError(target.string() + ": cannot write: it is a folder");
  const fs::path tmp = temporary_beside(target);
  try {
    write(tmp);
    fs::rename(tmp, target);
  } catch (const fs::filesystem_error& e) {
    fs::remove(tmp, ec);
    throw InputError(target.string() + ": cannot write: " + e.code().message());
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

void write_text_atomically(const fs::path& target, const std::string& text) {
  write_atomically(target, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(target.string() + ": cannot write: permission denied or bad path");
    out.write(text.data(), std::streamsize(text.size()));
    out.close();
    if (!out) throw InputError(target.string() + ": cannot write: disk full or I/O error");
  });
}

}  // namespace lw
