#pragma once
// Outputs are written to a temporary name beside the target and renamed when complete, so a
// failed run never leaves a half-written file behind.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

namespace hosm::app {

/// Calls write(stream) on "<path>.tmp-<pid>", then renames it to path. On any exception the
/// temporary is removed and the exception propagates. Creates the parent folder.
void write_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

/// A temporary path beside `path` for writers that need a file name (video encoders,
/// gnuplot); commit with std::filesystem::rename(temp, path).
[[nodiscard]] std::filesystem::path temporary_beside(const std::filesystem::path& path);

}  // namespace hosm::app
