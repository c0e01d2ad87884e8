"""Every claim of the paper, tested: one function per claim, each with its numbers, test and verdict.

Contract
--------
:func:`study` gives the ledger's numbers as one :class:`Ledger` (its :class:`Sources` and
its :class:`Claim` records, in the paper's order); :mod:`fricjam.pages.claims` writes them
as ``docs/results/claims.md`` and calls nothing here but :func:`study`. It reads what
exists under the results folder (:class:`Sources`):

* the default study: ``results/dataset.nc`` and its per-packing tree (classes, modes of the
  slip, elastic, soft and frictionless treatments, eigenvectors at the smallest p);
* the approach, preparation and finite-size studies' result files when they have run;
* the protocol scans stored in the repository (``data/scans/fixed_damping_scan_N*.jsonl``,
  benchmarks/RESULTS.md §26), for the damping claim when the preparation study has not run.

Each claim function takes the :class:`Sources` and returns a :class:`Claim`: the paper's
words (a short quote, its section), the test with its rule (fricjam.studies.verdicts.RULES, stated
before the numbers), the numbers (means +- standard errors over seeds unless said otherwise),
the verdict and its reason from the rule's function (fricjam.studies.verdicts.rule_*, one of
:data:`VERDICTS`) and the files and commands behind them. A claim whose data
is missing is "not tested here", with the command that would test it. No number is typed
by hand. The measures are :mod:`fricjam.spectrum.measures`; w* and the fits are :mod:`fricjam.spectrum.dos`
and :mod:`fricjam.studies.linearity`.

Units: w = omega / p^(1/6); p in k_n0; dz, z, n_m dimensionless.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field

import numpy as np

from fricjam.spectrum import measures as M
from fricjam.studies import verdicts as V
from fricjam.studies.approach import APPROACH_P_MAX, build_approach
from fricjam.law import frequency_unit
from fricjam.store.paths import point, protocol_tree
from fricjam.text import beyond as _beyond, pm as _pm, seed_mean_se as _mean_se, table as _table
from fricjam.studies.verdicts import RULES, VERDICTS
from fricjam.store.contactset import from_packing
from fricjam.studies.counting import TARGETS, packing_rows
from fricjam.studies.gentle import GENTLEST_RULE, controls_pass, gentlest
from fricjam.spectrum.dos import count_grid, lowest_w, omega_star_counts, packing_w_star
from fricjam.studies.finite_size import approach_by_n, beyond_datasets, censored_fits, datasets, n_of, samples_at
from fricjam.studies.linearity import across_populations, linearity_report
from fricjam.store.ncio import open_dataset_checked
from fricjam.studies.preparation_findings import damping_families, damping_switch, family_slopes
from fricjam.store.records import read_classes, read_modes, read_packing
from fricjam.studies.scans import scan_table
from fricjam.stats import ols_slope

SCANS = ("data/scans/fixed_damping_scan_N256.jsonl", "data/scans/fixed_damping_scan_N1000.jsonl")
W_CUT = 0.2  # claim 7: modes below this w count as the soft treatment's near-zero modes


@dataclass
class Claim:
    """One claim: its number, title, the paper's words and section, the test, the verdict,
    the key number of the ledger, the page's lines (Markdown) and the files and commands."""

    number: int
    title: str
    quote: str
    section: str
    test: str
    verdict: str = "not tested here"
    reason: str = ""
    key: str = "-"
    lines: list = field(default_factory=list)
    sources: list = field(default_factory=list)
    command: str = "snakemake -j2 claims"

    def __post_init__(self):
        if self.verdict not in VERDICTS:
            raise ValueError(f"claim {self.number}: verdict {self.verdict!r} is not one of {VERDICTS}")


# ------------------------------------------------------------------------------ sources
def _open(path, kind):
    return open_dataset_checked(path, kind) if os.path.exists(path) else None


class Sources:
    """The result files the claims read, under the results folder ``root`` (missing ones
    None), with the default study's per-packing spectra and mode shapes read on demand."""

    def __init__(self, root: str = "results", scans=SCANS):
        self.root = root
        self.default = _open(f"{root}/dataset.nc", "dataset")
        self.approach = _open(f"{root}/approach/approach.nc", "approach")
        self.gentle = _open(f"{root}/gentle/gentle_fits.nc", "gentle")  # the ladder's fits with their controls
        self.preparation = _open(f"{root}/preparation/preparation.nc", "preparation")
        self.finite_size = datasets(root) if os.path.isdir(f"{root}/finite_size") else {}
        self.fs_beyond = beyond_datasets(root) if self.finite_size else []
        # listed for completeness: no claim of the paper is about speed
        self.speed_error = f"{root}/speed_error/speed_error.csv" if os.path.exists(
            f"{root}/speed_error/speed_error.csv") else None
        self.scans = [s for s in scans if os.path.exists(s)]
        self._cache = {}
        if self.default is not None:
            st = json.loads(self.default.attrs["config"])
            self.settings = st
            self.n = int(st["N"])
            self.seeds = range(int(st["seeds"]))
            proto = st.get("config", {}).get("protocol", {})
            self.tree = protocol_tree(proto, root)

    def path(self, stage, mu, p, seed, treatment=None):
        return point(stage, mu, p, seed, treatment, n=self.n, tree=self.tree)

    def spectra(self, treatment: str, mu: float, p: float):
        """{counts (S, G), n_zero, n_negative, n_prime, seeds, w_grid} of the converged
        packings' modes files at (mu, p) for a treatment, or None if none exists."""
        key = ("spectra", treatment, mu, p)
        if key not in self._cache:
            self._cache[key] = self._read_spectra(treatment, mu, p)
        return self._cache[key]

    def _read_spectra(self, treatment, mu, p):
        out = dict(counts=[], n_zero=[], n_negative=[], n_prime=[], seeds=[], lowest=[])
        for s in self.seeds:
            f = self.path("modes", mu, p, s, treatment)
            if not os.path.exists(f):
                continue
            mo = read_modes(f)
            if not int(mo.attrs.get("packing_converged", 0)):
                continue
            out["w_grid"] = mo.w_grid
            out["counts"].append(mo.count_below)
            out["seeds"].append(s)
            out["n_zero"].append(float(mo.attrs["n_zero"]))
            out["n_negative"].append(float(mo.attrs["n_negative"]))
            out["n_prime"].append(float(mo.attrs.get("n_nonrattlers", np.nan)))
            out["lowest"].append(lowest_w(mo.lowest_omega2, p))
        if not out["seeds"]:
            return None
        return {k: (np.asarray(v, float) if k != "w_grid" else v) for k, v in out.items()}

    def shapes(self, mu: float, p: float):
        """Per converged packing at (mu, p) with stored eigenvectors: (seed, [per-mode dicts of
        :func:`fricjam.spectrum.measures.contact_sliding` and ``rotational``]); [] if none."""
        key = ("shapes", mu, p)
        if key not in self._cache:
            self._cache[key] = [r for s in self.seeds if (r := self._shape(mu, p, s)) is not None]
        return self._cache[key]

    def _shape(self, mu, p, s):
        files = [self.path("vectors", mu, p, s, "slip"), self.path("packings", mu, p, s),
                 self.path("classes", mu, p, s)]
        if not all(os.path.exists(f) for f in files):
            return None
        mo = read_modes(files[0], vectors=True)
        pk, cl = read_packing(files[1]), read_classes(files[2])
        if pk is None or not int(pk.attrs.get("converged", 1)) or mo.vectors is None:
            return None
        back = cl.backbone
        normal, slip = M.mode_contact_motion(from_packing(pk).subset(back), pk.radius, mo)
        rows = []
        rot = M.rotational_share(mo.vectors)
        mob = cl.fully_mobilized[back]
        for k in range(mo.vectors.shape[1]):
            dt, dn = slip[:, k], normal[:, k]
            ratio = (float(np.sqrt(np.mean(dn[mob] ** 2) / np.mean(dt[mob] ** 2)))
                     if mob.any() and np.mean(dt[mob] ** 2) > 0 else np.nan)
            rows.append(dict(M.contact_sliding(dt, mob), rotational=float(rot[k]), normal_ratio=ratio))
        return s, rows


# ------------------------------------------------------------------------------ helpers
def _decide(c: Claim, outcome: tuple) -> Claim:
    """Set the claim's verdict and reason from its rule's (verdict, reason)."""
    c.verdict, c.reason = outcome
    return c


def _missing(c: Claim, command: str, what: str = "the default study", reason: str | None = None) -> Claim:
    c.verdict, c.key = "not tested here", f"needs {what}"
    c.reason = reason or f"{what} has not run"
    c.lines = [f"Not tested here: {reason or what + ' has not run'}. `{command}` runs it, then "
               "regenerate this page."]
    return c


DEFAULT_CMD = "snakemake -j2 claims"


def _grid(src):
    ds = src.default
    return [float(m) for m in ds["mu"].values], [float(p) for p in ds["p"].values]


def _seeds_of(ds, q, i, j):
    ok = ds["converged"].values[i, j] == 1
    return ds[q].values[i, j][ok]


# ------------------------------------------------------------------------------ claims 1-4: fig 1


def _approach_fit(src):
    """fricjam.studies.approach.build_approach over the default study's classes files at p <= APPROACH_P_MAX
    (None for fewer than 3 such pressures); computed once per Sources."""
    if "approach" not in src._cache:
        src._cache["approach"] = _approach_table(src)
    return src._cache["approach"]


def _approach_table(src):
    mus, ps = _grid(src)
    low = [p for p in ps if p <= APPROACH_P_MAX * (1 + 1e-9)]
    if len(low) < 3:
        return None
    files = [src.path("classes", m, p, s) for m in mus for p in low for s in src.seeds]
    return build_approach([f for f in files if os.path.exists(f)], n_boot=400)


# ------------------------------------------------------------------------------ as N grows
def _pressures(ds) -> list[float]:
    return sorted(float(x) for x in np.round(ds["p"].values, 15))


def _fs_pairs(src) -> list[tuple]:
    """The finite-size comparisons beside N = 1000, as (larger-N dataset, its N, the pressures
    both have): the largest N of the grid; the largest N that has N = 1000's smallest pressure,
    where that is another N (p = 1.41e-6 runs up to N = 4000); and each point beyond the grid
    (src.fs_beyond, one (mu, p) at a larger N still) at that smallest pressure. [] without N =
    1000 and a larger N."""
    fs = src.finite_size
    if 1000 not in fs or max(fs, default=0) <= 1000:
        return []
    base = set(_pressures(fs[1000]))
    p0 = min(base)
    common = lambda ds: sorted(base & set(_pressures(ds)))  # noqa: E731
    n_max = max(fs)
    out = [(fs[n_max], n_max, common(fs[n_max]))] if common(fs[n_max]) else []
    n_low = max((n for n in fs if n > 1000 and p0 in _pressures(fs[n])), default=None)
    if n_low is not None and n_low != n_max:
        out.append((fs[n_low], n_low, common(fs[n_low])))
    for ds in getattr(src, "fs_beyond", []):
        n = int(json.loads(ds.attrs["config"])["N"])
        if n > (n_low or 1000) and p0 in _pressures(ds):
            out.append((ds, n, [p0]))
    return out


def _fs_mean(ds, q, mu, p):
    """(mean, SE) over the converged seeds of a finite-size dataset at (mu, p); NaN if absent."""
    v = samples_at({0: ds}, mu, p, q).get(0)
    return _mean_se(v) if v is not None else (np.nan, np.nan)


def _fs_mus(ds):
    return [float(m) for m in ds["mu"].values]


def _as_n_grows(c: Claim, src: Sources, numbers) -> Claim:
    """The claim's numbers at the larger N of the finite-size study beside N = 1000 (numbers(ds,
    ps) -> [(label, value, SE)] on one dataset and the pressures ps both have; _fs_pairs: the
    largest N, and the largest at N = 1000's smallest pressure where that is another N), and its
    verdict read as N grows (fricjam.studies.verdicts.as_n_grows). A number a larger N does not have
    (a point beyond the grid holds one (mu, p)) is left out."""
    pairs = _fs_pairs(src)
    if not pairs:
        c.lines += ["", "As N grows: not read here. The finite-size study (`snakemake -j2 --configfile "
                    "configs/finite_size.yaml`) has no N = 1000 and larger N under "
                    f"{src.root}/finite_size; the verdict is N = 1000's."]
        return c
    small = src.finite_size[1000]
    rows, diffs, seen, beyond_read = [], [], set(), False
    for big, n, ps in pairs:
        at_big = {label: (m, e) for label, m, e in numbers(big, ps)}
        for label, m1, e1 in numbers(small, ps):
            m2, e2 = at_big.get(label, (np.nan, np.nan))
            if not np.isfinite(m2) or (label, n) in seen:  # claim 8's slope is per N, not per (mu, p)
                continue
            seen.add((label, n))
            beyond_read |= big is not src.finite_size.get(n)  # a row from a point beyond the grid
            d, e = m2 - m1, float(np.hypot(e1, e2))
            diffs.append((f"{label} (N = {n})", d, e))
            rows.append((label, n, _pm(m1, e1), _pm(m2, e2), _pm(d, e)))
    c.lines += ["", f"As N grows ({src.root}/finite_size, its own seeds; rule: {V.AS_N_GROWS}):", ""]
    c.lines += _table(("number", "larger N", "N = 1000", "at the larger N", "difference"), rows)
    c.verdict, c.reason = V.as_n_grows(c.verdict, c.reason, diffs)
    apart = sum(1 for _, d, e in diffs if _beyond(abs(d), e))
    ns = " and ".join(str(n) for n in sorted({n for _, n, _ in pairs}))
    c.key += f"; N = {ns} beside 1000: {apart} of {len(diffs)} numbers differ by 2 SE"
    c.sources.append(f"{src.root}/finite_size/N*/dataset.nc")
    if beyond_read:
        c.sources.append(f"{src.root}/finite_size/beyond/N*/mu*/p*/dataset.nc")
    return c


def _approach_numbers(ds, ps):
    return [(f"dz, mu = {mu:g}, p = {ps[0]:.3g}", *_fs_mean(ds, "dz", mu, ps[0])) for mu in _fs_mus(ds)]


def _pressure_numbers(ds, ps):
    out = []
    for mu in _fs_mus(ds):
        lo, hi = _fs_mean(ds, "z", mu, ps[0]), _fs_mean(ds, "z", mu, ps[-1])
        out.append((f"z({ps[-1]:.3g}) - z({ps[0]:.3g}), mu = {mu:g}", hi[0] - lo[0], float(np.hypot(lo[1], hi[1]))))
    return out if len(ps) > 1 else []


def _limits_numbers(ds, ps):
    mus = _fs_mus(ds)
    return [(f"n_m, mu = {mus[0]:g}, p = {ps[0]:.3g}", *_fs_mean(ds, "n_m", mus[0], ps[0])),
            (f"z, mu = {mus[-1]:g}, p = {ps[0]:.3g}", *_fs_mean(ds, "z", mus[-1], ps[0]))]


def _law_numbers(fits: dict):
    """numbers(ds, ps) for _as_n_grows from the finite-size study's censored fits {label: fit}
    (fricjam.studies.finite_size.censored_fits, computed once for the claim's page): the slope a at the
    dataset's N, SE from its 95 % interval's width. Not b: the smoothing's onset bias in b is
    proportional to h (claim 8's synthetic spectra), and h shrinks with N."""
    def numbers(ds, ps):
        f = fits[f"N = {n_of(ds)}"]
        return [("a (slope of w* against dz, at each N's own bandwidth h)", f["slope"],
                 (f["slope_high"] - f["slope_low"]) / 3.92)]
    return numbers


def claim_approach(src: Sources) -> Claim:
    """1. Gentle preparation: packings approach z = 3 + n_m as p -> 0, decided on the gentleness
    ladder under its controls (fricjam.studies.gentle); the default and approach studies are its
    context (one protocol each, no control)."""
    c = Claim(1, "Packings approach the generalized isostaticity line as p -> 0",
              "for sufficiently gentle preparation methods, packings approach the generalized "
              "isostaticity line in the limit p -> 0", "Simulation method",
              "per rung of the gentleness ladder (configs/gentle.yaml) and mu, dz = dz0 + A p^alpha fitted below "
              "the change of n_m (fricjam.studies.gentle, 95 % bootstrap over seeds), with the known limits through "
              "the same fit as controls (mu = 1000: dz0 = 0; mu = 0: z0 - 4 = 0); the default study's power law "
              f"over p <= {APPROACH_P_MAX:g}, the approach study's dz0 and the finite-size study's dz0 per N beside "
              "it. Rule: " + RULES["approach"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    ds = src.default
    mus, ps = _grid(src)
    ap = _approach_fit(src)
    dz = [float(np.nanmean(_seeds_of(ds, "dz", i, 0))) for i in range(len(mus))]
    if ap is not None:
        rows = []
        for i, mu in enumerate(mus):
            al = [float(ap.sel(mu=mu)[k]) for k in ("alpha", "alpha_low", "alpha_high")]
            rows.append((f"{mu:g}", _pm(*_mean_se(_seeds_of(ds, "dz", i, 0))), f"{al[0]:.3f} [{al[1]:.3f}, {al[2]:.3f}]"))
        c.lines = _table(("mu", f"dz at p = {ps[0]:.3g}", f"alpha (p <= {APPROACH_P_MAX:g}) [95 %]"), rows)
        c.lines += ["", f"Context, no control: the default study ({src.root}/dataset.nc, {len(src.seeds)} seeds, "
                    f"N = {src.n}; the fit over its classes files, fricjam.studies.approach.build_approach)."]
    if src.approach is not None:
        a = src.approach
        c.lines += ["", f"Context, no control: the approach study ({src.root}/approach/approach.nc, N = "
                    f"{a.attrs.get('n_discs', '?')}, one protocol, configs/approach.yaml; its fit spans the change of n_m):", ""]
        c.lines += _table(("mu", "smallest p", "dz there", "dz0 [95 %]"),
                          [(f"{float(m):g}", f"{float(a['p'].values[0]):.3g}",
                            _pm(float(a["dz_mean"].values[i, 0]), float(a["dz_se"].values[i, 0])),
                            f"{float(a['dz0'].values[i]):.3f} [{float(a['dz0_low'].values[i]):.3f}, "
                            f"{float(a['dz0_high'].values[i]):.3f}]") for i, m in enumerate(a["mu"].values)])
    fs_dz0 = _fs_dz0(src)
    controls, gentle, dz0 = {}, None, {}
    if src.gentle is not None:
        controls, gentle, dz0 = _ladder_lines(c, src)
    else:
        c.lines += ["", "The gentleness ladder (the fit's controls) has not run: `snakemake -j2 gentle --configfile "
                    "configs/gentle.yaml`."]
    if fs_dz0:
        c.lines += ["", f"The finite-size study's dz0 per N ({src.root}/finite_size, fricjam.studies.finite_size."
                    "approach_by_n, the default protocol): " + "; ".join(
                        f"mu = {m:g}: " + ", ".join(f"[{lo:.3f}, {hi:.3f}]" for lo, hi in v) for m, v in sorted(fs_dz0.items()))]
    _decide(c, V.rule_approach(controls, gentle, dz0, fs_dz0))
    c.command = "snakemake -j2 claims; snakemake -j2 gentle --configfile configs/gentle.yaml"
    passing = sum(1 for ok in controls.values() if ok)
    c.key = (f"dz at p = {ps[0]:.3g}: {min(dz):.3f} to {max(dz):.3f}; controls pass at {passing} of "
             f"{len(controls)} rungs" + (f"; gentlest {gentle}" if gentle else ""))
    c.sources = [f"{src.root}/dataset.nc", "classes files of the default study"] + (
        [f"{src.root}/approach/approach.nc"] if src.approach is not None else []) + (
        [f"{src.root}/gentle/gentle_fits.nc"] if src.gentle is not None else [])
    return _as_n_grows(c, src, _approach_numbers)


def _fs_dz0(src) -> dict:
    """{mu: [(dz0_low, dz0_high) per N]} of the finite-size study's approach fits ({} if not run)."""
    if not src.finite_size:
        return {}
    out = {}
    for row in approach_by_n(src.finite_size, src.root, n_boot=400):
        for mu, lo, hi in zip(row["mu"], row["dz0_low"], row["dz0_high"]):
            if np.isfinite(lo) and np.isfinite(hi):
                out.setdefault(float(mu), []).append((float(lo), float(hi)))
    return out


def _ladder_lines(c: Claim, src: Sources):
    """The ladder's controls and the gentlest rung's dz0 on the claim's page; returns what the rule reads."""
    g = src.gentle
    rungs, ns, mus = [str(r) for r in g["protocol"].values], [int(n) for n in g["N"].values], g["mu"].values
    controls = {r: controls_pass(g, r) for r in rungs}
    best, score = gentlest(g)
    rows = []
    for r in rungs:
        for j, n in enumerate(ns):
            for k, mu in enumerate(mus):
                ok = float(g["control_pass"].sel(protocol=r).values[j, k])
                if np.isfinite(float(g["known_limit"].values[k])) and np.isfinite(float(g["limit"].sel(protocol=r).values[j, k])):
                    lo, hi = (float(g[x].sel(protocol=r).values[j, k]) for x in ("limit_low", "limit_high"))
                    rows.append((r.replace("=", " = "), n, f"{float(mu):g}", "z0 - 4" if mu == 0 else "dz0",
                                 f"{float(g['limit'].sel(protocol=r).values[j, k]):.3f} [{lo:.3f}, {hi:.3f}]",
                                 "passes" if ok == 1 else "fails"))
    c.lines += ["", f"The gentleness ladder's controls ({src.root}/gentle/gentle_fits.nc; the known limit 0 through "
                "the same fit):", ""]
    c.lines += _table(("rung", "N", "mu", "limit", "fit [95 %]", "control"), rows) if rows else ["No control fitted."]
    c.lines += ["", f"The gentlest rung: {GENTLEST_RULE}. Mean n_m at the smallest p over that range: " + ", ".join(
        f"{r.replace('=', ' = ')} {v:.3f}" for r, v in score.items() if np.isfinite(v))
        + f"; read: {best.replace('=', ' = ') if best else 'none (no rung passes its controls)'}."]
    dz0 = {}
    if best is not None:
        for k, mu in enumerate(mus):
            if mu == 0 or mu >= 1000:
                continue
            dz0[float(mu)] = {n: (float(g["limit_low"].sel(protocol=best).values[j, k]),
                                  float(g["limit_high"].sel(protocol=best).values[j, k])) for j, n in enumerate(ns)}
        c.lines += ["", f"dz0 at the rung {best.replace('=', ' = ')}: " + "; ".join(
            f"mu = {m:g}: " + ", ".join(f"N = {n} [{lo:.3f}, {hi:.3f}]" for n, (lo, hi) in v.items()) for m, v in dz0.items())]
    return controls, best, dz0


def n_m_modes(ds) -> dict:
    """{(i, j): (two modes, n_low, n_high, dBIC, p-value)} of n_m over the converged seeds of
    every (mu, p) with >= 4 of them: fricjam.studies.verdicts.two_modes (>= 2 seeds a mode, a gap wider
    than either mode's range and than 1/N') and the dataset's dBIC > 0 with p < 0.05."""
    out = {}
    for i, j in np.ndindex(ds["n_m_bimodal_dbic"].shape):
        x = _seeds_of(ds, "n_m", i, j)
        if np.isfinite(x).sum() < 4:
            continue
        npr = _seeds_of(ds, "n_nonrattlers", i, j)
        ok, lo, hi = V.two_modes(list(x), 1.0 / max(float(np.nanmax(npr)), 1.0))
        dbic, pv = float(ds["n_m_bimodal_dbic"].values[i, j]), float(ds["n_m_bimodal_pvalue"].values[i, j])
        out[(i, j)] = (bool(ok and dbic > 0 and pv < 0.05), lo, hi, dbic, pv)
    return out


def claim_pressure(src: Sources) -> Claim:
    """2. Higher pressures: higher z and a range of p with a bimodal n_m."""
    c = Claim(2, "Higher pressure gives higher z, and a range of p where n_m is bimodal",
              "For larger pressures, packings attain higher contact numbers, and we find a range of "
              "pressures where the distribution of n_m is bimodal (see e.g. the configurations for "
              "(mu = 0.001, p = 2.4e-4))", "Simulation method",
              "z(largest p) - z(smallest p) per mu (+- SE), and the modes of n_m at every (mu, p) "
              "with their count of pressures per mu. Rule: " + RULES["pressure"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    ds = src.default
    mus, ps = _grid(src)
    rows, rise = [], []
    for i, mu in enumerate(mus):
        lo, hi = (_mean_se(_seeds_of(ds, "z", i, j)) for j in (0, len(ps) - 1))
        d, e = hi[0] - lo[0], float(np.hypot(lo[1], hi[1]))
        rise.append((d, e) if len(ps) > 1 else (np.nan, np.nan))
        rows.append((f"{mu:g}", _pm(*lo), _pm(*hi), _pm(d, e)))
    c.lines = _table(("mu", f"z at p = {ps[0]:.3g}", f"z at p = {ps[-1]:.3g}", "difference"), rows)
    modes = n_m_modes(ds)
    per_mu = {mu: [modes[(i, j)][0] for j in range(len(ps)) if (i, j) in modes] for i, mu in enumerate(mus)}
    two = [(i, j) for (i, j), m in modes.items() if m[0]]
    c.lines += ["", "Points with two modes of n_m (the rule's test):", ""]
    c.lines += _table(("mu", "p", "seeds low / high", "low: n_m", "high: n_m", "dBIC", "p-value"),
                      [(f"{mus[i]:g}", f"{ps[j]:.3g}", f"{modes[(i, j)][1]} / {modes[(i, j)][2]}",
                        _pm(*_mean_se(np.sort(_seeds_of(ds, 'n_m', i, j))[:modes[(i, j)][1]])),
                        _pm(*_mean_se(np.sort(_seeds_of(ds, 'n_m', i, j))[modes[(i, j)][1]:])),
                        f"{modes[(i, j)][3]:.1f}", f"{modes[(i, j)][4]:.3f}") for i, j in two]) if two else ["none"]
    looser = [(i, j) for (i, j), m in modes.items() if not m[0] and m[3] > 0 and m[4] < 0.05]
    if looser:
        c.lines += ["", "Two modes by dBIC and p-value alone, but not by the rule (a mode of fewer than 2 seeds, or "
                    "a gap not wider than the modes): " + "; ".join(
                        f"mu = {mus[i]:g}, p = {ps[j]:.3g} ({modes[(i, j)][1]} / {modes[(i, j)][2]})"
                        for i, j in looser) + "."]
    c.lines += ["", "Pressures with two modes per mu: " + ", ".join(
        f"{mu:g}: {sum(v)} of {len(v)}" for mu, v in per_mu.items()) + "."]
    _decide(c, V.rule_pressure(rise, per_mu))
    c.key = (f"z rises by 2 SE at {sum(_beyond(d, e) for d, e in rise)} of {len(mus)} mu; two modes at "
             f"{len(two)} (mu, p): " + (", ".join(f"({mus[i]:g}, {ps[j]:.3g})" for i, j in two) or "none"))
    c.sources = [f"{src.root}/dataset.nc"]
    return _as_n_grows(c, src, _pressure_numbers)


def claim_damping(src: Sources) -> Claim:
    """3. Higher viscous damping gives larger n_m."""
    c = Claim(3, "Stronger viscous damping gives larger n_m",
              "packings prepared with higher viscous damping have larger n_m", "Conclusion",
              "d n_m / d log10 gamma between protocols that differ only in the drag gamma_g, or only "
              "in the contact dashpots gamma_n = gamma_t (fricjam.studies.preparation_findings.family_slopes; means +- "
              "SE over seeds), and where n_m switches, the damping of the switch. Rule: " + RULES["damping"])
    if src.preparation is not None:
        table, origin = src.preparation, f"{src.root}/preparation/preparation.nc (the preparation study)"
        c.command = "snakemake -j2 --configfile configs/preparation.yaml"
    elif src.scans:
        table, origin = scan_table(src.scans, 1e-5), ", ".join(src.scans) + " (protocol scans, RESULTS §26)"
        c.command = ("python benchmarks/protocol_scan.py --n N ... --eps-f 1e-5 --out "
                     "data/scans/fixed_damping_scan_N{256,1000}.jsonl (the commands of RESULTS §26.2)")
    else:
        return _missing(c, "snakemake -j2 --configfile configs/preparation.yaml", "the preparation study")

    rows, switches = [], []
    families = damping_families(table)
    for n in table["N"].values:
        rows += [(int(n), *r) for r in family_slopes(table, int(n))]
    for n, f, mu, p, _, _ in rows:
        key, names = families[f]
        sw = damping_switch(table, mu, p, n, names, key)
        if np.isfinite(sw[0]):
            switches.append((n, f, f"{mu:g}", f"{p:.3g}", f"{sw[0]:.3g}", f"{sw[1]:.3g} - {sw[2]:.3g}",
                             f"{np.log10(sw[2] / sw[1]):.2f}"))
    pos = [r for r in rows if _beyond(r[4], r[5])]
    neg = [r for r in rows if _beyond(-r[4], r[5])]
    c.lines = _table(("N", "damping family", "mu", "p", "d n_m / d log10 gamma"),
                     [(n, f, f"{mu:g}", f"{p:.3g}", _pm(d, e)) for n, f, mu, p, d, e in rows])
    c.lines += ["", f"Source: {origin}. {len(pos)} of {len(rows)} points > 0 by 2 SE, {len(neg)} < 0 by 2 SE. "
                "A slope summarises a switch where n_m jumps between two dampings (its error does not "
                "include the misfit of a line to a step): where n_m crosses half its largest value along "
                "a family, the damping of the crossing (linear in log10 gamma between the bracketing "
                "dampings, which bound the switch's width):", ""]
    c.lines += _table(("N", "damping family", "mu", "p", "switch at gamma", "between", "width (decades), at most"),
                      switches) if switches else ["no family crosses half its largest n_m"]
    _decide(c, V.rule_damping([(r[4], r[5]) for r in rows]))
    big = max(pos, key=lambda r: r[4] / r[5]) if pos else None
    c.key = (f"{len(pos)} of {len(rows)} points > 0 by 2 SE, {len(neg)} < 0"
             + (f"; most significant {big[4]:.2f} ± {big[5]:.2f} at mu = {big[2]:g}, p = {big[3]:.3g}, N = {big[0]}" if big else ""))
    if neg:
        c.lines += ["", "Caveat: n_m falls with the damping at " + "; ".join(
            f"N = {r[0]}, {r[1]}, mu = {r[2]:g}, p = {r[3]:.3g}" for r in neg) + "."]
    c.sources = [origin]
    return c


def mu_limit(samples) -> float:
    """n0 of n_m = n0 - A mu^beta through the means m0, m1, m2 of three samples at ascending mu
    one step in log10 mu apart, exactly: the steps d1 = m0 - m1, d2 = m1 - m2 have the ratio
    r = d1 / d2 = 10^(-beta step), so n0 = m0 + d1 r / (1 - r) (their geometric series summed
    to mu -> 0); NaN unless 0 < r < 1 (beta > 0)."""
    m0, m1, m2 = (float(np.mean(s)) for s in samples)
    d1, d2 = m0 - m1, m1 - m2
    if d2 == 0 or not 0 < d1 / d2 < 1:
        return float("nan")
    r = d1 / d2
    return m0 + d1 * r / (1 - r)


def _mu_limit_se(samples, n_boot=400, seed=0):
    rng = np.random.default_rng(seed)
    draws = [mu_limit([s[rng.integers(0, s.size, s.size)] for s in samples]) for _ in range(n_boot)]
    draws = np.asarray(draws)
    draws = draws[np.isfinite(draws)]
    return float(np.std(draws, ddof=1)) if draws.size > n_boot // 2 else float("nan")


def claim_limits(src: Sources) -> Claim:
    """4. mu -> 0: n_m -> 1; mu -> infinity: z -> 3."""
    c = Claim(4, "mu -> 0 gives n_m -> 1, mu -> infinity gives z -> 3",
              "In the limit mu -> 0, we observe that n_m -> 1 (every other contact is fully "
              "mobilized)", "Nature of the low-energy displacements",
              "at the smallest p: n_m at the smallest mu, and its mu -> 0 limit n0 through the three "
              "smallest mu (n_m = n0 - A mu^beta, exact, SE from a bootstrap over seeds); z at the "
              "largest mu, and z - 3 there as p -> 0 (claim 1's alpha at that mu; n_m = 0 there, so "
              "dz = z - 3); n0's 95 % interval is n0 +- 1.96 SE. Rule: " + RULES["limits"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    ds = src.default
    mus, ps = _grid(src)
    nm = [_seeds_of(ds, "n_m", i, 0) for i in range(len(mus))]
    steps = np.diff(np.log10(mus[:3]))
    n0 = mu_limit(nm[:3]) if len(mus) >= 3 and np.allclose(steps, steps[0]) else np.nan
    n0_se = _mu_limit_se(nm[:3]) if np.isfinite(n0) else np.nan
    z = _mean_se(_seeds_of(ds, "z", len(mus) - 1, 0))
    ap = _approach_fit(src)
    al = [float(ap.sel(mu=mus[-1])[k]) for k in ("alpha", "alpha_low", "alpha_high")] if ap is not None else [np.nan] * 3
    rows = [("n_m, mu -> 0", f"{', '.join(f'{m:g}' for m in mus[:3])}",
             ", ".join(_pm(*_mean_se(x)) for x in nm[:3]), _pm(n0, n0_se), "1"),
            ("z, mu -> infinity", f"{mus[-1]:g}", _pm(*z),
             f"z - 3 ~ p^alpha, alpha = {al[0]:.3f} [{al[1]:.3f}, {al[2]:.3f}]", "3")]
    c.lines = _table(("limit", "mu", f"at p = {ps[0]:.3g}", "the limit's estimate", "paper"), rows)
    c.lines += ["", "n_m at the smallest p for every mu: " + ", ".join(f"{m:g}: {np.mean(x):.3f}" for m, x in zip(mus, nm))
                + f". Source: {src.root}/dataset.nc and the default study's classes files."]
    n_int = (n0 - 1.96 * n0_se, n0 + 1.96 * n0_se)
    _decide(c, V.rule_limits(n_int, (al[1], al[2])))
    if np.isfinite(n0):
        c.lines += ["", f"n0 = {_pm(n0, n0_se)}: 95 % interval [{n_int[0]:.3f}, {n_int[1]:.3f}] against the "
                    f"margin 1 +- {V.N_M_MARGIN} (fixed in fricjam.studies.verdicts before the numbers)."]
    c.key = f"n_m(mu -> 0) = {_pm(n0, n0_se)}; z - 3 = {z[0] - 3:.3f} at mu = {mus[-1]:g}, alpha = {al[0]:.2f}"
    c.sources = [f"{src.root}/dataset.nc", "classes files of the default study"]
    return _as_n_grows(c, src, _limits_numbers)


# ------------------------------------------------------------------------------ claims 5-7: the DOS
def _edges(src, lo=0.0):
    e = np.asarray(src.default["w_edges"].values, float)
    return e[e >= lo - 1e-12]


def _common(a, b):
    """Indices into two spectra dicts of their common seeds, in seed order."""
    common = sorted(set(a["seeds"]) & set(b["seeds"]))
    return common, [list(a["seeds"]).index(s) for s in common], [list(b["seeds"]).index(s) for s in common]


def _dist(src, ta, tb, mu, p, lo=0.0):
    """(TV distance of the seed-pooled DOS of treatments ta and tb on the same packings, SE)."""
    return _tv(src, (ta, mu), (tb, mu), p, lo)


def _dist_between(src, t, mu_a, mu_b, p, lo=0.0):
    """(TV distance between the seed-pooled DOS of treatment t at mu_a and at mu_b, both at p,
    SE by a bootstrap that draws the same seed numbers of the two independent sets)."""
    return _tv(src, (t, mu_a), (t, mu_b), p, lo)


def _tv(src, cell_a, cell_b, p, lo=0.0):
    """(TV distance of the seed-pooled DOS of two (treatment, mu) cells at p over their common
    seeds, bootstrap SE over those seeds); NaN where either spectrum is missing."""
    a, b = src.spectra(cell_a[0], cell_a[1], p), src.spectra(cell_b[0], cell_b[1], p)
    if a is None or b is None:
        return np.nan, np.nan
    _, ia, ib = _common(a, b)
    e = _edges(src, lo)
    return M.seed_bootstrap(lambda x, y: M.total_variation(a["w_grid"], x, y, e),
                            [a["counts"][ia], b["counts"][ib]])


def claim_plateau(src: Sources) -> Claim:
    """5. Near the line the slip DOS has a plateau."""
    c = Claim(5, "Near the line the DOS with slipping mobilized contacts has a plateau",
              "the vibrational density of states (DOS) of frictional discs exhibits a plateau when "
              "the generalized isostaticity line is approached", "Abstract; fig 3a-b",
              "at the smallest p, the slope s = d ln D / d ln w over 0.1 <= w <= 1 (fricjam.spectrum.measures."
              "dos_slope; 0 on a plateau, 1 for 2D Debye modes; SE from a bootstrap over seeds) per "
              "mu, at the smallest and at the largest p (the approach to the line). Rule: " + RULES["plateau"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    mus, ps = _grid(src)
    rows, key = [], {}
    for mu in mus:
        cell = []
        for t in ("slip", "elastic", "frictionless"):
            s = src.spectra(t, mu, ps[0])
            v = (M.seed_bootstrap(lambda x: M.dos_slope(s["w_grid"], x), [s["counts"]]) if s is not None
                 else (np.nan, np.nan))
            key[(t, mu)] = v
            cell.append(_pm(*v))
        rows.append((f"{mu:g}", *cell))
    fall = []
    for k, mu in enumerate(mus):
        s_hi = src.spectra("slip", mu, ps[-1])
        v = (M.seed_bootstrap(lambda x: M.dos_slope(s_hi["w_grid"], x), [s_hi["counts"]]) if s_hi is not None
             and len(ps) > 1 else (np.nan, np.nan))
        lo = key[("slip", mu)]
        fall.append((v[0] - lo[0], float(np.hypot(v[1], lo[1]))))
        rows[k] = rows[k] + (_pm(*v), _pm(*fall[-1]))
    c.lines = _table(("mu", "slip s", "elastic s", "frictionless (k_t = 0) s", f"slip s at p = {ps[-1]:.3g}",
                      "slip s there - here"), rows)
    gap = (key[("elastic", mus[0])][0] - key[("slip", mus[0])][0],
           float(np.hypot(key[("elastic", mus[0])][1], key[("slip", mus[0])][1])))
    c.lines += ["", f"At mu = {mus[0]:g}: elastic s - slip s = {_pm(*gap)}. Source: the default study's modes "
                f"files at p = {ps[0]:.3g} ({src.tree}/modes/<treatment>/...)."]
    if not np.isfinite(key[("slip", mus[0])][0]):
        return _missing(c, DEFAULT_CMD, "the slip spectra of the default study")
    _decide(c, V.rule_plateau([key[("slip", m)][0] for m in mus], fall, gap))
    sl = [key[("slip", m)][0] for m in mus]
    c.key = f"slip s = {min(sl):.2f} to {max(sl):.2f} over mu; elastic - slip at mu = {mus[0]:g}: {_pm(*gap, '.2f')}"
    c.sources = ["modes files (slip, elastic, frictionless) at the smallest p"]
    return c


def claim_mu_zero(src: Sources) -> Claim:
    """6. Elastic mobilized contacts make mu -> 0 singular; slipping ones make it smooth."""
    c = Claim(6, "The limit mu -> 0 is singular with elastic mobilized contacts, smooth with slip",
              "the frictionless limit mu -> 0, which appears singular when fully mobilized contacts "
              "are treated elastically, becomes smooth when fully mobilized contacts are allowed to "
              "slip", "Abstract",
              "at the smallest p, total-variation distances (fricjam.spectrum.measures.total_variation, 0: the "
              "same DOS, 1: disjoint; SE from a bootstrap over seeds): between the slip DOS of "
              "consecutive mu (the slip DOS converges as mu -> 0 where the distance between the two "
              "smallest mu is below that of the next pair), and of the slip and elastic DOS from the "
              "k_t = 0 DOS of the same packings. Rule: " + RULES["mu_zero"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    mus, ps = _grid(src)
    d = {(t, mu): _dist(src, t, "frictionless", mu, ps[0]) for t in ("slip", "elastic") for mu in mus}
    if not np.isfinite(d[("slip", mus[0])][0]):
        return _missing(c, DEFAULT_CMD, "the frictionless-treatment spectra (target claims)")
    c.lines = _table(("mu", "slip to frictionless", "elastic to frictionless"),
                     [(f"{mu:g}", _pm(*d[("slip", mu)]), _pm(*d[("elastic", mu)])) for mu in mus])
    m0 = mus[0]
    m1 = min(mus, key=lambda m: abs(np.log10(m / 0.1)))
    sep = (d[("elastic", m0)][0] - d[("slip", m0)][0], float(np.hypot(d[("elastic", m0)][1], d[("slip", m0)][1])))
    fall = (d[("slip", m1)][0] - d[("slip", m0)][0], float(np.hypot(d[("slip", m1)][1], d[("slip", m0)][1])))
    c.lines += ["", f"At mu = {m0:g}: elastic - slip = {_pm(*sep)}; slip distance at mu = {m1:g} minus at "
                f"{m0:g} = {_pm(*fall)}. The frictionless DOS is the k_t = 0 dynamical matrix of the same "
                "packings (their spins are zero modes, outside the DOS), not packings made at mu = 0."]
    steps = {t: [_dist_between(src, t, a, b, ps[0]) for a, b in zip(mus[:3], mus[1:3])] for t in ("slip", "elastic")}
    step = {t: ((v[1][0] - v[0][0], float(np.hypot(v[0][1], v[1][1]))) if len(v) == 2 else (np.nan, np.nan))
            for t, v in steps.items()}
    if len(mus) >= 3:
        c.lines += ["", f"Between consecutive mu at p = {ps[0]:.3g}:", ""]
        c.lines += _table(("DOS", f"mu {mus[0]:g} to {mus[1]:g}", f"mu {mus[1]:g} to {mus[2]:g}", "difference"),
                          [(t, _pm(*steps[t][0]), _pm(*steps[t][1]), _pm(*step[t])) for t in ("slip", "elastic")])
    c.lines += ["", "The paper's remark that the slip DOS as mu -> 0 stays noticeably different from that of "
                "packings made at mu = 0 needs packings prepared at mu = 0 exactly, which no study here makes: "
                "not tested here."]
    _decide(c, V.rule_mu_zero(step["slip"], sep))
    c.key = (f"slip DOS between the smallest mu {_pm(*steps['slip'][0])}, next pair {_pm(*steps['slip'][1])}; "
             f"at mu = {m0:g} to k_t = 0: slip {_pm(*d[('slip', m0)])}, elastic {_pm(*d[('elastic', m0)])}"
             if len(mus) >= 3 else f"at mu = {m0:g}: slip {_pm(*d[('slip', m0)])}, elastic {_pm(*d[('elastic', m0)])}")
    c.sources = ["modes files (slip, elastic, frictionless) at the smallest p"]
    return c


def claim_kt_zero(src: Sources) -> Claim:
    """7. k_t -> 0 recovers the frictionless DOS with N' zero-frequency rotations."""
    c = Claim(7, "k_t -> 0 recovers the frictionless DOS, with the N trivial rotations at w = 0",
              "when one takes the limit k_t -> 0 in the dynamical matrix, one recovers the frictionless "
              "DOS, with a delta-function of weight N due to trivial rotational modes", "fig 3d",
              f"at the smallest mu and p, with k_t = s^2 k_n (s of fig 3d): the modes below w = {W_CUT} "
              "(zero and negative modes included) against N' + those of the frictionless treatment "
              "(k_t = 0: N' spins + 2 translations exactly), and the distance of the DOS above "
              f"w = {W_CUT} from the frictionless one against slip's. Rule: " + RULES["kt_zero"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    mus, ps = _grid(src)
    mu, p = mus[0], ps[0]
    soft, fl = src.spectra("soft", mu, p), src.spectra("frictionless", mu, p)
    if soft is None or fl is None:
        return _missing(c, DEFAULT_CMD, "the soft and frictionless spectra at the smallest mu and p")

    def low(sp):
        return np.array([M.count_at(sp["w_grid"], sp["counts"][k], W_CUT, sp["n_zero"][k] + sp["n_negative"][k])
                         for k in range(len(sp["seeds"]))])

    common, i_s, i_f = _common(soft, fl)
    ls, lf, npr = low(soft)[i_s], low(fl)[i_f], fl["n_prime"][i_f]
    spins = fl["n_zero"][i_f] + fl["n_negative"][i_f] - 2
    dev = (ls - lf) / npr
    ds_soft, ds_slip = _dist(src, "soft", "frictionless", mu, p, W_CUT), _dist(src, "slip", "frictionless", mu, p, W_CUT)
    c.lines = _table(("seed", "N'", "frictionless zero + negative modes - 2", f"soft modes below w = {W_CUT}",
                      f"frictionless modes below w = {W_CUT}", "difference / N'"),
                     [(int(s), int(npr[k]), int(spins[k]), int(ls[k]), int(lf[k]), f"{dev[k]:+.4f}")
                      for k, s in enumerate(common)])
    c.lines += ["", f"DOS above w = {W_CUT}, distance from the frictionless one: soft {_pm(*ds_soft)}, "
                f"slip {_pm(*ds_slip)} (mu = {mu:g}, p = {p:.3g}). One s only (fig 3d's); the limit "
                "s -> 0 itself is not taken."]
    gap = (ds_slip[0] - ds_soft[0], float(np.hypot(ds_slip[1], ds_soft[1])))
    counts_ok = bool(np.all(np.abs(dev) <= 0.01))
    _decide(c, V.rule_kt_zero(counts_ok, gap))
    c.key = (f"soft - frictionless modes below w = {W_CUT}: {np.mean(dev):+.4f} N' (mean); "
             f"DOS distance soft {ds_soft[0]:.3f}, slip {ds_slip[0]:.3f}")
    c.sources = ["modes files (soft, frictionless, slip) at the smallest mu and p"]
    return c


# ------------------------------------------------------------------------------ claim 8: the law
H_FACTORS = (1.0, 0.5)
# w*, resolution, counting error and flag of one packing at the study's h, as the dataset holds them
PACKING_W_VARS = ("omega_star_packing_raw", "omega_star_packing_resolution", "omega_star_packing_error",
                  "omega_star_packing_resolved")


def packing_w_stars(src: Sources, h: float):
    """Per converged packing with a slip spectrum: dict of arrays dz, sigma_dz, mu, p and, per
    bandwidth factor f in H_FACTORS, w*, its resolution, counting error and flag at f h: at h
    the dataset's own (fricjam.studies.dataset.per_packing, the same estimator), at h/2 from the modes
    file's counts."""
    ds = src.default
    mus, ps = _grid(src)
    out = {k: [] for k in ("dz", "sigma_dz", "mu", "p")}
    for f in H_FACTORS:
        out.update({(f, k): [] for k in ("w", "limit", "error", "flag")})
    for i, mu in enumerate(mus):
        for j, p in enumerate(ps):
            sp = src.spectra("slip", mu, p)
            if sp is None:
                continue
            for k, s in enumerate(sp["seeds"].astype(int)):
                out["dz"].append(float(ds["dz"].values[i, j, s]))
                out["sigma_dz"].append(float(ds["dz_error"].values[i, j, s]))
                out["mu"].append(mu)
                out["p"].append(p)
                at = {1.0: [float(ds[v].values[i, j, s]) for v in PACKING_W_VARS],
                      0.5: packing_w_star(sp["w_grid"], sp["counts"][k], sp["lowest"][k], 0.5 * h, seed=s)}
                for f in H_FACTORS:
                    for name, v in zip(("w", "limit", "error", "flag"), at[f]):
                        out[(f, name)].append(v)
    return {k: np.asarray(v, float) for k, v in out.items()}


def estimator_sets(pw: dict) -> dict:
    """The per-packing w* of each estimator: {name: (w, resolved, limit, sigma_w)} at h, h/2
    and extrapolated to h -> 0 (2 w*(h/2) - w*(h), resolved where both are, its error the
    two counting errors combined, its limit the h/2 resolution)."""
    out = {}
    for f, name in zip(H_FACTORS, ("h", "h/2")):
        out[name] = (pw[(f, "w")], pw[(f, "flag")] == 1, pw[(f, "limit")], pw[(f, "error")])
    both = (pw[(1.0, "flag")] == 1) & (pw[(0.5, "flag")] == 1)
    w0 = M.extrapolated_w_star(pw[(1.0, "w")], pw[(0.5, "w")])
    err = np.hypot(2 * pw[(0.5, "error")], pw[(1.0, "error")])
    out["h -> 0"] = (w0, both & (w0 > pw[(0.5, "limit")]), pw[(0.5, "limit")], err)
    return out


def estimator_fits(pw: dict, n_boot: int = 200) -> list[dict]:
    """The law's fit for every estimator x {censored, resolved only} x {weighted, unweighted}
    (fricjam.studies.linearity.linearity_report; unweighted: zero measurement errors, so every
    packing weighs the same and only the intrinsic scatter is fitted)."""
    rows = []
    for name, (w, res, lim, sw) in estimator_sets(pw).items():
        for cens in (True, False):
            sel = np.isfinite(pw["dz"]) & (np.isfinite(lim) | res)
            if not cens:
                sel &= res
            for weighted in (True, False):
                sx = pw["sigma_dz"] if weighted else np.zeros_like(pw["dz"])
                sy = sw if weighted else np.zeros_like(w)
                r = linearity_report(pw["dz"][sel], w[sel], res[sel].astype(int), lim[sel], sx[sel], sy[sel],
                                     pw["mu"][sel], pw["p"][sel], n_boot=n_boot)
                rows.append(dict(r, estimator=name, censored=cens, weighted=weighted))
    return rows


def synthetic_bias(h: float, edges, onsets=(0.05, 0.1, 0.2, 0.4), n_modes=(3000, 100000)) -> list[tuple]:
    """The w* estimator's error on spectra with a known crossing (fricjam.spectrum.measures.synthetic_counts):
    (shape, n_modes, w0, true w*, error at h, at h/2, extrapolated)."""
    g = count_grid(edges, h)
    out = []
    for shape in ("flat", "linear"):
        for n in n_modes:
            for w0 in onsets:
                cts = M.synthetic_counts(g, w0, shape, n)
                a, b = omega_star_counts(g, cts, h), omega_star_counts(g, cts, h / 2)
                t = M.true_w_star(w0, shape)
                out.append((shape, n, w0, t, a - t, b - t, float(M.extrapolated_w_star(a, b)) - t))
    return out


def _interval(r, k):
    return f"{r[k]:.3f} [{r[k + '_low']:.3f}, {r[k + '_high']:.3f}]"


def _contains0(r, k):
    return bool(np.isfinite(r[k + "_low"]) and r[k + "_low"] <= 0 <= r[k + "_high"])


def claim_law(src: Sources, n_boot: int = 200) -> Claim:
    """8. w* = a dz (b = 0), in spite of the change of n_m, whatever the estimator."""
    c = Claim(8, "w* is linear in dz = z - 3 - n_m, through the origin, in spite of the change of n_m",
              "The relation is linear, in spite of the change of the mu-n_m-relation at larger pressures",
              "fig 2a",
              "the censored per-packing fit w* = a dz + b [+ c dz^2] with residual slopes in log10 mu and "
              "log10 p (fricjam.studies.linearity) for w* at the bandwidth h, at h/2 and extrapolated to h -> 0, "
              "each censored (upper limits kept) and resolved-only, weighted (measurement errors) and "
              "unweighted, and the two populations of n_m at one (mu, p); the estimator's own bias is "
              "measured on spectra with a known crossing. Rule: " + RULES["law"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    ds = src.default
    h = float(ds.attrs["omega_star_bandwidth"])
    pw = packing_w_stars(src, h)
    if pw["dz"].size == 0:
        return _missing(c, DEFAULT_CMD, "the slip spectra of the default study")
    fits = estimator_fits(pw, n_boot)
    rows, bad = [], []
    for r in fits:
        label = f"{r['estimator']}, {'censored' if r['censored'] else 'resolved only'}, " \
                f"{'weighted' if r['weighted'] else 'unweighted'}"
        good = r["slope_low"] > 0 and _contains0(r, "intercept") and _contains0(r, "quadratic")
        if not good:
            bad.append(label)
        rows.append((label, f"{r['n_resolved']} + {r['n_upper_limits']}", _interval(r, "slope"),
                     _interval(r, "intercept"), _interval(r, "quadratic"), _interval(r, "p_slope"),
                     "yes" if good else "no"))
    c.lines = [f"Bandwidth h = {h:g} (the study's); packings: resolved + upper limits. Intervals: 95 % "
               f"bootstrap over packings ({n_boot} resamples).", ""]
    c.lines += _table(("estimator", "packings", "a", "b", "c (dz^2)", "residual slope in log10 p",
                       "a > 0, b and c contain 0"), rows)
    bias = synthetic_bias(h, _edges(src))
    c.lines += ["", "The estimator on spectra with a known crossing (zero below w0, flat or linear above; "
                "fricjam.spectrum.measures.synthetic_counts): error of w* (estimate - truth):", ""]
    c.lines += _table(("DOS above w0", "modes", "w0", "true w*", "at h", "at h/2", "extrapolated"),
                      [(s, n, f"{w0:g}", f"{t:.3f}", f"{a:+.4f}", f"{b:+.4f}", f"{x:+.4f}") for s, n, w0, t, a, b, x in bias])
    c.lines += ["", _bias_sentence(bias, h)]
    c.lines += [""] + _law_summary(fits, bias, h)
    c.lines += [""] + _law_populations(ds)
    fs_fits = _fs_fits(src)
    c.lines += [""] + _law_finite_size(fs_fits)
    primary = next(r for r in fits if r["estimator"] == "h" and r["censored"] and r["weighted"])
    others = [r for r in fits if r is not primary]

    pops = [(r["dw_observed"], r["dw_observed_se"], r["dw_law"], r["dw_z_only"]) for r in across_populations(ds)]
    _decide(c, V.rule_law(primary, others, pops))
    res = pw[(1.0, "flag")] == 1
    if res.any():
        lo_dz = float(np.nanmin(pw["dz"][res]))
        c.lines += ["", f"w* is resolved (above max(h, the lowest mode)) in {int(res.sum())} of {res.size} packings, "
                    f"at dz >= {lo_dz:.3f}; the law is not tested below dz = {lo_dz:.3f}, where every packing's w* "
                    "is an upper limit."]
    c.lines += ["", f"The primary estimator (h, censored, weighted): a = {_interval(primary, 'slope')}, b = "
                f"{_interval(primary, 'intercept')}, c = {_interval(primary, 'quadratic')}, residual slope in "
                f"log10 mu {_interval(primary, 'mu_slope')}, in log10 p {_interval(primary, 'p_slope')}."]
    a_, b_ = ([r[k] for r in fits] for k in ("slope", "intercept"))
    c.key = (f"a = {min(a_):.3f} to {max(a_):.3f}, b = {min(b_):+.3f} to {max(b_):+.3f} over {len(fits)} "
             f"estimators; {len(fits) - len(bad)} of {len(fits)} find a line through 0")
    if bad:
        c.lines += ["", "Estimators that do not find a line through the origin: " + "; ".join(bad) + "."]
    c.sources = [f"{src.root}/dataset.nc", "slip modes files of every packing"]
    return _as_n_grows(c, src, _law_numbers(fs_fits))


def _bias_sentence(bias, h) -> str:
    """What the synthetic spectra say of the estimator's bias, from their numbers: its size at h
    in units of h, and how much of it the extrapolation h -> 0 removes."""
    flat = [r for r in bias if r[0] == "flat"]
    at_h, after = float(np.mean([r[4] for r in flat])), float(np.mean([r[6] for r in flat]))
    spread = float(np.std([r[4] / h for r in flat]))
    kept = abs(after) / abs(at_h) if at_h else np.nan
    how = ("removes most of it" if kept < 0.25 else "removes part of it" if kept < 0.75 else "does not remove it")
    return (f"A flat onset is found {at_h:+.4f} (= {at_h / h:+.2f} h, spread {spread:.2f} h over the onsets and "
            f"mode counts) off at h and {after:+.4f} after extrapolation: the extrapolation {how} "
            f"({kept:.0%} of it left). A linear onset is found "
            f"{float(np.mean([r[4] for r in bias if r[0] == 'linear'])):+.4f} off at h.")


def _law_summary(fits, bias, h) -> list[str]:
    """The estimators' spread of a, b, c; b at each bandwidth beside the sharp-onset bias
    there; how many fits exclude c = 0, weighted and unweighted."""
    def span(k):
        v = [r[k] for r in fits if np.isfinite(r[k])]
        return f"{min(v):+.3f} to {max(v):+.3f}" if v else "-"

    flat = np.mean([r[4] for r in bias if r[0] == "flat"]), np.mean([r[5] for r in bias if r[0] == "flat"])
    b = {e: ", ".join(f"{r['intercept']:+.4f}" for r in fits if r["estimator"] == e) for e in ("h", "h/2", "h -> 0")}
    curved = {w: sum(1 for r in fits if r["weighted"] == w and not _contains0(r, "quadratic")) for w in (True, False)}
    n_w = sum(1 for r in fits if r["weighted"])
    return [f"Across the {len(fits)} estimators a runs {span('slope')}, b {span('intercept')}, c {span('quadratic')}. "
            f"b (in the table's order) at h: {b['h']}, beside the sharp-onset bias at h, {flat[0]:+.4f}; at h/2: "
            f"{b['h/2']}, beside {flat[1]:+.4f}; extrapolated: {b['h -> 0']}. c excludes 0 in {curved[True]} of "
            f"{n_w} weighted and {curved[False]} of {len(fits) - n_w} unweighted fits."]


def _law_populations(ds) -> list[str]:
    rows = across_populations(ds)
    if not rows:
        return ["No (mu, p) of the default study has two populations of n_m; the bimodal-point test is not made."]
    out = ["Where n_m has two populations (fricjam.studies.linearity.across_populations): w*(low n_m) - w*(high n_m) "
           "observed, against the law's a (dz_low - dz_high) and against w* following z alone:", ""]
    out += _table(("mu", "p", "observed", "law", "z only", "chi^2 law", "chi^2 z only"),
                  [(f"{r['mu']:g}", f"{r['p']:.3g}", _pm(r["dw_observed"], r["dw_observed_se"], ".4f"),
                    f"{r['dw_law']:.4f}", f"{r['dw_z_only']:.4f}", f"{r['chi2_law']:.1f}", f"{r['chi2_z']:.1f}")
                   for r in rows])
    return out


def _fs_fits(src) -> dict:
    """{label: fit} of the finite-size study's censored fits (all N, N >= 1000, each N), {} without it."""
    return dict(censored_fits(src.finite_size)) if src.finite_size else {}


def _law_finite_size(fits: dict) -> list[str]:
    if not fits:
        return ["The finite-size study (`snakemake -j2 --configfile configs/finite_size.yaml`) has not run "
                "here: the fits at N = 256 ... 16000 are not on this page."]
    out = ["The finite-size study's censored fits (results/finite_size):", ""]
    out += _table(("packings", "a", "b", "c"),
                  [(k, _interval(f, "slope"), _interval(f, "intercept"), _interval(f, "quadratic"))
                   for k, f in fits.items()])
    return out


# ------------------------------------------------------------------------------ claims 9-11: modes
def _per_mu_shapes(src, p, key):
    """Per mu: (mean over seeds of the per-packing mean over its modes of `key`, SE, seeds)."""
    out = {}
    for mu in _grid(src)[0]:
        vals = [np.asarray([m[key] for m in rows], float) for _, rows in src.shapes(mu, p)]
        vals = [v[np.isfinite(v)].mean() if np.isfinite(v).any() else np.nan for v in vals]
        out[mu] = (*_mean_se(vals), len(vals))
    return out


def claim_sliding(src: Sources) -> Claim:
    """9. Low-energy modes roll at non-mobilized contacts and slide at mobilized ones."""
    c = Claim(9, "In the low modes, non-mobilized contacts roll and mobilized contacts slide",
              "rolling without sliding for contacts with m != 1, and tangential sliding at contacts "
              "with m = 1", "Introduction; fig 4",
              "over every packing at the smallest p and its stored lowest modes (fig 4's count): the "
              "share of the contacts' squared slip delta t at mobilized contacts against the share of "
              "contacts that are mobilized, and the rms slip at non-mobilized over mobilized contacts "
              "(fricjam.spectrum.measures.contact_sliding; mean over modes, then over seeds +- SE). Rule: "
              + RULES["sliding"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    mus, ps = _grid(src)
    share, mob, ratio = (_per_mu_shapes(src, ps[0], k) for k in ("share", "mobilized_share", "rms_ratio"))
    if not any(v[2] for v in share.values()):
        return _missing(c, DEFAULT_CMD, "the eigenvectors at the smallest p (target claims)")
    ds = src.default
    rows, ok = [], []
    for i, mu in enumerate(mus):
        nm = float(np.nanmean(_seeds_of(ds, "n_m", i, 0)))
        d = (share[mu][0] - mob[mu][0], float(np.hypot(share[mu][1], mob[mu][1])))
        if nm > 0.05:
            ok.append((*d, 1 - ratio[mu][0], ratio[mu][1]))
        rows.append((f"{mu:g}", f"{nm:.3f}", share[mu][2], _pm(*share[mu][:2]), _pm(*mob[mu][:2]), _pm(*ratio[mu][:2])))
    c.lines = _table(("mu", "n_m", "packings", "slip share at mobilized", "mobilized share of contacts",
                      "rms slip non-mobilized / mobilized"), rows)
    k = int(src.settings.get("config", {}).get("figures", {}).get("fig4", {}).get("vectors", 6))
    c.lines += ["", f"Source: the {k} lowest non-trivial modes of each packing at p = {ps[0]:.3g} "
                f"({src.tree}/vectors/slip/...)."]
    _decide(c, V.rule_sliding(ok))
    m0 = mus[0]
    c.key = (f"mu = {m0:g}: {_pm(*share[m0][:2], '.2f')} of the slip at the {_pm(*mob[m0][:2], '.2f')} "
             f"mobilized; rms ratio {_pm(*ratio[m0][:2])}")
    c.sources = ["vectors, packings and classes files at the smallest p"]
    return c


FLOPPY_SEEDS = 2  # claim 10: packings per mu (the first seeds) whose slip matrix is doctored


def doctored(src: Sources) -> list[tuple]:
    """(mu, seed, dz', N', zero + negative modes, free spins) of fricjam.studies.counting.packing_rows
    for the first FLOPPY_SEEDS converged packings of every mu at the smallest p."""
    if "doctored" not in src._cache:
        mus, ps = _grid(src)
        eps_m = float(src.settings.get("config", {}).get("classify", {}).get("eps_m", 1e-6))
        rows = []
        for mu in mus:
            done = 0
            for s in src.seeds:
                f, g = src.path("packings", mu, ps[0], s), src.path("classes", mu, ps[0], s)
                if done >= FLOPPY_SEEDS or not (os.path.exists(f) and os.path.exists(g)):
                    continue
                got = packing_rows(f, g, seed=s, eps_m=eps_m)
                rows += [(mu, s, *r) for r in got]
                done += bool(got)
        src._cache["doctored"] = rows
    return src._cache["doctored"]


def claim_floppy(src: Sources) -> Claim:
    """10. Floppy modes appear at generalized isostaticity (Maxwell counting)."""
    c = Claim(10, "Floppy modes arise at generalized isostaticity z = 3 + n_m",
              "the number of constraints of the motion is exactly equal to the number of degrees of "
              "freedom only if z = z_iso^m = 3 + n_m --- floppy modes arise at generalized isostaticity",
              "Nature of the low-energy displacements",
              "no stable packing reaches dz <= 0, so the counting is tested on doctored networks "
              f"(fricjam.studies.counting): in {FLOPPY_SEEDS} packings per mu at the smallest p, a random share of "
              "the sticking contacts is treated as sliding (k_t = 0), to dz = "
              + ", ".join(f"{t:+g}" for t in TARGETS) + ", and the zero and negative modes of each slip "
              "matrix (dense) are set against Maxwell's bound -N' dz. Rule: " + RULES["floppy"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    ds = src.default
    rows = doctored(src)
    if not rows:
        return _missing(c, DEFAULT_CMD, "the packings and classes files at the smallest p")
    _decide(c, V.rule_floppy([r[2:] for r in rows]))
    table = []
    for t in TARGETS:
        near = [r for r in rows if abs(r[2] - t) < 0.5 * 0.05]
        if not near:
            continue
        npr = np.array([r[3] for r in near], float)
        modes = np.array([r[4] for r in near], float)
        free = np.array([r[5] for r in near], float)
        bound = -npr * np.array([r[2] for r in near])
        table.append((f"{t:+g}", len(near), f"{np.mean(modes / npr):.4f}", f"{np.mean(bound / npr):+.4f}",
                      f"{np.min(modes - bound):+.0f}", f"{np.max((modes - 2 - free) / npr):.4f}"))
    c.lines = [f"{len(rows)} doctored slip matrices of {len({(r[0], r[1]) for r in rows})} packings "
               f"(N = {src.n}, p = {_grid(src)[1][0]:.3g}); per target dz:", ""]
    c.lines += _table(("dz", "matrices", "zero + negative modes / N'", "bound -dz", "smallest count - bound",
                       "largest floppy beyond translations and free spins / N'"), table)
    s = ds.sel(treatment="slip")
    ok = (ds["converged"].values == 1) & np.isfinite(s["n_zero"].values)
    extra = (s["n_zero"] + s["n_negative"] - 2 - s["n_free_rotations"]).values[ok]
    c.lines += ["", f"The undoctored packings (slip treatment, {int(ok.sum())} packings, dz >= "
                f"{float(np.nanmin(ds['dz'].values[ok])):.3f}): {int(np.sum(extra > 0))} have floppy modes beyond the "
                f"translations and free spins (at most {int(extra.max())})."]
    right = [r for r in rows if r[2] > 0 and r[4] - 2 - r[5] > 0]
    if right:
        c.lines += ["", f"{len(right)} doctored matrices at dz > 0 have floppy modes: Maxwell's count is global, "
                    "and a random choice of sliding contacts leaves regions with fewer constraints than degrees "
                    "of freedom inside a network that has more, which are floppy before the whole reaches "
                    "dz = 0. The packings' own mobilized contacts are not placed at random (the undoctored "
                    "count above), so this tests the counting on networks the preparation does not make."]
    c.key = (f"{len(rows)} doctored matrices, dz from {min(r[2] for r in rows):+.3f} to {max(r[2] for r in rows):+.3f}: "
             + c.reason)
    c.sources = [f"{src.root}/dataset.nc", "packings and classes files at the smallest p"]
    return c


def claim_coupling(src: Sources) -> Claim:
    """11. Translations and rotations stay coupled at mu -> 0."""
    c = Claim(11, "At mu -> 0 translations and rotations stay strongly coupled",
              "here translations and rotations remain strongly coupled",
              "Nature of the low-energy displacements",
              "the rotational share of the lowest modes' kinetic energy (fricjam.spectrum.measures."
              "rotational_share; 0 pure translation, 1 pure spin) at the smallest p per mu, mean "
              "over modes and seeds +- SE (neither the rotational modes in a gap of the ellipsoids' "
              "spherical limit, share near 1, nor pure translations, near 0). Rule: " + RULES["coupling"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    mus, ps = _grid(src)
    rot = _per_mu_shapes(src, ps[0], "rotational")
    if not rot[mus[0]][2]:
        return _missing(c, DEFAULT_CMD, "the eigenvectors at the smallest p (target claims)")
    c.lines = _table(("mu", "packings", "rotational share of the lowest modes"),
                     [(f"{mu:g}", rot[mu][2], _pm(*rot[mu][:2])) for mu in mus])
    m, e, _ = rot[mus[0]]
    c.lines += ["", "For comparison, the frictionless treatment's spins are pure rotations (share 1) at w = 0, "
                "apart from the translations."]
    _decide(c, V.rule_coupling((m, e)))
    c.key = f"rotational share {_pm(m, e, '.2f')} at mu = {mus[0]:g}"
    c.sources = ["vectors files at the smallest p"]
    return c


# ------------------------------------------------------------------------------ claims 12-17
def _w_star(ds, i, j):
    """(mean, SE over seeds) of the resolved per-packing w* at (mu_i, p_j); NaN for fewer than 2."""
    w = ds["omega_star_packing_raw"].values[i, j]
    ok = (ds["omega_star_packing_resolved"].values[i, j] == 1) & (ds["converged"].values[i, j] == 1)
    return _mean_se(w[ok]) if ok.sum() >= 2 else (np.nan, np.nan)


def claim_debye(src: Sources) -> Claim:
    """12. Below w*, the DOS rises as Debye's 2D law, D ~ w."""
    c = Claim(12, "Below w* the DOS rises as Debye's 2D law, D ~ w",
              "The low-frequency part of the DOS shows linear D(w) ~ w Debye-like behavior up to a "
              "normalized frequency w*", "fig 3c",
              "at every (mu, p) of the slip spectra, the exponent s of D ~ w^s below w* from the pooled "
              "integrated count C (C ~ w^(s+1)): s + 1 = ln(C(w*) / C(w*/4)) / ln 4 with w* the "
              "study's pooled estimate; 95 % interval from a bootstrap over seeds. Rule: " + RULES["debye"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    ds = src.default
    mus, ps = _grid(src)
    rows, intervals = [], []
    for i, mu in enumerate(mus):
        for j, p in enumerate(ps):
            w = float(ds["omega_star"].sel(treatment="slip").values[i, j]) if "treatment" in ds["omega_star"].dims \
                else float(ds["omega_star"].values[i, j])
            sp = src.spectra("slip", mu, p)
            if sp is None or not np.isfinite(w) or w / 4 <= float(np.nanmax(sp["lowest"])):
                continue
            g, n_seeds = sp["w_grid"], len(sp["seeds"])

            def exponent(cts, g=g, w=w, n_seeds=n_seeds):  # cts: counts summed over the seeds drawn
                a, b = np.interp(w / 4, g, cts), np.interp(w, g, cts)
                return np.log(b / a) / np.log(4) - 1 if a >= n_seeds and b > a else np.nan

            est, se = M.seed_bootstrap(exponent, [sp["counts"]])
            if np.isfinite(est) and np.isfinite(se):
                intervals.append((est - 1.96 * se, est + 1.96 * se))
                rows.append((f"{mu:g}", f"{p:.3g}", f"{w:.3f}", _pm(est, se)))
    c.lines = _table(("mu", "p", "w*", "s below w*"), rows) if rows else [
        f"No point to test: at N = {src.n} the packings' lowest modes lie within a factor 4 below w*, or the "
        f"{len(src.seeds)} seeds pool fewer than one mode a packing below w*/4, at every (mu, p): the Debye "
        "range below w* holds a handful of modes at this N. A box of N = 16000 (the finite-size study) holds "
        "16 times as many modes there and its lowest mode lies 4 times lower."]
    _decide(c, V.rule_debye(intervals))
    c.key = (f"s below w* at {len(rows)} points: {min(float(r[3].split()[0]) for r in rows):.2f} to "
             f"{max(float(r[3].split()[0]) for r in rows):.2f}" if rows else "no point where w*/4 is resolved")
    c.sources = [f"{src.root}/dataset.nc", "slip modes files"]
    return c


def claim_w_star_p(src: Sources) -> Claim:
    """13. w* grows with p at fixed mu."""
    c = Claim(13, "w* grows with p at fixed mu", "a normalized frequency w* which increases with pressure", "fig 3c",
              "per mu, the least-squares slope of the per-(mu, p) mean of the resolved per-packing w* "
              "(+- SE over seeds) against log10 p (fricjam.stats.ols_slope, its SE from the "
              "points' spread and errors). Rule: " + RULES["w_star_p"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)

    ds = src.default
    mus, ps = _grid(src)
    rows, slopes = [], []
    for i, mu in enumerate(mus):
        w = np.array([_w_star(ds, i, j) for j in range(len(ps))])
        ok = np.isfinite(w[:, 0])
        d, e = ols_slope(np.log10(np.asarray(ps))[ok], w[ok, 0], w[ok, 1]) if ok.sum() >= 2 else (np.nan, np.nan)
        slopes.append((d, e))
        rows.append((f"{mu:g}", int(ok.sum()), ", ".join(_pm(*x) if np.isfinite(x[0]) else "-" for x in w), _pm(d, e)))
    c.lines = _table(("mu", "resolved p", "w* at p = " + ", ".join(f"{p:.3g}" for p in ps), "d w* / d log10 p"), rows)
    _decide(c, V.rule_w_star_p(slopes))
    c.key = c.reason
    c.sources = [f"{src.root}/dataset.nc"]
    return c


def claim_half_mobilized(src: Sources) -> Claim:
    """14. n_m -> 1 as mu -> 0: every other contact is mobilized."""
    c = Claim(14, "n_m -> 1 as mu -> 0 means every other contact is fully mobilized",
              "n_m -> 1 (every other contact is fully mobilized)", "Nature of the low-energy displacements",
              "at the smallest mu and p, the share of backbone contacts that are fully mobilized, "
              "n_m / (z / 2) per packing, mean +- SE over seeds, interval +- 1.96 SE. Rule: "
              + RULES["half_mobilized"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    ds = src.default
    mus, ps = _grid(src)
    share = _seeds_of(ds, "n_m", 0, 0) / (_seeds_of(ds, "z", 0, 0) / 2)
    m, e = _mean_se(share)
    _decide(c, V.rule_half_mobilized((m - 1.96 * e, m + 1.96 * e)) if np.isfinite(e) else
            (VERDICTS[3], "fewer than 2 packings at the smallest mu and p"))
    c.lines = [f"At mu = {mus[0]:g}, p = {ps[0]:.3g}: mobilized share {_pm(m, e)} over {share.size} packings "
               f"(n_m {_pm(*_mean_se(_seeds_of(ds, 'n_m', 0, 0)))}, z {_pm(*_mean_se(_seeds_of(ds, 'z', 0, 0)))})."]
    c.key = f"mobilized share {_pm(m, e)} at mu = {mus[0]:g}"
    c.sources = [f"{src.root}/dataset.nc"]
    return c


def claim_left_of_line(src: Sources) -> Claim:
    """15. No stable packing lies left of the line."""
    c = Claim(15, "No stable packing lies left of the generalized isostaticity line",
              "Stable packings can not exist left of this line", "fig 1 (caption)", "dz of every converged packing of the default study. Rule: " + RULES["left_of_line"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    ds = src.default
    dz = ds["dz"].values[ds["converged"].values == 1]
    _decide(c, V.rule_left_of_line(list(dz[np.isfinite(dz)])))
    c.lines = [c.reason + "."]
    c.key = c.reason
    c.sources = [f"{src.root}/dataset.nc"]
    return c


def claim_normal(src: Sources) -> Claim:
    """16. The low modes at mobilized contacts are purely tangential."""
    c = Claim(16, "The low modes' motion at mobilized contacts is purely tangential",
              "For m = 1 contacts, the movement still has to be tangential, but sliding at the contact "
              "is permitted", "Nature of the low-energy displacements",
              "over the stored lowest modes of every packing at the smallest p: at the fully mobilized "
              "contacts, the rms normal relative displacement (u_j - u_i) . n over the rms slip delta t, "
              "mean over modes, then over seeds +- SE. Rule: " + RULES["normal"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    ds = src.default
    mus, ps = _grid(src)
    ratio = _per_mu_shapes(src, ps[0], "normal_ratio")
    rows, per = [], []
    for i, mu in enumerate(mus):
        nm = float(np.nanmean(_seeds_of(ds, "n_m", i, 0)))
        if nm > 0.05:
            per.append(ratio[mu][:2])
        rows.append((f"{mu:g}", f"{nm:.3f}", ratio[mu][2], _pm(*ratio[mu][:2])))
    c.lines = _table(("mu", "n_m", "packings", "normal / slip at mobilized contacts"), rows)
    _decide(c, V.rule_normal(per))
    c.key = f"mu = {mus[0]:g}: normal / slip {_pm(*ratio[mus[0]][:2])}"
    c.sources = ["vectors, packings and classes files at the smallest p"]
    return c


DZ_PAIR = 0.03  # claim 17: cells whose mean dz agree within this are "at equal dz"
SCALING_BINS = np.linspace(0.1, 2.0, 39)  # claim 17: the w bins of the lower pressure's cell


def _mode_shares(g, counts, n_dof, edges):
    """Shares of all n_dof modes in the bins edges (points of any w) of integrated counts on
    grid g (NaN beyond the grid). Not renormalized within the bins: a pure rescaling of a flat
    D(w) moves these shares, while shares renormalized over a window would not see it."""
    return np.diff(np.interp(edges, g, counts, right=np.nan)) / n_dof


def dos_distances(g, counts_a, n_dof_a, counts_b, n_dof_b, ratio, edges=SCALING_BINS):
    """(D_omega, D_w) of two seed-summed integrated counts on the w grid g, cell a at the lower p:
    the total-variation distance 1/2 sum |share_a - share_b| over the bins edges of a's w, with
    b read at the same w (D_w) or at the same omega, w_b = w / ratio with ratio =
    (p_b / p_a)^(1/6) (D_omega). Shares of all modes (fractions of n_dof)."""
    a = _mode_shares(g, counts_a, n_dof_a, edges)
    in_w = 0.5 * np.nansum(np.abs(a - _mode_shares(g, counts_b, n_dof_b, edges)))
    in_omega = 0.5 * np.nansum(np.abs(a - _mode_shares(g, counts_b, n_dof_b, edges / ratio)))
    return float(in_omega), float(in_w)


def scaling_pair(sa, sb, ratio, n_boot=200):
    """{d: D_omega - D_w, d_se, w: D_w, w_se, omega: D_omega, omega_se} of two cells' spectra
    (Sources.spectra), the same number of seeds from each, SEs from one bootstrap over seeds
    (fricjam.spectrum.measures.seed_bootstrap, the same resamples for all three)."""
    k = min(len(sa["seeds"]), len(sb["seeds"]))
    per_seed = [sa["counts"][:k], 3 * sa["n_prime"][:k], sb["counts"][:k], 3 * sb["n_prime"][:k]]
    stats = {"omega": lambda om, w: om, "w": lambda om, w: w, "d": lambda om, w: om - w}
    out = {}
    for name, f in stats.items():
        out[name], out[name + "_se"] = M.seed_bootstrap(
            lambda ca, na, cb, nb, f=f: f(*dos_distances(sa["w_grid"], ca, na, cb, nb, ratio)), per_seed, n_boot=n_boot)
    return out


def claim_scaling(src: Sources) -> Claim:
    """17. w = omega / p^(1/6) removes the Hertzian softening."""
    c = Claim(17, "w = omega / p^(1/6) removes the Hertzian softening",
              "the rescaled frequencies w = omega/p^(1/6), appropriate for Hertz-Mindlin forces which "
              "exhibit a trivial softening with frequencies scaling as sqrt(k) ~ p^(1/6)", "DOS", "the slip DOS of two cells at equal dz (within "
              f"{DZ_PAIR}) and pressures a decade or more apart, compared in w and in omega "
              f"(total variation of the shares of all 3 N' modes in the bins {SCALING_BINS[0]:g} <= w <= "
              f"{SCALING_BINS[-1]:g} of the lower p, the same omega bins for both; SE from a bootstrap "
              "over seeds). Rule: " + RULES["scaling"])
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    ds = src.default
    mus, ps = _grid(src)
    dz = {(i, j): np.nanmean(_seeds_of(ds, "dz", i, j)) for i in range(len(mus)) for j in range(len(ps))}
    pairs, rows = [], []
    cells = sorted(dz, key=lambda k: (k[1], k[0]))
    for a in cells:
        for b in cells:
            if not (ps[b[1]] >= 10 * ps[a[1]] * (1 - 1e-9) and abs(dz[a] - dz[b]) < DZ_PAIR):
                continue
            sa, sb = src.spectra("slip", mus[a[0]], ps[a[1]]), src.spectra("slip", mus[b[0]], ps[b[1]])
            if sa is None or sb is None or len(sa["seeds"]) < 2 or len(sb["seeds"]) < 2:
                continue
            # u(p_b) / u(p_a) of the study's law (Hertz): u is a power of p, so it is u(p_b / p_a)
            q = scaling_pair(sa, sb, frequency_unit(ps[b[1]] / ps[a[1]]))
            pairs.append((q["d"], q["d_se"], q["w"], q["w_se"]))
            rows.append((f"({mus[a[0]]:g}, {ps[a[1]]:.3g})", f"({mus[b[0]]:g}, {ps[b[1]]:.3g})",
                         f"{dz[a]:.3f}, {dz[b]:.3f}", _pm(q["omega"], q["omega_se"]), _pm(q["w"], q["w_se"]),
                         _pm(q["d"], q["d_se"])))
    c.lines = _table(("cell (mu, p)", "cell at larger p", "mean dz", "D_omega", "D_w", "D_omega - D_w"), rows) \
        if rows else ["no pair of cells a decade apart in p with equal dz"]
    _decide(c, V.rule_scaling(pairs))
    c.key = f"{len(pairs)} pairs at equal dz: " + c.reason
    c.sources = [f"{src.root}/dataset.nc", "slip modes files"]
    return c


def claim_not_tested(number: int, title: str, quote: str, section: str, why: str, cost: str) -> Claim:
    """A claim of the paper that no study here measures: "not tested here", with why and what it takes."""
    c = Claim(number, title, quote, section, "none here: " + why)
    c.reason = why
    c.key = "not measured here"
    c.lines = [f"Not tested here: {why}. What it would take: {cost}."]
    c.command = "-"
    return c


def claim_rotational_band(src: Sources) -> Claim:
    """18. No gapped rotational band as mu -> 0."""
    return claim_not_tested(
        18, "No gapped rotational band as mu -> 0",
        "Unlike in the case of the spherical limit of ellipsoids, where the rotational modes appear in the "
        "gap of translational modes, here translations and rotations remain strongly coupled",
        "Nature of the low-energy displacements",
        "the rotational share resolved in frequency needs every eigenvector of a packing; the study stores "
        "the 6 lowest of one packing per (mu) at the smallest p",
        "`fricjam dos --vectors` of all 3 N' modes at the smallest mu and p (dense eigh of 3000 x 3000: "
        "seconds a packing at N = 1000) and the share binned in w")


def claim_ft_term(src: Sources) -> Claim:
    """19. The neglected O(f_t) term of the dynamical matrix is small."""
    return claim_not_tested(
        19, "The neglected O(f_t) term of the dynamical matrix is small",
        "This effect is of the order of f_t itself [...] the contribution of these terms can be neglected",
        "Dynamical matrix",
        "fricjam.spectrum.dynmat builds eq. (2) without the O(f_t) term (model §5), so eigenvalues with it cannot "
        "be compared here",
        "the term's Hessian blocks in fricjam.spectrum.dynmat as a fifth treatment, then the eigenvalue shifts "
        "on the same packings")


CLAIMS = (claim_approach, claim_pressure, claim_damping, claim_limits, claim_plateau, claim_mu_zero,
          claim_kt_zero, claim_law, claim_sliding, claim_floppy, claim_coupling, claim_debye,
          claim_w_star_p, claim_half_mobilized, claim_left_of_line, claim_normal, claim_scaling,
          claim_rotational_band, claim_ft_term)


def all_claims(src: Sources, n_boot: int = 200) -> list[Claim]:
    return [f(src, n_boot) if f is claim_law else f(src) for f in CLAIMS]


@dataclass
class Ledger:
    """The ledger's numbers: the result files read (sources) and every claim's record."""

    sources: Sources
    claims: list


def study(root: str = "results", n_boot: int = 200, only: tuple = ()) -> Ledger:
    """Every claim of the paper tested on the result files under root (module contract); only:
    the numbers of the claims to test (every claim when empty)."""
    src = Sources(root)
    if not only:
        return Ledger(src, all_claims(src, n_boot))
    for k in only:
        if not 1 <= k <= len(CLAIMS):
            raise ValueError(f"claim {k}: the ledger has claims 1 to {len(CLAIMS)}")
    return Ledger(src, [CLAIMS[k - 1](src, n_boot) if CLAIMS[k - 1] is claim_law else CLAIMS[k - 1](src)
                        for k in only])


__all__ = ["Claim", "Ledger", "Sources", "VERDICTS", "CLAIMS", "study", "all_claims", "n_m_modes", "doctored",
           "packing_w_stars", "estimator_sets", "estimator_fits", "synthetic_bias"] + [f.__name__ for f in CLAIMS]
