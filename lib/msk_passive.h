/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_passive.h -- passive joint moments of the non-muscular tissues and
 * the joint stops, one coordinate at a time (included by msk.h only).
 *
 * Coordinates whose name (without _r/_l) is in the table get the passive
 * elastic moment of the non-muscular tissues plus viscous damping (N m, q in
 * rad, msk signs):
 *   tau(q, qd) = k1 exp(k2 (q - th2)) + k3 exp(k4 (q - th1)) - klin q - d qd
 * hip, knee, ankle, subtalar: Anderson 1999 / Anderson & Pandy 2001
 * double exponentials as tabulated by Falisse et al. 2019 (J R Soc
 * Interface 16:20190402, PredSim PassiveMomentsData), d = 0.1 N m s/rad
 * (Falisse 2019); the knee converted to flexion-positive; mtp: the linear
 * spring of Falisse et al. 2022 (PLoS ONE 17:e0256311), klin = 25 N m/rad,
 * d = 2 N m s/rad.
 * Joint stops (clamped coordinates, paper Table 6): beyond the range
 * [lo, hi] a one-sided spring-damper that only pushes back,
 *   tau = min(0, -(k (q - hi) + d qd))  for q > hi,
 *   tau = max(0,   k (lo - q) - d qd)   for q < lo,
 * k = MSK_PASSIVE_STOP_K, d = MSK_PASSIVE_STOP_D by default.
 * The simulator applies both (lib/sim_passive.c); the OpenSim exporter
 * writes them as ExpressionBasedCoordinateForce (msk_passive_expr). */
#ifndef MSK_PASSIVE_H
#define MSK_PASSIVE_H

#include <stddef.h>

#define MSK_PASSIVE_STOP_K 2000.0  /* N m/rad */
#define MSK_PASSIVE_STOP_D 20.0    /* N m s/rad */

typedef struct msk_passive {
	const char *coord;      /* coordinate name without the side suffix */
	double k[4];            /* k1 (N m), k2 (1/rad), k3 (N m), k4 (1/rad) */
	double th[2];           /* th1, th2 (rad) */
	double klin;            /* N m/rad */
	double damp;            /* N m s/rad */
} msk_passive;
/* The table, terminated by coord == NULL. */
extern const msk_passive msk_passive_table[];
/* The entry of a coordinate name (with or without _r/_l), or NULL. */
const msk_passive *msk_passive_find(const char *coord);
/* The elastic moment at q (N m) and its stiffness *K = -dtau/dq (K may be
 * NULL). */
double msk_passive_moment(const double k[4], const double th[2], double klin, double q, double *K);
/* The law as an OpenSim (Lepton) expression in q and qdot, numbers with 17
 * digits: the passive moment of p, or (p NULL) the stops of [lo, hi] with
 * stiffness k and damping d.  Returns the length snprintf would write. */
int msk_passive_expr(const msk_passive *p, double lo, double hi, double k, double d, char *buf, size_t n);

#endif
