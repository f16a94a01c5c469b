"""What the decoder knows of the machine besides the profile: its tool table and its stored parameters."""

from __future__ import annotations

from dataclasses import dataclass, field

from console.gcode.tools import ToolTable


@dataclass(frozen=True)
class MachineData:
    """The tool table (tool.tbl) and the persistent parameters (.var: G28/G30 positions, G92, G54-G59.3)."""

    tools: ToolTable = field(default_factory=ToolTable)
    params: dict[int, float] = field(default_factory=dict)
