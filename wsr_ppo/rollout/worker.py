"""The environment side of a rollout: a slice of the batched simulator stepped from a shared block.

This module never imports torch. It is what a rollout worker process runs
(``python -m wsr_ppo.rollout.worker``), and the in-process backend runs the same ``EnvSlice`` code,
so 0 workers and W workers execute identical arithmetic.

Shared block: one float64 array of shape (len(ROWS), B) for the whole batch of B
environments; each slice owns the columns [lo, hi). The trainer writes the ``action`` row, a
slice steps its environments and writes every other row.

Pipe protocol (worker stdin / stdout, binary):
  startup   parent -> u32 length + JSON {"shm", "num_envs", "lo", "hi", "params"}
            worker -> b"R" + u32 length + JSON {"pid", "torch_loaded"}
  b"r" + i64 seed (-1: no reseed)   reset the slice           -> b"."
  b"s"                              step the slice            -> b"."
  b"q"                              exit
  any error                         -> b"E" + u32 length + traceback text, then exit 1
EOF on stdin (the trainer died) makes the worker exit, so no worker outlives its trainer.
"""

from __future__ import annotations

import json
import os
import struct
import sys
import traceback

import numpy as np

from envs import scenarios
from envs.arresting_gear import ArrestingGearVectorEnv
from envs.params import EnvParams, from_dict

#: rows of the shared block, in order
ROWS = ("action", "obs_x", "obs_v", "reward", "terminated", "truncated", "success", "r_base", "r_pbrs", "r_final", "cost", "arresting_force",
        "push")  # push: each plant's water force at the dock speed [N], set at reset (algo.told_push reads it)
ROW = {name: i for i, name in enumerate(ROWS)}


class EnvSlice:
    """Environments [lo, hi) of a batch of B, reading actions from and writing results to
    ``block`` (shape (len(ROWS), B)). Finished environments are not reset until ``reset``;
    the trainer ignores what they do after their episode ended."""

    def __init__(self, params: EnvParams, block: np.ndarray, lo: int, hi: int):
        self.block, self.lo, self.hi = block, lo, hi
        self.env = ArrestingGearVectorEnv(hi - lo, params, autoreset_mode="disabled", env_index_offset=lo)

    def reset(self, seed: int | None) -> None:
        obs, _ = self.env.reset(seed=seed)
        b = self.block[:, self.lo : self.hi]
        b[ROW["obs_x"]], b[ROW["obs_v"]] = obs[:, 0], obs[:, 1]
        b[ROW["reward"] :] = 0.0
        b[ROW["push"]] = scenarios.dock_push(self.env.params, self.env.values)  # the episode's plant: constant until the next reset

    def step(self) -> None:
        b = self.block[:, self.lo : self.hi]
        obs, rew, term, trunc, info = self.env.step(b[ROW["action"]][:, None])
        b[ROW["obs_x"]], b[ROW["obs_v"]] = obs[:, 0], obs[:, 1]
        b[ROW["reward"]], b[ROW["terminated"]], b[ROW["truncated"]] = rew, term, trunc
        for key in ("success", "r_base", "r_pbrs", "r_final", "cost", "arresting_force"):
            b[ROW[key]] = info[key]


# ---------------------------------------------------------------------------- process side
def _read_exact(fd: int, n: int) -> bytes:
    buf = b""
    while len(buf) < n:
        chunk = os.read(fd, n - len(buf))
        if not chunk:
            raise EOFError
        buf += chunk
    return buf


def _send(fd: int, tag: bytes, payload: bytes = b"") -> None:
    msg = tag + (struct.pack("<I", len(payload)) + payload if tag != b"." else b"")
    while msg:
        msg = msg[os.write(fd, msg) :]


def main() -> int:
    from multiprocessing import resource_tracker, shared_memory

    fd_in = sys.stdin.buffer.fileno()
    fd_out = os.dup(sys.stdout.buffer.fileno())
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())  # stray prints go to stderr, not the protocol
    try:
        (n,) = struct.unpack("<I", _read_exact(fd_in, 4))
        spec = json.loads(_read_exact(fd_in, n))
        # The trainer owns (and unlinks) the block. Attaching would register it with a
        # resource tracker of this process (one more process per worker, and an unlink at exit).
        register, resource_tracker.register = resource_tracker.register, lambda *a, **k: None
        try:
            shm = shared_memory.SharedMemory(name=spec["shm"])
        finally:
            resource_tracker.register = register
        block = np.ndarray((len(ROWS), spec["num_envs"]), dtype=np.float64, buffer=shm.buf)
        envs = EnvSlice(from_dict(spec["params"]), block, spec["lo"], spec["hi"])
        _send(fd_out, b"R", json.dumps({"pid": os.getpid(), "torch_loaded": "torch" in sys.modules}).encode())
        # fault injection for tests: WSR_PPO_WORKER_FAULT="<lo>:<file>" makes the worker whose slice
        # starts at env <lo> raise on its first step once <file> exists (the test picks the moment)
        lo, _, trigger = os.environ.get("WSR_PPO_WORKER_FAULT", "").partition(":")
        trigger = trigger if trigger and int(lo) == spec["lo"] else None
        steps = 0
        while True:
            cmd = _read_exact(fd_in, 1)
            if cmd == b"s":
                steps += 1
                if trigger is not None and os.path.exists(trigger):
                    raise RuntimeError(f"injected fault (WSR_PPO_WORKER_FAULT) at step {steps}")
                envs.step()
            elif cmd == b"r":
                (seed,) = struct.unpack("<q", _read_exact(fd_in, 8))
                envs.reset(None if seed < 0 else seed)
            elif cmd == b"q":
                break
            else:
                raise ValueError(f"unknown command {cmd!r}")
            _send(fd_out, b".")
    except EOFError:  # the trainer went away
        return 0
    except BaseException:  # noqa: BLE001 - everything goes back to the trainer
        try:
            _send(fd_out, b"E", traceback.format_exc().encode())
        except OSError:
            pass
        return 1
    finally:
        block = envs = None  # release the buffer before closing the mapping
        try:
            shm.close()
        except (NameError, BufferError):
            pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
