"""`mjxwalk report`: the numbers and tables quoted in README.md and docs/*.md, filled in from the
committed files that hold them (`--write`), or checked against them (`--check`, the default).

A quoted number sits between two HTML comments, which markdown does not show, and the opening one
names a quote of the registry `docs/quotes.py` (cli.quoting: a file's value, or a function of the
files, with its format):

    <!-- r: fig3_paper_cpu.reset.fwd.mean -->+5.76<!-- /r -->

A generated table is a block, `<!-- r: table NAME ARGS -->...<!-- /r -->`, whose generators
(cli.tables TABLES) read the same files. Paths are relative to the root reported on: the current
folder unless --root names another."""

import argparse
import difflib
import glob
import math
import os
import re
import statistics
import sys

import mjxwalk.cli.quoting as quoting
from mjxwalk.cli.tables import TABLES, _load, _row, lookup, pct, wilson  # noqa: F401  (the API of markers)

MARK = re.compile(r"<!-- r: (?P<src>.*?) -->(?P<body>.*?)<!-- /r -->", re.S)
DOCS = ("README.md", "docs/*.md", "figures/README.md")


class ReportError(ValueError):
  """A marker whose source cannot be read; the message names the document, the marker and why."""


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
  """An inline source (`FILE#KEY :FMT` or `= EXPR :FMT`), the form markers had before the registry:
  read only by `fill(..., inline=True)`, for a document being converted."""
  expr, spec = _split_format(src.strip())
  expr = expr.strip()
  if expr.startswith("="):
    v = lambda ref: lookup(root, ref, cache)
    row = lambda path, **match: _row(lookup(root, path, cache), path, match)
    value = eval(expr[1:], dict(HELPERS, v=v, row=row, __builtins__={}))  # noqa: S307 (the project's own docs)
  else:
    value = lookup(root, expr, cache)
  return _fmt(value, spec)


def _quote(root, name: str, cache, quotes, inline: bool) -> str:
  if name in quotes:
    return quoting.render(quotes[name], root, cache)
  if inline and ("#" in name or name.startswith("=")):
    return _value(root, name, cache)
  if "#" in name or name.startswith("="):
    raise KeyError(f"an inline source: name a quote of {quoting.REGISTRY} instead")
  raise KeyError(f"no quote {name!r} in {quoting.REGISTRY}")


# -- tables ------------------------------------------------------------------------------------------------


def _block(root, src: str, cache, quotes=None) -> str:
  """A table block: `table QUOTE` (a T of the registry) or `table NAME` (a table of no arguments)."""
  name, *args = src.split()[1:]
  q = (quotes or {}).get(name)
  if isinstance(q, quoting.T):
    name, args = q.table, list(q.args)
  if name not in TABLES:
    raise KeyError(f"no table {name!r}; tables: {', '.join(TABLES)}")
  return "\n" + TABLES[name](root, cache, *args) + "\n"


def fill(text: str, root: str, where: str = "", cache=None, quotes=None, inline: bool = True) -> str:
  """text with every marker's body remade from its quote (root's registry unless `quotes` is given);
  ReportError naming a marker that fails. inline: also read markers that carry their own source."""
  cache = {} if cache is None else cache
  quotes = quoting.load(root) if quotes is None else quotes

  def one(m):
    src = m.group("src")
    try:
      if src.startswith("table "):
        body = _block(root, src, cache, quotes)
      else:
        body = _quote(root, src.strip(), cache, quotes, inline)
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


INDEX = os.path.join("figures", "README.md")


def index_problems(root: str) -> list:
  """figures/README.md is the index of figures/: each folder of results there has a row (its first
  cell names it, `name/` or `name/file`), and each folder a row names exists. One line per miss."""
  path, figures = os.path.join(root, INDEX), os.path.join(root, "figures")
  if not os.path.isdir(figures):
    return []
  tree = {d for d in os.listdir(figures) if os.path.isdir(os.path.join(figures, d))}
  named = set()
  if os.path.exists(path):
    for line in open(path, encoding="utf-8").read().splitlines():
      if line.startswith("| `"):
        named |= {n.split("/")[0] for n in re.findall(r"`([^`]+/[^`]*)`", line.split(" | ")[0])}
  return [f"{INDEX}: figures/{d}/ has no row" for d in sorted(tree - named)] + [
    f"{INDEX}: a row names figures/{d}/, which is not there" for d in sorted(named - tree)
  ]


def unused_quotes(root: str, docs=None, quotes=None) -> list:
  """The registry's names no document's marker names (a quote left behind by an edit)."""
  docs = documents(root) if docs is None else docs
  quotes = quoting.load(root) if quotes is None else quotes
  used = set()
  for path in docs:
    for m in MARK.finditer(open(path, encoding="utf-8").read()):
      src = m.group("src").strip()
      used.add(src.split()[1] if src.startswith("table ") else src)
  return sorted(set(quotes) - used)


def run(root: str = None, write: bool = False, out=None) -> int:
  """Checks (or with write, fills) every document under root (default: the current folder); the
  number of documents that differ. A root with no documents is an error, not a pass."""
  root, out = os.path.abspath(root or os.getcwd()), out or sys.stdout
  docs = documents(root)
  if not os.path.exists(os.path.join(root, "README.md")) or not docs:
    raise ReportError(f"{root}: no README.md there: run report in a checkout's root, or give --root")
  cache, stale, markers, quotes = {}, 0, 0, quoting.load(root)
  for path in docs:
    with open(path, encoding="utf-8") as f:
      text = f.read()
    rel = os.path.relpath(path, root)
    new = fill(text, root, rel, cache, quotes, inline=False)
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
  problems = index_problems(root)
  for name in unused_quotes(root, docs, quotes):
    print(f"report: {quoting.REGISTRY}: {name} is quoted nowhere", file=out)
  for p in problems:
    print(f"report: {p}", file=out)
  stale += len(problems)
  verb = "updated" if write else "differ from their files"
  print(f"report: {markers} quoted numbers and tables; {stale} documents {verb}", file=out)
  return stale


def add_parser(sub):
  r = sub.add_parser("report", help="check (or --write) the numbers README.md and docs/ quote against their files")
  r.add_argument("--write", action="store_true", help="fill every marker in from its file")
  r.add_argument("--check", action="store_true", help="exit 1 if a quoted number differs from its file (default)")
  r.add_argument("--root", default=None, help="the repository's root (default: the current folder)")
  r.set_defaults(fn=cmd_report)


def cmd_report(a: argparse.Namespace) -> int:
  try:
    stale = run(a.root, write=a.write)
  except ReportError as e:
    print(f"mjxwalk report: {e}", file=sys.stderr)
    return 2
  return 0 if a.write or stale == 0 else 1
