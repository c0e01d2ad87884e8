"""Eigen-solvers of the dynamical matrix (model §5): dense spectra and the lowest modes.

Contract
--------
* :func:`spectrum` diagonalises D densely (LAPACK ``eigvalsh``, exact to rounding) and
  counts zero modes (|lambda| <= zero_tol * max lambda) and negative modes
  (lambda < -zero_tol * max lambda, from the pre-stress term) separately; negative values
  are never square-rooted.
* :func:`eigenvalue_tolerance`: how far two correct dense spectra of one matrix may differ,
  eigenvalue by eigenvalue (another CPU, another LAPACK driver, another BLAS kernel):
  backward stability bounds each computed eigenvalue's error by c(n) eps ||D||_2, and we
  take c(n) = n (the dimension) and ||D||_2 = lambda_max, twice over (both spectra may err).
  What follows from the eigenvalues (counts on a grid, zero and negative mode counts) is
  exact except where an eigenvalue lies within that tolerance of a grid point or of the
  zero-mode threshold (:func:`spectrum_differences`, two modes files compared to it).
* :func:`lowest_modes` returns the K lowest non-trivial eigenpairs by sparse shift-invert
  (ARPACK) around a small negative shift, for when only those are needed (fig4).

Units: D in 1/time^2, eigenvalues omega^2.
"""
from __future__ import annotations

import numpy as np

from fricjam.spectrum.dos import omega2_at
from fricjam.law import of_attrs


LAPACK_DRIVERS = ("evr", "evd", "ev", "evx")  # scipy.linalg.eigvalsh's standard-problem drivers


def spectrum(D, zero_tol: float = 1e-9, driver: str | None = None) -> dict:
    """All eigenvalues (ascending) of D (sparse or dense) with zero and negative mode counts.

    driver: the LAPACK driver of ``scipy.linalg.eigvalsh`` (None: scipy's default, evr); the
    others compute the same spectrum to within :func:`eigenvalue_tolerance`, with other last
    bits (the golden tests use them to stand in for other CPUs)."""
    A = D.toarray() if hasattr(D, "toarray") else np.asarray(D)
    if A.shape[0] == 0:
        return dict(omega2=np.zeros(0), n_zero=0, n_negative=0, tol=0.0)
    import scipy.linalg

    if driver is not None and driver not in LAPACK_DRIVERS:
        raise ValueError(f"parameter 'driver' = {driver!r} must be one of {LAPACK_DRIVERS}")
    lam = scipy.linalg.eigvalsh(A, overwrite_a=True, check_finite=False, driver=driver)
    tol = zero_tol * max(abs(lam[-1]), abs(lam[0]), np.finfo(float).tiny)
    return dict(omega2=lam, n_zero=int(np.sum(np.abs(lam) <= tol)),
                n_negative=int(np.sum(lam < -tol)), tol=float(tol))


def eigenvalue_tolerance(n_dof: int, lambda_max: float) -> float:
    """Largest difference between two correct dense spectra of one n_dof x n_dof symmetric
    matrix with largest |eigenvalue| lambda_max, eigenvalue by eigenvalue: 2 n eps lambda_max.

    A backward-stable solver (every LAPACK driver) returns the exact eigenvalues of D + E with
    ||E||_2 <= c(n) eps ||D||_2, so by Weyl each eigenvalue is off by at most that; c(n) = n
    is the usual conservative growth of Householder tridiagonalisation, and two spectra
    (two CPUs, two drivers) may each be off by it. Measured: at most 2.7 eps lambda_max between the
    drivers evr, evd, ev and evx at n = 45 (the golden packing), inside 90 eps lambda_max;
    benchmarks/RESULTS.md §25 for larger n and for OpenBLAS's kernels of other CPUs.
    """
    return 2.0 * max(int(n_dof), 1) * float(np.finfo(float).eps) * abs(float(lambda_max))


def lowest_modes(D, k: int, above: float, tol: float = 1e-10):
    """The K lowest eigenpairs with eigenvalue above `above` (the zero-mode tolerance), by
    shift-invert Lanczos (ARPACK) at sigma = 10 * above.

    In shift-invert mode ARPACK sees nu = 1 / (lambda - sigma): asking for the largest
    algebraic nu returns the eigenvalues just above sigma, and the zero and negative modes
    (nu < 0) never enter the Krylov space, however many there are (a packing at mu = 0.3 has
    one free spin per hundred discs). The inverse is the symmetric factorisation of the
    slicing (SuperLU, symmetric mode, no pivoting), checked by its backward error, with
    ARPACK's own pivoted LU as the fallback. tol: the relative accuracy asked of ARPACK.
    Returns (omega2 (K,), vectors (n_dof, K)).
    """
    n = D.shape[0]
    k = min(k, n - 2)
    if k <= 0:
        return np.zeros(0), np.zeros((n, 0))
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    sigma = 10.0 * above
    A = (D - sigma * sp.identity(n, format="csc")).tocsc()
    lu = _symmetric_lu(A)
    opinv = None
    if lu is not None:
        _, berr = _check_solve(A, lu, np.random.default_rng(2))
        if np.isfinite(berr) and berr < BERR_TOL:
            opinv = spla.LinearOperator((n, n), matvec=lu.solve, dtype=float)
    v0 = np.random.default_rng(3).standard_normal(n)
    lam, vec = spla.eigsh(D.tocsc(), k=k, sigma=sigma, which="LA", OPinv=opinv, tol=tol, v0=v0)
    order = np.argsort(lam)
    keep = lam[order] > above
    return lam[order][keep], vec[:, order][:, keep]


def _check_solve(A, lu, rng):
    """x = A^-1 b for a random b by the factorisation lu, and its normwise backward error
    |b - A x|_inf / (|A|_inf |x|_inf + |b|_inf)."""
    b = rng.standard_normal(A.shape[0])
    x = lu.solve(b)
    norm_a = float(abs(A).sum(axis=1).max())
    return x, float(np.abs(b - A @ x).max() / (norm_a * np.abs(x).max() + np.abs(b).max()))


def _symmetric_lu(A):
    """SuperLU of a symmetric A in symmetric mode without pivoting (A = P L D L^T P^T), or
    None if it fails or pivots (then the inertia argument and the speed are lost)."""
    import scipy.sparse.linalg as spla

    try:
        lu = spla.splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True, "Equil": False})
    except RuntimeError:
        return None
    return lu if np.array_equal(lu.perm_r, lu.perm_c) else None


# ---------------------------------------------------------------------------------------
# spectrum slicing: the integrated DOS by counting (Sylvester's law of inertia)
# ---------------------------------------------------------------------------------------

NEAR_TOL = 1e-10  # an eigenvalue within NEAR_TOL * lambda_max of sigma makes the count ambiguous
BERR_TOL = 1e-9  # backward error of a check solve above this: the factorisation is unstable
SHIFTS = (1e-8, 1e-7, 1e-6)  # sigma moves up by these multiples of lambda_max, in turn
INVERSE_ITERATIONS = 4  # inverse-iteration steps that estimate the eigenvalue nearest sigma


class SliceError(RuntimeError):
    """No reliable inertia count at a shift even after moving it (never a silent count)."""


LANCZOS_TOL = 1e-8  # relative accuracy of lambda_max by Lanczos (the slicing's scale)


def largest_eigenvalue(D) -> float:
    """lambda_max of D by Lanczos (ARPACK, relative accuracy LANCZOS_TOL); 0 if D is empty."""
    import scipy.sparse.linalg as spla

    n = D.shape[0]
    if n == 0:
        return 0.0
    if n < 20:
        return float(np.linalg.eigvalsh(D.toarray() if hasattr(D, "toarray") else D)[-1])
    v0 = np.random.default_rng(0).standard_normal(n)
    return float(spla.eigsh(D, k=1, which="LA", tol=LANCZOS_TOL, v0=v0,
                            return_eigenvectors=False)[0])


def _factor_count(A, rng):
    """Negative pivots of A = P L D L^T P^T (SuperLU, symmetric mode, no pivoting) with what
    decides whether to trust them: (count, distance to the nearest eigenvalue, backward error,
    reason). The distance is 1 / |A^-1 x| after INVERSE_ITERATIONS steps of inverse iteration
    from a random x, an upper bound on the smallest |eigenvalue| of A that is tight exactly
    when one eigenvalue is much nearer sigma than the others (the dangerous case)."""
    lu = _symmetric_lu(A)
    if lu is None:  # an exactly singular pivot, or row pivoting (the inertia needs L D L^T)
        return None, 0.0, np.inf, "factorisation failed or pivoted"
    d = lu.U.diagonal()
    x, berr = _check_solve(A, lu, rng)
    y = x / np.linalg.norm(x)
    grow = 0.0
    for _ in range(INVERSE_ITERATIONS):
        z = lu.solve(y)
        grow = float(np.linalg.norm(z))
        y = z / grow
    if not (np.isfinite(berr) and np.isfinite(grow)):
        return None, 0.0, np.inf, "non-finite solve"
    return int(np.sum(d < 0)), 1.0 / grow, berr, ""


def count_below(D, sigma: float, lam_max: float, rng=None) -> dict:
    """Number of eigenvalues of the symmetric sparse D strictly below sigma, exactly.

    The count is the number of negative pivots of D - sigma I (Sylvester's law of inertia).
    It is accepted only if no row pivoting occurred, a check solve has a backward error below
    BERR_TOL, and no eigenvalue lies within NEAR_TOL * lambda_max of sigma (inverse iteration);
    otherwise sigma is moved up by SHIFTS[k] * lambda_max, in turn, and the shift used is
    returned; if none works, SliceError is raised. Returns dict(count, sigma (the one used),
    shift, distance (to the nearest eigenvalue, an upper bound), backward_error).
    """
    import scipy.sparse as sp

    rng = np.random.default_rng(1) if rng is None else rng
    n = D.shape[0]
    eye = sp.identity(n, format="csc")
    D = D.tocsc()
    reasons = []
    for shift in (0.0,) + SHIFTS:
        s = sigma + shift * lam_max
        count, dist, berr, why = _factor_count((D - s * eye).tocsc(), rng)
        if count is not None and dist > NEAR_TOL * lam_max and berr < BERR_TOL:
            return dict(count=count, sigma=s, shift=s - sigma, distance=dist, backward_error=berr)
        reasons.append(why or f"nearest eigenvalue within {dist:.3g}, backward error {berr:.3g}")
    raise SliceError(f"no reliable inertia count at sigma = {sigma:.6g} "
                     f"(tried shifts {SHIFTS} x lambda_max): " + "; ".join(reasons))


def slice_counts(D, sigmas, zero_tol: float = 1e-9) -> dict:
    """Counts of the spectrum of D on a grid of shifts, with zero and negative modes.

    sigmas: (G,) shifts (omega^2 values), any order. Returns count_below (G,) = number of
    eigenvalues in (tol, sigma) (zero and negative modes excluded, as in the DOS), n_zero
    (|lambda| <= tol), n_negative (lambda < -tol), tol = zero_tol * lambda_max, lambda_max,
    and the shifts that had to be moved (shifted (G,), largest relative shift).
    """
    n = D.shape[0]
    sigmas = np.asarray(sigmas, float)
    if n == 0:
        z = np.zeros(sigmas.size, np.int64)
        return dict(count_below=z, n_zero=0, n_negative=0, tol=0.0, lambda_max=0.0, shifted=z,
                    n_shifted=0, max_shift=0.0)
    lam_max = largest_eigenvalue(D)
    tol = zero_tol * max(abs(lam_max), np.finfo(float).tiny)
    rng = np.random.default_rng(1)
    lo = count_below(D, -tol, lam_max, rng)
    hi = count_below(D, tol, lam_max, rng)
    res = [count_below(D, s, lam_max, rng) if s > tol else dict(count=hi["count"], shift=0.0)
           for s in sigmas]
    counts = np.array([r["count"] for r in res], np.int64) - hi["count"]
    order = np.argsort(sigmas, kind="stable")
    if np.any(np.diff(counts[order]) < 0):
        raise SliceError("inertia counts are not monotone in sigma: a factorisation lied")
    shifts = np.array([r["shift"] for r in res])
    return dict(count_below=np.maximum(counts, 0), n_zero=hi["count"] - lo["count"],
                n_negative=lo["count"], tol=float(tol), lambda_max=lam_max,
                shifted=(shifts != 0).astype(np.int8), n_shifted=int(np.sum(shifts != 0)),
                max_shift=float(np.abs(shifts).max() / lam_max) if lam_max > 0 else 0.0)


def counts_from_eigenvalues(omega2, tol: float, sigmas) -> np.ndarray:
    """count_below of a dense spectrum on the same grid: #{lambda : tol < lambda < sigma}."""
    lam = np.sort(np.asarray(omega2, float))
    lam = lam[lam > tol]
    return np.searchsorted(lam, np.asarray(sigmas, float), side="left").astype(np.int64)


AUTO_SLICE_DOF = 3000  # auto: slice above this many dof (at 2865 dof, N = 1000: slice 1.7 s,
# dense 2.0 s, a tie; at 11460 dof 10 s against 156 s; benchmarks/RESULTS.md section 12)
METHODS = ("dense", "slice", "auto")


def analyse(D, p: float, w_grid, method: str = "auto", zero_tol: float = 1e-9,
            n_lowest: int = 10, n_vectors: int = 0, driver: str | None = None,
            law: str | None = None) -> dict:
    """Everything a modes file holds, by either method, so both feed the study the same way.

    D: sparse dynamical matrix (n_dof, n_dof); p: pressure (w = omega / p^(1/6)); w_grid: the
    w values at which the integrated DOS is wanted. Returns method (the one used), count_below
    (C at each w_grid point: modes with tol < omega^2 < (w p^(1/6))^2), n_zero, n_negative, tol,
    lowest_omega2 (the n_lowest smallest non-trivial eigenvalues), omega2 (all eigenvalues,
    dense only), vector_omega2 / vectors (n_vectors lowest eigenpairs, by shift-invert) and
    the slicing diagnostics (n_shifted, max_shift, lambda_max). driver: the LAPACK driver of
    the dense method (:func:`spectrum`). law: the contact law whose frequency unit w is in
    (fricjam.law; None: Hertz, p^(1/6)).
    """
    if method not in METHODS:
        raise ValueError(f"parameter 'method' = {method!r} must be one of {METHODS}")
    n = D.shape[0]
    if method == "auto":
        method = "slice" if n > AUTO_SLICE_DOF else "dense"
    sig = omega2_at(w_grid, p, law)
    out = dict(method=method)
    if method == "dense":
        s = spectrum(D, zero_tol, driver)
        lam = s["omega2"]
        nontrivial = lam[lam > s["tol"]]
        out.update(omega2=lam, n_zero=s["n_zero"], n_negative=s["n_negative"], tol=s["tol"],
                   count_below=counts_from_eigenvalues(lam, s["tol"], sig),
                   lowest_omega2=nontrivial[:n_lowest],
                   lambda_max=float(lam[-1]) if lam.size else 0.0, n_shifted=0, max_shift=0.0)
    else:
        c = slice_counts(D, sig, zero_tol)
        out.update(count_below=c["count_below"], n_zero=c["n_zero"], n_negative=c["n_negative"],
                   tol=c["tol"], lambda_max=c["lambda_max"], n_shifted=c["n_shifted"],
                   max_shift=c["max_shift"], shifted=c["shifted"])
    n_triv = out["n_zero"] + out["n_negative"]
    k = max(n_vectors, n_lowest if method == "slice" else 0)
    if k and n - n_triv > 1:
        lam, vec = lowest_modes(D, min(k, n - n_triv - 1), out["tol"])
        if method == "slice":
            out["lowest_omega2"] = lam[:n_lowest]
        if n_vectors:
            out.update(vector_omega2=lam[:n_vectors], vectors=vec[:, :n_vectors])
    out.setdefault("lowest_omega2", np.zeros(0))
    return out


SPECTRUM_TOLERANT_ATTRS = ("lambda_max", "zero_tol_abs")
"""Attributes of a modes file that come from LAPACK's eigenvalues (compared to a tolerance)."""


def spectrum_differences(a, b, skip_attrs=()) -> list[str]:
    """What differs between two spectra of one matrix beyond LAPACK's rounding (model §6): a and b
    two :class:`fricjam.store.records.Modes`.

    The tolerance is tol = :func:`eigenvalue_tolerance` (n_dof, lambda_max) for
    dense spectra; for sliced ones (eigenvalues by Lanczos) it is at least
    :data:`LANCZOS_TOL` lambda_max.
    Eigenvalues (omega2, lowest_omega2, vector_omega2) and the attributes lambda_max and
    zero_tol_abs must agree to tol; the grid w_grid and every other attribute exactly;
    count_below at a grid point, and n_zero / n_negative, exactly unless eigenvalues of
    either spectrum lie within tol of that point (or of +-zero_tol_abs): then the counts may
    differ by at most that many. Eigenvectors are not compared (a sign, and a rotation within
    a degenerate cluster, are arbitrary). Returns the names that differ ('@name' for
    attributes), with the worst difference; [] when the spectra agree."""
    lam_max = max(float(a.attrs.get("lambda_max", 0.0)), float(b.attrs.get("lambda_max", 0.0)))
    tol = eigenvalue_tolerance(int(a.attrs.get("n_dof", 1)), lam_max)
    if "slice" in (a.attrs.get("method"), b.attrs.get("method")):
        tol = max(tol, LANCZOS_TOL * lam_max)
    out = []
    for name in ("omega2", "lowest_omega2", "vector_omega2"):
        u, v = getattr(a, name), getattr(b, name)
        if (u is None) != (v is None) or (u is not None and u.shape != v.shape):
            out.append(f"{name}: present or shaped differently")
        elif u is not None and u.size and np.max(np.abs(u - v)) > tol:
            out.append(f"{name}: max |difference| {np.max(np.abs(u - v)):.3g} > {tol:.3g}")
    if not np.array_equal(a.w_grid, b.w_grid):
        return out + ["w_grid: the grids differ"]
    spectra = [m.omega2 if m.omega2 is not None else m.lowest_omega2 for m in (a, b)]

    def near(s):  # eigenvalues within tol of s (the larger count of the two spectra)
        return max(int(np.sum(np.abs(lam - s) <= tol)) for lam in spectra)

    sig = omega2_at(a.w_grid, float(a.attrs["p_target"]), of_attrs(a.attrs))
    thr = float(a.attrs.get("zero_tol_abs", 0.0))
    slack = np.array([near(s) + near(thr) for s in sig], np.int64)
    dc = np.abs(a.count_below.astype(np.int64) - b.count_below.astype(np.int64))
    if dc.shape != slack.shape:
        out.append("count_below: shaped differently")
    elif np.any(dc > slack):
        k = int(np.argmax(dc - slack))
        out.append(f"count_below: {dc[k]} at w = {a.w_grid[k]:.6g} "
                   f"(eigenvalues within tolerance there: {slack[k]})")
    for k in ("n_zero", "n_negative"):
        d = abs(int(a.attrs.get(k, 0)) - int(b.attrs.get(k, 0)))
        if d > near(thr) + near(-thr):
            out.append(f"@{k}: {a.attrs.get(k)} against {b.attrs.get(k)}")
    for k in SPECTRUM_TOLERANT_ATTRS:
        u, v = float(a.attrs.get(k, 0.0)), float(b.attrs.get(k, 0.0))
        if abs(u - v) > tol * (1.0 if k == "lambda_max" else float(a.attrs.get("zero_tol_rel", 1))):
            out.append(f"@{k}: {u!r} against {v!r}")
    exact = set(a.attrs) | set(b.attrs)
    exact -= set(skip_attrs) | set(SPECTRUM_TOLERANT_ATTRS) | {"n_zero", "n_negative"}
    return out + [f"@{k}" for k in sorted(exact) if str(a.attrs.get(k)) != str(b.attrs.get(k))]
