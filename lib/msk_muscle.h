/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_muscle.h -- Hill-type muscle-tendon unit and ligament laws (included by msk.h only).
 *
 * Muscle-tendon unit (MTU), paper eq. 1-3:
 *   L^MT = L^T + L^M cos(alpha)                     (eq. 1)
 *   L^M sin(alpha) = lopt sin(alpha0)  (constant fibre thickness)
 *   F^M  = a F^L(L^N) F^V(V^N) + F^PE(L^N) + d V^N  (eq. 3, normalised by F0;
 *                                                    d = msk_muscle.damping)
 *   F^T  = F^M cos(alpha)
 * with L^N = L^M / lopt, V^N = (dL^M/dt) / (vmax lopt) (negative = shortening)
 * and tendon strain e = (L^T - lts) / lts.  The curves and all their constants
 * are described at the top of lib/muscle.c.
 *
 * Units: lengths m, velocities m/s, forces N, angles rad, times s, unless the
 * name says _n (normalised: lengths by lopt, velocities by vmax*lopt, forces
 * by f0).  Muscle parameters come from msk_muscle (msk_model.h).
 */
#ifndef MSK_MUSCLE_H
#define MSK_MUSCLE_H

/* ---- normalised curves; d (may be NULL) receives the derivative ---- */
/* Active force-length, Gaussian; F^L(1) = 1.  lm_n: L^M/lopt. */
double msk_mtu_fl(double lm_n, double *d);
/* Passive force-length; 0 for lm_n <= 1, 1 at lm_n = 1.6, C1 everywhere. */
double msk_mtu_fpe(double lm_n, double *d);
/* Force-velocity multiplier; vm_n = V^N (-1 = vmax shortening).
 * F^V(0) = 1, F^V(-1) = 0, strictly increasing and C1 on the whole real line
 * (linear beyond the Hill curves), so it is invertible everywhere. */
double msk_mtu_fv(double vm_n, double *d);
/* Inverse of msk_mtu_fv: the vm_n with msk_mtu_fv(vm_n) = fv, any real fv;
 * d receives dvm_n/dfv. */
double msk_mtu_fv_inv(double fv, double *d);
/* Tendon force-strain; 0 for strain <= 0, 1 at strain 0.033 exactly, C1. */
double msk_mtu_ft(double strain, double *d);

/* ---- a muscle's own curves (mu->cv, msk_model.h; lib/muscle.c says how
 * each family is evaluated): the same arguments and units as the paper's
 * curves above, which family MSK_CURVES_PAPER (0) returns ---- */
double msk_mtu_curve_fl(const msk_muscle *mu, double lm_n, double *d);
double msk_mtu_curve_fpe(const msk_muscle *mu, double lm_n, double *d);
double msk_mtu_curve_ft(const msk_muscle *mu, double strain, double *d);
double msk_mtu_curve_fv(const msk_muscle *mu, double vm_n, double *d);
/* vm_n with msk_mtu_curve_fv = fv (NaN where the curve is flat and never
 * reaches fv); d receives dvm_n/dfv */
double msk_mtu_curve_fv_inv(const msk_muscle *mu, double fv, double *d);
/* Family names ("paper", "thelen", "schutte", "millard", "degroote") and
 * back (-1 when unknown). */
const char *msk_mtu_curves_name(int family);
int msk_mtu_curves_family(const char *name);
/* Number of parameters of a family, and parameter i's name (OpenSim's
 * property name), the OpenSim element that holds it (*elem, NULL: the
 * muscle itself) and OpenSim's default (*def; NaN: derived from the others
 * as OpenSim does).  NULL when i is out of range. */
int msk_mtu_curves_npar(int family);
const char *msk_mtu_curves_par(int family, int i, const char **elem, double *def);
/* cv set to the family with OpenSim's defaults (no Schutte knots). */
void msk_mtu_curves_init(msk_mcurves *cv, int family);
/* The rules a curve set obeys (parameters inside the ranges OpenSim's
 * curve factory accepts, Schutte knots finite and strictly increasing):
 * 0, or MSK_ERANGE with the reason in msg (n bytes, may be NULL). */
int msk_mtu_curves_check(const msk_mcurves *cv, char *msg, size_t n);
/* Check cv, fill derived Millard parameters, build the Bezier points and
 * the spline coefficients.  0 or MSK_ERANGE / MSK_ENOMEM.  Call after
 * setting par[] or knots. */
int msk_mtu_curves_prepare(msk_mcurves *cv);

/* The fibre-tendon force balance (eq. 1-3 with the muscle's own curves),
 * normalised by f0, at MTU length lmt (m), activation a, fibre length lm
 * (m) and normalised fibre velocity vn:
 *   R = F^T(e) / cos(alpha) - F^PE(L^N) - a F^L(L^N) F^V(vn) - d vn,
 * zero at equilibrium; h2 = (lopt sin(alpha0))^2, the squared fibre
 * thickness.  Optional outputs: dR/dlm at fixed vn (1/m), dR/dvn, *ft the
 * normalised tendon force, *dft its derivative in lm (1/m), *ca cos(alpha).
 * The one place the balance is written: the static equilibrium and the
 * simulation's implicit fibre step both solve it. */
double msk_mtu_balance(const msk_muscle *mu, double h2, double lmt, double a, double lm, double vn,
                       double *dr_dlm, double *dr_dvn, double *ft, double *dft, double *ca);

/* ---- the state of one MTU, as computed by the functions below ---- */
typedef struct msk_mtu_out {
	double ft;      /* tendon force (= force the MTU applies), N, >= 0 */
	double fm;      /* fibre force along the fibre, N (= fact + fpas + fdamp) */
	double fact;    /* active fibre force a F^L F^V f0, N */
	double fpas;    /* passive elastic fibre force F^PE f0, N */
	double fdamp;   /* parallel viscous fibre force d V^N f0, N */
	double fl, fv;  /* F^L and F^V multipliers used */
	double lm;      /* fibre length, m */
	double lm_n;    /* lm / lopt */
	double vm;      /* fibre lengthening velocity, m/s */
	double vm_n;    /* vm / (vmax lopt) */
	double alpha;   /* pennation angle, rad */
	double lt;      /* tendon length, m */
	double vt;      /* tendon lengthening velocity, m/s */
	double tendon_strain; /* (lt - lts) / lts */
	double resid;   /* |ft - fm cos(alpha)|, N (equilibrium check; 0 if rigid) */
	int slack;      /* 1: MTU slack (lmt <= lts + shortest fibre), ft = 0 */
	int clamped;    /* 1: fibre held at its minimum length (see msk_mtu_lm_min) */
} msk_mtu_out;

/* Shortest fibre length allowed, m: max(0.01 lopt, h / sin(acos 0.1)),
 * h = lopt sin(alpha0), i.e. the pennation never exceeds 84.3 deg. */
double msk_mtu_lm_min(const msk_muscle *mu);

/* Static fibre-tendon equilibrium at MTU length lmt (m), activation a in
 * [0, 1] (a = 0: passive only), fibre velocity 0: finds lm with
 * F^T = F^M cos(alpha) to |residual| <= 1e-9 f0 (bracketed, safeguarded
 * Newton).  A slack MTU gives ft = 0 (slack = 1); an MTU too short for the
 * fibre to balance the tendon keeps the fibre at msk_mtu_lm_min (clamped = 1,
 * ft from the tendon, fact = ft/cos(alpha) - fpas).
 * Returns 0, MSK_EINVAL (bad parameters or arguments) or MSK_ECONVERGE.
 * A muscle with rigid_tendon set (msk_model.h) has no balance to solve: its
 * state is msk_mtu_rigid's at vmt = 0. */
int msk_mtu_equilibrium(const msk_muscle *mu, double lmt, double a, msk_mtu_out *out);

/* Forward dynamics of an elastic-tendon MTU: at MTU length lmt (m), MTU
 * lengthening velocity vmt (m/s), activation a (clipped to [0, 1]) and fibre
 * length lm (m, the state) returns the fibre velocity *dlm (m/s) from the
 * inverted (damped) force-velocity relation, and the parts in *out (may be
 * NULL).  With damping = 0 it needs a > 0.  At lm <= msk_mtu_lm_min the fibre
 * is not allowed to shorten further (*dlm >= 0, clamped = 1).
 * Returns 0, MSK_EINVAL or MSK_ECONVERGE. */
int msk_mtu_deriv(const msk_muscle *mu, double lmt, double vmt, double a,
                  double lm, double *dlm, msk_mtu_out *out);

/* Rigid-tendon MTU (L^T = lts): fibre length from the geometry, fibre
 * velocity from vmt, force from F^L, F^V, F^PE and the damping; the tendon
 * force is never negative (ft = max(0, fm cos alpha)).  Slack when
 * lmt - lts is shorter than the shortest fibre along the tendon.
 * Returns 0 or MSK_EINVAL. */
int msk_mtu_rigid(const msk_muscle *mu, double lmt, double vmt, double a, msk_mtu_out *out);

/* Maximum isometric force along the tendon at MTU length lmt and activation
 * a (through msk_mtu_equilibrium): *fact and *fpas (N, either may be NULL)
 * are the active and passive parts along the tendon, fact + fpas = ft.
 * out may be NULL.  Returns as msk_mtu_equilibrium. */
int msk_mtu_isometric(const msk_muscle *mu, double lmt, double a,
                      double *fact, double *fpas, msk_mtu_out *out);

/* Activation dynamics (Thelen 2003 / Winters 1995 form), 1/s:
 *   da/dt = (u - a) / tau,  tau = tau_act (0.5 + 1.5 a)    if u > a,
 *                           tau = tau_deact / (0.5 + 1.5 a) otherwise,
 * with excitation u and activation a first clipped to [amin, 1], so a stays
 * in [amin, 1].  NaN when tau_act or tau_deact <= 0. */
double msk_act_deriv(const msk_muscle *mu, double u, double a);
/* The time constant tau (s) of that law at activation a: rising (u > a)
 * tau_act (0.5 + 1.5 a), else tau_deact / (0.5 + 1.5 a).  The one place
 * the law is written. */
double msk_act_tau(const msk_muscle *mu, int rising, double a);
/* One step of length h (s) of that law with u held: the exponential step
 * a1 = u + (a0 - u) exp(-h / tau(a_mid)), a_mid from an implicit Euler
 * predictor (second order in h), a0 clipped to [amin, 1] and u raised to
 * amin.  NaN when a time constant is not positive. */
double msk_act_step(const msk_muscle *mu, double u, double a, double h);
/* a clipped to [amin, 1]. */
double msk_act_clip(const msk_muscle *mu, double a);

/* ---- ligaments (Blankevoort & Huiskes 1991; paper eq. 4-5) ----
 *   e = (l - l0) / l0
 *   f = 0 (e < 0);  k e^2 / (4 el) (0 <= e <= 2 el);  k (e - el) (e > 2 el)
 * k in N (force per unit strain), el the transition strain (0.03).  C1 in l. */
/* Zero-load length from the reference length lr (m) and reference strain er
 * (fraction): l0 = lr / (1 + er). */
double msk_lig_l0(double lr, double er);
/* Elastic force (N) at length l (m); *dfdl (N/m, may be NULL) its
 * derivative.  NaN when l0 <= 0, el <= 0 or k < 0. */
double msk_lig_force(double l, double l0, double k, double el, double *dfdl);
/* Total force of a model ligament at length l (m) and lengthening velocity
 * v (m/s): the elastic force plus damping * v, the damping acting only when
 * the ligament is stretched (e > 0), and the total never below 0.  Uses
 * lg->l0, or lr/(1+er) when l0 <= 0; el <= 0 means 0.03.  *dfdl (N/m) and
 * *dfdv (N s/m) may be NULL. */
double msk_lig_eval(const msk_ligament *lg, double l, double v, double *dfdl, double *dfdv);

#endif
