#pragma once
// Writing result files atomically: readers see the old file or the complete new one,
// never a half-written one, even if the process is killed mid-write.
#include <filesystem>
#include <initializer_list>
#include <string_view>

namespace rcnav {

// Writes `contents` to a temporary file beside `path` (hidden: ".<name>.tmp-<pid>-<k>"),
// fsyncs it, renames it over `path` and fsyncs the folder. Throws IoError naming the path;
// on failure the temporary file is removed and `path` is untouched. Temporaries of `path`
// left by processes that no longer run (a SIGKILL mid-write) are removed first.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);
// The same for contents given in pieces (written one after the other), so that a header and
// a large data block need not be copied into one buffer first.
void write_file_atomically(const std::filesystem::path& path, std::initializer_list<std::string_view> pieces);

// Streaming form, for files too large to build in memory first: write() pieces, then
// commit(). Until commit() succeeds `path` is untouched; the destructor of an uncommitted
// writer (an exception, an early return) removes the temporary file.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::filesystem::path& path);  // IoError if it cannot create
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void write(std::string_view piece);  // IoError naming the path
  void commit();                       // fsync, rename over path, fsync the folder

 private:
  std::filesystem::path path_, tmp_;
  int fd_ = -1;
};

// Appends one line (a '\n' is added) and flushes it to disk before returning, for JSONL
// logs of finished sweep points. A torn last line (from a kill) is ignored by readers.
// The line is written with one write() on an O_APPEND descriptor, so concurrent appenders
// do not interleave. A line containing '\n' -> InvalidArgument; file errors -> IoError.
void append_line_durably(const std::filesystem::path& path, std::string_view line);

}  // namespace rcnav
