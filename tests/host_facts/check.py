#!/usr/bin/python3
"""Host facts about rigid bodies and granular contacts that the coupling relies
on, measured on the plain hosts (LAMMPS 29Sep2021, LIGGGHTS 3.8.0).  Each fact
writes its own small inputs and data files into a temporary folder, runs them
and asserts the number it measures.  See README.md in this folder.

  check.py            all facts, one line each (measured numbers, PASS/FAIL)
  check.py FACT ...   only these facts (names: see FACTS below)
  check.py --keep ... keep the temporary folder and print its path

Executables: MPSDEM_PLAIN_LMP (default /usr/bin/lmp) and MPSDEM_PLAIN_LIGGGHTS
(default /usr/bin/liggghts).  Exit status 1 if any fact fails.
"""
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

EXE = {"lammps": os.environ.get("MPSDEM_PLAIN_LMP", "/usr/bin/lmp"),
       "liggghts": os.environ.get("MPSDEM_PLAIN_LIGGGHTS", "/usr/bin/liggghts")}
L0 = 1e-3      # lattice spacing = atom diameter (m)
RHO = 1000.0   # atom density (kg/m^3)
DT = 1e-5      # time step (s)


class FactFailed(Exception):
    pass


# ---------------------------------------------------------------- running -----

class Runner:
    def __init__(self, root):
        self.root = root
        self.count = 0

    def run(self, host, name, text, files=(), expect_error=False):
        """Writes the input `text` and the data `files` ({name: text}) into a fresh
        folder, runs the host on it and returns (return code, log + screen text)."""
        self.count += 1
        work = os.path.join(self.root, "%02d_%s_%s" % (self.count, host, name))
        os.makedirs(work)
        for fname, ftext in dict(files).items():
            with open(os.path.join(work, fname), "w") as f:
                f.write(ftext)
        with open(os.path.join(work, "in.probe"), "w") as f:
            f.write(text)
        exe = EXE[host]
        if not os.path.exists(exe):
            raise FactFailed("%s executable %s not found (set MPSDEM_PLAIN_%s)"
                             % (host, exe, "LMP" if host == "lammps" else "LIGGGHTS"))
        proc = subprocess.run([exe, "-in", "in.probe", "-log", "log.probe"], cwd=work,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              text=True, errors="replace", timeout=100)
        out = proc.stdout
        logpath = os.path.join(work, "log.probe")
        if os.path.exists(logpath):
            with open(logpath, errors="replace") as f:
                out = f.read() + "\n" + out
        if proc.returncode != 0 and not expect_error:
            errs = [l for l in out.splitlines() if "ERROR" in l]
            raise FactFailed("%s run %s failed (exit %d): %s in %s"
                             % (host, name, proc.returncode, errs[:1], work))
        return proc.returncode, out


def result(out, key):
    """The numbers of the line 'HF key v1 v2 ...' that the input printed."""
    for line in out.splitlines():
        p = line.split()
        if len(p) >= 2 and p[0] == "HF" and p[1] == key:
            return [float(v) for v in p[2:]]
    raise FactFailed("no 'HF %s' line in the output" % key)


# ------------------------------------------------------------- data files -----

def disc(cx, cy, r2, typ, mol):
    """Square-lattice disc of spacing L0: lattice points (i, j) with i^2 + j^2 <= r2,
    ordered by i then j (r2 = 5: 21 atoms, r2 = 4: 13 atoms)."""
    n = int(math.isqrt(r2))
    return [(typ, cx + i * L0, cy + j * L0, 0.0, L0, RHO, mol)
            for i in range(-n, n + 1) for j in range(-n, n + 1) if i * i + j * j <= r2]


def data_file(atoms, box):
    """Atoms line 'id type x y z diameter density molecule': read by LAMMPS
    hybrid sphere bond and LIGGGHTS hybrid granular molecular alike.  box: x and y
    bounds, and z bounds in 3D (2D: z spans 0)."""
    box = tuple(box) + ((-0.5 * L0, 0.5 * L0) if len(box) == 4 else ())
    s = "host facts data\n\n%d atoms\n3 atom types\n\n" % len(atoms)
    s += "%.16g %.16g xlo xhi\n%.16g %.16g ylo yhi\n%.16g %.16g zlo zhi\n\nAtoms\n\n" % box
    for k, a in enumerate(atoms, 1):
        s += "%d %d %.16g %.16g %.16g %.16g %.16g %d\n" % ((k,) + tuple(a))
    return s


def data_sphere(atoms, box):
    """The same atoms for plain atom_style granular: 'id type diameter density x y z'."""
    box = tuple(box) + ((-0.5 * L0, 0.5 * L0) if len(box) == 4 else ())
    s = "host facts data\n\n%d atoms\n3 atom types\n\n" % len(atoms)
    s += "%.16g %.16g xlo xhi\n%.16g %.16g ylo yhi\n%.16g %.16g zlo zhi\n\nAtoms\n\n" % tuple(box)
    for k, a in enumerate(atoms, 1):
        s += "%d %d %.16g %.16g %.16g %.16g %.16g\n" % (k, a[0], a[4], a[5], a[1], a[2], a[3])
    return s


# --------------------------------------------------------- input headers -----

def head_lammps(data, bx="f", ghost=0.008):
    return f"""units si
dimension 2
atom_style hybrid sphere bond
atom_modify map array sort 0 0.0
boundary {bx} f p
comm_modify vel yes cutoff {ghost}
read_data {data}
neighbor 0.0002 bin
neigh_modify delay 0
"""


PAIR_LAMMPS = ("pair_style granular\n"
               "pair_coeff * * hertz/material 5e6 0.5 0.3 tangential mindlin NULL 1.0 0.5 damping tsuji\n")
WALL_LAMMPS = ("fix wall all wall/gran granular hertz/material 5e6 0.5 0.3 tangential mindlin NULL 1.0 0.5 "
               "damping tsuji xplane -0.008 NULL\n")


def head_liggghts(data, bx="f", style="hybrid granular molecular", dim=2):
    bnd = f"{bx} f p" if dim == 2 else "f f f"
    return f"""units si
dimension {dim}
atom_style {style}
atom_modify map array sort 0 0.0
boundary {bnd}
newton off
communicate single vel yes
read_data {data}
neighbor 0.0002 bin
neigh_modify delay 0
"""


E_LIG = " ".join(["0.5"] * 9)
MU_LIG = " ".join(["0.5"] * 9)
PAIR_LIGGGHTS = f"""fix m1 all property/global youngsModulus peratomtype 5e6 5e6 5e6
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 3 {E_LIG}
fix m4 all property/global coefficientFriction peratomtypepair 3 {MU_LIG}
pair_style gran model hertz tangential history
pair_coeff * *
"""
WALL_LIGGGHTS = "fix wall all wall/gran model hertz tangential history primitive type 1 xplane -0.008\n"

EXCLUDE_INTRA = {"lammps": "molecule/intra", "liggghts": "molecule"}
RIGID = {"rigid": "rigid", "rigid_small": "rigid/small"}


def head(host, data, bx="f"):
    if host == "lammps":
        return head_lammps(data, bx) + PAIR_LAMMPS
    return head_liggghts(data, bx) + PAIR_LIGGGHTS


def fixes(order, force, host, rigid):
    """The force fix `force` before (order 'before') or after the rigid fix."""
    rig = f"fix rig all {RIGID[rigid]} molecule\n"
    s = force + rig if order == "before" else rig + force
    return s + "fix e2 all enforce2d\n"


HOSTS_RIGID = [("lammps", "rigid"), ("lammps", "rigid_small"), ("liggghts", "rigid")]
LABEL = {("lammps", "rigid"): "LAMMPS rigid", ("lammps", "rigid_small"): "LAMMPS rigid/small",
         ("liggghts", "rigid"): "LIGGGHTS rigid"}


# ---------------------------------------------------------------- fact 1 -----

def fact_inertia(R):
    """2D spin under a torque couple: omega = T t / I with I = sum m r^2 + 0.4 sum m r_a^2."""
    atoms = disc(0.0, 0.0, 5, 1, 1)                       # 21 atoms, ids by (i, j)
    ids = {(round(a[1] / L0), round(a[2] / L0)): k for k, a in enumerate(atoms, 1)}
    right, left = ids[(2, 0)], ids[(-2, 0)]
    F, arm, n = 1e-6, 2 * L0, 100
    torque = 2 * F * arm                                  # 4e-9 N m
    files = {"disc.data": data_file(atoms, (-0.01, 0.01, -0.01, 0.01))}
    cols = "id type mass radius x y vx vy"
    fmt = '"%d %d' + " %.16g" * 6 + '"'
    rel, worst = [], 0.0
    for host, rigid in HOSTS_RIGID:
        force = (f"group A id {right}\ngroup B id {left}\n"
                 f"fix fa A addforce 0 {F} 0\nfix fb B addforce 0 {-F} 0\n")
        text = (head(host, "disc.data")
                + "neigh_modify exclude %s all\n" % EXCLUDE_INTRA[host]
                + f"timestep {DT}\n" + fixes("before", force, host, rigid)
                + "thermo_style custom step\nthermo 100\n"
                + f"dump d all custom {n} spin.dump {cols}\n"
                + "dump_modify d sort id format %s%s\n" % ("line " if host == "lammps" else "", fmt)
                + f"run {n}\n")
        R.run(host, "inertia_" + rigid, text, files)
        frames = read_dump(os.path.join(R.root, last_dir(R), "spin.dump"))
        a0, a1 = frames[0][1], frames[-1][1]
        if frames[-1][0] != n:
            raise FactFailed("no frame at step %d" % n)
        M = sum(a["mass"] for a in a0.values())
        cx = sum(a["mass"] * a["x"] for a in a0.values()) / M
        cy = sum(a["mass"] * a["y"] for a in a0.values()) / M
        i_pts = sum(a["mass"] * ((a["x"] - cx) ** 2 + (a["y"] - cy) ** 2) for a in a0.values())
        i_own = sum(0.4 * a["mass"] * a["radius"] ** 2 for a in a0.values())
        p = a1[right]
        rx, ry = p["x"] - cx, p["y"] - cy
        omega = (p["vy"] * rx - p["vx"] * ry) / (rx * rx + ry * ry)
        r = omega / (torque * n * DT / (i_pts + i_own)) - 1
        rel.append("%s %+.1e" % (LABEL[(host, rigid)], r))
        worst = max(worst, abs(r))
    # the residual -3.0e-10 is the lever arm turning under the fixed force direction
    # (cos theta, theta = 5e-5 rad at the end).  What else would show: a host with
    # I = sum m r^2 alone +3.1e-2, with a disc's 0.5 m r^2 -7.4e-3, one half-kick missing -5.0e-3
    return "omega/(T t/I) - 1: " + ", ".join(rel), worst < 1e-9


def read_dump(path):
    frames = []
    with open(path) as f:
        lines = f.read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            frames.append((int(lines[i + 1]), {}))
            i += 2
            continue
        if lines[i].startswith("ITEM: ATOMS"):
            hdr = lines[i].split()[2:]
            i += 1
            while i < len(lines) and lines[i].strip() and not lines[i].startswith("ITEM"):
                d = dict(zip(hdr, map(float, lines[i].split())))
                frames[-1][1][int(d["id"])] = d
                i += 1
            continue
        i += 1
    return frames


def last_dir(R):
    return sorted(os.listdir(R.root))[-1]


# ---------------------------------------------------------------- fact 2 -----

def fact_fix_order(R):
    """vcm_y after step 1 / (a dt): 1 with the force fix before the rigid fix,
    0.5 (first half-kick missing) with it after."""
    atoms = disc(0.0, 0.0, 5, 1, 1)
    files = {"disc.data": data_file(atoms, (-0.01, 0.01, -0.01, 0.01))}
    g, f_atom = 9.81, -2e-9
    forces = {"gravity": "fix g all gravity 9.81 vector 0 -1 0\n",
              "addforce": f"fix fa all addforce 0 {f_atom} 0\n"}
    parts, ok = [], True
    for host, rigid in HOSTS_RIGID:
        ratios = {}
        for kind, force in forces.items():
            for order in ("before", "after"):
                text = (head(host, "disc.data")
                        + "neigh_modify exclude %s all\n" % EXCLUDE_INTRA[host]
                        + f"timestep {DT}\n" + fixes(order, force, host, rigid)
                        + "variable M equal mass(all)\nvariable vy equal vcm(all,y)\n"
                        + "thermo_style custom step\nthermo 1\nrun 1\n"
                        + 'print "HF vcm ${vy} ${M}"\n')
                _, out = R.run(host, f"order_{rigid}_{kind}_{order}", text, files)
                vy, M = result(out, "vcm")
                acc = -g if kind == "gravity" else len(atoms) * f_atom / M
                ratios[(kind, order)] = vy / (acc * DT)
        good = all(abs(ratios[(k, "before")] - 1.0) < 1e-9 and abs(ratios[(k, "after")] - 0.5) < 1e-9
                   for k in forces)
        ok = ok and good
        parts.append("%s %s" % (LABEL[(host, rigid)], " ".join(
            "%s %.9f/%.9f" % (k, ratios[(k, "before")], ratios[(k, "after")]) for k in forces)))
    return "vcm_y(1)/(a dt), before/after: " + "; ".join(parts), ok


# ---------------------------------------------------------------- fact 3 -----

def fact_exclusions(R):
    """Total # of neighbors: two touching 13-atom bodies (16 intra pairs each at l0, 1
    inter-body pair) and two touching free atoms of molecule 0 (1 pair)."""
    atoms = (disc(-2.5 * L0, 0.0, 4, 1, 1) + disc(2.5 * L0, 0.0, 4, 1, 2)
             + [(2, 0.0, 8 * L0, 0.0, L0, RHO, 0), (2, L0, 8 * L0, 0.0, L0, RHO, 0)])
    files = {"ex.data": data_file(atoms, (-0.012, 0.012, -0.012, 0.012))}
    expect = {"none": 34, "all": 1, "bodies": 2}
    parts, ok = [], True
    for host in ("lammps", "liggghts"):
        counts = {}
        for ex in expect:
            excl = "" if ex == "none" else "neigh_modify exclude %s %s\n" % (EXCLUDE_INTRA[host], ex)
            rig = "rigid/small" if host == "lammps" else "rigid"
            text = (head(host, "ex.data") + "group bodies type 1\n" + excl
                    + f"timestep {DT}\nfix rig bodies {rig} molecule\nfix e2 all enforce2d\n"
                    + "thermo_style custom step\nrun 0\n")
            _, out = R.run(host, "exclude_" + ex, text, files)
            m = re.findall(r"Total # of neighbors = (\d+)", out)
            if not m:
                raise FactFailed("no neighbour count in the %s output" % host)
            counts[ex] = int(m[-1])
        ok = ok and counts == expect
        parts.append("%s %s" % ("LAMMPS" if host == "lammps" else "LIGGGHTS",
                                "/".join(str(counts[e]) for e in expect)))
    return ("neighbours none/molecule-all/molecule-bodies (expected 34/1/2): "
            + ", ".join(parts), ok)


# ------------------------------------------------------------ facts 4, 5 -----

M_BODY = 1e-4   # body mass (kg): < 1 kg
D_CONTACT = 5.4 * L0


def body(cx, mol):
    """Model-4 body: 13-atom cluster (type 1, out of the pair) + contact sphere (type 3)."""
    return disc(cx, 0.0, 4, 1, mol) + [(3, cx, 0.0, 0.0, D_CONTACT, RHO, mol)]


def collision(R, host, scene, mass_on="cluster", gate_mass=1e-10, rigid="rigid"):
    """Restitution of a body at 0.1 m/s: scene 'pair' (two bodies head-on), 'pairpbc'
    (the same across the periodic x boundary), 'wall' (wall/gran plane), 'gate' (a
    column of type-2 atoms, molecule 0, under fix move).  mass_on: 'cluster' puts the
    body mass on the cluster atoms (contact sphere 1e-8 kg), 'contact' on the contact
    sphere (cluster atoms 1e-10 kg).  rigid 'free': control with the contact spheres
    alone as free spheres of the body mass."""
    if scene == "pair":
        atoms, vA = body(-4 * L0, 1) + body(4 * L0, 2), 0.1
    elif scene == "pairpbc":
        atoms, vA = body(8 * L0, 1) + body(-8 * L0, 2), 0.1
    elif scene == "wall":
        atoms, vA = body(-4 * L0, 1), -0.1
    else:
        atoms, vA = body(-4 * L0, 1) + [(2, 0.0, j * L0, 0.0, L0, RHO, 0) for j in range(-4, 5)], 0.1
    files = {"scene.data": data_file(atoms, (-0.012, 0.012, -0.012, 0.012))}
    if mass_on == "cluster":
        m1, m3 = (M_BODY - 1e-8) / 13, 1e-8
    else:
        m1, m3 = 1e-10, M_BODY - 13e-10
    two = scene in ("pair", "pairpbc")
    text = head(host, "scene.data", "p" if scene == "pairpbc" else "f")
    text += ("group clus type 1\ngroup bodies type 1 3\ngroup gate type 2\n"
             "group A molecule 1\ngroup B molecule 2\n"
             f"set type 1 mass {m1!r}\nset type 3 mass {m3!r}\n"
             + (f"set type 2 mass {gate_mass!r}\n" if scene == "gate" else "")
             + "neigh_modify exclude type 1 1 exclude type 1 2 exclude type 1 3 exclude type 2 2\n"
             + f"timestep {DT}\nvelocity A set {vA} 0 0\n"
             + ("velocity B set -0.1 0 0\n" if two else ""))
    if rigid == "free":
        text += f"delete_atoms group clus\nset type 3 mass {M_BODY!r}\nfix nve all nve/sphere\n"
    else:
        text += f"fix rig bodies {RIGID[rigid]} molecule\n"
    if scene == "gate":
        text += "fix mv gate move linear 0 0 0\n"
    text += "fix e2 all enforce2d\n"
    if scene == "wall":
        text += WALL_LAMMPS if host == "lammps" else WALL_LIGGGHTS
    text += ("variable vA equal vcm(A,x)\n" + ("variable vB equal vcm(B,x)\n" if two else "variable vB equal 0\n")
             + "thermo_style custom step v_vA v_vB\nthermo 1000\nrun 3000\n"
             + 'print "HF v ${vA} ${vB}"\n')
    name = f"coll_{scene}_{mass_on}_{rigid}" + (f"_gate{gate_mass:g}" if scene == "gate" else "")
    _, out = R.run(host, name, text, files)
    vA1, vB1 = result(out, "v")
    if two:
        return (vB1 - vA1) / 0.2
    return -vA1 / vA


def fact_ghost_mass(R):
    """LIGGGHTS pair gran damps a ghost body lighter than 1 kg with the atom's own mass."""
    lig_heavy = collision(R, "liggghts", "pairpbc", "cluster")
    lig_light = collision(R, "liggghts", "pairpbc", "contact")
    lig_local = collision(R, "liggghts", "pair", "cluster")
    lmp_heavy = collision(R, "lammps", "pairpbc", "cluster")
    lmp_light = collision(R, "lammps", "pairpbc", "contact")
    lmp_free = collision(R, "lammps", "pairpbc", "cluster", rigid="free")
    ok = (0.985 < lig_heavy < 0.995            # the atom's own 1e-8 kg: hardly damped
          and abs(lig_light - 0.5) < 0.005     # the body mass on the contact sphere: e = 0.5
          and abs(lig_local - 0.5) < 0.005     # the same body, no periodic image: e = 0.5
          and abs(lmp_heavy - lmp_free) < 1e-4 and abs(lmp_light - lmp_free) < 1e-4)
    return ("e across periodic x: LIGGGHTS mass on cluster %.6f / on contact sphere %.6f "
            "(no periodic image %.6f, set 0.5); LAMMPS %.6f / %.6f (free spheres of the body "
            "mass %.6f)" % (lig_heavy, lig_light, lig_local, lmp_heavy, lmp_light, lmp_free), ok)


def fact_gate_mass(R):
    """A gate under fix move enters the damping with its atoms' own mass."""
    parts, ok = [], True
    for host in ("lammps", "liggghts"):
        light = collision(R, host, "gate", gate_mass=1e-10)
        heavy = collision(R, host, "gate", gate_mass=1.0)
        wall = collision(R, host, "wall")
        ok = ok and light > 0.995 and abs(heavy - wall) < 0.005 and abs(wall - light) > 0.3
        parts.append("%s gate 1e-10 kg %.6f, gate 1 kg %.6f, wall %.6f"
                     % ("LAMMPS" if host == "lammps" else "LIGGGHTS", light, heavy, wall))
    return "e: " + "; ".join(parts), ok


# ---------------------------------------------------------------- fact 6 -----

def fact_multisphere(R):
    """LIGGGHTS fix multisphere: no atom style with molecule IDs, 3D only."""
    atoms3 = ([(1, a[1], a[2], 0.0, L0, RHO, 1) for a in disc(0.0, 0.0, 1, 1, 1)]
              + [(1, 0.0, 0.0, s * L0, L0, RHO, 1) for s in (-1, 1)])      # 7-atom cross
    box3 = (-0.01, 0.01, -0.01, 0.01, -0.01, 0.01)
    tail = ("timestep 1e-5\nfix g all gravity 9.81 vector 0 0 -1\nfix ms all multisphere\n"
            "thermo_style custom step atoms\nthermo 50\nrun 100\n")
    mol_msg = "Must NOT use a hybrid sphere/molecular atom style with fix multisphere (use sphere only)"
    dim_msg = "works with 3D simulations only"
    res = {}
    # 3D, hybrid granular molecular
    text = head_liggghts("c.data", dim=3) + PAIR_LIGGGHTS + tail
    rc, out = R.run("liggghts", "ms_molecular", text,
                    {"c.data": data_file(atoms3, box3)}, expect_error=True)
    res["molecular 3D"] = rc != 0 and mol_msg in out
    # 3D, granular: runs
    text = head_liggghts("c.data", style="granular", dim=3) + PAIR_LIGGGHTS + tail
    rc, out = R.run("liggghts", "ms_granular_3d", text,
                    {"c.data": data_sphere(atoms3, box3)}, expect_error=True)
    res["granular 3D"] = rc == 0 and "Loop time" in out and "ERROR" not in out
    # 2D, granular
    atoms2 = disc(0.0, 0.0, 1, 1, 1)
    text = (head_liggghts("c.data", style="granular", dim=2) + PAIR_LIGGGHTS
            + tail.replace("vector 0 0 -1", "vector 0 -1 0"))
    rc, out = R.run("liggghts", "ms_granular_2d", text,
                    {"c.data": data_sphere(atoms2, box3[:4])},
                    expect_error=True)
    res["granular 2D"] = rc != 0 and dim_msg in out
    return ("hybrid granular molecular 3D: %s; granular 3D: %s; granular 2D: %s"
            % ("refused ('%s')" % mol_msg if res["molecular 3D"] else "NOT refused as expected",
               "runs" if res["granular 3D"] else "does NOT run",
               "refused ('%s')" % dim_msg if res["granular 2D"] else "NOT refused as expected"),
            all(res.values()))


FACTS = {"inertia": fact_inertia, "fix_order": fact_fix_order, "exclusions": fact_exclusions,
         "ghost_mass": fact_ghost_mass, "gate_mass": fact_gate_mass, "multisphere": fact_multisphere}


def main(argv):
    keep = "--keep" in argv
    names = [a for a in argv if a != "--keep"] or list(FACTS)
    bad = [n for n in names if n not in FACTS]
    if bad:
        sys.exit("unknown fact %s; facts: %s" % (", ".join(bad), " ".join(FACTS)))
    root = tempfile.mkdtemp(prefix="mpsdem_host_facts_")
    failed = 0
    try:
        for name in names:
            try:
                text, ok = FACTS[name](Runner(os.path.join(root, name)))
            except (FactFailed, subprocess.TimeoutExpired) as e:
                text, ok = "error: %s" % e, False
            failed += not ok
            print("%-12s %s  %s" % (name, "PASS" if ok else "FAIL", text), flush=True)
    finally:
        if keep:
            print("runs kept in", root)
        else:
            shutil.rmtree(root, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
