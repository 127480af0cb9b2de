"""The quotes of README.md and docs/ (`docs/quotes.py`): what a quote is, the helpers its
expressions use, and how `mjxwalk report` evaluates one. `v("FILE#KEY")` reads a committed file of
the root being reported on (set for the evaluation by `evaluating`)."""

import contextlib
import contextvars
import importlib.util
import math  # noqa: F401  (re-exported for the quotes)
import os
import statistics
from collections.abc import Callable
from dataclasses import dataclass

from mjxwalk.cli.tables import _row, lookup, pct, wilson  # noqa: F401  (pct and wilson: the quotes' helpers)

REGISTRY = os.path.join("docs", "quotes.py")
_WHERE = contextvars.ContextVar("mjxwalk_quote_root")
median = statistics.median


@dataclass(frozen=True)
class F:
  """A committed file's value: `FILE#dotted.key` (list items by index) in `fmt` (Python's format)."""

  source: str
  fmt: str = ""

  def value(self):
    return v(self.source)


@dataclass(frozen=True)
class X:
  """What `fn()` returns (reading files with v), in `fmt`."""

  fn: Callable
  fmt: str = ""

  def value(self):
    return self.fn()


@dataclass(frozen=True)
class T:
  """A generated table (`cli.tables` TABLES[table]) of the given files or folders."""

  table: str
  args: tuple = ()

  def __init__(self, table, *args):
    object.__setattr__(self, "table", table)
    object.__setattr__(self, "args", args)


def v(ref: str):
  """The value at `FILE#KEY` under the root being reported on."""
  root, cache = _WHERE.get()
  return lookup(root, ref, cache)


def row(path: str, **match):
  """The row of a committed CSV whose columns equal `match`."""
  root, cache = _WHERE.get()
  return _row(lookup(root, path, cache), path, match)


@contextlib.contextmanager
def evaluating(root: str, cache: dict):
  token = _WHERE.set((root, cache))
  try:
    yield
  finally:
    _WHERE.reset(token)


def load(root: str) -> dict:
  """QUOTES of root's docs/quotes.py ({} where there is none)."""
  path = os.path.join(root, REGISTRY)
  if not os.path.exists(path):
    return {}
  spec = importlib.util.spec_from_file_location("mjxwalk_docs_quotes", path)
  mod = importlib.util.module_from_spec(spec)
  spec.loader.exec_module(mod)
  return mod.QUOTES


def render(quote, root: str, cache: dict) -> str:
  with evaluating(root, cache):
    value = quote.value()
  return format(value, quote.fmt) if quote.fmt else str(value)
