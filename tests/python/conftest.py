"""Shared fixtures of the Python tests: where the sources and the built program are.

CTest sets LVSTAB_SOURCE_DIR, LVSTAB_EXECUTABLE and PYTHONPATH (the built package)."""

import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("LVSTAB_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
EXECUTABLE = os.environ.get("LVSTAB_EXECUTABLE", str(SOURCE_DIR / "build" / "lvstab"))


def example(name):
    return str(SOURCE_DIR / "examples" / name)


def run_cli(*args):
    """Runs the lvstab program; returns (exit code, stdout, stderr)."""
    done = subprocess.run([EXECUTABLE, *map(str, args)], capture_output=True, text=True)
    return done.returncode, done.stdout, done.stderr


def cli_json(tmp_path, *args):
    """Runs `lvstab ARGS --json FILE` and returns the JSON document."""
    path = tmp_path / "out.json"
    code, out, err = run_cli(*args, "--json", path)
    assert code in (0, 3), f"lvstab {args}: exit {code}\n{out}\n{err}"
    return json.loads(path.read_text())


@pytest.fixture
def default_example():
    return example("stage1_60s.yaml")
