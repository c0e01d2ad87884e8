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
