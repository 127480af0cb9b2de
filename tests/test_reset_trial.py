"""The fair test of a designed resetting curve (reset_trial.py): its families against the
controller's own reset, the lockstep searches against CMA-ES run alone, the paired comparison on
known differences, and the strike clock's snapshots against the heel strikes they follow."""

import jax.numpy as jnp
import numpy as np
import pytest

from mjxwalk.base.constants import TWO_PI
from mjxwalk.cli import main
from mjxwalk.core import cpg
from mjxwalk.cycle import reset_trial
from mjxwalk.search import scoring


def _reset_phase(**changes):
  """phi_ref just after a left heel strike, from a phase error of 1.1 rad, under these changes."""
  p = cpg.default_params(**changes)
  s = cpg.init_state(p, 0.0)
  s = s.replace(phi_ref=jnp.asarray(1.1 + float(p.alpha), jnp.float32), n=jnp.int32(3), t_strike=jnp.float32(0.2))
  s = s.replace(contact=jnp.array([False, True]), t_off=jnp.array([0.0, 0.0], jnp.float32))
  s2 = cpg.cpg_step(p, s, jnp.array([True, True]), jnp.float32(1.0), 0.001)
  return float(s2.phi_ref)


def test_a_constant_curve_is_an_alpha_shift():
  """g = c resets phi_ref where alpha + c does with g = 0: the alpha arm is the g = c family."""
  c = 0.37
  shifted = _reset_phase(**reset_trial.changes("alpha", [0.2 + c]))
  constant = _reset_phase(**{**reset_trial.changes("alpha", [0.2]), **{f"prc_c{k}": c for k in range(cpg.PRC_KNOTS)}})
  assert constant == pytest.approx(shifted, abs=1e-6)
  assert _reset_phase(**reset_trial.changes("alpha", [0.2])) != pytest.approx(shifted, abs=1e-3)


def test_curve_matches_the_controller_and_closes_on_the_circle():
  rng = np.random.default_rng(0)
  for arm in ("linear", "curve"):
    ch = reset_trial.changes(arm, rng.normal(0, 0.5, reset_trial.ARMS[arm]))
    p = cpg.default_params(**ch)
    e = rng.uniform(-np.pi, np.pi, 64)
    ref = np.asarray(cpg.reset_curve(p, jnp.asarray(e, jnp.float32)))
    np.testing.assert_allclose(reset_trial.curve(ch, e), ref, atol=1e-5)
  # the curve arm's new phase is continuous at e = +-pi; the linear one's jumps by 2 pi gain
  ch = reset_trial.changes("curve", rng.normal(0, 0.5, cpg.PRC_KNOTS))
  assert reset_trial.curve(ch, np.pi - 1e-9) == pytest.approx(reset_trial.curve(ch, -np.pi), abs=1e-6)
  lin = reset_trial.changes("linear", [0.3, 0.1])
  jump = reset_trial.curve(lin, np.pi - 1e-9) - reset_trial.curve(lin, -np.pi)
  assert jump == pytest.approx(TWO_PI * 0.3, abs=1e-6)


def test_changes_rejects_a_bad_arm_or_gene_count():
  with pytest.raises(ValueError, match="arm 'bogus' is not allowed"):
    reset_trial.changes("bogus", [0.0])
  with pytest.raises(ValueError, match="takes 2 genes"):
    reset_trial.changes("linear", [0.0])


def _quadratic(centre):
  return lambda pop: (np.sum((np.asarray(pop) - centre) ** 2, axis=1), [dict(score=0.0) for _ in pop])


def test_lockstep_asks_and_tells_as_each_search_would_alone():
  """Two searches in lockstep give, row for row, what scoring.cma_search gives each alone."""
  centres = (np.array([0.5]), np.array([0.2, -0.4, 0.1]))
  seeds = (3, 7)

  def both(pops):
    out = [_quadratic(c)(p) for c, p in zip(centres, pops)]
    return [f for f, _ in out], [r for _, r in out]

  rows = reset_trial.lockstep([np.zeros(1), np.zeros(3)], seeds, 4, 6, both, 0.3)
  for i, (c, seed) in enumerate(zip(centres, seeds)):
    alone = scoring.cma_search(np.zeros(c.size), 4, 6, _quadratic(c), seed, 0.3)
    mine = sorted((r for r in rows if r["search"] == i), key=lambda r: (r["gen"], r["index"]))
    assert [r["fitness"] for r in mine] == pytest.approx([r["fitness"] for r in alone], rel=1e-6)
    np.testing.assert_allclose([r["genes"] for r in mine], [r["genes"] for r in alone], rtol=1e-6)
  best = reset_trial.best_rows(rows, 2)
  assert best[0]["fitness"] < 0.05 and best[1]["fitness"] < 0.3  # the searches move towards their centres


def test_lockstep_resumes_without_evaluating_what_it_has():
  f = lambda pops: ([_quadratic(np.array([0.3]))(p)[0] for p in pops], [[dict(score=0.0)] * len(p) for p in pops])
  full = reset_trial.lockstep([np.zeros(1)], [1], 3, 4, f, 0.3)
  calls = []
  part = [r for r in full if r["gen"] < 2]
  again = reset_trial.lockstep([np.zeros(1)], [1], 3, 4, lambda p: (calls.append(1), f(p))[1], 0.3, part)
  assert len(calls) == 1  # only the last generation ran
  assert [r["genes"] for r in again] == [r["genes"] for r in full]


def test_compare_recovers_known_differences():
  n = 40
  rng = np.random.default_rng(1)
  b = dict(forward=rng.uniform(2, 6, n), backward=rng.uniform(1, 3, n), visited=np.ones(n, bool))
  same = reset_trial.compare(b, b)
  assert same["score_difference"] == pytest.approx(0.0, abs=1e-12)
  assert same["score_ci95"] == pytest.approx([0.0, 0.0], abs=1e-12)
  a = dict(forward=2 * b["forward"], backward=b["backward"], visited=b["visited"].copy())
  a["visited"][:5] = False  # lines a did not visit leave both out
  c = reset_trial.compare(a, b)
  assert c["n"] == n - 5
  assert c["score_difference"] == pytest.approx(np.log(2.0)) and c["forward_ratio"] == pytest.approx(2.0)
  assert c["backward_ratio"] == pytest.approx(1.0)
  noisy = dict(a, forward=a["forward"] * rng.uniform(0.7, 1.3, n))
  lo, hi = reset_trial.compare(noisy, b)["score_ci95"]
  assert lo < np.log(2.0) < hi and hi - lo < 0.3
  pool = reset_trial.pooled([(a, b), (b, b)])
  assert pool["score_difference"] == pytest.approx(np.log(2.0) / 2)
  assert pool["score_ci95"][0] <= pool["score_difference"] <= pool["score_ci95"][1]
  exact = reset_trial.pooled([(dict(b, forward=2 * b["forward"]), b), (b, b)])  # no noise in the lines
  assert exact["score_ci95"] == pytest.approx([np.log(2.0) / 2] * 2)  # the lines alone: no spread
  assert exact["score_ci95_over_seeds"] == pytest.approx([0.0, np.log(2.0)])  # the seeds' spread: 0 or log 2


def test_entries_expand_phases_by_starts():
  proto = reset_trial.protocol(3, 2, (1.0,), (1.0,), 5.0, 1.0)
  ph, st, window = scoring.entries(proto)
  np.testing.assert_allclose(ph, np.repeat((np.arange(3) + 0.25) * TWO_PI / 3, 2))
  assert st.tolist() == [0, 1, 0, 1, 0, 1] and window > 4 * 1.0
  assert scoring.n_lines(proto) == 6
  held = reset_trial.held_out(proto)
  np.testing.assert_allclose(held.phases, (np.arange(3) + 0.75) * TWO_PI / 3)
  with pytest.raises(ValueError, match="clock 'tick' is not allowed"):
    scoring.entries(scoring.Protocol(clock="tick"))


def test_strike_clock_snapshots_follow_the_left_heel_strike():
  """Each snapshot lies its phase's share of a stride after the last left heel strike, and a
  phase's starts lie one stride apart."""
  from mjxwalk.core import biped
  from mjxwalk.robot import gait

  fr = np.array([0.12, 0.3])  # before the right heel strike, so the last strike is the left one
  proto = scoring.Protocol(phases=tuple(fr * TWO_PI), clock="strike", starts=2, settle_s=2.0)
  m = biped.load_model(biped.DEFAULT_MODEL, **scoring.SOLVER)
  _, _, _, _, _, (ok, snap_cs, snap_d, visited, _, _) = scoring.settled([gait.model_params(m, reset=1.0)], proto)
  assert bool(ok[0]) and np.asarray(visited).all()
  t, ts = np.asarray(snap_d.time)[0].reshape(2, 2), np.asarray(snap_cs.cpg.t_strike)[0].reshape(2, 2)
  assert (np.asarray(snap_cs.cpg.last_leg) == 0).all()
  stride = t[:, 1] - t[:, 0]
  assert 0.7 < stride.mean() < 1.3 and abs(stride[1] - stride[0]) < 0.01
  np.testing.assert_allclose((t - ts) / stride.mean(), np.repeat(fr[:, None], 2, 1), atol=0.01)


@pytest.mark.parametrize(
  "args, says",
  [
    (["--arms", "alpha,bogus"], "--arms: 'alpha,bogus'"),
    (["--arms", "alpha,alpha"], "at most once"),
    (["--forward", "3,2"], "--forward: [3.0, 2.0] must be ascending"),
  ],
)
def test_cli_refuses_bad_input_before_running(tmp_path, capsys, args, says):
  assert main(["reset-trial", "--out", str(tmp_path / "t")] + args) == 2
  assert says in capsys.readouterr().err


def test_resume_rows_refuses_a_folder_of_another_run(tmp_path):
  from mjxwalk.base import files

  out = str(tmp_path / "t")
  assert files.resume_rows(out, "rows.json", {"a": 1}, False, "a trial") == ([], 0.0)
  files.write_json(f"{out}/rows.json", dict(identity={"a": 1}, rows=[{"gen": 0}], search_s=3.0))
  with pytest.raises(ValueError, match="already holds a trial"):
    files.resume_rows(out, "rows.json", {"a": 1}, False, "a trial")
  with pytest.raises(ValueError, match="holds a trial of other settings"):
    files.resume_rows(out, "rows.json", {"a": 2}, True, "a trial")
  assert files.resume_rows(out, "rows.json", {"a": 1}, True, "a trial") == ([{"gen": 0}], 3.0)
  with open(f"{out}/rows.json", "w") as f:
    f.write("{not json")
  with pytest.raises(ValueError, match="unreadable"):
    files.resume_rows(out, "rows.json", {"a": 1}, True, "a trial")
