"""lvstab.flight: the frozen-time short-period analysis equals `lvstab flight --time`."""

import numpy as np
import pytest

import lvstab
from conftest import cli_json, example

MODEL = example("greensite_lv.yaml")  # tables over flight time


def test_flight_equals_the_command_line(tmp_path):
    cli = cli_json(tmp_path, "flight", MODEL, "--time", "70")
    r = lvstab.flight(lvstab.load(MODEL), time=70.0)
    assert r.time_s == 70.0 and r.plane == cli["plane"]
    assert r.closed_loop_stable == cli["closed_loop_stable"]
    assert r.status == cli["stability"]["status"]
    for key in ("rigid_gain_margin_db", "rigid_phase_margin_deg", "aero_gain_margin_db",
                "delay_margin_s"):
        assert getattr(r, key) == cli[key], key
    poles = [complex(re, im) for re, im in cli["closed_loop_poles"]]
    assert r.closed_loop_poles.tolist() == poles
    assert r.closed_loop_poles.dtype == np.complex128


def test_stability_agrees_with_the_poles():
    r = lvstab.flight(lvstab.load(MODEL), time=70.0)
    assert r.stable_eigen == bool(np.all(r.closed_loop_poles.real < 0.0))
    assert all(len(q) == 3 for q in r.requirements)


def test_errors():
    v = lvstab.load(MODEL)
    with pytest.raises(lvstab.InputError, match="time"):
        lvstab.flight(v)
    with pytest.raises(lvstab.InputError, match="plane"):
        lvstab.flight(v, time=70.0, plane="roll")
    with pytest.raises(lvstab.InputError, match="flight"):
        lvstab.flight(lvstab.load(example("stage1_60s.yaml")), time=1.0)


def test_frozen_model_needs_no_time(tmp_path):
    frozen = example("flight_slosh_engine.yaml")
    cli = cli_json(tmp_path, "flight", frozen)
    r = lvstab.flight(lvstab.load(frozen))
    assert r.closed_loop_poles.tolist() == [complex(re, im) for re, im in cli["closed_loop_poles"]]


COUPLED = example("flight_coupled.yaml")  # flight.coupled: true


def test_coupled_model_gives_its_loops_and_the_command_lines_json(tmp_path):
    cli = cli_json(tmp_path, "flight", COUPLED, "--time", "60")
    r = lvstab.flight(lvstab.load(COUPLED), time=60.0)
    assert isinstance(r, lvstab.CoupledFlightResult)
    assert r.to_dict() == cli
    assert r.time_s == 60.0
    assert set(r.loops) == {"pitch", "yaw", "roll"}
    for name in ("pitch", "yaw", "roll"):
        loop = getattr(r, name)
        assert isinstance(loop, lvstab.FlightResult)
        assert loop.rigid_phase_margin_deg == r.loops[name].rigid_phase_margin_deg
    assert r.closed_loop_stable == all(getattr(r, n).closed_loop_stable for n in r.loops)
    # Every loop's closed loop is the coupled one.
    assert r.pitch.closed_loop_poles.tolist() == r.closed_loop_poles.tolist()
    with pytest.raises(lvstab.InputError, match="coupled"):
        lvstab.flight(lvstab.load(COUPLED), time=60.0, plane="pitch")
