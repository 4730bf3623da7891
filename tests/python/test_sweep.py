"""lvstab.pogo_sweep: the POGO sweep along the flight, equal to `lvstab pogo --sweep --json`."""

import numpy as np
import pytest

import lvstab
from conftest import cli_json, example

SWEEP_MODEL = "stage1_pogo_sweep.yaml"
# The CLI's and the module's wall times; every other number is the same library call.
WALL_TIME = "seconds"
# A sweep root and the one-time analysis of the same frozen vehicle: both are Newton on the
# exact det T converged to its tolerance, from different starts (the previous time's roots vs
# the fast method's), so they agree to a few ulps of the Newton tolerance, not to the bit.
ONE_TIME_AGREEMENT = 1e-9


def without_wall_times(value):
    if isinstance(value, dict):
        return {k: without_wall_times(v) for k, v in value.items() if k != WALL_TIME}
    if isinstance(value, list):
        return [without_wall_times(v) for v in value]
    return value


@pytest.fixture(scope="module")
def scheduled():
    return lvstab.load(example(SWEEP_MODEL))


@pytest.fixture(scope="module")
def sweep(scheduled):
    return lvstab.pogo_sweep(scheduled, 0.0, 10.0, 150.0)


def test_load_of_a_scheduled_file_gives_a_scheduled_vehicle(scheduled):
    assert isinstance(scheduled, lvstab.ScheduledVehicle)
    assert scheduled.time_range == (0.0, 150.0)
    assert "structure.nodes[3].mass" in scheduled.scheduled_fields
    knots = scheduled.knot_times
    assert knots.dtype == np.float64 and knots[0] == 0.0 and knots[-1] == 150.0
    frozen = scheduled.at(70.0)
    assert isinstance(frozen, lvstab.Vehicle) and frozen.has_structure and frozen.has_propulsion
    with pytest.raises(lvstab.InputError, match=r"outside the model's tables \[0, 150\]"):
        scheduled.at(151.0)
    # A file without tables stays a Vehicle.
    assert isinstance(lvstab.load(example("stage1_60s.yaml")), lvstab.Vehicle)


def test_to_dict_equals_the_cli_json(tmp_path, sweep):
    cli = cli_json(tmp_path, "pogo", example(SWEEP_MODEL), "--sweep", "0:10:150")
    d = sweep.to_dict()
    # To the last digit: the same writer (report::sweepJson), numbers written round-trip.
    assert without_wall_times(d) == without_wall_times(cli)
    assert set(d) == set(cli) and WALL_TIME in d
    assert sweep.times_s.tolist() == cli["times_s"]
    assert [m["name"] for m in cli["modes"]] == sweep.mode_names
    assert sweep.status == cli["status"] and sweep.first_growth_time_s == cli["first_growth_time_s"]


def test_shapes_and_dtypes(sweep):
    times = sweep.times_s
    assert times.dtype == np.float64 and times.shape == (16,)
    assert np.array_equal(times, 10.0 * np.arange(16))   # the grid T0 + k DT
    n_modes = len(sweep.modes)
    assert n_modes >= 4 and sweep.mode_ids.dtype == np.int64
    assert sweep.mode_ids.tolist() == list(range(1, n_modes + 1))
    for grid in (sweep.frequency_hz, sweep.damping_ratio):
        assert grid.shape == (n_modes, times.size) and grid.dtype == np.float64
    assert sweep.stable.dtype == np.bool_ and sweep.stable.shape == times.shape
    assert sweep.fit_iterations.dtype == np.int64 and len(sweep.step_status) == times.size
    assert sweep.band_hz == (1.0, 60.0)
    mode = sweep.modes[0]
    n = mode.steps.size
    assert mode.eigenvalues.dtype == np.complex128 and mode.eigenvalues.shape == (n,)
    for a in (mode.time_s, mode.frequency_hz, mode.damping_ratio, mode.gain_margin,
              mode.mac_with_previous):
        assert a.dtype == np.float64 and a.shape == (n,)
    assert mode.in_band.dtype == np.bool_ and mode.steps.dtype == np.int64
    assert sweep.status == "ok" and sweep.first_growth_time_s is None and sweep.stable.all()
    assert "10 tracked modes" in sweep.brief_report()
    # The example's structure mode 2 crosses a feed mode at 88.58 s (uncoupled frequencies,
    # docs/pogo.md): on this 10 s grid the event is reported around it, between two modes the
    # sweep tracks.
    assert len(sweep.coalescences) >= 1
    for c in sweep.coalescences:
        assert c.feed_mode in sweep.mode_ids.tolist()
        assert c.structure_mode in sweep.mode_ids.tolist()
        assert c.start_time_s <= c.closest_time_s <= c.end_time_s
        assert 0.0 <= c.closest_share <= 0.05
    assert any(abs(c.closest_time_s - 88.58) <= 10.0 for c in sweep.coalescences)


def test_tracks_are_continuous(sweep):
    times = sweep.times_s
    for row, mode in enumerate(sweep.modes):
        steps = mode.steps
        assert np.all(np.diff(steps) == 1), f"mode {mode.id}: its times are not consecutive"
        assert np.array_equal(mode.time_s, times[steps])
        s = mode.eigenvalues
        # Independent of the tracker's bookkeeping: f = Im s / 2 pi, zeta = -Re s / |s|.
        assert np.allclose(mode.frequency_hz, s.imag / (2 * np.pi), rtol=1e-15, atol=0.0)
        assert np.allclose(mode.damping_ratio, -s.real / np.abs(s), rtol=1e-14, atol=0.0)
        # The grid holds the same numbers where the mode is tracked, NaN elsewhere.
        tracked = np.zeros(times.size, dtype=bool)
        tracked[steps] = True
        assert np.array_equal(sweep.frequency_hz[row, tracked], mode.frequency_hz)
        assert np.all(np.isnan(sweep.frequency_hz[row, ~tracked]))
        assert mode.min_mac >= 0.5 and mode.mac_with_previous[0] == 1.0
    # No root belongs to two modes at one time.
    for step in sweep.to_dict()["steps"]:
        ids = [r["mode"] for r in step["roots"] if r["mode"] is not None]
        assert len(ids) == len(set(ids))


def test_tracks_do_not_depend_on_the_time_step(scheduled, sweep):
    # A track is continuous when halving the step follows the same root: the sweep with
    # DT = 5 s has every named mode of the DT = 10 s sweep, with the same roots at the common
    # times where the root is in the band (different warm starts: to the Newton tolerance).
    # Outside the band the tracks may differ: structure mode 4 leaves the band at 90 s
    # through a crossing with a fixed feed-line mode near 63 Hz, and the two steps follow
    # different branches there.
    fine = lvstab.pogo_sweep(scheduled, 0.0, 5.0, 150.0)
    assert np.array_equal(fine.times_s[::2], sweep.times_s)
    by_name = {m.name: m for m in fine.modes if m.name}
    named = [m for m in sweep.modes if m.name]
    assert len(named) >= 4
    for mode in named:
        twin = by_name[mode.name]
        common = np.isin(twin.time_s, mode.time_s)
        assert np.array_equal(twin.time_s[common], mode.time_s)
        band = mode.in_band
        assert band.sum() >= 1
        s = mode.eigenvalues[band]
        near = np.abs(twin.eigenvalues[common][band] - s) <= ONE_TIME_AGREEMENT * np.abs(s)
        assert np.all(near), f"{mode.name}: differs at t = {mode.time_s[band][~near]} s"


def test_each_time_equals_a_one_time_analysis(scheduled, sweep):
    k = 7
    one = lvstab.pogo(scheduled.at(sweep.times_s[k]), method="exact")
    band = one.band_eigenvalues
    in_band_now = [m.eigenvalues[list(m.steps).index(k)] for m in sweep.modes
                   if k in m.steps and m.in_band[list(m.steps).index(k)]]
    assert len(in_band_now) == band.size
    for s in in_band_now:
        assert np.min(np.abs(band - s)) <= ONE_TIME_AGREEMENT * abs(s)


def test_a_plain_vehicle_is_the_same_at_every_time(tmp_path, default_example):
    r = lvstab.pogo_sweep(lvstab.load(default_example), 0.0, 1.0, 2.0, fmax_hz=40.0)
    cli = cli_json(tmp_path, "pogo", default_example, "--sweep", "0:1:2", "--fmax", "40")
    assert without_wall_times(r.to_dict()) == without_wall_times(cli)
    assert r.band_hz == (1.0, 40.0)
    finite = ~np.isnan(r.frequency_hz)
    assert np.all(finite.all(axis=1) | ~finite.any(axis=1))   # each mode at every time
    assert np.allclose(r.frequency_hz[finite.all(axis=1)].std(axis=1), 0.0, atol=1e-9)


def test_bad_times_and_options_raise_input_errors(scheduled):
    with pytest.raises(lvstab.InputError, match="DT > 0"):
        lvstab.pogo_sweep(scheduled, 0.0, 0.0, 10.0)
    with pytest.raises(lvstab.InputError, match="T1 >= T0"):
        lvstab.pogo_sweep(scheduled, 10.0, 1.0, 0.0)
    with pytest.raises(lvstab.InputError, match="outside the model's tables"):
        lvstab.pogo_sweep(scheduled, 100.0, 10.0, 200.0)
    with pytest.raises(lvstab.InputError, match="at most 100000 times"):
        lvstab.pogo_sweep(scheduled, 0.0, 1e-4, 150.0)
    with pytest.raises(lvstab.InputError):
        lvstab.pogo_sweep(scheduled, 0.0, 10.0, 150.0, fmin_hz=30.0, fmax_hz=10.0)
    with pytest.raises(TypeError):
        lvstab.pogo_sweep("not a vehicle", 0.0, 10.0, 150.0)


def test_a_bad_table_names_file_line_and_field_path(tmp_path):
    text = open(example(SWEEP_MODEL)).read()
    bad_text = text.replace("value: [80000.0, 6000.0]", "value: [80000.0, -6000.0]")
    assert bad_text != text
    bad = tmp_path / "bad_sweep.yaml"
    bad.write_text(bad_text)
    line = next(i for i, l in enumerate(bad_text.splitlines(), 1) if "-6000.0" in l)
    with pytest.raises(lvstab.InputError) as info:
        lvstab.load(str(bad))
    e = info.value
    assert (e.file, e.line, e.field_path) == (str(bad), line, "structure.nodes[3].mass.value[1]")
    assert "expected a positive number" in str(e)
