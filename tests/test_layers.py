"""The package's imports run one way, from the core up: a graph built from the source (imports
inside functions included) has no cycle, and no module imports one of a higher layer."""

import ast
import pathlib

PKG = pathlib.Path(__file__).resolve().parent.parent / "mjxwalk"

# Bottom to top: the package's folders (and its one top-level module, api). A module may import
# modules of its own layer (without a cycle) and of lower ones. A module's layer is its folder's.
LAYERS = (
  ("facts", {"base"}),
  ("core", {"core"}),
  ("robot", {"robot"}),
  ("results", {"results"}),
  ("engines", {"engine", "hardware"}),
  ("searches", {"search"}),
  ("limit cycle", {"cycle"}),
  ("shells", {"perf", "plots", "api"}),
  ("cli", {"cli"}),
)
DATA = {"assets", "data"}  # the package's data folders: no modules


def modules():
  """{dotted name: path} of every module of the package but its root __init__."""
  out = {}
  for path in PKG.rglob("*.py"):
    parts = path.relative_to(PKG.parent).with_suffix("").parts
    if parts[-1] == "__init__":
      parts = parts[:-1]
    if len(parts) > 1:
      out[".".join(parts)] = path
  return out


def import_graph(mods):
  """{module: set of package modules it imports}, anywhere in its source. An import of the root
  package itself (`from mjxwalk import x` names mjxwalk.x) is no edge: its __init__ holds the
  core's re-exports and the API's lazy attributes only."""
  edges = {m: set() for m in mods}
  for m, path in mods.items():
    base = m if path.name == "__init__.py" else m.rsplit(".", 1)[0]
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
      if isinstance(node, ast.Import):
        targets = [a.name for a in node.names]
      elif isinstance(node, ast.ImportFrom):
        mod = node.module or ""
        if node.level:
          b = base.split(".")[: len(base.split(".")) - (node.level - 1)]
          mod = ".".join(b + ([mod] if mod else []))
        targets = [f"{mod}.{a.name}" for a in node.names] + [mod]
      else:
        continue
      for t in targets:
        while t and t not in mods:
          t = t.rpartition(".")[0]
        if t and t != m and not m.startswith(t + "."):  # a subpackage's module names its package's path
          edges[m].add(t)
  return edges


def layer_of(module):
  top = module.split(".")[1]
  for k, (_, folders) in enumerate(LAYERS):
    if top in folders:
      return k
  raise AssertionError(f"{module} is in no layer: put it in a layer's folder (tests/test_layers.py LAYERS)")


def test_the_package_is_its_layers():
  """ls mjxwalk: the layers' folders, api.py and __init__.py, the data folders; nothing else, and at
  most 16 entries. Every folder of modules is a package (its __init__ says what the layer holds)."""
  entries = {p.name for p in PKG.iterdir() if p.name != "__pycache__" and not p.name.endswith(".egg-info")}
  placed = set().union(*(f for _, f in LAYERS))
  stray = {e for e in entries if e.removesuffix(".py") not in placed | DATA | {"__init__"}}
  assert not stray, f"these are in no layer: {sorted(stray)}"
  assert len(entries) <= 16, sorted(entries)
  for f in placed - {"api"}:
    assert (PKG / f / "__init__.py").read_text(encoding="utf-8").startswith('"""'), (
      f"{f}/__init__.py: say what it holds"
    )


def find_cycle(edges):
  """A list of modules forming a cycle, or None."""
  state, stack = {}, []

  def visit(v):
    state[v] = 1
    stack.append(v)
    for w in sorted(edges[v]):
      if state.get(w) == 1:
        return stack[stack.index(w) :] + [w]
      if w not in state:
        found = visit(w)
        if found:
          return found
    stack.pop()
    state[v] = 2
    return None

  for v in sorted(edges):
    if v not in state:
      found = visit(v)
      if found:
        return found
  return None


def test_the_import_graph_has_no_cycle():
  edges = import_graph(modules())
  assert "mjxwalk.engine.stream" in edges["mjxwalk.engine.sweep"]  # the graph sees the package's imports
  assert "mjxwalk.plots" in edges["mjxwalk.cli.sweeps"]  # function-local ones too
  assert find_cycle(edges) is None, " -> ".join(find_cycle(edges))


def test_imports_run_from_the_core_up():
  edges = import_graph(modules())
  upward = [
    f"{m} ({LAYERS[layer_of(m)][0]}) imports {t} ({LAYERS[layer_of(t)][0]})"
    for m, ts in edges.items()
    for t in ts
    if layer_of(t) > layer_of(m)
  ]
  assert not upward, "\n".join(upward)


def test_the_cycle_finder_finds_cycles():
  assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
  assert find_cycle({"a": {"b"}, "b": set(), "c": {"a", "b"}}) is None


def test_no_module_is_much_over_400_lines():
  sizes = {m: p.read_text(encoding="utf-8").count("\n") for m, p in modules().items()}
  assert len(sizes) > 30
  too_long = {m: n for m, n in sizes.items() if n > 420}
  assert not too_long, f"split these by concern: {too_long}"


def test_a_module_keeps_its_name_from_before_the_folders():
  """`from mjxwalk import sweep` (a notebook's import from before the layers' folders) is the
  module in its folder; a name that is no module is still an AttributeError."""
  import pytest

  import mjxwalk
  from mjxwalk import biped, sweep
  from mjxwalk.core import biped as biped_now
  from mjxwalk.engine import sweep as sweep_now

  assert sweep is sweep_now and biped is biped_now
  with pytest.raises(AttributeError):
    getattr(mjxwalk, "no_such_module")  # noqa: B009
