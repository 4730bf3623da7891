name: chain of 4 masses as nodes and springs
structure:
  nodes:
    - {id: nose, mass: 2000.0}
    - {id: upper, mass: 2000.0}
    - {id: lower, mass: 2000.0}
    - {id: tail, mass: 2000.0}
  springs:
    - {between: [nose, upper], stiffness: 3.0e7}
    - {between: [upper, lower], stiffness: 3.0e7}
    - {between: [lower, tail], stiffness: 3.0e7}
