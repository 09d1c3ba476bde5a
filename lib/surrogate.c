/* SPDX-License-Identifier: BSD-2-Clause */
/* surrogate.c -- MTU and ligament lengths as tensor-product cubic B-splines
 * of the coordinates they cross (msk_surrogate.h).
 *
 * Grid: per coordinate k of a group, nodes x_j = x0 + j dx, j = 0..n-1,
 * covering [lo, hi]; beyond it the end cubics extrapolate up to margin.  The exact length f_j at the nodes is
 * interpolated by a uniform cubic B-spline with coefficients c_-1..c_n; the
 * two free end conditions set the spline's second derivative at the end
 * nodes to the one-sided difference (2 f0 - 5 f1 + 4 f2 - f3) / dx^2 (second
 * order), which makes c_0 = f_0 - f''_0 dx^2 / 6 explicit and leaves a
 * constant tridiagonal system (c_j-1 + 4 c_j + c_j+1 = 6 f_j) for the
 * interior.  The tensor product applies the same filter along each axis.
 * Interpolation error O(dx^4) in L, O(dx^3) in the moment arms where L is
 * smooth; at a wrap contact onset (L'' jumps) O(dx^2).
 *
 * Storage: coefficients of all elements of a group interleaved (the element
 * index fastest), so one evaluation walks the 4^d stencil once and updates
 * every element of the group with unit-stride loops. */
#include "msk.h"
#include "msk_surrogate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define PI MSK_PI

typedef struct sgroup {
	int d, c[MSK_SURR_MAXD];
	int n[MSK_SURR_MAXD];           /* nodes per axis (>= 4) */
	double x0[MSK_SURR_MAXD], dx[MSK_SURR_MAXD], idx[MSK_SURR_MAXD], ext[MSK_SURR_MAXD];
	long stride[MSK_SURR_MAXD];     /* coefficient strides (in nodes), axis sizes n + 2 */
	int ne, *kind, *el;             /* elements */
	double *coef;                   /* [ncoef * ne] */
} sgroup;

struct msk_surr {
	const msk_model *m;
	int ng;
	sgroup *g;
	int *gi, *slot;                 /* per element (muscles then ligaments): group, slot */
	long nodes;
	double build_s;
	double *scratch;                /* per element values, derivatives (eval) */
};

void msk_surr_opts_default(msk_surr_opts *o)
{
	o->h12 = MSK_SURR_H12;
	o->h3 = MSK_SURR_H3;
	o->h4 = MSK_SURR_H4;
	o->margin = MSK_SURR_MARGIN;
}


/* the fitted coordinates of element (kind, i) */
static int cross_set(const msk_model *m, int kind, int i, int c[MSK_SURR_MAXD + 1])
{
	int k, d = 0;
	if (kind == 0 && m->mus[i].placeholder) return 0;
	for (k = 0; k < m->ncoord; k++) {
		if (m->coord[k].locked || m->coord[k].indep >= 0) continue;
		if (!msk_path_crosses(m, kind, i, k)) continue;
		if (d == MSK_SURR_MAXD) return -1;
		c[d++] = k;
	}
	return d;
}

/* 1-D interpolation filter: f[0..n-1] (stride sf) -> c[0..n+1] (stride sc) */
static void filter1(const double *f, long sf, double *c, long sc, int n, double *w)
{
	double c0 = f[0] - (2 * f[0] - 5 * f[sf] + 4 * f[2 * sf] - f[3 * sf]) / 6;
	double cn = f[(n - 1) * sf] - (2 * f[(n - 1) * sf] - 5 * f[(n - 2) * sf] + 4 * f[(n - 3) * sf] - f[(n - 4) * sf]) / 6;
	int j, m = n - 2;      /* interior unknowns c_1..c_n-2 */
	/* Thomas: a = 1, b = 4, c = 1; w[] holds the modified upper diagonal */
	double *cc = c + sc;   /* c_j at cc[j * sc] */
	for (j = 1; j <= m; j++) {
		double rhs = 6 * f[j * sf], den;
		if (j == 1) rhs -= c0;
		if (j == m) rhs -= cn;
		den = 4 - (j > 1 ? w[j - 1] : 0);
		w[j] = 1 / den;
		cc[j * sc] = (rhs - (j > 1 ? cc[(j - 1) * sc] : 0)) / den;
	}
	for (j = m - 1; j >= 1; j--) cc[j * sc] -= w[j] * cc[(j + 1) * sc];
	cc[0] = c0;
	cc[(n - 1) * sc] = cn;
	if (m == 0) { /* n = 2 cannot happen (n >= 4) */ }
	c[0] = 6 * f[0] - 4 * c0 - cc[sc];
	cc[n * sc] = 6 * f[(n - 1) * sf] - 4 * cn - cc[(n - 2) * sc];
}

/* filter axis k of a d-dim array of ne-vectors: dims in[] -> in[] with axis k + 2 */
static int filter_axis(const double *src, const int *din, int d, int k, int ne, double *dst)
{
	long sin_[MSK_SURR_MAXD], sout[MSK_SURR_MAXD], nlines = 1, l;
	int dout[MSK_SURR_MAXD], a;
	double *w = malloc(sizeof(double) * (size_t)(din[k] + 2)), *fl = malloc(sizeof(double) * (size_t)din[k]),
	       *cl = malloc(sizeof(double) * (size_t)(din[k] + 2));
	if (!w || !fl || !cl) { free(w); free(fl); free(cl); return MSK_ENOMEM; }
	for (a = 0; a < d; a++) dout[a] = din[a] + (a == k ? 2 : 0);
	sin_[d - 1] = ne; sout[d - 1] = ne;
	for (a = d - 2; a >= 0; a--) { sin_[a] = sin_[a + 1] * din[a + 1]; sout[a] = sout[a + 1] * dout[a + 1]; }
	for (a = 0; a < d; a++) if (a != k) nlines *= din[a];
	for (l = 0; l < nlines; l++) {
		long r = l, oi = 0, oo = 0;
		int e, j;
		for (a = d - 1; a >= 0; a--) {
			if (a == k) continue;
			oi += (r % din[a]) * sin_[a];
			oo += (r % din[a]) * sout[a];
			r /= din[a];
		}
		for (e = 0; e < ne; e++) {
			for (j = 0; j < din[k]; j++) fl[j] = src[oi + e + j * sin_[k]];
			filter1(fl, 1, cl, 1, din[k], w);
			for (j = 0; j < din[k] + 2; j++) dst[oo + e + j * sout[k]] = cl[j];
		}
	}
	free(w); free(fl); free(cl);
	return 0;
}

static int build_group(const msk_surr *S, sgroup *g, const msk_surr_opts *o, msk_err *err)
{
	const msk_model *m = S->m;
	long nn = 1, node, ncoef = 1;
	int k, e, rc = 0, dims[MSK_SURR_MAXD];
	double *q = malloc(sizeof(double) * (size_t)m->ncoord), *val, *buf;
	msk_pose *P = malloc(sizeof(msk_pose) * (size_t)m->nbody * 2), *Pb = P + m->nbody;
	msk_path *pp = malloc(sizeof *pp);
	if (!q || !P || !pp) { free(q); free(P); free(pp); return MSK_ENOMEM; }
	for (k = 0; k < g->d; k++) {
		const msk_coord *co = &m->coord[g->c[k]];
		double lo = co->lo, hi = co->hi, h;
		int rot = co->type == MSK_COORD_ROT;
		if (rot) { if (lo < -PI) lo = -PI; if (hi > PI) hi = PI; }
		h = rot ? (g->d <= 2 ? o->h12 : g->d == 3 ? o->h3 : o->h4) : (hi - lo) / 24;
		if (!(hi > lo) || !(h > 0)) { h = 0.1; lo = co->def - 0.15; hi = co->def + 0.15; }
		g->n[k] = (int)ceil((hi - lo) / h - 1e-9) + 1;
		if (g->n[k] < 4) g->n[k] = 4;
		g->x0[k] = lo;
		g->dx[k] = (hi - lo) / (g->n[k] - 1);
		g->idx[k] = 1 / g->dx[k];
		g->ext[k] = (rot ? o->margin : (hi - lo) / 12) * g->idx[k];
		nn *= g->n[k];
		ncoef *= g->n[k] + 2;
		dims[k] = g->n[k];
	}
	val = malloc(sizeof(double) * (size_t)(nn * g->ne + 1));
	g->coef = malloc(sizeof(double) * (size_t)(ncoef * g->ne + 1));
	if (!val || !g->coef) { rc = MSK_ENOMEM; goto out; }
	msk_model_default_q(m, q);
	for (k = 0; k < m->ncoord; k++) if (m->coord[k].locked) q[k] = m->coord[k].def;
	for (node = 0; node < nn; node++) {
		long r = node;
		int first = 1;
		for (k = g->d - 1; k >= 0; k--) {
			int j = (int)(r % g->n[k]);
			r /= g->n[k];
			q[g->c[k]] = g->x0[k] + j * g->dx[k];
		}
		msk_model_couple(m, q);
		/* along the last axis only its coordinate changes */
		if (g->d > 0 && node % g->n[g->d - 1] != 0) {
			memcpy(Pb, P, sizeof(msk_pose) * (size_t)m->nbody);
			msk_kin_poses_c(m, q, g->c[g->d - 1], Pb, P);
			first = 0;
		}
		if (first) msk_kin_poses(m, q, P);
		for (e = 0; e < g->ne; e++) {
			if ((rc = msk_path_eval(m, g->kind[e], g->el[e], q, P, pp))) {
				msk_err_set(err, rc, "", 0, 0, "surrogate: %s %s: path evaluation failed at a grid node (%s = %.4g)",
				            g->kind[e] ? "ligament" : "muscle", g->kind[e] ? m->lig[g->el[e]].name : m->mus[g->el[e]].name,
				            g->d ? m->coord[g->c[0]].name : "-", g->d ? q[g->c[0]] : 0);
				goto out;
			}
			val[node * g->ne + e] = pp->length;
		}
	}
	if (g->d == 0) { memcpy(g->coef, val, sizeof(double) * (size_t)g->ne); goto out; }
	/* filter axis by axis */
	buf = val;
	for (k = 0; k < g->d; k++) {
		long sz = g->ne;
		double *dst;
		int a;
		for (a = 0; a < g->d; a++) sz *= dims[a] + (a == k ? 2 : 0);
		dst = k == g->d - 1 ? g->coef : malloc(sizeof(double) * (size_t)sz);
		if (!dst) { rc = MSK_ENOMEM; if (buf != val) free(buf); goto out; }
		if ((rc = filter_axis(buf, dims, g->d, k, g->ne, dst))) { if (buf != val) free(buf); if (dst != g->coef) free(dst); goto out; }
		if (buf != val) free(buf);
		buf = dst;
		dims[k] += 2;
	}
	g->stride[g->d - 1] = 1;
	for (k = g->d - 2; k >= 0; k--) g->stride[k] = g->stride[k + 1] * (g->n[k + 1] + 2);
out:
	((msk_surr *)S)->nodes += nn;
	free(val); free(q); free(P); free(pp);
	return rc;
}

int msk_surr_new(const msk_model *m, const msk_surr_opts *o, msk_surr **out, msk_err *err)
{
	msk_surr *s;
	msk_surr_opts od;
	int ne = m->nmus + m->nlig, e, k, rc = 0;
	int (*sets)[MSK_SURR_MAXD + 2];
	double t0 = msk_wall_s();
	*out = NULL;
	if (!o) { msk_surr_opts_default(&od); o = &od; }
	if (!(s = calloc(1, sizeof *s))) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	s->m = m;
	s->gi = malloc(sizeof(int) * (size_t)(ne + 1));
	s->slot = malloc(sizeof(int) * (size_t)(ne + 1));
	s->g = calloc((size_t)(ne + 1), sizeof *s->g);
	s->scratch = malloc(sizeof(double) * (size_t)(ne + 1) * (MSK_SURR_MAXD + 2));
	sets = malloc(sizeof *sets * (size_t)(ne + 1));
	if (!s->gi || !s->slot || !s->g || !sets || !s->scratch) { free(sets); msk_surr_free(s); return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); }
	for (e = 0; e < ne; e++) {
		int kind = e >= m->nmus, i = kind ? e - m->nmus : e, c[MSK_SURR_MAXD + 1], d = cross_set(m, kind, i, c), gi;
		if (d < 0) {
			free(sets); msk_surr_free(s);
			return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "surrogate: %s %s crosses more than %d coordinates",
			                   kind ? "ligament" : "muscle", kind ? m->lig[i].name : m->mus[i].name, MSK_SURR_MAXD);
		}
		for (gi = 0; gi < s->ng; gi++) {
			sgroup *g = &s->g[gi];
			if (g->d != d) continue;
			for (k = 0; k < d && g->c[k] == c[k]; k++) ;
			if (k == d) break;
		}
		if (gi == s->ng) {
			s->g[gi].d = d;
			memcpy(s->g[gi].c, c, sizeof(int) * (size_t)d);
			s->ng++;
		}
		s->gi[e] = gi;
		s->slot[e] = s->g[gi].ne++;
	}
	free(sets);
	for (k = 0; k < s->ng; k++) {
		sgroup *g = &s->g[k];
		g->kind = malloc(sizeof(int) * (size_t)g->ne);
		g->el = malloc(sizeof(int) * (size_t)g->ne);
		if (!g->kind || !g->el) { msk_surr_free(s); return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); }
	}
	for (e = 0; e < ne; e++) {
		sgroup *g = &s->g[s->gi[e]];
		g->kind[s->slot[e]] = e >= m->nmus;
		g->el[s->slot[e]] = e >= m->nmus ? e - m->nmus : e;
	}
	for (k = 0; k < s->ng && !rc; k++) rc = build_group(s, &s->g[k], o, err);
	if (rc) {
		if (rc == MSK_ENOMEM) msk_err_set(err, rc, "", 0, 0, "out of memory");
		msk_surr_free(s);
		return rc;
	}
	s->build_s = msk_wall_s() - t0;
	*out = s;
	return 0;
}

void msk_surr_free(msk_surr *s)
{
	int k;
	if (!s) return;
	for (k = 0; s->g && k < s->ng; k++) { free(s->g[k].kind); free(s->g[k].el); free(s->g[k].coef); }
	free(s->g); free(s->gi); free(s->slot); free(s->scratch);
	free(s);
}

int msk_surr_cross(const msk_surr *s, int kind, int i, int c[MSK_SURR_MAXD])
{
	const sgroup *g = &s->g[s->gi[kind ? s->m->nmus + i : i]];
	memcpy(c, g->c, sizeof(int) * (size_t)g->d);
	return g->d;
}

/* basis weights of the 4 coefficients around x on axis k: base index
 * (coefficient units), w[4], dw[4] (per unit coordinate) */
static long weights(const sgroup *g, int k, double x, double w[4], double dw[4])
{
	double t = (x - g->x0[k]) * g->idx[k], u, u2, u3, v;
	int i;
	if (t < -g->ext[k]) t = -g->ext[k];     /* cubic extrapolation up to the margin */
	if (t > g->n[k] - 1 + g->ext[k]) t = g->n[k] - 1 + g->ext[k];
	i = (int)floor(t);
	if (i < 0) i = 0;
	if (i > g->n[k] - 2) i = g->n[k] - 2;
	u = t - i; u2 = u * u; u3 = u2 * u; v = 1 - u;
	w[0] = v * v * v / 6;
	w[1] = (3 * u3 - 6 * u2 + 4) / 6;
	w[2] = (-3 * u3 + 3 * u2 + 3 * u + 1) / 6;
	w[3] = u3 / 6;
	dw[0] = -0.5 * v * v * g->idx[k];
	dw[1] = (1.5 * u2 - 2 * u) * g->idx[k];
	dw[2] = (-1.5 * u2 + u + 0.5) * g->idx[k];
	dw[3] = 0.5 * u2 * g->idx[k];
	return i;   /* coefficient c_{i-1} is stored at index i */
}

/* The element loop of eval_group, W elements at a time in GCC/clang vector
 * types: the same operations in the same order per element as the scalar
 * loop, so the same bits (C11 does not contract a * b + c).  Returns the
 * first element it did not do. */
typedef struct kargs {
	const double *cf, *TW, (*TD)[64];
	const long *toff;
	int nt, ne, L;
	double w[4], v[4];
	double *out;
} kargs;

#if defined(__GNUC__)
#define KERNEL(ATTR, NAME, VT, W)                                                       \
ATTR static int NAME(const kargs *A)                                                     \
{                                                                                        \
	const int ne = A->ne, nt = A->nt, L = A->L;                                      \
	const double w0 = A->w[0], w1 = A->w[1], w2 = A->w[2], w3 = A->w[3];             \
	const double v0 = A->v[0], v1 = A->v[1], v2 = A->v[2], v3 = A->v[3];             \
	double *out = A->out;                                                            \
	int e, t, k;                                                                     \
	for (e = 0; e + W <= ne; e += W) {                                               \
		VT V = { 0 }, DL = V, D0 = V, D1 = V, D2 = V;                            \
		for (t = 0; t < nt; t++) {                                               \
			const double *c = A->cf + A->toff[t] + e;                        \
			VT c0, c1, c2, c3, sv, sd;                                       \
			memcpy(&c0, c, sizeof c0);                                       \
			memcpy(&c1, c + ne, sizeof c1);                                  \
			memcpy(&c2, c + 2 * ne, sizeof c2);                              \
			memcpy(&c3, c + 3 * ne, sizeof c3);                              \
			sv = w0 * c0 + w1 * c1 + w2 * c2 + w3 * c3;                      \
			sd = v0 * c0 + v1 * c1 + v2 * c2 + v3 * c3;                      \
			V += A->TW[t] * sv;                                              \
			DL += A->TW[t] * sd;                                             \
			D0 += A->TD[0][t] * sv;                                          \
			D1 += A->TD[1][t] * sv;                                          \
			D2 += A->TD[2][t] * sv;                                          \
		}                                                                        \
		for (k = 0; k < W; k++) {                                                \
			out[e + k] = V[k];                                               \
			if (L > 0) out[(size_t)ne + e + k] = D0[k];                      \
			if (L > 1) out[(size_t)ne * 2 + e + k] = D1[k];                  \
			if (L > 2) out[(size_t)ne * 3 + e + k] = D2[k];                  \
			out[(size_t)ne * (size_t)(L + 1) + e + k] = DL[k];               \
		}                                                                        \
	}                                                                                \
	return e;                                                                        \
}
typedef double v2d __attribute__((vector_size(16)));
KERNEL(, kernel2, v2d, 2)
#if defined(__x86_64__)
/* 4-wide where the processor has AVX2 (chosen at run time) */
typedef double v4d __attribute__((vector_size(32)));
KERNEL(__attribute__((target("avx2"))), kernel4, v4d, 4)
#endif
static int kernel(const kargs *A)
{
#if defined(__x86_64__)
	if (__builtin_cpu_supports("avx2")) return kernel4(A);
#endif
	return kernel2(A);
}
#else
static int kernel(const kargs *A) { (void)A; return 0; }
#endif

/* values (out[e]) and derivatives (out[ne * (1 + k) + e]) of every element
 * of g.  The 4^(d-1) stencil points of the outer axes are tabulated first
 * (coefficient offset, weight product W and its derivatives along each
 * outer axis); then, element by element, the last axis (4 consecutive
 * nodes) is contracted at each point and the five sums stay in registers. */
static void eval_group(const sgroup *g, const double *q, double *out)
{
	double w[MSK_SURR_MAXD][4], dw[MSK_SURR_MAXD][4];
	double TW[64], TD[3][64];
	long base = 0, toff[64];
	int k, ne = g->ne, e, t, nt = 1, d = g->d, L = d - 1;
	if (d == 0) { memcpy(out, g->coef, sizeof(double) * (size_t)ne); return; }
	for (k = 0; k < d; k++) base += weights(g, k, q[g->c[k]], w[k], dw[k]) * g->stride[k];
	for (k = 0; k < L; k++) nt *= 4;
	for (t = 0; t < nt; t++) {
		int r = t, a, b, j[MSK_SURR_MAXD];
		long off = base;
		double W = 1;
		for (a = L - 1; a >= 0; a--) { j[a] = r & 3; r >>= 2; off += j[a] * g->stride[a]; W *= w[a][j[a]]; }
		toff[t] = off * ne;
		TW[t] = W;
		for (a = 0; a < 3; a++) {
			double D = 0;
			if (a < L) {
				D = dw[a][j[a]];
				for (b = 0; b < L; b++) if (b != a) D *= w[b][j[b]];
			}
			TD[a][t] = D;
		}
	}
	{
		const double w0 = w[L][0], w1 = w[L][1], w2 = w[L][2], w3 = w[L][3];
		const double v0 = dw[L][0], v1 = dw[L][1], v2 = dw[L][2], v3 = dw[L][3];
		const double *cf = g->coef;
		kargs A;
		A.cf = cf; A.toff = toff; A.TW = TW; A.TD = TD; A.nt = nt; A.ne = ne; A.L = L; A.out = out;
		A.w[0] = w0; A.w[1] = w1; A.w[2] = w2; A.w[3] = w3;
		A.v[0] = v0; A.v[1] = v1; A.v[2] = v2; A.v[3] = v3;
		e = kernel(&A);
		for (; e < ne; e++) {
			double V = 0, DL = 0, D0 = 0, D1 = 0, D2 = 0;
			for (t = 0; t < nt; t++) {
				const double *c = cf + toff[t] + e;
				double c0 = c[0], c1 = c[ne], c2 = c[2 * ne], c3 = c[3 * ne];
				double sv = w0 * c0 + w1 * c1 + w2 * c2 + w3 * c3;
				double sd = v0 * c0 + v1 * c1 + v2 * c2 + v3 * c3;
				V += TW[t] * sv;
				DL += TW[t] * sd;
				D0 += TD[0][t] * sv;
				D1 += TD[1][t] * sv;
				D2 += TD[2][t] * sv;
			}
			out[e] = V;
			if (L > 0) out[(size_t)ne + e] = D0;
			if (L > 1) out[(size_t)ne * 2 + e] = D1;
			if (L > 2) out[(size_t)ne * 3 + e] = D2;
			out[(size_t)ne * (size_t)(L + 1) + e] = DL;
		}
	}
}

double msk_surr_eval(const msk_surr *s, int kind, int i, const double *q, double r[MSK_SURR_MAXD])
{
	int e = kind ? s->m->nmus + i : i, k;
	const sgroup *g = &s->g[s->gi[e]];
	double *out = s->scratch;
	eval_group(g, q, out);
	if (r) for (k = 0; k < g->d; k++) r[k] = -out[(size_t)g->ne * (size_t)(k + 1) + (size_t)s->slot[e]];
	return out[s->slot[e]];
}

void msk_surr_eval_all(const msk_surr *s, const double *q, double *lm, double *rm, double *ll, double *rl)
{
	int gi, e, k;
	for (gi = 0; gi < s->ng; gi++) {
		const sgroup *g = &s->g[gi];
		double *out = s->scratch;
		eval_group(g, q, out);
		for (e = 0; e < g->ne; e++) {
			int i = g->el[e];
			double *L = g->kind[e] ? ll : lm, *R = g->kind[e] ? rl : rm;
			L[i] = out[e];
			for (k = 0; k < g->d; k++) R[(size_t)i * MSK_SURR_MAXD + (size_t)k] = -out[(size_t)g->ne * (size_t)(k + 1) + (size_t)e];
		}
	}
}

long msk_surr_nodes(const msk_surr *s) { return s->nodes; }
double msk_surr_build_time(const msk_surr *s) { return s->build_s; }

/* ---- the fit cache (msk_surr_cached) ----
 * One file per (model, options, format): DIR/surr-KEY.bin, KEY a 64-bit hash
 * of the model as msk_model_write writes it (everything the paths depend
 * on), the options and this format.  Native byte order and sizes, checked
 * by the header.  Read: header, sizes, every count and index against the
 * model, a checksum of the payload, then each group's coefficients against
 * exact paths at two of its nodes (the fit interpolates them: a cache that
 * code changes have made stale, or damage the checksum missed, does not
 * pass).  Write: a temporary file in DIR renamed over the name, so two
 * processes that build at once both leave a whole file. */
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <sys/stat.h>
#include <unistd.h>

#define CACHE_MAGIC "MSKSURR\001"
#define CACHE_FORMAT 1u

typedef struct chdr {
	char magic[8];
	uint32_t format, dsize;     /* CACHE_FORMAT, sizeof(double) */
	double one;                 /* 1.0: byte order and representation */
	uint64_t key, len, sum;     /* payload length and checksum */
} chdr;

static uint64_t hash_bytes(uint64_t h, const void *p, size_t n)
{
	const unsigned char *b = p;
	size_t i = 0;
	for (; i + 8 <= n; i += 8) {          /* 8 bytes a step, then FNV-1a on the tail */
		uint64_t w;
		memcpy(&w, b + i, 8);
		h ^= w;
		h *= 0x100000001b3ULL;
		h ^= h >> 29;
	}
	for (; i < n; i++) { h ^= b[i]; h *= 0x100000001b3ULL; }
	return h;
}

static int model_key(const msk_model *m, const msk_surr_opts *o, uint64_t *key)
{
	char *buf = NULL;
	size_t n = 0;
	FILE *fp = open_memstream(&buf, &n);
	uint64_t h = 0xcbf29ce484222325ULL;
	uint32_t f = CACHE_FORMAT;
	int rc;
	if (!fp) return MSK_ENOMEM;
	rc = msk_model_write(m, fp);
	if (fclose(fp) || rc) { free(buf); return MSK_ENOMEM; }
	h = hash_bytes(h, buf, n);
	h = hash_bytes(h, o, sizeof *o);
	h = hash_bytes(h, &f, sizeof f);
	h = hash_bytes(h, MSK_VERSION, strlen(MSK_VERSION));
	free(buf);
	*key = h;
	return 0;
}

static long group_ncoef(const sgroup *g)
{
	long n = 1;
	int k;
	for (k = 0; k < g->d; k++) n *= g->n[k] + 2;
	return n;
}

/* payload writer/reader on a memory buffer */
typedef struct cbuf { unsigned char *p; size_t n, cap, at; int bad; } cbuf;

static void put(cbuf *b, const void *v, size_t n)
{
	if (b->bad) return;
	if (b->n + n > b->cap) {
		size_t c = b->cap ? b->cap : 4096;
		unsigned char *q;
		while (c < b->n + n) c *= 2;
		if (!(q = realloc(b->p, c))) { b->bad = 1; return; }
		b->p = q; b->cap = c;
	}
	memcpy(b->p + b->n, v, n);
	b->n += n;
}

static int get(cbuf *b, void *v, size_t n)
{
	if (b->bad || n > b->n - b->at) { b->bad = 1; return -1; }
	memcpy(v, b->p + b->at, n);
	b->at += n;
	return 0;
}

static int serialise(const msk_surr *s, cbuf *b)
{
	int32_t ng = s->ng, ne = s->m->nmus + s->m->nlig, i;
	int64_t nodes = s->nodes;
	put(b, &ng, sizeof ng); put(b, &ne, sizeof ne); put(b, &nodes, sizeof nodes);
	for (i = 0; i < s->ng; i++) {
		const sgroup *g = &s->g[i];
		int32_t v[2 + 2 * MSK_SURR_MAXD];
		int k;
		memset(v, 0, sizeof v);
		v[0] = g->d; v[1] = g->ne;
		for (k = 0; k < g->d; k++) { v[2 + k] = g->c[k]; v[2 + MSK_SURR_MAXD + k] = g->n[k]; }
		put(b, v, sizeof v);
		put(b, g->x0, sizeof g->x0); put(b, g->dx, sizeof g->dx); put(b, g->ext, sizeof g->ext);
		put(b, g->kind, sizeof(int) * (size_t)g->ne);
		put(b, g->el, sizeof(int) * (size_t)g->ne);
		put(b, g->coef, sizeof(double) * (size_t)(group_ncoef(g) * g->ne));
	}
	put(b, s->gi, sizeof(int) * (size_t)ne);
	put(b, s->slot, sizeof(int) * (size_t)ne);
	return b->bad ? MSK_ENOMEM : 0;
}

/* the fit from a payload, every count and index checked against m; NULL
 * when anything is off */
static msk_surr *deserialise(const msk_model *m, cbuf *b)
{
	int32_t ng, ne;
	int64_t nodes;
	msk_surr *s;
	int i, k, e;
	if (get(b, &ng, sizeof ng) || get(b, &ne, sizeof ne) || get(b, &nodes, sizeof nodes)) return NULL;
	if (ne != m->nmus + m->nlig || ng < 0 || ng > ne + 1 || nodes < 0) return NULL;
	if (!(s = calloc(1, sizeof *s))) return NULL;
	s->m = m;
	s->ng = ng;
	s->nodes = nodes;
	s->g = calloc((size_t)ng + 1, sizeof *s->g);
	s->gi = malloc(sizeof(int) * (size_t)(ne + 1));
	s->slot = malloc(sizeof(int) * (size_t)(ne + 1));
	s->scratch = malloc(sizeof(double) * (size_t)(ne + 1) * (MSK_SURR_MAXD + 2));
	if (!s->g || !s->gi || !s->slot || !s->scratch) goto bad;
	for (i = 0; i < ng; i++) {
		sgroup *g = &s->g[i];
		int32_t v[2 + 2 * MSK_SURR_MAXD];
		long nc;
		if (get(b, v, sizeof v)) goto bad;
		g->d = v[0]; g->ne = v[1];
		if (g->d < 0 || g->d > MSK_SURR_MAXD || g->ne < 1 || g->ne > ne) goto bad;
		for (k = 0; k < g->d; k++) {
			g->c[k] = v[2 + k]; g->n[k] = v[2 + MSK_SURR_MAXD + k];
			if (g->c[k] < 0 || g->c[k] >= m->ncoord || (k && g->c[k] <= g->c[k - 1]) || g->n[k] < 4 || g->n[k] > 100000) goto bad;
		}
		if (get(b, g->x0, sizeof g->x0) || get(b, g->dx, sizeof g->dx) || get(b, g->ext, sizeof g->ext)) goto bad;
		for (k = 0; k < g->d; k++) {
			if (!isfinite(g->x0[k]) || !(g->dx[k] > 0) || !isfinite(g->dx[k]) || !(g->ext[k] >= 0) || !isfinite(g->ext[k])) goto bad;
			g->idx[k] = 1 / g->dx[k];
		}
		if (g->d) {
			g->stride[g->d - 1] = 1;
			for (k = g->d - 2; k >= 0; k--) g->stride[k] = g->stride[k + 1] * (g->n[k + 1] + 2);
		}
		nc = group_ncoef(g);
		if ((size_t)nc * (size_t)g->ne > (b->n - b->at) / sizeof(double)) goto bad;
		g->kind = malloc(sizeof(int) * (size_t)g->ne);
		g->el = malloc(sizeof(int) * (size_t)g->ne);
		g->coef = malloc(sizeof(double) * (size_t)(nc * g->ne + 1));
		if (!g->kind || !g->el || !g->coef) goto bad;
		if (get(b, g->kind, sizeof(int) * (size_t)g->ne) || get(b, g->el, sizeof(int) * (size_t)g->ne) ||
		    get(b, g->coef, sizeof(double) * (size_t)(nc * g->ne))) goto bad;
		for (e = 0; e < g->ne; e++)
			if ((g->kind[e] != 0 && g->kind[e] != 1) || g->el[e] < 0 || g->el[e] >= (g->kind[e] ? m->nlig : m->nmus)) goto bad;
		for (e = 0; e < nc * g->ne; e++) if (!isfinite(g->coef[e])) goto bad;
	}
	if (get(b, s->gi, sizeof(int) * (size_t)ne) || get(b, s->slot, sizeof(int) * (size_t)ne) || b->at != b->n) goto bad;
	for (e = 0; e < ne; e++) {
		sgroup *g;
		int c[MSK_SURR_MAXD + 1], d, kind = e >= m->nmus, el = kind ? e - m->nmus : e;
		if (s->gi[e] < 0 || s->gi[e] >= ng) goto bad;
		g = &s->g[s->gi[e]];
		if (s->slot[e] < 0 || s->slot[e] >= g->ne || g->kind[s->slot[e]] != kind || g->el[s->slot[e]] != el) goto bad;
		d = cross_set(m, kind, el, c);               /* the model's own coordinate sets */
		if (d != g->d) goto bad;
		for (k = 0; k < d; k++) if (c[k] != g->c[k]) goto bad;
	}
	return s;
bad:
	msk_surr_free(s);
	return NULL;
}

/* exact paths at two nodes of every group (first and middle) equal the fit */
static int spot_check(const msk_surr *s)
{
	const msk_model *m = s->m;
	double *q = malloc(sizeof(double) * (size_t)m->ncoord);
	msk_pose *P = malloc(sizeof(msk_pose) * (size_t)m->nbody);
	msk_path *pp = malloc(sizeof *pp);
	int gi, k, e, pass, ok = 1;
	if (!q || !P || !pp) { free(q); free(P); free(pp); return 0; }
	for (gi = 0; gi < s->ng && ok; gi++) {
		const sgroup *g = &s->g[gi];
		for (pass = 0; pass < 2 && ok; pass++) {
			msk_model_default_q(m, q);
			for (k = 0; k < m->ncoord; k++) if (m->coord[k].locked) q[k] = m->coord[k].def;
			for (k = 0; k < g->d; k++) q[g->c[k]] = g->x0[k] + (pass ? g->n[k] / 2 : 0) * g->dx[k];
			msk_model_couple(m, q);
			msk_kin_poses(m, q, P);
			for (e = 0; e < g->ne && ok; e++) {
				double L;
				if (msk_path_eval(m, g->kind[e], g->el[e], q, P, pp)) { ok = 0; break; }
				L = msk_surr_eval(s, g->kind[e], g->el[e], q, NULL);
				if (!(fabs(L - pp->length) <= 1e-9 * (1 + fabs(pp->length)))) ok = 0;
			}
		}
	}
	free(q); free(P); free(pp);
	return ok;
}

static int cache_dir(const char *dir, char *out, size_t n)
{
	const char *x = getenv("XDG_CACHE_HOME"), *h = getenv("HOME");
	int k;
	if (dir) k = snprintf(out, n, "%s", dir);
	else if (x && x[0] == '/') k = snprintf(out, n, "%s/msk", x);
	else if (h && h[0] == '/') k = snprintf(out, n, "%s/.cache/msk", h);
	else return -1;
	return k < 0 || (size_t)k >= n ? -1 : 0;
}

/* mkdir -p with mode 0700 for what it creates */
static int mkdirs(char *path)
{
	char *p;
	struct stat st;
	for (p = path + 1; ; p++) {
		if (*p == '/' || !*p) {
			char c = *p;
			*p = 0;
			if (stat(path, &st) != 0 && mkdir(path, 0700) != 0 && errno != EEXIST) { *p = c; return -1; }
			*p = c;
			if (!c) break;
		}
	}
	return stat(path, &st) == 0 && S_ISDIR(st.st_mode) ? 0 : -1;
}

static msk_surr *cache_read(const msk_model *m, const char *file, uint64_t key, int *found)
{
	FILE *fp = fopen(file, "rb");
	chdr h;
	cbuf b;
	msk_surr *s = NULL;
	*found = fp != NULL;
	if (!fp) return NULL;
	memset(&b, 0, sizeof b);
	if (fread(&h, sizeof h, 1, fp) == 1 && !memcmp(h.magic, CACHE_MAGIC, 8) && h.format == CACHE_FORMAT &&
	    h.dsize == sizeof(double) && h.one == 1.0 && h.key == key && h.len > 0 && h.len < ((uint64_t)1 << 34) &&
	    (b.p = malloc((size_t)h.len))) {
		b.n = b.cap = (size_t)h.len;
		if (fread(b.p, 1, b.n, fp) == b.n && fgetc(fp) == EOF &&
		    hash_bytes(0xcbf29ce484222325ULL, b.p, b.n) == h.sum && (s = deserialise(m, &b)) && !spot_check(s)) {
			msk_surr_free(s);
			s = NULL;
		}
	}
	free(b.p);
	fclose(fp);
	return s;
}

static int cache_write(const msk_surr *s, const char *dir, const char *file, uint64_t key)
{
	char tmp[1200];
	cbuf b;
	chdr h;
	int fd, ok;
	FILE *fp;
	memset(&b, 0, sizeof b);
	if (serialise(s, &b)) { free(b.p); return -1; }
	memset(&h, 0, sizeof h);
	memcpy(h.magic, CACHE_MAGIC, 8);
	h.format = CACHE_FORMAT; h.dsize = sizeof(double); h.one = 1.0;
	h.key = key; h.len = b.n; h.sum = hash_bytes(0xcbf29ce484222325ULL, b.p, b.n);
	snprintf(tmp, sizeof tmp, "%s/.surr-tmp.XXXXXX", dir);
	if ((fd = mkstemp(tmp)) < 0) { free(b.p); return -1; }
	if (!(fp = fdopen(fd, "wb"))) { close(fd); unlink(tmp); free(b.p); return -1; }
	ok = fwrite(&h, sizeof h, 1, fp) == 1 && fwrite(b.p, 1, b.n, fp) == b.n;
	ok = fclose(fp) == 0 && ok;
	free(b.p);
	if (!ok || chmod(tmp, 0644) != 0 || rename(tmp, file) != 0) { unlink(tmp); return -1; }
	return 0;
}

int msk_surr_cached(const msk_model *m, const msk_surr_opts *o, const char *dir, msk_surr **out, int *status, msk_err *err)
{
	msk_surr_opts od;
	char d[1024], file[1100];
	uint64_t key;
	int found = 0, rc, st;
	*out = NULL;
	if (status) *status = MSK_SURR_BUILT;
	if (!o) { msk_surr_opts_default(&od); o = &od; }
	if (cache_dir(dir, d, sizeof d) || model_key(m, o, &key)) return msk_surr_new(m, o, out, err);
	snprintf(file, sizeof file, "%s/surr-%016llx.bin", d, (unsigned long long)key);
	if ((*out = cache_read(m, file, key, &found))) {
		if (status) *status = MSK_SURR_LOADED;
		return 0;
	}
	if ((rc = msk_surr_new(m, o, out, err))) return rc;
	st = found ? MSK_SURR_REBUILT : MSK_SURR_STORED;
	if (mkdirs(d) || cache_write(*out, d, file, key)) st = MSK_SURR_BUILT;
	if (status) *status = st;
	return 0;
}
