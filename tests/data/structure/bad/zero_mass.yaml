structure:
  nodes:
    - {id: payload, mass: 0}
    - {id: stage2_top, mass: 12.0}
  springs:
    - {between: [payload, stage2_top], stiffness: 1.5e8}
