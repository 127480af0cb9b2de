"""The controller as one CPU tick on flat arrays: what the 1 kHz loop (hardware.loop) runs and what
the mid-stance section (midswing) ticks beside MuJoCo, one implementation for both."""

import jax
import jax.numpy as jnp
from jax.flatten_util import ravel_pytree

from mjxwalk.core import controller
from mjxwalk.core.controller import Sensors


def sensor_size(legs=(2, 2)) -> int:
  """The controller's input per tick for a layout (legs: joints per leg): t, q (J), dq (J),
  contact (L), torso pitch, pitch rate; 13 for the shipped biped."""
  return 1 + 2 * sum(legs) + len(legs) + 2


SENSORS = sensor_size()  # the shipped biped's


def make_step(p: controller.ControllerParams, cs: controller.ControllerState):
  """controller_step with the parameters compiled in, jitted for the CPU, on flat arrays.

  Returns (step, flat0, unravel): step(flat_state, sensors (sensor_size,) = [t, q (J), dq (J),
  contact (L), torso pitch, pitch rate]) -> (flat_state, out (2 J + L + 2,) = [tau (J), q_des (J),
  phi_ref, strike (L), heel strikes]); J joints and L legs of p.cpg.legs (4 and 2 for the shipped
  biped). One array in and out instead of the state's pytree keeps the per-tick dispatch small.
  """
  cpu = jax.devices("cpu")[0]
  p = jax.device_put(p, cpu)
  flat0, unravel = ravel_pytree(cs)
  nj, nl = sum(p.cpg.legs), len(p.cpg.legs)
  size = sensor_size(p.cpg.legs)

  def step(flat, x):
    if x.shape != (size,):  # static under jit: a caller's vector of another layout fails here, not silently
      raise ValueError(
        f"the loop's sensor vector has {size} entries (t, q {nj}, dq {nj}, contact {nl}, pitch, rate), got {x.shape}"
      )
    sens = Sensors(
      time=x[0],
      q=x[1 : 1 + nj],
      dq=x[1 + nj : 1 + 2 * nj],
      contact=x[1 + 2 * nj : 1 + 2 * nj + nl] > 0.5,
      pitch=x[size - 2],
      pitch_rate=x[size - 1],
    )
    s, tau = controller.controller_step(p, unravel(flat), sens)
    c = s.cpg
    out = jnp.concatenate([tau, s.q_des, c.phi_ref[None], c.strike.astype(tau.dtype), c.n[None].astype(tau.dtype)])
    return ravel_pytree(s)[0], out

  return jax.jit(step), jax.device_put(flat0, cpu), unravel  # runs where its committed input lives: the CPU
