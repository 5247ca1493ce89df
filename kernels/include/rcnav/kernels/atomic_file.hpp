#pragma once
// Writing result files atomically: readers see the old file or the complete new one,
// never a half-written one, even if the process is killed mid-write.
#include <filesystem>
#include <initializer_list>
#include <string_view>

namespace rcnav {

// Writes `contents` to a temporary file beside `path` (hidden: ".<name>.tmp-<pid>-<k>"),
// fsyncs it, renames it over `path` and fsyncs the folder. Throws IoError naming the path;
// on failure the temporary file is removed and `path` is untouched.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);
// The same for contents given in pieces (written one after the other), so that a header and
// a large data block need not be copied into one buffer first.
void write_file_atomically(const std::filesystem::path& path, std::initializer_list<std::string_view> pieces);

// Appends one line (a '\n' is added) and flushes it to disk before returning, for JSONL
// logs of finished sweep points. A torn last line (from a kill) is ignored by readers.
// The line is written with one write() on an O_APPEND descriptor, so concurrent appenders
// do not interleave. A line containing '\n' -> InvalidArgument; file errors -> IoError.
void append_line_durably(const std::filesystem::path& path, std::string_view line);

}  // namespace rcnav
