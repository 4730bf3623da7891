// The vehicle file of the model tests: a two-node structure and a minimal feed line (tank,
// line, pump, line, chamber).
#pragma once

namespace lvstab::model {

inline const char* const kTwoNodeVehicle = R"(
structure:
  nodes: [{id: tank_bottom, mass: 20000.0}, {id: engine, mass: 3000.0}]
  springs: [{between: [tank_bottom, engine], stiffness: 2.0e8}]
  damping: {modal: 0.02}
propulsion:
  density: 1000.0
  engines: 1
  tank: {node: tank_bottom, liquid_height: 2.0, area: 3.0, outlet_area: 0.05}
  feedline:
    - {type: line, length: 4.0, area: 0.05, wave_speed: 1000.0}
    - {type: pump, node: engine, inlet_area: 0.05, cavitation_compliance: 1.0e-8, gain: 0.5,
       steady_flow: 0.1}
    - {type: line, length: 1.0, area: 0.02, wave_speed: 1200.0}
  chamber: {node: engine, cstar: 1700.0, throat_area: 0.02, thrust_coefficient: 1.7,
            time_lag: 0.002}
)";

}  // namespace lvstab::model
