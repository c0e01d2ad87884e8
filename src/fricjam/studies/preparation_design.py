"""The preparation study's design, for Snakemake and the table: protocols and their points.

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
* :func:`study_points` lists every (protocol, N, mu, p, seed) of the study; :func:`study_files`
  their files (the base protocol's in its shared tree, the others under the study's folder);
  :func:`protocol_values` one protocol's every parameter.

Pure Python (rules/targets.smk imports it at every start).
"""
from __future__ import annotations

from fricjam.params import PROTOCOL_DEFAULTS, PROTOCOL_KINDS
from fricjam.store.paths import fnum, point, variant_point

BASE = "base"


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
    seeds_of {protocol: seeds} (a costly protocol run with fewer seeds at n_discs), large {n_discs, seeds, protocols} (some protocols again at a larger N, each at its
    pressures) and sizes, a list
    of {n_discs, seeds[, protocols]} (every protocol, or those listed, again at each N: the
    intensive study), each at the protocol's pressures."""
    protocols = s["protocols"]
    out = []
    for name in protocols:
        ps = s.get("pressures_of", {}).get(name, s["pressures"])
        seeds = int(s.get("seeds_of", {}).get(name, s["seeds"]))
        out += [(name, int(s["n_discs"]), float(mu), float(p), k) for mu in s["mu"] for p in ps
                for k in range(seeds)]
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
    for key in ("pressures_of", "seeds_of"):
        for name in s.get(key, {}):
            if name not in protocols:
                raise ValueError(f"config preparation.{key}: {name!r} is not a protocol of "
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


__all__ = ["BASE", "axis_keys", "axis_fixed", "protocol_design", "protocol_values", "study_points", "study_files"]
