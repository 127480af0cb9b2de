"""The robot link's commands, registered and implemented here: `hw` (the controller tick by tick
against a robot: MuJoCo C, a UDP robot, or the pacing loop alone) and `robot-sim` (a simulated
robot behind the UDP link)."""

import sys

from mjxwalk.base import files
from mjxwalk.base.spec import DEFAULT_ROBOT, robot_file
from mjxwalk.cli.args import MODEL_HELP, positive_float, robot


def add_hw(sub):
  hw = sub.add_parser("hw", help="run the controller tick by tick against a robot (1 kHz, CPU jit)")
  hw.add_argument(
    "--backend",
    choices=("mujoco", "udp", "idle"),
    default="mujoco",
    help="idle: the pacing loop alone, no controller or robot (is this machine quiet enough?)",
  )
  hw.add_argument("--rate", type=positive_float("--rate"), default=1000.0, help="Hz")
  hw.add_argument("--seconds", type=positive_float("--seconds"), default=20.0)
  hw.add_argument("--host", default="127.0.0.1", help="UDP robot address")
  hw.add_argument("--port", type=int, default=47010)
  hw.add_argument("--watchdog-ms", type=positive_float("--watchdog-ms"), default=20.0)
  hw.add_argument(
    "--connect-s", type=positive_float("--connect-s"), default=10.0, help="wait for the robot's first packet"
  )
  hw.add_argument("--safe", choices=("zero", "damping"), default="damping", help="the safe output")
  hw.add_argument("--on-fault", choices=("stop", "recover"), default="recover")
  hw.add_argument("--no-reset", action="store_true")
  hw.add_argument("--weights", default=None)
  hw.add_argument("--model", "--robot", type=robot, default=DEFAULT_ROBOT, help=MODEL_HELP)
  hw.add_argument("--log", default=None, metavar="NPZ", help="every tick's sensors, commands and timing")
  hw.add_argument("--json", default=None, metavar="FILE")
  hw.add_argument("--cpu", type=int, default=None, help="core to pin the loop to (default: the last)")
  hw.set_defaults(fn=cmd_hw)


def add_robot_sim(sub):
  rs = sub.add_parser("robot-sim", help="a simulated robot (MuJoCo C, 1 kHz) behind the UDP robot link")
  rs.add_argument("--port", type=int, default=47010)
  rs.add_argument("--host", default="127.0.0.1", help="bind address (default: loopback only)")
  rs.add_argument("--rate", type=positive_float("--rate"), default=1000.0)
  rs.add_argument("--seconds", type=positive_float("--seconds"), default=None, help="robot time, then exit")
  rs.add_argument("--watchdog-ms", type=positive_float("--watchdog-ms"), default=50.0)
  rs.add_argument("--wait", type=positive_float("--wait"), default=60.0, help="s to wait for a client")
  rs.set_defaults(fn=cmd_robot_sim)


def _jitter_line(rep, extra):
  return (
    f"  loop jitter: p50 {rep['jitter_p50_us']:.1f} us, p99 {rep['jitter_p99_us']:.1f} us, "
    f"max {rep['jitter_max_us']:.1f} us; missed ticks {rep['missed_ticks']}; {extra}"
  )


def cmd_hw(a):
  from mjxwalk.core import biped
  from mjxwalk.hardware import loop, robots
  from mjxwalk.robot import walk

  if a.backend == "idle":
    rep = loop.idle(a.rate, a.seconds)
    print(f"mjxwalk hw --backend idle: the pacing loop alone, {rep['ticks']} ticks at {a.rate:g} Hz")
    print(_jitter_line(rep, f"{rep['ticks_late_100us']} ticks late by > 100 us"))
    if a.json:
      files.write_json(a.json, rep)
    return 0
  name = robot_file(a.model)
  m = biped.load_model(name)
  p = walk.model_params(m, name, weights=a.weights, reset=0.0 if a.no_reset else 1.0)
  cs, qpos, qvel = walk.start(m, p)
  safety = loop.Safety(watchdog_s=a.watchdog_ms / 1000.0, safe=a.safe, on_fault=a.on_fault)
  if a.backend == "mujoco":
    robot = robots.MujocoRobot(qpos, qvel, name)
    if robot.legs != (2, 2):  # the default limits are the shipped biped's: another robot's own ranges
      safety = loop.for_robot(safety, robot.joint_ranges())
  else:
    robot = robots.UdpRobot(a.host, a.port)
  try:
    wait = lambda s: print(f"mjxwalk hw: waiting for the robot at {a.host}:{a.port} ({s:.0f} s)", file=sys.stderr)
    run = dict(rate=a.rate, seconds=a.seconds, safety=safety, log_path=a.log, connect_s=a.connect_s, on_wait=wait)
    rep = loop.run(robot, p, cs, **run)
  except loop.LinkError as e:
    print(f"mjxwalk hw: error: {e}", file=sys.stderr)
    return 1
  finally:
    robot.close()
  print(
    f"mjxwalk hw --backend {a.backend}: {rep['ticks']} ticks at {a.rate:g} Hz, {rep['steps']} heel strikes, "
    f"stop: {rep['stop_reason'] or 'time'}"
  )
  print(
    f"  controller tick (CPU jit): p50 {rep['tick_p50_us']:.1f} us, p99 {rep['tick_p99_us']:.1f} us, "
    f"max {rep['tick_max_us']:.1f} us"
  )
  print(_jitter_line(rep, f"watchdog trips {rep['watchdog_trips']}"))
  if rep["link"]:
    print(f"  link: {rep['link']}")
  if a.json:
    files.write_json(a.json, rep)
  return 0 if not rep["fell"] else 1


def cmd_robot_sim(a):
  from mjxwalk.core import biped
  from mjxwalk.hardware import sim_server
  from mjxwalk.robot import walk

  m = biped.load_model()
  _, qpos, qvel = walk.start(m, walk.model_params(m, biped.DEFAULT_MODEL))
  print(f"robot-sim: MuJoCo C biped at {a.rate:g} Hz on udp://{a.host}:{a.port}, waiting for a client", flush=True)
  stats = sim_server.serve(a.port, a.host, a.rate, a.seconds, a.watchdog_ms / 1000.0, qpos, qvel, wait_s=a.wait)
  print(f"robot-sim: {stats}")
  return 0
