structure:
  nodes:
    - {id: payload, mass: 3000.0}
    - {id: stage2_top, mass: 1200.0}
    - {id: tank, mass: 20000.0}
    - {id: pump, mass: 300.0}
    - {id: engine, mass: 900.0}
  springs:
    - {between: [payload, stage2_top], stiffness: 1.5e8}
    - {between: [stage2_top, tank], stiffness: 2.0e8}
    - {between: [pump, engine], stiffness: 9.0e7}
