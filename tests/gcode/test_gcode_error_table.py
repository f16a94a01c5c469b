"""Every stable code is documented, and every code the decoder can emit is in the table."""

import re
from pathlib import Path

from console.gcode import CODES

ROOT = Path(__file__).resolve().parents[2]


def test_every_code_is_documented():
    doc = (ROOT / "docs" / "gcode-errors.md").read_text()
    documented = set(re.findall(r"^\| ([EW]\d{3}) \|", doc, re.M))
    assert documented == set(CODES)


def test_every_emitted_code_is_in_the_table():
    used = set()
    for path in (ROOT / "console" / "gcode").glob("*.py"):
        used |= set(re.findall(r'"([EW]\d{3})"', path.read_text()))
    assert used == set(CODES)
