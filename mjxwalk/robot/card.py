"""Robot cards: one TOML file beside an MJCF naming what the analysis needs to know of a planar
walker (its legs and their joints in order, the contacts whose rising edge is a heel strike, the
torso and the push point, the fall limits, the PD gains and torque limits, the demonstration, the
CPG's values), parsed once into a validated, frozen `Card`. Every error names the card, the field,
the value and what is allowed; names are checked against the MJCF that MuJoCo C compiles.

The shipped biped's card is `robots/biped5/card.toml`; `tests/test_card.py` holds it to the values
the code runs with. A command given `--robot CARD` runs `runtime_model(card)`: the card's MJCF with
every fact of the card written into it as custom texts and numerics (biped.robot_facts reads them,
so that every engine that takes an MJCF takes the card's robot), saved beside the card's MJCF under
a name that holds its content's digest (docs/robots.md).
"""

import dataclasses
import hashlib
import math
import os
import re

import mujoco
import tomllib

from mjxwalk.base import files
from mjxwalk.base.spec import SpecError
from mjxwalk.core import biped

LEG_KEYS = {"name", "joints", "strike_sensor", "sole"}
TABLES = {
  "name": str,
  "description": str,
  "source": str,
  "mjcf": str,
  "legs": list,
  "strike": dict,
  "body": dict,
  "fall": dict,
  "pd": dict,
  "demo": dict,
  "cpg": dict,
  "posture": dict,  # optional
}
OPTIONAL = {"posture"}
# number fields: (table, key) -> (lo, hi)
RANGES = {
  ("strike", "min_air_s"): (0.0, 2.0),
  ("fall", "hip_height_m"): (0.0, 10.0),
  ("fall", "pitch_rad"): (0.0, math.pi),
  ("cpg", "omega0"): (0.1, 100.0),
  ("cpg", "kappa"): (0.0, 1000.0),
  ("cpg", "kappa_ref"): (0.0, 1000.0),
  ("cpg", "K0"): (0.0, 10.0),
  ("cpg", "alpha"): (-2 * math.pi, 2 * math.pi),
  ("posture", "kp"): (0.0, 1e4),
  ("posture", "kd"): (0.0, 1e3),
}
TABLE_KEYS = {
  "strike": {"min_air_s"},
  "body": {"torso", "push_site"},
  "fall": {"hip_height_m", "pitch_rad"},
  "pd": {"kp", "kd", "torque_limit"},
  "demo": {"csv"},
  "cpg": {"omega0", "kappa", "kappa_ref", "K0", "alpha"},
  "posture": {"kp", "kd"},
}
GAIN_RANGE = (0.0, 1e4)  # kp N m/rad, kd N m s/rad, torque N m: per joint


@dataclasses.dataclass(frozen=True)
class Card:
  """A validated robot card; paths absolute."""

  name: str
  description: str
  source: str
  mjcf: str
  legs: tuple  # per leg (name, joints tuple, strike_sensor, sole)
  min_air_s: float
  torso: str
  push_site: str
  fall_hip_height_m: float
  fall_pitch_rad: float
  kp: tuple  # per joint, in the legs' order
  kd: tuple
  torque_limit: tuple
  demo_csv: str
  cpg: dict
  posture: tuple = None  # (kp N m/rad, kd N m s/rad) on the torso's pitch, by the stance hips; None: none
  path: str = ""  # the card itself

  @property
  def joints(self) -> tuple:
    """Every actuated joint, leg by leg."""
    return tuple(j for leg in self.legs for j in leg[1])


def _err(path, field, msg):
  return SpecError(f"{path}: {field} {msg}")


def _number(path, table, key, value):
  lo, hi = RANGES[(table, key)]
  if isinstance(value, bool) or not isinstance(value, (int, float)) or not lo <= value <= hi:
    raise _err(path, f"{table}.{key}", f"must be a number in {lo:g} .. {hi:g}, got {value!r}")
  return float(value)


def _per_joint(path, field, table, joints):
  """A {joint: number} table covering exactly the card's joints, as a tuple in their order."""
  if not isinstance(table, dict) or set(table) != set(joints):
    got = sorted(table) if isinstance(table, dict) else table
    raise _err(path, field, f"must give one number for each joint {list(joints)}, got {got!r}")
  lo, hi = GAIN_RANGE
  out = []
  for j in joints:
    v = table[j]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not lo <= v <= hi:
      raise _err(path, f"{field}.{j}", f"must be a number in {lo:g} .. {hi:g}, got {v!r}")
    out.append(float(v))
  return tuple(out)


def _names(m, kind, what):
  n = {"joint": m.njnt, "sensor": m.nsensor, "geom": m.ngeom, "body": m.nbody, "site": m.nsite}[kind]
  return {mujoco.mj_id2name(m, what, i) for i in range(n)} - {None}


def load(path: str, need_demo: bool = True) -> Card:
  """Parses and validates the card at path (its MJCF compiled by MuJoCo C to check the names).
  need_demo False: the demonstration CSV may be missing (`mjxwalk demo` is making it)."""
  try:
    with open(path, "rb") as f:
      raw = tomllib.load(f)
  except OSError as e:
    raise SpecError(f"{path}: cannot read the card: {e.strerror or e}") from None
  except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
    raise SpecError(f"{path}: not a TOML file: {e}") from None
  for key in raw:
    if key not in TABLES:
      raise _err(path, key, f"is not a card field; allowed: {', '.join(TABLES)}")
  for key, kind in TABLES.items():
    if key not in raw and key in OPTIONAL:
      continue
    if key not in raw:
      raise _err(path, key, "is missing")
    if not isinstance(raw[key], kind):
      raise _err(path, key, f"must be a {kind.__name__}, got {raw[key]!r}")
  for table, keys in TABLE_KEYS.items():
    for key in raw.get(table, {}):
      if key not in keys:
        raise _err(path, f"{table}.{key}", f"is not a field of [{table}]; allowed: {', '.join(sorted(keys))}")
  here = os.path.dirname(os.path.abspath(path))
  mjcf = os.path.normpath(os.path.join(here, raw["mjcf"]))
  try:
    m = mujoco.MjModel.from_xml_path(mjcf)
  except (ValueError, OSError) as e:
    raise _err(path, "mjcf", f"{raw['mjcf']!r}: MuJoCo cannot load it: {str(e)[:160]}") from None
  names = {
    k: _names(m, k, getattr(mujoco.mjtObj, f"mjOBJ_{k.upper()}")) for k in ("joint", "sensor", "geom", "body", "site")
  }

  legs = []
  if len(raw["legs"]) < 2:
    raise _err(path, "legs", f"must list at least 2 legs, got {len(raw['legs'])}")
  for i, leg in enumerate(raw["legs"]):
    f = f"legs[{i}]"
    if not isinstance(leg, dict) or set(leg) != LEG_KEYS:
      got = sorted(leg) if isinstance(leg, dict) else leg
      raise _err(path, f, f"must have exactly the keys {sorted(LEG_KEYS)}, got {got!r}")
    if not isinstance(leg["joints"], list) or not leg["joints"]:
      raise _err(path, f"{f}.joints", f"must be a non-empty list of joint names, got {leg['joints']!r}")
    for key, kind, values in (
      ("joints", "joint", leg["joints"]),
      ("strike_sensor", "sensor", [leg["strike_sensor"]]),
      ("sole", "geom", [leg["sole"]]),
    ):
      for v in values:
        if v not in names[kind]:
          raise _err(
            path, f"{f}.{key}", f"{v!r} is not a {kind} of {raw['mjcf']}; it has {', '.join(sorted(names[kind]))}"
          )
    legs.append((str(leg["name"]), tuple(leg["joints"]), leg["strike_sensor"], leg["sole"]))
  joints = tuple(j for leg in legs for j in leg[1])
  if len(set(joints)) != len(joints):
    raise _err(path, "legs", f"name a joint twice: {list(joints)}")

  body = raw["body"]
  for key, kind in (("torso", "body"), ("push_site", "site")):
    if body.get(key) not in names[kind]:
      raise _err(path, f"body.{key}", f"{body.get(key)!r} is not a {kind} of {raw['mjcf']}")
  pd = raw["pd"]
  for key in ("kp", "kd", "torque_limit"):
    if key not in pd:
      raise _err(path, f"pd.{key}", "is missing")
  demo = raw["demo"].get("csv")
  if not isinstance(demo, str) or (need_demo and not os.path.isfile(os.path.join(here, demo))):
    raise _err(path, "demo.csv", f"must name a CSV file that exists (relative to the card), got {demo!r}")
  for key in ("omega0", "kappa", "kappa_ref", "K0", "alpha"):
    if key not in raw["cpg"]:
      raise _err(path, f"cpg.{key}", "is missing")
  for key in ("rootx", "rootz", "rooty"):
    if key not in names["joint"]:
      raise _err(
        path,
        "mjcf",
        f"must have the planar root joints rootx, rootz, rooty (slide x, slide z, hinge y); {key!r} is missing",
      )
  act = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, i) for i in range(m.nu)}
  if not set(joints) <= act:
    raise _err(
      path, "mjcf", f"must have one actuator named as each joint {list(joints)}; it has {sorted(act - {None})}"
    )
  posture = None
  if "posture" in raw:
    for key in ("kp", "kd"):
      if key not in raw["posture"]:
        raise _err(path, f"posture.{key}", "is missing")
    posture = tuple(_number(path, "posture", k, raw["posture"][k]) for k in ("kp", "kd"))
  return Card(
    name=raw["name"],
    description=raw["description"],
    source=raw["source"],
    mjcf=mjcf,
    legs=tuple(legs),
    min_air_s=_number(path, "strike", "min_air_s", raw["strike"].get("min_air_s")),
    torso=body["torso"],
    push_site=body["push_site"],
    fall_hip_height_m=_number(path, "fall", "hip_height_m", raw["fall"].get("hip_height_m")),
    fall_pitch_rad=_number(path, "fall", "pitch_rad", raw["fall"].get("pitch_rad")),
    kp=_per_joint(path, "pd.kp", pd["kp"], joints),
    kd=_per_joint(path, "pd.kd", pd["kd"], joints),
    torque_limit=_per_joint(path, "pd.torque_limit", pd["torque_limit"], joints),
    demo_csv=os.path.normpath(os.path.join(here, demo)),
    cpg={k: _number(path, "cpg", k, raw["cpg"][k]) for k in ("omega0", "kappa", "kappa_ref", "K0", "alpha")},
    posture=posture,
    path=os.path.abspath(path),
  )


def _digest(path: str) -> str:
  with open(path, "rb") as f:
    return hashlib.sha256(f.read()).hexdigest()[:16]


def _cpg_defaults() -> dict:
  """The controller's own value of each of a card's CPG fields (cpg.DEFAULTS: read without starting
  JAX, which a command sets up after its arguments are parsed)."""
  from mjxwalk.core import cpg

  return {k: cpg.DEFAULTS[k] for k in TABLE_KEYS["cpg"]}


def runtime_xml(c: Card) -> str:
  """The card's MJCF with the card's facts as custom texts and numerics (biped.ROBOT_PREFIX; the
  CPG's values that differ from the controller's defaults as the controller numerics
  gait.model_params reads, so that a card of the shipped biped names the values its MJCF names),
  before its closing tag."""
  with open(c.mjcf) as f:
    xml = f.read()
  pre, num = biped.ROBOT_PREFIX, biped.CONTROLLER_NUMERIC
  text = dict(
    joints=" ".join(c.joints),
    touch=" ".join(leg[2] for leg in c.legs),
    soles=" ".join(leg[3] for leg in c.legs),
    torso=c.torso,
    push=c.push_site,
    demo=c.demo_csv,
    card=f"{c.name} sha256:{_digest(c.path)} demo sha256:{_digest(c.demo_csv) if os.path.isfile(c.demo_csv) else '-'}",
  )
  nums = dict(
    fall_hip_height=(c.fall_hip_height_m,),
    fall_pitch=(c.fall_pitch_rad,),
    min_air=(c.min_air_s,),
    kp=c.kp,
    kd=c.kd,
    torque_limit=c.torque_limit,
  )
  if c.posture is not None:
    nums["posture"] = c.posture
  layout = tuple(len(leg[1]) for leg in c.legs)
  if layout != (2, 2):  # the shipped layout is what an MJCF without it has (biped.robot_legs)
    nums["leg_joints"] = layout
  fmt = lambda v: " ".join(repr(float(x)) for x in v)
  lines = [f'    <text name="{pre}{k}" data="{v}" />' for k, v in text.items()]
  lines += [f'    <numeric name="{pre}{k}" data="{fmt(v)}" />' for k, v in nums.items()]
  defaults = _cpg_defaults()  # a value the code defaults to is left to it, as the shipped MJCFs do
  lines += [f'    <numeric name="{num}{k}" data="{v!r}" />' for k, v in c.cpg.items() if v != defaults[k]]
  # the MJCF's own controller numerics give way to the card's CPG values
  xml = re.sub(r'<numeric\s+name="' + re.escape(num) + r"(" + "|".join(c.cpg) + r')"[^>]*/>', "", xml)
  block = "  <custom>\n" + "\n".join(lines) + "\n  </custom>\n"
  end = xml.rindex("</mujoco>")
  return xml[:end] + block + xml[end:]


def runtime_model(c: Card) -> str:
  """The path of the card's runtime MJCF (runtime_xml), written beside the card's MJCF (so that its
  relative asset paths hold) as .<stem>.<digest>.xml if it is not there yet."""
  xml = runtime_xml(c)
  stem = os.path.splitext(os.path.basename(c.mjcf))[0]
  out = os.path.join(os.path.dirname(c.mjcf), f".{stem}.{hashlib.sha256(xml.encode()).hexdigest()[:12]}.xml")
  if os.path.exists(out):
    return out
  try:
    files.write_text(out, xml)
  except OSError:  # a folder one may not write to (an installed package): the user's cache
    cache = os.path.join(os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "mjxwalk")
    os.makedirs(cache, exist_ok=True)
    out = os.path.join(cache, os.path.basename(out)[1:])
    files.write_text(out, xml)
  return out
