"""The critics' half of the PPO update in a second process, concurrent with the actor's half.

The actor and the critics share no parameters and have their own optimisers (Table 4), so within
one update the critics' K epochs (wsr_ppo.algos.ppo.fit_critics) need nothing from the actor's
but the minibatch order, which a copy of the update's generator reproduces. Threads cannot run the
two halves at once here: the small layers' Python overhead holds the interpreter lock (measured in
make bench). A process can. Each iteration ships the critics (modules and optimiser states, ~0.1 MB
each) and the batch's observations and targets to the worker, and loads what comes back, so the
trainer's networks, checkpoints and resumes are those of the one-process update, bit for bit.
The next rollout needs only the actor, so the trainer reads the critics' result after it
(wsr_ppo.run.train.PPOAgent.iteration): the critics' epochs overlap the actor's and the rollout.

The worker is a plain subprocess (``python -m wsr_ppo.algos.critic_process <torch threads>``), not
a multiprocessing child: a job of a Hydra launcher may run inside a joblib/loky, submitit or Ray
worker whose multiprocessing start method a spawned child cannot recreate. Pipe protocol
(stdin / stdout, binary): the parent sends u64 length + pickle of one job; the worker answers
b"K" or b"E" + u64 length + pickle of the result or of the exception it raised (re-raised here, so
a NaN there stops the run with its context). EOF on stdin (the trainer died) ends the worker.
"""

from __future__ import annotations

import os
import pickle
import struct
import subprocess
import sys
import weakref
from pathlib import Path

import torch

from wsr_ppo.algos.hyperparams import PPOSettings

__all__ = ["CriticProcess", "CriticProcessError", "start_if_useful"]

_REPO = Path(__file__).resolve().parents[2]
_LEN = struct.Struct("<Q")


class CriticProcessError(RuntimeError):
    """The critic process died or sent something unreadable."""


def _fit(payload: list[tuple], obs: torch.Tensor, s: PPOSettings, generator_state: torch.Tensor, where: str):
    """Worker side: rebuild each critic's optimiser, run the epochs, return the new states."""
    from wsr_ppo.algos.ppo import fit_critics

    critics = []
    for net, opt_class, defaults, opt_state, targets, old, name, weight in payload:
        opt = opt_class(net.parameters(), **defaults)
        opt.load_state_dict(opt_state)
        critics.append((net, opt, targets, old, name, weight))
    generator = torch.Generator()
    generator.set_state(generator_state)
    losses = fit_critics(critics, obs, s, generator, where)
    return [(net.state_dict(), opt.state_dict()) for net, opt, *_ in critics], losses


def _read(stream, n: int) -> bytes | None:
    data = stream.read(n)
    return data if len(data) == n else None


def _worker_env(torch_threads: int) -> dict[str, str]:
    """The worker's environment: this one, its thread pools sized, this checkout first on PYTHONPATH."""
    return dict(os.environ, OMP_NUM_THREADS=str(torch_threads), MKL_NUM_THREADS=str(torch_threads),
                PYTHONPATH=os.pathsep.join(filter(None, [str(_REPO), os.environ.get("PYTHONPATH")])))


def _shutdown(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.stdin.close()  # EOF: the worker exits
        try:
            proc.wait(timeout=2.0)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    proc.stdout.close()


class CriticProcess:
    """One worker process for the critics' epochs of every update of a training run."""

    def __init__(self, torch_threads: int = 1):
        # started now: its start (~2 s, torch's import) overlaps the first rollout
        self._proc = subprocess.Popen([sys.executable, "-m", "wsr_ppo.algos.critic_process", str(int(torch_threads))],
                                      stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=_worker_env(torch_threads))
        self._finalizer = weakref.finalize(self, _shutdown, self._proc)

    def submit(self, critics: list[tuple], obs: torch.Tensor, s: PPOSettings, generator_state: torch.Tensor, where: str) -> None:
        """Start the critics' epochs: ``critics`` as ``fit_critics`` takes them."""
        payload = [(net, type(opt), opt.defaults, opt.state_dict(), targets, old, name, weight)
                   for net, opt, targets, old, name, weight in critics]
        job = pickle.dumps((payload, obs, s, generator_state, where), protocol=pickle.HIGHEST_PROTOCOL)
        try:
            self._proc.stdin.write(_LEN.pack(len(job)) + job)
            self._proc.stdin.flush()
        except (BrokenPipeError, OSError) as exc:
            raise CriticProcessError(f"the critic process (pid {self._proc.pid}) died before the update: {exc}") from exc

    def result(self, critics: list[tuple]) -> list[torch.Tensor]:
        """Wait for the epochs, load the new weights and optimiser states into ``critics``; each
        critic's minibatch losses, in order. Re-raises what the worker raised."""
        out = self._proc.stdout
        tag, size = _read(out, 1), _read(out, _LEN.size)
        body = _read(out, _LEN.unpack(size)[0]) if tag in (b"K", b"E") and size else None
        if body is None:
            code = self._proc.wait(timeout=5.0) if self._proc.poll() is None else self._proc.returncode
            raise CriticProcessError(f"the critic process (pid {self._proc.pid}) died during the update (exit code {code})")
        answer = pickle.loads(body)
        if tag == b"E":
            raise answer
        states, losses = answer
        for (net, opt, *_), (net_state, opt_state) in zip(critics, states):
            net.load_state_dict(net_state)
            opt.load_state_dict(opt_state)
        return losses

    def close(self) -> None:
        self._finalizer()


def start_if_useful(top: dict, s: PPOSettings) -> CriticProcess | None:
    """The trainers' one rule: a critic process when ``update_processes`` is 2 and the update's
    halves are independent (wsr_ppo.algos.ppo.critics_apart); otherwise None (one process)."""
    from wsr_ppo.algos.ppo import critics_apart

    return CriticProcess(top["torch_threads"]) if top["update_processes"] == 2 and critics_apart(s) else None


def _serve(torch_threads: int) -> None:
    """The worker's loop: one job in, one answer out, until EOF."""
    torch.set_num_threads(torch_threads)
    inp, out = sys.stdin.buffer, sys.stdout.buffer
    while (size := _read(inp, _LEN.size)) is not None:
        job = _read(inp, _LEN.unpack(size)[0])
        if job is None:
            break
        try:
            tag, answer = b"K", _fit(*pickle.loads(job))
        except Exception as exc:  # noqa: BLE001 - sent back and re-raised by the trainer
            tag, answer = b"E", exc
        try:
            body = pickle.dumps(answer, protocol=pickle.HIGHEST_PROTOCOL)
        except Exception as exc:  # noqa: BLE001 - an exception that does not pickle: its message
            tag, body = b"E", pickle.dumps(RuntimeError(f"{type(answer).__name__}: {answer} ({exc})"))
        out.write(tag + _LEN.pack(len(body)) + body)
        out.flush()


if __name__ == "__main__":
    _serve(int(sys.argv[1]))
