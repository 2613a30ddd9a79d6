"""Run an experiments/ script as its own process, as a user's command line does, without paying the
interpreter's start-up each time.

A test that runs ``python experiments/train.py ...`` as a subprocess spends ~3.5 s of each start-up
importing torch (2.0 s), torch._dynamo (1.3 s, imported by torch.optim's first optimiser) and Hydra
before the script does anything; a smoke run's training is ~1 s. Here each script runs in a child
forked from multiprocessing's fork server, which imported those libraries once (``preload``): its
own process, pid, working directory, environment, stdout and stderr files, exit code and atexit
handlers, the script run as ``__main__`` with its own ``sys.argv`` and the ``sys.path`` a fresh
interpreter has. The server is single-threaded (conftest sets one OpenMP/BLAS thread, so none of
the preloaded libraries starts a thread pool) and runs nothing of ours.

What a fork cannot give, and the tests that need it keep ``subprocess``: a fresh interpreter's
import-time environment (``PYTHONPATH``'s sitecustomize, ``OMP_NUM_THREADS`` read when torch loads),
its own hash seed (tests that compare two processes byte for byte), and signals sent to a
``Popen`` handle while it runs.
"""

from __future__ import annotations

import atexit
import json
import multiprocessing
import os
import runpy
import subprocess
import sys
import tempfile
from functools import cache
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: what every entry point imports before its own work; each preloaded module is one the scripts load anyway
PRELOAD = ["numpy", "torch", "torch._dynamo", "torch.optim", "hydra", "omegaconf", "matplotlib", "matplotlib.pyplot"]

_CONTEXT = multiprocessing.get_context("forkserver")
_CONTEXT.set_forkserver_preload(PRELOAD)


@cache
def _interpreter_path() -> list[str]:
    """sys.path of a fresh ``python script.py`` less its first entry (the script's folder)."""
    out = subprocess.run([sys.executable, "-c", "import json, sys; print(json.dumps(sys.path[1:]))"],
                         capture_output=True, text=True, check=True, cwd=ROOT)
    return json.loads(out.stdout)


def _main(script: str, args: list[str], cwd: str, env: dict[str, str], path: list[str], out: str, err: str) -> None:
    """The child: become ``python script *args`` run in cwd with env, stdout and stderr to the files."""
    os.environ.clear()
    os.environ.update(env)
    os.chdir(cwd)
    for fd, name in ((1, out), (2, err)):
        f = os.open(name, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
        os.dup2(f, fd)
        os.close(f)
    sys.stdin = open(os.devnull)
    sys.stdout = open(1, "w", encoding="utf-8", closefd=False)
    sys.stderr = open(2, "w", encoding="utf-8", closefd=False)
    sys.argv = [script, *args]
    sys.path[:] = [str(Path(script).parent), *path]
    try:
        runpy.run_path(script, run_name="__main__")
    finally:
        atexit._run_exitfuncs()  # what the interpreter runs at exit (multiprocessing's child exit skips it)
        sys.stdout.flush()
        sys.stderr.flush()


def run(script: str, *args: str, cwd: Path | str | None = None, timeout: float = 300,
        env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    """``subprocess.run([python, experiments/<script>.py, *args], capture_output=True, text=True, ...)``
    in a forked child (``script`` an entry point's name, or a path ending in .py); ``env`` adds to (does
    not replace) this process's environment. Raises subprocess.TimeoutExpired (the child killed) past
    ``timeout`` [s]."""
    path = str(Path(script).resolve() if script.endswith(".py") else ROOT / "experiments" / f"{script}.py")
    with tempfile.TemporaryDirectory() as tmp:
        out, err = Path(tmp, "stdout"), Path(tmp, "stderr")
        out.touch(), err.touch()
        child = _CONTEXT.Process(target=_main, args=(path, list(args), str(cwd or os.getcwd()), {**os.environ, **(env or {})},
                                                     _interpreter_path(), str(out), str(err)))
        child.start()
        child.join(timeout)
        if child.exitcode is None:
            child.kill()
            child.join()
            raise subprocess.TimeoutExpired([path, *args], timeout)
        return subprocess.CompletedProcess([sys.executable, path, *args], child.exitcode,
                                           out.read_text(), err.read_text())
