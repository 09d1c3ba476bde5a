/* SPDX-License-Identifier: BSD-2-Clause */
/* sim_contact.c -- the loads from outside the body in the step: foot-ground
 * contact (the model's contact spheres against a scene, msk_contact.h) and
 * external joint torques (an exoskeleton's actuators, msk_sim_set_torque).
 *
 * Both enter at step 1 of msk_sim_step (lib/sim.c), beside the muscle
 * forces, as loads of the state at t_n: a sphere's force at its contact
 * point on the ODE body that carries the sphere's body (dBodyAddForceAtPos),
 * from the sphere's pose at q_n and the velocity of that point from ODE's
 * body velocities; a hinge torque through the hinge's torque pair
 * (sjoint.tau, applied with the re-aimed axis), a ball joint's as the torque
 * sum Q_k d_k on the child and its reaction on the parent (the dual basis,
 * as the fast mode's joint torques).
 *
 * A contact in touch (normal force above 1 mN) gets three ODE rows that make
 * the force law linearly implicit, as the passive moments are
 * (sim_passive.c, pas_motor): ODE solves each row's force
 * lambda = (c - J v_{n+1/2}) / cfm with the bodies' next velocities, and
 *   normal:   lambda = fn(d_n, v_{n-1/2}) - g (vs_{n+1/2} - vs_{n-1/2}),
 *             g = dfn/dvn / 2 + h dfn/dd / 2   (vs the separation speed;
 *             centred damping, the stiffness acting on the speed change:
 *             stable at any step);
 *   friction: lambda = ft(v_{n-1/2}) - c (vt_{n+1/2} - vt_{n-1/2}) along the
 *             slip and across it (c the law's damping, fully implicit:
 *             below the transition velocity the smooth friction is a
 *             damper mu fn / vt, ~200 N s/m per sphere of a standing foot,
 *             which an explicit step does not hold on a light segment: a
 *             1.2 kg block chattered, and the free model's subtalar joint
 *             diverged within 32 ms); where c is ~0 (the Coulomb range)
 *             the friction is applied as it is.
 * (cfm = 1/g, c = v_{n-1/2} + f_0 / g.)  Each row is a distance joint
 * (dJointCreateDBall) from the contact point to a world point 1 m away
 * along the normal, the slip and the direction across it: its Jacobian is
 * the point's velocity along that line, and its row is unbounded, so ODE
 * factors it instead of pivoting it in its LCP (ODE's contact joint has a
 * bounded normal row: measured 1.3-1.8x the contact cost).  The price: the
 * normal row can pull during the one step in which a sphere leaves the
 * floor (the law is re-linearised every step).
 * The applied forces are read back from the joints' feedback. */
#include "sim_impl.h"

#include <stdlib.h>
#include <string.h>

#define MAXC 8          /* contacts of one sphere (the floor and boxes) */

struct sim_ct {
	int n;                  /* spheres (0 without a scene) */
	double (*x)[3], (*f)[3], *fn;
	dJointGroupID jg;       /* this step's contact rows (DBall joints) */
	int nc;                 /* contacts of this step */
	int *csph;              /* per contact: sphere */
	double (*cx)[3], (*cfe)[3], *cfn;   /* contact point, explicit force (no joint), normal force */
	double (*cn)[3];        /* normal */
	dJointFeedback *fb;     /* three per contact: its rows' forces */
	int *cj;                /* 1: rows (force from fb), 0: explicit */
	char *side;             /* per sphere: 'r', 'l' or 0 */
	double *tau;            /* applied external torques [ncoord] */
	int *tj, *tk;           /* per coordinate: joint and axis (-1: cannot take a torque) */
};


static struct sim_ct *ct(const msk_sim *s) { return s->ct; }

int sim_contact_setup(msk_sim *s, msk_err *err)
{
	const msk_model *m = s->m;
	struct sim_ct *c = calloc(1, sizeof *c);
	int i, jj, k;
	if (!c) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	s->ct = c;
	c->tau = calloc((size_t)m->ncoord + 1, sizeof *c->tau);
	c->tj = malloc(sizeof(int) * ((size_t)m->ncoord + 1));
	c->tk = malloc(sizeof(int) * ((size_t)m->ncoord + 1));
	if (!c->tau || !c->tj || !c->tk) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	for (i = 0; i < m->ncoord; i++) c->tj[i] = c->tk[i] = -1;
	for (jj = 0; jj < m->njoint; jj++) {
		const sjoint *J = &s->j[jj];
		int na = J->kind == J_HINGE ? 1 : J->kind == J_BALL ? 3 : 0;
		for (k = 0; k < na; k++) {
			int q = J->c[k];
			if (q < 0 || !s->cfree[q] || m->coord[q].type != MSK_COORD_ROT) continue;
			c->tj[q] = jj; c->tk[q] = k;
		}
	}
	if (!s->o.scene || !m->nsphere) return 0;
	c->n = m->nsphere;
	c->x = calloc((size_t)c->n, sizeof *c->x);
	c->f = calloc((size_t)c->n, sizeof *c->f);
	c->fn = calloc((size_t)c->n, sizeof *c->fn);
	c->side = calloc((size_t)c->n, 1);
	c->csph = calloc((size_t)c->n * MAXC, sizeof *c->csph);
	c->cx = calloc((size_t)c->n * MAXC, sizeof *c->cx);
	c->cfe = calloc((size_t)c->n * MAXC, sizeof *c->cfe);
	c->cn = calloc((size_t)c->n * MAXC, sizeof *c->cn);
	c->cfn = calloc((size_t)c->n * MAXC, sizeof *c->cfn);
	c->fb = calloc((size_t)c->n * MAXC * 3, sizeof *c->fb);
	c->cj = calloc((size_t)c->n * MAXC, sizeof *c->cj);
	if (!c->x || !c->f || !c->fn || !c->side || !c->csph || !c->cx || !c->cfe || !c->cn || !c->cfn || !c->fb || !c->cj ||
	    !(c->jg = dJointGroupCreate(0)))
		return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	for (i = 0; i < c->n; i++) {
		const msk_csphere *sp = &m->sphere[i];
		const char *bn = m->body[sp->body].name;
		size_t L = strlen(bn);
		double x[3];
		msk_contact_pt cp[MAXC];
		int nc, k2;
		if (L > 2 && bn[L - 2] == '_' && (bn[L - 1] == 'r' || bn[L - 1] == 'l')) c->side[i] = bn[L - 1];
		if (s->b[sp->body].kind == B_DRIVEN)
			return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "contact sphere %s: body %s is driven by another coordinate (not supported)", sp->name, bn);
		msk_pose_apply(&s->P[sp->body], sp->loc, x);
		nc = msk_scene_sphere(s->o.scene, x, sp->r, cp, MAXC);
		for (k2 = 0; k2 < nc; k2++)
			if (cp[k2].d > MSK_SIM_START_DEPTH * sp->r) {
				if (cp[k2].obj < 0)
					return msk_err_set(err, MSK_ERANGE, s->o.scene->file, 0, 0,
					                   "contact sphere %s (%s) starts %.4g mm below the floor: raise the model (pelvis_ty) or lower the floor",
					                   sp->name, bn, 1e3 * cp[k2].d);
				return msk_err_set(err, MSK_ERANGE, s->o.scene->file, s->o.scene->box[cp[k2].obj].line, 0,
				                   "contact sphere %s (%s) starts %.4g mm inside box %d", sp->name, bn, 1e3 * cp[k2].d, cp[k2].obj + 1);
			}
		for (k2 = 0; k2 < 3; k2++) c->x[i][k2] = x[k2] - sp->r * s->o.scene->n[k2];
	}
	return 0;
}

void sim_contact_free(msk_sim *s)
{
	struct sim_ct *c = ct(s);
	if (!c) return;
	if (c->jg) dJointGroupDestroy(c->jg);
	free(c->x); free(c->f); free(c->fn); free(c->side);
	free(c->csph); free(c->cx); free(c->cfe); free(c->cn); free(c->cfn); free(c->fb); free(c->cj);
	free(c->tau); free(c->tj); free(c->tk);
	free(c);
	s->ct = NULL;
}

/* step 1: contact forces and external torques of the state at t_n */
void sim_contact_forces(msk_sim *s)
{
	const msk_model *m = s->m;
	struct sim_ct *c = ct(s);
	int i, k, q;
	if (!c) return;
	if (c->jg) dJointGroupEmpty(c->jg);
	c->nc = 0;
	for (i = 0; i < c->n; i++) {
		const msk_csphere *sp = &m->sphere[i];
		int host = s->b[sp->body].host, nc, j;
		double x[3];
		msk_contact_pt cp[MAXC];
		msk_pose_apply(&s->P[sp->body], sp->loc, x);
		nc = msk_scene_sphere(s->o.scene, x, sp->r, cp, MAXC);
		for (j = 0; j < nc; j++) {
			double v[3] = { 0, 0, 0 }, vs, v1, v2, t2[3], g;
			msk_contact_lin L;
			int ci = c->nc++;
			if (host) {
				dVector3 pv;
				dBodyGetPointVel(s->b[host].id, cp[j].x[0], cp[j].x[1], cp[j].x[2], pv);
				v[0] = pv[0]; v[1] = pv[1]; v[2] = pv[2];
			}
			msk_contact_force_lin(&sp->par, sp->r, cp[j].d, cp[j].n, v, &L);
			c->csph[ci] = i;
			memcpy(c->cx[ci], cp[j].x, sizeof c->cx[ci]);
			memcpy(c->cn[ci], cp[j].n, sizeof c->cn[ci]);
			c->cfn[ci] = L.fn;
			c->cj[ci] = 0;
			for (k = 0; k < 3; k++) c->cfe[ci][k] = L.fn * cp[j].n[k] + L.ft[k];
			if (!host) continue;
			if (!(L.fn > 1e-3) || !c->jg) {
				/* the smooth law's tail above the surface: an explicit force */
				dBodyAddForceAtPos(s->b[host].id, c->cfe[ci][0], c->cfe[ci][1], c->cfe[ci][2], cp[j].x[0], cp[j].x[1], cp[j].x[2]);
				continue;
			}
			{
				/* three rows, each a distance joint (dJointCreateDBall)
				 * from the contact point to a world point 1 m away along
				 * the normal, the slip direction and the one across it:
				 * its row's Jacobian is the contact point's velocity along
				 * that line, and DBall rows are unbounded, so ODE factors
				 * them instead of pivoting them in its LCP.  The row solves
				 * lambda = (c - J v_{n+1/2}) / cfm with c = (erp / h)
				 * (target - distance): erp 1, target = distance + h c. */
				double dir[3][3], vel[3], g3[3], f3[3];
				int r2, k2;
				msk_v3_cross(cp[j].n, L.t1, t2);
				for (k2 = 0; k2 < 3; k2++) { dir[0][k2] = cp[j].n[k2]; dir[1][k2] = L.t1[k2]; dir[2][k2] = t2[k2]; }
				vs = msk_v3_dot(v, cp[j].n);
				v1 = msk_v3_dot(v, L.t1);
				v2 = msk_v3_dot(v, t2);
				/* normal: centred damping, stiffness on the speed change */
				g = 0.5 * L.dfn_dvn + 0.5 * s->h * L.dfn_dd;
				g3[0] = g > 1e-9 ? g : 1e-9;
				g3[1] = L.c1;
				g3[2] = L.c2;
				vel[0] = vs; vel[1] = v1; vel[2] = v2;
				f3[0] = L.fn; f3[1] = msk_v3_dot(L.ft, L.t1); f3[2] = 0;
				for (r2 = 0; r2 < 3; r2++) {
					dJointID jd;
					double a2[3], tgt = 1 + s->h * (vel[r2] + f3[r2] / g3[r2]);
					memset(&c->fb[3 * ci + r2], 0, sizeof c->fb[3 * ci + r2]);
					if (g3[r2] < 1e-3 || !(tgt > 0.5 && tgt < 1.5)) {
						/* no damping to make implicit (the Coulomb range)
						 * or a target beyond the lever: the force as it is */
						for (k2 = 0; k2 < 3; k2++) c->fb[3 * ci + r2].f1[k2] = f3[r2] * dir[r2][k2];
						dBodyAddForceAtPos(s->b[host].id, f3[r2] * dir[r2][0], f3[r2] * dir[r2][1], f3[r2] * dir[r2][2], cp[j].x[0], cp[j].x[1], cp[j].x[2]);
						continue;
					}
					jd = dJointCreateDBall(s->w, c->jg);
					for (k2 = 0; k2 < 3; k2++) a2[k2] = cp[j].x[k2] - dir[r2][k2];
					dJointAttach(jd, s->b[host].id, 0);
					dJointSetDBallAnchor1(jd, cp[j].x[0], cp[j].x[1], cp[j].x[2]);
					dJointSetDBallAnchor2(jd, a2[0], a2[1], a2[2]);
					dJointSetDBallDistance(jd, tgt);
					dJointSetDBallParam(jd, dParamERP, 1);
					dJointSetDBallParam(jd, dParamCFM, 1 / g3[r2]);
					dJointSetFeedback(jd, &c->fb[3 * ci + r2]);
				}
				c->cj[ci] = 1;
			}
		}
	}
	for (q = 0; q < m->ncoord; q++) {
		double T = c->tau[q];
		int jj = c->tj[q];
		sjoint *J;
		if (T == 0 || jj < 0) continue;
		J = &s->j[jj];
		if (J->kind == J_HINGE) J->tau += T;
		else {
			const msk_joint *jt = &m->joint[jj];
			int hc = s->b[jt->child].host, hp = s->b[jt->parent].host;
			double t[3];
			for (k = 0; k < 3; k++) t[k] = T * J->dual[c->tk[q]][k];
			if (hc) dBodyAddTorque(s->b[hc].id, t[0], t[1], t[2]);
			if (hp) dBodyAddTorque(s->b[hp].id, -t[0], -t[1], -t[2]);
		}
	}
}

int msk_sim_nsphere(const msk_sim *s) { return ct(s) ? ct(s)->n : 0; }

/* the forces of the last step per sphere: the joints' feedback (what ODE
 * applied) or the explicit force; the point weighted by the normal force */
static void gather(const msk_sim *s)
{
	struct sim_ct *c = s->ct;
	int i, k, ci;
	double *w = c->fn;
	for (i = 0; i < c->n; i++) {
		const msk_csphere *sp = &s->m->sphere[i];
		double x[3];
		msk_pose_apply(&s->P[sp->body], sp->loc, x);
		for (k = 0; k < 3; k++) { c->f[i][k] = 0; c->x[i][k] = x[k] - sp->r * s->o.scene->n[k]; }
		w[i] = 0;
	}
	for (ci = 0; ci < c->nc; ci++)
		if (c->cj[ci]) for (k = 0; k < 3; k++) c->cfe[ci][k] = c->fb[3 * ci].f1[k] + c->fb[3 * ci + 1].f1[k] + c->fb[3 * ci + 2].f1[k];
	for (ci = 0; ci < c->nc; ci++) {
		int sp = c->csph[ci];
		const double *f = c->cfe[ci];
		double fn = msk_v3_dot(f, c->cn[ci]);
		for (k = 0; k < 3; k++) c->f[sp][k] += f[k];
		w[sp] += fabs(fn);
	}
	for (i = 0; i < c->n; i++) {
		double xs[3] = { 0, 0, 0 }, ws = 0;
		for (ci = 0; ci < c->nc; ci++) {
			const double *f;
			double fn;
			if (c->csph[ci] != i) continue;
			f = c->cfe[ci];
			fn = fabs(msk_v3_dot(f, c->cn[ci]));
			for (k = 0; k < 3; k++) xs[k] += fn * c->cx[ci][k];
			ws += fn;
		}
		if (ws > 0) for (k = 0; k < 3; k++) c->x[i][k] = xs[k] / ws;
		/* the normal component over the sphere's contacts */
		{
			double fnt = 0;
			for (ci = 0; ci < c->nc; ci++)
				if (c->csph[ci] == i) {
					const double *f = c->cfe[ci];
					fnt += msk_v3_dot(f, c->cn[ci]);
				}
			w[i] = fnt;
		}
	}
}

void msk_sim_sphere(const msk_sim *s, int i, double x[3], double f[3], double *fn)
{
	const struct sim_ct *c = ct(s);
	if (!c || i < 0 || i >= c->n) {
		memset(x, 0, 3 * sizeof *x); memset(f, 0, 3 * sizeof *f); *fn = 0;
		return;
	}
	gather(s);
	memcpy(x, c->x[i], 3 * sizeof *x);
	memcpy(f, c->f[i], 3 * sizeof *f);
	*fn = c->fn[i];
}

int msk_sim_grf(const msk_sim *s, char side, double F[3], double P[3], double *T)
{
	const struct sim_ct *c = ct(s);
	double (*x)[3], (*f)[3];
	int i, n = 0;
	F[0] = F[1] = F[2] = P[0] = P[1] = P[2] = 0;
	*T = 0;
	if (!c || !c->n) return 0;
	gather(s);
	x = malloc(sizeof *x * (size_t)c->n);
	f = malloc(sizeof *f * (size_t)c->n);
	if (x && f) {
		for (i = 0; i < c->n; i++)
			if (c->side[i] == side) { memcpy(x[n], c->x[i], sizeof x[n]); memcpy(f[n], c->f[i], sizeof f[n]); n++; }
		if (n) msk_contact_cop(s->o.scene, n, (const double (*)[3])x, (const double (*)[3])f, 1.0, F, P, T);
	}
	free(x); free(f);
	return n;
}

/* ---- external torques ---- */
double msk_sim_act_limit(double tau, double w, double tmax, double wmax, double pmax)
{
	double lim = tmax > 0 ? tmax : HUGE_VAL;
	if (!isfinite(tau)) return 0;
	if (wmax > 0 && tau * w > 0) {
		double r = 1 - fabs(w) / wmax;
		if (r < 0) r = 0;
		lim = tmax > 0 ? tmax * r : (r > 0 ? HUGE_VAL : 0);
	}
	if (pmax > 0 && fabs(w) > 0 && pmax / fabs(w) < lim) lim = pmax / fabs(w);
	return tau > lim ? lim : tau < -lim ? -lim : tau;
}

int msk_sim_torque_ok(const msk_sim *s, int c)
{
	return ct(s) && c >= 0 && c < s->m->ncoord && ct(s)->tj[c] >= 0;
}

int msk_sim_set_torque(msk_sim *s, const double *tau, msk_err *err)
{
	struct sim_ct *c = ct(s);
	const msk_model *m = s->m;
	int q;
	if (!c) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "no simulation");
	for (q = 0; q < m->ncoord; q++) {
		double T = tau ? tau[q] : 0;
		if (T == 0) { c->tau[q] = 0; continue; }
		if (!isfinite(T)) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "torque on %s is not finite", m->coord[q].name);
		if (c->tj[q] < 0)
			return msk_err_set(err, MSK_EINVAL, "", 0, 0, "coordinate %s cannot take a joint torque (%s)", m->coord[q].name,
			                   m->coord[q].indep >= 0 ? "it follows another coordinate" :
			                   m->coord[q].type != MSK_COORD_ROT ? "a translation" :
			                   !s->cfree[q] ? "locked or welded" : "the free root");
		c->tau[q] = msk_sim_act_limit(T, s->qd[q], s->o.act_torque, s->o.act_speed, s->o.act_power);
	}
	return 0;
}

const double *msk_sim_torque(const msk_sim *s) { return ct(s) ? ct(s)->tau : NULL; }

const double *msk_sim_floor_normal(const msk_sim *s)
{
	static const double up[3] = { 0, 1, 0 };
	return s->o.scene ? s->o.scene->n : up;
}

/* ---- the state (lib/sim_state.c): what the last step left that the
 * outputs read (msk_sim_sphere, msk_sim_grf, msk_sim_torque): the applied
 * torques and this step's contacts with their rows' feedback.  The next
 * step reads none of it (sim_contact_forces starts from the bodies), so
 * this is what makes the outputs of a restored state the saved ones. ---- */
void sim_contact_state(msk_sim *s, void (*blk)(void *io, void *x, size_t n), void *io)
{
	struct sim_ct *c = ct(s);
	size_t mc;
	if (!c) return;
	blk(io, c->tau, sizeof *c->tau * (size_t)s->m->ncoord);
	if (!c->n) return;
	mc = (size_t)c->n * MAXC;
	blk(io, &c->nc, sizeof c->nc);
	blk(io, c->csph, sizeof *c->csph * mc);
	blk(io, c->cx, sizeof *c->cx * mc);
	blk(io, c->cfe, sizeof *c->cfe * mc);
	blk(io, c->cn, sizeof *c->cn * mc);
	blk(io, c->cfn, sizeof *c->cfn * mc);
	blk(io, c->cj, sizeof *c->cj * mc);
	blk(io, c->fb, sizeof *c->fb * 3 * mc);
}
