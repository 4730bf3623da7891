# yaml-language-server: $schema=../schema/lvstab-model.schema.json
# Dispersions for examples/stage1_60s.yaml (lvstab dispersion examples/stage1_60s.yaml
# --dispersions examples/stage1_60s_dispersions.yaml --samples 1000). See docs/uncertainty.md.
dispersions:
  parameters:
    - path: structure.damping.modal
      distribution: lognormal
      parameters: {median: 0.02, log_std: 0.3}
    - path: propulsion.feedline[4].gain
      distribution: truncated_normal
      parameters: {mean: 1.1, std: 0.05}
      bounds: [1.0, 1.2]
    - path: propulsion.feedline[4].cavitation_compliance
      distribution: lognormal
      parameters: {median: 1.0e-8, log_std: 0.4}
    - path: propulsion.feedline[3].compliance
      distribution: uniform
      parameters: {min: 3.0e-8, max: 7.0e-8}
  correlations:
    - between:
        - propulsion.feedline[4].gain
        - propulsion.feedline[4].cavitation_compliance
      coefficient: -0.5
