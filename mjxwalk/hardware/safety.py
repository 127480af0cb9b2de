"""The link's safety, checked before any torque: the settings (watchdog, safe output, fault policy,
joint limits, range bounds), each tick's guard (the watchdog, range checks, robot time, the robot's
safe-mode flag) with its named, counted faults, the safe output, and the exit code of each way a
run ends (docs/hardware.md)."""

import dataclasses

import numpy as np

JOINTS = ("L-HIP", "L-KNEE", "R-HIP", "R-KNEE")  # the shipped layout's joint names, for fault names
# The exit code of `mjxwalk hw` for each way a run ends (docs/hardware.md); 128 + the signal for an
# interrupted run, 1 for a robot that never answered, 2 for a usage error.
EXIT_CODES = dict(time=0, fall=3, joint_limit=4, watchdog=5, stale=5, range=6, link_lost=7)


@dataclasses.dataclass(frozen=True)
class Safety:
  """Safety settings.

  watchdog_s: sensor data older than this (none valid since) trips the watchdog; safe: the safe
  output, "zero" (zero torque) or "damping" (tau = -damping * dq); on_fault: "stop" ends the run
  at a watchdog trip, "recover" resumes control when valid data returns; joint_limits: (J, 2)
  rad, one (low, high) per joint, leaving them stops the run (the default: the shipped biped's;
  `for_robot` takes a robot's own joint ranges); damping: N m s/rad.
  Range checks: a joint angle beyond its limit by more than angle_margin (rad), or a joint rate
  beyond max_rate (rad/s), is not a reading a sensor can give: a range fault, the safe output.
  give_up_s: a fault (or the watchdog) lasting this long ends a run with on_fault "recover" too.
  """

  watchdog_s: float = 0.02
  safe: str = "damping"
  on_fault: str = "recover"
  joint_limits: tuple = ((-1.5, 1.5), (-0.1, 2.2), (-1.5, 1.5), (-0.1, 2.2))
  damping: float = 0.5
  angle_margin: float = 0.5
  max_rate: float = 30.0
  give_up_s: float = 1.0

  def __post_init__(self):
    if self.safe not in ("zero", "damping"):
      raise ValueError(f"safe must be 'zero' or 'damping', got {self.safe!r}")
    if self.on_fault not in ("stop", "recover"):
      raise ValueError(f"on_fault must be 'stop' or 'recover', got {self.on_fault!r}")
    for name in ("watchdog_s", "max_rate", "give_up_s"):
      if not getattr(self, name) > 0:
        raise ValueError(f"{name} must be > 0, got {getattr(self, name)!r}")
    if not self.angle_margin >= 0:
      raise ValueError(f"angle_margin must be >= 0, got {self.angle_margin!r}")


def for_robot(safety: Safety, ranges) -> Safety:
  """safety with a robot's own joint ranges (J, 2) as its joint limits."""
  return dataclasses.replace(safety, joint_limits=tuple((float(lo), float(hi)) for lo, hi in ranges))


def fault_kind(name: str) -> str:
  """The stop reason of a fault's name: range_* and robot_time_* are "range"; stale and
  ack_unknown "stale"; else the name itself (watchdog)."""
  if name.startswith(("range_", "robot_time_")):
    return "range"
  if name in ("stale", "ack_unknown"):
    return "stale"
  return name


class _Guard:
  """The safety checks of one tick, before any torque: the watchdog (no valid reading for
  safety.watchdog_s), the link's own faults (robot time, freshness), the range checks, the robot's
  safe mode, the joint limits and a fall. check(new reading or None, now) -> (mode, stop reason
  or None, reading to act on): mode 0 control, 1 safe output (a fault), 2 safe output (the robot's
  safe mode)."""

  def __init__(self, safety: Safety, t0: float, nj: int):
    self.safety, self.lim = safety, np.asarray(safety.joint_limits, np.float64)
    self.names = JOINTS if nj == 4 else tuple(f"joint{i}" for i in range(nj))
    self.last, self.last_at, self.last_fault, self.last_t = None, t0, None, None
    self.fault, self.fault_since, self.detail = None, None, None
    self.trips, self.faults, self.fault_ticks, self.held, self.robot_safe_ticks = 0, {}, {}, 0, 0

  def range_fault(self, r):
    """The name of the first check reading r fails (None: it passes), and a line saying why."""
    if r.fault:
      return r.fault, f"{r.fault} (the link's check of robot time and freshness)"
    s = self.safety
    for i, (v, (lo, hi)) in enumerate(zip(np.asarray(r.q, np.float64), self.lim, strict=True)):
      if not lo - s.angle_margin <= v <= hi + s.angle_margin:
        why = f"{self.names[i]} angle {v:.6g} rad outside [{lo:g}, {hi:g}] +- {s.angle_margin:g}"
        return f"range_q_{self.names[i]}", why
    for i, v in enumerate(np.asarray(r.dq, np.float64)):
      if not abs(v) <= s.max_rate:
        return f"range_dq_{self.names[i]}", f"{self.names[i]} rate {v:.6g} rad/s beyond +-{s.max_rate:g}"
    if not np.isfinite(r.t) or (self.last_t is not None and r.t <= self.last_t):
      return "robot_time_not_increasing", f"time {r.t!r} after {self.last_t!r}"
    return None, None

  def _count(self, name, now, why):
    if self.fault != name:
      self.faults[name] = self.faults.get(name, 0) + 1
      self.fault, self.fault_since, self.detail = name, now, why
    self.fault_ticks[name] = self.fault_ticks.get(name, 0) + 1

  def check(self, new, now):
    s = self.safety
    if new is not None:
      self.last, self.last_at = new, now
      self.last_fault = self.range_fault(new)
      if self.last_fault[0] is None:
        self.last_t = new.t
    elif self.last is not None and now - self.last_at <= s.watchdog_s:
      self.held += 1
    if self.last is None or now - self.last_at > s.watchdog_s:
      name, why = "watchdog", f"no valid sensor reading for {1e3 * (now - self.last_at):.0f} ms"
      self.trips += self.fault != "watchdog"
    else:
      name, why = self.last_fault
    if name is not None:
      self._count(name, now, why)
      if s.on_fault == "stop":
        return 1, fault_kind(name), self.last
      if now - self.fault_since > s.give_up_s:
        self.detail = f"{why}, for over {s.give_up_s:g} s"
        return 1, "link_lost" if name == "watchdog" else fault_kind(name), self.last
      return 1, None, self.last
    self.fault = None
    r = self.last
    q = np.asarray(r.q)
    out = np.flatnonzero((q < self.lim[:, 0]) | (q > self.lim[:, 1]))
    if out.size:
      i = int(out[0])
      self.detail = f"{self.names[i]} at {q[i]:.4g} rad, its limits [{self.lim[i, 0]:g}, {self.lim[i, 1]:g}]"
      return 1, "joint_limit", r
    if r.fallen:
      self.detail = "the robot reports a fall"
      return 1, "fall", r
    if r.safe_mode:
      self.robot_safe_ticks += 1
      return 2, None, r
    return 0, None, r


def _safe_torque(safety: Safety, reading, tau_max):
  """The safe output: zero torque, or damping against the last in-range joint rates (zero after a
  range fault: a rate that failed its check moves no joint)."""
  if safety.safe == "zero" or reading is None:
    return np.zeros_like(tau_max)
  return np.clip(-safety.damping * np.asarray(reading.dq, np.float64), -tau_max, tau_max)
