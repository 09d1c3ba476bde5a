/* SPDX-License-Identifier: BSD-2-Clause */
/* test_track.c -- the simulation hooks the walking fit (lib/track.c) stands
 * on: the free root's velocity (msk_sim_body_vel against differenced poses)
 * and its external wrench (msk_sim_add_root_wrench: the weight held at the
 * centre of mass leaves the whole body's centre of mass unaccelerated,
 * Newton's second law for the system, whatever the legs do). */
#include "msk.h"
#include "tap.h"

#include <stdlib.h>

static void com(const msk_model *m, const msk_sim *s, double c[3])
{
	double M = 0;
	int b, k;
	c[0] = c[1] = c[2] = 0;
	for (b = 1; b < m->nbody; b++) {
		msk_pose P;
		double x[3];
		msk_sim_body_pose(s, b, &P);
		msk_pose_apply(&P, m->body[b].com, x);
		for (k = 0; k < 3; k++) c[k] += m->body[b].mass * x[k];
		M += m->body[b].mass;
	}
	for (k = 0; k < 3; k++) c[k] /= M;
}

int main(void)
{
	msk_model *m = NULL;
	msk_sim *s = NULL;
	msk_sim_opts o;
	msk_err err;
	double *u, w0[6] = { 0.3, -0.2, 0.5, 1.2, 0.1, -0.05 }, c0[3], c1[3], c2[3], v[3], w[3], W;
	int b, pb = -1, k, n;
	msk_pose P0, P1;
	memset(&err, 0, sizeof err);
	if (msk_model_open("default", &m, &err)) { printf("# %s\n", err.msg); ok(0, "default model"); return tap_done(); }
	for (b = 1; b < m->nbody; b++) if (m->joint[m->body[b].joint].parent == 0) pb = b;
	ok(pb > 0, "root body %s", pb > 0 ? m->body[pb].name : "?");
	msk_sim_opts_default(&o);
	o.free_pelvis = 1;
	o.fast = 1;
	o.rigid_tendon = 1;
	o.step = 0.0005;
	o.root_v0 = w0;
	u = calloc((size_t)m->nmus + 1, sizeof *u);
	ok(!msk_sim_new(m, &o, &s, &err) && !msk_sim_start(s, u, &err), "free-pelvis simulation (%s)", err.msg);
	{
		msk_err e2;
		msk_sim *s2 = NULL;
		msk_sim_opts o2 = o;
		o2.free_pelvis = 0;
		o2.root_v0 = NULL;
		msk_sim_new(m, &o2, &s2, &e2);
		ok(s2 && msk_sim_add_root_wrench(s2, v, v, v, &e2) == MSK_EINVAL, "a welded root takes no wrench");
		msk_sim_free(s2);
	}
	/* 40 steps: velocity of the root's origin and its angular velocity
	 * against central differences of its pose */
	for (n = 0; n < 40; n++) msk_sim_step(s, &err);
	msk_sim_body_pose(s, pb, &P0);
	msk_sim_body_vel(s, pb, P0.p, v, w);
	msk_sim_step(s, &err);
	msk_sim_body_pose(s, pb, &P1);
	{
		/* the pose difference over a step against the mean of the
		 * velocities before and after it (the origin is not the body's
		 * centre of mass: ODE steps that one) */
		double d[3], R[9], ang, v1[3], w1[3];
		msk_sim_body_vel(s, pb, P0.p, v1, w1);
		msk_sim_body_vel(s, pb, P1.p, v1, w1);
		for (k = 0; k < 3; k++) { d[k] = (P1.p[k] - P0.p[k]) / o.step; v[k] = 0.5 * (v[k] + v1[k]); w[k] = 0.5 * (w[k] + w1[k]); }
		near(msk_v3_norm((double[]){ d[0] - v[0], d[1] - v[1], d[2] - v[2] }), 0, 2e-3 * (1 + msk_v3_norm(v)), "root origin velocity = pose difference (|v| %.4g m/s)", msk_v3_norm(v));
		msk_m3_tmul(P0.R, P1.R, R);   /* body-frame increment */
		ang = acos(fmin(1, fmax(-1, 0.5 * (R[0] + R[4] + R[8] - 1)))) / o.step;
		near(ang, msk_v3_norm(w), 2e-3 * (1 + msk_v3_norm(w)), "root angular speed = pose difference");
	}
	/* the weight held at the centre of mass: the COM moves uniformly */
	W = msk_model_total_mass(m) * -m->gravity[1];
	com(m, s, c0);
	for (n = 0; n < 200; n++) {
		double c[3], f[3] = { 0, W, 0 }, z[3] = { 0, 0, 0 };
		com(m, s, c);
		msk_sim_add_root_wrench(s, f, c, z, &err);
		msk_sim_step(s, &err);
		if (n == 99) com(m, s, c1);
	}
	com(m, s, c2);
	{
		/* second difference over 2 x 100 steps: a = (c2 - 2 c1 + c0) / (100 h)^2 */
		double Th = 100 * o.step, a[3];
		for (k = 0; k < 3; k++) a[k] = (c2[k] - 2 * c1[k] + c0[k]) / (Th * Th);
		near(a[1], 0, 0.05, "vertical COM acceleration with the weight held: %.4g m/s^2 (free fall 9.81)", a[1]);
		near(msk_v3_norm(a), 0, 0.05, "COM acceleration |a| = %.4g m/s^2", msk_v3_norm(a));
	}
	msk_sim_free(s);
	msk_model_free(m);
	free(u);
	return tap_done();
}
