"""The one contact structure of a static packing (model §2, 4): flat arrays over its contacts.

Contract
--------
:class:`ContactSet` holds every contact (delta > 0) of a finished packing as flat arrays of
length C: i, j, n, r, delta, f_n, f_t, k_n, k_t, mobilization, mobilized. Classification
(:mod:`fricjam.spectrum.classify`) and the dynamical matrix (:mod:`fricjam.spectrum.dynmat`) both read it.
:func:`build_contact_set` builds it from stored positions and the stored elastic forces;
:func:`separations` is the NumPy minimum image shared by everything that is not a compiled
kernel. NumPy only (no numba), so the light per-packing jobs start fast.

Conventions as in :mod:`fricjam.packer.contacts`: r_ij = r_j - r_i (minimum image), n = r_ij / |r_ij|,
delta = R_i + R_j - |r_ij|, k_n and k_t = kappa k_n from the file's contact law
(:mod:`fricjam.law`: Hertz, k_n = dF_n/ddelta, by default). Units: lengths in mean diameters,
forces in k_n0 (mean diameter)^2, stiffnesses in k_n0 mean diameter.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fricjam.law import get as get_law, of_attrs
from fricjam.params import KAPPA_DEFAULT


def wrap(d, L):
    """Minimum image of separations d (NumPy, any shape): d - L floor(d / L + 1/2), the
    formula of the compiled :func:`fricjam.packer.contacts.minimum_image`."""
    return d - L * np.floor(d / L + 0.5)


def separations(x, y, i, j, L):
    """Minimum-image separations r_ij = r_j - r_i of index pairs (NumPy): (dx, dy, |r_ij|)."""
    dx = wrap(x[j] - x[i], L)
    dy = wrap(y[j] - y[i], L)
    return dx, dy, np.hypot(dx, dy)


@dataclass(frozen=True)
class ContactSet:
    """All contacts (delta > 0) of a static packing, as flat arrays of length C.

    i, j : int64 particle indices (i < j not required); n : (C, 2) unit normals i -> j;
    r : centre distances; delta : overlaps; f_n, f_t : normal and elastic tangential forces;
    k_n : Hertz stiffness 1.5 kn0 sqrt(R_eff delta); k_t : kappa k_n;
    mobilization : |f_t| / (mu f_n) (1 for mu = 0, where every contact slides);
    mobilized : mobilization >= 1 - eps_m.
    """

    i: np.ndarray
    j: np.ndarray
    n: np.ndarray
    r: np.ndarray
    delta: np.ndarray
    f_n: np.ndarray
    f_t: np.ndarray
    k_n: np.ndarray
    k_t: np.ndarray
    mobilization: np.ndarray
    mobilized: np.ndarray

    @property
    def size(self) -> int:
        return int(self.i.shape[0])

    def subset(self, keep: np.ndarray) -> "ContactSet":
        """The contacts selected by a boolean mask or index array."""
        return ContactSet(**{k: getattr(self, k)[keep] for k in self.__dataclass_fields__})


def mobilization(f_t, f_n, mu):
    """m = |f_t| / (mu f_n) (model §4); defined as 1 when mu == 0 (the contact cannot stick)."""
    f_t, f_n = np.asarray(f_t, float), np.asarray(f_n, float)
    if mu == 0:
        return np.ones_like(f_t)
    with np.errstate(divide="ignore", invalid="ignore"):
        m = np.abs(f_t) / (mu * f_n)
    return np.where(f_n > 0, m, 0.0)


def build_contact_set(x, y, R, L, ci, cj, f_t, mu, kn0=1.0, kappa=None, eps_m=1e-6,
                      f_n=None, law=None):
    """The :class:`ContactSet` of contacts (ci, cj) with stored elastic f_t (and f_n).

    Geometry and k_n are recomputed from the stored positions. Pass the stored f_n (the value
    the packer's Coulomb cap used at these positions) so that the mobilization of a contact
    at the cap is exactly 1; recomputing f_n would differ by rounding, by up to 1e-9 relative
    for a barely touching contact, and move m off 1 (model §3's consistency trap).
    kappa None: the default Poisson ratio's (fricjam.params.KAPPA_DEFAULT); law: a name of
    fricjam.law.LAWS (None: the default, Hertz–Mindlin).
    """
    model = get_law(law)
    kappa = KAPPA_DEFAULT if kappa is None else kappa
    ci = np.asarray(ci, np.int64)
    cj = np.asarray(cj, np.int64)
    dx, dy, r = separations(x, y, ci, cj, L)
    s = R[ci] + R[cj]
    delta = s - r
    R_eff = R[ci] * R[cj] / s
    f_law, k_n = model.normal_numpy(delta, R_eff, kn0)
    f_n = np.asarray(f_law if f_n is None else f_n, float)
    m = mobilization(f_t, f_n, mu)
    n = np.column_stack([dx / r, dy / r]) if r.size else np.zeros((0, 2))
    return ContactSet(i=ci, j=cj, n=n, r=r, delta=delta, f_n=f_n, f_t=np.asarray(f_t, float),
                      k_n=k_n, k_t=model.tangential(k_n, kappa), mobilization=m, mobilized=m >= 1.0 - eps_m)


def from_packing(pk, eps_m: float = 1e-6) -> ContactSet:
    """The ContactSet of a :class:`fricjam.store.records.Packing` (geometry recomputed from the
    stored positions, the stored f_n and f_t)."""
    a = pk.attrs
    return build_contact_set(pk.x, pk.y, pk.radius, pk.box_length, pk.contact_i, pk.contact_j,
                             pk.f_t, float(a["mu"]), kn0=float(a.get("kn0", 1.0)),
                             kappa=file_kappa(a), eps_m=eps_m, f_n=pk.f_n, law=of_attrs(a))


def file_kappa(attrs) -> float:
    """k_t / k_n of a file: its ``kappa`` attribute, or the default Poisson ratio's."""
    return float(attrs.get("kappa", KAPPA_DEFAULT))
