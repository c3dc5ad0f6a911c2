# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""python -m meso_luciani.studies NAME [options]: run one study (--help: its options); with no
NAME, the list."""

import sys

from . import REGISTRY, module


def main(argv):
    if not argv or argv[0] in ("-h", "--help", "list"):
        print(__doc__.strip())
        width = max(map(len, REGISTRY))
        for name, (_, scene, what) in REGISTRY.items():
            print(f"  {name:<{width}}  {what} (examples/{scene})")
        return 0
    name = argv[0]
    if name not in REGISTRY:
        print(f"meso_luciani.studies: no study '{name}'; the studies are {', '.join(REGISTRY)}",
              file=sys.stderr)
        return 2
    sys.argv = [f"python -m meso_luciani.studies {name}", *argv[1:]]
    return module(name).main() or 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
