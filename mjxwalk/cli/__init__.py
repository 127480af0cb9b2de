"""The `mjxwalk` command line (a shell over the pure core)."""

import atexit
import os
import sys
import time

import mjxwalk.cli.errors as errors
import mjxwalk.cli.provenance as provenance
from mjxwalk.cli.parser import build_parser  # noqa: F401  (re-exported)
from mjxwalk.cli.runtime import pin_to_one_core, start_backends, use_all_cpu_cores, use_compilation_cache  # noqa: F401
from mjxwalk.engine.sweep import signals_interrupt


def main(argv=None) -> int:
  """Parses argv (default: sys.argv[1:]), sets JAX up for the command and runs it; returns the
  exit code: 0, 2 for a usage or input error, 1 for a failed write or an internal error (its
  traceback in a log file), 128 + the signal for an interrupted sweep; a one-line message on
  stderr says which (cli.errors)."""
  argv = sys.argv[1:] if argv is None else list(argv)
  args = build_parser().parse_args(argv)
  t0, state = time.monotonic(), provenance.code_state()
  code = _run(args)
  if code != 2 and args.cmd not in ("report", "robot-sim"):  # a usage or input error made nothing
    try:
      provenance.write_all(args, argv, code or 0, time.monotonic() - t0, state)
    except Exception as e:  # noqa: BLE001 (the command's own outcome stands; the record's failure is told)
      print(f"mjxwalk: no provenance.json written: {e}", file=sys.stderr)
  return code


def _run(args) -> int:
  if args.cmd == "hw":
    pin_to_one_core(args.cpu)
    import jax

    jax.config.update("jax_cpu_enable_async_dispatch", False)  # run each tick on this thread
  elif args.cmd not in ("robot-sim", "report"):
    use_all_cpu_cores()
    use_compilation_cache()
    if args.cmd in ("sweep", "study") and not getattr(args, "coordinator", None):  # distributed: initialize first
      start_backends()
  try:
    with signals_interrupt():  # SIGTERM ends every command as Ctrl-C does: a line, 143, provenance
      return args.fn(args)
  except BaseException as e:  # noqa: BLE001 (every error ends in a line and an exit code, never an abort)
    return errors.exit_code(args, e)


def run():
  """The `mjxwalk` console script: main(), then the process's end without the interpreter's
  teardown. The exit's handlers run (logging's flush, JAX's clean-up, weakref finalizers) and the
  streams are flushed, as a normal exit would; then os._exit skips freeing a sweep's objects and
  JAX's runtime one by one, which the OS does at once (docs/performance.md has the seconds this
  saves). An exception or SystemExit from main() (an argparse usage error) takes the normal exit.
  Python callers use main()."""
  code = main()
  atexit._run_exitfuncs()  # noqa: SLF001 (the handlers a normal exit runs; os._exit runs none)
  for stream in (sys.stdout, sys.stderr):
    try:
      stream.flush()
    except (OSError, ValueError):  # a closed pipe or stream: nothing more can reach it
      pass
  os._exit(code or 0)
