"""One plotting rule for the report's figures with two variables on one axes: colour for one
(a sequential colour map when it is ordered, such as rotor speed or advance ratio), line style
for the other (the mode), and the legends outside the axes, so no curve hides under them.
"""

from __future__ import annotations

STYLES = ("-", "--", ":", "-.", (0, (5, 1, 1, 1, 1, 1)))


def colours(count: int, ordered: bool = True) -> list:
    """``count`` colours: from viridis (dark to light) for an ordered variable, else tab10."""
    import matplotlib

    if ordered:
        cmap = matplotlib.colormaps["viridis"]
        return [cmap(0.9 * k / max(count - 1, 1)) for k in range(count)]
    cmap = matplotlib.colormaps["tab10"]
    return [cmap(k % 10) for k in range(count)]


def two_way(ax, x, curves, colour_names, style_names, colour_title, style_title, ordered=True):
    """Draw ``curves[(c, s)]`` (y over ``x``) with colour c and line style s; two legends to
    the right of the axes, one per variable."""
    from matplotlib.lines import Line2D

    palette = dict(zip(colour_names, colours(len(colour_names), ordered), strict=True))
    style = dict(zip(style_names, STYLES, strict=False))
    for (c, s), y in curves.items():
        ax.plot(x, y, color=palette[c], linestyle=style[s], lw=1.3)
    by_colour = [Line2D([], [], color=palette[c], lw=2) for c in colour_names]
    by_style = [Line2D([], [], color="0.3", linestyle=style[s]) for s in style_names]
    first = ax.legend(
        by_colour,
        colour_names,
        title=colour_title,
        fontsize="x-small",
        title_fontsize="x-small",
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
    )
    ax.add_artist(first)
    ax.legend(
        by_style,
        style_names,
        title=style_title,
        fontsize="x-small",
        title_fontsize="x-small",
        loc="lower left",
        bbox_to_anchor=(1.01, 0.0),
    )


def outside_legend(ax, **options) -> None:
    """The axes' legend to its right, outside the data."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="x-small", **options)
