"""The exported policies work on their own: policy.ts takes one state or a batch and returns a plain
tensor; policy.onnx is one self-contained file."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
import torch

from envs import load_preset
from wsr_ppo.run.export import export_onnx, export_torchscript
from wsr_ppo.algos.networks import Actor
import forked  # tests/forked.py: an entry point in its own forked process

P = load_preset("towing")


def _actor():
    torch.manual_seed(0)
    a = Actor()
    with torch.no_grad():  # an actor whose mean saturates somewhere, so the clip is exercised
        a.mu[-1].weight.mul_(5000.0)
    return a


@pytest.mark.filterwarnings("ignore:.*torch.jit.load.*:DeprecationWarning")
def test_torchscript_takes_one_state_or_a_batch_and_returns_forces_without_grad(tmp_path):
    actor = _actor()
    policy = torch.jit.load(str(export_torchscript(actor, P, tmp_path / "policy.ts")))
    one = policy(torch.tensor([2.5, 0.0]))
    batch = policy(torch.tensor([[2.5, 0.0], [0.3, -0.04], [-0.2, 0.01]]))
    assert one.shape == () and batch.shape == (3,)
    assert not one.requires_grad and not batch.requires_grad
    assert batch.numpy()[0] == pytest.approx(one.item())
    a, _ = actor.act(torch.tensor([[1.0, 0.0], [0.12, -0.8], [-0.08, 0.2]]), deterministic=True)
    np.testing.assert_allclose(batch.numpy(), ((a[:, 0] + 1) * 900.0).numpy(), atol=1e-3)
    assert batch.min() >= 0.0 and batch.max() <= 1800.0 and ((batch == 0.0) | (batch == 1800.0)).any()  # clipped


def test_torchscript_export_silences_only_torchs_own_deprecation_notice_and_copies_the_actor(tmp_path):
    import warnings

    actor = _actor()
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        export_torchscript(actor, P, tmp_path / "policy.ts")
    assert not [w for w in seen if "torch.jit" in str(w.message)], [str(w.message) for w in seen]
    from wsr_ppo.run.export import DeployedPolicy

    deployed = DeployedPolicy(actor, P)
    state = torch.tensor([[1.0, -0.02]])
    before = deployed(state)
    with torch.no_grad():
        actor.mu[0].weight.zero_()  # training goes on: the deployed policy keeps its own copy
    torch.testing.assert_close(deployed(state), before)


@pytest.mark.slow
def test_onnx_is_one_file_that_runs_after_being_copied_alone(tmp_path):
    ort = pytest.importorskip("onnxruntime")
    pytest.importorskip("onnxscript")
    actor = _actor()
    export_onnx(actor, P, tmp_path / "policy.onnx")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["policy.onnx"]
    (tmp_path / "elsewhere").mkdir()
    shutil.copy(tmp_path / "policy.onnx", tmp_path / "elsewhere" / "policy.onnx")
    (tmp_path / "policy.onnx").unlink()
    state = np.array([[2.5, 0.0], [0.3, -0.04]], dtype=np.float32)
    (force,) = ort.InferenceSession(str(tmp_path / "elsewhere" / "policy.onnx")).run(None, {"state": state})
    a, _ = actor.act(torch.from_numpy(state) / torch.tensor([2.5, 0.05]), deterministic=True)
    np.testing.assert_allclose(force, ((a[:, 0] + 1) * 900.0).numpy(), atol=1e-3)


@pytest.mark.slow
def test_onnx_export_prints_nothing(tmp_path):
    pytest.importorskip("onnxscript")
    p = forked.run("train", "experiment=smoke", "progress=false", "onnx=true",
                   f"run_dir={tmp_path / 'run'}", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stderr.strip() == "", p.stderr
    assert [l.split()[0] for l in p.stdout.splitlines()] == ["starting", "trained", "outputs"]
    assert (tmp_path / "run" / "policy.onnx").is_file() and not list((tmp_path / "run").glob("*.data"))


# ----------------------------------------------------------------------------- a Gymnasium run's policy
def _gym_policy(enabled: bool, action_map: str = "affine"):
    from wsr_ppo.rollout.gym_env import Spaces
    from wsr_ppo.rollout.normalization import ObsNormalizer

    torch.manual_seed(1)
    actor = Actor(3, 2, hidden=(8,))
    with torch.no_grad():
        actor.mu[-1].weight.mul_(500.0)  # means beyond [-1, 1]: the clips are exercised
    norm = ObsNormalizer((3,), enabled, 2.0)
    norm.rms.mean, norm.rms.var = np.array([1.0, -2.0, 0.5]), np.array([4.0, 0.25, 0.0])  # a constant third observation: var 0
    return actor, norm, Spaces(3, 2, np.array([-2.0, 0.0]), np.array([2.0, 10.0]), action_map)


@pytest.mark.parametrize("enabled", [True, False], ids=["normalised", "raw"])
@pytest.mark.parametrize("action_map", ["affine", "clip"])
def test_the_gym_policy_freezes_the_training_normalisation_and_maps_onto_the_bounds_by_hand(enabled, action_map):
    from wsr_ppo.run.export import DeployedGymPolicy

    actor, norm, spaces = _gym_policy(enabled, action_map)
    raw = np.array([[1.0, -2.0, 0.5], [9.0, 3.0, -0.5], [-5.0, -2.5, 40.0]], np.float32)
    o = np.clip((raw - norm.rms.mean) / np.sqrt(norm.rms.var + 1e-8), -2.0, 2.0) if enabled else raw  # clip 2: the third row is cut
    assert np.isfinite(o).all()
    mu = actor.mu(torch.tensor(o, dtype=torch.float32)).detach().numpy().astype(np.float64)
    want = (spaces.low + (np.clip(mu, -1.0, 1.0) + 1.0) * 0.5 * (spaces.high - spaces.low) if action_map == "affine"
            else np.clip(mu, spaces.low, spaces.high))
    policy = DeployedGymPolicy(actor, norm, spaces)
    with torch.no_grad():
        actor.mu[0].weight.zero_()  # the trainer goes on training: the deployed policy keeps its own copy
    assert all(b.dtype == torch.float32 for b in policy.buffers())
    np.testing.assert_allclose(policy(torch.from_numpy(raw)).numpy(), want, rtol=1e-5, atol=1e-6)
    assert ((want == spaces.low) | (want == spaces.high)).any() and not ((want == spaces.low) | (want == spaces.high)).all()
    np.testing.assert_allclose(policy(torch.from_numpy(raw[1])).numpy(), want[1], rtol=1e-5, atol=1e-6)


@pytest.mark.filterwarnings("ignore:.*torch.jit.load.*:DeprecationWarning")
def test_export_gym_policy_writes_policy_ts_atomically_and_it_computes_the_same(tmp_path):
    from wsr_ppo.run.export import DeployedGymPolicy, export_gym_policy

    actor, norm, spaces = _gym_policy(True)
    path = export_gym_policy(actor, norm, spaces, tmp_path / "policy.ts")
    assert path == tmp_path / "policy.ts" and sorted(p.name for p in tmp_path.iterdir()) == ["policy.ts"]  # no .tmp left, no onnx asked
    obs = torch.tensor([[1.0, -2.0, 0.5], [9.0, 3.0, -0.5]])
    torch.testing.assert_close(torch.jit.load(str(path))(obs), DeployedGymPolicy(actor, norm, spaces)(obs))


def test_onnx_available_reports_whether_both_exporter_modules_are_installed(monkeypatch):
    import importlib.util

    from wsr_ppo.run.export import onnx_available

    asked = []
    monkeypatch.setattr(importlib.util, "find_spec", lambda name: asked.append(name) or object())
    assert onnx_available() is True and asked == ["onnx", "onnxscript"]
    for missing in ("onnx", "onnxscript"):
        monkeypatch.setattr(importlib.util, "find_spec", lambda name, m=missing: None if name == m else object())
        assert onnx_available() is False


# ----------------------------------------------------------------------------- committed policies
def test_commit_policy_writes_the_actor_its_config_and_the_index_row_replacing_only_its_own(tmp_path):
    from wsr_ppo.run import checkpoint
    from wsr_ppo.run.export import INDEX_HEAD, commit_policy

    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    actor = Actor()
    checkpoint.save(run / checkpoint.IN_RUN, {"config": {"seed": 3}, "actor": actor.state_dict(), "episodes": 42, "critic": {"x": 1}})
    (run / "policy.ts").write_bytes(b"ts bytes")
    pol = tmp_path / "new" / "policies"  # made with its parents
    size_b = commit_policy(run, pol, "b_seed3", "the | second", "python train.py seed=3", "by hand")
    commit_policy(run, pol, "a_seed0", "first", "python train.py seed=0", "by hand")
    size = commit_policy(run, pol, "b_seed3", "second, again", "python train.py seed=3", "again")  # its row replaced, a_seed0's kept
    saved = checkpoint.load(pol / "b_seed3.pt")
    assert sorted(saved) == ["actor", "config", "episodes", "format"] and saved["config"] == {"seed": 3} and saved["episodes"] == 42  # no critic
    assert all(torch.equal(saved["actor"][k], v) for k, v in actor.state_dict().items())
    assert (pol / "b_seed3.ts").read_bytes() == b"ts bytes"
    assert size == size_b == (pol / "b_seed3.pt").stat().st_size + len(b"ts bytes")
    kib = f"{size / 1024:.0f} KiB"
    assert (pol / "index.md").read_text().splitlines() == INDEX_HEAD + [
        f"| `a_seed0` | first | `python train.py seed=0` | by hand | {kib} |",
        f"| `b_seed3` | second, again | `python train.py seed=3` | again | {kib} |"]
    commit_policy(run, pol, "c", "the | pipe", "cmd", "x")
    assert "| `c` | the  pipe | `cmd` | x |" in (pol / "index.md").read_text()  # a '|' in what would break the table


def test_commit_policy_of_a_run_without_torchscript_writes_the_pt_alone_and_says_so(tmp_path):
    from wsr_ppo.run import checkpoint
    from wsr_ppo.run.export import commit_policy

    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    checkpoint.save(run / checkpoint.IN_RUN, {"config": {"seed": 0}, "actor": Actor().state_dict(), "episodes": 7})
    pol = tmp_path / "policies"
    pol.mkdir()
    (pol / "d_seed0.ts").write_bytes(b"an older actor's")  # from an earlier export under the same name
    size = commit_policy(run, pol, "d_seed0", "curve", "cmd", "x")
    assert sorted(p.name for p in pol.iterdir()) == ["d_seed0.pt", "index.md"]  # the stale .ts is gone
    assert size == (pol / "d_seed0.pt").stat().st_size
    assert "| `d_seed0` | curve (no .ts: the run wrote no policy.ts) | `cmd` | x |" in (pol / "index.md").read_text()
