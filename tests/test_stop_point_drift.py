"""algo.features: stop_point_drift, the stop point of the plant the load cell measures
(wsr_ppo/algos/features.py): against the closed form of envs.braking, the simulator's own coast, the
limit it is held at, and a switch that changes only that feature."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from envs import load_preset
from envs.braking import CoastModel
from envs.hydrodynamics import net_hydro_force
from test_docking import coast_to_rest
from test_history import _compose
from wsr_ppo.algos.features import StopPointDriftFeature, StopPointFeature
from wsr_ppo.run.config import ConfigError, settings

P = load_preset("towing")
SCALE = 2.5e-4  # m/s^2, the drift input's unit in the probes


def _obs(p, x, v, H):
    """Normalised [x, v, drift / SCALE] for a plant whose net hydrodynamic force at v is H [N]."""
    return torch.tensor(np.column_stack((x / p.reward.x_max, v / p.reward.v_max, H / P.uuv.mass / SCALE)), dtype=torch.float64)


def _H(p, v):
    return net_hydro_force(v, p.hydro.thrust, p.drag_coeff, p.hydro.rel_water_speed, p.hydro.bias, True)


X, V = np.array([2.4, 1.5, 0.6, 0.3, 0.1]), np.array([-0.05, -0.03, -0.012, -0.006, 0.0])


@pytest.mark.parametrize("bias", [100.0, 50.0, 180.0])  # N: the nominal plant's outward push at rest, less, more
def test_the_feature_is_the_closed_form_stop_point_of_the_plant_whose_drift_it_reads(bias):
    plant = P.replace(**{"hydro.bias": bias})
    feat = StopPointDriftFeature(P, SCALE).double()  # the controller's nominal constants; the drift is the plant's
    out = feat(_obs(P, X, V, _H(plant, V)))
    np.testing.assert_allclose(out[:, :3].numpy(), _obs(P, X, V, _H(plant, V)).numpy())
    np.testing.assert_allclose(out[:, 3].numpy() * P.reward.x_max, CoastModel.nominal(plant).stop_point(X, V), rtol=1e-9, atol=1e-12)
    if bias == 100.0:  # on the nominal plant it is the nominal feature
        nominal = StopPointFeature(P)(torch.tensor(np.column_stack((X / 2.5, V / 0.05)), dtype=torch.float32))
        np.testing.assert_allclose(out[:, 3].numpy(), nominal[:, 2].numpy(), rtol=1e-5)


def test_it_is_where_the_simulator_comes_to_rest_with_a_slack_cable_on_a_plant_with_less_push():
    plant = P.replace(**{"hydro.bias": 50.0, "episode.max_steps": 4000, "episode.terminate_on_success": False})
    v0 = np.array([-0.05, -0.03, -0.01])
    predicted = StopPointDriftFeature(P, SCALE).double()(_obs(P, np.full(3, 3.0), v0, _H(plant, v0)))[:, 3].numpy() * 2.5
    nominal = CoastModel.nominal(P).stop_point(np.full(3, 3.0), v0)
    rest = coast_to_rest(plant, 3.0, v0, 4000)
    np.testing.assert_allclose(rest, predicted, atol=5e-4)  # within one step's travel at the end
    assert (nominal - rest > [0.2, 0.15, 0.05]).all()  # the nominal stop point is 5-23 cm short of it


def test_a_plant_without_outward_push_is_held_at_the_coast_of_no_push():
    """Drift <= the drag's pull at the current speed: A is held at A_MIN, the limit of the coast
    m / c ln(r2 / (r2 - s)) with r2 = 2 u_w (the drag's own root) as A -> 0+."""
    feat = StopPointDriftFeature(P, SCALE).double()
    v = np.array([-0.05, -0.02])
    for H in (_H(P, v) - 100.0, _H(P, v) - 5000.0):  # no push, and a strongly inward one
        out = feat(_obs(P, np.array([2.0, 1.0]), v, H))[:, 3].numpy() * 2.5
        c, r2 = P.drag_coeff, 2 * P.hydro.rel_water_speed
        limit = np.array([2.0, 1.0]) - P.uuv.mass / c * np.log(r2 / (r2 + v))
        assert np.isfinite(out).all()
        np.testing.assert_allclose(out, limit, atol=5e-3)  # A = 0.1 N instead of 0: within 5 mm
    assert (limit < CoastModel.nominal(P).stop_point(np.array([2.0, 1.0]), v)).all()


def test_it_holds_the_speed_where_the_numpy_model_does_takes_one_observation_and_needs_the_towing_model():
    plant = P.replace(**{"hydro.bias": 50.0})
    model = CoastModel.nominal(plant)
    feat = StopPointDriftFeature(P, SCALE).double()
    x, v = np.array([1.0, 1.0, 1.0]), np.array([-2.0 * model.r2, -0.99 * model.r2, -0.5 * model.r2])  # beyond the formula's range, at its edge
    c, s = P.drag_coeff, -v  # the coast's polynomial A + B s - c s^2 (the towing law's, for s < u_w) at every speed
    out = feat(_obs(P, x, v, 50.0 + 2 * c * P.hydro.rel_water_speed * s - c * s * s))
    assert out.shape == (3, 4) and torch.isfinite(out).all() and float(out[0, 3]) == pytest.approx(float(out[1, 3]), rel=1e-9)  # held at 0.99 r2
    np.testing.assert_allclose(out[:, 3].numpy() * 2.5, model.stop_point(x, v), rtol=1e-9)
    one = _obs(P, np.array([0.4]), np.array([-0.01]), _H(plant, np.array([-0.01])))
    single = feat(one[0])  # one observation, as policy.ts takes it
    assert single.shape == (4,)
    torch.testing.assert_close(single, feat(one)[0])
    with pytest.raises(ValueError, match=r"^env\.hydro\.mode: the stop point of the measured drift needs the towing model$"):
        StopPointDriftFeature(load_preset("literal"), SCALE)


def test_the_switch_needs_the_load_cell_and_changes_only_that_feature():
    from wsr_ppo.run.train import PPOAgent

    base = ["experiment=safe_docking", "algo.history=40", "algo.history_pull=true", "algo.history_response=false", "algo.history_pull_scale=2.5e-4"]
    a, b = settings(_compose(*base)), settings(_compose(*base, "algo.features=stop_point_drift"))
    assert a.algo["features"] == "stop_point"
    assert {k: v for k, v in b.cfg["algo"].items() if a.cfg["algo"].get(k) != v} == {"features": "stop_point_drift"}
    pa, pb = PPOAgent(a), PPOAgent(b)
    assert isinstance(pb.actor.mu[0], StopPointDriftFeature) and isinstance(pb.critic.v[0], StopPointDriftFeature)
    assert isinstance(pb.cost_critic.v[0], StopPointDriftFeature) and pb.actor.mu[0].pull_scale == 2.5e-4
    assert [q.shape for q in pa.actor.parameters()] == [q.shape for q in pb.actor.parameters()]  # one input for another
    for bad in (["experiment=safe_docking", "algo.features=stop_point_drift"],
                ["experiment=safe_docking", "algo.history=40", "algo.features=stop_point_drift"]):
        with pytest.raises(ConfigError, match=r"^algo\.features: stop_point_drift reads the load cell's drift estimate"):
            settings(_compose(*bad))


# under mutmut (its copy of the tree, mutants/) forward is wrapped in a trampoline TorchScript cannot
# compile; the feature's maths are tested in eager mode above, against every mutant
@pytest.mark.skipif(Path(__file__).resolve().parent.parent.name == "mutants", reason="TorchScript cannot compile mutmut's trampolines")
@pytest.mark.filterwarnings("ignore:.*torch.jit:DeprecationWarning")
def test_the_exported_policy_computes_the_feature_from_the_physical_drift(tmp_path):
    from wsr_ppo.algos.networks import Actor
    from wsr_ppo.run.export import export_torchscript

    torch.manual_seed(0)
    actor = Actor(obs_dim=3, features=StopPointDriftFeature(P, SCALE), extra=1, history=40, history_pull=True, history_response=False,
                  history_pull_scale=SCALE)
    with torch.no_grad():
        actor.mu[-1].weight.mul_(100.0)
    ts = torch.jit.load(str(export_torchscript(actor, P, tmp_path / "policy.ts")))
    drift = _H(P.replace(**{"hydro.bias": 50.0}), V) / P.uuv.mass  # m/s^2
    state = torch.tensor(np.column_stack((X, V, drift)), dtype=torch.float32)
    want = ((actor.mu(_obs(P, X, V, drift * P.uuv.mass).float()).clamp(-1, 1)[:, 0] + 1) * 900.0).detach()
    torch.testing.assert_close(ts(state), want)
