"""The risk trade-off figure of `ezlift risk`: path length against the level of caution (range
scale or engagement-probability bound), the Pareto front marked, and the plan view of a few
representative paths coloured by their local margin (d/rho of the nearest zone).

SVG ids: "front" (the Pareto front line), "level_I" (level I's marker), "path_I" (level I's path
in the plan view), "domain", "rmax_I".
"""

import math

import numpy as np
import matplotlib.pyplot as plt
from matplotlib.collections import LineCollection

from . import common, model, style


def representative(levels, count=4):
    """Indices of up to `count` solved levels spread over the sweep (ends included)."""
    solved = [i for i, l in enumerate(levels) if l["solved"]]
    if len(solved) <= count:
        return solved
    picks = sorted({solved[round(k * (len(solved) - 1) / (count - 1))] for k in range(count)})
    return picks


def draw(sweep, scenario, paths):
    """sweep: pareto.json's dict; paths: {level index: model.Path}."""
    style.apply()
    kind = sweep["kind"]
    levels = sweep["levels"]
    front = set(sweep.get("pareto_front", []))
    fig, (ax, axp) = plt.subplots(1, 2, figsize=(11.5, 5.0), gridspec_kw={"width_ratios": [1.0, 1.1]})
    xlab = "range scale S (plan --range-scale)" if kind == "scales" else "engagement probability bound (plan --max-risk)"
    solved = [(i, l) for i, l in enumerate(levels) if l["solved"]]
    xs = [l["level"] for _, l in solved]
    ys = [l["length"] for _, l in solved]
    for i, l in solved:
        on_front = i in front
        ax.plot([l["level"]], [l["length"]], marker="o" if on_front else "x", markersize=7 if on_front else 6,
                color=style.PATH_COLOR if on_front else "0.45", linestyle="none", gid=f"level_{i}", zorder=5)
    fx = sorted((levels[i]["level"], levels[i]["length"]) for i in front if levels[i]["solved"])
    if fx:
        ax.plot([p[0] for p in fx], [p[1] for p in fx], color=style.PATH_COLOR, linewidth=1.2, gid="front",
                label="Pareto front", zorder=4)
    if kind == "max_risks":
        ax.set_xscale("log")
        for i, l in solved:
            p = l.get("engagement_probability")
            if p is not None and p > 0:
                ax.annotate(f"P={p:.2g}", (l["level"], l["length"]), textcoords="offset points", xytext=(4, 4), fontsize=7)
    else:
        for i, l in solved:
            m = l.get("margin")
            ax.annotate(f"m={m:.3g}" if m is not None else "m=inf", (l["level"], l["length"]),
                        textcoords="offset points", xytext=(4, 4), fontsize=7)
    for i, l in enumerate(levels):
        if not l["solved"]:
            ax.axvline(l["level"], color="0.8", linewidth=0.8, linestyle=":", zorder=1)
    ax.set_xlabel(xlab)
    ax.set_ylabel("path length [LU]")
    ax.set_title(f"Length against risk ({sweep['planner']}, {sweep['runs']} run(s) x {sweep['time_s']:g} s per level)")
    if ys:
        pad = 0.05 * (max(ys) - min(ys) or max(ys) * 0.01)
        ax.set_ylim(min(ys) - pad, max(ys) + 3 * pad)
    if fx:
        ax.legend(loc="upper left", frameon=False)

    common.setup_plane_axes(axp, scenario)
    common.draw_rmax_discs(axp, scenario, label=False)
    common.draw_start_goal(axp, scenario, 0.06 * (scenario.x_range[1] - scenario.x_range[0]))
    norm = common.margin_norm()
    line = None
    for i in sorted(paths):
        p = paths[i]
        pts = p.sample(0.004)
        arr = np.asarray(pts, dtype=float)
        segs = np.stack([arr[:-1, :2], arr[1:, :2]], axis=1)
        line = LineCollection(segs, cmap=common.MARGIN_CMAP, norm=norm, linewidths=1.6, zorder=7)
        line.set_array(common.segment_margins(scenario, arr))
        line.set_gid(f"path_{i}")
        axp.add_collection(line)
        end = arr[len(arr) // 2]
        name = f"S={levels[i]['level']:g}" if kind == "scales" else f"eps={levels[i]['level']:g}"
        axp.annotate(name, (end[0], end[1]), fontsize=7, textcoords="offset points", xytext=(3, 3), zorder=9)
    if line is not None:
        common.margin_colorbar(fig, line, axp, fraction=0.046, pad=0.02)
    axp.set_title("Representative paths, coloured by local margin")
    fig.tight_layout()
    return fig
