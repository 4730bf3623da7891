structure:
  nodes:
    - {id: a, mass: 10.0}
    - {id: b, mass: 10.0}
  springs:
    - {between: [a, b], stiffness: stiff}
