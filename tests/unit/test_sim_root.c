/* SPDX-License-Identifier: BSD-2-Clause */
/* test_sim_root.c -- the free root's start (lib/sim_root.c): the pose of the
 * six pelvis coordinates against the free-root skeleton's own kinematics,
 * the twist against closed forms (a rotation about the origin, a
 * translation; the velocity of the simulated pelvis at the start), the
 * residual wrench against its power, and the msk-state line's walking
 * options (msk_cli_state_read). */
#include "msk.h"
#include "tap.h"

#include <stdlib.h>

static void rot_zxy(const double a[3], double R[9])
{
	static const double z[3] = { 0, 0, 1 }, x[3] = { 1, 0, 0 }, y[3] = { 0, 1, 0 };
	double Rz[9], Rx[9], Ry[9], T[9];
	msk_rot_axis(z, a[0], Rz);
	msk_rot_axis(x, a[1], Rx);
	msk_rot_axis(y, a[2], Ry);
	msk_m3_mul(Rz, Rx, T);
	msk_m3_mul(T, Ry, R);
}

/* ground angular velocity of z-x-y angle rates: z ad0 + Rz x ad1 + Rz Rx y ad2 */
static void omega(const double a[3], const double ad[3], double w[3])
{
	static const double z[3] = { 0, 0, 1 }, x[3] = { 1, 0, 0 }, y[3] = { 0, 1, 0 };
	double Rz[9], Rx[9], T[9], e1[3], e2[3];
	int k;
	msk_rot_axis(z, a[0], Rz);
	msk_rot_axis(x, a[1], Rx);
	msk_m3_mul(Rz, Rx, T);
	msk_m3_vec(Rz, x, e1);
	msk_m3_vec(T, y, e2);
	for (k = 0; k < 3; k++) w[k] = z[k] * ad[0] + e1[k] * ad[1] + e2[k] * ad[2];
}

int main(void)
{
	msk_model *m = NULL, *sk = NULL;
	msk_err err;
	int nc, k, pb, tb, rc;
	double *qs, *qds, q6[6] = { 0.12, -0.07, 0.25, 0.31, 0.97, -0.12 }, back[6], v0[6];
	msk_pose *P, *Pw;
	memset(&err, 0, sizeof err);
	if (msk_model_open("default", &m, &err)) { printf("# cannot open the default model: %s\n", err.msg); ok(0, "default model"); return tap_done(); }
	if (msk_invdyn_free_root(m, &sk, &err)) { ok(0, "free-root skeleton: %s", err.msg); return tap_done(); }
	nc = m->ncoord;
	qs = calloc((size_t)nc + 6, sizeof *qs);
	qds = calloc((size_t)nc + 6, sizeof *qds);
	P = malloc(sizeof *P * (size_t)sk->nbody);
	Pw = malloc(sizeof *Pw * (size_t)m->nbody);
	msk_model_default_q(m, qs);
	pb = msk_model_body(m, "pelvis");
	tb = msk_model_body(m, "torso");
	ok(pb > 0 && tb > 0 && sk->ncoord == nc + 6, "default model: pelvis, torso, 6 root coordinates");

	/* the pose: the welded model's pelvis where the skeleton's free joint puts it */
	rc = msk_sim_root_pose(m, back);
	ok(rc == 0, "msk_sim_root_pose of the default weld");
	near(back[4], 0.95, 1e-15, "default weld: pelvis_ty 0.95 m");
	memcpy(qs + nc, q6, sizeof q6);
	rc = msk_sim_root_place(m, NULL, qs, NULL, NULL, &err);
	ok(rc == 0, "msk_sim_root_place: 0");
	msk_kin_poses(sk, qs, P);
	msk_kin_poses(m, qs, Pw);
	{
		double d = 0;
		for (k = 0; k < 9; k++) d = fmax(d, fabs(P[pb].R[k] - Pw[pb].R[k]));
		for (k = 0; k < 3; k++) d = fmax(d, fabs(P[pb].p[k] - Pw[pb].p[k]));
		near(d, 0, 1e-14, "placed weld = the skeleton's free joint: pelvis pose (max |difference|)");
		d = 0;
		for (k = 0; k < 3; k++) d = fmax(d, fabs(P[tb].p[k] - Pw[tb].p[k]));
		near(d, 0, 1e-14, "the torso carried with it");
	}
	{
		double R[9], d = 0;
		rot_zxy(q6, R);
		for (k = 0; k < 9; k++) d = fmax(d, fabs(R[k] - Pw[pb].R[k]));
		near(d, 0, 1e-14, "pelvis orientation Rz(tilt) Rx(list) Ry(rotation)");
	}
	msk_sim_root_pose(m, back);
	{
		double d = 0;
		for (k = 0; k < 6; k++) d = fmax(d, fabs(back[k] - q6[k]));
		near(d, 0, 1e-14, "msk_sim_root_pose gives the six back");
	}

	/* the twist: a tilt rate alone turns the pelvis about its origin */
	qds[nc] = 1.5;
	rc = msk_sim_root_place(m, NULL, qs, qds, v0, &err);
	ok(rc == 0, "msk_sim_root_place with rates: 0");
	{
		double w[3], c[3] = { 0, 0, 0 }, M = 0, r[3], v[3], x[3];
		int b;
		omega(q6, qds + nc, w);
		near(v0[0], w[0], 1e-12, "tilt rate: angular velocity x");
		near(v0[1], w[1], 1e-12, "tilt rate: angular velocity y");
		near(v0[2], w[2], 1e-12, "tilt rate: angular velocity z (1.5 rad/s about ground z)");
		/* the carried bodies: pelvis and the locked torso; their COM moves as w x (c - o) */
		for (b = 1; b < m->nbody; b++) {
			if (b != pb && b != tb) continue;
			msk_pose_apply(&Pw[b], m->body[b].com, x);
			for (k = 0; k < 3; k++) c[k] += m->body[b].mass * x[k];
			M += m->body[b].mass;
		}
		for (k = 0; k < 3; k++) r[k] = c[k] / M - Pw[pb].p[k];
		msk_v3_cross(w, r, v);
		near(v0[3], v[0], 1e-12, "tilt rate: COM velocity x = (w x (c - o))_x");
		near(v0[4], v[1], 1e-12, "tilt rate: COM velocity y");
		near(v0[5], v[2], 1e-12, "tilt rate: COM velocity z");
	}
	memset(qds, 0, sizeof *qds * (size_t)(nc + 6));
	qds[nc + 3] = 1.2; qds[nc + 4] = -0.1; qds[nc + 5] = 0.05;
	msk_sim_root_place(m, NULL, qs, qds, v0, &err);
	near(fabs(v0[0]) + fabs(v0[1]) + fabs(v0[2]), 0, 1e-15, "translation rates: no angular velocity");
	near(v0[3], 1.2, 1e-14, "translation rates: COM velocity x = tx rate");
	near(v0[4], -0.1, 1e-14, "COM velocity y = ty rate");
	near(v0[5], 0.05, 1e-14, "COM velocity z = tz rate");

	/* the simulated pelvis starts with the velocities the rates give */
	{
		msk_sim_opts so;
		msk_sim *s = NULL;
		double qd6[6] = { 0.4, -0.3, 0.8, 1.1, 0.2, -0.15 }, w[3], vo[3], wo[3];
		msk_pose X;
		memcpy(qds + nc, qd6, sizeof qd6);
		msk_sim_root_place(m, NULL, qs, qds, v0, &err);
		msk_sim_opts_default(&so);
		so.free_pelvis = 1;
		so.q0 = qs;
		so.qd0 = qds;
		so.root_v0 = v0;
		rc = msk_sim_new(m, &so, &s, &err);
		ok(rc == 0, "msk_sim_new with the free pelvis placed and moving (%s)", rc ? err.msg : "ok");
		if (!rc) {
			msk_sim_body_pose(s, pb, &X);
			msk_sim_body_vel(s, pb, X.p, vo, wo);
			omega(q6, qd6, w);
			/* ODE holds the body at its COM: the start velocities come back through
			 * that frame, to about 1e-11 */
			for (k = 0; k < 3; k++) near(wo[k], w[k], 1e-9, "simulated pelvis angular velocity %c = E(angles) rates", "xyz"[k]);
			for (k = 0; k < 3; k++) near(vo[k], qd6[3 + k], 1e-9, "simulated pelvis origin velocity %c = translation rate", "xyz"[k]);
			for (k = 0; k < 3; k++) near(X.p[k], q6[3 + k], 1e-14, "simulated pelvis origin %c", "xyz"[k]);
		}
		msk_sim_free(s);
	}

	/* the residual wrench: at zero angles E = [z x y]; in general its power
	 * t . w + f . v equals the generalised forces' r . qdot */
	{
		double r6[6] = { 3, -2, 5, 10, -20, 7 }, f[3], t[3], a0[3] = { 0, 0, 0 }, ad[3] = { 0.3, -1.1, 0.7 }, w[3];
		msk_sim_root_wrench(a0, r6, f, t);
		near(t[0], -2, 1e-15, "zero angles: moment x = list residual");
		near(t[1], 5, 1e-15, "zero angles: moment y = rotation residual");
		near(t[2], 3, 1e-15, "zero angles: moment z = tilt residual");
		near(f[0] + f[1] + f[2], 10 - 20 + 7, 1e-15, "the force is the translation residuals");
		msk_sim_root_wrench(q6, r6, f, t);
		omega(q6, ad, w);
		near(msk_v3_dot(t, w), r6[0] * ad[0] + r6[1] * ad[1] + r6[2] * ad[2], 1e-12, "power of the moment = r . angle rates");
	}

	/* bad input */
	qs[nc + 2] = NAN;
	ok(msk_sim_root_place(m, NULL, qs, NULL, NULL, &err) == MSK_ERANGE, "a NaN pelvis coordinate: MSK_ERANGE (%s)", err.msg);
	ok(msk_sim_root_place(sk, NULL, qs, NULL, NULL, &err) == MSK_EINVAL, "a model without a welded root: MSK_EINVAL (%s)", err.msg);

	/* the msk-state line's walking options */
	{
		const char *lines[2] = { "msk-state: -k 0.0005 -d 0.0005 -F -f -T -G floor -m ./fit.msk -p pelvis_ty=0.97", "msk-state: -m ./other.msk" };
		msk_cli_state st;
		rc = msk_cli_state_read("t.tsv", lines, 2, &st, &err);
		ok(rc == 0 && st.free_pelvis && st.fast && st.rigid, "msk-state: -F -f -T read");
		ok(st.scene && !strcmp(st.scene, "floor"), "msk-state: -G floor");
		ok(st.model && !strcmp(st.model, "./other.msk"), "msk-state: a later -m replaces the earlier");
		ok(st.pose && !strcmp(st.pose, "pelvis_ty=0.97") && st.step == 0.0005, "msk-state: -p and -k as before");
		msk_cli_state_free(&st);
		lines[0] = "msk-state: -m";
		ok(msk_cli_state_read("t.tsv", lines, 1, &st, &err) == MSK_EPARSE, "msk-state: -m without a value is an error (%s)", err.msg);
		lines[0] = "msk-state: -Q 1";
		ok(msk_cli_state_read("t.tsv", lines, 1, &st, &err) == MSK_EPARSE && strstr(err.msg, "-F, -f or -T"), "msk-state: an unknown option names the ones it takes");
	}
	free(qs); free(qds); free(P); free(Pw);
	msk_model_free(sk);
	msk_model_free(m);
	return tap_done();
}
