/* SPDX-License-Identifier: BSD-2-Clause */
/* passive.c -- passive joint moments and joint stops of one coordinate
 * (msk_passive.h says where the numbers come from). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "msk.h"

/* The passive joint moments:
 * Anderson 1999 double exponentials in the form and with the numbers of
 * Falisse et al. 2019 (PredSim PassiveMomentsData.m: K, theta), which use
 * OpenSim gait2392 signs; msk's knee is flexion-positive (Arnold), so the
 * knee entry is K(-q) mirrored: tau'(q) = -tau(-q).  mtp: Falisse 2022's
 * linear spring (25 N m/rad, 2 N m s/rad) instead of the exponential of
 * 2019, whose 0-deg lower wall (set for stance on the ground) would pin the
 * free toes. */
const msk_passive msk_passive_table[] = {
	{ "hip_flexion", { -2.44, 5.05, 1.51, -21.88 }, { -0.6981, 1.81 }, 0, 0.1 },
	{ "hip_adduction", { -0.03, 14.94, 0.03, -14.94 }, { -0.5, 0.5 }, 0, 0.1 },
	{ "hip_rotation", { -0.03, 14.94, 0.03, -14.94 }, { -0.92, 0.92 }, 0, 0.1 },
	{ "knee_angle", { -11.03, 11.33, 6.09, -33.94 }, { -0.13, 2.4 }, 0, 0.1 },
	{ "ankle_angle", { -2.03, 38.11, 0.18, -12.12 }, { -0.74, 0.52 }, 0, 0.1 },
	{ "subtalar_angle", { -60.21, 16.32, 60.21, -16.32 }, { -0.65, 0.65 }, 0, 0.1 },
	{ "mtp_angle", { 0, 0, 0, 0 }, { 0, 0 }, 25, 2 },
	{ NULL, { 0, 0, 0, 0 }, { 0, 0 }, 0, 0 }
};

const msk_passive *msk_passive_find(const char *nm)
{
	size_t n = strlen(nm);
	int k;
	if (n > 2 && nm[n - 2] == '_' && (nm[n - 1] == 'r' || nm[n - 1] == 'l')) n -= 2;
	for (k = 0; msk_passive_table[k].coord; k++)
		if (strlen(msk_passive_table[k].coord) == n && !strncmp(msk_passive_table[k].coord, nm, n))
			return &msk_passive_table[k];
	return NULL;
}

double msk_passive_moment(const double k[4], const double th[2], double klin, double q, double *K)
{
	double e1 = k[0] * exp(k[1] * (q - th[1])), e2 = k[2] * exp(k[3] * (q - th[0]));
	if (K) *K = -(k[1] * e1 + k[3] * e2) + klin;
	return e1 + e2 - klin * q;
}

int msk_passive_expr(const msk_passive *p, double lo, double hi, double k, double d, char *buf, size_t n)
{
	if (p)
		return snprintf(buf, n, "(%.17g)*exp((%.17g)*(q-(%.17g)))+(%.17g)*exp((%.17g)*(q-(%.17g)))-(%.17g)*q-(%.17g)*qdot",
		                p->k[0], p->k[1], p->th[1], p->k[2], p->k[3], p->th[0], p->klin, p->damp);
	return snprintf(buf, n, "min(0,-((%.17g)*(q-(%.17g))+(%.17g)*qdot))*step(q-(%.17g))"
	                "+max(0,(%.17g)*((%.17g)-q)-(%.17g)*qdot)*step((%.17g)-q)",
	                k, hi, d, hi, k, lo, d, lo);
}
