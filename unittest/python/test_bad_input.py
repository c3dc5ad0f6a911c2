# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Every bad input ends the run with a LAMMPS ERROR that names the problem.

Debian's LAMMPS has no C++ exceptions, so each case runs build/lmp-meso in a subprocess.
"""

import pytest

from conftest import run_failing, run_lmp_meso

BASE = """
units lj
atom_style atomic
boundary p p p
region box block 0 4 0 4 0 4
create_box 2 box
create_atoms 1 single 1.0 1.0 1.0
create_atoms 2 single 1.8 1.0 1.0
mass * 1.0
{comm}
pair_style meso/visco-elastic {style_args}
{coeffs}
{extra}
run 2
"""

GOOD = "pair_coeff * * 10 1.0 0 1.0"

CASES = {
    "style arguments": (dict(style_args="2.5"), "unknown keyword '2.5'"),
    "dtcheck policy": (dict(style_args="dtcheck sometimes"), "unknown dtcheck policy 'sometimes'"),
    "dtcheck thresholds": (dict(style_args="dtcheck warn 0.5"), "thresholds come in pairs"),
    "dtcheck order": (dict(style_args="dtcheck warn 0.9 0.5"), "needs 0 < WARN <= ERROR"),
    "too few arguments": (dict(coeffs="pair_coeff 1 1"), "expected 'I J K De Z Dv'"),
    "wrong count": (dict(coeffs="pair_coeff 1 1 10 1.0 0"), "exactly 4 values"),
    "five values": (dict(coeffs="pair_coeff 1 1 10 1.0 0 1 2"), "exactly 4 values"),
    "non-numeric": (dict(coeffs="pair_coeff * * 10 one 0 1"), "expected a finite decimal number for De, got 'one'"),
    "non-numeric piece": (dict(coeffs="pair_coeff * * elastic 1 1 0 x"),
                          "expected a finite decimal number for elastic Dhi, got 'x'"),
    "negative K": (dict(coeffs="pair_coeff * * -10 1.0 0 1.0"), "K must be >= 0"),
    "negative Z": (dict(coeffs="pair_coeff * * 10 1.0 -1 1.0"), "Z must be >= 0"),
    "negative piece Z": (dict(coeffs="pair_coeff * * elastic 1 1 0 1 viscous -2 0 1"),
                         "viscous Z must be >= 0"),
    "negative De": (dict(coeffs="pair_coeff * * 10 -1.0 0 1.0"), "De must be >= 0"),
    "negative Dv": (dict(coeffs="pair_coeff * * 10 1.0 0 -1.0"), "Dv must be >= 0"),
    "negative Dlo": (dict(coeffs="pair_coeff * * elastic 1 1 -0.5 1"), "Dlo must be >= 0"),
    "Dlo = Dhi": (dict(coeffs="pair_coeff * * elastic 1 1 1 1"), "Dlo < Dhi"),
    "Dlo > Dhi": (dict(coeffs="pair_coeff * * viscous 1 2 1"), "Dlo < Dhi"),
    "zero thresholds": (dict(coeffs="pair_coeff * * 10 0 1 0"), "De or Dv, must be > 0"),
    "unknown keyword": (dict(coeffs="pair_coeff * * elastic 1 1 0 1 plastic 2 0 1"),
                        "unknown keyword 'plastic'"),
    "type out of range": (dict(coeffs="pair_coeff 1 3 10 1.0 0 1.0"), "atom type '3' is not in 1-2"),
    "type not a number": (dict(coeffs="pair_coeff a 1 10 1.0 0 1.0"), "atom type 'a' is not in 1-2"),
    "missing coefficients": (dict(coeffs="pair_coeff 1 1 10 1.0 0 1.0"),
                             "All pair coeffs are not set"),
    "cannot mix": (dict(coeffs="pair_coeff 1 1 elastic 1 1 0 1\npair_coeff 2 2 10 1 0 1"),
                   "pair_coeff 1 2 is not set and cannot be mixed, because 1 1 uses the piecewise"),
    "no ghost velocities": (dict(comm="", coeffs="pair_coeff * * 10 1.0 2.0 1.0"),
                            "add 'comm_modify vel yes'"),
    "adapt piecewise": (dict(coeffs="pair_coeff * * elastic 10 1 0 1",
                             extra="fix ad all adapt 1 pair meso/visco-elastic K 1 1 v_k\n"
                                   "variable k equal 5"),
                        "fix adapt can ramp K, Z, De, Dv only of four-parameter pairs"),
    "adapt beyond neighbour cutoff": (dict(coeffs=GOOD,
                                           extra="variable de equal ramp(1.0,3.0)\n"
                                                 "fix ad all adapt 1 pair meso/visco-elastic De * * v_de"),
                                      "beyond the 1 the neighbour lists were built for"),
    "adapt negative K": (dict(coeffs=GOOD, extra="variable k equal -1\n"
                                                 "fix ad all adapt 1 pair meso/visco-elastic K 1 1 v_k"),
                         "(after fix adapt?): K must be >= 0"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_input_is_a_clear_error(tmp_path, case):
    fields, expected = CASES[case]
    values = dict(comm="comm_modify vel yes", style_args="", coeffs=GOOD, extra="")
    values.update(fields)
    stopped, out = run_failing(BASE.format(**values), tmp_path)
    assert stopped, out[-2000:]
    error_lines = [line for line in out.splitlines() if line.startswith("ERROR")]
    assert error_lines, out[-2000:]
    assert expected in error_lines[0], error_lines[0]
    assert "nan" not in out.lower().replace("nano", "")


def test_good_input_runs(tmp_path):
    """The base script itself is fine, so each case above fails for its own reason."""
    values = dict(comm="comm_modify vel yes", style_args="", coeffs=GOOD, extra="")
    result = run_lmp_meso(BASE.format(**values), tmp_path)
    assert result.returncode == 0, result.stdout[-2000:]
    assert "ERROR" not in result.stdout
