#!/usr/bin/python3
"""ParaView opens the files of dump mps/h5: a 2-rank run writes three
snapshots, and ParaView's legacy "Xdmf Reader" and its XDMF3 readers (as
pvpython sees them) must each show, at every time step, as many points and as
many cells as the snapshot has particles.  The XDMF3 readers see no cell
unless the Polyvertex topology lists its vertices.

Skips (exit 77) when pvpython (Debian package paraview, optional) is not
installed.
"""
import os
import shutil
import subprocess
import sys
import tempfile

import h5py

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import mpsdem_run as R  # noqa: E402

SKIP = 77
INPUT = """\
units       si
dimension   2
boundary    p f p
atom_style  sphere
atom_modify map array sort 0 0.0
read_data   parity.data
group       water type 1
group       wall  type 2
group       dummy type 3
neighbor    0.005 bin
neigh_modify delay 0 every 1 check yes binsize 0.02
timestep    5e-4
fix         water water mps l0 0.01 rho 1000 gravity 0 -9.81 0 wall wall dummy dummy
dump        h5 all mps/h5 5 snap.h5
run         10
"""
READERS = ("XDMFReader", "Xdmf3ReaderT", "Xdmf3ReaderS")


def pvpython(script, xdmf):
    """Output of pvpython on the file; again under xvfb-run when it fails
    without a display."""
    cmd = [shutil.which("pvpython"), script, xdmf]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          errors="replace", timeout=300)
    if proc.returncode != 0 and shutil.which("xvfb-run"):
        proc = subprocess.run(["xvfb-run", "-a"] + cmd, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True, errors="replace", timeout=300)
    if proc.returncode != 0:
        print(proc.stdout[-3000:])
        sys.exit(f"FAIL: pvpython could not read {xdmf} (exit {proc.returncode})")
    return proc.stdout


def main():
    if not shutil.which("pvpython"):
        print("SKIP: pvpython not installed (apt-get install paraview; optional)")
        return SKIP
    with tempfile.TemporaryDirectory() as work:
        subprocess.run(["/usr/bin/python3", os.path.join(HERE, "..", "parity", "make_data.py"),
                        "channel", os.path.join(work, "parity.data")], check=True)
        with open(os.path.join(work, "in.dump"), "w") as f:
            f.write(INPUT)
        proc = subprocess.run(R.mpirun_prefix(2) + [R.launcher("lammps"), "-in", "in.dump",
                              "-log", "none", "-screen", "none"], cwd=work)
        if proc.returncode != 0:
            sys.exit("FAIL: the dump run did not finish")
        with h5py.File(os.path.join(work, "snap.h5"), "r") as h5:
            counts = [len(h5[k]["id"]) for k in sorted(h5, key=lambda s: int(s[5:]))]
        out = pvpython(os.path.join(HERE, "read_xdmf.py"), os.path.join(work, "snap.xdmf"))
    failures = 0
    for name in READERS:
        rows = [line.split() for line in out.splitlines() if line.startswith("COUNT " + name + " ")]
        seen = [(int(r[3]), int(r[4])) for r in rows]
        ok = seen == [(n, n) for n in counts]
        failures += not ok
        print(f"{'ok  ' if ok else 'FAIL'} {name}: (points, cells) per step {seen}, "
              f"particles {counts}")
    if failures:
        print(out[-2000:])
    print(f"{len(READERS) - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
