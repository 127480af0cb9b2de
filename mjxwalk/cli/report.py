"""`mjxwalk report`: the numbers and tables quoted in README.md and docs/*.md, filled in from the
committed files that hold them (`--write`), or checked against them (`--check`, the default).

A quoted number sits between two HTML comments, which markdown does not show:

    <!-- r: figures/fig3_paper_cpu/summary.json#reset.forward.mean_tolerated_N :+.2f -->+5.76<!-- /r -->

The opening comment names the source and the format: `FILE#KEY` (a JSON file and a dotted key into
it; list items by index, `-1` the last), or `= EXPR`, a Python expression over `v("FILE#KEY")` and
the helpers below (`pct(a, b)`: a's difference from b in per cent); after the last ` :` a format
spec (Python's, `:.2f`; none: str()). A generated table is a block:

    <!-- r: table fig3 figures/fig3_paper_cpu -->
    ...
    <!-- /r -->

whose generators (TABLES) read the same files. Paths are relative to the repository's root."""

import argparse
import difflib
import glob
import math
import os
import re
import statistics
import sys

from mjxwalk.cli.tables import TABLES, _load, _row, lookup, pct, wilson  # noqa: F401  (the API of markers)

MARK = re.compile(r"<!-- r: (?P<src>.*?) -->(?P<body>.*?)<!-- /r -->", re.S)
DOCS = ("README.md", "docs/*.md", "figures/README.md")


class ReportError(ValueError):
  """A marker whose source cannot be read; the message names the document, the marker and why."""


def _root():
  return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


HELPERS = dict(
  wilson=wilson,
  pct=pct,
  median=statistics.median,
  math=math,
  abs=abs,
  min=min,
  max=max,
  round=round,
  len=len,
  sum=sum,
  tuple=tuple,
  list=list,
  float=float,
  int=int,
  str=str,
  sorted=sorted,
  any=any,
  all=all,
  zip=zip,
  map=map,
  bool=bool,
  range=range,
  enumerate=enumerate,
)


def _fmt(value, spec: str) -> str:
  return format(value, spec) if spec else str(value)


def _split_format(src: str):
  head, sep, spec = src.rpartition(" :")
  return (head, spec.strip()) if sep else (src, "")


def _value(root, src: str, cache) -> str:
  expr, spec = _split_format(src.strip())
  expr = expr.strip()
  if expr.startswith("="):
    v = lambda ref: lookup(root, ref, cache)
    row = lambda path, **match: _row(lookup(root, path, cache), path, match)
    value = eval(expr[1:], dict(HELPERS, v=v, row=row, __builtins__={}))  # noqa: S307 (the project's own docs)
  else:
    value = lookup(root, expr, cache)
  return _fmt(value, spec)


# -- tables ------------------------------------------------------------------------------------------------


def _block(root, src: str, cache) -> str:
  name, *args = src.split()[1:]
  if name not in TABLES:
    raise KeyError(f"no table {name!r}; tables: {', '.join(TABLES)}")
  return "\n" + TABLES[name](root, cache, *args) + "\n"


def fill(text: str, root: str, where: str = "", cache=None) -> str:
  """text with every marker's body remade from its source; ReportError naming a marker that fails."""
  cache = {} if cache is None else cache

  def one(m):
    src = m.group("src")
    try:
      body = _block(root, src, cache) if src.startswith("table ") else _value(root, src, cache)
    except Exception as e:  # noqa: BLE001 (any failure of a source is the marker's error)
      line = text.count("\n", 0, m.start()) + 1
      raise ReportError(f"{where}:{line}: marker {src!r}: {type(e).__name__}: {e}") from None
    return f"<!-- r: {src} -->{body}<!-- /r -->"

  return MARK.sub(one, text)


def documents(root: str) -> list:
  out = []
  for pattern in DOCS:
    out += sorted(glob.glob(os.path.join(root, pattern)))
  return out


def run(root: str = None, write: bool = False, out=None) -> int:
  """Checks (or with write, fills) every document; the number of documents that differ."""
  root, out = root or _root(), out or sys.stdout
  cache, stale, markers = {}, 0, 0
  for path in documents(root):
    with open(path, encoding="utf-8") as f:
      text = f.read()
    rel = os.path.relpath(path, root)
    new = fill(text, root, rel, cache)
    markers += len(MARK.findall(text))
    if new == text:
      continue
    stale += 1
    if write:
      with open(path, "w", encoding="utf-8") as f:
        f.write(new)
      print(f"report: {rel} updated", file=out)
    else:
      diff = difflib.unified_diff(text.splitlines(), new.splitlines(), rel, rel + " (from its files)", lineterm="", n=0)
      print("\n".join(list(diff)[:40]), file=out)
  verb = "updated" if write else "differ from their files"
  print(f"report: {markers} quoted numbers and tables; {stale} documents {verb}", file=out)
  return stale


def add_parser(sub):
  r = sub.add_parser("report", help="check (or --write) the numbers README.md and docs/ quote against their files")
  r.add_argument("--write", action="store_true", help="fill every marker in from its file")
  r.add_argument("--check", action="store_true", help="exit 1 if a quoted number differs from its file (default)")
  r.add_argument("--root", default=None, help="the repository's root (default: this checkout's)")
  r.set_defaults(fn=cmd_report)


def cmd_report(a: argparse.Namespace) -> int:
  try:
    stale = run(a.root, write=a.write)
  except ReportError as e:
    print(f"mjxwalk report: {e}", file=sys.stderr)
    return 2
  return 0 if a.write or stale == 0 else 1
