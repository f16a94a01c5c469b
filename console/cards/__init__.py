"""Cards: the only code that touches hardware (simulated mill, or a real card on a serial link)."""
