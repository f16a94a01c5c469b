"""Development aid, not a test: write rs274.txt (LinuxCNC's `rs274 -g` output) into golden folders.

Usage: python tests/gcode/rs274_golden.py CASE [CASE ...]. Uses the case's tool_table= (case.txt) as -t (none
given: no -t, so rs274 has its standalone sample tools 1-3, as our decoder without a table) and a copy of its
var= file as -v (rs274 rewrites the .var file it reads). Needs LinuxCNC's rs274 on PATH.
"""
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

GOLDEN = Path(__file__).parent / "golden"
for name in sys.argv[1:]:
    case = GOLDEN / name
    opts = dict(item.partition("=")[::2] for item in (case / "case.txt").read_text().split()) \
        if (case / "case.txt").exists() else {}
    with tempfile.TemporaryDirectory() as tmp:
        tbl = Path(tmp) / "tool.tbl"
        var = Path(tmp) / "rs274.var"
        tbl.write_text((case / opts["tool_table"]).read_text() if "tool_table" in opts else "")
        if "var" in opts:
            shutil.copy(case / opts["var"], var)
        else:
            var.write_text("")
        tool_args = ["-t", str(tbl)] if "tool_table" in opts else []
        out = subprocess.run(["rs274", "-g", *tool_args, "-v", str(var), str(case / "program.nc")],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60).stdout
    (case / "rs274.txt").write_text(out)
    print(name, len(out.splitlines()), "lines")
