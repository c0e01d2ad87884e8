"""Golden digests of every stage's output for one tiny packing (tests/test_golden.py).

    python tests/golden/make_golden.py        # after a deliberate change of a stage's output

runs `fricjam pack`, `classify`, `dynmat --treatment slip` and `dos` on N = 16, mu = 0.3,
p = 1e-3, seed 0, and writes tests/golden/digests.json: for each stage its version
(fricjam.versions) and the SHA-256 of its output file's variables and attributes, floats
rounded to 9 significant digits, run-dependent attributes (wall times, paths, the code
version) left out. Bump the stage's version in src/fricjam/versions.py first.
"""
from __future__ import annotations

import hashlib
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
DIGESTS = HERE / "digests.json"
POINT = ["--n", "16", "--mu", "0.3", "--p", "1e-3", "--seed", "0"]
VOLATILE = ("wall_time_s", "assembly_time_s", "eigen_time_s", "source", "fricjam_version",
            "threads")


def _canon(v):
    """A value as text, floats to 9 significant digits (robust to the last bits of BLAS)."""
    a = np.asarray(v)
    if a.dtype.kind == "f":
        return np.array2string(a.ravel(), precision=8, floatmode="maxprec", threshold=10**9,
                               formatter={"float_kind": lambda x: f"{x:.8e}"})
    return np.array2string(a.ravel(), threshold=10**9) if a.dtype.kind != "O" else repr(list(a.ravel()))


def file_digest(path: str) -> str:
    from fricjam.ncio import _read_nc4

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
    steps = [["pack", *POINT, "--out", f["pack"]],
             ["classify", f["pack"], "--eps-f", "1e-6", "--out", f["classify"]],
             ["dynmat", f["pack"], "--classes", f["classify"], "--treatment", "slip", "--out", f["dynmat"]],
             ["dos", f["dynmat"], "--method", "dense", "--bins", "0,3,30", "--bandwidth", "0.1",
              "--out", f["dos"]]]
    for argv in steps:
        r = subprocess.run([sys.executable, "-m", "fricjam", *argv], capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"fricjam {' '.join(argv)} failed: {r.stderr[-2000:]}")
    return f


def current() -> dict:
    from fricjam.versions import STAGES

    with tempfile.TemporaryDirectory() as tmp:
        files = stage_files(Path(tmp))
        return {s: dict(version=STAGES[s], digest=file_digest(p)) for s, p in files.items()}


if __name__ == "__main__":
    out = current()
    DIGESTS.write_text(json.dumps(out, indent=2, sort_keys=True) + "\n")
    json.dump(out, sys.stdout, indent=2)
    print()
