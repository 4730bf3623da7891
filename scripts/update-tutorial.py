#!/usr/bin/env python3
"""Re-runs the commands of docs/tutorial.md and rewrites its output blocks (text and exit=N)
with what the program prints now. Run it after a change of the program's output, then review
`git diff docs/tutorial.md` (the prose around the outputs may need an update too).

usage: scripts/update-tutorial.py [LVSTAB_EXECUTABLE]   (default: build/lvstab)
"""

import os
import sys
import tempfile

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(SOURCE_DIR, "tests", "docs"))
import tutorial_doc  # noqa: E402


def main():
    if len(sys.argv) > 2 or (len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help")):
        print(__doc__, file=sys.stderr)
        return 2
    lvstab = sys.argv[1] if len(sys.argv) == 2 else os.path.join(SOURCE_DIR, "build", "lvstab")
    path = os.path.join(SOURCE_DIR, "docs", "tutorial.md")
    with open(path, encoding="utf-8") as f:
        tutorial = tutorial_doc.parse(f.read())
    lines = list(tutorial.lines)
    # Replace from the last block up, so that the earlier line numbers stay valid.
    replacements = []
    with tutorial_doc.lvstab_on_path(lvstab) as bin_dir, \
            tempfile.TemporaryDirectory(prefix="lvstab-tutorial-") as work:
        for step in tutorial.steps:
            code, out = tutorial_doc.run(step, work, bin_dir)
            print(f"$ {tutorial_doc.command_line(step)}  -> exit {code}")
            new_block = [f"```text output exit={code}"] + out.rstrip("\n").split("\n") + ["```"]
            if step.output is None:
                replacements.append((step.command.end + 1, step.command.end + 1, [""] + new_block))
            else:
                replacements.append((step.output.start, step.output.end + 1, new_block))
    for start, end, new in sorted(replacements, reverse=True):
        lines[start:end] = new
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write("\n".join(lines))
    os.replace(tmp, path)
    print(f"rewrote {len(replacements)} output block(s) of {os.path.relpath(path, SOURCE_DIR)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
