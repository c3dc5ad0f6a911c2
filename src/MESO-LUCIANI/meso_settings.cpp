/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

#include "meso_settings.h"

#include "comm.h"
#include "error.h"
#include "lammps.h"
#include "utils.h"

#include "meso_law.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;

namespace {

// A legacy record starts with a policy (0, 1 or 2) as an int or a double, never with 'M'.
const char TAG[8] = {'M', 'E', 'S', 'O', 'S', 'E', 'T', '\0'};

enum Flag : int32_t { CROSSING_RESOLVED = 1, GENERAL_KERNEL = 2, SIZE_BY_RADIUS = 4 };

// What rank 0 read, for every rank to check and take.
struct Record {
  int32_t status = 0;    // 0 read, else the version that wrote it (newer than this one), -1 corrupt
  int32_t policy = MesoTimestepCheck::WARN, every = 0, flags = 0;
  double warn_fraction = 0.5, error_fraction = 1.0;
};

template <class T> T read_value(LAMMPS *lmp, FILE *fp)
{
  T value;
  utils::sfread(FLERR, &value, sizeof(T), 1, fp, nullptr, lmp->error);
  return value;
}

Record read_record(LAMMPS *lmp, FILE *fp, MesoSettings::Layout before_versions)
{
  Record r;
  char head[8];
  utils::sfread(FLERR, head, 1, sizeof(head), fp, nullptr, lmp->error);
  if (memcmp(head, TAG, sizeof(TAG)) == 0) {
    const int32_t version = read_value<int32_t>(lmp, fp);
    if (version < 1 || version > MesoSettings::VERSION) {
      r.status = version < 1 ? -1 : version;
      return r;
    }
    r.policy = read_value<int32_t>(lmp, fp);
    r.every = read_value<int32_t>(lmp, fp);
    r.flags = read_value<int32_t>(lmp, fp);
    r.warn_fraction = read_value<double>(lmp, fp);
    r.error_fraction = read_value<double>(lmp, fp);
  } else if (before_versions == MesoSettings::PAIR_BEFORE_VERSIONS) {
    // int policy, double WARN (of which `head` holds the first half), double ERROR, int
    // crossing, int size: neither every N nor the kernel was kept then.
    int32_t policy;
    memcpy(&policy, head, sizeof(policy));
    unsigned char warn[sizeof(double)];
    memcpy(warn, head + sizeof(policy), sizeof(head) - sizeof(policy));
    utils::sfread(FLERR, warn + sizeof(head) - sizeof(policy), 1,
                  sizeof(double) - (sizeof(head) - sizeof(policy)), fp, nullptr, lmp->error);
    r.policy = policy;
    memcpy(&r.warn_fraction, warn, sizeof(double));
    r.error_fraction = read_value<double>(lmp, fp);
    if (read_value<int32_t>(lmp, fp)) r.flags |= CROSSING_RESOLVED;
    if (read_value<int32_t>(lmp, fp)) r.flags |= SIZE_BY_RADIUS;
  } else {
    // four doubles: policy WARN ERROR crossing
    double policy;
    memcpy(&policy, head, sizeof(policy));
    r.policy = policy == 0.0 || policy == 1.0 || policy == 2.0 ? int32_t(policy) : -1;
    r.warn_fraction = read_value<double>(lmp, fp);
    r.error_fraction = read_value<double>(lmp, fp);
    if (read_value<double>(lmp, fp) != 0.0) r.flags |= CROSSING_RESOLVED;
  }
  const bool valid = r.policy >= MesoTimestepCheck::NO && r.policy <= MesoTimestepCheck::ERROR &&
      r.every >= 0 && std::isfinite(r.warn_fraction) && std::isfinite(r.error_fraction) &&
      r.warn_fraction > 0.0 && r.error_fraction >= r.warn_fraction;
  if (!valid) r.status = -1;
  return r;
}

}    // namespace

int MesoSettings::parse(LAMMPS *lmp, int narg, char **arg, int iarg)
{
  const std::string word = arg[iarg];
  auto choice = [&](const char *first, const char *second) {
    const std::string value = iarg + 1 < narg ? arg[iarg + 1] : "";
    if (value != first && value != second)
      lmp->error->all(FLERR, "{}: '{}' needs {} or {}, got '{}'", style, word, first, second,
                      value);
    iarg += 2;
    return value == second;
  };
  if (word == "dtcheck" && (accepted & DTCHECK))
    parse_dtcheck(lmp, narg, arg, iarg);
  else if (word == "crossing" && (accepted & CROSSING))
    crossing_resolved = choice("off", "resolved");
  else if (word == "kernel" && (accepted & KERNEL))
    general_kernel = choice("auto", "general");
  else if (word == "size" && (accepted & SIZE))
    size_by_radius = choice("type", "radius");
  return iarg;
}

void MesoSettings::parse_dtcheck(LAMMPS *lmp, int narg, char **arg, int &iarg)
{
  Error *error = lmp->error;
  if (iarg + 1 >= narg) error->all(FLERR, "{}: 'dtcheck' needs warn, error or no", style);
  const std::string word = arg[iarg + 1];
  if (word == "no")
    dtcheck.policy = MesoTimestepCheck::NO;
  else if (word == "warn")
    dtcheck.policy = MesoTimestepCheck::WARN;
  else if (word == "error")
    dtcheck.policy = MesoTimestepCheck::ERROR;
  else
    error->all(FLERR, "{}: unknown dtcheck policy '{}', expected warn, error or no", style, word);
  iarg += 2;
  if (iarg < narg && MesoLuciani::looks_numeric(arg[iarg])) {
    if (iarg + 1 >= narg)
      error->all(FLERR, "{}: dtcheck thresholds come in pairs: WARN ERROR, got only '{}'", style,
                 arg[iarg]);
    double warn = 0.0, stop = 0.0;
    if (!MesoLuciani::parse_number(arg[iarg], warn) ||
        !MesoLuciani::parse_number(arg[iarg + 1], stop))
      error->all(FLERR,
                 "{}: dtcheck thresholds WARN ERROR must be finite decimal numbers, got "
                 "'{}' '{}'",
                 style, arg[iarg], arg[iarg + 1]);
    if (!(warn > 0.0) || !(stop >= warn))
      error->all(FLERR, "{}: dtcheck needs 0 < WARN <= ERROR, got {} {}", style, arg[iarg],
                 arg[iarg + 1]);
    dtcheck.warn_fraction = warn;
    dtcheck.error_fraction = stop;
    iarg += 2;
  }
  if (iarg < narg && strcmp(arg[iarg], "every") == 0) {
    if (!(accepted & EVERY))
      error->all(FLERR, "{}: 'dtcheck ... every N' is a setting of the pair style", style);
    double steps = 0.0;
    if (iarg + 1 >= narg || !MesoLuciani::parse_number(arg[iarg + 1], steps) ||
        !(steps >= 1.0 && steps <= 1.0e9) || steps != std::floor(steps))
      error->all(FLERR, "{}: 'dtcheck ... every' needs a whole number of steps >= 1, got '{}'",
                 style, iarg + 1 < narg ? arg[iarg + 1] : "");
    dtcheck.every = int(steps);
    iarg += 2;
  }
}

std::string MesoSettings::accepted_keywords() const
{
  std::vector<std::string> words;
  if (accepted & DTCHECK) words.emplace_back("'dtcheck'");
  if (accepted & KERNEL) words.emplace_back("'kernel'");
  if (accepted & CROSSING) words.emplace_back("'crossing'");
  if (accepted & SIZE) words.emplace_back("'size'");
  std::string said;
  for (size_t k = 0; k < words.size(); k++)
    said += (k == 0 ? "" : k + 1 == words.size() ? " and " : ", ") + words[k];
  return said;
}

std::string MesoSettings::describe() const
{
  static const char *const POLICY[] = {"no", "warn", "error"};
  std::string said;
  if (accepted & DTCHECK) {
    said += fmt::format("dtcheck {} {:g} {:g}", POLICY[dtcheck.policy], dtcheck.warn_fraction,
                        dtcheck.error_fraction);
    if ((accepted & EVERY) && dtcheck.every > 0) said += fmt::format(" every {}", dtcheck.every);
  }
  if (accepted & KERNEL) said += general_kernel ? " kernel general" : " kernel auto";
  if (accepted & CROSSING) said += crossing_resolved ? " crossing resolved" : " crossing off";
  if (accepted & SIZE) said += size_by_radius ? " size radius" : " size type";
  return said;
}

void MesoSettings::write_restart(FILE *fp) const
{
  const int32_t header[4] = {VERSION, int32_t(dtcheck.policy), int32_t(dtcheck.every),
                             (crossing_resolved ? CROSSING_RESOLVED : 0) |
                                 (general_kernel ? GENERAL_KERNEL : 0) |
                                 (size_by_radius ? SIZE_BY_RADIUS : 0)};
  const double fractions[2] = {dtcheck.warn_fraction, dtcheck.error_fraction};
  fwrite(TAG, 1, sizeof(TAG), fp);
  fwrite(header, sizeof(int32_t), 4, fp);
  fwrite(fractions, sizeof(double), 2, fp);
}

void MesoSettings::read_restart(LAMMPS *lmp, FILE *fp, Layout before_versions)
{
  Record r;
  if (lmp->comm->me == 0) r = read_record(lmp, fp, before_versions);
  MPI_Bcast(&r, int(sizeof(Record)), MPI_BYTE, 0, lmp->world);
  if (r.status > 0)
    lmp->error->all(FLERR,
                    "{}: the restart file's settings record is of version {}, written by a newer "
                    "MESO-LUCIANI; this one reads versions 1 to {}",
                    style, r.status, VERSION);
  if (r.status < 0)
    lmp->error->all(FLERR, "{}: the restart file has a corrupt settings record", style);
  dtcheck.policy = r.policy;
  dtcheck.every = r.every;
  dtcheck.warn_fraction = r.warn_fraction;
  dtcheck.error_fraction = r.error_fraction;
  crossing_resolved = r.flags & CROSSING_RESOLVED;
  general_kernel = r.flags & GENERAL_KERNEL;
  size_by_radius = r.flags & SIZE_BY_RADIUS;
}
