#pragma once
// Writing result files atomically: readers see the old file or the complete new one,
// never a half-written one, even if the process is killed mid-write.
#include <filesystem>
#include <string_view>

namespace rcnav {

// Writes `contents` to a temporary file beside `path`, flushes it, and renames it over
// `path`. Throws IoError naming the path.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

// Appends one line (a '\n' is added) and flushes it to disk before returning, for JSONL
// logs of finished sweep points. A torn last line (from a kill) is ignored by readers.
void append_line_durably(const std::filesystem::path& path, std::string_view line);

}  // namespace rcnav
