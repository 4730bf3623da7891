"""lvstab.fit equals `lvstab fit` on a test case, and recovers known poles."""

import numpy as np
import pytest

import lvstab
from conftest import cli_json

# The known model's poles are recovered to this relative accuracy (noise-free samples).
POLE_ACCURACY = 1e-8

POLES = np.array([-2.0 + 30.0j, -2.0 - 30.0j, -5.0 + 120.0j, -5.0 - 120.0j])
RESIDUES = np.array([[3.0 + 1.0j, -1.0 + 0.5j], [3.0 - 1.0j, -1.0 - 0.5j],
                     [10.0 - 4.0j, 2.0 + 2.0j], [10.0 + 4.0j, 2.0 - 2.0j]])
D = np.array([0.5, -0.25])


def known_response(f_hz):
    s = 2j * np.pi * f_hz
    return (RESIDUES[None, :, :] / (s[:, None, None] - POLES[None, :, None])).sum(axis=1) + D


def write_csv(path, f_hz, h):
    header = ["frequency_hz"] + [f"{p}_{e + 1}" for e in range(h.shape[1]) for p in ("re", "im")]
    with open(path, "w") as out:
        out.write(",".join(header) + "\n")
        for k in range(len(f_hz)):
            row = [repr(float(f_hz[k]))]
            for e in range(h.shape[1]):
                row += [repr(float(h[k, e].real)), repr(float(h[k, e].imag))]
            out.write(",".join(row) + "\n")


@pytest.fixture
def case(tmp_path):
    f = np.linspace(0.5, 40.0, 120)
    h = known_response(f)
    csv = tmp_path / "case.csv"
    write_csv(csv, f, h)
    return f, h, csv


def test_fit_equals_the_command_line(tmp_path, case):
    f, h, csv = case
    cli = cli_json(tmp_path, "fit", csv, "--tolerance", "1e-10")
    r = lvstab.fit(f, h, tolerance=1e-10)
    assert r.order == cli["order"]
    assert r.poles.tolist() == [complex(re, im) for re, im in cli["poles"]]
    assert r.D[0].tolist() == cli["D"]
    assert r.relative_rms_error == cli["relative_rms_error"]
    assert r.status == cli["status"]
    assert r.target_reached == cli["target_reached"]
    cli_residues = np.array(cli["residues"])  # [n][entry] = [re, im]
    assert np.array_equal(r.residues[:, 0, :], cli_residues[..., 0] + 1j * cli_residues[..., 1])


def test_fixed_order_equals_the_command_line(tmp_path, case):
    f, h, csv = case
    cli = cli_json(tmp_path, "fit", csv, "--order", "4")
    r = lvstab.fit(f, h, order=4)
    assert r.poles.tolist() == [complex(re, im) for re, im in cli["poles"]]


def test_fit_recovers_the_known_poles(case):
    f, h, _ = case
    r = lvstab.fit(f, h, tolerance=1e-10)
    assert r.order == 4
    found = np.sort_complex(r.poles)
    expected = np.sort_complex(POLES)
    assert np.all(np.abs(found - expected) <= POLE_ACCURACY * np.abs(expected))
    s = 2j * np.pi * np.array([3.3, 17.0])
    assert np.allclose(r.evaluate(s)[:, 0, :], known_response(np.array([3.3, 17.0])),
                       rtol=1e-8, atol=0.0)


def test_shapes_and_dtypes(case):
    f, h, _ = case
    r = lvstab.fit(f, h, order=4)
    assert r.poles.dtype == np.complex128 and r.poles.shape == (4,)
    assert r.residues.shape == (4, 1, 2) and r.residues.dtype == np.complex128
    assert r.D.shape == (1, 2) and r.D.dtype == np.float64
    square = lvstab.fit(f, h.reshape(-1, 2, 1), order=4)
    assert square.residues.shape == (4, 2, 1)
    assert square.evaluate(np.array([1j, 2j, 3j])).shape == (3, 2, 1)
    single = lvstab.fit(f, h[:, 0], order=2)
    assert single.residues.shape == (2, 1, 1)


def test_bad_data_is_an_input_error(case):
    f, h, _ = case
    with pytest.raises(lvstab.InputError, match="K = len"):
        lvstab.fit(f[:-1], h)
    with pytest.raises(lvstab.InputError, match="1-D"):
        lvstab.fit(f.reshape(-1, 1), h)
    bad = h.copy()
    bad[3, 0] = np.nan
    with pytest.raises(lvstab.InputError):
        lvstab.fit(f, bad)
    with pytest.raises(lvstab.InputError, match="asymptote"):
        lvstab.fit(f, h, asymptote="E")
