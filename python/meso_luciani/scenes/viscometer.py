# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/viscometer: its gallery section, run in full."""

import pathlib

from ..fluid import effective_viscosity
from ..readers import read_chunk_profile
from .common import run_example


def gallery_section(tmp, figures):
    """examples/viscometer at the laws the flow scenes use."""
    laws = [("5", "1.2", "0.05", "0.8", "von-karman, jet-into-medium"),
            ("5", "1.2", "0.3", "0.8", "kelvin-helmholtz IP4"),
            ("5", "1.2", "3.0", "0.8", "ten times that Z"),
            ("5", "1.2", "0.3", "0.85", "a longer Dv"),
            ("5", "1.2", "0.3", "1.2", "IP3: Dv = De, beyond the spacing"),
            ("0", "0", "0.3", "1.5", "kelvin-helmholtz IP2")]
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = []
    fig, ax = plt.subplots(figsize=(5.5, 3.6))
    for K, De, Z, Dv, used in laws:
        work = pathlib.Path(tmp) / f"visc-{Z}-{Dv}-{K}"
        run_example("viscometer", work, "-var", "K", K, "-var", "De", De, "-var", "Z", Z,
                    "-var", "Dv", Dv)
        eta, rate, stress = effective_viscosity(work / "viscometer.stress",
                                                work / "viscometer.profile", 40, 24)
        y, count, vx = read_chunk_profile(work / "viscometer.profile")
        filled = count > 0
        ax.plot(vx[filled], y[filled], ".-", label=f"K {K} De {De} Z {Z} Dv {Dv}")
        rows.append((K, De, Z, Dv, used, eta, rate))
    ax.set_xlabel("vx (time average, second half)")
    ax.set_ylabel("y (walls at 0-1.5 and 22.5-24)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(figures / "viscometer.png", dpi=110)
    out = ["## viscometer", "",
           "Not a figure of the paper: a tool.  Plane Couette flow of a warm liquid (temperature "
           "0.1, a thermostat on vy takes the viscous heat away) between two walls of frozen "
           "particles sliding at -0.5 and +0.5, 24 apart (`examples/viscometer`); the effective "
           "viscosity is the wall shear stress over the bulk shear rate "
           "(`effective_viscosity`), one seed each here.  The velocity profiles:", "",
           "![viscometer](figures/gallery/viscometer.png)", "",
           "`build/lmp-meso -in examples/viscometer/in.viscometer -var Z 0.3 -var Dv 0.8` "
           "(about 2 s)", "",
           "| K | De | Z | Dv | used by | effective viscosity | bulk shear rate (2U/H = 0.042) |",
           "|---|---|---|---|---|---|---|"]
    for K, De, Z, Dv, used, eta, rate in rows:
        shown = f"{eta:.2f}" if rate > 0.1 * 2 * 0.5 / 24 else "none: the bulk does not shear"
        out.append(f"| {K} | {De} | {Z} | {Dv} | {used} | {shown} | {rate:.4f} |")
    eta = {(r[2], r[3], r[0]): r[5] for r in rows}
    rate = {(r[2], r[3], r[0]): r[6] for r in rows}
    ip4 = eta[("0.3", "0.8", "5")]
    out += ["", f"The viscosity grows with Z ({eta[('0.05', '0.8', '5')]:.2f}, {ip4:.2f}, "
                f"{eta[('3.0', '0.8', '5')]:.2f} at Z = 0.05, 0.3, 3), but slowly: at De = 1.2 > "
                "Dv = 0.8 most pairs are in contact without being linked, so most of the "
                "momentum goes through collisions.  It grows faster with Dv "
                f"({ip4:.2f} to {eta[('0.3', '0.85', '5')]:.2f} for Dv 0.8 to 0.85).  Once Dv "
                f"reaches the particle spacing (IP3, Dv = 1.2) the bulk barely shears (rate "
                f"{rate[('0.3', '1.2', '5')]:.4f}): neighbours are linked into a solid that slips "
                "at the walls, and a viscosity means nothing there.  Reynolds numbers of the "
                "Kelvin-Helmholtz layers, U lambda / eta with U = 1 and the perturbation's "
                f"wavelength lambda = 80: {80 / ip4:.0f} for IP4 and "
                f"{80 / eta[('0.3', '1.5', '0')]:.0f} for IP2.  So the IP2 layer is the less "
                "viscous of the two and still does not roll up: viscosity is not what stops it.", ""]
    return out
