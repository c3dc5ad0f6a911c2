# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Each named material (meso_luciani.presets) does what its name says when a blob of it is
dropped on the floor: examples/drop-a-blob's short run (2d, radius 5: 90 grains, 40 time
units, about 1-4 s each).  The criteria are the materials' everyday behaviour, in the
measurements of presets.shape; each docstring says which other preset fails it."""

import pytest

from conftest import measurement

from meso_luciani import presets, scenes
from meso_luciani.timestep import safe_timestep
from meso_luciani.scenes.drop_a_blob import drop, landing_and_end

pytestmark = measurement
DIAMETER = 10.0          # the short blob's, in De


@pytest.fixture(scope="module")
def dropped(tmp_path_factory):
    """{preset: its shapes over the short run}, each run once for the module."""
    runs = {}

    def get(name):
        if name not in runs:
            work = tmp_path_factory.mktemp(name)
            _, get.timestep[name], runs[name] = drop(name, work,
                                                     *scenes.short_variables("drop-a-blob"))
        return runs[name]
    get.timestep = {}
    return get


def test_every_preset_is_a_file_with_the_law_and_a_description():
    """The presets the explorer and the scene offer are the files there are, each with the
    law's numbers (De > 0, Dv = 0 exactly when Z = 0) and a comment saying what it does."""
    files = sorted(p.stem for p in presets.folder().glob("*.in"))
    assert files == sorted(presets.NAMES)
    for name in presets.NAMES:
        p = presets.load(name)
        assert p["De"] > 0 and p["K"] > 0 and (p["Z"] == 0) == (p["Dv"] == 0), (name, p)
        assert name.replace("_", " ") in p["what"] and len(p["what"]) > 60, (name, p["what"])
    with pytest.raises(KeyError, match="the presets are gas"):
        presets.load("jelly")


def test_the_scene_takes_the_time_step_the_explorer_advises(dropped):
    """The scene computes its step in LAMMPS variables; meso_luciani.timestep.safe_timestep,
    which the explorer uses, computes it in Python: they agree for every preset (a paste's is
    set by its viscous links, a fluid's by the floor).  Fails when either formula changes."""
    for name in presets.NAMES:
        dropped(name)
        p = presets.load(name)
        K_floor, _, Z_floor, _ = presets.floor_law(p)
        expected = safe_timestep(p["K"], p["Z"], p["De"], p["Dv"], dim=2,
                                 ground=(K_floor, Z_floor))
        assert dropped.timestep[name] == pytest.approx(expected, rel=1e-6), name


def test_a_gas_scatters_and_keeps_flying(dropped):
    """gas: after 40 time units many grains have no other within 1.5 De (> 0.4; measured
    0.64-0.71) and they still fly (kinetic energy per grain > 1, a fifth of the fall's;
    measured 4).  Fails for dry sand, whose splash comes back together and to rest (0.0 alone,
    KE 0.004)."""
    end = dropped("gas")[-1][1]
    assert end["alone"] > 0.4 and end["ke"] > 1.0, end


def test_a_runny_fluid_spreads_into_a_thin_puddle(dropped):
    """runny fluid: it ends less than 2 grains deep (measured 1.6) and more than six of its
    diameters wide (measured 74.5 of the box's 80).  Fails for honey, still 2.8-3.1 deep and
    38-39 wide at the end."""
    end = dropped("runny_fluid")[-1][1]
    assert end["height"] < 2.0 and end["width"] > 6 * DIAMETER, end


def test_honey_spreads_as_one_liquid_more_slowly_than_the_runny_fluid(dropped):
    """honey: ten time units in, it is less than 0.7 of the runny fluid's width (measured 25 vs
    42), it flattens to a layer (end height < 3.5 against the blob's 10; measured 2.8-3.1) and
    no grain leaves it (alone < 0.05 in every frame; measured 0).  Fails for the runny fluid
    itself (the same width) and for dry sand (its splash: 0.22-0.28 alone)."""
    honey, runny = dropped("honey"), dropped("runny_fluid")
    at = next(k for k, (t, _) in enumerate(honey) if t >= 10.0)
    assert honey[at][1]["width"] < 0.7 * runny[at][1]["width"], (honey[at], runny[at])
    assert honey[-1][1]["height"] < 3.5, honey[-1]
    assert max(shape["alone"] for _, shape in honey) < 0.05, honey


def test_dry_sand_splashes_then_comes_to_rest(dropped):
    """dry sand: landing throws grains apart (alone > 0.15 in the first 7 time units; measured
    0.22-0.28: no cohesion holds them) and the grains then come to rest (KE per grain < 0.02;
    measured 0.0004-0.004).  Fails for honey and moist sand (no grain leaves them) and for the
    gas (KE 4).  The heap it leaves is low (2.5-2.9 high, 39 wide): the model's grains have no
    friction between them, only the floor's roughness (doc/gallery.md, repose)."""
    sand = dropped("dry_sand")
    splash = max(shape["alone"] for t, shape in sand if t <= 7.0)
    end = sand[-1][1]
    assert splash > 0.15 and end["ke"] < 0.02, (splash, end)


def test_moist_sand_sticks_into_a_heap_higher_than_dry_sand(dropped):
    """moist sand: it stays in one piece (alone < 0.05 in every frame; measured 0), comes to
    rest (KE < 0.02) and its heap is more than 1.5 times as high as dry sand's (measured 4.9-5.1
    vs 2.5-2.9).  Fails for dry sand (its splash, its low heap)."""
    moist, dry = dropped("moist_sand"), dropped("dry_sand")
    assert max(shape["alone"] for _, shape in moist) < 0.05, moist
    assert moist[-1][1]["ke"] < 0.02, moist[-1]
    assert moist[-1][1]["height"] > 1.5 * dry[-1][1]["height"], (moist[-1], dry[-1])


def test_toothpaste_keeps_its_shape_on_landing_then_sags(dropped):
    """toothpaste: landed, it stands above 0.8 of its diameter (measured 11.1 for 10: a blob,
    not a heap) and then sags, losing more than 1 of height by the end (measured 1.5), more
    than twice what the dough loses (0.4).  Fails for moist sand (a heap of 5) and for the
    dough (it does not sag)."""
    paste, dough = dropped("toothpaste"), dropped("dough")
    landed, end = landing_and_end(paste)
    sag = landed["height"] - end["height"]
    dough_landed, dough_end = landing_and_end(dough)
    dough_sag = dough_landed["height"] - dough_end["height"]
    assert landed["height"] > 0.8 * DIAMETER and sag > 1.0, (landed, end)
    assert sag > 2 * dough_sag, (sag, dough_sag)


def test_dough_holds_its_shape(dropped):
    """dough: from landing to the end it loses less than 6% of its height (measured 3.7%) and
    widens by less than 6% (measured 3.7%), in one piece (alone < 0.05).  Fails for toothpaste
    (13% of its height, 13% wider) and for anything that flows."""
    landed, end = landing_and_end(dropped("dough"))
    assert end["height"] > 0.94 * landed["height"], (landed, end)
    assert end["width"] < 1.06 * landed["width"] and end["alone"] < 0.05, (landed, end)
