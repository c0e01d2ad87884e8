"""How much LAPACK's last bits move the spectrum on this machine (issue #32).

Runs the golden packing (tests/golden) through pack, classify, dynmat and dos in this
environment and prints, as one JSON line: OpenBLAS's core type (threadpoolctl, if installed),
the dos file's exact digest (the old golden test), its largest eigenvalue difference from the
stored golden spectrum tests/golden/dos.nc in units of eps lambda_max, what
fricjam.spectrum.eigen.spectrum_differences finds (the golden test), and, for the N = 64 packing of
tests/data (a 186-dof matrix), the largest difference between the four LAPACK drivers in this
run, against fricjam.spectrum.eigen.eigenvalue_tolerance. Run it once per OpenBLAS core type:

    for c in Haswell Zen Sandybridge Nehalem Core2 Prescott; do
        OPENBLAS_CORETYPE=$c python benchmarks/lapack_variation.py; done
"""
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "golden"))
import make_golden  # noqa: E402

from fricjam.spectrum.classify import classify  # noqa: E402
from fricjam.store.contactset import from_packing  # noqa: E402
from fricjam.spectrum.dynmat import dynamical_matrix  # noqa: E402
from fricjam.spectrum.eigen import LAPACK_DRIVERS, eigenvalue_tolerance, spectrum  # noqa: E402
from fricjam.spectrum.eigen import spectrum_differences  # noqa: E402
from fricjam.store.records import read_modes, read_packing  # noqa: E402

EPS = float(np.finfo(float).eps)


def core_type():
    try:
        from threadpoolctl import threadpool_info
    except ImportError:
        return "unknown (pip install threadpoolctl)"
    import scipy.linalg  # noqa: F401  (loads scipy's OpenBLAS)

    return ",".join(sorted({i.get("architecture", "?") for i in threadpool_info()
                            if i.get("internal_api") == "openblas"}))


def golden_row():
    gold = read_modes(str(make_golden.DOS_GOLDEN))
    with tempfile.TemporaryDirectory() as tmp:
        files = make_golden.stage_files(Path(tmp))
        now = read_modes(files["dos"])
        exact = {s: make_golden.file_digest(files[s]) == make_golden.json.loads(
            make_golden.DIGESTS.read_text())[s]["digest"] for s in make_golden.EXACT}
        digest = make_golden.file_digest(files["dos"])
    lam_max = float(gold.attrs["lambda_max"])
    return dict(exact_stages_equal=exact, dos_digest=digest[:12],
                golden_max_diff_eps=float(np.max(np.abs(now.omega2 - gold.omega2)) / (EPS * lam_max)),
                tolerance_eps=eigenvalue_tolerance(int(gold.attrs["n_dof"]), lam_max) / (EPS * lam_max),
                spectrum_differences=spectrum_differences(now, gold, skip_attrs=make_golden.VOLATILE))


def drivers_row():
    pk = read_packing(str(ROOT / "tests" / "data" / "packing_N64_mu0.1_p1e-4_seed1.nc"))
    mu = float(pk.attrs["mu"])
    cs = from_packing(pk)
    c = classify(cs, pk.n, mu)
    D = dynamical_matrix(cs, pk.radius, c["rattler"], "slip", 2 / 3)[0]
    lam = {d: spectrum(D, driver=d)["omega2"] for d in LAPACK_DRIVERS}
    lam_max = float(lam["evr"][-1])
    worst = max(float(np.max(np.abs(lam[a] - lam[b]))) for a in lam for b in lam)
    return dict(n_dof=D.shape[0], drivers_max_diff_eps=worst / (EPS * lam_max),
                tolerance_eps=eigenvalue_tolerance(D.shape[0], lam_max) / (EPS * lam_max))


if __name__ == "__main__":
    import os

    print(json.dumps(dict(OPENBLAS_CORETYPE=os.environ.get("OPENBLAS_CORETYPE"),
                          NUMBA_CPU_NAME=os.environ.get("NUMBA_CPU_NAME"), core=core_type(),
                          golden=golden_row(), drivers_N64=drivers_row())))
