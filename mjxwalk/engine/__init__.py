"""The sweep engine: a config's cases run on every device in windows, streamed and resumed; studies and
ground sweeps; the resource guards.
"""
