# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The shipped scenes: every folder of examples/, registered once.

    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.scenes            # the list
    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.scenes inputs     # every input script

A scene is an examples/<name>/ folder: its input scripts, its README and what its runs leave
there (logs, pictures, a study's CSVs).  Its entry here is what the rest reads: the gallery
(doc/figures/gallery.py) writes the sections of the scenes with a module, in this order;
examples/make-logs.sh logs every input listed; the short trend tests
(unittest/python/test_scene_trends.py) run a scene with its `short` variables; and
test_package_layout.py fails for a folder or an input that is not registered.
"""

import collections
import importlib

from .. import studies

# The variables of a scene's short mode: its trend tests' runs (seconds, not minutes).
SHORT = {"short": "1", "image": "no"}

Scene = collections.namedtuple("Scene", "module paper what inputs short")


def scene(module, paper, what, inputs=None, short=SHORT):
    """An entry: `module` (in this package) writes its gallery section (None: no section);
    `inputs` are its input scripts (default in.<name>); `short` the variables of its short
    mode (None: it has none)."""
    return Scene(module, paper, what, inputs, short)


# name (the examples/ folder): the scenes with a gallery section first, in the page's order
REGISTRY = {
    "granular-pile": scene(
        "granular_pile", "section 5.1.2 (piles, avalanches, heterogeneous inner constraints)",
        "Two sizes of dry grains (IP1) from a jet build a pile on a rough ground."),
    "granular-column": scene(
        "granular_column", "the classic granular column collapse (section 5.1.2's collapses)",
        "Dry columns (IP1) 8 grains wide and 4 to 32 high collapse on a rough ground."),
    "fluid-to-granular": scene(
        "fluid_to_granular", "section 5.1.5, Figures 8-9 (fluid spreading to granular piling)",
        "IP3 columns (De = Dv) collapse; K rises lane by lane, Z with sqrt(K) (same damping "
        "ratio)."),
    "dry-to-moist": scene(
        "dry_to_moist", "section 5.1.3, Figure 6 (dry to moist granular matter)",
        "The pour of granular-pile in four lanes: K falls from 3000 to 100 while Z rises from 0 "
        "to 3."),
    "granular-to-creamy": scene(
        "granular_to_creamy", "section 5.1.7, Figure 12 (granular to creamy)",
        "Columns at granular K and Z; Rs = Dv/De rises from 1 to 4."),
    "paste-on-ground": scene(
        "paste_on_ground", "section 5.1.6, Figure 11 (pastes: twist-and-turn oozing, folds)",
        "An IP5 paste (Rs = 4, K = 3000, Z = 30) extruded from a nozzle onto the ground."),
    "gas-jets": scene("gas_jets", "section 5.1.1, Figure 4", "two colliding jets of gas (IP1)"),
    "kelvin-helmholtz": scene(
        "kelvin_helmholtz", "section 5.1.4, Figure 7 top",
        "a shear layer, periodic and between opposite jets, for IP1, IP4 and IP2",
        inputs=("in.kelvin-helmholtz", "in.kelvin-helmholtz-jets",
                "in.kelvin-helmholtz-linear")),
    "von-karman": scene("von_karman", "section 5.1.4, Figure 7 bottom",
                        "an IP4 stream past a disk"),
    "jet-into-medium": scene("jet_into_medium", "section 5.1.4, Figure 7 bottom",
                             "a jet into a resting IP4 medium"),
    "viscometer": scene("viscometer", "a tool", "plane Couette flow: the effective viscosity"),
    "solid-impact": scene("solid_impact", "section 4.1", "two bonded blocks, one brittle, fall"),
    "melting": scene("melting", "matter state changes",
                     "a bonded block melts to a fluid, then a paste"),
    "evaporation": scene("evaporation", "the gas-fluid boundary", "a heated puddle boils"),
    "drop-a-blob": scene("drop_a_blob", "the animator's template",
                         "a blob of a named material (meso_luciani.presets) falls on the floor"),
    # the scenes without a section of their own (a study's section, or none)
    "avalanches": scene(None, "section 4.3", "a slowly fed heap (the avalanches study)",
                        short=None),
    "behaviour-map": scene(None, "section 5.1.8, Figure 13",
                           "the behaviour map's cells (the behaviour-map study)"),
    "channel": scene(None, "", "a driven 2d channel for the flow scenes and studies",
                     short=None),
    "drum": scene(None, "", "a rotating drum whose wall of atoms fix move turns (the drum "
                  "study)"),
    "demo": scene(None, "", "a 2d granular collapse (IP1): the README's first picture",
                  short=None),
    "fluid-properties": scene(None, "", "viscosity, equation of state and sound speed "
                              "(the fluid-properties study)", short=None),
    "ground-rest": scene(None, "", "a grain in a dimple of the virtual ground", short=None),
    "ground-slide": scene(None, "", "friction that emerges from the ground's coarseness",
                          short=None),
    "lanes": scene(None, "", "the lanes template the granular scenes include"),
    "lj-linearised": scene(None, "Figure 1(b)", "the linearised Lennard-Jones law",
                           short=None),
    "material-map": scene(None, "section 5.1.8", "the behaviour map at a fixed damping ratio "
                          "(the material-map study)", inputs=("in.compression",), short=None),
    "moist-frictional": scene(None, "beyond the paper", "frictional grains with viscous links "
                              "beyond contact (the moist-frictional study)"),
    "segregation": scene(None, "section 4.4", "a large intruder in a shaken container (the "
                         "segregation study)"),
    "quickstart-3d": scene(None, "", "a 3d pour on the ground: the README's shortest input",
                           short=None),
    "repose": scene(None, "section 5.1.2", "the angle of a poured pile (the repose study)",
                    short=None),
    "silo-3d": scene(None, "", "a 3D silo beside gran/hooke/history (the silo-3d study)",
                     short=None),
}


def get(name):
    """The entry of the scene `name`."""
    if name not in REGISTRY:
        raise KeyError(f"meso_luciani.scenes: no scene '{name}'; the scenes are "
                       f"{', '.join(REGISTRY)}")
    return REGISTRY[name]


def inputs(name=None):
    """The input scripts of the scene `name` (default: of every scene), as paths."""
    names = [name] if name else list(REGISTRY)
    return [studies.scene_folder(n) / script for n in names
            for script in (get(n).inputs or (f"in.{n}",))]


def short_variables(name):
    """-var NAME VALUE arguments of the scene's short mode."""
    short = get(name).short
    if short is None:
        raise ValueError(f"meso_luciani.scenes: {name} has no short mode")
    return [word for key, value in short.items() for word in ("-var", key, str(value))]


def module(name):
    """The module that writes the scene's gallery section, imported; None if it has none."""
    entry = get(name)
    return importlib.import_module(f"{__name__}.{entry.module}") if entry.module else None


def gallery_sections(tmp, figures):
    """Every registered scene's gallery section, in order: run in full in the scratch folder
    `tmp`, figures written to `figures`."""
    lines = []
    for name in REGISTRY:
        section = module(name)
        if section:
            lines += section.gallery_section(tmp, figures)
    return lines
