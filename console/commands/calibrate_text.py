"""Text output of `mill-console calibrate` (tables and plots) when --json is not given."""

from __future__ import annotations

import json


def print_result(wizard, result: dict) -> None:
    name = wizard.name
    for line in wizard.log:
        print(line)
    if name == "ballbar":
        from console.commands.calibrate_ballbar import print_ballbar
        print_ballbar(wizard, result)
        return
    if name == "commission":
        from console.commands.calibrate_commission import print_commission
        print_commission(wizard, result)
        return
    if name == "pid":
        for axis, entry in result.items():
            print(f"\n{axis.upper()}: Kt {entry['kt_per_s']:.2f} 1/s, crossover {entry['crossover_rad_s']:.1f} rad/s "
                  f"(exact {entry['crossover_exact_rad_s']:.1f}), bandwidth {entry['bandwidth_hz']:.2f} Hz, "
                  f"recommended rate {entry['recommended_sample_hz']:g} Hz (running {entry['current_sample_hz']:g})")
            print(f"   Kp {entry['kp']:g}  Ki {entry['ki']:g}  Kd {entry['kd_s']:.4f} s  "
                  f"FF1 {entry['ff1_dac_per_count_per_s']:.5f}  phase margin {entry['phase_margin_deg']:.1f} deg")
            print("\n".join(wizard.bode_text(axis)))
            print("\n".join(wizard.step_text(axis)))
        return
    if name == "tau":
        for axis, entry in result.items():
            print(f"\n{axis.upper()}: tau {entry['tau_s'] * 1000:.2f} ms, Km {entry['km_rad_per_s_per_v']:.2f} rad/s/V, "
                  f"Kt {entry['kt_per_s']:.2f} 1/s")
            print(f"   {'DAC':>5} {'volts':>6} {'tau ms':>7} {'speed/min':>10} {'resid':>6}  first order?")
            for s in entry["steps"]:
                print(f"   {s['dac_counts']:>5} {s['volts']:>6.2f} {s['tau_s'] * 1000:>7.2f} {s['speed_per_min']:>10.3f} "
                      f"{s['residual_counts']:>6.2f}  {'no: current limit' if s['current_limited'] else 'yes'}")
        return
    if name == "backlash":
        u = wizard.profile.unit_name
        mean = wizard.stats.mean if wizard.stats else float("nan")
        print(f"\n{result['axis'].upper()} backlash {result['backlash']:.4f} {u} (mean {mean:.6f}, spread "
              f"{result['spread']:.6f} over {result['samples']}); residual with compensation "
              f"{result['residual']:.6f} {u}")
        return
    if name == "gains":
        print(f"\nvelocity gain at {result['feed_per_min']:g}/min, target {result['target_gain_per_s']:.3f} 1/s")
        print(f"   {'axis':>4} {'before 1/s':>11} {'factor':>8} {'after 1/s':>10}")
        for a, g in result["gain_before_per_s"].items():
            print(f"   {a.upper():>4} {g:>11.3f} {result['gain_factor'].get(a, 1.0):>8.5f} "
                  f"{result['gain_after_per_s'].get(a, float('nan')):>10.3f}")
        print(f"   mismatch {result['mismatch_before_pct']:.2f}% -> {result['mismatch_after_pct']:.2f}%")
        for label, errs in result["contour_error"].items():
            print(f"   contour error {label:>6}: 45-degree line {errs['line45_max']:.6f}, circle {errs['circle_max']:.6f}")
        return
    if name == "pitch":
        u = wizard.profile.unit_name
        print(f"\n{result['axis'].upper()} pitch map: {result['points']} points every {result['spacing']:g} {u}; "
              f"peak error {result['peak_error_before']:.6f} -> {result['peak_error_after']:.6f} {u} "
              f"({result['reduction']:g}x)")
        for line in wizard.error_plots(width=60, height=8):
            print(line)
        return
    print(json.dumps(result, indent=2))

