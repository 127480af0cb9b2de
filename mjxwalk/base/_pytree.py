"""Frozen pytree dataclasses: every array field is a leaf, fields marked static are not."""

import dataclasses

import jax


def pytree_dataclass(cls):
  """Makes `cls` a frozen dataclass registered as a pytree, with a `.replace(**changes)` method.

  Fields declared with `static_field()` become pytree metadata (they change the compiled
  program); every other field is a leaf and may be vmapped.
  """
  cls = dataclasses.dataclass(frozen=True)(cls)
  cls.replace = lambda self, **changes: dataclasses.replace(self, **changes)
  return jax.tree_util.register_dataclass(cls)


def static_field(default=dataclasses.MISSING):
  """A dataclass field that is compiled in (pytree metadata), not traced."""
  return dataclasses.field(default=default, metadata={"static": True})
