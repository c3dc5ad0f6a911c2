/* ----------------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

// The force law alone, without LAMMPS: every expectation is an analytic value or an
// independent numerical computation (quadrature, finite differences).

#include "meso_law.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

using namespace MesoLuciani;

namespace {

struct Evaluated {
  PackedTable table;
  const PackedPair &pair() const { return table.pair(1, 1); }
  double force(double r, double rdot = 0.0) const
  {
    return elastic_force<true>(table, pair(), r) + viscous_force<true>(table, pair(), r, rdot);
  }
  double energy(double r) const { return elastic_energy<true>(table, pair(), r); }
  double fast_force(double r, double rdot = 0.0) const
  {
    return elastic_force<false>(table, pair(), r) + viscous_force<false>(table, pair(), r, rdot);
  }
  double fast_energy(double r) const { return elastic_energy<false>(table, pair(), r); }
};

Evaluated evaluate(const PairLaw &law)
{
  Evaluated e;
  e.table.build(1, {PairLaw(), PairLaw(), PairLaw(), law});
  return e;
}

PairLaw parse_or_throw(const std::vector<std::string> &args)
{
  PairLaw law;
  parse_law(args, law, [](const std::string &msg) {
    throw std::runtime_error(msg);
  });
  return law;
}

std::string parse_error(const std::vector<std::string> &args)
{
  PairLaw law;
  std::string seen;
  const bool ok = parse_law(args, law, [&](const std::string &msg) {
    seen = msg;
  });
  EXPECT_FALSE(ok);
  return seen;
}

// Simpson's rule for -int_D^cut F_elastic(s) ds, split at every piece boundary so the
// integrand is smooth on each panel.
double quadrature_energy(const PairLaw &law, double D)
{
  std::vector<double> edges = {D, law.cutoff()};
  for (const Piece &p : law.pieces) edges.insert(edges.end(), {p.lo, p.hi});
  std::sort(edges.begin(), edges.end());
  double u = 0.0;
  for (size_t m = 0; m + 1 < edges.size(); ++m) {
    const double a = std::max(edges[m], D), b = edges[m + 1];
    if (b <= a) continue;
    auto F = [&](double s) {
      double f = 0.0;
      for (const Piece &p : law.pieces)
        if (p.kind == PieceKind::Elastic && s >= p.lo && s < p.hi) f += p.k * (s - p.d0);
      return f;
    };
    const int n = 64;
    const double h = (b - a) / n;
    double sum = 0.0;
    // Sample strictly inside the panel: the integrand is linear there, Simpson is exact.
    for (int k = 0; k <= n; ++k) {
      const double s = a + k * h;
      const double inside = std::min(std::max(s, a + 1e-13), b - 1e-13);
      const double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
      sum += w * F(inside);
    }
    u -= sum * h / 3.0;
  }
  return u;
}

}    // namespace

TEST(Pieces, SumOfOverlappingPieces)
{
  const PairLaw law =
      parse_or_throw({"elastic", "3", "1.0", "0", "2", "elastic", "-2", "2.5", "1", "3", "viscous",
                      "0.5", "0", "1.5", "viscous", "0.25", "1", "2.5"});
  const auto e = evaluate(law);
  // D = 1.2: both elastic pieces and both viscous pieces act.
  EXPECT_DOUBLE_EQ(e.force(1.2, 0.4), 3 * (1.2 - 1.0) + -2 * (1.2 - 2.5) + (0.5 + 0.25) * 0.4);
  // D = 0.5: only the first elastic and the first viscous piece.
  EXPECT_DOUBLE_EQ(e.force(0.5, -1.0), 3 * (0.5 - 1.0) + 0.5 * -1.0);
  // D = 2.7: only the second elastic piece.
  EXPECT_DOUBLE_EQ(e.force(2.7, 5.0), -2 * (2.7 - 2.5));
  EXPECT_DOUBLE_EQ(law.cutoff(), 3.0);
  EXPECT_DOUBLE_EQ(e.force(3.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(e.force(4.0, 1.0), 0.0);
}

TEST(Pieces, LowerBoundIncludedUpperBoundExcluded)
{
  const auto e =
      evaluate(parse_or_throw({"elastic", "4", "0", "1", "2", "viscous", "2", "1", "2"}));
  EXPECT_DOUBLE_EQ(e.force(1.0, 1.0), 4 * 1.0 + 2 * 1.0);
  EXPECT_DOUBLE_EQ(e.force(std::nextafter(1.0, 0.0), 1.0), 0.0);
  EXPECT_DOUBLE_EQ(e.force(std::nextafter(2.0, 0.0), 0.0), 4 * std::nextafter(2.0, 0.0));
  EXPECT_DOUBLE_EQ(e.force(2.0, 1.0), 0.0);
}

TEST(Energy, MatchesQuadratureAndFiniteDifferences)
{
  const PairLaw law = parse_or_throw({"elastic", "3", "1.0", "0", "2", "elastic", "-2", "2.5", "1",
                                      "3", "elastic", "7", "0.2", "0.1", "0.6"});
  const auto e = evaluate(law);
  EXPECT_DOUBLE_EQ(e.energy(3.0), 0.0);
  EXPECT_DOUBLE_EQ(e.energy(3.5), 0.0);
  const double h = 1e-6;
  for (double D = 0.0; D < 3.0; D += 0.0371) {
    EXPECT_NEAR(e.energy(D), quadrature_energy(law, D), 1e-9) << "D=" << D;
    if (D > h) {    // away from piece boundaries, F = dU/dD
      bool near_edge = false;
      for (const Piece &p : law.pieces)
        near_edge = near_edge || std::fabs(D - p.lo) < 2 * h || std::fabs(D - p.hi) < 2 * h;
      if (!near_edge)
        EXPECT_NEAR(e.force(D), (e.energy(D + h) - e.energy(D - h)) / (2 * h), 1e-6) << "D=" << D;
    }
  }
}

TEST(Presets, FourParameterFormIsElasticPlusViscousPiece)
{
  const PairLaw law = parse_or_throw({"5", "1.2", "0.7", "1.6"});
  ASSERT_TRUE(law.four_parameter);
  ASSERT_EQ(law.pieces.size(), 2u);
  EXPECT_EQ(law.pieces[0].kind, PieceKind::Elastic);
  EXPECT_DOUBLE_EQ(law.pieces[0].k, 5);
  EXPECT_DOUBLE_EQ(law.pieces[0].d0, 1.2);
  EXPECT_DOUBLE_EQ(law.pieces[0].lo, 0);
  EXPECT_DOUBLE_EQ(law.pieces[0].hi, 1.2);
  EXPECT_EQ(law.pieces[1].kind, PieceKind::Viscous);
  EXPECT_DOUBLE_EQ(law.pieces[1].k, 0.7);
  EXPECT_DOUBLE_EQ(law.pieces[1].lo, 0);
  EXPECT_DOUBLE_EQ(law.pieces[1].hi, 1.6);
  EXPECT_DOUBLE_EQ(law.cutoff(), 1.6);
}

// For each profile of Figure 3: the force at sample distances from the paper's formula,
// and the fast four-parameter kernel agreeing with the general piece walk.
TEST(Presets, ProfilesIP1toIP5)
{
  struct Case {
    const char *name;
    double K, De, Z, Dv;
  };
  const Case cases[] = {{"IP1", 10, 1, 0, 0},     {"IP2", 0, 1, 2, 1},  {"IP3", 10, 1, 2, 1},
                        {"IP4", 1, 2, 5, 1},      {"IP5", 10, 1, 2, 2}, {"IP5 Rs=4", 10, 1, 2, 4},
                        {"IP5 Rs=6", 10, 1, 2, 6}};
  for (const Case &c : cases) {
    const auto e = evaluate(four_parameter_law(c.K, c.De, c.Z, c.Dv));
    for (double D = 0.0; D < 7.0; D += 0.05)
      for (double rdot : {-1.5, 0.0, 0.8}) {
        double expected = 0.0;
        if (D < c.De) expected += c.K * (D - c.De);
        if (D < c.Dv) expected += c.Z * rdot;
        EXPECT_DOUBLE_EQ(e.force(D, rdot), expected) << c.name << " D=" << D;
        EXPECT_DOUBLE_EQ(e.fast_force(D, rdot), expected) << c.name << " D=" << D;
      }
    for (double D = 0.0; D < 7.0; D += 0.05) {
      const double expected = D < c.De ? 0.5 * c.K * (c.De - D) * (c.De - D) : 0.0;
      EXPECT_NEAR(e.energy(D), expected, 1e-12) << c.name;
      EXPECT_NEAR(e.fast_energy(D), expected, 1e-12) << c.name;
    }
  }
  EXPECT_FALSE(ip1(10, 1).has_viscous());
  EXPECT_TRUE(ip2(1, 1).has_viscous());
  EXPECT_DOUBLE_EQ(ip3(10, 2, 1.5).cutoff(), 1.5);
}

TEST(LinearisedLJ, ShippedExampleHasTheShapeOfFigure1b)
{
  std::ifstream in(LJ_EXAMPLE);
  ASSERT_TRUE(in.good()) << LJ_EXAMPLE;
  std::string line;
  std::vector<std::string> args;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string w, i, j;
    words >> w;
    if (w != "pair_coeff") continue;
    words >> i >> j;
    while (words >> w && w[0] != '#') args.push_back(w);
    break;
  }
  ASSERT_FALSE(args.empty()) << "no pair_coeff line in the example";
  const PairLaw law = parse_or_throw(args);
  ASSERT_FALSE(law.four_parameter);
  const auto e = evaluate(law);
  const double D0 = 1.0, cut = law.cutoff();
  EXPECT_DOUBLE_EQ(cut, 2.0);
  // Repulsive (F < 0 pushes i away from j) below D0, attractive above, zero from the cutoff.
  for (double D = 0.0; D < D0 - 1e-9; D += 0.01) EXPECT_LT(e.force(D), 0.0) << D;
  for (double D = D0 + 0.01; D < cut - 1e-9; D += 0.01) EXPECT_GT(e.force(D), 0.0) << D;
  EXPECT_DOUBLE_EQ(e.force(cut), 0.0);
  EXPECT_DOUBLE_EQ(e.energy(cut), 0.0);
  // Continuous at the joint of the rising and falling branches, and at the cutoff.
  EXPECT_NEAR(e.force(std::nextafter(1.5, 0.0)), e.force(1.5), 1e-12);
  EXPECT_NEAR(e.force(std::nextafter(cut, 0.0)), 0.0, 1e-12);
  // A well: the energy minimum is at D0 and is negative.
  EXPECT_LT(e.energy(D0), 0.0);
  for (double D = 0.0; D < cut; D += 0.01) EXPECT_GE(e.energy(D), e.energy(D0) - 1e-12);
  // The falling branch needs a negative slope, which only the piecewise form allows.
  bool has_negative_slope = false;
  for (const Piece &p : law.pieces) has_negative_slope = has_negative_slope || p.k < 0.0;
  EXPECT_TRUE(has_negative_slope);
}

TEST(Mixing, GeometricStiffnessArithmeticThresholds)
{
  PairLaw mixed;
  ASSERT_TRUE(mix(four_parameter_law(4, 1, 9, 2), four_parameter_law(16, 3, 1, 4), mixed));
  EXPECT_DOUBLE_EQ(mixed.K, 8);
  EXPECT_DOUBLE_EQ(mixed.Z, 3);
  EXPECT_DOUBLE_EQ(mixed.De, 2);
  EXPECT_DOUBLE_EQ(mixed.Dv, 3);
  EXPECT_DOUBLE_EQ(mixed.cutoff(), 3);
  const PairLaw piecewise = parse_or_throw({"elastic", "1", "1", "0", "1"});
  EXPECT_FALSE(mix(piecewise, four_parameter_law(1, 1, 1, 1), mixed));
  EXPECT_FALSE(mix(four_parameter_law(1, 1, 1, 1), piecewise, mixed));
}

TEST(Parsing, BadInputNamesTheProblem)
{
  EXPECT_NE(parse_error({"1", "2", "3"}).find("exactly 4"), std::string::npos);
  EXPECT_NE(parse_error({"1", "2", "3", "4", "5"}).find("exactly 4"), std::string::npos);
  EXPECT_NE(parse_error({"1", "x", "3", "4"}).find("De, got 'x'"), std::string::npos);
  EXPECT_NE(parse_error({"1", "1", "3", "nan"}).find("Dv"), std::string::npos);
  EXPECT_NE(parse_error({"-1", "1", "0", "1"}).find("K must be >= 0"), std::string::npos);
  EXPECT_NE(parse_error({"1", "1", "-0.5", "1"}).find("Z must be >= 0"), std::string::npos);
  EXPECT_NE(parse_error({"1", "-1", "0", "1"}).find("De must be >= 0"), std::string::npos);
  EXPECT_NE(parse_error({"1", "1", "0", "-1"}).find("Dv must be >= 0"), std::string::npos);
  EXPECT_NE(parse_error({"1", "0", "0", "0"}).find("De or Dv"), std::string::npos);
  EXPECT_NE(parse_error({"viscous", "-1", "0", "1"}).find("Z must be >= 0"), std::string::npos);
  EXPECT_NE(parse_error({"elastic", "1", "1", "-1", "1"}).find("Dlo must be >= 0"),
            std::string::npos);
  EXPECT_NE(parse_error({"elastic", "1", "1", "1", "1"}).find("Dlo < Dhi"), std::string::npos);
  EXPECT_NE(parse_error({"viscous", "1", "2", "1"}).find("Dlo < Dhi"), std::string::npos);
  EXPECT_NE(parse_error({"elastic", "1", "1", "0"}).find("missing value for elastic Dhi"),
            std::string::npos);
  EXPECT_NE(parse_error({"elastic", "1", "1", "0", "2", "plastic", "1"})
                .find("unknown keyword 'plastic'"),
            std::string::npos);
  EXPECT_NE(parse_error({}).find("expected"), std::string::npos);
  // A negative slope is legal in a piecewise elastic piece.
  EXPECT_NO_THROW(parse_or_throw({"elastic", "-3", "2", "1", "2"}));
}

// std::to_string printed 1e-7 as 0.000000 and -1e-9 as -0.000000: the numbers are quoted as given.
TEST(Parsing, MessagesQuoteTheNumbersAsGiven)
{
  EXPECT_NE(parse_error({"elastic", "10", "1", "1e-7", "1e-8"}).find("got Dlo=1e-7 Dhi=1e-8"),
            std::string::npos);
  EXPECT_NE(parse_error({"elastic", "10", "1", "-1e-9", "1"}).find("got -1e-9"), std::string::npos);
  EXPECT_NE(parse_error({"viscous", "1", "2.5e-12", "1e-13"}).find("Dlo=2.5e-12 Dhi=1e-13"),
            std::string::npos);
}

// K = 1e308 with De = 1e300 made the force K De = inf, then NaN positions.  The largest force
// and energy a piece reaches must be a double; K = 1e308 with De = 1 still is (5e307).
TEST(Parsing, ForcesAndEnergiesBeyondADoubleAreRefused)
{
  EXPECT_NE(parse_error({"1e308", "1e300", "0", "0"}).find("beyond double precision"),
            std::string::npos);
  EXPECT_NE(parse_error({"1e300", "1e5", "0", "0"}).find("beyond double precision"),
            std::string::npos);    // force 1e305 fits, energy 5e309 does not
  EXPECT_NE(parse_error({"elastic", "1e307", "-100", "0", "1"}).find("'elastic 1e307 -100 0 1'"),
            std::string::npos);
  EXPECT_NE(parse_error({"viscous", "1", "0", "1e200"}).find("squared"), std::string::npos);
  EXPECT_NO_THROW(parse_or_throw({"1e308", "1", "0", "0"}));
  EXPECT_NO_THROW(parse_or_throw({"1", "1e150", "1e300", "1e150"}));
  std::string adapt;
  EXPECT_FALSE(check_four_parameter(1e308, 1e300, 0, 0, [&](const std::string &msg) {
    adapt = msg;
  }));
  EXPECT_NE(adapt.find("beyond double precision"), std::string::npos);
}

TEST(RoundTrip, FormatAndSerializeRebuildTheLaw)
{
  for (const PairLaw &law :
       {four_parameter_law(1.0 / 3.0, 0.1, 2.0 / 7.0, 0.3),
        parse_or_throw({"elastic", "10", "1", "0", "1.5", "elastic", "-10", "2", "1.5", "2",
                        "viscous", "0.123456789012345", "0", "1.5"})}) {
    std::istringstream words(format_law(law));
    std::vector<std::string> args;
    for (std::string w; words >> w;) args.push_back(w);
    for (const PairLaw &back : {parse_or_throw(args), [&] {
                                  PairLaw d;
                                  EXPECT_TRUE(deserialize_law(serialize_law(law), d));
                                  return d;
                                }()}) {
      EXPECT_EQ(back.four_parameter, law.four_parameter);
      EXPECT_EQ(back.K, law.K);
      EXPECT_EQ(back.Z, law.Z);
      ASSERT_EQ(back.pieces.size(), law.pieces.size());
      for (size_t m = 0; m < law.pieces.size(); ++m) {
        EXPECT_EQ(back.pieces[m].kind, law.pieces[m].kind);
        EXPECT_EQ(back.pieces[m].k, law.pieces[m].k);
        EXPECT_EQ(back.pieces[m].lo, law.pieces[m].lo);
        EXPECT_EQ(back.pieces[m].hi, law.pieces[m].hi);
        if (law.pieces[m].kind == PieceKind::Elastic)
          EXPECT_EQ(back.pieces[m].d0, law.pieces[m].d0);
      }
    }
  }
  PairLaw d;
  EXPECT_FALSE(deserialize_law({1, 2, 3}, d));
  EXPECT_FALSE(deserialize_law({0, 0, 0, 0, 0, 2, 0, 1, 1, 0, 1}, d));
}

TEST(Coincident, DirectionIsUnitAntisymmetricAndDeterministic)
{
  for (int64_t a : {1, 2, 17, 1000003})
    for (int64_t b : {3, 5, 99, 123456789}) {
      if (a == b) continue;
      for (int dim : {2, 3}) {
        double nab[3], nba[3], again[3];
        coincident_direction(a, b, dim, nab);
        coincident_direction(b, a, dim, nba);
        coincident_direction(a, b, dim, again);
        EXPECT_NEAR(nab[0] * nab[0] + nab[1] * nab[1] + nab[2] * nab[2], 1.0, 1e-14);
        for (int k = 0; k < 3; ++k) {
          EXPECT_EQ(nab[k], -nba[k]);
          EXPECT_EQ(nab[k], again[k]);
        }
        if (dim == 2) EXPECT_EQ(nab[2], 0.0);
      }
    }
  // Different pairs get different directions, so coincident clusters do not line up.
  double n12[3], n13[3];
  coincident_direction(1, 2, 3, n12);
  coincident_direction(1, 3, 3, n13);
  EXPECT_GT(std::fabs(n12[0] - n13[0]) + std::fabs(n12[1] - n13[1]), 1e-3);
}

// The advice must match the integrator LAMMPS runs: iterate its map for the damped two-body
// oscillator and find where it stops being bounded, independently of the closed form.
namespace {
bool verlet_stays_bounded(double K, double Z, double mu, double dt, int steps = 20000)
{
  double x = 1.0, v = 1.0;
  double f = -K * x - Z * v;
  for (int n = 0; n < steps; ++n) {
    v += 0.5 * dt * f / mu;    // fix nve initial_integrate
    x += dt * v;
    f = -K * x - Z * v;        // force with the half-step velocity
    v += 0.5 * dt * f / mu;    // final_integrate
    if (!(std::fabs(x) < 1e6)) return false;
  }
  return true;
}
}    // namespace

TEST(Timestep, ClosedFormIsTheEdgeOfStabilityOfVelocityVerlet)
{
  for (double K : {1.0, 50.0, 2000.0})
    for (double Z : {0.0, 0.3, 5.0, 40.0})
      for (double mu : {0.5, 1.0, 7.0}) {
        const double dtc = critical_timestep(K, Z, mu);
        EXPECT_TRUE(verlet_stays_bounded(K, Z, mu, 0.98 * dtc)) << K << " " << Z << " " << mu;
        EXPECT_FALSE(verlet_stays_bounded(K, Z, mu, 1.02 * dtc)) << K << " " << Z << " " << mu;
      }
  // A pure dashpot: 2 mu / Z.
  EXPECT_DOUBLE_EQ(critical_timestep(0.0, 4.0, 1.0), 0.5);
  EXPECT_TRUE(verlet_stays_bounded(0.0, 4.0, 1.0, 0.49));
  EXPECT_FALSE(verlet_stays_bounded(0.0, 4.0, 1.0, 0.51));
  // Undamped: 2/omega.
  EXPECT_DOUBLE_EQ(critical_timestep(100.0, 0.0, 1.0), 0.2);
  EXPECT_TRUE(std::isinf(critical_timestep(0.0, 0.0, 1.0)));
}

TEST(Timestep, StiffestSumsOverlappingPieces)
{
  double K, Z;
  stiffest(parse_or_throw({"elastic", "200", "1",       "0",       "1", "elastic", "10", "1",
                           "0",       "1.5", "elastic", "-10",     "2", "1.5",     "2",  "viscous",
                           "0.5",     "0",   "1.5",     "viscous", "2", "1",       "3"}),
           K, Z);
  EXPECT_DOUBLE_EQ(K, 210.0);
  EXPECT_DOUBLE_EQ(Z, 2.5);
  stiffest(four_parameter_law(40, 1, 3, 2), K, Z);
  EXPECT_DOUBLE_EQ(K, 40.0);
  EXPECT_DOUBLE_EQ(Z, 3.0);
  EXPECT_DOUBLE_EQ(reduced_mass(1.0, 1000.0), 1000.0 / 1001.0);
}

// ---------------------------------------------------------------------------
// Permanent links (bond_style meso/visco-elastic)

namespace {

BondCoeff parse_bond_or_throw(const std::vector<std::string> &args)
{
  BondCoeff c;
  parse_bond_coeff(args, c, [](const std::string &msg) {
    throw std::runtime_error(msg);
  });
  return c;
}

std::string bond_parse_error(const std::vector<std::string> &args)
{
  BondCoeff c;
  std::string seen;
  EXPECT_FALSE(parse_bond_coeff(args, c, [&](const std::string &msg) {
    seen = msg;
  }));
  return seen;
}

}    // namespace

TEST(BondLaw, ForceIsSpringPlusDashpotAndEnergyItsIntegral)
{
  const double K = 7.0, D0 = 1.3, Z = 0.4;
  EXPECT_DOUBLE_EQ(bond_force(K, D0, Z, 1.5, 0.0), 7.0 * 0.2);
  EXPECT_DOUBLE_EQ(bond_force(K, D0, Z, 1.1, -2.0), 7.0 * -0.2 + 0.4 * -2.0);
  // dU/dD is the elastic force, by central differences at several lengths
  for (double D : {0.2, 1.0, 1.3, 1.7, 3.0}) {
    const double h = 1e-6;
    const double slope = (bond_energy(K, D0, D + h) - bond_energy(K, D0, D - h)) / (2 * h);
    EXPECT_NEAR(slope, bond_force(K, D0, 0.0, D, 0.0), 1e-7);
  }
  EXPECT_DOUBLE_EQ(bond_energy(K, D0, D0), 0.0);
}

TEST(BondLaw, CreepFollowsTheExponentialAndStopsAtYield)
{
  // at fixed D, n steps of dt creep like one step of n dt while beyond yield
  const double D = 2.0, rate = 0.3, dt = 0.01;
  double rest = 1.0;
  for (int n = 0; n < 100; ++n) rest = crept_rest_length(rest, D, 0.1, rate, dt);
  EXPECT_NEAR(rest, D - 1.0 * std::exp(-rate * 100 * dt), 1e-12);
  // within yield nothing moves, in tension or compression
  EXPECT_EQ(crept_rest_length(1.0, 1.05, 0.1, rate, dt), 1.0);
  EXPECT_EQ(crept_rest_length(1.0, 0.95, 0.1, rate, dt), 1.0);
  // in compression it creeps down
  EXPECT_LT(crept_rest_length(1.0, 0.5, 0.1, rate, dt), 1.0);
}

TEST(BondLaw, ParsesKeywordsAndFormatsThemBack)
{
  BondCoeff c = parse_bond_or_throw({"300", "1.0", "2.0"});
  EXPECT_FALSE(c.breakable());
  EXPECT_FALSE(c.plastic());
  c = parse_bond_or_throw({"300", "1.0", "2.0", "plastic", "0.05", "0.5", "break", "1.25"});
  EXPECT_TRUE(c.breakable());
  EXPECT_TRUE(c.plastic());
  EXPECT_EQ(c.Dbreak, 1.25);
  EXPECT_EQ(c.Dyield, 0.05);
  EXPECT_EQ(format_bond_coeff(c), "300 1 2 break 1.25 plastic 0.05 0.5");
  std::istringstream words(format_bond_coeff(c));
  std::vector<std::string> args;
  for (std::string w; words >> w;) args.push_back(w);
  const BondCoeff again = parse_bond_or_throw(args);
  EXPECT_EQ(again.K, c.K);
  EXPECT_EQ(again.rate, c.rate);
  EXPECT_EQ(again.Dbreak, c.Dbreak);
  EXPECT_EQ(exact_text(0.1 + 0.2), "0.30000000000000004");    // 17 digits only when needed
}

TEST(BondLaw, BadCoefficientsNameTheArgument)
{
  EXPECT_NE(bond_parse_error({"1", "2"}).find("got 2 values"), std::string::npos);
  EXPECT_NE(
      bond_parse_error({"x", "1", "0"}).find("expected a finite decimal number for K, got 'x'"),
      std::string::npos);
  EXPECT_NE(bond_parse_error({"1", "1", "0", "break", "0.5"}).find("Dbreak > D0"),
            std::string::npos);
  EXPECT_NE(bond_parse_error({"1", "1", "0", "plastic", "-1", "1"}).find("Dyield must be >= 0"),
            std::string::npos);
  EXPECT_NE(bond_parse_error({"1", "1", "0", "bend"}).find("unknown keyword 'bend'"),
            std::string::npos);
}

TEST(Parsing, NumbersAreFiniteDecimalsOnly)
{
  double value = 0.0;
  EXPECT_TRUE(MesoLuciani::parse_number("1e5", value));
  EXPECT_EQ(value, 1e5);
  EXPECT_TRUE(MesoLuciani::parse_number("-0.25", value));
  EXPECT_EQ(value, -0.25);
  for (const char *bad : {"0x10", "nan", "inf", "-inf", "1e400", "1.5.2", "", " 1", "1,5"})
    EXPECT_FALSE(MesoLuciani::parse_number(bad, value)) << bad;
}

TEST(Parsing, TheLawSaysHowManyWordsItTakes)
{
  using Words = std::vector<std::string>;
  EXPECT_EQ(MesoLuciani::law_extent(Words{"2000", "1", "5", "1", "dtcheck", "no"}, 0), 4u);
  EXPECT_EQ(MesoLuciani::law_extent(Words{"elastic", "2000", "1", "0", "1", "viscous", "5", "0",
                                          "1", "dtcheck", "warn", "0.5", "1"},
                                    0),
            9u);
  EXPECT_EQ(MesoLuciani::law_extent(Words{"lattice", "hex"}, 0), 0u);
  // a word meant as a number starts the four-parameter form, so its error names the number
  EXPECT_EQ(MesoLuciani::law_extent(Words{"nan", "1", "0", "0"}, 0), 4u);
  // a truncated piece takes what is there; parse_law then says what is missing
  EXPECT_EQ(MesoLuciani::law_extent(Words{"elastic", "2000", "1"}, 0), 3u);
  MesoLuciani::PairLaw law;
  std::string message;
  EXPECT_FALSE(MesoLuciani::parse_law(Words{"nan", "1", "0", "0"}, law, [&](const std::string &m) {
    message = m;
  }));
  EXPECT_NE(message.find("expected a finite decimal number for K, got 'nan'"), std::string::npos)
      << message;
}

namespace {
// The sweep's mean force, computed independently: the point law (elastic_force +
// viscous_force) averaged over many evenly spaced distances of [r - h, r + h] (midpoint rule).
double quadrature_mean(const PackedTable &t, const PackedPair &p, double r, double rdot, double h)
{
  const int n = 1000000;    // a jump inside costs the rule about jump x h / n
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double d = r - h + (k + 0.5) * (2.0 * h / n);
    sum += elastic_force<true>(t, p, d) + viscous_force<true>(t, p, d, rdot);
  }
  return sum / n;
}
}    // namespace

TEST(Crossing, SweptForceIsTheMeanOfThePointLawOverTheSweep)
{
  PairLaw piecewise;
  ASSERT_TRUE(parse_law({"elastic", "100", "0.5", "0", "1.0", "elastic", "-20", "1.5", "0.8", "1.4",
                         "viscous", "7", "0", "1.2"},
                        piecewise, [](const std::string &m) {
                          throw std::runtime_error(m);
                        }));
  for (const PairLaw &law : {four_parameter_law(2000.0, 1.0, 19.0, 1.0), piecewise}) {
    PackedTable t;
    t.build(1, {PairLaw(), PairLaw(), PairLaw(), law}, 0.3);
    const PackedPair &p = t.pair(1, 1);
    EXPECT_DOUBLE_EQ(p.reach_sq, (law.cutoff() + 0.3) * (law.cutoff() + 0.3));
    for (double r : {0.3, 0.79, 0.95, 0.999, 1.0, 1.01, 1.19, 1.21, 1.39, 1.45})
      for (double h : {0.004, 0.03, 0.1}) {
        double viscous;
        const double swept = swept_force(t, p, r, -1.7, h, viscous);
        EXPECT_NEAR(swept, quadrature_mean(t, p, r, -1.7, h), 1e-5 * (1.0 + std::fabs(swept)))
            << "r = " << r << ", h = " << h;
      }
    // no motion: the point law itself; well inside a piece: the point law too
    double viscous;
    EXPECT_DOUBLE_EQ(swept_force(t, p, 0.6, 0.0, 0.0, viscous),
                     elastic_force<true>(t, p, 0.6) + viscous_force<true>(t, p, 0.6, 0.0));
    EXPECT_NEAR(swept_force(t, p, 0.6, 2.0, 0.01, viscous),
                elastic_force<true>(t, p, 0.6) + viscous_force<true>(t, p, 0.6, 2.0), 1e-9);
    EXPECT_NEAR(viscous, viscous_force<true>(t, p, 0.6, 2.0), 1e-12 * std::fabs(viscous));
  }
}

TEST(Crossing, SweptFractionIsThePartOfTheSweepInsideAPiece)
{
  double a, b;
  EXPECT_DOUBLE_EQ(swept_fraction(0.0, 1.0, 1.0, 0.1, a, b), 0.5);    // centred on the edge
  EXPECT_NEAR(swept_fraction(0.0, 1.0, 1.05, 0.1, a, b), 0.25, 1e-14);
  EXPECT_DOUBLE_EQ(a, 0.95);
  EXPECT_DOUBLE_EQ(b, 1.0);
  EXPECT_DOUBLE_EQ(swept_fraction(0.0, 1.0, 1.2, 0.1, a, b), 0.0);    // swept clear of it
  EXPECT_DOUBLE_EQ(swept_fraction(0.0, 1.0, 0.5, 0.1, a, b), 1.0);    // inside
  EXPECT_DOUBLE_EQ(swept_fraction(0.0, 1.0, 1.0, 0.0, a, b), 0.0);    // at rest: [lo, hi)
  EXPECT_DOUBLE_EQ(swept_fraction(0.0, 1.0, 0.999, 0.0, a, b), 1.0);
}

// The discrete Laplacian tridiag(-1, 2, -1) of size n: eigenvalues 2 - 2 cos(k pi / (n + 1)),
// eigenvector entries sin(j k pi / (n + 1)) (j, k = 1..n), times sqrt(2 / (n + 1)).
TEST(Network, TridiagonalEigenvalueAndEigenvectorAgainstTheLaplacian)
{
  for (const int n : {1, 2, 7, 40}) {
    const std::vector<double> a(n, 2.0), b(n - 1, -1.0);
    const double top = 2.0 + 2.0 * std::cos(M_PI / (n + 1));
    const double theta = largest_tridiagonal_eigenvalue(a, b);
    EXPECT_NEAR(theta, top, 1e-13) << n;
    const double last = std::sqrt(2.0 / (n + 1)) * std::sin(n * n * M_PI / (n + 1));
    EXPECT_NEAR(std::fabs(last_eigenvector_entry(a, b, theta)), std::fabs(last), 1e-9) << n;
  }
  // a diagonal matrix (b = 0): its largest entry, wherever it stands
  EXPECT_DOUBLE_EQ(largest_tridiagonal_eigenvalue({3.0, 9.0, 1.0}, {0.0, 0.0}), 9.0);
}

// Lanczos, as the pair style runs it, on a chain of N equal masses m between two walls, joined
// by springs k: M^-1/2 S M^-1/2 = (k / m) tridiag(-1, 2, -1), whose largest eigenvalue is known.
TEST(Network, LanczosFindsTheFastestModeOfASpringChain)
{
  const int N = 400;
  const double k = 2000.0, m = 1.5;
  std::vector<double> q(N), previous(N, 0.0), w(N);
  double norm = 0.0;
  for (int i = 0; i < N; ++i) norm += (q[i] = std::sin(1.3 * i + 0.2) + 0.1);
  norm = 0.0;
  for (const double v : q) norm += v * v;
  for (double &v : q) v /= std::sqrt(norm);
  LanczosEstimate estimate;
  double beta = 0.0;
  int steps = 0;
  for (bool running = true; running && steps < 400; ++steps) {
    for (int i = 0; i < N; ++i)
      w[i] = k / m * (2.0 * q[i] - (i > 0 ? q[i - 1] : 0.0) - (i + 1 < N ? q[i + 1] : 0.0));
    double alpha = 0.0;
    for (int i = 0; i < N; ++i) alpha += q[i] * w[i];
    double residual = 0.0;
    for (int i = 0; i < N; ++i) {
      w[i] -= alpha * q[i] + beta * previous[i];
      residual += w[i] * w[i];
    }
    beta = std::sqrt(residual);
    running = estimate.add(alpha, beta);
    for (int i = 0; i < N; ++i) {
      previous[i] = q[i];
      q[i] = w[i] / beta;
    }
  }
  const double lambda = k / m * (2.0 + 2.0 * std::cos(M_PI / (N + 1)));
  EXPECT_LT(steps, 400);                              // it converged
  EXPECT_LE(estimate.theta, lambda * (1 + 1e-12));    // Ritz values rise to it from below
  EXPECT_NEAR(estimate.largest(), lambda, 1e-3 * lambda);
  EXPECT_LE(std::fabs(estimate.largest() - lambda), estimate.error * (1 + 1e-9) + 1e-12);
}

TEST(Network, OneContactIsTheTwoBodyLimit)
{
  const double K = 2000.0, Z = 19.0, m1 = 1.0, m2 = 3.0;
  // one contact between two atoms: the mass-scaled stiffness matrix along the contact is
  // K [[1/m1, -1/sqrt(m1 m2)], [-1/sqrt(m1 m2), 1/m2]], whose nonzero eigenvalue is K / mu
  const double n[3] = {0.6, 0.0, 0.8};
  const double s1 = 1.0 / std::sqrt(m1), s2 = 1.0 / std::sqrt(m2);
  const double q1[3] = {n[0] * s1, n[1] * s1, n[2] * s1};    // that eigenvector
  const double q2[3] = {-n[0] * s2, -n[1] * s2, -n[2] * s2};
  const double u1[3] = {q1[0] * s1, q1[1] * s1, q1[2] * s1};    // u = M^-1/2 q
  const double u2[3] = {q2[0] * s2, q2[1] * s2, q2[2] * s2};
  double w1[3] = {0, 0, 0}, w2[3] = {0, 0, 0};
  add_contact_image(K, n, u1, u2, w1);
  add_contact_image(K, n, u2, u1, w2);
  double quotient = 0.0, length = 0.0;    // q . M^-1/2 w / q . q
  for (int a = 0; a < 3; ++a) {
    quotient += q1[a] * w1[a] * s1 + q2[a] * w2[a] * s2;
    length += q1[a] * q1[a] + q2[a] * q2[a];
  }
  const double mu = reduced_mass(m1, m2);
  EXPECT_NEAR(quotient / length, K / mu, 1e-9 * K / mu);
  EXPECT_DOUBLE_EQ(network_timestep(K / mu, Z / mu), critical_timestep(K, Z, mu));
  EXPECT_TRUE(std::isinf(network_timestep(0.0, 0.0)));    // no contacts: no limit
  // a negative elastic total does not stiffen the network
  PairLaw law;
  ASSERT_TRUE(parse_law({"elastic", "-50", "1.5", "0", "1.0", "viscous", "3", "0", "1.0"}, law,
                        [](const std::string &msg) {
                          throw std::runtime_error(msg);
                        }));
  double k, z;
  active_slopes(law, 0.5, k, z);
  EXPECT_EQ(k, 0.0);
  EXPECT_EQ(z, 3.0);
}

// "size radius": the kernels read the law of ratios at D/s and scale it (elastic by s, energy by
// s^2, the sweep by 1/s); that must be the law with every distance times s, read at D.
TEST(Sized, RatioLawReadAtDOverSIsTheScaledLaw)
{
  PairLaw piecewise;
  ASSERT_TRUE(parse_law({"elastic", "100", "1.0", "0", "1.0", "elastic", "-20", "1.2", "1.0", "1.2",
                         "viscous", "7", "0", "1.25"},
                        piecewise, [](const std::string &m) {
                          throw std::runtime_error(m);
                        }));
  for (const PairLaw &law : {four_parameter_law(2000.0, 1.0, 19.0, 1.1), piecewise})
    for (double s : {0.55, 1.0, 1.7}) {
      PackedTable ratios, scaled;
      ratios.build(1, {PairLaw(), PairLaw(), PairLaw(), law});
      scaled.build(1, {PairLaw(), PairLaw(), PairLaw(), scaled_law(law, s)});
      const PackedPair &p = ratios.pair(1, 1), &q = scaled.pair(1, 1);
      EXPECT_DOUBLE_EQ(q.cut, p.cut * s);
      for (double rho : {0.3, 0.9, 0.999, 1.0, 1.05, 1.19, 1.21, 1.24, 1.3}) {
        const double r = rho * s, rdot = -1.3;
        EXPECT_NEAR(s * elastic_force<true>(ratios, p, r / s), elastic_force<true>(scaled, q, r),
                    1e-12 * law.pieces[0].k * s);
        EXPECT_NEAR(viscous_force<true>(ratios, p, r / s, rdot),
                    viscous_force<true>(scaled, q, r, rdot), 1e-12);
        EXPECT_NEAR(s * s * elastic_energy<true>(ratios, p, r / s),
                    elastic_energy<true>(scaled, q, r), 1e-12 * law.pieces[0].k * s * s);
        double v1, v2;
        const double h = 0.02;
        EXPECT_NEAR(s * swept_force(ratios, p, r / s, rdot / s, h / s, v1),
                    swept_force(scaled, q, r, rdot, h, v2), 1e-9 * law.pieces[0].k * s);
        EXPECT_NEAR(s * v1, v2, 1e-12);
      }
    }
}
