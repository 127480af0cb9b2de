"""The perturbation sweep engine (DESIGN.md, paper Sec. IV).

For each gait (condition x controller parameters) the robot walks once from the default start to
its steady gait; the full state (mjx.Data + controller state) is snapshotted when phi_ref first
crosses each target phase; every case (force, direction, duration at that phase) starts from its
snapshot. Cases run in fixed-size chunks, vmapped and sharded over all local devices, in time
windows until every case in the chunk is done (fell, or walked `steps_after` more steps). The pure
part (`settle`, `run_chunk`) knows no files; `run` is the shell: chunks written atomically,
resumable, a progress line, a manifest.
"""

import dataclasses
import functools
import hashlib
import json
import os
import subprocess
import sys
import time

import jax
import jax.numpy as jnp
import numpy as np
from jax.sharding import Mesh, NamedSharding, PartitionSpec

from mjxwalk import biped, rollout, spec as spec_mod, walk
from mjxwalk.controller import ControllerParams

STATUS = ("tolerated", "fell", "diverged", "unvisited", "no_gait", "timeout")
TOLERATED, FELL, DIVERGED, UNVISITED, NO_GAIT, TIMEOUT = range(len(STATUS))
CHUNK_FIELDS = ("status", "steps", "fall_time", "fall_cause")


# ----------------------------------------------------------------------------- pure core


def _tree_index(tree, *idx):
  return jax.tree.map(lambda a: a[idx], tree)


@functools.partial(jax.jit, static_argnames=("ix", "settle_steps", "window_steps"))
def settle(m, ix, p: ControllerParams, cs, d, phases, settle_steps: int, window_steps: int):
  """Walks one gait to steady state, then snapshots (cs, d) at each target phase (P,).

  Returns (ok, snap_cs, snap_d, visited (P,), summary of the settling walk). A phase is visited
  when phi_ref advances continuously across it (not jumped over by a reset) in the window after
  settle_steps; ok is False when the robot fell before the window ended.
  """
  sm, cs, d, _ = rollout.rollout(m, ix, p, cs, d, rollout.no_push(), n_steps=settle_steps, max_strikes=8)
  n_p = phases.shape[0]
  stack = lambda x: jax.tree.map(lambda a: jnp.broadcast_to(a, (n_p,) + a.shape), x)
  dt = p.dt

  def tick(carry, _):
    cs, d, snap_cs, snap_d, visited, sm = carry
    cs2, d2, _, _ = rollout.physics_tick(m, ix, p, cs, d, rollout.no_push())
    sm = rollout._bookkeep(ix, sm, cs, cs2, d2)
    prev, cur = cs.cpg.phi_ref, cs2.cpg.phi_ref
    delta = jnp.mod(cur - prev, 2 * jnp.pi)
    smooth = jnp.abs(delta - cs.cpg.omega_hat * dt) < 1e-3  # no reset jump on this tick
    hit = ~visited & smooth & (jnp.mod(phases - prev, 2 * jnp.pi) < delta) & (jnp.mod(phases - prev, 2 * jnp.pi) > 0)
    take = lambda new, old: jnp.where(hit.reshape((n_p,) + (1,) * (old.ndim - 1)), new, old)
    snap_cs = jax.tree.map(lambda o, n: take(jnp.broadcast_to(n, o.shape), o), snap_cs, cs2)
    snap_d = jax.tree.map(lambda o, n: take(jnp.broadcast_to(n, o.shape), o), snap_d, d2)
    return (cs2, d2, snap_cs, snap_d, visited | hit, sm), None

  carry = (cs, d, stack(cs), stack(d), jnp.zeros(n_p, bool), sm)
  (_, _, snap_cs, snap_d, visited, sm), _ = jax.lax.scan(tick, carry, None, length=window_steps)
  return ~sm.fell, snap_cs, snap_d, visited, sm


@functools.partial(jax.jit, static_argnames=("ix", "window_steps", "max_windows"))
def run_chunk(m, ix, gait_p: ControllerParams, snap_cs, snap_d, gait, phase, force, duration,
              steps_after, window_steps: int, max_windows: int):
  """Runs a chunk of cases (C,) from their snapshots until all are done or max_windows pass.

  gait_p and snap_* carry leading axes (G,) and (G, P); gait, phase index them per case; force
  (signed, N) and duration (s) define each push, which starts at the snapshot's time. Returns
  (status, steps, fall_time since the push, fall_cause), each (C,).
  """
  cs = _tree_index(snap_cs, gait, phase)
  d = _tree_index(snap_d, gait, phase)
  p = _tree_index(gait_p, gait)
  push = rollout.Push(force=force, t_start=d.time, duration=duration)
  sm = jax.vmap(lambda t0: rollout.init_summary(1, t0, steps_after))(d.time)
  run = jax.vmap(lambda p, cs, d, push, sm: rollout.rollout(m, ix, p, cs, d, push, n_steps=window_steps,
                                                            max_strikes=1, sm=sm)[:3])

  def cond(c):
    k, _, _, sm = c
    return (k < max_windows) & ~jnp.all(sm.done())

  def body(c):
    k, cs, d, sm = c
    sm, cs, d = run(p, cs, d, push, sm)
    return k + 1, cs, d, sm

  _, _, _, sm = jax.lax.while_loop(cond, body, (jnp.int32(0), cs, d, sm))
  status = jnp.where(sm.steps >= steps_after, TOLERATED,
           jnp.where(sm.fall_cause == biped.FALL_DIVERGED, DIVERGED, jnp.where(sm.fell, FELL, TIMEOUT)))
  return status, sm.steps, sm.fall_time - sm.t0, sm.fall_cause


# ----------------------------------------------------------------------------- case table


def case_table(sp: spec_mod.SweepSpec):
  """All cases in a fixed order (gait, phase, duration, direction, force): dict of (N,) arrays."""
  rows = dict(gait=[], phase=[], duration=[], direction=[], force=[])
  for g in range(len(sp.gaits())):
    for pi in range(len(sp.phases)):
      for dur in sp.durations:
        for di, dname in enumerate(sp.directions):
          sign = 1.0 if dname == "forward" else -1.0
          for f in sp.forces[dname]:
            rows["gait"].append(g)
            rows["phase"].append(pi)
            rows["duration"].append(dur)
            rows["direction"].append(di)
            rows["force"].append(sign * f)
  return dict(gait=np.array(rows["gait"], np.int32), phase=np.array(rows["phase"], np.int32),
              duration=np.array(rows["duration"], np.float32), direction=np.array(rows["direction"], np.int32),
              force=np.array(rows["force"], np.float32))


def gait_params(sp: spec_mod.SweepSpec, weights=None):
  """(stacked ControllerParams (G,), list of per-gait params) for the spec's gaits."""
  ps = []
  for cond, vals in sp.gaits():
    ps.append(walk.default_params("dmp", weights, reset=1.0 if cond == "reset" else 0.0, **vals))
  return jax.tree.map(lambda *a: jnp.stack(a), *ps), ps


# ----------------------------------------------------------------------------- shell


def _sharding(n_cases):
  devs = jax.local_devices()
  mesh = Mesh(np.array(devs), ("cases",))
  return NamedSharding(mesh, PartitionSpec("cases")), NamedSharding(mesh, PartitionSpec()), len(devs)


def spec_hash(sp: spec_mod.SweepSpec) -> str:
  return hashlib.sha256(json.dumps(sp.to_dict(), sort_keys=True).encode()).hexdigest()[:16]


def _git_revision():
  try:
    here = os.path.dirname(os.path.abspath(__file__))
    return subprocess.run(["git", "-C", here, "rev-parse", "HEAD"], capture_output=True, text=True,
                          timeout=5).stdout.strip() or None
  except Exception:
    return None


def _versions():
  import mujoco
  import matplotlib
  from mjxwalk import __version__
  return dict(mjxwalk=__version__, jax=jax.__version__, mujoco=mujoco.__version__, numpy=np.__version__,
              matplotlib=matplotlib.__version__, python=sys.version.split()[0])


def device_name():
  d = jax.local_devices()
  return f"{len(d)} x {d[0].device_kind} ({d[0].platform})"


class Progress:
  """A one-line progress report on stderr: chunks, cases, cases/s and ETA."""

  def __init__(self, total_cases, enabled=True):
    self.total, self.done, self.t0, self.enabled = total_cases, 0, time.perf_counter(), enabled
    self.rate_cases, self.rate_t = 0, 0.0

  def update(self, n, wall):
    self.done += n
    self.rate_cases += n
    self.rate_t += wall
    if not self.enabled:
      return
    rate = self.rate_cases / max(self.rate_t, 1e-9)
    eta = (self.total - self.done) / max(rate, 1e-9)
    bar = "#" * int(30 * self.done / max(self.total, 1))
    sys.stderr.write(f"\r  [{bar:<30s}] {self.done}/{self.total} cases  {rate:,.0f} cases/s  ETA {eta:,.0f} s ")
    sys.stderr.flush()
    if self.done >= self.total:
      sys.stderr.write("\n")


def _write_npz(path, **arrays):
  tmp = path + ".tmp.npz"
  np.savez(tmp, **arrays)
  os.replace(tmp, path)


def _write_json(path, doc):
  tmp = path + ".tmp"
  with open(tmp, "w") as f:
    json.dump(doc, f, indent=1, default=float)
  os.replace(tmp, path)


class SweepError(RuntimeError):
  """A sweep that cannot start (e.g. an output folder holding other results)."""


def run(sp: spec_mod.SweepSpec, out: str, resume: bool = False, weights=None, progress: bool = True,
        model: str = "biped.xml", stop_after_chunks: int = None) -> dict:
  """Runs a sweep into folder `out` (results.csv, chunks/, manifest.json, summary.json/.md).

  resume: continue a sweep of the same config in `out`, skipping its finished chunks. Without it,
  a folder that already holds chunks is an error (nothing is overwritten). stop_after_chunks:
  stop after running this many chunks (to test resuming). Returns the manifest.
  """
  from mjxwalk import analysis
  t_all = time.perf_counter()
  chunks_dir = os.path.join(out, "chunks")
  man_path = os.path.join(out, "manifest.json")
  h = spec_hash(sp)
  if os.path.exists(man_path):
    with open(man_path) as f:
      old = json.load(f)
    if old.get("spec_hash") != h:
      raise SweepError(f"{out} holds results of another config ({old.get('spec', {}).get('name')!r}); "
                       f"choose another --out")
    if not resume:
      raise SweepError(f"{out} already holds results of this sweep; pass --resume to continue it, "
                       f"or choose another --out")
  os.makedirs(chunks_dir, exist_ok=True)

  m = biped.load_model(model)
  ix = biped.Index.of(m)
  gp, plist = gait_params(sp, weights)
  n_g = len(plist)
  cases = case_table(sp)
  n_cases = cases["force"].size
  case_sh, repl, n_dev = _sharding(n_cases)
  chunk = int(np.ceil(sp.chunk / n_dev) * n_dev)
  n_chunks = int(np.ceil(n_cases / chunk))
  manifest = dict(spec=sp.to_dict(), spec_hash=h, versions=_versions(), device=device_name(), devices=n_dev,
                  git_revision=_git_revision(), cases=int(n_cases), chunk=chunk, chunks=n_chunks,
                  status="running", timings={})
  _write_json(man_path, manifest)

  # Steady gaits and snapshots, all gaits vmapped in one program.
  t0 = time.perf_counter()
  starts = [walk.start(m, p) for p in plist]
  mx = rollout.put(m, starts[0][1], starts[0][2])[0]
  ds = [rollout.put(m, q, v)[1] for _, q, v in starts]
  cs0 = jax.tree.map(lambda *a: jnp.stack(a), *[s[0] for s in starts])
  d0 = jax.tree.map(lambda *a: jnp.stack(a), *ds)
  phases = jnp.asarray(sp.phases, jnp.float32)
  settle_steps = int(round(sp.settle_s / m.opt.timestep))
  window_steps = int(round(1.3 / m.opt.timestep))  # one stride of the slowest gait and a margin
  ok, snap_cs, snap_d, visited, settle_sm = jax.vmap(
      lambda p, cs, d: settle(mx, ix, p, cs, d, phases, settle_steps, window_steps))(gp, cs0, d0)
  ok, visited = np.asarray(ok), np.asarray(visited)
  manifest["timings"]["settle_s"] = time.perf_counter() - t0
  manifest["gaits"] = [dict(condition=c, params=v, steady=bool(ok[g]), phases_visited=int(visited[g].sum()))
                       for g, (c, v) in enumerate(sp.gaits())]

  runnable = ok[cases["gait"]] & visited[cases["gait"], cases["phase"]]
  run_idx = np.flatnonzero(runnable)
  win = int(round(sp.window_s / m.opt.timestep))
  max_windows = int(np.ceil(sp.horizon_s / sp.window_s))
  snap_cs, snap_d, gp_dev = jax.device_put((snap_cs, snap_d, gp), repl)
  n_run_chunks = int(np.ceil(run_idx.size / chunk))
  bar = Progress(run_idx.size, progress)
  t_chunks, compile_s, ran = [], None, 0
  for k in range(n_run_chunks):
    path = os.path.join(chunks_dir, f"chunk_{k:06d}.npz")
    idx = run_idx[k * chunk:(k + 1) * chunk]
    if os.path.exists(path):
      bar.update(idx.size, 0.0)
      continue
    if stop_after_chunks is not None and ran >= stop_after_chunks:
      break
    pad = np.concatenate([idx, np.full(chunk - idx.size, idx[-1] if idx.size else 0)])
    args = [jax.device_put(jnp.asarray(cases[name][pad]), case_sh) for name in ("gait", "phase", "force", "duration")]
    tc = time.perf_counter()
    out_arrays = run_chunk(mx, ix, gp_dev, snap_cs, snap_d, *args, jnp.int32(sp.steps_after), window_steps=win,
                           max_windows=max_windows)
    out_arrays = [np.asarray(a)[: idx.size] for a in jax.device_get(out_arrays)]
    wall = time.perf_counter() - tc
    if compile_s is None:
      compile_s = wall
    else:
      t_chunks.append(wall)
    _write_npz(path, case=idx, **dict(zip(CHUNK_FIELDS, out_arrays)))
    ran += 1
    bar.update(idx.size, wall)

  finished = all(os.path.exists(os.path.join(chunks_dir, f"chunk_{k:06d}.npz")) for k in range(n_run_chunks))
  manifest["timings"].update(first_chunk_s=compile_s, chunk_median_s=float(np.median(t_chunks)) if t_chunks else None,
                             total_s=time.perf_counter() - t_all)
  manifest["cases_run"] = int(run_idx.size)
  if not finished:
    manifest["status"] = "interrupted"
    _write_json(man_path, manifest)
    return manifest
  table = assemble(sp, cases, ok, visited, run_idx, chunks_dir, n_run_chunks)
  write_results_csv(os.path.join(out, "results.csv"), sp, table)
  manifest["status"] = "done"
  manifest["timings"]["total_s"] = time.perf_counter() - t_all
  _write_json(man_path, manifest)
  analysis.write_summary(out, sp, table, manifest)
  return manifest


def assemble(sp, cases, ok, visited, run_idx, chunks_dir, n_chunks):
  """The full case table with outcomes: runnable cases from the chunk files, the rest marked."""
  n = cases["force"].size
  status = np.where(ok[cases["gait"]], UNVISITED, NO_GAIT).astype(np.int32)
  steps = np.zeros(n, np.int32)
  fall_time = np.full(n, np.nan, np.float32)
  fall_cause = np.zeros(n, np.int32)
  for k in range(n_chunks):
    with np.load(os.path.join(chunks_dir, f"chunk_{k:06d}.npz"), allow_pickle=False) as z:
      c = z["case"]
      status[c], steps[c], fall_cause[c] = z["status"], z["steps"], z["fall_cause"]
      fall_time[c] = np.where(np.isfinite(z["fall_time"]), z["fall_time"], np.nan)
  return dict(cases, status=status, steps=steps, fall_time=fall_time, fall_cause=fall_cause)


RESULT_COLUMNS = ("case", "condition", "params", "phase_rad", "duration_s", "direction", "force_N", "status",
                  "steps_after", "fall_time_s", "fall_cause")


def write_results_csv(path, sp, table):
  """One row per case; `params` is `name=value;...` for the swept controller parameters."""
  gaits = sp.gaits()
  tmp = path + ".tmp"
  with open(tmp, "w") as f:
    f.write(",".join(RESULT_COLUMNS) + "\n")
    for i in range(table["force"].size):
      cond, vals = gaits[table["gait"][i]]
      params = ";".join(f"{k}={v:g}" for k, v in sorted(vals.items()))
      ft = table["fall_time"][i]
      f.write(f"{i},{cond},{params},{sp.phases[table['phase'][i]]:.4f},{table['duration'][i]:.4f},"
              f"{sp.directions[table['direction'][i]]},{table['force'][i]:.4f},{STATUS[table['status'][i]]},"
              f"{table['steps'][i]},{'' if np.isnan(ft) else f'{ft:.4f}'},"
              f"{biped.FALL_CAUSES[table['fall_cause'][i]]}\n")
  os.replace(tmp, path)


def read_results_csv(path):
  """The results table of write_results_csv as a dict of numpy arrays (strings kept as str)."""
  with open(path) as f:
    header = f.readline().strip().split(",")
    rows = [line.rstrip("\n").split(",") for line in f]
  cols = {h: [r[i] for r in rows] for i, h in enumerate(header)}
  num = ("phase_rad", "duration_s", "force_N")
  out = {h: (np.array([float(x) for x in v]) if h in num else np.array(v)) for h, v in cols.items()}
  out["steps_after"] = np.array([int(x) for x in cols["steps_after"]])
  out["fall_time_s"] = np.array([float(x) if x else np.nan for x in cols["fall_time_s"]])
  return out
