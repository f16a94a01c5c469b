"""Text tables of an AccuracyReport, each beside the seed's values (Tables 4.1-4.8), in 1e-4 in."""

from __future__ import annotations

from console.offline import seed_tables as seed
from console.offline.accuracy import AccuracyReport, radius_shrink_theory_e4, sampled_loop_shrink_e4

NUMBERS = {"linear": ("4.3", "4.4", "4.5"), "circular": ("4.6", "4.7", "4.8")}


def format_report(report: AccuracyReport, profile) -> str:
    ff = "on (FF1 = 1/Kt, FF2 = tau_m/Kt)" if report.ff else "off"
    dac = "error feedback" if report.dac_error_feedback else "plain rounding"
    out = [f"Accuracy tests of seed chapter 4 on the simulated {profile.name} "
           f"({profile.sample_hz:g} Hz), feedforward {ff}, DAC {dac}. All figures in 1e-4 in.", ""]
    out += _following(report) + [""] + _overshoot(report) + [""]
    for kind, nums in NUMBERS.items():
        ours = getattr(report, kind)
        for num, plane in zip(nums, seed.PLANES):
            if plane in ours:
                out += _ranges(kind, num, plane, ours[plane])
                enc = report.encoder_worst.get(kind, {}).get(plane)
                if enc:
                    out.append(f"  (true axis positions; from the encoders, the seed's measurement with its "
                               f"one-count steps: {enc[0]:+.1f}..{enc[1]:+.1f})")
                out.append("")
    out += _shrink(report, profile)
    return "\n".join(out) + "\n"


def _following(report) -> list[str]:
    out = ["Table 4.1  Following error at constant speed (theory = speed/Kt; measured per axis, mean)",
           f"{'in/min':>7}{'theory':>9}{'X':>9}{'Y':>9}{'Z':>9}{'mean':>9}{'seed':>7}"]
    for r in report.following_error:
        ax = r["axes"]
        out.append(f"{r['speed_ipm']:>7}{r['theory']:>9.2f}{ax['x']:>9.2f}{ax['y']:>9.2f}{ax['z']:>9.2f}"
                   f"{r['measured']:>9.2f}{_s(r['seed']):>7}")
    return out


def _overshoot(report) -> list[str]:
    out = ["Table 4.2  Final position overshoot (true axis position; per axis, max)",
           f"{'in/min':>7}{'X':>7}{'Y':>7}{'Z':>7}{'max':>7}{'seed':>7}"]
    for r in report.overshoot:
        ax = r["axes"]
        out.append(f"{r['speed_ipm']:>7}{ax['x']:>7.1f}{ax['y']:>7.1f}{ax['z']:>7.1f}{r['measured']:>7.1f}"
                   f"{_s(r['seed']):>7}")
    return out


def _ranges(kind: str, num: str, plane: str, table: dict) -> list[str]:
    label = "angle (deg)" if kind == "linear" else "radius (in)"
    seed_table = (seed.LINEAR if kind == "linear" else seed.CIRCULAR)[plane]
    cols = list(next(iter(table.values())))
    out = [f"Table {num}  {kind.capitalize()} contour error range in {plane}: ours [seed]; columns: {label}",
           f"{'in/min':>7}" + "".join(f"{c:>19}" for c in cols)]
    for speed, row in table.items():
        srow = seed_table.get(int(speed), {})
        cells = []
        for c in cols:
            lo, hi = row[c]
            key = float(c) if kind == "circular" else int(c)
            ref = srow.get(key)
            ref_s = f"[{ref[0]}..{ref[1]}]" if ref else "[-]"
            cells.append(f"{lo:+5.1f}..{hi:+4.1f} {ref_s:>7}")
        out.append(f"{speed:>7}" + "".join(f"{c:>19}" for c in cells))
    return out


def _shrink(report, profile) -> list[str]:
    if not report.circular_mean:
        return []
    out = ["Radius change: mean radial error over the middle of each circle (measured), beside the shrink",
           "a continuous first-order loop gives, -r*(omega/Kt)^2/2, and the sampled loop's -r*(1-|H|)"]
    for plane, table in report.circular_mean.items():
        cols = list(next(iter(table.values())))
        out.append(f"{plane:>7}" + "".join(f"{'r=' + c:>21}" for c in cols) + "   (measured/1st-order/sampled)")
        for speed, row in table.items():
            cells = []
            for c in cols:
                first = -radius_shrink_theory_e4(profile, plane, float(speed), float(c))
                sampled = -sampled_loop_shrink_e4(profile, plane, float(speed), float(c))
                cells.append(f"{row[c]:+.2f}/{first:+.2f}/{sampled:+.2f}")
            out.append(f"{speed:>7}" + "".join(f"{c:>21}" for c in cells))
    return out


def _s(v) -> str:
    return "-" if v is None else str(v)
