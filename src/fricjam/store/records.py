"""The per-packing file kinds: one writer and one checked reader each, the only place that
knows their variables and attributes.

Contract
--------
Four kinds of file, one per stage. Each is written as a :class:`fricjam.store.ncio.NcData` by
:func:`fricjam.store.ncio.write_atomic` and read fully by :func:`fricjam.store.ncio.open_checked` (a
missing, truncated, corrupt or foreign file raises :class:`fricjam.store.ncio.FileFormatError`
naming it) into a typed record, so no other module names a file variable:

* packing (``results/packings/...``, model §3): :func:`packing_record` from a
  :class:`Packing` (what :func:`fricjam.packer.pack.prepare` returns); :func:`read_packing` gives
  the :class:`Packing` back (None after a message for an unconverged packing unless allowed);
  :func:`packing_attrs` reads the attributes alone.
* classes (``results/classes/...``, model §4): :func:`classes_record` from the result of
  :func:`fricjam.spectrum.classify.classify` and :func:`fricjam.spectrum.classify.scan`; :func:`read_classes`
  gives a :class:`Classes`; :func:`classes_for_packing` (a classes file checked against its
  packing, as the dynamical-matrix stage uses it).
* dynmat (``results/dynmat/...``, model §5): :func:`dynmat_record`; :func:`read_dynmat`
  gives a :class:`Dynmat` (D as a SciPy CSR matrix).
* modes (``results/modes/...``, model §6): :func:`modes_record`; :func:`read_modes` gives a
  :class:`Modes`.

Records are compared field by field with :func:`differences` (exactly: packings, classes and
matrices are our own arithmetic, the same bits on every CPU), spectra with
:func:`fricjam.spectrum.eigen.spectrum_differences` (to the rounding of LAPACK, whose kernels and last
bits depend on the CPU). Every record carries the
packing's identity (n_particles, mu, p_target, seed, ...) in ``attrs`` (:func:`identity`)
and CF units and long names on each variable of its file. Study tables (``dataset.nc``,
``approach.nc``, ``preparation.nc``) are xarray datasets defined by their analysis modules
and read with :func:`fricjam.store.ncio.open_dataset_checked`.

Lengths in mean diameters, forces in k_n0 (mean diameter)^2, D in 1/time^2.
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields

import numpy as np

from fricjam.store.ncio import NcData, open_checked, read_attrs, var
from fricjam.law import law_attrs, of_attrs
from fricjam.params import EPS_F_LIST, RATTLER_RULES, eps_label

PACKING_VARS = ("x", "y", "radius", "contact_i", "contact_j", "delta", "f_n", "f_t", "box_length")
"""The variables of a packing file (written by :func:`packing_record`)."""
CLASSES_VARS = ("rattler", "mobilization", "fully_mobilized", "backbone")
SCAN = ("z", "n_m", "dz", "n_nonrattlers", "n_dropped")
SCAN_VARS = tuple(f"{k}_eps_f" for k in SCAN)
"""The classes file's scan over (rattler_rule, eps_f) (fricjam.spectrum.classify.scan)."""
DYNMAT_VARS = ("row", "col", "value", "dof_mass", "dof_particle")
MODES_VARS = ("w_grid", "count_below", "lowest_omega2")
DOF_MASS_UNITS = "density (mean diameter)^2 [x,y]; times diameter^2 [theta]"


# ------------------------------------------------------------------------------ records
@dataclass(eq=False)
class Packing:
    """A prepared packing: positions x, y and radius (N,), box_length, every contact with
    delta > 0 (rattlers included) as contact_i, contact_j, delta, f_n, f_t (C,), and the run's
    attributes (lengths in mean diameters, forces in k_n0 (mean diameter)^2)."""

    x: np.ndarray
    y: np.ndarray
    radius: np.ndarray
    box_length: float
    contact_i: np.ndarray
    contact_j: np.ndarray
    delta: np.ndarray
    f_n: np.ndarray
    f_t: np.ndarray
    attrs: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        """Number of discs N."""
        return int(self.x.shape[0])


@dataclass(frozen=True, eq=False)
class Classes:
    """A packing's classification (model §4): per disc rattler (N,) bool; per contact of the
    packing file mobilization |f_t| / (mu f_n), fully_mobilized, backbone, carries_force (C,)
    (carries_force None in a file made before the force rule); scan: {z, n_m, dz,
    n_nonrattlers, n_dropped} each (rattler_rule, eps_f) over RATTLER_RULES x eps_f_scan (None
    in a file without the scan); attrs: z, n_m, dz, eps_m, eps_f, ... and the identity."""

    rattler: np.ndarray
    mobilization: np.ndarray
    fully_mobilized: np.ndarray
    backbone: np.ndarray
    carries_force: np.ndarray | None
    scan: dict | None
    eps_f_scan: np.ndarray | None
    attrs: dict


@dataclass(frozen=True, eq=False)
class Dynmat:
    """A mass-weighted dynamical matrix (model §5): D (n_dof, n_dof) CSR [1/time^2], per dof its
    mass (dof_mass), particle (dof_particle) and kind (dof_kind: 0 x, 1 y, 2 theta); attrs."""

    D: object
    dof_mass: np.ndarray
    dof_particle: np.ndarray
    dof_kind: np.ndarray | None
    attrs: dict

    @property
    def n_dof(self) -> int:
        return int(self.dof_mass.shape[0])


@dataclass(frozen=True, eq=False)
class Modes:
    """A spectrum (model §6): the integrated DOS count_below on w_grid (w = omega / p^(1/6)),
    the lowest non-trivial omega^2 (lowest_omega2), every omega^2 (omega2, dense only, else
    None) and, when stored, the lowest eigenvectors (vectors (n_dof, K), mass-weighted, with
    vector_omega2 (K,), dof_particle and dof_mass; else None); attrs."""

    w_grid: np.ndarray
    count_below: np.ndarray
    lowest_omega2: np.ndarray
    omega2: np.ndarray | None
    vectors: np.ndarray | None
    vector_omega2: np.ndarray | None
    dof_particle: np.ndarray | None
    dof_mass: np.ndarray | None
    attrs: dict


def _same(a, b) -> bool:
    if a is None or b is None:
        return a is None and b is None
    if hasattr(a, "tocsr"):  # a sparse matrix
        return a.shape == b.shape and (a != b).nnz == 0
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
    return np.array_equal(np.asarray(a), np.asarray(b))


def differences(a, b, skip_attrs=()) -> list[str]:
    """The fields of two records of one kind that differ (arrays exactly), then the attributes
    (as text, those in skip_attrs left out) as '@name'."""
    out = [f.name for f in fields(a) if f.name != "attrs"
           and not _same(getattr(a, f.name), getattr(b, f.name))]
    keys = set(a.attrs) | set(b.attrs)
    return out + [f"@{k}" for k in sorted(keys - set(skip_attrs))
                  if str(a.attrs.get(k)) != str(b.attrs.get(k))]


def _values(ds: NcData, name: str):
    """A variable's values, or None when the file has none of that name."""
    return ds[name].values if name in ds else None


def _flags(ds: NcData, name: str):
    """A flag variable (stored as int8) as booleans, or None when the file has none."""
    return ds[name].values.astype(bool) if name in ds else None


# ------------------------------------------------------------------------------ packing
def packing_record(pk: Packing) -> NcData:
    """The packing file of a :class:`Packing` (names fixed by the packer issue; CF units and
    long names)."""
    L = "mean particle diameter"
    F = "k_n0 (mean diameter)^2"
    ds = NcData(
        {"x": var("particle", pk.x, L, "x coordinate of disc centre"),
         "y": var("particle", pk.y, L, "y coordinate of disc centre"),
         "radius": var("particle", pk.radius, L, "disc radius"),
         "contact_i": var("contact", pk.contact_i.astype(np.int64), "1", "first particle index"),
         "contact_j": var("contact", pk.contact_j.astype(np.int64), "1", "second particle index"),
         "delta": var("contact", pk.delta, L, "overlap R_i + R_j - |r_ij|"),
         "f_n": var("contact", pk.f_n, F, "Hertz normal force"),
         "f_t": var("contact", pk.f_t, F, "elastic Mindlin tangential force on j along t"),
         "box_length": var((), pk.box_length, L, "side of the periodic square box")},
        attrs=dict(pk.attrs, title="fricjam packing"))
    return ds


class UnconvergedPacking(Exception):
    """A packing file that is not converged, read where a converged one is required (the
    command line's exit code 3, fricjam.cli)."""


def read_packing(path: str, allow_unconverged: bool = True) -> Packing:
    """The :class:`Packing` of a packing file; :class:`UnconvergedPacking` naming the file and
    its stop reason if it is unconverged and not allowed."""
    ds = open_checked(path, "packing", PACKING_VARS)
    if not int(ds.attrs.get("converged", 0)) and not allow_unconverged:
        raise UnconvergedPacking(f"{path}: packing is not converged ({unconverged_reason(ds.attrs)}); "
                                 "refusing (--allow-unconverged goes on, the output flagged "
                                 "packing_converged = 0)")
    v = {k: ds[k].values for k in PACKING_VARS}
    return Packing(**dict(v, box_length=float(v["box_length"])), attrs=dict(ds.attrs))


def unconverged_reason(attrs: dict) -> str:
    """An unconverged packing's stop reason and residuals, from its attributes, in one phrase."""
    parts = [str(attrs.get("stop_reason", "unknown stop"))]
    if "p_measured" in attrs and "p_target" in attrs and float(attrs["p_target"]) > 0:
        parts.append(f"p/p_target = {float(attrs['p_measured']) / float(attrs['p_target']):.6g}")
    for key, name in (("max_force_residual", "max|F_i|/<f_n>"), ("max_torque_residual", "max|tau_i|/R_i/<f_n>"),
                      ("kinetic_energy", "KE/(<f_n><delta>)")):
        if key in attrs:
            parts.append(f"{name} = {float(attrs[key]):.3g}")
    if "steps" in attrs:
        parts.append(f"after {int(attrs['steps'])} steps")
    return ", ".join(parts)


def require_history(pk: Packing, path: str, what: str) -> None:
    """ValueError naming path if the packing was imported without its pairs' tangential
    history (attribute tangential_history = absent, f_t NaN: fricjam.peers.importers.lammps) and
    what (a quantity that needs f_t) is asked of it."""
    if pk.attrs.get("tangential_history") == "absent" or not np.all(np.isfinite(pk.f_t)):
        raise ValueError(f"{path}: imported without the pairs' tangential history (f_t unknown): "
                         f"{what} cannot be computed (import it with --pairs, the pair/local dump); "
                         "the elastic and frictionless matrices do not need it")


def packing_attrs(path: str) -> dict:
    """The attributes of a packing file (protocol, steps, wall time, convergence), read
    without its variables."""
    return read_attrs(path, "packing")


def identity(ds) -> dict:
    """The packing's identity and run, carried by every record made from it."""
    keys = ("n_particles", "mu", "p_target", "p_measured", "seed", "steps", "wall_time_s",
            "stop_reason")
    out = {k: ds.attrs[k] for k in keys if k in ds.attrs}
    out["packing_converged"] = int(ds.attrs.get("converged", 0))
    out.update(law_attrs(of_attrs(ds.attrs)))  # contact_law, for a law other than the default
    return out


# ------------------------------------------------------------------------------ classes
def _scan_vars(sc) -> dict:
    """The classes file's scan over (rattler_rule, eps_f) (fricjam.spectrum.classify.scan)."""
    dims = ("rattler_rule", "eps_f")
    out = {
        "eps_f": var("eps_f", np.array(EPS_F_LIST), "1",
                     "force threshold: contacts with f_n < eps_f <f_n> dropped"),
        "rattler_rule": var("rattler_rule", np.array(RATTLER_RULES, dtype=object), "",
                            "rattler rule: degree (< 2 contacts) or stability (< 3 constraints, "
                            "mobilized 1, sticking 2)")}
    names = dict(z="contact number z at each (rattler_rule, eps_f)",
                 n_m="n_m at each (rattler_rule, eps_f)",
                 dz="z - 3 - n_m at each (rattler_rule, eps_f)",
                 n_nonrattlers="non-rattlers N' at each (rattler_rule, eps_f)",
                 n_dropped="contacts with f_n < eps_f <f_n> (dropped)")
    for k in SCAN:
        out[f"{k}_eps_f"] = var(dims, sc[k], "1", names[k])
    return out


def classes_record(c: dict, sc: dict, ds: Packing, source: str, eps_m: float, eps_f: float,
                   rattler_rule: str) -> NcData:
    """The classes file of packing ds (read from file source): c from fricjam.spectrum.classify.classify, sc from
    fricjam.spectrum.classify.scan."""
    attrs = dict(identity(ds), z=c["z"], n_m=c["n_m"], dz=c["dz"],
                 n_nonrattlers=c["n_nonrattlers"], n_contacts_backbone=c["n_contacts_backbone"],
                 eps_m=eps_m, flag=c["flag"], source=source,
                 definitions="z = 2 N_c / N'; n_m = fully mobilized backbone contacts / N'; "
                             "dz = z - 3 - n_m; m = |f_t| / (mu f_n)")
    for e, v in c["n_m_eps"].items():
        attrs[f"n_m_eps_{eps_label(e)}"] = v
    attrs.update(eps_f=eps_f, rattler_rule=rattler_rule, n_dropped=c["n_dropped"],
                 f_n_mean=c["f_n_mean"],
                 contact_rule="a contact with f_n < eps_f <f_n> (<f_n> over every contact of the "
                              "packing file) is no contact for rattlers, z, n_m, dz, D")
    return NcData({
        "rattler": var("particle", c["rattler"].astype(np.int8), "1", "rattler flag (iterative removal)"),
        "mobilization": var("contact", c["mobilization"], "1", "mobilization |f_t| / (mu f_n)"),
        "fully_mobilized": var("contact", c["fully_mobilized"].astype(np.int8), "1",
                               "fully mobilized, m >= 1 - eps_m"),
        "backbone": var("contact", c["backbone"].astype(np.int8), "1",
                        "contact that carries force between two non-rattlers"),
        "carries_force": var("contact", c["carries_force"].astype(np.int8), "1",
                             "f_n >= eps_f <f_n>: a contact for the classification and D"),
        **_scan_vars(sc)}, attrs=attrs)


def classes_attrs(path: str) -> dict:
    """The attributes of a classes file (z, n_m, dz, the packing's identity and convergence),
    read without its variables."""
    return read_attrs(path, "classes")


def read_classes(path: str, scan: bool = False) -> Classes:
    """The :class:`Classes` of a classes file (its scan checked present when scan)."""
    ds = open_checked(path, "classes", CLASSES_VARS + (SCAN_VARS if scan else ()))
    has_scan = all(k in ds for k in SCAN_VARS)
    return Classes(rattler=_flags(ds, "rattler"), mobilization=ds["mobilization"].values,
                   fully_mobilized=_flags(ds, "fully_mobilized"), backbone=_flags(ds, "backbone"),
                   carries_force=_flags(ds, "carries_force"),
                   scan={k: ds[f"{k}_eps_f"].values for k in SCAN} if has_scan else None,
                   eps_f_scan=_values(ds, "eps_f") if has_scan else None, attrs=dict(ds.attrs))


def classes_for_packing(path: str, packing_path: str, pk: Packing, cs, eps_m: float):
    """The classification of a classes file, checked to belong to the packing pk: returns
    (ContactSet of the contacts that carry force, with their fully_mobilized flags; dict with
    rattler, z, n_m, dz, n_nonrattlers, eps_f, rattler_rule, n_dropped)."""
    import dataclasses

    cl = read_classes(path)
    for k in ("seed", "mu", "p_target", "n_particles"):
        if k in cl.attrs and k in pk.attrs and cl.attrs[k] != pk.attrs[k]:
            raise ValueError(f"{path}: {k} = {cl.attrs[k]} is not the packing's ({pk.attrs[k]}, {packing_path})")
    if cl.fully_mobilized.shape[0] != cs.size or cl.rattler.shape[0] != pk.n:
        raise ValueError(f"{path}: its contacts and particles are not those of {packing_path}")
    if abs(float(cl.attrs["eps_m"]) - eps_m) > 1e-15 * eps_m:
        raise ValueError(f"parameter 'eps_m' = {eps_m} differs from {path}'s ({cl.attrs['eps_m']})")
    if cl.carries_force is None or "eps_f" not in cl.attrs:
        raise ValueError(f"{path}: made before the force rule (no carries_force, eps_f); rerun "
                         "its classify step")
    cs = dataclasses.replace(cs, mobilized=cl.fully_mobilized).subset(cl.carries_force)
    c = {k: cl.attrs[k] for k in ("z", "n_m", "dz", "n_nonrattlers", "eps_f", "rattler_rule",
                                  "n_dropped")}
    c["rattler"] = cl.rattler
    return cs, c


# ------------------------------------------------------------------------------ dynmat
def dynmat_record(D, mass, dof_particle, ds: Packing, c: dict, n_free: int, source: str,
                  treatment: str, soft_scale: float, eps_m: float, assembly_time_s: float) -> NcData:
    """The dynmat file: the sparse (COO) mass-weighted D of packing ds with its dofs; c the
    classification it was built on (z, n_m, dz, n_nonrattlers, eps_f, rattler_rule, n_dropped)."""
    coo = D.tocoo()
    return NcData({
        "row": var("entry", coo.row.astype(np.int64), "1", "row dof index of a nonzero of D"),
        "col": var("entry", coo.col.astype(np.int64), "1", "column dof index of a nonzero of D"),
        "value": var("entry", coo.data, "1/time^2", "mass-weighted dynamical matrix entry"),
        "dof_mass": var("dof", mass, DOF_MASS_UNITS, "mass or moment of inertia of the dof"),
        "dof_particle": var("dof", dof_particle.astype(np.int64), "1", "particle index of the dof"),
        "dof_kind": var("dof", np.tile(np.arange(3, dtype=np.int8), mass.size // 3), "1",
                        "0 = x, 1 = y, 2 = theta")},
        attrs=dict(identity(ds), treatment=treatment, soft_scale=soft_scale, eps_m=eps_m,
                   n_nonrattlers=c["n_nonrattlers"], n_dof=int(mass.size), z=c["z"], n_m=c["n_m"],
                   dz=c["dz"], assembly_time_s=assembly_time_s, source=source, n_free_rotations=n_free,
                   eps_f=c["eps_f"], rattler_rule=c["rattler_rule"], n_dropped=c["n_dropped"],
                   n_free_rotations_note="non-rattlers with no contact keeping k_t > 0: each "
                                         "adds an exact zero mode (a free spin)",
                   model="paper eq. (2), non-potential O(f_t) term neglected"))


def read_dynmat(path: str) -> Dynmat:
    """The :class:`Dynmat` of a dynmat file (D assembled as a SciPy CSR matrix)."""
    import scipy.sparse as sp

    ds = open_checked(path, "dynmat", DYNMAT_VARS)
    n = ds.sizes.get("dof", 0)
    D = sp.csr_matrix((ds["value"].values, (ds["row"].values, ds["col"].values)), shape=(n, n))
    return Dynmat(D=D, dof_mass=ds["dof_mass"].values, dof_particle=ds["dof_particle"].values,
                  dof_kind=_values(ds, "dof_kind"), attrs=dict(ds.attrs))


# ------------------------------------------------------------------------------ modes
def modes_record(r: dict, w_grid, dm: Dynmat, source: str, zero_tol: float, bandwidth: float,
                 eigen_time_s: float, vectors: int) -> NcData:
    """The modes file of the dynmat record dm: r from fricjam.spectrum.eigen.analyse on the count grid
    w_grid (and its lowest eigenvectors when vectors > 0)."""
    data = {
        "w_grid": var("w_grid", w_grid, "1", "rescaled frequency w = omega / p^(1/6) of the count grid"),
        "count_below": var("w_grid", r["count_below"], "1",
                           "integrated DOS C(w): modes with zero_tol_abs < omega^2 < (w p^(1/6))^2"),
        "lowest_omega2": var("lowest", r["lowest_omega2"], "1/time^2",
                             "lowest non-trivial eigenvalues omega^2, ascending")}
    if "omega2" in r:
        data["omega2"] = var("mode", r["omega2"], "1/time^2", "eigenvalue omega^2 of D, ascending")
    attrs = {k: dm.attrs[k] for k in dm.attrs if k not in ("fricjam_kind", "fricjam_version", "Conventions")}
    attrs.update(method=r["method"], n_zero=r["n_zero"], n_negative=r["n_negative"],
                 zero_tol_abs=r["tol"], zero_tol_rel=zero_tol, lambda_max=r["lambda_max"],
                 n_shifted=r["n_shifted"], max_shift_rel=r["max_shift"],
                 shift_note="slice: shifts moved off an eigenvalue or a tiny pivot, in units of "
                            "lambda_max (fricjam.eigen.SHIFTS)",
                 eigen_time_s=eigen_time_s, bandwidth=bandwidth, source=source)
    if vectors:
        data["vector_omega2"] = var("vector", r["vector_omega2"], "1/time^2", "eigenvalue of a stored eigenvector")
        data["vectors"] = var(("dof", "vector"), r["vectors"], "1",
                              "lowest non-trivial eigenvectors of D (unit norm, mass-weighted coordinates)")
        data["dof_particle"] = var("dof", dm.dof_particle, "1", "particle index of the dof")
        data["dof_mass"] = var("dof", dm.dof_mass, DOF_MASS_UNITS,
                               "mass or moment of inertia of the dof")
    return NcData(data, attrs)


def read_modes(path: str, vectors: bool = False) -> Modes:
    """The :class:`Modes` of a modes file (its eigenvectors checked present when vectors)."""
    ds = open_checked(path, "modes", MODES_VARS + (("vectors",) if vectors else ()))
    return Modes(w_grid=ds["w_grid"].values, count_below=ds["count_below"].values,
                 lowest_omega2=ds["lowest_omega2"].values, omega2=_values(ds, "omega2"),
                 vectors=_values(ds, "vectors"), vector_omega2=_values(ds, "vector_omega2"),
                 dof_particle=_values(ds, "dof_particle"), dof_mass=_values(ds, "dof_mass"),
                 attrs=dict(ds.attrs))


# ------------------------------------------------------------------------------ arguments
def parse_bins(text: str):
    """DOS bin edges from 'W_MIN,W_MAX,N' (the command line's --bins)."""
    try:
        lo, hi, n = text.split(",")
        lo, hi, n = float(lo), float(hi), int(n)
    except ValueError:
        raise ValueError(f"parameter 'bins' = {text!r} must be W_MIN,W_MAX,N") from None
    if not (0 <= lo < hi and n >= 1):
        raise ValueError(f"parameter 'bins' = {text!r} needs 0 <= W_MIN < W_MAX and N >= 1")
    return np.linspace(lo, hi, n + 1)


__all__ = ["UnconvergedPacking", "unconverged_reason", "PACKING_VARS", "CLASSES_VARS", "SCAN", "SCAN_VARS", "DYNMAT_VARS", "MODES_VARS",
           "Packing", "Classes", "Dynmat", "Modes", "differences", "require_history",
           "packing_record",
           "read_packing", "packing_attrs", "identity", "classes_record", "classes_attrs", "read_classes",
           "classes_for_packing", "dynmat_record", "read_dynmat", "modes_record", "read_modes",
           "parse_bins"]
