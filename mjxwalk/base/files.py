"""Writing files atomically: a hidden temporary file in the same folder, renamed into place.

A reader sees the old file or the new one, never half of one; a write that fails (a full disk,
no permission) leaves no temporary file behind and raises the OSError it met.
"""

import contextlib
import json
import os

import numpy as np


@contextlib.contextmanager
def atomic_path(path: str):
  """Yields a temporary path beside `path` (same extension); renames it to `path` on success,
  removes it on failure. An OSError is raised again naming `path` (errno and cause kept)."""
  folder, name = os.path.split(os.path.abspath(path))
  ext = os.path.splitext(name)[1]
  tmp = os.path.join(folder, f".{name}.{os.getpid()}.tmp{ext}")
  try:
    yield tmp
    os.replace(tmp, path)
  except OSError as e:  # named by the file it was to be, not by its hidden temporary
    with contextlib.suppress(OSError):
      os.remove(tmp)
    raise OSError(e.errno, e.strerror or str(e), path) from e
  except BaseException:
    with contextlib.suppress(OSError):
      os.remove(tmp)
    raise


def write_text(path: str, text: str):
  """Writes a text file atomically (UTF-8)."""
  with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8") as f:
    f.write(text)


def write_json(path: str, doc):
  """Writes a JSON document atomically (numpy floats as floats), creating its folder."""
  os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
  write_text(path, json.dumps(doc, indent=1, default=float))


def write_npz(path: str, **arrays):
  """np.savez atomically: a kill leaves no half-written file."""
  with atomic_path(path) as tmp:
    np.savez(tmp, **arrays)


def read_numbers(path: str):
  """(header names, rows of floats) of a CSV whose cells are all numbers (a search's
  candidates.csv); ValueError names the file and line at fault."""
  rows = []
  with open(path, encoding="utf-8") as f:
    head = f.readline().strip().split(",")
    for n, line in enumerate(f, 2):
      cells = line.strip().split(",")
      if len(cells) != len(head):
        raise ValueError(f"{path}:{n}: {len(cells)} fields, expected {len(head)}")
      try:
        rows.append([float(x) for x in cells])
      except ValueError:
        raise ValueError(f"{path}:{n}: not a number in {line.strip()[:80]!r}") from None
  return head, rows


def resume_rows(folder: str, name: str, identity: dict, resume: bool, what: str, other: str = "other settings"):
  """(rows, seconds spent) of a resumable run's rows file folder/name ({identity, rows, search_s}),
  after checking the folder may take this run: none yet (the folder made), or resume with the
  same identity. ValueError (what: the run's noun, e.g. "profiles"; other: what a different
  identity is) names why not."""
  os.makedirs(folder, exist_ok=True)
  path = os.path.join(folder, name)
  if not os.path.exists(path):
    return [], 0.0
  if not resume:
    raise ValueError(f"{folder} already holds {what} ({name}); pass --resume to continue, or choose another --out")
  try:
    with open(path, encoding="utf-8") as f:
      doc = json.load(f)
  except (OSError, ValueError, UnicodeDecodeError) as e:
    raise ValueError(f"{path}: unreadable ({e}); choose another --out") from None
  if doc.get("identity") != identity:
    raise ValueError(f"{folder} holds {what} of {other}; choose another --out")
  return doc["rows"], float(doc.get("search_s", 0.0))
