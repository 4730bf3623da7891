structure:
  matrices: {mass: ../chain4/M.mtx, stiffness: ../chain4/nothing.mtx, dofs: [a, b, c, d]}
