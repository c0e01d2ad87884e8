"""Collect classification and spectra of the whole grid into one dataset (SPEC 6-7).

Contract
--------
:func:`build_dataset` reads every classes file and every modes file of the study and returns
one xarray Dataset with

* dims (mu, p, seed): z, n_m, dz, converged, p_measured, steps, wall_time_s, n_nonrattlers;
  (mu, p, seed, eps_m): n_m_eps; (treatment, mu, p, seed): n_zero, n_negative,
  n_free_rotations;
* (mu, p): z_mean, n_m_mean, dz_mean, dz_std, n_converged (converged packings only);
* (treatment, mu, p, w): dos, the pooled histogram of w = omega / p^(1/6) over converged
  seeds, unit area; NaN where the study did not compute that treatment;
* every spectrum enters as its integrated DOS C(w) (``count_below`` on the modes files'
  common ``w_grid``), whether the modes file was made by dense eigenvalues or by spectrum
  slicing, so both methods give the same dataset;
* (treatment, mu, p): omega_star with omega_star_low / omega_star_high (95 % bootstrap over
  seeds) and omega_star_h_half / omega_star_h_double (smoothing sensitivity);
* (treatment, mu, p): omega_star_resolution = max(bandwidth, median lowest mode) and
  omega_star_resolved; an unresolved w* is an upper limit (the plateau reaches the lowest
  resolvable frequency): omega_star (and its interval) is NaN there, the estimator's value is
  kept as omega_star_raw, and the point is left out of the fit;
* scalars fit_slope, fit_intercept, fit_r2 (+ _low/_high), fit_n_points: w* = a dz + b over
  the resolved slip points.

Unconverged packings are kept with converged = 0 and left out of every mean, DOS and fit;
their number is the attribute ``n_unconverged``.
"""
from __future__ import annotations

import json

import numpy as np
import xarray as xr

from fricjam import __version__
from fricjam.classify import EPS_M_LIST, eps_label
from fricjam.dos import count_grid, histogram_from_counts, linear_fit, omega_star_with_errors
from fricjam.dynmat import TREATMENTS
from fricjam.ncio import open_checked, var


def _index(values, x, what):
    for k, v in enumerate(values):
        if np.isclose(v, x, rtol=1e-9, atol=0):
            return k
    raise ValueError(f"{what} = {x!r} is not in the grid {list(values)}")


def resolution(lowest_w, bandwidth: float) -> float:
    """Smallest w* the data can resolve: the smoothing width, or the lowest mode frequency
    (median over seeds) when that is larger (a small box has no modes below ~ 1/L)."""
    lowest = [w for w in lowest_w if np.isfinite(w)]
    return float(max(bandwidth, np.median(lowest))) if lowest else float("nan")


def build_dataset(classes_files, modes_files, mus, ps, n_seeds, edges, bandwidth,
                  n_boot=200, config=None) -> xr.Dataset:
    """The study dataset from lists of classes and modes file paths (see module docstring)."""
    mus, ps = [float(m) for m in mus], [float(p) for p in ps]
    shape = (len(mus), len(ps), n_seeds)
    per = {k: np.full(shape, np.nan) for k in ("z", "n_m", "dz", "converged", "p_measured",
                                               "steps", "wall_time_s", "n_nonrattlers")}
    n_m_eps = np.full(shape + (len(EPS_M_LIST),), np.nan)
    for path in classes_files:
        ds = open_checked(path, "classes")
        a = ds.attrs
        k = (_index(mus, a["mu"], f"{path}: mu"), _index(ps, a["p_target"], f"{path}: p"), int(a["seed"]))
        for name in ("z", "n_m", "dz", "p_measured", "steps", "wall_time_s", "n_nonrattlers"):
            per[name][k] = a[name]
        per["converged"][k] = a["packing_converged"]
        n_m_eps[k] = [a[f"n_m_eps_{eps_label(e)}"] for e in EPS_M_LIST]
    ok = per["converged"] == 1
    tshape = (len(TREATMENTS),) + shape
    n_zero, n_neg, n_free = (np.full(tshape, np.nan) for _ in range(3))
    w_grid = count_grid(edges, bandwidth)
    counts, lowest, methods = {}, {}, set()
    for path in modes_files:
        ds = open_checked(path, "modes", ("w_grid", "count_below", "lowest_omega2"))
        a = ds.attrs
        g = ds["w_grid"].values
        if g.shape != w_grid.shape or not np.allclose(g, w_grid, rtol=1e-9, atol=1e-12):
            raise ValueError(f"{path}: its w_grid is not the study's (dos bins and bandwidth "
                             f"{bandwidth} of the config); rerun its dos step")
        t = TREATMENTS.index(a["treatment"])
        k = (_index(mus, a["mu"], f"{path}: mu"), _index(ps, a["p_target"], f"{path}: p"), int(a["seed"]))
        n_zero[(t,) + k], n_neg[(t,) + k] = a["n_zero"], a["n_negative"]
        n_free[(t,) + k] = a.get("n_free_rotations", np.nan)
        methods.add(str(a.get("method", "dense")))
        if int(a.get("packing_converged", 0)):
            counts.setdefault((t, k[0], k[1]), []).append(ds["count_below"].values)
            low = ds["lowest_omega2"].values
            lowest.setdefault((t, k[0], k[1]), []).append(
                np.sqrt(low[0]) / a["p_target"] ** (1 / 6) if low.size else np.nan)
    centres = 0.5 * (edges[1:] + edges[:-1])
    dos = np.full((len(TREATMENTS), len(mus), len(ps), centres.size), np.nan)
    ws = {n: np.full((len(TREATMENTS), len(mus), len(ps)), np.nan) for n in
          ("omega_star", "omega_star_low", "omega_star_high", "omega_star_h_half",
           "omega_star_h_double", "n_seeds_dos", "omega_star_resolution")}
    for (t, i, j), c in counts.items():
        c = np.array(c)
        dos[t, i, j] = histogram_from_counts(w_grid, c.sum(axis=0), edges)
        r = omega_star_with_errors(c, w_grid, bandwidth, n_boot=n_boot)
        r["n_seeds_dos"] = r["n_seeds"]
        r["omega_star_resolution"] = resolution(lowest[(t, i, j)], bandwidth)
        for n in ws:
            ws[n][t, i, j] = r[n]
    resolved = ws["omega_star"] > ws["omega_star_resolution"]
    raw = ws["omega_star"].copy()
    for n in ("omega_star", "omega_star_low", "omega_star_high"):
        ws[n] = np.where(resolved, ws[n], np.nan)
    masked = {k: np.where(ok, per[k], np.nan) for k in ("z", "n_m", "dz")}
    with np.errstate(invalid="ignore"):
        mean = {k: np.nanmean(masked[k], axis=2) if ok.any() else np.full(shape[:2], np.nan)
                for k in ("z", "n_m", "dz")}
        dz_std = np.nanstd(masked["dz"], axis=2) if ok.any() else np.full(shape[:2], np.nan)
    slip = TREATMENTS.index("slip")
    fit = linear_fit(mean["dz"].ravel(), np.where(resolved[slip], ws["omega_star"][slip], np.nan).ravel())
    pdims, tdims = ("mu", "p", "seed"), ("treatment", "mu", "p")
    data = {
        "z": var(pdims, per["z"], "1", "contact number z = 2 N_c / N' (rattlers removed)"),
        "n_m": var(pdims, per["n_m"], "1", "fully mobilized contacts per non-rattler"),
        "dz": var(pdims, per["dz"], "1", "distance to generalized isostaticity z - 3 - n_m"),
        "n_m_eps": var(pdims + ("eps_m",), n_m_eps, "1", "n_m for mobilization threshold eps_m"),
        "converged": var(pdims, per["converged"], "1", "packing converged (1) or not (0)"),
        "p_measured": var(pdims, per["p_measured"], "1", "measured virial pressure"),
        "steps": var(pdims, per["steps"], "1", "MD steps of the preparation"),
        "wall_time_s": var(pdims, per["wall_time_s"], "s", "wall time of the preparation"),
        "n_nonrattlers": var(pdims, per["n_nonrattlers"], "1", "number of non-rattlers N'"),
        "n_zero": var(("treatment",) + pdims, n_zero, "1", "number of zero modes of D"),
        "n_negative": var(("treatment",) + pdims, n_neg, "1", "number of negative modes of D"),
        "n_free_rotations": var(("treatment",) + pdims, n_free, "1",
                                "non-rattlers free to spin (no contact with k_t > 0): zero modes "
                                "beyond the 2 translations"),
        "z_mean": var(("mu", "p"), mean["z"], "1", "mean z over converged seeds"),
        "n_m_mean": var(("mu", "p"), mean["n_m"], "1", "mean n_m over converged seeds"),
        "dz_mean": var(("mu", "p"), mean["dz"], "1", "mean z - 3 - n_m over converged seeds"),
        "dz_std": var(("mu", "p"), dz_std, "1", "standard deviation of dz over converged seeds"),
        "n_converged": var(("mu", "p"), ok.sum(axis=2), "1", "converged seeds"),
        "dos": var(tdims + ("w",), dos, "1", "density of states in w, unit area, pooled over seeds"),
        "w_edges": var(("w_edge",), edges, "1", "bin edges of the DOS in w = omega / p^(1/6)"),
        "omega_star": var(tdims, ws["omega_star"], "1",
                          "crossover w* where D_s(w) / D_s(1) first reaches 0.2; NaN where not "
                          "resolved (then omega_star_resolution is an upper limit)"),
        "omega_star_raw": var(tdims, raw, "1",
                              "the estimator's w* before the resolution test (unresolved values "
                              "are not measurements)"),
        "omega_star_low": var(tdims, ws["omega_star_low"], "1", "w* 2.5 % bootstrap bound (seeds)"),
        "omega_star_high": var(tdims, ws["omega_star_high"], "1", "w* 97.5 % bootstrap bound (seeds)"),
        "omega_star_h_half": var(tdims, ws["omega_star_h_half"], "1", "w* with half the bandwidth"),
        "omega_star_h_double": var(tdims, ws["omega_star_h_double"], "1", "w* with twice the bandwidth"),
        "n_seeds_dos": var(tdims, ws["n_seeds_dos"], "1", "converged seeds pooled in the DOS"),
        "omega_star_resolution": var(tdims, ws["omega_star_resolution"], "1",
                                     "smallest resolvable w*: max(bandwidth, median lowest mode)"),
        "omega_star_resolved": var(tdims, np.where(np.isfinite(raw), resolved, -1).astype(np.int8), "1",
                                   "w* above its resolution (1); else an upper limit (0), left out "
                                   "of the fit; -1 where no spectrum was computed"),
        "w_grid": var(("w_grid",), w_grid, "1", "count grid of the integrated DOS (modes files)"),
    }
    for k, v in fit.items():
        data["fit_" + k] = var((), v, "1", f"linear fit w* = a dz + b over resolved slip points: {k}")
    coords = dict(mu=("mu", mus, dict(units="1", long_name="friction coefficient")),
                  p=("p", ps, dict(units="1", long_name="target pressure")),
                  seed=("seed", np.arange(n_seeds), dict(units="1", long_name="seed")),
                  eps_m=("eps_m", list(EPS_M_LIST), dict(units="1", long_name="mobilization threshold")),
                  treatment=("treatment", list(TREATMENTS), dict(long_name="k_t treatment of D")),
                  w=("w", centres, dict(units="1", long_name="rescaled frequency omega / p^(1/6)")))
    attrs = dict(title="fricjam study dataset", fricjam_version=__version__,
                 n_unconverged=int(np.sum(per["converged"] == 0)),
                 omega_star_bandwidth=bandwidth,
                 omega_star_method="Gaussian-smoothed integrated DOS (KDE reflected at 0) from "
                                   "the counts C(w) on w_grid, first w with D_s(w)/D_s(1) >= 0.2; "
                                   "95 % bootstrap over seeds",
                 spectrum_methods=",".join(sorted(methods)),
                 config=json.dumps(config or {}, sort_keys=True))
    return xr.Dataset(data, coords=coords, attrs=attrs)
