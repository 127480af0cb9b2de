"""The Python API: run a sweep, a study or a walk from a notebook and get the results as arrays.

    import mjxwalk
    res = mjxwalk.run_sweep("sweeps/tiny.toml", out="results/tiny")
    res.summary["reset"]["forward"]["mean_tolerated_N"]
    df = res.to_pandas()                      # one row per case (needs pandas)
    again = mjxwalk.load_results("results/tiny")

A config is a path to a TOML file, a dict holding such a document, or a spec.SweepSpec. Every
argument is checked as the command line checks it (checks.py, spec.py): a bad one raises one of
the project's errors (ValueError subclasses: checks.ArgumentError, spec.SpecError,
budget.ResourceError) or sweep.SweepError, naming the argument, the value and what is allowed.
"""

import dataclasses
import json
import os

from mjxwalk.base import checks, spec
from mjxwalk.core import rollout
from mjxwalk.engine import study, sweep
from mjxwalk.results import analysis, store
from mjxwalk.robot import ground, walk


@dataclasses.dataclass(frozen=True)
class Results:
  """A finished sweep folder, read back: `cases` holds one numpy array per results.csv column
  (N,) (strings as str), `tolerance` the tolerance curves (a list of dicts), `summary` the
  headline numbers beside the paper's and `manifest` how it ran."""

  folder: str
  cases: dict
  tolerance: list
  summary: dict
  manifest: dict

  def to_pandas(self):
    """The case table as a pandas.DataFrame (pandas is optional: `pip install pandas`)."""
    import pandas

    return pandas.DataFrame(self.cases)

  def tolerance_to_pandas(self):
    """The tolerance curves as a pandas.DataFrame, numbers as floats."""
    import pandas

    df = pandas.DataFrame(self.tolerance)
    for col in ("duration_s", "phase_rad", "monotone_N", "max_tolerated_N"):
      df[col] = df[col].astype(float)
    return df


def _spec(config, preset=None, protocol=None) -> spec.SweepSpec:
  if preset is not None and (not isinstance(preset, str) or preset not in spec.PRESETS):
    raise spec.SpecError(f"preset {preset!r} is not allowed; allowed: {', '.join(spec.PRESETS)}")
  if protocol is not None and not isinstance(protocol, dict):
    raise checks.ArgumentError(f"protocol must be a dict of [protocol] settings, got {protocol!r}")
  if not isinstance(config, (spec.SweepSpec, dict, str, os.PathLike)):
    raise checks.ArgumentError(f"config must be a TOML file's path, a dict or a spec.SweepSpec, got {config!r}")
  if isinstance(config, spec.SweepSpec):
    if preset or protocol:
      doc = config.to_dict()
      raise spec.SpecError(f"{doc['name']}: preset and protocol apply to a config file or dict, not a SweepSpec")
    return config
  if isinstance(config, dict):
    try:
      doc = json.loads(json.dumps(config))  # a copy the overrides may change
    except (TypeError, ValueError) as e:
      raise spec.SpecError(f"<dict>: not a TOML-like document of tables, strings and numbers ({e})") from None
    if not isinstance(doc.setdefault("protocol", {}), dict):
      raise spec.SpecError(f"<dict>: [protocol] must be a table, got {doc['protocol']!r}")
    doc["protocol"].update(spec.PRESETS[preset] if preset else {}, **({"preset": preset} if preset else {}))
    doc["protocol"].update(protocol or {})
    return spec.parse(doc, "<dict>")
  return spec.load(os.fspath(config), protocol, preset=preset)


def load_results(folder) -> Results:
  """A finished sweep folder (results.csv or results.csv.gz, tolerance.csv, summary.json,
  manifest.json) as Results; SweepError if it is not one."""
  folder = checks.path("folder", folder)
  path = store.results_path(folder)
  if path is None:
    raise sweep.SweepError(f"{folder} holds no results.csv: run the sweep to the end (or --resume it) first")
  with open(os.path.join(folder, "summary.json")) as f:
    summary = json.load(f)
  with open(os.path.join(folder, "manifest.json")) as f:
    manifest = json.load(f)
  return Results(
    folder=folder,
    cases=store.read_results_csv(path),
    tolerance=analysis.read_tolerance(folder),
    summary=summary,
    manifest=manifest,
  )


def run_sweep(
  config,
  out,
  *,
  preset: str = None,
  protocol: dict = None,
  resume: bool = False,
  weights=None,
  progress: bool = True,
  traces=None,
  model: str = "",
  force: bool = False,
) -> Results:
  """Runs a sweep into folder `out` (as `mjxwalk sweep`) and returns its Results. protocol:
  [protocol] settings that replace the config's; resume: continue an interrupted sweep in out;
  model: a shipped robot (spec.MODELS; default the config's model.file), an MJCF file's path or a
  robot card's (.toml, docs/robots.md);
  traces: a folder of traced programs kept between runs (the command line's is
  MJXWALK_CACHE/traces), so that a second run of the same shapes skips tracing; force: run past
  the size guard (budget.py), as --force."""
  out, weights, traces = (
    checks.path("out", out),
    checks.path("weights", weights, True),
    checks.path("traces", traces, True),
  )
  resume, progress, force = (
    checks.flag(n, v) for n, v in (("resume", resume), ("progress", progress), ("force", force))
  )
  sp = _spec(config, preset, protocol)
  name = _model_file(model) if model else ""
  man = sweep.run(sp, out, resume=resume, weights=weights, progress=progress, traces=traces, model=name, force=force)
  if man["status"] != "done":
    raise sweep.SweepError(f"sweep {man['status']}: run again with resume=True to continue")
  return load_results(out)


def run_study(
  config,
  out,
  *,
  preset: str = None,
  protocol: dict = None,
  resume: bool = False,
  weights=None,
  progress: bool = True,
  force: bool = False,
) -> list:
  """Runs a parameter study into `out` (as `mjxwalk study`); returns study.csv's rows (dicts)."""
  out, weights = checks.path("out", out), checks.path("weights", weights, True)
  resume, progress, force = (
    checks.flag(n, v) for n, v in (("resume", resume), ("progress", progress), ("force", force))
  )
  sp = _spec(config, preset, protocol)
  if not sp.params:
    raise spec.SpecError(f"{sp.name}: a study needs a [params] grid (e.g. K0, alpha, anneal, omega0)")
  doc = study.run(sp, out, resume=resume, weights=weights, progress=progress, force=force)
  if doc["status"] != "done":
    raise sweep.SweepError(f"study {doc['status']}: run again with resume=True to continue")
  return study.read_rows(os.path.join(out, "study.csv"))


def run_walk(seconds: float = 20.0, model: str = spec.DEFAULT_ROBOT, **options) -> walk.WalkResult:
  """One MJX walk from the default start on a robot (spec.MODELS, an MJCF file or a robot card) (walk.walk's options:
  push, ground, reset, K0, ...), seconds in (0, MAX_WALK_S]."""
  return walk.walk(checks.number("seconds", seconds, 0.0, MAX_WALK_S, positive=True), model=_model_file(model),
                   **_walk_options(options))  # fmt: skip


MAX_WALK_S = 3600.0  # the longest run_walk
_WALK_KEYS = dict(generator=("dmp", "pattern"), ground=tuple(ground.GROUNDS), reset=(0.0, 1.0), reset_until=(0.0, 1e6))


def _walk_options(options: dict) -> dict:
  """run_walk's options checked: walk.walk's own and the controller's values (spec.PARAMS)."""
  out = {}
  for k, v in options.items():
    if k in ("generator", "ground"):
      out[k] = checks.choice(k, v, _WALK_KEYS[k])
    elif k in spec.PARAMS or k in ("reset", "reset_until", "vx", "slope_deg"):
      lo, hi = spec.PARAMS.get(k) or _WALK_KEYS.get(k) or ((-2.0, 2.0) if k == "vx" else (-30.0, 30.0))
      out[k] = checks.number(k, v, lo, hi)
    elif k == "trace_every":
      out[k] = checks.integer(k, v, 1, 10000)
    elif k == "weights":
      out[k] = checks.path(k, v, optional=True)
    elif k == "push":
      if v is not None and not isinstance(v, rollout.Push):
        raise checks.ArgumentError(f"push must be a rollout.Push or None, got {v!r}")
      out[k] = v
    else:
      allowed = ", ".join(
        ["generator", "ground", "push", "reset", "slope_deg", "trace_every", "vx", "weights", *spec.PARAMS]
      )
      raise checks.ArgumentError(f"run_walk has no option {k!r}; allowed: {allowed}")
  return out


def _model_file(model: str) -> str:
  """A shipped robot's file, the absolute path of an MJCF file, or a robot card's (.toml) runtime
  MJCF (card.runtime_model); spec.SpecError naming what is wrong."""
  if str(model).endswith(".toml"):
    from mjxwalk.robot import card

    return card.runtime_model(card.load(str(model)))
  return spec.robot_path(model)
