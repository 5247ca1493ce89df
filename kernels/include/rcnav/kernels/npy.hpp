#pragma once
// NumPy .npy files (format versions 1.0-3.0), the array format of rcnav's files.
// Reading accepts little-endian f8, f4, i8, i4, i2, i1, u1, b1 in C or Fortran order and
// converts to double; writing produces '<f8' (or '<f4'), C order, atomically.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "rcnav/kernels/types.hpp"

namespace rcnav::npy {

struct Array {
  std::vector<std::size_t> shape;  // e.g. {T, n} or {B, T, n}
  std::vector<double> data;        // C order (last index fastest)
  std::size_t size() const noexcept;
};

// Throws IoError (missing/unreadable file) or InvalidArgument (malformed header, unsupported
// dtype, truncated data), naming the path.
Array load(const std::filesystem::path& path);
// 1-D arrays become n x 1; 0-D arrays 1 x 1; 3-D or more -> InvalidArgument.
MatrixXd load_matrix(const std::filesystem::path& path);

// Writes atomically (temporary file in the same folder, then rename).
void save(const std::filesystem::path& path, const Array& array);
void save_matrix(const std::filesystem::path& path, const Eigen::Ref<const MatrixXd>& m);
void save_vector(const std::filesystem::path& path, const Eigen::Ref<const VectorXd>& v);  // 1-D
// Rejects arrays holding NaN or Inf with InvalidArgument naming `what` (e.g. "--u").
void require_finite(const Array& array, const std::string& what);

}  // namespace rcnav::npy
