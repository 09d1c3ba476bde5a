/* SPDX-License-Identifier: BSD-2-Clause */
/* sim_fast.c -- fast mode of the simulation (lib/sim.c, msk_sim.h): fitted
 * lengths and moment arms, forces as joint torques. */
#include "sim_impl.h"

#include <stdlib.h>
#include <string.h>

/* fast mode: the fit (given or made here) and each element's coordinates */
int sim_fast_setup(msk_sim *s, msk_err *err)
{
	const msk_model *m = s->m;
	int i, k, rc, ne = m->nmus + m->nlig;
	s->xc = malloc(sizeof(int) * (size_t)(ne * MSK_SURR_MAXD + 1));
	s->xr = calloc((size_t)(ne * MSK_SURR_MAXD + 1), sizeof(double));
	s->Q = calloc((size_t)(m->ncoord + 1), sizeof(double));
	s->lmp = calloc((size_t)(2 * m->nmus + 1), sizeof(double));
	s->lmpp = s->lmp + m->nmus;
	if (!s->xc || !s->xr || !s->Q || !s->lmp) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	if (s->o.surr) s->surr = s->o.surr;
	else {
		if ((rc = msk_surr_new(m, NULL, &s->own_surr, err))) return rc;
		s->surr = s->own_surr;
	}
	for (i = 0; i < ne; i++) {
		int c[MSK_SURR_MAXD], d = msk_surr_cross(s->surr, i >= m->nmus, i >= m->nmus ? i - m->nmus : i, c);
		for (k = 0; k < MSK_SURR_MAXD; k++) {
			s->xc[(size_t)i * MSK_SURR_MAXD + (size_t)k] = k < d ? c[k] : -1;
			if (k < d && !s->cfree[c[k]])
				return msk_err_set(err, MSK_EINVAL, "", 0, 0, "fast mode: the fit's coordinate %s is not free in the simulation", m->coord[c[k]].name);
		}
	}
	return 0;
}

/* fast mode: lengths and moment arms from the fit at q, speeds
 * dL/dt = -sum r_c qd_c, then the muscle states and forces */
int sim_eval_fast(msk_sim *s, int init, msk_err *err)
{
	const msk_model *m = s->m;
	int i, k, rc, nm = m->nmus;
	msk_surr_eval_all(s->surr, s->q, s->lmt, s->xr, s->ll, s->xr + (size_t)nm * MSK_SURR_MAXD);
	for (i = 0; i < nm + m->nlig; i++) {
		const int *c = s->xc + (size_t)i * MSK_SURR_MAXD;
		const double *r = s->xr + (size_t)i * MSK_SURR_MAXD;
		double v = 0;
		for (k = 0; k < MSK_SURR_MAXD && c[k] >= 0; k++) v -= r[k] * s->qd[c[k]];
		if (i < nm) s->vmt[i] = v;
		else s->lv[i - nm] = v;
	}
	for (i = 0; i < nm; i++) {
		if (m->mus[i].placeholder) continue;
		if ((rc = sim_fibre_update(s, i, init, err))) return rc;
	}
	s->nfib = init ? 0 : s->nfib + 1;
	for (i = 0; i < m->nlig; i++) {
		s->lf[i] = msk_lig_eval(&m->lig[i], s->ll[i], s->lv[i], NULL, NULL);
		if (!isfinite(s->lf[i]))
			return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "diverged at t = %.6g s: ligament %s: non-finite force", s->t, m->lig[i].name);
	}
	return 0;
}

/* fast mode: the generalised forces Q_c = sum r_c F of the muscles and
 * ligaments as joint torques: hinges through their torque pair (J->tau,
 * applied with the re-aimed axis), ball joints as the torque sum Q_k d_k
 * on the child and its reaction on the parent */
void sim_fast_forces(msk_sim *s)
{
	const msk_model *m = s->m;
	int i, k, jj, nm = m->nmus;
	memset(s->Q, 0, sizeof(double) * (size_t)m->ncoord);
	for (i = 0; i < nm + m->nlig; i++) {
		const int *c = s->xc + (size_t)i * MSK_SURR_MAXD;
		const double *r = s->xr + (size_t)i * MSK_SURR_MAXD;
		double F = i < nm ? s->ft[i] : s->lf[i - nm];
		if (i < nm && m->mus[i].placeholder) continue;
		if (!(F > 0)) continue;
		for (k = 0; k < MSK_SURR_MAXD && c[k] >= 0; k++) s->Q[c[k]] += r[k] * F;
	}
	for (jj = 0; jj < m->njoint; jj++) {
		sjoint *J = &s->j[jj];
		const msk_joint *jt = &m->joint[jj];
		if (J->kind == J_HINGE) J->tau += s->Q[J->c[0]];
		else if (J->kind == J_BALL) {
			double t[3] = { 0, 0, 0 };
			int hp = s->b[jt->parent].host;
			for (k = 0; k < 3; k++) for (i = 0; i < 3; i++) t[i] += s->Q[J->c[k]] * J->dual[k][i];
			dBodyAddTorque(s->b[jt->child].id, t[0], t[1], t[2]);
			if (hp) dBodyAddTorque(s->b[hp].id, -t[0], -t[1], -t[2]);
		}
	}
}
