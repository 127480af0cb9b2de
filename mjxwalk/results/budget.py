"""What a run will need, counted before anything is allocated or compiled, and the refusal of one
that cannot fit: the cases, the largest axis, and the host and device memory of the case table,
the snapshots the cases start from and the batch in flight, against the memory free.

Pure: the shells (sweep.run, the searches) pass the free memory in (host.free_memory) and raise
the refusal as ResourceError, which --force (force=True in the API) lifts.
"""

import dataclasses

MAX_CASES = 50_000_000  # cases in one sweep (docs/config.md): beyond it a run needs --force
CASE_HOST_BYTES = 64  # the case table (20 B), the outcomes read back (16 B) and results.csv's columns
USABLE = 0.8  # the share of the free memory a run may plan to take


class ResourceError(ValueError):
  """A run refused before it starts: too many cases, or more memory than is free."""


@dataclasses.dataclass(frozen=True)
class Size:
  """A run's size: cases (pushed rollouts), gaits, phases (snapshots per gait), the largest axis
  (its name and count), and the bytes of its host tables, snapshots and batch in flight."""

  cases: int
  gaits: int
  phases: int
  largest: tuple  # (axis name, values)
  host_bytes: int
  snapshot_bytes: int
  batch_bytes: int

  def device_bytes(self) -> int:
    return self.snapshot_bytes + self.batch_bytes


def size(cases: int, gaits: int, phases: int, largest: tuple, per_snapshot: int, slots: int) -> Size:
  """The Size of a run of `cases` cases from gaits x phases snapshots of per_snapshot bytes each,
  in a batch of `slots` slots (each about a snapshot's bytes)."""
  return Size(
    cases=int(cases),
    gaits=int(gaits),
    phases=int(phases),
    largest=largest,
    host_bytes=int(cases) * CASE_HOST_BYTES,
    snapshot_bytes=int(gaits) * int(phases) * int(per_snapshot),
    batch_bytes=int(slots) * int(per_snapshot),
  )


def sweep_size(sp, per_snapshot: int, slots: int) -> Size:
  """A sweep config's Size (spec.SweepSpec), its largest axis among its grid's and its gaits."""
  from mjxwalk.results.cases import case_count

  axes = {f"grid.force_N.{d}": len(sp.forces[d]) for d in sp.directions}
  axes.update({"grid.phase_rad": len(sp.phases), "grid.duration_s": len(sp.durations)})
  axes.update({f"params.{k}": len(v) for k, v in sp.params.items()})
  axes.update({f"model.{k}": len(v) for k, v in sp.model.items()})
  largest = max(axes.items(), key=lambda kv: kv[1])
  return size(case_count(sp), sp.gait_count(), len(sp.phases), largest, per_snapshot, slots)


def _gb(n: int) -> str:
  return f"{n / 2**30:.2f} GB" if n >= 2**27 else f"{n / 2**20:.1f} MB"


def refusal(s: Size, host_free: int = None, device_free: int = None, what: str = "this run") -> str:
  """Why s cannot run (one line), or "" if it can: more than MAX_CASES cases, or an estimate
  beyond USABLE of the free host or device memory (None: not known, not checked). On the CPU the
  device is the host: pass device_free=None and the snapshots count against host_free."""
  name, count = s.largest
  axis = f"largest axis {name} with {count:,} values"
  if s.cases > MAX_CASES:
    return f"{what} has {s.cases:,} cases ({axis}); at most {MAX_CASES:,} run without --force"
  host = s.host_bytes + (s.device_bytes() if device_free is None else 0)
  if host_free is not None and host > USABLE * host_free:
    return (
      f"{what} needs about {_gb(host)} of host memory for {s.cases:,} cases and {s.gaits * s.phases:,} snapshots"
      f" ({axis}); {_gb(host_free)} is free (--force runs it anyway)"
    )
  if device_free is not None and s.device_bytes() > USABLE * device_free:
    return (
      f"{what} needs about {_gb(s.device_bytes())} of device memory for {s.gaits * s.phases:,} snapshots and"
      f" its batch ({axis}); {_gb(device_free)} is free (--force runs it anyway)"
    )
  return ""
