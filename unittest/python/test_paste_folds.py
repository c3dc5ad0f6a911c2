# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The paste-folds study's key fact on a fresh run of one seed (python/meso_luciani/studies/
paste_folds.py measures it over six, doc/gallery.md gives the numbers)."""

import numpy as np

from conftest import measurement

from meso_luciani.studies import paste_folds

pytestmark = measurement


def test_a_paste_sinks_and_spreads_after_its_feed_stops():
    """examples/paste-on-ground (IP5, Rs 4), the study's first seed: from the first 100 time
    units after the feed to 500 - 700 after it, the heap sinks by more than 3 (the study: every
    seed sinks from about 30 to about 20) and spreads (its width grows).  Fails when the
    matter holds its shape once fed: with Rs 1 (-var Rs_first 1 -var Rs_last 1, no viscous
    reach beyond contact) the same feed makes a granular heap whose height and width do not
    change after it (measured: 0.0 and 0.0)."""
    rows = paste_folds.one_run((paste_folds.SEEDS[0],))
    early = [r for r in rows if paste_folds.within(r, paste_folds.EARLY)]
    late = [r for r in rows if paste_folds.within(r, paste_folds.LATE)]
    assert early and late, [r["time"] for r in rows]
    height = np.mean([r["height"] for r in late]) - np.mean([r["height"] for r in early])
    width = np.mean([r["width"] for r in late]) - np.mean([r["width"] for r in early])
    assert height < -3.0 and width > 0.0, (height, width)
