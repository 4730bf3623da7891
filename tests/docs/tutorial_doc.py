"""Reading, running and rewriting docs/tutorial.md (Python 3 standard library only).

The tutorial marks its fenced blocks so that they can be found again:

    ```yaml file=tutorial/small_stage1.yaml         a file, (re)written at that point
    ```yaml file=tutorial/small_stage1.yaml append  more of that file, appended at that point
    ```sh command                                   one command, run with /bin/sh in the work dir
    ```text output exit=0                           what that command printed, and its exit code

Blocks take effect in document order: a command sees the files as written by the file blocks
above it. An output block belongs to the command block just before it. Used by
tests/docs/tutorial_test.py (runs the tutorial, checks the key lines) and by
scripts/update-tutorial.py (re-runs it and rewrites the output blocks).
"""

from __future__ import annotations

import os
import re
import subprocess
import tempfile
from contextlib import contextmanager
from dataclasses import dataclass, field

FENCE = re.compile(r"^```(\S*)(.*)$")
COMMAND_TIMEOUT_S = 300


@dataclass
class Block:
    kind: str  # "file", "command", "output" or "other"
    info: str  # the fence's info string
    start: int  # index of the opening fence line
    end: int  # index of the closing fence line
    text: str  # the lines between the fences, joined with "\n" (trailing newline kept)
    path: str = ""  # kind == "file"
    append: bool = False  # kind == "file": append to the file instead of writing it
    exit_code: int = 0  # kind == "output"


@dataclass
class Step:
    command: Block
    output: Block | None = None
    files_before: list = field(default_factory=list)  # file blocks since the previous command


@dataclass
class Tutorial:
    lines: list
    blocks: list
    files: list = field(default_factory=list)
    steps: list = field(default_factory=list)


class TutorialFormatError(Exception):
    pass


def _classify(info_string, start, end, body):
    words = info_string.split()
    attrs = dict(w.split("=", 1) for w in words if "=" in w)
    flags = {w for w in words if "=" not in w}
    text = "".join(line + "\n" for line in body)
    if "file" in attrs:
        return Block("file", info_string, start, end, text, path=attrs["file"],
                     append="append" in flags)
    if "command" in flags:
        return Block("command", info_string, start, end, text)
    if "output" in flags:
        if "exit" not in attrs or not attrs["exit"].isdigit():
            raise TutorialFormatError(
                f"docs/tutorial.md:{start + 1}: an output block needs exit=N, "
                f"found '{info_string}'")
        return Block("output", info_string, start, end, text, exit_code=int(attrs["exit"]))
    return Block("other", info_string, start, end, text)


def parse(markdown_text):
    lines = markdown_text.split("\n")
    blocks = []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        j = i + 1
        while j < len(lines) and lines[j] != "```":
            j += 1
        if j == len(lines):
            raise TutorialFormatError(f"docs/tutorial.md:{i + 1}: fence not closed")
        info_string = (m.group(1) + m.group(2)).strip()
        blocks.append(_classify(info_string, i, j, lines[i + 1:j]))
        i = j + 1
    tutorial = Tutorial(lines, blocks)
    pending = []
    for b in blocks:
        if b.kind == "file":
            tutorial.files.append(b)
            pending.append(b)
        elif b.kind == "command":
            tutorial.steps.append(Step(b, files_before=pending))
            pending = []
        elif b.kind == "output":
            if not tutorial.steps or tutorial.steps[-1].output is not None:
                raise TutorialFormatError(
                    f"docs/tutorial.md:{b.start + 1}: an output block with no command block "
                    "before it")
            tutorial.steps[-1].output = b
    if pending:
        raise TutorialFormatError(
            f"docs/tutorial.md:{pending[0].start + 1}: a file block after the last command")
    return tutorial


def command_line(step):
    return " ".join(line.strip() for line in step.command.text.strip().splitlines())


def write_file(block, work_dir):
    if os.path.isabs(block.path) or ".." in block.path.split("/"):
        raise TutorialFormatError(
            f"docs/tutorial.md:{block.start + 1}: file path must be relative: {block.path}")
    target = os.path.join(work_dir, block.path)
    os.makedirs(os.path.dirname(target) or work_dir, exist_ok=True)
    with open(target, "a" if block.append else "w", encoding="utf-8") as out:
        out.write(block.text)


def whole_files(tutorial):
    """{path: text} of every file as it stands after all the file blocks."""
    texts = {}
    for f in tutorial.files:
        texts[f.path] = (texts.get(f.path, "") if f.append else "") + f.text
    return texts


@contextmanager
def lvstab_on_path(executable):
    """A temporary directory holding `lvstab` (a link to executable), to put first on PATH."""
    if not os.access(executable, os.X_OK):
        raise TutorialFormatError(f"{executable}: not an executable lvstab")
    with tempfile.TemporaryDirectory(prefix="lvstab-tutorial-bin-") as bin_dir:
        os.symlink(os.path.abspath(executable), os.path.join(bin_dir, "lvstab"))
        yield bin_dir


def run(step, work_dir, lvstab_dir):
    """Writes the step's files, runs its command with lvstab_dir first on PATH; returns
    (exit code, stdout + stderr)."""
    for block in step.files_before:
        write_file(block, work_dir)
    env = dict(os.environ)
    env["PATH"] = lvstab_dir + os.pathsep + env.get("PATH", "")
    done = subprocess.run(["/bin/sh", "-c", command_line(step)], cwd=work_dir, env=env,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          timeout=COMMAND_TIMEOUT_S, check=False)
    return done.returncode, done.stdout.decode("utf-8", errors="replace")


# --- key lines --------------------------------------------------------------------------------

RULE = re.compile(r"^-{10,}$")
REQUIREMENT = re.compile(r"^\s*(\[(PASS|FAIL)\][^:]*:)")
WHOLE_LINE_PREFIXES = ("VERDICT", "wrote ", "closed-loop stability:")
ERROR_PREFIX = "lvstab: error:"


def _normalize(line):
    return " ".join(line.split())


def key_lines(output_text):
    """The lines of an output that must appear in the actual output (whitespace-normalized):
    the VERDICT line, "wrote ..." lines, "<model>: valid", table headers (the line above a rule
    of dashes), the closed-loop stability line, each requirement's name and PASS/FAIL, and the
    start of an error message (up to its first " (")."""
    lines = output_text.splitlines()
    keys = []
    for i, line in enumerate(lines):
        stripped = line.strip()
        if stripped.startswith(WHOLE_LINE_PREFIXES) or stripped.endswith(": valid"):
            keys.append(_normalize(line))
        elif stripped.startswith(ERROR_PREFIX):
            keys.append(_normalize(stripped.split(" (", 1)[0]))
        elif i + 1 < len(lines) and RULE.match(lines[i + 1].strip()) and stripped:
            keys.append(_normalize(line))
        else:
            m = REQUIREMENT.match(line)
            if m:
                keys.append(_normalize(m.group(1)))
    return keys


def missing_key_lines(documented, actual):
    """Key lines of the documented output not found in the actual output (a requirement's
    name and an error's start are matched as a prefix of a line, the others as whole lines)."""
    actual_lines = [_normalize(line) for line in actual.splitlines()]
    missing = []
    for key in key_lines(documented):
        if key.startswith(("[PASS]", "[FAIL]", ERROR_PREFIX)):
            found = any(line.startswith(key) for line in actual_lines)
        else:
            found = key in actual_lines
        if not found:
            missing.append(key)
    return missing


# --- the structure section of a model file ----------------------------------------------------

def structure_section(yaml_text):
    """The `structure:` top-level section of a YAML model as normalized text (comments and
    whitespace removed), or None when the file has none."""
    out = []
    inside = False
    for raw in yaml_text.splitlines():
        line = raw.split("#", 1)[0].rstrip()
        if not line:
            continue
        top_level = not line[0].isspace()
        if top_level:
            inside = line.startswith("structure:")
        if inside:
            out.append("".join(line.split()))
    return "\n".join(out) if out else None


def structure_numbers(section):
    return sorted(float(x) for x in re.findall(r"-?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?", section))
