"""lvstab: POGO and short-period stability of liquid launch vehicles.

The numerical core is C++ (the lvstab library); this package is its Python face, with NumPy
arrays in and out::

    import numpy as np
    import lvstab

    v = lvstab.load("examples/stage1_60s.yaml")       # lvstab.InputError on a bad file
    R = v.impedance(1j * 2 * np.pi * np.linspace(1, 60, 100))   # shape (100, 4, 2)
    r = lvstab.pogo(v, method="exact")
    print(r.stable, r.status, r.band_eigenvalues)
    d = r.to_dict()                                  # what `lvstab pogo --json` writes

Units are SI (rad/s for s, Hz for frequencies). Invalid input raises lvstab.InputError (a
ValueError) carrying file, line, column, field_path and the list of problems; a numerical
outcome (no convergence, incomplete count) is the result's status, not an exception.
"""

from ._lvstab import (  # noqa: F401  (re-exported)
    FitResult,
    FlightResult,
    InputError,
    PogoResult,
    Vehicle,
    __version__,
    fit,
    flight,
    load,
    pogo,
)

__all__ = [
    "FitResult",
    "FlightResult",
    "InputError",
    "PogoResult",
    "Vehicle",
    "__version__",
    "fit",
    "flight",
    "load",
    "pogo",
]
