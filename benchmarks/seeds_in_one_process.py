"""A study's per-packing jobs in one process per core, and what that saves.

A Snakemake job of the pack or classify stage starts a new Python, imports NumPy and numba and
loads numba's cached kernels: about 2.5 s at N = 256, where the packing itself takes 0.1-0.5 s at
p >= 1e-5. For thousands of seeds of small packings (issue #40's SE bounds at N = 256) that start
is most of the cost. This script takes the study's own command lines from Snakemake
(`snakemake -n -p TARGETS`: the rules' shell commands, every protocol argument as the study
passes it) and runs each through `fricjam.cli.main` in a worker process that imported fricjam
once, writing the same output files and the same per-job logs (stderr to the rule's log
path). Each packing is packed, then classified, by one worker; `--jobs` workers share the seeds.

What it leaves out: Snakemake's metadata and per-job benchmark files for these jobs (a later
`snakemake` run finds the files present and plans nothing for them; their timings are this
script's table). What it checks first (`--verify K`): K packings the study has already made are
made again from their command lines into a scratch folder, alternately as Snakemake runs them
(a new `python -m fricjam` per job) and in process, and every remade file is compared by digest
with the study's, every variable and attribute but the volatile ones (wall time, source path,
version: tests/golden/make_golden.file_digest); any difference stops the run. The median seconds
per job of both ways, measured in that one run, give the saving.

    python benchmarks/seeds_in_one_process.py --jobs 2 --verify 3 -- \\
        all --until classify --configfile configs/finite_size.yaml

With targets that all exist, nothing is planned and only the check (and its timing) runs.

Prints per stage the median seconds per call in process, the Snakemake jobs' median of the
same point from logs/timings/, and the wall time; writes benchmarks/results/seeds_in_one_process.json.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import os
import re
import shlex
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "golden"))


def planned_commands(snakemake_args: list[str]) -> list[tuple[str, list[str], str]]:
    """(stage, argv after 'python -m fricjam', log path) of every planned pack and classify job."""
    out = subprocess.run(["snakemake", "-n", "-p", "--nolock", *snakemake_args], capture_output=True,
                         text=True, cwd=ROOT)
    if out.returncode:
        sys.exit(f"snakemake -n failed:\n{out.stderr[-2000:]}")
    cmds = []
    for line in (out.stdout + out.stderr).splitlines():
        m = re.match(r"\s*Shell command: (?:.*?; )?(python -m fricjam .*?)\s*$", line)
        # a rule that packs and classifies in one job (prep_pack): 'pack ... 2> LOG && classify ... 2>> LOG'
        for part in (m.group(1).split(" && ") if m else []):
            job = re.match(r"python -m fricjam (pack|classify) (.*) 2>>? (\S+)$", part)
            if job:
                cmds.append((job.group(1), [job.group(1)] + shlex.split(job.group(2)), job.group(3)))
    return cmds


def _out(argv: list[str]) -> str:
    return argv[argv.index("--out") + 1]


def chains(cmds) -> list[list[tuple[list[str], str]]]:
    """One chain per packing: its pack job (if planned), then its classify job (if planned)."""
    by_pack = {}
    for stage, argv, log in cmds:
        key = _out(argv) if stage == "pack" else argv[1]
        by_pack.setdefault(key, {})[stage] = (argv, log)
    return [[c[s] for s in ("pack", "classify") if s in c] for c in by_pack.values()]


def run_chain(chain, in_process: bool = True) -> list[tuple[str, float, int]]:
    """Run one packing's jobs, stderr to each job's log, in this process (fricjam.cli.main) or
    as Snakemake runs them (a new `python -m fricjam` per job): (stage, seconds, exit code)
    each, up to the first that fails."""
    from fricjam.cli import main

    res = []
    for argv, log in chain:
        os.makedirs(os.path.dirname(log) or ".", exist_ok=True)
        t0 = time.perf_counter()
        with open(log, "w") as f:
            if in_process:
                with contextlib.redirect_stderr(f):
                    rc = main(argv)
            else:
                rc = subprocess.run([sys.executable, "-m", "fricjam", *argv], stderr=f).returncode
        res.append((argv[0], time.perf_counter() - t0, rc))
        if rc:
            break
    return res


def _redirect(chain, scratch: str):
    """The chain with its outputs and logs moved under scratch (inputs of classify too)."""
    out = []
    for argv, log in chain:
        a = [os.path.join(scratch, t) if t.startswith("results/") else t for t in argv]
        out.append((a, os.path.join(scratch, log)))
    return out


def verify(existing: list[str], config_args: list[str], k: int) -> dict:
    """Remake k existing classes files' packings and classes from their command lines in a scratch
    folder, alternately as Snakemake runs them (a new interpreter per job) and in this process;
    compare both digests with the study's files (exit on any difference) and return the median
    seconds per job of each way, measured in this one run."""
    from make_golden import file_digest

    cmds = planned_commands([*existing[:k], "--forcerun", "pack", "classify", *config_args])
    times = {}
    for chain in chains(cmds):
        for how, in_process in (("new interpreter", False), ("in process", True)):
            with tempfile.TemporaryDirectory() as scratch:
                red = _redirect(chain, scratch)
                for (stage, sec, rc), (argv, _) in zip(run_chain(red, in_process), chain):
                    if rc:
                        sys.exit(f"verify: {argv[0]} exit {rc} ({how})")
                    times.setdefault((stage, how), []).append(sec)
                for (argv, _), (new, _) in zip(chain, red):
                    if file_digest(_out(argv)) != file_digest(_out(new)):
                        sys.exit(f"verify: {_out(argv)} remade {how} differs")
        print(f"verify: {_out(chain[-1][0])} and its packing remade both ways, same digests")
    med = {f"{stage}, {how}": statistics.median(v) for (stage, how), v in sorted(times.items())}
    for key, v in med.items():
        print(f"  {key}: median {v:.3f} s per job")
    return med


def snakemake_median(stage: str, folder: str) -> float:
    """Median seconds of the Snakemake jobs of this stage at one point, its results folder
    (results/<kind>/N.../mu.../p...), from logs/timings/; NaN if none."""
    point = folder.split("results/", 1)[1].split("/", 1)[1]  # N.../mu.../p...
    files = list((ROOT / "logs" / "timings" / stage).glob(f"{point}/seed*.tsv"))
    s = []
    for f in files:
        rows = f.read_text().splitlines()
        if len(rows) > 1:
            s.append(float(rows[1].split("\t")[0]))
    return statistics.median(s) if s else float("nan")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--verify", type=int, default=3, help="existing packings remade and compared first")
    ap.add_argument("--out", default="benchmarks/results/seeds_in_one_process.json")
    ap.add_argument("snakemake_args", nargs=argparse.REMAINDER, help="after --: targets and --configfile ...")
    a = ap.parse_args()
    sm = [x for x in a.snakemake_args if x != "--"]
    cfg = sm[sm.index("--configfile"):] if "--configfile" in sm else []
    os.chdir(ROOT)
    cmds = planned_commands(sm)
    todo = chains(cmds)
    print(f"{len(cmds)} planned jobs, {len(todo)} packings")
    checked = {}
    if a.verify:  # existing packings of the first planned point, or the targets named when all exist
        given = [t for t in sm if t.endswith(".nc") and os.path.exists(t)]
        point = os.path.dirname(_out(todo[0][-1][0])) if todo else None
        existing = sorted(str(p) for p in Path(point).glob("seed*.nc")) if point else given
        checked = verify(existing, cfg, a.verify) if existing else {}
    t0 = time.perf_counter()
    with ProcessPoolExecutor(a.jobs) as ex:
        results = list(ex.map(run_chain, todo, chunksize=8))
    wall = time.perf_counter() - t0
    failed = [c[0][0] for c, r in zip(todo, results) if any(rc for *_, rc in r)]
    rows = {}
    for chain, res in zip(todo, results):
        for (argv, _), (stage, sec, _) in zip(chain, res):
            key = (stage, os.path.dirname(_out(argv)))
            rows.setdefault(key, []).append(sec)
    table = []
    print(f"{'stage':9s} {'point':38s} {'calls':>6s} {'in process s':>12s} {'snakemake job s':>15s}")
    for (stage, point), secs in sorted(rows.items()):
        sm_med = snakemake_median(stage, point)
        table.append(dict(stage=stage, point=point, calls=len(secs), in_process_median_s=statistics.median(secs),
                          snakemake_job_median_s=sm_med))
        print(f"{stage:9s} {point:38s} {len(secs):6d} {statistics.median(secs):12.3f} {sm_med:15.2f}")
    print(f"wall {wall:.0f} s for {len(todo)} packings with {a.jobs} workers; failed: {len(failed)}")
    Path(a.out).write_text(json.dumps(dict(command=" ".join(sys.argv), jobs=a.jobs, packings=len(todo), wall_s=wall,
                                           failed=failed, rows=table, verify_median_s=checked), indent=1) + "\n")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
