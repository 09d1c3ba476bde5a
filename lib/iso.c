/* SPDX-License-Identifier: BSD-2-Clause */
/* iso.c -- maximum isometric joint moments: fibre-tendon equilibrium
 * (msk_mtu_isometric) times the moment arm of the path's force
 * (msk_path_eval_ma: the moment a unit tension applied at the path points
 * produces, the moment simulate applies; = -dL/dq except over OpenSim-style
 * ellipsoid wraps) (msk_iso.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "msk.h"
#include "msk_iso.h"

int msk_iso_eval(const msk_model *m, int c, const double *q, double a, double h,
                 int n, const int *mus, double *r, double *L,
                 double *mact, double *mpas, int *stat)
{
	static const double off[5] = { -2, -1, 0, 1, 2 };
	double *qq = NULL, *S = NULL;
	msk_pose *P = NULL;
	int i, s, rc = 0;

	if (!m || !q || c < 0 || c >= m->ncoord || n < 0 || (n > 0 && !mus))
		return MSK_EINVAL;
	if (m->coord[c].type != MSK_COORD_ROT)
		return MSK_EINVAL;
	for (i = 0; i < n; i++)
		if (mus[i] < 0 || mus[i] >= m->nmus) return MSK_EINVAL;
	if (!(h > 0)) h = MSK_ISO_H_DEFAULT;
	if (!(a >= 0)) a = 0;   /* also NaN */
	if (a > 1) a = 1;
	if (n == 0) return 0;
	/* poses at q and q_c + (-2, -1, 1, 2) h, shared by all the muscles */
	qq = malloc(sizeof(double) * (size_t)m->ncoord * 5);
	S = malloc(sizeof(double) * 2 * (size_t)n);
	P = malloc(sizeof *P * (size_t)m->nbody * 5);
	if (!qq || !S || !P) { rc = MSK_ENOMEM; goto out; }
	{
		const double *qd[4];
		const msk_pose *Pd[4];
		int k = 0;
		for (s = 0; s < 5; s++) {
			double *x = qq + (size_t)s * m->ncoord;
			memcpy(x, q, sizeof(double) * (size_t)m->ncoord);
			x[c] = q[c] + off[s] * h;
			msk_model_couple(m, x);
			msk_kin_poses(m, x, P + (size_t)s * m->nbody);
			if (s != 2) { qd[k] = x; Pd[k] = P + (size_t)s * m->nbody; k++; }
		}
		for (i = 0; i < n; i++) {
			msk_path p;
			if ((rc = msk_path_eval_ma(m, 0, mus[i], qq + (size_t)2 * m->ncoord, P + (size_t)2 * m->nbody,
			                           qd, Pd, h, &p, &S[i]))) goto out;
			S[(size_t)n + i] = p.length;
		}
	}
	for (i = 0; i < n; i++) {
		const msk_muscle *mu = &m->mus[mus[i]];
		double ri = S[i], li = S[(size_t)n + i], fa = NAN, fp = NAN;
		int e;
		if (!msk_path_crosses(m, 0, mus[i], c)) ri = 0;   /* L independent of q_c: exactly 0, not rounding */
		e = msk_mtu_isometric(mu, li, a, &fa, &fp, NULL);
		if (e) fa = fp = NAN;
		else if (a == 0) { fp += fa; fa = 0; }   /* no active force at a = 0 (rounding) */
		if (r) r[i] = ri;
		if (L) L[i] = li;
		if (mact) mact[i] = ri * fa;
		if (mpas) mpas[i] = ri * fp;
		if (stat) stat[i] = e;
	}
out:
	free(qq); free(S); free(P);
	return rc;
}
