"""What the preparation table says, for the pages: the paper's observations of fig 1 per
protocol, the damping families and their slopes, the protocol closest to the paper.

Contract
--------
Functions of a preparation table (:func:`fricjam.studies.preparation.preparation_table`, an
``xarray.Dataset``): :func:`observations` (the paper's three observations of fig 1 for one
protocol and N), :func:`damping_families` and :func:`family_slopes` / :func:`damping_slope`
/ :func:`damping_switch` (how n_m moves with one damping), :func:`closest_protocol` (the
protocols run at the grid's smallest p ranked by the paper's first observation: their mean dz
there over the intermediate mu, 0.01 <= mu <= 0.3), :func:`difference`, :func:`high_p_drop`,
:func:`smallest_n`, :func:`intermediate_mu`. No file is read here.

In one pass, for the pages: :func:`observation_numbers` (the three observations per N and
protocol, with the damping families' slopes), :func:`glance_numbers` (the observations at a
glance, one row per protocol) and :func:`study` (every number of the preparation page, one
:class:`PreparationStudy`); fricjam.pages.report writes them.

n_m, z and dz are dimensionless (per non-rattler).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fricjam.params import PROTOCOL_DEFAULTS
from fricjam.stats import ols_slope, two_populations, weighted_slope
from fricjam.text import beyond

DAMPINGS = {"gamma_g": ("drag", ("gamma_g",)), "gamma_n": ("dashpots", ("gamma_n", "gamma_t"))}
"""The dampings a family varies (key -> its word and the protocol keys it sets): the drag on
each disc, or the contact dashpots with gamma_n = gamma_t."""


def damping_families(ds) -> dict:
    """The table's protocols that differ only in one damping, grouped (families of two or more):
    {label: (key, names)}, key 'gamma_g' (only the drag differs) or 'gamma_n' (only the contact
    dashpots, gamma_n = gamma_t > 0 in each), the label the damping and its units ('drag,
    target units', 'dashpots, damping_p_ref = 0.00024'); names in the table's order."""
    text = lambda v: f"{float(v):.12g}" if isinstance(v, (int, float, np.number)) else str(v)  # noqa: E731
    value = lambda k, name: ds[k].sel(protocol=name).item() if k in ds.coords else PROTOCOL_DEFAULTS[k]  # noqa: E731
    out = {}
    for key, (word, varied) in DAMPINGS.items():
        keys = [k for k in PROTOCOL_DEFAULTS if k not in varied and k in ds.coords]
        groups = {}
        for name in (str(v) for v in ds["protocol"].values):
            if key == "gamma_n" and not (value("gamma_n", name) == value("gamma_t", name) > 0):
                continue
            groups.setdefault(tuple(text(value(k, name)) for k in keys), []).append(name)
        for names in (g for g in groups.values() if len(g) >= 2):
            ref = float(ds["damping_p_ref"].sel(protocol=names[0])) if "damping_p_ref" in ds.coords else np.nan
            label = f"{word}, " + ("target units" if not np.isfinite(ref) else f"damping_p_ref = {ref:g}")
            out[label if label not in out else f"{label} ({names[0]})"] = (key, names)
    return out


def damping_slope(ds, mu: float, p: float, n: int, names, key: str = "gamma_g") -> tuple:
    """d n_m / d log10(gamma) at (mu, p, N = n) over the protocols `names` (a family of
    :func:`damping_families`, gamma its key: the drag gamma_g or the dashpots gamma_n), with its
    standard error: the paper's third observation ("higher viscous damping gives larger n_m") as
    a number; NaN for fewer than two protocols. An equal-weight fit (:func:`ols_slope`): n_m
    jumps between 0 (SE 0 when every seed is there) and 1 across a family, which a weighted fit
    would pin to its zero-SE points."""
    names = list(names)
    if len(names) < 2:
        return np.nan, np.nan
    t = ds.sel(N=n, protocol=names).sel(mu=mu, p=p)
    g = np.log10(np.asarray([float(ds[key].sel(protocol=k)) for k in names]))
    return ols_slope(g, t["n_m_mean"].values, t["n_m_se"].values)


def damping_switch(ds, mu: float, p: float, n: int, names, key: str = "gamma_g") -> tuple:
    """Where n_m switches along a damping family at (mu, p, N = n): (gamma_half, gamma_below,
    gamma_above), the damping at which the mean n_m crosses half its largest value over the
    family (linear in log10 gamma between the two dampings that bracket the crossing, the first
    one from below), and that bracket: the switch is no wider than it. NaN where the largest
    mean n_m is below 0.1 or n_m does not cross half of it from below."""
    names = list(names)
    t = ds.sel(N=n, protocol=names).sel(mu=mu, p=p)
    g = np.asarray([float(ds[key].sel(protocol=k)) for k in names])
    order = np.argsort(g)
    g, m = g[order], np.asarray(t["n_m_mean"].values, float)[order]
    ok = np.isfinite(m)
    g, m = g[ok], m[ok]
    if m.size < 2 or np.max(m) < 0.1:
        return np.nan, np.nan, np.nan
    half = 0.5 * np.max(m)
    up = np.flatnonzero((m[:-1] < half) & (m[1:] >= half))
    if up.size == 0:
        return np.nan, np.nan, np.nan
    k = int(up[0])
    lg = np.log10(g[k]) + (half - m[k]) / (m[k + 1] - m[k]) * (np.log10(g[k + 1]) - np.log10(g[k]))
    return float(10**lg), float(g[k]), float(g[k + 1])


def family_slopes(ds, n: int) -> list[tuple]:
    """(family label, mu, p, slope, se) of :func:`damping_slope` for every family of
    :func:`damping_families` and every (mu, p) at N = n where it is defined."""
    out = []
    for label, (key, names) in damping_families(ds).items():
        for mu in ds["mu"].values:
            for p in ds["p"].values:
                d, e = damping_slope(ds, float(mu), float(p), n, names, key)
                if np.isfinite(d):
                    out.append((label, float(mu), float(p), float(d), float(e)))
    return out


def observations(ds, protocol: str, n: int) -> dict:
    """The paper's three observations of fig 1 for one protocol at N = n (means +- SE over
    seeds): ``approach`` {mu: (dz at the smallest p run, se, slope d dz / d log10 p, se, that
    p)} (dz falls as p -> 0 where the slope is > 0); ``change`` {mu: (n_m at the largest p - n_m at
    the smallest, se)} and ``bimodal`` [(mu, p, dBIC, p-value, mean_low, n_low, mean_high,
    n_high)] at every (mu, p) with dBIC > 0; the damping (observation 3) is
    :func:`damping_slope`, which needs several protocols."""
    t = ds.sel(N=n, protocol=protocol)
    lp = np.log10(t["p"].values)
    out = dict(approach={}, change={}, bimodal=[])
    for i, mu in enumerate(t["mu"].values):
        m, e = t["dz_mean"].values[i], t["dz_se"].values[i]
        ok = np.flatnonzero(np.isfinite(m))
        if ok.size == 0:
            continue
        out["approach"][float(mu)] = (float(m[ok[0]]), float(e[ok[0]]), *weighted_slope(lp, m, e),
                                      float(t["p"].values[ok[0]]))
        nm, ne = t["n_m_mean"].values[i], t["n_m_se"].values[i]
        if ok.size >= 2:
            out["change"][float(mu)] = (float(nm[ok[-1]] - nm[ok[0]]), float(np.hypot(ne[ok[-1]], ne[ok[0]])))
        for j in ok:
            d = float(t["n_m_bimodal_dbic"].values[i, j])
            if np.isfinite(d) and d > 0:
                pops = two_populations(t["n_m"].values[i, j])
                out["bimodal"].append((float(mu), float(t["p"].values[j]), d,
                                       float(t["n_m_bimodal_pvalue"].values[i, j]), *pops))
    return out



def smallest_n(ds) -> int:
    """The N a page or figure shows by default: the table's smallest."""
    return int(ds["N"].values.min())


def intermediate_mu(ds, lo: float = 0.01, hi: float = 0.3):
    return [float(m) for m in ds["mu"].values if lo <= m <= hi]


def closest_protocol(ds, n: int | None = None) -> tuple[str, dict]:
    """The protocol closest to the paper's observation 1 at N = n (the smallest N by default):
    among the protocols run at the grid's smallest p, the one whose mean dz there, averaged
    over 0.01 <= mu <= 0.3, is the smallest. Returns its name and every protocol's score
    (NaN for a protocol not run at that p)."""
    n = smallest_n(ds) if n is None else n
    sub = ds["dz_mean"].sel(N=n, mu=intermediate_mu(ds)).isel(p=0)
    score = {str(k): float(v) for k, v in zip(ds["protocol"].values, sub.mean("mu").values)}
    ok = {k: v for k, v in score.items() if np.isfinite(v)}
    if not ok:
        raise ValueError("no protocol has converged packings at the smallest p and 0.01 <= mu <= 0.3")
    return min(ok, key=ok.get), score


def difference(ds, a: str, b: str, q: str = "n_m", n: int | None = None):
    """q of protocol a minus q of protocol b over (mu, p) at N = n, with the standard error
    of the difference (independent seeds): (difference, se), NaN where either is not run."""
    n = smallest_n(ds) if n is None else n
    s = ds.sel(N=n)
    d = s[f"{q}_mean"].sel(protocol=a) - s[f"{q}_mean"].sel(protocol=b)
    e = np.sqrt(s[f"{q}_se"].sel(protocol=a) ** 2 + s[f"{q}_se"].sel(protocol=b) ** 2)
    return d, e


def high_p_drop(ds, protocol: str, mu: float, n: int | None = None):
    """n_m at the largest p minus the largest n_m over the protocol's smaller pressures, at the
    grid mu nearest mu, with its standard error: < 0 where n_m drops at high p."""
    n = smallest_n(ds) if n is None else n
    s = ds.sel(N=n, protocol=protocol).sel(mu=mu, method="nearest")
    m, e = s["n_m_mean"].values, s["n_m_se"].values
    ok = np.flatnonzero(np.isfinite(m))
    if ok.size < 2:
        return np.nan, np.nan
    top, k = ok[-1], ok[:-1][np.argmax(m[ok[:-1]])]
    return float(m[top] - m[k]), float(np.hypot(e[top], e[k]))



# ------------------------------------------------------------------ the page's numbers, in one pass
def observation_numbers(ds) -> dict:
    """The three observations of a preparation table, every number its section prints: per N,
    obs = {protocol: :func:`observations`} of the protocols run (with an approach) and slopes =
    :func:`family_slopes`; families = :func:`damping_families`; table = ds (the protocols' values)."""
    per_n = {}
    for n in (int(v) for v in ds["N"].values):
        obs = {str(k): observations(ds, str(k), n) for k in ds["protocol"].values}
        per_n[n] = dict(obs={k: o for k, o in obs.items() if o["approach"]}, slopes=family_slopes(ds, n))
    return dict(table=ds, per_n=per_n, families=damping_families(ds))


def glance_numbers(ds, n: int, obs: dict) -> list[dict]:
    """One row per protocol run at N = n, from its :func:`observations` obs (observation_numbers'
    per-N obs): observation 1 (of the mu run down to the grid's smallest p, how many have dz
    falling as p -> 0 by 2 SE, of how many; mean dz there over the intermediate mu with its SE,
    NaN unless every one is run), observation 2 (high_p_drop at mu = 0.001; at the paper's
    example mu = 0.001, p = 2.4e-4: (dBIC, seeds below, seeds above the largest gap), None where
    not run)."""
    mid, p0 = intermediate_mu(ds), float(ds["p"].values[0])
    ex = [(i, j) for i, m in enumerate(ds["mu"].values) for j, p in enumerate(ds["p"].values)
          if np.isclose(m, 0.001) and np.isclose(p, 2.4e-4)]
    rows = []
    for name, o in obs.items():
        low = {m: a for m, a in o["approach"].items() if np.isclose(a[4], p0)}
        at = [low[m] for m in mid if m in low]
        dz0 = ((np.mean([a[0] for a in at]), np.sqrt(sum(a[1] ** 2 for a in at)) / len(at))
               if len(at) == len(mid) else (np.nan, np.nan))
        t, bi = ds.sel(N=n, protocol=name), None
        if ex and np.isfinite(t["n_m_mean"].values[ex[0]]):
            _, k_lo, _, k_hi = two_populations(t["n_m"].values[ex[0]])
            bi = (float(t["n_m_bimodal_dbic"].values[ex[0]]), k_lo, k_hi)
        rows.append(dict(name=name, falls=sum(beyond(a[2], a[3]) for a in low.values()), n_low=len(low), dz0=dz0,
                         drop=high_p_drop(ds, name, 0.001, n), bimodal=bi))
    return rows


@dataclass(frozen=True)
class PreparationStudy:
    """Every number of the preparation page (:func:`study`): the table itself (its per-cell
    means are printed as they are), n = the N shown, closest = :func:`closest_protocol` at n,
    glance = {N: :func:`glance_numbers`}, drops = {(protocol, mu): :func:`high_p_drop`},
    differences = {protocol: :func:`difference` against the base}, observations =
    :func:`observation_numbers` (with each N's family slopes), intermediate = :func:`intermediate_mu`."""
    table: object
    n: int
    closest: tuple
    glance: dict
    drops: dict
    differences: dict
    observations: dict
    intermediate: list


def study(ds) -> PreparationStudy:
    """The preparation page's numbers from its table, in one pass."""
    n = smallest_n(ds)
    names = [str(k) for k in ds["protocol"].values]
    num = observation_numbers(ds)
    return PreparationStudy(
        table=ds, n=n, closest=closest_protocol(ds, n),
        glance={m: glance_numbers(ds, m, per["obs"]) for m, per in num["per_n"].items()},
        drops={(k, float(mu)): high_p_drop(ds, k, float(mu), n) for k in names for mu in ds["mu"].values},
        differences={k: difference(ds, k, "base", "n_m", n) for k in names if k != "base"},
        observations=num, intermediate=intermediate_mu(ds))


__all__ = ["DAMPINGS", "observations", "damping_families", "family_slopes", "damping_slope", "damping_switch",
           "difference", "high_p_drop", "closest_protocol", "intermediate_mu", "smallest_n",
           "observation_numbers", "glance_numbers", "PreparationStudy", "study"]
