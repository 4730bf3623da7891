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

    sv = lvstab.load("examples/stage1_pogo_sweep.yaml")   # tables over time: ScheduledVehicle
    s = lvstab.pogo_sweep(sv, 0.0, 10.0, 150.0)           # = lvstab pogo --sweep 0:10:150
    print(s.mode_names, s.frequency_hz.shape, s.first_growth_time_s, s.coalescences)

Units are SI (rad/s for s, Hz for frequencies). Invalid input raises lvstab.InputError (a
ValueError) carrying file, line, column, field_path and the list of problems; a numerical
outcome (no convergence, incomplete count) is the result's status, not an exception.
"""

from ._lvstab import (  # noqa: F401  (re-exported)
    Coalescence,
    DispersionResult,
    FitResult,
    CoupledFlightResult,
    FlightResult,
    FlightSweepResult,
    ImpedanceTable,
    InputError,
    PogoResult,
    PogoSweepResult,
    ScheduledVehicle,
    TrackedMode,
    Vehicle,
    __version__,
    dispersion,
    fit,
    flight,
    flight_sweep,
    impedance,
    load,
    pogo,
    pogo_sweep,
)

__all__ = [
    "Coalescence",
    "DispersionResult",
    "FitResult",
    "CoupledFlightResult",
    "FlightResult",
    "FlightSweepResult",
    "ImpedanceTable",
    "InputError",
    "PogoResult",
    "PogoSweepResult",
    "ScheduledVehicle",
    "TrackedMode",
    "Vehicle",
    "__version__",
    "dispersion",
    "fit",
    "flight",
    "flight_sweep",
    "impedance",
    "load",
    "pogo",
    "pogo_sweep",
]
