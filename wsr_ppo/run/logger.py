"""Run logging: TensorBoard scalars + hparams, and CSV files beside them for plotting.

Files in the run directory:
  tb/              TensorBoard events (CleanRL's tags, step = episodes completed)
  episodes.csv     one row per training episode (return, length, success, recovery time, parts)
  iterations.csv   one row per iteration, every deterministic metric (no wall-clock columns,
                   so two runs with the same seed give byte-identical files)
On resume, rows past the checkpoint are dropped and TensorBoard purges the events logged after
it, so the curves continue unbroken; a CSV of a version that logged fewer columns gets the new header,
its earlier rows blank there.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

from torch.utils.tensorboard import SummaryWriter
from torch.utils.tensorboard.summary import hparams as hparams_summary

from wsr_ppo.run.checkpoint import CheckpointError

EPISODE_FIELDS = ("episode", "iteration", "env", "return", "length", "success", "recovery_time", "r_base", "r_pbrs", "r_final")
#: metrics that depend on the wall clock; TensorBoard only
TIMING = ("charts/SPS", "time/rollout_s", "time/update_s", "time/elapsed_s")


def _rewrite_csv(path: Path, fields, rows) -> None:
    """Write ``rows`` under the header ``fields`` (a column a row lacks stays empty), atomically."""
    tmp = path.with_suffix(".tmp")
    with tmp.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(fields), restval="")
        w.writeheader()
        w.writerows(rows)
    tmp.replace(path)


def _truncate_csv(path: Path, key: str, limit: int) -> None:
    """Keep the header and the rows whose integer column ``key`` is < limit."""
    if not path.is_file():
        return
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    if rows:
        _rewrite_csv(path, rows[0].keys(), (r for r in rows if int(r[key]) < limit))


def _match_columns(path: Path, fields: list[str]) -> None:
    """Before a resumed run appends to ``path``: a file written by a version that logged fewer columns
    gets this run's header, its rows kept with those columns empty (a row appended under the old header
    would put its numbers under the wrong names). A file with a column this run does not log is refused:
    episodes.csv before any work, iterations.csv when the run logs its first iteration (before that
    iteration's checkpoint, so the run loses nothing)."""
    with path.open(newline="") as f:
        header = next(csv.reader(f), [])
        if header == fields:
            return
        missing = [k for k in header if k not in fields]
        if missing:
            raise CheckpointError(f"{path}: its columns {missing} are not logged by this run's config: resume it with the version that wrote it")
        rows = list(csv.DictReader(f, fieldnames=header))
    _rewrite_csv(path, fields, rows)


class RunLogger:
    def __init__(self, run_dir: Path, hparams: dict, resume_episodes: int | None = None, resume_iteration: int | None = None,
                 episode_fields=EPISODE_FIELDS, resume_step: int | None = None):
        """``resume_step``: TensorBoard's step at the checkpoint when it is not the episode count
        (a Gymnasium run logs against env steps)."""
        self.run_dir = Path(run_dir)
        resumed = resume_episodes is not None
        if resumed:
            _truncate_csv(self.run_dir / "episodes.csv", "episode", resume_episodes)
            _truncate_csv(self.run_dir / "iterations.csv", "iteration", resume_iteration)
        self._episodes = self._open("episodes.csv", episode_fields, resumed)  # before TensorBoard: a log it cannot continue is refused first
        # the checkpoint's own point (its step) stays; everything logged after it goes
        step = resume_episodes if resume_step is None else resume_step
        self.tb = SummaryWriter(str(self.run_dir / "tb"), purge_step=step + 1 if resumed else None)
        if not resumed:
            # hparams in the same run as the scalars (add_hparams would open a second run)
            metrics = {"charts/success_rate": math.nan, "charts/episodic_return": math.nan, "eval/success_rate": math.nan}
            for summary in hparams_summary(_flat_hparams(hparams), metrics):
                self.tb.file_writer.add_summary(summary)
        self._iterations = None
        self._iter_fields: list[str] | None = None
        self._resumed = resumed

    def _open(self, name: str, fields, append: bool):
        path = self.run_dir / name
        exists = append and path.is_file() and path.stat().st_size > 0
        if exists:
            _match_columns(path, list(fields))
        f = path.open("a" if exists else "w", newline="")
        w = csv.DictWriter(f, fieldnames=list(fields))
        if not exists:
            w.writeheader()
        return f, w

    def episodes(self, rows: list[dict]) -> None:
        f, w = self._episodes
        w.writerows(rows)
        f.flush()

    def iteration(self, step: int, metrics: dict) -> None:
        for tag, val in metrics.items():
            if val is not None:  # nan (e.g. recovery time with no success) shows as a gap
                self.tb.add_scalar(tag, val, step)
        row = {k: v for k, v in metrics.items() if k not in TIMING}
        if self._iterations is None:
            self._iter_fields = list(row)
            self._iterations = self._open("iterations.csv", self._iter_fields, self._resumed)
        f, w = self._iterations
        w.writerow(row)
        f.flush()

    def close(self) -> None:
        self.tb.flush()
        self.tb.close()
        for handle in (self._episodes, self._iterations):
            if handle:
                handle[0].close()


def _flat_hparams(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flat_hparams(v, key + "."))
        elif isinstance(v, (bool, int, float, str)):
            out[key] = v
        elif v is None:
            out[key] = "null"
        else:
            out[key] = str(v)
    return out
