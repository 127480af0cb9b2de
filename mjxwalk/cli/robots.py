"""`mjxwalk card CARD`: a robot card checked (mjxwalk/card.py) and what it names, one line each."""

from mjxwalk import card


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
