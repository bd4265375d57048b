"""Assemble the numeric model of one floater for the kernel: parameters, hull, radiation.

`build_model` turns a validated FloaterConfig and its hydrodynamic database into the flat
arrays the kernel reads, for a choice of tether model (rigid, elastic, lumped), of the
paper's ablation (full, nc, lm, lmnc) and of radiation (state-space memory or constant
coefficients at a reference frequency).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from tether_env.config import geometry
from tether_env.config.floater import FloaterConfig, Installations
from tether_env.dynamics import layout as L
from tether_env.dynamics import wetted
from tether_env.dynamics.damping import LinearDamping, calibrate
from tether_env.dynamics.modes import coupled_modes
from tether_env.errors import ConfigError
from tether_env.hydro import database
from tether_env.numerics import cumulative_sum, pairwise_sum

ABLATIONS = {  # name -> (hydrostatics follow the floater, linear mooring)
    "full": (True, False),
    "nc": (False, False),
    "lm": (True, True),
    "lmnc": (False, True),
}
TETHERS = {"rigid": L.TETHER_RIGID, "elastic": L.TETHER_ELASTIC, "lumped": L.TETHER_LUMPED}
RADIATION = ("memory", "constant")
MIN_DT_FRACTION = 1e-3  # smallest --dt accepted, as a fraction of the model's default step
HYDROSTATICS = {"pitched": L.HYDRO_PITCHED, "heave": L.HYDRO_HEAVE,  # of the following models
                "nonlinear": L.HYDRO_NONLINEAR}
FK_SLICES = 32  # wetted-hull slices over the hull's height (nonlinear hydrostatics)
FK_POINTS = 24  # points of the stretched-depth grid of the wave pressure columns
FK_MARGIN = 0.5  # the grid reaches this fraction of the draft below the keel


@dataclass(frozen=True)
class FloaterModel:
    """Everything the kernel needs for floaters of one design (arrays are read-only)."""

    cfg: FloaterConfig
    tether: str
    ablation: str
    radiation: str
    dt: float  # s, integration step
    params: np.ndarray  # (N_PARAM,) nominal parameter row
    section_bounds: np.ndarray  # (n_sec + 1,) m above the keel
    section_areas: np.ndarray  # (n_sec,) m^2
    section_inertias: np.ndarray  # (n_sec,) m^4, waterplane second moments
    rad_a: np.ndarray  # (n_r, n_r) 1/s
    rad_b: np.ndarray  # (n_r, 3)
    rad_c: np.ndarray  # (3, n_r)
    rad_cols: np.ndarray  # (n_r, 2) int64: the columns of the <= 2 entries of each A_r row
    rad_vals: np.ndarray  # (n_r, 2) their values, 1/s (0 where a row has one entry)
    strip_heights: np.ndarray  # (n_strips,) m above the keel (Morison hull drag; 0 strips if off)
    strip_drag: np.ndarray  # (n_strips,) kg/m, 1/2 rho C_D D h of each strip
    mass_matrix: np.ndarray  # (3, 3) rigid body + A(inf) (or A(omega_ref))
    damping: LinearDamping
    pitch_frequency: float  # rad/s, coupled linear pitch mode
    pitch_motion_ratio: float  # theta1/theta2 of that mode
    hydrostatics: str = "pitched"  # of full and lm: the pitched hull, or V and GM from heave,
    # or the pitched hull plus the wave pressure over its wetted part ("nonlinear")
    fk_slices: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((0, 3)))
    # (n, 3) wetted-hull slices: axis start, end (m above the keel), radius (m); see `wetted`
    fk_grid: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(4))
    # stretched-depth grid of the wave columns (z'_0 m, spacing m, points, depth m or 0)

    @property
    def follow(self) -> bool:
        return ABLATIONS[self.ablation][0]

    @property
    def hydrostatics_code(self) -> int:
        """The kernel's hydrostatics mode (layout.HYDRO_*)."""
        return HYDROSTATICS[self.hydrostatics] if self.follow else L.HYDRO_FROZEN

    @property
    def linear_mooring(self) -> bool:
        return ABLATIONS[self.ablation][1]

    @property
    def tether_code(self) -> int:
        return TETHERS[self.tether]

    @property
    def n_strips(self) -> int:
        return int(self.strip_heights.shape[0])

    @property
    def fk_columns(self) -> int:
        """Wave columns of the nonlinear hydrostatics after the strips' (0 if off)."""
        if self.hydrostatics_code != L.HYDRO_NONLINEAR:
            return 0
        return wetted.N_HEAD + wetted.N_PER_POINT * int(self.fk_grid[2])

    @property
    def kin_width(self) -> int:
        """Columns of the kinematics table: strip velocities, then the wave columns."""
        return 2 * self.n_strips + self.fk_columns

    @property
    def n_free_nodes(self) -> int:
        """Free nodes of the lumped line (0 for the massless tethers)."""
        return self.cfg.tether.segments - 1 if self.tether == "lumped" else 0

    @property
    def n_state(self) -> int:
        return L.Y_RAD + self.rad_a.shape[0] + 4 * self.n_free_nodes

    def rest_state(self, cfg: FloaterConfig | None = None) -> np.ndarray:
        """State vector at static equilibrium (zero stroke, damper off) of this design or
        of an installation variant `cfg`; the lumped line hangs in its static shape."""
        y = np.zeros(self.n_state)
        if self.n_free_nodes:
            base = L.Y_RAD + self.rad_a.shape[0]
            y[base + 1::4] = line_statics(cfg or self.cfg)["node_heights"]
        return y

    def mode_state(self, pitch: float, cfg: FloaterConfig | None = None) -> np.ndarray:
        """At rest in the pitch mode shape: theta2 = pitch, theta1 = lambda theta2 (exact
        constraint geometry, so the tether keeps its static stretch; lumped nodes on the
        chord at their static fractions)."""
        cfg = cfg or self.cfg
        y = self.rest_state(cfg)
        heights = line_statics(cfg)["node_heights"] if self.n_free_nodes else None
        self._mode_shape(y, pitch, cfg.tether.length, heights)
        return y

    def mode_states(self, pitch, inst: Installations) -> np.ndarray:
        """`mode_state` of m installations (`FloaterConfig.installations`) at pitches (m,)
        rad, computed together: (m, n_state)."""
        pitch = np.asarray(pitch, dtype=float).reshape(-1)
        y = np.zeros((pitch.size, self.n_state))
        heights = None
        if self.n_free_nodes:
            heights = _statics(self.cfg, inst.buoyancy - self.cfg.weight,
                               inst.length)["node_heights"]
        self._mode_shape(y, pitch, inst.length, heights)
        return y

    def _mode_shape(self, y, pitch, l1, heights) -> None:
        """Write the pitch mode shape into y (..., n_state): pitch (rad) and tether length
        l1 (m) floats or (m,), lumped node heights (..., n_free) m or None."""
        th1 = self.pitch_motion_ratio * pitch
        l2 = self.cfg.cog_height
        y[..., L.Y_X] = l1 * np.sin(th1) + l2 * np.sin(pitch)
        y[..., L.Y_Z] = l1 * (np.cos(th1) - 1) + l2 * (np.cos(pitch) - 1)
        y[..., L.Y_TH] = pitch
        if heights is not None:
            base = L.Y_RAD + self.rad_a.shape[0]
            l1 = np.asarray(l1)[..., None]
            frac = heights / l1
            y[..., base::4] = frac * l1 * np.sin(np.asarray(th1)[..., None])
            y[..., base + 1::4] = frac * l1 * np.cos(np.asarray(th1)[..., None])

    def params_for(self, cfg: FloaterConfig, current: float = 0.0) -> np.ndarray:
        """Parameter row for an installation variant of the same hull (e.g. another
        pretension via FloaterConfig.with_pretension); mass and hydrodynamics are shared.
        `current` (m/s, +x): the steady current the lumped line's drag sees."""
        p = _param_row(cfg, self.mass_matrix, self.damping.matrix, self.dt)
        p[L.P_CURRENT] = current
        return p

    def params_many(self, inst: Installations, current: float = 0.0) -> np.ndarray:
        """`params_for` of m installations of this design (`FloaterConfig.installations`),
        computed together: (m, N_PARAM)."""
        p = np.tile(self.params, (inst.length.size, 1))
        if inst.length.size == 1:  # as floats: the same values without the arrays
            _installation_params(p[0], self.cfg, self.mass_matrix, float(inst.length[0]),
                                 float(inst.draft[0]), float(inst.buoyancy[0]),
                                 float(inst.gm0[0]), float(inst.waterplane_area[0]))
        else:
            _installation_params(p, self.cfg, self.mass_matrix, inst.length, inst.draft,
                                 inst.buoyancy, inst.gm0, inst.waterplane_area)
        p[:, L.P_CURRENT] = current
        return p


def linear_stiffness(cfg: FloaterConfig) -> np.ndarray:
    """Stiffness (3x3 in X, Z, theta) of the model linearised about rest: the tether at
    its static tension (physics.md sec. 3) and heave on the waterplane plus the line."""
    t_eq = cfg.buoyancy - cfg.weight
    l1, l2 = cfg.tether.length, cfg.cog_height
    k_heave = cfg.rho * cfg.g * cfg.waterplane_area + cfg.tether.axial_stiffness / l1
    k_pitch = t_eq * l2 + cfg.buoyancy * cfg.gm0 + t_eq * l2**2 / l1
    return np.array([[t_eq / l1, 0.0, -t_eq * l2 / l1],
                     [0.0, k_heave, 0.0],
                     [-t_eq * l2 / l1, 0.0, k_pitch]])


def hull_strips(cfg: FloaterConfig) -> tuple[np.ndarray, np.ndarray]:
    """Strips of the wetted hull at rest: mid-heights above the keel (m) and their Morison
    constants 1/2 rho C_D D h (kg/m)."""
    n = cfg.damping.hull_strips
    h = cfg.draft / n
    mid = (np.arange(n) + 0.5) * h
    bounds = geometry.section_bounds(cfg.sections)
    idx = np.clip(np.searchsorted(bounds, mid, side="right") - 1, 0, len(cfg.sections) - 1)
    dia = np.array([s.diameter for s in cfg.sections])[idx]
    return mid, 0.5 * cfg.rho * cfg.damping.hull_drag_coefficient * dia * h


def line_statics(cfg: FloaterConfig) -> dict:
    """Static shape of the lumped line carrying T_eq at the keel: unstretched segment length
    l0 (m), node mass and normal added mass (kg), node weight less buoyancy (N), node
    heights above the anchor (m), segment tensions from the anchor up (N)."""
    st = _statics(cfg, cfg.buoyancy - cfg.weight, cfg.tether.length)
    return {**st, **{key: float(st[key]) for key in ("l0", "node_mass", "node_added_mass",
                                                    "node_weight")}}


def _statics(cfg: FloaterConfig, t_eq, length) -> dict:
    """`line_statics` of cfg's line at keel tension t_eq (N) and length (m): floats, or
    arrays (m,) giving values (m,) and (m, n) node heights and tensions."""
    tc = cfg.tether
    n = tc.segments
    area = np.pi * tc.diameter**2 / 4
    if isinstance(t_eq, float) and isinstance(length, float):
        return _statics_one(cfg, t_eq, length, area)
    t_eq = np.asarray(t_eq, dtype=float)[..., None]
    length = np.asarray(length, dtype=float)[..., None]
    # node weights depend on l0 and l0 on the tensions: two fixed-point passes suffice
    l0 = length / n
    for _ in range(3):
        w_node = (tc.mass_per_length - cfg.rho * area) * cfg.g * l0
        tensions = t_eq - (n - 1 - np.arange(n)) * w_node
        l0 = length / np.sum(1 + tensions / tc.axial_stiffness, axis=-1, keepdims=True)
    stretched = l0 * (1 + tensions / tc.axial_stiffness)
    l0, w_node = l0[..., 0], w_node[..., 0]
    return {"l0": l0, "node_mass": tc.mass_per_length * l0,
            "node_added_mass": cfg.rho * area * l0, "node_weight": w_node,
            "node_heights": np.cumsum(stretched, axis=-1)[..., :-1], "tensions": tensions}


def _statics_one(cfg: FloaterConfig, t_eq: float, length: float, area: float) -> dict:
    """`_statics` of one keel tension t_eq (N) and length (m) with Python floats: the same
    operations in the same order (numpy's pairwise sum), so the same values."""
    tc = cfg.tether
    n, ea = tc.segments, tc.axial_stiffness
    l0 = length / n
    for _ in range(3):
        w_node = (tc.mass_per_length - cfg.rho * area) * cfg.g * l0
        tensions = [t_eq - (n - 1 - j) * w_node for j in range(n)]
        l0 = length / pairwise_sum([1 + t / ea for t in tensions])
    heights = cumulative_sum([l0 * (1 + t / ea) for t in tensions])
    return {"l0": l0, "node_mass": tc.mass_per_length * l0,
            "node_added_mass": cfg.rho * area * l0, "node_weight": w_node,
            "node_heights": np.array(heights[:-1]), "tensions": np.array(tensions)}


def _line_params(p: np.ndarray, cfg: FloaterConfig, st: dict) -> None:
    """The lumped line's entries of parameter rows p (..., N_PARAM) from its statics st."""
    tc = cfg.tether
    k_seg = tc.axial_stiffness / st["l0"]
    p[..., L.P_SEG_L0] = st["l0"]
    p[..., L.P_EA] = tc.axial_stiffness
    p[..., L.P_SEG_C] = 2 * tc.segment_damping_ratio * np.sqrt(k_seg * st["node_mass"])
    p[..., L.P_NODE_M] = st["node_mass"]
    p[..., L.P_NODE_MA] = st["node_added_mass"]
    p[..., L.P_NODE_W] = st["node_weight"]
    p[..., L.P_NODE_DRAG] = 0.5 * cfg.rho * tc.drag_coefficient * tc.diameter * st["l0"]


def lumped_dt(cfg: FloaterConfig) -> float:
    """Explicit step (s) of the lumped line: 1.8 radians of its fastest mode, where the
    kernel's midpoint RK2 is stable to 2 (on the negative real axis).

    Two modes compete: the highest axial one, 2 sqrt(k_seg / m_node), which the segments'
    damping makes about critically damped; and the keel damper at c_max on the last
    segment, which damps that node's swing about the pin at the rate
    c_max / (l_seg^2 (m_node + m_added)) (SPM: 8.8e4 1/s, faster than the axial mode).
    """
    st = line_statics(cfg)
    axial = 2 * np.sqrt(cfg.tether.axial_stiffness / st["l0"] / st["node_mass"])
    top = st["l0"] * (1 + st["tensions"][-1] / cfg.tether.axial_stiffness)
    damper = cfg.actuators.damper_max / (top**2 * (st["node_mass"] + st["node_added_mass"]))
    return float(1.8 / max(axial, damper))


def _param_row(cfg: FloaterConfig, mass: np.ndarray, damp: np.ndarray, dt: float) -> np.ndarray:
    p = np.zeros(L.N_PARAM)
    p[L.P_MINV:L.P_MINV + 9] = np.linalg.inv(mass).ravel()
    p[L.P_DAMP:L.P_DAMP + 9] = damp.ravel()
    p[L.P_L2] = cfg.cog_height
    p[L.P_WEIGHT] = cfg.weight
    p[L.P_KG] = cfg.cog_height
    p[L.P_RHOG] = cfg.rho * cfg.g
    a = cfg.actuators
    p[L.P_STROKE] = a.tensioner_stroke
    p[L.P_RATE] = a.tensioner_rate
    p[L.P_TAU_S] = a.tensioner_time_constant
    p[L.P_CMAX] = a.damper_max
    p[L.P_TAU_C] = a.damper_time_constant
    p[L.P_BAUM] = 0.2 / dt
    p[L.P_HEIGHT] = cfg.height
    _installation_params(p, cfg, mass, cfg.tether.length, cfg.draft, cfg.buoyancy, cfg.gm0,
                         cfg.waterplane_area)
    return p


def _installation_params(p, cfg: FloaterConfig, mass, length, draft, buoyancy, gm0,
                         aw) -> None:
    """The entries of parameter rows p (..., N_PARAM) that change with the installation:
    tether length (m), draft (m), buoyancy (N), GM0 (m), waterplane area (m^2), floats or
    (m,) arrays; the rest of cfg as given."""
    t_eq = buoyancy - cfg.weight  # exact equilibrium of this geometry
    l1 = length
    k = cfg.tether.axial_stiffness / l1
    p[..., L.P_L1] = l1
    p[..., L.P_L0] = l1 - t_eq / k
    p[..., L.P_K] = k
    p[..., L.P_CAX] = 2 * cfg.tether.axial_damping_ratio * np.sqrt(k * mass[1, 1])
    p[..., L.P_TEQ] = t_eq
    p[..., L.P_DRAFT] = draft
    p[..., L.P_FB0] = buoyancy
    p[..., L.P_GM0] = gm0
    p[..., L.P_AW] = aw
    _line_params(p, cfg, _statics(cfg, t_eq, length))


def _row_pairs(a: np.ndarray):
    """(columns, values), each (n, 2), of the non-zero entries of the block-diagonal `a`
    (1x1 and 2x2 blocks: real and complex-pair poles); a row with one entry repeats its
    column with value 0."""
    n = a.shape[0]
    cols = np.zeros((n, 2), np.int64)
    vals = np.zeros((n, 2))
    for i in range(n):
        nz = np.flatnonzero(a[i])
        if nz.size > 2:
            raise ValueError(f"radiation A_r row {i} has {nz.size} entries; the kernel takes "
                             "block-diagonal realisations with blocks of at most 2x2")
        nz = nz if nz.size else np.array([i])
        cols[i] = nz[0], nz[-1]
        vals[i, :nz.size] = a[i, nz]
    return cols, vals


def default_dt(cfg: FloaterConfig, mass: np.ndarray, fastest_pole: float = 0.0,
               axial: bool = True) -> float:
    """Step (s) of RK4 for the massless tethers.

    The tether's axial (heave-bounce) mode, when there is one (`axial`: elastic tether or
    linear mooring), at <= 1.25 rad per step: inside RK4's stability limit of 2.8, and the
    mode is parasitic to the wave response (its tension harmonic moves by < 0.2 %). The
    radiation poles at <= 0.75 rad per step. Capped at 40 ms: 0.5 rad per step at 12.6
    rad/s, the highest wave frequency of the test tables. The actuator lags do not bound
    it: the kernel integrates them exactly.
    """
    limits = [0.04]
    if axial:
        k = cfg.tether.axial_stiffness / cfg.tether.length
        limits.append(1.25 / np.sqrt(k / mass[1, 1]))
    if fastest_pole > 0:
        limits.append(0.75 / fastest_pole)
    return float(min(limits))


def dividing_step(model: FloaterModel, interval: float) -> FloaterModel:
    """`model` with its step shortened to the largest one that divides `interval` s (an
    environment's control interval) into whole steps."""
    steps = max(1, int(np.ceil(interval / model.dt - 1e-9)))
    dt = interval / steps
    return dataclasses.replace(model, dt=dt, params=_param_row(model.cfg, model.mass_matrix,
                                                               model.damping.matrix, dt))


def build_model(cfg: FloaterConfig, tether: str = "elastic", ablation: str = "full",
                radiation: str = "memory", dt: float | None = None, db=None,
                state_space=None, hydrostatics: str = "pitched") -> FloaterModel:
    """Numeric model of `cfg`. `db` defaults to the floater's database; `state_space` to
    the fitted radiation realisation (tether_env.hydro.radiation). `hydrostatics` of the
    models whose restoring follows the floater (full, lm): "pitched" (the exact heaved and
    pitched hull), "heave" (V and GM from the heave alone, as the paper's model) or
    "nonlinear" (pitched, plus the hydrostatic and incident-wave pressure over the wetted
    hull under the wave less its linearisation: `wetted`)."""
    for value, allowed, what in ((tether, TETHERS, "tether"), (ablation, ABLATIONS, "model"),
                                 (radiation, RADIATION, "radiation"),
                                 (hydrostatics, HYDROSTATICS, "hydrostatics")):
        if value not in allowed:
            raise ConfigError(f"unknown {what} {value!r}: choose from {', '.join(allowed)}")
    db = db if db is not None else database.load_for(cfg)
    pitch, _ = coupled_modes(cfg, db)
    rigid = np.diag([cfg.mass, cfg.mass, cfg.pitch_inertia])
    if radiation == "memory":
        if state_space is None:
            from tether_env.hydro.radiation import fit_for_floater

            state_space = fit_for_floater(cfg, db)
        mass = rigid + state_space.a_inf
        ra, rb, rc = state_space.a_r, state_space.b_r, state_space.c_r
        extra = np.zeros((3, 3))
        fastest = float(np.max(np.abs(np.linalg.eigvals(ra)))) if ra.size else 0.0
    else:
        mass = rigid + db.interp_added_mass(pitch.omega)
        ra, rb, rc = np.zeros((0, 0)), np.zeros((0, 3)), np.zeros((3, 0))
        extra = db.interp_damping(pitch.omega)
        fastest = 0.0
    damping = calibrate(cfg, db, mass, linear_stiffness(cfg), ra, rb, rc, extra)
    matrix = damping.matrix + extra
    strip_z, strip_k = np.zeros(0), np.zeros(0)
    if cfg.damping.model == "morison":
        # viscous surge/pitch damping from the hull strips instead of the fitted matrix
        strip_z, strip_k = hull_strips(cfg)
        matrix = np.diag([0.0, damping.matrix[1, 1], 0.0]) + extra
    damping = dataclasses.replace(damping, matrix=matrix)
    axial = tether != "rigid" or ABLATIONS[ablation][1]
    auto = default_dt(cfg, mass, fastest, axial)
    if tether == "lumped":
        auto = min(auto, lumped_dt(cfg))
    if dt and not dt >= MIN_DT_FRACTION * auto:
        raise ConfigError(f"--dt {dt:.3g} s is below {MIN_DT_FRACTION:g} of the default step "
                          f"{auto:.3g} s of this model: it would only cost time")
    dt = min(dt, lumped_dt(cfg)) if dt and tether == "lumped" else (dt or auto)
    bounds = geometry.section_bounds(cfg.sections)
    dia = np.array([s.diameter for s in cfg.sections])
    fk = {}
    if hydrostatics == "nonlinear":
        fk = {"fk_slices": wetted.slices_of(bounds, dia, FK_SLICES / cfg.height),
              "fk_grid": wetted.grid_of(cfg.draft, cfg.water_depth, FK_POINTS, FK_MARGIN)}
    return FloaterModel(
        cfg=cfg, tether=tether, ablation=ablation, radiation=radiation, dt=dt,
        params=_param_row(cfg, mass, damping.matrix, dt),
        section_bounds=bounds, section_areas=np.pi * dia**2 / 4,
        section_inertias=np.pi * dia**4 / 64,
        rad_a=np.ascontiguousarray(ra, float), rad_b=np.ascontiguousarray(rb, float),
        rad_c=np.ascontiguousarray(rc, float), mass_matrix=mass,
        strip_heights=strip_z, strip_drag=strip_k,
        **dict(zip(("rad_cols", "rad_vals"), _row_pairs(np.asarray(ra, float)),
                   strict=True)), damping=damping,
        pitch_frequency=pitch.omega, pitch_motion_ratio=pitch.motion_ratio,
        hydrostatics=hydrostatics, **fk,
    )
