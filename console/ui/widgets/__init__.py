"""Widgets of the operator console: status line, DRO, plots, listing, preview, report."""
