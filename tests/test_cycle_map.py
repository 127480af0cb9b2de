"""The cycle map's statistics against known answers (no physics): the interval that carries each
radius's own uncertainty; the correlations over the fitted gaits and within the halves of alpha,
against Spearman's rho computed directly; the CLI's checks of its input. And (slow) the batched
mid-stance transients against one start at a time."""

import json
import os

import numpy as np
import pytest

from mjxwalk import cli
from mjxwalk.cycle import cycle_map, gsn_map


def test_draws_of_no_spread_keep_the_plain_interval_and_wide_ones_widen_it():
  rng = np.random.default_rng(3)
  x = rng.random(40)
  y = np.exp(2 * x)  # monotone in x: rho 1
  exact = cycle_map.with_draws(np.repeat(x[:, None], 50, 1), y, n_boot=400)
  assert exact == [1.0, 1.0]
  noisy = cycle_map.with_draws(x[:, None] + rng.normal(0.0, 1.0, (40, 50)), y, n_boot=400)
  assert noisy[0] < 0.0 < noisy[1]  # the radius's own noise swamps the spread between gaits
  some = cycle_map.with_draws(x[:, None] + rng.normal(0.0, 0.1, (40, 50)), y, n_boot=400)
  assert 0.5 < some[0] < 1.0 and some[1] <= 1.0
  assert cycle_map.with_draws(np.ones((3, 5)), [1.0, 2.0, 3.0]) == [pytest.approx(np.nan, nan_ok=True)] * 2


def _rows(n=30, seed=0):
  rng = np.random.default_rng(seed)
  rows = []
  for i in range(n):
    rad = rng.uniform(0.3, 0.9)
    rows.append(dict(
      index=i, alpha=float(rng.uniform(0, 1.2)), steady=True, spectral_radius=rad, r2_overall=0.95 if i % 5 else 0.5,
      radius_draws=list(rad + rng.normal(0, 0.01, 20)), decay_per_stride=float(rng.uniform(0.3, 0.8)),
      gsn=float(rng.uniform(1, 6)), mean_forward_N=float(10 - 5 * rad), mean_backward_N=-float(rng.uniform(0.5, 4)),
    ))  # fmt: skip
  rows.append(dict(index=n, alpha=0.5, steady=False))  # fell at its section: left out
  return rows


def test_the_correlations_use_the_fitted_gaits_and_split_them_at_alpha_s_median():
  rows = _rows()
  doc = cycle_map.correlations(rows, seed=0, n_boot=200)
  use = [r for r in rows if r.get("steady") and r["r2_overall"] >= 0.8]
  assert doc["fitted"] == len(use) == 24
  assert doc["alpha_split"] == float(np.median([r["alpha"] for r in use]))
  c = doc["correlation"]["spectral_radius"]["forward"]
  assert c["all"]["rho"] == pytest.approx(-1.0)  # the tolerance falls with the radius, by construction
  assert c["all"]["ci95_with_radius_uncertainty"][1] < -0.9  # draws 0.01 wide keep it
  low = [r for r in use if r["alpha"] < doc["alpha_split"]]
  d = doc["correlation"]["gsn"]["backward"]["alpha_low"]
  assert d["n"] == len(low) == 12
  assert d["rho"] == pytest.approx(gsn_map.spearman([r["gsn"] for r in low], [-r["mean_backward_N"] for r in low]))
  assert doc["radius_vs_gsn"]["n"] == 24


def test_bad_input_names_the_field(tmp_path, capsys):
  out = str(tmp_path / "o")
  assert cli.main(["cycle-map", "--gaits", str(tmp_path), "--out", out]) == 2
  assert "--gaits" in capsys.readouterr().err
  gdir = tmp_path / "g"
  gdir.mkdir()
  (gdir / "gsn_map.json").write_text(json.dumps(dict(rows=[dict(steady=False, gsn=float("nan"))])))
  assert cli.main(["cycle-map", "--gaits", str(gdir), "--out", out]) == 2
  assert "no gait that walks" in capsys.readouterr().err
  (gdir / "gsn_map.json").write_text(json.dumps(dict(rows=[dict(steady=True, gsn=1.0)])))
  os.makedirs(out)
  (tmp_path / "o" / "cycle_rows.json").write_text(json.dumps(dict(identity=dict(other=1), rows=[])))
  assert cli.main(["cycle-map", "--gaits", str(gdir), "--out", out]) == 2
  assert "--resume" in capsys.readouterr().err  # a folder holding a run is not overwritten
  assert cli.main(["cycle-map", "--gaits", str(gdir), "--out", out, "--resume"]) == 2
  assert "other settings" in capsys.readouterr().err
  with pytest.raises(SystemExit) as e:
    cli.main(["cycle-map", "--gaits", str(gdir), "--out", out, "--pairs", "3"])
  assert e.value.code == 2


@pytest.mark.slow  # about 3 min
def test_the_batched_transients_push_where_asked_and_do_not_depend_on_their_lanes():
  """midswing.transients (the measured decay's runner): lanes with the same start and no push
  agree to the bit, a pushed lane leaves them after the push's stride, and reversing the lanes
  reverses the results. (One start run alone is another XLA program whose rounding moves the
  jagged map's events by a tick within three strides, so it is no reference here.)"""
  import jax
  import jax.numpy as jnp

  from mjxwalk.core import biped, rollout
  from mjxwalk.cycle import midswing, poincare, stability

  doc = json.load(open("figures/gsn_map/gsn_map.json"))
  m, p = cycle_map.params(cycle_map.walking(doc)[0], doc["model"])
  ix, mx = biped.Index.of(m), rollout.put_model(m)
  lay = stability.layout(m, ix)
  s = midswing.settled(m, mx, ix, lay, p, 12.0, lay.slow)
  scale = jnp.asarray(lay.scale)
  x, d = s["x"], 0.3 * scale * jax.random.normal(jax.random.PRNGKey(0), s["x"].shape)
  starts = jnp.stack([x, x, x, x + d])
  t0 = float(s["template"][1].time)
  push = rollout.Push(
    force=jnp.array([0.0, 0.0, 1.0, 0.0]), t_start=jnp.full(4, t0 + 0.1), duration=jnp.full(4, 0.1)
  )  # fmt: skip
  xs, found, _ = (np.asarray(a) for a in midswing.transients(s["P"], starts, push, 3))
  assert found.all()
  np.testing.assert_array_equal(xs[:, 0], np.asarray(starts))
  np.testing.assert_array_equal(xs[0], xs[1])  # same start, no push: the same run
  dev = np.linalg.norm(np.asarray(poincare.wrap(xs[2] - xs[0], lay.periodic)) / lay.scale, axis=-1)
  assert dev[0] == 0.0 and dev[1] > 0.5  # the push moves the state by band units
  back, _, _ = (
    np.asarray(a) for a in midswing.transients(s["P"], starts[::-1], jax.tree.map(lambda a: a[::-1], push), 3)
  )
  np.testing.assert_allclose(back[::-1], xs, atol=1e-5)
