"""The robot's commands: `mjxwalk card CARD` (a robot card checked, mjxwalk/card.py, and what it
names, one line each), `mjxwalk demo` (a robot's demonstration gait) and `mjxwalk learn` (DMPs
from a demonstration CSV)."""

import os

import mjxwalk.cli.walking as walking
from mjxwalk import card
from mjxwalk.cli.args import MODEL_HELP, finite_float, positive_float, robot_demo
from mjxwalk.spec import DEFAULT_ROBOT


def add_parser(sub):
  s = sub.add_parser("card", help="check a robot card (TOML beside an MJCF) and list what it names")
  s.add_argument("card", help="the card's path, e.g. robots/biped5/card.toml")
  s.set_defaults(fn=cmd_card)


def cmd_card(a) -> int:
  c = card.load(a.card)  # a SpecError: one line, exit 2 (cli.errors)
  print(f"{c.name}: {len(c.legs)} legs, {len(c.joints)} joints ({', '.join(c.joints)}); MJCF {c.mjcf}")
  for name, joints, sensor, sole in c.legs:
    strike = f"sensor {sensor} (sole {sole}), {c.min_air_s:g} s airborne first"
    print(f"  {name}: joints {', '.join(joints)}; heel strike: {strike}")
  falls = f"hip below {c.fall_hip_height_m:g} m or pitch past {c.fall_pitch_rad:g} rad"
  print(f"  torso {c.torso}, pushed at site {c.push_site}; falls: {falls}")
  print(f"  kp {c.kp}, kd {c.kd}, torque limits {c.torque_limit} (joint side)")
  print(f"  demonstration {c.demo_csv}; CPG " + ", ".join(f"{k} {v:g}" for k, v in c.cpg.items()))
  return 0


def add_demo(sub):
  d = sub.add_parser("demo", help="remake the demonstration gait and the DMP weights learned from it")
  d.add_argument("--seconds", type=positive_float("--seconds"), default=20.0)
  d.add_argument("--out-dir", default=os.path.join(os.path.dirname(os.path.dirname(__file__)), "data"))
  d.add_argument("--robot", "--model", dest="model", type=robot_demo, default=DEFAULT_ROBOT, help=MODEL_HELP)
  d.set_defaults(fn=walking.cmd_demo)


def add_learn(sub):
  lr = sub.add_parser("learn", help="learn DMP weights from a demo CSV (time + 4 joint angles)")
  lr.add_argument("csv")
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
