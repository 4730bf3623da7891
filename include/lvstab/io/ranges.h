// lvstab — the valid and plausible range of every scalar of a model file.
//
// One table per section (structure, propulsion, pogo, flight); each entry names a field by
// its path pattern, with its type, unit, valid range, plausible range and a description,
// which is enough to generate the docs tables and a JSON Schema of the model file.
//
// Every number read through io::NodeView is checked against the entry of its path:
//  * outside the valid range (or subnormal) is an input error;
//  * outside the plausible range is an input error too, unless the model file says
//    `allow_implausible: true` at its top level. Zero is plausible whenever it is valid
//    (a zero resistance, velocity or delay means "none").
//
// Path patterns: the field path with list indices written `[]` and the plane prefix of
// flight models (`flight.pitch.`, `flight.yaw.`) removed; `*` stands for any one key.
// A flight value given as a table {time: [...], value: [...]} is checked element by
// element against the entry of the field (values) and `flight.*time[]` (times).
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace lvstab::io {

enum class ValueType { kNumber, kInteger };

struct FieldRange {
  std::string_view path;  ///< path pattern, e.g. "structure.nodes[].mass"
  ValueType type = ValueType::kNumber;
  std::string_view unit;  ///< SI unit; "1" when dimensionless
  double valid_min = 0.0;
  double valid_max = 0.0;
  bool valid_min_exclusive = false;  ///< (valid_min, valid_max] instead of [valid_min, ...]
  double plausible_min = 0.0;
  double plausible_max = 0.0;
  std::string_view description;
};

/// The table of one top-level section.
struct SectionRanges {
  std::string_view section;
  std::span<const FieldRange> fields;
};

/// Every section's table.
std::span<const SectionRanges> allRanges();

/// The entry for a field path, or nullptr when no table lists it.
const FieldRange* findRange(std::string_view field_path);

/// A Markdown table of one section's ranges (for docs/<module>.md).
std::string rangesMarkdown(std::string_view section);

}  // namespace lvstab::io
