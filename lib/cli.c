/* SPDX-License-Identifier: BSD-2-Clause */
/* cli.c -- parsing helpers for the options the tools share (-p posture,
 * -r range), so that every tool reads them the same way. */
#include "msk.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>


int msk_cli_pose_ex(const msk_model *m, const char *spec, double *q, int flags, int opt,
                    msk_msgs *warn, msk_err *err)
{
	char *dup = strdup(spec ? spec : ""), *save = NULL, *t;
	int rc = 0;
	if (!dup) return MSK_ENOMEM;
	for (t = strtok_r(dup, ",", &save); t && !rc; t = strtok_r(NULL, ",", &save)) {
		char *eq = strchr(t, '='), *end;
		int c;
		double v, u;
		const msk_coord *cc;
		if (!eq) { rc = msk_err_set(err, MSK_EPARSE, "", 0, 0, "-%c: expected COORD=VALUE, found '%s'", opt, t); break; }
		*eq = 0;
		if ((c = msk_model_coord(m, t)) < 0) {
			rc = msk_err_set(err, MSK_ENOTFOUND, "", 0, 0, "-%c: unknown coordinate '%s' in model %s", opt, t, m->name);
			break;
		}
		cc = &m->coord[c];
		v = strtod(eq + 1, &end);
		if (*end || end == eq + 1 || !isfinite(v)) {
			rc = msk_err_set(err, MSK_EPARSE, "", 0, 0, "-%c: bad number '%s' for %s", opt, eq + 1, t);
			break;
		}
		if (cc->indep >= 0) {
			rc = msk_err_set(err, MSK_EINVAL, "", 0, 0, "-%c: %s is not a free coordinate (it follows %s)", opt, t,
			                 m->coord[cc->indep].name);
			break;
		}
		if ((flags & (MSK_CLI_STRICT | MSK_CLI_SPEED)) && cc->locked) {
			rc = msk_err_set(err, MSK_EINVAL, "", 0, 0, "-%c: %s is not a free coordinate", opt, t);
			break;
		}
		u = cc->type == MSK_COORD_ROT ? MSK_RAD_PER_DEG : 1;
		v *= u;
		if (!(flags & MSK_CLI_SPEED) && (v < cc->lo - 1e-9 || v > cc->hi + 1e-9)) {
			if (flags & MSK_CLI_STRICT) {
				rc = msk_err_set(err, MSK_ERANGE, "", 0, 0, "-%c: %s=%s is outside the coordinate's range %g..%g",
				                 opt, t, eq + 1, cc->lo / u, cc->hi / u);
				break;
			}
			msk_msgs_add(warn, "-%c %s=%s is outside the coordinate's range", opt, t, eq + 1);
		}
		q[c] = v;
	}
	free(dup);
	return rc;
}

int msk_cli_pose(const msk_model *m, const char *spec, double *q, msk_msgs *warn, msk_err *err)
{
	return msk_cli_pose_ex(m, spec, q, 0, 'p', warn, err);
}

int msk_cli_range(const char *s, double *lo, double *hi, double *st)
{
	char *e1, *e2, *e3;
	*lo = strtod(s, &e1);
	if (e1 == s || *e1 != ':') return MSK_EPARSE;
	*hi = strtod(e1 + 1, &e2);
	if (e2 == e1 + 1) return MSK_EPARSE;
	*st = 1;
	if (*e2 == ':') {
		*st = strtod(e2 + 1, &e3);
		if (e3 == e2 + 1 || *e3) return MSK_EPARSE;
	} else if (*e2) return MSK_EPARSE;
	if (!isfinite(*lo) || !isfinite(*hi) || !isfinite(*st)) return MSK_EPARSE;
	return 0;
}

int msk_cli_grid(const msk_coord *c, const char *spec, double *lo, double *step, int *nk,
                 msk_msgs *warn, msk_err *err)
{
	double u = c->type == MSK_COORD_ROT ? MSK_RAD_PER_DEG : 1, hi;
	if (spec) {
		if (msk_cli_range(spec, lo, &hi, step))
			return msk_err_set(err, MSK_EPARSE, "", 0, 0, "-r: expected LO:HI[:STEP], found '%s'", spec);
	} else {
		*lo = c->lo / u;
		hi = c->hi / u;
		*step = c->type == MSK_COORD_ROT ? 1 : 0.001;
	}
	if (!(*step > 0) || hi < *lo)
		return msk_err_set(err, MSK_ERANGE, "", 0, 0, "-r %s: empty range (need LO <= HI and STEP > 0)", spec ? spec : "");
	if (!isfinite(c->lo) || !isfinite(c->hi))
		return msk_err_set(err, MSK_EINVAL, "", 0, 0, "coordinate %s has no finite range", c->name);
	/* ranges are stored in radians rounded by their source (2.0944 for 120 deg) */
	if (*lo * u < c->lo - 1e-4 * u || hi * u > c->hi + 1e-4 * u) {
		double nlo = fmax(*lo, c->lo / u), nhi = fmin(hi, c->hi / u);
		if (nlo > nhi)
			return msk_err_set(err, MSK_EINVAL, "", 0, 0, "range %g:%g is outside %s's limits %g:%g: nothing left of the range after clipping",
			                   *lo, hi, c->name, c->lo / u, c->hi / u);
		msk_msgs_add(warn, "range %g:%g is outside %s's limits %g:%g; clipped to %g:%g",
		             *lo, hi, c->name, c->lo / u, c->hi / u, nlo, nhi);
		*lo = *lo + ceil((nlo - *lo) / *step - 1e-9) * *step;   /* keep the grid */
		hi = nhi;
		if (*lo > hi + 1e-9 * *step)
			return msk_err_set(err, MSK_EINVAL, "", 0, 0, "no grid point of the range lies within %s's limits: nothing left of the range after clipping",
			                   c->name);
	}
	{
		long n;
		if (msk_step_count(hi - *lo, *step, 1e-9, MSK_CLI_MAXGRID - 1, &n))
			return msk_err_set(err, MSK_ERANGE, "", 0, 0, "-r %s: more than %d grid points", spec ? spec : "", MSK_CLI_MAXGRID);
		*nk = (int)n + 1;
	}
	return 0;
}

int msk_cli_num(const char *s, double lo, double hi, double *v)
{
	char *e;
	double x;
	errno = 0;
	x = strtod(s, &e);
	if (e == s || *e || errno == ERANGE || !isfinite(x)) return MSK_EPARSE;
	*v = x;
	return x >= lo && x <= hi ? 0 : MSK_ERANGE;
}

int msk_cli_stdout_status(void)
{
	return (fflush(stdout) != 0 || ferror(stdout) || fclose(stdout) != 0) ? 1 : 0;
}

/* ---- msk-state lines ---- */
static char *join(char *old, const char *add, char sep)
{
	size_t a = old ? strlen(old) : 0, b = strlen(add);
	char *p = realloc(old, a + b + 2);
	if (!p) { free(old); return NULL; }
	if (a) p[a++] = sep;
	memcpy(p + a, add, b + 1);
	return p;
}

void msk_cli_state_free(msk_cli_state *st)
{
	if (!st) return;
	free(st->pose); free(st->speeds); free(st->lock);
	free(st->model); free(st->scene);
	memset(st, 0, sizeof *st);
}

int msk_cli_state_read(const char *file, const char *const *c, int n, msk_cli_state *st, msk_err *err)
{
	int i;
	size_t L = strlen(MSK_CLI_STATE);
	memset(st, 0, sizeof *st);
	for (i = 0; i < n; i++) {
		char *dup, *save = NULL, *t, *v;
		if (!c[i] || strncmp(c[i], MSK_CLI_STATE, L)) continue;
		if (!(dup = strdup(c[i] + L))) { msk_cli_state_free(st); return MSK_ENOMEM; }
		for (t = strtok_r(dup, " \t", &save); t; t = strtok_r(NULL, " \t", &save)) {
			char **dst = NULL, sep = ',';
			/* flags without a value: -F free pelvis, -f fast mode, -T rigid tendons */
			if (strlen(t) == 2 && t[0] == '-' && strchr("FfT", t[1])) {
				if (t[1] == 'F') st->free_pelvis = 1;
				else if (t[1] == 'f') st->fast = 1;
				else st->rigid = 1;
				continue;
			}
			if (strlen(t) != 2 || t[0] != '-' || !strchr("kdpwKmG", t[1]) || !(v = strtok_r(NULL, " \t", &save))) {
				msk_err_set(err, MSK_EPARSE, file, 0, 0, "'## %s' line: expected -k STEP, -d DT, -p C=V,.., -w C=V,.., -K C,.., -m MODEL, -G SCENE, -F, -f or -T, found '%s'",
				            MSK_CLI_STATE, t);
				free(dup); msk_cli_state_free(st);
				return MSK_EPARSE;
			}
			switch (t[1]) {
			case 'k': case 'd': {
				char *e;
				double h = strtod(v, &e);
				if (e == v || *e || !isfinite(h) || !(h > 0) || (t[1] == 'k' && h > 0.1) || h > 1e6) {
					msk_err_set(err, MSK_EPARSE, file, 0, 0, "'## %s' line: -%c: %s must be in (0, %g] s, found '%s'", MSK_CLI_STATE,
					            t[1], t[1] == 'k' ? "step" : "interval", t[1] == 'k' ? 0.1 : 1e6, v);
					free(dup); msk_cli_state_free(st);
					return MSK_EPARSE;
				}
				if (t[1] == 'k') st->step = h;
				else st->dt = h;
				continue;
			}
			case 'p': dst = &st->pose; break;
			case 'w': dst = &st->speeds; break;
			case 'm': case 'G':
				/* one value: a later line replaces it */
				dst = t[1] == 'm' ? &st->model : &st->scene;
				free(*dst);
				if (!(*dst = strdup(v))) { free(dup); msk_cli_state_free(st); return MSK_ENOMEM; }
				continue;
			default: dst = &st->lock; break;
			}
			if (!(*dst = join(*dst, v, sep))) { free(dup); msk_cli_state_free(st); return MSK_ENOMEM; }
		}
		free(dup);
	}
	return 0;
}
