#pragma once
// Checks and messages shared by ridge_solve and RidgePath.
#include <string>
#include <vector>

#include "rcnav/kernels/ridge.hpp"

namespace rcnav::kernels::detail {

// A double for a message ("%.6g").
std::string format_number(double v);

// A Gram accumulator that can be solved: features >= 1, samples >= 1, finite sums.
void require_solvable(const GramAccumulator& gram, const char* who);

// Throws InvalidArgument unless lambda is finite and >= 0.
void require_lambda(double lambda, const char* who);

// Sorted, duplicate-free unpenalised indices (validated against features).
std::vector<Index> unpenalized_set(std::vector<Index> unpenalized, Index features, const char* who);

// The NumericalError message for a singular system; `column` ("column 501, the bias,") names
// the dependent column, or is empty.
std::string singular_message(double lambda, const std::string& column);

// Prints `message` on stderr the first time it is called in this process, then never again.
void warn_once(const std::string& message);

// B <- (L L')^-1 B for the Cholesky factor L in the lower triangle of `factor`.
void cholesky_solve_in_place(const MatrixXd& factor, MatrixXd& B);

// Minimum-norm solution pinv(A) B of a symmetric positive semi-definite system, by a
// symmetric eigendecomposition; eigenvalues <= kSingularTolerance * the largest count as
// zero. A is consumed. Returns the numerical rank through `rank`.
MatrixXd min_norm_solve(MatrixXd A, const MatrixXd& B, Index& rank);

}  // namespace rcnav::kernels::detail
