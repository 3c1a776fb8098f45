"""Fabrication exports (issue 16): DXF, layered SVG, 1:1 PDF, kerf, centre lines, seam/margins, bed, CLI."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import ezdxf
import numpy as np
import pytest
from shapely.geometry import Polygon

from kirigami.cli import main
from kirigami.geometry.arcs import clip_box, ring_area, ring_points, slot_ring
from kirigami.geometry.cut_dxf import write_dxf
from kirigami.geometry.cut_file import HAIRLINE_MM, INKSCAPE_NS, SvgStyle, read_cut_file, read_cut_paths, write_svg
from kirigami.geometry.cut_pdf import MM_PER_INCH, PAPERS, SCALE_BAR_MM, page_figure, tiles, write_pdf
from kirigami.geometry.cut_sheet import CutSheetError, SheetLabels, SheetOptions, build_cut_sheet, parse_bed
from kirigami.geometry.sheet import Sheet

NS = {"svg": "http://www.w3.org/2000/svg"}
L, B, D2 = 12.0, 0.3, 0.36


@pytest.fixture()
def cut(tmp_path):
    """A 3-row, 4-column sheet with one removed region: its cut file read back."""
    sheet = Sheet(L=L, b=B, delta2=D2, H=np.array([6.0, 9.0, 7.5]), delta1=np.full((3, 4), 1.2))
    n = write_svg(sheet, tmp_path / "cut_pattern.svg", removed=[(12.5, 0.5, 23.5, 5.5)])
    c = read_cut_paths(tmp_path / "cut_pattern.svg")
    assert len(c["slit"]) == n
    return c


def _labels():
    return SheetLabels("test", 4, 7.64, (0.0, 6.0, 15.0, 22.5))


def test_svg_has_inkscape_layers_and_a_hairline(tmp_path, cut):
    root = ET.parse(tmp_path / "cut_pattern.svg").getroot()
    layers = {g.get("id"): g for g in root.findall("svg:g", NS)}
    assert set(layers) == {"outline", "slits", "removed"}
    for g in layers.values():
        assert g.get(f"{{{INKSCAPE_NS}}}groupmode") == "layer" and g.get(f"{{{INKSCAPE_NS}}}label")
        assert float(g.get("stroke-width")) == pytest.approx(HAIRLINE_MM)
    write_svg(Sheet(L=L, b=B, delta2=D2, H=np.array([6.0]), delta1=np.full((1, 3), 1.2)), tmp_path / "s.svg",
              style=SvgStyle(stroke_mm=0.1, cut="#00ff00"))
    g = ET.parse(tmp_path / "s.svg").getroot().find("svg:g[@id='slits']", NS)
    assert g.get("stroke") == "#00ff00" and g.get("stroke-width") == "0.1"
    # the old reader reads the layered file: one centre segment per slit path
    assert read_cut_file(tmp_path / "cut_pattern.svg")["slits"].shape == (len(cut["slit"]), 2, 2)


def test_dxf_reads_back_in_mm_with_its_layers_and_one_closed_shape_per_slit(tmp_path, cut):
    sheet = build_cut_sheet(cut, SheetOptions(margin_mm=5.0), _labels())
    write_dxf(sheet, tmp_path / "c.dxf")
    doc = ezdxf.readfile(tmp_path / "c.dxf")
    assert doc.units == ezdxf.units.MM and doc.header["$INSUNITS"] == 4
    assert {"CUT", "REMOVED", "OUTLINE", "LABELS"} <= {lay.dxf.name for lay in doc.layers}
    msp = doc.modelspace()
    slits = msp.query("LWPOLYLINE[layer=='CUT']")
    assert len(slits) == len(cut["slit"]) and all(p.closed for p in slits)
    # whole slots keep their semicircular tips as bulges of +-1
    assert sum(sorted(abs(b) for (b,) in p.get_points("b")) == [0, 0, 1, 1] for p in slits) > len(slits) / 2
    assert len(msp.query("LWPOLYLINE[layer=='REMOVED']")) == 1
    outline = msp.query("LWPOLYLINE[layer=='OUTLINE']")[0]
    xy = np.array(outline.get_points("xy"))
    assert xy.min(axis=0) == pytest.approx([0.0, -5.0]) and xy.max(axis=0) == pytest.approx([48.0, 27.5])
    assert {t.dxf.text for t in msp.query("TEXT")} >= {"0", "1", "2"}


@pytest.mark.parametrize("kerf", [0.05, 0.12])
def test_kerf_shrinks_every_slit_by_its_offset(cut, kerf):
    base = build_cut_sheet(cut, SheetOptions(), _labels())
    off = build_cut_sheet(cut, SheetOptions(kerf_mm=kerf), _labels())
    e = kerf / 2
    assert len(off.slits) == len(base.slits)
    whole = 0
    for r0, r1 in zip(base.slits, off.slits):
        a0, a1 = ring_area(r0), ring_area(r1)
        if len(r0) == 4 and sorted(np.abs(r0[:, 2])) == [0, 0, 1, 1]:  # a whole slot: Steiner, A - P e + pi e^2
            length = np.linalg.norm(r0[1, :2] - r0[0, :2])
            assert a0 - a1 == pytest.approx((2 * length + np.pi * B) * e - np.pi * e * e, rel=1e-9)
            whole += 1
        else:  # a clipped piece: its inward offset as shapely makes it (its sides on a void move out instead)
            # the two constructions differ only where a tip meets a void, by O(e^2) there
            assert a1 == pytest.approx(_eroded_area(r0, e, base), abs=max(2e-4, 0.25 * e * e))
    assert whole > len(base.slits) / 2


def _eroded_area(ring, e, sheet):
    """Area of the piece eroded by e, its sides on a void (outside the sheet, the removed region) moved out by e."""
    x0, y0, x1, y1 = sheet.extent
    poly = Polygon(ring_points(ring, np.pi / 720)[:, :2])
    band = Polygon([(x0 - 1, y0 - 1), (x1 + 1, y0 - 1), (x1 + 1, y1 + 1), (x0 - 1, y1 + 1)]).difference(
        Polygon([(x0, y0), (x1, y0), (x1, y1), (x0, y1)])).union(Polygon([(12.5, 0.5), (23.5, 0.5), (23.5, 5.5),
                                                                          (12.5, 5.5)]))
    grown = poly.union(band.intersection(poly.buffer(2 * e, join_style="mitre")))
    return grown.buffer(-e, join_style="mitre").intersection(poly.buffer(e, join_style="mitre")).area


def test_a_kerf_that_would_remove_slits_is_refused(cut):
    with pytest.raises(CutSheetError, match=r"--kerf 0.3 .*allowed: 0 <= kerf < 0.3 mm"):
        build_cut_sheet(cut, SheetOptions(kerf_mm=0.3), _labels())
    with pytest.raises(CutSheetError, match="--kerf -1"):
        SheetOptions(kerf_mm=-1.0)


def test_exact_clip_of_a_slot_by_a_box():
    ring = slot_ring((0.0, 0.0), (10.0, 0.0), 0.15)
    a = 0.15
    assert ring_area(clip_box(ring, (0.0, -1.0, 20.0, 1.0))) == pytest.approx(2 * a * 10 + np.pi * a * a / 2)
    assert ring_area(clip_box(ring, (-1.0, 0.0, 20.0, 1.0))) == pytest.approx(a * 10 + np.pi * a * a / 2)
    assert len(clip_box(ring, (20.0, -1.0, 30.0, 1.0))) == 0


def test_centre_line_mode_cuts_each_slit_tip_to_tip(cut):
    sheet = build_cut_sheet(cut, SheetOptions(centre_line=True, kerf_mm=0.1), _labels())
    assert not sheet.slits and sheet.lines
    assert sheet.counts["centre_lines"] + sheet.counts["no_centre_line"] == len(cut["slit"])
    # the interior horizontal slit of row 0, column 0: tips at x = 1.5 -+ 0.15, less half the kerf
    want = np.array([[1.5 - 0.15 + 0.05, 3.0], [10.5 + 0.15 - 0.05, 3.0]])
    assert any(np.allclose(seg, want) for seg in sheet.lines)


def test_seam_flap_and_margins_leave_the_cells_alone(cut):
    plain = build_cut_sheet(cut, SheetOptions(), _labels())
    flap = build_cut_sheet(cut, SheetOptions(seam_mm=5.0, margin_mm=8.0), _labels())
    W = cut["width"]
    assert flap.extent == pytest.approx((0.0, -8.0, W + 5.0, cut["height"] + 8.0))
    inside = [r for r in flap.slits if r[:, 0].max() <= W + 1e-9]
    assert len(inside) == len(plain.slits)  # the cell grid's slits are the model's
    assert all(np.allclose(a, b) for a, b in zip(sorted(map(ring_area, inside)), sorted(map(ring_area, plain.slits))))
    on_flap = [r for r in flap.slits if r[:, 0].min() >= W - 1e-9]
    assert on_flap and len(on_flap) == flap.counts["seam_copies"]


def test_a_sheet_larger_than_the_bed_is_refused(cut):
    build_cut_sheet(cut, SheetOptions(bed_mm=(48.0, 22.5)), _labels())
    with pytest.raises(CutSheetError, match=r"--bed 40x30: the sheet is 48.0 x 22.5 mm .* does not fit"):
        build_cut_sheet(cut, SheetOptions(bed_mm=(40.0, 30.0)), _labels())
    with pytest.raises(CutSheetError, match="margins"):
        build_cut_sheet(cut, SheetOptions(margin_mm=10.0, bed_mm=(48.0, 30.0)), _labels())
    assert parse_bed("600x300") == (600.0, 300.0)
    with pytest.raises(CutSheetError, match="WIDTHxHEIGHT"):
        parse_bed("600")


def test_pdf_is_true_scale_on_its_paper_with_a_50_mm_scale_bar(tmp_path, cut):
    sheet = build_cut_sheet(cut, SheetOptions(margin_mm=5.0), _labels())
    assert write_pdf(sheet, tmp_path / "c.pdf", "a4") == 1
    boxes = re.findall(rb"/MediaBox \[ ?([\d. ]+)\]", (tmp_path / "c.pdf").read_bytes())
    assert [float(v) for v in boxes[0].split()] == pytest.approx([0, 0, 210 / MM_PER_INCH * 72, 297 / MM_PER_INCH * 72],
                                                                 abs=0.01)
    fig = page_figure(sheet, tiles(sheet.drawing_extent(), "a4")[0], "a4", "p")
    ax = fig.axes[0]
    (x0, _), (x1, _) = ax.transData.transform([(0.0, 0.0), (SCALE_BAR_MM, 0.0)])
    assert (x1 - x0) / fig.dpi * MM_PER_INCH == pytest.approx(50.0, rel=1e-9)  # 50 mm of sheet = 50 mm of paper
    bar = [ln for ln in ax.lines if ln.get_gid() == "scale-bar"]
    assert len(bar) == 1 and np.ptp(bar[0].get_xdata()) == SCALE_BAR_MM
    assert len([ln for ln in ax.lines if ln.get_gid() == "registration"]) == 8


def test_a_large_sheet_is_tiled_onto_letter_pages():
    windows = tiles((0.0, 0.0, 400.0, 300.0), "letter")
    assert len(windows) > 1
    w, h = windows[0][2] - windows[0][0], windows[0][3] - windows[0][1]
    assert max(w, h) <= max(PAPERS["letter"]) and min(w, h) <= min(PAPERS["letter"])
    assert min(x for x, *_ in windows) == 0.0 and max(b[2] for b in windows) >= 400.0


def test_cli_writes_each_format_and_refuses_bad_input(tmp_path, cut, capsys):
    d = tmp_path  # the fixture's folder: cut_pattern.svg (no summary: the folder's name labels it)
    for fmt in ("svg", "dxf", "pdf"):
        assert main(["export", str(d), "--format", fmt, "--out", str(d / f"o.{fmt}"), "--margin", "5"]) == 0
        assert (d / f"o.{fmt}").stat().st_size > 0
    root = ET.parse(d / "o.svg").getroot()
    assert {g.get("id") for g in root.findall("svg:g", NS)} == {"outline", "slits", "removed", "labels"}
    assert main(["export", str(d), "--format", "dxf", "--bed", "10x10"]) == 2
    assert main(["export", str(d), "--format", "dxf", "--kerf", "0.5"]) == 2
    assert main(["export", str(d / "nowhere"), "--format", "dxf"]) == 2
    assert main(["export", str(d), "--format", "svg", "--out", str(d / "cut_pattern.svg")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 4 and all(line.startswith("kirigami export: error: ") for line in err)
    with pytest.raises(SystemExit) as done:
        main(["export", "--help"])
    assert done.value.code == 0 and "--kerf 0.1 --bed 600x300" in capsys.readouterr().out
