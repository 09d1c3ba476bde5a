/* SPDX-License-Identifier: BSD-2-Clause */
/* modelio.c -- the compiled model file (man/msk-model.5).
 *
 * A versioned, line-oriented text file: the first line is "msk-model 1";
 * every other line is a record whose first word names it.  Numbers are
 * written with 17 significant digits so that a model survives a round trip
 * bit for bit.  Records refer to bodies, coordinates and wraps by name and
 * must come after what they refer to (the writer guarantees it).
 */
#include "msk.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *fn_names[] = { "const", "linear", "poly", "spline", "simm", "pwlinear" };

static void wnum(FILE *fp, double v)
{
	if (isnan(v)) fputs(" nan", fp);
	else fprintf(fp, " %.17g", v == 0 ? 0.0 : v);
}

/* a free-text record (name, source): runs of white space as one space, so
 * that the reader, which joins the words by one space, reads it back */
static void wtext(FILE *fp, const char *rec, const char *s)
{
	int sp = 0, any = 0;
	fputs(rec, fp);
	fputc(' ', fp);
	for (; *s; s++) {
		if ((unsigned char)*s <= ' ') { sp = 1; continue; }
		if (sp && any) fputc(' ', fp);
		fputc(*s, fp);
		sp = 0; any = 1;
	}
	if (!any) fputc('-', fp);
	fputc('\n', fp);
}

static void wfn(FILE *fp, const msk_fn *f)
{
	int i;
	if (f->n == 0) { fputs(" const 1 1 0", fp); return; }
	fprintf(fp, " %s", fn_names[f->type]);
	wnum(fp, f->scale);
	fprintf(fp, " %d", f->n);
	for (i = 0; i < f->n; i++) {
		if (f->x) wnum(fp, f->x[i]);
		wnum(fp, f->y[i]);
	}
}

static const char *nm(const msk_model *m, int kind, int i)
{
	if (i < 0) return "-";
	switch (kind) {
	case 0: return m->body[i].name;
	case 1: return m->coord[i].name;
	case 2: return m->wrap[i].name;
	}
	return "-";
}

/* a muscle's own curves (msk_mcurves): a "curves" record with the family's
 * parameters, then one "curve" record per Schutte spline */
static void wcurves(FILE *fp, const msk_muscle *u)
{
	static const char *kind[] = { "fl", "fpe", "ft", "fv" };
	const msk_curve *k[4] = { &u->cv.fl, &u->cv.fpe, &u->cv.ft, &u->cv.fv };
	int i, j, n = msk_mtu_curves_npar(u->cv.family);
	if (u->rigid_tendon) fprintf(fp, "tendon %s rigid\n", u->name);
	if (u->vmax0 > 0) { fprintf(fp, "vmax0 %s", u->name); wnum(fp, u->vmax0); fputc('\n', fp); }
	if (u->cv.family <= 0) return;
	fprintf(fp, "curves %s %s %d", u->name, msk_mtu_curves_name(u->cv.family), n);
	for (i = 0; i < n; i++) wnum(fp, u->cv.par[i]);
	fputc('\n', fp);
	if (u->cv.family != MSK_CURVES_SCHUTTE) return;
	for (j = 0; j < 4; j++) {
		if (!k[j]->n) continue;
		fprintf(fp, "curve %s %s %d", u->name, kind[j], k[j]->n);
		for (i = 0; i < k[j]->n; i++) { wnum(fp, k[j]->x[i]); wnum(fp, k[j]->y[i]); }
		fputc('\n', fp);
	}
}

int msk_model_write(const msk_model *m, FILE *fp)
{
	int i, k, j;
	fprintf(fp, "%s %d\n", MSK_MODEL_MAGIC, MSK_MODEL_FORMAT);
	wtext(fp, "name", m->name);
	wtext(fp, "source", m->source[0] ? m->source : "-");
	fputs("gravity", fp);
	for (k = 0; k < 3; k++) wnum(fp, m->gravity[k]);
	fputc('\n', fp);
	fprintf(fp, "counts %d %d %d %d %d %d %d %d %d\n", m->nbody, m->njoint, m->ncoord,
	        m->nwrap, m->nmus, m->nlig, m->npt, m->npw, m->ngroup);
	for (i = 1; i < m->nbody; i++) {
		const msk_body *b = &m->body[i];
		fprintf(fp, "body %s", b->name);
		wnum(fp, b->mass);
		for (k = 0; k < 3; k++) wnum(fp, b->com[k]);
		for (k = 0; k < 6; k++) wnum(fp, b->inertia[k]);
		fputc('\n', fp);
	}
	/* coordinates before joints would need joint names; write joints first
	 * with their axes referring to coordinates by index-free names declared
	 * in "coordname" lines. */
	for (i = 0; i < m->ncoord; i++) fprintf(fp, "coordname %s\n", m->coord[i].name);
	for (i = 0; i < m->njoint; i++) {
		const msk_joint *jt = &m->joint[i];
		fprintf(fp, "joint %s %s %s %s", jt->name, jt->kind[0] ? jt->kind : "custom",
		        m->body[jt->parent].name, m->body[jt->child].name);
		for (k = 0; k < 3; k++) wnum(fp, jt->p_loc[k]);
		for (k = 0; k < 3; k++) wnum(fp, jt->p_ori[k]);
		for (k = 0; k < 3; k++) wnum(fp, jt->c_loc[k]);
		for (k = 0; k < 3; k++) wnum(fp, jt->c_ori[k]);
		fputc('\n', fp);
		for (k = 0; k < 6; k++) {
			const msk_taxis *a = &jt->ax[k];
			fprintf(fp, "axis %d", k);
			for (j = 0; j < 3; j++) wnum(fp, a->axis[j]);
			fprintf(fp, " %s", nm(m, 1, a->coord));
			wfn(fp, &a->fn);
			fputc('\n', fp);
		}
	}
	for (i = 0; i < m->ncoord; i++) {
		const msk_coord *c = &m->coord[i];
		fprintf(fp, "coord %s %s %s", c->name, c->joint >= 0 ? m->joint[c->joint].name : "-",
		        c->type == MSK_COORD_TRANS ? "trans" : "rot");
		wnum(fp, c->lo); wnum(fp, c->hi); wnum(fp, c->def);
		fprintf(fp, " %d %d %s", c->locked, c->clamped, nm(m, 1, c->indep));
		wfn(fp, &c->couple);
		fputc('\n', fp);
	}
	for (i = 0; i < m->nwrap; i++) {
		const msk_wrap *w = &m->wrap[i];
		static const char *wt[] = { "sphere", "cylinder", "ellipsoid", "torus" };
		fprintf(fp, "wrap %s %s %s", w->name, wt[w->type], m->body[w->body].name);
		for (k = 0; k < 3; k++) wnum(fp, w->trans[k]);
		for (k = 0; k < 3; k++) wnum(fp, w->rot[k]);
		for (k = 0; k < 3; k++) wnum(fp, w->dim[k]);
		fprintf(fp, " %d %d %d\n", w->quad_axis, w->quad_sign, w->active);
	}
#define WPATH(P0, NP, W0, NW) do { \
	for (j = (P0); j < (P0) + (NP); j++) { const msk_ppoint *p = &m->pt[j]; \
		fprintf(fp, "point %s", m->body[p->body].name); \
		for (k = 0; k < 3; k++) wnum(fp, p->loc[k]); \
		fprintf(fp, " %d %s", p->type, nm(m, 1, p->coord)); wnum(fp, p->lo); wnum(fp, p->hi); \
		for (k = 0; k < 3; k++) { fprintf(fp, " %s", nm(m, 1, p->mcoord[k])); wfn(fp, &p->mfn[k]); } \
		fputc('\n', fp); } \
	for (j = (W0); j < (W0) + (NW); j++) { const msk_pathwrap *q = &m->pw[j]; \
		fprintf(fp, "pathwrap %s %d %d %d %d\n", m->wrap[q->wrap].name, q->method, q->range[0], q->range[1], q->allseg); } \
	} while (0)
	for (i = 0; i < m->nmus; i++) {
		const msk_muscle *u = &m->mus[i];
		fprintf(fp, "muscle %s %s %c %d", u->name, u->base[0] ? u->base : u->name,
		        u->side ? u->side : '-', u->placeholder);
		wnum(fp, u->f0); wnum(fp, u->lopt); wnum(fp, u->lts); wnum(fp, u->alpha0);
		wnum(fp, u->lmt_max); wnum(fp, u->mass); wnum(fp, u->pcsa); wnum(fp, u->vmax);
		wnum(fp, u->tau_act); wnum(fp, u->tau_deact); wnum(fp, u->amin); wnum(fp, u->damping);
		wnum(fp, u->slow_frac);
		fprintf(fp, " %d", u->recruit);
		wnum(fp, u->u_rec);
		fprintf(fp, " %d %d\n", u->np, u->nw);
		WPATH(u->p0, u->np, u->w0, u->nw);
		wcurves(fp, u);
	}
	for (i = 0; i < m->nlig; i++) {
		const msk_ligament *l = &m->lig[i];
		fprintf(fp, "ligament %s %s %c", l->name, l->base[0] ? l->base : l->name, l->side ? l->side : '-');
		wnum(fp, l->k); wnum(fp, l->lr); wnum(fp, l->er); wnum(fp, l->l0); wnum(fp, l->el); wnum(fp, l->damping);
		fprintf(fp, " %d %d\n", l->np, l->nw);
		WPATH(l->p0, l->np, l->w0, l->nw);
	}
#undef WPATH
	for (i = 0; i < m->ngroup; i++) {
		const msk_group *g = &m->group[i];
		fprintf(fp, "group %s %d", g->name, g->n);
		for (j = 0; j < g->n; j++) fprintf(fp, " %s", m->mus[g->mus[j]].name);
		fputc('\n', fp);
	}
	for (i = 0; i < m->nsphere; i++) {
		const msk_csphere *sp = &m->sphere[i];
		const msk_contact_par *q = &sp->par;
		fprintf(fp, "sphere %s %s", sp->name, m->body[sp->body].name);
		for (k = 0; k < 3; k++) wnum(fp, sp->loc[k]);
		wnum(fp, sp->r);
		wnum(fp, q->stiffness); wnum(fp, q->dissipation); wnum(fp, q->mu_s); wnum(fp, q->mu_d);
		wnum(fp, q->mu_v); wnum(fp, q->vt); wnum(fp, q->cf); wnum(fp, q->bd); wnum(fp, q->bv);
		fputc('\n', fp);
	}
	for (i = 0; i < m->nmark; i++) {
		const msk_marker *mk = &m->mark[i];
		fprintf(fp, "marker %s %s", mk->name, m->body[mk->body].name);
		for (k = 0; k < 3; k++) wnum(fp, mk->loc[k]);
		fprintf(fp, " %d\n", mk->fixed);
	}
	fputs("end\n", fp);
	return ferror(fp) ? MSK_EIO : 0;
}

int msk_model_save(const msk_model *m, const char *path, msk_err *err)
{
	msk_afile a;
	int rc = msk_afile_open(&a, path, err);
	if (rc) return rc;
	if (msk_model_write(m, a.fp)) {
		msk_afile_abort(&a);
		return msk_err_set(err, MSK_EIO, path, 0, 0, "write failed: %s", strerror(errno));
	}
	return msk_afile_commit(&a, err);
}

/* ---- reader ---- */
typedef struct rd {
	const char *name;
	long line;
	int ntok, pos;
	char **otok;     /* words of the current line */
	int cap;
	msk_err *err;
} rd;

static int split(rd *r, char *s)
{
	char *save = NULL, *t;
	r->ntok = 0; r->pos = 0;
	for (t = strtok_r(s, " \t\r\n", &save); t; t = strtok_r(NULL, " \t\r\n", &save)) {
		if (r->ntok >= r->cap) {
			int nc = r->cap ? r->cap * 2 : 256;
			char **p = realloc(r->otok, sizeof(char *) * (size_t)nc);
			if (!p) return MSK_ENOMEM;
			r->otok = p; r->cap = nc;
		}
		r->otok[r->ntok++] = t;
	}
	return 0;
}

static int bad(rd *r, const char *what)
{
	return msk_err_set(r->err, MSK_EPARSE, r->name, r->line, 0, "%s", what);
}

static const char *word(rd *r)
{
	if (r->pos >= r->ntok) return NULL;
	return r->otok[r->pos++];
}

static int num(rd *r, double *v)
{
	const char *w = word(r);
	char *end;
	if (!w) return bad(r, "record too short");
	errno = 0;
	*v = strtod(w, &end);
	if (*end || end == w) return msk_err_set(r->err, MSK_EPARSE, r->name, r->line, 0, "bad number '%s'", w);
	if (!isfinite(*v)) return msk_err_set(r->err, MSK_EPARSE, r->name, r->line, 0, "bad number '%s' (must be finite)", w);
	return 0;
}

static int inum(rd *r, int *v)
{
	double d;
	int rc = num(r, &d);
	if (rc) return rc;
	if (d != floor(d) || fabs(d) > 1e9) return bad(r, "bad integer");
	*v = (int)d;
	return 0;
}

static int nums(rd *r, double *v, int n)
{
	int i, rc;
	for (i = 0; i < n; i++) if ((rc = num(r, &v[i]))) return rc;
	return 0;
}

static int name(rd *r, char *dst, size_t n)
{
	const char *w = word(r);
	if (!w) return bad(r, "record too short");
	if (strlen(w) >= n) return msk_err_set(r->err, MSK_EPARSE, r->name, r->line, 0, "name '%.40s...' longer than %d characters", w, (int)n - 1);
	snprintf(dst, n, "%s", w);
	return 0;
}

/* a rule of lib/valid.c broken by the record on the current line */
static int why(rd *r, const msk_why *w)
{
	return msk_err_set(r->err, MSK_ERANGE, r->name, r->line, 0, "%s", w->msg);
}

/* line numbers of records, grown as elements are added */
static int grow_lines(long **v, int *cap, int need)
{
	if (need >= *cap) {
		int nc = *cap ? 2 * *cap : 64;
		long *p;
		while (nc <= need) nc *= 2;
		if (!(p = realloc(*v, sizeof **v * (size_t)nc))) return MSK_ENOMEM;
		memset(p + *cap, 0, sizeof *p * (size_t)(nc - *cap));
		*v = p; *cap = nc;
	}
	return 0;
}

/* the rest of the line, words joined by one space (name and source: the
 * writer writes them with single spaces) */
static void rest(rd *r, char *dst, size_t n)
{
	size_t at = 0;
	dst[0] = 0;
	while (r->pos < r->ntok) {
		const char *w = word(r);
		at += (size_t)snprintf(dst + at, at < n ? n - at : 0, "%s%s", at ? " " : "", w);
		if (at >= n) { dst[n - 1] = 0; at = n - 1; }
	}
}

static const char *kind_name[] = { "body", "coordinate", "wrap", "joint", "muscle" };

/* A reference by name to an element read before.  what == NULL: '-' (none)
 * is allowed and gives -1; else '-' is refused with "WHAT needs a KIND". */
static int ref(rd *r, const msk_model *m, int kind, const char *what, int *idx)
{
	const char *w = word(r);
	if (!w) return bad(r, "record too short");
	if (!strcmp(w, "-")) {
		*idx = -1;
		if (what) return msk_err_set(r->err, MSK_EPARSE, r->name, r->line, 0, "%s needs a %s", what, kind_name[kind]);
		return 0;
	}
	*idx = kind == 0 ? msk_model_body(m, w) : kind == 1 ? msk_model_coord(m, w) :
	       kind == 2 ? msk_model_wrapobj(m, w) : kind == 3 ? msk_model_joint(m, w) :
	       msk_model_muscle(m, w);
	if (*idx < 0)
		return msk_err_set(r->err, MSK_EPARSE, r->name, r->line, 0, "unknown %s '%s'", kind_name[kind], w);
	return 0;
}

/* an integer in lo..hi */
static int irange(rd *r, int *v, int lo, int hi, const char *what)
{
	int rc = inum(r, v);
	if (rc) return rc;
	if (*v < lo || *v > hi)
		return msk_err_set(r->err, MSK_EPARSE, r->name, r->line, 0, "%s must be %d..%d, not %d", what, lo, hi, *v);
	return 0;
}

/* a side letter: r, l or - */
static int side(rd *r, char *c)
{
	const char *s = word(r);
	if (!s) return bad(r, "record too short");
	if (strcmp(s, "r") && strcmp(s, "l") && strcmp(s, "-")) return bad(r, "side must be r, l or -");
	*c = *s == '-' ? 0 : *s;
	return 0;
}

static int rfn(rd *r, msk_fn *f)
{
	const char *w = word(r);
	int t, n, i, rc;
	double scale, *x = NULL, *y = NULL;
	if (!w) return bad(r, "record too short");
	for (t = 0; t <= MSK_FN_PWLINEAR; t++) if (!strcmp(w, fn_names[t])) break;
	if (t > MSK_FN_PWLINEAR) return msk_err_set(r->err, MSK_EPARSE, r->name, r->line, 0, "unknown function '%s'", w);
	if ((rc = num(r, &scale)) || (rc = inum(r, &n))) return rc;
	if (n < 1 || n > 100000) return bad(r, "bad function size");
	x = malloc(sizeof(double) * (size_t)n);
	y = malloc(sizeof(double) * (size_t)n);
	if (!x || !y) { free(x); free(y); return MSK_ENOMEM; }
	for (i = 0; i < n; i++) {
		int knotted = t == MSK_FN_SPLINE || t == MSK_FN_SIMM || t == MSK_FN_PWLINEAR;
		if (knotted && (rc = num(r, &x[i]))) break;
		if ((rc = num(r, &y[i]))) break;
	}
	if (!rc) {
		rc = msk_fn_set(f, t, n, x, y);
		if (rc) rc = bad(r, "bad function (knots must increase)");
		else f->scale = scale;
	}
	free(x); free(y);
	return rc;
}

static int rpath(rd *r, msk_model *m, FILE *fp, char **buf, size_t *cap, int np, int nw, int *p0, int *w0);

static int nextline(rd *r, FILE *fp, char **buf, size_t *cap)
{
	for (;;) {
		ssize_t n = getline(buf, cap, fp);
		if (n < 0) return 0;
		r->line++;
		if (split(r, *buf)) return MSK_ENOMEM;
		if (r->ntok) return 1;
	}
}

/* The structure the kinematics and the paths rely on, for a model from any
 * source: every index in range, every body but ground the child of exactly
 * one joint whose parent comes before it (so parent chains reach ground
 * without cycles), conditional points with a coordinate, paths of at least
 * two points.  bline[b] (may be NULL) is the line body b was read from.
 * 0 or MSK_EPARSE with the first problem in err. */
static int structure(const msk_model *m, const char *fname, const long *bline, msk_err *err)
{
	int i, j, k, nj;
#define SBAD(line, ...) return msk_err_set(err, MSK_EPARSE, fname, (line), 0, __VA_ARGS__)
	if (m->nbody < 1) SBAD(0, "model has no ground body");
	for (i = 0; i < m->njoint; i++) {
		const msk_joint *jt = &m->joint[i];
		if (jt->child <= 0 || jt->child >= m->nbody || jt->parent < 0 || jt->parent >= m->nbody)
			SBAD(0, "joint %s: bad parent or child body", jt->name);
		if (jt->parent >= jt->child)
			SBAD(0, "joint %s: parent body %s must come before its child %s", jt->name,
			     m->body[jt->parent].name, m->body[jt->child].name);
		for (k = 0; k < 6; k++)
			if (jt->ax[k].coord < -1 || jt->ax[k].coord >= m->ncoord)
				SBAD(0, "joint %s: axis %d has a bad coordinate", jt->name, k);
	}
	for (i = 1; i < m->nbody; i++) {
		const msk_body *b = &m->body[i];
		long line = bline ? bline[i] : 0;
		for (j = 0, nj = 0; j < m->njoint; j++) nj += m->joint[j].child == i;
		if (nj == 0) SBAD(line, "body %s has no joint", b->name);
		if (nj > 1) SBAD(line, "body %s is the child of %d joints", b->name, nj);
		if (b->joint < 0 || b->joint >= m->njoint || m->joint[b->joint].child != i)
			SBAD(line, "body %s: bad joint index", b->name);
	}
	if (m->nbody > 0 && m->body[0].joint >= 0) SBAD(0, "ground cannot be a child body");
	for (i = 0; i < m->ncoord; i++) {
		const msk_coord *c = &m->coord[i];
		if (c->indep < -1 || c->indep >= m->ncoord || c->indep == i)
			SBAD(0, "coordinate %s: bad coordinate it follows", c->name);
		if (c->joint < -1 || c->joint >= m->njoint) SBAD(0, "coordinate %s: bad joint", c->name);
	}
	for (i = 0; i < m->nwrap; i++)
		if (m->wrap[i].body < 0 || m->wrap[i].body >= m->nbody) SBAD(0, "wrap %s: bad body", m->wrap[i].name);
	for (i = 0; i < m->npt; i++) {
		const msk_ppoint *p = &m->pt[i];
		if (p->body < 0 || p->body >= m->nbody) SBAD(0, "path point %d: bad body", i + 1);
		if (p->type < MSK_PT_FIXED || p->type > MSK_PT_MOVING) SBAD(0, "path point %d: bad type %d", i + 1, p->type);
		if (p->type == MSK_PT_COND && (p->coord < 0 || p->coord >= m->ncoord))
			SBAD(0, "path point %d: conditional point needs a coordinate", i + 1);
		for (k = 0; k < 3; k++)
			if (p->type == MSK_PT_MOVING && (p->mcoord[k] < -1 || p->mcoord[k] >= m->ncoord))
				SBAD(0, "path point %d: moving point has a bad coordinate", i + 1);
	}
	for (i = 0; i < m->npw; i++)
		if (m->pw[i].wrap < 0 || m->pw[i].wrap >= m->nwrap) SBAD(0, "path wrap %d: bad wrap", i + 1);
	for (i = 0; i < m->nmus + m->nlig; i++) {
		const char *nm_ = i < m->nmus ? m->mus[i].name : m->lig[i - m->nmus].name;
		int p0 = i < m->nmus ? m->mus[i].p0 : m->lig[i - m->nmus].p0;
		int np = i < m->nmus ? m->mus[i].np : m->lig[i - m->nmus].np;
		int w0 = i < m->nmus ? m->mus[i].w0 : m->lig[i - m->nmus].w0;
		int nw = i < m->nmus ? m->mus[i].nw : m->lig[i - m->nmus].nw;
		if (np < 2) SBAD(0, "%s %s: a path needs at least 2 points", i < m->nmus ? "muscle" : "ligament", nm_);
		if (p0 < 0 || p0 > m->npt - np || nw < 0 || w0 < 0 || w0 > m->npw - nw)
			SBAD(0, "%s: bad path indices", nm_);
	}
	for (i = 0; i < m->ngroup; i++)
		for (j = 0; j < m->group[i].n; j++)
			if (m->group[i].mus[j] < 0 || m->group[i].mus[j] >= m->nmus)
				SBAD(0, "group %s: bad member", m->group[i].name);
	for (i = 0; i < m->nmark; i++)
		if (m->mark[i].body <= 0 || m->mark[i].body >= m->nbody) SBAD(0, "marker %s: bad body", m->mark[i].name);
#undef SBAD
	return 0;
}

/* The model-wide checks of msk_model_check (mkmodel runs them on every
 * model it writes): the first error, if any. */
static int model_rules(const msk_model *m, const char *fname, msk_err *err)
{
	msk_msgs msgs = { 0 };
	int i, rc = 0;
	if (msk_model_check(m, 0, &msgs) > 0)
		for (i = 0; i < msgs.n; i++)
			if (!strncmp(msgs.line[i], "error: ", 7)) {
				rc = msk_err_set(err, MSK_ECHECK, fname, 0, 0, "%s", msgs.line[i] + 7);
				break;
			}
	msk_msgs_clear(&msgs);
	return rc;
}

int msk_model_read(FILE *fp, const char *fname, msk_model **out, msk_err *err)
{
	rd r;
	char *buf = NULL;
	size_t cap = 0;
	long *bline = NULL;     /* line of each body record */
	long *cline = NULL, *crec = NULL, *jline = NULL; /* coordname, coord and joint record lines */
	long *uline = NULL;     /* line of each muscle's curves record */
	int nul = 0;
	int rc = 0, k, got_end = 0, nbl = 0, ncl = 0, ncr = 0, njl = 0;
	msk_why w;
	char *vend;
	long ver;
	msk_model *m = msk_model_new();
	memset(&r, 0, sizeof r);
	r.name = fname;
	r.err = err;
	*out = NULL;
	if (!m) return MSK_ENOMEM;
	rc = nextline(&r, fp, &buf, &cap);
	if (rc <= 0 || r.ntok != 2 || strcmp(r.otok[0], MSK_MODEL_MAGIC)) {
		rc = rc < 0 ? rc : msk_err_set(err, MSK_EPARSE, fname, r.line, 0, "not an msk model file (no '%s' line)", MSK_MODEL_MAGIC);
		goto out;
	}
	errno = 0;
	ver = strtol(r.otok[1], &vend, 10);
	if (vend == r.otok[1] || *vend || errno || ver != MSK_MODEL_FORMAT) {
		rc = msk_err_set(err, MSK_EUNSUP, fname, r.line, 0, "model format %s not supported (this msk reads %d)", r.otok[1], MSK_MODEL_FORMAT);
		goto out;
	}
	while ((rc = nextline(&r, fp, &buf, &cap)) == 1) {
		const char *rec = word(&r);
		rc = 0;
		if (!strcmp(rec, "end")) { got_end = 1; break; }
		else if (!strcmp(rec, "name")) rest(&r, m->name, sizeof m->name);
		else if (!strcmp(rec, "source")) rest(&r, m->source, sizeof m->source);
		else if (!strcmp(rec, "gravity")) {
			if (!(rc = nums(&r, m->gravity, 3)) && msk_model_valid_gravity(m->gravity, &w)) rc = why(&r, &w);
		} else if (!strcmp(rec, "counts")) continue;
		else if (!strcmp(rec, "body")) {
			msk_body b;
			memset(&b, 0, sizeof b);
			b.joint = -1;
			if ((rc = name(&r, b.name, sizeof b.name)) || (rc = num(&r, &b.mass)) ||
			    (rc = nums(&r, b.com, 3)) || (rc = nums(&r, b.inertia, 6))) break;
			if (msk_model_body(m, b.name) >= 0) { rc = bad(&r, "duplicate body"); break; }
			if (msk_model_valid_body(&b, &w)) { rc = why(&r, &w); break; }
			if (m->nbody >= nbl) {
				int nc = nbl ? 2 * nbl : 64;
				long *p = realloc(bline, sizeof *bline * (size_t)nc);
				if (!p) { rc = MSK_ENOMEM; break; }
				bline = p; nbl = nc;
			}
			bline[0] = 0;
			bline[m->nbody] = r.line;
			if (msk_model_add_body(m, &b) < 0) rc = MSK_ENOMEM;
		} else if (!strcmp(rec, "coordname")) {
			msk_coord c;
			memset(&c, 0, sizeof c);
			c.indep = -1; c.joint = -1;
			if (!(rc = name(&r, c.name, sizeof c.name))) {
				if (msk_model_coord(m, c.name) >= 0) rc = bad(&r, "duplicate coordinate");
				else if (grow_lines(&cline, &ncl, m->ncoord) || grow_lines(&crec, &ncr, m->ncoord)) rc = MSK_ENOMEM;
				else if ((cline[m->ncoord] = r.line), msk_model_add_coord(m, &c) < 0) rc = MSK_ENOMEM;
			}
		} else if (!strcmp(rec, "joint")) {
			msk_joint j;
			memset(&j, 0, sizeof j);
			if ((rc = name(&r, j.name, sizeof j.name)) || (rc = name(&r, j.kind, sizeof j.kind)) ||
			    (rc = ref(&r, m, 0, "joint parent", &j.parent)) || (rc = ref(&r, m, 0, "joint child", &j.child)) ||
			    (rc = nums(&r, j.p_loc, 3)) || (rc = nums(&r, j.p_ori, 3)) ||
			    (rc = nums(&r, j.c_loc, 3)) || (rc = nums(&r, j.c_ori, 3))) break;
			if (r.pos < r.ntok) { rc = bad(&r, "extra words at end of record"); break; }
			if (msk_model_joint(m, j.name) >= 0) { rc = bad(&r, "duplicate joint"); break; }
			if (j.child == 0) { rc = bad(&r, "ground cannot be a joint's child"); break; }
			if (m->body[j.child].joint >= 0) {
				rc = msk_err_set(err, MSK_EPARSE, fname, r.line, 0, "body %s already has joint %s",
				                 m->body[j.child].name, m->joint[m->body[j.child].joint].name);
				break;
			}
			/* bodies come in tree order: a parent before its children (this
			 * keeps parent chains acyclic and ending at ground) */
			if (j.parent >= j.child) {
				rc = msk_err_set(err, MSK_EPARSE, fname, r.line, 0,
				                 "joint %s: parent body %s must come before its child %s", j.name,
				                 m->body[j.parent].name, m->body[j.child].name);
				break;
			}
			for (k = 0; k < 6 && !rc; k++) {
				int ak;
				if ((rc = nextline(&r, fp, &buf, &cap)) != 1) { rc = rc < 0 ? rc : bad(&r, "truncated joint"); break; }
				rc = 0;
				if (strcmp(word(&r), "axis")) { rc = bad(&r, "expected 'axis'"); break; }
				if ((rc = inum(&r, &ak))) break;
				if (ak != k) { rc = bad(&r, "axes out of order"); break; }
				if ((rc = nums(&r, j.ax[k].axis, 3)) || (rc = ref(&r, m, 1, NULL, &j.ax[k].coord))) break;
				if ((rc = rfn(&r, &j.ax[k].fn))) break;
				if (k < 5 && r.pos < r.ntok) rc = bad(&r, "extra words at end of record");
			}
			if (!rc && grow_lines(&jline, &njl, m->njoint)) rc = MSK_ENOMEM;
			if (!rc) jline[m->njoint] = r.line - 6;
			if (!rc && msk_model_add_joint(m, &j) < 0) rc = MSK_ENOMEM;
			for (k = 0; k < 6; k++) msk_fn_clear(&j.ax[k].fn);
		} else if (!strcmp(rec, "coord")) {
			char cn[MSK_NAME], type[16];
			int ci, ji;
			msk_coord *c;
			if ((rc = name(&r, cn, sizeof cn))) break;
			if ((ci = msk_model_coord(m, cn)) < 0) { rc = bad(&r, "coordinate not declared"); break; }
			c = &m->coord[ci];
			if (crec[ci]) {
				rc = msk_err_set(err, MSK_EPARSE, fname, r.line, 0, "duplicate 'coord' record for %s (first on line %ld)", cn, crec[ci]);
				break;
			}
			crec[ci] = r.line;
			if ((rc = ref(&r, m, 3, NULL, &ji)) || (rc = name(&r, type, sizeof type))) break;
			c->joint = ji;
			if (!strcmp(type, "trans")) c->type = MSK_COORD_TRANS;
			else if (!strcmp(type, "rot")) c->type = MSK_COORD_ROT;
			else { rc = bad(&r, "coordinate type must be rot or trans"); break; }
			if ((rc = num(&r, &c->lo)) || (rc = num(&r, &c->hi)) || (rc = num(&r, &c->def)) ||
			    (rc = irange(&r, &c->locked, 0, 1, "locked")) || (rc = irange(&r, &c->clamped, 0, 1, "clamped")) ||
			    (rc = ref(&r, m, 1, NULL, &c->indep)) || (rc = rfn(&r, &c->couple))) break;
			if (c->lo > c->hi) { rc = bad(&r, "coordinate range: lo > hi"); break; }
			if (c->indep == ci) { rc = bad(&r, "coordinate cannot follow itself"); break; }
			if (ji < 0) { rc = bad(&r, "coordinate needs a joint"); break; }
			if (msk_model_valid_coord(c, &w)) { rc = why(&r, &w); break; }
		} else if (!strcmp(rec, "wrap")) {
			msk_wrap w;
			char type[16];
			memset(&w, 0, sizeof w);
			if ((rc = name(&r, w.name, sizeof w.name)) || (rc = name(&r, type, sizeof type)) ||
			    (rc = ref(&r, m, 0, "wrap", &w.body)) || (rc = nums(&r, w.trans, 3)) ||
			    (rc = nums(&r, w.rot, 3)) || (rc = nums(&r, w.dim, 3)) ||
			    (rc = irange(&r, &w.quad_axis, -1, 2, "quad_axis")) || (rc = inum(&r, &w.quad_sign)) ||
			    (rc = irange(&r, &w.active, 0, 1, "active"))) break;
			if (w.quad_sign != 1 && w.quad_sign != -1) { rc = bad(&r, "quad_sign must be 1 or -1"); break; }
			if (!strcmp(type, "sphere")) w.type = MSK_WRAP_SPHERE;
			else if (!strcmp(type, "cylinder")) w.type = MSK_WRAP_CYLINDER;
			else if (!strcmp(type, "ellipsoid")) w.type = MSK_WRAP_ELLIPSOID;
			else if (!strcmp(type, "torus")) w.type = MSK_WRAP_TORUS;
			else { rc = bad(&r, "unknown wrap type"); break; }
			if (msk_model_wrapobj(m, w.name) >= 0) { rc = bad(&r, "duplicate wrap"); break; }
			{ msk_why ww; if (msk_model_valid_wrap(&w, &ww)) { rc = why(&r, &ww); break; } }
			if (msk_model_add_wrap(m, &w) < 0) rc = MSK_ENOMEM;
		} else if (!strcmp(rec, "muscle")) {
			msk_muscle u;
			memset(&u, 0, sizeof u);
			if ((rc = name(&r, u.name, sizeof u.name)) || (rc = name(&r, u.base, sizeof u.base)) ||
			    (rc = side(&r, &u.side))) break;
			if ((rc = irange(&r, &u.placeholder, 0, 1, "placeholder")) || (rc = num(&r, &u.f0)) || (rc = num(&r, &u.lopt)) ||
			    (rc = num(&r, &u.lts)) || (rc = num(&r, &u.alpha0)) || (rc = num(&r, &u.lmt_max)) ||
			    (rc = num(&r, &u.mass)) || (rc = num(&r, &u.pcsa)) || (rc = num(&r, &u.vmax)) ||
			    (rc = num(&r, &u.tau_act)) || (rc = num(&r, &u.tau_deact)) || (rc = num(&r, &u.amin)) ||
			    (rc = num(&r, &u.damping)) || (rc = num(&r, &u.slow_frac)) ||
			    (rc = irange(&r, &u.recruit, MSK_RECRUIT_NATURAL, MSK_RECRUIT_FES, "recruit")) ||
			    (rc = num(&r, &u.u_rec)) || (rc = inum(&r, &u.np)) || (rc = inum(&r, &u.nw))) break;
			if (r.pos < r.ntok) { rc = bad(&r, "extra words at end of record"); break; }
			if (msk_model_muscle(m, u.name) >= 0) { rc = bad(&r, "duplicate muscle"); break; }
			if (msk_model_valid_muscle(&u, &w)) { rc = why(&r, &w); break; }
			if (u.np < 2) { rc = bad(&r, "a muscle path needs at least 2 points"); break; }
			if ((rc = rpath(&r, m, fp, &buf, &cap, u.np, u.nw, &u.p0, &u.w0))) break;
			if (msk_model_add_muscle(m, &u) < 0) rc = MSK_ENOMEM;
		} else if (!strcmp(rec, "curves")) {
			char fam[32];
			int mi, f, n;
			msk_muscle *u;
			if ((rc = ref(&r, m, 4, "curves", &mi)) || (rc = name(&r, fam, sizeof fam)) || (rc = inum(&r, &n))) break;
			u = &m->mus[mi];
			if ((f = msk_mtu_curves_family(fam)) <= 0) { rc = bad(&r, "unknown curve family (thelen, schutte, millard, degroote)"); break; }
			if (u->cv.family) { rc = bad(&r, "duplicate 'curves' record"); break; }
			if (n != msk_mtu_curves_npar(f)) {
				rc = msk_err_set(err, MSK_EPARSE, fname, r.line, 0, "%s curves take %d parameters, not %d", fam, msk_mtu_curves_npar(f), n);
				break;
			}
			msk_mtu_curves_init(&u->cv, f);
			if ((rc = nums(&r, u->cv.par, n))) break;
			if (grow_lines(&uline, &nul, mi)) { rc = MSK_ENOMEM; break; }
			uline[mi] = r.line;
		} else if (!strcmp(rec, "vmax0")) {
			int mi;
			double v;
			if ((rc = ref(&r, m, 4, "vmax0", &mi)) || (rc = num(&r, &v))) break;
			if (!(v > 0 && v <= m->mus[mi].vmax)) { rc = bad(&r, "vmax0 must be in (0, the muscle's vmax]"); break; }
			if (m->mus[mi].vmax0 > 0) { rc = bad(&r, "duplicate 'vmax0' record"); break; }
			m->mus[mi].vmax0 = v;
		} else if (!strcmp(rec, "tendon")) {
			char kn[16];
			int mi;
			if ((rc = ref(&r, m, 4, "tendon", &mi)) || (rc = name(&r, kn, sizeof kn))) break;
			if (strcmp(kn, "rigid")) { rc = bad(&r, "tendon kind must be 'rigid'"); break; }
			if (m->mus[mi].rigid_tendon) { rc = bad(&r, "duplicate 'tendon' record"); break; }
			m->mus[mi].rigid_tendon = 1;
		} else if (!strcmp(rec, "curve")) {
			static const char *kind[] = { "fl", "fpe", "ft", "fv" };
			char kn[16];
			int mi, n, j, i;
			msk_curve *k;
			if ((rc = ref(&r, m, 4, "curve", &mi)) || (rc = name(&r, kn, sizeof kn)) || (rc = inum(&r, &n))) break;
			if (m->mus[mi].cv.family != MSK_CURVES_SCHUTTE) { rc = bad(&r, "a 'curve' record needs the muscle's 'schutte' curves record before it"); break; }
			for (j = 0; j < 4 && strcmp(kn, kind[j]); j++) ;
			if (j == 4) { rc = bad(&r, "curve kind must be fl, fpe, ft or fv"); break; }
			k = j == 0 ? &m->mus[mi].cv.fl : j == 1 ? &m->mus[mi].cv.fpe : j == 2 ? &m->mus[mi].cv.ft : &m->mus[mi].cv.fv;
			if (k->n) { rc = bad(&r, "duplicate 'curve' record"); break; }
			if (n < 2 || n > MSK_CURVE_MAXPT) { rc = bad(&r, "a curve needs 2 to 48 knots"); break; }
			for (i = 0; i < n && !rc; i++) if (!(rc = num(&r, &k->x[i]))) rc = num(&r, &k->y[i]);
			if (rc) break;
			for (i = 1; i < n && k->x[i] > k->x[i - 1]; i++) ;
			if (i < n) { rc = bad(&r, "curve knots not strictly increasing"); break; }
			k->n = n;
		} else if (!strcmp(rec, "ligament")) {
			msk_ligament l;
			memset(&l, 0, sizeof l);
			if ((rc = name(&r, l.name, sizeof l.name)) || (rc = name(&r, l.base, sizeof l.base)) ||
			    (rc = side(&r, &l.side))) break;
			if ((rc = num(&r, &l.k)) || (rc = num(&r, &l.lr)) || (rc = num(&r, &l.er)) ||
			    (rc = num(&r, &l.l0)) || (rc = num(&r, &l.el)) || (rc = num(&r, &l.damping)) ||
			    (rc = inum(&r, &l.np)) || (rc = inum(&r, &l.nw))) break;
			if (r.pos < r.ntok) { rc = bad(&r, "extra words at end of record"); break; }
			if (msk_model_ligament(m, l.name) >= 0) { rc = bad(&r, "duplicate ligament"); break; }
			if (msk_model_valid_ligament(&l, &w)) { rc = why(&r, &w); break; }
			if (l.np < 2) { rc = bad(&r, "a ligament path needs at least 2 points"); break; }
			if ((rc = rpath(&r, m, fp, &buf, &cap, l.np, l.nw, &l.p0, &l.w0))) break;
			if (msk_model_add_ligament(m, &l) < 0) rc = MSK_ENOMEM;
		} else if (!strcmp(rec, "group")) {
			char gn[MSK_NAME];
			int n, i, *mus;
			if ((rc = name(&r, gn, sizeof gn)) || (rc = inum(&r, &n))) break;
			if (n < 0 || n > 100000) { rc = bad(&r, "bad group size"); break; }
			if (msk_model_group(m, gn) >= 0) { rc = bad(&r, "duplicate group"); break; }
			mus = malloc(sizeof(int) * (size_t)(n ? n : 1));
			if (!mus) { rc = MSK_ENOMEM; break; }
			for (i = 0; i < n && !rc; i++) rc = ref(&r, m, 4, "group member", &mus[i]);
			if (!rc && msk_model_add_group(m, gn, n, mus) < 0) rc = MSK_ENOMEM;
			free(mus);
		} else if (!strcmp(rec, "sphere")) {
			msk_csphere sp;
			msk_contact_par *q = &sp.par;
			msk_err e2;
			memset(&sp, 0, sizeof sp);
			if ((rc = name(&r, sp.name, sizeof sp.name)) || (rc = ref(&r, m, 0, "sphere", &sp.body)) ||
			    (rc = nums(&r, sp.loc, 3)) || (rc = num(&r, &sp.r)) ||
			    (rc = num(&r, &q->stiffness)) || (rc = num(&r, &q->dissipation)) || (rc = num(&r, &q->mu_s)) ||
			    (rc = num(&r, &q->mu_d)) || (rc = num(&r, &q->mu_v)) || (rc = num(&r, &q->vt)) ||
			    (rc = num(&r, &q->cf)) || (rc = num(&r, &q->bd)) || (rc = num(&r, &q->bv))) break;
			if (sp.body <= 0) { rc = bad(&r, "a contact sphere needs a body other than ground"); break; }
			if (!(sp.r > 0)) { rc = bad(&r, "contact sphere radius must be > 0"); break; }
			if (msk_contact_par_check(q, &e2)) { rc = bad(&r, e2.msg); break; }
			if (msk_model_add_sphere(m, &sp) < 0) rc = MSK_ENOMEM;
		} else if (!strcmp(rec, "marker")) {
			msk_marker mk;
			memset(&mk, 0, sizeof mk);
			if ((rc = name(&r, mk.name, sizeof mk.name)) || (rc = ref(&r, m, 0, "marker", &mk.body)) ||
			    (rc = nums(&r, mk.loc, 3)) || (rc = irange(&r, &mk.fixed, 0, 1, "fixed"))) break;
			if (mk.body == 0) { rc = bad(&r, "marker on ground"); break; }
			if (msk_model_marker(m, mk.name) >= 0) { rc = bad(&r, "duplicate marker"); break; }
			if (msk_model_add_marker(m, &mk) < 0) rc = MSK_ENOMEM;
		} else {
			rc = msk_err_set(err, MSK_EPARSE, fname, r.line, 0, "unknown record '%s'", rec);
		}
		if (rc) break;
		if (r.pos < r.ntok) { rc = bad(&r, "extra words at end of record"); break; }
	}
	if (rc == 0 && !got_end) rc = msk_err_set(err, MSK_EPARSE, fname, r.line, 0, "truncated model file (no 'end' line)");
	if (rc == 0 && (rc = nextline(&r, fp, &buf, &cap)) != 0)
		rc = rc < 0 ? rc : msk_err_set(err, MSK_EPARSE, fname, r.line, 0, "text after 'end'");
	for (k = 0; rc == 0 && k < m->ncoord; k++)
		if (!crec[k])
			rc = msk_err_set(err, MSK_EPARSE, fname, cline[k], 0, "coordinate %s has no 'coord' record", m->coord[k].name);
	for (k = 0; rc == 0 && k < m->njoint; k++)
		if (msk_model_valid_joint(m, &m->joint[k], &w)) rc = msk_err_set(err, MSK_ERANGE, fname, jline[k], 0, "%s", w.msg);
	for (k = 0; rc == 0 && k < m->nmus; k++) {
		char why_[300];
		if (!m->mus[k].cv.family) continue;
		if (msk_mtu_curves_check(&m->mus[k].cv, why_, sizeof why_))
			rc = msk_err_set(err, MSK_ERANGE, fname, uline[k], 0, "muscle %s: %s", m->mus[k].name, why_);
		else if ((rc = msk_mtu_curves_prepare(&m->mus[k].cv)))
			rc = msk_err_set(err, rc, fname, uline[k], 0, "muscle %s: curves: %s", m->mus[k].name, msk_strerror(rc));
	}
	if (rc == 0) rc = structure(m, fname, bline, err);
	if (rc == 0) rc = model_rules(m, fname, err);
out:
	free(buf);
	free(r.otok);
	free(bline);
	free(cline);
	free(crec);
	free(jline);
	free(uline);
	if (rc < 0) { msk_model_free(m); return rc; }
	*out = m;
	return 0;
}

static int rpath(rd *r, msk_model *m, FILE *fp, char **buf, size_t *cap, int np, int nw, int *p0, int *w0)
{
	int j, k, rc = 0;
	if (np < 0 || nw < 0 || np > 10000 || nw > 1000) return bad(r, "bad path size");
	*p0 = m->npt;
	*w0 = m->npw;
	for (j = 0; j < np + nw; j++) {
		const char *rec;
		if ((rc = nextline(r, fp, buf, cap)) != 1) return rc < 0 ? rc : bad(r, "truncated path");
		rec = word(r);
		if (j < np) {
			msk_ppoint p;
			if (strcmp(rec, "point")) return bad(r, "expected 'point'");
			memset(&p, 0, sizeof p);
			if ((rc = ref(r, m, 0, "point", &p.body)) || (rc = nums(r, p.loc, 3)) ||
			    (rc = irange(r, &p.type, MSK_PT_FIXED, MSK_PT_MOVING, "point type")) ||
			    (rc = ref(r, m, 1, p.type == MSK_PT_COND ? "conditional point" : NULL, &p.coord)) ||
			    (rc = num(r, &p.lo)) || (rc = num(r, &p.hi))) return rc;
			if (p.type == MSK_PT_COND && p.lo > p.hi) return bad(r, "conditional point range: lo > hi");
			for (k = 0; k < 3 && !rc; k++)
				if (!(rc = ref(r, m, 1, NULL, &p.mcoord[k]))) rc = rfn(r, &p.mfn[k]);
			if (!rc && r->pos < r->ntok) rc = bad(r, "extra words at end of record");
			if (!rc) { msk_why w; if (msk_model_valid_point(&p, &w)) rc = why(r, &w); }
			if (!rc && msk_model_add_point(m, &p) < 0) rc = MSK_ENOMEM;
			for (k = 0; k < 3; k++) msk_fn_clear(&p.mfn[k]);
			if (rc) return rc;
		} else {
			msk_pathwrap q;
			if (strcmp(rec, "pathwrap")) return bad(r, "expected 'pathwrap'");
			if ((rc = ref(r, m, 2, "pathwrap", &q.wrap)) || (rc = inum(r, &q.method)) ||
			    (rc = inum(r, &q.range[0])) || (rc = inum(r, &q.range[1]))) return rc;
			if ((q.method & ~MSK_WRAP_SAMPLED) < MSK_WRAP_HYBRID || (q.method & ~MSK_WRAP_SAMPLED) > MSK_WRAP_AXIAL)
				return msk_err_set(r->err, MSK_EPARSE, r->name, r->line, 0, "pathwrap method must be 0..2, not %d", q.method);
			for (k = 0; k < 2; k++)
				if (q.range[k] != -1 && (q.range[k] < 1 || q.range[k] > np))
					return msk_err_set(r->err, MSK_EPARSE, r->name, r->line, 0,
					                   "pathwrap range %d must be -1 or a point 1..%d", q.range[k], np);
			if (q.range[0] >= 1 && q.range[1] >= 1 && q.range[0] > q.range[1])
				return bad(r, "pathwrap range: first point after last");
			q.allseg = 0;
			if (r->pos < r->ntok) {   /* optional: 1 = every crossing segment wraps */
				if ((rc = inum(r, &q.allseg))) return rc;
				if (q.allseg != 0 && q.allseg != 1) return bad(r, "pathwrap segments flag must be 0 or 1");
			}
			if (r->pos < r->ntok) return bad(r, "extra words at end of record");
			if (msk_model_add_pathwrap(m, &q) < 0) return MSK_ENOMEM;
		}
	}
	return 0;
}

int msk_model_load(const char *path, msk_model **out, msk_err *err)
{
	FILE *fp = fopen(path, "r");
	int rc;
	*out = NULL;
	if (!fp) return msk_err_set(err, MSK_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
	rc = msk_model_read(fp, path, out, err);
	fclose(fp);
	return rc;
}

#include <sys/stat.h>

int msk_model_open(const char *arg, msk_model **out, msk_err *err)
{
	char path[1024];
	struct stat st;
	size_t n = strlen(arg);
	int rc;
	*out = NULL;
	if (n > 5 && !strcmp(arg + n - 5, ".osim"))
		rc = msk_osim_import(arg, out, NULL, err);
	else if (strchr(arg, '/') && stat(arg, &st) == 0 && S_ISDIR(st.st_mode)) {
		msk_msgs w = { 0 };
		rc = msk_model_build(arg, out, &w, err);
		msk_msgs_clear(&w);
	} else {
		if ((rc = msk_model_resolve(arg, path, sizeof path)))
			return msk_err_set(err, rc, arg, 0, 0, "bad model name");
		if (!strchr(arg, '/') && stat(path, &st) != 0)
			return msk_err_set(err, MSK_ENOTFOUND, path, 0, 0, "no model '%s' (looked for %s; is MSK_SHAREDIR right?)", arg, path);
		return msk_model_load(path, out, err);   /* checked by the reader */
	}
	/* imported or built: the same structural check before any kinematics */
	if (!rc && ((rc = structure(*out, arg, NULL, err)) || (rc = msk_model_validate(*out, arg, err)))) {
		msk_model_free(*out);
		*out = NULL;
	}
	return rc;
}

/* deep copy through the compiled-model text format (exact: %.17g) */
int msk_model_copy(const msk_model *m, msk_model **out, msk_err *err)
{
	char *buf = NULL;
	size_t len = 0;
	FILE *fp = open_memstream(&buf, &len);
	int rc;
	if (!fp) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	rc = msk_model_write(m, fp);
	if (fclose(fp) || rc) { free(buf); return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "cannot copy the model"); }
	if (!(fp = fmemopen(buf, len, "r"))) { free(buf); return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); }
	rc = msk_model_read(fp, m->name, out, err);
	fclose(fp);
	free(buf);
	return rc;
}
