"""Is this machine's XLA:CPU right on the nested sum that jaxlib 0.10.2 miscompiled? The minimal
case (`sum_n p * (sum_k w * v)`, w shared by every lane) at several batch sizes, each in a fresh
process: as JAX runs it alone (YNNPACK fusions as the jaxlib has them) and as mjxwalk runs it (its
import applies mjxwalk.base.xla_guard first). Also `dmp.forcing` itself, vmapped with shared weights.
Writes OUT/canary.json (wrong lanes and the first wrong lane per batch size and setting) with
provenance.json, and prints a line per setting.

  python scripts/compiler_canary.py --out figures/compiler/jaxlib-0.10.2

About 30 seconds on 2 CPU cores."""

import argparse
import json
import os
import subprocess
import sys
import time

LANES = (327, 328, 768, 1024)

PROBE = r"""
import json, sys
import numpy as np
if sys.argv[1] == "mjxwalk":
  import mjxwalk  # noqa: F401  (the guard, before the backend starts)
import jax, jax.numpy as jnp
from importlib import metadata
import os
guard = __import__("mjxwalk").xla_guard.describe() if sys.argv[1] == "mjxwalk" else "mjxwalk not imported"
out = dict(jaxlib=metadata.version("jaxlib"), xla_flags=os.environ.get("XLA_FLAGS", ""), guard=guard, lanes={})
nested = jax.jit(lambda p, v, w: jnp.sum(p * jnp.sum(w * v[:, :, None, :], -1), -1))
for b in json.loads(sys.argv[2]):
  rng = np.random.default_rng(b)
  p = rng.normal(size=(b, 4, 25)).astype(np.float32)
  v = rng.normal(size=(b, 4, 2)).astype(np.float32)
  w = rng.normal(size=(4, 25, 2)).astype(np.float32)
  got = np.asarray(nested(p, v, w))
  want = np.einsum("bkn,bkn->bk", p.astype(np.float64), np.einsum("knj,bkj->bkn", w, v.astype(np.float64)))
  bad = np.flatnonzero(np.abs(got - want).max(-1) > 1e-3 * (1 + np.abs(want).max()))
  if sys.argv[1] == "mjxwalk":  # the shipped forcing too, vmapped over b lanes with its shared weights
    from mjxwalk import demo, dmp
    d = demo.load_weights()
    j = d.y_m.shape[0]
    phi = rng.uniform(-10, 10, (b, j)).astype(np.float32)
    f = np.asarray(jax.jit(jax.vmap(lambda ph: dmp.forcing(d, ph, jnp.ones(j))))(phi))
    small = np.concatenate([np.asarray(jax.jit(jax.vmap(lambda ph: dmp.forcing(d, ph, jnp.ones(j))))(phi[lo : lo + 64]))
                            for lo in range(0, b, 64)])
    forcing_bad = int((np.abs(f - small).max(-1) > 1e-4 * (1 + np.abs(small).max())).sum())
  else:
    forcing_bad = None
  out["lanes"][str(b)] = dict(wrong=int(bad.size), first_wrong=int(bad[0]) if bad.size else None,
                              forcing_wrong_against_64_at_a_time=forcing_bad)
print(json.dumps(out))
"""


def probe(setting: str) -> dict:
  env = {k: v for k, v in os.environ.items() if k != "XLA_FLAGS"}
  r = subprocess.run(
    [sys.executable, "-c", PROBE, setting, json.dumps(LANES)], capture_output=True, text=True, env=env, timeout=600
  )
  if r.returncode != 0:
    return dict(error=r.stderr.strip().splitlines()[-1:])
  return json.loads(r.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
  ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  ap.add_argument("--out", required=True)
  a = ap.parse_args(argv)
  from mjxwalk.base import files, host
  from mjxwalk.cli import provenance

  state, t0 = provenance.code_state(), time.time()
  out = dict(processor=host.processor(), settings={s: probe(s) for s in ("jax alone", "mjxwalk")})
  os.makedirs(a.out, exist_ok=True)
  files.write_json(os.path.join(a.out, "canary.json"), out)
  rec = provenance.record(sys.argv[1:] if argv is None else argv, 0, time.time() - t0, state)
  rec["command"] = " ".join(["python scripts/compiler_canary.py", *rec["argv"]])
  provenance.write(a.out, rec)
  for s, v in out["settings"].items():
    wrong = {b: r["wrong"] for b, r in v.get("lanes", {}).items()}
    print(f"{s:>10}: {v.get('guard', v.get('error'))}; wrong lanes by batch {wrong}")
  return 0


if __name__ == "__main__":
  raise SystemExit(main())
