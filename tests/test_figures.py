"""The book's figures stay sharp on a laptop screen: every PNG of an executed chapter (cell
outputs and the frames of the sliders, kept in the widget state) is at least 600 px wide and,
where matplotlib recorded its resolution (the PNG ``pHYs`` chunk), at least 100 dpi.

The chapters are stored without their figures (tools/store_chapters.py): the check runs on the
notebooks the book build executed (``_build/jupyter_execute``, tests/test_book.py) through
`blurred_figures`; here, its PNG reader is checked.
"""
import base64
import struct

MIN_WIDTH = 600   # [px]
MIN_DPI = 100     # [dots per inch]


def png_size_and_dpi(data: bytes):
    """(width [px], dpi or None) from the IHDR and pHYs chunks of a PNG."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    width, dpi, pos = None, None, 8
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            width = struct.unpack(">I", body[:4])[0]
        elif kind == b"pHYs" and body[8] == 1:          # unit: pixels per metre
            dpi = struct.unpack(">I", body[:4])[0] * 0.0254
        elif kind == b"IDAT":
            break
        pos += 12 + n
    return width, dpi


def pngs(nb):
    for k, cell in enumerate(nb["cells"]):
        for out in cell.get("outputs", []):
            if "image/png" in out.get("data", {}):
                yield f"cell {k}", base64.b64decode(out["data"]["image/png"])
    state = nb.get("metadata", {}).get("widgets", {}).get(
        "application/vnd.jupyter.widget-state+json", {}).get("state", {})
    for model_id, model in state.items():
        if model.get("model_name") == "ImageModel":
            for buf in model.get("buffers", []):
                yield f"slider frame {model_id[:8]}", base64.b64decode(buf["data"])


def blurred_figures(nb) -> list[str]:
    """The PNGs of a notebook under `MIN_WIDTH` or `MIN_DPI`."""
    bad = []
    for where, data in pngs(nb):
        width, dpi = png_size_and_dpi(data)
        if width < MIN_WIDTH or (dpi is not None and dpi < MIN_DPI - 0.5):
            bad.append(f"{where}: {width} px wide, {dpi and round(dpi)} dpi")
    return bad


def test_png_reader_on_a_small_figure():
    import io
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(2, 1))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=80)
    plt.close(fig)
    width, dpi = png_size_and_dpi(buf.getvalue())
    assert width == 160 and round(dpi) == 80
    image = {"image/png": base64.b64encode(buf.getvalue()).decode()}
    nb = {"cells": [{"cell_type": "code", "outputs": [{"data": image}]}]}
    assert blurred_figures(nb) == ["cell 0: 160 px wide, 80 dpi"]
