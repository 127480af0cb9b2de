"""The stream: the host loop of stream compaction over a fixed batch of slots.

Each window every slot runs `window_steps` physics steps (the kernel); the finished cases (fell,
tolerated, converged or out of time) leave, pending cases take their slots (refill), and every
`chunk` finished cases are written as one part file. An empty slot idles on a walking snapshot,
unpushed. A case's outcome depends on its own inputs only, so the order and layout of the batch
do not change results.
"""

import collections
import contextlib
import dataclasses
import os
import time

import jax
import jax.numpy as jnp
import numpy as np

from mjxwalk.engine import programs
from mjxwalk.results import store


@dataclasses.dataclass(frozen=True)
class Stream:
  """What the stream works with: the compiled kernel and its fixed inputs, the case table, the
  batch's size and layout, the protocol's counts, and where part files go."""

  kernel: object  # (mx, gp, slots) -> slots a window later (programs.precompile)
  mx: object  # mjx.Model, replicated
  gp: object  # ControllerParams (G,), replicated
  snaps: programs.Snapshots  # replicated
  cases: dict  # cases.case_table
  chunk: int  # slots, and cases per part file
  case_sh: object  # the slots' sharding
  window_steps: int
  max_windows: int  # a case still running after this many windows is a timeout
  steps_after: int
  converge_strikes: int
  chunks_dir: str
  part_name: object  # part number -> file name
  spec_hash: str  # the sweep's identity, carried by every part file
  tail: int = 0  # > 0: with nothing pending and at most this many cases in flight, go on with this many slots
  tail_job: object = None  # programs.Job compiling the tail's kernel: (times, kernel)

  def put(self, a):
    """An array laid out as the slots are."""
    return jax.device_put(jnp.asarray(a), self.case_sh)


class _Queue:
  """The pending cases, handed out to slots; `rest` is the case an empty slot idles on."""

  def __init__(self, pending):
    self.left = collections.deque(pending)
    self.rest = pending[0] if pending else 0

  def take(self, free):
    """(take, idx, src) for the free slots (C,) bool: which get a case, its id (-1: none), and
    the case whose snapshot each slot starts from."""
    new = [self.left.popleft() for _ in range(min(int(free.sum()), len(self.left)))]
    idx = np.full(free.size, -1, np.int64)
    idx[np.flatnonzero(free)[: len(new)]] = new
    take = idx >= 0
    return take, idx, np.where(take, idx, self.rest)


def _refill(st: Stream, slots, retire, take, idx, src):
  """refill: the slots where retire is set restart from their case's snapshot (src), pushed when
  take is set, empty (no case) otherwise."""
  c = st.cases
  return programs.refill(
    st.snaps,
    slots,
    st.put(retire),
    st.put(idx.astype(np.int32)),
    st.put(c["gait"][src]),
    st.put(c["phase"][src]),
    st.put(np.where(take, c["force"][src], 0.0).astype(np.float32)),
    st.put(c["duration"][src]),
    jnp.int32(st.steps_after),
    jnp.int32(st.converge_strikes),
  )


def _to_tail(st: Stream, slots, idx, active):
  """(slots, idx, kernel) on st.tail slots: the cases in flight first, then copies (no case)."""
  kernel = st.tail_job.result()[1]  # (raises its compile's errors, if any)
  live = np.flatnonzero(active)
  keep = np.concatenate([live, np.full(st.tail - live.size, live[0])])
  idx = np.where(np.arange(st.tail) < live.size, idx[keep], -1)
  slots = jax.device_put(programs.compact(slots, st.put(keep.astype(np.int32))), st.case_sh)
  return slots.replace(case=st.put(idx.astype(np.int32))), idx, kernel


class _Parts:
  """Finished cases buffered until a part file's worth (`chunk`) is in, then written."""

  def __init__(self, st: Stream, part0: int):
    self.st, self.part, self.written = st, part0, 0
    self.buf = {k: [] for k in ("case",) + store.CHUNK_FIELDS}

  def add(self, res, done):
    for k, name in enumerate(store.CHUNK_FIELDS):
      self.buf[name].append(np.asarray(res[2 + k])[done])
    self.buf["case"].append(res[0][done])

  def size(self):
    return sum(a.size for a in self.buf["case"])

  def flush(self):
    arrays = {k: np.concatenate(v) for k, v in self.buf.items()}
    arrays["fall_time"] = arrays["fall_time"].astype(np.float32)
    store.write_part(os.path.join(self.st.chunks_dir, self.st.part_name(self.part)), arrays, self.st.spec_hash)
    self.part += 1
    self.written += 1
    self.buf = {k: [] for k in self.buf}


def run(st: Stream, pending, part0: int = 0, stop_after_parts: int = None, bar=None) -> dict:
  """Runs the pending cases (ids, in queue order) to their outcomes, writing part files from
  number part0 on; returns after stop_after_parts files if given. bar: a tqdm-like progress bar
  (update(n)). Returns the stream's statistics (for the manifest)."""
  queue, n_slots, kernel = _Queue(pending), st.chunk, st.kernel
  take, idx, src = queue.take(np.ones(n_slots, bool))  # every slot starts empty, then fills
  slots = _refill(st, programs.empty_slots(st.snaps, n_slots, st.put), np.ones(n_slots, bool), take, idx, src)
  parts = _Parts(st, part0)
  log, t_tail, t_first, slot_steps, busy_steps = [], 0.0, None, 0, 0
  t_start = time.perf_counter()
  try:
    while True:
      active = idx >= 0  # the slots' cases as last set on the host (refill), not read back
      if not active.any():
        break
      if st.tail_job is not None and active.sum() <= st.tail < n_slots and not queue.left and st.tail_job.done():
        t0, n_slots = time.perf_counter(), st.tail
        slots, idx, kernel = _to_tail(st, slots, idx, active)
        active = idx >= 0
        t_tail += time.perf_counter() - t0
      tw = time.perf_counter()
      slots = kernel(st.mx, st.gp, slots)
      res = jax.device_get(programs.harvest(slots, st.max_windows))
      slot_steps += n_slots * st.window_steps
      busy_steps += int(active.sum()) * st.window_steps
      log.append((n_slots, int(active.sum()), round(time.perf_counter() - tw, 4)))
      t_first = time.perf_counter() - tw if t_first is None else t_first
      case_np, done_np = res[0], res[1] & (res[0] >= 0)
      parts.add(res, done_np)
      if bar is not None:
        bar.update(int(done_np.sum()))
      if parts.size() and (parts.size() >= st.chunk or (not queue.left and not (active & ~done_np).any())):
        parts.flush()
        if stop_after_parts is not None and parts.written >= stop_after_parts:
          break
      if done_np.any() or not queue.left:
        # Every retired slot restarts from a snapshot, an empty one unpushed: a fallen robot left to
        # thrash would hold the vmapped constraint solver at its iteration limit for the whole batch.
        retire = done_np | (case_np < 0)
        take, new_idx, src = queue.take(retire)
        keep_idx = np.where(retire & ~take, -1, case_np)  # retired slots with nothing new go empty
        idx = np.where(take, new_idx, keep_idx)
        slots = _refill(st, slots.replace(case=st.put(keep_idx.astype(np.int32))), retire, take, idx, src)
  except BaseException:  # a signal, Ctrl-C or a failed write: keep the cases finished so far
    if parts.size():
      with contextlib.suppress(OSError):
        parts.flush()
    raise
  wall = time.perf_counter() - t_start
  tail_pre = st.tail_job.result()[0] if st.tail_job is not None else None  # none left compiling behind our back
  return dict(
    stream_s=wall,
    first_window_s=t_first,
    windows=len(log),
    slot_steps=int(slot_steps),
    busy_steps=int(busy_steps),
    env_steps_per_s=slot_steps / wall if wall > 0 else None,
    slot_utilisation=busy_steps / slot_steps if slot_steps else None,
    tail_slots=st.tail or None,
    tail_switch_s=t_tail,
    tail_precompile=tail_pre,
    window_log=dict(columns=["slots", "cases", "seconds"], rows=log),
  )
