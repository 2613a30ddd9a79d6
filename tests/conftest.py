import os

# One intra-op thread per test process (and the subprocesses they start): `make test` runs two
# processes on two cores, and OpenMP pools of two threads each spin against each other (measured:
# the committed-policy test, small forward passes, 13 s alone and 73 s beside another worker).
# Runs set their own torch_threads (1) either way; no result depends on it.
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import json
from pathlib import Path

import numpy as np
import pytest

from envs import ArrestingGearVectorEnv, load_preset


def pytest_collection_modifyitems(config, items):
    """Under make mutation (mutmut sets MUTANT_UNDER_TEST to the mutant's name), the selected tests
    run cheapest first by the durations of mutmut's stats run: with ``-x`` a mutant stops at its first
    failing test, so a slip in the plant that test_physics kills in 0.01 s no longer waits behind
    the 20 s controller tests that sort before it. The order changes no verdict, only the time."""
    mutant = os.environ.get("MUTANT_UNDER_TEST", "")
    stats = Path(__file__).resolve().parent.parent / "mutmut-stats.json"
    if mutant in ("", "stats", "list_all_tests") or not stats.is_file():
        return
    seconds = json.loads(stats.read_text()).get("duration_by_test", {})
    items.sort(key=lambda item: seconds.get(item.nodeid, 0.0))


@pytest.fixture
def towing():
    return load_preset("towing")


def run_forces(params, forces, x0=None, v0=None, n=1):
    """Step a DISABLED-autoreset env through a sequence of command forces [N] (shape (T,) or
    (T, n)); returns {info key: array (T, n)}."""
    env = ArrestingGearVectorEnv(n, params, autoreset_mode="disabled")
    state = {}
    if x0 is not None:
        state["x"] = x0
    if v0 is not None:
        state["v"] = v0
    env.reset(seed=0, options={"state": state} if state else None)
    out = {}
    fmax = params.drive.force_max
    for f in np.asarray(forces, dtype=float):
        a = np.broadcast_to(2.0 * f / fmax - 1.0, (n,)).reshape(n, 1)
        _, r, term, trunc, info = env.step(a)
        info = dict(info, reward=r, terminated=term, truncated=trunc)
        for k, val in info.items():
            if isinstance(val, np.ndarray) and val.shape == (n,):
                out.setdefault(k, []).append(val.copy())
    return {k: np.array(v) for k, v in out.items()}


@pytest.fixture
def run():
    return run_forces
