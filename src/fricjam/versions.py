"""What each stage computes, as a version number: reruns follow the physics, not the text.

Contract
--------
Every Snakemake rule carries the version of the stage it runs as a parameter (never a hash
of the source), so a refactor that changes no number reruns nothing, and a change of what a
stage computes reruns exactly the outputs that depend on it. The rule for developers:

* bump a stage's version whenever its output for the same input and settings changes (a
  number, a variable, an attribute); a bump reruns that stage and everything downstream;
* never bump it for a change that leaves every output identical (a rename, a comment, a
  faster kernel with the same trajectories);
* a change that touches one option only gets a version of its own, carried only by the
  outputs that use the option (:func:`pack_version`: the dashpots).

The golden tests (``tests/test_golden.py``, digests in ``tests/golden/``) run a tiny packing
through every stage and fail when a stage's output differs from its digest while its version
is the one the digest was made with: a change of physics cannot slip through unnoticed.
After a deliberate change, bump the version here and regenerate the digests with
``python tests/golden/make_golden.py``.

No imports: the Snakefile reads this module at every start.
"""

PACK_VERSION = 1  # preparation: the contact law, integrator, barostat, convergence (fricjam.packer.pack)
CLASSIFY_VERSION = 2  # 2: contacts carrying f_n < eps_f <f_n> dropped (model §4), the eps_f scan
DYNMAT_VERSION = 2  # 2: the dynamical matrix is built on the contacts that carry force
DOS_VERSION = 1  # spectrum: counts on the grid, lowest modes (fricjam.spectrum.eigen, fricjam.spectrum.dos)
DATASET_VERSION = 4  # 4: dz_std with ddof = 1, as every SE of the pages; 3: the two-mode test of n_m per (mu, p) and each seed's population
APPROACH_VERSION = 1  # the approach table (fricjam.studies.approach)
SPEED_ERROR_VERSION = 1  # the speed-against-error rows (fricjam.studies.speed_error)
LAMMPS_VERSION = 1  # the LAMMPS timing rows (fricjam.peers.lammps_peer)
PREPARATION_VERSION = 2  # 2: n_near, n_high and m_mean, the mobilization near the threshold (fricjam.studies.preparation)
CLAIMS_VERSION = 2  # 2: every verdict by its rule (fricjam.studies.verdicts), 19 claims, claim 10 on doctored matrices

DASHPOT_VERSION = 2  # 2: dt capped by the dashpots' damping rate (fricjam.packer.pack.dashpot_dt)
PAIRWISE_VERSION = 1  # the pairwise exact dashpot substep (fricjam.packer.integrate.dashpot_sweep)
DEFAULT_LAW = "hertz_mindlin"  # fricjam.law.DEFAULT_LAW (this module imports nothing): no suffix

GENTLE_VERSION = 1  # the gentleness ladder's fits (fricjam.studies.gentle)


def pack_version(protocol: dict, law: str | None = None, law_version: int = 1):
    """The pack stage's version for a protocol and a contact law: a change that only touches
    runs with contact dashpots (gamma_n or gamma_t > 0) reruns only those packings, and only
    those of the update it changes (dashpot_update, default pairwise); a law other than the
    default adds its name and its module's VERSION (law_version, fricjam.law), so the Hertz
    packings keep theirs and a change of one law reruns that law's packings only."""
    v = PACK_VERSION
    if float(protocol.get("gamma_n", 0)) > 0 or float(protocol.get("gamma_t", 0)) > 0:
        if protocol.get("dashpot_update", "pairwise") == "pairwise":
            v = f"{PACK_VERSION}.pairwise{PAIRWISE_VERSION}"
        else:
            v = f"{PACK_VERSION}.dashpot{DASHPOT_VERSION}"
    if law not in (None, DEFAULT_LAW):
        v = f"{v}.{law}{int(law_version)}"
    return v


STAGES = dict(pack=PACK_VERSION, classify=CLASSIFY_VERSION, dynmat=DYNMAT_VERSION,
              dos=DOS_VERSION, dataset=DATASET_VERSION, approach=APPROACH_VERSION,
              speed_error=SPEED_ERROR_VERSION, lammps=LAMMPS_VERSION,
              preparation=PREPARATION_VERSION, claims=CLAIMS_VERSION,
              gentle=GENTLE_VERSION)
