"""What a run's numbers depend on besides its config: the library versions and the machine.

Same seed and config give bitwise-identical runs on one machine with one build of torch and
NumPy; another CPU or another build may pick other float kernels (README, "Reproducibility"), so
every run's summary.json records these.
"""

from __future__ import annotations

import platform
import sys
from importlib import metadata

#: the packages whose kernels or algorithms the numbers of a run depend on
PACKAGES = ("torch", "numpy", "scipy", "gymnasium", "hydra-core")


def _cpu() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def git_commit(root) -> str:
    """The short hash of the checkout at ``root`` ("unknown" outside git)."""
    import subprocess

    out = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=root)
    return out.stdout.strip() or "unknown"


def versions() -> dict[str, str]:
    """{package: version} for PACKAGES, plus python, the machine and the CPU model."""
    out = {"python": sys.version.split()[0], "machine": platform.machine(), "cpu": _cpu()}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    try:
        import torch

        out["torch_cpu_capability"] = torch.backends.cpu.get_cpu_capability()
    except Exception:  # noqa: BLE001 - informative only
        pass
    return out
