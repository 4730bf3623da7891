name: chain of 4 masses from Matrix Market files
structure:
  matrices: {mass: M.mtx, stiffness: K.mtx, dofs: [nose, upper, lower, tail]}
