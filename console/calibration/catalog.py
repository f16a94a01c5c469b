"""The wizards by name, with a one-line description each (the CLI and the Calibrate screen list them)."""

from __future__ import annotations

WIZARDS = {
    "backlash": "backlash per axis with the dial gauge or linear encoder (§3.4.3)",
    "tau": "drive time constant and gain from open-loop voltage steps (§2.3.2)",
    "gains": "match the axes' velocity gains within 0.5% (§2.4, §5.2)",
    "pid": "PD gains by pole-zero cancellation, Bode plot, sample rate (§2.3.4, §2.5.2)",
    "pitch": "leadscrew pitch map with the linear encoder (§4.4)",
    "encoder": "encoder direction and counts per unit, open loop, before any loop is trusted",
    "homing": "how far each axis's index pulse is from its home switch release (homing margin)",
    "ballbar": "ISO 230-4 circle test CW then CCW: circularity, backlash, servo mismatch, squareness, scale",
    "commission": "every wizard in order from a profile of guesses, each change saved only on your yes",
}


def make_wizard(name: str, client, profile, *, axis: str | None = None, save: bool = False,
                profile_path=None, auto: bool = True, repeats: int = 5, ff1: bool = False,
                start: float | None = None, end: float | None = None, spacing: float | None = None,
                drive: dict | None = None, ballbar: dict | None = None, commission: dict | None = None,
                max_travel: float | None = None):
    """Build a wizard; `axis` None means every axis where the wizard takes several.

    drive: {axis: (km_rad_per_s_per_v, tau_s)} measured by the tau wizard, for pid to design from.
    """
    axes = ("x", "y", "z") if axis is None else (axis,)
    common = {"save": save, "profile_path": profile_path}
    if name == "backlash":
        from console.calibration.backlash import BacklashWizard
        return BacklashWizard(client, profile, axis or "x", repeats=repeats, auto=auto, max_travel=max_travel,
                              **common)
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
    if name == "encoder":
        from console.calibration.encoder_check import EncoderCheckWizard
        return EncoderCheckWizard(client, profile, axes, **common)
    if name == "homing":
        from console.calibration.homing_margin import HomingMarginWizard
        return HomingMarginWizard(client, profile, None if axis is None else axes, **common)
    if name == "ballbar":
        from console.calibration.ballbar import BallbarWizard
        return BallbarWizard(client, profile, **(ballbar or {}), profile_path=profile_path)
    if name == "commission":
        from console.calibration.commission import CommissionWizard
        return CommissionWizard(client, profile, repeats=min(repeats, 3), **(commission or {}),
                                profile_path=profile_path)
    raise ValueError(f"unknown wizard {name!r} (expected one of {', '.join(WIZARDS)})")
