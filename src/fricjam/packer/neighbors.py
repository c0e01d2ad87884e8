"""Neighbour finding: a cell list, a Verlet pair list, and history transfer across rebuilds.

Contract
--------
:func:`build_pairs` returns every pair (i < j) with |r_ij| < R_i + R_j + skin, sorted by
(i, j). It uses a periodic cell list when the box holds at least 3 cells per side and an
all-pairs minimum-image search otherwise (tiny test systems). :func:`build_pairs_threaded` is
build_pairs with its rows built on numba's threads: the same arrays for any number of
threads. :func:`transfer_history` maps the tangential history of the old list onto the new
one by (i, j) lookup, so that a rebuild never changes a force. :func:`verlet_exceeded` is
the Verlet criterion including the affine change of all distances when the box is rescaled
(the integrator measures the largest non-affine displacement in its particle pass).

Units: lengths in mean diameters. All functions are ``numba.njit``.
"""
from __future__ import annotations

import numba

import fricjam.kernel_cache  # noqa: F401  (before any kernel: numba's cache folder)
import numpy as np

from fricjam.packer.contacts import minimum_image


@numba.njit(cache=True, error_model="numpy")
def _cell_index(x, y, L, nc):
    ic = np.empty(x.shape[0], np.int64)
    for k in range(x.shape[0]):
        cx = int(np.floor(x[k] / L * nc)) % nc
        cy = int(np.floor(y[k] / L * nc)) % nc
        ic[k] = cx * nc + cy
    return ic


@numba.njit(cache=True, error_model="numpy")
def _append(buf_i, buf_j, n, i, j):
    if n == buf_i.shape[0]:
        new_i = np.empty(2 * n, np.int64)
        new_j = np.empty(2 * n, np.int64)
        new_i[:n] = buf_i
        new_j[:n] = buf_j
        buf_i, buf_j = new_i, new_j
    buf_i[n] = i
    buf_j[n] = j
    return buf_i, buf_j, n + 1


@numba.njit(cache=True, error_model="numpy")
def _all_pairs(x, y, R, L, skin):
    """build_pairs by an all-pairs minimum-image search (boxes of fewer than 3 cells a side)."""
    N = x.shape[0]
    buf_i = np.empty(8 * N + 16, np.int64)
    buf_j = np.empty(8 * N + 16, np.int64)
    n = 0
    for i in range(N):
        for j in range(i + 1, N):
            dx = minimum_image(x[j] - x[i], L)
            dy = minimum_image(y[j] - y[i], L)
            cut = R[i] + R[j] + skin
            if dx * dx + dy * dy < cut * cut:
                buf_i, buf_j, n = _append(buf_i, buf_j, n, i, j)
    return buf_i[:n].copy(), buf_j[:n].copy()


@numba.njit(cache=True, error_model="numpy")
def _cells(ic, ncell):
    """Counting sort of the discs by cell: (start (ncell+1,), order (N,)); within a cell
    the discs are in ascending label order."""
    N = ic.shape[0]
    start = np.zeros(ncell + 1, np.int64)
    for k in range(N):
        start[ic[k] + 1] += 1
    for c in range(ncell):
        start[c + 1] += start[c]
    order = np.empty(N, np.int64)
    fill = start[:-1].copy()
    for k in range(N):
        order[fill[ic[k]]] = k
        fill[ic[k]] += 1
    return start, order


@numba.njit(cache=True, error_model="numpy", inline="always")
def _sort_short(row, m):
    """Insertion sort of row[:m] in place (a disc's row holds a few tens of entries)."""
    for a in range(1, m):
        v = row[a]
        b = a - 1
        while b >= 0 and row[b] > v:
            row[b + 1] = row[b]
            b -= 1
        row[b + 1] = v


@numba.njit(cache=True, error_model="numpy")
def _cell_list(x, y, R, L, skin):
    """The cell list of :func:`build_pairs`: (nc, ic, start, order, xs, ys, Rs), nc < 3 when
    the box is too small for it; xs, ys, Rs the coordinates and radii in cell order."""
    r_max = 2.0 * R.max() + skin
    nc = int(L / r_max)
    if nc < 3:
        e, z = np.empty(0, np.int64), np.empty(0)
        return nc, e, e, e, z, z, z
    ic = _cell_index(x, y, L, nc)
    start, order = _cells(ic, nc * nc)
    return nc, ic, start, order, x[order], y[order], R[order]


@numba.njit(cache=True, error_model="numpy", inline="always")
def _row(i, x, y, R, L, skin, nc, ic, start, order, xs, ys, Rs, row):
    """Disc i's row of :func:`build_pairs`: the j > i within R_i + R_j + skin, from its 9
    cells (the cell list of :func:`_cell_list`), sorted, in row[:m]; returns m. row holds
    9 times the largest cell's discs (:func:`_row_buffer`), so it never fills up."""
    cx, cy = ic[i] // nc, ic[i] % nc
    xi, yi, Ri = x[i], y[i], R[i]
    m = 0
    for ox in range(-1, 2):
        for oy in range(-1, 2):
            c = np.uint64(((cx + ox) % nc) * nc + (cy + oy) % nc)
            # unsigned indices: no negative-index fix-up on the accesses (1.1x here)
            for s in range(np.uint64(start[c]), np.uint64(start[c + np.uint64(1)])):
                dx = minimum_image(xs[s] - xi, L)
                dy = minimum_image(ys[s] - yi, L)
                cut = Ri + Rs[s] + skin
                if dx * dx + dy * dy < cut * cut and order[s] > i:
                    row[m] = order[s]
                    m += 1
    _sort_short(row, m)
    return m


@numba.njit(cache=True, error_model="numpy", inline="always")
def _row_buffer(start):
    """A row for :func:`_row`: 9 times the most discs in one cell (start: the cell starts)."""
    most = 0
    for c in range(start.shape[0] - 1):
        most = max(most, start[c + 1] - start[c])
    return np.empty(9 * most, np.int64)


@numba.njit(cache=True, error_model="numpy")
def build_pairs(x, y, R, L, skin):
    """Pairs (i < j) within R_i + R_j + skin, sorted by (i, j). x, y, R: (N,). Returns (pi, pj).

    A periodic cell list (cells of side >= 2 R_max + skin), the candidates' coordinates
    copied in cell order so that a cell is read contiguously; each disc's row is collected
    from its 9 cells and sorted in place (:func:`_row`). The test is the very expression of
    every earlier version (dx^2 + dy^2 < (R_i + R_j + skin)^2 on the minimum image), so the
    same pairs.
    """
    N = x.shape[0]
    cl = _cell_list(x, y, R, L, skin)
    if cl[0] < 3:
        return _all_pairs(x, y, R, L, skin)
    nc, ic, start, order, xs, ys, Rs = cl
    cap = 8 * N + 16
    out_i = np.empty(cap, np.int64)
    out_j = np.empty(cap, np.int64)
    n = 0
    row = _row_buffer(start)
    for i in range(N):
        m = _row(i, x, y, R, L, skin, nc, ic, start, order, xs, ys, Rs, row)
        if n + m > cap:
            cap = 2 * (n + m)
            out_i, out_j = _grown(out_i, n, cap), _grown(out_j, n, cap)
        for k in range(m):
            out_i[n] = i
            out_j[n] = row[k]
            n += 1
    return out_i[:n].copy(), out_j[:n].copy()


@numba.njit(cache=True, error_model="numpy", parallel=True)
def _row_blocks(x, y, R, L, skin, cl, T):
    """The rows of :func:`build_pairs` in T blocks of consecutive discs, one per thread, each
    into its own region of (buf_i, buf_j) of 8 entries per disc + 16 (the serial pass's first
    capacity). Returns (buf_i, buf_j, lo (T,), n (T,)): block b's pairs are
    buf[lo[b]:lo[b] + n[b]]; n[b] = -1 if its region was too small."""
    N = x.shape[0]
    edge = np.empty(T + 1, np.int64)
    for b in range(T + 1):
        edge[b] = b * N // T
    lo = 8 * edge[:-1] + 16 * np.arange(T)
    buf_i = np.empty(8 * N + 16 * T, np.int64)
    buf_j = np.empty(8 * N + 16 * T, np.int64)
    count = np.empty(T, np.int64)
    nc, ic, start, order, xs, ys, Rs = cl
    for b in numba.prange(T):
        hi = lo[b] + 8 * (edge[b + 1] - edge[b]) + 16
        n = lo[b]
        row = _row_buffer(start)
        for i in range(edge[b], edge[b + 1]):
            m = _row(i, x, y, R, L, skin, nc, ic, start, order, xs, ys, Rs, row)
            if n + m > hi:
                n = -1
                break
            for k in range(m):
                buf_i[n] = i
                buf_j[n] = row[k]
                n += 1
        count[b] = n - lo[b] if n >= 0 else -1
    return buf_i, buf_j, lo, count


@numba.njit(cache=True, error_model="numpy", parallel=True)
def _joined(buf_i, buf_j, lo, count):
    """The blocks of :func:`_row_blocks` one after the other: (pi, pj)."""
    T = lo.shape[0]
    at = np.zeros(T + 1, np.int64)
    for b in range(T):
        at[b + 1] = at[b] + count[b]
    pi = np.empty(at[T], np.int64)
    pj = np.empty(at[T], np.int64)
    for b in numba.prange(T):
        a0, b0 = np.uint64(at[b]), np.uint64(lo[b])  # unsigned: see _row
        for k in range(np.uint64(count[b])):
            pi[a0 + k] = buf_i[b0 + k]
            pj[a0 + k] = buf_j[b0 + k]
    return pi, pj


@numba.njit(cache=True, error_model="numpy")
def build_pairs_threaded(x, y, R, L, skin, T):
    """:func:`build_pairs` with its rows built on numba's threads, T blocks of consecutive
    discs: the same arrays (each row is the serial pass's, the blocks joined in label
    order). A block that outgrows its region (more than 8 pairs per disc) sends the build
    to the serial pass."""
    cl = _cell_list(x, y, R, L, skin)
    if cl[0] < 3:
        return _all_pairs(x, y, R, L, skin)
    buf_i, buf_j, lo, count = _row_blocks(x, y, R, L, skin, cl, T)
    if count.min() < 0:
        return build_pairs(x, y, R, L, skin)
    return _joined(buf_i, buf_j, lo, count)


@numba.njit(cache=True, error_model="numpy")
def _grown(a, n, cap):
    """A copy of a[:n] in a new array of cap entries."""
    b = np.empty(cap, a.dtype)
    b[:n] = a[:n]
    return b


@numba.njit(cache=True, error_model="numpy")
def transfer_history(old_i, old_j, old_ft, new_i, new_j, N):
    """Tangential history on the new pair list: f_t of (i, j) if it was in the old list, else 0.

    Both lists sorted by (i, j). Returns new_ft (P_new,).
    """
    row = np.zeros(N + 1, np.int64)
    for c in range(old_i.shape[0]):
        row[old_i[c] + 1] += 1
    for k in range(N):
        row[k + 1] += row[k]
    new_ft = np.zeros(new_i.shape[0])
    for c in range(new_i.shape[0]):
        i, j = new_i[c], new_j[c]
        lo, hi = row[i], row[i + 1]
        while lo < hi:  # binary search for j in the sorted row of i
            mid = (lo + hi) // 2
            if old_j[mid] < j:
                lo = mid + 1
            else:
                hi = mid
        if lo < row[i + 1] and old_j[lo] == j:
            new_ft[c] = old_ft[lo]
    return new_ft


@numba.njit(cache=True, error_model="numpy", inline="always")
def verlet_exceeded(dmax2, L, L0, R_max, skin):
    """True when a largest squared non-affine displacement dmax2 plus the affine contraction
    of a pair at the largest cutoff could bring an unlisted pair into contact."""
    shrink = max(0.0, 1.0 - L / L0) * (2.0 * R_max + skin)
    return 2.0 * np.sqrt(dmax2) + shrink > skin


@numba.njit(cache=True, error_model="numpy")
def strips(x, L, T):
    """The threaded kernel's layout: one strip of the box per thread, disc k in strip
    floor(T x_k / L). Returns (own_start (T+1,), own (N,), slot (N,), strip (N,)): the discs
    of strip t are own[own_start[t]:own_start[t+1]] in ascending label order, and disc k
    is stored at slot[k] (own[slot[k]] == k) in the kernel's slot-ordered copies of the
    particle arrays, so that each thread's discs lie in one contiguous block."""
    N = x.shape[0]
    strip = np.empty(N, np.int64)
    for k in range(N):
        strip[k] = min(T - 1, int(x[k] / L * T))
    own_start, own = _cells(strip, T)
    slot = np.empty(N, np.int64)
    slot[own] = np.arange(N)
    return own_start, own, slot, strip


@numba.njit(cache=True, error_model="numpy", parallel=True)
def domains(lay, pi, pj, ft, reff):
    """Each strip's copies of the pairs for the threaded force pass: (sub_start (T+1,), dsi,
    dsj, down_i, down_j, dreff, dft, dcode, ecode (P,), vre).

    lay: :func:`strips`. Entries sub_start[t]:sub_start[t+1] are strip t's copies of the
    pairs that touch one of its discs, in pair order: the slots of i and j, whether strip t
    owns i and j (bool), effective radius, history, and code = c (the pair's index in the
    list); ecode[c] is the entry of pair c in the strip that owns i, where the pass writes
    its f_n r (vre, one per entry, so each thread writes its own block). Any assignment
    gives the same forces; strips keep the pairs in two copies few. Built on numba's
    threads, each taking a range of pairs: counted per (range, strip), then each range
    fills its place in every strip, so the entries are in pair order whatever the threads.
    """
    own_start, slot, strip = lay[0], lay[2], lay[3]
    T = own_start.shape[0] - 1
    P = pi.shape[0]
    U = T  # pair ranges (any number gives the same arrays)
    cnt = np.zeros((U, T), np.int64)
    for u in numba.prange(U):  # unsigned indices: no negative-index fix-up on the accesses
        for c in range(np.uint64(u * P // U), np.uint64((u + 1) * P // U)):
            a, b = strip[np.uint64(pi[c])], strip[np.uint64(pj[c])]
            cnt[u, a] += 1
            if b != a:
                cnt[u, b] += 1
    sub_start = np.zeros(T + 1, np.int64)
    fill0 = np.empty((U, T), np.int64)
    for t in range(T):
        at = sub_start[t]
        for u in range(U):
            fill0[u, t] = at
            at += cnt[u, t]
        sub_start[t + 1] = at
    m = sub_start[T]
    dsi, dsj, dcode = np.empty(m, np.int64), np.empty(m, np.int64), np.empty(m, np.int64)
    down_i, down_j = np.empty(m, np.bool_), np.empty(m, np.bool_)
    dreff, dft = np.empty(m), np.empty(m)
    ecode = np.empty(P, np.int64)
    for u in numba.prange(U):
        fill = fill0[u].copy()
        for c in range(np.uint64(u * P // U), np.uint64((u + 1) * P // U)):
            i, j = np.uint64(pi[c]), np.uint64(pj[c])
            a, b = strip[i], strip[j]
            for n_copy in range(1 if a == b else 2):  # a pair inside one strip: one copy
                t = a if n_copy == 0 else b
                e = np.uint64(fill[t])
                dsi[e], dsj[e], dreff[e], dft[e], dcode[e] = slot[i], slot[j], reff[c], ft[c], c
                down_i[e] = t == a
                down_j[e] = t == b
                if t == a:
                    ecode[c] = e
                fill[t] += 1
    return sub_start, dsi, dsj, down_i, down_j, dreff, dft, dcode, ecode, np.empty(m)


@numba.njit(cache=True, error_model="numpy")
def domain_history(doms, ft):
    """The history of the domains' pair copies back into ft (P,), from the owner of i."""
    dft, ecode = doms[6], doms[8]
    for c in range(ft.shape[0]):
        ft[c] = dft[ecode[c]]
    return ft
