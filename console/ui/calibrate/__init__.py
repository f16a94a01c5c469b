"""The Calibrate screen (F9): one guided wizard per task; each step says what moves and waits for Enter."""

from console.ui.calibrate.screen import CalibrateScreen

__all__ = ["CalibrateScreen"]
