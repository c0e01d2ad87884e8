"""The contact laws side by side: does the paper's law hold for linear springs as for Hertz?

Contract
--------
:func:`compare` reads study datasets (:mod:`fricjam.studies.dataset`, one contact law each, named by
their ``contact_law`` attribute, Hertz–Mindlin without one) into one :class:`LawComparison`:
per dataset its size, seeds and grid, per (mu, p) the mean z, n_m, dz with their SEs over
converged seeds and the pooled slip w* with its 95 % interval, and the censored per-packing
fit of w* = a dz + b with its tests (the dataset's ``fit_*``). :func:`holds` turns one fit
into the four tests of the paper's law, each decided by its 95 % interval:
w* grows with dz (a > 0), linearly (the quadratic term's interval holds 0), through the
origin (b's interval holds 0), and collapses in mu and p (the residual slopes' intervals hold
0). :func:`fricjam.pages.laws.page` writes the Markdown page from the comparison alone (one
pass: one call here for the numbers, one there for the page), :func:`fricjam.pages.figures.fig_laws`
its figure.

Units: w = omega / u(p) with each law's frequency unit (p^(1/6) for Hertz, 1 for linear
springs, :mod:`fricjam.law`), so the slopes a of the two laws are in different units and only
the tests, not the numbers, compare; dz = z - 3 - n_m, z and n_m dimensionless.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field

from fricjam.law import of_attrs
from fricjam.text import seed_mean_se

TESTS = (("grows", "w* grows with dz (a > 0)", "a's interval reaches 0", "slope"),
         ("linear", "linear in dz (the dz^2 term c holds 0)", "curved", "quadratic"),
         ("origin", "through the origin (b holds 0)", "not through the origin", "intercept"),
         ("collapse_mu", "no residual trend in log10 mu", "a residual trend in log10 mu", "mu_slope"),
         ("collapse_p", "no residual trend in log10 p", "a residual trend in log10 p", "p_slope"))
"""(key, the test, what a failure means, the fit term that decides it)."""
FIT_KEYS = tuple(term for *_, term in TESTS)
WEAK_RESOLVED = 30  # fewer packings resolving w* than this: the page says the tests are weak
TERMS = dict(slope="a", intercept="b", quadratic="c", mu_slope="the log10 mu slope", p_slope="the log10 p slope")


@dataclass
class LawStudy:
    """One dataset's numbers: label, law, N, seeds, grid, per-point means and the fit."""

    label: str
    law: str
    n: int
    seeds: int
    mus: list
    ps: list
    points: list = field(default_factory=list)  # dicts: mu, p, n, z, n_m(_se), dz(_se), w, w_lo, w_hi, limit, resolved
    fit: dict = field(default_factory=dict)  # key: (value, low, high); n_packings, n_resolved, pvalue_b0
    n_unconverged: int = 0

    @property
    def verdicts(self) -> dict:
        return holds(self.fit)


@dataclass
class LawComparison:
    """Every dataset of the page, the command that made each, and the figure's path."""

    studies: list
    commands: dict


def _fit(ds) -> dict:
    out = {k: tuple(float(ds[f"fit_{k}{s}"]) for s in ("", "_low", "_high")) for k in FIT_KEYS}
    out.update(n_packings=int(ds["fit_n_packings"]), n_resolved=int(ds["fit_n_resolved"]),
               pvalue_b0=float(ds["fit_intercept_zero_pvalue"]))
    return out


def study_of(ds, label: str) -> LawStudy:
    """The numbers of one study dataset (its converged seeds; SE = sd / sqrt(seeds))."""
    slip = list(ds["treatment"].values).index("slip")
    nc = ds["n_converged"].values
    st = LawStudy(label, of_attrs(ds.attrs), _size(ds), int(ds.sizes["seed"]), [float(m) for m in ds["mu"].values],
                  [float(p) for p in ds["p"].values], fit=_fit(ds),
                  n_unconverged=int(ds.attrs.get("n_unconverged", 0)))
    ok = ds["converged"].values.astype(bool)
    for i, mu in enumerate(st.mus):
        for j, p in enumerate(st.ps):
            se = {q: seed_mean_se(ds[q].values[i, j][ok[i, j]])[1] for q in ("n_m", "dz")}
            st.points.append(dict(
                mu=mu, p=p, n=int(nc[i, j]), z=float(ds["z_mean"].values[i, j]),
                n_m=float(ds["n_m_mean"].values[i, j]), n_m_se=se["n_m"],
                dz=float(ds["dz_mean"].values[i, j]), dz_se=se["dz"],
                w=float(ds["omega_star"].values[slip, i, j]),
                w_lo=float(ds["omega_star_low"].values[slip, i, j]),
                w_hi=float(ds["omega_star_high"].values[slip, i, j]),
                limit=float(ds["omega_star_resolution"].values[slip, i, j]),
                resolved=bool(ds["omega_star_resolved"].values[slip, i, j])))
    return st


def _size(ds) -> int:
    """N of a study dataset (its settings' N, written by the rules into attribute config)."""
    return int(json.loads(ds.attrs.get("config", "{}")).get("N", 0))


def compare(datasets: list, commands: dict) -> LawComparison:
    """The comparison of [(label, dataset), ...] (each dataset one law), with the commands."""
    return LawComparison([study_of(ds, label) for label, ds in datasets], dict(commands))


def _inside(v) -> bool:
    """True if a (value, low, high) interval holds 0."""
    return v[1] <= 0.0 <= v[2]


def holds(fit: dict) -> dict:
    """The tests of the paper's law on one fit, each True or False by its 95 % interval."""
    return dict(grows=fit["slope"][1] > 0, linear=_inside(fit["quadratic"]), origin=_inside(fit["intercept"]),
                collapse_mu=_inside(fit["mu_slope"]), collapse_p=_inside(fit["p_slope"]))


__all__ = ["LawStudy", "LawComparison", "compare", "study_of", "holds", "TESTS", "TERMS", "WEAK_RESOLVED"]
