/* SPDX-License-Identifier: BSD-2-Clause */
/* test_contact.c -- the smooth sphere/half-space contact (lib/contact.c)
 * against an independent writing of OpenSim's formula, the Hunt-Crossley
 * restitution closed form, Coulomb sliding, the sphere-box geometry of ODE's
 * collision against closed forms, the centre of pressure, and the scene
 * table's errors. */
#include "msk.h"
#include "msk_sim.h"
#include "msk_surrogate.h"
#include "tap.h"

#include <stdlib.h>
#include <unistd.h>

#define PI 3.14159265358979323846
#define G 9.80665

/* Falisse et al. 2019 (PredSim.cpp): E 1e6, c 2, mu 0.8 0.8, mu_v 0.5, vt 0.2 */
static void falisse(msk_contact_par *p)
{
	msk_contact_par_default(p);
	p->stiffness = 1e6; p->dissipation = 2; p->mu_s = 0.8; p->mu_d = 0.8; p->mu_v = 0.5; p->vt = 0.2;
}

/* the same law written differently: (4/3) k sqrt(R k) = (sqrt 2 / 3) E sqrt R */
static double normal_ref(double E, double c, double R, double d, double vn)
{
	double fh = sqrt(2.0) / 3 * E * sqrt(R) * pow(d * d + 1e-5, 0.75);
	double s1 = 1 / (1 + exp(-2 * 300 * d));                  /* (1 + tanh x) / 2 = logistic(2x) */
	double s2 = 1 / (1 + exp(-2 * 50 * (vn + 2 / (3 * c))));
	return fh * s1 * (1 + 1.5 * c * vn) * s2;
}

/* 1-D impact of a mass m on the surface (no gravity), RK4 with step dt:
 * the speed after the contact over the speed before it */
static double restitution(const msk_contact_par *p, double r, double m, double v0)
{
	double y = 0.03, v = -v0, dt = 1e-6, n[3] = { 0, 1, 0 };
	long i;
	for (i = 0; i < 20000000 && !(v > 0 && y > 0.03); i++) {
		double k1y, k1v, k2y, k2v, k3y, k3v, k4y, k4v, f[3], vv[3] = { 0, 0, 0 };
#define ACC(yy, vy) (vv[1] = (vy), msk_contact_force(p, r, -(yy), n, vv, f), f[1] / m)
		k1y = v;                 k1v = ACC(y, v);
		k2y = v + 0.5 * dt * k1v; k2v = ACC(y + 0.5 * dt * k1y, v + 0.5 * dt * k1v);
		k3y = v + 0.5 * dt * k2v; k3v = ACC(y + 0.5 * dt * k2y, v + 0.5 * dt * k2v);
		k4y = v + dt * k3v;       k4v = ACC(y + dt * k3y, v + dt * k3v);
#undef ACC
		y += dt / 6 * (k1y + 2 * k2y + 2 * k3y + k4y);
		v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
	}
	return v / v0;
}

/* Hunt-Crossley F = K d^n (1 + a dd): m dd ddd / (1 + a dd) = -K d^n dd over a
 * loop that starts and ends at d = 0 (any g(d) in place of K d^n) integrates to a (ve - v0) =
 * ln((1 + a ve) / (1 + a v0)) (v0 > 0 in, ve = -e v0 out): independent of K,
 * n and m.  Bisection for e in (0, 1 / (a v0)) (or (0, 1)). */
static double restitution_hc(double c, double v0)
{
	double a = 1.5 * c, lo = 1e-12, hi = 1, k;
	if (1 / (a * v0) < hi) hi = 1 / (a * v0) - 1e-15;
	for (k = 0; k < 200; k++) {
		double e = 0.5 * (lo + hi), g = a * (-e * v0 - v0) - log((1 - a * e * v0) / (1 + a * v0));
		/* g < 0 below the root (g(0+) = ln(1 + a v0) - a v0), +inf at the top */
		if (g < 0) lo = e; else hi = e;
	}
	return 0.5 * (lo + hi);
}


/* a point mass with a sphere of radius r hitting the edge line x = 0, y = 0
 * (along z), no friction: RK4 with step dt from (x, y, vx, vy) for time T,
 * gravity -G in y; the normal from the edge to the centre, the indentation
 * r - distance (the edge's exact geometry, independent of ODE's collider) */
static void edge_ref(const msk_contact_par *p, double r, double M, double *st, double T)
{
	double dt = 1e-6;
	long i, n = (long)(T / dt + 0.5);
	for (i = 0; i < n; i++) {
		double k[4][4], y[4];
		int a, b;
		for (a = 0; a < 4; a++) {
			static const double w[4] = { 0, 0.5, 0.5, 1 };
			double f[3], nn[3], v[3], dist;
			for (b = 0; b < 4; b++) y[b] = st[b] + (a ? w[a] * dt * k[a - 1][b] : 0);
			dist = sqrt(y[0] * y[0] + y[1] * y[1]);
			nn[0] = y[0] / dist; nn[1] = y[1] / dist; nn[2] = 0;
			v[0] = y[2]; v[1] = y[3]; v[2] = 0;
			if (r - dist > -MSK_CONTACT_MARGIN) msk_contact_force(p, r, r - dist, nn, v, f);
			else f[0] = f[1] = 0;
			k[a][0] = y[2]; k[a][1] = y[3]; k[a][2] = f[0] / M; k[a][3] = f[1] / M - G;
		}
		for (b = 0; b < 4; b++) st[b] += dt / 6 * (k[0][b] + 2 * k[1][b] + 2 * k[2][b] + k[3][b]);
	}
}

/* ---- simulations: blocks on contact spheres (msk_sim with a scene) ---- */

static void taxis_c(msk_taxis *a, double x, double y, double z)
{
	a->axis[0] = x; a->axis[1] = y; a->axis[2] = z;
	a->coord = -1;
	msk_fn_set(&a->fn, MSK_FN_CONST, 1, NULL, (double[]){ 0 });
}

/* a rigid block (mass M, centre of mass at its origin, isotropic inertia I)
 * welded to ground at (0, H, 0) turned by rz about z (free with free_pelvis),
 * with n spheres of radius r at loc[i] (block frame), parameters p */
static msk_model *block(double M, double I, double H, double rz, int n, const double (*loc)[3], double r, const msk_contact_par *p)
{
	msk_model *m = msk_model_new();
	msk_body b;
	msk_joint j;
	int bi, k;
	memset(&b, 0, sizeof b);
	snprintf(b.name, sizeof b.name, "block");
	b.mass = M; b.inertia[0] = b.inertia[1] = b.inertia[2] = I; b.joint = -1;
	bi = msk_model_add_body(m, &b);
	memset(&j, 0, sizeof j);
	snprintf(j.name, sizeof j.name, "ground_block");
	snprintf(j.kind, sizeof j.kind, "weld");
	j.parent = 0; j.child = bi;
	j.p_loc[1] = H; j.p_ori[2] = rz;
	taxis_c(&j.ax[0], 1, 0, 0); taxis_c(&j.ax[1], 0, 1, 0); taxis_c(&j.ax[2], 0, 0, 1);
	taxis_c(&j.ax[3], 1, 0, 0); taxis_c(&j.ax[4], 0, 1, 0); taxis_c(&j.ax[5], 0, 0, 1);
	msk_model_add_joint(m, &j);
	for (k = 0; k < 6; k++) msk_fn_clear(&j.ax[k].fn);
	for (k = 0; k < n; k++) {
		msk_csphere sp;
		memset(&sp, 0, sizeof sp);
		snprintf(sp.name, sizeof sp.name, "s%d", k + 1);
		sp.body = bi;
		memcpy(sp.loc, loc[k], sizeof sp.loc);
		sp.r = r;
		sp.par = *p;
		msk_model_add_sphere(m, &sp);
	}
	return m;
}

/* static indentation of a sphere carrying F: the force law at rest inverted
 * by bisection (cf shifts it by ~cf / 2d from the plain Hertz d) */
static double hertz_depth(const msk_contact_par *p, double r, double F)
{
	double lo = -0.01, hi = 0.1, n[3] = { 0, 1, 0 }, v[3] = { 0, 0, 0 }, f[3];
	int k;
	for (k = 0; k < 100; k++) {
		double d = 0.5 * (lo + hi);
		if (msk_contact_force(p, r, d, n, v, f) < F) lo = d; else hi = d;
	}
	return 0.5 * (lo + hi);
}

static double block_x(const msk_sim *s) { msk_pose X; msk_sim_body_pose(s, 1, &X); return X.p[0]; }

static void sim_tests(void)
{
	msk_contact_par p;
	msk_err e;
	double R = 0.032;
	falisse(&p);
	/* S1. a block on four spheres dropped 1 cm settles; the spheres carry its weight */
	{
		double loc[4][3] = { { -0.1, -0.45, -0.1 }, { 0.1, -0.45, -0.1 }, { -0.1, -0.45, 0.1 }, { 0.1, -0.45, 0.1 } };
		msk_model *m = block(68, 5, 0.45 + R + 0.01, 0, 4, (const double (*)[3])loc, R, &p);
		msk_scene *sc = msk_scene_new();
		msk_sim_opts o;
		msk_sim *s = NULL;
		double fy = 0, F[3], P[3], T, x[3], f[3], fn, y;
		int k, rc;
		msk_sim_opts_default(&o);
		o.free_pelvis = 1; o.scene = sc;
		rc = msk_sim_new(m, &o, &s, &e);
		ok(rc == 0 && msk_sim_nsphere(s) == 4, "block: a simulation with 4 contact spheres");
		if (rc) return;
		for (k = 0; k < 1500 && !rc; k++) rc = msk_sim_step(s, &e);
		for (k = 0; k < 4; k++) { msk_sim_sphere(s, k, x, f, &fn); fy += f[1]; }
		near(fy, 68 * G, 1e-4 * 68 * G, "block after 1.5 s: the spheres carry its weight (%.3f N)", 68 * G);
		{
			msk_pose X;
			msk_sim_body_pose(s, 1, &X);
			y = X.p[1];
		}
		near(y, 0.45 + R - hertz_depth(&p, R, 68 * G / 4), 2e-5, "block rests at the static Hertz indentation (%.2f mm)", 1e3 * hertz_depth(&p, R, 68 * G / 4));
		/* msk_sim_grf: no side suffix here, so nothing is grouped */
		ok(msk_sim_grf(s, 'r', F, P, &T) == 0, "no '_r' bodies: no right foot");
		msk_sim_free(s);
		/* below the floor at the start: refused */
		{
			double o0[3] = { 0, 0.03, 0 };
			msk_scene_set_floor(sc, o0, 0, 0);
			rc = msk_sim_new(m, &o, &s, &e);
			ok(rc == MSK_ERANGE && strstr(e.msg, "below the floor"), "a sphere starting below the floor: %s", e.msg);
		}
		msk_scene_free(sc);
		msk_model_free(m);
	}
	/* S1b. the spheres' forces are what moves the block: a block landing
	 * tumbling (isotropic inertia, so no gyroscopic torque) on four
	 * spheres, every step of the impact: M dv/h = M g + sum f and
	 * I dw/h = sum (x - c) x f, the forces as msk_sim_sphere reports them.
	 * The contacts of one body enter ODE's step as a few rows and a step
	 * inertia that carry the same linear system as their per-sphere law
	 * (lib/sim_contact.c, body_rows); this checks that what the law gives
	 * per sphere is what ODE applied (to rounding) */
	{
		double loc[4][3] = { { -0.1, -0.45, -0.1 }, { 0.1, -0.45, -0.1 }, { -0.1, -0.45, 0.1 }, { 0.1, -0.45, 0.1 } };
		double v0[6] = { 1, 2, 0.5, 0.3, 0, 0 }, M = 68, I = 5, h = 0.001, fmax = 0, tmax = 0, ef = 0, et = 0;
		msk_model *m = block(M, I, 0.45 + R + 0.01, 0, 4, (const double (*)[3])loc, R, &p);
		msk_scene *sc = msk_scene_new();
		msk_sim_opts o;
		msk_sim *s = NULL;
		int k, rc, i, j;
		msk_sim_opts_default(&o);
		o.free_pelvis = 1; o.scene = sc; o.root_v0 = v0; o.step = h;
		rc = msk_sim_new(m, &o, &s, &e);
		if (rc) { ok(0, "tumbling block: %s", e.msg); return; }
		for (k = 0; k < 200 && !rc; k++) {
			msk_pose X;
			double va[3], wa[3], vb[3], wb[3], F[3] = { 0, 0, 0 }, T[3] = { 0, 0, 0 }, df, dt;
			msk_sim_body_pose(s, 1, &X);
			msk_sim_body_vel(s, 1, X.p, va, wa);
			rc = msk_sim_step(s, &e);
			if (k < 2) continue;      /* the leapfrog start resets the first step's state */
			/* the centre's velocity after the step */
			{
				msk_pose X1;
				msk_sim_body_pose(s, 1, &X1);
				msk_sim_body_vel(s, 1, X1.p, vb, wb);
			}
			for (i = 0; i < 4; i++) {
				double x[3], f[3], fn, r[3], t[3];
				msk_sim_sphere(s, i, x, f, &fn);
				for (j = 0; j < 3; j++) { F[j] += f[j]; r[j] = x[j] - X.p[j]; }
				msk_v3_cross(r, f, t);
				for (j = 0; j < 3; j++) T[j] += t[j];
			}
			df = 0; dt = 0;
			for (j = 0; j < 3; j++) {
				double a = M * (vb[j] - va[j]) / h - M * (j == 1 ? -G : 0) - F[j], b = I * (wb[j] - wa[j]) / h - T[j];
				df += a * a; dt += b * b;
			}
			if (sqrt(df) > ef) ef = sqrt(df);
			if (sqrt(dt) > et) et = sqrt(dt);
			if (msk_v3_norm(F) > fmax) fmax = msk_v3_norm(F);
			if (msk_v3_norm(T) > tmax) tmax = msk_v3_norm(T);
		}
		ok(rc == 0 && fmax > 500 && tmax > 10, "tumbling block: 200 steps, the landing (largest contact force %.0f N, torque %.1f N m)", fmax, tmax);
		ok(ef < 1e-9 * fmax, "tumbling block: M dv/h - M g = the spheres' force sum at every step (worst %.2g N)", ef);
		ok(et < 1e-9 * tmax, "tumbling block: I dw/h = the spheres' moment sum about the centre at every step (worst %.2g N m)", et);
		msk_sim_free(s);
		msk_scene_free(sc);
		msk_model_free(m);
	}
	/* S2. sliding at 1 m/s decelerates at mu g (mu_s = mu_d, no viscous friction,
	 * a transition velocity far below the speed) */
	{
		double loc[4][3] = { { -0.2, 0, -0.2 }, { 0.2, 0, -0.2 }, { -0.2, 0, 0.2 }, { 0.2, 0, 0.2 } };
		double v0[6] = { 0, 0, 0, 2, 0, 0 }, x1, x2, x3, x4, dt = 0.001, a;
		msk_contact_par q = p;
		msk_model *m;
		msk_scene *sc = msk_scene_new();
		msk_sim_opts o;
		msk_sim *s = NULL;
		int k, rc;
		q.mu_v = 0; q.vt = 0.01;
		m = block(20, 0.5, R - hertz_depth(&q, R, 20 * G / 4), 0, 4, (const double (*)[3])loc, R, &q);
		msk_sim_opts_default(&o);
		o.free_pelvis = 1; o.scene = sc; o.root_v0 = v0; o.step = dt;
		rc = msk_sim_new(m, &o, &s, &e);
		if (rc) { ok(0, "sliding block: %s", e.msg); return; }
		for (k = 0; k < 20 && !rc; k++) rc = msk_sim_step(s, &e);
		x1 = block_x(s); rc |= msk_sim_step(s, &e); x2 = block_x(s);
		for (k = 0; k < 179 && !rc; k++) rc = msk_sim_step(s, &e);
		x3 = block_x(s); rc |= msk_sim_step(s, &e); x4 = block_x(s);
		a = ((x4 - x3) - (x2 - x1)) / dt / (180 * dt);
		ok(rc == 0, "sliding block: 201 steps");
		near(-a, 0.8 * G, 0.001 * 0.8 * G, "sliding at 2 m/s: deceleration mu g = %.4f m/s^2 (0.02-0.2 s)", 0.8 * G);
		msk_sim_free(s);
		msk_scene_free(sc);
		msk_model_free(m);
	}
	/* S3. a foot-sized block on a slope: below tan(theta) = mu it sticks (the
	 * smooth law's creep: the steady slip speed vt tan(theta) / mu at which
	 * friction balances the slope), above it slides at g (sin - mu cos) */
	{
		double loc[4][3] = { { -0.1, 0, -0.04 }, { 0.1, 0, -0.04 }, { -0.1, 0, 0.04 }, { 0.1, 0, 0.04 } };
		static const double th[2] = { 30, 45 };
		int t;
		msk_contact_par q = p;
		q.mu_v = 0; q.vt = 0.01;
		for (t = 0; t < 2; t++) {
			double rz = th[t] * PI / 180, o0[3] = { 0, 0, 0 }, dt = 0.001, d = R - hertz_depth(&q, R, 1.2 * G * cos(rz) / 4);
			msk_model *m = block(1.2, 0.002, 0, rz, 4, (const double (*)[3])loc, R, &q);
			msk_scene *sc = msk_scene_new();
			msk_sim_opts o;
			msk_sim *s = NULL;
			msk_pose X;
			double p1[3], p2[3], p3[3], p4[3], v1, v2;
			int k, rc;
			/* the block's centre d above the slope (normal (-sin, cos)) */
			m->joint[0].p_loc[0] = -sin(rz) * d; m->joint[0].p_loc[1] = cos(rz) * d;
			msk_scene_set_floor(sc, o0, rz, 0);
			msk_sim_opts_default(&o);
			o.free_pelvis = 1; o.scene = sc; o.step = dt;
			rc = msk_sim_new(m, &o, &s, &e);
			if (rc) { ok(0, "slope: %s", e.msg); return; }
			for (k = 0; k < 300 && !rc; k++) rc = msk_sim_step(s, &e);
			msk_sim_body_pose(s, 1, &X); memcpy(p1, X.p, sizeof p1);
			rc |= msk_sim_step(s, &e);
			msk_sim_body_pose(s, 1, &X); memcpy(p2, X.p, sizeof p2);
			for (k = 0; k < 199 && !rc; k++) rc = msk_sim_step(s, &e);
			msk_sim_body_pose(s, 1, &X); memcpy(p3, X.p, sizeof p3);
			rc |= msk_sim_step(s, &e);
			msk_sim_body_pose(s, 1, &X); memcpy(p4, X.p, sizeof p4);
			/* speed along the slope, down-slope positive (the slope rises toward +x) */
			v1 = -((p2[0] - p1[0]) * cos(rz) + (p2[1] - p1[1]) * sin(rz)) / dt;
			v2 = -((p4[0] - p3[0]) * cos(rz) + (p4[1] - p3[1]) * sin(rz)) / dt;
			ok(rc == 0, "slope %.0f deg: 501 steps", th[t]);
			if (t == 0) {
				near(v2, 0.01 * tan(rz) / 0.8, 0.02 * 0.01 * tan(rz) / 0.8, "slope 30 deg < atan(mu) = 38.7: sticks (creep %.2f mm/s)", 10 * tan(rz) / 0.8);
				near(v2 - v1, 0, 0.01 * 0.01 * tan(rz) / 0.8, "slope 30 deg: steady (0.3 s to 0.5 s: a 45 deg slope gains 0.28 m/s)");
			} else {
				double a = (v2 - v1) / (200 * dt), want = G * (sin(rz) - 0.8 * cos(rz));
				near(a, want, 0.002 * want, "slope 45 deg > atan(mu): slides at g (sin - mu cos) = %.4f m/s^2", want);
			}
			msk_sim_free(s);
			msk_scene_free(sc);
			msk_model_free(m);
		}
	}
	/* S4. a ball dropped on a step's edge (a box through ODE's collision):
	 * without friction the impulse is along the normal from the edge to the
	 * centre at contact, here 30 deg from the vertical */
	{
		double loc[1][3] = { { 0, 0, 0 } }, bc[3] = { -0.5, -0.5, 0 }, bs[3] = { 1, 1, 1 }, o0[3] = { 0, -2, 0 };
		msk_contact_par q = p;
		msk_model *m;
		msk_scene *sc = msk_scene_new();
		msk_sim_opts o;
		msk_sim *s = NULL;
		double xa, xb, ya, yb, x0, y0, dt = 0.0002, ang, vx, vy;
		int k, rc;
		/* stiff (E 1e8) and slow (1 cm drop): the ball moves little
		 * around the edge during the contact */
		q.mu_s = q.mu_d = q.mu_v = 0;
		q.stiffness = 1e8;
		m = block(1, 4e-4, R * cos(30 * PI / 180) + 0.02, 0, 1, (const double (*)[3])loc, R, &q);
		m->joint[0].p_loc[0] = R * sin(30 * PI / 180);
		msk_scene_set_floor(sc, o0, 0, 0);
		msk_scene_add_box(sc, bc, bs, 0, 0);
		msk_sim_opts_default(&o);
		o.free_pelvis = 1; o.scene = sc; o.step = dt;
		rc = msk_sim_new(m, &o, &s, &e);
		if (rc) { ok(0, "ball: %s", e.msg); return; }
		/* fall to 2 cm above the contact height r cos 30, then through the impact */
		for (k = 0; k < 20000 && !rc; k++) {
			msk_pose X;
			msk_sim_body_pose(s, 1, &X);
			if (X.p[1] < R * cos(30 * PI / 180) + 0.01) break;
			rc = msk_sim_step(s, &e);
		}
		{ msk_pose X; msk_sim_body_pose(s, 1, &X); x0 = X.p[0]; y0 = X.p[1]; }
		rc |= msk_sim_step(s, &e);
		{ msk_pose X; msk_sim_body_pose(s, 1, &X); vx = (X.p[0] - x0) / dt; vy = (X.p[1] - y0) / dt; }
		for (k = 0; k < 400 && !rc; k++) rc = msk_sim_step(s, &e);       /* 80 ms: the contact is over */
		{ msk_pose X; msk_sim_body_pose(s, 1, &X); xa = X.p[0]; ya = X.p[1]; }
		rc |= msk_sim_step(s, &e);
		{ msk_pose X; msk_sim_body_pose(s, 1, &X); xb = X.p[0]; yb = X.p[1]; }
		/* velocity change over the impact, gravity's part taken out: about
		 * the normal at first touch, 30 deg from the vertical (more: the
		 * ball turns around the edge while it is in contact) */
		ang = atan2((xb - xa) / dt - vx, (yb - ya) / dt - vy + G * 401 * dt) * 180 / PI;
		ok(rc == 0, "ball on the edge: the run");
		ok(ang > 30 && ang < 34, "edge impulse about the contact normal at touch, 30 deg from vertical (%.3f)", ang);
		{
			/* the same impact integrated on the edge's exact geometry */
			double st[4] = { x0 + 0.5 * vx * dt, y0 + 0.5 * vy * dt, vx, vy };
			edge_ref(&q, R, 1, st, 401 * dt);
			near((xb - xa) / dt, st[2], 1e-4 * sqrt(vx * vx + vy * vy), "edge: rebound vx as the exact edge geometry gives (%.5f m/s)", st[2]);
			near((yb - ya) / dt, st[3], 1e-4 * sqrt(vx * vx + vy * vy), "edge: rebound vy as the exact edge geometry gives (%.5f m/s)", st[3]);
		}
		msk_sim_free(s);
		msk_scene_free(sc);
		msk_model_free(m);
	}
}

/* the default model standing: free pelvis, knees and ankles at 22 deg
 * (the statue's centre of mass over its spheres: at 0 deg it lies 1.2 cm
 * behind the ankles and the locked model tips backwards; man/simulate.1),
 * dropped 1 cm onto a level floor */
static double stand_pose(msk_model *m, double *q, msk_scene *sc)
{
	static const char *cn[] = { "knee_angle_r", "knee_angle_l", "ankle_angle_r", "ankle_angle_l" };
	msk_pose *P = calloc((size_t)m->nbody, sizeof *P);
	double low = 1e9, o0[3] = { 0, 0, 0 };
	int i;
	msk_model_default_q(m, q);
	for (i = 0; i < 4; i++) q[msk_model_coord(m, cn[i])] = 22 * PI / 180;
	msk_model_couple(m, q);
	msk_kin_poses(m, q, P);
	for (i = 0; i < m->nsphere; i++) {
		double x[3];
		msk_pose_apply(&P[m->sphere[i].body], m->sphere[i].loc, x);
		if (x[1] - m->sphere[i].r < low) low = x[1] - m->sphere[i].r;
	}
	o0[1] = low - 0.01;
	msk_scene_set_floor(sc, o0, 0, 0);
	free(P);
	return low;
}

/* root angles and position, and every free coordinate */
static int state_vec(const msk_model *m, const msk_sim *s, double *v)
{
	msk_pose X;
	double a[3];
	int c, n = 0;
	msk_sim_body_pose(s, 1, &X);
	msk_sim_angles_zxy(X.R, a);
	for (c = 0; c < 3; c++) v[n++] = a[c];
	for (c = 0; c < m->ncoord; c++) if (msk_sim_coord_free(s, c)) v[n++] = msk_sim_q(s)[c];
	return n;
}

/* the name of entry i of state_vec */
static const char *state_name(const msk_model *m, const msk_sim *s, int i)
{
	static const char *rn[3] = { "pelvis_tilt", "pelvis_list", "pelvis_rotation" };
	int c, n = 3;
	if (i < 3) return i >= 0 ? rn[i] : "-";
	for (c = 0; c < m->ncoord; c++) if (msk_sim_coord_free(s, c) && n++ == i) return m->coord[c].name;
	return "-";
}

/* stance convergence: the standing model, every joint free, muscles at a
 * constant 5 % (it sinks into a crouch on its feet), 0.5 s at the mode's
 * step h and h/4, compared at every coarse step: the pelvis angles and every
 * free coordinate within 0.5 deg */
static void stance_convergence(msk_model *m, const msk_surr *S)
{
	double H = S ? MSK_SIM_FAST_STEP : MSK_SIM_STEP, maxd = 0, tw = 0, *q0 = malloc(sizeof(double) * (size_t)m->ncoord);
	int r, i, k, worst = -1, rc = 0, nco = (int)floor(0.5 / H + 0.5), nv = 0;
	double *u = calloc((size_t)m->nmus, sizeof(double)), *va = malloc(sizeof(double) * (size_t)(m->ncoord + 3) * (size_t)(nco + 1));
	double v[512];
	const char *mode = S ? "fast mode" : "default mode", *wname = "-";
	msk_scene *sc = msk_scene_new();
	msk_err err;
	stand_pose(m, q0, sc);
	for (i = 0; i < m->nmus; i++) u[i] = 0.05;
	for (r = 0; r < 2 && !rc; r++) {
		msk_sim *s = NULL;
		msk_sim_opts o;
		double h = r ? H / 4 : H, fmin = 1e9;
		int per = r ? 4 : 1, n = nco * per;
		msk_sim_opts_default(&o);
		o.fast = S != NULL; o.surr = S; o.step = h;
		o.free_pelvis = 1; o.scene = sc; o.q0 = q0;
		if (msk_sim_new(m, &o, &s, &err) || msk_sim_start(s, u, &err)) { ok(0, "%s stance: %s", mode, err.msg); msk_sim_free(s); break; }
		for (k = 1; k <= n && !rc; k++) {
			msk_sim_set_excitation(s, u);
			rc = msk_sim_step(s, &err);
			if (rc || k % per) continue;
			nv = state_vec(m, s, v);
			if (k * h > 0.1) {
				double F[3], P[3], T, fy;
				msk_sim_grf(s, 'r', F, P, &T);
				fy = F[1];
				msk_sim_grf(s, 'l', F, P, &T);
				if (fy < fmin) fmin = fy;
				if (F[1] < fmin) fmin = F[1];
			}
			for (i = 0; i < nv; i++) {
				double d;
				if (r == 0) va[(size_t)(k / per) * (size_t)(m->ncoord + 3) + (size_t)i] = v[i];
				else if ((d = fabs(v[i] - va[(size_t)(k / per) * (size_t)(m->ncoord + 3) + (size_t)i])) > maxd) { maxd = d; worst = i; tw = k * h; }
			}
		}
		if (r == 1) wname = state_name(m, s, worst);
		ok(rc == 0 && fmin > 100, "%s stance, 0.5 s at h = %g ms: both feet on the floor after 0.1 s (smallest vertical force %.0f N)", mode, h * 1e3, fmin);
		msk_sim_free(s);
	}
	ok(maxd < 0.5 * PI / 180, "%s stance convergence: pelvis angles and every free coordinate at h = %g ms vs %g ms within 0.5 deg at every step over 0.5 s (largest %.3f deg, %s at %.3f s)",
	   mode, H * 1e3, H * 250, maxd * 180 / PI, wname, tw);
	msk_scene_free(sc);
	free(u); free(va); free(q0);
}

/* standing still: the locked model dropped 1 cm settles on its 12 spheres;
 * their vertical forces sum to body weight, the centre of pressure between
 * the feet */
static void standing(msk_model *m0)
{
	msk_model *m = NULL;
	msk_scene *sc = msk_scene_new();
	msk_sim_opts o;
	msk_sim *s = NULL;
	msk_err err;
	double *q0 = malloc(sizeof(double) * (size_t)m0->ncoord), W, F[3], P[3], T, Fl[3], Pl[3], Tl, fy = 0;
	int c, k, rc;
	/* a copy with every independent coordinate locked at the pose (simulate -K) */
	{
		char path[] = "/tmp/test_contact_mXXXXXX";
		int fd = mkstemp(path);
		FILE *fp = fd >= 0 ? fdopen(fd, "w+") : NULL;
		if (!fp || msk_model_write(m0, fp) || fseek(fp, 0, SEEK_SET) || msk_model_read(fp, path, &m, &err)) { ok(0, "model copy"); if (fp) fclose(fp); unlink(path); free(q0); msk_scene_free(sc); return; }
		fclose(fp);
		unlink(path);
	}
	stand_pose(m, q0, sc);
	for (c = 0; c < m->ncoord; c++) if (m->coord[c].indep < 0) { m->coord[c].locked = 1; m->coord[c].def = q0[c]; }
	W = msk_model_total_mass(m) * G;
	msk_sim_opts_default(&o);
	o.free_pelvis = 1; o.scene = sc; o.q0 = q0;
	rc = msk_sim_new(m, &o, &s, &err);
	ok(rc == 0 && msk_sim_nsphere(s) == 12, "standing: the default model with its 12 contact spheres (%s)", rc ? err.msg : "ok");
	if (rc) { msk_model_free(m); msk_scene_free(sc); free(q0); return; }
	for (k = 0; k < 3000 && !rc; k++) rc = msk_sim_step(s, &err);
	ok(rc == 0, "standing: 3 s");
	msk_sim_grf(s, 'r', F, P, &T);
	msk_sim_grf(s, 'l', Fl, Pl, &Tl);
	for (k = 0; k < 12; k++) { double x[3], f[3], fn; msk_sim_sphere(s, k, x, f, &fn); fy += f[1]; }
	near(F[1] + Fl[1], W, 0.005 * W, "standing: the feet carry body weight within 0.5 %% (%.2f N of %.2f N)", F[1] + Fl[1], W);
	near(fy, F[1] + Fl[1], 1e-9 * W, "standing: the feet's loads are the spheres' sum");
	near(F[1], Fl[1], 0.01 * W, "standing: half on each foot");
	{
		/* the whole centre of pressure: between the feet (z), under the centre of mass (x) */
		double pz = (P[2] * F[1] + Pl[2] * Fl[1]) / (F[1] + Fl[1]), px = (P[0] * F[1] + Pl[0] * Fl[1]) / (F[1] + Fl[1]);
		msk_pose X;
		ok(P[2] > 0.05 && Pl[2] < -0.05 && fabs(pz) < 1e-3, "standing: centre of pressure between the feet (right %.3f m, left %.3f m, both %.4f m)", P[2], Pl[2], pz);
		ok(px > -0.22 && px < 0.05, "standing: centre of pressure within the feet's length (%.3f m)", px);
		msk_sim_body_pose(s, 1, &X);
		(void)X;
	}
	msk_sim_free(s);
	msk_scene_free(sc);
	msk_model_free(m);
	free(q0);
}

int main(void)
{
	msk_contact_par p;
	double f[3], n[3] = { 0, 1, 0 }, R = 0.032;
	falisse(&p);

	/* 1. the force law against its independent writing */
	{
		static const double d[] = { -0.004, 0, 0.002, 0.008, 0.02 }, vn[] = { -0.3, 0, 0.1, 0.5 };
		double worst = 0;
		int i, j;
		for (i = 0; i < 5; i++)
			for (j = 0; j < 4; j++) {
				double v[3] = { 0, -vn[j], 0 }, fn = msk_contact_force(&p, R, d[i], n, v, f);
				double ref = normal_ref(1e6, 2, R, d[i], vn[j]);
				double e = fabs(fn - ref) / (fabs(ref) > 1e-3 ? fabs(ref) : 1e-3);
				if (e > worst) worst = e;
				if (fabs(f[1] - fn) > 1e-12 * (1 + fabs(fn)) || f[0] != 0 || f[2] != 0) worst = 1;
			}
		ok(worst < 1e-12, "normal force equals the independent formula on 20 (d, vn) pairs (worst rel %.2g)", worst);
		/* a hand value: d = 8 mm, at rest: sqrt2/3 1e6 sqrt(0.032) (6.4e-5 + 1e-5)^0.75 * (1+tanh 2.4)/2 */
		{
			double v[3] = { 0, 0, 0 }, fn = msk_contact_force(&p, R, 0.008, n, v, f);
			double want = sqrt(2.0) / 3 * 1e6 * sqrt(0.032) * pow(7.4e-5, 0.75) * 0.5 * (1 + tanh(2.4)) * 0.5 * (1 + tanh(50.0 / 3));
			near(fn, want, 1e-9 * want, "8 mm at rest: %.6g N", want);
		}
	}
	/* friction: well beyond the transition velocity the Coulomb value plus the viscous one */
	{
		double v[3] = { 2, 0, 0 }, fn = msk_contact_force(&p, R, 0.008, n, v, f);
		double vr = sqrt(4 + 1e-5) / 0.2, want = fn * (0.8 + 2 * (0.8 - 0.8) / (1 + vr * vr) + 0.5 * sqrt(4 + 1e-5)) * 2 / sqrt(4 + 1e-5);
		near(-f[0], want, 1e-9 * want, "sliding at 2 m/s: friction = fn (mu_d + mu_v v)");
		p.mu_s = 1.0;
		v[0] = 0.1;
		fn = msk_contact_force(&p, R, 0.008, n, v, f);
		vr = sqrt(0.01 + 1e-5) / 0.2;
		want = fn * (vr * (0.8 + 2 * 0.2 / (1 + vr * vr)) + 0.5 * sqrt(0.01 + 1e-5)) * 0.1 / sqrt(0.01 + 1e-5);
		near(-f[0], want, 1e-9 * want, "below the transition velocity: the Stribeck term");
		falisse(&p);
		v[0] = 0; v[2] = 0.5;
		msk_contact_force(&p, R, 0.008, n, v, f);
		ok(f[2] < 0 && f[0] == 0, "friction opposes the slip direction");
	}

	/* the linearisation of the implicit step against central differences */
	{
		static const double d[] = { 0.002, 0.008 }, vv[][3] = { { 0.05, -0.1, 0.02 }, { 0.5, 0.2, -0.3 } };
		double worst = 0, h = 1e-7;
		int i, j, k;
		p.mu_s = 1.0;
		for (i = 0; i < 2; i++)
			for (j = 0; j < 2; j++) {
				msk_contact_lin L, A, B;
				double v[3], vt[3], s0, vp[3], vm[3], fa, fb, t2[3], q;
				memcpy(v, vv[j], sizeof v);
				msk_contact_force_lin(&p, R, d[i], n, v, &L);
				fa = msk_contact_force(&p, R, d[i], n, v, f);
				q = fabs(L.fn - fa) / fa; if (q > worst) worst = q;
				for (k = 0; k < 3; k++) { q = fabs(L.ft[k] - (f[k] - fa * n[k])) / fa; if (q > worst) worst = q; }
				msk_contact_force_lin(&p, R, d[i] + h, n, v, &A);
				msk_contact_force_lin(&p, R, d[i] - h, n, v, &B);
				q = fabs((A.fn - B.fn) / (2 * h) - L.dfn_dd) / fabs(L.dfn_dd); if (q > worst) worst = q;
				for (k = 0; k < 3; k++) { vp[k] = v[k] - h * n[k]; vm[k] = v[k] + h * n[k]; }   /* vn = -v.n */
				msk_contact_force_lin(&p, R, d[i], n, vp, &A);
				msk_contact_force_lin(&p, R, d[i], n, vm, &B);
				q = fabs((A.fn - B.fn) / (2 * h) - L.dfn_dvn) / fabs(L.dfn_dvn); if (q > worst) worst = q;
				/* along the slip (normal force held: ft / fn as a function of the slip) */
				for (k = 0; k < 3; k++) vt[k] = v[k] - (v[0] * n[0] + v[1] * n[1] + v[2] * n[2]) * n[k];
				s0 = sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]);
				for (k = 0; k < 3; k++) { vp[k] = v[k] + h * L.t1[k]; vm[k] = v[k] - h * L.t1[k]; }
				msk_contact_force_lin(&p, R, d[i], n, vp, &A);
				msk_contact_force_lin(&p, R, d[i], n, vm, &B);
				fa = sqrt(A.ft[0] * A.ft[0] + A.ft[1] * A.ft[1] + A.ft[2] * A.ft[2]) / A.fn * L.fn;
				fb = sqrt(B.ft[0] * B.ft[0] + B.ft[1] * B.ft[1] + B.ft[2] * B.ft[2]) / B.fn * L.fn;
				q = fabs((fa - fb) / (2 * h) - L.c1) / fabs(L.c1); if (q > worst) worst = q;
				msk_v3_cross(n, L.t1, t2);
				q = fabs(L.c2 - sqrt(L.ft[0] * L.ft[0] + L.ft[1] * L.ft[1] + L.ft[2] * L.ft[2]) / s0) / L.c2; if (q > worst) worst = q;
			}
		ok(worst < 1e-5, "linearisation: fn, ft as the force law, dfn/dd, dfn/dvn, friction damping along the slip against central differences, across it the secant (worst rel %.2g)", worst);
		falisse(&p);
	}

	/* 2. restitution against the Hunt-Crossley closed form over impact speed */
	{
		static const double v0[] = { 0.1, 0.3, 1, 2 };
		int i;
		for (i = 0; i < 4; i++) {
			double e = restitution(&p, R, 20, v0[i]), want = restitution_hc(2, v0[i]);
			/* the closed form holds for any F = g(d) (1 + a dd), so the
			 * smoothing of the Hertz term (cf, tanh(bd d)) leaves it exact;
			 * only the step tanh(bv (vn + 2/(3c))) departs from it, when the
			 * rebound speed nears 1/a = 0.33 m/s (1 and 2 m/s impacts) */
			double tol = v0[i] < 0.5 ? 1e-6 : 0.01 * want;
			near(e, want, tol, "restitution at %.1f m/s: %.4f (closed form %.4f)", v0[i], e, want);
		}
	}

	/* 3. scene geometry: floor closed form, box through ODE's dCollide */
	{
		msk_scene *s = msk_scene_new();
		msk_contact_pt cp[4];
		double c[3] = { 0.3, 0.025, 0.1 }, bc[3] = { 1, 0.05, 0 }, bs[3] = { 0.4, 0.1, 1 };
		int nc;
		nc = msk_scene_sphere(s, c, R, cp, 4);
		ok(nc == 1 && fabs(cp[0].d - 0.007) < 1e-15 && cp[0].obj == -1, "floor: indentation r - height = 7 mm");
		near(cp[0].x[1], -0.0035, 1e-15, "floor: contact point midway (-d/2)");
		ok(msk_scene_add_box(s, bc, bs, 0, 0) == 0, "box added");
		/* on the box top: centre 2.5 cm above it */
		c[0] = 1.1; c[1] = 0.125;
		nc = msk_scene_sphere(s, c, R, cp, 4);
		ok(nc == 2 && cp[1].obj == 0, "sphere above the box: floor and box contacts");
		if (nc == 2) {
			near(cp[1].d, 0.007, 1e-12, "box top: indentation 7 mm");
			near(cp[1].n[1], 1, 1e-12, "box top: normal up");
			near(cp[1].x[1], 0.1 - 0.0035, 1e-12, "box top: contact point midway");
		}
		/* on the box's front top edge (x = 0.8, y = 0.1), centre at 45 deg, 3 cm from the edge */
		c[0] = 0.8 - 0.03 / sqrt(2.0); c[1] = 0.1 + 0.03 / sqrt(2.0);
		nc = msk_scene_sphere(s, c, R, cp, 4);
		ok(nc == 2, "sphere on the box edge: a box contact");
		if (nc == 2) {
			near(cp[1].d, 0.002, 1e-12, "edge: indentation r - distance to the edge");
			near(cp[1].n[0], -1 / sqrt(2.0), 1e-12, "edge: normal at 45 deg (x)");
			near(cp[1].n[1], 1 / sqrt(2.0), 1e-12, "edge: normal at 45 deg (y)");
		}
		/* far from the box: no box contact (beyond the margin) */
		c[0] = 0.5; c[1] = 0.2;
		ok(msk_scene_sphere(s, c, R, cp, 4) == 1, "away from the box: the floor only");
		/* a tilted floor: 10 deg about z */
		{
			double o[3] = { 0, 0, 0 }, x[3] = { 1, 0, 0 };
			msk_scene_set_floor(s, o, 10 * PI / 180, 0);
			near(msk_scene_height(s, x), -sin(10 * PI / 180), 1e-15, "slope 10 deg: height of (1,0,0)");
		}
		msk_scene_free(s);
	}

	/* 4. centre of pressure and free moment */
	{
		msk_scene *s = msk_scene_new();
		double x[3][3] = { { 0.1, 0, 0.05 }, { 0.3, 0, 0.05 }, { 0.2, 0, -0.05 } };
		double fo[3][3] = { { 0, 100, 0 }, { 0, 300, 0 }, { 5, 100, 0 } };
		double F[3], P[3], T;
		double o[3] = { 0, 0.01, 0 };
		double fn = msk_contact_cop(s, 3, (const double (*)[3])x, (const double (*)[3])fo, 1, F, P, &T);
		near(fn, 500, 1e-12, "COP: normal force");
		near(P[0], (0.1 * 100 + 0.3 * 300 + 0.2 * 100) / 500, 1e-12, "COP x: force-weighted mean");
		near(P[2], (0.05 * 100 + 0.05 * 300 - 0.05 * 100) / 500, 1e-12, "COP z: force-weighted mean");
		near(P[1], 0, 1e-15, "COP on the floor");
		/* free moment: the x force at z = -0.05 about the COP (z = 0.03): +x force
		 * at dz = -0.08 gives a moment about +y of dz * Fx... r x F, y = rz Fx - rx Fz */
		near(T, (-0.05 - P[2]) * 5, 1e-12, "free moment about the vertical");
		/* a raised floor: the point lies on it */
		msk_scene_set_floor(s, o, 0, 0);
		msk_contact_cop(s, 3, (const double (*)[3])x, (const double (*)[3])fo, 1, F, P, &T);
		near(P[1], 0.01, 1e-15, "COP on a raised floor");
		msk_scene_free(s);
	}

	/* 5. scene table errors */
	{
		char path[] = "/tmp/test_contact_XXXXXX";
		int fd = mkstemp(path);
		FILE *fp;
		msk_scene *s = NULL;
		msk_err e;
		int rc;
		static const char *bad[] = {
			"box\t1\t0.05\t0\t0.4\t0\t1\t0\t0\n",
			"box\t1\t0.05\t0\t0.4\t-1\t1\t0\t0\n",
			"wall\t1\t0.05\t0\t0.4\t0.1\t1\t0\t0\n",
			"box\t1\tx\t0\t0.4\t0.1\t1\t0\t0\n",
			"floor\t0\t0\t0\t-\t-\t-\t95\t0\n",
			"box\t1\tnan\t0\t0.4\t0.1\t1\t0\t0\n",
		};
		static const char *want[] = { "sy must be > 0", "sy must be > 0", "unknown kind", "bad number", "slope", "" };
		int i;
		ok(fd >= 0, "temporary file");
		close(fd);
		for (i = 0; i < 6; i++) {
			fp = fopen(path, "w");
			fprintf(fp, "# kind\tx[m]\ty[m]\tz[m]\tsx[m]\tsy[m]\tsz[m]\trz[deg]\trx[deg]\nbox\t3\t0.05\t0\t0.4\t0.1\t1\t0\t0\n%s", bad[i]);
			fclose(fp);
			memset(&e, 0, sizeof e);
			rc = msk_scene_read(path, &s, &e);
			ok(rc < 0 && s == NULL && e.line == 3 && strstr(e.msg, want[i]), "bad scene row %d: line %ld col %d: %s", i, e.line, e.col, e.msg);
		}
		fp = fopen(path, "w");
		fprintf(fp, "# kind\tx[m]\ty[m]\tz[m]\tsx[m]\tsy[m]\tsz[m]\trz[deg]\trx[deg]\n## a step and a ramp\nfloor\t0\t0.01\t0\t-\t-\t-\t0\t0\nbox\t1\t0.05\t0\t0.4\t0.1\t1\t0\t0\nbox\t2\t0\t0\t1\t0.1\t1\t10\t0\n");
		fclose(fp);
		rc = msk_scene_read(path, &s, &e);
		ok(rc == 0 && s && s->nbox == 2 && fabs(s->p0[1] - 0.01) < 1e-15 && fabs(s->box[1].rot[0] - 10 * PI / 180) < 1e-15, "good scene: a floor and two boxes");
		msk_scene_free(s);
		unlink(path);
	}
	sim_tests();
	{
		msk_model *m = NULL;
		msk_err err;
		if (msk_model_open("default", &m, &err)) printf("# cannot open the default model: %s\n", err.msg);
		ok(m != NULL, "the default model");
		if (m) {
			msk_surr *S = NULL;
			standing(m);
			stance_convergence(m, NULL);
			if (msk_surr_new(m, NULL, &S, &err)) ok(0, "fit of the default model: %s", err.msg);
			else stance_convergence(m, S);
			msk_surr_free(S);
			msk_model_free(m);
		}
	}
	return tap_done();
}
