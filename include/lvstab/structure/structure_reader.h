// lvstab — reading the `structure` section of a vehicle model file.
//
//   structure:
//     nodes:   [{id: payload, mass: 3000.0}, ...]                    # lumped masses (kg)
//     springs: [{between: [payload, stage2_top], stiffness: 1.5e8}]  # axial springs (N/m)
//     bars:                              # a chain of axial bar elements, aft to forward
//       mass: consistent                 # or lumped (default consistent)
//       stations:                        # strictly increasing position (m, positive forward)
//         - {id: aft, position: 0.0, mass_per_length: 800.0, EA: 2.0e10, elements: 4}
//         - {id: tank_bottom, position: 5.0, mass_per_length: 900.0, EA: 2.0e10, mass: 500.0}
//         - {id: nose, position: 12.0}
//     matrices:                          # alternative to nodes/springs/bars
//       mass: M.mtx                      # Matrix Market files, paths relative to the model file
//       stiffness: K.mtx
//       damping: C.mtx                   # optional explicit damping matrix
//       dofs: [a, b, c]                  # one label per DOF
//     damping: {modal: 0.02}             # or {modal: [z1, z2, ...]} or
//                                        # {rayleigh: {alpha: 0.1, beta: 1.0e-4}}
//
// nodes, springs and bars combine into one model: the DOFs are the nodes (file order), then the
// bar stations and the intermediate element nodes by position. A station's mass_per_length (kg/m)
// and EA (N) hold from that station to the next (the last station has none); `elements: n`
// (default 1) divides that segment into n equal elements whose inner nodes are labelled
// `<id>+1` ... `<id>+(n-1)`; `mass` (kg, optional) is a lumped mass at the station. Springs may
// join any nodes and stations. `matrices` replaces nodes, springs and bars.
//
// `damping: {modal: [...]}` needs one ratio per elastic mode (n DOFs minus rigid modes), by
// ascending frequency. An explicit `matrices.damping` excludes `structure.damping`.
//
// Checks (each reported with its field path): unknown keys; non-positive mass, stiffness, EA or
// mass per length; duplicate ids; unknown nodes; a spring from a node to itself; stations not
// strictly increasing; a structure that is not connected (the unconnected nodes are named);
// ratio list length; Matrix Market errors (file:line); non-square or differently sized
// matrices; dofs count; non-symmetric matrices; a mass matrix that is not positive definite;
// stiffness or damping matrices that are not positive semi-definite.
#pragma once

#include <optional>

#include "lvstab/io/document.h"
#include "lvstab/structure/structural_model.h"

namespace lvstab::structure {

/// Reads the `structure` section. Records every problem in the section's document (field path,
/// line) and returns nullopt when there was any; the caller calls document.throwIfProblems().
std::optional<StructuralModel> readStructure(const io::NodeView& section);

}  // namespace lvstab::structure
