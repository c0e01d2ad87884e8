"""The contact law as a sub-model (as LAMMPS's GRANULAR sub-models): a registry of law modules.

Contract
--------
``LAWS`` maps config ``contact.law`` to its module; each module supplies what the rest of
fricjam asks of a law (docs/model.md "Contact laws"): the scalar kernels ``normal`` and
``tangential`` (compiled by :mod:`fricjam.law.compiled`), their NumPy twins, the scales as
functions of p, the frequency unit and the LAMMPS style. No module outside this package writes
an exponent of a law (tests/test_law.py greps src/ for them).

``DEFAULT_LAW`` (hertz_mindlin) is the law of every file without a ``contact_law`` attribute:
files made under the default carry none, so they keep the bits they had before the seam.
NumPy only: the light stages import this without numba.
"""
from __future__ import annotations

from fricjam.law import hertz_mindlin, linear_spring

LAWS = {m.NAME: m for m in (hertz_mindlin, linear_spring)}  # the registry: one line per law
DEFAULT_LAW = hertz_mindlin.NAME
LAW_ATTR = "contact_law"  # the netCDF attribute naming a file's law (absent: DEFAULT_LAW)


def get(name: str | None = None):
    """The module of law ``name`` (None: the default); ValueError naming contact.law otherwise."""
    name = DEFAULT_LAW if name is None else str(name)
    if name not in LAWS:
        raise ValueError(f"contact.law {name!r} is not a contact law; one of {sorted(LAWS)}")
    return LAWS[name]


def of_attrs(attrs) -> str:
    """The law a file was made with: its ``contact_law`` attribute, or the default."""
    return str(attrs.get(LAW_ATTR, DEFAULT_LAW))


def law_attrs(name: str | None) -> dict:
    """``{contact_law: name}`` for a law other than the default, else {} (files under the
    default keep their attributes and bits)."""
    return {} if name in (None, DEFAULT_LAW) else {LAW_ATTR: get(name).NAME}


def frequency_unit(p, name: str | None = None):
    """The law's frequency unit at pressure p (w = omega / frequency_unit): p^(1/6) for Hertz."""
    return get(name).frequency_unit(p)


__all__ = ["LAWS", "DEFAULT_LAW", "LAW_ATTR", "get", "of_attrs", "law_attrs", "frequency_unit"]
