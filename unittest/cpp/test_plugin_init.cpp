/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

// The `plugin load` path: lammpsplugin_init must hand LAMMPS's registration function one
// well-formed entry per style, and each creator must build a working style in a real LAMMPS.

#include "lammpsplugin.h"

#include "force.h"
#include "input.h"
#include "lammps.h"
#include "pair.h"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <mpi.h>
#include <string>
#include <vector>

namespace {

struct Recorded {
  std::vector<lammpsplugin_t> entries;
  void *arg_seen = nullptr;
};

void record(lammpsplugin_t *plugin, void *arg)
{
  auto rec = static_cast<Recorded *>(arg);
  rec->entries.push_back(*plugin);
  rec->arg_seen = arg;
}

void *open_plugin()
{
  void *handle = dlopen(PLUGIN_PATH, RTLD_NOW | RTLD_LOCAL);
  EXPECT_NE(handle, nullptr) << dlerror();
  return handle;
}

}    // namespace

TEST(PluginInit, HandsEveryStyleToTheRegistrationFunction)
{
  void *handle = open_plugin();
  ASSERT_NE(handle, nullptr);
  auto init = (lammpsplugin_initfunc) dlsym(handle, "lammpsplugin_init");
  ASSERT_NE(init, nullptr) << "lammpsplugin_init is not exported";

  Recorded rec;
  init(&rec, handle, (void *) &record);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"pair", "meso/visco-elastic"}, {"bond", "meso/visco-elastic"},
      {"fix", "meso/ground"},         {"fix", "meso/nve"},
      {"fix", "MESO_BOND_STATE"},     {"compute", "meso/contacts"}};
  ASSERT_EQ(rec.entries.size(), expected.size());
  EXPECT_EQ(rec.arg_seen, &rec) << "the LAMMPS pointer must reach the registration function";
  for (size_t k = 0; k < expected.size(); ++k) {
    const lammpsplugin_t &entry = rec.entries[k];
    EXPECT_EQ(entry.style, expected[k].first);
    EXPECT_EQ(entry.name, expected[k].second);
    EXPECT_STREQ(entry.version, "29 Sep 2021");
    EXPECT_EQ(entry.handle, handle);
    // pair and bond styles are made from LAMMPS* alone (v1), fixes and computes with args (v2)
    const bool plain = expected[k].first == "pair" || expected[k].first == "bond";
    EXPECT_NE(plain ? (void *) entry.creator.v1 : (void *) entry.creator.v2, nullptr);
    EXPECT_NE(std::string(entry.info).size(), 0u);
  }
  const lammpsplugin_t &pair = rec.entries[0];
  EXPECT_STREQ(pair.style, "pair");
  EXPECT_STREQ(pair.name, "meso/visco-elastic");
  EXPECT_STREQ(pair.version, "29 Sep 2021");
  EXPECT_EQ(pair.handle, handle);
  EXPECT_NE(pair.creator.v1, nullptr);
  EXPECT_NE(std::string(pair.info).size(), 0u);
  EXPECT_NE(std::string(pair.author).size(), 0u);
}

TEST(PluginInit, CreatorBuildsAWorkingPairStyle)
{
  void *handle = open_plugin();
  ASSERT_NE(handle, nullptr);
  auto init = (lammpsplugin_initfunc) dlsym(handle, "lammpsplugin_init");
  ASSERT_NE(init, nullptr);
  Recorded rec;
  init(&rec, handle, (void *) &record);
  ASSERT_GE(rec.entries.size(), 1u);
  ASSERT_STREQ(rec.entries[0].style, "pair");

  const char *args[] = {"test", "-log", "none", "-screen", "none", "-nocite"};
  auto lmp = new LAMMPS_NS::LAMMPS(6, (char **) args, MPI_COMM_WORLD);
  // Exactly what the PLUGIN package's loader does with a pair entry.
  (*lmp->force->pair_map)[rec.entries[0].name] =
      (LAMMPS_NS::Force::PairCreator) rec.entries[0].creator.v1;

  for (const char *line :
       {"units lj", "region box block 0 4 0 4 0 4", "create_box 1 box", "mass 1 1.0",
        "create_atoms 1 single 1.0 1.0 1.0", "create_atoms 1 single 1.8 1.0 1.0",
        "pair_style meso/visco-elastic", "pair_coeff 1 1 10.0 1.0 0.0 0.0", "run 0"})
    lmp->input->one(line);
  EXPECT_EQ(std::string(lmp->force->pair_style), "meso/visco-elastic");
  // Two atoms 0.8 apart, K=10, De=1: U = K/2 (De - D)^2 = 0.2.
  EXPECT_NEAR(lmp->force->pair->eng_vdwl, 0.2, 1e-12);
  delete lmp;
}

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  MPI_Finalize();
  return rc;
}
