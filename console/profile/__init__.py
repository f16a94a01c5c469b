"""Machine profiles: strict TOML loading into frozen dataclasses, derived loop figures, atomic save."""

from console.profile.errors import ProfileError
from console.profile.loader import DEFAULT_PROFILE, PROFILE_DIR, load_profile, parse_profile, resolve_profile_path
from console.profile.schema import AXES, Axis, AxisModel, Profile

__all__ = ["AXES", "Axis", "AxisModel", "DEFAULT_PROFILE", "PROFILE_DIR", "Profile", "ProfileError",
           "load_profile", "parse_profile", "resolve_profile_path", "save_profile_values"]


def __getattr__(name: str):
    # saving imports hashing, tempfile and random: a verify, which only loads, starts without them
    if name == "save_profile_values":
        from console.profile.save import save_profile_values
        return save_profile_values
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
