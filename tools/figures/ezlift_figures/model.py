"""Scenarios, paths and the engagement-zone geometry, read from ezlift's own JSON files.

Units: lengths in LU, times in TU (speed v in LU/TU), angles in rad. The lifted frame is
(x, y, psi). Everything here is plain Python + numpy (no matplotlib), so it can be tested alone.

Conventions (Wolek et al. 2024, Sec. 2):
- lambda_i = atan2(y - y_i, x - x_i): line-of-sight angle from zone i's centre to the aircraft;
- xi_i = psi - lambda_i - pi: relative bearing;
- threat range rho_max(xi) = r_min + (r_max - r_min)(cos xi + 1)/2 = r_min + (r_max - r_min)(1 - cos(psi - lambda))/2
  (ezlift's CardioidRange as a function of alpha = psi - lambda); threatened when d_i <= rho_max;
- dynamic EZ at an instant (the planar region the reader sees move): the polar curve about the
  centre rho(theta) = rho_max(xi) (1 + cos(theta - lambda))/2, theta in [0, 2pi) (eq. 1 of the
  paper with sin(pi/2 - lambda + theta) = cos(theta - lambda)); it reaches the aircraft's
  direction (theta = lambda) exactly at rho_max;
- EZ obstacle on the heading plane psi (lifted-space cross-section, eq. 6): the polar curve
  rho(theta) = r_min + (r_max - r_min)(1 - cos(psi - theta))/2, a cardioid rotated with psi.

Other zone models (docs/zone_models.md; Zone.threat_range implements all three):
- "bez" (basic engagement zone, pursuer range R, speed ratio mu, capture radius r):
  rho(alpha) = -mu R cos(alpha) + sqrt((R + r)^2 - mu^2 R^2 sin^2(alpha));
- "table" (K samples on [0, pi], linear between them, mirrored): rho(alpha_k) = ranges[k],
  alpha_k = pi k/(K - 1).
For these the snapshots draw the heading slice at the aircraft's heading (the paper's dynamic-EZ
picture is the cardioid's).
"""

import json
import math
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

import numpy as np

from .errors import FigureInputError

MAX_INPUT_BYTES = 64 << 20
# The most states drawn along one path at the finest step (FINEST_STEP LU): ezlift's
# kMaxPathSamples (geometry/control_path.h), so a path file's numbers cannot make the work
# unbounded (a segment 1e15 LU long).
MAX_PATH_SAMPLES = 1000000
FINEST_STEP = 0.004


@dataclass(frozen=True)
class Zone:
    cx: float
    cy: float
    r_max: float  # sup rho (LU): the conservative disc's radius, for every model
    r_min: float = 0.0  # inf rho (LU)
    model: str = "cardioid"
    pursuer_range: float = 0.0  # bez: R (LU)
    speed_ratio: float = 0.0  # bez: mu
    capture_radius: float = 0.0  # bez: r (LU)
    ranges: Tuple[float, ...] = ()  # table: samples (LU)

    def threat_range(self, alpha):
        """rho as a function of alpha = psi - lambda (rad), in LU (numpy-vectorised)."""
        alpha = np.asarray(alpha, dtype=float)
        if self.model == "bez":
            a = self.speed_ratio * self.pursuer_range
            b = self.pursuer_range + self.capture_radius
            s = np.abs(a * np.sin(alpha))
            return -a * np.cos(alpha) + np.sqrt(np.maximum(0.0, (b - s) * (b + s)))
        if self.model == "table":
            k = len(self.ranges)
            folded = np.abs(np.arctan2(np.sin(alpha), np.cos(alpha)))  # in [0, pi]
            return np.interp(folded, np.linspace(0.0, math.pi, k), np.asarray(self.ranges, dtype=float))
        return self.r_min + (self.r_max - self.r_min) * (1.0 - np.cos(alpha)) / 2.0


@dataclass
class Scenario:
    x_range: Tuple[float, float]
    y_range: Tuple[float, float]
    speed: float
    turn_radius: float
    start: Tuple[float, float, float]
    goal: Tuple[float, float, Optional[float]]
    zones: List[Zone] = field(default_factory=list)


@dataclass(frozen=True)
class Segment:
    turn: str  # 'L', 'S' or 'R'
    length: float  # LU


@dataclass
class Path:
    start: Tuple[float, float, float]
    turn_radius: float
    segments: List[Segment]
    status: str = "solved"
    goal: Optional[Tuple[float, float, Optional[float]]] = None
    waypoints: Optional[List[Tuple[float, float, float]]] = None

    @property
    def length(self):
        return float(sum(s.length for s in self.segments))

    def curvature(self, turn):
        return {"L": 1.0 / self.turn_radius, "S": 0.0, "R": -1.0 / self.turn_radius}[turn]

    def junctions(self):
        """States at every segment junction (start and end included), psi unwrapped."""
        out = [tuple(self.start)]
        for seg in self.segments:
            out.append(_advance(out[-1], self.curvature(seg.turn), seg.length))
        return out

    def state_at(self, s):
        """Exact state (x, y, psi) after arc length s (clamped to [0, length]); psi unwrapped."""
        s = min(max(float(s), 0.0), self.length)
        state = tuple(self.start)
        for seg in self.segments:
            if s <= seg.length:
                return _advance(state, self.curvature(seg.turn), s)
            state = _advance(state, self.curvature(seg.turn), seg.length)
            s -= seg.length
        return state

    def sample(self, max_step=0.005):
        """(n, 3) array of states every <= max_step LU, junctions included, psi unwrapped."""
        return self.sample_arc(max_step)[1]

    def sample_arc(self, max_step=0.005):
        """(arc lengths (n,), states (n, 3)): states every <= max_step LU of arc, junctions
        included, psi unwrapped."""
        arcs = [0.0]
        pts = [tuple(self.start)]
        state = tuple(self.start)
        s0 = 0.0
        for seg in self.segments:
            k = self.curvature(seg.turn)
            n = max(1, int(math.ceil(seg.length / max_step)))
            for j in range(1, n + 1):
                pts.append(_advance(state, k, seg.length * j / n))
                arcs.append(s0 + seg.length * j / n)
            state = _advance(state, k, seg.length)
            s0 += seg.length
        return np.array(arcs, dtype=float), np.array(pts, dtype=float)

    def turn_rate_profile(self, speed):
        """(times, rates): segment boundary times (TU, n+1 values) and the constant turn rate
        u = v * kappa (rad/TU) held on each segment (n values)."""
        times = [0.0]
        rates = []
        for seg in self.segments:
            times.append(times[-1] + seg.length / speed)
            rates.append(speed * self.curvature(seg.turn))
        return np.array(times), np.array(rates)


def _advance(state, kappa, s):
    """The state after arc length s from `state` with curvature kappa (the same closed form as
    ezlift's MotionPiece::stateAt: half-angle chord, no loss of precision for small kappa*s)."""
    x, y, psi = state
    if kappa == 0.0:
        return (x + s * math.cos(psi), y + s * math.sin(psi), psi)
    half = 0.5 * kappa * s
    chord = s if half == 0.0 else 2.0 * math.sin(half) / kappa
    mid = psi + half
    return (x + chord * math.cos(mid), y + chord * math.sin(mid), psi + 2.0 * half)


# ---- geometry of the zones -------------------------------------------------------------------

def line_of_sight(zone, x, y):
    """lambda (rad): the angle from the zone centre to the aircraft at (x, y)."""
    return math.atan2(y - zone.cy, x - zone.cx)


def relative_bearing(zone, x, y, psi):
    """xi = psi - lambda - pi (rad), wrapped to (-pi, pi]."""
    xi = psi - line_of_sight(zone, x, y) - math.pi
    return math.atan2(math.sin(xi), math.cos(xi))


def dynamic_ez_curve(zone, x, y, psi, n=121):
    """Closed (n, 2) polyline of the dynamic EZ seen by an aircraft at (x, y, psi): the polar
    sweep theta in [0, 2pi] of rho(theta) = rho_max(xi) (1 + cos(theta - lambda))/2."""
    if zone.model != "cardioid":
        return heading_slice_curve(zone, psi, n)
    lam = line_of_sight(zone, x, y)
    scale = float(zone.threat_range(psi - lam))
    theta = np.linspace(0.0, 2.0 * math.pi, n)
    rho = scale * (1.0 + np.cos(theta - lam)) / 2.0
    return np.column_stack([zone.cx + rho * np.cos(theta), zone.cy + rho * np.sin(theta)])


def heading_slice_curve(zone, psi, n=121):
    """Closed (n, 2) polyline of the zone's lifted obstacle on the heading plane psi:
    rho(theta) = r_min + (r_max - r_min)(1 - cos(psi - theta))/2, theta in [0, 2pi]."""
    theta = np.linspace(0.0, 2.0 * math.pi, n)
    rho = zone.threat_range(psi - theta)
    return np.column_stack([zone.cx + rho * np.cos(theta), zone.cy + rho * np.sin(theta)])


def threatened(zone, x, y, psi):
    """True when the aircraft at (x, y, psi) is inside the zone's EZ (d <= rho_max); vectorised
    over x, y (arrays) for one heading psi."""
    dx = np.asarray(x, dtype=float) - zone.cx
    dy = np.asarray(y, dtype=float) - zone.cy
    lam = np.arctan2(dy, dx)
    return np.hypot(dx, dy) <= zone.threat_range(psi - lam)


def snapshot_times(path, speed, count=8):
    """`count` evenly spaced times (TU) from the start to the end of the path, both included."""
    total = path.length / speed
    return [total * k / (count - 1) for k in range(count)] if count > 1 else [0.0]


def state_at_time(path, speed, t):
    return path.state_at(t * speed)


# ---- reading ezlift's files ------------------------------------------------------------------

def _read_json(file_path):
    try:
        with open(file_path, "rb") as f:
            data = f.read(MAX_INPUT_BYTES + 1)
    except IsADirectoryError:
        raise FigureInputError(file_path, "(file)", "is a directory, not a file") from None
    except FileNotFoundError:
        raise FigureInputError(file_path, "(file)", "no such file") from None
    except OSError as e:
        raise FigureInputError(file_path, "(file)", f"cannot read: {e.strerror}") from None
    if not data.strip():
        raise FigureInputError(file_path, "(file)", "empty file")
    if len(data) > MAX_INPUT_BYTES:
        raise FigureInputError(file_path, "(file)", "larger than 64 MiB")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise FigureInputError(file_path, "(json)", f"invalid UTF-8 at byte {e.start}") from None

    def no_constants(name):
        raise ValueError(f"{name} is not valid JSON")

    try:
        return json.loads(text, parse_constant=no_constants)
    except json.JSONDecodeError as e:
        raise FigureInputError(file_path, "(json)", f"{e.msg} at line {e.lineno} column {e.colno}") from None
    except ValueError as e:
        raise FigureInputError(file_path, "(json)", str(e)) from None


def _number(src, field_name, v, positive=False, nonnegative=False):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
        raise FigureInputError(src, field_name, "must be a finite number")
    v = float(v)
    if positive and v <= 0.0:
        raise FigureInputError(src, field_name, "must be > 0")
    if nonnegative and v < 0.0:
        raise FigureInputError(src, field_name, "must be >= 0")
    return v


def _get(src, obj, key, where):
    if not isinstance(obj, dict):
        raise FigureInputError(src, where or "(root)", "must be an object")
    if key not in obj:
        raise FigureInputError(src, f"{where}.{key}" if where else key, "missing")
    return obj[key]


def _vector(src, field_name, v, n, allow_null_last=False):
    if not isinstance(v, list) or len(v) != n:
        raise FigureInputError(src, field_name, f"must be an array of {n} numbers")
    out = []
    for i, e in enumerate(v):
        if allow_null_last and i == n - 1 and e is None:
            out.append(None)
        else:
            out.append(_number(src, f"{field_name}[{i}]", e))
    return tuple(out)


def load_scenario(file_path):
    """Reads a scenario file (format in docs/file_formats.md). Checks what the figures rely on; `ezlift`
    itself validates strictly before it calls this. Raises FigureInputError."""
    src = str(file_path)
    j = _read_json(src)
    if not isinstance(j, dict):
        raise FigureInputError(src, "(root)", "must be an object")
    dom = _get(src, j, "domain", "")
    xr = _vector(src, "domain.x", _get(src, dom, "x", "domain"), 2)
    yr = _vector(src, "domain.y", _get(src, dom, "y", "domain"), 2)
    if not (xr[0] < xr[1]):
        raise FigureInputError(src, "domain.x", "must be [x_min, x_max] with x_min < x_max")
    if not (yr[0] < yr[1]):
        raise FigureInputError(src, "domain.y", "must be [y_min, y_max] with y_min < y_max")
    veh = _get(src, j, "vehicle", "")
    speed = _number(src, "vehicle.speed", _get(src, veh, "speed", "vehicle"), positive=True)
    radius = _number(src, "vehicle.turn_radius", _get(src, veh, "turn_radius", "vehicle"), positive=True)
    start = _vector(src, "start", _get(src, j, "start", ""), 3)
    goal = _vector(src, "goal", _get(src, j, "goal", ""), 3, allow_null_last=True)
    zones_j = _get(src, j, "zones", "")
    if not isinstance(zones_j, list):
        raise FigureInputError(src, "zones", "must be an array")
    zones = []
    for i, z in enumerate(zones_j):
        where = f"zones[{i}]"
        c = _vector(src, f"{where}.center", _get(src, z, "center", where), 2)
        model = z.get("model", "cardioid")
        if model == "cardioid":
            r_max = _number(src, f"{where}.r_max", _get(src, z, "r_max", where), positive=True)
            r_min = _number(src, f"{where}.r_min", z.get("r_min", 0.0), nonnegative=True)
            if r_min > r_max:
                raise FigureInputError(src, f"{where}.r_min", "must be <= r_max")
            zones.append(Zone(c[0], c[1], r_max, r_min))
        elif model == "bez":
            big_r = _number(src, f"{where}.pursuer_range", _get(src, z, "pursuer_range", where), positive=True)
            mu = _number(src, f"{where}.speed_ratio", _get(src, z, "speed_ratio", where), positive=True)
            if mu >= 1.0:
                raise FigureInputError(src, f"{where}.speed_ratio", "must lie in (0, 1)")
            cap = _number(src, f"{where}.capture_radius", z.get("capture_radius", 0.0), nonnegative=True)
            zones.append(Zone(c[0], c[1], big_r * (1 + mu) + cap, big_r * (1 - mu) + cap, "bez", big_r, mu, cap))
        elif model == "table":
            rj = _get(src, z, "ranges", where)
            if not isinstance(rj, list) or len(rj) < 2:
                raise FigureInputError(src, f"{where}.ranges", "must be an array of at least 2 numbers")
            ranges = tuple(_number(src, f"{where}.ranges[{k}]", v, nonnegative=True) for k, v in enumerate(rj))
            if max(ranges) <= 0.0:
                raise FigureInputError(src, f"{where}.ranges", "all samples are 0")
            zones.append(Zone(c[0], c[1], max(ranges), min(ranges), "table", ranges=ranges))
        else:
            raise FigureInputError(src, f"{where}.model",
                                   f"unknown model {json.dumps(model)} (supported: cardioid, bez, table)")
    return Scenario(xr, yr, speed, radius, start, goal, zones)


def load_path(file_path, require_solved=True):
    """Reads a path file written by `ezlift plan --output`. A "no_solution" file is an error
    when require_solved, else a Path with no segments and status "no_solution"."""
    src = str(file_path)
    j = _read_json(src)
    if not isinstance(j, dict):
        raise FigureInputError(src, "(root)", "must be an object")
    status = _get(src, j, "status", "")
    if status not in ("solved", "no_solution"):
        raise FigureInputError(src, "status", 'must be "solved" or "no_solution"')
    if status != "solved" and require_solved:
        raise FigureInputError(src, "status", f'the path file holds no path (status "{status}")')
    start = _vector(src, "start", _get(src, j, "start", ""), 3)
    radius = _number(src, "turn_radius", _get(src, j, "turn_radius", ""), positive=True)
    segs_j = _get(src, j, "segments", "")
    if not isinstance(segs_j, list):
        raise FigureInputError(src, "segments", "must be an array")
    segs = []
    for i, s in enumerate(segs_j):
        where = f"segments[{i}]"
        turn = _get(src, s, "turn", where)
        if turn not in ("L", "S", "R"):
            raise FigureInputError(src, f"{where}.turn", 'must be "L", "S" or "R"')
        segs.append(Segment(turn, _number(src, f"{where}.length", _get(src, s, "length", where), nonnegative=True)))
    if status == "solved" and not segs:
        raise FigureInputError(src, "segments", "a solved path needs at least one segment")
    samples = 1 + sum(max(1.0, math.ceil(s.length / FINEST_STEP)) for s in segs)
    if samples > MAX_PATH_SAMPLES:
        raise FigureInputError(src, "segments", f"the path is {sum(s.length for s in segs):.9g} LU long in {len(segs)} segments: "
                               f"drawing it takes {samples:.9g} states at {FINEST_STEP} LU, more than {MAX_PATH_SAMPLES}")
    goal = None
    if "goal" in j:
        goal = _vector(src, "goal", j["goal"], 3, allow_null_last=True)
    waypoints = None
    if isinstance(j.get("waypoints"), list):
        waypoints = [_vector(src, f"waypoints[{i}]", w, 3) for i, w in enumerate(j["waypoints"])]
    return Path(start, radius, segs, status, goal, waypoints)
