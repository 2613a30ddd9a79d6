"""The critics' half of the PPO update in a second process, concurrent with the actor's half.

The actor and the critics share no parameters and have their own optimisers (Table 4), so within
one update the critics' K epochs (wsr_ppo.algos.ppo.fit_critics) need nothing from the actor's
but the minibatch order, which a copy of the update's generator reproduces. Threads cannot run the
two halves at once here: the small layers' Python overhead holds the interpreter lock (measured in
make bench). A process can. Each iteration ships the critics (modules and optimiser states, ~0.1 MB
each) and the batch's observations and targets to the worker, and loads what comes back, so the
trainer's networks, checkpoints and resumes are those of the one-process update, bit for bit.

The worker is started with ``spawn`` (no fork of a process that holds torch's thread pools) and
runs with the trainer's intra-op thread count. A dead worker or an error there stops the update
with the worker's message.
"""

from __future__ import annotations

from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from multiprocessing import get_context

import torch

from wsr_ppo.algos.hyperparams import PPOSettings

__all__ = ["CriticProcess"]


def _init_worker(torch_threads: int) -> None:
    torch.set_num_threads(torch_threads)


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


class CriticProcess:
    """One worker process for the critics' epochs of every update of a training run."""

    def __init__(self, torch_threads: int = 1):
        self._pool = ProcessPoolExecutor(max_workers=1, mp_context=get_context("spawn"), initializer=_init_worker,
                                         initargs=(torch_threads,))
        self._future: Future | None = None
        self._pool.submit(int)  # start the worker now: its start (~2 s, torch's import) overlaps the first rollout

    def submit(self, critics: list[tuple], obs: torch.Tensor, s: PPOSettings, generator_state: torch.Tensor, where: str) -> None:
        """Start the critics' epochs: ``critics`` as ``fit_critics`` takes them."""
        payload = [(net, type(opt), opt.defaults, opt.state_dict(), targets, old, name, weight)
                   for net, opt, targets, old, name, weight in critics]
        self._future = self._pool.submit(_fit, payload, obs, s, generator_state, where)

    def result(self, critics: list[tuple]) -> list[torch.Tensor]:
        """Wait for the epochs, load the new weights and optimiser states into ``critics``; each
        critic's minibatch losses, in order."""
        future, self._future = self._future, None
        try:
            states, losses = future.result()
        except BrokenProcessPool as exc:
            raise RuntimeError(f"the critic process died during the update ({exc})") from exc
        for (net, opt, *_), (net_state, opt_state) in zip(critics, states):
            net.load_state_dict(net_state)
            opt.load_state_dict(opt_state)
        return losses

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)
