"""Protocol study: z, n_m, dz, steps and wall time of packings per preparation protocol.

Each variant is a set of ProtocolParams overrides. For every (variant, mu, p, seed) one
packing is prepared; rows are appended to a JSON-lines file (so an interrupted scan keeps
what it finished, and a rerun skips rows already there), and a table of medians and
spreads (min-max over seeds) is printed.

    python benchmarks/protocol_scan.py --n 256 --mu 0.001 0.3 1000 --p 1e-5 --seeds 3 \
        --variant default --variant gamma_g=1.0 --variant barostat_rate=1e-4 --jobs 2
"""
import argparse
import json
import os
import statistics
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed

from fricjam.spectrum.classify import classify
from fricjam.store.contactset import build_contact_set
from fricjam.packer.pack import prepare
from fricjam.params import ContactParams, ProtocolParams
from fricjam.studies.scans import parse_variant


def run_one(n, mu, p, seed, overrides, variant=None, eps_f=0.0):
    contact = ContactParams(mu=mu)
    pk = prepare(n, seed, contact, p, ProtocolParams(**overrides), progress=None)
    cs = build_contact_set(pk.x, pk.y, pk.radius, pk.box_length, pk.contact_i, pk.contact_j,
                           pk.f_t, mu, kappa=contact.kappa, f_n=pk.f_n)
    c = classify(cs, n, mu, eps_f=eps_f)
    a = pk.attrs
    head = {} if variant is None else dict(variant=variant)
    if eps_f:
        head["eps_f"] = eps_f
    return dict(**head, n=n, mu=mu, p=p, seed=seed, converged=a["converged"], steps=a["steps"],
                wall_time_s=a["wall_time_s"], p_max_over_target=a["p_max_over_target"],
                dt_halvings=a["dt_halvings"],
                z=c["z"], n_m=c["n_m"], dz=c["dz"],
                n_nonrattlers=c["n_nonrattlers"],
                n_m_eps={str(k): v for k, v in c["n_m_eps"].items()})


def _run_args(args):
    return run_one(*args)


def summarize(rows):
    groups = {}
    for r in rows:
        groups.setdefault((r["variant"], r["mu"], r["p"]), []).append(r)
    print(f"{'variant':34s} {'mu':>7s} {'p':>8s} {'ok':>4s} {'z':>14s} {'n_m':>14s} "
          f"{'dz (min..max)':>22s} {'steps':>9s} {'wall s':>7s}")
    for (v, mu, p), rs in sorted(groups.items(), key=lambda t: (t[0][0], t[0][1], -t[0][2])):
        ok = [r for r in rs if r["converged"]]
        med = lambda k, rr=ok: statistics.median(r[k] for r in rr) if rr else float("nan")
        dzs = [r["dz"] for r in ok] or [float("nan")]
        print(f"{v:34s} {mu:7g} {p:8.2e} {len(ok)}/{len(rs)} {med('z'):14.4f} {med('n_m'):14.4f} "
              f"{med('dz'):8.4f} ({min(dzs):.3f}..{max(dzs):.3f}) {med('steps'):9.0f} {med('wall_time_s'):7.1f}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=256)
    ap.add_argument("--mu", type=float, nargs="+", default=[0.001, 0.3, 1000])
    ap.add_argument("--p", type=float, nargs="+", default=[1e-5])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--variant", action="append", default=None)
    ap.add_argument("--out", default="benchmarks/results/protocol_scan.jsonl")
    ap.add_argument("--summary-only", action="store_true")
    ap.add_argument("--jobs", type=int, default=1, help="packings prepared at once (one per core)")
    ap.add_argument("--eps-f", dest="eps_f", type=float, default=0.0,
                    help="contact rule of the classification (config.yaml's classify.eps_f: 1e-5)")
    a = ap.parse_args()
    variants = a.variant or ["default"]
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    rows = [json.loads(l) for l in open(a.out)] if os.path.exists(a.out) else []
    done = {(r["variant"], r["n"], r["mu"], r["p"], r["seed"]) for r in rows}
    todo = [(a.n, mu, p, seed, parse_variant(v), v, a.eps_f) for v in variants for p in a.p for mu in a.mu
            for seed in range(a.seeds) if (v, a.n, mu, p, seed) not in done]
    if not a.summary_only:
        with ProcessPoolExecutor(a.jobs) as ex:
            for fut in as_completed([ex.submit(_run_args, t) for t in todo]):
                r = fut.result()
                rows.append(r)
                with open(a.out, "a") as f:
                    f.write(json.dumps(r) + "\n")
                print(json.dumps(r), file=sys.stderr, flush=True)
    summarize([r for r in rows if r["n"] == a.n])


if __name__ == "__main__":
    main()
