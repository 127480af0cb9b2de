"""Robot cards: one TOML file beside an MJCF naming what the analysis needs to know of a planar
walker (its legs and their joints in order, the contacts whose rising edge is a heel strike, the
torso and the push point, the fall limits, the PD gains and torque limits, the demonstration, the
CPG's values), parsed once into a validated, frozen `Card`. Every error names the card, the field,
the value and what is allowed; names are checked against the MJCF that MuJoCo C compiles.

The shipped biped's card is `robots/biped5/card.toml`; `tests/test_card.py` holds it to the values
the code runs with. The runs do not read cards yet: this module is the format and its checks
(docs/robots.md).
"""

import dataclasses
import math
import os

import mujoco
import tomllib

from mjxwalk.spec import SpecError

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
}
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
}
TABLE_KEYS = {
  "strike": {"min_air_s"},
  "body": {"torso", "push_site"},
  "fall": {"hip_height_m", "pitch_rad"},
  "pd": {"kp", "kd", "torque_limit"},
  "demo": {"csv"},
  "cpg": {"omega0", "kappa", "kappa_ref", "K0", "alpha"},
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


def load(path: str) -> Card:
  """Parses and validates the card at path (its MJCF compiled by MuJoCo C to check the names)."""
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
    if key not in raw:
      raise _err(path, key, "is missing")
    if not isinstance(raw[key], kind):
      raise _err(path, key, f"must be a {kind.__name__}, got {raw[key]!r}")
  for table, keys in TABLE_KEYS.items():
    for key in raw[table]:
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
  if not isinstance(demo, str) or not os.path.isfile(os.path.join(here, demo)):
    raise _err(path, "demo.csv", f"must name a CSV file that exists (relative to the card), got {demo!r}")
  for key in ("omega0", "kappa", "kappa_ref", "K0", "alpha"):
    if key not in raw["cpg"]:
      raise _err(path, f"cpg.{key}", "is missing")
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
  )
