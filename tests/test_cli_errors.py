"""Every bad input of issue #38's table is refused by the command line before any work: one
``fricjam CMD: error: ...`` line naming the file (and line) or the parameter, the documented
exit code (fricjam.cli: 2 bad input, 3 unconverged), no traceback and no output file; an
unconverged packing is written by ``pack`` with a warning and exit 3, refused by ``classify``."""
import re
from pathlib import Path

import numpy as np
import pytest

from fricjam.cli import BAD_INPUT, UNCONVERGED, main, negative_values_joined
from fricjam.store.records import read_packing
from test_importers import _write_dumps

ROOT = Path(__file__).resolve().parents[1]
PACKING = ROOT / "tests" / "data" / "packing_N64_mu0.1_p1e-4_seed1.nc"
EXAMPLE = ROOT / "tests" / "data" / "contacts_N64.csv"


def run(argv, capsys):
    """(exit code, stderr) of the command line, argparse's own exits included."""
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:
        code = exc.code
    return code, capsys.readouterr().err


def csv(tmp_path, particles, contacts, length):
    f = tmp_path / "in.csv"
    f.write_text("\n".join(["# fricjam contacts-csv 1", "[box]", f"length,{length}", "[particles]", "x,y,radius",
                            *particles, "[contacts]", "i,j,f_n,f_t", *contacts]) + "\n")
    return f


def lammps_data(tmp_path, n):
    from fricjam.peers.lammps_peer import write_data

    pk = read_packing(str(PACKING))
    f, z = tmp_path / "in.data", np.zeros(n)
    write_data(str(f), pk.x[:n], pk.y[:n], pk.radius[:n], pk.box_length, z, z, z)
    return f


def dumps(tmp_path):
    return _write_dumps(read_packing(str(PACKING)), tmp_path)


def truncated(path, share=0.6):
    text = path.read_text()
    path.write_text(text[:int(share * len(text))])
    return path


def one_value_less(path, after):
    lines = path.read_text().splitlines()
    k = lines.index(next(l for l in lines if l.startswith(after))) + 3
    lines[k] = " ".join(lines[k].split()[:-1])
    path.write_text("\n".join(lines) + "\n")
    return path


def nan_force(path):
    lines = path.read_text().splitlines()
    f = lines[-1].split()
    lines[-1] = " ".join(f[:3] + ["nan"] + f[4:])
    path.write_text("\n".join(lines) + "\n")
    return path


def dynmat_file(tmp_path, capsys):
    d = tmp_path / "D.nc"
    assert run(["dynmat", PACKING, "--treatment", "slip", "--out", d], capsys)[0] == 0
    return d


def classes_file(tmp_path, capsys):
    cl = tmp_path / "cl.nc"
    if not cl.exists():
        assert run(["classify", PACKING, "--out", cl], capsys)[0] == 0
    return cl


def modes_file(tmp_path, capsys):
    m = tmp_path / "modes.nc"
    if not m.exists():
        d = tmp_path / "D.nc"
        assert run(["dynmat", PACKING, "--classes", classes_file(tmp_path, capsys), "--treatment", "slip",
                    "--out", d], capsys)[0] == 0
        assert run(["dos", d, "--vectors", "3", "--out", m], capsys)[0] == 0
    return m


def _other_packing(tmp_path, capsys):
    pk = tmp_path / "other_pk.nc"
    if not pk.exists():
        assert run(["pack", "--n", "64", "--mu", "0.1", "--p", "1e-4", "--seed", "2", "--out", pk], capsys)[0] == 0
    return pk


def other_classes(tmp_path, capsys):
    cl = tmp_path / "other.nc"
    assert run(["classify", _other_packing(tmp_path, capsys), "--out", cl], capsys)[0] == 0
    return cl


def other_modes(tmp_path, capsys):
    pk, d, m = _other_packing(tmp_path, capsys), tmp_path / "oD.nc", tmp_path / "other_modes.nc"
    assert run(["dynmat", pk, "--treatment", "slip", "--out", d], capsys)[0] == 0
    assert run(["dos", d, "--vectors", "3", "--out", m], capsys)[0] == 0
    return m


IMPORT = ["import", "--mu", "0.1"]
CASES = {
    # case: (argv from tmp_path and capsys, exit code, regex the one error line must match)
    "pack under a contact law that does not exist": (
        lambda t, c: ["pack", "--n", "16", "--mu", "0.3", "--p", "1e-4", "--seed", "0", "--law", "cubic"],
        BAD_INPUT, r"argument --law: invalid choice: 'cubic'"),
    "contacts-csv with 1 disc": (
        lambda t, c: IMPORT + ["--format", "contacts-csv", csv(t, ["1.0,1.0,0.5"], [], 4.0)],
        BAD_INPUT, r"in\.csv: 1 disc: a contact network needs at least 3"),
    "contacts-csv with 2 discs": (
        lambda t, c: IMPORT + ["--format", "contacts-csv", csv(t, ["1.0,1.0,0.5", "1.9,1.0,0.5"],
                                                               ["0,1,1e-3,0"], 4.0)],
        BAD_INPUT, r"in\.csv: 2 discs: a contact network needs at least 3"),
    "contacts-csv where every disc is a rattler": (
        lambda t, c: IMPORT + ["--format", "contacts-csv", csv(
            t, ["1.0,1.0,0.5", "1.9,1.0,0.5", "5.0,5.0,0.5", "7.0,7.0,0.5"], ["0,1,1e-3,0"], 9.0)],
        BAD_INPUT, r"in\.csv: no contact network: all 4 discs are rattlers"),
    "lammps-data with 1 disc": (
        lambda t, c: IMPORT + ["--format", "lammps-data", lammps_data(t, 1)],
        BAD_INPUT, r"in\.data: 1 disc: a contact network needs at least 3"),
    "lammps-data atom line with 6 values": (
        lambda t, c: IMPORT + ["--format", "lammps-data", one_value_less(lammps_data(t, 64), "Atoms")],
        BAD_INPUT, r"in\.data, line \d+: an atom_style sphere line has 7 values .*, got 6$"),
    "truncated atoms dump": (
        lambda t, c: IMPORT + ["--format", "lammps-dump", truncated(dumps(t)[0])],
        BAD_INPUT, r"atoms\.dump(, line \d+)?: .*(truncated)"),
    "truncated pairs dump": (
        lambda t, c: IMPORT + ["--format", "lammps-dump", dumps(t)[0], "--pairs", truncated(t / "pairs.dump")],
        BAD_INPUT, r"pairs\.dump(, line \d+)?: .*(truncated)"),
    "pairs dump with a force that is not finite": (
        lambda t, c: IMPORT + ["--format", "lammps-dump", dumps(t)[0], "--pairs", nan_force(t / "pairs.dump")],
        BAD_INPUT, r"pairs\.dump, line \d+: .* not finite"),
    "a netCDF file as contacts-csv": (
        lambda t, c: IMPORT + ["--format", "contacts-csv", PACKING],
        BAD_INPUT, r"packing_N64\S*\.nc: is an HDF5 / netCDF-4 file, not a contacts-csv text file"),
    "pack --p -1e-4": (
        lambda t, c: ["pack", "--n", "24", "--mu", "0.3", "--p", "-1e-4", "--seed", "1"],
        BAD_INPUT, r"parameter 'p' = -0\.0001 must be finite and > 0"),
    "pack --out x.txt": (
        lambda t, c: ["pack", "--n", "24", "--mu", "0.3", "--p", "1e-4", "--seed", "1", "--out", t / "x.txt"],
        BAD_INPUT, r"parameter 'out' = '\S*x\.txt': the output is a netCDF file, its name must end in \.nc"),
    "dos --vectors 10000 at N = 64": (
        lambda t, c: ["dos", dynmat_file(t, c), "--vectors", "10000"],
        BAD_INPUT, r"parameter 'vectors' = 10000: \S*D\.nc has \d+ degrees of freedom, so at most \d+"),
    # issue #51, the inputs that must be refused (each printed a traceback or went on before)
    "pack --mu nan (a number that is not finite)": (
        lambda t, c: ["pack", "--n", "24", "--mu", "nan", "--p", "1e-4", "--seed", "1"],
        BAD_INPUT, r"parameter 'mu' = nan is not a finite number"),
    "pack --p inf": (
        lambda t, c: ["pack", "--n", "24", "--mu", "0.3", "--p", "inf", "--seed", "1"],
        BAD_INPUT, r"parameter 'p' = inf is not a finite number"),
    "pack --n 5, below the config's minimum 8": (
        lambda t, c: ["pack", "--n", "5", "--mu", "0.3", "--p", "1e-4", "--seed", "1"],
        BAD_INPUT, r"parameter 'n' = 5 must be an integer >= 8 \(the config's minimum"),
    "figure fig_dos --out x.xyz (no such figure format)": (
        lambda t, c: ["figure", "fig_dos", "--modes", modes_file(t, c), "--out", t / "x.xyz"],
        BAD_INPUT, r"parameter 'out' = '\S*x\.xyz': a figure file ends in one of \.pdf, \.png"),
    "figure fig4 with another packing's classes": (
        lambda t, c: ["figure", "fig4", "--packing", PACKING, "--classes", other_classes(t, c),
                      "--modes", modes_file(t, c), "--out", t / "f.png"],
        BAD_INPUT, r"'classes' = '\S*other\.nc' and 'packing' = '\S*\.nc' come from different packings \(seed 2 against 1"),
    "figure fig4 with another packing's modes": (
        lambda t, c: ["figure", "fig4", "--packing", PACKING, "--classes", classes_file(t, c),
                      "--modes", other_modes(t, c), "--out", t / "f.png"],
        BAD_INPUT, r"'modes' = '\S*other_modes\.nc' and 'packing' = '\S*\.nc' come from different packings"),
    "dynmat --eps-f against the classes file's": (
        lambda t, c: ["dynmat", PACKING, "--classes", classes_file(t, c), "--eps-f", "0.001", "--treatment", "slip"],
        BAD_INPUT, r"parameter 'eps_f' = 0\.001 differs from \S*cl\.nc's \(1e-05\)$"),
    "report claims --beside a page that is not there": (
        lambda t, c: ["report", "claims", "--file", t, "--beside", t / "nope.md", "--out", t / "out.md"],
        BAD_INPUT, r"parameter 'beside' = '\S*nope\.md': no such file"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_bad_input_refused_by_name(case, tmp_path, capsys):
    make, code, pattern = CASES[case]
    argv = make(tmp_path, capsys)
    out = tmp_path / "out.nc"
    if "--out" not in argv:
        argv += ["--out", out]
    got, err = run(argv, capsys)
    assert got == code, err
    assert "Traceback" not in err
    lines = [l for l in err.splitlines() if "error:" in l]
    assert len(lines) == 1 and lines[0].startswith(f"fricjam {argv[0]}: error: "), err
    assert re.search(pattern, lines[0]), lines[0]
    assert not out.exists() and not (tmp_path / "x.txt").exists()
    assert not list(tmp_path.glob(".*tmp-*"))


def test_unconverged_packing_written_with_warning_exit_3_then_refused(tmp_path, capsys):
    """pack --max-steps 100: the packing is written flagged (the study keeps it), the warning
    names its residuals, the exit code is 3; --allow-unconverged makes it 0. classify refuses
    the file with an error line and exit 3, writes nothing; allowed, it warns and goes on."""
    pk = tmp_path / "pk.nc"
    argv = ["pack", "--n", "24", "--mu", "0.3", "--p", "1e-4", "--seed", "1", "--max-steps", "100",
            "--out", pk]
    code, err = run(argv, capsys)
    assert code == UNCONVERGED and pk.exists() and "Traceback" not in err
    warn = [l for l in err.splitlines() if "warning:" in l]
    assert len(warn) == 1 and re.search(r"^fricjam pack: warning: not converged \(max_steps, p/p_target = "
                                        r"[\d.e-]+, max\|F_i\|/<f_n> = ", warn[0]), err
    assert int(read_packing(str(pk)).attrs["converged"]) == 0
    assert run(argv + ["--allow-unconverged"], capsys)[0] == 0
    cl = tmp_path / "cl.nc"
    code, err = run(["classify", pk, "--out", cl], capsys)
    assert code == UNCONVERGED and not cl.exists() and "Traceback" not in err
    assert re.search(r"^fricjam classify: error: \S*pk\.nc: packing is not converged \(max_steps", err), err
    code, err = run(["classify", pk, "--allow-unconverged", "--out", cl], capsys)
    assert code == 0 and cl.exists() and "fricjam classify: warning: " in err


@pytest.mark.parametrize("argv,joined", [
    (["pack", "--p", "-1e-4"], ["pack", "--p=-1e-4"]),
    (["pack", "--p", "1e-4", "--mu", "-0.1"], ["pack", "--p", "1e-4", "--mu=-0.1"]),
    (["pack", "--allow-unconverged", "--p", "-2"], ["pack", "--allow-unconverged", "--p=-2"]),
    (["dos", "D.nc", "-h"], ["dos", "D.nc", "-h"]),
])
def test_negative_values_are_values(argv, joined):
    assert negative_values_joined(argv) == joined


def test_every_option_has_help(capsys):
    """Every option of every subcommand says what it is (the --help a newcomer reads)."""
    from fricjam.cli import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    for name, p in sub.choices.items():
        for act in p._actions:
            if act.option_strings and act.dest != "help":
                assert act.help, f"fricjam {name} {act.option_strings[0]} has no help text"


def test_progress_on_a_terminal_or_when_asked(tmp_path, capsys, monkeypatch):
    """pack's progress lines appear with --progress on and not in a log (no terminal, auto);
    the closing line appears either way."""
    import fricjam.cli.pack as cli_pack

    monkeypatch.setattr(cli_pack, "PROGRESS_SECONDS", 0.0)
    argv = ["pack", "--n", "24", "--mu", "0.3", "--p", "1e-4", "--seed", "2", "--out", tmp_path / "pk.nc"]
    code, err = run(argv + ["--progress", "on"], capsys)
    assert code == 0 and re.search(r"^step +\d+ +p/p_t ", err, re.M) and "converged: N=24" in err
    code, err = run(argv, capsys)
    assert code == 0 and not re.search(r"^step ", err, re.M) and "converged: N=24" in err


# ------------------------------------------------------------------------------ issue #51
@pytest.mark.parametrize("how", ["the same path", "a relative path", "a symbolic link", "a hard link"])
def test_an_output_never_replaces_its_input(how, tmp_path, capsys, monkeypatch):
    """classify pk.nc --out pk.nc (or the same file by another name) exits 2 before any work,
    naming both, and pk.nc is unchanged to the byte."""
    import os
    import shutil

    pk = tmp_path / "pk.nc"
    shutil.copy(PACKING, pk)
    before = pk.read_bytes()
    monkeypatch.chdir(tmp_path)
    out = {"the same path": pk, "a relative path": "./sub/../pk.nc", "a symbolic link": tmp_path / "link.nc",
           "a hard link": tmp_path / "hard.nc"}[how]
    (tmp_path / "sub").mkdir()
    if how == "a symbolic link":
        os.symlink(pk, out)
    if how == "a hard link":
        os.link(pk, out)
    code, err = run(["classify", pk, "--out", out], capsys)
    assert code == BAD_INPUT and "Traceback" not in err
    assert re.search(r"^fricjam classify: error: parameter 'out' = .* is the input 'packing' = .*: an output "
                     r"never replaces an input", err), err
    assert pk.read_bytes() == before


def test_dynmat_and_dos_refuse_their_inputs_as_outputs(tmp_path, capsys):
    cl = classes_file(tmp_path, capsys)
    before = cl.read_bytes()
    code, err = run(["dynmat", PACKING, "--classes", cl, "--treatment", "slip", "--out", cl], capsys)
    assert code == BAD_INPUT and "is the input 'classes'" in err and cl.read_bytes() == before
    d = tmp_path / "D.nc"
    assert run(["dynmat", PACKING, "--classes", cl, "--treatment", "slip", "--out", d], capsys)[0] == 0
    before = d.read_bytes()
    code, err = run(["dos", d, "--out", d], capsys)
    assert code == BAD_INPUT and "is the input 'matrix'" in err and d.read_bytes() == before


def test_a_failed_write_is_one_line_naming_the_file(tmp_path, capsys, monkeypatch):
    """A disk that fills during the write (netCDF's "HDF error"): one error line naming the
    output, exit 2, no file and no temporary left."""
    import fricjam.store.ncio as ncio

    def full(*_a, **_k):
        raise RuntimeError("NetCDF: HDF error")

    monkeypatch.setattr(ncio, "_write_nc4", full)
    out = tmp_path / "cl.nc"
    code, err = run(["classify", PACKING, "--out", out], capsys)
    assert code == BAD_INPUT and "Traceback" not in err
    (line,) = [l for l in err.splitlines() if "error:" in l]
    assert re.search(r"^fricjam classify: error: cannot write '\S*cl\.nc' \(NetCDF: HDF error\)", line), line
    assert not out.exists() and not list(tmp_path.glob(".*tmp-*"))


@pytest.mark.slow
@pytest.mark.parametrize("sig,code", [("SIGINT", 130), ("SIGTERM", 143)])
def test_an_interrupt_is_one_line_and_leaves_nothing(sig, code, tmp_path):
    """A SIGINT (Ctrl-C) or SIGTERM 5 s into `fricjam pack --n 2000 --mu 0.3 --p 1e-6`: exit
    128 + the signal, one line, no traceback, no pk.nc (the writes are atomic)."""
    import os
    import signal
    import subprocess
    import sys
    import time

    pk = tmp_path / "pk.nc"
    proc = subprocess.Popen([sys.executable, "-m", "fricjam", "pack", "--n", "2000", "--mu", "0.3", "--p", "1e-6",
                             "--seed", "1", "--out", str(pk)], stderr=subprocess.PIPE, text=True,
                            env=dict(os.environ, PYTHONPATH=str(ROOT / "src")))
    time.sleep(5)
    assert proc.poll() is None, "the packing finished within 5 s: nothing to interrupt"
    proc.send_signal(getattr(signal, sig))
    err = proc.communicate(timeout=20)[1]
    assert proc.returncode == code, err
    assert "Traceback" not in err and not pk.exists() and not list(tmp_path.glob(".*tmp-*"))
    lines = [l for l in err.splitlines() if "interrupted" in l]
    assert lines == [f"fricjam pack: interrupted ({sig}): nothing written"], err


def test_a_large_box_says_what_it_does_and_its_kernel_calls_are_short(monkeypatch):
    """The overlap removal and the steps between two checks run in short kernel calls (so a
    Ctrl-C acts at once at any N), to the bit the same packing as in one call each."""
    import fricjam.packer.pack as P
    from fricjam.params import ContactParams

    one = P.prepare(64, 3, ContactParams(mu=0.3), 1e-4, progress=None)
    monkeypatch.setattr(P, "PARTICLE_STEPS_PER_CALL", 64 * 7)  # 7 steps a call
    monkeypatch.setattr(P, "OVERLAP_PAIRS_PER_CALL", 64 * 2)  # 2 sweeps a call
    split = P.prepare(64, 3, ContactParams(mu=0.3), 1e-4, progress=None)
    np.testing.assert_array_equal(one.x, split.x)
    np.testing.assert_array_equal(one.f_t, split.f_t)
    assert one.attrs["steps"] == split.attrs["steps"]
    import io

    said = io.StringIO()
    monkeypatch.setattr(P, "LARGE_N", 64)
    P.prepare(64, 3, ContactParams(mu=0.3), 1e-4, progress=said)
    assert said.getvalue().startswith("fricjam pack: N = 64: placing the discs and removing their initial overlaps")
