"""How a command ends on an error: one line on stderr and an exit code, never a traceback or an
abort. Usage and input errors: 2. A write that failed (a full disk, no permission, a folder
removed): 1, naming the path and the cause. A sweep interrupted by a signal: 128 + its number
(130 for SIGINT, 143 for SIGTERM). Anything else is an internal error: 1, its traceback written to
a log file (in --out where there is one) that the line names."""

import os
import signal
import sys
import tempfile
import traceback

from mjxwalk.base.spec import SpecError
from mjxwalk.engine.sweep import Interrupted, SweepError
from mjxwalk.results.analysis import CompareError
from mjxwalk.results.budget import ResourceError
from mjxwalk.results.store import StoreError
from mjxwalk.robot.demo import DemoError
from mjxwalk.robot.ground import GroundError
from mjxwalk.robot.variants import VariantError

INPUT_ERRORS = (DemoError, SpecError, SweepError, GroundError, CompareError, StoreError, VariantError, ResourceError)
RESUMABLE = ("sweep", "study", "calibrate", "profile")  # commands whose finished work a --resume keeps


def _say(args, text):
  print(f"mjxwalk {args.cmd}: {text}", file=sys.stderr, flush=True)


def _resume_hint(args) -> str:
  if args.cmd in RESUMABLE and getattr(args, "out", None):
    return f"; the finished cases are kept in {args.out}: rerun with --resume to continue"
  return ""


def _log_traceback(args, e) -> str:
  """Writes e's traceback to a log file; returns its path (None if none could be written)."""
  out = getattr(args, "out", None)
  folder = out if isinstance(out, str) and os.path.isdir(out) else tempfile.gettempdir()
  path = os.path.join(folder, "mjxwalk-error.log" if folder == out else f"mjxwalk-error-{os.getpid()}.log")
  try:
    with open(path, "w", encoding="utf-8") as f:
      f.write(f"mjxwalk {' '.join(sys.argv[1:]) or args.cmd}\n")
      traceback.print_exception(type(e), e, e.__traceback__, file=f)
    return path
  except OSError:
    return None


def exit_code(args, e: BaseException) -> int:
  """The exit code for e, raised by command args.cmd, after its one-line message."""
  if isinstance(e, SystemExit):
    raise e
  if isinstance(e, INPUT_ERRORS):
    _say(args, f"error: {e}")
    return 2
  if isinstance(e, Interrupted):
    _say(args, f"interrupted by {signal.Signals(e.signum).name}{_resume_hint(args)}")
    return 128 + e.signum
  if isinstance(e, KeyboardInterrupt):
    _say(args, f"interrupted{_resume_hint(args)}")
    return 128 + signal.SIGINT
  if isinstance(e, OSError) and e.filename is not None:
    _say(args, f"error: {e.filename}: {e.strerror or e}{_resume_hint(args)}")
    return 1
  log = _log_traceback(args, e)
  where = f"the traceback is in {log}" if log else "no log could be written"
  _say(args, f"internal error: {type(e).__name__}: {str(e)[:200]} ({where})")
  if log is None:
    traceback.print_exception(type(e), e, e.__traceback__, file=sys.stderr)
  return 1
