"""POGO stability of the shipped vehicles from Python, and a sweep of the analysis band.

    PYTHONPATH=build/python python3 examples/python_pogo.py [MODEL.yaml ...]

Prints, for each model (default: the three shipped POGO examples), the band roots
(frequency, damping ratio) and the verdict; a file with problems is reported with the field
path of each problem. Then evaluates the default example's thrust entry R41(j omega)
(F4 per pump-node velocity) on 600 frequencies in one vectorized call.
"""

import pathlib
import sys

import numpy as np

import lvstab

EXAMPLES = pathlib.Path(__file__).resolve().parent


def report(path):
    try:
        vehicle = lvstab.load(str(path))
    except lvstab.InputError as error:
        print(f"{path}: rejected at {error.file}:{error.line}: {error.field_path}")
        for problem in error.problems:
            print(f"  {problem['field_path']}: {problem['message']}")
        return None
    result = lvstab.pogo(vehicle, method="exact")
    print(f"{vehicle.name}: {result.coupled_dofs} structural DOFs, status {result.status}")
    for f_hz, zeta in zip(result.frequencies_hz, result.damping_ratios):
        print(f"  {f_hz:8.3f} Hz   damping ratio {zeta:+.4f}")
    print(f"  -> POGO {'STABLE' if result.stable else 'UNSTABLE'}, "
          f"least damping ratio {result.least_damping_ratio:+.4f}")
    return result


def main(paths):
    if not paths:
        paths = [EXAMPLES / name for name in
                 ("stage1_60s.yaml", "stage1_60s_distributed.yaml", "stage1_60s_unstable.yaml")]
    for path in paths:
        report(path)
    # R(j omega) of the default example, vectorized over the frequencies.
    vehicle = lvstab.load(str(EXAMPLES / "stage1_60s.yaml"))
    f_hz = np.linspace(1.0, 60.0, 600)
    thrust = vehicle.impedance(2j * np.pi * f_hz)[:, 3, 1]   # F4 / xdot_pump
    magnitude = np.abs(thrust)
    print(f"|R41(j omega)| over 1-60 Hz: {magnitude.min():.3g} .. {magnitude.max():.3g} N s/m")


if __name__ == "__main__":
    main(sys.argv[1:])
