# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The explorer's scenes: the short 2d forms of the shipped examples, as LAMMPS commands.

Each scene is data: a box, how its matter is made, and the law's starting parameters.  The
sliders then move K, Z, De, Dv, the ambient viscosity and gravity of the running simulation.
"""

from dataclasses import dataclass, field

from .. import presets
from ..timestep import safe_timestep

# What the page may set, with its range: (low, high).  Anything else is rejected.
PARAMETERS = {
    "K": (0.1, 1.0e7),        # elasticity
    "Z": (0.0, 1.0e4),        # viscosity
    "De": (0.3, 3.0),         # elastic threshold
    "Dv": (0.0, 6.0),         # viscous threshold
    "ambient": (0.0, 20.0),   # fix viscous
    "gravity": (0.0, 20.0),
    "dt": (1.0e-5, 0.1),
}


@dataclass
class Scene:
    name: str
    title: str
    example: str                       # the examples/ directory it is the short form of
    params: dict                       # K Z De Dv ambient gravity dt
    box: tuple                         # Lx, Ly
    periodic_y: bool = False
    matter: str = ""                   # commands that make the atoms (after the box exists)
    feed: str = ""                     # commands that keep feeding matter (deposit), if any
    extra: dict = field(default_factory=dict)

    def ground_law(self, params):
        """(K, De, Z, Dv) of its ground: the scene's own, or the preset floor of
        meso_luciani.presets.floor_law under `params` (extra floor: 'preset')."""
        if self.extra.get("floor") == "preset":
            return presets.floor_law(params)
        return (self.extra.get("ground_K", 2000), 1.0, self.extra.get("ground_Z", 20), 1.0)

    def setup(self, params, log_every=0):
        """The commands that build the scene with `params` (K Z De Dv ambient gravity dt)."""
        p = dict(self.params, **params)
        Lx, Ly = self.box
        ground = "" if self.periodic_y else ground_fix(*self.ground_law(p))
        lines = [
            "units lj", "dimension 2", "atom_style atomic", "atom_modify map array",
            f"boundary p {'p' if self.periodic_y else 'f'} p", "comm_modify vel yes",
            f"region box block 0 {Lx} 0 {Ly} -0.5 0.5", "create_box 1 box", "mass 1 1.0",
            self.matter,
            "pair_style meso/visco-elastic dtcheck no",
            pair_coeff(p),
            ground,
            self.feed,
            gravity_fix(p["gravity"]),
            ambient_fix(p["ambient"]),
            "fix move all nve",
            "fix flat all enforce2d",
            "" if self.periodic_y else "fix lid all wall/reflect yhi EDGE",
            f"timestep {p['dt']!r}",
            "compute links all meso/contacts",
            "thermo_style custom step atoms ke",
            "thermo_modify lost ignore norm no",   # lost atoms are the explorer's to report
            f"thermo {log_every or 1000000000}",
            "run 0 post no",
        ]
        return "\n".join(line for line in lines if line)


def ground_fix(K, De, Z, Dv):
    return f"fix ground all meso/ground y 0.0 0.5 {K!r} {De!r} {Z!r} {Dv!r} dtcheck no"


def pair_coeff(p):
    return f"pair_coeff * * {p['K']!r} {p['De']!r} {p['Z']!r} {p['Dv']!r}"


def gravity_fix(g):
    return f"fix fall all gravity {g!r} vector 0 -1 0"


def ambient_fix(a):
    return f"fix air all viscous {a!r}"


def centred_column(Lx, width, height, seed=7):
    x0 = 0.5 * Lx - 0.5 * width
    return ("lattice sq 1.0\n"
            f"region column block {x0} {x0 + width} 0.5 {height + 0.5} -0.5 0.5 units box\n"
            "create_atoms 1 region column\n"
            f"displace_atoms all random 0.05 0.05 0 {seed} units box")


def nozzle(Lx, Ly, every, total, speed, seed=11):
    return (f"region nozzle block {0.5 * Lx - 1.5} {0.5 * Lx + 1.5} {Ly - 4} {Ly - 2} -0.1 0.1 "
            "units box\n"
            f"fix feed all deposit {total} 1 {every} {seed} region nozzle near 0.9 attempt 20 "
            f"vx 0 0 vy -{speed} -{speed}")


def blob(Lx, radius, drop=4.0, seed=4242):
    """A close-packed disk of spacing 1 (hex), `drop` above the ground: drop-a-blob's."""
    return (f"lattice hex {2 / 3 ** 0.5!r}\n"
            f"region blob sphere {0.5 * Lx} {drop + radius} 0 {radius} units box\n"
            "create_atoms 1 region blob\n"
            f"displace_atoms all random 0.05 0.05 0 {seed} units box")


def preset_params(name, gravity=1.0):
    """A scene's starting parameters from a named preset, at the time step it takes on the
    preset's floor."""
    p = presets.load(name)
    law = {key: p[key] for key in presets.LAW}
    K_floor, _, Z_floor, _ = presets.floor_law(p)
    dt = safe_timestep(p["K"], p["Z"], p["De"], p["Dv"], ground=(K_floor, Z_floor))
    return dict(law, gravity=gravity, dt=dt)


def make_scenes(particles=None):
    """The scene table.  `particles` sizes the granular column (width x height ~ particles)."""
    if particles:
        height = max(4, int(round((particles / 2.0) ** 0.5)))
        width = max(4, int(round(particles / height)))
    else:
        width, height = 16, 32
    column_box = (max(120.0, 6.0 * width), max(40.0, 1.5 * height + 8))
    return {s.name: s for s in [
        Scene("granular-column", "Granular column (IP3, K 2000)", "granular-column",
              {"K": 2000.0, "Z": 20.0, "De": 1.0, "Dv": 1.0, "ambient": 0.5, "gravity": 1.0,
               "dt": 0.002},
              column_box, matter=centred_column(column_box[0], width, height)),
        Scene("pour", "Pour on the ground (IP1 grains from a jet)", "granular-pile",
              {"K": 2000.0, "Z": 10.0, "De": 1.0, "Dv": 1.0, "ambient": 0.5, "gravity": 1.0,
               "dt": 0.002},
              (80.0, 40.0), feed=nozzle(80.0, 40.0, 40, 100000, 2.0)),
        Scene("fluid-to-granular", "Fluid to granular (IP3, start fluid: K 30)",
              "fluid-to-granular",
              {"K": 30.0, "Z": 2.4, "De": 1.0, "Dv": 1.0, "ambient": 0.5, "gravity": 1.0,
               "dt": 0.005},
              (120.0, 40.0), matter=centred_column(120.0, 12, 24)),
        Scene("paste-extrusion", "Paste extrusion (IP5, Rs = 3)", "paste-on-ground",
              {"K": 1000.0, "Z": 10.0, "De": 1.0, "Dv": 3.0, "ambient": 0.5, "gravity": 1.0,
               "dt": 0.002},
              (80.0, 40.0), feed=nozzle(80.0, 40.0, 60, 100000, 2.0, seed=13)),
        Scene("drop-a-blob", "Drop a blob (a preset: toothpaste to start)", "drop-a-blob",
              preset_params("toothpaste"), (128.0, 32.0), matter=blob(128.0, 8.0),
              extra={"floor": "preset"}),
        Scene("kelvin-helmholtz", "Kelvin-Helmholtz shear layer (IP4, periodic)",
              "kelvin-helmholtz",
              {"K": 5.0, "Z": 0.3, "De": 1.2, "Dv": 0.8, "ambient": 0.0, "gravity": 0.0,
               "dt": 0.01},
              (80.0, 40.0), periodic_y=True,
              matter=("lattice sq 1.0\ncreate_atoms 1 box\n"
                      "displace_atoms all random 0.1 0.1 0 2024 units box\n"
                      "velocity all create 0.01 2024 loop geom\n"
                      "region upper block INF INF 10 30 INF INF units box\n"
                      "group upper region upper\ngroup lower subtract all upper\n"
                      "velocity upper set 1.0 NULL NULL sum yes units box\n"
                      "velocity lower set -1.0 NULL NULL sum yes units box\n"
                      "variable kick atom 0.1*sin(2*PI*2*x/80)*(exp(0-((y-10)/2)^2)"
                      "+exp(0-((y-30)/2)^2))\n"
                      "velocity all set NULL v_kick NULL sum yes units box")),
    ]}


SCENES = make_scenes()
