"""G-code decoder: part program text -> canonical blocks in machine coordinates, with line/col/code errors."""

from console.gcode.errors import CODES, GcodeError
from console.gcode.program import MdiSession, Program, decode_file, decode_text
from console.gcode.verify import VerifyReport, verify_program

__all__ = ["CODES", "GcodeError", "MdiSession", "Program", "VerifyReport", "decode_file", "decode_text",
           "verify_program"]
