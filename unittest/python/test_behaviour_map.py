# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The behaviour map (python/meso_luciani/studies/behaviour_map.py) in short mode: it runs, classifies every
cell, and shows the structure of the paper's Figure 13."""

import csv
import os
import subprocess
import sys

from conftest import debian_only
from meso_luciani.granular import ZONES


@debian_only      # the map drives build/lmp-meso itself
def test_short_map_has_the_zones_where_the_paper_puts_them(tmp_path):
    result = subprocess.run([sys.executable, "-m", "meso_luciani.studies", "behaviour-map",
                             "--short", "--out", str(tmp_path), "--gallery", ""],
                            capture_output=True, text=True, env=dict(os.environ), timeout=900)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "6/6 rows done" in result.stdout
    rows = list(csv.DictReader(open(tmp_path / "behaviour-map.csv")))
    assert len(rows) == 36 and {r["zone"] for r in rows} <= set(ZONES)
    assert (tmp_path / "behaviour-map.png").read_bytes()[:4] == b"\x89PNG"
    by_rs = {}
    for r in rows:
        by_rs.setdefault(float(r["Rs"]), []).append(r)
    low, high = by_rs[min(by_rs)], by_rs[max(by_rs)]
    creamy = lambda cells: sum(c["zone"] in ("B1", "B2") for c in cells)
    # creamy consistency comes with the viscous threshold ratio: none at Rs = 1, all at Rs = 4
    assert creamy(low) == 0 and creamy(high) == len(high)
    # low K and low Rs is a compressible fluid (A1); the softest column is compressible at every Rs
    softest = {rs: min(cells, key=lambda c: float(c["K"])) for rs, cells in by_rs.items()}
    assert softest[min(by_rs)]["zone"] == "A1"
    assert all(c["zone"] in ("A1", "B1") for c in softest.values())
    # and the stiffer columns are the incompressible ones (A2, A3, B2)
    stiff = [c for c in rows if float(c["K"]) >= 400]
    assert all(c["zone"] in ("A2", "A3", "B2") for c in stiff)
