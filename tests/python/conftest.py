"""Shared fixtures of the pytest suite of the Python module `totalsim` (python/).

ctest (tests/python/CMakeLists.txt) sets PYTHONPATH to the built module, TOTALSIM_CLI to the
`totalsim` binary of the same tree and TOTALSIM_SOURCE_DIR to the checkout; run by hand:

    PYTHONPATH=build/release/python TOTALSIM_CLI=build/release/apps/totalsim/totalsim \
        /usr/bin/python3 -m pytest -q tests/python
"""
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("TOTALSIM_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
CLI = pathlib.Path(os.environ.get("TOTALSIM_CLI",
                                  SOURCE_DIR / "build/release/apps/totalsim/totalsim"))


@pytest.fixture
def source_dir():
    return SOURCE_DIR


@pytest.fixture
def cli():
    """Runs `totalsim ARGS...`; returns the CompletedProcess (text mode)."""
    assert CLI.is_file(), f"{CLI}: the totalsim binary is not built"

    def run(*args, stdin=None):
        return subprocess.run([str(CLI), *map(str, args)], input=stdin, capture_output=True,
                              text=True, timeout=60)
    return run
