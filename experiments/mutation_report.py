"""The report of a mutation run (make mutation): score per module, every surviving mutant.

    python experiments/mutation_report.py --part algos          # -> docs/results/mutation/algos/
    python experiments/mutation_report.py --part algos --globs  # the part's mutant names for ``mutmut run``

Reads what ``mutmut run`` left in mutants/ (one ``<module>.meta`` per mutated module, the
exit code of the fast test tier against each mutant) for the modules of [tool.mutmut]
only_mutate in one part (``PARTS``: make mutation runs and reports each part on its own, so that
each stays within ~15 min on 2 cores), and two committed lists in docs/results/mutation/:
  equivalent.yaml  mutants that no test can kill because they do not change behaviour
  slow_only.yaml   mutants that change behaviour but that only a slow test can reach (the slow
                   test that kills each, and why the fast tier cannot)
each keyed by mutant, with a one-line reason (slow_only.yaml also takes '<module>.<function>: *',
every mutant of a function). Writes to docs/results/mutation/<part>/:

  scores.csv   per module: mutants, killed, timeouts, equivalent, slow only, survived, the score
               (killed + timeouts) / (mutants - equivalent) of the fast tier
  report.md    the table, every survivor listed in neither file (with its diff), and the listed ones
  run.json     the part's wall-clock [s] (``--seconds``, measured by make mutation), cores, commit

and docs/results/mutation/report.md, every module of every part reported so far in one table.

A mutant is named by its function and the mutated line (``equivalent.yaml`` keys), not by
mutmut's number, so the list stays valid when unrelated code changes. Exit 1 if any module
scores below the target (95%).
"""

from __future__ import annotations

import argparse
import csv
import fnmatch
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


LISTS = ROOT / "docs" / "results" / "mutation"
#: the parts of make mutation: path prefixes of [tool.mutmut] only_mutate, or '<module path>::<function>'
#: for one function ('Class.method') of a module split over parts, so that each part stays within ~15 min
_STEP = ("ArrestingGearVectorEnv.step", "ArrestingGearVectorEnv._mechanics", "ArrestingGearVectorEnv._physics",
         "ArrestingGearVectorEnv._exit_tension", "ArrestingGearVectorEnv._obs", "ArrestingGearVectorEnv._stop_point",
         "ArrestingGearVectorEnv._check_finite", "ArrestingGearVectorEnv._indices", "ArrestingGearEnv.step")
_SETUP = ("ArrestingGearVectorEnv.__init__", "ArrestingGearVectorEnv._refresh_derived", "ArrestingGearVectorEnv._reset_envs",
          "ArrestingGearVectorEnv.reset", "ArrestingGearEnv.__init__", "ArrestingGearEnv.reset", "_autoreset_mode", "_params")
PARTS = {
    "algos": ("wsr_ppo/algos/",),
    "loop": ("wsr_ppo/rollout/", "wsr_ppo/run/", "wsr_ppo/analysis/"),
    "plant-step": tuple(f"envs/arresting_gear.py::{f}" for f in _STEP),
    "plant-setup": ("envs/braking.py", *(f"envs/arresting_gear.py::{f}" for f in _SETUP)),
    "physics": ("envs/friction.py", "envs/geometry.py", "envs/hydraulics.py", "envs/hydrodynamics.py", "envs/reward.py", "envs/sensors.py"),
}


def _glob(module: str, function: str | None) -> str:
    """mutmut's name glob of a module's mutants (module 'envs/x.py'), or of one function's ('Class.method' or 'func')."""
    dotted = module.removesuffix(".py").replace("/", ".")
    if function is None:
        return dotted + ".*"
    mangled = "xǁ" + function.replace(".", "ǁ") if "." in function else "x_" + function
    return f"{dotted}.{mangled}__mutmut_*"


def _owns(module: str, function: str | None, key: str) -> bool:
    """Whether a listed key ('<module>.<function>: <line>', see _key) is a mutant of the module (or of its function)."""
    dotted, func = module.removesuffix(".py").replace("/", "."), key.split(": ", 1)[0]
    return func.startswith(dotted + ".") if function is None else func == f"{dotted}.{function}"


def _selection(part: str, configured: list[str]) -> dict[str, list[str | None]]:
    """{module path: the part's functions of it, [None] for the whole module} for the modules of only_mutate it covers."""
    out: dict[str, list[str | None]] = {}
    for spec in PARTS[part]:
        path, _, function = spec.partition("::")
        for module in (m for m in configured if (m == path if function else m.startswith(path))):
            out.setdefault(module, []).append(function or None)
    return out


def _listed(path: Path) -> dict[str, str]:
    return (yaml.safe_load(path.read_text()) or {}) if path.is_file() else {}


def _whole(key: str) -> str:
    """'<module>.<function>: *', the slow_only.yaml key that lists every mutant of a function."""
    return key.split(": ", 1)[0] + ": *"


def _diff(name: str) -> str:
    out = subprocess.run([sys.executable, "-m", "mutmut", "show", name], capture_output=True, text=True, cwd=ROOT)
    return out.stdout.strip()


def _key(name: str, diff: str) -> str:
    """'<module>.<function>: <mutated line>' (the first added line of the diff, stripped)."""
    module, mangled = name.rsplit(".", 1)
    func = module + "." + mangled.split("__mutmut_")[0].removeprefix("x_").removeprefix("xǁ").replace("ǁ", ".")
    added = [l[1:].strip() for l in diff.splitlines() if l.startswith("+") and not l.startswith("+++")]
    return f"{func}: {added[0] if added else '(line removed)'}"


def _row(r: dict, *lead: str) -> str:
    """One module's (or the total's) row of a scores table; r as in scores.csv."""
    cells = [*lead, r["module"], *(str(r[k]) for k in ("mutants", "killed", "timeouts", "equivalent", "slow_only", "survived"))]
    return "| " + " | ".join(cells) + f" | {float(r['score']):.1%} | {float(r['accounted']):.1%} |"


def _index() -> None:
    """docs/results/mutation/report.md: every part's scores.csv (and run.json) in one table."""
    lines = ["# Mutation testing: every core module", "",
             "`make mutation` runs five parts (`PART=algos|loop|plant-step|plant-setup|physics`), each its own mutmut run over the fast test tier; "
             "each part's survivors, equivalent and slow-only mutants are in `<part>/report.md`. "
             f"Score: what the fast tier kills, (killed + timeouts) / (mutants - equivalent). Accounted: also counting the mutants "
             f"listed in `slow_only.yaml` (only a slow test reaches them); target {TARGET:.0%} per module.", "",
             "| part | module | mutants | killed | timeouts | equivalent | slow only | survived | score | accounted |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    times = []
    for part in PARTS:
        scores = LISTS / part / "scores.csv"
        if not scores.is_file():
            lines.append(f"| {part} | (not run) | | | | | | | | |")
            continue
        with open(scores, newline="") as f:
            lines += [_row(r, part) for r in csv.DictReader(f)]
        run = LISTS / part / "run.json"
        if run.is_file():
            t = json.loads(run.read_text())
            times.append(f"- {part}: {t['seconds'] / 60:.1f} min on {t['cores']} cores (commit {t['commit']})")
        else:
            times.append(f"- {part}: not timed")
    lines += ["", "Wall-clock of each part's `mutmut run` as make mutation last ran it (make mutation empties `mutants/` "
              "once; the first part of that run also collects mutmut's per-test coverage for all):", ""] + times
    (LISTS / "report.md").write_text("\n".join(lines) + "\n")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", required=True, choices=sorted(PARTS))
    ap.add_argument("--globs", action="store_true", help="print the part's mutant name globs for mutmut run, and stop")
    ap.add_argument("--seconds", type=float, help="the part's mutmut run, wall-clock [s] (make mutation measures it)")
    ap.add_argument("--cores", type=int, help="mutmut run --max-children of that run")
    ap.add_argument("--commit", help="the commit the mutants were copied from (make mutation reads it before the part's run; "
                                     "default: HEAD now, which a commit during a run would mislabel)")
    args = ap.parse_args()
    out = LISTS / args.part
    configured = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["mutmut"]["only_mutate"]
    selection = _selection(args.part, configured)
    if args.globs:
        print(" ".join(_glob(m, f) for m, functions in selection.items() for f in functions))
        return 0
    covered = {p: _selection(p, configured) for p in PARTS}
    orphans = [m for m in configured if not any(m in c for c in covered.values())]
    if orphans:
        print(f"[tool.mutmut] only_mutate: {orphans} belong to no part of experiments/mutation_report.py PARTS", file=sys.stderr)
        return 2
    equivalent, slow_only = (_listed(LISTS / f) for f in ("equivalent.yaml", "slow_only.yaml"))
    if set(equivalent) & set(slow_only):
        print(f"listed both as equivalent and as slow only: {sorted(set(equivalent) & set(slow_only))}", file=sys.stderr)
        return 2
    rows, survivors, used, used_slow = [], [], set(), set()
    for module, functions in selection.items():
        meta = ROOT / "mutants" / f"{module}.meta"
        if not meta.is_file():
            print(f"{meta}: missing; run `make mutation` (mutmut run) first", file=sys.stderr)
            return 2
        every = json.loads(meta.read_text())["exit_code_by_key"]
        split = [_glob(module, f) for c in covered.values() for f in c.get(module, [])]  # every part's share of the module
        mine = [_glob(module, f) for f in functions]
        unowned = sorted({k.split("__mutmut_")[0] for k in every if not any(fnmatch.fnmatch(k, g) for g in split)})
        if unowned:
            print(f"{module}: the mutants of {unowned} belong to no part of experiments/mutation_report.py PARTS", file=sys.stderr)
            return 2
        codes = {k: c for k, c in every.items() if any(fnmatch.fnmatch(k, g) for g in mine)}
        if any(c is None for c in codes.values()):
            print(f"{meta}: {sum(c is None for c in codes.values())} mutants not checked yet; run `mutmut run` to the end", file=sys.stderr)
            return 2
        killed = sum(c in KILLED for c in codes.values())
        timeouts = sum(c in TIMEOUT for c in codes.values())  # an endless loop is caught: counted as killed
        n_eq, n_slow, alive = 0, 0, []
        for name, code in sorted(codes.items()):
            if code in KILLED or code in TIMEOUT:
                continue
            diff = _diff(name)
            key = _key(name, diff)
            if key in equivalent:
                n_eq += 1
                used.add(key)
            elif key in slow_only or _whole(key) in slow_only:
                n_slow += 1
                used_slow.add(key if key in slow_only else _whole(key))
            else:
                alive.append((name, key, code, diff))
        score = (killed + timeouts) / max(1, len(codes) - n_eq)
        accounted = (killed + timeouts + n_slow) / max(1, len(codes) - n_eq)  # killed, or listed as out of the fast tier's reach
        label = module if functions == [None] else f"{module} ({len(functions)} functions)"
        rows.append({"module": label, "mutants": len(codes), "killed": killed, "timeouts": timeouts, "equivalent": n_eq,
                     "slow_only": n_slow, "survived": len(alive), "score": round(score, 4), "accounted": round(accounted, 4)})
        survivors += [(module, *a) for a in alive]
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "scores.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    tot = {k: sum(r[k] for r in rows) for k in ("mutants", "killed", "timeouts", "equivalent", "slow_only", "survived")}
    lines = [f"# Mutation testing, part {args.part}: surviving mutants", "",
             f"`make mutation PART={args.part}` (mutmut over {', '.join(PARTS[args.part])}, the fast test tier `-m \"not slow\"` against each mutant).",
             "Score = (killed + timeouts) / (mutants - equivalent): what the fast tier catches. "
             f"Accounted = (killed + timeouts + slow only) / (mutants - equivalent): target {TARGET:.0%} per module. "
             "Equivalent mutants and why: `../equivalent.yaml`; mutants only a slow test reaches, which one and why: `../slow_only.yaml`.", "",
             "| module | mutants | killed | timeouts | equivalent | slow only | survived | score | accounted |", "|---|---|---|---|---|---|---|---|---|"]
    denom = max(1, tot["mutants"] - tot["equivalent"])
    total = {**tot, "module": "all", "score": (tot["killed"] + tot["timeouts"]) / denom,
             "accounted": (tot["killed"] + tot["timeouts"] + tot["slow_only"]) / denom}
    lines += [_row(r) for r in rows] + [_row(total), ""]
    lines += ["## Survivors not listed", ""] + (["None."] if not survivors else [])
    for module, name, key, code, diff in survivors:
        lines += [f"### {name} (exit code {code})", f"`{key}`", "", "```diff", diff, "```", ""]
    lines += ["## Mutants only the slow tier reaches: the test that kills each, and why the fast tier cannot", ""]
    lines += [f"- `{k}`: {slow_only[k]}" for k in sorted(used_slow)] or ["None."]
    lines += ["", "## Equivalent mutants of this run, and why", ""] + [f"- `{k}`: {equivalent[k]}" for k in sorted(used)] + [""]
    stale = sorted(k for k in (set(equivalent) - used) | (set(slow_only) - used_slow)
                   if any(_owns(m, f, k) for m, functions in selection.items() for f in functions))
    if stale:
        lines += ["## Listed but not found (the code changed: review equivalent.yaml / slow_only.yaml)", ""] + [f"- `{k}`" for k in stale]
    (out / "report.md").write_text("\n".join(lines) + "\n")
    if args.seconds is not None:
        commit = args.commit or subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=ROOT).stdout.strip()
        (out / "run.json").write_text(json.dumps({"seconds": round(args.seconds), "cores": args.cores, "commit": commit or None}) + "\n")
    _index()
    print("\n".join(lines[5 : 7 + len(rows) + 1]))
    print(f"wrote {out / 'scores.csv'} and {out / 'report.md'}; {len(survivors)} unexplained survivors")
    return 0 if all(r["accounted"] >= TARGET for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
