"""`mjxwalk robot-sim`: the biped simulated with MuJoCo C at 1 kHz behind the UDP robot link.

Each tick it sends a sensor packet to the client (the address of the first command packet it
got), collects commands until the tick's deadline, applies the newest valid one (clamped to the
torque limits), and steps the physics. No valid command for `watchdog_s` means zero torque.
"""

import socket
import time

import mujoco
import numpy as np

from mjxwalk.core import biped
from mjxwalk.hardware import protocol


def serve(
  port: int = 47010,
  host: str = "127.0.0.1",
  rate: float = 1000.0,
  seconds: float = None,
  watchdog_s: float = 0.05,
  qpos=None,
  qvel=None,
  model: str = biped.DEFAULT_MODEL,
  realtime: bool = True,
  wait_s: float = 30.0,
  faults=None,
  on_bind=None,
):
  """Serves until `seconds` of robot time pass (None: forever) or Ctrl-C. Returns its stats.

  faults: optional callable(seq, packet bytes) -> list of datagrams to send instead (tests use it
  to drop, delay, duplicate, reorder and corrupt packets). on_bind: called with the bound
  (host, port) once the socket listens. realtime=False runs in lockstep: each tick waits (up to
  50 ms) for the command answering its sensor packet instead of for the wall clock.
  """
  m = biped.load_model(model)
  ix = biped.Index.of(m)
  d = mujoco.MjData(m)
  if qpos is not None:
    d.qpos[:], d.qvel[:] = qpos, qvel
  mujoco.mj_forward(m, d)
  sock, client = _wait_for_client(host, port, wait_s, on_bind)
  stats = dict(ticks=0, commands=0, rejected=0, watchdog_ticks=0, fell=False)
  tau_max = np.array(ix.tau_max)
  q_i, dq_i, touch = list(ix.q), list(ix.dq), list(ix.touch)
  cmd = dict(tau=np.zeros(4), t=time.perf_counter())  # the newest valid command and when it came
  period, t0, seq = 1.0 / rate, time.perf_counter(), 0
  try:
    while seconds is None or d.time < seconds:
      fallen = biped.fallen(ix, d.qpos)
      stats["fell"] |= fallen
      flags = protocol.FLAG_FALLEN if fallen else 0
      pkt = protocol.pack_sensors(seq, d.time, d.qpos[q_i], d.qvel[dq_i], d.sensordata[touch] > 0, flags)
      outs = faults(seq, pkt) if faults else [pkt]
      for out in outs:
        sock.sendto(out, client)
      # realtime: collect commands until the tick's wall-clock deadline; lockstep: wait (at most
      # 50 ms) for the answer to this tick's packet, if it was sent at all.
      deadline = t0 + (seq + 1) * period if realtime else time.perf_counter() + (0.05 if pkt in outs else 0.0)
      _collect_commands(sock, deadline, None if realtime else seq, tau_max, cmd, stats)
      tau = cmd["tau"]
      if time.perf_counter() - cmd["t"] > watchdog_s:
        tau = np.zeros(4)
        stats["watchdog_ticks"] += 1
      biped.set_ctrl(ix, d, tau)
      mujoco.mj_step(m, d)
      seq += 1
      stats["ticks"] = seq
  except KeyboardInterrupt:
    pass
  finally:
    sock.close()
  stats["x"] = float(d.qpos[ix.root_x])
  return stats


def _wait_for_client(host, port, wait_s, on_bind):
  """(socket, client address): bound to (host, port), after the first command packet (hello)."""
  sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
  sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
  sock.bind((host, port))
  if on_bind:
    on_bind(sock.getsockname())
  sock.settimeout(wait_s)
  try:
    _, client = sock.recvfrom(256)  # hello: any command packet
  except TimeoutError:
    sock.close()
    raise RuntimeError(f"robot-sim: no client within {wait_s} s") from None
  return sock, client


def _collect_commands(sock, deadline, answer_to, tau_max, cmd, stats):
  """Reads command packets until the deadline, keeping the newest valid one in cmd (safe: zero
  torque; else clamped to tau_max); stops early at the answer to sensor packet answer_to."""
  while True:
    left = deadline - time.perf_counter()
    if left <= 0:
      return
    sock.settimeout(left)
    try:
      data, _ = sock.recvfrom(256)
    except (TimeoutError, BlockingIOError):
      return
    try:
      cseq, _, ctau, safe = protocol.unpack_command(data)
    except protocol.PacketError:
      stats["rejected"] += 1
      continue
    stats["commands"] += 1
    cmd["tau"], cmd["t"] = (np.zeros(4) if safe else np.clip(ctau, -tau_max, tau_max)), time.perf_counter()
    if answer_to is not None and cseq == answer_to:
      return
