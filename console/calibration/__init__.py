"""Calibration wizards without UI: backlash, drive time constant, gain matching, PID design, pitch map."""
