# Dispersions of the flight loop of examples/greensite_lv.yaml (tests/uncertainty).
dispersions:
  - path: flight.actuator.delay
    distribution: uniform
    parameters: {min: 0.015, max: 0.025}
  - path: flight.bending[0].damping
    distribution: lognormal
    parameters: {median: 0.005, log_std: 0.3}
