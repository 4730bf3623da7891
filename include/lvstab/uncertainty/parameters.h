// lvstab uncertainty — the numeric parameters of a model file, addressed by field path.
//
// A ModelDocument is the parsed text of a vehicle file. It lists every numeric scalar with
// its field path (`structure.nodes[2].mass`, `propulsion.feedline[3].compliance`,
// `structure.damping.modal`) and builds the vehicle with some of them replaced (the text is
// re-emitted and read again by model::loadVehicleText, so every check of the reader applies):
//   const uncertainty::ModelDocument doc = uncertainty::ModelDocument::load("m.yaml");
//   const model::Vehicle v = doc.vehicleWith({{"structure.nodes[2].mass", 2600.0}});
// The `dispersions:` section, when the file has one, is not a parameter and is left out of
// the re-emitted text.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "lvstab/model/vehicle.h"

namespace lvstab::uncertainty {

/// A numeric scalar of the file.
struct Parameter {
  std::string path;
  double value = 0.0;
};

/// A value for a field path.
struct Assignment {
  std::string path;
  double value = 0.0;
};

class ModelDocument {
 public:
  /// Throws InputError when the file cannot be read or is not YAML/JSON.
  static ModelDocument load(const std::filesystem::path& path);
  /// `name` stands for the file name in messages.
  static ModelDocument fromText(const std::string& text, const std::string& name);

  [[nodiscard]] const std::string& name() const;
  /// Every numeric scalar outside `dispersions:`, in file order.
  [[nodiscard]] std::vector<Parameter> parameters() const;
  /// The value at a field path; InputError naming the path (and the file) when there is no
  /// numeric scalar there.
  [[nodiscard]] double value(const std::string& path) const;
  /// The model text (without `dispersions:`) with the assignments applied; InputError for an
  /// unknown path or a non-finite value.
  [[nodiscard]] std::string textWith(const std::vector<Assignment>& assignments) const;
  /// loadVehicleText(textWith(assignments)).
  [[nodiscard]] model::Vehicle vehicleWith(const std::vector<Assignment>& assignments) const;
  /// The `dispersions:` section re-emitted as YAML text ("" when there is none).
  [[nodiscard]] std::string dispersionsText() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace lvstab::uncertainty
