structure:
  nodes:
    - {id: a, mass: 10.0}
    - {id: b}
  springs:
    - {between: [a, b], stiffness: 1.0e4}
