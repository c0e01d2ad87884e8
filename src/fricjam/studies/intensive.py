"""Is the preparation's n_m intensive? z, n_m and dz against the box size N, per protocol.

Contract
--------
The intensive study (``configs/intensive.yaml``, ``study: intensive``) is a preparation study
(:mod:`fricjam.studies.preparation`) whose design varies the box: every protocol at every N of
``preparation.sizes``. Its table (``results/intensive/intensive.nc``, kind ``preparation``)
has the preparation table's variables over (protocol, N, mu, p, seed), with n_near and m_mean
(the mobilization near the Coulomb threshold) beside n_m.

* :func:`size_test`: for one protocol, quantity and (mu, p): the largest difference between
  two sizes in units of its standard error, max |q(N_a) - q(N_b)| / sqrt(se_a^2 + se_b^2),
  and the pair; the protocol's q is N-independent there within k SE if that is <= k.
* :func:`log_slope`: d q / d log10 N by weighted least squares over the sizes, with its SE:
  a finite-size trend, and (from N = 1000 to the largest N) the correction to a study at
  N = 1000.
* :func:`protocol_verdicts`: per protocol, the points where z and n_m stay within 2 SE.
* :func:`size_law`: q against N by the two laws q = q_inf + c N^(-x) and q = a + b log10 N,
  weighted least squares on the per-N means, compared by AIC (chi^2 + 2 parameters); q_inf with
  a 95 % bootstrap interval over the seeds of every N where the power law wins, else "no limit"
  within the sizes (issue #40).
* :func:`size_steps`: q(N_b) - q(N_a) between consecutive sizes, pooled over the protocols
  (inverse-variance weights; every protocol's seeds are its own): a finite-size correction
  that converges shrinks from one step to the next (as N^-1/2, the step from 1000 to 4000 is
  half the step from 256 to 1000), one that grows has not begun to converge.
* :func:`study` gives every number of the study's page in one :class:`IntensiveStudy`;
  :func:`fricjam.pages.report.intensive_page` writes it.

Units: z, n_m, dz, n_near per non-rattler; m dimensionless; N discs.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from fricjam.studies.preparation_design import BASE

K_SE = 2.0  # "equal within 2 SE"


def _series(ds, protocol, q, mu, p):
    s = ds.sel(protocol=protocol, mu=mu, p=p)
    return s["N"].values, s[f"{q}_mean"].values, s[f"{q}_se"].values


def size_test(ds, protocol: str, q: str, mu: float, p: float) -> tuple:
    """(largest |difference| / SE between two sizes, N_a, N_b, difference q(N_b) - q(N_a)) over
    the sizes run; NaN for fewer than two sizes with a standard error."""
    ns, m, e = _series(ds, protocol, q, mu, p)
    ok = np.flatnonzero(np.isfinite(m) & np.isfinite(e))
    best = (np.nan, np.nan, np.nan, np.nan)
    for a, b in itertools.combinations(ok, 2):
        se = float(np.hypot(e[a], e[b]))
        if se > 0:
            t = abs(m[b] - m[a]) / se
            if not t <= best[0]:
                best = (float(t), int(ns[a]), int(ns[b]), float(m[b] - m[a]))
    return best


def log_slope(ds, protocol: str, q: str, mu: float, p: float, n_min: int = 0) -> tuple:
    """(d q / d log10 N, SE) by weighted least squares over the sizes >= n_min (NaN for fewer
    than two)."""
    return weighted_log_slope(*_series(ds, protocol, q, mu, p), n_min)


def weighted_log_slope(ns, m, e, n_min: int = 0) -> tuple:
    """(d q / d log10 N, SE) of per-N means m with errors e by weighted least squares over the
    sizes ns >= n_min (NaN for fewer than two)."""
    ns, m, e = (np.asarray(v, float) for v in (ns, m, e))
    ok = np.isfinite(m) & np.isfinite(e) & (e > 0) & (ns >= n_min)
    if ok.sum() < 2:
        return np.nan, np.nan
    x, y, w = np.log10(ns[ok]), m[ok], 1.0 / e[ok] ** 2
    xm = np.sum(w * x) / np.sum(w)
    sxx = np.sum(w * (x - xm) ** 2)
    slope = np.sum(w * (x - xm) * (y - np.sum(w * y) / np.sum(w))) / sxx
    return float(slope), float(1.0 / np.sqrt(sxx))


X_MAX = 2.0  # the largest exponent of the power law (a 1/N correction is x = 1)


def _fit_laws(n, mean, se):
    """(power fit (q_inf, c, x, chi2), log fit (a, b, chi2)) of per-N means with errors se."""
    from scipy.optimize import curve_fit

    n, mean, se = (np.asarray(v, float) for v in (n, mean, se))
    w = np.maximum(se, 1e-12)
    lg = np.log10(n)
    X = np.column_stack([np.ones_like(lg), lg])
    ab = np.linalg.lstsq(X / w[:, None], mean / w, rcond=None)[0]
    chi_log = float(np.sum(((X @ ab - mean) / w) ** 2))
    law = lambda N, q, c, x: q + c * (N / 1000.0) ** (-x)  # noqa: E731
    best = None
    for x0 in (0.25, 0.5, 1.0):
        try:
            par, _ = curve_fit(law, n, mean, p0=(mean[-1], mean[0] - mean[-1], x0), sigma=w,
                               absolute_sigma=True, bounds=([-np.inf, -np.inf, 1e-3], [np.inf, np.inf, X_MAX]),
                               maxfev=20000)
        except (RuntimeError, ValueError):
            continue
        chi = float(np.sum(((law(n, *par) - mean) / w) ** 2))
        if best is None or chi < best[3]:
            best = (*map(float, par), chi)
    return best, (float(ab[0]), float(ab[1]), chi_log)


def size_law(samples: dict, n_boot: int = 400, seed: int = 0) -> dict:
    """The finite-size law of one quantity from samples {N: per-seed values} (>= 4 sizes, >= 2
    seeds each): the power fit (q_inf, c, x) and the log fit (a, b) with their chi^2 and AIC,
    which wins (AIC lower by >= 2, else 'neither'), and q_inf's 95 % bootstrap interval (seeds
    resampled within each N; NaN where the power law does not win, or a resample's x reaches
    its bound). NaNs for too few sizes."""
    ns = sorted(k for k, v in samples.items() if np.isfinite(v).sum() >= 2)
    out = dict(sizes=ns, q_inf=np.nan, q_inf_low=np.nan, q_inf_high=np.nan, winner="too few sizes")
    if len(ns) < 4:
        return out
    vals = [np.asarray(samples[k], float)[np.isfinite(samples[k])] for k in ns]
    mean = np.array([v.mean() for v in vals])
    se = np.array([v.std(ddof=1) / np.sqrt(v.size) for v in vals])
    power, log = _fit_laws(ns, mean, se)
    aic_p = power[3] + 2 * 3 if power else np.inf
    aic_l = log[2] + 2 * 2
    winner = "power" if aic_p <= aic_l - 2 else "log" if aic_l <= aic_p - 2 else "neither"
    out.update(mean=mean, se=se, power=power, log=log, aic_power=aic_p, aic_log=aic_l, winner=winner)
    if winner != "power":
        return out
    rng = np.random.default_rng(seed)
    draws = []
    for _ in range(n_boot):
        b = [v[rng.integers(0, v.size, v.size)] for v in vals]
        m = np.array([x.mean() for x in b])
        e = np.array([max(x.std(ddof=1), 1e-12) / np.sqrt(x.size) for x in b])
        f = _fit_laws(ns, m, e)[0]
        draws.append(f[0] if f and f[2] < X_MAX * (1 - 1e-6) and f[2] > 1e-3 * (1 + 1e-6) else np.nan)
    draws = np.asarray(draws)
    out["q_inf"] = power[0]
    if np.isfinite(draws).mean() >= 0.95:
        out["q_inf_low"], out["q_inf_high"] = map(float, np.nanpercentile(draws, [2.5, 97.5]))
    return out


def protocol_verdicts(ds) -> dict:
    """{protocol: {q: [(mu, p, t, N_a, N_b, diff), ...]}} for q in z, n_m, dz, n_high."""
    out = {}
    qs = [q for q in ("z", "n_m", "dz", "n_high") if f"{q}_mean" in ds]
    for name in ds["protocol"].values:
        out[str(name)] = {q: [(mu, p, *size_test(ds, str(name), q, mu, p)) for mu, p in points(ds)] for q in qs}
    return out


def _same_packings(x, y) -> bool:
    """Two protocols' per-seed values at one size are the same packings (bit-equal, e.g.
    barostat_time_ref_n = N at N, the base protocol)."""
    return bool(np.any(np.isfinite(x)) and np.array_equal(x, y, equal_nan=True))


def size_steps(ds, q: str, mu: float, p: float) -> list[tuple]:
    """[(N_a, N_b, pooled q(N_b) - q(N_a), its SE, protocols pooled)] over consecutive sizes; a
    protocol whose packings at N_a or N_b are another's (:func:`_same_packings`) is left out,
    so that no packing counts twice."""
    s = ds.sel(mu=mu, p=p)
    m, e, ns = s[f"{q}_mean"].values, s[f"{q}_se"].values, [int(n) for n in s["N"].values]
    per = s[q].values  # (protocol, N, seed)
    out = []
    for a in range(len(ns) - 1):
        keep = []
        for k in range(m.shape[0]):
            if not any(_same_packings(per[k, c], per[j, c]) for j in keep for c in (a, a + 1)):
                keep.append(k)
        d, se = m[keep, a + 1] - m[keep, a], np.hypot(e[keep, a + 1], e[keep, a])
        ok = np.isfinite(d) & np.isfinite(se) & (se > 0)
        if ok.any():
            w = 1.0 / se[ok] ** 2
            out.append((ns[a], ns[a + 1], float(np.sum(w * d[ok]) / w.sum()), float(1.0 / np.sqrt(w.sum())),
                        int(ok.sum())))
    return out


def intensive_protocols(ds, q=("z", "n_m")) -> list[str]:
    """The protocols whose every q stays within K_SE standard errors across the sizes at every
    (mu, p) with at least two sizes."""
    good = []
    for name, res in protocol_verdicts(ds).items():
        ts = [r[2] for k in q for r in res[k] if np.isfinite(r[2])]
        if ts and max(ts) <= K_SE:
            good.append(name)
    return good


def points(ds) -> list[tuple]:
    """The table's (mu, p), mu outer: the order of protocol_verdicts' rows."""
    return [(float(mu), float(p)) for mu in ds["mu"].values for p in ds["p"].values]


def cause_rows(ds, base: str = BASE) -> list[tuple]:
    """Per candidate protocol and point: (name, mu, p, (base slope, SE), (candidate slope, SE),
    (difference, SE), verdict) of d n_m / d log10 N against the base's (weighted least squares):
    'flattens it' (the candidate's slope within K_SE SE of 0 where the base's is not), 'changes
    the trend' (the slopes differ by more than K_SE SE), else 'same trend as the base'."""
    rows = []
    for name in (str(n) for n in ds["protocol"].values):
        if name == base:
            continue
        for mu, p in points(ds):
            sb, eb = log_slope(ds, base, "n_m", mu, p)
            sc, ec = log_slope(ds, name, "n_m", mu, p)
            d, e = sc - sb, float(np.hypot(ec, eb))
            verdict = ("-" if not np.isfinite(d) else "flattens it" if abs(sc) <= K_SE * ec and abs(sb) > K_SE * eb
                       else "changes the trend" if abs(d) > K_SE * e else "same trend as the base")
            rows.append((name, mu, p, (sb, eb), (sc, ec), (d, e), verdict))
    return rows


def correction_rows(ds, base: str = BASE) -> list[tuple]:
    """(mu, p, q, q(N_max) - q(1000), its SE) of the base protocol for q in dz, n_m, z; [] without
    N = 1000 and a larger N."""
    ns = [int(n) for n in ds["N"].values]
    big, rows = max(ns), []
    for mu, p in points(ds):
        for q in ("dz", "n_m", "z"):
            s = ds.sel(protocol=base, mu=mu, p=p)
            if 1000 in ns and big > 1000:
                d = float(s[f"{q}_mean"].sel(N=big) - s[f"{q}_mean"].sel(N=1000))
                e = float(np.hypot(s[f"{q}_se"].sel(N=big), s[f"{q}_se"].sel(N=1000)))
                rows.append((mu, p, q, d, e))
    return rows


@dataclass(frozen=True)
class IntensiveStudy:
    """Every number of the intensive study's page (:func:`study`): table = the study's table
    (fricjam.studies.preparation.preparation_table over sizes; its per-cell means are printed as
    they are), verdicts = :func:`protocol_verdicts`, intensive / intensive_high = the protocols
    N-independent in (z, n_m) / (z, n_high), causes = :func:`cause_rows`, steps = {(q, mu, p):
    :func:`size_steps`}, corrections = :func:`correction_rows`, points = :func:`points`."""
    table: object
    verdicts: dict
    intensive: list
    intensive_high: list
    causes: list
    steps: dict
    corrections: list
    points: list


def study(ds) -> IntensiveStudy:
    """The intensive study's numbers from its table, in one pass."""
    steps = {(q, mu, p): size_steps(ds, q, mu, p) for q in ("z", "n_m", "n_high") for mu, p in points(ds)
             if f"{q}_mean" in ds}
    return IntensiveStudy(table=ds, verdicts=protocol_verdicts(ds), intensive=intensive_protocols(ds),
                          intensive_high=intensive_protocols(ds, ("z", "n_high")) if "n_high_mean" in ds else [],
                          causes=cause_rows(ds), steps=steps, corrections=correction_rows(ds), points=points(ds))


__all__ = ["size_law", "size_test", "log_slope", "weighted_log_slope", "protocol_verdicts", "size_steps",
           "intensive_protocols", "K_SE", "cause_rows", "correction_rows", "points", "IntensiveStudy", "study"]
