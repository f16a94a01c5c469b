"""Chord error of circular interpolation (seed §3.3.4, Fig. 3.7) for a feed and sample rate."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class ChordBound:
    feed_per_min: float
    sample_hz: float
    segment_len: float          # distance travelled in one sample at the feed (machine units)
    min_radius_seed: float      # smallest radius with the seed's tangent-step error below `tolerance`
    min_radius_chord: float     # the same for our chords (every sample point lies on the arc)
    tolerance: float


def segment_length(feed_per_min: float, sample_hz: float) -> float:
    """Segment per sample: 24 in/min at 150 Hz -> 0.00267 in (§3.3.4)."""
    return feed_per_min / 60.0 / sample_hz


def tangent_step_error(radius: float, segment: float) -> float:
    """The seed's worst case: a tangent segment of this length leaves the arc by sqrt(r^2+L^2)-r."""
    return math.hypot(radius, segment) - radius


def chord_error(radius: float, segment: float) -> float:
    """Sagitta of a chord of this length (ends on the arc): r - sqrt(r^2 - (L/2)^2)."""
    half = 0.5 * segment
    if half >= radius:
        return radius
    return radius - math.sqrt(radius * radius - half * half)


def chord_bound(feed_per_min: float, sample_hz: float, tolerance: float) -> ChordBound:
    """Radii above which the per-sample error stays below `tolerance` (e.g. one BLU)."""
    seg = segment_length(feed_per_min, sample_hz)
    r_seed = (seg * seg - tolerance * tolerance) / (2.0 * tolerance)      # sqrt(r^2+L^2) - r = E
    r_chord = (seg * seg / 4.0 + tolerance * tolerance) / (2.0 * tolerance)  # r - sqrt(r^2-L^2/4) = E
    return ChordBound(feed_per_min, sample_hz, seg, r_seed, r_chord, tolerance)


def profile_chord_bound(profile, feed_per_min: float | None = None) -> ChordBound:
    """The bound at the profile's maximum feed (or a given one), tolerance one BLU."""
    return chord_bound(feed_per_min or profile.max_feed, profile.sample_hz, profile.blu)
