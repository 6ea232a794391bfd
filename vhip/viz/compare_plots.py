"""The figure of ``vhip compare``: stepping speeds, capture regions, push sweep (and one figure per panel)."""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from .._optional import require
from .style import figure, save

#: line styles cycled so that coinciding curves stay distinguishable
_STYLES = ("-", "--", ":", "-.", (0, (5, 1)), (0, (3, 1, 1, 1, 1, 1)), (0, (1, 2)), (0, (8, 2, 1, 2)))
_MARKERS = ("o", "s", "^", "v", "D", "x", "+", "*")


def save_compare_figure(results: dict[str, Any], path: str, title: str | None = None) -> list[str]:
    """Draw the panels of a :func:`vhip.analysis.compare.run_comparison` result.

    Stepping speeds, capture regions (when ``results`` has a ``"map"``: the
    run without robot limits) and the push sweep. Legends sit outside the data
    (below each panel); curves that coincide (capture point and DCM feedback
    often do) get distinct line styles and markers. Writes ``path`` and
    ``<stem>_stepping``, ``_map``, ``_pushes`` beside it; returns the paths
    written. ``results["robot"]`` gives the same figure with robot limits.
    """
    require("matplotlib")
    from matplotlib import colormaps

    tables, cmap, sweep = results["stepping"], results.get("map"), results["sweep"]
    methods = [name for name in sweep if name not in ("directions", "magnitudes")]
    names = [*methods, "physical limit"]
    colors = colormaps["tab10"](np.linspace(0, 1, 10))
    panels = ("stepping", "map", "pushes") if cmap is not None else ("stepping", "pushes")
    fig = figure((18.0, 7.4) if cmap is not None else (13.0, 7.4))
    axes = fig.subplots(1, len(panels), width_ratios=[1.25, 1.0, 1.0][: len(panels)])
    if title:
        fig.suptitle(title)
    ax = axes[0]
    for k, table in enumerate(tables):
        speeds = np.array(table["speeds"])
        for i, name in enumerate(names):
            ok = np.array(table["physical"] if name == "physical limit" else table[name])
            y = i + 0.2 * (2 * k - 1)
            color = "black" if name == "physical limit" else colors[i]
            ax.scatter(speeds[ok], np.full(ok.sum(), y), s=5, color=color, alpha=0.5 + 0.5 * k)
            if ok.any():
                ax.text(speeds[ok].max() + 0.03, y, f"{table['distance']:.2f} m", fontsize=6, va="center")
    ax.set_yticks(range(len(names)))
    ax.set_yticklabels(names, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("approach speed towards the contact [m/s]")
    ax.set_title("Stepping: speeds brought to rest\n(contact 0.20 m or 0.35 m ahead, flat foot)")
    ax.grid(True, axis="x", alpha=0.3)
    if cmap is not None:
        ax = axes[1]
        speeds, heights = np.array(cmap["speeds"]), np.array(cmap["heights"])
        shown = [n for n in cmap if n not in ("speeds", "heights")]
        for i, name in enumerate(shown):
            grid = np.array(cmap[name], dtype=float)
            color = "black" if name == "physical limit" else colors[i % 10]
            style = _STYLES[i % len(_STYLES)]
            ax.contour(speeds, heights, grid, levels=[0.5], colors=[color], linewidths=2.2 - 0.25 * i,
                       linestyles=[style])  # fmt: skip
            ax.plot([], [], color=color, linestyle=style, label=name)
        ax.set_xlabel("approach speed [m/s]")
        ax.set_ylabel("initial CoM height [m]")
        ax.set_title("Capture regions, contact 0.35 m ahead\n(inside each curve: brought to rest)")
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, frameon=False)
        ax.grid(True, alpha=0.3)
    ax = axes[-1]
    mags = np.array(sweep["magnitudes"])
    spread = 0.004 * (mags.max() - mags.min() if len(mags) > 1 else 1.0)
    for i, name in enumerate(methods):
        rate = np.array(sweep[name]["grid"], dtype=float).mean(axis=0)
        ax.plot(mags + (i - len(methods) / 2) * spread, 100 * rate, color=colors[i], label=name,
                linestyle=_STYLES[i % len(_STYLES)], marker=_MARKERS[i % len(_MARKERS)], ms=4)  # fmt: skip
    ax.set_xlabel("push from rest [m/s]")
    ax.set_ylabel("success rate over push directions [%]")
    ax.set_title("Push recovery on a tilted foot")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, frameon=False)
    ax.grid(True, alpha=0.3)
    save(fig, path, dpi=110)
    written = [path]
    stem, ext = os.path.splitext(path)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    for ax, suffix in zip(axes, panels, strict=True):
        box = ax.get_tightbbox(renderer).transformed(fig.dpi_scale_trans.inverted())
        panel = f"{stem}_{suffix}{ext}"
        save(fig, panel, dpi=110, bbox_inches=box.expanded(1.02, 1.02))
        written.append(panel)
    return written


__all__ = ["save_compare_figure"]
