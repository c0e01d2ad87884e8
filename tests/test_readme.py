"""README's "First look" runs as written: its fricjam lines, in a fresh folder on a tiny
packing (N = 32 for the README's 256), each exits 0 and prints what its comment says; its
snakemake line is the one tests/test_workflow.py's study fixture runs (first_look_study)."""
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TINY_N = "32"


def first_look() -> list[list[str]]:
    """The commands between README's first-look markers, as argument lists (comments dropped)."""
    text = (ROOT / "README.md").read_text()
    block = text.split("<!-- first-look -->", 1)[1].split("<!-- /first-look -->", 1)[0]
    return [shlex.split(line.split("#", 1)[0]) for line in block.splitlines() if line.strip()]


def first_look_study() -> list[str]:
    """The arguments of the first look's snakemake line (after `snakemake`)."""
    (line,) = [c for c in first_look() if c[0] == "snakemake"]
    return line[1:]


def test_first_look_is_short_and_complete():
    cmds = first_look()
    assert len(cmds) <= 6
    assert [c[3] for c in cmds if c[0] == "python"] == ["pack", "classify", "dynmat", "dos"]
    assert first_look_study() == ["-j2", "--configfile", "tests/config.tiny.yaml"]


def test_first_look_fricjam_lines_run(tmp_path):
    env = dict(os.environ, PATH=os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", ""))
    said = []
    for cmd in first_look():
        if cmd[0] != "python":
            continue
        cmd = [sys.executable] + cmd[1:]
        if "--n" in cmd:
            cmd[cmd.index("--n") + 1] = TINY_N
        r = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, env=env)
        assert r.returncode == 0, r.stderr
        said.append(r.stderr)
    pack, classify, _, dos = said
    assert pack.splitlines()[-1].startswith("converged: N=32")
    assert re.search(r"z=\d\.\d{4} n_m=\d\.\d{4} dz=-?\d\.\d{4}", classify)
    assert re.search(r"w\* = \d\.\d{4} \+- [\d.na]+ \(counting\), (resolved|an upper limit|no estimate)", dos)
    assert "the default for N = 32" in dos
    assert {p.name for p in tmp_path.iterdir()} == {"scratch"}  # the first look writes into the folder it names
    assert {p.name for p in (tmp_path / "scratch").iterdir()} == {"pk.nc", "cl.nc", "D.nc", "modes.nc"}


def test_first_look_follows_the_install_alone():
    """README's first look says how to install without running the study, and its times stand
    beside the kernel speed they were measured at (benchmarks/first_look.py's record)."""
    text = (ROOT / "README.md").read_text().split("## First look", 1)[1].split("<!-- first-look -->", 1)[0]
    assert 'pip install -c requirements.lock -e ".[workflow]"' in text and "snakemake -j2\n" not in text
    assert "bench_kernel" in text and "scratch/" in text
