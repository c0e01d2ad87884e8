"""fricjam.pages.report: a results page is read from the study's file, every number from it."""
import json

import numpy as np

from fricjam.cli import main
from fricjam.store.ncio import open_dataset_checked, write_atomic
from fricjam.store.records import packing_record
from fricjam.pages.report import page


def test_paper_page_from_a_one_point_dataset(tmp_path, packings):
    classes, modes = [], []
    for seed in (0, 1):
        f = {k: str(tmp_path / f"{k}{seed}.nc") for k in ("packing", "classes", "dynmat", "modes")}
        write_atomic(packing_record(packings(n=24, mu=0.3, p=1e-3, seed=seed)), f["packing"], kind="packing")
        assert main(["classify", f["packing"], "--out", f["classes"]]) == 0
        assert main(["dynmat", f["packing"], "--classes", f["classes"], "--treatment", "slip", "--out", f["dynmat"]]) == 0
        assert main(["dos", f["dynmat"], "--bandwidth", "0.02", "--out", f["modes"]]) == 0  # as the study passes it
        classes.append(f["classes"])
        modes.append(f["modes"])
    out = str(tmp_path / "dataset.nc")
    settings = dict(mu=[0.3], p=[1e-3], seeds=2, dos_bins=dict(w_min=0, w_max=3, n=60),
                    omega_star_bandwidth=0.02, bootstrap=20)  # the study's
    assert main(["dataset", "--classes", *classes, "--modes", *modes, "--settings", json.dumps(settings),
                 "--out", out]) == 0
    ds = open_dataset_checked(out, "dataset")
    text = page("paper", out)
    z = ds["z"].values[0, 0]
    assert f"| 0.3 | 0.001 | 2 | {z.mean():.3f} ± {z.std(ddof=1) / np.sqrt(2):.3f} |" in text
    assert "slope a" in text and "`results/dataset.nc`" in text
    md = tmp_path / "page.md"
    assert main(["report", "paper", "--file", out, "--out", str(md)]) == 0
    assert md.read_text() == text
