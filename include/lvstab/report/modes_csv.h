// lvstab — the mode shapes of `lvstab modes --csv`.
#pragma once

#include <string>

#include "lvstab/core/eigen_types.h"
#include "lvstab/structure/structural_model.h"

namespace lvstab::report {

/// One row per DOF (its label), one column per mode (`mode_k [kg^-1/2]`, mass-normalised
/// shapes as given).
std::string modeShapesCsv(const structure::StructuralModel& model, const MatrixXd& shapes);

}  // namespace lvstab::report
