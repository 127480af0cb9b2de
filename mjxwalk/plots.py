"""Figures (matplotlib, a shell): gait plots in the style of the paper's Figs. 9-11, stick figures."""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from mjxwalk import biped  # noqa: E402

LEG_COLORS = ("tab:red", "tab:green")


def save(fig, path_png: str):
  """Saves a figure as PNG and PDF next to each other, creating the folder."""
  os.makedirs(os.path.dirname(os.path.abspath(path_png)), exist_ok=True)
  fig.savefig(path_png, dpi=120, bbox_inches="tight")
  fig.savefig(os.path.splitext(path_png)[0] + ".pdf", bbox_inches="tight")
  plt.close(fig)


def stick_points(m: mujoco.MjModel, qpos_rows):
  """World (x, z) of torso top, hip, knees and soles for each qpos row: dict of (T, 2) arrays."""
  d = mujoco.MjData(m)
  names = dict(hip="torso", lknee="lshank", rknee="rshank")
  out = {k: [] for k in ("top", "hip", "lknee", "rknee", "lsole", "rsole")}
  top = m.geom("torso").pos + np.array([0, 0, m.geom("torso").size[2]])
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


def strip_figure(m, res, path_png: str, title: str, t_from: float = None, frames: int = 12, span: float = 0.9,
                 spread: float = 0.3):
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
  fig, ax = plt.subplots(figsize=(14, 2.8), constrained_layout=True)
  for i in range(len(ks)):
    draw_stick(ax, pts, i, dx=spread * i)
    ax.text(pts["hip"][i, 0] + spread * i, 0.68, f"{t[ks[i]]:.2f}", ha="center", fontsize=7)
  ax.axhline(0, color="k", lw=1)
  ax.set_aspect("equal")
  ax.set_ylim(-0.05, 0.75)
  ax.set_xlabel(f"x [m] (frame i drawn {spread} i m further on)")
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
