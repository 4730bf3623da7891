# yaml-language-server: $schema=../schema/lvstab-model.schema.json
# Multi-engine thrust-vector control (flight.engines, tvc_mixing; docs/flight.md "Engines and
# TVC mixing"): the vehicle of flight_coupled.yaml with its four 500 kN engines given one by
# one, in a cross at 1.2 m from the axis, each gimballed both ways, mixed by the standard rule.
# The planes' gimballed thrust T_c = 2.0e6 N, their engine terms (1500 kg at 0.8 m, 2500
# kg m^2) and the roll moment M_r = sum T_k r_k = 2.4e6 N m/rad are computed from the engines:
# the numbers flight_coupled.yaml gives directly; the engines add the roll moment of their
# reaction forces (sum m_k l_k r_k per rad/s^2 of roll command), which that file cannot give.
# Illustrative (not flight data); see examples/README-flight.md.
name: four-engines-demo
description: Illustrative vehicle (not flight data) for multi-engine TVC mixing
flight:
  coupled: true
  tvc_mixing: standard      # pitch/yaw: every engine's gimbal 1 rad/rad; roll: along (y, z)/r
  engines:                  # y right, z down from the vehicle axis, m; gimballed at gimbal_station
    - {name: e1, thrust: 5.0e5, y: 1.2, z: 0.0, gimbal: both,
       mass: 375.0, cg_from_gimbal: 0.8, inertia_about_gimbal: 625.0}
    - {name: e2, thrust: 5.0e5, y: 0.0, z: 1.2, gimbal: both,
       mass: 375.0, cg_from_gimbal: 0.8, inertia_about_gimbal: 625.0}
    - {name: e3, thrust: 5.0e5, y: -1.2, z: 0.0, gimbal: both,
       mass: 375.0, cg_from_gimbal: 0.8, inertia_about_gimbal: 625.0}
    - {name: e4, thrust: 5.0e5, y: 0.0, z: -1.2, gimbal: both,
       mass: 375.0, cg_from_gimbal: 0.8, inertia_about_gimbal: 625.0}
  couplings:
    i_xy: 1.0e4             # kg m^2, products of inertia about the CG (I_xy = integral x y dm)
    i_yz: 2.0e5
    cg_offset_y: 0.05       # m, CG from the vehicle axis (thrust, centre of pressure, tanks)
    cg_offset_z: -0.03
  roll:
    inertia: 3.0e5          # kg m^2, I_xx
    damping: 1.0e4          # N m s/rad, aerodynamic roll damping
    autopilot: {k_phi: 1.1, k_phi_dot: 0.53}
    actuator: {omega: 40.0, damping: 0.7}
  pitch:
    vehicle:
      mass: 150000.0          # kg, including the slosh masses
      inertia: 5.0e6          # kg m^2 about the CG, including the slosh masses
      cg_station: 20.0
    aero:
      velocity: 420.0
      dynamic_pressure: 30000.0
      normal_force_slope: 6.3e5   # N/rad (C_N_alpha q S)
      center_of_pressure: 30.0    # 10 m forward of the CG: aerodynamically unstable
      drag: 1.0e5
    propulsion:
      gimbal_station: 0.0     # the thrust and the engines: flight.engines
    slosh:
      - name: lox
        mass: 8000.0
        station: 30.0
        tank: {radius: 2.0, fill_depth: 6.0}   # omega^2 = 1.841 (a_x/R) tanh(1.841 h/R)
        damping: 0.005
      - name: fuel
        mass: 5000.0
        station: 12.0
        pendulum_length: 0.9                   # omega^2 = a_x / L
        damping: 0.005
    bending:
      - name: first
        omega: 25.0
        damping: 0.01
        generalized_mass: 20000.0
        at:
          gimbal: {phi: 1.0, sigma: -0.09}
          center_of_pressure: {phi: -0.2, sigma: 0.07}
          attitude: {sigma: 0.03}
          rate: {sigma: 0.03}
          lox: {phi: -0.2, sigma: 0.07}
          fuel: {phi: -0.5, sigma: -0.04}
    actuator: {omega: 60.0, damping: 0.7, delay: 0.015, pade_order: 4}
    sensors:
      attitude: {station: 25.0}
      rate: {station: 25.0}
    autopilot:
      k_theta: 1.2
      k_theta_dot: 0.45
      filter:
        - {numerator: [0.0, 0.0, 400.0], denominator: [1.0, 28.0, 400.0]}   # 20 rad/s low-pass
    wind:
      gust: {amplitude: 10.0, duration: 2.0}
      shear: {amplitude: 20.0, rise_time: 3.0}
  yaw:
    vehicle:
      mass: 150000.0          # kg, including the slosh masses
      inertia: 5.0e6          # kg m^2 about the CG, including the slosh masses
      cg_station: 20.0
    aero:
      velocity: 420.0
      dynamic_pressure: 30000.0
      normal_force_slope: 6.0e5   # N/rad
      center_of_pressure: 29.0    # 9 m forward of the CG
      drag: 1.0e5
    propulsion:
      gimbal_station: 0.0     # the thrust and the engines: flight.engines
    bending:
      - name: first
        omega: 25.0
        damping: 0.01
        generalized_mass: 20000.0
        at:
          gimbal: {phi: 1.0, sigma: -0.09}
          center_of_pressure: {phi: -0.2, sigma: 0.07}
          attitude: {sigma: 0.03}
          rate: {sigma: 0.03}
    actuator: {omega: 60.0, damping: 0.7, delay: 0.015, pade_order: 4}
    sensors:
      attitude: {station: 25.0}
      rate: {station: 25.0}
    autopilot:
      k_theta: 1.2
      k_theta_dot: 0.45
      filter:
        - {numerator: [0.0, 0.0, 400.0], denominator: [1.0, 28.0, 400.0]}   # 20 rad/s low-pass
    wind:
      gust: {amplitude: 10.0, duration: 2.0}
      shear: {amplitude: 20.0, rise_time: 3.0}
