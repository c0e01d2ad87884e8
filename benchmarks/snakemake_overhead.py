"""The CPU time of the main Snakemake process over one run: the study's own overhead.

Runs the command after ``--`` (a snakemake invocation) as a child, and reads the child's own
utime + stime from /proc/PID/stat (its threads included, the jobs it starts excluded) after
it has exited but before it is reaped (``waitid(WNOWAIT)``), so the whole run is counted.
Also prints the machine's CPU time over the same run (/proc/stat) and the share of the
machine the main process took: main CPU / (wall time x cores).

    python benchmarks/snakemake_overhead.py --out benchmarks/results/overhead.json -- snakemake -j2
"""
import argparse
import json
import os
import subprocess
import sys
import time


def proc_cpu(pid: int) -> float:
    """utime + stime of process pid alone [s] (fields 14 and 15 of /proc/PID/stat)."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def machine_cpu() -> float:
    """Busy CPU time of the whole machine since boot [s] (/proc/stat, all but idle and iowait)."""
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    return (sum(v[:8]) - v[3] - v[4]) / os.sysconf("SC_CLK_TCK")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="benchmarks/results/snakemake_overhead.json")
    ap.add_argument("--label", default="")
    ap.add_argument("command", nargs=argparse.REMAINDER, help="after --: the snakemake command")
    a = ap.parse_args()
    cmd = [x for x in a.command if x != "--"] if a.command[:1] == ["--"] else a.command
    if not cmd:
        ap.error("give the snakemake command after --")
    cores = os.cpu_count()
    m0, t0 = machine_cpu(), time.perf_counter()
    proc = subprocess.Popen(cmd)
    os.waitid(os.P_PID, proc.pid, os.WEXITED | os.WNOWAIT)  # exited, not yet reaped
    main_cpu, wall, machine = proc_cpu(proc.pid), time.perf_counter() - t0, machine_cpu() - m0
    rc = proc.wait()
    res = dict(label=a.label, command=cmd, returncode=rc, wall_s=wall, cores=cores,
               main_process_cpu_s=main_cpu, machine_cpu_s=machine,
               main_share_of_machine=main_cpu / (wall * cores),
               main_share_of_busy_cpu=main_cpu / machine if machine > 0 else float("nan"))
    print(f"{a.label or ' '.join(cmd)}: exit {rc}, wall {wall:.0f} s; main process {main_cpu:.1f} s CPU "
          f"= {100 * res['main_share_of_machine']:.2f} % of the machine ({cores} cores), "
          f"{100 * res['main_share_of_busy_cpu']:.2f} % of all busy CPU ({machine:.0f} s)")
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(res, f, indent=1)
    return rc


if __name__ == "__main__":
    sys.exit(main())
