"""Offline simulation: planner + CLU + simulated card on a virtual clock, and the seed's accuracy tests."""
