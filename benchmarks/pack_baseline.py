"""The same packings with the current code and with an earlier git revision: are the files
equal (every variable and attribute but the wall time), and how long does each take?

The revision's src/ is checked out (git worktree) into a temporary folder, with its own numba
cache, and both codes run `fricjam pack` side by side, one process per core, on the points of
--points (one line of `fricjam pack` arguments each; `#` starts a comment). Prints a line per
point with the two packings' wall_time_s, writes the table as JSON and exits 1 on a
difference. Both runs share the machine, so the ratios compare like with like.

    python benchmarks/pack_baseline.py --baseline e61174f --points benchmarks/points_subnormal.txt
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

from fricjam.store.records import differences, packing_attrs, read_packing

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
METADATA = {"wall_time_s"}


def read_points(path: str) -> list[list[str]]:
    with open(path) as f:
        return [ln.split("#")[0].split() for ln in f if ln.split("#")[0].strip()]


def run_all(src: str, points, out: str) -> list[str]:
    """Every point with the fricjam of src/ (PYTHONPATH), one after the other; the files."""
    env = {**os.environ, "PYTHONPATH": src, "OMP_NUM_THREADS": "1"}
    files = []
    for k, args in enumerate(points):
        files.append(os.path.join(out, f"p{k}.nc"))
        subprocess.run([sys.executable, "-m", "fricjam", "pack", *args, "--out", files[-1]],
                       check=True, stderr=subprocess.DEVNULL, env=env)
    return files


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", required=True, help="git revision to compare with")
    ap.add_argument("--points", required=True, help="file of fricjam pack argument lines")
    ap.add_argument("--out", default="benchmarks/results/pack_baseline.json")
    a = ap.parse_args()
    points = read_points(a.points)
    with tempfile.TemporaryDirectory() as tmp:
        tree = os.path.join(tmp, "tree")
        subprocess.run(["git", "worktree", "add", "--detach", tree, a.baseline], cwd=ROOT,
                       check=True, capture_output=True)
        try:
            outs = [os.path.join(tmp, k) for k in ("current", "baseline")]
            for o in outs:
                os.makedirs(o)
            srcs = [os.path.join(ROOT, "src"), os.path.join(tree, "src")]
            with ThreadPoolExecutor(2) as pool:
                cur, base = pool.map(run_all, srcs, [points, points], outs)
            rows, bad = [], 0
            for args, fc, fb in zip(points, cur, base):
                d = differences(read_packing(fc), read_packing(fb), METADATA)
                wc, wb = packing_attrs(fc)["wall_time_s"], packing_attrs(fb)["wall_time_s"]
                rows.append(dict(args=" ".join(args), steps=int(packing_attrs(fc)["steps"]),
                                 wall_current_s=wc, wall_baseline_s=wb, differences=d))
                bad += bool(d)
                print(f"{' '.join(args):60s} steps {rows[-1]['steps']:>9d}  {a.baseline} {wb:8.2f} s"
                      f"  current {wc:8.2f} s  ratio {wc / wb:5.2f}  "
                      + ("identical" if not d else "DIFFERS in " + ", ".join(d)))
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", tree], cwd=ROOT,
                           capture_output=True)
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(dict(baseline=a.baseline, rows=rows), f, indent=1)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
