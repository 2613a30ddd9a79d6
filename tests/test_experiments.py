"""The experiment entry points run and write what they promise."""

import csv
from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from envs import ConfigError, from_dict
from omegaconf import OmegaConf
import forked  # tests/forked.py: an entry point in its own forked process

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


@pytest.mark.slow
def test_simulate_main_job_writes_plot_and_csv(tmp_path):
    r = forked.run("simulate", f"hydra.run.dir={tmp_path}", timeout=120)
    assert r.returncode == 0, r.stderr
    for name in ("trajectories.png", "trajectories.csv", "trajectories_summary.csv"):
        assert (tmp_path / name).stat().st_size > 0
    rows = list(csv.DictReader(open(tmp_path / "trajectories_summary.csv")))
    # the bang-hold-coast search docks the towing preset (measured: 81.4 s, above the time-optimal
    # bound of 78.1 s); its recovery time is the first step of its trajectory inside the success box
    k = [i for i, r in enumerate(rows) if r["controller"].startswith("bang-hold-coast")][0]
    bhc = rows[k]
    assert bhc["success"] == "True" and float(bhc["recovery_time_s"]) == pytest.approx(81.4, abs=0.05)
    traj = np.genfromtxt(tmp_path / "trajectories.csv", delimiter=",", names=True)
    x, v = traj[f"x{k}"], traj[f"v{k}"]  # genfromtxt drops the brackets of "x[k]"
    first = int(np.argmax((np.abs(x) < 0.1) & (np.abs(v) < 0.01)))
    assert float(bhc["recovery_time_s"]) == pytest.approx(traj["t_s"][first], abs=1e-9)
    low = [r for r in rows if r["controller"] == "constant 100 N"][0]
    assert low["success"] == "False"
