/* motion.c -- a kinematics table (msk or OpenSim 3/4 columns) mapped onto a
 * model's coordinates, speeds and activations: msk_motion.h. */
#include "msk.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DEG (3.14159265358979323846 / 180)

void msk_motion_free(msk_motion *mo)
{
	if (!mo) return;
	free(mo->t); free(mo->q); free(mo->qd); free(mo->act);
	free(mo->col); free(mo->scol); free(mo->acol); free(mo->line);
	free(mo);
}

/* "/jointset/<joint>/<coord>/<what>" or "/forceset/<muscle>/<what>": the
 * element name (copied to el) and the last part; 0 when not a path */
static int state_path(const char *s, const char *set, char *el, size_t n, const char **what)
{
	size_t k = strlen(set);
	const char *p, *e;
	if (strncmp(s, set, k) != 0) return 0;
	p = s + k;
	e = strrchr(p, '/');
	if (!e || e == p) return 0;
	*what = e + 1;
	/* the element is the part just before the last '/' */
	{
		const char *b = e;
		while (b > p && b[-1] != '/') b--;
		if ((size_t)(e - b) >= n) return 0;
		memcpy(el, b, (size_t)(e - b));
		el[e - b] = 0;
	}
	return 1;
}

/* "<name>.<what>": split; 0 when there is no dot */
static int dotted(const char *s, char *el, size_t n, const char **what)
{
	const char *d = strrchr(s, '.');
	if (!d || d == s || (size_t)(d - s) >= n) return 0;
	memcpy(el, s, (size_t)(d - s));
	el[d - s] = 0;
	*what = d + 1;
	return 1;
}

/* factor to SI of column c for a coordinate of type ty (speed: a rate);
 * 0 with err set when the unit is unknown or missing */
static int unit_factor(const msk_tab *t, int c, int ty, int speed, double *f, msk_err *err)
{
	const char *u = t->unit[c];
	if (ty == MSK_COORD_TRANS) {
		if (!*u || (!speed && !strcmp(u, "m")) || (speed && !strcmp(u, "m/s"))) { *f = 1; return 0; }
		if (!speed && !strcmp(u, "cm")) { *f = 0.01; return 0; }
		if (!speed && !strcmp(u, "mm")) { *f = 0.001; return 0; }
	} else if (*u) {
		if ((!speed && !strcmp(u, "deg")) || (speed && !strcmp(u, "deg/s"))) { *f = DEG; return 0; }
		if ((!speed && !strcmp(u, "rad")) || (speed && !strcmp(u, "rad/s"))) { *f = 1; return 0; }
	} else if (t->in_degrees >= 0) {
		*f = t->in_degrees ? DEG : 1;
		return 0;
	} else {
		return msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, c + 1,
		                   "column '%s': no unit and no inDegrees header (write %s[deg] or %s[rad])",
		                   t->name[c], t->name[c], t->name[c]);
	}
	return msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, c + 1, "column '%s': unit '%s' is not one for a %s%s",
	                   t->name[c], u, ty == MSK_COORD_TRANS ? "translation" : "rotation", speed ? " speed" : "");
}

int msk_motion_from_tab(const msk_tab *t, const msk_model *m, int flags,
                        msk_motion **out, msk_msgs *warn, msk_err *err)
{
	msk_motion *mo;
	double *fq = NULL, *fs = NULL, v;
	char el[MSK_NAME], unmapped[512] = "";
	int c, k, tcol = -1, anys = 0, anya = 0, nun = 0, rc;
	long r;
	size_t nq, na;

	*out = NULL;
	if (!(mo = calloc(1, sizeof *mo))) return msk_err_set(err, MSK_ENOMEM, t->file, 0, 0, "out of memory");
	snprintf(mo->file, sizeof mo->file, "%s", t->file);
	mo->n = t->nrow;
	mo->ncoord = m->ncoord;
	mo->nmus = m->nmus;
	nq = (size_t)(t->nrow ? t->nrow : 1) * (size_t)(m->ncoord ? m->ncoord : 1);
	na = (size_t)(t->nrow ? t->nrow : 1) * (size_t)(m->nmus ? m->nmus : 1);
	mo->t = calloc((size_t)(t->nrow ? t->nrow : 1), sizeof *mo->t);
	mo->line = calloc((size_t)(t->nrow ? t->nrow : 1), sizeof *mo->line);
	mo->q = malloc(nq * sizeof *mo->q);
	mo->col = malloc((size_t)(m->ncoord + 1) * sizeof(int));
	mo->scol = malloc((size_t)(m->ncoord + 1) * sizeof(int));
	mo->acol = malloc((size_t)(m->nmus + 1) * sizeof(int));
	fq = calloc((size_t)m->ncoord + 1, sizeof *fq);
	fs = calloc((size_t)m->ncoord + 1, sizeof *fs);
	if (!mo->t || !mo->line || !mo->q || !mo->col || !mo->scol || !mo->acol || !fq || !fs) {
		rc = msk_err_set(err, MSK_ENOMEM, t->file, 0, 0, "out of memory");
		goto fail;
	}
	for (k = 0; k < m->ncoord; k++) mo->col[k] = mo->scol[k] = -1;
	for (k = 0; k < m->nmus; k++) mo->acol[k] = -1;

	/* columns -> coordinates, speeds, activations */
	for (c = 0; c < t->ncol; c++) {
		const char *nm = t->name[c], *what = NULL;
		int ci = -1, mi = -1, speed = 0, dup = 0;
		if (!strcmp(nm, "time")) { tcol = c; continue; }
		if ((ci = msk_model_coord(m, nm)) >= 0) speed = 0;
		else if (state_path(nm, "/jointset/", el, sizeof el, &what) && (ci = msk_model_coord(m, el)) >= 0) {
			if (!strcmp(what, "value")) speed = 0;
			else if (!strcmp(what, "speed")) speed = 1;
			else ci = -1;
		} else if (state_path(nm, "/forceset/", el, sizeof el, &what) && (mi = msk_model_muscle(m, el)) >= 0) {
			if (strcmp(what, "activation")) mi = -1;
		} else if (dotted(nm, el, sizeof el, &what)) {
			if ((ci = msk_model_coord(m, el)) >= 0) { if (strcmp(what, "speed")) ci = -1; else speed = 1; }
			else if ((mi = msk_model_muscle(m, el)) >= 0 && strcmp(what, "activation")) mi = -1;
		}
		if (ci >= 0) {
			int *slot = speed ? &mo->scol[ci] : &mo->col[ci];
			dup = *slot >= 0;
			if (!dup) {
				*slot = c;
				if ((rc = unit_factor(t, c, m->coord[ci].type, speed, speed ? &fs[ci] : &fq[ci], err)) < 0) goto fail;
				anys |= speed;
			}
		} else if (mi >= 0) {
			dup = mo->acol[mi] >= 0;
			if (!dup) { mo->acol[mi] = c; anya = 1; }
		}
		if (dup) {
			rc = msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, c + 1, "column '%s': %s '%s' given twice",
			                 nm, ci >= 0 ? (speed ? "speed of" : "coordinate") : "activation of",
			                 ci >= 0 ? m->coord[ci].name : m->mus[mi].name);
			goto fail;
		}
		if (ci < 0 && mi < 0) {
			size_t l = strlen(unmapped);
			if (nun < 8 && l + strlen(nm) + 4 < sizeof unmapped)
				snprintf(unmapped + l, sizeof unmapped - l, "%s'%s'", nun ? ", " : "", nm);
			nun++;
		}
	}
	if (tcol < 0) { rc = msk_tab_need(t, "time", NULL, err); goto fail; }
	if (nun && warn)
		msk_msgs_add(warn, "%s:%ld: %d column%s not in the model, not used: %s%s", t->file, t->hdr_line, nun,
		             nun > 1 ? "s" : "", unmapped, nun > 8 ? ", ..." : "");
	if (flags & MSK_MOTION_ALL)
		for (k = 0; k < m->ncoord; k++) {
			const msk_coord *cd = &m->coord[k];
			if (cd->indep >= 0 || cd->locked || mo->col[k] >= 0) continue;
			rc = msk_err_set(err, MSK_ENOTFOUND, t->file, t->hdr_line, 0,
			                 "missing coordinate '%s' of model '%s' (no column '%s' or '/jointset/%s/%s/value')",
			                 cd->name, m->name, cd->name, m->joint[cd->joint].name, cd->name);
			goto fail;
		}
	if (t->nrow < 1) { rc = msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, 0, "no rows"); goto fail; }
	if (anys && !(mo->qd = calloc(nq, sizeof *mo->qd))) { rc = msk_err_set(err, MSK_ENOMEM, t->file, 0, 0, "out of memory"); goto fail; }
	if (anya && !(mo->act = calloc(na, sizeof *mo->act))) { rc = msk_err_set(err, MSK_ENOMEM, t->file, 0, 0, "out of memory"); goto fail; }

	for (r = 0; r < t->nrow; r++) {
		double *q = mo->q + (size_t)r * m->ncoord;
		/* every cell a finite number, mapped or not */
		for (c = 0; c < t->ncol; c++)
			if ((rc = msk_tab_num(t, r, c, 0, &v, err)) < 0) goto fail;
		msk_tab_num(t, r, tcol, 0, &mo->t[r], err);
		mo->line[r] = t->line[r];
		if (r > 0 && !(mo->t[r] > mo->t[r - 1])) {
			rc = msk_err_set(err, MSK_EPARSE, t->file, t->line[r], tcol + 1, "time %.10g does not increase (previous row %.10g)",
			                 mo->t[r], mo->t[r - 1]);
			goto fail;
		}
		msk_model_default_q(m, q);
		for (k = 0; k < m->ncoord; k++) {
			if (mo->col[k] >= 0) { msk_tab_num(t, r, mo->col[k], 0, &v, err); q[k] = v * fq[k]; }
			if (mo->qd && mo->scol[k] >= 0) {
				msk_tab_num(t, r, mo->scol[k], 0, &v, err);
				mo->qd[(size_t)r * m->ncoord + k] = v * fs[k];
			}
		}
		for (k = 0; mo->act && k < m->nmus; k++)
			if (mo->acol[k] >= 0) msk_tab_num(t, r, mo->acol[k], 0, &mo->act[(size_t)r * m->nmus + k], err);
		msk_model_couple(m, q);
	}
	free(fq); free(fs);
	*out = mo;
	return 0;
fail:
	free(fq); free(fs);
	msk_motion_free(mo);
	return rc;
}

int msk_motion_read(const char *path, const msk_model *m, int flags,
                    msk_motion **out, msk_msgs *warn, msk_err *err)
{
	msk_tab *t = NULL;
	int rc;
	*out = NULL;
	if ((rc = msk_tab_read(path, &t, err)) < 0) return rc;
	rc = msk_motion_from_tab(t, m, flags, out, warn, err);
	msk_tab_free(t);
	return rc;
}

int msk_motion_negate(msk_motion *mo, const msk_model *m, int c)
{
	long r;
	if (c < 0 || c >= m->ncoord || m->coord[c].indep >= 0 || mo->ncoord != m->ncoord) return MSK_EINVAL;
	for (r = 0; r < mo->n; r++) {
		double *q = mo->q + (size_t)r * m->ncoord;
		q[c] = -q[c];
		if (mo->qd) mo->qd[(size_t)r * m->ncoord + c] *= -1;
		msk_model_couple(m, q);
	}
	return 0;
}

int msk_motion_check_range(const msk_motion *mo, const msk_model *m, msk_msgs *warn)
{
	int c, nbad = 0;
	long r;
	for (c = 0; c < m->ncoord && c < mo->ncoord; c++) {
		const msk_coord *cd = &m->coord[c];
		long out = 0;
		double s = cd->type == MSK_COORD_ROT ? 180 / 3.14159265358979323846 : 1;
		if (mo->col[c] < 0 || cd->indep >= 0) continue;
		for (r = 0; r < mo->n; r++) {
			double v = mo->q[(size_t)r * m->ncoord + c];
			if (v < cd->lo - 1e-9 || v > cd->hi + 1e-9) out++;
		}
		if (2 * out > mo->n) {
			nbad++;
			if (warn)
				msk_msgs_add(warn, "%s: '%s' is outside its range %g..%g %s in %ld of %ld frames (another sign convention?)",
				             mo->file, cd->name, cd->lo * s, cd->hi * s, cd->type == MSK_COORD_ROT ? "deg" : "m", out, mo->n);
		}
	}
	return nbad;
}
