#!/usr/bin/python3
"""Writes parity.data: a periodic channel (x periodic) with a bottom wall,
dummy rows below it and a water layer with a bump on its surface, moving at
0.8 m/s so that particles cross subdomain and periodic boundaries.  Plain
read_data input, identical for every rank count and both hosts."""
import math
import sys

l0 = 0.01
nx = 48                  # periodic length nx * l0
depth_rows = 10
out = sys.argv[1] if len(sys.argv) > 1 else "parity.data"
atoms, vel = [], []
for i in range(nx):
    x = (i + 0.5) * l0
    bump = 3 if abs(x - 0.24) < 0.08 else 0
    for j in range(depth_rows + bump):
        atoms.append((1, x, (j + 0.5) * l0))
        vel.append((0.8, 0.0))
    atoms.append((2, x, -0.5 * l0))
    vel.append((0.0, 0.0))
    for j in range(1, 4):
        atoms.append((3, x, -(j + 0.5) * l0))
        vel.append((0.0, 0.0))
with open(out, "w") as f:
    f.write("mpsdem parity test: periodic channel (tests/parity/make_data.py)\n\n")
    f.write(f"{len(atoms)} atoms\n3 atom types\n\n")
    f.write(f"0.0 {nx * l0:.6f} xlo xhi\n{-4 * l0:.6f} {0.3:.6f} ylo yhi\n{-0.5 * l0:.6f} {0.5 * l0:.6f} zlo zhi\n\n")
    f.write("Atoms\n\n")
    for k, (t, x, y) in enumerate(atoms, 1):
        f.write(f"{k} {t} {l0:.6f} 1000.0 {x:.9f} {y:.9f} 0.0\n")
    f.write("\nVelocities\n\n")
    for k, (vx, vy) in enumerate(vel, 1):
        f.write(f"{k} {vx} {vy} 0.0 0.0 0.0 0.0\n")
