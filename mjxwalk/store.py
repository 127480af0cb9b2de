"""The sweep's store on disk: part files of finished cases, the results table (results.csv).

A sweep folder holds chunks/part_NNNNNN.npz (one per `chunk` finished cases, written atomically),
manifest.json and, once every case is in, results.csv and its summaries. Resuming reads which
cases the part files hold; `assemble` joins them into the full table.
"""

import gzip
import os
import re

import numpy as np

from mjxwalk import biped, files
from mjxwalk.status import LABELS, Status

CHUNK_FIELDS = ("status", "steps", "fall_time", "fall_cause")
PART = "part_{:06d}.npz"  # one file per `chunk` finished cases
PART_OF = "part_p{:03d}_{:06d}.npz"  # the same, written by process p of several
_PART_RE = re.compile(r"part_(p\d{3}_)?\d{6}\.npz")


def part_files(chunks_dir):
  """The finished part files in a results folder, in order."""
  return sorted(f for f in os.listdir(chunks_dir) if _PART_RE.fullmatch(f))


def write_part(path, arrays: dict):
  """One part file of finished cases: case ids and CHUNK_FIELDS, written atomically."""
  files.write_npz(path, **arrays)


def finished_cases(chunks_dir) -> set:
  """The case ids the part files in chunks_dir hold."""
  done = set()
  for f in part_files(chunks_dir):
    with np.load(os.path.join(chunks_dir, f), allow_pickle=False) as z:
      done.update(int(c) for c in z["case"])
  return done


def assemble(cases, ok, visited, chunks_dir):
  """The full case table with outcomes: run cases from the part files, the rest marked."""
  n = cases["force"].size
  status = np.where(ok[cases["gait"]], int(Status.UNVISITED), int(Status.NO_GAIT)).astype(np.int32)
  steps = np.zeros(n, np.int32)
  fall_time = np.full(n, np.nan, np.float32)
  fall_cause = np.zeros(n, np.int32)
  for f in part_files(chunks_dir):
    with np.load(os.path.join(chunks_dir, f), allow_pickle=False) as z:
      c = z["case"]
      status[c], steps[c], fall_cause[c] = z["status"], z["steps"], z["fall_cause"]
      fall_time[c] = np.where(np.isfinite(z["fall_time"]), z["fall_time"], np.nan)
  return dict(cases, status=status, steps=steps, fall_time=fall_time, fall_cause=fall_cause)


RESULT_COLUMNS = (
  "case",
  "condition",
  "params",
  "phase_rad",
  "duration_s",
  "direction",
  "force_N",
  "status",
  "steps_after",
  "fall_time_s",
  "fall_cause",
)


def write_results_csv(path, sp, table):
  """One row per case; `params` is `name=value;...` for the swept controller parameters."""
  gaits = sp.gaits()
  with files.atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8") as f:
    f.write(",".join(RESULT_COLUMNS) + "\n")
    for i in range(table["force"].size):
      cond, vals = gaits[table["gait"][i]]
      params = ";".join(f"{k}={v:g}" for k, v in sorted(vals.items()))
      ft = table["fall_time"][i]
      f.write(
        f"{i},{cond},{params},{sp.phases[table['phase'][i]]:.4f},{table['duration'][i]:.4f},"
        f"{sp.directions[table['direction'][i]]},{table['force'][i]:.4f},{LABELS[table['status'][i]]},"
        f"{table['steps'][i]},{'' if np.isnan(ft) else f'{ft:.4f}'},"
        f"{biped.FALL_CAUSES[table['fall_cause'][i]]}\n"
      )


def results_path(folder):
  """A finished sweep folder's results.csv, or its gzipped copy (figures/ keeps those); None if neither."""
  return next(
    (p for p in (os.path.join(folder, f) for f in ("results.csv", "results.csv.gz")) if os.path.isfile(p)), None
  )


def read_results_csv(path):
  """The results table of write_results_csv as a dict of numpy arrays (strings kept as str); a
  path ending in .gz is read through gzip (figures/ keeps its results that way)."""
  with gzip.open(path, "rt") if path.endswith(".gz") else open(path) as f:
    header = f.readline().strip().split(",")
    rows = [line.rstrip("\n").split(",") for line in f]
  cols = {h: [r[i] for r in rows] for i, h in enumerate(header)}
  num = ("phase_rad", "duration_s", "force_N")
  out = {h: (np.array([float(x) for x in v]) if h in num else np.array(v)) for h, v in cols.items()}
  out["steps_after"] = np.array([int(x) for x in cols["steps_after"]])
  out["fall_time_s"] = np.array([float(x) if x else np.nan for x in cols["fall_time_s"]])
  return out
