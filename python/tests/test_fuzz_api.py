"""The Python API's fuzz target (fuzz/python_api_fuzz.py), a bounded run: RTLPLAN_PROPERTY_N
inputs (default 300) from seed RTLPLAN_SEED (default 32); a failure names the seed."""
import importlib.util
import os
import pathlib

ROOT = pathlib.Path(os.environ.get("RTLPLAN_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


def test_the_entry_points_take_mutated_inputs():
    spec = importlib.util.spec_from_file_location("python_api_fuzz", ROOT / "fuzz/python_api_fuzz.py")
    fuzz = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fuzz)
    n = int(os.environ.get("RTLPLAN_PROPERTY_N", "300"))
    seed = int(os.environ.get("RTLPLAN_SEED", "32"))
    assert fuzz.run(runs=n, seed=seed, quiet=True) == n
