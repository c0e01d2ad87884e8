"""Preparation as a study axis (model §3, §4): protocols, their packings' table, its statistics.

Contract
--------
* :func:`protocol_design` turns the study's ``preparation`` config into named protocols, each a
  dict of overrides of the base protocol (config ``protocol``): ``base`` (no override) and one
  protocol per value of each axis, varied alone from the base (a star design around the base;
  a value equal to the base's is the base itself and is not repeated), plus any ``extra``
  protocols given by name. An axis key is a protocol parameter (a key of
  :data:`fricjam.params.PROTOCOL_DEFAULTS`) or several joined by ``+`` (``gamma_n+gamma_t``:
  both set to the value). A key that is not a protocol parameter raises :class:`ValueError`
  naming it, before any job is planned. An axis may hold other parameters fixed after an
  ``@`` (``gamma_g@damping_p_ref=0.00024``: the drag in the physical units of the contact at
  p = 2.4e-4, model §3). Names are ``key=value`` (values in the one spelling of paths,
  ``%.12g``), followed by the fixed part (``gamma_g=0.1@damping_p_ref=0.00024``), so a
  protocol names its own folder.
* :func:`build_preparation` reads the classes files of every (protocol, N, mu, p, seed) with
  the packing files they come from, checks that each packing was prepared with the protocol it
  is listed under (every protocol parameter recorded in the packing file), and returns an
  ``xarray.Dataset`` with
  - (protocol, N, mu, p, seed): z, n_m, dz (the classes file's contact rule), converged, steps,
    wall_time_s (NaN where a point was not run or did not converge; steps and wall time of
    every run packing, converged or not);
  - (protocol, N, mu, p): their mean and standard error over converged seeds (``*_mean``,
    ``*_se``), n_seeds, the median steps and wall time per packing, and the test of a bimodal
    n_m (:func:`bimodality`): ``n_m_bimodal_dbic`` and ``n_m_bimodal_pvalue``;
  - one coordinate per protocol parameter along ``protocol`` (gamma_g, gamma_n, ...), so that
    ``ds.sel(protocol=...)`` or ``ds.where(ds.gamma_g == 3)`` reads the protocol's values.
* :func:`bimodality` compares a two-Gaussian mixture with a common width against one Gaussian
  for the n_m of the seeds of one point: the BIC difference and a parametric-bootstrap p-value
  of the likelihood ratio (the ratio has no chi-square law for a mixture).
* :func:`closest_protocol` ranks the protocols run at the grid's smallest p by the paper's
  first observation (their mean dz there over the intermediate mu, 0.01 <= mu <= 0.3).

n_m, z and dz are dimensionless (per non-rattler); steps count time steps; wall time in s.
"""
from __future__ import annotations

import json
import math

import numpy as np

from fricjam.approach import mean_se
from fricjam.ncio import var
from fricjam.records import packing_attrs, read_classes
from fricjam.params import PROTOCOL_DEFAULTS, PROTOCOL_KINDS, PROTOCOL_LEGACY, PROTOCOL_PRESETS, has_dashpots
from fricjam.paths import fnum, point, variant_point

BASE = "base"
M_NEAR = 0.9  # mobilization from which a contact counts as near the Coulomb threshold (n_near)
PER_PACKING = ("z", "n_m", "dz", "n_near", "n_high", "m_mean")
LONG_NAMES = dict(z="contact number z (rattlers removed)",
                  n_m="fully mobilized contacts per non-rattler n_m",
                  dz="distance to generalized isostaticity z - 3 - n_m",
                  n_near=f"contacts per non-rattler with {M_NEAR} <= |f_t| / (mu f_n) and not fully mobilized",
                  n_high=f"contacts per non-rattler with {M_NEAR} <= |f_t| / (mu f_n), fully mobilized included (n_m + n_near)",
                  m_mean="mean mobilization |f_t| / (mu f_n) over the backbone contacts")


def _spell(x) -> str:
    return fnum(x) if isinstance(x, (int, float)) and not isinstance(x, bool) else str(x)


def axis_keys(axis: str) -> list[str]:
    """The protocol parameters one axis sets ('gamma_n+gamma_t' -> both; what follows an '@'
    is held fixed, see :func:`axis_fixed`); ValueError naming a key that is not a protocol
    parameter."""
    keys = axis.partition("@")[0].split("+")
    for k in keys + list(axis_fixed(axis)):
        if k not in PROTOCOL_DEFAULTS:
            raise ValueError(f"config preparation axis {axis!r}: {k!r} is not a protocol parameter "
                             f"(one of {', '.join(PROTOCOL_DEFAULTS)})")
    return keys


def axis_fixed(axis: str) -> dict:
    """The parameters an axis holds fixed while it varies its own: 'gamma_g@damping_p_ref=
    0.00024' varies the drag in the physical units of the contact at p = 2.4e-4 (k=v pairs
    joined by ','; a word for a key whose values are words: 'gamma_n+gamma_t@dashpot_update=
    explicit'); {} for a plain axis. ValueError naming a pair that is not k=value."""
    tail = axis.partition("@")[2]
    out = {}
    for item in filter(None, tail.split(",")):
        k, eq, v = item.partition("=")
        if not eq:
            raise ValueError(f"config preparation axis {axis!r}: {item!r} is not key=value")
        if PROTOCOL_KINDS.get(k) is str:
            out[k] = v
            continue
        try:
            out[k] = float(v)
        except ValueError:
            raise ValueError(f"config preparation axis {axis!r}: {item!r} is not key=number") from None
    return out


def protocol_design(base: dict, axes: dict, extra: dict | None = None) -> dict[str, dict]:
    """Named protocols (name -> overrides of base), base first; see the module contract."""
    out = {BASE: {}}
    for axis, values in axes.items():
        keys, fixed = axis_keys(axis), axis_fixed(axis)
        head, at, tail = axis.partition("@")
        for v in values:
            over = {**{k: v for k in keys}, **fixed}
            if all(base.get(k) == x for k, x in over.items()):
                continue
            out[f"{head}={_spell(v)}{at}{tail}"] = over
    for name, over in (extra or {}).items():
        for k in over:
            axis_keys(k)
        if name in out:
            raise ValueError(f"config preparation.extra: protocol name {name!r} is taken")
        out[name] = dict(over)
    return out


def study_points(s: dict) -> list[tuple]:
    """(protocol, N, mu, p, seed) of every packing of a preparation study, from its settings
    (the Snakefile's and the table's one list): s has protocols, n_discs, mu, pressures, seeds,
    and optionally pressures_of {protocol: pressures} (a protocol run at fewer pressures),
    large {n_discs, seeds, protocols} (some protocols again at a larger N, each at its
    pressures) and sizes, a list
    of {n_discs, seeds[, protocols]} (every protocol, or those listed, again at each N: the
    intensive study), each at the protocol's pressures."""
    protocols = s["protocols"]
    out = []
    for name in protocols:
        ps = s.get("pressures_of", {}).get(name, s["pressures"])
        out += [(name, int(s["n_discs"]), float(mu), float(p), k) for mu in s["mu"] for p in ps
                for k in range(int(s["seeds"]))]
    big = s.get("large")
    for name in (big or {}).get("protocols", []):
        if name not in protocols:
            raise ValueError(f"config preparation.large.protocols: {name!r} is not a protocol of "
                             f"the study (one of {', '.join(protocols)})")
        ps = s.get("pressures_of", {}).get(name, s["pressures"])
        out += [(name, int(big["n_discs"]), float(mu), float(p), k) for mu in s["mu"]
                for p in ps for k in range(int(big["seeds"]))]
    for size in s.get("sizes") or []:
        for name in size.get("protocols", list(protocols)):
            if name not in protocols:
                raise ValueError(f"config preparation.sizes.protocols: {name!r} is not a protocol of "
                                 f"the study (one of {', '.join(protocols)})")
            ps = s.get("pressures_of", {}).get(name, s["pressures"])
            out += [(name, int(size["n_discs"]), float(mu), float(p), k) for mu in s["mu"] for p in ps
                    for k in range(int(size["seeds"]))]
    for name in s.get("pressures_of", {}):
        if name not in protocols:
            raise ValueError(f"config preparation.pressures_of: {name!r} is not a protocol of "
                             f"the study (one of {', '.join(protocols)})")
    return out


def study_files(s: dict, kind: str, root: str = "results/preparation") -> list[str]:
    """The packing or classes file (kind) of every study point: the base protocol's are the
    shared per-packing files (of the tree s['tree'], results/ by default), the others the
    study's own under root."""
    tree = s.get("tree", "results")  # the base protocol's per-packing tree (paths.tree_root)
    return [point(kind, mu, p, k, n=n, tree=tree) if name == BASE else variant_point(root, kind, name, mu, p, k, n)
            for name, n, mu, p, k in study_points(s)]


def protocol_values(base: dict, overrides: dict) -> dict:
    """Every protocol parameter of one protocol: PROTOCOL_DEFAULTS < base < overrides."""
    return {**PROTOCOL_DEFAULTS, **base, **overrides}


# --- bimodality of n_m over the seeds of one point ---------------------------------------
def _loglik_one(x):
    """Maximum log-likelihood of one Gaussian for each row of x (shape (B, n))."""
    s = np.maximum(np.std(x, axis=-1), 1e-12)
    return -0.5 * x.shape[-1] * (1.0 + np.log(2 * np.pi * s**2))


def _loglik_two(x, floor, iters: int = 100):
    """Maximum log-likelihood of w N(m1, s) + (1 - w) N(m2, s) for each row of x (shape
    (B, n)): EM started from a split at every gap of the sorted row (the best start wins);
    s >= floor keeps identical values from a singular fit. Vectorized over rows and starts."""
    xs = np.sort(x, axis=-1)
    n = xs.shape[-1]
    cut = np.arange(1, n)
    left = np.arange(n)[None, None, :] < cut[None, :, None]  # (1, n - 1, n): start's first mode
    xb = np.broadcast_to(xs[:, None, :], (xs.shape[0], n - 1, n))
    r = np.broadcast_to(left, xb.shape).astype(float)
    for _ in range(iters):
        w = np.clip(r.mean(-1), 1e-6, 1 - 1e-6)
        m1 = np.sum(r * xb, -1) / np.maximum(r.sum(-1), 1e-300)
        m2 = np.sum((1 - r) * xb, -1) / np.maximum((1 - r).sum(-1), 1e-300)
        var = np.mean(r * (xb - m1[..., None]) ** 2 + (1 - r) * (xb - m2[..., None]) ** 2, -1)
        s = np.maximum(np.sqrt(var), floor)
        a = w[..., None] * np.exp(-0.5 * ((xb - m1[..., None]) / s[..., None]) ** 2)
        b = (1 - w[..., None]) * np.exp(-0.5 * ((xb - m2[..., None]) / s[..., None]) ** 2)
        r = a / np.maximum(a + b, 1e-300)
    ll = np.sum(np.log(np.maximum(a + b, 1e-300)), -1) - n * np.log(s * np.sqrt(2 * np.pi))
    return ll.max(-1)


def bimodality(x, floor: float, n_boot: int = 200, seed: int = 0) -> tuple[float, float]:
    """(dBIC, p-value) of two modes against one for the sample x.

    dBIC = BIC(one) - BIC(two) (> 0 favours two modes; the mixture has 2 more parameters);
    the p-value is the fraction of n_boot samples drawn from the fitted single Gaussian whose
    likelihood ratio is at least the observed one (the ratio has no chi-square law for a
    mixture). floor: the smallest width of a mode (the resolution of x, e.g. 1 / N'). NaN for
    fewer than 6 values or all values within floor.
    """
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    if x.size < 6 or np.ptp(x) <= floor:
        return np.nan, np.nan
    sig = max(float(np.std(x)), floor)
    rng = np.random.default_rng(seed)
    xs = np.vstack([x[None, :], rng.normal(x.mean(), sig, (n_boot, x.size))])
    lr = 2.0 * (_loglik_two(xs, floor) - _loglik_one(xs))
    return float(lr[0] - 2 * math.log(x.size)), float((1 + np.sum(lr[1:] >= lr[0])) / (n_boot + 1))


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


# --- reading the table -------------------------------------------------------------------
def largest_gap(xs) -> int:
    """Where an ascending sample (at least 2 values) splits at its largest gap: the number
    of values below it."""
    return int(np.argmax(np.diff(xs))) + 1


def two_populations(x) -> tuple:
    """The two populations of a bimodal sample, split at its largest gap: (mean_low, n_low,
    mean_high, n_high) of the values below and above it (NaN, 0, ... for fewer than 2)."""
    x = np.sort(np.asarray(x, float)[np.isfinite(x)])
    if x.size < 2:
        return np.nan, 0, np.nan, 0
    k = largest_gap(x)
    return float(x[:k].mean()), k, float(x[k:].mean()), int(x.size - k)


def _slope(x, y, e):
    """Weighted least-squares slope of y against x (errors e; equal weights where e = 0)
    with its standard error; NaN for fewer than 2 finite points."""
    ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(e)
    if ok.sum() < 2:
        return np.nan, np.nan
    x, y, e = x[ok], y[ok], e[ok]
    w = 1.0 / np.maximum(e, max(float(np.max(e)), 1e-12) * 1e-3) ** 2 if np.any(e > 0) else np.ones_like(x)
    xm = np.sum(w * x) / w.sum()
    sxx = np.sum(w * (x - xm) ** 2)
    b = np.sum(w * (x - xm) * (y - np.sum(w * y) / w.sum())) / sxx
    return float(b), float(np.sqrt(1.0 / sxx))


def ols_slope(x, y, e):
    """Least-squares slope of y against x with equal weights, and its standard error from the
    points' own errors e (independent): sqrt(sum (x - xm)^2 e^2) / sum (x - xm)^2. Unlike the
    weighted slope it stays unbiased where some points have e = 0 (every seed at n_m = 0);
    NaN for fewer than 2 finite points."""
    ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(e)
    if ok.sum() < 2:
        return np.nan, np.nan
    x, y, e = x[ok], y[ok], e[ok]
    dx = x - x.mean()
    sxx = float(np.sum(dx ** 2))
    return float(np.sum(dx * y) / sxx), float(np.sqrt(np.sum(dx ** 2 * e ** 2)) / sxx)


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
        out["approach"][float(mu)] = (float(m[ok[0]]), float(e[ok[0]]), *_slope(lp, m, e),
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



# ------------------------------------------------------------------------------ protocol scans
def parse_variant(text: str) -> dict:
    """A protocol scan's variant name as ProtocolParams overrides: 'default' (none), a preset
    name (fricjam.params.PROTOCOL_PRESETS) or k=v,k=v overrides, which a preset name may lead
    ('founding,barostat_time=3'); benchmarks/protocol_scan.py names its records so."""
    if text == "default":
        return {}
    out = {}
    items = text.split(",")
    if items[0] in PROTOCOL_PRESETS:
        out.update(PROTOCOL_PRESETS[items.pop(0)])
    for item in items:
        k, v = item.split("=")
        if k not in PROTOCOL_DEFAULTS:
            raise ValueError(f"protocol variant {text!r}: {k!r} is not a protocol key")
        kind = PROTOCOL_KINDS[k]
        out[k] = v if kind is str else kind(float(v))
    return out


def scan_rows(paths, eps_f: float) -> list[dict]:
    """The per-packing rows of protocol-scan records (JSON lines of benchmarks/protocol_scan.py)
    in the form :func:`preparation_table` takes; a record classified with another force
    threshold than eps_f is refused (ValueError naming the file)."""
    rows = []
    for path in paths:
        with open(path) as f:
            for line in f:
                r = json.loads(line)
                if r.get("eps_f", 0.0) != eps_f:
                    raise ValueError(f"{path}: a record classified with eps_f = {r.get('eps_f', 0.0)}, "
                                     f"not {eps_f}")
                rows.append(dict(protocol=r["variant"], N=r["n"], mu=r["mu"], p=r["p"], seed=r["seed"],
                                 converged=r["converged"], z=r["z"], n_m=r["n_m"], dz=r["dz"],
                                 steps=r["steps"], wall_time_s=r["wall_time_s"],
                                 n_nonrattlers=r["n_nonrattlers"], eps_f=eps_f, rule="degree"))
    return rows


def scan_table(paths, eps_f: float):
    """:func:`preparation_table` of protocol-scan records (:func:`scan_rows`), each variant's
    protocol from its name (:func:`parse_variant`)."""
    rows = scan_rows(paths, eps_f)
    names = sorted({r["protocol"] for r in rows}, key=lambda v: (v != "default", v))
    return preparation_table(rows, {v: parse_variant(v) for v in names}, dict(PROTOCOL_DEFAULTS))


__all__ = ["preparation_table", "observations", "largest_gap", "two_populations", "damping_families", "family_slopes",
           "damping_slope", "ols_slope",
           "difference", "high_p_drop", "BASE", "axis_keys", "axis_fixed", "protocol_design", "protocol_values", "study_points", "study_files", "bimodality",
           "build_preparation", "closest_protocol", "intermediate_mu", "smallest_n", "parse_variant",
           "scan_rows", "scan_table"]
