// lvstab — the whole vehicle model: every section of a vehicle file, read and cross-checked.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "lvstab/flight/flight_model.h"
#include "lvstab/io/document.h"
#include "lvstab/propulsion/effective_mass.h"
#include "lvstab/propulsion/feed_system.h"
#include "lvstab/structure/structural_model.h"

namespace lvstab::model {

/// A vehicle file, read. Sections that the file does not have are empty.
struct Vehicle {
  std::string name;
  std::string description;
  std::optional<structure::StructuralModel> structure;
  std::optional<propulsion::FeedSystem> propulsion;
  /// The structural DOFs of the propulsion's tank, pump and chamber nodes (when the file has
  /// both a structure and a propulsion section).
  std::optional<propulsion::CouplingDofs> coupling_dofs;
  /// The effective-mass check of seed eq. 25 (when coupling_dofs is set); it passed, or
  /// loadVehicle would have thrown.
  std::optional<propulsion::EffectiveMassReport> effective_mass;
  std::optional<flight::FlightModel> flight;
  /// The parsed file, kept for readers of further sections (e.g. `pogo`).
  std::unique_ptr<io::Document> document;
};

/// Reads every section of a vehicle file and cross-checks them: propulsion nodes must be
/// structural DOFs, and the effective mass M_s - L_sp M_pq L_qs must be positive definite.
/// Throws io::ModelFileError listing every problem of the file (file:line:col: path: ...),
/// or ModelInconsistencyError for a physically inconsistent model.
Vehicle loadVehicle(const std::filesystem::path& path);

/// The same from text (for tests); `name` stands for the file name in messages.
Vehicle loadVehicleText(const std::string& text, const std::string& name);

/// A few lines summarising what the vehicle file contains (for `lvstab check`).
std::string summarize(const Vehicle& vehicle);

}  // namespace lvstab::model
