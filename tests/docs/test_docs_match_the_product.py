"""Every command, file path and key the docs name exists and works: checked against the CLI and the bindings."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = [ROOT / "README.md", ROOT / "docs" / "ARCHITECTURE.md", ROOT / "docs" / "operator.md",
        ROOT / "docs" / "opcua.md"]
COMMAND = re.compile(r"mill-console ([a-z][a-z-]*)((?: +[^`\n|]*)?)")
PATH = re.compile(r"`((?:console|docs|tests|machine_profiles|bench|engine|gcode|motion|servo|cards|profile|"
                   r"calibration|ui|commands|shopfloor|offline)/[\w./<>-]*)`")


def _texts():
    return [(p.name, p.read_text(encoding="utf-8")) for p in DOCS]


def _code(text: str) -> str:
    """Fenced blocks and inline code spans only: prose may say "mill-console is ..."."""
    fenced = re.findall(r"```[a-z]*\n(.*?)```", text, re.S)
    inline = re.findall(r"`([^`\n]+)`", re.sub(r"```.*?```", "", text, flags=re.S))
    return "\n".join(fenced + inline)


def _help(sub: str) -> str:
    """The subcommand's --help, with every nested action's help too (opcua serve, calibrate ...)."""
    from console.cli import build_parser
    parser = build_parser(only=sub)
    action = next(a for a in parser._subparsers._group_actions if sub in a.choices)   # noqa: SLF001
    sp = action.choices[sub]
    text = sp.format_help()
    for a in sp._actions:                                                               # noqa: SLF001
        for nested in (getattr(a, "choices", None) or {}).values() if isinstance(getattr(a, "choices", None), dict) else ():
            text += nested.format_help()
    return text


def test_every_documented_command_and_option_exists():
    from console.cli import SUBCOMMANDS
    checked = 0
    for name, text in _texts():
        for sub, rest in COMMAND.findall(_code(text)):
            assert sub in SUBCOMMANDS, f"{name}: `mill-console {sub}` is not a command"
            helptext = _help(sub)
            for flag in re.findall(r"(--[a-z][a-z-]+)", rest):
                assert flag in helptext, f"{name}: `mill-console {sub}` has no option {flag}"
            checked += 1
    assert checked >= 10


def test_every_documented_file_exists():
    checked = 0
    for name, text in _texts():
        for path in PATH.findall(text):
            if "<" in path or "*" in path:
                continue                     # a pattern such as tests/gcode/golden/<case>/
            candidates = [ROOT / path, ROOT / "console" / path]
            assert any(c.exists() for c in candidates), f"{name}: `{path}` does not exist"
            checked += 1
    assert checked >= 10


def test_the_manual_key_table_is_the_consoles_bindings():
    from console.ui.key_table import MANUAL, manual_table, markdown
    assert manual_table(MANUAL.read_text(encoding="utf-8")) == markdown().strip(), \
        "docs/operator.md's key table is stale: python -m console.ui.key_table --write"


def test_every_bold_key_in_the_manual_is_bound():
    from console.ui.key_names import printed_key
    from console.ui.key_table import calibrate_bindings, console_bindings
    bound = {k for b in console_bindings() + calibrate_bindings() for k in printed_key(b.key).split(" or ")}
    text = (ROOT / "docs" / "operator.md").read_text(encoding="utf-8").split("<!-- keys:start -->")[0]
    keyish = re.compile(r"^(F\d+|Ctrl-\w+|Esc|PgUp|PgDn|Home|End|[A-Z]|[=\-\[\]?#@`])$")
    named = [p.strip() for key in re.findall(r"\*\*([^*]+)\*\*", text) for p in key.split("/")]
    keys = [k for k in named if keyish.match(k)]
    assert len(keys) >= 20
    for key in keys:
        assert key in bound, f"operator.md names key {key!r}, which nothing binds"
