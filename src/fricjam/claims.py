"""Every claim of the paper, tested: one function per claim, each with its numbers, test and verdict.

Contract
--------
:func:`claims_page` renders ``docs/results/claims.md`` (``python -m fricjam report claims
--file results --out docs/results/claims.md``; Snakemake target ``claims`` writes
``results/claims/claims.md``). It reads what exists under the results folder
(:class:`Sources`):

* the default study: ``results/dataset.nc`` and its per-packing tree (classes, modes of the
  slip, elastic, soft and frictionless treatments, eigenvectors at the smallest p);
* the approach, preparation and finite-size studies' result files when they have run;
* the protocol scans stored in the repository (``benchmarks/results/fixed_damping_scan_N*.jsonl``,
  benchmarks/RESULTS.md §26), for the damping claim when the preparation study has not run.

Each claim function takes the :class:`Sources` and returns a :class:`Claim`: the paper's
words (a short quote, its section), the test (stated before the numbers: what would make
it fail), the numbers (means +- standard errors over seeds unless said otherwise), the
verdict (one of :data:`VERDICTS`) and the files and commands behind them. A claim whose data
is missing is "not tested here", with the command that would test it. No number is typed
by hand. The measures are :mod:`fricjam.measures`; w* and the fits are :mod:`fricjam.dos`
and :mod:`fricjam.linearity`.

Units: w = omega / p^(1/6); p in k_n0; dz, z, n_m dimensionless.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field

import numpy as np

from fricjam import measures as M
from fricjam.text import beyond as _beyond, pm as _pm, seed_mean_se as _mean_se, table as _table

VERDICTS = ("holds", "holds with a caveat", "fails", "not tested here")
SCANS = ("benchmarks/results/fixed_damping_scan_N256.jsonl", "benchmarks/results/fixed_damping_scan_N1000.jsonl")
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
    key: str = "-"
    lines: list = field(default_factory=list)
    sources: list = field(default_factory=list)
    command: str = "snakemake -j2 claims"

    def __post_init__(self):
        if self.verdict not in VERDICTS:
            raise ValueError(f"claim {self.number}: verdict {self.verdict!r} is not one of {VERDICTS}")


# ------------------------------------------------------------------------------ sources
def _open(path, kind):
    from fricjam.ncio import open_dataset_checked

    return open_dataset_checked(path, kind) if os.path.exists(path) else None


def _tree_of(protocol: dict) -> str:
    """The results tree of a study dataset's protocol (fricjam.paths.tree_root)."""
    from fricjam.params import PROTOCOL_DEFAULTS, PROTOCOL_PRESETS
    from fricjam.paths import tree_root

    full = {k: protocol.get(k, v) for k, v in PROTOCOL_DEFAULTS.items()}
    preset = next((k for k, v in PROTOCOL_PRESETS.items() if full == {**PROTOCOL_DEFAULTS, **v}), None)
    return tree_root(full, PROTOCOL_DEFAULTS, PROTOCOL_PRESETS, preset)


class Sources:
    """The result files the claims read, under the results folder ``root`` (missing ones
    None), with the default study's per-packing spectra and mode shapes read on demand."""

    def __init__(self, root: str = "results", scans=SCANS):
        from fricjam.finite_size import datasets

        self.root = root
        self.default = _open(f"{root}/dataset.nc", "dataset")
        self.approach = _open(f"{root}/approach/approach.nc", "approach")
        self.preparation = _open(f"{root}/preparation/preparation.nc", "preparation")
        self.finite_size = datasets(root) if os.path.isdir(f"{root}/finite_size") else {}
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
            tree = _tree_of(proto)
            self.tree = root + tree[len("results"):]

    def path(self, stage, mu, p, seed, treatment=None):
        from fricjam.paths import point

        return point(stage, mu, p, seed, treatment, n=self.n, tree=self.tree)

    def spectra(self, treatment: str, mu: float, p: float):
        """{counts (S, G), n_zero, n_negative, n_prime, seeds, w_grid} of the converged
        packings' modes files at (mu, p) for a treatment, or None if none exists."""
        key = ("spectra", treatment, mu, p)
        if key not in self._cache:
            self._cache[key] = self._read_spectra(treatment, mu, p)
        return self._cache[key]

    def _read_spectra(self, treatment, mu, p):
        from fricjam.dos import lowest_w
        from fricjam.records import read_modes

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
        :func:`fricjam.measures.contact_sliding` and ``rotational``]); [] if none."""
        key = ("shapes", mu, p)
        if key not in self._cache:
            self._cache[key] = [r for s in self.seeds if (r := self._shape(mu, p, s)) is not None]
        return self._cache[key]

    def _shape(self, mu, p, s):
        from fricjam.contactset import separations
        from fricjam.figures import _mode_displacement, contact_slip
        from fricjam.records import read_classes, read_modes, read_packing

        files = [self.path("vectors", mu, p, s, "slip"), self.path("packings", mu, p, s),
                 self.path("classes", mu, p, s)]
        if not all(os.path.exists(f) for f in files):
            return None
        mo = read_modes(files[0], vectors=True)
        pk, cl = read_packing(files[1]), read_classes(files[2])
        if pk is None or not int(pk.attrs.get("converged", 1)) or mo.vectors is None:
            return None
        back = cl.backbone
        ci, cj = pk.contact_i[back], pk.contact_j[back]
        dx, dy, r = separations(pk.x, pk.y, ci, cj, pk.box_length)
        rows = []
        rot = M.rotational_share(mo.vectors)
        for k in range(mo.vectors.shape[1]):
            u = _mode_displacement(mo, k, pk.n)
            dt = contact_slip(u, pk.radius, ci, cj, dx / r, dy / r)
            rows.append(dict(M.contact_sliding(dt, cl.fully_mobilized[back]), rotational=float(rot[k])))
        return s, rows


# ------------------------------------------------------------------------------ helpers
def _missing(c: Claim, command: str, what: str = "the default study", reason: str | None = None) -> Claim:
    c.verdict, c.key = "not tested here", f"needs {what}"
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
APPROACH_P_MAX = 1e-4  # the approach is fitted below the pressures where n_m changes (the paper's 2.4e-4)


def _approach_fit(src):
    """fricjam.approach.build_approach over the default study's classes files at p <= APPROACH_P_MAX
    (None for fewer than 3 such pressures); computed once per Sources."""
    if "approach" not in src._cache:
        src._cache["approach"] = _approach_table(src)
    return src._cache["approach"]


def _approach_table(src):
    from fricjam.approach import build_approach

    mus, ps = _grid(src)
    low = [p for p in ps if p <= APPROACH_P_MAX * (1 + 1e-9)]
    if len(low) < 3:
        return None
    files = [src.path("classes", m, p, s) for m in mus for p in low for s in src.seeds]
    return build_approach([f for f in files if os.path.exists(f)], n_boot=400)


def claim_approach(src: Sources) -> Claim:
    """1. Gentle preparation: packings approach z = 3 + n_m as p -> 0."""
    c = Claim(1, "Packings approach the generalized isostaticity line as p -> 0",
              "for sufficiently gentle preparation methods, packings approach the generalized "
              "isostaticity line in the limit p -> 0", "Simulation method",
              f"per mu, over the pressures p <= {APPROACH_P_MAX:g} (below the change of n_m): dz at the "
              "smallest p and the power law dz = A p^alpha (fricjam.approach, 95 % bootstrap over "
              "seeds), whose alpha > 0 says dz falls as p -> 0; the limit itself, dz0 of dz = dz0 + "
              "A p^alpha, needs >= 4 such pressures (the approach study): holds if alpha > 0 at every "
              "mu and every dz0 interval reaches 0; holds with a caveat if alpha > 0 everywhere but "
              "the limit is not tested or dz0 > 0 somewhere")
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    ds = src.default
    mus, ps = _grid(src)
    ap = _approach_fit(src)
    if ap is None:
        return _missing(c, "snakemake -j2 claims", f"3 pressures <= {APPROACH_P_MAX:g}",
                        f"the default grid has fewer than 3 pressures <= {APPROACH_P_MAX:g} (config pressures)")
    rows, falls = [], []
    for i, mu in enumerate(mus):
        a = ap.sel(mu=mu)
        al = [float(a[k]) for k in ("alpha", "alpha_low", "alpha_high")]
        falls.append(np.isfinite(al[1]) and al[1] > 0)
        rows.append((f"{mu:g}", _pm(*_mean_se(_seeds_of(ds, "dz", i, 0))), f"{al[0]:.3f} [{al[1]:.3f}, {al[2]:.3f}]"))
    c.lines = _table(("mu", f"dz at p = {ps[0]:.3g}", f"alpha (p <= {APPROACH_P_MAX:g}) [95 %]"), rows)
    c.lines += ["", f"Source: the default study ({src.root}/dataset.nc, {len(src.seeds)} seeds, N = {src.n}); "
                "the fit over its classes files (fricjam.approach.build_approach)."]
    reach = None
    if src.approach is not None:
        a = src.approach
        reach = [bool(np.isfinite(v) and v <= 1e-9) for v in a["dz0_low"].values]
        c.lines += ["", "The approach study (results/approach/approach.nc, its own protocol and pressures):", ""]
        c.lines += _table(("mu", "smallest p", "dz there", "dz0 [95 %]"),
                          [(f"{float(m):g}", f"{float(a['p'].values[0]):.3g}",
                            _pm(float(a["dz_mean"].values[i, 0]), float(a["dz_se"].values[i, 0])),
                            f"{float(a['dz0'].values[i]):.3f} [{float(a['dz0_low'].values[i]):.3f}, "
                            f"{float(a['dz0_high'].values[i]):.3f}]") for i, m in enumerate(a["mu"].values)])
    else:
        c.lines += ["", "The limit dz0 is not tested here: the approach study (more and smaller pressures, "
                    "`snakemake -j2 --configfile configs/approach.yaml`) has not run."]
    c.verdict = ("fails" if not all(falls) else "holds" if reach and all(reach) else "holds with a caveat")
    dz = [float(np.nanmean(_seeds_of(ds, "dz", i, 0))) for i in range(len(mus))]
    c.key = (f"dz at p = {ps[0]:.3g}: {min(dz):.3f} to {max(dz):.3f}; alpha > 0 at {sum(falls)} of {len(mus)} mu"
             + ("" if reach is None else f"; dz0 reaches 0 at {sum(reach)} of {len(reach)} mu"))
    c.sources = [f"{src.root}/dataset.nc", "classes files of the default study"]
    return c


def claim_pressure(src: Sources) -> Claim:
    """2. Higher pressures: higher z and a range of p with a bimodal n_m."""
    c = Claim(2, "Higher pressure gives higher z, and a range of p where n_m is bimodal",
              "For larger pressures, packings attain higher contact numbers, and we find a range of "
              "pressures where the distribution of n_m is bimodal (see e.g. the configurations for "
              "(mu = 0.001, p = 2.4e-4))", "Simulation method",
              "z(largest p) - z(smallest p) > 0 by 2 SE at every mu, and two modes of n_m (dBIC > 0 "
              "and parametric-bootstrap p < 0.05, fricjam.dataset.bimodal) at mu = 0.001, p = 2.4e-4")
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    from fricjam.preparation import two_populations

    ds = src.default
    mus, ps = _grid(src)
    rows, rise = [], []
    for i, mu in enumerate(mus):
        lo, hi = (_mean_se(_seeds_of(ds, "z", i, j)) for j in (0, len(ps) - 1))
        d, e = hi[0] - lo[0], float(np.hypot(lo[1], hi[1]))
        rise.append(_beyond(d, e))
        rows.append((f"{mu:g}", _pm(*lo), _pm(*hi), _pm(d, e)))
    c.lines = _table(("mu", f"z at p = {ps[0]:.3g}", f"z at p = {ps[-1]:.3g}", "difference"), rows)
    bi = []
    for i, j in zip(*np.nonzero(np.isfinite(ds["n_m_population"].values).any(axis=-1))):
        lo_m, n_lo, hi_m, n_hi = two_populations(_seeds_of(ds, "n_m", i, j))
        bi.append((f"{mus[i]:g}", f"{ps[j]:.3g}", f"{float(ds['n_m_bimodal_dbic'].values[i, j]):.1f}",
                   f"{float(ds['n_m_bimodal_pvalue'].values[i, j]):.3f}", f"{lo_m:.3f} ({n_lo})", f"{hi_m:.3f} ({n_hi})"))
    c.lines += ["", "Points with two populations of n_m:", ""]
    c.lines += _table(("mu", "p", "dBIC", "p-value", "low: n_m (seeds)", "high: n_m (seeds)"), bi) if bi else ["none"]
    example = [r for r in bi if r[0] == "0.001" and r[1] == "0.00024"]
    if 0.00024 not in [round(p, 8) for p in ps] or 0.001 not in mus:
        c.lines += ["", "The grid lacks the paper's example point (0.001, 2.4e-4)."]
    c.verdict = "holds" if all(rise) and example else ("holds with a caveat" if all(rise) or example else "fails")
    c.key = (f"z rises with p at {sum(rise)} of {len(mus)} mu; (0.001, 2.4e-4): "
             + (f"bimodal, {example[0][4]} / {example[0][5]}" if example else "not bimodal"))
    c.sources = [f"{src.root}/dataset.nc"]
    return c


def claim_damping(src: Sources) -> Claim:
    """3. Higher viscous damping gives larger n_m."""
    c = Claim(3, "Stronger viscous damping gives larger n_m",
              "packings prepared with higher viscous damping have larger n_m", "Conclusion",
              "d n_m / d log10 gamma between protocols that differ only in the drag gamma_g, or only "
              "in the contact dashpots gamma_n = gamma_t (fricjam.preparation.family_slopes; means +- "
              "SE over seeds): holds if it is > 0 by 2 SE wherever it differs from 0 by 2 SE, and > 0 somewhere; holds with a caveat if "
              "also < 0 by 2 SE somewhere")
    if src.preparation is not None:
        table, origin = src.preparation, f"{src.root}/preparation/preparation.nc (the preparation study)"
        c.command = "snakemake -j2 --configfile configs/preparation.yaml"
    elif src.scans:
        from fricjam.preparation import scan_table

        table, origin = scan_table(src.scans, 1e-5), ", ".join(src.scans) + " (protocol scans, RESULTS §26)"
        c.command = ("python benchmarks/protocol_scan.py --n N ... --eps-f 1e-5 --out "
                     "benchmarks/results/fixed_damping_scan_N{256,1000}.jsonl (the commands of RESULTS §26.2)")
    else:
        return _missing(c, "snakemake -j2 --configfile configs/preparation.yaml", "the preparation study")
    from fricjam.preparation import family_slopes

    rows = []
    for n in table["N"].values:
        rows += [(int(n), *r) for r in family_slopes(table, int(n))]
    pos = [r for r in rows if _beyond(r[4], r[5])]
    neg = [r for r in rows if _beyond(-r[4], r[5])]
    c.lines = _table(("N", "damping family", "mu", "p", "d n_m / d log10 gamma"),
                     [(n, f, f"{mu:g}", f"{p:.3g}", _pm(d, e)) for n, f, mu, p, d, e in rows])
    c.lines += ["", f"Source: {origin}. {len(pos)} of {len(rows)} points > 0 by 2 SE, {len(neg)} < 0 by 2 SE."]
    c.verdict = ("holds" if pos and not neg else "holds with a caveat" if pos else "fails")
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
              "dz = z - 3): holds if the 95 % interval of n0 (+- 2 SE) contains 1 and alpha > 0 at the "
              "largest mu; fails if either misses")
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
    ok_n = np.isfinite(n0) and abs(n0 - 1) <= 2 * n0_se
    ok_z = np.isfinite(al[1]) and al[1] > 0
    c.verdict = "holds" if ok_n and ok_z else "fails"
    if not ok_n and np.isfinite(n0):
        c.lines += ["", f"n_m -> 1 fails here: the limit of the three smallest mu is {_pm(n0, n0_se)}, "
                    f"{abs(1 - n0) / n0_se:.1f} SE from 1 (this protocol, p = {ps[0]:.3g}); z -> 3 "
                    + ("holds (alpha > 0)." if ok_z else "fails too.")]
    c.key = f"n_m(mu -> 0) = {_pm(n0, n0_se)}; z - 3 = {z[0] - 3:.3f} at mu = {mus[-1]:g}, alpha = {al[0]:.2f}"
    c.sources = [f"{src.root}/dataset.nc", "classes files of the default study"]
    return c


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
    a, b = src.spectra(ta, mu, p), src.spectra(tb, mu, p)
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
              "at the smallest p, the slope s = d ln D / d ln w over 0.1 <= w <= 1 (fricjam.measures."
              "dos_slope; 0 on a plateau, 1 for 2D Debye modes; SE from a bootstrap over seeds) per "
              "mu: holds if s < 0.5 (nearer a plateau than Debye) at every mu under slip, and the "
              "elastic treatment's s exceeds slip's by 2 SE at the smallest mu (its plateau goes)")
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    mus, ps = _grid(src)
    rows, flat, key = [], [], {}
    for mu in mus:
        cell = []
        for t in ("slip", "elastic", "frictionless"):
            s = src.spectra(t, mu, ps[0])
            v = (M.seed_bootstrap(lambda x: M.dos_slope(s["w_grid"], x), [s["counts"]]) if s is not None
                 else (np.nan, np.nan))
            key[(t, mu)] = v
            cell.append(_pm(*v))
        flat.append(key[("slip", mu)][0] < 0.5)
        rows.append((f"{mu:g}", *cell))
    c.lines = _table(("mu", "slip s", "elastic s", "frictionless (k_t = 0) s"), rows)
    gap = (key[("elastic", mus[0])][0] - key[("slip", mus[0])][0],
           float(np.hypot(key[("elastic", mus[0])][1], key[("slip", mus[0])][1])))
    c.lines += ["", f"At mu = {mus[0]:g}: elastic s - slip s = {_pm(*gap)}. Source: the default study's modes "
                f"files at p = {ps[0]:.3g} ({src.tree}/modes/<treatment>/...)."]
    if not np.isfinite(key[("slip", mus[0])][0]):
        return _missing(c, DEFAULT_CMD, "the slip spectra of the default study")
    c.verdict = "holds" if all(flat) and _beyond(*gap) else ("holds with a caveat" if all(flat) else "fails")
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
              "at the smallest p, the total-variation distance (fricjam.measures.total_variation, "
              "0: the same DOS, 1: disjoint; SE from a bootstrap over seeds) of the slip and of the "
              "elastic DOS from the frictionless DOS (k_t = 0 on the same packings): holds if at the "
              "smallest mu the slip distance is below the elastic one by 2 SE and falls from "
              "mu = 0.1 to the smallest mu by 2 SE (the slip DOS tends to the frictionless one)")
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
    c.verdict = ("holds" if _beyond(*sep) and _beyond(*fall) else
                 "holds with a caveat" if _beyond(*sep) else "fails")
    c.key = f"at mu = {m0:g}: slip {_pm(*d[('slip', m0)])}, elastic {_pm(*d[('elastic', m0)])}"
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
              f"w = {W_CUT} from the frictionless one against slip's: holds if the counts agree within "
              "1 % of N' and the soft distance is below slip's by 2 SE")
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
    c.verdict = "holds" if counts_ok and _beyond(*gap) else ("holds with a caveat" if counts_ok or _beyond(*gap) else "fails")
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
    the dataset's own (fricjam.dataset.per_packing, the same estimator), at h/2 from the modes
    file's counts."""
    from fricjam.dos import packing_w_star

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
    (fricjam.linearity.linearity_report; unweighted: zero measurement errors, so every
    packing weighs the same and only the intrinsic scatter is fitted)."""
    from fricjam.linearity import linearity_report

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
    """The w* estimator's error on spectra with a known crossing (fricjam.measures.synthetic_counts):
    (shape, n_modes, w0, true w*, error at h, at h/2, extrapolated)."""
    from fricjam.dos import count_grid, omega_star_counts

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
              "the censored per-packing fit w* = a dz + b [+ c dz^2] (fricjam.linearity) for w* at the "
              "bandwidth h, at h/2 and extrapolated to h -> 0, each censored (upper limits kept) and "
              "resolved-only, weighted (measurement errors) and unweighted: holds if in every one "
              "a > 0 and the 95 % intervals of b and c contain 0; otherwise the page says which "
              "estimators disagree and by how much; the estimator's own bias is measured on spectra "
              "with a known crossing")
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
                "fricjam.measures.synthetic_counts): error of w* (estimate - truth):", ""]
    c.lines += _table(("DOS above w0", "modes", "w0", "true w*", "at h", "at h/2", "extrapolated"),
                      [(s, n, f"{w0:g}", f"{t:.3f}", f"{a:+.4f}", f"{b:+.4f}", f"{x:+.4f}") for s, n, w0, t, a, b, x in bias])
    flat = [r for r in bias if r[0] == "flat"]
    c.lines += ["", f"A flat onset is found {np.mean([r[4] for r in flat]):+.4f} (= {np.mean([r[4] for r in flat]) / h:+.2f} h) "
                f"off at h and {np.mean([r[6] for r in flat]):+.4f} after extrapolation: the bias is linear in h "
                "and the extrapolation removes it. A linear onset has almost no bias at h; at 3000 modes (one "
                "packing at N = 1000) the mode spacing near w* is comparable to h/2, so w*(h/2) and the "
                "extrapolation carry counting noise of up to a few 0.01 that the bias at h does not have."]
    c.lines += [""] + _law_summary(fits, bias, h)
    c.lines += [""] + _law_populations(ds)
    c.lines += [""] + _law_finite_size(src)
    c.verdict = "holds" if not bad else ("holds with a caveat" if len(bad) < len(fits) else "fails")
    a_, b_ = ([r[k] for r in fits] for k in ("slope", "intercept"))
    c.key = (f"a = {min(a_):.3f} to {max(a_):.3f}, b = {min(b_):+.3f} to {max(b_):+.3f} over {len(fits)} "
             f"estimators; {len(fits) - len(bad)} of {len(fits)} find a line through 0")
    if bad:
        c.lines += ["", "Estimators that do not find a line through the origin: " + "; ".join(bad) + "."]
    c.sources = [f"{src.root}/dataset.nc", "slip modes files of every packing"]
    return c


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
    from fricjam.linearity import across_populations

    rows = across_populations(ds)
    if not rows:
        return ["No (mu, p) of the default study has two populations of n_m; the bimodal-point test is not made."]
    out = ["Where n_m has two populations (fricjam.linearity.across_populations): w*(low n_m) - w*(high n_m) "
           "observed, against the law's a (dz_low - dz_high) and against w* following z alone:", ""]
    out += _table(("mu", "p", "observed", "law", "z only", "chi^2 law", "chi^2 z only"),
                  [(f"{r['mu']:g}", f"{r['p']:.3g}", _pm(r["dw_observed"], r["dw_observed_se"], ".4f"),
                    f"{r['dw_law']:.4f}", f"{r['dw_z_only']:.4f}", f"{r['chi2_law']:.1f}", f"{r['chi2_z']:.1f}")
                   for r in rows])
    return out


def _law_finite_size(src) -> list[str]:
    if not src.finite_size:
        return ["The finite-size study (`snakemake -j2 --configfile configs/finite_size.yaml`) has not run "
                "here: the fits at N = 256 ... 16000 are not on this page."]
    from fricjam.finite_size import censored_fits

    out = ["The finite-size study's censored fits (results/finite_size):", ""]
    out += _table(("packings", "a", "b", "c"),
                  [(k, _interval(f, "slope"), _interval(f, "intercept"), _interval(f, "quadratic"))
                   for k, f in censored_fits(src.finite_size)])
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
              "(fricjam.measures.contact_sliding; mean over modes, then over seeds +- SE): holds if "
              "the share exceeds the mobilized share by 2 SE and the rms ratio is below 1 by 2 SE at "
              "every mu with n_m > 0.05")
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
            ok.append(_beyond(*d) and _beyond(1 - ratio[mu][0], ratio[mu][1]))
        rows.append((f"{mu:g}", f"{nm:.3f}", share[mu][2], _pm(*share[mu][:2]), _pm(*mob[mu][:2]), _pm(*ratio[mu][:2])))
    c.lines = _table(("mu", "n_m", "packings", "slip share at mobilized", "mobilized share of contacts",
                      "rms slip non-mobilized / mobilized"), rows)
    k = int(src.settings.get("config", {}).get("figures", {}).get("fig4", {}).get("vectors", 6))
    c.lines += ["", f"Source: the {k} lowest non-trivial modes of each packing at p = {ps[0]:.3g} "
                f"({src.tree}/vectors/slip/...)."]
    c.verdict = "holds" if ok and all(ok) else ("holds with a caveat" if any(ok) else "fails")
    m0 = mus[0]
    c.key = (f"mu = {m0:g}: {_pm(*share[m0][:2], '.2f')} of the slip at the {_pm(*mob[m0][:2], '.2f')} "
             f"mobilized; rms ratio {_pm(*ratio[m0][:2])}")
    c.sources = ["vectors, packings and classes files at the smallest p"]
    return c


def claim_floppy(src: Sources) -> Claim:
    """10. Floppy modes appear at generalized isostaticity (Maxwell counting)."""
    c = Claim(10, "Floppy modes arise at generalized isostaticity z = 3 + n_m",
              "the number of constraints of the motion is exactly equal to the number of degrees of "
              "freedom only if z = z_iso^m = 3 + n_m --- floppy modes arise at generalized isostaticity",
              "Nature of the low-energy displacements",
              "the counting (fricjam.measures.floppy_bound): the slip treatment's zero and negative "
              "modes beyond the 2 translations and the free spins, in every packing, against "
              "max(0, -N' dz); the frictionless treatment (k_t = 0, 3 N' - N_c) at the smallest p, "
              "where large mu puts z below 4: the stable packings reach only dz > 0, so at best "
              "holds with a caveat: if every count is at least its bound and no packing with dz > 0 "
              "has more than 2 floppy modes (none extensive in N'); fails otherwise")
    if src.default is None:
        return _missing(c, DEFAULT_CMD)
    ds = src.default
    mus, ps = _grid(src)
    s = ds.sel(treatment="slip")
    ok = (ds["converged"].values == 1) & np.isfinite(s["n_zero"].values)
    extra = (s["n_zero"] + s["n_negative"] - 2 - s["n_free_rotations"]).values[ok]
    dz = ds["dz"].values[ok]
    npr = ds["n_nonrattlers"].values[ok]
    bound = np.maximum(-npr * dz, 0)
    below = int(np.sum(extra < bound))
    where = [f"mu = {float(ds['mu'].values[i]):g}, p = {float(ds['p'].values[j]):.3g}, seed {k}: "
             f"{int(v)} (dz = {float(ds['dz'].values[i, j, k]):.3f})"
             for (i, j, k), v in zip(np.argwhere(ok), extra) if v > 0]
    c.lines = [f"Slip treatment, {ok.sum()} packings: dz from {dz.min():.3f} to {dz.max():.3f}; floppy modes "
               f"(zero + negative - 2 - free spins) {int(extra.min())} to {int(extra.max())}; "
               f"{len(where)} packings with any" + (f" ({'; '.join(where)})" if where else "")
               + f"; {below} below the bound.", ""]
    rows, fl_ok = [], []
    for i, mu in enumerate(mus):
        sp = src.spectra("frictionless", mu, ps[0])
        if sp is None:
            continue
        idx = sp["seeds"].astype(int)
        z = ds["z"].values[i, 0, idx]
        n0 = sp["n_zero"] + sp["n_negative"]
        b = np.array([M.floppy_bound("frictionless", n, zz) for n, zz in zip(sp["n_prime"], z)])
        fl_ok.append(bool(np.all(n0 >= b)))
        rows.append((f"{mu:g}", _pm(*_mean_se(z)), _pm(*_mean_se(n0 / sp["n_prime"])), _pm(*_mean_se(b / sp["n_prime"])),
                     _pm(*_mean_se((n0 - b) / sp["n_prime"]), ".4f")))
    if rows:
        c.lines += [f"Frictionless treatment at p = {ps[0]:.3g} (per N'):", ""]
        c.lines += _table(("mu", "z", "zero + negative modes / N'", "bound (3 N' - N_c) / N'", "excess / N' (self-stresses)"), rows)
    c.lines += ["", "A packing at dz > 0 has more constraints than degrees of freedom, so it needs no floppy "
                "mode; the line dz = 0 itself, where the paper's floppy modes appear, is the p -> 0 limit "
                "that no stable packing reaches."]
    stable = int(extra.max()) <= 2 and below == 0 and all(fl_ok)
    c.verdict = "holds with a caveat" if stable else "fails"
    c.key = (f"{int(np.sum(extra > 0))} of {ok.sum()} packings (dz >= {dz.min():.3f}) have a floppy mode; "
             f"counts >= bound in {len(fl_ok) - fl_ok.count(False)} of {len(fl_ok)} frictionless cells")
    c.sources = [f"{src.root}/dataset.nc", "frictionless modes files at the smallest p"]
    return c


def claim_coupling(src: Sources) -> Claim:
    """11. Translations and rotations stay coupled at mu -> 0."""
    c = Claim(11, "At mu -> 0 translations and rotations stay strongly coupled",
              "here translations and rotations remain strongly coupled",
              "Nature of the low-energy displacements",
              "the rotational share of the lowest modes' kinetic energy (fricjam.measures."
              "rotational_share; 0 pure translation, 1 pure spin) at the smallest p per mu, mean "
              "over modes and seeds +- SE: holds if it lies between 0.1 and 0.9 at the smallest mu "
              "(neither the rotational modes in a gap of the ellipsoids' spherical limit nor pure "
              "translations)")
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
    c.verdict = "holds" if 0.1 < m - 2 * e and m + 2 * e < 0.9 else "fails"
    c.key = f"rotational share {_pm(m, e, '.2f')} at mu = {mus[0]:g}"
    c.sources = ["vectors files at the smallest p"]
    return c


CLAIMS = (claim_approach, claim_pressure, claim_damping, claim_limits, claim_plateau, claim_mu_zero,
          claim_kt_zero, claim_law, claim_sliding, claim_floppy, claim_coupling)


def all_claims(src: Sources, n_boot: int = 200) -> list[Claim]:
    return [f(src, n_boot) if f is claim_law else f(src) for f in CLAIMS]


def claims_page(root: str = "results", n_boot: int = 200) -> str:
    """The ledger (module contract): the table of claims, verdicts and key numbers, then one
    section per claim."""
    from fricjam import __version__

    src = Sources(root)
    cl = all_claims(src, n_boot)
    lines = ["# Every claim of the paper, tested", "",
             f"Generated by `python -m fricjam report claims --file {root} --out docs/results/claims.md` "
             f"(fricjam {__version__}; `snakemake -j2 claims` builds what it reads). Means ± standard "
             "errors over seeds; intervals 95 %. Verdicts: " + ", ".join(VERDICTS) + ".", ""]
    lines += _sources_lines(src)
    lines += ["", "## The ledger", ""]
    lines += _table(("#", "claim", "verdict", "key number"), [(k.number, k.title, k.verdict, k.key) for k in cl])
    for k in cl:
        lines += ["", f"## {k.number}. {k.title}", "", f"> \"{k.quote}\" ({k.section})", "",
                  f"**Test.** {k.test}.", "", f"**Verdict: {k.verdict}.**", ""] + k.lines
        lines += ["", f"**Made by** `{k.command}`, then `python -m fricjam report claims`; from "
                  + "; ".join(k.sources) + "." if k.sources else ""]
    return "\n".join(lines) + "\n"


def _sources_lines(src) -> list[str]:
    def state(x, path):
        return f"`{path}`" if x is not None and (not isinstance(x, (dict, list)) or x) else f"`{path}` (not run here)"

    out = ["Sources: the default study " + state(src.default, f"{src.root}/dataset.nc")]
    if src.default is not None:
        out[0] += f" (N = {src.n}, {len(src.seeds)} seeds, protocol tree `{src.tree}`)"
    out += [f"; the approach study {state(src.approach, f'{src.root}/approach/approach.nc')}; the preparation "
            f"study {state(src.preparation, f'{src.root}/preparation/preparation.nc')}; the finite-size study "
            f"{state(src.finite_size, f'{src.root}/finite_size/N*/dataset.nc')}; the speed-error study "
            f"{state(src.speed_error, f'{src.root}/speed_error/speed_error.csv')} (no claim of the paper is "
            "about speed: the page does not use it); protocol scans "
            + (", ".join(f"`{s}`" for s in src.scans) or "(none)") + "."]
    return ["".join(out)]


__all__ = ["Claim", "Sources", "VERDICTS", "CLAIMS", "all_claims", "claims_page", "packing_w_stars",
           "estimator_sets", "estimator_fits", "synthetic_bias"] + [f.__name__ for f in CLAIMS]
