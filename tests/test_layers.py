"""The package's imports run one way, from the core up: a graph built from the source (imports
inside functions included) has no cycle, and no module imports one of a higher layer."""

import ast
import pathlib

PKG = pathlib.Path(__file__).resolve().parent.parent / "mjxwalk"

# Bottom to top. A module may import its own layer's modules (without a cycle) and lower ones.
LAYERS = (
  ("facts", {"_pytree", "axes", "constants", "status", "files", "paper", "spec", "checks", "xla_guard"}),
  ("core", {"biped", "dmp", "cpg", "controller", "physics", "rollout", "poincare"}),
  ("gait", {"demo", "gait", "ground", "aot", "host", "variants", "card"}),
  ("results", {"cases", "store", "analysis", "budget"}),
  (
    "engines",
    {
      "walk",
      "programs",
      "stream",
      "sweep",
      "study",
      "ground_sweep",
      "baseline",
      "hardware",
      "stability",
      "midswing",
      "phase_response",
      "gsn_map",
      "cycle_map",
      "reset_design",
      "reset_trial",
      "scoring",
      "bisection",
      "guards",
      "calibration",
      "profiles",
      "find_gait",
    },
  ),
  ("shells", {"plots", "bench", "scaling", "api"}),
  ("cli", {"cli"}),
)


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
  for k, (_, names) in enumerate(LAYERS):
    if top in names:
      return k
  raise AssertionError(f"{module} is in no layer of tests/test_layers.py: place it there")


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
  assert "mjxwalk.stream" in edges["mjxwalk.sweep"]  # the graph sees the package's imports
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
