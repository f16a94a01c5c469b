"""mill-console: a PC-based three-axis CNC controller (DPU/CLU engine, cards, Textual console)."""

__version__ = "0.1.0"
