"""Figure 6: Monte Carlo results from `ezlift montecarlo`'s DIR/trials.jsonl.

Top: mean verified path length (LU) against the computation budget (s); bottom: success rate (%)
over the feasible scenarios. One colour per number of zones N, one line style per
(planner, checker). The paper's reported success ranges (Wolek et al. 2024, Sec. 4: 85.4-99.0 %
at 5 s and 96.8-99.6 % at 120 s over N in {4, 8, 20, 24}; its text gives no per-N values) are
drawn as grey bars at the budgets where they apply (time budgets reaching them; none for a
study with iteration budgets, DIR/protocol.json "budget_unit").
SVG ids ("+" and other non-name characters become "_"): "success_N{N}_{planner}_{checker}", "length_N{N}_{planner}_{checker}", "paper_5s", "paper_120s".

Each line of trials.jsonl is one JSON object with at least: zones (N), planner, checker,
feasible (bool), budgets ({budget string: {"solved": bool, "length": number|null}}).
"""

import re

import matplotlib.pyplot as plt
import numpy as np

from . import style
from .montecarlo_data import PAPER_SUCCESS_RANGES, budget_unit, load_trials, summarize  # noqa: F401
LINESTYLES = ("-", "--", ":", "-.")
MARKERS = ("o", "s", "^", "D", "v", "P")


def draw(trials, unit="seconds"):
    """`unit`: "seconds" (the paper's ranges are drawn where they apply) or "iterations"."""
    style.apply()
    summary = summarize(trials)
    fig, (ax_len, ax_succ) = plt.subplots(2, 1, figsize=(6.6, 7.0), sharex=True)
    ns = sorted({n for (_, _, n) in summary})
    combos = sorted({(p, c) for (p, c, _) in summary})
    import matplotlib
    cmap = matplotlib.colormaps["viridis"]
    colors = {n: cmap(v) for n, v in zip(ns, np.linspace(0.0, 0.85, max(len(ns), 1)))}
    all_b = [b for s in summary.values() for b in s["budgets"]]
    for (planner, checker, n), s in summary.items():
        j = combos.index((planner, checker))
        style_kw = dict(color=colors[n], linestyle=LINESTYLES[j % len(LINESTYLES)],
                        marker=MARKERS[j % len(MARKERS)], markersize=3.5, linewidth=1.2)
        label = f"N = {n}, {planner}/{checker} ({s['feasible']} feasible)"
        tag = re.sub(r"[^A-Za-z0-9_.-]", "_", f"N{n}_{planner}_{checker}")  # an XML name
        ax_len.plot(s["budgets"], s["mean_length"], gid=f"length_{tag}", label=label, **style_kw)
        ax_succ.plot(s["budgets"], s["success"], gid=f"success_{tag}", label=label, **style_kw)
    lo, hi = min(all_b), max(all_b)
    first = True
    for budget, low, high in PAPER_SUCCESS_RANGES:
        if unit == "seconds" and lo <= budget <= hi:
            bx = budget * 1.12  # beside our points at the same budget
            ax_succ.plot([bx, bx], [low, high], color="0.35", linewidth=5, alpha=0.45,
                         solid_capstyle="butt", gid=f"paper_{budget:g}s",
                         label="paper, RRT* (N ∈ {4, 8, 20, 24}): reported range" if first else None)
            ax_succ.annotate(f"paper {budget:g} s:\n{low:g}–{high:g} %", (bx, low), textcoords="offset points",
                             xytext=(-6, -22), fontsize=6.5, color="0.3", ha="center")
            first = False
    ticks = sorted(set(all_b))
    for ax in (ax_len, ax_succ):
        if hi / lo > 20:
            ax.set_xscale("log")
        ax.set_xticks(ticks)
        ax.set_xticklabels([f"{b:g}" for b in ticks])
        ax.minorticks_off()
        ax.grid(True, which="major", color="0.9", linewidth=0.6)
    ax_len.set_ylabel("mean path length [LU]")
    ax_len.set_title("Monte Carlo: mean verified length of the solved trials")
    ax_succ.set_ylabel("success rate over feasible scenarios [%]")
    ax_succ.set_xlabel("computation budget τ [s]" if unit == "seconds" else "computation budget [planner iterations]")
    ax_succ.set_ylim(min(0.0, ax_succ.get_ylim()[0]), 102.0)
    ax_succ.set_title("Monte Carlo: success rate")
    ax_succ.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, frameon=False, fontsize=6.5)
    ax_len.set_xlim(lo / 1.3, hi * 1.3)
    fig.tight_layout()
    return fig
