/* SPDX-License-Identifier: BSD-2-Clause */
/* ik.c -- marker-based inverse kinematics (msk_ik.h). */
#include "msk.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct jc { int joint, col, coord; } jc;   /* joint moved by free column col */

struct msk_ik {
	const msk_model *m;
	msk_ik_opts o;
	int n;              /* free coordinates */
	int *fc;            /* column -> coordinate */
	int *col;           /* coordinate -> column, -1 */
	double *lo, *hi;    /* bounds per column (+-inf when not clamped) */
	double *wm;         /* marker weights */
	double *wc, *vc;    /* coordinate tasks per coordinate (weight 0: none) */
	int njc;
	jc *jcs;            /* every (joint, free coordinate) pair */
	int *jc0, *jcn;     /* per joint: its pairs jcs[jc0 .. jc0+jcn) */
	/* work */
	msk_pose *pose;
	double *q, *qt, *H, *g, *A, *dz, *z, *zt;
	double (*rw)[6];    /* per pair: angular rate in ground, linear rate in ground */
	double cscale;      /* coordinate task weights times this: the frame's total marker weight W */
	int *bodycnt, *bodyhas;
};

void msk_ik_opts_default(msk_ik_opts *o)
{
	o->max_iter = 100;
	o->tol = 1e-9;
	o->rtol = 1e-9;
	o->min_per_body = 3;
}

void msk_ik_free(msk_ik *ik)
{
	if (!ik) return;
	free(ik->fc); free(ik->col); free(ik->lo); free(ik->hi); free(ik->wm); free(ik->wc); free(ik->vc);
	free(ik->jcs); free(ik->jc0); free(ik->jcn); free(ik->pose); free(ik->q); free(ik->qt);
	free(ik->H); free(ik->g); free(ik->A); free(ik->dz); free(ik->z); free(ik->zt); free(ik->rw);
	free(ik->bodycnt); free(ik->bodyhas);
	free(ik);
}

/* the free coordinate that drives coordinate a (itself or the one it follows), -1 */
static int driver(const msk_ik *ik, int a)
{
	const msk_model *m = ik->m;
	int d = 0;
	while (a >= 0 && m->coord[a].indep >= 0 && d++ < m->ncoord) a = m->coord[a].indep;
	return a >= 0 ? ik->col[a] : -1;
}

msk_ik *msk_ik_new(const msk_model *m, const msk_ik_opts *o)
{
	msk_ik *ik = calloc(1, sizeof *ik);
	int i, j, k, nc = m->ncoord, nb = m->nbody, nj = m->njoint, nk = m->nmark;
	size_t n2;
	if (!ik) return NULL;
	ik->m = m;
	if (o) ik->o = *o; else msk_ik_opts_default(&ik->o);
	ik->fc = calloc((size_t)nc + 1, sizeof *ik->fc);
	ik->col = calloc((size_t)nc + 1, sizeof *ik->col);
	ik->wc = calloc((size_t)nc + 1, sizeof *ik->wc);
	ik->vc = calloc((size_t)nc + 1, sizeof *ik->vc);
	ik->wm = calloc((size_t)nk + 1, sizeof *ik->wm);
	ik->jc0 = calloc((size_t)nj + 1, sizeof *ik->jc0);
	ik->jcn = calloc((size_t)nj + 1, sizeof *ik->jcn);
	ik->pose = calloc((size_t)nb, sizeof *ik->pose);
	ik->q = calloc((size_t)nc + 1, sizeof *ik->q);
	ik->qt = calloc((size_t)nc + 1, sizeof *ik->qt);
	ik->bodycnt = calloc((size_t)nb, sizeof *ik->bodycnt);
	ik->bodyhas = calloc((size_t)nb, sizeof *ik->bodyhas);
	if (!ik->fc || !ik->col || !ik->wc || !ik->vc || !ik->wm || !ik->jc0 || !ik->jcn || !ik->pose ||
	    !ik->q || !ik->qt || !ik->bodycnt || !ik->bodyhas) { msk_ik_free(ik); return NULL; }
	for (i = 0; i < nc; i++) {
		ik->col[i] = -1;
		if (!m->coord[i].locked && m->coord[i].indep < 0) { ik->col[i] = ik->n; ik->fc[ik->n++] = i; }
	}
	n2 = (size_t)(ik->n ? ik->n : 1);
	ik->lo = calloc(n2, sizeof *ik->lo);
	ik->hi = calloc(n2, sizeof *ik->hi);
	ik->H = calloc(n2 * n2, sizeof *ik->H);
	ik->A = calloc(n2 * n2, sizeof *ik->A);
	ik->g = calloc(n2, sizeof *ik->g);
	ik->dz = calloc(n2, sizeof *ik->dz);
	ik->z = calloc(n2, sizeof *ik->z);
	ik->zt = calloc(n2, sizeof *ik->zt);
	if (!ik->lo || !ik->hi || !ik->H || !ik->A || !ik->g || !ik->dz || !ik->z || !ik->zt) { msk_ik_free(ik); return NULL; }
	for (i = 0; i < ik->n; i++) {
		const msk_coord *c = &m->coord[ik->fc[i]];
		ik->lo[i] = c->clamped ? c->lo : -INFINITY;
		ik->hi[i] = c->clamped ? c->hi : INFINITY;
	}
	for (k = 0; k < nk; k++) ik->wm[k] = 1;
	/* (joint, free column) pairs: a joint moves with every free coordinate
	 * that drives one of its axes, directly or through a coupler */
	ik->jcs = calloc((size_t)nj * 6 + 1, sizeof *ik->jcs);
	ik->rw = calloc((size_t)nj * 6 + 1, sizeof *ik->rw);
	if (!ik->jcs || !ik->rw) { msk_ik_free(ik); return NULL; }
	for (j = 0; j < nj; j++) {
		ik->jc0[j] = ik->njc;
		for (k = 0; k < 6; k++) {
			int c = driver(ik, m->joint[j].ax[k].coord), seen = 0, p;
			if (c < 0) continue;
			for (p = ik->jc0[j]; p < ik->njc; p++) seen |= ik->jcs[p].col == c;
			if (seen) continue;
			ik->jcs[ik->njc].joint = j;
			ik->jcs[ik->njc].col = c;
			ik->jcs[ik->njc].coord = ik->fc[c];
			ik->njc++;
		}
		ik->jcn[j] = ik->njc - ik->jc0[j];
	}
	return ik;
}

int msk_ik_nfree(const msk_ik *ik) { return ik ? ik->n : 0; }

int msk_ik_set_marker(msk_ik *ik, int k, double w)
{
	if (!ik || k < 0 || k >= ik->m->nmark || !(w >= 0) || !isfinite(w)) return MSK_EINVAL;
	ik->wm[k] = w;
	return 0;
}

double msk_ik_marker_weight(const msk_ik *ik, int k)
{
	return ik && k >= 0 && k < ik->m->nmark ? ik->wm[k] : 0;
}

int msk_ik_set_coord(msk_ik *ik, int c, double w, double v)
{
	if (!ik || c < 0 || c >= ik->m->ncoord || !(w >= 0) || !isfinite(w) || !isfinite(v)) return MSK_EINVAL;
	ik->wc[c] = w;
	ik->vc[c] = v;
	return 0;
}

void msk_ik_markers(const msk_model *m, const double *q, double *x)
{
	msk_pose *pose = malloc(sizeof *pose * (size_t)m->nbody);
	int k;
	if (!pose) { for (k = 0; k < 3 * m->nmark; k++) x[k] = NAN; return; }
	msk_kin_poses(m, q, pose);
	for (k = 0; k < m->nmark; k++) msk_pose_apply(&pose[m->mark[k].body], m->mark[k].loc, x + 3 * k);
	free(pose);
}

/* q from the free columns z (coupled coordinates set) */
static void set_q(msk_ik *ik, const double *z, double *q)
{
	int i;
	for (i = 0; i < ik->n; i++) q[ik->fc[i]] = z[i];
	msk_model_couple(ik->m, q);
}

/* cost at q (poses computed); with H, g when want (Gauss-Newton normal
 * equations H = J'WJ, g = J'W r) */
static double eval(msk_ik *ik, const double *x, double *q, int want, double *err)
{
	const msk_model *m = ik->m;
	int n = ik->n, k, p, a, b, i;
	double cost = 0;
	msk_kin_poses(m, q, ik->pose);
	if (want) {
		memset(ik->H, 0, sizeof *ik->H * (size_t)n * (size_t)n);
		memset(ik->g, 0, sizeof *ik->g * (size_t)n);
		for (p = 0; p < ik->njc; p++) {
			const jc *e = &ik->jcs[p];
			const msk_joint *jt = &m->joint[e->joint];
			msk_pose X;
			double w[3], v[3];
			const double *R = ik->pose[jt->parent].R;
			msk_kin_joint_rate(m, e->joint, q, e->coord, &X, w, v);
			msk_m3_vec(R, w, ik->rw[p]);
			msk_m3_vec(R, v, ik->rw[p] + 3);
		}
	}
	for (k = 0; k < m->nmark; k++) {
		const msk_marker *mk = &m->mark[k];
		double y[3], r[3], J[3 * 64];
		int cols[64], nc = 0, bb, guard = 0;
		if (err) err[k] = NAN;
		if (!(ik->wm[k] > 0) || isnan(x[3 * k])) continue;
		msk_pose_apply(&ik->pose[mk->body], mk->loc, y);
		for (i = 0; i < 3; i++) r[i] = y[i] - x[3 * k + i];
		if (err) err[k] = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
		cost += ik->wm[k] * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
		if (!want) continue;
		/* the marker's Jacobian columns: every pair on its chain to ground */
		for (bb = mk->body; bb > 0 && guard++ < m->nbody; bb = m->joint[m->body[bb].joint].parent) {
			int j = m->body[bb].joint;
			const double *oc = ik->pose[m->joint[j].child].p;
			for (p = ik->jc0[j]; p < ik->jc0[j] + ik->jcn[j]; p++) {
				const double *wg = ik->rw[p], *vg = ik->rw[p] + 3;
				double d[3], t[3];
				int at = -1;
				for (i = 0; i < 3; i++) d[i] = y[i] - oc[i];
				msk_v3_cross(wg, d, t);
				for (i = 0; i < nc; i++) if (cols[i] == ik->jcs[p].col) at = i;
				if (at < 0) {
					if (nc == 64) continue;
					at = nc++;
					cols[at] = ik->jcs[p].col;
					J[3 * at] = J[3 * at + 1] = J[3 * at + 2] = 0;
				}
				for (i = 0; i < 3; i++) J[3 * at + i] += t[i] + vg[i];
			}
		}
		for (a = 0; a < nc; a++) {
			const double *Ja = J + 3 * a;
			ik->g[cols[a]] += ik->wm[k] * (Ja[0] * r[0] + Ja[1] * r[1] + Ja[2] * r[2]);
			for (b = 0; b <= a; b++) {
				const double *Jb = J + 3 * b;
				double h = ik->wm[k] * (Ja[0] * Jb[0] + Ja[1] * Jb[1] + Ja[2] * Jb[2]);
				int r1 = cols[a] > cols[b] ? cols[a] : cols[b], c1 = cols[a] > cols[b] ? cols[b] : cols[a];
				ik->H[r1 * n + c1] += h;
			}
		}
	}
	for (i = 0; i < m->ncoord; i++) {
		double rr, dq = 1;
		int c;
		if (!(ik->wc[i] > 0)) continue;
		c = driver(ik, i);
		if (c < 0) continue;
		rr = q[i] - ik->vc[i];
		cost += ik->cscale * ik->wc[i] * rr * rr;
		if (!want) continue;
		if (ik->fc[c] != i) msk_fn_eval(&m->coord[i].couple, q[ik->fc[c]], &dq, NULL);
		ik->g[c] += ik->cscale * ik->wc[i] * dq * rr;
		ik->H[c * n + c] += ik->cscale * ik->wc[i] * dq * dq;
	}
	return cost;
}

int msk_ik_solve(msk_ik *ik, const double *x, double *q, double *err, msk_ik_frame *res)
{
	const msk_model *m = ik->m;
	int n = ik->n, i, k, it, rc = 0, nused = 0;
	double cost, lambda = 1e-8;
	msk_ik_frame fr;
	memset(&fr, 0, sizeof fr);
	fr.worst = -1; fr.sparse_body = -1;
	for (i = 0; i < m->ncoord; i++) if (!isfinite(q[i])) return MSK_EINVAL;
	ik->cscale = 0;
	for (k = 0; k < m->nmark; k++) if (ik->wm[k] > 0 && !isnan(x[3 * k])) { nused++; ik->cscale += ik->wm[k]; }
	if (!nused) return MSK_EINVAL;
	/* bodies that carry marker tasks and have few of them present */
	memset(ik->bodycnt, 0, sizeof *ik->bodycnt * (size_t)m->nbody);
	memset(ik->bodyhas, 0, sizeof *ik->bodyhas * (size_t)m->nbody);
	for (k = 0; k < m->nmark; k++) {
		if (!(ik->wm[k] > 0)) continue;
		ik->bodyhas[m->mark[k].body]++;
		if (!isnan(x[3 * k])) ik->bodycnt[m->mark[k].body]++;
	}
	for (i = 1; i < m->nbody; i++)
		if (ik->bodyhas[i] >= ik->o.min_per_body && ik->bodycnt[i] < ik->o.min_per_body) {
			if (!fr.nsparse++) { fr.sparse_body = i; fr.sparse_n = ik->bodycnt[i]; }
		}
	memcpy(ik->q, q, sizeof *q * (size_t)m->ncoord);
	for (i = 0; i < n; i++) {
		double v = ik->q[ik->fc[i]];
		ik->z[i] = v < ik->lo[i] ? ik->lo[i] : v > ik->hi[i] ? ik->hi[i] : v;
	}
	set_q(ik, ik->z, ik->q);
	cost = eval(ik, x, ik->q, 1, NULL);
	{   /* fewer equations than the coordinates the tasks see: no unique pose */
		int nobs = 0, nres = 3 * nused;
		for (i = 0; i < n; i++) nobs += ik->H[i * n + i] > 0;
		for (i = 0; i < m->ncoord; i++) nres += ik->wc[i] > 0 && driver(ik, i) >= 0;
		if (nres < nobs) rc = MSK_ECONVERGE;
	}
	for (it = 0; it < ik->o.max_iter; it++) {
		double step = 0, ct;
		int free_ = 0;
		/* A = H + lambda diag(H) (lower triangle); a column at a bound
		 * that the gradient pushes outward is frozen */
		for (i = 0; i < n; i++) {
			int j;
			for (j = 0; j <= i; j++) ik->A[i * n + j] = ik->H[i * n + j];
			ik->A[i * n + i] += lambda * ik->H[i * n + i] + 1e-14;
			ik->dz[i] = -ik->g[i];
		}
		for (i = 0; i < n; i++) {
			int j;
			if (!((ik->z[i] <= ik->lo[i] && ik->g[i] > 0) || (ik->z[i] >= ik->hi[i] && ik->g[i] < 0))) { free_++; continue; }
			for (j = 0; j < i; j++) ik->A[i * n + j] = 0;
			for (j = i + 1; j < n; j++) ik->A[j * n + i] = 0;
			ik->A[i * n + i] = 1;
			ik->dz[i] = 0;
		}
		if (!free_) break;
		if (msk_linalg_ldlt_solve(ik->A, ik->dz, n)) {
			if (lambda < 1e6) { lambda = lambda < 1e-6 ? 1e-6 : lambda * 100; continue; }
			rc = MSK_ECONVERGE;
			break;
		}
		for (i = 0; i < n; i++) {
			double v = ik->z[i] + ik->dz[i];
			v = v < ik->lo[i] ? ik->lo[i] : v > ik->hi[i] ? ik->hi[i] : v;
			if (fabs(v - ik->z[i]) > step) step = fabs(v - ik->z[i]);
			ik->zt[i] = v;
		}
		memcpy(ik->qt, ik->q, sizeof *q * (size_t)m->ncoord);
		set_q(ik, ik->zt, ik->qt);
		ct = eval(ik, x, ik->qt, 1, NULL);
		if (ct <= cost) {
			double dec = cost - ct;
			memcpy(ik->z, ik->zt, sizeof *ik->z * (size_t)n);
			memcpy(ik->q, ik->qt, sizeof *q * (size_t)m->ncoord);
			cost = ct;
			lambda = lambda > 1e-12 ? lambda * 0.1 : lambda;
			fr.iters = it + 1;
			if (step < ik->o.tol || dec <= ik->o.rtol * cost) break;
		} else {
			/* H, g of the rejected point: back to the accepted one */
			cost = eval(ik, x, ik->q, 1, NULL);
			lambda = lambda < 1e-6 ? 1e-3 : lambda * 10;
			if (lambda > 1e8) break;
		}
	}
	cost = eval(ik, x, ik->q, 0, err);
	memcpy(q, ik->q, sizeof *q * (size_t)m->ncoord);
	fr.cost = cost;
	{
		double s = 0;
		int cnt = 0;
		for (k = 0; k < m->nmark; k++) {
			double d[3], y[3], dd;
			if (!(ik->wm[k] > 0) || isnan(x[3 * k])) continue;
			msk_pose_apply(&ik->pose[m->mark[k].body], m->mark[k].loc, y);
			for (i = 0; i < 3; i++) d[i] = y[i] - x[3 * k + i];
			dd = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
			s += dd * dd; cnt++;
			if (dd > fr.max || fr.worst < 0) { fr.max = dd; fr.worst = k; }
		}
		fr.nused = cnt;
		fr.rms = cnt ? sqrt(s / cnt) : 0;
	}
	if (res) *res = fr;
	return rc;
}

int msk_ik_map_trc(const msk_model *m, const msk_trc *trc, int *trc_of)
{
	int k, n = 0;
	for (k = 0; k < m->nmark; k++) {
		trc_of[k] = msk_trc_marker(trc, m->mark[k].name);
		n += trc_of[k] >= 0;
	}
	return n;
}

void msk_ik_targets(const msk_model *m, const msk_trc *trc, const int *trc_of, long f, double *x)
{
	int k, i;
	for (k = 0; k < m->nmark; k++)
		for (i = 0; i < 3; i++)
			x[3 * k + i] = trc_of[k] < 0 ? NAN : trc->xyz[((size_t)f * (size_t)trc->nmark + (size_t)trc_of[k]) * 3 + (size_t)i];
}

int msk_ik_apply_tasks(msk_ik *ik, const msk_model *m, const msk_ik_task *t, int n, const char *file,
                       msk_msgs *unknown, msk_err *err)
{
	int i, k, nu = 0;
	for (k = 0; k < m->nmark; k++) msk_ik_set_marker(ik, k, 0);
	for (i = 0; i < n; i++) {
		if (!t[i].apply) continue;
		if (!t[i].coord) {
			k = msk_model_marker(m, t[i].name);
			if (k < 0) { nu++; msk_msgs_add(unknown, "%s:%ld: marker task '%s': the model has no such marker", file, t[i].line, t[i].name); continue; }
			msk_ik_set_marker(ik, k, t[i].weight);
		} else {
			double v;
			k = msk_model_coord(m, t[i].name);
			if (k < 0) { nu++; msk_msgs_add(unknown, "%s:%ld: coordinate task '%s': the model has no such coordinate", file, t[i].line, t[i].name); continue; }
			/* from_file: the default until msk_ik_cfile_set gives the frame's value */
			v = t[i].value_type == 1 ? t[i].value : m->coord[k].def;
			if (msk_ik_set_coord(ik, k, t[i].weight, v))
				return msk_err_set(err, MSK_EINVAL, file, t[i].line, 0, "coordinate task '%s': bad weight or value", t[i].name);
		}
	}
	return nu;
}

int msk_ik_motion_read(const msk_model *m, const char *path, long *nrow, double **time, double **q,
                       int *nskip, msk_err *err)
{
	/* the one reading of kinematics columns (msk_motion.h) */
	msk_motion *mo = NULL;
	int rc;
	*nrow = 0; *time = NULL; *q = NULL; *nskip = 0;
	if ((rc = msk_motion_read(path, m, 0, &mo, NULL, err)) < 0) return rc;
	*nrow = mo->n; *time = mo->t; *q = mo->q; *nskip = mo->nunmapped;
	mo->t = mo->q = NULL;
	msk_motion_free(mo);
	return 0;
}

/* ---- from_file coordinate tasks ---- */
struct msk_ik_cfile {
	int n;
	int *coord;
	double *w;
	double t0, t1;
	msk_invdyn_spline **sp;
	char file[256];
};

void msk_ik_cfile_free(msk_ik_cfile *cf)
{
	int i;
	if (!cf) return;
	for (i = 0; i < cf->n; i++) msk_invdyn_spline_free(cf->sp[i]);
	free(cf->sp); free(cf->coord); free(cf->w);
	free(cf);
}

int msk_ik_cfile_new(const msk_model *m, const char *path, const msk_ik_task *t, int n, const char *setup,
                     msk_ik_cfile **out, msk_err *err)
{
	msk_motion *mo = NULL;
	msk_ik_cfile *cf;
	double *y = NULL;
	int i, k, rc = 0, nf = 0;
	long r;
	*out = NULL;
	for (i = 0; i < n; i++) nf += t[i].apply && t[i].coord && t[i].value_type == 2 && msk_model_coord(m, t[i].name) >= 0;
	if (!nf) return 0;
	if (!path || !*path) {
		for (i = 0; i < n && !(t[i].apply && t[i].coord && t[i].value_type == 2); i++) {}
		return msk_err_set(err, MSK_ENOTFOUND, setup, t[i].line, 0,
		                   "coordinate task '%s': value_type from_file, but the set-up names no <coordinate_file>", t[i].name);
	}
	if ((rc = msk_motion_read(path, m, 0, &mo, NULL, err)) < 0) return rc;
	if (!(cf = calloc(1, sizeof *cf)) || !(cf->coord = calloc((size_t)nf, sizeof *cf->coord)) ||
	    !(cf->w = calloc((size_t)nf, sizeof *cf->w)) || !(cf->sp = calloc((size_t)nf, sizeof *cf->sp)) ||
	    !(y = malloc(sizeof *y * (size_t)mo->n))) {
		rc = msk_err_set(err, MSK_ENOMEM, path, 0, 0, "out of memory");
		goto fail;
	}
	snprintf(cf->file, sizeof cf->file, "%s", mo->file);
	cf->t0 = mo->t[0]; cf->t1 = mo->t[mo->n - 1];
	for (i = 0; i < n; i++) {
		if (!(t[i].apply && t[i].coord && t[i].value_type == 2) || (k = msk_model_coord(m, t[i].name)) < 0) continue;
		if (mo->col[k] < 0) {
			rc = msk_err_set(err, MSK_ENOTFOUND, setup, t[i].line, 0, "coordinate task '%s': value_type from_file, but %s has no column '%s'",
			                 t[i].name, mo->file, t[i].name);
			goto fail;
		}
		for (r = 0; r < mo->n; r++) y[r] = mo->q[(size_t)r * (size_t)m->ncoord + (size_t)k];
		cf->coord[cf->n] = k;
		cf->w[cf->n] = t[i].weight;
		if (msk_invdyn_spline_new((int)mo->n, mo->t, y, &cf->sp[cf->n])) {
			rc = msk_err_set(err, MSK_EINVAL, mo->file, 0, mo->col[k] + 1, "column '%s': cannot spline it (%ld rows)", t[i].name, mo->n);
			goto fail;
		}
		cf->n++;
	}
	free(y);
	msk_motion_free(mo);
	*out = cf;
	return 0;
fail:
	free(y);
	msk_motion_free(mo);
	msk_ik_cfile_free(cf);
	return rc;
}

int msk_ik_cfile_set(msk_ik *ik, const msk_ik_cfile *cf, double t, msk_err *err)
{
	int i;
	if (!cf) return 0;
	if (t < cf->t0 - 1e-9 || t > cf->t1 + 1e-9)
		return msk_err_set(err, MSK_ERANGE, cf->file, 0, 0, "time %g s is outside the coordinate file's %g..%g s", t, cf->t0, cf->t1);
	for (i = 0; i < cf->n; i++)
		if (msk_ik_set_coord(ik, cf->coord[i], cf->w[i], msk_invdyn_spline_eval(cf->sp[i], t, NULL, NULL)))
			return msk_err_set(err, MSK_EINVAL, cf->file, 0, 0, "bad coordinate value at %g s", t);
	return 0;
}
