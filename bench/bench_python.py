"""The interpreters on this PC side by side: the engine-like probe's CPU per sample, and which one .venv runs."""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

PICKER = Path(__file__).resolve().parents[1] / "tools" / "pick_python.py"


def _picker():
    spec = importlib.util.spec_from_file_location("pick_python", PICKER)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run(quick: bool = False) -> None:
    pick = _picker()
    rows = pick.table()
    print("\n".join(pick.describe(rows, pick.fastest(rows))))
    here = os.path.realpath(sys.executable)
    mine = next((row for row in rows if row.real == here), None)
    print(f".venv runs {sys.executable} -> {here} (CPython {sys.version.split()[0]})"
          + ("" if mine is not None else ": not among the candidates above (made with PYTHON=...)"))
    print("make builds .venv with the chosen one (tools/pick_python.py); `make clean` and the next make re-pick")


if __name__ == "__main__":
    run()
