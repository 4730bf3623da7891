# yaml-language-server: $schema=../schema/lvstab-model.schema.json
# A two-propellant (LOX/RP-1) 3.8 m first stage with four engines at 60 s of flight (of the
# CZ-12 kind: four YF-100-class engines on one thrust frame), in the general
# propulsion network form (docs/propulsion.md, "Model file: propulsion networks"). Two feed
# systems, `lox` and `rp1`, each a trunk from its tank to a manifold and an explicit junction
# into one branch per engine (booster line, accumulator on the LOX side, the engine's
# turbopump, discharge line and injector); four engines on one shared thrust frame, each
# chamber fed by its LOX and its fuel branch (c*, mixture ratio and dc*/dMR). The structure
# is a branched mass-spring model: each engine's turbopump is its own node on the thrust
# frame, and thrust struts tie the frame to the fuel tank bottom as well as to the aft skirt.
# Sources of every number (public literature, or assumed): examples/README.md,
# "The LOX/kerosene network models".
name: stage1_lox_kerosene
description: four-engine LOX/RP-1 first stage at t = 60 s, oxidizer and fuel feed networks
structure:
  nodes:
    - {id: thrust_frame, mass: 8400.0}      # 4 engines without turbopumps (1.6 t) + frame
    - {id: tp1, mass: 800.0}                # turbopump of engine e1 (LOX and fuel pumps)
    - {id: tp2, mass: 800.0}
    - {id: tp3, mass: 800.0}
    - {id: tp4, mass: 800.0}
    - {id: aft_skirt, mass: 2500.0}
    - {id: rp1_tank_bottom, mass: 50600.0}  # RP-1 column 810 x 5.35 x 11.34 = 49.1 t + bulkhead
    - {id: intertank, mass: 2500.0}
    - {id: lox_tank_bottom, mass: 129600.0} # LOX column 1141 x 9.9 x 11.34 = 128.1 t + bulkhead
    - {id: lox_tank_top, mass: 2200.0}
    - {id: interstage, mass: 2600.0}
    - {id: stage2, mass: 40000.0}           # upper stage (propellant and structure lumped)
    - {id: payload, mass: 6000.0}           # payload and fairing
  springs:
    - {between: [thrust_frame, tp1], stiffness: 8.0e8}
    - {between: [thrust_frame, tp2], stiffness: 8.0e8}
    - {between: [thrust_frame, tp3], stiffness: 8.0e8}
    - {between: [thrust_frame, tp4], stiffness: 8.0e8}
    - {between: [thrust_frame, aft_skirt], stiffness: 2.0e9}
    - {between: [thrust_frame, rp1_tank_bottom], stiffness: 6.0e8}  # thrust struts
    - {between: [aft_skirt, rp1_tank_bottom], stiffness: 2.4e9}
    - {between: [rp1_tank_bottom, intertank], stiffness: 1.8e9}
    - {between: [intertank, lox_tank_bottom], stiffness: 2.2e9}
    - {between: [lox_tank_bottom, lox_tank_top], stiffness: 2.6e9}
    - {between: [lox_tank_top, interstage], stiffness: 2.0e9}
    - {between: [interstage, stage2], stiffness: 1.4e9}
    - {between: [stage2, payload], stiffness: 4.0e8}
  damping: {modal: 0.02}
propulsion:
  systems:
    - name: lox
      density: 1141.0                       # kg/m^3, liquid oxygen at 90 K
      tank: {node: lox_tank_bottom, liquid_height: 9.9, area: 11.34, outlet_area: 0.2}
      feedline:
        # suction line from the LOX tank (on top) through the fuel tank's tunnel to the manifold
        - {type: line, length: 14.0, area: 0.2, wave_speed: 1000.0, resistance: 1.0e5,
           segments: auto, section: pi}
        - type: junction
          branches:
            - name: e1
              feedline:
                - {type: line, length: 3.0, area: 0.05, wave_speed: 1050.0, resistance: 4.0e5}
                - {type: accumulator, compliance: 4.0e-8, inertance: 1.5e4, resistance: 8.0e5}
                - {type: pump, node: tp1, inlet_area: 0.05, cavitation_compliance: 1.2e-8, gain: 1.1,
                   resistance: 2.0e6, inertance: 4.0e4, steady_flow: 0.255}
                - {type: line, length: 2.0, area: 0.015, wave_speed: 1100.0, resistance: 2.4e7}
            - name: e2
              feedline:
                - {type: line, length: 3.0, area: 0.05, wave_speed: 1050.0, resistance: 4.0e5}
                - {type: accumulator, compliance: 4.0e-8, inertance: 1.5e4, resistance: 8.0e5}
                - {type: pump, node: tp2, inlet_area: 0.05, cavitation_compliance: 1.2e-8, gain: 1.1,
                   resistance: 2.0e6, inertance: 4.0e4, steady_flow: 0.255}
                - {type: line, length: 2.0, area: 0.015, wave_speed: 1100.0, resistance: 2.4e7}
            - name: e3
              feedline:
                - {type: line, length: 3.0, area: 0.05, wave_speed: 1050.0, resistance: 4.0e5}
                - {type: accumulator, compliance: 4.0e-8, inertance: 1.5e4, resistance: 8.0e5}
                - {type: pump, node: tp3, inlet_area: 0.05, cavitation_compliance: 1.2e-8, gain: 1.1,
                   resistance: 2.0e6, inertance: 4.0e4, steady_flow: 0.255}
                - {type: line, length: 2.0, area: 0.015, wave_speed: 1100.0, resistance: 2.4e7}
            - name: e4
              feedline:
                - {type: line, length: 3.0, area: 0.05, wave_speed: 1050.0, resistance: 4.0e5}
                - {type: accumulator, compliance: 4.0e-8, inertance: 1.5e4, resistance: 8.0e5}
                - {type: pump, node: tp4, inlet_area: 0.05, cavitation_compliance: 1.2e-8, gain: 1.1,
                   resistance: 2.0e6, inertance: 4.0e4, steady_flow: 0.255}
                - {type: line, length: 2.0, area: 0.015, wave_speed: 1100.0, resistance: 2.4e7}
    - name: rp1
      density: 810.0                        # kg/m^3, RP-1
      tank: {node: rp1_tank_bottom, liquid_height: 5.35, area: 11.34, outlet_area: 0.12}
      feedline:
        - {type: line, length: 3.0, area: 0.12, wave_speed: 1150.0, resistance: 1.0e5,
           segments: auto, section: pi}
        - type: junction
          branches:
            - name: e1
              feedline:
                - {type: line, length: 2.5, area: 0.03, wave_speed: 1150.0, resistance: 6.0e5}
                - {type: pump, node: tp1, inlet_area: 0.03, cavitation_compliance: 5.0e-9, gain: 0.8,
                   resistance: 3.0e6, inertance: 6.0e4, steady_flow: 0.138}
                - {type: line, length: 2.0, area: 0.01, wave_speed: 1200.0, resistance: 4.3e7}
            - name: e2
              feedline:
                - {type: line, length: 2.5, area: 0.03, wave_speed: 1150.0, resistance: 6.0e5}
                - {type: pump, node: tp2, inlet_area: 0.03, cavitation_compliance: 5.0e-9, gain: 0.8,
                   resistance: 3.0e6, inertance: 6.0e4, steady_flow: 0.138}
                - {type: line, length: 2.0, area: 0.01, wave_speed: 1200.0, resistance: 4.3e7}
            - name: e3
              feedline:
                - {type: line, length: 2.5, area: 0.03, wave_speed: 1150.0, resistance: 6.0e5}
                - {type: pump, node: tp3, inlet_area: 0.03, cavitation_compliance: 5.0e-9, gain: 0.8,
                   resistance: 3.0e6, inertance: 6.0e4, steady_flow: 0.138}
                - {type: line, length: 2.0, area: 0.01, wave_speed: 1200.0, resistance: 4.3e7}
            - name: e4
              feedline:
                - {type: line, length: 2.5, area: 0.03, wave_speed: 1150.0, resistance: 6.0e5}
                - {type: pump, node: tp4, inlet_area: 0.03, cavitation_compliance: 5.0e-9, gain: 0.8,
                   resistance: 3.0e6, inertance: 6.0e4, steady_flow: 0.138}
                - {type: line, length: 2.0, area: 0.01, wave_speed: 1200.0, resistance: 4.3e7}
  engines:
    - name: e1
      node: thrust_frame
      chamber: {cstar: 1740.0, throat_area: 0.039, thrust_coefficient: 1.70, time_lag: 0.0025,
                delay: 0.0, mixture_ratio: 2.6, cstar_mixture_slope: -100.0}
      feeds: {oxidizer: lox/e1, fuel: rp1/e1}
    - name: e2
      node: thrust_frame
      chamber: {cstar: 1740.0, throat_area: 0.039, thrust_coefficient: 1.70, time_lag: 0.0025,
                delay: 0.0, mixture_ratio: 2.6, cstar_mixture_slope: -100.0}
      feeds: {oxidizer: lox/e2, fuel: rp1/e2}
    - name: e3
      node: thrust_frame
      chamber: {cstar: 1740.0, throat_area: 0.039, thrust_coefficient: 1.70, time_lag: 0.0025,
                delay: 0.0, mixture_ratio: 2.6, cstar_mixture_slope: -100.0}
      feeds: {oxidizer: lox/e3, fuel: rp1/e3}
    - name: e4
      node: thrust_frame
      chamber: {cstar: 1740.0, throat_area: 0.039, thrust_coefficient: 1.70, time_lag: 0.0025,
                delay: 0.0, mixture_ratio: 2.6, cstar_mixture_slope: -100.0}
      feeds: {oxidizer: lox/e4, fuel: rp1/e4}
pogo:
  method: exact
  fmin_hz: 1.0
  fmax_hz: 60.0
