"""Figures of walks: gait plots in the style of the paper's Figs. 9-11, stick figures and GIFs,
the push response, a ground course and the hardware loop's log."""

import json
import os

import mujoco
import numpy as np

from mjxwalk.base import paper
from mjxwalk.core import biped
from mjxwalk.plots.common import LEG_COLORS, plt, save
from mjxwalk.robot import ground as ground_mod


def stick_points(m: mujoco.MjModel, qpos_rows):
  """World (x, z) of torso top, hip, knees and soles for each qpos row: dict of (T, 2) arrays."""
  d = mujoco.MjData(m)
  names = dict(hip="torso", lknee="lshank", rknee="rshank")
  out = {k: [] for k in ("top", "hip", "lknee", "rknee", "lsole", "rsole")}
  g = m.geom("torso")
  half = g.size[2] if m.geom_type[g.id] == mujoco.mjtGeom.mjGEOM_BOX else g.size[1]  # a box's, a capsule's
  top = g.pos + np.array([0, 0, half])
  for q in qpos_rows:
    d.qpos[:] = q
    mujoco.mj_kinematics(m, d)
    for k, b in names.items():
      out[k].append(d.xpos[m.body(b).id][[0, 2]])
    for s in biped.SOLES:
      out[s].append(d.geom_xpos[m.geom(s).id][[0, 2]])
    out["top"].append((d.xpos[m.body("torso").id] + d.xmat[m.body("torso").id].reshape(3, 3) @ top)[[0, 2]])
  return {k: np.array(v) for k, v in out.items()}


def draw_stick(ax, pts, k, alpha=1.0, radius=0.04, dx=0.0):
  """Draws frame k of stick_points on ax, shifted by dx along x (left leg red, right green)."""
  sh = np.array([dx, 0.0])
  h = pts["hip"][k] + sh
  ax.plot(*np.stack([pts["top"][k] + sh, h]).T, color="tab:blue", lw=3, alpha=alpha)
  for leg, (kn, so) in enumerate((("lknee", "lsole"), ("rknee", "rsole"))):
    ax.plot(*np.stack([h, pts[kn][k] + sh, pts[so][k] + sh]).T, color=LEG_COLORS[leg], lw=2, alpha=alpha)
    ax.add_patch(plt.Circle(pts[so][k] + sh, radius, color=LEG_COLORS[leg], fill=False, alpha=alpha))


def gait_figure(res, path_png: str, title: str, window: float = 5.0):
  """Fig. 9/11 style: left-leg joints desired vs actual with heel strikes (the last `window` s, or
  up to the fall), and the stepping period per step over the whole walk."""
  tr = res.trace
  end = tr["t"][-1] if not res.fell else min(tr["t"][-1], res.fall_time + 0.5)
  keep = (tr["t"] >= end - window) & (tr["t"] <= end)
  t = tr["t"][keep]
  fig, axes = plt.subplots(3, 1, figsize=(9, 8), constrained_layout=True)
  for ax, j, name in ((axes[0], 0, "L-HIP"), (axes[1], 1, "L-KNEE")):
    ax.plot(t, tr["q_des"][keep, j], "--", color="k", lw=1, label="desired")
    ax.plot(t, tr["q"][keep, j], color="tab:red", lw=1.2, label="actual")
    for ts, leg in zip(res.strike_t, res.strike_leg):
      if leg == biped.LEFT and t[0] <= ts <= t[-1]:
        ax.axvline(ts, color="0.6", lw=0.6, zorder=0)
    ax.set_ylabel(f"{name} [rad]")
    ax.legend(loc="upper right", fontsize=8)
  axes[0].set_title(f"{title} — grey lines: left heel strikes")
  axes[1].set_xlabel("time [s]")
  ax = axes[2]
  if res.strike_t.size > 1:
    ax.plot(np.arange(2, res.strike_t.size + 1), np.diff(res.strike_t), "o-", ms=3)
  ax.axhline(0.37, color="tab:orange", ls=":", label="paper 0.37 s")
  ax.set_xlabel("step")
  ax.set_ylabel("stepping period [s]")
  ax.legend(fontsize=8)
  save(fig, path_png)


def strip_figure(
  m, res, path_png: str, title: str, t_from: float = None, frames: int = 12, span: float = 0.9, spread: float = 0.3
):
  """A strip of stick figures over `span` s of the walk, from t_from (default: the last span).

  Frame i is drawn `spread` * i m further along x than it stood, so the frames do not overlap.
  """
  tr = res.trace
  t = tr["t"]
  end = t[-1] if res.fall_time == np.inf else min(t[-1], res.fall_time)
  t0 = max(t[0], end - span) if t_from is None else t_from
  ks = np.searchsorted(t, np.linspace(t0, min(t0 + span, end), frames))
  ks = np.clip(ks, 0, len(t) - 1)
  pts = stick_points(m, tr["qpos"][ks])
  scale = max(1.0, float(np.max(pts["top"][:, 1])) / 0.7)  # a robot taller than the shipped biped: drawn to fit
  spread *= scale
  fig, ax = plt.subplots(figsize=(14, 2.8), constrained_layout=True)
  for i in range(len(ks)):
    draw_stick(ax, pts, i, dx=spread * i, radius=0.04 * scale)
    ax.text(pts["hip"][i, 0] + spread * i, 0.68 * scale, f"{t[ks[i]]:.2f}", ha="center", fontsize=7)
  ax.axhline(0, color="k", lw=1)
  ax.set_aspect("equal")
  ax.set_ylim(-0.05 * scale, 0.75 * scale)
  ax.set_xlabel(f"x [m] (frame i drawn {spread:.2g} i m further on)")
  ax.set_title(f"{title}: {t[ks[0]]:.2f}–{t[ks[-1]]:.2f} s (time above each frame; left leg red)")
  save(fig, path_png)


def gif(m, res, path: str, fps: int = 20, seconds: float = None):
  """An animation of the walk: MuJoCo's renderer where OpenGL works, else matplotlib sticks."""
  tr = res.trace
  t = tr["t"]
  n = len(t) if seconds is None else int(np.searchsorted(t, t[0] + seconds))
  ks = np.searchsorted(t, np.arange(t[0], t[n - 1], 1.0 / fps))
  os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
  try:
    frames = _render_mujoco(m, tr["qpos"][ks])
    from PIL import Image

    imgs = [Image.fromarray(f) for f in frames]
    imgs[0].save(path, save_all=True, append_images=imgs[1:], duration=int(1000 / fps), loop=0)
    return "mujoco"
  except Exception:  # no OpenGL context here: fall back to a stick figure
    pass
  from matplotlib.animation import FuncAnimation, PillowWriter

  pts = stick_points(m, tr["qpos"][ks])
  fig, ax = plt.subplots(figsize=(5, 2.6), dpi=80)

  def frame(i):
    ax.clear()
    x = pts["hip"][i, 0]
    ax.set_xlim(x - 0.6, x + 0.6)
    ax.set_ylim(-0.05, 0.7)
    ax.set_aspect("equal")
    ax.axhline(0, color="k", lw=1)
    for g in np.arange(np.floor(x - 0.6), x + 0.6, 0.1):
      ax.axvline(g, color="0.9", lw=0.5, zorder=0)
    draw_stick(ax, pts, i)
    ax.set_title(f"t = {t[ks[i]]:.2f} s")

  FuncAnimation(fig, frame, frames=len(ks)).save(path, writer=PillowWriter(fps=fps))
  plt.close(fig)
  return "matplotlib"


def _render_mujoco(m, qpos_rows):
  r = mujoco.Renderer(m, 240, 320)
  d = mujoco.MjData(m)
  out = []
  for q in qpos_rows:
    d.qpos[:] = q
    mujoco.mj_forward(m, d)
    r.update_scene(d, camera="side")
    out.append(r.render())
  r.close()
  return out


def response_figure(m, results: dict, path_png: str, title: str):
  """Paper Figs. 4/5: one push, with reset and without: joint angles, hip height, phase, sticks.

  results: {label: (WalkResult, push t_start, push duration)}. A fallen robot's traces end at its
  fall (only the soles collide with the floor, so past it the body would sink through the floor).
  """
  n = len(results)
  fig = plt.figure(figsize=(12, 3.2 + 5.6 * n), constrained_layout=True)
  gs = fig.add_gridspec(4 * n, 1, height_ratios=[1, 1, 1, 1.1] * n)
  for i, (label, (res, t0, dur)) in enumerate(results.items()):
    tr = res.trace
    stop = min(t0 + 3.0, res.fall_time) if res.fell else t0 + 3.0
    keep = (tr["t"] >= t0 - 1.0) & (tr["t"] <= stop)
    t = tr["t"][keep]
    ax = fig.add_subplot(gs[4 * i])
    for j, name in enumerate(("L-HIP", "L-KNEE", "R-HIP", "R-KNEE")):
      ax.plot(t, tr["q"][keep, j], lw=1, label=name)
    ax.axvspan(t0, t0 + dur, color="tab:purple", alpha=0.2, label="push")
    outcome = f"fell at {res.fall_time:.2f} s ({res.fall_cause})" if res.fell else "walks on"
    ax.set_title(f"({chr(97 + i)}) {label}: {outcome}")
    ax.set_ylabel("joint [rad]")
    ax.legend(fontsize=7, ncol=5, loc="upper right")
    ax = fig.add_subplot(gs[4 * i + 1])
    ax.plot(t, tr["hip_z"][keep], color="k")
    ax.axhline(biped.FALL_HIP_HEIGHT, color="tab:red", ls=":", lw=0.8)
    ax.axvspan(t0, t0 + dur, color="tab:purple", alpha=0.2)
    ax.set_ylabel("hip height [m]")
    ax = fig.add_subplot(gs[4 * i + 2])
    ax.plot(t, tr["phi_ref"][keep], color="tab:blue", lw=1, label=r"$\phi_{ref}$")
    ax.plot(t, tr["phi"][keep, 0], color="tab:red", lw=1, ls="--", label=r"$\phi_1$ (L-HIP)")
    ax.axvspan(t0, t0 + dur, color="tab:purple", alpha=0.2)
    ax.set_ylabel("phase [rad]")
    ax.set_xlabel("time [s]" + (" (the trace ends at the fall)" if res.fell else ""))
    ax.legend(fontsize=7, loc="upper right")
    ax = fig.add_subplot(gs[4 * i + 3])
    end = min(t[-1], res.fall_time if res.fell else t[-1])
    ks = np.searchsorted(tr["t"], np.linspace(t0 - 0.2, end, 10))
    ks = np.clip(ks, 0, len(tr["t"]) - 1)
    pts = stick_points(m, tr["qpos"][ks])
    for k in range(len(ks)):
      draw_stick(ax, pts, k, dx=0.3 * k)
      ax.text(pts["hip"][k, 0] + 0.3 * k, 0.7, f"{tr['t'][ks[k]]:.2f}", ha="center", fontsize=7)
    ax.axhline(0, color="k", lw=1)
    ax.set_aspect("equal")
    ax.set_ylim(-0.05, 0.78)
    ax.set_yticks([])
    ax.set_xlabel("x [m] (frame k drawn 0.3 k m further on; time above)")
  fig.suptitle(title)
  save(fig, path_png)


def hw_figure(log_path: str, path_png: str):
  """Figs. 9-11 from a hardware-loop log: left-leg joints desired vs actual with heel strikes,
  torque commands, and stepping period per step."""
  z = np.load(log_path, allow_pickle=False)
  rep = json.loads(str(z["report"]))
  t, ok = z["t"], z["t"] > 0
  strikes = np.flatnonzero(z["strike"].any(axis=1))
  st, legs = t[strikes], np.where(z["strike"][strikes, 0], 0, 1)
  end = t[ok][-1]
  keep = ok & (t >= end - 4.0)
  fig, axes = plt.subplots(4, 1, figsize=(9, 10), constrained_layout=True)
  for ax, j, name in ((axes[0], 0, "L-HIP"), (axes[1], 1, "L-KNEE")):
    ax.plot(t[keep], z["q_des"][keep, j], "--", color="k", lw=1, label="desired")
    ax.plot(t[keep], z["q"][keep, j], color="tab:red", lw=1.2, label="actual")
    for ts, leg in zip(st, legs):
      if leg == biped.LEFT and t[keep][0] <= ts <= end:
        ax.axvline(ts, color="0.6", lw=0.6, zorder=0)
    ax.set_ylabel(f"{name} [rad]")
    ax.legend(fontsize=8, loc="upper right")
  axes[0].set_title(
    f"{rep['backend']} at {rep['rate_hz']:g} Hz: tick p50 {rep['tick_p50_us']:.0f} us, "
    f"p99 {rep['tick_p99_us']:.0f} us (grey: left heel strikes)"
  )
  ax = axes[2]
  ax.plot(t[keep], z["tau"][keep, 0], lw=1, label="L-HIP")
  ax.plot(t[keep], z["tau"][keep, 1], lw=1, label="L-KNEE")
  ax.set_ylabel("torque command [N m]")
  ax.set_xlabel("robot time [s]")
  ax.legend(fontsize=8, loc="upper right")
  ax = axes[3]
  if st.size > 1:
    ax.plot(np.arange(2, st.size + 1), np.diff(st), "o-", ms=3)
  ax.set_xlabel("step")
  ax.set_ylabel("stepping period [s]")
  save(fig, path_png)


def _ground_regions(ground: str):
  """(x from, x to, label, colour) of the special ground stretches."""
  if ground == "seesaw":
    s = ground_mod.SEESAW
    return [(s["x"] - s["half_length"], s["x"] + s["half_length"], "see-saw", "tab:brown")]
  if ground == "patches":
    colours = dict(carpet="tab:red", cork="tab:orange", metal="tab:blue")
    return [
      (x0, x1, f"{name} (mu {ground_mod.FRICTION[name]:g})", colours[name]) for name, x0, x1 in ground_mod.PATCHES
    ]
  return []


def course_figure(m, results: dict, path_png: str, ground: str):
  """Paper Figs. 9-11 over a ground course, one column per condition: left hip and knee desired
  vs actual with heel strikes (Fig. 9), the four torque commands (Fig. 10), and the stepping
  period per step against where the step landed (Fig. 11); the special ground shaded."""
  paper_period = paper.GAIT["period_s"]
  regions = _ground_regions(ground)
  fig, axes = plt.subplots(4, len(results), figsize=(6.5 * len(results), 10), squeeze=False, constrained_layout=True)
  for col, (label, res) in enumerate(results.items()):
    tr = res.trace
    t, x = tr["t"], tr["x"]
    if regions:  # the stretch from 0.6 m before the first region to 0.6 m after the last
      lo, hi = regions[0][0] - 0.6, regions[-1][1] + 0.6
      sel = (x >= lo) & (x <= hi)
      if not sel.any():
        sel = np.ones_like(t, bool)
    else:
      sel = np.ones_like(t, bool)
    end = res.fall_time + 0.3 if res.fell else t[-1]
    sel &= t <= end
    if not sel.any():  # fell before the stretch: the walk up to the fall
      sel = t <= end
    ts = t[sel]

    def shade(ax):
      for x0, x1, _, c in regions:
        on = sel & (x >= x0) & (x <= x1)
        if on.any():
          ax.axvspan(t[on][0], t[on][-1], color=c, alpha=0.12, lw=0)

    for row, (j, name) in enumerate(((0, "L-HIP"), (1, "L-KNEE"))):
      ax = axes[row, col]
      ax.plot(ts, tr["q_des"][sel, j], "--", color="k", lw=0.9, label="desired")
      ax.plot(ts, tr["q"][sel, j], color="tab:red", lw=1.1, label="actual")
      for s_t, leg in zip(res.strike_t, res.strike_leg):
        if leg == biped.LEFT and ts[0] <= s_t <= ts[-1]:
          ax.axvline(s_t, color="0.6", lw=0.5, zorder=0)
      shade(ax)
      ax.set_ylabel(f"{name} [rad]")
      ax.legend(loc="upper right", fontsize=7)
    axes[0, col].set_title(
      f"{label}: {f'fell at {res.fall_time:.2f} s' if res.fell else 'walked'}, "
      f"{res.steps} steps (grey: left heel strikes)",
      fontsize=9,
    )
    ax = axes[2, col]
    for j, name in enumerate(biped.robot_facts(m).get("joints", biped.JOINTS)):  # the robot's joints
      ax.plot(ts, tr["tau"][sel, j], lw=0.8, label=name)
    shade(ax)
    ax.set_ylabel("torque command [N m]")
    ax.set_xlabel("time [s]")
    ax.legend(loc="upper right", fontsize=7, ncol=4)
    ax = axes[3, col]
    st = res.strike_t
    if st.size > 1:
      xs = np.interp(st[1:], t, x)
      ax.plot(xs, np.diff(st), "o-", ms=3, color="tab:purple")
    for x0, x1, name, c in regions:
      ax.axvspan(x0, x1, color=c, alpha=0.15, lw=0, label=name)
    ax.axhline(paper_period, color="tab:orange", ls=":", label=f"paper {paper_period:g} s")
    ax.set_xlabel("hip x at the heel strike [m]")
    ax.set_ylabel("stepping period [s]")
    ax.legend(fontsize=7)
  fig.suptitle(f"Walking over {ground} (cf. paper Figs. 9-11)", fontsize=11)
  save(fig, path_png)
