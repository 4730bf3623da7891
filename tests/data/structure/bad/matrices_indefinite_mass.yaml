structure:
  matrices: {mass: ../chain4/M_indefinite.mtx, stiffness: ../chain4/K.mtx, dofs: [a, b, c, d]}
