#!/usr/bin/python3
"""Host-level check of dump mps/h5 on both launchers.

Water at rest over a wall in a channel periodic in x (read from a data file
so that atom IDs do not depend on the rank count) runs 10 steps with a
snapshot every 5, on 2 ranks and on 1 rank.  The .h5 is read
with h5py: particle count = atom count, unique IDs, finite fields, time
attributes; every DataItem of the .xdmf must name an existing dataset of the
right shape, the Polyvertex topology must list one vertex per particle (the
"vertices" dataset, 0..n-1); 2 ranks must give the same IDs and positions as
1 rank.  Every particle carries its radius (l0/2 here) and body (molecule
ID, 0 without them).  A missing fix mps must stop the run with a message
that says so.

usage: dump_h5_check.py --bin BUILD/bin [--keep DIR]
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import h5py
import numpy as np

L0 = 0.01
NX, NY = 24, 8           # fluid columns (the periodic length) and rows
STEPS, EVERY = 10, 5

INPUT = """\
units       si
dimension   2
boundary    p f p
atom_style  sphere
atom_modify map array sort 0 0.0
read_data   tank.data
group       water type 1
group       wall  type 2
group       dummy type 3
neighbor    {half} bin
neigh_modify delay 0 every 1 check yes
timestep    5e-4
{fix}
variable    natoms equal count(all)
print       "mpsdem_natoms ${{natoms}}"
thermo      5
dump        h5 all mps/h5 {every} snap.h5 {keywords}
run         {steps}
"""
FIX = ("fix water water mps l0 {l0} rho 1000 nu 1e-6 gravity 0 -9.81 0 wall wall dummy dummy "
       "rtol 1e-12 -mps_ksp_type cg -mps_pc_type jacobi").format(l0=L0)
DT = 5e-4


def write_data(path):
    """Water at rest in a channel periodic in x: one wall row, three dummy rows."""
    atoms = []
    for i in range(NX):
        x = (i + 0.5) * L0
        atoms += [(1, x, (j + 0.5) * L0) for j in range(NY)]
        atoms.append((2, x, -0.5 * L0))
        atoms += [(3, x, -(j + 0.5) * L0) for j in range(1, 4)]
    with open(path, "w") as f:
        f.write("mpsdem dump mps/h5 check: water at rest in a periodic channel\n\n")
        f.write("%d atoms\n3 atom types\n\n" % len(atoms))
        f.write("0 %g xlo xhi\n" % (NX * L0))
        f.write("%g %g ylo yhi\n" % (-4 * L0, (NY + 6) * L0))
        f.write("%g %g zlo zhi\n\nAtoms\n\n" % (-0.5 * L0, 0.5 * L0))
        for k, (t, x, y) in enumerate(atoms, start=1):
            f.write("%d %d %g 1000 %.10g %.10g 0\n" % (k, t, L0, x, y))
    return len(atoms)


def run(launcher, np_, workdir, text, expect_ok=True):
    with open(os.path.join(workdir, "in.test"), "w") as f:
        f.write(text)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    cmd = ["mpirun", "-np", str(np_), "--oversubscribe", launcher, "-in", "in.test", "-log", "log.txt"]
    proc = subprocess.run(cmd, cwd=workdir, env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, encoding="utf-8", errors="replace", timeout=240)
    if expect_ok and proc.returncode != 0:
        raise AssertionError("%s failed (rc %d):\n%s" % (" ".join(cmd), proc.returncode, proc.stdout[-3000:]))
    return proc


def check_xdmf(workdir, h5):
    """Every grid of the .xdmf names datasets that exist with the declared shape."""
    tree = ET.parse(os.path.join(workdir, "snap.xdmf"))
    grids = tree.findall("./Domain/Grid/Grid")
    assert [g.get("Name") for g in grids] == sorted(h5.keys(), key=lambda s: int(s[5:])), \
        "xdmf grids %s do not match the h5 groups %s" % ([g.get("Name") for g in grids], list(h5.keys()))
    for g in grids:
        step = g.get("Name")
        time = float(g.find("Time").get("Value"))
        assert abs(time - h5[step].attrs["time"]) <= 1e-12, "time of %s differs" % step
        n = int(g.find("Topology").get("NumberOfElements"))
        assert g.find("Topology").get("TopologyType") == "Polyvertex"
        # the XDMF3 readers see no cell without the connectivity
        conn = g.find("Topology/DataItem")
        assert conn is not None and conn.text.strip().endswith("/%s/vertices" % step), \
            "%s: the Polyvertex topology lists no vertices" % step
        assert g.find("Topology").get("NodesPerElement") == "1"
        for item in g.iter("DataItem"):
            fname, path = item.text.strip().split(":", 1)
            assert fname == "snap.h5", item.text
            dims = tuple(int(d) for d in item.get("Dimensions").split())
            assert path in h5, "xdmf names %s, which is not in the file" % path
            assert h5[path].shape == dims, "%s: shape %s, xdmf says %s" % (path, h5[path].shape, dims)
            assert dims[0] == n
        names = {a.get("Name") for a in g.findall("Attribute")}
        assert names == {"velocity", "pressure", "density", "type", "surface", "id", "radius",
                         "body"}, names


def check_file(workdir, natoms):
    """Returns {step: (ids, x, pressure)} sorted by id."""
    out = {}
    with h5py.File(os.path.join(workdir, "snap.h5"), "r") as h5:
        steps = sorted(int(k[5:]) for k in h5.keys())
        assert steps == list(range(0, STEPS + 1, EVERY)), "steps in file: %s" % steps
        for s in steps:
            g = h5["step_%d" % s]
            ids = g["id"][()]
            n = len(ids)
            assert n == natoms, "step %d: %d particles, the run has %d atoms" % (s, n, natoms)
            assert len(np.unique(ids)) == n, "step %d: duplicate ids" % s
            assert g["x"].shape == (n, 3) and g["v"].shape == (n, 3)
            for name in ("pressure", "density", "type", "surface"):
                assert g[name].shape == (n,), name
            assert np.array_equal(g["vertices"][()], np.arange(n)), "step %d: vertices are not 0..n-1" % s
            for name in ("x", "v", "pressure", "density"):
                assert np.all(np.isfinite(g[name][()])), "step %d: %s not finite" % (s, name)
            assert abs(g.attrs["time"] - DT * s) < 1e-12, "step %d: time %g" % (s, g.attrs["time"])
            assert set(np.unique(g["surface"][()])) <= {0, 1}
            assert set(np.unique(g["type"][()])) == {1, 2, 3}
            # the data file's diameter l0, and no molecule IDs (atom_style sphere)
            assert g["radius"].shape == (n,) and np.all(g["radius"][()] == 0.5 * L0), \
                "step %d: radius is not l0/2" % s
            assert g["body"].shape == (n,) and np.all(g["body"][()] == 0), "step %d: body is not 0" % s
            order = np.argsort(ids)
            out[s] = (ids[order], g["x"][()][order], g["pressure"][()][order])
        check_xdmf(workdir, h5)
    if out[STEPS][2].max() <= 0.0:
        raise AssertionError("pressure is zero everywhere at step %d" % STEPS)
    return out


def check_host(launcher, root):
    natoms = None
    results = {}
    worst = [0.0, 0.0]
    for np_, keywords in ((2, "fix water"), (1, "")):   # the fix keyword and the default lookup
        workdir = os.path.join(root, "%s_np%d" % (os.path.basename(launcher), np_))
        os.makedirs(workdir)
        natoms = write_data(os.path.join(workdir, "tank.data"))
        proc = run(launcher, np_, workdir, INPUT.format(half=0.5 * L0, fix=FIX, every=EVERY,
                                                        keywords=keywords, steps=STEPS))
        m = re.search(r"mpsdem_natoms (\d+)", proc.stdout)
        assert m and int(m.group(1)) == natoms, "atom count not reported or wrong"
        results[np_] = check_file(workdir, natoms)
    for s in results[1]:
        ids2, x2, p2 = results[2][s]
        ids1, x1, p1 = results[1][s]
        assert np.array_equal(ids1, ids2), "step %d: ids differ between 1 and 2 ranks" % s
        dx = np.abs(x1 - x2).max()
        assert dx < 1e-9, "step %d: positions differ by %g between 1 and 2 ranks" % (s, dx)
        dp = np.abs(p1 - p2).max() / max(np.abs(p1).max(), 1.0)
        worst = [max(worst[0], dx), max(worst[1], dp)]
        assert dp < 1e-6, "step %d: pressures differ by %g (relative) between 1 and 2 ranks" % (s, dp)

    # no fix mps: a clear error, not a crash
    workdir = os.path.join(root, "%s_nofix" % os.path.basename(launcher))
    os.makedirs(workdir)
    write_data(os.path.join(workdir, "tank.data"))
    proc = run(launcher, 1, workdir, INPUT.format(half=0.5 * L0, fix="", every=EVERY, keywords="",
                                                  steps=0), expect_ok=False)
    assert proc.returncode != 0 and "needs a fix mps" in proc.stdout, \
        "missing fix mps not reported:\n" + proc.stdout[-2000:]
    print("%s: OK (%d atoms, steps 0..%d every %d; 2 vs 1 ranks: max |dx| %.2e m, "
          "max relative |dp| %.2e)" % (os.path.basename(launcher), natoms, STEPS, EVERY, worst[0], worst[1]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True, help="directory with lmp_mps and liggghts_mps")
    ap.add_argument("--keep", help="write the runs here and keep them")
    args = ap.parse_args()
    root = args.keep or tempfile.mkdtemp(prefix="mpsdem_dump_h5_")
    if args.keep:
        shutil.rmtree(root, ignore_errors=True)
        os.makedirs(root)
    try:
        for name in ("lmp_mps", "liggghts_mps"):
            launcher = os.path.abspath(os.path.join(args.bin, name))
            if not os.access(launcher, os.X_OK):
                raise AssertionError("launcher %s not built" % launcher)
            check_host(launcher, root)
    except AssertionError as e:
        print("FAILED: %s\n(runs kept in %s)" % (e, root))
        return 1
    if not args.keep:
        shutil.rmtree(root, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
