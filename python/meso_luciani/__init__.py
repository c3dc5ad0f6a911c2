# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""MESO-LUCIANI from the LAMMPS Python module.

    from lammps import lammps
    import meso_luciani
    lmp = lammps()
    meso_luciani.load(lmp)          # registers pair_style meso/visco-elastic, ...

LAMMPS rebuilds its style tables on ``clear`` (29Sep2021 and 29Aug2024 alike); call ``load(lmp)`` again after a
``clear`` (an "Unrecognized ... style 'meso/...'" error then says so).  Calling it twice is
harmless.  Under LAMMPS 29Sep2021 (Debian) any LAMMPS error ends the Python process: there is
no exception to catch.
"""

# The package's version, its one home: CMakeLists.txt reads it for the project and the plugin's
# info, and CITATION.cff states it (test_package_layout.py checks that they agree).
__version__ = "0.1.0"

import ctypes
import difflib
import functools
import os
import re
import sys

try:
    import lammps as _lammps_module   # noqa: F401  (load() needs an instance of it)
except ImportError as _error:
    raise ImportError(
        f"meso_luciani needs the LAMMPS Python module 'lammps', which this interpreter "
        f"({sys.executable}) cannot import.  Debian's python3-lammps (LAMMPS 29Sep2021) works "
        f"only with /usr/bin/python3: run that.  Or use LAMMPS 29Aug2024's module (plain ctypes, "
        f"any python3): PYTHONPATH=<lammps-29Aug2024>/python, with its liblammps.so on "
        f"LD_LIBRARY_PATH and MESO_LUCIANI_PLUGIN set to the plugin built for it "
        f"('make plugin-lammps' builds both).") from _error

try:
    from . import _installed          # written by `make install`
except ImportError:
    _installed = None

__all__ = ["bond_solid", "built_for", "compiled_for", "examples_dir", "load", "plugin_path", "run_scene",
           "solid_commands", "styles", "SCENES", "scene_variables"]

_libraries = {}
_SOURCE_ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def examples_dir():
    """The shipped examples: installed beside the package by `make install`, else this checkout's."""
    return _installed.EXAMPLES if _installed else os.path.join(_SOURCE_ROOT, "examples")


# The shipped scenes (input scripts driven by index variables), by name.
SCENES = {
    "column-collapse": os.path.join(examples_dir(), "demo", "in.demo"),
    "ground-rest": os.path.join(examples_dir(), "ground-rest", "in.ground-rest"),
    "ground-slide": os.path.join(examples_dir(), "ground-slide", "in.ground-slide"),
}


def plugin_path():
    """The mesolucianiplugin.so to use: $MESO_LUCIANI_PLUGIN, else $MESO_LUCIANI_BUILD's, else
    the installed one (`make install`), else the build/ folder of this checkout."""
    explicit = os.environ.get("MESO_LUCIANI_PLUGIN")
    if explicit:
        return explicit
    build = os.environ.get("MESO_LUCIANI_BUILD")
    if not build and _installed:
        return _installed.PLUGIN
    build = build or os.path.join(_SOURCE_ROOT, "build")
    return os.path.normpath(os.path.join(build, "mesolucianiplugin.so"))


_MONTHS = "Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec".split()
# LAMMPS_VERSION, as every LAMMPS plugin's info carries it ("29 Aug 2024"), NUL-terminated
_VERSION_IN_FILE = re.compile(rb"\x00(\d{1,2}) (" + "|".join(_MONTHS).encode() + rb") (\d{4})\x00")


def built_for(path=None):
    """The LAMMPS version (a number, 20240829) the plugin file `path` (default: plugin_path())
    was compiled for, read from the file without loading it; None if the file holds no one
    version string."""
    with open(path or plugin_path(), "rb") as f:
        found = {(int(d), _MONTHS.index(m.decode()) + 1, int(y))
                 for d, m, y in _VERSION_IN_FILE.findall(f.read())}
    if len(found) != 1:
        return None
    day, month, year = found.pop()
    return year * 10000 + month * 100 + day


def _open(path=None):
    """The plugin `path` (default: plugin_path()), loaded once."""
    path = os.path.normpath(path or plugin_path())
    if path not in _libraries:
        if not os.path.exists(path):
            raise FileNotFoundError(
                f"meso_luciani: no plugin at {path}; build it with 'make' (doc/building.md), "
                f"or name one with load(lmp, path=...) or MESO_LUCIANI_PLUGIN")
        library = ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
        library.meso_luciani_register_styles.argtypes = [ctypes.c_void_p]
        library.meso_luciani_register_styles.restype = None
        library.meso_luciani_style_list.argtypes = []
        library.meso_luciani_style_list.restype = ctypes.c_char_p
        library.meso_luciani_lammps_version.argtypes = []
        library.meso_luciani_lammps_version.restype = ctypes.c_long
        library.meso_luciani_lammps_api.argtypes = []
        library.meso_luciani_lammps_api.restype = ctypes.c_char_p
        _libraries[path] = library
    return _libraries[path]


def styles():
    """(kind, name) of every style the package registers."""
    lines = _open().meso_luciani_style_list().decode().splitlines()
    return [tuple(line.split(":")[0].split(" ", 1)) for line in lines if line]


def compiled_for():
    """(version number, API branch) of the LAMMPS the plugin was compiled against, for example
    (20240829, "24Mar2022+"): the plugin must be loaded into that version (lammps.version())."""
    library = _open()
    return library.meso_luciani_lammps_version(), library.meso_luciani_lammps_api().decode()


def load(lmp, path=None):
    """Register every MESO-LUCIANI style into the lammps.lammps instance `lmp`, from the plugin
    file `path` (default: plugin_path()).  A plugin compiled for another LAMMPS version than
    `lmp`'s is refused before it is loaded (loading it would fail on an undefined symbol, or
    worse, load)."""
    handle = getattr(lmp, "lmp", None)
    if not handle:
        raise TypeError("meso_luciani.load() needs an open lammps.lammps instance")
    path = path or plugin_path()
    if os.path.exists(path):
        built, running = built_for(path), lmp.version()
        if built is None:
            raise RuntimeError(f"meso_luciani: {path} is not a LAMMPS plugin (it names no "
                               f"LAMMPS version); build one with 'make' (doc/building.md)")
        if built != running:
            raise RuntimeError(
                f"meso_luciani: {path} was compiled for LAMMPS {built}, but this LAMMPS is "
                f"{running}: build the plugin against this LAMMPS (doc/building.md), or name "
                f"one built for it with load(lmp, path=...) or MESO_LUCIANI_PLUGIN")
    _open(path).meso_luciani_register_styles(handle)
    _add_the_load_hint(lmp)
    return lmp


UNKNOWN_MESO_STYLE = re.compile(r"Unrecogni[sz]ed \w+ style '?meso/")
LOAD_HINT = ("meso_luciani: the MESO-LUCIANI styles are registered in one LAMMPS instance and "
             "'clear' forgets them: call meso_luciani.load(lmp) again after a clear")


def _add_the_load_hint(lmp):
    """LAMMPS's "Unrecognized pair style 'meso/...'" gets the hint to call load() again (with
    C++ exceptions, as in 29Aug2024; 29Sep2021 ends the process on any error instead)."""
    if getattr(lmp, "_meso_hint", False):
        return
    for name in ("command", "commands_list", "commands_string", "file"):
        original = getattr(lmp, name)

        @functools.wraps(original)
        def with_hint(*args, _original=original, **kwargs):
            try:
                return _original(*args, **kwargs)
            except Exception as error:
                if UNKNOWN_MESO_STYLE.search(str(error)) and LOAD_HINT not in str(error):
                    raise type(error)(f"{error}\n{LOAD_HINT}") from error
                raise
        setattr(lmp, name, with_hint)
    lmp._meso_hint = True


_INDEX_VARIABLE = re.compile(r"^\s*variable\s+(\S+)\s+index\b")
_INCLUDE = re.compile(r"^\s*include\s+(\S+)")


def scene_variables(path):
    """The index variables a scene file declares, with those of the scenes it includes: the
    names `lmp -var NAME VALUE` and run_scene() can set."""
    return list(scene_defaults(path))


def scene_defaults(path):
    """{name: the text of its first value} of every index variable a scene file declares, with
    those of the scenes it includes (the first declaration holds, as for LAMMPS's index
    variables).  An include of ${scenes}/... is looked for among the shipped examples, as the
    scenes' own default for `scenes` says."""
    values, seen, todo = {}, set(), [os.path.normpath(path)]
    while todo:
        current = todo.pop()
        if current in seen or not os.path.isfile(current):
            continue
        seen.add(current)
        with open(current, encoding="utf-8") as text:
            for line in text:
                declared = _INDEX_VARIABLE.match(line)
                if declared and declared.group(1) not in values:
                    words = line.split("#", 1)[0].split()
                    values[declared.group(1)] = words[3] if len(words) > 3 else ""
                included = _INCLUDE.match(line)
                if included:
                    target = included.group(1).replace("${scenes}", examples_dir())
                    if not os.path.isabs(target):
                        target = os.path.join(os.path.dirname(current), target)
                    todo.append(os.path.normpath(target))
    return values


def run_scene(lmp, scene, **variables):
    """Run a scene file (a path, or a name in SCENES) in `lmp`, with its index variables set
    first, as `lmp -var NAME VALUE` would: scenes are data shared by examples, tests and
    benchmarks.  Registers the package's styles first (load() is idempotent).

    Raises ValueError for a scene that is neither a name in SCENES nor a file, and TypeError for
    a keyword that names no index variable of the scene (a misspelt `step=20` would otherwise be
    ignored and the scene run in full), before LAMMPS sees either."""
    path = SCENES.get(scene, scene)
    if not os.path.isfile(path):
        raise ValueError(f"run_scene: unknown scene {scene!r}: give one of "
                         f"{', '.join(sorted(SCENES))} or the path of an input file")
    known = scene_variables(path)
    unknown = [name for name in variables if name not in known]
    if unknown:
        hints = [f"{name!r}" + (f" (did you mean {close[0]!r}?)"
                                if (close := difflib.get_close_matches(name, known, 1)) else "")
                 for name in unknown]
        raise TypeError(f"run_scene: scene {scene!r} has no index variable {', '.join(hints)}; "
                        f"it takes {', '.join(known)}")
    load(lmp)
    for name, value in variables.items():
        lmp.command(f"variable {name} index {value}")
    lmp.file(os.path.normpath(path))
    return lmp


def solid_commands(group, bond_type, rmax, rmin=0.0, special=(1.0, 1.0, 1.0)):
    """The input lines that turn the atoms of `group` into a solid: a bond of `bond_type` between
    every pair of them between rmin and rmax apart (create_bonds many, which needs the 1-2
    special weight 0 while it runs), then the special_bonds lj weights `special` (the default
    1 1 1 keeps the pair style's contact repulsion between bonded atoms and lets the atoms of a
    broken bond collide).  The box needs room for the bonds (create_box ...
    extra/bond/per/atom N extra/special/per/atom M), bond_style and bond_coeff must be set, and
    the pair cutoff plus skin must reach rmax."""
    if not rmax > rmin >= 0.0:
        raise ValueError(f"bond_solid needs 0 <= rmin < rmax, got rmin={rmin} rmax={rmax}")
    return ["special_bonds lj 0 1 1",
            f"create_bonds many {group} {group} {bond_type} {rmin!r} {rmax!r}",
            "special_bonds lj {} {} {}".format(*special)]


def bond_solid(lmp, group, bond_type, rmax, rmin=0.0, special=(1.0, 1.0, 1.0)):
    """Bond every neighbour pair of `group` in the lammps instance `lmp` (solid_commands), and
    return how many bonds the system has then."""
    for line in solid_commands(group, bond_type, rmax, rmin, special):
        lmp.command(line)
    return int(lmp.extract_global("nbonds"))
