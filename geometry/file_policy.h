#pragma once
// What Linework may open, and where it may read and write.
//
// Every file it reads (meshes, MTL libraries, textures, glTF buffers and images, scene files,
// montage inputs) passes check_input_file first: it must exist and be a regular file after
// symlinks are followed, so /dev/zero, /dev/urandom, a FIFO or a socket, or a link to one, is
// refused with a message instead of hanging a reader that waits for the end of the file.
//
// By default files may be anywhere the user can reach: a scene's relative paths resolve against
// its folder, but "../x" and absolute paths are honoured, as in any renderer. A confined run
// (`--confine DIR`, confine_to) refuses any read or write outside the given folders, after
// symlinks and ".." are resolved; a batch farm rendering scene files from others should use it.
#include <filesystem>
#include <string>
#include <vector>

namespace lw {

// Empty when `path` may be read; otherwise why not: "file not found", "not a regular file (a
// folder)", "not a regular file (a device, FIFO or socket)", "outside the confined folders ...".
std::string input_file_problem(const std::filesystem::path& path);

// Throws InputError "PATH: WHAT: PROBLEM" (WHAT names the role: "texture", "glTF buffer")
// unless input_file_problem is empty.
void check_input_file(const std::filesystem::path& path, const std::string& what);

// From now on (process-wide: one run, one policy), reads and writes outside these folders are
// refused. Empty: anywhere. Folders are resolved (symlinks, "..") when set; they must exist.
void confine_to(const std::vector<std::filesystem::path>& folders);
const std::vector<std::filesystem::path>& confinement();

// Empty when the file (which may not exist yet: an output) lies inside the confinement, or
// there is none; otherwise the message.
std::string confinement_problem(const std::filesystem::path& path);

}  // namespace lw
