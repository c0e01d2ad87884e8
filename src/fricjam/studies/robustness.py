"""Does the verdict on w* = a dz + b hang on one setting? The fit over a grid of settings.

Contract
--------
:func:`packing_rows` takes the packing files of a study and, for every contact-rule setting
(eps_f, rattler rule), classifies each converged packing (:func:`fricjam.spectrum.classify.classify`),
builds its slip dynamical matrix on the contacts that carry force
(:func:`fricjam.spectrum.dynmat.dynamical_matrix`) and counts its spectrum on the study's grid
(:func:`fricjam.spectrum.eigen.analyse`, dense up to 3000 dof, slicing above); a setting whose
backbone and mobilized contacts are those of a setting already done reuses its spectrum
(the matrix would be the same). From each spectrum it measures the packing's w* at the
bandwidths h/2, h, 2h and the levels 0.15, 0.2, 0.3 with its resolution and counting error.

:func:`fit_rows` fits every (eps_f, rule) at (h, level 0.2), and at the study's rule the
bandwidths h/2, 2h and the levels 0.15, 0.3 (:func:`fit_settings`), with
:func:`fricjam.studies.linearity.linearity_report`: one row per setting with a, b, the intrinsic
scatter, chi2_reduced, the quadratic term, the residual slopes, p(b = 0) and their 95 %
intervals. dz and w* are dimensionless; the bandwidth h in units of w.
"""
from __future__ import annotations

import hashlib

import numpy as np

from fricjam.spectrum.classify import EPS_F_LIST, EPS_M_LIST, RATTLER_RULES, classify, eps_label
from fricjam.store.contactset import file_kappa, from_packing
from fricjam.spectrum.dos import count_grid, lowest_w, packing_w_star
from fricjam.studies.linearity import linearity_report
from fricjam.store.records import read_classes, read_modes, read_packing
from fricjam.studies.dataset import dz_error
from fricjam.spectrum.dynmat import dynamical_matrix
from fricjam.spectrum.eigen import analyse

H_FACTORS = (0.5, 1.0, 2.0)
LEVELS = (0.15, 0.2, 0.3)


def _dz_error(n_m_eps, n_nonrattlers) -> float:
    """fricjam.studies.dataset.dz_error of one packing (n_m_eps ordered as EPS_M_LIST)."""
    return float(dz_error(np.asarray(n_m_eps, float), max(int(n_nonrattlers), 1)))


def _key(c) -> str:
    """Digest of what the slip matrix depends on: backbone contacts, their mobilization, rattlers."""
    h = hashlib.sha256()
    for a in (c["backbone"], c["fully_mobilized"] & c["backbone"], c["rattler"]):
        h.update(np.packbits(a).tobytes())
    return h.hexdigest()


def _spectrum(pk, cs, c, w_grid, zero_tol):
    kept = cs.subset(c["carries_force"])
    D = dynamical_matrix(kept, pk.radius, c["rattler"], "slip",
                         file_kappa(pk.attrs))[0]
    r = analyse(D, float(pk.attrs["p_target"]), w_grid, "auto", zero_tol)
    return r["count_below"], lowest_w(r["lowest_omega2"], float(pk.attrs["p_target"])), r["n_zero"]


def _measure(counts, low, w_grid, h):
    """Per-packing w*, resolution and counting error at each (h factor, level)."""
    return {(f, lev): packing_w_star(w_grid, counts, low, f * h, lev)[:3] for f in H_FACTORS for lev in LEVELS}


def all_settings(eps_f_list=EPS_F_LIST, rules=RATTLER_RULES):
    """Every (eps_f, rattler rule) of the scan."""
    return [(e, r) for r in rules for e in eps_f_list]


def packing_rows(paths, edges, h: float, eps_m: float = 1e-6, zero_tol: float = 1e-9,
                 settings=None, progress=None) -> list:
    """One row per (packing, (eps_f, rule) of ``settings`` (default :func:`all_settings`), h
    factor, level): mu, p, seed, N, dz, dz_error, w, resolution, resolved, error, n_zero,
    n_dropped. Unconverged packings are skipped."""
    settings = all_settings() if settings is None else settings
    w_grid = count_grid(edges, h)
    rows = []
    for k, path in enumerate(paths):
        pk = read_packing(path)
        if not int(pk.attrs.get("converged", 0)):
            continue
        cs = from_packing(pk, eps_m)
        n, mu = pk.n, float(pk.attrs["mu"])
        done = {}
        for eps_f, rule in settings:
            c = classify(cs, n, mu, eps_m, eps_f=eps_f, rattler_rule=rule)
            key = _key(c)
            if key not in done:
                counts, low, n_zero = _spectrum(pk, cs, c, w_grid, zero_tol)
                done[key] = (_measure(counts, low, w_grid, h), n_zero)
            meas, n_zero = done[key]
            base = dict(path=path, mu=mu, p=float(pk.attrs["p_target"]), seed=int(pk.attrs["seed"]),
                        N=n, eps_f=eps_f, rattler_rule=rule, dz=c["dz"],
                        dz_error=_dz_error([c["n_m_eps"][e] for e in EPS_M_LIST], c["n_nonrattlers"]),
                        n_zero=int(n_zero), n_dropped=c["n_dropped"], spectra=len(done))
            for (f, lev), (w, res, err) in meas.items():
                rows.append(dict(base, h_factor=f, level=lev, w=w, resolution=res, error=err,
                                 resolved=int(w > res) if np.isfinite(w) else -1))
        if progress:
            progress(f"{k + 1}/{len(paths)} {path}: {len(done)} distinct spectra")
    return rows


def rows_from_files(pairs) -> list:
    """The rows of :func:`packing_rows` at the study's own contact rule, from its (classes,
    slip modes) file pairs: no spectrum is recomputed (the modes files' counts and lowest modes).
    Unconverged packings are skipped."""
    rows = []
    for cl_path, mo_path in pairs:
        cl = read_classes(cl_path)
        mo = read_modes(mo_path)
        a = cl.attrs
        if not int(a.get("packing_converged", 0)):
            continue
        w_grid, counts = mo.w_grid, mo.count_below
        h = float(mo.attrs["bandwidth"])
        low = lowest_w(mo.lowest_omega2, float(a["p_target"]))
        base = dict(path=cl_path, mu=float(a["mu"]), p=float(a["p_target"]), seed=int(a["seed"]),
                    N=int(a["n_particles"]), eps_f=float(a["eps_f"]), rattler_rule=str(a["rattler_rule"]),
                    dz=float(a["dz"]), dz_error=_dz_error([a[f"n_m_eps_{eps_label(e)}"] for e in EPS_M_LIST],
                                                             int(a["n_nonrattlers"])),
                    n_zero=int(mo.attrs["n_zero"]), n_dropped=int(a["n_dropped"]), spectra=1)
        for (f, lev), (w, res, err) in _measure(counts, low, w_grid, h).items():
            rows.append(dict(base, h_factor=f, level=lev, w=w, resolution=res, error=err,
                             resolved=int(w > res) if np.isfinite(w) else -1))
    return rows


def fit_settings(rows, eps_f: float, rule: str) -> set:
    """The settings the robustness table fits: every (eps_f, rule) of the rows at (h, 0.2), and
    at the study's rule (eps_f, rule) the bandwidths h/2, 2h and the levels 0.15, 0.3."""
    out = {(e, r, 1.0, 0.2) for e, r in {(row["eps_f"], row["rattler_rule"]) for row in rows}}
    out |= {(eps_f, rule, f, 0.2) for f in H_FACTORS} | {(eps_f, rule, 1.0, lev) for lev in LEVELS}
    return out


def fit_rows(rows, n_boot: int = 100, eps_f: float = 1e-5, rule: str = "degree") -> list:
    """The censored fit at every setting of :func:`fit_settings` from :func:`packing_rows`."""
    wanted = fit_settings(rows, eps_f, rule)
    groups = {}
    for r in rows:
        key = (r["eps_f"], r["rattler_rule"], r["h_factor"], r["level"])
        if r["resolved"] >= 0 and key in wanted:
            groups.setdefault(key, []).append(r)
    out = []
    for (eps_f, rule, f, lev), rr in sorted(groups.items()):
        col = {k: np.array([r[k] for r in rr], float) for k in
               ("dz", "w", "resolved", "resolution", "dz_error", "error", "mu", "p")}
        rep = linearity_report(col["dz"], col["w"], col["resolved"], col["resolution"],
                               col["dz_error"], col["error"], col["mu"], col["p"], n_boot=n_boot)
        out.append(dict(eps_f=eps_f, rattler_rule=rule, h_factor=f, level=lev,
                        dz_mean=float(np.mean(col["dz"])),
                        n_zero_median=float(np.median([r["n_zero"] for r in rr])), **rep))
    return out
