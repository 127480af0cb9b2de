"""`mjxwalk model --out FILE`: a robot variant as an MJCF of its own. It starts from a shipped robot
(--from) or a finished calibrate folder's best (--search), sets model axes and controller values
(--set NAME=V), and writes the MJCF through variants.model_xml, the controller values as the
numerics it carries, under a comment saying where it came from. The file compiles in MuJoCo
before it is written; nothing is written on an error."""

import json
import os

from mjxwalk.base import files
from mjxwalk.base.spec import DEFAULT_MODEL, DEFAULT_ROBOT, MODEL, MODELS, PARAMS, STAGE_MODELS, SpecError

SEARCH = "search.json"


def add_parser(sub):
  """The `model` subcommand on the parser's subparsers."""
  m = sub.add_parser(
    "model", help="write a robot variant's MJCF: a shipped robot or a calibrate search's best, with values set"
  )
  src = m.add_mutually_exclusive_group()
  src.add_argument("--from", dest="base", choices=tuple(MODELS), default=None, help="the robot to start from")
  src.add_argument("--search", metavar="DIR", default=None, help="start from a finished calibrate folder's best")
  m.add_argument(
    "--set",
    action="append",
    default=[],
    metavar="NAME=V",
    help="a model axis or a controller parameter, e.g. torso_iyy=0.008 or kappa_ref=16 (repeatable)",
  )
  m.add_argument("--out", required=True, metavar="FILE", help="the MJCF to write")
  m.set_defaults(fn=cmd_model)


def setting(text: str) -> tuple:
  """A command-line NAME=V as (name, float), NAME a model axis (spec.MODEL) or a controller
  parameter (spec.PARAMS); the value's range is checked where it is written in."""
  key, sep, val = (s.strip() for s in text.partition("="))
  if not sep or key not in MODEL and key not in PARAMS:
    raise SpecError(
      f"--set {text!r}: expected NAME=V, NAME a model axis ({', '.join(MODEL)}) or a controller parameter"
      f" ({', '.join(PARAMS)})"
    )
  try:
    return key, float(val)
  except ValueError:
    raise SpecError(f"--set {key}: value {val!r} is not a number") from None


def from_search(folder: str) -> tuple:
  """(robot file, model values, controller values, origin) of a finished calibrate folder's best."""
  path = os.path.join(folder, SEARCH)
  try:
    with open(path, encoding="utf-8") as f:
      doc = json.load(f)
    done = doc["status"] == "done"
    name = doc["config"].get("model_file") or DEFAULT_MODEL
    values, controller = dict(doc["model_values"]), dict(doc["controller_values"])
    loss, n = float(doc["best"]["fitness"]), int(doc["candidates"])
  except (OSError, ValueError, KeyError, TypeError, AttributeError) as e:
    raise SpecError(f"--search {folder}: not a finished calibrate folder ({path}: {str(e)[:120]})") from None
  if not done or name not in (*MODELS.values(), *STAGE_MODELS):
    raise SpecError(f"--search {folder}: {path} is not a finished search of a shipped robot (status {doc['status']!r})")
  return name, values, controller, f"the best of {n} candidates (loss {loss:.4f}) of the search in {folder}"


def variant_text(name: str, values: dict, controller: dict, origin: str, sets: dict) -> str:
  """The MJCF text of robot file `name` with model values and controller values (on top of those
  it carries) set, under a comment naming its origin and what was set; compiled once to check it."""
  import mujoco

  from mjxwalk.core import biped
  from mjxwalk.robot import variants

  values = {**values, **{k: v for k, v in sets.items() if k in MODEL}}
  carried = biped.controller_values(biped.load_model(name), name)
  controller = {**carried, **controller, **{k: v for k, v in sets.items() if k in PARAMS}}
  setting_text = ", ".join(f"{k} = {v:g}" for k, v in sets.items())
  header = f"mjxwalk model: {name}, {origin}" + (f", with {setting_text}" if sets else "")
  text = variants.annotated_xml(header, values, name, controller)
  biped.controller_values(mujoco.MjModel.from_xml_string(text), "the written model")  # it compiles and reads back
  return text


def cmd_model(a) -> int:
  sets = dict(setting(t) for t in a.set)
  if a.search:
    name, values, controller, origin = from_search(a.search)
  else:
    name, values, controller, origin = MODELS[a.base or DEFAULT_ROBOT], {}, {}, f"the {a.base or DEFAULT_ROBOT} robot"
  text = variant_text(name, values, controller, origin, sets)
  files.write_text(a.out, text)
  print(f"wrote {a.out}: {origin}" + (f", with {', '.join(f'{k}={v:g}' for k, v in sets.items())}" if sets else ""))
  return 0
