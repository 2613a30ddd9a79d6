"""make mutation's parts (experiments/mutation_report.py PARTS) cover every mutated function once.

A module split over parts by function (envs/arresting_gear.py: its step path and its set-up) must
name each of its functions in exactly one part; a method added later and named in none would go
unmutated without this test failing.
"""

import ast
import fnmatch
import importlib.util
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("mutation_report", ROOT / "experiments" / "mutation_report.py")
report = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(report)
CONFIGURED = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["mutmut"]["only_mutate"]


def _functions(module: str) -> list[str]:
    """The module's functions and methods, as mutmut names them: 'x_func' or 'xǁClassǁmethod'."""
    tree = ast.parse((ROOT / module).read_text())
    out = [f"x_{n.name}" for n in tree.body if isinstance(n, ast.FunctionDef)]
    for c in (n for n in tree.body if isinstance(n, ast.ClassDef)):
        out += [f"xǁ{c.name}ǁ{m.name}" for m in c.body if isinstance(m, ast.FunctionDef)]
    return out


# under mutmut the tests run in its copy of the tree, mutants/, whose modules it has rewritten
@pytest.mark.skipif(ROOT.name == "mutants", reason="reads the module source, which mutmut rewrites (x_f__mutmut_orig, trampolines)")
@pytest.mark.parametrize("module", CONFIGURED)
def test_every_function_of_every_mutated_module_is_in_exactly_one_part(module):
    dotted = module.removesuffix(".py").replace("/", ".")
    globs = {part: [report._glob(m, f) for m, fs in report._selection(part, CONFIGURED).items() if m == module for f in fs]
             for part in report.PARTS}
    for name in _functions(module):
        mutant = f"{dotted}.{name}__mutmut_1"
        owners = [part for part, gs in globs.items() if any(fnmatch.fnmatch(mutant, g) for g in gs)]
        assert len(owners) == 1, f"{module} {name}: in parts {owners}"


def test_glob_names_one_function_not_its_prefixes():
    g = report._glob("envs/arresting_gear.py", "ArrestingGearVectorEnv.step")
    assert g == "envs.arresting_gear.xǁArrestingGearVectorEnvǁstep__mutmut_*"
    assert fnmatch.fnmatch("envs.arresting_gear.xǁArrestingGearVectorEnvǁstep__mutmut_12", g)
    assert not fnmatch.fnmatch("envs.arresting_gear.xǁArrestingGearEnvǁstep__mutmut_12", g)
    assert report._glob("envs/arresting_gear.py", "_params") == "envs.arresting_gear.x__params__mutmut_*"
    assert report._glob("envs/braking.py", None) == "envs.braking.*"


def test_a_listed_key_belongs_to_its_function_only():
    key = "envs.arresting_gear.ArrestingGearVectorEnv.step: done = None"
    assert report._owns("envs/arresting_gear.py", "ArrestingGearVectorEnv.step", key)
    assert not report._owns("envs/arresting_gear.py", "ArrestingGearEnv.step", key)
    assert report._owns("envs/arresting_gear.py", None, key)
    assert not report._owns("envs/braking.py", None, key)
