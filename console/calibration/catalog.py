"""The wizards by name, with a one-line description each (the CLI and the Calibrate screen list them)."""

from __future__ import annotations

WIZARDS = {
    "backlash": "backlash per axis with the dial gauge or linear encoder (§3.4.3)",
    "tau": "drive time constant and gain from open-loop voltage steps (§2.3.2)",
    "gains": "match the axes' velocity gains within 0.5% (§2.4, §5.2)",
    "pid": "PD gains by pole-zero cancellation, Bode plot, sample rate (§2.3.4, §2.5.2)",
    "pitch": "leadscrew pitch map with the linear encoder (§4.4)",
}


def make_wizard(name: str, client, profile, *, axis: str | None = None, save: bool = False,
                profile_path=None, auto: bool = True, repeats: int = 5, ff1: bool = False,
                start: float | None = None, end: float | None = None, spacing: float | None = None,
                drive: dict | None = None):
    """Build a wizard; `axis` None means every axis where the wizard takes several.

    drive: {axis: (km_rad_per_s_per_v, tau_s)} measured by the tau wizard, for pid to design from.
    """
    axes = ("x", "y", "z") if axis is None else (axis,)
    common = {"save": save, "profile_path": profile_path}
    if name == "backlash":
        from console.calibration.backlash import BacklashWizard
        return BacklashWizard(client, profile, axis or "x", repeats=repeats, auto=auto, **common)
    if name == "tau":
        from console.calibration.tau import TauWizard
        return TauWizard(client, profile, axes, **common)
    if name == "gains":
        from console.calibration.gains import GainsWizard
        return GainsWizard(client, profile, axes, **common)
    if name == "pid":
        from console.calibration.pid import PidWizard
        return PidWizard(client, profile, axes, ff1=ff1, drive=drive, **common)
    if name == "pitch":
        from console.calibration.pitch import PitchWizard
        return PitchWizard(client, profile, axis or "x", start=start, end=end, spacing=spacing, **common)
    raise ValueError(f"unknown wizard {name!r} (expected one of {', '.join(WIZARDS)})")
