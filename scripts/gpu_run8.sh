#!/usr/bin/env bash
# Sessions 15 and 16's device call. Usage: [RUNS="NAME:KIND ..."] scripts/gpu_run8.sh OUT
# 1. Where a command's time goes before the sweep: fresh processes timing `import jax`, the
#    backends' start (jax.devices()) and the package's imports, one after another and with the
#    backends started in a thread (cli.start_backends) while the package imports.
# 2. Fig. 3 cold (an empty MJXWALK_CACHE each run) with the fast protocol: this code with
#    protocol.line_search = "scan" (new), with the line search unrolled (unr), and da28322's
#    package (old: .ab/old_da28322/mjxwalk, carried), alternating after a first run that warms the
#    machine (new, old, new, unrolled, rol, new, rol); then the last one warm. rol: this code
#    with the solver's iterations kept as a loop too (protocol.solver_loop = "scan", session 16).
set -u
OUT=${1:?usage: scripts/gpu_run8.sh OUT}
REPO=$PWD
source scripts/gpu_common.sh
export TAIL=2
export F="solver_iterations=2 ls_iterations=4 converge_strikes=4 settle_device=cpu chunk=16384"
imports() {  # MODE: serial | thread
  python3 - "$1" <<'PY'
import sys, time
t0 = time.perf_counter()
import jax
t1 = time.perf_counter()
if sys.argv[1] == "thread":
  from mjxwalk import cli
  th = cli.start_backends()
  from mjxwalk import sweep  # noqa: F401 (MJX and the package)
  t2 = time.perf_counter()
  devs = jax.devices()
  t3 = time.perf_counter()
  print(f"imports thread: import jax {t1 - t0:.2f} s, package while the backends start {t2 - t1:.2f} s, "
        f"then waited {t3 - t2:.2f} s for {devs[0]}; in all {t3 - t0:.2f} s")
else:
  devs = jax.devices()
  t2 = time.perf_counter()
  from mjxwalk import sweep  # noqa: F401
  t3 = time.perf_counter()
  print(f"imports serial: import jax {t1 - t0:.2f} s, backends {t2 - t1:.2f} s ({devs[0]}), package {t3 - t2:.2f} s; "
        f"in all {t3 - t0:.2f} s")
PY
}
for mode in serial thread; do imports $mode; done 2>&1 | grep -v Warning
rm -rf /tmp/old && mkdir -p /tmp/old && cp -r .ab/old_da28322/mjxwalk /tmp/old/
one() {  # NAME old|new|unr|rol [CACHE: another run's NAME, whose caches it finds warm]
  export MJXWALK_CACHE=/tmp/x8_${3:-$1}
  case $2 in
    old) (cd /tmp/old && sweep "$1" "$REPO/sweeps/fig3.toml" 100 $F) ;;
    rol) sweep "$1" sweeps/fig3.toml 100 $F solver_loop=scan line_search=scan ;;
    new) sweep "$1" sweeps/fig3.toml 100 $F line_search=scan ;;
    unr) sweep "$1" sweeps/fig3.toml 100 $F ;;
  esac
}
# RUNS: NAME:KIND ... in order (KIND old, new, unr or rol); the last run's cache serves the warm ones
RUNS=${RUNS:-"new0:new old1:old new1:new unr1:unr rol1:rol new2:new rol2:rol"}
for r in $RUNS; do one "${r%%:*}" "${r##*:}"; done
last=${RUNS##* }
one "${last%%:*}_warm" "${last##*:}" "${last%%:*}"
# 3. The process's exit (interpreter shutdown, the backends' teardown): a warm sweep run from
#    Python, which prints the process's age when cli.main returns; bash's time gives the rest.
#    Once with Python's normal exit, once with the console script's (cli.run, session 17; the
#    sweeps above, `python3 -m mjxwalk.cli`, end by it too, but for old).
case ${last##*:} in rol) X="solver_loop=scan line_search=scan" ;; new) X="line_search=scan" ;; *) X="" ;; esac
for ending in normal fast; do  # fast: the console script's end (cli.run: os._exit after the exit's handlers)
rm -rf /tmp/runs/exit_warm
( time ENDING=$ending F="$F $X" python3 - <<'PY'
import os, sys, time
from mjxwalk import cli
argv = ["sweep", "sweeps/fig3.toml", "--out", "/tmp/runs/exit_warm", "--quiet"] + [
    a for kv in os.environ["F"].split() for a in ("--protocol", kv)]
main = cli.main
def timed(_=None):
  code = main(argv)
  start = float(open("/proc/self/stat").read().split()[21]) / os.sysconf("SC_CLK_TCK")
  print(f"exit_warm {os.environ['ENDING']}: cli.main returned {code} at the process's age "
        f"{time.clock_gettime(time.CLOCK_BOOTTIME) - start:.2f} s", file=sys.stderr)
  return code
if os.environ["ENDING"] == "fast":
  cli.main = timed
  cli.run()
timed()
PY
) 2>&1 | grep -v "^ *$" | tail -5
done
