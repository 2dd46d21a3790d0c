"""Figure 4: eight snapshots along the path (the perspective of the dynamic-EZ literature).

Panel k shows the aircraft at t_k = k T / 7 (circular marker, heading arrow), every zone's dynamic
EZ at that instant, the path (flown part solid, rest faint) and t_k in the upper right corner.
SVG ids: "aircraft_K", "heading_K", "snap_K_ez_I", "time_K", "trajectory_K".
"""

import math

import matplotlib.pyplot as plt

from . import common, model, style

COUNT = 8


def states(scenario, path, count=COUNT):
    """[(t, x, y, psi)] of the panels, t in TU, psi unwrapped (rad)."""
    return [(t,) + tuple(model.state_at_time(path, scenario.speed, t))
            for t in model.snapshot_times(path, scenario.speed, count)]


def draw(scenario, path, count=COUNT):
    style.apply()
    cols = 4
    rows = int(math.ceil(count / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(10.0, 2.7 * rows + 0.4), sharex=True, sharey=True,
                             squeeze=False)
    arc, pts = path.sample_arc(0.004)
    span = max(scenario.x_range[1] - scenario.x_range[0], scenario.y_range[1] - scenario.y_range[0])
    for k, (t, x, y, psi) in enumerate(states(scenario, path, count)):
        ax = axes[k // cols][k % cols]
        common.setup_plane_axes(ax, scenario, labels=False)
        if k // cols == rows - 1:
            ax.set_xlabel("x [LU]")
        if k % cols == 0:
            ax.set_ylabel("y [LU]")
        for i, z in enumerate(scenario.zones):
            common.draw_zone_curve(ax, model.dynamic_ez_curve(z, x, y, psi), f"snap_{k}_ez_{i}",
                                   label="dynamic EZ" if i == 0 else None, lw=0.6)
        flown = arc <= t * scenario.speed
        ax.plot(pts[:, 0], pts[:, 1], color=style.PATH_COLOR, alpha=0.25, linewidth=0.8, zorder=6,
                gid=f"trajectory_{k}", label="path")
        ax.plot(list(pts[flown, 0]) + [x], list(pts[flown, 1]) + [y], color=style.PATH_COLOR,
                linewidth=1.1, zorder=7, label="flown")
        ax.plot([x], [y], marker="o", markersize=5, color=style.PATH_COLOR, markeredgecolor="black",
                markeredgewidth=0.5, linestyle="none", zorder=10, gid=f"aircraft_{k}", label="aircraft")
        common.heading_arrow(ax, x, y, psi, 0.09 * span, style.PATH_COLOR, gid=f"heading_{k}")
        ax.text(0.97, 0.96, f"t = {t:.3f} TU", transform=ax.transAxes, ha="right", va="top",
                fontsize=8, gid=f"time_{k}",
                bbox=dict(boxstyle="round,pad=0.2", facecolor="white", edgecolor="0.7", linewidth=0.5))
    for k in range(count, rows * cols):
        axes[k // cols][k % cols].set_visible(False)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=len(labels), frameon=False)
    fig.suptitle(f"Snapshots: aircraft and dynamic EZs at {count} instants "
                 f"(path {path.length:.4f} LU, {path.length / scenario.speed:.4f} TU)")
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return fig

