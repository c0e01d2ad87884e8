"""Collect classification and spectra of the whole grid into one dataset (model §4, 6-7).

Contract
--------
:func:`build_dataset` reads every classes file and every modes file of the study and returns
one xarray Dataset, in five steps that are functions of their own: :func:`read_classes`,
:func:`read_modes` (read), :func:`pool` (the pooled DOS and w* per (mu, p)),
:func:`per_packing` (one w* per packing), :func:`fit_law` (the test of w* = a dz + b) and
:func:`assemble`. Variables:

* (mu, p, seed): z, n_m, dz, converged, p_measured, steps, wall_time_s, n_nonrattlers,
  n_dropped (contacts with f_n < eps_f <f_n>, no contacts), dz_error (the classification's
  uncertainty of dz: sqrt((1/(2N'))^2 + (half the spread of n_m over eps_m 1e-4 ... 1e-8))^2));
  (mu, p, seed, eps_m): n_m_eps; (mu, p, seed, rattler_rule, eps_f): z_eps_f, n_m_eps_f,
  dz_eps_f (the scan of the contact rule); (treatment, mu, p, seed): n_zero, n_negative,
  n_free_rotations;
* (mu, p): z_mean, n_m_mean, dz_mean, dz_std, n_converged (converged packings only);
  n_m_bimodal_dbic / n_m_bimodal_pvalue, the two-mode test of n_m over the converged seeds
  (:func:`fricjam.stats.bimodality`, NaN below 6 seeds); (mu, p, seed): n_m_population,
  0 or 1 for the seeds below or above the largest gap of n_m at a point where two modes are
  favoured (dBIC > 0) and significant (p-value < BIMODAL_PVALUE), NaN elsewhere
  (:func:`bimodal`; the law's test across the two populations is
  :func:`fricjam.studies.linearity.across_populations`);
* (treatment, mu, p, w): dos, the pooled histogram of w = omega / p^(1/6) over converged
  seeds, unit area; NaN where the study did not compute that treatment; every spectrum enters
  as its integrated DOS C(w) (``count_below`` on the modes files' common ``w_grid``), whether
  made by dense eigenvalues or by slicing;
* (treatment, mu, p): omega_star (pooled over seeds) with omega_star_low / omega_star_high
  (95 % bootstrap over seeds), omega_star_h_half / omega_star_h_double,
  omega_star_resolution = max(bandwidth, median lowest mode) and omega_star_resolved; an
  unresolved w* is an upper limit: NaN in omega_star, the estimate kept as omega_star_raw;
* (mu, p, seed), slip: omega_star_packing (one packing's w*; NaN where unresolved),
  omega_star_packing_raw, omega_star_packing_resolution (max(bandwidth, its lowest mode)),
  omega_star_packing_resolved, omega_star_packing_error (counting noise,
  :func:`fricjam.spectrum.dos.omega_star_counting_error`);
* scalars ``fit_*``: the censored per-packing fit of :func:`fricjam.studies.linearity.linearity_report`
  (upper limits kept, errors in dz and w*, intrinsic scatter; a, b, chi2_reduced, quadratic,
  mu and p residual slopes, the b = 0 test, R^2 as a description); ``pooled_fit_*``: least
  squares over the resolved pooled points (a description, as before the per-packing fit).

Unconverged packings are kept with converged = 0 and left out of every mean, DOS, w* and fit;
their number is the attribute ``n_unconverged``. Everything is dimensionless.
"""
from __future__ import annotations

import json
import warnings
from dataclasses import dataclass

import numpy as np
import xarray as xr

from fricjam import __version__
from fricjam.spectrum.classify import EPS_F_LIST, EPS_M_LIST, RATTLER_RULES, eps_label
from fricjam.spectrum.dos import (count_grid, histogram_from_counts, linear_fit, lowest_w, omega_star_with_errors,
                         packing_w_star)
from fricjam.spectrum.dynmat import TREATMENTS
from fricjam.law import get as get_law, law_attrs, of_attrs
from fricjam.studies.linearity import linearity_report
from fricjam.store.ncio import var
from fricjam.store.records import read_classes as read_classes_file, read_modes as read_modes_file
from fricjam.stats import bimodality, largest_gap

PER_PACKING = ("z", "n_m", "dz", "p_measured", "steps", "wall_time_s", "n_nonrattlers", "n_dropped")
SCAN = ("z_eps_f", "n_m_eps_f", "dz_eps_f")
POOLED = ("omega_star", "omega_star_low", "omega_star_high", "omega_star_h_half",
          "omega_star_h_double", "n_seeds_dos", "omega_star_resolution")


@dataclass(frozen=True)
class Grid:
    """The study's (mu, p, seed) grid; :meth:`index` places a file's attributes on it."""

    mus: tuple
    ps: tuple
    n_seeds: int

    @property
    def shape(self):
        return (len(self.mus), len(self.ps), self.n_seeds)

    def index(self, attrs, path):
        def find(values, x, what):
            for k, v in enumerate(values):
                if np.isclose(v, x, rtol=1e-9, atol=0):
                    return k
            raise ValueError(f"{path}: {what} = {x!r} is not in the grid {list(values)}")

        s = int(attrs["seed"])
        if not 0 <= s < self.n_seeds:
            raise ValueError(f"{path}: seed = {s} is not in the grid 0 .. {self.n_seeds - 1}")
        return find(self.mus, attrs["mu"], "mu"), find(self.ps, attrs["p_target"], "p"), s


def resolution(lowest, bandwidth: float) -> float:
    """Smallest w* the data can resolve: the smoothing width, or the lowest mode frequency
    (median over seeds) when that is larger (a small box has no modes below ~ 1/L)."""
    lowest = [w for w in lowest if np.isfinite(w)]
    return float(max(bandwidth, np.median(lowest))) if lowest else float("nan")


def dz_error(n_m_eps, n_nonrattlers):
    """The classification's uncertainty of dz (module docstring): (..., eps_m) -> (...)."""
    k4, k8 = EPS_M_LIST.index(1e-4), EPS_M_LIST.index(1e-8)
    spread = 0.5 * np.abs(n_m_eps[..., k4] - n_m_eps[..., k8])
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.sqrt((0.5 / n_nonrattlers) ** 2 + spread**2)


# ------------------------------------------------------------------------------ read
def read_classes(paths, grid: Grid) -> dict:
    """Per-packing arrays over grid.shape (and eps_m, or rattler_rule x eps_f, for the scans)."""
    per = {k: np.full(grid.shape, np.nan) for k in PER_PACKING + ("converged",)}
    per["n_m_eps"] = np.full(grid.shape + (len(EPS_M_LIST),), np.nan)
    for k in SCAN:
        per[k] = np.full(grid.shape + (len(RATTLER_RULES), len(EPS_F_LIST)), np.nan)
    settings = set()
    for path in paths:
        cl = read_classes_file(path, scan=True)
        a = cl.attrs
        k = grid.index(a, path)
        for name in PER_PACKING:
            per[name][k] = a[name]
        per["converged"][k] = a["packing_converged"]
        per["n_m_eps"][k] = [a[f"n_m_eps_{eps_label(e)}"] for e in EPS_M_LIST]
        if not np.allclose(cl.eps_f_scan, EPS_F_LIST, rtol=1e-12, atol=0):
            raise ValueError(f"{path}: its eps_f scan is not fricjam.spectrum.classify.EPS_F_LIST; rerun classify")
        for name in SCAN:
            per[name][k] = cl.scan[name.removesuffix("_eps_f")]
        settings.add((float(a["eps_f"]), str(a["rattler_rule"])))
    if len(settings) > 1:
        raise ValueError(f"classes files with different contact rules (eps_f, rattler_rule): {sorted(settings)}")
    per["contact_rule"] = settings.pop() if settings else (float("nan"), "")
    return per


def read_modes(paths, grid: Grid, w_grid, bandwidth: float) -> dict:
    """Counts of converged packings {(t, i, j): {seed: C(w)}}, lowest w {(t, i, j, s): w},
    and the mode counts over (treatment,) + grid.shape."""
    tshape = (len(TREATMENTS),) + grid.shape
    out = dict(n_zero=np.full(tshape, np.nan), n_negative=np.full(tshape, np.nan),
               n_free_rotations=np.full(tshape, np.nan), counts={}, lowest={}, methods=set(),
               law=None)
    for path in paths:
        mo = read_modes_file(path)
        a = mo.attrs
        g = mo.w_grid
        if g.shape != w_grid.shape or not np.allclose(g, w_grid, rtol=1e-9, atol=1e-12):
            raise ValueError(f"{path}: its w_grid is not the study's (dos bins and bandwidth "
                             f"{bandwidth} of the config); rerun its dos step")
        t = TREATMENTS.index(a["treatment"])
        k = grid.index(a, path)
        law = of_attrs(a)
        if out["law"] not in (None, law):
            raise ValueError(f"{path}: contact law {law}, but the study's other spectra are "
                             f"{out['law']}'s; one dataset holds one law")
        out["law"] = law
        out["n_zero"][(t,) + k], out["n_negative"][(t,) + k] = a["n_zero"], a["n_negative"]
        out["n_free_rotations"][(t,) + k] = a.get("n_free_rotations", np.nan)
        out["methods"].add(str(a.get("method", "dense")))
        if int(a.get("packing_converged", 0)):
            out["counts"].setdefault((t, k[0], k[1]), {})[k[2]] = mo.count_below
            out["lowest"][(t,) + k] = lowest_w(mo.lowest_omega2, float(a["p_target"]), of_attrs(a))
    return out


# ------------------------------------------------------------------------------ estimate
def pool(modes: dict, grid: Grid, w_grid, edges, bandwidth: float, n_boot: int) -> dict:
    """The pooled DOS (treatment, mu, p, w) and w* with its errors per (treatment, mu, p)."""
    tshape = (len(TREATMENTS), len(grid.mus), len(grid.ps))
    dos = np.full(tshape + (edges.size - 1,), np.nan)
    ws = {n: np.full(tshape, np.nan) for n in POOLED}
    for (t, i, j), by_seed in modes["counts"].items():
        c = np.array([by_seed[s] for s in sorted(by_seed)])
        dos[t, i, j] = histogram_from_counts(w_grid, c.sum(axis=0), edges)
        r = omega_star_with_errors(c, w_grid, bandwidth, n_boot=n_boot)
        r["n_seeds_dos"] = r["n_seeds"]
        r["omega_star_resolution"] = resolution(
            [modes["lowest"][(t, i, j, s)] for s in sorted(by_seed)], bandwidth)
        for n in ws:
            ws[n][t, i, j] = r[n]
    raw = ws["omega_star"].copy()
    resolved = raw > ws["omega_star_resolution"]
    for n in ("omega_star", "omega_star_low", "omega_star_high"):
        ws[n] = np.where(resolved, ws[n], np.nan)
    ws.update(dos=dos, omega_star_raw=raw, omega_star_resolved=np.where(np.isfinite(raw), resolved, -1))
    return ws


def per_packing(modes: dict, grid: Grid, w_grid, bandwidth: float, treatment: str = "slip") -> dict:
    """One w* per converged packing (its own spectrum), its resolution, flag and counting error."""
    t = TREATMENTS.index(treatment)
    out = {k: np.full(grid.shape, np.nan) for k in ("raw", "resolution", "error")}
    out["resolved"] = np.full(grid.shape, -1, np.int8)
    for (tt, i, j), by_seed in modes["counts"].items():
        if tt != t:
            continue
        for s, c in by_seed.items():
            w, res, err, flag = packing_w_star(w_grid, c, modes["lowest"][(t, i, j, s)], bandwidth, seed=s)
            out["raw"][i, j, s], out["resolution"][i, j, s] = w, res
            out["error"][i, j, s], out["resolved"][i, j, s] = err, flag
    out["omega_star"] = np.where(out["resolved"] == 1, out["raw"], np.nan)
    return out


# ------------------------------------------------------------------------------ fit
def fit_law(per: dict, packing: dict, grid: Grid, n_boot: int) -> dict:
    """The censored per-packing fit of w* = a dz + b (fricjam.studies.linearity) over converged packings."""
    ok = (per["converged"] == 1) & (packing["resolved"] >= 0)
    mu = np.broadcast_to(np.asarray(grid.mus)[:, None, None], grid.shape)
    p = np.broadcast_to(np.asarray(grid.ps)[None, :, None], grid.shape)
    sel = lambda a: np.asarray(a)[ok]  # noqa: E731
    top = np.nanmax(per["dz"][ok]) if ok.any() else 1.0
    return linearity_report(sel(per["dz"]), sel(packing["raw"]), sel(packing["resolved"]),
                            sel(packing["resolution"]), sel(per["dz_error"]), sel(packing["error"]),
                            sel(mu), sel(p), n_boot=n_boot, band_at=np.linspace(0.0, 1.05 * top, 41))


def packing_points(datasets) -> dict:
    """The fit's per-packing arrays (converged packings with a slip spectrum) of one or more
    study datasets, concatenated, with N of each point (the datasets' config N)."""
    keys = dict(dz="dz", w="omega_star_packing_raw", resolved="omega_star_packing_resolved",
                limit="omega_star_packing_resolution", sigma_dz="dz_error",
                sigma_w="omega_star_packing_error")
    out = {k: [] for k in list(keys) + ["mu", "p", "N"]}
    for ds in datasets:
        ok = (ds["converged"].values == 1) & (ds["omega_star_packing_resolved"].values >= 0)
        mu, p, _ = np.meshgrid(ds["mu"].values, ds["p"].values, ds["seed"].values, indexing="ij")
        for k, name in keys.items():
            out[k].append(ds[name].values[ok])
        out["mu"].append(mu[ok])
        out["p"].append(p[ok])
        out["N"].append(np.full(int(ok.sum()), int(json.loads(ds.attrs["config"]).get("N", 0))))
    return {k: np.concatenate(v) if v else np.zeros(0) for k, v in out.items()}


def fit_points(pts: dict, n_boot: int = 200, band_at=None) -> dict:
    """:func:`fricjam.studies.linearity.linearity_report` of :func:`packing_points`' arrays."""
    return linearity_report(pts["dz"], pts["w"], pts["resolved"], pts["limit"], pts["sigma_dz"],
                            pts["sigma_w"], pts["mu"], pts["p"], n_boot=n_boot, band_at=band_at)


BIMODAL_PVALUE = 0.05  # two populations of n_m: dBIC > 0 and the likelihood ratio's p below this


def bimodal(per: dict, n_boot: int = 200) -> dict:
    """Per (mu, p): dBIC and p-value of two modes in n_m over the converged seeds (the
    preparation study's test, floor 1 / N'), and each converged seed's population (0 below
    the largest gap of n_m, 1 above) where dBIC > 0 and p < BIMODAL_PVALUE; NaN elsewhere."""
    ok = per["converged"] == 1
    dbic = np.full(ok.shape[:2], np.nan)
    pval = dbic.copy()
    pop = np.full(ok.shape, np.nan)
    for i, j in np.ndindex(dbic.shape):
        k = np.flatnonzero(ok[i, j])
        x = per["n_m"][i, j, k]
        if k.size < 6:
            continue
        dbic[i, j], pval[i, j] = bimodality(x, 1.0 / max(np.max(per["n_nonrattlers"][i, j, k]), 1),
                                            n_boot=n_boot)
        if dbic[i, j] > 0 and pval[i, j] < BIMODAL_PVALUE:
            order = np.argsort(x, kind="stable")
            label = np.zeros(x.size)
            label[order[largest_gap(x[order]):]] = 1.0
            pop[i, j, k] = label
    return dict(dbic=dbic, pvalue=pval, population=pop)


def means(per: dict) -> dict:
    """Means (and dz's sample standard deviation, ddof = 1, as every SE of the pages) over
    converged seeds, NaN where none converged (and dz_std NaN where one did)."""
    ok = per["converged"] == 1
    masked = {k: np.where(ok, per[k], np.nan) for k in ("z", "n_m", "dz")}
    shape = ok.shape[:2]
    with np.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a point with 0 or 1 converged seeds
        out = {k: np.nanmean(masked[k], axis=2) if ok.any() else np.full(shape, np.nan)
               for k in ("z", "n_m", "dz")}
        out["dz_std"] = np.nanstd(masked["dz"], axis=2, ddof=1) if ok.any() else np.full(shape, np.nan)
    out["n_converged"] = ok.sum(axis=2)
    return out


# ------------------------------------------------------------------------------ assemble
def _per_packing_vars(per, modes):
    pdims, tdims = ("mu", "p", "seed"), ("treatment", "mu", "p", "seed")
    sdims = pdims + ("rattler_rule", "eps_f")
    return {
        "z": var(pdims, per["z"], "1", "contact number z = 2 N_c / N' (rattlers removed)"),
        "n_m": var(pdims, per["n_m"], "1", "fully mobilized contacts per non-rattler"),
        "dz": var(pdims, per["dz"], "1", "distance to generalized isostaticity z - 3 - n_m"),
        "dz_error": var(pdims, per["dz_error"], "1",
                        "uncertainty of dz from the classification: sqrt((1/(2N'))^2 + (half "
                        "the spread of n_m over eps_m 1e-4 .. 1e-8)^2)"),
        "n_m_eps": var(pdims + ("eps_m",), per["n_m_eps"], "1", "n_m for mobilization threshold eps_m"),
        "z_eps_f": var(sdims, per["z_eps_f"], "1", "z for force threshold eps_f and rattler rule"),
        "n_m_eps_f": var(sdims, per["n_m_eps_f"], "1", "n_m for force threshold eps_f and rattler rule"),
        "dz_eps_f": var(sdims, per["dz_eps_f"], "1", "dz for force threshold eps_f and rattler rule"),
        "n_dropped": var(pdims, per["n_dropped"], "1", "contacts with f_n < eps_f <f_n> (no contacts)"),
        "converged": var(pdims, per["converged"], "1", "packing converged (1) or not (0)"),
        "p_measured": var(pdims, per["p_measured"], "1", "measured virial pressure"),
        "steps": var(pdims, per["steps"], "1", "MD steps of the preparation"),
        "wall_time_s": var(pdims, per["wall_time_s"], "s", "wall time of the preparation"),
        "n_nonrattlers": var(pdims, per["n_nonrattlers"], "1", "number of non-rattlers N'"),
        "n_zero": var(tdims, modes["n_zero"], "1", "number of zero modes of D"),
        "n_negative": var(tdims, modes["n_negative"], "1", "number of negative modes of D"),
        "n_free_rotations": var(tdims, modes["n_free_rotations"], "1",
                                "non-rattlers free to spin (no contact with k_t > 0): zero modes "
                                "beyond the 2 translations"),
    }


def _pooled_vars(pooled, mean, edges, w_grid, label):
    tdims = ("treatment", "mu", "p")
    return {
        "z_mean": var(("mu", "p"), mean["z"], "1", "mean z over converged seeds"),
        "n_m_mean": var(("mu", "p"), mean["n_m"], "1", "mean n_m over converged seeds"),
        "dz_mean": var(("mu", "p"), mean["dz"], "1", "mean z - 3 - n_m over converged seeds"),
        "dz_std": var(("mu", "p"), mean["dz_std"], "1", "sample standard deviation of dz over converged seeds (ddof = 1)"),
        "n_converged": var(("mu", "p"), mean["n_converged"], "1", "converged seeds"),
        "dos": var(tdims + ("w",), pooled["dos"], "1", "density of states in w, unit area, pooled over seeds"),
        "w_edges": var(("w_edge",), edges, "1", f"bin edges of the DOS in w = {label}"),
        "omega_star": var(tdims, pooled["omega_star"], "1",
                          "crossover w* where D_s(w) / D_s(1) first reaches 0.2; NaN where not "
                          "resolved (then omega_star_resolution is an upper limit)"),
        "omega_star_raw": var(tdims, pooled["omega_star_raw"], "1",
                              "the estimator's w* before the resolution test (unresolved values "
                              "are not measurements)"),
        "omega_star_low": var(tdims, pooled["omega_star_low"], "1", "w* 2.5 % bootstrap bound (seeds)"),
        "omega_star_high": var(tdims, pooled["omega_star_high"], "1", "w* 97.5 % bootstrap bound (seeds)"),
        "omega_star_h_half": var(tdims, pooled["omega_star_h_half"], "1", "w* with half the bandwidth"),
        "omega_star_h_double": var(tdims, pooled["omega_star_h_double"], "1", "w* with twice the bandwidth"),
        "n_seeds_dos": var(tdims, pooled["n_seeds_dos"], "1", "converged seeds pooled in the DOS"),
        "omega_star_resolution": var(tdims, pooled["omega_star_resolution"], "1",
                                     "smallest resolvable w*: max(bandwidth, median lowest mode)"),
        "omega_star_resolved": var(tdims, pooled["omega_star_resolved"].astype(np.int8), "1",
                                   "w* above its resolution (1); else an upper limit (0); -1 "
                                   "where no spectrum was computed"),
        "w_grid": var(("w_grid",), w_grid, "1", "count grid of the integrated DOS (modes files)"),
    }


def _packing_w_vars(packing):
    pdims = ("mu", "p", "seed")
    return {
        "omega_star_packing": var(pdims, packing["omega_star"], "1",
                                  "w* of one packing's slip spectrum; NaN where unresolved (then "
                                  "omega_star_packing_resolution is an upper limit)"),
        "omega_star_packing_raw": var(pdims, packing["raw"], "1", "one packing's w* before the resolution test"),
        "omega_star_packing_resolution": var(pdims, packing["resolution"], "1",
                                             "smallest resolvable w* of the packing: max(bandwidth, its lowest mode)"),
        "omega_star_packing_resolved": var(pdims, packing["resolved"], "1",
                                           "1 resolved, 0 upper limit, -1 no converged slip spectrum"),
        "omega_star_packing_error": var(pdims, packing["error"], "1",
                                        "counting noise of the packing's w* (Poisson resampling of its modes)"),
    }


FIT_NAMES = {
    "slope": "a of w* = a dz + b (censored per-packing fit)",
    "intercept": "b of w* = a dz + b (censored per-packing fit)",
    "intrinsic_scatter": "intrinsic scatter of w* about the line, beyond the measurement errors",
    "quadratic": "c of w* = a dz + b + c dz^2: an interval excluding 0 rejects linearity",
    "mu_slope": "residual slope of w* against log10 mu: an interval excluding 0 rejects the collapse",
    "p_slope": "residual slope of w* against log10 p: an interval excluding 0 rejects the collapse",
}


def _fit_vars(fit, pooled_fit):
    fit = dict(fit)
    out = {"fit_band_low": var("fit_dz", fit.pop("band_low"), "1",
                               "2.5 % bootstrap bound of the fitted line a dz + b at fit_dz"),
           "fit_band_high": var("fit_dz", fit.pop("band_high"), "1",
                                "97.5 % bootstrap bound of the fitted line a dz + b at fit_dz")}
    fit.pop("band_dz")  # the coordinate fit_dz
    for k, v in fit.items():
        base = k.rsplit("_", 1)[0] if k.endswith(("_low", "_high")) else k
        what = FIT_NAMES.get(base, dict(
            chi2_reduced="chi^2 / dof of the resolved packings about the line with the "
                         "measurement errors alone (no intrinsic scatter)",
            intercept_zero_pvalue="likelihood-ratio p-value of b = 0 in the linear model",
            r2="R^2 of the linear model over the resolved packings (a description, not a test)",
            n_packings="packings in the fit (resolved and upper limits)",
            n_upper_limits="unresolved packings kept as upper limits (censored)",
            n_resolved="resolved packings").get(base, base))
        if k.endswith("_low"):
            what = "2.5 % bootstrap bound (packings) of: " + what
        elif k.endswith("_high"):
            what = "97.5 % bootstrap bound (packings) of: " + what
        out["fit_" + k] = var((), v, "1", what)
    for k, v in pooled_fit.items():
        out["pooled_fit_" + k] = var((), v, "1", f"least squares w* = a dz + b over resolved pooled "
                                                  f"(mu, p) points, a description: {k}")
    return out


def _bimodal_vars(bi):
    return {"n_m_bimodal_dbic": var(("mu", "p"), bi["dbic"], "1",
                                    "BIC(one Gaussian) - BIC(two, common width) of n_m over converged "
                                    "seeds; > 0 favours two modes (NaN below 6 seeds)"),
            "n_m_bimodal_pvalue": var(("mu", "p"), bi["pvalue"], "1",
                                      "parametric-bootstrap p-value of the two-mode likelihood ratio"),
            "n_m_population": var(("mu", "p", "seed"), bi["population"], "1",
                                  "where two modes are favoured (dBIC > 0, p < 0.05): 0 below the "
                                  "largest gap of n_m, 1 above; NaN elsewhere")}


def assemble(grid, per, modes, pooled, packing, fit, edges, w_grid, bandwidth, config,
             bi) -> xr.Dataset:
    """The dataset of the module docstring from the read, pooled, estimated and fitted parts."""
    mean = means(per)
    slip = TREATMENTS.index("slip")
    pooled_fit = linear_fit(mean["dz"].ravel(), pooled["omega_star"][slip].ravel())
    law = get_law(modes.get("law"))
    label = law.FREQUENCY_LABEL
    data = {**_per_packing_vars(per, modes), **_pooled_vars(pooled, mean, edges, w_grid, label),
            **_packing_w_vars(packing), **_fit_vars(fit, pooled_fit),
            **_bimodal_vars(bi)}
    centres = 0.5 * (edges[1:] + edges[:-1])
    coords = dict(mu=("mu", list(grid.mus), dict(units="1", long_name="friction coefficient")),
                  p=("p", list(grid.ps), dict(units="1", long_name="target pressure")),
                  seed=("seed", np.arange(grid.n_seeds), dict(units="1", long_name="seed")),
                  eps_m=("eps_m", list(EPS_M_LIST), dict(units="1", long_name="mobilization threshold")),
                  eps_f=("eps_f", list(EPS_F_LIST), dict(units="1", long_name="force threshold: f_n < eps_f <f_n> is no contact")),
                  rattler_rule=("rattler_rule", list(RATTLER_RULES), dict(long_name="rattler rule")),
                  treatment=("treatment", list(TREATMENTS), dict(long_name="k_t treatment of D")),
                  w=("w", centres, dict(units="1", long_name=f"rescaled frequency {label}")),
                  fit_dz=("fit_dz", fit["band_dz"], dict(units="1", long_name="dz at which the fit's band is given")))
    eps_f, rule = per["contact_rule"]
    attrs = dict(title="fricjam study dataset", fricjam_version=__version__,
                 n_unconverged=int(np.sum(per["converged"] == 0)),
                 omega_star_bandwidth=bandwidth, eps_f=eps_f, rattler_rule=rule,
                 omega_star_method="Gaussian-smoothed integrated DOS (KDE reflected at 0) from "
                                   "the counts C(w) on w_grid, first w with D_s(w)/D_s(1) >= 0.2; "
                                   "95 % bootstrap over seeds",
                 fit_method="fricjam.linearity: maximum likelihood, one point per converged "
                            "packing, upper limits censored, effective variance sigma_w^2 + "
                            "a^2 sigma_dz^2 + sigma_int^2, 95 % bootstrap over packings",
                 spectrum_methods=",".join(sorted(modes["methods"])),
                 config=json.dumps(config or {}, sort_keys=True), **law_attrs(law.NAME))
    return xr.Dataset(data, coords=coords, attrs=attrs)


def build_dataset(classes_files, modes_files, mus, ps, n_seeds, edges, bandwidth,
                  n_boot=200, config=None) -> xr.Dataset:
    """The study dataset from lists of classes and modes file paths (module docstring)."""
    grid = Grid(tuple(float(m) for m in mus), tuple(float(p) for p in ps), int(n_seeds))
    w_grid = count_grid(edges, bandwidth)
    per = read_classes(classes_files, grid)
    per["dz_error"] = dz_error(per["n_m_eps"], per["n_nonrattlers"])
    modes = read_modes(modes_files, grid, w_grid, bandwidth)
    pooled = pool(modes, grid, w_grid, edges, bandwidth, n_boot)
    packing = per_packing(modes, grid, w_grid, bandwidth)
    fit = fit_law(per, packing, grid, n_boot)
    return assemble(grid, per, modes, pooled, packing, fit, edges, w_grid, bandwidth, config,
                    bimodal(per, n_boot))
