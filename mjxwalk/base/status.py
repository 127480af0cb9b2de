"""A case's outcome, defined once: an integer on the device and in part files, its name in CSV."""

import enum


class Status(enum.IntEnum):
  """What became of one push case."""

  TOLERATED = 0  # walked `steps_after` more heel strikes (or converged back onto its gait)
  FELL = 1
  DIVERGED = 2  # the physics blew up (non-finite state): recorded, never counted as tolerated
  UNVISITED = 3  # its phase is never crossed smoothly by the steady gait: not run
  NO_GAIT = 4  # its gait fell before the snapshots: not run
  TIMEOUT = 5  # still walking at the horizon, short of `steps_after`

  @property
  def label(self) -> str:
    """The name results.csv uses ("tolerated", "no_gait", ...)."""
    return self.name.lower()

  @classmethod
  def of(cls, label: str) -> "Status":
    """The status of a results.csv name; ValueError naming the allowed ones."""
    try:
      return cls[label.upper()]
    except KeyError:
      raise ValueError(f"unknown status {label!r}; allowed: {', '.join(LABELS)}") from None


LABELS = tuple(s.label for s in Status)  # index = code
NOT_RUN = (Status.UNVISITED.label, Status.NO_GAIT.label)
