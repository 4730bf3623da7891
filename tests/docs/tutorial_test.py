#!/usr/bin/env python3
"""Runs docs/tutorial.md: writes its files into a temporary directory, runs every command
block there with the built lvstab first on PATH, checks each exit code and the key lines of
each documented output (VERDICT, "wrote ...", table headers, requirements). Also checks that
the tutorial's vehicle is not one of the shipped examples (same structure section) and that
the tutorial shows every step it promises.

usage: tutorial_test.py LVSTAB_EXECUTABLE SOURCE_DIR
"""

import glob
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tutorial_doc  # noqa: E402

REQUIRED_COMMANDS = ("lvstab check", "lvstab modes", "--shapes", "lvstab impedance", "lvstab pogo",
                     "lvstab flight", "--time", "lvstab report")
FIX_HINT = ("if the program's output changed on purpose, run "
            "`python3 scripts/update-tutorial.py build/lvstab` and review the diff of "
            "docs/tutorial.md")


def check_not_an_example(tutorial, source_dir):
    problems = []
    pattern = os.path.join(source_dir, "examples", "**", "*.yaml")
    examples = sorted(glob.glob(pattern, recursive=True))
    for name, text in tutorial_doc.whole_files(tutorial).items():
        mine = tutorial_doc.structure_section(text)
        if mine is None:
            continue
        for path in examples:
            with open(path, encoding="utf-8") as e:
                theirs = tutorial_doc.structure_section(e.read())
            if theirs is None:
                continue
            same_numbers = (tutorial_doc.structure_numbers(theirs)
                            == tutorial_doc.structure_numbers(mine))
            if theirs == mine or same_numbers:
                problems.append(f"{name}: its structure section is that of "
                                f"{os.path.relpath(path, source_dir)}: the tutorial needs a "
                                "vehicle of its own")
    return problems


def check_steps_present(tutorial):
    shown = "\n".join(tutorial_doc.command_line(s) for s in tutorial.steps)
    return [f"docs/tutorial.md: no command block uses `{c}`"
            for c in REQUIRED_COMMANDS if c not in shown]


def run_steps(tutorial, lvstab_dir):
    problems = []
    with tempfile.TemporaryDirectory(prefix="lvstab-tutorial-") as work:
        for step in tutorial.steps:
            where = f"docs/tutorial.md:{step.command.start + 1}"
            cmd = tutorial_doc.command_line(step)
            if step.output is None:
                problems.append(f"{where}: `{cmd}` has no output block after it")
                continue
            code, out = tutorial_doc.run(step, work, lvstab_dir)
            print(f"$ {cmd}  -> exit {code}")
            if code != step.output.exit_code:
                problems.append(f"{where}: `{cmd}` exited with {code}, the tutorial says "
                                f"{step.output.exit_code}; output:\n{out}")
                continue
            for key in tutorial_doc.missing_key_lines(step.output.text, out):
                problems.append(f"{where}: `{cmd}`: expected the line\n    {key}\n  "
                                f"in the output, not found; actual output:\n{out}")
    return problems


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    lvstab = os.path.abspath(sys.argv[1])
    source_dir = os.path.abspath(sys.argv[2])
    path = os.path.join(source_dir, "docs", "tutorial.md")
    with open(path, encoding="utf-8") as f:
        tutorial = tutorial_doc.parse(f.read())
    if not tutorial.files or not tutorial.steps:
        print("docs/tutorial.md: no file or command blocks found", file=sys.stderr)
        return 1
    problems = check_not_an_example(tutorial, source_dir) + check_steps_present(tutorial)
    with tutorial_doc.lvstab_on_path(lvstab) as bin_dir:
        problems += run_steps(tutorial, bin_dir)
    for p in problems:
        print("FAIL: " + p, file=sys.stderr)
    if problems:
        print(FIX_HINT, file=sys.stderr)
        return 1
    print(f"tutorial: {len(tutorial.files)} file block(s), {len(tutorial.steps)} command(s), "
          "all as documented")
    return 0


if __name__ == "__main__":
    sys.exit(main())
