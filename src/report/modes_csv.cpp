// lvstab — the mode shapes as CSV (lvstab/report/modes_csv.h).
#include "lvstab/report/modes_csv.h"

#include <utility>
#include <vector>

#include <fmt/format.h>

#include "lvstab/io/csv.h"

namespace lvstab::report {

std::string modeShapesCsv(const structure::StructuralModel& model, const MatrixXd& shapes) {
  std::vector<io::CsvColumn> columns = {{"dof", ""}};
  for (Eigen::Index k = 0; k < shapes.cols(); ++k) {
    columns.push_back({fmt::format("mode_{}", k + 1), "kg^-1/2"});
  }
  io::CsvWriter csv(std::move(columns));
  for (Eigen::Index i = 0; i < shapes.rows(); ++i) {
    csv.text(model.dofLabels()[static_cast<std::size_t>(i)]);
    for (Eigen::Index k = 0; k < shapes.cols(); ++k) csv.number(shapes(i, k));
    csv.endRow();
  }
  return csv.str();
}

}  // namespace lvstab::report
