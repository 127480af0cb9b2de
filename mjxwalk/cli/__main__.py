"""`python -m mjxwalk.cli`: the console script."""

from mjxwalk.cli import run

run()
