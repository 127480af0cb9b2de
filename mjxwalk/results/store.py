"""The sweep's store on disk: part files of finished cases, the results table (results.csv).

A sweep folder holds chunks/part_NNNNNN.npz (one per `chunk` finished cases, written atomically,
each carrying the sweep's spec_hash and a checksum), manifest.json and, once every case is in,
results.csv and its summaries. Resuming checks every part file (`load_parts`): a damaged or
foreign one is moved to chunks/damaged/ and its cases run again; `assemble` joins the rest into
the full table.
"""

import gzip
import hashlib
import json
import os
import re

import numpy as np

from mjxwalk.base import files
from mjxwalk.base.status import LABELS, Status
from mjxwalk.core import biped

CHUNK_FIELDS = ("status", "steps", "fall_time", "fall_cause")
PART = "part_{:06d}.npz"  # one file per `chunk` finished cases
PART_OF = "part_p{:03d}_{:06d}.npz"  # the same, written by process p of several
_PART_RE = re.compile(r"part_(p\d{3}_)?\d{6}\.npz")


PART_FORMAT = 1  # the part file's layout: its arrays, and `meta` (JSON: format, spec_hash, cases, checksum)
DAMAGED = "damaged"  # the subfolder of chunks/ that damaged or foreign part files are moved to


class PartError(ValueError):
  """A part file that cannot be used; the message says why."""


def part_files(chunks_dir):
  """The finished part files in a results folder, in order."""
  return sorted(f for f in os.listdir(chunks_dir) if _PART_RE.fullmatch(f))


def _checksum(arrays: dict) -> str:
  h = hashlib.sha256()
  for k in ("case",) + CHUNK_FIELDS:
    a = np.ascontiguousarray(arrays[k])
    h.update(f"{k}:{a.dtype.str}:{a.shape}".encode())
    h.update(a.tobytes())
  return h.hexdigest()


def write_part(path, arrays: dict, spec_hash: str):
  """One part file of finished cases: case ids and CHUNK_FIELDS, with what identifies them (the
  sweep's spec_hash, the count, a checksum), written atomically."""
  meta = dict(format=PART_FORMAT, spec_hash=spec_hash, cases=int(arrays["case"].size), checksum=_checksum(arrays))
  files.write_npz(path, meta=np.array(json.dumps(meta)), **arrays)


def read_part(path, spec_hash: str, n_cases: int) -> dict:
  """A part file's arrays, checked: readable, of this sweep (spec_hash), its checksum right, its
  case ids in 0..n_cases-1 and its statuses known. PartError says what is wrong."""
  try:
    with np.load(path, allow_pickle=False) as z:
      arrays = {k: z[k] for k in z.files}
  except Exception as e:  # noqa: BLE001 (a cut, emptied or overwritten file: zip, pickle, EOF, value errors)
    raise PartError(f"unreadable ({type(e).__name__}: {str(e)[:80]})") from None
  missing = [k for k in ("meta", "case") + CHUNK_FIELDS if k not in arrays]
  if missing:
    raise PartError(f"no {missing[0]!r} array (not a part file of this version of mjxwalk)")
  try:
    meta = json.loads(str(arrays.pop("meta")))
  except (ValueError, TypeError):
    raise PartError("its identity (meta) is not JSON") from None
  if not isinstance(meta, dict) or meta.get("format") != PART_FORMAT:
    raise PartError(f"part format {meta.get('format') if isinstance(meta, dict) else meta!r}, expected {PART_FORMAT}")
  if meta.get("spec_hash") != spec_hash:
    raise PartError(f"it belongs to another sweep (spec_hash {meta.get('spec_hash')!r}, this one {spec_hash!r})")
  if meta.get("checksum") != _checksum(arrays):
    raise PartError("checksum mismatch (its contents changed after it was written)")
  case = arrays["case"]
  if any(arrays[k].shape != case.shape for k in CHUNK_FIELDS) or case.ndim != 1 or case.size != meta.get("cases"):
    raise PartError("its arrays differ in length")
  if case.size and (case.min() < 0 or case.max() >= n_cases):
    raise PartError(f"case ids outside 0..{n_cases - 1}")
  if not np.isin(arrays["status"], [int(s) for s in Status]).all():
    raise PartError("unknown status codes")
  return arrays


def load_parts(chunks_dir, spec_hash: str, n_cases: int, warn=None) -> dict:
  """{file name: arrays} of the part files in chunks_dir that pass read_part. A damaged or
  foreign one is moved to chunks_dir/damaged/ (never deleted) and warn(message) is called, so its
  cases run again."""
  good = {}
  for f in part_files(chunks_dir):
    path = os.path.join(chunks_dir, f)
    try:
      good[f] = read_part(path, spec_hash, n_cases)
    except PartError as e:
      dest = _move_aside(chunks_dir, f)
      if warn is not None:
        where = f"moved to {dest}" if dest else "gone before it could be moved"
        warn(f"{path}: {e}; {where}, its cases run again")
  return good


def _move_aside(chunks_dir, name):
  folder = os.path.join(chunks_dir, DAMAGED)
  os.makedirs(folder, exist_ok=True)
  dest, k = os.path.join(folder, name), 1
  while os.path.exists(dest):
    dest, k = os.path.join(folder, f"{name}.{k}"), k + 1
  try:
    os.replace(os.path.join(chunks_dir, name), dest)
  except FileNotFoundError:  # another process of the sweep moved it first
    return None
  return dest


def finished_cases(parts: dict) -> set:
  """The case ids that parts (load_parts) hold."""
  return {int(c) for arrays in parts.values() for c in arrays["case"]}


def next_part(chunks_dir, part_name) -> int:
  """The number of this process's next part file: one past the largest it has written."""
  own = [int(f[-10:-4]) for f in part_files(chunks_dir) if f == part_name(int(f[-10:-4]))]
  return max(own) + 1 if own else 0


def assemble(cases, ok, visited, parts: dict):
  """The full case table with outcomes: run cases from the part files (load_parts), the rest marked."""
  n = cases["force"].size
  status = np.where(ok[cases["gait"]], int(Status.UNVISITED), int(Status.NO_GAIT)).astype(np.int32)
  steps = np.zeros(n, np.int32)
  fall_time = np.full(n, np.nan, np.float32)
  fall_cause = np.zeros(n, np.int32)
  for z in parts.values():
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


class StoreError(ValueError):
  """A results file that cannot be read as one; the message names it and says why."""


def read_results_csv(path):
  """The results table of write_results_csv as a dict of numpy arrays (strings kept as str); a
  path ending in .gz is read through gzip (figures/ keeps its results that way). StoreError if
  the file is not such a table."""
  try:
    return _read_results(path)
  except (ValueError, IndexError, KeyError, EOFError, UnicodeDecodeError, gzip.BadGzipFile) as e:
    raise StoreError(f"{path}: not a results table of mjxwalk ({type(e).__name__}: {str(e)[:80]})") from None


def _read_results(path):
  with gzip.open(path, "rt", encoding="utf-8") if path.endswith(".gz") else open(path, encoding="utf-8") as f:
    header = f.readline().strip().split(",")
    if header != list(RESULT_COLUMNS):
      raise ValueError(f"its header is {','.join(header)[:60]!r}")
    rows = [line.rstrip("\n").split(",") for line in f]
    if any(len(r) != len(header) for r in rows):
      raise ValueError("a row has the wrong number of columns")
  cols = {h: [r[i] for r in rows] for i, h in enumerate(header)}
  num = ("phase_rad", "duration_s", "force_N")
  out = {h: (np.array([float(x) for x in v]) if h in num else np.array(v)) for h, v in cols.items()}
  out["steps_after"] = np.array([int(x) for x in cols["steps_after"]])
  out["fall_time_s"] = np.array([float(x) if x else np.nan for x in cols["fall_time_s"]])
  return out
