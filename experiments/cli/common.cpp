#include "common.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <system_error>

#include <fmt/format.h>

#include "rcnav/kernels/atomic_file.hpp"

namespace rcnav::cli {

namespace fs = std::filesystem;

namespace {

// Library messages start with the file name ("U.npy: truncated ..."); the CLI puts the
// argument and the file first, so drop the repeated name.
std::string without_path(std::string message, const std::string& path) {
  const std::string prefix = path + ": ";
  if (message.rfind(prefix, 0) == 0) return message.substr(prefix.size());
  const std::string inner = " " + path + ":";
  if (const auto at = message.find(inner); at != std::string::npos) message.replace(at, inner.size(), ":");
  return message;
}

// Temporary files ".<name>.tmp-<pid>-<k>" beside `path` whose process is gone (killed while it
// wrote, so it could not remove them) are deleted before a new write of `path`.
void remove_stale_temporaries(const std::string& path) {
  const fs::path p(path);
  const fs::path folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const std::string prefix = "." + p.filename().string() + ".tmp-";
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const auto dash = rest.find('-');
    if (dash == std::string::npos || dash == 0) continue;
    char* stop = nullptr;
    const long pid = std::strtol(rest.c_str(), &stop, 10);
    if (stop != rest.c_str() + dash || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove(it->path(), ignored);
    }
  }
}

}  // namespace

ArgumentError::ArgumentError(const std::string& argument, const std::string& value, const std::string& reason)
    : InvalidArgument(argument + (value.empty() ? "" : " " + value) + ": " + reason) {}

namespace {

// Runs load(path) with every file failure (missing, unreadable, malformed) turned into an
// ArgumentError naming the argument and the path.
template <class Load>
auto load_argument(const std::string& argument, const std::string& path, Load&& load) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ArgumentError(argument, path, "no such file");
  try {
    return load(path);
  } catch (const InvalidArgument& e) {
    throw ArgumentError(argument, path, without_path(e.what(), path));
  } catch (const IoError& e) {
    throw ArgumentError(argument, path, without_path(e.what(), path));
  }
}

}  // namespace

npy::Array load_array(const std::string& argument, const std::string& path) {
  npy::Array a = load_argument(argument, path, [](const std::string& p) { return npy::load(p); });
  try {
    npy::require_finite(a, "#");
  } catch (const InvalidArgument& e) {
    throw ArgumentError(argument, path, std::string(e.what()).substr(3));  // drop "#: "
  }
  return a;
}

MatrixXd load_matrix_argument(const std::string& argument, const std::string& path) {
  MatrixXd m = load_argument(argument, path, [](const std::string& p) { return npy::load_matrix(p); });
  if (!m.allFinite()) {
    for (Index r = 0; r < m.rows(); ++r)  // the first in C order, as load_array names it
      for (Index c = 0; c < m.cols(); ++c)
        if (!std::isfinite(m(r, c)))
          throw ArgumentError(argument, path,
                              fmt::format("non-finite value {} at index [{}, {}] of a {} x {} matrix", m(r, c), r, c,
                                          m.rows(), m.cols()));
  }
  return m;
}

std::string shape_of(const npy::Array& a) { return npy::shape_string(a.shape); }

MatrixXd matrix_argument(const std::string& argument, const std::string& path, const npy::Array& a) {
  if (a.shape.size() != 2)
    throw ArgumentError(argument, path, "expected a 2-D matrix, got shape " + shape_of(a));
  return npy::to_matrix(a, path);
}

std::optional<VectorXd> as_vector(const npy::Array& a) {
  const bool is_vector = a.shape.size() == 1 || (a.shape.size() == 2 && (a.shape[0] == 1 || a.shape[1] == 1));
  if (!is_vector) return std::nullopt;
  return Eigen::Map<const VectorXd>(a.data.data(), static_cast<Index>(a.data.size()));
}

Sequences sequences_argument(const std::string& argument, const std::string& path, const npy::Array& a) {
  Sequences s;
  if (a.shape.size() == 1 || a.shape.size() == 2) {
    s.items.push_back(npy::to_matrix(a, path));
  } else if (a.shape.size() == 3) {
    s.batched = true;
    const auto B = a.shape[0], T = a.shape[1], n = a.shape[2];
    s.items.reserve(B);
    for (std::size_t b = 0; b < B; ++b)
      s.items.push_back(Eigen::Map<const RowMajorMatrixX<double>>(a.data.data() + b * T * n, static_cast<Index>(T),
                                                                  static_cast<Index>(n)));
    if (B == 0) throw ArgumentError(argument, path, "shape " + shape_of(a) + " holds no sequence");
  } else {
    throw ArgumentError(argument, path, "expected (T, n) or (B, T, n), got shape " + shape_of(a));
  }
  return s;
}

MatrixXd stack_rows(const Sequences& s) {
  if (s.items.size() == 1) return s.items.front();
  MatrixXd out(s.length() * static_cast<Index>(s.items.size()), s.width());
  for (std::size_t b = 0; b < s.items.size(); ++b) out.middleRows(static_cast<Index>(b) * s.length(), s.length()) = s.items[b];
  return out;
}

npy::Array sequences_to_array(const std::vector<MatrixXd>& items, bool batched) {
  if (!batched) return npy::from_matrix(items.front());
  const std::size_t B = items.size();
  const auto T = static_cast<std::size_t>(items.front().rows()), n = static_cast<std::size_t>(items.front().cols());
  npy::Array a;
  a.shape = {B, T, n};
  a.data.resize(B * T * n);
  for (std::size_t b = 0; b < B; ++b)
    Eigen::Map<RowMajorMatrixX<double>>(a.data.data() + b * T * n, static_cast<Index>(T), static_cast<Index>(n)) =
        items[b];
  return a;
}

std::optional<double> parse_number(const std::string& text) {
  double v = 0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars does not take a '+' sign
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (begin == end || ec != std::errc() || ptr != end) return std::nullopt;
  return v;
}

std::string number_text(double v) {
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return ec == std::errc() ? std::string(buffer, ptr) : std::string("?");
}

void require_output_folder(const std::string& argument, const std::string& path) {
  const fs::path p(path);
  if (p.filename().empty()) throw ArgumentError(argument, path, "is not a file name");
  const fs::path folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw ArgumentError(argument, path, "folder " + folder.string() + " does not exist");
  if (fs::is_directory(p, ec)) throw ArgumentError(argument, path, "is a folder");
}

void require_model_folder(const std::string& argument, const std::string& dir) {
  std::error_code ec;
  fs::path p(dir);
  if (fs::exists(p, ec) && !fs::is_directory(p, ec)) throw ArgumentError(argument, dir, "is a file, not a folder");
  for (p = p.parent_path(); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
  }
  if (!p.empty() && !fs::is_directory(p, ec)) throw ArgumentError(argument, dir, p.string() + " is not a folder");
}

void require_memory(const std::string& argument, const std::string& value, double bytes, const std::string& what) {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  const double have = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
  if (have > 0 && bytes > have)
    throw ArgumentError(argument, value,
                        fmt::format("{} need about {:.3g} GB, more than this machine's {:.3g} GB of memory", what,
                                    bytes / 1e9, have / 1e9));
}

CLI::Validator non_negative_integer() {
  return CLI::Validator(
      [](std::string& text) {
        return !text.empty() && text.front() == '-' ? std::string("must be >= 0, got ") + text : std::string();
      },
      "UINT");
}

void save_array(const std::string& argument, const std::string& path, const npy::Array& a) {
  remove_stale_temporaries(path);
  try {
    npy::save(path, a);
  } catch (const IoError& e) {
    throw ArgumentError(argument, path, without_path(e.what(), path));
  }
}

void save_matrix_argument(const std::string& argument, const std::string& path, const MatrixXd& m) {
  remove_stale_temporaries(path);
  try {
    npy::save_matrix(path, m);
  } catch (const IoError& e) {
    throw ArgumentError(argument, path, without_path(e.what(), path));
  }
}

npy::Array vector_array(const VectorXd& v) {
  npy::Array a;
  a.shape = {static_cast<std::size_t>(v.size())};
  a.data.assign(v.data(), v.data() + v.size());
  return a;
}

void save_model_parts(const std::string& argument, const std::string& dir,
                      const std::vector<std::pair<std::string, npy::Array>>& parts) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec)) throw ArgumentError(argument, dir, "cannot create the folder");
  for (const auto& [name, array] : parts) save_array(argument, (fs::path(dir) / (name + ".npy")).string(), array);
}

}  // namespace rcnav::cli
