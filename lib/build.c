/* SPDX-License-Identifier: BSD-2-Clause */
/* build.c -- a model from plain tables (man/msk-tables.5), and model checks.
 *
 * The tables describe the right leg and the unsided segments; every element
 * whose name carries the right-side marker "_r" is mirrored into "_l" by the
 * sagittal-plane reflection z -> -z.  Units are taken from the column headers.
 */
#include "msk.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define PI MSK_PI

int msk_msgs_add(msk_msgs *w, const char *fmt, ...)
{
	char buf[1024];
	va_list ap;
	if (!w) return 0;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	if (w->n >= w->cap) {
		int nc = w->cap ? w->cap * 2 : 16;
		char **p = realloc(w->line, sizeof(char *) * (size_t)nc);
		if (!p) return MSK_ENOMEM;
		w->line = p; w->cap = nc;
	}
	if (!(w->line[w->n] = strdup(buf))) return MSK_ENOMEM;
	w->n++;
	return 0;
}

void msk_msgs_clear(msk_msgs *w)
{
	int i;
	if (!w) return;
	for (i = 0; i < w->n; i++) free(w->line[i]);
	free(w->line);
	memset(w, 0, sizeof *w);
}

/* position of the side marker "_r" followed by end or '_' (last one), -1 if none */
static int side_pos(const char *s, char side)
{
	int i, n = (int)strlen(s), at = -1;
	for (i = 0; i + 1 < n; i++)
		if (s[i] == '_' && s[i + 1] == side && (i + 2 == n || s[i + 2] == '_')) at = i;
	return at;
}

int msk_side_mirror(const char *name, char *out, size_t n)
{
	int at = side_pos(name, 'r');
	snprintf(out, n, "%s", name);
	if (at < 0) return 0;
	if ((size_t)at + 1 < n) out[at + 1] = 'l';
	return 1;
}

static char side_of(const char *name)
{
	if (side_pos(name, 'r') >= 0) return 'r';
	if (side_pos(name, 'l') >= 0) return 'l';
	return 0;
}

static void base_of(const char *name, char *out, size_t n)
{
	int at = side_pos(name, 'r');
	if (at < 0) at = side_pos(name, 'l');
	snprintf(out, n, "%s", name);
	if (at >= 0 && name[at + 2] == 0 && (size_t)at < n) out[at] = 0;
}

/* ---- units ----
 * The kind of quantity each numeric column of the tables holds; its unit is
 * converted (or refused) by the table layer's msk_unit_factor. */
static int col_kind(const char *name)
{
	static const struct { const char *n; int kind; } tab[] = {
		{ "mass", MSK_Q_MASS }, { "com_x", MSK_Q_LENGTH }, { "com_y", MSK_Q_LENGTH }, { "com_z", MSK_Q_LENGTH },
		{ "Ixx", MSK_Q_INERTIA }, { "Iyy", MSK_Q_INERTIA }, { "Izz", MSK_Q_INERTIA },
		{ "Ixy", MSK_Q_INERTIA }, { "Ixz", MSK_Q_INERTIA }, { "Iyz", MSK_Q_INERTIA },
		{ "px", MSK_Q_LENGTH }, { "py", MSK_Q_LENGTH }, { "pz", MSK_Q_LENGTH },
		{ "cx", MSK_Q_LENGTH }, { "cy", MSK_Q_LENGTH }, { "cz", MSK_Q_LENGTH },
		{ "prx", MSK_Q_ANGLE }, { "pry", MSK_Q_ANGLE }, { "prz", MSK_Q_ANGLE },
		{ "crx", MSK_Q_ANGLE }, { "cry", MSK_Q_ANGLE }, { "crz", MSK_Q_ANGLE },
		{ "tx", MSK_Q_LENGTH }, { "ty", MSK_Q_LENGTH }, { "tz", MSK_Q_LENGTH },
		{ "rx", MSK_Q_ANGLE }, { "ry", MSK_Q_ANGLE }, { "rz", MSK_Q_ANGLE },
		{ "r1", MSK_Q_LENGTH }, { "r2", MSK_Q_LENGTH }, { "r3", MSK_Q_LENGTH },
		{ "x", MSK_Q_LENGTH }, { "y", MSK_Q_LENGTH }, { "z", MSK_Q_LENGTH },
		{ "lopt", MSK_Q_LENGTH }, { "lts", MSK_Q_LENGTH }, { "lmt_max", MSK_Q_LENGTH }, { "lr", MSK_Q_LENGTH },
		{ "pcsa", MSK_Q_AREA }, { "f0", MSK_Q_FORCE }, { "k", MSK_Q_FORCE }, { "force5", MSK_Q_FORCE },
		{ "pennation", MSK_Q_ANGLE }, { "vmax", MSK_Q_FIBRESPEED },
		{ "tau_act", MSK_Q_TIME }, { "tau_deact", MSK_Q_TIME },
		{ "amin", MSK_Q_FRACTION }, { "slow_frac", MSK_Q_FRACTION }, { "u_rec", MSK_Q_FRACTION },
		{ "er", MSK_Q_FRACTION }, { "el", MSK_Q_FRACTION }, { "damping", MSK_Q_FRACTION },
		{ "radius", MSK_Q_LENGTH }, { "stiffness", MSK_Q_STRESS }, { "dissipation", MSK_Q_INVSPEED },
		{ "mu_v", MSK_Q_INVSPEED }, { "vt", MSK_Q_SPEED },
	};
	size_t i;
	for (i = 0; i < sizeof tab / sizeof tab[0]; i++) if (!strcmp(name, tab[i].n)) return tab[i].kind;
	return MSK_Q_ANY;
}

typedef struct ctx {
	const char *dir;
	msk_model *m;
	msk_msgs *warn;
	msk_err *err;
	msk_tab *t;       /* current table */
	char path[1024];
	double sigma;     /* specific tension, N/m^2 */
	int allseg;       /* model.tsv wrap_segments: 1 = all (every crossing segment wraps) */
	int nerr;
} ctx;

static int open_tab(ctx *c, const char *file, int required)
{
	FILE *fp;
	msk_tab_free(c->t);
	c->t = NULL;
	snprintf(c->path, sizeof c->path, "%s/%s", c->dir, file);
	fp = fopen(c->path, "r");
	if (!fp) {
		if (!required) return 1;
		return msk_err_set(c->err, MSK_EIO, c->path, 0, 0, "cannot open (required table)");
	}
	{
		int rc = msk_tab_read_fp(fp, c->path, &c->t, c->err);
		fclose(fp);
		return rc;
	}
}

static int col(ctx *c, const char *name, int *k)
{
	return msk_tab_need(c->t, name, k, c->err);
}

static int opt_col(ctx *c, const char *name) { return msk_tab_col(c->t, name); }

/* number in SI: the column's unit, of the kind the column holds, converts it */
static int si(ctx *c, long r, int k, double *v)
{
	int rc = msk_tab_expect(c->t, k, col_kind(c->t->name[k]), c->err);
	if (rc) return rc;
	return msk_tab_num(c->t, r, k, 0, v, c->err);
}

static int sis(ctx *c, long r, const int *k, double *v, int n)
{
	int i, rc;
	for (i = 0; i < n; i++) if ((rc = si(c, r, k[i], &v[i]))) return rc;
	return 0;
}

static int cols(ctx *c, const char *const *names, int *k, int n)
{
	int i, rc;
	for (i = 0; i < n; i++) if ((rc = col(c, names[i], &k[i]))) return rc;
	return 0;
}

static int rowerr(ctx *c, long r, int k, int code, const char *fmt, ...)
	__attribute__((format(printf, 5, 6)));
static int rowerr(ctx *c, long r, int k, int code, const char *fmt, ...)
{
	char buf[512];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	return msk_err_set(c->err, code, c->t->file, c->t->line[r], k >= 0 ? k + 1 : 0, "%s", buf);
}

/* a rule of lib/valid.c broken by row r: the message at the column the rule
 * concerns (when the current table has it) */
static int rule(ctx *c, long r, const msk_why *w)
{
	int k = w->field ? msk_tab_col(c->t, w->field) : -1;
	return rowerr(c, r, k, MSK_ERANGE, "%s", w->msg);
}

static int name_cell(ctx *c, long r, int k, char *out, size_t n)
{
	const char *s = msk_tab_str(c->t, r, k);
	msk_why w;
	if (msk_model_valid_name(s, &w)) return rowerr(c, r, k, MSK_EPARSE, "%s", w.msg);
	if (strlen(s) >= n) return rowerr(c, r, k, MSK_EPARSE, "name '%s' too long", s);
	snprintf(out, n, "%s", s);
	return 0;
}

static int lookup(ctx *c, long r, int k, int kind, int *idx)
{
	const char *s = msk_tab_str(c->t, r, k);
	static const char *what[] = { "body", "coordinate", "wrap surface", "joint", "muscle" };
	if (!strcmp(s, "-")) { *idx = -1; return 0; }
	*idx = kind == 0 ? msk_model_body(c->m, s) : kind == 1 ? msk_model_coord(c->m, s) :
	       kind == 2 ? msk_model_wrapobj(c->m, s) : kind == 3 ? msk_model_joint(c->m, s) :
	       msk_model_muscle(c->m, s);
	if (*idx < 0) {
		if (kind == 4 && msk_model_ligament(c->m, s) >= 0) return 0;
		return rowerr(c, r, k, MSK_ENOTFOUND, "unknown %s '%s'", what[kind], s);
	}
	return 0;
}

/* function cell: "-" | identity | const V | linear A B | poly C0 .. | spline X:Y .. | simm .. | pwlinear .. */
static int parse_fn(ctx *c, long r, int k, msk_fn *f)
{
	const char *s = msk_tab_str(c->t, r, k);
	char *dup = strdup(s), *save = NULL, *w;
	double *x = NULL, *y = NULL;
	int n = 0, cap = 0, type = -1, rc = 0;
	if (!dup) return MSK_ENOMEM;
	w = strtok_r(dup, " ", &save);
	if (!w || !strcmp(w, "-")) { free(dup); msk_fn_clear(f); return msk_fn_set(f, MSK_FN_CONST, 1, NULL, (double[]){ 0 }); }
	if (!strcmp(w, "identity")) { free(dup); return msk_fn_set(f, MSK_FN_LINEAR, 2, NULL, (double[]){ 1, 0 }); }
	if (!strcmp(w, "const")) type = MSK_FN_CONST;
	else if (!strcmp(w, "linear")) type = MSK_FN_LINEAR;
	else if (!strcmp(w, "poly")) type = MSK_FN_POLY;
	else if (!strcmp(w, "spline")) type = MSK_FN_SPLINE;
	else if (!strcmp(w, "simm")) type = MSK_FN_SIMM;
	else if (!strcmp(w, "pwlinear")) type = MSK_FN_PWLINEAR;
	else { rc = rowerr(c, r, k, MSK_EPARSE, "column '%s': unknown function '%s'", c->t->name[k], w); goto out; }
	while ((w = strtok_r(NULL, " ", &save))) {
		char *end;
		if (n >= cap) {
			cap = cap ? cap * 2 : 16;
			x = realloc(x, sizeof(double) * (size_t)cap);
			y = realloc(y, sizeof(double) * (size_t)cap);
			if (!x || !y) { rc = MSK_ENOMEM; goto out; }
		}
		if (type == MSK_FN_SPLINE || type == MSK_FN_SIMM || type == MSK_FN_PWLINEAR) {
			x[n] = strtod(w, &end);
			if (*end != ':' || end == w) { rc = rowerr(c, r, k, MSK_EPARSE, "column '%s': bad knot '%s' (want X:Y)", c->t->name[k], w); goto out; }
			w = end + 1;
		}
		y[n] = strtod(w, &end);
		if (*end || end == w || !isfinite(y[n])) { rc = rowerr(c, r, k, MSK_EPARSE, "column '%s': bad number '%s'", c->t->name[k], w); goto out; }
		n++;
	}
	rc = msk_fn_set(f, type, n, x, y);
	if (rc == MSK_EINVAL) rc = rowerr(c, r, k, MSK_EPARSE, "column '%s': wrong number of values for '%s'", c->t->name[k], s);
	else if (rc == MSK_ERANGE) rc = rowerr(c, r, k, MSK_EPARSE, "column '%s': knots must increase", c->t->name[k]);
out:
	free(dup); free(x); free(y);
	return rc;
}

static int flag_cell(ctx *c, long r, int k, int *v)
{
	const char *s = msk_tab_str(c->t, r, k);
	if (!strcmp(s, "1") || !strcmp(s, "yes") || !strcmp(s, "true")) { *v = 1; return 0; }
	if (!strcmp(s, "0") || !strcmp(s, "no") || !strcmp(s, "false") || !strcmp(s, "-")) { *v = 0; return 0; }
	return rowerr(c, r, k, MSK_EPARSE, "column '%s': expected 0 or 1, found '%s'", c->t->name[k], s);
}

static int dup_name(ctx *c, long r, int k, int exists, const char *what, const char *name)
{
	if (exists >= 0) return rowerr(c, r, k, MSK_EPARSE, "duplicate %s '%s'", what, name);
	return 0;
}

static int positive(ctx *c, long r, int k, double v, const char *what)
{
	if (!(v > 0)) return rowerr(c, r, k, MSK_ERANGE, "%s must be positive (found %s)", what, msk_num(v).s);
	return 0;
}

/* ---- tables ---- */
static int read_model_tsv(ctx *c)
{
	int rc = open_tab(c, "model.tsv", 0), kk, kv;
	long r;
	if (rc == 1) return 0;
	if (rc) return rc;
	if ((rc = col(c, "key", &kk)) || (rc = col(c, "value", &kv))) return rc;
	for (r = 0; r < c->t->nrow; r++) {
		const char *key = msk_tab_str(c->t, r, kk);
		double v;
		if (!strcmp(key, "name")) snprintf(c->m->name, sizeof c->m->name, "%s", msk_tab_str(c->t, r, kv));
		else if (!strncmp(key, "gravity_", 8) && key[8] >= 'x' && key[8] <= 'z' && !key[9]) {
			msk_why w;
			if ((rc = msk_tab_num(c->t, r, kv, 0, &v, c->err))) return rc;
			c->m->gravity[key[8] - 'x'] = v;
			if (msk_model_valid_gravity(c->m->gravity, &w)) { w.field = "value"; return rule(c, r, &w); }
		} else if (!strcmp(key, "wrap_segments")) {
			const char *v = msk_tab_str(c->t, r, kv);
			if (!strcmp(v, "first")) c->allseg = 0;
			else if (!strcmp(v, "all")) c->allseg = 1;
			else return rowerr(c, r, kv, MSK_EPARSE, "wrap_segments must be first or all, found '%s'", v);
		} else if (!strcmp(key, "specific_tension")) {
			if ((rc = msk_tab_num(c->t, r, kv, 0, &v, c->err))) return rc;
			if ((rc = positive(c, r, kv, v, "specific_tension"))) return rc;
			c->sigma = v * 1e4;   /* N/cm^2 */
		}
	}
	return 0;
}

static int read_bodies(ctx *c)
{
	static const char *cn[] = { "mass", "com_x", "com_y", "com_z", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz" };
	int rc = open_tab(c, "bodies.tsv", 1), kn, k[10];
	long r;
	if (rc) return rc;
	if ((rc = col(c, "name", &kn)) || (rc = cols(c, cn, k, 10))) return rc;
	for (r = 0; r < c->t->nrow; r++) {
		msk_body b;
		double v[10];
		memset(&b, 0, sizeof b);
		b.joint = -1;
		if ((rc = name_cell(c, r, kn, b.name, sizeof b.name))) return rc;
		if ((rc = dup_name(c, r, kn, msk_model_body(c->m, b.name), "body", b.name))) return rc;
		if ((rc = sis(c, r, k, v, 10))) return rc;
		if ((rc = positive(c, r, k[0], v[0], "mass"))) return rc;
		if ((rc = positive(c, r, k[4], v[4], "Ixx")) || (rc = positive(c, r, k[5], v[5], "Iyy")) ||
		    (rc = positive(c, r, k[6], v[6], "Izz"))) return rc;
		b.mass = v[0];
		memcpy(b.com, v + 1, sizeof b.com);
		memcpy(b.inertia, v + 4, sizeof b.inertia);
		{ msk_why w; if (msk_model_valid_body(&b, &w)) return rule(c, r, &w); }
		if (msk_model_add_body(c->m, &b) < 0) return MSK_ENOMEM;
	}
	return 0;
}

static int read_joints(ctx *c)
{
	static const char *cn[] = { "px", "py", "pz", "prx", "pry", "prz", "cx", "cy", "cz", "crx", "cry", "crz" };
	int rc = open_tab(c, "joints.tsv", 1), kn, kk, kp, kc, k[12];
	long r;
	if (rc) return rc;
	if ((rc = col(c, "name", &kn)) || (rc = col(c, "kind", &kk)) || (rc = col(c, "parent", &kp)) ||
	    (rc = col(c, "child", &kc)) || (rc = cols(c, cn, k, 12))) return rc;
	for (r = 0; r < c->t->nrow; r++) {
		msk_joint j;
		double v[12];
		int a;
		memset(&j, 0, sizeof j);
		if ((rc = name_cell(c, r, kn, j.name, sizeof j.name))) return rc;
		if ((rc = dup_name(c, r, kn, msk_model_joint(c->m, j.name), "joint", j.name))) return rc;
		if ((rc = name_cell(c, r, kk, j.kind, sizeof j.kind))) return rc;
		if ((rc = lookup(c, r, kp, 0, &j.parent)) || (rc = lookup(c, r, kc, 0, &j.child))) return rc;
		if (j.parent < 0 || j.child <= 0) return rowerr(c, r, kc, MSK_EPARSE, "a joint needs a parent and a child body");
		if (c->m->body[j.child].joint >= 0)
			return rowerr(c, r, kc, MSK_EPARSE, "body '%s' already has a parent joint", c->m->body[j.child].name);
		if (j.parent >= j.child)
			return rowerr(c, r, kp, MSK_EPARSE, "parent '%s' must come before child '%s' in bodies.tsv",
			              c->m->body[j.parent].name, c->m->body[j.child].name);
		if ((rc = sis(c, r, k, v, 12))) return rc;
		memcpy(j.p_loc, v, 3 * sizeof(double));
		memcpy(j.p_ori, v + 3, 3 * sizeof(double));
		memcpy(j.c_loc, v + 6, 3 * sizeof(double));
		memcpy(j.c_ori, v + 9, 3 * sizeof(double));
		for (a = 0; a < 6; a++) {
			j.ax[a].axis[a % 3] = 1;
			j.ax[a].coord = -1;
			j.ax[a].fn.type = MSK_FN_CONST;
			j.ax[a].fn.scale = 1;
		}
		if (msk_model_add_joint(c->m, &j) < 0) return MSK_ENOMEM;
	}
	{
		int b;
		for (b = 1; b < c->m->nbody; b++)
			if (c->m->body[b].joint < 0)
				return msk_err_set(c->err, MSK_EPARSE, c->path, 0, 0, "body '%s' has no joint", c->m->body[b].name);
	}
	return 0;
}

static int read_coords2(ctx *c)
{
	int rc = open_tab(c, "coords.tsv", 1), kn, kj, kt, ku, klo, khi, kd, kl, kc, kf, kfn;
	long r;
	if (rc) return rc;
	if ((rc = col(c, "name", &kn)) || (rc = col(c, "joint", &kj)) || (rc = col(c, "type", &kt)) ||
	    (rc = col(c, "unit", &ku)) || (rc = col(c, "min", &klo)) || (rc = col(c, "max", &khi)) ||
	    (rc = col(c, "default", &kd)) || (rc = col(c, "locked", &kl)) || (rc = col(c, "clamped", &kc)) ||
	    (rc = col(c, "follows", &kf)) || (rc = col(c, "function", &kfn))) return rc;
	/* declare all names first (a coupler may follow a later row) */
	for (r = 0; r < c->t->nrow; r++) {
		msk_coord q;
		const char *type;
		double f;
		memset(&q, 0, sizeof q);
		q.indep = -1;
		if ((rc = name_cell(c, r, kn, q.name, sizeof q.name))) return rc;
		if ((rc = dup_name(c, r, kn, msk_model_coord(c->m, q.name), "coordinate", q.name))) return rc;
		if ((rc = lookup(c, r, kj, 3, &q.joint))) return rc;
		if (q.joint < 0) return rowerr(c, r, kj, MSK_EPARSE, "coordinate needs a joint");
		type = msk_tab_str(c->t, r, kt);
		if (!strcmp(type, "rot")) q.type = MSK_COORD_ROT;
		else if (!strcmp(type, "trans")) q.type = MSK_COORD_TRANS;
		else return rowerr(c, r, kt, MSK_EPARSE, "type must be rot or trans, found '%s'", type);
		if ((rc = msk_unit_factor(msk_tab_str(c->t, r, ku), q.type == MSK_COORD_ROT ? MSK_Q_ANGLE : MSK_Q_LENGTH, &f)))
			return rowerr(c, r, ku, MSK_EPARSE, rc == MSK_EINVAL ? "unit '%s' is not a%s" : "unknown unit '%s'%s",
			              msk_tab_str(c->t, r, ku), rc != MSK_EINVAL ? "" : q.type == MSK_COORD_ROT ? "n angle" : " length");
		if ((rc = msk_tab_num(c->t, r, klo, 0, &q.lo, c->err)) || (rc = msk_tab_num(c->t, r, khi, 0, &q.hi, c->err)) ||
		    (rc = msk_tab_num(c->t, r, kd, 0, &q.def, c->err))) return rc;
		q.lo *= f; q.hi *= f; q.def *= f;
		if (!(q.lo <= q.hi)) return rowerr(c, r, klo, MSK_ERANGE, "min > max");
		if (q.def < q.lo - 1e-12 || q.def > q.hi + 1e-12)
			return rowerr(c, r, kd, MSK_ERANGE, "default outside [min, max]");
		if ((rc = flag_cell(c, r, kl, &q.locked)) || (rc = flag_cell(c, r, kc, &q.clamped))) return rc;
		q.couple.type = MSK_FN_CONST;
		q.couple.scale = 1;
		{ msk_why w; if (msk_model_valid_coord(&q, &w)) return rule(c, r, &w); }
		if (msk_model_add_coord(c->m, &q) < 0) return MSK_ENOMEM;
	}
	for (r = 0; r < c->t->nrow; r++) {
		msk_coord *q = &c->m->coord[r];
		if ((rc = lookup(c, r, kf, 1, &q->indep))) return rc;
		if (q->indep >= 0) {
			if (c->m->coord[q->indep].indep >= 0)
				return rowerr(c, r, kf, MSK_EPARSE, "'%s' follows a coordinate that itself follows another", q->name);
			if ((rc = parse_fn(c, r, kfn, &q->couple))) return rc;
			{ msk_why w; if (msk_model_valid_coord(q, &w)) return rule(c, r, &w); }
		}
	}
	return 0;
}

static int read_axes(ctx *c)
{
	int rc = open_tab(c, "axes.tsv", 1), kj, ka, kx, ky, kz, kc, kf;
	long r;
	if (rc) return rc;
	if ((rc = col(c, "joint", &kj)) || (rc = col(c, "axis", &ka)) || (rc = col(c, "ax", &kx)) ||
	    (rc = col(c, "ay", &ky)) || (rc = col(c, "az", &kz)) || (rc = col(c, "coord", &kc)) ||
	    (rc = col(c, "function", &kf))) return rc;
	for (r = 0; r < c->t->nrow; r++) {
		int j, a, ci;
		const char *an = msk_tab_str(c->t, r, ka);
		msk_taxis *ax;
		double v[3], n;
		if ((rc = lookup(c, r, kj, 3, &j))) return rc;
		if (j < 0) return rowerr(c, r, kj, MSK_EPARSE, "axis needs a joint");
		if ((an[0] != 'r' && an[0] != 't') || an[1] < '1' || an[1] > '3' || an[2])
			return rowerr(c, r, ka, MSK_EPARSE, "axis must be r1 r2 r3 t1 t2 t3, found '%s'", an);
		a = (an[0] == 't') * 3 + (an[1] - '1');
		ax = &c->m->joint[j].ax[a];
		if ((rc = msk_tab_num(c->t, r, kx, 0, &v[0], c->err)) || (rc = msk_tab_num(c->t, r, ky, 0, &v[1], c->err)) ||
		    (rc = msk_tab_num(c->t, r, kz, 0, &v[2], c->err))) return rc;
		n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
		if (n < 1e-12) return rowerr(c, r, kx, MSK_ERANGE, "zero axis");
		ax->axis[0] = v[0] / n; ax->axis[1] = v[1] / n; ax->axis[2] = v[2] / n;
		if ((rc = lookup(c, r, kc, 1, &ci))) return rc;
		ax->coord = ci;
		if ((rc = parse_fn(c, r, kf, &ax->fn))) return rc;
		if (ci >= 0 && c->m->coord[ci].joint != j)
			return rowerr(c, r, kc, MSK_EPARSE, "coordinate '%s' belongs to joint '%s'", c->m->coord[ci].name,
			              c->m->joint[c->m->coord[ci].joint].name);
	}
	for (r = c->t->nrow - 1; r >= 0; r--) {   /* each joint at its last axis row */
		int j = msk_model_joint(c->m, msk_tab_str(c->t, r, kj));
		long r2;
		msk_why w;
		for (r2 = r + 1; r2 < c->t->nrow; r2++) if (msk_model_joint(c->m, msk_tab_str(c->t, r2, kj)) == j) break;
		if (r2 == c->t->nrow && msk_model_valid_joint(c->m, &c->m->joint[j], &w)) return rule(c, r, &w);
	}
	return 0;
}

static int read_wraps(ctx *c)
{
	static const char *cn[] = { "tx", "ty", "tz", "rx", "ry", "rz", "r1", "r2", "r3" };
	int rc = open_tab(c, "wraps.tsv", 0), kn, kt, kb, kq, k[9];
	long r;
	if (rc == 1) return 0;
	if (rc) return rc;
	if ((rc = col(c, "name", &kn)) || (rc = col(c, "type", &kt)) || (rc = col(c, "body", &kb)) ||
	    (rc = col(c, "quadrant", &kq)) || (rc = cols(c, cn, k, 9))) return rc;
	for (r = 0; r < c->t->nrow; r++) {
		msk_wrap w;
		double v[9];
		const char *t, *q;
		int nd, i;
		memset(&w, 0, sizeof w);
		if ((rc = name_cell(c, r, kn, w.name, sizeof w.name))) return rc;
		if ((rc = dup_name(c, r, kn, msk_model_wrapobj(c->m, w.name), "wrap surface", w.name))) return rc;
		t = msk_tab_str(c->t, r, kt);
		if (!strcmp(t, "sphere")) { w.type = MSK_WRAP_SPHERE; nd = 1; }
		else if (!strcmp(t, "cylinder")) { w.type = MSK_WRAP_CYLINDER; nd = 2; }
		else if (!strcmp(t, "ellipsoid")) { w.type = MSK_WRAP_ELLIPSOID; nd = 3; }
		else if (!strcmp(t, "torus")) { w.type = MSK_WRAP_TORUS; nd = 2; }
		else return rowerr(c, r, kt, MSK_EPARSE, "unknown wrap type '%s'", t);
		if ((rc = lookup(c, r, kb, 0, &w.body))) return rc;
		if (w.body < 0) return rowerr(c, r, kb, MSK_EPARSE, "wrap surface needs a body");
		for (i = 0; i < 9; i++) {
			if (i >= 6 + nd && !strcmp(msk_tab_str(c->t, r, k[i]), "-")) { v[i] = 0; continue; }
			if ((rc = si(c, r, k[i], &v[i]))) return rc;
		}
		memcpy(w.trans, v, sizeof w.trans);
		memcpy(w.rot, v + 3, sizeof w.rot);
		memcpy(w.dim, v + 6, sizeof w.dim);
		for (i = 0; i < nd; i++)
			if ((rc = positive(c, r, k[6 + i], w.dim[i], "wrap dimension"))) return rc;
		if (w.type == MSK_WRAP_TORUS && !(w.dim[1] > w.dim[0]))
			return rowerr(c, r, k[7], MSK_ERANGE, "torus outer radius must exceed inner radius");
		q = msk_tab_str(c->t, r, kq);
		w.quad_axis = -1; w.quad_sign = 1;
		if (strcmp(q, "all") && strcmp(q, "-")) {
			const char *a = q;
			if (*a == '-') { w.quad_sign = -1; a++; } else if (*a == '+') a++;
			if ((*a != 'x' && *a != 'y' && *a != 'z') || a[1])
				return rowerr(c, r, kq, MSK_EPARSE, "quadrant must be all, x, -x, y, -y, z or -z, found '%s'", q);
			w.quad_axis = *a - 'x';
		}
		w.active = 1;
		{ msk_why y; if (msk_model_valid_wrap(&w, &y)) return rule(c, r, &y); }
		if (msk_model_add_wrap(c->m, &w) < 0) return MSK_ENOMEM;
	}
	return 0;
}

static int read_muscles(ctx *c)
{
	int rc = open_tab(c, "muscles.tsv", 1), kn, klo, kls, klm, kms, kpc, kf, kpen, kph;
	int kv, kta, ktd, kam, kdm, ksf, krc, kur;
	long r;
	if (rc) return rc;
	if ((rc = col(c, "name", &kn)) || (rc = col(c, "lopt", &klo)) || (rc = col(c, "lts", &kls)) ||
	    (rc = col(c, "lmt_max", &klm)) || (rc = col(c, "mass", &kms)) || (rc = col(c, "pcsa", &kpc)) ||
	    (rc = col(c, "f0", &kf)) || (rc = col(c, "pennation", &kpen))) return rc;
	kph = opt_col(c, "placeholder");
	kv = opt_col(c, "vmax"); kta = opt_col(c, "tau_act"); ktd = opt_col(c, "tau_deact");
	kam = opt_col(c, "amin"); kdm = opt_col(c, "damping"); ksf = opt_col(c, "slow_frac");
	krc = opt_col(c, "recruit"); kur = opt_col(c, "u_rec");
	for (r = 0; r < c->t->nrow; r++) {
		msk_muscle u;
		memset(&u, 0, sizeof u);
		msk_muscle_defaults(&u);
		if ((rc = name_cell(c, r, kn, u.name, sizeof u.name))) return rc;
		if ((rc = dup_name(c, r, kn, msk_model_muscle(c->m, u.name), "muscle", u.name))) return rc;
		u.side = side_of(u.name);
		base_of(u.name, u.base, sizeof u.base);
		if ((rc = si(c, r, klo, &u.lopt)) || (rc = si(c, r, kls, &u.lts)) || (rc = si(c, r, klm, &u.lmt_max)) ||
		    (rc = si(c, r, kms, &u.mass)) || (rc = si(c, r, kpc, &u.pcsa)) || (rc = si(c, r, kf, &u.f0)) ||
		    (rc = si(c, r, kpen, &u.alpha0))) return rc;
		if (kph >= 0 && (rc = flag_cell(c, r, kph, &u.placeholder))) return rc;
		/* the tables give mass, PCSA and the maximum MT length (the
		 * rules allow 0 = unknown for imported models) */
		if ((rc = positive(c, r, kms, u.mass, "mass")) || (rc = positive(c, r, kpc, u.pcsa, "PCSA")) ||
		    (rc = positive(c, r, klm, u.lmt_max, "maximum MT length"))) return rc;
		if (kv >= 0 && (rc = si(c, r, kv, &u.vmax))) return rc;
		if (kta >= 0 && (rc = si(c, r, kta, &u.tau_act))) return rc;
		if (ktd >= 0 && (rc = si(c, r, ktd, &u.tau_deact))) return rc;
		if (kam >= 0 && (rc = si(c, r, kam, &u.amin))) return rc;
		if (kdm >= 0 && (rc = si(c, r, kdm, &u.damping))) return rc;
		if (ksf >= 0 && (rc = si(c, r, ksf, &u.slow_frac))) return rc;
		if (kur >= 0 && (rc = si(c, r, kur, &u.u_rec))) return rc;
		if (krc >= 0) {
			const char *s = msk_tab_str(c->t, r, krc);
			if (!strcmp(s, "natural")) u.recruit = MSK_RECRUIT_NATURAL;
			else if (!strcmp(s, "fes")) u.recruit = MSK_RECRUIT_FES;
			else return rowerr(c, r, krc, MSK_EPARSE, "recruit must be natural or fes, found '%s'", s);
		}
		/* checks that only warn */
		{
			double fs = u.pcsa * c->sigma, rel = fabs(u.f0 - fs) / fs;
			if (rel > 0.05)
				msk_msgs_add(c->warn, "%s:%ld: %s: F0 %.6g N differs from PCSA x %.3g N/cm^2 = %.4g N by %.0f %%",
				             c->t->file, c->t->line[r], u.name, u.f0, c->sigma * 1e-4, fs, 100 * rel);
		}
		{ msk_why w; if (msk_model_valid_muscle(&u, &w)) return rule(c, r, &w); }
		u.p0 = u.np = u.w0 = u.nw = 0;
		if (msk_model_add_muscle(c->m, &u) < 0) return MSK_ENOMEM;
	}
	return 0;
}


/* fibres.tsv (optional): per-muscle fibre-type and recruitment parameters
 * (Virtual Muscle style, see fesgen(1)): slow_frac, and optionally u_rec and
 * recruit; muscles not listed keep the defaults. */
static int read_fibres(ctx *c)
{
	int rc = open_tab(c, "fibres.tsv", 0), km, ks, ku, kr;
	long r;
	if (rc == 1) return 0;
	if (rc) return rc;
	if ((rc = col(c, "muscle", &km)) || (rc = col(c, "slow_frac", &ks))) return rc;
	ku = opt_col(c, "u_rec");
	kr = opt_col(c, "recruit");
	for (r = 0; r < c->t->nrow; r++) {
		int mi;
		msk_muscle *u;
		if ((rc = lookup(c, r, km, 4, &mi))) return rc;
		if (mi < 0) return rowerr(c, r, km, MSK_EPARSE, "fibre row needs a muscle");
		u = &c->m->mus[mi];
		if ((rc = si(c, r, ks, &u->slow_frac))) return rc;
		if (ku >= 0 && (rc = si(c, r, ku, &u->u_rec))) return rc;
		if (kr >= 0) {
			const char *s = msk_tab_str(c->t, r, kr);
			if (!strcmp(s, "natural")) u->recruit = MSK_RECRUIT_NATURAL;
			else if (!strcmp(s, "fes")) u->recruit = MSK_RECRUIT_FES;
			else return rowerr(c, r, kr, MSK_EPARSE, "recruit must be natural or fes, found '%s'", s);
		}
		{ msk_why w; if (msk_model_valid_muscle(u, &w)) return rule(c, r, &w); }
	}
	return 0;
}

static int read_ligaments(ctx *c)
{
	int rc = open_tab(c, "ligaments.tsv", 0), kn, kk, klr, ker, kf5, kel;
	long r;
	if (rc == 1) return 0;
	if (rc) return rc;
	if ((rc = col(c, "name", &kn)) || (rc = col(c, "k", &kk)) || (rc = col(c, "lr", &klr)) ||
	    (rc = col(c, "er", &ker))) return rc;
	kf5 = opt_col(c, "force5");
	kel = opt_col(c, "el");
	for (r = 0; r < c->t->nrow; r++) {
		msk_ligament l;
		memset(&l, 0, sizeof l);
		if ((rc = name_cell(c, r, kn, l.name, sizeof l.name))) return rc;
		if ((rc = dup_name(c, r, kn, msk_model_ligament(c->m, l.name), "ligament", l.name))) return rc;
		if (msk_model_muscle(c->m, l.name) >= 0) return rowerr(c, r, kn, MSK_EPARSE, "'%s' is already a muscle", l.name);
		l.side = side_of(l.name);
		base_of(l.name, l.base, sizeof l.base);
		if ((rc = si(c, r, kk, &l.k)) || (rc = si(c, r, klr, &l.lr)) || (rc = si(c, r, ker, &l.er))) return rc;
		l.el = 0.03;
		if (kel >= 0 && (rc = si(c, r, kel, &l.el))) return rc;
		if ((rc = positive(c, r, kk, l.k, "stiffness")) || (rc = positive(c, r, klr, l.lr, "reference length")) ||
		    (rc = positive(c, r, kel >= 0 ? kel : kk, l.el, "transition strain"))) return rc;
		if (!(l.er > -1)) return rowerr(c, r, ker, MSK_ERANGE, "reference strain must exceed -1 (zero-load length = lr/(1+er) must be positive)");
		l.l0 = l.lr / (1 + l.er);     /* eq. 5 */
		if (kf5 >= 0) {               /* Table 5's last column: eq. 4 at 5 % strain */
			double f5, e = 0.05, f = e <= 2 * l.el ? 0.25 * l.k * e * e / l.el : l.k * (e - l.el);
			if ((rc = si(c, r, kf5, &f5))) return rc;
			if (fabs(f5 - f) > 0.01 * f + 0.01)
				msk_msgs_add(c->warn, "%s:%ld: %s: force at 5 %% strain %.4g N does not follow eq. 4 (%.4g N)",
				             c->t->file, c->t->line[r], l.name, f5, f);
		}
		{ msk_why w; if (msk_model_valid_ligament(&l, &w)) return rule(c, r, &w); }
		if (msk_model_add_ligament(c->m, &l) < 0) return MSK_ENOMEM;
	}
	return 0;
}

/* paths.tsv / lpaths.tsv: rows grouped per element, points in order */
typedef struct prow { long r; int elem, kind, point; } prow;

static int cmp_prow(const void *a, const void *b)
{
	const prow *x = a, *y = b;
	if (x->kind != y->kind) return x->kind - y->kind;
	if (x->elem != y->elem) return x->elem - y->elem;
	return x->point - y->point;
}

static int read_paths(ctx *c, const char *file, int required)
{
	int rc = open_tab(c, file, required), ke, kp, kb, kx, ky, kz, kt, kc, klo, khi, kfx, kfy, kfz;
	long r, nr;
	prow *rows;
	if (rc == 1) return 0;
	if (rc) return rc;
	if ((rc = col(c, "element", &ke)) || (rc = col(c, "point", &kp)) || (rc = col(c, "body", &kb)) ||
	    (rc = col(c, "x", &kx)) || (rc = col(c, "y", &ky)) || (rc = col(c, "z", &kz)) ||
	    (rc = col(c, "type", &kt))) return rc;
	kc = opt_col(c, "coord"); klo = opt_col(c, "lo"); khi = opt_col(c, "hi");
	kfx = opt_col(c, "fx"); kfy = opt_col(c, "fy"); kfz = opt_col(c, "fz");
	nr = c->t->nrow;
	rows = calloc((size_t)(nr ? nr : 1), sizeof *rows);
	if (!rows) return MSK_ENOMEM;
	for (r = 0; r < nr; r++) {
		const char *e = msk_tab_str(c->t, r, ke);
		long pt;
		rows[r].r = r;
		rows[r].kind = 0;
		rows[r].elem = msk_model_muscle(c->m, e);
		if (rows[r].elem < 0) { rows[r].kind = 1; rows[r].elem = msk_model_ligament(c->m, e); }
		if (rows[r].elem < 0) { rc = rowerr(c, r, ke, MSK_ENOTFOUND, "unknown muscle or ligament '%s'", e); goto out; }
		if ((rc = msk_tab_int(c->t, r, kp, &pt, c->err))) goto out;
		if (pt < 1 || pt > 1000) { rc = rowerr(c, r, kp, MSK_ERANGE, "point number must be 1..1000"); goto out; }
		rows[r].point = (int)pt;
	}
	qsort(rows, (size_t)nr, sizeof *rows, cmp_prow);
	for (r = 0; r < nr; r++) {
		long rr = rows[r].r;
		msk_ppoint p;
		const char *t;
		int *p0, *np, k;
		if (r > 0 && rows[r].kind == rows[r - 1].kind && rows[r].elem == rows[r - 1].elem) {
			if (rows[r].point == rows[r - 1].point) { rc = rowerr(c, rr, kp, MSK_EPARSE, "duplicate point %d", rows[r].point); goto out; }
			if (rows[r].point != rows[r - 1].point + 1) { rc = rowerr(c, rr, kp, MSK_EPARSE, "point %d follows point %d (numbers must run 1, 2, 3 ...)", rows[r].point, rows[r - 1].point); goto out; }
		} else if (rows[r].point != 1) { rc = rowerr(c, rr, kp, MSK_EPARSE, "first point must be 1, found %d", rows[r].point); goto out; }
		if (rows[r].kind == 0) { p0 = &c->m->mus[rows[r].elem].p0; np = &c->m->mus[rows[r].elem].np; }
		else { p0 = &c->m->lig[rows[r].elem].p0; np = &c->m->lig[rows[r].elem].np; }
		if (*np > 0 && *p0 + *np != c->m->npt) { rc = rowerr(c, rr, ke, MSK_EPARSE, "path points of '%s' are given in two files", msk_tab_str(c->t, rr, ke)); goto out; }
		memset(&p, 0, sizeof p);
		p.coord = -1;
		for (k = 0; k < 3; k++) { p.mcoord[k] = -1; p.mfn[k].scale = 1; }
		if ((rc = lookup(c, rr, kb, 0, &p.body))) goto out;
		if (p.body < 0) { rc = rowerr(c, rr, kb, MSK_EPARSE, "path point needs a body"); goto out; }
		if ((rc = si(c, rr, kx, &p.loc[0])) || (rc = si(c, rr, ky, &p.loc[1])) || (rc = si(c, rr, kz, &p.loc[2]))) goto out;
		t = msk_tab_str(c->t, rr, kt);
		if (!strcmp(t, "fixed")) p.type = MSK_PT_FIXED;
		else if (!strcmp(t, "conditional")) p.type = MSK_PT_COND;
		else if (!strcmp(t, "moving")) p.type = MSK_PT_MOVING;
		else { rc = rowerr(c, rr, kt, MSK_EPARSE, "type must be fixed, conditional or moving, found '%s'", t); goto out; }
		if (p.type != MSK_PT_FIXED) {
			if (kc < 0) { rc = rowerr(c, rr, kt, MSK_EPARSE, "%s point needs a 'coord' column", t); goto out; }
			if ((rc = lookup(c, rr, kc, 1, &p.coord))) goto out;
			if (p.coord < 0) { rc = rowerr(c, rr, kc, MSK_EPARSE, "%s point needs a coordinate", t); goto out; }
		}
		if (p.type == MSK_PT_COND) {
			double f;
			if (klo < 0 || khi < 0) { rc = rowerr(c, rr, kt, MSK_EPARSE, "conditional point needs 'lo' and 'hi' columns"); goto out; }
			if ((rc = msk_tab_num(c->t, rr, klo, 0, &p.lo, c->err)) || (rc = msk_tab_num(c->t, rr, khi, 0, &p.hi, c->err))) goto out;
			/* units: lo/hi in the header's unit for rotational coordinates, metres for translational */
			if (c->m->coord[p.coord].type == MSK_COORD_ROT) {
				int e = msk_unit_factor(c->t->unit[klo], MSK_Q_ANGLE, &f);
				if (e) { rc = rowerr(c, rr, klo, MSK_EPARSE, e == MSK_EINVAL ? "column 'lo[%s]': unit '%s' is not an angle" : "column 'lo[%s]': unknown unit '%s'", c->t->unit[klo], c->t->unit[klo]); goto out; }
				p.lo *= f; p.hi *= f;
			}
			if (!(p.lo <= p.hi)) { rc = rowerr(c, rr, klo, MSK_ERANGE, "lo > hi"); goto out; }
		}
		if (p.type == MSK_PT_MOVING) {
			int kf[3] = { kfx, kfy, kfz }, any = 0;
			for (k = 0; k < 3; k++) {
				if (kf[k] < 0 || !strcmp(msk_tab_str(c->t, rr, kf[k]), "-")) continue;
				if ((rc = parse_fn(c, rr, kf[k], &p.mfn[k]))) goto out;
				p.mcoord[k] = p.coord;
				any = 1;
			}
			if (!any) { rc = rowerr(c, rr, kt, MSK_EPARSE, "moving point needs at least one of fx, fy, fz"); goto out; }
		}
		{
			msk_why w;
			if (msk_model_valid_point(&p, &w)) {
				rc = rule(c, rr, &w);
				for (k = 0; k < 3; k++) msk_fn_clear(&p.mfn[k]);
				goto out;
			}
		}
		if (*np == 0) *p0 = c->m->npt;
		rc = msk_model_add_point(c->m, &p);
		for (k = 0; k < 3; k++) msk_fn_clear(&p.mfn[k]);
		if (rc < 0) goto out;
		rc = 0;
		(*np)++;
	}
out:
	free(rows);
	return rc;
}

static int read_pathwraps(ctx *c)
{
	int rc = open_tab(c, "pathwraps.tsv", 0), ke, kw, ko, km, klo, khi, ks;
	long r, nr;
	prow *rows;
	if (rc == 1) return 0;
	if (rc) return rc;
	if ((rc = col(c, "element", &ke)) || (rc = col(c, "wrap", &kw)) || (rc = col(c, "order", &ko))) return rc;
	km = opt_col(c, "method"); klo = opt_col(c, "range_lo"); khi = opt_col(c, "range_hi");
	ks = opt_col(c, "segments");
	nr = c->t->nrow;
	rows = calloc((size_t)(nr ? nr : 1), sizeof *rows);
	if (!rows) return MSK_ENOMEM;
	for (r = 0; r < nr; r++) {
		const char *e = msk_tab_str(c->t, r, ke);
		long o;
		rows[r].r = r;
		rows[r].elem = msk_model_muscle(c->m, e);
		if (rows[r].elem < 0) { rows[r].kind = 1; rows[r].elem = msk_model_ligament(c->m, e); }
		if (rows[r].elem < 0) { rc = rowerr(c, r, ke, MSK_ENOTFOUND, "unknown muscle or ligament '%s'", e); goto out; }
		if ((rc = msk_tab_int(c->t, r, ko, &o, c->err))) goto out;
		rows[r].point = (int)o;
	}
	qsort(rows, (size_t)nr, sizeof *rows, cmp_prow);
	for (r = 0; r < nr; r++) {
		long rr = rows[r].r;
		msk_pathwrap q;
		int *w0, *nw;
		memset(&q, 0, sizeof q);
		if ((rc = lookup(c, rr, kw, 2, &q.wrap))) goto out;
		if (q.wrap < 0) { rc = rowerr(c, rr, kw, MSK_EPARSE, "path wrap needs a wrap surface"); goto out; }
		q.range[0] = q.range[1] = -1;
		q.allseg = c->allseg;
		if (ks >= 0) {
			const char *v = msk_tab_str(c->t, rr, ks);
			if (!strcmp(v, "first")) q.allseg = 0;
			else if (!strcmp(v, "all")) q.allseg = 1;
			else if (strcmp(v, "-")) { rc = rowerr(c, rr, ks, MSK_EPARSE, "segments must be first or all, found '%s'", v); goto out; }
		}
		if (km >= 0) {
			const char *s = msk_tab_str(c->t, rr, km);
			if (!strcmp(s, "hybrid") || !strcmp(s, "-")) q.method = 0;
			else if (!strcmp(s, "midpoint")) q.method = 1;
			else if (!strcmp(s, "axial")) q.method = 2;
			else { rc = rowerr(c, rr, km, MSK_EPARSE, "method must be hybrid, midpoint or axial, found '%s'", s); goto out; }
		}
		if (klo >= 0 && khi >= 0) {
			long a, b;
			if ((rc = msk_tab_int(c->t, rr, klo, &a, c->err)) || (rc = msk_tab_int(c->t, rr, khi, &b, c->err))) goto out;
			q.range[0] = (int)a; q.range[1] = (int)b;
		}
		if (rows[r].kind == 0) { w0 = &c->m->mus[rows[r].elem].w0; nw = &c->m->mus[rows[r].elem].nw; }
		else { w0 = &c->m->lig[rows[r].elem].w0; nw = &c->m->lig[rows[r].elem].nw; }
		if (*nw == 0) *w0 = c->m->npw;
		if (msk_model_add_pathwrap(c->m, &q) < 0) { rc = MSK_ENOMEM; goto out; }
		(*nw)++;
	}
out:
	free(rows);
	return rc;
}

static int groups_tab(ctx *c);
static int read_groups(ctx *c)
{
	int rc = open_tab(c, "groups.tsv", 0);
	if (rc == 1) return 0;
	if (rc) return rc;
	return groups_tab(c);
}

/* A groups table (group, muscle: the format of groups.tsv) added to a model
 * built or imported; a muscle the model lacks is file:line:col.  With
 * optional set, such a table adds nothing and returns 1 (the paper's Table 7
 * groups offered to an imported model that may not use Arnold's names). */
int msk_model_read_groups(msk_model *m, const char *file, int optional, msk_err *err)
{
	ctx c;
	FILE *fp;
	int rc, kg, km;
	long r;
	memset(&c, 0, sizeof c);
	c.m = m; c.err = err;
	if (!(fp = fopen(file, "r"))) return msk_err_set(err, MSK_EIO, file, 0, 0, "cannot open: %s", strerror(errno));
	rc = msk_tab_read_fp(fp, file, &c.t, err);
	fclose(fp);
	if (!rc && !(rc = col(&c, "group", &kg)) && !(rc = col(&c, "muscle", &km)))
		for (r = 0; r < c.t->nrow; r++) {
			const char *mn = msk_tab_str(c.t, r, km);
			if (msk_model_muscle(m, mn) >= 0) continue;
			rc = optional ? 1 : rowerr(&c, r, km, MSK_ENOTFOUND, "unknown muscle '%s' in model %s", mn, m->name);
			break;
		}
	if (!rc) rc = groups_tab(&c);
	msk_tab_free(c.t);
	return rc;
}

static int groups_tab(ctx *c)
{
	int rc, kg, km;
	long r;
	if ((rc = col(c, "group", &kg)) || (rc = col(c, "muscle", &km))) return rc;
	for (r = 0; r < c->t->nrow; r++) {
		const char *g = msk_tab_str(c->t, r, kg);
		const char *mn = msk_tab_str(c->t, r, km);
		char gname[MSK_NAME];
		int mi = msk_model_muscle(c->m, mn), gi, i;
		char side;
		if (mi < 0) return rowerr(c, r, km, MSK_ENOTFOUND, "unknown muscle '%s'", mn);
		side = c->m->mus[mi].side;
		if (side) snprintf(gname, sizeof gname, "%s_%c", g, side);
		else snprintf(gname, sizeof gname, "%s", g);
		gi = msk_model_group(c->m, gname);
		if (gi < 0 && (gi = msk_model_add_group(c->m, gname, 0, NULL)) < 0) return MSK_ENOMEM;
		for (i = 0; i < c->m->group[gi].n; i++)
			if (c->m->group[gi].mus[i] == mi) return rowerr(c, r, km, MSK_EPARSE, "'%s' listed twice in group '%s'", mn, g);
		{
			msk_group *gr = &c->m->group[gi];
			int *p = realloc(gr->mus, sizeof(int) * (size_t)(gr->n + 1));
			if (!p) return MSK_ENOMEM;
			gr->mus = p;
			gr->mus[gr->n++] = mi;
		}
	}
	return 0;
}

/* contact.tsv (optional): foot-ground contact spheres (lib/contact.c) */
static int read_contact(ctx *c)
{
	static const char *cn[] = { "x", "y", "z", "radius", "stiffness", "dissipation", "mu_s", "mu_d", "mu_v", "vt" };
	static const char *on[] = { "cf", "bd", "bv" };
	int rc = open_tab(c, "contact.tsv", 0), kn, kb, k[10], ko[3], i;
	long r;
	if (rc == 1) return 0;
	if (rc) return rc;
	if ((rc = col(c, "name", &kn)) || (rc = col(c, "body", &kb)) || (rc = cols(c, cn, k, 10))) return rc;
	for (i = 0; i < 3; i++) ko[i] = opt_col(c, on[i]);
	for (r = 0; r < c->t->nrow; r++) {
		msk_csphere sp;
		msk_contact_par *q = &sp.par;
		double v[10], w[3];
		msk_err e2;
		memset(&sp, 0, sizeof sp);
		if ((rc = name_cell(c, r, kn, sp.name, sizeof sp.name))) return rc;
		for (i = 0; i < c->m->nsphere; i++)
			if (!strcmp(c->m->sphere[i].name, sp.name)) return rowerr(c, r, kn, MSK_EPARSE, "duplicate contact sphere '%s'", sp.name);
		if ((rc = lookup(c, r, kb, 0, &sp.body))) return rc;
		if (sp.body <= 0) return rowerr(c, r, kb, MSK_EPARSE, "a contact sphere needs a body other than ground");
		if ((rc = sis(c, r, k, v, 10))) return rc;
		memcpy(sp.loc, v, sizeof sp.loc);
		sp.r = v[3];
		if ((rc = positive(c, r, k[3], sp.r, "contact sphere radius"))) return rc;
		msk_contact_par_default(q);
		for (i = 0; i < 3; i++)
			if (ko[i] >= 0 && (rc = si(c, r, ko[i], &w[i]))) return rc;
		q->stiffness = v[4]; q->dissipation = v[5]; q->mu_s = v[6]; q->mu_d = v[7]; q->mu_v = v[8]; q->vt = v[9];
		if (ko[0] >= 0) q->cf = w[0];
		if (ko[1] >= 0) q->bd = w[1];
		if (ko[2] >= 0) q->bv = w[2];
		if (msk_contact_par_check(q, &e2)) {
			static const char *const which[] = { "stiffness", "dissipation", "static", "dynamic", "viscous", "transition", "constant", "hertz", "hunt" };
			static const int at[] = { 4, 5, 6, 7, 8, 9, -1, -2, -3 };
			int kk = -1;
			for (i = 0; i < 9; i++)
				if (!strncmp(e2.msg, which[i], strlen(which[i]))) { kk = at[i] >= 0 ? k[at[i]] : ko[-at[i] - 1]; break; }
			return rowerr(c, r, kk, MSK_ERANGE, "contact sphere '%s': %s", sp.name, e2.msg);
		}
		if (msk_model_add_sphere(c->m, &sp) < 0) return MSK_ENOMEM;
	}
	return 0;
}

/* contact spheres of the right side mirrored to the left (z -> -z) */
static int mirror_spheres(msk_model *m, msk_err *err)
{
	int i, n = m->nsphere;
	for (i = 0; i < n; i++) {
		msk_csphere sp = m->sphere[i];
		char nmb[MSK_NAME];
		int k, dup = 0;
		if (!msk_side_mirror(sp.name, nmb, sizeof nmb)) continue;
		for (k = 0; k < m->nsphere; k++) if (!strcmp(m->sphere[k].name, nmb)) dup = 1;
		if (dup) continue;
		snprintf(sp.name, sizeof sp.name, "%s", nmb);
		if (!msk_side_mirror(m->body[sp.body].name, nmb, sizeof nmb) || (sp.body = msk_model_body(m, nmb)) < 0)
			return msk_err_set(err, MSK_ENOTFOUND, m->source, 0, 0, "contact sphere %s: mirror body '%s' not found", sp.name, nmb);
		sp.loc[2] = -sp.loc[2];
		if (msk_model_add_sphere(m, &sp) < 0) return MSK_ENOMEM;
	}
	return 0;
}

/* markers.tsv (optional): name, body, x y z in the body frame, fixed flag */
static int read_markers(ctx *c)
{
	static const char *cn[] = { "x", "y", "z" };
	int rc = open_tab(c, "markers.tsv", 0), kn, kb, kf, k[3], i;
	long r;
	if (rc == 1) return 0;
	if (rc) return rc;
	if ((rc = col(c, "name", &kn)) || (rc = col(c, "body", &kb)) || (rc = cols(c, cn, k, 3))) return rc;
	kf = opt_col(c, "fixed");
	for (r = 0; r < c->t->nrow; r++) {
		msk_marker mk;
		memset(&mk, 0, sizeof mk);
		if ((rc = name_cell(c, r, kn, mk.name, sizeof mk.name))) return rc;
		if ((rc = dup_name(c, r, kn, msk_model_marker(c->m, mk.name), "marker", mk.name))) return rc;
		if ((rc = lookup(c, r, kb, 0, &mk.body))) return rc;
		if (mk.body <= 0) return rowerr(c, r, kb, MSK_EPARSE, "marker needs a body other than ground");
		if ((rc = sis(c, r, k, mk.loc, 3))) return rc;
		for (i = 0; i < 3; i++)
			if (fabs(mk.loc[i]) > 2) return rowerr(c, r, k[i], MSK_ERANGE, "marker '%s' %g m from its body's origin (more than 2 m)", mk.name, mk.loc[i]);
		if (kf >= 0 && (rc = flag_cell(c, r, kf, &mk.fixed))) return rc;
		if (msk_model_add_marker(c->m, &mk) < 0) return MSK_ENOMEM;
	}
	return 0;
}

/* ---- mirroring ---- */
static void mir_pos(double v[3]) { v[2] = -v[2]; }
static void mir_ori(double v[3]) { v[0] = -v[0]; v[1] = -v[1]; }


static int mirror(msk_model *m, msk_err *err)
{
	int nb = m->nbody, nj = m->njoint, nc = m->ncoord, nw = m->nwrap, nm = m->nmus, nl = m->nlig, ng = m->ngroup;
	int i, k, rc;
	char nmb[MSK_NAME];
#define NEED(idx, what, nm_) do { if ((idx) < 0) return msk_err_set(err, MSK_ENOTFOUND, m->source, 0, 0, "mirror of %s '%s' not found", what, nm_); } while (0)
	for (i = 1; i < nb; i++) {
		msk_body b = m->body[i];
		if (!msk_side_mirror(b.name, nmb, sizeof nmb) || msk_model_body(m, nmb) >= 0) continue;
		snprintf(b.name, sizeof b.name, "%s", nmb);
		mir_pos(b.com);
		b.inertia[4] = -b.inertia[4];
		b.inertia[5] = -b.inertia[5];
		b.joint = -1;
		if (msk_model_add_body(m, &b) < 0) return MSK_ENOMEM;
	}
	/* coordinates first (names only), joints, then coordinate details */
	for (i = 0; i < nc; i++) {
		msk_coord q;
		if (!msk_side_mirror(m->coord[i].name, nmb, sizeof nmb) || msk_model_coord(m, nmb) >= 0) continue;
		q = m->coord[i];
		snprintf(q.name, sizeof q.name, "%s", nmb);
		if (msk_model_add_coord(m, &q) < 0) return MSK_ENOMEM;
	}
	for (i = 0; i < nj; i++) {
		msk_joint j;
		if (!msk_side_mirror(m->joint[i].name, nmb, sizeof nmb) || msk_model_joint(m, nmb) >= 0) continue;
		j = m->joint[i];
		snprintf(j.name, sizeof j.name, "%s", nmb);
		msk_side_mirror(m->body[j.parent].name, nmb, sizeof nmb);
		j.parent = msk_model_body(m, nmb); NEED(j.parent, "body", nmb);
		msk_side_mirror(m->body[j.child].name, nmb, sizeof nmb);
		j.child = msk_model_body(m, nmb); NEED(j.child, "body", nmb);
		mir_pos(j.p_loc); mir_ori(j.p_ori); mir_pos(j.c_loc); mir_ori(j.c_ori);
		for (k = 0; k < 6; k++) {
			msk_taxis *a = &j.ax[k];
			if (k < 3) { a->axis[0] = -a->axis[0]; a->axis[1] = -a->axis[1]; }
			else a->axis[2] = -a->axis[2];
			if (a->coord >= 0) {
				msk_side_mirror(m->coord[a->coord].name, nmb, sizeof nmb);
				a->coord = msk_model_coord(m, nmb); NEED(a->coord, "coordinate", nmb);
			}
		}
		if ((rc = msk_model_add_joint(m, &j)) < 0) return rc;
	}
	for (i = nc; i < m->ncoord; i++) {
		msk_coord *q = &m->coord[i];
		char src[MSK_NAME];
		int si_;
		/* find the right coordinate it came from */
		for (si_ = 0; si_ < nc; si_++) {
			msk_side_mirror(m->coord[si_].name, src, sizeof src);
			if (!strcmp(src, q->name)) break;
		}
		msk_side_mirror(m->joint[m->coord[si_].joint].name, nmb, sizeof nmb);
		q->joint = msk_model_joint(m, nmb); NEED(q->joint, "joint", nmb);
		if (q->indep >= 0) {
			msk_side_mirror(m->coord[q->indep].name, nmb, sizeof nmb);
			q->indep = msk_model_coord(m, nmb); NEED(q->indep, "coordinate", nmb);
		}
	}
	for (i = 0; i < nw; i++) {
		msk_wrap w;
		if (!msk_side_mirror(m->wrap[i].name, nmb, sizeof nmb) || msk_model_wrapobj(m, nmb) >= 0) continue;
		w = m->wrap[i];
		snprintf(w.name, sizeof w.name, "%s", nmb);
		msk_side_mirror(m->body[w.body].name, nmb, sizeof nmb);
		w.body = msk_model_body(m, nmb); NEED(w.body, "body", nmb);
		mir_pos(w.trans); mir_ori(w.rot);
		if (w.quad_axis == 2) w.quad_sign = -w.quad_sign;
		if (msk_model_add_wrap(m, &w) < 0) return MSK_ENOMEM;
	}
#define MIRPATH(E) do { \
	int p0 = m->npt, w0 = m->npw; \
	for (k = (E).p0; k < (E).p0 + (E).np; k++) { \
		msk_ppoint p = m->pt[k]; int a; \
		msk_side_mirror(m->body[p.body].name, nmb, sizeof nmb); \
		p.body = msk_model_body(m, nmb); NEED(p.body, "body", nmb); \
		mir_pos(p.loc); \
		if (p.coord >= 0) { msk_side_mirror(m->coord[p.coord].name, nmb, sizeof nmb); p.coord = msk_model_coord(m, nmb); NEED(p.coord, "coordinate", nmb); } \
		for (a = 0; a < 3; a++) { p.mfn[a] = m->pt[k].mfn[a]; \
			if (p.mcoord[a] >= 0) { msk_side_mirror(m->coord[p.mcoord[a]].name, nmb, sizeof nmb); p.mcoord[a] = msk_model_coord(m, nmb); NEED(p.mcoord[a], "coordinate", nmb); } } \
		{ msk_fn save = p.mfn[2]; p.mfn[2].scale = -save.scale; \
		  if (msk_model_add_point(m, &p) < 0) return MSK_ENOMEM; } \
	} \
	for (k = (E).w0; k < (E).w0 + (E).nw; k++) { \
		msk_pathwrap q = m->pw[k]; \
		msk_side_mirror(m->wrap[q.wrap].name, nmb, sizeof nmb); \
		q.wrap = msk_model_wrapobj(m, nmb); NEED(q.wrap, "wrap surface", nmb); \
		if (msk_model_add_pathwrap(m, &q) < 0) return MSK_ENOMEM; \
	} \
	(E).p0 = p0; (E).w0 = w0; } while (0)
	for (i = 0; i < nm; i++) {
		msk_muscle u;
		if (!msk_side_mirror(m->mus[i].name, nmb, sizeof nmb) || msk_model_muscle(m, nmb) >= 0) continue;
		u = m->mus[i];
		snprintf(u.name, sizeof u.name, "%s", nmb);
		u.side = 'l';
		MIRPATH(u);
		if (msk_model_add_muscle(m, &u) < 0) return MSK_ENOMEM;
	}
	for (i = 0; i < nl; i++) {
		msk_ligament l;
		if (!msk_side_mirror(m->lig[i].name, nmb, sizeof nmb) || msk_model_ligament(m, nmb) >= 0) continue;
		l = m->lig[i];
		snprintf(l.name, sizeof l.name, "%s", nmb);
		l.side = 'l';
		MIRPATH(l);
		if (msk_model_add_ligament(m, &l) < 0) return MSK_ENOMEM;
	}
	for (i = 0; i < ng; i++) {
		int n = m->group[i].n, *mus, gi;
		if (!msk_side_mirror(m->group[i].name, nmb, sizeof nmb) || msk_model_group(m, nmb) >= 0) continue;
		mus = malloc(sizeof(int) * (size_t)(n ? n : 1));
		if (!mus) return MSK_ENOMEM;
		for (k = 0; k < n; k++) {
			char mn[MSK_NAME];
			msk_side_mirror(m->mus[m->group[i].mus[k]].name, mn, sizeof mn);
			mus[k] = msk_model_muscle(m, mn);
			if (mus[k] < 0) { free(mus); NEED(-1, "muscle", mn); }
		}
		gi = msk_model_add_group(m, nmb, n, mus);
		free(mus);
		if (gi < 0) return MSK_ENOMEM;
	}
#undef MIRPATH
#undef NEED
	return 0;
}

/* right markers to the left: name by msk_marker_mirror, body by msk_side_mirror
 * (a marker on an unsided body such as the pelvis stays on it), z -> -z */
static int mirror_markers(msk_model *m, msk_err *err)
{
	int i, n = m->nmark;
	for (i = 0; i < n; i++) {
		msk_marker k = m->mark[i];
		char nmb[MSK_NAME];
		if (!msk_marker_mirror(k.name, k.name, sizeof k.name) || msk_model_marker(m, k.name) >= 0) continue;
		msk_side_mirror(m->body[m->mark[i].body].name, nmb, sizeof nmb);
		if ((k.body = msk_model_body(m, nmb)) < 0)
			return msk_err_set(err, MSK_ENOTFOUND, m->source, 0, 0, "mirror of body '%s' not found (marker %s)", nmb, m->mark[i].name);
		mir_pos(k.loc);
		if (msk_model_add_marker(m, &k) < 0) return MSK_ENOMEM;
	}
	return 0;
}

int msk_model_build(const char *dir, msk_model **out, msk_msgs *warn, msk_err *err)
{
	ctx c;
	int rc, i;
	memset(&c, 0, sizeof c);
	*out = NULL;
	c.dir = dir;
	c.warn = warn;
	c.err = err;
	c.sigma = MSK_SPECIFIC_TENSION;
	if (!(c.m = msk_model_new())) return MSK_ENOMEM;
	snprintf(c.m->source, sizeof c.m->source, "%s", dir);
	{
		const char *b = strrchr(dir, '/');
		snprintf(c.m->name, sizeof c.m->name, "%s", b && b[1] ? b + 1 : dir);
	}
	if ((rc = read_model_tsv(&c)) || (rc = read_bodies(&c)) ||
	    (rc = read_joints(&c)) || (rc = read_coords2(&c)) || (rc = read_axes(&c)) ||
	    (rc = read_wraps(&c)) || (rc = read_muscles(&c)) || (rc = read_fibres(&c)) || (rc = read_ligaments(&c)) ||
	    (rc = read_paths(&c, "paths.tsv", 1)) || (rc = read_paths(&c, "lpaths.tsv", 0)) ||
	    (rc = read_pathwraps(&c)) || (rc = read_groups(&c)) || (rc = read_markers(&c)))
		goto fail;
	if ((rc = read_contact(&c))) goto fail;
	for (i = 0; i < c.m->nmus; i++)
		if (c.m->mus[i].np < 2) {
			rc = msk_err_set(err, MSK_EPARSE, dir, 0, 0, "muscle '%s' has %d path points in paths.tsv (needs 2 or more)",
			                 c.m->mus[i].name, c.m->mus[i].np);
			goto fail;
		}
	for (i = 0; i < c.m->nlig; i++)
		if (c.m->lig[i].np < 2) {
			rc = msk_err_set(err, MSK_EPARSE, dir, 0, 0, "ligament '%s' has %d path points (needs 2 or more)",
			                 c.m->lig[i].name, c.m->lig[i].np);
			goto fail;
		}
	if ((rc = mirror(c.m, err))) goto fail;
	if ((rc = mirror_spheres(c.m, err))) goto fail;
	if ((rc = mirror_markers(c.m, err))) goto fail;
	msk_tab_free(c.t);
	*out = c.m;
	return 0;
fail:
	msk_tab_free(c.t);
	msk_model_free(c.m);
	return rc;
}

/* ---- checks ----
 * The walks up the tree are bounded by nbody steps and stop at a body with
 * no (valid) joint, so that a malformed model (a cycle, an orphan body)
 * cannot hang or crash the checks. */
static int parent_of(const msk_model *m, int b) /* -1 for ground or a broken link */
{
	int j, p;
	if (b <= 0 || b >= m->nbody) return -1;
	j = m->body[b].joint;
	if (j < 0 || j >= m->njoint) return -1;
	p = m->joint[j].parent;
	return p >= 0 && p < m->nbody ? p : -1;
}

static int ancestor(const msk_model *m, int a, int b) /* is a an ancestor of (or equal to) b */
{
	int d;
	for (d = 0; b >= 0 && d <= m->nbody; d++) {
		if (a == b) return 1;
		b = parent_of(m, b);
	}
	return 0;
}

/* the body that b is rigidly fixed to (through joints no coordinate drives) */
static int rigid_root(const msk_model *m, int b)
{
	int d;
	for (d = 0; b > 0 && d <= m->nbody; d++) {
		int k, moves = 0, p = parent_of(m, b);
		if (p < 0) break;
		for (k = 0; k < 6; k++) moves |= m->joint[m->body[b].joint].ax[k].coord >= 0;
		if (moves) break;
		b = p;
	}
	return b;
}

/* is body w on the tree path between bodies a and b (welded helper bodies
 * count as the body they are welded to)? */
static int on_chain(const msk_model *m, int w, int a, int b)
{
	int lca, d;
	w = rigid_root(m, w); a = rigid_root(m, a); b = rigid_root(m, b);
	lca = a;
	for (d = 0; lca >= 0 && !ancestor(m, lca, b); d++) lca = d < m->nbody ? parent_of(m, lca) : -1;
	if (lca < 0) return 0;
	return ancestor(m, lca, w) && (ancestor(m, w, a) || ancestor(m, w, b));
}

static int near_rel(double a, double b) { return fabs(a - b) <= 1e-9 + 1e-6 * fabs(b); }

int msk_model_check(const msk_model *m, int strict, msk_msgs *msgs)
{
	int i, k, nerr = 0;
	char mn[MSK_NAME];
	msk_why why;
#define ERR(...) do { nerr++; msk_msgs_add(msgs, "error: " __VA_ARGS__); } while (0)
#define MIRR(fmt, ...) do { if (strict) nerr++; msk_msgs_add(msgs, "%s" fmt, strict ? "error: " : "warning: ", __VA_ARGS__); } while (0)
	for (i = 1; i < m->nbody; i++) {
		int j = m->body[i].joint;
		if (msk_model_valid_body(&m->body[i], &why)) ERR("%s", why.msg);
		if (j < 0 || j >= m->njoint || m->joint[j].child != i) ERR("body %s has no joint", m->body[i].name);
		else if (!(m->joint[j].parent >= 0 && m->joint[j].parent < i))
			ERR("joint %s: parent body must come before its child %s", m->joint[j].name, m->body[i].name);
	}
	for (i = 0; i < m->nmus; i++) {
		const msk_muscle *u = &m->mus[i];
		int j, first = u->np ? m->pt[u->p0].body : 0, last = u->np ? m->pt[u->p0 + u->np - 1].body : 0;
		if (msk_model_valid_muscle(u, &why)) ERR("%s", why.msg);
		for (j = u->w0; j < u->w0 + u->nw; j++) {
			int wb = m->wrap[m->pw[j].wrap].body, ok = 0, p;
			for (p = u->p0; p < u->p0 + u->np && !ok; p++) ok = m->pt[p].body == wb;
			if (!ok && !on_chain(m, wb, first, last))
				ERR("muscle %s: wrap surface %s is on body %s, which the path never reaches", u->name,
				    m->wrap[m->pw[j].wrap].name, m->body[wb].name);
		}
		if (u->side == 'r' && msk_side_mirror(u->name, mn, sizeof mn)) {
			int l = msk_model_muscle(m, mn);
			if (l < 0) MIRR("muscle %s has no left mirror %s", u->name, mn);
			else {
				const msk_muscle *v = &m->mus[l];
				if (!near_rel(u->f0, v->f0) || !near_rel(u->lopt, v->lopt) || !near_rel(u->lts, v->lts) ||
				    !near_rel(u->alpha0, v->alpha0) || u->np != v->np)
					MIRR("muscle %s and %s are not mirror images (parameters)", u->name, mn);
				else
					for (j = 0; j < u->np; j++) {
						const msk_ppoint *a = &m->pt[u->p0 + j], *b = &m->pt[v->p0 + j];
						if (fabs(a->loc[0] - b->loc[0]) > 1e-6 || fabs(a->loc[1] - b->loc[1]) > 1e-6 ||
						    fabs(a->loc[2] + b->loc[2]) > 1e-6) {
							MIRR("muscle %s and %s are not mirror images (point %d)", u->name, mn, j + 1);
							break;
						}
					}
			}
		}
	}
	for (i = 0; i < m->nlig; i++) {
		const msk_ligament *l = &m->lig[i];
		if (msk_model_valid_ligament(l, &why)) ERR("%s", why.msg);
	}
	for (i = 0; i < m->ncoord; i++) {
		const msk_coord *q = &m->coord[i];
		if (msk_model_valid_coord(q, &why)) ERR("%s", why.msg);
	}
	for (i = 0; i < m->nbody; i++) {
		const msk_body *b = &m->body[i];
		int l;
		if (!msk_side_mirror(b->name, mn, sizeof mn)) continue;
		if ((l = msk_model_body(m, mn)) < 0) { MIRR("body %s has no left mirror %s", b->name, mn); continue; }
		if (!near_rel(b->mass, m->body[l].mass) || fabs(b->com[2] + m->body[l].com[2]) > 1e-9)
			MIRR("bodies %s and %s are not mirror images", b->name, mn);
	}
	for (i = 0; i < m->njoint; i++) {
		const msk_joint *a = &m->joint[i];
		int l;
		if (!msk_side_mirror(a->name, mn, sizeof mn) || !strcmp(mn, a->name)) continue;
		if ((l = msk_model_joint(m, mn)) < 0) { MIRR("joint %s has no left mirror %s", a->name, mn); continue; }
		for (k = 0; k < 3; k++)
			if (fabs(a->p_loc[k] - (k == 2 ? -1 : 1) * m->joint[l].p_loc[k]) > 1e-6) {
				MIRR("joints %s and %s are not mirror images (location in parent)", a->name, mn);
				break;
			}
	}
	for (i = 0; i < m->nmark; i++) {
		const msk_marker *mk = &m->mark[i];
		if (mk->body <= 0 || mk->body >= m->nbody) ERR("marker %s: bad body", mk->name);
		else if (!(isfinite(mk->loc[0]) && isfinite(mk->loc[1]) && isfinite(mk->loc[2])))
			ERR("marker %s: location not finite", mk->name);
		for (k = 0; k < i; k++)
			if (!strcmp(m->mark[k].name, mk->name)) ERR("marker %s: duplicate name", mk->name);
	}
#undef ERR
#undef MIRR
	return nerr;
}
