"""Shared by the bringup tests: loading a script of the package (a benchmark, the launch file),
which is a file and not an importable module."""
import importlib.util
import os

import pytest

PKG = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.fixture
def load_script():
    """load_script(relative path in parafoil_bringup/) -> the script executed as a module."""
    def load(relpath):
        name = os.path.splitext(os.path.basename(relpath))[0].replace(".", "_")
        spec = importlib.util.spec_from_file_location(name, os.path.join(PKG, relpath))
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        return mod
    return load
