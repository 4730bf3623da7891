// lvstab fit — the 2-norm condition number of a small dense matrix (not installed).
#pragma once

#include "lvstab/core/eigen_types.h"

namespace lvstab::fit::detail {

/// sigma_max / sigma_min of a square matrix from its singular values, computed by Householder
/// bidiagonalization and the eigenvalues (+/- sigma) of the Golub-Kahan tridiagonal matrix
/// (absolute accuracy eps sigma_max, as an SVD; ~10x cheaper than JacobiSVD at n = 23).
/// +inf when sigma_min is 0 (below 1e-300 sigma_max); 1 for an empty matrix.
double singularValueCondition(const MatrixXd& m);

}  // namespace lvstab::fit::detail
