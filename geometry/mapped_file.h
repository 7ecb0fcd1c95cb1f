#pragma once
// Read-only file mappings that survive the file shrinking under them.
//
// A mapped file that another process truncates raises SIGBUS on the first access past its new
// end, which would kill the run. While a guarded mapping lives, a SIGBUS handler (installed on
// first use) that finds the faulting address inside it maps a page of zeros there, marks the
// mapping, and lets the reader carry on; the reader's owner then reports "the file shrank
// while it was read" (FileBytes in import_detail.h). A SIGBUS anywhere else keeps its default
// action. At most 64 guarded mappings live at once; more are mapped unguarded.
#include <cstddef>

namespace lw {

struct GuardedMapping {
  void* data = nullptr;  // nullptr: mmap failed (read the file instead)
  std::size_t size = 0;
  int slot = -1;         // in the handler's table; -1: unguarded
};

// Maps the first `size` bytes of `fd`, privately and read-only. `populate`: fault every page
// in now (MAP_POPULATE), which is fast for files in the page cache and wrong for sparse ones
// (a 20 GB file of holes would be pulled into memory).
GuardedMapping map_guarded(int fd, std::size_t size, bool populate);

// True once a read of the mapping faulted past the file's end (the file shrank).
bool mapping_shrank(const GuardedMapping& mapping);

void unmap_guarded(GuardedMapping& mapping);

}  // namespace lw
