// Atomic file replacement: write everything to a temporary file beside the target, then
// rename it over the target. A failure at any point removes the temporary file and leaves
// an existing target untouched, so readers never see a half-written output.
#pragma once
#include <functional>
#include <string>

namespace gt::io {

// Temporary name beside `path` that keeps the real extension (so format-by-extension
// writers such as OpenImageIO still pick the right format): "dir/.name.tmp-<pid>-<n>.ext".
std::string temporarySibling(const std::string& path);

// Throws IoError if the directory that would hold `path` does not exist.
void requireParentDirectory(const std::string& path);

// Calls write(tempPath), then renames tempPath to path. If write throws or rename fails,
// the temporary file is removed and an IoError naming `path` is thrown.
void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write);

// For a signal handler that is about to _exit: unlinks the temporary files of writes in
// flight (async-signal-safe: unlink on paths registered in a fixed table), so an
// interrupted process leaves neither a half-written output nor a stray temporary.
void removeTemporariesInFlight() noexcept;

// Writes a text file (CSV, JSON) atomically.
void writeTextFile(const std::string& path, const std::string& contents);

}  // namespace gt::io
