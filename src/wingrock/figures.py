"""One fixed matplotlib style and byte-reproducible figure files.

Every figure of the replication (Figs. 2-7 of Go & Ramnath) is drawn with
:data:`STYLE` and written with :func:`save_figure`, which produces ``stem.png``
and ``stem.pdf`` whose bytes depend only on the figure and the pinned
environment: no creation dates, no software stamp in the PNG, a fixed SVG hash
salt and TrueType (Type 42) fonts from the DejaVu family that matplotlib ships.
"""

from contextlib import contextmanager
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

STYLE = {
    "figure.figsize": (6.0, 4.0),
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "savefig.format": "png",
    "savefig.bbox": "standard",
    "figure.constrained_layout.use": True,
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans"],
    "mathtext.fontset": "dejavusans",
    "text.usetex": False,
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "legend.fontsize": 9,
    "lines.linewidth": 1.5,
    "lines.markersize": 4,
    "axes.linewidth": 0.8,
    "grid.linewidth": 0.5,
    "axes.grid": True,
    "grid.alpha": 0.4,
    "legend.frameon": False,
    "svg.hashsalt": "wingrock",
    "svg.fonttype": "path",
    "pdf.fonttype": 42,
    "ps.fonttype": 42,
    "path.simplify": False,
}

#: Metadata that removes the date/software stamps matplotlib writes by default.
PNG_METADATA = {"Software": None}
PDF_METADATA = {"CreationDate": None, "ModDate": None}


def apply_style():
    """Make :data:`STYLE` the global matplotlib style (used by the figure notebooks)."""
    matplotlib.rcParams.update(STYLE)


@contextmanager
def style():
    """Context manager applying :data:`STYLE` only inside the ``with`` block."""
    with matplotlib.rc_context(STYLE):
        yield


def save_figure(fig, stem):
    """Write ``fig`` to ``stem.png`` and ``stem.pdf`` deterministically.

    Parent directories are created. Returns the two paths ``(png, pdf)``.
    """
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    png = stem.with_name(stem.name + ".png")
    pdf = stem.with_name(stem.name + ".pdf")
    with style():  # save-time settings (dpi, hash salt, font type) always from STYLE
        fig.savefig(png, format="png", metadata=PNG_METADATA)
        fig.savefig(pdf, format="pdf", metadata=PDF_METADATA)
    return png, pdf
