"""The paper's figures ("scenes"), each drawn from exactly the data it needs (model §7).

Contract
--------
Every ``figN(...)`` draws one figure with matplotlib (Agg), saves it to each path in
``outs`` (PDF and PNG), and returns the data it plotted as a dict, so that tests check the
data behind the figure rather than pixels. Unconverged packings are never plotted; their
number is printed in the figure's note. Inputs are the study dataset (``results/dataset.nc``)
or, for fig4, one packing with its classes and its lowest eigenvectors.
"""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.patches import Circle, FancyArrowPatch  # noqa: E402

from fricjam.config import nearest_mu  # noqa: E402
from fricjam.store.contactset import separations, wrap  # noqa: E402
from fricjam.spectrum.dos import rescaled_frequencies  # noqa: E402
from fricjam.studies.preparation import smallest_n  # noqa: E402

MARKERS = "osD^v<>ph*"


def _save(fig, outs):
    for o in outs:
        fig.savefig(o, dpi=150, bbox_inches="tight")
    plt.close(fig)


def _note(ax, ds):
    n = int(ds.attrs.get("n_unconverged", 0))
    ax.text(1.0, 1.01, f"{n} unconverged packing(s) left out", transform=ax.transAxes,
            ha="right", va="bottom", fontsize=6, color="0.4")


def _p_colours(ds):
    cmap = plt.get_cmap("viridis")
    n = ds.sizes["p"]
    return [cmap(k / max(1, n - 1)) for k in range(n)]


def _z_nm_scatter(ax, ds, s=14, legend_size=6):
    """z against n_m of every converged packing of ds (mu, p, seed); marker = mu, colour = p;
    the line n_m = z - 3. Returns the (z, n_m) points."""
    cols = _p_colours(ds)
    pts = []
    for i, mu in enumerate(ds["mu"].values):
        for j, p in enumerate(ds["p"].values):
            ok = ds["converged"].values[i, j] == 1
            z, nm = ds["z"].values[i, j][ok], ds["n_m"].values[i, j][ok]
            ax.scatter(z, nm, marker=MARKERS[i % len(MARKERS)], color=cols[j], s=s,
                       label=f"$\\mu={mu:g}$" if j == 0 else None, edgecolor="k", linewidth=0.2)
            pts += list(zip(z, nm))
    ax.plot([3, 4], [0, 1], "k-", lw=1.2, label="$n_m = z - 3$")
    for j, p in enumerate(ds["p"].values):
        ax.plot([], [], "s", color=cols[j], label=f"$p={p:.3g}$")
    ax.set_xlabel("contact number $z$")
    ax.set_ylabel("fully mobilized contacts $n_m$")
    ax.legend(fontsize=legend_size, ncol=2, loc="upper left")
    _note(ax, ds)
    return np.array(pts).reshape(-1, 2)


def fig1(ds, outs):
    """z against n_m for every converged packing; marker = mu, colour = p; line n_m = z - 3."""
    fig, ax = plt.subplots(figsize=(4.2, 3.6))
    pts = _z_nm_scatter(ax, ds)
    _save(fig, outs)
    return dict(z=pts[:, 0], n_m=pts[:, 1], line=np.array([[3, 0], [4, 1]]))


def _fit_value(ds, key, fmt=".3f"):
    """'v [lo, hi]' of a fit_* variable and its 95 % interval."""
    v, lo, hi = (float(ds[f"fit_{key}{e}"]) for e in ("", "_low", "_high"))
    return f"{v:{fmt}} [{lo:{fmt}}, {hi:{fmt}}]"


def verdict_text(ds) -> str:
    """The numbers of the censored per-packing fit (fricjam.studies.linearity), as written on fig2a."""
    if not np.isfinite(float(ds["fit_slope"])):
        return (f"no fit: {int(ds['fit_n_resolved'])} resolved packing(s), 3 needed; "
                f"{int(ds['fit_n_upper_limits'])} upper limits")
    return "\n".join([
        f"censored fit, one point per packing ({int(ds['fit_n_resolved'])} resolved, "
        f"{int(ds['fit_n_upper_limits'])} upper limits):",
        f"a = {_fit_value(ds, 'slope')}, b = {_fit_value(ds, 'intercept', '.4f')}, "
        f"p(b = 0) = {float(ds['fit_intercept_zero_pvalue']):.2g}",
        f"scatter $\\sigma_{{int}}$ = {_fit_value(ds, 'intrinsic_scatter', '.4f')}, "
        f"$\\chi^2$/dof (meas. errors) = {float(ds['fit_chi2_reduced']):.1f}",
        f"quadratic c = {_fit_value(ds, 'quadratic')}",
        f"residual vs log$_{{10}}\\mu$: {_fit_value(ds, 'mu_slope', '.4f')}, "
        f"vs log$_{{10}}p$: {_fit_value(ds, 'p_slope', '.4f')}",
        f"$R^2$ = {float(ds['fit_r2']):.2f} (description only)"])


def fig2a(ds, outs):
    """w* (slip) against dz: every packing faint (resolved dots, upper limits open), the
    packings of (mu, p) points with two populations of n_m marked by population (squares),
    the pooled w* per (mu, p) with its bootstrap interval against mean dz, the censored
    per-packing fit with its 95 % band, and the verdict's numbers written on the figure."""
    t = list(ds["treatment"].values).index("slip")
    x = ds["dz_mean"].values.ravel()
    xe = ds["dz_std"].values.ravel()
    y = ds["omega_star"].values[t].ravel()
    flag = ds["omega_star_resolved"].values[t].ravel()
    lo, hi = ds["omega_star_low"].values[t].ravel(), ds["omega_star_high"].values[t].ravel()
    ok = np.isfinite(x) & (flag >= 0)
    pk_flag = ds["omega_star_packing_resolved"].values.ravel()
    pk_dz = ds["dz"].values.ravel()
    pk_w = ds["omega_star_packing"].values.ravel()
    pk_lim = ds["omega_star_packing_resolution"].values.ravel()
    fig, ax = plt.subplots(figsize=(5.2, 4.4))
    r1, r0 = pk_flag == 1, pk_flag == 0
    ax.plot(pk_dz[r1], pk_w[r1], ".", color="C0", alpha=0.25, ms=4, label="one packing (resolved)")
    ax.plot(pk_dz[r0], pk_lim[r0], "v", mfc="none", color="C0", alpha=0.25, ms=3,
            label="one packing: upper limit")
    pop = ds["n_m_population"].values.ravel() if "n_m_population" in ds else np.full(pk_dz.shape, np.nan)
    for v, colour, what in ((0, "C1", "lower"), (1, "C2", "upper")):
        m = (pop == v) & r1
        if m.any():
            ax.plot(pk_dz[m], pk_w[m], "s", mfc="none", color=colour, ms=4.5, mew=0.9,
                    label=f"bimodal $n_m$ at one ($\\mu$, p): {what} population")
    yerr = np.vstack([np.clip(y - lo, 0, None), np.clip(hi - y, 0, None)])
    yerr = np.where(np.isfinite(yerr), yerr, 0)
    sel = ok & (flag == 1)
    ax.errorbar(x[sel], y[sel], xerr=xe[sel], yerr=yerr[:, sel], fmt="o", color="k", ms=4, capsize=2,
                label="pooled over seeds per ($\\mu$, p), 95 % bootstrap")
    up = ok & (flag == 0)
    ax.plot(x[up], ds["omega_star_resolution"].values[t].ravel()[up], "v", mfc="none", color="k",
            ms=5, label="pooled: upper limit (below resolution)")
    a, b = float(ds["fit_slope"]), float(ds["fit_intercept"])
    xx = ds["fit_dz"].values
    if np.isfinite(a):
        ax.plot(xx, a * xx + b, "C3-", lw=1.2, label="censored per-packing fit $a\\,dz + b$")
        ax.fill_between(xx, ds["fit_band_low"].values, ds["fit_band_high"].values, color="C3",
                        alpha=0.2, label="95 % band (bootstrap over packings)")
    ax.text(0.02, 0.98, verdict_text(ds), transform=ax.transAxes, fontsize=5.5, va="top",
            color="C3" if not np.isfinite(a) else "0.1")
    ax.set_xlabel("$z - 3 - n_m$")
    ax.set_ylabel(r"$\tilde\omega^* = \omega^*/p^{1/6}$")
    ax.set_title(f"contact rule: $\\epsilon_f$ = {ds.attrs.get('eps_f', float('nan')):g}, "
                 f"rattlers by {ds.attrs.get('rattler_rule', '?')}", fontsize=7, loc="left")
    ax.legend(fontsize=5.5, loc="lower right")
    _note(ax, ds)
    _save(fig, outs)
    return dict(dz=x[sel], omega_star=y[sel], dz_unresolved=x[up], slope=a, intercept=b,
                packing_dz=pk_dz[r1], packing_omega_star=pk_w[r1], packing_dz_limits=pk_dz[r0])


def fig2b(outs):
    """Contact geometry (particle i fixed): normal n, tangent t, the displacement dr and
    rotation dalpha_j of j, and the tangential displacement dt of the contact point."""
    Ri, Rj = 1.0, 0.75
    ci, cj = np.array([0.0, 0.0]), np.array([Ri + Rj, 0.0])
    dr, dal = np.array([0.12, 0.55]), 0.35
    fig, ax = plt.subplots(figsize=(3.6, 3.2))
    ax.add_patch(Circle(ci, Ri, fill=False, lw=1.2))
    ax.add_patch(Circle(cj, Rj, fill=False, lw=1.2))
    ax.add_patch(Circle(cj + dr, Rj, fill=False, lw=1.0, ls="--", color="C0"))
    arrow = dict(arrowstyle="-|>", mutation_scale=9, lw=1.0)
    P = np.array([Ri, 0.0])  # contact point
    rel = P - cj
    rot = np.array([[np.cos(dal), -np.sin(dal)], [np.sin(dal), np.cos(dal)]])
    P2 = cj + dr + rot @ rel  # the material point of j that touched P, after dr and dalpha_j
    ax.add_patch(FancyArrowPatch(ci, ci + [0.8, 0], color="k", **arrow))
    ax.text(0.4, 0.07, r"$\hat n$", ha="center", va="bottom")
    ax.add_patch(FancyArrowPatch(P, P + [0, 0.5], color="k", **arrow))
    ax.text(P[0] - 0.06, P[1] + 0.45, r"$\hat t$", ha="right")
    ax.add_patch(FancyArrowPatch(cj, cj + dr, color="C0", **arrow))
    ax.text(*(cj + dr + [0.06, 0.02]), r"$\delta\vec r$", color="C0", fontsize=9)
    ax.plot([cj[0] + dr[0], P2[0]], [cj[1] + dr[1], P2[1]], color="C3", lw=0.9)
    ax.annotate("", xy=cj + dr + rot @ (0.7 * rel), xytext=cj + dr + 0.7 * rel,
                arrowprops=dict(arrowstyle="->", connectionstyle="arc3,rad=-0.4", color="C3"))
    ax.text(*(cj + dr + [-0.55, -0.38]), r"$\delta\alpha_j$", color="C3", fontsize=9)
    ax.plot(*P, "ko", ms=3)
    ax.plot(*P2, "o", color="C3", ms=3)
    xb = cj[0] + Rj + 0.45  # the dt bracket, right of both positions of j
    ax.plot([xb, xb], [P[1], P2[1]], color="C2", lw=1.4)
    ax.plot([P[0], xb + 0.05], [P[1], P[1]], ":", color="C2", lw=0.7)
    ax.plot([P2[0], xb + 0.05], [P2[1], P2[1]], ":", color="C2", lw=0.7)
    ax.text(xb + 0.08, 0.5 * P2[1], r"$\delta t$", color="C2", va="center", fontsize=9)
    ax.text(-0.25, -0.35, "$i$ (fixed)", ha="center", fontsize=8)
    ax.text(cj[0] + 0.15, cj[1] - 0.35, "$j$", ha="center", fontsize=8)
    ax.text(0.85, -1.3, r"$\delta t = \delta\vec r\cdot\hat t - (R_i\,\delta\alpha_i + R_j\,\delta\alpha_j)$",
            ha="center", fontsize=8)
    ax.set_xlim(-1.15, 3.35)
    ax.set_ylim(-1.5, 1.5)
    ax.set_aspect("equal")
    ax.axis("off")
    _save(fig, outs)
    dt_sketch = float((P2 - P) @ np.array([0.0, 1.0]))
    return dict(delta_t=dt_sketch, expected=float(dr[1] - Rj * dal))


def _dos_panel(ds, outs, treatment, sel_mu=None, sel_p=None, title=""):
    t = list(ds["treatment"].values).index(treatment)
    w = ds["w"].values
    edges = ds["w_edges"].values
    fig, ax = plt.subplots(figsize=(4.2, 3.4))
    curves = {}
    mus = ds["mu"].values if sel_mu is None else [sel_mu]
    ps = ds["p"].values if sel_p is None else [sel_p]
    cmap = plt.get_cmap("plasma")
    k = 0
    for mu in mus:
        for p in ps:
            i = int(np.argmin(np.abs(ds["mu"].values - mu)))
            j = int(np.argmin(np.abs(ds["p"].values - p)))
            d = ds["dos"].values[t, i, j]
            if not np.isfinite(d).all():
                continue
            lab = f"$\\mu={mu:g}$" if sel_mu is None else f"$p={p:.3g}$"
            n = len(mus) * len(ps)
            ax.plot(w, d, "-", color=cmap(k / max(1, n - 1) * 0.9), lw=1, label=lab)
            curves[(float(mu), float(p))] = (d, float(np.sum(d * np.diff(edges))))
            k += 1
    ax.set_xlabel(r"$\tilde\omega = \omega / p^{1/6}$")
    ax.set_ylabel(r"$D(\tilde\omega)$")
    ax.set_title(title, fontsize=8, loc="left")
    ax.legend(fontsize=6)
    _note(ax, ds)
    _save(fig, outs)
    return dict(curves=curves, w=w, treatment=treatment)


def fig_dos(modes, outs):
    """The DOS of one packing (a modes file of ``fricjam dos``, any packing: the study's or an
    imported one): the smoothed D_s(w) over w = omega / p^(1/6) with the file's bandwidth h,
    normalised to unit area over the non-zero modes, the unit-area histogram of the counts on
    bins of width 2 h beside it, and w* (D_s(w*) = 0.2 D_s(1), fricjam.spectrum.dos) marked; the zero
    modes, which the DOS leaves out, are counted in the title. Returns the curve and w*."""
    from fricjam.law import of_attrs
    from fricjam.spectrum.dos import lowest_w, packing_w_star, smoothed_dos_counts

    a = modes.attrs
    h = float(a["bandwidth"])
    wg, c = np.asarray(modes.w_grid, float), np.asarray(modes.count_below, float)
    top = float(min(wg[-1], 3.0))
    grid = np.linspace(0.0, top, 601)
    n_modes = c[-1] - c[0]
    ds = smoothed_dos_counts(wg, c, h, grid) / max(n_modes, 1.0)
    # w* as `fricjam dos` and the dataset read it: resolved only above max(h, lowest w)
    lowest = lowest_w(np.asarray(modes.lowest_omega2, float), float(a["p_target"]), of_attrs(a))
    w_star, res, _, flag = packing_w_star(wg, c, lowest, h, seed=int(a.get("seed", 0)))
    fig, ax = plt.subplots(figsize=(4.2, 3.2))
    k = max(1, int(round(2 * h / max(np.min(np.diff(wg)), 1e-12))))  # bins of about 2 h on the grid
    edges = wg[wg <= top][::k]
    n = np.diff(np.interp(edges, wg, c))
    ax.stairs(n / (max(n_modes, 1.0) * np.diff(edges)), edges, color="0.75", fill=True, label="counts")
    ax.plot(grid, ds, "k-", lw=1.2, label=f"$D_s$, $h = {h:g}$")
    if np.isfinite(w_star) and flag > 0:
        ax.axvline(w_star, color="C3", lw=1, ls="--", label=rf"$\tilde\omega^* = {w_star:.3f}$ (resolved)")
    elif np.isfinite(w_star) and flag == 0:
        ax.axvline(w_star, color="C3", lw=1, ls=":", label=rf"$\tilde\omega^* \leq {w_star:.3f}$: an upper limit "
                                                         rf"(resolution {res:.3f})")
    ax.set_xlabel(r"$\tilde\omega = \omega / p^{1/6}$")
    ax.set_ylabel(r"$D(\tilde\omega)$")
    what = ", ".join(f"{k} = {a[k]}" for k in ("treatment", "n_particles", "mu", "p_target") if k in a)
    ax.set_title(f"{what}\n{int(a.get('n_zero', 0))} zero and {int(a.get('n_negative', 0))} negative modes "
                 f"left out", fontsize=7, loc="left")
    ax.legend(fontsize=6)
    _save(fig, outs)
    return dict(w=grid, dos=ds, w_star=w_star, resolved=int(flag), resolution=res)


def fig3a(ds, outs):
    p0 = float(ds["p"].min())
    return _dos_panel(ds, outs, "slip", sel_p=p0, title=f"slip, $p={p0:.3g}$")


def fig3b(ds, outs):
    p0 = float(ds["p"].min())
    return _dos_panel(ds, outs, "elastic", sel_p=p0, title=f"elastic (all $k_t$), $p={p0:.3g}$")


def fig3c(ds, outs, mu, choice=""):
    return _dos_panel(ds, outs, "slip", sel_mu=mu, title=f"slip, {_choice(mu, choice)}")


def fig3d(ds, outs, mu, s, choice=""):
    return _dos_panel(ds, outs, "soft", sel_mu=mu,
                      title=f"soft $k_t^{{1/2}} = {s:g}\\,k_n^{{1/2}}$, {_choice(mu, choice)}")


def _choice(mu, choice):
    """The figure's mu with how it was chosen (fricjam.config.figure_choices)."""
    return choice.replace("mu =", "$\\mu$ =") if choice else f"$\\mu={mu:g}$"


BROKEN = 0.1  # a contact line is broken when |delta t| > BROKEN * rms displacement of the mode
GAP = 0.15  # the drawn amplitude makes the median break this long [mean diameters]


def _mode_displacement(modes, k: int, n: int):
    """Physical displacements (n, 3) = (u_x, u_y, theta) of stored eigenvector k."""
    vec = modes.vectors[:, k] / np.sqrt(modes.dof_mass)
    dofp = modes.dof_particle
    u = np.zeros((n, 3))
    u[dofp[0::3], 0], u[dofp[1::3], 1], u[dofp[2::3], 2] = vec[0::3], vec[1::3], vec[2::3]
    return u


def contact_slip(u, R, ci, cj, nx, ny):
    """Tangential displacement of the contact point, delta t = (u_j - u_i).t - (R_i th_i + R_j th_j)
    (paper eq. 2), per contact (C,)."""
    du_x, du_y = u[cj, 0] - u[ci, 0], u[cj, 1] - u[ci, 1]
    return du_x * -ny + du_y * nx - (R[ci] * u[ci, 2] + R[cj] * u[cj, 2])


def choose_mode(packing, classes, modes):
    """Among the stored lowest modes, the one with the largest share of sliding at fully
    mobilized contacts, S = sum_mob delta t^2 / sum_all delta t^2 (backbone contacts).
    Returns (index, S of every mode)."""
    x, y, R = packing.x, packing.y, packing.radius
    ci, cj = packing.contact_i, packing.contact_j
    back = classes.backbone
    mob = classes.fully_mobilized[back]
    dx, dy, r = separations(x, y, ci[back], cj[back], packing.box_length)
    shares = []
    for k in range(modes.vectors.shape[1]):
        dt = contact_slip(_mode_displacement(modes, k, x.size), R, ci[back], cj[back], dx / r, dy / r)
        tot = float(np.sum(dt**2))
        shares.append(float(np.sum(dt[mob] ** 2)) / tot if tot > 0 else 0.0)
    return int(np.argmax(shares)), shares


WINDOW = 12.0  # side of the region fig4 shows [mean diameters] (the whole box if smaller)


def _window_centre(x, y, L, weights, side):
    """The centre of the square window (side) holding the largest total weight (periodic)."""
    best, centre = -1.0, (0.5 * L, 0.5 * L)
    for cx in np.linspace(0, L, 13)[:-1]:
        for cy in np.linspace(0, L, 13)[:-1]:
            dx, dy = wrap(x - cx, L), wrap(y - cy, L)
            inside = (np.abs(dx) < side / 2) & (np.abs(dy) < side / 2)
            if weights[inside].sum() > best:
                best, centre = weights[inside].sum(), (cx, cy)
    return centre


def _fig4_scene(packing, classes, modes, amplitude, mode) -> dict:
    """What fig4 shows: the mode (chosen by :func:`choose_mode` unless given), its physical
    displacements u and slip dt per contact, the broken contacts, the window (centre c0,
    side) with positions X, Y relative to its centre, and the drawn amplitude."""
    x, y, R = packing.x, packing.y, packing.radius
    L = packing.box_length
    ci, cj = packing.contact_i, packing.contact_j
    best, shares = choose_mode(packing, classes, modes)
    mode = best if mode is None else mode
    u = _mode_displacement(modes, mode, x.size)
    dx, dy, r = separations(x, y, ci, cj, L)
    nx, ny = dx / r, dy / r
    dt = contact_slip(u, R, ci, cj, nx, ny)
    rms = float(np.sqrt(np.mean(np.sum(u[:, :2] ** 2, axis=1))))
    broken = classes.backbone & (np.abs(dt) > BROKEN * rms)
    side = min(WINDOW, L)
    slide = np.bincount(ci[broken], np.abs(dt[broken]), x.size)
    c0 = _window_centre(x, y, L, slide, side)
    X, Y = wrap(x - c0[0], L), wrap(y - c0[1], L)  # positions relative to the window centre (minimum image)
    near = (np.abs(X) < side / 2 + 1) & (np.abs(Y) < side / 2 + 1)
    show = classes.backbone & near[ci]
    if amplitude is None:
        sel = broken & show
        gap = np.median(np.abs(dt[sel])) if sel.any() else rms
        amplitude = min(GAP / max(gap, 1e-300), 0.5 / max(np.abs(u[near, :2]).max(), 1e-300))
    return dict(mode=mode, shares=shares, u=u, dx=dx, dy=dy, nx=nx, ny=ny, broken=broken,
                side=side, c0=c0, X=X, Y=Y, near=near, show=show, amplitude=amplitude)


def _fig4_draw(axes, sc, packing, mob):
    """Panels (a) and (b) of fig4 from its scene sc (:func:`_fig4_scene`)."""
    ci, cj, R = packing.contact_i, packing.contact_j, packing.radius
    X, Y, ua = sc["X"], sc["Y"], sc["u"] * sc["amplitude"]
    segs_a, col_a, segs_b, col_b = [], [], [], []
    for k in np.flatnonzero(sc["show"]):
        i, j = ci[k], cj[k]
        pi = np.array([X[i], Y[i]])
        pj = pi + [sc["dx"][k], sc["dy"][k]]
        pc = pi + R[i] * np.array([sc["nx"][k], sc["ny"][k]])
        segs_a.append([pi, pj])
        col_a.append("r" if mob[k] else "k")
        for a, ca in ((i, pi), (j, pj)):
            th = ua[a, 2]
            rot = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]]) @ (pc - ca)
            segs_b.append([ca + ua[a, :2], ca + ua[a, :2] + rot])
            col_b.append("C0" if sc["broken"][k] else "k")
    axes[0].add_collection(LineCollection(segs_a, colors=col_a, linewidths=1.0))
    axes[1].add_collection(LineCollection(segs_b, colors=col_b, linewidths=1.0))
    side = sc["side"]
    for ax, shift in ((axes[0], np.zeros((X.size, 2))), (axes[1], ua[:, :2])):
        for k in np.flatnonzero(sc["near"]):
            ax.add_patch(Circle((X[k] + shift[k, 0], Y[k] + shift[k, 1]), R[k], fill=False,
                                lw=0.5, color="0.55"))
        ax.set_xlim(-side / 2, side / 2)
        ax.set_ylim(-side / 2, side / 2)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])


def fig4(packing, classes, modes, outs, amplitude=None, mode=None, choice=""):
    """(a) contact network, mobilized contacts red; (b) discs displaced along a low mode, lines
    from centres to the former contact points carried along by the rotations; a line broken
    (delta t != 0: the contact slides) is drawn in its own colour. The mode is the one of the
    stored lowest modes with the largest share of sliding at mobilized contacts
    (:func:`choose_mode`), unless given. Both panels show the same window of WINDOW diameters
    (the one with the most sliding), at an amplitude that makes the median break GAP long;
    the rule, the mode's w and the amplitude are written on the figure."""
    mob, back = classes.fully_mobilized, classes.backbone
    sc = _fig4_scene(packing, classes, modes, amplitude, mode)
    mode, shares, broken, side, amplitude = (sc[k] for k in ("mode", "shares", "broken", "side", "amplitude"))
    fig, axes = plt.subplots(1, 2, figsize=(8, 4.4))
    fig.subplots_adjust(top=0.86, bottom=0.1, wspace=0.06)
    _fig4_draw(axes, sc, packing, mob)
    a, L = packing.attrs, packing.box_length
    n_b, n_bm = int(broken.sum()), int((broken & mob).sum())
    w = float(rescaled_frequencies([max(float(modes.vector_omega2[mode]), 0)], -np.inf, a["p_target"])[0])
    fig.suptitle(f"{_choice(a['mu'], choice)}, $p={a['p_target']:.3g}$, N = {packing.n}: "
                 f"a {side:g} x {side:g} window of the {L:.1f} x {L:.1f} box", fontsize=8)
    axes[0].set_title("(a) contacts; fully mobilized in red", fontsize=8)
    axes[1].set_title(f"(b) mode {mode + 1} of the {len(shares)} lowest, $\\tilde\\omega={w:.3f}$; "
                      "broken lines in blue", fontsize=8)
    fig.text(0.5, 0.02, f"Mode rule: largest share of sliding at mobilized contacts, "
             f"S = sum_mob dt^2 / sum dt^2 = {shares[mode]:.3f}. Broken: |dt| > {BROKEN:g} x rms "
             f"displacement; {n_bm} of the {n_b} broken lines of the box are at mobilized contacts.\n"
             f"Amplitude {amplitude:.3g}: the median break in the window is {GAP:g} diameter "
             "(displacements at most 0.5).", ha="center", fontsize=6, color="0.25")
    _save(fig, outs)
    return dict(n_contacts=int(back.sum()), n_mobilized=int((mob & back).sum()), w=w,
                amplitude=amplitude, mode=mode, shares=shares, n_broken=n_b,
                n_broken_mobilized=n_bm, window=(sc["c0"], side))


def fig5(datasets, outs, beyond=()):
    """The finite-size study: (a) slip w* against N per (mu, p) with bootstrap intervals, upper
    limits open and the resolution limit dashed; (b) w* against mean dz over all N, resolved
    filled, one linear fit over the resolved points with its 95 % band. datasets: one study
    dataset per N (attribute config with N). beyond: one-point datasets outside the grid, drawn
    as stars in both panels and tested against the fit's band at their dz, not fitted."""
    from fricjam.studies.finite_size import fit_and_beyond, n_of, point_rows

    rows = point_rows(datasets)
    xx = np.linspace(0, 1.05 * max([r["dz"] for r in rows] + [0.1]), 41)
    fb = fit_and_beyond(datasets, beyond, band_dz=xx)
    pts, f, extra = fb["points"], fb["fit"], fb["beyond"]
    h = {n_of(ds): float(ds.attrs["omega_star_bandwidth"]) for ds in datasets}
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(9, 3.8), gridspec_kw=dict(wspace=0.28))
    keys = sorted({(r["mu"], r["p"]) for r in rows})
    for k, (mu, p) in enumerate(keys):
        rr = sorted([r for r in rows if (r["mu"], r["p"]) == (mu, p)], key=lambda r: r["N"])
        col, mk = f"C{k % 10}", MARKERS[k % len(MARKERS)]
        n = np.array([r["N"] for r in rr])
        ax.plot(n, [r["res"] for r in rr], "--", color=col, lw=0.6)
        for r in rr:
            if r["flag"] == 1:
                ax.errorbar(r["N"], r["w"], yerr=[[max(r["w"] - r["lo"], 0)], [max(r["hi"] - r["w"], 0)]],
                            fmt=mk, color=col, ms=4, capsize=2)
            else:
                ax.plot(r["N"], r["res"], "v", mfc="none", color=col, ms=4)
        ax.plot([], [], mk + "-", color=col, label=f"$\\mu={mu:g}$, $p={p:.3g}$")
    for r in extra:
        k = keys.index((r["mu"], r["p"])) if (r["mu"], r["p"]) in keys else len(keys)
        _beyond_marker(ax, r["N"], r, f"C{k % 10}")
    ax.set_xscale("log")
    ns = sorted({r["N"] for r in rows + extra})
    ax.set_xticks(ns, [str(v) for v in ns])
    ax.xaxis.set_minor_locator(plt.NullLocator())
    ax.set_xlabel("$N$")
    ax.set_ylabel(r"$\tilde\omega^*$ (slip)")
    hs = ", ".join(f"{h[n]:.3g}" for n in sorted(h))
    ax.set_title("(a) $\\tilde\\omega^*$ against N; dashed: resolution max(h, lowest mode); open: upper "
                 f"limits\nbandwidth h = {hs} at N = {', '.join(map(str, sorted(h)))}", fontsize=6, loc="left")
    ax.legend(fontsize=5, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.16))
    res = [r for r in rows if r["flag"] == 1]
    unres = [r for r in rows if r["flag"] == 0]
    for r in res:
        bx.errorbar(r["dz"], r["w"], xerr=r["dz_se"], yerr=[[max(r["w"] - r["lo"], 0)], [max(r["hi"] - r["w"], 0)]],
                    fmt=MARKERS[ns.index(r["N"]) % len(MARKERS)], color=f"C{ns.index(r['N'])}", ms=4, capsize=2)
    for r in unres:
        bx.plot(r["dz"], r["res"], MARKERS[ns.index(r["N"]) % len(MARKERS)], mfc="none",
                color=f"C{ns.index(r['N'])}", ms=4)
    for k, n in enumerate(ns):
        bx.plot([], [], MARKERS[k % len(MARKERS)], color=f"C{k}", label=f"N = {n}")
    _draw_beyond(bx, extra, ns)
    r1, r0 = pts["resolved"] == 1, pts["resolved"] == 0
    bx.plot(pts["dz"][r1], pts["w"][r1], ".", color="0.5", alpha=0.2, ms=3, zorder=0)
    bx.plot(pts["dz"][r0], pts["limit"][r0], "v", mfc="none", color="0.5", alpha=0.2, ms=2.5, zorder=0)
    if np.isfinite(f["slope"]):
        bx.plot(xx, f["slope"] * xx + f["intercept"], "k-", lw=1,
                label=f"censored per-packing fit: a = {f['slope']:.3f} [{f['slope_low']:.3f}, "
                      f"{f['slope_high']:.3f}], b = {f['intercept']:.4f} [{f['intercept_low']:.4f}, "
                      f"{f['intercept_high']:.4f}]\n{f['n_resolved']} resolved + {f['n_upper_limits']} "
                      f"upper limits (faint: packings); quadratic c = {f['quadratic']:.3f} "
                      f"[{f['quadratic_low']:.3f}, {f['quadratic_high']:.3f}]; p(b = 0) = "
                      f"{f['intercept_zero_pvalue']:.2g}")
        bx.fill_between(xx, f["band_low"], f["band_high"], color="0.85")
    bx.set_xlabel("$z - 3 - n_m$")
    bx.set_ylabel(r"$\tilde\omega^*$")
    grid_ns = ", ".join(str(v) for v in sorted({n_of(ds) for ds in datasets}))
    bx.set_title(f"(b) fitted: N = {grid_ns}; resolved filled, upper limits open"
                 + ("; stars beyond the grid" if extra else ""), fontsize=7, loc="left")
    bx.legend(fontsize=5, loc="upper center", bbox_to_anchor=(0.5, -0.16))
    _save(fig, outs)
    return dict(rows=rows, fit=f, beyond=extra)


def fig1_sizes(datasets, outs, extra=None, n_boot: int = 400):
    """fig1 as the box grows (the finite-size study): (a) z against n_m of every converged
    packing at N = 1000, (b) the same at the largest N, (c) the per-(mu, p) means at every N
    joined in order of N, with (z_inf, n_m_inf) where both finite-size laws give a limit
    (fricjam.studies.finite_size.size_laws); the line z = 3 + n_m on each panel. datasets: one study
    dataset per N; extra: points packed without spectra (classes_samples), in (c) and the laws."""
    from fricjam.studies.finite_size import n_of, samples_at, size_laws

    dss = {n_of(ds): ds for ds in datasets}
    ns = sorted(dss)
    shown = [n for n in (1000, ns[-1]) if n in dss] or ns[:1]
    fig, axes = plt.subplots(1, len(shown) + 1, figsize=(4.0 * (len(shown) + 1), 3.6), sharey=True,
                             gridspec_kw=dict(wspace=0.08))
    for ax, n in zip(axes, shown):
        _z_nm_scatter(ax, dss[n], s=10, legend_size=5)
        ax.set_title(f"N = {n}", fontsize=8, loc="left")
    cx = axes[-1]
    laws = {(r["mu"], r["p"], r["q"]): r["law"] for r in size_laws(dss, extra, n_boot, quantities=("z", "n_m"))}
    cells = sorted({(float(m), float(p)) for ds in datasets for m in ds["mu"].values for p in ds["p"].values})
    limits = []
    for k, (mu, p) in enumerate(cells):
        z, nm = samples_at(dss, mu, p, "z", extra), samples_at(dss, mu, p, "n_m", extra)
        keep = [n for n in z if z[n].size and nm[n].size]
        x, y = [float(z[n].mean()) for n in keep], [float(nm[n].mean()) for n in keep]
        col = f"C{k % 10}"
        cx.plot(x, y, "-", color=col, lw=0.8, marker=".", ms=3, label=f"$\\mu={mu:g}$, $p={p:.3g}$")
        if keep:
            cx.plot(x[-1], y[-1], MARKERS[k % len(MARKERS)], color=col, ms=5)
        lz, ln = laws.get((mu, p, "z")), laws.get((mu, p, "n_m"))
        if lz and ln and all(r["winner"] == "power" and np.isfinite(r["q_inf_low"]) for r in (lz, ln)):
            cx.plot(lz["q_inf"], ln["q_inf"], "*", color=col, ms=9, mec="k", mew=0.4)
            limits.append((mu, p, lz["q_inf"], ln["q_inf"]))
    cx.plot([3, 4], [0, 1], "k-", lw=1.2)
    cx.set_xlabel("contact number $z$")
    top = max([ns[-1]] + [k[0] for k in (extra or {})])
    cx.set_title(f"means per (mu, p), N = {ns[0]} ... {top} (last N marked); stars: N -> infinity "
                 f"where both laws give a limit ({len(limits)})", fontsize=6, loc="left")
    cx.legend(fontsize=4.5, ncol=2, loc="upper left")
    _save(fig, outs)
    return dict(shown=shown, limits=limits)


def _beyond_marker(ax, x, r, col, xerr=None):
    """A point beyond the grid at abscissa x: a star with its interval, or an open star at its
    resolution limit when unresolved."""
    if r["flag"] == 1:
        ax.errorbar(x, r["w"], yerr=[[max(r["w"] - r["lo"], 0)], [max(r["hi"] - r["w"], 0)]],
                    xerr=xerr, fmt="*", color=col, ms=8, capsize=2, mec="k", mew=0.5, zorder=5)
    else:
        ax.plot(x, r["res"], "*", mfc="none", color=col, ms=8, zorder=5)


def _draw_beyond(bx, tested, ns):
    """Each point beyond the grid on panel (b), with its reading against the fit's band
    (:func:`fricjam.studies.finite_size.fit_and_beyond`) in the legend."""
    from fricjam.studies.finite_size import w_text

    for r in tested:
        col = f"C{ns.index(r['N'])}"
        _beyond_marker(bx, r["dz"], r, col, xerr=r["dz_se"])
        bx.plot([], [], "*", color=col, mec="k", mew=0.5, ms=6,
                label=f"beyond the grid, not fitted: N = {r['N']}, $\\mu$ = {r['mu']:g}, p = {r['p']:.3g}"
                      f" (h = {r['h']:.3g}): dz = {r['dz']:.3f}, w* = {w_text(r)}\nfit there {r['line']:.4f}, "
                      f"band [{r['band_low']:.4f}, {r['band_high']:.4f}]: {r['where']}; N = {r['N']}'s own fit "
                      f"there {r['own_line']:.4f} [{r['own_band_low']:.4f}, {r['own_band_high']:.4f}]: "
                      f"{r['own_where']}")


def fig_approach(ds, outs):
    """Mean dz with its standard error against p for each mu, the fit dz = A p^alpha (solid)
    and, where it exists, dz = dz0 + A' p^alpha' (dashed) with dz0's interval."""
    fig, ax = plt.subplots(figsize=(4.6, 3.8))
    p = ds["p"].values
    pp = np.geomspace(p.min(), p.max(), 40)
    for i, mu in enumerate(ds["mu"].values):
        m, e = ds["dz_mean"].values[i], ds["dz_se"].values[i]
        col = f"C{i}"
        a, lo, hi, amp = (float(ds[k].values[i]) for k in ("alpha", "alpha_low", "alpha_high", "amplitude"))
        d0, d0l, d0h = (float(ds[k].values[i]) for k in ("dz0", "dz0_low", "dz0_high"))
        lab = f"$\\mu={mu:g}$: $\\alpha$ = {a:.2f} [{lo:.2f}, {hi:.2f}]"
        if np.isfinite(d0):
            lab += f"; $dz_0$ = {d0:.3f} [{d0l:.3f}, {d0h:.3f}]"
        ax.errorbar(p, m, yerr=e, fmt=MARKERS[i % len(MARKERS)], color=col, ms=4, capsize=2, label=lab)
        if np.isfinite(a):
            ax.plot(pp, amp * pp**a, "-", color=col, lw=0.8)
        if np.isfinite(d0):
            a2, al2 = float(ds["offset_amplitude"].values[i]), float(ds["offset_alpha"].values[i])
            ax.plot(pp, d0 + a2 * pp**al2, "--", color=col, lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("$p$")
    ax.set_ylabel("$z - 3 - n_m$ (mean over seeds)")
    ax.set_title(f"N = {ds.attrs.get('n_discs')}, {ds.sizes['seed']} seeds; solid: $A p^\\alpha$, "
                 "dashed: $dz_0 + A' p^{\\alpha'}$", fontsize=7, loc="left")
    ax.legend(fontsize=5.5, loc="lower right",
              title=f"{int(ds.attrs.get('n_unconverged', 0))} unconverged packing(s) left out",
              title_fontsize=5.5)
    _save(fig, outs)
    return dict(alpha=ds["alpha"].values, dz0=ds["dz0"].values)


# --- the preparation study (fricjam.studies.preparation; the table results/preparation/preparation.nc)
def _protocol_color(k: int, n: int):
    """The k-th of n protocols' colour: matplotlib's C0-C9 up to ten, tab20 up to twenty, so no
    two lines of one figure share a colour and a marker."""
    return f"C{k}" if n <= 10 else plt.get_cmap("tab20")(k % 20)


def _prep_series(ds, name, q, n, i_mu):
    s = ds.sel(protocol=name, N=n)
    return s[f"{q}_mean"].values[i_mu], s[f"{q}_se"].values[i_mu]


def fig_prep_nm(ds, outs):
    """n_m (mean and standard error over seeds) against p, one panel per mu, one line per
    protocol, at the study's N."""
    n, mus, names = smallest_n(ds), ds["mu"].values, [str(v) for v in ds["protocol"].values]
    fig, axes = plt.subplots(1, len(mus), figsize=(2.3 * len(mus), 2.8), sharey=False, squeeze=False)
    out = {}
    for i, (ax, mu) in enumerate(zip(axes[0], mus)):
        for k, name in enumerate(names):
            m, e = _prep_series(ds, name, "n_m", n, i)
            ax.errorbar(ds["p"].values, m, yerr=e, fmt=MARKERS[k % len(MARKERS)] + "-", ms=3, lw=0.7,
                        capsize=1.5, color=_protocol_color(k, len(names)), label=name if i == 0 else None)
            out[(name, float(mu))] = m
        ax.set_xscale("log")
        ax.set_title(f"$\\mu = {mu:g}$", fontsize=8)
        ax.set_xlabel("$p$")
    axes[0][0].set_ylabel("$n_m$ (mean $\\pm$ SE)")
    fig.subplots_adjust(wspace=0.4)
    fig.legend(fontsize=6, loc="upper center", ncol=min(len(names), 3), bbox_to_anchor=(0.5, -0.08))
    fig.suptitle(f"N = {n}; {int(ds.attrs.get('n_unconverged', 0))} unconverged packing(s) left out",
                 fontsize=7, y=1.02)
    _save(fig, outs)
    return out


def fig_prep_dz(ds, outs, n_low=3):
    """dz (mean and SE) at each of the grid's n_low smallest pressures (one panel each)
    against the protocol, one series per mu; a protocol not run at a pressure has no point
    there. The dashed line is dz = 0.05."""
    n, mus, names = smallest_n(ds), ds["mu"].values, [str(v) for v in ds["protocol"].values]
    ps = ds["p"].values[:n_low]
    fig, axes = plt.subplots(1, len(ps), figsize=(len(ps) * max(2.6, 0.45 * len(names) + 1.0), 3.4),
                             sharey=True, squeeze=False)
    x = np.arange(len(names))
    out = {}
    for ax, p in zip(axes[0], ps):
        s = ds.sel(N=n, p=p)
        for i, mu in enumerate(mus):
            m, e = s["dz_mean"].values[:, i], s["dz_se"].values[:, i]
            ax.errorbar(x + 0.08 * (i - len(mus) / 2), m, yerr=e, fmt=MARKERS[i % len(MARKERS)], ms=3.5,
                        capsize=1.5, color=f"C{i}", label=f"$\\mu = {mu:g}$" if p == ps[0] else None)
            out[(float(p), float(mu))] = m
        ax.axhline(0.05, color="k", ls="--", lw=0.8)
        ax.set_xticks(x, names, rotation=40, ha="right", fontsize=6)
        ax.set_title(f"$p = {float(p):.3g}$", fontsize=8)
    axes[0][0].set_ylabel("$z - 3 - n_m$ (mean $\\pm$ SE)")
    fig.legend(fontsize=6, loc="upper center", ncol=len(mus), bbox_to_anchor=(0.5, 1.08))
    fig.suptitle(f"N = {n}: distance to the line at the smallest pressures, per protocol",
                 fontsize=7, y=1.14)
    _save(fig, outs)
    return out


def fig_prep_hist(ds, outs, p=2.4e-4, mu=0.001):
    """Histograms of n_m over the seeds at (mu, p) nearest (0.001, 2.4e-4), the paper's
    bimodal example, one panel per protocol, with the two-mode test (dBIC, p-value)."""
    n, names = smallest_n(ds), [str(v) for v in ds["protocol"].values]
    p, mu = nearest_mu(ds["p"].values, p), nearest_mu(ds["mu"].values, mu)  # nearest in log10
    cols = min(4, len(names))
    rows = -(-len(names) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(2.2 * cols, 1.9 * rows), squeeze=False, sharex=True)
    s = ds.sel(N=n, p=p, mu=mu)
    x_all = s["n_m"].values[np.isfinite(s["n_m"].values)]
    edges = np.linspace(x_all.min(), x_all.max(), 13) if x_all.size else np.linspace(0, 1, 13)
    out = {}
    for ax, name in zip(axes.flat, names):
        x = s["n_m"].sel(protocol=name).values
        x = x[np.isfinite(x)]
        ax.hist(x, bins=edges, color="0.5", edgecolor="k", lw=0.4)
        d, pv = float(s["n_m_bimodal_dbic"].sel(protocol=name)), float(s["n_m_bimodal_pvalue"].sel(protocol=name))
        ax.set_title(f"{name}\n$\\Delta$BIC = {d:.1f}, p = {pv:.2f} (n = {x.size})", fontsize=6)
        out[name] = x
    for ax in axes.flat[len(names):]:
        ax.axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("$n_m$")
    fig.suptitle(f"N = {n}, $\\mu = {mu:g}$, $p = {p:.3g}$: n_m over seeds per protocol", fontsize=7)
    fig.tight_layout()
    _save(fig, outs)
    return out


def fig_prep_fig1(ds, outs):
    """fig1 (z against n_m of every converged packing, line n_m = z - 3) under the protocol
    closest to the paper's observation 1 (fricjam.studies.preparation.closest_protocol)."""
    import xarray as xr

    from fricjam.studies.preparation import closest_protocol

    name, score = closest_protocol(ds)
    s = ds.sel(protocol=name, N=smallest_n(ds))
    sub = xr.Dataset(dict(z=s["z"], n_m=s["n_m"], converged=s["converged"].fillna(0)),
                     attrs=dict(n_unconverged=int(np.sum(s["converged"].values == 0))))
    fig, ax = plt.subplots(figsize=(4.2, 3.6))
    pts = _z_nm_scatter(ax, sub, s=12, legend_size=5.5)
    ax.set_title(f"protocol {name} (mean dz at the smallest p, 0.01 <= mu <= 0.3: {score[name]:.3f})",
                 fontsize=6.5, loc="left")
    _save(fig, outs)
    return dict(protocol=name, score=score, z=pts[:, 0], n_m=pts[:, 1])


def fig_prep_nm_mu(ds, outs):
    """n_m (mean and SE) at the smallest p against mu in the protocol closest to the line
    (bold) and in every other protocol (faint): the paper's 'smooth decreasing function'."""
    from fricjam.studies.preparation import closest_protocol

    name, _ = closest_protocol(ds)
    n = smallest_n(ds)
    s = ds.sel(N=n).isel(p=0)
    fig, ax = plt.subplots(figsize=(4.2, 3.4))
    mus = s["mu"].values
    out = {}
    for k, other in enumerate(str(v) for v in ds["protocol"].values):
        m, e = s["n_m_mean"].sel(protocol=other).values, s["n_m_se"].sel(protocol=other).values
        bold = other == name
        ax.errorbar(mus, m, yerr=e, fmt=MARKERS[k % len(MARKERS)] + "-", ms=4 if bold else 2.5,
                    lw=1.4 if bold else 0.5, alpha=1.0 if bold else 0.45, capsize=2,
                    color=_protocol_color(k, ds.sizes["protocol"]),
                    label=other + (" (closest to the line)" if bold else ""))
        out[other] = m
    ax.set_xscale("log")
    ax.set_xlabel("$\\mu$")
    ax.set_ylabel(f"$n_m$ at $p = {float(s['p']):.3g}$")
    ax.set_title(f"N = {n}", fontsize=7, loc="left")
    ax.legend(fontsize=5.5, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    _save(fig, outs)
    return out


def fig_intensive(ds, outs):
    """The intensive study: n_m (top row) and z (bottom row) against N, one column per
    (mu, p), one line per protocol (mean and standard error over seeds); flat lines are an
    intensive protocol."""
    pts = [(float(mu), float(p)) for mu in ds["mu"].values for p in ds["p"].values]
    names = [str(v) for v in ds["protocol"].values]
    ns = ds["N"].values
    fig, axes = plt.subplots(2, len(pts), figsize=(2.4 * len(pts), 4.6), squeeze=False)
    out = {}
    for c, (mu, p) in enumerate(pts):
        for r, q in enumerate(("n_m", "z")):
            ax = axes[r][c]
            for k, name in enumerate(names):
                s = ds.sel(protocol=name, mu=mu, p=p)
                m, e = s[f"{q}_mean"].values, s[f"{q}_se"].values
                ax.errorbar(ns * (1 + 0.03 * (k - len(names) / 2)), m, yerr=e, fmt=MARKERS[k % len(MARKERS)] + "-",
                            ms=3, lw=0.7, capsize=1.5, color=_protocol_color(k, len(names)),
                            label=name if (r, c) == (0, 0) else None)
                out[(name, q, mu, p)] = m
            ax.set_xscale("log")
            ax.set_xticks(ns, [str(int(n)) for n in ns])
            ax.xaxis.set_minor_formatter(plt.NullFormatter())
            ax.set_xlabel("$N$")
            if r == 0:
                ax.set_title(f"$\\mu = {mu:g}$, $p = {p:.3g}$", fontsize=8)
            if c == 0:
                ax.set_ylabel({"n_m": "$n_m$", "z": "$z$"}[q] + " (mean $\\pm$ SE)")
    fig.subplots_adjust(wspace=0.45, hspace=0.35)
    fig.legend(fontsize=6, loc="upper center", ncol=min(len(names), 4), bbox_to_anchor=(0.5, 1.06))
    fig.suptitle(f"{int(ds.attrs.get('n_unconverged', 0))} unconverged packing(s) left out", fontsize=7, y=-0.02)
    _save(fig, outs)
    return out


def fig_laws(cmp, outs):
    """The laws page's figure (fricjam.studies.laws.LawComparison): (a) z against n_m of every (mu, p)
    point of every study with the line z = 3 + n_m; (b), (c) w* against dz with each study's
    fitted line a dz + b, one panel per law (their w are in different units: omega / p^(1/6)
    for Hertz, omega for linear springs). Upper limits (w* not resolved) are open markers."""
    from fricjam.law import get as get_law

    laws = list(dict.fromkeys(st.law for st in cmp.studies))
    fig, axes = plt.subplots(1, 1 + len(laws), figsize=(4.2 * (1 + len(laws)), 3.8))
    marks = "osD^v"
    nmax = max(q["n_m"] for st in cmp.studies for q in st.points if np.isfinite(q["n_m"]))
    x = np.linspace(0, max(nmax, 0.1) * 1.05, 2)
    axes[0].plot(x, 3 + x, "k-", lw=1, label="z = 3 + n_m")
    for k, st in enumerate(cmp.studies):
        q = [p for p in st.points if np.isfinite(p["z"])]
        c = f"C{k}"
        axes[0].plot([p["n_m"] for p in q], [p["z"] for p in q], marks[k % 5], color=c, ms=4,
                     label=st.label)
        ax = axes[1 + laws.index(st.law)]
        res = [p for p in q if p["resolved"]]
        up = [p for p in q if not p["resolved"] and np.isfinite(p["limit"])]
        ax.errorbar([p["dz"] for p in res], [p["w"] for p in res],
                    yerr=[[p["w"] - p["w_lo"] for p in res], [p["w_hi"] - p["w"] for p in res]],
                    fmt=marks[k % 5], color=c, ms=4, lw=0.8, label=st.label)
        ax.plot([p["dz"] for p in up], [p["limit"] for p in up], marks[k % 5], mfc="none", color=c, ms=4)
        a, b = st.fit["slope"][0], st.fit["intercept"][0]
        dzs = np.array([0.0, max(p["dz"] for p in q) * 1.05])
        ax.plot(dzs, a * dzs + b, "-", color=c, lw=1)
    axes[0].set(xlabel="$n_m$", ylabel="$z$", title="(a) the z-n_m diagram")
    axes[0].legend(fontsize=6)
    for i, law in enumerate(laws):
        m = get_law(law)
        axes[1 + i].set(xlabel=r"$\Delta z = z - 3 - n_m$", ylabel=f"$w^*$ ({m.FREQUENCY_LABEL})",
                        title=f"({chr(ord('b') + i)}) {law}: w* against dz")
        axes[1 + i].legend(fontsize=6)
    fig.tight_layout()
    for o in outs:
        fig.savefig(o, dpi=150)
    plt.close(fig)


# --- the gentleness ladder (fricjam.studies.gentle; results/gentle/gentle_fits.nc)
def fig_gentle(ds, outs):
    """One panel per mu of the ladder (the controls mu = 0 and mu = 1000 among them): the mean
    approach quantity q (dz; z - 4 at mu = 0) against p per rung with its standard error, the fit
    q = q0 + A p^alpha over the fit region (solid) and q0's interval at the left edge."""
    mus = ds["mu"].values
    n_i = 0  # the smallest N of the ladder: the one every rung ran
    fig, axes = plt.subplots(1, len(mus), figsize=(2.3 * len(mus), 2.8), sharey=False, squeeze=False)
    p = ds["p"].values
    for k, (ax, mu) in enumerate(zip(axes[0], mus)):
        for r, rung in enumerate(ds["protocol"].values):
            c = f"C{r % 10}"
            m, e = ds["q_mean"].values[r, n_i, k], ds["q_se"].values[r, n_i, k]
            if not np.isfinite(m).any():
                continue
            ax.errorbar(p * (1 + 0.04 * r), m, yerr=e, fmt=MARKERS[r % len(MARKERS)], color=c, ms=3, capsize=1.5,
                        lw=0.7, label=str(rung).replace("=", " = ") if k == 0 else None)
            q0, a, al, pm = (float(ds[x].values[r, n_i, k]) for x in ("limit", "limit_amp", "limit_alpha", "p_fit_max"))
            if np.isfinite(q0):
                pp = np.geomspace(p.min(), pm, 30)
                ax.plot(pp, q0 + a * pp**al, "-", color=c, lw=0.7)
                lo, hi = float(ds["limit_low"].values[r, n_i, k]), float(ds["limit_high"].values[r, n_i, k])
                ax.plot([p.min() * 0.5] * 2, [max(lo, 1e-4), max(hi, 1e-4)], "-", color=c, lw=2, alpha=0.6)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("$p$")
        ax.set_title(f"$\\mu = {mu:g}$" + (" (control: $z \\to 4$)" if mu == 0 else
                                           " (control: $dz \\to 0$)" if mu >= 1000 else ""), fontsize=7)
    axes[0, 0].set_ylabel("$z - 4$ ($\\mu = 0$); $z - 3 - n_m$ (mean)")
    fig.legend(fontsize=5.5, loc="lower center", ncol=min(len(ds["protocol"]), 6))
    fig.suptitle(f"N = {int(ds['N'].values[n_i])}; bars at the left: $q_0$'s 95 % interval (0 drawn at 1e-4)",
                 fontsize=7)
    fig.tight_layout(rect=(0, 0.12, 1, 0.95))
    _save(fig, outs)
    return dict(limit=ds["limit"].values)


def fig_threshold(ds, outs):
    """(a) dz at the smallest p against the threshold eps_m, per mu (the base rung); (b) the
    distribution of log10(1 - m) of the backbone contacts there (per non-rattler), so one sees
    how many contacts sit just inside the cap."""
    r, n_i = 0, 0  # the base rung, the smallest N
    fig, (a, b) = plt.subplots(1, 2, figsize=(7.6, 3.2))
    eps = ds["eps_m"].values
    x = ds["log_gap"].values
    for k, mu in enumerate(ds["mu"].values):
        if mu == 0:
            continue  # every contact at the cap by definition: no threshold to read
        m, e = ds["dz_eps"].values[r, n_i, k], ds["dz_eps_se"].values[r, n_i, k]
        a.errorbar(eps, m, yerr=e, fmt=MARKERS[k % len(MARKERS)] + "-", color=f"C{k}", ms=3, lw=0.8, capsize=2,
                   label=f"$\\mu = {mu:g}$")
        h = ds["log_gap_hist"].values[r, n_i, k]
        b.step(x, np.where(h > 0, h, np.nan), where="mid", color=f"C{k}", lw=0.9, label=f"$\\mu = {mu:g}$")
    a.axvline(1e-6, color="0.5", lw=0.6, ls=":")
    a.set_xscale("log")
    a.set_xlabel("threshold $\\epsilon_m$ (fully mobilized: $m \\geq 1 - \\epsilon_m$)")
    a.set_ylabel(f"dz at p = {float(ds.attrs['p_min']):.3g} (mean)")
    a.legend(fontsize=6)
    b.set_yscale("log")
    b.set_xlabel("$\\log_{10}(1 - m)$ (lowest bin: $m \\geq 1$, at the cap)")
    b.set_ylabel("backbone contacts per non-rattler, per bin")
    b.axvline(-6, color="0.5", lw=0.6, ls=":")
    fig.suptitle(f"rung {ds['protocol'].values[r]}, N = {int(ds['N'].values[n_i])}; dotted: the study's "
                 "$\\epsilon_m = 10^{-6}$", fontsize=7)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    _save(fig, outs)
    return dict(dz_eps=ds["dz_eps"].values[r, n_i])
