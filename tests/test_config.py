"""The study configuration: numbers from the command line, figure choices in the grid."""
import re
from pathlib import Path

import pytest
import yaml

from fricjam.config import coerce_numbers, figure_choices, nearest_mu, resolve_preset
from fricjam.params import PROTOCOL_DEFAULTS, PROTOCOL_PRESETS

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = yaml.safe_load((ROOT / "schemas" / "config.schema.yaml").read_text())


def test_strings_from_the_command_line_become_numbers():
    cfg = coerce_numbers({"n_discs": "256", "mu": ["0.1", "1"], "pressures": "1e-4", "seeds": "2",
                          "protocol": {"c_dt": "0.3", "integrator": "damped"}}, SCHEMA)
    assert cfg == {"n_discs": 256, "mu": [0.1, 1.0], "pressures": [1e-4], "seeds": 2,
                   "protocol": {"c_dt": 0.3, "integrator": "damped"}}
    assert isinstance(cfg["n_discs"], int) and isinstance(cfg["mu"][0], float)


@pytest.mark.parametrize("cfg,named", [({"mu": ["abc"]}, "mu[0] = 'abc'"),
                                       ({"n_discs": "2.5"}, "n_discs = '2.5'"),
                                       ({"protocol": {"c_dt": "fast"}}, "protocol.c_dt = 'fast'"),
                                       ({"pressures": ["nan"]}, "pressures[0] = 'nan'")])
def test_non_numbers_are_refused_naming_key_and_value(cfg, named):
    with pytest.raises(ValueError, match=named.replace("[", r"\[").replace("]", r"\]")):
        coerce_numbers(cfg, SCHEMA)


def test_figure_choices_follow_the_grid():
    f = figure_choices({"mu": [0.1, 1.0], "seeds": 1, "figures": {}})
    assert f["fig3c_mu"] == 0.1 and f["fig3d_mu"] == 0.1 and f["fig4"]["mu"] == 0.1
    assert "nearest the paper's 0.3" in f["notes"]["fig3c_mu"]
    f = figure_choices({"mu": [0.001, 0.3, 1000], "seeds": 2, "figures": {"fig3c_mu": 1000}})
    assert f["fig3c_mu"] == 1000 and "configured" in f["notes"]["fig3c_mu"]
    assert f["fig3d_mu"] == 0.001 and f["notes"]["fig3d_mu"] == "mu = 0.001"
    with pytest.raises(ValueError, match="figures.fig3c_mu"):
        figure_choices({"mu": [0.1], "seeds": 1, "figures": {"fig3c_mu": 0.3}})
    with pytest.raises(ValueError, match="figures.fig4.seed"):
        figure_choices({"mu": [0.1], "seeds": 1, "figures": {"fig4": {"seed": 1}}})
    assert nearest_mu([0.0, 0.3], 0.001) == 0.0  # mu = 0 counts as 1e-4: the frictionless end


def test_a_protocol_preset_replaces_its_keys_and_an_unknown_one_is_refused():
    cfg = dict(protocol={**PROTOCOL_DEFAULTS, "preset": "founding"}, mu=[0.1])
    out = resolve_preset(cfg, PROTOCOL_PRESETS)
    assert "preset" not in out["protocol"] and out["protocol"]["c_dt"] == PROTOCOL_PRESETS["founding"]["c_dt"]
    assert out["protocol"]["gamma_g"] == PROTOCOL_PRESETS["founding"]["gamma_g"] == 0.3
    assert out["protocol"]["barostat_time"] == PROTOCOL_DEFAULTS["barostat_time"]  # not in the preset
    assert cfg["protocol"]["preset"] == "founding"
    assert resolve_preset(dict(protocol=dict(PROTOCOL_DEFAULTS)), PROTOCOL_PRESETS)["protocol"] == PROTOCOL_DEFAULTS
    with pytest.raises(ValueError, match="protocol.preset = 'gentlest' is not a preset"):
        resolve_preset(dict(protocol={"preset": "gentlest"}), PROTOCOL_PRESETS)


# ------------------------------------------------------------------------------ issue #51
@pytest.mark.parametrize("cfg,named", [({"pressures": [float("nan")]}, "pressures[0] = nan"),
                                       ({"mu": [0.1, float("inf")]}, "mu[1] = inf"),
                                       ({"protocol": {"gamma_g": float("-inf")}}, "protocol.gamma_g = -inf")])
def test_non_finite_numbers_are_refused_naming_the_key(cfg, named):
    from fricjam.config import check_finite

    with pytest.raises(ValueError, match=named.replace("[", r"\[").replace("]", r"\]")):
        check_finite(cfg)
    check_finite({"pressures": [1e-4], "mu": [0.0, 1000.0]})


def test_an_unknown_key_is_named_with_the_allowed_ones_in_one_line():
    from fricjam.config import check_keys

    schema = yaml.safe_load((ROOT / "schemas" / "config.schema.yaml").read_text())
    with pytest.raises(ValueError) as e:
        check_keys({"mu": [0.1], "dos": {"bins": {}, "smoothing": 1}}, schema)
    assert str(e.value).startswith("config key 'dos.smoothing' is not a setting; allowed here: method,")
    assert "\n" not in str(e.value)
    check_keys(yaml.safe_load((ROOT / "config.yaml").read_text()), schema)


@pytest.mark.slow
@pytest.mark.parametrize("text,key", [("pressures: [.nan]\n", "pressures"), ("mu: [.inf]\n", "mu"),
                                      ("seeds: 2\nfoo: 1\n", "foo")])
def test_snakemake_refuses_a_non_finite_setting_before_any_job(tmp_path, text, key):
    """`snakemake -n --configfile <pressures: [.nan]>` (or mu: [.inf]) exits non-zero with a line
    naming the key, before planning a job (the schema's bounds let NaN and inf through)."""
    import subprocess
    import sys

    cfg = tmp_path / "bad.yaml"
    cfg.write_text(text)
    r = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--nolock", "--configfile", str(cfg)], cwd=ROOT,
                       capture_output=True, text=True)
    assert r.returncode != 0 and "Job stats" not in r.stdout
    assert [l for l in (r.stdout + r.stderr).splitlines() if key in l and ("finite" in l or "not a setting" in l)], \
        r.stderr[-1500:]


def test_check_config_names_the_line_of_a_yaml_error(tmp_path, capsys):
    from fricjam.cli import main

    bad = tmp_path / "broken.yaml"
    bad.write_text("seeds: 2\nmu: [0.1\npressures: [1e-4]\n")
    assert main(["check-config", str(bad)]) == 2
    assert re.search(r"broken\.yaml, line 3, column \d+: not valid YAML", capsys.readouterr().err)
    assert main(["check-config", str(ROOT / "tests" / "config.tiny.yaml")]) == 0
