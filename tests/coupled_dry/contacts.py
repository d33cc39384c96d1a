#!/usr/bin/python3
"""Single contacts of the dry-collapse inputs, on LIGGGHTS and LAMMPS.

Runs the contact and wall commands of examples/cylinders_dry/in.cylinders_dry.liggghts
and in.cylinders_dry.lammps as they are, on one or two cylinders instead of the
stack (the two shared includes are replaced by the probe scenes below), and
prints what each host gives:

  wall   a cylinder hits the floor at 0.5 m/s (no gravity): restitution and
         the largest overlap (the wall's stiffness)
  pair   two cylinders meet head on at 0.5 m/s (no gravity): restitution
  gate   a cylinder hits the resting gate column at 0.5 m/s: restitution and
         how far it presses into the column (its 1 mm spheres, centres 1 mm
         apart: beyond 0.09 mm the neighbours of the sphere hit head on are
         touched too)
  roll   a cylinder put on the floor sliding at 1 m/s without spin (gravity):
         vx and -omega r after 0.2 s; a disc (m r^2 / 2, the inputs' moment of
         inertia) ends rolling at 2/3 of the initial speed, a sphere
         (2/5 m r^2) at 5/7

and, for LAMMPS, the restitutions with -var damping same_e (LIGGGHTS's
nominal e fed to Tsuji's damping unmapped).

  contacts.py [--check] [--plain]     (--check: exit 1 when the hosts differ by
                                       more than 0.01 in any quantity, or a
                                       roll ends away from 2/3 or not rolling)
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import mpsdem_run as R  # noqa: E402

EXAMPLE = os.path.join(ROOT, "examples", "cylinders_dry")
INPUTS = {"liggghts": "in.cylinders_dry.liggghts", "lammps": "in.cylinders_dry.lammps"}

# common head of every scene: what the host files expect from in.cylinders_dry.stack
HEAD = """
variable    tank_w  equal 0.26
variable    gate_d  equal 0.001
variable    zh equal 0.5*${cyl_d}
region      box block -0.005 0.265 -0.005 0.265 -${zh} ${zh} units box
create_box  2 box
"""
MASSES = """
group       cyl  type 1
group       gate type 2
variable    m_cyl  equal ${cyl_rho}*4.0/3.0*PI*(0.5*${cyl_d})^3
set         type 1 diameter ${cyl_d}
set         type 1 mass $(v_m_cyl)
"""
SCENES = {
    "wall": ("create_atoms 1 single 0.13 0.0051 0.0 units box\n", "set atom 1 vy -0.5\n", 0.02, False),
    "pair": ("create_atoms 1 single 0.10 0.1 0.0 units box\n"
             "create_atoms 1 single 0.1101 0.1 0.0 units box\n",
             "set atom 1 vx 0.25\nset atom 2 vx -0.25\n", 0.02, False),
    "gate": ("create_atoms 1 single 0.0549 0.0305 0.0 units box\n"
             "lattice sq ${gate_d} origin 0.5 0.5 0.0\n"
             "region gate block 0.06025 0.06075 0.0 0.08 -0.00025 0.00025 units box\n"
             "create_atoms 2 region gate\n",
             "set atom 1 vx 0.5\nset type 2 diameter ${gate_d}\nset type 2 mass $(1.0e6*v_m_cyl)\n",
             0.03, False),
    "roll": ("create_atoms 1 single 0.03 0.005 0.0 units box\n", "set atom 1 vx 1.0\n", 0.2, True),
}


def scene_input(host, name):
    atoms, motion, t_run, gravity = SCENES[name]
    with open(os.path.join(EXAMPLE, INPUTS[host])) as f:
        text = f.read()
    stack = HEAD + atoms + MASSES + motion
    run = ("fix 2d all enforce2d\n" +
           ("fix grav cyl gravity 9.81 vector 0.0 -1.0 0.0\n" if gravity else "") +
           "compute ext cyl reduce max x\ncompute ymin cyl reduce min y\n"
           "fix ext all ave/time 1 1 1 c_ymin c_ext file extent.dat\n"
           f"variable nsteps equal round({t_run}/v_dt)\n"
           "dump pos cyl custom ${nsteps} probe.dump id type x y vx vy omegaz radius mass\n")
    for line, repl in (("include     in.cylinders_dry.stack", stack),
                       ("include     in.cylinders_dry.collapse", run)):
        if line not in text:
            sys.exit(f"contacts.py: '{line}' not in {INPUTS[host]}")
        text = text.replace(line, repl)
    return text


def run_scene(host, name, work, plain, extra=(), edit=None):
    path = os.path.join(work, f"in.{host}.{name}")
    text = scene_input(host, name)
    if edit:
        if edit[0] not in text:
            sys.exit(f"contacts.py: '{edit[0]}' not in {INPUTS[host]}")
        text = text.replace(*edit)
    with open(path, "w") as f:
        f.write(text)
    dump = os.path.join(work, "probe.dump")
    if os.path.exists(dump):
        os.remove(dump)
    cmd = [R.launcher(host, plain), "-in", path, "-log", "none", "-echo", "none", "-screen", "none",
           "-var", "potentials", os.path.join(ROOT, "potentials")] + list(extra)
    proc = subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, errors="replace")
    if proc.returncode != 0:
        sys.exit(f"contacts.py: {host} {name} failed:\n{proc.stdout[-2000:]}")
    step, cols = R.read_last_dump(dump)
    rows = R.read_ave_time(os.path.join(work, "extent.dat"))
    cols["ymin"] = min(r[1] for r in rows)
    cols["xmax"] = max(r[2] for r in rows)
    return cols


def restitutions(host, work, plain, extra=()):
    out = {}
    c = run_scene(host, "wall", work, plain, extra)
    out["e_wall"] = c["vy"][0] / 0.5
    out["wall_overlap_max_mm"] = 1e3 * (c["radius"][0] - c["ymin"])
    c = run_scene(host, "pair", work, plain, extra)
    out["e_pair"] = (c["vx"][1] - c["vx"][0]) / 0.5
    c = run_scene(host, "gate", work, plain, extra)
    out["e_gate"] = -c["vx"][0] / 0.5
    # into the gate column: the cylinder's face beyond the spheres' faces (x = 0.06)
    out["gate_overlap_max_mm"] = 1e3 * (c["xmax"] + c["radius"][0] - 0.06)
    return out


def measure(host, work, plain):
    out = restitutions(host, work, plain)
    c = run_scene(host, "roll", work, plain)
    out["roll_vx"] = c["vx"][0]
    out["roll_omega_r"] = -c["omegaz"][0] * c["radius"][0]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--plain", action="store_true", help="LIGGGHTS: the plain host")
    args = ap.parse_args()
    res = {}
    with tempfile.TemporaryDirectory() as work:
        res["liggghts"] = measure("liggghts", work, args.plain)
        res["lammps"] = measure("lammps", work, False)
        same_e = restitutions("lammps", work, False, ("-var", "damping", "same_e"))
        # what the LAMMPS walls would be given E itself (fix wall/gran's 29Sep2021
        # hertz/material prefactor E/(2(1-nu)) in place of E/(2(1-nu^2)))
        naive = run_scene("lammps", "wall", work, False, edit=(
            "include     ${potentials}/hertz_tsuji.lammps",
            "include ${potentials}/hertz_tsuji.lammps\nvariable E_wall delete\nvariable E_wall equal ${dem_E}"))
        naive_overlap = 1e3 * (naive["radius"][0] - naive["ymin"])
        # and with the run split in two (fix wall/gran converts its Tsuji
        # restitution at every run's init)
        split = run_scene("lammps", "wall", work, False, edit=(
            "run         ${nsteps}", "run 1\nrun ${nsteps}"))
        e_split = split["vy"][0] / 0.5
        # and LAMMPS's nve/sphere without 'disc' (a sphere's moment of inertia)
        sphere = run_scene("lammps", "roll", work, False, edit=(
            "fix         integ cyl nve/sphere disc", "fix integ cyl nve/sphere"))
    keys = ["e_wall", "wall_overlap_max_mm", "e_pair", "e_gate", "gate_overlap_max_mm", "roll_vx",
            "roll_omega_r"]
    print("| quantity | LIGGGHTS | LAMMPS | LAMMPS, damping same_e |\n|---|---|---|---|")
    for k in keys:
        print(f"| {k} | {res['liggghts'][k]:.4f} | {res['lammps'][k]:.4f} | "
              + (f"{same_e[k]:.4f} |" if k in same_e else " |"))
    print(f"\nLAMMPS walls given E = dem_E unchanged: wall_overlap_max_mm {naive_overlap:.4f}")
    print(f"LAMMPS, the drop run as 'run 1' then 'run N': e_wall {e_split:.4f}")
    print(f"LAMMPS, nve/sphere without disc: roll_vx {sphere['vx'][0]:.4f}")
    if args.check:
        bad = [k for k in keys if abs(res["liggghts"][k] - res["lammps"][k]) > 0.01]
        bad += [f"{h} roll_vx" for h in res if abs(res[h]["roll_vx"] - 2.0 / 3.0) > 0.01]
        # rolling: contact point at rest; LIGGGHTS's lever arm is r - delta/2
        bad += [f"{h} rolling" for h in res if abs(res[h]["roll_vx"] - res[h]["roll_omega_r"]) > 5e-3]
        if bad:
            sys.exit("FAIL: " + ", ".join(bad))
        print("1 passed, 0 failed")


if __name__ == "__main__":
    main()
