"""The ``fricjam`` command line: one subcommand per stage of the study.

Contract
--------
``python -m fricjam pack|creep|import|classify|dynmat|dos|dataset|figure ...``, one module per group:
:mod:`fricjam.cli.pack` (pack, creep), :mod:`fricjam.cli.importing` (import), :mod:`fricjam.cli.spectrum` (classify, dynmat, dos) and
:mod:`fricjam.cli.study` (dataset, figure, approach), :mod:`fricjam.cli.speed_error`
(speed-error) and :mod:`fricjam.cli.laws` (laws). Heavy libraries (numba, SciPy, xarray,
matplotlib) are imported only by the subcommand that needs them, so a light per-packing job
starts in a fraction of a second. Every subcommand validates
its arguments (naming the bad one) before any work, reads fricjam files with a clear error
for a missing or truncated file, and writes its output atomically. Protocol defaults come
from :data:`fricjam.params.PROTOCOL_DEFAULTS`, the same numbers as ``config.yaml``.
Exit codes (every subcommand):

* 0: success;
* 2: bad input, an argument or a file: one line ``fricjam CMD: error: ...`` naming the
  parameter or the file (and its line, for text formats); no traceback, no output file;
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
import os
import sys

BAD_INPUT, UNCONVERGED = 2, 3
BLAS_ENV = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")  # as the Snakefile's prefix
for _k in BLAS_ENV:  # before NumPy is imported by any subcommand: a user's setting wins
    os.environ.setdefault(_k, "1")


def write_text(path: str, text: str) -> None:
    """Write text to path atomically (a sibling .tmp renamed into place): a killed run leaves
    the previous file, never a partial one."""
    tmp = f"{path}.tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="fricjam", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    from fricjam.cli import importing, laws, pack, spectrum, speed_error, study

    pack.add_commands(sub)
    importing.add_commands(sub)
    spectrum.add_commands(sub)
    study.add_commands(sub)
    speed_error.add_commands(sub)
    laws.add_commands(sub)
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


def main(argv=None) -> int:
    from fricjam.store.ncio import FileFormatError
    from fricjam.store.records import UnconvergedPacking

    argv = negative_values_joined(list(sys.argv[1:] if argv is None else argv))
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except (ValueError, FileFormatError) as exc:
        print(f"fricjam {args.command}: error: {exc}", file=sys.stderr)
        return BAD_INPUT
    except UnconvergedPacking as exc:
        print(f"fricjam {args.command}: error: {exc}", file=sys.stderr)
        return UNCONVERGED
