#!/usr/bin/python3
"""tools/plot_settling on hand-made results of examples/sphere_settling (no
run needed): the table has one row per model and resolution with the error
against White's correlation, sorted, and the chart is a PNG."""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(HERE, "..", "..", "tools", "plot_settling")


def result(model, n, u, err, wall):
    return {"case": "sphere_settling", "wall_s": wall,
            "metrics": {"model": model, "d_over_l0": n, "u_terminal": u, "u_vs_correlation": err,
                        "u_steady": 0.01, "reynolds": u * 0.02 / 5e-4, "coupling_share": 0.02}}


def main():
    with tempfile.TemporaryDirectory() as work:
        paths = []
        for k, r in enumerate([result(3, 10, 0.4349, -0.047, 159.0), result(3, 5, 0.4064, -0.109, 13.0),
                               result(2, 5, 0.2683, -0.412, 12.0)]):
            paths.append(os.path.join(work, f"r{k}.json"))
            with open(paths[-1], "w") as f:
                json.dump(r, f)
        other = os.path.join(work, "other.json")   # another case's result is left out
        with open(other, "w") as f:
            json.dump({"case": "dkt", "wall_s": 1.0, "metrics": {"u_terminal": 1.0}}, f)
        png = os.path.join(work, "chart.png")
        out = subprocess.run([sys.executable, TOOL, *paths, other, "--table", "--out", png],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True).stdout
        print(out)
        rows = [l for l in out.splitlines() if l.startswith("| ") and l[2].isdigit()]
        want = ["| 2 | 5 | 0.2683 | -41.2 % |", "| 3 | 5 | 0.4064 | -10.9 % |",
                "| 3 | 10 | 0.4349 | -4.7 % |"]
        ok = len(rows) == 3 and all(r.startswith(w) for r, w in zip(rows, want))
        with open(png, "rb") as f:
            ok = ok and f.read(8) == b"\x89PNG\r\n\x1a\n"
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
