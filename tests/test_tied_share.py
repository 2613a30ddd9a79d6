"""scenario.tied_share: a training mixture of the two compound plant families (thrust independent
or tied to the perturbed drag), envs.scenarios.draw_plant."""

import numpy as np
import pytest

from envs.arresting_gear import ArrestingGearVectorEnv
from envs.params import load_preset
from envs.scenarios import draw, draw_plant, env_generators, perturbed_values

COMPOUND = {"scenario.perturb": {"hydro.drag_coeff": 0.1, "hydro.thrust": 0.1, "uuv.mass": 0.1, "friction.mu_c": 0.1},
            "scenario.x0_range": 0.3, "scenario.v0_range": 0.03}


def _tied(vals: dict) -> bool:
    return bool(np.isclose(vals["hydro.thrust"], vals["hydro.drag_coeff"] * vals["hydro.rel_water_speed"] ** 2, rtol=1e-12))


def test_a_share_of_one_draws_the_tied_plant_of_the_same_uniforms_and_zero_draws_nothing_more():
    p = load_preset("towing", **COMPOUND)
    tied, one = p.replace(**{"scenario.thrust": "tied"}), p.replace(**{"scenario.tied_share": 1.0})
    for a, b, c in zip(env_generators(7, range(30)), env_generators(7, range(30)), env_generators(7, range(30))):
        assert draw_plant(one, a) == draw_plant(tied, b)  # the first plant: the same uniforms, the thrust tied
        draw(p, c)
        assert a.random() != c.random()  # ... and one more uniform was drawn for it
    for a, b in zip(env_generators(3, range(30)), env_generators(3, range(30))):  # the default: as before the switch
        x0, v0, vals = draw_plant(p, a)
        y0, w0, factors = draw(p, b)
        assert (x0, v0, vals) == (y0, w0, perturbed_values(p, factors)) and not _tied(vals)
        assert a.random() == b.random()


def test_a_share_of_a_half_ties_about_half_the_plants_and_leaves_the_others_as_drawn():
    p = load_preset("towing", **{**COMPOUND, "scenario.tied_share": 0.5})
    rngs, again = env_generators(11, range(2000)), env_generators(11, range(2000))
    n_tied = 0
    for a, b in zip(rngs, again):
        x0, v0, vals = draw_plant(p, a)
        y0, w0, factors = draw(p, b)
        is_tied = bool(b.random() < 0.5)
        assert (x0, v0) == (y0, w0) and vals == perturbed_values(p, factors, is_tied) and _tied(vals) == is_tied
        n_tied += is_tied
    assert 900 <= n_tied <= 1100  # Binomial(2000, 0.5): +-4.5 sigma
    env = ArrestingGearVectorEnv(2000, p, autoreset_mode="disabled")  # the vector env draws the same plants
    env.reset(seed=11)
    v = env.values
    share = np.isclose(v["hydro.thrust"], v["hydro.drag_coeff"] * v["hydro.rel_water_speed"] ** 2, rtol=1e-12).mean()
    assert share == n_tied / 2000


@pytest.mark.parametrize("value, message", [(1.5, "must be in [0, 1]"), (-0.1, "must be in [0, 1]")])
def test_a_share_outside_zero_one_is_refused_naming_the_key(value, message):
    with pytest.raises(ValueError, match=r"scenario\.tied_share") as e:
        load_preset("towing", **{**COMPOUND, "scenario.tied_share": value})
    assert message in str(e.value)


def test_a_share_with_every_thrust_tied_already_is_refused():
    with pytest.raises(ValueError, match=r"scenario\.tied_share.*tied already"):
        load_preset("towing", **{**COMPOUND, "scenario.thrust": "tied", "scenario.tied_share": 0.5})
