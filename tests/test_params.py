"""Parameters: presets load, are typed, and invalid values fail naming the key."""

import pytest

from envs import ArrestingGearVectorEnv, ConfigError, EnvParams, from_dict, load_preset
from envs.params import PERTURBABLE, preset_dict


def test_presets_load_and_differ():
    tow, lit = load_preset("towing"), load_preset("literal")
    assert isinstance(tow, EnvParams)
    assert tow.hydro.mode == "towing" and lit.hydro.mode == "literal"
    # literal inherits everything else from towing (Hydra-style defaults list)
    assert lit.friction == tow.friction and lit.drive == tow.drive
    assert tow.drag_coeff == pytest.approx(1450.0 / 0.25**2)


def test_env_exposes_typed_params():
    env = ArrestingGearVectorEnv(2, "literal")
    assert env.params.uuv.mass == 450000.0
    assert env.params.get("friction.mu_s") == 0.37


@pytest.mark.parametrize(
    "key,value,match",
    [
        ("uuv.mass", 0.0, "env.uuv.mass"),
        ("uuv.mass", -1.0, "env.uuv.mass"),
        ("episode.dt", 0.0, "env.episode.dt"),
        ("episode.dt", -0.1, "env.episode.dt"),
        ("friction.mu_s", 0.2, "env.friction.mu_s"),  # below mu_c = 0.30
        ("drive.force_max", -5.0, "env.drive.force_max"),
        ("drive.current_max", 0.0, "env.drive.current_max"),
        ("drive.supply_pressure", -1.0, "env.drive.supply_pressure"),
        ("episode.safe_v_max", -1.0, "env.episode.safe_v_max"),
        ("episode.max_steps", 0, "env.episode.max_steps"),
        ("hydro.mode", "sideways", "env.hydro.mode"),
        ("drive.model", "magic", "env.drive.model"),
        ("uuv.mass", "heavy", "env.uuv.mass"),
        ("episode.max_steps", 10.5, "env.episode.max_steps"),
        ("reward.use_pbrs", "yes", "env.reward.use_pbrs"),
        ("drive.eta_m", 1.2, "env.drive.eta_m"),
        ("reward.gamma", 1.5, "env.reward.gamma"),
        ("scenario.perturb", {"friction.nonsense": 0.1}, "env.scenario.perturb.friction.nonsense"),
        ("scenario.perturb", {"friction.mu_s": 1.5}, "env.scenario.perturb.friction.mu_s"),
        ("uuv.mass", float("nan"), "env.uuv.mass"),
    ],
)
def test_invalid_values_name_the_key(key, value, match):
    with pytest.raises(ConfigError, match=match.replace(".", r"\.")):
        load_preset("towing", **{key: value})


def test_unknown_preset_and_keys():
    with pytest.raises(ConfigError, match="unknown preset 'nope'"):
        load_preset("nope")
    with pytest.raises(ConfigError, match=r"env\.friction\.mu_x: unknown"):
        load_preset("towing", **{"friction.mu_x": 0.1})
    d = preset_dict("towing")
    d["friction"]["colour"] = "red"
    with pytest.raises(ConfigError, match=r"env\.friction\.colour: unknown key"):
        from_dict(d)
    d = preset_dict("towing")
    del d["uuv"]["mass"]
    with pytest.raises(ConfigError, match=r"env\.uuv\.mass: missing"):
        from_dict(d)
    d = preset_dict("towing")
    d["weather"] = {}
    with pytest.raises(ConfigError, match=r"env\.weather: unknown section"):
        from_dict(d)


def test_perturbable_names_exist():
    p = load_preset("towing")
    for name in PERTURBABLE:
        p.get(name)  # raises AttributeError if a name is stale
