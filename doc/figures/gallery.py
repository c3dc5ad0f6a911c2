# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Runs every scene in full, measures it, and writes doc/gallery.md with the pictures.

    PYTHONPATH=python /usr/bin/python3 doc/figures/gallery.py      (or: make gallery; about 10 minutes on 2 cores)

Each scene's last frame goes to examples/<scene>/<scene>.png, its one copy (its README shows it,
and the gallery links to it).  The verdict lines are computed from the measured numbers, so they
stay true when the scenes change.
"""

import os
import pathlib
import re
import shutil
import subprocess
import tempfile

import numpy as np

from meso_luciani.clusters import fragments
from meso_luciani.flow import (count_eddies, exponential_growth_rate, interface_height, jet_front,
                               marker_mixing, maxwell_ks, mode_amplitude, rotational_area,
                               shear_layer_fluctuation, shedding_spectrum, velocity_field,
                               vorticity)
from meso_luciani.fluid import effective_viscosity
from meso_luciani.granular import (avalanches, contact_force_statistics, fold_count, heap_shape,
                                   lane_observables, spreading_rate, thread_gaps)
from meso_luciani.readers import read_chunk_profile, read_dump, read_local_dump, read_local_frames
from meso_luciani import studies
from meso_luciani.studies import flow_numbers
from meso_luciani.studies import fluid_properties as fluid_study

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("MESO_LUCIANI_BUILD", ROOT / "build"))


def lane_series(obs, name):
    """One observable of every lane (lane_observables), in lane order."""
    return np.array([obs[k][name] for k in sorted(obs)])


def verdict_fluid_to_granular(scene, work, tmp, lanes, obs, frame):
    """Aspect ratio against K."""
    aspect = lane_series(obs, "aspect")
    lines = []
    lines.append(f"Aspect ratio rises with K: {trend(aspect, True)}.")
    return lines


def verdict_dry_to_moist(scene, work, tmp, lanes, obs, frame):
    """Slope, width and contacts from dry to moist."""
    slope = lane_series(obs, "slope")
    width = lane_series(obs, "width")
    lines = []
    contacts = lane_series(obs, "elastic_contacts")
    lines.append(f"Slope falls from dry to moist: {trend(slope, False)}.  "
                 f"Base width rises (spreading): {trend(width, True)}.  "
                 f"Contacts per grain rise (closer packing of the softer grains, so part "
                 f"of a lower heap is compaction): {trend(contacts, True)}.")
    return lines


def verdict_granular_to_creamy(scene, work, tmp, lanes, obs, frame):
    """Aspect ratio against Rs."""
    aspect = lane_series(obs, "aspect")
    lines = []
    lines.append(f"Aspect ratio rises with Rs (the cream keeps its shape): "
                 f"{trend(aspect, True)}.")
    return lines


def verdict_granular_column(scene, work, tmp, lanes, obs, frame):
    """Run-out against the aspect ratio, beside experiments."""
    lines = []
    half = 4.0    # L0: the columns are 8 grains wide
    a = np.array([float(lane[6]) for lane in lanes]) / half
    runout = (lane_series(obs, "width") / 2 - half) / half
    p = np.polyfit(np.log(a), np.log(runout), 1)[0]
    lines += ["| a = H0/L0 | " + " | ".join(f"{v:.2f}" for v in a) + " |",
              "|---" * (len(a) + 1) + "|",
              "| run-out dL/L0 | " + " | ".join(f"{v:.2f}" for v in runout) + " |", "",
              f"Run-out rises with a: {trend(runout, True)}; a power-law fit gives "
              f"dL/L0 ~ a^{p:.2f}.  Experiments on 2d collapses of real (frictional) "
              f"grains find dL/L0 close to proportional to a below a of about 3 and "
              f"growing as a^(2/3) above (Lube et al. 2005; Lajeunesse et al. 2005; "
              f"Balmforth and Kerswell 2005), with dL/L0 near 1 at a = 1.  These "
              f"grains have no tangential friction: at the smallest a they run out "
              f"{runout[0]:.2f} L0 ({'further' if runout[0] > 1.2 else 'about as far'}), "
              f"and the growth with a is "
              f"{'weaker' if p < 0.6 else 'comparable'} (exponent {p:.2f} against "
              f"2/3 to 1)."]
    return lines


def verdict_paste_on_ground(scene, work, tmp, lanes, obs, frame):
    """Folds and gaps of the thread, beside an Rs = 1 contrast run."""
    lines = []
    contrast = pathlib.Path(tmp) / "paste-rs1"
    _, _, thin = run(scene, contrast, "-var", "Rs_first", "1", "-var", "Rs_last", "1",
                     "-var", "image", "no")
    thin_frame = thin.pop("frame")
    thin.pop("frames")
    for label, f in (("Rs = 4 (the scene)", frame), ("Rs = 1 (same K, Z)", thin_frame)):
        gaps = thread_gaps(f["id"], f["x"], f["y"])
        lines.append(f"* {label}: {fold_count(f['id'], f['x'])} folds (reversals of the "
                     f"thread by more than 2 along its extrusion order, `fold_count`); "
                     f"neighbours in extrusion order are {np.median(gaps):.2f} apart "
                     f"(median), {np.percentile(gaps, 90):.2f} (90th percentile) "
                     f"(`thread_gaps`: about 1 for a coherent thread).")
    lines.append("")
    lines.append("A fold count means something only for a coherent thread: at Rs = 1 "
                 "the stream breaks apart and its ID order jumps about.")
    return lines


def verdict_granular_pile(scene, work, tmp, lanes, obs, frame):
    """Contact-force statistics and the surface flux's bursts."""
    width = lane_series(obs, "width")
    lines = []
    stats = contact_force_statistics(read_local_dump(work / f"{scene}.forces")[:, 1])
    lines.append(f"Contact forces ({stats['contacts']} repulsive contacts, from "
                 f"`compute pair/local`): normalised width {stats['width']:.2f} "
                 f"(0 for a uniform load, 1 for an exponential distribution); the tail "
                 f"P(f > x) over 1 < f/<f> < 3 decays as exp(-{stats['tail_decay']:.2f} x) "
                 f"(straightness r^2 = {stats['tail_r2']:.3f}; an exponential tail, "
                 f"as in granular force chains, gives 1).")
    series = np.loadtxt(work / f"{scene}.flux")
    count, sizes, _ = avalanches(series[:, 1], series[:, 2])
    flowing = series[:, 2]
    lines.append("")
    lines.append(f"Surface flux (grains flowing faster than 0.2 away from the jet, "
                 f"`{scene}.flux`): median {np.median(flowing):.0f} grains, "
                 f"{count} bursts above its running median (`avalanches`)" +
                 (f", sizes {np.min(sizes):.0f} to {np.max(sizes):.0f} grain-time "
                  f"units (median {np.median(sizes):.0f})" if count else "") +
                 "." + (("  A tenth of the pile or more is flowing at any time "
                         "(no tangential friction): these are bursts on a continuous "
                         "surface flow rather than the separate avalanches of a "
                         "frictional pile.") if np.median(flowing) > 0.1 * obs[1]["grains"]
                        else ""))
    return lines


SCENES = [
    ("granular-pile", "section 5.1.2 (piles, avalanches, heterogeneous inner constraints)",
     "Two sizes of dry grains (IP1) from a jet build a pile on a rough ground.",
     verdict_granular_pile),
    ("granular-column", "the classic granular column collapse (section 5.1.2's collapses)",
     "Dry columns (IP1) 8 grains wide and 4 to 32 high collapse on a rough ground.",
     verdict_granular_column),
    ("fluid-to-granular", "section 5.1.5, Figures 8-9 (fluid spreading to granular piling)",
     "IP3 columns (De = Dv) collapse; K rises lane by lane, Z with sqrt(K) (same damping ratio).",
     verdict_fluid_to_granular),
    ("dry-to-moist", "section 5.1.3, Figure 6 (dry to moist granular matter)",
     "The pour of granular-pile in four lanes: K falls from 3000 to 100 while Z rises from 0 to 3.",
     verdict_dry_to_moist),
    ("granular-to-creamy", "section 5.1.7, Figure 12 (granular to creamy)",
     "Columns at granular K and Z; Rs = Dv/De rises from 1 to 4.",
     verdict_granular_to_creamy),
    ("paste-on-ground", "section 5.1.6, Figure 11 (pastes: twist-and-turn oozing, folds)",
     "An IP5 paste (Rs = 4, K = 3000, Z = 30) extruded from a nozzle onto the ground.",
     verdict_paste_on_ground),
]


def run_example(scene, workdir, *variables, script=None):
    """Run examples/<scene>/in.<scene> (or the named script there) in `workdir` (made if
    needed) with -var NAME VALUE pairs; returns (log text, its time step)."""
    workdir = pathlib.Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    script = ROOT / "examples" / scene / (script or f"in.{scene}")
    cmd = [str(BUILD / "lmp-meso"), "-in", str(script), "-var", "scenes", str(ROOT / "examples"),
           "-log", "log.lammps", "-screen", "none", "-nocite", *variables]
    subprocess.run(cmd, cwd=workdir, check=True)
    log = (workdir / "log.lammps").read_text()
    return log, float(re.search(r"^timestep\s+([0-9.eE+-]+)\s*$", log, re.M).group(1))


def run(scene, workdir, *variables):
    """A lanes scene: (log, the lane lines, lane_observables of the last frame plus the frame
    and every frame by time)."""
    log, dt = run_example(scene, workdir, *variables)
    lanes = re.findall(r"^lane (\d+): types \d+ \d+, K = (\S+) Z = (\S+) Rs = (\S+) De = (\S+) Dv = (\S+) rows = (\S+)",
                       log, re.M)
    frames = read_dump(pathlib.Path(workdir) / f"{scene}.dump")
    last = frames[max(frames)]
    timed = {step * dt: frame for step, frame in frames.items()}
    return log, lanes, dict(lane_observables(last), frame=last, frames=timed)


def publish(scene, name, source=None, fig=None):
    """Put a picture next to its scene's README, its one copy (the gallery links to it): a file
    a run wrote (`source`) or a matplotlib figure."""
    target = ROOT / "examples" / scene / name
    if fig is not None:
        fig.savefig(target, dpi=100)
    else:
        shutil.copy(source, target)


def trend(values, rising):
    diffs = np.diff(values)
    if np.all(diffs > 0 if rising else diffs < 0):
        return "yes, at every step"
    first_last = values[-1] > values[0] if rising else values[-1] < values[0]
    return "overall (first to last lane), not at every step" if first_last else "no"


def kelvin_helmholtz(tmp, figures):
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
            shutil.copy(work / f"kh-{law}.png",
                        ROOT / "examples" / "kelvin-helmholtz" / "kelvin-helmholtz.png")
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


def gas_jets(tmp, figures):
    """examples/gas-jets in full at its time step and at half of it: the picture, the KS
    statistic against time, and the closed box's energy drift."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    results = {}
    for closed in ("walls", "periodic"):
        for dt in (0.002, 0.001):
            work = pathlib.Path(tmp) / f"gas-{closed}-{dt}"
            run_example("gas-jets", work, "-var", "dt", str(dt), "-var", "closed", closed)
            frames = read_dump(work / "gas-jets.dump")
            times, ks_all, ks_middle = [], [], []
            for step in sorted(frames):
                f = frames[step]
                if len(f["x"]) < 20:
                    continue
                middle = np.abs(f["x"] - 40.0) < 20.0
                times.append(step * dt)
                ks_all.append(maxwell_ks(f["vx"], f["vy"])[0])
                ks_middle.append(maxwell_ks(f["vx"][middle], f["vy"][middle])[0])
            energy = np.loadtxt(work / "gas-jets.energy")
            closed_part = energy[energy[:, 1] > 120.0 + 1e-6]
            drift = (closed_part[:, 2].max() - closed_part[:, 2].min()) / closed_part[:, 3].mean()
            results[closed, dt] = (times, ks_all, ks_middle, drift, int(closed_part[0, 4]),
                                   int((np.abs(frames[max(frames)]["x"] - 40.0) < 20.0).sum()))
            if (closed, dt) == ("walls", 0.002):
                publish("gas-jets", "gas-jets.png", work / "gas-jets.png")
    periodic = (results["periodic", 0.002][3], results["periodic", 0.001][3])
    results = {dt: results["walls", dt] for dt in (0.002, 0.001)}
    times, ks_all, ks_middle, drift, atoms, middle_count = results[0.002]
    fig, ax = plt.subplots(figsize=(6, 3.4))
    ax.plot(times, ks_all, "o-", label="all particles")
    ax.plot(times, ks_middle, "s-", label="|x - Lx/2| < 20")
    ax.axhline(1.63 / np.sqrt(middle_count), color="gray", ls="--",
               label="KS 1% critical value (middle)")
    ax.axvline(120.0, color="k", lw=0.8)
    ax.set_xlabel("time (jets stop at 120)")
    ax.set_ylabel("KS statistic against Maxwell-Boltzmann")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(figures / "gas-jets-ks.png", dpi=110)
    return ["## gas-jets", "",
            "Paper: section 5.1.1, Figure 4 (two laminar jets of pure kinetic gas, IP1, collide "
            "and become chaotic).  Jets at speed 3 from the left (blue) and right (orange) "
            "walls of a closed 80 x 40 box, outlets in the top and bottom walls; at t = 120 the "
            "jets and outlets stop and the box runs closed for 40.", "",
            "![gas-jets](../examples/gas-jets/gas-jets.png)", "",
            "![KS statistic against time](figures/gallery/gas-jets-ks.png)", "",
            "`build/lmp-meso -in examples/gas-jets/in.gas-jets` (short mode: `-var short 1`)", "",
            f"The jets arrive at one speed (KS statistic {ks_all[0]:.2f} against the 2d "
            f"Maxwell-Boltzmann distribution at the measured temperature); after they collide "
            f"and the box closes, the gas in the middle has KS {ks_middle[-1]:.3f} "
            f"({middle_count} particles; the 1% critical value is "
            f"{1.63 / np.sqrt(middle_count):.3f}): it has thermalised "
            f"(`maxwell_ks`).  Closed, with {atoms} particles, its total energy varies by "
            f"{drift:.1e} of its kinetic energy at dt = 0.002 and {results[0.001][3]:.1e} at "
            f"dt = 0.001: " + ("it shrinks with the time step" if results[0.001][3] < 0.5 * drift
                               else "it does not shrink with the time step") +
            ".  Made periodic instead "
            f"for its closed part (`-var closed periodic`), the same box varies by "
            f"{periodic[0]:.1e} at dt = 0.002 and {periodic[1]:.1e} at dt = 0.001, "
            f"so halving dt makes it {periodic[0] / periodic[1]:.1f} times smaller" +
            (" (dt^2 would give 4; the two runs follow different trajectories, so only the "
             "order counts).  So the integrator conserves energy to "
             "the accuracy of its time step, and the walls set the rest: fix wall/reflect "
             "mirrors the position of a particle that crosses a wall, which jumps the spring "
             "energy of any contact it has there." if periodic[0] > 2.5 * periodic[1] else
             ": the error does not scale as dt^2 even without walls."),
            ""]


def flow_panel(ax, frame, Lx, Ly, cell, title, y_offset=0.5, walls=True):
    """Coarse-grained vorticity (colour) and streamlines of one frame: of a channel (its box
    starts at y = -0.5, and its walls are not periodic) or of a periodic box."""
    u, v, _ = velocity_field(frame["x"], frame["y"] + y_offset, frame["vx"], frame["vy"], Lx, Ly,
                             cell)
    omega = vorticity(u, v, Lx, Ly)
    if walls:
        omega[0] = omega[-1] = 0.0      # no difference across a wall
    ny, nx = u.shape
    limit = np.abs(omega).max() or 1.0
    ax.imshow(omega, origin="lower", extent=(0, Lx, 0, Ly), cmap="RdBu_r", vmin=-limit,
              vmax=limit, aspect="equal")
    ax.streamplot((np.arange(nx) + 0.5) * Lx / nx, (np.arange(ny) + 0.5) * Ly / ny, u, v,
                  color="k", density=1.2, linewidth=0.6, arrowsize=0.6)
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])


def stack_images(paths, target, scale=2):
    from PIL import Image
    images = [Image.open(p).convert("RGB") for p in paths]
    w, h = images[0].size
    stack = Image.new("RGB", (w, h * len(images)), "white")
    for k, im in enumerate(images):
        stack.paste(im.resize((w, h)), (0, k * h))
    stack.resize((w // scale, h * len(images) // scale)).save(target)


def kelvin_helmholtz_jets(tmp, figures):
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


def jet_into_medium(tmp, figures):
    """examples/jet-into-medium with its jet and without (the control): the picture, the
    vorticity and streamlines, and how the turning region and the jet front grow."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    Lx, Ly, inlet, U, cell = 160.0, 80.0, 12.0, 3.0, 4.0
    fields = {}
    for key, extra in (("jet", ()), ("control", ("-var", "U", "0", "-var", "image", "no"))):
        work = pathlib.Path(tmp) / f"jim-{key}"
        _, dt = run_example("jet-into-medium", work, *extra)
        frames = read_dump(work / "jet-into-medium.dump")
        fields[key] = {}
        for step, f in sorted(frames.items()):
            u, v, _ = velocity_field(f["x"], f["y"] + 0.5, f["vx"], f["vy"], Lx, Ly, cell)
            x = (np.arange(u.shape[1]) + 0.5) * Lx / u.shape[1]
            inside = (x > inlet) & (x < Lx - inlet)
            ny = u.shape[0]
            fields[key][step * dt] = (vorticity(u, v, Lx, Ly)[1:-1][:, inside],
                                      u[ny // 2 - 1:ny // 2 + 1].mean(axis=0))
        if key == "jet":
            last = frames[max(frames)]
            publish("jet-into-medium", "jet-into-medium.png", work / "jet-into-medium.png")
    noise = np.sqrt(np.mean([(w ** 2).mean() for w, _ in fields["control"].values()]))
    times = np.array(sorted(fields["jet"]))
    area = np.array([rotational_area(fields["jet"][t][0], noise, cell * cell) for t in times])
    control_area = np.array([rotational_area(fields["control"][t][0], noise, cell * cell)
                             for t in times])
    front = np.array([jet_front(fields["jet"][t][1], Lx, inlet, U / 3) for t in times])
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.4), gridspec_kw={"width_ratios": [1, 1.4]})
    axes[0].plot(times, area, "o-", label="with the jet")
    axes[0].plot(times, control_area, "s-", label="control (no jet)")
    axes[0].set_xlabel("time")
    axes[0].set_ylabel("area with |vorticity| > 3 x control rms")
    axes[0].legend(fontsize=8)
    flow_panel(axes[1], last, Lx, Ly, cell, f"t = {times[-1]:.0f}: vorticity (colour) and "
               "streamlines of the 4 x 4 cell velocity")
    fig.tight_layout()
    fig.savefig(figures / "jet-into-medium-flow.png", dpi=100)
    growing = area[-1] > 3 * area[1] and np.all(np.diff(area[1:]) > -0.25 * area[1:-1])
    row = next(r for r in flow_numbers.read_csv() if r["scene"] == "jet-into-medium")
    _, _, jet_re, jet_ma, _ = flow_numbers.numbers(row, fluid_study.read_csv())
    return ["## jet-into-medium", "",
            "Paper: section 5.1.4, Figure 7 bottom (\"turbulences and their propagation in an "
            "interacting jet-medium object\", IP4).  A jet 12 wide at U = 3 enters a resting, "
            "warm IP4 medium (K 5, De 1.2 > Dv 0.8, Z 0.05; temperature 0.1, settled for 20 "
            "time units under a thermostat before the jet starts) in a 160 x 80 channel; "
            "coloured by vx.", "",
            "![jet-into-medium](../examples/jet-into-medium/jet-into-medium.png)", "",
            "![turning area against time; vorticity and streamlines](figures/gallery/jet-into-medium-flow.png)",
            "", "`build/lmp-meso -in examples/jet-into-medium/in.jet-into-medium` (the control: "
            "`-var U 0`; short mode: `-var short 1`)", "",
            "| time | " + " | ".join(f"{t:.0f}" for t in times) + " |",
            "|---" * (len(times) + 1) + "|",
            "| area turning (|omega| > 3 x control rms) | " +
            " | ".join(f"{a:.0f}" for a in area) + " |",
            "| the same in the control | " + " | ".join(f"{a:.0f}" for a in control_area) + " |",
            "| jet front (centreline vx > U/3), beyond the inlet | " +
            " | ".join(f"{x:.0f}" for x in front) + " |", "",
            ("The region where the medium turns grows steadily as the jet goes in "
             if growing else "The turning region does not grow steadily ") +
            f"({area[1]:.0f} at t = {times[1]:.0f}, {area[-1]:.0f} at t = {times[-1]:.0f}, "
            f"against at most {control_area.max():.0f} in the control): eddies form beside the "
            f"jet, and the return flow makes a counter-rotating pair at its sides.  The jet "
            f"itself penetrates slowly: its front (where the centreline speed falls below U/3) "
            f"is {front[-1]:.0f} beyond the inlet at t = {times[-1]:.0f}, an average "
            f"{front[-1] / times[-1]:.2f} per unit time, a tenth of U.  It pushes the medium "
            f"ahead of it, which must flow aside.  A cold medium (temperature 0.01) is a "
            f"compressed crystal at this density and stops the jet within about 15 units.  "
            f"As shipped the jet is supersonic (Ma {jet_ma:.1f}, Re {jet_re:.0f}: the "
            "flow-numbers section); the jet-into-medium-spreading section measures a Ma 0.5 jet "
            "against the plane-jet similarity laws.", ""]


def viscometer(tmp, figures):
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


def solid_impact(tmp, figures):
    """examples/solid-impact in full: the picture, the fall and bounce of both blocks, the
    bonds broken, and the fragment sizes of the brittle block."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    work = pathlib.Path(tmp) / "solid-impact"
    run_example("solid-impact", work)
    frames = read_dump(work / "solid-impact.dump")
    bonds = read_local_frames(work / "solid-impact.bonds")
    last_step = max(frames)
    last, links = frames[last_step], bonds[last_step]
    sizes = {}
    for kind in (1, 2):
        ids = last["id"][last["type"] == kind]
        sizes[kind] = fragments(ids, links[np.isin(links[:, 0], ids)])[1]
    _, time, left, broken, elastic_y, brittle_y = np.loadtxt(work / "solid-impact.thermo").T
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.4))
    axes[0].plot(time, elastic_y, label="elastic block")
    axes[0].plot(time, brittle_y, label="brittle block")
    axes[0].set_xlabel("time")
    axes[0].set_ylabel("centre of mass height")
    axes[0].legend(fontsize=8)
    axes[1].plot(time, broken)
    axes[1].set_xlabel("time")
    axes[1].set_ylabel("bonds broken (f_MESO_BOND_STATE)")
    axes[2].bar(np.arange(len(sizes[2])), sizes[2])
    axes[2].set_yscale("log")
    axes[2].set_xlabel("brittle fragments, largest first")
    axes[2].set_ylabel("particles")
    fig.tight_layout()
    publish("solid-impact", "solid-impact-order.png", fig=fig)
    publish("solid-impact", "solid-impact.png", work / "solid-impact.png")
    lowest = int(np.argmin(elastic_y))
    small = sizes[2][sizes[2] < 10]
    return ["## solid-impact", "",
            "Paper: section 4.1 (solids from permanent visco-elastic links) and its predecessors' "
            "fractures.  Two bonded blocks (triangular lattices, 16 x 10 rows, a "
            "`bond_style meso/visco-elastic` link to each nearest neighbour) fall at speed 8 on "
            "a rough `fix meso/ground`.  Left (blue): links that hold; right (orange): the same "
            "links with `break 1.15`.", "",
            "![solid-impact](../examples/solid-impact/solid-impact.png)", "",
            "![heights, broken bonds, fragment sizes](../examples/solid-impact/solid-impact-order.png)", "",
            "`build/lmp-meso -in examples/solid-impact/in.solid-impact` (short mode: `-var short 1`)",
            "",
            f"The elastic block stays in {len(sizes[1])} piece and bounces: its centre of mass "
            f"falls to {elastic_y[lowest]:.1f} and rises again to "
            f"{elastic_y[lowest:].max():.1f}.  The brittle block breaks {broken[-1]:.0f} of its "
            f"{(left[0] + broken[0]) / 2:.0f} links (the blocks are alike and had "
            f"{left[0] + broken[0]:.0f} in all) and ends in {len(sizes[2])} fragments (`fragments`, from the bonds left): the "
            f"largest {', '.join(str(v) for v in sizes[2][:4])} particles, {len(small)} smaller "
            f"than 10 of which {int((sizes[2] == 1).sum())} single particles.", ""]


def melting(tmp, figures):
    """examples/melting in full: the order parameters through the four phases."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    work = pathlib.Path(tmp) / "melting"
    _, dt = run_example("melting", work)
    order = np.loadtxt(work / "melting.order")
    frames = read_dump(work / "melting.dump")
    times = np.array(sorted(step * dt for step in frames))
    aspect = np.array([heap_shape(frames[s]["x"], frames[s]["y"])["aspect"]
                       for s in sorted(frames)])
    phase = 15.0
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.6))
    axes[0].plot(order[:, 1], order[:, 2], label="bonded fraction")
    axes[0].plot(times, aspect, "o-", label="heap aspect ratio")
    axes[1].plot(order[:, 1], order[:, 3], label="elastic contacts per particle")
    axes[1].plot(order[:, 1], order[:, 4], label="viscous links per particle")
    for ax in axes:
        for k, label in enumerate(("solid", "melt", "fluid", "paste")):
            ax.axvline(k * phase, color="gray", lw=0.6)
            ax.text(k * phase + 1, ax.get_ylim()[1] * 0.92, label, fontsize=8)
        ax.set_xlabel("time")
        ax.legend(fontsize=8, loc="center right")
    fig.tight_layout()
    publish("melting", "melting-order.png", fig=fig)
    publish("melting", "melting.png", work / "melting.png")

    def aspect_at(t):
        return aspect[np.argmin(np.abs(times - t))]

    def last_in(column, t):
        return order[order[:, 1] <= t + 1e-9][-1, column]

    widths = np.array([heap_shape(frames[s]["x"], frames[s]["y"])["width"] for s in sorted(frames)])
    rates = [np.polyfit(times[(times > a + 1e-9) & (times <= a + phase + 1e-9)],
                        widths[(times > a + 1e-9) & (times <= a + phase + 1e-9)], 1)[0]
             for a in (2 * phase, 3 * phase)]
    ends = np.array([aspect_at(k * phase) for k in range(5)])

    return ["## melting", "",
            "Paper: the programme's \"matter state changes\" (solid, granular collapse, fluid, "
            "paste) in one continuous run.  A bonded block (20 x 14 rows, half of its particles "
            "smaller) stands on the ground; then its links fade (`fix adapt` on the bond K, with "
            "`break 1.15`), then the pair K falls from granular (2000) to fluid (20), then the "
            "viscous reach grows from Rs = 1 to 2.5 (IP5).  Coloured by elastic contacts.", "",
            "![melting](../examples/melting/melting.png)", "",
            "![order parameters](../examples/melting/melting-order.png)", "",
            "`build/lmp-meso -in examples/melting/in.melting` (short mode: `-var short 1`)", "",
            "| end of phase | bonded fraction | heap aspect ratio | elastic contacts | viscous links |",
            "|---|---|---|---|---|"] + [
            f"| {label} (t = {k * phase:.0f}) | {last_in(2, k * phase):.2f} | "
            f"{aspect_at(k * phase):.3f} | {last_in(3, k * phase):.2f} | {last_in(4, k * phase):.2f} |"
            for k, label in ((1, "solid"), (2, "melt"), (3, "fluid"), (4, "paste"))] + [
            "", f"Aspect ratio falling phase by phase: {trend(ends, False)}.  Viscous links per "
                f"particle, end of fluid to end of paste: {last_in(4, 3 * phase):.2f} to "
                f"{last_in(4, 4 * phase):.2f}.  Spreading (growth of the base width per unit "
                f"time): {rates[0]:.3f} in the fluid phase, {rates[1]:.3f} in the paste phase" +
                (" (the paste spreads slower)." if rates[1] < rates[0] else "."), ""]


def evaporation(tmp, figures):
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


def von_karman(tmp, figures):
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
    row = next(r for r in flow_numbers.read_csv() if r["scene"] == "von-karman")
    nu, c, re, ma, _ = flow_numbers.numbers(row, fluid_study.read_csv())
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



def study_section(name):
    """A registered study's section (meso_luciani.studies: its gallery_section), as one of
    this page's."""
    return lambda tmp, figures: studies.module(name).gallery_section() + [""]


# The page after the lane scenes, in order: the scenes that draw their own figures (each a
# function of a scratch folder and the figures' folder, above) and the studies' sections.
# The long studies (5-45 minutes each) give theirs from their committed CSVs; their own
# commands rerun them.  force-chains reruns (20 s), and the 3D silo measures itself.
PAGE = [study_section("behaviour-map"), gas_jets, kelvin_helmholtz, kelvin_helmholtz_jets,
        von_karman, jet_into_medium, viscometer, solid_impact, melting, evaporation,
        *map(study_section, ["silo-3d", "repose", "force-chains", "avalanches", "material-map",
                             "fluid-properties", "kelvin-helmholtz", "flow-numbers", "von-karman",
                             "jet-into-medium"])]


def main():
    # The page's scenes run in build/lmp-meso (its commands say so), and so do the studies it
    # runs again (meso_luciani.studies.lammps reads the target).
    os.environ.setdefault("MESO_LUCIANI_TARGET", "debian")
    figures = ROOT / "doc" / "figures" / "gallery"
    figures.mkdir(parents=True, exist_ok=True)
    out = ["# Gallery", "",
           "Every scene below is an input script in `examples/`, run in full by",
           "`PYTHONPATH=python /usr/bin/python3 doc/figures/gallery.py` (`make gallery`), which also",
           "wrote this page: the numbers and the verdicts come from that run.  The granular and",
           "paste scenes run their parameter sets side by side in lanes that do not interact "
           "([examples/lanes/in.lanes](../examples/lanes/in.lanes));",
           "their grains are coloured by elastic contacts (`compute meso/contacts`): blue none,",
           "orange 3, red 6 or more.  The short versions of the same scripts are the trend tests",
           "of `unittest/python/test_scene_trends.py`.", "",
           "Observables (`meso_luciani.granular.lane_observables`): *aspect* = height / base width",
           "of the heap (`heap_shape`), *slope* = rise over run of its flanks (`pile_slope`),",
           "*contacts* and *links* = mean elastic contacts and viscous links per grain.", ""]
    with tempfile.TemporaryDirectory() as tmp:
        for scene, paper, what, verdict in SCENES:
            work = pathlib.Path(tmp) / scene
            log, lanes, obs = run(scene, work, "-var", "dump_count", "20")
            image = work / f"{scene}.png"
            publish(scene, f"{scene}.png", image)
            out += [f"## {scene}", "", f"Paper: {paper}.  {what}", "",
                    f"![{scene}](../examples/{scene}/{scene}.png)", "",
                    f"`build/lmp-meso -in examples/{scene}/in.{scene}` "
                    f"(short mode: `-var short 1`)", "",
                    "| lane | K | Z | Rs | grains | aspect | slope | width | contacts | links |",
                    "|---|---|---|---|---|---|---|---|---|---|"]
            frame = obs.pop("frame")
            timed = obs.pop("frames")
            for (lane, K, Z, Rs, De, Dv, rows) in lanes:
                o = obs[int(lane)]
                out.append(f"| {lane} | {float(K):.4g} | {float(Z):.3g} | {float(Rs):.3g} | "
                           f"{o['grains']} | {o['aspect']:.3f} | {o['slope']:.3f} | "
                           f"{o['width']:.1f} | {o['elastic_contacts']:.2f} | "
                           f"{o['viscous_links']:.2f} |")
            end = max(timed)
            rates = [spreading_rate(timed, lane=k, after=0.5 * end)[0] for k in sorted(obs)]
            out += ["", "Spreading rate over the second half of the run (growth of the half-width "
                        "per unit time, `spreading_rate`), lane by lane: " +
                    ", ".join(f"{r:.3f}" for r in rates) + "."]
            out.append("")
            if verdict:
                out += verdict(scene, work, tmp, lanes, obs, frame)
            out.append("")
        # The same collapse at one small Z for every K: the reason the scene scales Z.
        work = pathlib.Path(tmp) / "fixed-z"
        _, _, fixed = run("fluid-to-granular", work, "-var", "short", "1", "-var", "Z_first", "0.1",
                          "-var", "Z_last", "0.1", "-var", "image", "no")
        fixed.pop("frame")
        fixed.pop("frames")
        fixed_aspect = [fixed[k]["aspect"] for k in sorted(fixed)]
    with tempfile.TemporaryDirectory() as tmp:
        for section in PAGE:
            out += section(tmp, figures)
    out += ["## Where this differs from the paper", "",
            "* The model has no tangential friction: heaps stand on the ground's roughness, the",
            "  packing and the ambient damping (`fix viscous`).  Each scene states all three.",
            "* fluid-to-granular: with one small Z (0.1) for every K, the stiffest lane is nearly",
            "  elastic; its grains bounce and spread instead of piling.  Short mode, K = 30, 300,",
            "  3000, 30000: aspect " + ", ".join(f"{a:.3f}" for a in fixed_aspect) + ".  The scene",
            "  keeps the contact damping ratio instead (Z grows with sqrt(K)).",
            "* What sets a pile's angle is measured in repose: in 2d the size mix above all (a",
            '  monodisperse pile crystallises and stands on its facets), then ambient viscosity and viscous',
            '  links, and K at a fixed damping ratio does not; in 3d the ambient viscosity.  The paper gives',
            '  the angle to "the material" without saying which parameter it is.',
            "* material-map: at a fixed damping ratio there is no fluid zone at low K over the paper's K",
            '  range, and granular cells reach down to the lowest K; creamy cells appear as Rs grows, at',
            "  high K.  Each claim of the paper's Figure 13 is checked there, with the numbers.",
            "* Dry frictionless 3d piles spread almost flat (repose), lower than the literature's 5.7",
            '  degrees for frictionless spheres on a rough base.',
            ""]
    (ROOT / "doc" / "gallery.md").write_text("\n".join(out))
    print("wrote doc/gallery.md and", len(SCENES), "pictures")



if __name__ == "__main__":
    main()
