# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The paper's trends, measured on the shipped scenes in short mode (fixed seeds).

Each scene runs its parameter sets side by side in lanes (examples/lanes/in.lanes); the
observables come from meso_luciani.granular and flow.  The rough-against-smooth ground trend (a heap
stands on a coarse ground and spreads on a smooth one) is test_ground.py's
test_coarse_ground_holds_a_heap_smooth_ground_spreads_it.
"""

import pathlib
import re

import numpy as np
import pytest

from conftest import ROOT, measurement, run_lmp_meso, version_independent
from meso_luciani import scenes
from meso_luciani.granular import lane_observables
from meso_luciani.readers import read_dump

pytestmark = version_independent


def run_example(name, workdir, script=None, **variables):
    """examples/<name>/in.<name> (or the named script there) in the short mode its registration
    gives (meso_luciani.scenes), with -var NAME VALUE for each keyword; must finish without an
    ERROR.  Returns the log."""
    args = ["-var", "scenes", str(ROOT / "examples"), *scenes.short_variables(name)]
    for key, value in variables.items():
        args += ["-var", key, str(value)]
    text = (ROOT / "examples" / name / (script or f"in.{name}")).read_text()
    result = run_lmp_meso(text, workdir, args=args)
    log = (pathlib.Path(workdir) / "log.lammps").read_text()
    assert result.returncode == 0, log[-3000:]
    assert "ERROR" not in log
    return log


def run_scene(name, tmp_path, **variables):
    """A lanes scene: lane_observables of its last frame, and the log."""
    log = run_example(name, tmp_path, **variables)
    frames = read_dump(tmp_path / f"{name}.dump")
    last = frames[max(frames)]
    assert np.all(np.isfinite(last["x"])) and np.all(np.isfinite(last["y"]))
    return lane_observables(last), log


def series(lanes, key):
    return np.array([lanes[k][key] for k in sorted(lanes)])


def test_fluid_to_granular_aspect_ratio_rises_with_K(tmp_path):
    lanes, log = run_scene("fluid-to-granular", tmp_path)
    assert "K = 30 " in log and "K = 30000 " in log
    aspect = series(lanes, "aspect")
    assert len(aspect) == 4
    # the stiffest lane keeps a heap 30% taller for its width than the softest, and every
    # step up in K keeps or raises it (within 0.005)
    assert aspect[-1] > 1.3 * aspect[0], aspect
    assert np.all(np.diff(aspect) > -0.005), aspect


def test_dry_to_moist_slope_falls_and_spreading_rises(tmp_path):
    lanes, log = run_scene("dry-to-moist", tmp_path)
    slope = series(lanes, "slope")
    width = series(lanes, "width")
    assert np.all(series(lanes, "grains") == 500)
    # the moist end is a fifth less steep than the dry one and every step spreads wider
    assert slope[-1] < 0.8 * slope[0], slope
    assert np.all(np.diff(width) > 0), width


def test_granular_to_creamy_keeps_its_shape_as_Rs_rises(tmp_path):
    lanes, log = run_scene("granular-to-creamy", tmp_path)
    assert "Rs = 4 " in log
    aspect = series(lanes, "aspect")
    links = series(lanes, "viscous_links")
    assert np.all(np.diff(aspect) > 0), aspect
    assert aspect[-1] > 4 * aspect[0], aspect
    assert np.all(np.diff(links) > 0), links


def test_granular_pile_from_the_jet_keeps_every_grain(tmp_path):
    """The short jet pile is still growing when it ends, so no angle is asserted here: the
    angle of piles at rest, and what sets it, is test_repose.py's."""
    lanes, log = run_scene("granular-pile", tmp_path)
    assert lanes[1]["grains"] == 240, "every grain of the jet arrived"


def test_granular_column_runout_rises_with_the_aspect_ratio(tmp_path):
    lanes, log = run_scene("granular-column", tmp_path)
    rows = [int(r) for r in re.findall(r"rows = (\d+)", log)]
    assert rows == [3, 5, 8, 12]
    width = series(lanes, "width")
    runout = width / 2 - 3.0           # the short columns are 6 grains wide: L0 = 3
    assert np.all(runout > 0)
    assert np.all(np.diff(runout) > 0), runout


@measurement
def test_granular_column_runout_exponent_over_seeds(tmp_path):
    """The informative number of the collapse: the run-out exponent p of dL/L0 ~ a^p, over
    the 5 seeds of the gallery (the full scene, a = 1 to 8).  Measured (29Aug2024): 0.498 +-
    0.018 (95%); the 2d experiments' is 2/3 above a of about 3 (Lube et al. 2005; Lajeunesse
    et al. 2005).  Asserted: the interval inside 0.50 +- 0.05, so below 2/3.  Fails for grains
    that are damped (Z = 30: 0.74 +- 0.06) or soft (K = 100: 0.65 +- 0.04), both checked."""
    from meso_luciani.scenes import granular_column
    from meso_luciani.uncertainty import confidence_interval
    exponents = granular_column.seeded_exponents(tmp_path)    # the lane's LAMMPS
    mean, half = confidence_interval(exponents)
    assert 0.45 < mean - half and mean + half < 0.55, exponents


def test_paste_thread_holds_together_and_folds(tmp_path):
    from meso_luciani.granular import fold_count, thread_gaps
    gaps, folds = {}, {}
    for Rs in (1.0, 4.0):
        work = tmp_path / f"Rs{Rs}"
        work.mkdir()
        run_scene("paste-on-ground", work, Rs_first=Rs, Rs_last=Rs)
        frames = read_dump(work / "paste-on-ground.dump")
        last = frames[max(frames)]
        gaps[Rs] = thread_gaps(last["id"], last["x"], last["y"])
        folds[Rs] = fold_count(last["id"], last["x"])
    # Rs = 4: one thread, neighbours in extrusion order about one particle apart, folded over
    assert np.percentile(gaps[4.0], 90) < 2.0, gaps[4.0]
    assert folds[4.0] >= 4
    # Rs = 1 (the same K and Z, a short viscous reach): the stream breaks apart
    assert np.median(gaps[1.0]) > 3.0


def test_frames_become_a_movie(tmp_path):
    from PIL import Image
    from meso_luciani.movie import make_movie
    run_scene("paste-on-ground", tmp_path, frames_every=4000)
    count = make_movie(str(tmp_path / "paste-on-ground.*.png"), str(tmp_path / "paste.gif"), fps=5)
    assert count >= 4
    with Image.open(tmp_path / "paste.gif") as gif:
        assert gif.n_frames == count
    with pytest.raises(FileNotFoundError):
        make_movie(str(tmp_path / "nothing.*.png"), str(tmp_path / "x.gif"))
    with pytest.raises(ValueError):
        make_movie(str(tmp_path / "paste-on-ground.*.png"), str(tmp_path / "x.avi"))


def test_granular_pile_writes_its_surface_flux(tmp_path):
    """The flux file the gallery reads (its avalanche statistics: test_avalanches.py)."""
    run_scene("granular-pile", tmp_path)
    series = np.loadtxt(tmp_path / "granular-pile.flux")
    assert series.shape[1] == 3 and series[-1, 1] == pytest.approx(60.0, abs=0.1)
    assert series[:, 2].max() > 10, "grains flow on the growing pile"


@pytest.mark.parametrize("scene,grains", [("fluid-to-granular", 4 * 8 * 16 * 4), ("granular-pile", 240)])
def test_scenes_run_in_3d(tmp_path, scene, grains):
    """The same scripts with -var dim 3 (periodic in z, `depth` lattice planes): every grain
    stays (no blow-up; the jet delivers them all) and the heaps are finite."""
    lanes, log = run_scene(scene, tmp_path, dim=3, depth=4)
    assert "dimension       3" in log
    assert sum(lane["grains"] for lane in lanes.values()) == grains
    assert all(0 < lane["height"] < 20 for lane in lanes.values())


def kelvin_helmholtz(tmp_path, law):
    from meso_luciani.flow import interface_height, marker_mixing, mode_amplitude
    work = tmp_path / law
    run_example("kelvin-helmholtz", work, law=law)
    frames = read_dump(work / "kelvin-helmholtz.dump")
    mixing, waves = [], []
    for step in sorted(frames):
        f = frames[step]
        mixing.append(marker_mixing(f["type"], f["y"], 40.0))
        h = interface_height(f["type"], f["x"], f["y"], 80.0, 40.0, 16)
        waves.append(mode_amplitude(h, 2))
    return np.array(mixing), np.array(waves)


@measurement
def test_kelvin_helmholtz_layers_mix_and_only_collisions_make_waves(tmp_path):
    """Measured, not the paper's claim: with pure thresholded viscosity (IP2) a periodic shear
    layer mixes least and its interface does not wave; with collisions (IP1, IP4) it does."""
    runs = {law: kelvin_helmholtz(tmp_path, law) for law in ("ip1", "ip4", "ip2")}
    for law, (mixing, waves) in runs.items():
        assert np.all(np.diff(mixing) > 0), (law, mixing)          # the layers thicken in time
    final_mix = {law: mixing[-1] for law, (mixing, _) in runs.items()}
    late_waves = {law: waves[-4:].mean() for law, (_, waves) in runs.items()}
    assert final_mix["ip1"] > 2 * final_mix["ip2"] and final_mix["ip4"] > 2 * final_mix["ip2"]
    assert late_waves["ip1"] > 2 * late_waves["ip2"] and late_waves["ip4"] > 2 * late_waves["ip2"]


@measurement
def test_viscometer_viscosity_grows_with_Z_and_Dv(tmp_path):
    """The warm liquid's viscosity, each law averaged over three seeds (the single runs scatter
    by about 15%).  Dv stays below the particle spacing: beyond it the matter is linked into a
    solid that slides as a plug (see examples/viscometer/README.md)."""
    from meso_luciani.fluid import effective_viscosity
    eta = {}
    for Z, Dv in ((0.3, 0.8), (3.0, 0.8), (0.3, 0.85)):
        values = []
        for seed in (7, 8, 9):
            work = tmp_path / f"z{Z}-dv{Dv}-{seed}"
            run_example("viscometer", work, Z=Z, Dv=Dv, seed=seed)
            value, rate, stress = effective_viscosity(work / "viscometer.stress",
                                                      work / "viscometer.profile", 40, 24)
            # the top wall drags the matter forward, and the bulk shears (no plug)
            assert stress > 0 and rate > 0.5 * 2 * 0.5 / 24, (Z, Dv, seed, rate)
            values.append(value)
        eta[(Z, Dv)] = np.mean(values)
    assert eta[(3.0, 0.8)] > 1.25 * eta[(0.3, 0.8)], eta
    assert eta[(0.3, 0.85)] > 1.1 * eta[(0.3, 0.8)], eta


def test_gas_jets_thermalise_and_the_closed_box_keeps_its_energy(tmp_path):
    from meso_luciani.flow import maxwell_ks
    run_example("gas-jets", tmp_path)
    frames = read_dump(tmp_path / "gas-jets.dump")
    steps = sorted(s for s in frames if len(frames[s]["x"]) >= 20)
    first, last = frames[steps[0]], frames[steps[-1]]
    # the jets come in at one speed: far from Maxwell-Boltzmann ...
    assert maxwell_ks(first["vx"], first["vy"])[0] > 0.5
    # ... and after they collide the gas in the middle is Maxwellian within the KS test's
    # 1% critical value for its sample size
    middle = np.abs(last["x"] - 40.0) < 20.0
    ks, kT = maxwell_ks(last["vx"][middle], last["vy"][middle])
    assert ks < 1.63 / np.sqrt(middle.sum()), (ks, middle.sum())
    assert kT > 1.0
    # closed (no jets, no outlets): the total energy holds to 0.1% of the kinetic energy
    assert closed_energy_drift(tmp_path) < 1e-3
    # and without the reflecting walls the error is the integrator's: halving dt cuts it by
    # about 4 (velocity Verlet, dt^2); with the walls it does not shrink (doc/gallery.md)
    drift = {}
    for dt in (0.002, 0.001):
        work = tmp_path / f"periodic-{dt}"
        run_example("gas-jets", work, closed="periodic", dt=dt)
        drift[dt] = closed_energy_drift(work)
    assert drift[0.002] > 2.5 * drift[0.001], drift


def closed_energy_drift(workdir):
    """Spread of the total energy over the closed part of a short gas-jets run, relative to
    its kinetic energy."""
    energy = np.loadtxt(workdir / "gas-jets.energy")
    closed = energy[energy[:, 1] > 30.0 + 1e-6]
    assert len(closed) > 10 and np.all(closed[:, 4] == closed[0, 4])
    return (closed[:, 2].max() - closed[:, 2].min()) / closed[:, 3].mean()


@measurement
def test_von_karman_wake_oscillates_above_the_no_obstacle_noise(tmp_path):
    from meso_luciani.flow import shedding_spectrum
    spectra = {}
    for d in (6, 0):
        work = tmp_path / f"d{d}"
        run_example("von-karman", work, d=d)
        probe = np.loadtxt(work / "von-karman.probe")
        spectra[d] = shedding_spectrum(probe[:, 1], probe[:, 3], after=50.0) + (probe,)
    f, _, freqs, power, probe = spectra[6]
    _, _, control_freqs, control_power, control_probe = spectra[0]
    assert np.allclose(freqs, control_freqs)
    peak = int(np.argmax(power))
    # behind the obstacle the transverse velocity has a dominant frequency whose power is at
    # least 3 times what the same probe sees in the same channel without the obstacle
    assert power[peak] > 3 * control_power[peak], (power[peak], control_power[peak])
    assert 0.02 < f < 0.5
    late = probe[:, 1] > 50.0
    assert probe[late, 3].std() > 2 * control_probe[late, 3].std()


def jet_into_medium_vorticity(workdir, **variables):
    """Per frame of a short jet-into-medium run: the coarse vorticity inside the channel (the
    wall rows and the inlet zone at both ends left out) and the jet's centreline speed."""
    from meso_luciani.flow import velocity_field, vorticity
    run_example("jet-into-medium", workdir, **variables)
    Lx, Ly, inlet, cell = 100.0, 50.0, 12.0, 4.0
    fields = []
    for step, f in sorted(read_dump(workdir / "jet-into-medium.dump").items()):
        u, v, _ = velocity_field(f["x"], f["y"] + 0.5, f["vx"], f["vy"], Lx, Ly, cell)
        x = (np.arange(u.shape[1]) + 0.5) * Lx / u.shape[1]
        inside = (x > inlet) & (x < Lx - inlet)
        fields.append(vorticity(u, v, Lx, Ly)[1:-1][:, inside])
    return np.array(fields)


@measurement
def test_jet_into_medium_turns_a_growing_region_of_the_medium(tmp_path):
    """Figure 7 bottom: turbulence propagates from the jet into the resting medium.  Measured
    as the area where the flow turns (|omega| above 3 times the rms vorticity of the same
    medium without the jet), which grows as the jet goes in."""
    from meso_luciani.flow import rotational_area
    jet = jet_into_medium_vorticity(tmp_path / "jet")
    control = jet_into_medium_vorticity(tmp_path / "control", U=0)
    assert jet.shape == control.shape and len(jet) == 9
    noise = np.sqrt((control ** 2).mean())
    areas = np.array([rotational_area(w, noise, 16.0) for w in jet])
    control_areas = np.array([rotational_area(w, noise, 16.0) for w in control])
    # at the start jet and control are the same medium at rest
    assert areas[0] < 3 * control_areas.mean() + 16.0
    # then the turning region spreads: larger in the second half than in the first,
    # and far beyond what the control's own fluctuations reach
    assert areas[5:].mean() > 1.3 * areas[1:5].mean(), areas
    assert areas[-1] > 5 * max(control_areas.max(), 16.0), (areas, control_areas)
    assert np.sqrt((jet[-4:] ** 2).mean()) > 2 * noise


@measurement
def test_opposite_jets_in_a_channel_wave_with_collisions_not_with_ip2(tmp_path):
    """The paper's own set-up for Figure 7 top (two opposite jets, here in an enclosed channel)
    gives the same answer as the periodic layer: with IP2 the shear layer barely waves; with
    collisions (IP4) its transverse fluctuations are several times larger."""
    from meso_luciani.flow import shear_layer_fluctuation
    layer = {}
    for law in ("ip2", "ip4"):
        work = tmp_path / law
        run_example("kelvin-helmholtz", work, script="in.kelvin-helmholtz-jets", law=law)
        frames = read_dump(work / "kelvin-helmholtz-jets.dump")
        assert len(frames) == 17 and all(len(f["x"]) == 3200 for f in frames.values())
        layer[law] = shear_layer_fluctuation(frames, 80.0, 40.0, 20.0)
    assert layer["ip4"][0] > 2.5 * layer["ip2"][0], layer
    # the IP4 layer waves more than its own bulk does (sound and heat), so it is the shear
    assert layer["ip4"][0] > 1.2 * layer["ip4"][1], layer
