#!/usr/bin/python3
"""The dry collapse of the cylinder stack, quick variant (to 0.1 s after the
gate starts), three ways through tools/validate:

  (a) plain liggghts     tools/validate cylinders_dry --quick --host liggghts --plain
  (b) liggghts_mps       tools/validate cylinders_dry --quick --host liggghts
  (c) lmp_mps            tools/validate cylinders_dry --quick --host lammps

Checks: (a) and (b) wrote byte-identical dumps, each with the expected
snapshots of 33 cylinders; each of the three runs keeps its 33 cylinders inside
the tank in every snapshot (and passes the case's acceptance).  The comparison
is checked on a copy of (b)'s dump with one digit changed, which it must call
different.

  check.py [--perturb-b D]   give (b) random initial displacements up to D m
                             (the test must then fail: a demonstration)
"""
import argparse
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools"))
sys.path.insert(0, os.path.join(ROOT, "tools", "cases"))
import cylinders_dry as C  # noqa: E402

RUNS = (("a", ["--host", "liggghts", "--plain"]), ("b", ["--host", "liggghts"]),
        ("c", ["--host", "lammps"]))
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def validate(name, argv, extra):
    tag = f"test-coupled-dry-{name}"
    cmd = ["/usr/bin/python3", os.path.join(ROOT, "tools", "validate"), "cylinders_dry", "--quick",
           "--tag", tag] + argv + extra
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          errors="replace")
    check(proc.returncode == 0, f"({name}) {' '.join(argv)}: validate exit status {proc.returncode} "
          "(0: ran and kept the 33 cylinders in the tank)")
    if proc.returncode != 0:
        print(proc.stdout[-3000:])
    return os.path.join(ROOT, "examples", "cylinders_dry", "out", tag, C.DUMP)


def first_difference(path_a, path_b):
    """None when the two files are byte-identical, else (line number, line a, line b)."""
    with open(path_a, "rb") as fa, open(path_b, "rb") as fb:
        la, lb = fa.read().split(b"\n"), fb.read().split(b"\n")
    for k in range(max(len(la), len(lb))):
        a = la[k] if k < len(la) else b"<end of file>"
        b = lb[k] if k < len(lb) else b"<end of file>"
        if a != b:
            return k + 1, a.decode(errors="replace"), b.decode(errors="replace")
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--perturb-b", type=float, default=0.0)
    args = ap.parse_args()
    dumps = {}
    for name, argv in RUNS:
        extra = ["--set", f"perturb={args.perturb_b}"] if name == "b" and args.perturb_b else []
        dumps[name] = validate(name, argv, extra)
    var = C.variables(True)
    n_expected = int(round((var["t_settle"] + var["t_end"]) / var["dump_dt"])) + 1
    for name, _ in RUNS:
        path = dumps[name]
        if not os.path.exists(path):
            check(False, f"({name}) wrote {path}")
            continue
        snaps = C.read_snapshots(path)
        check(len(snaps) == n_expected, f"({name}) {len(snaps)} snapshots (expected {n_expected})")
        counts = [(step, len(c["x"]), C.in_tank(c)) for step, c in sorted(snaps.items())]
        check(all(n == C.N_CYL and k == C.N_CYL for _, n, k in counts),
              f"({name}) cylinders in the dump / inside the tank per snapshot: "
              + ", ".join(f"step {s}: {n}/{k}" for s, n, k in counts))
    if all(os.path.exists(dumps[n]) for n in ("a", "b")):
        diff = first_difference(dumps["a"], dumps["b"])
        check(diff is None, "(a) plain liggghts and (b) liggghts_mps dumps are byte-identical"
              + ("" if diff is None else f": first difference at line {diff[0]}:\n  (a) {diff[1]}\n"
                 f"  (b) {diff[2]}"))
        # the comparison itself: one changed digit in a copy of (b) must show
        with open(dumps["b"]) as f:
            lines = f.read().split("\n")
        k = max(i for i, l in enumerate(lines) if l.strip() and l[0].isdigit() and len(l.split()) > 3)
        words = lines[k].split(" ")
        x = words[2]
        words[2] = x[:-1] + ("1" if x[-1] != "1" else "2")
        lines[k] = " ".join(words)
        perturbed = dumps["b"] + ".perturbed"
        with open(perturbed, "w") as f:
            f.write("\n".join(lines))
        check(first_difference(dumps["a"], perturbed) is not None,
              f"the comparison sees one digit changed in a copy of (b) (line {k + 1})")
    print(f"{0 if failures else 1} passed, {1 if failures else 0} failed")
    if failures:
        sys.exit(1)


if __name__ == "__main__":
    main()
