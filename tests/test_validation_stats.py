"""The validation's statistics (experiments/validate.py collect): the paired TOST against hand
computation, and the tables from committed runs made up here: pairs, verdicts, partial tasks,
the rliable aggregate."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf
from scipy import stats

from wsr_ppo.analysis.stats import tost_paired

ROOT = Path(__file__).resolve().parent.parent


def test_tost_is_the_larger_of_two_one_sided_t_tests_by_hand():
    x, y = np.array([1.0, 2.0, 3.0, 4.0]), np.array([1.1, 1.9, 3.2, 3.9])
    d = x - y  # -0.1, 0.1, -0.2, 0.1: mean -0.025, sd 0.15, se 0.075, 3 degrees of freedom
    se = 0.15 / 2
    r = tost_paired(x, y, 0.5)
    assert r["diff"] == pytest.approx(-0.025) and d.std(ddof=1) == pytest.approx(0.15)
    p_lower, p_upper = stats.t.sf((-0.025 + 0.5) / se, 3), stats.t.cdf((-0.025 - 0.5) / se, 3)
    assert r["p"] == pytest.approx(max(p_lower, p_upper), rel=1e-9) and r["equivalent"]
    half = stats.t.ppf(0.95, 3) * se  # the 90% interval: inside +-margin exactly when p < 0.05
    assert (r["ci_low"], r["ci_high"]) == pytest.approx((-0.025 - half, -0.025 + half))
    tight = tost_paired(x, y, 0.05)
    assert not tight["equivalent"] and tight["p"] > 0.05 and tight["ci_low"] < -0.05


def _commit(out: Path, task: str, algo: str, seed: int, final: float, curve: list[float], steps: int = 1000) -> None:
    d = out / "runs" / task / f"{algo}_seed{seed}"
    d.mkdir(parents=True)
    (d / "summary.json").write_text(json.dumps({"env_steps": steps, "episodes": 5, "train_time_s": 1.0, "versions": {"numpy": "x"},
                                                "eval_deterministic": {"return_mean": final, "return_std": 0.0}}))
    np.savetxt(d / "curve.csv", np.column_stack([np.arange(1, len(curve) + 1) * steps // len(curve), curve]), delimiter=",",
               header="step,return", comments="", fmt=["%d", "%.6g"])


@pytest.mark.slow
def test_collect_gives_verdicts_from_committed_pairs_and_marks_a_partial_task(tmp_path):
    pytest.importorskip("rliable")
    sys.path.insert(0, str(ROOT / "experiments"))
    import validate

    c = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "validate.yaml"))
    c["tasks"], c["curve_bins"], c["eval_episodes"], c["bootstrap"]["reps"] = ["pendulum", "hopper"], 2, 1, 200
    tasks = validate._tasks(c)
    rng = np.random.default_rng(0)
    sb3 = -200.0 + rng.normal(0, 5, 10)
    ours = sb3 + rng.normal(0, 2, 10)  # pendulum: the same to within a few units, margin +-20
    for s in range(10):
        _commit(tmp_path, "pendulum", "sb3", s, float(sb3[s]), [-900.0, float(sb3[s])])
        _commit(tmp_path, "pendulum", "ours", s, float(ours[s]), [-900.0, float(ours[s])])
    for s in range(3):  # hopper: 3 of its 10 pairs, ours far below
        _commit(tmp_path, "hopper", "sb3", s, 3000.0 + 10 * s, [500.0, 3000.0])
        _commit(tmp_path, "hopper", "ours", s, 1000.0 + 13 * s, [500.0, 1000.0])
    (tmp_path / "random_scores.json").write_text(json.dumps({"hopper": 18.0}))  # kept as if measured (no MuJoCo needed); pendulum's is measured
    validate.collect(c, tasks, tmp_path)
    eq = (tmp_path / "equivalence.md").read_text().splitlines()
    row = next(line for line in eq if line.startswith("| Pendulum-v1 | final return"))
    r = tost_paired(ours, sb3, 0.10 * abs(sb3.mean()))
    assert f"| {r['p']:.3g} | **equivalent** |" in row and "| 10 / 10 |" in row
    assert any(line.startswith("| Hopper-v5 | final return") and "partial: 3 of 10 pairs" in line for line in eq)
    table = (tmp_path / "table.md").read_text()
    assert "| Hopper-v5 | ours | 3 of 10 |" in table and "| Pendulum-v1 | Stable-Baselines3 | 10 of 10 |" in table
    agg = (tmp_path / "aggregate.md").read_text()
    assert "seeds [0, 1, 2]" in agg and "P(ours > SB3)" in agg and (tmp_path / "fig_profiles.png").is_file()
    p = float(agg.split("P(ours > SB3) = ")[1].split()[0])
    assert p < 0.5  # ours far below on Hopper, level on Pendulum: improvement less likely than not
    runs = (tmp_path / "runs.csv").read_text().splitlines()
    assert len(runs) == 1 + 26 and math.isfinite(float(runs[1].split(",")[7]))  # header + every committed run; the AUC
    assert set(json.loads((tmp_path / "random_scores.json").read_text())) == {"hopper", "pendulum"}


def test_a_diagnostic_task_is_its_base_with_changes_and_reuses_the_sb3_runs_it_pairs_with(tmp_path):
    sys.path.insert(0, str(ROOT / "experiments"))
    import validate

    c = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "validate.yaml"))
    c["tasks"] = ["pendulum", "pendulum_sb3_actions"]
    base, diag = validate._tasks(c)
    assert {k: v for k, v in diag.items() if k not in ("name", "base", "label", "action_map", "sb3_from")} == \
        {k: v for k, v in base.items() if k != "name"}
    jobs = validate.jobs(c, [base, diag], tmp_path)
    assert "pendulum_sb3_actions/ours_seed9" in jobs and not any(j.startswith("pendulum_sb3_actions/sb3") for j in jobs)
    ours = validate.our_overrides(diag, c)
    assert "env.action_map=clip" in ours and "algo.log_std_init=0.0" in ours  # SB3's sigma in env units, no -ln 2 shift
    assert "env.action_map=affine" in validate.our_overrides(base, c) and f"algo.log_std_init={0.0 - math.log(2.0)!r}" in validate.our_overrides(base, c)


def test_bootstrap_intervals_repeat_whatever_the_global_rng_and_leave_it_alone():
    """rliable 1.2.0 resamples from NumPy's global RNG (random_state is not used): the intervals
    must not depend on what drew from it before, and the caller's RNG state is given back."""
    pytest.importorskip("rliable")
    sys.path.insert(0, str(ROOT / "experiments"))
    import validate

    c = {"bootstrap": {"reps": 100, "seed": 7}}
    rng = np.random.default_rng(1)
    scores = {"ours": rng.normal(1.0, 0.2, (10, 2)), "sb3": rng.normal(1.1, 0.2, (10, 2))}
    np.random.seed(0)
    first = validate._iqm(scores, c), validate._poi(scores["ours"], scores["sb3"], c)
    after = np.random.random()
    np.random.seed(1)
    np.random.random(50)
    second = validate._iqm(scores, c), validate._poi(scores["ours"], scores["sb3"], c)
    for a, b in ((first[0][1], second[0][1]),):
        assert all(np.array_equal(a[k], b[k]) for k in a)
    assert first[1] == second[1]
    np.random.seed(0)
    assert np.random.random() == after  # the global RNG is restored, not advanced
    other = validate._poi(scores["ours"], scores["sb3"], {"bootstrap": {"reps": 100, "seed": 8}})
    assert other[0] == first[1][0] and other[1:] != first[1][1:]  # the seed does set the resamples
