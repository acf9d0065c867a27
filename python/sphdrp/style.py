"""One look for every sphdrp figure: fonts, colours, sizes, and PNG + SVG output.

Colours are the Okabe-Ito palette (readable with the common colour-vision deficiencies).
SVG output is made reproducible (fixed hash salt, no date) so a regenerated figure only
differs from the committed one when the data does.
"""

from __future__ import annotations

from pathlib import Path

import sys

import matplotlib

if "ipykernel" not in sys.modules and "IPython" not in sys.modules:
    matplotlib.use("Agg")  # scripts write files and never need a display; notebooks keep inline
import matplotlib.pyplot as plt  # noqa: E402

__all__ = ["COLORS", "LINESTYLES", "apply", "color", "save", "new_figure"]

#: Okabe & Ito (2008) colour-blind safe palette, black first for the reference line.
COLORS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442",
          "#000000"]
REFERENCE_COLOR = "#555555"
LINESTYLES = ["-", "--", "-.", ":"]

_RC = {
    "figure.figsize": (6.4, 4.4),
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "savefig.bbox": "tight",
    "font.size": 10,
    "axes.titlesize": 10.5,
    "axes.labelsize": 10,
    "legend.fontsize": 8.5,
    "legend.frameon": False,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.6,
    "lines.linewidth": 1.6,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.prop_cycle": matplotlib.cycler(color=COLORS),
    "svg.hashsalt": "sphdrp",
    "svg.fonttype": "path",
    "mathtext.fontset": "dejavusans",
}


def apply() -> None:
    """Set the sphdrp rcParams (idempotent)."""
    plt.rcParams.update(_RC)


def color(i: int) -> str:
    return COLORS[i % len(COLORS)]


def new_figure(nrows: int = 1, ncols: int = 1, **kw):
    """``plt.subplots`` with the sphdrp style applied."""
    apply()
    kw.setdefault("squeeze", False)
    kw.setdefault("layout", "constrained")
    return plt.subplots(nrows, ncols, **kw)


def save(fig, stem: str | Path, formats: tuple[str, ...] = ("png", "svg")) -> list[Path]:
    """Write ``stem.png`` and ``stem.svg`` (creating the folder), close the figure and return
    the paths written."""
    stem = Path(stem)
    if stem.suffix.lower() in (".png", ".svg", ".pdf"):
        stem = stem.with_suffix("")
    stem.parent.mkdir(parents=True, exist_ok=True)
    written = []
    for fmt in formats:
        path = stem.with_suffix("." + fmt)
        meta = {"Date": None} if fmt == "svg" else {"Software": "sphdrp"}
        fig.savefig(path, format=fmt, metadata=meta)
        written.append(path)
    plt.close(fig)
    return written
