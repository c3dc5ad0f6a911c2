#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
#
# The defines that change the layout of LAMMPS's classes, as the LAMMPS build in folder $1
# compiled them (its CMakeCache): the integer sizes, and LAMMPS_EXCEPTIONS where the version
# still has it as an option (29Sep2021; always on from 2023).  Printed as a CMake list.
set -euo pipefail
cachefile=$1/CMakeCache.txt
sizes=$(sed -n 's/^LAMMPS_SIZES:[A-Z]*=//p' "$cachefile" | tr '[:lower:]' '[:upper:]')
defines="LAMMPS_${sizes:-SMALLBIG}"
grep -q '^LAMMPS_EXCEPTIONS:BOOL=\(ON\|on\|1\|TRUE\|YES\)' "$cachefile" && defines="$defines;LAMMPS_EXCEPTIONS"
echo "$defines"
