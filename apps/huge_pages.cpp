#include "apps/huge_pages.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace lw {

void reexec_with_huge_pages_if_large(int argc, char** argv, unsigned long long min_input_bytes,
                                     unsigned long long min_pixels) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return;  // the sanitizers bring their own allocator
#endif
  if (const char* off = std::getenv("LINEWORK_HUGE_PAGES"); off && std::string(off) == "0") return;
  const char* current = std::getenv("GLIBC_TUNABLES");
  std::string tunables = current ? current : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos) return;  // set: by us or the user

  unsigned long long input_bytes = 0, pixels = 0;
  for (int i = 1; i < argc; ++i) {
    std::error_code ec;
    const std::filesystem::path path(argv[i]);
    if (std::filesystem::is_regular_file(path, ec)) input_bytes += std::filesystem::file_size(path, ec);
    // A large image is as heavy as a large mesh: 4 M pixels are 64 MB of float colour alone.
    unsigned long long w = 0, h = 0;
    if (i + 1 < argc && std::string(argv[i]) == "--size" && std::sscanf(argv[i + 1], "%llux%llu", &w, &h) == 2)
      pixels = w * h;
  }
  if (input_bytes < min_input_bytes && pixels < min_pixels) return;

  tunables += tunables.empty() ? "glibc.malloc.hugetlb=1" : ":glibc.malloc.hugetlb=1";
  if (::setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  // Still here: the exec failed; run as we are, leaving the environment as it was.
  if (current) {
    ::setenv("GLIBC_TUNABLES", current, 1);
  } else {
    ::unsetenv("GLIBC_TUNABLES");
  }
}

bool heap_uses_huge_pages() {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  return tunables && std::string(tunables).find("glibc.malloc.hugetlb=1") != std::string::npos;
}

}  // namespace lw
