# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""python -m meso_luciani.scenes [list | inputs [NAME ...]]: the registered scenes, or the
paths of their input scripts (every scene's, or the named ones'), one a line."""

import sys

from . import REGISTRY, inputs


def main(argv):
    if not argv or argv[0] in ("-h", "--help", "list"):
        print(__doc__.strip())
        width = max(map(len, REGISTRY))
        for name, entry in REGISTRY.items():
            section = "gallery section" if entry.module else "no section"
            print(f"  {name:<{width}}  {entry.what} ({section})")
        return 0
    if argv[0] != "inputs":
        print(f"meso_luciani.scenes: unknown command '{argv[0]}' (list or inputs)",
              file=sys.stderr)
        return 2
    unknown = [name for name in argv[1:] if name not in REGISTRY]
    if unknown:
        print(f"meso_luciani.scenes: no scene {', '.join(unknown)}; the scenes are "
              f"{', '.join(REGISTRY)}", file=sys.stderr)
        return 2
    for path in (p for name in (argv[1:] or [None]) for p in inputs(name)):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
