"""The facts every layer reads: constants, the paper's values, the config schema and its axes, files,
checks, the host and the kept traced programs. Imports nothing of mjxwalk above it.
"""
