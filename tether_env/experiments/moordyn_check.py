"""One MoorDyn line driven by an imposed keel-pin motion: an external check of a lumped tether.

The floater's tether (config `tether`: d, w, EA, Cd, segments) is set up as a MoorDyn v2
line from the anchor pin on the seabed to the keel pin, in still water. The keel end is a
MoorDyn point of type Coupled whose position is set at every coupling step to

    keel(t) = rest + r(t) (amp_x sin wt, 0, amp_z sin wt),   r = ramp_factor(t, ramp)

(velocity r' sin + r w cos, consistent), rest = (0, 0, L1) above the anchor. MoorDyn's
frame has z = 0 at the still-water level, so the anchor is at z = -depth and the keel at
rest at L1 - depth; x is the simulator's x.

Line properties, matching the simulator's massless elastic tether:
- unstretched length L0 = L1 - T_eq/(EA/L1), T_eq = buoyancy - weight, so the static
  tension is T_eq (as in the simulator; MoorDyn's own wet weight adds +-w_wet L/2 along it);
- internal damping BA = c_ax L1 (N s), c_ax the simulator's axial damping
  (`build_model(cfg).params[P_CAX]`): MoorDyn's segment damping force is BA * strain rate,
  so the whole line has BA/L0 ~ c_ax;
- Can = 1, Cat = 0, Cdn = cfg.tether.drag_coefficient, Cdt = 0, EI = 0.

Time step. MoorDyn's CFL limit counts only the segment's axial stiffness; here the internal
damping is the binding limit: the segments' axial modes are heavily overdamped (segment
damping ratio ~15 for SPM) and an explicit scheme needs |lambda| dt < 2 with
lambda_max ~ 4 (BA/l) / (w l), i.e. dt < w l^2 / (2 BA) (4.4e-7 s for SPM, while
0.1 l/sqrt(EA/w) = 2.7e-6 s diverges at once). `stable_dt` takes the smaller of the two
with a safety factor.

Outputs (N): `tension_anchor` = |tension of the first (anchor) segment|, stiffness plus
internal damping (MoorDyn's GetLineNodeTen at node 0, which in v2.7 returns T[0] + Td[0];
MoorDyn does not compute a force on a Fixed point, GetPointForce gives 0 there);
`tension_keel` = |tension of the last segment| (GetLineNodeTen at node N); `force_keel` =
|force MoorDyn returns on the coupled keel point| (the line's net pull on the keel: last
segment tension plus half a segment of wet weight and drag).

MoorDyn-C quirks met (v2.7.2): tensions are zero until the first Step (so the record starts
at t = coupling_dt); the Python wrappers GetDt/GetCFL/GetTimeScheme drop their return value
(cmoordyn.get_dt works); TmaxIC = 0 skips the initial-condition solver (it then logs a
meaningless "remaining error 1.6e307"), the straight taut line being already static up to
its own weight, which it takes up within milliseconds; the banner and log go to the C
stdout (fd 1), redirected here to a file; errors go to stderr.
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import os
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tether_env.config.floater import FloaterConfig
from tether_env.extras import require
from tether_env.files import write_text
from tether_env.waves.synthesis import ramp_factor

RAMP = 5.0  # s, half-cosine ramp of the imposed motion
COUPLING_DT = 1e-3  # s, interval at which the keel position is imposed and recorded
CFL_FRACTION = 0.1  # of the segment's axial wave time l/sqrt(EA/w)
DAMPING_FRACTION = 0.75  # of the explicit (RK2) stability limit of the internal damping


@dataclass(frozen=True)
class LineProperties:
    """MoorDyn line of the floater's tether (SI)."""

    diameter: float  # m
    mass_per_length: float  # kg/m, in air
    ea: float  # N
    length: float  # m, unstretched L0
    span: float  # m, anchor to keel at rest, L1
    ba: float  # N s, internal damping (per unit strain rate)
    can: float
    cat: float
    cdn: float
    cdt: float
    segments: int
    t_eq: float  # N, static tension of the simulator
    depth: float  # m
    rho: float  # kg/m^3
    g: float  # m/s^2

    @property
    def stiffness(self) -> float:
        """N/m, EA/L1 (the simulator's k)."""
        return self.ea / self.span

    @property
    def wet_weight(self) -> float:
        """N/m, weight minus buoyancy per unit length."""
        return (self.mass_per_length - self.rho * math.pi * self.diameter ** 2 / 4) * self.g


def line_properties(cfg: FloaterConfig, n_segments: int | None = None,
                    ba: float | None = None) -> LineProperties:
    """The MoorDyn line that matches `cfg`'s tether and the simulator's axial damping
    (`ba` N s overrides the internal damping BA = c_ax L1)."""
    from tether_env.dynamics import layout
    from tether_env.dynamics.model import build_model

    tc = cfg.tether
    t_eq = cfg.buoyancy - cfg.weight
    k = tc.axial_stiffness / tc.length
    c_ax = float(build_model(cfg).params[layout.P_CAX])
    return LineProperties(
        diameter=tc.diameter, mass_per_length=tc.mass_per_length, ea=tc.axial_stiffness,
        length=tc.length - t_eq / k, span=tc.length,
        ba=c_ax * tc.length if ba is None else float(ba), can=1.0, cat=0.0,
        cdn=tc.drag_coefficient, cdt=0.0, segments=int(n_segments or tc.segments),
        t_eq=t_eq, depth=cfg.water_depth, rho=cfg.rho, g=cfg.g)


def stable_dt(props: LineProperties) -> float:
    """MoorDyn step (s): min(0.1 l/sqrt(EA/w), 0.75 w l^2/(2 BA)), l the segment length."""
    seg = props.length / props.segments
    dt_wave = CFL_FRACTION * seg / math.sqrt(props.ea / props.mass_per_length)
    if props.ba > 0:
        return min(dt_wave, DAMPING_FRACTION * props.mass_per_length * seg ** 2 / (2 * props.ba))
    return dt_wave


def input_file(props: LineProperties, dt: float) -> str:
    """MoorDyn v2 input text: one line type, a Fixed anchor, a Coupled keel point, one line."""
    z_anchor = -props.depth
    z_keel = props.span - props.depth
    return "\n".join([
        "--------------------- MoorDyn Input File ------------------------------------",
        "tether_env: floater tether with imposed keel motion (still water)",
        "---------------------- LINE TYPES ------------------------------------------",
        "TypeName  Diam    Mass/m   EA      BA/-zeta  EI     Cd     Ca     CdAx   CaAx",
        "(name)    (m)     (kg/m)   (N)     (N-s/-)   (N-m^2) (-)   (-)    (-)    (-)",
        f"tether  {props.diameter:.10g} {props.mass_per_length:.10g} {props.ea:.10g} "
        f"{props.ba:.10g} 0.0 {props.cdn:.10g} {props.can:.10g} {props.cdt:.10g} "
        f"{props.cat:.10g}",
        "---------------------- POINTS ----------------------------------------------",
        "ID  Attachment  X    Y    Z     Mass  Volume  CdA  Ca",
        "(#) (word/ID)   (m)  (m)  (m)   (kg)  (m^3)   (m^2) (-)",
        f"1   Fixed       0.0  0.0  {z_anchor:.12g}  0  0  0  0",
        f"2   Coupled     0.0  0.0  {z_keel:.12g}  0  0  0  0",
        "---------------------- LINES -----------------------------------------------",
        "ID  LineType  AttachA  AttachB  UnstrLen  NumSegs  LineOutputs",
        "(#) (name)    (ID)     (ID)     (m)       (-)      (-)",
        f"1   tether    1        2        {props.length:.12g}  {props.segments}  -",
        "---------------------- OPTIONS ---------------------------------------------",
        "0          writeLog   no log file",
        f"{dt:.6g}  dtM        mooring time step (s)",
        "RK2        tScheme    time integrator",
        f"{props.g:.10g}  g  gravity (m/s^2)",
        f"{props.rho:.10g}  rho  water density (kg/m^3)",
        f"{props.depth:.10g}  WtrDpth  water depth (m)",
        "0          TmaxIC     no initial-condition solve: the taut straight line is the IC",
        "0          WaveKin    still water",
        "0          Currents   no current",
        "------------------------- need this line -------------------------------------",
        "",
    ])


@contextlib.contextmanager
def _c_stdout_to(path: Path):
    """Send file descriptor 1 (MoorDyn's C++ std::cout banner and log) to `path`."""
    libc = ctypes.CDLL(None)
    sys.stdout.flush()
    libc.fflush(None)
    saved = os.dup(1)
    with open(path, "ab") as sink:
        os.dup2(sink.fileno(), 1)
        try:
            yield
        finally:
            libc.fflush(None)
            os.dup2(saved, 1)
            os.close(saved)


def _moordyn_dt(system, fallback: float) -> float:
    try:
        import cmoordyn

        value = cmoordyn.get_dt(system)
        return float(value) if value else fallback
    except (ImportError, AttributeError, TypeError):
        return fallback


def keel_motion(t: float, omega: float, amp_x: float, amp_z: float, ramp: float):
    """Imposed keel displacement (dx, dz) m and velocity (vx, vz) m/s at t s."""
    r = float(ramp_factor(t, ramp))
    rd = (0.5 * math.pi / ramp * math.sin(math.pi * t / ramp)) if 0 <= t < ramp else 0.0
    s, c = math.sin(omega * t), math.cos(omega * t)
    return (r * amp_x * s, r * amp_z * s,
            rd * amp_x * s + r * amp_x * omega * c, rd * amp_z * s + r * amp_z * omega * c)


def moordyn_imposed_line(cfg: FloaterConfig, omega: float, amp_x: float, amp_z: float,
                         duration: float, n_segments: int | None = None,
                         dt: float | None = None, ramp: float = RAMP,
                         coupling_dt: float = COUPLING_DT, workdir: str | None = None,
                         ba: float | None = None) -> dict:
    """Run MoorDyn for `duration` s with the keel pin moved as in the module docstring.

    omega rad/s, amp_x/amp_z m, dt = MoorDyn's dtM (default `stable_dt`), coupling_dt s
    between imposed positions (and samples), ba N s: internal damping other than c_ax L1.
    Returns dict(t s (from coupling_dt: MoorDyn fills its tensions during a step, so t = 0
    is not sampled), tension_anchor N, tension_keel N, force_keel N, wall_time s (stepping
    only), dt s, props, log: path of MoorDyn's captured stdout if `workdir` was given).
    """
    moordyn = require("moordyn", "moordyn", "the MoorDyn cross-check")

    props = line_properties(cfg, n_segments, ba)
    dt = float(dt or stable_dt(props))
    tmp = tempfile.TemporaryDirectory(prefix="tether_md_") if workdir is None else None
    root = Path(workdir or tmp.name)
    path = root / "tether.txt"
    write_text(path, input_file(props, dt))
    log = root / "moordyn_stdout.txt"
    rest = np.array([0.0, 0.0, props.span - props.depth])
    n_steps = int(round(duration / coupling_dt))
    t = np.arange(n_steps + 1) * coupling_dt  # t[0] = 0 is not sampled (see below)
    ten_a = np.empty(n_steps)
    ten_k = np.empty(n_steps)
    f_keel = np.empty(n_steps)
    try:
        with _c_stdout_to(log):
            system = moordyn.Create(str(path))
            try:
                x = rest.tolist()
                if moordyn.Init(system, x, [0.0, 0.0, 0.0]) != 0:
                    raise RuntimeError("MoorDyn Init failed")
                line = moordyn.GetLine(system, 1)
                nseg = props.segments
                # moordyn.GetDt drops its return value (v2.7.2 wrapper): ask cmoordyn
                dt_used = _moordyn_dt(system, dt)

                def sample(i, force):
                    ten_a[i] = math.sqrt(sum(c * c for c in moordyn.GetLineNodeTen(line, 0)))
                    ten_k[i] = math.sqrt(sum(c * c for c in moordyn.GetLineNodeTen(line, nseg)))
                    f_keel[i] = math.sqrt(sum(c * c for c in force))

                # MoorDyn fills its tensions during a step only: samples start at t[1]
                wall0 = time.perf_counter()
                for i in range(n_steps):
                    dx, dz, vx, vz = keel_motion(t[i], omega, amp_x, amp_z, ramp)
                    x = [rest[0] + dx, 0.0, rest[2] + dz]
                    force = moordyn.Step(system, x, [vx, 0.0, vz], float(t[i]), coupling_dt)
                    sample(i, force)
                wall = time.perf_counter() - wall0
            finally:
                moordyn.Close(system)
    except RuntimeError as exc:
        tail = log.read_text(errors="replace")[-600:] if log.exists() else ""
        raise RuntimeError(f"{exc} (dtM = {dt:.3g} s); MoorDyn's output ends:\n{tail}") from exc
    finally:
        if tmp is not None:
            tmp.cleanup()
    return {"t": t[1:], "tension_anchor": ten_a, "tension_keel": ten_k, "force_keel": f_keel,
            "wall_time": wall, "dt": dt_used, "props": props,
            "log": None if tmp is not None else str(log)}
