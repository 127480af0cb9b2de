"""Replays a finished sweep's outcomes through the stream's schedule, for other queue orders.

Each run case occupies a slot for ceil(d / window) windows, d its steps_after x STEP_S if
tolerated, else its fall time (+ 0.05 s); at each window's start the free slots take the next
pending cases. Windows with more than `tail` cases in flight cost FULL_S, the others TAIL_S (the
stream's tail on fewer slots). An estimate of the stream's shape (README, "Speed", session 9),
not a measurement: the GPU's window log is.

  python scripts/schedule_replay.py figures/fig3_conv [--slots 16384 --tail 2048 --window 1.0]
"""

import argparse

import numpy as np

from mjxwalk import sweep

STEP_S = 0.42  # s per heel strike, the steady gait's step time
FULL_S, TAIL_S = 0.99, 0.47  # s per window at 16,384 and at 2,048 slots (H200, session 6's window log)


def replay(dur_windows, order, slots, tail):
  """(windows, estimated seconds, cases in flight per window) for cases entering in `order`."""
  queue, ends, log = list(order[::-1]), [], []
  while queue or ends:
    w = len(log)
    ends = [e for e in ends if e > w]
    while queue and len(ends) < slots:
      ends.append(w + dur_windows[queue.pop()])
    if not ends:
      break
    log.append(len(ends))
  return len(log), sum(FULL_S if n > tail else TAIL_S for n in log), log


def main():
  ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  ap.add_argument("folder")
  ap.add_argument("--slots", type=int, default=16384)
  ap.add_argument("--tail", type=int, default=2048)
  ap.add_argument("--window", type=float, default=1.0, help="s")
  a = ap.parse_args()
  r = sweep.read_results_csv(sweep.results_path(a.folder))
  run = np.flatnonzero(~np.isin(r["status"], ("unvisited", "no_gait")))
  tol = r["status"][run] == "tolerated"
  d = np.where(tol, r["steps_after"][run] * STEP_S, np.nan_to_num(r["fall_time_s"][run], nan=1.0) + 0.05)
  dur = np.ceil(d / a.window).astype(int)
  cases = dict(force=r["force_N"][run], duration=r["duration_s"][run])
  orders = {"table": np.arange(run.size), "hardest first": np.array(sweep.queue_order(cases, range(run.size))),
            "longest first (true durations)": np.argsort(-dur, kind="stable")}
  print(f"{run.size} cases, {dur.sum()} case-windows: at least {dur.sum() / a.slots:.1f} windows of {a.slots} slots")
  for name, order in orders.items():
    n, est, log = replay(dur, order, a.slots, a.tail)
    print(f"{name:32s} {n:3d} windows, about {est:5.1f} s; the last in flight: {log[-6:]}")


if __name__ == "__main__":
  main()
