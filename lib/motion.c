/* SPDX-License-Identifier: BSD-2-Clause */
/* motion.c -- a kinematics table (msk or OpenSim 3/4 columns) mapped onto a
 * model's coordinates, speeds and activations: msk_motion.h. */
#include "msk.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DEG (MSK_PI / 180)

void msk_motion_free(msk_motion *mo)
{
	if (!mo) return;
	free(mo->t); free(mo->q); free(mo->qd); free(mo->act);
	free(mo->col); free(mo->scol); free(mo->acol); free(mo->line);
	free(mo->lm); free(mo->lcol); free(mo->lnorm);
	free(mo);
}

/* What a column name says it holds, the one reading of column names for
 * every tool (msk_motion.h): */
enum {
	CK_TIME = 1,
	CK_PLAIN,       /* a bare name: a coordinate's value when the model has it */
	CK_VALUE,       /* /jointset/<joint>/<coord>/value */
	CK_SPEED,       /* /jointset/<joint>/<coord>/speed or <coord>.speed */
	CK_BADJ,        /* /jointset/<joint>/<coord>/<other>: not a state */
	CK_ACT,         /* /forceset/<muscle>/activation or <muscle>.activation */
	CK_FIBRE,       /* /forceset/<muscle>/fiber_length (m) */
	CK_NFIBRE,      /* /forceset/<muscle>/normalized_fiber_length (of lopt) */
	CK_MSTATE,      /* another /forceset/<element>/<state>: not used */
	CK_OTHER        /* anything else (a /bodyset/ path, <x>.force ...) */
};
typedef struct {
	int kind, path; /* path: an OpenSim 4 state path */
	char el[MSK_NAME];      /* coordinate or muscle */
	char joint[MSK_NAME];   /* /jointset/ paths: the joint named */
} colname;

static int copy_part(char *dst, const char *b, const char *e)
{
	if (e <= b || (size_t)(e - b) >= MSK_NAME) return 0;
	memcpy(dst, b, (size_t)(e - b));
	dst[e - b] = 0;
	return 1;
}

static void classify(const char *s, colname *cn)
{
	const char *p, *q, *r;
	memset(cn, 0, sizeof *cn);
	cn->kind = CK_OTHER;
	if (!strcmp(s, "time")) { cn->kind = CK_TIME; return; }
	if (!strncmp(s, "/jointset/", 10)) {
		/* exactly /jointset/J/C/W */
		p = s + 10;
		if (!(q = strchr(p, '/')) || !(r = strchr(q + 1, '/')) || strchr(r + 1, '/') ||
		    !copy_part(cn->joint, p, q) || !copy_part(cn->el, q + 1, r) || !r[1])
			return;
		cn->path = 1;
		cn->kind = !strcmp(r + 1, "value") ? CK_VALUE : !strcmp(r + 1, "speed") ? CK_SPEED : CK_BADJ;
		return;
	}
	if (!strncmp(s, "/forceset/", 10)) {
		p = s + 10;
		if (!(q = strchr(p, '/')) || strchr(q + 1, '/') || !copy_part(cn->el, p, q) || !q[1]) return;
		cn->path = 1;
		cn->kind = !strcmp(q + 1, "activation") ? CK_ACT : !strcmp(q + 1, "fiber_length") ? CK_FIBRE
		         : !strcmp(q + 1, "normalized_fiber_length") ? CK_NFIBRE : CK_MSTATE;
		return;
	}
	if (*s == '/') return;
	if ((p = strrchr(s, '.')) && p > s && copy_part(cn->el, s, p)) {
		if (!strcmp(p + 1, "speed")) { cn->kind = CK_SPEED; return; }
		if (!strcmp(p + 1, "activation")) { cn->kind = CK_ACT; return; }
		if (!strcmp(p + 1, "fibre_length")) { cn->kind = CK_FIBRE; return; }   /* simulate's own */
	}
	if (copy_part(cn->el, s, s + strlen(s))) cn->kind = CK_PLAIN;
}

/* factor to SI of column c for a coordinate of type ty (speed: a rate);
 * 0 with err set when the unit is unknown, missing or contradicts the
 * header's inDegrees.  deg_default: a rotational column of a TSV with
 * neither a unit nor inDegrees is in degrees (gaitfit's tables). */
static int unit_factor(const msk_tab *t, int c, int ty, int speed, int deg_default, double *f, msk_err *err)
{
	const char *u = t->unit[c];
	if (ty == MSK_COORD_TRANS) {
		if (!*u || (!speed && !strcmp(u, "m")) || (speed && !strcmp(u, "m/s"))) { *f = 1; return 0; }
		if (!speed && !strcmp(u, "cm")) { *f = 0.01; return 0; }
		if (!speed && !strcmp(u, "mm")) { *f = 0.001; return 0; }
	} else if (*u) {
		int deg = (!speed && !strcmp(u, "deg")) || (speed && !strcmp(u, "deg/s"));
		int rad = (!speed && !strcmp(u, "rad")) || (speed && !strcmp(u, "rad/s"));
		if ((deg || rad) && t->in_degrees >= 0 && deg != t->in_degrees)
			return msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, c + 1,
			                   "column '%s[%s]': unit contradicts the header's inDegrees=%s (mixed degrees and radians)",
			                   t->name[c], u, t->in_degrees ? "yes" : "no");
		if (deg) { *f = DEG; return 0; }
		if (rad) { *f = 1; return 0; }
	} else if (t->in_degrees >= 0) {
		*f = t->in_degrees ? DEG : 1;
		return 0;
	} else if (deg_default && t->format == MSK_FMT_TSV) {
		*f = DEG;
		return 0;
	} else {
		return msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, c + 1,
		                   "column '%s': no unit and no inDegrees header (write %s[deg] or %s[rad])",
		                   t->name[c], t->name[c], t->name[c]);
	}
	return msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, c + 1, "column '%s': unit '%s' is not one for a %s%s",
	                   t->name[c], u, ty == MSK_COORD_TRANS ? "translation" : "rotation", speed ? " speed" : "");
}

static int bad_state(const msk_tab *t, int c, msk_err *err)
{
	return msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, c + 1,
	                   "column '%s': a coordinate's state is .../value or .../speed", t->name[c]);
}

int msk_motion_find(const msk_tab *t, const char *coord, int type, int flags, int *col, double *si, msk_err *err)
{
	colname cn;
	int c, vc = -1, sc = -1;
	*col = -1;
	*si = 1;
	for (c = 0; c < t->ncol; c++) {
		classify(t->name[c], &cn);
		if (!strcmp(t->name[c], coord)) cn.kind = CK_PLAIN;   /* asked by its whole name ("x.speed") */
		else if (strcmp(cn.el, coord)) continue;
		if (cn.kind == CK_BADJ) return bad_state(t, c, err);
		if (cn.kind == CK_SPEED) { if (sc < 0) sc = c; continue; }
		if (cn.kind != CK_PLAIN && cn.kind != CK_VALUE) continue;
		if (vc >= 0)
			return msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, c + 1, "column '%s': coordinate '%s' given twice (also column %d, '%s')",
			                   t->name[c], coord, vc + 1, t->name[vc]);
		vc = c;
	}
	if (vc < 0 && sc >= 0)
		return msk_err_set(err, MSK_ENOTFOUND, t->file, t->hdr_line, sc + 1, "column '%s': a speed of '%s' without its value column",
		                   t->name[sc], coord);
	if (vc < 0)
		return msk_err_set(err, MSK_ENOTFOUND, t->file, t->hdr_line, 0, "missing column '%s' (or '/jointset/<joint>/%s/value')",
		                   coord, coord);
	*col = vc;
	return unit_factor(t, vc, type, 0, flags & MSK_MOTION_DEG, si, err);
}

static void note_unmapped(char *buf, size_t n, int *nun, const char *nm)
{
	size_t l = strlen(buf);
	if (*nun < 8 && l + strlen(nm) + 4 < n) snprintf(buf + l, n - l, "%s'%s'", *nun ? ", " : "", nm);
	(*nun)++;
}

int msk_motion_from_tab(const msk_tab *t, const msk_model *m, int flags,
                        msk_motion **out, msk_msgs *warn, msk_err *err)
{
	msk_motion *mo;
	double *fq = NULL, *fs = NULL, *fl = NULL, v;
	char unmapped[512] = "", forjoint[512] = "";
	int c, k, tcol = -1, anys = 0, anya = 0, anyl = 0, nun = 0, nfj = 0, rc;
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
	mo->lcol = malloc((size_t)(m->nmus + 1) * sizeof(int));
	mo->lnorm = calloc((size_t)m->nmus + 1, 1);
	fq = calloc((size_t)m->ncoord + 1, sizeof *fq);
	fs = calloc((size_t)m->ncoord + 1, sizeof *fs);
	fl = calloc((size_t)m->nmus + 1, sizeof *fl);
	if (!fl || !mo->t || !mo->line || !mo->q || !mo->col || !mo->scol || !mo->acol || !mo->lcol || !mo->lnorm || !fq || !fs) {
		rc = msk_err_set(err, MSK_ENOMEM, t->file, 0, 0, "out of memory");
		goto fail;
	}
	for (k = 0; k < m->ncoord; k++) mo->col[k] = mo->scol[k] = -1;
	for (k = 0; k < m->nmus; k++) mo->acol[k] = mo->lcol[k] = -1;

	/* columns -> coordinates, speeds, activations, fibre lengths */
	for (c = 0; c < t->ncol; c++) {
		const char *nm = t->name[c];
		colname cn;
		int ci = -1, mi = -1, speed = 0, *slot = NULL;
		classify(nm, &cn);
		switch (cn.kind) {
		case CK_TIME: tcol = c; continue;
		case CK_BADJ: rc = bad_state(t, c, err); goto fail;
		case CK_PLAIN: case CK_VALUE: case CK_SPEED:
			ci = msk_model_coord(m, cn.el);
			speed = cn.kind == CK_SPEED;
			if (ci < 0 && cn.path) {
				rc = msk_err_set(err, MSK_ENOTFOUND, t->file, t->hdr_line, c + 1,
				                 "column '%s': model '%s' has no coordinate '%s'", nm, m->name, cn.el);
				goto fail;
			}
			if (ci >= 0 && cn.path) {
				int j = msk_model_joint(m, cn.joint);
				if (j >= 0 && j != m->coord[ci].joint) {
					rc = msk_err_set(err, MSK_ENOTFOUND, t->file, t->hdr_line, c + 1,
					                 "column '%s': coordinate '%s' is on joint '%s' of model '%s', not on '%s'",
					                 nm, cn.el, m->joint[m->coord[ci].joint].name, m->name, cn.joint);
					goto fail;
				}
				if (j < 0 && !speed) note_unmapped(forjoint, sizeof forjoint, &nfj, nm);
			}
			if (ci >= 0) slot = speed ? &mo->scol[ci] : &mo->col[ci];
			break;
		case CK_ACT: case CK_FIBRE: case CK_NFIBRE:
			if ((mi = msk_model_muscle(m, cn.el)) >= 0) slot = cn.kind == CK_ACT ? &mo->acol[mi] : &mo->lcol[mi];
			break;
		default: break;
		}
		if (!slot) { note_unmapped(unmapped, sizeof unmapped, &nun, nm); continue; }
		if (*slot >= 0) {
			rc = msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, c + 1, "column '%s': %s '%s' given twice (also column %d, '%s')",
			                 nm, ci >= 0 ? (speed ? "speed of" : "coordinate") : cn.kind == CK_ACT ? "activation of" : "fibre length of",
			                 ci >= 0 ? m->coord[ci].name : m->mus[mi].name, *slot + 1, t->name[*slot]);
			goto fail;
		}
		*slot = c;
		if (ci >= 0) {
			if ((rc = unit_factor(t, c, m->coord[ci].type, speed, 0, speed ? &fs[ci] : &fq[ci], err)) < 0) goto fail;
			anys |= speed;
		} else if (cn.kind == CK_ACT) anya = 1;
		else {
			anyl = 1;
			mo->lnorm[mi] = cn.kind == CK_NFIBRE;
			if (mo->lnorm[mi]) fl[mi] = m->mus[mi].lopt;
			else if (msk_unit_factor(t->unit[c], MSK_Q_LENGTH, &fl[mi])) {
				rc = msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, c + 1, "column '%s[%s]': not a length unit", nm, t->unit[c]);
				goto fail;
			}
		}
	}
	if (tcol < 0) { rc = msk_tab_need(t, "time", NULL, err); goto fail; }
	/* a speed names its coordinate's value too */
	for (k = 0; k < m->ncoord; k++)
		if (mo->scol[k] >= 0 && mo->col[k] < 0) {
			rc = msk_err_set(err, MSK_ENOTFOUND, t->file, t->hdr_line, mo->scol[k] + 1,
			                 "column '%s': a speed of '%s' without its value column ('%s' or '/jointset/%s/%s/value')",
			                 t->name[mo->scol[k]], m->coord[k].name, m->coord[k].name, m->joint[m->coord[k].joint].name, m->coord[k].name);
			goto fail;
		}
	mo->nunmapped = nun;
	if (nun && warn)
		msk_msgs_add(warn, "%s:%ld: %d column%s not in the model, not used: %s%s", t->file, t->hdr_line, nun,
		             nun > 1 ? "s" : "", unmapped, nun > 8 ? ", ..." : "");
	if (nfj && warn)
		msk_msgs_add(warn, "%s:%ld: %d column%s name%s a joint model '%s' lacks, mapped by the coordinate's name: %s%s", t->file,
		             t->hdr_line, nfj, nfj > 1 ? "s" : "", nfj > 1 ? "" : "s", m->name, forjoint, nfj > 8 ? ", ..." : "");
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
	if (anyl && !(mo->lm = calloc(na, sizeof *mo->lm))) { rc = msk_err_set(err, MSK_ENOMEM, t->file, 0, 0, "out of memory"); goto fail; }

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
		for (k = 0; k < m->nmus; k++) {
			if (mo->act) {
				double *a = &mo->act[(size_t)r * m->nmus + k];
				if (mo->acol[k] >= 0) msk_tab_num(t, r, mo->acol[k], 0, a, err);
			}
			if (mo->lm) {
				double *l = &mo->lm[(size_t)r * m->nmus + k];
				if (mo->lcol[k] >= 0) {
					msk_tab_num(t, r, mo->lcol[k], 0, l, err);
					*l *= fl[k];
				}
			}
		}
		msk_model_couple(m, q);
	}
	free(fq); free(fs); free(fl);
	*out = mo;
	return 0;
fail:
	free(fq); free(fs); free(fl);
	msk_motion_free(mo);
	return rc;
}

void msk_motion_state(const msk_motion *mo, const msk_model *m, long r, double *q, double *qd, double *a, double *lm)
{
	int k;
	if (r < 0 || r >= mo->n) return;
	for (k = 0; k < mo->ncoord; k++) {
		if (q && mo->col[k] >= 0) q[k] = mo->q[(size_t)r * mo->ncoord + k];
		if (qd && mo->qd && mo->scol[k] >= 0) qd[k] = mo->qd[(size_t)r * mo->ncoord + k];
	}
	if (q) msk_model_couple(m, q);
	for (k = 0; k < mo->nmus; k++) {
		if (a && mo->act && mo->acol[k] >= 0) a[k] = mo->act[(size_t)r * mo->nmus + k];
		if (lm && mo->lm && mo->lcol[k] >= 0) lm[k] = mo->lm[(size_t)r * mo->nmus + k];
	}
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
