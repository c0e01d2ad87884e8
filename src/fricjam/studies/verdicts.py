"""The rules of the claims ledger: one pure function per claim, from its numbers to a verdict.

Contract
--------
Each ``rule_<name>`` takes the few numbers its claim is decided by (plain floats, booleans and
lists, so that a test can construct them; NaN where a number could not be measured) and
returns ``(verdict, reason)``: the verdict one of :data:`VERDICTS`, the reason one sentence
with the numbers that decided it. :data:`RULES` holds each rule's statement, the sentence
the ledger prints (fricjam.pages.claims) and that the function implements; every one of the four
outcomes is reachable from some input, and tests/test_claims.py holds an input that must give
"fails" and one that must give "holds" for each rule.

Conventions: "by 2 SE" is |d| > 2 SE (fricjam.text.beyond); a 95 % interval is (lo, hi);
equivalence claims (a quantity equal to the paper's value) use a margin fixed here, before
the numbers, never "within 2 SE", so that a smaller SE alone cannot turn "holds" into
"fails"; too little data gives "not tested here" with its reason, never "fails".
Units: w = omega / p^(1/6); dz, z, n_m dimensionless.
"""
from __future__ import annotations

import math

from fricjam.text import beyond

VERDICTS = ("holds", "holds with a caveat", "fails", "not tested here", "not decided")
# "not decided": the claim was measured, but the measurement's control (the known answer put
# through the same pipeline) does not support a verdict, or the data that could make it fail
# (a second N) is missing; a "fails" is a finding only when its controls pass
HOLDS, CAVEAT, FAILS, UNTESTED, UNDECIDED = VERDICTS

DZ0_WIDTH = 0.05  # claim 1: a limit dz0 counts as measured when its 95 % interval is this narrow
N_M_MARGIN = 0.1  # claim 4: n_m(mu -> 0) equals 1 within this margin
SLOPE_FLAT = 0.5  # claim 5: d ln D / d ln w below this is nearer a plateau (0) than Debye (1)
DEBYE_MARGIN = 0.5  # claim 12: the exponent of D ~ w^s below w* equals 1 within this margin
SHARE_MARGIN = 0.05  # claim 14: the mobilized share of contacts equals 1/2 within this margin
SCALING_MARGIN = 0.05  # claim 17: two DOS agree when at most this share of all modes changes bin
LEFT_TOL = 1e-3  # claim 15: dz >= -LEFT_TOL (the classification's convergence tolerance)

RULES = {
    "approach": "read on the gentleness ladder (configs/gentle.yaml), whose fits carry two controls, "
                "the known limits put through the same fit (dz0 -> 0 at mu = 1000, z0 - 4 -> 0 at mu = 0): "
                "the gentlest rung whose controls pass is the one read (fricjam.studies.gentle.GENTLEST_RULE); "
                "fails where at that rung dz0's 95 % interval excludes 0 at N = 256 and at N = 1000, and the "
                "finite-size study's dz0 interval excludes 0 at every N it has; holds if at every mu the "
                f"interval contains 0 and is no wider than {DZ0_WIDTH} at N = 256 and at N = 1000; holds with a "
                "caveat if so at N = 256 and N = 1000 has not run; not decided if no rung's controls pass, the "
                f"ladder has not run, an interval excludes 0 at one N only, or one is wider than {DZ0_WIDTH} "
                "(too wide to tell 0 from the approach study's dz0)",
    "pressure": "two modes of n_m at a point: its largest gap splits the seeds into two groups of at "
                "least 2, wider than the range of either group and than 1/N', with dBIC > 0 and "
                "p < 0.05; fails if z falls with p by 2 SE at some mu or no point has two modes; "
                "holds if z rises by 2 SE at every mu and some mu has two modes at 2 or more "
                "pressures (a range); holds with a caveat otherwise (z flat within 2 SE somewhere, or "
                "two modes at one pressure per mu only); not tested with fewer than 4 seeds a point",
    "damping": "fails if d n_m / d log10 gamma is < 0 by 2 SE at some point and > 0 by 2 SE at none; "
               "holds if it is > 0 by 2 SE somewhere and < 0 by 2 SE nowhere; holds with a caveat if "
               "both occur, or if it differs from 0 by 2 SE nowhere",
    "limits": f"n_m -> 1 as mu -> 0: holds if the 95 % interval of n0 lies inside 1 +- {N_M_MARGIN}, "
              "fails if it lies wholly outside, and z -> 3 as mu -> infinity: z - 3 falls as p -> 0 "
              "(alpha's interval above 0), fails if it rises (below 0); holds if both hold, fails if "
              "either fails, holds with a caveat otherwise (an interval across the margin or across 0)",
    "plateau": f"fails if at the smallest p the slip DOS's slope s = d ln D / d ln w over 0.1-1 is "
               f">= {SLOPE_FLAT} at some mu; holds if s < {SLOPE_FLAT} at every mu, s falls from the "
               "largest to the smallest p by 2 SE at every mu (the plateau forms as the line is "
               "approached) and the elastic s exceeds the slip s by 2 SE at the smallest mu; holds with "
               "a caveat if s < 0.5 everywhere but one of the other two is not shown",
    "mu_zero": "fails if the slip DOS does not converge as mu -> 0 (the distance between the DOS of "
               "the two smallest mu is not below that of the next pair by 2 SE); holds if it converges "
               "and at the smallest mu the elastic DOS is further from the k_t = 0 DOS than the slip "
               "DOS by 2 SE (the elastic limit stays singular); holds with a caveat if it converges "
               "but the elastic one is not shown to stay apart",
    "kt_zero": "holds if the soft treatment's modes below w = 0.2 match the frictionless treatment's "
               "(N' spins) within 1 % of N' in every packing and its DOS above 0.2 is nearer the "
               "frictionless one than slip's by 2 SE; fails if neither; holds with a caveat if one",
    "law": "on the primary estimator (w* at the study's h, censored, weighted): fails if a <= 0 or "
           "the 95 % interval of b, of the curvature c, or of the residual slope in log10 mu or in "
           "log10 p excludes 0, or at a point with two populations of n_m (one z, two dz) the "
           "difference of their w* is within 2 SE of w* following z alone and not of the law's; "
           "holds if all pass and every other estimator (h/2, h -> 0, "
           "resolved only, unweighted) passes a > 0 and b, c containing 0; holds with a caveat if "
           "the primary passes and another estimator does not; the law is not tested below the "
           "smallest resolved dz (four 95 % intervals: a noisy exact law fails one of them by chance "
           "in about 19 % of studies, so the page gives each interval)",
    "sliding": "holds if at every mu with n_m > 0.05 the mobilized contacts carry more of the lowest "
               "modes' slip than their share of contacts by 2 SE and the rms slip at non-mobilized "
               "over mobilized contacts is below 1 by 2 SE; fails if this holds at no such mu; holds "
               "with a caveat if at some",
    "floppy": "on doctored slip matrices across dz = 0 (a random share of the sticking contacts made "
              "sliding): fails if any matrix with dz < 0 has fewer zero and negative modes than the "
              "Maxwell bound -N' dz, or any with dz > 0 has floppy modes beyond the 2 translations "
              "and the free spins in more than 1 % of N'; holds if neither happens and both sides of "
              "dz = 0 are sampled; holds with a caveat if one side only",
    "coupling": "holds if the rotational share of the lowest modes' kinetic energy at the smallest mu "
                "lies inside (0.1, 0.9) by 2 SE; fails if outside by 2 SE; holds with a caveat if "
                "its interval reaches across 0.1 or 0.9",
    "debye": f"below w*, D ~ w^s with s from the integrated count between w*/4 and w*: holds if the "
             f"95 % interval of s lies inside 1 +- {DEBYE_MARGIN} at every tested point, fails if it "
             "lies wholly outside at some point; holds with a caveat otherwise; tested where w*/4 "
             "is above the lowest mode and the counts hold >= 1 mode a packing",
    "w_star_p": "at fixed mu, the slope of w* against log10 p over the resolved (mu, p): holds if > 0 "
                "by 2 SE at every mu with 2 or more resolved pressures, fails if < 0 by 2 SE at some "
                "mu, holds with a caveat otherwise",
    "half_mobilized": f"at the smallest mu and p, the share of contacts that are fully mobilized, "
                      f"n_m / (z / 2), equals 1/2 (n_m -> 1 at z -> 4): holds if its 95 % interval lies "
                      f"inside 1/2 +- {SHARE_MARGIN}, fails if wholly outside, holds with a caveat "
                      "otherwise",
    "normal": "in the lowest modes the motion at fully mobilized contacts is tangential: the rms "
              "normal relative displacement there over the rms tangential slip; holds if its mean + 2 SE "
              "is below 0.1 at every mu with n_m > 0.05, fails if its mean - 2 SE exceeds 0.5 at some such "
              "mu, holds with a caveat otherwise",
    "scaling": "over pairs of (mu, p) cells a decade or more apart in p whose mean dz agree within "
               "0.03: the total-variation distance D_w of their DOS in w = omega / p^(1/6) (shares of "
               "all modes) and D_omega of the same in omega; fails if at some pair D_w exceeds D_omega "
               f"by more than {SCALING_MARGIN} by 2 SE (the rescaling moves the DOS apart); holds if at "
               f"every pair D_omega exceeds D_w by 2 SE (the softening is there and w removes it) and "
               f"D_w is below {SCALING_MARGIN} by 2 SE (in w they agree); holds with a caveat otherwise; "
               "not tested without such a pair",
    "left_of_line": f"fails if any converged packing has dz < -{LEFT_TOL:g} (left of the line, where a "
                    "rigid packing cannot be); holds otherwise",
}


AS_N_GROWS = ("as N grows (claims 1, 2, 4, 8; the finite-size study): the claim's numbers at the "
              "largest N that has their pressure (the grid's largest, and the largest at N = 1000's "
              "smallest pressure, with a point beyond the grid there) are set beside N = 1000 of the "
              "same study; where one differs by 2 SE, a "
              "verdict that holds at N = 1000 becomes \"holds with a caveat\" (holds at N = 1000, open as "
              "N grows); \"fails\" and \"not tested here\" stand; without the study, the verdict is the "
              "N = 1000 one")


def as_n_grows(verdict: str, reason: str, diffs: list) -> tuple[str, str]:
    """The verdict at N = 1000 read as N grows (AS_N_GROWS). diffs: (label, q(largest N) -
    q(1000), SE) per number the claim is decided by; [] where the finite-size study has not run."""
    ok = [(k, d, e) for k, d, e in diffs if _finite(d, e)]
    apart = [k for k, d, e in ok if beyond(abs(d), e)]
    if not ok or not apart or verdict in (FAILS, UNTESTED):
        return verdict, reason
    return CAVEAT, (f"{verdict} at N = 1000, open as N grows: {', '.join(apart)} differ at a larger N by 2 SE; "
                    + reason)


def _finite(*xs) -> bool:
    return all(x is not None and math.isfinite(x) for x in xs)


def _against_margin(lo, hi, value, margin) -> str:
    """Where the interval (lo, hi) lies against value +- margin: inside, outside or across."""
    a, b = value - margin, value + margin
    return "inside" if _inside(lo, hi, a, b) else "outside" if _outside(lo, hi, a, b) else "across"


def _inside(lo, hi, a, b) -> bool:
    return a <= lo and hi <= b


def _outside(lo, hi, a, b) -> bool:
    return hi < a or lo > b


def rule_approach(controls: dict, gentlest, dz0: dict, fs_dz0: dict | None = None) -> tuple[str, str]:
    """controls: {rung: True (every control holds its known limit), False (one excludes it) or
    None (no control fitted)}, {} where the ladder has not run; gentlest: the rung read (None if
    no rung's controls pass); dz0: {mu: {N: (lo, hi)}} at that rung; fs_dz0: {mu: [(lo, hi) per
    N]} of the finite-size study ({} where it has not run)."""
    if not controls:
        return UNDECIDED, ("the fit has no control: the gentleness ladder (configs/gentle.yaml, the known limits "
                           "through the same fit) has not run")
    if gentlest is None:
        bad = [r for r, ok in controls.items() if ok is False]
        return UNDECIDED, (f"no rung's controls pass ({len(bad)} of {len(controls)} rungs have a control whose "
                           "interval excludes its known limit, the others none fitted): the fit cannot decide")
    excl = lambda i: i is not None and _finite(*i) and i[0] > 1e-9  # noqa: E731
    fs = fs_dz0 or {}
    failing, one_n, wide, fitted = [], [], [], 0
    for mu, by_n in dz0.items():
        got = {n: i for n, i in by_n.items() if i is not None and _finite(*i)}
        fitted += bool(got)
        if any(excl(i) for i in got.values()):
            fs_reach = any(_finite(lo, hi) and lo <= 1e-9 for lo, hi in fs.get(mu, []))
            (failing if excl(got.get(256)) and excl(got.get(1000)) and not fs_reach else one_n).append(mu)
        elif any(hi - lo > DZ0_WIDTH for lo, hi in got.values()):
            wide.append((mu, max(hi - lo for lo, hi in got.values())))
    if not fitted:
        return UNDECIDED, f"rung {gentlest}: no mu has a fitted dz0"
    ns = sorted({n for by_n in dz0.values() for n, i in by_n.items() if i is not None and _finite(*i)})
    at = f"rung {gentlest} at N = {', '.join(map(str, ns))} (its controls pass)"
    mus = lambda ms: ", ".join(f"{m:g}" for m in ms)  # noqa: E731
    if failing:
        return FAILS, f"{at}: dz0's interval excludes 0 at N = 256 and 1000 at mu = {mus(failing)}"
    if one_n:
        return UNDECIDED, (f"{at}: dz0's interval excludes 0 at mu = {mus(one_n)} but not at both N = 256 and 1000 "
                           "(or the finite-size study's reaches 0)")
    if wide:
        return UNDECIDED, (f"{at}: dz0's interval contains 0 at every mu but is too wide to decide at mu = "
                           + ", ".join(f"{m:g} ({w:.3f})" for m, w in wide) + f", wider than {DZ0_WIDTH}")
    if 1000 not in ns:
        return CAVEAT, (f"{at}: dz0's interval contains 0 and is no wider than {DZ0_WIDTH} at every mu; "
                        "N = 1000 has not run")
    return HOLDS, f"{at}: dz0's interval contains 0 and is no wider than {DZ0_WIDTH} at every mu"


def two_modes(x, floor: float) -> tuple[bool, int, int]:
    """(two modes, n_low, n_high) of a sample by its largest gap (the rule of 'pressure'):
    at least 2 values on each side and a gap wider than either side's range and than floor."""
    xs = sorted(v for v in x if math.isfinite(v))
    if len(xs) < 4:
        return False, len(xs), 0
    gaps = [b - a for a, b in zip(xs, xs[1:])]
    k = max(range(len(gaps)), key=gaps.__getitem__) + 1
    lo, hi = xs[:k], xs[k:]
    ok = len(lo) >= 2 and len(hi) >= 2 and gaps[k - 1] > max(lo[-1] - lo[0], hi[-1] - hi[0], floor)
    return ok, len(lo), len(hi)


def rule_pressure(z_rise: list, modes: dict) -> tuple[str, str]:
    """z_rise: per mu (d, se) of z(largest p) - z(smallest p); modes: {mu: [two modes (bool)
    per pressure with >= 4 seeds]} (two_modes and the dataset's dBIC and p-value)."""
    tested = {m: v for m, v in modes.items() if v}
    if not tested or not any(_finite(d, e) for d, e in z_rise):
        return UNTESTED, "fewer than 4 seeds at every point (or one pressure): the modes of n_m are not tested"
    fall = sum(1 for d, e in z_rise if _finite(d, e) and beyond(-d, e))
    rise = sum(1 for d, e in z_rise if _finite(d, e) and beyond(d, e))
    count = {m: sum(v) for m, v in tested.items()}
    if fall or not any(count.values()):
        return FAILS, (f"z falls with p at {fall} mu" if fall else "no point has two modes of n_m")
    ranged = [m for m, c in count.items() if c >= 2]
    if rise == len(z_rise) and ranged:
        return HOLDS, f"z rises at every mu; two modes at >= 2 pressures at mu = {', '.join(f'{m:g}' for m in ranged)}"
    return CAVEAT, (f"z rises by 2 SE at {rise} of {len(z_rise)} mu; two modes at one pressure per mu at most"
                    if not ranged else f"z rises by 2 SE at {rise} of {len(z_rise)} mu only")


def rule_damping(slopes: list) -> tuple[str, str]:
    """slopes: (d n_m / d log10 gamma, SE) per (N, family, mu, p)."""
    ok = [(d, e) for d, e in slopes if _finite(d, e)]
    if not ok:
        return UNTESTED, "no damping family with two dampings"
    pos = sum(1 for d, e in ok if beyond(d, e))
    neg = sum(1 for d, e in ok if beyond(-d, e))
    if neg and not pos:
        return FAILS, f"n_m falls with the damping at {neg} of {len(ok)} points and rises at none"
    if pos and not neg:
        return HOLDS, f"n_m rises with the damping at {pos} of {len(ok)} points and falls at none"
    return CAVEAT, f"n_m rises at {pos} and falls at {neg} of {len(ok)} points (by 2 SE)"


def rule_limits(n0_interval: tuple, alpha_interval: tuple) -> tuple[str, str]:
    """n0_interval: 95 % interval of n_m's mu -> 0 limit; alpha_interval: of alpha in
    z - 3 = A p^alpha at the largest mu."""
    lo, hi = n0_interval
    a_lo, a_hi = alpha_interval
    if not (_finite(lo, hi) or _finite(a_lo, a_hi)):
        return UNTESTED, "neither limit is measured (three mu a decade apart, 3 pressures)"
    fails = []
    if _finite(lo, hi) and _outside(lo, hi, 1 - N_M_MARGIN, 1 + N_M_MARGIN):
        fails.append(f"n0 in [{lo:.3f}, {hi:.3f}], outside 1 +- {N_M_MARGIN}")
    if _finite(a_lo, a_hi) and a_hi < 0:
        fails.append("z - 3 rises as p -> 0")
    if fails:
        return FAILS, "; ".join(fails)
    n_ok = _finite(lo, hi) and _inside(lo, hi, 1 - N_M_MARGIN, 1 + N_M_MARGIN)
    z_ok = _finite(a_lo, a_hi) and a_lo > 0
    if n_ok and z_ok:
        return HOLDS, f"n0 in [{lo:.3f}, {hi:.3f}], inside 1 +- {N_M_MARGIN}; z - 3 falls as p -> 0"
    return CAVEAT, ("n0's interval " + (f"[{lo:.3f}, {hi:.3f}] reaches across the margin" if _finite(lo, hi)
                                        else "is not measured")
                    + ("" if z_ok else "; z - 3 is not shown to fall"))


def rule_plateau(slip_s: list, s_fall: list, gap: tuple) -> tuple[str, str]:
    """slip_s: per mu s at the smallest p; s_fall: per mu (s(largest p) - s(smallest p), SE);
    gap: (elastic s - slip s, SE) at the smallest mu."""
    known = [s for s in slip_s if _finite(s)]
    if not known:
        return UNTESTED, "no slip spectrum at the smallest p"
    steep = sum(1 for s in known if s >= SLOPE_FLAT)
    if steep:
        return FAILS, f"s >= {SLOPE_FLAT} at {steep} of {len(known)} mu at the smallest p"
    falls = all(_finite(d, e) and beyond(d, e) for d, e in s_fall) and bool(s_fall)
    sep = _finite(*gap) and beyond(*gap)
    if falls and sep:
        return HOLDS, f"s < {SLOPE_FLAT} at every mu, falling toward the line, and elastic above slip"
    return CAVEAT, (f"s < {SLOPE_FLAT} at every mu; " + ("" if falls else "s does not fall toward the line "
                    "by 2 SE at every mu") + ("" if sep else ("; " if not falls else "") + "elastic not above slip by 2 SE"))


def rule_mu_zero(slip_step: tuple, elastic_gap: tuple) -> tuple[str, str]:
    """slip_step: (distance of the next pair of mu - distance of the smallest pair, SE) of the
    slip DOS; elastic_gap: (elastic - slip distance to the k_t = 0 DOS at the smallest mu, SE)."""
    if not _finite(*slip_step):
        return UNTESTED, "fewer than three mu with slip spectra at the smallest p"
    if not beyond(*slip_step):
        return FAILS, f"the slip DOS does not converge as mu -> 0 (step {slip_step[0]:+.3f} +- {slip_step[1]:.3f})"
    if _finite(*elastic_gap) and beyond(*elastic_gap):
        return HOLDS, "the slip DOS converges as mu -> 0 and the elastic one stays apart from it"
    return CAVEAT, "the slip DOS converges as mu -> 0; the elastic one is not shown to stay apart"


def rule_kt_zero(counts_ok: bool | None, gap: tuple) -> tuple[str, str]:
    """counts_ok: every packing's soft modes below 0.2 within 1 % of N' of the frictionless
    ones (None: not measured); gap: (slip - soft distance to the frictionless DOS, SE)."""
    if counts_ok is None or not _finite(*gap):
        return UNTESTED, "the soft and frictionless spectra at the smallest mu and p are missing"
    near = beyond(*gap)
    if counts_ok and near:
        return HOLDS, "the spins' count and the DOS above 0.2 both tend to the frictionless ones"
    if counts_ok or near:
        return CAVEAT, "the count matches" if counts_ok else "the DOS is nearer; the count does not match"
    return FAILS, "neither the count nor the DOS tends to the frictionless one"


def _passes(fit: dict, full: bool) -> bool:
    keys = ("intercept", "quadratic") + (("mu_slope", "p_slope") if full else ())
    def contains0(k):
        lo, hi = fit.get(k + "_low", math.nan), fit.get(k + "_high", math.nan)
        return _finite(lo, hi) and lo <= 0 <= hi
    return _finite(fit.get("slope_low", math.nan)) and fit["slope_low"] > 0 and all(contains0(k) for k in keys)


def rule_law(primary: dict | None, others: list, populations: list) -> tuple[str, str]:
    """primary: the primary estimator's fit (fricjam.studies.linearity.linearity_report keys with
    _low / _high); others: the other estimators' fits; populations: per point with two
    populations of n_m (observed difference of w*, its SE, the law's difference, z alone's)."""
    if primary is None or not _finite(primary.get("slope", math.nan)):
        return UNTESTED, "fewer than 3 resolved packings: no fit"
    bad = [k for k in ("intercept", "quadratic", "mu_slope", "p_slope")
           if not (_finite(primary.get(k + "_low", math.nan), primary.get(k + "_high", math.nan))
                   and primary[k + "_low"] <= 0 <= primary[k + "_high"])]
    if primary.get("slope_low", math.nan) <= 0:
        bad.insert(0, "slope")
    worse = sum(1 for d, e, law, z in populations if _finite(d, e, law, z)
                and abs(d - z) <= 2 * e < abs(d - law))
    if bad or worse:
        what = [f"{k} excludes 0" if k != "slope" else "a <= 0" for k in bad]
        what += [f"z alone explains the populations' w* and the law does not at {worse} point(s)"] if worse else []
        return FAILS, "primary estimator: " + "; ".join(what)
    disagree = sum(1 for f in others if not _passes(f, full=False))
    if disagree:
        return CAVEAT, f"the primary estimator passes; {disagree} of {len(others)} others do not find a line through 0"
    return HOLDS, "the primary estimator passes every part of the rule and every other estimator finds a line through 0"


def rule_sliding(per_mu: list) -> tuple[str, str]:
    """per_mu: for each mu with n_m > 0.05: (share - mobilized share, SE, 1 - rms ratio, SE)."""
    ok = [r for r in per_mu if _finite(*r)]
    if not ok:
        return UNTESTED, "no eigenvectors at a mu with n_m > 0.05"
    good = sum(1 for d, e, q, f in ok if beyond(d, e) and beyond(q, f))
    if good == len(ok):
        return HOLDS, f"mobilized contacts slide and the others roll at all {len(ok)} mu"
    return (CAVEAT if good else FAILS), f"at {good} of {len(ok)} mu"


def rule_floppy(rows: list, n_prime_share: float = 0.01) -> tuple[str, str]:
    """rows: per doctored matrix (dz, N', zero + negative modes, free spins)."""
    ok = [r for r in rows if _finite(*r)]
    if not ok:
        return UNTESTED, "no doctored matrix"
    left = [r for r in ok if r[0] < 0]
    right = [r for r in ok if r[0] > 0]
    missing = [r for r in left if r[2] < -r[1] * r[0] - 0.5]
    extra = [r for r in right if r[2] - 2 - r[3] > n_prime_share * r[1]]
    if missing or extra:
        return FAILS, (f"{len(missing)} of {len(left)} matrices at dz < 0 below the bound; {len(extra)} of "
                       f"{len(right)} at dz > 0 with floppy modes beyond {n_prime_share:g} N'")
    if left and right:
        return HOLDS, (f"every one of {len(left)} matrices at dz < 0 has at least -N' dz floppy modes and none "
                       f"of {len(right)} at dz > 0 has more than {n_prime_share:g} N'")
    return CAVEAT, f"only the {'dz < 0' if left else 'dz > 0'} side is sampled"


def rule_coupling(share: tuple) -> tuple[str, str]:
    m, e = share
    if not _finite(m, e):
        return UNTESTED, "no eigenvectors at the smallest mu and p"
    if 0.1 < m - 2 * e and m + 2 * e < 0.9:
        return HOLDS, f"the rotational share {m:.2f} +- {e:.2f} lies inside (0.1, 0.9)"
    if m + 2 * e < 0.1 or m - 2 * e > 0.9:
        return FAILS, f"the rotational share {m:.2f} +- {e:.2f} lies outside (0.1, 0.9)"
    return CAVEAT, f"the rotational share {m:.2f} +- {e:.2f} reaches across 0.1 or 0.9"


def rule_debye(intervals: list) -> tuple[str, str]:
    """intervals: the 95 % interval (lo, hi) of s below w* per tested point."""
    where = [_against_margin(lo, hi, 1.0, DEBYE_MARGIN) for lo, hi in intervals if _finite(lo, hi)]
    if not where:
        return UNTESTED, "no point where w*/4 lies above the lowest mode with modes to count"
    if "outside" in where:
        return FAILS, f"s lies outside 1 +- {DEBYE_MARGIN} at {where.count('outside')} of {len(where)} points"
    verdict = HOLDS if where.count("inside") == len(where) else CAVEAT
    return verdict, f"s lies inside 1 +- {DEBYE_MARGIN} at {where.count('inside')} of {len(where)} points"


def _all_positive(effects: list, untested: str, up: str, down: str, unit: str) -> tuple[str, str]:
    """Effects (d, SE) that the claim says are > 0 (one per unit: mu, pair): fails if one is
    < 0 by 2 SE, holds if all are > 0 by 2 SE, holds with a caveat otherwise; untested
    without a finite one."""
    ok = [(d, e) for d, e in effects if _finite(d, e)]
    if not ok:
        return UNTESTED, untested
    neg = sum(1 for d, e in ok if beyond(-d, e))
    if neg:
        return FAILS, f"{down} by 2 SE at {neg} of {len(ok)} {unit}"
    pos = sum(1 for d, e in ok if beyond(d, e))
    return (HOLDS if pos == len(ok) else CAVEAT), f"{up} by 2 SE at {pos} of {len(ok)} {unit}"


def rule_w_star_p(slopes: list) -> tuple[str, str]:
    """slopes: per mu (d w* / d log10 p, SE); NaN where fewer than 2 resolved pressures."""
    return _all_positive(slopes, "fewer than 2 resolved pressures at every mu", "w* rises with p",
                         "w* falls with p", "mu")


def rule_half_mobilized(interval: tuple) -> tuple[str, str]:
    lo, hi = interval
    if not _finite(lo, hi):
        return UNTESTED, "no packing at the smallest mu and p"
    where = _against_margin(lo, hi, 0.5, SHARE_MARGIN)
    verdict = {"inside": HOLDS, "outside": FAILS, "across": CAVEAT}[where]
    return verdict, f"the mobilized share [{lo:.3f}, {hi:.3f}] lies {where} 1/2 +- {SHARE_MARGIN}"


def rule_normal(per_mu: list) -> tuple[str, str]:
    """per_mu: (mean, SE) of the normal-over-tangential rms ratio at mobilized contacts, per mu
    with n_m > 0.05."""
    ok = [(m, e) for m, e in per_mu if _finite(m, e)]
    if not ok:
        return UNTESTED, "no eigenvectors at a mu with n_m > 0.05"
    if any(m - 2 * e > 0.5 for m, e in ok):
        return FAILS, f"the normal motion at mobilized contacts exceeds half the slip at {sum(m - 2 * e > 0.5 for m, e in ok)} mu"
    small = sum(1 for m, e in ok if m + 2 * e < 0.1)
    return (HOLDS if small == len(ok) else CAVEAT), f"normal / slip below 0.1 by 2 SE at {small} of {len(ok)} mu"


def rule_scaling(pairs: list) -> tuple[str, str]:
    """pairs: per pair of cells with equal dz (D_omega - D_w, its SE, D_w, its SE), the
    total-variation distances in shares of all modes. An equivalence claim: the margin
    SCALING_MARGIN, so that a shrinking SE alone cannot turn a small separation into "fails"."""
    ok = [q for q in pairs if _finite(*q)]
    if not ok:
        return UNTESTED, "no two cells a decade apart in p with equal dz"
    n, m = len(ok), SCALING_MARGIN
    apart = sum(1 for d, e, _, _ in ok if beyond(-d - m, e))
    if apart:
        return FAILS, f"the rescaling moves the DOS apart by more than {m} of the modes by 2 SE at {apart} of {n} pairs"
    closer = sum(1 for d, e, _, _ in ok if beyond(d, e))
    agree = sum(1 for _, _, dw, ew in ok if beyond(m - dw, ew))
    return (HOLDS if closer == agree == n else CAVEAT), (
        f"w brings the DOS closer by 2 SE at {closer} of {n} pairs; in w they agree within {m} of the modes "
        f"by 2 SE at {agree} of {n}")


def rule_left_of_line(dz: list) -> tuple[str, str]:
    ok = [d for d in dz if _finite(d)]
    if not ok:
        return UNTESTED, "no converged packing"
    left = sum(1 for d in ok if d < -LEFT_TOL)
    if left:
        return FAILS, f"{left} of {len(ok)} packings lie left of the line (dz < -{LEFT_TOL:g}); smallest dz {min(ok):.4f}"
    return HOLDS, f"all {len(ok)} packings have dz >= -{LEFT_TOL:g} (smallest {min(ok):.4f})"


__all__ = ["VERDICTS", "RULES", "two_modes"] + [n for n in dir() if n.startswith("rule_")]
