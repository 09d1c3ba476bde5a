/* SPDX-License-Identifier: BSD-2-Clause */
/* sim_passive.c -- passive joint moments and joint stops of the
 * simulation as ODE motor rows (lib/sim.c). */
#include "sim_impl.h"

#include <string.h>

/* ---- passive joint moments: the table and the law are lib/passive.c's ---- */

/* elastic passive moment at q and its stiffness K = -dtau/dq */
static double pas_tau(const struct pas *p, double q, double *K)
{
	return msk_passive_moment(p->k, p->th, p->klin, q, K);
}

double msk_sim_passive_moment(const msk_sim *s, int c, double q)
{
	if (c < 0 || c >= s->m->ncoord || !s->pas[c].on) return 0;
	return pas_tau(&s->pas[c], q, NULL);
}

/* per coordinate: table entry by name (without _r/_l), damping option */
void sim_pas_setup(msk_sim *s)
{
	const msk_model *m = s->m;
	int c, k;
	for (c = 0; c < m->ncoord; c++) {
		struct pas *p = &s->pas[c];
		const msk_passive *t = msk_passive_find(m->coord[c].name);
		memset(p, 0, sizeof *p);
		if (!s->cfree[c] || m->coord[c].type != MSK_COORD_ROT) continue;
		if (!s->o.no_passive && t) {
			p->on = 1;
			memcpy(p->k, t->k, sizeof p->k);
			memcpy(p->th, t->th, sizeof p->th);
			p->klin = t->klin;
			p->damp = t->damp;
		}
		if (s->o.damping >= 0) { p->damp = s->o.damping; if (s->o.damping > 0) p->on = 1; }
	}
	/* fast mode: the stops of the re-aimed hinges and the ball joints are
	 * penalty rows on the model's coordinates (pas_motor; ODE's stops there
	 * act on ODE's own angle measures, re-set every step); fixed-axis
	 * hinges keep ODE's stop, which measures their coordinate exactly.
	 * Not in the default mode: there the pulse run (1 ms vs 0.25 ms)
	 * gets worse with them, 0.24 -> 0.78 deg */
	for (c = 0; s->pstop && c < m->njoint; c++) {
		const sjoint *J = &s->j[c];
		if ((J->kind == J_HINGE && !J->exact) || J->kind == J_BALL)
			for (k = 0; k < (J->kind == J_BALL ? 3 : 1); k++) s->pas[J->c[k]].stop = m->coord[J->c[k]].clamped;
	}
}

/* angular motors for the passive moments (one axis per coordinate, body 1
 * the child) and the stops as spring-dampers */
void sim_pas_build(msk_sim *s)
{
	const msk_model *m = s->m;
	int jj, k;
	double erp = 0, cfm = 0;
	if (s->o.stop_k > 0) {
		double g = s->h * s->o.stop_k + (s->o.stop_d > 0 ? s->o.stop_d : 0);
		erp = s->h * s->o.stop_k / g;     /* ODE's spring-damper: ERP = h kp/(h kp + kd) */
		cfm = 1 / g;                      /*                      CFM = 1/(h kp + kd) */
	}
	for (jj = 0; jj < m->njoint; jj++) {
		sjoint *J = &s->j[jj];
		const msk_joint *jt = &m->joint[jj];
		int n = J->kind == J_HINGE ? 1 : J->kind == J_BALL ? 3 : 0, any = 0;
		dBodyID bc, bp;
		if (!n) continue;
		if (erp > 0) {
			if (J->kind == J_HINGE) {
				dJointSetHingeParam(J->id, dParamStopERP, erp);
				dJointSetHingeParam(J->id, dParamStopCFM, cfm);
			} else
				for (k = 0; k < 3; k++) {
					dJointSetAMotorParam(J->am, dParamStopERP + k * dParamGroup, erp);
					dJointSetAMotorParam(J->am, dParamStopCFM + k * dParamGroup, cfm);
				}
		}
		for (k = 0; k < n; k++) any |= s->pas[J->c[k]].on | s->pas[J->c[k]].stop;
		if (!any) continue;
		bc = s->b[jt->child].id;
		bp = s->b[jt->parent].host ? s->b[s->b[jt->parent].host].id : 0;
		J->pm = dJointCreateAMotor(s->w, 0);
		dJointAttach(J->pm, bc, bp);
		dJointSetAMotorMode(J->pm, dAMotorUser);
		dJointSetAMotorNumAxes(J->pm, n);
		for (k = 0; k < n; k++) {
			dJointSetAMotorAxis(J->pm, k, 0, k == 0, k == 1, k == 2);
			dJointSetAMotorParam(J->pm, dParamFMax + k * dParamGroup, s->pas[J->c[k]].on || s->pas[J->c[k]].stop ? dInfinity : 0);
		}
	}
}

/* Passive moments as a linearly implicit spring-damper on each coordinate:
 * a generalized force Q = tau0 - g qd_{n+1} is an ODE motor row on an axis
 * whose rate is qd/n (n = 1/s for a hinge; for the ball the dual basis of
 * the rotation-rate axes, so that each row sees exactly one coordinate
 * rate): ODE solves lambda = (vel - rate_{n+1}) / cfm with the bodies' next
 * velocities, i.e. 1/cfm = g n^2, vel = tau0 / (g n).  The row is centred
 * (second order; K = -dtau/dq at q_n).  ODE's speeds
 * are the leapfrog half-step ones (qd_{n-1/2} now, qd_{n+1/2} solved for),
 * so the damping takes their mean and the stiffness term acts on their
 * difference only:
 *   Q = tau(q_n) - d (qd_{n-1/2} + qd_{n+1/2}) / 2 - (h K / 2) (qd_{n+1/2} - qd_{n-1/2})
 * The last term is O(h^2) (the difference is h qdd) but keeps the stiff
 * exponentials and the stops stable at any step: it adds h^2 K / 2 to the
 * coordinate's inertia, so the leapfrog frequency obeys w h < sqrt(2).
 * The stops (clamped coordinates) are in the same row: beyond the range a
 * spring-damper (stop_k, stop_d) that only pushes (engaged while
 * stop_k |excess| - stop_d qd_{n-1/2} pushes back), with K += stop_k,
 * d += stop_d. */
static void pas_motor(msk_sim *s, dJointID pm, int k, int c, const double ax[3], double n)
{
	const struct pas *p = &s->pas[c];
	const msk_coord *co = &s->m->coord[c];
	double K = 0, tau = 0, d = 0, g, q = s->q[c], v = s->qd[c];
	if (!p->on && !p->stop) return;
	if (p->on) {
		tau = pas_tau(p, q, &K);
		if (K < 0) K = 0;
		d = p->damp;
	}
	if (p->stop) {
		double ks = s->o.stop_k, ds = s->o.stop_d > 0 ? s->o.stop_d : 0;
		/* the penetration averaged over the positions the step sweeps,
		 * q_n -+ |qd| h / 2 (the leapfrog impulse h F(q_n) stands for the
		 * integral of F over the step): the stop engages in proportion to
		 * the time spent beyond the range, not a step late; phi the
		 * fraction of the swept interval beyond it */
		{
			double w = 0.5 * fabs(v) * s->h, qa = q - w, qb = q + w, P = 0, phi = 0;
			if (qb <= co->lo) { P = co->lo - q; phi = 1; }
			else if (qa < co->lo) { phi = (co->lo - qa) / (qb - qa); P = 0.5 * (co->lo - qa) * phi; }
			if (phi > 0 && ks * P - ds * phi * v > 0) { tau += ks * P; K += ks * phi; d += ds * phi; }
			else {
				P = 0; phi = 0;
				if (qa >= co->hi) { P = q - co->hi; phi = 1; }
				else if (qb > co->hi) { phi = (qb - co->hi) / (qb - qa); P = 0.5 * (qb - co->hi) * phi; }
				if (phi > 0 && ks * P + ds * phi * v > 0) { tau -= ks * P; K += ks * phi; d += ds * phi; }
			}
		}
	}
	g = 0.5 * K * s->h + 0.5 * d;
	tau += (0.5 * K * s->h - 0.5 * d) * v;
	if (g < 1e-9) g = 1e-9;
	dJointSetAMotorAxis(pm, k, 0, ax[0], ax[1], ax[2]);
	dJointSetAMotorParam(pm, dParamCFM + k * dParamGroup, 1 / (g * n * n));
	dJointSetAMotorParam(pm, dParamVel + k * dParamGroup, tau / (g * n));
}

void sim_pas_apply(msk_sim *s)
{
	const msk_model *m = s->m;
	int jj, k;
	for (jj = 0; jj < m->njoint; jj++) {
		sjoint *J = &s->j[jj];
		if (!J->pm) continue;
		if (J->kind == J_HINGE) pas_motor(s, J->pm, 0, J->c[0], J->u, 1 / J->s);
		else for (k = 0; k < 3; k++) pas_motor(s, J->pm, k, J->c[k], J->dual[k], msk_v3_norm(J->dual[k]));
	}
}
