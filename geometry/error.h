#pragma once
// User errors (bad files, bad options) are exceptions carrying a one-line message that names
// the file or option and the problem; the command prints it and exits with status 2.
// Programmer errors are LW_CHECKs: they abort, because continuing would draw a wrong picture.
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace lw {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] inline void check_failed(const char* expr, const char* file, int line) {
  std::fprintf(stderr, "linework: internal error: CHECK(%s) failed at %s:%d\n", expr, file, line);
  std::abort();
}

}  // namespace lw

#define LW_CHECK(expr) ((expr) ? (void)0 : ::lw::check_failed(#expr, __FILE__, __LINE__))
