"""Golden tests: a stage's output may change only together with its version, on any CPU.

Reruns follow fricjam.versions, not the source text (a refactor reruns nothing), so nothing
else would notice a change of physics: these tests run one tiny packing through pack,
classify, dynmat and dos and compare each output with tests/golden/. pack, classify and
dynmat are our own arithmetic and are compared by digest (the same bits on every CPU); the
dos stage's eigenvalues come from LAPACK, whose last bits depend on the CPU's kernels, so its
file is compared to fricjam.spectrum.eigen.eigenvalue_tolerance (fricjam.spectrum.eigen.spectrum_differences).
That the tolerance is needed and enough is shown here with LAPACK's own variation: the
drivers evr, evd, ev and evx give other last bits (other digests) and the same spectrum to the
tolerance; and a change of the stage's physics still fails.
"""
import json
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent / "golden"))
import make_golden  # noqa: E402

from fricjam.spectrum.eigen import LAPACK_DRIVERS  # noqa: E402
from fricjam.spectrum.eigen import spectrum_differences  # noqa: E402
from fricjam.store.records import read_modes  # noqa: E402

GOLDEN = json.loads(make_golden.DIGESTS.read_text())
VOLATILE = set(make_golden.VOLATILE)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    return make_golden.stage_files(tmp_path_factory.mktemp("golden"))


@pytest.fixture(scope="module")
def now(files):
    return make_golden.outputs(files)


def _version_unchanged(now, stage):
    old, new = GOLDEN[stage], now[stage]
    if new["version"] != old["version"]:
        pytest.fail(f"{stage}: version {old['version']} -> {new['version']} in fricjam.versions; "
                    "regenerate the golden outputs: python tests/golden/make_golden.py")


def _changed(stage):
    return (f"the output of stage {stage!r} changed but its version did not: bump "
            f"fricjam.versions ({stage}) if the change is meant (every output downstream reruns), "
            "then python tests/golden/make_golden.py; otherwise the change is a bug")


def _against_golden(path):
    return spectrum_differences(read_modes(path), read_modes(str(make_golden.DOS_GOLDEN)),
                                skip_attrs=VOLATILE)


@pytest.mark.parametrize("stage", make_golden.EXACT)
def test_stage_output_changes_only_with_its_version(now, stage):
    _version_unchanged(now, stage)
    assert now[stage]["digest"] == GOLDEN[stage]["digest"], _changed(stage)


def test_spectrum_changes_only_with_its_version(now, files):
    _version_unchanged(now, "dos")
    diff = _against_golden(files["dos"])
    assert diff == [], _changed("dos") + f"; differences beyond LAPACK's rounding: {diff}"


@pytest.fixture(scope="module")
def by_driver(files, tmp_path_factory):
    d = tmp_path_factory.mktemp("drivers")
    return {drv: make_golden.dos_in_process(files["dynmat"], str(d / f"{drv}.nc"), drv)
            for drv in LAPACK_DRIVERS}


def test_lapack_drivers_differ_in_last_bits_and_agree_to_the_tolerance(by_driver):
    """Four LAPACK drivers stand in for four CPUs: an exact digest of the dos stage tells
    them apart (it would fail on another machine), the tolerance does not."""
    digests = {drv: make_golden.file_digest(f) for drv, f in by_driver.items()}
    omega2 = {drv: read_modes(f).omega2 for drv, f in by_driver.items()}
    assert len(set(digests.values())) > 1, "the drivers gave one digest: no last-bit variation seen"
    assert any(not np.array_equal(omega2["evr"], v) for v in omega2.values())
    for drv, f in by_driver.items():
        assert _against_golden(f) == [], drv


def _perturbed(files, tmp_path, monkeypatch, what):
    import fricjam.spectrum.eigen

    bandwidth = make_golden.DOS_BANDWIDTH
    if what == "w grid":  # the fine grid follows the bandwidth
        bandwidth *= 1.1
    elif what == "rescaling":  # w = omega / p^(1/5) instead of p^(1/6)
        monkeypatch.setattr(fricjam.spectrum.eigen, "omega2_at", lambda w, p, law=None: (np.asarray(w) * p**0.2) ** 2)
    elif what == "stiffness":  # every eigenvalue 1e-6 larger (k_n0 off by a millionth)
        real = fricjam.spectrum.eigen.spectrum
        monkeypatch.setattr(fricjam.spectrum.eigen, "spectrum", lambda D, *a: real(D * (1 + 1e-6), *a))
    elif what == "zero-mode level":  # one zero mode fewer: the smallest |lambda| is not zero
        real = fricjam.spectrum.eigen.spectrum

        def fewer(D, *a):
            s = real(D, *a)
            s["n_zero"] -= 1
            return s
        monkeypatch.setattr(fricjam.spectrum.eigen, "spectrum", fewer)
    return make_golden.dos_in_process(files["dynmat"], str(tmp_path / "changed.nc"), None, bandwidth)


@pytest.mark.parametrize("what", ["w grid", "rescaling", "stiffness", "zero-mode level"])
def test_a_change_of_the_spectrum_physics_still_fails(files, tmp_path, monkeypatch, what):
    changed = _perturbed(files, tmp_path, monkeypatch, what)
    assert make_golden.file_digest(changed) != make_golden.file_digest(files["dos"])  # failed before
    assert _against_golden(changed) != [], f"a change of the {what} passed the golden test"
