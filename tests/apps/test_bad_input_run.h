#pragma once
// Runs the `linework` binary in a child process with a time limit and, optionally, a memory
// limit, and reports how it ended: exit code, signal, or killed on time-out. The robustness
// tests need the difference ("exit 2 with a message" versus "killed by SIGSEGV" versus "still
// running after a minute"), which popen's status folds together.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "test_support.h"

namespace lw::testing {

// Built with AddressSanitizer? Its shadow memory reserves terabytes of address space, so a
// memory limit is set through ASan's own allocator limit instead of RLIMIT_AS.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

struct RunLimits {
  // A hang guard: normal cases take 1-3 s (Release, 2 busy cores), the 100000-corner star about
  // 15 s; instrumented code runs several times slower.
  double timeout_seconds = kAddressSanitizer ? 240 : 60;
  // 0: none. Otherwise the child's address space (RLIMIT_AS), or under ASan the largest single
  // allocation it may make (max_allocation_size_mb: a bigger one aborts the child).
  std::uint64_t memory_bytes = 0;
};

// A normal small render needs about 1 GB of address space (thread stacks, libraries); a file of
// 10^12 faces, or a scene built to exhaust memory, would need terabytes.
inline RunLimits memory_limited(double timeout_seconds = RunLimits{}.timeout_seconds) {
  RunLimits limits;
  limits.memory_bytes = std::uint64_t(2) << 30;
  limits.timeout_seconds = timeout_seconds;
  return limits;
}

struct RunResult {
  int exit_code = -1;    // -1 unless it exited
  int signal = 0;        // the signal that ended it, 0 if it exited
  bool timed_out = false;
  double seconds = 0;
  std::string output;    // stdout and stderr together

  bool crashed() const { return signal != 0 && !timed_out; }
  std::string describe() const {
    std::string how = timed_out ? "timed out after " + std::to_string(seconds) + " s"
                      : signal  ? "killed by signal " + std::to_string(signal)
                                : "exit " + std::to_string(exit_code);
    return how + "; output:\n" + output;
  }
};

inline RunResult run_linework_limited(const std::vector<std::string>& args, const RunLimits& limits = {}) {
  RunResult result;
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) return result;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(pipe_fds[1], 1);
    ::dup2(pipe_fds[1], 2);
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    if (limits.memory_bytes > 0) {
      if (kAddressSanitizer) {
        const std::string options = "max_allocation_size_mb=" + std::to_string(limits.memory_bytes >> 20) +
                                    ":allocator_may_return_null=0";
        ::setenv("ASAN_OPTIONS", options.c_str(), 1);
      } else {
        const rlimit limit{limits.memory_bytes, limits.memory_bytes};
        ::setrlimit(RLIMIT_AS, &limit);
      }
    }
    std::vector<char*> argv;
    std::string binary = lw::testing::linework_binary().string();
    argv.push_back(binary.data());
    std::vector<std::string> copies(args);
    for (std::string& a : copies) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  if (pid < 0) {
    ::close(pipe_fds[0]);
    return result;
  }
  const auto deadline = start + std::chrono::duration<double>(limits.timeout_seconds);
  char buffer[4096];
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      result.timed_out = true;
      ::kill(pid, SIGKILL);
      break;
    }
    pollfd p{pipe_fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, int(std::min<long long>(left.count(), 1000)));
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) continue;
    const ::ssize_t n = ::read(pipe_fds[0], buffer, sizeof buffer);
    if (n <= 0) break;  // the child closed its end: it is ending
    if (result.output.size() < (1u << 20)) result.output.append(buffer, std::size_t(n));
  }
  ::close(pipe_fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

// Files under `dir` (recursively) whose names say they are temporaries or partial outputs.
inline std::vector<std::filesystem::path> leftover_temporaries(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> found;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec); !ec && it != std::filesystem::recursive_directory_iterator();
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.find(".tmp") != std::string::npos || name.rfind(".", 0) == 0) found.push_back(it->path());
  }
  return found;
}

}  // namespace lw::testing
