# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The paper's claims against what is measured: the claims table of doc/gallery.md.

Each claim names its section of the paper, the gallery section that measures it and the test
that asserts it, and reads its numbers from that gallery section (which the scene's run or
the study's committed CSV wrote); its verdict follows from those numbers by the rule beside
it.  So the table changes when a measurement does, and a section whose wording no longer says
what a claim reads fails here, not silently.

    PYTHONPATH=python /usr/bin/python3 -m meso_luciani.claims     # rewrite the table in place

doc/figures/gallery.py writes it too, after every other section, and a study that puts its
section in the page writes it again (meso_luciani.docs.publish).
"""

import pathlib
import re

from meso_luciani.docs import replace_section, section

REPRODUCED, PARTIAL, CONTRADICTED, MISSING = ("reproduced", "partial", "contradicted",
                                              "missing")
VERDICTS = (REPRODUCED, PARTIAL, CONTRADICTED, MISSING)


class Unreadable(ValueError):
    """A gallery section no longer says what a claim reads from it."""


def part(page, heading):
    """The text of the page's section whose heading starts with `heading` (to the next
    heading of the same or a higher level)."""
    match = re.search(rf"^(#+) {re.escape(heading)}\b.*$", page, re.M)
    if not match:
        raise Unreadable(f"doc/gallery.md has no section '{heading}'")
    level = len(match.group(1))
    rest = page[match.end():]
    end = re.search(rf"^#{{1,{level}}} ", rest, re.M)
    return rest[:end.start()] if end else rest


def find(text, pattern, heading):
    """The groups of `pattern` in `text` (a section), as floats where they are numbers."""
    match = re.search(pattern, text, re.S)
    if not match:
        raise Unreadable(f"section '{heading}' no longer matches {pattern!r}")
    out = []
    for g in match.groups():
        try:
            out.append(float(g))
        except (TypeError, ValueError):
            out.append(g)
    return out


class Claim:
    """One row: the claim, the paper's section, the gallery section, the test (file::name)
    and read(page) -> (numbers, verdict)."""

    def __init__(self, claim, paper, heading, test, read):
        self.claim, self.paper, self.heading, self.test, self.read = (claim, paper, heading,
                                                                     test, read)

    def row(self, page):
        numbers, verdict = self.read(page)
        assert verdict in VERDICTS, verdict
        return numbers, verdict


def claim(claim_text, paper, heading, test):
    """Decorator: a claim whose numbers `read(text)` takes from its gallery section's text."""
    def wrap(read):
        CLAIMS.append(Claim(claim_text, paper, heading, test,
                            lambda page: read(part(page, heading), heading)))
        return read
    return wrap


CLAIMS = []
T = "unittest/python/"


@claim("Elastic collisions alone (IP1) make a gas: colliding jets thermalise", "4.2, 5.1.1",
       "gas-jets", T + "test_scene_trends.py::test_gas_jets_thermalise_and_the_closed_box_keeps_"
       "its_energy")
def _(text, h):
    ks, n, critical = find(text, r"the gas in the middle has KS (\S+) \((\d+) particles; the 1% "
                                 r"critical value is ([0-9.]+)\)", h)
    verdict = REPRODUCED if ks < critical else CONTRADICTED
    return f"KS {ks:g} against the Maxwell-Boltzmann law (1% critical {critical:g})", verdict


@claim("Solids from permanent links; links that break make fragments", "4.1", "solid-impact",
       T + "test_state_changes.py::test_solid_impact_elastic_block_bounces_whole_brittle_block"
       "_fractures")
def _(text, h):
    pieces, broken, fragments = find(text, r"The elastic block stays in (\d+) piece.*?breaks "
                                           r"(\d+) of its .*?ends in (\d+) fragments", h)
    verdict = REPRODUCED if pieces == 1 and fragments > 1 else CONTRADICTED
    return (f"bonded block stays whole ({pieces:g} piece); breakable links: {broken:g} broken, "
            f"{fragments:g} fragments"), verdict


@claim("Granular flows evolve into piles; the run-out grows with the column's aspect ratio",
       "4.3, 5.1.2", "granular-column",
       T + "test_scene_trends.py::test_granular_column_runout_exponent_over_seeds")
def _(text, h):
    (exponent,) = find(text, r"a power-law fit gives dL/L0 ~ a\^([0-9]+\.[0-9]+)", h)
    verdict = REPRODUCED if 0.6 <= exponent <= 1.05 else PARTIAL
    return (f"run-out ~ a^{exponent:g}; real grains: ~a below a 3, a^(2/3) above "
            "(frictionless grains run farther at small a)"), verdict


@claim("A pile's base angle characterises the material", "4.3, 5.1.2", "repose",
       T + "test_repose.py::test_size_dispersity_sets_the_angle")
def _(text, h):
    d2, d3 = find(text, r"Base piles: ([0-9.]+) \+- [0-9.]+ deg in 2d, ([0-9.]+) \+- [0-9.]+ "
                        r"deg in 3d", h)
    (gran,) = find(text, r"LAMMPS's frictional reference: ([0-9.]+) \+-", h)
    (what,) = find(text, r"What sets the angle \(the largest effect the seeds resolve\): 2d: "
                         r"(\w+)", h)
    return (f"piles stand at {d2:g} deg (2d), {d3:g} deg (3d), frictional gran {gran:g} deg; "
            f"in 2d the {what} sets the angle most"), PARTIAL


@claim("The pertinent parameters of a pile are the grains' elasticity and the ground's "
       "friction", "5.1.2", "repose",
       T + "test_repose.py::test_K_at_a_fixed_damping_ratio_does_not_set_the_angle")
def _(text, h):
    k_lo, k_hi = find(text, r"2d, K: ([0-9.]+) \+- [0-9.]+ deg at 300, ([0-9.]+) \+- [0-9.]+ "
                            r"deg at 30000", h)
    s_lo, s_hi = find(text, r"2d, spacing: ([0-9.]+) \+- [0-9.]+ deg at 0.75, ([0-9.]+) \+- "
                            r"[0-9.]+ deg at 1\b", h)
    return (f"2d: K 300 to 30000 at a fixed damping ratio {k_lo:g} to {k_hi:g} deg (no effect "
            f"within the seeds); ground spacing 0.75 to 1: {s_lo:g} to {s_hi:g} deg"), PARTIAL


@claim("Constraints inside a pile are not homogeneous (force chains)", "4.3, Fig. 5b",
       "Inside the piles at rest", T + "test_analysis.py::test_contact_force_statistics_tell_"
       "exponential_from_narrow")
def _(text, h):
    decay, r2 = find(text, r"dispersity 0.2 \(the study's base\): the forces above the mean fall "
                           r"off as exp\(-([0-9.]+) f/<f>\) \(r\^2 ([0-9.]+)\)", h)
    verdict = REPRODUCED if abs(decay - 1) < 0.3 and r2 > 0.95 else PARTIAL
    return f"forces above the mean fall as exp(-{decay:g} f/<f>), r^2 {r2:g}", verdict


@claim("A pile grows by chaotic surface avalanches", "4.3, Fig. 5d", "avalanches",
       T + "test_avalanches.py::test_viscous_links_make_the_surface_flow_in_bursts")
def _(text, h):
    mono, quiet_mono = find(text, r"d 0, ambient 0, Rs 1: (\w+) \(quiet ([0-9.]+)", h)
    poly, quiet_poly = find(text, r"d 0.2, ambient 0, Rs 1: (\w+) \(quiet ([0-9.]+)", h)
    verdict = REPRODUCED if mono == poly == "bursts" else PARTIAL
    return (f"surface flow, quiet fraction: monodisperse {quiet_mono:g} ({mono}), sizes 1 +- "
            f"0.2 {quiet_poly:g} ({poly}); bursts above 0.5"), verdict


@claim("Self-similar sub-piles slide or rotate inside a pile", "4.3, Fig. 5c", "subpiles",
       T + "test_analysis.py::test_size_law_tells_a_power_law_from_an_exponential")
def _(text, h):
    rows = re.findall(r"^\| ([^|]+) \| \d+ \| (\d+) \| (\d+) \| [0-9.]+ \| ([0-9.]+) \| [^|]+\| "
                      r"[^|]+\| [^|]+\| [^|]+\| (yes|no) \|", text, re.M)
    if len(rows) < 2:
        raise Unreadable(f"section '{h}' has no table of blocks")
    numbers = "; ".join(f"{m.split(' (')[0]}: {n} blocks, largest {big}, {dec} decades, "
                        f"self-similar {yes}" for m, n, big, dec, yes in rows)
    model = rows[0][4] == "yes"
    return numbers, REPRODUCED if model else CONTRADICTED


@claim("Fluids spread where grains pile: raising K turns a spreading IP3 fluid into a pile",
       "4.4, 5.1.5, Fig. 8-9", "fluid-to-granular",
       T + "test_scene_trends.py::test_fluid_to_granular_aspect_ratio_rises_with_K")
def _(text, h):
    rows = re.findall(r"^\| \d \| (\S+) \| \S+ \| 1 \| \d+ \| ([0-9.]+) \|", text, re.M)
    if len(rows) < 2:
        raise Unreadable(f"section '{h}' has no lane table")
    first, last = float(rows[0][1]), float(rows[-1][1])
    verdict = PARTIAL if last > first else CONTRADICTED
    return (f"aspect ratio {first:g} at K {rows[0][0]} to {last:g} at K {rows[-1][0]} "
            "(a low heap even at the softest K)"), verdict


@claim("From dry to moist: lower K and higher Z give flatter, wider heaps", "5.1.3, Fig. 6",
       "dry-to-moist", T + "test_scene_trends.py::test_dry_to_moist_slope_falls_and_spreading_"
       "rises")
def _(text, h):
    (slope,) = find(text, r"Slope falls from dry to moist: ([^.]+)\.", h)
    (width,) = find(text, r"Base width rises \(spreading\): ([^.]+)\.", h)
    verdict = REPRODUCED if slope.startswith("yes") and width.startswith("yes") else PARTIAL
    return f"slope falls: {slope}; base width rises: {width}", verdict


@claim("Rs = Dv/De from 1 to 4 turns grains into a cream that keeps its shape", "5.1.7, Fig. 12",
       "granular-to-creamy", T + "test_scene_trends.py::test_granular_to_creamy_keeps_its_shape"
       "_as_Rs_rises")
def _(text, h):
    (rises,) = find(text, r"Aspect ratio rises with Rs \(the cream keeps its shape\): (\w+)", h)
    rows = re.findall(r"^\| \d \| \S+ \| \S+ \| (\S+) \| \d+ \| ([0-9.]+) \|", text, re.M)
    verdict = REPRODUCED if rises == "yes" else CONTRADICTED
    return (f"aspect ratio {rows[0][1]} at Rs {rows[0][0]} to {rows[-1][1]} at Rs "
            f"{rows[-1][0]}"), verdict


@claim("Pastes ooze as a coherent thread that folds where it lands", "4.5, 5.1.6, Fig. 11",
       "paste-on-ground", T + "test_scene_trends.py::test_paste_thread_holds_together_and_folds")
def _(text, h):
    folds, gap = find(text, r"Rs = 4 \(the scene\): (\d+) folds .*?in extrusion order are "
                            r"([0-9.]+) apart", h)
    (thin_gap,) = find(text, r"Rs = 1 \(same K, Z\): \d+ folds .*?in extrusion order are "
                             r"([0-9.]+) apart", h)
    verdict = REPRODUCED if folds >= 4 and gap < 2 < thin_gap else PARTIAL
    return (f"Rs 4: {folds:g} folds, neighbours {gap:g} apart (a thread); Rs 1: {thin_gap:g} "
            "apart (it breaks up)"), verdict


@claim("The folds regress; the paste sinks, packs and spreads", "4.5", "paste-folds",
       T + "test_paste_folds.py::test_a_paste_sinks_and_spreads_after_its_feed_stops")
def _(text, h):
    span, span_h = find(text, r"\| fold span \| [0-9.]+ \| ([-+0-9.]+) \+- ([0-9.]+) \|", h)
    height, height_h = find(text, r"\| pile height \| [0-9.]+ \| ([-+0-9.]+) \+- ([0-9.]+) \|",
                            h)
    width, width_h = find(text, r"\| pile width \| [0-9.]+ \| ([-+0-9.]+) \+- ([0-9.]+) \|", h)
    sinks = height + height_h < 0 and width - width_h > 0
    regress = span + span_h < 0
    verdict = REPRODUCED if sinks and regress else PARTIAL if sinks or regress else CONTRADICTED
    return (f"fold span {span:+g} +- {span_h:g}; height {height:+g} +- {height_h:g}; width "
            f"{width:+g} +- {width_h:g} (95%, over seeds)"), verdict


@claim("Shaken grains segregate: the biggest come up", "4.4", "segregation",
       T + "test_grain_studies.py::test_a_shaken_intruder_rises_in_frictional_grains_not_in_"
       "the_model")
def _(text, h):
    (meso,) = find(text, r"beyond the seeds' interval: meso/visco-elastic at ([^;]+);", h)
    (differences,) = find(text, r"Frictional minus frictionless rise \(Welch 95%\): ([^\n]+)\.\n", h)
    apart = re.findall(r"([-+][0-9.]+) \+- ([0-9.]+) d at gamma ([0-9.]+)", differences)
    d, half, gamma = max(apart, key=lambda a: float(a[0]))
    gammas = re.findall(r"gamma ([0-9.]+)", meso)
    verdict = PARTIAL if gammas else CONTRADICTED
    return (f"the model's intruder rises at gamma {', '.join(gammas) or 'none'} only; "
            f"frictional minus model, at most {d} +- {half} d (gamma {gamma})"), verdict


@claim("A mixing layer forms between fluid layers, neither in grains nor in gases", "4.4",
       "mixing-layer", T + "test_kelvin_helmholtz_theory.py::test_a_sheared_gas_mixes_far_more_"
       "than_a_fluid_or_grains")
def _(text, h):
    rows = re.findall(r"^\| (\w+)[^|]*\| \d+ \| ([0-9.]+) \+- [0-9.]+ \| ([0-9.]+) \| "
                      r"([a-z ]+) \|", text, re.M)
    if len(rows) < 3:
        raise Unreadable(f"section '{h}' has no table of states")
    (holds,) = find(text, r"The paper's claim (holds|does not hold as a whole)", h)
    numbers = "; ".join(f"{state}: {fraction} of complete mixing ({what})"
                        for state, _, fraction, what in rows)
    return numbers, REPRODUCED if holds == "holds" else PARTIAL


@claim("Pure thresholded viscosity (IP2) makes Kelvin-Helmholtz eddies", "5.1.4, Fig. 7",
       "kelvin-helmholtz-theory", T + "test_kelvin_helmholtz_theory.py::test_a_fresh_ip2_layer_"
       "cools_to_hypersonic_and_does_not_roll_up")
def _(text, h):
    rolls, points = find(text, r"IP2 rolls up by this criterion at (\d+) of its (\d+) points", h)
    verdict = CONTRADICTED if rolls <= points / 4 else PARTIAL
    return (f"IP2 rolls up at {rolls:g} of {points:g} points (it cools to Mach 15 or more); "
            "its IP1 controls roll up"), verdict


@claim("Collisions with viscosity (IP1, IP4) shear layers grow as linear theory says",
       "5.1.4 (beyond)", "kelvin-helmholtz-theory",
       T + "test_kelvin_helmholtz_theory.py::test_a_fresh_fluid_at_rest_gives_the_growth_fit_a_"
       "rate_of_the_theorys_size")
def _(text, h):
    """Reproduced only where the rates agree with the theory and stand above the same fit's
    rates in the at-rest control (no shear, no instability)."""
    ip1, ip4 = find(text, r"ip1: the runs' rates are ([0-9.]+) \+- [0-9.]+ of the Orr-Sommerfeld"
                          r".*?ip4: the runs' rates are ([0-9.]+) \+-", h)
    rest = find(text, r"The at-rest control:.*?ip1: the fit finds a rate in \d+ of \d+ layers, "
                      r"[0-9.]+ \+- [0-9.]+ \(([0-9.]+) of the sheared runs'.*?separated from "
                      r"the sheared runs: (yes|no).*?ip4: .*?\(([0-9.]+) of the sheared runs'"
                      r".*?separated from the sheared runs: (yes|no)", h)
    agree = abs(ip1 - 1) < 0.3 and abs(ip4 - 1) < 0.3
    verdict = REPRODUCED if agree and rest[1] == rest[3] == "yes" else PARTIAL
    return (f"growth over Orr-Sommerfeld: IP1 {ip1:g}, IP4 {ip4:g}; an at-rest control fits "
            f"{rest[0]:g} and {rest[2]:g} of those rates (separated: {rest[1]}, {rest[3]})"), verdict


@claim("An object in a stream sheds von Karman paths", "5.1.4, Fig. 7",
       "von-karman-strouhal", T + "test_wake_and_jet_studies.py::test_a_disk_at_re_near_50_sheds"
       "_a_street_that_the_empty_channel_does_not")
def _(text, h):
    (re_c,) = find(text, r"reaches pi/2 at Re_c = (\d+)", h)
    lo, hi = find(text, r"St is flat in the 5 d channel, ([0-9.]+)-([0-9.]+) from Re", h)
    return (f"a self-sustained wake above Re_c {re_c:g} (a cylinder's: 47); St {lo:g}-{hi:g} "
            "in the narrow channel (IP1: the paper's IP4 cools to Re 16)"), PARTIAL


@claim("A jet into a medium spreads and makes turbulence", "5.1.4, Fig. 7",
       "jet-into-medium-spreading",
       T + "test_wake_and_jet_studies.py::test_an_equilibrated_medium_takes_a_jet_that_spreads_"
       "slows_and_loses_momentum")
def _(text, h):
    (reynolds,) = find(text, r"is (\d+) \+- \d+: a turbulent plane jet needs", h)
    (n,) = find(text, r"measured \(95% interval over seeds\) \| ([-0-9.]+) \+-", h)
    return (f"Re {reynolds:g}: laminar; width exponent {n:g} (laminar 2/3, turbulent 1); the "
            "momentum flux is not conserved, so neither law applies"), PARTIAL


@claim("Figure 13: granular behaviour at high K", "5.1.8, Fig. 13", "material-map",
       T + "test_material_map.py::test_a_stiff_dry_cell_is_granular")
def _(text, h):
    holds, low, high = find(text, r"The paper: granular at high K and low Rs\.  Measured: "
                                  r"([a-z ]+);.*?granular cells span K (\S+) to (\S+) and", h)
    verdict = REPRODUCED if holds == "holds" else CONTRADICTED
    return (f"at a fixed damping ratio the stiffest dry cell is granular; granular cells span K "
            f"{low:g} to {high:g}"), verdict


@claim("Figure 13: fluid behaviour at low K (A1, A2)", "5.1.8, Fig. 13", "material-map",
       T + "test_material_map.py::test_the_softest_cell_is_not_a_fluid")
def _(text, h):
    (holds,) = find(text, r"The paper: fluid at low K\.  Measured: ([a-z ]+);", h)
    (cells,) = find(text, r"fluid cells: (\d+)", h)
    verdict = REPRODUCED if holds == "holds" else CONTRADICTED
    return f"fluid cells at a fixed damping ratio: {cells:g}, none at low K", verdict


@claim("Figure 13: creamy consistency as Rs grows (B1, B2)", "5.1.8, Fig. 13", "material-map",
       T + "test_material_map.py::test_a_stiff_cell_with_long_viscous_links_creeps_and_holds_"
       "a_tilt")
def _(text, h):
    (holds,) = find(text, r"The paper: creamy as Rs grows\.  Measured: ([a-z ]+);", h)
    (rho,) = find(text, r"\(Spearman ([0-9.]+)\)", h)
    verdict = REPRODUCED if holds == "holds" else CONTRADICTED
    return f"creamy cells rise with Rs (Spearman {rho:g})", verdict


@claim("Figure 13: compressible at low K (A1, B1)", "5.1.8, Fig. 13", "material-map",
       T + "test_material_map.py::test_the_bulk_modulus_grows_as_K")
def _(text, h):
    (ratio,) = find(text, r"B / K = ([0-9.]+)", h)
    return (f"the bulk modulus is {ratio:g} K: compressible where K is small against the "
            "weight, but no fluid or creamy cell is there"), PARTIAL


@claim("(beyond the paper) Meso grains drain a silo as frictionless LAMMPS grains do",
       "-", "silo-3d",
       T + "test_silo.py::test_normal_only_gran_drains_like_meso_and_friction_slows_it")
def _(text, h):
    rows = dict(re.findall(r"^\| (\w+): [^|]+\| ([0-9.]+ \+- [0-9.]+ \| [0-9.]+ \+- [0-9.]+) \|",
                           text, re.M))
    if "meso" not in rows or "gran" not in rows:
        raise Unreadable(f"section '{h}' has no Beverloo fits")
    fit = lambda m: "C {}, k {}".format(*[v.strip() for v in rows[m].split("|")])
    (same,) = find(text, r"same plate, `gran_normal` over `meso_grains`: (.*?)\.\n", h)
    ratios = [float(r) for r in re.findall(r"([0-9.]+) \(", same)]
    verdict = REPRODUCED if all(abs(r - 1) < 0.05 for r in ratios) else PARTIAL
    return (f"on one plate, frictionless gran over meso: {', '.join(f'{r:.2f}' for r in ratios)}; "
            f"Beverloo fits: meso {fit('meso')} (ground plate), frictional gran {fit('gran')}; "
            "real grains C 0.58, k 1.5"), verdict


@claim("(beyond the paper) Arches of grains clog a small orifice, as real grains do",
       "4.3 (arches)", "silo-arches",
       T + "test_grain_studies.py::test_an_arch_clogs_a_small_orifice_in_frictional_grains_"
       "not_in_the_model")
def _(text, h):
    found = {m: v for m, v in re.findall(r"^\* (\w+): (.+)$", text, re.M)}
    if not {"meso_grains", "gran"} <= set(found):
        raise Unreadable(f"section '{h}' no longer gives each model's finding")
    verdict = CONTRADICTED if found["meso_grains"].startswith("no arch") else REPRODUCED
    return (f"meso: {found['meso_grains']}; frictionless gran: {found.get('gran_normal', '?')}; "
            f"frictional gran: {found['gran']}"), verdict


@claim("(beyond the paper) Frictional grains with Luciani's viscous links stand steeper",
       "-", "moist-frictional", "none")
def _(text, h):
    (diff,) = find(text, r"Moist minus dry frictional pile \(Welch 95%\): ([^,]+),", h)
    return f"moist minus dry: {diff}", PARTIAL


def table(page):
    """The claims section's lines, from the page's other sections."""
    rows, counts = [], {v: 0 for v in VERDICTS}
    for c in CLAIMS:
        numbers, verdict = c.row(page)
        counts[verdict] += 1
        test = "none" if c.test == "none" else f"`{c.test.split('::')[0].split('/')[-1]}::" \
                                                f"{c.test.split('::')[1]}`"
        rows.append(f"| {c.claim} | {c.paper} | {c.heading} | {numbers} | {test} | {verdict} |")
    summary = ", ".join(f"{counts[v]} {v}" for v in VERDICTS)
    return section("claims", "python/meso_luciani/claims.py", [
        "## Claims of the paper, against what is measured", "",
        "Each row reads its numbers from the section named (written by its scene's run or "
        "its study's committed CSV); the verdict follows from them by the rule in "
        "`python/meso_luciani/claims.py`.  *Reproduced*: the paper's claim holds with "
        "numbers; *partial*: part of it holds, or it holds only qualitatively; "
        "*contradicted*: measured and does not hold; *missing*: not measured.", "",
        f"{len(CLAIMS)} claims: {summary}.", "",
        "| claim | paper | section | numbers | test | verdict |",
        "|---|---|---|---|---|---|", *rows, ""]), counts


def refresh(page_path):
    """Write the claims table of the page at `page_path` again from its sections, where the
    page has one; returns its lines (None: no table there)."""
    page = pathlib.Path(page_path).read_text()
    if "<!-- claims: written by" not in page:
        return None
    lines, _ = table(page)
    replace_section(pathlib.Path(page_path), "claims", lines)
    return lines


def main():
    lines = refresh(pathlib.Path(__file__).resolve().parents[2] / "doc" / "gallery.md")
    print("\n".join(lines or ["doc/gallery.md has no claims table"]))


if __name__ == "__main__":
    main()
