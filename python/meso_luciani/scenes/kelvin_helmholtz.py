# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""examples/kelvin-helmholtz: its gallery section, run in full."""

import pathlib

import numpy as np

from ..flow import (count_eddies, exponential_growth_rate, interface_height, marker_mixing,
                    mode_amplitude, shear_layer_fluctuation, velocity_field, vorticity)
from ..readers import read_dump
from .common import flow_panel, publish, run_example, stack_images


def gallery_section(tmp, figures):
    """The periodic layer, then the paper's own set-up (opposite jets)."""
    return periodic_layer(tmp, figures) + opposite_jets(tmp, figures)


def periodic_layer(tmp, figures):
    """The three laws of examples/kelvin-helmholtz in full: pictures, a time-series plot and a
    table of the measured numbers."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from PIL import Image
    Lx, Ly = 160.0, 80.0
    laws = [("ip1", "IP1, collisions only (K 5, De 1.2): the no-viscosity control"),
            ("ip4", "IP4, K 5, De 1.2 > Dv 0.8, Z 0.3"),
            ("ip2", "IP2, pure thresholded viscosity (Z 0.3, Dv 1.5)")]
    rows, series, images, fields = [], {}, [], {}
    for law, label in laws:
        work = pathlib.Path(tmp) / f"kh-{law}"
        _, dt = run_example("kelvin-helmholtz", work, "-var", "law", law, "-var", "name", f"kh-{law}")
        frames = read_dump(work / f"kh-{law}.dump")
        times, mix, amp = [], [], []
        for step in sorted(frames):
            f = frames[step]
            times.append(step * dt)
            mix.append(marker_mixing(f["type"], f["y"], Ly))
            h = interface_height(f["type"], f["x"], f["y"], Lx, Ly, 32)
            amp.append(mode_amplitude(h, 2))
        last = frames[max(frames)]
        u, v, _ = velocity_field(last["x"], last["y"], last["vx"], last["vy"], Lx, Ly, 4.0)
        omega = vorticity(u, v, Lx, Ly)
        times, amp = np.array(times), np.array(amp)
        early = (times > 0) & (times <= 0.5 * times[-1])
        rows.append((label, mix[-1], amp[-1], exponential_growth_rate(times[early], amp[early]),
                     count_eddies(omega, 0.6, 5)))
        fields[law] = last
        series[law] = (times, mix, amp, label)
        images.append(Image.open(work / f"kh-{law}.png").convert("RGB"))
        if law == "ip2":      # the paper's case heads the scene's README
            publish("kelvin-helmholtz", "kelvin-helmholtz.png", work / f"kh-{law}.png")
    w, h = images[0].size
    stack = Image.new("RGB", (w, h * len(images)), "white")
    for k, im in enumerate(images):
        stack.paste(im, (0, k * h))
    stack.resize((w // 2, h * len(images) // 2)).save(figures / "kelvin-helmholtz.png")
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for law, (t, mix, amp, label) in series.items():
        axes[0].plot(t, mix, label=law.upper())
        axes[1].plot(t, amp, label=law.upper())
    axes[0].set_xlabel("time")
    axes[0].set_ylabel("marker mixing thickness")
    axes[1].set_xlabel("time")
    axes[1].set_ylabel("interface wave, mode 2 (amplitude)")
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(figures / "kelvin-helmholtz-series.png", dpi=110)
    # the coarse-grained flow at t = 160: vorticity and streamlines
    fig, axes = plt.subplots(len(fields), 1, figsize=(8, 3.2 * len(fields)))
    for ax, (law, frame) in zip(axes, fields.items()):
        flow_panel(ax, frame, Lx, Ly, 4.0, f"{law.upper()}: vorticity (colour) and streamlines "
                   "of the 4 x 4 cell velocity", y_offset=0.0, walls=False)
    fig.tight_layout()
    fig.savefig(figures / "kelvin-helmholtz-flow.png", dpi=100)
    out = ["## kelvin-helmholtz", "",
           "Paper: section 5.1.4, Figure 7 top (a Kelvin-Helmholtz eddy from pure thresholded "
           "viscosity, IP2).  Two opposite streams (+1 / -1) in a periodic 160 x 80 box at "
           "density 1, both shear layers perturbed at wavelength 80; particles coloured by the "
           "stream they started in (a passive marker).  Top to bottom: IP1, IP4, IP2 at t = 160.",
           "", "![kelvin-helmholtz](figures/gallery/kelvin-helmholtz.png)", "",
           "![mixing and interface waves against time](figures/gallery/kelvin-helmholtz-series.png)",
           "", "![vorticity and streamlines at t = 160](figures/gallery/kelvin-helmholtz-flow.png)",
           "", "`build/lmp-meso -in examples/kelvin-helmholtz/in.kelvin-helmholtz -var law ip2` "
           "(ip1, ip4; short mode: `-var short 1`)", "",
           "| law | mixing thickness at t = 160 | interface mode 2 at t = 160 | its growth rate, first half | vorticity extrema |",
           "|---|---|---|---|---|"]
    for label, mix, amp, rate, eddies in rows:
        out.append(f"| {label} | {mix:.2f} | {amp:.2f} | {rate:.3f} | {eddies} |")
    ip1, ip4, ip2 = rows
    verdict = ("does not roll up" if ip2[2] < 0.5 * min(ip1[2], ip4[2]) else "rolls up")
    out += ["", f"With pure thresholded viscosity (IP2) the layer {verdict} here: its marker "
                f"mixing ({ip2[1]:.1f}) and its interface wave ({ip2[2]:.2f}) stay below the "
                f"no-viscosity control's ({ip1[1]:.1f}, {ip1[2]:.2f}).  The particles clump into "
                "filaments with holes between them: there is no pressure to keep the density "
                "even.  With collisions (IP1, IP4) the interface waves grow and the streams "
                "interpenetrate in tongues.  So the paper's sentence that IP2 alone is enough "
                "for Kelvin-Helmholtz eddies does not hold in a periodic shear layer at density "
                "1; the next section tries the paper's own set-up (jets), walls and a higher "
                "density.  What IP2 lacks is pressure, not viscosity.  The smallest change that "
                "makes the layer roll up needs no new term: a weak elastic repulsion reaching "
                "beyond the viscous threshold (K small, De > Dv), which is IP4.  A tangential "
                "viscous piece would not help, because it adds no pressure either." +
                ("  The count of vorticity extrema (`count_eddies` on 4 x 4 cells) is about the "
                 "same for all three laws: at this coarse-graining it counts thermal "
                 "fluctuations, not billows." if max(r[4] for r in rows) - min(r[4] for r in rows) <= 2
                 else ""), ""]
    return out


def opposite_jets(tmp, figures):
    """examples/kelvin-helmholtz/in.kelvin-helmholtz-jets: the paper's own set-up (opposite
    jets, here in an enclosed channel) for the three laws, and IP2 at twice the density."""
    runs = [("ip1", "IP1, collisions only (K 5, De 1.2)", (), 160.0, 80.0),
            ("ip4", "IP4, K 5, De 1.2 > Dv 0.8, Z 0.3", (), 160.0, 80.0),
            ("ip2", "IP2, Z 0.3, Dv 1.5", (), 160.0, 80.0),
            ("ip2-dense", "IP2, Z 0.3, Dv 1.5, density 2 (120 x 60, dt 0.004)",
             ("-var", "density", "2", "-var", "Lx", "120", "-var", "Ly", "60", "-var", "time",
              "120", "-var", "dt", "0.004", "-var", "dump_count", "12"), 120.0, 60.0)]
    rows, pictures = [], []
    for key, label, extra, Lx, Ly in runs:
        work = pathlib.Path(tmp) / f"khj-{key}"
        run_example("kelvin-helmholtz", work, "-var", "law", key.split("-")[0], *extra,
                    script="in.kelvin-helmholtz-jets")
        frames = read_dump(work / "kelvin-helmholtz-jets.dump")
        layer, bulk = shear_layer_fluctuation(frames, Lx, Ly, 0.5 * Ly)
        rows.append((key, label, layer, bulk))
        pictures.append(work / "kelvin-helmholtz-jets.png")
    stack_images(pictures, figures / "kelvin-helmholtz-jets.png")
    out = ["### Kelvin-Helmholtz from two opposite jets in an enclosed channel", "",
           "The paper's own set-up: `examples/kelvin-helmholtz/in.kelvin-helmholtz-jets` (the "
           "channel of `examples/channel`: reflecting walls, an inlet zone that drives the upper "
           "half at +1 and the lower half at -1, so each stream enters at its own end).  No "
           "perturbation is imposed.  Coloured by vx; top to bottom: " +
           "; ".join(label for _, label, _, _ in rows) + "; each at its last frame.", "",
           "![kelvin-helmholtz-jets](figures/gallery/kelvin-helmholtz-jets.png)", "",
           "`build/lmp-meso -in examples/kelvin-helmholtz/in.kelvin-helmholtz-jets -var law ip2` "
           "(ip1, ip4; `-var density 2`; short mode: `-var short 1`)", "",
           "| law | rms transverse velocity within 4 of the shear layer | in the bulk | ratio |",
           "|---|---|---|---|"]
    for _, label, layer, bulk in rows:
        out.append(f"| {label} | {layer:.3f} | {bulk:.3f} | {layer / bulk:.1f} |")
    by = {key: (layer, bulk) for key, _, layer, bulk in rows}
    ip2_quiet = max(by["ip2"][0], by["ip2-dense"][0]) < 0.5 * min(by["ip1"][0], by["ip4"][0])
    out += ["", ("With jets and walls the answer is the same as in the periodic layer: the "
                 "IP2 shear layer stays flat and nearly still (rms transverse velocity "
                 f"{by['ip2'][0]:.3f}, and {by['ip2-dense'][0]:.3f} at twice the density) while "
                 f"with collisions it waves ({by['ip1'][0]:.3f} for IP1, {by['ip4'][0]:.3f} for "
                 "IP4).  The IP2 streams pull apart and leave a thin gap between them.  So neither "
                 "jets, nor an enclosure, nor a higher density make pure thresholded viscosity "
                 "roll up here." if ip2_quiet else
                 "With jets and walls the IP2 layer waves about as much as the layers with "
                 "collisions: the set-up, not the law, decided the periodic result."), ""]
    return out
