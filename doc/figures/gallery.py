# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Runs every scene in full, measures it, and writes doc/gallery.md with the pictures.

    PYTHONPATH=python /usr/bin/python3 doc/figures/gallery.py      (or: make gallery; about 10 minutes on 2 cores)

The page is a loop: the section of every scene registered in meso_luciani.scenes that has
one (each written by its own module there), then the studies' sections.  Each scene's last
frame goes to examples/<scene>/<scene>.png, its one copy (its README shows it, and the gallery
links to it).  The verdict lines are computed from the measured numbers, so they stay true
when the scenes change.
"""

import os
import pathlib
import tempfile

from meso_luciani import claims, scenes, studies

ROOT = pathlib.Path(__file__).resolve().parents[2]

# The studies' sections, after the scenes', in order.  The long studies (5-45 minutes each)
# give theirs from their committed CSVs; their own commands rerun them.  force-chains reruns
# (20 s).
STUDIES = ["behaviour-map", "silo-3d", "silo-arches", "repose", "force-chains", "moist-frictional", "drum",
           "segregation", "paste-folds", "avalanches", "subpiles",
           "material-map",
           "fluid-properties", "kelvin-helmholtz", "mixing-layer", "flow-numbers", "von-karman",
           "jet-into-medium"]


def main():
    # The page's scenes run in build/lmp-meso (its commands say so), and so do the studies it
    # runs again (meso_luciani.studies.lammps reads the target).
    os.environ.setdefault("MESO_LUCIANI_TARGET", "debian")
    figures = ROOT / "doc" / "figures" / "gallery"
    figures.mkdir(parents=True, exist_ok=True)
    out = ["# Gallery", "",
           "Every scene below is an input script in `examples/`, run in full by",
           "`PYTHONPATH=python /usr/bin/python3 doc/figures/gallery.py` (`make gallery`), which also",
           "wrote this page: the numbers and the verdicts come from that run.  The granular and",
           "paste scenes run their parameter sets side by side in lanes that do not interact "
           "([examples/lanes/in.lanes](../examples/lanes/in.lanes));",
           "their grains are coloured by elastic contacts (`compute meso/contacts`): blue none,",
           "orange 3, red 6 or more.  The short versions of the same scripts are the trend tests",
           "of `unittest/python/test_scene_trends.py`.", "",
           "Observables (`meso_luciani.granular.lane_observables`): *aspect* = height / base width",
           "of the heap (`heap_shape`), *slope* = rise over run of its flanks (`pile_slope`),",
           "*contacts* and *links* = mean elastic contacts and viscous links per grain.", ""]
    with tempfile.TemporaryDirectory() as tmp:
        out += scenes.gallery_sections(tmp, figures)
    for name in STUDIES:
        out += studies.module(name).gallery_section() + [""]
    # the claims table reads the sections above
    out += claims.table("\n".join(out))[0] + [""]
    out += ["## Where this differs from the paper", "",
            "* The model has no tangential friction: heaps stand on the ground's roughness, the",
            "  packing and the ambient damping (`fix viscous`).  Each scene states all three.",
            "* fluid-to-granular keeps the contact damping ratio (Z grows with sqrt(K)): with one",
            "  small Z for every K its stiffest lane bounces instead of piling (its section).",
            "* What sets a pile's angle is measured in repose: in 2d the size mix above all (a",
            '  monodisperse pile crystallises and stands on its facets), then ambient viscosity and viscous',
            '  links, and K at a fixed damping ratio does not; in 3d the ambient viscosity.  The paper gives',
            '  the angle to "the material" without saying which parameter it is.',
            "* material-map: at a fixed damping ratio there is no fluid zone at low K over the paper's K",
            '  range, and granular cells reach down to the lowest K; creamy cells appear as Rs grows, at',
            "  high K.  Each claim of the paper's Figure 13 is checked there, with the numbers.",
            "* Dry frictionless 3d piles spread almost flat (repose), lower than the literature's 5.7",
            '  degrees for frictionless spheres on a rough base.',
            "* Shaken grains (section 4.4): a large intruder rises in LAMMPS's frictional grains and",
            "  not in the model's within 150 cycles (segregation).  Frictional grains with Luciani's",
            "  thresholds are LAMMPS's granular style overlaid with this one (moist-frictional).",
            "* No arch clogs a silo of the model's frictionless grains, down to an orifice of 2",
            "  grain diameters; LAMMPS's frictional grains clog up to 3 (silo-arches).  The claims",
            "  table above gives every claim's verdict.",
            ""]
    (ROOT / "doc" / "gallery.md").write_text("\n".join(out))
    print("wrote doc/gallery.md")


if __name__ == "__main__":
    main()
