/* -*- c++ -*- ----------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* The few LAMMPS APIs that changed between the supported releases, in one place.

   The branch is chosen by the version of the LAMMPS whose headers are compiled against.
   LAMMPS itself defines no version number macro, only the LAMMPS_VERSION string of
   version.h ("29 Aug 2024"), so the number is read from that string at compile time.
   This works in every build path: the plugin, LAMMPS's CMake and its traditional make.
   The package's own CMake also defines LAMMPS_VERSION_NUMBER (from the same version.h);
   when it is defined it must agree, which catches a plugin configured against one tree
   and compiled against another. */

#ifndef LMP_MESO_LAMMPS_COMPAT_H
#define LMP_MESO_LAMMPS_COMPAT_H

#include "version.h"

#include <string>
#include <type_traits>

namespace LAMMPS_NS {
class Compute;
class Pair;
class Region;
namespace MesoCompat {

  // "29 Aug 2024" -> 20240829, in C++11 constexpr form (single return statements).
  namespace version_parse {
    constexpr bool is_digit(char c)
    {
      return c >= '0' && c <= '9';
    }
    constexpr int digit(char c)
    {
      return c - '0';
    }
    constexpr int day(const char *s)
    {
      return is_digit(s[1]) ? digit(s[0]) * 10 + digit(s[1]) : digit(s[0]);
    }
    constexpr const char *month_text(const char *s)
    {
      return is_digit(s[1]) ? s + 3 : s + 2;
    }
    constexpr bool same_three(const char *a, const char *b)
    {
      return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
    }
    constexpr int month_from(const char *m, const char *names, int k)
    {
      return k > 12 ? 0 : same_three(m, names) ? k : month_from(m, names + 3, k + 1);
    }
    constexpr int month(const char *m)
    {
      return month_from(m, "JanFebMarAprMayJunJulAugSepOctNovDec", 1);
    }
    constexpr int year(const char *y)
    {
      return digit(y[0]) * 1000 + digit(y[1]) * 100 + digit(y[2]) * 10 + digit(y[3]);
    }
    constexpr long number(const char *s)
    {
      return year(month_text(s) + 4) * 10000L + month(month_text(s)) * 100L + day(s);
    }
  }    // namespace version_parse

  constexpr long lammps_version = version_parse::number(LAMMPS_VERSION);
  constexpr long oldest_supported = 20210929;

  static_assert(version_parse::month(version_parse::month_text(LAMMPS_VERSION)) > 0,
                "MESO-LUCIANI: cannot read the LAMMPS version from version.h");
  static_assert(lammps_version >= oldest_supported,
                "MESO-LUCIANI supports LAMMPS 29Sep2021 and newer");
#ifdef LAMMPS_VERSION_NUMBER
  static_assert(
      LAMMPS_VERSION_NUMBER == lammps_version,
      "MESO-LUCIANI: LAMMPS_VERSION_NUMBER does not match the version.h compiled against");
#endif

  // The neighbour-request, communication and region-lookup APIs of 24Mar2022 and later.
  // Each API has one function per branch, templated on the LAMMPS class so that only the
  // branch chosen here is instantiated against the headers at hand.
  using modern_api = std::integral_constant<bool, (lammps_version >= 20220324)>;
  constexpr const char *api_name = modern_api::value ? "24Mar2022+" : "29Sep2021";

  namespace detail {
    template <class NeighborType, class PairType>
    void request_half_list(NeighborType *neighbor, PairType *pair, int, std::true_type)
    {
      neighbor->add_request(pair);
    }
    template <class NeighborType, class PairType>
    void request_half_list(NeighborType *neighbor, PairType *pair, int instance, std::false_type)
    {
      neighbor->request(pair, instance);
    }

    // 29Sep2021 names the reverse communication after its client; 2022 on, one overload set.
    template <class CommType> void legacy_reverse_comm(CommType *comm, Compute *compute)
    {
      comm->reverse_comm_compute(compute);
    }
    template <class CommType> void legacy_reverse_comm(CommType *comm, Pair *pair)
    {
      comm->reverse_comm_pair(pair);
    }
    template <class CommType> void legacy_forward_comm(CommType *comm, Pair *pair)
    {
      comm->forward_comm_pair(pair);
    }
    template <class CommType, class ClientType>
    void forward_comm(CommType *comm, ClientType *client, std::true_type)
    {
      comm->forward_comm(client);
    }
    template <class CommType, class ClientType>
    void forward_comm(CommType *comm, ClientType *client, std::false_type)
    {
      legacy_forward_comm(comm, client);
    }
    template <class CommType, class ClientType>
    void reverse_comm(CommType *comm, ClientType *client, std::true_type)
    {
      comm->reverse_comm(client);
    }
    template <class CommType, class ClientType>
    void reverse_comm(CommType *comm, ClientType *client, std::false_type)
    {
      legacy_reverse_comm(comm, client);
    }

    template <class DomainType>
    Region *find_region(DomainType *domain, const std::string &id, std::true_type)
    {
      return domain->get_region_by_id(id);
    }
    template <class DomainType>
    Region *find_region(DomainType *domain, const std::string &id, std::false_type)
    {
      const int index = domain->find_region(id);
      return index < 0 ? nullptr : domain->regions[index];
    }
  }    // namespace detail

  // A default half neighbour list for a pair style (`instance` is Pair::instance_me).
  template <class NeighborType, class PairType>
  void request_half_list(NeighborType *neighbor, PairType *pair, int instance)
  {
    detail::request_half_list(neighbor, pair, instance, modern_api());
  }

  // Sum a compute's or a pair style's ghost-atom values into their owners
  // (pack/unpack_reverse_comm of the client).
  template <class CommType, class ClientType> void reverse_comm(CommType *comm, ClientType *client)
  {
    detail::reverse_comm(comm, client, modern_api());
  }

  // Copy a pair style's values of owned atoms to their ghosts (pack/unpack_forward_comm).
  template <class CommType, class ClientType> void forward_comm(CommType *comm, ClientType *client)
  {
    detail::forward_comm(comm, client, modern_api());
  }

  // The region with this ID, or nullptr.
  template <class DomainType> Region *find_region(DomainType *domain, const std::string &id)
  {
    return detail::find_region(domain, id, modern_api());
  }

  // Error::one for an error that one rank alone sees.  29Aug2024 throws, and its main() aborts MPI
  // before stdio is flushed, so a piped screen and the log lose the ERROR line: flush what LAMMPS
  // wrote, then let the exception go on.  (29Sep2021's one() flushes and aborts itself.)
  template <class LammpsType>
  void error_one(LammpsType *lmp, const char *file, int line, const std::string &message)
  {
    try {
      lmp->error->one(file, line, message);
    } catch (...) {
      if (lmp->screen) fflush(lmp->screen);
      if (lmp->logfile) fflush(lmp->logfile);
      throw;
    }
  }

  // Thermo::lostflag's value for `thermo_modify lost ignore`: thermo.cpp's unnamed
  // enum {IGNORE, WARN, ERROR}, the same in 29Sep2021 and 29Aug2024, which no header exports.
  constexpr int thermo_lost_ignore = 0;

}    // namespace MesoCompat
}    // namespace LAMMPS_NS

#endif
