structure:
  nodes:
    - {id: payload, mass: 3000.0}
    - {id: tank, mass: 1200.0}
  springs:
    - {between: [payload, tank], stiffness: 0.0}
