"""tests/forked.py runs a script as a fresh interpreter would: the same exit code, stdout, stderr,
files and atexit handlers, with its own argv, sys.path, working directory and environment."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import torch

import forked

pytestmark = pytest.mark.slow  # subprocesses: left out of `make test-fast`

CASES = [("train", ["experiment=smoke", "algo.clip_coef=2"]),    # a refusal of ours: one line, exit 2
         ("train", ["experiment=no_such_experiment"]),           # Hydra's: its message, exit 1
         ("evaluate", ["checkpoint=missing_run"])]                # another entry point's refusal (the working
                                                                  # directory: the smoke-run test below)


@pytest.mark.parametrize("script,args", CASES)
def test_a_forked_entry_point_answers_as_a_fresh_interpreter(tmp_path, script, args):
    fresh = subprocess.run([sys.executable, str(forked.ROOT / "experiments" / f"{script}.py"), *args, f"hydra.run.dir={tmp_path / 'a'}"],
                           capture_output=True, text=True, cwd=tmp_path, timeout=120)
    fork = forked.run(script, *args, f"hydra.run.dir={tmp_path / 'a'}", cwd=tmp_path, timeout=120)
    assert fresh.returncode != 0
    assert (fork.returncode, fork.stdout, fork.stderr) == (fresh.returncode, fresh.stdout, fresh.stderr)


def test_a_smoke_run_writes_what_a_fresh_interpreter_writes_in_its_working_directory(tmp_path):
    from test_trainer import _run_files, _weights

    args = ["experiment=smoke", "progress=false", "run_dir=run"]  # relative: each in its own working directory
    (tmp_path / "a").mkdir(), (tmp_path / "b").mkdir()
    fresh = subprocess.run([sys.executable, str(forked.ROOT / "experiments" / "train.py"), *args],
                           capture_output=True, text=True, cwd=tmp_path / "a", timeout=120)
    fork = forked.run("train", *args, cwd=tmp_path / "b")
    assert fresh.returncode == fork.returncode == 0, fork.stderr
    seconds = re.compile(r" in \d+ s;")  # the wall clock aside
    assert seconds.sub("", fork.stdout) == seconds.sub("", fresh.stdout) and fork.stderr == fresh.stderr == ""
    assert _run_files(tmp_path / "a" / "run") == _run_files(tmp_path / "b" / "run")
    wa, wb = _weights(tmp_path / "a" / "run"), _weights(tmp_path / "b" / "run")
    assert all(torch.equal(wa[k], wb[k]) for k in wa)


PROBE = """import atexit, os, sys
atexit.register(lambda: print("atexit ran"))
print(sys.argv, os.getcwd(), os.environ.get("WSR_FORKED_PROBE"), sys.path[0] == os.path.dirname(os.path.abspath(__file__)))
print("to stderr", file=sys.stderr)
sys.exit(3)
"""


def test_the_child_has_its_argv_working_directory_environment_path_exit_code_and_atexit(tmp_path):
    script = tmp_path / "probe.py"
    script.write_text(PROBE)
    (tmp_path / "cwd").mkdir()
    fresh = subprocess.run([sys.executable, str(script), "x=1", "-m"], capture_output=True, text=True, cwd=tmp_path / "cwd",
                           env={**os.environ, "WSR_FORKED_PROBE": "on"}, timeout=60)
    fork = forked.run(str(script), "x=1", "-m", cwd=tmp_path / "cwd", env={"WSR_FORKED_PROBE": "on"})
    assert fresh.stdout == f"['{script}', 'x=1', '-m'] {tmp_path / 'cwd'} on True\natexit ran\n"
    assert (fork.returncode, fork.stdout, fork.stderr) == (fresh.returncode, fresh.stdout, fresh.stderr) == (3, fresh.stdout, "to stderr\n")


def test_a_child_past_its_timeout_is_killed_and_raises(tmp_path):
    script = tmp_path / "hang.py"
    script.write_text("import time\ntime.sleep(60)\n")
    with pytest.raises(subprocess.TimeoutExpired):
        forked.run(str(script), timeout=1)
