"""[motion] contour_tolerance: the machining tolerance the console's prediction compares contour errors with."""

import dataclasses

import pytest

from console.profile import PROFILE_DIR, ProfileError, load_profile, parse_profile

GOOD = (PROFILE_DIR / "lc30a.toml").read_text()


@pytest.mark.parametrize("name,expected", [("lc30a", 0.001), ("bench-mill-mm", 0.025), ("unknown-mill", 0.001)])
def test_every_shipped_profile_sets_it(name, expected):
    assert "\ncontour_tolerance = " in (PROFILE_DIR / f"{name}.toml").read_text()
    assert load_profile(name).contour_tolerance == expected


@pytest.mark.parametrize("value", ["0", "-0.001", "0.5", '"fine"'])
def test_a_bad_value_is_an_error_naming_the_key(value):
    line = next(l for l in GOOD.splitlines() if l.startswith("contour_tolerance = "))
    with pytest.raises(ProfileError) as info:
        parse_profile(GOOD.replace(line, f"contour_tolerance = {value}"), "bad.toml")
    assert "motion.contour_tolerance" in str(info.value)


def test_absent_it_is_a_thousandth_of_an_inch_in_the_profile_units():
    line = next(l for l in GOOD.splitlines() if l.startswith("contour_tolerance = "))
    inch = parse_profile(GOOD.replace(line + "\n", ""), "old.toml")
    assert inch.contour_tolerance == pytest.approx(0.001)
    mm_text = (PROFILE_DIR / "bench-mill-mm.toml").read_text()
    mm_line = next(l for l in mm_text.splitlines() if l.startswith("contour_tolerance = "))
    assert parse_profile(mm_text.replace(mm_line + "\n", ""), "old.toml").contour_tolerance == pytest.approx(0.0254)


def test_the_prediction_compares_with_the_profile_value():
    from console.ui.prediction import Prediction, tolerance_for
    tight = dataclasses.replace(load_profile("lc30a"), contour_tolerance=0.0002)
    assert tolerance_for(tight) == 0.0002
    pred = Prediction(tolerance_for(tight), line_errors={2: 0.0001, 3: 0.0003, 4: 0.0008})
    assert pred.lines_over == [3, 4]
