"""The experiment entry points run and write what they promise."""

import subprocess
import sys
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from envs import ConfigError, from_dict
from omegaconf import OmegaConf

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("preset,mode", [("towing", "towing"), ("literal", "literal")])
def test_hydra_env_group_composes_to_params(preset, mode):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose(config_name="simulate", overrides=[f"env={preset}"])
    p = from_dict(OmegaConf.to_container(cfg.env, resolve=True))
    assert p.hydro.mode == mode


def test_hydra_override_of_a_bad_value_names_the_key():
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose(config_name="simulate", overrides=["env.uuv.mass=-3"])
    with pytest.raises(ConfigError, match=r"env\.uuv\.mass"):
        from_dict(OmegaConf.to_container(cfg.env, resolve=True))


def test_simulate_main_job_writes_plot_and_csv(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "experiments" / "simulate.py"), f"hydra.run.dir={tmp_path}"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    for name in ("trajectories.png", "trajectories.csv", "trajectories_summary.csv"):
        assert (tmp_path / name).stat().st_size > 0
    summary = (tmp_path / "trajectories_summary.csv").read_text().splitlines()
    assert summary[0].startswith("controller,success,recovery_time_s")
    # the bang-hold-coast search docks the towing preset (measured: 81.4 s)
    bhc = [line for line in summary if line.startswith("bang-hold-coast")][0].split(",")
    assert bhc[1] == "True" and 60.0 < float(bhc[2]) < 100.0
