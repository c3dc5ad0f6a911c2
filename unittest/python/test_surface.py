# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""meso_luciani.surface on a fresh 3d drop (moist sand, a ball of 386 grains slumping onto the
floor, 17 frames one time unit apart, about 1 s), and the Blender script that renders it
(python/meso_luciani/blender/render.py, Debian's Blender 3.4, which the set-up installs)."""

import pathlib
import shutil
import subprocess

import numpy as np
import pytest

from conftest import version_independent

from meso_luciani import surface
from meso_luciani.blender import script as blender_script
from meso_luciani.readers import read_dump
from meso_luciani.scenes.common import run_example

pytestmark = version_independent
DROP = ("-var", "preset", "moist_sand", "-var", "dim", "3", "-var", "radius", "4", "-var",
        "time", "16", "-var", "dump_count", "16", "-var", "image", "no")


@pytest.fixture(scope="module")
def drop(tmp_path_factory):
    work = tmp_path_factory.mktemp("drop")
    run_example("drop-a-blob", work, *DROP)
    return work / "drop-a-blob.dump"


def sequence(dump, out, **options):
    written = surface.surfaces(dump, out, **options)
    volumes = np.array([surface.enclosed_volume(v, f) for _, v, f, _ in written])
    vertices = np.array([len(v) for _, v, _, _ in written])
    return written, volumes, vertices


def test_each_frame_is_one_closed_surface_holding_the_particles_volume(drop, tmp_path):
    """Every frame's mesh is watertight (each edge in exactly two triangles) and encloses the
    particles' own volume, N De^3 / sqrt(2) at close packing, within 10% (measured -7% to +3%).
    Fails for a level at 0.8 of the close-packed density, where the surface breaks into pieces
    and the volume falls to almost nothing as the heap loosens."""
    written, volumes, _ = sequence(drop, tmp_path)
    grains = len(read_dump(drop)[written[0][0]]["x"])
    assert len(written) == 17
    assert all(surface.open_edges(f) == 0 for _, _, f, _ in written)
    assert np.all(np.abs(volumes / (grains / np.sqrt(2)) - 1) < 0.10), volumes


def test_the_surface_does_not_pop_from_frame_to_frame(drop, tmp_path):
    """From one frame to the next (one time unit, the slump included) the enclosed volume and
    the vertex count change by less than 8% (measured 4.5% and 2.5%): the grid is fixed in
    space, and the smoothing (0.6 De) is wider than a grain's step.  Fails for a smoothing of
    0.25 De, a surface of beads whose vertex count jumps by 20%."""
    _, volumes, vertices = sequence(drop, tmp_path)
    assert np.max(np.abs(np.diff(volumes)) / volumes[:-1]) < 0.08, volumes
    assert np.max(np.abs(np.diff(vertices)) / vertices[:-1]) < 0.08, vertices


def test_the_files_hold_the_meshes_and_the_floor_spans_the_box(drop, tmp_path):
    """The .obj and .ply files read back as the meshes written; floor.obj is two triangles at
    y = 0 over the box's x and z (24 x 24)."""
    for fmt in ("obj", "ply"):
        step, vertices, faces, path = surface.surfaces(drop, tmp_path / fmt, fmt=fmt,
                                                       every=100)[0]
        lines = path.read_text().splitlines()
        if fmt == "obj":
            v = np.array([[float(w) for w in line.split()[1:]] for line in lines
                          if line.startswith("v ")])
            f = np.array([[int(w) - 1 for w in line.split()[1:]] for line in lines
                          if line.startswith("f ")])
        else:
            start = lines.index("end_header") + 1
            v = np.array([[float(w) for w in line.split()] for line in
                          lines[start:start + len(vertices)]])
            f = np.array([[int(w) for w in line.split()[1:]] for line in
                          lines[start + len(vertices):]])
        assert np.allclose(v, vertices, atol=1e-4) and np.array_equal(f, faces), fmt
    floor = (tmp_path / "obj" / "floor.obj").read_text().splitlines()
    corners = np.array([[float(w) for w in line.split()[1:]] for line in floor
                        if line.startswith("v ")])
    assert sum(line.startswith("f ") for line in floor) == 2
    assert np.all(corners[:, 1] == 0.0) and np.ptp(corners[:, 0]) == np.ptp(corners[:, 2]) == 24


def test_a_2d_dump_is_refused_with_what_to_do(tmp_path):
    """A 2d scene has one layer in z: no volume to mesh, and the message says so."""
    run_example("drop-a-blob", tmp_path, "-var", "short", "1", "-var", "image", "no")
    with pytest.raises(ValueError, match="a 2d dump .* -var dim 3"):
        surface.surfaces(tmp_path / "drop-a-blob.dump", tmp_path / "out")


# -- Blender ----------------------------------------------------------------------------

def render(out, *what):
    """Blender, headless, on the script: a front view, orthographic, 20 wide, centred at
    (12, 5, 12), 320 x 180, no world behind (alpha)."""
    blender = shutil.which("blender")
    assert blender, "Blender is missing: the set-up (cmake/setup-debian.sh) installs it"
    done = subprocess.run([blender, "-b", "--factory-startup", "--python", str(blender_script()),
                           "--", *what, "--out", str(out), "--size", "320", "180",
                           "--samples", "4", "--camera", "front", "--look-at", "12", "5", "12",
                           "--ortho-scale", "20", "--transparent"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0 and pathlib.Path(out).is_file(), done.stdout[-2000:] + \
        done.stderr[-2000:]
    from PIL import Image
    alpha = np.asarray(Image.open(out).convert("RGBA"))[:, :, 3] > 127
    rows, columns = np.nonzero(alpha)
    return columns.min(), columns.max() + 1, rows.min(), rows.max() + 1


def projected(x, y, grow):
    """The pixel box the particles' front view covers, grown by `grow` (length units): 16
    pixels a unit (320 for 20), the image centre at x 12, y 5, rows down."""
    scale = 320 / 20.0
    return (160 + (x.min() - grow - 12) * scale, 160 + (x.max() + grow - 12) * scale,
            90 - (y.max() + grow - 5) * scale, 90 - (y.min() - grow - 5) * scale)


def test_blender_draws_the_particles_where_they_are(drop, tmp_path):
    """The last frame as instanced spheres of diameter De: the picture's silhouette is the
    particles' extent grown by De/2, to 1.5 pixels (a pixel is 1/16 De).  Fails for a camera
    or a coordinate turn that is wrong (y up in LAMMPS is z up in Blender), or for spheres
    of another size."""
    last = read_dump(drop)
    f = last[max(last)]
    box = render(tmp_path / "balls.png", "--particles", str(drop))
    expected = projected(f["x"], f["y"], 0.5)
    assert np.allclose(box, expected, atol=1.5), (box, expected)


def test_blender_draws_the_surface_around_the_particles(drop, tmp_path):
    """The last frame's surface (meso_luciani.surface): each side of its silhouette lies within
    1 De (16 pixels) of the particles' extent grown by De/2, the balls' silhouette (measured:
    within 0.5 De; a lone grain at the edge of the heap is below the level and left out, the
    smoothing reaches beyond the dense ones).  Fails for a mesh placed or turned wrong (a y-up
    file read as z-up moves it by the heap's height), or a surface of another size."""
    last = read_dump(drop)
    step = max(last)
    written = surface.surfaces(drop, tmp_path, every=1, floor=None)
    path = [p for s, _, _, p in written if s == step][0]
    box = render(tmp_path / "surface.png", "--mesh", str(path))
    expected = projected(last[step]["x"], last[step]["y"], 0.5)
    assert np.allclose(box, expected, atol=16), (box, expected)


@pytest.mark.parametrize("what,expected", [
    (("--mesh", "/nonexistent/surface.*.obj"), "render.py: no mesh matches"),
    (("--particles", "NOT_A_DUMP"), "not a LAMMPS text dump"),
    (("--particles", "NOT_A_DUMP", "--size", "0", "10"), "--size takes two whole numbers from 1")])
def test_blender_refuses_what_it_cannot_draw_with_a_message(tmp_path, what, expected):
    """render.py on no mesh, a file that is not a dump, or a picture of no size: Blender exits
    with status 1 and the script's message, and writes no picture."""
    (tmp_path / "NOT_A_DUMP").write_text("hello\n")
    what = [str(tmp_path / w) if w == "NOT_A_DUMP" else w for w in what]
    done = subprocess.run(["blender", "-b", "--factory-startup", "--python",
                           str(blender_script()), "--", *what, "--out",
                           str(tmp_path / "x.png")], capture_output=True, text=True, timeout=120)
    assert done.returncode != 0 and expected in done.stdout + done.stderr, done.stdout[-1500:]
    assert not (tmp_path / "x.png").exists()
