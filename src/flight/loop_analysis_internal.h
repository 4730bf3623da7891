// lvstab flight — internal: stages of the loop analysis (loop_analysis.h) (not installed;
// src/flight and the tests only).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "lvstab/flight/equations.h"
#include "lvstab/flight/loop_analysis.h"

namespace lvstab::flight {

/// Eigenvalues of A (balanced first), sorted by frequency, with dominant state groups;
/// `groups` maps each state to a coordinate name (empty: the state name).
std::vector<Pole> computePoles(const Eigen::Ref<const Eigen::MatrixXd>& A,
                               const std::vector<std::string>& groups);

/// Clockwise encirclements of -1 by L over the Nyquist contour (indented to the right of
/// imaginary-axis poles), counted by adaptive phase tracking of 1 + L(eps + j omega).
int nyquistEncirclements(const StateSpace& loop_no_delay, double delay_s, double omega_max_rad_s);

}  // namespace lvstab::flight
