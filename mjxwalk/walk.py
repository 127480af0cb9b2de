"""Walking the biped once: set-up, MJX rollout and the gait metrics (used by the CLI and demo)."""

import dataclasses

import jax
import numpy as np

from mjxwalk import biped, controller, demo, rollout

PAPER = dict(period_s=0.37, speed_mps=0.51)  # paper Sec. V (robot); DESIGN.md's pattern: 0.372 s, 0.52 m/s


def default_params(generator: str = "dmp", weights=None, **cpg_changes) -> controller.ControllerParams:
  """Controller parameters: the shipped (or given) DMP weights, default gains and CPG settings."""
  dmp_params = demo.load_weights(weights) if generator == "dmp" else None
  return controller.make_params(dmp_params, generator=generator, **cpg_changes)


START_PHASE = 0.8  # rad: where phi_ref is just after a left heel strike with the paper's alpha


def start(m, p: controller.ControllerParams, vx: float = 0.4, phi_ref: float = START_PHASE):
  """(ControllerState, qpos, qvel): the generator's posture at phi_ref, on the left sole.

  The same start for every parameter set (alpha included), so that a study compares the gaits
  the parameters lead to, not how well each one's own first posture happens to balance."""
  phi = phi_ref
  cs = controller.init_state(p, phi)
  qpos, qvel = biped.start_state(m, np.asarray(cs.q_des), vx)
  return cs, qpos, qvel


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
    return dict(steps=self.steps, fell=self.fell, fall_time_s=self.fall_time if self.fell else None,
                fall_cause=self.fall_cause, period_s=self.period_s, speed_mps=self.speed_mps,
                omega_hat=self.omega_hat, distance_m=self.distance_m)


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
  return WalkResult(steps=n, fell=bool(sm.fell), fall_time=float(sm.fall_time),
                    fall_cause=biped.FALL_CAUSES[int(sm.fall_cause)], period_s=period, speed_mps=speed,
                    omega_hat=float(sm.omega_hat), distance_m=float(sm.x),
                    strike_t=np.asarray(sm.strike_t)[:n], strike_leg=np.asarray(sm.strike_leg)[:n],
                    trace=None if trace is None else {k: np.asarray(v) for k, v in jax.device_get(trace).items()})


def walk(seconds: float = 20.0, generator: str = "dmp", weights=None, vx: float = 0.4,
         push: rollout.Push = None, trace_every: int = 10, ground: str = "flat", slope_deg: float = 0.0,
         **cpg_changes) -> WalkResult:
  """Walks from the default start for `seconds` in MJX (on `ground`, see mjxwalk.ground) and returns
  the metrics and trace."""
  from mjxwalk import ground as ground_mod
  m = ground_mod.load(ground, slope_deg)
  ix = biped.Index.of(m)
  p = default_params(generator, weights, **cpg_changes)
  cs, qpos, qvel = start(m, p, vx)
  mx, dx = rollout.put(m, qpos, qvel)
  every = max(1, trace_every)
  n = int(round(seconds / m.opt.timestep / every)) * every
  sm, _, _, tr = rollout.rollout(mx, ix, p, cs, dx, push or rollout.no_push(), n_steps=n,
                                 max_strikes=int(seconds / 0.15) + 8, trace_every=trace_every)
  return summarize(sm, tr)


def push_time(phase: float, settle_s: float = 10.0, **cpg_changes) -> float:
  """When phi_ref first advances across `phase` (not jumped over) after settle_s of walking, s.

  The sweep's own snapshot rule (`sweep.settle`), so a response push starts where the sweep's
  case at that phase starts; raises ValueError if the robot fell or the phase is not visited.
  """
  import jax.numpy as jnp
  from mjxwalk import sweep  # the sweep engine builds on this module; imported here, not at the top
  m = biped.load_model()
  ix = biped.Index.of(m)
  p = default_params(**cpg_changes)
  cs, qpos, qvel = start(m, p)
  mx, dx = rollout.put(m, qpos, qvel)
  ok, _, snap_d, visited, _, sm = sweep.settle(mx, ix, p, cs, dx, jnp.array([phase], float),
                                            int(round(settle_s / m.opt.timestep)), 1300)
  if not bool(ok):
    raise ValueError(f"the robot fell at {float(sm.fall_time):.2f} s before settling")
  if not bool(visited[0]):
    raise ValueError(f"phase {phase:g} rad is not visited by steady walking (phi_ref jumps over it)")
  return float(snap_d.time[0])
