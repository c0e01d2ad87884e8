"""Model and protocol parameters: frozen, validated dataclasses, the one place defaults live.

Contract
--------
* :class:`ContactParams` holds the constants of the Hertz–Mindlin–Coulomb law (model §2).
* :class:`ProtocolParams` holds the preparation protocol (model §3): drag, dashpots, barostat,
  time-step factor, tolerances, limits.
* ``PROTOCOL_DEFAULTS`` is the single source of default values; the command line and
  ``config.yaml`` use the same numbers (a test checks ``config.yaml`` against it), and so are
  ``CLASSIFY_DEFAULTS`` (with the scanned thresholds ``EPS_M_LIST``, ``EPS_F_LIST`` and
  ``RATTLER_RULES``) and ``DOS_DEFAULTS`` for the classification and the spectrum, so a
  packing classified by hand agrees with the study's dataset.
  ``PROTOCOL_PRESETS`` names earlier defaults (overrides of PROTOCOL_DEFAULTS), so that a
  comparison with them can be rerun.

Units: mean diameter 1, k_n0 = 1, areal density 1. Rates are given in units of the contact
time tau_c = sqrt(m_min / k_n(delta_p)) at the target pressure. The damping constants
(gamma_g, gamma_n, gamma_t) are in the units of the contact at the pressure
``damping_p_ref``: set (the default, 2.4e-4), one physical damping serves every p (the
paper's "fixed viscous damping", model §3), and relative to the elastic forces at p it scales
as tau_c(p) / tau_c(p_ref) = (p_ref / p)^(1/6); unset (None, ``target`` on the command line),
it is the target pressure, so one set of numbers means the same reduced protocol at every
pressure (the ``scaled_damping`` preset, the default before).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

from fricjam.law import DEFAULT_LAW, LAWS, get as get_law

R_MIN, R_MAX = 0.4, 0.6  # radii drawn uniformly from [R_MIN, R_MAX] (model §1)


@dataclass(frozen=True)
class ContactParams:
    """Constants of the contact law (model §2).

    mu : Coulomb friction coefficient (>= 0).
    kn0 : the law's prefactor (Hertz: f_n = kn0 sqrt(R_eff) delta^(3/2); linear springs:
        f_n = kn0 delta), 1 in our units.
    poisson : Poisson ratio nu; sets the stiffness ratio kappa = k_t / k_n = 2(1-nu)/(2-nu).
    law : the contact law, a name of :data:`fricjam.law.LAWS` (config ``contact.law``).
    """

    mu: float
    kn0: float = 1.0
    poisson: float = 0.5
    law: str = DEFAULT_LAW

    def __post_init__(self):
        _check(self.law in LAWS, "contact.law", self.law, f"must be one of {sorted(LAWS)}")
        _check(self.mu >= 0 and math.isfinite(self.mu), "mu", self.mu, "must be finite and >= 0")
        _check(self.kn0 > 0, "kn0", self.kn0, "must be > 0")
        _check(0 <= self.poisson < 0.5 + 1e-12, "poisson", self.poisson, "must be in [0, 0.5]")

    @property
    def kappa(self) -> float:
        """Mindlin stiffness ratio k_t / k_n = 2 (1 - nu) / (2 - nu)."""
        return 2.0 * (1.0 - self.poisson) / (2.0 - self.poisson)

    @property
    def model(self):
        """The law's module (fricjam.law): its kernels, scales and frequency unit."""
        return get_law(self.law)


INTEGRATORS = ("damped", "fire")

PROTOCOL_DEFAULTS = dict(
    integrator="damped",  # "damped": MD with drag gamma_g; "fire": FIRE relaxation (no drag)
    gamma_g=0.05,  # viscous drag on translations and rotations [1/tau_c at damping_p_ref]
    gamma_n=0.0,  # normal contact dashpot [sqrt(m_min k_n(delta)) at damping_p_ref]
    gamma_t=0.0,  # tangential contact dashpot [sqrt(m_min k_n(delta)) at damping_p_ref]
    barostat_rate=1e-3,  # largest box strain rate |dlnL/dt| [1/tau_c] (fluid compression)
    barostat_time=10.0,  # relaxation time tau_p of the pressure near the target [tau_c]
    c_dt=0.5,  # time step dt = c_dt * tau_c (z, n_m, dz unchanged from 0.25: benchmarks/RESULTS.md)
    phi_init=0.5,  # initial packing fraction
    tol_p=1e-3,  # |p_measured - p| / p
    tol_f=1e-6,  # max |F_i|, max |tau_i|/R_i, in units of <f_n>
    tol_k=1e-10,  # kinetic energy per non-rattler in units of <f_n><delta>
    max_steps=20_000_000,
    skin=0.3,  # neighbour-list skin [mean diameters]
    check_every=500,  # steps between convergence checks
    # The pressure whose contact sets the damping's units (None: the target p). The default,
    # preset fixed_damping: one physical drag for every p (the paper's "fixed viscous
    # damping"), 0.05 / tau_c(2.4e-4), chosen from a scan at mu = 0.001, p = 2.4e-4: the most
    # even split of the bimodal n_m there at N = 1000 (9 of 16 seeds at n_m = 0;
    # benchmarks/RESULTS.md §26).
    damping_p_ref=2.4e-4,
    # The box size at which tau_p = barostat_time (None: at every size). When set, the
    # pressure's relaxation time grows with the box side L ~ N^(1/2), tau_p = barostat_time
    # (N / barostat_time_ref_n)^(1/2), as the time sound takes to cross the box (issue #29's
    # test of the barostat as a cause of an N-dependent n_m; model §3).
    barostat_time_ref_n=None,
    # How the contact dashpots (gamma_n, gamma_t > 0) are integrated: "pairwise", an exact
    # relaxation of each contact's relative normal and tangential velocity in a substep of its
    # own (model §3; no limit on dt), or "explicit", as forces of the velocity-Verlet step
    # (dt capped by fricjam.packer.pack.dashpot_dt). Without dashpots it changes nothing and is
    # neither passed, recorded nor hashed.
    dashpot_update="pairwise",
)
DASHPOT_UPDATES = ("explicit", "pairwise")


def has_dashpots(protocol) -> bool:
    """True if a protocol (a dict of protocol keys, or anything with .get) has contact
    dashpots, gamma_n or gamma_t > 0: the one test of where dashpot_update matters (the
    parameter class, the tree names, the command lines, the table's protocol check;
    fricjam.versions keeps its own copy, since it imports nothing)."""
    return float(protocol.get("gamma_n", 0)) > 0 or float(protocol.get("gamma_t", 0)) > 0

PROTOCOL_LEGACY = {"dashpot_update": "explicit"}
"""The value of a key in a file made before the key existed (dashpot runs were explicit)."""
PROTOCOL_KINDS = {**{k: type(v) for k, v in PROTOCOL_DEFAULTS.items()}, "damping_p_ref": float,
                  "barostat_time_ref_n": int}
"""The value type of every protocol key (also of those whose default is or may be None)."""


SCALED_DAMPING = dict(gamma_g=0.3, damping_p_ref=None)
"""The default protocol until issue #27: every damping in the units of the contact at the
target pressure, the same reduced protocol at every p (drag 0.3 / tau_c(p))."""

PROTOCOL_PRESETS = {
    # The paper's "fixed viscous damping", the default (PROTOCOL_DEFAULTS): one physical drag
    # at every p, 0.05 / tau_c(2.4e-4); relative to the contact at p it is
    # 0.05 (2.4e-4 / p)^(1/6): 0.118 at p = 1.41e-6, 0.039 at 1e-3 (model §3).
    "fixed_damping": dict(damping_p_ref=2.4e-4, gamma_g=0.05),
    # The default before it (the other studies keep it: their configs name it), whose
    # packings all earlier sections of benchmarks/RESULTS.md and the other studies' pages use.
    "scaled_damping": dict(SCALED_DAMPING),
    # The default of the founding session (dt = 0.25 tau_c, scaled damping), kept so that the
    # faithfulness test of the scaled-damping protocol against it can be rerun
    # (benchmarks/faithfulness.py).
    "founding": dict(SCALED_DAMPING, c_dt=0.25),
    # Ten times weaker drag than scaled_damping, in the same target units: the preparation
    # study's protocol that first showed the paper's second observation (benchmarks/RESULTS.md
    # §17), and also the farthest from the line at low p.
    "weak_drag": dict(SCALED_DAMPING, gamma_g=0.03),
}


# The classification's thresholds (model §4): eps_m for |f_t| >= (1 - eps_m) mu f_n, eps_f for a
# contact that carries force, the two rattler rules; the classes files scan them all.
EPS_M_LIST = (1e-2, 1e-4, 1e-6, 1e-8)
EPS_F_LIST = (0.0, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3)
RATTLER_RULES = ("degree", "stability")


def eps_label(eps: float) -> str:
    """Attribute suffix of a threshold: 1e-06 -> '1e-6'."""
    mant, exp = f"{eps:.0e}".split("e")
    return f"{mant}e{int(exp)}"


CLASSIFY_DEFAULTS = dict(
    eps_m=1e-6,  # fully mobilized if |f_t| / (mu f_n) >= 1 - eps_m (model §4)
    eps_f=1e-5,  # a contact with f_n < eps_f <f_n> is no contact: 10 x tol_f (docs/choices.md)
    rattler_rule="degree",  # rattlers: < 2 contacts (degree) or < 3 constraints (stability)
)
"""The classification's defaults: config.yaml's ``classify`` and ``fricjam classify``'s and
``fricjam dynmat``'s options (a test checks both against this)."""

DOS_DEFAULTS = dict(
    method="auto",  # dense eigvalsh, spectrum slicing, or by size
    zero_tol=1e-9,  # |omega^2| <= zero_tol * max omega^2 is a zero mode
    bins=dict(w_min=0.0, w_max=3.0, n=60),  # the DOS bin grid in w = omega / p^(1/6)
    omega_star_bandwidth=0.02,  # the w* smoothing width h at N = 1000 (docs/choices.md)
)
"""The spectrum's defaults: config.yaml's ``dos`` and ``fricjam dos``'s options."""
SOFT_SCALE = 0.04  # s of the soft treatment, k_t = s^2 k_n (fig3d; config figures.soft_scale)


@dataclass(frozen=True)
class ProtocolParams:
    """Preparation protocol (model §3). See ``PROTOCOL_DEFAULTS`` for meanings and units."""

    integrator: str = PROTOCOL_DEFAULTS["integrator"]
    gamma_g: float = PROTOCOL_DEFAULTS["gamma_g"]
    gamma_n: float = PROTOCOL_DEFAULTS["gamma_n"]
    gamma_t: float = PROTOCOL_DEFAULTS["gamma_t"]
    barostat_rate: float = PROTOCOL_DEFAULTS["barostat_rate"]
    barostat_time: float = PROTOCOL_DEFAULTS["barostat_time"]
    c_dt: float = PROTOCOL_DEFAULTS["c_dt"]
    phi_init: float = PROTOCOL_DEFAULTS["phi_init"]
    tol_p: float = PROTOCOL_DEFAULTS["tol_p"]
    tol_f: float = PROTOCOL_DEFAULTS["tol_f"]
    tol_k: float = PROTOCOL_DEFAULTS["tol_k"]
    max_steps: int = PROTOCOL_DEFAULTS["max_steps"]
    skin: float = PROTOCOL_DEFAULTS["skin"]
    check_every: int = PROTOCOL_DEFAULTS["check_every"]
    damping_p_ref: float | None = PROTOCOL_DEFAULTS["damping_p_ref"]
    barostat_time_ref_n: int | None = PROTOCOL_DEFAULTS["barostat_time_ref_n"]
    dashpot_update: str = PROTOCOL_DEFAULTS["dashpot_update"]

    def __post_init__(self):
        _check(self.integrator in INTEGRATORS, "integrator", self.integrator, f"must be one of {INTEGRATORS}")
        for name in ("gamma_g", "gamma_n", "gamma_t"):
            v = getattr(self, name)
            _check(math.isfinite(v) and v >= 0, name, v, "must be finite and >= 0")
        _check(0 < self.barostat_rate <= 0.1, "barostat_rate", self.barostat_rate, "must be in (0, 0.1]")
        _check(1.0 <= self.barostat_time <= 1e6, "barostat_time", self.barostat_time,
               "must be in [1, 1e6]")
        _check(0 < self.c_dt <= 0.6, "c_dt", self.c_dt,
               "must be in (0, 0.6] (0.7 never converges: the fastest modes go unstable)")
        _check(0.05 <= self.phi_init <= 0.8, "phi_init", self.phi_init, "must be in [0.05, 0.8]")
        for name in ("tol_p", "tol_f", "tol_k"):
            v = getattr(self, name)
            _check(0 < v < 1, name, v, "must be in (0, 1)")
        _check(self.max_steps >= 1, "max_steps", self.max_steps, "must be >= 1")
        _check(0.05 <= self.skin <= 1.0, "skin", self.skin, "must be in [0.05, 1]")
        _check(self.check_every >= 1, "check_every", self.check_every, "must be >= 1")
        r = self.damping_p_ref
        _check(r is None or (isinstance(r, (int, float)) and math.isfinite(r) and r > 0),
               "damping_p_ref", r, "must be None (the target pressure) or finite and > 0")
        k = self.barostat_time_ref_n
        _check(k is None or (isinstance(k, int) and not isinstance(k, bool) and k >= 1),
               "barostat_time_ref_n", k, "must be None (tau_p = barostat_time at every N) or an integer >= 1")
        _check(self.dashpot_update in DASHPOT_UPDATES, "dashpot_update", self.dashpot_update,
               f"must be one of {DASHPOT_UPDATES}")
        _check(not (self.integrator == "fire" and self.pairwise_dashpots), "dashpot_update",
               self.dashpot_update, "must be 'explicit' for contact dashpots under FIRE (its "
               "adaptive step has no substep for them)")

    @property
    def dashpots(self) -> bool:
        """True if the protocol has contact dashpots (gamma_n or gamma_t > 0)."""
        return has_dashpots(vars(self))

    @property
    def pairwise_dashpots(self) -> bool:
        """True if contact dashpots are integrated by the pairwise exact substep (model §3)."""
        return self.dashpots and self.dashpot_update == "pairwise"

    def damping_pressure(self, p: float) -> float:
        """The pressure whose contact sets the damping's units: damping_p_ref, or p if unset."""
        return p if self.damping_p_ref is None else float(self.damping_p_ref)

    def pressure_time(self, n: int) -> float:
        """tau_p [tau_c] at n discs: barostat_time, or barostat_time (n / barostat_time_ref_n)^(1/2)."""
        if self.barostat_time_ref_n is None:
            return self.barostat_time
        return self.barostat_time * math.sqrt(n / self.barostat_time_ref_n)

    def as_attrs(self) -> dict:
        """The protocol as flat netCDF attributes (prefix-free names); damping_p_ref and
        barostat_time_ref_n only when set, dashpot_update only with dashpots (absent: as in
        every file made before they existed)."""
        return {f.name: getattr(self, f.name) for f in fields(self) if getattr(self, f.name) is not None
                and (f.name != "dashpot_update" or self.dashpots)}


def delta_scale(p: float, kn0: float = 1.0, law: str | None = None) -> float:
    """Typical overlap delta_p at pressure p under a law (the default: Hertz), from f_n ~ p
    per contact (fricjam.law's ``overlap_scale``)."""
    return get_law(law).overlap_scale(p, kn0)


def contact_time(p: float, kn0: float = 1.0, law: str | None = None) -> float:
    """tau_c = sqrt(m_min / k_n(delta_p)), the law's stiffness at pressure p (model §3)."""
    m_min = math.pi * R_MIN**2
    return math.sqrt(m_min / get_law(law).stiffness_scale(p, kn0))


def dashpot_unit(p: float, kn0: float = 1.0, law: str | None = None) -> float:
    """sqrt(m_min k_n(delta_p)), the unit of the contact dashpots at pressure p (model §3)."""
    return get_law(law).dashpot_unit(p, kn0, math.pi * R_MIN**2)


def _check(ok: bool, name: str, value, why: str) -> None:
    if not ok:
        raise ValueError(f"parameter {name!r} = {value!r} {why}")


KAPPA_DEFAULT = ContactParams(mu=0.0).kappa
"""k_t / k_n at the default Poisson ratio 0.5 (2/3): the kappa of a file that does not state one."""

__all__ = ["ContactParams", "ProtocolParams", "PROTOCOL_DEFAULTS", "PROTOCOL_KINDS", "DASHPOT_UPDATES", "has_dashpots",
           "PROTOCOL_LEGACY", "PROTOCOL_PRESETS", "SCALED_DAMPING",
           "CLASSIFY_DEFAULTS", "DOS_DEFAULTS", "SOFT_SCALE", "INTEGRATORS", "delta_scale",
           "contact_time", "dashpot_unit", "KAPPA_DEFAULT", "R_MIN", "R_MAX"]
