# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/von-karman: its gallery section, run in full."""

import pathlib
import re

import numpy as np

from ..flow import shedding_spectrum
from ..studies import flow_numbers
from .common import publish, run_example


def gallery_section(tmp, figures):
    """examples/von-karman in full with its obstacle and without (the control); its Reynolds and
    Mach numbers from the flow-numbers study."""
    spectra = {}
    for d in (10, 0):
        work = pathlib.Path(tmp) / f"vk-{d}"
        run_example("von-karman", work, "-var", "d", str(d))
        probe = np.loadtxt(work / "von-karman.probe")
        spectra[d] = shedding_spectrum(probe[:, 1], probe[:, 3], after=100.0)
        if d:
            publish("von-karman", "von-karman.png", work / "von-karman.png")
    f, _, freqs, power = spectra[10]
    control = spectra[0][3]
    peak = int(np.argmax(power))
    U, d = 1.5, 10.0
    row, (nu, c, re, ma, _) = flow_numbers.of_scene("von-karman")
    return ["## von-karman", "",
            "Paper: section 5.1.4, Figure 7 bottom (IP4: von Karman paths behind an object in a "
            "jet).  An IP4 stream (K 5, De 1.2 > Dv 0.8, Z 0.05) at U = 1.5 past a disk of "
            "frozen particles (d = 10) in a 160 x 60 channel, coloured by the transverse "
            "velocity.", "", "![von-karman](../examples/von-karman/von-karman.png)", "",
            "`build/lmp-meso -in examples/von-karman/in.von-karman` (the control: `-var d 0`; "
            "short mode: `-var short 1`)", "",
            f"The transverse velocity 1.5-2.5 d behind the disk has its strongest frequency at "
            f"f = {f:.3f} (Welch spectrum after t = 100, `shedding_spectrum`), with "
            f"{power[peak] / control[peak]:.0f} times the power the same probe sees without the "
            f"disk: Strouhal number St = f d / U = {f * d / U:.2f}.  The peak stands "
            f"{spectra[10][1]:.1f} times above the median of the nearby frequencies" +
            (", a broad hump rather than a line: the shedding is irregular." if spectra[10][1] < 10
             else ": a clear line.") +
            f"  From the flow-numbers section (the viscosity measured at the scene's own "
            f"temperature {row['T']:.3f}): Re = U d / nu = {re:.0f}, Ma = U / c_T = {ma:.2f}.  "
            "As shipped this is a fast, small picture of the paper's claim, not a cylinder "
            "wake: the von-karman-strouhal section sweeps Re from below the onset of shedding "
            "to 150 at Ma 0.5 and compares St with cylinder data.", ""]
