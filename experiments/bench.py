"""Benchmarks, every ratio measured within one run of this script (make bench).

sim    simulator throughput: env-steps/s of the batched env at N = 1, 30, 1024, 4096 (hydraulics
       on), the same through gymnasium.make_vec(vectorization_mode="vector_entry_point"), against
       stepping the single Gymnasium env N times in a Python loop. Pinned to one core; each
       figure is the best of 3 timed windows of ~0.5 s.
train  training throughput at the paper settings (Table 4; env-steps/s including the PPO
       updates) with 0, 2 and 30 rollout workers, and the paper run three times (paper): with the
       one-process update, with the critics' epochs in a second process waited for in each
       iteration, and with them overlapping the next rollout (update_processes 1 / 2 / 2, the
       default), the rollouts' and the updates' shares, and a bare-maths stand-in of the update.
sb3    Stable-Baselines3 PPO (pip install -e '.[bench]') with matched hyperparameters on the
       same Gymnasium env for the same number of env steps as ours, side by side: wall-clock
       ratio and the final policies' success rates.

Usage: python experiments/bench.py [sim] [train] [paper] [sb3] [--episodes N] [--sizes ...] [--experiment NAME]
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import time

import numpy as np

os.environ.setdefault("OMP_NUM_THREADS", "1")

from envs import ENV_ID, ArrestingGearEnv, ArrestingGearVectorEnv  # noqa: E402


def _best_rate(step_fn, steps_per_call: int, window: float = 0.5, repeats: int = 3) -> float:
    """Best calls/s over `repeats` windows, times steps_per_call env-steps per call."""
    step_fn()  # warm-up
    best = 0.0
    for _ in range(repeats):
        n, t0 = 0, time.perf_counter()
        while (dt := time.perf_counter() - t0) < window:
            step_fn()
            n += 1
        best = max(best, n / dt)
    return best * steps_per_call


def bench_vector(n: int, make_vec: bool = False) -> float:
    """The batched env's step at N; ``make_vec``: as ``gymnasium.make_vec(ENV_ID, vectorization_mode=
    "vector_entry_point")`` builds it (what the Gymnasium path of the trainer steps)."""
    if make_vec:
        import gymnasium as gym

        env = gym.make_vec(ENV_ID, num_envs=n, vectorization_mode="vector_entry_point", params="towing")
    else:
        env = ArrestingGearVectorEnv(n, "towing")
    env.reset(seed=0)
    acts = np.random.default_rng(0).uniform(-1, 1, (64, n, 1))
    k = [0]

    def step():
        env.step(acts[k[0] % 64])
        k[0] += 1

    return _best_rate(step, n)


def bench_single_loop(n: int) -> float:
    """N single envs (the Gymnasium API, one Python call per env and step)."""
    single = [ArrestingGearEnv("towing") for _ in range(min(n, 64))]
    for i, e in enumerate(single):
        e.reset(seed=i)
    acts = np.random.default_rng(0).uniform(-1, 1, (64, 1)).astype(np.float32)

    def step():
        for i in range(n):  # envs beyond 64 reuse instances: the per-call cost is what is measured
            e = single[i % len(single)]
            _, _, te, tr, _ = e.step(acts[i % 64])
            if te or tr:
                e.reset()

    return _best_rate(step, n, window=0.5 if n <= 64 else 1.0, repeats=3 if n <= 64 else 1)


# ----------------------------------------------------------------------------- training
def _children(pid: int) -> list[int]:
    out = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    if int(f.read().rsplit(")", 1)[1].split()[1]) == pid:
                        out.append(int(d))
            except (OSError, IndexError, ValueError):
                pass
    return out


def tree_pss_mib() -> float:
    """Proportional set size [MiB] of this process and all its descendants (shared pages
    counted once in total): the honest memory of a multi-process run."""
    total, todo = 0, [os.getpid()]
    while todo:
        pid = todo.pop()
        try:
            with open(f"/proc/{pid}/smaps_rollup") as f:
                total += next(int(line.split()[1]) for line in f if line.startswith("Pss:"))
        except (OSError, StopIteration):
            continue
        todo += _children(pid)
    return total / 1024


class PeakMemory:
    """Samples tree_pss_mib every 0.25 s in a thread; .peak after the with-block."""

    def __enter__(self):
        import threading

        self.peak, self._stop = 0.0, threading.Event()
        self._t = threading.Thread(target=self._run, daemon=True)
        self._t.start()
        return self

    def _run(self):
        while not self._stop.is_set():
            self.peak = max(self.peak, tree_pss_mib())
            self._stop.wait(0.25)

    def __exit__(self, *exc):
        self._stop.set()
        self._t.join()
        self.peak = max(self.peak, tree_pss_mib())


def paper_cfg(run_dir, *overrides: str, experiment: str = "paper") -> dict:
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    conf = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "conf")
    with initialize_config_dir(config_dir=os.path.abspath(conf), version_base="1.3"):
        cfg = compose(config_name="config", overrides=[f"experiment={experiment}", "progress=false", f"run_dir={run_dir}", *overrides])
    return OmegaConf.to_container(cfg, resolve=True)


def bench_train(episodes: int, workers=(0, 2, 30)) -> dict:
    """env-steps/s of training (rollouts + updates) at Table 4 settings over `episodes`."""
    import tempfile

    from wsr_ppo.run.train import train

    print(f"# training throughput, Table 4 settings (30 episodes x <= 1000 steps per iteration), {episodes} episodes each")
    print(f"{'workers':>8} {'env-steps/s':>12} {'s/iteration':>12} {'peak PSS [MiB]':>15}")
    out = {}
    for w in workers:
        with tempfile.TemporaryDirectory() as d, PeakMemory() as mem:
            s = train(paper_cfg(d, f"total_episodes={episodes}", f"rollout.num_workers={w}", "eval.episodes=1"))
        rate = s["env_steps"] / s["train_time_s"]
        out[w] = rate
        print(f"{w:>8} {rate:>12,.0f} {s['train_time_s'] / s['iterations']:>12.2f} {mem.peak:>15,.0f}", flush=True)
    return out


def bench_update_standin(iterations: int = 5, n: int = 30_000) -> float:
    """The bare maths of one Table 4 update, one process: the Table 2 networks, 10 epochs x 32
    minibatches of n / 32 samples, forward, a mean-square loss, backward, fused Adam; no PPO
    losses, clipping or bookkeeping. Seconds per update (best of ``iterations``)."""
    import torch

    from wsr_ppo.algos.networks import Actor, Critic

    torch.manual_seed(0)
    actor, critic = Actor(), Critic()
    opts = [torch.optim.Adam(m.parameters(), lr=3e-4, fused=True) for m in (actor, critic)]
    obs = torch.randn(n, 2)
    best = math.inf
    for _ in range(iterations):
        t0 = time.perf_counter()
        for _ in range(10):
            for idx in torch.tensor_split(torch.randperm(n), 32):
                o = obs[idx]
                for net, opt in ((actor.mu, opts[0]), (critic, opts[1])):
                    opt.zero_grad(set_to_none=True)
                    net(o).square().mean().backward()
                    opt.step()
        best = min(best, time.perf_counter() - t0)
    return best


def bench_paper_run(experiment: str = "paper") -> dict:
    """experiment=paper (or ``experiment``) with the one-process update, with the critics' epochs in a second process
    waited for in each iteration (as before 2026-12-24), and with them overlapping the next rollout
    (update_processes 2, the default), one after the other in this run: wall-clock, the rollouts'
    and the updates' shares, and the bare-maths stand-in of the update beside them."""
    import tempfile

    import wsr_ppo.run.train as trainer

    arms = (("one", 1, False, "one process"), ("waited", 2, False, "2nd process, waited"), ("overlap", 2, True, "2nd process, overlapped"))
    out = {}
    try:
        for key, procs, overlap, _ in arms:
            trainer.OVERLAP = overlap
            with tempfile.TemporaryDirectory() as d:
                t0 = time.perf_counter()
                s = trainer.train(paper_cfg(d, f"update_processes={procs}", experiment=experiment))
                wall = time.perf_counter() - t0
            out[key] = {"wall_s": wall, **s}
    finally:
        trainer.OVERLAP = True
    standin = bench_update_standin()
    it = out["one"]["iterations"]
    returns = " / ".join(f"{out[k]['eval_deterministic']['return']:.6f}" for k, *_ in arms)
    print(f"# experiment={experiment} ({out['one']['episodes']} episodes, {it} iterations, in-process rollouts), the same run three times (bitwise the same: "
          f"final return {returns})")
    print(f"{'update':>26} {'wall [s]':>9} {'train [s]':>10} {'rollout [s]':>12} {'update [s]':>11} {'update share':>13} {'update / iteration':>19}")
    for key, _, _, name in arms:
        o, sp = out[key], out[key]["train_time_split_s"]
        print(f"{name:>26} {o['wall_s']:>9.0f} {o['train_time_s']:>10.0f} {sp['rollout']:>12.0f} {sp['update']:>11.0f} "
              f"{sp['update'] / o['train_time_s']:>13.0%} {sp['update'] / it:>17.2f} s")
    print(f"{'bare-maths stand-in':>26} {'':>9} {'':>10} {'':>12} {standin * it:>11.0f} {'':>13} {standin:>17.2f} s  (one process)")
    print(f"# the second process: {out['waited']['train_time_s'] / out['one']['train_time_s']:.2f}x the training time waited for, "
          f"{out['overlap']['train_time_s'] / out['one']['train_time_s']:.2f}x overlapping the next rollout "
          f"({out['overlap']['train_time_s'] / out['waited']['train_time_s']:.2f}x the waited one)", flush=True)
    return out


def bench_sb3(episodes: int, seed: int = 0) -> None:
    """Ours vs Stable-Baselines3 PPO, matched hyperparameters, same env and env-step budget."""
    import tempfile

    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env

    from envs import load_preset
    from envs.closed_loop import run
    from wsr_ppo.analysis.evaluation import force_policy, summarize
    from wsr_ppo.run.train import load_actor, train

    torch.set_num_threads(1)
    params = load_preset("towing")
    fmax, r = params.drive.force_max, params.reward
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        ours = train(paper_cfg(d, f"total_episodes={episodes}", f"seed={seed}", "eval.episodes=100"))
        t_ours = time.perf_counter() - t0
        actor, _ = load_actor(d)
        ours_det = summarize(run(params, force_policy(actor, params, True), 1), params)
    steps = ours["env_steps"]

    vec = make_vec_env(lambda: ArrestingGearEnv("towing"), n_envs=30, seed=seed)
    model = PPO("MlpPolicy", vec, n_steps=1000, batch_size=1000, n_epochs=10, gamma=0.98, gae_lambda=0.90, clip_range=0.2,
                ent_coef=0.01, learning_rate=3e-4, vf_coef=0.5, max_grad_norm=0.5, seed=seed, device="cpu",
                policy_kwargs=dict(net_arch=dict(pi=[128, 128], vf=[128, 64]), activation_fn=torch.nn.Tanh, log_std_init=0.0))
    t0 = time.perf_counter()
    model.learn(total_timesteps=steps)
    t_sb3 = time.perf_counter() - t0

    def sb3_policy(deterministic):
        def policy(x, v):
            obs = np.stack((x / r.x_max, v / r.v_max), axis=1).astype(np.float32)
            a, _ = model.predict(obs, deterministic=deterministic)
            return (np.clip(a[:, 0], -1, 1) + 1.0) * 0.5 * fmax
        return policy

    sb3_det = summarize(run(params, sb3_policy(True), 1), params)
    sb3_sto = summarize(run(params, sb3_policy(False), 100, seed=12345), params)
    print(f"# ours vs Stable-Baselines3 PPO: {episodes} episodes = {steps:,} env steps each, matched Table 4 settings "
          "(SB3: one Adam for actor+critic at 3e-4, 30 minibatches of 1000; ours: 3e-4 / 1e-3, 32 minibatches)")
    print(f"{'':>6} {'wall [s]':>9} {'env-steps/s':>12} {'det. success':>13} {'stoch. success (100)':>21} {'det. final |x| [m]':>19}")
    for name, t, det, sto in (("ours", t_ours, ours_det, ours["eval_stochastic"]), ("sb3", t_sb3, sb3_det, sb3_sto)):
        print(f"{name:>6} {t:>9.1f} {steps / t:>12,.0f} {det['success_rate']:>13.0%} {sto['success_rate']:>21.0%} {det['final_abs_x_m']:>19.3f}")
    print(f"# ours is {t_sb3 / t_ours:.1f}x faster per env step (wall-clock ratio, including start-up and evaluation)", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", nargs="*", default=["sim", "train", "sb3"], choices=["sim", "train", "paper", "sb3", "bound"])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1, 30, 1024, 4096])
    ap.add_argument("--episodes", type=int, default=90, help="training budget of 'train' (per worker count)")
    ap.add_argument("--experiment", default="paper", help="the run of 'paper' (e.g. safe_docking)")
    ap.add_argument("--sb3-episodes", type=int, default=4200, help="budget of the SB3 comparison (4200 = the paper run)")
    args = ap.parse_args()
    if "sim" in args.what:
        bench_sim(args.sizes)
    if "train" in args.what:
        bench_train(args.episodes)
        bench_paper_run(args.experiment)
    elif "paper" in args.what:
        bench_paper_run(args.experiment)
    if "sb3" in args.what:
        bench_sb3(args.sb3_episodes)
    if "bound" in args.what:
        bench_bound()


def bench_bound(draws: int = 200, repeats: int = 3) -> None:
    """Seconds per solve of the time-optimal bound (wsr_ppo.controllers.time_optimal), best of
    ``repeats``: the nominal start inside the envelope and without it, and ``draws`` compound draws
    (what every comparison, validation and the frontier solve; its loop over the 4000 grid points is
    the cost)."""
    from envs import ArrestingGearVectorEnv, load_preset
    from wsr_ppo.analysis.compare import with_scenario
    from wsr_ppo.controllers import time_optimal
    from wsr_ppo.controllers.model import PlantModel

    p = load_preset("towing")
    q = with_scenario(p, "compound")
    env = ArrestingGearVectorEnv(draws, q, autoreset_mode="disabled")
    env.reset(seed=3)
    cases = {"nominal, in the envelope": (PlantModel.nominal(p), 2.5, 0.0, p, True),
             "nominal, actuator limits alone": (PlantModel.nominal(p), 2.5, 0.0, p, False),
             f"{draws} compound draws, in the envelope": (PlantModel.of_env(env), env.x, env.v, q, True)}
    print(f"# time-optimal bound, seconds per solve (best of {repeats})")
    for name, (model, x0, v0, params, envelope) in cases.items():
        best = math.inf
        for _ in range(repeats):
            t = time.perf_counter()
            time_optimal.solve(model, x0, v0, params, envelope=envelope)
            best = min(best, time.perf_counter() - t)
        print(f"{name:>40}: {best:.3f} s", flush=True)


def bench_sim(sizes) -> None:
    affinity = os.sched_getaffinity(0) if hasattr(os, "sched_setaffinity") else None
    if affinity:
        os.sched_setaffinity(0, {sorted(affinity)[0]})
    print(f"# simulator throughput, one core, {platform.processor() or platform.machine()}, numpy {np.__version__}")
    print(f"{'N':>6} {'batched env-steps/s':>20} {'gymnasium.make_vec':>19} {'make_vec / batched':>19} {'single-env loop':>16} {'batched / loop':>15}")
    for n in sizes:
        vec, made, loop = bench_vector(n), bench_vector(n, make_vec=True), bench_single_loop(n)
        print(f"{n:>6} {vec:>20,.0f} {made:>19,.0f} {made / vec:>18.0%} {loop:>16,.0f} {vec / loop:>14.1f}x", flush=True)
    if affinity:
        os.sched_setaffinity(0, affinity)  # training benchmarks use the whole machine


if __name__ == "__main__":
    main()
