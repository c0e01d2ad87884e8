"""Are a study's stored per-packing files what the current code makes? (a refactor's check)

For each packing given, reruns classify, dynmat (slip) and dos exactly as the rules do (the
default config's settings) into a temporary folder and compares every variable and every
attribute (except wall times and source paths) with the stored classes, dynmat and modes
files; prints one line per packing and exits 1 on any difference.

    python benchmarks/check_outputs_identical.py results/packings/N1000/mu0.3/p1e-05/seed1.nc ...
"""
import os
import subprocess
import sys
import tempfile

from fricjam.store.records import differences, read_classes, read_dynmat, read_modes

SKIP = {"wall_time_s", "assembly_time_s", "eigen_time_s", "source"}


def rerun(packing: str, tmp: str) -> dict:
    run = lambda *args: subprocess.run([sys.executable, "-m", "fricjam", *args], check=True,  # noqa: E731
                                       stderr=subprocess.DEVNULL, env={**os.environ, "OMP_NUM_THREADS": "1"})
    c, d, m = (os.path.join(tmp, f"{k}.nc") for k in "cdm")
    run("classify", packing, "--eps-m", "1e-06", "--eps-f", "1e-05", "--rattler-rule", "degree",
        "--allow-unconverged", "--out", c)
    run("dynmat", packing, "--classes", c, "--treatment", "slip", "--soft-scale", "0.04", "--eps-m", "1e-06",
        "--allow-unconverged", "--out", d)
    run("dos", d, "--method", "auto", "--bins", "0.0,3.0,60", "--bandwidth", "0.02", "--zero-tol", "1e-09", "--out", m)
    return dict(classes=read_classes(c), dynmat=read_dynmat(d), modes=read_modes(m))


def main(packings):
    bad = 0
    for pk in packings:
        stored = dict(classes=read_classes(pk.replace("/packings/", "/classes/")),
                      dynmat=read_dynmat(pk.replace("/packings/", "/dynmat/slip/")),
                      modes=read_modes(pk.replace("/packings/", "/modes/slip/")))
        with tempfile.TemporaryDirectory() as tmp:
            new = rerun(pk, tmp)
        diff = {k: differences(stored[k], new[k], SKIP) for k in stored}
        bad += any(diff.values())
        print(f"{pk}: " + ", ".join(f"{k} {'identical' if not v else 'DIFFERS in ' + ', '.join(v)}" for k, v in diff.items()))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
