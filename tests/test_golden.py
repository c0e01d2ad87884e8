"""Golden tests: a stage's output may change only together with its version.

Reruns follow fricjam.versions, not the source text (a refactor reruns nothing), so nothing
else would notice a change of physics: these tests run one tiny packing through pack,
classify, dynmat and dos and compare each output with its digest in tests/golden/digests.json.
"""
import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent / "golden"))
import make_golden  # noqa: E402

GOLDEN = json.loads(make_golden.DIGESTS.read_text())


@pytest.fixture(scope="module")
def now():
    return make_golden.current()


@pytest.mark.parametrize("stage", ["pack", "classify", "dynmat", "dos"])
def test_stage_output_changes_only_with_its_version(now, stage):
    old, new = GOLDEN[stage], now[stage]
    if new["version"] != old["version"]:
        pytest.fail(f"{stage}: version {old['version']} -> {new['version']} in fricjam.versions; "
                    "regenerate the digests: python tests/golden/make_golden.py")
    assert new["digest"] == old["digest"], (
        f"the output of stage {stage!r} changed but its version did not: bump "
        f"fricjam.versions ({stage}) if the change is meant (every output downstream reruns), "
        "then python tests/golden/make_golden.py; otherwise the change is a bug")
