structure:
  nodes:
    - {id: payload, mass: 3000.0}
    - {id: tank, mass: 1200.0}
    - {id: payload, mass: 100.0}
  springs:
    - {between: [payload, tank], stiffness: 1.5e8}
