/* SPDX-License-Identifier: BSD-2-Clause */
/* sim_path.c -- muscle and ligament paths in the simulation (lib/sim.c):
 * forces at the path points, paths held on their bodies between exact
 * evaluations, and the default mode's forces of the current state.
 *
 * Path forces: a tension F along a path with points x_k (msk_path_eval) puts
 * F (u_k - u_{k-1}) on point k, u_k the unit vector from x_k to x_{k+1}, on
 * the body the point moves with; the MTU lengthening speed is
 * -sum (u_k - u_{k-1}) . v_k, its exact dual (tangent points slide without
 * changing the length to first order). */
#include "sim_impl.h"

#include <stdlib.h>
#include <string.h>

static void cpath_hold(msk_sim *s, int i, msk_path *p);
static int cpath_get(msk_sim *s, int i, msk_path *p);

/* unit force directions g_k = u_k - u_{k-1} on the points of a path; returns
 * the lengthening speed -sum g_k . v_k */
static double path_speed(const msk_sim *s, const msk_path *p)
{
	double vmt = 0, up[3] = { 0, 0, 0 };
	int k, i;
	for (k = 0; k < p->n; k++) {
		double u[3] = { 0, 0, 0 }, g[3], v[3], dq[3];
		if (k + 1 < p->n) {
			double d[3], L;
			for (i = 0; i < 3; i++) d[i] = p->x[k + 1][i] - p->x[k][i];
			L = msk_v3_norm(d);
			if (L > 1e-12) for (i = 0; i < 3; i++) u[i] = d[i] / L;
		}
		for (i = 0; i < 3; i++) g[i] = u[i] - up[i];
		memcpy(up, u, sizeof u);
		sim_point_vel(s, p->body[k], p->x[k], v, dq);
		vmt -= msk_v3_dot(g, v);
	}
	return vmt;
}

static void path_force(msk_sim *s, const msk_path *p, double F)
{
	const msk_model *m = s->m;
	double up[3] = { 0, 0, 0 };
	int k, i;
	if (!(F > 0)) return;
	for (k = 0; k < p->n; k++) {
		double u[3] = { 0, 0, 0 }, f[3];
		int b = p->body[k];
		const sbody *B = &s->b[b];
		if (k + 1 < p->n) {
			double d[3], L;
			for (i = 0; i < 3; i++) d[i] = p->x[k + 1][i] - p->x[k][i];
			L = msk_v3_norm(d);
			if (L > 1e-12) for (i = 0; i < 3; i++) u[i] = d[i] / L;
		}
		for (i = 0; i < 3; i++) f[i] = F * (u[i] - up[i]);
		memcpy(up, u, sizeof u);
		/* a static host takes no force, but a driven body on it (the
		 * patella on a femur merged into the fixed pelvis) still passes
		 * F . dx/dtheta on to its driving hinge (the knee) */
		if (B->host) dBodyAddForceAtPos(s->b[B->host].id, f[0], f[1], f[2], p->x[k][0], p->x[k][1], p->x[k][2]);
		if (B->kind == B_DRIVEN) {
			double v[3], dq[3];
			int j = m->body[b].joint;
			sim_point_vel(s, b, p->x[k], v, dq);
			s->j[s->j[j].drvj].tau += msk_v3_dot(f, dq);
		}
	}
}

/* step 1: every muscle's and ligament's tension at its path points */
void sim_path_forces(msk_sim *s)
{
	const msk_model *m = s->m;
	int i;
	for (i = 0; i < m->nmus; i++) if (!m->mus[i].placeholder) path_force(s, &s->mp[i], s->ft[i]);
	for (i = 0; i < m->nlig; i++) path_force(s, &s->lp[i], s->lf[i]);
}

/* default mode: paths, speeds and forces at the current state (ODE bodies projected) */
int sim_eval_paths(msk_sim *s, int init, msk_err *err)
{
	const msk_model *m = s->m;
	int i, rc;
	sim_driven_deriv(s);
	for (i = 0; i < m->nmus; i++) {
		const msk_muscle *mu = &m->mus[i];
		if (mu->placeholder) continue;
		if (init || cpath_get(s, i, &s->mp[i])) {
			if ((rc = msk_path_eval(m, 0, i, s->q, s->P, &s->mp[i])))
				return msk_err_set(err, rc, "", 0, 0, "t = %.6g s: muscle %s: path evaluation failed: %s", s->t, mu->name, msk_strerror(rc));
			cpath_hold(s, i, &s->mp[i]);
			s->nexact++;
		} else s->nheld++;
		s->lmt[i] = s->mp[i].length;
		s->vmt[i] = path_speed(s, &s->mp[i]);
		if ((rc = sim_fibre_update(s, i, init, err))) return rc;
	}
	for (i = 0; i < m->nlig; i++) {
		const msk_ligament *lg = &m->lig[i];
		if ((rc = msk_path_eval(m, 1, i, s->q, s->P, &s->lp[i])))
			return msk_err_set(err, rc, "", 0, 0, "t = %.6g s: ligament %s: path evaluation failed: %s", s->t, lg->name, msk_strerror(rc));
		s->ll[i] = s->lp[i].length;
		s->lv[i] = path_speed(s, &s->lp[i]);
		s->lf[i] = msk_lig_eval(lg, s->ll[i], s->lv[i], NULL, NULL);
		if (!isfinite(s->lf[i]))
			return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "diverged at t = %.6g s: ligament %s: non-finite force", s->t, lg->name);
	}
	return 0;
}

void sim_cpath_setup(msk_sim *s)
{
	const msk_model *m = s->m;
	int i, k, c;
	for (i = 0; i < m->nmus; i++) {
		struct cpath *P = &s->cp[i];
		const msk_muscle *mu = &m->mus[i];
		P->mode = mu->nw > 0 ? 2 : 1;
		P->n = -1;               /* nothing held yet */
		for (k = 0; k < mu->np; k++) if (m->pt[mu->p0 + k].type != MSK_PT_FIXED) P->mode = 0;
		P->nx = 0;
		for (c = 0; c < m->ncoord; c++)
			if (s->cfree[c] && msk_path_crosses(m, 0, i, c)) {
				if (P->nx == (int)(sizeof P->cross / sizeof P->cross[0])) { P->mode = 0; break; }
				P->cross[P->nx++] = c;
			}
		if (s->o.path_tol <= 0 && P->mode == 2) P->mode = 0;
	}
}

/* body-frame point of a world point on body b at the current poses */
static void to_local(const msk_sim *s, int b, const double x[3], double l[3]) { msk_pose_applyT(&s->P[b], x, l); }

/* keep the first and last point and every point next to a point of another
 * body; hold them in their body frames */
static void cpath_hold(msk_sim *s, int i, msk_path *p)
{
	struct cpath *P = &s->cp[i];
	int k, n = 0, d;
	double chords = 0;
	for (k = 0; k < p->n; k++) {
		if (k > 0 && k + 1 < p->n && p->body[k] == p->body[k - 1] && p->body[k] == p->body[k + 1]) continue;
		p->body[n] = p->body[k];
		memcpy(p->x[n], p->x[k], sizeof p->x[n]);
		if (n > 0) {
			double dd = 0;
			for (d = 0; d < 3; d++) dd += (p->x[n][d] - p->x[n - 1][d]) * (p->x[n][d] - p->x[n - 1][d]);
			chords += sqrt(dd);
		}
		P->body[n] = p->body[n];
		to_local(s, p->body[n], p->x[n], P->loc[n]);
		n++;
	}
	p->n = n;
	P->n = n;
	P->lc = p->length - chords;
	memcpy(&s->cq[(size_t)i * s->m->ncoord], s->q, sizeof(double) * (size_t)s->m->ncoord);
}

/* the held path at the current poses; 0 when held, 1 when an exact one is due */
static int cpath_get(msk_sim *s, int i, msk_path *p)
{
	const struct cpath *P = &s->cp[i];
	const double *q0 = &s->cq[(size_t)i * s->m->ncoord];
	int k, d;
	double L = P->lc;
	if (P->mode == 0 || P->n < 0) return 1;
	if (P->mode == 2)
		for (k = 0; k < P->nx; k++) if (fabs(s->q[P->cross[k]] - q0[P->cross[k]]) > s->o.path_tol) return 1;
	p->n = P->n;
	for (k = 0; k < P->n; k++) {
		p->body[k] = P->body[k];
		msk_pose_apply(&s->P[P->body[k]], P->loc[k], p->x[k]);
		if (k > 0) {
			double dd = 0;
			for (d = 0; d < 3; d++) dd += (p->x[k][d] - p->x[k - 1][d]) * (p->x[k][d] - p->x[k - 1][d]);
			L += sqrt(dd);
		}
	}
	p->length = L;
	return 0;
}
