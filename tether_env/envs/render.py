"""Frames of a tethered floater for `render_mode="rgb_array"`: a side view, drawn with Agg.

The drawing is a pure function of a `Scene` (positions in metres, tensions in newtons)
that the environment fills from the simulator's state; no physics here. One matplotlib
figure is kept per renderer and its artists are updated in place, so a frame costs a few
milliseconds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

WATER = "#9ecae1"
SEABED = "#b59b6d"
HULL = "#fdae6b"
HULL_EDGE = "#7f2704"


@dataclass(frozen=True)
class Scene:
    """What one frame shows. Coordinates: x along the waves, z up, origin at the anchor (m)."""

    surface_x: np.ndarray  # (n,) m, where the free surface is drawn
    surface_z: np.ndarray  # (n,) m, its elevation above the seabed
    hull: np.ndarray  # (k, 2) m, outline of the hull, closed polygon
    line: np.ndarray  # (m, 2) m, the tether from the anchor to the keel pin
    tension: float  # N, at the anchor
    pretension: float  # N, the installation's static tension
    damper: float | None  # fraction of c_max, or None without a damper
    stroke: float | None  # fraction of the stroke limit, or None without a tensioner
    caption: str


def hull_outline(sections, cog_height: float, cog: tuple[float, float],
                 pitch: float) -> np.ndarray:
    """(k, 2) outline of stacked cylinder sections (diameter, height from the keel up),
    rotated by `pitch` (rad, top toward +x) about the CoG at `cog` (m)."""
    z = np.concatenate([[0.0], np.cumsum([s.height for s in sections])]) - cog_height
    half = np.array([s.diameter / 2 for s in sections])
    right = [(half[i], z[j]) for i in range(len(half)) for j in (i, i + 1)]
    left = [(-x, h) for x, h in reversed(right)]
    local = np.array(right + left + right[:1])
    c, s = np.cos(pitch), np.sin(pitch)
    # body axis up = (sin p, cos p); body x = (cos p, -sin p)
    x = cog[0] + local[:, 0] * c + local[:, 1] * s
    zz = cog[1] - local[:, 0] * s + local[:, 1] * c
    return np.column_stack([x, zz])


class FrameRenderer:
    """Draws Scenes into (height, width, 3) uint8 frames, for a fixed view of one floater."""

    def __init__(self, depth: float, span: float, top: float, width: int = 480,
                 height: int = 480):
        """depth: water depth (m); span: half-width of the view (m); top: height of the view
        above the still water level (m)."""
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        self.depth, self.width, self.height = depth, int(width), int(height)
        dpi = 100
        self.fig = Figure(figsize=(width / dpi, height / dpi), dpi=dpi)
        self.canvas = FigureCanvasAgg(self.fig)
        ax = self.fig.add_axes((0.0, 0.0, 1.0, 1.0))
        ax.set_xlim(-span, span)
        ax.set_ylim(-0.04 * depth, depth + top)
        ax.set_aspect("auto")
        ax.axis("off")
        ax.add_patch(_rect(-span, -0.04 * depth, 2 * span, 0.04 * depth, SEABED))
        from matplotlib.patches import Polygon

        self.water = ax.add_patch(Polygon(np.zeros((3, 2)), closed=True, color=WATER, lw=0,
                                          zorder=1))
        self.ax, self.span = ax, span
        self.hull = ax.fill([0], [0], facecolor=HULL, edgecolor=HULL_EDGE, lw=1.2, zorder=3)[0]
        (self.line,) = ax.plot([], [], lw=3.0, zorder=2, solid_capstyle="round")
        ax.plot([0], [0], marker="^", color="k", ms=7, zorder=4)
        self.caption = ax.text(0.02, 0.98, "", transform=ax.transAxes, va="top", ha="left",
                               family="monospace", fontsize=8, zorder=5)
        self.gauges = ax.text(0.98, 0.98, "", transform=ax.transAxes, va="top", ha="right",
                              family="monospace", fontsize=8, zorder=5)
        from matplotlib import colormaps

        self.cmap = colormaps["RdYlBu_r"]

    def draw(self, scene: Scene) -> np.ndarray:
        """The frame of `scene`: (height, width, 3) uint8."""
        x, z = scene.surface_x, scene.surface_z
        self.water.set_xy(np.column_stack([np.r_[x, x[-1], x[0]], np.r_[z, 0.0, 0.0]]))
        self.hull.set_xy(scene.hull)
        self.line.set_data(scene.line[:, 0], scene.line[:, 1])
        ratio = scene.tension / scene.pretension if scene.pretension > 0 else 0.0
        slack = scene.tension <= 0
        self.line.set_color("0.35" if slack else self.cmap(np.clip(ratio / 2, 0, 1)))
        self.line.set_linestyle("--" if slack else "-")
        self.caption.set_text(scene.caption)
        self.gauges.set_text(_gauges(scene, ratio))
        self.canvas.draw()
        rgba = np.asarray(self.canvas.buffer_rgba())
        return np.ascontiguousarray(rgba[:, :, :3])

    def close(self) -> None:
        self.fig.clear()


def _gauges(scene: Scene, ratio: float) -> str:
    lines = [f"T/T0 {ratio:5.2f}" + ("  SLACK" if scene.tension <= 0 else "")]
    if scene.damper is not None:
        lines.append(f"damper {_bar(scene.damper, 0.0, 1.0)} {scene.damper:4.2f}")
    if scene.stroke is not None:
        lines.append(f"ram    {_bar(scene.stroke, -1.0, 1.0)} {scene.stroke:+4.2f}")
    return "\n".join(lines)


def _bar(value: float, lo: float, hi: float, n: int = 10) -> str:
    k = int(round(np.clip((value - lo) / (hi - lo), 0, 1) * n))
    return "[" + "#" * k + "." * (n - k) + "]"


def _rect(x, y, w, h, color):
    from matplotlib.patches import Rectangle

    return Rectangle((x, y), w, h, color=color, lw=0, zorder=0)


def renderer_for(batch) -> FrameRenderer:
    """A renderer framing `batch`'s floater: the whole water column and the hull's top."""
    cfg = batch.cfg
    depth = cfg.water_depth
    top = max(cfg.height - cfg.draft, 0.0) + 0.35 * depth
    return FrameRenderer(depth=depth, span=0.6 * (depth + top), top=top)


def scene_of(batch, i: int) -> Scene:
    """The Scene of member i of an `envs.core.FloaterBatch` now."""
    from tether_env.dynamics import layout as L
    from tether_env.waves.excitation import surface_profile

    cfg, model, sim = batch.cfg, batch.model, batch.sim
    y, p = sim.y[i], sim.params[i]
    x, z, th = (float(v) for v in np.nan_to_num(y[[L.Y_X, L.Y_Z, L.Y_TH]]))
    l1, l2 = p[L.P_L1], p[L.P_L2]
    cog = (x, l1 + l2 + z)
    keel = (x - l2 * np.sin(th), l1 + l2 + z - l2 * np.cos(th))
    anchor = (0.0, float(y[L.Y_STROKE])) if model.tether == "lumped" else (0.0, 0.0)
    nodes = [anchor]
    if model.tether == "lumped":
        base = L.Y_RAD + model.rad_b.shape[0]
        nodes += [tuple(y[k:k + 2]) for k in range(base, model.n_state, 4)]
    nodes.append(keel)
    renderer_span = 0.6 * (cfg.water_depth + max(cfg.height - cfg.draft, 0.0)
                           + 0.35 * cfg.water_depth)
    xs = np.linspace(-renderer_span, renderer_span, 160)
    t = float(batch.time()[i])
    comps = batch.components[i]
    eta = surface_profile(comps, xs, t, batch.settings.ramp) if comps is not None else 0 * xs
    tension = float(sim.observe()[i, L.C_TENSION])
    act = cfg.actuators
    damper = float(y[L.Y_DAMPER]) / act.damper_max if "damper" in batch.actuators else None
    stroke = float(y[L.Y_STROKE]) / act.tensioner_stroke if "tensioner" in batch.actuators \
        else None
    sea = batch.describe(i)["sea"] or {}
    if sea.get("kind") == "regular":
        sea_text = f"regular  w {sea['omega']:.3g} rad/s  a {100 * sea['amplitude']:.3g} cm"
    elif sea:
        sea_text = f"{sea['kind']}  Hs {100 * sea['hs']:.3g} cm  Tp {sea['tp']:.3g} s"
    else:
        sea_text = "calm"
    caption = (f"{cfg.name}  t {t:7.2f} s  pitch {np.degrees(th):+6.2f} deg\n{sea_text}\n"
               f"pretension {batch.pretension[i]:.3g} N")
    return Scene(xs, cfg.water_depth + eta, hull_outline(cfg.sections, cfg.cog_height, cog, th),
                 np.array(nodes, float), tension, float(batch.pretension[i]), damper, stroke,
                 caption)
