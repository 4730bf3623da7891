# The four-engine first stage of stage1_60s.yaml along its burn, 0-150 s: a scheduled model.
# Propellant drains (the LOX and fuel columns lumped on the tank bottoms fall), so the first
# longitudinal mode rises; the LOX pump inlet pressure p_in = p_u + rho a_x (h_T + dz) - dp_loss
# (ullage pressure, acceleration head, line loss; docs/propulsion.md) sets the pump's
# cavitation compliance C_b and gain m, so the feed line's first mode moves too. The two
# cross in frequency during the burn (tests/model/pogo_sweep_example_test.cpp checks it with
# the uncoupled structure and feed-system modes). No accumulator: an unsuppressed design.
# Every {time: [...], value: [...]} is interpolated linearly; see docs/schedules.md.
name: stage1_pogo_sweep
description: four-engine first stage over 0-150 s, scheduled masses, liquid height and pump inlet
structure:
  nodes:
    - {id: engine_mount, mass: 9000.0}
    - {id: lox_pump, mass: 1800.0}
    - {id: aft_skirt, mass: 2500.0}
    # fuel column + 3000 kg bulkhead: 80 t at lift-off, 6 t at burnout
    - {id: fuel_tank_bottom, mass: {time: [0, 150], value: [80000.0, 6000.0]}}
    - {id: intertank, mass: 2500.0}
    # LOX column rho h_T A_T = 1140 x h_T x 9.1 + 3000 kg bulkhead, with h_T below
    - {id: lox_tank_bottom, mass: {time: [0, 150], value: [179358.0, 13374.0]}}
    - {id: lox_tank_top, mass: 2200.0}
    - {id: interstage, mass: 2600.0}
    - {id: stage2, mass: 38000.0}
    - {id: payload, mass: 6000.0}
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
  density: 1140.0
  engines: 4
  # a_x = thrust / mass: 12 m/s^2 at lift-off, 40 m/s^2 at burnout
  axial_acceleration: {time: [0, 50, 100, 150], value: [12.0, 17.0, 25.0, 40.0]}
  tank: {node: lox_tank_bottom, liquid_height: {time: [0, 150], value: [17.0, 1.0]}, area: 9.1,
         outlet_area: 0.13, ullage_pressure: {time: [0, 150], value: [3.2e5, 3.0e5]}}
  feedline:
    # 52 segments = what `segments: auto` chooses for this line and the 60 Hz band (its own modes
    # within 1 % of the distributed line's); fixed here because the line does not change with
    # time and the search costs half of ScheduledVehicle::at(t).
    - {type: line, length: 12.0, area: 0.13, wave_speed: 900.0, resistance: 1.5e5, segments: 52}
    - {type: junction, branches: 4}
    - {type: line, length: 3.0, area: 0.03, wave_speed: 1050.0, resistance: 6.0e5}
    - {type: pump, node: lox_pump, inlet_area: 0.03, resistance: 2.5e6, inertance: 5.0e4,
       steady_flow: 0.14,
       inlet_pressure: {line_height: 3.0, line_loss: 3.0e4,
                        pressure: [2.0e5, 3.0e5, 4.0e5, 5.0e5, 6.0e5, 8.0e5],
                        cavitation_compliance: [2.0e-7, 9.0e-8, 5.0e-8, 3.0e-8, 2.0e-8, 1.2e-8],
                        gain: [0.6, 0.8, 0.95, 1.05, 1.1, 1.15]}}
    - {type: line, length: 2.0, area: 0.02, wave_speed: 1100.0, resistance: 1.2e7}
  chamber: {node: engine_mount, cstar: 1780.0, throat_area: 0.07, thrust_coefficient: 1.8,
            time_lag: 0.002, delay: 0.0}
pogo:
  method: exact
  fmin_hz: 1.0
  fmax_hz: 60.0
