#include "geometry/file_policy.h"

#include <sys/stat.h>

#include "geometry/error.h"

namespace lw {
namespace fs = std::filesystem;

namespace {

std::vector<fs::path>& confined_folders() {
  static std::vector<fs::path> folders;
  return folders;
}

bool inside(const fs::path& file, const fs::path& folder) {
  auto f = file.begin();
  for (auto d = folder.begin(); d != folder.end(); ++d, ++f) {
    if (d->empty()) continue;  // a trailing separator
    if (f == file.end() || *f != *d) return false;
  }
  return true;
}

}  // namespace

void confine_to(const std::vector<fs::path>& folders) {
  std::vector<fs::path> resolved;
  for (const fs::path& folder : folders) {
    std::error_code ec;
    const fs::path real = fs::canonical(folder, ec);
    if (ec || !fs::is_directory(real, ec)) throw InputError("--confine " + folder.string() + ": no such folder");
    resolved.push_back(real);
  }
  confined_folders() = std::move(resolved);
}

const std::vector<fs::path>& confinement() { return confined_folders(); }

std::string confinement_problem(const fs::path& path) {
  const std::vector<fs::path>& folders = confined_folders();
  if (folders.empty()) return {};
  // The file may not exist yet (an output): resolve what exists of its path, then the rest.
  std::error_code ec;
  const fs::path real = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) return "cannot resolve the path (" + ec.message() + ")";
  for (const fs::path& folder : folders)
    if (inside(real, folder)) return {};
  std::string list;
  for (const fs::path& folder : folders) list += (list.empty() ? "" : ", ") + folder.string();
  return "outside the confined folders (" + list + ")";
}

std::string input_file_problem(const fs::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "file not found";
  if (S_ISDIR(st.st_mode)) return "not a regular file (a folder)";
  if (!S_ISREG(st.st_mode)) return "not a regular file (a device, FIFO or socket)";
  return confinement_problem(path);
}

void check_input_file(const fs::path& path, const std::string& what) {
  const std::string problem = input_file_problem(path);
  if (!problem.empty()) throw InputError(path.string() + ": " + what + ": " + problem);
}

}  // namespace lw
