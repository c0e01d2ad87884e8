"""The sub-packages of src/fricjam import one way (README "Layout"): pages -> studies ->
spectrum / packer -> store -> law and the shared modules; peers beside the studies; the command
line above all. Every import counts, at the top of a module or inside a function."""
import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "fricjam"
SHARED = {"params", "stats", "text", "config", "versions", "kernel_cache", "law"}
RANK = {"shared": 0, "store": 1, "spectrum": 2, "packer": 3, "studies": 4, "peers": 4, "pages": 5, "cli": 6}


def layer(module: str) -> str:
    """The layer of a dotted module name under fricjam ('fricjam.studies.laws' -> 'studies')."""
    parts = module.split(".")
    if parts == ["fricjam"] or parts[1] in SHARED or parts[1] in ("__init__", "__main__"):
        return "cli" if parts[-1] == "__main__" else "shared"
    return parts[1]


def imports(path: Path) -> set[str]:
    """The fricjam modules a file imports, anywhere in it ('from fricjam.x import y' gives
    fricjam.x.y when y is a module of the tree, else fricjam.x)."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("fricjam"):
            for a in node.names:
                sub = f"{node.module}.{a.name}"
                where = SRC.parent / Path(*sub.split("."))
                out.add(sub if where.with_suffix(".py").exists() or where.is_dir() else node.module)
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("fricjam")}
    return out


def module_of(path: Path) -> str:
    return ".".join(path.relative_to(SRC.parent).with_suffix("").parts)


def violations(edges) -> list[tuple[str, str]]:
    """The (importer, imported) pairs that run up or sideways between two layers: allowed are
    imports within a layer and from a higher rank to a lower one."""
    bad = []
    for a, b in edges:
        la, lb = layer(a), layer(b)
        if la != lb and RANK[lb] >= RANK[la]:
            bad.append((a, b))
    return bad


def the_edges():
    return [(module_of(p), b) for p in sorted(SRC.rglob("*.py")) for b in imports(p)]


def test_an_import_up_or_sideways_is_found():
    """The must-fail inputs first: the store reading a page, the spectrum the packer, a study a
    peer, the law a study."""
    for edge in [("fricjam.store.records", "fricjam.pages.figures"),
                 ("fricjam.spectrum.classify", "fricjam.packer.pack"),
                 ("fricjam.studies.creep", "fricjam.peers.lammps_peer"),
                 ("fricjam.law.compiled", "fricjam.studies.laws")]:
        assert violations([edge]) == [edge]
    assert violations([("fricjam.pages.report", "fricjam.studies.finite_size"),
                       ("fricjam.packer.pack", "fricjam.spectrum.classify"),
                       ("fricjam.studies.dataset", "fricjam.studies.linearity")]) == []


@pytest.mark.parametrize("folder", [k for k in RANK if k != "shared"])
def test_every_layer_is_a_package_of_src(folder):
    assert (SRC / folder / "__init__.py").exists(), folder


def test_the_layers_import_one_way():
    edges = the_edges()
    assert len(edges) > 150  # the graph was read (about 200 imports)
    assert violations(edges) == []


def test_no_module_outside_a_layer():
    """Only the shared modules stand in src/fricjam itself: a new module goes into a layer."""
    loose = {p.stem for p in SRC.glob("*.py")} - SHARED - {"__init__", "__main__"}
    assert loose == set(), loose


def test_the_old_module_names_map_to_modules_that_exist():
    """docs/usage.md's map from the flat names before the layer move to today's: every name on
    its right imports, no name on its left does (the map would mislead otherwise)."""
    import importlib
    import re

    text = (ROOT / "docs" / "usage.md").read_text().split("## Module names before the layer move", 1)[1]
    rows = [l.split("|")[1:3] for l in text.splitlines() if l.startswith("| `fricjam.")]
    assert len(rows) >= 7
    for before, now in rows:
        olds = re.findall(r"`(fricjam\.[a-z_]+)`", before)
        head = re.findall(r"`(fricjam\.[a-z_.]+)`", now)[0]
        pkg = head.rsplit(".", 1)[0] if head.count(".") >= 2 else head
        for old in olds:
            with pytest.raises(ModuleNotFoundError):
                importlib.import_module(old)
            leaf = old.split(".")[1]
            new = "fricjam.studies.ledger" if leaf == "claims" else f"{pkg}.{leaf}"
            importlib.import_module(new)
