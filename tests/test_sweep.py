"""The sweep engine: resume, determinism, sharding, diverged cases, refusing to overwrite."""

import json
import os
import pathlib
import subprocess
import sys

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from mjxwalk import cli, plots
from mjxwalk.base import aot, host, spec
from mjxwalk.engine import programs, sweep
from mjxwalk.results import cases, store
from mjxwalk.robot import gait

ROOT = os.path.join(os.path.dirname(__file__), "..")
TINY = os.path.join(ROOT, "sweeps", "tiny.toml")


def outcomes(folder):
  with open(os.path.join(folder, "results.csv")) as f:
    return f.read()


@pytest.fixture(scope="module")
def tiny():
  return spec.load(TINY)


@pytest.fixture(scope="module")
def full_run(tiny, tmp_path_factory):
  out = str(tmp_path_factory.mktemp("full"))
  # the traces the commands keep: one trace and compile serves every tiny sweep of the run
  man = sweep.run(tiny, out, progress=False, traces=cli.runtime.trace_folder())
  assert man["status"] == "done"
  return out


def test_the_tiny_sweep_with_replicates(full_run, tiny, tmp_path):
  """Numerical replicates through the engine, resumed from the plain run's first pass (its part
  files reused): results.csv is the plain run's byte for byte; replicates.csv holds R-1 rows per
  boundary case, each push (1 + k eps) times its case's; summary.json carries an interval on every
  mean and ratio that holds each replicate's value."""
  import dataclasses
  import json
  import math
  import shutil

  from mjxwalk.base.status import Status
  from mjxwalk.engine import replicates

  rep = str(tmp_path / "rep")
  shutil.copytree(full_run, rep)
  man = sweep.run(
    dataclasses.replace(tiny, replicates=3), rep, resume=True, progress=False, traces=cli.runtime.trace_folder()
  )
  assert man["status"] == "done" and man["replicates"]["replicates"] == 3
  assert outcomes(full_run) == outcomes(rep)
  assert not os.path.exists(os.path.join(full_run, "replicates.csv"))
  res = store.read_results_csv(os.path.join(rep, "results.csv"))
  table = dict(cases.case_table(tiny), status=np.array([int(Status.of(s)) for s in res["status"]]))
  base = replicates.boundary_cases(table)
  assert man["replicates"]["boundary_cases"] == base.size > 0
  lines = open(os.path.join(rep, "replicates.csv")).read().splitlines()
  assert lines[0] == "case,k,force_N,status,steps_after" and len(lines) == 1 + 2 * base.size
  for line in lines[1:]:
    c, k, f = line.split(",")[:3]
    assert math.isclose(float(f), float(res["force_N"][int(c)]) * (1 + int(k) * 1e-3), rel_tol=1e-6, abs_tol=1e-6)
  doc = json.load(open(os.path.join(rep, "summary.json")))
  assert doc["replicates"]["replicates"] == 3 and doc["replicates"]["method"]
  for cond in ("reset", "no_reset"):
    for d in ("forward", "backward"):
      e = doc[cond][d]
      lo, hi = e["mean_tolerated_N_interval"]
      assert len(e["mean_tolerated_N_replicates"]) == 3 and e["mean_tolerated_N_replicates"][0] == e["mean_tolerated_N"]
      assert all(lo <= x <= hi for x in e["mean_tolerated_N_replicates"])
  assert doc["ratios"]["forward"]["first_fall_interval"] is not None


def test_results_have_every_case_and_outcomes(full_run, tiny):
  res = store.read_results_csv(os.path.join(full_run, "results.csv"))
  assert res["case"].size == cases.case_table(tiny)["force"].size
  st = set(res["status"])
  assert "tolerated" in st and "fell" in st and "unvisited" in st  # reset jumps over some phases
  assert (res["status"][res["condition"] == "no_reset"] != "unvisited").all()
  with open(os.path.join(full_run, "manifest.json")) as f:
    man = json.load(f)
  for key in ("spec", "versions", "device", "git_revision", "timings", "cases"):
    assert key in man
  # the process's age when the sweep started: this test process's, a while before now
  assert (
    0 < man["timings"]["before_run_s"] < host.process_age() - man["timings"]["total_s"] + 0.05
  )  # /proc: 10 ms ticks
  with open(os.path.join(full_run, "summary.json")) as f:
    summ = json.load(f)
  for cond in ("reset", "no_reset"):
    for d in ("forward", "backward"):
      assert summ[cond][d]["mean_tolerated_N"] is not None
  assert summ["cases"] == 32 and summ["wall_s"] > 0 and summ["device"]


def test_same_config_twice_is_identical(full_run, tiny, tmp_path, monkeypatch):
  """The same config again, its cases entering in the table's order instead of the hardest push
  first: the same results."""
  monkeypatch.setattr(sweep, "queue_order", lambda cases, pending: list(pending))
  sweep.run(tiny, str(tmp_path), progress=False, traces=cli.runtime.trace_folder())
  assert outcomes(tmp_path) == outcomes(full_run)


def test_queue_order_is_the_hardest_push_first():
  table = dict(
    force=np.array([1.0, -4.0, 2.0, 4.0, 2.0], np.float32), duration=np.array([0.1, 0.1, 0.1, 0.1, 0.3], np.float32)
  )
  assert cases.queue_order(table, [0, 1, 2, 3, 4]) == [4, 1, 3, 2, 0]  # N s: 0.6, 0.4, 0.4 (table order), 0.2, 0.1
  assert cases.queue_order(table, [4, 0, 2]) == [4, 2, 0] and cases.queue_order(table, []) == []


@pytest.mark.slow
def test_tail_on_fewer_slots_is_identical(full_run, tmp_path):
  """tail_chunk: once nothing is pending and few cases run, the stream goes on with fewer slots
  (the cases in flight gathered into them): the same results, in fewer slot-steps. The stream
  never waits for the tail's compile, so the second run (its programs compiled) shows the switch."""
  sp = spec.load(TINY, dict(tail_chunk=4))
  for k in range(2):
    man = sweep.run(sp, str(tmp_path / f"run{k}"), progress=False)
    assert outcomes(tmp_path / f"run{k}") == outcomes(full_run)
  slots = [row[0] for row in man["timings"]["window_log"]["rows"]]
  assert slots[0] == 8 and slots[-1] == 4 and man["timings"]["tail_slots"] == 4
  with open(os.path.join(full_run, "manifest.json")) as f:
    assert man["timings"]["slot_steps"] < json.load(f)["timings"]["slot_steps"]


def assert_same_outcomes_other_rounding(ref_dir, run_dir):
  """Every case of run_dir ends as in ref_dir (status, steps, fall cause), its falls a few ticks
  apart but not all at the same tick: the same sweep in another rounding."""
  a = store.read_results_csv(os.path.join(ref_dir, "results.csv"))
  b = store.read_results_csv(os.path.join(run_dir, "results.csv"))
  for k in ("status", "steps_after", "fall_cause"):
    np.testing.assert_array_equal(a[k], b[k])
  fell = a["status"] == "fell"
  dt = np.abs(a["fall_time_s"][fell] - b["fall_time_s"][fell])
  assert dt.max() < 0.05 and dt.max() > 0


@pytest.mark.slow
def test_gpu_levers_and_layout(full_run, tmp_path, monkeypatch):
  """What a single-GPU sweep runs, on the CPU: protocol.linalg = "inline" reaches the settle and
  the kernel (the step's factorizations written out: another rounding, so fall times move by a
  few ticks) and gives the same outcomes on this grid; matmul_precision reaches the programs
  traced in the sweep's threads; solver_loop and line_search = "scan" (the solver's loops kept,
  the same arithmetic) reach every program and are left out of the results' identity. None
  changes the identity of results run without them (the committed runs' spec_hash). The layout a
  single GPU gets (programs.sharding plain: that device's, no mesh; the CPU keeps its mesh), with
  the settle on the CPU: each program (the settle, the stream's kernel, the tail's, all kept)
  traces MJX's step once, batched inside its loop, so physics.forward runs in Python three times
  in the whole sweep."""
  from mjxwalk.core import physics

  with open(os.path.join(ROOT, "tests", "data", "spec_hashes.json")) as f:  # the committed runs' identities
    for name, h in json.load(f).items():
      assert sweep.spec_hash(gait.with_model(spec.load(os.path.join(ROOT, "sweeps", f"{name}.toml")))) == h
  loops = dict(solver_loop="scan", line_search="scan")
  sp = spec.load(TINY, dict(linalg="inline", matmul_precision="highest", settle_device="cpu", tail_chunk=4, **loops))
  assert sweep.spec_hash(sp) != sweep.spec_hash(spec.load(TINY))
  assert sweep.spec_hash(spec.load(TINY, loops)) == sweep.spec_hash(spec.load(TINY))
  with open(os.path.join(full_run, "manifest.json")) as f:
    assert json.load(f)["spec"]["linalg"] == "mjx"  # the default, "auto", as it ran on the CPU
  assert isinstance(programs.sharding()[0], jax.sharding.NamedSharding)  # the CPU: a mesh
  case_sh, _, n_dev = programs.sharding(plain=True)
  assert n_dev == 1 and isinstance(case_sh, jax.sharding.SingleDeviceSharding)
  plain = programs.sharding
  monkeypatch.setattr(programs, "sharding", lambda devs=None, plain_=None: plain(devs, True))
  calls = []
  forward = physics.forward
  monkeypatch.setattr(physics, "forward", lambda m, d, *a: calls.append(a) or forward(m, d, *a))
  aot._MEMO.clear()
  man = sweep.run(sp, str(tmp_path / "run"), progress=False, traces=str(tmp_path / "traces"))
  assert calls == [("inline", physics.Loops("scan", "scan"))] * 3  # the kernel, the settle, the tail
  assert {k: man["spec"][k] for k in loops} == loops
  assert len(os.listdir(tmp_path / "traces")) == 3  # the settle, the kernel and the tail's, kept
  assert_same_outcomes_other_rounding(full_run, tmp_path / "run")

  dot = lambda: str(jax.jit(lambda x: x @ x).trace(np.ones((2, 2), np.float32)).jaxpr)
  with programs.matmul_precision("highest"):
    assert "HIGHEST" in programs.Job(dot).result()
  assert "HIGHEST" not in programs.Job(dot).result()


@pytest.mark.slow
def test_float64_sweep(full_run, tmp_path):
  """protocol.dtype = "float64": the whole loop in double precision, in the sweep's threads too
  (programs.numerics), whatever the caller's x64 setting; on this grid the same outcomes as float32,
  its falls a few ticks apart; results of their own identity (float32 keeps the committed hash)."""
  sp = spec.load(TINY, dict(dtype="float64"))
  assert sweep.spec_hash(sp) != sweep.spec_hash(spec.load(TINY))
  assert sweep.spec_hash(spec.load(TINY, dict(dtype="float32"))) == sweep.spec_hash(spec.load(TINY))
  with programs.numerics("default", "float64"):
    assert programs.Job(lambda: jnp.zeros(1).dtype).result() == np.float64
  assert programs.Job(lambda: jnp.zeros(1).dtype).result() == np.float32
  man = sweep.run(sp, str(tmp_path / "run"), progress=False)
  assert man["status"] == "done" and man["spec"]["dtype"] == "float64"
  assert not jax.config.jax_enable_x64  # the caller's setting is left as it was
  assert_same_outcomes_other_rounding(full_run, tmp_path / "run")


def test_auto_linalg_is_inline_on_a_gpu_only():
  """protocol.linalg "auto" (the default) becomes "inline" on a GPU, "mjx" elsewhere; the values
  named in a config are kept. The hash of "auto" on the CPU is that of "mjx"."""
  tiny = spec.load(TINY)
  assert tiny.linalg == "auto"
  assert programs.resolve_linalg(tiny, "gpu").linalg == "inline"
  assert programs.resolve_linalg(tiny, "cpu").linalg == "mjx"
  for named in ("mjx", "inline"):
    assert programs.resolve_linalg(spec.load(TINY, dict(linalg=named)), "gpu").linalg == named
  assert sweep.spec_hash(tiny) == sweep.spec_hash(spec.load(TINY, dict(linalg="mjx")))


def test_cpu_batches_stay_below_the_size_xla_cpu_hangs_on():
  """host.batch_slots: a chunk rounded up to the devices, and on the CPU at most CPU_MAX_SLOTS a
  device, below the size XLA's CPU runtime hung on; a GPU's is left as asked."""
  assert host.batch_slots(9, 2, "cpu") == 10
  assert host.batch_slots(8192, 2, "cpu") == 2 * host.CPU_MAX_SLOTS < 2 * host.CPU_HANG_SLOTS
  assert host.batch_slots(9440, 1, "cpu") == host.CPU_MAX_SLOTS
  assert host.batch_slots(8192, 1, "gpu") == 8192 and host.batch_slots(8191, 4, "gpu") == 8192


def test_kernel_opt_level_reaches_xla():
  """protocol.kernel_opt_level: "auto" is LLVM level 1 on a GPU and XLA's own elsewhere, a number
  is that level; the options reach XLA's compile (one it does not know is refused there), and they
  are not part of the results' identity."""
  assert programs.kernel_compiler_options("auto", "gpu") == (("xla_backend_optimization_level", 1),)
  assert programs.kernel_compiler_options("auto", "cpu") == () == programs.kernel_compiler_options("default", "gpu")
  assert programs.kernel_compiler_options(3, "cpu") == (("xla_backend_optimization_level", 3),)
  prog = aot.trace(jax.jit(lambda x: jnp.sin(x) * 2), (jnp.ones(3),), {}, None)
  assert np.allclose(prog.compile(programs.kernel_compiler_options(0, "cpu"))(jnp.ones(3)), 2 * np.sin(1.0))
  with pytest.raises(Exception, match="xla_no_such_option"):
    prog.compile((("xla_no_such_option", 1),))
  assert sweep.spec_hash(spec.load(TINY)) == sweep.spec_hash(spec.load(TINY, dict(kernel_opt_level=2)))


@pytest.mark.slow
def test_traced_programs_from_the_folder_give_the_same_results(full_run, tmp_path):
  """traces: the first run traces the settle and the kernels (the tail's too) and writes them;
  the next (as a new process) loads them, with no tracing, and gives the same results."""
  sp = spec.load(TINY, dict(tail_chunk=4))
  folder = tmp_path / "traces"
  mans = []
  for k in range(2):
    aot._MEMO.clear()  # as a new process: nothing loaded yet
    mans.append(sweep.run(sp, str(tmp_path / f"run{k}"), progress=False, traces=str(folder)))
    assert outcomes(tmp_path / f"run{k}") == outcomes(full_run)
  t0, t1 = mans[0]["timings"], mans[1]["timings"]
  assert t0["traces_loaded"] == dict(settle=False, kernel=False) and t0["tail_precompile"]["advance_loaded"] is False
  assert t1["traces_loaded"] == dict(settle=True, kernel=True) and t1["tail_precompile"]["advance_loaded"] is True
  assert sorted(f.split("-")[0] for f in os.listdir(folder)) == ["advance", "advance", "settle_gaits"]


def test_trace_folder_keys_and_repairs(tmp_path):
  """aot.trace: the same function, static arguments and shapes load the program written before
  (the same numbers as jit); another static value or shape gets a program of its own; a file
  that cannot be read is traced anew and replaced."""
  f = jax.jit(lambda x, n, scale=1.0: jnp.cumsum(x * scale)[-n:], static_argnames=("n", "scale"))
  x = jnp.arange(6.0)
  run = lambda x, n, scale: aot.trace(f, (x,), {"n": n, "scale": scale}, str(tmp_path))
  first = run(x, 2, 3.0)
  np.testing.assert_array_equal(first.compile()(x), f(x, 2, scale=3.0))
  aot._MEMO.clear()
  again = run(x, 2, 3.0)
  assert (first.hit, again.hit) == (False, True) and again.out_info.shape == (2,)
  np.testing.assert_array_equal(again.compile()(x), f(x, 2, scale=3.0))
  for other in (run(x, 3, 3.0), run(x, 2, 2.0), run(jnp.arange(7.0), 2, 3.0)):
    assert other.hit is False
  assert len(os.listdir(tmp_path)) == 4
  for p in tmp_path.iterdir():
    p.write_bytes(b"not a program")
  aot._MEMO.clear()
  repaired = run(x, 2, 3.0)
  assert repaired.hit is False
  np.testing.assert_array_equal(repaired.compile()(x), f(x, 2, scale=3.0))
  assert sorted(p.stat().st_size > 100 for p in tmp_path.iterdir()) == [False, False, False, True]  # it alone rewritten


def test_interrupted_then_resumed_is_identical(full_run, tiny, tmp_path):
  man = sweep.run(tiny, str(tmp_path), progress=False, traces=cli.runtime.trace_folder(), stop_after_parts=1)
  assert man["status"] == "interrupted"
  parts = os.listdir(tmp_path / "chunks")
  assert len(parts) == 1 and not (tmp_path / "results.csv").exists()
  # a half-written file left by a kill is not a part
  (tmp_path / "chunks" / ".part_000001.npz.tmp.npz").write_bytes(b"garbage")
  man = sweep.run(tiny, str(tmp_path), progress=False, traces=cli.runtime.trace_folder(), resume=True)
  assert man["status"] == "done"
  assert outcomes(tmp_path) == outcomes(full_run)


def test_refuses_to_overwrite(full_run, tiny):
  before = outcomes(full_run)
  with pytest.raises(sweep.SweepError, match="--resume"):
    sweep.run(tiny, full_run, progress=False)
  other = spec.parse({"name": "other", "grid": {"force_N": [1.0], "phase_rad": [1.0]}})
  with pytest.raises(sweep.SweepError, match="another config"):
    sweep.run(other, full_run, progress=False)
  assert outcomes(full_run) == before


def test_diverged_case_is_recorded_and_isolated(full_run, tmp_path):
  """A 1e9 N push blows the physics up: 'diverged', and its neighbours' outcomes do not change."""
  doc = {
    "name": "tiny",
    "protocol": {"settle_s": 3.0, "steps_after": 4, "horizon_s": 4.0, "chunk": 8, "window_s": 0.5},
    "grid": {
      "force_N": {"forward": [0.0, 4.0, 30.0, 1e9], "backward": [2.0]},
      "phase_rad": [0.7, 2.7, 4.2, 6.0],
      "duration_s": [0.1],
    },
    "model": {"file": "biped.xml"},  # tiny.toml's robot
  }
  sp = spec.parse(doc)
  sweep.run(sp, str(tmp_path), progress=False, traces=cli.runtime.trace_folder())  # the tiny sweep's programs
  new = store.read_results_csv(os.path.join(tmp_path, "results.csv"))
  old = store.read_results_csv(os.path.join(full_run, "results.csv"))
  big = new["force_N"] == 1e9
  ran = big & (new["status"] != "unvisited")
  assert ran.any() and (new["status"][ran] == "diverged").all()
  assert (new["fall_cause"][ran] == "diverged").all()
  key = lambda r, i: (r["condition"][i], r["phase_rad"][i], r["force_N"][i])
  old_by = {key(old, i): (old["status"][i], old["steps_after"][i]) for i in range(old["case"].size)}
  for i in np.flatnonzero(~big):
    assert old_by[key(new, i)] == (new["status"][i], new["steps_after"][i])


@pytest.mark.slow
def test_four_devices_give_the_same_results(full_run, tmp_path):
  """The batch sharded over 4 forced CPU devices gives the results of the run on the tests' devices.
  The kernel was compiled for the slots' layout: no call copies a slot array to another layout.
  (The stream's tail on fewer slots: test_tail_on_fewer_slots_is_identical, in the slow set.)"""
  env = dict(os.environ, XLA_FLAGS="--xla_force_host_platform_device_count=4", JAX_PLATFORMS="cpu")
  code = (
    "import json, sys; from mjxwalk import aot, spec, sweep; import jax; assert len(jax.devices()) == 4\n"
    "moved, laid = [], aot.laid_out\n"
    "def counted(c):\n"
    "  want, call = jax.tree.leaves(c.input_shardings[0], is_leaf=lambda w: w is None), laid(c)\n"
    "  return lambda *a: moved.extend(x.shape for x, w in zip(jax.tree.leaves(a), want)\n"
    "                                 if w is not None and x.size and x.sharding != w) or call(*a)\n"
    "aot.laid_out = counted\n"
    f"m = sweep.run(spec.load({TINY!r}), {str(tmp_path / 'all')!r}, progress=False); print(m['devices'])\n"
    "print(moved)"
  )
  r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=900)
  assert r.returncode == 0, r.stderr[-3000:]
  assert r.stdout.strip().splitlines()[-2:] == ["4", "[]"]  # devices; no copies
  assert outcomes(tmp_path / "all") == outcomes(full_run)


@pytest.mark.slow  # 1 min; test_interrupted_then_resumed_is_identical resumes in the default set
def test_killed_then_resumed_is_identical(full_run, tmp_path):
  """`mjxwalk sweep` killed (SIGKILL) once its first part is on disk, then resumed: same results."""
  import signal
  import time

  out = tmp_path / "killed"
  cmd = [sys.executable, "-m", "mjxwalk.cli", "sweep", TINY, "--out", str(out), "--quiet"]
  proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=dict(os.environ, XLA_FLAGS=""))
  deadline = time.time() + 600
  while time.time() < deadline and proc.poll() is None:
    if (out / "chunks").is_dir() and any(f.startswith("part_") for f in os.listdir(out / "chunks")):
      break
    time.sleep(0.05)
  assert proc.poll() is None, "the sweep finished before it could be killed"
  proc.send_signal(signal.SIGKILL)
  proc.wait()
  assert not (out / "results.csv").exists()
  man = sweep.run(spec.load(TINY), str(out), progress=False, traces=cli.runtime.trace_folder(), resume=True)
  assert man["status"] == "done"
  assert outcomes(out) == outcomes(full_run)


def _free_port():
  import socket

  with socket.socket() as s:
    s.bind(("127.0.0.1", 0))
    return s.getsockname()[1]


@pytest.mark.slow
def test_two_processes_merge_to_the_single_process_result(full_run, tmp_path):
  """Two jax.distributed processes (CPU, one device each), each running its share into one folder:
  process 0 merges them into the results of the single-process run."""
  out = tmp_path / "two"
  env = dict(os.environ, XLA_FLAGS="--xla_force_host_platform_device_count=1", JAX_PLATFORMS="cpu")
  port = _free_port()
  cmd = lambda i: [
    sys.executable,
    "-m",
    "mjxwalk.cli",
    "sweep",
    TINY,
    "--out",
    str(out),
    "--quiet",
    "--coordinator",
    f"127.0.0.1:{port}",
    "--num-processes",
    "2",
    "--process-id",
    str(i),
  ]
  procs = [subprocess.Popen(cmd(i), env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for i in (0, 1)]
  logs = [p.communicate(timeout=900) for p in procs]
  for p, (_, e) in zip(procs, logs):
    assert p.returncode == 0, e[-3000:]
  assert "process 1: its" in logs[1][0]
  parts = os.listdir(out / "chunks")
  assert any(f.startswith("part_p000_") for f in parts) and any(f.startswith("part_p001_") for f in parts)
  assert outcomes(out) == outcomes(full_run)
  assert json.load(open(out / "manifest.json"))["processes"] == 2


@pytest.mark.slow
def test_shares_without_a_shared_folder_merge_by_resume(full_run, tiny, tmp_path):
  """Hosts without a shared folder: each runs its share (--num-processes, no coordinator), the
  chunks are copied together, and a resume merges them into the single-process result."""
  import shutil

  a, b = tmp_path / "a", tmp_path / "b"
  man_a = sweep.run(tiny, str(a), progress=False, process=(0, 2))
  man_b = sweep.run(tiny, str(b), progress=False, process=(1, 2))
  assert man_a["status"] == "interrupted" and man_b["status"] == "share_done"
  for f in os.listdir(b / "chunks"):
    shutil.copy(b / "chunks" / f, a / "chunks" / f)
  man = sweep.run(tiny, str(a), progress=False, resume=True)
  assert man["status"] == "done" and man["timings"]["windows"] == 0  # nothing left to run
  assert outcomes(a) == outcomes(full_run)


def test_compare_counts_differing_cases_and_refuses_other_grids(full_run, tmp_path, capsys):
  """`mjxwalk compare`: a sweep against itself agrees fully; one flipped outcome is counted and
  named, and its map (--plot) colours that one case as tolerated in a only; a sweep of another
  grid is refused by name."""
  import shutil

  from mjxwalk import cli

  code = cli.main(["compare", full_run, full_run, "--json", str(tmp_path / "self.json")])
  doc = json.load(open(tmp_path / "self.json"))
  assert code == 0 and doc["same_outcome"] == 1.0 and doc["cases_differing"] == 0
  assert doc["curves_within_one_step"] == doc["curves"] > 0 and doc["curve_max_gap_N"] == 0.0
  flip = tmp_path / "flip"
  shutil.copytree(full_run, flip)
  lines = (flip / "results.csv").read_text().splitlines()
  k = next(i for i, line in enumerate(lines) if ",tolerated," in line)
  lines[k] = lines[k].replace(",tolerated,", ",fell,")
  (flip / "results.csv").write_text("\n".join(lines) + "\n")
  assert cli.main(["compare", full_run, str(flip), "--json", str(tmp_path / "flip.json")]) == 0
  doc = json.load(open(tmp_path / "flip.json"))
  assert doc["cases_differing"] == 1 and doc["first_differing"] == [int(lines[k].split(",")[0])]
  assert doc["same_outcome"] == 1 - 1 / doc["cases_run_in_both"]
  a, b = (store.read_results_csv(os.path.join(d, "results.csv")) for d in (full_run, flip))
  counts = plots.compare_map(a, b, str(tmp_path / "flip.png"), ("a", "b"))
  assert counts["a tolerated, b fell"] == 1 and counts["b tolerated, a fell"] == counts["fell differently"] == 0
  assert counts["both tolerated"] == int((a["status"] == "tolerated").sum()) - 1
  assert sum(counts.values()) == a["case"].size and os.path.getsize(tmp_path / "flip.png") > 0
  assert cli.main(["compare", full_run, str(flip), "--plot", str(tmp_path / "cli.png")]) == 0
  assert os.path.isfile(tmp_path / "cli.png")
  lines[k] = (
    lines[k].replace(",4.0000,", ",5.0000,") if ",4.0000," in lines[k] else lines[k].replace(",0.0000,", ",1.0000,", 1)
  )
  (flip / "results.csv").write_text("\n".join(lines) + "\n")
  capsys.readouterr()
  assert cli.main(["compare", full_run, str(flip)]) == 2
  assert "not the same grid" in capsys.readouterr().err
  assert cli.main(["compare", full_run, str(tmp_path / "nothing")]) == 2
  assert "has no results.csv" in capsys.readouterr().err


def test_compare_sets_apart_the_cases_rounding_moves(full_run, tmp_path, capsys):
  """`mjxwalk compare A B --rounding C`: a case whose outcome C (A's settings, other rounding)
  changes is rounding-sensitive; B's agreement with A is also given on the other cases."""
  import shutil

  from mjxwalk import cli

  lines = (pathlib.Path(full_run) / "results.csv").read_text().splitlines()
  tol = [i for i, line in enumerate(lines) if ",tolerated," in line]
  assert len(tol) >= 2

  def flipped(name, rows):
    d = tmp_path / name
    shutil.copytree(full_run, d)
    out = [line.replace(",tolerated,", ",fell,") if i in rows else line for i, line in enumerate(lines)]
    (d / "results.csv").write_text("\n".join(out) + "\n")
    return str(d)

  c, b = flipped("c", {tol[0]}), flipped("b", {tol[0], tol[-1]})  # b: one case rounding moves too, one it does not
  assert cli.main(["compare", full_run, b, "--rounding", c, full_run, "--json", str(tmp_path / "r.json")]) == 0
  doc = json.load(open(tmp_path / "r.json"))
  n = doc["cases_run_in_both"]
  assert doc["cases_differing"] == 2 and doc["rounding_sensitive"] == 1
  assert [f["cases_differing"] for f in doc["rounding_floor"]] == [1, 0]
  assert doc["cases_robust"] == n - 1 and doc["cases_differing_robust"] == 1
  assert doc["differing_robust"] == [int(lines[tol[-1]].split(",")[0])]
  assert doc["same_outcome_robust"] == 1 - 1 / (n - 1)
  assert "outside the 1 rounding-sensitive cases" in capsys.readouterr().out
  other = tmp_path / "other"
  shutil.copytree(full_run, other)
  (other / "results.csv").write_text("\n".join(lines[:-1]) + "\n")  # one case fewer
  assert cli.main(["compare", full_run, b, "--rounding", str(other)]) == 2
  assert "not the same grid" in capsys.readouterr().err


@pytest.mark.slow
def test_no_recompile_across_windows_chunks_or_parameter_values(tmp_path):
  """One XLA compile of each sweep kernel (settle_gaits, refill, advance) for a whole sweep of many
  windows and refills over 2 devices, and none for a second sweep of the same shapes with other
  parameter values (K0, alpha): counted in JAX's compile log."""
  text = open(TINY).read()
  cfgs = []
  for k, (k0, alpha) in enumerate([(0.05, 0.8), (0.1, 0.9)]):
    cfgs.append(tmp_path / f"p{k}.toml")
    cfgs[-1].write_text(
      text.replace('condition = ["reset", "no_reset"]', 'condition = ["reset"]')
      + f"\n[params]\nK0 = [{k0}]\nalpha = [{alpha}]\n"
    )
  code = (
    "import jax, sys; jax.config.update('jax_log_compiles', True)\n"
    "from mjxwalk import spec, sweep\n"
    f"for k, c in enumerate({[str(c) for c in cfgs]!r}):\n"
    "  print(f'== sweep {k}', file=sys.stderr, flush=True)\n"
    f"  m = sweep.run(spec.load(c), {str(tmp_path)!r} + f'/out{{k}}', progress=False)\n"
    '  print(f\'windows {m["timings"]["windows"]}\', file=sys.stderr, flush=True)\n'
  )
  env = dict(os.environ, XLA_FLAGS="--xla_force_host_platform_device_count=2", JAX_PLATFORMS="cpu")
  r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=900)
  assert r.returncode == 0, r.stderr[-3000:]
  first, second = r.stderr.split("== sweep 0")[1].split("== sweep 1")
  count = lambda log, f: log.count(f"Compiling jit({f})")
  assert [count(first, f) for f in ("settle_gaits", "refill", "advance")] == [1, 1, 1]
  assert [count(second, f) for f in ("settle_gaits", "refill", "advance")] == [0, 0, 0]
  windows = [int(x.split("windows ")[1].split()[0]) for x in (first, second)]
  assert min(windows) > 3  # several windows, and refills between them


@pytest.mark.slow
def test_converged_exit_gives_the_outcomes_of_the_full_count(tmp_path):
  """converge_strikes: a case back on its steady gait for that many heel strikes in a row is
  tolerated without walking all steps_after: the same status for every case as the full count,
  the unpushed cases retired after exactly converge_strikes strikes (the steady gait is in its
  own band at every strike), and fewer steps run. The settle on the CPU thread changes nothing
  on a CPU machine."""
  text = open(TINY).read().replace("steps_after = 4", "steps_after = 12").replace("horizon_s = 4.0", "horizon_s = 8.0")
  full, conv = (
    spec.parse(spec.tomllib.loads(text)),
    spec.parse(
      spec.tomllib.loads(text.replace("[protocol]", '[protocol]\nconverge_strikes = 4\nsettle_device = "cpu"'))
    ),
  )
  assert sweep.spec_hash(full) != sweep.spec_hash(conv)
  man_f = sweep.run(full, str(tmp_path / "full"), progress=False)
  man_c = sweep.run(conv, str(tmp_path / "conv"), progress=False)
  a = store.read_results_csv(str(tmp_path / "full" / "results.csv"))
  b = store.read_results_csv(str(tmp_path / "conv" / "results.csv"))
  np.testing.assert_array_equal(a["status"], b["status"])
  tol = b["status"] == "tolerated"
  assert (a["steps_after"][tol] == 12).all() and (b["steps_after"][tol] <= 12).all()
  assert (b["steps_after"][tol] < 12).mean() > 0.5  # most are back on their gait well before
  unpushed = tol & (b["force_N"] == 0.0)
  assert unpushed.any() and (b["steps_after"][unpushed] == 4).all()
  fell = b["status"] == "fell"
  np.testing.assert_array_equal(a["steps_after"][fell], b["steps_after"][fell])
  assert man_c["timings"]["busy_steps"] < 0.7 * man_f["timings"]["busy_steps"]


def test_figures_from_a_sweep_folder_and_its_gzipped_copy(full_run, tmp_path):
  """fig3, map and durations from a finished sweep; map from a copy that keeps results.csv.gz only."""
  import gzip
  import shutil

  from mjxwalk import cli

  gz = tmp_path / "gz"
  gz.mkdir()
  shutil.copy(os.path.join(full_run, "tolerance.csv"), gz)
  with open(os.path.join(full_run, "results.csv"), "rb") as f, gzip.open(gz / "results.csv.gz", "wb") as g:
    g.write(f.read())
  for kind, folder in (("fig3", full_run), ("durations", full_run), ("map", full_run), ("map", str(gz))):
    out = tmp_path / f"{kind}_{os.path.basename(folder)}.png"
    assert cli.main(["figure", kind, folder, "--out", str(out)]) == 0
    assert out.stat().st_size > 10_000 and out.with_suffix(".pdf").exists()


@pytest.mark.slow
def test_a_damaged_folder_resumes_to_identical_results(full_run, tmp_path, capsys):
  """Part files cut short, emptied, of another sweep, and a stray file of noise, and a manifest that
  is not JSON: --resume names each, moves it aside, runs its cases again and gives the results of
  an undamaged run."""
  import shutil

  out = tmp_path / "damaged"
  shutil.copytree(os.path.join(full_run, "chunks"), out / "chunks")
  parts = sorted(os.listdir(out / "chunks"))
  assert len(parts) >= 3
  raw = (out / "chunks" / parts[0]).read_bytes()
  (out / "chunks" / parts[0]).write_bytes(raw[:100])
  (out / "chunks" / parts[1]).write_bytes(b"")
  with np.load(out / "chunks" / parts[2]) as z:
    foreign = {k: z[k] for k in z.files if k != "meta"}
  store.write_part(str(out / "chunks" / parts[2]), foreign, "another-sweep")
  (out / "chunks" / "part_000099.npz").write_bytes(os.urandom(300))
  (out / "manifest.json").write_text("{not json")
  man = sweep.run(spec.load(TINY), str(out), progress=False, resume=True, traces=cli.runtime.trace_folder())
  assert man["status"] == "done"
  assert outcomes(out) == outcomes(full_run)
  err = capsys.readouterr().err
  assert "manifest.json is damaged" in err and (out / "manifest.json.damaged").read_text() == "{not json"
  for name, why in (
    (parts[0], "unreadable"),
    (parts[1], "unreadable"),
    (parts[2], "it belongs to another sweep"),
    ("part_000099.npz", "unreadable"),
  ):
    assert f"{out / 'chunks' / name}: {why}" in err
  assert sorted(os.listdir(out / "chunks" / store.DAMAGED)) == sorted([parts[0], parts[1], parts[2], "part_000099.npz"])


@pytest.mark.slow
def test_a_full_disk_ends_in_one_line_and_resumes_identically(full_run, tmp_path, capsys, monkeypatch):
  """The second part file's write fails (ENOSPC): one line naming it and the cause, exit 1, the
  first part intact, no temporary file left; once there is space, --resume completes the same."""
  import errno

  from mjxwalk import cli
  from mjxwalk.base import files

  out, calls, savez = tmp_path / "full", [], np.savez

  def full_disk(path, **arrays):
    calls.append(path)
    if len(calls) == 2:
      with open(path, "wb") as f:
        f.write(b"PK\x03\x04 half a part")
      raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), path)
    return savez(path, **arrays)

  monkeypatch.setattr(files.np, "savez", full_disk)
  assert cli.main(["sweep", TINY, "--out", str(out), "--quiet"]) == 1
  line = capsys.readouterr().err.strip().splitlines()[-1]
  assert line.startswith(f"mjxwalk sweep: error: {out / 'chunks' / 'part_000001.npz'}: No space left on device")
  assert "rerun with --resume" in line
  left = [os.path.join(d, f) for d, _, fs in os.walk(out) for f in fs]
  assert not [f for f in left if ".tmp" in f], left
  assert store.finished_cases(store.load_parts(str(out / "chunks"), sweep.spec_hash(spec.load(TINY)), 32))
  with open(out / "manifest.json") as f:
    assert json.load(f)["status"] == "interrupted"
  monkeypatch.setattr(files.np, "savez", savez)
  assert cli.main(["sweep", TINY, "--out", str(out), "--quiet", "--resume"]) == 0
  assert outcomes(out) == outcomes(full_run)


@pytest.mark.slow
def test_sigterm_flushes_marks_interrupted_and_resumes_identically(full_run, tmp_path):
  """`mjxwalk sweep` sent SIGTERM once its first part is on disk: exit 143, one line, the
  manifest marked interrupted; a --resume gives the results of an uninterrupted run."""
  import signal
  import time

  out = tmp_path / "term"
  cmd = [sys.executable, "-m", "mjxwalk.cli", "sweep", TINY, "--out", str(out), "--quiet"]
  proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
  deadline = time.time() + 600
  while time.time() < deadline and proc.poll() is None:
    if (out / "chunks").is_dir() and any(f.startswith("part_") for f in os.listdir(out / "chunks")):
      break
    time.sleep(0.02)
  assert proc.poll() is None, "the sweep finished before it could be stopped"
  proc.send_signal(signal.SIGTERM)
  err = proc.communicate(timeout=120)[1]
  assert proc.returncode == 143, err
  assert err.strip().splitlines()[-1].startswith("mjxwalk sweep: interrupted by SIGTERM; the finished cases are kept")
  with open(out / "manifest.json") as f:
    assert json.load(f)["status"] == "interrupted"
  man = sweep.run(spec.load(TINY), str(out), progress=False, traces=cli.runtime.trace_folder(), resume=True)
  assert man["status"] == "done"
  assert outcomes(out) == outcomes(full_run)


@pytest.mark.slow  # about 3 min: 21 processes
def test_soak_twenty_sigterms_at_random_points_resume_to_identical_results(full_run, tmp_path):
  """The tiny sweep (4 part files) SIGTERMed 20 times at random points (while Python starts, while
  it compiles, between and during part writes), each time resumed: the 21st run finishes, its
  results are those of an uninterrupted run, and no temporary file is left in the folder."""
  import random
  import signal
  import time

  out, rng, kills, codes = tmp_path / "soak", random.Random(7), 0, []
  cmd = [sys.executable, "-m", "mjxwalk.cli", "sweep", TINY, "--out", str(out), "--quiet"]
  while kills < 20:
    resume = ["--resume"] if (out / "manifest.json").exists() else []
    proc = subprocess.Popen(cmd + resume, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(rng.uniform(0.5, 12.0))
    if proc.poll() is None:
      proc.send_signal(signal.SIGTERM)
      kills += 1
    err = proc.communicate(timeout=120)[1]
    codes.append(proc.returncode)
    assert proc.returncode in (0, 143, -signal.SIGTERM), err  # done, stopped by its handler, or before it was set
    if proc.returncode == 0:
      break
  if codes[-1] != 0:
    r = subprocess.run(cmd + ["--resume"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
  assert kills >= 10, codes  # most runs were stopped part-way
  assert outcomes(out) == outcomes(full_run)
  left = [os.path.join(d, f) for d, _, fs in os.walk(out) for f in fs if ".tmp" in f]
  assert not left, left
