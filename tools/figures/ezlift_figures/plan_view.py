"""Figure 1: plan view of a scenario and a path.

The domain, every zone's conservative R_max disc (dashed), the dynamic EZ of every zone at a few
instants along the path (each instant in its own colour, with the aircraft there), start and goal
with heading arrows, and the path. SVG ids: "domain", "rmax_I" (zone I's disc), "ez_I_tK" (zone
I's dynamic EZ at instant K), "aircraft_tK", "trajectory", "start", "goal".
"""

import matplotlib.pyplot as plt

from . import common, model, style


def instants(path, speed, count=4):
    """`count` times (TU) evenly inside the flight: t_k = (k + 1/2) T / count."""
    total = path.length / speed
    return [total * (k + 0.5) / count for k in range(count)]


def draw(scenario, path=None, count=4, color_by_margin=False):
    """The plan-view Figure; `path` None (no solution) draws the scenario alone, with the
    zones' dynamic EZs as seen from the start state (SVG ids "ez_I_start"). color_by_margin:
    the path coloured by its local margin (d/rho of the nearest zone) with a colour bar."""
    style.apply()
    fig, ax = plt.subplots(figsize=(6.0, 5.6))
    common.setup_plane_axes(ax, scenario)
    common.draw_rmax_discs(ax, scenario)
    span = max(scenario.x_range[1] - scenario.x_range[0], scenario.y_range[1] - scenario.y_range[0])
    common.draw_start_goal(ax, scenario, 0.08 * span)
    title = f"Plan view: {len(scenario.zones)} zones"
    if path is not None and path.segments:
        times = instants(path, scenario.speed, count)
        colors = common.time_colors(len(times))
        for k, (t, c) in enumerate(zip(times, colors)):
            x, y, psi = model.state_at_time(path, scenario.speed, t)
            for i, z in enumerate(scenario.zones):
                common.draw_zone_curve(ax, model.dynamic_ez_curve(z, x, y, psi), f"ez_{i}_t{k}", color=c,
                                       alpha=0.08, label=f"dynamic EZ at t = {t:.3f} TU" if i == 0 else None)
            ax.plot([x], [y], marker="o", markersize=5, color=c, markeredgecolor="black",
                    markeredgewidth=0.5, linestyle="none", zorder=10, gid=f"aircraft_t{k}")
        px, py = common.path_xy(path)
        if color_by_margin:
            import numpy as np
            from matplotlib.collections import LineCollection
            pts = np.asarray(path.sample(0.004), dtype=float)
            line = LineCollection(np.stack([pts[:-1, :2], pts[1:, :2]], axis=1), cmap=common.MARGIN_CMAP,
                                  norm=common.margin_norm(), linewidths=1.8, zorder=7,
                                  label=f"path ({path.length:.4f} LU), coloured by local margin")
            line.set_array(common.segment_margins(scenario, pts))
            line.set_gid("trajectory")
            ax.add_collection(line)
            common.margin_colorbar(fig, line, ax, fraction=0.046, pad=0.12, location="bottom")
        else:
            ax.plot(px, py, color=style.PATH_COLOR, linewidth=1.4, zorder=7, gid="trajectory",
                    label=f"path ({path.length:.4f} LU, {path.length / scenario.speed:.4f} TU)")
        title += f", path length {path.length:.4f} LU"
    else:
        # no path: the zones as the aircraft sees them at its start state
        x, y, psi = scenario.start
        for i, z in enumerate(scenario.zones):
            common.draw_zone_curve(ax, model.dynamic_ez_curve(z, x, y, psi), f"ez_{i}_start",
                                   label="dynamic EZ at the start state" if i == 0 else None)
        title += " (no path)"
    ax.set_title(title)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, frameon=False)
    fig.tight_layout()
    return fig
