"""physics.step (MJX's step, the solver's loop unrolled) against mjx.step; the model's contacts."""

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import pytest
from mujoco import mjx

from mjxwalk.core import biped, physics, rollout
from mjxwalk.robot import walk

# float32 rounding only: the same arithmetic in another order (in float64 the two agree to 1e-14)
UNROLLED_QPOS_TOL = 1e-5  # m or rad, after STEPS steps
UNROLLED_QVEL_TOL = 1e-3  # m/s or rad/s (contact impulses)
STEPS = 40


def _states(m):
  """Three states (batch of 3): walking with a sole on the floor, the same lifted 0.2 m into
  the air (no contact: the solver's loop ends at once there) and mid-step a little later."""
  p = walk.default_params()
  cs, qpos, qvel = walk.start(m, p)
  mx, dx = rollout.put(m, qpos, qvel)
  walk150 = lambda cs, d: rollout.rollout(mx, biped.Index.of(m), p, cs, d, rollout.no_push(), n_steps=150)[1:3]
  cs150, d150 = walk150(cs, dx)  # three calls of one program (one compile): steps 150, 300, 450
  cs300, d300 = walk150(cs150, d150)
  _, d450 = walk150(cs300, d300)
  lifted = d300.replace(qpos=d300.qpos.at[biped.Index.of(m).root_z].add(0.2))
  return mx, jax.tree.map(lambda *a: jnp.stack(a), d300, lifted, d450)


one = lambda d: jax.tree.map(lambda x: x[0], d)  # the first state of a batch


@pytest.fixture(scope="module")
def states3():
  """_states of the model at 3 iterations / 4 line-search (the start states of the tests below)."""
  return _states(biped.load_model(iterations=3, ls_iterations=4))[1]


def _run(mx, d0, step):
  """STEPS steps of step from the batch d0, vmapped, in one scan: (the states, the program's text)."""

  def body(d, _):
    return jax.vmap(step, in_axes=(None, 0))(mx, d), None

  compiled = jax.jit(lambda d: jax.lax.scan(body, d, None, length=STEPS)[0]).lower(d0).compile()
  return compiled(d0), compiled.as_text()


@pytest.fixture(scope="module")
def mjx_runs(states3):
  """iterations -> mjx.step's STEPS steps from states3 (each computed once, shared by the cases)."""
  runs = {}

  def get(iterations):
    if iterations not in runs:
      mx = rollout.put_model(biped.load_model(iterations=iterations, ls_iterations=4))
      runs[iterations] = _run(mx, states3, mjx.step)[0]
    return runs[iterations]

  return get


U, S = "unrolled", "scan"


@pytest.mark.parametrize(
  "linalg, iterations, loops",
  [pytest.param(linalg, 3, physics.UNROLLED, marks=pytest.mark.slow) for linalg in ("inline", "mjx")]
  + [
    pytest.param(*case, marks=pytest.mark.slow)
    for case in (("inline", 1, physics.UNROLLED), ("inline", 3, physics.Loops(S, S)))
  ],
  ids=lambda v: "-".join(v) if isinstance(v, tuple) else None,
)
def test_unrolled_solver_matches_mjx_loop(linalg, iterations, loops, states3, mjx_runs):
  """mjx.step against physics.step, with MJX's factorizations and with them written out (at one
  iteration too, where there is no loop to unroll but the Newton step's factorization), and with
  the line search kept as MJX's scan, and the iterations too (loops left in the program)."""
  m = biped.load_model(iterations=iterations, ls_iterations=4)
  mx, d0 = rollout.put_model(m), states3
  dist = jax.jit(jax.vmap(mjx.forward, in_axes=(None, 0)))(mx, d0)._impl.contact.dist
  assert bool(jnp.any(dist[0] < 0)) and not bool(jnp.any(dist[1] < 0))  # on the floor; in the air
  a, (b, text) = mjx_runs(iterations), _run(mx, d0, lambda m, d: physics.step(m, d, linalg, loops))
  assert ("potrf" in text) == (linalg == "mjx")  # inline: no factorization call (LAPACK here) left
  line_searches = 0 if loops.line_search == U else 1 if loops.iterations == S else iterations  # copies in the program
  assert text.count(" while(") == 1 + (loops.iterations == S) + line_searches  # the test's scan, the solver's, theirs
  assert float(jnp.max(jnp.abs(a.qpos - d0.qpos))) > 1e-3  # the states did move
  np.testing.assert_allclose(b.qpos, a.qpos, atol=UNROLLED_QPOS_TOL)
  np.testing.assert_allclose(b.qvel, a.qvel, atol=UNROLLED_QVEL_TOL)
  np.testing.assert_allclose(b.qfrc_constraint, a.qfrc_constraint, atol=1e-2)


@pytest.mark.slow
def test_many_iterations_keep_mjx_loop(states3):
  """Above UNROLL_MAX iterations physics.solve is MJX's own (the same program)."""
  m = biped.load_model()
  assert m.opt.iterations > physics.UNROLL_MAX
  mx, d0 = rollout.put_model(m), states3
  a = jax.jit(mjx.step)(mx, one(d0))
  b = jax.jit(physics.step)(mx, one(d0))
  np.testing.assert_array_equal(np.asarray(a.qvel), np.asarray(b.qvel))


def test_only_sole_floor_contacts():
  """docs/design.md: only the soles collide, and only with the floor (the soles side by side, at the
  same height and x, would touch each other across the plane)."""
  m = biped.load_model()
  d = mujoco.MjData(m)
  ix = biped.Index.of(m)
  d.qpos[ix.root_z] = -0.002  # legs straight down (sole bottoms at the root's height): 2 mm into the floor
  mujoco.mj_forward(m, d)
  names = {frozenset((m.geom(c.geom1).name, m.geom(c.geom2).name)) for c in d.contact[: d.ncon]}
  assert names == {frozenset(("floor", "lsole")), frozenset(("floor", "rsole"))}
  mx = mjx.put_model(m)
  pairs = {tuple(sorted(g)) for g in np.asarray(jax.jit(mjx.forward)(mx, mjx.put_data(m, d))._impl.contact.geom)}
  floor, lsole, rsole = (mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, n) for n in ("floor", "lsole", "rsole"))
  assert pairs == {(floor, lsole), (floor, rsole)}


def test_cho_factor_and_solve_known_solutions():
  """physics.cho_factor / cho_solve against numpy's Cholesky and solve, in float64 (a random SPD
  matrix of the model's size and one of DENSE_MAX), and vmapped against a loop."""
  rng = np.random.default_rng(7)
  with jax.enable_x64(True):
    for n in (7, physics.DENSE_MAX):
      g = rng.normal(size=(n, n))
      a = g @ g.T + n * np.eye(n)
      b = rng.normal(size=n)
      u = np.asarray(physics.cho_factor(jnp.asarray(a)))
      np.testing.assert_allclose(u, np.linalg.cholesky(a).T, rtol=0, atol=1e-12)
      assert np.all(np.tril(u, -1) == 0)
      np.testing.assert_allclose(
        np.asarray(physics.cho_solve(jnp.asarray(u), jnp.asarray(b))), np.linalg.solve(a, b), rtol=0, atol=1e-12
      )
    g = rng.normal(size=(5, 7, 7))
    a = np.einsum("bij,bkj->bik", g, g) + 7 * np.eye(7)
    b = rng.normal(size=(5, 7))
    x = jax.jit(jax.vmap(lambda a, b: physics.cho_solve(physics.cho_factor(a), b)))(a, b)
    np.testing.assert_allclose(np.asarray(x), np.stack([np.linalg.solve(a[i], b[i]) for i in range(5)]), atol=1e-12)


def test_bad_linalg_and_loops_are_named():
  m = biped.load_model(iterations=2, ls_iterations=4)
  mx, d = mjx.put_model(m), mjx.put_data(m, mujoco.MjData(m))
  with pytest.raises(ValueError, match=r"linalg='lu' is not allowed; allowed: mjx, inline"):
    jax.jit(physics.step, static_argnames="linalg").trace(mx, d, "lu")
  step = jax.jit(physics.step, static_argnames=("linalg", "loops"))
  with pytest.raises(ValueError, match=r"loops.iterations='while' is not allowed; allowed: unrolled, scan"):
    step.trace(mx, d, "mjx", physics.Loops("while", "scan"))
  with pytest.raises(ValueError, match=r"loops='scan' is not allowed; allowed: Loops\(iterations, line_search\)"):
    step.trace(mx, d, "mjx", "scan")
