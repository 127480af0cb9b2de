"""The real loop against a robot written in C from docs/hardware.md v2 alone (tests/robot_c/robot.c),
compiled here with `cc`; skipped where there is no C compiler."""

import json
import pathlib
import shutil
import subprocess

import pytest

from mjxwalk.core import biped
from mjxwalk.hardware import loop, robots
from mjxwalk.robot import walk

ROBOT_C = pathlib.Path(__file__).resolve().parent / "robot_c" / "robot.c"


@pytest.fixture(scope="module")
def robot_exe(tmp_path_factory):
  cc = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
  if cc is None:
    pytest.skip("no C compiler (cc)")
  exe = tmp_path_factory.mktemp("robot_c") / "robot"
  r = subprocess.run(
    [cc, "-O2", "-std=c99", "-Wall", "-Werror", "-o", str(exe), str(ROBOT_C), "-lm"], capture_output=True
  )
  assert r.returncode == 0, r.stderr.decode()[-2000:]
  return exe


def test_the_loop_drives_a_c_robot_and_never_answers_a_bad_packet_with_torque(robot_exe):
  """The C robot streams at 1 kHz; every 17th packet carries a rate of 1e30 rad/s. The loop opens
  a session, the robot applies its torque commands (fresh, from its peer, in order), none of them
  answering a bad packet; the run ends with the safe commands and a goodbye, which ends the robot."""
  proc = subprocess.Popen([str(robot_exe), "0", "20", "17"], stdout=subprocess.PIPE, text=True)
  try:
    port = int(proc.stdout.readline().split()[1])
    m = biped.load_model("biped.xml")
    p = walk.default_params()
    cs, _, _ = walk.start(m, p)
    link = robots.UdpRobot("127.0.0.1", port)
    try:
      rep = loop.run(link, p, cs, seconds=0.6, connect_s=5.0)
    finally:
      link.close()
    out, _ = proc.communicate(timeout=10)
  finally:
    proc.kill()
  counts = json.loads(out.strip().splitlines()[-1])
  # one session, or more where a loaded machine stalled the loop past 20 ms and it opened a new one
  assert proc.returncode == 0 and counts["goodbye"] == 1 and counts["sessions"] >= 1, counts
  assert rep["stop_reason"] is None and rep["new_inputs"] >= 100, rep  # a loaded machine makes inputs late
  assert rep["faults"].get("range_dq_R-HIP", 0) >= 3, rep["faults"]
  assert counts["torque"] >= 100 and counts["torque_on_bad"] == 0, counts
  assert counts["safe"] >= 5 + rep["faults"]["range_dq_R-HIP"]  # the safe end, and one per bad packet
  assert counts["foreign"] == 0 and counts["corrupt"] == 0
