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


# ----------------------------------------------------------------------------- sweep figures

COND_STYLE = {"reset": dict(color="tab:blue", marker="o", label="with phase reset"),
              "no_reset": dict(color="tab:orange", marker="s", label="without phase reset")}


def fig3(results_dir: str, path_png: str, duration: float = None, params: str = None):
  """Paper Fig. 3: the largest tolerated force (every smaller grid force tolerated too) against
  phi_ref, forward (> 0) and backward (< 0), with and without reset. Unvisited phases: x marks."""
  from mjxwalk import analysis
  rows = analysis.read_tolerance(results_dir)
  durs = sorted({float(r["duration_s"]) for r in rows})
  dur = durs[0] if duration is None else duration
  prm = sorted({r["params"] for r in rows})[0] if params is None else params
  rows = [r for r in rows if np.isclose(float(r["duration_s"]), dur) and r["params"] == prm]
  fig, ax = plt.subplots(figsize=(9, 5), constrained_layout=True)
  for cond, style in COND_STYLE.items():
    for dname in ("forward", "backward"):
      sel = [r for r in rows if r["condition"] == cond and r["direction"] == dname]
      if not sel:
        continue
      ph = np.array([float(r["phase_rad"]) for r in sel])
      v = np.array([float(r["monotone_N"]) if r["state"] == "ok" else np.nan for r in sel])
      ax.plot(ph, v, lw=1.3, ms=4, color=style["color"], marker=style["marker"],
              label=f"{style['label']}" if dname == "forward" else None)
      un = np.array([r["state"] != "ok" for r in sel])
      if un.any():
        ax.plot(ph[un], np.zeros(un.sum()) + (0.15 if dname == "forward" else -0.15) * (1 if cond == "reset" else 2),
                "x", color=style["color"], ms=5, label=f"not visited ({cond})" if dname == "forward" else None)
  ax.axhline(0, color="k", lw=0.8)
  ax.set_xlim(0, 2 * np.pi)
  ax.set_xlabel(r"phase of the reference oscillator $\phi_{ref}$ at the push [rad]")
  ax.set_ylabel("largest tolerated force [N]  (forward > 0, backward < 0)")
  extra = f", {prm}" if prm else ""
  ax.set_title(f"Tolerated pushes of {dur:g} s (survive the push and walk on; cf. paper Fig. 3){extra}")
  ax.legend(fontsize=8, loc="upper right")
  ax.grid(alpha=0.3)
  save(fig, path_png)


def _edges(v):
  """Cell edges around sorted centres v (midpoints; the ends mirrored), for uneven grids."""
  v = np.asarray(v, float)
  if v.size == 1:
    return np.array([v[0] - 0.05, v[0] + 0.05])
  mid = (v[1:] + v[:-1]) / 2
  return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def survival_map(results_dir: str, path_png: str, duration: float = None):
  """Force x phase map of outcomes per condition: tolerated, fell, unvisited."""
  from mjxwalk import sweep
  res = sweep.read_results_csv(sweep.results_path(results_dir))
  dur = np.unique(res["duration_s"])[0] if duration is None else duration
  keep = np.isclose(res["duration_s"], dur) & (res["params"] == np.unique(res["params"])[0])
  conds = [c for c in ("reset", "no_reset") if (res["condition"][keep] == c).any()]
  fig, axes = plt.subplots(1, len(conds), figsize=(6 * len(conds), 5), constrained_layout=True, squeeze=False)
  codes = {"tolerated": 2, "fell": 0, "diverged": 0, "timeout": 0, "unvisited": 1, "no_gait": 1}
  cmap = matplotlib.colors.ListedColormap(["tab:red", "0.85", "tab:green"])
  for ax, cond in zip(axes[0], conds):
    sel = keep & (res["condition"] == cond)
    ph, fo = np.unique(res["phase_rad"][sel]), np.unique(res["force_N"][sel])
    grid = np.full((fo.size, ph.size), np.nan)
    for p, f, s in zip(res["phase_rad"][sel], res["force_N"][sel], res["status"][sel]):
      grid[np.searchsorted(fo, f), np.searchsorted(ph, p)] = codes[s]
    ax.pcolormesh(_edges(ph), _edges(fo), grid, cmap=cmap, vmin=0, vmax=2, shading="flat")
    ax.axhline(0, color="k", lw=0.6)
    ax.set_title(f"{COND_STYLE[cond]['label']}: {int((grid == 2).sum())} tolerated / "
                 f"{int(np.isfinite(grid).sum() - (grid == 1).sum())} run")
    ax.set_xlabel(r"$\phi_{ref}$ at the push [rad]")
    ax.set_ylabel(f"force [N] for {dur:g} s (forward > 0)")
  handles = [matplotlib.patches.Patch(color=c, label=l) for c, l in
             (("tab:green", "tolerated"), ("tab:red", "fell"), ("0.85", "phase not visited"))]
  axes[0][-1].legend(handles=handles, fontsize=8, loc="upper right")
  save(fig, path_png)


def compare_map(res_a, res_b, path_png: str, names=("a", "b")) -> dict:
  """Where two sweeps of one grid (results tables) end differently: force x phase per condition
  (the first duration and parameter set), each case coloured by both outcomes (the differing
  ones marked too, as a cell may be thin), with a's boundary bands (analysis.boundary_band: every
  case below tolerated, every case above fell) as black ticks. Returns the number of cases in
  each colour (the differing ones are those of analysis.compare)."""
  from mjxwalk import analysis
  lo, hi = analysis.boundary_band(res_a)
  run = analysis.ran(res_a) & analysis.ran(res_b)
  ta, tb = res_a["status"] == "tolerated", res_b["status"] == "tolerated"
  same = res_a["status"] == res_b["status"]
  kinds = (("both fell", "tab:red"), ("not run in both", "0.85"), ("both tolerated", "tab:green"),
           (f"{names[0]} tolerated, {names[1]} fell", "tab:blue"),
           (f"{names[1]} tolerated, {names[0]} fell", "tab:orange"), ("fell differently", "tab:purple"))
  code = np.select([~run, same & ta, same, ta, tb], [1, 2, 0, 3, 4], 5)
  dur = np.unique(res_a["duration_s"])[0]
  keep = np.isclose(res_a["duration_s"], dur) & (res_a["params"] == np.unique(res_a["params"])[0])
  conds = [c for c in ("reset", "no_reset") if (res_a["condition"][keep] == c).any()]
  fig, axes = plt.subplots(1, len(conds), figsize=(6 * len(conds), 5), constrained_layout=True, squeeze=False)
  cmap = matplotlib.colors.ListedColormap([c for _, c in kinds])
  for ax, cond in zip(axes[0], conds):
    sel = keep & (res_a["condition"] == cond)
    ph, fo = np.unique(res_a["phase_rad"][sel]), np.unique(res_a["force_N"][sel])
    grid = np.full((fo.size, ph.size), np.nan)
    grid[np.searchsorted(fo, res_a["force_N"][sel]), np.searchsorted(ph, res_a["phase_rad"][sel])] = code[sel]
    ax.pcolormesh(_edges(ph), _edges(fo), grid, cmap=cmap, vmin=-0.5, vmax=len(kinds) - 0.5, shading="flat")
    for k in (3, 4, 5):
      at = sel & (code == k)
      ax.scatter(res_a["phase_rad"][at], res_a["force_N"][at], s=14, marker="o", color=kinds[k][1],
                 edgecolors="k", linewidths=0.4, zorder=3)
    half = 0.4 * (np.min(np.diff(ph)) if ph.size > 1 else 1.0)
    for direction, sign in (("forward", 1.0), ("backward", -1.0)):
      for p in ph:
        at = sel & (res_a["direction"] == direction) & (res_a["phase_rad"] == p) & run
        if at.any():
          band = [lo[at][0], hi[at][0]]
          ax.hlines([sign * b for b in band if np.isfinite(b)], p - half, p + half, colors="k", lw=1.0)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_title(f"{COND_STYLE[cond]['label']}: {int((grid >= 3).sum())} of {int((grid != 1).sum())} run differ")
    ax.set_xlabel(r"$\phi_{ref}$ at the push [rad]")
    ax.set_ylabel(f"force [N] for {dur:g} s (forward > 0)")
  handles = [matplotlib.patches.Patch(color=c, label=l) for l, c in kinds]
  handles.append(matplotlib.lines.Line2D([], [], color="k", label=f"{names[0]}'s boundary band"))
  fig.legend(handles=handles, fontsize=8, loc="outside lower center", ncols=4)
  fig.suptitle(f"{names[0]} against {names[1]}, case by case")
  save(fig, path_png)
  return {label: int((code == k).sum()) for k, (label, _) in enumerate(kinds)}


def durations_map(results_dir: str, path_png: str, params: str = None):
  """Fig. 3 at every push duration: the largest tolerated force (every smaller grid force
  tolerated too) over phi_ref x duration, per condition and direction, from tolerance.csv."""
  from mjxwalk import analysis
  rows = analysis.read_tolerance(results_dir)
  prm = sorted({r["params"] for r in rows})[0] if params is None else params
  rows = [r for r in rows if r["params"] == prm]
  durs = sorted({float(r["duration_s"]) for r in rows})
  phases = sorted({float(r["phase_rad"]) for r in rows})
  conds = [c for c in COND_STYLE if any(r["condition"] == c for r in rows)]
  dirs = [d for d in ("forward", "backward") if any(r["direction"] == d for r in rows)]
  fig, axes = plt.subplots(len(dirs), len(conds), figsize=(6.5 * len(conds), 3.6 * len(dirs)),
                           constrained_layout=True, squeeze=False)
  for i, dname in enumerate(dirs):
    grid = {c: np.full((len(durs), len(phases)), np.nan) for c in conds}
    for r in rows:
      if r["direction"] == dname and r["state"] == "ok" and r["condition"] in grid:
        grid[r["condition"]][durs.index(float(r["duration_s"])), phases.index(float(r["phase_rad"]))] = abs(float(r["monotone_N"]))
    top = max(np.nanmax(g) for g in grid.values() if np.isfinite(g).any())
    for j, cond in enumerate(conds):
      ax = axes[i][j]
      im = ax.pcolormesh(_edges(phases), _edges(durs), grid[cond], vmin=0, vmax=top, cmap="viridis", shading="flat")
      ax.set_title(f"{COND_STYLE[cond]['label']}, {dname}")
      ax.set_xlabel(r"$\phi_{ref}$ at the push [rad]")
      ax.set_ylabel("push duration [s]")
      ax.set_facecolor("0.85")  # not visited: grey
      fig.colorbar(im, ax=ax, label=f"largest tolerated {dname} force [N]")
  fig.suptitle("Tolerated force by phase and push duration (grey: phase not visited)" + (f", {prm}" if prm else ""))
  save(fig, path_png)


def impulse_map(results_dir: str, path_png: str):
  """Force x duration outcomes at each swept phase (per condition), with curves of equal impulse."""
  from mjxwalk import sweep
  res = sweep.read_results_csv(sweep.results_path(results_dir))
  conds = [c for c in ("reset", "no_reset") if (res["condition"] == c).any()]
  phases = np.unique(res["phase_rad"])
  fig, axes = plt.subplots(len(conds), len(phases), figsize=(3.2 * len(phases), 3.2 * len(conds)),
                           constrained_layout=True, squeeze=False, sharex=True, sharey=True)
  for r, cond in enumerate(conds):
    for c, ph in enumerate(phases):
      ax = axes[r][c]
      sel = (res["condition"] == cond) & np.isclose(res["phase_rad"], ph)
      st = res["status"][sel]
      if (st == "unvisited").all():
        ax.text(0.5, 0.5, "phase not visited", transform=ax.transAxes, ha="center", color="0.5")
      else:
        ok = st == "tolerated"
        ax.scatter(res["duration_s"][sel][ok], res["force_N"][sel][ok], s=9, color="tab:green", label="tolerated")
        ax.scatter(res["duration_s"][sel][~ok], res["force_N"][sel][~ok], s=9, color="tab:red", label="fell")
      ds = np.linspace(max(0.01, res["duration_s"].min()), res["duration_s"].max(), 100)
      for imp in (1.0, 2.0, 4.0):
        for sgn in (1, -1):
          y = sgn * imp / ds
          m = np.abs(y) <= np.abs(res["force_N"]).max()
          ax.plot(ds[m], y[m], ":", color="0.4", lw=0.8)
      ax.set_title(f"{cond}, phi = {ph:.1f} rad", fontsize=9)
      if r == len(conds) - 1:
        ax.set_xlabel("duration [s]")
      if c == 0:
        ax.set_ylabel("force [N]")
  axes[0][0].legend(fontsize=7, loc="upper right")
  fig.suptitle("Which pushes the gait absorbs (dotted: equal impulse 1, 2, 4 N s)")
  save(fig, path_png)


def response_figure(m, results: dict, path_png: str, title: str):
  """Paper Figs. 4/5: one push, with reset and without: joint angles, hip height, phase, sticks.

  results: {label: (WalkResult, push t_start, push duration)}.
  """
  n = len(results)
  fig = plt.figure(figsize=(12, 3.2 + 5.6 * n), constrained_layout=True)
  gs = fig.add_gridspec(4 * n, 1, height_ratios=[1, 1, 1, 1.1] * n)
  for i, (label, (res, t0, dur)) in enumerate(results.items()):
    tr = res.trace
    keep = (tr["t"] >= t0 - 1.0) & (tr["t"] <= t0 + 3.0)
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
    ax.set_xlabel("time [s]")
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
  import json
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
  axes[0].set_title(f"{rep['backend']} at {rep['rate_hz']:g} Hz: tick p50 {rep['tick_p50_us']:.0f} us, "
                    f"p99 {rep['tick_p99_us']:.0f} us (grey: left heel strikes)")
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


STUDY_PANELS = (("period_s", "step period [s]", "viridis"), ("speed_mps", "speed [m/s]", "viridis"),
                ("omega_hat", "omega_hat at the end [rad/s]", "viridis"),
                ("steps_to_converge", "steps to converge", "magma_r"),
                ("mean_forward_N", "mean tolerated forward [N]", "plasma"),
                ("mean_backward_N", "mean tolerated backward [N]", "plasma_r"))


def _study_facets(rows):
  """Facets of a study: (condition, anneal, omega0) combinations present, in order."""
  key = lambda r: (r["condition"], r.get("anneal", 1.0), r.get("omega0", 5.71))
  return sorted({key(r) for r in rows}, key=lambda k: (k[0] != "reset", -k[1], k[2])), key


def study_heatmaps(rows, path_png: str, title: str = ""):
  """One heatmap per metric (rows) and facet (columns: condition, anneal, omega0), K0 against
  alpha; hatched cells: no steady gait; the paper's choice (K0 0.05, alpha 0.8) ringed."""
  from mjxwalk.study import PAPER_CHOICE
  facets, key = _study_facets(rows)
  k0s = sorted({r.get("K0", PAPER_CHOICE["K0"]) for r in rows})
  alphas = sorted({r.get("alpha", PAPER_CHOICE["alpha"]) for r in rows})
  fig, axes = plt.subplots(len(STUDY_PANELS), len(facets), figsize=(2.9 * len(facets) + 1.2, 2.3 * len(STUDY_PANELS)),
                           squeeze=False, constrained_layout=True)
  for i, (metric, label, cmap) in enumerate(STUDY_PANELS):
    grids = []
    for f in facets:
      g = np.full((len(k0s), len(alphas)), np.nan)
      steady = np.zeros_like(g, bool)
      for r in rows:
        if key(r) == f:
          a, b = k0s.index(r.get("K0", PAPER_CHOICE["K0"])), alphas.index(r.get("alpha", PAPER_CHOICE["alpha"]))
          g[a, b], steady[a, b] = r[metric], r["steady"]
      grids.append((g, steady))
    vals = np.concatenate([g[s & np.isfinite(g)] for g, s in grids]) if grids else np.array([])
    vmin, vmax = (np.nanmin(vals), np.nanmax(vals)) if vals.size else (0, 1)
    if vmax - vmin < 1e-9:  # one value everywhere: one colour, not the ends of the map
      vmin, vmax = vmin - 0.5, vmax + 0.5
    for j, (f, (g, steady)) in enumerate(zip(facets, grids)):
      ax = axes[i, j]
      shown = np.where(steady, g, np.nan)
      im = ax.imshow(shown, origin="lower", aspect="auto", cmap=cmap, vmin=vmin, vmax=vmax)
      for a in range(len(k0s)):
        for b in range(len(alphas)):
          if not steady[a, b]:
            ax.add_patch(plt.Rectangle((b - 0.5, a - 0.5), 1, 1, fill=False, hatch="xx", color="0.6", lw=0))
          elif np.isfinite(g[a, b]):
            rgb = im.cmap(im.norm(g[a, b]))[:3]
            ax.text(b, a, f"{g[a, b]:.2f}" if abs(g[a, b]) < 10 else f"{g[a, b]:.0f}", ha="center", va="center",
                    fontsize=6, color="k" if 0.3 * rgb[0] + 0.59 * rgb[1] + 0.11 * rgb[2] > 0.5 else "w")
      if f[0] == "reset" and abs(f[1] - PAPER_CHOICE["anneal"]) < 1e-9 and PAPER_CHOICE["K0"] in k0s \
         and PAPER_CHOICE["alpha"] in alphas:
        ax.add_patch(plt.Rectangle((alphas.index(PAPER_CHOICE["alpha"]) - 0.5, k0s.index(PAPER_CHOICE["K0"]) - 0.5),
                                   1, 1, fill=False, ec="red", lw=2))
      ax.set_xticks(range(len(alphas)), [f"{a:g}" for a in alphas], fontsize=7)
      ax.set_yticks(range(len(k0s)), [f"{k:g}" for k in k0s], fontsize=7)
      if i == 0:
        ax.set_title(f"{f[0]}, {'K = K0/n' if f[1] == 1 else ('K = K0 (constant)' if f[1] == 0 else f'K = K0/n^{f[1]:g}')}"
                     + (f", omega0 {f[2]:g}" if len({x[2] for x in facets}) > 1 else ""), fontsize=8)
      if i == len(STUDY_PANELS) - 1:
        ax.set_xlabel("alpha [rad]")
      if j == 0:
        ax.set_ylabel("K0")
    fig.colorbar(im, ax=axes[i, :], shrink=0.9, label=label)
  fig.suptitle(title or "Parameter study (red: the paper's K0 = 0.05, alpha = 0.8; hatched: no steady gait)", fontsize=10)
  save(fig, path_png)


def period_vs_alpha(rows, path_png: str, title: str = ""):
  """Step period (and mean tolerated forces) against alpha, one line per K0 (reset, anneal 1)."""
  from mjxwalk.study import PAPER_CHOICE
  sel = [r for r in rows if r["condition"] == "reset" and abs(r.get("anneal", 1.0) - 1.0) < 1e-9
         and abs(r.get("omega0", 5.71) - 5.71) < 1e-6]
  noreset = [r for r in rows if r["condition"] == "no_reset" and abs(r.get("anneal", 1.0) - 1.0) < 1e-9
             and abs(r.get("omega0", 5.71) - 5.71) < 1e-6]
  k0s = sorted({r.get("K0", PAPER_CHOICE["K0"]) for r in sel})
  fig, axes = plt.subplots(1, 3, figsize=(13, 3.8), constrained_layout=True)
  colors = plt.cm.viridis(np.linspace(0, 0.9, max(len(k0s), 1)))
  for metric, ax, label in zip(("period_s", "mean_forward_N", "mean_backward_N"), axes,
                               ("step period [s]", "mean tolerated forward [N]", "mean tolerated backward [N]")):
    for k0, c in zip(k0s, colors):
      rs = sorted([r for r in sel if r.get("K0", PAPER_CHOICE["K0"]) == k0], key=lambda r: r.get("alpha", 0.8))
      a = np.array([r.get("alpha", PAPER_CHOICE["alpha"]) for r in rs])
      v = np.array([r[metric] if r["steady"] else np.nan for r in rs])
      ax.plot(a, v, "o-", color=c, ms=3, label=f"K0 = {k0:g}")
    nr = [r[metric] for r in noreset if r["steady"] and abs(r.get("K0", 0.05) - PAPER_CHOICE["K0"]) < 1e-9]
    if nr:
      ax.axhline(float(np.median(nr)), color="k", ls=":", label="no reset (K0 0.05)")
    ax.axvline(PAPER_CHOICE["alpha"], color="red", lw=0.8, alpha=0.6)
    ax.set_xlabel("alpha [rad]")
    ax.set_ylabel(label)
    ax.grid(alpha=0.3)
  axes[0].legend(fontsize=7)
  fig.suptitle(title or "Reset offset alpha: period and robustness (reset, K = K0/n; red line: the paper's alpha)",
               fontsize=10)
  save(fig, path_png)


def _ground_regions(ground: str):
  """(x from, x to, label, colour) of the special ground stretches."""
  from mjxwalk import ground as g
  if ground == "seesaw":
    s = g.SEESAW
    return [(s["x"] - s["half_length"], s["x"] + s["half_length"], "see-saw", "tab:brown")]
  if ground == "patches":
    colours = dict(carpet="tab:red", cork="tab:orange", metal="tab:blue")
    return [(x0, x1, f"{name} (mu {g.FRICTION[name]:g})", colours[name]) for name, x0, x1 in g.PATCHES]
  return []


def course_figure(m, results: dict, path_png: str, ground: str):
  """Paper Figs. 9-11 over a ground course, one column per condition: left hip and knee desired
  vs actual with heel strikes (Fig. 9), the four torque commands (Fig. 10), and the stepping
  period per step against where the step landed (Fig. 11); the special ground shaded."""
  from mjxwalk.walk import PAPER
  paper_period = PAPER["period_s"]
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
    ts = t[sel]

    def shade(ax):
      for x0, x1, name, c in regions:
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
    axes[0, col].set_title(f"{label}: {'fell at %.2f s' % res.fall_time if res.fell else 'walked'}, "
                           f"{res.steps} steps (grey: left heel strikes)", fontsize=9)
    ax = axes[2, col]
    for j, name in enumerate(biped.JOINTS):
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


def ground_sweep_figure(csv_path: str, path_png: str):
  """Randomised ground: each sample at (friction, slope), survived or fell, per condition; and
  survival rate against slope (friction halves apart)."""
  rows = [line.rstrip("\n").split(",") for line in open(csv_path)][1:]
  conds = sorted({r[3] for r in rows}, key=lambda c: c != "reset")
  fig, axes = plt.subplots(1, len(conds) + 1, figsize=(5 * (len(conds) + 1), 4), constrained_layout=True)
  for ax, c in zip(axes, conds):
    rs = [r for r in rows if r[3] == c]
    f = np.array([float(r[1]) for r in rs])
    s = np.array([float(r[2]) for r in rs])
    ok = np.array([r[4] == "True" for r in rs])
    ax.scatter(s[ok], f[ok], s=10, c="tab:green", label=f"walked ({ok.sum()})")
    ax.scatter(s[~ok], f[~ok], s=10, c="tab:red", marker="x", label=f"fell ({(~ok).sum()})")
    ax.set_xlabel("slope [deg] (uphill > 0)")
    ax.set_ylabel("floor friction")
    ax.set_title(f"{c}: survival {100 * ok.mean():.0f} %")
    ax.legend(fontsize=7, loc="upper right")
  ax = axes[-1]
  all_s = np.array([float(r[2]) for r in rows])
  edges = np.linspace(all_s.min(), all_s.max(), 9)
  mid = 0.5 * (edges[1:] + edges[:-1])
  for c, ls in zip(conds, ("-", "--")):
    rs = [r for r in rows if r[3] == c]
    s = np.array([float(r[2]) for r in rs])
    ok = np.array([r[4] == "True" for r in rs])
    k = np.clip(np.digitize(s, edges) - 1, 0, len(mid) - 1)
    rate = [ok[k == i].mean() if (k == i).any() else np.nan for i in range(len(mid))]
    ax.plot(mid, rate, "o" + ls, label=c)
  ax.set_xlabel("slope [deg]")
  ax.set_ylabel("survival rate")
  ax.set_ylim(-0.05, 1.05)
  ax.grid(alpha=0.3)
  ax.legend(fontsize=8)
  fig.suptitle("Randomised ground (friction and slope as vmapped model fields)", fontsize=10)
  save(fig, path_png)
