"""Subcommands ``pack``: prepare one static packing at fixed mu and p (model §1-3), and
``creep``: the same preparation with its trace, writing the contact events of its creep
(fricjam.studies.creep) as one JSON record instead of the packing.

    python -m fricjam pack --n 256 --mu 0.3 --p 1e-4 --seed 1 --out pk.nc
    python -m fricjam creep --n 256 --mu 0.3 --p 1e-5 --seed 1 --out creep.json

Prints on stderr: that the kernels are being compiled, on a machine whose numba cache is
still empty (once, about 20-30 s), and how long it took; on a terminal (or with
``--progress on``) a line every 5 s (steps, p / p_target, max |F_i| / <f_n>, kinetic
energy); always one closing line. In a Snakemake log (no terminal) only the closing line.
An unconverged run (max_steps, blow-up) is still written, flagged ``converged = 0``, with a
warning naming its residuals, and exits 3 (fricjam.cli) unless ``--allow-unconverged``.
"""
from __future__ import annotations

import math
import sys

from fricjam.law import DEFAULT_LAW, LAWS
from fricjam.params import PROTOCOL_DEFAULTS, PROTOCOL_KINDS

PROTOCOL_HELP = {
    "integrator": "damped (MD with drag, faithful default) or fire (FIRE relaxation, no drag)",
    "gamma_g": "viscous drag on translations and rotations [1/tau_c]",
    "gamma_n": "normal contact dashpot [sqrt(m_min k_n(delta_p))]",
    "gamma_t": "tangential contact dashpot [sqrt(m_min k_n(delta_p))]",
    "barostat_rate": "largest box strain rate |dlnL/dt| [1/tau_c]",
    "barostat_time": "relaxation time of the pressure near the target [tau_c]",
    "c_dt": "time step factor, dt = c_dt tau_c",
    "phi_init": "initial packing fraction",
    "tol_p": "pressure tolerance |p - p_target| / p_target",
    "tol_f": "force and torque tolerance [<f_n>]",
    "tol_k": "kinetic energy tolerance per non-rattler [<f_n><delta>]",
    "max_steps": "largest number of MD steps",
    "skin": "neighbour-list skin [mean diameters]",
    "check_every": "steps between convergence checks",
    "damping_p_ref": "pressure whose contact sets the units of gamma_g, gamma_n, gamma_t: one "
                     "physical damping at every p; 'target': the target pressure (scaled damping)",
    "barostat_time_ref_n": "box size N at which tau_p = barostat_time; tau_p grows as (N / this)^(1/2) "
                           "(as the box side); 'none' (default): barostat_time at every N",
    "dashpot_update": "how the contact dashpots are integrated: pairwise (an exact substep, no "
                      "limit on dt) or explicit (forces of the step, dt capped); no effect "
                      "without dashpots",
}


def pressure_or_target(text: str):
    """--damping-p-ref: a pressure, or 'target' (None: the damping in the units of the
    contact at the target pressure, the scaled_damping protocol)."""
    if text.strip().lower() in ("target", "none"):
        return None
    return float(text)


def count_or_none(text: str):
    """--barostat-time-ref-n: a number of discs, or 'none' (unset)."""
    return None if text.strip().lower() == "none" else int(text)


PROTOCOL_TYPES = {"damping_p_ref": pressure_or_target,  # keys whose default does not give the type
                  "barostat_time_ref_n": count_or_none}


PROGRESS_SECONDS = 5.0  # a progress line this often, where progress is shown


def checked_setup(a, suffix: str):
    """pack's and creep's start, before any work: the request and the output path checked
    (suffix: the output's file type), the kernel threads set, the kernels compiled; returns
    (ContactParams, ProtocolParams) of the arguments."""
    from fricjam.store.ncio import check_writable
    from fricjam.packer.pack import use_threads, validate_request
    from fricjam.params import ContactParams, ProtocolParams

    validate_request(a.n, a.seed, a.p)
    use_threads(a.threads)
    contact = ContactParams(mu=a.mu, poisson=a.poisson, law=a.law)
    protocol = ProtocolParams(**{k: getattr(a, k) for k in PROTOCOL_DEFAULTS})
    check_writable(a.out, suffix=suffix)
    warm_kernels(contact, a.p, protocol, a.threads)
    return contact, protocol


def run_pack(a):
    from fricjam.cli import UNCONVERGED
    from fricjam.store.ncio import write_atomic
    from fricjam.packer.pack import prepare
    from fricjam.store.records import packing_record, unconverged_reason

    contact, protocol = checked_setup(a, ".nc")
    show = a.progress == "on" or (a.progress == "auto" and sys.stderr.isatty())
    pk = prepare(a.n, a.seed, contact, a.p, protocol, progress=sys.stderr, threads=a.threads,
                 progress_seconds=PROGRESS_SECONDS if show else math.inf)
    write_atomic(packing_record(pk), a.out, kind="packing")
    if int(pk.attrs["converged"]):
        return 0
    print(f"fricjam pack: warning: not converged ({unconverged_reason(pk.attrs)}); written to {a.out} "
          "with converged = 0 (classify and dynmat refuse it without --allow-unconverged)", file=sys.stderr)
    return 0 if a.allow_unconverged else UNCONVERGED


def warm_kernels(contact, p, protocol, threads) -> None:
    """Compile the kernels before the packing, saying so where numba's cache is empty."""
    from numba import config

    from fricjam.packer.pack import compile_kernels, kernels_cached

    cached = kernels_cached()
    if not cached:
        print("fricjam pack: compiling the kernels (once per machine and code version; "
              "about 20-30 s) ...", file=sys.stderr, flush=True)
    seconds = compile_kernels(contact, p, protocol, threads)
    if not cached or seconds > 2.0:
        print(f"fricjam pack: kernels compiled in {seconds:.1f} s, cached in {config.CACHE_DIR}",
              file=sys.stderr)


def _packing_args(p) -> None:
    """pack's and creep's arguments: the packing (N, mu, p, seed, nu) and the protocol."""
    p.add_argument("--n", type=int, required=True, help="number of discs (>= 8)")
    p.add_argument("--mu", type=float, required=True, help="friction coefficient (>= 0)")
    p.add_argument("--p", type=float, required=True, help="target pressure (> 0)")
    p.add_argument("--seed", type=int, required=True, help="seed (>= 0)")
    p.add_argument("--poisson", type=float, default=0.5, help="Poisson ratio nu (kappa = 2(1-nu)/(2-nu))")
    p.add_argument("--law", choices=sorted(LAWS), default=DEFAULT_LAW,
                   help=f"contact law, config contact.law (default {DEFAULT_LAW}; fricjam.law)")
    for key, default in PROTOCOL_DEFAULTS.items():
        p.add_argument("--" + key.replace("_", "-"), dest=key, default=default,
                       type=PROTOCOL_TYPES.get(key, PROTOCOL_KINDS[key]),
                       help=f"{PROTOCOL_HELP[key]} (default {default})")
    p.add_argument("--threads", type=int, default=1,
                   help="threads of the kernel (default 1); the packing is the same to the bit for "
                        "any number, recorded only as the attribute 'threads'")


def run_creep(a):
    """Prepare one packing with its trace and write its creep record (fricjam.studies.creep) as JSON;
    the packing itself is not kept (the pack stage's file is the study's)."""
    import json
    import time

    from fricjam.cli import write_text
    from fricjam.studies.creep import creep_record
    from fricjam.packer.pack import prepare

    contact, protocol = checked_setup(a, ".json")
    trace, t0 = [], time.perf_counter()
    pk = prepare(a.n, a.seed, contact, a.p, protocol, progress=sys.stderr, threads=a.threads,
                 progress_seconds=math.inf, trace=trace)
    rec = creep_record(pk, trace, seed=a.seed, mu=a.mu, p=a.p, check_every=protocol.check_every,
                       wall_s=time.perf_counter() - t0)
    write_text(a.out, json.dumps(rec))
    if rec["creep"] is None or not rec["converged"]:
        print(f"fricjam creep: warning: converged = {rec['converged']}, creep "
              f"{'not reached' if rec['creep'] is None else 'recorded'}; the page leaves it out", file=sys.stderr)
    return 0


def add_commands(sub):
    p = sub.add_parser("pack", help="prepare one static packing at fixed mu and p")
    _packing_args(p)
    p.add_argument("--progress", choices=("auto", "on", "off"), default="auto",
                   help="a progress line every 5 s: auto (default) on a terminal only, so a "
                        "Snakemake log holds just the closing line")
    p.add_argument("--allow-unconverged", action="store_true",
                   help="exit 0 (with the warning) when the run stops unconverged; without it, exit 3. "
                        "The packing is written either way, flagged converged = 0")
    p.add_argument("--out", required=True, help="output packing file (.nc)")
    p.set_defaults(run=run_pack)
    c = sub.add_parser("creep", help="prepare one packing with its trace and write the contact events "
                                     "of its creep (fricjam.studies.creep) as JSON")
    _packing_args(c)
    c.add_argument("--out", required=True, help="output record (.json)")
    c.set_defaults(run=run_creep)
