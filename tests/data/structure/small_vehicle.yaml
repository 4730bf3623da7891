# A small longitudinal model: lumped payload and engine on a bar-element core.
name: small vehicle
structure:
  nodes:
    - {id: payload, mass: 3000.0}
    - {id: engine, mass: 1500.0}
  bars:
    mass: consistent
    stations:
      - {id: aft_skirt, position: 0.0, mass_per_length: 800.0, EA: 2.0e10, elements: 4}
      - {id: tank_bottom, position: 6.0, mass_per_length: 1500.0, EA: 2.5e10, elements: 6, mass: 400.0}
      - {id: stage2_top, position: 18.0}
  springs:
    - {between: [payload, stage2_top], stiffness: 1.5e8}
    - {between: [engine, aft_skirt], stiffness: 8.0e7}
  damping: {modal: 0.02}
