# yaml-language-server: $schema=../../../schema/lvstab-model.schema.json
# Invalid on purpose: a quoted number (a string) for the tank area. tests/io/schema_test.py checks that the schema and
# `lvstab check` both reject it, naming the field below.
# expect: propulsion.tank.area
name: invalid_string_for_number
structure:
  nodes:
    - {id: engine, mass: 2000.0}
    - {id: pump, mass: 500.0}
    - {id: tank_bottom, mass: 30000.0}
    - {id: top, mass: 8000.0}
  springs:
    - {between: [engine, pump], stiffness: 1.0e9}
    - {between: [engine, tank_bottom], stiffness: 2.0e9}
    - {between: [tank_bottom, top], stiffness: 1.5e9}
  damping: {modal: 0.02}
propulsion:
  density: 1140.0
  engines: 1
  kinematics: relative
  tank: {node: tank_bottom, liquid_height: 6.0, area: "3.1", outlet_area: 0.05}
  feedline:
    - {type: line, length: 8.0, area: 0.05, wave_speed: 1000.0, resistance: 1.0e5}
    - {type: pump, node: pump, inlet_area: 0.05, cavitation_compliance: 1.0e-8, gain: 1.0,
       steady_flow: 0.1}
  chamber: {node: engine, cstar: 1750.0, throat_area: 0.03, thrust_coefficient: 1.8,
            time_lag: 0.002}
pogo:
  fmax_hz: 60.0
  fit_samples: 64
