"""`mill-console` entry point: one subcommand per module in console/commands/, imported lazily."""

from __future__ import annotations

import argparse
import faulthandler
import importlib
import json
import signal
import sys

# name -> (module, one-line help). Modules expose add_arguments(parser) and run(args) -> int.
SUBCOMMANDS = {
    "ui": ("console.commands.ui", "start the operator console"),
    "verify": ("console.commands.verify", "check a part program without moving anything"),
    "simulate": ("console.commands.simulate", "run a program on the simulated mill (virtual clock)"),
    "run": ("console.commands.run", "verify, home and run a program through the engine process"),
    "accuracy": ("console.commands.accuracy", "repeat the seed's chapter 4 accuracy tests"),
    "calibrate": ("console.commands.calibrate",
                  "calibration wizards: backlash, tau, gains, pid, pitch, encoder, homing, ballbar, commission"),
    "profile": ("console.commands.profile", "check a machine profile and print its derived figures"),
    "bench": ("console.commands.bench", "run the benchmarks"),
    "card-emulator": ("console.commands.card_emulator", "serve the simulated mill over the serial protocol"),
    "opcua": ("console.commands.opcua", "shop-floor OPC UA server: serve, hash-password, trust"),
    "latency-test": ("console.commands.latency_test", "can this PC keep the sample rate? bare clock vs full cycle"),
}

EXIT_OK, EXIT_REFUSED, EXIT_USAGE = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    json_wanted = False             # main() sets it when --json is on the command line

    def error(self, message: str):  # usage errors exit 2 with a one-line reason
        if _Parser.json_wanted:
            sys.stdout.write(json.dumps({"ok": False, "error": message, "exit_code": EXIT_USAGE}) + "\n")
        self.print_usage(sys.stderr)
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    parser = _Parser(prog="mill-console", description="PC-based three-axis CNC controller")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, (module_name, help_text) in SUBCOMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        if only is None or name == only:      # only the chosen command's module is imported: a fast start
            importlib.import_module(module_name).add_arguments(p)
    return parser


def _stacks_on_sigusr1() -> None:
    """`kill -USR1 PID` prints every thread's stack on stderr: where is a command stuck?"""
    try:
        faulthandler.register(signal.SIGUSR1, all_threads=True)
    except (AttributeError, ValueError, OSError):   # stderr without a file descriptor (embedded, captured)
        pass


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    _Parser.json_wanted = "--json" in argv
    chosen = next((a for a in argv if not a.startswith("-")), None)
    if chosen is not None and chosen not in SUBCOMMANDS:
        build_parser(only="").parse_args(argv)  # prints the usage error, exits 2
    parser = build_parser(only=chosen or "")
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    module = importlib.import_module(SUBCOMMANDS[args.command][0])
    from console.commands.outcome import finish, install_sigterm
    install_sigterm()
    _stacks_on_sigusr1()
    return finish(module.run, args)
