"""Wall time of the light per-packing jobs (classify, dynmat, dos) of a small packing: what a
trivial Snakemake job costs, almost all of it start-up.

Times each `python -m fricjam ...` command `--repeats` times (median), alternated with the
same commands of an earlier git revision (`--baseline REV`, checked out into a temporary
worktree and run with PYTHONPATH pointing at it) and with `python -c pass` and
`python -c "import numpy"` as floors, all in the same run.

    python benchmarks/bench_jobs.py --n 128 --repeats 7 --baseline c83acd2
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def timed(cmd, env):
    t = time.perf_counter()
    subprocess.run(cmd, env=env, check=True, capture_output=True)
    return time.perf_counter() - t


def commands(tmp, tag, extra_dos=()):
    pk, cl, dm, md = (os.path.join(tmp, f"{tag}_{k}.nc") for k in ("pk", "cl", "dm", "md"))
    py = [sys.executable, "-m", "fricjam"]
    return {
        "classify": py + ["classify", os.path.join(tmp, "pk.nc"), "--out", cl],
        "dynmat": py + ["dynmat", os.path.join(tmp, "pk.nc"), "--treatment", "slip", "--out", dm],
        "dos": py + ["dos", dm, *extra_dos, "--out", md],
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=128)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--baseline", default=None)
    ap.add_argument("--out", default="benchmarks/results/jobs.json")
    a = ap.parse_args()
    env = dict(os.environ)
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, "-m", "fricjam", "pack", "--n", str(a.n), "--mu", "0.3",
                        "--p", "1e-4", "--seed", "0", "--out", os.path.join(tmp, "pk.nc")],
                       check=True, capture_output=True, env=env)
        sets = {"current": (commands(tmp, "cur"), env)}
        if a.baseline:
            wt = os.path.join(tmp, "baseline")
            subprocess.run(["git", "worktree", "add", "--detach", wt, a.baseline], cwd=ROOT,
                           check=True, capture_output=True)
            benv = dict(env, PYTHONPATH=os.path.join(wt, "src"), NUMBA_CACHE_DIR=os.path.join(tmp, "nb"))
            sets[f"baseline {a.baseline}"] = (commands(tmp, "base"), benv)
        floors = {"python -c pass": [sys.executable, "-c", "pass"],
                  "python -c 'import numpy'": [sys.executable, "-c", "import numpy"]}
        for name, (cmds, e) in sets.items():  # warm-up (and numba caches of the baseline)
            for c in cmds.values():
                subprocess.run(c, env=e, check=True, capture_output=True)
        res = {}
        try:
            for _ in range(a.repeats):
                for k, c in floors.items():
                    res.setdefault(k, []).append(timed(c, env))
                for name, (cmds, e) in sets.items():
                    for job, c in cmds.items():
                        res.setdefault(f"{job} ({name})", []).append(timed(c, e))
        finally:
            if a.baseline:
                subprocess.run(["git", "worktree", "remove", "--force", wt], cwd=ROOT, capture_output=True)
    med = {k: statistics.median(v) for k, v in res.items()}
    for k, v in med.items():
        print(f"{k:34s} median {v:6.3f} s  (runs: {', '.join(f'{x:.2f}' for x in res[k])})")
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(dict(n=a.n, runs=res, median=med), f, indent=1)


if __name__ == "__main__":
    main()
