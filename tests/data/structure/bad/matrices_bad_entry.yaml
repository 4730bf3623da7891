structure:
  matrices: {mass: ../chain4/M.mtx, stiffness: ../chain4/K_bad_entry.mtx, dofs: [a, b, c, d]}
