// lvstab — the JSON document of a rational fit (lvstab/report/fit_json.h).
#include "lvstab/report/fit_json.h"

#include "lvstab/report/json.h"

namespace lvstab::report {

using nlohmann::json;

json fitJson(const fit::RationalModel& model, const fit::VectorFitSummary& summary) {
  json poles = json::array();
  json residues = json::array();
  for (Eigen::Index n = 0; n < model.order(); ++n) {
    poles.push_back(complexToJson(model.poles[n]));
    json per_entry = json::array();
    const MatrixXcd& c = model.residues[static_cast<std::size_t>(n)];
    for (Eigen::Index e = 0; e < model.rows * model.cols; ++e) {
      per_entry.push_back(complexToJson(c(e / model.cols, e % model.cols)));
    }
    residues.push_back(per_entry);
  }
  json d = json::array();
  json e_terms = json::array();
  json entry_errors = json::array();
  for (Eigen::Index e = 0; e < model.rows * model.cols; ++e) {
    d.push_back(model.D(e / model.cols, e % model.cols));
    e_terms.push_back(model.E(e / model.cols, e % model.cols));
    entry_errors.push_back(summary.entry_relative_rms_error[e]);
  }
  return json{{"order", model.order()},
              {"outcome", statusJson(summary.outcome())},
              {"poles", poles},
              {"residues", residues},
              {"D", d},
              {"E", e_terms},
              {"rms_error", summary.rms_error},
              {"relative_rms_error", summary.relative_rms_error},
              {"worst_relative_error", summary.worst_relative_error},
              {"entry_relative_rms_error", entry_errors},
              {"iterations", summary.iterations},
              {"converged", summary.status == fit::VectorFitStatus::kConverged ||
                                summary.status == fit::VectorFitStatus::kToleranceNotReached},
              {"status", fit::toString(summary.status)},
              {"usable", summary.usable()},
              {"iteration", fit::toString(summary.iteration)},
              {"claimed_relative_error", summary.claimed_relative_error},
              {"evaluated_relative_error", summary.evaluated_relative_error},
              {"message", summary.message},
              {"residue_condition_number", summary.residue_condition_number},
              {"pole_condition_number", summary.pole_condition_number}};
}

}  // namespace lvstab::report
