"""The Python API: run a sweep, a study or a walk from a notebook and get the results as arrays.

    import mjxwalk
    res = mjxwalk.run_sweep("sweeps/tiny.toml", out="results/tiny")
    res.summary["reset"]["forward"]["mean_tolerated_N"]
    df = res.to_pandas()                      # one row per case (needs pandas)
    again = mjxwalk.load_results("results/tiny")

A config is a path to a TOML file, a dict holding such a document, or a spec.SweepSpec.
"""

import dataclasses
import json
import os

from mjxwalk import analysis, spec, store, study, sweep, walk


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
  if isinstance(config, spec.SweepSpec):
    if preset or protocol:
      doc = config.to_dict()
      raise spec.SpecError(f"{doc['name']}: preset and protocol apply to a config file or dict, not a SweepSpec")
    return config
  if isinstance(config, dict):
    doc = json.loads(json.dumps(config))  # a copy the overrides may change
    doc.setdefault("protocol", {})
    doc["protocol"].update(spec.PRESETS[preset] if preset else {}, **({"preset": preset} if preset else {}))
    doc["protocol"].update(protocol or {})
    return spec.parse(doc, "<dict>")
  return spec.load(os.fspath(config), protocol, preset=preset)


def load_results(folder) -> Results:
  """A finished sweep folder (results.csv or results.csv.gz, tolerance.csv, summary.json,
  manifest.json) as Results; SweepError if it is not one."""
  folder = os.fspath(folder)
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
) -> Results:
  """Runs a sweep into folder `out` (as `mjxwalk sweep`) and returns its Results. protocol:
  [protocol] settings that replace the config's; resume: continue an interrupted sweep in out;
  model: a shipped robot (spec.MODELS; default the config's model.file) or an MJCF file's path;
  traces: a folder of traced programs kept between runs (the command line's is
  MJXWALK_CACHE/traces), so that a second run of the same shapes skips tracing."""
  sp = _spec(config, preset, protocol)
  name = _model_file(model) if model else ""
  man = sweep.run(sp, os.fspath(out), resume=resume, weights=weights, progress=progress, traces=traces, model=name)
  if man["status"] != "done":
    raise sweep.SweepError(f"sweep {man['status']}: run again with resume=True to continue")
  return load_results(out)


def run_study(
  config, out, *, preset: str = None, protocol: dict = None, resume: bool = False, weights=None, progress: bool = True
) -> list:
  """Runs a parameter study into `out` (as `mjxwalk study`); returns study.csv's rows (dicts)."""
  sp = _spec(config, preset, protocol)
  if not sp.params:
    raise spec.SpecError(f"{sp.name}: a study needs a [params] grid (e.g. K0, alpha, anneal, omega0)")
  doc = study.run(sp, os.fspath(out), resume=resume, weights=weights, progress=progress)
  if doc["status"] != "done":
    raise sweep.SweepError(f"study {doc['status']}: run again with resume=True to continue")
  return study.read_rows(os.path.join(os.fspath(out), "study.csv"))


def run_walk(seconds: float = 20.0, model: str = spec.DEFAULT_ROBOT, **options) -> walk.WalkResult:
  """One MJX walk from the default start on a robot (spec.MODELS, or an MJCF file) (walk.walk's options:
  push, ground, reset, K0, ...)."""
  return walk.walk(seconds, model=_model_file(model), **options)


_model_file = spec.robot_path  # a shipped robot's file, or the absolute path of an MJCF file
