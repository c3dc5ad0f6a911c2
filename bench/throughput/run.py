#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Throughput of pair_style meso/visco-elastic side by side with LAMMPS's own styles.

Every comparison runs in this one invocation, on this machine, one after the other; the table
gives ratios of loop times (and the raw loop times, atom-steps per second and the machine).

Run:  /usr/bin/python3 bench/throughput/run.py [OUTDIR] [--quick] [--groups=G1,G2]
(about 10 minutes; --groups keeps only the named groups).  Writes OUTDIR/throughput.md and
throughput.csv (default build/bench/throughput).  The chute reads data.chute from the LAMMPS
source tree that `make` unpacked (not committed).  Runs are in Debian's LAMMPS 29Sep2021 through
build/lmp-meso, except the "chute 29Aug2024" group: LAMMPS 29Aug2024 built by
`make plugin-lammps`, its lmp with `plugin load`, for its pair_style granular; and the
"accelerators" group: the KOKKOS + OPENMP LAMMPS 29Aug2024 of `make kokkos-lammps` (this package
in-tree), the /kk (Kokkos OpenMP backend) and /omp variants on 2 threads against the plain styles
on 2 MPI ranks, ours and LAMMPS's gran/hooke/history, on the chute and on a 3d pile of 1M grains.
"""

import csv
import glob
import math
import os
import platform
import re
import subprocess
import sys
import tempfile

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
BUILD = os.environ.get("MESO_LUCIANI_BUILD", os.path.join(ROOT, "build"))
LMP = os.path.join(BUILD, "lmp-meso")
QUICK = "--quick" in sys.argv
GROUPS = next((a.split("=", 1)[1].split(",") for a in sys.argv if a.startswith("--groups=")), None)
MPI_ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1", OMP_NUM_THREADS="1")


def lammps_bench_dir():
    source = open(os.path.join(BUILD, "lammps-source-dir")).read().strip()
    return os.path.normpath(os.path.join(source, "..", "bench"))


def lammps_2024():
    """The lmp of the PLUGIN LAMMPS 29Aug2024 (make plugin-lammps), and the plugin built for it."""
    folder = open(os.path.join(BUILD, "plugin-lammps-dir")).read().strip()
    return os.path.join(folder, "lmp"), os.path.join(BUILD, "plugin-lammps", "mesolucianiplugin.so")


def kokkos_lammps():
    """The lmp of the in-tree build with KOKKOS and OPENMP (make kokkos-lammps / make test)."""
    for folder in open(os.path.join(BUILD, "intree-lammps-dirs")).read().split():
        cache = open(os.path.join(folder, "CMakeCache.txt")).read()
        if re.search(r"^PKG_KOKKOS:BOOL=(ON|on|1)$", cache, re.M):
            return os.path.join(folder, "lmp")
    raise SystemExit("no KOKKOS in-tree build: run `make kokkos-lammps` first")


def run(script, nprocs=1, lammps="29Sep2021"):
    """Run a script with lmp-meso (29Sep2021), with 29Aug2024's lmp after a `plugin load`, or
    with the KOKKOS in-tree lmp and the flags after "kokkos" ("kokkos -sf omp -pk omp 2");
    return the numbers of its log."""
    lmp, env, flags = LMP, MPI_ENV, []
    if lammps.startswith("kokkos"):
        lmp, flags = kokkos_lammps(), lammps.split()[1:]
        env = dict(MPI_ENV, OMP_PROC_BIND="false", OMP_NUM_THREADS="1")
    if lammps == "29Aug2024":
        lmp, plugin = lammps_2024()
        script = f"plugin load {plugin}\n" + script
        env = dict(MPI_ENV, LD_LIBRARY_PATH=os.path.dirname(lmp))
    with tempfile.TemporaryDirectory() as work:
        with open(os.path.join(work, "in.bench"), "w") as out:
            out.write(script)
        cmd = [lmp, "-in", "in.bench", "-log", "log.lammps", "-screen", "none", "-nocite"] + flags
        if nprocs > 1:
            cmd = ["mpirun", "--allow-run-as-root", "-np", str(nprocs), *cmd]
        result = subprocess.run(cmd, cwd=work, env=env, capture_output=True, text=True)
        log = open(os.path.join(work, "log.lammps")).read()
    if result.returncode != 0:
        raise RuntimeError(f"run failed:\n{log[-3000:]}")
    loops = re.findall(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", log)
    loop, procs, steps, atoms = loops[-1]
    pair = re.findall(r"^Pair\s+\|\s+\S+\s+\|\s+(\S+)", log, re.M)
    neigh = re.findall(r"Total # of neighbors = (\d+)", log)
    memory = re.findall(r"memory allocation \(min/avg/max\) = \S+ \| (\S+) \| \S+ Mbytes", log)
    builds = re.findall(r"Neighbor list builds = (\d+)", log)
    modify = re.findall(r"^Modify\s+\|\s+\S+\s+\|\s+(\S+)", log, re.M)
    neigh_time = re.findall(r"^Neigh\s+\|\s+\S+\s+\|\s+(\S+)", log, re.M)
    return dict(loop=float(loop), steps=int(steps), atoms=int(atoms),
                pair=float(pair[-1]) if pair else float("nan"),
                neighbors=int(neigh[-1]) if neigh else 0,
                memory_mb=float(memory[-1]) if memory else float("nan"),
                builds=int(builds[-1]) if builds else 0,
                modify=float(modify[-1]) if modify else float("nan"),
                neigh=float(neigh_time[-1]) if neigh_time else float("nan"))


REPEATS = 1 if QUICK else 3


def best(script, nprocs=1):
    """The fastest of REPEATS runs: the machine is shared, and noise only ever adds time."""
    return min((run(script, nprocs) for _ in range(REPEATS)), key=lambda r: r["loop"])


# --- the chute of LAMMPS's bench/in.chute ---------------------------------------------------

CHUTE_STEPS = 200 if QUICK else 1000
KN, GAMMA_N = 200000.0, 50.0
MASS = math.pi / 6.0                       # diameter 1, density 1 in data.chute
Z = 0.5 * MASS * GAMMA_N                   # Z = meff gamma_n for equal masses


def chute(pair_lines, integrator="nve/sphere", base="frozen"):
    head = f"""units lj
atom_style sphere
boundary p p fs
newton off
comm_modify vel yes
read_data {lammps_bench_dir()}/data.chute
{pair_lines}
neighbor 0.1 bin
neigh_modify every 1 delay 0
timestep 0.0001
group bottom type 2
group active subtract all bottom
"""
    if base == "frozen":
        head += "neigh_modify exclude group bottom bottom\nfix 2 bottom freeze\n"
    else:    # the base replaced by the virtual ground, as dense, just below the lowest grains
        head += ("delete_atoms group bottom\n"
                 f"fix 2 active meso/ground z 0.1 0.94 {KN} 1.0 {Z} 1.0 dtcheck no\n")
    return head + f"""fix 1 active gravity 1.0 chute 26.0
fix 3 active {integrator}
thermo 1000
run {CHUTE_STEPS}
"""


GRAN_HISTORY = "pair_style gran/hooke/history 200000.0 NULL 50.0 NULL 0.5 0\npair_coeff * *"
GRAN_NORMAL = "pair_style gran/hooke 200000.0 0.0 50.0 0.0 0.0 0\npair_coeff * *"
MESO_IP3 = f"pair_style meso/visco-elastic dtcheck no\npair_coeff * * {KN} 1.0 {Z} 1.0"
MESO_IP3_GENERAL = MESO_IP3.replace("dtcheck no", "dtcheck no kernel general")
ZERO = "pair_style zero 1.0\npair_coeff * *"
# pair_style granular (the modern granular style) with in.chute's model: Hooke normal spring and
# damping proportional to the effective mass; with history-dependent tangential friction as
# in (a) (kt = 2/7 kn, gamma_t = gamma_n / 2, mu 0.5), and with no tangential force at all,
# which is what IP3 computes (unittest/python/test_granular_coincident.py: equal to round-off).
GRANULAR_HISTORY = ("pair_style granular\npair_coeff * * hooke 200000.0 50.0 tangential "
                    "linear_history 57142.857 0.5 0.5 damping mass_velocity")
GRANULAR_NORMAL = ("pair_style granular\npair_coeff * * hooke 200000.0 50.0 tangential "
                   "linear_nohistory 0 0 damping mass_velocity")
# Frictional grains with Luciani's viscous link beyond contact (examples/moist-frictional): the
# frictional granular style of (a) overlaid with this style's piecewise link from contact to 1.2
# grain diameters, Z the contacts' own normal damping (doc/pair_meso_visco_elastic.rst).
OVERLAY = ("pair_style hybrid/overlay granular meso/visco-elastic dtcheck no\n"
           "pair_coeff * * granular hooke 200000.0 50.0 tangential linear_history 57142.857 "
           f"0.5 0.5 damping mass_velocity\npair_coeff * * meso/visco-elastic viscous {Z} 1.0 1.2")

# --- LAMMPS's bench/in.lj melt, for the simplest pair styles -------------------------------


def melt(pair_lines, cells=20, steps=None, comm="", dim=3):
    """LAMMPS's bench/in.lj melt (fcc at 0.8442), or in 2d its counterpart: a hexagonal sheet
    at about the same nearest distance."""
    steps = steps or (100 if QUICK else 400)
    if dim == 3:
        lattice = "fcc 0.8442"
        box = f"region box block 0 {cells} 0 {cells} 0 {cells}"
        flat = ""
    else:
        lattice = "hex 0.9"
        box = f"region box block 0 {cells} 0 {cells} -0.5 0.5"
        flat = "fix 2 all enforce2d"
    header = "units lj\n" + ("dimension 2\n" if dim == 2 else "")
    return header + f"""atom_style atomic
{comm}
lattice {lattice}
{box}
create_box 1 box
create_atoms 1 box
mass 1 1.0
velocity all create 1.44 87287 loop geom
{pair_lines}
neighbor 0.3 bin
neigh_modify delay 0 every 20 check no
fix 1 all nve
{flat}
run {steps}
"""


def pile(pair_lines, integrator="nve", side=100):
    """A 3d pile of side^3 grains of diameter 1 on a simple cubic lattice 0.98 apart (every
    neighbour pressed in), under gravity on a reflecting floor: 1M grains at side 100."""
    steps = 10 if QUICK else 40
    return f"""units lj
atom_style sphere
boundary p p fm
newton off
comm_modify vel yes
lattice sc 1.0 spacing 0.98 0.98 0.98
region box block 0 {side} 0 {side} 0 {side + 5}
create_box 1 box
region grains block 0 {side} 0 {side} 0 {side}
create_atoms 1 region grains
set group all diameter 1.0
set group all density 1.0
{pair_lines}
neighbor 0.1 bin
neigh_modify every 1 delay 0
timestep 0.0001
fix 1 all gravity 1.0 vector 0 0 -1
fix 2 all wall/reflect zlo EDGE
fix 3 all {integrator}
thermo {steps}
run {steps}
"""


# Side by side on 2 cores: the plain styles on 2 MPI ranks, the OPENMP and KOKKOS (OpenMP
# backend) variants on 2 threads of 1 rank, this package's and LAMMPS's granular peer's.
ACCELERATED = [
    ("plain, 2 MPI ranks", 2, "kokkos"),
    ("/omp, 2 threads", 1, "kokkos -sf omp -pk omp 2"),
    ("/kk, 2 OpenMP threads", 1, "kokkos -k on t 2 -sf kk"),
]


def accelerator_runs():
    """The runs, each against the plain styles on 2 ranks, and rows that set this package's
    variants against LAMMPS's (a row without a script repeats the run it names)."""
    runs = []
    scenes = [("chute", chute)]
    if not QUICK:
        scenes.append(("pile 1M", pile))
    for scene, make in scenes:
        group = f"accelerators {scene}"
        for law, lines, integrator in [("gran/hooke/history", GRAN_HISTORY, "nve/sphere"),
                                       ("meso/visco-elastic IP3", MESO_IP3, "nve")]:
            plain = f"{law}, {ACCELERATED[0][0]}"
            for how, ranks, lammps in ACCELERATED:
                name = f"{law}, {how}"
                reference = (group, plain) if name != plain else None
                if law != "gran/hooke/history" and name == plain:
                    reference = (group, f"gran/hooke/history, {how}")
                runs.append((group, name, make(lines, integrator), ranks, reference, lammps))
        for how, _, lammps in ACCELERATED[1:]:
            runs.append((group, f"meso/visco-elastic IP3, {how} / gran/hooke/history, {how}",
                         None, f"meso/visco-elastic IP3, {how}",
                         (group, f"gran/hooke/history, {how}"), lammps))
    return runs


def plan():
    """Every run of the benchmark: (group, name, script, ranks, reference name or None)."""
    runs = [
        ("chute", "(a) gran/hooke/history, in.chute", chute(GRAN_HISTORY), 1, None),
        ("chute", "(b) meso/visco-elastic IP3, frozen base", chute(MESO_IP3, "nve"), 1,
         ("chute", "(a)")),
        ("chute", "(b) with kernel general (all effects compiled)", chute(MESO_IP3_GENERAL, "nve"),
         1, ("chute", "(a)")),
        ("chute", "zero: pair_style zero 1.0, nve/sphere", chute(ZERO), 1, ("chute", "(a)")),
        ("chute", "zero: pair_style zero 1.0, nve", chute(ZERO, "nve"), 1, ("chute", "(a)")),
        ("chute-ground", "(b) with the base as fix meso/ground", chute(MESO_IP3, "nve", base="ground"),
         1, ("chute", "(a)")),
        ("gran/hooke", "gran/hooke kn 0 gamma_n 0 0 0, nve", chute(GRAN_NORMAL, "nve"), 1, None),
        ("gran/hooke", "meso/visco-elastic IP3, nve", chute(MESO_IP3, "nve"), 1,
         ("gran/hooke", "gran/hooke kn")),
        ("lj/cut", "lj/cut 2.5 (bench/in.lj)", melt("pair_style lj/cut 2.5\npair_coeff 1 1 1.0 1.0 2.5"),
         1, None),
        ("lj/cut", "lj/cut/opt 2.5", melt("pair_style lj/cut/opt 2.5\npair_coeff 1 1 1.0 1.0 2.5"), 1,
         ("lj/cut", "lj/cut 2.5")),
        ("lj/cut", "meso/visco-elastic IP1 K=1 De=2.5",
         melt("pair_style meso/visco-elastic dtcheck no\npair_coeff 1 1 1.0 2.5 0 0"), 1, ("lj/cut", "lj/cut/opt")),
        ("lj/cut", "meso/visco-elastic IP1, kernel general",
         melt("pair_style meso/visco-elastic dtcheck no kernel general\npair_coeff 1 1 1.0 2.5 0 0"), 1,
         ("lj/cut", "lj/cut/opt")),
        ("lj/cut", "meso/visco-elastic IP3 (viscous piece in use)",
         melt("pair_style meso/visco-elastic dtcheck no\npair_coeff 1 1 1.0 2.5 0.01 2.5",
              comm="comm_modify vel yes"), 1, ("lj/cut", "lj/cut/opt")),
    ]
    for rs in (1, 2, 3, 4):
        runs.append(("IP5 Rs", f"IP5 De=1 Dv={rs}",
                     melt(f"pair_style meso/visco-elastic dtcheck no\npair_coeff 1 1 20 1.0 0.05 {rs}",
                          cells=12, comm="comm_modify vel yes"), 1, None))
    ip3 = "pair_style meso/visco-elastic dtcheck no\npair_coeff 1 1 20 1.25 2 1.25"
    sizes = (1_000, 10_000, 100_000) if QUICK else (1_000, 10_000, 100_000, 1_000_000)
    for n in sizes:
        steps = max(10, int(2e6 / n)) if QUICK else max(20, int(2e7 / n))
        runs.append(("scaling 3d", f"{n:.0e} atoms", melt(ip3, cells=round((n / 4) ** (1 / 3)),
                                                         steps=steps, comm="comm_modify vel yes"),
                     1, None))
        runs.append(("scaling 2d", f"{n:.0e} atoms", melt(ip3, cells=round((n / 2) ** 0.5),
                                                         steps=steps, comm="comm_modify vel yes",
                                                         dim=2), 1, None))
    new = "chute 29Aug2024"
    runs += [
        (new, "(a) gran/hooke/history, in.chute", chute(GRAN_HISTORY), 1, None, "29Aug2024"),
        (new, "granular hooke, linear_history tangential", chute(GRANULAR_HISTORY), 1,
         (new, "(a)"), "29Aug2024"),
        (new, "granular hooke, no tangential force, nve", chute(GRANULAR_NORMAL, "nve"), 1,
         (new, "(a)"), "29Aug2024"),
        (new, "meso/visco-elastic IP3, nve (plugin load)", chute(MESO_IP3, "nve"), 1,
         (new, "(a)"), "29Aug2024"),
        (new, "meso/visco-elastic IP3 / granular without tangential force", None, 1,
         (new, "granular hooke, no"), "29Aug2024"),
    ]
    runs += [
        ("overlay", "granular hooke, linear_history tangential", chute(GRANULAR_HISTORY), 1, None),
        ("overlay", "the same + meso/visco-elastic viscous link to 1.2 (hybrid/overlay)",
         chute(OVERLAY), 1, ("overlay", "granular hooke")),
    ]
    runs += accelerator_runs()
    for n in ((32_000,) if QUICK else (32_000, 256_000)):
        steps = 20 if QUICK else max(20, int(4e7 / n))
        script = melt(ip3, cells=round((n / 4) ** (1 / 3)), steps=steps, comm="comm_modify vel yes")
        runs.append(("MPI", f"{n} atoms, 1 rank", script, 1, None))
        runs.append(("MPI", f"{n} atoms, 2 ranks", script, 2, ("MPI", f"{n} atoms, 1 rank")))
    runs = [r if len(r) == 6 else (*r, "29Sep2021") for r in runs]
    if GROUPS:
        runs = [r for r in runs if r[0] in GROUPS]
        if not runs:
            raise SystemExit(f"--groups={','.join(GROUPS)}: no such group")
    return runs


def main(outdir):
    os.makedirs(outdir, exist_ok=True)
    runs = plan()
    fastest = {}
    # Interleaved rounds, keeping each run's fastest: the machine is shared, and noise from
    # other work only ever adds time, in bursts that interleaving spreads over all runs.
    for round_ in range(REPEATS):
        for group, name, script, nprocs, _, lammps in runs:
            if script is None:    # a row that only compares two others
                continue
            result = run(script, nprocs, lammps)
            key = (group, name)
            if key not in fastest or result["loop"] < fastest[key]["loop"]:
                fastest[key] = result
            print(f"round {round_ + 1}/{REPEATS} {group:12s} {name:48s} loop {result['loop']:8.3f} s",
                  flush=True)

    rows = []
    def find(group, prefix):
        """The run of `group` whose name is `prefix`, or else the first that starts with it."""
        if (group, prefix) in fastest:
            return fastest[(group, prefix)]
        for (g, n), r in fastest.items():
            if g == group and n.startswith(prefix):
                return r
        return None

    base_rs = None
    for group, name, script, nprocs, reference, _ in runs:
        if script is None:    # repeats the run it names (nprocs), against another reference
            r = fastest[(group, nprocs if isinstance(nprocs, str)
                         else "meso/visco-elastic IP3, nve (plugin load)")]
        else:
            r = fastest[(group, name)]
        ref = find(*reference) if reference else None
        note = ""
        if group == "IP5 Rs":
            per_pair = r["pair"] / (r["steps"] * max(r["neighbors"], 1))
            base_rs = base_rs or per_pair
            note = (f"{r['neighbors'] / r['atoms']:.0f} neighbours/atom, {per_pair * 1e9:.2f} ns per "
                    f"pair, {per_pair / base_rs:.2f} x Rs=1")
        elif group.startswith("scaling"):
            note = (f"{r['loop'] / (r['atoms'] * r['steps']) * 1e9:.1f} ns per atom-step, "
                    f"{r['memory_mb'] * 1e6 / r['atoms']:.0f} bytes per atom")
        elif group == "MPI" and ref:
            note = f"parallel efficiency {ref['loop'] / (2 * r['loop']):.2f}"
        rows.append(dict(group=group, run=name, loop_s=r["loop"], pair_s=r["pair"],
                         neigh_s=r["neigh"], modify_s=r["modify"], builds=r["builds"],
                         steps=r["steps"], atoms=r["atoms"],
                         atom_steps_per_s=r["atoms"] * r["steps"] / r["loop"],
                         neighbors=r["neighbors"], memory_mb=r["memory_mb"],
                         ratio=r["loop"] / ref["loop"] if ref else float("nan"), note=note))
    if ("chute", "(a) gran/hooke/history, in.chute") in fastest:
        rows.append(pair_only_row(fastest, find))
    write(rows, outdir)


def pair_only_row(fastest, find):
    a = find("chute", "(a)")
    b = find("chute", "(b) meso")
    pair_ours = b["loop"] - find("chute", "zero: pair_style zero 1.0, nve")["loop"]
    pair_history = a["loop"] - find("chute", "zero: pair_style zero 1.0, nve/sphere")["loop"]
    return dict(group="chute", run="pair-only: ((b) - zero, nve) / ((a) - zero, nve/sphere)",
                loop_s=pair_ours, ratio=pair_ours / pair_history,
                note=f"{pair_ours:.3f} s against {pair_history:.3f} s")


def machine_line():
    cpu = "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{platform.node()}: {cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def write(rows, outdir):
    with open(os.path.join(outdir, "throughput.csv"), "w", newline="") as out:
        writer = csv.DictWriter(out, fieldnames=sorted({k for r in rows for k in r}))
        writer.writeheader()
        writer.writerows(rows)
    lines = [f"Machine: {machine_line()}", "",
             "| group | run | loop (s) | Pair (s) | Neigh (s), builds | Modify (s) | M atom-steps/s | ratio | note |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        rate = r.get("atom_steps_per_s")
        lines.append(f"| {r['group']} | {r['run']} | {r.get('loop_s', float('nan')):.3f} | "
                     f"{r.get('pair_s', float('nan')):.3f} | "
                     f"{r.get('neigh_s', float('nan')):.3f}, {r.get('builds', '')} | "
                     f"{r.get('modify_s', float('nan')):.3f} | "
                     f"{rate / 1e6 if rate else float('nan'):.2f} | {r['ratio']:.3f} | {r.get('note', '')} |")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(outdir, "throughput.md"), "w") as out:
        out.write(text)
    print(text)


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    main(args[0] if args else os.path.join(BUILD, "bench", "throughput"))
