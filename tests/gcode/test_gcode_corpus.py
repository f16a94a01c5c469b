"""LinuxCNC's own programs: good ones verify, bad arcs and missing words are refused, nothing raises."""

import collections
import json
from pathlib import Path

import pytest

from console.gcode.verify import verify_program
from console.profile import load_profile

CORPUS = Path(__file__).resolve().parents[3] / "shared" / "corpus" / "linuxcnc"
REFERENCE = Path(__file__).parent / "corpus_reference" / "reference.json"
pytestmark = pytest.mark.skipif(not CORPUS.is_dir(), reason="LinuxCNC corpus not present")


@pytest.fixture(scope="module")
def profile():
    return load_profile("lc30a")


def test_interp_good_programs_verify(profile):
    files = sorted((CORPUS / "tests" / "interp" / "good").glob("*.ngc"))
    assert files
    refused = {f.name: verify_program(f, profile, "ngc").program.errors for f in files}
    assert {k: v for k, v in refused.items() if v} == {}
    print(f"\ninterp/good: {len(files)} verified")


@pytest.mark.parametrize("pattern, code", [("bad-arc.*", "E018"), ("no-ijr.ngc", "E017"),
                                           ("no-feed-rate.ngc", "E016")])
def test_interp_bad_programs_refused(profile, pattern, code):
    files = sorted((CORPUS / "tests" / "interp" / "bad").glob(pattern))
    assert files
    for f in files:
        errors = verify_program(f, profile, "ngc").program.errors
        assert [e.code for e in errors] == [code], f.name
    print(f"\ninterp/bad {pattern}: {len(files)} refused")


def _all_files() -> list[Path]:
    """Files rs274 refuses standalone: the accepted ones are test_gcode_corpus_reference's (verified once)."""
    if not CORPUS.is_dir():
        return []
    accepted = {name for name, ref in json.loads(REFERENCE.read_text())["files"].items() if ref["accepted"]}
    return [f for base in (CORPUS / "nc_files", CORPUS / "tests" / "trajectory-planner")
            for f in sorted(base.rglob("*")) if f.is_file() and str(f.relative_to(CORPUS)) not in accepted]


SHARDS = 4


@pytest.mark.parametrize("shard", range(SHARDS))
def test_programs_rs274_refuses_are_refused_cleanly(profile, shard):
    every = _all_files()
    assert len(every) > 50
    files = every[shard::SHARDS]
    counts = collections.Counter()
    for f in files:
        report = verify_program(f, profile, "ngc", estimate=False)    # a traceback here fails the test
        counts["verified" if report.ok else "refused"] += 1
        for e in report.program.errors:
            assert e.code != "E098", f"{f}: {e}"        # internal decoder error
            assert e.line >= 1 and e.col >= 1 and e.message, f"{f}: {e}"
        report.to_json()
    print(f"\nnc_files + trajectory-planner, refused by rs274, shard {shard}: {len(files)} files, "
          f"{counts['verified']} verified, {counts['refused']} refused with an error")
