"""What moves n_m during the creep? Contact events at the target pressure, against N (issue #40, step 6).

The creep is the stage of a preparation at the target pressure: from the first convergence check
with |p / p_t - 1| <= 1 % to convergence (benchmarks/RESULTS.md §28, where n_m falls by 0.06 to
0.13 while z stays). Each packing is prepared with fricjam.pack.prepare's trace, whose records
count, between consecutive checks (every check_every steps) and among the non-rattlers'
contacts (fricjam.pack.contact_events): contacts made and broken, contacts onto the Coulomb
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
"""
import argparse
import json
import statistics
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace

from fricjam.pack import EVENTS, prepare
from fricjam.params import ContactParams, ProtocolParams
from fricjam.text import pm, seed_mean_se

KEYS = ("step", "p_ratio", "z", "n_m", "n_sliding", "n_contacts", "n_nonrattlers") + EVENTS


def run(args):
    n, seed, mu, p, check_every = args
    trace, t0 = [], time.perf_counter()
    protocol = replace(ProtocolParams(), check_every=check_every)
    pk = prepare(n, seed, ContactParams(mu=mu), p, protocol, progress=None, trace=trace)
    return dict(n=n, seed=seed, mu=mu, p=p, check_every=check_every, converged=pk.attrs["converged"],
                steps=pk.attrs["steps"], wall_s=time.perf_counter() - t0,
                creep=creep([{k: r[k] for k in KEYS} for r in trace]))


def creep(tr):
    """The creep's records (after the first within 1 % of p_t, to the end) and its totals."""
    k = next(i for i, r in enumerate(tr) if abs(r["p_ratio"] - 1) <= 0.01)
    rows = tr[k + 1:]
    tot = {e: sum(r[e] for r in rows) for e in EVENTS}
    contacts = statistics.mean(r["n_contacts"] for r in tr[k:])
    return dict(steps=tr[-1]["step"] - tr[k]["step"], contacts=contacts, start=tr[k], end=tr[-1], **tot)


def fmt(x):
    return pm(*seed_mean_se(x))


def table(rows, ns):
    """The page's two tables: events per contact over the creep, and the net change of the
    contacts at the cap (per non-rattler: the change of n_m) split into its terms."""
    out = ["| N | seeds | creep steps (median) | n_m start -> end | made / contact | broken / contact | "
           "onto cap / contact | off cap, kept / contact | off cap, broken / contact | onto cap / contact / 10^4 steps |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    split = ["| N | dn_m over the creep | onto cap / N' | - off cap, kept / N' | - off cap, broken / N' |",
             "|---|---|---|---|---|"]
    for n in ns:
        cs = [r["creep"] for r in rows if r["n"] == n and r["converged"]]
        if not cs:
            continue
        per = {e: [c[e] / c["contacts"] for c in cs] for e in EVENTS}
        nm0, nm1 = fmt([c["start"]["n_m"] for c in cs]), fmt([c["end"]["n_m"] for c in cs])
        steps = statistics.median(c["steps"] for c in cs)
        rate = fmt([1e4 * c["onto_cap"] / c["contacts"] / max(c["steps"], 1) for c in cs])
        out.append(f"| {n} | {len(cs)} | {steps:.0f} | {nm0} -> {nm1} | " + " | ".join(fmt(per[e]) for e in EVENTS)
                   + f" | {rate} |")
        nn = [c["end"]["n_nonrattlers"] for c in cs]
        d = [c["end"]["n_m"] - c["start"]["n_m"] for c in cs]
        terms = [[c[e] / k for c, k in zip(cs, nn)] for e in ("onto_cap", "off_cap", "off_cap_broken")]
        split.append(f"| {n} | {fmt(d)} | " + " | ".join(fmt(t) for t in terms) + " |")
    return out, split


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
        rows = [json.loads(line) for line in open(a.source)]
        out, split = table(rows, sorted({r["n"] for r in rows}))
        print("\n".join(out) + "\n\n" + "\n".join(split))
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
    out, split = table(rows, a.n)
    print("\n".join(out) + "\n\n" + "\n".join(split))


if __name__ == "__main__":
    main()
