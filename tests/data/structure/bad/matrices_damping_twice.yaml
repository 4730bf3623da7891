structure:
  matrices: {mass: ../chain4/M.mtx, stiffness: ../chain4/K.mtx, damping: ../chain4/C.mtx, dofs: [a, b, c, d]}
  damping: {modal: 0.02}
