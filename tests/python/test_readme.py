"""The README's "Use it from Python" snippet runs as written (from the source directory)."""

import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR


def readme_block(heading, language):
    text = (SOURCE_DIR / "README.md").read_text()
    section = text[text.index(heading):]
    return re.search(r"```" + language + r"\n(.*?)```", section, re.S).group(1)


def test_python_snippet_of_the_readme_runs():
    snippet = readme_block("## Use it from Python", "python")
    done = subprocess.run([sys.executable, "-c", snippet], cwd=SOURCE_DIR, capture_output=True,
                          text=True, env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    assert "STABLE" in done.stdout and "STABLE at every time" in done.stdout


def test_the_example_script_runs():
    done = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / "python_pogo.py")],
                          capture_output=True, text=True, env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    assert "stage1_60s: 10 structural DOFs" in done.stdout
    assert "POGO STABLE" in done.stdout and "POGO UNSTABLE" in done.stdout


def test_the_sweep_example_script_runs():
    done = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / "python_pogo_sweep.py")],
                          capture_output=True, text=True, env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    assert "16 times from 0.0 to 150.0 s, band 1.0-60.0 Hz, status ok" in done.stdout
    assert "structure mode 1" in done.stdout and "VERDICT: POGO STABLE" in done.stdout
