"""LAMMPS packings: a data file (``lammps-data``) or a dump (``lammps-dump``) of a 2D
granular packing, with the pairs' tangential forces from a dump of ``compute pair/local``.

* ``lammps-data``: ``atom_style sphere`` (``Atoms # sphere``: id type diameter density x y z),
  a periodic box from ``xlo xhi`` / ``ylo yhi`` (square). A data file carries no pair history,
  so the contacts' f_n come from the overlaps (Hertz, k_n0 = kn0: LAMMPS's
  ``gran/hertz/history`` with Kn = kn0, or ``granular hertz/material`` with 4/3 E_eff = kn0)
  and f_t is unknown: it is stored as NaN with ``tangential_history = absent``, and what needs
  it (the mobilization m, n_m, dz, the slip and soft matrices) is refused by name downstream;
  z, the rattlers and the elastic and frictionless matrices do not need it.
* ``lammps-dump``: a ``dump custom`` of ``id x y radius`` (any other columns ignored), the
  last snapshot in the file, and with ``pairs`` a ``dump local`` of the same step whose first
  six columns are ``patom1 patom2 dist force p1 p2`` of::

      compute pl all pair/local dist force p1 p2 p3 p4
      compute pa all property/local patom1 patom2
      dump d1 all local 1 pairs.dump c_pa[1] c_pa[2] c_pl[1] c_pl[2] c_pl[3] c_pl[4]

  For ``gran/hertz/history`` (and ``gran/hooke/history``) p1, p2 are the components of the
  pair's tangential force, and fricjam's f_t (on j along t = (-n_y, n_x), n from i to j) is
  -(p1, p2) . t: forces and torques rebuilt from the pairs with that sign equal LAMMPS's own
  per-atom forces and torques to 4e-17 (measured, tests/test_importers.py). Pairs with
  force = 0 (within the cut-off, not touching) are no contacts; ``dist`` is checked against
  the atoms' positions (the two dumps must be of one configuration).

Both raise :class:`fricjam.store.ncio.FileFormatError` naming file, line and quantity.
"""
from __future__ import annotations

import numpy as np

from fricjam.store.ncio import FileFormatError
from fricjam.store.contactset import separations
from fricjam.peers.importers import as_packing, check_count, read_text
from fricjam.law import get
from fricjam.packer.neighbors import build_pairs

HISTORY_ABSENT = "absent"


def _numbers(path, k, fields, what):
    try:
        return [float(f) for f in fields]
    except ValueError:
        raise FileFormatError(f"{path}, line {k}: {what}: {' '.join(fields)!r} are not numbers") from None


def _square(path, lo_hi: dict):
    (xlo, xhi), (ylo, yhi) = lo_hi["x"], lo_hi["y"]
    L = xhi - xlo
    if not (L > 0 and abs((yhi - ylo) - L) <= 1e-12 * L):
        raise FileFormatError(f"{path}: the box {xlo!r}..{xhi!r} x {ylo!r}..{yhi!r} is not a square "
                              "(fricjam's packings are periodic squares)")
    return xlo, ylo, L


def read_data_file(path: str):
    """(x, y, R, L) of a LAMMPS data file of atom_style sphere (module docstring), positions
    shifted to [0, L)."""
    lines = read_text(path, "lammps-data")
    bounds, n, k0 = {}, None, None
    for k, raw in enumerate(lines, start=1):
        f = raw.split("#", 1)[0].split()
        if len(f) == 2 and f[1] == "atoms":
            n = int(_numbers(path, k, f[:1], "atoms")[0])
        elif len(f) == 4 and f[2:] in (["xlo", "xhi"], ["ylo", "yhi"]):
            bounds[f[2][0]] = tuple(_numbers(path, k, f[:2], f"{f[2]} {f[3]}"))
        elif f[:1] == ["Atoms"]:
            if "sphere" not in raw:
                raise FileFormatError(f"{path}, line {k}: 'Atoms' section must be atom_style sphere "
                                      "('Atoms # sphere': id type diameter density x y z)")
            k0 = k
            break
    if n is None or k0 is None or set(bounds) != {"x", "y"}:
        raise FileFormatError(f"{path}: not a LAMMPS data file with 'N atoms', xlo xhi, ylo yhi "
                              "and an 'Atoms # sphere' section")
    rows = []
    for k in range(k0 + 1, len(lines) + 1):
        f = lines[k - 1].split("#", 1)[0].split()
        if not f:
            if rows:
                break
            continue
        if len(f) < 7:
            raise FileFormatError(f"{path}, line {k}: an atom_style sphere line has 7 values "
                                  f"(id type diameter density x y z), got {len(f)}")
        rows.append([k] + _numbers(path, k, f[:7], "atom"))
    if len(rows) != n:
        raise FileFormatError(f"{path}: {n} atoms declared, {len(rows)} in 'Atoms'")
    a = np.array(rows)
    order = np.argsort(a[:, 1], kind="stable")
    xlo, ylo, L = _square(path, bounds)
    return (a[order, 5] - xlo) % L, (a[order, 6] - ylo) % L, 0.5 * a[order, 3], L


def _last_snapshot(path: str):
    """(box bounds {x: (lo, hi), y: ...}, column names, rows with their line numbers, the
    declared number of rows or None) of the last snapshot of a LAMMPS dump file (custom or local)."""
    lines = read_text(path, "LAMMPS dump")
    starts = [k for k, s in enumerate(lines) if s.startswith("ITEM: TIMESTEP")]
    if not starts:
        raise FileFormatError(f"{path}: not a LAMMPS dump (no 'ITEM: TIMESTEP')")
    bounds, cols, rows, k, declared = {}, None, [], starts[-1], None
    while k < len(lines):
        s = lines[k]
        if s.startswith(("ITEM: NUMBER OF ATOMS", "ITEM: NUMBER OF ENTRIES")) and k + 1 < len(lines):
            declared = int(_numbers(path, k + 2, lines[k + 1].split()[:1], s[6:].lower())[0])
            k += 2
            continue
        if s.startswith("ITEM: BOX BOUNDS"):
            for axis, b in zip("xy", lines[k + 1:k + 3]):
                bounds[axis] = tuple(_numbers(path, k + 2, b.split()[:2], f"{axis} bounds"))
            k += 4
            continue
        if s.startswith(("ITEM: ATOMS", "ITEM: ENTRIES")):
            cols = s.split()[2:]
            rows = [(j + 1, lines[j].split()) for j in range(k + 1, len(lines)) if lines[j].strip()]
            break
        k += 1
    if cols is None or set(bounds) != {"x", "y"}:
        raise FileFormatError(f"{path}: its last snapshot has no BOX BOUNDS or no ATOMS / ENTRIES")
    return bounds, cols, rows, declared


def _check_rows(path: str, cols, rows, declared) -> None:
    """FileFormatError naming the line of the first row with another count of values than cols,
    or the snapshot if it has another number of rows than it declares (NUMBER OF ATOMS /
    ENTRIES; None: not declared)."""
    for k, f in rows:
        if len(f) != len(cols):
            raise FileFormatError(f"{path}, line {k}: {len(f)} values, the dump has {len(cols)} columns "
                                  f"({' '.join(cols)}): a truncated or corrupt line")
    if declared is not None and declared != len(rows):
        raise FileFormatError(f"{path}: its last snapshot declares {declared} rows and has {len(rows)} "
                              "(a truncated file?)")


def read_atoms_dump(path: str):
    """(ids, x, y, R, L) of the last snapshot of a dump custom with id x y radius."""
    bounds, cols, rows, declared = _last_snapshot(path)
    missing = [c for c in ("id", "x", "y", "radius") if c not in cols]
    if missing:
        raise FileFormatError(f"{path}: the dump's columns {' '.join(cols)!r} lack {', '.join(missing)} "
                              "(dump custom ... id x y radius)")
    _check_rows(path, cols, rows, declared)
    at = [cols.index(c) for c in ("id", "x", "y", "radius")]
    a = np.array([_numbers(path, k, [f[c] for c in at], "id x y radius") for k, f in rows]).reshape(-1, 4)
    order = np.argsort(a[:, 0], kind="stable")
    xlo, ylo, L = _square(path, bounds)
    return a[order, 0].astype(np.int64), (a[order, 1] - xlo) % L, (a[order, 2] - ylo) % L, a[order, 3], L


def read_pairs_dump(path: str, ids, x, y, L):
    """(i, j, f_n, f_t) of the touching pairs of a dump local of pair/local (module
    docstring), i and j as indices of the atoms' id order, i < j; FileFormatError if its
    distances are not the positions'."""
    _, cols, rows, declared = _last_snapshot(path)
    if len(cols) < 6:
        raise FileFormatError(f"{path}: a pairs dump needs the columns patom1 patom2 dist force p1 p2, "
                              f"got {' '.join(cols)!r}")
    _check_rows(path, cols, rows, declared)
    a = np.array([_numbers(path, k, f[:6], "patom1 patom2 dist force p1 p2") for k, f in rows]).reshape(-1, 6)
    line = np.array([k for k, _ in rows])
    bad = np.flatnonzero(~np.isfinite(a).all(axis=1))
    if bad.size:
        raise FileFormatError(f"{path}, line {line[bad[0]]}: patom1 patom2 dist force p1 p2 = "
                              f"{' '.join(rows[bad[0]][1][:6])!r}: not finite")
    touch = a[:, 3] > 0
    a, line = a[touch], line[touch]
    index = {int(v): k for k, v in enumerate(ids)}
    try:
        i = np.array([index[int(v)] for v in a[:, 0]], np.int64)
        j = np.array([index[int(v)] for v in a[:, 1]], np.int64)
    except KeyError as exc:
        raise FileFormatError(f"{path}: atom id {exc.args[0]} of a pair is not in the atoms dump") from None
    dx, dy, r = separations(x, y, i, j, L)
    bad = np.flatnonzero(np.abs(r - a[:, 2]) > 1e-9 * max(1.0, L))
    if bad.size:
        k = bad[0]
        raise FileFormatError(f"{path}, line {line[k]}: dist = {a[k, 2]!r} but the atoms are {r[k]!r} "
                              "apart: the pairs dump is not of the atoms dump's configuration")
    f_t = -(a[:, 4] * (-dy / r) + a[:, 5] * (dx / r))  # fricjam's f_t = -(p1, p2) . t, t from i to j
    swap = i > j  # f_t is symmetric in the pair's order (fricjam.peers.importers.contacts_csv)
    i, j = np.where(swap, j, i), np.where(swap, i, j)
    order = np.lexsort((j, i))
    return i[order], j[order], a[order, 3], f_t[order]


def hertz_contacts(x, y, R, L, kn0: float = 1.0, law: str | None = None):
    """(i, j, f_n) of every overlapping pair, f_n of the law (None: Hertz, model §2)."""
    i, j = build_pairs(x, y, R, L, 0.0)
    i, j = i.astype(np.int64), j.astype(np.int64)
    _, _, r = separations(x, y, i, j, L)
    delta = R[i] + R[j] - r
    on = delta > 0
    i, j, delta = i[on], j[on], delta[on]
    order = np.lexsort((j, i))
    R_eff = R[i] * R[j] / (R[i] + R[j])
    return i[order], j[order], get(law).normal_numpy(delta, R_eff, kn0)[0][order]


def read(path: str, mu: float, pairs: str | None = None, dump: bool = False, seed: int = 0,
         balance_tol: float = 1e-2, poisson: float = 0.5, kn0: float = 1.0):
    """The :class:`fricjam.store.records.Packing` of a LAMMPS data file (dump False) or dump, its
    tangential forces from the pairs dump when given (module docstring)."""
    if dump:
        ids, x, y, R, L = read_atoms_dump(path)
    else:
        x, y, R, L = read_data_file(path)
        ids = np.arange(1, x.size + 1)
    check_count(path, x.size, mu, L, R)
    fmt = "lammps-dump" if dump else "lammps-data"
    if pairs is not None:
        i, j, f_n, f_t = read_pairs_dump(pairs, ids, x, y, L)
        history, assumed = "from the pairs dump", (f"f_n and f_t from {pairs} (pair/local force, "
                                                   "p1 p2: gran/hertz/history's tangential force)")
    else:
        i, j, f_n = hertz_contacts(x, y, R, L, kn0)
        f_t = np.full(i.size, np.nan)
        history, assumed = HISTORY_ABSENT, (f"f_n from the overlaps (Hertz, k_n0 = {kn0:g}); no pair "
                                            "history: f_t unknown (NaN), so m, n_m, dz and the slip and "
                                            "soft matrices cannot be computed")
    pk = as_packing(x, y, R, L, i, j, f_n, f_t, mu, fmt, path, assumed, seed=seed,
                    balance_tol=balance_tol, poisson=poisson, kn0=kn0)
    pk.attrs["tangential_history"] = history
    return pk
