/* SPDX-License-Identifier: BSD-2-Clause */
/* track.c -- muscle-driven tracking of a gait cycle with a free pelvis and
 * foot contact: computed muscle control on the forward simulation
 * (msk_track.h). */
#include "msk.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define NAMAX 512

struct msk_track {
	const msk_model *m;
	msk_model *mc, *ms, *mt;        /* adjusted copy, its skeleton, the simulated one */
	msk_surr *surr;
	msk_scene *scene;
	msk_sim *sim;
	msk_track_opts o;
	const msk_invdyn_loads *L;
	int nc, ncm, nm, nf, pb;        /* skeleton coords, model coords, muscles, free coords, pelvis body */
	int *fc;                        /* [nf] free coordinates (skeleton indices) */
	char lock[64];                  /* model coordinates the reference holds constant: locked */
	double lockv[64];
	msk_invdyn_spline **sp;         /* [nc] reference splines (free coordinates) */
	msk_invdyn_spline *dy;          /* pelvis height adjustment over time (NULL: none) */
	double t0, t1;
	double mw0, mw1;                /* the window of the weight (a whole cycle when found) */
	long nint;
	void *sbuf;
	size_t ssz;
	msk_track_res r;
	int cap;
};

void msk_track_opts_default(msk_track_opts *o)
{
	memset(o, 0, sizeof *o);
	o->t0 = o->t1 = -1;
	o->hs_thr = 20;
	o->step = 0.0005;
	o->sub = 2;
	o->kp = 100;
	o->kv = 20;
	o->fc = 6;
	o->w_e = 1e4;
	o->w_ep = 1e2;
	o->w_rf = 1e-4;
	o->w_rm = 1e-3;
	o->w_rsv = 1;
	o->umin = 0;
	o->umax = 1;
	o->adjust = 1;
	o->accept = 5 * MSK_RAD_PER_DEG;
}


int msk_track_skeleton(const msk_model *m, msk_model **out, msk_err *err)
{
	return msk_invdyn_free_root(m, out, err);
}

/* reference value, speed, acceleration of skeleton coordinate c at t */
static double ref_at(const msk_track *T, int c, double t, double *d1, double *d2)
{
	double a, b;
	if (!T->sp[c]) {
		if (d1) *d1 = 0;
		if (d2) *d2 = 0;
		return T->ms->coord[c].def;
	}
	{
		double v = msk_invdyn_spline_eval(T->sp[c], t, &a, &b);
		if (c == T->ncm + 4 && T->dy) {
			double a2, b2;
			v += msk_invdyn_spline_eval(T->dy, t, &a2, &b2);
			a += a2;
			b += b2;
		}
		if (d1) *d1 = a;
		if (d2) *d2 = b;
		return v;
	}
}

/* full reference vector at t (coupled coordinates set) */
static void ref_vec(const msk_track *T, double t, double *q, double *qd, double *qdd)
{
	int c;
	for (c = 0; c < T->nc; c++) {
		double d1, d2;
		q[c] = ref_at(T, c, t, &d1, &d2);
		if (qd) qd[c] = d1;
		if (qdd) qdd[c] = d2;
		if (T->ms->coord[c].locked) { if (qd) qd[c] = 0; if (qdd) qdd[c] = 0; }
	}
	msk_model_couple(T->ms, q);
}

/* E(a): ground angular velocity per unit rate of z-x-y body-fixed angles (columns) */
static void zxy_rate(const double a[3], double E[3][3])
{
	double c0 = cos(a[0]), s0 = sin(a[0]), c1 = cos(a[1]), s1 = sin(a[1]);
	double e[3][3] = { { 0, 0, 1 }, { c0, s0, 0 }, { -s0 * c1, c0 * c1, s1 } };
	memcpy(E, e, sizeof e);
}

/* rows of E^-1 (E given by columns e[k]) */
static void inv_cols(double e[3][3], double Ei[3][3])
{
	double det;
	int k;
	msk_v3_cross(e[1], e[2], Ei[0]);
	msk_v3_cross(e[2], e[0], Ei[1]);
	msk_v3_cross(e[0], e[1], Ei[2]);
	det = msk_v3_dot(e[0], Ei[0]);
	for (k = 0; k < 3; k++) { Ei[k][0] /= det; Ei[k][1] /= det; Ei[k][2] /= det; }
}

/* the simulated state on the skeleton's coordinates */
static void sim_state(const msk_track *T, double *q, double *qd)
{
	const double *sq = msk_sim_q(T->sim), *sqd = msk_sim_qd(T->sim);
	msk_pose P;
	double a[3], v[3], w[3], E[3][3], Ei[3][3];
	int k, p = T->ncm;
	memcpy(q, sq, sizeof(double) * (size_t)T->ncm);
	memcpy(qd, sqd, sizeof(double) * (size_t)T->ncm);
	msk_sim_body_pose(T->sim, T->pb, &P);
	msk_sim_angles_zxy(P.R, a);
	msk_sim_body_vel(T->sim, T->pb, P.p, v, w);
	zxy_rate(a, E);
	inv_cols(E, Ei);
	for (k = 0; k < 3; k++) {
		q[p + k] = a[k];
		q[p + 3 + k] = P.p[k];
		qd[p + k] = msk_v3_dot(Ei[k], w);
		qd[p + 3 + k] = v[k];
	}
}

/* mean activation over the interval from a0 with excitation u held */
static double act_mean(const msk_muscle *mu, double a0, double u, double h, int n)
{
	double a = a0, s = 0;
	int j;
	for (j = 0; j < n; j++) { s += a; a = msk_act_step(mu, u, a, h); }
	return s / n;
}

static double act_invert(const msk_muscle *mu, double a0, double am, double h, int n, double lo, double hi)
{
	int it;
	for (it = 0; it < 50; it++) {
		double mid = 0.5 * (lo + hi);
		if (act_mean(mu, a0, mid, h, n) < am) lo = mid;
		else hi = mid;
	}
	return 0.5 * (lo + hi);
}

static int grow(msk_track *T)
{
	msk_track_res *r = &T->r;
	int cap = T->cap ? 2 * T->cap : 256, nc = T->nc, nm = T->nm;
	double **f[] = { &r->t, &r->q, &r->qref, &r->u, &r->a, &r->f, &r->grf, &r->grf_ref, &r->res, &r->rsv, &r->tau };
	int w[] = { 1, nc, nc, nm, nm, nm, 6, 6, 6, nc, nc }, k;
	for (k = 0; k < 11; k++) {
		double *p = realloc(*f[k], sizeof(double) * (size_t)cap * (size_t)w[k]);
		if (!p) return MSK_ENOMEM;
		*f[k] = p;
	}
	T->cap = cap;
	return 0;
}

/* measured ground reactions at t: right, left (ground axes), NaN without */
static void plates(const msk_track *T, double t, const double *q, double g[6])
{
	msk_invdyn_load ld[16];
	int i, k;
	for (k = 0; k < 6; k++) g[k] = T->L ? 0 : NAN;
	if (!T->L) return;
	msk_invdyn_loads_eval(T->L, t, ld);
	for (i = 0; i < T->L->n && i < 16; i++) {
		const char *bn = T->ms->body[ld[i].body].name;
		size_t n = strlen(bn);
		int side = n > 2 && bn[n - 2] == '_' ? (bn[n - 1] == 'l' ? 1 : bn[n - 1] == 'r' ? 0 : -1) : -1;
		double f[3];
		if (side < 0) continue;
		if (ld[i].f_in) {
			msk_pose P[64];
			if (T->ms->nbody > 64) continue;
			msk_kin_poses(T->ms, q, P);
			msk_m3_vec(P[ld[i].f_in].R, ld[i].f, f);
		} else memcpy(f, ld[i].f, sizeof f);
		for (k = 0; k < 3; k++) g[3 * side + k] += f[k];
	}
}

void msk_track_free(msk_track *T)
{
	int c;
	if (!T) return;
	msk_sim_free(T->sim);
	msk_surr_free(T->surr);
	msk_scene_free(T->scene);
	if (T->sp) for (c = 0; c < T->nc; c++) msk_invdyn_spline_free(T->sp[c]);
	msk_invdyn_spline_free(T->dy);
	free(T->sp);
	free(T->fc);
	free(T->sbuf);
	msk_model_free(T->mc);
	msk_model_free(T->ms);
	msk_model_free(T->mt);
	free(T->r.t); free(T->r.q); free(T->r.qref); free(T->r.u); free(T->r.a); free(T->r.f);
	free(T->r.grf); free(T->r.grf_ref); free(T->r.res); free(T->r.rsv); free(T->r.tau); free(T->r.free);
	free(T);
}

const msk_track_res *msk_track_result(const msk_track *T) { return &T->r; }

/* heel strikes of the right foot: vertical force rising through thr */
static int find_cycle(msk_track *T, const msk_motion *mo, msk_err *err)
{
	const msk_invdyn_loads *L = T->L;
	double lo = mo->t[0] + 0.05, hi = mo->t[mo->n - 1] - 0.05, t, prev = NAN, hs[2];
	int n = 0;
	if (!L) return msk_err_set(err, MSK_ERANGE, mo->file, 0, 0, "no ground reactions: give the cycle's times");
	if (L->t0 > lo) lo = L->t0;
	if (L->t1 < hi) hi = L->t1;
	for (t = lo; t <= hi && n < 2; t += 0.001) {
		double g[6], qz[64] = { 0 }, fy;
		plates(T, t, qz, g);
		fy = g[1];
		if (prev < T->o.hs_thr && fy >= T->o.hs_thr && (n == 0 || t - hs[0] > 0.4)) hs[n++] = t;
		prev = fy;
	}
	if (n < 2)
		return msk_err_set(err, MSK_ERANGE, L->file, 0, 0, "%s heel strike of the right foot detected (vertical force rising through %g N between %.4g and %.4g s)",
		                   n ? "only one" : "no", T->o.hs_thr, lo, hi);
	T->t0 = hs[0];
	T->t1 = hs[1];
	return 0;
}

static int adjust(msk_track *T, const msk_motion *mo, msk_err *err)
{
	const msk_model *m = T->m;
	msk_model *mc = T->mc;
	int c, b, i, k, nfr = 0;
	double *h = NULL, *q = NULL;
	msk_pose *P = NULL;
	msk_track_res *r = &T->r;
	r->mass_scale = 1;
	r->ty_offset = 0;
	for (c = 0; c < m->ncoord; c++)
		if (T->lock[c]) { mc->coord[c].locked = 1; mc->coord[c].def = T->lockv[c]; }
	if (!T->o.adjust) return 0;
	/* locked coordinates the reference has: their mean over the cycle */
	for (c = 0; c < m->ncoord; c++) {
		double s = 0;
		long f, n = 0;
		if (!m->coord[c].locked || m->coord[c].indep >= 0 || mo->col[c] < 0) continue;
		for (f = 0; f < mo->n; f++) if (mo->t[f] >= T->t0 && mo->t[f] <= T->t1) { s += mo->q[f * mo->ncoord + c]; n++; }
		if (n) mc->coord[c].def = s / n;
	}
	/* masses: the plates' mean vertical force over the cycle is the weight */
	if (T->L) {
		double s = 0, g = -m->gravity[1], M = msk_model_total_mass(m), t, qz[64] = { 0 };
		long n = 0;
		for (t = T->mw0; t < T->mw1; t += 0.001) { double gg[6]; plates(T, t, qz, gg); s += gg[1] + gg[4]; n++; }
		if (n && g > 0 && M > 0) {
			double k2 = s / n / (g * M);
			if (k2 > 0.5 && k2 < 2) {
				r->mass_scale = k2;
				for (b = 1; b < mc->nbody; b++) {
					mc->body[b].mass *= k2;
					for (k = 0; k < 6; k++) mc->body[b].inertia[k] *= k2;
				}
			}
		}
	}
	/* pelvis height: at every reference sample the lowest sphere indents
	 * the floor by MSK_TRACK_SINK (a shift low-pass filtered as the
	 * reference, so that the stance foot is on the floor throughout) */
	h = malloc(sizeof(double) * (size_t)(2 * mo->n + 1));
	q = malloc(sizeof(double) * (size_t)T->nc);
	P = malloc(sizeof(msk_pose) * (size_t)T->ms->nbody);
	if (!h || !q || !P) { free(h); free(q); free(P); return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); }
	{
		long f;
		double s = 0, s2 = 0;
		int rc;
		for (f = 0; f < mo->n; f++) {
			double lo = HUGE_VAL;
			ref_vec(T, mo->t[f], q, NULL, NULL);
			msk_kin_poses(T->ms, q, P);
			for (i = 0; i < m->nsphere; i++) {
				double x[3];
				msk_pose_apply(&P[m->sphere[i].body], m->sphere[i].loc, x);
				if (x[1] - m->sphere[i].r < lo) lo = x[1] - m->sphere[i].r;
			}
			h[f] = -MSK_TRACK_SINK - lo;
		}
		if (mo->n >= 4 && T->o.fc > 0 && (rc = msk_invdyn_lowpass(mo->t[1] - mo->t[0], T->o.fc, (int)mo->n, h, h, NULL))) {
			free(h); free(q); free(P);
			return msk_err_set(err, rc, mo->file, 0, 0, "pelvis height adjustment: low-pass filter failed");
		}
		if (msk_invdyn_spline_new((int)mo->n, mo->t, h, &T->dy)) { free(h); free(q); free(P); return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); }
		for (f = 0; f < mo->n; f++) if (mo->t[f] >= T->t0 && mo->t[f] <= T->t1) { s += h[f]; s2 += h[f] * h[f]; nfr++; }
		if (nfr) { r->ty_offset = s / nfr; r->ty_dev = sqrt(fmax(0, s2 / nfr - r->ty_offset * r->ty_offset)); }
	}
	free(h); free(q); free(P);
	return 0;
}

int msk_track_new(const msk_model *m, const msk_motion *mo, const msk_invdyn_loads *L,
                  const msk_track_opts *o, msk_track **out, msk_err *err)
{
	msk_track *T;
	msk_invdyn_res *ir = NULL;
	msk_invdyn_opts io;
	int rc, c, k, b;
	msk_model *ms0 = NULL;
	*out = NULL;
	if (!(o->umin >= 0 && o->umax <= 1 && o->umin <= o->umax))
		return msk_err_set(err, MSK_ERANGE, "", 0, 0, "excitation bounds %s..%s cannot be met: they must lie in 0..1 with the lower at most the upper",
		                   msk_num(o->umin).s, msk_num(o->umax).s);
	if (!(o->step > 0) || o->sub < 1) return msk_err_set(err, MSK_ERANGE, "", 0, 0, "step and interval must be positive");
	if (!m->nsphere) return msk_err_set(err, MSK_EUNSUP, m->source, 0, 0, "model %s has no contact spheres", m->name);
	if (m->nmus > NAMAX) return msk_err_set(err, MSK_EUNSUP, m->source, 0, 0, "more than %d muscles", NAMAX);
	if (!(T = calloc(1, sizeof *T))) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	T->m = m;
	T->o = *o;
	T->L = L;
	T->ncm = m->ncoord;
	T->nm = m->nmus;
	if ((rc = msk_invdyn_free_root(m, &ms0, err))) goto fail;
	if (ms0->ncoord != m->ncoord + 6 || mo->ncoord != ms0->ncoord) {
		rc = msk_err_set(err, MSK_EUNSUP, m->source, 0, 0, "model %s: its root joint has coordinates (the fit needs a welded root it frees itself)", m->name);
		goto fail;
	}
	T->nc = ms0->ncoord;
	if (T->nc > 64) { rc = msk_err_set(err, MSK_EUNSUP, m->source, 0, 0, "more than 58 coordinates"); goto fail; }
	T->ms = ms0;    /* for the cycle detection and the reference until the adjusted one */
	/* every free coordinate must be in the reference */
	for (c = 0; c < T->nc; c++)
		if (ms0->coord[c].indep < 0 && !ms0->coord[c].locked && mo->col[c] < 0) {
			rc = msk_err_set(err, MSK_ENOTFOUND, mo->file, 1, 0, "missing coordinate '%s' (the fit tracks every free coordinate)", ms0->coord[c].name);
			goto fail;
		}
	/* the cycle */
	if (o->t1 > o->t0) {
		msk_err e2;
		/* the weight from a whole cycle of the plates when there is one */
		T->mw0 = o->t0; T->mw1 = o->t1;
		if (L && !find_cycle(T, mo, &e2)) { T->mw0 = T->t0; T->mw1 = T->t1; }
		T->t0 = o->t0; T->t1 = o->t1;
	} else {
		if ((rc = find_cycle(T, mo, err))) goto fail;
		T->mw0 = T->t0; T->mw1 = T->t1;
	}
	if (T->t0 < mo->t[0] - 1e-9 || T->t1 > mo->t[mo->n - 1] + 1e-9) {
		rc = msk_err_set(err, MSK_ERANGE, mo->file, mo->line[mo->n - 1], 0, "the reference (%.6g..%.6g s) does not cover the cycle %.6g..%.6g s",
		                 mo->t[0], mo->t[mo->n - 1], T->t0, T->t1);
		goto fail;
	}
	if (L && (T->t0 < L->t0 - 1e-9 || T->t1 > L->t1 + 1e-9)) {
		rc = msk_err_set(err, MSK_ERANGE, L->file, L->line1, 0, "the ground reactions (%.6g..%.6g s) do not cover the cycle %.6g..%.6g s",
		                 L->t0, L->t1, T->t0, T->t1);
		goto fail;
	}
	/* the reference: filtered and splined as OpenSim's tools do */
	msk_invdyn_opts_default(&io);
	io.fc = o->fc;
	if ((rc = msk_invdyn_run(ms0, mo, NULL, &io, &ir, err))) goto fail;
	if (!(T->sp = calloc((size_t)T->nc, sizeof *T->sp)) || !(T->fc = malloc(sizeof(int) * (size_t)T->nc)) ||
	    !(T->r.free = calloc((size_t)T->nc, sizeof(int)))) { rc = msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); goto fail; }
	{
		double *y = malloc(sizeof(double) * (size_t)ir->n);
		if (!y) { rc = msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); goto fail; }
		for (c = 0; c < T->nc; c++) {
			long f;
			double lo = HUGE_VAL, hi = -HUGE_VAL;
			if (ms0->coord[c].indep >= 0 || ms0->coord[c].locked) continue;
			for (f = 0; f < mo->n; f++) {
				double v = mo->q[f * mo->ncoord + c];
				if (v < lo) lo = v;
				if (v > hi) hi = v;
			}
			if (c < T->ncm && hi - lo < 1e-9) { T->lock[c] = 1; T->lockv[c] = lo; continue; }   /* locked in the IK model */
			T->fc[T->nf++] = c;
			T->r.free[c] = 1;
			for (f = 0; f < ir->n; f++) y[f] = ir->q[f * ir->ncoord + c];
			if (msk_invdyn_spline_new((int)ir->n, ir->t, y, &T->sp[c])) { free(y); rc = msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); goto fail; }
		}
		free(y);
	}
	msk_invdyn_res_free(ir);
	ir = NULL;
	/* adjusted copy and its skeleton */
	if ((rc = msk_model_copy(m, &T->mc, err))) goto fail;
	if ((rc = adjust(T, mo, err))) goto fail;
	if ((rc = msk_invdyn_free_root(T->mc, &T->ms, err))) goto fail;
	msk_model_free(ms0);
	ms0 = NULL;
	/* the pelvis body: child of the root joint */
	T->pb = -1;
	for (b = 1; b < T->ms->nbody; b++) if (T->ms->joint[T->ms->body[b].joint].parent == 0) T->pb = b;
	if (T->pb < 0) { rc = msk_err_set(err, MSK_EUNSUP, m->source, 0, 0, "no root body"); goto fail; }
	/* the simulated model: root weld at the initial pelvis pose */
	if ((rc = msk_model_copy(T->mc, &T->mt, err))) goto fail;
	{
		double q[64], qd[64], qdd[64];
		msk_pose P[64];
		msk_sim_opts so;
		int cst;
		ref_vec(T, T->t0, q, qd, qdd);
		/* the root weld at the initial pelvis pose, the root's twist (msk_sim_root_place) */
		if (T->ms->nbody > 64) { rc = msk_err_set(err, MSK_EUNSUP, m->source, 0, 0, "more than 63 bodies"); goto fail; }
		if ((rc = msk_sim_root_place(T->mt, T->ms, q, qd, T->r.root_v0, err))) goto fail;
		msk_kin_poses(T->ms, q, P);
		memcpy(T->r.q0, q, sizeof(double) * (size_t)T->nc);
		memcpy(T->r.qd0, qd, sizeof(double) * (size_t)T->nc);
		/* COM height for the residual-moment bound */
		{
			double cm[3] = { 0, 0, 0 }, Mt = 0;
			for (b = 1; b < T->ms->nbody; b++) {
				double xc[3];
				msk_pose_apply(&P[b], T->ms->body[b].com, xc);
				for (k = 0; k < 3; k++) cm[k] += T->ms->body[b].mass * xc[k];
				Mt += T->ms->body[b].mass;
			}
			T->r.com_h = cm[1] / Mt;
			T->r.bw = Mt * -T->ms->gravity[1];
		}
		if (!(T->scene = msk_scene_new())) { rc = msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); goto fail; }
		if ((rc = msk_surr_cached(T->mc, NULL, NULL, &T->surr, &cst, err))) goto fail;
		msk_sim_opts_default(&so);
		so.step = o->step;
		so.free_pelvis = 1;
		so.rigid_tendon = 1;
		so.fast = 1;
		so.surr = T->surr;
		so.scene = T->scene;
		so.q0 = q;
		so.qd0 = qd;
		so.root_v0 = T->r.root_v0;
		if ((rc = msk_sim_new(T->mt, &so, &T->sim, err))) goto fail;
	}
	T->ssz = msk_sim_state_size(T->sim);
	if (!(T->sbuf = malloc(T->ssz))) { rc = msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); goto fail; }
	T->r.nc = T->nc;
	T->r.nm = T->nm;
	T->r.skel = T->ms;
	T->r.sim = T->mt;
	T->r.t0 = T->t0;
	T->r.t1 = T->t1;
	{
		long n;
		if (msk_step_count(T->t1 - T->t0, o->step * o->sub, 0.5, MSK_SIM_MAX_STEPS, &n) || n < 1) {
			rc = msk_err_set(err, MSK_ERANGE, "", 0, 0, "the cycle %.6g..%.6g s is shorter than a control interval", T->t0, T->t1);
			goto fail;
		}
		T->nint = n;
	}
	*out = T;
	return 0;
fail:
	msk_invdyn_res_free(ir);
	if (T->ms == ms0) T->ms = NULL;
	msk_model_free(ms0);
	msk_track_free(T);
	return rc;
}

/* one static optimisation at the current state; a0 the activations, abar
 * out (mean activations), r (reserves/residuals per free coordinate) */
typedef struct so_ws {
	double *M, *A, *b, *w, *lo, *hi, *x, *B, *lmt, *rm, *ll, *rl, *trial, *G, *GB;
} so_ws;

static int control(msk_track *T, so_ws *W, const double *q, const double *qd, const double *qdd0,
                   const double *a0, double tref, int first, double *abar, double *rr, double *tau, msk_err *err)
{
	const msk_model *m = T->mt;
	int nf = T->nf, nm = T->nm, na = nm + 2 * nf, i, j, k, rc;
	double h = T->o.step;
	msk_so_info info;
	/* B: generalised force per unit activation, free coordinates x muscles */
	memset(W->B, 0, sizeof(double) * (size_t)nf * (size_t)nm);
	msk_surr_eval_all(T->surr, q, W->lmt, W->rm, W->ll, W->rl);
	for (i = 0; i < nm; i++) {
		msk_sim_mus sm;
		msk_mtu_out o1, o0;
		int cc[MSK_SURR_MAXD], d;
		double F1;
		if (m->mus[i].placeholder) continue;
		msk_sim_muscle(T->sim, i, &sm);
		if (msk_mtu_rigid(&m->mus[i], sm.lmt, sm.vmt, 1, &o1) || msk_mtu_rigid(&m->mus[i], sm.lmt, sm.vmt, 0, &o0)) continue;
		F1 = o1.ft - o0.ft;
		if (!(F1 > 0)) continue;
		d = msk_surr_cross(T->surr, 0, i, cc);
		for (k = 0; k < d; k++) {
			int c = cc[k];
			for (j = 0; j < nf; j++) if (T->fc[j] == c) W->B[j * nm + i] += W->rm[i * MSK_SURR_MAXD + k] * F1;
		}
	}
	/* GB: acceleration per unit activation through the measured response G */
	for (j = 0; j < nf; j++)
		for (i = 0; i < nm; i++) {
			double v = 0;
			for (k = 0; k < nf; k++) v += W->G[j * nf + k] * W->B[k * nm + i];
			W->GB[j * nm + i] = v;
		}
	/* rows (accelerations): GB abar + G r - e = qdd* - qdd0 + GB atrial */
	memset(W->A, 0, sizeof(double) * (size_t)nf * (size_t)na);
	for (j = 0; j < nf; j++) {
		int c = T->fc[j];
		double qr, qdr, qddr, rhs;
		for (i = 0; i < nm; i++) W->A[j * na + i] = W->GB[j * nm + i];
		for (k = 0; k < nf; k++) W->A[j * na + nm + k] = W->G[j * nf + k];
		W->A[j * na + nm + nf + j] = -1;
		qr = ref_at(T, c, tref, &qdr, &qddr);
		rhs = qddr + T->o.kv * (qdr - qd[c]) + T->o.kp * (qr - q[c]) - qdd0[j];
		for (i = 0; i < nm; i++) rhs += W->GB[j * nm + i] * W->trial[i];
		W->b[j] = rhs;
	}
	for (i = 0; i < nm; i++) {
		const msk_muscle *mu = &m->mus[i];
		W->w[i] = 1;
		if (mu->placeholder) { W->lo[i] = W->hi[i] = 0; continue; }
		if (first) { W->lo[i] = msk_act_clip(mu, T->o.umin); W->hi[i] = T->o.umax; }
		else {
			W->lo[i] = act_mean(mu, a0[i], T->o.umin, h, T->o.sub);
			W->hi[i] = act_mean(mu, a0[i], T->o.umax, h, T->o.sub);
			if (W->hi[i] < W->lo[i]) W->hi[i] = W->lo[i];
		}
	}
	for (j = 0; j < nf; j++) {
		int c = T->fc[j], pel = c >= T->ncm, tr = pel && c >= T->ncm + 3;
		W->w[nm + j] = pel ? (tr ? T->o.w_rf : T->o.w_rm) : T->o.w_rsv;
		W->lo[nm + j] = -HUGE_VAL; W->hi[nm + j] = HUGE_VAL;
		W->w[nm + nf + j] = pel ? T->o.w_ep : T->o.w_e;
		W->lo[nm + nf + j] = -HUGE_VAL; W->hi[nm + nf + j] = HUGE_VAL;
	}
	if ((rc = msk_so_solve(1, nf, na, W->A, W->b, W->w, W->lo, W->hi, W->x, &info, err))) return rc;
	for (i = 0; i < nm; i++) abar[i] = W->x[i];
	for (j = 0; j < nf; j++) {
		rr[j] = W->x[nm + j];
		tau[j] = W->x[nm + j];
		for (i = 0; i < nm; i++) tau[j] += W->B[j * nm + i] * W->x[i];
	}
	return 0;
}

/* pelvis residuals (generalised, tilt list rot tx ty tz) as a wrench at the pelvis origin */
static int apply_residual(msk_track *T, const double *q, const double r6[6], msk_err *err)
{
	double t[3], f[3], x[3];
	msk_pose P;
	int k;
	msk_sim_root_wrench(q + T->ncm, r6, f, t);
	msk_sim_body_pose(T->sim, T->pb, &P);
	for (k = 0; k < 3; k++) x[k] = P.p[k];
	return msk_sim_add_root_wrench(T->sim, f, x, t, err);
}

static int advance(msk_track *T, const double *u, const double *rr, const double *q, double *tq, msk_err *err)
{
	int j, k, rc;
	double r6[6] = { 0, 0, 0, 0, 0, 0 };
	memset(tq, 0, sizeof(double) * (size_t)T->ncm);
	for (j = 0; j < T->nf; j++) {
		int c = T->fc[j];
		if (c >= T->ncm) r6[c - T->ncm] = rr[j];
		else tq[c] = rr[j];
	}
	msk_sim_set_excitation(T->sim, u);
	for (k = 0; k < T->o.sub; k++) {
		if ((rc = msk_sim_set_torque(T->sim, tq, err))) return rc;
		if ((rc = apply_residual(T, q, r6, err))) return rc;
		if ((rc = msk_sim_step(T->sim, err))) return rc;
	}
	return 0;
}

/* The response of the interval from the saved state (T->sbuf) with the
 * muscles' excitations a0: the mean accelerations qdd0[nf] of the free
 * coordinates, and G[nf nf], their change per unit generalised force held
 * on each free coordinate (finite differences through the simulation, so
 * that the contact's response is in it).  Leaves the saved state restored. */
#define TRACK_PERT 2.0  /* N m or N */
static int measure(msk_track *T, so_ws *W, const double *q, const double *qd, const double *a0,
                   double *rr, double *tq, double *q1, double *qd1, double *qdd0, msk_err *err)
{
	int nf = T->nf, j, k, rc;
	double Tint = T->o.step * T->o.sub;
	for (k = -1; k < nf; k++) {
		memset(rr, 0, sizeof(double) * (size_t)nf);
		if (k >= 0) rr[k] = TRACK_PERT;
		if ((rc = advance(T, a0, rr, q, tq, err))) return rc;
		sim_state(T, q1, qd1);
		for (j = 0; j < nf; j++) {
			double acc = (qd1[T->fc[j]] - qd[T->fc[j]]) / Tint;
			if (k < 0) qdd0[j] = acc;
			else W->G[j * nf + k] = (acc - qdd0[j]) / TRACK_PERT;
		}
		if ((rc = msk_sim_state_restore(T->sim, T->sbuf, T->ssz, err))) return rc;
	}
	memset(rr, 0, sizeof(double) * (size_t)nf);
	return 0;
}

int msk_track_run(msk_track *T, msk_err *err)
{
	int nc = T->nc, nm = T->nm, nf = T->nf, na = nm + 2 * nf, rc = 0, i, j, k, it;
	so_ws W;
	double *q = NULL, *qd = NULL, *q1 = NULL, *qd1 = NULL, *qdd0 = NULL, *a0 = NULL, *abar = NULL, *u = NULL, *rr = NULL, *tau = NULL, *tq = NULL, *qr = NULL;
	double h = T->o.step, Tint = h * T->o.sub, tstart = msk_wall_s();
	long n;
	msk_track_res *R = &T->r;
	memset(&W, 0, sizeof W);
#define ALLOC(p, n) if (!((p) = calloc((size_t)(n) + 1, sizeof(double)))) goto nomem
	ALLOC(W.M, nc * nc); ALLOC(W.A, nf * na); ALLOC(W.b, nf); ALLOC(W.w, na); ALLOC(W.lo, na); ALLOC(W.hi, na);
	ALLOC(W.x, na); ALLOC(W.B, nf * nm); ALLOC(W.lmt, nm); ALLOC(W.rm, nm * MSK_SURR_MAXD);
	ALLOC(W.ll, T->mt->nlig); ALLOC(W.rl, T->mt->nlig * MSK_SURR_MAXD); ALLOC(W.trial, nm);
	ALLOC(W.G, nf * nf); ALLOC(W.GB, nf * nm);
	ALLOC(q, nc); ALLOC(qd, nc); ALLOC(q1, nc); ALLOC(qd1, nc); ALLOC(qdd0, nf); ALLOC(a0, nm); ALLOC(abar, nm);
	ALLOC(u, nm); ALLOC(rr, nf); ALLOC(tau, nf); ALLOC(tq, T->ncm); ALLOC(qr, nc);
	R->nfr = 0;
	/* initial activations: two passes of the optimisation without activation dynamics */
	for (i = 0; i < nm; i++) u[i] = 0.05;
	if ((rc = msk_sim_start(T->sim, u, err))) goto out;
	if ((rc = msk_sim_state_save(T->sim, T->sbuf, T->ssz, err))) goto out;
	for (it = 0; it < 3; it++) {
		sim_state(T, q, qd);
		for (i = 0; i < nm; i++) { msk_sim_mus sm; msk_sim_muscle(T->sim, i, &sm); a0[i] = sm.a; W.trial[i] = sm.a; }
		if ((rc = measure(T, &W, q, qd, a0, rr, tq, q1, qd1, qdd0, err))) goto out;
		if ((rc = control(T, &W, q, qd, qdd0, a0, T->t0, 1, abar, rr, tau, err))) goto out;
		for (i = 0; i < nm; i++) u[i] = T->mt->mus[i].placeholder ? 0 : abar[i];
		if ((rc = msk_sim_start(T->sim, u, err))) goto out;
		if ((rc = msk_sim_state_save(T->sim, T->sbuf, T->ssz, err))) goto out;
	}
	for (i = 0; i < nm && i < 512; i++) R->u0[i] = u[i];
	for (n = 0; n <= T->nint; n++) {
		double t = T->t0 + n * Tint, g[6];
		sim_state(T, q, qd);
		for (i = 0; i < nm; i++) { msk_sim_mus sm; msk_sim_muscle(T->sim, i, &sm); a0[i] = sm.a; }
		if (n < T->nint) {
			if ((rc = msk_sim_state_save(T->sim, T->sbuf, T->ssz, err))) goto out;
			for (i = 0; i < nm; i++) W.trial[i] = T->mt->mus[i].placeholder ? 0 : act_mean(&T->mt->mus[i], a0[i], a0[i], h, T->o.sub);
			if ((rc = measure(T, &W, q, qd, a0, rr, tq, q1, qd1, qdd0, err))) goto out;
			if ((rc = control(T, &W, q, qd, qdd0, a0, t + 0.5 * Tint, 0, abar, rr, tau, err))) goto out;
			for (i = 0; i < nm; i++) {
				const msk_muscle *mu = &T->mt->mus[i];
				u[i] = mu->placeholder ? 0 : act_invert(mu, a0[i], abar[i], h, T->o.sub, T->o.umin, T->o.umax);
			}
		}
		/* record the frame: the state at t and the controls of the interval from t */
		if (R->nfr >= T->cap && grow(T)) goto nomem;
		k = R->nfr;
		R->t[k] = t;
		memcpy(R->q + (size_t)k * nc, q, sizeof(double) * (size_t)nc);
		ref_vec(T, t, qr, NULL, NULL);
		memcpy(R->qref + (size_t)k * nc, qr, sizeof(double) * (size_t)nc);
		for (i = 0; i < nm; i++) {
			msk_sim_mus sm;
			msk_sim_muscle(T->sim, i, &sm);
			R->u[(size_t)k * nm + i] = u[i];
			R->a[(size_t)k * nm + i] = sm.a;
			R->f[(size_t)k * nm + i] = sm.ft;
		}
		{
			double F[3], P[3], Tz;
			msk_sim_grf(T->sim, 'r', F, P, &Tz);
			for (j = 0; j < 3; j++) R->grf[6 * k + j] = F[j];
			msk_sim_grf(T->sim, 'l', F, P, &Tz);
			for (j = 0; j < 3; j++) R->grf[6 * k + 3 + j] = F[j];
		}
		plates(T, t, q, g);
		memcpy(R->grf_ref + 6 * k, g, sizeof g);
		memset(R->res + 6 * k, 0, 6 * sizeof(double));
		memset(R->rsv + (size_t)k * nc, 0, sizeof(double) * (size_t)nc);
		memset(R->tau + (size_t)k * nc, 0, sizeof(double) * (size_t)nc);
		for (j = 0; j < nf; j++) {
			int c = T->fc[j];
			if (c >= T->ncm) R->res[6 * k + c - T->ncm] = rr[j];
			else { R->rsv[(size_t)k * nc + c] = rr[j]; R->tau[(size_t)k * nc + c] = tau[j]; }
		}
		R->nfr++;
		if (T->o.progress) T->o.progress(T->o.ctx, n * Tint, T->t1 - T->t0);
		if (n == T->nint) break;
		if ((rc = advance(T, u, rr, q, tq, err))) goto out;
		if (T->o.maxtime > 0 && msk_wall_s() - tstart > T->o.maxtime) {
			rc = msk_err_set(err, MSK_ECONVERGE, "", 0, 0, "wall-time limit %g s reached at %.4g s of the cycle", T->o.maxtime, t + Tint - T->t0);
			break;
		}
	}
out:
	R->seconds = msk_wall_s() - tstart;
	if (R->nfr > 0) {
		/* summary */
		int f, nfr = R->nfr, c;
		double worst = 0, sx[3] = { 0, 0, 0 }, fm2 = 0, mm2 = 0, fpk = 0, mpk = 0, ext = 0;
		long ng = 0;
		for (c = 0; c < nc && c < 64; c++) {
			double s = 0;
			for (f = 0; f < nfr; f++) { double d = R->q[(size_t)f * nc + c] - R->qref[(size_t)f * nc + c]; s += d * d; }
			R->rmse[c] = sqrt(s / nfr);
			if (R->free[c] && c < T->ncm && R->rmse[c] > worst) worst = R->rmse[c];
		}
		for (f = 0; f < nfr; f++) {
			const double *g = R->grf + 6 * f, *gr = R->grf_ref + 6 * f, *rs = R->res + 6 * f;
			double fmag = sqrt(rs[3] * rs[3] + rs[4] * rs[4] + rs[5] * rs[5]);
			double mmag = sqrt(rs[0] * rs[0] + rs[1] * rs[1] + rs[2] * rs[2]);
			fm2 += fmag * fmag; mm2 += mmag * mmag;
			if (fmag > fpk) fpk = fmag;
			if (mmag > mpk) mpk = mmag;
			if (isfinite(gr[0])) {
				double e[3];
				for (j = 0; j < 3; j++) { e[j] = (g[j] + g[3 + j]) - (gr[j] + gr[3 + j]); sx[j] += e[j] * e[j]; }
				{
					double fr = sqrt(gr[0] * gr[0] + gr[1] * gr[1] + gr[2] * gr[2]), fl = sqrt(gr[3] * gr[3] + gr[4] * gr[4] + gr[5] * gr[5]);
					double tot[3] = { gr[0] + gr[3], gr[1] + gr[4], gr[2] + gr[5] }, ft = msk_v3_norm(tot);
					(void)fr; (void)fl;
					if (ft > ext) ext = ft;
				}
				ng++;
			}
		}
		for (j = 0; j < 3; j++) R->grf_rmse[j] = ng ? 100 * sqrt(sx[j] / ng) / R->bw : NAN;
		R->fext = ext;
		R->res_f_rms = sqrt(fm2 / nfr); R->res_f_peak = fpk;
		R->res_m_rms = sqrt(mm2 / nfr); R->res_m_peak = mpk;
		R->rsv_ratio = 0; R->rsv_worst = -1;
		for (c = 0; c < T->ncm; c++) {
			double pr = 0, pt = 0;
			if (!R->free[c]) continue;
			for (f = 0; f < nfr; f++) {
				double a = fabs(R->rsv[(size_t)f * nc + c]), b = fabs(R->tau[(size_t)f * nc + c]);
				if (a > pr) pr = a;
				if (b > pt) pt = b;
			}
			if (pt > 0 && pr / pt > R->rsv_ratio) { R->rsv_ratio = pr / pt; R->rsv_worst = c; }
		}
		if (!rc && worst > T->o.accept)
			rc = msk_err_set(err, MSK_ECONVERGE, "", 0, 0, "the tracking did not converge: largest joint-angle RMSE %.3g deg above %.3g deg (%s)",
			                 worst / MSK_RAD_PER_DEG, T->o.accept / MSK_RAD_PER_DEG, "the best table is written");
	}
	goto done;
nomem:
	rc = msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
done:
	free(W.M); free(W.A); free(W.b); free(W.w); free(W.lo); free(W.hi); free(W.x); free(W.B); free(W.lmt); free(W.rm);
	free(W.ll); free(W.rl); free(W.trial); free(W.G); free(W.GB);
	free(q); free(qd); free(q1); free(qd1); free(qdd0); free(a0); free(abar); free(u); free(rr); free(tau); free(tq); free(qr);
	return rc;
#undef ALLOC
}
