# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The drum and segregation studies' key facts on fresh runs, one seed each: the sign and rough
size of each effect, not the committed numbers (python/meso_luciani/studies/drum.py and
segregation.py measure them over seeds, doc/gallery.md gives them)."""

import tempfile

import pytest

from conftest import measurement

from meso_luciani.studies import drum, lammps, segregation

pytestmark = measurement


@pytest.fixture(scope="module")
def launcher():
    return lammps()


def drum_angle(launcher, style, mu, spacing=drum.BASE["spacing"]):
    command, env = launcher
    with tempfile.TemporaryDirectory() as tmp:
        frames, printed = drum.run_drum(command, env, style, mu, drum.BASE["froude"], spacing,
                                        drum.SEEDS[0], tmp)
    return drum.measure(frames, printed)[0]


def test_the_drum_turns_the_model_like_frictionless_grains_and_friction_steeper(launcher):
    """At Fr 0.01 on a wall of atoms 1 apart (the study: meso 13.6 +- 0.8 deg, frictionless
    granular 13.7 +- 1.6, friction 0.5 27.2 +- 3.0; one seed differs from another by up to 1.3
    deg): the meso bed's surface angle within 3 deg of LAMMPS's frictionless granular bed's,
    and friction 0.5 steeper than both by more than 8 deg.  Fails when the meso bed slips on
    its wall (a wall of atoms 0.25 apart: the bed stands at about 2 deg), or when friction does
    not reach the granular style (mu 0)."""
    meso = drum_angle(launcher, "meso", 0.0)
    smooth = drum_angle(launcher, "granular", 0.0)
    rough = drum_angle(launcher, "granular", 0.5)
    assert abs(meso - smooth) < 3.0, (meso, smooth)
    assert rough - max(meso, smooth) > 8.0, (meso, smooth, rough)


def test_a_shaken_intruder_rises_in_frictional_grains_not_in_the_model(launcher):
    """At a peak acceleration of 1.5 g over 150 cycles (the study: the intruder rises 0.9 +-
    0.8 d in the model, 4.7 +- 1.8 d in gran/hooke/history with friction 0.5): the frictional
    rise beats the model's by more than 2 grain diameters, and the model's stays under 2.
    Fails when the frictional scene loses its friction (in.segregation -var mu 0: its
    intruder then rises as little as the model's)."""
    command, env = launcher
    rise = {style: segregation.one_run((style, 1.5, segregation.SEEDS[0]), command, env)["rise"]
            for style in ("meso", "gran")}
    assert rise["gran"] - rise["meso"] > 2.0, rise
    assert rise["meso"] < 2.0, rise


def test_an_arch_clogs_a_small_orifice_in_frictional_grains_not_in_the_model():
    """A silo orifice of 2 mean grain diameters, the study's first seed (the silo-arches
    study: frictional grains clog 4 of 4 runs at 2, 2.5 and 3 d, the model's 0 of 4 at every
    orifice): the frictional grains (gran/hooke/history, friction 0.5) clog, fewer than 3
    grains passing in the run's last 30 time units, under an arch of 3 grains or more, while
    the model's grains keep passing.  Fails when friction does not reach the gran pair: the
    same run in gran/hooke without friction keeps passing (32 grains in its last 30 time
    units, arches.csv)."""
    from meso_luciani.studies import silo_arches
    runs = {model: silo_arches.one_run((model, 2.0, silo_arches.SEEDS[0]))
            for model in ("meso_grains", "gran")}
    assert runs["gran"]["clogged"] and runs["gran"]["arch"] >= 3, runs
    assert not runs["meso_grains"]["clogged"], runs
