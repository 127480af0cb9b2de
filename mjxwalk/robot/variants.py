"""Model variants: the biped with its physical parameters changed, for sweeps over the model.

A variant is the shipped MJCF with named values (spec.MODEL) written into it (`model_xml`), so
MuJoCo C compiles it and every derived quantity (inverse weights, bounding radii, mean inertia)
is consistent with the change. `batch` turns a list of variants into one `Batched` model: the
first variant's mjx.Model and, stacked (G, ...), only the leaves that differ between variants;
`model_of(mb, values_at(mb, g))` is variant g, inside a vmap as outside it, so one compiled
program serves every variant (as ground.randomised does for friction and slope).

The axes (spec.MODEL gives their ranges):
  torso_com_z    m, the torso's centre of mass above the hip axis (shipped: on it, 0)
  torso_iyy      kg m^2, the torso's pitch inertia about its centre of mass (ixx follows; the
                 range's floor keeps the triangle inequality with izz)
  push_z         m, where a push acts, above the hip axis (shipped: at the centre of mass, 0)
  sole_radius    m, the spherical soles (the foot switches' sites enclose the largest)
  hip_armature, knee_armature   kg m^2, the joints' reflected rotor inertia
  joint_damping  N m s/rad, every leg joint
  contact_timeconst, contact_dampratio   the sole-floor contact's solref
  contact_dmin, contact_dmax             its solimp impedance range (width 1 mm)
  friction       the floor's sliding friction (the floor's wins: priority 1)
  hip_torque, knee_torque   N m at the joint, the motors' limits (ctrlrange x gear)
"""

import functools
import json
import math
import xml.etree.ElementTree as ET

import jax
import jax.numpy as jnp
import mujoco
import numpy as np

from mjxwalk.base import spec
from mjxwalk.base._pytree import pytree_dataclass, static_field
from mjxwalk.core import biped, rollout

AXES = tuple(spec.MODEL)
SOLIMP_REST = (0.001, 0.5, 2.0)  # solimp's width, midpoint, power (MuJoCo's defaults)


class VariantError(ValueError):
  """A variant that cannot be built; the message names the value and what is allowed."""


def shipped(name: str = biped.DEFAULT_MODEL) -> dict:
  """The axes' values in a shipped MJCF (what a variant leaves alone); read once per file."""
  return dict(_shipped(name))


@functools.cache
def _shipped(name: str) -> tuple:
  m = biped.load_model(name)
  floor, sole = m.geom("floor").id, m.geom("lsole").id
  dof = lambda j: m.jnt_dofadr[m.joint(j).id]
  values = dict(
    torso_com_z=float(m.body("torso").ipos[2]),
    torso_iyy=float(m.body("torso").inertia[1]),
    push_z=float(m.site("push").pos[2]),
    sole_radius=float(m.geom_size[sole, 0]),
    hip_armature=float(m.dof_armature[dof("lhip")]),
    knee_armature=float(m.dof_armature[dof("lknee")]),
    joint_damping=float(m.dof_damping[dof("lhip")]),
    contact_timeconst=float(m.geom_solref[floor, 0]),
    contact_dampratio=float(m.geom_solref[floor, 1]),
    contact_dmin=float(m.geom_solimp[floor, 0]),
    contact_dmax=float(m.geom_solimp[floor, 1]),
    friction=float(m.geom_friction[floor, 0]),
    hip_torque=float(m.actuator_ctrlrange[m.actuator("lhip").id, 1] * m.actuator_gear[m.actuator("lhip").id, 0]),
    knee_torque=float(m.actuator_ctrlrange[m.actuator("lknee").id, 1] * m.actuator_gear[m.actuator("lknee").id, 0]),
  ).items()
  return tuple(values)


def check(values: dict, where: str = "model") -> dict:
  """values as floats, each a known axis within spec.MODEL's range; dmin <= dmax."""
  out = {}
  for k, v in values.items():
    if k not in spec.MODEL:
      raise VariantError(f"{where}.{k} is not a model axis; allowed: {', '.join(AXES)}")
    lo, hi = spec.MODEL[k]
    if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)) or not math.isfinite(v) or not lo <= v <= hi:
      raise VariantError(f"{where}.{k} value {v!r} is out of range; allowed: {lo:g} .. {hi:g}")
    out[k] = float(v)
  if "contact_dmin" in out or "contact_dmax" in out:
    base = shipped() if not {"contact_dmin", "contact_dmax"} <= set(out) else out
    lo, hi = out.get("contact_dmin", base["contact_dmin"]), out.get("contact_dmax", base["contact_dmax"])
    if lo > hi:
      raise VariantError(f"{where}.contact_dmin {lo!r} must be <= contact_dmax {hi!r}")
  return out


def model_xml(values: dict, name: str = biped.DEFAULT_MODEL, controller: dict = None) -> str:
  """The MJCF text of the shipped model `name` with the axes' values written in, and controller
  values (spec.PARAMS names) as the numerics it carries (biped.controller_values), in place of
  any it had."""
  values = check(values)
  with open(biped.model_path(name)) as f:
    root = ET.fromstring(f.read())
  if controller:
    _carry(root, controller)
  torso = root.find(".//body[@name='torso']")
  inertial = torso.find("inertial")
  v = values.get
  if "torso_com_z" in values:
    x, y, _ = inertial.get("pos").split()
    inertial.set("pos", f"{x} {y} {v('torso_com_z'):.9g}")
  if "torso_iyy" in values:
    izz = inertial.get("diaginertia").split()[2]
    inertial.set("diaginertia", f"{v('torso_iyy'):.9g} {v('torso_iyy'):.9g} {izz}")
  if "push_z" in values:
    root.find(".//site[@name='push']").set("pos", f"0 0 {v('push_z'):.9g}")
  if "sole_radius" in values:
    r = v("sole_radius")
    root.find(".//default[@class='sole']/geom").set("size", f"{r:.9g}")
  for joint, key in (("hip", "hip_armature"), ("knee", "knee_armature")):
    if key in values:
      for side in "lr":
        root.find(f".//joint[@name='{side}{joint}']").set("armature", f"{v(key):.9g}")
  if "joint_damping" in values:
    root.find("default/joint").set("damping", f"{v('joint_damping'):.9g}")
  _contact(root, values)
  for joint, key in (("hip", "hip_torque"), ("knee", "knee_torque")):
    if key in values:
      for side in "lr":
        act = root.find(f".//motor[@name='{side}{joint}']")
        lim = v(key) / float(act.get("gear", "1"))
        act.set("ctrlrange", f"{-lim:.9g} {lim:.9g}")
  return ET.tostring(root, encoding="unicode")


def annotated_xml(header: str, values: dict, name: str = biped.DEFAULT_MODEL, controller: dict = None) -> str:
  """model_xml's text under an XML comment: header, then the values set (JSON); a "--", which
  XML comments may not hold, is written "- -"."""
  note = f"{header}\n  {json.dumps({**values, **(controller or {})})}".replace("--", "- -")
  return f"<!-- {note} -->\n{model_xml(values, name, controller)}\n"


def _carry(root, controller: dict):
  """controller's values as <custom><numeric name="mjxwalk:NAME"> of root, replacing any there."""
  for k, v in controller.items():
    lo, hi = spec.PARAMS.get(k, (math.inf, -math.inf))
    if not lo <= v <= hi:
      raise VariantError(f"controller value {k}={v!r} is not a controller parameter within its range (spec.PARAMS)")
  custom = root.find("custom")
  if custom is None:
    custom = ET.Element("custom")
    root.insert([c.tag for c in root].index("worldbody"), custom)
  for el in list(custom):
    if el.tag == "numeric" and el.get("name", "").startswith(biped.CONTROLLER_NUMERIC):
      custom.remove(el)
  for k in sorted(controller):
    ET.SubElement(custom, "numeric", name=biped.CONTROLLER_NUMERIC + k, data=f"{controller[k]:.9g}")


def _contact(root, values):
  """The sole-floor contact's solref, solimp and friction, on the floor and the soles alike."""
  keys = ("contact_timeconst", "contact_dampratio", "contact_dmin", "contact_dmax")
  floor = root.find(".//geom[@name='floor']")
  soles = root.find(".//default[@class='sole']/geom")
  if any(k in values for k in keys):
    base = shipped()
    g = lambda k: values.get(k, base[k])
    for el in (floor, soles):
      el.set("solref", f"{g('contact_timeconst'):.9g} {g('contact_dampratio'):.9g}")
      el.set("solimp", f"{g('contact_dmin'):.9g} {g('contact_dmax'):.9g} " + " ".join(f"{x:g}" for x in SOLIMP_REST))
  if "friction" in values:
    _, roll, spin = floor.get("friction", "1 0.005 0.0001").split()
    floor.set("friction", f"{values['friction']:.9g} {roll} {spin}")


def load(values: dict, name: str = biped.DEFAULT_MODEL, **solver) -> mujoco.MjModel:
  """A variant as a MuJoCo C model (solver overrides as in biped.load_model); the shipped model
  itself for no values."""
  if not values:
    return biped.load_model(name, **solver)
  return biped.apply_options(mujoco.MjModel.from_xml_string(model_xml(values, name)), **solver)


@pytree_dataclass
class Batched:
  """Variants of one model as one pytree: `base` (an mjx.Model), and for the leaves of base at
  positions `index` (static) their values per variant, `values` (each (G, ...))."""

  base: object
  values: tuple
  index: tuple = static_field(())


def _general_frames(mxs):
  """The mjx.Models with each `*_sameframe` flag (static: MuJoCo's shortcut for a frame that
  coincides with its body's) set to 0, the general case, wherever the variants disagree, and the
  static bounding radii MJX keeps for culling set to the variants' largest."""
  names = [f for f in ("body_sameframe", "geom_sameframe", "site_sameframe") if hasattr(mxs[0], f)]
  fix = {}
  for f in names:
    flags = np.stack([np.asarray(getattr(mx, f)) for mx in mxs])
    if not (flags == flags[0]).all():
      fix[f] = np.where((flags == flags[0]).all(0), flags[0], 0).astype(flags.dtype)
  mxs = [mx.replace(**fix) for mx in mxs] if fix else mxs
  impl = getattr(mxs[0], "_impl", None)
  if impl is not None and hasattr(impl, "geom_rbound_hfield"):  # a bound for culling: the largest is safe
    rb = np.max(np.stack([np.asarray(mx._impl.geom_rbound_hfield) for mx in mxs]), 0)
    mxs = [mx.replace(_impl=mx._impl.replace(geom_rbound_hfield=rb)) for mx in mxs]
  return mxs


def batch(models) -> Batched:
  """The MuJoCo models (G,) of one topology as one Batched model (leaves that differ stacked). A
  model listed more than once (a variant walked with and without reset) is put on the device once."""
  put = {}
  for m in models:
    put.setdefault(id(m), (m, rollout.put_model(m)))
  mxs = _general_frames([put[id(m)][1] for m in models])
  leaves0, tdef = jax.tree.flatten(mxs[0])
  rest = []
  for k, mx in enumerate(mxs[1:], 1):
    leaves, t = jax.tree.flatten(mx)
    if t != tdef:
      raise VariantError(f"variant {k} changes a compiled-in (static) field of the model; only array fields may vary")
    rest.append(leaves)
  index = tuple(
    i for i, a in enumerate(leaves0) if any(not np.array_equal(np.asarray(a), np.asarray(r[i])) for r in rest)
  )
  values = tuple(jnp.stack([leaves0[i]] + [r[i] for r in rest]) for i in index)
  return Batched(base=mxs[0], values=values, index=index)


def values_at(m, g):
  """The per-variant values of Batched m at variant indices g (an int or an array); () for a
  plain mjx.Model."""
  return tuple(v[g] for v in m.values) if isinstance(m, Batched) else ()


def model_of(m, values):
  """The mjx.Model of one variant: Batched m's base with `values` (values_at) written in; a plain
  mjx.Model is itself."""
  if not isinstance(m, Batched):
    return m
  leaves, tdef = jax.tree.flatten(m.base)
  for i, v in zip(m.index, values):
    leaves[i] = v
  return jax.tree.unflatten(tdef, leaves)


def count(m) -> int:
  """How many variants Batched m holds (1 for a plain mjx.Model)."""
  return int(m.values[0].shape[0]) if isinstance(m, Batched) and m.values else 1
