/* SPDX-License-Identifier: BSD-2-Clause */
/* kin.c -- rigid-body kinematics: joint transforms and body poses.
 * Conventions follow OpenSim so that imported models give the same poses:
 * orientations are xyz body-fixed angles, CustomJoint rotations are a
 * body-fixed sequence about their axes, translations are along axes fixed in
 * the parent-side joint frame. */
#include "msk.h"

#include <math.h>
#include <string.h>

void msk_m3_mul(const double A[9], const double B[9], double C[9])
{
	double T[9];
	int i, j;
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			T[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
	memcpy(C, T, sizeof T);
}

void msk_m3_tmul(const double A[9], const double B[9], double C[9])
{
	double T[9];
	int i, j;
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			T[3 * i + j] = A[i] * B[j] + A[3 + i] * B[3 + j] + A[6 + i] * B[6 + j];
	memcpy(C, T, sizeof T);
}

void msk_m3_vec(const double A[9], const double x[3], double y[3])
{
	double t[3];
	int i;
	for (i = 0; i < 3; i++) t[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
	memcpy(y, t, sizeof t);
}

void msk_m3_tvec(const double A[9], const double x[3], double y[3])
{
	double t[3];
	int i;
	for (i = 0; i < 3; i++) t[i] = A[i] * x[0] + A[3 + i] * x[1] + A[6 + i] * x[2];
	memcpy(y, t, sizeof t);
}

void msk_v3_cross(const double a[3], const double b[3], double c[3])
{
	double t[3] = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
	memcpy(c, t, sizeof t);
}

#define matmul msk_m3_mul

static void msk_pose_identity_R(double R[9]);

void msk_rot_axis(const double u[3], double t, double R[9])
{
	double n = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
	double x, y, z, c = cos(t), s = sin(t), v = 1 - c;
	if (n == 0) { n = 1; }
	x = u[0] / n; y = u[1] / n; z = u[2] / n;
	R[0] = c + x * x * v;     R[1] = x * y * v - z * s; R[2] = x * z * v + y * s;
	R[3] = y * x * v + z * s; R[4] = c + y * y * v;     R[5] = y * z * v - x * s;
	R[6] = z * x * v - y * s; R[7] = z * y * v + x * s; R[8] = c + z * z * v;
}

/* A zero angle is skipped: its factor is exactly the identity (c = 1,
 * s = v = 0), and so is the product with it, so the result is the same. */
void msk_rot_xyz(const double a[3], double R[9])
{
	static const double ax[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
	double B[9];
	int k, any = 0;
	for (k = 0; k < 3; k++) {
		if (a[k] == 0) continue;
		if (!any) msk_rot_axis(ax[k], a[k], R);
		else { msk_rot_axis(ax[k], a[k], B); matmul(R, B, R); }
		any = 1;
	}
	if (!any) msk_pose_identity_R(R);
}

static void msk_pose_identity_R(double R[9])
{
	memset(R, 0, 9 * sizeof *R);
	R[0] = R[4] = R[8] = 1;
}

void msk_pose_identity(msk_pose *X)
{
	memset(X, 0, sizeof *X);
	X->R[0] = X->R[4] = X->R[8] = 1;
}

void msk_pose_mul(const msk_pose *A, const msk_pose *B, msk_pose *AB)
{
	msk_pose T;
	int i;
	matmul(A->R, B->R, T.R);
	for (i = 0; i < 3; i++)
		T.p[i] = A->R[3 * i] * B->p[0] + A->R[3 * i + 1] * B->p[1] + A->R[3 * i + 2] * B->p[2] + A->p[i];
	*AB = T;
}

void msk_pose_inv(const msk_pose *A, msk_pose *Ai)
{
	msk_pose T;
	int i, j;
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++) T.R[3 * i + j] = A->R[3 * j + i];
	for (i = 0; i < 3; i++)
		T.p[i] = -(T.R[3 * i] * A->p[0] + T.R[3 * i + 1] * A->p[1] + T.R[3 * i + 2] * A->p[2]);
	*Ai = T;
}

void msk_pose_apply(const msk_pose *X, const double x[3], double y[3])
{
	double t[3];
	int i;
	for (i = 0; i < 3; i++) t[i] = X->R[3 * i] * x[0] + X->R[3 * i + 1] * x[1] + X->R[3 * i + 2] * x[2] + X->p[i];
	memcpy(y, t, sizeof t);
}

void msk_pose_applyT(const msk_pose *X, const double y[3], double x[3])
{
	double d[3], t[3];
	int i;
	for (i = 0; i < 3; i++) d[i] = y[i] - X->p[i];
	for (i = 0; i < 3; i++) t[i] = X->R[i] * d[0] + X->R[3 + i] * d[1] + X->R[6 + i] * d[2];
	memcpy(x, t, sizeof t);
}

static int zero3(const double a[3]) { return a[0] == 0 && a[1] == 0 && a[2] == 0; }

/* X_PC = X_PF X_FM inv(X_CM).  Factors that are exactly the identity (zero
 * orientations, zero rotation angles) are skipped: the products with them
 * are exact, so the result is bit for bit that of the full product. */
/* X = X_PF FM inv(X_CM) for the joint's fixed frames (the identity
 * factors skipped, see above) */
static void joint_frames(const msk_joint *jt, const msk_pose *FM, msk_pose *X)
{
	msk_pose PF, MC;
	if (zero3(jt->p_ori)) {
		/* X_PF X_FM with R_PF = I: R = R_FM, p = (1 p0 + 0 p1 + 0 p2) + loc */
		int i;
		memcpy(X->R, FM->R, sizeof X->R);
		for (i = 0; i < 3; i++) X->p[i] = FM->p[i] + jt->p_loc[i];
	} else {
		msk_rot_xyz(jt->p_ori, PF.R);
		memcpy(PF.p, jt->p_loc, sizeof PF.p);
		msk_pose_mul(&PF, FM, X);
	}
	if (zero3(jt->c_ori)) {
		/* inv(X_CM) = (I, -c_loc): R unchanged, p += R (-c_loc) as msk_pose_mul */
		double t[3];
		int i;
		for (i = 0; i < 3; i++)
			t[i] = X->R[3 * i] * -jt->c_loc[0] + X->R[3 * i + 1] * -jt->c_loc[1] + X->R[3 * i + 2] * -jt->c_loc[2] + X->p[i];
		memcpy(X->p, t, sizeof t);
	} else {
		msk_pose CM;
		msk_rot_xyz(jt->c_ori, CM.R);
		memcpy(CM.p, jt->c_loc, sizeof CM.p);
		msk_pose_inv(&CM, &MC);
		msk_pose_mul(X, &MC, X);
	}
}

void msk_kin_joint(const msk_model *m, int j, const double *q, msk_pose *X)
{
	const msk_joint *jt = &m->joint[j];
	msk_pose FM;
	double Rk[9];
	int k, fm_id = 1;
	for (k = 0; k < 3; k++) {
		const msk_taxis *a = &jt->ax[k];
		double v = msk_fn_eval(&a->fn, a->coord >= 0 ? q[a->coord] : 0, NULL, NULL);
		if (v == 0) continue;
		if (fm_id) msk_rot_axis(a->axis, v, FM.R);
		else { msk_rot_axis(a->axis, v, Rk); matmul(FM.R, Rk, FM.R); }
		fm_id = 0;
	}
	if (fm_id) msk_pose_identity_R(FM.R);
	FM.p[0] = FM.p[1] = FM.p[2] = 0;
	for (k = 3; k < 6; k++) {
		const msk_taxis *a = &jt->ax[k];
		double v = msk_fn_eval(&a->fn, a->coord >= 0 ? q[a->coord] : 0, NULL, NULL);
		double n = sqrt(a->axis[0] * a->axis[0] + a->axis[1] * a->axis[1] + a->axis[2] * a->axis[2]);
		int i;
		if (v == 0 || n == 0) continue;
		for (i = 0; i < 3; i++) FM.p[i] += v * a->axis[i] / n;
	}
	joint_frames(jt, &FM, X);
}

/* d(value of axis a)/dq_c: the axis function's slope times the rate of its
 * coordinate (1 for c itself, the coupling's slope for a coordinate coupled
 * to c, 0 otherwise) */
static double axis_rate(const msk_model *m, const msk_taxis *a, const double *q, int c, double *val)
{
	double d1 = 0, r = 0;
	*val = msk_fn_eval(&a->fn, a->coord >= 0 ? q[a->coord] : 0, &d1, NULL);
	if (a->coord == c) r = 1;
	else if (a->coord >= 0 && m->coord[a->coord].indep == c) msk_fn_eval(&m->coord[a->coord].couple, q[c], &r, NULL);
	return d1 * r;
}

/* X = PF FM MC (MC = inv(CM), constant): R_FM = R1 R2 R3, whose spatial
 * rate is w_FM = sum_k v_k' (R1..R_{k-1}) u_k (u_k the unit axes); then
 * w = R_PF w_FM and dp/dq = R_PF (dp_FM + w_FM x (R_FM p_MC)) */
void msk_kin_joint_rate(const msk_model *m, int j, const double *q, int c, msk_pose *X, double w[3], double v[3])
{
	const msk_joint *jt = &m->joint[j];
	double Rk[9], wf[3] = { 0, 0, 0 }, dp[3] = { 0, 0, 0 }, PFR[9], pmc[3], t[3], u[3];
	msk_pose FM;
	int k, i, fm_id = 1;
	FM.p[0] = FM.p[1] = FM.p[2] = 0;
	for (k = 0; k < 6; k++) {
		const msk_taxis *a = &jt->ax[k];
		double val, d = axis_rate(m, a, q, c, &val), n = sqrt(a->axis[0] * a->axis[0] + a->axis[1] * a->axis[1] + a->axis[2] * a->axis[2]);
		if (k >= 3) {
			/* translations: as msk_kin_joint, and their rate */
			if (n == 0) continue;
			if (val != 0) for (i = 0; i < 3; i++) FM.p[i] += val * a->axis[i] / n;
			if (d != 0) for (i = 0; i < 3; i++) dp[i] += d * a->axis[i] / n;
			continue;
		}
		if (d != 0) {
			for (i = 0; i < 3; i++) u[i] = a->axis[i] / (n == 0 ? 1 : n);
			if (fm_id) memcpy(t, u, sizeof t);
			else msk_m3_vec(FM.R, u, t);
			for (i = 0; i < 3; i++) wf[i] += d * t[i];
		}
		if (val == 0) continue;
		if (fm_id) msk_rot_axis(a->axis, val, FM.R);
		else { msk_rot_axis(a->axis, val, Rk); matmul(FM.R, Rk, FM.R); }
		fm_id = 0;
	}
	if (fm_id) msk_pose_identity_R(FM.R);
	joint_frames(jt, &FM, X);
	/* p_MC = -R_CM^T c_loc */
	if (zero3(jt->c_ori)) for (i = 0; i < 3; i++) pmc[i] = -jt->c_loc[i];
	else {
		double CR[9];
		msk_rot_xyz(jt->c_ori, CR);
		for (i = 0; i < 3; i++) pmc[i] = -(CR[i] * jt->c_loc[0] + CR[3 + i] * jt->c_loc[1] + CR[6 + i] * jt->c_loc[2]);
	}
	msk_m3_vec(FM.R, pmc, t);
	msk_v3_cross(wf, t, u);
	for (i = 0; i < 3; i++) dp[i] += u[i];
	if (zero3(jt->p_ori)) { memcpy(w, wf, sizeof wf); memcpy(v, dp, sizeof dp); }
	else {
		msk_rot_xyz(jt->p_ori, PFR);
		msk_m3_vec(PFR, wf, w);
		msk_m3_vec(PFR, dp, v);
	}
}

void msk_kin_poses(const msk_model *m, const double *q, msk_pose *pose)
{
	int b;
	msk_pose_identity(&pose[0]);
	for (b = 1; b < m->nbody; b++) {
		int j = m->body[b].joint;
		msk_pose X;
		if (j < 0) { msk_pose_identity(&pose[b]); continue; }
		msk_kin_joint(m, j, q, &X);
		msk_pose_mul(&pose[m->joint[j].parent], &X, &pose[b]);
	}
}

/* does coordinate a follow c (a == c, or a's chain of indep reaches c)? */
static int follows(const msk_model *m, int a, int c)
{
	int d;
	for (d = 0; a >= 0 && d <= m->ncoord; d++) {
		if (a == c) return 1;
		a = m->coord[a].indep;
	}
	return 0;
}

void msk_kin_poses_c(const msk_model *m, const double *q, int c, const msk_pose *base, msk_pose *pose)
{
	unsigned char moved[256];
	int b;
	if (m->nbody > (int)sizeof moved || c < 0 || c >= m->ncoord) { msk_kin_poses(m, q, pose); return; }
	moved[0] = 0;
	msk_pose_identity(&pose[0]);
	for (b = 1; b < m->nbody; b++) {
		int j = m->body[b].joint, k, mv = 0;
		msk_pose X;
		if (j < 0) { moved[b] = 0; msk_pose_identity(&pose[b]); continue; }
		if (m->joint[j].parent >= b) { msk_kin_poses(m, q, pose); return; }  /* not in tree order */
		mv = moved[m->joint[j].parent];
		for (k = 0; k < 6 && !mv; k++) mv = follows(m, m->joint[j].ax[k].coord, c);
		moved[b] = (unsigned char)mv;
		if (!mv) { pose[b] = base[b]; continue; }
		msk_kin_joint(m, j, q, &X);
		msk_pose_mul(&pose[m->joint[j].parent], &X, &pose[b]);
	}
}
