structure:
  nodes:
    - {id: a, mass: 10.0}
    - {id: b, mass: 10.0}
  sprigns:
    - {between: [a, b], stiffness: 1.0e4}
