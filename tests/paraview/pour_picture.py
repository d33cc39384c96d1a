#!/usr/bin/python3
"""ParaView draws poured grains at their size (tools/render_pour): the quick
pour on LIGGGHTS writes dump mps/h5 snapshots, pvpython draws the last one
with the grains as Point Gaussian spheres scaled by `radius`, and the
picture must show them: the grains' orange (any shade) covers between 2 % and 40 % of
it (20 grains d = 1.2 cm in a tank 6 cm wide; a point-sized grain would
cover well under 1 %).  Skips (exit 77) when pvpython (Debian package
python3-paraview, optional) is not installed.
"""
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
SKIP = 77


def render(xdmf, png):
    cmd = [shutil.which("pvpython"), os.path.join(ROOT, "tools", "render_pour"), xdmf, png]
    if shutil.which("xvfb-run"):
        cmd = ["xvfb-run", "-a"] + cmd
    for _ in range(3):   # ParaView under xvfb-run aborts at start now and then
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              errors="replace", timeout=300)
        if proc.returncode == 0 and os.path.exists(png):
            return True
        print(proc.stdout[-1500:])
    return False


def main():
    if not shutil.which("pvpython"):
        print("SKIP: pvpython not installed (apt-get install python3-paraview)")
        return SKIP
    import matplotlib.image as mpimg
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "r.json")
        run = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "validate"), "pour", "--quick",
                              "--host", "liggghts", "--set", "h5=1", "--tag", "test-picture",
                              "--json", out], capture_output=True, text=True)
        rundir = os.path.join(ROOT, "examples", "pour", "out", "test-picture")
        xdmf = os.path.abspath(os.path.join(rundir, "pour.xdmf"))
        if not os.path.exists(xdmf):
            print(run.stdout[-2000:], run.stderr[-2000:])
            print("FAIL: the pour wrote no pour.xdmf")
            return 1
        png = os.path.join(tmp, "bed.png")
        if not render(xdmf, png):
            print("FAIL: pvpython drew no picture")
            return 1
        img = mpimg.imread(png)
        pixels = img.shape[0] * img.shape[1]
        # orange of any shade: red well above green, green above blue
        r, g, b = img[:, :, 0], img[:, :, 1], img[:, :, 2]
        near = ((r > g + 0.15) & (g > b) & (r > 0.25)).sum()
        share = near / pixels
        print(f"grain colour covers {share:.1%} of the picture (limits 2 % and 40 %)")
        return 0 if 0.02 < share < 0.40 else 1


if __name__ == "__main__":
    sys.exit(main())
