structure:
  nodes:
    - {id: a, mass: 10.0}
    - {id: b, mass: 10.0}
    - {id: c, mass: 10.0}
  springs:
    - {between: [a, b], stiffness: 1.0e4}
    - {between: [b, c], stiffness: 1.0e4}
  damping: {modal: [0.01, 0.02, 0.03]}
