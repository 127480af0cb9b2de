"""The searches' bisection scorer's line logic against known outcomes (no physics): on outcomes
monotone in force both methods find the grid scorer's tolerance, the ladder finds it on any
outcomes, and bisection ends on a fall-tolerate boundary in about log2(levels + 1) pushes."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mjxwalk.search import bisection, scoring

FORCES = np.array([0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.5, 8.0, 10.0, 13.0])  # sweeps/calibrate_k0.toml's


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(0, FORCES.size), min_size=1, max_size=20))
def test_monotone_outcomes_give_the_grids_tolerance(first_fall):
  """Each line falls from level first_fall on (FORCES.size: never)."""
  fell = np.arange(FORCES.size)[None, :] >= np.asarray(first_fall)[:, None]
  for method in bisection.METHODS:
    found, pushes = bisection.solve(fell, method)
    np.testing.assert_array_equal(found, fell)
    for mid in (False, True):
      np.testing.assert_array_equal(scoring.tolerances(found, FORCES, mid), scoring.tolerances(fell, FORCES, mid))
    if method == "ladder":  # every level up to the first fall, or all of them
      np.testing.assert_array_equal(pushes, np.minimum(np.asarray(first_fall) + 1, FORCES.size))
    else:
      assert pushes.max() <= math.ceil(math.log2(FORCES.size + 1))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.lists(st.booleans(), min_size=FORCES.size, max_size=FORCES.size), min_size=1, max_size=20))
def test_any_outcomes(rows):
  """Outcomes that need not be monotone (a robot that falls at 2 N may walk on at 3 N)."""
  fell = np.asarray(rows, bool)
  ladder, _ = bisection.solve(fell, "ladder")
  np.testing.assert_array_equal(scoring.tolerances(ladder, FORCES), scoring.tolerances(fell, FORCES))
  found, _ = bisection.solve(fell, "bisect")
  for f, g in zip(found, fell):  # a boundary of the true outcomes: tolerated at lo, fallen at lo + 1
    lo = int(np.argmax(f)) - 1 if f.any() else FORCES.size - 1
    assert lo < 0 or not g[lo]
    assert lo + 1 >= FORCES.size or g[lo + 1]


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(st.integers(0, FORCES.size), st.integers(-3, FORCES.size)), min_size=1, max_size=20))
def test_a_guess_keeps_the_tolerance_and_a_right_one_takes_two_pushes(rows):
  """Lines falling from level first_fall on, each searched from a guessed lo (below -1: none): the
  same outcomes as without a guess; a right guess of a threshold inside the grid decides its line
  in 2 pushes, and no guess costs more than the exponential search's bound."""
  first_fall, guess = (np.asarray(c) for c in zip(*rows))
  fell = np.arange(FORCES.size)[None, :] >= first_fall[:, None]
  found, pushes = bisection.solve(fell, "bisect", guess)
  np.testing.assert_array_equal(found, fell)
  right = (guess == first_fall - 1) & (first_fall >= 1) & (first_fall < FORCES.size)
  assert (pushes[right] == 2).all()
  assert pushes.max() <= 2 * math.ceil(math.log2(FORCES.size + 1)) + 1
  cold, cold_pushes = bisection.solve(fell, "bisect", np.full(guess.size, -2))
  np.testing.assert_array_equal(cold, fell)
  np.testing.assert_array_equal(cold_pushes, bisection.solve(fell, "bisect")[1])


def test_a_guessed_tolerance_maps_back_to_its_level():
  """guess_levels inverts scoring.tolerances, with and without the midpoint, NaN to none."""
  for first in range(FORCES.size + 1):
    fell = np.arange(FORCES.size) >= first
    for mid in (False, True):
      tol = scoring.tolerances(fell, FORCES, mid)
      assert bisection.guess_levels(tol, FORCES) == first - 1
      assert bisection.guess_levels(-tol, -FORCES) == first - 1  # backward: signed
  assert bisection.guess_levels(np.nan, FORCES) == -2


def test_a_bad_method_is_named():
  with pytest.raises(ValueError, match=r"method: 'halve' is not one of bisect, ladder"):
    bisection.Lines([3], "halve")


def test_the_scorers_converged_test_takes_a_drifting_gait():
  """rollout.on_gait, the converged test per heel strike: the sweeps' test (ones, repeat_bands 0)
  is near_steady; a strike 3 bands off the settle's steady strike that repeats its leg's previous
  one within a band counts only with repeat_bands; a component whose band_scale is inf is left out."""
  import jax.numpy as jnp

  from mjxwalk.core import rollout

  band = jnp.full(5, 0.1)
  ref = jnp.zeros((2, 5))
  x = jnp.array([0.3, 0.0, 0.0, 0.0, 0.0])  # 3 bands off ref, leg 1
  last = jnp.stack([jnp.zeros(5), x + 0.05])  # its previous strike: half a band away
  sm = lambda **kw: rollout.init_summary(1, 0.0, ref=ref, converge_after=4, **kw).replace(last=last)
  assert not bool(rollout.on_gait(sm(), x, 1, band))
  assert bool(rollout.on_gait(sm(repeat_bands=1.0), x, 1, band))
  assert not bool(rollout.on_gait(sm(repeat_bands=0.4), x, 1, band))
  assert bool(rollout.on_gait(sm(band_scale=jnp.array([jnp.inf, 1, 1, 1, 1])), x, 1, band))
  assert bool(rollout.on_gait(sm(), jnp.full(5, 0.09), 1, band))  # within the band of ref


def test_the_benchs_warm_guess_leaves_each_candidate_out():
  """scorer_bench.loo_guess: each candidate's guess per line is the median over the other walking
  candidates of the reference's tolerance, per condition; a candidate that does not walk gives none."""
  from mjxwalk.cli import scorer_bench

  n, fwd = 3, np.array([[1.0, 2.0], [3.0, 4.0], [9.0, 9.0], [5.0, 6.0], [7.0, 8.0], [0.0, 0.0], [0, 0], [0, 0], [0, 0]])
  ref = dict(steady=np.array([1.0, 1.0, 0.0]), scored=dict(forward=fwd, backward=-fwd))
  g_f, g_b = scorer_bench.loo_guess(ref)
  np.testing.assert_array_equal(g_f[:n], [[3.0, 4.0], [1.0, 2.0], [2.0, 3.0]])  # reset rows
  np.testing.assert_array_equal(g_f[n:], [[7.0, 8.0], [5.0, 6.0], [6.0, 7.0]])  # no-reset rows
  np.testing.assert_array_equal(g_b, -g_f)
  assert g_f.shape == (2 * n, 2)


def test_the_warm_scorer_cannot_be_the_benchs_reference(capsys):
  from mjxwalk import cli

  assert cli.main(["bench-scorer", "sweeps/calibrate_k0.toml", "--out", "unused", "--scorers", "bisect-warm,grid"]) == 2
  assert "bisect-warm cannot be the reference" in capsys.readouterr().err


def test_the_oracle_guess_is_the_references_own_lines(capsys):
  from mjxwalk import cli
  from mjxwalk.cli import scorer_bench

  n, fwd = 2, np.arange(12.0).reshape(6, 2)
  ref = dict(steady=np.array([1.0, 0.0]), scored=dict(forward=fwd, backward=-fwd))
  g_f, g_b = scorer_bench.own_guess(ref)
  np.testing.assert_array_equal(g_f, fwd[: 2 * n])
  np.testing.assert_array_equal(g_b, -fwd[: 2 * n])
  code = cli.main(
    ["bench-scorer", "sweeps/calibrate_k0.toml", "--out", "unused", "--scorers", "bisect,grid", "--oracle"]
  )
  assert code == 2 and "with --oracle it must be grid" in capsys.readouterr().err


def test_a_relayed_guess_scales_the_population_by_the_gaits_own_neighbours():
  from mjxwalk.search.bisection import relayed_guess

  pop = np.array([2.0, 4.0, 6.0, 8.0])
  assert relayed_guess(1, {0: 3.0, 2: 9.0}, pop) == pytest.approx(4.0 * 1.5)  # both neighbours 1.5x the median
  assert relayed_guess(1, {0: 3.0, 2: np.nan}, pop) == pytest.approx(6.0)  # one decided neighbour
  assert relayed_guess(1, {0: 3.0, 2: 5.0}) == pytest.approx(4.0)  # no population guess: their mean
  assert relayed_guess(3, {}, pop) == 8.0 and np.isnan(relayed_guess(3, {}, None))
  assert relayed_guess(1, {0: 3.0}, np.array([np.nan, 4.0, 6.0, 8.0])) == 4.0  # no ratio: the median alone


@pytest.mark.slow  # 1-2 min
def test_the_relay_finds_the_cold_bisections_tolerances():
  """On one gait's 4 phases, the lines at odd phases start from their neighbours' results and
  reach the same tolerances as cold bisection (this gait's lines are monotone in force)."""
  from mjxwalk.robot import gait
  from mjxwalk.search import bisection, scoring

  proto = scoring.Protocol(
    phases=(0.5, 2.0, 3.5, 5.0), forward=(1.0, 2.0, 4.0, 6.0, 9.0, 13.0), backward=(0.5, 1.0, 2.0, 3.0),
    settle_s=4.0, after_s=3.0,
  )  # fmt: skip
  with gait.on_host():
    plist = [gait.default_params()]
  cold = bisection.evaluate_gaits(plist, proto, chunk=16)
  relay = bisection.evaluate_gaits(plist, proto, chunk=16, relay=True)
  np.testing.assert_array_equal(relay["forward"], cold["forward"])
  np.testing.assert_array_equal(relay["backward"], cold["backward"])
  assert relay["cost"]["windows"] > cold["cost"]["windows"]  # the odd phases waited


@pytest.mark.slow  # about 1 min
def test_bisection_on_the_strike_clock_finds_the_grids_tolerances():
  """The strike clock (2 phases x 2 starts, scoring.entries) through the bisection scorer: one line
  per phase and start, each with the grid scorer's tolerance (the reference, which pushes every
  force; this gait's lines are monotone in force, so the boundary bisection finds is the first
  fall)."""
  from mjxwalk.core import biped
  from mjxwalk.robot import gait
  from mjxwalk.search import bisection, scoring

  proto = scoring.Protocol(
    phases=(1.0, 4.0), forward=(1.0, 3.0, 6.0, 10.0), backward=(0.5, 1.0, 2.0), settle_s=3.0, after_s=2.0,
    clock="strike", starts=2,
  )  # fmt: skip
  m = biped.load_model(biped.DEFAULT_MODEL, **scoring.SOLVER)
  with gait.on_host():
    plist = [gait.model_params(m, reset=1.0)]
  grid = scoring.evaluate_gaits(plist, proto, chunk=16)
  bis = bisection.evaluate_gaits(plist, proto, chunk=16)
  assert grid["forward"].shape == bis["forward"].shape == (1, 4)
  np.testing.assert_array_equal(bis["visited"], grid["visited"])
  assert np.asarray(grid["visited"]).all()
  np.testing.assert_array_equal(bis["forward"], grid["forward"])
  np.testing.assert_array_equal(bis["backward"], grid["backward"])
  assert 0 < bis["forward"].min() and bis["forward"].max() < 10.0  # inside the grid: the search had work to do
  assert bis["cost"]["pushes"] < grid["cost"]["pushes"]  # and it pushed fewer times than the grid
