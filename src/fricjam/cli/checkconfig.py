"""Subcommand ``check-config``: a study config checked as the Snakefile checks it, naming the
file and line of a YAML syntax error (Snakemake reads ``--configfile`` before the Snakefile
runs and says only "Config file is not valid JSON or YAML").

    python -m fricjam check-config configs/gentle.yaml

Checks, in order: YAML syntax (file, line and column), unknown keys and numbers that are not
finite (fricjam.config.check_keys, check_finite), then the JSON schema
(schemas/config.schema.yaml) on config.yaml overlaid by the file, as ``snakemake --configfile``
does (the schema check needs the ``jsonschema`` package that Snakemake brings)."""
from __future__ import annotations

import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def load_yaml(path: str):
    """The YAML of path, or ValueError naming the file and the line of a syntax error."""
    import yaml

    if not os.path.isfile(path):
        raise ValueError(f"{path}: no such file")
    try:
        with open(path) as f:
            return yaml.safe_load(f) or {}
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f", line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        raise ValueError(f"{path}{where}: not valid YAML ({getattr(exc, 'problem', None) or exc})") from None


def _overlay(base: dict, top: dict) -> dict:
    out = dict(base)
    for k, v in top.items():
        out[k] = _overlay(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def run_check_config(a):
    from fricjam.config import check_finite, check_keys, coerce_numbers, resolve_preset
    from fricjam.params import PROTOCOL_PRESETS

    schema = load_yaml(os.path.join(a.root, "schemas", "config.schema.yaml"))
    base = load_yaml(os.path.join(a.root, "config.yaml"))
    for path in a.files:
        cfg = load_yaml(path)
        if not isinstance(cfg, dict):
            raise ValueError(f"{path}: a config is a mapping of keys, found {type(cfg).__name__}")
        try:
            check_keys(cfg, schema)
            cfg = coerce_numbers(_overlay(base, cfg), schema)
            check_finite(cfg)
            cfg.update(resolve_preset(cfg, PROTOCOL_PRESETS))
        except ValueError as exc:
            raise ValueError(f"{path}: {exc}") from None
        try:
            import jsonschema
        except ImportError:
            print(f"{path}: syntax, keys and numbers checked (the schema needs jsonschema: pip install -e .[workflow])",
                  file=sys.stderr)
            continue
        err = next(iter(sorted(jsonschema.Draft202012Validator(schema).iter_errors(cfg), key=str)), None)
        if err is not None:
            where = ".".join(str(x) for x in err.absolute_path) or "(top)"
            raise ValueError(f"{path}: config {where}: {err.message}")
        print(f"{path}: valid", file=sys.stderr)
    return 0


def add_commands(sub):
    p = sub.add_parser("check-config", help="check a study config as the Snakefile does, naming a YAML error's line")
    p.add_argument("files", nargs="+", help="config files (YAML)")
    p.add_argument("--root", default=ROOT, help="the repository (its config.yaml and schemas/; default: this checkout)")
    p.set_defaults(run=run_check_config)
