/* -*- c++ -*- -------------------------------------------------------------
   SPDX-License-Identifier: GPL-2.0-only
   MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
------------------------------------------------------------------------- */

/* -------------------------------------------------------------------------
   MESO-LUCIANI: the walk of fix meso/ground over the lattice points within
   reach of one atom, each contact through meso_law.h's evaluate_contact.
   Plain numbers only (no LAMMPS header), so that the plain fix, its /omp
   variant and its KOKKOS kernel run the same code on the host and on a
   device.

   In a periodic in-plane direction the lattice is the set of its points
   inside the box, repeated with the box; so the atom is shifted by whole box
   lengths instead, and a point is kept only if it lies inside the box.
------------------------------------------------------------------------- */

#ifndef MESO_LUCIANI_GROUND_LATTICE_H
#define MESO_LUCIANI_GROUND_LATTICE_H

#include "meso_law.h"

namespace MesoLuciani {

// Everything the walk reads that is the same for every atom of one force evaluation.
struct GroundWalk {
  int axis, dir_a, dir_b;    // plane normal and the in-plane directions (dir_b = -1 in 2d)
  double plane, spacing;
  bool hex;
  double ground_velocity[2];
  double anchor[2];    // where the (possibly moving) lattice is anchored now
  double length[2];    // box lengths of the periodic in-plane directions, else 0
  int images[2];       // atom images to try in each in-plane direction
  bool periodic[2];    // along dir_a, dir_b
  double boxlo[2], boxhi[2];
  double cut, dt;
  bool crossing_resolved;
  bool tally;     // count the dissipation (not while setup() evaluates forces)
  bool virial;    // add up the contacts' virial
};

// |v - ground velocity|: how fast an atom moving at v sweeps past the ground points.
MESO_INLINE double speed_against_ground(const GroundWalk &g, const double *v)
{
  const double va = v[g.dir_a] - g.ground_velocity[0];
  const double vb = g.dir_b >= 0 ? v[g.dir_b] - g.ground_velocity[1] : 0.0;
  return std::sqrt(va * va + vb * vb + v[g.axis] * v[g.axis]);
}

// Every point of the region (fix meso/ground without the region keyword).
struct EveryPoint {
  MESO_INLINE bool operator()(const double *) const { return true; }
};

// Atom i (position xi, velocity vi): its ground force into fi, its contacts' sums into `sums`
// (energy, dissipated, force[4]: on the ground and the contact count) and, if g.virial, their
// virial into virial[6].  `in_region(point)` says whether a lattice point is part of the ground.
template <class Sums, class InRegion>
MESO_INLINE void visit_ground(const GroundWalk &g, const TableView &t, const double *xi,
                              const double *vi, const InRegion &in_region, double *fi, Sums &sums,
                              double *virial)
{
  const PackedPair &p = t.pair(1, 1);
  const double half_dt = 0.5 * g.dt;
  const int axis = g.axis, dir_a = g.dir_a, dir_b = g.dir_b;
  // crossing resolved: a contact is swept over [D - s, D + s], s = |dD/dt| dt / 2, and
  // |dD/dt| is at most the atom's speed against the ground: so look that much further
  double atom_cut = g.cut;
  if (g.crossing_resolved) atom_cut += 0.5 * g.dt * speed_against_ground(g, vi);
  const double atom_cutsq = g.crossing_resolved ? atom_cut * atom_cut : p.cutsq;
  const double h = xi[axis] - g.plane;
  if (std::fabs(h) >= atom_cut) return;
  const PlaneFallback off_plane{axis, h < 0.0 ? -1.0 : 1.0};
  // the velocity against the ground, the same for every point
  double vrel[3] = {vi[0], vi[1], vi[2]};
  vrel[dir_a] -= g.ground_velocity[0];
  if (dir_b >= 0) vrel[dir_b] -= g.ground_velocity[1];
  const double reach = std::sqrt(atom_cut * atom_cut - h * h);
  const int dims = dir_b < 0 ? 1 : 2;
  const int dir[2] = {dir_a, dir_b};
  const double row = g.hex ? g.spacing * std::sqrt(3.0) / 2.0 : g.spacing;

  for (int ka = -g.images[0]; ka <= g.images[0]; ka++)
    for (int kb = -g.images[1]; kb <= g.images[1]; kb++) {
      const double ua = xi[dir_a] + ka * g.length[0];
      const double ub = dims == 2 ? xi[dir_b] + kb * g.length[1] : 0.0;
      // an image of the atom matters only if it comes within reach of the box's lattice points
      if (g.periodic[0] && !(ua + reach >= g.boxlo[0] && ua - reach < g.boxhi[0])) continue;
      if (dims == 2 && g.periodic[1] && !(ub + reach >= g.boxlo[1] && ub - reach < g.boxhi[1]))
        continue;
      // prepare_step() bounds every index below 2^52, and their count by max_points_per_atom
      long long jlo = 0, jhi = 0;
      if (dims == 2) {
        jlo = (long long) std::ceil((ub - g.anchor[1] - reach) / row);
        jhi = (long long) std::floor((ub - g.anchor[1] + reach) / row);
      }
      for (long long j = jlo; j <= jhi; j++) {
        const double pb = g.anchor[1] + double(j) * row;
        const double shift = g.hex && (j % 2 != 0) ? 0.5 * g.spacing : 0.0;
        const long long ilo = (long long) std::ceil((ua - g.anchor[0] - shift - reach) / g.spacing);
        const long long ihi =
            (long long) std::floor((ua - g.anchor[0] - shift + reach) / g.spacing);
        for (long long ia = ilo; ia <= ihi; ia++) {
          double point[3];
          point[axis] = g.plane;
          point[dir_a] = g.anchor[0] + shift + double(ia) * g.spacing;
          if (dims == 2)
            point[dir_b] = pb;
          else
            point[2] = 0.0;
          bool outside = false;
          for (int d = 0; d < dims; d++)
            if (g.periodic[d] && (point[dir[d]] < g.boxlo[d] || point[dir[d]] >= g.boxhi[d]))
              outside = true;
          if (outside || !in_region(point)) continue;

          Contact c;
          c.del[axis] = h;
          c.del[dir_a] = ua - point[dir_a];
          if (dims == 2)
            c.del[dir_b] = ub - point[dir_b];
          else
            c.del[2] = 0.0;
          c.rsq = c.del[0] * c.del[0] + c.del[1] * c.del[1] + c.del[2] * c.del[2];
          if (c.rsq >= atom_cutsq) continue;
          double f_viscous;
          const double fmag = g.crossing_resolved
              ? evaluate_contact<ALL_EFFECTS | CROSSING, DirectionForm::UNIT>(
                    t, p, c, vrel, 1.0, half_dt, off_plane, f_viscous)
              : evaluate_contact<ALL_EFFECTS, DirectionForm::UNIT>(t, p, c, vrel, 1.0, half_dt,
                                                                   off_plane, f_viscous);
          if (fmag == 0.0 && c.r >= g.cut) continue;    // swept clear of every piece: no contact
          const double fpair = -fmag * c.scale;
          const double fx = fpair * c.dir[0], fy = fpair * c.dir[1], fz = fpair * c.dir[2];
          fi[0] += fx;
          fi[1] += fy;
          fi[2] += fz;
          sums.force[0] -= fx;
          sums.force[1] -= fy;
          sums.force[2] -= fz;
          sums.force[3] += 1.0;
          sums.energy += contact_energy<ALL_EFFECTS>(t, p, c, 1.0, 1.0);
          // Power taken out by the dashpot: F_v Ddot = Z Ddot^2 >= 0.
          if (g.tally) sums.dissipated += f_viscous * c.rdot * g.dt;
          if (g.virial) {
            virial[0] += c.del[0] * fx;
            virial[1] += c.del[1] * fy;
            virial[2] += c.del[2] * fz;
            virial[3] += c.del[0] * fy;
            virial[4] += c.del[0] * fz;
            virial[5] += c.del[1] * fz;
          }
        }
      }
    }
}

}    // namespace MesoLuciani

#endif
