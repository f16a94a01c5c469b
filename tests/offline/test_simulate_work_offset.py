"""`simulate --work-offset X,Y,Z` places a program written about its own zero inside the mill's travel (G54)."""

import json

from console.cli import build_parser
from console.commands import simulate as simulate_command
from console.commands.common import EXIT_OK, EXIT_REFUSED

# about its own zero, as the corpus programs are: X-10 is past bench-mill-mm's X limit switch at -8
PROGRAM = "G21 G90 G64 P0.02\nG0 X0 Y0 Z0\nG1 X-10 F1000\nY10\nX0\nM2\n"


def _simulate(tmp_path, capsys, *extra):
    nc = tmp_path / "p.ngc"
    nc.write_text(PROGRAM)
    args = build_parser(only="simulate").parse_args(["simulate", str(nc), "--profile", "bench-mill-mm", "--json",
                                                     *extra])
    capsys.readouterr()
    code = simulate_command.run(args)
    out = capsys.readouterr()
    return code, json.loads(out.out), out.err


def test_work_offset_moves_the_program_into_the_travel(tmp_path, capsys):
    code, js, err = _simulate(tmp_path, capsys)
    assert code == EXIT_REFUSED and not js["ok"] and "limit switch" in err
    code, js, err = _simulate(tmp_path, capsys, "--work-offset", "150,100,-50")
    assert code == EXIT_OK and js["ok"] and err == ""
    assert js["limits_exceeded"] == [] and js["max_path_deviation"] <= 0.02 + 1e-9
