# yaml-language-server: $schema=../../../schema/lvstab-model.schema.json
# Invalid on purpose: an actuator given both omega and frequency_hz (exactly one is expected). tests/io/schema_test.py checks that the schema and
# `lvstab check` both reject it, naming the field below.
# expect: flight.actuator
name: invalid_flight_two_frequencies
flight:
  vehicle:
    mass: {time: [40.0, 60.0], value: [60000.0, 50000.0]}
    inertia: 2.0e6
    cg_station: 12.0
  aero: {velocity: 400.0, dynamic_pressure: 30000.0, normal_force_slope: 2.0e6,
         center_of_pressure: 18.0}
  propulsion: {gimballed_thrust: 8.0e5, gimbal_station: 0.0}
  actuator: {frequency_hz: 10.0, omega: 62.8, damping: 0.7}
  sensors: {attitude: {station: 15.0}, rate: {station: 15.0}}
  autopilot: {k_theta: 2.0, k_theta_dot: 0.5}
