/* SPDX-License-Identifier: BSD-2-Clause */
/* table.c -- data tables: TSV and OpenSim .mot/.sto, read whole (msk_tab),
 * read as a numeric stream (msk_rd), written (msk_wr), and atomic output
 * files (msk_afile).  Format: man/msk-tables.5.
 *
 * Numbers are parsed with strtod and printed through msk_fmt_num; the library
 * never calls setlocale, so both work in the C locale ('.' as decimal point)
 * unless a program changes LC_NUMERIC itself (the msk tools do not).
 *
 * Lines are read with getline, one at a time, so there is no limit on line
 * length or column count and a reader in a pipe never waits for more input
 * than the row it returns.  Line numbers count every physical line.
 */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif
#include "msk.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

/* ------------------------------------------------------------------ */
/* small helpers */

static char *dupstr(const char *s)
{
	size_t n = strlen(s) + 1;
	char *d = malloc(n);
	if (d) memcpy(d, s, n);
	return d;
}

static int is_sp(int c) { return c == ' ' || c == '\t'; }

/* Trim spaces (and tabs if tabs) at both ends, in place. */
static char *trim(char *s, int tabs)
{
	char *e;
	while (*s == ' ' || (tabs && *s == '\t')) s++;
	e = s + strlen(s);
	while (e > s && (e[-1] == ' ' || (tabs && e[-1] == '\t'))) *--e = 0;
	return s;
}

/* Parse a number cell: 0 ok, 1 not a number, 2 out of range.  "NA" is NaN,
 * strtod covers nan/NaN/inf; spaces around the number are allowed. */
static int parse_num(const char *s, double *v)
{
	char *end;
	double x;
	while (*s == ' ') s++;
	if (!*s) return 1;
	if (s[0] == 'N' && s[1] == 'A') {
		const char *p = s + 2;
		while (*p == ' ') p++;
		if (!*p) { *v = NAN; return 0; }
	}
	errno = 0;
	x = strtod(s, &end);
	if (end == s) return 1;
	while (*end == ' ') end++;
	if (*end) return 1;
	if (errno == ERANGE && isinf(x)) return 2;
	*v = x;
	return 0;
}

/* Split a label "name[unit]" into its parts (unit "" when none).
 * Writes a NUL into s; returns the unit. */
static char *split_unit(char *s)
{
	size_t n = strlen(s);
	char *b;
	if (n < 2 || s[n - 1] != ']' || !(b = strchr(s, '['))) return s + n;
	s[n - 1] = 0;
	*b = 0;
	return b + 1;
}

/* Does column (name, unit) match the query "name" or "name[unit]"? */
static int col_match(const char *name, const char *unit, const char *q)
{
	size_t nl = strlen(name), ql = strlen(q);
	if (strcmp(name, q) == 0) return 1;
	/* q = name "[" unit "]" */
	return ql == nl + strlen(unit) + 2 && strncmp(q, name, nl) == 0 &&
	       q[nl] == '[' && strncmp(q + nl + 1, unit, ql - nl - 2) == 0 &&
	       q[ql - 1] == ']';
}

static int find_col(int ncol, char *const *name, char *const *unit, const char *q)
{
	int i;
	if (!q) return -1;
	for (i = 0; i < ncol; i++)
		if (col_match(name[i], unit[i], q)) return i;
	return -1;
}

struct idx { const char *s; int i; };
static int idx_cmp(const void *a, const void *b)
{
	const struct idx *x = a, *y = b;
	int c = strcmp(x->s, y->s);
	return c ? c : (x->i > y->i) - (x->i < y->i);
}

/* Find a repeated name (O(n log n)).  Returns 0, 1 with *i < *j the first
 * duplicate pair found, or MSK_ENOMEM. */
static int find_dup(int n, char *const *name, int *i, int *j)
{
	struct idx *v;
	int k, found = 0;
	if (n < 2) return 0;
	if (!(v = malloc((size_t)n * sizeof *v))) return MSK_ENOMEM;
	for (k = 0; k < n; k++) { v[k].s = name[k]; v[k].i = k; }
	qsort(v, (size_t)n, sizeof *v, idx_cmp);
	for (k = 1; k < n; k++)
		if (strcmp(v[k - 1].s, v[k].s) == 0) {
			if (!found || v[k - 1].i < *i) { *i = v[k - 1].i; *j = v[k].i; }
			found = 1;
		}
	free(v);
	return found;
}

static void free_strv(char **v, int n)
{
	int i;
	if (!v) return;
	for (i = 0; i < n; i++) free(v[i]);
	free(v);
}

/* ------------------------------------------------------------------ */
/* line reader */

struct lr {
	FILE *fp;
	char name[256];
	char *buf;
	size_t cap;
	long line;      /* physical lines read so far */
	int first;
};

static void lr_init(struct lr *l, FILE *fp, const char *name)
{
	memset(l, 0, sizeof *l);
	l->fp = fp;
	snprintf(l->name, sizeof l->name, "%s", name ? name : "<input>");
	l->first = 1;
}

/* Next line without its '\n' and '\r': 1, 0 at end of input, or MSK_E*.
 * *nl tells whether the line ended in a newline. */
static int lr_get(struct lr *l, char **s, int *nl, msk_err *err)
{
	ssize_t n;
	char *b;
	errno = 0;
	n = getline(&l->buf, &l->cap, l->fp);
	if (n < 0) {
		if (errno == ENOMEM)
			return msk_err_set(err, MSK_ENOMEM, l->name, l->line + 1, 0, "out of memory");
		if (ferror(l->fp))
			return msk_err_set(err, MSK_EIO, l->name, l->line + 1, 0, "read error: %s",
			                   strerror(errno ? errno : EIO));
		return 0;
	}
	l->line++;
	b = l->buf;
	*nl = n > 0 && b[n - 1] == '\n';
	if (*nl) b[--n] = 0;
	if (n > 0 && b[n - 1] == '\r') b[--n] = 0;
	if (l->first) {
		l->first = 0;
		if (n >= 3 && memcmp(b, "\xEF\xBB\xBF", 3) == 0) { b += 3; n -= 3; } /* UTF-8 BOM */
	}
	if (strlen(b) != (size_t)n)
		return msk_err_set(err, MSK_EPARSE, l->name, l->line, 0, "NUL character in line");
	*s = b;
	return 1;
}

/* Split s in place into fields: TSV on every TAB (fields trimmed of spaces),
 * STO on runs of spaces/TABs.  Returns the count or MSK_ENOMEM. */
static int split(char *s, int sto, char ***f, int *cap)
{
	int n = 0;
	if (!sto && !*s) return 0;
	for (;;) {
		char *start, *p;
		if (sto) {
			while (is_sp(*s)) s++;
			if (!*s) break;
		}
		start = s;
		if (sto) while (*s && !is_sp(*s)) s++;
		else while (*s && *s != '\t') s++;
		if (n == *cap) {
			int nc = *cap ? 2 * *cap : 16;
			char **nf = realloc(*f, (size_t)nc * sizeof *nf);
			if (!nf) return MSK_ENOMEM;
			*f = nf;
			*cap = nc;
		}
		p = s;
		if (*s) s++;
		*p = 0;
		(*f)[n++] = sto ? start : trim(start, 0);
		if (!sto && p == s) break;  /* hit the end of the line */
	}
	return n;
}

static int is_blank(const char *s, int sto)
{
	while (*s == ' ' || (sto && *s == '\t')) s++;
	return !*s;
}

/* ------------------------------------------------------------------ */
/* header: TSV '#' line, or OpenSim header block + labels */

struct hdr {
	int format, in_degrees;
	long line;        /* line of the '#' header / labels */
	int ncol;
	char **name, **unit;
	double *scale;    /* unit -> SI factor of columns whose kind is declared (else 1) */
	int ncomment, ccap;
	char **comment;
};

static void hdr_free(struct hdr *h)
{
	free_strv(h->name, h->ncol);
	free_strv(h->unit, h->ncol);
	free_strv(h->comment, h->ncomment);
	free(h->scale);
	memset(h, 0, sizeof *h);
}

/* ------------------------------------------------------------------ */
/* units: the one conversion to SI (and radians) for every table */

static const struct unit { const char *u; int kind; double f; } units[] = {
	{ "s", MSK_Q_TIME, 1 }, { "ms", MSK_Q_TIME, 1e-3 }, { "us", MSK_Q_TIME, 1e-6 },
	{ "min", MSK_Q_TIME, 60 }, { "h", MSK_Q_TIME, 3600 },
	{ "m", MSK_Q_LENGTH, 1 }, { "dm", MSK_Q_LENGTH, 0.1 }, { "cm", MSK_Q_LENGTH, 0.01 },
	{ "mm", MSK_Q_LENGTH, 0.001 },
	{ "rad", MSK_Q_ANGLE, 1 }, { "deg", MSK_Q_ANGLE, 3.14159265358979323846 / 180 },
	{ "kg", MSK_Q_MASS, 1 }, { "g", MSK_Q_MASS, 0.001 },
	{ "N", MSK_Q_FORCE, 1 }, { "kN", MSK_Q_FORCE, 1000 },
	{ "m^2", MSK_Q_AREA, 1 }, { "cm^2", MSK_Q_AREA, 1e-4 }, { "mm^2", MSK_Q_AREA, 1e-6 },
	{ "Pa", MSK_Q_STRESS, 1 }, { "N/m^2", MSK_Q_STRESS, 1 }, { "kPa", MSK_Q_STRESS, 1e3 },
	{ "MPa", MSK_Q_STRESS, 1e6 }, { "N/cm^2", MSK_Q_STRESS, 1e4 }, { "N/mm^2", MSK_Q_STRESS, 1e6 },
	{ "kg*m^2", MSK_Q_INERTIA, 1 }, { "g*cm^2", MSK_Q_INERTIA, 1e-7 },
	{ "m/s^2", MSK_Q_ACCEL, 1 },
	{ "rad/s", MSK_Q_ANGVEL, 1 }, { "deg/s", MSK_Q_ANGVEL, 3.14159265358979323846 / 180 },
	{ "lopt/s", MSK_Q_FIBRESPEED, 1 },
	{ "N*s", MSK_Q_DAMPING, 1 }, { "N*s/m", MSK_Q_DAMPING, 1 },
	{ "m/s", MSK_Q_SPEED, 1 }, { "s/m", MSK_Q_INVSPEED, 1 },
	{ "1", MSK_Q_FRACTION, 1 }, { "-", MSK_Q_FRACTION, 1 }, { "%", MSK_Q_FRACTION, 0.01 },
};

static const char *const kind_names[] = {
	"quantity", "time", "length", "angle", "mass", "force", "area", "stress",
	"moment of inertia", "acceleration", "angular velocity", "fibre speed", "damping",
	"fraction", "speed", "inverse speed",
};

const char *msk_unit_kind_name(int kind)
{
	return kind >= 0 && kind < (int)(sizeof kind_names / sizeof kind_names[0]) ? kind_names[kind] : "quantity";
}

int msk_unit_factor(const char *unit, int kind, double *f)
{
	size_t i;
	*f = 1;
	if (!unit || !*unit) return 0;          /* no unit: SI already */
	for (i = 0; i < sizeof units / sizeof units[0]; i++)
		if (!strcmp(unit, units[i].u)) {
			if (kind != MSK_Q_ANY && units[i].kind != kind) return MSK_EINVAL;
			*f = units[i].f;
			return 0;
		}
	return MSK_ENOTFOUND;
}

/* the message for a unit msk_unit_factor refused */
static int unit_err(msk_err *err, int rc, const char *file, long line, int col, const char *name,
                    const char *unit, int kind)
{
	if (rc == MSK_EINVAL)
		return msk_err_set(err, MSK_EPARSE, file, line, col, "column '%s[%s]': unit '%s' is not a%s %s",
		                   name, unit, unit, strchr("aeiou", msk_unit_kind_name(kind)[0]) ? "n" : "",
		                   msk_unit_kind_name(kind));
	return msk_err_set(err, MSK_EPARSE, file, line, col, "column '%s[%s]': unknown unit '%s'", name, unit, unit);
}

/* column c of h holds quantities of kind: its unit's factor applies to
 * every number read from it */
static int hdr_expect(struct hdr *h, const char *file, int c, int kind, msk_err *err)
{
	double f;
	int rc;
	if (c < 0 || c >= h->ncol) return msk_err_set(err, MSK_EINVAL, file, h->line, 0, "no column %d", c + 1);
	if ((rc = msk_unit_factor(h->unit[c], kind, &f)))
		return unit_err(err, rc, file, h->line, c + 1, h->name[c], h->unit[c], kind);
	if (!h->scale) {
		int i;
		if (!(h->scale = malloc(sizeof *h->scale * (size_t)h->ncol)))
			return msk_err_set(err, MSK_ENOMEM, file, h->line, 0, "out of memory");
		for (i = 0; i < h->ncol; i++) h->scale[i] = 1;
	}
	h->scale[c] = f;
	return 0;
}

static int add_comment(struct hdr *h, const char *s)
{
	char *d;
	if (h->ncomment == h->ccap) {
		int nc = h->ccap ? 2 * h->ccap : 8;
		char **v = realloc(h->comment, (size_t)nc * sizeof *v);
		if (!v) return MSK_ENOMEM;
		h->comment = v;
		h->ccap = nc;
	}
	if (!(d = dupstr(s))) return MSK_ENOMEM;
	h->comment[h->ncomment++] = d;
	return 0;
}

/* "## text" -> "text" */
static const char *comment_text(const char *s)
{
	s += 2;
	if (*s == ' ') s++;
	return s;
}

static int nomem(msk_err *err, const struct lr *l)
{
	return msk_err_set(err, MSK_ENOMEM, l->name, l->line, 0, "out of memory");
}

/* Turn the header fields into column names and units. */
static int set_cols(struct hdr *h, char **f, int n, const struct lr *l, msk_err *err)
{
	int i, j, rc;
	if (n == 0)
		return msk_err_set(err, MSK_EPARSE, l->name, l->line, 0,
		                   h->format == MSK_FMT_TSV ? "empty '#' header line"
		                                            : "no column labels after endheader");
	h->name = calloc((size_t)n, sizeof *h->name);
	h->unit = calloc((size_t)n, sizeof *h->unit);
	if (!h->name || !h->unit) return nomem(err, l);
	h->ncol = n;
	for (i = 0; i < n; i++) {
		char *u = split_unit(f[i]);
		if (!f[i][0])
			return msk_err_set(err, MSK_EPARSE, l->name, l->line, i + 1,
			                   "empty column name in header (field %d)", i + 1);
		if (!(h->name[i] = dupstr(f[i])) || !(h->unit[i] = dupstr(u))) return nomem(err, l);
	}
	rc = find_dup(n, h->name, &i, &j);
	if (rc < 0) return nomem(err, l);
	if (rc)
		return msk_err_set(err, MSK_EPARSE, l->name, l->line, j + 1,
		                   "duplicate column '%s' (fields %d and %d)", h->name[i], i + 1, j + 1);
	/* the time column of every table is a time: time[ms] reads as seconds
	 * times 0.001, time[m] is refused */
	h->line = l->line;
	for (i = 0; i < n; i++)
		if (!strcmp(h->name[i], "time") && (rc = hdr_expect(h, l->name, i, MSK_Q_TIME, err))) return rc;
	return 0;
}

/* OpenSim header line: pick up inDegrees=yes|no. */
static int sto_key(struct hdr *h, char *s, const struct lr *l, msk_err *err)
{
	char *eq = strchr(s, '='), *key, *val;
	if (!eq) return 0;
	*eq = 0;
	key = trim(s, 1);
	val = trim(eq + 1, 1);
	if (strcasecmp(key, "inDegrees") != 0) return 0;
	if (strcasecmp(val, "yes") == 0) h->in_degrees = 1;
	else if (strcasecmp(val, "no") == 0) h->in_degrees = 0;
	else
		return msk_err_set(err, MSK_EPARSE, l->name, l->line, 0,
		                   "inDegrees must be 'yes' or 'no', found '%s'", val);
	return 0;
}

/* Read up to and including the header.  Format by content: a '#' line is a
 * TSV header; an "endheader" line first makes it OpenSim .mot/.sto. */
static int read_header(struct lr *l, struct hdr *h, char ***f, int *fcap, msk_err *err)
{
	long pending = 0;   /* first line that is neither blank nor '##' */
	char *s, *tmp;
	int nl, rc, n;
	memset(h, 0, sizeof *h);
	h->in_degrees = -1;
	for (;;) {
		rc = lr_get(l, &s, &nl, err);
		if (rc < 0) return rc;
		if (rc == 0)
			return msk_err_set(err, MSK_EPARSE, l->name, 0, 0, "no '#' header line");
		if (s[0] == '#' && s[1] == '#') {
			if (add_comment(h, comment_text(s)) < 0) return nomem(err, l);
			continue;
		}
		if (s[0] == '#') {
			if (pending)
				return msk_err_set(err, MSK_EPARSE, l->name, pending, 0,
				                   "text before the '#' header line");
			s++;
			while (*s == ' ') s++;
			h->format = MSK_FMT_TSV;
			h->line = l->line;
			n = split(s, 0, f, fcap);
			if (n < 0) return nomem(err, l);
			return set_cols(h, *f, n, l, err);
		}
		if (is_blank(s, 1)) continue;
		if (strcmp(trim(s, 1), "endheader") == 0) break;
		/* a data row before any header? */
		if (!(tmp = dupstr(s))) return nomem(err, l);
		n = split(tmp, 1, f, fcap);
		if (n < 0) { free(tmp); return nomem(err, l); }
		{
			double v;
			int num = n > 0 && parse_num((*f)[0], &v) == 0;
			free(tmp);
			if (num)
				return msk_err_set(err, MSK_EPARSE, l->name, l->line, 0,
				                   "no '#' header line");
		}
		if (!pending) pending = l->line;
		if (add_comment(h, s) < 0) return nomem(err, l);
		rc = sto_key(h, s, l, err);
		if (rc < 0) return rc;
	}
	/* OpenSim: labels follow endheader */
	h->format = msk_table_format_for_name(l->name) == MSK_FMT_MOT ? MSK_FMT_MOT : MSK_FMT_STO;
	for (;;) {
		rc = lr_get(l, &s, &nl, err);
		if (rc < 0) return rc;
		if (rc == 0)
			return msk_err_set(err, MSK_EPARSE, l->name, l->line, 0,
			                   "no column labels after endheader");
		if (!is_blank(s, 1)) break;
	}
	h->line = l->line;
	n = split(s, 1, f, fcap);
	if (n < 0) return nomem(err, l);
	return set_cols(h, *f, n, l, err);
}

/* Read the next data line, split into fields.  1 row, 0 end, or MSK_E*.
 * Comments go to h (when keep) or are skipped. */
static int read_row(struct lr *l, struct hdr *h, int keep, char **line, char ***f,
                    int *fcap, int *nf, msk_err *err)
{
	char *s;
	int nl, rc, n, sto = h->format != MSK_FMT_TSV;
	for (;;) {
		rc = lr_get(l, &s, &nl, err);
		if (rc <= 0) return rc;
		if (s[0] == '#' && s[1] == '#') {
			if (keep && add_comment(h, comment_text(s)) < 0) return nomem(err, l);
			continue;
		}
		if (s[0] == '#')
			return msk_err_set(err, MSK_EPARSE, l->name, l->line, 0,
			                   "a second '#' header line (header at line %ld)", h->line);
		if (is_blank(s, sto)) continue;
		break;
	}
	*line = s;
	n = split(s, sto, f, fcap);
	if (n < 0) return nomem(err, l);
	if (n != h->ncol) {
		if (!nl && n < h->ncol)
			return msk_err_set(err, MSK_EPARSE, l->name, l->line, 0,
			                   "truncated row at end of input: expected %d cells, found %d",
			                   h->ncol, n);
		return msk_err_set(err, MSK_EPARSE, l->name, l->line, 0,
		                   "expected %d cells, found %d", h->ncol, n);
	}
	*nf = n;
	return 1;
}

/* ------------------------------------------------------------------ */
/* msk_tab */

/* The header line number has no field in msk_tab; it lives after it. */
struct tabx {
	msk_tab t;
	long rcap;
	struct hdr h;     /* the header's unit scales (name/unit/comment moved to t) */
};

static long hdr_line_of(const msk_tab *t) { return t->hdr_line; }

void msk_tab_free(msk_tab *t)
{
	long r;
	if (!t) return;
	free_strv(t->name, t->ncol);
	free_strv(t->unit, t->ncol);
	for (r = 0; r < t->nrow; r++) free(t->cell[r]);
	free(t->cell);
	free(t->line);
	free_strv(t->comment, t->ncomment);
	free(((struct tabx *)t)->h.scale);
	free(t);
}

int msk_tab_read_fp(FILE *fp, const char *name, msk_tab **out, msk_err *err)
{
	struct lr l;
	struct hdr h;
	struct tabx *x;
	msk_tab *t;
	char **f = NULL, *line;
	int fcap = 0, nf, rc;

	*out = NULL;
	lr_init(&l, fp, name);
	if (!(x = calloc(1, sizeof *x))) return msk_err_set(err, MSK_ENOMEM, l.name, 0, 0, "out of memory");
	t = &x->t;
	snprintf(t->file, sizeof t->file, "%s", l.name);
	rc = read_header(&l, &h, &f, &fcap, err);
	if (rc < 0) goto fail;
	t->hdr_line = h.line;
	while ((rc = read_row(&l, &h, 1, &line, &f, &fcap, &nf, err)) == 1) {
		size_t ptrs = (size_t)nf * sizeof(char *), tlen = 0;
		char **row, *text;
		int c;
		for (c = 0; c < nf; c++) tlen += strlen(f[c]) + 1;
		if (t->nrow == x->rcap) {
			long nc = x->rcap ? 2 * x->rcap : 64;
			char ***ncell = realloc(t->cell, (size_t)nc * sizeof *ncell);
			long *nline;
			if (!ncell) { rc = nomem(err, &l); goto fail; }
			t->cell = ncell;
			if (!(nline = realloc(t->line, (size_t)nc * sizeof *nline))) {
				rc = nomem(err, &l);
				goto fail;
			}
			t->line = nline;
			x->rcap = nc;
		}
		/* one block per row: the cell pointers, then the text */
		if (!(row = malloc(ptrs + tlen))) { rc = nomem(err, &l); goto fail; }
		text = (char *)row + ptrs;
		for (c = 0; c < nf; c++) {
			size_t k = strlen(f[c]) + 1;
			memcpy(text, f[c], k);
			row[c] = text;
			text += k;
		}
		t->cell[t->nrow] = row;
		t->line[t->nrow] = l.line;
		t->nrow++;
	}
	if (rc < 0) goto fail;
	t->format = h.format;
	t->in_degrees = h.in_degrees;
	t->ncol = h.ncol;
	t->name = h.name;
	t->unit = h.unit;
	t->ncomment = h.ncomment;
	t->comment = h.comment;
	x->h.ncol = h.ncol;
	x->h.line = h.line;
	x->h.name = h.name;       /* borrowed from t, for messages */
	x->h.unit = h.unit;
	x->h.scale = h.scale;
	free(f);
	free(l.buf);
	*out = t;
	return 0;
fail:
	hdr_free(&h);
	msk_tab_free(t);
	free(f);
	free(l.buf);
	return rc;
}

int msk_tab_read(const char *path, msk_tab **out, msk_err *err)
{
	FILE *fp;
	int rc;
	if (!path || strcmp(path, "-") == 0) return msk_tab_read_fp(stdin, "<stdin>", out, err);
	*out = NULL;
	if (!(fp = fopen(path, "r")))
		return msk_err_set(err, MSK_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
	rc = msk_tab_read_fp(fp, path, out, err);
	fclose(fp);
	return rc;
}

int msk_tab_col(const msk_tab *t, const char *name)
{
	return t ? find_col(t->ncol, t->name, t->unit, name) : -1;
}

int msk_tab_need(const msk_tab *t, const char *name, int *col, msk_err *err)
{
	int c = msk_tab_col(t, name);
	if (col) *col = c;
	if (c < 0)
		return msk_err_set(err, MSK_ENOTFOUND, t ? t->file : "", t ? hdr_line_of(t) : 0, 0,
		                   "missing column '%s'", name ? name : "");
	return 0;
}

const char *msk_tab_str(const msk_tab *t, long row, int col)
{
	if (!t || row < 0 || row >= t->nrow || col < 0 || col >= t->ncol) return NULL;
	return t->cell[row][col];
}

static int bad_cell(const msk_tab *t, long row, int col, msk_err *err)
{
	if (!t) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "no table");
	return msk_err_set(err, MSK_EINVAL, t->file, 0, 0, "no cell at row %ld, column %d",
	                   row, col + 1);
}

int msk_tab_num(const msk_tab *t, long row, int col, int allow_nan, double *v, msk_err *err)
{
	const char *s = msk_tab_str(t, row, col);
	const char *u;
	double x = 0;
	int rc;
	if (!s) return bad_cell(t, row, col, err);
	u = t->unit[col];
	rc = parse_num(s, &x);
	if (rc == 0 && !allow_nan && !isfinite(x)) {
		return msk_err_set(err, MSK_ERANGE, t->file, t->line[row], col + 1,
		                   "column '%s%s%s%s': '%s' is not a finite number", t->name[col],
		                   *u ? "[" : "", u, *u ? "]" : "", s);
	}
	if (rc)
		return msk_err_set(err, rc == 2 ? MSK_ERANGE : MSK_EPARSE, t->file, t->line[row],
		                   col + 1, "column '%s%s%s%s': %s '%s'", t->name[col],
		                   *u ? "[" : "", u, *u ? "]" : "",
		                   rc == 2 ? "number out of range" : "bad number", s);
	if (v) *v = x * (((const struct tabx *)t)->h.scale ? ((const struct tabx *)t)->h.scale[col] : 1);
	return 0;
}

int msk_tab_expect(msk_tab *t, int col, int kind, msk_err *err)
{
	struct tabx *x = (struct tabx *)t;
	if (!t) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "no table");
	return hdr_expect(&x->h, t->file, col, kind, err);
}

int msk_tab_int(const msk_tab *t, long row, int col, long *v, msk_err *err)
{
	const char *s = msk_tab_str(t, row, col), *u, *p;
	char *end;
	long x;
	if (!s) return bad_cell(t, row, col, err);
	u = t->unit[col];
	p = s;
	while (*p == ' ') p++;
	errno = 0;
	x = strtol(p, &end, 10);
	if (end != p) while (*end == ' ') end++;
	if (end == p || *end || errno == ERANGE)
		return msk_err_set(err, errno == ERANGE ? MSK_ERANGE : MSK_EPARSE, t->file,
		                   t->line[row], col + 1, "column '%s%s%s%s': bad integer '%s'",
		                   t->name[col], *u ? "[" : "", u, *u ? "]" : "", s);
	if (v) *v = x;
	return 0;
}

/* ------------------------------------------------------------------ */
/* msk_rd */

struct msk_rd {
	struct lr l;
	struct hdr h;
	char **f;
	int fcap;
	long row_line;
};

int msk_rd_open(FILE *fp, const char *name, msk_rd **out, msk_err *err)
{
	msk_rd *r;
	int rc;
	*out = NULL;
	if (!(r = calloc(1, sizeof *r)))
		return msk_err_set(err, MSK_ENOMEM, name ? name : "", 0, 0, "out of memory");
	lr_init(&r->l, fp, name);
	rc = read_header(&r->l, &r->h, &r->f, &r->fcap, err);
	if (rc < 0) { msk_rd_free(r); return rc; }
	*out = r;
	return 0;
}

void msk_rd_free(msk_rd *r)
{
	if (!r) return;
	hdr_free(&r->h);
	free(r->f);
	free(r->l.buf);
	free(r);
}

int msk_rd_ncol(const msk_rd *r) { return r ? r->h.ncol : 0; }

const char *msk_rd_name(const msk_rd *r, int col)
{
	return r && col >= 0 && col < r->h.ncol ? r->h.name[col] : NULL;
}

const char *msk_rd_unit(const msk_rd *r, int col)
{
	return r && col >= 0 && col < r->h.ncol ? r->h.unit[col] : NULL;
}

int msk_rd_col(const msk_rd *r, const char *name)
{
	return r ? find_col(r->h.ncol, r->h.name, r->h.unit, name) : -1;
}

int msk_rd_in_degrees(const msk_rd *r) { return r ? r->h.in_degrees : -1; }

int msk_rd_expect(msk_rd *r, int col, int kind, msk_err *err)
{
	if (!r) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "no reader");
	return hdr_expect(&r->h, r->l.name, col, kind, err);
}

long msk_rd_line(const msk_rd *r) { return r ? r->row_line : 0; }

int msk_rd_next(msk_rd *r, double *row, msk_err *err)
{
	char *line;
	int nf, rc, c;
	if (!r || !row) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "no reader");
	rc = read_row(&r->l, &r->h, 0, &line, &r->f, &r->fcap, &nf, err);
	if (rc <= 0) return rc;
	r->row_line = r->l.line;
	for (c = 0; c < nf; c++) {
		int e = parse_num(r->f[c], &row[c]);
		if (!e && r->h.scale) row[c] *= r->h.scale[c];
		if (e) {
			const char *u = r->h.unit[c];
			return msk_err_set(err, e == 2 ? MSK_ERANGE : MSK_EPARSE, r->l.name, r->l.line,
			                   c + 1, "column '%s%s%s%s': %s '%s'", r->h.name[c],
			                   *u ? "[" : "", u, *u ? "]" : "",
			                   e == 2 ? "number out of range" : "bad number", r->f[c]);
		}
	}
	return 1;
}

/* ------------------------------------------------------------------ */
/* msk_wr */

struct msk_wr {
	FILE *fp;
	int format, ncol, in_degrees, flush_each, failed, header_done;
	char **label;     /* TSV: full labels; STO/MOT: unit stripped */
	char **comment;   /* STO/MOT: buffered header comments */
	int ncomment, ccap;
	double *rows;     /* STO/MOT: buffered rows */
	long nrow, rcap;
	char *line;       /* TSV: one formatted row */
	size_t lcap;
};

static void wr_free(msk_wr *w)
{
	if (!w) return;
	free_strv(w->label, w->ncol);
	free_strv(w->comment, w->ncomment);
	free(w->rows);
	free(w->line);
	free(w);
}

int msk_table_format_for_name(const char *name)
{
	size_t n = name ? strlen(name) : 0;
	if (n < 4 || name[n - 4] != '.') return MSK_FMT_TSV;
	if (strcasecmp(name + n - 3, "mot") == 0) return MSK_FMT_MOT;
	if (strcasecmp(name + n - 3, "sto") == 0) return MSK_FMT_STO;
	return MSK_FMT_TSV;
}

msk_wr *msk_wr_new(FILE *fp, int format, int ncol, const char *const *names,
                   int in_degrees)
{
	msk_wr *w;
	char **base = NULL;
	int i, a, b;
	if (!fp || ncol < 1 || !names ||
	    (format != MSK_FMT_TSV && format != MSK_FMT_STO && format != MSK_FMT_MOT))
		return NULL;
	if (!(w = calloc(1, sizeof *w))) return NULL;
	w->fp = fp;
	w->format = format;
	w->in_degrees = in_degrees;
	if (!(w->label = calloc((size_t)ncol, sizeof *w->label)) ||
	    !(base = calloc((size_t)ncol, sizeof *base)))
		goto fail;
	w->ncol = ncol;
	for (i = 0; i < ncol; i++) {
		const char *s = names[i];
		if (!s || !*s || strpbrk(s, "\t\n\r")) goto fail;
		if (format != MSK_FMT_TSV && strchr(s, ' ')) goto fail;
		if (!(base[i] = dupstr(s))) goto fail;
		split_unit(base[i]);
		if (!base[i][0]) goto fail;
		if (!(w->label[i] = dupstr(format == MSK_FMT_TSV ? s : base[i]))) goto fail;
	}
	if (find_dup(ncol, base, &a, &b) != 0) goto fail;
	free_strv(base, ncol);
	if (*msk_prov_command() && msk_wr_comment(w, msk_prov_command()) == MSK_ENOMEM) {   /* provenance */
		wr_free(w);
		return NULL;
	}
	return w;
fail:
	free_strv(base, ncol);
	wr_free(w);
	return NULL;
}

static void wr_put(msk_wr *w, const char *s)
{
	if (fputs(s, w->fp) < 0) w->failed = 1;
}

static void wr_tsv_header(msk_wr *w)
{
	int i;
	if (w->header_done) return;
	w->header_done = 1;
	wr_put(w, "# ");
	for (i = 0; i < w->ncol; i++) {
		if (i) wr_put(w, "\t");
		wr_put(w, w->label[i]);
	}
	wr_put(w, "\n");
}

/* A comment that would read back as part of the OpenSim header proper. */
static int sto_reserved(const char *text)
{
	static const char *const key[] = { "version", "nRows", "nColumns", "inDegrees",
	                                   "DataType", "OpenSimVersion" };
	char *d = dupstr(text), *k, *eq;
	size_t i;
	int r = 0;
	if (!d) return 1;
	k = trim(d, 1);
	if (strcmp(k, "endheader") == 0) r = 1;
	if ((eq = strchr(k, '='))) {
		*eq = 0;
		k = trim(k, 1);
		for (i = 0; i < sizeof key / sizeof *key; i++)
			if (strcasecmp(k, key[i]) == 0) r = 1;
	}
	free(d);
	return r;
}

int msk_wr_comment(msk_wr *w, const char *text)
{
	char *d, *p;
	if (!w || !text) return MSK_EINVAL;
	if (!(d = dupstr(text))) return MSK_ENOMEM;
	for (p = d; *p; p++)
		if (*p == '\n' || *p == '\r') *p = ' ';
	if (w->format == MSK_FMT_TSV) {
		wr_put(w, "## ");
		wr_put(w, d);
		wr_put(w, "\n");
		free(d);
		return w->failed ? MSK_EIO : 0;
	}
	if (sto_reserved(d)) {
		free(d);
		return MSK_EINVAL;
	}
	if (w->ncomment == w->ccap) {
		int nc = w->ccap ? 2 * w->ccap : 8;
		char **v = realloc(w->comment, (size_t)nc * sizeof *v);
		if (!v) { free(d); return MSK_ENOMEM; }
		w->comment = v;
		w->ccap = nc;
	}
	w->comment[w->ncomment++] = d;
	return 0;
}

/* Format one row into w->line; returns its length or MSK_ENOMEM. */
static long fmt_row(msk_wr *w, const double *row)
{
	size_t len = 0;
	int i;
	for (i = 0; i < w->ncol; i++) {
		char b[48];
		int n = msk_fmt_num(b, sizeof b, row[i]);
		if (n < 0 || n >= (int)sizeof b) n = (int)strlen(b);
		if (len + (size_t)n + 2 > w->lcap) {
			size_t nc = w->lcap ? 2 * w->lcap : 256;
			char *nl;
			while (nc < len + (size_t)n + 2) nc *= 2;
			if (!(nl = realloc(w->line, nc))) return MSK_ENOMEM;
			w->line = nl;
			w->lcap = nc;
		}
		memcpy(w->line + len, b, (size_t)n);
		len += (size_t)n;
		w->line[len++] = i + 1 < w->ncol ? '\t' : '\n';
	}
	return (long)len;
}

int msk_wr_row(msk_wr *w, const double *row)
{
	if (!w || !row) return MSK_EINVAL;
	if (w->format == MSK_FMT_TSV) {
		long n;
		wr_tsv_header(w);
		if ((n = fmt_row(w, row)) < 0) return (int)n;
		if (fwrite(w->line, 1, (size_t)n, w->fp) != (size_t)n) w->failed = 1;
		if (w->flush_each && fflush(w->fp) != 0) w->failed = 1;
		return w->failed ? MSK_EIO : 0;
	}
	if (w->nrow == w->rcap) {
		long nc = w->rcap ? 2 * w->rcap : 256;
		double *nr;
		if ((size_t)nc > (size_t)-1 / sizeof *nr / (size_t)w->ncol) return MSK_ENOMEM;
		if (!(nr = realloc(w->rows, (size_t)nc * (size_t)w->ncol * sizeof *nr)))
			return MSK_ENOMEM;
		w->rows = nr;
		w->rcap = nc;
	}
	memcpy(w->rows + (size_t)w->nrow * (size_t)w->ncol, row, (size_t)w->ncol * sizeof *row);
	w->nrow++;
	return 0;
}

void msk_wr_flush_each(msk_wr *w, int on)
{
	if (w) w->flush_each = on != 0;
}

int msk_wr_close(msk_wr *w)
{
	int rc = 0, i;
	long r;
	if (!w) return 0;
	if (w->format == MSK_FMT_TSV) {
		wr_tsv_header(w);
	} else {
		if (fprintf(w->fp, "msk\nversion=1\nnRows=%ld\nnColumns=%d\ninDegrees=%s\n",
		            w->nrow, w->ncol, w->in_degrees > 0 ? "yes" : "no") < 0)
			w->failed = 1;
		for (i = 0; i < w->ncomment; i++) {
			wr_put(w, w->comment[i]);
			wr_put(w, "\n");
		}
		wr_put(w, "endheader\n");
		for (i = 0; i < w->ncol; i++) {
			if (i) wr_put(w, "\t");
			wr_put(w, w->label[i]);
		}
		wr_put(w, "\n");
		for (r = 0; r < w->nrow && !w->failed; r++) {
			long n = fmt_row(w, w->rows + (size_t)r * (size_t)w->ncol);
			if (n < 0) { rc = (int)n; break; }
			if (fwrite(w->line, 1, (size_t)n, w->fp) != (size_t)n) w->failed = 1;
		}
	}
	if (fflush(w->fp) != 0 || ferror(w->fp)) w->failed = 1;
	if (w->failed) rc = MSK_EIO;
	wr_free(w);
	return rc;
}

/* ------------------------------------------------------------------ */
/* msk_afile */

/* The temporary names of the files open now, so that a signal handler can
 * remove them (msk_afile_remove_temps): a name is copied into a free slot
 * before the slot is marked in use, and the mark is cleared only after the
 * rename or unlink, so that the handler never sees a half-written name. */
#define AFILE_SLOTS 32
static char afile_reg[AFILE_SLOTS][1040];
static volatile sig_atomic_t afile_used[AFILE_SLOTS];

static void afile_register(const char *tmp)
{
	int i;
	for (i = 0; i < AFILE_SLOTS; i++)
		if (!afile_used[i]) {
			memcpy(afile_reg[i], tmp, strlen(tmp) + 1);
			afile_used[i] = 1;
			return;
		}
}

static void afile_unregister(const char *tmp)
{
	int i;
	for (i = 0; i < AFILE_SLOTS; i++)
		if (afile_used[i] && !strcmp(afile_reg[i], tmp)) { afile_used[i] = 0; return; }
}

void msk_afile_remove_temps(void)
{
	int i;
	for (i = 0; i < AFILE_SLOTS; i++)
		if (afile_used[i]) unlink(afile_reg[i]);
}

int msk_afile_open(msk_afile *a, const char *path, msk_err *err)
{
	int fd;
	mode_t um;
	if (!a) return MSK_EINVAL;
	memset(a, 0, sizeof *a);
	if (!path || !*path) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "empty file name");
	if (strlen(path) >= sizeof a->path || strlen(path) + 10 >= sizeof a->tmp)
		return msk_err_set(err, MSK_EINVAL, "", 0, 0, "file name too long");
	snprintf(a->path, sizeof a->path, "%s", path);
	if (strcmp(path, "-") == 0) {  /* stdout: nothing to rename */
		a->fp = stdout;
		return 0;
	}
	{
		struct stat st;
		if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
			if (S_ISDIR(st.st_mode))
				return msk_err_set(err, MSK_EIO, path, 0, 0, "is a directory");
			if (!(a->fp = fopen(path, "w")))
				return msk_err_set(err, MSK_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
			a->direct = 1;
			return 0;
		}
	}
	snprintf(a->tmp, sizeof a->tmp, "%s.tmpXXXXXX", path);
	{
		/* no signal between the file's creation and its registration */
		sigset_t set, old;
		sigemptyset(&set);
		sigaddset(&set, SIGTERM); sigaddset(&set, SIGINT); sigaddset(&set, SIGHUP);
		sigprocmask(SIG_BLOCK, &set, &old);
		fd = mkstemp(a->tmp);
		if (fd >= 0) afile_register(a->tmp);
		sigprocmask(SIG_SETMASK, &old, NULL);
	}
	if (fd < 0) {
		int e = errno;
		a->tmp[0] = 0;
		return msk_err_set(err, MSK_EIO, path, 0, 0, "cannot create temporary file: %s",
		                   strerror(e));
	}
	/* mkstemp makes the file 0600; give it the mode a plain fopen would */
	um = umask(0);
	umask(um);
	(void)fchmod(fd, 0666 & ~um);
	if (!(a->fp = fdopen(fd, "w"))) {
		int e = errno;
		close(fd);
		unlink(a->tmp);
		afile_unregister(a->tmp);
		a->tmp[0] = 0;
		return msk_err_set(err, MSK_EIO, path, 0, 0, "cannot open: %s", strerror(e));
	}
	return 0;
}

int msk_afile_commit(msk_afile *a, msk_err *err)
{
	int e = 0;
	if (!a || !a->fp) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "no open file");
	if (a->direct) {   /* a device or FIFO, written in place */
		errno = 0;
		if (fflush(a->fp) != 0 || ferror(a->fp)) e = errno ? errno : EIO;
		if (fclose(a->fp) != 0 && !e) e = errno ? errno : EIO;
		a->fp = NULL;
		a->direct = 0;
		return e ? msk_err_set(err, MSK_EIO, a->path, 0, 0, "write error: %s", strerror(e)) : 0;
	}
	if (!a->tmp[0]) {  /* stdout */
		if (fflush(a->fp) != 0 || ferror(a->fp)) e = errno ? errno : EIO;
		a->fp = NULL;
		return e ? msk_err_set(err, MSK_EIO, "<stdout>", 0, 0, "write error: %s", strerror(e)) : 0;
	}
	errno = 0;
	if (fflush(a->fp) != 0 || ferror(a->fp)) e = errno ? errno : EIO;
	if (!e && fsync(fileno(a->fp)) != 0 && errno != EINVAL && errno != EROFS) e = errno;
	if (fclose(a->fp) != 0 && !e) e = errno ? errno : EIO;
	a->fp = NULL;
	if (!e && rename(a->tmp, a->path) != 0) e = errno;
	if (e) {
		unlink(a->tmp);
		afile_unregister(a->tmp);
		a->tmp[0] = 0;
		return msk_err_set(err, MSK_EIO, a->path, 0, 0, "write error: %s", strerror(e));
	}
	afile_unregister(a->tmp);
	a->tmp[0] = 0;
	return 0;
}

void msk_afile_abort(msk_afile *a)
{
	if (!a) return;
	if (a->fp && (a->tmp[0] || a->direct)) fclose(a->fp);
	a->direct = 0;
	a->fp = NULL;
	if (a->tmp[0]) { unlink(a->tmp); afile_unregister(a->tmp); }
	a->tmp[0] = 0;
}

int msk_rd_ncomment(const msk_rd *r) { return r ? r->h.ncomment : 0; }

const char *msk_rd_comment(const msk_rd *r, int i)
{
	if (!r || i < 0 || i >= r->h.ncomment) return NULL;
	return r->h.comment[i];
}

/* ------------------------------------------------------------------ */
/* .trc marker trajectories (Vicon/OpenSim PathFileType 4) */

void msk_trc_free(msk_trc *t)
{
	if (!t) return;
	free_strv(t->name, t->nmark);
	free(t->frame); free(t->time); free(t->xyz); free(t->line);
	free(t);
}

int msk_trc_marker(const msk_trc *t, const char *name)
{
	int i;
	for (i = 0; t && i < t->nmark; i++)
		if (!strcmp(t->name[i], name)) return i;
	return -1;
}

int msk_trc_unit_factor(const char *u, double *f)
{
	if (!strcmp(u, "mm")) *f = 0.001;
	else if (!strcmp(u, "cm")) *f = 0.01;
	else if (!strcmp(u, "m")) *f = 1;
	else return MSK_ENOTFOUND;
	return 0;
}

/* the header line (keys) and its values: DataRate, NumFrames, NumMarkers, Units */
static int trc_keys(msk_trc *t, char **k, int nk, char **v, int nv, long line, msk_err *err)
{
	int i, got = 0;
	for (i = 0; i < nk; i++) {
		const char *val = i < nv ? v[i] : "";
		double x;
		if (!strcmp(k[i], "Units")) {
			if (msk_trc_unit_factor(val, &t->units))
				return msk_err_set(err, MSK_EPARSE, t->file, line, i + 1,
				                   "Units '%s': unknown (mm, cm or m)", val);
			snprintf(t->unit, sizeof t->unit, "%s", val);
			got |= 1;
			continue;
		}
		if (strcmp(k[i], "DataRate") && strcmp(k[i], "NumFrames") && strcmp(k[i], "NumMarkers")) continue;
		if (parse_num(val, &x) || !isfinite(x) || x < 0)
			return msk_err_set(err, MSK_EPARSE, t->file, line, i + 1, "%s: bad number '%s'", k[i], val);
		if (!strcmp(k[i], "DataRate")) { t->rate = x; got |= 2; }
		else if (!strcmp(k[i], "NumFrames")) {
			if (x != floor(x) || x > 1e9) return msk_err_set(err, MSK_EPARSE, t->file, line, i + 1, "NumFrames: bad count '%s'", val);
			t->nframe_hdr = (long)x;
		}
		else { if (x != floor(x) || x > 100000) return msk_err_set(err, MSK_EPARSE, t->file, line, i + 1, "NumMarkers: bad count '%s'", val);
		       t->nmark_hdr = (int)x; got |= 4; }
	}
	if (!(got & 1)) return msk_err_set(err, MSK_EPARSE, t->file, line, 0, "no Units in the header");
	if (!(got & 4)) return msk_err_set(err, MSK_EPARSE, t->file, line, 0, "no NumMarkers in the header");
	return 0;
}

int msk_trc_read_fp(FILE *fp, const char *name, msk_trc **out, msk_err *err)
{
	struct lr l;
	msk_trc *t;
	char *s, **f = NULL, **keys = NULL;
	int nl, fcap = 0, n, nkeys = 0, rc = 0, i, stage = 0;
	long cap = 0;
	*out = NULL;
	lr_init(&l, fp, name);
	if (!(t = calloc(1, sizeof *t))) return MSK_ENOMEM;
	snprintf(t->file, sizeof t->file, "%s", l.name);
	t->nframe_hdr = -1;
	/* header: PathFileType line, keys, values, marker names, X1 Y1 Z1 ... */
	while (stage < 5 && (rc = lr_get(&l, &s, &nl, err)) == 1) {
		rc = 0;
		if (stage == 0) {
			if (strncmp(s, "PathFileType", 12)) { rc = msk_err_set(err, MSK_EPARSE, l.name, l.line, 1, "not a .trc file (no PathFileType line)"); break; }
			stage = 1;
			continue;
		}
		if ((n = split(s, 0, &f, &fcap)) < 0) { rc = nomem(err, &l); break; }
		if (stage == 1) {
			keys = calloc((size_t)(n ? n : 1), sizeof *keys);
			if (!keys) { rc = nomem(err, &l); break; }
			for (i = 0; i < n; i++) if (!(keys[i] = dupstr(f[i]))) { rc = nomem(err, &l); break; }
			nkeys = n;
			if (rc) break;
			stage = 2;
		} else if (stage == 2) {
			if ((rc = trc_keys(t, keys, nkeys, f, n, l.line, err))) break;
			stage = 3;
		} else if (stage == 3) {
			int k = 0;
			if (n < 2 || strcmp(f[0], "Frame#") || strcmp(f[1], "Time")) {
				rc = msk_err_set(err, MSK_EPARSE, l.name, l.line, 1, "expected 'Frame#<TAB>Time<TAB>marker names'");
				break;
			}
			t->name = calloc((size_t)(t->nmark_hdr ? t->nmark_hdr : 1), sizeof *t->name);
			if (!t->name) { rc = nomem(err, &l); break; }
			for (i = 2; i < n && !rc; i++) {
				if (!*f[i]) continue;
				if (k >= t->nmark_hdr) { rc = msk_err_set(err, MSK_EPARSE, l.name, l.line, i + 1, "more marker names than NumMarkers (%d)", t->nmark_hdr); break; }
				if (msk_trc_marker(t, f[i]) >= 0) { rc = msk_err_set(err, MSK_EPARSE, l.name, l.line, i + 1, "marker '%s' named twice", f[i]); break; }
				if (!(t->name[k] = dupstr(f[i]))) { rc = nomem(err, &l); break; }
				t->nmark = ++k;
			}
			if (rc) break;
			if (k < t->nmark_hdr) { rc = msk_err_set(err, MSK_EPARSE, l.name, l.line, 0, "%d marker names, NumMarkers says %d", k, t->nmark_hdr); break; }
			stage = 4;
		} else if (stage == 4) {
			int k = 0;
			for (i = 0; i < n; i++) if (*f[i]) k++;
			if (k != 3 * t->nmark) { rc = msk_err_set(err, MSK_EPARSE, l.name, l.line, 0, "%d coordinate labels (X1 Y1 Z1 ...), want 3 per marker (%d)", k, 3 * t->nmark); break; }
			stage = 5;
		}
	}
	if (!rc && stage < 5) rc = msk_err_set(err, MSK_EPARSE, l.name, l.line, 0, "truncated .trc header");
	/* frames */
	while (!rc && (rc = lr_get(&l, &s, &nl, err)) == 1) {
		double *x;
		double fr, tm;
		rc = 0;
		if (is_blank(s, 1)) continue;
		if ((n = split(s, 0, &f, &fcap)) < 0) { rc = nomem(err, &l); break; }
		while (n > 2 && !*f[n - 1]) n--;   /* trailing empty fields: missing markers */
		if (n > 2 + 3 * t->nmark) { rc = msk_err_set(err, MSK_EPARSE, l.name, l.line, 3 + 3 * t->nmark, "%d fields, more than Frame#, Time and 3 x %d markers", n, t->nmark); break; }
		if (t->nframe == cap) {
			long nc = cap ? 2 * cap : 256;
			int *nf = realloc(t->frame, (size_t)nc * sizeof *nf);
			double *nt = nf ? realloc(t->time, (size_t)nc * sizeof *nt) : NULL;
			long *nli;
			double *nx;
			if (nf) t->frame = nf;
			if (nt) t->time = nt;
			nli = nt ? realloc(t->line, (size_t)nc * sizeof *nli) : NULL;
			if (nli) t->line = nli;
			nx = nli ? realloc(t->xyz, (size_t)nc * 3 * (size_t)(t->nmark ? t->nmark : 1) * sizeof *nx) : NULL;
			if (!nx) { rc = nomem(err, &l); break; }
			t->xyz = nx;
			cap = nc;
		}
		if (n < 2 || parse_num(f[0], &fr) || fr != floor(fr) || fabs(fr) > 2e9) { rc = msk_err_set(err, MSK_EPARSE, l.name, l.line, 1, "bad frame number '%s'", n ? f[0] : ""); break; }
		if (parse_num(f[1], &tm) || !isfinite(tm)) { rc = msk_err_set(err, MSK_EPARSE, l.name, l.line, 2, "bad time '%s'", f[1]); break; }
		if (t->nframe && !(tm > t->time[t->nframe - 1])) { rc = msk_err_set(err, MSK_EPARSE, l.name, l.line, 2, "time %g does not increase (previous %g)", tm, t->time[t->nframe - 1]); break; }
		x = t->xyz + (size_t)t->nframe * 3 * (size_t)t->nmark;
		for (i = 0; i < 3 * t->nmark; i++) {
			int c = 2 + i;
			if (c >= n || !*f[c]) { x[i] = NAN; continue; }
			if (parse_num(f[c], &x[i]) || isinf(x[i])) { rc = msk_err_set(err, MSK_EPARSE, l.name, l.line, c + 1, "marker %s %c: bad number '%s'", t->name[i / 3], "XYZ"[i % 3], f[c]); break; }
			x[i] *= t->units;
		}
		if (rc) break;
		/* a marker is there with all three coordinates or missing */
		for (i = 0; i < t->nmark; i++)
			if (isnan(x[3 * i]) || isnan(x[3 * i + 1]) || isnan(x[3 * i + 2])) x[3 * i] = x[3 * i + 1] = x[3 * i + 2] = NAN;
		t->frame[t->nframe] = (int)fr;
		t->time[t->nframe] = tm;
		t->line[t->nframe] = l.line;
		t->nframe++;
	}
	free(l.buf);
	free(f);
	free_strv(keys, nkeys);
	if (rc < 0) { msk_trc_free(t); return rc; }
	if (t->nframe == 0) { msk_trc_free(t); return msk_err_set(err, MSK_EPARSE, l.name, l.line, 0, "no frames"); }
	*out = t;
	return 0;
}

int msk_trc_read(const char *path, msk_trc **out, msk_err *err)
{
	FILE *fp;
	int rc;
	*out = NULL;
	if (!strcmp(path, "-")) return msk_trc_read_fp(stdin, "<stdin>", out, err);
	if (!(fp = fopen(path, "r"))) return msk_err_set(err, MSK_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
	rc = msk_trc_read_fp(fp, path, out, err);
	fclose(fp);
	return rc;
}

int msk_trc_frames(const msk_trc *trc, double t0, double t1, long *f0, long *f1, msk_err *err)
{
	double dt = trc->nframe > 1 ? (trc->time[trc->nframe - 1] - trc->time[0]) / (double)(trc->nframe - 1) : 0;
	double tol = 1e-6 + 1e-3 * dt;
	long f;
	*f0 = -1; *f1 = -2;
	for (f = 0; f < trc->nframe; f++)
		if (trc->time[f] >= t0 - tol && trc->time[f] <= t1 + tol) {
			if (*f0 < 0) *f0 = f;
			*f1 = f;
		}
	if (*f0 < 0)
		return msk_err_set(err, MSK_ERANGE, trc->file, 0, 0, "time range %g..%g s holds no frame (the file runs %g..%g s)",
		                   t0, t1, trc->time[0], trc->time[trc->nframe - 1]);
	return 0;
}

int msk_trc_average(const msk_trc *t, long f0, long f1, msk_trc **out)
{
	msk_trc *a;
	long f;
	int k, i;
	*out = NULL;
	if (f0 < 0 || f1 >= t->nframe || f1 < f0) return MSK_EINVAL;
	if (!(a = calloc(1, sizeof *a))) return MSK_ENOMEM;
	*a = *t;
	a->name = calloc((size_t)t->nmark + 1, sizeof *a->name);
	a->frame = malloc(sizeof *a->frame);
	a->time = malloc(sizeof *a->time);
	a->line = malloc(sizeof *a->line);
	a->xyz = calloc((size_t)t->nmark * 3 + 1, sizeof *a->xyz);
	a->nmark = 0;
	if (!a->name || !a->frame || !a->time || !a->line || !a->xyz) { msk_trc_free(a); return MSK_ENOMEM; }
	for (k = 0; k < t->nmark; k++) {
		if (!(a->name[k] = dupstr(t->name[k]))) { msk_trc_free(a); return MSK_ENOMEM; }
		a->nmark = k + 1;
	}
	a->nframe = 1;
	a->frame[0] = t->frame[f0];
	a->time[0] = (t->time[f0] + t->time[f1]) / 2;
	a->line[0] = t->line[f0];
	for (k = 0; k < t->nmark; k++) {
		double s[3] = { 0, 0, 0 };
		long n = 0;
		for (f = f0; f <= f1; f++) {
			const double *x = t->xyz + ((size_t)f * (size_t)t->nmark + (size_t)k) * 3;
			if (isnan(x[0])) continue;
			for (i = 0; i < 3; i++) s[i] += x[i];
			n++;
		}
		for (i = 0; i < 3; i++) a->xyz[3 * k + i] = n ? s[i] / (double)n : NAN;
	}
	*out = a;
	return 0;
}

int msk_trc_write(FILE *fp, const char *fname, double rate, int nmark, const char *const *names, long nframe,
                  const double *time, const double *x)
{
	long f;
	int k, i;
	char b[64];
	fprintf(fp, "PathFileType\t4\t(X/Y/Z)\t%s\n", fname);
	fputs("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n", fp);
	msk_fmt_num(b, sizeof b, rate);
	fprintf(fp, "%s\t%s\t%ld\t%d\tmm\t%s\t1\t%ld\n", b, b, nframe, nmark, b, nframe);
	fputs("Frame#\tTime", fp);
	for (k = 0; k < nmark; k++) fprintf(fp, "\t%s\t\t", names[k]);
	fputs("\n\t", fp);
	for (k = 0; k < nmark; k++) fprintf(fp, "\tX%d\tY%d\tZ%d", k + 1, k + 1, k + 1);
	fputs("\n\n", fp);
	for (f = 0; f < nframe; f++) {
		msk_fmt_num(b, sizeof b, time[f]);
		fprintf(fp, "%ld\t%s", f + 1, b);
		for (k = 0; k < nmark; k++)
			for (i = 0; i < 3; i++) {
				double v = x[((size_t)f * (size_t)nmark + (size_t)k) * 3 + (size_t)i];
				if (isnan(v)) fputs("\t", fp);
				else { msk_fmt_num(b, sizeof b, 1000 * v); fprintf(fp, "\t%s", b); }
			}
		fputc('\n', fp);
	}
	return ferror(fp) ? MSK_EIO : 0;
}
