"""lvstab.pogo: the default example's roots equal the command line's JSON to the last digit."""

import numpy as np
import pytest

import lvstab
from conftest import cli_json, example

# The JSON keys whose values depend on the run (wall-clock times).
TIMING = "timing_s"


def without_timing(d):
    return {k: v for k, v in d.items() if k != TIMING}


@pytest.mark.parametrize("method", ["exact", "fast"])
def test_band_roots_equal_the_cli_json(tmp_path, default_example, method):
    cli = cli_json(tmp_path, "pogo", default_example, "--method", method)
    r = lvstab.pogo(lvstab.load(default_example), method=method)
    cli_band = [complex(e["real"], e["imag"]) for e in cli["eigenvalues"] if e["in_band"]]
    assert len(cli_band) >= 4
    # Bit for bit: the same library call, and JSON numbers written with 17 digits.
    assert r.band_eigenvalues.tolist() == cli_band
    assert without_timing(r.to_dict()) == without_timing(cli)
    assert set(r.to_dict()[TIMING]) == set(cli[TIMING]) - {"total"}


def test_attributes(default_example):
    r = lvstab.pogo(lvstab.load(default_example))
    assert r.method == "exact"
    assert r.status == "ok" and r.stable
    band = r.band_eigenvalues
    assert band.dtype == np.complex128 and band.ndim == 1
    assert r.eigenvalues.shape[0] >= band.shape[0]
    assert np.array_equal(r.eigenvalues[: band.shape[0]], band)
    assert r.frequencies_hz.shape == band.shape and r.damping_ratios.dtype == np.float64
    # Independent of the solver's own bookkeeping: f = Im s / 2 pi, zeta = -Re s / |s|.
    assert np.allclose(r.frequencies_hz, band.imag / (2 * np.pi), rtol=1e-15, atol=0.0)
    assert np.allclose(r.damping_ratios, -band.real / np.abs(band), rtol=1e-14, atol=0.0)
    assert r.least_damping_ratio == r.damping_ratios.min() > 0.0
    assert all(1.0 <= f <= 60.0 for f in r.frequencies_hz)
    assert r.coupled_dofs == 10
    assert "stable" in r.brief_report().lower()


def test_unstable_example(tmp_path):
    path = example("stage1_60s_unstable.yaml")
    r = lvstab.pogo(lvstab.load(path))
    assert not r.stable and r.least_damping_ratio < 0.0
    assert r.to_dict()["stable"] is False


def test_band_override_and_bad_options(default_example):
    v = lvstab.load(default_example)
    narrow = lvstab.pogo(v, fmin_hz=1.0, fmax_hz=20.0)
    assert narrow.to_dict()["band_hz"] == [1.0, 20.0]
    assert all(f <= 20.0 for f in narrow.frequencies_hz)
    with pytest.raises(lvstab.InputError, match="method"):
        lvstab.pogo(v, method="fastest")
    with pytest.raises(lvstab.InputError):
        lvstab.pogo(v, fmin_hz=30.0, fmax_hz=10.0)


def test_vehicle_without_propulsion_is_an_input_error():
    v = lvstab.load(example("flight_slosh_engine.yaml"))
    with pytest.raises(lvstab.InputError, match="'structure' and 'propulsion'"):
        lvstab.pogo(v)
