// lvstab — the structural and flight analyses of a whole vehicle (lvstab/model/analyses.h).
#include "lvstab/model/analyses.h"

#include <cmath>

#include <fmt/format.h>

#include "lvstab/core/error.h"

namespace lvstab::model {

namespace {
std::string fileName(const Vehicle& vehicle) {
  return vehicle.source.empty() ? std::string("the vehicle") : vehicle.source;
}
}  // namespace

structure::ModalResult structuralModes(const Vehicle& vehicle, double cutoff_hz) {
  if (!vehicle.structure) {
    throw InputError(fileName(vehicle) + ": the model has no 'structure' section");
  }
  structure::ModalOptions options;
  options.cutoff_frequency_hz = cutoff_hz;
  if (!std::isfinite(cutoff_hz) && vehicle.structure->size() > options.dense_hard_limit) {
    throw InputError(fmt::format(
        "{}: the structure has {} DOFs; computing all its modes needs O(n^3) work: give a "
        "cut-off frequency (--fmax HZ)",
        fileName(vehicle), vehicle.structure->size()));
  }
  return structure::computeModes(*vehicle.structure, options);
}

const flight::PlaneModel& flightPlane(const Vehicle& vehicle, const std::string& plane) {
  if (!vehicle.flight) {
    throw InputError(fileName(vehicle) + ": the model has no `flight` section");
  }
  if (plane.empty()) return vehicle.flight->planes.front();
  if (plane != "pitch" && plane != "yaw") {
    throw InputError(fmt::format("plane: expected pitch or yaw, found '{}'", plane));
  }
  const flight::PlaneModel* found =
      vehicle.flight->find(plane == "yaw" ? flight::Plane::kYaw : flight::Plane::kPitch);
  if (found == nullptr) {
    throw InputError(fmt::format("--plane {}: the model has no {} plane", plane, plane));
  }
  return *found;
}

}  // namespace lvstab::model
