"""The fabrication sheet as PDF at 1:1, tiled onto A4 or Letter pages, and as a layered SVG.

PDF: each page is a figure of the paper's size whose axes fill it, in mm (``1 mm`` of the sheet is
``72 / 25.4`` pt of the page), so printed at "actual size" (no fit-to-page) the sheet is true to scale.
A sheet larger than a page's printable area (the paper less a :data:`BORDER_MM` border) is tiled: tile
``(i, j)`` shows the sheet window ``[x0 + i w, x0 + (i + 1) w] x ...`` (``w, h`` the printable size), with
crop/registration marks (crosses) at the window's corners, shared by neighbouring tiles so their marks
overlay when assembled, a tile label, and on every page a 50 mm scale bar to check the print with a
ruler.  Arcs are drawn as polylines of at most 1 degree steps (at a 0.15 mm radius: 1 micron chords).

SVG: :func:`write_sheet_svg` writes the fabrication sheet (kerf, flap, margins, labels) with the Inkscape
layers and hairline strokes of :mod:`kirigami.geometry.cut_file`.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

from kirigami.files import atomic_path  # noqa: E402
from kirigami.geometry.arcs import ring_points, svg_path_data  # noqa: E402
from kirigami.geometry.cut_file import SvgStyle, add_path, save_svg, svg_layer, svg_root  # noqa: E402
from kirigami.geometry.cut_sheet import CutSheet  # noqa: E402

MM_PER_INCH = 25.4
PAPERS = {"a4": (210.0, 297.0), "letter": (215.9, 279.4)}
BORDER_MM = 10.0
SCALE_BAR_MM = 50.0
MARK_MM = 5.0
LINE_PT = 0.2


def tiles(extent, paper: str) -> list[tuple[float, float, float, float]]:
    """The sheet windows ``(x0, y0, x1, y1)`` of the pages, row by row from the bottom left; each window is
    the paper's printable area (portrait or landscape, whichever needs fewer pages)."""
    pw, ph = PAPERS[paper]
    x0, y0, x1, y1 = extent
    best = None
    for w, h in ((pw - 2 * BORDER_MM, ph - 2 * BORDER_MM - 15.0), (ph - 2 * BORDER_MM, pw - 2 * BORDER_MM - 15.0)):
        nx, ny = int(np.ceil((x1 - x0) / w - 1e-9)), int(np.ceil((y1 - y0) / h - 1e-9))
        if best is None or nx * ny < best[0]:
            best = (nx * ny, w, h, nx, ny)
    _, w, h, nx, ny = best
    return [(x0 + i * w, y0 + j * h, x0 + (i + 1) * w, y0 + (j + 1) * h) for j in range(ny) for i in range(nx)]


def page_figure(sheet: CutSheet, window, paper: str, label: str, colours: SvgStyle = SvgStyle()):
    """One page: the sheet window at 1:1, registration marks at its corners, a 50 mm scale bar, a label.
    The axes fill the page; data units are mm of the sheet."""
    pw, ph = PAPERS[paper]
    wx0, wy0, wx1, wy1 = window
    if wx1 - wx0 > pw - 2 * BORDER_MM + 1e-6:
        pw, ph = ph, pw  # a landscape tile
    fig = plt.figure(figsize=(pw / MM_PER_INCH, ph / MM_PER_INCH), dpi=72)
    ax = fig.add_axes((0, 0, 1, 1))
    ox, oy = wx0 - BORDER_MM, wy0 - BORDER_MM - 15.0  # page origin in sheet mm: the bottom strip holds the bar
    ax.set_xlim(ox, ox + pw)
    ax.set_ylim(oy, oy + ph)
    ax.set_axis_off()
    clip = plt.Rectangle((wx0, wy0), wx1 - wx0, wy1 - wy0, transform=ax.transData, fill=False, lw=0)
    ax.add_patch(clip)

    def draw(rings, colour):
        lines = [ring_points(r, np.pi / 180) for r in rings]
        if lines:
            lc = LineCollection(lines, colors=colour, linewidths=LINE_PT)
            lc.set_clip_path(clip)
            ax.add_collection(lc)

    draw([sheet.outline], colours.outline)
    draw(sheet.slits, colours.cut)
    draw(sheet.removed, colours.cut)
    if sheet.lines:
        lc = LineCollection(list(sheet.lines), colors=colours.cut, linewidths=LINE_PT)
        lc.set_clip_path(clip)
        ax.add_collection(lc)
    for lb in sheet.labels:
        t = ax.text(lb.x, lb.y, lb.text, fontsize=lb.height_mm / MM_PER_INCH * 72 / 0.72, color=colours.labels,
                    ha={"left": "left", "right": "right", "centre": "center"}[lb.anchor], va="center")
        t.set_clip_path(clip)
    for x, y in ((wx0, wy0), (wx1, wy0), (wx0, wy1), (wx1, wy1)):
        ax.plot([x - MARK_MM, x + MARK_MM], [y, y], color="k", lw=LINE_PT, gid="registration")
        ax.plot([x, x], [y - MARK_MM, y + MARK_MM], color="k", lw=LINE_PT, gid="registration")
    bx, by = wx0, wy0 - 10.0
    ax.plot([bx, bx + SCALE_BAR_MM], [by, by], color="k", lw=1.0, solid_capstyle="butt", gid="scale-bar")
    for k in range(6):
        ax.plot([bx + 10 * k] * 2, [by, by + (2.0 if k % 5 == 0 else 1.0)], color="k", lw=0.5)
    ax.text(bx + SCALE_BAR_MM + 3, by, f"{SCALE_BAR_MM:g} mm (print at 100 %, no fit to page)   {label}",
            fontsize=7, va="center")
    return fig


def write_pdf(sheet: CutSheet, path: str | Path, paper: str = "a4", colours: SvgStyle = SvgStyle()) -> int:
    """Write ``sheet`` to ``path`` as a 1:1 PDF tiled onto ``paper`` pages; returns the number of pages."""
    windows = tiles(sheet.drawing_extent(), paper)
    with atomic_path(path) as tmp, PdfPages(tmp) as pdf:
        for k, w in enumerate(windows):
            fig = page_figure(sheet, w, paper, f"{sheet.name}: page {k + 1} of {len(windows)}", colours)
            pdf.savefig(fig)
            plt.close(fig)
    return len(windows)


def write_sheet_svg(sheet: CutSheet, path: str | Path, style: SvgStyle = SvgStyle()) -> int:
    """Write ``sheet`` as a layered SVG (1 user unit = 1 mm); returns the number of slit paths/lines."""
    x0, y0, x1, y1 = sheet.drawing_extent()
    x0, y0, x1, y1 = x0 - 1.0, y0 - 1.0, x1 + 1.0, y1 + 1.0
    root = svg_root(x0, 0.0, x1 - x0, y1 - y0, f"kirigami cut sheet of {sheet.name}", (
        f"Fabrication sheet of {sheet.name}: kerf {sheet.options.kerf_mm:g} mm, seam overlap "
        f"{sheet.options.seam_mm:g} mm, end margins {sheet.options.margin_mm:g} mm. Units: mm. The cells are "
        "the model's; flap and margins lie outside them."))
    outline = svg_layer(root, "outline", "outline", style.outline, style)
    add_path(outline, "outline", svg_path_data(sheet.outline, y1))
    slits = svg_layer(root, "slits", "cut", style.cut, style)
    for r in sheet.slits:
        add_path(slits, "slit", svg_path_data(r, y1))
    for (ax, ay), (bx, by) in sheet.lines:
        add_path(slits, "slit-line", f"M{ax:.4f},{y1 - ay:.4f} L{bx:.4f},{y1 - by:.4f}")
    if sheet.removed:
        g = svg_layer(root, "removed", "removed regions", style.cut, style)
        for r in sheet.removed:
            add_path(g, "removed", svg_path_data(r, y1))
    if sheet.labels:
        g = svg_layer(root, "labels", "labels", style.labels, style, text=True)
        for lb in sheet.labels:
            el = g.makeelement(g.tag.replace("}g", "}text"), {
                "x": f"{lb.x:.3f}", "y": f"{y1 - lb.y:.3f}", "font-size": f"{lb.height_mm / 0.72:.3f}",
                "font-family": "sans-serif", "dominant-baseline": "middle",
                "text-anchor": {"left": "start", "right": "end", "centre": "middle"}[lb.anchor]})
            el.text = lb.text
            g.append(el)
    save_svg(root, path)
    return len(sheet.slits) + len(sheet.lines)
