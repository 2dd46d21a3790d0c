"""Figure 3: the EZ obstacles on four heading planes psi in {0, pi/2, pi, 3pi/2}.

On the plane psi the lifted obstacle of a zone is the cardioid rho(theta) = r_min +
(r_max - r_min)(1 - cos(psi - theta))/2 about its centre, rotated with psi; an aircraft on that
plane can only move straight along (cos psi, sin psi) (or leave the plane by turning), drawn as
the vector field of allowed motion at grid points outside the obstacles.
SVG ids: "slice_P_ez_I" (plane P, zone I), "field_P" (the arrows of plane P).
"""

import math

import matplotlib.pyplot as plt
import numpy as np

from . import common, model, style

HEADINGS = (0.0, math.pi / 2, math.pi, 3 * math.pi / 2)
HEADING_NAMES = ("0", "π/2", "π", "3π/2")


def field_points(scenario, psi, n=13):
    """Grid points (x, y arrays) of the domain outside every zone's obstacle on plane psi."""
    xs = np.linspace(scenario.x_range[0], scenario.x_range[1], n)
    ys = np.linspace(scenario.y_range[0], scenario.y_range[1], n)
    gx, gy = np.meshgrid(xs, ys)
    gx, gy = gx.ravel(), gy.ravel()
    free = np.ones(gx.shape, dtype=bool)
    for z in scenario.zones:
        free &= ~model.threatened(z, gx, gy, psi)
    return gx[free], gy[free]


def draw(scenario, path=None):
    style.apply()
    fig, axes = plt.subplots(2, 2, figsize=(8.0, 8.0), sharex=True, sharey=True)
    span = max(scenario.x_range[1] - scenario.x_range[0], scenario.y_range[1] - scenario.y_range[0])
    for p, (psi, name) in enumerate(zip(HEADINGS, HEADING_NAMES)):
        ax = axes[p // 2][p % 2]
        common.setup_plane_axes(ax, scenario, labels=False)
        if p // 2 == 1:
            ax.set_xlabel("x [LU]")
        if p % 2 == 0:
            ax.set_ylabel("y [LU]")
        common.draw_rmax_discs(ax, scenario, gid_prefix=f"slice_{p}_rmax", label=(p == 0))
        for i, z in enumerate(scenario.zones):
            common.draw_zone_curve(ax, model.heading_slice_curve(z, psi), f"slice_{p}_ez_{i}",
                                   label="EZ obstacle cross-section" if (i == 0 and p == 0) else None)
        fx, fy = field_points(scenario, psi)
        a = 0.045 * span
        q = ax.quiver(fx, fy, np.full(fx.shape, math.cos(psi) * a), np.full(fy.shape, math.sin(psi) * a),
                      angles="xy", scale_units="xy", scale=1.0, color="0.25", width=0.004,
                      headwidth=4, headlength=4.5, pivot="middle", zorder=6,
                      label="allowed motion (cos ψ, sin ψ)" if p == 0 else None)
        q.set_gid(f"field_{p}")
        ax.set_title(f"heading plane ψ = {name} rad")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=len(labels), frameon=False)
    fig.suptitle("EZ obstacles on four heading planes of the lifted space (x, y, ψ)")
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    fig.subplots_adjust(hspace=0.14)
    return fig
