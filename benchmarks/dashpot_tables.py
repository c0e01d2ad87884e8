"""The tables of issue #28 (benchmarks/RESULTS.md §31) from protocol-scan records
(benchmarks/protocol_scan.py): the faithfulness of the pairwise dashpot update against the
explicit one and in dt, the steps of strong dashpots at the hardest point against the
default protocol, and the hard cases.

    python benchmarks/dashpot_tables.py --faithfulness benchmarks/results/dashpot_faithfulness.jsonl \
        --steps benchmarks/results/dashpot_steps.jsonl --hard benchmarks/results/dashpot_hard_cases.jsonl \
        --out benchmarks/results/dashpots.md
"""
import argparse
import json
import math
import statistics
from collections import defaultdict

from fricjam.text import seed_mean_se as mean_se


def load(path):
    with open(path) as f:
        return [json.loads(line) for line in f]


def groups(rows):
    g = defaultdict(list)
    for r in rows:
        g[(r["variant"], r["mu"], r["p"])].append(r)
    return g


def faithfulness(rows, ref):
    """Each variant against ref per (mu, p): means +- SE of z, n_m, dz and their differences
    in combined SE (|d| <= 2 passes), with the median steps."""
    g = groups(rows)
    variants = sorted({v for v, _, _ in g}, key=lambda v: (v != ref, v))
    points = sorted({(mu, p) for _, mu, p in g})
    out = ["| mu | p | update | seeds (converged) | z | n_m | dz | d z / SE | d n_m / SE | d dz / SE | median steps |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    worst = 0.0
    for mu, p in points:
        base = g.get((ref, mu, p), [])
        for v in variants:
            rs = g.get((v, mu, p), [])
            if not rs:
                continue
            ok = [r for r in rs if r["converged"]]
            cells, ds = [], []
            for q in ("z", "n_m", "dz"):
                m, e = mean_se([r[q] for r in ok])
                cells.append(f"{m:.4f} ± {e:.4f}")
                if v != ref and base:
                    mb, eb = mean_se([r[q] for r in base if r["converged"]])
                    d = (m - mb) / math.hypot(e, eb) if math.hypot(e, eb) > 0 else 0.0
                    worst = max(worst, abs(d))
                    ds.append(f"{d:+.2f}")
                else:
                    ds.append("")
            steps = statistics.median(r["steps"] for r in rs)
            out.append(f"| {mu:g} | {p:g} | {v} | {len(rs)} ({len(ok)}) | " + " | ".join(cells + ds)
                       + f" | {steps:.0f} |")
    return out, worst


def steps_table(rows, ref="default"):
    g = defaultdict(list)
    for r in rows:
        g[r["variant"]].append(r)
    base = statistics.median(r["steps"] for r in g[ref])
    out = ["| protocol | seeds (converged) | median steps | ratio to default | median wall s | n_m | dz |",
           "|---|---|---|---|---|---|---|"]
    for v, rs in g.items():
        s = statistics.median(r["steps"] for r in rs)
        nm, e1 = mean_se([r["n_m"] for r in rs])
        dz, e2 = mean_se([r["dz"] for r in rs])
        out.append(f"| {v} | {len(rs)} ({sum(r['converged'] for r in rs)}) | {s:.0f} | {s / base:.2f} | "
                   f"{statistics.median(r['wall_time_s'] for r in rs):.1f} | {nm:.3f} ± {e1:.3f} | {dz:.3f} ± {e2:.3f} |")
    return out


def _join(rs, q):
    return ", ".join(f"{r[q]:.3f}" for r in rs)


def hard_table(rows):
    out = ["| gamma_n = gamma_t | mu | p | converged | steps (each seed) | z | n_m |",
           "|---|---|---|---|---|---|---|"]
    for (v, mu, p), rs in sorted(groups(rows).items(), key=lambda t: (float(t[0][0].split(",")[0].split("=")[1]), t[0][1], t[0][2])):
        g = v.split(",")[0].split("=")[1]
        rs = sorted(rs, key=lambda r: r["seed"])
        out.append(f"| {g} | {mu:g} | {p:g} | {sum(r['converged'] for r in rs)} of {len(rs)} | "
                   f"{', '.join(str(r['steps']) for r in rs)} | {_join(rs, 'z')} | {_join(rs, 'n_m')} |")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--faithfulness", required=True)
    ap.add_argument("--steps", required=True)
    ap.add_argument("--hard", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    rows = load(a.faithfulness)
    ref = next(r["variant"] for r in rows if "explicit" in r["variant"])
    faith, worst = faithfulness(rows, ref)
    pw = ref.replace(",dashpot_update=explicit", "")
    fine = [r for r in rows if r["variant"] in (pw, pw + ",c_dt=0.25")]
    dt_conv, worst_dt = faithfulness(fine, pw)
    text = ["# Contact dashpots: the pairwise exact update (issue #28)", "",
            f"## Faithfulness: each update against `{ref}` (N = {rows[0]['n']}; |d| / SE <= 2 passes)", "",
            *faith, "", f"Largest |difference| / SE: {worst:.2f}.", "",
            f"## Convergence in dt: the pairwise update at c_dt = 0.25 against 0.5 (`{pw}`)", "",
            *dt_conv, "", f"Largest |difference| / SE: {worst_dt:.2f}.", "",
            "## Steps at N = 256, mu = 0.001, p = 1.41e-6 (dashpots 0.5 with and without the drag)", "",
            *steps_table(load(a.steps)), "", "## Hard cases (N = 256, the default drag and dashpots)", "",
            *hard_table(load(a.hard)), ""]
    with open(a.out, "w") as f:
        f.write("\n".join(text))
    print("\n".join(text))


if __name__ == "__main__":
    main()
