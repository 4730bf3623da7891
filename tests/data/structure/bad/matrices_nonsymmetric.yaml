structure:
  matrices: {mass: ../chain4/M.mtx, stiffness: ../chain4/K_nonsymmetric.mtx, dofs: [a, b, c, d]}
