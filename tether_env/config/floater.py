"""Floater configuration: frozen dataclasses with units, YAML loading and physical validation."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tether_env.config import geometry
from tether_env.config.geometry import Section
from tether_env.config.schema import build, read_yaml, resolve_yaml
from tether_env.constants import GRAVITY, RHO_WATER
from tether_env.errors import ConfigError

BUILTIN_DIR = Path(__file__).resolve().parent.parent / "configs" / "floaters"


@dataclass(frozen=True)
class TetherConfig:
    """The single tether from the anchor pin to the keel pin."""

    length: float  # m, L1, anchor pin to keel pin at rest
    pretension: float  # N, static tension T0 (must equal buoyancy minus weight)
    axial_stiffness: float  # N, EA of the line
    axial_damping_ratio: float = 0.05  # fraction of critical of the floater bouncing on the line
    diameter: float = 0.001  # m, for Morison drag and buoyancy of the lumped line
    mass_per_length: float = 0.005  # kg/m, in air
    drag_coefficient: float = 1.2  # normal drag coefficient of the line
    segments: int = 10  # number of segments of the lumped-mass line
    segment_damping_ratio: float = 0.5  # lumped line: fraction of one segment's critical


@dataclass(frozen=True)
class DampingConfig:
    """Linear damping targets (paper's choice) and Morison drag (the physical alternative)."""

    model: str = "linear"  # "linear": fitted to the decay ratios; "morison": hull drag strips
    pitch_ratio: float = 0.035  # fraction of critical, pitch-dominant mode (decay tests)
    surge_ratio: float = 0.05  # fraction of critical, surge-dominant mode (our choice)
    heave_ratio: float = 0.02  # fraction of critical, heave on hydrostatics alone (our choice)
    hull_drag_coefficient: float = 1.0  # C_D of the hull strips for the Morison option
    hull_strips: int = 20  # number of strips along the wetted hull


@dataclass(frozen=True)
class ActuatorConfig:
    """Sizing of the two actuators the environments command."""

    tensioner_stroke: float = 0.005  # m, +- change of tether length by the anchor ram
    tensioner_rate: float = 0.05  # m/s, ram speed limit
    tensioner_time_constant: float = 0.05  # s, lag of the ram's position loop
    damper_max: float = 0.01  # N m s/rad, keel-hinge rotary damper coefficient limit
    damper_time_constant: float = 0.02  # s, lag of the damper's valve


@dataclass(frozen=True)
class WindageConfig:
    """The floater's part above water as the wind sees it (`dynamics.loads`); none by
    default. Heights are above the keel."""

    area: float = 0.0  # m^2, projected area of the tower and superstructure
    drag_coefficient: float = 1.0  # of `area`
    height: float = 0.0  # m, centre of pressure of `area`
    rotor_diameter: float = 0.0  # m, a rotor as a thrust disc (0: none)
    thrust_coefficient: float = 0.0  # C_T of the disc on the wind speed
    hub_height: float = 0.0  # m
    gust_length: float = 3.402  # m, Kaimal's integral length scale (IEC 61400-1's 340.2 m
    # at 1/100 scale)


@dataclass(frozen=True)
class BemConfig:
    """Panel-method settings used by `tether-env hydro build`."""

    omega_min: float  # rad/s
    omega_max: float  # rad/s
    n_omega: int
    panel_size: float  # m, target panel edge length along the profile
    n_theta: int = 40  # panels around the axis
    database: str = ""  # file name under tether_env/data/hydro, or a path


@dataclass(frozen=True)
class FloaterConfig:
    """A tethered floater at model scale. Lengths m, masses kg, forces N, angles rad."""

    name: str
    sections: tuple[Section, ...]  # from the keel up
    draft: float  # m, keel to still-water level at rest
    mass: float  # kg, including everything carried
    pitch_inertia: float  # kg m^2, dry pitch inertia about the CoG
    cog_height: float  # m, L2, CoG above the keel
    water_depth: float  # m, seabed (anchor pin) to still-water level
    tether: TetherConfig
    bem: BemConfig
    description: str = ""
    damping: DampingConfig = field(default_factory=DampingConfig)
    actuators: ActuatorConfig = field(default_factory=ActuatorConfig)
    windage: WindageConfig = field(default_factory=WindageConfig)
    rho: float = RHO_WATER  # kg/m^3
    g: float = GRAVITY  # m/s^2
    source: str = field(default="<memory>", compare=False)

    # --- derived static properties -------------------------------------------------------
    @property
    def displacement(self) -> float:
        """Displaced volume at rest, m^3."""
        return float(geometry.submerged_volume(self.sections, self.draft))

    @property
    def buoyancy(self) -> float:
        """Static buoyancy rho g V0, N."""
        return self.rho * self.g * self.displacement

    @property
    def weight(self) -> float:
        """m g, N."""
        return self.mass * self.g

    @property
    def gm0(self) -> float:
        """Static metacentric height above the CoG, m."""
        return float(geometry.metacentric_height(self.sections, self.draft, self.cog_height))

    @property
    def waterplane_area(self) -> float:
        """m^2."""
        return float(geometry.waterplane_area(self.sections, self.draft))

    @property
    def height(self) -> float:
        """Hull height keel to top, m."""
        return geometry.total_height(self.sections)

    def with_pretension(self, pretension: float) -> FloaterConfig:
        """The same floater installed with another tether length so that T0 = `pretension` (N).

        The draft changes by (T - T0)/(rho g A_w), the tether length by the opposite amount;
        the water depth stays. Raises ConfigError if the new draft leaves the hull.
        """
        if not (math.isfinite(pretension) and pretension > 0):
            raise ConfigError(f"--pretension must be positive, got {pretension!r} N")
        delta = (pretension - self.tether.pretension) / (self.rho * self.g * self.waterplane_area)
        draft = self.draft + delta
        if not 0 < draft < self.height:
            raise ConfigError(
                f"--pretension {pretension:g} N needs a draft of {draft:.4f} m, outside the hull"
            )
        if abs(delta) > DRAFT_TOLERANCE * self.draft:
            raise ConfigError(
                f"--pretension {pretension:g} N moves the draft from {self.draft:.4g} m to "
                f"{draft:.4g} m, more than the {DRAFT_TOLERANCE:.0%} within which the "
                f"floater's hydro database holds (pretension {self._pretension_band()})")
        tether = dataclasses.replace(self.tether, length=self.tether.length - delta,
                                     pretension=pretension)
        cfg = dataclasses.replace(self, draft=draft, tether=tether)
        try:
            validate(cfg)
        except ConfigError as exc:
            raise ConfigError(f"--pretension {pretension:g} N gives an invalid installation: "
                              f"{exc}") from None
        return cfg

    def installations(self, pretensions) -> Installations:
        """What `with_pretension` gives for each of `pretensions` (N), as arrays (m,)
        computed together; a pretension failing any of its checks goes through
        `with_pretension`, which raises its ConfigError."""
        p = np.asarray(pretensions, dtype=float).reshape(-1)
        if p.size == 1:
            one = self._installation(float(p[0]))
            if one is not None:
                return Installations(*(np.array([v]) for v in one))
        delta = (p - self.tether.pretension) / (self.rho * self.g * self.waterplane_area)
        draft = self.draft + delta
        length = self.tether.length - delta
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            buoyancy = self.rho * self.g * geometry.submerged_volume(self.sections, draft)
            gm0 = geometry.metacentric_height(self.sections, draft, self.cog_height)
            surplus = buoyancy - self.weight
            ok = (np.isfinite(p) & (p > 0) & (p <= MAX_MAGNITUDE) & (draft > 0)
                  & (draft < self.height) & (np.abs(delta) <= DRAFT_TOLERANCE * self.draft)
                  & (length > 0) & (surplus > 0) & (np.abs(surplus - p) <= 0.02 * p)
                  & (gm0 > -p * self.cog_height / buoyancy)
                  & (np.abs(length + draft - self.water_depth)
                     <= 1e-3 + 1e-3 * self.water_depth))
        for q in np.flatnonzero(~ok):
            self.with_pretension(float(p[q]))  # raises the error of this pretension
        return Installations(p, draft, length, buoyancy, gm0,
                             geometry.waterplane_area(self.sections, draft))

    def _installation(self, p: float) -> tuple | None:
        """`installations` of one pretension p (N) as floats (pretension, draft, length,
        buoyancy, GM0, waterplane area), the same values; None where a check fails (the
        array path then raises its error)."""
        rho_g = self.rho * self.g
        aw = geometry.installed(self.sections, self.draft, self.cog_height)[2]
        delta = (p - self.tether.pretension) / (rho_g * aw)
        draft = self.draft + delta
        length = self.tether.length - delta
        if not (math.isfinite(p) and 0 < draft < self.height):
            return None
        volume, gm0, area = geometry.installed(self.sections, draft, self.cog_height)
        buoyancy = rho_g * volume
        surplus = buoyancy - self.weight
        ok = (0 < p <= MAX_MAGNITUDE and abs(delta) <= DRAFT_TOLERANCE * self.draft
              and length > 0 and surplus > 0 and abs(surplus - p) <= 0.02 * p
              and gm0 > -p * self.cog_height / buoyancy
              and abs(length + draft - self.water_depth) <= 1e-3 + 1e-3 * self.water_depth)
        return (p, draft, length, buoyancy, gm0, area) if ok else None

    def _pretension_band(self) -> str:
        """The pretensions (N) that keep the draft within DRAFT_TOLERANCE, as text."""
        shift = DRAFT_TOLERANCE * self.draft * self.rho * self.g * self.waterplane_area
        lo, hi = self.tether.pretension - shift, self.tether.pretension + shift
        return f"{max(lo, 0.0):.4g} to {hi:.4g} N"


@dataclass(frozen=True, eq=False)
class Installations:
    """m installations of one floater (`FloaterConfig.installations`), arrays (m,):
    pretension T0 (N), draft (m), tether length (m), buoyancy (N), GM0 (m), waterplane
    area (m^2)."""

    pretension: np.ndarray
    draft: np.ndarray
    length: np.ndarray
    buoyancy: np.ndarray
    gm0: np.ndarray
    waterplane_area: np.ndarray


_POSITIVE = {
    "draft", "mass", "pitch_inertia", "cog_height", "water_depth", "rho", "g",
    "tether.length", "tether.pretension", "tether.axial_stiffness", "tether.diameter",
    "tether.mass_per_length", "tether.segments", "bem.omega_min", "bem.omega_max",
    "bem.n_omega", "bem.panel_size", "bem.n_theta", "actuators.tensioner_stroke",
    "actuators.tensioner_rate", "actuators.tensioner_time_constant", "actuators.damper_max",
    "actuators.damper_time_constant", "damping.hull_strips", "windage.gust_length",
}
_NON_NEGATIVE = {
    "tether.axial_damping_ratio", "tether.drag_coefficient", "tether.segment_damping_ratio",
    "damping.pitch_ratio",
    "damping.surge_ratio", "damping.heave_ratio", "damping.hull_drag_coefficient",
    "windage.area", "windage.drag_coefficient", "windage.height", "windage.rotor_diameter",
    "windage.thrust_coefficient", "windage.hub_height",
}


# upper bounds of the integer sizes, checked before anything is allocated from them
_MAX_COUNT = {"tether.segments": 1000, "damping.hull_strips": 1000, "bem.n_omega": 4096,
              "bem.n_theta": 1000}
DRAFT_TOLERANCE = 0.10  # relative draft change within which the floater's hydro database holds


def _get(cfg, path: str):
    obj = cfg
    for part in path.split("."):
        obj = getattr(obj, part)
    return obj


MAX_MAGNITUDE = 1e15  # largest magnitude of any number (SI units): products stay finite
MAX_DAMPING_RATIO = 10.0  # fractions of critical (1 is already critically damped)


def _numbers(obj, prefix: str = ""):
    """(dotted path, value) of every number of a config dataclass, nested ones included."""
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        path = f"{prefix}{f.name}"
        if dataclasses.is_dataclass(value):
            yield from _numbers(value, path + ".")
        elif isinstance(value, tuple):
            for i, item in enumerate(value):
                yield from _numbers(item, f"{path}[{i}].")
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            yield path, value


def _check_magnitudes(cfg: FloaterConfig) -> None:
    """ConfigError for numbers beyond MAX_MAGNITUDE, damping ratios beyond
    MAX_DAMPING_RATIO and a pitch inertia outside what the hull's size allows."""
    src = cfg.source
    for path, value in _numbers(cfg):
        if abs(value) > MAX_MAGNITUDE:
            raise ConfigError(f"{src}: '{path}' = {value:.3g} is out of range "
                              f"(|value| <= {MAX_MAGNITUDE:.0e} in SI units)")
        if path.endswith("_ratio") and value > MAX_DAMPING_RATIO:
            raise ConfigError(f"{src}: '{path}' = {value:.3g} is out of range (a fraction of "
                              f"critical, at most {MAX_DAMPING_RATIO:g})")
    size = max(s.diameter for s in cfg.sections) ** 2 + geometry.total_height(cfg.sections) ** 2
    lo, hi = 1e-6 * cfg.mass * size, 10.0 * cfg.mass * size
    if not lo <= cfg.pitch_inertia <= hi:
        raise ConfigError(f"{src}: 'pitch_inertia' {cfg.pitch_inertia:.4g} kg m^2 is not "
                          f"possible for {cfg.mass:.4g} kg in this hull (allowed {lo:.3g} to "
                          f"{hi:.3g} kg m^2: 1e-6 to 10 times mass x (D^2 + H^2))")


def validate(cfg: FloaterConfig) -> None:
    """Raise ConfigError naming the field and file if `cfg` is not a physical floater."""
    src = cfg.source
    for path in sorted(_POSITIVE):
        if not _get(cfg, path) > 0:
            raise ConfigError(f"{src}: '{path}' must be positive, got {_get(cfg, path)!r}")
    for path in sorted(_NON_NEGATIVE):
        if _get(cfg, path) < 0:
            raise ConfigError(f"{src}: '{path}' must not be negative, got {_get(cfg, path)!r}")
    for path, most in sorted(_MAX_COUNT.items()):
        if _get(cfg, path) > most:
            raise ConfigError(f"{src}: '{path}' = {_get(cfg, path)} is too large "
                              f"(at most {most})")
    if not cfg.sections:
        raise ConfigError(f"{src}: 'sections' must list at least one cylinder section")
    for i, s in enumerate(cfg.sections):
        for name in ("diameter", "height"):
            if not getattr(s, name) > 0:
                raise ConfigError(f"{src}: 'sections[{i}].{name}' must be positive, "
                                  f"got {getattr(s, name)!r}")
    _check_magnitudes(cfg)
    if cfg.damping.model not in ("linear", "morison"):
        raise ConfigError(f"{src}: 'damping.model' must be 'linear' or 'morison', "
                          f"got {cfg.damping.model!r}")
    if cfg.draft >= cfg.height:
        raise ConfigError(f"{src}: 'draft' {cfg.draft} m must be below the hull height "
                          f"{cfg.height} m (the floater would be submerged)")
    if cfg.cog_height >= cfg.height:
        raise ConfigError(f"{src}: 'cog_height' {cfg.cog_height} m lies above the hull")
    if cfg.bem.omega_max <= cfg.bem.omega_min:
        raise ConfigError(f"{src}: 'bem.omega_max' must exceed 'bem.omega_min'")
    surplus = cfg.buoyancy - cfg.weight
    if surplus <= 0:
        raise ConfigError(f"{src}: buoyancy {cfg.buoyancy:.4g} N cannot carry the weight "
                          f"{cfg.weight:.4g} N ('mass', 'draft', 'sections')")
    t0 = cfg.tether.pretension
    if abs(surplus - t0) > 0.02 * t0:
        raise ConfigError(
            f"{src}: 'tether.pretension' {t0:.4g} N disagrees with buoyancy minus weight "
            f"{surplus:.4g} N by {abs(surplus - t0) / t0:.1%} (more than 2 %)")
    bound = -t0 * cfg.cog_height / cfg.buoyancy
    if not cfg.gm0 > bound:
        raise ConfigError(f"{src}: GM0 = {cfg.gm0:.4g} m is below the stability bound "
                          f"-T0 L2 / F_B0 = {bound:.4g} m ('cog_height', 'sections')")
    depth = cfg.tether.length + cfg.draft
    if abs(depth - cfg.water_depth) > 1e-3 + 1e-3 * cfg.water_depth:
        raise ConfigError(
            f"{src}: 'water_depth' {cfg.water_depth} m differs from 'tether.length' + 'draft' "
            f"= {depth:.4f} m (the tether is vertical at rest)")


def load_floater(name_or_path: str | Path) -> FloaterConfig:
    """Load and validate a floater from a built-in name (`spm`, `tlspar`) or a YAML path."""
    path = resolve_yaml(str(name_or_path), BUILTIN_DIR, "floater")
    data = read_yaml(path, "floater YAML")
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: the file must hold a mapping of floater fields")
    data = dict(data)
    data.pop("source", None)
    cfg = build(FloaterConfig, data, "", str(path))
    cfg = dataclasses.replace(cfg, source=str(path))
    validate(cfg)
    return cfg
