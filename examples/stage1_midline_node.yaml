# yaml-language-server: $schema=../schema/lvstab-model.schema.json
# The four-engine first stage of stage1_60s.yaml, with its 12 m LOX suction line in two
# halves: the upper half hangs from the LOX tank bottom, the lower half runs through the fuel
# tank's tunnel and rides on the fuel tank bottom (`node: fuel_tank_bottom`). R(s) then has
# three velocity columns: the tank node, the pump node and fuel_tank_bottom
# (docs/propulsion.md, "Element nodes"). Everything else is stage1_60s.yaml.
name: stage1_midline_node
description: four-engine first stage at t = 60 s, suction line on an intermediate node
structure:
  nodes:
    - {id: engine_mount, mass: 9000.0}        # 4 engines + thrust frame
    - {id: lox_pump, mass: 1800.0}            # LOX turbopumps (moves with the engine frame)
    - {id: aft_skirt, mass: 2500.0}
    - {id: fuel_tank_bottom, mass: 48000.0}   # fuel column at 60 s + bulkhead
    - {id: intertank, mass: 2500.0}
    - {id: lox_tank_bottom, mass: 112000.0}   # LOX column rho h_T A_T = 1140 x 10.5 x 9.1 + bulkhead
    - {id: lox_tank_top, mass: 2200.0}
    - {id: interstage, mass: 2600.0}
    - {id: stage2, mass: 38000.0}             # upper stage (propellant and structure lumped)
    - {id: payload, mass: 6000.0}             # payload and fairing
  springs:
    - {between: [engine_mount, lox_pump], stiffness: 1.6e9}
    - {between: [engine_mount, aft_skirt], stiffness: 2.0e9}
    - {between: [lox_pump, aft_skirt], stiffness: 1.0e9}
    - {between: [aft_skirt, fuel_tank_bottom], stiffness: 2.4e9}
    - {between: [fuel_tank_bottom, intertank], stiffness: 1.8e9}
    - {between: [intertank, lox_tank_bottom], stiffness: 2.2e9}
    - {between: [lox_tank_bottom, lox_tank_top], stiffness: 2.6e9}
    - {between: [lox_tank_top, interstage], stiffness: 2.0e9}
    - {between: [interstage, stage2], stiffness: 1.4e9}
    - {between: [stage2, payload], stiffness: 4.0e8}
  damping: {modal: 0.02}
propulsion:
  density: 1140.0            # kg/m^3, liquid oxygen
  engines: 4
  tank: {node: lox_tank_bottom, liquid_height: 10.5, area: 9.1, outlet_area: 0.13}
  feedline:
    - {type: line, length: 6.0, area: 0.13, wave_speed: 900.0, resistance: 7.5e4, segments: auto}
    - {type: line, node: fuel_tank_bottom, length: 6.0, area: 0.13, wave_speed: 900.0,
       resistance: 7.5e4, segments: auto}
    - {type: junction, branches: 4}
    - {type: line, length: 3.0, area: 0.03, wave_speed: 1050.0, resistance: 6.0e5}
    - {type: accumulator, compliance: 5.0e-8, inertance: 1.5e4, resistance: 8.0e5}
    - {type: pump, node: lox_pump, inlet_area: 0.03, cavitation_compliance: 1.0e-8, gain: 1.1,
       resistance: 2.5e6, inertance: 5.0e4, steady_flow: 0.14}
    - {type: line, length: 2.0, area: 0.02, wave_speed: 1100.0, resistance: 1.2e7}
  chamber: {node: engine_mount, cstar: 1780.0, throat_area: 0.07, thrust_coefficient: 1.8,
            time_lag: 0.002, delay: 0.0}
pogo:
  method: exact
  fmin_hz: 1.0
  fmax_hz: 60.0
