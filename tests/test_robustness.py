"""experiments/robustness.py: every controller on the same held-out draws, the pooled rates and
their intervals per distinct draw, the fair headline."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import pytest

from wsr_ppo.analysis.stats import pooled_wilson_interval, wilson_interval

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "experiments"))
import robustness  # noqa: E402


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


@pytest.mark.slow
def test_robustness_writes_every_controller_and_the_pooled_rows_from_committed_policies(tmp_path):
    out = tmp_path / "rob"
    p = subprocess.run([sys.executable, str(ROOT / "experiments" / "robustness.py"), "scenarios=[sensor_noise]", "episodes=3",
                        "classical=[kedt_pid]", "~learned", "+learned={docking:[docking_seed0,docking_seed1]}", f"out_dir={out}"],
                       capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert p.returncode == 0, p.stderr
    assert sorted(x.name for x in out.iterdir()) == ["headline.md", "robustness.csv", "table.md"]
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
