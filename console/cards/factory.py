"""Open a card from its command-line spec: `sim` or `serial:PATH|URL` (imports lazily)."""

from __future__ import annotations

from console.profile import Profile


class CardSpecError(ValueError):
    """The --card value names no card we have."""


def open_card(spec: str, profile: Profile):
    """Return an unopened Card for the spec; the engine opens it in its own process."""
    if spec == "sim":
        from console.cards.sim import SimCard
        return SimCard(profile)
    if spec.startswith("serial:") and len(spec) > len("serial:"):
        from console.cards.serial import SerialCard
        return SerialCard(spec[len("serial:"):], profile)
    raise CardSpecError(f"unknown card {spec!r} (expected 'sim' or 'serial:PATH' / 'serial:URL')")
