/* SPDX-License-Identifier: BSD-2-Clause */
/* fit.c -- swing-leg inverse dynamics, static optimisation (a dense KKT
 * solve per frame), and the muscle-driven gait fit with NLopt (definitions
 * in msk_fit.h).
 *
 * Fit parameterisation: channels (pairs of Table 7 muscle groups, e.g.
 * hip-flexion_r / hip-extension_r) with K nodes each over the cycle; a
 * channel's value v(t) (piecewise linear between the nodes) is added to the
 * base excitation (from static optimisation) of the first group's muscles
 * when positive and, as |v|, to the second group's when negative; the sum is
 * clipped to [0, 1] at the frame times.  Between frames the excitation is
 * linear in time (what simulate does with the written table). */
#include "msk.h"
#include "msk_sim.h"
#include "msk_fit.h"   /* until msk.h includes it */

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <stdarg.h>
#include <time.h>

#include <nlopt.h>

#define PI MSK_PI
#define PENALTY 1e6

/* ================= static optimisation ================= */

/* The equality-constrained QP on the free variables (fr[f na + i]) with the
 * others fixed at x, frame by frame: writes x (free ones) and lam[f nd + j]
 * (multipliers: W a = A' lam at the solution).  Dense per frame instead of
 * one sparse KKT system through CHOLMOD (msk up to e5e1405): 101 frames x 3 dofs
 * x 44 muscles, 7 active-set iterations, 3.4 ms against CHOLMOD's 37 ms
 * (11 x), the same active sets, activations within 5.3e-13.  The frames do not couple, and on the
 * free variables F of frame f the KKT conditions W x = A' lam, A x = s give
 * (A_F W_F^-1 A_F') lam = s, s = b - A_fixed x_fixed: an nd x nd SPD system
 * (Cholesky, msk_linalg_chol_solve), then x_F = W_F^-1 A_F' lam.  A frame
 * whose system is singular (a dof no free muscle crosses) gets the
 * regularisation delta of kkt_solve on its diagonal. */
static int kkt_solve_dense(int nf, int nd, int na, const double *A, const double *b,
                           const double *w, const unsigned char *fr, double *x, double *lam, msk_err *err)
{
	double S[32 * 32], amax = 0, delta;
	int f, i, j, k;
	if (nd > 32) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "static optimisation: more than 32 dofs");
	for (i = 0; i < nf * nd * na; i++) if (fabs(A[i]) > amax) amax = fabs(A[i]);
	delta = 1e-12 * (amax * amax > 1 ? amax * amax : 1);
	for (f = 0; f < nf; f++) {
		const double *Af = A + (size_t)f * nd * na;
		const unsigned char *ff = fr + (size_t)f * na;
		double *xf = x + (size_t)f * na, *l = lam + (size_t)f * nd;
		for (j = 0; j < nd; j++) {
			double sj = b[f * nd + j];
			for (i = 0; i < na; i++) if (!ff[i]) sj -= Af[j * na + i] * xf[i];
			l[j] = sj;
			for (k = 0; k <= j; k++) {
				double v = 0;
				for (i = 0; i < na; i++) if (ff[i]) v += Af[j * na + i] * Af[k * na + i] / w[i];
				S[j * nd + k] = S[k * nd + j] = v;
			}
		}
		if (msk_linalg_chol_solve(S, l, nd)) {
			for (j = 0; j < nd; j++) {
				double sj = b[f * nd + j];
				for (i = 0; i < na; i++) if (!ff[i]) sj -= Af[j * na + i] * xf[i];
				l[j] = sj;
				S[j * nd + j] += delta;
			}
			if (msk_linalg_chol_solve(S, l, nd))
				return msk_err_set(err, MSK_ECONVERGE, "", 0, 0, "static optimisation: frame %d: singular system", f);
		}
		for (i = 0; i < na; i++)
			if (ff[i]) {
				double v = 0;
				for (j = 0; j < nd; j++) v += Af[j * na + i] * l[j];
				xf[i] = v / w[i];
			}
	}
	return 0;
}

int msk_so_solve(int nf, int nd, int na, const double *A, const double *b,
                 const double *w, const double *lo, const double *hi,
                 double *x, msk_so_info *info, msk_err *err)
{
	unsigned char *fr;
	double *lam;
	int f, i, j, it, rc = 0, changed = 1, nb = 0;
	msk_so_info inf;
	memset(&inf, 0, sizeof inf);
	if (nf < 1 || nd < 1 || na < 1 || !A || !b || !w || !lo || !hi || !x)
		return msk_err_set(err, MSK_EINVAL, "", 0, 0, "static optimisation: bad arguments");
	for (i = 0; i < na; i++)
		if (!(w[i] > 0) || !(lo[i] <= hi[i]))
			return msk_err_set(err, MSK_EINVAL, "", 0, 0, "static optimisation: variable %d: need w > 0 and lo <= hi", i);
	fr = malloc((size_t)nf * (size_t)na);
	lam = calloc((size_t)nf * (size_t)nd, sizeof *lam);
	if (!fr || !lam) { free(fr); free(lam); return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); }
	for (f = 0; f < nf; f++)
		for (i = 0; i < na; i++) {
			fr[f * na + i] = lo[i] < hi[i];
			x[f * na + i] = lo[i] < hi[i] ? 0 : lo[i];
		}
	for (it = 0; it < 100 && changed; it++) {
		if ((rc = kkt_solve_dense(nf, nd, na, A, b, w, fr, x, lam, err))) break;
		changed = 0;
		for (f = 0; f < nf; f++)
			for (i = 0; i < na; i++) {
				double *v = &x[f * na + i], g;
				if (fr[f * na + i]) {     /* outside its bounds: fix it there */
					if (*v < lo[i]) { *v = lo[i]; fr[f * na + i] = 0; changed = 1; }
					else if (*v > hi[i]) { *v = hi[i]; fr[f * na + i] = 0; changed = 1; }
					continue;
				}
				if (lo[i] == hi[i]) continue;
				/* multiplier of the bound: g = w a - (A' lam)_i */
				g = w[i] * *v;
				for (j = 0; j < nd; j++) g -= A[((size_t)f * nd + j) * na + i] * lam[f * nd + j];
				if ((*v <= lo[i] && g < -1e-10 * (1 + fabs(w[i] * *v))) ||
				    (*v >= hi[i] && g > 1e-10 * (1 + fabs(w[i] * *v)))) { fr[f * na + i] = 1; changed = 1; }
			}
	}
	if (!rc) {
		inf.iter = it;
		inf.converged = !changed;
		for (f = 0; f < nf; f++) {
			for (i = 0; i < na; i++) if (!fr[f * na + i] && lo[i] < hi[i]) nb++;
			for (j = 0; j < nd; j++) {
				double s = 0, r;
				for (i = 0; i < na; i++) s += A[((size_t)f * nd + j) * na + i] * x[f * na + i];
				r = fabs(s - b[f * nd + j]) / (fabs(b[f * nd + j]) > 1 ? fabs(b[f * nd + j]) : 1);
				if (r > inf.resid) inf.resid = r;
			}
		}
		inf.nbound = nb;
	}
	if (info) *info = inf;
	free(fr); free(lam);
	return rc;
}

/* ================= the fit ================= */

struct msk_fit {
	const msk_model *m0;
	msk_model *m;           /* private reduced copy */
	msk_fit_opts o;
	int ndof, nf, nm, nu;   /* dofs, frames, model muscles, muscles used */
	int *dof, *use;         /* dof coordinate indices; used muscle indices */
	double T;
	double *ref;            /* [nf ndof] rad */
	int nh;                 /* harmonics of the smoothed reference (0: splines) */
	msk_fn *sp;             /* nh = 0: interpolating spline of each dof in time */
	double *cf;             /* [ndof (2 nh + 2)]: line + harmonics of each dof */
	double *q0, *qd0;       /* initial state [ncoord] */
	double *qbase;          /* locked values [ncoord] */
	double *tau, *pas, *A;  /* [nf ndof], [nf ndof], [nf ndof nu] */
	double *act, *base;     /* [nf nm] */
	msk_so_info so;
	int nch, K;
	signed char *chm;       /* [nch nm]: +1 pos group, -1 neg group, 2 both-signed (single group) */
	double *u, *us;         /* scratch [nf nm], [nm] */
	/* run bookkeeping */
	double *bx, bcost, *xs;
	int nev, maxev;
	double t0, deadline;
	char stage[32];
	double *pts, *pcost;    /* global-stage points kept for multi-start */
	nlopt_opt opt;          /* the running stage */
	int npts, cappts;
};


void msk_fit_opts_default(msk_fit_opts *o)
{
	memset(o, 0, sizeof *o);
	o->cycle = MSK_GAIT_CYCLE;
	o->step = 0.002;
	o->nodes = 8;
	o->bound = 0.3;
	o->w[0] = o->w[1] = o->w[2] = 1;
	o->effort = 1;
	o->so = 1;
	o->maxeval = 800;
	o->global = 100;
	o->starts = 2;
	o->ftol = 1e-7;
	o->xtol = 1e-4;
	o->seed = 1;
	o->harmonics = 8;
	o->accept = 4;
}

static void say(const msk_fit *F, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 2, 3)))
#endif
	;
static void say(const msk_fit *F, const char *fmt, ...)
{
	char line[512];
	va_list ap;
	if (!F->o.progress) return;
	va_start(ap, fmt);
	vsnprintf(line, sizeof line, fmt, ap);
	va_end(ap);
	F->o.progress(F->o.ctx, line);
}

/* deep copy: msk_model_copy */
static int model_copy(const msk_model *m, msk_model **out, msk_err *err) { return msk_model_copy(m, out, err); }

/* angular velocity from R(+e) and R(-e) (world frame) */
static void omega_fd(const double Ra[9], const double Rb[9], double e, double w[3])
{
	double A[9];
	int i, k, l;
	for (i = 0; i < 3; i++)
		for (k = 0; k < 3; k++) {
			double s = 0;
			for (l = 0; l < 3; l++) s += Ra[3 * i + l] * Rb[3 * k + l];
			A[3 * i + k] = s;
		}
	w[0] = (A[7] - A[5]) / (4 * e);
	w[1] = (A[2] - A[6]) / (4 * e);
	w[2] = (A[3] - A[1]) / (4 * e);
}

static void com(const msk_model *m, const msk_pose *P, int b, double x[3])
{
	msk_pose_apply(&P[b], m->body[b].com, x);
}

/* Smoothed reference of dof j at time t: c0 + c1 p + sum_k (a_k cos 2 pi k p
 * + b_k sin 2 pi k p), p = t / T; value and first two time derivatives. */
static double smooth_eval(const msk_fit *F, int j, double t, double *d1, double *d2)
{
	const double *c = F->cf + (size_t)j * (2 * F->nh + 2);
	double p = t / F->T, y = c[0] + c[1] * p, y1 = c[1], y2 = 0;
	int k;
	if (F->nh == 0) return msk_fn_eval(&F->sp[j], t, d1, d2);
	for (k = 1; k <= F->nh; k++) {
		double w = 2 * PI * k, cs = cos(w * p), sn = sin(w * p), a = c[2 * k], b = c[2 * k + 1];
		y += a * cs + b * sn;
		y1 += w * (-a * sn + b * cs);
		y2 += -w * w * (a * cs + b * sn);
	}
	if (d1) *d1 = y1 / F->T;
	if (d2) *d2 = y2 / (F->T * F->T);
	return y;
}

/* least-squares fit of the line + harmonics to the reference samples */
static int smooth_fit(msk_fit *F, msk_err *err)
{
	int n = 2 * F->nh + 2, j, f, a, b, k;
	double *N, *r, *phi;
	if (F->nh == 0) {         /* no smoothing: FMM splines through the samples */
		double *tt = malloc(sizeof(double) * (size_t)F->nf * 2);
		if (!tt || !(F->sp = calloc((size_t)F->ndof, sizeof(msk_fn)))) { free(tt); return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); }
		for (j = 0; j < F->ndof; j++) {
			for (f = 0; f < F->nf; f++) { tt[f] = msk_fit_time(F, f); tt[F->nf + f] = F->ref[f * F->ndof + j]; }
			if ((k = msk_fn_set(&F->sp[j], MSK_FN_SIMM, F->nf, tt, tt + F->nf))) { free(tt); return msk_err_set(err, k, "", 0, 0, "reference spline failed"); }
		}
		free(tt);
		return 0;
	}
	N = malloc(sizeof(double) * (size_t)n * (size_t)(n + 2));
	if (!N) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	r = N + (size_t)n * n; phi = r + n;
	for (j = 0; j < F->ndof; j++) {
		double *c = F->cf + (size_t)j * n;
		memset(N, 0, sizeof(double) * (size_t)n * (size_t)(n + 1));
		for (f = 0; f < F->nf; f++) {
			double p = (double)f / (F->nf - 1), y = F->ref[f * F->ndof + j];
			phi[0] = 1; phi[1] = p;
			for (k = 1; k <= F->nh; k++) { phi[2 * k] = cos(2 * PI * k * p); phi[2 * k + 1] = sin(2 * PI * k * p); }
			for (a = 0; a < n; a++) {
				r[a] += phi[a] * y;
				for (b = 0; b < n; b++) N[a * n + b] += phi[a] * phi[b];
			}
		}
		memcpy(c, r, sizeof(double) * (size_t)n);
		if (msk_linalg_chol_solve(N, c, n)) { free(N); return msk_err_set(err, MSK_EINVAL, "", 0, 0, "reference smoothing: too many harmonics for %d samples", F->nf); }
	}
	free(N);
	return 0;
}

/* full coordinates at frame time t (dofs from the smoothed reference) */
static void state_at(const msk_fit *F, double t, double *q, double *qd, double *qdd)
{
	int j, c;
	memcpy(q, F->qbase, sizeof(double) * (size_t)F->m->ncoord);
	for (j = 0; j < F->ndof; j++) {
		double d1, d2;
		c = F->dof[j];
		q[c] = smooth_eval(F, j, t, &d1, &d2);
		if (qd) qd[j] = d1;
		if (qdd) qdd[j] = d2;
	}
	msk_model_couple(F->m, q);
}

/* q + s (qd along the dofs), coupled */
static void shift(const msk_fit *F, const double *q, const double *dir, double s, double *out)
{
	int j;
	memcpy(out, q, sizeof(double) * (size_t)F->m->ncoord);
	for (j = 0; j < F->ndof; j++) out[F->dof[j]] += s * dir[j];
	msk_model_couple(F->m, out);
}

#define EPS_J 1e-6     /* rad: Jacobians */
#define EPS_W 1e-6     /* s: angular velocity */
#define EPS_T 1e-3     /* s: velocity-product terms */

/* generalised forces the dofs need at every frame (inverse dynamics).
 * Pose sets per frame: 0 q; 1, 2 q -+ eps_t qd; 3, 4 q -+ eps_w qd;
 * 5, 6 (q + eps_t qd) -+ eps_w qd; 7, 8 (q - eps_t qd) -+ eps_w qd;
 * 9, 10 q -+ eps_j qdd; 11 + 2j, 12 + 2j q -+ eps_j e_j. */
static int inverse_dynamics(msk_fit *F, msk_err *err)
{
	const msk_model *m = F->m;
	int nc = m->ncoord, nb = m->nbody, nd = F->ndof, ns = 11 + 2 * nd, f, j, b, k, i;
	double *q = malloc(sizeof(double) * (size_t)nc * 4), *qa = q + nc, *qb = q + 2 * nc, *qc = q + 3 * nc;
	double qd[16], qdd[16], e[16];
	msk_pose *P = malloc(sizeof(msk_pose) * (size_t)nb * (size_t)ns);
#define PS(set, body) (&P[(size_t)(set) * nb + (body)])
	if (!q || !P) { free(q); free(P); return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); }
	for (f = 0; f < F->nf; f++) {
		state_at(F, msk_fit_time(F, f), q, qd, qdd);
		msk_kin_poses(m, q, PS(0, 0));
		shift(F, q, qd, EPS_T, qa); msk_kin_poses(m, qa, PS(1, 0));
		shift(F, q, qd, -EPS_T, qb); msk_kin_poses(m, qb, PS(2, 0));
		shift(F, q, qd, EPS_W, qc); msk_kin_poses(m, qc, PS(3, 0));
		shift(F, q, qd, -EPS_W, qc); msk_kin_poses(m, qc, PS(4, 0));
		shift(F, qa, qd, EPS_W, qc); msk_kin_poses(m, qc, PS(5, 0));
		shift(F, qa, qd, -EPS_W, qc); msk_kin_poses(m, qc, PS(6, 0));
		shift(F, qb, qd, EPS_W, qc); msk_kin_poses(m, qc, PS(7, 0));
		shift(F, qb, qd, -EPS_W, qc); msk_kin_poses(m, qc, PS(8, 0));
		shift(F, q, qdd, EPS_J, qc); msk_kin_poses(m, qc, PS(9, 0));
		shift(F, q, qdd, -EPS_J, qc); msk_kin_poses(m, qc, PS(10, 0));
		for (j = 0; j < nd; j++) {
			for (k = 0; k < nd; k++) e[k] = k == j;
			shift(F, q, e, EPS_J, qc); msk_kin_poses(m, qc, PS(11 + 2 * j, 0));
			shift(F, q, e, -EPS_J, qc); msk_kin_poses(m, qc, PS(12 + 2 * j, 0));
		}
		for (j = 0; j < nd; j++) F->tau[f * nd + j] = 0;
		for (b = 1; b < nb; b++) {
			const msk_body *B = &m->body[b];
			double x0[3], xa[3], xb[3], x1[3], x2[3], acc[3], w[3], wa[3], wb[3], w2[3], alpha[3];
			double Iw[9], Ib[9], Ia[3], Iww[3], tb[3], fb[3];
			const double *R;
			if (!(B->mass > 0)) continue;
			com(m, PS(0, 0), b, x0); com(m, PS(1, 0), b, xa); com(m, PS(2, 0), b, xb);
			com(m, PS(9, 0), b, x1); com(m, PS(10, 0), b, x2);
			omega_fd(PS(3, b)->R, PS(4, b)->R, EPS_W, w);
			omega_fd(PS(5, b)->R, PS(6, b)->R, EPS_W, wa);
			omega_fd(PS(7, b)->R, PS(8, b)->R, EPS_W, wb);
			omega_fd(PS(9, b)->R, PS(10, b)->R, EPS_J, w2);
			for (k = 0; k < 3; k++) {
				/* a = J qdd + qd' H qd;  alpha = Jw qdd + (dJw/dt) qd */
				acc[k] = (x1[k] - x2[k]) / (2 * EPS_J) + (xa[k] - 2 * x0[k] + xb[k]) / (EPS_T * EPS_T);
				alpha[k] = w2[k] + (wa[k] - wb[k]) / (2 * EPS_T);
			}
			/* world inertia about the COM: R Ib R' */
			Ib[0] = B->inertia[0]; Ib[4] = B->inertia[1]; Ib[8] = B->inertia[2];
			Ib[1] = Ib[3] = B->inertia[3]; Ib[2] = Ib[6] = B->inertia[4]; Ib[5] = Ib[7] = B->inertia[5];
			R = PS(0, b)->R;
			for (i = 0; i < 3; i++)
				for (k = 0; k < 3; k++) {
					double s = 0;
					int l, n2;
					for (l = 0; l < 3; l++) for (n2 = 0; n2 < 3; n2++) s += R[3 * i + l] * Ib[3 * l + n2] * R[3 * k + n2];
					Iw[3 * i + k] = s;
				}
			for (i = 0; i < 3; i++) {
				Ia[i] = Iw[3 * i] * alpha[0] + Iw[3 * i + 1] * alpha[1] + Iw[3 * i + 2] * alpha[2];
				Iww[i] = Iw[3 * i] * w[0] + Iw[3 * i + 1] * w[1] + Iw[3 * i + 2] * w[2];
			}
			tb[0] = Ia[0] + w[1] * Iww[2] - w[2] * Iww[1];
			tb[1] = Ia[1] + w[2] * Iww[0] - w[0] * Iww[2];
			tb[2] = Ia[2] + w[0] * Iww[1] - w[1] * Iww[0];
			for (k = 0; k < 3; k++) fb[k] = B->mass * (acc[k] - m->gravity[k]);
			for (j = 0; j < nd; j++) {
				double jw[3];
				com(m, PS(11 + 2 * j, 0), b, x1); com(m, PS(12 + 2 * j, 0), b, x2);
				omega_fd(PS(11 + 2 * j, b)->R, PS(12 + 2 * j, b)->R, EPS_J, jw);
				for (k = 0; k < 3; k++)
					F->tau[f * nd + j] += fb[k] * (x1[k] - x2[k]) / (2 * EPS_J) + tb[k] * jw[k];
			}
		}
	}
#undef PS
	free(q); free(P);
	return 0;
}

/* moment arms, active capacities and passive forces at every frame */
static int capacities(msk_fit *F, msk_err *err)
{
	const msk_model *m = F->m;
	int nc = m->ncoord, nd = F->ndof, nu = F->nu, f, j, k, i, rc;
	double *q = malloc(sizeof(double) * (size_t)nc), qd[16], r[16];
	if (!q) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	for (f = 0; f < F->nf; f++) {
		state_at(F, msk_fit_time(F, f), q, qd, NULL);
		for (j = 0; j < nd; j++) F->pas[f * nd + j] = 0;
		for (k = 0; k < nu; k++) {
			const msk_muscle *mu = &m->mus[F->use[k]];
			double lmt = msk_path_length(m, 0, F->use[k], q), vmt = 0;
			msk_mtu_out o1, o0;
			for (j = 0; j < nd; j++) { r[j] = msk_path_moment_arm(m, 0, F->use[k], F->dof[j], q); vmt -= r[j] * qd[j]; }
			if ((rc = msk_mtu_rigid(mu, lmt, vmt, 1, &o1)) || (rc = msk_mtu_rigid(mu, lmt, vmt, 0, &o0))) {
				free(q);
				return msk_err_set(err, rc, "", 0, 0, "muscle %s at %.4g s of the reference: force failed", mu->name, msk_fit_time(F, f));
			}
			for (j = 0; j < nd; j++) {
				F->A[((size_t)f * nd + j) * nu + k] = r[j] * (o1.ft - o0.ft);
				F->pas[f * nd + j] += r[j] * o0.ft;
			}
		}
		for (i = 0; i < m->nlig; i++) {
			double L = msk_path_length(m, 1, i, q), v = 0, fl;
			for (j = 0; j < nd; j++) { r[j] = msk_path_moment_arm(m, 1, i, F->dof[j], q); v -= r[j] * qd[j]; }
			fl = msk_lig_eval(&m->lig[i], L, v, NULL, NULL);
			if (!isfinite(fl)) { free(q); return msk_err_set(err, MSK_EINVAL, "", 0, 0, "ligament %s: force failed", m->lig[i].name); }
			for (j = 0; j < nd; j++) F->pas[f * nd + j] += r[j] * fl;
		}
	}
	free(q);
	return 0;
}

static int static_opt(msk_fit *F, msk_err *err)
{
	int nd = F->ndof, nu = F->nu, nf = F->nf, f, j, k, rc;
	double *b = malloc(sizeof(double) * (size_t)nf * (size_t)nd), *w = malloc(sizeof(double) * (size_t)nu * 3);
	double *x = malloc(sizeof(double) * (size_t)nf * (size_t)nu);
	if (!b || !w || !x) { free(b); free(w); free(x); return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); }
	for (f = 0; f < nf; f++) for (j = 0; j < nd; j++) b[f * nd + j] = F->tau[f * nd + j] - F->pas[f * nd + j];
	for (k = 0; k < nu; k++) { w[k] = 1; w[nu + k] = F->m->mus[F->use[k]].amin; w[2 * nu + k] = 1; }
	rc = msk_so_solve(nf, nd, nu, F->A, b, w, w + nu, w + 2 * nu, x, &F->so, err);
	if (!rc)
		for (f = 0; f < nf; f++) {
			for (k = 0; k < F->nm; k++) F->act[f * F->nm + k] = 0;
			for (k = 0; k < nu; k++) F->act[f * F->nm + F->use[k]] = x[f * nu + k];
		}
	free(b); free(w); free(x);
	return rc;
}

/* excitation from activation: invert da/dt = (u - a) / tau(u, a) */
static void so_excitation(msk_fit *F)
{
	int f, k, nf = F->nf, nm = F->nm;
	double dt = F->T / (nf - 1);
	for (f = 0; f < nf; f++)
		for (k = 0; k < F->nu; k++) {
			int i = F->use[k];
			const msk_muscle *mu = &F->m->mus[i];
			double a = F->act[f * nm + i], da, tau, u;
			if (f == 0) da = (F->act[nm + i] - a) / dt;
			else if (f == nf - 1) da = (a - F->act[(f - 1) * nm + i]) / dt;
			else da = (F->act[(f + 1) * nm + i] - F->act[(f - 1) * nm + i]) / (2 * dt);
			tau = msk_act_tau(mu, da > 0, a);
			u = a + tau * da;
			F->base[f * nm + i] = u < 0 ? 0 : u > 1 ? 1 : u;
		}
}

static int add_members(msk_fit *F, int ch, const char *name, int sign, msk_err *err)
{
	const msk_model *m = F->m;
	int g = msk_model_group(m, name), i, k, any = 0;
	if (g < 0) {
		int mi = msk_model_muscle(m, name);
		if (mi < 0 || m->mus[mi].placeholder)
			return msk_err_set(err, MSK_ENOTFOUND, "", 0, 0, "no muscle group or muscle '%s' in model %s", name, m->name);
		for (k = 0; k < F->nu; k++) if (F->use[k] == mi) { F->chm[ch * F->nm + mi] = (signed char)sign; any = 1; }
	} else
		for (i = 0; i < m->group[g].n; i++) {
			int mi = m->group[g].mus[i];
			for (k = 0; k < F->nu; k++) if (F->use[k] == mi) { F->chm[ch * F->nm + mi] = (signed char)sign; any = 1; }
		}
	if (!any) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "'%s': none of its muscles crosses the fitted joints", name);
	return 0;
}

static int channels(msk_fit *F, msk_err *err)
{
	char def[512], *dup, *save = NULL, *t;
	const char *spec = F->o.groups;
	int n = 0, rc = 0;
	if (!spec) {              /* the antagonist pair of each fitted hip/knee/ankle flexion */
		static const char *const pre[3] = { "hip_flexion", "knee_angle", "ankle_angle" };
		static const char *const pair[3][2] = { { "hip-flexion", "hip-extension" }, { "knee-flexion", "knee-extension" },
		                                        { "ankle-dorsiflexion", "ankle-plantarflexion" } };
		size_t len = 0;
		int j, k;
		def[0] = 0;
		for (j = 0; j < F->ndof; j++) {
			const char *nm = F->m->coord[F->dof[j]].name;
			for (k = 0; k < 3; k++) {
				size_t L = strlen(pre[k]);
				if (!strncmp(nm, pre[k], L) && (nm[L] == 0 || nm[L] == '_') && len < sizeof def)
					len += (size_t)snprintf(def + len, sizeof def - len, "%s%s%s/%s%s", len ? "," : "",
					                        pair[k][0], nm + L, pair[k][1], nm + L);
			}
		}
		if (!def[0]) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "no default parameter channels for these coordinates: give the muscle groups");
		spec = def;
	}
	if (!(dup = strdup(spec))) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	for (t = dup; *t; t++) if (*t == ',') n++;
	F->nch = n + 1;
	if (!(F->chm = calloc((size_t)F->nch * (size_t)F->nm, 1))) { free(dup); return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); }
	n = 0;
	for (t = strtok_r(dup, ",", &save); t && !rc; t = strtok_r(NULL, ",", &save), n++) {
		char *sl = strchr(t, '/');
		if (sl) {
			*sl = 0;
			if (!*t || !sl[1]) { rc = msk_err_set(err, MSK_EINVAL, "", 0, 0, "channel '%s/%s': expected G+/G-", t, sl + 1); break; }
			if (!(rc = add_members(F, n, t, 1, err))) rc = add_members(F, n, sl + 1, -1, err);
		} else rc = add_members(F, n, t, 2, err);
	}
	if (!rc && n != F->nch) rc = msk_err_set(err, MSK_EINVAL, "", 0, 0, "channels '%s': empty item", spec);
	free(dup);
	return rc;
}

int msk_fit_new(const msk_model *m0, int ndof, const char *const *dofs, int nf,
                const double *ref, const double *qfix, const msk_fit_opts *o,
                msk_fit **out, msk_err *err)
{
	msk_fit *F;
	msk_model *m;
	int rc, j, c, i, nc;
	*out = NULL;
	if (ndof < 1 || ndof > 16 || nf < 4 || !dofs || !ref)
		return msk_err_set(err, MSK_EINVAL, "", 0, 0, "fit: need 1..16 dofs and at least 4 reference samples");
	if (!(F = calloc(1, sizeof *F))) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	F->m0 = m0;
	if (o) F->o = *o; else msk_fit_opts_default(&F->o);
	if (!(F->o.cycle > 0) || !(F->o.step > 0) || F->o.step > 0.1 || F->o.nodes < 1 || F->o.harmonics < 0 ||
	    2 * F->o.harmonics + 2 > nf || !(F->o.bound >= 0) ||
	    F->o.maxeval < 0 || F->o.global < 0 || F->o.starts < 0 || !(F->o.effort >= 0) || !(F->o.maxtime >= 0)) {
		free(F);
		return msk_err_set(err, MSK_EINVAL, "", 0, 0, "fit: bad options (cycle and step > 0, nodes >= 1, bound >= 0, counts >= 0)");
	}
	for (j = 0; j < 3; j++)
		if (!(F->o.w[j] >= 0)) { free(F); return msk_err_set(err, MSK_EINVAL, "", 0, 0, "fit: weights must be >= 0"); }
	if ((rc = model_copy(m0, &F->m, err))) { free(F); return rc; }
	m = F->m;
	nc = m->ncoord;
	F->ndof = ndof; F->nf = nf; F->nm = m->nmus; F->T = F->o.cycle; F->K = F->o.nodes;
	F->dof = calloc((size_t)ndof, sizeof(int));
	F->use = calloc((size_t)m->nmus + 1, sizeof(int));
	F->ref = malloc(sizeof(double) * (size_t)nf * (size_t)ndof);
	F->nh = F->o.harmonics;
	F->cf = calloc((size_t)ndof * (size_t)(2 * F->nh + 2), sizeof(double));
	F->q0 = calloc((size_t)nc * 3 + 1, sizeof(double));
	F->tau = calloc((size_t)nf * (size_t)ndof * 2, sizeof(double));
	F->act = calloc((size_t)nf * (size_t)m->nmus * 3 + 1, sizeof(double));
	F->us = calloc((size_t)m->nmus + 1, sizeof(double));
	if (!F->dof || !F->use || !F->ref || !F->cf || !F->q0 || !F->tau || !F->act || !F->us) {
		msk_fit_free(F); return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	}
	F->qd0 = F->q0 + nc; F->qbase = F->q0 + 2 * nc;
	F->pas = F->tau + (size_t)nf * ndof;
	F->base = F->act + (size_t)nf * m->nmus; F->u = F->base + (size_t)nf * m->nmus;
	memcpy(F->ref, ref, sizeof(double) * (size_t)nf * (size_t)ndof);
	for (j = 0; j < ndof; j++) {
		int k;
		c = F->dof[j] = msk_model_coord(m, dofs[j]);
		if (c < 0) { msk_fit_free(F); return msk_err_set(err, MSK_ENOTFOUND, "", 0, 0, "no coordinate '%s' in model %s", dofs[j], m0->name); }
		if (m->coord[c].indep >= 0 || m->coord[c].locked || m->coord[c].type != MSK_COORD_ROT) {
			msk_fit_free(F);
			return msk_err_set(err, MSK_EINVAL, "", 0, 0, "coordinate '%s' is not a free rotational coordinate", dofs[j]);
		}
		for (k = 0; k < j; k++) if (F->dof[k] == c) { msk_fit_free(F); return msk_err_set(err, MSK_EINVAL, "", 0, 0, "coordinate '%s' given twice", dofs[j]); }
		for (i = 0; i < nf; i++)
			if (!isfinite(ref[i * ndof + j])) { msk_fit_free(F); return msk_err_set(err, MSK_EINVAL, "", 0, 0, "reference %s: not finite at sample %d", dofs[j], i); }
	}
	if ((rc = smooth_fit(F, err))) { msk_fit_free(F); return rc; }
	/* lock every other coordinate at qfix (or its default) */
	msk_model_default_q(m, F->qbase);
	for (c = 0; c < nc; c++) {
		int isdof = 0;
		for (j = 0; j < ndof; j++) if (F->dof[j] == c) isdof = 1;
		if (isdof || m->coord[c].indep >= 0) continue;
		if (qfix && isfinite(qfix[c])) F->qbase[c] = qfix[c];
		if (!m->coord[c].locked) {
			m->coord[c].locked = 1;
			m->coord[c].def = F->qbase[c];
		} else F->qbase[c] = m->coord[c].def;
	}
	/* muscles: those crossing a dof */
	F->nu = 0;
	for (i = 0; i < m->nmus; i++) {
		int cross = 0;
		if (m->mus[i].placeholder) continue;
		for (j = 0; j < ndof && !cross; j++) cross = msk_path_crosses(m, 0, i, F->dof[j]);
		if (cross) F->use[F->nu++] = i;
		else m->mus[i].placeholder = 1;
	}
	if (!F->nu) { msk_fit_free(F); return msk_err_set(err, MSK_EINVAL, "", 0, 0, "no muscle crosses the fitted coordinates"); }
	F->A = calloc((size_t)nf * (size_t)ndof * (size_t)F->nu + 1, sizeof(double));
	if (!F->A) { msk_fit_free(F); return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); }
	/* initial state */
	state_at(F, 0, F->q0, NULL, NULL);
	for (j = 0; j < ndof; j++) {
		double d1;
		smooth_eval(F, j, 0, &d1, NULL);
		F->qd0[F->dof[j]] = d1;
	}
	if ((rc = channels(F, err)) || (rc = inverse_dynamics(F, err)) || (rc = capacities(F, err)) ||
	    (rc = static_opt(F, err))) { msk_fit_free(F); return rc; }
	if (F->o.so) so_excitation(F);
	*out = F;
	return 0;
}

void msk_fit_free(msk_fit *F)
{
	if (!F) return;
	if (F->sp) { int j; for (j = 0; j < F->ndof; j++) msk_fn_clear(&F->sp[j]); }
	msk_model_free(F->m);
	free(F->sp);
	free(F->dof); free(F->use); free(F->ref); free(F->cf); free(F->q0); free(F->tau);
	free(F->A); free(F->act); free(F->chm); free(F->us); free(F->bx); free(F->xs); free(F->pts); free(F->pcost);
	free(F);
}

int msk_fit_nframes(const msk_fit *F) { return F->nf; }
void msk_fit_initial(const msk_fit *F, const double **q0, const double **qd0, int *nuse, const int **use)
{
	if (q0) *q0 = F->q0;
	if (qd0) *qd0 = F->qd0;
	if (nuse) *nuse = F->nu;
	if (use) *use = F->use;
}
const msk_model *msk_fit_model(const msk_fit *F) { return F->m; }
int msk_fit_nparams(const msk_fit *F) { return F->nch * F->K; }
double msk_fit_time(const msk_fit *F, int f) { return F->T * f / (F->nf - 1); }

void msk_fit_so(const msk_fit *F, const double **tau, const double **pas, const double **act, msk_so_info *info)
{
	if (tau) *tau = F->tau;
	if (pas) *pas = F->pas;
	if (act) *act = F->act;
	if (info) *info = F->so;
}

void msk_fit_so_balance(const msk_fit *F, int f, double *got, double *want)
{
	int j, k;
	for (j = 0; j < F->ndof; j++) {
		double s = F->pas[f * F->ndof + j];
		for (k = 0; k < F->nu; k++) s += F->A[((size_t)f * F->ndof + j) * F->nu + k] * F->act[f * F->nm + F->use[k]];
		got[j] = s;
		want[j] = F->tau[f * F->ndof + j];
	}
}

int msk_fit_set_base(msk_fit *F, const double *u)
{
	int f, k;
	for (f = 0; f < F->nf * F->nm; f++) if (!(u[f] >= 0 && u[f] <= 1)) return MSK_EINVAL;
	memset(F->base, 0, sizeof(double) * (size_t)F->nf * (size_t)F->nm);
	for (f = 0; f < F->nf; f++)
		for (k = 0; k < F->nu; k++) F->base[f * F->nm + F->use[k]] = u[f * F->nm + F->use[k]];
	return 0;
}

int msk_fit_set_target(msk_fit *F, const double *ref)
{
	int i;
	for (i = 0; i < F->nf * F->ndof; i++) if (!isfinite(ref[i])) return MSK_EINVAL;
	memcpy(F->ref, ref, sizeof(double) * (size_t)F->nf * (size_t)F->ndof);
	return 0;
}

/* channel value at time t: piecewise linear through K nodes */
static double node_val(const msk_fit *F, const double *x, int ch, double t)
{
	double s, w;
	int k;
	if (F->K == 1) return x[ch];
	s = t / F->T * (F->K - 1);
	if (s <= 0) return x[ch * F->K];
	if (s >= F->K - 1) return x[ch * F->K + F->K - 1];
	k = (int)floor(s);
	w = s - k;
	return (1 - w) * x[ch * F->K + k] + w * x[ch * F->K + k + 1];
}

void msk_fit_excitation(const msk_fit *F, const double *x, double *u)
{
	int f, k, c, nm = F->nm;
	memset(u, 0, sizeof(double) * (size_t)F->nf * (size_t)nm);
	for (f = 0; f < F->nf; f++) {
		double t = msk_fit_time(F, f), v[64];
		for (c = 0; c < F->nch && c < 64; c++) v[c] = x ? node_val(F, x, c, t) : 0;
		for (k = 0; k < F->nu; k++) {
			int i = F->use[k];
			double s = F->base[f * nm + i];
			for (c = 0; c < F->nch && c < 64; c++) {
				int g = F->chm[c * nm + i];
				if (g == 2 || (g == 1 && v[c] > 0)) s += v[c];
				else if (g == -1 && v[c] < 0) s -= v[c];
			}
			u[f * nm + i] = s < 0 ? 0 : s > 1 ? 1 : s;
		}
	}
}

double msk_fit_eval(msk_fit *F, const double *x, double *sim, double *rmse, int *failed, msk_err *err)
{
	msk_sim *s = NULL;
	msk_sim_opts so;
	msk_err e2;
	int nd = F->ndof, nf = F->nf, nm = F->nm, f, j, k, rc, fr = 1, fail = 0;
	double sse[16], wsum = 0, cost = 0, eff = 0, dtf = F->T / (nf - 1), tprev = 0, qprev[16], samp[16];
	double *smp = sim;
	if (!err) err = &e2;
	if (failed) *failed = 0;
	msk_fit_excitation(F, x, F->u);
	for (j = 0; j < nd; j++) sse[j] = 0;
	msk_sim_opts_default(&so);
	so.step = F->o.step;
	so.q0 = F->q0;
	so.qd0 = F->qd0;
	if ((rc = msk_sim_new(F->m, &so, &s, err)) || (rc = msk_sim_start(s, F->u, err))) { fail = 1; goto done; }
	for (j = 0; j < nd; j++) {
		qprev[j] = msk_sim_q(s)[F->dof[j]];
		if (smp) smp[j] = qprev[j];
		sse[j] += (qprev[j] - F->ref[j]) * (qprev[j] - F->ref[j]);
	}
	while (fr < nf) {
		/* the excitation at the step's midpoint, as simulate holds it
		 * (msk_sim_set_excitation) */
		double t = msk_sim_input_time(s);
		int f0 = (int)floor(t / dtf);
		if (f0 >= nf - 1) f0 = nf - 2;
		msk_sim_input_at(t, f0 * dtf, F->u + f0 * nm, dtf, F->u + (f0 + 1) * nm, F->nu, F->use, F->us);
		msk_sim_set_excitation(s, F->us);
		if ((rc = msk_sim_step(s, err))) { fail = 1; break; }
		t = msk_sim_time(s);
		while (fr < nf && msk_fit_time(F, fr) <= t + 1e-12) {
			double tf = msk_fit_time(F, fr), a = (tf - tprev) / (t - tprev);
			for (j = 0; j < nd; j++) {
				double qn = msk_sim_q(s)[F->dof[j]], v = qprev[j] + a * (qn - qprev[j]), e;
				samp[j] = v;
				e = v - F->ref[fr * nd + j];
				sse[j] += e * e;
				if (smp) smp[fr * nd + j] = v;
			}
			fr++;
		}
		for (j = 0; j < nd; j++) qprev[j] = msk_sim_q(s)[F->dof[j]];
		tprev = t;
	}
	(void)samp;
done:
	msk_sim_free(s);
	if (fail) {
		/* frames not reached count as 180 deg off */
		for (; fr < nf; fr++)
			for (j = 0; j < nd; j++) {
				sse[j] += PI * PI;
				if (smp) smp[fr * nd + j] = NAN;
			}
		if (failed) *failed = 1;
	}
	for (j = 0; j < nd; j++) {
		double wj = j < 3 ? F->o.w[j] : 1, ms = sse[j] / nf * MSK_DEG_PER_RAD * MSK_DEG_PER_RAD;
		if (rmse) rmse[j] = sqrt(ms);
		cost += wj * ms;
		wsum += wj;
	}
	cost = wsum > 0 ? cost / wsum : 0;
	for (f = 0; f < nf; f++) for (k = 0; k < F->nu; k++) { double v = F->u[f * nm + F->use[k]]; eff += v * v; }
	cost += F->o.effort * eff / ((double)nf * F->nu);
	if (fail) cost += PENALTY;
	return cost;
}

/* ---- NLopt driver ---- */
static double objective(unsigned n, const double *x, double *grad, void *data)
{
	msk_fit *F = data;
	double rm[16], c;
	int failed = 0;
	(void)grad;
	if (F->opt && F->nev >= F->o.maxeval) {   /* the budget is exact: NLopt may ask for more */
		nlopt_force_stop(F->opt);
		return HUGE_VAL;
	}
	c = msk_fit_eval(F, x, NULL, rm, &failed, NULL);
	F->nev++;
	if (F->o.tick) F->o.tick(F->o.ctx, F->nev, F->o.maxeval);
	if (!strcmp(F->stage, "global") && F->npts < F->cappts) {
		memcpy(F->pts + (size_t)F->npts * n, x, sizeof(double) * n);
		F->pcost[F->npts++] = c;
	}
	if (c < F->bcost) {
		F->bcost = c;
		memcpy(F->bx, x, sizeof(double) * n);
		if (F->ndof >= 3)
			say(F, "eval %d [%s] cost %.5g: rmse %s %.3f, %s %.3f, %s %.3f deg%s (%.1f s)", F->nev, F->stage, c,
			    F->m->coord[F->dof[0]].name, rm[0], F->m->coord[F->dof[1]].name, rm[1], F->m->coord[F->dof[2]].name, rm[2],
			    failed ? " (diverged)" : "", msk_wall_s() - F->t0);
		else
			say(F, "eval %d [%s] cost %.5g: rmse %s %.3f deg%s (%.1f s)", F->nev, F->stage, c,
			    F->m->coord[F->dof[0]].name, rm[0], failed ? " (diverged)" : "", msk_wall_s() - F->t0);
	}
	return c;
}

static const char *nlopt_why(int r)
{
	switch (r) {
	case NLOPT_SUCCESS: return "success";
	case NLOPT_STOPVAL_REACHED: return "target cost reached";
	case NLOPT_FTOL_REACHED: return "cost tolerance reached";
	case NLOPT_XTOL_REACHED: return "parameter tolerance reached";
	case NLOPT_MAXEVAL_REACHED: return "maximum evaluations reached";
	case NLOPT_MAXTIME_REACHED: return "time limit reached";
	case NLOPT_ROUNDOFF_LIMITED: return "roundoff limited";
	case NLOPT_FORCED_STOP: return "stopped";
	default: return "failure";
	}
}

static int stage(msk_fit *F, nlopt_algorithm alg, double *x, int maxeval, int *res)
{
	unsigned n = (unsigned)msk_fit_nparams(F);
	nlopt_opt opt = nlopt_create(alg, n);
	double *lb = malloc(sizeof(double) * n * 3), *ub = lb + n, *dx = lb + 2 * n, f;
	unsigned i;
	if (!opt || !lb) { nlopt_destroy(opt); free(lb); return MSK_ENOMEM; }
	for (i = 0; i < n; i++) {
		lb[i] = -F->o.bound; ub[i] = F->o.bound;
		if (x[i] < lb[i]) x[i] = lb[i];
		if (x[i] > ub[i]) x[i] = ub[i];
		dx[i] = F->o.bound / 4 > 0 ? F->o.bound / 4 : 1e-3;
	}
	nlopt_set_lower_bounds(opt, lb);
	nlopt_set_upper_bounds(opt, ub);
	nlopt_set_min_objective(opt, objective, F);
	nlopt_set_maxeval(opt, maxeval);
	if (F->deadline > 0) nlopt_set_maxtime(opt, F->deadline - msk_wall_s() > 0.01 ? F->deadline - msk_wall_s() : 0.01);
	if (F->o.stopval > 0) nlopt_set_stopval(opt, F->o.stopval);
	if (alg != NLOPT_GN_DIRECT_L) {
		nlopt_set_ftol_rel(opt, F->o.ftol);
		nlopt_set_xtol_abs1(opt, F->o.xtol);
		nlopt_set_initial_step(opt, dx);
	}
	F->opt = opt;
	*res = nlopt_optimize(opt, x, &f);
	if (*res == NLOPT_FORCED_STOP) *res = NLOPT_MAXEVAL_REACHED;
	F->opt = NULL;
	nlopt_destroy(opt);
	free(lb);
	return 0;
}

int msk_fit_run(msk_fit *F, double *x, msk_fit_result *res, msk_err *err)
{
	int n = msk_fit_nparams(F), i, s, r = NLOPT_SUCCESS, rc, left, conv = 0, nstart;
	double c0, rm[16], cbefore, *xl0;
	int failed;
	msk_fit_result R;
	memset(&R, 0, sizeof R);
	free(F->bx); free(F->xs); free(F->pts); free(F->pcost);
	F->bx = malloc(sizeof(double) * (size_t)n);
	F->xs = malloc(sizeof(double) * (size_t)n);
	F->cappts = F->o.global;
	F->pts = malloc(sizeof(double) * (size_t)n * (size_t)(F->cappts + 1));
	F->pcost = malloc(sizeof(double) * (size_t)(F->cappts + 1));
	F->npts = 0;
	xl0 = F->pts + (size_t)n * (size_t)F->cappts;
	if (!F->bx || !F->xs || !F->pts || !F->pcost) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	F->t0 = msk_wall_s();
	F->deadline = F->o.maxtime > 0 ? F->t0 + F->o.maxtime : 0;
	F->nev = 0;
	F->opt = NULL;
	F->bcost = HUGE_VAL;
	nlopt_srand(F->o.seed);
	memcpy(F->xs, x, sizeof(double) * (size_t)n);
	snprintf(F->stage, sizeof F->stage, "start");
	c0 = objective((unsigned)n, x, NULL, F);
	R.cost0 = c0;
	say(F, "%d parameters (%d channels x %d nodes, |v| <= %g), %d muscles, static optimisation: %d active-set "
	    "iterations, max moment residual %.2g, %d bounds active", n, F->nch, F->K, F->o.bound, F->nu, F->so.iter,
	    F->so.resid, F->so.nbound);
	if (F->o.maxeval == 0) conv = 1;
	else {
		left = F->o.maxeval - F->nev;
		/* global stage */
		if (F->o.global > 0 && left > 0 && n > 0) {
			double *xg = malloc(sizeof(double) * (size_t)n);
			int ge = F->o.global < left ? F->o.global : left;
			if (!xg) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
			memcpy(xg, x, sizeof(double) * (size_t)n);
			snprintf(F->stage, sizeof F->stage, "global");
			say(F, "global stage: GN_DIRECT_L, %d evaluations", ge);
			if ((rc = stage(F, NLOPT_GN_DIRECT_L, xg, ge, &r))) { free(xg); return msk_err_set(err, rc, "", 0, 0, "out of memory"); }
			say(F, "global stage: %s after %d evaluations, best cost %.5g", nlopt_why(r), F->nev, F->bcost);
			free(xg);
			r = NLOPT_MAXEVAL_REACHED;
		}
		/* local stages (multi-start): from the best point so far, then from
		 * the start point, then from the next best points of the global
		 * stage, each with all the evaluations left */
		nstart = F->o.starts;
		for (s = 0; s < nstart; s++) {
			double *xl = F->xs;
			left = F->o.maxeval - F->nev;
			if (left <= 0 || (F->deadline > 0 && msk_wall_s() >= F->deadline)) {
				if (s == 0) r = left <= 0 ? NLOPT_MAXEVAL_REACHED : NLOPT_MAXTIME_REACHED;
				break;
			}
			if (s == 0) memcpy(xl, F->bx, sizeof(double) * (size_t)n);
			else if (s == 1 && memcmp(x, F->bx, sizeof(double) * (size_t)n)) memcpy(xl, x, sizeof(double) * (size_t)n);
			else {
				int best = -1, k;
				for (k = 0; k < F->npts; k++)
					if (isfinite(F->pcost[k]) && (best < 0 || F->pcost[k] < F->pcost[best]) &&
					    memcmp(F->pts + (size_t)k * n, F->bx, sizeof(double) * (size_t)n)) best = k;
				if (best < 0) break;
				memcpy(xl, F->pts + (size_t)best * n, sizeof(double) * (size_t)n);
				F->pcost[best] = NAN;
			}
			snprintf(F->stage, sizeof F->stage, "local %d", s + 1);
			cbefore = F->bcost;
			memcpy(xl0, xl, sizeof(double) * (size_t)n);
			say(F, "local stage %d: LN_BOBYQA, up to %d evaluations", s + 1, left);
			if ((rc = stage(F, NLOPT_LN_BOBYQA, xl, left, &r))) return msk_err_set(err, rc, "", 0, 0, "out of memory");
			say(F, "local stage %d: %s, best cost %.5g", s + 1, nlopt_why(r), F->bcost);
			/* the best point is converged when the local search that found it
			 * (or that started from it and found nothing better) stopped on a
			 * tolerance */
			if (F->bcost < cbefore || !memcmp(xl0, F->bx, sizeof(double) * (size_t)n))
				conv = r == NLOPT_SUCCESS || r == NLOPT_STOPVAL_REACHED || r == NLOPT_FTOL_REACHED || r == NLOPT_XTOL_REACHED;
			if (r == NLOPT_STOPVAL_REACHED) break;
		}
		if ((F->o.stopval > 0 && F->bcost <= F->o.stopval) || F->bcost <= F->o.accept) conv = 1;
	}
	memcpy(x, F->bx, sizeof(double) * (size_t)n);
	R.cost = msk_fit_eval(F, x, NULL, rm, &failed, NULL);
	for (i = 0; i < F->ndof && i < 8; i++) R.rmse[i] = rm[i];
	R.nevals = F->nev;
	R.converged = conv && !failed;
	R.stop = r;
	R.seconds = msk_wall_s() - F->t0;
	if (res) *res = R;
	if (!R.converged)
		return msk_err_set(err, MSK_ECONVERGE, "", 0, 0, "the fit did not converge (%s after %d evaluations, %.1f s): best cost %.5g",
		                   failed ? "the best simulation diverges" : nlopt_why(r), F->nev, R.seconds, R.cost);
	return 0;
}
