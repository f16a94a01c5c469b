"""Program generators shared by the gcode tests (not a test module)."""

import math
import random


def random_program(n_lines: int, seed: int, *, messy: bool = False) -> str:
    """G1/G2/G3 CAM-like moves; messy=True mixes in comments, G91, R arcs, bad words and odd spacing."""
    rnd = random.Random(seed)
    out = ["G20 G17 G90 G94", "G0 X0 Y0 Z0.1", "G1 Z-0.05 F12"]
    x, y = 0.0, 0.0
    while len(out) < n_lines - 1:
        r = rnd.random()
        if messy and r < 0.08:
            out.append(rnd.choice(["(comment)", "G91 G1 X0.1", "G90", "; note", "", "G1 X1 X2", "G1 A1",
                                   "G2 X1 Y1", "g1 x 0.5 y .25", "N100 G1 X0.3", "F0", "F10", "G0 Z0.2",
                                   "G18", "G17", "G1 X1.2.3", "G2 X0 Y0 R1", "M3 S100", "G4 P0.5", "/G1 X5",
                                   "G1 X-0 Y+1.", "X1e3", "G1 X0.5 Z-0.1 F-1", "G3 X0.1 Y0.1 R0.2"]))
            x, y = rnd.uniform(-1, 1), rnd.uniform(-1, 1)
            out.append(f"G1 X{x:.4f} Y{y:.4f}")
        elif r < 0.55:
            x += rnd.uniform(-0.5, 0.5)
            y += rnd.uniform(-0.5, 0.5)
            word = rnd.choice(["G1 ", "", "g01 "]) if out[-1].upper().startswith(("G1 ", "G01 ", "X")) else "G1 "
            out.append(f"{word}X{x:.4f} Y{y:.4f}")
        elif r < 0.6:
            out.append(f"G0 X{x:.3f} Y{y:.3f} Z{rnd.uniform(0, 0.2):.3f}")
        elif r < 0.65 and messy:
            ex, ey = x + rnd.uniform(-0.5, 0.5), y + rnd.uniform(-0.5, 0.5)
            radius = math.hypot(ex - x, ey - y) * rnd.uniform(0.45, 2.0)
            out.append(f"G{rnd.choice('23')} X{ex:.4f} Y{ey:.4f} R{radius * rnd.choice([1, -1]):.4f}")
            x, y = ex, ey
        else:
            rad = rnd.uniform(0.1, 1.0)
            a0 = rnd.uniform(0, 2 * math.pi)
            cx, cy = x - rad * math.cos(a0), y - rad * math.sin(a0)
            a1 = a0 + rnd.uniform(0.2, 2.5) * rnd.choice([1, -1])
            ex, ey = round(cx + rad * math.cos(a1), 4), round(cy + rad * math.sin(a1), 4)
            z = f" Z{rnd.uniform(-0.1, 0):.4f}" if rnd.random() < 0.1 else ""
            out.append(f"G{rnd.choice('23')} X{ex:.4f} Y{ey:.4f}{z} I{cx - x:.4f} J{cy - y:.4f}")
            x, y = ex, ey
    out.append("M2")
    return "\n".join(out) + "\n"
