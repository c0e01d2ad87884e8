"""One `fricjam pack` run with 1 and with more threads, as a user runs it: are the files the
same (every variable and attribute but the wall time and the thread count), and how much
shorter is the run? Runs alternated, median of --repeats; the packing's own wall_time_s
(preparation only) and the process's wall time (with start-up and the file) both printed.

    python benchmarks/pack_threads.py --threads 1 2 --repeats 3 -- --n 16000 --mu 0.3 --p 1e-4 --seed 0 --max-steps 3000
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

from fricjam.store.records import differences, read_packing

METADATA = {"wall_time_s", "threads"}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default="benchmarks/results/pack_threads.json")
    ap.add_argument("pack_args", nargs=argparse.REMAINDER, help="after --: the fricjam pack arguments")
    a = ap.parse_args()
    args = [x for x in a.pack_args if x != "--"]
    runs = {t: dict(process_s=[], wall_time_s=[]) for t in a.threads}
    diffs = []
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(a.repeats):
            files = {}
            for t in a.threads:
                files[t] = os.path.join(tmp, f"r{r}-T{t}.nc")
                w = time.perf_counter()
                subprocess.run([sys.executable, "-m", "fricjam", "pack", *args, "--threads", str(t),
                                "--out", files[t]], check=True, stderr=subprocess.DEVNULL)
                runs[t]["process_s"].append(time.perf_counter() - w)
                runs[t]["wall_time_s"].append(float(read_packing(files[t]).attrs["wall_time_s"]))
            ref = read_packing(files[a.threads[0]])
            diffs += [(t, differences(ref, read_packing(files[t]), METADATA)) for t in a.threads[1:]]
    t1 = a.threads[0]
    med = {t: {k: statistics.median(v) for k, v in d.items()} for t, d in runs.items()}
    for t in a.threads:
        print(f"T = {t}: wall_time_s {med[t]['wall_time_s']:.2f} s (runs {runs[t]['wall_time_s']}), "
              f"process {med[t]['process_s']:.2f} s; ratio to T = {t1}: "
              f"{med[t]['wall_time_s'] / med[t1]['wall_time_s']:.3f} (wall_time_s), "
              f"{med[t]['process_s'] / med[t1]['process_s']:.3f} (process)")
    same = all(not d for _, d in diffs)
    print("files identical but for wall time and thread count:", same, "" if same else diffs)
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(dict(pack_args=args, runs=runs, median=med, identical=same), f, indent=1)
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
