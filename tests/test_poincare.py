"""The return-map tools against systems whose multipliers are known in closed form."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from mjxwalk.cycle import poincare

DT, OMEGA, LAM = 0.001, 2 * np.pi, 3.0
N = 1000  # ticks per revolution: OMEGA * DT * N = 2 pi


def hopf_step(s):
  """A Hopf oscillator (r' = r (1 - r^2), exact Euler ticks in r) with a decaying coordinate
  z' = -LAM z and a phase that advances by OMEGA DT a tick (a revolution in N ticks): per
  revolution r's multiplier is (1 - 2 DT)^N, z's (1 - LAM DT)^N."""
  k, r, z = s  # the phase OMEGA DT k, counted in ticks
  return k + 1, r + DT * r * (1 - r**2), z * (1 - LAM * DT)


def crossing(old, new):
  return new[0] % N == 0


def get(s):
  return jnp.stack([s[1], s[2]])


def put(s, x):
  return (jnp.int32(0), x[0], x[1])


def test_multipliers_of_a_known_oscillator():
  with jax.enable_x64(True):  # float32's rounding over N ticks would be 0.5 % of the multiplier
    _check_known_multipliers()


def _check_known_multipliers():
  P = poincare.return_map(hopf_step, crossing, get, put, (jnp.int32(0), jnp.asarray(1.0), jnp.asarray(0.0)), 5 * N)
  x_star = jnp.array([1.0, 0.0])
  y, ticks, found = P(x_star)
  assert bool(found) and int(ticks) == N
  np.testing.assert_allclose(np.asarray(y), [1.0, 0.0], atol=1e-6)
  J, ok = poincare.fd_jacobian(P, x_star, jnp.array([1e-3, 1e-3]), np.array([False, False]))
  assert bool(ok.all())
  ev = poincare.multipliers(J)
  known = sorted([(1 - 2 * DT) ** N, (1 - LAM * DT) ** N], reverse=True)
  np.testing.assert_allclose(np.abs(ev), known, rtol=1e-5)


def test_fd_jacobian_batch_equals_a_loop():
  """The vmapped central differences give what one perturbation at a time gives."""
  A = jnp.array([[0.5, 0.2, 0.0], [-0.1, 0.3, 0.4], [0.0, 0.0, -0.7]])

  def P(x):
    return A @ x + 0.1 * jnp.sin(x), jnp.int32(1), jnp.bool_(True)

  x, h = jnp.array([0.1, -0.2, 0.3]), jnp.array([1e-2, 2e-2, 5e-3])
  J, _ = poincare.fd_jacobian(P, x, h, np.zeros(3, bool))
  for i in range(3):
    e = jnp.zeros(3).at[i].set(h[i])
    col = (P(x + e)[0] - P(x - e)[0]) / (2 * h[i])
    np.testing.assert_allclose(np.asarray(J[:, i]), np.asarray(col), rtol=1e-5, atol=1e-6)
  np.testing.assert_allclose(np.asarray(J), np.asarray(jax.jacfwd(lambda x: P(x)[0])(x)), atol=2e-4)


def test_wrap_keeps_phases_continuous():
  d = poincare.wrap(jnp.array([2 * np.pi - 0.1, 2 * np.pi - 0.1]), np.array([True, False]))
  np.testing.assert_allclose(np.asarray(d), [-0.1, 2 * np.pi - 0.1], atol=1e-6)


@pytest.mark.parametrize("rate", [0.3, 0.8])
def test_decay_per_stride_recovers_a_geometric_rate(rate):
  rng = np.random.default_rng(0)
  dev = 5.0 * rate ** np.arange(30) * (1 + 0.01 * rng.standard_normal(30)) + 1e-4
  got, used = poincare.decay_per_stride(dev, floor=1e-2)
  assert abs(got - rate) < 0.01 * rate and used.size >= 3
  assert np.isnan(poincare.decay_per_stride(np.full(10, 1e-3), floor=1e-2)[0])


def test_random_differences_fit_the_known_multipliers():
  """Least squares over random central differences recovers the oscillator's multipliers; a
  return off the nominal tick count is left out of the fit."""
  with jax.enable_x64(True):
    P = poincare.return_map(hopf_step, crossing, get, put, (jnp.int32(0), jnp.asarray(1.0), jnp.asarray(0.0)), 5 * N)
    x_star = jnp.array([1.0, 0.0])
    scale = np.array([0.01, 0.01])
    A, B, ok = poincare.random_differences(P, x_star, scale, 0.1, 24, jax.random.PRNGKey(0), np.zeros(2, bool), N)
    assert ok.all() and A.shape == (24, 2)
    J, res = poincare.fit_jacobian(A[ok], B[ok], scale)
    known = sorted([(1 - 2 * DT) ** N, (1 - LAM * DT) ** N], reverse=True)
    np.testing.assert_allclose(np.abs(poincare.multipliers(J)), known, rtol=1e-4)
    assert res < 1e-4
    _, _, off = poincare.random_differences(P, x_star, scale, 0.1, 4, jax.random.PRNGKey(0), np.zeros(2, bool), 2 * N)
    assert not off.any()


def test_the_contact_basis_keeps_the_stance_sole_on_the_ground():
  """midswing.contact_basis at the start posture (the lower sole the stance): its directions are orthonormal
  in band units, and a step along one leaves the stance sole's height (MuJoCo C) unchanged to
  second order, while an unconstrained step of the same size moves it to first order."""
  import types

  import mujoco

  from mjxwalk.core import biped
  from mjxwalk.cycle import midswing, stability
  from mjxwalk.robot import gait

  m = biped.load_model(biped.DEFAULT_MODEL)
  ix = biped.Index.of(m)
  with gait.on_host():
    _, qpos, qvel = gait.start(m, gait.default_params())
  lay = stability.layout(m, ix)
  mask = lay.slow & (np.array(lay.names) != "phi_ref")
  basis, info = midswing.contact_basis(m, ix, lay, (None, types.SimpleNamespace(qpos=qpos, qvel=qvel)), mask)
  assert info["constraints"] == 3
  sole = ix.sole_geoms[0 if info["stance"] == "left" else 1]
  assert basis.shape == (len(lay.names), int(mask.sum()) - 3)
  np.testing.assert_allclose(basis.T @ basis, np.eye(basis.shape[1]), atol=1e-9)
  assert not basis[~mask].any()
  md = mujoco.MjData(m)

  def sole_z(dx):
    md.qpos[:] = qpos
    md.qpos[list(lay.keep_qpos)] += (dx * lay.scale)[: len(lay.keep_qpos)]
    mujoco.mj_kinematics(m, md)
    return md.geom_xpos[sole, 2]

  z0, h = sole_z(np.zeros(len(lay.names))), 0.5
  along = max(abs(sole_z(h * basis[:, j]) - z0) for j in range(basis.shape[1]))
  free = abs(sole_z(h * np.eye(len(lay.names))[ix.root_z - 1]) - z0)  # the root's height, a band's half
  assert free > 5e-3 and along < 0.05 * free


def _linear_pairs(n=128, d=10, noise=0.01, seed=0):
  rng = np.random.default_rng(seed)
  J = rng.normal(0, 0.3, (d, d))
  A = rng.normal(0, 1, (n, d))
  return J, A, A @ J.T + rng.normal(0, noise, (n, d))


def test_outliers_finds_pairs_off_the_linear_map():
  """A known map with 6 pairs moved off it: those are left out, and the refit recovers the map."""
  from mjxwalk.cycle import midswing

  J, A, B = _linear_pairs()
  bad = np.array([3, 17, 40, 77, 90, 120])
  B[bad] += np.random.default_rng(1).normal(0, 1.0, (bad.size, B.shape[1]))
  drop = midswing.outliers(A, B)
  np.testing.assert_array_equal(np.flatnonzero(drop), bad)
  f = midswing.fit(A, B, 0)
  assert f["outliers"] == bad.size and f["r2_overall"] > 0.99 > f["all_pairs"]["r2_overall"]
  np.testing.assert_allclose(f["J"], J, atol=0.01)


def test_outliers_leaves_clean_and_nonlinear_maps_whole():
  from mjxwalk.cycle import midswing

  _, A, B = _linear_pairs(noise=0.05)
  assert not midswing.outliers(A, B).any()  # noise alone: no outlier
  B2 = B + 0.5 * A**2  # not linear anywhere: more than 10 % would go, so none does
  assert not midswing.outliers(A, B2).any()


@pytest.mark.slow  # 3 min: a 20 s settle and four batches of the mid-stance map
def test_difference_pairs_do_not_depend_on_their_place_in_the_batch():
  """The mid-stance map with reset: the same pairs in reverse order give the same half-differences
  (the loop over positions as reference). With 256 pairs to a batch (512 lanes) they did not: the
  pairs whose runs lay past about lane 320 came back up to 3 band units off (the reason for
  PAIR_CHUNK)."""
  import functools

  from mjxwalk.core import biped, rollout
  from mjxwalk.cycle import midswing, stability
  from mjxwalk.robot import gait

  model = biped.DEFAULT_MODEL
  m = biped.load_model(model)
  ix, mx = biped.Index.of(m), rollout.put_model(m)
  p = gait.model_params(m, model, reset=1.0, dt=float(m.opt.timestep))
  lay = stability.layout(m, ix)
  mask = lay.slow & (np.array(lay.names) != "phi_ref")
  p_map, n_max = stability.frozen(p), int(round(stability.NO_STRIDE_S / m.opt.timestep))
  carry, fell = stability.settled_section(m, mx, ix, p, 20.0)
  assert not fell
  template, c, _ = midswing.section(m, mx, ix, p_map, carry)
  P = functools.partial(midswing._crossing, mx, ix, lay, n_max, n_max // 4, p_map, template, jnp.float32(c))
  Pn = lambda x: P(x, rollout.no_push())
  x = stability.get_state(lay, template)
  basis, _ = midswing.contact_basis(m, ix, lay, template, mask)
  u = jax.random.normal(jax.random.PRNGKey(0), (200, basis.shape[1]))
  dx = 0.1 * (u @ jnp.asarray(np.asarray(basis).T, jnp.float32)) * lay.scale
  dy, ok = poincare._pair_returns(Pn, x, dx, lay.periodic, None, 0.2, poincare.PAIR_CHUNK)
  dy2, ok2 = poincare._pair_returns(Pn, x, dx[::-1], lay.periodic, None, 0.2, poincare.PAIR_CHUNK)
  assert ok.all() and ok2.all()
  np.testing.assert_allclose(np.asarray(dy) / lay.scale, np.asarray(dy2)[::-1] / lay.scale, atol=2e-3)


def test_paired_batches_keep_each_run_beside_its_pair():
  """Every run once, each batch the same repeats of every group at the same offset, the last batch
  padded to the same size (a loop over the layout as reference)."""
  groups, repeats, lanes = 4, 11, 12
  seen = []
  for idx, keep in poincare.paired_batches(groups, repeats, lanes):
    assert idx.size == 12 and keep.size == 12  # 3 repeats of 4 groups, the last batch padded
    r = idx.reshape(groups, -1) % repeats  # the repeat of each lane, per group
    assert (r == r[0]).all()  # the same repeats in every group, at the same offset
    seen += idx[keep].tolist()
  assert sorted(seen) == list(range(groups * repeats))
  assert [i.size for i, _ in poincare.paired_batches(3, 5, 1000)] == [15]  # one batch when they fit
  assert [i.size for i, _ in poincare.paired_batches(3, 5, 2)] == [3] * 5  # one repeat a batch at least


def test_the_ladder_does_not_depend_on_its_batches():
  """A nonlinear map's ladder in batches of 4 lanes and of all: the same rows."""

  def P(x):
    return 0.6 * x + 0.05 * x**2, jnp.int32(100), jnp.bool_(True)

  args = (jnp.zeros(2), [1.0, 0.0], [0.5, 1.0, 2.0], 6, 10, jax.random.PRNGKey(0), np.zeros(2, bool), np.ones(2),
          np.array([1.0, 0.0]), 0.01)  # fmt: skip
  with jax.enable_x64(True):
    small, z_small = poincare.amplitude_ladder(P, *args, lanes=4)
    whole, z_whole = poincare.amplitude_ladder(P, *args, lanes=10_000)
  assert z_small == pytest.approx(z_whole, rel=1e-6) and z_small == pytest.approx(0.6, abs=0.01)
  for a, b in zip(small, whole):
    np.testing.assert_allclose(a[4], b[4], rtol=1e-6)  # |mean coefficient| per stride
    assert a[3] == b[3] == 10


def test_scan_differences_skip_components_the_scan_does_not_move():
  """midswing.differences on known scans: a straight line has first differences of its step and
  second differences of 0; components that do not move (controller states a gait forgets) are
  left out of the medians rather than pulling them to 0; a scan that moves nothing reads 0."""
  from mjxwalk.cycle import midswing

  ys = np.zeros((2, 5, 3))
  ys[..., 0] = 0.5 * np.arange(5)
  assert midswing.differences(ys) == dict(first_difference=0.5, second_difference=0.0)
  ys[1, :, 0] = [0.0, 1.0, 0.0, 1.0, 0.0]  # a jagged scan: second differences twice the first
  d = midswing.differences(ys)
  assert d["second_difference"] > d["first_difference"] > 0
  assert midswing.differences(np.zeros((1, 4, 2))) == dict(first_difference=0.0, second_difference=0.0)


def test_measured_decay_runs_each_push_beside_its_unpushed_pair():
  """stability.measured_decay over 3 x 200 runs: batches of at most 256 lanes, each holding the
  same starts for every push, and a transient that halves each stride reads 0.5."""
  import types

  from mjxwalk.core import rollout
  from mjxwalk.cycle import stability

  sizes = []

  def runner(P, starts, push, strides):
    sizes.append(starts.shape[0])
    third = starts.shape[0] // 3
    np.testing.assert_array_equal(starts[:third], starts[-third:])  # the same starts for each push
    kick = jnp.stack([push.force, jnp.zeros_like(push.force)], axis=1)
    xs = jnp.stack([starts + kick * 0.5**k * (k > 0) for k in range(strides + 1)], axis=1)
    n = starts.shape[0]
    return xs, jnp.ones((n, strides), bool), jnp.full((n, strides), 100.0)

  lay = types.SimpleNamespace(scale=np.ones(2), periodic=np.zeros(2, bool))
  pushes = [rollout.Push(*(jnp.asarray(v) for v in (f, 0.0, 0.1))) for f in (1.0, -1.0)]
  out = stability.measured_decay(None, lay, jnp.zeros(2), pushes, 6, 200, jax.random.PRNGKey(0), 100.0,
                                 transients=runner)  # fmt: skip
  assert sizes == [255, 255, 255]  # 85 starts a push and the unpushed pair, the last batch padded
  for rate, mean, _, runs in out:
    assert runs == 200 and rate == pytest.approx(0.5, rel=1e-5) and mean[1] == pytest.approx(0.5, rel=1e-5)
