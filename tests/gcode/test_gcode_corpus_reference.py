"""Every corpus program LinuxCNC's rs274 accepts standalone: how many we verify, with its path lengths.

The reference (which files rs274 accepts, their feed and rapid lengths in mm) is committed in
corpus_reference/reference.json, made by corpus_reference/make_reference.py; the suite never runs rs274.
The profile is bench-mill-mm: a program without G20/G21 is in the machine's units, and rs274's are mm.
"""

import json
from pathlib import Path

import pytest

from console.gcode.verify import verify_program
from console.profile import load_profile

CORPUS = Path(__file__).resolve().parents[3] / "shared" / "corpus" / "linuxcnc"
REFERENCE = Path(__file__).parent / "corpus_reference" / "reference.json"
REL_TOL = 5e-4
ABS_TOL_MM = 1e-6
# Floors: the figures of 2026-12-16 as features landed (18:00 UTC: 237 and 234 of 289); target 90%.
MIN_VERIFIED = 272
MIN_SAME_LENGTHS = 263

pytestmark = pytest.mark.skipif(not CORPUS.is_dir(), reason="LinuxCNC corpus not present")


def _close(ours_mm: float, ref_mm: float) -> bool:
    return abs(ours_mm - ref_mm) <= max(REL_TOL * abs(ref_mm), ABS_TOL_MM)


def compare(profile, reference: dict) -> dict:
    """Counts, and the files in each class, for the accepted programs of the reference."""
    to_mm = 25.4 if profile.units == "inch" else 1.0
    result = {"accepted": [], "verified": [], "same_lengths": [], "internal_errors": []}
    for name, ref in sorted(reference["files"].items()):
        if not ref["accepted"]:
            continue
        result["accepted"].append(name)
        report = verify_program(CORPUS / name, profile, estimate=False)
        if any(e.code == "E098" for e in report.program.errors):
            result["internal_errors"].append(f"{name}: {report.program.errors}")
        if not report.ok:
            continue
        result["verified"].append(name)
        if _close(report.feed_length * to_mm, ref["feed_mm"]) and _close(report.rapid_length * to_mm, ref["rapid_mm"]):
            result["same_lengths"].append(name)
    return result


def test_corpus_programs_linuxcnc_accepts_verify_with_its_path_lengths():
    reference = json.loads(REFERENCE.read_text())
    got = compare(load_profile("bench-mill-mm"), reference)
    n = len(got["accepted"])
    print(f"\ncorpus: {len(reference['files'])} files, {n} accepted by rs274 standalone, "
          f"{len(got['verified'])} verified by us ({len(got['verified']) / n:.0%}), "
          f"{len(got['same_lengths'])} with feed and rapid lengths within {REL_TOL:g} relative "
          f"({len(got['same_lengths']) / n:.0%})")
    assert n == 289                                  # the reference is LinuxCNC 2.9's verdict on the corpus
    assert got["internal_errors"] == []              # zero tracebacks, whatever the file
    assert len(got["verified"]) >= MIN_VERIFIED
    assert len(got["same_lengths"]) >= MIN_SAME_LENGTHS
