# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""A live parameter explorer: pick a scene, move K, Z, De and Dv, watch it in the browser.

    /usr/bin/python3 -m meso_luciani.explorer            (PYTHONPATH=python; prints its URL)

The server binds to 127.0.0.1 only and opens nothing by itself.  See doc/explorer.md.
"""
