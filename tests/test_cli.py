"""Every entry point under experiments/ meets bad input the same way: one line ``error: <key>: ...``
on stderr, exit code 2, no traceback, no work; and no entry point leaves a folder it did not use."""

from __future__ import annotations

import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
import forked  # tests/forked.py: an entry point in its own forked process

pytestmark = pytest.mark.slow  # subprocesses and trainings: the whole file is left out of `make test-fast`

ROOT = Path(__file__).resolve().parent.parent


def _run(script: str, *args: str, cwd: Path, env: dict | None = None):
    """A forked entry point (tests/forked.py); with env, a fresh interpreter (its sitecustomize runs at start-up)."""
    if env is None:
        return forked.run(script, *args, cwd=cwd)
    return subprocess.run([sys.executable, str(ROOT / "experiments" / f"{script}.py"), *args], capture_output=True, text=True,
                          cwd=cwd, timeout=300, env=env)


#: a sitecustomize that makes importing torch fail: bad input is refused before torch is imported (~3 s of a start-up,
#: and the controllers' braking curves or the committed policies are not built or loaded for a refusal either)
NO_TORCH = """import sys
class _NoTorch:
    def find_spec(self, name, path, target=None):
        if name == "torch" or name.startswith("torch."):
            raise ImportError("torch imported before the bad input was refused")
sys.meta_path.insert(0, _NoTorch())
"""


def _cases(tmp: Path):
    # each case its own out_dir: two refusals side by side in one new folder could race on making and removing it
    return [
        ("evaluate", [], r"checkpoint: missing"),
        ("evaluate", [f"checkpoint={tmp / 'nowhere'}"], r"checkpoint: .*nowhere"),
        ("evaluate", [f"checkpoint={tmp}", "episodes=0"], r"episodes: must be an integer >= 1"),
        ("evaluate", [f"checkpoint={tmp}", "deterministic=maybe"], r"deterministic: must be true or false"),
        ("evaluate", [f"checkpoint={tmp}", "scenario_draws=nope"], r"scenario_draws: no conf/scenario/nope\.yaml"),
        ("evaluate", [f"checkpoint={tmp}", "horizon_s=-1"], r"horizon_s: must be a number > 0 or null"),
        ("compare", ["episodes=0", f"out_dir={tmp / 'cmp1'}"], r"episodes: must be an integer >= 1"),
        ("compare", [f"+policies.x={tmp / 'nowhere'}", f"out_dir={tmp / 'cmp2'}"], r"checkpoint .*nowhere.* does not exist"),
        ("compare", ["env.uuv.mass=-1", f"out_dir={tmp / 'cmp3'}"], r"env\.uuv\.mass"),
        ("compare", ["horizon_s=-5", f"out_dir={tmp / 'cmp4'}"], r"horizon_s: must be a number > 0 or null"),
        ("ladder", ["--config-name", "ladder_safe", "stage=validation", f"runs_dir={tmp / 'nowhere'}", "validation=null", f"out_dir={tmp / 'lad1'}"],
         r"validation: stage=validation needs validation draws"),
        ("tune", ["seed=-1", f"out_dir={tmp / 'tun1'}"], r"seed: must be an integer >= 0"),
        ("tune", ["mode=fast", f"out_dir={tmp / 'tun2'}"], r"mode: must be 'nominal' or 'robust'"),
        ("tune", ["mode=robust", "robust.trials=0", f"out_dir={tmp / 'tun3'}"], r"robust\.trials: must be an integer >= 1"),
        ("tune", ["mode=robust", "+robust.searches.pid={controller:pid,space:{kp:[1,2]}}", f"out_dir={tmp / 'tun4'}"], r"robust\.searches\.pid\.controller: not a tunable controller"),
        ("tune", ["mode=robust", "robust.only=[nope]", f"out_dir={tmp / 'tun5'}"], r"robust\.only: 'nope' is not a search"),
        ("tune", ["mode=robust", "+robust.searches.kedt_pid.feasible=some", f"out_dir={tmp / 'tun6'}"], r"robust\.searches\.kedt_pid\.feasible: must be .all. or .envelope., got .some."),
        ("tune", ["mode=robust", "+robust.searches.kedt_pid.nominal_limits={speed:1}", f"out_dir={tmp / 'tun7'}"], r"robust\.searches\.kedt_pid\.nominal_limits\.speed: not a limitable"),
        ("robustness", ["scenarios=[nope]", f"out_dir={tmp / 'rob1'}"], r"scenarios: unknown scenario 'nope'"),
        ("robustness", ["classical=[pid]", f"out_dir={tmp / 'rob2'}"], r"classical\.pid: not a controller of conf/compare\.yaml"),
        ("robustness", ["episodes=0", f"out_dir={tmp / 'rob3'}"], r"episodes: must be an integer >= 1"),
        ("robustness", ["paired.groups=[kedt_pid]", f"out_dir={tmp / 'rob4'}"], r"paired\.groups: .kedt_pid. is not a learned group"),
        ("robustness", ["learned.docking=[no_such_policy]", f"out_dir={tmp / 'rob5'}"], r"no_such_policy"),
        ("reproduce", ["stage=fly", f"out_dir={tmp / 'rep1'}"], r"stage: must be 'all' or 'export'"),
        ("simulate", ["env.friction.mu_s=0.1"], r"env\.friction\.mu_s"),
        ("reproduce", [f"runs_dir={tmp / 'nowhere'}", f"out_dir={tmp / 'rep2'}"], r"runs_dir: run .*nowhere"),
        ("ladder", ["stage=fly", f"out_dir={tmp / 'lad2'}"], r"stage: must be"),
        ("ladder", ["stage=evaluate", f"runs_dir={tmp / 'nowhere'}", f"out_dir={tmp / 'lad3'}"], r"runs_dir: run .*nowhere"),
        ("figures", ["--results", str(tmp / "nowhere")], r"--results: .*nowhere"),
        ("validate", ["tasks=[nope]"], r"tasks: unknown task 'nope'"),
        ("validate", ["algos=[ours,rllib]"], r"algos: unknown algorithm 'rllib'"),
        ("validate", ["eval_episodes=0"], r"eval_episodes: must be an integer >= 1"),
        ("frontier", ["shares=[0.5,1.5]", f"out_dir={tmp / 'fr1'}"], r"shares: a list of numbers in \(0, 1\]"),
        ("frontier", ["plants=initial_position", f"out_dir={tmp / 'fr2'}"], r"plants: the frontier compares plants from one start"),
        ("frontier", [f"robustness_csv={tmp / 'none.csv'}", f"out_dir={tmp / 'fr3'}"], r"robustness_csv: .*none\.csv does not exist"),
        ("lost_plants", ["edges=[0,100,50]", f"out_dir={tmp / 'lp1'}"], r"edges: an ascending list of at least two numbers"),
        ("lost_plants", ["told.base=kedt_pid", f"out_dir={tmp / 'lp2'}"], r"told\.base: not a load-cell tracker"),
        ("lost_plants", ["told.margins=[0.9,1.2]", f"out_dir={tmp / 'lp3'}"], r"told\.margins: a list of numbers in \(0, 1\]"),
        ("lost_plants", ["figure=[nope]", f"out_dir={tmp / 'lp4'}"], r"figure: 'nope' is not a group of the robustness table"),
        ("lost_plants", [f"outcomes_csv={tmp / 'none.csv.gz'}", f"out_dir={tmp / 'lp5'}"], r"outcomes_csv: .*none\.csv\.gz does not exist"),
        ("lost_plants", ["plants=initial_position", f"out_dir={tmp / 'lp6'}"], r"plants: 'compound' or 'compound_tied'"),
        ("lost_plants", ["runs={safe_docking: [safe_docking_seed0]}", f"out_dir={tmp / 'lp7'}"], r"runs\.safe_docking: the name is a group"),
        ("lost_plants", ["runs={probe: []}", f"out_dir={tmp / 'lp8'}"], r"runs: a mapping of group -> a list"),
        ("lost_plants", [f"runs={{probe: [{tmp / 'nowhere'}]}}", f"out_dir={tmp / 'lp9'}"], r"nowhere"),
        ("lost_plants", ["fitted=[kedt_pid]", f"out_dir={tmp / 'lp10'}"], r"fitted: not a load-cell tracker \(kind envelope_load_cell\)"),
    ]


def test_every_entry_point_reports_bad_input_in_one_line_with_exit_code_2(tmp_path):
    cases = _cases(tmp_path)
    no_torch = tmp_path / "no_torch"
    no_torch.mkdir()
    (no_torch / "sitecustomize.py").write_text(NO_TORCH)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in (str(no_torch), os.environ.get("PYTHONPATH")) if p)}
    with ThreadPoolExecutor(2) as pool:
        procs = list(pool.map(lambda c: _run(c[0], *c[1], cwd=tmp_path, env=env), cases))
    # and in the default folder, outputs/<script>/<time>/ with Hydra's .hydra/: one at a time (two new runs side by
    # side could each find the other's new outputs/ and leave it)
    defaults = [("compare", ["episodes=0"], r"episodes: must be"), ("tune", ["seed=-1"], r"seed: must be")]
    cases, procs = cases + defaults, procs + [_run(script, *args, cwd=tmp_path, env=env) for script, args, _ in defaults]
    import re

    # a refusal leaves no folder behind: not the out_dir= it was given (lad1/, rob1/, ...), nor outputs/<script>/<time>/
    # (wsr_ppo.run.cli.RunDirectory), nor a default results folder under the working directory
    assert sorted(p.name for p in tmp_path.iterdir()) == ["no_torch"], sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*"))
    bad = []
    for (script, args, pattern), p in zip(cases, procs):
        lines = p.stderr.strip().splitlines()
        if p.returncode != 2 or len(lines) != 1 or not lines[0].startswith("error: ") or not re.search(pattern, lines[0]):
            bad.append(f"{script} {' '.join(args)}: exit {p.returncode}, stderr {p.stderr.strip()[-300:]!r}")
    assert not bad, "\n".join(bad)


def test_runs_with_run_dir_or_resume_make_no_other_folder(tmp_path):
    run = tmp_path / "runs" / "a"
    assert _run("train", "experiment=smoke", "progress=false", f"run_dir={run}", cwd=tmp_path).returncode == 0
    assert _run("train", f"resume={run}", "total_episodes=12", "progress=false", cwd=tmp_path).returncode == 0
    assert not (tmp_path / "outputs").exists()  # no phantom outputs/train/<algo>/<time>/
    assert (run / ".hydra" / "overrides.yaml").is_file() and (run / ".hydra" / "resumed" / "overrides.yaml").is_file()
    assert not list(tmp_path.rglob("*.log"))  # no empty train.log
    out = tmp_path / "tuned"
    assert _run("tune", f"out_dir={out}", "grids.constant.force=[600.0,650.0]", "~grids.kedt_pid", "~grids.envelope", "~grids.envelope_load_cell", cwd=tmp_path).returncode == 0
    assert sorted(p.name for p in out.iterdir()) == ["constant.csv"] and not (tmp_path / "outputs").exists()
    cmp_out = tmp_path / "compared"
    from omegaconf import OmegaConf

    one = [f"~controllers.{n}" for n in OmegaConf.load(ROOT / "conf" / "compare.yaml")["controllers"] if n != "kedt_pid"]
    assert _run("compare", f"out_dir={cmp_out}", *one, cwd=tmp_path).returncode == 0  # one controller: the folders are the test
    assert sorted(p.name for p in cmp_out.iterdir()) == ["compare.csv", "compare.md", "compare_config.json", "trajectories.csv", "trajectories.png"]
    assert not (tmp_path / "outputs").exists()


def test_a_multirun_job_with_its_own_run_dir_writes_hydra_files_there(tmp_path):
    p = _run("train", "-m", "experiment=smoke", "progress=false", "seed=0,1", f"run_dir={tmp_path}/r" + "${seed}",
             f"hydra.sweep.dir={tmp_path / 'sweep'}", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    for s in (0, 1):
        assert (tmp_path / f"r{s}" / ".hydra" / "config.yaml").is_file() and (tmp_path / f"r{s}" / "policy.ts").is_file()
    assert sorted(x.name for x in (tmp_path / "sweep").iterdir()) == ["multirun.yaml", "multirun_report.csv"]
    import csv

    rows = list(csv.DictReader(open(tmp_path / "sweep" / "multirun_report.csv")))
    assert [r["status"] for r in rows] == ["COMPLETED", "COMPLETED"]
    assert {r["run_dir"] for r in rows} == {str(tmp_path / "r0"), str(tmp_path / "r1")}
    assert all(r["overrides"].startswith("experiment=smoke") and "run_dir=" + str(tmp_path) + "/r${seed}" in r["overrides"] for r in rows)
    assert all(r["eval_success_rate"] != "" for r in rows)
    again = _run("train", "-m", "experiment=smoke", "progress=false", "seed=0", f"run_dir={tmp_path}/r" + "${seed}", "if_exists=skip",
                 f"hydra.sweep.dir={tmp_path / 'sweep2'}", cwd=tmp_path)
    assert again.returncode == 0
    assert [r["status"] for r in csv.DictReader(open(tmp_path / "sweep2" / "multirun_report.csv"))] == ["SKIPPED"]


@pytest.mark.parametrize("script", ["train", "evaluate", "compare", "tune", "robustness", "simulate", "reproduce", "ladder", "validate", "figures", "bench", "model_figures", "frontier", "lost_plants"])
def test_every_entry_point_has_help(script, tmp_path):
    args = ["--help"]
    p = _run(script, *args, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip()


def test_no_entry_point_imports_torch_before_it_loads_a_policy(tmp_path):
    """Importing every entry point loads no torch (~2.5 s of a 4 s start): --help and a refused
    input stay fast, and a bad key is refused before any work (one subprocess for all of them)."""
    code = ("import importlib.util, sys\n"
            f"sys.path.insert(0, {str(ROOT)!r})\n"
            f"for p in sorted(__import__('pathlib').Path({str(ROOT / 'experiments')!r}).glob('*.py')):\n"
            "    spec = importlib.util.spec_from_file_location(p.stem, p)\n"
            "    spec.loader.exec_module(importlib.util.module_from_spec(spec))\n"
            "    print(p.stem, 'torch' in sys.modules)\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert p.returncode == 0, p.stderr
    seen = dict(line.split() for line in p.stdout.splitlines())
    assert len(seen) >= 13 and "train" in seen and "ladder" in seen, seen
    first = next((name for name, loaded in seen.items() if loaded == "True"), None)  # those after it inherit its torch
    assert first is None, f"experiments/{first}.py imports torch when it is imported"


def test_compare_names_the_plant_keys_a_policy_was_not_trained_on():
    sys.path.insert(0, str(ROOT / "experiments"))
    from compare import env_differences

    from envs import load_preset

    here = load_preset("towing")
    trained = here.replace(**{"episode.max_steps": 500, "hydro.bias": 50.0, "reward.k1": 1.0, "scenario.x0_range": 0.2,
                              "episode.terminate_on_success": False})
    assert env_differences(trained, here) == [("hydro.bias", 50.0, 100.0), ("episode.max_steps", 500, 1000)]
    assert env_differences(here, here) == []
