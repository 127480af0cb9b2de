"""The GSN map's design and statistics against known answers (no physics): the Latin hypercube
puts one gait in each stratum of every axis, and the rank correlation with its bootstrap interval
and permutation p finds a monotone relation and none in independent draws."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from mjxwalk.cycle import gsn_map


@settings(max_examples=12, deadline=None)
@given(st.integers(4, 64), st.integers(0, 2**16))
def test_the_design_has_one_gait_in_each_stratum_of_each_axis(n, seed):
  gaits = gsn_map.design(n, seed)
  assert len(gaits) == n
  for k, (lo, hi) in gsn_map.DESIGN.items():
    u = (np.array([g[k] for g in gaits]) - lo) / (hi - lo)
    assert ((0 <= u) & (u < 1)).all()
    np.testing.assert_array_equal(np.sort(np.floor(u * n + 1e-9).astype(int)), np.arange(n))
  assert gsn_map.design(n, seed) == gaits  # seeded


def test_a_monotone_relation_and_independent_draws():
  rng = np.random.default_rng(1)
  x = rng.random(40)
  up = gsn_map.correlate(x, np.exp(3 * x), n_boot=400)
  assert up["rho"] == 1.0 and up["ci95"] == [1.0, 1.0] and up["p_permutation"] < 0.01 and up["n"] == 40
  down = gsn_map.correlate(x, -x + 0.01 * rng.random(40), n_boot=400)
  assert down["rho"] < -0.95 and down["ci95"][1] < -0.9
  none = gsn_map.correlate(rng.random(200), rng.random(200), n_boot=400)
  assert abs(none["rho"]) < 0.2 and none["ci95"][0] < 0 < none["ci95"][1] and none["p_permutation"] > 0.05
  few = gsn_map.correlate([1.0, 2.0, np.nan], [1.0, 2.0, 3.0])
  assert few["n"] == 2 and np.isnan(few["rho"])
