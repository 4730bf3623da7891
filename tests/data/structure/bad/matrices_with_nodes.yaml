structure:
  nodes: [{id: a, mass: 1.0}]
  matrices: {mass: ../chain4/M.mtx, stiffness: ../chain4/K.mtx, dofs: [a, b, c, d]}
