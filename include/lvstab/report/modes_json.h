// lvstab — the JSON document of a modal analysis, written by `lvstab modes --json`.
#pragma once

#include <nlohmann/json.hpp>

#include "lvstab/core/eigen_types.h"
#include "lvstab/structure/modal_analysis.h"
#include "lvstab/structure/structural_model.h"

namespace lvstab::report {

/// {"dofs", "method", "outcome": {code, detail, message, usable}, "modes": [{"index",
/// "frequency_hz", "omega_rad_s", "generalized_mass", "rigid", ("shape")}], and with shapes
/// "dof_labels" and "shape_normalization"}. `shapes` (DOFs x modes, mass-normalised) or null.
nlohmann::json modesJson(const structure::StructuralModel& model,
                         const structure::ModalResult& modes, const MatrixXd* shapes);

}  // namespace lvstab::report
