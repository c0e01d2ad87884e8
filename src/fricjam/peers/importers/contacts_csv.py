"""The ``contacts-csv`` format: a packing as positions, radii, box and contact forces.

The format of contact-network data from experiments (photoelastic discs) and of any code
that can print its contacts; documented in docs/usage.md, example tests/data/contacts_N64.csv.
One text file, comma-separated, in three sections; '#' starts a comment, blank lines are
ignored::

    # fricjam contacts-csv 1
    [box]
    length,16.03
    boundary,periodic
    [particles]
    x,y,radius
    0.512,3.977,0.446
    ...
    [contacts]
    i,j,f_n,f_t
    0,17,1.2e-3,-3.1e-4
    ...

* particles are numbered from 0 in the order of their rows; a contact's i and j are those
  numbers (i != j, each pair once), f_n > 0 its normal force, f_t its signed tangential
  force on j along t = (-n_y, n_x), n from i to j (minimum image): the conventions of
  model §2;
* the box is a periodic square of side ``length`` with 0 <= x, y < length;
* every listed contact must overlap (R_i + R_j > |r_ij|): fricjam's dynamical matrix takes
  the normal stiffness from the overlap (Hertz, k_n = 1.5 k_n0 sqrt(R_eff delta)).

:func:`read` checks all of this and raises :class:`fricjam.store.ncio.FileFormatError` naming the
file, the line and the quantity; :func:`write` writes a :class:`fricjam.store.records.Packing` in
the format (so a fricjam packing goes out and comes back unchanged, to the printed digits).
"""
from __future__ import annotations

import numpy as np

from fricjam.store.ncio import FileFormatError
from fricjam.store.contactset import separations
from fricjam.peers.importers import as_packing, check_count, read_text

COLUMNS = {"particles": ("x", "y", "radius"), "contacts": ("i", "j", "f_n", "f_t")}
ASSUMED = ("units of the file are fricjam's (lengths in mean diameters, forces in "
           "k_n0 d^2); Hertz contacts with k_n0 = kn0 and Mindlin k_t = kappa k_n; the "
           "tangential forces are the elastic ones of a static packing")


def _sections(path: str) -> dict:
    """{section: [(line number, [fields])]} of the file, comments and blank lines dropped."""
    out, name = {}, None
    for k, raw in enumerate(read_text(path, "contacts-csv"), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        if line.startswith("[") and line.endswith("]"):
            name = line[1:-1].strip()
            if name not in ("box",) + tuple(COLUMNS):
                raise FileFormatError(f"{path}, line {k}: unknown section [{name}] "
                                      "(expected [box], [particles], [contacts])")
            out[name] = []
            continue
        if name is None:
            raise FileFormatError(f"{path}, line {k}: data before the first section ([box])")
        out[name].append((k, [f.strip() for f in line.split(",")]))
    for need in ("box",) + tuple(COLUMNS):
        if need not in out:
            raise FileFormatError(f"{path}: no [{need}] section")
    return out


def _box(path, rows):
    box = {}
    for k, f in rows:
        if len(f) != 2:
            raise FileFormatError(f"{path}, line {k}: a [box] line is 'key,value', got {','.join(f)!r}")
        box[f[0]] = (k, f[1])
    if "length" not in box:
        raise FileFormatError(f"{path}: [box] has no 'length'")
    k, v = box.get("boundary", (None, "periodic"))
    if v != "periodic":
        raise FileFormatError(f"{path}, line {k}: boundary = {v!r}: fricjam's packings are "
                              "periodic (a walled or open packing cannot be classified here)")
    k, v = box["length"]
    L = _number(path, k, "length", v)
    if not L > 0:
        raise FileFormatError(f"{path}, line {k}: box length = {L!r} must be > 0")
    return L


def _number(path, k, what, text, kind=float):
    try:
        x = kind(text)
    except ValueError:
        raise FileFormatError(f"{path}, line {k}: {what} = {text!r} is not a number") from None
    if kind is float and not np.isfinite(x):
        raise FileFormatError(f"{path}, line {k}: {what} = {text!r} is not finite")
    return x


def _table(path, name, rows):
    """The columns of a section as arrays, its header checked; and the rows' line numbers."""
    cols = COLUMNS[name]
    if not rows:
        raise FileFormatError(f"{path}: [{name}] is empty")
    k0, head = rows[0]
    if tuple(head) != cols:
        missing = [c for c in cols if c not in head]
        raise FileFormatError(f"{path}, line {k0}: [{name}] header {','.join(head)!r} must be "
                              f"{','.join(cols)!r}" + (f" (missing {', '.join(missing)})" if missing else ""))
    data = {c: [] for c in cols}
    lines = []
    for k, f in rows[1:]:
        if len(f) != len(cols):
            raise FileFormatError(f"{path}, line {k}: {len(f)} values, [{name}] has {len(cols)} columns")
        for c, v in zip(cols, f):
            data[c].append(_number(path, k, c, v, int if c in ("i", "j") else float))
        lines.append(k)
    return ({c: np.asarray(v, dtype=np.int64 if c in ("i", "j") else float) for c, v in data.items()},
            np.asarray(lines, dtype=np.int64))


def _check_particles(path, P, lines, L):
    for c in ("x", "y"):
        bad = np.flatnonzero((P[c] < 0) | (P[c] >= L))
        if bad.size:
            k = bad[0]
            raise FileFormatError(f"{path}, line {lines[k]}: {c} = {float(P[c][k])!r} is outside the box "
                                  f"[0, {L!r}): the box does not match the positions")
    bad = np.flatnonzero(P["radius"] <= 0)
    if bad.size:
        raise FileFormatError(f"{path}, line {lines[bad[0]]}: radius = {float(P['radius'][bad[0]])!r} must be > 0")


def _check_contacts(path, C, lines, n, x, y, R, L):
    i, j = C["i"], C["j"]
    for k in range(i.size):
        if not (0 <= i[k] < n and 0 <= j[k] < n) or i[k] == j[k]:
            raise FileFormatError(f"{path}, line {lines[k]}: contact ({i[k]}, {j[k]}) needs two "
                                  f"different particles among 0 .. {n - 1}")
    key = np.minimum(i, j) * n + np.maximum(i, j)
    _, first, counts = np.unique(key, return_index=True, return_counts=True)
    if np.any(counts > 1):
        k = int(np.flatnonzero(key == key[first[np.argmax(counts > 1)]])[1])
        raise FileFormatError(f"{path}, line {lines[k]}: contact ({i[k]}, {j[k]}) is listed twice")
    bad = np.flatnonzero(C["f_n"] <= 0)
    if bad.size:
        raise FileFormatError(f"{path}, line {lines[bad[0]]}: f_n = {float(C['f_n'][bad[0]])!r} must be > 0")
    _, _, r = separations(x, y, i, j, L)
    gap = r - (R[i] + R[j])
    bad = np.flatnonzero(gap >= 0)
    if bad.size:
        k = bad[0]
        raise FileFormatError(f"{path}, line {lines[k]}: contact ({i[k]}, {j[k]}) does not overlap "
                              f"(|r_ij| - R_i - R_j = {gap[k]:.3g}); fricjam takes k_n from the overlap")


def read(path: str, mu: float, seed: int = 0, balance_tol: float = 1e-2, poisson: float = 0.5,
         kn0: float = 1.0):
    """The :class:`fricjam.store.records.Packing` of a contacts-csv file (module docstring)."""
    s = _sections(path)
    L = _box(path, s["box"])
    P, plines = _table(path, "particles", s["particles"])
    _check_particles(path, P, plines, L)
    check_count(path, P["x"].size, mu, L, P["radius"])
    C, clines = _table(path, "contacts", s["contacts"])
    x, y, R = P["x"].astype(float), P["y"].astype(float), P["radius"].astype(float)
    _check_contacts(path, C, clines, x.size, x, y, R, L)
    # each contact as i < j; f_t keeps its sign (swapping i and j flips n and t, and the force
    # on the new j, the old i, is -f_t t_old = f_t t_new; the torques -R f_t are symmetric)
    i, j, f_t = C["i"].astype(np.int64), C["j"].astype(np.int64), C["f_t"].astype(float)
    swap = i > j
    i, j = np.where(swap, j, i), np.where(swap, i, j)
    order = np.lexsort((j, i))
    return as_packing(x, y, R, L, i[order], j[order], C["f_n"].astype(float)[order], f_t[order], mu,
                      "contacts-csv", path, ASSUMED, seed=seed, balance_tol=balance_tol,
                      poisson=poisson, kn0=kn0)


def write(pk, path: str) -> None:
    """Write a :class:`fricjam.store.records.Packing` as a contacts-csv file (17 significant digits,
    so that reading it back gives the same doubles)."""
    g = lambda v: repr(float(v))  # noqa: E731  (shortest round-trip repr)
    lines = ["# fricjam contacts-csv 1", f"# from a packing of N = {pk.n}, mu = {pk.attrs.get('mu')}",
             "[box]", f"length,{g(pk.box_length)}", "boundary,periodic", "[particles]", "x,y,radius"]
    lines += [f"{g(a)},{g(b)},{g(c)}" for a, b, c in zip(pk.x, pk.y, pk.radius)]
    lines += ["[contacts]", "i,j,f_n,f_t"]
    lines += [f"{int(a)},{int(b)},{g(c)},{g(d)}" for a, b, c, d in
              zip(pk.contact_i, pk.contact_j, pk.f_n, pk.f_t)]
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
