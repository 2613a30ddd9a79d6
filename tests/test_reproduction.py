"""Issue 5: the statistics of the reported numbers, the scenario configs, the collection script
on small runs, and `make figures` regenerating every figure from the committed results."""

from __future__ import annotations

import csv
import math
import subprocess
import sys
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from wsr_ppo.run.config import settings
from wsr_ppo.analysis.stats import pooled_seeds, t_interval, wilson_interval
from tests.test_trainer import compose_cfg
import forked  # tests/forked.py: an entry point in its own forked process

ROOT = Path(__file__).resolve().parent.parent
FIGURES = ["fig10_learning_curve.png", "fig11_14_wsr_e_ppo.png", "fig15_seeds.png", "fig16_robustness.png", "fig16_reproduction.png", "fig_sensors.png",
           "fig17_no_pbrs.png", "fig18_no_entropy.png", "fig19_vanilla_ppo.png", "fig20_returns.png", "fig21_23_comparison.png",
           "fig_domain_randomization.png", "fig_ladder.png", "fig_docking_learning.png", "fig_safe_docking.png", "fig_safe_docking_round3.png",
           "fig_safe_docking_round4.png", "fig_safe_docking_round5.png", "fig_safe_docking_round6.png", "fig_safe_docking_round7.png",
           "fig_safe_docking_round9.png", "fig_safe_docking_round10.png",
           "fig_safe_docking_round11.png", "fig_safe_docking_round12.png", "fig_safe_docking_round13.png", "fig_safe_docking_round14.png", "fig_safe_docking_round15.png",
           "fig_safe_docking_round16.png", "fig_safe_docking_round17.png", "fig_safe_docking_round18.png",
           "fig_safe_docking_round19.png", "fig_safe_docking_round20.png", "fig_safe_docking_round21.png",
           "fig_safe_docking_round22.png", "fig_safe_docking_round23.png",
           "fig_safe_docking_round24.png", "fig_safe_docking_round25.png",
           "fig_safe_docking_round26.png", "fig_safe_docking_round27.png",
           "fig_safe_docking_round28.png", "fig_safe_docking_round29.png",
           "fig_safe_docking_round30.png", "fig_safe_docking_round31.png", "fig_safe_docking_tradeoff.png"]


def test_pooled_seeds_names_one_seed_or_the_seeds_it_pools():
    assert pooled_seeds([0]) == "seed 0" and pooled_seeds([0, 0]) == "seed 0"
    assert pooled_seeds(k for k in (1, 0, 1)) == "seeds 0, 1, pooled"


def test_wilson_interval_known_values():
    assert wilson_interval(0, 10) == (0.0, pytest.approx(0.2775, abs=1e-4))
    lo, hi = wilson_interval(5, 10)
    assert (lo, hi) == (pytest.approx(0.2366, abs=1e-4), pytest.approx(0.7634, abs=1e-4))
    assert wilson_interval(10, 10) == (pytest.approx(0.7225, abs=1e-4), 1.0)


@pytest.mark.parametrize("k,n,lo,hi", [(81, 263, 0.2553, 0.3662), (15, 148, 0.0624, 0.1605), (0, 20, 0.0, 0.1611), (1, 29, 0.0061, 0.1718)])
def test_wilson_interval_equals_the_published_values(k, n, lo, hi):
    # Newcombe (1998), Statistics in Medicine 17:857-872, Table I, method 3 (score interval)
    assert wilson_interval(k, n) == (pytest.approx(lo, abs=5e-5), pytest.approx(hi, abs=5e-5))


def test_t_interval_by_hand():
    m, lo, hi = t_interval([1.0, 2.0, 3.0])  # sd 1, t(0.975, 2) = 4.3027
    assert m == 2.0 and hi - m == pytest.approx(4.302653 / math.sqrt(3), rel=1e-5) and m - lo == pytest.approx(hi - m)


@pytest.mark.parametrize("name,x0,v0,n_perturbed,thrust", [
    ("nominal", 0.0, 0.0, 0, "independent"), ("initial_position", 0.2, 0.0, 0, "independent"),
    ("initial_velocity", 0.0, 0.02, 0, "independent"), ("compound", 0.0, 0.0, 13, "independent"),
    ("compound_tied", 0.0, 0.0, 13, "tied")])
def test_scenarios_of_section_5_3(name, x0, v0, n_perturbed, thrust):
    sc = settings(compose_cfg(f"scenario={name}")).env.scenario
    assert (sc.x0_range, sc.v0_range, len(sc.perturb), sc.thrust) == (x0, v0, n_perturbed, thrust)
    assert all(r == 0.1 for r in sc.perturb.values())


def test_domain_randomization_trains_on_the_compound_draws():
    s = settings(compose_cfg("experiment=domain_randomization"))
    assert s.env.scenario == settings(compose_cfg("scenario=compound")).env.scenario and s.num_iterations == 140


@pytest.mark.slow
def test_reproduce_collects_runs_into_the_result_files(tmp_path):
    from wsr_ppo.run.train import train

    runs = tmp_path / "runs"
    for prefix, experiment in (("wsr_e_ppo", "smoke"), ("sac", "smoke_sac")):
        train(OmegaConf.to_container(compose_cfg(f"experiment={experiment}", "progress=false", f"run_dir={runs / (prefix + '_seed0')}"), resolve=True))
    out = tmp_path / "out"
    p = subprocess.run([sys.executable, str(ROOT / "experiments" / "reproduce.py"), f"runs_dir={runs}", f"out_dir={out}",
                        "agents.no_pbrs=[]", "agents.no_entropy=[]", "agents.vanilla_ppo=[]", "agents.dr_wsr_e_ppo=[]",
                        "agents.wsr_e_ppo=[0]", "agents.sac=[0]", "robustness.episodes=4", "robustness.scenarios=[compound]"],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]
    rob = list(csv.DictReader((out / "robustness.csv").open()))
    classical = set(OmegaConf.load(ROOT / "conf" / "compare.yaml")["controllers"])  # every controller of conf/compare.yaml
    assert {"constant_tension", "kedt_pid", "envelope_tracking", "envelope_tracking_robust", "envelope_tracking_load_cell"} <= classical
    assert {r["policy"] for r in rob} == classical | {"wsr_e_ppo_seed0", "sac_seed0"}
    for r in rob:
        k = int(r["count"])
        assert int(r["episodes"]) == 4 and float(r["rate"]) == k / 4
        assert (float(r["wilson_lo"]), float(r["wilson_hi"])) == pytest.approx(wilson_interval(k, 4))
    assert "Table 4" in (out / "tables.md").read_text()
    runs_rows = list(csv.DictReader((out / "runs.csv").open()))
    assert [(r["agent"], r["seed"]) for r in runs_rows] == [("wsr_e_ppo", "0"), ("sac", "0")]
    missing = forked.run("reproduce", f"runs_dir={runs}", f"out_dir={out}", timeout=300)
    assert missing.returncode != 0 and "wsr_e_ppo_seed1 is missing or unfinished" in missing.stderr


@pytest.mark.slow
def test_make_figures_regenerates_every_figure_from_the_committed_results(tmp_path):
    p = forked.run("figures", "--out", str(tmp_path), timeout=300)
    assert p.returncode == 0, p.stderr[-3000:]
    assert sorted(f.name for f in tmp_path.glob("*.png")) == sorted(FIGURES)
    assert all((tmp_path / f).stat().st_size > 10_000 for f in FIGURES)


def test_the_tradeoff_figure_counts_a_run_once_whatever_it_is_named_and_by_its_latest_name(tmp_path):
    """experiments/figures.py: validation_runs knows a run by its numbers. A probe's seed copied into a rung and
    then exported as a committed policy is one run under its last round's name; a retrained run of the same name
    with other numbers is another."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("figures_script", Path(__file__).resolve().parent.parent / "experiments" / "figures.py")
    figures = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(figures)
    cols = ["variant", "seed", "recovery_over_bound", "policy_std", *(f"val_{s}_docked_in_envelope" for s in
                                                                      ("initial_position", "initial_velocity", "compound", "compound_tied"))]
    same = ["0", "1.0925", "0.27", "1.0", "1.0", "0.845", "1.0"]
    rows = {3: [["probe_x", *same], ["rung_y", "0", "1.10", "0.30", "1.0", "1.0", "0.80", "1.0"]],
            10: [["rung_x", *same[:2], "0.2700000001", *same[3:]], ["rung_y", "0", "1.10", "0.31", "1.0", "1.0", "0.79", "1.0"]],
            27: [["safe_docking_curve", *same]]}
    for k, rs in rows.items():  # round 10 before round 27 and round 3 by number, not by name
        (tmp_path / f"round{k}").mkdir()
        with open(tmp_path / f"round{k}" / "validation.csv", "w", newline="") as f:
            csv.writer(f).writerows([cols, *rs])
    runs, rounds = figures.validation_runs(tmp_path)
    assert len(runs) == 3  # probe_x = rung_x = safe_docking_curve; rung_y retrained (its numbers differ)
    [(key, row)] = [(k, r) for k, r in runs.items() if r["recovery_over_bound"] == "1.0925"]
    assert row["variant"] == "safe_docking_curve" and rounds[key] == {3, 10, 27}
    assert sorted(r["policy_std"] for r in runs.values() if r["variant"] == "rung_y") == ["0.30", "0.31"]
