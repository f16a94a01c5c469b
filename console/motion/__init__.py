"""Motion planning (DPU back half, seed §3.3.2-3.3.4, §3.4.3): trapezoid, interpolators, backlash, estimate."""

__all__ = ["Planner", "PlannerState", "estimate_time_s"]


def __getattr__(name: str):
    # imported on first use: verify's streamed estimate needs neither the planner nor the blended estimate
    if name == "estimate_time_s":
        from console.motion.estimate import estimate_time_s
        return estimate_time_s
    if name in ("Planner", "PlannerState"):
        from console.motion import planner
        return getattr(planner, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
