#!/usr/bin/env python3
"""Random mutations of a device file, each run through `microcomp extract`.

Every mutant must end within the time budget with

  - exit 0 and a parameters.json whose every value is a finite number, or
  - exit 2 (bad input) with every stderr line "microcomp: error: ..." and the first
    one located in the mutant ("<file>:<line>:<col>: <field>: <message>"), or
  - exit 3 (a solve that failed) with its one-line reason,

never a signal, an internal error (exit 4), a run past the budget, or a NaN or
inf in a message. The mutations are seeded, so a failure is reproduced by its
seed and index; the mutant files that failed are kept in the work folder.

    mutate_devices.py --exe MICROCOMP --base DEVICE.yaml --work DIR
                      [--count N] [--seed S] [--jobs J] [--timeout SEC]
                      [--fast] [--skip STAGE ...]

--fast runs the valve on the plate FE (`model: plate`) before mutating, so a
mutant costs about a second; the operators still reach every line of the file.
The summary is one line per operator: mutants, then exit codes.
"""
import argparse
import concurrent.futures
import json
import math
import os
import pathlib
import random
import re
import shutil
import subprocess
import sys
import time

# Values a user (or a broken export) could put where a number, unit or name goes.
HOSTILE_VALUES = [
    "0", "-1", "-0", "1e300", "1e-300", "1e309", "-1e309", "inf", "-inf", "nan", ".nan",
    "2147483648", "-2147483649", "9223372036854775808", "0x1F", "1,5", "1.2.3", "", "~",
    "null", "true", "[]", "{}", "[1, 2]", "{a: 1}", "abc", "'quoted'", "\"\"", "1 mm mm",
    "1 (m", "1 m)", "1 m^99", "1 m^-2147483648", "1 kg", "1 s", "1 Pa", "1 Hz", "1 V",
    "1 deg", "1 um um", "1e3 Gm", "1e-30 fm", "5 µm", "5 \u00b0", "x" * 5000,
    "(" * 200 + "m" + ")" * 200, "\t1", "1\u00a0mm", "\u202e1 mm",
]
UNITS = ["mm", "um", "m", "nm", "km", "Pa", "kPa", "MPa", "GPa", "kHz", "Hz", "V", "kV",
         "deg", "rad", "kg/m^3", "g/cm^3", "Pa s", "m^3", "nl", "sccm", "kg", "s", "K"]
JUNK_LINES = [
    "foo: bar", "- 1", ": :", "[", "{a: [}", "\t", "? [a, b]\n: 1", "&a [*a]", "*undefined",
    "%YAML 9.9", "---", "...", "key: &x\n  - *x", "name: second name", "\x00", "\xff\xfe",
    "valves: 3", "stages: []", "diaphragm: null", "  " * 40 + "deep: 1",
]
NUMBER = re.compile(r"(?<![\w.])-?\d+(\.\d+)?([eE][-+]?\d+)?(?![\w.])")
UNIT = re.compile(r"(?<=\d )(" + "|".join(re.escape(u) for u in sorted(UNITS, key=len,
                                                                          reverse=True)) + r")\b")
SCALAR_VALUE = re.compile(r"(?<=: )[^#\n,{}\[\]]+?(?=\s*(#|,|}|\]|\n|$))")
KEY = re.compile(r"(?m)^(\s*-?\s*\{?)([A-Za-z_][A-Za-z0-9_]*)(?=:)")


def choose_span(rng, pattern, text):
    spans = [m.span() for m in pattern.finditer(text)]
    return rng.choice(spans) if spans else None


def replace_span(text, span, new):
    return text[:span[0]] + new + text[span[1]:]


def mutate_value(rng, text):
    span = choose_span(rng, SCALAR_VALUE, text)
    return replace_span(text, span, rng.choice(HOSTILE_VALUES)) if span else text


def mutate_number(rng, text):
    span = choose_span(rng, NUMBER, text)
    if not span:
        return text
    old = text[span[0]:span[1]]
    choices = ["0", "-" + old.lstrip("-"), old + "e300", old + "e-300", "inf", "nan",
               "1e309", "2147483647", "-2147483648", str(float(old) * 1e-9),
               str(float(old) * 1e9), old + "0000000000000000000000"]
    return replace_span(text, span, rng.choice(choices))


def mutate_unit(rng, text):
    span = choose_span(rng, UNIT, text)
    if not span:
        return text
    return replace_span(text, span, rng.choice(UNITS + ["", "m^65536", "((m", "mm^-1",
                                                         "furlong", "m m m", "um/um"]))


def rename_key(rng, text):
    matches = list(KEY.finditer(text))
    if not matches:
        return text
    m = rng.choice(matches)
    key = m.group(2)
    i = rng.randrange(len(key))
    typo = rng.choice([key[:i] + key[i + 1:], key[:i] + "x" + key[i:], key.upper(),
                       key + "_", "unknown_key"])
    return text[:m.start(2)] + typo + text[m.end(2):]


def lines_op(rng, text):
    lines = text.split("\n")
    if len(lines) < 2:
        return text
    i = rng.randrange(len(lines))
    op = rng.randrange(5)
    if op == 0:
        del lines[i]
    elif op == 1:
        lines.insert(i, lines[i])
    elif op == 2:
        j = rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
    elif op == 3:
        lines[i] = (" " * rng.choice([1, 2, 4])) + lines[i]
    else:
        lines[i] = lines[i].lstrip()
    return "\n".join(lines)


def insert_junk(rng, text):
    lines = text.split("\n")
    lines.insert(rng.randrange(len(lines) + 1),
                 " " * rng.choice([0, 2, 4, 6]) + rng.choice(JUNK_LINES))
    return "\n".join(lines)


def truncate(rng, text):
    return text[:rng.randrange(len(text) + 1)]


def flip_byte(rng, text):
    data = bytearray(text.encode("utf-8", errors="surrogateescape"))
    if not data:
        return text
    data[rng.randrange(len(data))] = rng.randrange(256)
    return data.decode("utf-8", errors="surrogateescape")


OPERATORS = {
    "value": mutate_value,
    "number": mutate_number,
    "unit": mutate_unit,
    "key": rename_key,
    "lines": lines_op,
    "junk": insert_junk,
    "truncate": truncate,
    "byte": flip_byte,
}


def make_mutant(rng, base):
    """One to three operators on the base text; returns (name, text)."""
    names = [rng.choice(sorted(OPERATORS)) for _ in range(rng.choice([1, 1, 2, 3]))]
    text = base
    for name in names:
        text = OPERATORS[name](rng, text)
    return "+".join(names), text


NON_FINITE = re.compile(r"(^|[ (=:'\"])-?(nan|inf)([ ),'\"]|$)", re.IGNORECASE | re.MULTILINE)


def non_finite_values(node, path="parameters"):
    """Paths of non-finite numbers (and missing values) anywhere in parameters.json."""
    found = []
    if isinstance(node, float) and not math.isfinite(node):
        found.append(path)
    elif isinstance(node, dict):
        for k, v in node.items():
            if k == "value" and v is None:
                found.append(path + ".value (null)")
            found += non_finite_values(v, path + "." + str(k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            found += non_finite_values(v, "%s[%d]" % (path, i))
    return found


def judge(rc, err, mutant, out_dir):
    """The reason this run breaks the contract, or None."""
    if rc is None:
        return "no end within the time budget"
    if rc < 0 or rc > 128:
        return "signal %d" % (-rc if rc < 0 else rc - 128)
    if rc not in (0, 2, 3):
        return "exit %d" % rc
    lines = [l for l in err.splitlines() if l.strip()]
    problems = [l for l in lines if l.startswith("microcomp: error: ")]
    if rc in (2, 3) and not problems:
        return "exit %d without a 'microcomp: error:' line" % rc
    if rc == 2:
        if any(not l.startswith("microcomp: error: ") for l in lines):
            return "exit 2 with a line that is not an error line"
        if (mutant.name + ":") not in problems[0]:
            return "exit 2 whose first error is not located in the file"
    # A message may quote the user's own text ('inf mm'); what it says itself must be finite.
    if NON_FINITE.search(re.sub(r"'[^'\n]*'", "''", err)):
        return "a non-finite number in a message"
    if rc == 0:
        params = out_dir / "parameters.json"
        if not params.is_file():
            return "exit 0 without parameters.json"
        bad = non_finite_values(json.loads(params.read_text()))
        if bad:
            return "non-finite values in parameters.json: " + ", ".join(bad[:3])
    return None


def run_one(args, index, name, text):
    mutant = args.work / ("mutant_%04d.yaml" % index)
    mutant.write_bytes(text.encode("utf-8", errors="surrogateescape"))
    out_dir = args.work / ("out_%04d" % index)
    cmd = [str(args.exe), "extract", str(mutant), "-o", str(out_dir), "-q", "--no-plots"]
    for stage in args.skip:
        cmd += ["--skip", stage]
    start = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, timeout=args.timeout,
                           env=dict(os.environ, OMP_NUM_THREADS="1"))
        rc, err = p.returncode, p.stderr.decode("utf-8", errors="replace")
    except subprocess.TimeoutExpired:
        rc, err = None, ""
    seconds = time.monotonic() - start
    reason = judge(rc, err, mutant, out_dir)
    if reason is None:  # keep only what failed
        mutant.unlink()
        shutil.rmtree(out_dir, ignore_errors=True)
    first = err.splitlines()[0] if err.splitlines() else ""
    return index, name, rc, seconds, reason, first


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--exe", type=pathlib.Path, required=True)
    ap.add_argument("--base", type=pathlib.Path, required=True)
    ap.add_argument("--work", type=pathlib.Path, required=True)
    ap.add_argument("--count", type=int, default=40)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--fast", action="store_true")
    ap.add_argument("--skip", action="append", default=[])
    args = ap.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    args.work.mkdir(parents=True)
    base = args.base.read_text()
    if args.fast:
        base = re.sub(r"(?m)^(\s*)model: solid ", r"\1model: plate ", base)
    rng = random.Random(args.seed)
    mutants = [make_mutant(rng, base) for _ in range(args.count)]
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run_one, args, i, n, t) for i, (n, t) in enumerate(mutants)]
        for f in futures:
            results.append(f.result())
    by_operator = {}
    for _, name, rc, _, _, _ in results:
        for op in name.split("+"):
            by_operator.setdefault(op, {}).setdefault("timeout" if rc is None else rc, 0)
            by_operator[op]["timeout" if rc is None else rc] += 1
    for op in sorted(by_operator):
        codes = ", ".join("exit %s: %d" % (k, v) for k, v in sorted(by_operator[op].items(),
                                                                     key=lambda kv: str(kv[0])))
        print("%-9s %s" % (op, codes))
    slowest = max(results, key=lambda r: r[3])
    print("mutants %d (seed %d), slowest %.1f s (mutant %d, %s)" %
          (len(results), args.seed, slowest[3], slowest[0], slowest[1]))
    failures = [r for r in results if r[4] is not None]
    for index, name, rc, seconds, reason, first in failures:
        print("FAIL mutant_%04d.yaml (%s): %s; exit %s after %.1f s: %s" %
              (index, name, reason, rc, seconds, first[:200]))
    print("%d failures" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
