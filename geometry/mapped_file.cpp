#include "geometry/mapped_file.h"

#include <signal.h>
#include <sys/mman.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>

namespace lw {

namespace {

struct Range {
  std::atomic<bool> used{false};
  std::atomic<std::uintptr_t> begin{0}, end{0};  // end == 0: not live (yet)
  std::atomic<bool> faulted{false};
};
constexpr int kRanges = 64;
std::array<Range, kRanges> g_ranges;
struct sigaction g_previous_bus;

void on_bus_error(int signal_number, siginfo_t* info, void* context) {
  const auto address = reinterpret_cast<std::uintptr_t>(info->si_addr);
  for (Range& r : g_ranges) {
    const std::uintptr_t end = r.end.load();
    if (end == 0 || address < r.begin.load() || address >= end) continue;
    const auto page = std::uintptr_t(::sysconf(_SC_PAGESIZE));
    void* at = reinterpret_cast<void*>(address & ~(page - 1));
    // Zeros in place of the vanished page; the faulting read then completes and sees them.
    if (::mmap(at, page, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1, 0) != MAP_FAILED) {
      r.faulted.store(true);
      return;
    }
  }
  // Not ours: what would have happened without this handler.
  ::sigaction(signal_number, &g_previous_bus, nullptr);
  (void)context;
  ::raise(signal_number);
}

void install_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction action {};
    action.sa_sigaction = on_bus_error;
    action.sa_flags = SA_SIGINFO;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGBUS, &action, &g_previous_bus);
  });
}

}  // namespace

GuardedMapping map_guarded(int fd, std::size_t size, bool populate) {
  GuardedMapping m;
  install_once();
  void* data = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | (populate ? MAP_POPULATE : 0), fd, 0);
  if (data == MAP_FAILED) return m;
  m.data = data;
  m.size = size;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  for (int i = 0; i < kRanges; ++i) {
    Range& r = g_ranges[std::size_t(i)];
    bool expected = false;
    if (!r.used.compare_exchange_strong(expected, true)) continue;
    r.faulted.store(false);
    r.begin.store(begin);
    r.end.store(begin + size);  // live from here
    m.slot = i;
    break;
  }
  return m;
}

bool mapping_shrank(const GuardedMapping& m) { return m.slot >= 0 && g_ranges[std::size_t(m.slot)].faulted.load(); }

void unmap_guarded(GuardedMapping& m) {
  if (m.data) ::munmap(m.data, m.size);
  if (m.slot >= 0) {
    g_ranges[std::size_t(m.slot)].end.store(0);
    g_ranges[std::size_t(m.slot)].used.store(false);
  }
  m = {};
}

}  // namespace lw
