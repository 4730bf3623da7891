# Realistic LOX feed system of a four-engine first stage (issue 3 example).
name: lox-four-engines
propulsion:
  density: 1140.0            # kg/m^3 (liquid oxygen)
  engines: 4                 # N, symmetric branches
  tank: {node: lox_tank_bottom, liquid_height: 10.5, area: 9.1, outlet_area: 0.13}
  feedline:                  # in flow order, from the tank outlet
    - {type: line, length: 12.0, area: 0.13, wave_speed: 900.0, resistance: 1.5e5, segments: 4}
    - {type: junction, branches: 4}
    - {type: line, length: 3.0, area: 0.03, wave_speed: 1050.0, resistance: 6.0e5}
    - {type: accumulator, compliance: 5.0e-8, inertance: 1.5e4, resistance: 8.0e5}
    - {type: pump, node: lox_pump, inlet_area: 0.03, cavitation_compliance: 1.0e-8, gain: 1.1,
       resistance: 2.5e6, inertance: 5.0e4, steady_flow: 0.14}
    - {type: line, length: 2.0, area: 0.02, wave_speed: 1100.0, resistance: 1.2e7}
  chamber: {node: engine_mount, cstar: 1780.0, throat_area: 0.07, thrust_coefficient: 1.8,
            time_lag: 0.002, delay: 0.0}
