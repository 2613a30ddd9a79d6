"""The committed policies (policies/index.md) reload and reproduce the committed nominal comparison
rows they stand behind, without training: docs/results/safe_docking/validation.csv,
round3/, round9/, round23/ and round27/validation.csv (the docking, safe-docking and safe_docking_curve variants' and round 23's rung's nominal
columns, 200 s, the same as variants.csv's) and
docs/results/reproduce/nominal.csv (the paper-settings seeds, 100 s)."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
POLICIES = ROOT / "policies"
SAFE = ROOT / "docs" / "results" / "safe_docking"
REPRODUCE = ROOT / "docs" / "results" / "reproduce"
#: policy name prefix -> (the validation.csv of its ladder round, its rung there: the round's `export`)
RUNGS = {"docking": (SAFE, "docking"), "safe_docking_round3": (SAFE / "round3", "initial_spread"), "safe_sensors": (SAFE, "sensors"),
         "safe_docking": (SAFE / "round9", "standardized_cost_0999"), "safe_curve_round23": (SAFE / "round23", "curve_exit_saute_lagrangian"),
         "safe_curve": (SAFE / "round27", "curve_uncapped_rate_10")}
#: policy name prefix -> agent of conf/reproduce.yaml (its `export`)
AGENTS = {"paper": "wsr_e_ppo"}


def _rows():
    out = {}
    for folder in {f for f, _ in RUNGS.values()}:
        with open(folder / "validation.csv", newline="") as f:
            out.update({(r["variant"], int(r["seed"])): r for r in csv.DictReader(f)})
    return out


def _committed():
    return sorted(p.stem for p in POLICIES.glob("*.pt"))


class _EachItsOwn:
    """Policy i drives environment i; a stateful one (the braking curve's fit, Sauté's budget) is
    started on its own environment and reads its own environment's load cell."""

    reads_pull = True

    def __init__(self, pols):
        self.pols = pols

    def reset(self, n: int) -> None:
        for pol in self.pols:
            if hasattr(pol, "reset"):
                pol.reset(1)

    def __call__(self, x, v, pull=None):
        one = lambda a, i: None if a is None else a[i:i + 1]  # noqa: E731
        return np.concatenate([pol(x[i:i + 1], v[i:i + 1], one(pull, i)) if getattr(pol, "reads_pull", False) else pol(x[i:i + 1], v[i:i + 1])
                               for i, pol in enumerate(self.pols)])


def _side_by_side(names: list[str], horizon_s: float | None = None, rest_v_tol: float | None = None) -> dict[str, dict]:
    """The deterministic policies of ``names`` on the nominal plant, each in its own environment
    of one vector env (the nominal scenario draws nothing: every environment is the same plant),
    so the plant is stepped once for all of them: {name: its episode's metrics}."""
    from envs import load_preset
    from wsr_ppo.analysis import compare
    from wsr_ppo.analysis.evaluation import force_policy
    from wsr_ppo.run.train import load_actor

    p = load_preset("towing")
    per: dict = {}
    compare.compare(p, {"all": _EachItsOwn([force_policy(load_actor(n)[0], p, True) for n in names])}, len(names), 0, horizon_s,
                    rest_v_tol, per_episode=per, keep_runs=False)
    return {n: {k: float(v[i]) for k, v in per["all"].items()} for i, n in enumerate(names)}


def test_every_committed_policy_is_indexed_and_small():
    names = _committed()
    assert names, "no committed policies"
    index = (POLICIES / "index.md").read_text()
    total = 0
    for n in names:
        row = next(line for line in index.splitlines() if line.startswith(f"| `{n}` |"))
        ts = POLICIES / f"{n}.ts"
        assert ts.is_file() != ("(no .ts: the run wrote no policy.ts)" in row), n  # a .ts, or the row says why there is none
        total += (POLICIES / f"{n}.pt").stat().st_size + (ts.stat().st_size if ts.is_file() else 0)
    assert total < 6 * 2**20  # the README states the size (35 policies, 4.5 MiB)


@pytest.mark.slow
def test_the_committed_policies_reproduce_their_nominal_comparison_rows():
    """By name, as compare.py and evaluate.py take them, side by side on one plant. Recovery times
    are whole steps (0.1 s); another CPU's float kernels may move an episode by float rounding only
    (no training here), so each row is matched to one step and the envelope share to one step in 2000."""
    names = [n for n in _committed() if n.rpartition("_seed")[0] in RUNGS]
    assert len(names) == 5 * len(RUNGS)
    rows = _side_by_side(names, horizon_s=200.0, rest_v_tol=0.001)
    committed = _rows()
    for name in names:
        prefix, _, seed = name.rpartition("_seed")
        want, row = committed[(RUNGS[prefix][1], int(seed))], rows[name]
        assert (row["docked"] == 1.0) == (want["docked"] == "True"), name
        if want["docked"] == "True":
            assert abs(row["recovery_time_s"] - float(want["recovery_time_s"])) <= 0.1 + 1e-9, name
        assert abs(row["envelope_time_share"] - float(want["envelope_time_share"])) <= 1 / 2000 + 1e-12, name
        assert math.isclose(row["rest_x_m"], float(want["rest_x_m"]), abs_tol=1e-3), name


@pytest.mark.slow
def test_the_committed_paper_settings_policies_reproduce_their_rows_of_the_reproduction():
    """The seeds behind Fig 16 as reproduced (make reproduce): the nominal comparison at 100 s."""
    names = [n for n in _committed() if n.rpartition("_seed")[0] in AGENTS]
    assert len(names) == 5
    rows = _side_by_side(names)
    with open(REPRODUCE / "nominal.csv", newline="") as f:
        committed = {r["controller"]: r for r in csv.DictReader(f)}
    for name in names:
        prefix, _, seed = name.rpartition("_seed")
        want, row = committed[f"{AGENTS[prefix]}_seed{seed}"], rows[name]
        assert row["success"] == float(want["success"]), name
        assert math.isclose(row["final_abs_x_m"], float(want["final_abs_x_m"]), abs_tol=1e-3), name
        assert math.isclose(row["peak_speed_mps"], float(want["peak_speed_mps"]), abs_tol=1e-4), name
        assert math.isclose(row["return"], float(want["return"]), rel_tol=1e-3), name
