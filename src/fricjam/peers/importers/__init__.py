"""Packings made elsewhere, as fricjam packing files (issue #31): one module per format.

Contract
--------
:func:`read` (format, path, mu, ...) returns a :class:`fricjam.store.records.Packing` that
``fricjam classify``, ``dynmat``, ``dos`` and fig4 take unchanged, with the attributes of a
fricjam packing (n_particles, mu, p_target = p_measured = the virial pressure of the given
forces, seed, converged, kn0, kappa, ...) and, in addition, ``source_format``,
``source_file``, ``assumed`` (what the format does not say and fricjam assumed) and the
measured balance: ``force_imbalance`` and ``torque_imbalance`` (max |F_i| and max
|tau_i| / R_i over the non-rattlers, in units of <f_n>) and ``coulomb_violations`` (contacts
with |f_t| > mu f_n). A packing whose forces do not balance to ``balance_tol`` is still
written (data from an experiment never balance exactly) with an ``import_warning`` saying by
how much. Bad input raises :class:`fricjam.store.ncio.FileFormatError` naming the file, the line
and the quantity, before anything is written: a binary file (netCDF, say) given as a text
format, a truncated line, fewer discs than a contact network needs (:func:`check_count`), a
box too small for the minimum image, positions, radii or forces that are not finite, and a
packing whose every disc is a rattler (:func:`check_network`: nothing to classify).

Formats: ``contacts-csv`` (:mod:`fricjam.peers.importers.contacts_csv`: positions, radii, box and
per-contact i, j, f_n, f_t, the form of contact-network data from experiments);
``lammps-data`` and ``lammps-dump`` (:mod:`fricjam.peers.importers.lammps`: a data file or a dump of
a 2D granular packing, with the pairs' tangential forces from a ``compute pair/local`` dump;
without them f_t is NaN and ``tangential_history = absent``, and ``fricjam classify`` and the
slip and soft matrices refuse it by name, while the elastic and frictionless matrices and the
rattlers do not need it).

Units: those of the file, read as fricjam's (lengths in mean diameters of the packing,
forces in k_n0 (mean diameter)^2); w = omega / p^(1/6) takes p from the given forces.
"""
from __future__ import annotations

import numpy as np

from fricjam.spectrum.classify import find_rattlers
from fricjam.store.contactset import separations
from fricjam.store.ncio import FileFormatError
from fricjam.params import ContactParams
from fricjam.store.records import Packing

FORMATS = ("contacts-csv", "lammps-data", "lammps-dump")
PRESSURE_CONVENTION = "p = sum_contacts f_n r_ij / (2 L^2) (2D virial of the given forces)"


MAGIC = {b"\x89HDF": "an HDF5 / netCDF-4 file", b"CDF\x01": "a netCDF-3 file", b"CDF\x02": "a netCDF-3 file"}


def read_text(path: str, fmt: str) -> list[str]:
    """The lines of the text file path of format fmt; FileFormatError naming the file if it
    cannot be read or is not UTF-8 text (a netCDF file given as a text format is named so)."""
    try:
        raw = open(path, "rb").read()
    except OSError as exc:
        raise FileFormatError(f"{path}: cannot be read ({exc.strerror})") from None
    for magic, what in MAGIC.items():
        if raw.startswith(magic):
            raise FileFormatError(f"{path}: is {what}, not a {fmt} text file (a fricjam packing file "
                                  "needs no import: classify, dynmat and dos read it)")
    try:
        return raw.decode("utf-8").splitlines()
    except UnicodeDecodeError as exc:
        raise FileFormatError(f"{path}: not a {fmt} text file (byte {raw[exc.start]:#04x} at offset "
                              f"{exc.start} is not UTF-8)") from None


def check_count(path: str, n: int, mu: float, L: float, R) -> None:
    """FileFormatError naming path if n discs cannot form a contact network (a disc that is no
    rattler touches 2 others, 3 at mu = 0, each pair once) or the box is too small
    for the minimum image (L <= 4 max R: a pair could touch through two images)."""
    need = 3 if mu > 0 else 4
    if n < need:
        raise FileFormatError(f"{path}: {n} disc{'s' if n != 1 else ''}: a contact network needs at "
                              f"least {need} (a disc that is no rattler touches {need - 1} others at "
                              f"mu = {mu:g})")
    bad = ~np.isfinite(R) | (R <= 0)
    if bad.any():
        raise FileFormatError(f"{path}: radius of disc {int(np.flatnonzero(bad)[0])} = "
                              f"{float(R[bad][0])!r} must be finite and > 0")
    if not L > 4.0 * float(np.max(R)):
        raise FileFormatError(f"{path}: box length {L!r} <= 4 max R = {4.0 * float(np.max(R))!r}: a pair "
                              "could touch through two images (minimum image invalid)")


def check_network(path: str, n: int, ci, cj, f_n, f_t, mu: float) -> None:
    """FileFormatError naming path if a contact force is not finite (f_t may be NaN throughout:
    no tangential history) or every disc is a rattler (no contact network to classify)."""
    for name, v, allow_nan in (("f_n", f_n, False), ("f_t", f_t, bool(np.isnan(f_t).all()))):
        bad = ~np.isfinite(v) & ~(allow_nan & np.isnan(v))
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise FileFormatError(f"{path}: {name} = {float(v[k])!r} of contact ({int(ci[k])}, {int(cj[k])}) "
                                  "is not finite")
    if find_rattlers(n, ci, cj, mu).all():
        raise FileFormatError(f"{path}: no contact network: all {n} discs are rattlers ({ci.size} "
                              f"contacts; a disc needs {2 if mu > 0 else 3}), so there is nothing to classify")


def contact_sums(x, y, R, L, ci, cj, f_n, f_t):
    """Per disc the net force (fx, fy) and torque tau (N,) of given contact forces (model §2:
    +f_n n + f_t t on j, the opposite on i, torque -R f_t on both), and the contacts'
    centre distances r (C,)."""
    n = x.shape[0]
    dx, dy, r = separations(x, y, ci, cj, L)
    nx, ny = dx / r, dy / r
    gx, gy = f_n * nx - f_t * ny, f_n * ny + f_t * nx
    fx = np.bincount(cj, gx, n) - np.bincount(ci, gx, n)
    fy = np.bincount(cj, gy, n) - np.bincount(ci, gy, n)
    tau = -np.bincount(ci, R[ci] * f_t, n) - np.bincount(cj, R[cj] * f_t, n)
    return fx, fy, tau, r


def balance(x, y, R, L, ci, cj, f_n, f_t, mu):
    """(force_imbalance, torque_imbalance, pressure) of given contact forces: max |F_i| and
    max |tau_i| / R_i over the non-rattlers in units of the mean f_n between them, and the
    virial pressure (model §1), from :func:`contact_sums`."""
    n = x.shape[0]
    fx, fy, tau, r = contact_sums(x, y, R, L, ci, cj, f_n, f_t)
    rat = find_rattlers(n, ci, cj, mu)
    back = ~(rat[ci] | rat[cj])
    mean = float(f_n[back].mean()) if back.any() else float("nan")
    keep = ~rat
    fres = float(np.max(np.hypot(fx, fy)[keep])) / mean if keep.any() else float("nan")
    tres = float(np.max(np.abs(tau[keep]) / R[keep])) / mean if keep.any() else float("nan")
    return fres, tres, float(np.sum(f_n * r) / (2.0 * L * L))


def as_packing(x, y, R, L, ci, cj, f_n, f_t, mu, source_format, source_file, assumed,
               seed=0, balance_tol=1e-2, poisson=0.5, kn0=1.0) -> Packing:
    """The :class:`Packing` of a read packing (module contract), its balance measured; the
    readers have passed its discs and box through :func:`check_count`."""
    contact = ContactParams(mu=mu, kn0=kn0, poisson=poisson)
    check_network(source_file, x.size, ci, cj, f_n, f_t, mu)
    _, _, r = separations(x, y, ci, cj, L)
    known = np.isfinite(f_t).all()  # f_t NaN: imported without the pairs' tangential history
    fres, tres, p = balance(x, y, R, L, ci, cj, f_n, np.nan_to_num(f_t), mu)
    if not known:  # the normal forces alone; the torques are unknown
        tres = float("nan")
    coulomb = int(np.sum(np.abs(f_t[np.isfinite(f_t)]) > mu * f_n[np.isfinite(f_t)] * (1 + 1e-9)))
    attrs = dict(n_particles=int(x.size), mu=float(mu), p_target=p, p_measured=p, seed=int(seed),
                 converged=1, stop_reason=f"imported ({source_format})", steps=0, wall_time_s=0.0,
                 kn0=contact.kn0, poisson=contact.poisson, kappa=contact.kappa,
                 pressure_convention=PRESSURE_CONVENTION, source_format=source_format,
                 source_file=str(source_file), assumed=assumed, force_imbalance=fres,
                 torque_imbalance=tres, coulomb_violations=coulomb, balance_tol=balance_tol)
    if not (fres <= balance_tol and (tres <= balance_tol or not known)):
        alone = "" if known else " (the normal forces alone: f_t is unknown)"
        attrs["import_warning"] = (f"forces do not balance to {balance_tol:g} <f_n>{alone}: max |F_i| = "
                                   f"{fres:.3g} <f_n>, max |tau_i|/R_i = {tres:.3g} <f_n>")
    return Packing(x=x, y=y, radius=R, box_length=float(L), contact_i=ci, contact_j=cj,
                   delta=R[ci] + R[cj] - r, f_n=f_n, f_t=f_t, attrs=attrs)


def read(fmt: str, path: str, mu: float, **kw) -> Packing:
    """The packing of file path in format fmt (one of FORMATS); see the module contract."""
    if fmt not in FORMATS:
        raise ValueError(f"parameter 'format' = {fmt!r} must be one of {FORMATS}")
    if not (np.isfinite(mu) and mu >= 0):
        raise ValueError(f"parameter 'mu' = {mu!r} must be finite and >= 0")
    from fricjam.peers.importers import contacts_csv, lammps  # here: the readers import this module's helpers

    pairs = kw.pop("pairs", None)
    if pairs is not None and fmt == "contacts-csv":
        raise ValueError("parameter 'pairs' is for the LAMMPS formats (contacts-csv has its forces)")
    if fmt == "contacts-csv":
        return contacts_csv.read(path, mu, **kw)
    return lammps.read(path, mu, pairs=pairs, dump=fmt == "lammps-dump", **kw)


__all__ = ["FORMATS", "read", "as_packing", "balance", "contact_sums", "read_text", "check_count",
           "check_network"]
