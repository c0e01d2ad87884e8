"""Golden outputs of every stage for one tiny packing (tests/test_golden.py).

    python tests/golden/make_golden.py        # after a deliberate change of a stage's output

runs `fricjam pack` (with the scaled-damping protocol, named), `classify`, `dynmat --treatment
slip` and `dos` on N = 16, mu = 0.3, p = 1e-3, seed 0, and writes into tests/golden/:

* digests.json: for each stage its version (fricjam.versions) and, for the stages whose
  output is our own arithmetic (pack, classify, dynmat: numba and NumPy element-wise work,
  the same bits on every CPU), the SHA-256 of its output file's variables and attributes,
  floats rounded to 9 significant digits, run-dependent attributes (wall times, paths, the
  code version) left out;
* dos.nc: the dos stage's modes file itself. Its eigenvalues come from LAPACK, whose kernels
  (chosen by CPU at run time in OpenBLAS) decide their last bits, so it is compared to a
  tolerance derived from the problem (fricjam.spectrum.eigen.spectrum_differences), not by digest.

Bump the stage's version in src/fricjam/versions.py first.
"""
from __future__ import annotations

import hashlib
import json
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
DIGESTS = HERE / "digests.json"
DOS_GOLDEN = HERE / "dos.nc"
POINT = ["--n", "16", "--mu", "0.3", "--p", "1e-3", "--seed", "0"]
# The golden packing's protocol, named (not the command line's default, which follows the
# study's default protocol): the scaled damping it was made with (fricjam.params.SCALED_DAMPING).
PROTOCOL = ["--gamma-g", "0.3", "--damping-p-ref", "target"]
EXACT = ("pack", "classify", "dynmat")  # stages compared by digest
DOS_BINS, DOS_BANDWIDTH = "0,3,30", 0.1  # the dos stage's settings here
VOLATILE = ("wall_time_s", "assembly_time_s", "eigen_time_s", "source", "fricjam_version",
            "threads")


def _canon(v):
    """A value as text, floats to 9 significant digits."""
    a = np.asarray(v)
    if a.dtype.kind == "f":
        return np.array2string(a.ravel(), precision=8, floatmode="maxprec", threshold=10**9,
                               formatter={"float_kind": lambda x: f"{x:.8e}"})
    return np.array2string(a.ravel(), threshold=10**9) if a.dtype.kind != "O" else repr(list(a.ravel()))


def file_digest(path: str) -> str:
    from fricjam.store.ncio import _read_nc4

    d = _read_nc4(path)
    h = hashlib.sha256()
    for name in sorted(d.variables):
        v = d.variables[name]
        h.update(f"{name}{v.dims}{sorted(v.attrs.items())}".encode())
        h.update(_canon(v.values).encode())
    for k in sorted(d.attrs):
        if k not in VOLATILE:
            h.update(f"{k}={_canon(d.attrs[k])}".encode())
    return h.hexdigest()


def stage_files(folder: Path) -> dict:
    """Run the four stages into folder, each as `python -m fricjam` in its own process as a
    rule runs it (so the kernels are those of the source as it is now); {stage: output path}."""
    import subprocess

    f = {s: str(folder / f"{s}.nc") for s in ("pack", "classify", "dynmat", "dos")}
    steps = [["pack", *POINT, *PROTOCOL, "--out", f["pack"]],
             ["classify", f["pack"], "--eps-f", "1e-6", "--out", f["classify"]],
             ["dynmat", f["pack"], "--classes", f["classify"], "--treatment", "slip", "--out", f["dynmat"]],
             ["dos", f["dynmat"], "--method", "dense", "--bins", DOS_BINS,
              "--bandwidth", str(DOS_BANDWIDTH), "--out", f["dos"]]]
    for argv in steps:
        r = subprocess.run([sys.executable, "-m", "fricjam", *argv], capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"fricjam {' '.join(argv)} failed: {r.stderr[-2000:]}")
    return f


def dos_in_process(dynmat_path: str, out: str, driver=None, bandwidth: float = DOS_BANDWIDTH):
    """The dos stage of stage_files, in this process (so a test can vary the LAPACK driver
    or patch the library); returns out."""
    from fricjam.cli.spectrum import modes_of
    from fricjam.spectrum.dos import count_grid
    from fricjam.store.ncio import write_atomic
    from fricjam.store.records import parse_bins, read_dynmat

    grid = count_grid(parse_bins(DOS_BINS), bandwidth)
    rec = modes_of(read_dynmat(dynmat_path), dynmat_path, grid, bandwidth, "dense", driver=driver)
    write_atomic(rec, out, kind="modes")
    return out


def outputs(files: dict) -> dict:
    """{stage: dict(version, digest)} for the exact stages, {dos: dict(version)}."""
    from fricjam.versions import STAGES

    out = {s: dict(version=STAGES[s], digest=file_digest(files[s])) for s in EXACT}
    out["dos"] = dict(version=STAGES["dos"], golden=DOS_GOLDEN.name)
    return out


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        files = stage_files(Path(tmp))
        out = outputs(files)
        shutil.copyfile(files["dos"], DOS_GOLDEN)
    DIGESTS.write_text(json.dumps(out, indent=2, sort_keys=True) + "\n")
    json.dump(out, sys.stdout, indent=2)
    print()
