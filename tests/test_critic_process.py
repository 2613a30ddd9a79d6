"""The critics' epochs in a second process (update_processes: 2, wsr_ppo/algos/critic_process.py):
bitwise the one-process update, for the plain and the constrained update, in a whole run and
across a resume; the settings that couple the two halves keep them in one process; a NaN
there stops the update naming the loss and the minibatch."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest
import torch
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from envs import ConfigError
from wsr_ppo.algos.critic_process import CriticProcess
from wsr_ppo.algos.hyperparams import PPOSettings
from wsr_ppo.algos.networks import Actor, Critic
from wsr_ppo.algos.ppo import Batch, critics_apart, update
from wsr_ppo.run.checkpoint import load
from wsr_ppo.run.config import settings
from wsr_ppo.run.train import CHECKPOINT, train

ROOT = Path(__file__).resolve().parent.parent
# a worker or a trainer blocked on the pipe uses no CPU: without a wall-clock limit a protocol bug (or a
# mutant of make mutation) hangs the suite; each test here takes a few seconds alone, up to ~30 s beside the rest of the
# suite on 2 cores (CI once ran the longest past 30 s): the limit is a hang guard, not a speed check (used when pytest-timeout is installed)
pytestmark = pytest.mark.timeout(180)
N = 600
SETTINGS = PPOSettings(num_minibatches=4, update_epochs=3, clip_value=0.5)


@pytest.fixture(scope="module")
def process():
    proc = CriticProcess(torch_threads=1)
    yield proc
    proc.close()


def _agent(seed: int = 0):
    torch.manual_seed(seed)
    actor, critic, cost_critic = Actor(), Critic(), Critic()
    opts = [torch.optim.Adam(m.parameters(), lr=lr, eps=1e-5, fused=True) for m, lr in ((actor, 3e-4), (critic, 1e-3), (cost_critic, 1e-3))]
    return (actor, critic, cost_critic), opts


def _batch(nets) -> Batch:
    g = torch.Generator().manual_seed(1)
    obs, act = torch.randn(N, 2, generator=g), torch.randn(N, 1, generator=g)
    actor, critic, cost_critic = nets
    with torch.no_grad():
        return Batch(obs=obs, actions=act, logp=actor.log_prob(obs, act), advantages=torch.randn(N, generator=g),
                     returns=50 * torch.randn(N, generator=g), values=critic(obs), cost_advantages=torch.randn(N, generator=g),
                     cost_returns=torch.randn(N, generator=g).abs(), cost_values=cost_critic(obs))


def _run_update(s: PPOSettings, constrained: bool, proc, batch_fn=_batch):
    nets, opts = _agent()
    batch = batch_fn(nets)
    gen = torch.Generator().manual_seed(2)
    cost = (nets[2], opts[2], 0.7) if constrained else None
    stats = [update(nets[0], nets[1], opts[0], opts[1], batch, s, gen, cost=cost, critic_process=proc) for _ in range(2)]
    state = [t for m in nets for t in m.state_dict().values()]
    state += [t for o in opts for st in o.state.values() for t in st.values()]
    return state, stats, gen.get_state()


@pytest.mark.parametrize("constrained", [False, True], ids=["ppo", "ppo_lagrangian"])
def test_the_critics_in_a_second_process_give_bitwise_the_one_process_update(process, constrained):
    ref_state, ref_stats, ref_gen = _run_update(SETTINGS, constrained, None)
    state, stats, gen = _run_update(SETTINGS, constrained, process)
    assert all(torch.equal(a, b) for a, b in zip(ref_state, state))  # weights and Adam moments of all three networks
    assert stats == ref_stats  # every loss statistic, the critics' included, to the last bit
    assert torch.equal(gen, ref_gen)  # the generator advanced exactly as in one process
    if constrained:
        assert stats[0]["losses/cost_value_loss"] > 0


@pytest.mark.parametrize("coupling", [{"grad_clip": "joint"}, {"target_kl": 1e-4}], ids=["joint_clip", "target_kl"])
def test_settings_that_couple_actor_and_critic_keep_one_process(coupling):
    s = replace(SETTINGS, **coupling)
    assert critics_apart(SETTINGS) and not critics_apart(s)

    class Refuses:
        def submit(self, *args):
            raise AssertionError("the critic process was used with a coupled update")

    ref_state, ref_stats, _ = _run_update(s, False, None)
    state, stats, _ = _run_update(s, False, Refuses())
    assert all(torch.equal(a, b) for a, b in zip(ref_state, state)) and stats == ref_stats


def test_a_nan_in_the_critic_process_names_the_loss_and_the_minibatch(process):
    def poisoned(nets):
        b = _batch(nets)
        b.returns[:] = float("nan")
        return b

    with pytest.raises(FloatingPointError, match=r"non-finite value loss = nan at update, epoch 0, minibatch 0"):
        _run_update(SETTINGS, False, process, batch_fn=poisoned)


def test_a_nan_in_the_cost_critic_names_the_cost_value_loss():
    def poisoned(nets):
        b = _batch(nets)
        b.cost_returns[:] = float("nan")
        return b

    for proc in (None, _InProcess()):
        with pytest.raises(FloatingPointError, match=r"non-finite cost value loss = nan at update, epoch 0, minibatch 0"):
            _run_update(SETTINGS, True, proc, batch_fn=poisoned)


def _cfg(tmp_path: Path, name: str, *overrides: str) -> dict:
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose(config_name="config", overrides=["experiment=smoke", "progress=false", f"run_dir={tmp_path / name}",
                                                       "total_episodes=12", "checkpoint_every=1", *overrides])
    return OmegaConf.to_container(cfg, resolve=True)


def test_a_run_and_its_resume_are_bitwise_the_same_with_one_or_two_processes(tmp_path):
    # trained with 2 processes for 2 iterations, resumed with 1 for the last: the run trained with 1 throughout
    one = train(_cfg(tmp_path, "one", "update_processes=1"))
    part = train(_cfg(tmp_path, "two", "update_processes=2"), stop_after_iterations=2)
    assert part["stopped"]
    two = train({"resume": str(tmp_path / "two"), "update_processes": 1}, overrides=["update_processes"])  # a resume may change it
    assert (tmp_path / "one" / "episodes.csv").read_bytes() == (tmp_path / "two" / "episodes.csv").read_bytes()
    assert (tmp_path / "one" / "iterations.csv").read_bytes() == (tmp_path / "two" / "iterations.csv").read_bytes()
    w1, w2 = (load(tmp_path / r / CHECKPOINT) for r in ("one", "two"))
    assert w2["config"]["update_processes"] == 1
    for key in ("actor", "critic"):
        assert all(torch.equal(w1[key][k], w2[key][k]) for k in w1[key])
    assert json.dumps(one["eval_deterministic"]) == json.dumps(two["eval_deterministic"])
    split = one["train_time_split_s"]  # the summary splits the training time into its phases
    assert split["rollout"] > 0 and split["update"] > 0 and split["rollout"] + split["update"] <= one["train_time_s"] + 0.02  # each rounded to 0.01 s


def test_the_critics_overlapping_the_next_rollout_give_bitwise_the_one_process_run_and_its_resume(tmp_path, monkeypatch):
    # PPO-Lagrangian with annealed learning rates (a schedule set before the critics' optimiser state
    # came back would be overwritten by it), 6 iterations, checkpoints every 3: with 2 processes the
    # critics of iterations 0, 1, 3 and 4 finish during the next rollout, those of 2 and 5 (checkpoints)
    # and of 3 in the run stopped after 4 iterations are waited for at once
    from wsr_ppo.algos import critic_process as cp
    from wsr_ppo.rollout.episodes import Collector

    events = []
    for cls, name in ((Collector, "collect"), (cp.CriticProcess, "submit"), (cp.CriticProcess, "result")):
        def spy(*args, _f=getattr(cls, name), _name=name, **kwargs):
            events.append(_name)
            return _f(*args, **kwargs)
        monkeypatch.setattr(cls, name, spy)
    # 8 minibatch steps an update: what is checked is the order and the bits, not the learning; no stop-point feature, so
    # that the run's TorchScript export compiles under mutmut too (its trampolines wrap the feature's forward, which
    # TorchScript cannot compile), and make mutation's fast tier runs this test against the update's mutants
    common = ("algo=safe_docking", "algo.features=null", "algo.anneal_lr=true", "algo.num_minibatches=4", "algo.update_epochs=2", "total_episodes=24",
              "checkpoint_every=3", "eval.episodes=1")
    train(_cfg(tmp_path, "one", "update_processes=1", *common))
    assert "submit" not in events
    events.clear()
    part = train(_cfg(tmp_path, "two", "update_processes=2", *common), stop_after_iterations=4)
    assert part["stopped"] and part["iterations"] == 4
    rows = (tmp_path / "two" / "iterations.csv").read_text().splitlines()
    assert len(rows) == 1 + 4  # the stop waited for the last critics and wrote its row
    # iterations 0 and 1 submit, the next rollout runs, then their result is read; 2 (a checkpoint)
    # and 3 (the stop) read theirs at once
    assert events == ["collect", "submit", "collect", "result", "submit", "collect", "result", "submit", "result",
                      "collect", "submit", "result"]
    train({"resume": str(tmp_path / "two")})
    for name in ("episodes.csv", "iterations.csv"):
        assert (tmp_path / "one" / name).read_bytes() == (tmp_path / "two" / name).read_bytes()
    w1, w2 = (load(tmp_path / r / CHECKPOINT) for r in ("one", "two"))
    for key in ("actor", "critic", "cost_critic", "opt_actor", "opt_critic", "opt_cost", "multiplier", "generator"):
        _assert_same(w1[key], w2[key], key)


def _assert_same(a, b, where: str) -> None:
    """Nested state dicts equal to the last bit."""
    if isinstance(a, dict):
        assert a.keys() == b.keys(), where
        for k in a:
            _assert_same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            _assert_same(x, y, f"{where}[{i}]")
    else:
        assert torch.equal(a, b) if torch.is_tensor(a) else a == b, where


def test_update_processes_other_than_1_or_2_is_refused_naming_the_key(tmp_path):
    with pytest.raises(ConfigError, match=r"^update_processes: .*1 or 2"):
        settings(_cfg(tmp_path, "bad", "update_processes=3"))


class _Pipe:
    """sys.stdin / sys.stdout stand-in: the worker reads and writes ``.buffer``."""

    def __init__(self, data: bytes = b""):
        import io

        self.buffer = io.BytesIO(data)


def _job(nets, opts, s: PPOSettings, gen: torch.Generator, where: str = "update") -> bytes:
    import pickle

    from wsr_ppo.algos.critic_process import _LEN

    b = _batch(nets)
    payload = [(nets[1], type(opts[1]), opts[1].defaults, opts[1].state_dict(), b.returns, b.values.detach(), "value loss", 0.5)]
    job = pickle.dumps((payload, b.obs, s, gen.get_state(), where))
    return _LEN.pack(len(job)) + job


def _answers(raw: bytes) -> list[tuple[bytes, object]]:
    import pickle

    from wsr_ppo.algos.critic_process import _LEN

    out, i = [], 0
    while i < len(raw):
        tag, (size,) = raw[i:i + 1], _LEN.unpack(raw[i + 1:i + 1 + _LEN.size])
        out.append((tag, pickle.loads(raw[i + 1 + _LEN.size:i + 1 + _LEN.size + size])))
        i += 1 + _LEN.size + size
    return out


def test_the_worker_loop_answers_each_job_in_order_and_sends_back_what_it_raised(monkeypatch):
    # the worker's side in this process (the pipe protocol of the module docstring): a good job,
    # a job whose targets are NaN, then a truncated one; each answer is exactly fit_critics'
    from wsr_ppo.algos.critic_process import _serve
    from wsr_ppo.algos.ppo import fit_critics

    s = replace(SETTINGS, vf_coef=0.5)
    nets, opts = _agent()
    good = _job(nets, opts, s, torch.Generator().manual_seed(3))
    nan_nets, nan_opts = _agent()
    next(nan_nets[1].parameters()).data[:] = float("nan")
    bad = _job(nan_nets, nan_opts, s, torch.Generator().manual_seed(3), where="iteration 7")
    stdin, stdout = _Pipe(good + bad + good[:20]), _Pipe()
    monkeypatch.setattr("sys.stdin", stdin)
    monkeypatch.setattr("sys.stdout", stdout)
    threads = torch.get_num_threads()
    try:
        _serve(1)
        assert torch.get_num_threads() == 1  # the worker's own thread count
    finally:
        torch.set_num_threads(threads)
    (tag1, (states, losses)), (tag2, err) = _answers(stdout.buffer.getvalue())  # the truncated job: no answer, the loop ends
    b = _batch(nets)
    ref = fit_critics([(nets[1], opts[1], b.returns, b.values.detach(), "value loss", 0.5)], b.obs, s, torch.Generator().manual_seed(3), "update")
    assert tag1 == b"K" and len(losses) == 1 and torch.equal(losses[0], ref[0])
    assert all(torch.equal(v, nets[1].state_dict()[k]) for k, v in states[0][0].items())
    assert states[0][1]["state"][0]["step"] == opts[1].state_dict()["state"][0]["step"] == s.update_epochs * s.num_minibatches
    assert tag2 == b"E" and isinstance(err, FloatingPointError) and "iteration 7, epoch 0, minibatch 0" in str(err)


def test_an_answer_that_does_not_pickle_comes_back_as_its_message(monkeypatch):
    import pickle

    from wsr_ppo.algos import critic_process
    from wsr_ppo.algos.critic_process import _LEN, _serve

    class Unpicklable(Exception):
        def __reduce__(self):
            raise TypeError("no pickling")

    def fail(*args):
        raise Unpicklable("the job failed")

    monkeypatch.setattr(critic_process, "_fit", fail)
    job = pickle.dumps(())
    stdout = _Pipe()
    monkeypatch.setattr("sys.stdin", _Pipe(_LEN.pack(len(job)) + job))
    monkeypatch.setattr("sys.stdout", stdout)
    threads = torch.get_num_threads()
    try:
        _serve(1)
    finally:
        torch.set_num_threads(threads)
    ((tag, err),) = _answers(stdout.buffer.getvalue())
    assert tag == b"E" and type(err) is RuntimeError and str(err) == "Unpicklable: the job failed (no pickling)"


def test_the_worker_starts_as_a_plain_subprocess_of_this_checkout_with_its_thread_count(monkeypatch):
    import subprocess
    import sys

    from wsr_ppo.algos import critic_process
    from wsr_ppo.algos.critic_process import _REPO, _worker_env

    monkeypatch.setenv("PYTHONPATH", "/elsewhere")
    monkeypatch.setenv("WSR_MARK", "kept")
    env = _worker_env(3)
    assert env["OMP_NUM_THREADS"] == env["MKL_NUM_THREADS"] == "3" and env["WSR_MARK"] == "kept"
    assert env["PYTHONPATH"] == f"{_REPO}{__import__('os').pathsep}/elsewhere"  # this checkout first, the caller's path kept
    monkeypatch.delenv("PYTHONPATH")
    assert _worker_env(1)["PYTHONPATH"] == str(_REPO)
    started = []

    class Popen:
        def __init__(self, args, **kwargs):
            started.append((args, kwargs))
            self.pid = 0

    monkeypatch.setattr(critic_process.subprocess, "Popen", Popen)
    monkeypatch.setattr(critic_process, "_shutdown", lambda proc: None)
    critic_process.CriticProcess()
    critic_process.CriticProcess(torch_threads=2)
    (args1, kw1), (args2, kw2) = started
    assert args1 == [sys.executable, "-m", "wsr_ppo.algos.critic_process", "1"] and args2[-1] == "2"  # one thread by default
    assert kw1 == {"stdin": subprocess.PIPE, "stdout": subprocess.PIPE, "env": _worker_env(1)} and kw2["env"] == _worker_env(2)


def test_shutdown_closes_the_pipe_of_a_live_worker_waits_2_s_then_kills_it():
    import subprocess

    from wsr_ppo.algos.critic_process import _shutdown

    class Proc:
        def __init__(self, alive: bool, exits: bool):
            self.alive, self.exits, self.calls = alive, exits, []
            self.stdin = type("Pipe", (), {"close": lambda _: self.calls.append("stdin.close")})()
            self.stdout = type("Pipe", (), {"close": lambda _: self.calls.append("stdout.close")})()

        def poll(self):
            return None if self.alive else 0

        def wait(self, timeout=None):
            self.calls.append(f"wait({timeout})")
            if timeout is not None and not self.exits:
                raise subprocess.TimeoutExpired("worker", timeout)

        def kill(self):
            self.calls.append("kill")

    for alive, exits, calls in ((True, True, ["stdin.close", "wait(2.0)", "stdout.close"]),
                                (True, False, ["stdin.close", "wait(2.0)", "kill", "wait(None)", "stdout.close"]),
                                (False, True, ["stdout.close"])):  # already gone: nothing to wait for
        proc = Proc(alive, exits)
        _shutdown(proc)
        assert proc.calls == calls, (alive, exits)


class _InProcess:
    """CriticProcess's protocol without the process: the job pickled and unpickled (the copies the
    pipe makes), the worker's _fit run here, the answer loaded back as CriticProcess.result does."""

    submitted = 0

    def submit(self, critics, obs, s, generator_state, where):
        import pickle

        self.submitted += 1
        payload = [(net, type(opt), opt.defaults, opt.state_dict(), targets, old, name, weight) for net, opt, targets, old, name, weight in critics]
        self._job = pickle.loads(pickle.dumps((payload, obs, s, generator_state, where)))

    def result(self, critics):
        from wsr_ppo.algos.critic_process import _fit

        states, losses = _fit(*self._job)
        for (net, opt, *_), (net_state, opt_state) in zip(critics, states):
            net.load_state_dict(net_state)
            opt.load_state_dict(opt_state)
        return losses


@pytest.mark.parametrize("constrained", [False, True], ids=["ppo", "ppo_lagrangian"])
def test_the_workers_half_in_this_process_gives_bitwise_the_one_process_update(constrained):
    # the same check as the second process's, with the worker's code (critic_process._fit,
    # ppo.fit_critics) run here, where coverage and mutation testing see it
    ref_state, ref_stats, ref_gen = _run_update(SETTINGS, constrained, None)
    proc = _InProcess()
    state, stats, gen = _run_update(SETTINGS, constrained, proc)
    assert proc.submitted == 2  # both updates handed their critics over
    assert all(torch.equal(a, b) for a, b in zip(ref_state, state)) and stats == ref_stats and torch.equal(gen, ref_gen)
    s = replace(SETTINGS, vf_coef=0.5, value_clip="clipped_prediction")  # the critics' settings reach the worker
    assert _run_update(s, constrained, _InProcess())[0][0].shape == ref_state[0].shape
    one, two = _run_update(s, constrained, None), _run_update(s, constrained, _InProcess())
    assert all(torch.equal(a, b) for a, b in zip(one[0], two[0])) and one[1] == two[1]
    assert not all(torch.equal(a, b) for a, b in zip(one[0], ref_state))  # and they change the result


def test_start_if_useful_starts_a_worker_only_for_two_processes_and_independent_halves(monkeypatch):
    from wsr_ppo.algos import critic_process

    monkeypatch.setattr(critic_process, "CriticProcess", lambda threads: ("worker", threads))
    assert critic_process.start_if_useful({"update_processes": 2, "torch_threads": 3}, SETTINGS) == ("worker", 3)
    assert critic_process.start_if_useful({"update_processes": 1, "torch_threads": 3}, SETTINGS) is None
    assert critic_process.start_if_useful({"update_processes": 2, "torch_threads": 3}, replace(SETTINGS, grad_clip="joint")) is None


def test_a_worker_that_died_is_reported_with_its_exit_code_before_and_during_the_update():
    from wsr_ppo.algos.critic_process import CriticProcessError

    proc = CriticProcess(torch_threads=1)
    try:
        nets, opts = _agent()
        critics = [(nets[1], opts[1], torch.zeros(N), torch.zeros(N), "value loss", 1.0)]
        proc._proc.kill()
        proc._proc.wait()
        with pytest.raises(CriticProcessError, match=rf"^the critic process \(pid {proc._proc.pid}\) died during the update \(exit code -9\)$"):
            proc.result(critics)
        with pytest.raises(CriticProcessError, match=rf"^the critic process \(pid {proc._proc.pid}\) died before the update: "):
            proc.submit(critics, torch.zeros(N, 2), SETTINGS, torch.Generator().get_state(), "update")
    finally:
        proc.close()
