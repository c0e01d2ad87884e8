"""Parameters: one source of defaults (config.yaml agrees with the library), validation."""
from pathlib import Path

import pytest
import yaml

from fricjam.params import PROTOCOL_DEFAULTS, ContactParams, ProtocolParams, contact_time, delta_scale

ROOT = Path(__file__).resolve().parents[1]


def test_config_yaml_protocol_equals_library_defaults():
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    assert cfg["protocol"] == PROTOCOL_DEFAULTS
    assert cfg["contact"]["poisson"] == ContactParams(mu=0.1).poisson


def _cli_defaults(command):
    """{option dest: default} of one fricjam subcommand."""
    import argparse

    from fricjam.cli import build_parser

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return {a.dest: a.default for a in sub.choices[command]._actions}


def test_every_subcommand_default_is_the_study_default():
    """A packing classified, its matrix built and its spectrum taken by hand, without options,
    agree with the study's dataset: config.yaml, the library and the command line share one
    set of defaults (fricjam.params)."""
    from fricjam.spectrum.dos import default_bandwidth
    from fricjam.params import CLASSIFY_DEFAULTS, DOS_DEFAULTS, SOFT_SCALE

    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    assert {k: cfg["classify"][k] for k in CLASSIFY_DEFAULTS} == CLASSIFY_DEFAULTS
    assert {k: cfg["dos"][k] for k in DOS_DEFAULTS} == DOS_DEFAULTS
    assert cfg["figures"]["soft_scale"] == SOFT_SCALE
    pack = _cli_defaults("pack")
    assert {k: pack[k] for k in PROTOCOL_DEFAULTS} == cfg["protocol"]
    assert pack["poisson"] == cfg["contact"]["poisson"]
    cl = _cli_defaults("classify")
    assert {k: cl[k] for k in CLASSIFY_DEFAULTS} == cfg["classify"]
    dm = _cli_defaults("dynmat")
    assert dm["eps_m"] == cfg["classify"]["eps_m"] and dm["soft_scale"] == SOFT_SCALE
    dos = _cli_defaults("dos")
    b = cfg["dos"]["bins"]
    assert (dos["method"], dos["zero_tol"]) == (cfg["dos"]["method"], cfg["dos"]["zero_tol"])
    # no --bandwidth: the packing's own N's (fricjam.spectrum.dos.default_bandwidth), the study's at N = 1000
    assert dos["bandwidth"] is None and default_bandwidth(1000) == cfg["dos"]["omega_star_bandwidth"]
    assert [float(x) for x in dos["bins"].split(",")] == [b["w_min"], b["w_max"], b["n"]]


@pytest.mark.parametrize("kw,name", [({"gamma_g": -1}, "gamma_g"), ({"integrator": "verlet"}, "integrator"),
                                     ({"tol_k": 1.5}, "tol_k"), ({"barostat_time": 0.1}, "barostat_time")])
def test_protocol_validation_names_parameter(kw, name):
    with pytest.raises(ValueError, match=name):
        ProtocolParams(**kw)


def test_contact_validation_and_mindlin_ratio():
    with pytest.raises(ValueError, match="mu"):
        ContactParams(mu=-0.1)
    assert ContactParams(mu=0.3).kappa == pytest.approx(2 / 3)
    assert ContactParams(mu=0.3, poisson=0.0).kappa == pytest.approx(1.0)


def test_overlap_and_time_scales():
    assert delta_scale(1e-6) == pytest.approx((2e-6) ** (2 / 3))
    # tau_c ~ p^(-1/6): a decade in p changes it by 10^(1/6)
    assert contact_time(1e-6) / contact_time(1e-5) == pytest.approx(10 ** (1 / 6))
