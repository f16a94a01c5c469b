"""The operator manual's key table, generated from the console's own bindings (`python -m console.ui.key_table`)."""

from __future__ import annotations

import re
import sys
from pathlib import Path

START, END = "<!-- keys:start -->", "<!-- keys:end -->"
MANUAL = Path(__file__).resolve().parents[2] / "docs" / "operator.md"


def console_bindings() -> list:
    from console.ui.app import MillApp
    from console.ui.screens.main import MainScreen
    return list(MillApp.BINDINGS) + list(MainScreen.BINDINGS)


def calibrate_bindings() -> list:
    from console.ui.calibrate.screen import CalibrateScreen
    return list(CalibrateScreen.BINDINGS)


def markdown() -> str:
    from console.ui.key_names import help_rows, printed_key
    lines = ["| what it does | keys |", "|---|---|"]
    for group, rows in help_rows(console_bindings()):
        lines.append(f"| **{group}** | |")
        lines += [f"| {description} | {_cell(keys)} |" for keys, description in rows]
    lines += ["", "In the Calibrate screen (F9):", "", "| what it does | keys |", "|---|---|"]
    lines += [f"| {b.description} | {_cell(printed_key(b.key))} |" for b in calibrate_bindings()]
    return "\n".join(lines)


def _cell(keys: str) -> str:
    return keys.replace("|", "\\|")


def manual_table(text: str) -> str:
    match = re.search(re.escape(START) + r"\n(.*?)\n?" + re.escape(END), text, re.S)
    return match.group(1).strip() if match else ""


def write_manual(path: Path = MANUAL) -> None:
    text = path.read_text(encoding="utf-8")
    if START not in text or END not in text:
        raise SystemExit(f"{path}: the markers {START} / {END} are missing")
    head, rest = text.split(START, 1)
    _, tail = rest.split(END, 1)
    path.write_text(f"{head}{START}\n{markdown()}\n{END}{tail}", encoding="utf-8")


if __name__ == "__main__":
    if "--write" in sys.argv:
        write_manual()
        print(f"wrote the key table into {MANUAL}")
    else:
        print(markdown())
