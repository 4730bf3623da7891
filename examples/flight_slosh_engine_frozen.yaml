# yaml-language-server: $schema=../schema/lvstab-model.schema.json
# The vehicle of flight_slosh_engine.yaml with its propellant frozen (no slosh masses; mass and
# inertia unchanged): the reference for the slosh modes' effect on the margins.
# Stations in metres, positive forward, from the gimbal plane. See examples/README-flight.md.
name: slosh-engine-demo-frozen-propellant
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
