#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
# `make install` makes the README's commands work from any folder.
#   from-anywhere.sh BUILD_DIR PYTHON_INSTALL_DIR [PREFIX]
# Without PREFIX it installs into a temporary prefix and checks that the default one
# (/usr/local) puts the package on Debian's python path; with PREFIX (CI: /usr/local) it
# checks the real install, with no PYTHONPATH at all.  Either way it runs from a fresh
# temporary folder, with an environment that holds nothing of this checkout.
set -euo pipefail
build=$(cd "$1" && pwd)
python_dir=$2
prefix=${3:-}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
if [ -z "$prefix" ]; then
  prefix=$scratch/prefix
  cmake --install "$build" --prefix "$prefix" > /dev/null
  /usr/bin/python3 -c "import sys; p = '/usr/local/$python_dir'; assert p in sys.path, \
    f'{p} is not on the path of Debian python3: {sys.path}'"
  # where Debian's site puts /usr/local's folder; first, so that an earlier real install of
  # the package (make check-install) does not shadow this one
  site="import sys; sys.path.insert(0, '$prefix/$python_dir'); "
else
  site=""
fi
mkdir "$scratch/work" && cd "$scratch/work"
clean_env=(env -i "PATH=$prefix/bin:/usr/bin:/bin" "HOME=$scratch" OMPI_ALLOW_RUN_AS_ROOT=1
           OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1)

# The launcher on PATH runs the README's 3D example, installed with the package.
"${clean_env[@]}" lmp-meso -in "$prefix/share/meso-luciani/examples/silo-3d/in.silo-3d" \
  -var layers 2 -var settle 1500 -var drain 500 -log log.lammps -screen none -nocite
grep -Eq "pair_style meso/visco-elastic( \(step [0-9]+\))?: critical velocity-Verlet" log.lammps
test -s discharge.meso.txt

# Debian's python3 finds the package, which finds the installed plugin and examples; load()
# registers the styles again after a clear.
"${clean_env[@]}" /usr/bin/python3 -c "$site
import meso_luciani, lammps
assert meso_luciani.plugin_path().startswith('$prefix/'), meso_luciani.plugin_path()
assert meso_luciani.examples_dir().startswith('$prefix/'), meso_luciani.examples_dir()
lmp = lammps.lammps(cmdargs=['-log', 'none', '-screen', 'none', '-nocite'])
for again in range(2):
    meso_luciani.load(lmp)
    lmp.commands_string('''units lj
region box block 0 4 0 4 0 4
create_box 1 box
pair_style meso/visco-elastic
pair_coeff 1 1 2000 1.0 10 1.0''')
    assert lmp.extract_setting('ntypes') == 1
    lmp.command('clear')
meso_luciani.run_scene(lmp, 'ground-rest', steps=10)
from meso_luciani import repose   # the studies' scene, from the installed examples
assert str(repose.SCENE).startswith('$prefix/') and repose.SCENE.exists(), repose.SCENE
from meso_luciani import studies   # the studies find their installed scenes, and no gallery
for name, (_, scene, _) in studies.REGISTRY.items():
    assert str(studies.scene_folder(scene)).startswith('$prefix/'), name
    assert studies.scene_folder(scene).is_dir() and callable(studies.module(name).main), name
assert studies.gallery_page() == '', studies.gallery_page()
from meso_luciani import scenes   # every registered input, installed
assert all(str(p).startswith('$prefix/') and p.is_file() for p in scenes.inputs()), scenes.inputs()
print('installed package: ok')
"
# python -m meso_luciani.studies lists the studies from the installed package
"${clean_env[@]}" /usr/bin/python3 -c "$site
import runpy, sys
sys.argv = ['meso_luciani.studies']
runpy.run_module('meso_luciani.studies', run_name='__main__')" | grep -q "^  von-karman "

# An interpreter without the lammps module gets told which one to use.
if message=$("${clean_env[@]}" /usr/bin/python3 -S -c "import sys; sys.path.insert(0, '$prefix/$python_dir'); import meso_luciani" 2>&1); then
  echo "import meso_luciani without lammps succeeded"; exit 1
fi
grep -q "/usr/bin/python3" <<< "$message" && grep -q "29Aug2024" <<< "$message" \
  || { echo "unhelpful message: $message"; exit 1; }
echo "from-anywhere: ok ($prefix)"
