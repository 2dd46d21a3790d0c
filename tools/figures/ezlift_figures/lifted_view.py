"""Figure 2: the lifted space (x, y, psi) in 3D.

Each zone is a static solid, the twisted cardioid: its horizontal slice at height psi is the
zone's cardioid for an aircraft with heading psi, rotated with psi about the zone's vertical axis.
Straight flight is a horizontal segment; a left turn climbs and a right turn descends as a helix
of radius R and pitch 2pi. Heading is periodic: the path's psi is drawn modulo 2pi, so a piece
leaving the top re-enters at the bottom. A free goal heading is the vertical line at the goal.

Obstacles come from the meshes `ezlift mesh` exports (the checker's conservative meshes), or,
without a mesh file, from the exact surface sampled on a (lambda, psi) grid.
SVG ids: "ez_I" (zone I's solid), "trajectory", "start", "goal".
"""

import math
import re

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import to_rgba
from matplotlib.patches import Patch
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from . import common, style

TWO_PI = 2.0 * math.pi


def analytic_surface(zone, n_lambda=32, n_psi=16):
    """(vertices (n, 3), triangles (m, 3)) of the exact twisted cardioid on a grid: the point at
    line-of-sight lambda and height psi lies at distance rho(psi - lambda) from the centre."""
    lam = np.linspace(0.0, TWO_PI, n_lambda, endpoint=False)
    psi = np.linspace(0.0, TWO_PI, n_psi + 1)
    L, P = np.meshgrid(lam, psi)  # (n_psi + 1, n_lambda)
    rho = zone.threat_range(P - L)
    verts = np.column_stack([(zone.cx + rho * np.cos(L)).ravel(), (zone.cy + rho * np.sin(L)).ravel(), P.ravel()])
    tris = []
    for a in range(n_psi):
        for b in range(n_lambda):
            i00 = a * n_lambda + b
            i01 = a * n_lambda + (b + 1) % n_lambda
            i10 = (a + 1) * n_lambda + b
            i11 = (a + 1) * n_lambda + (b + 1) % n_lambda
            tris.append((i00, i01, i11))
            tris.append((i00, i11, i10))
    return verts, np.array(tris, dtype=int)


def _shaded_colors(tri_verts, color, alpha):
    """Face colours lit by a fixed directional light (|n . l| so orientation does not matter)."""
    n = np.cross(tri_verts[:, 1] - tri_verts[:, 0], tri_verts[:, 2] - tri_verts[:, 0])
    # psi (rad) spans ~6 units against ~1 LU: scale it so the light sees the displayed shape
    norm = np.linalg.norm(n, axis=1)
    norm[norm == 0.0] = 1.0
    n = n / norm[:, None]
    light = np.array([-0.5, -0.6, 0.62])
    light /= np.linalg.norm(light)
    k = 0.45 + 0.55 * np.abs(n @ light)
    base = np.array(to_rgba(color))
    rgba = np.empty((len(k), 4))
    rgba[:, :3] = np.clip(base[:3][None, :] * k[:, None], 0.0, 1.0)
    rgba[:, 3] = alpha
    return rgba


def wrapped_path(path, step=0.004):
    """(x, y, psi mod 2pi) with NaN breaks where psi wraps, for plotting."""
    pts = path.sample(step)
    w = np.mod(pts[:, 2], TWO_PI)
    xs, ys, zs = [pts[0, 0]], [pts[0, 1]], [w[0]]
    for j in range(1, len(pts)):
        if abs(w[j] - w[j - 1]) > math.pi:  # crossed the seam: end at the seam, restart
            top = TWO_PI if w[j - 1] > w[j] else 0.0
            xs += [pts[j, 0], np.nan, pts[j, 0]]
            ys += [pts[j, 1], np.nan, pts[j, 1]]
            zs += [top, np.nan, TWO_PI - top]
        xs.append(pts[j, 0])
        ys.append(pts[j, 1])
        zs.append(w[j])
    return np.array(xs), np.array(ys), np.array(zs)


def draw(scenario, path=None, meshes=None, elev=24.0, azim=-62.0, color_by_margin=False):
    """`meshes`: {name: (vertices, triangles)} from mesh_obj.load_obj_groups, or None for the
    analytic surfaces of the scenario's zones."""
    style.apply()
    fig = plt.figure(figsize=(7.2, 6.4))
    ax = fig.add_subplot(projection="3d")
    if meshes is None:
        meshes = {f"ez_{i}": analytic_surface(z) for i, z in enumerate(scenario.zones)}
        source = "exact surface"
    else:
        source = "zone meshes"
    zmin, zmax = 0.0, TWO_PI
    for j, (name, (verts, tris)) in enumerate(meshes.items()):
        tv = verts[tris]
        coll = Poly3DCollection(tv, facecolors=_shaded_colors(tv, style.ZONE_COLOR, 0.35),
                                edgecolors="none", linewidths=0.0)
        coll.set_gid(re.sub(r"[^A-Za-z0-9_.-]", "_", name))  # an XML name
        ax.add_collection3d(coll)
        zmin = min(zmin, float(verts[:, 2].min()))
        zmax = max(zmax, float(verts[:, 2].max()))
    if path is not None and path.segments:
        x, y, z = wrapped_path(path)
        if color_by_margin:
            from mpl_toolkits.mplot3d.art3d import Line3DCollection
            pts = np.stack([x, y, z], axis=1)
            ok = ~np.isnan(pts[:-1, 0]) & ~np.isnan(pts[1:, 0])
            segs = np.stack([pts[:-1], pts[1:]], axis=1)[ok]
            both = np.stack([x, y, z], axis=1)
            margins = common.segment_margins(scenario, np.nan_to_num(both))[ok]
            line = Line3DCollection(segs, cmap=common.MARGIN_CMAP, norm=common.margin_norm(), linewidths=1.8,
                                    label="path (ψ mod 2π), coloured by local margin")
            line.set_array(margins)
            line.set_gid("trajectory")
            ax.add_collection3d(line)
            common.margin_colorbar(fig, line, ax, fraction=0.03, pad=0.08, shrink=0.6)
        else:
            ax.plot(x, y, z, color=style.PATH_COLOR, linewidth=1.6, zorder=10, gid="trajectory",
                    label="path (ψ mod 2π)")
    sx, sy, spsi = scenario.start
    ax.scatter([sx], [sy], [math.fmod(spsi, TWO_PI) % TWO_PI], color=style.START_COLOR, s=18,
               depthshade=False, label="start", gid="start")
    gx, gy, gpsi = scenario.goal
    if gpsi is None:
        ax.plot([gx, gx], [gy, gy], [0.0, TWO_PI], color=style.GOAL_COLOR, linewidth=1.5, gid="goal",
                label="goal, free heading (all ψ)")
    else:
        ax.scatter([gx], [gy], [gpsi % TWO_PI], color=style.GOAL_COLOR, marker="*", s=50,
                   depthshade=False, label="goal", gid="goal")
    xl, yl = common.domain_limits(scenario)
    ax.set_xlim(*xl)
    ax.set_ylim(*yl)
    ax.set_zlim(zmin, zmax)
    ax.set_box_aspect((xl[1] - xl[0], yl[1] - yl[0], 0.9 * max(xl[1] - xl[0], yl[1] - yl[0])), zoom=0.86)
    ax.set_xlabel("x [LU]")
    ax.set_ylabel("y [LU]")
    ax.set_zlabel("ψ [rad]", labelpad=6)
    common.pi_axis(ax.zaxis)
    ax.view_init(elev=elev, azim=azim)
    ax.set_title(f"Lifted space (x, y, ψ): {len(meshes)} static EZ obstacles ({source})")
    # Poly3DCollection cannot be a legend handle in matplotlib 3.6: a proxy patch stands in
    handles, labels = ax.get_legend_handles_labels()
    if meshes:
        handles.insert(0, Patch(facecolor=style.ZONE_COLOR, alpha=0.45, edgecolor="none"))
        labels.insert(0, "EZ obstacle (twisted cardioid)")
    ax.legend(handles, labels, loc="upper left", frameon=False)
    fig.tight_layout()
    return fig
