"""The committed policies (policies/index.md) reload and reproduce the committed nominal comparison
rows of docs/results/safe_docking/variants.csv, without training."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
POLICIES = ROOT / "policies"
SAFE = ROOT / "docs" / "results" / "safe_docking"
#: policy name prefix -> rung of conf/ladder_safe.yaml (its `export`)
RUNGS = {"docking": "docking", "safe_docking": "envelope_constraint"}


def _rows():
    with open(SAFE / "variants.csv", newline="") as f:
        return {(r["variant"], int(r["seed"])): r for r in csv.DictReader(f)}


def _committed():
    return sorted(p.stem for p in POLICIES.glob("*.pt"))


def test_every_committed_policy_is_indexed_and_small():
    names = _committed()
    assert names, "no committed policies"
    index = (POLICIES / "index.md").read_text()
    total = 0
    for n in names:
        assert f"`{n}`" in index and (POLICIES / f"{n}.ts").is_file(), n
        total += (POLICIES / f"{n}.pt").stat().st_size + (POLICIES / f"{n}.ts").stat().st_size
    assert total < 3 * 2**20  # the README states the size


@pytest.mark.slow
@pytest.mark.parametrize("name", _committed())
def test_a_committed_policy_reproduces_its_nominal_comparison_row(name):
    """By name, as compare.py and evaluate.py take it. Recovery times are whole steps (0.1 s); another
    CPU's float kernels may move an episode by float rounding only (no training here), so the row is
    matched to one step and the envelope share to one step in 2000."""
    from envs import load_preset
    from wsr_ppo.analysis import compare
    from wsr_ppo.analysis.evaluation import force_policy
    from wsr_ppo.run.train import load_actor

    prefix, _, seed = name.rpartition("_seed")
    want = _rows()[(RUNGS[prefix], int(seed))]
    actor, s = load_actor(name)
    p = load_preset("towing")
    row = compare.compare(p, {name: force_policy(actor, p, True)}, 1, 0, horizon_s=200.0, rest_v_tol=0.001)[0][0]
    assert (row["docked"] == 1.0) == (want["docked"] == "True")
    if want["docked"] == "True":
        assert abs(row["recovery_time_s"] - float(want["recovery_time_s"])) <= 0.1 + 1e-9
    assert abs(row["envelope_time_share"] - float(want["envelope_time_share"])) <= 1 / 2000 + 1e-12
    w = float(want["rest_x_m"])
    assert math.isclose(row["rest_x_m"], w, abs_tol=1e-3)
