"""The limit cycle: return maps (Poincare), the heel-strike and mid-stance sections, phase response and
basins, the designed-then-correlated maps, the resetting curve's design and trial.
"""
