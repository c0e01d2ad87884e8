"""The ``fricjam`` command line: one subcommand per stage of the study.

Contract
--------
``python -m fricjam pack|creep|import|classify|dynmat|dos|dataset|figure ...``, one module per group:
:mod:`fricjam.cli.pack` (pack, creep), :mod:`fricjam.cli.importing` (import), :mod:`fricjam.cli.spectrum` (classify, dynmat, dos) and
:mod:`fricjam.cli.study` (dataset, figure, approach), :mod:`fricjam.cli.speed_error`
(speed-error), :mod:`fricjam.cli.laws` (laws) and :mod:`fricjam.cli.gentle` (gentle, gentle-figure), :mod:`fricjam.cli.checkconfig` (check-config), :mod:`fricjam.cli.claim` (claim). Heavy libraries (numba, SciPy, xarray,
matplotlib) are imported only by the subcommand that needs them, so a light per-packing job
starts in a fraction of a second. Every subcommand validates
its arguments (naming the bad one) before any work, reads fricjam files with a clear error
for a missing or truncated file, and writes its output atomically. Protocol defaults come
from :data:`fricjam.params.PROTOCOL_DEFAULTS`, the same numbers as ``config.yaml``.
Exit codes (every subcommand):

* 0: success;
* 2: bad input, an argument or a file: one line ``fricjam CMD: error: ...`` naming the
  parameter or the file (and its line, for text formats); no traceback, no output file;
* 130 / 143: interrupted by SIGINT (Ctrl-C) / SIGTERM: one line ``fricjam CMD: interrupted
  (SIGINT): nothing written``, no traceback, no output file (every write is atomic);
* 2 also for a failed write (disk full, permission): one ``error:`` line naming the file;
* before any work, every command refuses (exit 2) a number that is not finite, an output that
  is one of its inputs (links and relative paths followed), and per-packing files (packing,
  classes, matrix, modes) that come from different packings (:data:`IDENTITY`);
* 3: an unconverged packing. ``pack`` still writes it (flagged ``converged = 0``, with its
  ``stop_reason``, the study keeps it so) and warns on stderr with its residuals;
  ``classify`` and ``dynmat`` refuse one with an ``error:`` line and write nothing. With
  ``--allow-unconverged`` (what the study's rules pass) each goes on, warns, and exits 0.

BLAS threads: a study job runs one BLAS thread (the Snakefile's shell prefix), and so does
the command line by hand: ``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS`` and
``MKL_NUM_THREADS`` default to 1 here when unset (:data:`BLAS_ENV`), so that ``fricjam dos``
by hand costs what the study's job costs on a busy machine (benchmarks/bench_cli_blas.py); set
them to use more. ``pack --threads`` sets the kernel's own (numba) threads.
"""
from __future__ import annotations

import argparse
import math
import os
import signal
import sys

BAD_INPUT, UNCONVERGED = 2, 3
BLAS_ENV = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")  # as the Snakefile's prefix
for _k in BLAS_ENV:  # before NumPy is imported by any subcommand: a user's setting wins
    os.environ.setdefault(_k, "1")


def write_text(path: str, text: str) -> None:
    """Write text to path atomically (a sibling .tmp renamed into place): a killed run leaves
    the previous file, never a partial one; an OS error (disk full, permission) is a ValueError
    naming the file, with nothing partial left."""
    tmp = f"{path}.tmp"
    try:
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except OSError as exc:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise ValueError(f"cannot write {path!r}: {exc.strerror or exc}; nothing was written") from None


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="fricjam", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    from fricjam.cli import checkconfig, claim, gentle, importing, laws, pack, spectrum, speed_error, study

    pack.add_commands(sub)
    importing.add_commands(sub)
    spectrum.add_commands(sub)
    study.add_commands(sub)
    speed_error.add_commands(sub)
    laws.add_commands(sub)
    gentle.add_commands(sub)
    checkconfig.add_commands(sub)
    claim.add_commands(sub)
    return parser


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def negative_values_joined(argv: list[str]) -> list[str]:
    """argv with ``--opt -1e-4`` spelled ``--opt=-1e-4``: argparse takes a token that starts
    with '-' and is not a plain decimal for an option, so ``--p -1e-4`` would be refused as
    "expected one argument" instead of by the check that names p's range."""
    out: list[str] = []
    for tok in argv:
        prev = out[-1] if out else ""
        if (tok.startswith("-") and _is_number(tok) and prev.startswith("--") and "=" not in prev
                and len(prev) > 2):
            out[-1] = f"{prev}={tok}"
        else:
            out.append(tok)
    return out


# Arguments that name files a command reads, and those it writes (every subcommand's spelling)
INPUT_ARGS = ("packing", "classes", "matrix", "modes", "dataset", "datasets", "beyond", "extra_classes",
              "table", "fits", "file", "pairs", "beside", "packings", "spectrum", "bootstrap", "packer", "lammps")
OUTPUT_ARGS = ("out", "figure", "readme")
PER_PACKING_ARGS = ("packing", "classes", "matrix", "modes")  # one packing's files: they must agree
IDENTITY = ("n_particles", "mu", "p_target", "seed", "p_measured", "steps")  # what every derived file copies


def _paths(args, names) -> list[tuple[str, str]]:
    out = []
    for name in names:
        v = getattr(args, name, None)
        for item in (v if isinstance(v, (list, tuple)) else [v]):
            if isinstance(item, str) and item and item != "-":
                out.append((name, item))
    return out


def _same(a: str, b: str) -> bool:
    """a and b are one file: the same path once links and relative parts are resolved, or (both
    existing) the same inode (a hard link)."""
    if os.path.realpath(a) == os.path.realpath(b):
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def check_outputs(args) -> None:
    """An output never replaces an input: ValueError naming both (before any work)."""
    ins = _paths(args, INPUT_ARGS)
    if args.command == "report" and getattr(args, "readme", None):
        ins = [(k, v) for k, v in ins if k != "file"]  # report reads a results folder
    for oname, o in _paths(args, OUTPUT_ARGS):
        for iname, i in ins:
            if _same(o, i):
                raise ValueError(f"parameter '{oname}' = {o!r} is the input '{iname}' = {i!r}: an output never "
                                 "replaces an input; name another output file")
    outs = _paths(args, ("out",))
    if args.command == "report" and getattr(args, "readme", None) and any(_same(o, args.readme) for _, o in outs):
        raise ValueError(f"parameter 'out' = {args.out!r} is the 'readme' file: the page and README are two files")


FIGURE_FORMATS = ("pdf", "png", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp", "gif", "pgf")


def check_figure_formats(args) -> None:
    """A figure's --out names a format matplotlib writes: ValueError naming the file otherwise."""
    if args.command not in ("figure", "gentle-figure"):
        return
    for o in args.out:
        ext = os.path.splitext(o)[1].lstrip(".").lower()
        if ext not in FIGURE_FORMATS:
            raise ValueError(f"parameter 'out' = {o!r}: a figure file ends in one of "
                             f"{', '.join('.' + f for f in FIGURE_FORMATS)}")


def check_finite(args) -> None:
    """Every number given on the command line is finite: ValueError naming the parameter."""
    for name, v in vars(args).items():
        for item in (v if isinstance(v, (list, tuple)) else [v]):
            if isinstance(item, float) and not math.isfinite(item):
                raise ValueError(f"parameter '{name.replace('_', '-')}' = {item!r} is not a finite number"
                                 + (" (mu -> infinity: a large finite mu, the study's 1000)" if name == "mu" else ""))


def check_same_packing(args) -> None:
    """The per-packing files a command takes together come from one packing: the identity
    attributes every derived file copies from its packing (IDENTITY) agree, else ValueError
    naming the files. A file that cannot be read is left to the command's own reader."""
    from fricjam.store.ncio import global_attrs

    files = [(k, v) for k, v in _paths(args, PER_PACKING_ARGS) if not isinstance(getattr(args, k), list)]
    if len(files) < 2:
        return
    ids = {}
    for name, path in files:
        try:
            a = global_attrs(path)
        except Exception:  # noqa: BLE001 (missing or corrupt: the reader names it)
            return
        ids[(name, path)] = {k: a[k] for k in IDENTITY if k in a}
    (n0, p0), first = next(iter(ids.items()))
    for (name, path), ident in ids.items():
        diff = [k for k in IDENTITY if k in first and k in ident and not _equal(first[k], ident[k])]
        if diff:
            raise ValueError(f"'{name}' = {path!r} and '{n0}' = {p0!r} come from different packings "
                             f"({', '.join(f'{k} {_plain(ident[k])} against {_plain(first[k])}' for k in diff[:3])})")


def _plain(v):
    """A NumPy scalar as Python prints a number (1e-05, not np.float64(1e-05))."""
    return v.item() if hasattr(v, "item") else v


def _equal(a, b) -> bool:
    try:
        return float(a) == float(b)
    except (TypeError, ValueError):
        return str(a) == str(b)


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM arrived: the run stops, nothing is written (writes are atomic)."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def _on_signal(signum, frame):
    raise Interrupted(signum)


def _interrupt_of(exc) -> int | None:
    """The signal behind exc (Interrupted, a plain KeyboardInterrupt, or numba's SystemError
    with one as its context), or None."""
    seen = 0
    while exc is not None and seen < 10:
        if isinstance(exc, Interrupted):
            return exc.signum
        if isinstance(exc, KeyboardInterrupt):
            return signal.SIGINT
        exc, seen = exc.__context__ or exc.__cause__, seen + 1
    return None


def main(argv=None) -> int:
    """The command line (module contract): parse, check, run; one line and an exit code for
    every way it can stop (0, 2 bad input or a failed write, 3 unconverged, 130 / 143 on SIGINT /
    SIGTERM: "interrupted: nothing written")."""
    from fricjam.store.ncio import FileFormatError
    from fricjam.store.records import UnconvergedPacking

    argv = negative_values_joined(list(sys.argv[1:] if argv is None else argv))
    args = build_parser().parse_args(argv)
    handlers = {s: signal.signal(s, _on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        check_finite(args)
        check_outputs(args)
        check_figure_formats(args)
        check_same_packing(args)
        return int(args.run(args) or 0)
    except (ValueError, FileFormatError) as exc:
        print(f"fricjam {args.command}: error: {exc}", file=sys.stderr)
        return BAD_INPUT
    except UnconvergedPacking as exc:
        print(f"fricjam {args.command}: error: {exc}", file=sys.stderr)
        return UNCONVERGED
    except (KeyboardInterrupt, SystemError) as exc:
        signum = _interrupt_of(exc)
        if signum is None:
            raise
        print(f"fricjam {args.command}: interrupted ({signal.Signals(signum).name}): nothing written", file=sys.stderr)
        return 128 + int(signum)
    finally:
        for s, h in handlers.items():
            signal.signal(s, h)
