"""Preparation as a study axis (model §3, §4): the table of the study's packings.

The study's other jobs live beside this module: its design for Snakemake
(:mod:`fricjam.studies.preparation_design`), its shared statistics (:mod:`fricjam.stats`), what its
table says for the pages (:mod:`fricjam.studies.preparation_findings`) and protocol scans read as a
table (:mod:`fricjam.studies.scans`).

Contract
--------
* :func:`build_preparation` reads the classes files of every (protocol, N, mu, p, seed) with
  the packing files they come from, checks that each packing was prepared with the protocol it
  is listed under (every protocol parameter recorded in the packing file), and returns an
  ``xarray.Dataset`` with
  - (protocol, N, mu, p, seed): z, n_m, dz (the classes file's contact rule), converged, steps,
    wall_time_s (NaN where a point was not run or did not converge; steps and wall time of
    every run packing, converged or not);
  - (protocol, N, mu, p): their mean and standard error over converged seeds (``*_mean``,
    ``*_se``), n_seeds, the median steps and wall time per packing, and the test of a bimodal
    n_m (:func:`fricjam.stats.bimodality`): ``n_m_bimodal_dbic`` and ``n_m_bimodal_pvalue``;
  - one coordinate per protocol parameter along ``protocol`` (gamma_g, gamma_n, ...), so that
    ``ds.sel(protocol=...)`` or ``ds.where(ds.gamma_g == 3)`` reads the protocol's values.
* the test of a bimodal n_m is :func:`fricjam.stats.bimodality` (two Gaussian modes of a
  common width against one: the BIC difference and a parametric-bootstrap p-value).

n_m, z and dz are dimensionless (per non-rattler); steps count time steps; wall time in s.
"""
from __future__ import annotations

import math

import numpy as np

from fricjam.stats import bimodality, mean_se

from fricjam.store.ncio import var
from fricjam.store.records import packing_attrs, read_classes
from fricjam.params import PROTOCOL_DEFAULTS, PROTOCOL_LEGACY, has_dashpots
from fricjam.studies.preparation_design import protocol_values, study_files, study_points  # noqa: F401
# kept importable from here for fricjam.pages.figures, whose source the figures' rule params hash
# (rules/common.smk figure_hash: editing its imports reruns every figure): their home is
# fricjam.studies.preparation_findings
from fricjam.studies.preparation_findings import closest_protocol, smallest_n  # noqa: F401

M_NEAR = 0.9  # mobilization from which a contact counts as near the Coulomb threshold (n_near)
PER_PACKING = ("z", "n_m", "dz", "n_near", "n_high", "m_mean")
LONG_NAMES = dict(z="contact number z (rattlers removed)",
                  n_m="fully mobilized contacts per non-rattler n_m",
                  dz="distance to generalized isostaticity z - 3 - n_m",
                  n_near=f"contacts per non-rattler with {M_NEAR} <= |f_t| / (mu f_n) and not fully mobilized",
                  n_high=f"contacts per non-rattler with {M_NEAR} <= |f_t| / (mu f_n), fully mobilized included (n_m + n_near)",
                  m_mean="mean mobilization |f_t| / (mu f_n) over the backbone contacts")



# --- the table ---------------------------------------------------------------------------
def _check_protocol(path: str, attrs: dict, want: dict) -> None:
    for k, v in want.items():
        if v is None and k in attrs:  # unset (damping_p_ref): the file must not record one
            raise ValueError(f"{path}: prepared with {k} = {attrs[k]!r}, but listed under a "
                             f"protocol with {k} unset")
        if k == "dashpot_update" and not has_dashpots(attrs):
            continue  # no effect without dashpots (and not recorded)
        got = attrs.get(k, PROTOCOL_LEGACY.get(k))  # a key younger than the file: its old value
        if got is None or v is None:
            continue
        same = got == v if isinstance(v, str) else math.isclose(float(got), float(v), rel_tol=1e-12)
        if not same:
            raise ValueError(f"{path}: prepared with {k} = {got!r}, but listed under a protocol "
                             f"with {k} = {v!r}")


def near_threshold(cl) -> dict:
    """n_near (backbone contacts per non-rattler with M_NEAR <= m < fully mobilized), n_high =
    n_m + n_near (m >= M_NEAR) and m_mean (mean m over the backbone contacts) of one
    classification: is it the count at the threshold that moves, or the whole distribution?"""
    back = cl.backbone
    m = np.asarray(cl.mobilization, float)[back]
    near = (m >= M_NEAR) & ~np.asarray(cl.fully_mobilized, bool)[back]
    n_prime = max(int(cl.attrs["n_nonrattlers"]), 1)
    n_near = float(near.sum()) / n_prime
    return dict(n_near=n_near, n_high=n_near + float(cl.attrs["n_m"]), m_mean=float(m.mean()) if m.size else np.nan)


def _read(entries, protocols: dict, base: dict) -> list[dict]:
    """entries: (protocol name, classes path, packing path); one row per packing."""
    rows = []
    for name, cpath, ppath in entries:
        if name not in protocols:
            raise ValueError(f"{cpath}: protocol {name!r} is not in the study's protocols")
        pa = packing_attrs(ppath)
        _check_protocol(ppath, pa, protocol_values(base, protocols[name]))
        cl = read_classes(cpath)
        a = cl.attrs
        rows.append(dict(near_threshold(cl), protocol=name, N=int(a["n_particles"]), mu=float(a["mu"]),
                         p=float(a["p_target"]), seed=int(a["seed"]),
                         converged=int(a["packing_converged"]), z=float(a["z"]),
                         n_m=float(a["n_m"]), dz=float(a["dz"]), steps=float(pa["steps"]),
                         wall_time_s=float(pa["wall_time_s"]), n_nonrattlers=int(a["n_nonrattlers"]),
                         eps_f=float(a.get("eps_f", 0.0)), rule=str(a.get("rattler_rule", "degree"))))
    return rows


def _grid(rows, protocols):
    axes = dict(protocol=[n for n in protocols if any(r["protocol"] == n for r in rows)])
    for k in ("N", "mu", "p", "seed"):
        axes[k] = sorted({r[k] for r in rows})
    return axes


def _fill(rows, axes):
    shape = tuple(len(v) for v in axes.values())
    per = {k: np.full(shape, np.nan) for k in (*PER_PACKING, "converged", "steps", "wall_time_s", "n_nonrattlers")}
    index = {k: {v: i for i, v in enumerate(vals)} for k, vals in axes.items()}
    for r in rows:
        at = tuple(index[k][r[k]] for k in axes)
        per["converged"][at], per["steps"][at], per["wall_time_s"][at] = r["converged"], r["steps"], r["wall_time_s"]
        if r["converged"]:
            for k in (*PER_PACKING, "n_nonrattlers"):
                per[k][at] = r.get(k, np.nan)  # a scan's records lack n_near and m_mean
    return per


def _nanmedian(d):
    n = np.sum(np.isfinite(d), axis=-1)
    out = np.full(d.shape[:-1], np.nan)
    for idx in zip(*np.nonzero(n)):
        out[idx] = np.median(d[idx][np.isfinite(d[idx])])
    return out


def _bimodal(per, n_boot):
    dbic = np.full(per["n_m"].shape[:-1], np.nan)
    pval = dbic.copy()
    for idx in np.ndindex(dbic.shape):
        x, nr = per["n_m"][idx], per["n_nonrattlers"][idx]
        if np.sum(np.isfinite(x)) >= 6:
            dbic[idx], pval[idx] = bimodality(x, 1.0 / np.nanmax(nr), n_boot=n_boot)
    return dbic, pval


def build_preparation(s: dict, root: str = "results/preparation", n_boot: int = 200):
    """The preparation table (module contract) of the study with settings s (see
    :func:`study_points`; also base, the base protocol), its files found under root."""
    protocols, base = s["protocols"], s["base"]
    names = [pt[0] for pt in study_points(s)]
    entries = zip(names, study_files(s, "classes", root), study_files(s, "packings", root))
    return preparation_table(_read(entries, protocols, base), protocols, base, n_boot)


def preparation_table(rows: list[dict], protocols: dict, base: dict, n_boot: int = 200):
    """The table of :func:`build_preparation` from its rows, one per packing (protocol, N, mu,
    p, seed, converged, z, n_m, dz, steps, wall_time_s, n_nonrattlers, eps_f, rule), however
    they were read (the study's files, or a scan's records: benchmarks/protocol_scan.py)."""
    import xarray as xr

    rules = {(r["eps_f"], r["rule"]) for r in rows}
    if len(rules) != 1:
        raise ValueError(f"the classes files mix contact rules (eps_f, rattler_rule) {sorted(rules)}")
    axes = _grid(rows, protocols)
    per = _fill(rows, axes)
    dims = tuple(axes)
    data = {k: var(dims, per[k], "1", LONG_NAMES[k]) for k in PER_PACKING}
    data["converged"] = var(dims, per["converged"], "1", "packing converged (1), not (0), not run (NaN)")
    data["steps"] = var(dims, per["steps"], "1", "time steps of the preparation (every attempt)")
    data["wall_time_s"] = var(dims, per["wall_time_s"], "s", "wall time of the preparation")
    for k in PER_PACKING:
        m, se, _ = mean_se(per[k])
        data[f"{k}_mean"] = var(dims[:-1], m, "1", f"mean over converged seeds of {LONG_NAMES[k]}")
        data[f"{k}_se"] = var(dims[:-1], se, "1", f"standard error of the mean {k}")
    data["n_seeds"] = var(dims[:-1], mean_se(per["n_m"])[2], "1", "converged seeds")
    data["steps_median"] = var(dims[:-1], _nanmedian(per["steps"]), "1", "median time steps per packing")
    data["wall_time_median"] = var(dims[:-1], _nanmedian(per["wall_time_s"]), "s", "median wall time per packing")
    dbic, pval = _bimodal(per, n_boot)
    data["n_m_bimodal_dbic"] = var(dims[:-1], dbic, "1", "BIC(one Gaussian) - BIC(two, common width) of n_m over seeds; > 0 favours two modes")
    data["n_m_bimodal_pvalue"] = var(dims[:-1], pval, "1", "parametric-bootstrap p-value of the two-mode likelihood ratio")
    coords = {k: (k, v, dict(units="1", long_name=k)) for k, v in axes.items()}
    for k in PROTOCOL_DEFAULTS:
        vals = [protocol_values(base, protocols[n])[k] for n in axes["protocol"]]
        vals = [np.nan if v is None else v for v in vals]  # damping_p_ref unset: NaN
        coords[k] = ("protocol", np.asarray(vals), dict(long_name=f"protocol parameter {k} (model §3)"))
    (eps_f, rule), = rules
    return xr.Dataset(data, coords=coords, attrs=dict(
        title="fricjam preparation study", eps_f=eps_f, rattler_rule=rule,
        n_unconverged=int(sum(1 for r in rows if not r["converged"])),
        design="star: each axis varied alone from the base protocol",
        overrides="; ".join(f"{n}: {protocols[n]}" for n in axes["protocol"])))


__all__ = ["preparation_table", "build_preparation", "near_threshold", "M_NEAR", "PER_PACKING", "LONG_NAMES"]
