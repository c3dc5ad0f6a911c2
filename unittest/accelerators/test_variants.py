# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The /kk and /omp variants on what the examples do not all reach: which style ran, the
specialised and general kernels under each KOKKOS neighbour-list setting, crossing resolved,
size radius, fix adapt, restart and write_data, and bad input (MESO_KOKKOS_LMP as in
test_examples_accelerated.py)."""
import pytest

from accelerated import run_lmp, thermo
KK = ["-k", "on", "t", "2", "-sf", "kk"]
OMP = ["-sf", "omp", "-pk", "omp", "2"]

# Two types, every kind of pair: a four-parameter 1 1, a piecewise 2 2 (a soft repulsion and a
# viscous shell), and 1 2 mixed or set on its own; a ground under all; sizes from the radii.
SCENE = """units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p f p
comm_modify vel yes
region box block 0 16 0 16 -0.5 0.5
create_box 2 box
lattice sq 1.0
region blk block 1 15 1 12 -0.1 0.1 units box
create_atoms 1 region blk
set type 1 type/fraction 2 0.4 4343
displace_atoms all random 0.15 0.15 0 4242 units box
set type 1 diameter 0.9
set type 2 diameter 1.2
set group all density 1.0
velocity all create 2.0 777 dist gaussian loop geom
pair_style meso/visco-elastic ${pair_settings}
pair_coeff 1 1 2000 1.0 10 1.0
pair_coeff 2 2 elastic 1500 1.0 0 1.0 elastic -50 1.3 1.0 1.3 viscous 3 0 1.2
pair_coeff 1 2 1000 1.1 5 1.2
fix floor all meso/ground y 0.0 0.5 2000 0.75 5 0.75 ${ground_settings}
fix move all nve/sphere
fix fall all gravity 1.0 vector 0 -1 0
fix flat all enforce2d
neigh_modify delay 0 every 1 check yes
compute contacts all meso/contacts
compute sum all reduce sum c_contacts[1] c_contacts[2]
thermo_style custom step ke pe press f_floor f_floor[4] c_sum[1] c_sum[2]
thermo_modify format float %.15g
thermo 50
timestep 0.001
"""


def lmp(tmp_path, name, script, flags, ranks=1, check=True):
    (tmp_path / f"{name}.in").write_text(script)
    returncode, log = run_lmp(tmp_path / name, tmp_path / f"{name}.in", flags, ranks)
    if check:
        assert returncode == 0, (name, log[-3000:])
    return returncode, log


def values(log):
    return [row for _, row in thermo(log)]


def assert_same_thermo(a, b, what, rtol=1e-10):
    assert len(a) == len(b) and len(a) > 1, what
    for row_a, row_b in zip(a, b):
        for x, y in zip(row_a, row_b):
            assert abs(x - y) <= rtol * max(abs(y), 1e-300) or x == y, (what, row_a, row_b)


def scene(pair_settings="", ground_settings="", extra="", steps=200):
    return (SCENE.replace("${pair_settings}", pair_settings)
            .replace("${ground_settings}", ground_settings) + extra + f"run {steps}\n")


def test_the_suffixes_select_the_variants(tmp_path):
    """The log names the styles that ran (the neighbour list's requester, `info fixes`):
    without the variants, -sf would quietly run the plain styles and every comparison below
    would compare the plain styles with themselves."""
    script = scene(steps=10) + "info fixes out log\n"
    _, omp_log = lmp(tmp_path, "omp", script, OMP)
    _, kk_log = lmp(tmp_path, "kk", script, KK)
    assert "pair meso/visco-elastic/omp," in omp_log, omp_log[-3000:]
    assert "style = meso/ground/omp" in omp_log, omp_log[-3000:]
    assert "pair meso/visco-elastic/kk," in kk_log, kk_log[-3000:]
    assert "style = meso/ground/kk" in kk_log, kk_log[-3000:]


@pytest.mark.parametrize("pair_settings,ground_settings", [
    ("", ""),
    ("crossing resolved", "crossing resolved"),
    ("size radius", ""),
    ("size radius crossing resolved kernel general", "crossing resolved"),
    ("dtcheck warn every 20", ""),
], ids=["plain", "crossing", "sized", "sized-crossing-general", "network-advice"])
def test_variants_match_the_plain_styles(tmp_path, pair_settings, ground_settings):
    """Forces, energies, pressure, the ground's sums and the contact counts of every variant
    and KOKKOS list setting equal the plain run's to 1e-10 over 200 steps."""
    script = scene(pair_settings, ground_settings)
    _, plain = lmp(tmp_path, "plain", script, [])
    reference = values(plain)
    for name, flags, ranks in [
            ("omp", OMP, 1),
            ("kk-half-newton", KK + ["-pk", "kokkos", "neigh", "half", "newton", "on"], 1),
            ("kk-half-newton-off", KK + ["-pk", "kokkos", "neigh", "half", "newton", "off"], 1),
            ("kk-full", KK + ["-pk", "kokkos", "neigh", "full", "newton", "off"], 1),
            ("kk-2ranks", ["-k", "on", "t", "1", "-sf", "kk"], 2)]:
        _, log = lmp(tmp_path, name, script, flags, ranks)
        assert_same_thermo(values(log), reference, name)
        if "every 20" in pair_settings:
            assert log.count("the contact network's critical time step") == \
                plain.count("the contact network's critical time step"), name


def test_ground_with_a_region_under_kk(tmp_path):
    """fix meso/ground/kk with the region keyword walks on the host (a region is a host
    object): the same numbers as the plain fix, on a ground that is only part of the floor."""
    script = scene().replace(
        "fix floor all meso/ground y 0.0 0.5 2000 0.75 5 0.75 ",
        "region strip block 4 12 INF INF INF INF units box\n"
        "fix bottom all wall/reflect ylo EDGE\n"
        "fix floor all meso/ground y 0.0 0.5 2000 0.75 5 0.75 region strip ")
    assert "region strip" in script
    reference = values(lmp(tmp_path, "plain", script, [])[1])
    assert reference[-1][4] != 0.0, "the scene must touch the ground"
    assert_same_thermo(values(lmp(tmp_path, "kk", script, KK)[1]), reference, "kk")


def test_host_styles_beside_the_variants(tmp_path):
    """fix meso/nve and compute meso/contacts have no variant: under -sf kk they run on the
    host, LAMMPS syncing the atoms to them (the examples cover the bond style and its state
    fix).  The same numbers as the plain run: fails if a host style read stale data."""
    script = scene("crossing resolved").replace("fix move all nve/sphere", "fix move all meso/nve")
    reference = values(lmp(tmp_path, "plain", script, [])[1])
    assert_same_thermo(values(lmp(tmp_path, "kk", script, KK)[1]), reference, "kk")
    assert_same_thermo(values(lmp(tmp_path, "omp", script, OMP)[1]), reference, "omp")


def test_fix_adapt_reaches_the_device(tmp_path):
    """fix adapt ramps K of 1 1 (and so of the mixed 1 2): the table is uploaded again when it
    changes.  Fails if the /kk kernel kept the table of the run's start."""
    extra = ("variable k equal ramp(2000,200)\n"
             "fix ad all adapt 1 pair meso/visco-elastic K 1 1 v_k reset no\n")
    script = scene(extra=extra)
    reference = values(lmp(tmp_path, "plain", script, [])[1])
    assert_same_thermo(values(lmp(tmp_path, "kk", script, KK)[1]), reference, "kk")
    assert_same_thermo(values(lmp(tmp_path, "omp", script, OMP)[1]), reference, "omp")


def test_restart_and_data_files_under_kk(tmp_path):
    """A /kk run continued from its restart file, and one from its data file (pair ij), go on
    as the plain styles do from theirs."""
    first = scene(steps=100) + ("write_restart state.restart\n"
                                "write_data state.data pair ij\n")
    again = """read_restart ../{name}/state.restart
comm_modify vel yes
fix floor all meso/ground y 0.0 0.5 2000 0.75 5 0.75
fix move all nve/sphere
fix fall all gravity 1.0 vector 0 -1 0
fix flat all enforce2d
neigh_modify delay 0 every 1 check yes
thermo_style custom step ke pe press f_floor f_floor[4]
thermo_modify format float %.15g
thermo 50
timestep 0.001
run 100
"""
    for name, flags in [("plain", []), ("kk", KK)]:
        lmp(tmp_path, name, first, flags)
    restarted = {name: values(lmp(tmp_path, f"{name}-again", again.format(name=name), flags)[1])
                 for name, flags in [("plain", []), ("kk", KK)]}
    assert_same_thermo(restarted["kk"], restarted["plain"], "restart")
    data = again.replace("read_restart ../{name}/state.restart",
                         "atom_style sphere\ndimension 2\nboundary p f p\n"
                         "pair_style meso/visco-elastic\nread_data ../{name}/state.data")
    from_data = {name: values(lmp(tmp_path, f"{name}-data", data.format(name=name), flags)[1])
                 for name, flags in [("plain", []), ("kk", KK)]}
    assert_same_thermo(from_data["kk"], from_data["plain"], "data file")


BAD_INPUT = [
    ("pair_coeff 1 1 -5 1.0 0 0", "K must be >= 0 in the four-parameter form, got -5"),
    ("pair_coeff 1 1 2000 1.0 -1 1.0", "Z must be >= 0 (a negative viscosity pumps energy in)"),
    ("pair_coeff 1 1 elastic 10 1 1.2 1.1", "a piece needs Dlo < Dhi, got Dlo=1.2 Dhi=1.1"),
    ("pair_coeff 1 1 1e308 1e300 0 0", "beyond double precision"),
]


@pytest.mark.parametrize("line,message", BAD_INPUT, ids=[m[:20] for _, m in BAD_INPUT])
def test_bad_input_gives_the_plain_styles_error(tmp_path, line, message):
    script = scene(steps=0).replace("run 0\n", line + "\nrun 0\n")
    for name, flags in [("plain", []), ("kk", KK), ("omp", OMP)]:
        rc, log = lmp(tmp_path, name, script, flags, check=False)
        assert rc != 0 and message in log, (name, log[-1500:])
