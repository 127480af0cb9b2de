"""Does a run's place in a vmapped batch change its result on this machine? The mid-stance return
map (with reset, the default robot, frozen adaptation, the full state) from the same starts, run
as a batch of their own, as the first lanes of a large batch and as its last lanes, and as the last
lanes of a batch of 2 * poincare.PAIR_CHUNK (what the ladder, the measured decay and the difference
pairs now use). Prints the medians and writes OUT/lanes.json (the distance of each start's return
from its return in a batch of its own, band units over the fitted components) with provenance.json.

  python scripts/batch_lanes.py --out figures/batch_lanes [--timestep 0.00025] [--n 64] [--big 768]

About 6 minutes on 2 CPU cores at the defaults."""

import argparse
import os
import sys
import time

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.base import files, host
from mjxwalk.cli import provenance
from mjxwalk.core import biped
from mjxwalk.cycle import midswing, poincare, stability


def main(argv=None) -> int:
  ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  ap.add_argument("--out", required=True)
  ap.add_argument("--timestep", type=float, default=0.00025)
  ap.add_argument("--n", type=int, default=64, help="starts (lanes of each group)")
  ap.add_argument("--big", type=int, default=768, help="lanes of the large batch")
  ap.add_argument("--settle", type=float, default=20.0)
  a = ap.parse_args(argv)
  if not 1 <= a.n <= a.big // 2:
    ap.error(f"--n {a.n}: must be 1 to --big / 2 ({a.big // 2})")
  if a.n > 2 * poincare.PAIR_CHUNK:
    ap.error(f"--n {a.n}: must be at most {2 * poincare.PAIR_CHUNK} (a batch of 2 * PAIR_CHUNK holds them)")
  state, t0 = provenance.code_state(), time.time()
  m, ix, mx, p = midswing.gait_at(biped.DEFAULT_MODEL, a.timestep, reset=True)
  lay = stability.layout(m, ix)
  mask = np.array(lay.names) != "phi_ref"
  s0 = midswing.settled(m, mx, ix, lay, p, a.settle, mask)
  if s0 is None:
    print("the gait fell in its settle", file=sys.stderr)
    return 1
  x, scale = np.asarray(s0["x"]), np.asarray(lay.scale)
  starts = x + 0.05 * scale * np.random.default_rng(0).standard_normal((a.n, x.size)) * mask
  f = jax.jit(jax.vmap(s0["Pn"]))

  def returns(batch):
    return np.asarray(f(jnp.asarray(batch))[0])

  def band(y, ref):
    return np.linalg.norm((np.asarray(poincare.wrap(y - ref, lay.periodic)) / scale)[:, mask], axis=1)

  pad = lambda k: np.repeat(x[None], k, 0)
  alone = returns(starts)
  again = returns(starts)
  big = returns(np.concatenate([starts, pad(a.big - 2 * a.n), starts]))
  chunk = 2 * poincare.PAIR_CHUNK
  last_chunk = returns(np.concatenate([pad(chunk - a.n), starts]))[-a.n :]
  groups = dict(
    alone_again=band(again, alone),
    first_of_big=band(big[: a.n], alone),
    last_of_big=band(big[-a.n :], alone),
    last_of_chunk=band(last_chunk, alone),
  )
  stat = lambda v: dict(median=float(np.median(v)), max=float(v.max()), over_0_5=int((v > 0.5).sum()))
  summary = {k: stat(v) for k, v in groups.items()}
  out = dict(
    timestep_s=a.timestep, n=a.n, big=a.big, chunk=chunk, device=host.device_name(),
    band_units=summary, per_start={k: np.round(v, 5).tolist() for k, v in groups.items()},
  )  # fmt: skip
  os.makedirs(a.out, exist_ok=True)
  files.write_json(os.path.join(a.out, "lanes.json"), out)
  rec = provenance.record(sys.argv[1:] if argv is None else argv, 0, time.time() - t0, state)
  rec["command"] = " ".join(["python scripts/batch_lanes.py", *rec["argv"]])
  provenance.write(a.out, rec)
  for k, v in summary.items():
    print(f"{k:>14}: median {v['median']:.4f}  max {v['max']:.4f}  over 0.5 band: {v['over_0_5']} of {a.n}")
  return 0


if __name__ == "__main__":
  raise SystemExit(main())
