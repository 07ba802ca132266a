"""Chart layout shared by the plot scripts: charts read at a glance, so a chart with many series is
drawn as a grid of panels of a few lines each, with one colour per series kind across the panels."""
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MAX_LINES = 6   # lines per panel (results/README.md: no panel with more than about six)


def panel_grid(rows, cols, width=4.3, height=3.4, sharex=True, sharey="row", **kw):
    """A figure with one panel per (row, col) key (default: x shared, y shared along a row):
    (fig, {(row, col): ax})."""
    fig, axes = plt.subplots(len(rows), len(cols), figsize=(width * len(cols), height * len(rows)),
                             squeeze=False, sharex=sharex, sharey=sharey, **kw)
    return fig, {(r, c): axes[i][j] for i, r in enumerate(rows) for j, c in enumerate(cols)}


def colours(keys):
    """A fixed colour per key (the matplotlib cycle, in the keys' order)."""
    return {k: f"C{i % 10}" for i, k in enumerate(keys)}


def chunks(items, size=MAX_LINES):
    """items in consecutive groups of at most `size` (the panels of a long series list)."""
    return [items[i:i + size] for i in range(0, len(items), size)] or [[]]


def legend_panel(panel, source, fontsize=7):
    """Turns `panel` into the legend of the lines of `source` (a row's names beside its panels, where
    they are too long to sit inside one)."""
    panel.axis("off")
    handles, labels = source.get_legend_handles_labels()
    panel.legend(handles, labels, loc="center left", fontsize=fontsize, frameon=False)


def save(fig, path, dpi=110):
    """Writes fig as a PNG at `path` (atomically), losslessly smaller than matplotlib's own: RGB where
    every pixel is opaque, zlib at its best level (Pillow's optimize); closes fig."""
    import io
    import numpy as np
    from PIL import Image
    from .files import write_atomically
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    plt.close(fig)
    im = Image.open(io.BytesIO(buf.getvalue()))
    if im.mode == "RGBA" and (np.asarray(im)[..., 3] == 255).all():
        im = im.convert("RGB")
    out = io.BytesIO()
    im.save(out, "PNG", optimize=True)
    write_atomically(path, out.getvalue())
