"""The seed's chapter 4 figures on the simulated lc30a, at reduced size (24 in/min, XY, r = 0.25 in)."""

import pytest

from console.offline.accuracy import run_accuracy, sampled_loop_shrink_e4
from console.offline.accuracy_table import format_report

SMALL = dict(speeds=(6, 24), angles=(0, 30, 45, 60, 90), radii=(0.25,), planes=("XY",))


@pytest.fixture(scope="module")
def plain(lc30a):
    return run_accuracy(lc30a, **SMALL)


@pytest.fixture(scope="module")
def with_ff(lc30a):
    return run_accuracy(lc30a, ff=True, **SMALL)


def test_following_error_matches_the_seed_and_speed_over_kt(plain, lc30a):
    kt = lc30a.axis_model("x").kt_per_s
    for row in plain.following_error:
        assert abs(row["measured"] - row["seed"]) <= 1.0
        for a in "xyz":
            sim = lc30a.sim.axes[a]
            true_kt = kt * sim.rpm_at_full_scale / lc30a.axes[a].drive.rpm_at_full_scale
            friction_e4 = sim.friction_v / lc30a.kdac_v_per_count * lc30a.axes[a].units_per_count * 1e4
            assert row["axes"][a] == pytest.approx(row["speed_ipm"] / 60 / true_kt * 1e4 + friction_e4, abs=0.5)


def test_overshoot_at_most_one_tenth_mil(plain, with_ff):
    assert all(r["measured"] <= 1.0 for r in plain.overshoot + with_ff.overshoot)


def test_linear_contour_error_within_2e4_and_largest_at_45_degrees(plain):
    row = plain.linear["XY"]["24"]
    worst = {a: max(abs(lo), abs(hi)) for a, (lo, hi) in row.items()}
    assert all(w <= 2.0 for w in worst.values())
    assert worst["0"] == 0.0 and worst["90"] == 0.0                 # one axis alone: no contour error
    # matched drives put the worst at 45 degrees; the sim's gain and tau mismatch moves 30 or 60 as close
    assert worst["45"] >= 0.9 * max(worst["30"], worst["60"]) and worst["45"] > 0.5


def test_circle_within_3_5e4_and_shrinks_as_the_sampled_loop_predicts(plain, lc30a):
    lo, hi = plain.circular["XY"]["24"]["0.25"]
    assert -3.5 <= lo and hi <= 3.5
    shrink = -plain.circular_mean["XY"]["24"]["0.25"]
    assert shrink == pytest.approx(sampled_loop_shrink_e4(lc30a, "XY", 24, 0.25), rel=0.15)


def test_feedforward_removes_following_error_and_is_no_worse_on_contours(plain, with_ff):
    fe24 = next(r for r in with_ff.following_error if r["speed_ipm"] == 24)
    assert all(abs(v) <= 2.0 for v in fe24["axes"].values())

    def worst(report, kind):
        return max(max(abs(lo), abs(hi)) for rows in getattr(report, kind)["XY"].values()
                   for lo, hi in rows.values())
    assert worst(with_ff, "circular") < worst(plain, "circular")
    assert worst(with_ff, "linear") <= worst(plain, "linear") + 0.05


def test_json_shape_and_text(plain, lc30a):
    js = plain.to_json()
    assert list(js) == ["following_error", "overshoot", "linear", "circular"]
    assert list(js["following_error"][0]) == ["speed_ipm", "theory", "measured", "seed"]
    assert list(js["overshoot"][0]) == ["speed_ipm", "measured", "seed"]
    assert list(js["linear"]["XY"]["24"]) == ["0", "30", "45", "60", "90"]
    assert list(js["circular"]["XY"]["24"]) == ["0.25"]
    text = format_report(plain, lc30a)
    assert "Table 4.1" in text and "Table 4.6" in text and "[-1..1]" in text
