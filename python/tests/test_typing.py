"""The package's types: the stubs (rtlplan/_rtlplan.pyi, installed with py.typed next to
the module) name what the module has, with its parameters, and the keys of the dicts it
returns; Debian's mypy passes the README's Python session against them."""
import ast
import os
import pathlib
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest

import rtlplan
import rtlplan._rtlplan as ext

ROOT = pathlib.Path(os.environ.get("RTLPLAN_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
PACKAGE = pathlib.Path(rtlplan.__file__).parent
STUB = ast.parse((PACKAGE / "_rtlplan.pyi").read_text())


def readme_block():
    """The README's Python session, as test_readme.py runs it."""
    text = (ROOT / "README.md").read_text()
    section = text[text.index("\n## Python\n"):]
    section = section[:section.index("\n## ", 1)]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_the_stubs_sit_next_to_the_module():
    assert (PACKAGE / "py.typed").is_file()
    assert (PACKAGE / "_rtlplan.pyi").is_file()
    assert pathlib.Path(ext.__file__).parent == PACKAGE


def test_mypy_passes_the_readme_session_against_the_stubs(tmp_path):
    mypy = shutil.which("mypy")
    if mypy is None:
        pytest.skip("mypy is not installed (Debian's mypy)")
    script = tmp_path / "readme_session.py"
    script.write_text(readme_block())
    # matplotlib is optional in the session and ships no stubs in Debian.
    config = tmp_path / "mypy.ini"
    config.write_text("[mypy-matplotlib.*]\nignore_missing_imports = True\n")
    env = dict(os.environ, MYPYPATH=str(PACKAGE.parent))
    env.pop("PYTHONPATH", None)  # mypy finds the package through MYPYPATH alone
    # The session strictly, with the package's types (its own code is checked below).
    done = subprocess.run([mypy, "--config-file", str(config), "--strict",
                           "--follow-imports=silent", "--cache-dir", str(tmp_path / "cache"),
                           str(script)],
                          capture_output=True, text=True, env=env, timeout=600, check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    # The package itself, stubs and Python, with mypy's defaults.
    done = subprocess.run([mypy, "--config-file", str(config), "--cache-dir",
                           str(tmp_path / "cache"), "-p", "rtlplan"],
                          capture_output=True, text=True, env=env, timeout=600, check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    # And a mistake the stubs know of is one mypy reports.
    script.write_text("import rtlplan\nrtlplan.Spec.load('x.yaml').planner().tick({'hot': 1.5})\n"
                      "n: str = rtlplan.translate('G a').num_states\n")
    done = subprocess.run([mypy, "--config-file", str(config), "--follow-imports=silent",
                           "--cache-dir", str(tmp_path / "cache"), str(script)],
                          capture_output=True, text=True, env=env, timeout=600, check=False)
    assert done.returncode == 1
    assert 'Dict entry 0 has incompatible type "str": "float"' in done.stdout, done.stdout
    assert 'expression has type "int", variable has type "str"' in done.stdout, done.stdout


# --- The stubs against the module ------------------------------------------------------

def stub_members(body):
    """{name: node} for the public names a stub's module or class body declares."""
    out = {}
    for node in body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            out[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out[node.target.id] = node
    return {k: v for k, v in out.items() if not k.startswith("_") or k == "__version__"}


def runtime_members(obj):
    if isinstance(obj, type):
        names = [n for n in vars(obj) if not n.startswith("_")]
    else:
        names = [n for n in dir(obj) if not n.startswith("_")] + ["__version__"]
    return set(names)


STUBBED = stub_members(STUB.body)


def test_the_stubs_name_every_public_name_of_the_module_and_no_other():
    assert set(STUBBED) == runtime_members(ext)


CLASSES = [n for n, node in STUBBED.items() if isinstance(node, ast.ClassDef)]


@pytest.mark.parametrize("name", CLASSES)
def test_the_stubs_name_every_member_of_a_class(name):
    cls = getattr(ext, name)
    declared = set(stub_members(STUBBED[name].body))
    if issubclass(cls, Exception):  # attributes set on each instance
        assert declared == {"source", "line", "column", "diagnostics"}
        try:
            rtlplan.Formula("G (")
        except rtlplan.Error as e:
            assert all(hasattr(e, a) for a in declared)
        return
    assert declared == runtime_members(cls)


def pybind_parameters(f):
    """[(name, has a default)] from pybind11's signature line."""
    line = f.__doc__.split("\n", 1)[0]
    inside = line[line.index("(") + 1:line.rindex(") ->")]
    params, depth, start = [], 0, 0
    for i, c in enumerate(inside + ","):
        depth += c in "[(" and 1 or c in "])" and -1 or 0
        if c == "," and depth == 0:
            params.append(inside[start:i].strip())
            start = i + 1
    out = [(p.split(":", 1)[0], " = " in p) for p in params if p]
    return [(n, d) for n, d in out if n != "self"]


def functions():
    for name, node in STUBBED.items():
        if isinstance(node, ast.FunctionDef):
            yield name, node, getattr(ext, name)
        elif isinstance(node, ast.ClassDef):
            for member, m in stub_members(node.body).items():
                if isinstance(m, ast.FunctionDef) and not any(
                        isinstance(d, ast.Name) and d.id == "property" for d in m.decorator_list):
                    yield f"{name}.{member}", m, getattr(getattr(ext, name), member)


FUNCTIONS = list(functions())


@pytest.mark.parametrize("name,node,f", FUNCTIONS, ids=[n for n, _, _ in FUNCTIONS])
def test_the_stubs_give_the_parameters_the_module_takes(name, node, f):
    if name == "RunResult.to_pandas":  # written in Python
        return
    args = node.args.args[1:] if node.args.args and node.args.args[0].arg == "self" else \
        node.args.args
    first_default = len(args) - len(node.args.defaults)
    stubbed = [(a.arg, i >= first_default) for i, a in enumerate(args)]
    # The same names, in the same order, a default where the module has one.
    assert stubbed == pybind_parameters(f)


@pytest.mark.parametrize("name,node", [(n, v) for n, v in STUBBED.items()
                                       if isinstance(v, ast.ClassDef)])
def test_properties_in_the_stubs_are_properties(name, node):
    cls = getattr(ext, name)
    for member, m in stub_members(node.body).items():
        if isinstance(m, ast.FunctionDef) and any(
                isinstance(d, ast.Name) and d.id == "property" for d in m.decorator_list):
            assert isinstance(vars(cls)[member], property), f"{name}.{member}"


def typed_dict(name):
    """{key: annotation text} of a TypedDict in the stubs (class or call syntax)."""
    for node in STUB.body:
        if isinstance(node, ast.ClassDef) and node.name == name:
            return {s.target.id: ast.unparse(s.annotation) for s in node.body
                    if isinstance(s, ast.AnnAssign)}
        if isinstance(node, ast.Assign) and node.targets[0].id == name:
            d = node.value.args[1]
            return {k.value: ast.unparse(v) for k, v in zip(d.keys, d.values)}
    raise KeyError(name)


SIMPLE = {"bool": bool, "int": int, "float": (int, float), "str": str}


def conforms(value, annotation):
    """A loose check of a value against a stub's annotation."""
    options = [a.strip() for a in annotation.split("|")]
    if value is None:
        return "None" in options
    for a in options:
        if a in SIMPLE and isinstance(value, SIMPLE[a]) and not (
                a != "bool" and isinstance(value, bool)):
            return True
        if a.startswith(("list", "dict", "tuple")) and isinstance(value, eval(a.split("[")[0])):
            return True
        if a.startswith("numpy") and isinstance(value, np.ndarray):
            return True
        if a.startswith("_") and isinstance(value, dict):
            return True
    return False


def check_dict(value, name):
    keys = typed_dict(name)
    assert set(value) == set(keys), f"{name}: {sorted(set(value) ^ set(keys))}"
    for k, annotation in keys.items():
        assert conforms(value[k], annotation), f"{name}[{k!r}] = {value[k]!r}: not {annotation}"


def test_the_dicts_the_module_returns_have_the_stubs_keys():
    spec = rtlplan.Spec.load(ROOT / "examples/hot_pan/hot_pan.yaml")
    planner = spec.planner()
    planner.tick({"hot": True})
    check_dict(planner.explain(), "_Explanation")
    check_dict(spec.check().grammar[0], "_Conjunct")
    session = rtlplan.Scenario.load(ROOT / "examples/kitchen.yaml").session(duration=20.0)
    session.tick(500)
    state = session.state()
    check_dict(state, "_State")
    check_dict(state["so_far"], "_SoFar")
    while not session.finished:
        session.tick(1000)
    run = session.finish()
    for v in run.verdicts.values():
        check_dict(v, "_Verdict")
    check_dict(run.switching, "_Switching")
    check_dict(run.figures, "_Figures")
    check_dict(run.timing, "_Timing")
    assert run.reaches, "the kitchen reaches for the spill"
    for r in run.reaches:
        check_dict(r, "_Reach")
    t = np.linspace(0.0, 4.0, 400)
    demo = np.column_stack([t, 0.45 + 0.08 * np.cos(np.pi * t / 2),
                            0.08 * np.sin(np.pi * t / 2), 0.02 + 0 * t])
    model = rtlplan.learn(demo, harmonics=4)
    check_dict(model.evaluate(demo), "_ModelReport")
