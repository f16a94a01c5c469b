"""G-code decoder: part program text -> canonical blocks in machine coordinates, with line/col/code errors."""

from console.gcode.errors import CODES, GcodeError
from console.gcode.program import MdiSession, Program, decode_file, decode_text

__all__ = ["CODES", "GcodeError", "MdiSession", "Program", "decode_file", "decode_text"]
