#!/usr/bin/env python3
"""Checks that fuzz.py catches what it must: it runs fuzz.py against fake programs that
misbehave in one way each and expects a failure of that kind (and none from a well-behaved
fake)."""

import os
import stat
import subprocess
import sys
import tempfile
from pathlib import Path

FUZZ = Path(__file__).resolve().parent / "fuzz.py"

# Each fake: a shell script run as `fake COMMAND MODEL [options]`.
FAKES = {
    "internal error": ('echo "lvstab: internal error" >&2; exit 4', "exit code 4"),
    "signal": ("kill -SEGV $$", "killed by signal 11"),
    "hang": ("sleep 30", "over the time limit"),
    "non-strict JSON": (
        'while [ $# -gt 0 ]; do if [ "$1" = --json ]; then echo \'{"x": NaN}\' > "$2"; fi; '
        "shift; done; exit 0",
        "non-strict JSON token NaN"),
    "partial output": (
        'while [ $# -gt 0 ]; do if [ "$1" = --json ]; then echo "{}" > "$2"; fi; shift; done; '
        'echo "lvstab: error: bad" >&2; exit 1',
        "exit 1 but wrote"),
    "accepts the hand cases": (
        'while [ $# -gt 0 ]; do if [ "$1" = --json ]; then echo "{}" > "$2"; fi; shift; done; '
        'echo "VERDICT: POGO STABLE"; exit 0',
        "hand case"),
    "well-behaved": ('echo "lvstab: error: bad" >&2; exit 1', None),
}


def main() -> int:
    failures = 0
    with tempfile.TemporaryDirectory(prefix="lvstab-fuzz-selftest-") as tmp:
        for name, (body, expected) in FAKES.items():
            fake = Path(tmp) / f"fake_{name.replace(' ', '_')}"
            fake.write_text("#!/bin/sh\nshift 0\n" + body + "\n")
            fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
            run = subprocess.run(
                [sys.executable, str(FUZZ), "--lvstab", str(fake), "--mutants", "2",
                 "--jobs", "2", "--time-limit", "2", "--commands", "pogo"],
                capture_output=True, text=True, timeout=120)
            ok = (run.returncode == 0) if expected is None else (
                run.returncode == 1 and expected in run.stdout)
            print(f"{'ok  ' if ok else 'FAIL'} {name}: exit {run.returncode}")
            if not ok:
                failures += 1
                print(run.stdout[-2000:], run.stderr[-2000:])
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
