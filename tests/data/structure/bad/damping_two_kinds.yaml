structure:
  nodes:
    - {id: a, mass: 10.0}
    - {id: b, mass: 10.0}
  springs:
    - {between: [a, b], stiffness: 1.0e4}
  damping: {modal: 0.02, rayleigh: {alpha: 0.1, beta: 0.001}}
