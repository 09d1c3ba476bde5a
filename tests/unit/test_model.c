/* SPDX-License-Identifier: BSD-2-Clause */
/* test_model.c -- functions, model container, compiled model file,
 * kinematics and left/right mirroring of the default model. */
#include "msk.h"
#include "tap.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double cubic(double x) { return 0.5 * x * x * x - 2 * x * x + 0.25 * x + 3; }
static double dcubic(double x) { return 1.5 * x * x - 4 * x + 0.25; }

static void test_functions(void)
{
	double x[7] = { -1, -0.3, 0.2, 0.9, 1.4, 2.5, 3 }, y[7], d1, d2, maxe = 0;
	msk_fn f = { 0 };
	int i;
	for (i = 0; i < 7; i++) y[i] = cubic(x[i]);
	/* SimmSpline (Forsythe-Malcolm-Moler end conditions) reproduces a cubic exactly */
	ok(msk_fn_set(&f, MSK_FN_SIMM, 7, x, y) == 0, "simm spline set");
	for (i = 0; i <= 40; i++) {
		double t = -1 + 4.0 * i / 40, e = fabs(msk_fn_eval(&f, t, &d1, NULL) - cubic(t));
		if (e > maxe) maxe = e;
		e = fabs(d1 - dcubic(t));
		if (e > maxe) maxe = e;
	}
	near(maxe, 0, 1e-12, "simm spline reproduces a cubic and its slope");
	/* linear extrapolation with the end slope */
	near(msk_fn_eval(&f, 4, &d1, &d2), cubic(3) + dcubic(3), 1e-12, "extrapolation beyond the last knot");
	near(d2, 0, 0, "no curvature beyond the knots");
	/* natural spline: interpolates, zero second derivative at the ends, C2 inside */
	ok(msk_fn_set(&f, MSK_FN_SPLINE, 7, x, y) == 0, "natural spline set");
	maxe = 0;
	for (i = 0; i < 7; i++) {
		double e = fabs(msk_fn_eval(&f, x[i], NULL, NULL) - y[i]);
		if (e > maxe) maxe = e;
	}
	near(maxe, 0, 1e-13, "natural spline interpolates the knots");
	msk_fn_eval(&f, x[0] + 1e-12, NULL, &d2);
	near(d2, 0, 1e-9, "natural spline: y'' = 0 at the first knot");
	msk_fn_eval(&f, x[6] - 1e-12, NULL, &d2);
	near(d2, 0, 1e-9, "natural spline: y'' = 0 at the last knot");
	for (i = 1; i < 6; i++) {
		double a1, b1, a2, b2;
		msk_fn_eval(&f, x[i] - 1e-10, &a1, &a2);
		msk_fn_eval(&f, x[i] + 1e-10, &b1, &b2);
		ok(fabs(a1 - b1) < 1e-8 && fabs(a2 - b2) < 1e-7, "natural spline C2 at knot %d", i);
	}
	{   /* derivative against a central difference */
		double h = 1e-5, t = 0.55, g;
		msk_fn_eval(&f, t, &g, NULL);
		near(g, (msk_fn_eval(&f, t + h, NULL, NULL) - msk_fn_eval(&f, t - h, NULL, NULL)) / (2 * h), 1e-8,
		     "spline slope = central difference");
	}
	/* polynomial, ascending coefficients */
	{
		double c[4] = { 3, 0.25, -2, 0.5 };
		ok(msk_fn_set(&f, MSK_FN_POLY, 4, NULL, c) == 0, "poly set");
		near(msk_fn_eval(&f, 1.7, &d1, &d2), cubic(1.7), 1e-12, "poly value");
		near(d1, dcubic(1.7), 1e-12, "poly slope");
		near(d2, 3 * 1.7 - 4, 1e-12, "poly curvature");
		f.scale = -2;
		near(msk_fn_eval(&f, 1.7, NULL, NULL), -2 * cubic(1.7), 1e-12, "scale multiplies");
	}
	/* knots must increase */
	{
		double bx[3] = { 0, 1, 1 }, by[3] = { 0, 1, 2 };
		ok(msk_fn_set(&f, MSK_FN_SPLINE, 3, bx, by) == MSK_ERANGE, "non-increasing knots refused");
	}
	msk_fn_clear(&f);
}

static void test_kin(void)
{
	double a[3] = { 0.3, -0.7, 1.1 }, R[9], Rx[9], Ry[9], Rz[9], T[9];
	static const double ex[3] = { 1, 0, 0 }, ey[3] = { 0, 1, 0 }, ez[3] = { 0, 0, 1 };
	msk_pose A, B, C;
	double v[3] = { 0.1, 0.2, -0.3 }, w[3], u[3];
	int i, j, k;
	msk_rot_xyz(a, R);
	msk_rot_axis(ex, a[0], Rx); msk_rot_axis(ey, a[1], Ry); msk_rot_axis(ez, a[2], Rz);
	for (i = 0; i < 3; i++)       /* T = Rx Ry */
		for (j = 0; j < 3; j++) { T[3 * i + j] = 0; for (k = 0; k < 3; k++) T[3 * i + j] += Rx[3 * i + k] * Ry[3 * k + j]; }
	{
		double maxe = 0, S;
		for (i = 0; i < 3; i++)
			for (j = 0; j < 3; j++) {
				S = 0;
				for (k = 0; k < 3; k++) S += T[3 * i + k] * Rz[3 * k + j];
				if (fabs(S - R[3 * i + j]) > maxe) maxe = fabs(S - R[3 * i + j]);
			}
		near(maxe, 0, 1e-15, "xyz body-fixed = Rx Ry Rz");
	}
	near(Rz[3], sin(a[2]), 1e-15, "Rz(t) maps x to (cos t, sin t, 0)");
	memcpy(A.R, R, sizeof R); A.p[0] = 1; A.p[1] = -2; A.p[2] = 0.5;
	msk_pose_inv(&A, &B);
	msk_pose_mul(&A, &B, &C);
	near(fabs(C.R[0] - 1) + fabs(C.R[4] - 1) + fabs(C.R[8] - 1) + fabs(C.p[0]) + fabs(C.p[1]) + fabs(C.p[2]), 0, 1e-14,
	     "pose times its inverse = identity");
	msk_pose_apply(&A, v, w);
	msk_pose_applyT(&A, w, u);
	near(fabs(u[0] - v[0]) + fabs(u[1] - v[1]) + fabs(u[2] - v[2]), 0, 1e-15, "applyT inverts apply");
}

/* reflection z -> -z of a pose: R' = S R S, p' = S p */
static double mirror_err(const msk_pose *r, const msk_pose *l)
{
	static const double s[3] = { 1, 1, -1 };
	double e = 0;
	int i, j;
	for (i = 0; i < 3; i++) {
		e = fmax(e, fabs(l->p[i] - s[i] * r->p[i]));
		for (j = 0; j < 3; j++) e = fmax(e, fabs(l->R[3 * i + j] - s[i] * s[j] * r->R[3 * i + j]));
	}
	return e;
}

static void test_default_model(void)
{
	char path[1024];
	msk_model *m = NULL, *m2 = NULL;
	msk_msgs w = { 0 };
	msk_err err;
	char *b1 = NULL, *b2 = NULL;
	size_t n1 = 0, n2 = 0;
	FILE *fp;
	int rc, i, trial;
	snprintf(path, sizeof path, "%s/models/default", msk_sharedir());
	rc = msk_model_build(path, &m, &w, &err);
	ok(rc == 0, "default model builds (%s)", rc ? err.msg : "ok");
	if (rc) return;
	ok(msk_model_check(m, 1, NULL) == 0, "default model passes its checks");
	/* compiled file round trip: write, read, write again: same bytes */
	fp = open_memstream(&b1, &n1);
	msk_model_write(m, fp);
	fclose(fp);
	fp = fmemopen(b1, n1, "r");
	rc = msk_model_read(fp, "mem", &m2, &err);
	fclose(fp);
	ok(rc == 0, "compiled model reads back (%s)", rc ? err.msg : "ok");
	if (!rc) {
		fp = open_memstream(&b2, &n2);
		msk_model_write(m2, fp);
		fclose(fp);
		ok(n1 == n2 && !memcmp(b1, b2, n1), "write-read-write gives identical files (%zu bytes)", n1);
		ok(m2->nmus == m->nmus && m2->nbody == m->nbody && m2->nlig == m->nlig && m2->npt == m->npt,
		   "counts survive the round trip");
	}
	/* truncated compiled file: an error, never a partial model */
	{
		msk_model *m3 = NULL;
		fp = fmemopen(b1, n1 / 2, "r");
		rc = msk_model_read(fp, "half", &m3, &err);
		fclose(fp);
		ok(rc == MSK_EPARSE && m3 == NULL, "half a model file is refused: %s", err.msg);
	}
	/* left leg = mirror image of the right at equal coordinates */
	srand(7);
	for (trial = 0; trial < 20; trial++) {
		double *q = calloc((size_t)m->ncoord, sizeof *q), e = 0;
		msk_pose *P = calloc((size_t)m->nbody, sizeof *P);
		char ln[MSK_NAME];
		for (i = 0; i < m->ncoord; i++) {
			const msk_coord *c = &m->coord[i];
			if (c->indep < 0) q[i] = c->lo + (c->hi - c->lo) * (rand() / (double)RAND_MAX);
		}
		for (i = 0; i < m->ncoord; i++) {   /* left = right */
			int l;
			if (msk_side_mirror(m->coord[i].name, ln, sizeof ln) && (l = msk_model_coord(m, ln)) >= 0 && l != i) q[l] = q[i];
		}
		msk_model_couple(m, q);
		msk_kin_poses(m, q, P);
		for (i = 1; i < m->nbody; i++) {
			int l;
			if (msk_side_mirror(m->body[i].name, ln, sizeof ln) && (l = msk_model_body(m, ln)) >= 0 && l != i)
				e = fmax(e, mirror_err(&P[i], &P[l]));
		}
		if (trial == 0 || e > 1e-12) near(e, 0, 1e-12, "left poses mirror the right ones (trial %d)", trial);
		free(q); free(P);
	}
	free(b1); free(b2);
	msk_msgs_clear(&w);
	msk_model_free(m);
	msk_model_free(m2);
}


/* Ligaments at the reference posture: Table 5 reference lengths (within 5 %,
 * the placement criterion), zero-load length by eq. 5.  Patella by
 * eq. 6-8 against Arnold 2010's own coupler splines (knots below, from the
 * Arnold2010_pelvisFixed.osim CoordinateCouplerConstraints), within 0.5 mm
 * and 0.5 deg: the paper fitted its polynomials to those curves (Fig. 7). */
static void test_ligaments_patella(void)
{
	static const char *lig[10] = { "aACL", "pACL", "aPCL", "pPCL", "LCL", "aMCL", "iMCL", "pMCL", "aDMCL", "pDMCL" };
	static const double lr[10] = { 3.22, 2.57, 3.26, 2.91, 5.65, 6.98, 7.32, 8.73, 3.63, 3.57 };   /* cm, Table 5 */
	static const double er[10] = { 0.02, -0.04, -0.13, -0.14, 0.01, -0.05, 0.02, 0.01, -0.08, -0.01 };
	static const double kq[13] = { 0, 0.17453, 0.34907, 0.5236, 0.69813, 0.87266, 1.0472, 1.2217, 1.3963, 1.5708, 1.7453, 1.9199, 2.0944 };
	static const double ktx[13] = { 0.04435, 0.040692, 0.035581, 0.029012, 0.021473, 0.013523, 0.005483, -0.002412, -0.009959, -0.016903, -0.022926, -0.027739, -0.030815 };
	static const double kty[13] = { -0.418712, -0.426965, -0.43422, -0.440152, -0.444617, -0.447495, -0.448724, -0.448337, -0.446353, -0.442826, -0.438035, -0.432448, -0.426632 };
	static const double kr3[13] = { 0.00113686, -0.00629212, -0.105582, -0.253683, -0.414245, -0.579047, -0.747244, -0.91799, -1.09044, -1.26379, -1.43763, -1.61186, -1.78634 };
	char path[1024], nm[MSK_NAME];
	msk_model *m = NULL;
	msk_err err;
	double *q, etx = 0, ety = 0, er3 = 0;
	int i, s, ctx, cty, cr3, ck;
	snprintf(path, sizeof path, "%s/models/default", msk_sharedir());
	if (msk_model_build(path, &m, NULL, &err)) { ok(0, "build: %s", err.msg); return; }
	q = calloc((size_t)m->ncoord, sizeof *q);
	msk_model_default_q(m, q);
	for (s = 0; s < 2; s++)
		for (i = 0; i < 10; i++) {
			int l;
			double L;
			snprintf(nm, sizeof nm, "%s_%c", lig[i], s ? 'l' : 'r');
			l = msk_model_ligament(m, nm);
			ok(l >= 0, "ligament %s present", nm);
			if (l < 0) continue;
			L = msk_path_length(m, 1, l, q);
			ok(fabs(L - lr[i] / 100) <= 0.05 * lr[i] / 100, "%s length at the reference posture %.4f cm vs Table 5 l_r %.2f cm (within 5 %%)", nm, 100 * L, lr[i]);
			near(m->lig[l].l0, lr[i] / 100 / (1 + er[i]), 1e-12, "%s zero-load length = l_r/(1+e_r) (eq. 5)", nm);
		}
	ctx = msk_model_coord(m, "patellofemoral_r_tx");
	cty = msk_model_coord(m, "patellofemoral_r_ty");
	cr3 = msk_model_coord(m, "patellofemoral_r_r3");
	ck = msk_model_coord(m, "knee_angle_r");
	ok(ctx >= 0 && cty >= 0 && cr3 >= 0 && ck >= 0, "patella coordinates present");
	if (ctx >= 0 && cty >= 0 && cr3 >= 0 && ck >= 0) {
		for (i = 0; i < 13; i++) {
			q[ck] = kq[i];
			msk_model_couple(m, q);
			etx = fmax(etx, fabs(q[ctx] - ktx[i]));
			ety = fmax(ety, fabs(q[cty] - kty[i]));
			er3 = fmax(er3, fabs(q[cr3] - kr3[i]));
		}
		ok(etx <= 0.0005, "patella T_x (eq. 6) within 0.5 mm of Arnold's coupler: max %.3f mm", 1e3 * etx);
		ok(ety <= 0.0005, "patella T_y (eq. 7) within 0.5 mm of Arnold's coupler: max %.3f mm", 1e3 * ety);
		ok(er3 <= 0.5 * 3.14159265358979 / 180, "patella R_z (eq. 8) within 0.5 deg of Arnold's coupler: max %.3f deg", er3 * 180 / 3.14159265358979);
		/* eq. 6 itself: T_x(theta) with theta = -q, offset removed: the paper's spot value */
		q[ck] = 1;
		msk_model_couple(m, q);
		{
			double q0[1];
			double *qq = calloc((size_t)m->ncoord, sizeof *qq);
			msk_model_default_q(m, qq);
			q0[0] = qq[ctx];
			near(1e3 * (q[ctx] - q0[0]), -9.657 * -1 - 29.21 * 1 + 17.08 * -1, 1e-9, "eq. 6 displacement at theta = -1 rad [mm]");
			free(qq);
		}
	}
	free(q);
	msk_model_free(m);
}

/* ---- hostile compiled files: refused with file:line, never a crash ---- */
static const char *tiny[] = {
	"msk-model 1",                                                   /* 1 */
	"name tiny",
	"source -",
	"gravity 0 -9.8 0",
	"body a 1 0 0 0 0.1 0.1 0.1 0 0 0",                              /* 5 */
	"body b 1 0 0 0 0.1 0.1 0.1 0 0 0",
	"coordname qa",
	"joint ja pin ground a 0 0 0 0 0 0 0 0 0 0 0 0",                 /* 8 */
	"axis 0 0 0 1 qa linear 1 2 1 0",
	"axis 1 1 0 0 - const 1 1 0",
	"axis 2 0 1 0 - const 1 1 0",
	"axis 3 1 0 0 - const 1 1 0",
	"axis 4 0 1 0 - const 1 1 0",
	"axis 5 0 0 1 - const 1 1 0",
	"joint jb weld a b 0 -1 0 0 0 0 0 0 0 0 0 0",                    /* 15 */
	"axis 0 0 0 1 - const 1 1 0",
	"axis 1 1 0 0 - const 1 1 0",
	"axis 2 0 1 0 - const 1 1 0",
	"axis 3 1 0 0 - const 1 1 0",
	"axis 4 0 1 0 - const 1 1 0",
	"axis 5 0 0 1 - const 1 1 0",
	"coord qa ja rot -1 1 0 0 0 - const 1 1 0",                      /* 22 */
	"muscle mu mu - 0 100 0.1 0.2 0 0 0 0 10 0.01 0.04 0.01 0.1 0.5 0 1 2 0",  /* 23 */
	"point ground 1 0 0 0 - 0 0 - const 1 1 0 - const 1 1 0 - const 1 1 0",
	"point b 0 0 0 0 - 0 0 - const 1 1 0 - const 1 1 0 - const 1 1 0",          /* 25 */
	"group g 1 mu",
	"end",
	NULL
};

/* read tiny[] with line `at` (1-based) replaced by `with` (NULL: dropped;
 * at 0: no change) */
static int read_tiny(int at, const char *with, msk_model **m, msk_err *err)
{
	char *buf = NULL;
	size_t n = 0;
	FILE *fp = open_memstream(&buf, &n);
	int i, rc;
	for (i = 0; tiny[i]; i++) {
		if (i + 1 == at) { if (with) fprintf(fp, "%s\n", with); }
		else fprintf(fp, "%s\n", tiny[i]);
	}
	fclose(fp);
	fp = fmemopen(buf, n, "r");
	memset(err, 0, sizeof *err);
	rc = msk_model_read(fp, "tiny.msk", m, err);
	fclose(fp);
	free(buf);
	return rc;
}

static void test_hostile(void)
{
	static const struct { int at; const char *with; long line; const char *msg; } bad[] = {
		{ 24, "point ground 1 0 0 1 - 0 0 - const 1 1 0 - const 1 1 0 - const 1 1 0", 24, "conditional point needs a coordinate" },
		{ 24, "point - 1 0 0 0 - 0 0 - const 1 1 0 - const 1 1 0 - const 1 1 0", 24, "point needs a body" },
		{ 24, "point ground 1 0 0 3 - 0 0 - const 1 1 0 - const 1 1 0 - const 1 1 0", 24, "point type must be 0..2" },
		{ 24, "point ground 1 0 0 1 qa 1 0 - const 1 1 0 - const 1 1 0 - const 1 1 0", 24, "lo > hi" },
		{ 26, "group g 1 -", 26, "group member needs a muscle" },
		{ 8, "joint ja pin ground - 0 0 0 0 0 0 0 0 0 0 0 0", 8, "joint child needs a body" },
		{ 8, "joint ja pin - a 0 0 0 0 0 0 0 0 0 0 0 0", 8, "joint parent needs a body" },
		{ 15, "joint jb weld b b 0 -1 0 0 0 0 0 0 0 0 0 0", 15, "parent body b must come before its child b" },
		{ 15, "joint jb weld a a 0 -1 0 0 0 0 0 0 0 0 0 0", 15, "body a already has joint ja" },
		{ 8, "joint ja pin b a 0 0 0 0 0 0 0 0 0 0 0 0", 8, "parent body b must come before its child a" },
		{ 5, "body a nan 0 0 0 0.1 0.1 0.1 0 0 0", 5, "bad number 'nan' (must be finite)" },
		{ 5, "body a 1 0 inf 0 0.1 0.1 0.1 0 0 0", 5, "bad number 'inf' (must be finite)" },
		{ 5, "body a -1 0 0 0 0.1 0.1 0.1 0 0 0", 5, "body a: mass -1 kg must be in [0, 1000] kg" },
		{ 22, "coord qa ja rot -1 1 0 0 0 qa const 1 1 0", 22, "cannot follow itself" },
		{ 22, "coord qa ja rotary -1 1 0 0 0 - const 1 1 0", 22, "rot or trans" },
		{ 22, "coord qa ja rot 1 -1 0 0 0 - const 1 1 0", 22, "lo > hi" },
		{ 22, "coord qa ja rot -1 1 0 2 0 - const 1 1 0", 22, "locked must be 0..1" },
		{ 23, "muscle mu mu - 0 100 0.1 0.2 0 0 0 0 10 0.01 0.04 0.01 0.1 0.5 3 1 2 0", 23, "recruit must be 0..1" },
		{ 23, "muscle mu mu - 0 0 0.1 0.2 0 0 0 0 10 0.01 0.04 0.01 0.1 0.5 0 1 2 0", 23, "maximum isometric force must be positive" },
		{ 23, "muscle mu mu x 0 100 0.1 0.2 0 0 0 0 10 0.01 0.04 0.01 0.1 0.5 0 1 2 0", 23, "side must be" },
		{ 23, "muscle mu mu - 0 100 0.1 0.2 0 0 0 0 10 0.01 0.04 0.01 0.1 0.5 0 1 1 0", 23, "at least 2 points" },
		{ 23, "muscle mu mu - 0 100 0.1 0.2 0 0 0 0 10 0.01 0.04 0.01 0.1 0.5 0 1 3 0", 26, "expected 'point'" },
		{ 23, "muscle mu mu - 0 100 0.1 0.2 0 0 0 0 10 0.01 0.04 0.01 0.1 0.5 0 1 2 0 7", 23, "extra words" },
		{ 6, NULL, 14, "unknown body 'b'" },      /* line 6 dropped: joint jb is line 14 */
		{ 15, "frob 1", 15, "unknown record 'frob'" },
		{ 27, NULL, 26, "truncated model file" },
		{ 12, "axis 3 1 0 0 - poly 1 2 nan 0", 12, "bad number 'nan'" },
	};
	msk_model *m = NULL;
	msk_err err;
	char want[128];
	size_t i;
	int rc = read_tiny(0, NULL, &m, &err);
	ok(rc == 0 && m && m->nbody == 3 && m->nmus == 1, "tiny model reads (%s)", rc ? err.msg : "ok");
	if (m) {
		/* ground point (1,0,0) to b's origin (0,-1,0) turned by qa about z,
		 * i.e. (sin qa, -cos qa, 0): length^2 = 2 - 2 sin(qa) */
		double q = 0.3, L = msk_path_length(m, 0, 0, &q);
		near(L, sqrt(2 - 2 * sin(0.3)), 1e-12, "tiny model: path length at qa = 0.3");
		msk_model_free(m);
	}
	for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		m = NULL;
		rc = read_tiny(bad[i].at, bad[i].with, &m, &err);
		snprintf(want, sizeof want, "%s", bad[i].msg);
		ok((rc == MSK_EPARSE || rc == MSK_ERANGE) && m == NULL && err.line == bad[i].line && strstr(err.msg, want) != NULL &&
		   !strcmp(err.file, "tiny.msk"),
		   "hostile %zu refused at tiny.msk:%ld (%ld: %s)", i, bad[i].line, err.line, err.msg);
		msk_model_free(m);
	}
	/* an orphan body (no joint) with a point on it: refused at the body line */
	{
		char *buf = NULL;
		size_t n = 0;
		FILE *fp = open_memstream(&buf, &n);
		int k;
		for (k = 0; tiny[k]; k++) {
			if (k + 1 == 7) fprintf(fp, "body orphan 1 0 0 0 0.1 0.1 0.1 0 0 0\n");
			fprintf(fp, "%s\n", k + 1 == 25 ? "point orphan 0 0 0 0 - 0 0 - const 1 1 0 - const 1 1 0 - const 1 1 0" : tiny[k]);
		}
		fclose(fp);
		fp = fmemopen(buf, n, "r");
		m = NULL;
		memset(&err, 0, sizeof err);
		rc = msk_model_read(fp, "tiny.msk", &m, &err);
		fclose(fp);
		free(buf);
		ok(rc == MSK_EPARSE && !m && err.line == 7 && strstr(err.msg, "body orphan has no joint"),
		   "orphan body refused (%ld: %s)", err.line, err.msg);
		msk_model_free(m);
	}
}

/* The checks and path_crosses walk up the tree: on a model built in memory
 * (past the reader) with a parent cycle and an orphan they must end. */
static void test_cycle_safe(void)
{
	msk_model *m = msk_model_new();
	msk_body b;
	msk_joint j;
	msk_coord c;
	msk_ppoint p;
	msk_wrap w;
	msk_pathwrap pw;
	msk_muscle u;
	msk_msgs msgs = { 0 };
	int k, nerr, cr;
	memset(&b, 0, sizeof b);
	b.mass = 1; b.joint = -1;
	snprintf(b.name, sizeof b.name, "a"); msk_model_add_body(m, &b);   /* 1 */
	snprintf(b.name, sizeof b.name, "b"); msk_model_add_body(m, &b);   /* 2 */
	snprintf(b.name, sizeof b.name, "c"); msk_model_add_body(m, &b);   /* 3: orphan */
	memset(&c, 0, sizeof c);
	c.indep = -1; c.lo = -1; c.hi = 1;
	snprintf(c.name, sizeof c.name, "q");
	msk_model_add_coord(m, &c);
	memset(&j, 0, sizeof j);
	for (k = 0; k < 6; k++) { j.ax[k].coord = -1; j.ax[k].axis[k % 3] = 1; }
	j.ax[0].coord = 0;
	snprintf(j.name, sizeof j.name, "ja"); j.parent = 2; j.child = 1; msk_model_add_joint(m, &j);
	snprintf(j.name, sizeof j.name, "jb"); j.parent = 1; j.child = 2; msk_model_add_joint(m, &j);
	memset(&w, 0, sizeof w);
	snprintf(w.name, sizeof w.name, "w"); w.body = 2; w.dim[0] = 0.1; w.quad_axis = -1; w.quad_sign = 1; w.active = 1;
	msk_model_add_wrap(m, &w);
	memset(&u, 0, sizeof u);
	msk_muscle_defaults(&u);
	snprintf(u.name, sizeof u.name, "mu");
	u.f0 = 100; u.lopt = 0.1; u.lts = 0.1;
	u.p0 = m->npt; u.np = 2; u.w0 = m->npw; u.nw = 1;
	memset(&p, 0, sizeof p);
	for (k = 0; k < 3; k++) p.mcoord[k] = -1;
	p.coord = -1;
	p.body = 3; msk_model_add_point(m, &p);   /* from the orphan c ... */
	p.body = 1; msk_model_add_point(m, &p);   /* ... to a, inside the cycle */
	pw.wrap = 0; pw.method = 0; pw.range[0] = pw.range[1] = -1;
	msk_model_add_pathwrap(m, &pw);
	msk_model_add_muscle(m, &u);
	nerr = msk_model_check(m, 0, &msgs);
	/* ja's parent b comes after a; c has no joint; the wrap on b is off the
	 * path's chain (c has no way to ground) */
	ok(nerr == 3, "cyclic model: msk_model_check ends with %d errors (want 3)", nerr);
	for (k = 0; k < msgs.n; k++) if (strstr(msgs.line[k], "body c has no joint")) break;
	ok(k < msgs.n, "cyclic model: the orphan is named");
	cr = msk_path_crosses(m, 0, 0, 0);
	/* q drives ja, whose child a holds one point while the orphan holds the other */
	ok(cr == 1, "cyclic model: msk_path_crosses ends and says the path crosses q (%d)", cr);
	msk_msgs_clear(&msgs);
	msk_model_free(m);
}

int main(void)
{
	test_functions();
	test_kin();
	test_default_model();
	test_ligaments_patella();
	test_hostile();
	test_cycle_safe();
	return tap_done();
}
