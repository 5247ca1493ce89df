#pragma once
// Shared pieces of the rcnav subcommands: the error type every user mistake becomes, loading
// and checking of .npy arguments, and atomic saving of results.
//
// Error contract of the command line (docs/cli.md): one line on stderr,
//   rcnav <cmd>: error: <argument> <value>: <reason>
// and exit code 2 for bad input or files, 3 for numerical failures.
#include <CLI/CLI.hpp>

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/npy.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 2;      // bad arguments, bad or missing files
inline constexpr int kExitNumerical = 3;  // e.g. singular X'X with --ridge 0
inline constexpr int kExitInternal = 1;   // anything else (a bug)

// A mistake in one argument. what() is "<argument> <value>: <reason>".
class ArgumentError : public InvalidArgument {
 public:
  ArgumentError(const std::string& argument, const std::string& value, const std::string& reason);
};

// A subcommand: its CLI11 app (options bound to a state object it owns) and the action to
// run once the command line has been parsed.
struct Command {
  CLI::App* app = nullptr;
  std::function<void()> run;
};

// The subcommands, one file each.
Command add_harvest(CLI::App& root);
Command add_train(CLI::App& root);
Command add_sfa(CLI::App& root);
Command add_ica(CLI::App& root);
Command add_predict(CLI::App& root);
Command add_resample(CLI::App& root);
Command add_info(CLI::App& root);
Command add_demo(CLI::App& root);
Command add_dataset(CLI::App& root);

// --- loading arguments ---------------------------------------------------------------

// Loads an .npy argument; every failure (missing file, malformed file, NaN/Inf) becomes an
// ArgumentError naming `argument` and `path`.
npy::Array load_array(const std::string& argument, const std::string& path);

// The same for a 1-D or 2-D array loaded straight into a column-major matrix (converted while
// it is read, so a large C-order file is never held twice). 3-D -> ArgumentError.
MatrixXd load_matrix_argument(const std::string& argument, const std::string& path);

// Shape as numpy prints it, e.g. "(2, 3)".
std::string shape_of(const npy::Array& a);

// A weight matrix: must be 2-D. Rows/cols are checked by the caller.
MatrixXd matrix_argument(const std::string& argument, const std::string& path, const npy::Array& a);

// A vector of n values given as (n,), (n, 1) or (1, n).
std::optional<VectorXd> as_vector(const npy::Array& a);

// Time series: (T, n) -> one sequence, (B, T, n) -> B sequences, (T,) -> one sequence (T, 1).
struct Sequences {
  std::vector<MatrixXd> items;  // each T x n
  bool batched = false;         // given as 3-D
  Index length() const { return items.empty() ? 0 : items.front().rows(); }
  Index width() const { return items.empty() ? 0 : items.front().cols(); }
};
Sequences sequences_argument(const std::string& argument, const std::string& path, const npy::Array& a);

// Stacks sequences along time (for training on several sequences).
MatrixXd stack_rows(const Sequences& s);

// (B, T, n) array from B matrices of T x n, or (T, n) when !batched.
npy::Array sequences_to_array(const std::vector<MatrixXd>& items, bool batched);

// --- numbers ---------------------------------------------------------------------------

// Parses the whole text as a double ("nan" and "inf" included: callers check ranges);
// nullopt when it is not a number.
std::optional<double> parse_number(const std::string& text);
// Formats a double so that it reads back exactly (shortest round-trip form).
std::string number_text(double v);

// --- outputs ---------------------------------------------------------------------------

// Fails early (before any work) when the folder of an output path does not exist.
void require_output_folder(const std::string& argument, const std::string& path);
// Fails early when a model folder cannot be made: a file is in the way, or the nearest
// existing folder above it is not a folder.
void require_model_folder(const std::string& argument, const std::string& dir);
// Refuses, before allocating, a result of `bytes` that would not fit in this machine's memory:
// ArgumentError "<argument> <value>: <what> need about X GB, more than this machine's Y GB".
void require_memory(const std::string& argument, const std::string& value, double bytes, const std::string& what);
// A CLI11 check for unsigned integers: CLI11 would wrap "-1" to 2^64 - 1.
CLI::Validator non_negative_integer();
// Writes atomically; IoError becomes an ArgumentError naming the argument.
void save_array(const std::string& argument, const std::string& path, const npy::Array& a);
// The same for a matrix, streamed to the file in blocks of rows (no C-order copy in memory).
void save_matrix_argument(const std::string& argument, const std::string& path, const MatrixXd& m);
// A 1-D array of shape (n,).
npy::Array vector_array(const VectorXd& v);
// Writes named .npy parts of a model into folder `dir` (created if missing), e.g.
// {{"mean", vector_array(m)}, {"weights", npy::from_matrix(W)}} -> dir/mean.npy, dir/weights.npy.
void save_model_parts(const std::string& argument, const std::string& dir,
                      const std::vector<std::pair<std::string, npy::Array>>& parts);

}  // namespace rcnav::cli
