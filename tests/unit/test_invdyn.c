/* SPDX-License-Identifier: BSD-2-Clause */
/* test_invdyn.c -- inverse dynamics against closed forms (pendulum, double
 * pendulum, a coupled joint), the residuals of a free model against the
 * rate of change of its momentum, OpenSim's coordinate processing (filter,
 * quintic spline), and the mapping of kinematics tables (msk_motion). */
#include "msk.h"
#include "tap.h"

#include <stdlib.h>
#include <unistd.h>

#define G 9.80665
#define M_PI_ 3.14159265358979323846
#define DEG (M_PI_ / 180)

static double rel(double a, double b) { return fabs(a - b) / (fabs(b) > 1 ? fabs(b) : 1); }

/* a pin about z from parent p (-1: ground) at location loc in the parent;
 * child frame at cl in the child body */
static int pin(msk_model *m, int parent, const char *name, double mass, const double com[3], double izz,
               const double loc[3], const double cl[3], int coord_type_fn, const msk_fn *fn)
{
	msk_body b;
	msk_joint j;
	msk_coord c;
	int bi, ji, ci, k;
	double id[2] = { 1, 0 };
	memset(&b, 0, sizeof b);
	snprintf(b.name, sizeof b.name, "%s", name);
	b.mass = mass;
	memcpy(b.com, com, sizeof b.com);
	b.inertia[0] = 0.7 * izz; b.inertia[1] = 0.3 * izz; b.inertia[2] = izz;   /* x, y do not matter */
	b.inertia[5] = 0.05 * izz;       /* Iyz: neither (the motion is about z) */
	bi = msk_model_add_body(m, &b);
	memset(&c, 0, sizeof c);
	snprintf(c.name, sizeof c.name, "q_%s", name);
	c.type = MSK_COORD_ROT; c.lo = -10; c.hi = 10; c.indep = -1;
	c.joint = m->njoint;
	msk_fn_set(&c.couple, MSK_FN_CONST, 1, NULL, (double[]){ 0 });
	ci = msk_model_add_coord(m, &c);
	msk_fn_clear(&c.couple);
	memset(&j, 0, sizeof j);
	snprintf(j.name, sizeof j.name, "j_%s", name);
	snprintf(j.kind, sizeof j.kind, "custom");
	j.parent = parent; j.child = bi;
	memcpy(j.p_loc, loc, sizeof j.p_loc);
	memcpy(j.c_loc, cl, sizeof j.c_loc);
	for (k = 0; k < 6; k++) {
		j.ax[k].axis[k % 3 == 0 ? 2 : k % 3 == 1 ? 0 : 1] = 1;
		j.ax[k].coord = -1;
		msk_fn_set(&j.ax[k].fn, MSK_FN_CONST, 1, NULL, (double[]){ 0 });
	}
	if (coord_type_fn >= 0) {
		msk_fn_clear(&j.ax[0].fn);
		if (fn) msk_fn_copy(&j.ax[0].fn, fn);
		else msk_fn_set(&j.ax[0].fn, MSK_FN_LINEAR, 2, NULL, id);
		j.ax[0].coord = ci;
	}
	ji = msk_model_add_joint(m, &j);
	for (k = 0; k < 6; k++) msk_fn_clear(&j.ax[k].fn);
	m->body[bi].joint = ji;
	return bi;
}

static void test_pendulum(void)
{
	msk_model *m = msk_model_new();
	double com[3] = { 0, -0.4, 0 }, loc[3] = { 0.3, 1.0, -0.2 }, cl[3] = { 0, 0.1, 0 };
	double mass = 3.2, izz = 0.071, l = 0.5, worst = 0;
	int k;
	pin(m, 0, "rod", mass, com, izz, loc, cl, 0, NULL);
	for (k = 0; k < 20; k++) {
		double q = -3 + 0.31 * k, qd = 2.0 - 0.17 * k, qdd = -5 + 0.6 * k, tau, root[6];
		double want = (izz + mass * l * l) * qdd + mass * G * l * sin(q);
		msk_invdyn_solve(m, &q, &qd, &qdd, 0, NULL, &tau, root);
		if (rel(tau, want) > worst) worst = rel(tau, want);
	}
	ok(worst < 1e-9, "pendulum: tau = (I + m l^2) qdd + m g l sin q over 20 states (worst relative error %.2g)", worst);
	/* an external force at the tip in the body frame: tau drops by its moment */
	{
		double q = 0.4, qd = 0.3, qdd = -1.1, tau0, tau1;
		msk_invdyn_load L = { 1, 1, 1, { 5, 0, 0 }, { 0, -0.9, 0 }, { 0, 0, 0.25 } };
		msk_invdyn_solve(m, &q, &qd, &qdd, 0, NULL, &tau0, NULL);
		msk_invdyn_solve(m, &q, &qd, &qdd, 1, &L, &tau1, NULL);
		/* the point is 1.0 m below the pivot (0.1 above the body origin): moment 5 N * 1 m about +z is +5 N m; plus 0.25 */
		near(tau0 - tau1, 5 * 1.0 + 0.25, 1e-12, "pendulum: a body-frame force 5 N at 1 m plus 0.25 N m torque lowers tau by 5.25 N m");
		L.f_in = 0; L.p_in = 0;            /* the same force and point in ground */
		L.f[0] = 0; L.f[1] = -5;           /* downwards, at the pivot's level 1 m to the right */
		L.p[0] = loc[0] + 1; L.p[1] = loc[1]; L.p[2] = 0;
		msk_invdyn_solve(m, &q, &qd, &qdd, 1, &L, &tau1, NULL);
		near(tau0 - tau1, -5 * 1.0 + 0.25, 1e-12, "pendulum: a ground-frame force 5 N down at 1 m to the side: -5 N m (+0.25)");
	}
	msk_model_free(m);
}

static void test_double_pendulum(void)
{
	msk_model *m = msk_model_new();
	double m1 = 2.5, m2 = 1.3, L1 = 0.45, lc1 = 0.2, lc2 = 0.25, I1 = 0.05, I2 = 0.021, worst = 0;
	double com1[3] = { 0, -0.2, 0 }, com2[3] = { 0, -0.25, 0 }, z[3] = { 0, 0, 0 }, loc2[3] = { 0, -0.45, 0 };
	int k;
	pin(m, 0, "l1", m1, com1, I1, z, z, 0, NULL);
	pin(m, 1, "l2", m2, com2, I2, loc2, z, 0, NULL);
	for (k = 0; k < 25; k++) {
		double q[2] = { -2 + 0.17 * k, 2.5 - 0.23 * k }, qd[2] = { 1.5 - 0.1 * k, -2 + 0.19 * k }, qdd[2] = { 3 - 0.4 * k, -4 + 0.3 * k };
		double c2 = cos(q[1]), h = m2 * L1 * lc2 * sin(q[1]), tau[2], w[2];
		double M11 = I1 + I2 + m1 * lc1 * lc1 + m2 * (L1 * L1 + lc2 * lc2 + 2 * L1 * lc2 * c2);
		double M12 = I2 + m2 * (lc2 * lc2 + L1 * lc2 * c2), M22 = I2 + m2 * lc2 * lc2;
		double g1 = (m1 * lc1 + m2 * L1) * G * sin(q[0]) + m2 * lc2 * G * sin(q[0] + q[1]);
		double g2 = m2 * lc2 * G * sin(q[0] + q[1]);
		w[0] = M11 * qdd[0] + M12 * qdd[1] - h * (2 * qd[0] * qd[1] + qd[1] * qd[1]) + g1;
		w[1] = M12 * qdd[0] + M22 * qdd[1] + h * qd[0] * qd[0] + g2;
		msk_invdyn_solve(m, q, qd, qdd, 0, NULL, tau, NULL);
		if (rel(tau[0], w[0]) > worst) worst = rel(tau[0], w[0]);
		if (rel(tau[1], w[1]) > worst) worst = rel(tau[1], w[1]);
	}
	ok(worst < 1e-9, "double pendulum: both torques against the closed-form equations over 25 states (worst relative error %.2g)", worst);
	msk_model_free(m);
}

/* a pendulum whose angle is th = f(q), f nonlinear: through the joint
 * function, and through a coupled coordinate (the patella's way) */
static void test_coupled(void)
{
	msk_model *a = msk_model_new(), *b = msk_model_new();
	double com[3] = { 0, -0.5, 0 }, z[3] = { 0, 0, 0 }, mass = 2, izz = 0.03, l = 0.5, worst = 0, worstb = 0;
	double cf[3] = { 0.1, 0.8, 0.3 };   /* th = 0.1 + 0.8 q + 0.3 q^2 */
	msk_fn f;
	msk_coord c;
	int k;
	memset(&f, 0, sizeof f);
	msk_fn_set(&f, MSK_FN_POLY, 3, NULL, cf);
	pin(a, 0, "p", mass, com, izz, z, z, 0, &f);
	/* b: coordinate q_p drives nothing; q_th follows it through f and turns the joint */
	pin(b, 0, "p", mass, com, izz, z, z, 0, NULL);
	memset(&c, 0, sizeof c);
	snprintf(c.name, sizeof c.name, "q_th");
	c.type = MSK_COORD_ROT; c.lo = -10; c.hi = 10; c.joint = 0; c.indep = 0;
	msk_fn_copy(&c.couple, &f);
	msk_model_add_coord(b, &c);
	msk_fn_clear(&c.couple);
	b->joint[0].ax[0].coord = 1;
	for (k = 0; k < 15; k++) {
		double q = -1 + 0.13 * k, qd = 1.2 - 0.2 * k, qdd = 2 - 0.5 * k, tau, tb[2], qb[2] = { q, 0 }, qdb[2] = { qd, 0 }, qddb[2] = { qdd, 0 };
		double th = cf[0] + q * (cf[1] + q * cf[2]), f1 = cf[1] + 2 * cf[2] * q, f2 = 2 * cf[2];
		double thdd = f2 * qd * qd + f1 * qdd, want = f1 * ((izz + mass * l * l) * thdd + mass * G * l * sin(th));
		msk_invdyn_solve(a, &q, &qd, &qdd, 0, NULL, &tau, NULL);
		msk_invdyn_solve(b, qb, qdb, qddb, 0, NULL, tb, NULL);
		if (rel(tau, want) > worst) worst = rel(tau, want);
		if (rel(tb[0], want) > worstb) worstb = rel(tb[0], want);
		if (tb[1] != 0) worstb = 1;
	}
	ok(worst < 1e-9, "joint function th = f(q): tau_q = f'(q) tau_th (chain rule, velocity terms f'' qd^2) (worst %.2g)", worst);
	ok(worstb < 1e-9, "coupled coordinate th = f(q): its load goes to q, the coupled coordinate gets 0 (worst %.2g)", worstb);
	msk_fn_clear(&f);
	msk_model_free(a);
	msk_model_free(b);
}

/* a smooth motion of every independent coordinate of a model */
static void motion(const msk_model *m, double t, double *q, double *qd, double *qdd)
{
	int c;
	msk_model_default_q(m, q);
	for (c = 0; c < m->ncoord; c++) {
		double A = m->coord[c].type == MSK_COORD_ROT ? 0.3 : 0.05, w = 2 + 0.7 * c, ph = 0.3 * c;
		if (m->coord[c].indep >= 0) { qd[c] = qdd[c] = 0; continue; }
		if (!strcmp(m->coord[c].name, "knee_angle_r") || !strcmp(m->coord[c].name, "knee_angle_l")) q[c] = 0.8;
		q[c] += A * sin(w * t + ph);
		qd[c] = A * w * cos(w * t + ph);
		qdd[c] = -A * w * w * sin(w * t + ph);
	}
	msk_model_couple(m, q);
}

/* linear and angular momentum (about the ground origin) at time t, from
 * poses only (velocities by central differences of the poses) */
static void momentum(const msk_model *m, double t, double P[3], double H[3])
{
	int nb = m->nbody, b, i, s;
	msk_pose *ps[4];
	double *q = malloc(m->ncoord * sizeof *q), *qd = malloc(m->ncoord * sizeof *qd), *qdd = malloc(m->ncoord * sizeof *qdd);
	double h = 1e-4, wt[4] = { 1.0 / 12, -8.0 / 12, 8.0 / 12, -1.0 / 12 }, off[4] = { -2, -1, 1, 2 };
	msk_pose *p0 = malloc(nb * sizeof *p0);
	for (s = 0; s < 4; s++) { ps[s] = malloc(nb * sizeof *ps[s]); motion(m, t + off[s] * h, q, qd, qdd); msk_kin_poses(m, q, ps[s]); }
	motion(m, t, q, qd, qdd);
	msk_kin_poses(m, q, p0);
	memset(P, 0, 3 * sizeof *P); memset(H, 0, 3 * sizeof *H);
	for (b = 1; b < nb; b++) {
		const msk_body *bd = &m->body[b];
		double c[3], v[3] = { 0, 0, 0 }, dR[9] = { 0 }, W[9], w[3], Ib[9], T[9], Ig[9], Iw[3], cxv[3];
		const double *I6 = bd->inertia;
		msk_pose_apply(&p0[b], bd->com, c);
		for (s = 0; s < 4; s++) {
			double cs[3];
			msk_pose_apply(&ps[s][b], bd->com, cs);
			for (i = 0; i < 3; i++) v[i] += wt[s] * cs[i] / h;
			for (i = 0; i < 9; i++) dR[i] += wt[s] * ps[s][b].R[i] / h;
		}
		/* W = dR R' */
		for (i = 0; i < 9; i++) {
			int r = i / 3, k = i % 3;
			W[i] = dR[3 * r] * p0[b].R[3 * k] + dR[3 * r + 1] * p0[b].R[3 * k + 1] + dR[3 * r + 2] * p0[b].R[3 * k + 2];
		}
		w[0] = 0.5 * (W[7] - W[5]); w[1] = 0.5 * (W[2] - W[6]); w[2] = 0.5 * (W[3] - W[1]);
		Ib[0] = I6[0]; Ib[4] = I6[1]; Ib[8] = I6[2]; Ib[1] = Ib[3] = I6[3]; Ib[2] = Ib[6] = I6[4]; Ib[5] = Ib[7] = I6[5];
		msk_m3_mul(p0[b].R, Ib, T);
		for (i = 0; i < 9; i++) {
			int r = i / 3, k = i % 3;
			Ig[i] = T[3 * r] * p0[b].R[3 * k] + T[3 * r + 1] * p0[b].R[3 * k + 1] + T[3 * r + 2] * p0[b].R[3 * k + 2];
		}
		msk_m3_vec(Ig, w, Iw);
		msk_v3_cross(c, v, cxv);
		for (i = 0; i < 3; i++) { P[i] += bd->mass * v[i]; H[i] += bd->mass * cxv[i] + Iw[i]; }
	}
	for (s = 0; s < 4; s++) free(ps[s]);
	free(p0); free(q); free(qd); free(qdd);
}

static void test_free_momentum(void)
{
	msk_model *m0 = NULL, *m = NULL;
	msk_err err;
	double *q, *qd, *qdd, *tau, root[6], Pd[3] = { 0 }, Hd[3] = { 0 }, P[3], H[3];
	double h = 1e-3, wt[4] = { 1.0 / 12, -8.0 / 12, 8.0 / 12, -1.0 / 12 }, off[4] = { -2, -1, 1, 2 }, t = 0.37, ef = 0, em = 0, sf = 0, sm = 0;
	int s, i, tx;
	if (msk_model_open("default", &m0, &err)) { ok(0, "default model opens: %s", err.msg); return; }
	ok(msk_invdyn_free_root(m0, &m, &err) == 0, "free root on the default model (welded pelvis)");
	if (!m) { msk_model_free(m0); return; }
	ok(m->ncoord == m0->ncoord + 6 && msk_model_coord(m, "pelvis_tilt") == m0->ncoord && msk_model_coord(m, "pelvis_tz") == m0->ncoord + 5,
	   "free root adds pelvis_tilt .. pelvis_tz after the model's %d coordinates", m0->ncoord);
	{
		msk_pose a[64], b[64];
		double *q0 = malloc(m->ncoord * sizeof *q0), dmax = 0;
		int k;
		msk_model_default_q(m, q0);
		msk_kin_poses(m, q0, a);
		msk_kin_poses(m0, q0, b);
		for (k = 0; k < m->nbody; k++) for (i = 0; i < 3; i++) if (fabs(a[k].p[i] - b[k].p[i]) > dmax) dmax = fabs(a[k].p[i] - b[k].p[i]);
		ok(dmax < 1e-15, "free root at its default coordinates: the weld's poses (max %.2g m)", dmax);
		free(q0);
	}
	for (i = 0; i < m->ncoord; i++) m->coord[i].locked = 0;
	m->gravity[0] = m->gravity[1] = m->gravity[2] = 0;
	q = malloc(m->ncoord * sizeof *q); qd = malloc(m->ncoord * sizeof *qd); qdd = malloc(m->ncoord * sizeof *qdd);
	tau = malloc(m->ncoord * sizeof *tau);
	/* jets vs differences: the pose, velocity and acceleration of every body's COM */
	{
		msk_pose *pa = malloc(m->nbody * sizeof *pa), *pb = malloc(m->nbody * sizeof *pb), *p0 = malloc(m->nbody * sizeof *p0);
		double hk = 2e-4;
		double *vc = malloc(3 * m->nbody * sizeof *vc), *ac = malloc(3 * m->nbody * sizeof *ac), dp = 0, dv = 0, da = 0;
		int b;
		motion(m, t, q, qd, qdd);
		msk_invdyn_kin(m, q, qd, qdd, pa, NULL, NULL, vc, ac);
		msk_kin_poses(m, q, p0);
		for (b = 1; b < m->nbody; b++) {
			double c[5][3], ca[3], cb[3];
			msk_pose_apply(&pa[b], m->body[b].com, ca);
			msk_pose_apply(&p0[b], m->body[b].com, cb);
			for (i = 0; i < 3; i++) if (fabs(ca[i] - cb[i]) > dp) dp = fabs(ca[i] - cb[i]);
			for (s = -2; s <= 2; s++) { motion(m, t + s * hk, q, qd, qdd); msk_kin_poses(m, q, pb); msk_pose_apply(&pb[b], m->body[b].com, c[s + 2]); }
			for (i = 0; i < 3; i++) {
				double v = (c[0][i] - 8 * c[1][i] + 8 * c[3][i] - c[4][i]) / (12 * hk);
				double a = (-c[0][i] + 16 * c[1][i] - 30 * c[2][i] + 16 * c[3][i] - c[4][i]) / (12 * hk * hk);
				if (fabs(v - vc[3 * b + i]) > dv) dv = fabs(v - vc[3 * b + i]);
				if (fabs(a - ac[3 * b + i]) > da) da = fabs(a - ac[3 * b + i]);
			}
		}
		ok(dp < 1e-14, "jets: body poses as msk_kin_poses (%.2g m)", dp);
		ok(dv < 1e-8, "jets: COM velocities against 4th-order differences of the poses (%.2g m/s)", dv);
		ok(da < 1e-4, "jets: COM accelerations against 4th-order differences (%.2g m/s^2)", da);
		free(pa); free(pb); free(p0); free(vc); free(ac);
	}
	motion(m, t, q, qd, qdd);
	msk_invdyn_solve(m, q, qd, qdd, 0, NULL, tau, root);
	for (s = 0; s < 4; s++) {
		momentum(m, t + off[s] * h, P, H);
		for (i = 0; i < 3; i++) { Pd[i] += wt[s] * P[i] / h; Hd[i] += wt[s] * H[i] / h; }
	}
	for (i = 0; i < 3; i++) {
		if (fabs(root[i] - Pd[i]) > ef) ef = fabs(root[i] - Pd[i]);
		if (fabs(root[3 + i] - Hd[i]) > em) em = fabs(root[3 + i] - Hd[i]);
		sf += Pd[i] * Pd[i]; sm += Hd[i] * Hd[i];
	}
	ok(ef < 1e-5 * sqrt(sf), "free model, no loads, no gravity: residual force = dP/dt (|dP/dt| %.4g N, error %.2g)", sqrt(sf), ef);
	ok(em < 1e-5 * sqrt(sm), "free model: residual moment about the origin = dH/dt (|dH/dt| %.4g N m, error %.2g)", sqrt(sm), em);
	tx = msk_model_coord(m, "pelvis_tx");
	ok(fabs(tau[tx] - root[0]) < 1e-9 * (1 + fabs(root[0])) && fabs(tau[tx + 1] - root[1]) < 1e-9 * (1 + fabs(root[1])) &&
	   fabs(tau[tx + 2] - root[2]) < 1e-9 * (1 + fabs(root[2])),
	   "pelvis_tx/ty/tz_force are the residual force's ground components");
	/* with gravity: the residual force grows by -M g */
	{
		double r2[6], M = msk_model_total_mass(m);
		m->gravity[1] = -G;
		msk_invdyn_solve(m, q, qd, qdd, 0, NULL, tau, r2);
		near(r2[1] - root[1], M * G, 1e-9 * M * G, "gravity adds M g = %.4g N to the vertical residual", M * G);
	}
	free(q); free(qd); free(qdd); free(tau);
	msk_model_free(m);
	msk_model_free(m0);
}

static void test_filter_spline(void)
{
	enum { N = 600 };
	double x[N], y[N], dt = 1.0 / 60, fc = 6, amp = 0, amp2 = 0, e = 0, e1 = 0, e2 = 0;
	int i, rc;
	msk_invdyn_spline *sp = NULL;
	for (i = 0; i < N; i++) x[i] = cos(2 * M_PI_ * fc * i * dt);   /* a sample on each crest */
	msk_invdyn_lowpass(dt, fc, N, x, y, NULL);
	for (i = N / 4; i < 3 * N / 4; i++) if (fabs(y[i]) > amp) amp = fabs(y[i]);
	near(amp, 0.5, 2e-3, "low-pass: a sine at the cut-off leaves at half amplitude (3rd-order Butterworth, forward and backward)");
	for (i = 0; i < N; i++) x[i] = sin(2 * M_PI_ * 0.6 * i * dt);
	msk_invdyn_lowpass(dt, fc, N, x, y, NULL);
	for (i = N / 4; i < 3 * N / 4; i++) if (fabs(y[i] - x[i]) > amp2) amp2 = fabs(y[i] - x[i]);
	ok(amp2 < 1e-4, "low-pass: a sine at fc/10 passes with no phase lag (max deviation %.2g)", amp2);
	ok(msk_invdyn_lowpass(dt, 30, N, x, y, NULL) == MSK_ERANGE && msk_invdyn_lowpass(dt, 31, N, x, y, NULL) == MSK_ERANGE,
	   "low-pass: a cut-off at or above Nyquist (30 Hz at 60 Hz) is refused");
	/* quintic spline: a quadratic exactly, a sine's derivatives inside */
	for (i = 0; i < 50; i++) { x[i] = 0.1 * i + 0.01 * sin(i); y[i] = 2 - 3 * x[i] + 0.7 * x[i] * x[i]; }
	rc = msk_invdyn_spline_new(50, x, y, &sp);
	ok(rc == 0, "quintic spline builds");
	for (i = 0; sp && i < 200; i++) {
		double u = -0.05 + 0.025 * i, d1, d2, v = msk_invdyn_spline_eval(sp, u, &d1, &d2);
		if (fabs(v - (2 - 3 * u + 0.7 * u * u)) > e) e = fabs(v - (2 - 3 * u + 0.7 * u * u));
		if (fabs(d1 - (-3 + 1.4 * u)) > e1) e1 = fabs(d1 - (-3 + 1.4 * u));
		if (fabs(d2 - 1.4) > e2) e2 = fabs(d2 - 1.4);
	}
	ok(e < 1e-11 && e1 < 1e-10 && e2 < 1e-9, "quintic spline reproduces a quadratic (uneven knots): %.2g, %.2g, %.2g", e, e1, e2);
	msk_invdyn_spline_free(sp);
	for (i = 0; i < 120; i++) { x[i] = i * dt; y[i] = sin(2 * M_PI_ * 1.5 * x[i]); }
	msk_invdyn_spline_new(120, x, y, &sp);
	e1 = e2 = 0;
	for (i = 30; sp && i < 90; i++) {
		double u = x[i] + 0.3 * dt, d1, d2, w = 2 * M_PI_ * 1.5;
		msk_invdyn_spline_eval(sp, u, &d1, &d2);
		if (fabs(d1 - w * cos(w * u)) / w > e1) e1 = fabs(d1 - w * cos(w * u)) / w;
		if (fabs(d2 + w * w * sin(w * u)) / (w * w) > e2) e2 = fabs(d2 + w * w * sin(w * u)) / (w * w);
	}
	ok(e1 < 1e-6 && e2 < 1e-5, "quintic spline of a 1.5 Hz sine at 60 Hz: relative errors of the derivatives inside %.2g, %.2g", e1, e2);
	{
		double dl, dr, sl, sr, k = x[60];
		msk_invdyn_spline_eval(sp, k - 1e-9, &dl, &sl);
		msk_invdyn_spline_eval(sp, k + 1e-9, &dr, &sr);
		ok(fabs(dl - dr) < 1e-6 && fabs(sl - sr) < 1e-5, "quintic spline is smooth across a knot");
	}
	msk_invdyn_spline_free(sp);
}

static const char *write_file(const char *name, const char *text)
{
	static char path[256];
	FILE *fp;
	snprintf(path, sizeof path, "/tmp/test_invdyn_%ld_%s", (long)getpid(), name);
	fp = fopen(path, "w");
	if (fp) { fputs(text, fp); fclose(fp); }
	return path;
}

static void test_motion(void)
{
	msk_model *m = NULL;
	msk_motion *mo = NULL;
	msk_msgs w = { 0, 0, NULL };
	msk_err err;
	char buf[8192], path[256];
	int hf, kn, pat, mu, rc, n;
	double patw[1];
	if (msk_model_open("default", &m, &err)) { ok(0, "default model: %s", err.msg); return; }
	hf = msk_model_coord(m, "hip_flexion_r"); kn = msk_model_coord(m, "knee_angle_r");
	pat = msk_model_coord(m, "patellofemoral_r_tx"); mu = 0;
	/* an OpenSim 4 states file, as Moco and the 4.x tools write it */
	n = snprintf(buf, sizeof buf, "states\nversion=1\nnRows=3\nnColumns=6\ninDegrees=no\nendheader\n"
	             "time\t/jointset/hip_r/hip_flexion_r/value\t/jointset/hip_r/hip_flexion_r/speed\t"
	             "/jointset/walker_knee_r/knee_angle_r/value\t/forceset/%s/activation\t/forceset/%s/fiber_length\n",
	             m->mus[mu].name, m->mus[mu].name);
	n += snprintf(buf + n, sizeof buf - n, "0\t0.5\t1.5\t0.3\t0.2\t0.1\n0.01\t0.515\t1.4\t0.31\t0.25\t0.1\n0.02\t0.529\t1.3\t0.32\t0.3\t0.1\n");
	snprintf(path, sizeof path, "%s", write_file("states.sto", buf));
	rc = msk_motion_read(path, m, 0, &mo, &w, &err);
	ok(rc == 0, "OpenSim 4 states file maps (%s)", rc ? err.msg : "ok");
	if (mo) {
		near(mo->q[1 * m->ncoord + hf], 0.515, 1e-15, "state path .../hip_flexion_r/value in radians (inDegrees=no)");
		ok(mo->qd && fabs(mo->qd[2 * m->ncoord + hf] - 1.3) < 1e-15, ".../speed read as the coordinate's speed");
		near(mo->act[1 * m->nmus + mu], 0.25, 1e-15, "/forceset/<muscle>/activation read");
		patw[0] = msk_fn_eval(&m->coord[pat].couple, 0.31, NULL, NULL);
		near(mo->q[1 * m->ncoord + pat], patw[0], 1e-15, "the patella coupled to knee_angle_r set from it");
		ok(mo->lm && mo->lcol[mu] == 5 && fabs(mo->lm[1 * m->nmus + mu] - 0.1) < 1e-15, "/forceset/<muscle>/fiber_length read (m)");
		ok(w.n == 0, "nothing unmapped: %s", w.n ? w.line[0] : "(none)");
	}
	msk_motion_free(mo); mo = NULL; msk_msgs_clear(&w);
	rc = msk_motion_read(path, m, MSK_MOTION_ALL, &mo, NULL, &err);
	ok(rc == MSK_ENOTFOUND && strstr(err.msg, "missing coordinate") && err.line == 7,
	   "MSK_MOTION_ALL: a free coordinate without a column is an error at the header line: %s:%ld: %s", err.file, err.line, err.msg);
	/* OpenSim 3 .mot in degrees, plain names */
	snprintf(path, sizeof path, "%s", write_file("m.mot", "Coordinates\nversion=1\nnRows=2\nnColumns=3\ninDegrees=yes\nendheader\ntime\thip_flexion_r\tknee_angle_r\n0\t30\t10\n0.1\t31\t12\n"));
	rc = msk_motion_read(path, m, 0, &mo, NULL, &err);
	ok(rc == 0 && fabs(mo->q[m->ncoord + hf] - 31 * DEG) < 1e-15 && !mo->qd, ".mot inDegrees=yes: degrees to radians, no speeds");
	msk_motion_free(mo); mo = NULL;
	/* TSV with units */
	snprintf(path, sizeof path, "%s", write_file("m.tsv", "# time[s]\thip_flexion_r[rad]\tknee_angle_r[deg]\thip_flexion_r.speed[deg/s]\n0\t0.2\t10\t57\n"));
	rc = msk_motion_read(path, m, 0, &mo, NULL, &err);
	ok(rc == 0 && fabs(mo->q[hf] - 0.2) < 1e-15 && fabs(mo->q[kn] - 10 * DEG) < 1e-15 && fabs(mo->qd[hf] - 57 * DEG) < 1e-15,
	   "TSV: units from the brackets (rad, deg, deg/s)");
	msk_motion_free(mo); mo = NULL;
	/* bad input */
	snprintf(path, sizeof path, "%s", write_file("nan.tsv", "# time[s]\thip_flexion_r[deg]\n0\t1\n0.1\tNaN\n"));
	rc = msk_motion_read(path, m, 0, &mo, NULL, &err);
	ok(rc < 0 && err.line == 3 && err.col == 2, "NaN: refused at file:line:col (%s:%ld:%d: %s)", err.file, err.line, err.col, err.msg);
	snprintf(path, sizeof path, "%s", write_file("nou.tsv", "# time[s]\thip_flexion_r\n0\t1\n"));
	rc = msk_motion_read(path, m, 0, &mo, NULL, &err);
	ok(rc < 0 && strstr(err.msg, "no unit"), "a rotation with no unit and no inDegrees: %s", err.msg);
	snprintf(path, sizeof path, "%s", write_file("bu.tsv", "# time[s]\thip_flexion_r[m]\n0\t1\n"));
	rc = msk_motion_read(path, m, 0, &mo, NULL, &err);
	ok(rc < 0 && strstr(err.msg, "unit 'm'"), "a rotation in metres: %s", err.msg);
	snprintf(path, sizeof path, "%s", write_file("t.tsv", "# time[s]\thip_flexion_r[deg]\n0\t1\n0\t2\n"));
	rc = msk_motion_read(path, m, 0, &mo, NULL, &err);
	ok(rc < 0 && err.line == 3 && strstr(err.msg, "does not increase"), "time that does not increase: %s", err.msg);
	unlink(write_file("states.sto", "")); unlink(write_file("m.mot", "")); unlink(write_file("m.tsv", ""));
	unlink(write_file("nan.tsv", "")); unlink(write_file("nou.tsv", "")); unlink(write_file("bu.tsv", "")); unlink(write_file("t.tsv", ""));
	msk_model_free(m);
}


/* Cholesky solve of the n x n SPD system A x = b (A overwritten) */
static int chol_solve(int n, double *A, double *b)
{
	int i, j, k;
	for (j = 0; j < n; j++) {
		double d = A[j * n + j];
		for (k = 0; k < j; k++) d -= A[j * n + k] * A[j * n + k];
		if (!(d > 0)) return -1;
		A[j * n + j] = sqrt(d);
		for (i = j + 1; i < n; i++) {
			double v = A[i * n + j];
			for (k = 0; k < j; k++) v -= A[i * n + k] * A[j * n + k];
			A[i * n + j] = v / A[j * n + j];
		}
	}
	for (i = 0; i < n; i++) { double v = b[i]; for (k = 0; k < i; k++) v -= A[i * n + k] * b[k]; b[i] = v / A[i * n + i]; }
	for (i = n - 1; i >= 0; i--) { double v = b[i]; for (k = i + 1; k < n; k++) v -= A[k * n + i] * b[k]; b[i] = v / A[i * n + i]; }
	return 0;
}

struct fwd { const msk_model *m; int nf, *fi; msk_fn *tf; double *M, *A, *bias, *z, *qfull, *qdfull; };

/* qdd of the free coordinates at (q, qd) under the torques at t: M qdd = tau - bias */
static int accel(struct fwd *F, double t, const double *q, const double *qd, double *qdd)
{
	const msk_model *m = F->m;
	int n = m->ncoord, i, j;
	msk_model_default_q(m, F->qfull);
	memset(F->qdfull, 0, n * sizeof *F->qdfull);
	for (i = 0; i < F->nf; i++) { F->qfull[F->fi[i]] = q[i]; F->qdfull[F->fi[i]] = qd[i]; }
	msk_model_couple(m, F->qfull);
	if (msk_invdyn_mass(m, F->qfull, F->M) || msk_invdyn_solve(m, F->qfull, F->qdfull, F->z, 0, NULL, F->bias, NULL)) return -1;
	for (i = 0; i < F->nf; i++) {
		for (j = 0; j < F->nf; j++) F->A[i * F->nf + j] = F->M[F->fi[i] * n + F->fi[j]];
		qdd[i] = msk_fn_eval(&F->tf[i], t, NULL, NULL) - F->bias[F->fi[i]];
	}
	return chol_solve(F->nf, F->A, qdd);
}

/* the round trip invdyn -> forward dynamics: the torques inverse dynamics
 * computes from a motion, interpolated between its samples and integrated
 * (RK4 on this module's own mass matrix and bias forces, the default model
 * with its coupled knee and patella, pelvis fixed), give the motion back.
 * The same dynamics both ways: this checks the sampling, splining and
 * coupling of the pipeline, not the equations of motion (the closed-form
 * tests do); the round trip through msk_sim waits for its torque input. */
static void test_round_trip(void)
{
	msk_model *m = NULL;
	msk_motion *mo;
	msk_invdyn_res *r = NULL;
	msk_invdyn_opts io;
	msk_err err;
	struct fwd F;
	int n, nf = 0, c, i, k, rc;
	long f, N = 121;
	double h = 0.002, t, *q, *qd, *k1, *k2, *k3, *k4, *qt, *qdt, worst = 0, tw = 0;
	if (msk_model_open("default", &m, &err)) { ok(0, "default model: %s", err.msg); return; }
	n = m->ncoord;
	mo = calloc(1, sizeof *mo);
	mo->n = N; mo->ncoord = n; mo->nmus = m->nmus;
	mo->t = malloc(N * sizeof *mo->t); mo->q = malloc(N * n * sizeof *mo->q); mo->line = calloc(N, sizeof *mo->line);
	mo->col = malloc(n * sizeof *mo->col); mo->scol = malloc(n * sizeof *mo->scol); mo->acol = calloc(m->nmus + 1, sizeof *mo->acol);
	snprintf(mo->file, sizeof mo->file, "synthetic");
	for (c = 0; c < n; c++) { mo->col[c] = c; mo->scol[c] = -1; }
	for (f = 0; f < N; f++) {
		double *qq = mo->q + f * n;
		mo->t[f] = 0.01 * f;
		msk_model_default_q(m, qq);
		for (c = 0; c < n; c++) {
			const char *nm = m->coord[c].name;
			double w = 2 * M_PI_ * (0.8 + 0.15 * (c % 5)), A = 0.25;
			if (m->coord[c].indep >= 0 || m->coord[c].locked) continue;
			if (strstr(nm, "knee")) qq[c] = 0.7 + 0.5 * sin(w * mo->t[f]);
			else qq[c] = A * sin(w * mo->t[f] + 0.4 * c);
		}
		msk_model_couple(m, qq);
	}
	msk_invdyn_opts_default(&io);
	io.fc = -1;
	rc = msk_invdyn_run(m, mo, NULL, &io, &r, &err);
	ok(rc == 0, "inverse dynamics of a synthetic motion on the default model (pelvis fixed)");
	if (rc) { msk_motion_free(mo); msk_model_free(m); return; }
	memset(&F, 0, sizeof F);
	F.m = m;
	F.fi = malloc(n * sizeof *F.fi);
	for (c = 0; c < n; c++) if (m->coord[c].indep < 0 && !m->coord[c].locked) F.fi[nf++] = c;
	F.nf = nf;
	F.tf = calloc(nf, sizeof *F.tf);
	{
		double *y = malloc(N * sizeof *y);
		for (i = 0; i < nf; i++) { for (f = 0; f < N; f++) y[f] = r->tau[f * n + F.fi[i]]; msk_fn_set(&F.tf[i], MSK_FN_SPLINE, (int)N, r->t, y); }
		free(y);
	}
	F.M = malloc(n * n * sizeof *F.M); F.A = malloc(nf * nf * sizeof *F.A); F.bias = malloc(n * sizeof *F.bias);
	F.z = calloc(n, sizeof *F.z); F.qfull = malloc(n * sizeof *F.qfull); F.qdfull = malloc(n * sizeof *F.qdfull);
	q = malloc(nf * sizeof *q); qd = malloc(nf * sizeof *qd); qt = malloc(nf * sizeof *qt); qdt = malloc(nf * sizeof *qdt);
	k1 = malloc(4 * 2 * nf * sizeof *k1); k2 = k1 + 2 * nf; k3 = k2 + 2 * nf; k4 = k3 + 2 * nf;
	for (i = 0; i < nf; i++) { q[i] = r->q[F.fi[i]]; qd[i] = r->qd[F.fi[i]]; }
	{
		/* M symmetric, and tau(q, qd, qdd) = M qdd + tau(q, qd, 0) */
		double asym = 0, lin = 0, *ta = malloc(n * sizeof *ta), *tb = malloc(n * sizeof *tb);
		int j;
		msk_invdyn_mass(m, r->q, F.M);
		for (i = 0; i < n; i++) for (j = 0; j < n; j++) if (fabs(F.M[i * n + j] - F.M[j * n + i]) > asym) asym = fabs(F.M[i * n + j] - F.M[j * n + i]);
		msk_invdyn_solve(m, r->q, r->qd, r->qdd, 0, NULL, ta, NULL);
		msk_invdyn_solve(m, r->q, r->qd, F.z, 0, NULL, tb, NULL);
		for (i = 0; i < n; i++) {
			double v = tb[i];
			for (j = 0; j < n; j++) v += F.M[i * n + j] * r->qdd[j];
			if (m->coord[i].indep < 0 && fabs(v - ta[i]) > lin) lin = fabs(v - ta[i]);
		}
		ok(asym < 1e-12 && lin < 1e-10, "mass matrix symmetric (%.2g) and tau = M qdd + tau(qdd = 0) (%.2g N m)", asym, lin);
		free(ta); free(tb);
	}
	/* RK4 from t = 0 to 1 s; compare at every 10 ms sample */
	for (k = 0, t = 0; k < 500 && rc == 0; k++) {
		double *K[4] = { k1, k2, k3, k4 }, cf[4] = { 0, 0.5, 0.5, 1 };
		int s2;
		for (s2 = 0; s2 < 4 && rc == 0; s2++) {
			for (i = 0; i < nf; i++) {
				qt[i] = q[i] + (s2 ? cf[s2] * h * K[s2 - 1][i] : 0);
				qdt[i] = qd[i] + (s2 ? cf[s2] * h * K[s2 - 1][nf + i] : 0);
			}
			for (i = 0; i < nf; i++) K[s2][i] = qdt[i];
			rc = accel(&F, t + cf[s2] * h, qt, qdt, K[s2] + nf);
		}
		for (i = 0; i < 2 * nf; i++) {
			double d = h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
			if (i < nf) q[i] += d; else qd[i - nf] += d;
		}
		t = (k + 1) * h;
		if ((k + 1) % 5 == 0) {
			long fr = (k + 1) / 5;
			for (i = 0; i < nf; i++) {
				double e = fabs(q[i] - r->q[fr * n + F.fi[i]]);
				if (e > worst) { worst = e; tw = t; }
			}
		}
	}
	ok(rc == 0 && worst < 0.5 * DEG, "round trip invdyn -> forward dynamics (RK4, 2 ms, torques splined between the 10 ms samples): "
	   "%d coordinates within %.3g deg of the motion over 1 s (worst at %.2f s; bound 0.5 deg)", nf, worst / DEG, tw);
	for (i = 0; i < nf; i++) msk_fn_clear(&F.tf[i]);
	free(F.tf); free(F.fi); free(F.M); free(F.A); free(F.bias); free(F.z); free(F.qfull); free(F.qdfull);
	free(q); free(qd); free(qt); free(qdt); free(k1);
	msk_invdyn_res_free(r);
	msk_motion_free(mo);
	msk_model_free(m);
}

int main(void)
{
	test_pendulum();
	test_double_pendulum();
	test_coupled();
	test_free_momentum();
	test_filter_spline();
	test_motion();
	test_round_trip();
	return tap_done();
}
