# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/evaporation: its gallery section, run in full."""

import pathlib

import numpy as np

from .common import publish, run_example


def gallery_section(tmp, figures):
    """examples/evaporation in full, heated and not (the control)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    orders = {}
    for key, extra in (("heated", ()), ("control", ("-var", "T_hot", "0.01", "-var", "image", "no"))):
        work = pathlib.Path(tmp) / f"evaporation-{key}"
        run_example("evaporation", work, *extra)
        orders[key] = np.loadtxt(work / "evaporation.order")
        if key == "heated":
            publish("evaporation", "evaporation.png", work / "evaporation.png")
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.4))
    for key, order in orders.items():
        axes[0].plot(order[:, 1], order[:, 2], label=key)
        axes[1].plot(order[:, 1], order[:, 4], label=key)
        axes[2].plot(order[:, 1], order[:, 5], label=key)
    for ax, label in zip(axes, ("gas fraction (no contact, no link)", "viscous links per particle",
                                "temperature")):
        ax.set_xlabel("time")
        ax.set_ylabel(label)
        ax.legend(fontsize=8)
    fig.tight_layout()
    publish("evaporation", "evaporation-order.png", fig=fig)
    late = {key: order[order[:, 1] > 0.75 * order[-1, 1]].mean(axis=0)
            for key, order in orders.items()}
    return ["## evaporation", "",
            "The gas-fluid boundary in one model: a cohesive puddle (K 200, De 1, Z 2, Dv 1.4) "
            "on the ground, its bottom 2.5 heated (`fix langevin` on a dynamic group) from "
            "temperature 0.01 to 40; the control stays at 0.01.  Coloured by elastic contacts.",
            "", "![evaporation](../examples/evaporation/evaporation.png)", "",
            "![order parameters, heated and control](../examples/evaporation/evaporation-order.png)", "",
            "`build/lmp-meso -in examples/evaporation/in.evaporation` (the control: "
            "`-var T_hot 0.01`; short mode: `-var short 1`)", "",
            f"Over the last quarter of the run the heated puddle has a gas fraction of "
            f"{late['heated'][2]:.2f} (the control: {late['control'][2]:.3f}), "
            f"{late['heated'][4]:.2f} viscous links per particle (the control: "
            f"{late['control'][4]:.2f}) and a temperature of {late['heated'][5]:.2f}.  The "
            f"heated layer boils: the puddle breaks into clumps, and the particles that leave "
            f"them fill the box as a gas that gravity ({0.2}) keeps denser near the floor.  "
            f"Without attraction there is no latent heat: the boundary is where the viscous "
            f"links stop holding particles that the heat drives apart.", ""]
