#pragma once
// Every output is written to a temporary file beside the target and renamed over it at the
// end, so a failed or interrupted run never leaves a half-written file under the real name.
//
// Temporaries are named ".STEM.tmp-RANDOM.EXT" (12 random letters from getrandom) and created
// with O_CREAT | O_EXCL | O_NOFOLLOW: a file or symlink planted at the name, guessed or not,
// makes the creation fail and another name be drawn; it is never followed or overwritten.
// While a temporary lives its path sits in a fixed table that a SIGINT, SIGTERM or SIGHUP
// handler reads (async-signal-safe: no allocation, only unlink), removing every temporary
// before the signal's default action ends the process. SIGKILL cannot be caught: a killed run
// may leave ".STEM.tmp-*" files beside its outputs, never a partial file under a real name.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace lw {

// Calls write(temporary_path); on success renames it to `target` (or, inside an
// OutputTransaction, leaves the rename to its commit), on any exception removes it and
// rethrows. Throws InputError naming the target, never the temporary, when it cannot be
// written (see check_output_writable). The temporary keeps the target's extension, for
// writers (like OpenImageIO) that choose a format by extension.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write);

// Writes text to `target` atomically.
void write_text_atomically(const std::filesystem::path& target, const std::string& text);

// Throws InputError, naming the target, unless a file can be written there: its folder exists
// and is a folder, the target is not a folder, the temporary's name fits the file system's
// name limit, and a temporary can be created in the folder (read-only, full or unwritable
// folders fail here). Cheap: for checking every output before rendering.
void check_output_writable(const std::filesystem::path& target);

// All outputs written (by write_atomically, on this thread) while one lives are renamed only
// by commit(), one after another once every one is complete: a late failure (disk full on the
// third of three outputs) leaves the earlier targets as they were, not a mixed set. Without
// commit() (an exception) the destructor removes the temporaries.
class OutputTransaction {
 public:
  OutputTransaction();
  ~OutputTransaction();
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;
  void commit();

  struct Pending {
    std::filesystem::path temporary, target;
    int slot = -1;  // in the signal handler's table
  };
  void add(Pending pending);

 private:
  std::vector<Pending> pending_;
  OutputTransaction* outer_ = nullptr;
};

}  // namespace lw
