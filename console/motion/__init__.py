"""Motion planning (DPU back half, seed §3.3.2-3.3.4, §3.4.3): trapezoid, interpolators, backlash, estimate."""

from console.motion.estimate import estimate_time_s
from console.motion.planner import Planner, PlannerState

__all__ = ["Planner", "PlannerState", "estimate_time_s"]
