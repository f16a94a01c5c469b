"""G- and M-code tables: modal groups (LinuxCNC / NIST RS274NGC numbering), supported and refused codes."""

from __future__ import annotations

# G codes are kept as ten times their number (G90.1 -> 901), as LinuxCNC does.
G_GROUPS: dict[int, int] = {
    0: 1, 10: 1, 20: 1, 30: 1, 800: 1, 810: 1, 820: 1, 830: 1,   # motion
    730: 1, 850: 1, 890: 1,                                       # canned cycles G73, G85, G89
    52: 1, 53: 1,                                                 # G5.2 / G5.3 NURBS (console/gcode/nurbs.py)
    50: 1, 51: 1,                                                 # G5 / G5.1 splines (console/gcode/splines.py)
    170: 2, 180: 2, 190: 2,                                       # plane
    900: 3, 910: 3,                                               # distance mode
    901: 4, 911: 4,                                               # arc centre (IJK) distance mode
    930: 5, 940: 5, 950: 5,                                       # feed rate mode (console/gcode/feed_modes.py)
    200: 6, 210: 6,                                               # units
    400: 7, 410: 7, 420: 7, 411: 7, 421: 7,                       # cutter radius compensation
    430: 8, 431: 8, 432: 8, 490: 8,                               # tool length offset
    980: 10, 990: 10,                                             # canned cycle return level
    540: 12, 550: 12, 560: 12, 570: 12, 580: 12, 590: 12,         # work coordinate system
    591: 12, 592: 12, 593: 12,
    610: 13, 611: 13, 640: 13,                                    # path control
    40: 0, 530: 0, 920: 0, 921: 0, 922: 0, 923: 0,                # non-modal: dwell, machine coords, G92 family
    100: 0, 280: 0, 281: 0, 300: 0, 301: 0,                       # G10, G28/G28.1, G30/G30.1
    970: 14,                                                      # spindle RPM mode (the only one: a no-op)
    70: 15, 80: 15,                                               # lathe diameter (G7) / radius (G8) mode
}

# Known to RS274NGC / LinuxCNC but refused here: code -> what it is (named in the error message)
G_REFUSED: dict[int, str] = {
    330: "spindle-synchronised motion", 331: "rigid tapping", 382: "probing", 383: "probing",
    384: "probing", 385: "probing", 521: "local coordinates",
    700: "lathe finishing cycle", 710: "lathe roughing cycle",
    711: "lathe roughing cycle", 712: "lathe roughing cycle", 720: "lathe roughing cycle",
    740: "left-hand tapping cycle", 760: "threading cycle",
    840: "tapping cycle", 860: "boring cycle", 870: "back boring cycle",
    880: "boring cycle",
    960: "constant surface speed", 150: "polar coordinates", 160: "polar coordinates",
    62: "Fanuc-style NURBS", 171: "UVW plane", 181: "UVW plane", 191: "UVW plane", 201: "units", 801: "canned cycle",
}

MOTION = 1
NON_MODAL = 0

# M codes: number -> modal group (NIST: 4 stopping, 6 tool change, 7 spindle, 8 coolant)
M_GROUPS: dict[int, int] = {0: 4, 1: 4, 2: 4, 30: 4, 6: 6, 61: 6, 3: 7, 4: 7, 5: 7, 7: 8, 8: 8, 9: 8,
                             70: 10, 71: 10, 72: 10, 73: 10}     # 10: M70-M73 (console/gcode/modal_save.py)

M_REFUSED: dict[int, str] = {
    19: "spindle orientation", 48: "override control", 49: "override control", 50: "override control",
    51: "override control", 52: "override control", 53: "override control", 60: "pallet change stop",
62: "digital output", 63: "digital output", 64: "digital output",
    65: "digital output", 66: "wait on input", 67: "analog output", 68: "analog output",
    98: "subroutine call", 99: "subroutine return",
}


def g_name(code10: int) -> str:
    """G code as written: 901 -> 'G90.1', 10 -> 'G1'."""
    whole, tenth = divmod(code10, 10)
    return f"G{whole}" if tenth == 0 else f"G{whole}.{tenth}"
