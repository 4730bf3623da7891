# yaml-language-server: $schema=../schema/lvstab-model.schema.json
# A fictitious liquid launch vehicle at max-q, pitch plane, physical form: two slosh
# masses (a cylindrical LOX tank and a pendulum-modelled fuel tank), an engine with mass
# and inertia about the gimbal (tail-wags-dog zero), one bending mode and a bending filter.
# Stations in metres, positive forward, from the gimbal plane. See examples/README-flight.md.
name: slosh-engine-demo
description: Illustrative vehicle (not flight data) for slosh, engine inertia and bending effects
flight:
  vehicle:
    mass: 150000.0          # kg, including the slosh masses
    inertia: 5.0e6          # kg m^2 about the CG, including the slosh masses
    cg_station: 20.0
    cg_offset: 0.01         # lateral CG offset (m): trim gimbal angle only
  aero:
    velocity: 420.0
    dynamic_pressure: 30000.0
    normal_force_slope: 6.3e5   # N/rad (C_N_alpha q S)
    center_of_pressure: 30.0    # 10 m forward of the CG: aerodynamically unstable
    drag: 1.0e5
  propulsion:
    gimballed_thrust: 2.0e6
    fixed_thrust: 0.0
    gimbal_station: 0.0
    engine: {mass: 1500.0, cg_from_gimbal: 0.8, inertia_about_gimbal: 2500.0}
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
