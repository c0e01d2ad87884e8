"""Protocol scans (benchmarks/protocol_scan.py's JSON lines) read as a preparation table.

Contract: :func:`parse_variant` turns a scan's variant name into protocol overrides;
:func:`scan_rows` reads the records (refusing one classified with another eps_f, by file);
:func:`scan_table` is :func:`fricjam.studies.preparation.preparation_table` of them. The records'
paths are the caller's (the claims ledger's are in data/scans/).
"""
from __future__ import annotations

import json

from fricjam.params import PROTOCOL_DEFAULTS, PROTOCOL_KINDS, PROTOCOL_PRESETS
from fricjam.studies.preparation import preparation_table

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


__all__ = ["parse_variant", "scan_rows", "scan_table"]
