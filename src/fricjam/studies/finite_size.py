"""The finite-size study's analysis (model §6): its datasets, points and fits across N.

Contract
--------
The finite-size study writes one study dataset per N (``results/finite_size/N{N}/dataset.nc``,
:func:`fricjam.studies.dataset.build_dataset`). This module reads them and returns numbers; figures
(:func:`fricjam.pages.figures.fig5`) draw them and the study's page (:func:`fricjam.pages.report.finite_size_page`)
prints them.

* :func:`datasets` reads every per-N dataset of a results folder, {N: dataset} in order of N.
* :func:`point_rows` gives one row per (N, mu, p) with a resolution flag: the pooled slip w*
  with its 95 % interval, the resolution limit max(h, lowest mode), mean dz and its standard
  error (what fig5 (a) and (b) draw).
* :func:`resolved_points` and :func:`unresolved_near_line` select rows: the resolved ones, and
  the unresolved ones (upper limits) with dz <= max_dz.
* :func:`line_at` fits a line to points and reads it, with its 95 % bootstrap band, at one dz;
  :func:`against_band` says where a value lies against such a band.
* :func:`censored_fits` is the censored per-packing fit (:mod:`fricjam.studies.linearity`, as the
  datasets make it) over groups of N: all N, N >= 1000 and each N.
* :func:`fit_and_beyond` is fig5's fit over every N with its 95 % band, and each point beyond
  the grid (``finite_size.beyond_grid``, one-point datasets) read against that band at its dz
  (:func:`read_beyond`), and against the fit of the grid at its own N (the same smoothing
  width): what fig5 draws and the study's page (:mod:`fricjam.pages.report`) prints.
* :func:`precision_rows`: seeds, mean, SE and spread of z, n_m, dz per (N, mu, p), against the
  study's bounds SE_BOUNDS (SE(n_m) <= 0.01, SE(dz) <= 0.02) with the seeds that would meet them.
* :func:`size_laws`: per (mu, p) with >= 4 sizes the finite-size law of z, n_m, dz and w*
  (fricjam.studies.intensive.size_law: q_inf where the power law wins, or no limit within N);
  the points packed without spectra (finite_size.classify_only, N = 64000) enter through
  :func:`classes_samples`.
* :func:`smallest_p_trend`: dz at each mu's smallest pressure against N, and its slope in log10 N.
* :func:`approach_by_n`: per N, dz = dz0 + A p^alpha over p <= 1e-4 (the grid's pressures and the
  approach pressures, classified without spectra; fricjam.studies.approach): is dz0 N-independent?
* :func:`compute` (a results folder) and :func:`study` (the files already read) give every
  number of the study's page in one :class:`FiniteSizeStudy`, in one pass; the page
  (:func:`fricjam.pages.report.finite_size_page`) only writes it.

w* and its limits are dimensionless (w = omega / p^(1/6)); dz = z - 3 - n_m.
"""
from __future__ import annotations

import glob
import json
import os
from dataclasses import dataclass, field

import numpy as np

from fricjam.store.ncio import open_dataset_checked
from fricjam.text import seed_mean_se, w_text  # noqa: F401  (w_text: fig5's legend imports it from here)
from fricjam.spectrum.dos import fit_band, linear_fit
from fricjam.store.paths import point, protocol_tree
from fricjam.store.records import classes_attrs
from fricjam.studies.approach import APPROACH_P_MAX, build_approach
from fricjam.studies.creep import files as creep_files, read_records, results as creep_results
from fricjam.studies.dataset import fit_points, packing_points
from fricjam.studies.intensive import size_law, weighted_log_slope

FS_DIR = "finite_size"


def n_of(ds) -> int:
    """The N of a study dataset (its config attribute)."""
    return int(json.loads(ds.attrs["config"])["N"])


def datasets(results: str = "results") -> dict:
    """{N: dataset} of results/finite_size/N*/dataset.nc, in order of N."""
    out = {}
    for f in glob.glob(os.path.join(results, FS_DIR, "N*", "dataset.nc")):
        ds = open_dataset_checked(f, "dataset")
        out[n_of(ds)] = ds
    return dict(sorted(out.items()))


def point_rows(dss) -> list[dict]:
    """One row per (N, mu, p) with a converged packing: N, mu, p, flag (1 resolved, 0 upper
    limit), w, lo, hi (slip w* and its interval), res (resolution limit), dz, dz_se."""
    rows = []
    for ds in (dss.values() if isinstance(dss, dict) else dss):
        n, t = n_of(ds), list(ds["treatment"].values).index("slip")
        for i, mu in enumerate(ds["mu"].values):
            for j, p in enumerate(ds["p"].values):
                flag = int(ds["omega_star_resolved"].values[t, i, j])
                if flag < 0 or not np.isfinite(ds["dz_mean"].values[i, j]):
                    continue
                w = {k: float(ds[f"omega_star{s}"].values[t, i, j])
                     for k, s in (("w", ""), ("lo", "_low"), ("hi", "_high"), ("res", "_resolution"))}
                se = float(ds["dz_std"].values[i, j] / np.sqrt(max(ds["n_converged"].values[i, j], 1)))
                rows.append(dict(N=n, mu=float(mu), p=float(p), flag=flag, dz=float(ds["dz_mean"].values[i, j]),
                                 dz_se=se, **w))
    return rows


def resolved_points(dss) -> list[tuple]:
    """(N, mean dz, slip w*) of every resolved (mu, p, N) point."""
    return [(r["N"], r["dz"], r["w"]) for r in point_rows(dss) if r["flag"] == 1]


def unresolved_near_line(dss, max_dz: float = 0.1) -> list[tuple]:
    """(N, mu, p, dz, upper limit) of the unresolved points with dz <= max_dz."""
    return [(r["N"], r["mu"], r["p"], r["dz"], r["res"]) for r in point_rows(dss)
            if r["flag"] == 0 and r["dz"] <= max_dz]


def line_at(x, y, dz: float, value: float) -> dict:
    """The least-squares line through (x, y) at dz: its fit, value there, 95 % bootstrap band
    (lo, hi), and where ``value`` lies against the band ("below", "inside", "above")."""
    f = linear_fit(x, y)
    lo, hi = (float(b[0]) for b in fit_band(x, y, [dz]))
    return dict(fit=f, line=f["slope"] * dz + f["intercept"], lo=lo, hi=hi, where=against_band(value, lo, hi))


def against_band(value: float, lo: float, hi: float) -> str:
    """Where value lies against the band [lo, hi]: "below", "inside", "above", or "no fit"
    where the band is not finite."""
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return "no fit"
    return "below" if value < lo else "inside" if value <= hi else "above"


def censored_fits(dss: dict, all_n: bool = True) -> list[tuple[str, dict]]:
    """(label, fit) of the censored per-packing fit over all N (unless not all_n), N >= 1000
    and each N."""
    groups = [("all N", list(dss.values()))] if all_n else []
    big = [ds for n, ds in dss.items() if n >= 1000]
    groups += [("N >= 1000", big)] if big and len(big) < len(dss) else []  # only where it differs
    groups += [(f"N = {n}", [ds]) for n, ds in dss.items()]
    return [(label, fit_points(packing_points(g))) for label, g in groups if g]


def beyond_datasets(results: str = "results") -> list:
    """The one-point datasets of the points beyond the grid under a results folder
    (results/finite_size/beyond/N*/mu*/p*/dataset.nc), in order of their paths."""
    pattern = os.path.join(results, FS_DIR, "beyond", "N*", "mu*", "p*", "dataset.nc")
    return [open_dataset_checked(f, "dataset") for f in sorted(glob.glob(pattern))]


def fit_and_beyond(datasets, beyond=(), band_dz=()) -> dict:
    """fig5's censored per-packing fit over the study datasets (one per N), its 95 % band at
    band_dz, and the points beyond the grid read against the band at their dz; and, like for
    like (the same N, so the same bandwidth h), against the fit of the grid's datasets at the
    point's own N alone.

    Returns dict(points=the per-packing arrays (fricjam.studies.dataset.packing_points), fit=the fit with
    band_dz / band_low / band_high at band_dz, beyond=one row per point of the beyond datasets:
    point_rows' keys, its bandwidth h, line, band_low, band_high, where (:func:`read_beyond`)
    and the same against the own-N fit as own_line, own_band_low, own_band_high, own_where
    (NaN and "no fit" where the grid has no dataset at that N).
    The bootstrap is seeded and its resamples do not depend on band_dz, so the band at a point's
    dz is the same whatever else is asked."""
    extra = [dict(r, h=float(ds.attrs["omega_star_bandwidth"])) for ds in beyond for r in point_rows([ds])]
    xx = np.asarray(band_dz, float)
    pts = packing_points(list(datasets))
    f = fit_points(pts, band_at=np.concatenate([xx, [r["dz"] for r in extra]]))
    rows = read_beyond(f, extra, xx.size)
    f.update(band_dz=xx, band_low=f["band_low"][:xx.size], band_high=f["band_high"][:xx.size])
    by_n = {n_of(ds): ds for ds in datasets}
    for r in rows:  # like for like: the fit of the grid at the point's own N (the same h)
        r.update(own_line=np.nan, own_band_low=np.nan, own_band_high=np.nan, own_where="no fit")
    for n in sorted({r["N"] for r in rows} & set(by_n)):
        own = [r for r in rows if r["N"] == n]
        g = fit_points(packing_points([by_n[n]]), band_at=[r["dz"] for r in own])
        for r, q in zip(own, read_beyond(g, own, 0)):
            r.update({f"own_{k}": q[k] for k in ("line", "band_low", "band_high", "where")})
    return dict(points=pts, fit=f, beyond=rows)


def read_beyond(f: dict, extra: list, n_grid: int) -> list:
    """Each point beyond the grid (point_rows rows, extra[k] at band entry n_grid + k of fit f)
    with the line's value at its dz, the band there and where its w* (an unresolved point: its
    upper limit) lies against the band (:func:`against_band`)."""
    out = []
    for k, r in enumerate(extra):
        lo, hi = float(f["band_low"][n_grid + k]), float(f["band_high"][n_grid + k])
        v = r["w"] if r["flag"] == 1 else r["res"]
        out.append(dict(r, line=float(f["slope"] * r["dz"] + f["intercept"]), band_low=lo, band_high=hi,
                        where=against_band(v, lo, hi)))
    return out


# ------------------------------------------------------------------ precision and the size laws
SE_BOUNDS = {"n_m": 0.01, "dz": 0.02}  # issue #40: the study's standard errors at every (N, mu, p)
QUANTITIES = ("z", "n_m", "dz")  # per packing, from the classification
LAW_QUANTITIES = QUANTITIES + ("w_star",)  # w_star: the slip w* of each resolved packing


def seed_values(ds, q: str, i: int, j: int) -> np.ndarray:
    """The converged seeds' q at point (mu index i, p index j) of a study dataset: z, n_m, dz,
    or w_star (each packing's slip w*, resolved packings only)."""
    ok = ds["converged"].values[i, j] == 1
    if q == "w_star":
        v = ds["omega_star_packing"].values[i, j]
        ok = ok & (ds["omega_star_packing_resolved"].values[i, j] == 1)
    else:
        v = ds[q].values[i, j]
    return np.asarray(v[ok & np.isfinite(v)], float)


def classes_samples(paths) -> dict:
    """{(N, mu, p): {q: per-seed values}} of classes files (finite_size.classify_only: points
    packed and classified without spectra); converged packings only, q in QUANTITIES."""
    out = {}
    for f in paths:
        a = classes_attrs(f)
        if not int(a.get("packing_converged", 0)):
            continue
        key = (int(a["n_particles"]), float(a["mu"]), float(a["p_target"]))
        for q in QUANTITIES:
            out.setdefault(key, {}).setdefault(q, []).append(float(a[q]))
    return {k: {q: np.asarray(v) for q, v in d.items()} for k, d in sorted(out.items())}


def classes_only_files(dss: dict, results: str = "results") -> list[str]:
    """The classes files of the points packed without spectra (finite_size.classify_only of the
    datasets' config) under a results folder, those that exist."""
    if not dss:
        return []
    cfg = json.loads(next(iter(dss.values())).attrs["config"]).get("config", {})
    tree = protocol_tree(cfg.get("protocol", {}), results)
    files = [point("classes", c["mu"], c["p"], s, n=int(c["n_discs"]), tree=tree)
             for c in cfg.get("finite_size", {}).get("classify_only", []) for s in range(int(c["seeds"]))]
    return [f for f in files if os.path.exists(f)]


def _cells(dss, extra) -> list[tuple]:
    """Every (mu, p) of the datasets and the extra points, in order."""
    keys = {(float(m), float(p)) for ds in dss.values() for m in ds["mu"].values for p in ds["p"].values}
    return sorted(keys | {(mu, p) for _, mu, p in extra})


def samples_at(dss: dict, mu: float, p: float, q: str, extra=None) -> dict:
    """{N: per-seed q} at (mu, p) over the datasets (by N) and the extra points (classes_samples)."""
    out = {}
    for n, ds in dss.items():
        i = np.flatnonzero(np.isclose(ds["mu"].values, mu))
        j = np.flatnonzero(np.isclose(ds["p"].values, p))
        if i.size and j.size:
            out[n] = seed_values(ds, q, int(i[0]), int(j[0]))
    for (n, m, pp), d in (extra or {}).items():
        if np.isclose(m, mu) and np.isclose(pp, p) and q in d:
            out[n] = d[q]
    return dict(sorted(out.items()))


def precision_rows(dss: dict, extra=None) -> list[dict]:
    """One row per (N, mu, p): seeds (converged), and per q in QUANTITIES its mean, SE and
    standard deviation; within (SE <= SE_BOUNDS for n_m and dz) and seeds_needed (the seeds
    that would bring both SEs within their bounds at this spread, as 1 / sqrt(seeds))."""
    rows = []
    for mu, p in _cells(dss, extra or {}):
        per_n = {q: samples_at(dss, mu, p, q, extra) for q in QUANTITIES}
        for n, v in per_n["dz"].items():
            r = dict(N=n, mu=mu, p=p, seeds=int(v.size))
            for q in QUANTITIES:
                m, se = seed_mean_se(per_n[q][n])
                r[q] = (m, se, se * np.sqrt(per_n[q][n].size))
            need = [int(np.ceil((r[q][2] / b) ** 2)) for q, b in SE_BOUNDS.items() if np.isfinite(r[q][2])]
            r["within"] = bool(need) and all(r[q][1] <= b for q, b in SE_BOUNDS.items())
            r["seeds_needed"] = max(need + [2]) if need else np.nan
            rows.append(r)
    return rows


def size_laws(dss: dict, extra=None, n_boot: int = 400, quantities=LAW_QUANTITIES) -> list[dict]:
    """Per (mu, p) with 4 or more sizes and per q in quantities: dict(mu, p, q, law), law the
    finite-size law of the per-seed values (fricjam.studies.intensive.size_law: q_inf + c N^(-x)
    against a + b log10 N by AIC, q_inf's 95 % interval where the power law wins)."""
    out = []
    for mu, p in _cells(dss, extra or {}):
        for q in quantities:
            s = {n: v for n, v in samples_at(dss, mu, p, q, extra).items() if v.size >= 2}
            if len(s) >= 4 and any(np.ptp(v) > 0 for v in s.values()):  # not one exact value (n_m = 0 at mu = 1000)
                out.append(dict(mu=mu, p=p, q=q, law=size_law(s, n_boot)))
    return out


def approach_files(ds, results: str = "results") -> list[str]:
    """The classes files at one N that the approach fit reads: the dataset's grid at p <=
    APPROACH_P_MAX and the study's approach pressures (finite_size.approach_pressures, at N <=
    low_pressure_max_n), its seeds, those that exist."""
    st = json.loads(ds.attrs["config"])
    cfg, n = st.get("config", {}), int(st["N"])
    fs = cfg.get("finite_size", {})
    ps = [p for p in st.get("p", []) if p <= APPROACH_P_MAX * (1 + 1e-9)]
    if n <= fs.get("low_pressure_max_n", 0):
        ps += list(fs.get("approach_pressures", []))
    tree = protocol_tree(cfg.get("protocol", {}), results)
    files = [point("classes", mu, p, s, n=n, tree=tree) for mu in st.get("mu", []) for p in sorted(set(ps))
             for s in range(int(st.get("seeds", 0)))]
    return [f for f in files if os.path.exists(f)]


def approach_by_n(dss: dict, results: str = "results", n_boot: int = 2000) -> list[dict]:
    """Per N: the pressures and, per mu, dz = dz0 + A p^alpha with dz0's 95 % bootstrap interval
    (fricjam.studies.approach.build_approach over approach_files); dz0 NaN where fewer than 4 pressures."""
    out = []
    for n, ds in dss.items():
        files = approach_files(ds, results)
        if not files:
            continue
        a = build_approach(files, n_boot=n_boot)
        out.append(dict(N=n, p=[float(x) for x in a["p"].values], mu=[float(m) for m in a["mu"].values],
                        seeds=int(a.sizes["seed"]),
                        **{k: [float(x) for x in a[k].values] for k in ("dz0", "dz0_low", "dz0_high",
                                                                        "offset_alpha", "alpha")}))
    return out


def smallest_p_trend(dss: dict, extra=None) -> list[dict]:
    """Per mu: the smallest pressure present at two or more N, dz there per N (mean, SE,
    seeds; every seed, the points packed without spectra (:func:`classes_samples`) too) and
    d dz / d log10 N with its SE (weighted least squares): does dz at the smallest p fall, stay
    or grow with N?"""
    out = []
    for mu in sorted({float(m) for ds in dss.values() for m in ds["mu"].values}):
        ps = [p for m, p in _cells(dss, {}) if np.isclose(m, mu)]
        for p in ps:
            v = {n: x for n, x in samples_at(dss, mu, p, "dz", extra).items() if x.size >= 2}
            if len(v) >= 2:
                m, e = zip(*(seed_mean_se(x) for x in v.values()))
                slope = weighted_log_slope(list(v), m, e)
                out.append(dict(mu=mu, p=p, per_n=[(n, a, b, x.size) for (n, x), a, b in zip(v.items(), m, e)],
                                slope=slope))
                break
    return out


# ------------------------------------------------------------------ the study in one pass
def pending_points(cfg: dict, beyond, extra: dict) -> list[str]:
    """The single points the config plans that the files have not (all) got: a point beyond the
    grid without its dataset, a classify-only point short of its seeds (with how many it has)."""
    fs = cfg.get("finite_size", {})
    have = {(int(json.loads(ds.attrs["config"])["N"]), float(ds["mu"].values[0]), float(ds["p"].values[0]))
            for ds in beyond}
    out = [f"N = {b['n_discs']}, mu = {b['mu']:g}, p = {b['p']:.3g} beyond the grid" for b in fs.get("beyond_grid", [])
           if not any(k[0] == int(b["n_discs"]) and np.isclose(k[1], b["mu"]) and np.isclose(k[2], b["p"]) for k in have)]
    for c in fs.get("classify_only", []):
        got = samples_at({}, c["mu"], c["p"], "z", extra).get(int(c["n_discs"]), np.zeros(0)).size
        if got < int(c["seeds"]):
            out.append(f"N = {c['n_discs']}, mu = {c['mu']:g}, p = {c['p']:.3g}: {got} of {c['seeds']} seeds")
    return out


def pooled_lines(dss: dict) -> dict:
    """Least squares through the pooled resolved points (all N, and N >= 1000 where that
    differs): [(label, fit, dz range)]; the counts of resolved points with dz <= 0.1 and <= 0.2;
    and each upper limit with dz <= 0.1 at N >= 1000 against the all-N line's band there
    (:func:`line_at`)."""
    pts = resolved_points(dss)
    big = [q for q in pts if q[0] >= 1000]
    fits = []
    for label, sel in [("all N", pts)] + ([("N >= 1000", big)] if 0 < len(big) < len(pts) else []):
        dz = [q[1] for q in sel]
        fits.append((label, linear_fit(dz, [q[2] for q in sel]), (min(dz, default=np.nan), max(dz, default=np.nan))))
    x, y = [q[1] for q in pts], [q[2] for q in pts]
    near = [(n, mu, p, dz, lim, line_at(x, y, dz, lim)) for n, mu, p, dz, lim in unresolved_near_line(dss) if n >= 1000]
    return dict(fits=fits, below=(sum(1 for q in pts if q[1] <= 0.1), sum(1 for q in pts if q[1] <= 0.2)), near=near)


@dataclass(frozen=True)
class FiniteSizeStudy:
    """Every number of the finite-size study's page (:func:`study`). sizes: {N: study dataset}
    (the per-(N, mu, p) tables read them as they are); the rest as this module's functions
    return them."""
    sizes: dict
    beyond: tuple
    config: dict
    version: str
    missing: list             # planned N without a dataset
    pending: list             # pending_points
    fits: list                # [(label, censored fit)]: all N (fig5's), then each N
    beyond_rows: list         # fit_and_beyond's rows
    precision: list           # precision_rows
    laws: list                # size_laws
    smallest_p: list          # smallest_p_trend
    approach: list            # approach_by_n
    creep: dict               # fricjam.studies.creep.results
    pooled: dict              # pooled_lines
    extra_sizes: list = field(default_factory=list)  # N of the points packed without spectra


def study(dss: dict, beyond=(), extra=None, approach=(), creep=(), n_boot: int = 400) -> FiniteSizeStudy:
    """The study's numbers from its files already read: dss = {N: study dataset}, beyond = the
    one-point datasets beyond the grid, extra = the points packed without spectra
    (:func:`classes_samples`), approach = :func:`approach_by_n`'s rows, creep = the creep records
    (fricjam.studies.creep.read_records)."""
    extra = extra or {}
    first = next(iter(dss.values()))
    cfg = json.loads(first.attrs["config"]).get("config", {})
    fb = fit_and_beyond(dss.values(), beyond)
    return FiniteSizeStudy(
        sizes=dss, beyond=tuple(beyond), config=cfg, version=first.attrs.get("fricjam_version", "?"),
        missing=[n for n in cfg.get("finite_size", {}).get("n_discs", []) if n not in dss],
        pending=pending_points(cfg, beyond, extra), fits=[("all N (fig5)", fb["fit"])] + censored_fits(dss, all_n=False),
        beyond_rows=fb["beyond"], precision=precision_rows(dss, extra), laws=size_laws(dss, extra, n_boot),
        smallest_p=smallest_p_trend(dss, extra), approach=list(approach), creep=creep_results(list(creep)),
        pooled=pooled_lines(dss), extra_sizes=sorted({k[0] for k in extra}))


def compute(results: str = "results") -> FiniteSizeStudy:
    """The study's numbers from a results folder: its per-N datasets, the points beyond the grid,
    the classify-only points, the approach fits and the creep records (one pass)."""
    dss = datasets(results)
    if not dss:
        raise FileNotFoundError(f"report finite_size: no {results}/finite_size/N*/dataset.nc; run "
                                "snakemake -j2 --configfile configs/finite_size.yaml first")
    return study(dss, beyond_datasets(results), classes_samples(classes_only_files(dss, results)),
                 approach_by_n(dss, results), read_records(creep_files(results)))


__all__ = ["datasets", "beyond_datasets", "point_rows", "resolved_points", "unresolved_near_line",
           "line_at", "against_band", "censored_fits", "fit_and_beyond", "read_beyond", "n_of",
           "seed_values", "classes_samples", "classes_only_files", "samples_at",
           "precision_rows", "size_laws", "smallest_p_trend", "SE_BOUNDS", "approach_files",
           "approach_by_n", "pending_points", "pooled_lines", "FiniteSizeStudy", "study", "compute"]
