/* SPDX-License-Identifier: BSD-2-Clause */
/* sim_fibre.c -- fibre-length states of the simulation's muscles (lib/sim.c):
 * one implicit step of the fibre length per muscle, by Newton on the force
 * balance with a safeguarded fallback. */
#include "sim_impl.h"

static int fibre_rate(const msk_muscle *mu, double lmt, double vmt, double a, double lm, double *f, msk_mtu_out *o)
{
	return msk_mtu_deriv(mu, lmt, vmt, a, lm, f, o);
}

/* implicit Euler on the fibre length: g(x) = x - lm0 - h f(x) = 0, by a
 * safeguarded Newton (derivative by a forward difference); o receives the
 * MTU state at the solution */
static int fibre_step(const msk_muscle *mu, double lmt, double vmt, double a, double lm0, double h,
                      double *lm1, msk_mtu_out *o)
{
	double x = lm0, f, fd, lo = msk_mtu_lm_min(mu), dx = 1e-7 * mu->lopt, tol = 1e-10 * mu->lopt;
	int it, rc;
	msk_mtu_out t;
	for (it = 0; it < 30; it++) {
		double g, gp, step;
		if ((rc = fibre_rate(mu, lmt, vmt, a, x, &f, o))) return rc;
		g = x - lm0 - h * f;
		if (fabs(g) < tol) break;
		if ((rc = fibre_rate(mu, lmt, vmt, a, x + dx, &fd, &t))) return rc;
		gp = 1 - h * (fd - f) / dx;
		if (!(gp > 0)) gp = 1;          /* not monotone here: plain fixed-point step */
		else if (gp < 0.05) gp = 0.05;
		step = -g / gp;
		if (fabs(step) > 0.2 * mu->lopt) step = step > 0 ? 0.2 * mu->lopt : -0.2 * mu->lopt;
		x += step;
		if (x < lo) x = lo;
	}
	if (it == 30 && (rc = fibre_rate(mu, lmt, vmt, a, x, &f, o))) return rc;
	if (!isfinite(x)) return MSK_ECONVERGE;
	*lm1 = x;
	return 0;
}

/* the force balance R(x) of fibre_fast and its derivative dR/dx; *t the
 * normalised tendon force at x, *dt its derivative dt/dx.  thick_sq: the
 * squared fibre thickness (constant-thickness pennation); dvn_dx: the
 * normalised fibre velocity per metre of x, 1 / (h vmax lopt) */
static double fibre_R(const msk_muscle *mu, double thick_sq, double lmt, double a, double lm0, double dvn_dx, double x, double *dR, double *t, double *dt)
{
	double dr_dx, dr_dv, v = (x - lm0) * dvn_dx;
	double R = msk_mtu_balance(mu, thick_sq, lmt, a, x, v, &dr_dx, &dr_dv, t, dt, NULL);
	*dR = dr_dx + dr_dv * dvn_dx;
	return R;
}

/* The same implicit Euler step by Newton on the force balance itself, with
 * the fibre velocity v = (x - lm0) / h as a function of the unknown fibre
 * length x (normalised by f0, analytic derivatives, no inner inversion of
 * the force-velocity curve):
 *   R(x) = F^T(e(x)) / cos(alpha(x)) - F^PE(x) - a F^L(x) F^V(v_n(x)) - d v_n(x)
 * v_n = v / (vmax lopt).  R is strictly decreasing for the step sizes used
 * (the -(a F^L F^V' + d) / (h vmax lopt) term dominates); its root is the
 * root of fibre_step's g.  Starts from x0 (the previous velocity carried
 * over), takes 2-3 iterations.  Returns 0 with *lm1 and *ft, or 1 when it
 * cannot vouch for the root (non-decreasing R, clamp at the shortest fibre,
 * no convergence): the caller falls back to fibre_step.
 *
 * Newton on R from x0; stops when the step is below tol lopt (Newton's
 * error after it is ~ (R''/2R') dx^2; measured BDF2 residual 6e-9 lopt for
 * tol = 1e-6 at the fast mode's steps, 1e-7 for 1e-5).  A step below the shortest fibre lo is clamped
 * there: if R(lo) <= 0 the root lies below lo and the fibre stays at lo
 * (what fibre_step's clamp converges to: a slack tendon, the fibre at its
 * limit), else Newton goes on from between lo and x. */
static int fibre_fast(const msk_muscle *mu, const double *fibre_geom, double lmt, double a, double lm0, double h, double x0,
                      double tol, double *lm1, double *ft)
{
	/* fibre_geom: the muscle's shortest fibre and squared fibre thickness (s->fibre_geom) */
	double lo = fibre_geom[0], thick_sq = fibre_geom[1], dvn_dx = 1 / (h * mu->vmax * mu->lopt), x = x0, R, dR, t, dt, dx;
	int it;
	if (!(x > lo)) x = lm0 > lo ? lm0 : lo * 1.0001;
	for (it = 0; it < 12; it++) {
		R = fibre_R(mu, thick_sq, lmt, a, lm0, dvn_dx, x, &dR, &t, &dt);
		if (!(dR < 0)) return 1;
		dx = -R / dR;
		if (fabs(dx) > 0.1 * mu->lopt) dx = dx > 0 ? 0.1 * mu->lopt : -0.1 * mu->lopt;
		if (!(x + dx > lo)) {
			double Rl = fibre_R(mu, thick_sq, lmt, a, lm0, dvn_dx, lo, &dR, &t, &dt);
			if (!(Rl > 0)) {
				*lm1 = lo;
				*ft = t * mu->f0;
				return isfinite(*ft) ? 0 : 1;
			}
			dx = 0.5 * (lo - x);
		}
		x += dx;
		if (fabs(dx) < tol * mu->lopt) {
			/* the force at the final x to first order in dx (the error,
			 * F'' dx^2 / 2, is below 1e-10 F0 for |dx| < 1e-6 lopt) */
			*lm1 = x;
			*ft = (t + dt * dx) * mu->f0;
			if (*ft < 0) *ft = 0;
			return isfinite(x) && isfinite(*ft) ? 0 : 1;
		}
	}
	return 1;
}

/* muscle state at the new geometry: fibre length by implicit Euler (fast
 * mode: BDF2 after the first step; the static equilibrium at the start),
 * tendon force into s->ft[i].  BDF2,
 *   lm1 = (4 lm0 - lm_-1) / 3 + (2 h / 3) f(lm1),
 * is the implicit Euler solver with lm0' = (4 lm0 - lm_-1) / 3 and
 * h' = 2 h / 3 (h_eff), started from a quadratic predictor.  Newton stops
 * at a step below 1e-6 lopt in fast mode (its cost matters there), 1e-13
 * lopt in the default mode. */
int sim_fibre_update(msk_sim *s, int i, int init, msk_err *err)
{
	const msk_muscle *mu = &s->m->mus[i];
	msk_mtu_out o;
	int rc;
	if (s->o.rigid_tendon || mu->rigid_tendon) {
		rc = msk_mtu_rigid(mu, s->lmt[i], s->vmt[i], s->a[i], &o);
		if (!rc) s->lm[i] = o.lm;
	} else if (init && s->lm_start && isfinite(s->lm_start[i])) {
		double dlm;
		s->lm[i] = s->lm_start[i];
		rc = msk_mtu_deriv(mu, s->lmt[i], s->vmt[i], s->a[i], s->lm[i], &dlm, &o);
		s->vm[i] = 0;
	} else if (init) {
		rc = msk_mtu_equilibrium(mu, s->lmt[i], s->a[i], &o);
		if (!rc) s->lm[i] = o.lm;
		s->vm[i] = 0;
	} else {
		double x, f, lm0 = s->lm[i], h_eff = s->h, x0 = s->lm[i] + s->h * s->vm[i];
		if (s->nfib > 0) { lm0 = (4 * s->lm[i] - s->lmp[i]) / 3; h_eff = 2 * s->h / 3; }
		if (s->nfib > 1) x0 = 3 * (s->lm[i] - s->lmp[i]) + s->lmpp[i];
		if (!fibre_fast(mu, s->fibre_geom + 2 * i, s->lmt[i], s->a[i], lm0, h_eff, x0, s->surr ? 1e-6 : 1e-13, &x, &f)) {
			s->vm[i] = (x - s->lm[i]) / s->h;
			if (s->lmp) { s->lmpp[i] = s->lmp[i]; s->lmp[i] = s->lm[i]; }
			s->lm[i] = x;
			s->ft[i] = f;
			return 0;
		}
		rc = fibre_step(mu, s->lmt[i], s->vmt[i], s->a[i], lm0, h_eff, &x, &o);
		if (!rc) {
			s->vm[i] = (x - s->lm[i]) / s->h;
			if (s->lmp) { s->lmpp[i] = s->lmp[i]; s->lmp[i] = s->lm[i]; }
			s->lm[i] = x;
		}
	}
	if (rc || !isfinite(o.ft) || !isfinite(s->lm[i]))
		return msk_err_set(err, MSK_EDIVERGE, "", 0, 0, "diverged at t = %.6g s: muscle %s (fibre length %g cm, MTU length %g cm): %s",
		                   s->t, mu->name, 100 * s->lm[i], 100 * s->lmt[i], rc ? msk_strerror(rc) : "non-finite force");
	s->ft[i] = o.ft;
	return 0;
}
