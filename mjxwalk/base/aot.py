"""Traced programs kept on disk, so that a second run of the same sweep skips tracing them.

Tracing the sweep's programs (MJX's step and the controller around it) is seconds of Python each,
and JAX's persistent compilation cache only helps after it: its key is the traced program. With
a folder, `trace` keeps each traced program as a jax.export artifact, keyed by everything the
trace depends on: the function, its static arguments, the input tree (the model's static fields
included, by content) with every leaf's shape, dtype and sharding, the devices (count, platform,
kind), the JAX config that tracing reads (x64, matmul precision), the versions of jax, jaxlib
and mujoco, and the source of mjxwalk itself (every .py and asset file). A hit deserializes the
program and lowers it, with no Python tracing; a miss traces, exports and writes it (to a
temporary file, then renamed); an unreadable file is traced anew and replaced. Without a folder,
`trace` is jit's own. The folder holds pickles: give it only folders of your own, as for JAX's
compilation cache.
"""

import dataclasses
import functools
import glob
import hashlib
import inspect
import os
import pickle

import jax
import numpy as np

from mjxwalk.base import files

_MEMO = {}  # path -> Program: what this process loaded or traced, compiled once (a shell's cache)


@dataclasses.dataclass
class Program:
  """A traced program: out_info (its outputs' shapes and dtypes, a tree), compile(options=()) -> a
  callable on the same arguments but the static ones (options: XLA compiler options as (name,
  value) pairs, as jax's Lowered.compile takes them), and whether it came from the folder (hit;
  None: traced by jit, no folder)."""

  out_info: object
  compile: object
  hit: bool = None


def _source_hash():
  """The package's source (every .py below mjxwalk/, and its assets): a trace kept under another
  source is not reused. This module lives in mjxwalk/base/: the hash starts one folder up."""
  here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
  h = hashlib.sha256()
  for f in sorted(
    glob.glob(os.path.join(here, "**", "*.py"), recursive=True) + glob.glob(os.path.join(here, "assets", "*"))
  ):
    h.update(os.path.relpath(f, here).encode())
    with open(f, "rb") as fh:
      h.update(fh.read())
  return h.hexdigest()


def _versions():
  import jaxlib
  import mujoco

  return (jax.__version__, jaxlib.__version__, mujoco.__version__)


def key(fn, static: dict, in_tree, leaves) -> str:
  """The artifact's name: a hash of everything the trace of fn depends on."""
  h = hashlib.sha256()
  for part in (
    fn.__module__,
    fn.__qualname__,
    repr(sorted(static.items())),
    _versions(),
    _source_hash(),
    repr((jax.config.jax_enable_x64, jax.config.jax_default_matmul_precision)),
  ):
    h.update(repr(part).encode())
  h.update(repr(_tree_signature(in_tree)).encode())
  devices = {d for a in leaves for d in a.sharding.device_set}
  h.update(repr((len(devices), sorted({(d.platform, d.device_kind) for d in devices}))).encode())
  for a in leaves:
    h.update(repr((np.shape(a), str(a.dtype), repr(a.sharding))).encode())
  return h.hexdigest()[:32]


def _tree_signature(td):
  """A tree's structure with its node data by content (the model's static arrays included), as
  nested tuples whose repr is the same in every process (pickle's bytes and repr(treedef) are
  not: they follow object identity and addresses)."""
  if td.num_nodes == 1 and td.num_leaves == 1:
    return "*"
  kind, data = td.node_data()
  return (f"{kind.__module__}.{kind.__qualname__}", _by_content(data), tuple(_tree_signature(c) for c in td.children()))


def _by_content(x):
  if isinstance(x, np.ndarray):
    return ("array", x.shape, str(x.dtype), hashlib.sha256(np.ascontiguousarray(x).tobytes()).hexdigest())
  if hasattr(x, "array") and isinstance(x.array, np.ndarray):  # MJX's hashable array wrapper
    return _by_content(x.array)
  if isinstance(x, (tuple, list)):
    return tuple(_by_content(v) for v in x)
  if isinstance(x, dict):
    return tuple(sorted((repr(k), _by_content(v)) for k, v in x.items()))
  text = repr(x)
  if " at 0x" in text:  # an object without a content repr: no stable key, so no artifact
    raise ValueError(f"aot: cannot key a tree holding {type(x).__name__}")
  return text


def bind(fn, args: tuple, static: dict):
  """(positional, keyword) arguments of fn: args (the dynamic ones, in order) with the static
  ones (by name) in their places; static ones after the last dynamic one are passed by name."""
  names = list(inspect.signature(fn).parameters)
  unknown = sorted(set(static) - set(names))
  if unknown:
    raise TypeError(f"aot: {fn.__name__} has no parameter {unknown[0]!r}")
  pos, dyn, left = [], iter(args), len(args)
  for name in names:
    if left == 0:
      break
    if name in static:
      pos.append(static[name])
    else:
      pos.append(next(dyn))
      left -= 1
  placed = set(names[: len(pos)])
  return pos, {k: v for k, v in static.items() if k not in placed}


def trace(fn, args: tuple, static: dict, folder: str = None) -> Program:
  """fn (a jitted function) traced on args (its dynamic arguments in order: arrays, or
  jax.ShapeDtypeStructs with their shardings) and static ({name: value}); from folder when it
  holds the same trace (see the module's docstring), else traced and written there. The
  program's compile() takes args without the static ones, as a compiled jit does."""
  full = lambda dyn: bind(fn, tuple(dyn), static)
  by_jit = lambda: _jit_program(fn, *full(args))
  leaves, in_tree = jax.tree.flatten(tuple(args))
  devices = {d for a in leaves for d in a.sharding.device_set}
  try:
    name = folder and f"{fn.__name__}-{key(fn, static, in_tree, leaves)}.jaxexport"
  except ValueError:  # nothing to key it by: traced as without a folder
    name = None
  if not name:
    return by_jit()
  path = os.path.join(folder, name)
  if path in _MEMO and os.path.exists(path):  # this process has it compiled, as jit keeps its own
    return dataclasses.replace(_MEMO[path], hit=True)
  loaded = _load(path)
  if loaded is None:
    box = {}

    def flat(*ls):  # exported programs take and give flat lists (MJX's tree types cannot be serialized)
      pos, kw = full(jax.tree.unflatten(in_tree, ls))
      out = fn(*pos, **kw)
      leaves_out, box["tree"] = jax.tree.flatten(out)
      return leaves_out

    shardings = tuple(a.sharding for a in leaves)  # laid out as the caller's (sharded over cases, or one device)
    platform = next(
      iter(devices)
    ).platform  # the default backend's own (its lowering name: "cuda" for "gpu"), or the CPU's
    platforms = None if platform == jax.default_backend() else [platform]
    try:
      exp = jax.export.export(jax.jit(flat, in_shardings=shardings), platforms=platforms)(*leaves)
    except Exception:  # not exportable (a custom call jax.export refuses, say): jit's own trace, where
      return by_jit()  # a real error in the program raises again
    try:
      _save(path, exp.serialize(), box["tree"])
    except ImportError:  # jax.export's serialization needs flatbuffers: used now, not kept
      pass
    out_tree, hit = box["tree"], False
  else:
    (exp, out_tree), hit = loaded, True
  out_info = jax.tree.unflatten(out_tree, [jax.ShapeDtypeStruct(a.shape, a.dtype) for a in exp.out_avals])
  specs = [jax.ShapeDtypeStruct(a.shape, a.dtype, sharding=a.sharding) for a in leaves]  # holds no arrays

  @functools.cache
  def compile_(options=()):
    call = laid_out(jax.jit(exp.call).lower(*specs).compile(dict(options) or None))
    return lambda *a: jax.tree.unflatten(out_tree, call(*jax.tree.leaves(a)))

  _MEMO[path] = Program(out_info, compile_, hit)
  return _MEMO[path]


def _jit_program(fn, args, kw):
  traced = fn.trace(*args, **kw)
  return Program(
    traced.out_info,
    functools.cache(lambda options=(): laid_out(traced.lower().compile(dict(options) or None))),
    hit=None,
  )


def laid_out(compiled):
  """compiled (a jax.stages.Compiled), its arguments first moved where it was compiled to take
  them: an array whose sharding differs (an empty one's can, between callers) is copied."""

  def call(*a):
    leaves, tree = jax.tree.flatten(a)
    # the shardings leaf by leaf of the arguments (None: an argument it drops), read through the
    # arguments' own tree: a None field of theirs (no posture gains, say) is no leaf, not a dropped one
    want = tree.flatten_up_to(compiled.input_shardings[0])
    return compiled(
      *jax.tree.unflatten(
        tree, [x if w is None or x.sharding == w else jax.device_put(x, w) for x, w in zip(leaves, want, strict=True)]
      )
    )

  return call


def _load(path):
  """(Exported, output tree) from path, or None when it is missing, partial or foreign (then it
  is traced anew and replaced)."""
  try:
    with open(path, "rb") as f:
      blob, out_tree = pickle.load(f)
    return jax.export.deserialize(blob), out_tree
  except Exception:
    return None


def _save(path, blob, out_tree):
  os.makedirs(os.path.dirname(path), exist_ok=True)
  with files.atomic_path(path) as tmp, open(tmp, "wb") as f:
    pickle.dump((bytes(blob), out_tree), f)
