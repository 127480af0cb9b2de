"""Robot backends: MuJoCo C in process, and a robot process over UDP."""

import socket
import time

import mujoco
import numpy as np

from mjxwalk.core import biped
from mjxwalk.hardware import protocol


class MujocoRobot:
  """The biped in MuJoCo C, in this process: each `write` applies torques and steps the physics.

  Its clock is simulation time, so a run matches the MJX rollout of the same start tick for tick.
  The loop paces it against the wall clock.
  """

  self_paced = False

  def __init__(self, qpos, qvel, model: str = biped.DEFAULT_MODEL):
    self.m = biped.load_model(model)
    self.ix = biped.Index.of(self.m)
    self.d = mujoco.MjData(self.m)
    self.d.qpos[:], self.d.qvel[:] = qpos, qvel
    mujoco.mj_forward(self.m, self.d)
    self._q, self._dq, self._touch = list(self.ix.q), list(self.ix.dq), list(self.ix.touch)
    self.legs = self.ix.legs
    self.stats = dict(rejected=0)

  def read(self, timeout: float):
    """(t, q, dq, contact) now; never late."""
    d = self.d
    return float(d.time), d.qpos[self._q].copy(), d.qvel[self._dq].copy(), d.sensordata[self._touch] > 0

  def joint_ranges(self):
    """(J, 2) each joint's range, rad (-pi, pi for a joint without one)."""
    by_q = {int(self.m.jnt_qposadr[i]): i for i in range(self.m.njnt)}
    out = []
    for a in self._q:
      i = by_q[a]
      out.append(tuple(self.m.jnt_range[i]) if self.m.jnt_limited[i] else (-np.pi, np.pi))
    return np.array(out, float)

  def write(self, tau, safe: bool = False):
    if safe:
      self.d.ctrl[:] = 0.0
    else:
      biped.set_ctrl(self.ix, self.d, tau)
    mujoco.mj_step(self.m, self.d)

  def attitude(self):
    """(torso pitch, rad; its rate, rad/s) now: an IMU's reading."""
    return self.d.qpos[self.ix.pitch], self.d.qvel[self.ix.dpitch]

  @property
  def fallen(self):
    q = self.d.qpos
    return biped.fallen(self.ix, q)

  def pose(self):
    """(hip height, pitch, x) for logs (a real robot reports none: None)."""
    return biped.hip_height(self.ix, self.d.qpos), biped.torso_pitch(self.ix, self.d.qpos), self.d.qpos[self.ix.root_x]

  def close(self):
    pass


class UdpRobot:
  """A robot process speaking the mjxwalk link (hardware/protocol.py) on UDP.

  `read` waits up to `timeout` s for the next valid sensor packet and returns None if none came;
  bad packets (size, magic, version, checksum, non-finite) and stale ones (duplicate or older
  seq) are dropped and counted in `stats`. The robot's sensor stream paces the loop.
  """

  self_paced = True
  legs = (2, 2)  # the link's layout (hardware/protocol.py): 4 joints, 2 foot switches

  def __init__(self, host: str = "127.0.0.1", port: int = 47010, bind_port: int = 0):
    self.addr = (host, port)
    self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    self.sock.bind(("127.0.0.1" if host in ("127.0.0.1", "localhost") else "0.0.0.0", bind_port))
    self.last_seq = None
    self.fallen = False
    self.stats = dict(received=0, rejected=0, stale=0, corrupt=0)
    self.connected = False
    self.sock.setblocking(False)

  def read(self, timeout: float):
    """The newest valid sensor reading, waiting up to `timeout` s for one; None if none came.

    Until the first valid packet every call says hello (a safe command), so that a robot that
    comes up later starts streaming. Packets queued behind the newest are read and dropped: the
    controller acts on the freshest data.
    """
    if not self.stats["received"]:
      try:
        self.sock.sendto(protocol.pack_command(0, time.monotonic(), np.zeros(4), safe=True), self.addr)
      except OSError:  # no route yet (the robot's network is not up): the next call tries again
        pass
      self.connected = True
    got = self._recv(timeout)
    while got is not None:
      newer = self._recv(0.0)
      if newer is None:
        break
      got = newer
    return got

  def _recv(self, timeout: float):
    """Polls (spins) for a valid packet until the deadline: a core kept busy answers in
    microseconds, while one woken from a blocking wait costs ~150 us (docs/hardware.md)."""
    deadline = time.perf_counter() + timeout
    while True:
      try:
        data, _ = self.sock.recvfrom(256)
      except (BlockingIOError, ConnectionRefusedError):  # nothing yet; refused: a hello reached no robot
        if time.perf_counter() >= deadline:
          return None
        time.sleep(0)  # yield the GIL (a simulator thread in the same process) without idling
        continue
      try:
        seq, t, q, dq, contact, flags = protocol.unpack_sensors(data)
      except protocol.PacketError:
        self.stats["rejected"] += 1
        self.stats["corrupt"] += 1
        continue
      if self.last_seq is not None and not 0 < ((seq - self.last_seq) & 0xFFFFFFFF) < 0x80000000:
        self.stats["rejected"] += 1
        self.stats["stale"] += 1
        continue
      self.last_seq = seq
      self.stats["received"] += 1
      self.fallen = bool(flags & protocol.FLAG_FALLEN)
      return t, q, dq, contact

  def write(self, tau, safe: bool = False):
    self.sock.sendto(protocol.pack_command(self.last_seq or 0, time.monotonic(), tau, safe), self.addr)

  def pose(self):
    """The link carries no pose; the robot reports a fall in its flags instead."""
    return None

  def close(self):
    self.sock.close()
