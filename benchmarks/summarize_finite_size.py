"""The finite-size study's tables (RESULTS.md section 12), generated from its files alone.

Reads results/finite_size/N*/dataset.nc (written by `snakemake -j2 --configfile
configs/finite_size.yaml`), and prints Markdown:

1. packings: steps and wall time per (N, p) with convergence (medians per mu);
2. per (mu, p): mean dz ± SE and slip w* with its 95 % bootstrap interval, or "< x" when
   unresolved (x = the resolution limit max(h, median lowest mode)), at every N;
3. z and n_m per N (the preparation decides n_m);
4. w* at h/2, h and 2h at every point (the smoothing's bias);
5. least squares w* = a dz + b over the resolved pooled points (all N, and N >= 1000), a
   description, with each unresolved point with dz <= 0.1 (an upper limit) beside that
   line's value and 95 % band at its dz; then the test: the censored per-packing fit
   (fricjam.linearity, what the datasets and fig5 report) over all N, N >= 1000 and each N.

    python benchmarks/summarize_finite_size.py [results]
"""
import sys

import numpy as np
from fricjam.finite_size import censored_fits, point_text, datasets, line_at, resolved_points, unresolved_near_line


def packing_table(dss):
    """Steps and wall time of the study's packings (the dataset's per-packing records)."""
    print("| N | p | packings | median steps (per mu) | median wall s | max wall s | converged |")
    print("|---|---|---|---|---|---|---|")
    for n, ds in dss.items():
        for j in np.argsort(-ds["p"].values):
            st, wt, cv = (ds[k].values[:, j, :] for k in ("steps", "wall_time_s", "converged"))
            have = np.isfinite(wt)
            steps = ", ".join(f"{np.nanmedian(st[i]) / 1e3:.0f} k" for i in range(st.shape[0]))
            print(f"| {n} | {float(ds['p'].values[j]):.3g} | {int(have.sum())} | {steps} | "
                  f"{np.nanmedian(wt):.1f} | {np.nanmax(wt):.0f} | {int(np.nansum(cv))}/{int(have.sum())} |")


def point_table(dss):
    ns = list(dss)
    mus = sorted({float(m) for ds in dss.values() for m in ds["mu"].values})
    ps = sorted({float(p) for ds in dss.values() for p in ds["p"].values}, reverse=True)
    print("| mu | p | " + " | ".join(f"N = {n} (h = {dss[n].attrs['omega_star_bandwidth']:.3g})" for n in ns) + " |")
    print("|---|---|" + "---|" * len(ns))
    for mu in mus:
        for p in ps:
            cells = []
            for n in ns:
                ds = dss[n]
                i = [k for k, m in enumerate(ds["mu"].values) if np.isclose(m, mu)]
                j = [k for k, q in enumerate(ds["p"].values) if np.isclose(q, p)]
                cells.append(point_text(ds, i[0], j[0]) if i and j else "-")
            print(f"| {mu:g} | {p:.3g} | " + " | ".join(cells) + " |")


def zn_table(dss):
    ns = list(dss)
    print("| mu | p | " + " | ".join(f"z, n_m at N = {n}" for n in ns) + " |")
    print("|---|---|" + "---|" * len(ns))
    ds0 = dss[ns[0]]
    for i, mu in enumerate(ds0["mu"].values):
        for p in sorted(ds0["p"].values, reverse=True):
            cells = []
            for n in ns:
                ds = dss[n]
                j = [k for k, q in enumerate(ds["p"].values) if np.isclose(q, p)]
                cells.append("-" if not j else f"{float(ds['z_mean'].values[i, j[0]]):.3f}, "
                             f"{float(ds['n_m_mean'].values[i, j[0]]):.3f}")
            print(f"| {mu:g} | {p:.3g} | " + " | ".join(cells) + " |")


def bandwidth_table(dss):
    """w* at h/2, h, 2h per point: the smoothing moves w* by up to 0.84 h (a step onset)."""
    print("| N | mu | p | h | w*(h/2) | w*(h) | w*(2h) | resolved |")
    print("|---|---|---|---|---|---|---|---|")
    for n, ds in dss.items():
        t = list(ds["treatment"].values).index("slip")
        h = float(ds.attrs["omega_star_bandwidth"])
        for i, mu in enumerate(ds["mu"].values):
            for j in np.argsort(-ds["p"].values):
                v = [float(ds[k].values[t, i, j]) for k in ("omega_star_h_half", "omega_star_raw", "omega_star_h_double")]
                print(f"| {n} | {mu:g} | {float(ds['p'].values[j]):.3g} | {h:.3g} | " + " | ".join(f"{x:.4f}" for x in v)
                      + f" | {'yes' if int(ds['omega_star_resolved'].values[t, i, j]) == 1 else 'no'} |")


def limits_against_line(x, y, limits, label):
    """Each upper limit (w* < limit at dz) beside the fitted line's value and 95 % band there:
    a limit below the band excludes the line at that dz."""
    for n, mu, p, dz, lim in limits:
        r = line_at(x, y, dz, lim)
        print(f"  - N = {n}, mu = {mu:g}, p = {p:.3g}, dz = {dz:.3f}: w* < {lim:.4f}; the line "
              f"({label}) there {r['line']:.4f} [{r['lo']:.4f}, {r['hi']:.4f}]: the limit is {r['where']} the band")


def fits(dss):
    from fricjam.dos import linear_fit

    pts = resolved_points(dss)
    for label, sel in (("all N", pts), ("N >= 1000", [q for q in pts if q[0] >= 1000])):
        f = linear_fit([q[1] for q in sel], [q[2] for q in sel])
        dz = [q[1] for q in sel]
        print(f"- fit over {label}: {f['n_points']} resolved points (dz {min(dz, default=np.nan):.3f}-"
              f"{max(dz, default=np.nan):.3f}): a = {f['slope']:.3f} [{f['slope_low']:.3f}, {f['slope_high']:.3f}], "
              f"b = {f['intercept']:.4f} [{f['intercept_low']:.4f}, {f['intercept_high']:.4f}], R^2 = {f['r2']:.2f}")
    print(f"- resolved points with dz <= 0.1: {sum(1 for q in pts if q[1] <= 0.1)}; "
          f"with dz <= 0.2: {sum(1 for q in pts if q[1] <= 0.2)}")
    limits = [q for q in unresolved_near_line(dss) if q[0] >= 1000]
    if limits:
        print("- unresolved points with dz <= 0.1 (N >= 1000) against the fit over all N:")
        limits_against_line([q[1] for q in pts], [q[2] for q in pts], limits, "all N")
    return limits


def print_censored_fits(dss):
    """The censored per-packing fit (fricjam.finite_size.censored_fits) over all N, N >= 1000
    and each N: one point per packing, upper limits kept."""
    for label, f in censored_fits(dss):
        iv = lambda k, d=3: f"{f[k]:.{d}f} [{f[k + '_low']:.{d}f}, {f[k + '_high']:.{d}f}]"  # noqa: E731
        print(f"- censored per-packing fit, {label}: {f['n_resolved']} resolved + {f['n_upper_limits']} "
              f"upper limits: a = {iv('slope')}, b = {iv('intercept', 4)}, p(b = 0) = "
              f"{f['intercept_zero_pvalue']:.2g}, sigma_int = {iv('intrinsic_scatter', 4)}, chi2/dof "
              f"(measurement errors) = {f['chi2_reduced']:.1f}, quadratic c = {iv('quadratic')}, "
              f"mu-slope = {iv('mu_slope', 4)}, p-slope = {iv('p_slope', 4)}, R^2 = {f['r2']:.2f}")


def main(results="results"):
    dss = datasets(results)
    if not dss:
        sys.exit(f"no {results}/finite_size/N*/dataset.nc: run snakemake -j2 --configfile configs/finite_size.yaml")
    packing_table(dss)
    print()
    point_table(dss)
    print()
    zn_table(dss)
    print()
    bandwidth_table(dss)
    print()
    fits(dss)
    print_censored_fits(dss)


if __name__ == "__main__":
    main(*sys.argv[1:])
