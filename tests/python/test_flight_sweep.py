"""lvstab.flight_sweep: the short-period analysis along the flight, equal to
`lvstab flight MODEL --sweep T0:DT:T1 --json` (one writer, report::flightSweepJson)."""

import numpy as np
import pytest

import lvstab
from conftest import cli_json, example

MODEL = "greensite_lv.yaml"


@pytest.fixture(scope="module")
def vehicle():
    return lvstab.load(example(MODEL))


def test_to_dict_equals_the_cli_json(tmp_path, vehicle):
    cli = cli_json(tmp_path, "flight", example(MODEL), "--sweep", "0:25:150")
    r = lvstab.flight_sweep(vehicle, 0.0, 25.0, 150.0)
    assert r.to_dict() == cli
    assert r.times_s.tolist() == [e["time_s"] for e in cli["sweep"]]


def test_shapes_dtypes_and_one_time_equality(vehicle):
    r = lvstab.flight_sweep(vehicle, 0.0, 50.0, 150.0, plane="pitch")
    assert r.plane == "pitch" and np.array_equal(r.times_s, [0.0, 50.0, 100.0, 150.0])
    assert r.closed_loop_stable.dtype == np.bool_ and r.closed_loop_stable.shape == (4,)
    for a in (r.rigid_gain_margin_db, r.rigid_phase_margin_deg, r.aero_gain_margin_db,
              r.delay_margin_s):
        assert a.dtype == np.float64 and a.shape == (4,)
    assert len(r.results) == 4 and len(r.status) == 4
    # Each time is the one-time analysis of the same frozen plane (the sweep's reused
    # workspace gives identical results, loop_analysis.h).
    one = lvstab.flight(vehicle, time=100.0, plane="pitch")
    assert r.results[2].closed_loop_poles.tolist() == one.closed_loop_poles.tolist()
    margin = one.rigid_gain_margin_db
    assert (np.isnan(r.rigid_gain_margin_db[2]) if margin is None
            else r.rigid_gain_margin_db[2] == margin)


def test_bad_input_raises_input_errors(vehicle):
    with pytest.raises(lvstab.InputError, match="DT > 0"):
        lvstab.flight_sweep(vehicle, 0.0, 0.0, 10.0)
    with pytest.raises(lvstab.InputError):
        lvstab.flight_sweep(vehicle, 0.0, 10.0, 20.0, plane="roll")
    with pytest.raises(lvstab.InputError, match="flight"):
        lvstab.flight_sweep(lvstab.load(example("stage1_60s.yaml")), 0.0, 10.0, 20.0)
