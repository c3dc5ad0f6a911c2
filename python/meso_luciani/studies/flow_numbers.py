# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The Reynolds and Mach numbers of every flow scene (issue 18, part 2), from the viscosity and
the sound speed that the fluid-properties study measured.

Each flow scene runs as shipped (full size, LAMMPS 29Aug2024); at its end the thermal
temperature of its moving particles is measured about the local mean flow (4 x 4 cells), and

    Re = U L / nu(T),  Ma = U / c_T,

U and L the scene's own speed and length (stated per row).  nu(T) = eta(T) / rho from the
fit (ln eta quadratic in 1/T) of the homogeneous-shear runs for the laws with springs (K 5,
De 1.2, Dv 0.8: their dashpots carry under 1% of the viscosity, so any Z up to 0.3 counts as
IP4); for IP2, the
dashpots' pi rho^2 Z Dv^4 / 32, which does not depend on T.  c_T: 1.49 for the laws with
springs (their pressure is the springs'; measured at T 0.1), sqrt(T) for IP2 (its pressure is
rho T).  A temperature outside the fitted range is flagged: its nu is extrapolated.

  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies flow-numbers           # ~4 min
  PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies flow-numbers --from-csv

Writes examples/fluid-properties/flow-numbers.csv and the flow-numbers section of
doc/gallery.md.
"""

import csv
import math
import pathlib
import subprocess
import tempfile
import time


from meso_luciani.flow import thermal_temperature
from meso_luciani.readers import read_dump
from meso_luciani.docs import run_time, section, write_rows
from meso_luciani.studies import examples, scene_folder
from meso_luciani.studies import fluid_properties  # its measured nu(T) and c_T(T)

from meso_luciani.studies.runner import Study

HERE = scene_folder("fluid-properties")


CSV = HERE / "flow-numbers.csv"
# (scene folder, script, -var settings, family ("springs" or "ip2" with its Z, Dv), U, L,
#  what U and L are, the box for the temperature cells)
SCENES = [
    ("kelvin-helmholtz", "in.kelvin-helmholtz", {"law": "ip1"}, "springs", 1.0, 80.0,
     "stream speed; perturbation wavelength", (160, 80)),
    ("kelvin-helmholtz", "in.kelvin-helmholtz", {"law": "ip4"}, "springs", 1.0, 80.0,
     "stream speed; perturbation wavelength", (160, 80)),
    ("kelvin-helmholtz", "in.kelvin-helmholtz", {"law": "ip2"}, ("ip2", 0.3, 1.5), 1.0, 80.0,
     "stream speed; perturbation wavelength", (160, 80)),
    ("kelvin-helmholtz", "in.kelvin-helmholtz-jets", {"law": "ip1"}, "springs", 1.0, 40.0,
     "stream speed; each stream's height", (160, 80)),
    ("kelvin-helmholtz", "in.kelvin-helmholtz-jets", {"law": "ip4"}, "springs", 1.0, 40.0,
     "stream speed; each stream's height", (160, 80)),
    ("kelvin-helmholtz", "in.kelvin-helmholtz-jets", {"law": "ip2"}, ("ip2", 0.3, 1.5), 1.0,
     40.0, "stream speed; each stream's height", (160, 80)),
    ("von-karman", "in.von-karman", {}, "springs", 1.5, 10.0, "stream speed; disk diameter",
     (160, 60)),
    ("jet-into-medium", "in.jet-into-medium", {}, "springs", 3.0, 12.0,
     "jet speed; jet width", (160, 80)),
    ("channel", "in.channel", {}, "springs", 1.5, 60.0, "stream speed; channel height",
     (160, 60)),
    ("viscometer", "in.viscometer", {}, "springs", 1.0, 24.0,
     "wall speed difference; gap", (40, 25)),
]
C_SPRINGS_AT = 0.1   # the temperature of the equation of state that gives c_T


def moving_temperature(frame, Lx, Ly):
    """The thermal temperature of the particles that move (frozen walls and obstacles have
    v = 0 exactly), about the mean of 4 x 4 cells."""
    moving = (frame["vx"] != 0) | (frame["vy"] != 0)
    x, y, vx, vy = (frame[k][moving] for k in ("x", "y", "vx", "vy"))
    return thermal_temperature(x, y - y.min(), vx, vy, Lx, Ly)


def run_scene(entry, command, env):
    folder, script, variables, family, U, L, meaning, (Lx, Ly) = entry
    args = ["-var", "scenes", str(examples())]
    for key, value in variables.items():
        args += ["-var", key, str(value)]
    start = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        # the scene as shipped, then its last state written out
        wrapper = pathlib.Path(tmp) / "in.wrapper"
        wrapper.write_text(f"include {examples() / folder / script}\n"
                           "write_dump all custom final.dump id type x y vx vy modify sort id\n")
        result = subprocess.run(command + ["-in", str(wrapper), *args, "-log", "log.lammps",
                                           "-screen", "none", "-nocite"],
                                cwd=tmp, env=env, capture_output=True, text=True)
        if result.returncode != 0:
            log = (pathlib.Path(tmp) / "log.lammps").read_text()[-2000:]
            raise RuntimeError(f"{script} {variables}: {log}")
        frames = read_dump(pathlib.Path(tmp) / "final.dump")
        frame = frames[max(frames)]
    law = variables.get("law", "ip4")
    return {"scene": script[3:], "law": law, "U": U, "L": L, "meaning": meaning,
            "T": moving_temperature(frame, Lx, Ly), "wall_s": time.time() - start,
            "family": family if isinstance(family, str) else "ip2"}


def numbers(row, fluid_rows):
    """(nu, c_T, Re, Ma, outside): nu and Re are NaN where the scene's temperature is outside
    the range the viscosity was measured over (a fit is no guide there: colder, the
    matter freezes)."""
    if row["family"] == "ip2":
        _, _, Z, Dv = fluid_properties.LAWS["ip2"]
        nu = math.pi * Z * Dv ** 4 / 32.0
        c = math.sqrt(max(row["T"], 1e-12))
        outside = False
    else:
        law = "ip1" if row["law"] == "ip1" else "ip4"
        eta_at, span = fluid_properties.viscosity_fit(fluid_rows, law)
        nu = eta_at(row["T"])
        c = fluid_properties.summary(fluid_rows)[law]["c"]
        outside = not span[0] <= row["T"] <= span[1]
        if outside:
            nu = math.nan
    return nu, c, row["U"] * row["L"] / nu, row["U"] / c, outside


def of_scene(scene):
    """The committed row of the flow scene `scene`, and its numbers (numbers())."""
    row = next(r for r in read_csv() if r["scene"] == scene)
    return row, numbers(row, fluid_properties.read_csv())


COLUMNS = ["scene", "law", "U", "L", "meaning", "T", "family", "wall_s"]


def read_csv():
    with open(CSV) as f:
        return [{k: (float(v) if k in ("U", "L", "T", "wall_s") else v) for k, v in r.items()}
                for r in csv.DictReader(f)]


def gallery_lines(rows, elapsed=None):
    fluid_rows = fluid_properties.read_csv()
    table = ["| scene | law | U | L | U, L are | T at the end | nu(T) | c_T | Re = U L / nu | "
             "Ma = U / c_T |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        nu, c, re, ma, outside = numbers(r, fluid_rows)
        _, span = fluid_properties.viscosity_fit(fluid_rows, "ip1" if r["law"] == "ip1" else "ip4")
        viscous = (f"T outside the measured {span[0]:.3f}-{span[1]:.3f} | |" if outside else
                   f"{nu:.3f} | {re:.0f} |")
        table.append(f"| {r['scene']} | {r['law']} | {r['U']:g} | {r['L']:g} | {r['meaning']} | "
                     f"{r['T']:.3f} | {c:.2f} | {viscous} {ma:.2f} |")
    table[0] = ("| scene | law | U | L | U, L are | T at the end | c_T | nu(T) | Re = U L / nu | "
                "Ma = U / c_T |")
    subsonic = [r for r in rows if numbers(r, fluid_rows)[3] <= 0.3]
    mach = [numbers(r, fluid_rows)[3] for r in rows]
    took = run_time(elapsed, sum(r["wall_s"] for r in rows))
    return section("flow-numbers", "python/meso_luciani/studies/flow_numbers.py", [
        "## flow-numbers: the Reynolds and Mach numbers of the flow scenes", "",
        "Every flow scene run as shipped; its thermal temperature at the end (the moving "
        "particles' velocities about the mean of 4 x 4 cells), its viscosity at that "
        "temperature and its sound speed from the fluid-properties section.  The laws with "
        "springs and Z (K 5, De 1.2, Dv 0.8, Z 0.05 to 0.3) take IP4's viscosity curve, its "
        "dashpots carrying under 1% of it; IP1 its own; IP2's viscosity is its dashpots', its "
        "sound speed sqrt(T).  "
        "Not here: gas-jets, a dilute gas whose viscosity and sound speed no study here "
        "measures.", "",
        f"`PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies flow-numbers` "
        f"({took}).", "", *table, "",
        f"{len(subsonic)} of the {len(rows)} flows run at Ma 0.3 or below; their Mach numbers "
        f"are {min(mach):.2f} to {max(mach):.1f}.  The scenes were set up before their sound "
        "speed was measured, at U = 1 to 3: the laws with springs run transonic or "
        "supersonic, and IP2, whose dashpots cool it to an almost pressureless state, "
        "hypersonic.  What they show are compressible flows.  Where a scene ends outside the "
        "temperatures the viscosity was measured at, no Reynolds number is given.  The scenes "
        "stay as shipped, fast pictures of the paper's claims; the measurements of these flows "
        "run slower: the growth against linear theory (kelvin-helmholtz-theory) at Ma 0.3, the "
        "Strouhal sweep (von-karman-strouhal) and the jet's spreading "
        "(jet-into-medium-spreading) at Ma 0.5, because a particle fluid's kinetic viscosity "
        "floor makes Re 150 at Ma 0.3 cost 16 times that sweep (the von-karman-strouhal "
        "section).", ""])


def write_csv(rows):
    write_rows(CSV, COLUMNS, rows)


class FlowNumbers(Study):
    name = "flow-numbers"

    def jobs(self, args, done):
        return SCENES

    def run(self, entry):
        return run_scene(entry, self.command, self.env)

    def read(self):
        return read_csv()

    def write(self, rows):
        write_csv(rows)

    def section(self, rows, elapsed):
        return gallery_lines(rows, elapsed)


STUDY = FlowNumbers()
gallery_section, main = STUDY.gallery_section, STUDY.main


if __name__ == "__main__":
    main()
