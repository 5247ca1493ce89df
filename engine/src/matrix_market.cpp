// Matrix Market files (NIST text format) for sparse weight matrices, and the .npy/.mtx choice.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "rcnav/engine/model_io.hpp"
#include "rcnav/kernels/atomic_file.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/npy.hpp"

namespace rcnav::engine {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// A line of the file as a message may show it: control and non-ASCII bytes as \xNN, at most
// 60 characters (a binary file has no line breaks).
std::string printable(const std::string& line) {
  std::string out;
  for (unsigned char c : line.substr(0, 60)) out += c >= 0x20 && c < 0x7f ? std::string(1, static_cast<char>(c)) : fmt::format("\\x{:02x}", c);
  return line.size() > 60 ? out + "..." : out;
}

}  // namespace

void save_matrix_market(const std::filesystem::path& path, const Eigen::SparseMatrix<double>& m) {
  std::string out = "%%MatrixMarket matrix coordinate real general\n% written by rcnav\n";
  out += fmt::format("{} {} {}\n", m.rows(), m.cols(), m.nonZeros());
  for (Index c = 0; c < m.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(m, c); it; ++it)
      out += fmt::format("{} {} {}\n", it.row() + 1, it.col() + 1, it.value());  // shortest exact
  write_file_atomically(path, out);
}

Eigen::SparseMatrix<double> load_matrix_market(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw IoError(fmt::format("{}: cannot open for reading", path.string()));
  const std::string where = path.string();
  std::string line;
  if (!std::getline(in, line))
    throw InvalidArgument(fmt::format("{}: empty file, expected a %%MatrixMarket header", where));
  std::istringstream header(line);
  std::string banner, object, format, field, symmetry;
  header >> banner >> object >> format >> field >> symmetry;
  format = lower(format);
  field = lower(field);
  symmetry = lower(symmetry);
  if (banner != "%%MatrixMarket" || lower(object) != "matrix")
    throw InvalidArgument(fmt::format("{}: line 1: not a %%MatrixMarket matrix header", where));
  const bool coordinate = format == "coordinate";
  if (!coordinate && format != "array")
    throw InvalidArgument(fmt::format("{}: format '{}' is not coordinate or array", where, printable(format)));
  if (field != "real" && field != "integer" && field != "double" && !(coordinate && field == "pattern"))
    throw InvalidArgument(fmt::format("{}: field '{}' is not supported (real, integer{})", where,
                                      printable(field), coordinate ? ", pattern" : ""));
  const bool symmetric = symmetry == "symmetric";
  if (!symmetric && symmetry != "general")
    throw InvalidArgument(fmt::format("{}: symmetry '{}' is not general or symmetric", where, printable(symmetry)));

  Index line_no = 1;
  auto next_data_line = [&](std::string& l) {
    while (std::getline(in, l)) {
      ++line_no;
      const auto first = l.find_first_not_of(" \t\r");
      if (first == std::string::npos || l[first] == '%') continue;
      return true;
    }
    return false;
  };
  if (!next_data_line(line)) throw InvalidArgument(fmt::format("{}: missing size line", where));
  std::istringstream size_line(line);
  long long rows = -1, cols = -1, entries = -1;
  size_line >> rows >> cols;
  if (coordinate) size_line >> entries;
  if (!size_line || rows < 0 || cols < 0 || (coordinate && entries < 0))
    throw InvalidArgument(fmt::format("{}: line {}: bad size line '{}'", where, line_no, printable(line)));
  // Refused before anything is allocated: sparse indices are 32-bit, an entry takes at least
  // 4 bytes of the file ("1 1\n") and an array value 2 ("1\n").
  constexpr long long max_dim = std::numeric_limits<int>::max();
  if (rows > max_dim || cols > max_dim)
    throw InvalidArgument(fmt::format("{}: line {}: {} x {} exceeds the largest dimension {}", where, line_no, rows,
                                      cols, max_dim));
  std::error_code ec;
  const auto file_bytes = static_cast<double>(std::filesystem::file_size(path, ec));
  const double cells = static_cast<double>(rows) * static_cast<double>(cols);
  if (coordinate && static_cast<double>(entries) > cells)
    throw InvalidArgument(fmt::format("{}: line {}: {} entries do not fit in {} x {}", where, line_no, entries, rows,
                                      cols));
  const double needed = coordinate ? 4.0 * static_cast<double>(entries) : 2.0 * (symmetric ? cells / 2 : cells);
  if (!ec && needed > file_bytes)
    throw InvalidArgument(fmt::format("{}: line {}: {} {} announced, but the file has only {} bytes", where, line_no,
                                      coordinate ? entries : rows * cols, coordinate ? "entries" : "values",
                                      static_cast<long long>(file_bytes)));

  std::vector<Eigen::Triplet<double>> triplets;
  if (coordinate) {
    triplets.reserve(static_cast<std::size_t>(symmetric ? 2 * entries : entries));
    for (long long e = 0; e < entries; ++e) {
      if (!next_data_line(line))
        throw InvalidArgument(fmt::format("{}: {} entries announced, {} found", where, entries, e));
      std::istringstream entry(line);
      long long i = 0, j = 0;
      double v = 1.0;
      entry >> i >> j;
      if (field != "pattern") entry >> v;
      if (!entry || i < 1 || i > rows || j < 1 || j > cols)
        throw InvalidArgument(fmt::format("{}: line {}: bad entry '{}'", where, line_no, printable(line)));
      triplets.emplace_back(static_cast<int>(i - 1), static_cast<int>(j - 1), v);
      if (symmetric && i != j) triplets.emplace_back(static_cast<int>(j - 1), static_cast<int>(i - 1), v);
    }
  } else {
    // Dense column-major values (the lower triangle only when symmetric).
    for (long long j = 0; j < cols; ++j)
      for (long long i = symmetric ? j : 0; i < rows; ++i) {
        if (!next_data_line(line))
          throw InvalidArgument(fmt::format("{}: array data ends early at line {}", where, line_no));
        std::istringstream entry(line);
        double v = 0.0;
        entry >> v;
        if (!entry) throw InvalidArgument(fmt::format("{}: line {}: bad value '{}'", where, line_no, printable(line)));
        if (v == 0.0) continue;
        triplets.emplace_back(static_cast<int>(i), static_cast<int>(j), v);
        if (symmetric && i != j) triplets.emplace_back(static_cast<int>(j), static_cast<int>(i), v);
      }
  }
  Eigen::SparseMatrix<double> m(static_cast<Index>(rows), static_cast<Index>(cols));
  m.setFromTriplets(triplets.begin(), triplets.end());
  return m;
}

kernels::ReservoirMatrix<double> load_weight_matrix(const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".npy") {
    const MatrixXd m = npy::load_matrix(path);
    if (!m.allFinite()) throw InvalidArgument(fmt::format("{}: contains NaN or Inf", path.string()));
    return kernels::ReservoirMatrix<double>::from_dense(m);
  }
  if (ext == ".mtx") {
    const Eigen::SparseMatrix<double> m = load_matrix_market(path);
    for (Index c = 0; c < m.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(m, c); it; ++it)
        if (!std::isfinite(it.value()))
          throw InvalidArgument(fmt::format("{}: contains NaN or Inf", path.string()));
    return kernels::ReservoirMatrix<double>::from_sparse(m);
  }
  throw InvalidArgument(fmt::format("{}: weight files must be .npy or .mtx", path.string()));
}

}  // namespace rcnav::engine
