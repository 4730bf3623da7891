"""POGO along the flight from Python: the sweep of a scheduled vehicle, its tracked modes.

    PYTHONPATH=build/python python3 examples/python_pogo_sweep.py [MODEL.yaml [T0 DT T1]]

Reads a model whose masses, liquid height and pressures are tables over flight time (default
examples/stage1_pogo_sweep.yaml), runs the exact POGO analysis at T0, T0 + DT, ..., T1
(default 0, 10, 150 s) as `lvstab pogo MODEL --sweep T0:DT:T1` does, and prints each tracked
mode's frequency and damping ratio along the flight, the least damped time, coalescences of
feed and structure modes and the verdict. The tracked modes are NumPy arrays: one row per
mode, one column per time (NaN where a mode is not tracked).
"""

import pathlib
import sys

import numpy as np

import lvstab

EXAMPLES = pathlib.Path(__file__).resolve().parent


def main(args):
    path = args[0] if args else str(EXAMPLES / "stage1_pogo_sweep.yaml")
    t0, dt, t1 = (float(x) for x in args[1:4]) if len(args) >= 4 else (0.0, 10.0, 150.0)
    vehicle = lvstab.load(path)          # a ScheduledVehicle when the file has tables
    if isinstance(vehicle, lvstab.ScheduledVehicle):
        print(f"{path}: tables over {vehicle.time_range} s in {vehicle.scheduled_fields}")
    sweep = lvstab.pogo_sweep(vehicle, t0, dt, t1)
    times = sweep.times_s
    fmin, fmax = sweep.band_hz
    print(f"{times.size} times from {times[0]} to {times[-1]} s, band {fmin}-{fmax} Hz, "
          f"status {sweep.status}")
    for mode in sweep.modes:
        if not mode.in_band.any():
            continue
        k = int(np.argmin(mode.damping_ratio))
        print(f"  mode {mode.id:2d} {mode.name or '(unnamed)'}:")
        print(f"     f {mode.frequency_hz[0]:7.3f} -> {mode.frequency_hz[-1]:7.3f} Hz over "
              f"{mode.time_s[0]:g}-{mode.time_s[-1]:g} s; least damping ratio "
              f"{mode.damping_ratio[k]:+.4f} at {mode.time_s[k]:g} s")
    f = sweep.frequency_hz
    in_band = np.where((f >= fmin) & (f <= fmax), sweep.damping_ratio, np.nan)
    worst = np.nanargmin(np.nanmin(in_band, axis=0))
    print(f"least damped time: {times[worst]:g} s (damping ratio {np.nanmin(in_band):+.4f})")
    for c in sweep.coalescences:
        print(f"coalescence: feed mode {c.feed_mode} with structure mode {c.structure_mode}, "
              f"{c.start_time_s:g}-{c.end_time_s:g} s, closest at {c.closest_time_s:g} s")
    if not sweep.coalescences:
        print("no coalescence (no feed mode within 5% of a structure mode)")
    growth = sweep.first_growth_time_s
    print("VERDICT: POGO STABLE at every time" if growth is None
          else f"VERDICT: POGO UNSTABLE: a root first grows at {growth:g} s")


if __name__ == "__main__":
    main(sys.argv[1:])
