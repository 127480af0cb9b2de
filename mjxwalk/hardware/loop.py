"""The 1 kHz control loop: the same `controller_step` as the MJX rollouts, jitted for the CPU."""

import dataclasses
import gc
import json
import os
import time

import jax
import numpy as np

from mjxwalk.base import files
from mjxwalk.core import controller
from mjxwalk.core.tick import SENSORS, make_step, sensor_size  # noqa: F401  (the loop's API)


@dataclasses.dataclass(frozen=True)
class Safety:
  """Safety settings.

  watchdog_s: sensor data older than this (none valid since) trips the watchdog; safe: the safe
  output, "zero" (zero torque) or "damping" (tau = -damping * dq); on_fault: "stop" ends the run
  at a watchdog trip, "recover" resumes control when valid data returns; joint_limits: (J, 2)
  rad, one (low, high) per joint, leaving them stops the run (the default: the shipped biped's;
  `for_robot` takes a robot's own joint ranges); damping: N m s/rad.
  """

  watchdog_s: float = 0.02
  safe: str = "damping"
  on_fault: str = "recover"
  joint_limits: tuple = ((-1.5, 1.5), (-0.1, 2.2), (-1.5, 1.5), (-0.1, 2.2))
  damping: float = 0.5

  def __post_init__(self):
    if self.safe not in ("zero", "damping"):
      raise ValueError(f"safe must be 'zero' or 'damping', got {self.safe!r}")
    if self.on_fault not in ("stop", "recover"):
      raise ValueError(f"on_fault must be 'stop' or 'recover', got {self.on_fault!r}")
    if not self.watchdog_s > 0:
      raise ValueError(f"watchdog_s must be > 0, got {self.watchdog_s!r}")


def for_robot(safety: Safety, ranges) -> Safety:
  """safety with a robot's own joint ranges (J, 2) as its joint limits."""
  return dataclasses.replace(safety, joint_limits=tuple((float(lo), float(hi)) for lo, hi in ranges))


class Pacer:
  """Paces ticks k = 0, 1, ... at t0 + k * period on the wall clock by spinning (sleeping lets the
  core idle, and waking costs ~150 us); a tick later than a period counts the ticks it lost and
  re-phases the clock from now."""

  def __init__(self, period: float, clock=time.perf_counter):
    self.period, self.missed, self.clock = period, 0, clock
    self.t0 = clock()

  def wait(self, k: int, spin: bool = True):
    """Waits for tick k (without spin: only measures); returns (start time, lateness), s."""
    target = self.t0 + k * self.period
    while spin and self.clock() < target:
      pass
    start = self.clock()
    late = start - target
    if late > self.period:
      self.missed += int(late // self.period)
      self.t0 += late
    return start, late


def idle(rate: float = 1000.0, seconds: float = 20.0) -> dict:
  """The pacing loop alone (no controller, no robot) for `seconds`: how late this machine lets a
  spinning 1 kHz loop be. A machine that misses ticks here misses them under any controller."""
  pacer = Pacer(1.0 / rate)
  n = int(round(seconds * rate))
  late = np.zeros(n)
  gc.collect()
  gc.disable()
  try:
    for k in range(n):
      late[k] = pacer.wait(k)[1]
  finally:
    gc.enable()
  us = late * 1e6
  return dict(
    rate_hz=rate,
    seconds=seconds,
    ticks=n,
    missed_ticks=int(pacer.missed),
    jitter_p50_us=float(np.percentile(us, 50)),
    jitter_p99_us=float(np.percentile(us, 99)),
    jitter_max_us=float(us.max()),
    ticks_late_100us=int((us > 100).sum()),
  )


def _log_fields(nj: int = 4, nl: int = 2):
  """Every tick's log for nj joints and nl legs: name, shape, dtype."""
  return (
    ("t", (), np.float64),
    ("q", (nj,), np.float32),
    ("dq", (nj,), np.float32),
    ("contact", (nl,), bool),
    ("tau", (nj,), np.float32),
    ("q_des", (nj,), np.float32),
    ("phi_ref", (), np.float32),
    ("safe", (), bool),
    ("compute_us", (), np.float32),
    ("jitter_us", (), np.float32),
    ("strike", (nl,), bool),
  )


class _Guard:
  """The safety checks of one tick: the watchdog (no valid reading for safety.watchdog_s), the
  joint limits and a fall the robot reports. check() -> (safe, stop_reason or None)."""

  def __init__(self, safety: Safety, t0: float):
    self.safety, self.lim = safety, np.asarray(safety.joint_limits, np.float64)
    self.last_good, self.tripped, self.trips = t0, False, 0

  def check(self, reading, now, robot):
    if reading is None:
      if now - self.last_good <= self.safety.watchdog_s:
        return False, None
      self.trips += not self.tripped
      self.tripped = True
      return True, "watchdog" if self.safety.on_fault == "stop" else None
    self.last_good, self.tripped = now, False
    q = reading[1]
    if np.any(q < self.lim[:, 0]) or np.any(q > self.lim[:, 1]):
      return True, "joint_limit"
    if robot.fallen:
      return True, "fall"
    return False, None


def _log_tick(log, k, reading, tau, safe, out, compute_s, late_s):
  """Tick k's row of the log: the reading (if any), the torques, the controller's outputs, timing."""
  if reading is not None:
    log["t"][k], log["q"][k], log["dq"][k], log["contact"][k] = reading
  log["tau"][k], log["safe"][k] = tau, safe
  nj, nl = log["q"].shape[1], log["strike"].shape[1]
  log["q_des"][k], log["phi_ref"][k] = out[nj : 2 * nj], out[2 * nj]
  log["strike"][k] = out[2 * nj + 1 : 2 * nj + 1 + nl] > 0.5
  log["compute_us"][k] = compute_s * 1e6
  log["jitter_us"][k] = late_s * 1e6


def _safe_torque(safety: Safety, reading, tau_max):
  """The safe output: zero torque, or damping against the last joint rates read."""
  if safety.safe == "zero":
    return np.zeros_like(tau_max)
  dq = reading[2] if reading is not None else np.zeros_like(tau_max)
  return np.clip(-safety.damping * np.asarray(dq), -tau_max, tau_max)


def _report(robot, rate, seconds, ticks, steps, stop_reason, trips, log, compute, jitter, missed) -> dict:
  c_us, j_us = np.array(compute) * 1e6, np.array(jitter) * 1e6
  pct = lambda a, q: float(np.percentile(a, q)) if a.size else float("nan")
  return dict(
    backend=type(robot).__name__,
    rate_hz=rate,
    seconds=seconds,
    ticks=ticks,
    steps=steps,
    fell=stop_reason == "fall",
    stop_reason=stop_reason,
    watchdog_trips=trips,
    safe_ticks=int(log["safe"].sum()),
    tick_p50_us=pct(c_us, 50),
    tick_p99_us=pct(c_us, 99),
    tick_max_us=pct(c_us, 100),
    jitter_p50_us=float(np.percentile(j_us, 50)),
    jitter_p99_us=float(np.percentile(j_us, 99)),
    jitter_max_us=float(j_us.max()),
    missed_ticks=int(missed),
    link=dict(getattr(robot, "stats", {})),
  )


class LinkError(RuntimeError):
  """No valid reading came from the robot before the loop's connect timeout."""


def _first_reading(robot, connect_s: float, on_wait):
  """The robot's first valid reading, waited for up to connect_s (None if none came)."""
  t0 = time.perf_counter()
  while (left := connect_s - (time.perf_counter() - t0)) > 0:
    reading = robot.read(timeout=min(1.0, left))
    if reading is not None:
      return reading
    if on_wait is not None and time.perf_counter() - t0 < connect_s:
      on_wait(time.perf_counter() - t0)
  return None


def run(
  robot,
  p: controller.ControllerParams,
  cs: controller.ControllerState,
  rate: float = 1000.0,
  seconds: float = 20.0,
  safety: Safety = Safety(),
  log_path: str = None,
  realtime: bool = True,
  connect_s: float = 1.0,
  on_wait=None,
) -> dict:
  """Runs the loop for `seconds` (ticks = rate * seconds) and returns its report.

  Each tick: read the sensors (waiting at most the watchdog for a self-paced robot), call the
  jitted controller, clamp, write the torques. Without fresh data past the watchdog, or beyond a
  joint limit, or after a fall, the robot gets the safe output. Ctrl-C stops with a safe command.
  Before the first tick it waits up to connect_s for the robot's first valid reading, calling
  on_wait(seconds waited) once a second meanwhile; LinkError past it.
  """
  attitude = getattr(robot, "attitude", None)  # (torso pitch, rate): what posture feedback reads
  if p.posture and attitude is None:
    raise LinkError(
      f"{type(robot).__name__} reports no torso pitch, and this robot's controller holds its posture on it "
      "(its card's [posture]); the UDP link carries none yet: run it against MuJoCo C (hw --backend mujoco)"
    )
  nj, nl = sum(p.cpg.legs), len(p.cpg.legs)
  if len(safety.joint_limits) != nj:
    raise ValueError(f"safety.joint_limits gives {len(safety.joint_limits)} joints' limits; this robot has {nj} joints")
  legs = tuple(getattr(robot, "legs", p.cpg.legs))  # the layout the robot's link carries
  if legs != tuple(p.cpg.legs):
    raise LinkError(
      f"{type(robot).__name__} carries joints per leg {legs}, and this robot's controller has {tuple(p.cpg.legs)} "
      "(its card's legs); the UDP link carries the shipped biped's layout only: "
      "run it against MuJoCo C (hw --backend mujoco)"
    )
  step, flat, unravel = make_step(p, cs)
  tau_max = np.asarray(p.tau_max, np.float64)
  period, n = 1.0 / rate, int(round(seconds * rate))
  x = np.zeros(sensor_size(p.cpg.legs), np.float32)  # the controller's input
  for _ in range(3):  # compile and warm up before the robot is contacted: no compile in the loop
    jax.block_until_ready(step(flat, x))
  out, compute, jitter, stop_reason = np.zeros(2 * nj + nl + 2), [], [], None
  log = {k: np.zeros((n,) + sh, dt) for k, sh, dt in _log_fields(nj, nl)}
  gc.collect()
  gc.disable()  # no collector pauses inside the loop
  reading = _first_reading(robot, connect_s, on_wait)
  if reading is None:
    gc.enable()
    raise LinkError(f"no sensor data from the robot within {connect_s:g} s (--connect-s to wait longer)")
  pacer = Pacer(period)
  guard, prev_start, k = _Guard(safety, pacer.t0), pacer.t0, 0
  try:
    for k in range(n):
      if robot.self_paced:  # paced by the robot's packets: jitter is the arrival interval's error
        start = time.perf_counter()
        late = (start - prev_start - period) if k > 0 else 0.0
      else:
        start, late = pacer.wait(k, spin=realtime)
      prev_start = start
      jitter.append(late)
      if k > 0:
        reading = robot.read(timeout=safety.watchdog_s if robot.self_paced else 0.0)
      safe, stop_reason = guard.check(reading, time.perf_counter(), robot)
      if not safe:
        tc = time.perf_counter()
        x[0], x[1 : 1 + nj], x[1 + nj : 1 + 2 * nj], x[1 + 2 * nj : 1 + 2 * nj + nl] = reading
        if p.posture:
          x[-2:] = attitude()
        flat, out_j = step(flat, x)
        out = np.asarray(out_j)
        tau = np.clip(out[:nj].astype(np.float64), -tau_max, tau_max)
        compute.append(time.perf_counter() - tc)
      else:
        tau = _safe_torque(safety, reading, tau_max)
      robot.write(tau, safe=safe)
      _log_tick(log, k, reading, tau, safe, out, compute[-1] if not safe and compute else np.nan, late)
      if stop_reason:
        break
  except KeyboardInterrupt:
    stop_reason = "interrupted"
    robot.write(np.zeros(nj), safe=True)
  gc.enable()
  ticks = k + 1
  log = {key: v[:ticks] for key, v in log.items()}
  steps = int(np.asarray(unravel(flat).cpg.n))
  report = _report(robot, rate, seconds, ticks, steps, stop_reason, guard.trips, log, compute, jitter, pacer.missed)
  if log_path:
    os.makedirs(os.path.dirname(os.path.abspath(log_path)) or ".", exist_ok=True)
    with files.atomic_path(log_path) as tmp:
      np.savez(tmp, report=np.array(json.dumps(report)), **log)
  return report
