// lvstab — the JSON Schema (draft 2020-12) of the model file.
//
// Generated from the shape table (lvstab/io/model_keys.h: keys, kinds, required keys, choices,
// rules between keys, variants) and the range tables (lvstab/io/ranges.h: the valid range of
// every number as minimum/maximum/exclusiveMinimum, unit, plausible range and description
// in its title and description). Editors that read `# yaml-language-server: $schema=...`
// validate and complete model files with it (docs/schema.md); `lvstab schema` prints it and
// schema/lvstab-model.schema.json is its shipped copy.
//
// What a schema cannot say and the reader checks (docs/schema.md): cross-references (node ids,
// station names in `at`), the plausible ranges (they depend on allow_implausible), equal
// lengths of a table's time and value lists, order of stations and times, subnormal numbers,
// and the conditions on the last bar station.
#pragma once

#include <string>

namespace lvstab::io {

/// The schema as JSON text (two-space indent, ending with a newline).
std::string modelSchemaJson();

}  // namespace lvstab::io
