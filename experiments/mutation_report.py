"""The report of a mutation run (make mutation): score per module, every surviving mutant.

    python experiments/mutation_report.py [--out docs/results/mutation]

Reads what ``mutmut run`` left in mutants/ (one ``<module>.meta`` per mutated module, the
exit code of the fast test tier against each mutant) and the committed list of equivalent
mutants (``<out>/equivalent.yaml``: mutants that no test can kill because they do not change
behaviour, each with a one-line reason). Writes to ``--out``:

  scores.csv   per module: mutants, killed, survived, equivalent, timeouts, the score
               killed / (mutants - equivalent)
  report.md    the table and every survivor that is not listed as equivalent, with its diff

A mutant is named by its function and the mutated line (``equivalent.yaml`` keys), not by
mutmut's number, so the list stays valid when unrelated code changes. Exit 1 if any module
scores below the target (95%).
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
import tomllib
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
TARGET = 0.95
KILLED = {1, 3}  # mutmut's exit codes: the tests failed (3: pytest's internal error)
TIMEOUT = {36, 24, -24, 152, 255}


def _diff(name: str) -> str:
    out = subprocess.run([sys.executable, "-m", "mutmut", "show", name], capture_output=True, text=True, cwd=ROOT)
    return out.stdout.strip()


def _key(name: str, diff: str) -> str:
    """'<module>.<function>: <mutated line>' (the first added line of the diff, stripped)."""
    module, mangled = name.rsplit(".", 1)
    func = module + "." + mangled.split("__mutmut_")[0].removeprefix("x_").removeprefix("xǁ").replace("ǁ", ".")
    added = [l[1:].strip() for l in diff.splitlines() if l.startswith("+") and not l.startswith("+++")]
    return f"{func}: {added[0] if added else '(line removed)'}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "results" / "mutation"))
    out = Path(ap.parse_args().out)
    modules = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["mutmut"]["only_mutate"]
    eq_path = out / "equivalent.yaml"
    equivalent: dict[str, str] = (yaml.safe_load(eq_path.read_text()) or {}) if eq_path.is_file() else {}
    rows, survivors, used = [], [], set()
    for module in modules:
        meta = ROOT / "mutants" / f"{module}.meta"
        if not meta.is_file():
            print(f"{meta}: missing; run `make mutation` (mutmut run) first", file=sys.stderr)
            return 2
        codes = json.loads(meta.read_text())["exit_code_by_key"]
        if any(c is None for c in codes.values()):
            print(f"{meta}: {sum(c is None for c in codes.values())} mutants not checked yet; run `mutmut run` to the end", file=sys.stderr)
            return 2
        killed = sum(c in KILLED for c in codes.values())
        timeouts = sum(c in TIMEOUT for c in codes.values())  # an endless loop is caught: counted as killed
        n_eq, alive = 0, []
        for name, code in sorted(codes.items()):
            if code in KILLED or code in TIMEOUT:
                continue
            diff = _diff(name)
            key = _key(name, diff)
            if key in equivalent:
                n_eq += 1
                used.add(key)
            else:
                alive.append((name, key, code, diff))
        score = (killed + timeouts) / max(1, len(codes) - n_eq)
        rows.append({"module": module, "mutants": len(codes), "killed": killed, "timeouts": timeouts, "equivalent": n_eq,
                     "survived": len(alive), "score": round(score, 4)})
        survivors += [(module, *a) for a in alive]
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "scores.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    tot = {k: sum(r[k] for r in rows) for k in ("mutants", "killed", "timeouts", "equivalent", "survived")}
    lines = ["# Mutation testing: surviving mutants", "",
             "`make mutation` (mutmut over the core modules, the fast test tier `-m \"not slow\"` against each mutant).",
             f"Score = (killed + timeouts) / (mutants - equivalent); target {TARGET:.0%} per module. "
             f"Equivalent mutants and why: `equivalent.yaml`.", "",
             "| module | mutants | killed | timeouts | equivalent | survived | score |", "|---|---|---|---|---|---|---|"]
    lines += [f"| {r['module']} | {r['mutants']} | {r['killed']} | {r['timeouts']} | {r['equivalent']} | {r['survived']} | {r['score']:.1%} |" for r in rows]
    lines += [f"| all | {tot['mutants']} | {tot['killed']} | {tot['timeouts']} | {tot['equivalent']} | {tot['survived']} | "
              f"{(tot['killed'] + tot['timeouts']) / max(1, tot['mutants'] - tot['equivalent']):.1%} |", ""]
    lines += ["## Survivors not listed as equivalent", ""] + (["None."] if not survivors else [])
    for module, name, key, code, diff in survivors:
        lines += [f"### {name} (exit code {code})", f"`{key}`", "", "```diff", diff, "```", ""]
    lines += ["## Equivalent mutants of this run, and why", ""] + [f"- `{k}`: {equivalent[k]}" for k in sorted(used)] + [""]
    stale = sorted(set(equivalent) - used)
    if stale:
        lines += ["## Listed as equivalent but not found (the code changed: review equivalent.yaml)", ""] + [f"- `{k}`" for k in stale]
    (out / "report.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines[5 : 7 + len(rows) + 1]))
    print(f"wrote {out / 'scores.csv'} and {out / 'report.md'}; {len(survivors)} unexplained survivors")
    return 0 if all(r["score"] >= TARGET for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
