"""A program file in chunks: its lines, read one by one or in order, are split_lines of the whole text."""

from __future__ import annotations

import random

import pytest

from console.gcode import chunks
from console.gcode.chunks import ProgramChunks
from console.gcode.program import as_text, split_lines
from console.gcode.tape import strip_bom
from console.profile import load_profile

PIECES = [b"G1 X1.5", b"\n", b"\r\n", b"(\xc3\xa9t\xc3\xa9)", b"\xe2\x82", b"\xff", b"\xc3", b" ", b"%", b"N10 Y-2",
          b"\n\n", b"\xef\xbb\xbf", b"\xf0\x9f\x94\xa7"]


def _text(seed: int) -> bytes:
    rnd = random.Random(seed)
    body = b"".join(rnd.choice(PIECES) for _ in range(rnd.randint(0, 400)))
    return (b"\xef\xbb\xbf" if seed % 3 == 0 else b"") + body


@pytest.mark.parametrize("split_after", [0, 3, 10**6])
@pytest.mark.parametrize("seed", range(12))
def test_lines_one_by_one_and_in_order_equal_the_whole_split(tmp_path, monkeypatch, seed, split_after):
    data = _text(seed)
    path = tmp_path / "p.ngc"
    path.write_bytes(data)
    monkeypatch.setattr(chunks, "SPLIT_AFTER", split_after)
    monkeypatch.setattr(chunks, "ITER_CHARS", 7)
    want = split_lines(as_text(strip_bom(data)))
    source = ProgramChunks(path, load_profile("lc30a"), chunk_bytes=64)
    lines = source.lines
    assert len(lines) == len(want)
    assert list(lines) == want
    assert [lines[i] for i in range(len(want))] == want
    assert [lines[i] for i in reversed(range(len(want)))] == want[::-1]
