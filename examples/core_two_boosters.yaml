# yaml-language-server: $schema=../schema/lvstab-model.schema.json
# A core stage with two strap-on boosters at 60 s of flight (a bundled vehicle of the CZ-7
# kind, with two boosters where CZ-7 has four: a 3.35 m LOX/RP-1 core with two YF-100-class
# engines, two 2.25 m boosters with one engine each),
# in the general propulsion network form (docs/propulsion.md, "Model file: propulsion
# networks"). Six feed systems: the core's LOX and RP-1 (a trunk and an explicit junction into
# one branch per core engine) and each booster's own LOX and RP-1 (one chain each, no
# junction: the outlet is the system itself). The boosters' tanks, turbopumps and engines are
# on booster nodes; each booster is a chain of masses and springs tied to the core by a stiff
# forward attachment (which carries the booster's thrust into the core) and a soft aft one:
# the parallel-branch model of bundled vehicles (seed ref. [5], Ma et al. 2010). Sources of
# every number: examples/README.md, "The LOX/kerosene network models".
name: core_two_boosters
description: LOX/RP-1 core stage with two strap-on boosters at t = 60 s, six feed systems
structure:
  nodes:
    - {id: core_thrust_frame, mass: 4700.0}   # 2 engines without turbopumps + frame
    - {id: core_tp1, mass: 800.0}
    - {id: core_tp2, mass: 800.0}
    - {id: core_aft_skirt, mass: 2500.0}
    - {id: core_rp1_bottom, mass: 28600.0}    # RP-1 column 810 x 3.8 x 8.8 = 27.1 t + bulkhead
    - {id: core_intertank, mass: 2500.0}
    - {id: core_lox_bottom, mass: 71800.0}    # LOX column 1141 x 7.0 x 8.8 = 70.3 t + bulkhead
    - {id: core_lox_top, mass: 2200.0}
    - {id: interstage, mass: 2600.0}
    - {id: stage2, mass: 40000.0}             # upper stage (propellant and structure lumped)
    - {id: payload, mass: 6000.0}             # payload and fairing
    - {id: b1_thrust_frame, mass: 2400.0}     # booster b1: engine without turbopump + frame
    - {id: b1_tp, mass: 800.0}
    - {id: b1_rp1_bottom, mass: 12850.0}     # RP-1 column 810 x 3.8 x 3.98 = 12.25 t + bulkhead
    - {id: b1_intertank, mass: 1000.0}
    - {id: b1_lox_bottom, mass: 32600.0}     # LOX column 1141 x 7.05 x 3.98 = 32.0 t + bulkhead
    - {id: b1_nose, mass: 800.0}             # nose cone and forward attachment
    - {id: b2_thrust_frame, mass: 2400.0}     # booster b2: engine without turbopump + frame
    - {id: b2_tp, mass: 800.0}
    - {id: b2_rp1_bottom, mass: 12850.0}     # RP-1 column 810 x 3.8 x 3.98 = 12.25 t + bulkhead
    - {id: b2_intertank, mass: 1000.0}
    - {id: b2_lox_bottom, mass: 32600.0}     # LOX column 1141 x 7.05 x 3.98 = 32.0 t + bulkhead
    - {id: b2_nose, mass: 800.0}             # nose cone and forward attachment
  springs:
    - {between: [core_thrust_frame, core_tp1], stiffness: 8.0e8}
    - {between: [core_thrust_frame, core_tp2], stiffness: 8.0e8}
    - {between: [core_thrust_frame, core_aft_skirt], stiffness: 1.6e9}
    - {between: [core_aft_skirt, core_rp1_bottom], stiffness: 2.4e9}
    - {between: [core_rp1_bottom, core_intertank], stiffness: 1.8e9}
    - {between: [core_intertank, core_lox_bottom], stiffness: 2.2e9}
    - {between: [core_lox_bottom, core_lox_top], stiffness: 2.6e9}
    - {between: [core_lox_top, interstage], stiffness: 2.0e9}
    - {between: [interstage, stage2], stiffness: 1.4e9}
    - {between: [stage2, payload], stiffness: 4.0e8}
    - {between: [b1_thrust_frame, b1_tp], stiffness: 8.0e8}
    - {between: [b1_thrust_frame, b1_rp1_bottom], stiffness: 1.2e9}
    - {between: [b1_rp1_bottom, b1_intertank], stiffness: 1.0e9}
    - {between: [b1_intertank, b1_lox_bottom], stiffness: 1.2e9}
    - {between: [b1_lox_bottom, b1_nose], stiffness: 1.0e9}
    - {between: [b1_nose, core_intertank], stiffness: 1.5e9}          # forward attachment
    - {between: [b1_thrust_frame, core_aft_skirt], stiffness: 2.0e8}  # aft attachment
    - {between: [b2_thrust_frame, b2_tp], stiffness: 8.0e8}
    - {between: [b2_thrust_frame, b2_rp1_bottom], stiffness: 1.2e9}
    - {between: [b2_rp1_bottom, b2_intertank], stiffness: 1.0e9}
    - {between: [b2_intertank, b2_lox_bottom], stiffness: 1.2e9}
    - {between: [b2_lox_bottom, b2_nose], stiffness: 1.0e9}
    - {between: [b2_nose, core_intertank], stiffness: 1.5e9}          # forward attachment
    - {between: [b2_thrust_frame, core_aft_skirt], stiffness: 2.0e8}  # aft attachment
  damping: {modal: 0.02}
propulsion:
  systems:
    - name: core_lox
      density: 1141.0
      tank: {node: core_lox_bottom, liquid_height: 7.0, area: 8.8, outlet_area: 0.14}
      feedline:
        - {type: line, length: 10.0, area: 0.14, wave_speed: 1000.0, resistance: 1.0e5,
           segments: auto, section: pi}
        - type: junction
          branches:
            - name: e1
              feedline:
                - {type: line, length: 3.0, area: 0.05, wave_speed: 1050.0, resistance: 4.0e5}
                - {type: accumulator, compliance: 4.0e-8, inertance: 1.5e4, resistance: 8.0e5}
                - {type: pump, node: core_tp1, inlet_area: 0.05, cavitation_compliance: 1.2e-8, gain: 1.1,
                   resistance: 2.0e6, inertance: 4.0e4, steady_flow: 0.255}
                - {type: line, length: 2.0, area: 0.015, wave_speed: 1100.0, resistance: 2.4e7}
            - name: e2
              feedline:
                - {type: line, length: 3.0, area: 0.05, wave_speed: 1050.0, resistance: 4.0e5}
                - {type: accumulator, compliance: 4.0e-8, inertance: 1.5e4, resistance: 8.0e5}
                - {type: pump, node: core_tp2, inlet_area: 0.05, cavitation_compliance: 1.2e-8, gain: 1.1,
                   resistance: 2.0e6, inertance: 4.0e4, steady_flow: 0.255}
                - {type: line, length: 2.0, area: 0.015, wave_speed: 1100.0, resistance: 2.4e7}
    - name: core_rp1
      density: 810.0
      tank: {node: core_rp1_bottom, liquid_height: 3.8, area: 8.8, outlet_area: 0.08}
      feedline:
        - {type: line, length: 3.0, area: 0.08, wave_speed: 1150.0, resistance: 1.0e5,
           segments: auto, section: pi}
        - type: junction
          branches:
            - name: e1
              feedline:
                - {type: line, length: 2.5, area: 0.03, wave_speed: 1150.0, resistance: 6.0e5}
                - {type: pump, node: core_tp1, inlet_area: 0.03, cavitation_compliance: 5.0e-9, gain: 0.8,
                   resistance: 3.0e6, inertance: 6.0e4, steady_flow: 0.138}
                - {type: line, length: 2.0, area: 0.01, wave_speed: 1200.0, resistance: 4.3e7}
            - name: e2
              feedline:
                - {type: line, length: 2.5, area: 0.03, wave_speed: 1150.0, resistance: 6.0e5}
                - {type: pump, node: core_tp2, inlet_area: 0.03, cavitation_compliance: 5.0e-9, gain: 0.8,
                   resistance: 3.0e6, inertance: 6.0e4, steady_flow: 0.138}
                - {type: line, length: 2.0, area: 0.01, wave_speed: 1200.0, resistance: 4.3e7}
    - name: b1_lox
      density: 1141.0
      tank: {node: b1_lox_bottom, liquid_height: 7.05, area: 3.98, outlet_area: 0.05}
      feedline:
        - {type: line, length: 8.0, area: 0.05, wave_speed: 1000.0, resistance: 4.0e5,
           segments: auto, section: pi}
        - {type: accumulator, compliance: 4.0e-8, inertance: 1.5e4, resistance: 8.0e5}
        - {type: pump, node: b1_tp, inlet_area: 0.05, cavitation_compliance: 1.2e-8, gain: 1.1,
           resistance: 2.0e6, inertance: 4.0e4, steady_flow: 0.255}
        - {type: line, length: 2.0, area: 0.015, wave_speed: 1100.0, resistance: 2.4e7}
    - name: b1_rp1
      density: 810.0
      tank: {node: b1_rp1_bottom, liquid_height: 3.8, area: 3.98, outlet_area: 0.03}
      feedline:
        - {type: line, length: 3.0, area: 0.03, wave_speed: 1150.0, resistance: 6.0e5,
           segments: auto, section: pi}
        - {type: pump, node: b1_tp, inlet_area: 0.03, cavitation_compliance: 5.0e-9, gain: 0.8,
           resistance: 3.0e6, inertance: 6.0e4, steady_flow: 0.138}
        - {type: line, length: 2.0, area: 0.01, wave_speed: 1200.0, resistance: 4.3e7}
    - name: b2_lox
      density: 1141.0
      tank: {node: b2_lox_bottom, liquid_height: 7.05, area: 3.98, outlet_area: 0.05}
      feedline:
        - {type: line, length: 8.0, area: 0.05, wave_speed: 1000.0, resistance: 4.0e5,
           segments: auto, section: pi}
        - {type: accumulator, compliance: 4.0e-8, inertance: 1.5e4, resistance: 8.0e5}
        - {type: pump, node: b2_tp, inlet_area: 0.05, cavitation_compliance: 1.2e-8, gain: 1.1,
           resistance: 2.0e6, inertance: 4.0e4, steady_flow: 0.255}
        - {type: line, length: 2.0, area: 0.015, wave_speed: 1100.0, resistance: 2.4e7}
    - name: b2_rp1
      density: 810.0
      tank: {node: b2_rp1_bottom, liquid_height: 3.8, area: 3.98, outlet_area: 0.03}
      feedline:
        - {type: line, length: 3.0, area: 0.03, wave_speed: 1150.0, resistance: 6.0e5,
           segments: auto, section: pi}
        - {type: pump, node: b2_tp, inlet_area: 0.03, cavitation_compliance: 5.0e-9, gain: 0.8,
           resistance: 3.0e6, inertance: 6.0e4, steady_flow: 0.138}
        - {type: line, length: 2.0, area: 0.01, wave_speed: 1200.0, resistance: 4.3e7}
  engines:
    - name: core_e1
      node: core_thrust_frame
      chamber: {cstar: 1740.0, throat_area: 0.039, thrust_coefficient: 1.70, time_lag: 0.0025,
                delay: 0.0, mixture_ratio: 2.6, cstar_mixture_slope: -100.0}
      feeds: {oxidizer: core_lox/e1, fuel: core_rp1/e1}
    - name: core_e2
      node: core_thrust_frame
      chamber: {cstar: 1740.0, throat_area: 0.039, thrust_coefficient: 1.70, time_lag: 0.0025,
                delay: 0.0, mixture_ratio: 2.6, cstar_mixture_slope: -100.0}
      feeds: {oxidizer: core_lox/e2, fuel: core_rp1/e2}
    - name: b1
      node: b1_thrust_frame
      chamber: {cstar: 1740.0, throat_area: 0.039, thrust_coefficient: 1.70, time_lag: 0.0025,
                delay: 0.0, mixture_ratio: 2.6, cstar_mixture_slope: -100.0}
      feeds: {oxidizer: b1_lox, fuel: b1_rp1}
    - name: b2
      node: b2_thrust_frame
      chamber: {cstar: 1740.0, throat_area: 0.039, thrust_coefficient: 1.70, time_lag: 0.0025,
                delay: 0.0, mixture_ratio: 2.6, cstar_mixture_slope: -100.0}
      feeds: {oxidizer: b2_lox, fuel: b2_rp1}
pogo:
  method: exact
  fmin_hz: 1.0
  fmax_hz: 60.0
