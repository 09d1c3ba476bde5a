/* SPDX-License-Identifier: BSD-2-Clause */
/* invdyn.c -- inverse dynamics by recursive Newton-Euler (msk_invdyn.h), and
 * the processing of sampled coordinates that OpenSim's inverse dynamics
 * tool applies (low-pass filter, quintic spline). */
#include "msk.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI MSK_PI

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
	for (k = 0; k < m->nmark; k++)
		if (msk_model_add_marker(s, &m->mark[k]) < 0) goto nomem;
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
		if (v[0] == 0 && v[1] == 0 && v[2] == 0) continue;   /* the identity, exactly */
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
	/* X = PF FM MC; identity factors (zero frames) skipped: exact */
	if (jt->p_ori[0] == 0 && jt->p_ori[1] == 0 && jt->p_ori[2] == 0 && jt->c_ori[0] == 0 && jt->c_ori[1] == 0 && jt->c_ori[2] == 0) {
		/* pure offsets: X = (R_FM, p_loc + p_FM - R_FM c_loc) and its rates */
		int d;
		*X = FM;
		for (d = 0; d < 3; d++) {
			double t[3];
			msk_m3_vec(FM.R[d], jt->c_loc, t);
			for (i = 0; i < 3; i++) X->p[d][i] = FM.p[d][i] - t[i] + (d == 0 ? jt->p_loc[i] : 0);
		}
		return;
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

static int solve(const msk_model *m, const double *q, const double *qd, const double *qdd,
                 int nload, const msk_invdyn_load *load, double *tau, double root[6], int grav)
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
		for (i = 0; i < 3; i++) { F[i] = bd->mass * (ac[3 * b + i] - (grav ? m->gravity[i] : 0)); Mc[i] = Ia[i] + wxIw[i]; }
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
			/* the axes msk_kin_joint_rate moves with c: c's own, and those of
			 * the coordinates coupled to c */
			for (k = 0; k < 6 && !mv; k++) {
				int a = jt->ax[k].coord;
				mv = a == c || (a >= 0 && m->coord[a].indep == c);
			}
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

int msk_invdyn_solve(const msk_model *m, const double *q, const double *qd, const double *qdd,
                     int nload, const msk_invdyn_load *load, double *tau, double root[6])
{
	return solve(m, q, qd, qdd, nload, load, tau, root, 1);
}

int msk_invdyn_mass(const msk_model *m, const double *q, double *M)
{
	int n = m->ncoord, j, rc = 0;
	double *z = calloc(2 * (size_t)n + 1, sizeof *z), *e = z + n;
	if (!z) return MSK_ENOMEM;
	for (j = 0; j < n && !rc; j++) {
		if (m->coord[j].indep >= 0) { memset(M + (size_t)j * n, 0, (size_t)n * sizeof *M); continue; }
		e[j] = 1;
		rc = solve(m, q, z, e, 0, NULL, M + (size_t)j * n, NULL, 0);   /* column j (M is symmetric) */
		e[j] = 0;
	}
	free(z);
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

/* ------------------------------------------------------------------ */
/* external loads */

#include <libxml/parser.h>
#include <libxml/tree.h>

void msk_invdyn_loads_free(msk_invdyn_loads *L)
{
	int i;
	if (!L) return;
	for (i = 0; i < L->ncol; i++) msk_fn_clear(&L->col[i]);
	free(L->col);
	free(L->f);
	free(L);
}

static int add_force(msk_invdyn_loads *L, const msk_invdyn_force *f)
{
	msk_invdyn_force *p = realloc(L->f, (size_t)(L->n + 1) * sizeof *p);
	if (!p) return MSK_ENOMEM;
	L->f = p;
	L->f[L->n++] = *f;
	return 0;
}

/* the columns id+"x", +"y", +"z" of t into c[3]; an empty id leaves -1 */
static int id_cols(const msk_tab *t, const char *id, int c[3], const char *what, const char *fname,
                   const char *decl, long dline, msk_err *err)
{
	static const char xyz[3] = { 'x', 'y', 'z' };
	char nm[256];
	int k;
	for (k = 0; k < 3; k++) c[k] = -1;
	if (!id || !*id) return 0;
	for (k = 0; k < 3; k++) {
		snprintf(nm, sizeof nm, "%s%c", id, xyz[k]);
		if ((c[k] = msk_tab_col(t, nm)) < 0)
			return msk_err_set(err, MSK_ENOTFOUND, t->file, t->hdr_line, 0,
			                   "missing column '%s' (the %s of %s, %s:%ld)", nm, what, fname, decl, dline);
	}
	return 0;
}

/* read the data table and spline every column the forces use */
static int loads_data(msk_invdyn_loads *L, const msk_tab *t, msk_err *err)
{
	double *x = NULL, *y = NULL;
	int c, k, i, rc = 0, tc = msk_tab_col(t, "time");
	unsigned char *used;
	long r;
	if (tc < 0) return msk_tab_need(t, "time", NULL, err);
	if (t->nrow < 2) return msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, 0, "fewer than 2 rows of loads");
	snprintf(L->file, sizeof L->file, "%s", t->file);
	if (!(used = calloc((size_t)t->ncol, 1)) || !(L->col = calloc((size_t)t->ncol, sizeof *L->col)) ||
	    !(x = malloc((size_t)t->nrow * sizeof *x)) || !(y = malloc((size_t)t->nrow * sizeof *y))) {
		free(used); free(x); free(y);
		return msk_err_set(err, MSK_ENOMEM, t->file, 0, 0, "out of memory");
	}
	L->ncol = t->ncol;
	for (i = 0; i < L->n; i++)
		for (k = 0; k < 3; k++) {
			if (L->f[i].fc[k] >= 0) used[L->f[i].fc[k]] = 1;
			if (L->f[i].pc[k] >= 0) used[L->f[i].pc[k]] = 1;
			if (L->f[i].tc[k] >= 0) used[L->f[i].tc[k]] = 1;
		}
	for (r = 0; r < t->nrow; r++) {
		if ((rc = msk_tab_num(t, r, tc, 0, &x[r], err)) < 0) goto out;
		if (r > 0 && !(x[r] > x[r - 1])) {
			rc = msk_err_set(err, MSK_EPARSE, t->file, t->line[r], tc + 1, "time %.10g does not increase (previous row %.10g)", x[r], x[r - 1]);
			goto out;
		}
	}
	L->t0 = x[0]; L->t1 = x[t->nrow - 1];
	L->line0 = t->line[0]; L->line1 = t->line[t->nrow - 1];
	for (c = 0; c < t->ncol; c++) {
		/* every cell a finite number, used or not */
		for (r = 0; r < t->nrow; r++)
			if ((rc = msk_tab_num(t, r, c, 0, &y[r], err)) < 0) goto out;
		if (!used[c]) continue;
		if (msk_fn_set(&L->col[c], MSK_FN_SPLINE, (int)t->nrow, x, y) < 0) { rc = msk_err_set(err, MSK_ENOMEM, t->file, 0, 0, "out of memory"); goto out; }
	}
out:
	free(used); free(x); free(y);
	return rc;
}

static const char *xtext(xmlNode *n, const char *name, char *buf, size_t len, long *line)
{
	xmlNode *c;
	for (c = n ? n->children : NULL; c; c = c->next) {
		if (c->type != XML_ELEMENT_NODE || strcmp((const char *)c->name, name)) continue;
		{
			xmlChar *s = xmlNodeGetContent(c);
			const char *p = s ? (const char *)s : "";
			size_t k;
			while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') p++;
			snprintf(buf, len, "%s", p);
			k = strlen(buf);
			while (k && (buf[k - 1] == ' ' || buf[k - 1] == '\t' || buf[k - 1] == '\n' || buf[k - 1] == '\r')) buf[--k] = 0;
			xmlFree(s);
			if (line) *line = xmlGetLineNo(c);
			return buf;
		}
	}
	if (line) *line = n ? xmlGetLineNo(n) : 0;
	return NULL;
}

static xmlNode *find_elem(xmlNode *n, const char *name)
{
	for (; n; n = n->next) {
		xmlNode *r;
		if (n->type == XML_ELEMENT_NODE && !strcmp((const char *)n->name, name)) return n;
		if ((r = find_elem(n->children, name))) return r;
	}
	return NULL;
}

static int body_of(const msk_model *m, const char *name, const char *file, long line, const char *what, const char *fname, int *b, msk_err *err)
{
	*b = msk_model_body(m, name);
	if (*b < 0)
		return msk_err_set(err, MSK_ENOTFOUND, file, line, 0, "%s '%s': %s '%s' is not a body of model '%s'",
		                   "ExternalForce", fname, what, name, m->name);
	return 0;
}

int msk_invdyn_loads_xml(const char *xml, const char *data, const msk_model *m,
                         msk_invdyn_loads **out, msk_err *err)
{
	xmlParserCtxtPtr px;
	xmlDocPtr doc;
	xmlNode *root, *el, *objs;
	msk_invdyn_loads *L;
	msk_tab *t = NULL;
	char buf[1024], path[1280], decl[256];
	const char *dfile = data;
	int rc = 0;

	*out = NULL;
	if (!(px = xmlNewParserCtxt())) return msk_err_set(err, MSK_ENOMEM, xml, 0, 0, "out of memory");
	doc = xmlCtxtReadFile(px, xml, NULL, XML_PARSE_NONET | XML_PARSE_NOWARNING | XML_PARSE_NOERROR | XML_PARSE_BIG_LINES);
	if (!doc) {
		const xmlError *e = xmlCtxtGetLastError(px);
		rc = msk_err_set(err, e && e->domain == XML_FROM_IO ? MSK_EIO : MSK_EPARSE, xml, e ? e->line : 0, e ? e->int2 : 0,
		                 "%s", e && e->message ? e->message : "cannot read XML");
		{ size_t k = strlen(err ? err->msg : ""); if (err && k && err->msg[k - 1] == '\n') err->msg[k - 1] = 0; }
		xmlFreeParserCtxt(px);
		return rc;
	}
	if (!(L = calloc(1, sizeof *L))) { rc = msk_err_set(err, MSK_ENOMEM, xml, 0, 0, "out of memory"); goto out; }
	root = xmlDocGetRootElement(doc);
	el = find_elem(root, "ExternalLoads");
	if (!el) { rc = msk_err_set(err, MSK_EPARSE, xml, root ? xmlGetLineNo(root) : 0, 0, "no <ExternalLoads> element"); goto out; }
	snprintf(decl, sizeof decl, "%s", xml);
	if (!dfile) {
		long dl;
		if (!xtext(el, "datafile", buf, sizeof buf, &dl) || !*buf) {
			rc = msk_err_set(err, MSK_EPARSE, xml, xmlGetLineNo(el), 0, "<ExternalLoads> names no <datafile> (give the data file)");
			goto out;
		}
		if (buf[0] == '/') snprintf(path, sizeof path, "%s", buf);
		else {
			const char *sl = strrchr(xml, '/');
			if (sl) snprintf(path, sizeof path, "%.*s/%s", (int)(sl - xml), xml, buf);
			else snprintf(path, sizeof path, "%s", buf);
		}
		dfile = path;
	}
	if ((rc = msk_tab_read(dfile, &t, err)) < 0) goto out;
	objs = find_elem(el->children, "objects");
	for (el = objs ? objs->children : NULL; el; el = el->next) {
		msk_invdyn_force f;
		char fid[256], pid[256], tid[256], nm[256];
		xmlChar *name;
		long ln;
		if (el->type != XML_ELEMENT_NODE || strcmp((const char *)el->name, "ExternalForce")) continue;
		memset(&f, 0, sizeof f);
		name = xmlGetProp(el, (const xmlChar *)"name");
		snprintf(f.name, sizeof f.name, "%s", name ? (const char *)name : "");
		xmlFree(name);
		f.line = xmlGetLineNo(el);
		if (xtext(el, "isDisabled", buf, sizeof buf, NULL) && !strcmp(buf, "true")) continue;
		if (!xtext(el, "applied_to_body", nm, sizeof nm, &ln) || !*nm) {
			rc = msk_err_set(err, MSK_EPARSE, xml, f.line, 0, "ExternalForce '%s' has no <applied_to_body>", f.name);
			goto out;
		}
		if ((rc = body_of(m, nm, xml, ln, "applied_to_body", f.name, &f.body, err)) < 0) goto out;
		if (f.body == 0) { rc = msk_err_set(err, MSK_EINVAL, xml, ln, 0, "ExternalForce '%s': applied to ground", f.name); goto out; }
		f.f_in = f.p_in = 0;
		if (xtext(el, "force_expressed_in_body", nm, sizeof nm, &ln) && *nm && (rc = body_of(m, nm, xml, ln, "force_expressed_in_body", f.name, &f.f_in, err)) < 0) goto out;
		if (xtext(el, "point_expressed_in_body", nm, sizeof nm, &ln) && *nm && (rc = body_of(m, nm, xml, ln, "point_expressed_in_body", f.name, &f.p_in, err)) < 0) goto out;
		if (!xtext(el, "force_identifier", fid, sizeof fid, NULL)) fid[0] = 0;
		if (!xtext(el, "point_identifier", pid, sizeof pid, NULL)) pid[0] = 0;
		if (!xtext(el, "torque_identifier", tid, sizeof tid, NULL)) tid[0] = 0;
		{
			char fn[MSK_NAME + 32];
			snprintf(fn, sizeof fn, "ExternalForce '%s'", f.name);
			if ((rc = id_cols(t, fid, f.fc, "force", fn, xml, f.line, err)) < 0) goto out;
			if ((rc = id_cols(t, pid, f.pc, "point", fn, xml, f.line, err)) < 0) goto out;
			if ((rc = id_cols(t, tid, f.tc, "torque", fn, xml, f.line, err)) < 0) goto out;
		}
		if (f.fc[0] < 0 && f.tc[0] < 0) { rc = msk_err_set(err, MSK_EPARSE, xml, f.line, 0, "ExternalForce '%s' names neither a force nor a torque", f.name); goto out; }
		if ((rc = add_force(L, &f)) < 0) { rc = msk_err_set(err, MSK_ENOMEM, xml, 0, 0, "out of memory"); goto out; }
	}
	if (!L->n) { rc = msk_err_set(err, MSK_EPARSE, xml, xmlGetLineNo(root), 0, "no enabled ExternalForce"); goto out; }
	if ((rc = loads_data(L, t, err)) < 0) goto out;
out:
	msk_tab_free(t);
	xmlFreeDoc(doc);
	xmlFreeParserCtxt(px);
	if (rc < 0) msk_invdyn_loads_free(L);
	else *out = L;
	return rc;
}

int msk_invdyn_loads_table(const char *data, const char *map, const msk_model *m,
                           msk_invdyn_loads **out, msk_err *err)
{
	static const char *rp[] = { "", "r_", "R_", "right_", NULL }, *lp[] = { "l_", "L_", "1_", "left_", NULL };
	msk_invdyn_loads *L;
	msk_tab *t = NULL;
	int c, rc = 0, k;
	*out = NULL;
	if ((rc = msk_tab_read(data, &t, err)) < 0) return rc;
	if (!(L = calloc(1, sizeof *L))) { msk_tab_free(t); return msk_err_set(err, MSK_ENOMEM, data, 0, 0, "out of memory"); }
	for (c = 0; c < t->ncol; c++) {
		const char *nm = t->name[c], *e = strstr(nm, "ground_force_vx");
		char pre[48], id[256], body[MSK_NAME] = "";
		msk_invdyn_force f;
		if (!e || strcmp(e, "ground_force_vx")) continue;
		if (e - nm >= (long)sizeof pre) continue;
		snprintf(pre, sizeof pre, "%.*s", (int)(e - nm), nm);
		memset(&f, 0, sizeof f);
		snprintf(f.name, sizeof f.name, "%s", *pre ? pre : "-");
		f.line = t->hdr_line;
		if (map) {
			const char *p = map;
			size_t pl = *pre ? strlen(pre) : 1;
			while (*p) {
				const char *eq = strchr(p, '='), *cm = strchr(p, ',');
				if (!cm) cm = p + strlen(p);
				if (eq && eq < cm && (size_t)(eq - p) == pl && !strncmp(p, *pre ? pre : "-", pl)) {
					snprintf(body, sizeof body, "%.*s", (int)(cm - eq - 1), eq + 1);
					break;
				}
				p = *cm ? cm + 1 : cm;
			}
		} else {
			for (k = 0; rp[k] && !*body; k++) if (!strcmp(pre, rp[k])) snprintf(body, sizeof body, "calcn_r");
			for (k = 0; lp[k] && !*body; k++) if (!strcmp(pre, lp[k])) snprintf(body, sizeof body, "calcn_l");
		}
		if (!*body) {
			rc = msk_err_set(err, MSK_ENOTFOUND, data, t->hdr_line, c + 1,
			                 "column '%s': which body does prefix '%s' load? (name it: PREFIX=BODY)", nm, *pre ? pre : "-");
			goto out;
		}
		if ((f.body = msk_model_body(m, body)) <= 0) {
			rc = msk_err_set(err, MSK_ENOTFOUND, data, t->hdr_line, c + 1, "column '%s': body '%s' is not in model '%s'", nm, body, m->name);
			goto out;
		}
		snprintf(id, sizeof id, "%sground_force_v", pre);
		if ((rc = id_cols(t, id, f.fc, "force", f.name, data, t->hdr_line, err)) < 0) goto out;
		snprintf(id, sizeof id, "%sground_force_px", pre);
		if (msk_tab_col(t, id) >= 0) {
			snprintf(id, sizeof id, "%sground_force_p", pre);
			if ((rc = id_cols(t, id, f.pc, "point", f.name, data, t->hdr_line, err)) < 0) goto out;
		} else for (k = 0; k < 3; k++) f.pc[k] = -1;
		snprintf(id, sizeof id, "%sground_torque_x", pre);
		if (msk_tab_col(t, id) >= 0) {
			snprintf(id, sizeof id, "%sground_torque_", pre);
			if ((rc = id_cols(t, id, f.tc, "torque", f.name, data, t->hdr_line, err)) < 0) goto out;
		} else for (k = 0; k < 3; k++) f.tc[k] = -1;
		if ((rc = add_force(L, &f)) < 0) { rc = msk_err_set(err, MSK_ENOMEM, data, 0, 0, "out of memory"); goto out; }
	}
	if (!L->n) { rc = msk_err_set(err, MSK_ENOTFOUND, data, t->hdr_line, 0, "no column '<prefix>ground_force_vx'"); goto out; }
	rc = loads_data(L, t, err);
out:
	msk_tab_free(t);
	if (rc < 0) msk_invdyn_loads_free(L);
	else *out = L;
	return rc;
}

void msk_invdyn_loads_eval(const msk_invdyn_loads *L, double t, msk_invdyn_load *out)
{
	int i, k;
	if (t < L->t0) t = L->t0;
	if (t > L->t1) t = L->t1;
	for (i = 0; i < L->n; i++) {
		const msk_invdyn_force *f = &L->f[i];
		msk_invdyn_load *o = &out[i];
		o->body = f->body; o->f_in = f->f_in; o->p_in = f->p_in;
		for (k = 0; k < 3; k++) {
			o->f[k] = f->fc[k] >= 0 ? msk_fn_eval(&L->col[f->fc[k]], t, NULL, NULL) : 0;
			o->t[k] = f->tc[k] >= 0 ? msk_fn_eval(&L->col[f->tc[k]], t, NULL, NULL) : 0;
			o->p[k] = f->pc[k] >= 0 ? msk_fn_eval(&L->col[f->pc[k]], t, NULL, NULL) : 0;
		}
		if (f->pc[0] < 0) { o->p_in = f->body; o->p[0] = o->p[1] = o->p[2] = 0; }
	}
}

/* ------------------------------------------------------------------ */
/* the pipeline */

void msk_invdyn_opts_default(msk_invdyn_opts *o)
{
	o->fc = 6;
	o->t0 = 1;
	o->t1 = 0;
}

void msk_invdyn_res_free(msk_invdyn_res *r)
{
	if (!r) return;
	free(r->t); free(r->q); free(r->qd); free(r->qdd); free(r->tau); free(r->root);
	free(r);
}

int msk_invdyn_run(const msk_model *m, const msk_motion *mo, const msk_invdyn_loads *L,
                   const msk_invdyn_opts *o, msk_invdyn_res **out, msk_err *err)
{
	long n = mo->n, i, i0 = 0, i1 = n - 1, k;
	int nc = m->ncoord, c, np = (int)(n / 2), rc = 0;
	double dt, *x = NULL, *y = NULL, *tp = NULL, eps;
	msk_invdyn_res *r = NULL;
	msk_invdyn_load *ld = NULL;

	*out = NULL;
	if (mo->ncoord != nc) return msk_err_set(err, MSK_EINVAL, mo->file, 0, 0, "motion mapped onto another model");
	if (n < 6) return msk_err_set(err, MSK_EPARSE, mo->file, n ? mo->line[n - 1] : 0, 0, "%ld samples: at least 6 needed to filter and differentiate", n);
	dt = (mo->t[n - 1] - mo->t[0]) / (double)(n - 1);
	for (i = 1; i < n; i++)
		if (fabs(mo->t[i] - mo->t[i - 1] - dt) > 1e-3 * dt)
			return msk_err_set(err, MSK_EPARSE, mo->file, mo->line[i], 1, "time step %.6g s differs from the mean %.6g s: the motion must be evenly sampled",
			                   mo->t[i] - mo->t[i - 1], dt);
	if (o->fc > 0 && o->fc >= 0.5 / dt)
		return msk_err_set(err, MSK_ERANGE, mo->file, 0, 0, "cut-off %.6g Hz is not below the Nyquist frequency %.6g Hz of the motion (step %.6g s)",
		                   o->fc, 0.5 / dt, dt);
	eps = 1e-6 * dt;
	if (o->t0 <= o->t1) {
		while (i0 < n && mo->t[i0] < o->t0 - eps) i0++;
		while (i1 >= 0 && mo->t[i1] > o->t1 + eps) i1--;
		if (i1 < i0) return msk_err_set(err, MSK_ERANGE, mo->file, 0, 0, "no sample of the motion (%.6g-%.6g s) inside the time range %.6g-%.6g s",
		                                mo->t[0], mo->t[n - 1], o->t0, o->t1);
	}
	if (L && (L->t0 > mo->t[i0] + eps || L->t1 < mo->t[i1] - eps))
		return msk_err_set(err, MSK_ERANGE, L->file, L->t0 > mo->t[i0] + eps ? L->line0 : L->line1, 0,
		                   "the loads cover %.6g-%.6g s, not the motion's %.6g-%.6g s (%s)", L->t0, L->t1, mo->t[i0], mo->t[i1], mo->file);
	if (!(r = calloc(1, sizeof *r))) return msk_err_set(err, MSK_ENOMEM, mo->file, 0, 0, "out of memory");
	r->n = i1 - i0 + 1;
	r->ncoord = nc;
	{
		size_t sz = (size_t)r->n * (size_t)nc;
		r->t = malloc((size_t)r->n * sizeof *r->t);
		r->q = malloc(sz * sizeof *r->q); r->qd = malloc(sz * sizeof *r->qd); r->qdd = malloc(sz * sizeof *r->qdd);
		r->tau = malloc(sz * sizeof *r->tau); r->root = malloc(6 * (size_t)r->n * sizeof *r->root);
	}
	x = malloc((size_t)n * sizeof *x);
	y = malloc((size_t)(n + 2 * np) * sizeof *y);
	tp = malloc((size_t)(n + 2 * np) * sizeof *tp);
	ld = calloc((size_t)(L ? L->n : 0) + 1, sizeof *ld);
	if (!r->t || !r->q || !r->qd || !r->qdd || !r->tau || !r->root || !x || !y || !tp || !ld) { rc = msk_err_set(err, MSK_ENOMEM, mo->file, 0, 0, "out of memory"); goto out; }
	for (i = i0; i <= i1; i++) r->t[i - i0] = mo->t[i];
	for (c = 0; c < nc; c++) {
		msk_invdyn_spline *sp = NULL;
		int nn;
		if (m->coord[c].indep >= 0) continue;
		for (i = 0; i < n; i++) x[i] = mo->q[(size_t)i * nc + c];
		if (o->fc > 0) {
			if ((rc = msk_invdyn_lowpass(dt, o->fc, (int)n, x, x, y)) < 0) { rc = msk_err_set(err, rc, mo->file, 0, 0, "filter failed"); goto out; }
			nn = (int)(n + 2 * np);
			for (k = 0; k < nn; k++) tp[k] = mo->t[0] + (double)(k - np) * dt;
			/* OpenSim splines the padded record; its central samples sit at the motion's own times */
			for (k = 0; k < n; k++) tp[np + k] = mo->t[k];
		} else {
			nn = (int)n;
			memcpy(y, x, (size_t)n * sizeof *y);
			memcpy(tp, mo->t, (size_t)n * sizeof *tp);
		}
		if ((rc = msk_invdyn_spline_new(nn, tp, y, &sp)) < 0) { rc = msk_err_set(err, rc, mo->file, 0, 0, "spline of '%s' failed", m->coord[c].name); goto out; }
		for (i = i0; i <= i1; i++) {
			size_t at = (size_t)(i - i0) * nc + c;
			r->q[at] = msk_invdyn_spline_eval(sp, mo->t[i], &r->qd[at], &r->qdd[at]);
		}
		msk_invdyn_spline_free(sp);
	}
	for (i = 0; i < r->n; i++) {
		double *q = r->q + (size_t)i * nc, *qd = r->qd + (size_t)i * nc, *qdd = r->qdd + (size_t)i * nc;
		for (c = 0; c < nc; c++) if (m->coord[c].indep >= 0) { q[c] = 0; qd[c] = qdd[c] = 0; }
		msk_model_couple(m, q);
		if (L) msk_invdyn_loads_eval(L, r->t[i], ld);
		if ((rc = msk_invdyn_solve(m, q, qd, qdd, L ? L->n : 0, ld, r->tau + (size_t)i * nc, r->root + 6 * (size_t)i)) < 0) {
			rc = msk_err_set(err, rc, mo->file, mo->line[i0 + i], 0, "inverse dynamics failed");
			goto out;
		}
	}
out:
	free(x); free(y); free(tp); free(ld);
	if (rc < 0) msk_invdyn_res_free(r);
	else *out = r;
	return rc;
}

void msk_invdyn_size(const msk_invdyn_res *r, int c, double frac, double scale, msk_invdyn_sizing *o)
{
	long i;
	int nc = r->ncoord;
	double s2 = 0, f = frac * scale;
	memset(o, 0, sizeof *o);
	for (i = 0; i < r->n; i++) {
		double tq = f * r->tau[(size_t)i * nc + c], w = r->qd[(size_t)i * nc + c], p = tq * w;
		if (fabs(tq) > o->tpk) o->tpk = fabs(tq);
		if (fabs(w) > o->wpk) o->wpk = fabs(w);
		if (p > o->ppos) o->ppos = p;
		if (p < o->pneg) o->pneg = p;
		s2 += tq * tq;
		if (i > 0) {
			double tq0 = f * r->tau[(size_t)(i - 1) * nc + c], p0 = tq0 * r->qd[(size_t)(i - 1) * nc + c], h = r->t[i] - r->t[i - 1];
			o->work_pos += 0.5 * h * ((p0 > 0 ? p0 : 0) + (p > 0 ? p : 0));
			o->work_neg += 0.5 * h * ((p0 < 0 ? p0 : 0) + (p < 0 ? p : 0));
		}
	}
	o->trms = r->n ? sqrt(s2 / (double)r->n) : 0;
}
