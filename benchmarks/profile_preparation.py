"""Where the steps of a preparation go: a phase profile of the packer (diagnostic).

For every (N, mu, p, seed) one packing is prepared with the trace switched on
(``fricjam.packer.pack.prepare(trace=...)``: one record per convergence check, with the scaled force
residual, pressure error, kinetic energy, z, n_m and the number of contacts at the Coulomb
cap). The run is cut into four phases (:func:`phases`):

1. compression: the fluid is compressed at the barostat's rate cap until p first reaches p_t/2;
2. approach:    until |p/p_t - 1| <= tol_p first holds;
3. creep:       at the target pressure, until the force residual last exceeds 1e-4 <f_n>
                (the plateau of residual ~ 1e-3 while contacts slide on and off the cap);
4. final:       the exponential relaxation from 1e-4 <f_n> to the tolerance tol_f.

Rows (one per packing, with the whole trace) are appended to a JSON-lines file, so an
interrupted profile keeps what it finished; a table of steps and wall time per phase is
printed and, with --plot, a figure of the traces is drawn.

    python benchmarks/profile_preparation.py --n 1000 --mu 0.001 0.3 1000 --p 1e-5 1.41e-6 \
        --seeds 2 --jobs 2 --out benchmarks/results/profile_n1000.jsonl --plot benchmarks/profile_n1000.png
"""
import argparse
import json
import os
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed

import numpy as np

CREEP_LEVEL = 1e-4  # force residual [<f_n>] that ends the creep


def phases(trace, p_tol):
    """Step and wall-time boundaries of the four phases of one traced preparation."""
    step = np.array([r["step"] for r in trace])
    wall = np.array([r["wall_s"] for r in trace])
    pr = np.array([r["p_ratio"] for r in trace])
    f = np.array([r["f_res"] for r in trace])

    def first(mask, start=0):
        k = np.flatnonzero(mask[start:])
        return start + int(k[0]) if k.size else len(trace) - 1

    k1 = first(pr >= 0.5)
    k2 = first(np.abs(pr - 1) <= p_tol, k1)
    above = np.flatnonzero(f > CREEP_LEVEL)
    k3 = max(k2, int(above[-1]) + 1 if above.size else k2)
    k3 = min(k3, len(trace) - 1)
    bounds = [0, k1, k2, k3, len(trace) - 1]
    names = ("compression", "approach", "creep", "final")
    out = {}
    for name, a, b in zip(names, bounds[:-1], bounds[1:]):
        s0 = step[a] if a else 0
        w0 = wall[a] if a else 0.0
        out[name] = dict(steps=int(step[b] - s0), wall_s=float(wall[b] - w0))
    return out


def run_one(args):
    n, mu, p, seed, overrides = args
    from fricjam.packer.pack import prepare
    from fricjam.params import ContactParams, ProtocolParams

    trace = []
    pk = prepare(n, seed, ContactParams(mu=mu), p, ProtocolParams(**overrides), progress=None,
                 trace=trace)
    a = pk.attrs
    return dict(n=n, mu=mu, p=p, seed=seed, protocol=overrides, converged=a["converged"],
                steps=a["steps"], wall_time_s=a["wall_time_s"], tol_p=a["tol_p"], trace=trace)


def table(rows):
    print(f"{'N':>5s} {'mu':>6s} {'p':>8s} {'seed':>4s} {'steps':>9s} {'wall s':>7s} | "
          + " | ".join(f"{k:>19s}" for k in ("compression", "approach", "creep", "final"))
          + " | z_end  n_m_end  n_m range in creep")
    for r in sorted(rows, key=lambda r: (r["n"], -r["p"], r["mu"], r["seed"])):
        ph = phases(r["trace"], r["tol_p"])
        cells = " | ".join(f"{v['steps']:>9d} {100 * v['steps'] / max(r['steps'], 1):4.0f}% "
                           f"{v['wall_s']:4.0f}s" for v in ph.values())
        t = r["trace"]
        k2 = ph["compression"]["steps"] + ph["approach"]["steps"]
        creep_nm = [x["n_m"] for x in t if k2 <= x["step"] <= k2 + ph["creep"]["steps"]]
        rng = f"{min(creep_nm):.3f}-{max(creep_nm):.3f}" if creep_nm else "-"
        print(f"{r['n']:5d} {r['mu']:6g} {r['p']:8.3g} {r['seed']:4d} {r['steps']:9d} "
              f"{r['wall_time_s']:7.1f} | {cells} | {t[-1]['z']:.3f} {t[-1]['n_m']:.3f}  {rng}")


def plot(rows, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ps = sorted({r["p"] for r in rows})
    mus = sorted({r["mu"] for r in rows})
    fig, axes = plt.subplots(3, len(ps), figsize=(5 * len(ps), 8), sharex="col", squeeze=False)
    for c, p in enumerate(ps):
        for r in [r for r in rows if r["p"] == p]:
            t = r["trace"]
            s = np.array([x["step"] for x in t]) / 1e6
            col = f"C{mus.index(r['mu'])}"
            ls = "-" if r["seed"] % 2 == 0 else "--"
            lab = f"mu={r['mu']:g} seed {r['seed']}"
            axes[0, c].semilogy(s, [x["f_res"] for x in t], ls, color=col, lw=0.8, label=lab)
            axes[1, c].semilogy(s, [abs(x["p_ratio"] - 1) + 1e-7 for x in t], ls, color=col, lw=0.8)
            axes[2, c].plot(s, [x["n_m"] for x in t], ls, color=col, lw=0.8)
        axes[0, c].axhline(CREEP_LEVEL, color="0.6", lw=0.5)
        axes[0, c].set_title(f"N = {rows[0]['n']}, p = {p:g}")
        axes[0, c].set_ylabel("max|F| / <f_n>")
        axes[1, c].set_ylabel("|p/p_t - 1|")
        axes[2, c].set_ylabel("n_m (contacts at the cap / N')")
        axes[2, c].set_xlabel("steps [millions]")
        axes[0, c].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--mu", type=float, nargs="+", default=[0.001, 0.3, 1000])
    ap.add_argument("--p", type=float, nargs="+", default=[1e-5, 1.41e-6])
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--protocol", default="{}", help="JSON of ProtocolParams overrides")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", default="benchmarks/results/profile.jsonl")
    ap.add_argument("--plot", default=None)
    a = ap.parse_args()
    over = json.loads(a.protocol)
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    rows = [json.loads(line) for line in open(a.out)] if os.path.exists(a.out) else []
    done = {(r["n"], r["mu"], r["p"], r["seed"], json.dumps(r["protocol"], sort_keys=True))
            for r in rows}
    todo = [(a.n, mu, p, s, over) for p in a.p for mu in a.mu for s in range(a.seeds)
            if (a.n, mu, p, s, json.dumps(over, sort_keys=True)) not in done]
    with ProcessPoolExecutor(a.jobs) as ex:
        for fut in as_completed([ex.submit(run_one, t) for t in todo]):
            r = fut.result()
            rows.append(r)
            with open(a.out, "a") as f:
                f.write(json.dumps(r) + "\n")
            print(f"done N={r['n']} mu={r['mu']} p={r['p']} seed={r['seed']} steps={r['steps']} "
                  f"wall={r['wall_time_s']:.1f}", file=sys.stderr, flush=True)
    sel = [r for r in rows if r["n"] == a.n and r["protocol"] == over]
    table(sel)
    if a.plot:
        plot(sel, a.plot)


if __name__ == "__main__":
    main()
