"""lvstab.impedance: R(j omega) on the grid of `lvstab impedance`, .to_dict() equal to its
--json and .to_csv() to its --csv (one writer, report/impedance_json.h)."""

import json

import numpy as np
import pytest

import lvstab
from conftest import example, run_cli

# R here at s = 2j pi f from NumPy and in the library from radPerSecondFromHz(f): a few ulps.
IMPEDANCE_AGREEMENT = 1e-13


def cli_outputs(tmp_path, *grid):
    j, c = tmp_path / "r.json", tmp_path / "r.csv"
    code, out, err = run_cli("impedance", example("stage1_60s.yaml"), *grid, "--json", j,
                             "--csv", c)
    assert code == 0, err
    return json.loads(j.read_text()), c.read_text()


@pytest.mark.parametrize("log", [False, True])
def test_to_dict_and_csv_equal_the_cli(tmp_path, log):
    grid = ["--fmin", "2", "--fmax", "50", "--points", "7"] + (["--log"] if log else [])
    cli_json, cli_csv = cli_outputs(tmp_path, *grid)
    t = lvstab.impedance(lvstab.load(example("stage1_60s.yaml")), 2.0, 50.0, 7, log=log)
    assert t.to_dict() == cli_json
    assert t.to_csv() == cli_csv
    assert t.frequency_hz.tolist() == cli_json["frequency_hz"]


def test_shapes_values_and_grid(default_example):
    v = lvstab.load(default_example)
    t = lvstab.impedance(v, 1.0, 60.0, 60)
    f = t.frequency_hz
    assert f.dtype == np.float64 and f.shape == (60,) and len(t) == 60
    assert t.R.dtype == np.complex128 and t.R.shape == (60, 4, 2)
    assert f[0] == 1.0 and f[-1] == 60.0 and np.allclose(np.diff(f), 1.0, rtol=1e-12)
    log = lvstab.impedance(v, 1.0, 100.0, 3, log=True).frequency_hz
    assert np.allclose(log, [1.0, 10.0, 100.0], rtol=1e-15)
    # The same R as Vehicle.impedance at s = j 2 pi f.
    direct = v.impedance(2j * np.pi * f)
    assert np.allclose(t.R, direct, rtol=IMPEDANCE_AGREEMENT, atol=0.0)
    assert len(t.rows) == 4 and len(t.columns) == 2 and t.rows[3].startswith("F4 thrust")


def test_bad_grid_and_vehicle_raise_input_errors(default_example):
    v = lvstab.load(default_example)
    with pytest.raises(lvstab.InputError, match="fmax_hz"):
        lvstab.impedance(v, 10.0, 5.0, 3)
    with pytest.raises(lvstab.InputError, match="points"):
        lvstab.impedance(v, 1.0, 5.0, 1)
    with pytest.raises(lvstab.InputError, match="log"):
        lvstab.impedance(v, 0.0, 5.0, 3, log=True)
    with pytest.raises(lvstab.InputError, match="no 'propulsion' section"):
        lvstab.impedance(lvstab.load(example("flight_slosh_engine.yaml")), 1.0, 5.0, 3)


def test_third_node_adds_a_column(tmp_path):
    # examples/stage1_midline_node.yaml: the lower suction line on fuel_tank_bottom, so R is
    # 4 x 3 (tank node, pump node, fuel_tank_bottom); the labels name the nodes.
    v = lvstab.load(example("stage1_midline_node.yaml"))
    t = lvstab.impedance(v, 1.0, 40.0, 5)
    assert t.R.shape == (5, 4, 3)
    assert t.column_nodes == ["lox_tank_bottom", "lox_pump", "fuel_tank_bottom"]
    assert t.row_nodes == ["lox_tank_bottom", "lox_tank_bottom", "lox_pump", "engine_mount"]
    assert "fuel_tank_bottom" in t.columns[2]
    direct = v.impedance(2j * np.pi * t.frequency_hz)
    assert direct.shape == (5, 4, 3)
    assert np.allclose(t.R, direct, rtol=IMPEDANCE_AGREEMENT, atol=0.0)
    j = tmp_path / "r.json"
    code, _, err = run_cli("impedance", example("stage1_midline_node.yaml"), "--fmin", "1",
                           "--fmax", "40", "--points", "5", "--json", j)
    assert code == 0, err
    assert t.to_dict() == json.loads(j.read_text())
