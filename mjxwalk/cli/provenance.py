"""What made a results folder, written by the command that made it: `provenance.json` in each folder
a command wrote to, one record per command line (a rerun of the same line replaces its record).

A record holds the command line, the code's commit and whether the code differed from it (`dirty`:
changes under mjxwalk/, sweeps/, scripts/ or pyproject.toml; results written into the checkout do
not count), the versions, the device, the date (UTC) and the wall time of the process."""

import datetime
import json
import os
import subprocess
import sys

from mjxwalk.base import files

NAME = "provenance.json"
CODE_PATHS = ("mjxwalk", "sweeps", "scripts", "pyproject.toml")
FILE_ENDINGS = (".png", ".pdf", ".json", ".xml", ".csv", ".npz", ".gif", ".gz", ".md", ".txt")
_OUTPUT_OPTIONS = ("out", "json", "plot", "log", "gif", "out_dir")


def _git(*args):
  here = os.path.dirname(os.path.abspath(__file__))
  try:
    r = subprocess.run(["git", "-C", here, *args], capture_output=True, text=True, timeout=10)
  except (OSError, subprocess.SubprocessError):
    return None
  return r.stdout if r.returncode == 0 else None


def code_state() -> dict:
  """The checkout's commit and whether the code differs from it. Where MJXWALK_COMMIT is set (a
  copy of the tree on another machine, whose .git may be another commit's or none): its commit, and
  MJXWALK_DIRTY ("0"/"1") or None."""
  rev = None if os.environ.get("MJXWALK_COMMIT") else (_git("rev-parse", "HEAD") or "").strip() or None
  if rev is None:
    flag = os.environ.get("MJXWALK_DIRTY")
    return dict(git_revision=os.environ.get("MJXWALK_COMMIT"), dirty=None if flag is None else flag == "1")
  top = (_git("rev-parse", "--show-toplevel") or "").strip()
  status = _git("-C", top, "status", "--porcelain", "--", *CODE_PATHS) if top else None
  return dict(git_revision=rev, dirty=None if status is None else bool(status.strip()))


def folders(args) -> list:
  """The folders a parsed command line writes to: its output options' folders (a file's folder for
  a file), and the results folders `figure` draws into; in order, each once."""
  out = []
  for key in _OUTPUT_OPTIONS:
    v = getattr(args, key, None)
    if isinstance(v, str) and v:
      out.append(os.path.dirname(v) or "." if v.lower().endswith(FILE_ENDINGS) else v)
  if getattr(args, "cmd", None) == "figure" and getattr(args, "out", None) is None:
    dirs = args.dir if isinstance(args.dir, list) else [args.dir]
    out += [(os.path.dirname(d) or ".") if d.lower().endswith(FILE_ENDINGS) else d for d in dirs[:1]]
  seen, keep = set(), []
  for d in out:
    key = os.path.abspath(d)
    if key not in seen:
      seen.add(key)
      keep.append(d)
  return keep


def record(argv, code: int, wall_s: float, state: dict) -> dict:
  """One command's record (state: code_state() taken when the command started)."""
  from mjxwalk.base import host  # imports jax: only once the command has run

  try:
    device = host.device_name()
  except Exception:  # noqa: BLE001 (a record without the device beats none)
    device = None
  return dict(
    command=" ".join(["mjxwalk", *argv]),
    argv=list(argv),
    exit_code=int(code),
    **state,
    versions=host.versions(),
    device=device,
    processor=host.processor(),
    date=datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
    wall_s=round(float(wall_s), 3),
  )


def write(folder: str, rec: dict):
  """Adds rec to folder's provenance.json, replacing a record of the same command line; the top
  level names the newest record's commit and dirty flag."""
  path = os.path.join(folder, NAME)
  runs = []
  try:
    with open(path, encoding="utf-8") as f:
      runs = [r for r in json.load(f).get("runs", []) if r.get("argv") != rec["argv"]]
  except (OSError, ValueError, AttributeError):
    runs = []
  runs = [*runs, rec]
  # the newest record's commit at the top, where a reader (or a script) looks first
  files.write_json(path, dict(git_revision=rec["git_revision"], dirty=rec["dirty"], runs=runs))


def write_all(args, argv, code: int, wall_s: float, state: dict):
  """provenance.json in every folder the command wrote to that exists; a failure to write one is
  reported on stderr and leaves the command's exit code as it was."""
  targets = [d for d in folders(args) if os.path.isdir(d)]
  if not targets:
    return
  rec = record(argv, code, wall_s, state)
  for d in targets:
    try:
      write(d, rec)
    except OSError as e:
      print(f"mjxwalk: could not write {os.path.join(d, NAME)}: {e}", file=sys.stderr)
