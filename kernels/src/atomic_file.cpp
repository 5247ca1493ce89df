#include "rcnav/kernels/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "rcnav/kernels/error.hpp"

namespace rcnav {

namespace {

[[noreturn]] void io_fail(const std::string& action, const std::filesystem::path& path, int err) {
  throw IoError("cannot " + action + " " + path.string() + ": " + std::strerror(err));
}

// Writes all of `data`, retrying short writes and EINTR. Returns 0 or an errno value.
int write_all(int fd, std::string_view data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t w = ::write(fd, data.data() + done, data.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    done += static_cast<std::size_t>(w);
  }
  return 0;
}

// Makes a rename or a file creation in `dir` durable. Failure is not fatal for the caller's
// data (the file itself is already on disk), and some file systems refuse fsync on
// directories, so errors are ignored.
void sync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

std::filesystem::path temporary_beside(const std::filesystem::path& path) {
  // Unique within the process (counter) and between processes (pid); hidden, so a glob on
  // "*.npy" does not pick up a half-written file.
  static std::atomic<unsigned long> counter{0};
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on "." + std::string.
  std::string name(".");
  name += path.filename().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  name += '-';
  name += std::to_string(counter.fetch_add(1));
  return path.parent_path() / name;
}

// Removes the temporaries of `path` (".<name>.tmp-<pid>-<k>") that processes no longer
// running left behind (killed mid-write): they are never output, and a rerun that writes the
// same file would otherwise add one more each time. Files of a live pid (this process's, or a
// concurrent writer's) are left alone; errors are ignored (cleaning is a courtesy).
void remove_stale_temporaries(const std::filesystem::path& path) {
  std::string prefix(".");
  prefix += path.filename().string();
  prefix += ".tmp-";
  std::error_code ec;
  const std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
  std::filesystem::directory_iterator it(dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::size_t dash = name.find('-', prefix.size());
    if (dash == std::string::npos || dash == prefix.size()) continue;
    long pid = 0;
    bool digits = true;
    for (std::size_t i = prefix.size(); i < dash; ++i) {
      if (name[i] < '0' || name[i] > '9' || pid > 1000000000L) { digits = false; break; }
      pid = pid * 10 + (name[i] - '0');
    }
    if (!digits || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
    std::error_code remove_ec;
    std::filesystem::remove(it->path(), remove_ec);
  }
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  write_file_atomically(path, {contents});
}

void write_file_atomically(const std::filesystem::path& path, std::initializer_list<std::string_view> pieces) {
  AtomicFileWriter writer(path);
  for (const std::string_view piece : pieces) writer.write(piece);
  writer.commit();
}

AtomicFileWriter::AtomicFileWriter(const std::filesystem::path& path) : path_(path) {
  if (path.filename().empty()) throw IoError("cannot write " + path.string() + ": not a file name");
  remove_stale_temporaries(path);
  tmp_ = temporary_beside(path);
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd_ < 0) io_fail("write", path_, errno);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ < 0) return;  // committed (or never opened)
  ::close(fd_);
  ::unlink(tmp_.c_str());
}

void AtomicFileWriter::write(std::string_view piece) {
  if (fd_ < 0) throw IoError("cannot write " + path_.string() + ": the file is already committed");
  if (const int err = write_all(fd_, piece); err != 0) io_fail("write", path_, err);
}

void AtomicFileWriter::commit() {
  if (fd_ < 0) throw IoError("cannot write " + path_.string() + ": the file is already committed");
  int err = 0;
  if (::fsync(fd_) != 0) err = errno;
  if (::close(fd_) != 0 && err == 0) err = errno;
  fd_ = -1;
  if (err == 0 && ::rename(tmp_.c_str(), path_.c_str()) != 0) err = errno;
  if (err != 0) {
    ::unlink(tmp_.c_str());
    io_fail("write", path_, err);
  }
  sync_directory(path_.parent_path());
}

void append_line_durably(const std::filesystem::path& path, std::string_view line) {
  if (line.find('\n') != std::string_view::npos)
    throw InvalidArgument("append_line_durably: the line for " + path.string() + " contains a newline");
  // Open without O_CREAT first, to learn whether the file is new (its directory entry then
  // needs an fsync too).
  bool created = false;
  int fd = ::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
  if (fd < 0 && errno == ENOENT) {
    fd = ::open(path.c_str(), O_RDWR | O_APPEND | O_CREAT | O_CLOEXEC, 0666);
    created = fd >= 0;
  }
  if (fd < 0) io_fail("append to", path, errno);
  // A torn last line (a kill mid-write) must stay a line of its own, or the next record
  // would be glued to it and lost with it: start with '\n' unless the file ends with one.
  bool torn = false;
  if (!created) {
    struct stat st {};
    char last = '\n';
    if (::fstat(fd, &st) == 0 && st.st_size > 0 && ::pread(fd, &last, 1, st.st_size - 1) == 1) torn = last != '\n';
  }
  // One write() call with O_APPEND: concurrent appenders never interleave within a line.
  std::string buffer;
  buffer.reserve(line.size() + 2);
  if (torn) buffer.push_back('\n');
  buffer.append(line);
  buffer.push_back('\n');
  int err = write_all(fd, buffer);
  if (err == 0 && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) io_fail("append to", path, err);
  if (created) sync_directory(path.parent_path());
}

}  // namespace rcnav
