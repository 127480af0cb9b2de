"""Ground variants for the biped (paper Sec. V, Fig. 8): friction patches, a slope, a see-saw.

Each variant is the shipped MJCF with its ground changed (`model_xml`), so MJX and MuJoCo C load
the same file. Friction of a ground geom wins over the sole's (the ground geoms carry
`priority="1"`), so a patch's friction is the contact's friction.

Values, all ASSUMED (the paper names the surfaces, not their friction): sliding friction of a
rubber-like sole on carpet 0.9, cork 0.7, a metal plate 0.4; the default floor 1.0. The see-saw
(Fig. 8: "a see-saw whose centre is 7 mm high"): a 0.6 x 0.3 m plate, 3 mm thick, 1 kg, hinged
about y at its top centre 7 mm above the floor; it tips until an end's underside reaches the
floor (asin(4 mm / 0.3 m) = 0.76 deg). That end stop is a stiff joint limit rather than
plate-floor contact (a light plate struck by a 3 kg robot sinks through a soft floor contact), so
the plate collides with the soles only, and its collision box may extend below the floor (4 cm
deep, for a robust sphere-box contact) while its top is the plate's. The slope is gravity rotated
in the sagittal plane (uphill > 0), so the floor stays at z = 0 and the fall test keeps its
meaning.

For sweeps, friction and slope are model fields (`geom_friction`, `opt.gravity`): `randomised`
gives a batch of mjx.Models differing only there, vmapped without recompiling.
"""

import math
import xml.etree.ElementTree as ET

import jax
import jax.numpy as jnp
import mujoco
import numpy as np

from mjxwalk.core import biped

GROUNDS = ("flat", "patches", "slope", "seesaw")
FRICTION = dict(floor=1.0, carpet=0.9, cork=0.7, metal=0.4)  # ASSUMED, see above
PATCHES = (("carpet", 1.5, 3.0), ("cork", 3.0, 4.5), ("metal", 4.5, 6.0))  # surface, x from, x to (m)
SEESAW = dict(
  x=2.5,
  half_length=0.3,
  half_width=0.15,
  thickness=0.003,
  top_z=0.007,
  mass=1.0,
  damping=0.05,
  armature=0.01,
  box_depth=0.04,
)


def seesaw_tilt_limit() -> float:
  """The see-saw's largest tilt, rad: an end's underside on the floor."""
  s = SEESAW
  return math.asin((s["top_z"] - s["thickness"]) / s["half_length"])


class GroundError(ValueError):
  """A ground that cannot be built; the message names the field and what is allowed."""


def gravity(slope_deg: float):
  """Gravity (3,) for walking up a slope of slope_deg (planar: rotated about y)."""
  a = math.radians(slope_deg)
  return np.array([-9.81 * math.sin(a), 0.0, -9.81 * math.cos(a)])


def model_xml(ground: str = "flat", slope_deg: float = 0.0, name: str = biped.DEFAULT_MODEL) -> str:
  """The MJCF text of the biped on `ground` (one of GROUNDS)."""
  if ground not in GROUNDS:
    raise GroundError(f"ground {ground!r} is not allowed; allowed: {', '.join(GROUNDS)}")
  if not (isinstance(slope_deg, (int, float)) and math.isfinite(slope_deg) and abs(slope_deg) <= 15.0):
    raise GroundError(f"slope_deg {slope_deg!r} is out of range; allowed: -15 .. 15 degrees")
  if ground != "slope" and slope_deg != 0.0:
    raise GroundError(f"slope_deg {slope_deg!r} needs ground 'slope', not {ground!r}")
  with open(biped.model_path(name)) as f:
    root = ET.fromstring(f.read())
  world = root.find("worldbody")
  floor = world.find("geom[@name='floor']")
  if ground == "slope":
    g = gravity(slope_deg)
    root.find("option").set("gravity", f"{g[0]:.9g} {g[1]:.9g} {g[2]:.9g}")
  elif ground == "patches":
    _add_patches(world, floor)
  elif ground == "seesaw":
    _add_seesaw(root, world, floor)
  return ET.tostring(root, encoding="unicode")


def _floor_contact(floor) -> dict:
  """The model's own floor contact (solref, solimp), which a ground's new geoms keep: a robot
  calibrated with its contact walks on the same contact on every ground."""
  return {k: floor.get(k) for k in ("solref", "solimp") if floor.get(k)}


def _floor_friction(floor) -> float:
  return float(floor.get("friction", f"{FRICTION['floor']}").split()[0])


def _add_patches(world, floor):
  """The floor as boxes of FRICTION's surfaces along x (PATCHES), the plain floor drawn only."""
  floor.set("contype", "0")  # drawn only; the boxes below are the ground
  floor.set("conaffinity", "0")
  x_end = float(floor.get("size").split()[0])
  segs = [("floor", -x_end, PATCHES[0][1])] + list(PATCHES) + [("floor", PATCHES[-1][2], x_end)]
  mu = dict(FRICTION, floor=_floor_friction(floor))  # the plain floor keeps the model's friction
  colours = dict(floor=".75 .75 .75 1", carpet=".55 .25 .25 1", cork=".75 .6 .4 1", metal=".6 .65 .7 1")
  for i, (surface, x0, x1) in enumerate(segs):
    ET.SubElement(
      world,
      "geom",
      name=f"ground{i}_{surface}",
      type="box",
      size=f"{(x1 - x0) / 2:.6g} 1 0.05",
      pos=f"{(x0 + x1) / 2:.6g} 0 -0.05",
      friction=f"{mu[surface]} 0.005 0.0001",
      priority="1",
      contype="1",
      conaffinity="1",
      condim="3",
      rgba=colours[surface],
      **_floor_contact(floor),
    )


def _add_seesaw(root, world, floor):
  """The see-saw (SEESAW): a plate hinged at its top centre, tipping to its end stops, that
  collides with the soles only."""
  s = SEESAW
  lim = seesaw_tilt_limit()
  body = ET.SubElement(world, "body", name="seesaw", pos=f"{s['x']} 0 {s['top_z']}")
  ET.SubElement(
    body,
    "joint",
    name="seesaw",
    type="hinge",
    axis="0 1 0",
    damping=str(s["damping"]),
    armature=str(s["armature"]),
    limited="true",
    range=f"{-lim:.9g} {lim:.9g}",
    solreflimit="0.005 1",
  )
  # contype 2 / conaffinity 2 meets the soles (conaffinity 3 below), not the floor (1 / 1).
  ET.SubElement(
    body,
    "geom",
    name="seesaw",
    type="box",
    pos=f"0 0 {-s['box_depth'] / 2}",
    size=f"{s['half_length']} {s['half_width']} {s['box_depth'] / 2}",
    mass=str(s["mass"]),
    friction=f"{_floor_friction(floor)} 0.005 0.0001",
    priority="1",
    contype="2",
    conaffinity="2",
    condim="3",
    rgba=".5 .45 .35 1",
    **_floor_contact(floor),
  )
  for sole in ("lsole", "rsole"):
    root.find(f".//geom[@name='{sole}']").set("conaffinity", "3")


def load(
  ground: str = "flat",
  slope_deg: float = 0.0,
  iterations: int = 0,
  ls_iterations: int = 0,
  solver: str = "",
  eulerdamp: bool = True,
  name: str = biped.DEFAULT_MODEL,
) -> mujoco.MjModel:
  """The biped (the shipped MJCF `name`) on `ground` as a MuJoCo C model (solver overrides as in
  biped.load_model)."""
  if ground == "flat" and slope_deg == 0.0:
    return biped.load_model(
      name, iterations=iterations, ls_iterations=ls_iterations, solver=solver, eulerdamp=eulerdamp
    )
  m = mujoco.MjModel.from_xml_string(model_xml(ground, slope_deg, name))
  return biped.apply_options(m, iterations, ls_iterations, solver, eulerdamp)


def batch_axes(mx):
  """vmap in_axes for a `randomised` model: 0 for the batched fields, None elsewhere."""
  axes = jax.tree.map(lambda _: None, mx)
  return axes.tree_replace({"geom_friction": 0, "opt.gravity": 0})


def randomised(mx, m: mujoco.MjModel, friction, slope_deg):
  """A batched mjx.Model for vmapping (in_axes: batch_axes) over floor friction (B,) and slope, deg (B,).

  Only `geom_friction` (the floor's sliding coefficient) and `opt.gravity` get a batch axis; every
  other field is shared, so one compiled program serves every sample.
  """
  floor = m.geom("floor").id
  friction = jnp.asarray(friction, float)
  a = jnp.deg2rad(jnp.asarray(slope_deg, float))
  gf = jnp.broadcast_to(mx.geom_friction, friction.shape + mx.geom_friction.shape)
  gf = gf.at[:, floor, 0].set(friction)
  grav = jnp.stack([-9.81 * jnp.sin(a), jnp.zeros_like(a), -9.81 * jnp.cos(a)], -1)
  return mx.tree_replace({"geom_friction": gf, "opt.gravity": grav})
