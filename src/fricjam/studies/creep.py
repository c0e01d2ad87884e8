"""What moves n_m during the creep: contact events at the target pressure (issue #40, step 6).

Contract
--------
The creep is the stage of a preparation at the target pressure: from the first convergence
check with |p / p_t - 1| <= CREEP_BAND to convergence (benchmarks/RESULTS.md §28, where n_m
falls while z stays). A preparation's trace (:func:`fricjam.packer.pack.prepare` with ``trace=[]``)
holds one record per convergence check, each counting the contact events since the previous
one among the non-rattlers' contacts (:func:`fricjam.packer.pack.contact_events`): made, broken, onto
the Coulomb cap |f_t| = mu f_n, off it while staying in contact, off it by breaking.

* :func:`creep_stage`: a trace's creep, its first and last record and the event totals over it.
* :func:`creep_record`: one packing's JSON record (what ``fricjam creep`` writes).
* :func:`read_records`: records from files, each checked, a bad one refused by name.
* :func:`summary`: per (mu, p, N), means ± SE over converged seeds of the events per contact,
  the onto-cap rate per contact and 10^4 steps, and the net change of n_m split into its three
  terms per non-rattler (onto the cap - off it, kept - off it, broken), plus, over all packings
  of one (mu, p), the correlation of dn_m with the onto-cap events per non-rattler.

Units: counts are dimensionless (per contact, or per non-rattler N'); steps are MD steps of
c_dt tau_c. The counts are lower bounds at the resolution of check_every: events between two
records that undo each other are not seen (they roughly double from check_every 500 to 100,
benchmarks/RESULTS.md §39.1), so sizes are compared at one sampling.
"""
from __future__ import annotations

import glob
import json
import math
import statistics

import numpy as np

from fricjam.packer.pack import EVENTS
from fricjam.text import beyond, seed_mean_se

CREEP_BAND = 0.01  # the creep starts at the first check with |p / p_t - 1| <= this
KEYS = ("step", "p_ratio", "z", "n_m", "n_sliding", "n_contacts", "n_nonrattlers") + EVENTS
RECORD_KEYS = ("n", "seed", "mu", "p", "check_every", "converged", "steps", "wall_s", "creep")
SPLIT = ("onto_cap", "off_cap", "off_cap_broken")  # dn_m N' = onto - off (kept) - off (broken) + rattler moves


def creep_stage(trace: list[dict]) -> dict | None:
    """The creep of one trace (records of Preparation.trace_row): steps, the mean number of
    contacts over it, its first and last record (KEYS only) and the totals of EVENTS over the
    records after the first. None when no record came within CREEP_BAND of the target."""
    k = next((i for i, r in enumerate(trace) if abs(r["p_ratio"] - 1) <= CREEP_BAND), None)
    if k is None:
        return None
    rows = trace[k + 1:]
    totals = {e: int(sum(r[e] for r in rows)) for e in EVENTS}
    contacts = statistics.mean(r["n_contacts"] for r in trace[k:])
    pick = lambda r: {key: r[key] for key in KEYS}  # noqa: E731
    return dict(steps=int(trace[-1]["step"] - trace[k]["step"]), contacts=float(contacts),
                start=pick(trace[k]), end=pick(trace[-1]), **totals)


def creep_record(pk, trace: list[dict], *, seed: int, mu: float, p: float, check_every: int,
                 wall_s: float) -> dict:
    """One packing's record: its (N, seed, mu, p), convergence, steps and wall time, and
    :func:`creep_stage` of its trace."""
    a = pk.attrs
    return dict(n=pk.n, seed=int(seed), mu=float(mu), p=float(p),
                check_every=int(check_every), converged=int(a["converged"]), steps=int(a["steps"]),
                wall_s=float(wall_s), creep=creep_stage(trace))


def check_record(r, where: str) -> dict:
    """r if it is a creep record (RECORD_KEYS, a creep stage with EVENTS, or null); else
    ValueError naming where."""
    if not isinstance(r, dict) or any(k not in r for k in RECORD_KEYS):
        raise ValueError(f"{where}: not a creep record (needs {', '.join(RECORD_KEYS)})")
    c = r["creep"]
    if c is not None and (not isinstance(c, dict) or any(k not in c for k in EVENTS + ("steps", "contacts", "start", "end"))):
        raise ValueError(f"{where}: creep stage lacks its event totals")
    return r


def read_records(paths) -> list[dict]:
    """The records in JSON files (one record per file, as ``fricjam creep`` writes, or JSON
    lines, one per line); a file that is not one is refused by name (ValueError)."""
    out = []
    for path in paths:
        with open(path) as f:
            text = f.read()
        try:
            rows = [json.loads(text)] if text.lstrip().startswith("{") and "\n{" not in text.strip() \
                else [json.loads(line) for line in text.splitlines() if line.strip()]
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: not JSON ({e.msg}, line {e.lineno}); a truncated file? rerun its job") from e
        if not rows:
            raise ValueError(f"{path}: empty; rerun its job")
        out += [check_record(r, f"{path}") for r in rows]
    return out


def _net(c: dict) -> float:
    return c["end"]["n_m"] - c["start"]["n_m"]


def _ms(values) -> tuple[float, float]:
    return seed_mean_se(list(values))


def summary(records: list[dict]) -> list[dict]:
    """Rows per (mu, p, N) over the converged records with a creep, sorted (:func:`_row`), each
    with r_events: over all sizes of that (mu, p), the correlation of dn_m with onto_cap per
    non-rattler (nan below 3 packings)."""
    ok = [r for r in records if r["converged"] and r["creep"] is not None]
    rows = []
    for mu, p in sorted({(r["mu"], r["p"]) for r in ok}):
        at = [r for r in ok if (r["mu"], r["p"]) == (mu, p)]
        cs = [r["creep"] for r in at]
        onto = [c["onto_cap"] / max(c["end"]["n_nonrattlers"], 1) for c in cs]
        net = [_net(c) for c in cs]
        r_ev = (float(np.corrcoef(onto, net)[0, 1]) if len(at) >= 3 and np.std(onto) > 0 and np.std(net) > 0
                else math.nan)
        rows += [_row(mu, p, n, [r["creep"] for r in at if r["n"] == n], r_ev) for n in sorted({r["n"] for r in at})]
    return rows


def _row(mu: float, p: float, n: int, cs: list[dict], r_events: float) -> dict:
    """One (mu, p, N) over its creeps cs: seeds, median creep steps, n_m at its start and end,
    EVENTS per contact, rate = onto_cap per contact per 10^4 steps, dn_m and the three SPLIT
    terms per non-rattler, loss_rate = dn_m per 10^4 creep steps (each (mean, SE))."""
    nn = [max(c["end"]["n_nonrattlers"], 1) for c in cs]
    row = dict(mu=mu, p=p, N=n, seeds=len(cs), steps=float(statistics.median(c["steps"] for c in cs)),
               n_m_start=_ms(c["start"]["n_m"] for c in cs), n_m_end=_ms(c["end"]["n_m"] for c in cs),
               dn_m=_ms(_net(c) for c in cs), r_events=r_events,
               rate=_ms(1e4 * c["onto_cap"] / c["contacts"] / max(c["steps"], 1) for c in cs),
               loss_rate=_ms(1e4 * _net(c) / max(c["steps"], 1) for c in cs))
    row.update({e: _ms(c[e] / c["contacts"] for c in cs) for e in EVENTS})
    row.update({f"{e}_per_nonrattler": _ms(c[e] / k for c, k in zip(cs, nn)) for e in SPLIT})
    return row


def files(results: str = "results") -> list[str]:
    """The creep records under a results folder (finite_size/creep/N*/mu*/p*/seed*.json)."""
    return sorted(glob.glob(f"{results}/finite_size/creep/N*/mu*/p*/seed*.json"))


def _compare(a: tuple, b: tuple) -> str:
    """Two (mean, SE): "differ" beyond their combined SE (text.beyond, 2 SE), "agree" within,
    "unknown" where an SE is not finite (one seed)."""
    d, e = a[0] - b[0], math.hypot(a[1], b[1])
    if not (np.isfinite(d) and np.isfinite(e)):
        return "unknown"
    return "differ" if beyond(abs(d), e) else "agree"


def _compare_all(others: list[tuple], last: tuple) -> str:
    """Every (mean, SE) of others against last: "differ" if any differs by 2 SE, "unknown" if
    none can be compared, else "agree"."""
    got = [_compare(o, last) for o in others]
    return "differ" if "differ" in got else "agree" if "agree" in got else "unknown"


_WORDS = {"differ": "depends on N", "agree": "does not depend on N within 2 SE",
          "unknown": "cannot be compared across N (one seed)"}


def strength(r: float) -> str:
    """A word for a correlation coefficient: weak below 0.3, moderate below 0.6, else strong."""
    return "no" if not np.isfinite(r) else "a weak" if abs(r) < 0.3 else "a moderate" if abs(r) < 0.6 else "a strong"


def mechanism(rows: list[dict]) -> list[str]:
    """The mechanism in a few sentences, per (mu, p) with two or more sizes, from summary rows:
    the fluxes onto and off the cap against their net at the largest N; whether n_m at the
    start of the creep and at its end depend on N (2 SE between the smallest and largest N;
    "cannot be compared" where one has a single seed); the events per contact, the creep's
    length and the rate per step against N; whether the loss of n_m per step depends on N (any
    size against the largest by 2 SE; where none does, the bigger box's larger loss reads as its
    longer creep); the correlation of dn_m with the events
    over the packings."""
    out = []
    for mu, p in sorted({(r["mu"], r["p"]) for r in rows}):
        at = sorted((r for r in rows if (r["mu"], r["p"]) == (mu, p)), key=lambda r: r["N"])
        if len(at) >= 2:
            out.append(_mechanism_at(mu, p, at))
    return out


def _mechanism_at(mu: float, p: float, at: list[dict]) -> str:
    lo, hi = at[0], at[-1]
    onto, kept, brk = (hi[f"{e}_per_nonrattler"][0] for e in SPLIT)
    net = hi["dn_m"][0]
    ratio = onto / abs(net) if net else math.inf
    seq = lambda key, f=".2f": ", ".join(f"{r[key][0]:{f}}" for r in at)  # noqa: E731
    start, end, loss = (_compare(lo[k], hi[k]) for k in ("n_m_start", "n_m_end", "dn_m"))
    rate = _compare_all([r["loss_rate"] for r in at[:-1]], hi["loss_rate"])
    steps = ", ".join(f"{r['steps']:.0f}" for r in at)
    more = {"agree": "about as many", "unknown": "an unknown share (one seed)"}.get(
        loss, "more" if lo["dn_m"][0] > hi["dn_m"][0] else "fewer")
    imbalance = (f"the small imbalance of fluxes {ratio:.0f} times larger" if ratio >= 5 else
                 f"of the order of the fluxes ({ratio:.1f} times it)")
    text = [f"- **mu = {mu:g}, p = {p:.3g}** (N = {', '.join(str(r['N']) for r in at)}). At N = {hi['N']}, per "
            f"non-rattler, the creep brings {onto:.3f} contacts onto the Coulomb cap and takes {kept:.3f} off it "
            f"while they stay in contact and {brk:.3f} off it by breaking: the net change of n_m, {net:+.3f}, is "
            f"{imbalance}.",
            f"n_m at the start of the creep {_WORDS[start]} ({lo['n_m_start'][0]:.3f} at N = {lo['N']}, "
            f"{hi['n_m_start'][0]:.3f} at N = {hi['N']}), at its end it {_WORDS[end]} ({lo['n_m_end'][0]:.3f}, "
            f"{hi['n_m_end'][0]:.3f}): the creep removes {more} of the mobilized contacts in the bigger box "
            f"(dn_m {seq('dn_m', '+.3f')}).",
            "So the N-dependence of the final n_m is made during the creep." if (start, end) == ("agree", "differ")
            else "",
            f"Onto the cap per contact: {seq('onto_cap')}; the creep lasts {steps} "
            f"steps (median); the rate per contact and 10^4 steps: {seq('rate')}.",
            f"The loss of n_m per 10^4 creep steps {_WORDS[rate]} ({seq('loss_rate', '+.3f')})"
            + ("; the larger loss of the bigger box is what its longer creep at one loss rate would give "
               "(a weaker N-dependence of the rate is not excluded at these SEs)." if rate == "agree" and more == "more"
               and hi["steps"] > lo["steps"] else "."),
            f"Over the {sum(r['seeds'] for r in at)} packings, dn_m has {strength(at[0]['r_events'])} correlation "
            f"with the onto-cap events per non-rattler (r = {at[0]['r_events']:+.2f})."]
    return " ".join(t for t in text if t)


def results(records: list[dict]) -> dict:
    """The creep section's numbers in one pass: rows (:func:`summary`), every (the records'
    check intervals, in steps) and mechanism (:func:`mechanism`'s sentences from those rows)."""
    rows = summary(records)
    return dict(rows=rows, every=sorted({r["check_every"] for r in records}), mechanism=mechanism(rows) if rows else [])


__all__ = ["results", "CREEP_BAND", "EVENTS", "KEYS", "RECORD_KEYS", "SPLIT", "creep_stage", "creep_record",
           "check_record", "read_records", "summary", "files", "strength", "mechanism"]
