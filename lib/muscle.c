/* SPDX-License-Identifier: BSD-2-Clause */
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
#include <stdio.h>
#include <string.h>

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

/* The six numbers of Thelen's curves: the paper's (C above) or a
 * Thelen2003Muscle's own (MSK_CURVES_THELEN, par[0..5]). */
struct tpar { double fl_gamma, pe_k, pe_e0, t_e0, fv_af, fv_flen; };

static struct tpar paper_par(void)
{
	return (struct tpar){ C.fl_gamma, C.pe_k, C.pe_e0, C.t_e0, C.fv_af, C.fv_flen };
}

/* ---------------------------------------------------------------- curves */

static double th_fl(const struct tpar *P, double lm_n, double *d)
{
	double x = lm_n - 1.0, f = exp(-x * x / P->fl_gamma);
	if (d)
		*d = -2.0 * x / P->fl_gamma * f;
	return f;
}

double msk_mtu_fl(double lm_n, double *d)
{
	struct tpar P = paper_par();
	return th_fl(&P, lm_n, d);
}

/* Thelen's passive exponential for x = l - 1 >= 0 */
static double pe_exp(const struct tpar *P, double x, double *d)
{
	double den = expm1(P->pe_k), s = P->pe_k / P->pe_e0;
	if (d) {
		/* one exponential for both (x >= pe_blend here: no cancellation) */
		double E = exp(s * x);
		*d = s * E / den;
		return (E - 1.0) / den;
	}
	return expm1(s * x) / den;
}

static double th_fpe(const struct tpar *P, double lm_n, double *d)
{
	double x = lm_n - 1.0;
	if (!(x > 0.0)) {
		if (d)
			*d = x <= 0.0 ? 0.0 : NAN;
		return x <= 0.0 ? 0.0 : NAN;
	}
	if (x >= C.pe_blend)
		return pe_exp(P, x, d);
	double G1, G = pe_exp(P, C.pe_blend, &G1);
	return hermite0(x, C.pe_blend, G, G1, d);
}

double msk_mtu_fpe(double lm_n, double *d)
{
	struct tpar P = paper_par();
	return th_fpe(&P, lm_n, d);
}

static double tendon_etoe(const struct tpar *P)
{
	/* slope of the toe at eToe is c / eToe; the linear part with that slope
	 * reaches 1 at e0T when e0T / eToe = 1 + (1 - FToe) / c.  For kToe = 3,
	 * FToe = 0.33 this is OpenSim's 99 e0T e^3 / (166 e^3 - 67). */
	double c = C.t_ftoe * C.t_ktoe * exp(C.t_ktoe) / expm1(C.t_ktoe);
	return P->t_e0 / (1.0 + (1.0 - C.t_ftoe) / c);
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

static double th_ft(const struct tpar *P, double strain, double *d)
{
	double etoe = tendon_etoe(P);
	if (!(strain > 0.0)) {
		if (d)
			*d = strain <= 0.0 ? 0.0 : NAN;
		return strain <= 0.0 ? 0.0 : NAN;
	}
	if (strain > etoe) {
		double klin = (1.0 - C.t_ftoe) / (P->t_e0 - etoe);
		if (d)
			*d = klin;
		return C.t_ftoe + (1.0 - C.t_ftoe) * ((strain - etoe) / (P->t_e0 - etoe));
	}
	double w = C.t_blend * etoe;
	if (strain >= w)
		return t_toe(strain, etoe, d);
	double G1, G = t_toe(w, etoe, &G1);
	return hermite0(strain, w, G, G1, d);
}

double msk_mtu_ft(double strain, double *d)
{
	struct tpar P = paper_par();
	return th_ft(&P, strain, d);
}

/* force-velocity constants */
static double fv_kv(const struct tpar *P) { return (1.0 + 1.0 / P->fv_af) / (P->fv_flen - 1.0); }
static double fv_slope_short(const struct tpar *P) { return P->fv_af / (1.0 + P->fv_af); } /* F^V'(-1) */
static double fv_vth(const struct tpar *P)
{
	double y = C.fv_thresh * P->fv_flen;
	return (y - 1.0) / (fv_kv(P) * (P->fv_flen - y));
}
static double fv_slope_len(const struct tpar *P) /* F^V'(vth) */
{
	double k = fv_kv(P), q = 1.0 + k * fv_vth(P);
	return k * (P->fv_flen - 1.0) / (q * q);
}

static double th_fv(const struct tpar *P, double v, double *d)
{
	double dd, f;
	if (v < -1.0) {
		dd = fv_slope_short(P);
		f = dd * (v + 1.0);
	} else if (v <= 0.0) {
		double q = 1.0 - v / P->fv_af;
		f = (1.0 + v) / q;
		dd = (1.0 + 1.0 / P->fv_af) / (q * q);
	} else {
		double k = fv_kv(P), vth = fv_vth(P);
		if (v <= vth) {
			double q = 1.0 + k * v;
			f = (1.0 + k * P->fv_flen * v) / q;
			dd = k * (P->fv_flen - 1.0) / (q * q);
		} else {
			dd = fv_slope_len(P);
			f = C.fv_thresh * P->fv_flen + dd * (v - vth);
		}
	}
	if (d)
		*d = dd;
	return f;
}

double msk_mtu_fv(double v, double *d)
{
	struct tpar P = paper_par();
	return th_fv(&P, v, d);
}

static double th_fv_inv(const struct tpar *P, double y, double *d)
{
	double v, fd;
	if (isnan(y)) {
		if (d)
			*d = NAN;
		return NAN;
	}
	if (y < 0.0) {
		v = -1.0 + y / fv_slope_short(P);
	} else if (y <= 1.0) {
		v = (y - 1.0) / (1.0 + y / P->fv_af);
	} else if (y <= C.fv_thresh * P->fv_flen) {
		v = (y - 1.0) / (fv_kv(P) * (P->fv_flen - y));
	} else {
		v = fv_vth(P) + (y - C.fv_thresh * P->fv_flen) / fv_slope_len(P);
	}
	th_fv(P, v, &fd);
	if (d)
		*d = 1.0 / fd;
	return v;
}

double msk_mtu_fv_inv(double y, double *d)
{
	struct tpar P = paper_par();
	return th_fv_inv(&P, y, d);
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

/* ------------------------------------------- the imported muscle classes
 *
 * A muscle's own curves (mu->cv, msk_model.h), evaluated by
 * msk_mtu_curve_fl/_fpe/_ft/_fv below; family 0 is the paper's law above.
 *
 * Thelen2003Muscle: the curves above with the muscle's KshapeActive,
 *   KshapePassive, FmaxMuscleStrain, FmaxTendonStrain, Af and Flen (the same
 *   C1 blends and C1 force-velocity as the paper's law).
 * Schutte1993Muscle: the file's spline of each curve (OpenSim's
 *   NaturalCubicSpline, evaluated as lib/fn.c's MSK_FN_SIMM: see osim.c),
 *   linear beyond the end knots; the tendon curve's x is the strain.  Its
 *   force-velocity relation is the file's force_velocity_curve when it has
 *   one, else the paper's F^V (OpenSim's Schutte1993Muscle_Deprecated
 *   inverts a Raasch/Schutte hyperbola with damping instead of a curve).
 * Millard2012EquilibriumMuscle: piecewise quintic Bezier curves built from
 *   the curve parameters by the method of OpenSim's
 *   SmoothSegmentedFunctionFactory (Millard et al. 2013, J Biomech Eng 135):
 *   each section is a "corner" from (x0, y0, slope dydx0) to (x1, y1, dydx1)
 *   whose six control points are the two ends, twice the point a fraction c
 *   of the way from (x0, y0) to the intersection of the two end tangents,
 *   and twice the point a fraction c of the way from (x1, y1) to it, with
 *   c = 0.1 + 0.8 curviness; the doubled points make the curvature zero at
 *   both ends, so joined sections are C2.  Outside its domain a curve is
 *   linear with its end slope.  y(x) is found by solving x(u) = x for the
 *   Bezier parameter u (safeguarded Newton).
 * DeGrooteFregly2016Muscle: De Groote et al. 2016 (Ann Biomed Eng 44) as
 *   OpenSim implements it: active F-L a sum of three Gaussians of width
 *   (b3 + b4 l), passive (exp(kPE (l - 1)/e0) - o)/(exp(kPE) - o), kPE = 4,
 *   o = exp(kPE (0.2 - 1)/e0); tendon 0.2 exp(kT e) - 0.2 with
 *   kT = ln 6 / e0T (1 at the strain e0T), held at 0 for e < 0 (a tendon
 *   does not push); F^V = d1 asinh(d2 v + d3) + d4.
 */

/* parameter names and defaults (OpenSim's defaults; NaN: derived, see
 * millard_derive) */
typedef struct { const char *elem, *name; double def; double lo, hi; int open_lo; } parinfo;
static const parinfo PAR_THELEN[] = {
	{ NULL, "KshapeActive", 0.45, 0.0, 100.0, 1 },
	{ NULL, "KshapePassive", 5.0, 0.0, 100.0, 1 },
	{ NULL, "FmaxMuscleStrain", 0.6, 0.0, 10.0, 1 },
	{ NULL, "FmaxTendonStrain", 0.04, 0.0, 1.0, 1 },
	{ NULL, "Af", 0.25, 0.0, 100.0, 1 },
	{ NULL, "Flen", 1.4, 1.0, 100.0, 1 },
};
static const parinfo PAR_DEGROOTE[] = {
	{ NULL, "passive_fiber_strain_at_one_norm_force", 0.6, 0.0, 10.0, 1 },
	{ NULL, "tendon_strain_at_one_norm_force", 0.049, 0.0, 1.0, 1 },
	{ NULL, "active_force_width_scale", 1.0, 1.0, 100.0, 0 },
};
enum { /* Millard parameter indices */
	MA_X0, MA_X1, MA_X3, MA_SLOPE, MA_YMIN,
	MV_DC, MV_DNC, MV_DISO, MV_DE, MV_DNE, MV_FMAX, MV_CC, MV_CE,
	MP_EZ, MP_EISO, MP_KLOW, MP_KISO, MP_CURV,
	MT_EISO, MT_KISO, MT_FTOE, MT_CURV, M_NPAR
};
static const parinfo PAR_MILLARD[] = {
	{ "ActiveForceLengthCurve", "min_norm_active_fiber_length", 0.4441, 0.0, 1.0, 0 },
	{ "ActiveForceLengthCurve", "transition_norm_fiber_length", 0.73, 0.0, 1.0, 1 },
	{ "ActiveForceLengthCurve", "max_norm_active_fiber_length", 1.8123, 1.0, 100.0, 1 },
	{ "ActiveForceLengthCurve", "shallow_ascending_slope", 0.8616, 0.0, 100.0, 0 },
	{ "ActiveForceLengthCurve", "minimum_value", 0.1, 0.0, 1.0, 0 },
	{ "ForceVelocityCurve", "concentric_slope_at_vmax", 0.0, 0.0, 1.0, 0 },
	{ "ForceVelocityCurve", "concentric_slope_near_vmax", 0.25, 0.0, 1.0, 1 },
	{ "ForceVelocityCurve", "isometric_slope", 5.0, 1.0, 1000.0, 1 },
	{ "ForceVelocityCurve", "eccentric_slope_at_vmax", 0.0, 0.0, 100.0, 0 },
	{ "ForceVelocityCurve", "eccentric_slope_near_vmax", 0.15, 0.0, 100.0, 0 },
	{ "ForceVelocityCurve", "max_eccentric_velocity_force_multiplier", 1.4, 1.0, 100.0, 1 },
	{ "ForceVelocityCurve", "concentric_curviness", 0.6, 0.0, 1.0, 0 },
	{ "ForceVelocityCurve", "eccentric_curviness", 0.9, 0.0, 1.0, 0 },
	{ "FiberForceLengthCurve", "strain_at_zero_force", 0.0, -1.0, 10.0, 1 },
	{ "FiberForceLengthCurve", "strain_at_one_norm_force", 0.7, -1.0, 10.0, 1 },
	{ "FiberForceLengthCurve", "stiffness_at_low_force", NAN, 0.0, 1e6, 1 },
	{ "FiberForceLengthCurve", "stiffness_at_one_norm_force", NAN, 0.0, 1e6, 1 },
	{ "FiberForceLengthCurve", "curviness", NAN, 0.0, 1.0, 0 },
	{ "TendonForceLengthCurve", "strain_at_one_norm_force", 0.049, 0.0, 1.0, 1 },
	{ "TendonForceLengthCurve", "stiffness_at_one_norm_force", NAN, 0.0, 1e6, 1 },
	{ "TendonForceLengthCurve", "norm_force_at_toe_end", NAN, 0.0, 1.0, 1 },
	{ "TendonForceLengthCurve", "curviness", NAN, 0.0, 1.0, 0 },
};

static const char *FAMILY[MSK_CURVES_N] = { "paper", "thelen", "schutte", "millard", "degroote" };

const char *msk_mtu_curves_name(int family)
{
	return family >= 0 && family < MSK_CURVES_N ? FAMILY[family] : NULL;
}

int msk_mtu_curves_family(const char *name)
{
	for (int i = 0; i < MSK_CURVES_N; i++)
		if (!strcmp(name, FAMILY[i]))
			return i;
	return -1;
}

static const parinfo *par_table(int family, int *n)
{
	switch (family) {
	case MSK_CURVES_THELEN: *n = (int)(sizeof PAR_THELEN / sizeof *PAR_THELEN); return PAR_THELEN;
	case MSK_CURVES_MILLARD: *n = M_NPAR; return PAR_MILLARD;
	case MSK_CURVES_DEGROOTE: *n = (int)(sizeof PAR_DEGROOTE / sizeof *PAR_DEGROOTE); return PAR_DEGROOTE;
	}
	*n = 0;
	return NULL;
}

int msk_mtu_curves_npar(int family)
{
	int n;
	par_table(family, &n);
	return n;
}

const char *msk_mtu_curves_par(int family, int i, const char **elem, double *def)
{
	int n;
	const parinfo *t = par_table(family, &n);
	if (!t || i < 0 || i >= n)
		return NULL;
	if (elem)
		*elem = t[i].elem;
	if (def)
		*def = t[i].def;
	return t[i].name;
}

void msk_mtu_curves_init(msk_mcurves *cv, int family)
{
	int n;
	const parinfo *t = par_table(family, &n);
	memset(cv, 0, sizeof *cv);
	cv->family = family;
	for (int i = 0; i < n; i++)
		cv->par[i] = t[i].def;
}

/* ---- quintic Bezier sections */

static double scale_curviness(double c) { return 0.1 + 0.8 * c; }

/* the corner section from (x0, y0, dydx0) to (x1, y1, dydx1), appended to k */
static void corner(msk_curve *k, double x0, double y0, double dydx0, double x1, double y1, double dydx1, double c)
{
	double xc, yc, *X = k->x + 6 * k->n, *Y = k->y + 6 * k->n;
	if (fabs(dydx0 - dydx1) > sqrt(DBL_EPSILON))
		xc = (y1 - y0 - x1 * dydx1 + x0 * dydx0) / (dydx0 - dydx1);
	else
		xc = 0.5 * (x0 + x1);
	yc = (xc - x1) * dydx1 + y1;
	X[0] = x0; Y[0] = y0;
	X[1] = X[2] = x0 + c * (xc - x0);
	Y[1] = Y[2] = y0 + c * (yc - y0);
	X[3] = X[4] = x1 + c * (xc - x1);
	Y[3] = Y[4] = y1 + c * (yc - y1);
	X[5] = x1; Y[5] = y1;
	k->n++;
}

static void ends(msk_curve *k, double x0, double x1, double y0, double y1, double dy0, double dy1)
{
	k->x0 = x0; k->x1 = x1; k->y0 = y0; k->y1 = y1; k->dy0 = dy0; k->dy1 = dy1;
}

/* value, first and second derivative in u of the quintic with points P */
static void bez5(const double *P, double u, double *b, double *b1, double *b2)
{
	double v = 1.0 - u, u2 = u * u, v2 = v * v;
	*b = v2 * v2 * v * P[0] + 5 * u * v2 * v2 * P[1] + 10 * u2 * v2 * v * P[2]
	     + 10 * u2 * u * v2 * P[3] + 5 * u2 * u2 * v * P[4] + u2 * u2 * u * P[5];
	*b1 = 5 * (v2 * v2 * (P[1] - P[0]) + 4 * u * v2 * v * (P[2] - P[1]) + 6 * u2 * v2 * (P[3] - P[2])
	           + 4 * u2 * u * v * (P[4] - P[3]) + u2 * u2 * (P[5] - P[4]));
	*b2 = 20 * (v2 * v * (P[2] - 2 * P[1] + P[0]) + 3 * u * v2 * (P[3] - 2 * P[2] + P[1])
	            + 3 * u2 * v * (P[4] - 2 * P[3] + P[2]) + u2 * u * (P[5] - 2 * P[4] + P[3]));
}

/* y(x) of a Bezier curve; d receives dy/dx */
static double bez_eval(const msk_curve *k, double x, double *d)
{
	int i;
	if (isnan(x)) {
		if (d) *d = NAN;
		return NAN;
	}
	if (x <= k->x0 || x >= k->x1) {
		int lo = x <= k->x0;
		if (d) *d = lo ? k->dy0 : k->dy1;
		return lo ? k->y0 + k->dy0 * (x - k->x0) : k->y1 + k->dy1 * (x - k->x1);
	}
	for (i = 0; i < k->n - 1 && x > k->x[6 * i + 5]; i++)
		;
	const double *X = k->x + 6 * i, *Y = k->y + 6 * i;
	double ulo = 0.0, uhi = 1.0, u = (x - X[0]) / (X[5] - X[0]), xb, x1, x2, yb, y1, y2;
	if (!(u > 0.0 && u < 1.0)) u = 0.5;
	for (int it = 0; it < 60; it++) {
		bez5(X, u, &xb, &x1, &x2);
		double r = xb - x;
		if (r > 0) uhi = u; else ulo = u;
		if (fabs(r) <= 1e-15 * fmax(1.0, fabs(x)))
			break;
		double un = x1 > 0 ? u - r / x1 : NAN;
		u = un > ulo && un < uhi ? un : 0.5 * (ulo + uhi);
		if (uhi - ulo < 1e-16)
			break;
	}
	bez5(X, u, &xb, &x1, &x2);
	bez5(Y, u, &yb, &y1, &y2);
	if (d)
		*d = y1 / x1;
	return yb;
}

/* the Millard curves from their parameters (OpenSim's factory, see above) */
static void millard_build(msk_mcurves *cv)
{
	const double *p = cv->par;
	msk_curve *k;
	/* active force-length: 5 sections, curviness 1 (ActiveForceLengthCurve) */
	{
		double x0 = p[MA_X0], x1 = p[MA_X1], x2 = 1.0, x3 = p[MA_X3], ylow = p[MA_YMIN], dydx = p[MA_SLOPE];
		double c = scale_curviness(1.0), xd = 0.0259 * x2, xs = x2 - xd;
		double y1 = 1 - dydx * (xs - x1), dydx01 = y1 / (x1 - (x0 + xd));
		double x01 = x0 + xd + 0.5 * (x1 - (x0 + xd)), y01 = 0.5 * y1;
		double x1s = x1 + 0.5 * (xs - x1), y1s = y1 + 0.5 * (1 - y1);
		double x23 = (x2 + xd) + 0.5 * ((x3 - xd) - (x2 + xd)), y23 = 0.5;
		double dydx23 = -1.0 / ((x3 - xd) - (x2 + xd));
		k = &cv->fl;
		k->n = 0;
		corner(k, x0, ylow, 0, x01, y01, dydx01, c);
		corner(k, x01, y01, dydx01, x1s, y1s, dydx, c);
		corner(k, x1s, y1s, dydx, x2, 1.0, 0, c);
		corner(k, x2, 1.0, 0, x23, y23, dydx23, c);
		corner(k, x23, y23, dydx23, x3, ylow, 0, c);
		ends(k, x0, x3, ylow, ylow, 0, 0);
	}
	/* force-velocity: 4 sections */
	{
		double cc = scale_curviness(p[MV_CC]), ce = scale_curviness(p[MV_CE]);
		double dc = p[MV_DC], dnc = p[MV_DNC], diso = p[MV_DISO], de = p[MV_DE], dne = p[MV_DNE], fmax = p[MV_FMAX];
		double xnc = -0.9, ync = 0.5 * dnc * (xnc + 1) + 0.5 * dc * (xnc + 1);
		double xne = 0.9, yne = fmax + 0.5 * dne * (xne - 1) + 0.5 * de * (xne - 1);
		k = &cv->fv;
		k->n = 0;
		corner(k, -1, 0, dc, xnc, ync, dnc, cc);
		corner(k, xnc, ync, dnc, 0, 1, diso, cc);
		corner(k, 0, 1, diso, xne, yne, dne, ce);
		corner(k, xne, yne, dne, 1, fmax, de, ce);
		ends(k, -1, 1, 0, fmax, dc, de);
	}
	/* passive fibre force-length: 2 sections */
	{
		double c = scale_curviness(p[MP_CURV]), xz = 1 + p[MP_EZ], xi = 1 + p[MP_EISO];
		double klow = p[MP_KLOW], kiso = p[MP_KISO];
		double dx = fmin(0.1 / kiso, 0.1 * (xi - xz)), xl = xz + dx, xf = xz + 0.5 * dx, yl = klow * (xl - xf);
		k = &cv->fpe;
		k->n = 0;
		corner(k, xz, 0, 0, xl, yl, klow, c);
		corner(k, xl, yl, klow, xi, 1, kiso, c);
		ends(k, xz, xi, 0, 1, 0, kiso);
	}
	/* tendon force-length: 2 sections, x the strain (OpenSim's x - 1) */
	{
		double c = scale_curviness(p[MT_CURV]), ei = p[MT_EISO], kiso = p[MT_KISO], ytoe = p[MT_FTOE];
		double xtoe = (ytoe - 1) / kiso + ei, xfoot = xtoe / 10;
		double ymid = ytoe / 2, xmid = (ymid - 1) / kiso + ei, dmid = ymid / (xmid - xfoot);
		double xc = xfoot + 0.5 * (xmid - xfoot), yc = dmid * (xc - xfoot);
		k = &cv->ft;
		k->n = 0;
		corner(k, 0, 0, 0, xc, yc, dmid, c);
		corner(k, xc, yc, dmid, xtoe, ytoe, kiso, c);
		ends(k, 0, xtoe, 0, ytoe, 0, kiso);
	}
}

/* OpenSim's reference values for the optional Millard parameters left out */
static void millard_derive(double *p)
{
	if (isnan(p[MP_KISO])) p[MP_KISO] = 2.0 / (p[MP_EISO] - p[MP_EZ]);
	if (isnan(p[MP_KLOW])) p[MP_KLOW] = 0.2;
	if (isnan(p[MP_CURV])) p[MP_CURV] = 0.75;
	if (isnan(p[MT_KISO])) p[MT_KISO] = 1.375 / p[MT_EISO];
	if (isnan(p[MT_FTOE])) p[MT_FTOE] = 2.0 / 3.0;
	if (isnan(p[MT_CURV])) p[MT_CURV] = 0.5;
}

/* the spline coefficients of a Schutte curve through lib/fn.c */
static int spline_prepare(msk_curve *k)
{
	msk_fn f = { 0 };
	int rc;
	if (k->n == 0)
		return 0;
	if (k->n < 2 || k->n > MSK_CURVE_MAXPT)
		return MSK_ERANGE;
	if ((rc = msk_fn_set(&f, MSK_FN_SIMM, k->n, k->x, k->y)))
		return rc;
	memcpy(k->b, f.b, sizeof(double) * (size_t)k->n);
	memcpy(k->c, f.c, sizeof(double) * (size_t)k->n);
	memcpy(k->d, f.d, sizeof(double) * (size_t)k->n);
	msk_fn_clear(&f);
	return 0;
}

static double spline_eval(const msk_curve *k, double x, double *d)
{
	msk_fn f = { MSK_FN_SIMM, k->n, (double *)k->x, (double *)k->y,
	             (double *)k->b, (double *)k->c, (double *)k->d, 1.0 };
	return msk_fn_eval(&f, x, d, NULL);
}

/* the reason (static text) a parameter set cannot make its curves, or NULL */
static const char *curves_bad(const msk_mcurves *cv, int *which)
{
	int n;
	const parinfo *t = par_table(cv->family, &n);
	const double *p = cv->par;
	*which = -1;
	if (cv->family < 0 || cv->family >= MSK_CURVES_N)
		return "unknown curve family";
	for (int i = 0; i < n; i++) {
		double v = p[i];
		*which = i;
		if (isnan(v) && cv->family == MSK_CURVES_MILLARD && isnan(t[i].def))
			continue; /* derived */
		if (!isfinite(v) || v < t[i].lo || v > t[i].hi || (t[i].open_lo && v == t[i].lo))
			return "outside its range";
	}
	*which = -1;
	if (cv->family == MSK_CURVES_MILLARD) {
		double q[MSK_CURVES_NPAR];
		memcpy(q, p, sizeof q);
		millard_derive(q);
		*which = MA_X1;
		if (!(q[MA_X1] > q[MA_X0] + sqrt(DBL_EPSILON)) || !(1.0 > q[MA_X1] + sqrt(DBL_EPSILON)))
			return "must lie between min_norm_active_fiber_length and 1";
		*which = MA_SLOPE;
		if (!(q[MA_SLOPE] < 1.0 / (1.0 - q[MA_X1])))
			return "must be below 1/(1 - transition_norm_fiber_length)";
		*which = MV_DC;
		if (!(q[MV_DC] < 1.0)) return "must be below 1";
		*which = MV_DNC;
		if (!(q[MV_DNC] > q[MV_DC] && q[MV_DNC] <= 1.0)) return "must be above concentric_slope_at_vmax and at most 1";
		*which = MV_DE;
		if (!(q[MV_DE] < q[MV_FMAX] - 1.0)) return "must be below max_eccentric_velocity_force_multiplier - 1";
		*which = MV_DNE;
		if (!(q[MV_DNE] >= q[MV_DE] && q[MV_DNE] < q[MV_FMAX] - 1.0))
			return "must be at least eccentric_slope_at_vmax and below max_eccentric_velocity_force_multiplier - 1";
		*which = MP_EISO;
		if (!(q[MP_EISO] > q[MP_EZ])) return "must be above strain_at_zero_force";
		*which = MP_KISO;
		if (!(q[MP_KISO] > 1.0 / (q[MP_EISO] - q[MP_EZ]))) return "must be above 1/(strain at one - strain at zero)";
		*which = MP_KLOW;
		if (!(q[MP_KLOW] < 1.0 / (q[MP_EISO] - q[MP_EZ]))) return "must be below 1/(strain at one - strain at zero)";
		*which = MT_KISO;
		if (!(q[MT_KISO] > 1.0 / q[MT_EISO])) return "must be above 1/strain_at_one_norm_force";
		*which = MT_FTOE;
		if (!(q[MT_FTOE] < 1.0)) return "must be below 1";
		*which = MP_CURV;
		if (!(q[MP_CURV] >= 0 && q[MP_CURV] <= 1)) return "outside [0, 1]";
		*which = MT_CURV;
		if (!(q[MT_CURV] >= 0 && q[MT_CURV] <= 1)) return "outside [0, 1]";
		*which = -1;
	}
	if (cv->family == MSK_CURVES_SCHUTTE) {
		const msk_curve *k[4] = { &cv->fl, &cv->fpe, &cv->ft, &cv->fv };
		for (int j = 0; j < 4; j++) {
			*which = -2 - j;
			if (k[j]->n == 0 && j < 3) return "curve missing";
			if (k[j]->n == 1 || k[j]->n > MSK_CURVE_MAXPT) return "needs 2 to 48 knots";
			for (int i = 0; i < k[j]->n; i++) {
				if (!isfinite(k[j]->x[i]) || !isfinite(k[j]->y[i]) || fabs(k[j]->x[i]) > MSK_MAX_FNVAL ||
				    fabs(k[j]->y[i]) > MSK_MAX_FNVAL)
					return "knot not finite or too large";
				if (i > 0 && !(k[j]->x[i] > k[j]->x[i - 1]))
					return "knots not strictly increasing";
			}
		}
		*which = -1;
	}
	return NULL;
}

int msk_mtu_curves_check(const msk_mcurves *cv, char *msg, size_t n)
{
	static const char *cname[] = { "fl", "fpe", "ft", "fv" };
	int which;
	const char *why = curves_bad(cv, &which);
	if (!why)
		return 0;
	if (msg) {
		const char *el = NULL, *nm = which >= 0 ? msk_mtu_curves_par(cv->family, which, &el, NULL) : NULL;
		if (nm)
			snprintf(msg, n, "%s curves: %s%s%s %s", FAMILY[cv->family], el ? el : "", el ? "/" : "", nm, why);
		else if (which <= -2)
			snprintf(msg, n, "%s curves: curve %s: %s", FAMILY[cv->family], cname[-2 - which], why);
		else
			snprintf(msg, n, "curves: %s", why);
	}
	return MSK_ERANGE;
}

int msk_mtu_curves_prepare(msk_mcurves *cv)
{
	int rc;
	if (msk_mtu_curves_check(cv, NULL, 0))
		return MSK_ERANGE;
	switch (cv->family) {
	case MSK_CURVES_MILLARD:
		millard_derive(cv->par);
		millard_build(cv);
		return 0;
	case MSK_CURVES_SCHUTTE:
		if ((rc = spline_prepare(&cv->fl)) || (rc = spline_prepare(&cv->fpe)) ||
		    (rc = spline_prepare(&cv->ft)) || (rc = spline_prepare(&cv->fv)))
			return rc;
		return 0;
	}
	return 0;
}

/* ---- De Groote et al. 2016 */
static const double DG_B[3][4] = {
	{ 0.8150671134243542, 1.055033428970575, 0.162384573599574, 0.063303448465465 },
	{ 0.433004984392647, 0.716775413397760, -0.029947116970696, 0.200356847296188 },
	{ 0.1, 1.0, 0.353553390593274, 0.0 } };
static const double DG_D[4] = { -0.3211346127989808, -8.149, -0.374, 0.8825327733249912 };

static double dg_fl(const double *p, double l, double *d)
{
	double s = p[2], x = 1.0 + (l - 1.0) / s, f = 0, df = 0;
	for (int i = 0; i < 3; i++) {
		const double *b = DG_B[i];
		double w = b[2] + b[3] * x, r = (x - b[1]) / w, g = b[0] * exp(-0.5 * r * r);
		f += g;
		/* dr/dx = (w - (x - b1) b4) / w^2 */
		df += -g * r * (w - (x - b[1]) * b[3]) / (w * w);
	}
	if (d)
		*d = df / s;
	return f;
}

static double dg_fpe(const double *p, double l, double *d)
{
	double k = 4.0, e0 = p[0], o = exp(k * (0.2 - 1.0) / e0), den = exp(k) - o, E = exp(k * (l - 1.0) / e0);
	if (d)
		*d = k / e0 * E / den;
	return (E - o) / den;
}

static double dg_ft(const double *p, double e, double *d)
{
	double kt = log(6.0) / p[1];
	if (!(e > 0.0)) {
		if (d) *d = e <= 0.0 ? 0.0 : NAN;
		return e <= 0.0 ? 0.0 : NAN;
	}
	double E = exp(kt * e);
	if (d)
		*d = 0.2 * kt * E;
	return 0.2 * (E - 1.0);
}

static double dg_fv(double v, double *d)
{
	double z = DG_D[1] * v + DG_D[2];
	if (d)
		*d = DG_D[0] * DG_D[1] / sqrt(z * z + 1.0);
	return DG_D[0] * asinh(z) + DG_D[3];
}

static double dg_fv_inv(double y, double *d)
{
	double v = (sinh((y - DG_D[3]) / DG_D[0]) - DG_D[2]) / DG_D[1], dd;
	dg_fv(v, &dd);
	if (d)
		*d = 1.0 / dd;
	return v;
}

/* ---- the dispatch: the curve a muscle carries */

/* Schutte 1993's force-velocity law, as OpenSim's Schutte1993Muscle_Deprecated
 * computes it (calcFiberVelocity, Raasch and Schutte's inverse with damping
 * d; the class's force_velocity_curve property is not used there): the
 * fibre velocity v (lopt per time_scale, so vmax = 1 / time_scale) solves
 *   shortening  d v^2 - v (F + kv (A + d)) + kv (F - A) = 0,  F <  A,
 *   lengthening d v^2 - v (F - fmax A - d q) - q (F - A) = 0, F >= A,
 * for the velocity-dependent force F = F^T / cos(alpha) - F^PE and A = a F^L,
 * kv = 0.15, slope_k = 0.13, fmax = 1.4, q = slope_k kv / (1 + kv).  Solved
 * for F, both are F = A F^V(v) + d v with
 *   F^V(v) = (1 + v) / (1 - v / kv)        v <= 0  (Hill, Af = kv)
 *   F^V(v) = (q + fmax v) / (q + v)        v >= 0
 * which is msk's balance (msk_mtu_balance) with this F^V: increasing on the
 * whole line (slopes 1 + 1/kv = 7.67 and (fmax - 1)/q = 23.6 at v = 0, a
 * kink there, as in the original).  The inverse is closed form.  As in
 * OpenSim, F is clamped at 0 (a slack tendon with a stretched fibre
 * shortens as if F = 0): msk_mtu_deriv and msk_mtu_balance (at vn != 0;
 * the statics are OpenSim's, unclamped). */
#define SCH_KV 0.15
#define SCH_SLOPE 0.13
#define SCH_FMAX 1.4
#define SCH_Q (SCH_SLOPE * SCH_KV / (1.0 + SCH_KV))
static double sch_fv(double v, double *d)
{
	if (v <= 0.0) {
		double den = 1.0 - v / SCH_KV;
		if (d) *d = (1.0 + 1.0 / SCH_KV) / (den * den);
		return (1.0 + v) / den;
	}
	if (d) *d = SCH_Q * (SCH_FMAX - 1.0) / ((SCH_Q + v) * (SCH_Q + v));
	return (SCH_Q + SCH_FMAX * v) / (SCH_Q + v);
}
static double sch_fv_inv(double y, double *d)
{
	double v;
	if (isnan(y) || y <= -SCH_KV || y >= SCH_FMAX) {   /* never reached: the asymptotes */
		if (d) *d = NAN;
		return NAN;
	}
	if (y <= 1.0) v = (y - 1.0) / (1.0 + y / SCH_KV);
	else v = SCH_Q * (y - 1.0) / (SCH_FMAX - y);
	if (d) { double s; sch_fv(v, &s); *d = 1.0 / s; }
	return v;
}

/* The OpenSim 2.x Thelen2003Muscle (a file with Vmax0; mu->vmax0 > 0, family
 * THELEN): its force-velocity law, computeActuation and calcFiberVelocity.
 * The fibre speed is u Vmax(a) lopt with Vmax(a) = Vmax0 + a (Vmax - Vmax0)
 * (a < 1), and u the inverse of Thelen 2003's hyperbola with the damping
 * d (mu->damping) in its denominators, for the velocity-dependent force
 * F = F^T / cos(alpha) - F^PE and A = max(a, 1e-6) F^L:
 *   F < 0            linear: u = u0 + F / b (OpenSim's secant at F = 0, 1e-6)
 *   0 <= F < A       u = (F - A) / (A + F / Af + d)
 *   A <= F < .95 A Flen   u = (F - A) / (c (A Flen - F) + d),
 *                    c = (2 + 2 / Af) / (Flen - 1) (twice the shortening slope)
 *   beyond           linear (OpenSim's secant at .95 A Flen)
 * th2_u is that inverse; th2_force its closed-form inverse F(u), the
 * velocity-dependent force the balance (msk_mtu_balance) uses in place of
 * a F^L F^V(vn) + d vn, with vn = u Vmax(a) / Vmax. */
static int th2(const msk_muscle *mu) { return mu->cv.family == MSK_CURVES_THELEN && mu->vmax0 > 0.0; }
static double th2_scale(const msk_muscle *mu, double a)
{
	return a < 1.0 ? (mu->vmax0 + a * (mu->vmax - mu->vmax0)) / mu->vmax : 1.0;
}
static double th2_u(const msk_muscle *mu, double A, double F)
{
	double af = mu->cv.par[4], fl = mu->cv.par[5], d = mu->damping, e = 1e-6;
	if (F < A) {
		if (F < 0) {
			double u0 = -A / (A + d), u1 = (e - A) / (A + e / af + d);
			return u0 + F / (e / (u1 - u0));
		}
		return (F - A) / (A + F / af + d);
	}
	double c = (2.0 + 2.0 / af) / (fl - 1.0);
	if (F < 0.95 * A * fl) return (F - A) / (c * (A * fl - F) + d);
	double F0 = 0.95 * A * fl, F1 = (0.95 + e) * A * fl;
	double u0 = (F0 - A) / (c * (A * fl - F0) + d), u1 = (F1 - A) / (c * (A * fl - F1) + d);
	return u0 + (u1 - u0) / (F1 - F0) * (F - F0);
}
static double th2_F(const msk_muscle *mu, double A, double u, double *dFdu)
{
	double af = mu->cv.par[4], fl = mu->cv.par[5], d = mu->damping, e = 1e-6;
	double c = (2.0 + 2.0 / af) / (fl - 1.0);
	double us0 = -A / (A + d), us1 = (e - A) / (A + e / af + d);
	double F0 = 0.95 * A * fl, F1 = (0.95 + e) * A * fl;
	double ul0 = (F0 - A) / (c * (A * fl - F0) + d), ul1 = (F1 - A) / (c * (A * fl - F1) + d);
	double q;
	if (u < us0) { if (dFdu) *dFdu = e / (us1 - us0); return (u - us0) * e / (us1 - us0); }
	if (u <= 0.0) {
		q = 1.0 - u / af;
		if (dFdu) *dFdu = ((A + d) * q + (A * (1.0 + u) + d * u) / af) / (q * q);
		return (A * (1.0 + u) + d * u) / q;
	}
	if (u <= ul0) {
		q = 1.0 + c * u;
		if (dFdu) *dFdu = ((c * A * fl + d) * q - c * (A + (c * A * fl + d) * u)) / (q * q);
		return (A + (c * A * fl + d) * u) / q;
	}
	if (dFdu) *dFdu = (F1 - F0) / (ul1 - ul0);
	return F0 + (u - ul0) * (F1 - F0) / (ul1 - ul0);
}
/* the velocity-dependent fibre force (normalised) at vn: a F^L F^V(vn) + d vn,
 * or the 2.x Thelen law; derivatives in vn and in F^L (may be NULL) */
static double vel_force(const msk_muscle *mu, double a, double fl, double vn, double *dvn, double *dfl)
{
	if (th2(mu)) {
		double k = th2_scale(mu, a), ae = a < 1e-6 ? 1e-6 : a, du, h = 1e-7 * fmax(1.0, ae * fl);
		double F = th2_F(mu, ae * fl, vn / k, &du);
		if (dvn) *dvn = du / k;
		if (dfl) *dfl = ae * (th2_F(mu, ae * fl + h, vn / k, NULL) - th2_F(mu, ae * fl - h, vn / k, NULL)) / (2 * h);
		return F;
	}
	double dfv, fv = msk_mtu_curve_fv(mu, vn, &dfv);
	if (dvn) *dvn = a * fl * dfv + mu->damping;
	if (dfl) *dfl = a * fv;
	return a * fl * fv + mu->damping * vn;
}

static struct tpar thelen_of(const msk_muscle *mu)
{
	const double *p = mu->cv.par;
	return (struct tpar){ p[0], p[1], p[2], p[3], p[4], p[5] };
}

double msk_mtu_curve_fl(const msk_muscle *mu, double lm_n, double *d)
{
	switch (mu->cv.family) {
	case MSK_CURVES_THELEN: { struct tpar P = thelen_of(mu); return th_fl(&P, lm_n, d); }
	case MSK_CURVES_SCHUTTE: return spline_eval(&mu->cv.fl, lm_n, d);
	case MSK_CURVES_MILLARD: return bez_eval(&mu->cv.fl, lm_n, d);
	case MSK_CURVES_DEGROOTE: return dg_fl(mu->cv.par, lm_n, d);
	}
	return msk_mtu_fl(lm_n, d);
}

double msk_mtu_curve_fpe(const msk_muscle *mu, double lm_n, double *d)
{
	switch (mu->cv.family) {
	case MSK_CURVES_THELEN: { struct tpar P = thelen_of(mu); return th_fpe(&P, lm_n, d); }
	case MSK_CURVES_SCHUTTE: return spline_eval(&mu->cv.fpe, lm_n, d);
	case MSK_CURVES_MILLARD: return bez_eval(&mu->cv.fpe, lm_n, d);
	case MSK_CURVES_DEGROOTE: return dg_fpe(mu->cv.par, lm_n, d);
	}
	return msk_mtu_fpe(lm_n, d);
}

double msk_mtu_curve_ft(const msk_muscle *mu, double strain, double *d)
{
	switch (mu->cv.family) {
	case MSK_CURVES_THELEN: { struct tpar P = thelen_of(mu); return th_ft(&P, strain, d); }
	case MSK_CURVES_SCHUTTE:
		/* OpenSim's Schutte1993: no tendon force below slack */
		if (!(strain > 0.0)) {
			if (d) *d = strain <= 0.0 ? 0.0 : NAN;
			return strain <= 0.0 ? 0.0 : NAN;
		}
		return spline_eval(&mu->cv.ft, strain, d);
	case MSK_CURVES_MILLARD: return bez_eval(&mu->cv.ft, strain, d);
	case MSK_CURVES_DEGROOTE: return dg_ft(mu->cv.par, strain, d);
	}
	return msk_mtu_ft(strain, d);
}

double msk_mtu_curve_fv(const msk_muscle *mu, double vm_n, double *d)
{
	switch (mu->cv.family) {
	case MSK_CURVES_THELEN: { struct tpar P = thelen_of(mu); return th_fv(&P, vm_n, d); }
	case MSK_CURVES_SCHUTTE: return sch_fv(vm_n, d);
	case MSK_CURVES_MILLARD: return bez_eval(&mu->cv.fv, vm_n, d);
	case MSK_CURVES_DEGROOTE: return dg_fv(vm_n, d);
	}
	return msk_mtu_fv(vm_n, d);
}

/* the smallest slope of a muscle's F^V (0 when it may be flat) */
static double curve_fv_min_slope(const msk_muscle *mu)
{
	switch (mu->cv.family) {
	case MSK_CURVES_PAPER: { struct tpar P = paper_par(); return fmin(fv_slope_short(&P), fv_slope_len(&P)); }
	case MSK_CURVES_THELEN: { struct tpar P = thelen_of(mu); return fmin(fv_slope_short(&P), fv_slope_len(&P)); }
	case MSK_CURVES_SCHUTTE: return 0.0;   /* flat towards both asymptotes */
	}
	return 0.0;
}

struct fvictx { const msk_muscle *mu; double y; };
static double fv_inv_numeric(const msk_muscle *mu, double y, double *d);

double msk_mtu_curve_fv_inv(const msk_muscle *mu, double y, double *d)
{
	switch (mu->cv.family) {
	case MSK_CURVES_PAPER: return msk_mtu_fv_inv(y, d);
	case MSK_CURVES_THELEN: { struct tpar P = thelen_of(mu); return th_fv_inv(&P, y, d); }
	case MSK_CURVES_DEGROOTE: return dg_fv_inv(y, d);
	case MSK_CURVES_SCHUTTE: return sch_fv_inv(y, d);
	}
	return fv_inv_numeric(mu, y, d);
}

static double fvi_resid(double v, void *vc, double *d)
{
	const struct fvictx *c = vc;
	return msk_mtu_curve_fv(c->mu, v, d) - c->y;
}

/* F^V inverse by a bracketed Newton (a curve that is flat there: NaN) */
static double fv_inv_numeric(const msk_muscle *mu, double y, double *d)
{
	struct fvictx c = { mu, y };
	double lo = -1.0, hi = 1.0, r, dd;
	int i;
	if (isnan(y)) {
		if (d) *d = NAN;
		return NAN;
	}
	for (i = 0; i < 60 && fvi_resid(lo, &c, NULL) > 0.0; i++) lo *= 2.0;
	for (i = 0; i < 60 && fvi_resid(hi, &c, NULL) < 0.0; i++) hi *= 2.0;
	if (fvi_resid(lo, &c, NULL) > 0.0 || fvi_resid(hi, &c, NULL) < 0.0) {
		if (d) *d = NAN;
		return NAN;
	}
	double v = rtsafe(fvi_resid, &c, lo, hi, 0.0, 1e-14 * fmax(1.0, fabs(y)), &r);
	msk_mtu_curve_fv(mu, v, &dd);
	if (d) *d = dd > 0.0 ? 1.0 / dd : NAN;
	return fabs(r) <= 1e-10 * fmax(1.0, fabs(y)) ? v : NAN;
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

double msk_mtu_balance(const msk_muscle *mu, double h2, double lmt, double a, double lm, double vn,
                       double *dr_dlm, double *dr_dvn, double *ft, double *dft, double *ca)
{
	double p = sqrt(lm * lm - h2), c = p / lm, il = 1.0 / mu->lopt;
	double e = (lmt - p - mu->lts) / mu->lts, dfte, dfl, dfp, dfv;
	double t = msk_mtu_curve_ft(mu, e, &dfte);
	double fl = msk_mtu_curve_fl(mu, lm * il, &dfl), fp = msk_mtu_curve_fpe(mu, lm * il, &dfp);
	double fv = msk_mtu_curve_fv(mu, vn, &dfv);
	double dt = -dfte / (mu->lts * c);      /* dF^T/dlm: dp/dlm = 1/cos(alpha) */
	double dca = h2 / (lm * lm * p);        /* d cos(alpha) / d lm */
	if (mu->cv.family == MSK_CURVES_SCHUTTE && vn != 0.0 && t / c - fp < 0.0) {
		/* Schutte's inverse takes max(0, F^T / cos(alpha) - F^PE) as the
		 * velocity-dependent force (see sch_fv); the statics (vn = 0,
		 * OpenSim's computeIsometricForce) do not clamp */
		if (dr_dlm) *dr_dlm = -a * dfl * fv * il;
		if (dr_dvn) *dr_dvn = -(a * fl * dfv + mu->damping);
		if (ft) *ft = t;
		if (dft) *dft = dt;
		if (ca) *ca = c;
		return -a * fl * fv - mu->damping * vn;
	}
	if (th2(mu)) {
		double gv, gl, g = vel_force(mu, a, fl, vn, &gv, &gl);
		if (dr_dlm) *dr_dlm = dt / c - t * dca / (c * c) - (dfp + gl * dfl) * il;
		if (dr_dvn) *dr_dvn = -gv;
		if (ft) *ft = t;
		if (dft) *dft = dt;
		if (ca) *ca = c;
		return t / c - fp - g;
	}
	if (dr_dlm)
		*dr_dlm = dt / c - t * dca / (c * c) - (dfp + a * dfl * fv) * il;
	if (dr_dvn)
		*dr_dvn = -(a * fl * dfv + mu->damping);
	if (ft)
		*ft = t;
	if (dft)
		*dft = dt;
	if (ca)
		*ca = c;
	return t / c - fp - a * fl * fv - mu->damping * vn;
}

/* static equilibrium residual F^T - (a F^L F^V(0) + F^PE) cos(alpha), i.e.
 * cos(alpha) times the force balance at zero fibre velocity, and d/dlm */
static double eq_resid(double lm, void *vc, double *d)
{
	const struct eqctx *c = vc;
	double dr, ca, h2 = c->h * c->h;
	double R = msk_mtu_balance(c->mu, h2, c->lmt, c->a, lm, 0.0, d ? &dr : NULL, NULL, NULL, NULL, &ca);
	if (d)
		*d = ca * dr + R * h2 / (lm * lm * sqrt(lm * lm - h2));
	return ca * R;
}

int msk_mtu_equilibrium(const msk_muscle *mu, double lmt, double a, msk_mtu_out *out)
{
	if (mu && mu->rigid_tendon) return msk_mtu_rigid(mu, lmt, 0.0, a, out);   /* no tendon to balance */
	if (!out || !mu_ok(mu, 1) || !isfinite(lmt) || isnan(a))
		return MSK_EINVAL;
	zero_out(out);
	a = clamp01(a);
	struct eqctx c = { mu, lmt, a, height(mu) };
	double lo = msk_mtu_lm_min(mu), pmin = proj(lo, c.h);
	out->fv = 1.0;
	if (lmt - mu->lts <= pmin) { /* slack: no room for the tendon at slack length */
		geom(mu, lmt, lo, out);
		out->fl = msk_mtu_curve_fl(mu, out->lm_n, NULL);
		out->slack = 1;
		return MSK_OK;
	}
	double hi = sqrt((lmt - mu->lts) * (lmt - mu->lts) + c.h * c.h);
	double rlo = eq_resid(lo, &c, NULL), rhi = eq_resid(hi, &c, NULL);
	double lm, r;
	if (isnan(rlo) || isnan(rhi)) /* -inf (passive overflow at absurd lengths) still brackets */
		return MSK_ECONVERGE;
	if (rhi >= 0.0) { /* tendon exactly slack, fibre slack too (a = 0); an
		           * imported spline's ripple may leave the fibre pushing
		           * (F^PE slightly negative): still slack, no root */
		lm = hi;
		r = 0.0;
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
				out->fl = msk_mtu_curve_fl(mu, out->lm_n, NULL);
				out->ft = msk_mtu_curve_ft(mu, out->tendon_strain, NULL) * mu->f0;
				out->fpas = msk_mtu_curve_fpe(mu, out->lm_n, NULL) * mu->f0;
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
	out->fl = msk_mtu_curve_fl(mu, out->lm_n, NULL);
	out->fv = msk_mtu_curve_fv(mu, 0.0, NULL);
	out->ft = msk_mtu_curve_ft(mu, out->tendon_strain, NULL) * mu->f0;
	out->fact = a * out->fl * out->fv * mu->f0;
	out->fpas = msk_mtu_curve_fpe(mu, out->lm_n, NULL) * mu->f0;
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

struct fvctx { const msk_muscle *mu; double afl, damp, r; };

static double fv_resid(double v, void *vc, double *d)
{
	const struct fvctx *c = vc;
	double dfv, f = c->afl * msk_mtu_curve_fv(c->mu, v, &dfv) + c->damp * v - c->r;
	if (d)
		*d = c->afl * dfv + c->damp;
	return f;
}

/* normalised fibre velocity with afl F^V(v) + damp v = r */
static int fv_solve(const msk_muscle *mu, double afl, double damp, double r, double *v)
{
	if (damp <= 0.0) {
		if (!(afl > 0.0))
			return MSK_EINVAL;
		*v = msk_mtu_curve_fv_inv(mu, r / afl, NULL);
		return isfinite(*v) ? MSK_OK : MSK_ECONVERGE;
	}
	struct fvctx c = { mu, afl, damp, r };
	double smin = curve_fv_min_slope(mu);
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
	double x0 = afl > 0.0 ? msk_mtu_curve_fv_inv(mu, (r) / (afl + damp), NULL) : 0.5 * end;
	if (!isfinite(x0)) x0 = 0.5 * end;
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
	double ft = msk_mtu_curve_ft(mu, o.tendon_strain, NULL);
	double fl = msk_mtu_curve_fl(mu, o.lm_n, NULL), fpe = msk_mtu_curve_fpe(mu, lme / mu->lopt, NULL);
	double v;
	double r = ft / ca - fpe;
	if (mu->cv.family == MSK_CURVES_SCHUTTE && r < 0.0) r = 0.0;  /* Schutte's clamp (sch_fv) */
	int rc = 0;
	if (th2(mu)) v = th2_u(mu, (a < 1e-6 ? 1e-6 : a) * fl, r) * th2_scale(mu, a);   /* closed form */
	else rc = fv_solve(mu, a * fl, mu->damping, r, &v);
	if (rc)
		return rc;
	if (lm <= lmin && v < 0.0) {
		v = 0.0;
		o.clamped = 1;
	}
	*dlm = v * mu->vmax * mu->lopt;
	o.fl = fl;
	o.fv = msk_mtu_curve_fv(mu, v, NULL);
	o.vm = *dlm;
	o.vm_n = v;
	o.vt = vmt - *dlm / ca;
	o.ft = ft * mu->f0;
	o.fact = a * fl * o.fv * mu->f0;
	o.fpas = fpe * mu->f0;
	o.fdamp = mu->damping * v * mu->f0;
	if (th2(mu)) {   /* its damping is inside the law: fact is the whole velocity-dependent force */
		o.fact = vel_force(mu, a, fl, v, NULL, NULL) * mu->f0;
		o.fv = a * fl > 0.0 ? o.fact / (a * fl * mu->f0) : 1.0;
		o.fdamp = 0.0;
	}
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
		out->fl = msk_mtu_curve_fl(mu, out->lm_n, NULL);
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
	out->fl = msk_mtu_curve_fl(mu, out->lm_n, NULL);
	out->fv = msk_mtu_curve_fv(mu, out->vm_n, NULL);
	out->fact = a * out->fl * out->fv * mu->f0;
	out->fpas = msk_mtu_curve_fpe(mu, out->lm_n, NULL) * mu->f0;
	out->fdamp = mu->damping * out->vm_n * mu->f0;
	if (th2(mu)) {   /* as msk_mtu_deriv */
		out->fact = vel_force(mu, a, out->fl, out->vm_n, NULL, NULL) * mu->f0;
		out->fdamp = 0.0;
	}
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
