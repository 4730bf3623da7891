// lvstab — Eigen type aliases used at API boundaries.
#pragma once

#include <complex>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace lvstab {

using Complex = std::complex<double>;

using VectorXd = Eigen::VectorXd;
using MatrixXd = Eigen::MatrixXd;
using VectorXcd = Eigen::VectorXcd;
using MatrixXcd = Eigen::MatrixXcd;
using SparseMatrixd = Eigen::SparseMatrix<double>;

/// The POGO velocity impedance matrix R(s) is 4 x 2 (seed 000, eq. 8).
using Matrix42cd = Eigen::Matrix<Complex, 4, 2>;

}  // namespace lvstab
