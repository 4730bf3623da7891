// lvstab — the JSON document of a modal analysis (lvstab/report/modes_json.h).
#include "lvstab/report/modes_json.h"

#include <vector>

#include "lvstab/report/json.h"

namespace lvstab::report {

using nlohmann::json;

json modesJson(const structure::StructuralModel& model, const structure::ModalResult& modes,
               const MatrixXd* shapes) {
  json out;
  out["dofs"] = model.size();
  out["method"] = structure::toString(modes.method_used);
  out["outcome"] = statusJson(modes.outcome());
  out["modes"] = json::array();
  if (shapes != nullptr) {
    out["dof_labels"] = model.dofLabels();
    out["shape_normalization"] = "mass: Phi^T M Phi = I (kg^-1/2); largest entry positive";
  }
  for (Eigen::Index k = 0; k < modes.size(); ++k) {
    json mode = {{"index", k + 1},
                 {"frequency_hz", modes.frequency_hz(k)},
                 {"omega_rad_s", modes.omega_rad_s(k)},
                 {"generalized_mass", modes.generalized_mass_kg(k)},
                 {"rigid", static_cast<bool>(modes.rigid[static_cast<std::size_t>(k)])}};
    if (shapes != nullptr) {
      const VectorXd column = shapes->col(k);
      mode["shape"] = std::vector<double>(column.data(), column.data() + column.size());
    }
    out["modes"].push_back(mode);
  }
  return out;
}

}  // namespace lvstab::report
