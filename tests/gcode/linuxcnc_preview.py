"""Development aid, not a test: write linuxcnc_preview.txt (the feed points LinuxCNC's own preview module draws) into
golden folders whose curves `rs274 -g` does not print (it writes `NURBS_FEED(n, ...)` without the curve).

Usage: /usr/bin/python3 tests/gcode/linuxcnc_preview.py CASE [CASE ...]: needs LinuxCNC's `gcode` Python module
(linuxcnc-uspace, the system Python). One line per straight feed, x y z in mm (the module works in inches).
"""
import sys
from pathlib import Path

import gcode                                            # LinuxCNC's interpreter, as AXIS runs it for its preview
from rs274.interpret import Translated

GOLDEN = Path(__file__).parent / "golden"


class Canon(Translated):
    """Records the straight feeds; every other canonical call is accepted and ignored."""

    def __init__(self):
        self.feeds = []
        self.parameter_file = ""
        self.lineno = 0

    def __getattr__(self, name):
        if name.startswith("__"):
            raise AttributeError(name)
        return lambda *args: None

    def straight_feed_translated(self, *args):
        self.feeds.append(args[:3])

    def straight_traverse_translated(self, *args):
        pass

    def next_line(self, state):
        self.lineno = state.sequence_number

    def get_tool(self, number):
        return (number,) + (0,) * 13

    def check_abort(self):
        return False

    def get_external_length_units(self):
        return 1.0

    def get_external_angular_units(self):
        return 1.0

    def get_axis_mask(self):
        return 7

    def get_block_delete(self):
        return 0


for name in sys.argv[1:]:
    case = GOLDEN / name
    canon = Canon()
    result, _ = gcode.parse(str(case / "program.nc"), canon, "", "")
    if result > gcode.MIN_ERROR:
        raise SystemExit(f"{name}: LinuxCNC refused it ({gcode.strerror(result)})")
    (case / "linuxcnc_preview.txt").write_text("".join(f"{x * 25.4:.9f} {y * 25.4:.9f} {z * 25.4:.9f}\n"
                                                       for x, y, z in canon.feeds))
    print(name, len(canon.feeds), "feeds")
