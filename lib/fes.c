/* SPDX-License-Identifier: BSD-2-Clause */
/* fes.c -- pulse trains, gait-cycle profiles, muscle recruitment, and the
 * LCM excitation publisher (msk_fes.h; equations in man/fesgen.1). */
#include "msk.h"
#include "msk_fes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lcm/lcm.h>
#include "msk_excitation_t.h"

/* ---------------------------------------------------------------- trains */

void msk_train_defaults(msk_train *tr)
{
	tr->period = 2;
	tr->duty = 0.5;
	tr->amp = 1;
	tr->delay = 0;
	tr->rise = tr->fall = 0;
}

int msk_train_check(const msk_train *tr, msk_err *err)
{
	if (!(tr->period > 0) || !isfinite(tr->period))
		return msk_err_set(err, MSK_ERANGE, NULL, 0, 0, "period must be positive, found %s s", msk_num(tr->period).s);
	if (!(tr->duty > 0 && tr->duty <= 1))
		return msk_err_set(err, MSK_ERANGE, NULL, 0, 0, "duty (pulse width) must be in (0, 1], found %s", msk_num(tr->duty).s);
	if (!(tr->amp >= 0 && tr->amp <= 1))
		return msk_err_set(err, MSK_ERANGE, NULL, 0, 0, "amplitude must be in [0, 1], found %s", msk_num(tr->amp).s);
	if (!(tr->delay >= 0) || !isfinite(tr->delay))
		return msk_err_set(err, MSK_ERANGE, NULL, 0, 0, "delay must be >= 0, found %s s", msk_num(tr->delay).s);
	if (!(tr->rise >= 0) || !(tr->fall >= 0) || !isfinite(tr->rise) || !isfinite(tr->fall))
		return msk_err_set(err, MSK_ERANGE, NULL, 0, 0, "ramp times must be >= 0, found %s, %s s", msk_num(tr->rise).s, msk_num(tr->fall).s);
	if (tr->rise + tr->fall > tr->duty * tr->period * (1 + 1e-12))
		return msk_err_set(err, MSK_ERANGE, NULL, 0, 0,
		                   "rise + fall (%s s) longer than the pulse (%s s = duty x period)",
		                   msk_num(tr->rise + tr->fall).s, msk_num(tr->duty * tr->period).s);
	return 0;
}

double msk_train_eval(const msk_train *tr, double t)
{
	double P = tr->period, W = tr->duty * P, eps = 1e-9 * P, tau, e;
	if (t < tr->delay - eps) return 0;
	tau = fmod(t - tr->delay, P);
	if (tau < 0) tau += P;
	if (P - tau < eps || tau < eps) tau = 0;     /* sample times k*dt that miss a period edge by rounding */
	if (fabs(tau - W) < eps) tau = W;
	if (tau >= W) return 0;
	if (tau < tr->rise) e = tau / tr->rise;
	else if (tau > W - tr->fall) e = (W - tau) / tr->fall;
	else e = 1;
	return tr->amp * e;
}

/* integral of the train from its start to t (0 before the delay): whole
 * periods times the area of one pulse, plus the part of the current one */
static double train_int(const msk_train *tr, double t)
{
	double P = tr->period, W = tr->duty * P, r = tr->rise, f = tr->fall;
	double one = W - 0.5 * (r + f), n, tau, a;
	if (t <= tr->delay) return 0;
	n = floor((t - tr->delay) / P);
	tau = t - tr->delay - n * P;
	if (tau < 0) tau = 0;
	if (tau > P) tau = P;
	if (tau < r) a = 0.5 * tau * tau / r;
	else if (tau <= W - f) a = 0.5 * r + (tau - r);
	else if (tau < W) a = one - 0.5 * (W - tau) * (W - tau) / f;
	else a = one;
	return tr->amp * (n * one + a);
}

double msk_train_mean(const msk_train *tr, double t0, double t1)
{
	if (!(t1 > t0)) return msk_train_eval(tr, t0);
	return (train_int(tr, t1) - train_int(tr, t0)) / (t1 - t0);
}

/* -------------------------------------------------------------- profiles */

void msk_profile_free(msk_profile *p)
{
	if (!p) return;
	free(p->cycle);
	free(p->name);
	free(p->v);
	free(p);
}

int msk_profile_read(const char *path, msk_profile **out, msk_err *err)
{
	msk_tab *t = NULL;
	msk_profile *p = NULL;
	int rc, kc, j, m;
	long r;
	static const char suf[] = ".excitation";
	size_t ls = sizeof suf - 1;

	*out = NULL;
	if ((rc = msk_tab_read(path, &t, err))) return rc;
	if ((rc = msk_tab_need(t, "cycle", &kc, err))) goto fail;
	if (!(p = calloc(1, sizeof *p))) { rc = MSK_ENOMEM; goto fail; }
	snprintf(p->file, sizeof p->file, "%s", t->file);
	if (t->nrow < 2) {
		rc = msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, 0, "a profile needs at least 2 rows (0 and 100 %%)");
		goto fail;
	}
	for (j = 0; j < t->ncol; j++) {
		size_t l = strlen(t->name[j]);
		if (l > ls && !strcmp(t->name[j] + l - ls, suf)) p->nm++;
	}
	if (!p->nm) {
		rc = msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, 0, "no '<muscle>.excitation' column");
		goto fail;
	}
	p->npt = (int)t->nrow;
	p->cycle = malloc(sizeof(double) * (size_t)p->npt);
	p->name = calloc((size_t)p->nm, sizeof *p->name);
	p->v = malloc(sizeof(double) * (size_t)p->npt * (size_t)p->nm);
	if (!p->cycle || !p->name || !p->v) { rc = MSK_ENOMEM; goto fail; }
	for (r = 0; r < t->nrow; r++) {
		double c;
		if ((rc = msk_tab_num(t, r, kc, 0, &c, err))) goto fail;
		if ((r == 0 && c != 0) || (r == t->nrow - 1 && c != 100) || (r > 0 && !(c > p->cycle[r - 1]))) {
			rc = msk_err_set(err, MSK_ERANGE, t->file, t->line[r], kc + 1,
			                 "column 'cycle': must increase strictly from 0 to 100 %%, found %s", msk_num(c).s);
			goto fail;
		}
		p->cycle[r] = c;
	}
	for (j = 0, m = 0; j < t->ncol; j++) {
		size_t l = strlen(t->name[j]);
		if (!(l > ls && !strcmp(t->name[j] + l - ls, suf))) continue;
		if (l - ls >= MSK_NAME) {
			rc = msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, j + 1, "column name '%s' too long", t->name[j]);
			goto fail;
		}
		memcpy(p->name[m], t->name[j], l - ls);
		p->name[m][l - ls] = 0;
		for (r = 0; r < t->nrow; r++) {
			double v;
			if ((rc = msk_tab_num(t, r, j, 0, &v, err))) goto fail;
			if (!(v >= 0 && v <= 1)) {
				rc = msk_err_set(err, MSK_ERANGE, t->file, t->line[r], j + 1,
				                 "column '%s': excitation must be in [0, 1], found %s", t->name[j], msk_num(v).s);
				goto fail;
			}
			p->v[(size_t)m * p->npt + r] = v;
		}
		m++;
	}
	msk_tab_free(t);
	*out = p;
	return 0;
fail:
	msk_tab_free(t);
	msk_profile_free(p);
	return rc;
}

int msk_profile_col(const msk_profile *p, const char *muscle)
{
	int i;
	for (i = 0; i < p->nm; i++) if (!strcmp(p->name[i], muscle)) return i;
	return -1;
}

static double wrap100(double x)
{
	x = fmod(x, 100);
	if (x < 0) x += 100;
	return x;
}

/* index i with cycle[i] <= x < cycle[i+1], x in [0, 100) */
static int seg(const msk_profile *p, double x)
{
	int lo = 0, hi = p->npt - 1;
	while (hi - lo > 1) {
		int mid = (lo + hi) / 2;
		if (p->cycle[mid] <= x) lo = mid; else hi = mid;
	}
	return lo;
}

double msk_profile_eval(const msk_profile *p, int m, double phase)
{
	const double *v = p->v + (size_t)m * p->npt;
	double x = wrap100(phase), w;
	int i = seg(p, x);
	w = (x - p->cycle[i]) / (p->cycle[i + 1] - p->cycle[i]);
	return v[i] + w * (v[i + 1] - v[i]);
}

double msk_profile_eval_mod(const msk_profile *p, int m, double phase,
                            double scale, double delay, double widen)
{
	double hi = phase - delay, lo = hi - (widen > 0 ? widen : 0), e, x;
	const double *v = p->v + (size_t)m * p->npt;
	e = msk_profile_eval(p, m, hi);
	if (widen > 0) {
		/* piecewise linear: the maximum over [lo, hi] is at an end or a knot */
		double a, k0;
		int i, turns;
		if (widen >= 100) {
			for (i = 0; i < p->npt; i++) if (v[i] > e) e = v[i];
		} else {
			double ev = msk_profile_eval(p, m, lo);
			if (ev > e) e = ev;
			/* knots inside (lo, hi), walking whole cycles */
			k0 = floor(lo / 100) * 100;
			for (turns = 0; turns < 2; turns++)
				for (i = 0; i < p->npt; i++) {
					a = k0 + 100 * turns + p->cycle[i];
					if (a > lo && a < hi && v[i] > e) e = v[i];
				}
		}
	}
	x = scale * e;
	if (x < 0) x = 0;
	if (x > 1) x = 1;
	return x;
}

/* ----------------------------------------------------------- recruitment */

static double clip01(double x) { return x < 0 ? 0 : x > 1 ? 1 : x; }
static double sigm(double x) { x = clip01(x); return x * x * (3 - 2 * x); }

double msk_recruit(int type, int apportion, double s, double u_rec, double u,
                   double *slow, double *fast)
{
	double x, rs, rf;
	if (!(s >= 0 && s <= 1) || !(u_rec > 0 && u_rec <= 1) || isnan(u)) {
		if (slow) *slow = NAN;
		if (fast) *fast = NAN;
		return NAN;
	}
	x = clip01(u / u_rec);
	if (type == MSK_RECRUIT_FES) {
		double r = sigm(x);
		rs = s * r;
		rf = (1 - s) * r;
	} else if (apportion == MSK_APPORTION_EQUAL) {
		rs = s * clip01(2 * x);
		rf = (1 - s) * clip01(2 * x - 1);
	} else {
		rs = x < s ? x : s;
		rf = x > s ? x - s : 0;
	}
	if (slow) *slow = rs;
	if (fast) *fast = rf;
	return rs + rf;
}

double msk_fes_af(double f, double f05)
{
	const double af = 0.56, nf = 2.1;
	if (!(f > 0) || !(f05 > 0)) return 0;
	return 1 - exp(-pow(f / f05 / (af * nf), nf));
}

void msk_stim_defaults(msk_stim *s)
{
	s->freq = 30;
	s->pw = 300e-6;
	s->amp = 0;
	s->q_th = 3e-6;
	s->q_sat = 30e-6;
	s->f05_slow = 8.5;
	s->f05_fast = 17;
}

int msk_stim_check(const msk_stim *s, msk_err *err)
{
	if (!(s->freq > 0) || !isfinite(s->freq))
		return msk_err_set(err, MSK_ERANGE, NULL, 0, 0, "stimulation frequency must be positive, found %s Hz", msk_num(s->freq).s);
	if (!(s->pw > 0) || !isfinite(s->pw))
		return msk_err_set(err, MSK_ERANGE, NULL, 0, 0, "pulse width must be positive, found %s us", msk_num(s->pw * 1e6).s);
	if (!(s->amp >= 0) || !isfinite(s->amp))
		return msk_err_set(err, MSK_ERANGE, NULL, 0, 0, "current must be >= 0, found %s mA", msk_num(s->amp * 1e3).s);
	if (!(s->q_th >= 0) || !(s->q_sat > s->q_th) || !isfinite(s->q_sat))
		return msk_err_set(err, MSK_ERANGE, NULL, 0, 0, "need 0 <= threshold charge < saturation charge, found %s, %s uC",
		                   msk_num(s->q_th * 1e6).s, msk_num(s->q_sat * 1e6).s);
	if (!(s->f05_slow > 0) || !(s->f05_fast > 0) || !isfinite(s->f05_slow) || !isfinite(s->f05_fast))
		return msk_err_set(err, MSK_ERANGE, NULL, 0, 0, "f0.5 frequencies must be positive, found %s, %s Hz",
		                   msk_num(s->f05_slow).s, msk_num(s->f05_fast).s);
	return 0;
}

double msk_stim_excitation(const msk_stim *st, double s, double env, double *slow, double *fast)
{
	double q = clip01(env) * st->amp * st->pw;
	double r = sigm((q - st->q_th) / (st->q_sat - st->q_th));
	double rs = s * r * msk_fes_af(st->freq, st->f05_slow);
	double rf = (1 - s) * r * msk_fes_af(st->freq, st->f05_fast);
	if (slow) *slow = rs;
	if (fast) *fast = rf;
	return rs + rf;
}

/* ----------------------------------------------------------------- names */

static int add_idx(const msk_model *m, int i, int *idx, int *n)
{
	int k;
	if (m->mus[i].placeholder) return 0;
	for (k = 0; k < *n; k++) if (idx[k] == i) return 0;
	idx[(*n)++] = i;
	return 1;
}

static int resolve1(const msk_model *m, const char *name, int *idx, int *n)
{
	int i, g, added = 0;
	if ((i = msk_model_muscle(m, name)) >= 0) return add_idx(m, i, idx, n);
	if ((g = msk_model_group(m, name)) >= 0) {
		for (i = 0; i < m->group[g].n; i++) added += add_idx(m, m->group[g].mus[i], idx, n);
		return added;
	}
	return MSK_ENOTFOUND;
}

int msk_fes_resolve(const msk_model *m, const char *name, int *idx, int *n)
{
	char buf[MSK_NAME + 3];
	int rc = resolve1(m, name, idx, n);
	if (rc != MSK_ENOTFOUND) return rc;
	if (strlen(name) >= MSK_NAME) return MSK_ENOTFOUND;
	snprintf(buf, sizeof buf, "%s_r", name);
	return resolve1(m, buf, idx, n);
}

/* ------------------------------------------------------------------- LCM */

struct msk_exc_pub {
	lcm_t *lcm;
	char channel[128];
};

msk_exc_pub *msk_exc_pub_new(const char *url, const char *channel)
{
	msk_exc_pub *p = calloc(1, sizeof *p);
	if (!p) return NULL;
	if (!(p->lcm = lcm_create(url))) { free(p); return NULL; }
	snprintf(p->channel, sizeof p->channel, "%s", channel ? channel : MSK_EXCITATION_CHANNEL);
	return p;
}

int msk_exc_pub_send(msk_exc_pub *p, double t, int n, const char *const *names, const double *u)
{
	msk_excitation_t msg;
	struct timespec ts;
	clock_gettime(CLOCK_REALTIME, &ts);
	msg.utime = (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
	msg.t = t;
	msg.n = n;
	msg.name = (char **)names;
	msg.u = (double *)u;
	return msk_excitation_t_publish(p->lcm, p->channel, &msg) == 0 ? 0 : MSK_EIO;
}

void msk_exc_pub_free(msk_exc_pub *p)
{
	if (!p) return;
	lcm_destroy(p->lcm);
	free(p);
}
