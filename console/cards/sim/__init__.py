"""The simulated card and mill: drives, leadscrews, backlash, encoders, switches, faults."""

from console.cards.sim.card import SimCard
from console.cards.sim.plant import AxisPlant, PlantParams

__all__ = ["AxisPlant", "PlantParams", "SimCard"]
