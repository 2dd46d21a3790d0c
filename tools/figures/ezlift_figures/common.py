"""Drawing pieces shared by several figures."""

import math

import numpy as np
from matplotlib.patches import Circle, Polygon, Rectangle
from matplotlib.ticker import FuncFormatter, MultipleLocator

from . import style


def domain_limits(scenario, margin=0.05):
    """Axis limits covering the domain and every zone's R_max disc, with a margin (LU)."""
    xs = [scenario.x_range[0], scenario.x_range[1]]
    ys = [scenario.y_range[0], scenario.y_range[1]]
    for z in scenario.zones:
        xs += [z.cx - z.r_max, z.cx + z.r_max]
        ys += [z.cy - z.r_max, z.cy + z.r_max]
    # zones far outside would shrink the domain to a dot: clamp to 1.5x the domain size
    w = scenario.x_range[1] - scenario.x_range[0]
    h = scenario.y_range[1] - scenario.y_range[0]
    x0 = max(min(xs), scenario.x_range[0] - 0.25 * w) - margin * w
    x1 = min(max(xs), scenario.x_range[1] + 0.25 * w) + margin * w
    y0 = max(min(ys), scenario.y_range[0] - 0.25 * h) - margin * h
    y1 = min(max(ys), scenario.y_range[1] + 0.25 * h) + margin * h
    return (x0, x1), (y0, y1)


def setup_plane_axes(ax, scenario, labels=True):
    xl, yl = domain_limits(scenario)
    ax.set_xlim(*xl)
    ax.set_ylim(*yl)
    ax.set_aspect("equal")
    if labels:
        ax.set_xlabel("x [LU]")
        ax.set_ylabel("y [LU]")
    ax.add_patch(Rectangle((scenario.x_range[0], scenario.y_range[0]),
                           scenario.x_range[1] - scenario.x_range[0],
                           scenario.y_range[1] - scenario.y_range[0],
                           fill=False, edgecolor="black", linewidth=0.9, gid="domain", zorder=1))


def draw_rmax_discs(ax, scenario, gid_prefix="rmax", label=True):
    for i, z in enumerate(scenario.zones):
        ax.add_patch(Circle((z.cx, z.cy), z.r_max, fill=False, linestyle="--", linewidth=0.6,
                            edgecolor="0.45", gid=f"{gid_prefix}_{i}", zorder=2,
                            label=r"$R_{\max}$ disc (conservative bound)" if (label and i == 0) else None))
        ax.plot([z.cx], [z.cy], marker="+", markersize=4, color=style.ZONE_COLOR, linestyle="none",
                zorder=3, label="zone centre" if (label and i == 0) else None)


def draw_zone_curve(ax, curve, gid, color=style.ZONE_COLOR, alpha=0.22, label=None, lw=0.7):
    """One closed polygon (one SVG path, id `gid`): translucent fill, opaque edge."""
    from matplotlib.colors import to_rgba
    ax.add_patch(Polygon(curve, closed=True, facecolor=to_rgba(color, alpha), edgecolor=to_rgba(color, 1.0),
                         linewidth=lw, gid=gid, zorder=5, label=label))


def heading_arrow(ax, x, y, psi, length, color, gid=None, label=None, zorder=8):
    """An arrow of `length` LU from (x, y) along heading psi."""
    q = ax.quiver([x], [y], [math.cos(psi) * length], [math.sin(psi) * length], angles="xy",
                  scale_units="xy", scale=1.0, color=color, width=0.006, headwidth=4, headlength=5,
                  zorder=zorder, label=label)
    if gid:
        q.set_gid(gid)
    return q


def draw_start_goal(ax, scenario, arrow_len):
    sx, sy, spsi = scenario.start
    ax.plot([sx], [sy], marker="o", markersize=6, color=style.START_COLOR, linestyle="none",
            zorder=9, gid="start", label="start (heading arrow)")
    heading_arrow(ax, sx, sy, spsi, arrow_len, style.START_COLOR, gid="start_heading")
    gx, gy, gpsi = scenario.goal
    ax.plot([gx], [gy], marker="*", markersize=10, color=style.GOAL_COLOR, linestyle="none", zorder=9,
            gid="goal", label="goal (heading arrow)" if gpsi is not None else "goal (free heading)")
    if gpsi is not None:
        heading_arrow(ax, gx, gy, gpsi, arrow_len, style.GOAL_COLOR, gid="goal_heading")


def pi_axis(axis, max_value=2 * math.pi):
    """Ticks at multiples of pi/2 labelled 0, π/2, π, 3π/2, 2π."""
    names = {0: "0", 1: "π/2", 2: "π", 3: "3π/2", 4: "2π"}

    def fmt(v, _pos):
        k = int(round(v / (math.pi / 2)))
        if abs(v - k * math.pi / 2) > 1e-9:
            return ""
        return names.get(k, f"{k}π/2" if k % 2 else f"{k // 2}π")

    axis.set_major_locator(MultipleLocator(math.pi / 2))
    axis.set_major_formatter(FuncFormatter(fmt))


def path_xy(path, step=0.004):
    pts = path.sample(step)
    return pts[:, 0], pts[:, 1]


def time_colors(n):
    import matplotlib
    cmap = matplotlib.colormaps["viridis"]
    return [cmap(v) for v in np.linspace(0.05, 0.85, n)]


# Local margin colouring (docs/risk.md): d/rho of the nearest zone along a path, from red (1,
# touching) to green (4 and beyond); below 1 (a path planned with --range-scale < 1) stays red.
MARGIN_CMAP = "RdYlGn"
MARGIN_RANGE = (1.0, 4.0)


def local_margin(scenario, xs, ys, psis):
    """min over zones of d/rho at each state (numpy arrays); inf where no zone threatens."""
    best = np.full(len(xs), np.inf)
    for z in scenario.zones:
        dx, dy = xs - z.cx, ys - z.cy
        d = np.hypot(dx, dy)
        rho = z.threat_range(psis - np.arctan2(dy, dx))
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(rho > 0, d / np.where(rho > 0, rho, 1.0), np.inf)
        best = np.minimum(best, np.where(d == 0, 0.0, ratio))
    return best


def segment_margins(scenario, pts):
    """Per segment of the sampled path pts (n, 3): the smaller local margin of its two ends,
    clipped to MARGIN_RANGE for colouring."""
    m = local_margin(scenario, pts[:, 0], pts[:, 1], pts[:, 2])
    return np.clip(np.minimum(m[:-1], m[1:]), *MARGIN_RANGE)


def margin_norm():
    from matplotlib.colors import LogNorm
    return LogNorm(vmin=MARGIN_RANGE[0], vmax=MARGIN_RANGE[1])


def margin_colorbar(fig, mappable, ax, **kwargs):
    """A colour bar of the local margin with plain tick labels (1, 1.5, 2, 3, 4)."""
    cb = fig.colorbar(mappable, ax=ax, **kwargs)
    ticks = [1.0, 1.5, 2.0, 3.0, 4.0]
    cb.set_ticks(ticks)
    cb.set_ticklabels(["1 (touching)", "1.5", "2", "3", ">= 4"])
    cb.minorticks_off()
    cb.set_label("local margin d / rho of the nearest zone")
    return cb
