# wsr-ppo: `make help` lists the targets.
SHELL := /bin/bash
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
# torch is installed first, pinned, so that pip never resolves a loose `torch` itself (on Linux
# that pulls a multi-GB CUDA build). On this machine torch==2.13.0 is a local CPU wheel. Elsewhere
# keep the pin and add PyTorch's CPU wheel index, e.g.
#   make test TORCH_PIP_ARGS="--index-url <PyTorch CPU wheel index>"
# or choose another release with TORCH_SPEC="torch==2.x.y".
TORCH_SPEC ?= torch==2.13.0
TORCH_PIP_ARGS ?=
STAMP := $(VENV)/.installed
# Hydra's Optuna sweeper (conf/hparams_search/), without its dependencies: its metadata caps
# optuna < 3, for distribution classes that the optuna the project uses (>= 4) still ships.
OPTUNA_SWEEPER := hydra-optuna-sweeper==1.3.0
# Where the trainings of every multi-run job (reproduce, ladder, ladder-safe, validate) run: a
# launcher of conf/hydra/launcher/ or Hydra's: local_parallel (joblib, 2 at a time), submitit_local,
# slurm, ray_cpu; its settings in LAUNCH_ARGS, e.g. make ladder LAUNCHER=slurm LAUNCH_ARGS=hydra.launcher.partition=cpu
LAUNCHER ?= local_parallel
LAUNCH_ARGS ?=
LAUNCH := hydra/launcher=$(LAUNCHER) $(LAUNCH_ARGS)

.DEFAULT_GOAL := help
.PHONY: help install run smoke test test-fast mutation bench validate model-figures simulate tune robustness frontier lost-plants compare figures ladder ladder-safe reproduce clean

help: ## list the targets
	@grep -E '^[a-zA-Z_-]+:.*## ' $(MAKEFILE_LIST) | awk 'BEGIN {FS = ":.*## "}; {printf "  make %-14s %s\n", $$1, $$2}'

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -c "import torch" 2>/dev/null || $(PY) -m pip install -q "$(TORCH_SPEC)" $(TORCH_PIP_ARGS)
	$(PY) -m pip install -q -e ".[dev,export,launchers]"
	$(PY) -m pip install -q --no-deps "$(OPTUNA_SWEEPER)"
	touch $(STAMP)

install: $(STAMP) ## create .venv and install the project with its dev, export and launchers extras

run: $(STAMP) ## the main job: the paper's training run (Table 4, ~4 min on 2 cores), prints where its outputs are
	$(PY) experiments/train.py experiment=paper

smoke: $(STAMP) ## a training run of a few seconds (experiment=smoke), same outputs as run
	$(PY) experiments/train.py experiment=smoke

simulate: $(STAMP) ## open-loop simulator demo (constant tensions, bang-hold-coast), no learning
	$(PY) experiments/simulate.py

# The full suite on TEST_JOBS processes (pytest-xdist); test-fast is the developer loop: the tests
# not marked slow (the maths, the simulator, the update on fixed batches), under a minute on the earlier sessions' machine (464 tests in 2 min 0 s on a clean clone of eda5488 on 2026-12-17's slower one).
# Every run ends with its 25 slowest tests (--durations), so that each CI log says where the time went.
TEST_JOBS ?= 2
test: $(STAMP) ## create .venv if missing, install, run the test suite (what CI runs)
	$(PY) -m pytest -n $(TEST_JOBS) --dist worksteal --durations=25

test-fast: $(STAMP) ## the fast tier: every test not marked slow (-m "not slow"), ~1-2 min
	$(PY) -m pytest -n $(TEST_JOBS) -m "not slow"

# Mutation testing (not in CI): mutmut plants small bugs in the core modules ([tool.mutmut] in
# pyproject.toml), one at a time in a copy of the tree (mutants/), and runs the fast tier against
# each; the report lists every survivor not explained in docs/results/mutation/equivalent.yaml or
# slow_only.yaml. Five parts, each its own mutmut run and report (docs/results/mutation/<part>/, the
# parts in experiments/mutation_report.py): algos (wsr_ppo/algos), loop (rollout, run, analysis),
# plant-step (envs/arresting_gear's step path), plant-setup (its construction and reset, braking),
# physics (the other envs modules); e.g. make mutation PART=plant-step. Each stays within ~15 min.
# The parts share one mutants/ (mutmut's per-test coverage is collected once, by the first part).
# One thread per test process: a forked child that inherits an OpenMP pool spins until mutmut's CPU limit.
PART ?= algos loop plant-step plant-setup physics
mutation: $(STAMP) ## mutation testing of the core modules with the fast tests -> docs/results/mutation/<part>/ (5 parts, PART=algos|loop|plant-step|plant-setup|physics)
	$(PY) -m pip install -q -e ".[dev,mutation]"
	rm -rf mutants
	commit=$$(git rev-parse --short HEAD)$$(git diff --quiet HEAD -- || echo +dirty); \
	status=0; for part in $(PART); do \
	  globs=$$($(PY) experiments/mutation_report.py --part $$part --globs) || exit 2; \
	  start=$$(date +%s); \
	  OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 $(PY) -m mutmut run --max-children $(TEST_JOBS) $$globs || exit 1; \
	  $(PY) experiments/mutation_report.py --part $$part --seconds $$(( $$(date +%s) - start )) --cores $(TEST_JOBS) --commit $$commit || status=1; \
	done; exit $$status

bench: $(STAMP) ## simulator and training throughput, the paper run's wall-clock, ours vs Stable-Baselines3 (~25 min)
	$(PY) -m pip install -q -e ".[dev,bench]"
	$(PY) experiments/bench.py sim train sb3 $(BENCH_ARGS)

# Our PPO vs Stable-Baselines3's with matched settings and paired seeds (conf/validate.yaml): 10 per
# side on Pendulum-v1 (~13 min, its diagnostic ~6: measured as 16 runs in 11 min, 14 in 8) and Hopper-v5 (~2.8 h), 5 on HalfCheetah-v5 (~1.4 h), the MountainCar
# probes (~10 min), 2 trainings at a time; a paired TOST at a margin fixed in advance, rliable's
# aggregate. Re-entrant across sessions: each finished run is committed under
# docs/results/validation/runs/ as it ends and never trained again (a killed run of ours resumes).
# E.g. make validate VALIDATE_ARGS="tasks=[pendulum]"
validate: $(STAMP) ## our PPO vs Stable-Baselines3, paired seeds, TOST and rliable -> docs/results/validation/ (~5 h on 2 cores, re-entrant)
	$(PY) -m pip install -q -e ".[dev,validate]"
	$(PY) experiments/validate.py $(LAUNCH) $(VALIDATE_ARGS)

tune: $(STAMP) ## the classical controllers' tunings -> docs/results/tuning/: the nominal grid (~10 s), the twenty-two robust Optuna searches of conf/tune.yaml (14.5 min for the five on every plant, 5.5 min for two on the feasible plants; the seven with nominal_limits, three at a time on the 2 cores: the load-cell tracker's 15-21 min each, the others' 4-7 min; the seven of the shaped trackers, two at a time: the envelope tracker's 2.7-3.7 min, the load-cell tracker's 7-9 min)
	$(PY) experiments/tune.py out_dir=docs/results/tuning
	$(PY) experiments/tune.py mode=robust out_dir=docs/results/tuning

# Every controller (committed policies, classical controllers in both tunings) on the same held-out
# draws of every scenario, the sensor scenarios included; no training.
robustness: $(STAMP) ## the fair robustness table, its headline, the per-draw outcomes and paired tests, and Fig 16 from the committed policies -> docs/results/robustness/ (27 min on 2026-12-23 with the three controllers held to nominal limits, one core, the other partly busy (a tuning, tests); 24 min with the load-cell trackers, the other core mostly idle; 22 min before them beside another job; 41 min on 2026-12-24 beside a mutation run on both cores, 64 s of it the paired tests; 18 min later that day with the two shaped trackers, the other core busy with tunings and plots)
	$(PY) experiments/robustness.py
	$(PY) experiments/figures.py

# The robust frontier on the compound held-out draws with every controller of the robustness table on it
frontier: $(STAMP) ## the robust frontier of (x, v) controllers, every controller placed on it -> docs/results/safe_docking/frontier.* (2 min; needs make robustness)
	$(PY) experiments/frontier.py

# Which held-out compound plants every controller loses, by the water's push at the dock speed, and the
# load-cell tracker told that push (privileged: an instrument, not a controller of record)
lost-plants: $(STAMP) ## every controller's compound draws by the plant's push at the dock speed, and the load-cell trackers with the push fitted and told -> docs/results/safe_docking/lost_plants.* (~3 min; needs make robustness)
	$(PY) experiments/lost_plants.py

# Trained agents of the committed results live in RUNS/<algo>_seed<k> (ignored). Each is trained
# once with the paper's settings (experiment=paper), as a Hydra multirun through LAUNCHER (SWEEP
# below): a run cut short is resumed, a finished one reused (if_exists=skip).
RUNS ?= outputs/runs
COMPARE_AGENTS := wsr_e_ppo vanilla_ppo sac
comma := ,
compare: $(STAMP) ## the nominal comparison table of every controller and agent -> docs/results/compare/ (trains the 3 agents first if missing, ~25 min)
	$(SWEEP) experiment=paper algo=$(subst $() ,$(comma),$(COMPARE_AGENTS)) seed=0 'run_dir=$(RUNS)/$${algo.name}_seed$${seed}'
	$(PY) experiments/compare.py out_dir=docs/results/compare $(foreach a,$(COMPARE_AGENTS),+policies.$(a)=$(RUNS)/$(a)_seed0)

figures: $(STAMP) ## every results figure (docs/figures/fig*.png) from the committed results in docs/results/, no training (seconds)
	$(PY) experiments/figures.py

# The long jobs behind committed results first pin the libraries they were produced with
# (requirements-reproduce.txt, pip constraints; torch is TORCH_SPEC's pin).
PIN := $(PY) -m pip install -q -c requirements-reproduce.txt -e ".[dev,export,launchers]"

# Everything behind docs/results/ from scratch, as Hydra multiruns two jobs at a time. Re-entrant
# (if_exists=skip): run it again after an interruption and it continues where it stopped.
SWEEP := $(PY) experiments/train.py -m $(LAUNCH) progress=false if_exists=skip
reproduce: $(STAMP) ## retrain every agent (26 runs, ~1.5 h on 2 cores) and the docking ladder (~2.5 h), compare, evaluate, tabulate, plot
	$(PIN)
	$(SWEEP) experiment=paper algo=wsr_e_ppo,no_pbrs,no_entropy,vanilla_ppo seed=0,1,2,3,4 'run_dir=$(RUNS)/$${algo.name}_seed$${seed}'
	$(SWEEP) experiment=paper algo=sac seed=0,1,2 'run_dir=$(RUNS)/$${algo.name}_seed$${seed}'
	$(SWEEP) experiment=domain_randomization seed=0,1,2 'run_dir=$(RUNS)/dr_$${algo.name}_seed$${seed}'
	$(MAKE) tune compare
	$(PY) experiments/reproduce.py runs_dir=$(RUNS)
	$(MAKE) ladder

# The docking ladder (conf/ladder.yaml): 8 rungs (5 seeds each) and the probes, 2 trainings at a time,
# into LADDER_RUNS (re-entrant: finished runs are skipped), then evaluated into docs/results/docking/,
# the top rung (= experiment=docking) compared beside the classical controllers, and the figures.
LADDER_RUNS ?= outputs/ladder
DOCKING_SEEDS := 0 1 2 3 4
ladder: $(STAMP) ## the docking ladder: train (45 runs, ~2.5 h on 2 cores, re-entrant), evaluate, compare, plot -> docs/results/docking/
	$(PIN)
	$(PY) experiments/ladder.py runs_dir=$(LADDER_RUNS) $(LAUNCH)
	$(PY) experiments/compare.py out_dir=docs/results/docking/compare $(foreach s,$(DOCKING_SEEDS),+policies.docking_seed$(s)=$(LADDER_RUNS)/stop_point_feature_seed$(s))
	$(PY) experiments/figures.py

# The safe-docking ladder (conf/ladder_safe.yaml): experiment=docking -> capped stop point -> the envelope
# as a constraint -> trained on the plants that can keep it -> (round 3) and from a spread of starts (experiment=safe_docking), 5 seeds each, and the probes; choose on the validation
# draws (stage=validation -> validation.csv), then the held-out draws; into docs/results/safe_docking/.
SAFE_RUNS ?= outputs/ladder_safe
# One round of the safe-docking ladder (conf/$(1).yaml): train what is missing, the validation draws its choice is made on,
# then its own held-out draws (experiments/ladder.py; the trainings through Hydra's multirun and $(LAUNCH)).
safe_round = $(PY) experiments/ladder.py --config-name $(1) stage=train runs_dir=$(SAFE_RUNS) $(LAUNCH) && \
	$(PY) experiments/ladder.py --config-name $(1) stage=validation runs_dir=$(SAFE_RUNS) && \
	$(PY) experiments/ladder.py --config-name $(1) stage=evaluate runs_dir=$(SAFE_RUNS)
ladder-safe: $(STAMP) ## the safe-docking ladder: train (53 runs two at a time, re-entrant: the first 25 ~1 h, the sensors rung's 5 26 min, the cost_margin rung's 5 19 min, the 4 margin probes 18 min, the 4 aim and feasible-plant probes 17 min, the 8 feasible-plant rung runs 27 min), validate (4 min) and evaluate (~25 min for the 53 runs, one thread, beside a one-core job); then the third round (conf/ladder_safe_round3.yaml: 2 probes 6.5 min, the rung's 4 more seeds 13 min, validation ~4 min, its own held-out draws 6.7 min); then the fourth round (conf/ladder_safe_round4.yaml: 4 probes, ~11 min a pair, validation ~3 min, its own held-out draws); then the fifth (conf/ladder_safe_round5.yaml: 4 probes, 17-18 min a pair on 2026-12-17's machine, validation ~3-4 min, its own held-out draws ~19 min); then the sixth (conf/ladder_safe_round6.yaml: the committed policies and 4 probes, 12-17 min a pair beside other jobs, validation 2-3 min, its own held-out draws ~10.5 min); then the seventh (conf/ladder_safe_round7.yaml: the committed policies and 7 probes, 22-25 min a pair, validation 4-7 min, its own held-out draws ~26 min on one thread); then the eighth (conf/ladder_safe_round8.yaml: 2 probes, then the rung's 4 more seeds, 18-22 min a pair, validation 4-12 min); then the ninth (conf/ladder_safe_round9.yaml: a probe on 2 seeds 13 min, the rung's 5 seeds (its seeds 0 and 1 the probe's, retrained here) ~20 min three at a time, validation 2.5 min, its own held-out draws); then the tenth (conf/ladder_safe_round10.yaml: 2 probes on 2 seeds each, 29 min four at a time, validation 3 min, its own held-out draws 19 min); then the eleventh (conf/ladder_safe_round11.yaml: 2 probes on 2 seeds each, 33 min four at a time (1858-1882 s of training each), validation 4 min, its own held-out draws 8 min); then the twelfth (conf/ladder_safe_round12.yaml: 1 probe of 8400 episodes on 2 seeds, 26 min two at a time, validation 4 min, its own held-out draws 10 min); then the thirteenth (conf/ladder_safe_round13.yaml: 2 residual probes on 2 seeds each, ~30 min four at a time (1646-1663 s of training each), validation 2.7 min, its own held-out draws 31 min beside four trainings); then the fourteenth (conf/ladder_safe_round14.yaml: the same 2 residual probes trained on the tied-thrust mixture, 2 seeds each, 33 min four at a time (1909-1932 s of training each), validation 3 min, its own held-out draws 11 min); then the fifteenth (conf/ladder_safe_round15.yaml: the +-0.5 residual probe with a 1 and a 2 mm/s cost margin, 2 seeds each, 29 min four at a time (1603-1617 s of training each), validation 3 min, its own held-out draws 11 min); then the sixteenth (conf/ladder_safe_round16.yaml: the +-0.5 residual probe faded out over 0.125 and 0.03 m, 2 seeds each, 33 min four at a time (1953-1970 s of training each), validation 3 min, its own held-out draws 10 min beside the test suite); then the seventeenth (conf/ladder_safe_round17.yaml: Sauté RL alone and on PPO-Lagrangian, 2 seeds each, 29 min four at a time (1409-1567 s of training each), validation 2.6 min, its own held-out draws 9.5 min); then the eighteenth (conf/ladder_safe_round18.yaml: half the update epochs, as they are and with doubled learning rates, 2 seeds each, 15 min four at a time (849-854 s of training each), validation 2.5 min, its own held-out draws 12 min), then the nineteenth (conf/ladder_safe_round19.yaml: residual policies on the shaped load-cell tracker, +-0.25 and +-0.5, 2 seeds each, 14 min four at a time (832-841 s of training each), validation 1 min, its own held-out draws 4 min), then the twentieth (conf/ladder_safe_round20.yaml: experiment=safe_docking told the push at the dock speed, at the cost discounts 0.999 and 0.99, 2 seeds each, 23 min four at a time (1352-1361 s of training each), validation 1 min, its own held-out draws 5 min, the probes by push on the standing held-out draws 1.5 min), then the twenty-first (conf/ladder_safe_round21.yaml: round 17's two Sauté probes told the push, 2 seeds each, 21 min four at a time (1133-1177 s of training each), validation 1 min, its own held-out draws 5 min, by push 1.5 min), then the twenty-second (conf/ladder_safe_round22.yaml: experiment=safe_docking and round 21's Sauté on PPO-Lagrangian reading the braking curve of the fitted push, 2 seeds each, 25 min four at a time (1287-1306 s of training each), validation 1.6 min, its own held-out draws 6.5 min, by push ~3.5 min), then the twenty-third (conf/ladder_safe_round23.yaml: round 22's probes with the curve's exit speed held inside the box, 2 seeds each, 21 min four at a time (1188-1219 s of training each), validation 1.6 min; the candidate rung's seeds 2-4, 18 min three at a time (903-906 s each; its seeds 0 and 1 were the probe's runs, copied: on a fresh runs_dir they are trained again, the same configs); its own held-out draws ~10 min, by push ~5 min), then the twenty-fourth (conf/ladder_safe_round24.yaml: CAPS's temporal smoothness at 0.1 and 1.0 on round 23's rung, 2 seeds each, 25 min four at a time (1459-1472 s of training each), validation 2.3 min, its own held-out draws 35 min beside four trainings), then the twenty-fifth (conf/ladder_safe_round25.yaml: the rung on 150 s episodes at the same transitions, without and with the term, 2 seeds each, 33 min four at a time beside round 24's held-out draws (1650-1948 s of training each), validation 2.8 min, its own held-out draws 9.4 min), then the twenty-sixth (conf/ladder_safe_round26.yaml: the rung with the braking-curve input uncapped inside the box, 5 seeds, 38 min five at a time (2204-2222 s of training each), validation 3.2 min, its own held-out draws 40 min beside four trainings), then the twenty-seventh (conf/ladder_safe_round27.yaml: round 26's probe with the squared command step at 1 and 10, 2 seeds each, 39 min four at a time beside round 26's held-out draws (2089-2100 s of training each), validation 3 min; the candidate rung's seeds 2-4 ~25 min three at a time (its seeds 0 and 1 were the probe's runs, copied: on a fresh runs_dir they are trained again, the same configs); its own held-out draws), then the twenty-eighth (conf/ladder_safe_round28.yaml: the term's neighbours frozen, and less exploration noise, 2 probes twice, 2 seeds each, 22 and 24 min four at a time (1302-1317 and 1416-1425 s of training each), validation 2-3 min, its own held-out draws 11 min), then the twenty-ninth (conf/ladder_safe_round29.yaml: the budget and cost limit at 2.5, 2 seeds 20 min two at a time (1172-1188 s of training each), validation 2 min; the candidate's seeds 2-4 18 min three at a time (1017-1026 s each); its own held-out draws 9.5 min), then the thirtieth (conf/ladder_safe_round30.yaml: the training plants' spread halved, and k1 doubled and quadrupled, 2 seeds each, 47 min six at a time (2681-2712 s of training each), validation 3 min, its own held-out draws 46 min beside four trainings), then the thirty-first (conf/ladder_safe_round31.yaml: the whole stop-point term doubled, 4 seeds, 42 min four at a time beside round 30's held-out draws (2420-2456 s of training each), validation 3 min, its own held-out draws 13 min), plot -> docs/results/safe_docking/
	$(PIN)
	$(call safe_round,ladder_safe)
	$(call safe_round,ladder_safe_round3)
	$(call safe_round,ladder_safe_round4)
	$(call safe_round,ladder_safe_round5)
	$(call safe_round,ladder_safe_round6)
	$(call safe_round,ladder_safe_round7)
	$(call safe_round,ladder_safe_round8)
	$(call safe_round,ladder_safe_round9)
	$(call safe_round,ladder_safe_round10)
	$(call safe_round,ladder_safe_round11)
	$(call safe_round,ladder_safe_round12)
	$(call safe_round,ladder_safe_round13)
	$(call safe_round,ladder_safe_round14)
	$(call safe_round,ladder_safe_round15)
	$(call safe_round,ladder_safe_round16)
	$(call safe_round,ladder_safe_round17)
	$(call safe_round,ladder_safe_round18)
	$(call safe_round,ladder_safe_round19)
	$(call safe_round,ladder_safe_round20)
	$(PY) experiments/lost_plants.py out_dir=docs/results/safe_docking/round20 \
	  'runs={told_push_0999: [$(SAFE_RUNS)/probe_told_push_0999_seed0, $(SAFE_RUNS)/probe_told_push_0999_seed1], told_push_099: [$(SAFE_RUNS)/probe_told_push_099_seed0, $(SAFE_RUNS)/probe_told_push_099_seed1]}'
	$(call safe_round,ladder_safe_round21)
	$(PY) experiments/lost_plants.py out_dir=docs/results/safe_docking/round21 \
	  'runs={told_saute: [$(SAFE_RUNS)/probe_told_saute_seed0, $(SAFE_RUNS)/probe_told_saute_seed1], told_saute_lagrangian: [$(SAFE_RUNS)/probe_told_saute_lagrangian_seed0, $(SAFE_RUNS)/probe_told_saute_lagrangian_seed1]}'
	$(call safe_round,ladder_safe_round22)
	$(PY) experiments/lost_plants.py out_dir=docs/results/safe_docking/round22 \
	  'runs={curve_saute_lagrangian_seed0: [$(SAFE_RUNS)/probe_curve_saute_lagrangian_seed0], curve_saute_lagrangian_seed1: [$(SAFE_RUNS)/probe_curve_saute_lagrangian_seed1]}'
	$(call safe_round,ladder_safe_round23)
	$(PY) experiments/lost_plants.py out_dir=docs/results/safe_docking/round23 \
	  'runs={curve_exit_saute_lagrangian: [$(SAFE_RUNS)/curve_exit_saute_lagrangian_seed0, $(SAFE_RUNS)/curve_exit_saute_lagrangian_seed1, $(SAFE_RUNS)/curve_exit_saute_lagrangian_seed2, $(SAFE_RUNS)/curve_exit_saute_lagrangian_seed3, $(SAFE_RUNS)/curve_exit_saute_lagrangian_seed4]}'
	$(call safe_round,ladder_safe_round24)
	$(call safe_round,ladder_safe_round25)
	$(call safe_round,ladder_safe_round26)
	$(call safe_round,ladder_safe_round27)
	$(call safe_round,ladder_safe_round28)
	$(call safe_round,ladder_safe_round29)
	$(call safe_round,ladder_safe_round30)
	$(call safe_round,ladder_safe_round31)
	$(PY) experiments/figures.py

model-figures: $(STAMP) ## regenerate the open-loop figures of docs/model.md
	$(PY) experiments/model_figures.py

clean: ## remove generated outputs, trained runs included (keeps .venv)
	rm -rf outputs multirun runs .pytest_cache
