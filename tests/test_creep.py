"""fricjam.studies.creep: the creep stage of a trace, its records and their summary per (mu, p, N)."""
import json

import numpy as np
import pytest

from fricjam.studies.creep import creep_stage, read_records, summary
from fricjam.packer.pack import EVENTS, prepare
from fricjam.params import ContactParams, ProtocolParams


def _rec(step, p_ratio, n_m, contacts=100, nonr=50, **ev):
    r = dict(step=step, p_ratio=p_ratio, z=2 * contacts / nonr, n_m=n_m, n_sliding=int(n_m * nonr),
             n_contacts=contacts, n_nonrattlers=nonr)
    r.update({e: ev.get(e, 0) for e in EVENTS})
    return r


def test_creep_stage_starts_at_the_first_record_within_one_percent():
    """Events before the first record within 1 % of p_t are not the creep's; the first one's own
    events (since the record before it) are not either; the totals are the sum after it."""
    tr = [_rec(0, 0.5, 0.3, onto_cap=50), _rec(500, 0.995, 0.3, onto_cap=7),
          _rec(1000, 1.0, 0.28, onto_cap=3, off_cap=4), _rec(1500, 1.0, 0.26, onto_cap=2, off_cap=3)]
    c = creep_stage(tr)
    assert c["steps"] == 1000 and c["onto_cap"] == 5 and c["off_cap"] == 7 and c["made"] == 0
    assert c["start"]["n_m"] == 0.3 and c["end"]["n_m"] == 0.26 and c["contacts"] == 100


def test_creep_stage_is_none_when_the_target_is_never_reached():
    assert creep_stage([_rec(0, 0.5, 0.3), _rec(500, 0.9, 0.3)]) is None


def _record(n, seed, onto, net, steps=1000):
    start, end = _rec(0, 1.0, 0.3), _rec(steps, 1.0, 0.3 + net)
    c = dict(steps=steps, contacts=100.0, start=start, end=end, **{e: 0 for e in EVENTS})
    c["onto_cap"] = onto
    c["off_cap"] = onto - int(round(net * 50))  # dn_m N' = onto - off (no breaking here)
    return dict(n=n, seed=seed, mu=0.3, p=1e-5, check_every=500, converged=1, steps=steps, wall_s=1.0, creep=c)


def test_summary_splits_the_net_change_into_its_terms():
    """Per non-rattler, onto the cap - off it reproduces dn_m; per-contact counts and the rate."""
    rows = summary([_record(256, s, 20 + 2 * s, -0.1) for s in range(3)] + [_record(1000, 0, 40, -0.2)])
    r = rows[0]
    assert (r["N"], r["seeds"]) == (256, 3)
    onto, off = r["onto_cap_per_nonrattler"][0], r["off_cap_per_nonrattler"][0]
    assert onto - off == pytest.approx(r["dn_m"][0]) and r["dn_m"][0] == pytest.approx(-0.1)
    assert r["onto_cap"][0] == pytest.approx(0.22) and r["rate"][0] == pytest.approx(2.2)
    assert rows[1]["N"] == 1000 and np.isnan(rows[1]["dn_m"][1])


def test_summary_correlation_sees_a_dependence_and_its_absence():
    """r_events: dn_m falling with the onto-cap events reads r near -1 (the input that must not
    read 'weak'), one that does not depend on them reads |r| small."""
    dep = [_record(256, s, 10 + 10 * s, -0.02 * s) for s in range(5)]
    assert summary(dep)[0]["r_events"] < -0.95
    rng = np.random.default_rng(0)
    flat = [_record(256, s, int(rng.integers(10, 60)), -0.1 + 0.02 * (s % 2)) for s in range(40)]
    assert abs(summary(flat)[0]["r_events"]) < 0.4


def test_summary_leaves_out_unconverged_and_creepless_records():
    bad = dict(_record(256, 9, 99, -0.5), converged=0)
    none = dict(_record(256, 8, 1, 0.0), creep=None)
    rows = summary([_record(256, 0, 20, -0.1), _record(256, 1, 20, -0.1), bad, none])
    assert rows[0]["seeds"] == 2 and rows[0]["dn_m"][0] == pytest.approx(-0.1)


def test_read_records_refuses_a_truncated_or_foreign_file_by_name(tmp_path):
    good = tmp_path / "good.json"
    good.write_text(json.dumps(_record(256, 0, 20, -0.1)))
    assert read_records([good])[0]["n"] == 256
    cut = tmp_path / "cut.json"
    cut.write_text(good.read_text()[:40])
    with pytest.raises(ValueError, match="cut.json"):
        read_records([cut])
    other = tmp_path / "other.json"
    other.write_text(json.dumps({"n": 1}))
    with pytest.raises(ValueError, match="other.json: not a creep record"):
        read_records([other])
    lines = tmp_path / "rows.jsonl"
    lines.write_text("\n".join(json.dumps(_record(256, s, 20, -0.1)) for s in range(2)) + "\n")
    assert len(read_records([lines])) == 2


def test_the_trace_does_not_change_the_packing():
    """creep's preparation is the pack stage's: the same steps and contacts with the trace on."""
    c, pr = ContactParams(mu=0.3), ProtocolParams()
    a = prepare(64, 2, c, 1e-4, pr, progress=None)
    trace = []
    b = prepare(64, 2, c, 1e-4, pr, progress=None, trace=trace)
    assert a.attrs["steps"] == b.attrs["steps"]
    assert np.array_equal(a.f_n, b.f_n) and np.array_equal(a.x, b.x)
    stage = creep_stage(trace)
    assert stage is not None and stage["end"]["step"] == b.attrs["steps"]


def test_cli_creep_writes_a_record_and_refuses_a_netcdf_name(tmp_path, capsys):
    from fricjam.cli import main

    out = tmp_path / "c.json"
    assert main(["creep", "--n", "64", "--mu", "0.3", "--p", "1e-4", "--seed", "0", "--out", str(out)]) == 0
    r = read_records([out])[0]
    assert (r["n"], r["mu"], r["check_every"], r["converged"]) == (64, 0.3, 500, 1)
    assert main(["creep", "--n", "64", "--mu", "0.3", "--p", "1e-4", "--seed", "0", "--out", str(tmp_path / "c.nc")]) == 2
    assert "parameter 'out'" in capsys.readouterr().err


def _row(n, start, end, dn, se=0.005, steps=1e4, loss=None):
    loss = (1e4 * dn / steps, 0.002) if loss is None else loss
    r = dict(mu=0.3, p=1e-5, N=n, seeds=6, steps=steps, n_m_start=(start, se), n_m_end=(end, se), dn_m=(dn, se),
             r_events=-0.1, rate=(0.3, 0.05), loss_rate=loss)
    r.update({e: (0.5, 0.1) for e in EVENTS})
    r.update(onto_cap_per_nonrattler=(1.0, 0.1), off_cap_per_nonrattler=(0.9, 0.1),
             off_cap_broken_per_nonrattler=(0.1 - dn, 0.02))
    return r


def test_mechanism_says_the_creep_makes_the_n_dependence_only_when_the_numbers_do():
    """Written first, the input that must not read 'made during the creep': n_m already
    N-dependent at the start of the creep. Then one where the start agrees and the end does not."""
    from fricjam.studies.creep import mechanism

    already = mechanism([_row(256, 0.30, 0.24, -0.06), _row(4000, 0.20, 0.14, -0.06)])[0]
    assert "made during the creep" not in already and "depends on N" in already and "about as many" in already
    creep_made = mechanism([_row(256, 0.29, 0.24, -0.05), _row(4000, 0.29, 0.16, -0.13)])[0]
    assert "made during the creep" in creep_made and "removes more" in creep_made
    assert mechanism([_row(256, 0.29, 0.24, -0.05)]) == []  # one size: nothing to say


def test_the_page_section_tables_the_records_and_says_when_there_are_none():
    from fricjam.pages.report import creep_section
    from fricjam.studies.creep import results

    assert creep_section(results([]))[0].startswith("No creep records")
    recs = [_record(256, s, 20 + s, -0.1) for s in range(3)] + [_record(4000, s, 60 + s, -0.2) for s in range(3)]
    text = "\n".join(creep_section(results(recs)))
    assert "| 0.3 | 1e-05 | 256 | 3 |" in text and "| 0.3 | 1e-05 | 4000 |" in text
    assert "**mu = 0.3, p = 1e-05** (N = 256, 4000)" in text


def test_mechanism_reads_a_longer_creep_only_at_one_loss_rate():
    """Written first: the bigger box loses faster per step (the rates differ by 2 SE): no 'lasts
    longer' sentence. Then a longer creep at one rate: the sentence."""
    from fricjam.studies.creep import mechanism

    faster = mechanism([_row(256, 0.29, 0.24, -0.05, steps=1e4), _row(4000, 0.29, 0.16, -0.13, steps=1e4)])[0]
    assert "loss of n_m per 10^4 creep steps depends on N" in faster and "longer creep" not in faster
    longer = mechanism([_row(256, 0.29, 0.24, -0.05, steps=1e4), _row(4000, 0.29, 0.16, -0.13, steps=2.6e4)])[0]
    assert "does not depend on N within 2 SE" in longer and "its longer creep at one loss rate" in longer


def test_mechanism_says_so_when_one_seed_leaves_no_se():
    """A size with one seed (SE NaN) is not read as 'does not depend on N'."""
    from fricjam.studies.creep import mechanism

    nan = float("nan")
    one = _row(256, 0.29, 0.24, -0.05, se=nan, loss=(-0.05, nan))
    text = mechanism([one, _row(4000, 0.29, 0.16, -0.13)])[0]
    assert "within 2 SE" not in text and "cannot be compared across N (one seed)" in text
    assert "made during the creep" not in text


def test_mechanism_reads_one_loss_rate_only_if_no_size_departs_from_the_largest():
    """Written first: the smallest N agrees with the largest only through its large SE, the
    middle one departs by 2 SE: the rate depends on N. Then all agree: one rate."""
    from fricjam.studies.creep import mechanism

    rows = [_row(256, 0.29, 0.28, -0.01, steps=1e3, loss=(-0.05, 0.2)),
            _row(4000, 0.29, 0.20, -0.09, steps=1.3e4, loss=(-0.066, 0.014)),
            _row(16000, 0.29, 0.14, -0.15, steps=1.5e4, loss=(-0.103, 0.006))]
    text = mechanism(rows)[0]
    assert "loss of n_m per 10^4 creep steps depends on N" in text and "longer creep" not in text
    rows[1] = _row(4000, 0.29, 0.20, -0.09, steps=1.3e4, loss=(-0.10, 0.01))
    assert "its longer creep at one loss rate" in mechanism(rows)[0]
