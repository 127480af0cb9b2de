"""The command line's shape: a dozen nouns, most with verbs (`mjxwalk sweep run CONFIG`, `mjxwalk
cycle stability`, git's and gh's habit), and every earlier flat command (`mjxwalk stability`,
`mjxwalk robot-sim`, ...) kept as a hidden alias, so that the commands recorded in committed
provenance.json files still run. A command module registers its command under its flat name, as
before; `Verbs` files it under its noun and verb, and `canonical` turns an old command line into
the new one before argparse reads it."""

import argparse
import sys

# Each flat command: (noun, verb); verb None: the noun is the command itself.
COMMANDS = {
  "walk": ("walk", None),
  "response": ("push", None),
  "figure": ("figure", None),
  "report": ("report", None),
  "sweep": ("sweep", "run"),
  "study": ("sweep", "study"),
  "ground-sweep": ("sweep", "ground"),
  "compare": ("sweep", "compare"),
  "stability": ("cycle", "stability"),
  "prc": ("cycle", "prc"),
  "basins": ("cycle", "basins"),
  "stability-map": ("cycle", "map"),
  "gsn-map": ("cycle", "gsn"),
  "cycle-map": ("cycle", "gaits"),
  "design-reset": ("reset", "design"),
  "reset-trial": ("reset", "trial"),
  "calibrate": ("calibrate", "run"),
  "profile": ("calibrate", "profile"),
  "bench-scorer": ("calibrate", "scorers"),
  "card": ("robot", "check"),
  "gait": ("robot", "gait"),
  "model": ("robot", "model"),
  "demo": ("robot", "demo"),
  "learn": ("robot", "learn"),
  "bench": ("bench", "kernel"),
  "scaling": ("bench", "scaling"),
  "hw": ("hw", "run"),
  "robot-sim": ("hw", "sim"),
}

# The nouns, in the order --help lists them.
NOUNS = {
  "walk": "walk the biped from the default start and report the gait",
  "push": "one push at a phase, with and without reset (paper Figs. 4, 5)",
  "sweep": "perturbation sweeps: run a config, studies over K0 x alpha, grounds, compare two runs",
  "figure": "draw a figure from a results folder",
  "cycle": "the limit cycle: return maps, phase response, basins, maps over gaits",
  "reset": "the phase-resetting curve: design one, test it on held-out gaits",
  "calibrate": "fit the robot to the paper's Fig. 3: the search, its profiles, its scorers",
  "robot": "robot cards, gaits, model variants, the demonstration and its learned DMPs",
  "hw": "the 1 kHz loop against a robot, and a simulated robot behind the UDP link",
  "bench": "speed: the sweep kernel against a MuJoCo C baseline, scaling over devices",
  "report": "check (or --write) the numbers README.md and docs/ quote against their files",
}


def verbs(noun: str) -> dict:
  """{verb: flat command} of a noun (empty for a noun that is a command)."""
  return {v: old for old, (n, v) in COMMANDS.items() if n == noun and v is not None}


def canonical(argv) -> list:
  """argv in the noun-verb form: a flat command's name becomes its noun and verb; a noun whose flat
  command had its name (sweep, calibrate, bench, hw) followed by no verb gets its first verb, so
  `mjxwalk sweep CONFIG` still means `mjxwalk sweep run CONFIG`."""
  argv = list(argv)
  if not argv:
    return argv
  head, rest = argv[0], argv[1:]
  if head in COMMANDS and head not in NOUNS:
    noun, verb = COMMANDS[head]
    return [noun] + ([verb] if verb else []) + rest
  if head in COMMANDS and COMMANDS[head][1] is not None:  # a noun that was a command
    if not rest or (rest[0] not in verbs(head) and rest[0] not in ("-h", "--help")):
      return [head, COMMANDS[head][1]] + rest
  return argv


class Verbs:
  """What the command modules register into (`sub.add_parser(FLAT_NAME, help=...)`): each lands as
  its noun's verb, or as a noun, with `cmd` set to its flat name (what the shells read)."""

  def __init__(self, top):
    self.top, self.groups = top, {}
    for noun, text in NOUNS.items():
      if verbs(noun):
        g = top.add_parser(noun, help=text, description=text)
        self.groups[noun] = g.add_subparsers(dest="verb", required=True, metavar="VERB", parser_class=_Plain)

  def add_parser(self, name, **kw):
    noun, verb = COMMANDS[name]
    if verb is None:
      p = self.top.add_parser(noun, **kw)
    else:
      kw.setdefault("description", kw.get("help"))
      p = self.groups[noun].add_parser(verb, **kw)
    p.set_defaults(cmd=name)
    return p


class _Plain(argparse.ArgumentParser):
  """A subcommand's parser (no argv rewriting below the top)."""


class Parser(argparse.ArgumentParser):
  """The top-level parser: old command lines are made canonical before they are read."""

  def parse_known_args(self, args=None, namespace=None):
    args = sys.argv[1:] if args is None else list(args)
    return super().parse_known_args(canonical(args), namespace)


def build(adders) -> argparse.ArgumentParser:
  """The parser, each command registered by its adder (a function of the subparsers it adds to);
  --help lists the nouns in NOUNS's order."""
  ap = Parser(prog="mjxwalk", description="mjxwalk: a DMP-CPG biped with phase resetting, swept in MuJoCo MJX")
  top = ap.add_subparsers(dest="cmd", required=True, metavar="COMMAND", parser_class=_Plain)
  reg = Verbs(top)
  for add in adders:
    add(reg)
  order = {n: k for k, n in enumerate(NOUNS)}
  top._choices_actions.sort(key=lambda a: order.get(a.dest, len(order)))  # noqa: SLF001 (argparse's help order)
  return ap
