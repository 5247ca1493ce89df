#pragma once
// NumPy .npy files (format versions 1.0-3.0), the array format of rcnav's files.
// Reading accepts little-endian f8, f4, i8, i4, i2, i1, u8, u4, u2, u1, b1 in C or Fortran
// order and converts to double; writing produces '<f8' (or '<f4'), C order, atomically,
// with the header padded so that the data starts on a 64-byte boundary (as numpy does).
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rcnav/kernels/types.hpp"

namespace rcnav::npy {

struct Array {
  std::vector<std::size_t> shape;  // e.g. {T, n} or {B, T, n}; {} is a 0-D scalar
  std::vector<double> data;        // C order (last index fastest)
  std::size_t size() const noexcept;  // product of shape (1 for 0-D)
};

// Element type written to disk. Reading always converts to double.
enum class StoredType { Float64, Float32 };

// Throws IoError (missing/unreadable file) or InvalidArgument (malformed header, unsupported
// dtype, truncated data), naming the path.
Array load(const std::filesystem::path& path);
// 1-D arrays become n x 1; 0-D arrays 1 x 1; 3-D or more -> InvalidArgument.
MatrixXd load_matrix(const std::filesystem::path& path);

// Writes atomically (temporary file in the same folder, then rename).
// data.size() != product of shape -> InvalidArgument.
void save(const std::filesystem::path& path, const Array& array);
void save(const std::filesystem::path& path, const Array& array, StoredType type);
void save_matrix(const std::filesystem::path& path, const Eigen::Ref<const MatrixXd>& m);
void save_vector(const std::filesystem::path& path, const Eigen::Ref<const VectorXd>& v);  // 1-D
// Rejects arrays holding NaN or Inf with InvalidArgument naming `what` (e.g. "--u").
void require_finite(const Array& array, const std::string& what);

// In-memory forms of load and save (the bytes of a whole .npy file). `name` is used in error
// messages in place of the path.
Array decode(std::string_view bytes, const std::string& name);
std::string encode(const Array& array, StoredType type = StoredType::Float64);

// Conversions between Array (C order) and Eigen matrices (column-major).
// to_matrix: 1-D -> n x 1, 0-D -> 1 x 1, 2-D as is; 3-D or more -> InvalidArgument naming `name`.
MatrixXd to_matrix(const Array& array, const std::string& name);
Array from_matrix(const Eigen::Ref<const MatrixXd>& m);
// Rows [first, first + count) of a 1-D or 2-D array into `out` (resized to count x cols), for
// streaming a large C-order array through column-major kernels one block at a time. Rows
// outside the array -> InvalidArgument naming `name`.
void copy_rows(const Array& array, Index first, Index count, MatrixXd& out, const std::string& name);
// Writes m into rows [first, first + m.rows()) of a 1-D or 2-D array whose shape and data are
// already sized; a block that does not fit -> InvalidArgument.
void write_rows(const Eigen::Ref<const MatrixXd>& m, Array& array, Index first);

// "(2, 3)", "(5,)" or "()": a shape written as numpy prints it, for messages.
std::string shape_string(const std::vector<std::size_t>& shape);

}  // namespace rcnav::npy
