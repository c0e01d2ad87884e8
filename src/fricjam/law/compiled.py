"""The laws' scalar kernels compiled (numba), and the dispatch by a law's CODE.

Contract: :func:`normal` (f_n, k_n) and :func:`tangential` (k_t) of the law whose ``CODE`` is
``code`` (``Law.code`` of :mod:`fricjam.packer.contacts`), each inlined into the pair loop; every
branch is the very operations of the law module's kernel, so the Hertz branch gives the bits
of the kernel it replaced. A law module is compiled here by one line per kernel and one
branch per dispatch. Units: those of the law modules.
"""
from __future__ import annotations

import numba

import fricjam.kernel_cache  # noqa: F401  (before any kernel: numba's cache folder)
from fricjam.law import hertz_mindlin, linear_spring

_jit = numba.njit(cache=True, error_model="numpy", inline="always")
_hertz_normal = _jit(hertz_mindlin.normal)
_hertz_tangential = _jit(hertz_mindlin.tangential)
_linear_normal = _jit(linear_spring.normal)
_linear_tangential = _jit(linear_spring.tangential)


@_jit
def normal(code, delta, R_eff, kn0):
    """(f_n, k_n) of law ``code`` at overlap delta > 0 (model §2, eq. 1)."""
    if code == linear_spring.CODE:
        return _linear_normal(delta, R_eff, kn0)
    return _hertz_normal(delta, R_eff, kn0)


@_jit
def tangential(code, k_n, kappa):
    """k_t of law ``code`` from its normal stiffness k_n (model §2, eq. 2)."""
    if code == linear_spring.CODE:
        return _linear_tangential(k_n, kappa)
    return _hertz_tangential(k_n, kappa)
