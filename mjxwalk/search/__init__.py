"""Searches over a robot: the scorer and protocol, bisection of tolerances, calibration with CMA-ES,
and its profiles.
"""
