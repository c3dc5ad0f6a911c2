# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The studies: long measurements of the model over many runs and seeds, each one module.

    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies            # the list
    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies repose     # run one
    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies repose --from-csv

A study reads its scene's inputs in examples/<scene>/ (examples_dir(): the checkout's, or the
installed copy), writes its CSVs and pictures there, and its section of doc/gallery.md where
the checkout has one.  Every study launches the LAMMPS that lammps() chooses.
"""

import importlib
import os
import pathlib

from .. import examples_dir, plugin_path

# name on the command line: (module, the examples/ folder it measures, what it measures)
REGISTRY = {
    "repose": ("repose", "repose", "what sets the angle of a poured pile"),
    "force-chains": ("force_chains", "repose", "contact forces of a pile at rest"),
    "avalanches": ("avalanches", "avalanches", "the surface flow of a fed heap, in bursts or not"),
    "material-map": ("material_map", "material-map", "the (K, Rs, Z) cells and what each matter is"),
    "fluid-properties": ("fluid_properties", "fluid-properties",
                         "viscosity, equation of state and sound speed of the fluid laws"),
    "flow-numbers": ("flow_numbers", "fluid-properties", "Re and Ma of every flow scene"),
    "kelvin-helmholtz": ("kelvin_helmholtz", "kelvin-helmholtz",
                         "shear-layer growth against Orr-Sommerfeld, and the IP2 question"),
    "mixing-layer": ("mixing_layer", "kelvin-helmholtz",
                     "whether fluids, gases and grains form a mixing layer when sheared"),
    "von-karman": ("von_karman", "von-karman", "the Strouhal number against Re"),
    "jet-into-medium": ("jet_into_medium", "jet-into-medium",
                        "a jet's spreading against the plane-jet similarity laws"),
    "behaviour-map": ("behaviour_map", "behaviour-map", "the paper's Figure 13, classified"),
    "silo-3d": ("silo_3d", "silo-3d", "a 3D silo's discharge beside gran/hooke/history"),
    "silo-arches": ("silo_arches", "silo-3d", "arches that clog a silo's small orifices"),
    "drum": ("drum", "drum", "a rotating drum: the surface angle against Fr, the wall's grip"),
    "moist-frictional": ("moist_frictional", "moist-frictional",
                         "frictional piles with Luciani's viscous links (hybrid/overlay)"),
    "segregation": ("segregation", "segregation", "a large intruder in shaken grains"),
    "subpiles": ("subpiles", "avalanches", "whether an avalanche's sliding blocks are self-similar"),
    "paste-folds": ("paste_folds", "paste-on-ground",
                    "whether an extruded paste's folds regress after the feed stops"),
}

_SOURCE_ROOT = pathlib.Path(__file__).resolve().parents[3]
MPI_AS_ROOT = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"}


def module(name):
    """The study registered as `name` (its module, imported)."""
    if name not in REGISTRY:
        raise KeyError(f"meso_luciani.studies: no study '{name}'; the studies are "
                       f"{', '.join(REGISTRY)}")
    return importlib.import_module(f"{__name__}.{REGISTRY[name][0]}")


def examples():
    """The examples/ folder the studies read and write (meso_luciani.examples_dir())."""
    return pathlib.Path(examples_dir())


def scene_folder(scene):
    """examples/<scene>/: the scene's inputs, and where its study's CSVs and pictures go."""
    return examples() / scene


def gallery_page():
    """doc/gallery.md of this checkout, where a study puts its section; '' when the package is
    installed without one (a study then prints its section only)."""
    page = _SOURCE_ROOT / "doc" / "gallery.md"
    return str(page) if page.exists() else ""


def build_folder():
    """$MESO_LUCIANI_BUILD, else this checkout's build/ (make's)."""
    return pathlib.Path(os.environ.get("MESO_LUCIANI_BUILD", _SOURCE_ROOT / "build"))


def lammps(target=None):
    """(command, environment) of the LAMMPS a study launches on its input scripts, chosen one
    way for every study and test: with `target` (or $MESO_LUCIANI_TARGET) 'debian', lmp-meso
    (Debian's LAMMPS 29Sep2021 with this plugin); else $MESO_LUCIANI_LMP, a LAMMPS that loads
    the plugin from LAMMPS_PLUGIN_PATH (the 29Aug2024 lane's); else the 29Aug2024 LAMMPS that
    `make plugin-lammps` built; else lmp-meso (the build folder's, or the installed one)."""
    target = target or os.environ.get("MESO_LUCIANI_TARGET", "")
    env = dict(os.environ, **MPI_AS_ROOT)
    build = build_folder()
    lmp_meso = build / "lmp-meso"
    lmp_meso = str(lmp_meso) if lmp_meso.exists() else "lmp-meso"
    if target == "debian":
        return [lmp_meso], env
    plugin_folder = str(pathlib.Path(plugin_path()).parent)
    if os.environ.get("MESO_LUCIANI_LMP"):
        return [os.environ["MESO_LUCIANI_LMP"]], dict(env, LAMMPS_PLUGIN_PATH=plugin_folder)
    built = build / "plugin-lammps-dir"
    if built.exists() and (build / "plugin-lammps" / "mesolucianiplugin.so").exists():
        folder = built.read_text().strip()
        return [str(pathlib.Path(folder) / "lmp")], dict(
            env, LAMMPS_PLUGIN_PATH=str(build / "plugin-lammps"), LD_LIBRARY_PATH=folder)
    return [lmp_meso], env
