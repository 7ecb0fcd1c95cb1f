#pragma once
// Every output is written to a temporary file beside the target and renamed over it at the
// end, so a failed or interrupted run never leaves a half-written file under the real name.
#include <filesystem>
#include <functional>
#include <string>

namespace lw {

// Calls write(temporary_path); on success renames it to `target`, on any exception removes it
// and rethrows. Throws InputError when the target's folder does not exist or is not writable.
// `extension` keeps the temporary's extension the same as the target's for writers (like
// OpenImageIO) that choose a format by extension.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write);

// Writes text to `target` atomically.
void write_text_atomically(const std::filesystem::path& target, const std::string& text);

}  // namespace lw
