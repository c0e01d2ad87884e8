"""LAMMPS as the peer: the same packing, one step of LAMMPS's granular pair styles, and the
forces, torques and virial pressure it gives, to compare with fricjam's kernel.

Contract
--------
* An optional extra (``pip install -e ".[lammps]"``, the ``lammps[mpi]`` wheel); nothing else in
  fricjam imports this module. :func:`open_lammps` loads the wheel's MPI library (it sits in
  ``sys.prefix/lib``, off the loader's path) and starts LAMMPS without log or screen output.
* :func:`write_data` writes a packing (2D, periodic square box) as a LAMMPS data file
  (``atom_style sphere``: diameter, areal density 1 so that m = pi R^2, position, velocity,
  angular velocity about z).
* :func:`lammps_step` reads it into LAMMPS (``dimension 2``, ``fix nve/sphere disc`` so that
  I = m R^2 / 2, ``fix enforce2d``), runs one step of ``dt`` with the given pair style from zero
  tangential history, and returns the state at which LAMMPS evaluated the forces (positions
  after the drift, half-step velocities recovered from the final ones), the forces, torques
  and the virial pressure p = sum f_n r / (2 L^2) (LAMMPS's pair virial, trace / 2 over the
  box area; LAMMPS sums f_ij . r_ij over pairs, which for central forces is f_n r).
* :func:`pair_styles` gives the LAMMPS styles that are a fricjam contact law (model §2), from
  the law's module (``lammps_lines``, :mod:`fricjam.law`): for Hertz–Mindlin
  ``gran/hertz/history`` and ``granular`` (hertz/material, mindlin/force); for linear springs
  ``gran/hooke/history``.

Units: fricjam's (mean diameter 1, k_n0 = 1, areal density 1); LAMMPS ``units lj``.
"""
from __future__ import annotations

import ctypes
import os
import sys

import numpy as np

from fricjam.law import get
from fricjam.packer.contacts import Law, pair_forces
from fricjam.packer.neighbors import build_pairs
from fricjam.packer.pack import jammed_preparation
from fricjam.params import ContactParams, KAPPA_DEFAULT


def open_lammps():
    """A LAMMPS instance (the lammps[mpi] wheel), silent. ImportError if not installed."""
    lib = os.path.join(sys.prefix, "lib", "libmpi.so.12")
    if os.path.exists(lib):
        ctypes.CDLL(lib, mode=ctypes.RTLD_GLOBAL)
    import lammps

    return lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])


def pair_styles(mu: float, poisson: float = 0.5, law: str | None = None) -> dict:
    """The pair_style and pair_coeff lines of the LAMMPS styles of a law (None: Hertz–Mindlin)."""
    return get(law).lammps_lines(mu, poisson, ContactParams(mu=mu, poisson=poisson).kappa)


def write_data(path: str, x, y, R, L: float, vx, vy, w) -> None:
    """A LAMMPS data file (atom_style sphere, 2D) of a packing with velocities."""
    n = len(x)
    x, y, R, vx, vy, w = (np.asarray(a, float).tolist() for a in (x, y, R, vx, vy, w))
    L = float(L)
    with open(path, "w") as f:
        f.write(f"fricjam packing\n\n{n} atoms\n1 atom types\n\n")
        f.write(f"0.0 {L!r} xlo xhi\n0.0 {L!r} ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n")
        for k in range(n):  # id type diameter density x y z
            f.write(f"{k + 1} 1 {2 * R[k]!r} 1.0 {x[k]!r} {y[k]!r} 0.0\n")
        f.write("\nVelocities\n\n")
        for k in range(n):  # id vx vy vz wx wy wz
            f.write(f"{k + 1} {vx[k]!r} {vy[k]!r} 0.0 0.0 0.0 {w[k]!r}\n")


def lammps_step(data_path: str, style_lines, dt: float, skin: float = 0.3) -> dict:
    """One step of LAMMPS from a data file; the state and forces of its force evaluation.

    Returns x, y (positions of the force evaluation), vx, vy, w (half-step velocities, from
    the final ones minus dt/2 F/m), fx, fy, tau (forces and torque about z, per atom in file
    order), p_virial (pair virial pressure over the box area) and L.
    """
    lmp = open_lammps()
    try:
        for line in ["units lj", "dimension 2", "boundary p p p", "atom_style sphere",
                     "atom_modify map array", "comm_modify vel yes", "newton off",
                     f"read_data {data_path}", f"neighbor {skin!r} bin",
                     "neigh_modify delay 0 every 1 check yes", *style_lines,
                     "fix 1 all nve/sphere disc", "fix 2 all enforce2d", f"timestep {dt!r}",
                     "compute pv all pressure NULL virial", "thermo_style custom step c_pv[1] c_pv[2]",
                     "run 1"]:
            lmp.command(line)
        n = lmp.get_natoms()
        local = lmp.extract_global("nlocal")

        def atoms(name):  # the local atoms only (ghosts follow them), in file order
            return np.array(lmp.numpy.extract_atom(name))[:local]

        order = np.argsort(atoms("id"))
        pos, v, om, f, t, rad, mass = (atoms(k)[order] for k in ("x", "v", "omega", "f", "torque",
                                                                  "radius", "rmass"))
        L = lmp.extract_box()[1][0] - lmp.extract_box()[0][0]
        from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR

        pv = np.array(lmp.numpy.extract_compute("pv", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR))
        pxx, pyy = float(pv[0]), float(pv[1])
    finally:
        lmp.close()
    inertia = 0.5 * mass * rad**2
    h = 0.5 * dt
    return dict(n=n, x=pos[:, 0] % L, y=pos[:, 1] % L, R=rad, L=L,
                vx=v[:, 0] - h * f[:, 0] / mass, vy=v[:, 1] - h * f[:, 1] / mass,
                w=om[:, 2] - h * t[:, 2] / inertia, fx=f[:, 0], fy=f[:, 1], tau=t[:, 2],
                p_virial=0.5 * (pxx + pyy))


def fricjam_forces(state: dict, mu: float, dt: float, kappa: float | None = None, skin: float = 0.3,
                   law: str | None = None):
    """fricjam's kernel at a LAMMPS force evaluation's state, from zero tangential history,
    under a law (None: Hertz–Mindlin; kappa None: the default's): (fx, fy, tau, p_virial,
    contacts)."""
    kappa = KAPPA_DEFAULT if kappa is None else kappa
    x, y, R, L = state["x"], state["y"], state["R"], float(state["L"])
    pi, pj = build_pairs(x, y, R, L, skin)
    n = len(x)
    fx, fy, tau = np.zeros(n), np.zeros(n), np.zeros(n)
    ft = np.zeros(pi.size)
    vir, nc = pair_forces((x, y, state["vx"], state["vy"], state["w"], R), L, 0.0, (pi, pj), ft,
                          Law(1.0, kappa, mu, 0.0, 0.0, get(law).CODE), dt, (fx, fy, tau),
                          np.zeros(pi.size))
    return dict(fx=fx, fy=fy, tau=tau, p_virial=vir / (2 * L * L), contacts=nc, ft=ft,
                pairs=(pi, pj))


# ---------------------------------------------------------------------------------------
# cost per particle-step, side by side
# ---------------------------------------------------------------------------------------


def tile_preparation(st, k: int):
    """The state repeated k x k times (a periodic packing of k^2 N discs, velocities zero)."""
    import copy
    import dataclasses

    s = copy.deepcopy(st)
    L = st.L
    off = [(a, b) for a in range(k) for b in range(k)]
    s.x = np.concatenate([st.x + a * L for a, b in off])
    s.y = np.concatenate([st.y + b * L for a, b in off])
    for v in ("R", "inv_m", "inv_I", "m", "I"):
        setattr(s, v, np.tile(getattr(st, v), k * k))
    z = np.zeros(s.x.size)
    s.th, s.vx, s.vy, s.w, s.fx, s.fy, s.tau = (z.copy() for _ in range(7))
    s.setup = dataclasses.replace(st.setup, n=s.x.size)
    s.box = np.array([k * L, 0.0, k * L])
    s.pi, s.pj = build_pairs(s.x, s.y, s.R, k * L, st.setup.protocol.skin)
    s.ft = np.zeros(s.pi.size)
    s.ref = (s.x.copy(), s.y.copy())
    return s


class _Lammps:
    """A LAMMPS instance holding a packing, advanced by `run` (setup excluded)."""

    def __init__(self, st, style_lines, dt, path):
        z = np.zeros(st.x.size)
        write_data(path, st.x, st.y, st.R, st.L, z, z, z)
        self.lmp = open_lammps()
        for line in ["units lj", "dimension 2", "boundary p p p", "atom_style sphere",
                     "atom_modify map array", "comm_modify vel yes", f"read_data {path}",
                     "neighbor 0.3 bin", "neigh_modify delay 0 every 1 check yes", *style_lines,
                     "fix 1 all nve/sphere disc", "fix 2 all enforce2d", f"timestep {dt!r}",
                     "thermo 0", "run 100"]:
            self.lmp.command(line)

    def run(self, steps):
        import time

        t = time.perf_counter()
        self.lmp.command(f"run {steps} pre no post no")
        return time.perf_counter() - t


def benchmark(n_list=(1000, 4000, 16000), repeats: int = 5, steps: int = 2000, tmp: str = "."):
    """Microseconds per particle-step of fricjam's run_chunk and of both LAMMPS styles, on a
    jammed N = 1000 packing at p = 1e-4 (mu = 0.3) and its k x k tilings, one core each, runs
    alternated; median of `repeats`. Returns {N: {us_per_particle_step: {code: median},
    runs: {code: [...]}, steps, pairs}}."""
    import copy
    import statistics
    import time

    base = jammed_preparation()
    out = {}
    for n in n_list:
        k = int(round(np.sqrt(n / base.x.size)))
        st = base if k == 1 else tile_preparation(base, k)
        nsteps = max(200, steps * 1000 // st.x.size)
        codes = {"fricjam": None}
        for style, lines in pair_styles(0.3).items():
            codes[f"LAMMPS {style}"] = _Lammps(st, lines, st.setup.dt, os.path.join(tmp, f"n{st.x.size}.data"))
        times = {c: [] for c in codes}
        s = copy.deepcopy(st)
        s.advance(10)
        try:
            for _ in range(repeats):
                for c, obj in codes.items():
                    if obj is None:
                        t = time.perf_counter()
                        s.advance(nsteps)
                        dt = time.perf_counter() - t
                    else:
                        dt = obj.run(nsteps)
                    times[c].append(dt / (nsteps * st.x.size) * 1e6)
        finally:
            for obj in codes.values():
                if obj is not None:
                    obj.lmp.close()
        out[str(st.x.size)] = dict(us_per_particle_step={c: statistics.median(v) for c, v in times.items()},
                                   runs=times, steps=nsteps, pairs=int(st.pi.size))
    return out
