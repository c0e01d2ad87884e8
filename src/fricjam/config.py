"""The study configuration: numbers from the command line, and the figures' choices in the grid.

Contract
--------
* :func:`coerce_numbers` returns a copy of a config in which every value that the JSON schema
  types as ``number`` or ``integer`` and that arrived as a string (Snakemake's ``--config``
  passes list elements, and anything YAML cannot type, as strings) is converted; a scalar
  given for an array key becomes a one-element list. A string that is not a number raises
  :class:`ValueError` naming the key and the value, before any job is planned.
* :func:`check_finite` refuses a number that is not finite (YAML ``.nan``, ``.inf``) and
  :func:`check_keys` a key the schema does not know, each naming the key in one line.
* :func:`resolve_preset` replaces ``protocol.preset`` (``--config 'protocol={preset: NAME}'``)
  by the named protocol's values (:data:`fricjam.params.PROTOCOL_PRESETS`), before the schema
  is checked; an unknown name raises :class:`ValueError` naming it.
* :func:`figure_choices` resolves the grid values the figures show: fig3c's mu, fig3d's mu and
  fig4's packing default to the grid value nearest the paper's choice (mu = 0.3, 0.001 and
  0.001, nearest in log10 mu, mu = 0 counted as 1e-4) and each records whether it was
  configured or chosen; an explicit value must lie in the grid.

Pure Python (no NumPy): the Snakefile imports it before anything else runs.
"""
from __future__ import annotations

import copy
import math

PAPER_CHOICES = {"fig3c_mu": 0.3, "fig3d_mu": 0.001, "fig4_mu": 0.001}
MU_FLOOR = 1e-4  # mu = 0 is placed here when measuring nearness in log10 mu (mu = 0.001 is nearer 0 than 0.3)


def _types(schema: dict) -> set:
    t = schema.get("type", ())
    return {t} if isinstance(t, str) else set(t)


def _to_number(value, integer: bool, key: str):
    if isinstance(value, bool) or not isinstance(value, (str, int, float)):
        return value  # the schema reports other types with the key named
    if not isinstance(value, str):
        return value
    text = value.strip()
    try:
        x = float(text)
    except ValueError:
        raise ValueError(f"config {key} = {value!r} is not a number") from None
    if not math.isfinite(x):
        raise ValueError(f"config {key} = {value!r} is not a finite number")
    if integer:
        if x != int(x):
            raise ValueError(f"config {key} = {value!r} is not an integer")
        return int(x)
    return x


def check_finite(cfg, key: str = "config") -> None:
    """Every number of the config (YAML .nan and .inf included, anywhere in it) is finite:
    ValueError naming the key and the value, before the schema or any job."""
    if isinstance(cfg, dict):
        for k, v in cfg.items():
            check_finite(v, str(k) if key == "config" else f"{key}.{k}")
    elif isinstance(cfg, list):
        for k, v in enumerate(cfg):
            check_finite(v, f"{key}[{k}]")
    elif isinstance(cfg, float) and not math.isfinite(cfg):
        hint = " (mu -> infinity: a large finite mu, the study's 1000)" if key.split("[")[0] == "mu" else ""
        raise ValueError(f"config {key} = {cfg!r} is not a finite number{hint}")


def check_keys(cfg, schema: dict, key: str = "config") -> None:
    """Every key of the config is a setting of the schema where the schema closes an object
    (additionalProperties: false): ValueError naming the unknown key and the allowed ones in
    one line (instead of the schema printed whole)."""
    if not isinstance(cfg, dict) or "object" not in _types(schema):
        return
    props = schema.get("properties", {})
    for k, v in cfg.items():
        where = str(k) if key == "config" else f"{key}.{k}"
        if k in props:
            check_keys(v, props[k], where)
        elif schema.get("additionalProperties", True) is False:
            raise ValueError(f"config key {where!r} is not a setting; allowed here: {', '.join(props)}")


def coerce_numbers(cfg, schema: dict, key: str = "config"):
    """A copy of cfg with numeric strings converted where the schema wants numbers (see module)."""
    types = _types(schema)
    if "object" in types and isinstance(cfg, dict):
        props = schema.get("properties", {})
        return {k: coerce_numbers(v, props[k], f"{k}" if key == "config" else f"{key}.{k}")
                if k in props else copy.deepcopy(v) for k, v in cfg.items()}
    if "array" in types:
        items = schema.get("items", {})
        if not isinstance(cfg, list):
            cfg = [cfg] if isinstance(cfg, (str, int, float)) and not isinstance(cfg, bool) else cfg
        if isinstance(cfg, list):
            return [coerce_numbers(v, items, f"{key}[{k}]") for k, v in enumerate(cfg)]
        return cfg
    if types & {"number", "integer"}:
        return _to_number(cfg, "integer" in types and "number" not in types, key)
    return copy.deepcopy(cfg)


def nearest_mu(mus, target: float) -> float:
    """The grid value nearest target in log10 mu (mu = 0 counted as MU_FLOOR)."""
    lg = lambda m: math.log10(max(m, MU_FLOOR))  # noqa: E731
    return min(mus, key=lambda m: (abs(lg(m) - lg(target)), m))


def in_grid(x: float, values) -> bool:
    return any(abs(v - x) <= 1e-12 * max(1.0, abs(v)) for v in values)


def resolve_preset(cfg: dict, presets: dict) -> dict:
    """A copy of cfg whose protocol has its ``preset`` (a name in presets) replaced by the
    preset's values, which win over the other protocol keys; ValueError naming an unknown one."""
    proto = dict(cfg.get("protocol", {}) or {})
    name = proto.pop("preset", None)
    if name is None:
        return cfg
    if name not in presets:
        raise ValueError(f"config protocol.preset = {name!r} is not a preset "
                         f"(one of {', '.join(sorted(presets))}: fricjam.params.PROTOCOL_PRESETS)")
    out = copy.deepcopy(cfg)
    out["protocol"] = {**proto, **presets[name]}
    return out


def figure_choices(cfg: dict) -> dict:
    """Resolved figure choices: fig3c_mu, fig3d_mu, fig4 {mu, seed, vectors}, soft_scale, and a
    note per choice saying where it came from. Raises ValueError naming an off-grid key."""
    fig = cfg.get("figures", {}) or {}
    mus = cfg["mu"]
    out, notes = {}, {}
    for key in ("fig3c_mu", "fig3d_mu"):
        out[key], notes[key] = _choose_mu(fig.get(key), mus, PAPER_CHOICES[key], f"figures.{key}")
    f4 = dict(fig.get("fig4", {}) or {})
    mu4, notes["fig4_mu"] = _choose_mu(f4.get("mu"), mus, PAPER_CHOICES["fig4_mu"], "figures.fig4.mu")
    seed = int(f4.get("seed", 0))
    if seed >= cfg["seeds"]:
        raise ValueError(f"config figures.fig4.seed = {seed} must be < seeds = {cfg['seeds']}")
    out["fig4"] = dict(mu=mu4, seed=seed, vectors=int(f4.get("vectors", 6)))
    out["soft_scale"] = float(fig.get("soft_scale", 0.04))
    out["notes"] = notes
    return out


def _choose_mu(value, mus, paper: float, key: str):
    if value is None:
        m = nearest_mu(mus, paper)
        same = in_grid(paper, [m])
        return m, f"mu = {m:g}" + ("" if same else f" (grid value nearest the paper's {paper:g})")
    if not in_grid(value, mus):
        raise ValueError(f"config {key} = {value} is not in the mu grid {list(mus)}")
    return float(value), f"mu = {value:g} (configured)"
