#pragma once
// Every output file is written to <path>.tmp and renamed over <path>, so a killed run leaves
// either the old file or the new one, never half of one.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

namespace rall::base {

// Creates the parent folders, writes `content` to <path>.tmp and renames it to `path`.
// Throws std::runtime_error naming the file when it cannot be written.
void write_text_atomically(const std::filesystem::path& path, const std::string& content);
// A copy of `from`, made the same way.
void copy_file_atomically(const std::filesystem::path& from, const std::filesystem::path& to);
// The same for content streamed by `write` (binary files: model weights, arrays).
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write);

}  // namespace rall::base
