// lvstab — diagonal balancing of a dense matrix before an eigenvalue solve.
#pragma once

#include <Eigen/Core>

namespace lvstab {

/// Parlett–Reinsch balancing (radix 2, no permutation; LAPACK's dgebal with job 'S'):
/// replaces `a` by D^-1 a D, D = diag(d) with powers of two, so that the off-diagonal
/// 1-norms of each row and column are comparable. The eigenvalues are unchanged (a
/// similarity); an eigenvector v of the balanced matrix is D v of the original. Balancing
/// matters for matrices assembled from SI quantities whose entries span many decades.
/// Returns d.
Eigen::VectorXd balanceInPlace(Eigen::MatrixXd& a);

}  // namespace lvstab
