#include "geometry/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>
#include <fstream>
#include <mutex>
#include <system_error>

#include "geometry/error.h"
#include "geometry/file_policy.h"

namespace lw {
namespace fs = std::filesystem;

namespace {

// ---- the table the signal handler reads ----

// A slot is free (0), being filled (1), names a temporary about to be created (3) or a live
// one (2); the handler removes 2 and 3 (a name that does not exist yet costs one failed
// unlink), never 1, whose path may be half written. Fixed storage, so the
// handler touches no allocator; 128 outputs of one run at once is far more than any run writes
// (a temporary without a slot still works, it is only not removed on a signal).
constexpr int kSlots = 128;
struct Slot {
  std::atomic<int> state{0};
  char path[PATH_MAX];
};
std::array<Slot, kSlots> g_slots;

constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};
std::array<struct sigaction, 3> g_previous;

void remove_temporaries_and_reraise(int signal_number) {
  for (Slot& slot : g_slots)
    if (const int state = slot.state.load(); state == 2 || state == 3) ::unlink(slot.path);
  for (std::size_t i = 0; i < kSignals.size(); ++i)
    if (kSignals[i] == signal_number) ::sigaction(signal_number, &g_previous[i], nullptr);
  ::raise(signal_number);  // the previous action (by default: end the process) now runs
}

void install_handlers_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (std::size_t i = 0; i < kSignals.size(); ++i) {
      ::sigaction(kSignals[i], nullptr, &g_previous[i]);
      if (g_previous[i].sa_handler == SIG_IGN) continue;  // nohup and friends: keep ignoring
      struct sigaction action {};
      action.sa_handler = remove_temporaries_and_reraise;
      sigemptyset(&action.sa_mask);
      action.sa_flags = 0;
      ::sigaction(kSignals[i], &action, nullptr);
    }
  });
}

// Reserves a slot for `path` before the file exists, so no moment passes with the file there
// and the handler not knowing it.
int reserve_slot(const fs::path& path) {
  install_handlers_once();
  const std::string text = path.string();
  if (text.size() >= PATH_MAX) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[std::size_t(i)].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_slots[std::size_t(i)].path, text.c_str(), text.size() + 1);
      g_slots[std::size_t(i)].state.store(3);
      return i;
    }
  }
  return -1;
}
void arm_slot(int slot) {
  if (slot >= 0) g_slots[std::size_t(slot)].state.store(2);
}
void release_slot(int slot) {
  if (slot >= 0) g_slots[std::size_t(slot)].state.store(0);
}

// ---- names ----

std::string random_letters(std::size_t n) {
  static constexpr char kAlphabet[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::string bytes(n, '\0');
  std::size_t got = 0;
  while (got < n) {
    const ::ssize_t r = ::getrandom(bytes.data() + got, n - got, 0);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) throw std::system_error(errno, std::generic_category(), "getrandom");
    got += std::size_t(r);
  }
  for (char& c : bytes) c = kAlphabet[static_cast<unsigned char>(c) % 36];
  return bytes;
}

fs::path folder_of(const fs::path& target) { return target.has_parent_path() ? target.parent_path() : fs::path("."); }

long name_limit(const fs::path& folder) {
  const long limit = ::pathconf(folder.c_str(), _PC_NAME_MAX);
  return limit > 0 ? limit : NAME_MAX;
}

// ".STEM.tmp-RANDOM.EXT" beside the target; the stem is shortened when the name would pass
// the file system's limit (the temporary's name is never seen, only its extension matters).
fs::path temporary_name(const fs::path& target, long limit) {
  const std::string ext = target.extension().string();
  std::string stem = target.stem().string();
  const std::string random = random_letters(12);
  const long fixed = long(1 + 5 + random.size() + ext.size());  // "." ".tmp-" RANDOM EXT
  if (long(stem.size()) > limit - fixed) stem.resize(std::size_t(std::max(0L, limit - fixed)));
  fs::path tmp = target;
  tmp.replace_filename("." + stem + ".tmp-" + random + ext);
  return tmp;
}

[[noreturn]] void cannot_write(const fs::path& target, int error) {
  const fs::path folder = folder_of(target);
  std::string why;
  switch (error) {
    case EROFS: why = "folder " + folder.string() + " is on a read-only file system"; break;
    case EACCES:
    case EPERM: why = "no permission to write in folder " + folder.string(); break;
    case ENOSPC:
    case EDQUOT: why = "no space left on the device (or quota)"; break;
    case ENAMETOOLONG: why = "the file name is too long"; break;
    default: why = std::strerror(error);
  }
  throw InputError(target.string() + ": cannot write: " + why);
}

struct Temporary {
  fs::path path;
  int slot = -1;
};

// Creates an empty temporary beside `target`, exclusively: never through a symlink, never
// over an existing file.
Temporary create_temporary(const fs::path& target) {
  const long limit = name_limit(folder_of(target));
  for (int attempt = 0; attempt < 100; ++attempt) {
    Temporary tmp{temporary_name(target, limit), -1};
    tmp.slot = reserve_slot(tmp.path);
    const int fd = ::open(tmp.path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) {
      arm_slot(tmp.slot);
      ::close(fd);
      return tmp;
    }
    const int error = errno;
    release_slot(tmp.slot);
    if (error != EEXIST) cannot_write(target, error);
  }
  throw InputError(target.string() + ": cannot write: no free temporary name in its folder after 100 tries");
}

void discard(const Temporary& tmp) {
  ::unlink(tmp.path.c_str());
  release_slot(tmp.slot);
}

// A writer's message may name the file it was given; the user knows only the target.
std::string naming_target(std::string message, const fs::path& tmp, const fs::path& target) {
  const std::string from = tmp.string(), to = target.string();
  for (std::size_t at = message.find(from); at != std::string::npos; at = message.find(from, at + to.size()))
    message.replace(at, from.size(), to);
  return message;
}

thread_local OutputTransaction* g_transaction = nullptr;

}  // namespace

void check_output_writable(const fs::path& target) {
  if (const std::string problem = confinement_problem(target); !problem.empty())
    throw InputError(target.string() + ": cannot write: " + problem);
  const fs::path folder = folder_of(target);
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0)
    throw InputError(target.string() + ": cannot write: folder " + folder.string() + " does not exist");
  if (!S_ISDIR(st.st_mode)) throw InputError(target.string() + ": cannot write: " + folder.string() + " is not a folder");
  if (::stat(target.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw InputError(target.string() + ": cannot write: it is a folder");
  // A device, FIFO or socket is not replaced by a file (-o /dev/null as root would replace it).
  if (::lstat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode))
    throw InputError(target.string() + ": cannot write: it exists and is not a regular file");
  if (long(target.filename().string().size()) > name_limit(folder))
    throw InputError(target.string() + ": cannot write: the file name is longer than its folder's limit of " +
                     std::to_string(name_limit(folder)) + " bytes");
  discard(create_temporary(target));  // read-only, unwritable or full folders fail here
}

OutputTransaction::OutputTransaction() : outer_(g_transaction) { g_transaction = this; }

OutputTransaction::~OutputTransaction() {
  for (const Pending& p : pending_) discard({p.temporary, p.slot});
  g_transaction = outer_;
}

void OutputTransaction::add(Pending pending) { pending_.push_back(std::move(pending)); }

void OutputTransaction::commit() {
  // Every file is complete; renaming is all that is left, and a rename within a folder does not
  // need space. What is renamed leaves the list, so the destructor removes only the rest.
  while (!pending_.empty()) {
    const Pending p = pending_.front();
    if (::rename(p.temporary.c_str(), p.target.c_str()) != 0) cannot_write(p.target, errno);
    release_slot(p.slot);
    pending_.erase(pending_.begin());
  }
}

void write_atomically(const fs::path& target, const std::function<void(const fs::path&)>& write) {
  check_output_writable(target);
  const Temporary tmp = create_temporary(target);
  try {
    write(tmp.path);
  } catch (const InputError& e) {
    discard(tmp);
    throw InputError(naming_target(e.what(), tmp.path, target));
  } catch (const std::system_error& e) {  // filesystem_error too
    discard(tmp);
    throw InputError(target.string() + ": cannot write: " + naming_target(e.code().message(), tmp.path, target));
  } catch (...) {  // out of memory, programmer errors: as they are
    discard(tmp);
    throw;
  }
  if (g_transaction != nullptr) {
    g_transaction->add({tmp.path, target, tmp.slot});
    return;
  }
  if (::rename(tmp.path.c_str(), target.c_str()) != 0) {
    const int error = errno;
    discard(tmp);
    cannot_write(target, error);
  }
  release_slot(tmp.slot);
}

void write_text_atomically(const fs::path& target, const std::string& text) {
  write_atomically(target, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(target.string() + ": cannot write: permission denied or bad path");
    out.write(text.data(), std::streamsize(text.size()));
    out.close();
    if (!out) throw InputError(target.string() + ": cannot write: disk full or I/O error");
  });
}

}  // namespace lw
