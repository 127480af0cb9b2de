"""Walking the biped once: set-up, MJX rollout and the gait metrics; recording the demonstration."""

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.base.constants import TWO_PI, strike_capacity
from mjxwalk.core import biped, cpg, rollout
from mjxwalk.robot import gait
from mjxwalk.robot import ground as ground_mod
from mjxwalk.robot.gait import default_params, model_params, start  # noqa: F401  (re-exported: a walk's set-up)


@dataclasses.dataclass(frozen=True)
class WalkResult:
  """Gait metrics of one walk and its trace (numpy, host side)."""

  steps: int
  fell: bool
  fall_time: float
  fall_cause: str
  period_s: float
  speed_mps: float
  omega_hat: float
  distance_m: float
  strike_t: np.ndarray
  strike_leg: np.ndarray
  trace: dict

  def metrics(self) -> dict:
    """The JSON-able numbers."""
    return dict(
      steps=self.steps,
      fell=self.fell,
      fall_time_s=self.fall_time if self.fell else None,
      fall_cause=self.fall_cause,
      period_s=self.period_s,
      speed_mps=self.speed_mps,
      omega_hat=self.omega_hat,
      distance_m=self.distance_m,
    )


def gait_metrics(strike_t, strike_x):
  """(period_s, speed_mps) over the second half of the strikes: median step time, mean speed."""
  ok = np.isfinite(strike_t)
  t, x = strike_t[ok], strike_x[ok]
  if t.size < 4:
    return float("nan"), float("nan")
  half = t.size // 2
  period = float(np.median(np.diff(t[half:])))
  speed = float((x[-1] - x[half]) / (t[-1] - t[half]))
  return period, speed


def summarize(sm: rollout.Summary, trace=None) -> WalkResult:
  """Host-side WalkResult from a device Summary."""
  sm = jax.device_get(sm)
  period, speed = gait_metrics(np.asarray(sm.strike_t), np.asarray(sm.strike_x))
  n = int(sm.steps)
  return WalkResult(
    steps=n,
    fell=bool(sm.fell),
    fall_time=float(sm.fall_time),
    fall_cause=biped.FALL_CAUSES[int(sm.fall_cause)],
    period_s=period,
    speed_mps=speed,
    omega_hat=float(sm.omega_hat),
    distance_m=float(sm.x),
    strike_t=np.asarray(sm.strike_t)[:n],
    strike_leg=np.asarray(sm.strike_leg)[:n],
    trace=None if trace is None else {k: np.asarray(v) for k, v in jax.device_get(trace).items()},
  )


def walk(
  seconds: float = 20.0,
  generator: str = "dmp",
  weights=None,
  vx: float = 0.4,
  push: rollout.Push = None,
  trace_every: int = 10,
  ground: str = "flat",
  slope_deg: float = 0.0,
  model: str = biped.DEFAULT_MODEL,
  **cpg_changes,
) -> WalkResult:
  """Walks from the default start for `seconds` in MJX (on `ground`, see mjxwalk.robot.ground; model: a
  shipped MJCF, spec.MODELS) and returns the metrics and trace."""
  m = ground_mod.load(ground, slope_deg, name=model)
  ix = biped.Index.of(m)
  p = gait.model_params(m, model, generator, weights, **cpg_changes)
  cs, qpos, qvel = start(m, p, vx)
  mx, dx = rollout.put(m, qpos, qvel)
  every = max(1, trace_every)
  n = int(round(seconds / m.opt.timestep / every)) * every
  sm, _, _, tr = rollout.rollout(
    mx,
    ix,
    p,
    cs,
    dx,
    push or rollout.no_push(),
    n_steps=n,
    max_strikes=strike_capacity(seconds),
    trace_every=trace_every,
  )
  return summarize(sm, tr)


def push_time(phase: float, settle_s: float = 10.0, model: str = biped.DEFAULT_MODEL, **cpg_changes) -> float:
  """When phi_ref first advances across `phase` (not jumped over) after settle_s of walking, s.

  The sweep's own snapshot rule (`gait.settle`), so a response push starts where the sweep's
  case at that phase starts; raises ValueError if the robot fell or the phase is not visited.
  """
  m = biped.load_model(model)
  ix = biped.Index.of(m)
  p = gait.model_params(m, model, **cpg_changes)
  cs, qpos, qvel = start(m, p)
  mx, dx = rollout.put(m, qpos, qvel)
  ok, _, snap_d, visited, _, sm = gait.settle(
    mx,
    ix,
    p,
    cs,
    dx,
    jnp.array([phase], float),
    int(round(settle_s / m.opt.timestep)),
    int(round(gait.SNAPSHOT_WINDOW_S / m.opt.timestep)),
  )
  if not bool(ok):
    raise ValueError(f"the robot fell at {float(sm.fall_time):.2f} s before settling")
  if not bool(visited[0]):
    raise ValueError(f"phase {phase:g} rad is not visited by steady walking (phi_ref jumps over it)")
  return float(snap_d.time[0])


def record_demo(
  seconds: float = 20.0,
  settle: float = 8.0,
  dt: float = 0.001,
  source: str = "q_des",
  phase0: float = 0.0,
  model: str = biped.DEFAULT_MODEL,
):
  """Walks the pattern controller in MJX and returns one steady stride against the CPG's phase.

  From `settle` s on, the recorded joint angles (source "q": measured; "q_des": commanded) are
  binned against each joint's own limb phase less its offset (limb phases never jump; the right
  leg's run pi ahead) and averaged, giving one
  period on a uniform phase grid that starts at phase0. It is laid out in time at the mean
  stride frequency, so row k is phase phase0 + omega k dt: a CSV `learn` reads with phase0.
  Returns (t, q, info).
  """
  r = walk(seconds, generator="pattern", trace_every=1, model=model)
  legs = biped.robot_legs(biped.robot_facts(biped.load_model(model)))
  if r.fell:
    raise RuntimeError(f"the demonstration controller fell at {r.fall_time:.2f} s ({r.fall_cause})")
  tr = r.trace
  keep = tr["t"] >= settle
  qq = tr[source][keep]
  phis = np.unwrap(tr["phi"][keep], axis=0) - cpg.limb_offset(legs)  # each joint by its own oscillator
  phis += TWO_PI * np.round((phis[:1, :1] - phis[:1]) / (TWO_PI))  # same branch as joint 0
  phi = phis[:, 0]
  lefts = r.strike_t[(r.strike_leg == biped.LEFT) & (r.strike_t >= settle)]
  stride = float(np.mean(np.diff(lefts)))
  n = int(round(stride / dt))
  grid = phase0 + np.arange(n) * (TWO_PI / n)
  k0 = np.ceil((phi[0] - phase0) / (TWO_PI))
  k1 = np.floor((phi[-1] - phase0) / (TWO_PI)) - 1
  cycles = [
    np.stack([np.interp(grid + TWO_PI * k, phis[:, j], qq[:, j]) for j in range(qq.shape[1])], 1)
    for k in np.arange(k0, k1 + 1)
  ]
  q = np.mean(cycles, axis=0)
  info = dict(
    cycles=len(cycles),
    stride_s=stride,
    step_s=float(r.period_s),
    speed_mps=float(r.speed_mps),
    source=source,
    phase0=phase0,
  )
  return np.arange(n) * dt, q, info
