"""Resource guards: a config that cannot fit is refused before anything is built, in one line
naming the largest axis, its count and the estimate; a just-allowed one passes."""

import os
import time

import pytest

from mjxwalk import cli
from mjxwalk.base import spec
from mjxwalk.results import budget
from mjxwalk.results.cases import case_count, case_table

GRID = """name = "g"
[grid]
force_N = {{forward = {forward}, backward = [1.0]}}
phase_rad = {phases}
duration_s = [0.1]
"""


def _config(tmp_path, forward, phases="[1.0, 2.0]"):
  p = tmp_path / "c.toml"
  p.write_text(GRID.format(forward=forward, phases=phases))
  return str(p)


def test_a_typod_step_is_refused_at_once_naming_the_axis(tmp_path, capsys):
  path = _config(tmp_path, "{start = 0.1, stop = 40.0, step = 0.000001}")
  t0 = time.perf_counter()
  why = (
    r"grid.force_N.forward: .* make 39,900,001 values \(their cases alone at least 2.4 GB of memory\); at most 100,000"
  )
  with pytest.raises(spec.SpecError, match=why):
    spec.load(path)
  assert time.perf_counter() - t0 < 1.0
  out = str(tmp_path / "out")
  assert cli.main(["sweep", path, "--out", out]) == 2
  assert "39,900,001 values" in capsys.readouterr().err and not os.path.exists(out)


def test_too_many_cases_are_refused_before_the_folder_is_made(tmp_path, capsys):
  path = _config(tmp_path, "{start = 0.1, stop = 40.0, step = 0.001}", "{start = 0.0, stop = 6.28, step = 0.0001}")
  sp = spec.load(path)
  assert case_count(sp) == 2 * 62801 * (39901 + 1)  # counted, not built
  out = str(tmp_path / "out")
  assert cli.main(["sweep", path, "--out", out]) == 2
  err = capsys.readouterr().err
  assert "5,011,771,004 cases (largest axis grid.phase_rad with 62,801 values)" in err
  assert "at most 50,000,000" in err and not os.path.exists(out)


def test_refusal_weighs_the_estimate_against_the_free_memory():
  s = budget.size(cases=1000, gaits=4, phases=250, largest=("grid.phase_rad", 250), per_snapshot=2**20, slots=10)
  assert s.snapshot_bytes == 1000 * 2**20 and s.batch_bytes == 10 * 2**20 and s.host_bytes == 1000 * 64
  assert budget.refusal(s) == ""  # nothing known, nothing refused
  assert budget.refusal(s, host_free=2 * 2**30) == ""  # 0.99 GB of 2 GB
  why = budget.refusal(s, host_free=2**30)  # on the CPU the snapshots are host memory
  assert why.startswith("this run needs about 0.99 GB of host memory for 1,000 cases and 1,000 snapshots")
  assert "largest axis grid.phase_rad with 250 values" in why and "1.00 GB is free" in why
  assert budget.refusal(s, host_free=2**30, device_free=4 * 2**30) == ""  # a GPU holds them
  assert "of device memory" in budget.refusal(s, host_free=2**30, device_free=2**30)


def test_the_shipped_configs_pass_the_guard_and_their_count_is_their_table():
  from mjxwalk.engine import guards

  for name in ("quick", "fig3_paper_cpu", "million"):
    sp = spec.load(f"sweeps/{name}.toml")
    guards.sweep(sp)  # raises if refused
    if name != "million":
      assert case_count(sp) == case_table(sp)["force"].size


def test_every_search_and_limit_cycle_command_refuses_before_it_starts(tmp_path, capsys, monkeypatch):
  """calibrate, design-reset and reset-trial past the case limit; prc, basins and stability past the free memory (a
  machine with 2 MB free, stood in); each exits 2 in one line and writes nothing."""
  from mjxwalk.base import host

  out = str(tmp_path / "o")
  cmds = [
    (
      ["calibrate", "sweeps/calibrate_k0.toml", "--population", "100000"],
      "53,500,000 cases (largest axis search.population",
    ),
    (["design-reset", "--population", "4096", "--phases", "720"], "50,135,040 cases (largest axis --population"),
    (["reset-trial", "--population", "4096", "--phases", "720"], "168,099,840 cases (largest axis --population"),
  ]
  for argv, why in cmds:
    assert cli.main([*argv, "--out", out]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and why in err[0] and "--force" in err[0] and not os.path.exists(out)
  monkeypatch.setattr(host, "free_memory", lambda: (2 * 2**20, None))
  from mjxwalk.cycle import phase_response, stability

  def never(*a, **k):
    raise AssertionError("the run started past its guard")

  monkeypatch.setattr(phase_response, "prc", never)
  monkeypatch.setattr(phase_response, "basins", never)
  monkeypatch.setattr(stability, "analyse", never)
  for argv in (["prc", "--phases", "720"], ["basins", "--n", "401"], ["stability", "--repeats", "100000"]):
    assert cli.main([*argv, "--out", out]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "of host memory" in err[0] and "2.0 MB is free" in err[0] and not os.path.exists(out)
