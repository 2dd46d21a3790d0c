"""Figure 5: the turn-rate profile u(t) of a path, piecewise constant: +v/R on left turns,
0 on straight segments, -v/R on right turns (rad/TU). SVG id: "turn_rate"."""

import matplotlib.pyplot as plt
import numpy as np

from . import style


def draw(scenario, path):
    style.apply()
    times, rates = path.turn_rate_profile(scenario.speed)
    umax = scenario.speed / path.turn_radius
    fig, ax = plt.subplots(figsize=(7.0, 2.8))
    ax.axhline(umax, color="0.5", linestyle="--", linewidth=0.7,
               label=f"±u_max = ±v/R = ±{umax:.4g} rad/TU")
    ax.axhline(-umax, color="0.5", linestyle="--", linewidth=0.7)
    ax.axhline(0.0, color="0.8", linewidth=0.5)
    ax.step(times, np.append(rates, rates[-1]), where="post", color=style.PATH_COLOR, linewidth=1.3,
            gid="turn_rate", label="u(t)")
    turns = int(np.count_nonzero(rates))
    ax.set_xlim(0.0, times[-1])
    ax.set_ylim(-1.25 * umax, 1.25 * umax)
    ax.set_xlabel("t [TU]")
    ax.set_ylabel("u [rad/TU]")
    ax.set_title(f"Turn rate: {len(rates)} segments, {turns} turns, T = {times[-1]:.4f} TU")
    ax.legend(loc="upper right", frameon=False)
    fig.tight_layout()
    return fig
