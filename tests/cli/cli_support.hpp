#pragma once
// Helpers of the command-line tests: a temporary folder, running the built `rcnav`
// executable (RCNAV_EXE) with captured stdout/stderr, and .npy files in and out.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "rcnav/kernels/npy.hpp"
#include "rcnav/kernels/types.hpp"
#include "temp_paths.hpp"

namespace cli_test {

namespace fs = std::filesystem;

// A fresh folder per test case, removed at the end.
struct TempDir {
  fs::path path;
  TempDir() {
    path = rcnav::test::unique_temp_path("cli");
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string operator/(const std::string& name) const { return (path / name).string(); }
  // Files in the folder, for "no output file left behind" checks.
  std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path)) out.push_back(e.path().filename().string());
    return out;
  }
};

struct Result {
  int code = -1;
  std::string out, err;
};

inline std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Runs `rcnav <args>` (args are passed to the shell as written: keep paths free of spaces).
inline Result run_rcnav(const TempDir& dir, const std::string& args) {
  const std::string out = dir / ".stdout", err = dir / ".stderr";
  const std::string command = std::string(RCNAV_EXE) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// The number after "key: " in "key: value" lines (NaN when absent).
inline double value_of(const std::string& text, const std::string& key) {
  const auto at = text.find(key + ": ");
  if (at == std::string::npos) return std::nan("");
  return std::stod(text.substr(at + key.size() + 2));
}

// Lines of text (without the trailing empty one).
inline int line_count(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

inline void save(const std::string& path, const rcnav::MatrixXd& m) { rcnav::npy::save_matrix(path, m); }
inline void save(const std::string& path, const rcnav::npy::Array& a) { rcnav::npy::save(path, a); }
inline rcnav::MatrixXd load(const std::string& path) { return rcnav::npy::load_matrix(path); }

// (B, T, n) array from B matrices of T x n.
inline rcnav::npy::Array stack3(const std::vector<rcnav::MatrixXd>& items) {
  rcnav::npy::Array a;
  const auto T = static_cast<std::size_t>(items.front().rows()), n = static_cast<std::size_t>(items.front().cols());
  a.shape = {items.size(), T, n};
  for (const auto& m : items)
    for (rcnav::Index t = 0; t < m.rows(); ++t)
      for (rcnav::Index j = 0; j < m.cols(); ++j) a.data.push_back(m(t, j));
  return a;
}

// Sequence b of a (B, T, n) array, as T x n.
inline rcnav::MatrixXd slice3(const rcnav::npy::Array& a, std::size_t b) {
  const auto T = a.shape[1], n = a.shape[2];
  rcnav::MatrixXd m(static_cast<rcnav::Index>(T), static_cast<rcnav::Index>(n));
  for (std::size_t t = 0; t < T; ++t)
    for (std::size_t j = 0; j < n; ++j) m(static_cast<rcnav::Index>(t), static_cast<rcnav::Index>(j)) = a.data[(b * T + t) * n + j];
  return m;
}

// A matrix of "random-looking" entries in [-scale, scale] from a fixed hash of (i, j, salt):
// deterministic, full rank, no RNG needed.
inline rcnav::MatrixXd pattern(rcnav::Index rows, rcnav::Index cols, double scale, int salt = 0) {
  rcnav::MatrixXd m(rows, cols);
  for (rcnav::Index i = 0; i < rows; ++i)
    for (rcnav::Index j = 0; j < cols; ++j) {
      const double h = std::sin(12.9898 * static_cast<double>(i) + 78.233 * static_cast<double>(j) + 37.719 * salt) * 43758.5453;
      m(i, j) = scale * (2.0 * (h - std::floor(h)) - 1.0);
    }
  return m;
}

}  // namespace cli_test
