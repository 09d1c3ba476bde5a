/* SPDX-License-Identifier: BSD-2-Clause */
/* test_kin.c -- body poses: msk_kin_joint (which skips factors that are
 * exactly the identity) against the full product X_PF X_FM inv(X_CM)
 * written out here, and msk_kin_poses_c (recomputes only the bodies a
 * coordinate moves) against msk_kin_poses, value for value, over every free
 * coordinate of the default model at random postures; plus closed forms
 * (a rotation about one axis, a pose and its inverse). */
#include "msk.h"
#include "tap.h"

#include <stdint.h>
#include <stdlib.h>

#define PI 3.14159265358979323846

static uint64_t rng = 0x243f6a8885a308d3ULL;
static double urand(void)
{
	rng ^= rng >> 12; rng ^= rng << 25; rng ^= rng >> 27;
	return (double)((rng * 2685821657736338717ULL) >> 11) / 9007199254740992.0;
}

static void mul3(const double A[9], const double B[9], double C[9])
{
	double T[9];
	int i, j;
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			T[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
	memcpy(C, T, sizeof T);
}

/* the joint transform with every factor multiplied out */
static void joint_full(const msk_model *m, int j, const double *q, msk_pose *X)
{
	static const double ex[3] = { 1, 0, 0 }, ey[3] = { 0, 1, 0 }, ez[3] = { 0, 0, 1 };
	const msk_joint *jt = &m->joint[j];
	msk_pose PF, FM, CM, MC;
	double Rk[9];
	int k, i;
	msk_rot_axis(ex, jt->p_ori[0], PF.R);
	msk_rot_axis(ey, jt->p_ori[1], Rk); mul3(PF.R, Rk, PF.R);
	msk_rot_axis(ez, jt->p_ori[2], Rk); mul3(PF.R, Rk, PF.R);
	memcpy(PF.p, jt->p_loc, sizeof PF.p);
	msk_pose_identity(&FM);
	for (k = 0; k < 3; k++) {
		const msk_taxis *a = &jt->ax[k];
		msk_rot_axis(a->axis, msk_fn_eval(&a->fn, a->coord >= 0 ? q[a->coord] : 0, NULL, NULL), Rk);
		mul3(FM.R, Rk, FM.R);
	}
	for (k = 3; k < 6; k++) {
		const msk_taxis *a = &jt->ax[k];
		double v = msk_fn_eval(&a->fn, a->coord >= 0 ? q[a->coord] : 0, NULL, NULL);
		double n = sqrt(a->axis[0] * a->axis[0] + a->axis[1] * a->axis[1] + a->axis[2] * a->axis[2]);
		if (n > 0) for (i = 0; i < 3; i++) FM.p[i] += v * a->axis[i] / n;
	}
	msk_rot_axis(ex, jt->c_ori[0], CM.R);
	msk_rot_axis(ey, jt->c_ori[1], Rk); mul3(CM.R, Rk, CM.R);
	msk_rot_axis(ez, jt->c_ori[2], Rk); mul3(CM.R, Rk, CM.R);
	memcpy(CM.p, jt->c_loc, sizeof CM.p);
	msk_pose_inv(&CM, &MC);
	msk_pose_mul(&PF, &FM, X);
	msk_pose_mul(X, &MC, X);
}

static double pose_diff(const msk_pose *A, const msk_pose *B)
{
	double d = 0;
	int i;
	for (i = 0; i < 9; i++) d = fmax(d, fabs(A->R[i] - B->R[i]));
	for (i = 0; i < 3; i++) d = fmax(d, fabs(A->p[i] - B->p[i]));
	return d;
}

static void random_q(const msk_model *m, double *q)
{
	int c;
	msk_model_default_q(m, q);
	for (c = 0; c < m->ncoord; c++)
		if (m->coord[c].indep < 0 && !m->coord[c].locked)
			q[c] = m->coord[c].lo + (m->coord[c].hi - m->coord[c].lo) * urand();
	msk_model_couple(m, q);
}

int main(void)
{
	msk_model *m = NULL;
	msk_err err;
	double *q, *q2, R[9], dj = 0, dp = 0, dc = 0, dmax;
	msk_pose *P, *P2, *Pc, X, Y, Z;
	int t, j, c, b, ncov = 0;
	static const double ax[3] = { 0, 0, 1 }, rot[3] = { 0, 0, 0.3 };

	/* closed forms */
	msk_rot_axis(ax, PI / 6, R);
	near(R[0], sqrt(3) / 2, 1e-15, "Rz(30 deg)[0,0] = cos 30");
	near(R[3], 0.5, 1e-15, "Rz(30 deg)[1,0] = sin 30");
	msk_rot_xyz(rot, X.R);
	dmax = 0;
	for (j = 0; j < 9; j++) dmax = fmax(dmax, fabs(X.R[j] - (j == 0 ? cos(0.3) : j == 1 ? -sin(0.3) : j == 3 ? sin(0.3) : j == 4 ? cos(0.3) : j == 8 ? 1 : 0)));
	near(dmax, 0, 1e-16, "msk_rot_xyz(0, 0, 0.3) = Rz(0.3) (zero angles skipped)");
	msk_rot_xyz((const double[3]){ 0, 0, 0 }, X.R);
	ok(X.R[0] == 1 && X.R[4] == 1 && X.R[8] == 1 && X.R[1] == 0 && X.R[5] == 0, "msk_rot_xyz(0) = I");
	X.p[0] = 0.1; X.p[1] = -0.2; X.p[2] = 0.3;
	msk_rot_xyz((const double[3]){ 0.4, -1.1, 2.0 }, X.R);
	msk_pose_inv(&X, &Y);
	msk_pose_mul(&X, &Y, &Z);
	msk_pose_identity(&Y);
	near(pose_diff(&Z, &Y), 0, 1e-15, "X inv(X) = I");

	if (msk_model_open("default", &m, &err)) {
		ok(0, "default model opens (MSK_SHAREDIR): %s", err.msg);
		return tap_done();
	}
	q = malloc(sizeof *q * (size_t)m->ncoord);
	q2 = malloc(sizeof *q2 * (size_t)m->ncoord);
	P = malloc(sizeof *P * (size_t)m->nbody);
	P2 = malloc(sizeof *P2 * (size_t)m->nbody);
	Pc = malloc(sizeof *Pc * (size_t)m->nbody);
	if (!q || !q2 || !P || !P2 || !Pc) { ok(0, "memory"); return tap_done(); }
	/* msk_kin_joint_rate: pose and rate against central differences of
	 * msk_kin_joint in every coordinate, couplers following (the walker
	 * knee: 5 moving axes; the patella: coupled to the knee angle) */
	{
		double dw = 0, dv = 0, dx = 0, e = 1e-6, wmax = 0;
		int nj = 0;
		for (t = 0; t < 20; t++) {
			random_q(m, q);
			for (j = 0; j < m->njoint; j++)
				for (c = 0; c < m->ncoord; c++) {
					msk_pose Xa, Xb, X0;
					double w[3], v[3], A[9], Bt[9], wf[3];
					int i, k;
					if (m->coord[c].indep >= 0 || m->coord[c].locked) continue;
					msk_kin_joint_rate(m, j, q, c, &X0, w, v);
					msk_kin_joint(m, j, q, &X);
					dx = fmax(dx, pose_diff(&X, &X0));
					memcpy(q2, q, sizeof *q * (size_t)m->ncoord); q2[c] += e; msk_model_couple(m, q2); msk_kin_joint(m, j, q2, &Xa);
					memcpy(q2, q, sizeof *q * (size_t)m->ncoord); q2[c] -= e; msk_model_couple(m, q2); msk_kin_joint(m, j, q2, &Xb);
					/* spatial rate: (Ra - Rb) Rb^T / 2e, its skew part */
					for (i = 0; i < 3; i++) for (k = 0; k < 3; k++) Bt[3 * i + k] = X0.R[3 * k + i];
					for (i = 0; i < 9; i++) A[i] = (Xa.R[i] - Xb.R[i]) / (2 * e);
					mul3(A, Bt, A);
					wf[0] = 0.5 * (A[7] - A[5]); wf[1] = 0.5 * (A[2] - A[6]); wf[2] = 0.5 * (A[3] - A[1]);
					for (i = 0; i < 3; i++) {
						dw = fmax(dw, fabs(w[i] - wf[i]));
						dv = fmax(dv, fabs(v[i] - (Xa.p[i] - Xb.p[i]) / (2 * e)));
						wmax = fmax(wmax, fabs(w[i]));
					}
					if (w[0] != 0 || w[1] != 0 || w[2] != 0 || v[0] != 0 || v[1] != 0 || v[2] != 0) nj++;
				}
		}
		near(dx, 0, 0, "msk_kin_joint_rate: its pose is msk_kin_joint's");
		ok(dw < 1e-8 && dv < 1e-8 && wmax > 0.9 && nj > 20 * 12,
		   "msk_kin_joint_rate vs central differences (h 1e-6) over every joint and free coordinate, 20 postures: |dw| %.2g rad/rad, |dv| %.2g m/rad (%d moving pairs)", dw, dv, nj);
	}
	for (t = 0; t < 200; t++) {
		random_q(m, q);
		for (j = 0; j < m->njoint; j++) {
			msk_kin_joint(m, j, q, &X);
			joint_full(m, j, q, &Y);
			dj = fmax(dj, pose_diff(&X, &Y));
		}
		msk_kin_poses(m, q, P);
		/* poses from the joint transforms, the chain written out */
		for (b = 1; b < m->nbody; b++) {
			int jj = m->body[b].joint;
			if (jj < 0) continue;
			joint_full(m, jj, q, &X);
			msk_pose_mul(&P[m->joint[jj].parent], &X, &Y);
			dp = fmax(dp, pose_diff(&Y, &P[b]));
		}
		for (c = 0; c < m->ncoord; c++) {
			if (m->coord[c].indep >= 0) continue;
			memcpy(q2, q, sizeof *q * (size_t)m->ncoord);
			q2[c] += (urand() - 0.5) * 0.2;
			msk_model_couple(m, q2);
			msk_kin_poses(m, q2, P2);
			msk_kin_poses_c(m, q2, c, P, Pc);
			for (b = 0; b < m->nbody; b++) dc = fmax(dc, pose_diff(&Pc[b], &P2[b]));
			ncov++;
		}
	}
	ok(dj == 0, "msk_kin_joint = X_PF X_FM inv(X_CM) multiplied out, exactly (200 postures x %d joints; max diff %.3g)", m->njoint, dj);
	ok(dp == 0, "msk_kin_poses = the chain of joint transforms, exactly (max diff %.3g)", dp);
	ok(dc == 0, "msk_kin_poses_c = msk_kin_poses after a change of one coordinate, exactly (%d cases; max diff %.3g)", ncov, dc);
	/* a base that differs: bodies c does not move really come from base */
	random_q(m, q);
	msk_kin_poses(m, q, P);
	c = msk_model_coord(m, "knee_angle_r");
	b = msk_model_body(m, "femur_r");
	ok(c >= 0 && b > 0, "knee_angle_r and femur_r exist");
	if (c >= 0 && b > 0) {
		int tib = msk_model_body(m, "tibia_r"), pat = msk_model_body(m, "patella_r");
		memcpy(q2, q, sizeof *q * (size_t)m->ncoord);
		q2[c] += 0.1;
		msk_model_couple(m, q2);
		msk_kin_poses_c(m, q2, c, P, Pc);
		ok(pose_diff(&Pc[b], &P[b]) == 0, "knee flexion leaves the femur where it was");
		ok(tib > 0 && pose_diff(&Pc[tib], &P[tib]) > 1e-3, "and moves the tibia");
		ok(pat > 0 && pose_diff(&Pc[pat], &P[pat]) > 1e-4, "and the patella (its coordinates follow the knee)");
	}
	free(q); free(q2); free(P); free(P2); free(Pc);
	msk_model_free(m);
	return tap_done();
}
