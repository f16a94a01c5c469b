"""lc30a with its simulated mill starting just off the home switches: homing takes a second, not a minute."""

import re

from console.profile import resolve_profile_path

NEAR_HOME = {"x": -0.15, "y": -0.15, "z": 0.15}      # just off each home switch


def write_near_home_profile(tmp_path) -> str:
    """The profile's path (the emulator's and the run's --profile)."""
    text = resolve_profile_path("lc30a").read_text()
    for axis, start in NEAR_HOME.items():
        text = re.sub(rf"(\[sim\.axes\.{axis}\][^\[]*?)^start = [^\n]*", rf"\g<1>start = {start}", text,
                      flags=re.S | re.M)
    path = tmp_path / "lc30a-near-home.toml"
    path.write_text(text)
    return str(path)
