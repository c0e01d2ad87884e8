"""The per-packing file kinds (fricjam.store.records): typed records that survive a round trip
through their files, and no other module that opens such a file or names its variables."""
import ast
from pathlib import Path

import numpy as np
import pytest

from fricjam.store import records
from fricjam.cli import main
from fricjam.store.ncio import FileFormatError, write_atomic
from fricjam.store.records import (Classes, Dynmat, Modes, Packing, UnconvergedPacking, differences, packing_attrs,
                             packing_record, read_classes, read_dynmat, read_modes, read_packing)

ROOT = Path(__file__).parent.parent
DATA = Path(__file__).parent / "data"
PACKING = str(DATA / "packing_N64_mu0.1_p1e-4_seed1.nc")
WRITTEN = {"fricjam_kind", "fricjam_version", "Conventions", "title"}  # added by the writer


def test_packing_round_trip(packings, tmp_path):
    pk = packings(n=24, p=1e-3)
    path = str(tmp_path / "pk.nc")
    write_atomic(packing_record(pk), path, kind="packing")
    back = read_packing(path)
    assert isinstance(back, Packing) and back.n == 24
    assert differences(pk, back, skip_attrs=WRITTEN) == []
    assert packing_attrs(path) == back.attrs
    with pytest.raises(TypeError):
        back["x"]  # a record names no file variable: fields only


def test_unconverged_packing_refused_by_name(tmp_path, capsys):
    pk = read_packing(PACKING)
    pk.attrs.update(converged=0, stop_reason="max_steps")
    path = str(tmp_path / "pk.nc")
    write_atomic(packing_record(pk), path, kind="packing")
    with pytest.raises(UnconvergedPacking, match=r"pk\.nc: packing is not converged \(max_steps"):
        read_packing(path, allow_unconverged=False)
    with pytest.raises(FileFormatError, match="expected a fricjam 'classes' file"):
        read_classes(path)


def test_the_stored_packing_is_what_its_command_makes(tmp_path):
    """tests/data/README.md's label of the stored packing: the command it gives (the earlier
    scaled damping, not today's default) makes it again to the bit; the default options make
    another packing."""
    made = str(tmp_path / "pk.nc")
    line = next(l for l in (ROOT / "tests" / "data" / "README.md").read_text().splitlines()
                if l.startswith("| `packing_N64"))
    command = line.split("`")[3].split()
    assert command[:3] == ["python", "-m", "fricjam"] and command[-2] == "--out"
    assert main(command[3:-1] + [made]) == 0
    skip = ("wall_time_s", "threads", "title")
    assert differences(read_packing(made), read_packing(PACKING), skip) == []
    default = str(tmp_path / "default.nc")
    assert main(["pack", "--n", "64", "--mu", "0.1", "--p", "1e-4", "--seed", "1", "--out", default]) == 0
    assert differences(read_packing(default), read_packing(PACKING), skip)


def test_stage_records_read_back(tmp_path):
    c, d, m = (str(tmp_path / f"{k}.nc") for k in "cdm")
    assert main(["classify", PACKING, "--eps-f", "1e-5", "--out", c]) == 0
    assert main(["dynmat", PACKING, "--classes", c, "--treatment", "slip", "--out", d]) == 0
    assert main(["dos", d, "--vectors", "3", "--out", m]) == 0
    pk, cl, dm, mo = read_packing(PACKING), read_classes(c, scan=True), read_dynmat(d), read_modes(m, vectors=True)
    assert isinstance(cl, Classes) and isinstance(dm, Dynmat) and isinstance(mo, Modes)
    assert cl.rattler.dtype == bool and cl.rattler.shape == (pk.n,)
    assert cl.fully_mobilized.shape == cl.carries_force.shape == pk.f_n.shape
    assert set(cl.scan) == set(records.SCAN) and cl.scan["z"].shape == (2, cl.eps_f_scan.size)
    assert dm.D.shape == (dm.n_dof, dm.n_dof) and abs(dm.D - dm.D.T).max() < 1e-12 * abs(dm.D).max()
    assert mo.vectors.shape == (dm.n_dof, 3) and np.array_equal(mo.dof_particle, dm.dof_particle)
    assert mo.count_below.shape == mo.w_grid.shape
    for rec, read in ((cl, lambda: read_classes(c)), (dm, lambda: read_dynmat(d)), (mo, lambda: read_modes(m))):
        assert differences(rec, read()) == []
    assert differences(cl, read_classes(c), skip_attrs=set(cl.attrs)) == []


def test_differences_names_field_and_attribute(packings):
    a = packings(n=24, p=1e-3)
    b = Packing(**{**a.__dict__, "f_n": a.f_n * (1 + 1e-15), "attrs": dict(a.attrs, steps=-1)})
    assert differences(a, b) == ["f_n", "@steps"]
    assert differences(a, b, skip_attrs={"steps"}) == ["f_n"]


def _calls(tree):
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            f = node.func
            yield (f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")), node


def test_only_records_reads_or_writes_per_packing_files():
    """No module but fricjam.store.records (and fricjam.store.ncio beneath it) opens a file with netCDF4
    or xarray's readers or reads a per-packing file kind, and only the command line writes
    the records that fricjam.store.records builds; the study tables alone are read elsewhere (with
    fricjam.store.ncio.open_dataset_checked)."""
    kinds = {"packing", "classes", "dynmat", "modes"}
    bad = []
    files = [p for p in (ROOT / "src" / "fricjam").rglob("*.py") if p.name not in ("records.py", "ncio.py")]
    for path in files + sorted((ROOT / "benchmarks").glob("*.py")):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            bad += [f"{path.name}: imports {n}" for n in names if n.split(".")[0] == "netCDF4"]
        for name, call in _calls(tree):
            if name in ("open_checked", "_read_nc4", "open_dataset", "load_dataset"):
                bad.append(f"{path.name}:{call.lineno}: {name}")
            args = call.args[1:2] + [k.value for k in call.keywords if k.arg == "kind"]
            kind = {a.value for a in args if isinstance(a, ast.Constant)} & kinds
            # the command line writes the records fricjam.store.records built, under their kind
            if kind and name in ("open_dataset_checked", "read_attrs") or (
                    kind and name == "write_atomic" and path.parent.name != "cli"):
                bad.append(f"{path.name}:{call.lineno}: {name} of a {kind} file")
    assert bad == []
