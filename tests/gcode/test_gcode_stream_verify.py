"""verify in bounded memory: the streamed decode and report equal the whole-file ones, chunk size whatever."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from console.gcode import decode_file, verify_program
from console.gcode.stream_decode import decode_stream
from console.gcode.stream_verify import verify_streamed
from console.profile import load_profile
from gcode_programs import random_program

HERE = Path(__file__).resolve().parent
GOLDEN = sorted(p for p in (HERE / "golden").iterdir() if (p / "program.nc").exists())
DATA = HERE.parent / "data"
SIZE_MB = 12
BOUND_MB = 150             # the interpreter with numpy starts at about 40 MB
# mill-console in this process, then its peak RSS from /proc (wait4's includes the forking parent's pages)
PEAK_WRAPPER = ("import runpy, sys\nsys.argv = ['mill-console'] + sys.argv[1:]\ntry:\n"
                "    runpy.run_module('console', run_name='__main__')\nfinally:\n"
                "    sys.stderr.write([l for l in open('/proc/self/status') if l.startswith('VmHWM')][0])\n")


@pytest.fixture(scope="module")
def lc30a():
    return load_profile("lc30a")


def _streamed_blocks(path, profile, chunk_bytes, dialect=None):
    got = []
    program = decode_stream(path, profile, dialect, consumer_for=lambda d: got.append, chunk_bytes=chunk_bytes,
                            max_errors=10**6)
    return program, (np.concatenate(got) if got else np.zeros(0, dtype=np.uint8))


@pytest.mark.parametrize("chunk_bytes", [64])          # a chunk of a line or two: every boundary
@pytest.mark.parametrize("case", GOLDEN + [DATA / "fig3_10_logo.nc", DATA / "fig3_8.nc"], ids=lambda p: p.stem
                         if p.suffix else p.name)
def test_streamed_decode_equals_the_whole_file(case, chunk_bytes, lc30a):
    path = case / "program.nc" if case.is_dir() else case
    program, blocks = _streamed_blocks(path, lc30a, chunk_bytes)
    if program is None:                  # O-words or M98/M99: read whole, by the caller
        return
    whole = decode_file(path, lc30a, max_errors=10**6)
    assert blocks.tobytes() == whole.blocks.tobytes()
    assert program.errors == whole.errors and program.warnings == whole.warnings
    assert (program.lines, program.dialect, program.dialect_reason) == (whole.lines, whole.dialect,
                                                                        whole.dialect_reason)


@pytest.mark.parametrize("messy", [False, True])
def test_generated_programs_stream_as_they_read_whole(tmp_path, lc30a, messy):
    path = tmp_path / "gen.ngc"
    path.write_text(random_program(3000, 5, messy=messy))
    program, blocks = _streamed_blocks(path, lc30a, 1000)
    whole = decode_file(path, lc30a, max_errors=10**6)
    assert len(blocks) > 1000
    assert blocks.tobytes() == whole.blocks.tobytes()
    assert program.errors == whole.errors and program.warnings == whole.warnings


def test_a_program_with_o_words_is_left_to_the_whole_file_path(tmp_path, lc30a):
    path = tmp_path / "sub.ngc"
    path.write_text("G20 G90\n" + "G1 X0.1 F10\n" * 300 + "o100 sub\nG1 X0.2\no100 endsub\no100 call\nM2\n")
    assert _streamed_blocks(path, lc30a, 256)[0] is None


@pytest.mark.parametrize("mode", ["takeup", "offset", "none"])
def test_streamed_report_equals_verify_program(tmp_path, lc30a, mode):
    prof = replace(lc30a, backlash_mode=mode)
    path = tmp_path / "gen.ngc"
    path.write_text(random_program(2500, 9))
    whole = verify_program(path, prof).to_json()
    streamed = verify_streamed(path, prof, chunk_bytes=3000).to_json()
    assert streamed["blocks"] == whole["blocks"] > 2000
    assert streamed["estimated_time_s"] == whole["estimated_time_s"] is not None
    for key in ("feed_length", "rapid_length"):
        assert streamed[key] == pytest.approx(whole[key], rel=1e-12)    # summed per chunk
        del streamed[key], whole[key]
    assert streamed == whole


def test_a_refused_program_has_no_estimate_and_its_errors(tmp_path, lc30a):
    path = tmp_path / "bad.ngc"
    path.write_text(random_program(800, 3, messy=True))
    whole = verify_program(path, lc30a).to_json()
    streamed = verify_streamed(path, lc30a, chunk_bytes=500).to_json()
    assert not streamed["ok"] and streamed["estimated_time_s"] is None
    assert streamed["errors"] == whole["errors"] and streamed["warnings"] == whole["warnings"]


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs /proc (Linux)")
def test_cli_verify_streams_a_big_file_in_bounded_memory(tmp_path):
    """A 12 MB program: the child's own peak RSS stays bounded (read whole, it took about 20x the file)."""
    path = tmp_path / "big.ngc"
    body = random_program(20000, 2).rsplit("\n", 2)[0] + "\nG0 X0 Y0\n"
    head, rest = body.split("\n", 3)[:3], body.split("\n", 3)[3]
    with open(path, "w") as f:
        f.write("\n".join(head) + "\n")
        while f.tell() < SIZE_MB << 20:
            f.write(rest)
        f.write("M2\n")
    out = subprocess.run([sys.executable, "-c", PEAK_WRAPPER, "verify", str(path), "--json", "--no-estimate"],
                         capture_output=True, text=True, timeout=600)
    peak_mb = int(out.stderr.rsplit("VmHWM:", 1)[1].split()[0]) / 1024     # this process's own, since its exec
    report = json.loads(out.stdout)
    assert out.returncode == 0 and report["ok"], out.stderr[-500:]
    assert report["blocks"] > 300_000
    assert peak_mb < BOUND_MB, f"peak RSS {peak_mb:.0f} MB for a {SIZE_MB} MB program"


def test_a_line_longer_than_a_megabyte_is_refused_naming_it(tmp_path):
    path = tmp_path / "zeros.ngc"
    with open(path, "wb") as f:
        f.write(b"G0 X1\n")
        f.truncate(3 << 20)                          # then 3 MB of NUL bytes, no newline: a sparse file
    out = subprocess.run([sys.executable, "-m", "console", "verify", str(path), "--json"], capture_output=True,
                         text=True, timeout=120)
    report = json.loads(out.stdout)
    assert out.returncode == 2 and not report["ok"]
    assert "line 2 is longer than 1 MB" in report["error"]


CORPUS = HERE.parents[2] / "shared" / "corpus" / "linuxcnc"


@pytest.mark.skipif(not CORPUS.is_dir(), reason="LinuxCNC corpus not present")
def test_corpus_programs_stream_as_they_read_whole(lc30a):
    """Every 16th corpus program (all 287 that stream agreed when this was written) at 4 kB chunks."""
    files = sorted(p for p in CORPUS.rglob("*") if p.is_file() and p.suffix.lower() in (".ngc", ".nc", ".gcode")
                   and p.stat().st_size < 1_500_000)[::16]
    streamed = 0
    for path in files:
        program, blocks = _streamed_blocks(path, lc30a, 4096)
        if program is None:
            continue
        whole = decode_file(path, lc30a, max_errors=10**6)
        assert blocks.tobytes() == whole.blocks.tobytes(), path
        assert program.errors == whole.errors and program.warnings == whole.warnings, path
        streamed += 1
    print(f"{streamed} of {len(files)} corpus programs streamed, equal to the whole-file decode")
    assert streamed > 5
