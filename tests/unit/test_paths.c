/* SPDX-License-Identifier: BSD-2-Clause */
/* test_paths.c -- muscle paths, moment arms and isometric moments against
 * closed forms, and a continuity sweep of every muscle of the default model.
 *
 * 1. Straight two-point path over a pin joint (axis z through the origin):
 *    P = (p, 0, 0) on ground, S = (s cos q, s sin q, 0) on the child, so
 *    L = sqrt(p^2 + s^2 - 2 p s cos q) and r = -dL/dq = -p s sin q / L
 *    (|r| = distance of the line P-S from the axis).
 * 2. The same path over a cylinder of radius R concentric with the joint
 *    axis: once wrapped (q > acos(R/p) + acos(R/s)),
 *    L = sqrt(p^2-R^2) + sqrt(s^2-R^2) + R (q - acos(R/p) - acos(R/s)), r = -R.
 * 3. Isometric moment (msk_iso_eval) of a muscle on path 1 whose length at
 *    q* is lts (1 + 0.033) + lopt (alpha0 = 0): fibre at optimal length,
 *    tendon at its strain at F0, so F^T = f0 and M = r(q*) f0 exactly.
 * 4. Difference schemes: msk_path_moment_arm (h = 1e-3 rad) and the
 *    half-degree scheme (msk_iso_eval, as momentarm) against the analytic r.
 * 5. msk's lifting rule (wrap_segments all): a path end S inside an
 *    ellipsoid wraps to its closest surface point S~, plus the stretch
 *    S~ -> S along the path direction at S~.  A round ellipsoid (radius Re)
 *    centred on the pin axis with P = (p, 0, 0) outside and S at radius
 *    s < Re inside: S~ = Re (cos q, sin q, 0) and, with q0 = acos(Re/p),
 *      q > q0: L = sqrt(p^2 - Re^2) + Re (q - q0), r = -Re (great circle);
 *      q < q0: L = D + (Re - s)(p cos q - Re)/D, D = |P - S~|,
 *              r = -p Re sin q / D (the tension at S~, carried by the body);
 *    OpenSim's rule (segments first) keeps the straight P-S.  And a point
 *    that crosses the surface of an off-axis ball: OpenSim's length jumps
 *    by (tangent + arc to S) - |P - S| there, msk's is continuous.
 * 6. Every muscle of the default model over every free rotational
 *    coordinate it crosses (msk_path_crosses), 0.25 deg steps (1 deg under
 *    MSK_SAN=1): no jump in length (|dL| <= 1.5 rmax step + 1e-9 m) and no
 *    jump in the moment arm (|r_k - r_k-1| <= 1 mm + 0.2 m/rad * step: a
 *    smooth moment arm of this model changes by < 0.05 m/rad).
 * 7. Combined hip postures (test_hip_grid): the 28 muscles crossing the
 *    right hip, each hip coordinate swept at 0.1 deg (also under
 *    MSK_SAN=1) with the other two on a 5 x 5 grid over their ranges, knee
 *    0 and 60 deg: no length step (the criterion of 6); moment-arm steps
 *    only where listed with their cause (hg_known_r[]).
 * 8. msk's continuous fan (test_fan): the default model's former fan steps
 *    and a swept chord, against OpenSim's sum.
 */
#include "msk.h"
#include "msk_iso.h"
#include "tap.h"

#include <stdlib.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180)

static const double P_ = 0.10, S_ = 0.08, R_ = 0.05;

static void fn_const(msk_fn *f, double v) { memset(f, 0, sizeof *f); msk_fn_set(f, MSK_FN_CONST, 1, NULL, &v); }

/* ground + one body on a pin about z; one muscle P-S; optional cylinder */
static msk_model *pin_model(int cyl)
{
	msk_model *m = msk_model_new();
	msk_body b;
	msk_joint j;
	msk_coord c;
	msk_ppoint pt;
	msk_muscle mu;
	int k;
	double lin[2] = { 1, 0 };
	if (!m) return NULL;
	memset(&b, 0, sizeof b);
	snprintf(b.name, sizeof b.name, "seg");
	b.mass = 1; b.inertia[0] = b.inertia[1] = b.inertia[2] = 0.01;
	msk_model_add_body(m, &b);
	memset(&c, 0, sizeof c);
	snprintf(c.name, sizeof c.name, "q");
	c.type = MSK_COORD_ROT; c.joint = 0; c.lo = -PI; c.hi = PI; c.indep = -1;
	fn_const(&c.couple, 0);
	msk_model_add_coord(m, &c);
	msk_fn_clear(&c.couple);
	memset(&j, 0, sizeof j);
	snprintf(j.name, sizeof j.name, "pin");
	snprintf(j.kind, sizeof j.kind, "custom");
	j.parent = 0; j.child = 1;
	for (k = 0; k < 6; k++) {
		j.ax[k].axis[k % 3] = 1;
		j.ax[k].coord = -1;
		fn_const(&j.ax[k].fn, 0);
	}
	j.ax[0].axis[0] = 0; j.ax[0].axis[2] = 1;   /* rotation 1 about z */
	j.ax[2].axis[2] = 0; j.ax[2].axis[0] = 1;   /* rotation 3 about x (constant 0) */
	j.ax[0].coord = 0;
	msk_fn_clear(&j.ax[0].fn);
	msk_fn_set(&j.ax[0].fn, MSK_FN_LINEAR, 2, NULL, lin);
	msk_model_add_joint(m, &j);
	for (k = 0; k < 6; k++) msk_fn_clear(&j.ax[k].fn);
	memset(&pt, 0, sizeof pt);
	pt.type = MSK_PT_FIXED; pt.coord = -1; pt.mcoord[0] = pt.mcoord[1] = pt.mcoord[2] = -1;
	pt.body = 0; pt.loc[0] = P_;
	msk_model_add_point(m, &pt);
	pt.body = 1; pt.loc[0] = S_;
	msk_model_add_point(m, &pt);
	memset(&mu, 0, sizeof mu);
	msk_muscle_defaults(&mu);
	snprintf(mu.name, sizeof mu.name, "mus");
	mu.f0 = 1000; mu.lopt = 0.05; mu.alpha0 = 0; mu.lts = 0.08;
	mu.p0 = 0; mu.np = 2; mu.w0 = 0; mu.nw = 0;
	if (cyl) {
		msk_wrap w;
		msk_pathwrap pw;
		memset(&w, 0, sizeof w);
		memset(&pw, 0, sizeof pw);
		snprintf(w.name, sizeof w.name, "cyl");
		w.type = MSK_WRAP_CYLINDER; w.body = 0; w.dim[0] = R_; w.dim[1] = 1.0;
		w.quad_axis = -1; w.quad_sign = 1; w.active = 1;
		msk_model_add_wrap(m, &w);
		pw.wrap = 0; pw.method = 0; pw.range[0] = pw.range[1] = -1;
		msk_model_add_pathwrap(m, &pw);
		mu.nw = 1;
	}
	msk_model_add_muscle(m, &mu);
	return m;
}

static double L_straight(double q) { return sqrt(P_ * P_ + S_ * S_ - 2 * P_ * S_ * cos(q)); }
static double r_straight(double q) { return -P_ * S_ * sin(q) / L_straight(q); }

static void test_straight(void)
{
	msk_model *m = pin_model(0);
	double q, maxe_L = 0, maxe_r = 0, maxe_h = 0;
	int mus = 0;
	ok(m != NULL, "pin model built");
	if (!m) return;
	for (q = -170 * DEG; q <= 170 * DEG; q += 5 * DEG) {
		double qq = q, L = msk_path_length(m, 0, 0, &qq);
		double r = msk_path_moment_arm(m, 0, 0, 0, &qq), r2 = NAN;
		msk_iso_eval(m, 0, &qq, 1, 0, 1, &mus, &r2, NULL, NULL, NULL, NULL);
		maxe_L = fmax(maxe_L, fabs(L - L_straight(q)));
		maxe_r = fmax(maxe_r, fabs(r - r_straight(q)));
		maxe_h = fmax(maxe_h, fabs(r2 - r_straight(q)));
	}
	near(maxe_L, 0, 1e-12, "straight path: length = law of cosines, -170..170 deg");
	/* truncation h^4 max|L^(5)|/30 with max|L^(5)| < 0.5 m: 1e-12 m (h = 1e-3),
	 * 5e-9 m... for h = 0.5 deg 1e-10 m; rounding 3 eps L / h: 1e-13 m */
	{
		/* truncation of the fourth-order central difference: h^4 |L^(5)| / 30;
		 * L^(5) of the closed form by a sixth-point fifth difference (d = 0.005) */
		double l5 = 0, d = 0.005, hh = MSK_ISO_H_DEFAULT;
		for (q = -170 * DEG; q <= 170 * DEG; q += 5 * DEG) {
			double f5 = (L_straight(q + 3 * d) - 4 * L_straight(q + 2 * d) + 5 * L_straight(q + d)
			             - 5 * L_straight(q - d) + 4 * L_straight(q - 2 * d) - L_straight(q - 3 * d)) / (2 * pow(d, 5));
			l5 = fmax(l5, fabs(f5));
		}
		near(maxe_r, 0, 1.5 * pow(1e-3, 4) * l5 / 30 + 1e-11, "msk_path_moment_arm (h = 1e-3) vs -p s sin q / L (max |L5| %.3g m)", l5);
		near(maxe_h, 0, 1.5 * pow(hh, 4) * l5 / 30 + 1e-11, "half-degree scheme (msk_iso_eval) within h^4 |L5|/30 of -p s sin q / L");
		ok(maxe_h > 0.05 * pow(hh, 4) * l5 / 30, "and the bound is not loose by more than 20x (the error is truncation)");
	}
	{
		/* a 10 deg step must show the h^4 truncation: the test can fail */
		double qq = 60 * DEG, r10;
		msk_iso_eval(m, 0, &qq, 1, 10 * DEG, 1, &mus, &r10, NULL, NULL, NULL, NULL);
		ok(fabs(r10 - r_straight(qq)) > 100 * maxe_h, "a 10 deg step is visibly worse (%.3g m)", fabs(r10 - r_straight(qq)));
	}
	{
		/* isometric: at q* = 60 deg the MTU length is lts (1.033) + lopt */
		double qs = 60 * DEG, Ls = L_straight(qs), r, ma, mp;
		int st;
		m->mus[0].lopt = 0.05;
		m->mus[0].lts = (Ls - m->mus[0].lopt) / 1.033;
		ok(msk_iso_eval(m, 0, &qs, 1, 0, 1, &mus, &r, NULL, &ma, &mp, &st) == 0 && st == 0, "iso eval at q*");
		near(ma + mp, r_straight(qs) * 1000, 1e-6 * 1000 * 0.05, "isometric moment = r f0 at optimal fibre length, tendon at 3.3 %%");
		near(mp, 0, 1e-9, "no passive moment at optimal fibre length");
		ok(ma + mp < 0, "sign: the MTU lengthens with q, so its moment is negative (%g N m)", ma + mp);
		{
			/* a = 0 where L = lts + lopt: tendon at slack, fibre at optimal: no force */
			double L1 = m->mus[0].lts + m->mus[0].lopt;
			double q1 = acos((P_ * P_ + S_ * S_ - L1 * L1) / (2 * P_ * S_));
			msk_iso_eval(m, 0, &q1, 0, 0, 1, &mus, &r, NULL, &ma, &mp, &st);
			near(ma, 0, 0, "a = 0: no active moment");
			near(mp, 0, 1e-6, "a = 0 at L = lts + lopt (%.2f deg): no passive moment", q1 / DEG);
			msk_iso_eval(m, 0, &qs, 0, 0, 1, &mus, &r, NULL, &ma, &mp, &st);
			ok(mp < 0 && mp > r_straight(qs) * 1000, "a = 0 at q*: passive moment between 0 and r f0 (%g N m)", mp);
		}
	}
	msk_model_free(m);
}

static void test_cylinder(void)
{
	msk_model *m = pin_model(1);
	double th = acos(R_ / P_) + acos(R_ / S_), q, maxe_L = 0, maxe_r = 0, maxe_s = 0;
	int n = 0;
	ok(m != NULL, "cylinder model built");
	if (!m) return;
	for (q = th + 2 * DEG; q <= 175 * DEG; q += 1 * DEG, n++) {
		double qq = q, L = msk_path_length(m, 0, 0, &qq), r = msk_path_moment_arm(m, 0, 0, 0, &qq);
		double La = sqrt(P_ * P_ - R_ * R_) + sqrt(S_ * S_ - R_ * R_) + R_ * (q - th);
		maxe_L = fmax(maxe_L, fabs(L - La));
		maxe_r = fmax(maxe_r, fabs(r + R_));
	}
	for (q = 5 * DEG; q <= th - 2 * DEG; q += 1 * DEG) {
		double qq = q;
		maxe_s = fmax(maxe_s, fabs(msk_path_length(m, 0, 0, &qq) - L_straight(q)));
	}
	ok(n > 50, "wrapping range %.1f..175 deg (%d angles)", th / DEG, n);
	near(maxe_L, 0, 1e-9, "cylinder concentric with the axis: L = tangents + R (q - q0)");
	near(maxe_r, 0, 1e-8, "cylinder concentric with the axis: moment arm = -R");
	near(maxe_s, 0, 1e-12, "below the wrap angle the path is straight");
	{
		/* r continuous through the wrap onset (the straight path is tangent there) */
		double qa = th - 0.05 * DEG, qb = th + 0.05 * DEG;
		double ra = msk_path_moment_arm(m, 0, 0, 0, &qa), rb = msk_path_moment_arm(m, 0, 0, 0, &qb);
		near(ra, rb, 2e-4, "moment arm continuous at the wrap onset (%.5f, %.5f)", ra, rb);
	}
	msk_model_free(m);
}

/* The pin model with a round ellipsoid of radius re centred at c on ground,
 * P at pp on ground, S at radius s on the child; segs: pathwrap allseg
 * (1: msk's rules, lifting; 0: OpenSim's). */
static msk_model *ell_model(const double c[3], double re, const double pp[3], double s, int segs)
{
	msk_model *m = pin_model(0);
	msk_wrap w;
	msk_pathwrap pw;
	if (!m) return NULL;
	memset(&w, 0, sizeof w);
	memset(&pw, 0, sizeof pw);
	snprintf(w.name, sizeof w.name, "ell");
	w.type = MSK_WRAP_ELLIPSOID; w.body = 0;
	memcpy(w.trans, c, sizeof w.trans);
	w.dim[0] = w.dim[1] = w.dim[2] = re;
	w.quad_axis = -1; w.quad_sign = 1; w.active = 1;
	pw.wrap = 0; pw.method = MSK_WRAP_HYBRID; pw.range[0] = pw.range[1] = -1; pw.allseg = segs;
	if (msk_model_add_wrap(m, &w) || msk_model_add_pathwrap(m, &pw)) { msk_model_free(m); return NULL; }
	memcpy(m->pt[0].loc, pp, sizeof m->pt[0].loc);
	m->pt[1].loc[0] = s;
	m->mus[0].w0 = 0; m->mus[0].nw = 1;
	return m;
}

static void test_lift(void)
{
	const double re = 0.09, c0[3] = { 0, 0, 0 }, pp[3] = { P_, 0, 0 };
	double q0 = acos(re / P_), q, eL = 0, er = 0, eLs = 0, ers = 0, eo = 0;
	msk_model *m = ell_model(c0, re, pp, S_, 1), *mo = ell_model(c0, re, pp, S_, 0);
	int nw = 0, ns = 0;
	ok(m && mo, "round ellipsoid models built (S at %.2f m inside radius %.2f m)", S_, re);
	if (!m || !mo) { msk_model_free(m); msk_model_free(mo); return; }
	for (q = q0 + 1 * DEG; q <= 170 * DEG; q += 1 * DEG, nw++) {
		double qq = q;
		eL = fmax(eL, fabs(msk_path_length(m, 0, 0, &qq) - (sqrt(P_ * P_ - re * re) + re * (q - q0))));
		er = fmax(er, fabs(msk_path_moment_arm(m, 0, 0, 0, &qq) + re));
	}
	for (q = -q0 + 1 * DEG; q <= q0 - 1 * DEG; q += 1 * DEG, ns++) {
		double qq = q, D = sqrt(P_ * P_ + re * re - 2 * P_ * re * cos(q));
		eLs = fmax(eLs, fabs(msk_path_length(m, 0, 0, &qq) - (D + (re - S_) * (P_ * cos(q) - re) / D)));
		ers = fmax(ers, fabs(msk_path_moment_arm(m, 0, 0, 0, &qq) + P_ * re * sin(q) / D));
	}
	for (q = -170 * DEG; q <= 170 * DEG; q += 5 * DEG) {
		double qq = q;
		eo = fmax(eo, fabs(msk_path_length(mo, 0, 0, &qq) - L_straight(q)));
	}
	near(eL, 0, 1e-9, "lifted end, wrapped (%d angles): L = sqrt(p^2 - Re^2) + Re (q - q0)", nw);
	near(er, 0, 1e-8, "lifted end, wrapped: moment arm = -Re");
	near(eLs, 0, 1e-9, "lifted end, straight (%d angles): L = D + (Re - s)(p cos q - Re)/D", ns);
	near(ers, 0, 1e-8, "lifted end, straight: moment arm = -p Re sin q / D");
	near(eo, 0, 1e-12, "OpenSim's rule (segments first): S inside, straight P-S");
	msk_model_free(m);
	msk_model_free(mo);
	{
		/* ball of radius rb at (cx, 0, 0), P = (cx, -py, 0): S (radius s from
		 * the pin axis) is inside for |q| < qc, cos qc = (s^2 + cx^2 - rb^2) / (2 s cx),
		 * and P-S runs through the ball there */
		const double rb = 0.03, cx = 0.06, py = 0.06, c1[3] = { cx, 0, 0 }, p1[3] = { cx, -py, 0 };
		double qc = acos((S_ * S_ + cx * cx - rb * rb) / (2 * S_ * cx)), h = 0.01 * DEG, jmax[2] = { 0, 0 }, at = 0, step = 0;
		int k, lim;
		msk_model *ml = ell_model(c1, rb, p1, S_, 1), *mf = ell_model(c1, rb, p1, S_, 0);
		ok(ml && mf, "off-axis ball models built (crossing at %.3f deg)", qc / DEG);
		if (ml && mf) {
			for (lim = 0; lim < 2; lim++) {
				msk_model *mm = lim ? mf : ml;
				double Lv[401], rmax = 0;
				for (k = 0; k <= 400; k++) {
					double qq = qc - 2 * DEG + k * h;
					Lv[k] = msk_path_length(mm, 0, 0, &qq);
				}
				for (k = 1; k < 400; k++) rmax = fmax(rmax, fabs(Lv[k + 1] - Lv[k - 1]) / (2 * h));
				for (k = 1; k <= 400; k++) {
					double d = fabs(Lv[k] - Lv[k - 1]) - 1.5 * rmax * h;
					if (d > jmax[lim]) {
						jmax[lim] = d;
						if (lim && k >= 2 && k < 400) {   /* the step less its neighbours' mean */
							at = qc - 2 * DEG + (k - 0.5) * h;
							step = (Lv[k] - Lv[k - 1]) - 0.5 * ((Lv[k - 1] - Lv[k - 2]) + (Lv[k + 1] - Lv[k]));
						}
					}
				}
				if (!lim) {
					/* and no moment-arm step: the slope changes smoothly (< 1 mm + 0.2 m/rad h) */
					double wr = 0;
					for (k = 2; k <= 400; k++) wr = fmax(wr, fabs((Lv[k] - Lv[k - 1]) - (Lv[k - 1] - Lv[k - 2])) / h);
					ok(wr < 1e-3 + 0.2 * h, "lifting: no moment-arm step through the crossing (max %.3g m)", wr);
				}
			}
			{
				/* OpenSim's jump at the crossing: tangent + arc from P to S on the ball, minus |P - S| */
				double sx = S_ * cos(qc), sy = S_ * sin(qc), dpc = py;
				double ang = acos(((0) * (sx - cx) + (-py) * sy) / (dpc * rb)) - acos(rb / dpc);
				double jump = sqrt(dpc * dpc - rb * rb) + rb * ang - hypot(sx - cx, sy + py);
				near(jmax[0], 0, 1e-9, "lifting: length continuous through the crossing (0.01 deg steps)");
				near(step, jump, 0.01 * jump, "OpenSim's rule jumps there by tangent + arc - chord = %.4f mm (found %.4f mm at %.3f deg)",
				     jump * 1e3, step * 1e3, at / DEG);
			}
		}
		msk_model_free(ml);
		msk_model_free(mf);
	}
}

/* Known wrap discontinuities of the default model, listed here as TAP TODO
 * lines, so that any NEW discontinuity still fails the test and a fixed one
 * is announced.  None is left:
 *   grac_r/knee_angle_r (48.25, 49.25 deg, GR_at_condyles_r) and
 *   semiten_r/knee_angle_r (33.5..35 deg, ST_at_condyles_r) jumped when the
 *   condyle wrap moved from one path segment to the next (OpenSim's
 *   one-segment rule); the default model wraps every crossing segment;
 *   glmax1_r/hip_rotation_r (+0.81 mm at -35.90 deg, Gmax_at_pelvis_r) was
 *   OpenSim's "end point inside the object: no wrap" rule: in the unscaled
 *   geometry (not in the scaled Arnold file, whose femur is scaled 4.8 %
 *   more than its pelvis) the femoral point enters the ellipsoid there; the
 *   default model lifts it onto the surface (lib/path.c, test_lift above);
 * and the same on the left leg (model.tsv wrap_segments all for both). */
static const char *known_jump[] = { NULL };

static int is_known(const char *mus, const char *coord)
{
	char buf[2 * MSK_NAME + 2];
	int i;
	snprintf(buf, sizeof buf, "%s/%s", mus, coord);
	for (i = 0; known_jump[i]; i++) if (!strcmp(buf, known_jump[i])) return 1;
	return 0;
}

static void test_default_sweep(void)
{
	int nknown_bad = 0, nknown = 0;
	msk_model *m = NULL;
	msk_err err;
	const char *san = getenv("MSK_SAN");
	double step = (san && !strcmp(san, "1") ? 1.0 : 0.25) * DEG;
	double *q, *L = NULL;
	msk_pose *P;
	int c, i, k, npair = 0, nbadL = 0, nbadr = 0;
	memset(&err, 0, sizeof err);
	if (msk_model_open("default", &m, &err)) {
		ok(0, "default model opens (MSK_SHAREDIR): %s", err.msg);
		return;
	}
	q = malloc(sizeof(double) * (size_t)m->ncoord);
	P = malloc(sizeof *P * (size_t)m->nbody);
	for (c = 0; c < m->ncoord; c++) {
		const msk_coord *cc = &m->coord[c];
		int nk, *mus = NULL, nm = 0;
		if (cc->indep >= 0 || cc->locked || cc->type != MSK_COORD_ROT) continue;
		mus = malloc(sizeof(int) * (size_t)m->nmus);
		for (i = 0; i < m->nmus; i++)
			if (!m->mus[i].placeholder && msk_path_crosses(m, 0, i, c)) mus[nm++] = i;
		nk = (int)floor((cc->hi - cc->lo) / step + 1e-9) + 1;
		free(L);
		L = malloc(sizeof(double) * (size_t)nk * (size_t)(nm ? nm : 1));
		for (k = 0; k < nk; k++) {
			msk_model_default_q(m, q);
			q[c] = cc->lo + k * step;
			msk_model_couple(m, q);
			msk_kin_poses(m, q, P);
			for (i = 0; i < nm; i++) {
				msk_path p;
				L[(size_t)k * nm + i] = msk_path_eval(m, 0, mus[i], q, P, &p) ? NAN : p.length;
			}
		}
		for (i = 0; i < nm; i++) {
			double rmax = 0, worstL = 0, worstr = 0, atL = 0, atr = 0, br = 1e-3 + 0.2 * step;
			int nan = 0;
			npair++;
			for (k = 1; k + 1 < nk; k++)
				rmax = fmax(rmax, fabs(L[(size_t)(k + 1) * nm + i] - L[(size_t)(k - 1) * nm + i]) / (2 * step));
			for (k = 1; k < nk; k++) {
				double d = L[(size_t)k * nm + i] - L[(size_t)(k - 1) * nm + i];
				if (!(d == d)) nan = 1;
				if (fabs(d) - 1.5 * rmax * step > worstL) { worstL = fabs(d) - 1.5 * rmax * step; atL = cc->lo + k * step; }
				if (k >= 2) {
					double d0 = L[(size_t)(k - 1) * nm + i] - L[(size_t)(k - 2) * nm + i];
					double jr = fabs(d - d0) / step;
					if (jr - br > worstr) { worstr = jr - br; atr = cc->lo + (k - 1) * step; }
				}
			}
			{
				int bad = nan || worstL > 1e-9 || worstr > 0, kn = is_known(m->mus[mus[i]].name, cc->name);
				nknown += kn;
				if (kn && bad) { nknown_bad++; printf("# TODO (known, reported) wrap discontinuity: %s over %s\n", m->mus[mus[i]].name, cc->name); }
				if (kn && !bad && step < 0.5 * DEG) printf("# %s over %s is smooth now: remove it from known_jump[]\n", m->mus[mus[i]].name, cc->name);
				if (kn) continue;
			}
			if (nan || worstL > 1e-9) {
				nbadL++;
				printf("# length jump: %s over %s at %.2f deg (excess %.3g m)%s\n", m->mus[mus[i]].name, cc->name, atL / DEG, worstL, nan ? " NaN" : "");
			}
			if (worstr > 0) {
				nbadr++;
				printf("# moment-arm jump: %s over %s near %.2f deg (|dr| %.3g m > %.3g m)\n", m->mus[mus[i]].name, cc->name, atr / DEG, worstr + br, br);
			}
		}
		free(mus);
	}
	ok(npair > 150, "%d muscle/coordinate pairs swept, step %.2f deg", npair, step / DEG);
	printf("# %d of %d known discontinuous pairs still discontinuous\n", nknown_bad, nknown);
	ok(nbadL == 0, "no length jump in any pair (%d pairs with one)", nbadL);
	ok(nbadr == 0, "no moment-arm jump in any pair (%d pairs with one)", nbadr);
	free(q); free(P); free(L);
	msk_model_free(m);
}

/* Jumps in one sweep L[k*stride] (k = 0..nk-1, step h), test_default_sweep's
 * criterion: a length step |dL| > 1.5 rmax h + 1e-9 m (rmax: the largest
 * central-difference slope of the sweep), a moment-arm step
 * |dL_k - dL_k-1| / h > 1 mm + 0.2 m/rad * h.  Returns the worst excesses
 * (*eL, m; *er, m) and where (*kL, *kr: index of the later point). */
static void sweep_jumps(const double *L, int nk, int stride, double h, double *eL, int *kL,
                        double *er, int *kr)
{
	double rmax = 0, br = 1e-3 + 0.2 * h;
	int k;
	*eL = *er = 0;
	*kL = *kr = -1;
	for (k = 1; k + 1 < nk; k++)
		rmax = fmax(rmax, fabs(L[(size_t)(k + 1) * stride] - L[(size_t)(k - 1) * stride]) / (2 * h));
	for (k = 1; k < nk; k++) {
		double d = L[(size_t)k * stride] - L[(size_t)(k - 1) * stride], x;
		if (!(d == d)) { *eL = INFINITY; *kL = k; continue; }
		x = fabs(d) - 1.5 * rmax * h - 1e-9;
		if (x > *eL) { *eL = x; *kL = k; }
		if (k >= 2) {
			double d0 = L[(size_t)(k - 1) * stride] - L[(size_t)(k - 2) * stride];
			x = fabs(d - d0) / h - br;
			if (x > *er) { *er = x; *kr = k - 1; }
		}
	}
}

/* 7. Combined hip postures (issue 3): every muscle crossing the right hip,
 *    each hip coordinate swept over its range at 0.1 deg (also under
 *    MSK_SAN=1: at 0.5 deg a ridge in a sweep's first step exceeds the
 *    length criterion's slope allowance) with the other two hip coordinates on a 5 x 5 grid
 *    over their ranges (ends included), knee_angle_r 0 and, for the
 *    muscles crossing the knee, 60 deg; the other coordinates at their
 *    defaults.  The same criterion as 6 (sweep_jumps); each step found is
 *    printed with its muscle, coordinate, posture and size.  The left leg
 *    is the mirror image (model.tsv) and is covered by 6. */
#define HG_N 5
/* Moment-arm steps known at combined hip postures (no length step; the
 * length assertion holds for every muscle), by muscle and swept coordinate,
 * with their causes:
 *   glmax1_r, glmax2_r: the path changes side over Gmax_at_pelvis_r where
 *     the muscle line runs across the ellipsoid (hip flexion 82-120 deg with
 *     rotation -40..0, or adduction -50..30 at flexion 120): a ridge, the
 *     same length on either side (msk's rule, lib/wrap.c ell_c1: the shorter
 *     of OpenSim's two Frans branches; OpenSim's own switch jumped by up to
 *     0.98 mm), so the moment arm changes there (glmax2 -9.1 -> +0.5 cm,
 *     glmax1 -3.6 -> +0.8 cm); and, at hip flexion -30 deg, the corner of
 *     the lifting rule where the path from a lifted point stops touching
 *     the surface (0.3 -> 0.1 cm);
 *   addmagProx_r over hip_rotation_r: the same ridge over
 *     AMprox_at_femshaft_r (the two Frans branches equally long at rotation
 *     33.9736 deg, flexion -30, adduction -10: -0.18 -> +0.02 cm).
 * The fan steps of addmagMid_r/addmagProx_r (OpenSim's 298-blade sum over
 * AMmid/AMprox_at_femshaft_r, 3-10 um where the chord's medial-disk
 * crossing passed a sample; 17 sweeps) are gone with msk's continuous fan
 * (lib/wrap.c fan_cont; test_fan). */
static const struct { const char *mus, *coord; } hg_known_r[] = {
	{ "glmax1_r", "hip_flexion_r" }, { "glmax1_r", "hip_adduction_r" }, { "glmax1_r", "hip_rotation_r" },
	{ "glmax2_r", "hip_flexion_r" }, { "glmax2_r", "hip_adduction_r" }, { "glmax2_r", "hip_rotation_r" },
	{ "addmagProx_r", "hip_rotation_r" }, { NULL, NULL }
};

static int hg_known(const char *mus, const char *coord)
{
	int i;
	for (i = 0; hg_known_r[i].mus; i++)
		if (!strcmp(mus, hg_known_r[i].mus) && !strcmp(coord, hg_known_r[i].coord)) return 1;
	return 0;
}

static void test_hip_grid(void)
{
	static const char *hipn[3] = { "hip_flexion_r", "hip_adduction_r", "hip_rotation_r" };
	static const double knees[2] = { 0, 60 };
	msk_model *m = NULL;
	msk_err err;
	double h = 0.1 * DEG, *q = NULL, *L = NULL;      /* also under MSK_SAN=1 (~13 s) */
	msk_pose *P = NULL, *P0 = NULL;
	int hc[3], kc, *mus = NULL, *xk = NULL, nm = 0, s, g, kv, i, k, nsweep = 0, nbadL = 0, nbadr = 0, nknownr = 0;
	memset(&err, 0, sizeof err);
	if (msk_model_open("default", &m, &err)) {
		ok(0, "default model opens (MSK_SHAREDIR): %s", err.msg);
		return;
	}
	for (i = 0; i < 3; i++) hc[i] = msk_model_coord(m, hipn[i]);
	kc = msk_model_coord(m, "knee_angle_r");
	if (hc[0] < 0 || hc[1] < 0 || hc[2] < 0 || kc < 0) {
		ok(0, "default model has the right hip and knee coordinates");
		msk_model_free(m);
		return;
	}
	q = malloc(sizeof(double) * (size_t)m->ncoord);
	P = malloc(sizeof *P * (size_t)m->nbody);
	P0 = malloc(sizeof *P0 * (size_t)m->nbody);
	mus = malloc(sizeof(int) * (size_t)m->nmus);
	xk = malloc(sizeof(int) * (size_t)m->nmus);
	for (i = 0; i < m->nmus; i++)
		if (!m->mus[i].placeholder && (msk_path_crosses(m, 0, i, hc[0]) || msk_path_crosses(m, 0, i, hc[1]) ||
		                               msk_path_crosses(m, 0, i, hc[2]))) {
			xk[nm] = msk_path_crosses(m, 0, i, kc);
			mus[nm++] = i;
		}
	for (s = 0; s < 3; s++) {
		const msk_coord *cs = &m->coord[hc[s]];
		int nk = (int)floor((cs->hi - cs->lo) / h + 1e-9) + 1, o1 = hc[(s + 1) % 3], o2 = hc[(s + 2) % 3];
		free(L);
		L = malloc(sizeof(double) * (size_t)nk * (size_t)nm);
		for (g = 0; g < HG_N * HG_N; g++)
			for (kv = 0; kv < 2; kv++) {
				const msk_coord *c1 = &m->coord[o1], *c2 = &m->coord[o2];
				msk_model_default_q(m, q);
				q[o1] = c1->lo + (c1->hi - c1->lo) * (g / HG_N) / (HG_N - 1);
				q[o2] = c2->lo + (c2->hi - c2->lo) * (g % HG_N) / (HG_N - 1);
				q[kc] = knees[kv] * DEG;
				for (k = 0; k < nk; k++) {
					q[hc[s]] = cs->lo + k * h;
					msk_model_couple(m, q);
					if (k == 0) { msk_kin_poses(m, q, P0); memcpy(P, P0, sizeof *P * (size_t)m->nbody); }
					else msk_kin_poses_c(m, q, hc[s], P0, P);
					for (i = 0; i < nm; i++) {
						msk_path p;
						if (kv && !xk[i]) continue;
						L[(size_t)k * nm + i] = msk_path_eval(m, 0, mus[i], q, P, &p) ? NAN : p.length;
					}
				}
				for (i = 0; i < nm; i++) {
					double eL, er;
					int kL, kr;
					if (kv && !xk[i]) continue;
					nsweep++;
					sweep_jumps(L + i, nk, nm, h, &eL, &kL, &er, &kr);
					if (kL >= 0) {
						nbadL++;
						printf("# length step: %s over %s at %.2f -> %.2f deg, %s %.2f %s %.2f knee %.0f deg:"
						       " dL %.4g mm (%.4g mm beyond the criterion)\n", m->mus[mus[i]].name, cs->name,
						       (cs->lo + (kL - 1) * h) / DEG, (cs->lo + kL * h) / DEG, c1->name, q[o1] / DEG,
						       c2->name, q[o2] / DEG, knees[kv],
						       1e3 * (L[(size_t)kL * nm + i] - L[(size_t)(kL - 1) * nm + i]), 1e3 * eL);
					}
					if (kr >= 0) {
						if (hg_known(m->mus[mus[i]].name, cs->name)) nknownr++;
						else nbadr++;
						printf("# moment-arm step%s: %s over %s at %.2f deg, %s %.2f %s %.2f knee %.0f deg:"
						       " -dL/dq %.4g -> %.4g cm\n", hg_known(m->mus[mus[i]].name, cs->name) ? " (known)" : "",
						       m->mus[mus[i]].name, cs->name,
						       (cs->lo + kr * h) / DEG, c1->name, q[o1] / DEG, c2->name, q[o2] / DEG, knees[kv],
						       -1e2 * (L[(size_t)kr * nm + i] - L[(size_t)(kr - 1) * nm + i]) / h,
						       -1e2 * (L[(size_t)(kr + 1) * nm + i] - L[(size_t)kr * nm + i]) / h);
					}
				}
			}
	}
	ok(nm >= 20 && nsweep > 3 * HG_N * HG_N * nm, "%d muscles crossing the right hip, %d sweeps at %.2f deg", nm,
	   nsweep, h / DEG);
	ok(nbadL == 0, "combined hip postures: no length step (%d sweeps with one)", nbadL);
	printf("# %d sweeps with a known moment-arm step (hg_known_r[])\n", nknownr);
	ok(nbadr == 0, "combined hip postures: no moment-arm step outside hg_known_r[] (%d sweeps with one)", nbadr);
	free(q); free(P); free(P0); free(L); free(mus); free(xk);
	msk_model_free(m);
}

/* 8. msk's continuous fan (issue 3; lib/wrap.c fan_cont).  OpenSim's hybrid
 *    plane sums 298 blades along the chord of an ellipsoid; one blade flips
 *    where the chord's crossing of the medial disk passes it, and the length
 *    jumps.  (a) At the default model's former steps (addmagMid_r/
 *    addmagProx_r over AMmid/AMprox_at_femshaft_r), 1e-4 deg steps over
 *    +-0.01 deg: msk's length has no step (the largest deviation of a
 *    difference from its neighbours' mean is at rounding level, < 1e-11 m;
 *    a smooth length gives ~L'' h^2 ~ 1e-13 m), while the same muscle with
 *    OpenSim's rules (pathwrap allseg 0, as an imported model) still steps
 *    by 3-10 um there, and msk's length stays within that step of OpenSim's
 *    (the integral is the sum less its sawtooth).  (b) A chord swept over an
 *    AMmid-sized ellipsoid (0.0214 x 0.12 x 0.031 m, line direction with
 *    every |component| < 0.7073: the fan alone sets the plane), across ~40
 *    samples (ts N 162 -> 201) and the rim of the disk: the step statistic
 *    (a third difference) falls as h^3 when h is quartered (no jump) for
 *    msk's rule and stays (a jump, 0.4 mm here) for OpenSim's; and msk's
 *    Gauss-Kronrod quadrature against the composite midpoint rule of
 *    MSK_WRAP_SAMPLED (2048 cells per piece). */
static double step_stat(const double *L, int n, int *at)
{
	double m = 0;
	int k;
	*at = -1;
	for (k = 1; k + 2 < n; k++) {
		double d0 = L[k] - L[k - 1], d1 = L[k + 1] - L[k], d2 = L[k + 2] - L[k + 1], x = fabs(d1 - 0.5 * (d0 + d2));
		if (x > m) { m = x; *at = k; }
	}
	return m;
}

static void test_fan(void)
{
	static const struct { const char *mus, *coord, *o1, *o2; double v1, v2, at; } C[3] = {
		{ "addmagMid_r", "hip_rotation_r", "hip_flexion_r", "hip_adduction_r", -30, -50, 39.5484 },
		{ "addmagMid_r", "hip_flexion_r", "hip_rotation_r", "hip_adduction_r", 40, -50, -29.2138 },
		{ "addmagProx_r", "hip_rotation_r", "hip_flexion_r", "hip_adduction_r", -30, -50, 33.6654 },
	};
	enum { NF = 201 };
	msk_model *m = NULL, *mo = NULL;
	msk_err err;
	double *q = NULL, L[2][NF];
	int c, k, v;
	memset(&err, 0, sizeof err);
	if (msk_model_open("default", &m, &err) || msk_model_open("default", &mo, &err)) {
		ok(0, "default model opens (MSK_SHAREDIR): %s", err.msg);
		msk_model_free(m);
		return;
	}
	for (k = 0; k < mo->npw; k++) mo->pw[k].allseg = 0;    /* OpenSim's rules */
	q = malloc(sizeof(double) * (size_t)m->ncoord);
	for (c = 0; c < 3 && q; c++) {
		int mu = msk_model_muscle(m, C[c].mus), ic = msk_model_coord(m, C[c].coord);
		int i1 = msk_model_coord(m, C[c].o1), i2 = msk_model_coord(m, C[c].o2), ka, kb;
		double h = 1e-4 * DEG, q0 = C[c].at * DEG - 100 * h, sm, so, dmax = 0;
		if (mu < 0 || ic < 0 || i1 < 0 || i2 < 0) { ok(0, "%s, %s in the default model", C[c].mus, C[c].coord); continue; }
		for (v = 0; v < 2; v++)
			for (k = 0; k < NF; k++) {
				msk_model_default_q(m, q);
				q[i1] = C[c].v1 * DEG;
				q[i2] = C[c].v2 * DEG;
				q[ic] = q0 + k * h;
				msk_model_couple(m, q);
				L[v][k] = msk_path_length(v ? mo : m, 0, mu, q);
				if (v) dmax = fmax(dmax, fabs(L[1][k] - L[0][k]));
			}
		sm = step_stat(L[0], NF, &ka);
		so = step_stat(L[1], NF, &kb);
		ok(sm < 1e-11, "continuous fan: %s over %s at %.4f deg (%s %g, %s %g): no length step (max %.2g m)",
		   C[c].mus, C[c].coord, C[c].at, C[c].o1, C[c].v1, C[c].o2, C[c].v2, sm);
		ok(so > 3e-6 && so < 1.2e-5 && fabs((q0 + (kb + 0.5) * h) / DEG - C[c].at) < 3e-4,
		   "OpenSim's fan sum (allseg 0) steps there: %.2f um at %.4f deg", 1e6 * so, (q0 + (kb + 0.5) * h) / DEG);
		ok(dmax <= so, "msk's length within OpenSim's step of OpenSim's (%.2f um)", 1e6 * dmax);
	}
	free(q);
	msk_model_free(m);
	msk_model_free(mo);
	{
		msk_wrap w;
		double e[3] = { 1, 0.9, 0.8 }, ne = sqrt(1 + 0.81 + 0.64), za = 0.001, zb = 0.02, st[2][2], dref = 0;
		int n[2] = { 1001, 4001 }, r, meth[2] = { MSK_WRAP_HYBRID | MSK_WRAP_CONT, MSK_WRAP_HYBRID }, at;
		double *Lw = malloc(sizeof(double) * 4001);
		memset(&w, 0, sizeof w);
		w.type = MSK_WRAP_ELLIPSOID; w.dim[0] = 0.0214; w.dim[1] = 0.12; w.dim[2] = 0.031;
		w.quad_axis = -1; w.quad_sign = 1; w.active = 1;
		for (k = 0; k < 3; k++) e[k] /= ne;
		for (v = 0; v < 2 && Lw; v++)
			for (r = 0; r < 2; r++) {
				for (k = 0; k < n[r]; k++) {
					double X0[3] = { 0, 0.05, za + (zb - za) * k / (n[r] - 1) }, p[3], s[3];
					msk_wrapres res;
					int j;
					for (j = 0; j < 3; j++) { p[j] = X0[j] - 0.1 * e[j]; s[j] = X0[j] + 0.1 * e[j]; }
					msk_wrap_path(&w, meth[v], p, s, &res);
					Lw[k] = res.wrapped ? res.len : NAN;
					if (v == 0 && r == 0 && k % 5 == 0) {
						msk_wrapres rs;
						msk_wrap_path(&w, meth[v] | MSK_WRAP_SAMPLED, p, s, &rs);
						dref = fmax(dref, fabs(rs.len - res.len));
					}
				}
				st[v][r] = step_stat(Lw, n[r], &at);
			}
		free(Lw);
		ok(st[0][1] < st[0][0] / 16, "continuous fan over a swept chord: step statistic %.2g -> %.2g m at h/4 (smooth: /64)",
		   st[0][0], st[0][1]);
		ok(st[1][1] > 1e-4 && st[1][1] > st[1][0] / 2, "OpenSim's fan over the same sweep: %.3g -> %.3g m (a jump stays)",
		   st[1][0], st[1][1]);
		near(dref, 0, 5e-9, "continuous fan: Gauss-Kronrod against the midpoint rule of 2 x 2048 cells (max |dL|)");
	}
}

int main(void)
{
	test_straight();
	test_cylinder();
	test_lift();
	test_default_sweep();
	test_hip_grid();
	test_fan();
	return tap_done();
}
