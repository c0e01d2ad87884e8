"""Subcommands ``classify``, ``dynmat`` and ``dos``: from a packing file to its spectrum.

Each reads its input with :func:`fricjam.ncio.open_checked` (clear error for a missing or
truncated file), refuses an unconverged packing unless ``--allow-unconverged`` (exit 3; the
output then carries ``packing_converged = 0``), and writes its output atomically.
"""
from __future__ import annotations

import sys
import time

import numpy as np

from fricjam.classify import EPS_F_LIST, RATTLER_RULES, classify, eps_label, scan
from fricjam.contactset import from_packing
from fricjam.dynmat import TREATMENTS
from fricjam.ncio import PACKING_VARS, NcData, check_writable, open_checked, var, write_atomic

REFUSED = 3


def load_packing(path: str, allow_unconverged: bool):
    """The packing dataset, or None (after a message) if it is unconverged and not allowed."""
    ds = open_checked(path, "packing", PACKING_VARS)
    if not int(ds.attrs.get("converged", 0)) and not allow_unconverged:
        print(f"{path}: packing is not converged ({ds.attrs.get('stop_reason')}); "
              "refusing (use --allow-unconverged)", file=sys.stderr)
        return None
    return ds


def contact_set_of(ds: NcData, eps_m: float):
    """The ContactSet of a packing dataset (fricjam.contactset.from_packing)."""
    return from_packing(ds, eps_m)


def classes_of(path: str, packing_path: str, ds: NcData, cs, eps_m: float):
    """The classification of a classes file, checked to belong to the packing ds: returns
    (ContactSet of the contacts that carry force, with their fully_mobilized flags; dict with
    rattler, z, n_m, dz, n_nonrattlers, eps_f, rattler_rule, n_dropped)."""
    import dataclasses

    cl = open_checked(path, "classes", ("rattler", "fully_mobilized"))
    for k in ("seed", "mu", "p_target", "n_particles"):
        if k in cl.attrs and k in ds.attrs and cl.attrs[k] != ds.attrs[k]:
            raise ValueError(f"{path}: {k} = {cl.attrs[k]} is not the packing's ({ds.attrs[k]}, {packing_path})")
    if cl.sizes.get("contact") != cs.size or cl.sizes.get("particle") != ds.sizes["particle"]:
        raise ValueError(f"{path}: its contacts and particles are not those of {packing_path}")
    if abs(float(cl.attrs["eps_m"]) - eps_m) > 1e-15 * eps_m:
        raise ValueError(f"parameter 'eps_m' = {eps_m} differs from {path}'s ({cl.attrs['eps_m']})")
    if "carries_force" not in cl or "eps_f" not in cl.attrs:
        raise ValueError(f"{path}: made before the force rule (no carries_force, eps_f); rerun "
                         "its classify step")
    cs = dataclasses.replace(cs, mobilized=cl["fully_mobilized"].values.astype(bool))
    cs = cs.subset(cl["carries_force"].values.astype(bool))
    c = {k: cl.attrs[k] for k in ("z", "n_m", "dz", "n_nonrattlers", "eps_f", "rattler_rule",
                                  "n_dropped")}
    c["rattler"] = cl["rattler"].values.astype(bool)
    return cs, c


def _carry(ds: NcData) -> dict:
    keys = ("n_particles", "mu", "p_target", "p_measured", "seed", "steps", "wall_time_s",
            "stop_reason")
    out = {k: ds.attrs[k] for k in keys if k in ds.attrs}
    out["packing_converged"] = int(ds.attrs.get("converged", 0))
    return out


def _check_eps(eps, eps_f=0.0, rule="degree"):
    if not 0 < eps < 1:
        raise ValueError(f"parameter 'eps_m' = {eps!r} must be in (0, 1)")
    if eps_f is not None and not 0 <= eps_f < 1:
        raise ValueError(f"parameter 'eps_f' = {eps_f!r} must be in [0, 1)")
    if rule is not None and rule not in RATTLER_RULES:
        raise ValueError(f"parameter 'rattler_rule' = {rule!r} is not one of {RATTLER_RULES}")


# ------------------------------------------------------------------------------ classify
def _scan_vars(sc) -> dict:
    """The classes file's scan over (rattler_rule, eps_f) (fricjam.classify.scan)."""
    dims = ("rattler_rule", "eps_f")
    out = {
        "eps_f": var("eps_f", np.array(EPS_F_LIST), "1",
                     "force threshold: contacts with f_n < eps_f <f_n> dropped"),
        "rattler_rule": var("rattler_rule", np.array(RATTLER_RULES, dtype=object), "",
                            "rattler rule: degree (< 2 contacts) or stability (< 3 constraints, "
                            "mobilized 1, sticking 2)")}
    names = dict(z=("contact number z at each (rattler_rule, eps_f)", "z_eps_f"),
                 n_m=("n_m at each (rattler_rule, eps_f)", "n_m_eps_f"),
                 dz=("z - 3 - n_m at each (rattler_rule, eps_f)", "dz_eps_f"),
                 n_nonrattlers=("non-rattlers N' at each (rattler_rule, eps_f)", "n_nonrattlers_eps_f"),
                 n_dropped=("contacts with f_n < eps_f <f_n> (dropped)", "n_dropped_eps_f"))
    for k, (long_name, name) in names.items():
        out[name] = var(dims, sc[k], "1", long_name)
    return out


def run_classify(a):
    _check_eps(a.eps_m, a.eps_f, a.rattler_rule)
    check_writable(a.out)
    ds = load_packing(a.packing, a.allow_unconverged)
    if ds is None:
        return REFUSED
    cs = contact_set_of(ds, a.eps_m)
    n, mu = ds.sizes["particle"], float(ds.attrs["mu"])
    c = classify(cs, n, mu, a.eps_m, eps_f=a.eps_f, rattler_rule=a.rattler_rule)
    attrs = dict(_carry(ds), z=c["z"], n_m=c["n_m"], dz=c["dz"],
                 n_nonrattlers=c["n_nonrattlers"], n_contacts_backbone=c["n_contacts_backbone"],
                 eps_m=a.eps_m, flag=c["flag"], source=a.packing,
                 definitions="z = 2 N_c / N'; n_m = fully mobilized backbone contacts / N'; "
                             "dz = z - 3 - n_m; m = |f_t| / (mu f_n)")
    for e, v in c["n_m_eps"].items():
        attrs[f"n_m_eps_{eps_label(e)}"] = v
    attrs.update(eps_f=a.eps_f, rattler_rule=a.rattler_rule, n_dropped=c["n_dropped"],
                 f_n_mean=c["f_n_mean"],
                 contact_rule="a contact with f_n < eps_f <f_n> (<f_n> over every contact of the "
                              "packing file) is no contact for rattlers, z, n_m, dz, D")
    out = NcData({
        "rattler": var("particle", c["rattler"].astype(np.int8), "1", "rattler flag (iterative removal)"),
        "mobilization": var("contact", c["mobilization"], "1", "mobilization |f_t| / (mu f_n)"),
        "fully_mobilized": var("contact", c["fully_mobilized"].astype(np.int8), "1",
                               "fully mobilized, m >= 1 - eps_m"),
        "backbone": var("contact", c["backbone"].astype(np.int8), "1",
                        "contact that carries force between two non-rattlers"),
        "carries_force": var("contact", c["carries_force"].astype(np.int8), "1",
                             "f_n >= eps_f <f_n>: a contact for the classification and D"),
        **_scan_vars(scan(cs, n, mu, a.eps_m))}, attrs=attrs)
    write_atomic(out, a.out, kind="classes")
    print(f"z={c['z']:.4f} n_m={c['n_m']:.4f} dz={c['dz']:.4f} N'={c['n_nonrattlers']} "
          f"dropped={c['n_dropped']} (eps_f={a.eps_f:g}, {a.rattler_rule}) {c['flag']}",
          file=sys.stderr)
    return 0


# ------------------------------------------------------------------------------ dynmat
def run_dynmat(a):
    from fricjam.dynmat import dynamical_matrix

    _check_eps(a.eps_m, a.eps_f, a.rattler_rule)
    if not a.soft_scale > 0:
        raise ValueError(f"parameter 'soft_scale' = {a.soft_scale!r} must be > 0")
    check_writable(a.out)
    ds = load_packing(a.packing, a.allow_unconverged)
    if ds is None:
        return REFUSED
    t0 = time.perf_counter()
    cs = contact_set_of(ds, a.eps_m)
    mu = float(ds.attrs["mu"])
    if a.classes:
        cs, c = classes_of(a.classes, a.packing, ds, cs, a.eps_m)
        for k in ("eps_f", "rattler_rule"):
            if getattr(a, k) is not None and getattr(a, k) != c[k]:
                raise ValueError(f"parameter '{k}' = {getattr(a, k)!r} differs from "
                                 f"{a.classes}'s ({c[k]!r})")
    else:
        eps_f = 0.0 if a.eps_f is None else a.eps_f
        rule = a.rattler_rule or "degree"
        c = classify(cs, ds.sizes["particle"], mu, a.eps_m, eps_f=eps_f, rattler_rule=rule)
        cs = cs.subset(c["carries_force"])
        c.update(eps_f=eps_f, rattler_rule=rule)
    D, mass, dof_particle, n_free = dynamical_matrix(cs, ds["radius"].values, c["rattler"], a.treatment,
                                             float(ds.attrs.get("kappa", 2 / 3)), a.soft_scale)
    coo = D.tocoo()
    t_asm = time.perf_counter() - t0
    out = NcData({
        "row": var("entry", coo.row.astype(np.int64), "1", "row dof index of a nonzero of D"),
        "col": var("entry", coo.col.astype(np.int64), "1", "column dof index of a nonzero of D"),
        "value": var("entry", coo.data, "1/time^2", "mass-weighted dynamical matrix entry"),
        "dof_mass": var("dof", mass, "density (mean diameter)^2 [x,y]; times diameter^2 [theta]",
                        "mass or moment of inertia of the dof"),
        "dof_particle": var("dof", dof_particle.astype(np.int64), "1", "particle index of the dof"),
        "dof_kind": var("dof", np.tile(np.arange(3, dtype=np.int8), mass.size // 3), "1",
                        "0 = x, 1 = y, 2 = theta")},
        attrs=dict(_carry(ds), treatment=a.treatment, soft_scale=a.soft_scale, eps_m=a.eps_m,
                   n_nonrattlers=c["n_nonrattlers"], n_dof=int(mass.size), z=c["z"], n_m=c["n_m"],
                   dz=c["dz"], assembly_time_s=t_asm, source=a.packing, n_free_rotations=n_free,
                   eps_f=c["eps_f"], rattler_rule=c["rattler_rule"], n_dropped=c["n_dropped"],
                   n_free_rotations_note="non-rattlers with no contact keeping k_t > 0: each "
                                         "adds an exact zero mode (a free spin)",
                   model="paper eq. (2), non-potential O(f_t) term neglected"))
    write_atomic(out, a.out, kind="dynmat")
    return 0


def load_matrix(path: str):
    import scipy.sparse as sp

    ds = open_checked(path, "dynmat", ("row", "col", "value", "dof_mass", "dof_particle"))
    n = ds.sizes.get("dof", 0)
    D = sp.csr_matrix((ds["value"].values, (ds["row"].values, ds["col"].values)), shape=(n, n))
    return ds, D


# ------------------------------------------------------------------------------ dos
def _bins(text: str):
    try:
        lo, hi, n = text.split(",")
        lo, hi, n = float(lo), float(hi), int(n)
    except ValueError:
        raise ValueError(f"parameter 'bins' = {text!r} must be W_MIN,W_MAX,N") from None
    if not (0 <= lo < hi and n >= 1):
        raise ValueError(f"parameter 'bins' = {text!r} needs 0 <= W_MIN < W_MAX and N >= 1")
    return np.linspace(lo, hi, n + 1)


def run_dos(a):
    from fricjam.dos import count_grid
    from fricjam.eigen import analyse

    if a.vectors < 0:
        raise ValueError(f"parameter 'vectors' = {a.vectors!r} must be >= 0")
    if a.lowest < 1:
        raise ValueError(f"parameter 'lowest' = {a.lowest!r} must be >= 1")
    if not 0 < a.zero_tol < 1e-3:
        raise ValueError(f"parameter 'zero_tol' = {a.zero_tol!r} must be in (0, 1e-3)")
    if not a.bandwidth > 0:
        raise ValueError(f"parameter 'bandwidth' = {a.bandwidth!r} must be > 0")
    w_grid = count_grid(_bins(a.bins), a.bandwidth)
    check_writable(a.out)
    ds, D = load_matrix(a.matrix)
    t0 = time.perf_counter()
    r = analyse(D, float(ds.attrs["p_target"]), w_grid, a.method, a.zero_tol, a.lowest, a.vectors)
    t_eig = time.perf_counter() - t0
    data = {
        "w_grid": var("w_grid", w_grid, "1", "rescaled frequency w = omega / p^(1/6) of the count grid"),
        "count_below": var("w_grid", r["count_below"], "1",
                           "integrated DOS C(w): modes with zero_tol_abs < omega^2 < (w p^(1/6))^2"),
        "lowest_omega2": var("lowest", r["lowest_omega2"], "1/time^2",
                             "lowest non-trivial eigenvalues omega^2, ascending")}
    if "omega2" in r:
        data["omega2"] = var("mode", r["omega2"], "1/time^2", "eigenvalue omega^2 of D, ascending")
    attrs = {k: ds.attrs[k] for k in ds.attrs if k not in ("fricjam_kind", "fricjam_version", "Conventions")}
    attrs.update(method=r["method"], n_zero=r["n_zero"], n_negative=r["n_negative"],
                 zero_tol_abs=r["tol"], zero_tol_rel=a.zero_tol, lambda_max=r["lambda_max"],
                 n_shifted=r["n_shifted"], max_shift_rel=r["max_shift"],
                 shift_note="slice: shifts moved off an eigenvalue or a tiny pivot, in units of "
                            "lambda_max (fricjam.eigen.SHIFTS)",
                 eigen_time_s=t_eig, bandwidth=a.bandwidth, source=a.matrix)
    if a.vectors:
        data["vector_omega2"] = var("vector", r["vector_omega2"], "1/time^2", "eigenvalue of a stored eigenvector")
        data["vectors"] = var(("dof", "vector"), r["vectors"], "1",
                              "lowest non-trivial eigenvectors of D (unit norm, mass-weighted coordinates)")
        data["dof_particle"] = var("dof", ds["dof_particle"].values, "1", "particle index of the dof")
        data["dof_mass"] = var("dof", ds["dof_mass"].values, ds["dof_mass"].attrs["units"],
                               "mass or moment of inertia of the dof")
    write_atomic(NcData(data, attrs), a.out, kind="modes")
    print(f"{a.matrix}: {D.shape[0]} dof by {r['method']}, {r['n_zero']} zero, {r['n_negative']} "
          f"negative, {r['n_shifted']} shifted counts, {t_eig:.2f}s", file=sys.stderr)
    return 0


def add_commands(sub):
    p = sub.add_parser("classify", help="rattlers, z, mobilization and n_m of a packing")
    p.add_argument("packing")
    p.add_argument("--eps-m", dest="eps_m", type=float, default=1e-6,
                   help="mobilization threshold: fully mobilized if m >= 1 - eps_m")
    p.add_argument("--eps-f", dest="eps_f", type=float, default=0.0,
                   help="force threshold: a contact with f_n < eps_f <f_n> is no contact")
    p.add_argument("--rattler-rule", dest="rattler_rule", choices=RATTLER_RULES, default="degree",
                   help="rattlers: degree (< 2 contacts) or stability (< 3 constraints)")
    p.add_argument("--allow-unconverged", action="store_true")
    p.add_argument("--out", required=True)
    p.set_defaults(run=run_classify)

    p = sub.add_parser("dynmat", help="mass-weighted dynamical matrix of a packing (sparse)")
    p.add_argument("packing")
    p.add_argument("--treatment", choices=TREATMENTS, required=True)
    p.add_argument("--classes", default=None,
                   help="the packing's classes file: use its rattlers and mobilized contacts")
    p.add_argument("--soft-scale", dest="soft_scale", type=float, default=0.04,
                   help="s of the soft treatment, k_t = s^2 k_n")
    p.add_argument("--eps-m", dest="eps_m", type=float, default=1e-6)
    p.add_argument("--eps-f", dest="eps_f", type=float, default=None,
                   help="force threshold without --classes (default 0); with it, must match")
    p.add_argument("--rattler-rule", dest="rattler_rule", choices=RATTLER_RULES, default=None,
                   help="rattler rule without --classes (default degree); with it, must match")
    p.add_argument("--allow-unconverged", action="store_true")
    p.add_argument("--out", required=True)
    p.set_defaults(run=run_dynmat)

    p = sub.add_parser("dos", help="the integrated DOS (and lowest modes) of a dynamical matrix")
    p.add_argument("matrix")
    p.add_argument("--method", choices=("dense", "slice", "auto"), default="auto",
                   help="dense eigvalsh, spectrum slicing (inertia counts), or auto (by size)")
    p.add_argument("--bins", default="0,3,60", help="DOS bins W_MIN,W_MAX,N (in w = omega/p^(1/6))")
    p.add_argument("--bandwidth", type=float, default=0.05, help="w* smoothing width h (sets the fine grid h/2)")
    p.add_argument("--lowest", type=int, default=10, help="how many lowest non-trivial eigenvalues to store")
    p.add_argument("--vectors", type=int, default=0, help="store the K lowest non-trivial eigenvectors")
    p.add_argument("--zero-tol", dest="zero_tol", type=float, default=1e-9,
                   help="|lambda| <= zero_tol * max|lambda| counts as a zero mode")
    p.add_argument("--out", required=True)
    p.set_defaults(run=run_dos)
