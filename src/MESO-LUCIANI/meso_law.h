/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: Luciani's mesoscopic visco-elastic particle model for LAMMPS.

   The force law, and nothing else: no LAMMPS header is included here, so the
   law can be unit-tested on its own and shared by every style of the package
   (pair, ground fix, bond, time-step advice).

   For a pair at distance D approaching at rate Ddot = (v_i - v_j).n:
     elastic piece (K, D0, Dlo, Dhi): F = K (D - D0)  while Dlo <= D < Dhi
     viscous piece (Z, Dlo, Dhi):     F = Z Ddot      while Dlo <= D < Dhi
   F is the sum of all pieces; the force on i is -F n, on j +F n, with
   n = (x_i - x_j)/D.  The energy is U(D) = -int_D^Dcut F_elastic(s) ds.
------------------------------------------------------------------------- */

#ifndef MESO_LUCIANI_LAW_H
#define MESO_LUCIANI_LAW_H

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

// The per-contact path (the law's kernels and the evaluator below) is compiled for the host and,
// in KOKKOS kernels, for the device: KOKKOS_INLINE_FUNCTION where Kokkos is included first, the
// CUDA/HIP qualifiers where a device compiler reads this header on its own, plain inline
// otherwise.  Nothing on that path allocates, throws or calls a std:: algorithm.
#if defined(KOKKOS_INLINE_FUNCTION)
#define MESO_INLINE KOKKOS_INLINE_FUNCTION
#elif defined(__CUDACC__) || defined(__HIPCC__)
#define MESO_INLINE __host__ __device__ inline
#else
#define MESO_INLINE inline
#endif

namespace MesoLuciani {

MESO_INLINE double larger(double a, double b)
{
  return a < b ? b : a;
}
MESO_INLINE double smaller(double a, double b)
{
  return b < a ? b : a;
}

enum class PieceKind : int { Elastic = 0, Viscous = 1 };

// One linear piece acting while lo <= D < hi.  For a viscous piece d0 is unused.
struct Piece {
  PieceKind kind;
  double k;     // K (force per length) or Z (force per velocity)
  double d0;    // rest length of an elastic piece
  double lo, hi;
};

// Everything one pair_coeff line says about one type pair.
struct PairLaw {
  // Only four-parameter laws can be mixed and ramped by fix adapt: their
  // thresholds are apparent particle sizes, which is what mixing assumes.
  bool four_parameter = false;
  double K = 0.0, De = 0.0, Z = 0.0, Dv = 0.0;
  std::vector<Piece> pieces;

  double cutoff() const
  {
    double cut = 0.0;
    for (const Piece &p : pieces) cut = std::max(cut, p.hi);
    return cut;
  }
  bool has(PieceKind kind) const
  {
    for (const Piece &p : pieces)
      if (p.kind == kind && p.k != 0.0) return true;
    return false;
  }
  // Whether a piece of this kind with a non-zero coefficient acts at distance r: an elastic
  // contact or a viscous link in the sense of the paper's section 5.1.6.
  bool acts(PieceKind kind, double r) const
  {
    for (const Piece &p : pieces)
      if (p.kind == kind && p.k != 0.0 && p.lo <= r && r < p.hi) return true;
    return false;
  }
  bool same_pieces(const PairLaw &other) const
  {
    if (pieces.size() != other.pieces.size()) return false;
    for (size_t n = 0; n < pieces.size(); n++) {
      const Piece &a = pieces[n], &b = other.pieces[n];
      if (a.kind != b.kind || a.k != b.k || a.d0 != b.d0 || a.lo != b.lo || a.hi != b.hi)
        return false;
    }
    return true;
  }
  bool has_viscous() const { return has(PieceKind::Viscous); }
  bool has_elastic() const { return has(PieceKind::Elastic); }
  // A pair without any non-zero coefficient exerts no force at all and needs no neighbours.
  bool interacts() const { return has_elastic() || has_viscous(); }
};

// "K De Z Dv" means "elastic K De 0 De viscous Z 0 Dv": a collision spring whose
// rest length is its threshold, plus a dashpot acting within Dv.
inline PairLaw four_parameter_law(double K, double De, double Z, double Dv)
{
  PairLaw law;
  law.four_parameter = true;
  law.K = K;
  law.De = De;
  law.Z = Z;
  law.Dv = Dv;
  if (De > 0.0) law.pieces.push_back({PieceKind::Elastic, K, De, 0.0, De});
  if (Dv > 0.0) law.pieces.push_back({PieceKind::Viscous, Z, 0.0, 0.0, Dv});
  return law;
}

// The paper's profiles (Figure 3), as four-parameter laws.
inline PairLaw ip1(double K, double De)
{
  return four_parameter_law(K, De, 0.0, 0.0);
}
inline PairLaw ip2(double Z, double Dv)
{
  return four_parameter_law(0.0, Dv, Z, Dv);
}
inline PairLaw ip3(double K, double Z, double D)
{
  return four_parameter_law(K, D, Z, D);
}

// Stiffnesses mix geometrically, thresholds (apparent sizes) arithmetically.
// Returns false when either side is not a four-parameter law.
inline bool mix(const PairLaw &a, const PairLaw &b, PairLaw &mixed)
{
  if (!a.four_parameter || !b.four_parameter) return false;
  mixed = four_parameter_law(std::sqrt(a.K * b.K), 0.5 * (a.De + b.De), std::sqrt(a.Z * b.Z),
                             0.5 * (a.Dv + b.Dv));
  return true;
}

/* ---------------------------------------------------------------------------
   Parsing.  The error callback receives a message that names the bad argument;
   inside LAMMPS it calls error->all() and never returns.  If it does return,
   the parser returns false.
--------------------------------------------------------------------------- */

using ErrorSink = std::function<void(const std::string &)>;

// A finite decimal number (12, -0.5, 1e-3); not hexadecimal (0x10), inf or nan, which strtod
// would accept.
inline bool parse_number(const std::string &text, double &value)
{
  if (text.empty() || text.find_first_not_of("0123456789+-.eE") != std::string::npos) return false;
  char *end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(value);
}

// Reads numbered arguments for the parsers below; every failure goes through `error` and
// makes the parser return false.
struct ArgumentReader {
  const std::vector<std::string> &args;
  const ErrorSink &error;
  bool fail(const std::string &msg) const
  {
    error(msg);
    return false;
  }
  bool number(size_t i, const char *name, double &value) const
  {
    if (i >= args.size()) return fail(std::string("missing value for ") + name);
    if (!parse_number(args[i], value))
      return fail(std::string("expected a finite decimal number for ") + name + ", got '" +
                  args[i] + "'");
    return true;
  }
};

// The shortest decimal text that reads back as exactly `value` (0.05, not 0.050000000000000003).
inline std::string exact_text(double value)
{
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

// A piece whose force or energy, within its own range, is beyond a double (1.8e308) would put
// inf and then NaN into the forces: refused, whatever the time step.  `what` names the piece
// as the user wrote it.
inline bool check_piece_magnitudes(PieceKind kind, double k, double d0, double lo, double hi,
                                   const std::string &what, const ErrorSink &error)
{
  if (!std::isfinite(hi * hi)) {
    error(what + ": the threshold " + exact_text(hi) +
          " squared is beyond double precision (the neighbour lists compare squared distances); "
          "use smaller length units");
    return false;
  }
  if (kind != PieceKind::Elastic) return true;
  const double span = std::max(std::fabs(d0 - lo), std::fabs(d0 - hi));
  if (!std::isfinite(k * span) || !std::isfinite(0.5 * k * span * span)) {
    error(what + ": its force K |D - D0| (up to " + exact_text(std::fabs(k) * span) +
          ") or energy K (D - D0)^2 / 2 within its range is beyond double precision "
          "(1.8e308); use smaller units or coefficients");
    return false;
  }
  return true;
}

// The one check of four-parameter values, for pair_coeff and fix adapt alike.
inline bool check_four_parameter(double K, double De, double Z, double Dv, const ErrorSink &error)
{
  auto fail = [&](const std::string &msg) {
    error(msg);
    return false;
  };
  if (!std::isfinite(K + De + Z + Dv))
    return fail("K, De, Z and Dv must be finite, got " + exact_text(K) + " " + exact_text(De) +
                " " + exact_text(Z) + " " + exact_text(Dv));
  if (K < 0.0) return fail("K must be >= 0 in the four-parameter form, got " + exact_text(K));
  if (De < 0.0) return fail("threshold De must be >= 0, got " + exact_text(De));
  if (Z < 0.0)
    return fail("Z must be >= 0 (a negative viscosity pumps energy in), got " + exact_text(Z));
  if (Dv < 0.0) return fail("threshold Dv must be >= 0, got " + exact_text(Dv));
  if (De == 0.0 && Dv == 0.0) return fail("at least one threshold, De or Dv, must be > 0");
  const std::string values = "K De Z Dv = " + exact_text(K) + " " + exact_text(De) + " " +
      exact_text(Z) + " " + exact_text(Dv);
  return check_piece_magnitudes(PieceKind::Elastic, K, De, 0.0, De, values, error) &&
      check_piece_magnitudes(PieceKind::Viscous, Z, 0.0, 0.0, Dv, values, error);
}

// A word that can only have been meant as a number: 'nan', 'inf', '0x10', '1.5.2'.
inline bool looks_numeric(const std::string &word)
{
  if (word.empty()) return false;
  const char c = word[0];
  if ((c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.') return true;
  std::string lower;
  for (char ch : word) lower += char(std::tolower(static_cast<unsigned char>(ch)));
  return lower == "nan" || lower == "inf" || lower == "infinity";
}

// How many words of args, from `start` on, make up one law: 4 for the four-parameter form, or
// the run of 'elastic' (5 words) and 'viscous' (4 words) pieces.  What follows is the caller's
// (keywords of a fix, say); parse_law() then checks the words themselves.
inline size_t law_extent(const std::vector<std::string> &args, size_t start)
{
  if (start >= args.size()) return 0;
  if (looks_numeric(args[start])) return std::min<size_t>(4, args.size() - start);
  size_t i = start;
  while (i < args.size()) {
    const size_t words = args[i] == "elastic" ? 5 : args[i] == "viscous" ? 4 : 0;
    if (words == 0) break;
    i = std::min(args.size(), i + words);
  }
  return i - start;
}

inline bool parse_law(const std::vector<std::string> &args, PairLaw &law, const ErrorSink &error)
{
  const ArgumentReader reader{args, error};
  auto fail = [&](const std::string &msg) {
    return reader.fail(msg);
  };
  auto number = [&](size_t i, const char *name, double &value) {
    return reader.number(i, name, value);
  };
  if (args.empty()) return fail("expected 'K De Z Dv' or 'elastic ...'/'viscous ...' pieces");

  law = PairLaw();
  if (looks_numeric(args[0])) {
    if (args.size() != 4)
      return fail("the four-parameter form takes exactly 4 values 'K De Z Dv', got " +
                  std::to_string(args.size()));
    double K, De, Z, Dv;
    if (!number(0, "K", K) || !number(1, "De", De) || !number(2, "Z", Z) || !number(3, "Dv", Dv))
      return false;
    if (!check_four_parameter(K, De, Z, Dv, error)) return false;
    law = four_parameter_law(K, De, Z, Dv);
    return true;
  }

  size_t i = 0;
  while (i < args.size()) {
    const std::string &word = args[i];
    Piece p{PieceKind::Elastic, 0.0, 0.0, 0.0, 0.0};
    const size_t first = i;
    size_t lo_at = i + 3;    // where Dlo stands: messages quote the numbers as they were given
    if (word == "elastic") {
      if (!number(i + 1, "elastic K", p.k) || !number(i + 2, "elastic D0", p.d0) ||
          !number(i + 3, "elastic Dlo", p.lo) || !number(i + 4, "elastic Dhi", p.hi))
        return false;
      i += 5;
    } else if (word == "viscous") {
      p.kind = PieceKind::Viscous;
      if (!number(i + 1, "viscous Z", p.k) || !number(i + 2, "viscous Dlo", p.lo) ||
          !number(i + 3, "viscous Dhi", p.hi))
        return false;
      if (p.k < 0.0)
        return fail("viscous Z must be >= 0 (a negative viscosity pumps energy in), got " +
                    args[i + 1]);
      lo_at = i + 2;
      i += 4;
    } else {
      return fail("unknown keyword '" + word + "', expected 'elastic' or 'viscous'");
    }
    if (p.lo < 0.0) return fail("threshold Dlo must be >= 0, got " + args[lo_at]);
    if (p.lo >= p.hi)
      return fail("a piece needs Dlo < Dhi, got Dlo=" + args[lo_at] + " Dhi=" + args[lo_at + 1]);
    std::string piece_words;
    for (size_t w = first; w < i; w++) piece_words += (w > first ? " " : "") + args[w];
    if (!check_piece_magnitudes(p.kind, p.k, p.d0, p.lo, p.hi, "'" + piece_words + "'", error))
      return false;
    law.pieces.push_back(p);
  }
  return true;
}

// The arguments that make parse_law() rebuild `law` exactly (for write_data).
inline std::string format_law(const PairLaw &law)
{
  std::string out;
  auto add = [&](double v) {
    out += " " + exact_text(v);
  };
  if (law.four_parameter) {
    add(law.K);
    add(law.De);
    add(law.Z);
    add(law.Dv);
  } else {
    for (const Piece &p : law.pieces) {
      if (p.kind == PieceKind::Elastic) {
        out += " elastic";
        add(p.k);
        add(p.d0);
      } else {
        out += " viscous";
        add(p.k);
      }
      add(p.lo);
      add(p.hi);
    }
  }
  return out.empty() ? out : out.substr(1);
}

// A flat record of doubles for binary restart files, and its inverse.
inline std::vector<double> serialize_law(const PairLaw &law)
{
  std::vector<double> out = {law.four_parameter ? 1.0 : 0.0, law.K, law.De, law.Z, law.Dv,
                             double(law.pieces.size())};
  for (const Piece &p : law.pieces) {
    out.push_back(double(int(p.kind)));
    out.push_back(p.k);
    out.push_back(p.d0);
    out.push_back(p.lo);
    out.push_back(p.hi);
  }
  return out;
}

inline bool deserialize_law(const std::vector<double> &in, PairLaw &law)
{
  if (in.size() < 6) return false;
  const size_t n = size_t(in[5]);
  if (in.size() != 6 + 5 * n) return false;
  law = PairLaw();
  law.four_parameter = in[0] != 0.0;
  law.K = in[1];
  law.De = in[2];
  law.Z = in[3];
  law.Dv = in[4];
  for (size_t m = 0; m < n; ++m) {
    const double *q = &in[6 + 5 * m];
    law.pieces.push_back(
        {q[0] == 0.0 ? PieceKind::Elastic : PieceKind::Viscous, q[1], q[2], q[3], q[4]});
  }
  return true;
}

/* ---------------------------------------------------------------------------
   Permanent links (bond_style meso/visco-elastic, the paper's section 4.1):
   F = K (D - D0) + Z Ddot at every length, with the same sign convention as the
   pair law (the force on i is -F n).  A breakable link breaks for good once D
   exceeds Dbreak.  A plastic link's rest length creeps toward D at `rate` (per
   unit time) while |D - D0| exceeds Dyield: dD0/dt = rate (D - D0), integrated
   exactly over one step at fixed D.
--------------------------------------------------------------------------- */

struct BondCoeff {
  double K = 0.0, D0 = 0.0, Z = 0.0;
  double Dbreak = INFINITY;    // no break
  double Dyield = INFINITY;    // no plasticity
  double rate = 0.0;
  bool breakable() const { return std::isfinite(Dbreak); }
  bool plastic() const { return std::isfinite(Dyield) && rate > 0.0; }
};

MESO_INLINE double bond_force(double K, double rest, double Z, double D, double Ddot)
{
  return K * (D - rest) + Z * Ddot;
}

MESO_INLINE double bond_energy(double K, double rest, double D)
{
  const double stretch = D - rest;
  return 0.5 * K * stretch * stretch;
}

inline double crept_rest_length(double rest, double D, double Dyield, double rate, double dt)
{
  if (!(std::fabs(D - rest) > Dyield)) return rest;
  return D - (D - rest) * std::exp(-rate * dt);
}

// bond_coeff N K D0 Z [break Dbreak] [plastic Dyield rate]  (args without N)
// The one check of a bond type's coefficients, for bond_coeff, fix adapt and files alike.
inline bool check_bond_coeff(const BondCoeff &c, const ErrorSink &error)
{
  auto fail = [&](const std::string &msg) {
    error(msg);
    return false;
  };
  if (!(c.K >= 0.0) || !std::isfinite(c.K)) return fail("K must be >= 0, got " + exact_text(c.K));
  if (!(c.D0 >= 0.0) || !std::isfinite(c.D0))
    return fail("rest length D0 must be >= 0, got " + exact_text(c.D0));
  if (!(c.Z >= 0.0) || !std::isfinite(c.Z))
    return fail("Z must be >= 0 (a negative viscosity pumps energy in), got " + exact_text(c.Z));
  if (c.breakable() && !(c.Dbreak > c.D0))
    return fail("break needs Dbreak > D0, got Dbreak=" + exact_text(c.Dbreak) +
                " D0=" + exact_text(c.D0));
  if (std::isfinite(c.Dyield) && !(c.Dyield >= 0.0))
    return fail("plastic Dyield must be >= 0, got " + exact_text(c.Dyield));
  return true;
}

inline bool parse_bond_coeff(const std::vector<std::string> &args, BondCoeff &c,
                             const ErrorSink &error)
{
  const ArgumentReader reader{args, error};
  auto fail = [&](const std::string &msg) {
    return reader.fail(msg);
  };
  auto number = [&](size_t i, const char *name, double &value) {
    return reader.number(i, name, value);
  };
  c = BondCoeff();
  if (args.size() < 3)
    return fail("expected 'K D0 Z [break Dbreak] [plastic Dyield rate]', got " +
                std::to_string(args.size()) + " values");
  if (!number(0, "K", c.K) || !number(1, "D0", c.D0) || !number(2, "Z", c.Z)) return false;
  size_t i = 3;
  while (i < args.size()) {
    if (args[i] == "break") {
      if (!number(i + 1, "break Dbreak", c.Dbreak)) return false;
      i += 2;
    } else if (args[i] == "plastic") {
      if (!number(i + 1, "plastic Dyield", c.Dyield) || !number(i + 2, "plastic rate", c.rate))
        return false;
      if (!(c.rate > 0.0)) return fail("plastic rate must be > 0, got " + args[i + 2]);
      i += 3;
    } else {
      return fail("unknown keyword '" + args[i] + "', expected 'break' or 'plastic'");
    }
  }
  return check_bond_coeff(c, error);
}

// The arguments that make parse_bond_coeff() rebuild `c` exactly (for write_data).
inline std::string format_bond_coeff(const BondCoeff &c)
{
  std::string out = exact_text(c.K) + " " + exact_text(c.D0) + " " + exact_text(c.Z);
  if (c.breakable()) out += " break " + exact_text(c.Dbreak);
  if (c.plastic()) out += " plastic " + exact_text(c.Dyield) + " " + exact_text(c.rate);
  return out;
}

/* ---------------------------------------------------------------------------
   The packed table the inner loops read: one small record per type pair, and
   one flat array of pieces (elastic first, then viscous, per pair).
   Four-parameter pairs keep their values in the record too, so a kernel that
   knows every pair is four-parameter needs no loop over pieces.
--------------------------------------------------------------------------- */

struct PackedPiece {
  double k, d0, lo, hi;
};

// One cache line per type pair: everything the four-parameter kernels read about the pair.
struct alignas(64) PackedPair {
  double cutsq;
  double coincident_sq;    // below this squared distance the direction comes from the IDs
  double k, de;            // four-parameter elastic piece (zero for piecewise pairs)
  double z, dv;            // four-parameter viscous piece
  double reach_sq;         // (cutoff + crossing margin)^2: how far "crossing resolved" looks
  double cut;              // the cutoff itself (zero for a pair that does not interact)
};

// Where a pair's pieces sit in the flat piece array (elastic first, then viscous).
struct PieceRange {
  int first_elastic, n_elastic, first_viscous, n_viscous;
};

// Below this fraction of the cutoff, (x_i - x_j)/D is round-off; use the ID-based direction.
constexpr double coincident_fraction = 1.0e-10;

// What the kernels read of a PackedTable: plain pointers, so that a device kernel can hold one
// over device copies of the same three arrays (the KOKKOS styles upload them).
struct TableView {
  const PackedPair *pairs = nullptr;
  const PieceRange *ranges = nullptr;
  const PackedPiece *pieces = nullptr;
  int stride = 0;
  double margin = 0.0;

  MESO_INLINE const PackedPair &pair(int itype, int jtype) const
  {
    return pairs[itype * stride + jtype];
  }
  MESO_INLINE const PieceRange &range(const PackedPair &p) const { return ranges[&p - pairs]; }
};

class PackedTable {
 public:
  int stride = 0;    // ntypes + 1, so types index from 1 as in LAMMPS
  bool any_elastic = false;
  bool any_viscous = false;
  bool all_four_parameter = true;
  double margin = 0.0;    // the crossing margin reach_sq includes
  std::vector<PackedPair> pairs;
  std::vector<PieceRange> ranges;
  std::vector<PackedPiece> pieces;

  // laws[i * (ntypes+1) + j] for 1 <= i, j <= ntypes; `crossing_margin` widens the reach of
  // interacting pairs for "crossing resolved" (swept_force).
  void build(int ntypes, const std::vector<PairLaw> &laws, double crossing_margin = 0.0)
  {
    stride = ntypes + 1;
    pairs.assign(size_t(stride) * stride, PackedPair{0, 0, 0, 0, 0, 0, 0, 0});
    ranges.assign(size_t(stride) * stride, PieceRange{0, 0, 0, 0});
    pieces.clear();
    any_elastic = false;
    any_viscous = false;
    all_four_parameter = true;
    margin = crossing_margin;
    for (int i = 1; i <= ntypes; ++i)
      for (int j = 1; j <= ntypes; ++j) {
        const PairLaw &law = laws[size_t(i) * stride + j];
        PackedPair &p = pairs[size_t(i) * stride + j];
        const double cut = law.interacts() ? law.cutoff() : 0.0;
        p.cut = cut;
        p.cutsq = cut * cut;
        p.reach_sq = cut > 0.0 ? (cut + crossing_margin) * (cut + crossing_margin) : 0.0;
        p.coincident_sq = p.cutsq * coincident_fraction * coincident_fraction;
        if (law.four_parameter) {
          p.k = law.De > 0.0 ? law.K : 0.0;
          p.de = law.De;
          p.z = law.Dv > 0.0 ? law.Z : 0.0;
          p.dv = law.Dv;
        } else {
          all_four_parameter = false;
        }
        any_elastic = any_elastic || law.has_elastic();
        any_viscous = any_viscous || law.has_viscous();
        PieceRange &range = ranges[size_t(i) * stride + j];
        for (int pass = 0; pass < 2; ++pass) {
          const PieceKind kind = pass == 0 ? PieceKind::Elastic : PieceKind::Viscous;
          int &first = pass == 0 ? range.first_elastic : range.first_viscous;
          int &count = pass == 0 ? range.n_elastic : range.n_viscous;
          first = int(pieces.size());
          count = 0;
          for (const Piece &q : law.pieces)
            if (q.kind == kind) {
              pieces.push_back({q.k, q.d0, q.lo, q.hi});
              ++count;
            }
        }
      }
  }

  const PackedPair &pair(int itype, int jtype) const
  {
    return pairs[size_t(itype) * stride + jtype];
  }
  TableView view() const
  {
    TableView v;
    v.pairs = pairs.data();
    v.ranges = ranges.data();
    v.pieces = pieces.data();
    v.stride = stride;
    v.margin = margin;
    return v;
  }
  operator TableView() const { return view(); }
};

// Evaluation at distance r.  PIECEWISE=false reads only the four-parameter record, which is
// exact for four-parameter pairs; PIECEWISE=true walks the pieces and is exact for every pair.
// (Testing r rather than r^2 against the thresholds measured faster: doc/performance.md.)

template <bool PIECEWISE>
MESO_INLINE double elastic_force(const TableView &t, const PackedPair &p, double r)
{
  if (!PIECEWISE) return r < p.de ? p.k * (r - p.de) : 0.0;
  const PieceRange &range = t.range(p);
  const PackedPiece *q = t.pieces + range.first_elastic;
  double f = 0.0;
  for (int m = 0; m < range.n_elastic; ++m)
    if (r >= q[m].lo && r < q[m].hi) f += q[m].k * (r - q[m].d0);
  return f;
}

template <bool PIECEWISE>
MESO_INLINE double viscous_force(const TableView &t, const PackedPair &p, double r, double rdot)
{
  if (!PIECEWISE) return r < p.dv ? p.z * rdot : 0.0;
  const PieceRange &range = t.range(p);
  const PackedPiece *q = t.pieces + range.first_viscous;
  double zsum = 0.0;
  for (int m = 0; m < range.n_viscous; ++m)
    if (r >= q[m].lo && r < q[m].hi) zsum += q[m].k;
  return zsum * rdot;
}

/* ---------------------------------------------------------------------------
   Thresholds crossed inside a step ("crossing resolved").  Velocity Verlet
   kicks with F(t) dt, the force at the step standing for the whole interval
   [t - dt/2, t + dt/2].  Where a piece switches on or off inside it, that
   rounds its switching time to a whole step: the impulse is wrong by up to
   the force's jump times dt, a first-order error whose sign depends on the
   phase.  Instead each piece gives its mean over the distances the pair
   sweeps in the interval, D(s) = D + Ddot (s - t), that is over
   [D - h, D + h] with h = |Ddot| dt / 2.  Inside a piece the mean of a linear
   force is its value at D, so away from thresholds nothing changes; across
   one, a piece contributes in proportion to the part of the sweep it covers.
   D and Ddot are known at the step: no history is kept.  The pair must be
   visited while D - h < cutoff: the caller widens its cutoff by h.
--------------------------------------------------------------------------- */

// The part of [lo, hi) that the sweep [r - h, r + h] covers, as [a, b) and as a fraction.
MESO_INLINE double swept_fraction(double lo, double hi, double r, double h, double &a, double &b)
{
  if (!(h > 0.0)) {    // no motion: the piece acts or not, as at a point
    a = b = r;
    return r >= lo && r < hi ? 1.0 : 0.0;
  }
  a = larger(lo, r - h);
  b = smaller(hi, r + h);
  return b > a ? (b - a) / (2.0 * h) : 0.0;
}

// The mean force of every piece over the sweep, elastic and viscous (the latter returned
// in `viscous` too, for the dissipation tally).  As h -> 0 it is elastic_force +
// viscous_force.
MESO_INLINE double swept_force(const TableView &t, const PackedPair &p, double r, double rdot,
                               double h, double &viscous)
{
  const PieceRange &range = t.range(p);
  const PackedPiece *q = t.pieces + range.first_elastic;
  double f = 0.0, a, b;
  for (int m = 0; m < range.n_elastic; ++m) {
    const double w = swept_fraction(q[m].lo, q[m].hi, r, h, a, b);
    if (w > 0.0) f += w * q[m].k * (h > 0.0 ? 0.5 * (a + b) - q[m].d0 : r - q[m].d0);
  }
  q = t.pieces + range.first_viscous;
  double zsum = 0.0;
  for (int m = 0; m < range.n_viscous; ++m)
    zsum += swept_fraction(q[m].lo, q[m].hi, r, h, a, b) * q[m].k;
  viscous = zsum * rdot;
  return f + viscous;
}

// U(D) = -int_D^cut F_elastic: each piece contributes K/2 [(max(D,lo)-D0)^2 - (hi-D0)^2]
// below hi.  Both forms evaluate the same expression, so the specialised kernel is
// bit-identical.
template <bool PIECEWISE>
MESO_INLINE double elastic_energy(const TableView &t, const PackedPair &p, double r)
{
  if (!PIECEWISE) {
    if (r >= p.de) return 0.0;
    const double a = r - p.de;
    return 0.5 * p.k * (a * a);
  }
  const PieceRange &range = t.range(p);
  const PackedPiece *q = t.pieces + range.first_elastic;
  double u = 0.0;
  for (int m = 0; m < range.n_elastic; ++m) {
    if (r >= q[m].hi) continue;
    const double a = larger(r, q[m].lo) - q[m].d0;
    const double b = q[m].hi - q[m].d0;
    u += 0.5 * q[m].k * (a * a - b * b);
  }
  return u;
}

/* ---------------------------------------------------------------------------
   Sizes per atom ("size radius").  A law's distances (D0, Dlo, Dhi, so De and
   Dv) are then ratios of the pair's contact distance s = R_i + R_j, and its
   coefficients keep their units: K a force per length, Z per velocity.  The
   law with every distance times s is, at distance D,
     elastic  s F_e(D/s),   viscous  F_v(D/s, Ddot),   energy  s^2 U(D/s),
   so the kernels evaluate the ratio law at D/s and need no per-pair table.
--------------------------------------------------------------------------- */

// The law with every distance multiplied by s: what "size radius" applies to a pair whose
// radii sum to s (the tests' reference for the scaled evaluation).
inline PairLaw scaled_law(const PairLaw &law, double s)
{
  PairLaw out = law;
  out.De *= s;
  out.Dv *= s;
  for (Piece &p : out.pieces) {
    p.d0 *= s;
    p.lo *= s;
    p.hi *= s;
  }
  return out;
}

/* ---------------------------------------------------------------------------
   Time-step advice.  LAMMPS's velocity Verlet evaluates the force at step n+1
   with the half-step velocity v(n+1/2), so for the two-body damped oscillator
   mu x'' = -K x - Z x' it is the leapfrog map
     u' = (1 - b) u - (a/dt) x,   x' = (1 - a) x + dt (1 - b) u,
   with a = (omega dt)^2, b = Z dt / mu.  Its eigenvalues stay in the unit
   circle iff 0 <= b <= 2 and a + 2b <= 4, that is
     dt <= (2/omega) (sqrt(1 + zeta^2) - zeta),  zeta = Z / (2 sqrt(K mu)),
   and dt <= 2 mu / Z when K = 0.  (Jury's criteria on trace 2 - a - b and
   determinant 1 - b; the second bound is the looser one whenever K > 0.)
--------------------------------------------------------------------------- */

inline double critical_timestep(double K, double Z, double mu)
{
  K = std::max(K, 0.0);
  Z = std::max(Z, 0.0);
  if (!(mu > 0.0) || (K == 0.0 && Z == 0.0)) return INFINITY;
  if (K == 0.0) return 2.0 * mu / Z;
  // square roots taken apart, and sqrt(1 + zeta^2) - zeta as 1 / (hypot(1, zeta) + zeta): no
  // overflow or cancellation for any finite K, Z and mu (K = 1e308 has a tiny dt_c, not 0)
  const double omega = std::sqrt(K) / std::sqrt(mu);
  const double zeta = Z / (2.0 * std::sqrt(K) * std::sqrt(mu));
  return 2.0 / omega / (std::hypot(1.0, zeta) + zeta);
}

// The smallest total slope of elastic pieces acting at the same distance, and where: below 0
// the pair is unstable there (it accelerates apart or together instead of oscillating), which
// no critical time step describes.  Returns false if no distance has a negative total.
inline bool softest(const PairLaw &law, double &K, double &lo, double &hi)
{
  K = 0.0;
  bool negative = false;
  for (const Piece &at : law.pieces) {
    double k = 0.0, next = INFINITY;
    for (const Piece &p : law.pieces) {
      if (p.kind == PieceKind::Elastic && at.lo >= p.lo && at.lo < p.hi) k += p.k;
      if (p.lo > at.lo) next = std::min(next, p.lo);
      if (p.hi > at.lo) next = std::min(next, p.hi);
    }
    if (k < K) {
      K = k;
      lo = at.lo;
      hi = next;
      negative = true;
    }
  }
  return negative;
}

// The largest jump of the force at a threshold (from inside to outside), and where: each
// crossing of a jump changes the energy by up to |jump| |dD/dt| dt, so the energy is kept only
// to first order in dt.  Elastic forces only: viscous pieces dissipate anyway.
inline double largest_force_jump(const PairLaw &law, double &at)
{
  double worst = 0.0;
  at = 0.0;
  auto elastic_force_at = [&](double D, bool inside) {
    double F = 0.0;
    for (const Piece &p : law.pieces)
      if (p.kind == PieceKind::Elastic &&
          (inside ? (D > p.lo && D <= p.hi) : (D >= p.lo && D < p.hi)))
        F += p.k * (D - p.d0);
    return F;
  };
  for (const Piece &p : law.pieces)
    for (double D : {p.lo, p.hi}) {
      if (D <= 0.0) continue;
      const double jump = std::fabs(elastic_force_at(D, true) - elastic_force_at(D, false));
      if (jump > worst) {
        worst = jump;
        at = D;
      }
    }
  return worst;
}

// The largest total slope of elastic pieces, and of viscous pieces, acting at the same
// distance: the stiffest the pair can be.  Sums only change at piece boundaries.
inline void stiffest(const PairLaw &law, double &K, double &Z)
{
  K = Z = 0.0;
  for (const Piece &at : law.pieces) {
    double k = 0.0, z = 0.0;
    for (const Piece &p : law.pieces)
      if (at.lo >= p.lo && at.lo < p.hi) (p.kind == PieceKind::Elastic ? k : z) += p.k;
    K = std::max(K, k);
    Z = std::max(Z, z);
  }
}

// The total slopes of the elastic and of the viscous pieces acting at distance r (a negative
// elastic total counts as 0: it does not stiffen the network).
inline void active_slopes(const PairLaw &law, double r, double &K, double &Z)
{
  K = Z = 0.0;
  for (const Piece &p : law.pieces)
    if (p.lo <= r && r < p.hi) (p.kind == PieceKind::Elastic ? K : Z) += p.k;
  K = std::max(K, 0.0);
}

/* ---------------------------------------------------------------------------
   The stability limit of a contact network.  Linearised about the positions
   now, the contacts make a stiffness matrix S and a damping matrix C over the
   coordinates of the atoms that move: a contact of slope k along the unit
   vector n adds k n n^T to the diagonal blocks of its two atoms and -k n n^T
   between them; an atom that no integrator moves (a wall) is a fixed end, and
   its rows are left out.  The fastest mode has omega^2 = lambda_S, the largest
   eigenvalue of the symmetric M^-1/2 S M^-1/2, and a damping rate up to
   lambda_C, the same for C; it obeys the two-body criterion:
     dt_c = critical_timestep(lambda_S, lambda_C, 1).
   Exact for the undamped network and for dashpots in proportion to the
   springs; for one contact it is the two-body dt_c (lambda_S = k/mu).
   The largest eigenvalues come from Lanczos iterations (one pass over the
   contacts each): the largest Ritz value theta of the tridiagonal matrix T
   they build rises to lambda from below, fastest at the end of the spectrum,
   and beta |s| (s the last entry of theta's unit eigenvector in T, beta the
   next off-diagonal) bounds its distance to an eigenvalue of the network, so
   theta + beta |s| is what the advice uses.  Checked against the limits
   measured by bisection in unittest/python/test_network_timestep.py.
--------------------------------------------------------------------------- */

// The largest eigenvalue of the symmetric tridiagonal matrix with diagonal a[0, n) and
// off-diagonal b[0, n-1), by bisection on Sturm counts (the number of eigenvalues below x
// is the number of negative pivots of T - x I).
inline double largest_tridiagonal_eigenvalue(const std::vector<double> &a,
                                             const std::vector<double> &b)
{
  const size_t n = a.size();
  if (n == 0) return 0.0;
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < n; ++i) {
    const double reach = (i > 0 ? std::fabs(b[i - 1]) : 0.0) + (i + 1 < n ? std::fabs(b[i]) : 0.0);
    lo = std::min(lo, a[i] - reach);
    hi = std::max(hi, a[i] + reach);
  }
  const double tiny = 1e-300;
  auto below = [&](double x) {
    size_t count = 0;
    double pivot = 1.0;
    for (size_t i = 0; i < n; ++i) {
      pivot = a[i] - x - (i > 0 ? b[i - 1] * b[i - 1] / pivot : 0.0);
      if (pivot == 0.0) pivot = -tiny;
      if (pivot < 0.0) ++count;
    }
    return count;
  };
  for (int step = 0; step < 200 && hi - lo > 1e-15 * std::max(std::fabs(lo), std::fabs(hi));
       ++step) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (below(mid) == n ? hi : lo) = mid;
  }
  return hi;
}

// The last entry of the unit eigenvector of that matrix for its eigenvalue theta, by two steps
// of inverse iteration (Gaussian elimination with partial pivoting on T - theta I).
inline double last_eigenvector_entry(const std::vector<double> &a, const std::vector<double> &b,
                                     double theta)
{
  const size_t n = a.size();
  if (n == 1) return 1.0;
  const double tiny = 1e-300 + 1e-15 * std::fabs(theta);
  std::vector<double> y(n, 1.0);
  for (int sweep = 0; sweep < 2; ++sweep) {
    // rows of the banded matrix as it is eliminated: diagonal d, first and second upper u1, u2
    std::vector<double> d(n), u1(n, 0.0), u2(n, 0.0), l(n, 0.0), r(y);
    for (size_t i = 0; i < n; ++i) d[i] = a[i] - theta;
    for (size_t i = 0; i + 1 < n; ++i) u1[i] = b[i];
    for (size_t i = 0; i + 1 < n; ++i) {
      double below_d = b[i], below_u1 = d[i + 1], below_u2 = i + 2 < n ? b[i + 1] : 0.0;
      double below_r = r[i + 1];
      if (std::fabs(below_d) > std::fabs(d[i])) {    // swap rows i and i + 1
        std::swap(d[i], below_d);
        std::swap(u1[i], below_u1);
        std::swap(u2[i], below_u2);
        std::swap(r[i], below_r);
      }
      if (d[i] == 0.0) d[i] = tiny;
      const double f = below_d / d[i];
      d[i + 1] = below_u1 - f * u1[i];
      u1[i + 1] = below_u2 - f * u2[i];
      r[i + 1] = below_r - f * r[i];
    }
    if (d[n - 1] == 0.0) d[n - 1] = tiny;
    for (size_t k = n; k-- > 0;) {
      double s = r[k];
      if (k + 1 < n) s -= u1[k] * y[k + 1];
      if (k + 2 < n) s -= u2[k] * y[k + 2];
      y[k] = s / d[k];
    }
    double norm = 0.0;
    for (const double v : y) norm = std::max(norm, std::fabs(v));
    for (double &v : y) v /= norm;
  }
  double norm = 0.0;
  for (const double v : y) norm += v * v;
  return y[n - 1] / std::sqrt(norm);
}

// One Lanczos run's tridiagonal matrix and the estimate from it.  The caller applies the
// operator and adds each step's alpha = q.Aq and beta = |r| (the residual's norm); `add`
// returns false once the bound theta + beta |s| is within `tolerance` of theta, or the
// Krylov space is used up (beta = 0: then theta is an eigenvalue).
struct LanczosEstimate {
  std::vector<double> alpha, beta;
  double theta = 0.0, error = INFINITY;
  double tolerance = 1e-3;
  bool add(double a, double b)
  {
    alpha.push_back(a);
    theta = largest_tridiagonal_eigenvalue(alpha, beta);
    error = std::fabs(b * last_eigenvector_entry(alpha, beta, theta));
    beta.push_back(b);
    return !(error <= tolerance * std::fabs(theta)) && b > 0.0;
  }
  // what the largest eigenvalue is taken to be: the Ritz value and its error bound
  double largest() const { return alpha.empty() ? 0.0 : std::max(0.0, theta + error); }
};

// What a contact of slope k along unit n between atoms whose (mass-scaled) vectors are u_i
// and u_j adds to the image of atom i (atom j gets minus it): k n (n . (u_i - u_j)).
MESO_INLINE void add_contact_image(double k, const double n[3], const double ui[3],
                                   const double uj[3], double wi[3])
{
  const double stretch = n[0] * (ui[0] - uj[0]) + n[1] * (ui[1] - uj[1]) + n[2] * (ui[2] - uj[2]);
  for (int a = 0; a < 3; ++a) wi[a] += k * stretch * n[a];
}

// The network's dt_c from the largest eigenvalues of M^-1/2 S M^-1/2 and M^-1/2 C M^-1/2.
inline double network_timestep(double lambda_stiffness, double lambda_damping)
{
  return critical_timestep(lambda_stiffness, lambda_damping, 1.0);
}

inline double reduced_mass(double m1, double m2)
{
  return m1 * m2 / (m1 + m2);
}

/* ---------------------------------------------------------------------------
   Coincident particles.  When D is zero (or round-off), the pair direction is
   taken from the two atom IDs alone: a unit vector e whose angles come from a
   hash of (lower ID, higher ID), and n = +e for the atom with the higher ID,
   -e for the other.  It depends on nothing but the IDs, so both atoms of the
   pair, every rank, and any processor count agree on it, and n_ij = -n_ji keeps
   the forces equal and opposite.  In 2d, e lies in the xy plane.
--------------------------------------------------------------------------- */

MESO_INLINE uint64_t mix_bits(uint64_t z)
{
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

MESO_INLINE void coincident_direction(int64_t tag_i, int64_t tag_j, int dimension, double n[3])
{
  const uint64_t lo = uint64_t(tag_i < tag_j ? tag_i : tag_j);
  const uint64_t hi = uint64_t(tag_i < tag_j ? tag_j : tag_i);
  const uint64_t h1 = mix_bits(lo * 0x100000001b3ULL ^ mix_bits(hi));
  const uint64_t h2 = mix_bits(h1);
  const double two_pi = 6.283185307179586;
  const double phi = two_pi * double(h1 >> 11) * (1.0 / 9007199254740992.0);
  double cos_theta = 0.0;
  if (dimension == 3) cos_theta = 2.0 * double(h2 >> 11) * (1.0 / 9007199254740992.0) - 1.0;
  const double sin_theta = std::sqrt(larger(0.0, 1.0 - cos_theta * cos_theta));
  const double sign = tag_i > tag_j ? 1.0 : -1.0;
  n[0] = sign * sin_theta * std::cos(phi);
  n[1] = sign * sin_theta * std::sin(phi);
  n[2] = sign * cos_theta;
}

/* ---------------------------------------------------------------------------
   One contact, evaluated.  Every site that applies the law to two bodies (the
   pair kernels, the ground's contact visit, the bond, the network time-step
   estimate, and their KOKKOS and OPENMP variants) takes the same steps: the
   distance D and the unit vector n = (x_i - x_j)/D with its fallback for
   coincident bodies, the approach rate Ddot = (v_i - v_j).n, and the law's
   force at D or over the step's sweep.  They are written once, here; a site
   keeps its own loop and bookkeeping.  n is kept as dir * scale (del and 1/D
   normally), so that the force needs no division of its own.
--------------------------------------------------------------------------- */

// The effects a kernel is compiled with (evaluate_contact's EFFECTS); a style picks the fewest
// its coefficients need, and every choice gives the same numbers as ALL_EFFECTS.
// CROSSING: "crossing resolved", each piece averaged over the distances swept in a step.
// SIZED: "size radius", every threshold scaled by the pair's sum of radii s.
enum EffectFlag : int {
  ELASTIC = 1,
  VISCOUS = 2,
  PIECEWISE = 4,
  ALL_EFFECTS = 7,
  CROSSING = 8,
  SIZED = 16
};

struct Contact {
  double del[3];    // x_i - x_j (set by the caller)
  double rsq;       // |del|^2 (set by the caller)
  double r;         // D
  double dir[3];    // n = dir * scale
  double scale;
  double rdot;    // dD/dt, or 0 where the kernel reads no velocities
};

// Coincident atoms i and j: n from their two IDs (coincident_direction), the same on every
// rank.  The IDs are read only then: a pair loop that loaded tag[j] for every pair would add a
// gather to its hottest path.  `Tags` is anything indexed by atom (a pointer, a Kokkos view).
template <class Tags> struct AtomPairFallback {
  const Tags &tags;
  int i, j, dimension;
  MESO_INLINE void operator()(double n[3]) const
  {
    coincident_direction(int64_t(tags[i]), int64_t(tags[j]), dimension, n);
  }
};
template <class Tags>
MESO_INLINE AtomPairFallback<Tags> atom_pair_fallback(const Tags &tags, int i, int j, int dimension)
{
  return AtomPairFallback<Tags>{tags, i, j, dimension};
}

// An atom on a ground point: straight off the plane, on the atom's side of it.
struct PlaneFallback {
  int axis;
  double side;    // +1 or -1
  MESO_INLINE void operator()(double n[3]) const
  {
    n[0] = n[1] = n[2] = 0.0;
    n[axis] = side;
  }
};

// Whether the sweep or the point can reach the pair at all: below the cutoff, widened by the
// crossing margin under CROSSING; under SIZED, the cutoff times s, and s > 0.  Tested on rsq,
// so that nothing beyond it costs a square root.
template <int EFFECTS>
MESO_INLINE bool within_reach(const PackedPair &p, double rsq, double s, double margin)
{
  constexpr bool RESOLVED = (EFFECTS & CROSSING) != 0;
  if (EFFECTS & SIZED) {
    const double reach = RESOLVED ? p.cut * s + margin : p.cut * s;
    return !(rsq >= reach * reach || !(s > 0.0));
  }
  return !(rsq >= (RESOLVED ? p.reach_sq : p.cutsq));
}

// How n is written: the pair kernels' dir = del, scale = D * (1/D^2) (the division beside the
// square root: doc/performance.md); the bond's scale = 1/D; the ground's dir = del / D itself,
// scale 1.  The same vector to round-off; each site keeps the arithmetic its results, logs and
// gallery numbers were made with, bit for bit.
enum class DirectionForm { SCALED, RECIPROCAL, UNIT };

// D and n; below sqrt(coincident_sq) (round-off) n comes from `fallback`.
template <DirectionForm FORM = DirectionForm::SCALED, class Fallback>
MESO_INLINE void contact_direction(Contact &c, double coincident_sq, const Fallback &fallback)
{
  const double rsqinv = 1.0 / c.rsq;
  c.r = std::sqrt(c.rsq);
  c.dir[0] = c.del[0];
  c.dir[1] = c.del[1];
  c.dir[2] = c.del[2];
  c.scale = 1.0;
  if (!(c.rsq > coincident_sq)) {
    fallback(c.dir);
  } else if (FORM == DirectionForm::SCALED) {
    c.scale = c.r * rsqinv;
  } else if (FORM == DirectionForm::RECIPROCAL) {
    c.scale = 1.0 / c.r;
  } else {
    for (int d = 0; d < 3; d++) c.dir[d] = c.del[d] / c.r;
  }
}

// Ddot from the relative velocity v_i - v_j.
MESO_INLINE double approach_rate(const Contact &c, double dvx, double dvy, double dvz)
{
  return (dvx * c.dir[0] + dvy * c.dir[1] + dvz * c.dir[2]) * c.scale;
}

// The law's force F on the contact (the force on i is -F n) at D, or under CROSSING its mean
// over the sweep [D - h, D + h], h = |Ddot| dt / 2; `viscous` gets the viscous part (for the
// dissipation tally).  Under SIZED the law of ratios is read at D/s (scaled_law).
template <int EFFECTS>
MESO_INLINE double contact_force(const TableView &t, const PackedPair &p, const Contact &c,
                                 double s, double half_dt, double &viscous)
{
  constexpr bool HAS_ELASTIC = (EFFECTS & ELASTIC) != 0;
  constexpr bool HAS_VISCOUS = (EFFECTS & VISCOUS) != 0;
  constexpr bool IS_PIECEWISE = (EFFECTS & PIECEWISE) != 0;
  constexpr bool RESOLVED = (EFFECTS & CROSSING) != 0;
  constexpr bool IS_SIZED = (EFFECTS & SIZED) != 0;
  const double inv_s = IS_SIZED ? 1.0 / s : 1.0;
  const double ratio = IS_SIZED ? c.r * inv_s : c.r;
  double fmag = HAS_ELASTIC && !RESOLVED ? s * elastic_force<IS_PIECEWISE>(t, p, ratio) : 0.0;
  viscous = 0.0;
  if (HAS_VISCOUS) {
    if (RESOLVED) {
      // the sweep in ratio units: rate and half-width over s, the mean force times s
      const double ratio_rate = IS_SIZED ? c.rdot * inv_s : c.rdot;
      fmag = s * swept_force(t, p, ratio, ratio_rate, std::fabs(ratio_rate) * half_dt, viscous);
      if (IS_SIZED) viscous *= s;
    } else {
      viscous = viscous_force<IS_PIECEWISE>(t, p, ratio, c.rdot);
      fmag += viscous;
    }
  }
  return fmag;
}

// The elastic energy of the contact, times `factor` (a special-bond weight, or 1).
template <int EFFECTS>
MESO_INLINE double contact_energy(const TableView &t, const PackedPair &p, const Contact &c,
                                  double s, double factor)
{
  if (!(EFFECTS & ELASTIC)) return 0.0;
  const double ratio = (EFFECTS & SIZED) ? c.r * (1.0 / s) : c.r;
  return factor * s * s * elastic_energy<(EFFECTS & PIECEWISE) != 0>(t, p, ratio);
}

// All of it for a contact within reach: direction, approach rate (from the relative velocity
// dv, read only when the law has viscous pieces), and the force.
template <int EFFECTS, DirectionForm FORM = DirectionForm::SCALED, class Fallback>
MESO_INLINE double evaluate_contact(const TableView &t, const PackedPair &p, Contact &c,
                                    const double dv[3], double s, double half_dt,
                                    const Fallback &fallback, double &viscous)
{
  contact_direction<FORM>(c, (EFFECTS & SIZED) ? p.coincident_sq * s * s : p.coincident_sq,
                          fallback);
  c.rdot = (EFFECTS & VISCOUS) ? approach_rate(c, dv[0], dv[1], dv[2]) : 0.0;
  return contact_force<EFFECTS>(t, p, c, s, half_dt, viscous);
}

}    // namespace MesoLuciani

#endif
