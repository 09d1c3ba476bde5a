/* invdyn.c -- inverse dynamics by recursive Newton-Euler (msk_invdyn.h), and
 * the processing of sampled coordinates that OpenSim's inverse dynamics
 * tool applies (low-pass filter, quintic spline). */
#include "msk.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* ------------------------------------------------------------------ */
/* a skeleton with a free root */

int msk_invdyn_free_root(const msk_model *m, msk_model **out, msk_err *err)
{
	static const char *suf[6] = { "tilt", "list", "rotation", "tx", "ty", "tz" };
	static const double ax[6][3] = { { 0, 0, 1 }, { 1, 0, 0 }, { 0, 1, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
	msk_model *s;
	int b, j, c, k, root = -1;

	*out = NULL;
	if (!(s = msk_model_new())) return msk_err_set(err, MSK_ENOMEM, m->source, 0, 0, "out of memory");
	snprintf(s->name, sizeof s->name, "%s", m->name);
	snprintf(s->source, sizeof s->source, "%s", m->source);
	memcpy(s->gravity, m->gravity, sizeof s->gravity);
	for (b = 1; b < m->nbody; b++)
		if (msk_model_add_body(s, &m->body[b]) < 0) goto nomem;
	for (c = 0; c < m->ncoord; c++)
		if (msk_model_add_coord(s, &m->coord[c]) < 0) goto nomem;
	for (j = 0; j < m->njoint; j++) {
		const msk_joint *jt = &m->joint[j];
		int has = 0;
		for (k = 0; k < 6; k++) has |= jt->ax[k].coord >= 0;
		if (jt->parent == 0 && !has) {
			if (root >= 0)
				{ msk_model_free(s); return msk_err_set(err, MSK_EUNSUP, m->source, 0, 0, "more than one welded root joint (%s, %s)", m->joint[root].name, jt->name); }
			root = j;
		}
		if (msk_model_add_joint(s, jt) < 0) goto nomem;
	}
	if (root >= 0) {
		msk_joint *jt = &s->joint[root];
		double R[9], p[3];
		char nm[MSK_NAME + 16];
		msk_rot_xyz(jt->p_ori, R);
		msk_m3_tvec(R, jt->p_loc, p);   /* translations are along the rotated frame F */
		for (k = 0; k < 6; k++) {
			msk_coord cd;
			double id[2] = { 1, 0 };
			memset(&cd, 0, sizeof cd);
			snprintf(nm, sizeof nm, "%s_%s", s->body[jt->child].name, suf[k]);
			if (strlen(nm) >= sizeof cd.name)
				{ msk_model_free(s); return msk_err_set(err, MSK_EINVAL, m->source, 0, 0, "free root: name '%s' too long", nm); }
			if (msk_model_coord(s, nm) >= 0)
				{ msk_model_free(s); return msk_err_set(err, MSK_EINVAL, m->source, 0, 0, "free root: coordinate '%s' exists already", nm); }
			memcpy(cd.name, nm, strlen(nm) + 1);
			cd.type = k < 3 ? MSK_COORD_ROT : MSK_COORD_TRANS;
			cd.joint = root;
			cd.lo = k < 3 ? -PI : -1e4;
			cd.hi = k < 3 ? PI : 1e4;
			cd.def = k < 3 ? 0 : p[k - 3];
			cd.indep = -1;
			msk_fn_set(&cd.couple, MSK_FN_CONST, 1, NULL, (double[]){ 0 });
			c = msk_model_add_coord(s, &cd);
			msk_fn_clear(&cd.couple);
			if (c < 0) goto nomem;
			memcpy(jt->ax[k].axis, ax[k], sizeof ax[k]);
			jt->ax[k].coord = c;
			msk_fn_clear(&jt->ax[k].fn);
			if (msk_fn_set(&jt->ax[k].fn, MSK_FN_LINEAR, 2, NULL, id) < 0) goto nomem;
		}
		memset(jt->p_loc, 0, sizeof jt->p_loc);
		snprintf(jt->kind, sizeof jt->kind, "free");
	}
	*out = s;
	return 0;
nomem:
	msk_model_free(s);
	return msk_err_set(err, MSK_ENOMEM, m->source, 0, 0, "out of memory");
}

/* ------------------------------------------------------------------ */
/* second-order jets in time: [0] value, [1] d/dt, [2] d2/dt2 */

typedef struct jpose { double R[3][9]; double p[3][3]; } jpose;

static void jp_ident(jpose *X)
{
	memset(X, 0, sizeof *X);
	X->R[0][0] = X->R[0][4] = X->R[0][8] = 1;
}

/* C = A B (C may not alias) */
static void jp_mul(const jpose *A, const jpose *B, jpose *C)
{
	double T[9], t[3];
	int i, k;
	for (k = 0; k < 3; k++) { memset(C->R[k], 0, sizeof C->R[k]); memcpy(C->p[k], A->p[k], sizeof C->p[k]); }
	/* R: C0 = A0B0, C1 = A1B0 + A0B1, C2 = A2B0 + 2A1B1 + A0B2; p likewise with + pA */
	{
		static const int ia[6] = { 0, 1, 0, 2, 1, 0 }, ib[6] = { 0, 0, 1, 0, 1, 2 }, oc[6] = { 0, 1, 1, 2, 2, 2 };
		static const double w[6] = { 1, 1, 1, 1, 2, 1 };
		for (k = 0; k < 6; k++) {
			msk_m3_mul(A->R[ia[k]], B->R[ib[k]], T);
			msk_m3_vec(A->R[ia[k]], B->p[ib[k]], t);
			for (i = 0; i < 9; i++) C->R[oc[k]][i] += w[k] * T[i];
			for (i = 0; i < 3; i++) C->p[oc[k]][i] += w[k] * t[i];
		}
	}
}

/* jet of a rotation by v(t) about unit axis u */
static void jrot(const double u[3], const double v[3], double R[3][9])
{
	double K[9] = { 0, -u[2], u[1], u[2], 0, -u[0], -u[1], u[0], 0 }, KR[9], KKR[9];
	int i;
	msk_rot_axis(u, v[0], R[0]);
	msk_m3_mul(K, R[0], KR);
	msk_m3_mul(K, KR, KKR);
	for (i = 0; i < 9; i++) {
		R[1][i] = v[1] * KR[i];
		R[2][i] = v[2] * KR[i] + v[1] * v[1] * KKR[i];
	}
}

/* jet of the composition f(x(t)) */
static void jcomp(const msk_fn *f, const double x[3], double y[3])
{
	double d1 = 0, d2 = 0;
	y[0] = msk_fn_eval(f, x[0], &d1, &d2);
	y[1] = d1 * x[1];
	y[2] = d2 * x[1] * x[1] + d1 * x[2];
}

/* jet of coordinate c (coupled ones through their coupler) */
static void cjet(const msk_model *m, const double *q, const double *qd, const double *qdd, int c, double y[3])
{
	const msk_coord *cd = &m->coord[c];
	if (cd->indep >= 0 && cd->indep != c) {
		double x[3];
		cjet(m, q, qd, qdd, cd->indep, x);
		jcomp(&cd->couple, x, y);
		return;
	}
	y[0] = q[c]; y[1] = qd ? qd[c] : 0; y[2] = qdd ? qdd[c] : 0;
}

/* the jet of joint j's X_PC (the construction of msk_kin_joint) */
static void joint_jet(const msk_model *m, int j, const double *q, const double *qd, const double *qdd, jpose *X)
{
	const msk_joint *jt = &m->joint[j];
	jpose FM, T, PF, MC;
	int k, i;
	jp_ident(&FM);
	for (k = 0; k < 6; k++) {
		const msk_taxis *a = &jt->ax[k];
		double x[3] = { 0, 0, 0 }, v[3], u[3], n = sqrt(a->axis[0] * a->axis[0] + a->axis[1] * a->axis[1] + a->axis[2] * a->axis[2]);
		if (a->coord >= 0) cjet(m, q, qd, qdd, a->coord, x);
		jcomp(&a->fn, x, v);
		if (n == 0) continue;
		for (i = 0; i < 3; i++) u[i] = a->axis[i] / n;
		if (k < 3) {
			jpose Rk;
			memset(&Rk, 0, sizeof Rk);
			jrot(u, v, Rk.R);
			jp_mul(&FM, &Rk, &T);
			FM = T;
		} else {
			int d;
			for (d = 0; d < 3; d++)
				for (i = 0; i < 3; i++) FM.p[d][i] += v[d] * u[i];
		}
	}
	jp_ident(&PF);
	msk_rot_xyz(jt->p_ori, PF.R[0]);
	memcpy(PF.p[0], jt->p_loc, sizeof PF.p[0]);
	{
		msk_pose CM, CMi;
		msk_rot_xyz(jt->c_ori, CM.R);
		memcpy(CM.p, jt->c_loc, sizeof CM.p);
		msk_pose_inv(&CM, &CMi);
		jp_ident(&MC);
		memcpy(MC.R[0], CMi.R, sizeof CMi.R);
		memcpy(MC.p[0], CMi.p, sizeof CMi.p);
	}
	jp_mul(&PF, &FM, &T);
	jp_mul(&T, &MC, X);
}

/* vee of the antisymmetric part of A */
static void vee(const double A[9], double w[3])
{
	w[0] = 0.5 * (A[7] - A[5]);
	w[1] = 0.5 * (A[2] - A[6]);
	w[2] = 0.5 * (A[3] - A[1]);
}

static void mul_abt(const double A[9], const double B[9], double C[9])   /* C = A B' */
{
	int i, j;
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++) C[3 * i + j] = A[3 * i] * B[3 * j] + A[3 * i + 1] * B[3 * j + 1] + A[3 * i + 2] * B[3 * j + 2];
}

static int kin_all(const msk_model *m, const double *q, const double *qd, const double *qdd,
                   msk_pose *pose, double *w, double *al, double *vc, double *ac)
{
	jpose *G = malloc((size_t)m->nbody * sizeof *G);
	int b, i;
	if (!G) return MSK_ENOMEM;
	jp_ident(&G[0]);
	for (b = 0; b < m->nbody; b++) {
		const msk_body *bd = &m->body[b];
		double T[9], c1[3], c2[3];
		if (b > 0) {
			int j = bd->joint;
			if (j < 0) jp_ident(&G[b]);
			else {
				jpose X;
				joint_jet(m, j, q, qd, qdd, &X);
				jp_mul(&G[m->joint[j].parent], &X, &G[b]);
			}
		}
		if (pose) { memcpy(pose[b].R, G[b].R[0], sizeof pose[b].R); memcpy(pose[b].p, G[b].p[0], sizeof pose[b].p); }
		if (w) { mul_abt(G[b].R[1], G[b].R[0], T); vee(T, w + 3 * b); }
		if (al) { mul_abt(G[b].R[2], G[b].R[0], T); vee(T, al + 3 * b); }
		msk_m3_vec(G[b].R[1], bd->com, c1);
		msk_m3_vec(G[b].R[2], bd->com, c2);
		for (i = 0; i < 3; i++) { c1[i] += G[b].p[1][i]; c2[i] += G[b].p[2][i]; }
		if (vc) memcpy(vc + 3 * b, c1, sizeof c1);
		if (ac) memcpy(ac + 3 * b, c2, sizeof c2);
	}
	free(G);
	return 0;
}

int msk_invdyn_kin(const msk_model *m, const double *q, const double *qd, const double *qdd,
                   msk_pose *pose, double *w, double *al, double *vc, double *ac)
{
	double *qc;
	int rc;
	if (!(qc = malloc((size_t)(m->ncoord + 1) * sizeof *qc))) return MSK_ENOMEM;
	memcpy(qc, q, (size_t)m->ncoord * sizeof *qc);
	msk_model_couple(m, qc);
	rc = kin_all(m, qc, qd, qdd, pose, w, al, vc, ac);
	free(qc);
	return rc;
}

/* does coordinate a follow c (a's chain of drivers reaches c)? */
static int follows(const msk_model *m, int a, int c)
{
	int d;
	for (d = 0; a >= 0 && d <= m->ncoord; d++) {
		if (a == c) return 1;
		if (m->coord[a].indep == a) return 0;
		a = m->coord[a].indep;
	}
	return 0;
}

int msk_invdyn_solve(const msk_model *m, const double *q, const double *qd, const double *qdd,
                     int nload, const msk_invdyn_load *load, double *tau, double root[6])
{
	size_t nb = (size_t)m->nbody;
	msk_pose *pose = malloc(nb * sizeof *pose);
	double *w = malloc(3 * nb * sizeof *w), *al = malloc(3 * nb * sizeof *al), *ac = malloc(3 * nb * sizeof *ac);
	double *W = calloc(6 * nb, sizeof *W), *qc = malloc((size_t)(m->ncoord + 1) * sizeof *qc);
	int b, i, c, j, k, rc = 0;

	if (!pose || !w || !al || !ac || !W || !qc) { rc = MSK_ENOMEM; goto out; }
	memcpy(qc, q, (size_t)m->ncoord * sizeof *qc);
	msk_model_couple(m, qc);
	if ((rc = kin_all(m, qc, qd, qdd, pose, w, al, NULL, ac)) < 0) goto out;
	/* each body's wrench about the ground origin: inertial - gravity */
	for (b = 1; b < m->nbody; b++) {
		const msk_body *bd = &m->body[b];
		const double *I6 = bd->inertia;
		double Ib[9] = { I6[0], I6[3], I6[4], I6[3], I6[1], I6[5], I6[4], I6[5], I6[2] };
		double T[9], Ig[9], Iw[3], Ia[3], wxIw[3], cg[3], F[3], Mc[3], cxF[3];
		msk_m3_mul(pose[b].R, Ib, T);
		mul_abt(T, pose[b].R, Ig);
		msk_m3_vec(Ig, w + 3 * b, Iw);
		msk_m3_vec(Ig, al + 3 * b, Ia);
		msk_v3_cross(w + 3 * b, Iw, wxIw);
		msk_pose_apply(&pose[b], bd->com, cg);
		for (i = 0; i < 3; i++) { F[i] = bd->mass * (ac[3 * b + i] - m->gravity[i]); Mc[i] = Ia[i] + wxIw[i]; }
		msk_v3_cross(cg, F, cxF);
		for (i = 0; i < 3; i++) { W[6 * b + i] = F[i]; W[6 * b + 3 + i] = cxF[i] + Mc[i]; }
	}
	for (k = 0; k < nload; k++) {
		const msk_invdyn_load *L = &load[k];
		double f[3], t[3], p[3], pxf[3];
		if (L->body <= 0 || L->body >= m->nbody || L->f_in < 0 || L->f_in >= m->nbody || L->p_in < 0 || L->p_in >= m->nbody)
			{ rc = MSK_EINVAL; goto out; }
		msk_m3_vec(pose[L->f_in].R, L->f, f);
		msk_m3_vec(pose[L->f_in].R, L->t, t);
		msk_pose_apply(&pose[L->p_in], L->p, p);
		msk_v3_cross(p, f, pxf);
		for (i = 0; i < 3; i++) { W[6 * L->body + i] -= f[i]; W[6 * L->body + 3 + i] -= pxf[i] + t[i]; }
	}
	/* subtree sums, leaves first (parents precede children) */
	for (b = m->nbody - 1; b >= 1; b--) {
		int jb = m->body[b].joint, P = jb >= 0 ? m->joint[jb].parent : 0;
		if (P > 0) for (i = 0; i < 6; i++) W[6 * P + i] += W[6 * b + i];
	}
	if (root) {
		memset(root, 0, 6 * sizeof *root);
		for (b = 1; b < m->nbody; b++) {
			int jb = m->body[b].joint;
			if (jb >= 0 && m->joint[jb].parent == 0) for (i = 0; i < 6; i++) root[i] += W[6 * b + i];
		}
	}
	/* generalised forces: the subtree wrench's power on each joint's motion */
	for (c = 0; c < m->ncoord; c++) {
		tau[c] = 0;
		if (m->coord[c].indep >= 0 && m->coord[c].indep != c) continue;
		for (j = 0; j < m->njoint; j++) {
			const msk_joint *jt = &m->joint[j];
			msk_pose X;
			double wr[3], vr[3], wg[3], vg[3], t[3], vO[3];
			int mv = 0;
			for (k = 0; k < 6 && !mv; k++) mv = jt->ax[k].coord >= 0 && follows(m, jt->ax[k].coord, c);
			if (!mv) continue;
			msk_kin_joint_rate(m, j, qc, c, &X, wr, vr);
			msk_m3_vec(pose[jt->parent].R, wr, wg);
			msk_m3_vec(pose[jt->parent].R, vr, vg);
			msk_v3_cross(wg, pose[jt->child].p, t);
			for (i = 0; i < 3; i++) vO[i] = vg[i] - t[i];
			for (i = 0; i < 3; i++) tau[c] += W[6 * jt->child + i] * vO[i] + W[6 * jt->child + 3 + i] * wg[i];
		}
	}
out:
	free(pose); free(w); free(al); free(ac); free(W); free(qc);
	return rc;
}

/* ------------------------------------------------------------------ */
/* OpenSim's coordinate processing */

/* 3rd-order Butterworth, one pass (OpenSim Signal::LowpassIIR's recursion,
 * the first 4 outputs copied from the input) */
static void iir3(const double a[4], const double b[4], int n, const double *x, double *y)
{
	int i;
	for (i = 0; i <= 3 && i < n; i++) y[i] = x[i];
	for (i = 3; i < n; i++)
		y[i] = a[0] * x[i] + a[1] * x[i - 1] + a[2] * x[i - 2] + a[3] * x[i - 3]
		       - b[1] * y[i - 1] - b[2] * y[i - 2] - b[3] * y[i - 3];
}

int msk_invdyn_lowpass(double dt, double fc, int n, const double *x, double *y, double *ypad)
{
	int np = n / 2, N = n + 2 * np, i;
	double wa, wa2, wa3, den, a[4], b[4], *s, *f;
	if (n < 4 || !(dt > 0)) return MSK_EINVAL;
	if (!(fc > 0) || fc >= 0.5 / dt) return MSK_ERANGE;
	if (!(s = malloc(2 * (size_t)N * sizeof *s))) return MSK_ENOMEM;
	f = s + N;
	/* Storage::pad: reflected about the end points (value and slope kept) */
	for (i = 0; i < np; i++) s[i] = 2 * x[0] - x[np - i];
	for (i = 0; i < n; i++) s[np + i] = x[i];
	for (i = 0; i < np; i++) s[np + n + i] = 2 * x[n - 1] - x[n - 2 - i];
	wa = tan(PI * fc * dt);   /* tan(wc T / 2), wc = 2 pi fc */
	wa2 = wa * wa; wa3 = wa2 * wa;
	den = (wa + 1) * (wa2 + wa + 1);
	a[0] = wa3 / den; a[1] = 3 * wa3 / den; a[2] = 3 * wa3 / den; a[3] = wa3 / den;
	b[0] = 1;
	b[1] = (3 * wa3 + 2 * wa2 - 2 * wa - 3) / den;
	b[2] = (3 * wa3 - 2 * wa2 - 2 * wa + 3) / den;
	b[3] = (wa - 1) * (wa2 - wa + 1) / den;
	iir3(a, b, N, s, f);
	for (i = 0; i < N; i++) s[i] = f[N - 1 - i];
	iir3(a, b, N, s, f);
	for (i = 0; i < N; i++) s[i] = f[N - 1 - i];
	if (ypad) memcpy(ypad, s, (size_t)N * sizeof *s);
	memmove(y, s + np, (size_t)n * sizeof *y);
	free(s);
	return 0;
}

/* natural quintic spline: on each interval the quintic Hermite interpolant
 * of (y, y', y'') at its ends; unknowns y', y'' at the knots from C3 and C4
 * continuity and y''' = y'''' = 0 at both ends (a band system, solved by
 * Gaussian elimination with partial pivoting inside the band) */
struct msk_invdyn_spline { int n; double *x, *y, *d, *s; };

/* the third and fourth derivatives at both ends of [0, h] of the quintic
 * through v = (y0, d0, s0, y1, d1, s1) (value, slope, curvature at each end) */
static void qends(double h, const double v[6], double e[4])
{
	double D = v[3] - v[0] - v[1] * h - 0.5 * v[2] * h * h, D1 = v[4] - v[1] - v[2] * h, D2 = v[5] - v[2];
	double a3 = (10 * D - 4 * D1 * h + 0.5 * D2 * h * h) / (h * h * h);
	double a4 = (-15 * D + 7 * D1 * h - D2 * h * h) / (h * h * h * h);
	double a5 = (6 * D - 3 * D1 * h + 0.5 * D2 * h * h) / (h * h * h * h * h);
	e[0] = 6 * a3;
	e[1] = 24 * a4;
	e[2] = 6 * a3 + 24 * a4 * h + 60 * a5 * h * h;
	e[3] = 24 * a4 + 120 * a5 * h;
}

void msk_invdyn_spline_free(msk_invdyn_spline *s)
{
	if (!s) return;
	free(s->x);
	free(s);
}

#define KL 3                 /* lower band */
#define BW 10                /* stored window per row: columns r-3 .. r+6 */
#define AT(A, r, c) (A)[(size_t)(r) * BW + (size_t)((c) - (r) + KL)]

/* which row end quantity k (0, 1 at the interval's start, 2, 3 at its end)
 * of interval i goes to, and its sign there */
static int qrow(int i, int k, double *sg)
{
	*sg = k < 2 ? (i == 0 ? 1 : -1) : 1;
	return k < 2 ? 2 * i + k : 2 * (i + 1) + (k - 2);
}

int msk_invdyn_spline_new(int n, const double *x, const double *y, msk_invdyn_spline **out)
{
	msk_invdyn_spline *sp;
	int N = 2 * n, r, c, k, i;
	double *A = NULL, *rhs, sg;
	*out = NULL;
	if (n < 3) return MSK_EINVAL;
	for (i = 1; i < n; i++) if (!(x[i] > x[i - 1])) return MSK_EINVAL;
	if (!(sp = calloc(1, sizeof *sp))) return MSK_ENOMEM;
	if (!(sp->x = malloc(4 * (size_t)n * sizeof *sp->x)) || !(A = calloc((size_t)N * BW + (size_t)N, sizeof *A))) {
		msk_invdyn_spline_free(sp);
		return MSK_ENOMEM;
	}
	sp->n = n;
	sp->y = sp->x + n; sp->d = sp->y + n; sp->s = sp->d + n;
	memcpy(sp->x, x, (size_t)n * sizeof *x);
	memcpy(sp->y, y, (size_t)n * sizeof *y);
	rhs = A + (size_t)N * BW;
	/* rows 0, 1: the start conditions; 2k, 2k+1: the jumps of the third and
	 * fourth derivatives at knot k; the last two: the end conditions */
	for (i = 0; i < n - 1; i++) {
		double h = x[i + 1] - x[i], v[6], e[4];
		double yv[6] = { y[i], 0, 0, y[i + 1], 0, 0 };
		qends(h, yv, e);        /* the known part (the values) */
		for (k = 0; k < 4; k++) { r = qrow(i, k, &sg); rhs[r] -= sg * e[k]; }
		for (c = 0; c < 4; c++) {   /* unknowns d_i, s_i, d_{i+1}, s_{i+1} */
			int slot = c < 2 ? 1 + c : 4 + (c - 2), col = c < 2 ? 2 * i + c : 2 * (i + 1) + (c - 2);
			memset(v, 0, sizeof v);
			v[slot] = 1;
			qends(h, v, e);
			for (k = 0; k < 4; k++) { r = qrow(i, k, &sg); AT(A, r, col) += sg * e[k]; }
		}
	}
	/* elimination with partial pivoting inside the band */
	for (k = 0; k < N; k++) {
		int p = k, last = k + KL < N - 1 ? k + KL : N - 1, cend = k + 2 * KL < N - 1 ? k + 2 * KL : N - 1;
		double piv = fabs(AT(A, k, k));
		for (r = k + 1; r <= last; r++) if (fabs(AT(A, r, k)) > piv) { piv = fabs(AT(A, r, k)); p = r; }
		if (!(piv > 0)) { free(A); msk_invdyn_spline_free(sp); return MSK_ERANGE; }
		if (p != k) {
			double t;
			for (c = k; c <= cend; c++) { t = AT(A, k, c); AT(A, k, c) = AT(A, p, c); AT(A, p, c) = t; }
			t = rhs[k]; rhs[k] = rhs[p]; rhs[p] = t;
		}
		for (r = k + 1; r <= last; r++) {
			double f = AT(A, r, k) / AT(A, k, k);
			if (f == 0) continue;
			for (c = k; c <= cend; c++) AT(A, r, c) -= f * AT(A, k, c);
			rhs[r] -= f * rhs[k];
		}
	}
	for (k = N - 1; k >= 0; k--) {
		int cend = k + 2 * KL < N - 1 ? k + 2 * KL : N - 1;
		double t = rhs[k];
		for (c = k + 1; c <= cend; c++) t -= AT(A, k, c) * rhs[c];
		rhs[k] = t / AT(A, k, k);
	}
	for (i = 0; i < n; i++) { sp->d[i] = rhs[2 * i]; sp->s[i] = rhs[2 * i + 1]; }
	free(A);
	*out = sp;
	return 0;
}

double msk_invdyn_spline_eval(const msk_invdyn_spline *s, double x, double *d1, double *d2)
{
	int lo = 0, hi = s->n - 1, i;
	double h, u, D, D1, D2, a3, a4, a5;
	while (hi - lo > 1) { int mid = (lo + hi) / 2; if (s->x[mid] <= x) lo = mid; else hi = mid; }
	i = lo;
	h = s->x[i + 1] - s->x[i];
	u = x - s->x[i];
	D = s->y[i + 1] - s->y[i] - s->d[i] * h - 0.5 * s->s[i] * h * h;
	D1 = s->d[i + 1] - s->d[i] - s->s[i] * h;
	D2 = s->s[i + 1] - s->s[i];
	a3 = (10 * D - 4 * D1 * h + 0.5 * D2 * h * h) / (h * h * h);
	a4 = (-15 * D + 7 * D1 * h - D2 * h * h) / (h * h * h * h);
	a5 = (6 * D - 3 * D1 * h + 0.5 * D2 * h * h) / (h * h * h * h * h);
	if (d1) *d1 = s->d[i] + u * (s->s[i] + u * (3 * a3 + u * (4 * a4 + u * 5 * a5)));
	if (d2) *d2 = s->s[i] + u * (6 * a3 + u * (12 * a4 + u * 20 * a5));
	return s->y[i] + u * (s->d[i] + u * (0.5 * s->s[i] + u * (a3 + u * (a4 + u * a5))));
}
