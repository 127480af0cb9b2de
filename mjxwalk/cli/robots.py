"""The robot's commands: `mjxwalk card CARD` (a robot card checked, mjxwalk/card.py, and what it
names, one line each), `mjxwalk demo` (a robot's demonstration gait) and `mjxwalk learn` (DMPs
from a demonstration CSV)."""

import os

import mjxwalk.cli.walking as walking
from mjxwalk.base import files
from mjxwalk.base.spec import DEFAULT_ROBOT
from mjxwalk.cli.args import MODEL_HELP, finite_float, positive_float, robot, robot_demo
from mjxwalk.robot import card


def add_parser(sub):
  s = sub.add_parser("card", help="check a robot card (TOML beside an MJCF) and list what it names")
  s.add_argument("card", help="the card's path, e.g. robots/biped5/card.toml")
  s.set_defaults(fn=cmd_card)


def add_gait(sub):
  g = sub.add_parser(
    "gait", help="does the robot walk with and without reset, and if not, why (a short omega0 x alpha scan)"
  )
  g.add_argument("--robot", "--model", dest="model", type=robot, default=DEFAULT_ROBOT, help=MODEL_HELP)
  g.add_argument("--seconds", type=positive_float("--seconds"), default=15.0, help="s of each walk")
  g.add_argument("--scan", action="store_true", help="scan omega0 x alpha even when the card's gait walks")
  g.add_argument("--out", default=None, metavar="DIR", help="write gait.json here")
  g.set_defaults(fn=cmd_gait)


def cmd_gait(a) -> int:
  from mjxwalk.base.spec import robot_file
  from mjxwalk.engine import sweep
  from mjxwalk.robot import find_gait

  def on_walk(settings, cond, o):
    print(
      f"  omega0 {settings['omega0']:g}, alpha {settings['alpha']:g}, {cond.replace('_', ' ')}: {o['why']}", flush=True
    )

  res = find_gait.find(robot_file(a.model), a.seconds, a.scan, on_walk)
  print(res["verdict"])
  if a.out:
    os.makedirs(a.out, exist_ok=True)
    files.write_json(os.path.join(a.out, "gait.json"), dict(res, robot=sweep.robot_identity(robot_file(a.model))))
    print(f"wrote {os.path.join(a.out, 'gait.json')}")
  return 0 if res["found"] is not None else 1


def cmd_card(a) -> int:
  c = card.load(a.card)  # a SpecError: one line, exit 2 (cli.errors)
  print(f"{c.name}: {len(c.legs)} legs, {len(c.joints)} joints ({', '.join(c.joints)}); MJCF {c.mjcf}")
  for name, joints, sensor, sole in c.legs:
    strike = f"sensor {sensor} (sole {sole}), {c.min_air_s:g} s airborne first"
    print(f"  {name}: joints {', '.join(joints)}; heel strike: {strike}")
  falls = f"hip below {c.fall_hip_height_m:g} m or pitch past {c.fall_pitch_rad:g} rad"
  print(f"  torso {c.torso}, pushed at site {c.push_site}; falls: {falls}")
  print(f"  kp {c.kp}, kd {c.kd}, torque limits {c.torque_limit} (joint side)")
  if c.posture is not None:
    print(f"  posture: the stance hips hold the torso's pitch, kp {c.posture[0]:g}, kd {c.posture[1]:g}")
  print(f"  demonstration {c.demo_csv}; CPG " + ", ".join(f"{k} {v:g}" for k, v in c.cpg.items()))
  return 0


def add_demo(sub):
  d = sub.add_parser("demo", help="remake the demonstration gait and the DMP weights learned from it")
  d.add_argument("--seconds", type=positive_float("--seconds"), default=20.0)
  d.add_argument("--out-dir", default=os.path.join(os.path.dirname(os.path.dirname(__file__)), "data"))
  d.add_argument("--robot", "--model", dest="model", type=robot_demo, default=DEFAULT_ROBOT, help=MODEL_HELP)
  d.set_defaults(fn=walking.cmd_demo)


def add_learn(sub):
  lr = sub.add_parser("learn", help="learn DMP weights from a demo CSV (time + one angle per joint)")
  lr.add_argument("csv")
  lr.add_argument(
    "--robot",
    "--model",
    dest="model",
    type=robot,
    default=DEFAULT_ROBOT,
    help="the robot whose joints the CSV's columns are, leg by leg (" + MODEL_HELP + ")",
  )
  lr.add_argument("--out", required=True, metavar="FILE")
  lr.add_argument(
    "--period",
    type=positive_float("--period"),
    default=None,
    help="stride period, s (default: the CSV holds exactly one)",
  )
  lr.add_argument(
    "--phase0",
    type=finite_float("--phase0"),
    default=0.0,
    help="phi_ref of the first row, rad (default 0: the row is a left heel strike)",
  )
  lr.add_argument("--kernels", type=int, default=25)
  lr.add_argument("--method", choices=("batch", "incremental"), default="batch")
  lr.set_defaults(fn=walking.cmd_learn)
