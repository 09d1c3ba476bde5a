/* SPDX-License-Identifier: BSD-2-Clause */
/* sim_kin.c -- the model's coordinates and ODE's bodies (lib/sim.c):
 * body poses at q, ODE bodies set from (q, qd), hinge axes re-aimed,
 * (q, qd) read back after a step (hinge angle increments, ball joints by
 * z-x-y / r1-r2-r3 angle extraction), the coupled knee projected.
 *
 * Why the coupled knee is a re-aimed hinge with projection: ODE's joints
 * cannot express a rotation whose axis and centre move as functions of the
 * angle (walker knee: tibial rotation up to 15 deg and 7 mm of translation
 * over 0-120 deg of flexion).  A fixed hinge would miss that motion by up
 * to 15 deg.  The instantaneous screw axis gives the exact velocity space of
 * the tibia relative to the femur at each step (up to the small pitch, which
 * the velocity projection puts back), and the position projection puts the
 * tibia on the exact coupled pose, so the pose error is zero at every step
 * (checked by test_sim).  What remains is a dynamics error of order h (the
 * axis is held fixed within a step): it vanishes with the step, which the
 * convergence test measures.  Plain hinges and ball joints are ODE's own
 * (drift corrected by ERP).
 *
 * Driven bodies (patella): placed from the coupled coordinates; their mass
 * is lumped into the parent rigid body at the initial posture (0.086 kg per
 * patella, moved by a few cm over the knee range); a force F at a point x on
 * them acts on the parent body at x plus a generalized force
 * F . dx/dtheta on the driving coordinate theta, applied as a torque pair
 * about the driving hinge (virtual work, exact for the model's kinematics). */
#include "sim_impl.h"

#include <stdlib.h>
#include <string.h>

/* angular velocity from R(t+e) and R(t-e): vee(Ra Rb')/(2e) */
static void omega_fd(const double Ra[9], const double Rb[9], double e, double w[3])
{
	double A[9], Bt[9];
	int i, k;
	for (i = 0; i < 3; i++) for (k = 0; k < 3; k++) Bt[3 * i + k] = Rb[3 * k + i];
	msk_m3_mul(Ra, Bt, A);
	w[0] = (A[7] - A[5]) / (4 * e);
	w[1] = (A[2] - A[6]) / (4 * e);
	w[2] = (A[3] - A[1]) / (4 * e);
}


static void to_ode_R(const double R[9], dMatrix3 D)
{
	int i, k;
	for (i = 0; i < 3; i++) { for (k = 0; k < 3; k++) D[4 * i + k] = R[3 * i + k]; D[4 * i + 3] = 0; }
}
void sim_from_ode_R(const dReal *D, double R[9])
{
	int i, k;
	for (i = 0; i < 3; i++) for (k = 0; k < 3; k++) R[3 * i + k] = D[4 * i + k];
}


/* z-x-y body-fixed: R = Rz(a0) Rx(a1) Ry(a2) */
void msk_sim_angles_zxy(const double R[9], double a[3])
{
	/* R[2][1] = sin a1; R[0][1] = -sin a0 cos a1; R[1][1] = cos a0 cos a1;
	 * R[2][0] = -cos a1 sin a2; R[2][2] = cos a1 cos a2 */
	double s = R[7] > 1 ? 1 : R[7] < -1 ? -1 : R[7];
	a[1] = asin(s);
	a[0] = atan2(-R[1], R[4]);
	a[2] = atan2(-R[6], R[8]);
}

/* xyz body-fixed: R = Rx(a0) Ry(a1) Rz(a2) */
static void angles_xyz(const double R[9], double a[3])
{
	double s = R[2] > 1 ? 1 : R[2] < -1 ? -1 : R[2];
	a[1] = asin(s);
	a[0] = atan2(-R[5], R[8]);
	a[2] = atan2(-R[1], R[0]);
}

void msk_sim_angles_xyz(const double R[9], double a[3]) { angles_xyz(R, a); }

static double unwrap(double v, double ref)
{
	while (v - ref > MSK_PI) v -= 2 * MSK_PI;
	while (v - ref < -MSK_PI) v += 2 * MSK_PI;
	return v;
}

/* ---- poses ---- */
/* pose of the ODE body of host hb (body frame, not COM) */
static void host_pose(const msk_sim *s, int hb, msk_pose *X)
{
	const sbody *B = &s->b[hb];
	const dReal *p = dBodyGetPosition(B->id);
	double c[3];
	int i;
	sim_from_ode_R(dBodyGetRotation(B->id), X->R);
	msk_m3_vec(X->R, B->c, c);
	for (i = 0; i < 3; i++) X->p[i] = p[i] - c[i];
}

/* body poses at q (free root from root[] when not NULL, else from ODE) */
void sim_poses(const msk_sim *s, const double *q, const msk_pose *root, msk_pose *P)
{
	const msk_model *m = s->m;
	int b;
	msk_pose_identity(&P[0]);
	for (b = 1; b < m->nbody; b++) {
		int j = m->body[b].joint;
		msk_pose X;
		if (j < 0) { msk_pose_identity(&P[b]); continue; }
		if (s->j[j].kind == J_FREE) {
			if (root) P[b] = *root;
			else host_pose(s, b, &P[b]);
			continue;
		}
		msk_kin_joint(m, j, q, &X);
		msk_pose_mul(&P[m->joint[j].parent], &X, &P[b]);
	}
}

/* ---- projection: ODE bodies from (q, qd) ---- */
#define EPS_T 1e-6

void sim_set_bodies(msk_sim *s, int init, const double *wroot, const double *vroot)
{
	const msk_model *m = s->m;
	int b, c, i, nc = m->ncoord;
	double *qa = s->qs, *qb = s->qs + nc;
	msk_pose ra, rb, r0, *proot = NULL, *pa = NULL, *pb = NULL;
	for (c = 0; c < nc; c++) { qa[c] = s->q[c] + EPS_T * s->qd[c]; qb[c] = s->q[c] - EPS_T * s->qd[c]; }
	msk_model_couple(m, qa);
	msk_model_couple(m, qb);
	/* free root: its pose moves with its twist */
	for (b = 1; b < m->nbody; b++) {
		int j = m->body[b].joint;
		if (j >= 0 && s->j[j].kind == J_FREE && s->j[j].fc[0] >= 0) {
			/* a free root with its own coordinates: placed from them */
			msk_pose X;
			if (!init) continue;
			msk_kin_joint(m, j, s->q, &X);
			msk_pose_mul(&s->P[m->joint[j].parent], &X, &r0);
			msk_kin_joint(m, j, qa, &X);
			msk_pose_mul(&s->P[m->joint[j].parent], &X, &ra);
			msk_kin_joint(m, j, qb, &X);
			msk_pose_mul(&s->P[m->joint[j].parent], &X, &rb);
			proot = &r0; pa = &ra; pb = &rb;
		} else if (j >= 0 && s->j[j].kind == J_FREE) {
			double Ra[9], Rb[9], wv[3], vo[3], d[3];
			if (init) r0 = s->P[b];
			else host_pose(s, b, &r0);
			for (i = 0; i < 3; i++) wv[i] = wroot[i] * EPS_T;
			msk_rot_axis(wv, msk_v3_norm(wv), Ra);
			for (i = 0; i < 3; i++) wv[i] = -wv[i];
			msk_rot_axis(wv, msk_v3_norm(wv), Rb);
			/* velocity of the body-frame origin */
			msk_m3_vec(r0.R, s->b[b].c, d);
			for (i = 0; i < 3; i++) d[i] = -d[i];
			msk_v3_cross(wroot, d, vo);
			for (i = 0; i < 3; i++) vo[i] += vroot[i];
			msk_m3_mul(Ra, r0.R, ra.R);
			msk_m3_mul(Rb, r0.R, rb.R);
			for (i = 0; i < 3; i++) { ra.p[i] = r0.p[i] + EPS_T * vo[i]; rb.p[i] = r0.p[i] - EPS_T * vo[i]; }
			proot = &r0; pa = &ra; pb = &rb;
		}
	}
	sim_poses(s, s->q, proot, s->P);
	sim_poses(s, qa, pa, s->Pa);
	sim_poses(s, qb, pb, s->Pb);
	for (b = 1; b < m->nbody; b++) {
		const sbody *B = &s->b[b];
		double x0[3], xa[3], xb[3], v[3], wv[3];
		dMatrix3 D;
		if (B->kind != B_DYN) continue;
		msk_pose_apply(&s->P[b], B->c, x0);
		msk_pose_apply(&s->Pa[b], B->c, xa);
		msk_pose_apply(&s->Pb[b], B->c, xb);
		for (i = 0; i < 3; i++) v[i] = (xa[i] - xb[i]) / (2 * EPS_T);
		omega_fd(s->Pa[b].R, s->Pb[b].R, EPS_T, wv);
		if (!init && s->j[m->body[b].joint].kind == J_FREE) continue;
		to_ode_R(s->P[b].R, D);
		dBodySetPosition(B->id, x0[0], x0[1], x0[2]);
		dBodySetRotation(B->id, D);
		dBodySetLinearVel(B->id, v[0], v[1], v[2]);
		dBodySetAngularVel(B->id, wv[0], wv[1], wv[2]);
	}
}

/* world pose of a non-driven body from the ODE state */
static void ode_pose(const msk_sim *s, int b, msk_pose *X)
{
	const sbody *B = &s->b[b];
	if (B->kind == B_STATIC) { *X = s->P[b]; return; }
	host_pose(s, B->host, X);
	if (B->kind == B_WELD) msk_pose_mul(X, &B->off, X);
}

static void ode_omega(const msk_sim *s, int b, double w[3])
{
	const sbody *B = &s->b[b];
	if (B->kind == B_STATIC || B->host == 0) { w[0] = w[1] = w[2] = 0; return; }
	memcpy(w, dBodyGetAngularVel(s->b[B->host].id), 3 * sizeof(double));
}

/* hinge: screw axis of joint j at the current q (poses s->P must be current) */
void sim_hinge_axis(msk_sim *s, int jj)
{
	const msk_model *m = s->m;
	sjoint *J = &s->j[jj];
	const msk_joint *jt = &m->joint[jj];
	double w[3], v[3], wP[3], vP[3], xo[3], t[3];
	msk_pose X0;
	int i;
	msk_kin_joint_rate(m, jj, s->q, J->c[0], &X0, wP, vP);
	msk_m3_vec(s->P[jt->parent].R, wP, w);
	msk_m3_vec(s->P[jt->parent].R, vP, v);
	msk_pose_apply(&s->P[jt->parent], X0.p, xo);
	J->s = msk_v3_norm(w);
	for (i = 0; i < 3; i++) J->u[i] = w[i] / J->s;
	msk_v3_cross(w, v, t);
	for (i = 0; i < 3; i++) J->xa[i] = xo[i] + t[i] / (J->s * J->s);
}

void sim_hinge_aim(msk_sim *s, int jj)
{
	const msk_model *m = s->m;
	sjoint *J = &s->j[jj];
	const msk_coord *co = &m->coord[J->c[0]];
	sim_hinge_axis(s, jj);
	dJointSetHingeAnchor(J->id, J->xa[0], J->xa[1], J->xa[2]);
	dJointSetHingeAxis(J->id, J->u[0], J->u[1], J->u[2]);
	if (co->clamped && !s->pstop) {
		double lo = (co->lo - s->q[J->c[0]]) * J->s, hi = (co->hi - s->q[J->c[0]]) * J->s;
		if (lo > MSK_PI) lo = MSK_PI;
		if (hi < -MSK_PI) hi = -MSK_PI;
		/* ODE wants lo <= hi and both in [-pi, pi] */
		dJointSetHingeParam(J->id, dParamLoStop, lo < -MSK_PI ? -dInfinity : lo);
		dJointSetHingeParam(J->id, dParamHiStop, hi > MSK_PI ? dInfinity : hi);
	}
}

/* derivative of the driven bodies' poses (in their parent) wrt their driver */
void sim_driven_deriv(msk_sim *s)
{
	const msk_model *m = s->m;
	int b, i, nc = m->ncoord;
	double *qa = s->qs;
	for (b = 1; b < m->nbody; b++) {
		sbody *B = &s->b[b];
		int j = m->body[b].joint, c;
		msk_pose Xa, Xb;
		if (B->kind != B_DRIVEN) continue;
		c = s->j[j].drv;
		memcpy(qa, s->q, sizeof(double) * (size_t)nc);
		qa[c] += EPS_T;
		msk_model_couple(m, qa);
		msk_kin_joint(m, j, qa, &Xa);
		qa[c] = s->q[c] - EPS_T;
		msk_model_couple(m, qa);
		msk_kin_joint(m, j, qa, &Xb);
		for (i = 0; i < 9; i++) B->dR[i] = (Xa.R[i] - Xb.R[i]) / (2 * EPS_T);
		for (i = 0; i < 3; i++) B->dp[i] = (Xa.p[i] - Xb.p[i]) / (2 * EPS_T);
	}
}

/* velocity of world point x moving with body b; dxdq: for a driven body the
 * derivative of x wrt the driving coordinate (world), else zeros */
void sim_point_vel(const msk_sim *s, int b, const double x[3], double v[3], double dxdq[3])
{
	const msk_model *m = s->m;
	const sbody *B = &s->b[b];
	int i;
	dxdq[0] = dxdq[1] = dxdq[2] = 0;
	if (B->host == 0) { v[0] = v[1] = v[2] = 0; }
	else {
		dVector3 r;
		dBodyGetPointVel(s->b[B->host].id, x[0], x[1], x[2], r);
		for (i = 0; i < 3; i++) v[i] = r[i];
	}
	if (B->kind == B_DRIVEN) {
		int j = m->body[b].joint, p = m->joint[j].parent;
		double loc[3], t[3];
		msk_pose_applyT(&s->P[b], x, loc);
		msk_m3_vec(B->dR, loc, t);
		for (i = 0; i < 3; i++) t[i] += B->dp[i];
		msk_m3_vec(s->P[p].R, t, dxdq);
		for (i = 0; i < 3; i++) v[i] += dxdq[i] * s->qd[s->j[j].drv];
	}
}


/* A free root with its own six coordinates (sjoint.fc, parent ground):
 * the coordinates that give the ODE body's pose, by Newton's method on
 * msk_kin_joint from the last step's values (the orientation error as the
 * rotation vector of R_ode R(q)', the position error of the child frame's
 * origin; Jacobian columns msk_kin_joint_rate's (w, dp/dq), exact), then
 * the speeds from the body's twist through the same Jacobian.  Converges in
 * two or three iterations at a step's motion; MSK_EDIVERGE when the chart
 * is singular there (gimbal lock of the three rotations). */
int sim_root_coords(msk_sim *s, int jj, msk_err *err)
{
	const msk_model *m = s->m;
	const sjoint *J = &s->j[jj];
	const msk_joint *jt = &m->joint[jj];
	msk_pose Xt, X;
	double A[36], r[6], dq[6], E[9], Rt[9];
	const dReal *w;
	dVector3 v;
	int it, k, i, done = 0;
	host_pose(s, jt->child, &Xt);
	for (it = 0; it < 30 && !done; it++) {
		double n = 0, wk[3], vk[3];
		for (k = 0; k < 6; k++) {
			msk_kin_joint_rate(m, jj, s->q, J->fc[k], &X, wk, vk);
			for (i = 0; i < 3; i++) { A[6 * i + k] = wk[i]; A[6 * (3 + i) + k] = vk[i]; }
		}
		for (i = 0; i < 3; i++) for (k = 0; k < 3; k++) Rt[3 * i + k] = X.R[3 * k + i];
		msk_m3_mul(Xt.R, Rt, E);
		r[0] = 0.5 * (E[7] - E[5]); r[1] = 0.5 * (E[2] - E[6]); r[2] = 0.5 * (E[3] - E[1]);
		for (i = 0; i < 3; i++) r[3 + i] = Xt.p[i] - X.p[i];
		if (msk_linalg_lstsq(A, 6, 6, r, dq)) break;
		for (k = 0; k < 6; k++) { s->q[J->fc[k]] += dq[k]; n += dq[k] * dq[k]; }
		if (n < 1e-26) done = 1;
	}
	if (!done) return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "t = %.6g s: joint %s: the free root's coordinates do not follow its pose (singular chart: gimbal lock of its rotations?)", s->t, jt->name);
	{
		double wk[3], vk[3];
		for (k = 0; k < 6; k++) {
			msk_kin_joint_rate(m, jj, s->q, J->fc[k], &X, wk, vk);
			for (i = 0; i < 3; i++) { A[6 * i + k] = wk[i]; A[6 * (3 + i) + k] = vk[i]; }
		}
	}
	w = dBodyGetAngularVel(s->b[jt->child].id);
	dBodyGetPointVel(s->b[jt->child].id, X.p[0], X.p[1], X.p[2], v);
	for (i = 0; i < 3; i++) { r[i] = w[i]; r[3 + i] = v[i]; }
	if (msk_linalg_lstsq(A, 6, 6, r, dq)) return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "t = %.6g s: joint %s: singular chart of the free root", s->t, jt->name);
	for (k = 0; k < 6; k++) s->qd[J->fc[k]] = dq[k];
	return 0;
}

/* q, qd from the ODE bodies after a step */
void sim_extract(msk_sim *s)
{
	const msk_model *m = s->m;
	int jj, k, c, i;
	for (jj = 0; jj < m->njoint; jj++) {
		sjoint *J = &s->j[jj];
		const msk_joint *jt = &m->joint[jj];
		double wp[3], wc[3], wr[3];
		if (J->kind != J_HINGE && J->kind != J_BALL) continue;
		ode_omega(s, jt->parent, wp);
		ode_omega(s, jt->child, wc);
		for (i = 0; i < 3; i++) wr[i] = wc[i] - wp[i];
		if (J->kind == J_HINGE) {
			c = J->c[0];
			if (J->exact) {
				s->q[c] = unwrap(J->qref + dJointGetHingeAngle(J->id), s->q[c]);
				s->qd[c] = dJointGetHingeAngleRate(J->id);
			} else {
				s->q[c] += dJointGetHingeAngle(J->id) / J->s;
				s->qd[c] = dJointGetHingeAngleRate(J->id) / J->s;
			}
		} else {
			msk_pose Pp, Pc;
			double RF[9], RM[9], R[9], T[9], Bt[9], ang[3], ang0[3], wF[3];
			double A[9], r1[9], r2[9], r12[9], col[3][3], det;
			/* speeds: w_F = a1 q1' + R(a1,q1) a2 q2' + R(a1,q1) R(a2,q2) a3 q3' */
			ode_pose(s, jt->parent, &Pp);
			msk_rot_xyz(jt->p_ori, T);
			msk_m3_mul(Pp.R, T, RF);
			msk_m3_tvec(RF, wr, wF);
			for (k = 0; k < 3; k++) ang0[k] = s->q[J->c[k]];
			/* angles from the new poses: R' = B' R_FM B (J->B rows = axes) */
			ode_pose(s, jt->child, &Pc);
			msk_rot_xyz(jt->c_ori, T);
			msk_m3_mul(Pc.R, T, RM);
			msk_m3_tmul(RF, RM, R);
			msk_m3_mul(J->B, R, T);
			for (i = 0; i < 9; i++) Bt[i] = J->B[3 * (i % 3) + i / 3];
			msk_m3_mul(T, Bt, T);
			angles_xyz(T, ang);
			for (k = 0; k < 3; k++) ang[k] = unwrap(ang[k], ang0[k]);
			msk_rot_axis(&J->B[0], ang[0], r1);
			msk_rot_axis(&J->B[3], ang[1], r2);
			msk_m3_mul(r1, r2, r12);
			for (i = 0; i < 3; i++) col[0][i] = J->B[i];
			msk_m3_vec(r1, &J->B[3], col[1]);
			msk_m3_vec(r12, &J->B[6], col[2]);
			for (i = 0; i < 3; i++) { A[3 * i] = col[0][i]; A[3 * i + 1] = col[1][i]; A[3 * i + 2] = col[2][i]; }
			det = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) + A[2] * (A[3] * A[7] - A[4] * A[6]);
			for (k = 0; k < 3; k++) {
				double M[9];
				memcpy(M, A, sizeof M);
				for (i = 0; i < 3; i++) M[3 * i + k] = wF[i];
				s->qd[J->c[k]] = (M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) + M[2] * (M[3] * M[7] - M[4] * M[6])) / det;
			}
			for (k = 0; k < 3; k++) s->q[J->c[k]] = ang[k];
		}
	}
	for (c = 0; c < m->ncoord; c++)
		if (m->coord[c].indep >= 0) {
			double d1;
			s->q[c] = msk_fn_eval(&m->coord[c].couple, s->q[m->coord[c].indep], &d1, NULL);
			s->qd[c] = d1 * s->qd[m->coord[c].indep];
		}
}

static int in_subtree(const msk_model *m, int b, int root)
{
	while (b > 0) {
		if (b == root) return 1;
		b = m->joint[m->body[b].joint].parent;
	}
	return 0;
}

/* Coupled hinges: put the child (and everything it carries) on the exact
 * coupled pose of the new coordinate by one rigid correction of the subtree.
 * Velocities are left as ODE computed them: the next step's constraint solve
 * (hinge re-aimed at the new screw axis) projects them in the mass metric,
 * like an impulse would; correcting the child's velocity alone would give it
 * an impulse without reaction on the parent (tried: it injects energy). */
void sim_project_coupled(msk_sim *s)
{
	const msk_model *m = s->m;
	int jj, b;
	for (jj = 0; jj < m->njoint; jj++) {
		const sjoint *J = &s->j[jj];
		const msk_joint *jt = &m->joint[jj];
		msk_pose Pp, Pc, Pe, C, X;
		int ch = jt->child;
		if (J->kind != J_HINGE || J->exact) continue;
		ode_pose(s, jt->parent, &Pp);
		host_pose(s, ch, &Pc);
		msk_kin_joint(m, jj, s->q, &X);
		msk_pose_mul(&Pp, &X, &Pe);
		msk_pose_inv(&Pc, &C);
		msk_pose_mul(&Pe, &C, &C);
		for (b = 1; b < m->nbody; b++) {
			const sbody *B = &s->b[b];
			msk_pose H;
			double x[3];
			dMatrix3 D;
			if (B->kind != B_DYN || !in_subtree(m, b, ch)) continue;
			host_pose(s, b, &H);
			msk_pose_mul(&C, &H, &H);
			msk_pose_apply(&H, B->c, x);
			to_ode_R(H.R, D);
			dBodySetPosition(B->id, x[0], x[1], x[2]);
			dBodySetRotation(B->id, D);
		}
	}
}

/* ball joint jj at the current q: the world axes w_k of the three rotation
 * rates (omega_rel = sum w_k qd_k) and their dual basis d_k (d_k . w_j =
 * delta_kj): a torque sum Q_k d_k has the generalised forces Q_k */
void sim_ball_dual(const msk_sim *s, int jj, double d[3][3])
{
	const sjoint *J = &s->j[jj];
	const msk_joint *jt = &s->m->joint[jj];
	double T[9], RF[9], r1[9], r12[9], w[3][3], f[3][3], det;
	int k, i;
	msk_rot_xyz(jt->p_ori, T);
	msk_m3_mul(s->P[jt->parent].R, T, RF);
	msk_rot_axis(&J->B[0], s->q[J->c[0]], r1);
	msk_rot_axis(&J->B[3], s->q[J->c[1]], r12);
	msk_m3_mul(r1, r12, r12);
	memcpy(f[0], &J->B[0], sizeof f[0]);
	msk_m3_vec(r1, &J->B[3], f[1]);
	msk_m3_vec(r12, &J->B[6], f[2]);
	for (k = 0; k < 3; k++) msk_m3_vec(RF, f[k], w[k]);
	msk_v3_cross(w[1], w[2], d[0]);
	msk_v3_cross(w[2], w[0], d[1]);
	msk_v3_cross(w[0], w[1], d[2]);
	det = msk_v3_dot(w[0], d[0]);
	for (k = 0; k < 3; k++) for (i = 0; i < 3; i++) d[k][i] /= det;
}
