"""What moves n_m during the creep? Contact events at the target pressure, against N (issue #40, step 6).

The creep is the stage of a preparation at the target pressure: from the first convergence check
with |p / p_t - 1| <= 1 % to convergence (benchmarks/RESULTS.md §28, where n_m falls by 0.06 to
0.13 while z stays). Each packing is prepared with fricjam.packer.pack.prepare's trace, whose records
count, between consecutive checks (every check_every steps) and among the non-rattlers'
contacts (fricjam.packer.pack.contact_events): contacts made and broken, contacts onto the Coulomb
cap, off it while staying in contact, and off it by breaking. Per packing the script sums them
over the creep and divides by the mean number of contacts then (events per contact), and
splits the net change of the contacts at the cap into its three terms. Means +- SE over seeds
per N. Events that undo each other between two checks are not seen: the counts are lower
bounds at the resolution of check_every (compare --check-every 100 with the default 500).
The trace classifies with the kernel's contact test (f_n > 0, no eps_f). Rows (one per packing,
with its creep's totals and its first and last records) go to a JSON-lines file.

    python benchmarks/creep_events.py --n 256 1000 4000 --seeds 6 --mu 0.3 --p 1e-5 --jobs 2 \\
        --out benchmarks/results/creep_events.jsonl
    python benchmarks/creep_events.py --from benchmarks/results/creep_events.jsonl     # the tables again

The study's own records (the protocol's check_every, one JSON per packing) come from the
finite-size study's rule creep_events (`fricjam creep`, configs/finite_size.yaml's
finite_size.creep); this script is for other samplings (--check-every). The records and the
tables are fricjam.studies.creep's and fricjam.pages.report.creep_section's.
"""
import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace

from fricjam.studies.creep import creep_record, read_records, results
from fricjam.packer.pack import prepare
from fricjam.params import ContactParams, ProtocolParams
from fricjam.pages.report import creep_section


def run(args):
    n, seed, mu, p, check_every = args
    trace, t0 = [], time.perf_counter()
    protocol = replace(ProtocolParams(), check_every=check_every)
    pk = prepare(n, seed, ContactParams(mu=mu), p, protocol, progress=None, trace=trace)
    return creep_record(pk, trace, seed=seed, mu=mu, p=p, check_every=check_every, wall_s=time.perf_counter() - t0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[256, 1000, 4000])
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--mu", type=float, default=0.3)
    ap.add_argument("--p", type=float, default=1e-5)
    ap.add_argument("--check-every", type=int, default=500, help="steps between trace records")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", default="benchmarks/results/creep_events.jsonl")
    ap.add_argument("--from", dest="source", default=None, help="print the tables of a stored JSON-lines file, run nothing")
    a = ap.parse_args()
    if a.source:
        print("\n".join(creep_section(results(read_records([a.source])))))
        return
    todo = [(n, s, a.mu, a.p, a.check_every) for n in a.n for s in range(a.seeds)]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(a.jobs) as ex:
        rows = list(ex.map(run, todo))
    with open(a.out, "w") as f:
        for r in rows:
            f.write(json.dumps(r) + "\n")
    print(f"mu = {a.mu:g}, p = {a.p:g}, check_every = {a.check_every}: {len(rows)} packings, "
          f"{sum(r['wall_s'] for r in rows):.0f} job-seconds, {time.perf_counter() - t0:.0f} s wall; "
          f"converged {sum(r['converged'] for r in rows)}")
    print("\n".join(creep_section(results(rows))))


if __name__ == "__main__":
    main()
