"""fricjam.peers.importers: a packing made elsewhere comes in as a fricjam packing (round trip to
the bit, the same classification and matrix), every bad-file case is named with its line,
unbalanced forces are measured and flagged; the usage page's example runs."""
import re
from pathlib import Path

import numpy as np
import pytest

from fricjam.cli import main
from fricjam.peers.importers import read
from fricjam.peers.importers.contacts_csv import write
from fricjam.store.ncio import FileFormatError
from fricjam.store.records import read_classes, read_dynmat, read_packing

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
PACKING = DATA / "packing_N64_mu0.1_p1e-4_seed1.nc"
EXAMPLE = DATA / "contacts_N64.csv"


@pytest.fixture(scope="module")
def original():
    return read_packing(str(PACKING))


def test_round_trip_is_the_same_packing(original, tmp_path):
    f = tmp_path / "pk.csv"
    write(original, str(f))
    back = read("contacts-csv", str(f), mu=0.1)
    for k in ("x", "y", "radius", "contact_i", "contact_j", "f_n", "f_t"):
        assert np.array_equal(getattr(back, k), getattr(original, k)), k
    assert back.box_length == original.box_length
    np.testing.assert_allclose(back.delta, original.delta, rtol=0, atol=1e-15)
    a = back.attrs
    assert a["source_format"] == "contacts-csv" and a["converged"] == 1 and "import_warning" not in a
    assert a["p_measured"] == pytest.approx(float(original.attrs["p_measured"]), rel=1e-9)
    assert a["force_imbalance"] < 1e-6 and a["coulomb_violations"] == 0


def test_the_example_file_is_the_stored_packing(original):
    assert EXAMPLE.read_text() == _written(original)


def _written(pk):
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        write(pk, f"{d}/x.csv")
        return Path(f"{d}/x.csv").read_text()


def test_imported_packing_runs_through_classify_dynmat_dos(tmp_path):
    """The example file imported and analysed by the command line gives the classification
    and the matrix of the packing it was written from."""
    f = {k: str(tmp_path / f"{k}.nc") for k in ("pk", "cl", "D", "modes", "cl0", "D0")}
    assert main(["import", "--format", "contacts-csv", str(EXAMPLE), "--mu", "0.1", "--out", f["pk"]]) == 0
    assert main(["classify", f["pk"], "--out", f["cl"]]) == 0
    assert main(["dynmat", f["pk"], "--classes", f["cl"], "--treatment", "slip", "--out", f["D"]]) == 0
    assert main(["dos", f["D"], "--bandwidth", "0.1", "--out", f["modes"]]) == 0
    assert main(["classify", str(PACKING), "--out", f["cl0"]]) == 0
    assert main(["dynmat", str(PACKING), "--classes", f["cl0"], "--treatment", "slip", "--out", f["D0"]]) == 0
    a, b = read_classes(f["cl"]).attrs, read_classes(f["cl0"]).attrs
    assert [a[k] for k in ("z", "n_m", "dz", "n_nonrattlers")] == [b[k] for k in ("z", "n_m", "dz", "n_nonrattlers")]
    assert (read_dynmat(f["D"]).D != read_dynmat(f["D0"]).D).nnz == 0


def test_contacts_given_j_before_i_are_the_same(original, tmp_path):
    text = _written(original)
    head, rows = text.split("i,j,f_n,f_t\n")
    swapped = "\n".join(",".join([r.split(",")[1], r.split(",")[0]] + r.split(",")[2:])
                        for r in rows.strip().splitlines())
    f = tmp_path / "swapped.csv"
    f.write_text(head + "i,j,f_n,f_t\n" + swapped + "\n")
    back = read("contacts-csv", str(f), mu=0.1)
    for k in ("contact_i", "contact_j", "f_n", "f_t"):
        assert np.array_equal(getattr(back, k), getattr(original, k)), k


def _edit(text, old, new):
    assert old in text
    return text.replace(old, new, 1)


BAD = {
    "missing column": (lambda t: _edit(t, "x,y,radius", "x,y"), r"line 7: \[particles\] header 'x,y' must be 'x,y,radius' \(missing radius\)"),
    "not a number": (lambda t: _edit(t, "\n0,", "\nzero,"), r"line \d+: i = 'zero' is not a number"),
    "non-periodic box": (lambda t: _edit(t, "boundary,periodic", "boundary,walls"), r"line 5: boundary = 'walls'"),
    "box smaller than the positions": (lambda t: _edit(t, "length,8.01447120235919", "length,7.0"), r"line \d+: x = .* is outside the box \[0, 7.0\)"),
    "no such particle": (lambda t: _edit(t, "\n0,", "\n64,"), r"line \d+: contact \(64, \d+\) needs two different particles among 0 .. 63"),
    "a contact twice": (lambda t: t + t.split("i,j,f_n,f_t\n")[1].splitlines()[0] + "\n", r"line \d+: contact \(\d+, \d+\) is listed twice"),
    "no overlap": (lambda t: _edit(t, "\n0.6723687769477629,", "\n0.9723687769477629,"), r"does not overlap"),
    "no contacts section": (lambda t: t.split("[contacts]")[0], r"no \[contacts\] section"),
    "f_n not positive": (lambda t: re.sub(r"\n(\d+),(\d+),([^,]+),", r"\n\1,\2,-\3,", t, count=1), r"line \d+: f_n = -.* must be > 0"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_a_bad_file_is_named_with_its_line_and_nothing_is_written(original, tmp_path, case, capsys):
    edit, message = BAD[case]
    f = tmp_path / "bad.csv"
    f.write_text(edit(_written(original)))
    with pytest.raises(FileFormatError, match=message):
        read("contacts-csv", str(f), mu=0.1)
    out = tmp_path / "out.nc"
    assert main(["import", "--format", "contacts-csv", str(f), "--mu", "0.1", "--out", str(out)]) == 2
    assert str(f) in capsys.readouterr().err and not out.exists()


def test_forces_that_do_not_balance_are_measured_and_flagged(original, tmp_path):
    f_n = original.f_n.copy()
    f_n[0] *= 1.5
    pk = read_packing(str(PACKING))
    pk.f_n = f_n
    f = tmp_path / "unbalanced.csv"
    write(pk, str(f))
    back = read("contacts-csv", str(f), mu=0.1)
    assert back.attrs["force_imbalance"] > 0.1 and "do not balance" in back.attrs["import_warning"]
    assert back.attrs["coulomb_violations"] == 0


def test_usage_page_example_runs(capsys, monkeypatch):
    """docs/usage.md's Python example, as a user would paste it (from the repository root)."""
    text = (ROOT / "docs" / "usage.md").read_text()
    code = text.split("## Scripting fricjam without Snakemake")[1].split("```python\n")[1].split("```")[0]
    monkeypatch.chdir(ROOT)
    exec(compile(code, "docs/usage.md", "exec"), {})
    out = capsys.readouterr().out
    # the numbers of `fricjam classify` with its defaults (test_imported_packing_runs...)
    assert "z = 3.935, n_m = 0.484, dz = 0.452" in out and re.search(r"w\* = 0\.\d{3}", out)


# ------------------------------------------------------------------------------ LAMMPS
def test_lammps_data_file_comes_in_without_history(original, tmp_path, capsys):
    """A LAMMPS data file (lammps_peer.write_data, no LAMMPS needed) has positions and radii
    but no pair history: the contacts and f_n come back (from the overlaps), f_t is unknown,
    and what needs it is refused by name while the elastic matrix is the original's."""
    from fricjam.peers.lammps_peer import write_data

    data = tmp_path / "pk.data"
    z = np.zeros(original.n)
    write_data(str(data), original.x, original.y, original.radius, original.box_length, z, z, z)
    pk = read("lammps-data", str(data), mu=0.1)
    for k in ("x", "y", "radius", "contact_i", "contact_j"):
        assert np.array_equal(getattr(pk, k), getattr(original, k)), k
    np.testing.assert_allclose(pk.f_n, original.f_n, rtol=1e-9)
    assert np.isnan(pk.f_t).all() and pk.attrs["tangential_history"] == "absent"
    assert np.isnan(pk.attrs["torque_imbalance"]) and "normal forces alone" in pk.attrs["import_warning"]
    f = {k: str(tmp_path / f"{k}.nc") for k in ("pk", "cl", "D", "D0", "slip")}
    assert main(["import", "--format", "lammps-data", str(data), "--mu", "0.1", "--out", f["pk"]]) == 0
    assert main(["classify", f["pk"], "--out", f["cl"]]) == 2
    assert main(["dynmat", f["pk"], "--treatment", "slip", "--out", f["slip"]]) == 2
    err = capsys.readouterr().err
    assert "mobilization m, n_m and dz cannot be computed" in err and "slip matrix" in err
    assert main(["dynmat", f["pk"], "--treatment", "elastic", "--out", f["D"]]) == 0
    assert main(["dynmat", str(PACKING), "--treatment", "elastic", "--out", f["D0"]]) == 0
    a, b = read_dynmat(f["D"]).D, read_dynmat(f["D0"]).D
    assert abs(a - b).max() <= 1e-9 * abs(b).max()


@pytest.mark.parametrize("edit,message", [
    (lambda t: t.replace("0.0 8.01447120235919 ylo yhi", "0.0 9.0 ylo yhi"), "is not a square"),
    (lambda t: t.replace("Atoms # sphere", "Atoms # atomic"), "must be atom_style sphere"),
    (lambda t: t.replace("64 atoms", "65 atoms"), "65 atoms declared, 64 in 'Atoms'"),
    (lambda t: t.replace("\n3 1 ", "\n3 1 x"), r"line \d+: atom: .* are not numbers"),
])
def test_a_bad_lammps_data_file_is_named(original, tmp_path, edit, message):
    from fricjam.peers.lammps_peer import write_data

    data = tmp_path / "pk.data"
    z = np.zeros(original.n)
    write_data(str(data), original.x, original.y, original.radius, original.box_length, z, z, z)
    data.write_text(edit(data.read_text()))
    with pytest.raises(FileFormatError, match=message):
        read("lammps-data", str(data), mu=0.1)


def _lammps():
    lp = pytest.importorskip("fricjam.peers.lammps_peer")
    try:
        lp.open_lammps().close()
    except (ImportError, OSError) as exc:
        pytest.skip(f'LAMMPS is an optional extra (pip install -e ".[lammps]"): {exc}')
    return lp


def _dumps(lmp, folder):
    for line in ["compute pl all pair/local dist force p1 p2 p3 p4",
                 "compute pa all property/local patom1 patom2",
                 f"dump pairs all local 1 {folder}/pairs.dump c_pa[1] c_pa[2] c_pl[1] c_pl[2] c_pl[3] c_pl[4]",
                 "dump_modify pairs format float %.17g",
                 f"dump atoms all custom 1 {folder}/atoms.dump id x y radius fx fy tqz",
                 "dump_modify atoms format float %.17g sort id", "run 0"]:
        lmp.command(line)


@pytest.fixture(scope="module")
def lammps_made(tmp_path_factory):
    """A 64-disc packing made by LAMMPS alone from tests/lammps/pack.in, about a second."""
    lp = _lammps()
    d = tmp_path_factory.mktemp("lammps_made")
    L = np.sqrt(64 * np.pi * np.mean((0.4 + 0.2 * np.random.default_rng(0).random(100000)) ** 2) / 0.86)
    lmp = lp.open_lammps()
    try:
        for k, v in dict(N=64, seed=1, L0=12.0, L=float(L)).items():
            lmp.command(f"variable {k} equal {v!r}")
        import os
        here = os.getcwd()
        os.chdir(d)  # the script's dumps go to the working folder
        try:
            lmp.file(str(ROOT / "tests" / "lammps" / "pack.in"))
        finally:
            os.chdir(here)
    finally:
        lmp.close()
    return d


@pytest.mark.lammps
def test_forces_from_the_pairs_dump_are_lammps_forces(lammps_made):
    """fricjam's f_t = -(p1, p2) . t: the per-disc forces and torques rebuilt from the
    imported contacts (fricjam.peers.importers.contact_sums, the sums its balance is measured by)
    equal LAMMPS's own (the atoms dump's fx, fy, tqz), to rounding."""
    from fricjam.peers.importers import contact_sums

    pk = read("lammps-dump", str(lammps_made / "atoms.dump"), mu=0.3, pairs=str(lammps_made / "pairs.dump"))
    rows = (lammps_made / "atoms.dump").read_text().split("ITEM: ATOMS")[-1].splitlines()[1:]
    fx, fy, tz = np.array([[float(v) for v in r.split()[4:7]] for r in rows]).T
    ours = contact_sums(pk.x, pk.y, pk.radius, pk.box_length, pk.contact_i, pk.contact_j, pk.f_n, pk.f_t)
    scale = pk.f_n.max()
    for got, lammps in zip(ours[:3], (fx, fy, tz)):
        np.testing.assert_allclose(got, lammps, rtol=0, atol=1e-12 * scale)
    assert pk.attrs["force_imbalance"] < 1e-6 and pk.attrs["tangential_history"] == "from the pairs dump"
    assert np.any(np.abs(pk.f_t) > 1e-3 * pk.f_n)  # a frictional packing: tangential forces carried


@pytest.mark.lammps
def test_a_lammps_made_packing_is_classified_and_its_slip_dos_drawn(lammps_made, tmp_path):
    f = {k: str(tmp_path / f"{k}.nc") for k in ("pk", "cl", "D", "modes")}
    assert main(["import", "--format", "lammps-dump", str(lammps_made / "atoms.dump"), "--pairs",
                 str(lammps_made / "pairs.dump"), "--mu", "0.3", "--out", f["pk"]]) == 0
    assert main(["classify", f["pk"], "--out", f["cl"]]) == 0
    assert main(["dynmat", f["pk"], "--classes", f["cl"], "--treatment", "slip", "--out", f["D"]]) == 0
    assert main(["dos", f["D"], "--bandwidth", "0.1", "--out", f["modes"]]) == 0
    c = read_classes(f["cl"]).attrs
    assert 3.0 < c["z"] < 4.6 and 0 <= c["n_m"] < 1 and c["dz"] > -1e-9
    from fricjam.store.records import read_modes

    m = read_modes(f["modes"])
    assert m.count_below[-1] > 0 and m.attrs["n_negative"] >= 0
    png = tmp_path / "slip_dos.png"
    assert main(["figure", "fig_dos", "--modes", f["modes"], "--out", str(png)]) == 0
    assert png.stat().st_size > 5000


@pytest.mark.lammps
def test_round_trip_through_lammps(original, tmp_path):
    """A fricjam packing through LAMMPS and back: write_data, LAMMPS's forces of it with
    gran/hertz/history (run 0: a step would move the discs, since LAMMPS starts every contact
    at f_t = 0 and so the packing out of balance, max |F| 0.2 <f_n>), the dumps imported. The
    geometry, the contacts, f_n and so z, the rattlers and the elastic spectrum come back; the
    tangential forces cannot (a LAMMPS data file carries no pair history), so n_m does not
    (0 after the trip, 0.48 before)."""
    lp = _lammps()
    z = np.zeros(original.n)
    data = tmp_path / "pk.data"
    lp.write_data(str(data), original.x, original.y, original.radius, original.box_length, z, z, z)
    lmp = lp.open_lammps()
    try:
        for line in ["units lj", "dimension 2", "boundary p p p", "atom_style sphere", "atom_modify map array",
                     "comm_modify vel yes", "newton off", f"read_data {data}", "neighbor 0.3 bin",
                     "neigh_modify delay 0 every 1 check yes", *lp.pair_styles(0.1)["gran/hertz/history"],
                     "fix 1 all nve/sphere disc", "fix 2 all enforce2d",
                     f"timestep {float(original.attrs['dt'])!r}", "run 0"]:
            lmp.command(line)
        _dumps(lmp, tmp_path)
    finally:
        lmp.close()
    back = read("lammps-dump", str(tmp_path / "atoms.dump"), mu=0.1, pairs=str(tmp_path / "pairs.dump"))
    assert np.array_equal(back.contact_i, original.contact_i) and np.array_equal(back.contact_j, original.contact_j)
    np.testing.assert_allclose(back.x, original.x, rtol=0, atol=1e-12)
    np.testing.assert_allclose(back.f_n, original.f_n, rtol=1e-9)
    assert np.abs(back.f_t).max() == 0
    f = {k: str(tmp_path / f"{k}.nc") for k in ("pk", "cl", "cl0", "D", "D0")}
    from fricjam.store.ncio import write_atomic
    from fricjam.store.records import packing_record

    write_atomic(packing_record(back), f["pk"], kind="packing")
    assert main(["classify", f["pk"], "--out", f["cl"]]) == 0
    assert main(["classify", str(PACKING), "--out", f["cl0"]]) == 0
    a, b = read_classes(f["cl"]), read_classes(f["cl0"])
    assert a.attrs["z"] == b.attrs["z"] and np.array_equal(a.rattler, b.rattler)
    assert a.attrs["n_m"] == 0 and b.attrs["n_m"] > 0.4
    from fricjam.spectrum.eigen import spectrum

    for t, path in (("D", f["pk"]), ("D0", str(PACKING))):
        assert main(["dynmat", path, "--treatment", "elastic", "--out", f[t]]) == 0
    la, lb = (spectrum(read_dynmat(f[t]).D)["omega2"] for t in ("D", "D0"))
    np.testing.assert_allclose(la, lb, rtol=0, atol=1e-9 * lb.max())


def _write_dumps(pk, folder, f_t_sign=-1.0):
    """An atoms dump and a pairs dump of a fricjam packing, by hand, in the layout of
    docs/usage.md (p1, p2 = the tangential force vector on i, so f_t = -(p1, p2) . t)."""
    from fricjam.store.contactset import separations

    L = float(pk.box_length)
    x, y, R = pk.x.tolist(), pk.y.tolist(), pk.radius.tolist()
    head = ["ITEM: TIMESTEP", "0", "ITEM: NUMBER OF ATOMS", str(pk.n), "ITEM: BOX BOUNDS pp pp pp",
            f"0 {L!r}", f"0 {L!r}", "-0.5 0.5"]
    atoms = head + ["ITEM: ATOMS id x y radius"] + [
        f"{k + 1} {x[k]!r} {y[k]!r} {R[k]!r}" for k in range(pk.n)]
    i, j = pk.contact_i, pk.contact_j
    dx, dy, r = separations(pk.x, pk.y, i, j, L)
    tx, ty = -dy / r, dx / r
    p1, p2 = (f_t_sign * pk.f_t * tx).tolist(), (f_t_sign * pk.f_t * ty).tolist()
    r, f_n = r.tolist(), pk.f_n.tolist()
    pairs = head[:2] + ["ITEM: NUMBER OF ENTRIES", str(i.size)] + head[4:] + [
        "ITEM: ENTRIES c_pa[1] c_pa[2] c_pl[1] c_pl[2] c_pl[3] c_pl[4]"] + [
        f"{i[k] + 1} {j[k] + 1} {r[k]!r} {f_n[k]!r} {p1[k]!r} {p2[k]!r}" for k in range(i.size)]
    (folder / "atoms.dump").write_text("\n".join(atoms) + "\n")
    (folder / "pairs.dump").write_text("\n".join(pairs) + "\n")
    return folder / "atoms.dump", folder / "pairs.dump"


def test_lammps_dumps_written_by_hand_are_the_packing(original, tmp_path):
    a, p = _write_dumps(original, tmp_path)
    back = read("lammps-dump", str(a), mu=0.1, pairs=str(p))
    for k in ("x", "y", "radius", "contact_i", "contact_j", "f_n"):
        assert np.array_equal(getattr(back, k), getattr(original, k)), k
    np.testing.assert_allclose(back.f_t, original.f_t, rtol=1e-12, atol=1e-20)


@pytest.mark.parametrize("case,edit,message", [
    ("atoms columns", lambda a, p: (a.replace("ITEM: ATOMS id x y radius", "ITEM: ATOMS id x y"), p),
     r"lack radius"),
    ("not a dump", lambda a, p: (a.replace("ITEM: TIMESTEP", "TIMESTEP"), p), r"not a LAMMPS dump"),
    ("pairs of another step", lambda a, p: (a, p.replace("\n1 ", "\n1 ", 1).replace(" 0.9", " 0.7", 1)),
     r"not of the atoms dump's configuration"),
    ("unknown atom", lambda a, p: (a, p.replace("\n1 ", "\n999 ", 1)), r"atom id 999 of a pair is not in the atoms dump"),
    ("pairs columns", lambda a, p: (a, p.replace("c_pl[3] c_pl[4]", "").replace(
        "ITEM: ENTRIES c_pa[1] c_pa[2] c_pl[1] c_pl[2] ", "ITEM: ENTRIES c_pa[1] c_pa[2] c_pl[1] c_pl[2]")),
     r"needs the columns patom1 patom2 dist force p1 p2"),
])
def test_a_bad_lammps_dump_is_named(original, tmp_path, case, edit, message):
    a, p = _write_dumps(original, tmp_path)
    ta, tp = edit(a.read_text(), p.read_text())
    a.write_text(ta)
    p.write_text(tp)
    with pytest.raises(FileFormatError, match=message):
        read("lammps-dump", str(a), mu=0.1, pairs=str(p))
