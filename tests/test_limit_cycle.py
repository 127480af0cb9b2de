"""The limit-cycle tools' pure parts against known answers: heel-strike schedule shifts, the gait
sensitivity norm, tolerances from outcomes, the section state's layout, the resetting-curve search
and its resume; and the commands' usage errors."""

import numpy as np
import pytest

from mjxwalk.cli import main
from mjxwalk.core import biped
from mjxwalk.cycle import phase_response, reset_design, stability
from mjxwalk.robot import gait


def test_schedule_shift_recovers_a_known_delay():
  stride = 0.8
  ref = np.arange(40) * stride / 2
  legs = np.arange(40) % 2
  pushed = ref + 0.05  # every strike 50 ms late
  shift, drift = phase_response.schedule_shift(pushed, legs, ref, legs, stride)
  assert shift == pytest.approx(0.05, abs=1e-9) and drift == pytest.approx(0.0, abs=1e-9)
  # a lost step (the legs swap): the shift is read against the same leg, half a stride away
  shift, _ = phase_response.schedule_shift(ref[1:] + 0.02, legs[:-1], ref, legs, stride)
  assert shift == pytest.approx(stride / 2 + 0.02 - stride, abs=1e-9)
  assert np.isnan(phase_response.schedule_shift(ref[:3], legs[:3], ref, legs, stride)[0])


def test_sensitivity_norm_of_a_known_deviation():
  t = np.arange(20) * 0.4
  x = np.arange(20) * 0.2
  t2 = t.copy()
  t2[5:] += 0.04  # one step 10 % longer, then back to the steady steps
  g = phase_response.sensitivity(t2, x, t_push=1.0, step_s=0.4, step_m=0.2, impulse=0.5)
  assert g == pytest.approx(0.1 / 0.5, rel=1e-6)


def test_paired_sensitivity_cancels_the_gaits_own_jitter():
  """A gait whose steps jitter by +-5 ms: against the steady median every step's jitter counts as
  response, against the paired unpushed run (the same jitter, tick for tick) only the push's own
  deviation does, here one step 10 % longer; a response linear in the push has that per unit
  impulse as its small-impulse slope, with a larger push's nonlinear part left out."""
  rng = np.random.default_rng(0)
  steps = 0.4 + rng.choice([-0.005, 0.0, 0.005], 20)
  t_ref = np.concatenate([[0.0], np.cumsum(steps)])
  x = np.arange(21) * 0.2
  t = t_ref.copy()
  t[5:] += 0.04
  paired = phase_response.paired_sensitivity(t, x, t_ref, x, 1.0, 0.4, 0.2, 0.5)
  assert paired == pytest.approx(0.1 / 0.5, rel=1e-9)
  # unpushed, the median reference still sees the jitter (a floor under every GSN); the pair none
  assert phase_response.sensitivity(t_ref, x, 1.0, 0.4, 0.2, 0.5) > 0.05
  assert phase_response.paired_sensitivity(t_ref, x, t_ref, x, 1.0, 0.4, 0.2, 0.5) == 0.0
  assert np.isnan(phase_response.paired_sensitivity(t, x, t_ref, x, 99.0, 0.4, 0.2, 0.5))
  impulses = np.array([-0.2, -0.1, 0.1, 0.2, 0.8])
  norms = np.array([0.3, 0.3, 0.3, 0.3, 5.0])  # per unit impulse: linear up to 0.2 N s, then not
  assert phase_response.small_impulse_slope(impulses, norms, 0.2) == pytest.approx(0.3)
  assert np.isnan(phase_response.small_impulse_slope(impulses, np.full(5, np.nan), 0.2))


def test_tolerances_are_the_forces_before_the_first_fall():
  fell = np.array([[False, False, True, False], [True, True, True, True], [False, False, False, False]])
  np.testing.assert_allclose(reset_design.tolerances(fell, [1.0, 2.0, 3.0, 4.0]), [2.0, 0.0, 4.0])


def test_held_out_protocol_lies_between_the_searched_one():
  proto = reset_design.Protocol()
  check = reset_design.held_out(proto)
  assert not set(np.round(check.phases, 6)) & set(np.round(proto.phases, 6))
  assert set(proto.forward) < set(check.forward) and len(check.forward) == 2 * len(proto.forward) - 1


@pytest.mark.parametrize("with_frequency", [False, True])
def test_section_state_round_trips(with_frequency):
  m = biped.load_model()
  ix = biped.Index.of(m)
  p = gait.default_params()
  cs, qpos, qvel = gait.start(m, p)
  from mjxwalk.core import rollout

  d = rollout.put_data(m, qpos, qvel)
  lay = stability.layout(m, ix, with_frequency)
  x = stability.get_state(lay, (cs, d))
  assert x.shape == (len(lay.names),) and len(lay.names) == m.nq - 1 + m.nv + 21 + with_frequency
  y = x + 0.01 * np.arange(x.size)
  cs2, d2 = stability.set_state(lay, (cs, d), y)
  np.testing.assert_allclose(np.asarray(stability.get_state(lay, (cs2, d2))), np.asarray(y), rtol=1e-6)
  assert float(d2.qpos[ix.root_x]) == float(d.qpos[ix.root_x])  # the forward position is not state


def _quadratic(target):
  def ev(genes):
    s = -np.sum((genes - target) ** 2, axis=1)
    return dict(score=s, mean_forward=np.exp(s), mean_backward=np.exp(s))

  return ev


def test_search_improves_and_resumes_exactly():
  target = np.linspace(-0.3, 0.3, reset_design.N_GENES)
  ev = _quadratic(target)
  full = reset_design.search(12, 8, seed=3, evaluate_fn=ev)
  first = lambda rows, g: max(r["score"] for r in rows if r["gen"] == g)
  assert first(full, 11) > first(full, 0)
  part = reset_design.search(5, 8, seed=3, evaluate_fn=ev)
  calls = []
  resumed = reset_design.search(12, 8, seed=3, done=part, evaluate_fn=lambda g: calls.append(1) or ev(g))
  assert len(calls) == 7  # the five stored generations are replayed, not evaluated
  key = lambda r: (r["gen"], r["index"])
  for a, b in zip(sorted(full, key=key), sorted(resumed, key=key)):
    np.testing.assert_allclose(a["genes"], b["genes"], rtol=1e-6)


@pytest.mark.parametrize(
  "argv",
  [
    ["stability", "--param", "K0=99", "--out", "x"],
    ["stability", "--param", "alpha", "--out", "x"],
    ["basins", "--axes", "vx,nope", "--out", "x"],
    ["prc", "--forces", "1,zwei", "--out", "x"],
    ["design-reset", "--population", "2", "--out", "x"],
    ["stability-map", "--K0", "", "--out", "x"],
  ],
)
def test_usage_errors_exit_2(argv, capsys):
  with pytest.raises(SystemExit) as e:
    main(argv)
  assert e.value.code == 2
  assert "error" in capsys.readouterr().err


@pytest.mark.slow
def test_biped_return_map_batch_equals_loop_and_reset_contracts():
  """The biped's return map vmapped gives what it gives one start at a time, and with reset its
  multipliers lie inside the unit circle and match the measured decay of push transients."""
  import jax

  from mjxwalk.core import rollout

  m = biped.load_model()
  ix = biped.Index.of(m)
  mx = rollout.put_model(m)
  p = gait.default_params()
  carry, fell = stability.settled_section(m, mx, ix, p, 12.0)
  assert not fell
  lay = stability.layout(m, ix)
  P = stability.section_map(mx, ix, stability.frozen(p), lay, carry, m.opt.timestep)
  x = stability.get_state(lay, carry)
  xs = np.stack([np.asarray(x), np.asarray(x) + 0.2 * lay.scale])
  batch = jax.vmap(lambda y: P(y, rollout.no_push()))(xs)
  for k in range(2):
    one = P(xs[k], rollout.no_push())
    # float32: the batched and the single program round differently, and a stride of contact
    # amplifies it (to 2e-5 rad/s here): within 1e-4, 1/2500 of a velocity band
    np.testing.assert_allclose(np.asarray(batch[0][k]), np.asarray(one[0]), rtol=1e-3, atol=1e-4)
    assert int(batch[1][k]) == int(one[1])
  r = stability.analyse(reset=True, settle_s=12.0, pairs=192, repeats=16, strides=10, sigmas=(0.2,), jacfwd=False)
  assert r["spectral_radius"] < 1.0
  assert abs(r["spectral_radius"] - r["measured_decay_per_stride"]) < 0.25
  assert len(r["r2"]) == len(r["fitted"]) and all(v <= 1.0 for v in r["r2"])  # reported, per fitted component
  assert np.isfinite(r["fixed_point_residual"]) and r["fixed_point_residual"] >= 0.0
  assert len(r["amplitude_ladder"]["rows"]) == len(stability.AMPLITUDES) and "zero_amplitude_decay" in r
  assert r["settle_spread"]["spectral_radius"] == [r["spectral_radius"]]  # one settle: the headline's own
