# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""A recording's frame, drawn as the page draws its canvas (static/explorer.js, draw()): the
same framing, colours and sizes, at any height (720 rows for a recording).  The browser test
compares a recorded frame with a screenshot of the canvas, so the two drawings cannot drift
apart unseen."""

import numpy as np

CANVAS = (960, 400)                # the page's canvas (static/index.html)
RECORDING_HEIGHT = 720             # 720p: the canvas scaled by 1.8
TYPE_COLOURS = ["#888888", "#4169e1", "#ffa500", "#2e8b57", "#c71585"]
GROUND = "#8b5a2b"
SUPERSAMPLE = 2                    # drawn larger, then averaged down: edges smoothed as a canvas's


def colours(kind, values):
    """(N, 3) RGB of explorer.js colourOf(): by type from its table, else a ramp from blue to
    red over [0, top], top the fastest particle's speed or 6 contacts."""
    values = np.asarray(values, float)
    if kind == "type":
        table = np.array([[int(c[k:k + 2], 16) for k in (1, 3, 5)] for c in TYPE_COLOURS])
        return table[np.round(values).astype(int) % len(table)]
    top = max(1e-9, values.max(initial=0.0)) if kind == "speed" else 6.0
    t = np.clip(values / top, 0.0, 1.0)
    # JavaScript's Math.round rounds halves up
    return np.floor(np.column_stack([40 + 215 * t, 90 + 80 * (1 - np.abs(2 * t - 1)),
                                     220 * (1 - t)]) + 0.5).astype(int)


def draw(x, y, values, kind, box, De, ground, height=RECORDING_HEIGHT):
    """A PIL image of the frame, CANVAS scaled to `height` rows."""
    from PIL import Image, ImageDraw
    zoom = height / CANVAS[1] * SUPERSAMPLE
    W, H = int(round(CANVAS[0] * zoom)), int(round(CANVAS[1] * zoom))
    Lx, Ly = box
    scale = min(CANVAS[0] / Lx, CANVAS[1] / Ly) * zoom     # pixels per length unit
    image = Image.new("RGB", (W, H), "white")
    pen = ImageDraw.Draw(image)
    if ground:
        band = max(2 * zoom, 0.25 * scale)
        pen.rectangle([0, H - band, Lx * scale, H], fill=GROUND)
    radius = max(zoom, 0.5 * De * scale)
    for (cx, cy), colour in zip(np.column_stack([np.asarray(x) * scale,
                                                 H - np.asarray(y) * scale]),
                                colours(kind, values)):
        pen.ellipse([cx - radius, cy - radius, cx + radius, cy + radius], fill=tuple(colour))
    return image.reduce(SUPERSAMPLE)       # the mean of each SUPERSAMPLE square: fast
