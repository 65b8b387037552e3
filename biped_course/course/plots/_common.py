"""Helpers the figure modules share: new axes, new figures, impact lines."""
from __future__ import annotations



def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt
        _, ax = plt.subplots(figsize=(5, 5))
    return ax


def _fig(nrows, ncols=1, **kw):
    import matplotlib.pyplot as plt
    return plt.subplots(nrows, ncols, **kw)


def _impacts(ax, times, label=True, color="0.75"):
    """Grey vertical lines at the impact times (the first labelled "impact")."""
    for j, t in enumerate(times):
        ax.axvline(t, color=color, lw=0.8, zorder=0,
                   label="impact" if (label and j == 0) else None)
