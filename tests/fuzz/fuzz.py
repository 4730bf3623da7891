#!/usr/bin/env python3
"""lvstab model-file fuzzer: deterministic mutations of the shipped examples.

Every mutant is a text edit of one example (a number set to a special value, a key deleted
or duplicated, a value replaced by a string / list / empty map / quoted number / deep
nesting / huge array, an id emptied or made unknown, the file truncated or overwritten
with random bytes). Each mutant goes through

    lvstab check MUTANT
    lvstab pogo MUTANT --json OUT
    lvstab flight MUTANT --time T --json OUT --csv PREFIX --frequency-csv OUT

under a wall-clock limit, and a run FAILS when
  * its exit code is outside 0-3 (4 is lvstab's internal error) or it died of a signal,
  * it ran over the time limit or its peak memory went over the memory limit,
  * its output is partial: after exit 0 a requested file is missing, after exit 1 or 2 a
    file was written, after exit 3 some but not all files were written,
  * a JSON file is not strict JSON (NaN, Infinity) or does not parse,
  * a sanitizer reported something on stderr.

Mutant i depends only on (seed, i): the first N mutants of a long run are the mutants of a
short run, and `--only i` reproduces one. Known failures in code owned by other modules are
listed in EXPECTED_FAILURES below (keyed by the mutation and the command); they are
reported but do not fail the run. The exit status is 0 when every failure is expected.

    python3 tests/fuzz/fuzz.py --lvstab build/lvstab --mutants 300
    python3 tests/fuzz/fuzz.py --lvstab build/lvstab --only 17 --keep /tmp/m   # reproduce
"""

from __future__ import annotations

import argparse
import collections
import concurrent.futures
import dataclasses
import json
import os
import random
import re
import resource
import shutil
import signal
import sys
import tempfile
import threading
import time
from pathlib import Path

# ----------------------------------------------------------------------------- mutations

SPECIAL_NUMBERS = [
    "0", "-1", "1e308", "-1e308", "1e-320", "4.9e-324", ".nan", "NaN", ".inf", "-.inf",
    "2147483648", "9223372036854775809", "1e300", "-1e300", "1e-300", "1e30", "-1e20",
    "1e29", "'12'", '"12"', "0x10", "1_000", "abc", "[]", "{}", "[1, 2]", "~", "true",
]
REPLACEMENT_VALUES = [
    "abc", "''", "'12'", "[]", "{}", "[1, 2, 3]", "{a: 1}", "~", "-1", "0", ".nan", "true",
]
ID_VALUES = ["''", "no_such_id", "'12'", "[]", "{}"]
ID_KEYS = {"id", "node", "between", "name", "from", "to", "plane", "type", "method"}
ALLOW_IMPLAUSIBLE_FRACTION = 1.0 / 3.0
HUGE_ARRAY_SIZES = [10_000, 100_000, 1_000_000]
DEEP_NESTING_DEPTHS = [200, 5_000, 100_000]

NUMBER_RE = re.compile(r"(?<![\w.\-+])-?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w.])")
KEY_RE = re.compile(r"([A-Za-z_][A-Za-z0-9_]*):(?=\s)")


def code_spans(text: str) -> list[tuple[int, int]]:
    """(start, end) of the non-comment part of every line."""
    spans = []
    pos = 0
    for line in text.splitlines(keepends=True):
        body = line.rstrip("\r\n")
        quote = None
        cut = len(body)
        for i, ch in enumerate(body):
            if quote:
                if ch == quote:
                    quote = None
            elif ch in "'\"":
                quote = ch
            elif ch == "#" and (i == 0 or body[i - 1] in " \t"):
                cut = i
                break
        spans.append((pos, pos + cut))
        pos += len(line)
    return spans


def line_col(text: str, offset: int) -> tuple[int, int]:
    line = text.count("\n", 0, offset) + 1
    col = offset - (text.rfind("\n", 0, offset) + 1) + 1
    return line, col


def value_end(text: str, start: int) -> int:
    """End of the YAML value that starts at `start` (flow collection or plain scalar)."""
    if start < len(text) and text[start] in "[{":
        depth = 0
        quote = None
        for i in range(start, len(text)):
            ch = text[i]
            if quote:
                if ch == quote:
                    quote = None
            elif ch in "'\"":
                quote = ch
            elif ch in "[{":
                depth += 1
            elif ch in "]}":
                depth -= 1
                if depth == 0:
                    return i + 1
        return len(text)
    i = start
    while i < len(text) and text[i] not in ",]}\n#":
        i += 1
    while i > start and text[i - 1] in " \t\r":
        i -= 1
    return i


def block_end(text: str, line_start: int) -> int:
    """End of a block-style entry: its line and every following line indented deeper."""
    first_end = text.find("\n", line_start)
    if first_end < 0:
        return len(text)
    line = text[line_start:first_end]
    indent = len(line) - len(line.lstrip(" -"))
    pos = first_end + 1
    while pos < len(text):
        nxt = text.find("\n", pos)
        nxt = len(text) if nxt < 0 else nxt
        body = text[pos:nxt]
        stripped = body.strip()
        if stripped and not stripped.startswith("#"):
            if len(body) - len(body.lstrip(" ")) <= indent:
                break
        pos = nxt + 1
    return min(pos, len(text))


@dataclasses.dataclass
class Site:
    kind: str  # "number" or "key"
    start: int
    end: int  # end of the value
    key: str = ""
    key_start: int = 0


def find_sites(text: str) -> list[Site]:
    sites = []
    for a, b in code_spans(text):
        segment = text[a:b]
        for m in NUMBER_RE.finditer(segment):
            sites.append(Site("number", a + m.start(), a + m.end()))
        for m in KEY_RE.finditer(segment):
            value_start = a + m.end()
            while value_start < b and text[value_start] == " ":
                value_start += 1
            sites.append(Site("key", value_start, value_end(text, value_start) if value_start < b
                              else value_start, m.group(1), a + m.start()))
    return sites


def in_flow(text: str, offset: int) -> bool:
    """True when `offset` is inside a flow collection ({...} or [...]) on its line or above."""
    depth = 0
    for a, b in code_spans(text[:offset] + "\n"):
        for ch in text[a:min(b, offset)]:
            if ch in "[{":
                depth += 1
            elif ch in "]}":
                depth -= 1
    return depth > 0


def deep(depth: int) -> str:
    return "[" * depth + "1" + "]" * depth


def huge(size: int) -> str:
    return "[" + ", ".join(["1.0"] * size) + "]"


@dataclasses.dataclass
class Mutant:
    index: int
    example: str
    description: str  # stable key: example, place and edit
    text: str  # the mutated file; bytes mutations hold one character per byte (latin-1)
    must_fail: tuple[str, ...] = ()  # hand cases: commands that must not exit 0
    not_stable: bool = False  # hand cases: `pogo` must not print "POGO STABLE"

    def data(self) -> bytes:
        if " bytes at " in self.description:
            return self.text.encode("latin-1")
        return self.text.encode("utf-8")


def mutate(index: int, seed: int, examples: dict[str, str]) -> Mutant:
    """Mutant `index`; one in three also says `allow_implausible: true`, so that values
    inside the valid but outside the plausible range reach the solvers."""
    rng = random.Random(seed * 1_000_003 + index)
    mutant = mutate_text(rng, index, examples)
    if rng.random() < ALLOW_IMPLAUSIBLE_FRACTION and " bytes at " not in mutant.description:
        mutant.text = "allow_implausible: true\n" + mutant.text
        mutant.description += " +allow_implausible"
    return mutant


def mutate_text(rng: random.Random, index: int, examples: dict[str, str]) -> Mutant:
    name = rng.choice(sorted(examples))
    text = examples[name]
    sites = find_sites(text)
    numbers = [s for s in sites if s.kind == "number"]
    keys = [s for s in sites if s.kind == "key"]
    ids = [s for s in keys if s.key in ID_KEYS]
    op = rng.choices(
        ["number", "number", "number", "delete", "duplicate", "replace", "id", "huge", "deep",
         "truncate", "bytes"],
        weights=[3, 3, 3, 2, 2, 2, 2, 0.5, 0.5, 1, 1])[0]

    def place(offset: int) -> str:
        line, col = line_col(text, offset)
        return f"{name}:{line}:{col}"

    if op == "number" and numbers:
        s = rng.choice(numbers)
        value = rng.choice(SPECIAL_NUMBERS)
        return Mutant(index, name, f"{place(s.start)} number {text[s.start:s.end]} -> {value}",
                      text[:s.start] + value + text[s.end:])
    if op == "id" and ids:
        s = rng.choice(ids)
        value = rng.choice(ID_VALUES)
        old = text[s.start:s.end]
        if old.startswith("["):  # between: [a, b] -> replace one end
            parts = old[1:-1].split(",")
            k = rng.randrange(len(parts))
            parts[k] = " " + value if k else value
            value = "[" + ",".join(parts) + "]"
        return Mutant(index, name, f"{place(s.start)} {s.key}: {old[:40]} -> {value[:40]}",
                      text[:s.start] + value + text[s.end:])
    if op in ("delete", "duplicate") and keys:
        s = rng.choice(keys)
        if in_flow(text, s.key_start):
            a, b = s.key_start, s.end
            entry = text[a:b]
            if op == "delete":
                # drop the entry and one neighbouring comma
                if b < len(text) and text[b] == ",":
                    b += 1
                new = text[:a] + text[b:]
            else:
                new = text[:b] + ", " + entry + text[b:]
        else:
            line_start = text.rfind("\n", 0, s.key_start) + 1
            a, b = line_start, block_end(text, line_start)
            entry = text[a:b]
            if op == "delete":
                prefix = text[a:s.key_start]
                # deleting the first key of a "- key:" item keeps the dash
                new = text[:a] + (prefix if "-" in prefix else "") + text[b:]
                if "-" in prefix:
                    new = text[:a] + prefix + "{}\n" + text[b:]
            else:
                dup = entry.replace("-", " ", 1) if "-" in text[a:s.key_start] else entry
                new = text[:b] + dup + text[b:]
        return Mutant(index, name, f"{place(s.key_start)} {op} key {s.key}", new)
    if op in ("replace", "huge", "deep") and keys:
        s = rng.choice(keys)
        if op == "replace":
            value = rng.choice(REPLACEMENT_VALUES)
            label = value
        elif op == "huge":
            size = rng.choice(HUGE_ARRAY_SIZES)
            value, label = huge(size), f"a list of {size} numbers"
        else:
            depth = rng.choice(DEEP_NESTING_DEPTHS)
            value, label = deep(depth), f"nesting {depth} deep"
        if s.start == s.end:  # a block value: replace the indented block below the key
            line_start = text.rfind("\n", 0, s.key_start) + 1
            end = block_end(text, line_start)
            new = text[:s.start] + " " + value + "\n" + text[end:]
        else:
            new = text[:s.start] + value + text[s.end:]
        return Mutant(index, name, f"{place(s.key_start)} {s.key}: -> {label}", new)
    if op == "truncate":
        cut = rng.randrange(len(text))
        return Mutant(index, name, f"{name} truncated at byte {cut}", text[:cut])
    # random bytes: overwrite a few bytes (NUL, high bytes, YAML punctuation)
    data = bytearray(text.encode())
    count = rng.randint(1, 8)
    positions = sorted(rng.randrange(len(data)) for _ in range(count))
    for p in positions:
        data[p] = rng.choice([0, 0xFF, 0xC3, ord("{"), ord("]"), ord(":"), ord("&"), ord("*"),
                              ord("\t"), ord("\n"), ord("'"), rng.randrange(256)])
    return Mutant(index, name, f"{name} bytes at {positions}",
                  data.decode("latin-1"))


# ----------------------------------------------------------------------------- hand cases

@dataclasses.dataclass
class HandCase:
    name: str
    example: str
    old: str  # replaced once by `new`; the file also gets `allow_implausible: true`
    new: str
    must_fail: tuple[str, ...] = ()
    not_stable: bool = False


# Run before the random mutants (indices -1, -2, ...) unless --only or --no-hand is given.
HAND_CASES: list[HandCase] = [
    # issue 18: a 1e-300 m/s velocity hung `flight --time 0`; now "ill-conditioned".
    HandCase("aero.velocity 1e-300", "flight_slosh_engine.yaml", "velocity: 420.0",
             "velocity: 1e-300", must_fail=("check", "flight")),
    # issue 18: a 1e-300 m/s wave speed gave "POGO STABLE"; now "ill-conditioned".
    HandCase("wave_speed 1e-300", "stage1_60s.yaml", "wave_speed: 900.0", "wave_speed: 1e-300",
             must_fail=("check", "pogo"), not_stable=True),
    # issue 18: the other flight hangs (argChange recursion).
    HandCase("engine.inertia_about_gimbal 1e300", "flight_slosh_engine.yaml",
             "inertia_about_gimbal: 2500.0", "inertia_about_gimbal: 1e300"),
    HandCase("engine.cg_from_gimbal -1e300", "flight_slosh_engine.yaml", "cg_from_gimbal: 0.8",
             "cg_from_gimbal: -1e300"),
    # issue 18: a band far beyond the model must not be called stable.
    HandCase("pogo.fmax_hz 1e5", "stage1_60s.yaml", "fmax_hz: 60.0", "fmax_hz: 1.0e5",
             must_fail=(), not_stable=True),
]


def hand_mutants(examples: dict[str, str]) -> list[Mutant]:
    out = []
    for k, h in enumerate(HAND_CASES):
        text = examples.get(h.example, "")
        if h.old not in text:
            continue  # the example changed: the case is reported missing by the self-check
        out.append(Mutant(-1 - k, h.example, f"hand: {h.name}",
                          "allow_implausible: true\n" + text.replace(h.old, h.new, 1),
                          must_fail=h.must_fail, not_stable=h.not_stable))
    return out


# ----------------------------------------------------------------------------- known failures

# Failures in code owned by other modules, keyed by (mutation description, command). Each is
# reported in the summary but does not fail the run. The coordinator removes entries as the
# owners' fixes are merged; an entry that no longer fails is listed as "now passes".
EXPECTED_FAILURES: dict[tuple[str, str], str] = {
    # (empty: the balanceInPlace hang of a 1e-300 kg vehicle is fixed -- the scaling loops
    # skip non-finite norms and are capped -- and the eigen failure after it is an input
    # error naming the flight section.)
}

# ----------------------------------------------------------------------------- running


@dataclasses.dataclass
class Run:
    mutant: Mutant
    command: str
    exit_code: int | None = None  # None: timeout
    signal: int | None = None
    seconds: float = 0.0
    max_rss_mb: float = 0.0
    problems: list[str] = dataclasses.field(default_factory=list)
    stderr_tail: str = ""


def strict_json(path: Path) -> str | None:
    """None when `path` holds strict JSON, else the reason."""
    def reject(token: str):
        raise ValueError(f"non-strict JSON token {token}")
    try:
        json.loads(path.read_text(encoding="utf-8"), parse_constant=reject)
    except (ValueError, UnicodeDecodeError) as e:
        return f"{path.name}: {e}"
    return None


def run_one(lvstab: str, mutant: Mutant, command: str, workdir: Path, args) -> Run:
    model = workdir / f"m{mutant.index}.yaml"
    out = workdir / f"out_{mutant.index}_{command}"
    if out.exists():
        shutil.rmtree(out)
    out.mkdir()
    outputs: list[Path] = []
    argv = [lvstab, command, str(model)]
    if command == "pogo":
        outputs = [out / "result.json"]
        argv += ["--json", str(outputs[0])]
    elif command == "flight":
        outputs = [out / "result.json", out / "frequency.csv"]
        argv += ["--time", str(args.flight_time), "--json", str(outputs[0]), "--frequency-csv",
                 str(outputs[1]), "--csv", str(out / "resp")]
    run = Run(mutant, command)
    memory_bytes = args.memory_limit_mb * 1024 * 1024

    def limits():
        os.setsid()
        if memory_bytes > 0:
            resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))

    stdout_path = out / "stdout.txt"
    stderr_path = out / "stderr.txt"
    with open(stdout_path, "wb") as so, open(stderr_path, "wb") as se:
        start = time.monotonic()
        pid = os.fork()
        if pid == 0:  # child
            try:
                os.dup2(so.fileno(), 1)
                os.dup2(se.fileno(), 2)
                limits()
                os.execv(argv[0], argv)
            finally:
                os._exit(127)
        timed_out = threading.Event()

        def kill():
            timed_out.set()
            try:
                os.killpg(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        timer = threading.Timer(args.time_limit, kill)
        timer.start()
        _, status, usage = os.wait4(pid, 0)
        timer.cancel()
        run.seconds = time.monotonic() - start
    run.max_rss_mb = usage.ru_maxrss / 1024.0
    stderr = stderr_path.read_text(encoding="utf-8", errors="replace")
    run.stderr_tail = stderr[-600:]
    if timed_out.is_set():
        run.problems.append(f"over the time limit ({args.time_limit:g} s)")
    elif os.WIFSIGNALED(status):
        run.signal = os.WTERMSIG(status)
        run.problems.append(f"killed by signal {run.signal}")
    else:
        run.exit_code = os.WEXITSTATUS(status)
        if run.exit_code not in (0, 1, 2, 3):
            run.problems.append(f"exit code {run.exit_code}")
    if run.max_rss_mb > args.report_memory_mb:
        run.problems.append(f"peak memory {run.max_rss_mb:.0f} MB")
    if re.search(r"runtime error:|AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer",
                 stderr):
        run.problems.append("sanitizer report")
    if run.exit_code is not None:
        written = [p for p in outputs if p.exists()]
        if command == "flight":
            written += sorted(out.glob("resp_*.csv"))
        expected = len(outputs) + (3 if command == "flight" else 0)
        if run.exit_code == 0 and len(written) < len(outputs):
            run.problems.append("exit 0 but a requested output is missing")
        if run.exit_code in (1, 2) and written:
            run.problems.append(f"exit {run.exit_code} but wrote {[p.name for p in written]}")
        if run.exit_code == 3 and written and command == "pogo" and len(written) < expected:
            run.problems.append(f"exit 3 with partial output {[p.name for p in written]}")
        if run.exit_code == 0 and command in mutant.must_fail:
            run.problems.append("hand case accepted (exit 0)")
        if mutant.not_stable and command == "pogo" and "POGO STABLE" in stdout_path.read_text(
                encoding="utf-8", errors="replace"):
            run.problems.append("hand case said POGO STABLE")
        if run.exit_code == 1 and "error" not in stderr:
            run.problems.append("exit 1 without an error message")
        for p in written:
            if p.suffix == ".json":
                reason = strict_json(p)
                if reason:
                    run.problems.append(reason)
    if not args.keep:
        shutil.rmtree(out, ignore_errors=True)
    return run


def outcome_kind(run: Run) -> str:
    if run.exit_code is None and run.signal is None:
        return "timeout"
    if run.signal is not None:
        return f"signal {run.signal}"
    return f"exit {run.exit_code}"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--lvstab", required=True, help="the lvstab program")
    parser.add_argument("--examples", default=str(Path(__file__).resolve().parents[2] /
                                                  "examples"), help="folder of *.yaml models")
    parser.add_argument("--mutants", type=int, default=300)
    parser.add_argument("--first", type=int, default=0, help="index of the first mutant")
    parser.add_argument("--only", type=int, action="append", help="run only these mutants")
    parser.add_argument("--seed", type=int, default=18)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--time-limit", type=float, default=20.0, help="seconds per run")
    parser.add_argument("--memory-limit-mb", type=int, default=3072,
                        help="address-space limit per run (0: none, e.g. under ASan)")
    parser.add_argument("--report-memory-mb", type=float, default=1024.0,
                        help="a run whose peak memory exceeds this fails")
    parser.add_argument("--flight-time", type=float, default=60.0)
    parser.add_argument("--commands", default="check,pogo,flight")
    parser.add_argument("--keep", metavar="DIR", help="keep mutants and outputs in DIR")
    parser.add_argument("--list", action="store_true", help="print the mutations and stop")
    parser.add_argument("--no-hand", action="store_true", help="skip the hand cases")
    args = parser.parse_args()

    examples = {p.name: p.read_text(encoding="utf-8")
                for p in sorted(Path(args.examples).glob("*.yaml"))}
    if not examples:
        print(f"fuzz: no *.yaml in {args.examples}", file=sys.stderr)
        return 2
    indices = args.only or list(range(args.first, args.first + args.mutants))
    hand = hand_mutants(examples)
    if len(hand) != len(HAND_CASES) and Path(args.examples).name == "examples":
        print(f"fuzz: {len(HAND_CASES) - len(hand)} hand case(s) no longer match the "
              "examples; update HAND_CASES", file=sys.stderr)
        return 2
    mutants = [mutate(i, args.seed, examples) for i in indices if i >= 0]
    if args.only:  # negative indices are hand cases
        mutants = [h for h in hand if h.index in args.only] + mutants
    elif not args.no_hand:
        mutants = hand + mutants
    if args.list:
        for m in mutants:
            print(f"{m.index}: {m.description}")
        return 0
    commands = args.commands.split(",")
    lvstab = str(Path(args.lvstab).resolve())
    workdir = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="lvstab-fuzz-"))
    workdir.mkdir(parents=True, exist_ok=True)
    for m in mutants:
        (workdir / f"m{m.index}.yaml").write_bytes(m.data())
    started = time.monotonic()
    runs: list[Run] = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run_one, lvstab, m, c, workdir, args)
                   for m in mutants for c in commands]
        for f in futures:
            runs.append(f.result())
    if not args.keep:
        shutil.rmtree(workdir, ignore_errors=True)
    return summarize(runs, commands, time.monotonic() - started, args)


def summarize(runs: list[Run], commands: list[str], seconds: float, args) -> int:
    counts: dict[str, collections.Counter] = {c: collections.Counter() for c in commands}
    for r in runs:
        counts[r.command][outcome_kind(r)] += 1
    mutant_count = len({r.mutant.index for r in runs})
    print(f"fuzz: {mutant_count} mutants x {len(commands)} commands = {len(runs)} runs in "
          f"{seconds:.1f} s (seed {args.seed}, time limit {args.time_limit:g} s)")
    for c in commands:
        row = ", ".join(f"{k}: {v}" for k, v in sorted(counts[c].items()))
        print(f"  {c:7s} {row}")
    slowest = max(runs, key=lambda r: r.seconds)
    biggest = max(runs, key=lambda r: r.max_rss_mb)
    print(f"  slowest run {slowest.seconds:.1f} s (mutant {slowest.mutant.index} "
          f"{slowest.command}); largest {biggest.max_rss_mb:.0f} MB (mutant "
          f"{biggest.mutant.index} {biggest.command})")
    expected_hit, unexpected = [], []
    for r in runs:
        if not r.problems:
            continue
        key = (r.mutant.description, r.command)
        (expected_hit if key in EXPECTED_FAILURES else unexpected).append(r)
    failing_keys = {(r.mutant.description, r.command) for r in runs if r.problems}
    ran_keys = {(r.mutant.description, r.command) for r in runs}
    now_pass = [k for k in EXPECTED_FAILURES if k in ran_keys and k not in failing_keys]
    kinds = collections.Counter(p.split(" (")[0].split(":")[0] for r in runs for p in r.problems)
    print(f"  failures: {sum(1 for r in runs if r.problems)} ({dict(kinds) or 'none'}); "
          f"expected: {len(expected_hit)}; unexpected: {len(unexpected)}")
    for title, group in (("expected failure (known, owned elsewhere)", expected_hit),
                         ("FAILURE", unexpected)):
        for r in group:
            owner = EXPECTED_FAILURES.get((r.mutant.description, r.command), "")
            print(f"{title}: mutant {r.mutant.index} [{r.mutant.description}] {r.command}: "
                  f"{'; '.join(r.problems)} ({r.seconds:.1f} s){' -- ' + owner if owner else ''}")
            if title == "FAILURE":
                tail = r.stderr_tail.strip().splitlines()[-3:]
                for line in tail:
                    print(f"    | {line[:200]}")
                print(f"    reproduce: python3 tests/fuzz/fuzz.py --lvstab {args.lvstab} "
                      f"--seed {args.seed} --only {r.mutant.index} --commands {r.command} "
                      f"--keep /tmp/lvstab-fuzz-{r.mutant.index}")
    print(f"known failures (EXPECTED_FAILURES, owned elsewhere): {len(EXPECTED_FAILURES)}")
    for key, owner in EXPECTED_FAILURES.items():
        state = ("failed again" if key in failing_keys else
                 "NOW PASSES: remove it" if key in now_pass else "not in this run")
        print(f"  [{state}] {key[1]} on [{key[0]}] -- {owner}")
    return 1 if unexpected else 0


if __name__ == "__main__":
    sys.exit(main())
