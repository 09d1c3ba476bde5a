/* test_contact.c -- the smooth sphere/half-space contact (lib/contact.c)
 * against an independent writing of OpenSim's formula, the Hunt-Crossley
 * restitution closed form, Coulomb sliding, the sphere-box geometry of ODE's
 * collision against closed forms, the centre of pressure, and the scene
 * table's errors. */
#include "msk.h"
#include "tap.h"

#include <stdlib.h>
#include <unistd.h>

#define PI 3.14159265358979323846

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
	return tap_done();
}
