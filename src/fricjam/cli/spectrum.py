"""Subcommands ``classify``, ``dynmat`` and ``dos``: from a packing file to its spectrum.

Each reads its input with the checked readers of :mod:`fricjam.store.records` (clear error for a
missing or truncated file), refuses an unconverged packing unless ``--allow-unconverged`` (exit 3,
an ``error:`` line, no output; allowed, a warning, and the output carries
``packing_converged = 0``), writes its output atomically and prints one summary line on stderr.
``dos`` takes the w* bandwidth for the matrix's own N where none is given
(:func:`fricjam.spectrum.dos.default_bandwidth`) and says which it took.
"""
from __future__ import annotations

import sys
import time

from fricjam.spectrum.classify import RATTLER_RULES, classify, scan
from fricjam.store.contactset import file_kappa, from_packing
from fricjam.spectrum.dynmat import TREATMENTS
from fricjam.law import of_attrs
from fricjam.store.ncio import check_writable, write_atomic
from fricjam.params import CLASSIFY_DEFAULTS as CD, DOS_DEFAULTS as DD, SOFT_SCALE
from fricjam.store.records import (classes_for_packing, classes_record, dynmat_record, modes_record, parse_bins,
                             read_dynmat, read_packing, require_history, unconverged_reason)


ALLOW_HELP = ("go on with an unconverged packing (a warning, exit 0, the output flagged "
              "packing_converged = 0); without it such a packing is refused with exit 3")


def _check_eps(eps, eps_f=0.0, rule="degree"):
    if not 0 < eps < 1:
        raise ValueError(f"parameter 'eps_m' = {eps!r} must be in (0, 1)")
    if eps_f is not None and not 0 <= eps_f < 1:
        raise ValueError(f"parameter 'eps_f' = {eps_f!r} must be in [0, 1)")
    if rule is not None and rule not in RATTLER_RULES:
        raise ValueError(f"parameter 'rattler_rule' = {rule!r} is not one of {RATTLER_RULES}")


def read_checked(a, cmd: str):
    """The packing of a.packing (UnconvergedPacking unless a.allow_unconverged); an allowed
    unconverged one is named in a warning."""
    pk = read_packing(a.packing, a.allow_unconverged)
    if not int(pk.attrs.get("converged", 0)):
        print(f"fricjam {cmd}: warning: {a.packing} is not converged ({unconverged_reason(pk.attrs)}); "
              "going on (--allow-unconverged): the output carries packing_converged = 0", file=sys.stderr)
    return pk


# ------------------------------------------------------------------------------ classify
def run_classify(a):
    _check_eps(a.eps_m, a.eps_f, a.rattler_rule)
    check_writable(a.out)
    pk = read_checked(a, "classify")
    n, mu = pk.n, float(pk.attrs["mu"])
    if mu > 0:
        require_history(pk, a.packing, "the mobilization m, n_m and dz")
    cs = from_packing(pk, a.eps_m)
    c = classify(cs, n, mu, a.eps_m, eps_f=a.eps_f, rattler_rule=a.rattler_rule)
    out = classes_record(c, scan(cs, n, mu, a.eps_m), pk, a.packing, a.eps_m, a.eps_f, a.rattler_rule)
    write_atomic(out, a.out, kind="classes")
    print(f"z={c['z']:.4f} n_m={c['n_m']:.4f} dz={c['dz']:.4f} N'={c['n_nonrattlers']} "
          f"dropped={c['n_dropped']} (eps_f={a.eps_f:g}, {a.rattler_rule}) {c['flag']}",
          file=sys.stderr)
    return 0


# ------------------------------------------------------------------------------ dynmat
def run_dynmat(a):
    from fricjam.spectrum.dynmat import dynamical_matrix

    _check_eps(a.eps_m, a.eps_f, a.rattler_rule)
    if not a.soft_scale > 0:
        raise ValueError(f"parameter 'soft_scale' = {a.soft_scale!r} must be > 0")
    check_writable(a.out)
    pk = read_checked(a, "dynmat")
    if a.treatment in ("slip", "soft"):
        require_history(pk, a.packing, f"the {a.treatment} matrix (which contacts are mobilized)")
    t0 = time.perf_counter()
    cs = from_packing(pk, a.eps_m)
    mu = float(pk.attrs["mu"])
    if a.classes:
        cs, c = classes_for_packing(a.classes, a.packing, pk, cs, a.eps_m)
        for k in ("eps_f", "rattler_rule"):
            if getattr(a, k) is not None and getattr(a, k) != c[k]:
                theirs = c[k].item() if hasattr(c[k], "item") else c[k]  # 1e-05, not np.float64(1e-05)
                raise ValueError(f"parameter '{k}' = {getattr(a, k)!r} differs from "
                                 f"{a.classes}'s ({theirs!r})")
    else:
        eps_f = CD["eps_f"] if a.eps_f is None else a.eps_f
        rule = a.rattler_rule or CD["rattler_rule"]
        c = classify(cs, pk.n, mu, a.eps_m, eps_f=eps_f, rattler_rule=rule)
        cs = cs.subset(c["carries_force"])
        c.update(eps_f=eps_f, rattler_rule=rule)
    D, mass, dof_particle, n_free = dynamical_matrix(cs, pk.radius, c["rattler"], a.treatment,
                                             file_kappa(pk.attrs), a.soft_scale)
    t_asm = time.perf_counter() - t0
    out = dynmat_record(D, mass, dof_particle, pk, c, n_free, a.packing, a.treatment, a.soft_scale,
                        a.eps_m, t_asm)
    write_atomic(out, a.out, kind="dynmat")
    print(f"{a.out}: {a.treatment} matrix of {D.shape[0] // 3} non-rattlers of {pk.n} ({D.shape[0]} dof, "
          f"{D.nnz} non-zeros; {n_free} free rotations), {t_asm:.2f}s", file=sys.stderr)
    return 0


# ------------------------------------------------------------------------------ dos
def run_dos(a):
    from fricjam.spectrum.dos import count_grid, default_bandwidth

    if a.vectors < 0:
        raise ValueError(f"parameter 'vectors' = {a.vectors!r} must be >= 0")
    if a.lowest < 1:
        raise ValueError(f"parameter 'lowest' = {a.lowest!r} must be >= 1")
    if not 0 < a.zero_tol < 1e-3:
        raise ValueError(f"parameter 'zero_tol' = {a.zero_tol!r} must be in (0, 1e-3)")
    if a.bandwidth is not None and not a.bandwidth > 0:
        raise ValueError(f"parameter 'bandwidth' = {a.bandwidth!r} must be > 0")
    edges = parse_bins(a.bins)
    check_writable(a.out)
    dm = read_dynmat(a.matrix)
    most = dm.n_dof - 2  # the two box translations are zero modes of every matrix
    if a.vectors > max(most, 0):
        raise ValueError(f"parameter 'vectors' = {a.vectors!r}: {a.matrix} has {dm.n_dof} degrees of "
                         f"freedom, so at most {most} non-trivial eigenvectors")
    n = int(dm.attrs["n_particles"])
    h = default_bandwidth(n) if a.bandwidth is None else a.bandwidth
    out = modes_of(dm, a.matrix, count_grid(edges, h), h, a.method, a.zero_tol, a.lowest, a.vectors)
    write_atomic(out, a.out, kind="modes")
    at = out.attrs
    print(f"{a.matrix}: {dm.n_dof} dof by {at['method']}, {at['n_zero']} zero, {at['n_negative']} "
          f"negative, {at['n_shifted']} shifted counts, {at['eigen_time_s']:.2f}s", file=sys.stderr)
    print(w_star_line(out, h, n, given=a.bandwidth is not None), file=sys.stderr)
    return 0


def w_star_line(out, h: float, n: int, given: bool) -> str:
    """One line: the packing's w* from its own DOS (fricjam.spectrum.dos.packing_w_star, as the
    dataset computes it), whether it is resolved, and the bandwidth h it took."""
    from fricjam.spectrum.dos import H_REF, N_REF, lowest_w, packing_w_star

    at = out.attrs
    w_grid, counts = out.variables["w_grid"].values, out.variables["count_below"].values
    lowest = lowest_w(out.variables["lowest_omega2"].values, float(at["p_target"]), of_attrs(at))
    w, res, err, flag = packing_w_star(w_grid, counts, lowest, h, seed=int(at.get("seed", 0)))
    how = ("--bandwidth" if given else
           f"the default for N = {n}: {H_REF:g} sqrt({N_REF} / N), the study's h at N = {N_REF} "
           "as 1 / L; --bandwidth sets it")
    if flag < 0:
        verdict = "no estimate (D_s never reaches 0.2 D_s(1))"
    elif flag:
        verdict = f"resolved (above the resolution {res:.3f} = max(h, lowest w))"
    else:
        verdict = f"an upper limit (not above the resolution {res:.3f} = max(h, lowest w))"
    return f"w* = {w:.4f} +- {err:.4f} (counting), {verdict}; h = {h:.4g} ({how})"


def modes_of(dm, source: str, w_grid, bandwidth: float, method: str = "auto",
             zero_tol: float = 1e-9, lowest: int = 10, vectors: int = 0, driver=None):
    """The modes record of the dos stage for the dynmat record dm (read from source), timed:
    fricjam.spectrum.eigen.analyse on the count grid w_grid (driver: the dense method's LAPACK
    driver, None for scipy's default; the golden tests vary it)."""
    from fricjam.spectrum.eigen import analyse

    t0 = time.perf_counter()
    r = analyse(dm.D, float(dm.attrs["p_target"]), w_grid, method, zero_tol, lowest, vectors, driver,
                of_attrs(dm.attrs))
    return modes_record(r, w_grid, dm, source, zero_tol, bandwidth, time.perf_counter() - t0, vectors)


def add_commands(sub):
    p = sub.add_parser("classify", help="rattlers, z, mobilization and n_m of a packing")
    p.add_argument("packing")
    p.add_argument("--eps-m", dest="eps_m", type=float, default=CD["eps_m"],
                   help=f"mobilization threshold: fully mobilized if m >= 1 - eps_m (default {CD['eps_m']:g})")
    p.add_argument("--eps-f", dest="eps_f", type=float, default=CD["eps_f"],
                   help="force threshold: a contact with f_n < eps_f <f_n> is no contact "
                        f"(default {CD['eps_f']:g}, the study's; 0 keeps every overlap)")
    p.add_argument("--rattler-rule", dest="rattler_rule", choices=RATTLER_RULES, default=CD["rattler_rule"],
                   help="rattlers: degree (< 2 contacts) or stability (< 3 constraints)")
    p.add_argument("--allow-unconverged", action="store_true", help=ALLOW_HELP)
    p.add_argument("--out", required=True, help="output classes file (.nc)")
    p.set_defaults(run=run_classify)

    p = sub.add_parser("dynmat", help="mass-weighted dynamical matrix of a packing (sparse)")
    p.add_argument("packing")
    p.add_argument("--treatment", choices=TREATMENTS, required=True,
                   help="k_t at the contacts (model §5): slip (0 at mobilized contacts, the paper's), "
                        "elastic (kappa k_n everywhere), soft (s^2 k_n), frictionless (0 everywhere)")
    p.add_argument("--classes", default=None,
                   help="the packing's classes file: use its rattlers and mobilized contacts")
    p.add_argument("--soft-scale", dest="soft_scale", type=float, default=SOFT_SCALE,
                   help="s of the soft treatment, k_t = s^2 k_n")
    p.add_argument("--eps-m", dest="eps_m", type=float, default=CD["eps_m"],
                   help=f"mobilization threshold without --classes: fully mobilized if m >= 1 - eps_m "
                        f"(default {CD['eps_m']:g})")
    p.add_argument("--eps-f", dest="eps_f", type=float, default=None,
                   help=f"force threshold without --classes (default {CD['eps_f']:g}, the study's); "
                        "with it, must match")
    p.add_argument("--rattler-rule", dest="rattler_rule", choices=RATTLER_RULES, default=None,
                   help=f"rattler rule without --classes (default {CD['rattler_rule']}); with it, must match")
    p.add_argument("--allow-unconverged", action="store_true", help=ALLOW_HELP)
    p.add_argument("--out", required=True, help="output dynmat file (.nc)")
    p.set_defaults(run=run_dynmat)

    p = sub.add_parser("dos", help="the integrated DOS (and lowest modes) of a dynamical matrix")
    p.add_argument("matrix")
    p.add_argument("--method", choices=("dense", "slice", "auto"), default=DD["method"],
                   help=f"dense eigvalsh, spectrum slicing (inertia counts), or auto (by size; default "
                        f"{DD['method']})")
    b = DD["bins"]
    bins = f"{b['w_min']:g},{b['w_max']:g},{b['n']}"
    p.add_argument("--bins", default=bins,
                   help=f"DOS bins W_MIN,W_MAX,N in w = omega/p^(1/6) (default {bins}, the study's "
                        "shared grid at every N)")
    p.add_argument("--bandwidth", type=float, default=None,
                   help="w* smoothing width h (sets the fine grid h/2; default for the matrix's N, "
                        "0.02 sqrt(1000 / N): the study's 0.02 at N = 1000 scaled as 1 / L)")
    p.add_argument("--lowest", type=int, default=10,
                   help="how many lowest non-trivial eigenvalues to store (default 10)")
    p.add_argument("--vectors", type=int, default=0,
                   help="store the K lowest non-trivial eigenvectors (default 0; K <= dof - 2)")
    p.add_argument("--zero-tol", dest="zero_tol", type=float, default=DD["zero_tol"],
                   help="|lambda| <= zero_tol * max|lambda| counts as a zero mode")
    p.add_argument("--out", required=True, help="output modes file (.nc)")
    p.set_defaults(run=run_dos)
