"""Speed against error: what each setting of the packer and of the spectrum costs, and how
wrong it can be, as tidy tables and Pareto-style figures (config study: speed_error).

Contract
--------
* Packer. :func:`packer_rows` reads pairs of (packing, classes) files of protocol variants
  (the method is the variant's name, the setting its overrides); :func:`packer_summary`
  gives, per (method, N, mu, p): the seeds, median wall time and steps per packing, and for
  z, n_m and dz the mean, its standard error, the error = mean - mean of the reference
  method (the strictest settings) with the combined standard error, and the two-sample KS
  p-value against the reference. A difference smaller than its combined standard error is
  not a measured error: the figures draw it with its error bar.
* Spectrum. :func:`spectrum_measure` times one eigen-method on one dynamical matrix and
  records its peak memory; it returns the integrated DOS C(w) on the DOS bin edges and w*
  (dense: also w* of the exact frequencies, the reference). :func:`spectrum_summary` joins
  the rows of one N: errors of C (largest count difference on the bin edges), of the DOS (L1
  distance of the histograms) and of w*, against dense where it exists and against the
  finest slicing otherwise. Shift-invert gives the K lowest modes: C is known only below the
  K-th mode (its coverage is reported) and w* not at all.
* :func:`bootstrap_vs_seeds`: the relative 95 % bootstrap interval of w* against the number
  of seeds pooled, and the seeds needed for a half-width of 5 % (a 1/sqrt(seeds) fit).

Units: times in s, memory in MB, w dimensionless.
"""
from __future__ import annotations

import json
import resource
import time

import numpy as np

from fricjam.store.records import packing_attrs, read_classes
from fricjam.spectrum import eigen
from fricjam.spectrum.dos import (W_REF, count_grid, omega2_at, omega_star, omega_star_counts, omega_star_with_errors,
    rescaled_frequencies)

QUANTITIES = ("z", "n_m", "dz")


def packer_rows(pairs, method: str, setting: str):
    """Rows (one per packing) of (packing, classes) file pairs of one protocol variant."""
    rows = []
    for pk_path, cl_path in pairs:
        a = packing_attrs(pk_path)
        c = read_classes(cl_path).attrs
        rows.append(dict(kind="packer", method=method, setting=setting, N=int(a["n_particles"]),
                         mu=float(a["mu"]), p=float(a["p_target"]), seed=int(a["seed"]),
                         converged=int(a["converged"]), wall_time_s=float(a["wall_time_s"]),
                         steps=int(a["steps"]), dt_halvings=int(a.get("dt_halvings", 0)),
                         z=float(c["z"]), n_m=float(c["n_m"]),
                         dz=float(c["dz"])))
    return rows


def _mean_se(x):
    x = np.asarray(x, float)
    return float(x.mean()), float(x.std(ddof=1) / np.sqrt(x.size)) if x.size > 1 else float("nan")


def packer_summary(rows, reference: str):
    """Per (method, N, mu, p): cost and the errors of z, n_m, dz against the reference."""
    from scipy.stats import ks_2samp

    groups = {}
    for r in rows:
        if r["converged"]:
            groups.setdefault((r["method"], r["N"], r["mu"], r["p"]), []).append(r)
    out = []
    for (m, n, mu, p), rr in sorted(groups.items()):
        ref = groups.get((reference, n, mu, p))
        row = dict(kind="packer", method=m, setting=rr[0]["setting"], N=n, mu=mu, p=p,
                   n_seeds=len(rr), wall_time_s=float(np.median([r["wall_time_s"] for r in rr])),
                   steps=float(np.median([r["steps"] for r in rr])),
                   n_unconverged=sum(1 for r in rows if (r["method"], r["N"], r["mu"], r["p"]) == (m, n, mu, p)
                                     and not r["converged"]),
                   n_restarted=sum(1 for r in rr if r.get("dt_halvings", 0)))
        for q in QUANTITIES:
            x = [r[q] for r in rr]
            row[f"{q}_mean"], row[f"{q}_se"] = _mean_se(x)
            if ref:
                y = [r[q] for r in ref]
                my, sy = _mean_se(y)
                row[f"{q}_error"] = row[f"{q}_mean"] - my
                row[f"{q}_error_se"] = float(np.hypot(row[f"{q}_se"], sy))
                same = np.ptp(x + y) == 0
                row[f"{q}_ks_p"] = 1.0 if same else float(ks_2samp(x, y).pvalue)
        out.append(row)
    return out


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def spectrum_measure(D, p: float, method: str, setting: float, edges, bandwidth: float,
                     zero_tol: float = 1e-9) -> dict:
    """Time, peak memory, C at the DOS bin edges and w* of one method on one matrix.

    method: dense (setting unused), slice (setting k: the fine count grid has spacing h/k) or
    shift-invert (setting K: the K lowest non-trivial modes).
    """
    sig_edges = omega2_at(edges, p)
    t0 = time.perf_counter()
    out = dict(kind="spectrum", method=method, setting=float(setting), n_dof=int(D.shape[0]))
    if method == "dense":
        s = eigen.spectrum(D, zero_tol)
        grid = count_grid(edges, bandwidth)
        c = eigen.counts_from_eigenvalues(s["omega2"], s["tol"], omega2_at(grid, p))
        out["count_edges"] = eigen.counts_from_eigenvalues(s["omega2"], s["tol"], sig_edges)
        out["omega_star"] = omega_star_counts(grid, c, bandwidth)
        out["omega_star_exact"] = omega_star(rescaled_frequencies(s["omega2"], s["tol"], p), bandwidth)
        out["coverage_w"] = float("inf")
    elif method == "slice":
        grid = _fine_grid(edges, bandwidth, setting)
        c = eigen.slice_counts(D, omega2_at(grid, p), zero_tol)
        idx = np.searchsorted(grid, np.round(np.asarray(edges, float), 12))
        out["count_edges"] = c["count_below"][idx]
        out["omega_star"] = omega_star_counts(grid, c["count_below"], bandwidth)
        out["n_counts"] = int(grid.size)
        out["n_shifted"] = c["n_shifted"]
        out["coverage_w"] = float("inf")
    elif method == "shift-invert":
        tol = zero_tol * eigen.largest_eigenvalue(D)
        lam, _ = eigen.lowest_modes(D, int(setting), tol)
        w = rescaled_frequencies(np.maximum(lam, 0), -np.inf, p)
        cov = float(w.max()) if w.size else 0.0
        ce = np.searchsorted(np.sort(w), np.asarray(edges, float)).astype(float)
        ce[np.asarray(edges) >= cov] = np.nan  # C is known only below the K-th mode
        out["count_edges"] = ce
        out["omega_star"] = float("nan")
        out["coverage_w"] = cov
    else:
        raise ValueError(f"parameter 'method' = {method!r} must be dense, slice or shift-invert")
    out["wall_time_s"] = time.perf_counter() - t0
    out["peak_mem_mb"] = _peak_rss_mb()
    return out


def _fine_grid(edges, h, k):
    """The count grid with fine spacing h/k (k = 2 is the standard, dos.count_grid)."""
    dw = h / float(k)
    fine = dw * np.arange(int(np.ceil((W_REF + 12.0 * h) / dw)) + 1)
    return np.unique(np.round(np.concatenate([fine, np.asarray(edges, float)]), 12))


def spectrum_summary(rows, edges):
    """Errors of every spectrum row against the reference of its N (dense, else the slice
    with the finest grid): max |dC| on the bin edges, L1 distance of the unit-area DOS,
    |dw*| (and, where dense exists, |w* - w* of the exact frequencies|)."""
    out = []
    widths = np.diff(np.asarray(edges, float))
    by_n = {}
    for r in rows:
        by_n.setdefault(r["N"], []).append(r)
    for n, rr in sorted(by_n.items()):
        dense = [r for r in rr if r["method"] == "dense"]
        slices = sorted([r for r in rr if r["method"] == "slice"], key=lambda r: -r["setting"])
        ref = dense[0] if dense else (slices[0] if slices else None)
        for r in rr:
            row = {k: v for k, v in r.items() if k not in ("count_edges",)}
            row["reference"] = f"{ref['method']} {ref['setting']:g}" if ref else ""
            if ref is not None:
                a, b = np.asarray(r["count_edges"], float), np.asarray(ref["count_edges"], float)
                ok = np.isfinite(a)
                row["count_error_max"] = float(np.max(np.abs(a[ok] - b[ok]))) if ok.any() else float("nan")
                if ok.all():
                    ha, hb = np.diff(a), np.diff(b)
                    da, db = ha / (ha.sum() * widths), hb / (hb.sum() * widths)
                    row["dos_l1"] = float(np.sum(np.abs(da - db) * widths))
                else:
                    row["dos_l1"] = float("nan")
                row["omega_star_error"] = abs(r["omega_star"] - ref["omega_star"])
                if dense:
                    row["omega_star_error_exact"] = abs(r["omega_star"] - dense[0]["omega_star_exact"])
            out.append(row)
    return out


def bootstrap_vs_seeds(counts_by_point, w_grid, h, subsets=(4, 8, 16), n_boot=400):
    """Relative 95 % half-width of w* against the number of pooled seeds per (mu, p) (from 4
    seeds: a bootstrap of 2 seeds has only 3 distinct resamples).

    counts_by_point: {(mu, p): (S, G) counts}. Returns rows (mu, p, seeds, omega_star,
    half_width_rel) and, per point, the seeds for 5 % from half_width = c / sqrt(seeds).
    """
    rows, need = [], {}
    for (mu, p), c in sorted(counts_by_point.items()):
        hw = []
        for s in subsets:
            if s > len(c):
                continue
            r = omega_star_with_errors(np.asarray(c[:s]), w_grid, h, n_boot=n_boot)
            w = r["omega_star"]
            rel = (r["omega_star_high"] - r["omega_star_low"]) / (2 * w) if w > 0 else float("nan")
            rows.append(dict(kind="bootstrap", mu=mu, p=p, seeds=s, omega_star=w, half_width_rel=rel))
            if np.isfinite(rel) and rel > 0:
                hw.append((s, rel))
        if hw:
            k = np.exp(np.mean([np.log(r) + 0.5 * np.log(s) for s, r in hw]))
            need[(mu, p)] = float((k / 0.05) ** 2)
    return rows, need


def dump_json(obj, path):
    def conv(o):
        if isinstance(o, np.ndarray):
            return o.tolist()
        if isinstance(o, (np.floating, np.integer)):
            return o.item()
        raise TypeError(type(o))

    with open(path, "w") as f:
        json.dump(obj, f, default=conv, indent=1)


# ---------------------------------------------------------------------------------------
# figures
# ---------------------------------------------------------------------------------------


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _finish(fig, outs):
    fig.tight_layout()
    for o in outs:
        fig.savefig(o, dpi=150)
    _plt().close(fig)


def pareto_figure(summary, quantity: str, default: str, reference: str, outs):
    """Wall time per packing against the error of the seed mean of one observable, one panel
    per (mu, p), every method a point with its combined standard error; default starred."""
    plt = _plt()
    rows = [r for r in summary if f"{quantity}_error" in r and r["N"] == min(x["N"] for x in summary)]
    mus = sorted({r["mu"] for r in rows})
    ps = sorted({r["p"] for r in rows}, reverse=True)
    fig, axes = plt.subplots(len(ps), len(mus), figsize=(3.2 * len(mus), 2.7 * len(ps)), squeeze=False)
    methods = sorted({r["method"] for r in rows})
    for i, p in enumerate(ps):
        for j, mu in enumerate(mus):
            ax = axes[i, j]
            for r in [r for r in rows if r["mu"] == mu and r["p"] == p]:
                k = methods.index(r["method"])
                mk = "*" if r["method"] == default else ("s" if r["method"] == reference else "o")
                ax.errorbar(r["wall_time_s"], r[f"{quantity}_error"], yerr=r[f"{quantity}_error_se"],
                            fmt=mk, color=f"C{k % 10}", ms=9 if mk == "*" else 4, capsize=2)
                ax.annotate(r["method"], (r["wall_time_s"], r[f"{quantity}_error"]), fontsize=5,
                            xytext=(3, 2), textcoords="offset points")
            ax.axhline(0, color="0.5", lw=0.6)
            ax.set_xscale("log")
            ax.set_title(f"$\\mu={mu:g}$, $p={p:.3g}$", fontsize=8)
            if i == len(ps) - 1:
                ax.set_xlabel("median wall time per packing [s]", fontsize=7)
            if j == 0:
                ax.set_ylabel(f"error of mean {quantity} vs {reference}", fontsize=7)
            ax.tick_params(labelsize=6)
    n = rows[0]["N"] if rows else 0
    fig.suptitle(f"{quantity}: speed against error, N = {n} (default starred; error bars: combined "
                 "standard error of the two seed means)", fontsize=8)
    _finish(fig, outs)


def spectrum_figure(rows, outs):
    """Wall time and peak memory against N for each spectrum method and setting."""
    plt = _plt()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(8, 3.4))
    keys = sorted({(r["method"], r["setting"]) for r in rows})
    for k, (m, s) in enumerate(keys):
        rr = sorted([r for r in rows if (r["method"], r["setting"]) == (m, s)], key=lambda r: r["N"])
        lab = m if m == "dense" else f"{m} {'h/' if m == 'slice' else 'K='}{s:g}"
        n = [r["N"] for r in rr]
        ax.plot(n, [r["wall_time_s"] for r in rr], "o-", color=f"C{k}", ms=4, label=lab)
        bx.plot(n, [r["peak_mem_mb"] for r in rr], "o-", color=f"C{k}", ms=4, label=lab)
    for a, t in ((ax, "wall time [s]"), (bx, "peak memory of the job [MB]")):
        a.set_xscale("log")
        a.set_yscale("log")
        a.set_xlabel("N")
        a.set_ylabel(t)
        a.legend(fontsize=6)
    ax.set_title("spectrum: C(w) on the standard grids (+ K lowest modes)", fontsize=7, loc="left")
    _finish(fig, outs)


def bootstrap_figure(rows, need, outs):
    """Relative 95 % half-width of w* against the seeds pooled, with the 5 % level."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(4.4, 3.4))
    keys = sorted({(r["mu"], r["p"]) for r in rows})
    for k, key in enumerate(keys):
        rr = [r for r in rows if (r["mu"], r["p"]) == key]
        lab = f"$\\mu={key[0]:g}$, $p={key[1]:.3g}$" + (f": {need[key]:.0f} seeds for 5 %" if key in need else "")
        ax.plot([r["seeds"] for r in rr], [r["half_width_rel"] for r in rr], "o-", color=f"C{k}", ms=4, label=lab)
    ax.axhline(0.05, color="k", lw=0.8, ls="--")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("seeds pooled")
    ax.set_ylabel("95 % half-width of $\\tilde\\omega^*$ / $\\tilde\\omega^*$")
    ax.legend(fontsize=5)
    _finish(fig, outs)


def lammps_figure(res, outs):
    """Microseconds per particle-step of fricjam and LAMMPS against N."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(4.4, 3.2))
    ns = sorted(int(n) for n in res)
    codes = list(res[str(ns[0])]["us_per_particle_step"]) if str(ns[0]) in res else list(res[ns[0]]["us_per_particle_step"])
    for k, c in enumerate(codes):
        ax.plot(ns, [res[str(n)]["us_per_particle_step"][c] for n in ns], "o-", color=f"C{k}", label=c)
    ax.set_xscale("log")
    ax.set_xlabel("N")
    ax.set_ylabel("us per particle-step (one core, median)")
    ax.legend(fontsize=6)
    _finish(fig, outs)


def write_table(rows, path):
    """One tidy CSV of every summary row (columns: the union of the rows' keys)."""
    import csv

    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})
