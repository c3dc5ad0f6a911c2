/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* lammpsplugin_init and the one register-all function of the three load paths.  Kept out of
   src/MESO-LUCIANI so that an in-tree copy of the package compiles no plugin entry point. */

#include "meso_luciani_plugin.h"

#include "meso_lammps_compat.h"

#include "force.h"
#include "lammps.h"
#include "modify.h"
#include "version.h"

#include "bond_meso_visco_elastic.h"
#include "compute_meso_contacts.h"
#include "fix_meso_bond_state.h"
#include "fix_meso_ground.h"
#include "fix_meso_nve.h"
#include "pair_meso_visco_elastic.h"

#ifdef MESO_PLUGIN_OPENMP
#include "fix_meso_ground_omp.h"
#include "pair_meso_visco_elastic_omp.h"
#endif

#include <string>

using namespace LAMMPS_NS;

namespace {

// The factories LAMMPS's style maps hold: pair and bond styles take only LAMMPS*, fixes and
// computes also their arguments.
template <class Style, class Base> Base *create_plain(LAMMPS *lmp)
{
  return new Style(lmp);
}

template <class Style, class Base> Base *create_with_args(LAMMPS *lmp, int narg, char **arg)
{
  return new Style(lmp, narg, arg);
}

const char *const AUTHOR = "MESO-LUCIANI developers";

// Mirrors the PLUGIN package's loader for the style kinds this package provides.
void register_direct(lammpsplugin_t *plugin, void *ptr)
{
  auto lmp = static_cast<LAMMPS *>(ptr);
  const std::string kind = plugin->style;
  if (kind == "pair")
    (*lmp->force->pair_map)[plugin->name] = (Force::PairCreator) plugin->creator.v1;
  else if (kind == "bond")
    (*lmp->force->bond_map)[plugin->name] = (Force::BondCreator) plugin->creator.v1;
  else if (kind == "fix")
    (*lmp->modify->fix_map)[plugin->name] = (Modify::FixCreator) plugin->creator.v2;
  else if (kind == "compute")
    (*lmp->modify->compute_map)[plugin->name] = (Modify::ComputeCreator) plugin->creator.v2;
}

std::string style_lines;

void collect_line(lammpsplugin_t *plugin, void *)
{
  style_lines += std::string(plugin->style) + " " + plugin->name + ": " + plugin->info + "\n";
}

}    // namespace

extern "C" {

void meso_luciani_register_all(lammpsplugin_regfunc regfunc, void *regfunc_arg, void *handle)
{
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.author = AUTHOR;
  plugin.handle = handle;

  // Each entry: its creator first, then kind, name and description.
  auto add = [&](const char *style, const char *name, const char *info) {
    plugin.style = style;
    plugin.name = name;
    plugin.info = info;
    (*regfunc)(&plugin, regfunc_arg);
  };
  plugin.creator.v1 = (lammpsplugin_factory1 *) &create_plain<PairMesoViscoElastic, Pair>;
  add("pair", "meso/visco-elastic",
      "Luciani thresholded visco-elastic pair style (MESO-LUCIANI " MESO_LUCIANI_VERSION ")");
  plugin.creator.v1 = (lammpsplugin_factory1 *) &create_plain<BondMesoViscoElastic, Bond>;
  add("bond", "meso/visco-elastic", "Luciani visco-(plasto-)elastic breakable permanent links");
  plugin.creator.v2 = (lammpsplugin_factory2 *) &create_with_args<FixMesoGround, Fix>;
  add("fix", "meso/ground", "Luciani ground of virtual particles (friction from coarseness)");
  plugin.creator.v2 = (lammpsplugin_factory2 *) &create_with_args<FixMesoNVE, Fix>;
  add("fix", "meso/nve", "velocity Verlet with a predicted full-step velocity for dashpots");
  plugin.creator.v2 = (lammpsplugin_factory2 *) &create_with_args<FixMesoBondState, Fix>;
  add("fix", "MESO_BOND_STATE", "internal: per-bond state of bond_style meso/visco-elastic");
  plugin.creator.v2 = (lammpsplugin_factory2 *) &create_with_args<ComputeMesoContacts, Compute>;
  add("compute", "meso/contacts", "per-atom elastic contacts and viscous links of the Luciani law");
#ifdef MESO_PLUGIN_OPENMP
  // Only where the LAMMPS built against has the OPENMP package (CMakeLists.txt).
  plugin.creator.v1 = (lammpsplugin_factory1 *) &create_plain<PairMesoViscoElasticOMP, Pair>;
  add("pair", "meso/visco-elastic/omp", "meso/visco-elastic on the OPENMP package's threads");
  plugin.creator.v2 = (lammpsplugin_factory2 *) &create_with_args<FixMesoGroundOMP, Fix>;
  add("fix", "meso/ground/omp", "meso/ground on the OPENMP package's threads");
#endif
}

void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  meso_luciani_register_all((lammpsplugin_regfunc) regfunc, lmp, handle);
}

void meso_luciani_register_styles(void *lmp)
{
  meso_luciani_register_all(&register_direct, lmp, nullptr);
}

long meso_luciani_lammps_version()
{
  return MesoCompat::lammps_version;
}

const char *meso_luciani_lammps_api()
{
  return MesoCompat::api_name;
}

const char *meso_luciani_style_list()
{
  style_lines.clear();
  meso_luciani_register_all(&collect_line, nullptr, nullptr);
  return style_lines.c_str();
}
}
