/* muscle.c -- the Hill-type muscle-tendon unit (paper eq. 1-3) and the knee
 * ligament law (paper eq. 4-5), each law written once.
 *
 * Curves (all normalised: lengths by lopt, forces by f0, velocities by
 * vmax*lopt, tendon by its strain (L^T - lts)/lts):
 *
 *  Active force-length (Thelen 2003), a Gaussian, C-infinity:
 *      F^L(l) = exp(-(l - 1)^2 / gamma)
 *  Passive force-length (Thelen 2003), for l >= 1 + pe_blend:
 *      F^PE(l) = (exp(kPE (l - 1) / e0M) - 1) / (exp(kPE) - 1),  F^PE(1 + e0M) = 1
 *    0 for l <= 1.  Thelen's curve has a slope jump at l = 1 (0.124); here it
 *    is replaced on [1, 1 + pe_blend] by the cubic Hermite that starts with
 *    value 0 and slope 0 and meets the exponential with its value and slope,
 *    so the curve is C1.  It stays within 0.001 f0 of Thelen's (0.0009 at most).
 *  Tendon force-strain (Thelen 2003, as in OpenSim's Thelen2003Muscle):
 *      toe    F^T(e) = FToe (exp(kToe e / eToe) - 1) / (exp(kToe) - 1), 0 < e <= eToe
 *      linear F^T(e) = FToe + klin (e - eToe),                         e > eToe
 *    with eToe = 99 e0T e^3 / (166 e^3 - 67) (for kToe = 3; = 0.6086 e0T; Thelen rounds it to
 *    0.609 e0T) and klin = (1 - FToe) / (e0T - eToe): these are the exact values
 *    that make the curve C1 at eToe AND give F^T(e0T) = 1 exactly, e0T = 0.033
 *    (the paper's 3.3 % strain at F0).  The paper calls the tendon linear;
 *    we keep Thelen's exponential toe below F = 0.33, and, as for the passive
 *    curve, a cubic Hermite on [0, t_blend eToe] removes the slope jump at
 *    e = 0 (C1; at most 0.0008 f0 from Thelen's toe).  F^T = 0 for e <= 0.
 *  Force-velocity (Hill 1938 hyperbola in the form of Thelen 2003,
 *    written for a = 1, so that F^M = a F^L F^V + F^PE is the paper's eq. 3):
 *      shortening  F^V(v) = (1 + v) / (1 - v / Af),              -1 <= v <= 0
 *      lengthening F^V(v) = (1 + Kv Flen v) / (1 + Kv v),        0 <= v <= vth
 *      Kv = (1 + 1/Af) / (Flen - 1)
 *    Thelen uses twice the shortening slope at v = 0 for lengthening
 *    (Kv = (2 + 2/Af)/(Flen - 1)), a kink; here both sides have the slope
 *    1 + 1/Af at v = 0, so F^V is C1, as Millard 2013's curve is.  Thelen's
 *    activation-dependent vmax (0.25 + 0.75 a) is not used: eq. 3 of the
 *    paper is multiplicative.  Beyond F^V = fv_thresh * Flen (lengthening)
 *    and below v = -1 (shortening faster than vmax) the curve continues
 *    linearly with its end slope (OpenSim's linear extrapolation of the
 *    Thelen curve), so F^V is strictly increasing on the whole real line.
 *  Inverse force-velocity (forward dynamics).  The fibre velocity solves
 *      a F^L F^V(v) + F^PE + d v = F^T / cos(alpha)
 *    This is Millard 2013's damped equilibrium: the left side is strictly
 *    increasing in v with slope >= a F^L min F^V' + d > 0 whenever d > 0, so
 *    it has exactly one root for every force, activation (even a = 0) and
 *    F^L; it is solved by a bracketed Newton iteration.  With d = 0 it is the
 *    closed-form inverse of the piecewise curve above (defined for every
 *    force thanks to the linear extensions), needing a F^L > 0.
 *  Pennation: constant fibre thickness h = lopt sin(alpha0) (Zajac 1989),
 *    sin(alpha) = h / L^M, capped at acos(0.1) = 84.3 deg through the
 *    shortest fibre max(0.01 lopt, h / sin(acos 0.1)) (OpenSim's limits).
 *
 * Constant values: Thelen 2003 (J Biomech Eng 125:70-77) gives the curve
 * forms and kToe = 3, FToe = 0.33; the numbers gamma = 0.5, kPE = 4,
 * e0M = 0.6, Af = 0.3, Flen = 1.8, e0T = 0.033 are the Thelen2003Muscle
 * values in OpenSim's gait2392_thelen2003muscle.osim (opensim-models), the
 * same model whose vmax = 10 lopt/s and tau 0.01/0.04 s msk uses by default;
 * e0T = 0.033 is also the paper's tendon strain at F0 (and Zajac 1989's).
 */
#include <float.h>
#include <math.h>

#include "msk.h"

static const struct {
	double fl_gamma;      /* active F-L Gaussian width (gait2392 KshapeActive) */
	double pe_k;          /* passive shape factor kPE (gait2392 KshapePassive) */
	double pe_e0;         /* passive strain at F0, e0M (gait2392 FmaxMuscleStrain) */
	double pe_blend;      /* C1 cubic blend width above l = 1, lopt (msk) */
	double t_e0;          /* tendon strain at F0 (paper: 3.3 %; gait2392 FmaxTendonStrain) */
	double t_ktoe;        /* toe shape factor (Thelen 2003) */
	double t_ftoe;        /* force at the end of the toe (Thelen 2003) */
	double t_blend;       /* C1 cubic blend width at slack, fraction of eToe (msk) */
	double fv_af;         /* Hill shape factor Af (gait2392) */
	double fv_flen;       /* max lengthening force Flen (gait2392) */
	double fv_thresh;     /* linear beyond fv_thresh*Flen (OpenSim fv_linear_extrap_threshold) */
	double cos_alpha_min; /* cos of the largest pennation (OpenSim: 0.1) */
	double lm_min_n;      /* shortest fibre, lopt (OpenSim Thelen2003Muscle: 0.01) */
	double lig_el;        /* ligament transition strain (paper, Blankevoort 1991) */
} C = {
	.fl_gamma = 0.5,
	.pe_k = 4.0,
	.pe_e0 = 0.6,
	.pe_blend = 0.05,
	.t_e0 = 0.033,
	.t_ktoe = 3.0,
	.t_ftoe = 0.33,
	.t_blend = 0.1,
	.fv_af = 0.3,
	.fv_flen = 1.8,
	.fv_thresh = 0.95,
	.cos_alpha_min = 0.1,
	.lm_min_n = 0.01,
	.lig_el = 0.03
};

/* residual tolerance of the static equilibrium, normalised by f0 */
#define EQ_TOL 1e-9
#define MAXIT 200

/* cubic Hermite on [0, w] from (0, 0, slope 0) to (G, slope G1) at x = w */
static double hermite0(double x, double w, double G, double G1, double *d)
{
	double t = x / w;
	double h01 = t * t * (3.0 - 2.0 * t), h11 = t * t * (t - 1.0);
	if (d)
		*d = (6.0 * t * (1.0 - t) * G) / w + (t * (3.0 * t - 2.0)) * G1;
	return h01 * G + h11 * w * G1;
}

/* ---------------------------------------------------------------- curves */

double msk_mtu_fl(double lm_n, double *d)
{
	double x = lm_n - 1.0, f = exp(-x * x / C.fl_gamma);
	if (d)
		*d = -2.0 * x / C.fl_gamma * f;
	return f;
}

/* Thelen's passive exponential for x = l - 1 >= 0 */
static double pe_exp(double x, double *d)
{
	double den = expm1(C.pe_k), s = C.pe_k / C.pe_e0;
	if (d) {
		/* one exponential for both (x >= pe_blend here: no cancellation) */
		double E = exp(s * x);
		*d = s * E / den;
		return (E - 1.0) / den;
	}
	return expm1(s * x) / den;
}

double msk_mtu_fpe(double lm_n, double *d)
{
	double x = lm_n - 1.0;
	if (!(x > 0.0)) {
		if (d)
			*d = x <= 0.0 ? 0.0 : NAN;
		return x <= 0.0 ? 0.0 : NAN;
	}
	if (x >= C.pe_blend)
		return pe_exp(x, d);
	double G1, G = pe_exp(C.pe_blend, &G1);
	return hermite0(x, C.pe_blend, G, G1, d);
}

static double tendon_etoe(void)
{
	/* slope of the toe at eToe is c / eToe; the linear part with that slope
	 * reaches 1 at e0T when e0T / eToe = 1 + (1 - FToe) / c.  For kToe = 3,
	 * FToe = 0.33 this is OpenSim's 99 e0T e^3 / (166 e^3 - 67). */
	double c = C.t_ftoe * C.t_ktoe * exp(C.t_ktoe) / expm1(C.t_ktoe);
	return C.t_e0 / (1.0 + (1.0 - C.t_ftoe) / c);
}

/* Thelen's toe for 0 <= e <= eToe */
static double t_toe(double e, double etoe, double *d)
{
	double den = expm1(C.t_ktoe), s = C.t_ktoe / etoe;
	if (d) {
		/* one exponential for both (e >= t_blend eToe here: s e >= 0.3,
		 * E - 1 loses under 2 bits) */
		double E = exp(s * e);
		*d = C.t_ftoe * s * E / den;
		return C.t_ftoe * (E - 1.0) / den;
	}
	return C.t_ftoe * expm1(s * e) / den;
}

double msk_mtu_ft(double strain, double *d)
{
	double etoe = tendon_etoe();
	if (!(strain > 0.0)) {
		if (d)
			*d = strain <= 0.0 ? 0.0 : NAN;
		return strain <= 0.0 ? 0.0 : NAN;
	}
	if (strain > etoe) {
		double klin = (1.0 - C.t_ftoe) / (C.t_e0 - etoe);
		if (d)
			*d = klin;
		return C.t_ftoe + (1.0 - C.t_ftoe) * ((strain - etoe) / (C.t_e0 - etoe));
	}
	double w = C.t_blend * etoe;
	if (strain >= w)
		return t_toe(strain, etoe, d);
	double G1, G = t_toe(w, etoe, &G1);
	return hermite0(strain, w, G, G1, d);
}

/* force-velocity constants */
static double fv_kv(void) { return (1.0 + 1.0 / C.fv_af) / (C.fv_flen - 1.0); }
static double fv_slope_short(void) { return C.fv_af / (1.0 + C.fv_af); } /* F^V'(-1) */
static double fv_vth(void)
{
	double y = C.fv_thresh * C.fv_flen;
	return (y - 1.0) / (fv_kv() * (C.fv_flen - y));
}
static double fv_slope_len(void) /* F^V'(vth) */
{
	double k = fv_kv(), q = 1.0 + k * fv_vth();
	return k * (C.fv_flen - 1.0) / (q * q);
}

double msk_mtu_fv(double v, double *d)
{
	double dd, f;
	if (v < -1.0) {
		dd = fv_slope_short();
		f = dd * (v + 1.0);
	} else if (v <= 0.0) {
		double q = 1.0 - v / C.fv_af;
		f = (1.0 + v) / q;
		dd = (1.0 + 1.0 / C.fv_af) / (q * q);
	} else {
		double k = fv_kv(), vth = fv_vth();
		if (v <= vth) {
			double q = 1.0 + k * v;
			f = (1.0 + k * C.fv_flen * v) / q;
			dd = k * (C.fv_flen - 1.0) / (q * q);
		} else {
			dd = fv_slope_len();
			f = C.fv_thresh * C.fv_flen + dd * (v - vth);
		}
	}
	if (d)
		*d = dd;
	return f;
}

double msk_mtu_fv_inv(double y, double *d)
{
	double v, fd;
	if (isnan(y)) {
		if (d)
			*d = NAN;
		return NAN;
	}
	if (y < 0.0) {
		v = -1.0 + y / fv_slope_short();
	} else if (y <= 1.0) {
		v = (y - 1.0) / (1.0 + y / C.fv_af);
	} else if (y <= C.fv_thresh * C.fv_flen) {
		v = (y - 1.0) / (fv_kv() * (C.fv_flen - y));
	} else {
		v = fv_vth() + (y - C.fv_thresh * C.fv_flen) / fv_slope_len();
	}
	msk_mtu_fv(v, &fd);
	if (d)
		*d = 1.0 / fd;
	return v;
}

/* ------------------------------------------------- a 1-D root finder */

typedef double (*fn1d)(double x, void *ctx, double *d);

/* Safeguarded Newton on a bracket: f(xn) <= 0 <= f(xp) (either order).
 * Newton steps that leave the bracket or do not halve the step are replaced
 * by bisection.  Stops when |f| <= ftol or the bracket cannot shrink.
 * Returns the last point; *fx its value. */
static double rtsafe(fn1d f, void *ctx, double xn, double xp, double x0,
                     double ftol, double *fx)
{
	double d, x = x0, fv, step_old = fabs(xp - xn), step = step_old;
	if (!(x > fmin(xn, xp) && x < fmax(xn, xp)))
		x = 0.5 * (xn + xp);
	fv = f(x, ctx, &d);
	for (int it = 0; it < MAXIT; it++) {
		if (fabs(fv) <= ftol)
			break;
		if (fv < 0)
			xn = x;
		else
			xp = x;
		double lo = fmin(xn, xp), hi = fmax(xn, xp);
		double xnew = d != 0.0 ? x - fv / d : NAN;
		if (xnew > lo && xnew < hi && fabs(2.0 * fv) <= fabs(step_old * d)) {
			step_old = step;
			step = fv / d;
		} else {
			step_old = step;
			xnew = lo + 0.5 * (hi - lo);
			step = x - xnew;
		}
		if (xnew == x || hi - lo <= 4.0 * DBL_EPSILON * fmax(fabs(lo), fabs(hi)))
			break;
		x = xnew;
		fv = f(x, ctx, &d);
	}
	*fx = fv;
	return x;
}

/* ---------------------------------------------------------------- MTU */

static int mu_ok(const msk_muscle *mu, int elastic)
{
	return mu && mu->f0 > 0.0 && mu->lopt > 0.0 && isfinite(mu->f0) && isfinite(mu->lopt)
	       && (elastic ? mu->lts > 0.0 : mu->lts >= 0.0) && isfinite(mu->lts)
	       && mu->alpha0 >= 0.0 && mu->alpha0 < acos(C.cos_alpha_min)
	       && mu->vmax > 0.0 && isfinite(mu->vmax)
	       && mu->damping >= 0.0 && isfinite(mu->damping);
}

static double clamp01(double a) { return a < 0.0 ? 0.0 : a > 1.0 ? 1.0 : a; }

static double height(const msk_muscle *mu) { return mu->lopt * sin(mu->alpha0); }

double msk_mtu_lm_min(const msk_muscle *mu)
{
	double smax = sqrt(1.0 - C.cos_alpha_min * C.cos_alpha_min);
	double a = C.lm_min_n * mu->lopt, b = height(mu) / smax;
	return a > b ? a : b;
}

/* fibre length projected on the tendon, lm cos(alpha) */
static double proj(double lm, double h) { return h > 0.0 ? sqrt(lm * lm - h * h) : lm; }

static void zero_out(msk_mtu_out *o)
{
	*o = (msk_mtu_out){0};
}

/* fill the geometric part of out for fibre length lm */
static void geom(const msk_muscle *mu, double lmt, double lm, msk_mtu_out *o)
{
	double h = height(mu), p = proj(lm, h);
	o->lm = lm;
	o->lm_n = lm / mu->lopt;
	o->alpha = atan2(h, p);
	o->lt = lmt - p;
	o->tendon_strain = mu->lts > 0.0 ? (o->lt - mu->lts) / mu->lts : 0.0;
}

struct eqctx { const msk_muscle *mu; double lmt, a, h; };

/* equilibrium residual F^T - (a F^L + F^PE) cos(alpha), normalised, and d/dlm */
static double eq_resid(double lm, void *vc, double *d)
{
	const struct eqctx *c = vc;
	const msk_muscle *mu = c->mu;
	double p = proj(lm, c->h), ca = p / lm;
	double e = (c->lmt - p - mu->lts) / mu->lts, dft;
	double ft = msk_mtu_ft(e, &dft);
	double dfl, dfp, ln = lm / mu->lopt;
	double fce = c->a * msk_mtu_fl(ln, &dfl) + msk_mtu_fpe(ln, &dfp);
	double dfce = (c->a * dfl + dfp) / mu->lopt;
	double dca = c->h * c->h / (lm * lm * p); /* d cos(alpha) / d lm */
	if (d)
		*d = -dft / (mu->lts * ca) - dfce * ca - fce * dca;
	return ft - fce * ca;
}

int msk_mtu_equilibrium(const msk_muscle *mu, double lmt, double a, msk_mtu_out *out)
{
	if (!out || !mu_ok(mu, 1) || !isfinite(lmt) || isnan(a))
		return MSK_EINVAL;
	zero_out(out);
	a = clamp01(a);
	struct eqctx c = { mu, lmt, a, height(mu) };
	double lo = msk_mtu_lm_min(mu), pmin = proj(lo, c.h);
	out->fv = 1.0;
	if (lmt - mu->lts <= pmin) { /* slack: no room for the tendon at slack length */
		geom(mu, lmt, lo, out);
		out->fl = msk_mtu_fl(out->lm_n, NULL);
		out->slack = 1;
		return MSK_OK;
	}
	double hi = sqrt((lmt - mu->lts) * (lmt - mu->lts) + c.h * c.h);
	double rlo = eq_resid(lo, &c, NULL), rhi = eq_resid(hi, &c, NULL);
	double lm, r;
	if (isnan(rlo) || isnan(rhi)) /* -inf (passive overflow at absurd lengths) still brackets */
		return MSK_ECONVERGE;
	if (rhi >= 0.0) { /* tendon exactly slack, fibre slack too (a = 0) */
		lm = hi;
		r = rhi;
	} else {
		if (rlo <= 0.0) {
			/* the fibre pulls harder than the tendon even at its shortest;
			 * look for a root further in before settling on the clamp */
			double xs = NAN;
			for (int i = 1; i < 64; i++) {
				double x = lo + (hi - lo) * i / 64.0;
				if (eq_resid(x, &c, NULL) > 0.0)
					xs = x;
			}
			if (isnan(xs)) {
				geom(mu, lmt, lo, out);
				double ca = cos(out->alpha);
				out->fl = msk_mtu_fl(out->lm_n, NULL);
				out->ft = msk_mtu_ft(out->tendon_strain, NULL) * mu->f0;
				out->fpas = msk_mtu_fpe(out->lm_n, NULL) * mu->f0;
				out->fm = out->ft / ca;
				out->fact = out->fm - out->fpas;
				out->clamped = 1;
				return MSK_OK;
			}
			lo = xs;
		}
		/* start from the fibre length that leaves the tendon at a F0 strain */
		double p0 = lmt - mu->lts * (1.0 + C.t_e0 * (a > 0.05 ? a : 0.05));
		double x0 = p0 > 0.0 ? sqrt(p0 * p0 + c.h * c.h) : 0.5 * (lo + hi);
		lm = rtsafe(eq_resid, &c, hi, lo, x0, 1e-14, &r);
	}
	if (!(fabs(r) <= EQ_TOL))
		return MSK_ECONVERGE;
	geom(mu, lmt, lm, out);
	double ca = cos(out->alpha);
	out->fl = msk_mtu_fl(out->lm_n, NULL);
	out->ft = msk_mtu_ft(out->tendon_strain, NULL) * mu->f0;
	out->fact = a * out->fl * mu->f0;
	out->fpas = msk_mtu_fpe(out->lm_n, NULL) * mu->f0;
	out->fm = out->fact + out->fpas;
	out->resid = fabs(out->ft - out->fm * ca);
	out->slack = out->ft == 0.0;
	return MSK_OK;
}

int msk_mtu_isometric(const msk_muscle *mu, double lmt, double a,
                      double *fact, double *fpas, msk_mtu_out *out)
{
	msk_mtu_out o;
	int rc = msk_mtu_equilibrium(mu, lmt, a, &o);
	if (rc)
		return rc;
	double ca = cos(o.alpha);
	double pas = o.fpas * ca;
	if (fpas)
		*fpas = pas;
	if (fact)
		*fact = o.ft - pas;
	if (out)
		*out = o;
	return MSK_OK;
}

struct fvctx { double afl, damp, r; };

static double fv_resid(double v, void *vc, double *d)
{
	const struct fvctx *c = vc;
	double dfv, f = c->afl * msk_mtu_fv(v, &dfv) + c->damp * v - c->r;
	if (d)
		*d = c->afl * dfv + c->damp;
	return f;
}

/* normalised fibre velocity with afl F^V(v) + damp v = r */
static int fv_solve(double afl, double damp, double r, double *v)
{
	if (damp <= 0.0) {
		if (!(afl > 0.0))
			return MSK_EINVAL;
		*v = msk_mtu_fv_inv(r / afl, NULL);
		return isfinite(*v) ? MSK_OK : MSK_ECONVERGE;
	}
	struct fvctx c = { afl, damp, r };
	double smin = fmin(fv_slope_short(), fv_slope_len());
	double gmin = afl * smin + damp; /* slope of the left side is >= gmin */
	double f0 = fv_resid(0.0, &c, NULL);
	if (f0 == 0.0) {
		*v = 0.0;
		return MSK_OK;
	}
	/* |f(v) - f(0)| >= gmin |v| gives a bracket; widen it for rounding */
	double end = -f0 / gmin * 1.0625, fe = fv_resid(end, &c, NULL);
	for (int i = 0; i < 60 && (fe < 0.0) == (f0 < 0.0) && fe != 0.0; i++) {
		end *= 2.0;
		fe = fv_resid(end, &c, NULL);
	}
	if ((fe < 0.0) == (f0 < 0.0) && fe != 0.0)
		return MSK_ECONVERGE;
	double x0 = afl > 0.0 ? msk_mtu_fv_inv((r) / (afl + damp), NULL) : 0.5 * end;
	double xn = f0 < 0.0 ? 0.0 : end, xp = f0 < 0.0 ? end : 0.0, res;
	double tol = 1e-14 * fmax(1.0, fabs(r));
	*v = rtsafe(fv_resid, &c, xn, xp, x0, tol, &res);
	return fabs(res) <= 1e-10 * fmax(1.0, fabs(r)) ? MSK_OK : MSK_ECONVERGE;
}

int msk_mtu_deriv(const msk_muscle *mu, double lmt, double vmt, double a,
                  double lm, double *dlm, msk_mtu_out *out)
{
	msk_mtu_out o;
	if (!dlm || !mu_ok(mu, 1) || !isfinite(lmt) || !isfinite(vmt) || isnan(a) || !isfinite(lm))
		return MSK_EINVAL;
	zero_out(&o);
	a = clamp01(a);
	double lmin = msk_mtu_lm_min(mu), lme = lm > lmin ? lm : lmin;
	geom(mu, lmt, lme, &o);
	o.lm = lm;
	double ca = cos(o.alpha);
	double ft = msk_mtu_ft(o.tendon_strain, NULL);
	double fl = msk_mtu_fl(o.lm_n, NULL), fpe = msk_mtu_fpe(lme / mu->lopt, NULL);
	double v;
	int rc = fv_solve(a * fl, mu->damping, ft / ca - fpe, &v);
	if (rc)
		return rc;
	if (lm <= lmin && v < 0.0) {
		v = 0.0;
		o.clamped = 1;
	}
	*dlm = v * mu->vmax * mu->lopt;
	o.fl = fl;
	o.fv = msk_mtu_fv(v, NULL);
	o.vm = *dlm;
	o.vm_n = v;
	o.vt = vmt - *dlm / ca;
	o.ft = ft * mu->f0;
	o.fact = a * fl * o.fv * mu->f0;
	o.fpas = fpe * mu->f0;
	o.fdamp = mu->damping * v * mu->f0;
	o.fm = o.fact + o.fpas + o.fdamp;
	o.resid = fabs(o.ft - o.fm * ca);
	o.slack = ft == 0.0;
	if (out)
		*out = o;
	return MSK_OK;
}

int msk_mtu_rigid(const msk_muscle *mu, double lmt, double vmt, double a, msk_mtu_out *out)
{
	if (!out || !mu_ok(mu, 0) || !isfinite(lmt) || !isfinite(vmt) || isnan(a))
		return MSK_EINVAL;
	zero_out(out);
	a = clamp01(a);
	double h = height(mu), lmin = msk_mtu_lm_min(mu), p = lmt - mu->lts;
	out->fv = 1.0;
	if (p <= proj(lmin, h)) {
		geom(mu, lmt, lmin, out);
		out->fl = msk_mtu_fl(out->lm_n, NULL);
		out->slack = 1;
		return MSK_OK;
	}
	double lm = sqrt(p * p + h * h), ca = p / lm;
	out->lm = lm;
	out->lm_n = lm / mu->lopt;
	out->alpha = atan2(h, p);
	out->lt = mu->lts;
	out->tendon_strain = 0.0;
	out->vm = vmt * ca;
	out->vm_n = out->vm / (mu->vmax * mu->lopt);
	out->fl = msk_mtu_fl(out->lm_n, NULL);
	out->fv = msk_mtu_fv(out->vm_n, NULL);
	out->fact = a * out->fl * out->fv * mu->f0;
	out->fpas = msk_mtu_fpe(out->lm_n, NULL) * mu->f0;
	out->fdamp = mu->damping * out->vm_n * mu->f0;
	out->fm = out->fact + out->fpas + out->fdamp;
	out->ft = out->fm * ca > 0.0 ? out->fm * ca : 0.0;
	out->slack = out->ft == 0.0;
	return MSK_OK;
}

/* ---------------------------------------------------------- activation */

double msk_act_clip(const msk_muscle *mu, double a)
{
	double lo = mu->amin > 0.0 ? mu->amin : 0.0;
	return a < lo ? lo : a > 1.0 ? 1.0 : a;
}

double msk_act_tau(const msk_muscle *mu, int rising, double a)
{
	return rising ? mu->tau_act * (0.5 + 1.5 * a) : mu->tau_deact / (0.5 + 1.5 * a);
}

double msk_act_deriv(const msk_muscle *mu, double u, double a)
{
	if (!(mu->tau_act > 0.0) || !(mu->tau_deact > 0.0) || !(mu->amin < 1.0) || isnan(u) || isnan(a))
		return NAN;
	u = msk_act_clip(mu, u);
	a = msk_act_clip(mu, a);
	return (u - a) / msk_act_tau(mu, u > a, a);
}

double msk_act_step(const msk_muscle *mu, double u, double a, double h)
{
	double tau, am;
	a = msk_act_clip(mu, a);
	if (u < mu->amin) u = mu->amin;
	tau = msk_act_tau(mu, u > a, a);
	if (!(tau > 0)) return NAN;
	/* the time constant at the step's midpoint, from an implicit Euler
	 * predictor: second order (implicit Euler alone is first order: with
	 * tau_act = 10 ms it lags pulses by ~h/2) */
	am = 0.5 * (a + (a + h * u / tau) / (1 + h / tau));
	tau = msk_act_tau(mu, u > am, am);
	return msk_act_clip(mu, u + (a - u) * exp(-h / tau));
}

/* ---------------------------------------------------------- ligaments */

double msk_lig_l0(double lr, double er)
{
	return 1.0 + er > 0.0 ? lr / (1.0 + er) : NAN;
}

double msk_lig_force(double l, double l0, double k, double el, double *dfdl)
{
	double f, dfde;
	if (!(l0 > 0.0) || !(el > 0.0) || !(k >= 0.0) || isnan(l)) {
		if (dfdl)
			*dfdl = NAN;
		return NAN;
	}
	double e = (l - l0) / l0;
	if (e < 0.0) {
		f = 0.0;
		dfde = 0.0;
	} else if (e <= 2.0 * el) {
		f = 0.25 * k * e * e / el;
		dfde = 0.5 * k * e / el;
	} else {
		f = k * (e - el);
		dfde = k;
	}
	if (dfdl)
		*dfdl = dfde / l0;
	return f;
}

double msk_lig_eval(const msk_ligament *lg, double l, double v, double *dfdl, double *dfdv)
{
	double l0 = lg->l0 > 0.0 ? lg->l0 : msk_lig_l0(lg->lr, lg->er);
	double el = lg->el > 0.0 ? lg->el : C.lig_el, ds, dv = 0.0;
	double f = msk_lig_force(l, l0, lg->k, el, &ds);
	if (l > l0 && lg->damping > 0.0 && isfinite(v)) {
		f += lg->damping * v;
		dv = lg->damping;
		if (f < 0.0) {
			f = 0.0;
			ds = dv = 0.0;
		}
	}
	if (dfdl)
		*dfdl = ds;
	if (dfdv)
		*dfdv = dv;
	return f;
}
