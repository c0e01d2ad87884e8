"""README's "First look", timed as a newcomer runs it, beside the kernel speed of the moment.

Runs the lines between README's first-look markers (tests/test_readme.first_look) in a copy of
the repository's workflow files in a scratch folder: the fricjam lines twice, first with an
empty numba cache (NUMBA_CACHE_DIR in the scratch folder: the kernels compile, as on a new
machine) and then with it warm, then the snakemake line (the tiny study). Measures
benchmarks/bench_kernel.py's median (N = 1000) before, and the machine's load average, so the
times can be set beside another machine's and another hour's.

    python benchmarks/first_look.py

Prints one line per command (seconds cold and warm) and writes benchmarks/results/first_look.json.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))


def kernel_speed() -> float:
    r = subprocess.run([sys.executable, os.path.join(ROOT, "benchmarks", "bench_kernel.py"), "--n", "1000",
                        "--repeats", "3", "--steps", "2000"], capture_output=True, text=True, check=True)
    return float(re.search(r"current .*?: ([\d.]+) us/particle-step", r.stdout).group(1))


def timed(cmd, cwd, env) -> float:
    t = time.perf_counter()
    subprocess.run(cmd, cwd=cwd, env=env, check=True, capture_output=True)
    return time.perf_counter() - t


def main() -> int:
    from test_readme import first_look

    kernel, load = kernel_speed(), os.getloadavg()[0]
    rows = []
    with tempfile.TemporaryDirectory() as d:
        for name in ("Snakefile", "config.yaml", "rules", "schemas", "envs", "profiles", "report", "src", "tests"):
            src = os.path.join(ROOT, name)
            (shutil.copytree if os.path.isdir(src) else shutil.copy)(src, os.path.join(d, name))
        env = dict(os.environ, NUMBA_CACHE_DIR=os.path.join(d, "numba-cache"), PYTHONPATH=os.path.join(d, "src"),
                   PATH=os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", ""))
        for cmd in first_look():
            argv = [sys.executable if c == "python" else c for c in cmd]
            if cmd[0] == "snakemake":
                argv = [sys.executable, "-m", "snakemake"] + cmd[1:]
                rows.append(dict(command=" ".join(cmd), cold_s=timed(argv, d, env), warm_s=None))
                continue
            cold = timed(argv, d, env)
            rows.append(dict(command=" ".join(cmd), cold_s=cold, warm_s=timed(argv, d, env)))
    for r in rows:
        print(f"{r['cold_s']:7.1f} s" + (f" (then {r['warm_s']:5.1f} s)" if r["warm_s"] is not None else " " * 15)
              + f"  {r['command']}")
    print(f"bench_kernel {kernel:.4f} us per particle-step (N = 1000), load average {load:.2f} on {os.cpu_count()} cores")
    out = os.path.join(ROOT, "benchmarks", "results", "first_look.json")
    with open(out, "w") as f:
        json.dump(dict(command=" ".join(sys.argv), kernel_us=kernel, load_average=load, rows=rows), f, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
