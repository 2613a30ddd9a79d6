"""experiments/robustness.py: every controller on the same held-out draws, the pooled rates and
their intervals per distinct draw, the fair headline, the per-draw outcomes and the paired
comparisons (bootstrap over the distinct draws, exact McNemar) against hand computation."""

from __future__ import annotations

import csv
import gzip
import sys
from pathlib import Path

import numpy as np
import pytest

from envs import ConfigError
from wsr_ppo.analysis.stats import mcnemar_exact, paired_difference, pooled_wilson_interval, wilson_interval

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "experiments"))
import robustness  # noqa: E402
import forked  # tests/forked.py: an entry point in its own forked process


def test_groups_label_the_tunings_and_refuse_a_clash():
    c = {"classical": ["kedt_pid", "envelope_tracking"], "learned": {"docking": ["docking_seed0", "docking_seed1"]}}
    assert robustness.members(c) == {"kedt_pid": [("kedt_pid", "nominal")], "envelope_tracking": [("envelope_tracking", "nominal")],
                                     "docking": [("docking_seed0", "learned"), ("docking_seed1", "learned")]}
    with pytest.raises(ValueError, match="learned.kedt_pid: the name is a classical controller's"):
        robustness.members({"classical": ["kedt_pid"], "learned": {"kedt_pid": ["docking_seed0"]}})


def test_a_pooled_rate_counts_the_distinct_draws_not_seeds_times_draws():
    # 5 seeds x 200 draws, 700 successes: the rate is 0.7, the interval that of 140 of 200
    assert pooled_wilson_interval(700, 1000, 200) == wilson_interval(140, 200)
    assert pooled_wilson_interval(700, 1000, 200)[1] - pooled_wilson_interval(700, 1000, 200)[0] > wilson_interval(700, 1000)[1] - wilson_interval(700, 1000)[0]


def test_mcnemar_is_the_exact_binomial_test_of_the_discordant_draws_by_hand():
    # 5 draws both, 8 only a, 2 only b, 5 neither: p = 2 P(X <= 2 | 10, 1/2) = 2 (1 + 10 + 45) / 1024
    a = np.array([1] * 5 + [1] * 8 + [0] * 2 + [0] * 5, bool)
    b = np.array([1] * 5 + [0] * 8 + [1] * 2 + [0] * 5, bool)
    assert mcnemar_exact(a, b) == pytest.approx(112 / 1024) and mcnemar_exact(b, a) == pytest.approx(112 / 1024)
    assert mcnemar_exact(a, a) == 1.0  # no discordant draw


def test_a_paired_difference_averages_a_groups_seeds_per_draw_and_resamples_the_distinct_draws():
    rng = np.random.default_rng(3)
    a, b = rng.random((2, 2000)) < 0.7, rng.random(2000) < 0.6
    r = paired_difference(a, b)
    d = a.mean(0) - b
    assert r["diff"] == pytest.approx(d.mean()) and r["draws"] == 2000  # the draws, not seeds x draws
    assert (r["above"], r["below"]) == (int((d > 0).sum()), int((d < 0).sum()))
    half = 1.959964 * d.std(ddof=1) / np.sqrt(d.size)  # the normal approximation, close for 2000 draws
    assert r["ci_low"] == pytest.approx(d.mean() - half, abs=0.004) and r["ci_high"] == pytest.approx(d.mean() + half, abs=0.004)
    assert paired_difference(a, b) == r  # the resamples are fixed by the seed
    assert paired_difference(a.mean(0), b) == r  # a group's seeds count only through their mean per draw
    same = paired_difference(np.ones(5), np.zeros(5))
    assert (same["diff"], same["ci_low"], same["ci_high"]) == (1.0, 1.0, 1.0)  # nothing varies: the interval is the difference


def _outcomes(n: int = 1000) -> dict:
    """One scenario of n draws: the last 5 cannot dock inside the envelope; seeds s0, s1 dock inside it on
    every possible draw but one each; 'low' docks on the first half only, 'same' as s0, 'high' on every draw
    (the impossible ones outside the envelope)."""
    possible = np.arange(n) < n - 5
    s0, s1 = possible.copy(), possible.copy()
    s0[0] = s1[1] = False
    code = lambda inside, docked: 4 * inside + 2 * docked + 1 * docked  # noqa: E731
    return {"compound": {"possible": possible, "possible_free": np.ones(n, bool), "s0": code(s0, s0), "s1": code(s1, s1),
                         "low": code(np.arange(n) < n // 2, np.arange(n) < n // 2), "same": code(s0, s0),
                         "high": code(possible, np.ones(n, bool))}}


def test_paired_rows_give_the_signs_counts_and_verdicts_of_hand_made_outcomes():
    groups = {"low": [("low", "nominal")], "same": [("same", "robust")], "high": [("high", "robust")],
              "learned": [("s0", "learned"), ("s1", "learned")]}
    rows = {(r["against"], r["measure"]): r for r in robustness.paired(_outcomes(), groups, 0.02)}
    assert len(rows) == 4 * 2  # the ceiling and 3 controllers, 2 measures
    ceil = rows["ceiling", "docked_in_envelope"]  # group - ceiling: 2 half-draws short of 995 of 1000
    assert ceil["diff"] == pytest.approx(-0.001) and ceil["ci_high"] <= 0 < ceil["ci_low"] + 0.02
    assert (ceil["draws_above"], ceil["draws_below"], ceil["verdict"]) == (0, 2, "within the margin")
    assert ceil["mcnemar_p_max"] == 1.0  # each seed misses one draw the ceiling allows
    assert robustness.paired(_outcomes(), groups, 0.0005)[0]["verdict"] == "not within"
    low = rows["low", "docked_in_envelope"]
    assert low["diff"] == pytest.approx((995 - 1) / 1000 - 0.5) and low["verdict"] == "above"
    assert (low["draws_above"], low["draws_below"]) == (495, 2)  # draws 500-994 above; 0 and 1, where one seed misses, below
    assert low["mcnemar_p_max"] < 1e-50
    same = rows["same", "docked_in_envelope"]  # seed 0 is 'same': the group differs by seed 1's two draws
    assert (same["draws_above"], same["draws_below"], same["verdict"]) == (1, 1, "not distinguished")
    assert same["diff"] == 0.0 and same["mcnemar_p_min"] == 1.0
    high = rows["high", "docked"]  # docked, the envelope aside: 'high' docks the 5 impossible draws too
    assert high["diff"] == pytest.approx(-(5 + 1) / 1000) and high["verdict"] == "below"
    assert rows["high", "docked_in_envelope"]["diff"] == pytest.approx(-0.001)  # inside the envelope it docks where the ceiling allows
    assert rows["ceiling", "docked"]["against_rate"] == 1.0  # docked is judged against the actuator limits alone


def test_the_outcomes_file_is_byte_identical_for_the_same_outcomes_and_reads_back(tmp_path):
    robustness.write_outcomes(_outcomes(20), tmp_path / "a.csv.gz")
    robustness.write_outcomes(_outcomes(20), tmp_path / "b.csv.gz")
    data = (tmp_path / "a.csv.gz").read_bytes()
    assert data == (tmp_path / "b.csv.gz").read_bytes() and data[4:8] == bytes(4)  # the gzip header's time stamp is 0
    rows = list(csv.DictReader(gzip.open(tmp_path / "a.csv.gz", "rt")))
    assert len(rows) == 20 and rows[0] == {"scenario": "compound", "draw": "0", "possible": "1", "possible_free": "1",
                                           "s0": "0", "s1": "7", "low": "7", "same": "0", "high": "7"}
    assert rows[19]["possible"] == "0" and rows[19]["high"] == "3"  # docked, not inside the envelope


def test_the_paired_block_is_checked_naming_the_key():
    groups = robustness.members({"classical": ["kedt_pid"], "learned": {"docking": ["docking_seed0"]}})
    assert robustness.check_paired({"paired": {"groups": ["docking"], "ceiling_margin": 0.02}}, groups) == 0.02
    for bad, match in (({"groups": [], "ceiling_margin": 2}, r"^paired\.ceiling_margin: must be a rate in \[0, 1\), got 2"),
                       ({"groups": [], "ceiling_margin": True}, r"^paired\.ceiling_margin"),
                       ({"groups": ["kedt_pid"], "ceiling_margin": 0.02}, r"^paired\.groups: 'kedt_pid' is not a learned group")):
        with pytest.raises(ConfigError, match=match):
            robustness.check_paired({"paired": bad, "learned": {"docking": ["docking_seed0"]}}, groups)


@pytest.mark.slow
def test_robustness_writes_every_controller_and_the_pooled_rows_from_committed_policies(tmp_path):
    out = tmp_path / "rob"
    p = forked.run("robustness", "scenarios=[sensor_noise]", "episodes=3", "classical=[kedt_pid]", "~learned",
                   "+learned={docking:[docking_seed0,docking_seed1]}", "paired.groups=[docking]", f"out_dir={out}", cwd=tmp_path, timeout=600)
    assert p.returncode == 0, p.stderr
    assert sorted(x.name for x in out.iterdir()) == ["headline.md", "outcomes.csv.gz", "paired.csv", "paired.md", "robustness.csv", "table.md"]
    rows = list(csv.DictReader(open(out / "robustness.csv")))
    assert len(rows) == 4 * 3  # (kedt_pid, 2 seeds, pooled) x (success, docked, docked_in_envelope)
    for measure in robustness.MEASURES:
        mine = {r["member"]: r for r in rows if r["measure"] == measure and r["group"] == "docking"}
        assert int(mine["pooled"]["count"]) == int(mine["docking_seed0"]["count"]) + int(mine["docking_seed1"]["count"])
        assert int(mine["pooled"]["episodes"]) == 6
        lo, hi = wilson_interval(int(mine["pooled"]["count"]) * 3 / 6, 3)
        assert (float(mine["pooled"]["wilson_lo"]), float(mine["pooled"]["wilson_hi"])) == pytest.approx((lo, hi))
    for r in rows:
        assert float(r["rate"]) == int(r["count"]) / int(r["episodes"])
        assert r["docking_possible"] == "1.0"  # the nominal plant: every draw can dock (the noise does not change the plant)
    dock = {r["member"]: int(r["count"]) for r in rows if r["measure"] == "docked"}
    inside = {r["member"]: int(r["count"]) for r in rows if r["measure"] == "docked_in_envelope"}
    assert all(inside[k] <= dock[k] for k in dock)
    head = (out / "headline.md").read_text()
    assert "| sensor_noise | 100.0% | 100.0% | docking |" in head and "| kedt_pid |" in head
    # the per-draw outcomes add up to robustness.csv's counts, and the pairs are of those outcomes
    draws = list(csv.DictReader(gzip.open(out / "outcomes.csv.gz", "rt")))
    assert len(draws) == 3
    for measure, bit in robustness.CODE.items():
        for member in ("kedt_pid", "docking_seed0", "docking_seed1"):
            count = next(int(r["count"]) for r in rows if r["measure"] == measure and r["member"] == member)
            assert count == sum(int(d[member]) & bit > 0 for d in draws)
    pairs = list(csv.DictReader(open(out / "paired.csv")))
    assert {(r["against"], r["measure"]) for r in pairs} == {(a, m) for a in ("ceiling", "kedt_pid") for m in ("docked_in_envelope", "docked")}
    assert "## docking" in (out / "paired.md").read_text()


def test_the_committed_outcomes_add_up_to_the_committed_table_and_pairs():
    """docs/results/robustness/: each controller's per-draw outcomes give robustness.csv's counts, and
    paired.csv's rates and differences (an interval recomputed: the resamples are seeded)."""
    res = ROOT / "docs" / "results" / "robustness"
    draws = list(csv.DictReader(gzip.open(res / "outcomes.csv.gz", "rt")))
    table = [r for r in csv.DictReader(open(res / "robustness.csv")) if r["member"] != "pooled"]
    assert {r["scenario"] for r in draws} == {r["scenario"] for r in table} and len(draws) == 1000 * len({r["scenario"] for r in table})
    by_scenario = {scen: [d for d in draws if d["scenario"] == scen] for scen in {r["scenario"] for r in table}}
    for r in table:
        mine = by_scenario[r["scenario"]]
        assert int(r["count"]) == sum(int(d[r["member"]]) & robustness.CODE[r["measure"]] > 0 for d in mine), (r["scenario"], r["member"], r["measure"])
        assert float(r["docking_possible"]) == sum(d["possible"] == "1" for d in mine) / len(mine)
    pairs = {(r["scenario"], r["group"], r["against"], r["measure"]): r for r in csv.DictReader(open(res / "paired.csv"))}
    comp = by_scenario["compound"]
    seeds = np.array([[int(d[f"safe_docking_seed{k}"]) & 4 > 0 for d in comp] for k in range(5)])
    matched = np.array([int(d["kedt_pid_robust_feasible_matched"]) & 4 > 0 for d in comp])
    r = pairs["compound", "safe_docking", "kedt_pid_robust_feasible_matched", "docked_in_envelope"]
    d = paired_difference(seeds, matched)
    assert float(r["diff"]) == pytest.approx(d["diff"]) and float(r["rate"]) == pytest.approx(seeds.mean())
    assert (float(r["ci_low"]), float(r["ci_high"])) == pytest.approx((d["ci_low"], d["ci_high"]))
    assert float(r["mcnemar_p_max"]) == pytest.approx(max(mcnemar_exact(s, matched) for s in seeds))
    possible = np.array([d["possible"] == "1" for d in comp])
    assert float(pairs["compound", "safe_docking", "ceiling", "docked_in_envelope"]["diff"]) == pytest.approx(seeds.mean() - possible.mean())
