"""The layer rules (docs/ARCHITECTURE.md), enforced by reading every module's imports."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2] / "console"
PURE = ("gcode", "motion", "servo")
IMPURE_MODULES = {"time", "threading", "multiprocessing", "socket", "serial", "asyncio", "random"}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return names


def _modules(area: str | None = None):
    base = ROOT / area if area else ROOT
    return sorted(base.rglob("*.py")) if base.exists() else []


def _area(path: Path) -> str:
    rel = path.relative_to(ROOT).parts
    return rel[0] if len(rel) > 1 else ""


def test_scanner_sees_modules():
    assert len(_modules()) > 10


@pytest.mark.parametrize("area", PURE)
def test_pure_layers_import_no_outer_layer_and_no_clock_or_io(area):
    for path in _modules(area):
        for name in _imports(path):
            top = name.split(".")[0]
            assert top not in IMPURE_MODULES, f"{path}: imports {name}"
            if name.startswith("console."):
                layer = name.split(".")[1]
                assert layer in PURE + ("profile",), f"{path}: pure layer imports {name}"


def test_only_ui_imports_textual():
    for path in _modules():
        if _area(path) == "ui":
            continue
        for name in _imports(path):
            assert name.split(".")[0] != "textual", f"{path}: imports {name}"


def test_control_only_in_calibration():
    for path in _modules():
        if _area(path) == "calibration":
            continue
        for name in _imports(path):
            assert name.split(".")[0] != "control", f"{path}: imports {name}"


def test_asyncua_only_in_shopfloor_and_the_engine_never_imports_it():
    for path in _modules():
        if _area(path) == "shopfloor":
            continue
        for name in _imports(path):
            assert name.split(".")[0] != "asyncua", f"{path}: imports {name}"
            if _area(path) in ("engine", "cards", "servo", "motion", "gcode"):
                assert not name.startswith("console.shopfloor"), f"{path}: imports {name}"


def test_only_engine_and_card_tools_touch_cards():
    allowed = {"engine", "cards", "offline", "commands"}
    # offline = the virtual-clock simulator; commands = CLI wiring (card-emulator, ui --card);
    for path in _modules():
        if _area(path) in allowed or _area(path) == "":
            continue
        for name in _imports(path):
            assert not name.startswith("console.cards"), f"{path}: imports {name}"


def test_engine_process_never_loads_control_or_textual():
    import subprocess
    import sys
    code = ("import sys, console.engine; "
            "bad = [m for m in ('control', 'textual', 'scipy', 'matplotlib') if m in sys.modules]; "
            "print(','.join(bad))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == ""
