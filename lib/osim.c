/* SPDX-License-Identifier: BSD-2-Clause */
/* osim.c -- import an OpenSim model (.osim, XML) into an msk_model.
 *
 * Two layouts are read, told apart by their structure, not by the Version:
 *   2.x/3.x: each Body holds its Joint (<Joint><CustomJoint> with parent_body,
 *            location_in_parent, orientation_in_parent, location, orientation);
 *            coordinates in the joint's CoordinateSet; path points name their
 *            <body>.
 *   4.x:     <Ground>, a BodySet and a JointSet; joints connect frames
 *            (socket_parent_frame, socket_child_frame) that are bodies or
 *            PhysicalOffsetFrames (a translation and xyz body-fixed orientation
 *            in another frame); references are component paths
 *            ("/bodyset/femur_r", "../femur_r", "femur_r_offset").
 * Bodies are stored parent before child whatever the file order.  Every joint
 * becomes the six-axis form of msk_joint (three rotations in body-fixed order,
 * three translations), with OpenSim's coordinate order for the standard joint
 * types.  CoordinateCouplerConstraints become coupled coordinates.  Elements
 * that have no place in the model are counted and listed in the report; they
 * never make the import fail.  Data errors (broken references, bad numbers)
 * fail with MSK_EPARSE and the file:line of the element at fault.
 *
 * libxml2 never prints: its errors are caught by a structured handler on the
 * parser context; the file is read by us (no libxml2 I/O, no network).
 */
#include "msk.h"

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <libxml/xmlerror.h>

#include <ctype.h>
#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define MAXJC 16        /* coordinates of one joint */
#define MAXDEPTH 32     /* frame chains */

/* ---- raw elements found in the document ---- */
typedef struct rbody {
	char name[MSK_NAME];
	xmlNode *node;          /* Body or Ground element */
	xmlNode *jnode;         /* 2.x: the joint element nested in it */
	int joint;              /* raw joint whose child it is, -1 */
	int idx;                /* model body index once placed, -1 before */
} rbody;

typedef struct rjoint {
	xmlNode *node;
	int parent, child;      /* raw body indices */
	double pl[3], po[3], cl[3], co[3];
} rjoint;

typedef struct rframe {
	char name[MSK_NAME];
	char owner[MSK_NAME];   /* name of the component that holds it */
	xmlNode *node;
} rframe;

typedef struct tally {
	char tag[MSK_NAME];
	int n;
} tally;

typedef struct ctx {
	const char *path;
	msk_model *m;
	msk_osim_report *rep;
	msk_err *err;
	int rc;                 /* first error */
	xmlNode *model;
	int nb, capb;
	rbody *b;
	int nj, capj;
	rjoint *j;
	int nf, capf;
	rframe *f;
	int nt, capt;
	tally *t;
	int ground;             /* raw index of ground */
} ctx;

/* ---------------------------------------------------------------- helpers */

static int is_el(const xmlNode *n) { return n && n->type == XML_ELEMENT_NODE; }

static int tag_is(const xmlNode *n, const char *name)
{
	return is_el(n) && !strcmp((const char *)n->name, name);
}

/* Copy s into d (size n), cut to fit. */
static void scpy(char *d, size_t n, const char *s)
{
	size_t l = strlen(s);
	if (l >= n) l = n - 1;
	memcpy(d, s, l);
	d[l] = 0;
}

static const char *tag(const xmlNode *n) { return (const char *)n->name; }

static xmlNode *first_el(xmlNode *n)
{
	xmlNode *c;
	for (c = n ? n->children : NULL; c; c = c->next)
		if (is_el(c)) return c;
	return NULL;
}

static xmlNode *next_el(xmlNode *n)
{
	for (n = n->next; n; n = n->next)
		if (is_el(n)) return n;
	return NULL;
}

static xmlNode *kid(xmlNode *n, const char *name)
{
	xmlNode *c;
	for (c = first_el(n); c; c = next_el(c))
		if (tag_is(c, name)) return c;
	return NULL;
}

/* Element children of <name><objects>...</objects></name> (or of the node
 * itself when it has no <objects>). */
static xmlNode *objects(xmlNode *set)
{
	xmlNode *o = kid(set, "objects");
	return o ? first_el(o) : NULL;
}

static long lineno(const xmlNode *n) { return n ? xmlGetLineNo(n) : 0; }

/* Trimmed text content of n, malloc'd (free()); NULL when out of memory. */
static char *text(const xmlNode *n)
{
	xmlChar *s = n ? xmlNodeGetContent(n) : NULL;
	const char *p = s ? (const char *)s : "";
	size_t len;
	char *r;
	while (*p && isspace((unsigned char)*p)) p++;
	len = strlen(p);
	while (len && isspace((unsigned char)p[len - 1])) len--;
	r = malloc(len + 1);
	if (r) { memcpy(r, p, len); r[len] = 0; }
	if (s) xmlFree(s);
	return r;
}

/* Text of the child element name into buf ("" when absent). 1 if present. */
static int kid_str(xmlNode *n, const char *name, char *buf, size_t sz)
{
	xmlNode *c = kid(n, name);
	char *s;
	buf[0] = 0;
	if (!c) return 0;
	s = text(c);
	if (s) { snprintf(buf, sz, "%s", s); free(s); }
	return 1;
}

static void attr_name(const xmlNode *n, char *buf, size_t sz)
{
	xmlChar *a = xmlGetProp(n, (const xmlChar *)"name");
	snprintf(buf, sz, "%s", a ? (const char *)a : "");
	if (a) xmlFree(a);
}

/* Last component of a component path: "/bodyset/femur_r" -> "femur_r". */
static const char *last_comp(const char *s)
{
	const char *p = strrchr(s, '/');
	return p ? p + 1 : s;
}

static int fail(ctx *c, const xmlNode *n, int code, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 4, 5)))
#endif
	;
static int fail(ctx *c, const xmlNode *n, int code, const char *fmt, ...)
{
	char msg[512];
	va_list ap;
	if (c->rc) return c->rc;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	c->rc = code;
	msk_err_set(c->err, code, c->path, lineno(n), 0, "%s", msg);
	return code;
}

static void note(ctx *c, const xmlNode *n, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 3, 4)))
#endif
	;
static void note(ctx *c, const xmlNode *n, const char *fmt, ...)
{
	char msg[480], line[512];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	if (n && lineno(n) > 0) snprintf(line, sizeof line, "line %ld: %s", lineno(n), msg);
	else scpy(line, sizeof line, msg);
	if (msk_msgs_add(&c->rep->msgs, "%s", line)) c->rc = c->rc ? c->rc : MSK_ENOMEM;
}

/* Count an element that is not mapped. */
static void unmapped(ctx *c, const char *t)
{
	int i;
	for (i = 0; i < c->nt; i++)
		if (!strcmp(c->t[i].tag, t)) { c->t[i].n++; return; }
	if (c->nt == c->capt) {
		int nc = c->capt ? 2 * c->capt : 16;
		tally *p = realloc(c->t, sizeof *p * (size_t)nc);
		if (!p) { c->rc = c->rc ? c->rc : MSK_ENOMEM; return; }
		c->t = p; c->capt = nc;
	}
	scpy(c->t[c->nt].tag, sizeof c->t[c->nt].tag, t);
	c->t[c->nt++].n = 1;
}

/* an element's name, whole (a name cut short could collide with another, or
 * no longer match the tables that name it); the rule is lib/valid.c's */
static int copy_name(ctx *c, const xmlNode *n, char *dst, const char *src)
{
	msk_why w;
	if (msk_model_valid_name(src, &w)) return fail(c, n, MSK_EPARSE, "<%s>: %s", tag(n), w.msg);
	memcpy(dst, src, strlen(src) + 1);
	return 0;
}

/* Parse whitespace-separated numbers; *out malloc'd. */
static int num_list(ctx *c, xmlNode *n, double **out, int *count)
{
	char *s = text(n), *p, *e;
	int cap = 8, k = 0;
	double *v;
	*out = NULL; *count = 0;
	if (!s) return fail(c, n, MSK_ENOMEM, "out of memory");
	v = malloc(sizeof *v * (size_t)cap);
	if (!v) { free(s); return fail(c, n, MSK_ENOMEM, "out of memory"); }
	for (p = s; ; p = e) {
		double x;
		while (*p && isspace((unsigned char)*p)) p++;
		if (!*p) break;
		errno = 0;
		x = strtod(p, &e);
		if (e == p || (*e && !isspace((unsigned char)*e)) || !isfinite(x)) {
			char bad[40];
			size_t l = strcspn(p, " \t\r\n");
			snprintf(bad, sizeof bad, "%.*s", (int)(l < 39 ? l : 39), p);
			free(s); free(v);
			return fail(c, n, MSK_EPARSE, "<%s>: bad number '%s'", tag(n), bad);
		}
		if (k == cap) {
			double *nv = realloc(v, sizeof *v * (size_t)(cap *= 2));
			if (!nv) { free(s); free(v); return fail(c, n, MSK_ENOMEM, "out of memory"); }
			v = nv;
		}
		v[k++] = x;
	}
	free(s);
	*out = v; *count = k;
	return 0;
}

/* Exactly nwant numbers from child `name` of n into v; absent: v unchanged,
 * returns 1; 0 on success, negative on error. */
static int kid_nums(ctx *c, xmlNode *n, const char *name, double *v, int nwant)
{
	xmlNode *k = kid(n, name);
	double *a;
	int cnt, i, rc;
	if (!k) return 1;
	if ((rc = num_list(c, k, &a, &cnt))) return rc;
	if (cnt != nwant) {
		free(a);
		return fail(c, k, MSK_EPARSE, "<%s>: %d number%s, want %d", name, cnt,
		            cnt == 1 ? "" : "s", nwant);
	}
	for (i = 0; i < nwant; i++) v[i] = a[i];
	free(a);
	return 0;
}

static int kid_num(ctx *c, xmlNode *n, const char *name, double *v)
{
	return kid_nums(c, n, name, v, 1);
}

/* Boolean child: 1/0 into *v when present. */
static int kid_bool(ctx *c, xmlNode *n, const char *name, int *v)
{
	char b[32];
	if (!kid_str(n, name, b, sizeof b)) return 1;
	if (!strcasecmp(b, "true") || !strcmp(b, "1")) *v = 1;
	else if (!strcasecmp(b, "false") || !strcmp(b, "0")) *v = 0;
	else return fail(c, kid(n, name), MSK_EPARSE, "<%s>: bad boolean '%s'", name, b);
	return 0;
}

/* msk's own values, which OpenSim has no property for, carried by msk's
 * exporter (lib/osim_export.c) as attributes in the MSK_OSIM_NS namespace
 * (OpenSim reads only the name attribute): 1 when absent, 0 when read. */
static int msk_attr(ctx *c, xmlNode *n, const char *name, double *v)
{
	xmlChar *a = xmlGetNsProp(n, (const xmlChar *)name, (const xmlChar *)MSK_OSIM_NS);
	char *e;
	double x;
	if (!a) return 1;
	x = strtod((const char *)a, &e);
	if (e == (char *)a || *e || !isfinite(x)) {
		fail(c, n, MSK_EPARSE, "<%s>: bad number '%.40s' in attribute msk:%s", tag(n), (const char *)a, name);
		xmlFree(a);
		return c->rc;
	}
	xmlFree(a);
	*v = x;
	return 0;
}

/* ---------------------------------------------------------------- rotations */

/* R = Rx(a0) Ry(a1) Rz(a2), row-major (xyz body-fixed, OpenSim's orientation). */
static void rot_xyz(const double a[3], double R[9])
{
	double ca = cos(a[0]), sa = sin(a[0]), cb = cos(a[1]), sb = sin(a[1]);
	double cc = cos(a[2]), sc = sin(a[2]);
	R[0] = cb * cc;                R[1] = -cb * sc;               R[2] = sb;
	R[3] = ca * sc + sa * sb * cc; R[4] = ca * cc - sa * sb * sc; R[5] = -sa * cb;
	R[6] = sa * sc - ca * sb * cc; R[7] = sa * cc + ca * sb * sc; R[8] = ca * cb;
}

static void xyz_of(const double R[9], double a[3])
{
	double s = R[2] > 1 ? 1 : R[2] < -1 ? -1 : R[2];
	a[1] = asin(s);
	if (fabs(s) < 1 - 1e-12) {
		a[0] = atan2(-R[5], R[8]);
		a[2] = atan2(-R[1], R[0]);
	} else {
		a[0] = atan2(R[7], R[4]);
		a[2] = 0;
	}
	a[0] += 0.0; a[1] += 0.0; a[2] += 0.0;  /* no -0 */
}

static void mat_mul(const double A[9], const double B[9], double C[9])
{
	int i, k;
	for (i = 0; i < 3; i++)
		for (k = 0; k < 3; k++)
			C[3 * i + k] = A[3 * i] * B[k] + A[3 * i + 1] * B[3 + k] + A[3 * i + 2] * B[6 + k];
}

static void mat_vec(const double A[9], const double v[3], double o[3])
{
	int i;
	for (i = 0; i < 3; i++) o[i] = A[3 * i] * v[0] + A[3 * i + 1] * v[1] + A[3 * i + 2] * v[2];
}

static int is_identity(const double R[9])
{
	int i;
	for (i = 0; i < 9; i++)
		if (fabs(R[i] - (i % 4 == 0 ? 1 : 0)) > 1e-12) return 0;
	return 1;
}

static void ident(double R[9])
{
	int i;
	for (i = 0; i < 9; i++) R[i] = i % 4 == 0 ? 1 : 0;
}

/* ---------------------------------------------------------------- frames */

static int rbody_find(const ctx *c, const char *name)
{
	int i;
	for (i = 0; i < c->nb; i++)
		if (!strcmp(c->b[i].name, name)) return i;
	return -1;
}

static int add_frame(ctx *c, xmlNode *n, const char *owner)
{
	rframe *f;
	char nm[256];
	if (c->nf == c->capf) {
		int nc = c->capf ? 2 * c->capf : 32;
		rframe *p = realloc(c->f, sizeof *p * (size_t)nc);
		if (!p) return fail(c, n, MSK_ENOMEM, "out of memory");
		c->f = p; c->capf = nc;
	}
	f = &c->f[c->nf++];
	attr_name(n, nm, sizeof nm);
	scpy(f->name, sizeof f->name, nm);
	scpy(f->owner, sizeof f->owner, owner ? owner : "");
	f->node = n;
	return 0;
}

/* Every PhysicalOffsetFrame of the document (outside <defaults>), with the
 * name of the nearest named ancestor as its owner. */
static int collect_frames(ctx *c, xmlNode *n, const char *owner)
{
	xmlNode *k;
	for (k = first_el(n); k; k = next_el(k)) {
		char nm[MSK_NAME];
		int rc;
		if (tag_is(k, "defaults")) continue;
		if (tag_is(k, "PhysicalOffsetFrame") && (rc = add_frame(c, k, owner))) return rc;
		attr_name(k, nm, sizeof nm);
		if ((rc = collect_frames(c, k, nm[0] ? nm : owner))) return rc;
	}
	return 0;
}

/* Resolve a frame reference to a raw body and the frame's pose in that body.
 * owner: the component the reference is made from (its own frames first).
 * Returns 0, or -1 when not found (no error set). */
static int resolve(ctx *c, const char *ref, const char *owner, int *body,
                   double p[3], double R[9], double ang[3], int depth)
{
	char buf[256], hint[MSK_NAME] = "";
	const char *last;
	char *s;
	int i, fi = -1, want_body = 0;
	scpy(buf, sizeof buf, ref);
	last = last_comp(buf);
	if (!*last) return -1;
	/* the component before the last one names the owner of a frame */
	if (last != buf) {
		s = buf + (last - buf) - 1; /* the '/' */
		*s = 0;
		{
			const char *pv = last_comp(buf);
			want_body = !strcmp(pv, "bodyset");
			if (*pv && strcmp(pv, "..") && strcmp(pv, ".") && !want_body &&
			    strcmp(pv, "jointset"))
				scpy(hint, sizeof hint, pv);
		}
	}
	if (!hint[0] && owner) scpy(hint, sizeof hint, owner);
	/* ".." from a frame held by a body: that body */
	if (!strcmp(last, "..") && owner && *owner) { last = owner; want_body = 1; }
	if (hint[0] && !want_body)
		for (i = 0; i < c->nf && fi < 0; i++)
			if (!strcmp(c->f[i].name, last) && !strcmp(c->f[i].owner, hint)) fi = i;
	if (fi < 0) {
		int b = rbody_find(c, last);
		if (b < 0 && !strcmp(last, "ground")) b = c->ground;
		if (b >= 0) {
			*body = b;
			p[0] = p[1] = p[2] = 0;
			ident(R);
			if (ang) ang[0] = ang[1] = ang[2] = 0;
			return 0;
		}
		for (i = 0; i < c->nf && fi < 0 && !want_body; i++)
			if (!strcmp(c->f[i].name, last)) fi = i;
	}
	if (fi < 0 || depth > MAXDEPTH) return -1;
	{
		rframe *f = &c->f[fi];
		char par[256];
		double t[3] = { 0, 0, 0 }, o[3] = { 0, 0, 0 }, pp[3], PR[9], Ro[9], tt[3];
		if (!kid_str(f->node, "socket_parent", par, sizeof par) || !par[0]) return -1;
		if (resolve(c, par, f->owner, body, pp, PR, NULL, depth + 1)) return -1;
		if (kid_nums(c, f->node, "translation", t, 3) < 0) return -1;
		if (kid_nums(c, f->node, "orientation", o, 3) < 0) return -1;
		mat_vec(PR, t, tt);
		for (i = 0; i < 3; i++) p[i] = pp[i] + tt[i];
		rot_xyz(o, Ro);
		mat_mul(PR, Ro, R);
		/* keep the file's angles when the frame sits on its body directly */
		if (ang) {
			if (is_identity(PR)) memcpy(ang, o, sizeof o);
			else xyz_of(R, ang);
		}
	}
	return 0;
}

/* ---------------------------------------------------------------- functions */

static int is_fn_tag(const char *t)
{
	static const char *known[] = { "Constant", "LinearFunction", "PolynomialFunction",
		"NaturalCubicSpline", "SimmSpline", "GCVSpline", "PiecewiseLinearFunction",
		"MultiplierFunction", "PiecewiseConstantFunction", "StepFunction", "Sine",
		"FunctionAdapter", "ExpressionBasedFunction", NULL };
	int i;
	size_t l = strlen(t);
	for (i = 0; known[i]; i++)
		if (!strcmp(t, known[i])) return 1;
	return (l > 8 && !strcmp(t + l - 8, "Function")) || (l > 6 && !strcmp(t + l - 6, "Spline"));
}

/* The function element held by n: through a 2.x <function> wrapper, or the
 * first child that is a function (4.x: <SimmSpline name="function">). */
static xmlNode *find_fn(xmlNode *n)
{
	xmlNode *k, *w = kid(n, "function");
	if (w) {
		for (k = first_el(w); k; k = next_el(k))
			if (is_fn_tag(tag(k))) return k;
		return first_el(w);
	}
	for (k = first_el(n); k; k = next_el(k)) {
		xmlChar *a;
		int named;
		if (is_fn_tag(tag(k))) return k;
		a = xmlGetProp(k, (const xmlChar *)"name");
		named = a && !strcmp((const char *)a, "function");
		if (a) xmlFree(a);
		if (named) return k;
	}
	return NULL;
}

static int fn_xy(ctx *c, xmlNode *fe, int type, msk_fn *f, const char *what)
{
	double *x = NULL, *y = NULL;
	int nx = 0, ny = 0, rc;
	xmlNode *kx = kid(fe, "x"), *ky = kid(fe, "y");
	if (!kx || !ky) return fail(c, fe, MSK_EPARSE, "%s of %s: missing <x> or <y>", tag(fe), what);
	if ((rc = num_list(c, kx, &x, &nx)) || (rc = num_list(c, ky, &y, &ny))) {
		free(x); free(y);
		return rc;
	}
	if (nx != ny || nx < 1) {
		free(x); free(y);
		return fail(c, fe, MSK_EPARSE, "%s of %s: %d x and %d y values", tag(fe), what, nx, ny);
	}
	rc = msk_fn_set(f, type, nx, x, y);
	free(x); free(y);
	if (rc == MSK_ERANGE)
		return fail(c, fe, MSK_EPARSE, "%s of %s: knots not strictly increasing", tag(fe), what);
	if (rc) return fail(c, fe, rc, "%s of %s: %s", tag(fe), what, msk_strerror(rc));
	return 0;
}

static int set_const(ctx *c, const xmlNode *n, msk_fn *f, double v)
{
	int rc = msk_fn_set(f, MSK_FN_CONST, 1, NULL, &v);
	return rc ? fail(c, n, rc, "%s", msk_strerror(rc)) : 0;
}

/* Read the function element fe into f.  what: for messages. */
static int fn_elem(ctx *c, xmlNode *fe, msk_fn *f, const char *what, int depth)
{
	const char *t = tag(fe);
	int rc;
	if (depth > MAXDEPTH) return fail(c, fe, MSK_EPARSE, "functions of %s nested too deep", what);
	if (!strcmp(t, "Constant")) {
		double v = 0;
		if ((rc = kid_num(c, fe, "value", &v)) < 0) return rc;
		return set_const(c, fe, f, v);
	}
	if (!strcmp(t, "LinearFunction")) {
		double k[2] = { 1, 0 };
		if ((rc = kid_nums(c, fe, "coefficients", k, 2)) < 0) return rc;
		rc = msk_fn_set(f, MSK_FN_LINEAR, 2, NULL, k);
		return rc ? fail(c, fe, rc, "%s", msk_strerror(rc)) : 0;
	}
	if (!strcmp(t, "PolynomialFunction")) {
		double *k = NULL, tmp;
		int n = 0, i;
		xmlNode *kc = kid(fe, "coefficients");
		if (!kc) return set_const(c, fe, f, 0);
		if ((rc = num_list(c, kc, &k, &n))) return rc;
		if (n == 0) { free(k); return set_const(c, fe, f, 0); }
		for (i = 0; i < n / 2; i++) { /* OpenSim: highest power first */
			tmp = k[i]; k[i] = k[n - 1 - i]; k[n - 1 - i] = tmp;
		}
		rc = msk_fn_set(f, MSK_FN_POLY, n, NULL, k);
		free(k);
		return rc ? fail(c, fe, rc, "%s", msk_strerror(rc)) : 0;
	}
	/* OpenSim's NaturalCubicSpline is not a natural spline: its
	 * calcCoefficients uses the Forsythe-Malcolm-Moler end conditions, the
	 * same algorithm as SimmSpline (opensim-core
	 * OpenSim/Common/NaturalCubicSpline.cpp), so both map to MSK_FN_SIMM. */
	if (!strcmp(t, "NaturalCubicSpline")) return fn_xy(c, fe, MSK_FN_SIMM, f, what);
	if (!strcmp(t, "SimmSpline")) return fn_xy(c, fe, MSK_FN_SIMM, f, what);
	if (!strcmp(t, "PiecewiseLinearFunction")) return fn_xy(c, fe, MSK_FN_PWLINEAR, f, what);
	if (!strcmp(t, "GCVSpline")) {
		note(c, fe, "GCVSpline of %s: read as a natural cubic spline through its knots", what);
		return fn_xy(c, fe, MSK_FN_SPLINE, f, what);
	}
	if (!strcmp(t, "MultiplierFunction")) {
		double s = 1;
		xmlNode *in = find_fn(fe);
		if ((rc = kid_num(c, fe, "scale", &s)) < 0) return rc;
		if (!in) {
			note(c, fe, "MultiplierFunction of %s has no function: constant 0", what);
			return set_const(c, fe, f, 0);
		}
		if ((rc = fn_elem(c, in, f, what, depth + 1))) return rc;
		f->scale *= s;
		return 0;
	}
	note(c, fe, "function %s of %s not supported: constant 0", t, what);
	return set_const(c, fe, f, 0);
}

/* Function held by n (see find_fn).  *found = 0 when there is none (f = 0). */
static int fn_of(ctx *c, xmlNode *n, msk_fn *f, const char *what, int *found)
{
	xmlNode *fe = n ? find_fn(n) : NULL;
	if (found) *found = fe != NULL;
	if (!fe) return set_const(c, n, f, 0);
	return fn_elem(c, fe, f, what, 0);
}

/* f + v (shift a function's value), used for moving points in offset frames. */
static void fn_shift(msk_fn *f, double v)
{
	int i;
	if (f->scale == 0 || v == 0) return;
	v /= f->scale;
	switch (f->type) {
	case MSK_FN_CONST: case MSK_FN_POLY:
		if (f->n) f->y[0] += v;
		break;
	case MSK_FN_LINEAR:
		f->y[1] += v;
		break;
	default:
		for (i = 0; i < f->n; i++) f->y[i] += v;
		msk_fn_prepare(f);
	}
}

/* ---------------------------------------------------------------- bodies */

static int add_rbody(ctx *c, xmlNode *n, xmlNode *jn)
{
	rbody *b;
	char nm[256];
	if (c->nb == c->capb) {
		int nc = c->capb ? 2 * c->capb : 32;
		rbody *p = realloc(c->b, sizeof *p * (size_t)nc);
		if (!p) return fail(c, n, MSK_ENOMEM, "out of memory");
		c->b = p; c->capb = nc;
	}
	b = &c->b[c->nb];
	memset(b, 0, sizeof *b);
	attr_name(n, nm, sizeof nm);
	if (!nm[0]) return fail(c, n, MSK_EPARSE, "<%s> without a name", tag(n));
	if (copy_name(c, n, b->name, nm)) return c->rc;
	if (rbody_find(c, b->name) >= 0) return fail(c, n, MSK_EPARSE, "body '%s' defined twice", b->name);
	b->node = n;
	b->jnode = jn;
	b->joint = -1;
	b->idx = -1;
	c->nb++;
	return 0;
}

static int add_rjoint(ctx *c, const rjoint *r)
{
	if (c->nj == c->capj) {
		int nc = c->capj ? 2 * c->capj : 32;
		rjoint *p = realloc(c->j, sizeof *p * (size_t)nc);
		if (!p) return fail(c, r->node, MSK_ENOMEM, "out of memory");
		c->j = p; c->capj = nc;
	}
	c->j[c->nj] = *r;
	return c->nj++;
}

static int body_props(ctx *c, xmlNode *n, msk_body *b)
{
	static const char *in2[6] = { "inertia_xx", "inertia_yy", "inertia_zz",
	                              "inertia_xy", "inertia_xz", "inertia_yz" };
	int i, rc;
	if ((rc = kid_num(c, n, "mass", &b->mass)) < 0) return rc;
	if ((rc = kid_nums(c, n, "mass_center", b->com, 3)) < 0) return rc;
	if (kid(n, "inertia")) {
		if ((rc = kid_nums(c, n, "inertia", b->inertia, 6)) < 0) return rc;
	} else {
		for (i = 0; i < 6; i++)
			if ((rc = kid_num(c, n, in2[i], &b->inertia[i])) < 0) return rc;
	}
	if (b->mass < 0) return fail(c, kid(n, "mass"), MSK_EPARSE, "body '%s': negative mass", b->name);
	return 0;
}

/* 2.x: the joint element inside <Body><Joint>. */
static xmlNode *nested_joint(xmlNode *body)
{
	xmlNode *j = kid(body, "Joint");
	return j ? first_el(j) : NULL;
}

static int read_bodies(ctx *c)
{
	xmlNode *bs = kid(c->model, "BodySet"), *g = kid(c->model, "Ground"), *n;
	int rc, i;
	c->ground = -1;
	if (g) {
		if ((rc = add_rbody(c, g, NULL))) return rc;
		c->ground = 0;
	}
	for (n = objects(bs); n; n = next_el(n)) {
		if (!tag_is(n, "Body")) { unmapped(c, tag(n)); continue; }
		if ((rc = add_rbody(c, n, nested_joint(n)))) return rc;
	}
	if (c->ground < 0) {
		/* 2.x: the body named ground, else the first one without a joint */
		c->ground = rbody_find(c, "ground");
		for (i = 0; i < c->nb && c->ground < 0; i++)
			if (!c->b[i].jnode) c->ground = i;
		if (c->ground < 0)
			return fail(c, bs ? bs : c->model, MSK_EPARSE, "model has no ground body");
	}
	return 0;
}

/* ---------------------------------------------------------------- joints */

static int frame_ref(ctx *c, xmlNode *jn, const char *prop, const char *owner,
                     int *body, double loc[3], double ori[3])
{
	char ref[256];
	double p[3], R[9];
	if (!kid_str(jn, prop, ref, sizeof ref) || !ref[0])
		return fail(c, jn, MSK_EPARSE, "joint '%s': no <%s>", owner, prop);
	if (resolve(c, ref, owner, body, p, R, ori, 0)) {
		if (c->rc) return c->rc;
		return fail(c, kid(jn, prop), MSK_EPARSE, "joint '%s': frame '%s' not found", owner, ref);
	}
	memcpy(loc, p, sizeof p);
	return 0;
}

static int read_joints(ctx *c)
{
	int i, rc;
	xmlNode *js = kid(c->model, "JointSet"), *n;
	/* 2.x: nested in the child body */
	for (i = 0; i < c->nb; i++) {
		rjoint r;
		char par[256];
		xmlNode *jn = c->b[i].jnode;
		if (!jn) continue;
		memset(&r, 0, sizeof r);
		r.node = jn;
		r.child = i;
		if (!kid_str(jn, "parent_body", par, sizeof par) || !par[0])
			return fail(c, jn, MSK_EPARSE, "joint of body '%s': no <parent_body>", c->b[i].name);
		r.parent = rbody_find(c, last_comp(par));
		if (r.parent < 0)
			return fail(c, kid(jn, "parent_body"), MSK_EPARSE,
			            "parent body '%s' of body '%s' not found", par, c->b[i].name);
		if ((rc = kid_nums(c, jn, "location_in_parent", r.pl, 3)) < 0) return rc;
		if ((rc = kid_nums(c, jn, "orientation_in_parent", r.po, 3)) < 0) return rc;
		if ((rc = kid_nums(c, jn, "location", r.cl, 3)) < 0) return rc;
		if ((rc = kid_nums(c, jn, "orientation", r.co, 3)) < 0) return rc;
		if ((rc = add_rjoint(c, &r)) < 0) return rc;
	}
	/* 4.x: the JointSet */
	for (n = objects(js); n; n = next_el(n)) {
		rjoint r;
		char nm[MSK_NAME];
		memset(&r, 0, sizeof r);
		r.node = n;
		attr_name(n, nm, sizeof nm);
		if ((rc = frame_ref(c, n, "socket_parent_frame", nm, &r.parent, r.pl, r.po))) return rc;
		if ((rc = frame_ref(c, n, "socket_child_frame", nm, &r.child, r.cl, r.co))) return rc;
		if (r.child == r.parent)
			return fail(c, n, MSK_EPARSE, "joint '%s' joins body '%s' to itself", nm, c->b[r.child].name);
		if ((rc = add_rjoint(c, &r)) < 0) return rc;
	}
	for (i = 0; i < c->nj; i++) {
		rbody *b = &c->b[c->j[i].child];
		char nm[MSK_NAME];
		attr_name(c->j[i].node, nm, sizeof nm);
		if (c->j[i].child == c->ground) {
			note(c, c->j[i].node, "joint '%s' has ground as its child: not mapped", nm);
			continue;
		}
		if (b->joint >= 0) {
			note(c, c->j[i].node, "joint '%s' closes a kinematic loop at body '%s': not mapped",
			     nm, b->name);
			continue;
		}
		b->joint = i;
	}
	return 0;
}

/* The axes used for the slots a joint type leaves free. */
static const double AX[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };

static void set_axis(msk_taxis *a, int dir, int coord)
{
	memcpy(a->axis, AX[dir], sizeof a->axis);
	a->coord = coord;
	if (coord >= 0) {
		double k[2] = { 1, 0 };
		msk_fn_set(&a->fn, MSK_FN_LINEAR, 2, NULL, k);
	}
}

/* Axis layout of the standard joint types: for each slot (r1 r2 r3 t1 t2 t3)
 * the axis direction and the index of the joint's coordinate (-1 none).
 * Coordinate orders follow OpenSim 4 (e.g. FreeJoint: rx ry rz tx ty tz). */
typedef struct jtype {
	const char *tag, *kind;
	int ncoord;
	int dir[6], coord[6];
	int trans[6];           /* coordinate k is translational */
} jtype;

static const jtype JT[] = {
	{ "WeldJoint", "weld", 0, { 0, 1, 2, 0, 1, 2 }, { -1, -1, -1, -1, -1, -1 }, { 0 } },
	{ "PinJoint", "pin", 1, { 2, 0, 1, 0, 1, 2 }, { 0, -1, -1, -1, -1, -1 }, { 0 } },
	{ "SliderJoint", "slider", 1, { 0, 1, 2, 0, 1, 2 }, { -1, -1, -1, 0, -1, -1 }, { 1 } },
	{ "UniversalJoint", "universal", 2, { 0, 1, 2, 0, 1, 2 }, { 0, 1, -1, -1, -1, -1 }, { 0, 0 } },
	{ "BallJoint", "ball", 3, { 0, 1, 2, 0, 1, 2 }, { 0, 1, 2, -1, -1, -1 }, { 0, 0, 0 } },
	{ "GimbalJoint", "gimbal", 3, { 0, 1, 2, 0, 1, 2 }, { 0, 1, 2, -1, -1, -1 }, { 0, 0, 0 } },
	{ "PlanarJoint", "planar", 3, { 2, 0, 1, 0, 1, 2 }, { 0, -1, -1, 1, 2, -1 }, { 0, 1, 1 } },
	{ "FreeJoint", "free", 6, { 0, 1, 2, 0, 1, 2 }, { 0, 1, 2, 3, 4, 5 }, { 0, 0, 0, 1, 1, 1 } },
	{ NULL, NULL, 0, { 0 }, { 0 }, { 0 } }
};

static void clear_joint(msk_joint *j)
{
	int k;
	for (k = 0; k < 6; k++) msk_fn_clear(&j->ax[k].fn);
}

static xmlNode *coord_list(xmlNode *jn)
{
	xmlNode *cs = kid(jn, "CoordinateSet");
	if (cs) return objects(cs);
	cs = kid(jn, "coordinates");
	return cs ? first_el(cs) : NULL;
}

/* Does coordinate `name` drive a rotation (1), only translations (0), nothing (-1)? */
static int drives_rotation(xmlNode *jn, const char *name)
{
	xmlNode *st = kid(jn, "SpatialTransform"), *ta;
	int r = -1, k = 0;
	for (ta = first_el(st); ta; ta = next_el(ta), k++) {
		char nm[32], cs[256], *tok, *sp;
		if (!tag_is(ta, "TransformAxis")) continue;
		attr_name(ta, nm, sizeof nm);
		kid_str(ta, "coordinates", cs, sizeof cs);
		for (tok = strtok_r(cs, " \t\r\n", &sp); tok; tok = strtok_r(NULL, " \t\r\n", &sp))
			if (!strcmp(tok, name)) {
				int rot = !strncmp(nm, "rotation", 8) || (!nm[0] && k < 3);
				if (rot) return 1;
				r = 0;
			}
	}
	return r;
}

static int read_coord(ctx *c, xmlNode *cn, xmlNode *jn, const jtype *jt, int k,
                      int joint, msk_coord *co)
{
	char nm[256], mt[64];
	double range[2] = { -10, 10 };  /* OpenSim's default range */
	int rc;
	memset(co, 0, sizeof *co);
	attr_name(cn, nm, sizeof nm);
	if (!nm[0]) return fail(c, cn, MSK_EPARSE, "coordinate without a name");
	if (copy_name(c, cn, co->name, nm)) return c->rc;
	co->joint = joint;
	co->indep = -1;
	co->couple.scale = 1;
	co->type = MSK_COORD_ROT;
	if (kid_str(cn, "motion_type", mt, sizeof mt) && !strcasecmp(mt, "translational"))
		co->type = MSK_COORD_TRANS;
	else if (mt[0] && !strcasecmp(mt, "rotational"))
		co->type = MSK_COORD_ROT;
	else if (jt)
		co->type = k < jt->ncoord && jt->trans[k] ? MSK_COORD_TRANS : MSK_COORD_ROT;
	else
		co->type = drives_rotation(jn, co->name) == 0 ? MSK_COORD_TRANS : MSK_COORD_ROT;
	if ((rc = kid_nums(c, cn, "range", range, 2)) < 0) return rc;
	co->lo = range[0];
	co->hi = range[1];
	if ((rc = kid_num(c, cn, "default_value", &co->def)) < 0) return rc;
	if ((rc = kid_bool(c, cn, "locked", &co->locked)) < 0) return rc;
	if ((rc = kid_bool(c, cn, "clamped", &co->clamped)) < 0) return rc;
	{
		int pres = 0;
		if ((rc = kid_bool(c, cn, "prescribed", &pres)) < 0) return rc;
		if (pres) note(c, cn, "coordinate '%s' is prescribed in time: not mapped", co->name);
	}
	return 0;
}

/* Give the transform axes a CustomJoint leaves out (constant 0 anyway) a
 * direction independent of the given ones, as OpenSim does. */
static void complete_axes(msk_joint *j, int seen[6])
{
	int g, s, k, i;
	for (g = 0; g < 6; g += 3)
		for (s = g; s < g + 3; s++) {
			double *a = j->ax[s].axis, *u[2], best = 2;
			int nk = 0;
			if (seen[s]) continue;
			for (k = g; k < g + 3; k++)
				if (k != s && seen[k]) u[nk++] = j->ax[k].axis;
			if (nk == 2) {
				a[0] = u[0][1] * u[1][2] - u[0][2] * u[1][1];
				a[1] = u[0][2] * u[1][0] - u[0][0] * u[1][2];
				a[2] = u[0][0] * u[1][1] - u[0][1] * u[1][0];
			} else if (nk == 1) {
				double d;
				for (i = 0; i < 3; i++)
					if (fabs(u[0][i]) < best) { best = fabs(u[0][i]); k = i; }
				memcpy(a, AX[k], sizeof AX[k]);
				d = a[0] * u[0][0] + a[1] * u[0][1] + a[2] * u[0][2];
				for (i = 0; i < 3; i++) a[i] -= d * u[0][i];
			} else {
				memcpy(a, AX[s - g], sizeof AX[0]);
			}
			{
				double l = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
				if (l > 1e-9) for (i = 0; i < 3; i++) a[i] /= l;
				else memcpy(a, AX[s - g], sizeof AX[0]);
			}
			seen[s] = 1;
		}
}

static int coord_local(const msk_coord *co, int n, const char *name)
{
	int i;
	for (i = 0; i < n; i++)
		if (!strcmp(co[i].name, name)) return i;
	return -1;
}

/* Build the msk joint for raw joint r (parent/child already placed). */
static int build_joint(ctx *c, const rjoint *r)
{
	msk_joint j;
	msk_coord co[MAXJC];
	xmlNode *jn = r->node, *cn;
	const jtype *jt = NULL;
	char nm[256];
	int nc = 0, k, rc = 0, ji = c->m->njoint, c0 = c->m->ncoord;
	const char *t = tag(jn);

	memset(&j, 0, sizeof j);
	for (k = 0; k < 6; k++) { msk_fn_clear(&j.ax[k].fn); j.ax[k].coord = -1; }
	attr_name(jn, nm, sizeof nm);
	if (!nm[0]) snprintf(nm, sizeof nm, "%s_%s", c->b[r->child].name, "joint");
	if (copy_name(c, jn, j.name, nm)) return c->rc;
	j.parent = c->b[r->parent].idx;
	j.child = c->b[r->child].idx;
	memcpy(j.p_loc, r->pl, sizeof j.p_loc);
	memcpy(j.p_ori, r->po, sizeof j.p_ori);
	memcpy(j.c_loc, r->cl, sizeof j.c_loc);
	memcpy(j.c_ori, r->co, sizeof j.c_ori);
	{
		int rev = 0;
		if ((rc = kid_bool(c, jn, "reverse", &rev)) < 0) goto out;
		rc = 0;
		if (rev) note(c, jn, "joint '%s' is reversed: read as parent to child", j.name);
	}
	if (strcmp(t, "CustomJoint")) {
		for (k = 0; JT[k].tag; k++)
			if (!strcmp(t, JT[k].tag)) jt = &JT[k];
		if (!jt) {
			note(c, jn, "joint '%s': %s not supported: mapped as a weld", j.name, t);
			jt = &JT[0];
		}
		scpy(j.kind, sizeof j.kind, jt->kind);
	} else {
		snprintf(j.kind, sizeof j.kind, "custom");
	}

	for (cn = coord_list(jn); cn; cn = next_el(cn)) {
		if (!tag_is(cn, "Coordinate")) continue;
		if (nc == MAXJC) { rc = fail(c, cn, MSK_EPARSE, "joint '%s': too many coordinates", j.name); goto out; }
		if ((rc = read_coord(c, cn, jn, jt, nc, ji, &co[nc]))) goto out;
		if (msk_model_coord(c->m, co[nc].name) >= 0 || coord_local(co, nc, co[nc].name) >= 0) {
			rc = fail(c, cn, MSK_EPARSE, "coordinate '%s' defined twice", co[nc].name);
			goto out;
		}
		nc++;
	}

	if (jt) {
		if (nc != jt->ncoord && jt->ncoord > 0)
			note(c, jn, "joint '%s' (%s) has %d coordinates, expected %d", j.name, t, nc, jt->ncoord);
		for (k = 0; k < 6; k++) {
			int q = jt->coord[k];
			set_axis(&j.ax[k], jt->dir[k], q >= 0 && q < nc ? c0 + q : -1);
		}
	} else {
		xmlNode *st = kid(jn, "SpatialTransform"), *ta;
		int slot = 0, seen[6] = { 0 };
		static const char *sn[6] = { "rotation1", "rotation2", "rotation3",
		                             "translation1", "translation2", "translation3" };
		for (k = 0; k < 6; k++) set_axis(&j.ax[k], k % 3, -1);
		if (!st) note(c, jn, "joint '%s' has no SpatialTransform: weld", j.name);
		for (ta = first_el(st); ta; ta = next_el(ta)) {
			char an[32], cs[256], what[160], *tok, *sp;
			int s = -1, found = 0, q = -1;
			double ax[3] = { 0, 0, 0 }, len;
			if (!tag_is(ta, "TransformAxis")) continue;
			attr_name(ta, an, sizeof an);
			for (k = 0; k < 6; k++)
				if (!strcmp(an, sn[k])) s = k;
			if (s < 0) s = slot;
			slot++;
			if (s > 5 || seen[s]) {
				rc = fail(c, ta, MSK_EPARSE, "joint '%s': transform axis '%s' out of place", j.name, an);
				goto out;
			}
			seen[s] = 1;
			if ((rc = kid_nums(c, ta, "axis", ax, 3)) < 0) goto out;
			len = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
			if (rc == 1 || len == 0) {
				rc = fail(c, ta, MSK_EPARSE, "joint '%s': transform axis '%s' has no direction", j.name, sn[s]);
				goto out;
			}
			rc = 0;
			for (k = 0; k < 3; k++) j.ax[s].axis[k] = ax[k] / len;
			kid_str(ta, "coordinates", cs, sizeof cs);
			tok = strtok_r(cs, " \t\r\n", &sp);
			if (tok) {
				q = coord_local(co, nc, tok);
				if (q < 0) {
					rc = fail(c, kid(ta, "coordinates"), MSK_EPARSE,
					          "joint '%s': coordinate '%s' of %s not found", j.name, tok, sn[s]);
					goto out;
				}
				if (strtok_r(NULL, " \t\r\n", &sp))
					note(c, ta, "joint '%s' %s: more than one coordinate, only '%s' used",
					     j.name, sn[s], tok);
			}
			snprintf(what, sizeof what, "%s %s", j.name, sn[s]);
			if ((rc = fn_of(c, ta, &j.ax[s].fn, what, &found))) goto out;
			if (!found && q >= 0) {
				double one[2] = { 1, 0 };
				msk_fn_set(&j.ax[s].fn, MSK_FN_LINEAR, 2, NULL, one);
				note(c, ta, "joint '%s' %s has no function: identity", j.name, sn[s]);
			}
			j.ax[s].coord = q >= 0 ? c0 + q : -1;
		}
		complete_axes(&j, seen);
	}

	if ((rc = msk_model_add_joint(c->m, &j)) < 0) { rc = fail(c, jn, rc, "out of memory"); goto out; }
	rc = 0;
	for (k = 0; k < nc; k++)
		if ((rc = msk_model_add_coord(c->m, &co[k])) < 0) { rc = fail(c, jn, rc, "out of memory"); goto out; }
	rc = 0;
out:
	clear_joint(&j);
	return rc;
}

/* Place the bodies parent first (file order otherwise) and build their joints. */
static int place(ctx *c)
{
	int placed = 1, progress = 1, i, rc;
	msk_body *g = &c->m->body[0];
	rbody *rg = &c->b[c->ground];
	rg->idx = 0;
	scpy(g->name, sizeof g->name, rg->name);
	if (tag_is(rg->node, "Body") && (rc = body_props(c, rg->node, g))) return rc;
	/* a body without a joint is welded to ground (and reported) */
	for (i = 0; i < c->nb; i++)
		if (i != c->ground && c->b[i].joint < 0) {
			rjoint r;
			xmlNode *fj = xmlNewNode(NULL, (const xmlChar *)"WeldJoint");
			int ri;
			if (!fj) return fail(c, c->b[i].node, MSK_ENOMEM, "out of memory");
			/* attach to the document so that xmlFreeDoc frees it */
			xmlAddChild(c->b[i].node, fj);
			memset(&r, 0, sizeof r);
			r.node = fj;
			r.parent = c->ground;
			r.child = i;
			if ((ri = add_rjoint(c, &r)) < 0) return ri;
			c->b[i].joint = ri;
			note(c, c->b[i].node, "body '%s' has no joint: welded to ground",
			     c->b[i].name);
		}
	while (progress && placed < c->nb) {
		progress = 0;
		for (i = 0; i < c->nb; i++) {
			rbody *b = &c->b[i];
			msk_body mb;
			if (b->idx >= 0 || c->b[c->j[b->joint].parent].idx < 0) continue;
			memset(&mb, 0, sizeof mb);
			scpy(mb.name, sizeof mb.name, b->name);
			mb.joint = -1;
			if ((rc = body_props(c, b->node, &mb))) return rc;
			if ((rc = msk_model_add_body(c->m, &mb)) < 0) return fail(c, b->node, rc, "out of memory");
			b->idx = rc;
			placed++;
			progress = 1;
		}
	}
	if (placed < c->nb) {
		for (i = 0; i < c->nb; i++)
			if (c->b[i].idx < 0)
				return fail(c, c->b[i].node, MSK_EPARSE,
				            "body '%s' is not connected to ground (joints form a loop)", c->b[i].name);
	}
	/* joints in body order: joint k has child body k + 1 */
	for (i = 1; i < c->m->nbody; i++) {
		int k;
		for (k = 0; k < c->nb; k++)
			if (c->b[k].idx == i) break;
		if ((rc = build_joint(c, &c->j[c->b[k].joint]))) return rc;
	}
	return 0;
}

/* ---------------------------------------------------------------- wraps */

static int read_quadrant(ctx *c, xmlNode *wn, msk_wrap *w)
{
	char q[32], *p = q;
	w->quad_axis = -1;
	w->quad_sign = 1;
	if (!kid_str(wn, "quadrant", q, sizeof q) || !q[0] || !strcasecmp(q, "all")) return 0;
	if (*p == '+' || *p == '-') { w->quad_sign = *p == '-' ? -1 : 1; p++; }
	if (p[0] && !p[1] && (tolower((unsigned char)*p) >= 'x' && tolower((unsigned char)*p) <= 'z')) {
		w->quad_axis = tolower((unsigned char)*p) - 'x';
		return 0;
	}
	note(c, kid(wn, "quadrant"), "wrap '%s': quadrant '%s' not understood: all", w->name, q);
	w->quad_sign = 1;
	return 0;
}

static int read_wrapset(ctx *c, xmlNode *holder, int body, const double fp[3], const double FR[9])
{
	xmlNode *n;
	int rc;
	for (n = objects(kid(holder, "WrapObjectSet")); n; n = next_el(n)) {
		msk_wrap w;
		char nm[256];
		double R[9], RR[9], t[3];
		const char *t0 = tag(n);
		memset(&w, 0, sizeof w);
		if (!strcmp(t0, "WrapSphere")) w.type = MSK_WRAP_SPHERE;
		else if (!strcmp(t0, "WrapCylinder")) w.type = MSK_WRAP_CYLINDER;
		else if (!strcmp(t0, "WrapEllipsoid")) w.type = MSK_WRAP_ELLIPSOID;
		else if (!strcmp(t0, "WrapTorus")) w.type = MSK_WRAP_TORUS;
		else { unmapped(c, t0); continue; }
		attr_name(n, nm, sizeof nm);
		if (!nm[0]) return fail(c, n, MSK_EPARSE, "%s without a name", t0);
		if (copy_name(c, n, w.name, nm)) return c->rc;
		if (msk_model_wrapobj(c->m, w.name) >= 0)
			return fail(c, n, MSK_EPARSE, "wrap object '%s' defined twice", w.name);
		w.body = body;
		w.active = 1;
		if ((rc = kid_nums(c, n, "translation", w.trans, 3)) < 0) return rc;
		if ((rc = kid_nums(c, n, "xyz_body_rotation", w.rot, 3)) < 0) return rc;
		if ((rc = kid_bool(c, n, "active", &w.active)) < 0) return rc;
		switch (w.type) {
		case MSK_WRAP_SPHERE:
			rc = kid_num(c, n, "radius", &w.dim[0]);
			break;
		case MSK_WRAP_CYLINDER:
			if ((rc = kid_num(c, n, "radius", &w.dim[0])) >= 0)
				rc = kid_num(c, n, "length", &w.dim[1]);
			break;
		case MSK_WRAP_ELLIPSOID:
			rc = kid_nums(c, n, "dimensions", w.dim, 3);
			break;
		default:
			if ((rc = kid_num(c, n, "inner_radius", &w.dim[0])) >= 0)
				rc = kid_num(c, n, "outer_radius", &w.dim[1]);
		}
		if (rc < 0) return rc;
		if (rc == 1 || w.dim[0] <= 0 || (w.type == MSK_WRAP_ELLIPSOID && (w.dim[1] <= 0 || w.dim[2] <= 0)))
			return fail(c, n, MSK_EPARSE, "wrap '%s': missing or non-positive size", w.name);
		if ((rc = read_quadrant(c, n, &w))) return rc;
		/* into the body frame when the holder is an offset frame */
		mat_vec(FR, w.trans, t);
		for (rc = 0; rc < 3; rc++) w.trans[rc] = fp[rc] + t[rc];
		rot_xyz(w.rot, R);
		mat_mul(FR, R, RR);
		if (!is_identity(FR)) xyz_of(RR, w.rot);
		if ((rc = msk_model_add_wrap(c->m, &w)) < 0) return fail(c, n, rc, "out of memory");
	}
	return 0;
}

static int read_wraps(ctx *c)
{
	int i, rc;
	double z[3] = { 0, 0, 0 }, I[9];
	ident(I);
	for (i = 0; i < c->nb; i++)
		if ((rc = read_wrapset(c, c->b[i].node, c->b[i].idx, z, I))) return rc;
	for (i = 0; i < c->nf; i++) {
		int b;
		double p[3], R[9];
		if (!kid(c->f[i].node, "WrapObjectSet") || !objects(kid(c->f[i].node, "WrapObjectSet")))
			continue;
		if (resolve(c, c->f[i].name, c->f[i].owner, &b, p, R, NULL, 0))
			return fail(c, c->f[i].node, MSK_EPARSE, "frame '%s': parent not found", c->f[i].name);
		if ((rc = read_wrapset(c, c->f[i].node, c->b[b].idx, p, R))) return rc;
	}
	return 0;
}

/* ---------------------------------------------------------------- constraints */

static int coord_ref(ctx *c, xmlNode *n, const char *ref, const char *what)
{
	int q = msk_model_coord(c->m, last_comp(ref));
	if (q < 0) return fail(c, n, MSK_EPARSE, "coordinate '%s' of %s not found", ref, what);
	return q;
}

static int read_constraints(ctx *c)
{
	xmlNode *n;
	int rc;
	for (n = objects(kid(c->model, "ConstraintSet")); n; n = next_el(n)) {
		char nm[MSK_NAME], ind[256], dep[256], what[128], *tok, *sp;
		int qi, qd, on = 1, off = 0;
		double s = 1;
		msk_fn f;
		msk_coord *cd;
		if (!tag_is(n, "CoordinateCouplerConstraint")) { unmapped(c, tag(n)); continue; }
		attr_name(n, nm, sizeof nm);
		snprintf(what, sizeof what, "constraint '%s'", nm);
		if ((rc = kid_bool(c, n, "isDisabled", &off)) < 0) return rc;
		if ((rc = kid_bool(c, n, "isEnforced", &on)) < 0) return rc;
		if (off || !on) { note(c, n, "%s is disabled: not mapped", what); continue; }
		kid_str(n, "independent_coordinate_names", ind, sizeof ind);
		kid_str(n, "dependent_coordinate_name", dep, sizeof dep);
		tok = strtok_r(ind, " \t\r\n", &sp);
		if (!tok || !dep[0]) return fail(c, n, MSK_EPARSE, "%s: missing coordinate names", what);
		if (strtok_r(NULL, " \t\r\n", &sp)) {
			note(c, n, "%s couples more than one independent coordinate: not mapped", what);
			continue;
		}
		if ((qi = coord_ref(c, kid(n, "independent_coordinate_names"), tok, what)) < 0) return qi;
		if ((qd = coord_ref(c, kid(n, "dependent_coordinate_name"), dep, what)) < 0) return qd;
		if (qi == qd) return fail(c, n, MSK_EPARSE, "%s couples '%s' to itself", what, dep);
		if ((rc = kid_num(c, n, "scale_factor", &s)) < 0) return rc;
		memset(&f, 0, sizeof f);
		msk_fn_clear(&f);
		if ((rc = fn_of(c, kid(n, "coupled_coordinates_function"), &f, what, NULL))) {
			msk_fn_clear(&f);
			return rc;
		}
		f.scale *= s;
		cd = &c->m->coord[qd];
		if (cd->indep >= 0)
			note(c, n, "%s: '%s' was already coupled; the later coupler is used", what, cd->name);
		msk_fn_clear(&cd->couple);
		cd->couple = f;     /* takes the arrays */
		cd->indep = qi;
		if (c->m->coord[qi].indep >= 0 && qi > qd)
			note(c, n, "%s: '%s' follows a coupled coordinate defined after it", what, cd->name);
		c->rep->nconstraint++;
	}
	return 0;
}

/* ---------------------------------------------------------------- paths */

static int point_frame(ctx *c, xmlNode *pn, const char *who, int *body, double p[3], double R[9])
{
	char ref[256];
	int b;
	xmlNode *bn = kid(pn, "socket_parent_frame");
	if (!bn) bn = kid(pn, "body");
	if (!bn) bn = kid(pn, "parent_frame");
	if (bn) {
		char *s = text(bn);
		scpy(ref, sizeof ref, s ? s : "");
		free(s);
	} else {
		ref[0] = 0;
	}
	if (!ref[0]) return fail(c, pn, MSK_EPARSE, "path point of '%s' has no body", who);
	if (resolve(c, ref, NULL, &b, p, R, NULL, 0)) {
		if (c->rc) return c->rc;
		return fail(c, bn, MSK_EPARSE, "body '%s' of path point of '%s' not found", ref, who);
	}
	*body = c->b[b].idx;
	return 0;
}

static int read_point(ctx *c, xmlNode *pn, const char *who, int *added)
{
	msk_ppoint pt;
	double p[3], R[9], v[3];
	const char *t = tag(pn);
	int rc, k, moving;
	*added = 0;
	memset(&pt, 0, sizeof pt);
	for (k = 0; k < 3; k++) { msk_fn_clear(&pt.mfn[k]); pt.mcoord[k] = -1; }
	pt.coord = -1;
	if (!strcmp(t, "PathPoint") || !strcmp(t, "MusclePoint")) pt.type = MSK_PT_FIXED;
	else if (!strcmp(t, "ConditionalPathPoint") || !strcmp(t, "MuscleViaPoint")) pt.type = MSK_PT_COND;
	else if (!strcmp(t, "MovingPathPoint") || !strcmp(t, "MovingMusclePoint")) pt.type = MSK_PT_MOVING;
	else {
		note(c, pn, "path point %s of '%s' not supported: left out", t, who);
		unmapped(c, t);
		return 0;
	}
	moving = pt.type == MSK_PT_MOVING;
	if ((rc = point_frame(c, pn, who, &pt.body, p, R))) goto out;
	if ((rc = kid_nums(c, pn, "location", pt.loc, 3)) < 0) goto out;
	if (rc == 1 && !moving) { rc = fail(c, pn, MSK_EPARSE, "path point of '%s' has no location", who); goto out; }
	rc = 0;
	if (pt.type == MSK_PT_COND) {
		char ref[256];
		double range[2];
		if (!kid_str(pn, "socket_coordinate", ref, sizeof ref)) kid_str(pn, "coordinate", ref, sizeof ref);
		if (!ref[0]) { rc = fail(c, pn, MSK_EPARSE, "conditional path point of '%s' has no coordinate", who); goto out; }
		if ((pt.coord = coord_ref(c, pn, ref, "a conditional path point")) < 0) { rc = pt.coord; goto out; }
		if ((rc = kid_nums(c, pn, "range", range, 2))) {
			if (rc == 1) rc = fail(c, pn, MSK_EPARSE, "conditional path point of '%s' has no range", who);
			goto out;
		}
		pt.lo = range[0];
		pt.hi = range[1];
	}
	if (moving) {
		static const char *loc[3] = { "x_location", "y_location", "z_location" };
		static const char *cs4[3] = { "socket_x_coordinate", "socket_y_coordinate", "socket_z_coordinate" };
		static const char *cs2[3] = { "x_coordinate", "y_coordinate", "z_coordinate" };
		for (k = 0; k < 3; k++) {
			char ref[256], what[160];
			int found = 0;
			xmlNode *ln = kid(pn, loc[k]);
			snprintf(what, sizeof what, "%s of a path point of '%s'", loc[k], who);
			if (!kid_str(pn, cs4[k], ref, sizeof ref)) kid_str(pn, cs2[k], ref, sizeof ref);
			if (ln && (rc = fn_of(c, ln, &pt.mfn[k], what, &found))) goto out;
			if (!found) { /* fixed along this axis */
				if ((rc = set_const(c, pn, &pt.mfn[k], pt.loc[k]))) goto out;
				continue;
			}
			if (ref[0]) {
				if ((pt.mcoord[k] = coord_ref(c, pn, ref, what)) < 0) { rc = pt.mcoord[k]; goto out; }
			} else {
				pt.loc[k] = msk_fn_eval(&pt.mfn[k], 0, NULL, NULL);
			}
		}
		if (!is_identity(R))
			note(c, pn, "moving path point of '%s' in a rotated frame: rotation left out", who);
		for (k = 0; k < 3; k++) {
			fn_shift(&pt.mfn[k], p[k]);
			pt.loc[k] = msk_fn_eval(&pt.mfn[k],
			    pt.mcoord[k] >= 0 ? c->m->coord[pt.mcoord[k]].def : 0, NULL, NULL);
		}
	} else {
		mat_vec(R, pt.loc, v);
		for (k = 0; k < 3; k++) pt.loc[k] = p[k] + v[k];
	}
	if ((rc = msk_model_add_point(c->m, &pt)) < 0) { rc = fail(c, pn, rc, "out of memory"); goto out; }
	rc = 0;
	*added = 1;
out:
	for (k = 0; k < 3; k++) msk_fn_clear(&pt.mfn[k]);
	return rc;
}

static xmlNode *geometry_path(xmlNode *force)
{
	xmlNode *g = kid(force, "GeometryPath"), *p;
	if (g) return g;
	p = kid(force, "path");
	return p ? (tag_is(first_el(p), "GeometryPath") ? first_el(p) : p) : NULL;
}

static int read_path(ctx *c, xmlNode *force, const char *who, int *p0, int *np, int *w0, int *nw)
{
	xmlNode *gp = geometry_path(force), *n;
	int rc, added;
	*p0 = c->m->npt; *np = 0;
	*w0 = c->m->npw; *nw = 0;
	if (!gp) { note(c, force, "'%s' has no GeometryPath", who); return 0; }
	for (n = objects(kid(gp, "PathPointSet")); n; n = next_el(n)) {
		if ((rc = read_point(c, n, who, &added))) return rc;
		*np += added;
	}
	if (*np < 2) note(c, force, "path of '%s' has %d point%s", who, *np, *np == 1 ? "" : "s");
	for (n = objects(kid(gp, "PathWrapSet")); n; n = next_el(n)) {
		msk_pathwrap pw;
		char wo[256], me[64];
		double rg[2] = { -1, -1 };
		if (!tag_is(n, "PathWrap")) { unmapped(c, tag(n)); continue; }
		memset(&pw, 0, sizeof pw);
		kid_str(n, "wrap_object", wo, sizeof wo);
		if ((pw.wrap = msk_model_wrapobj(c->m, last_comp(wo))) < 0)
			return fail(c, kid(n, "wrap_object") ? kid(n, "wrap_object") : n, MSK_EPARSE,
			            "wrap object '%s' of '%s' not found", wo, who);
		kid_str(n, "method", me, sizeof me);
		if (!me[0] || !strcasecmp(me, "hybrid")) pw.method = 0;
		else if (!strcasecmp(me, "midpoint")) pw.method = 1;
		else if (!strcasecmp(me, "axial")) pw.method = 2;
		else {
			note(c, kid(n, "method"), "wrap method '%s' of '%s' not understood: hybrid", me, who);
			pw.method = 0;
		}
		if ((rc = kid_nums(c, n, "range", rg, 2)) < 0) return rc;
		pw.range[0] = (int)rg[0];
		pw.range[1] = (int)rg[1];
		{
			double all = 0;
			if ((rc = msk_attr(c, n, "all_segments", &all)) < 0) return rc;
			pw.allseg = all != 0;
		}
		if ((rc = msk_model_add_pathwrap(c->m, &pw)) < 0) return fail(c, n, rc, "out of memory");
		(*nw)++;
	}
	return 0;
}

/* ---------------------------------------------------------------- forces */

static void side_base(const char *name, char *base, char *side)
{
	size_t l = strlen(name);
	snprintf(base, MSK_NAME, "%s", name);
	*side = 0;
	if (l > 2 && name[l - 2] == '_' && (name[l - 1] == 'r' || name[l - 1] == 'l')) {
		*side = name[l - 1];
		base[l - 2] = 0;
	}
}

static int is_muscle_tag(const char *t)
{
	size_t l = strlen(t);
	return (l >= 6 && !strcmp(t + l - 6, "Muscle")) ||
	       (l >= 17 && !strcmp(t + l - 17, "Muscle_Deprecated"));
}

/* The parts of a muscle element the import does not carry into the model
 * (its own force curves and the parameters of its class's force law: the
 * model's muscles use msk's Hill law), counted by class and element, e.g.
 * "Schutte1993Muscle/tendon_force_length_curve". */
static void muscle_unmapped(ctx *c, xmlNode *n, const char *const *also)
{
	static const char *used[] = { "max_isometric_force", "optimal_fiber_length",
		"tendon_slack_length", "pennation_angle", "pennation_angle_at_optimal", "Vmax",
		"max_contraction_velocity", "activation_time_constant", "deactivation_time_constant",
		"minimum_activation", "damping", "fiber_damping", "time_scale", "activation1",
		"activation2", "GeometryPath", "path", "geometry_path", "appliesForce", "isDisabled",
		"min_control", "max_control", "optimal_force", "default_activation", NULL };
	xmlNode *k;
	char what[MSK_NAME];
	int i, known;
	for (k = first_el(n); k; k = next_el(k)) {
		for (known = 0, i = 0; used[i]; i++)
			if (tag_is(k, used[i])) known = 1;
		for (i = 0; also && also[i]; i++)
			if (tag_is(k, also[i])) known = 1;
		if (known) continue;
		snprintf(what, sizeof what, "%s/%s", tag(n), tag(k));
		unmapped(c, what);
	}
}

/* The muscle class's own curves (msk_mcurves, lib/muscle.c) into cv; *used
 * receives the element names so mapped (NULL-terminated).  A class msk
 * does not know keeps family 0 (the paper's law).  A curve msk cannot hold
 * (a Schutte spline with more than MSK_CURVE_MAXPT knots, or missing) is
 * reported and the muscle keeps the paper's law. */
static int read_curves(ctx *c, xmlNode *n, const char *who, msk_mcurves *cv, const char *const **used)
{
	static const char *thelen[] = { "KshapeActive", "KshapePassive", "FmaxMuscleStrain",
		"FmaxTendonStrain", "Af", "Flen", "Vmax0", NULL };
	static const char *schutte[] = { "active_force_length_curve", "passive_force_length_curve",
		"tendon_force_length_curve", "force_velocity_curve", NULL };
	static const char *millard[] = { "ActiveForceLengthCurve", "ForceVelocityCurve",
		"FiberForceLengthCurve", "TendonForceLengthCurve", "ignore_tendon_compliance", NULL };
	static const char *degroote[] = { "passive_fiber_strain_at_one_norm_force",
		"tendon_strain_at_one_norm_force", "active_force_width_scale", NULL };
	const char *t = tag(n);
	int fam, i, rc, np;
	char msg[300];
	*used = NULL;
	if (!strncmp(t, "Thelen2003Muscle", 16)) fam = MSK_CURVES_THELEN, *used = thelen;
	else if (!strncmp(t, "Schutte1993Muscle", 17)) fam = MSK_CURVES_SCHUTTE, *used = schutte;
	else if (!strncmp(t, "Millard2012", 11)) fam = MSK_CURVES_MILLARD, *used = millard;
	else if (!strcmp(t, "DeGrooteFregly2016Muscle")) fam = MSK_CURVES_DEGROOTE, *used = degroote;
	else return 0;
	msk_mtu_curves_init(cv, fam);
	np = msk_mtu_curves_npar(fam);
	for (i = 0; i < np; i++) {
		const char *el, *nm = msk_mtu_curves_par(fam, i, &el, NULL);
		xmlNode *h = el ? kid(n, el) : n;
		if (h && (rc = kid_num(c, h, nm, &cv->par[i])) < 0) return rc;
	}
	if (fam == MSK_CURVES_SCHUTTE) {
		msk_curve *k[4] = { &cv->fl, &cv->fpe, &cv->ft, &cv->fv };
		for (i = 0; i < 4; i++) {
			msk_fn f;
			int found, j;
			xmlNode *e = kid(n, schutte[i]);
			memset(&f, 0, sizeof f);
			if ((rc = fn_of(c, e, &f, who, &found))) { msk_fn_clear(&f); return rc; }
			if (!found) {
				msk_fn_clear(&f);
				if (i == 3) continue;  /* no force-velocity curve: the paper's */
				note(c, n, "%s '%s' has no %s: its curves are not imported (msk's Hill law)", t, who, schutte[i]);
				memset(cv, 0, sizeof *cv);
				*used = NULL;
				return 0;
			}
			if (!f.x || f.n < 2 || f.n > MSK_CURVE_MAXPT || f.scale != 1.0) {
				note(c, e, "%s of '%s': %d knots (msk holds 2 to %d knots of an unscaled spline): its curves are not imported (msk's Hill law)",
				     schutte[i], who, f.n, MSK_CURVE_MAXPT);
				msk_fn_clear(&f);
				memset(cv, 0, sizeof *cv);
				*used = NULL;
				return 0;
			}
			k[i]->n = f.n;
			for (j = 0; j < f.n; j++) { k[i]->x[j] = f.x[j]; k[i]->y[j] = f.y[j]; }
			msk_fn_clear(&f);
		}
	}
	if (msk_mtu_curves_check(cv, msg, sizeof msg))
		return fail(c, n, MSK_EPARSE, "muscle '%s': %s", who, msg);
	if ((rc = msk_mtu_curves_prepare(cv)))
		return fail(c, n, rc, "muscle '%s': curves: %s", who, msk_strerror(rc));
	return 0;
}

static int read_muscle(ctx *c, xmlNode *n)
{
	msk_muscle mu;
	char nm[256];
	double a1 = -1, a2 = -1, ts = -1;
	const char *const *also = NULL;
	int rc;
	memset(&mu, 0, sizeof mu);
	msk_muscle_defaults(&mu);
	attr_name(n, nm, sizeof nm);
	if (!nm[0]) return fail(c, n, MSK_EPARSE, "%s without a name", tag(n));
	if (copy_name(c, n, mu.name, nm)) return c->rc;
	if (msk_model_muscle(c->m, mu.name) >= 0) return fail(c, n, MSK_EPARSE, "muscle '%s' defined twice", mu.name);
	side_base(mu.name, mu.base, &mu.side);
	if ((rc = kid_num(c, n, "max_isometric_force", &mu.f0)) < 0) return rc;
	if ((rc = kid_num(c, n, "optimal_fiber_length", &mu.lopt)) < 0) return rc;
	if ((rc = kid_num(c, n, "tendon_slack_length", &mu.lts)) < 0) return rc;
	if ((rc = kid_num(c, n, "pennation_angle", &mu.alpha0)) < 0) return rc;
	if ((rc = kid_num(c, n, "pennation_angle_at_optimal", &mu.alpha0)) < 0) return rc;
	if ((rc = kid_num(c, n, "Vmax", &mu.vmax)) < 0) return rc;
	if ((rc = kid_num(c, n, "max_contraction_velocity", &mu.vmax)) < 0) return rc;
	if ((rc = kid_num(c, n, "activation_time_constant", &mu.tau_act)) < 0) return rc;
	if ((rc = kid_num(c, n, "deactivation_time_constant", &mu.tau_deact)) < 0) return rc;
	if ((rc = kid_num(c, n, "minimum_activation", &mu.amin)) < 0) return rc;
	if ((rc = kid_num(c, n, "damping", &mu.damping)) < 0) return rc;
	if ((rc = kid_num(c, n, "fiber_damping", &mu.damping)) < 0) return rc;
	/* Schutte 1993: da/dt = (u - a)(a1 u + a2) / time_scale */
	if ((rc = kid_num(c, n, "time_scale", &ts)) < 0) return rc;
	if ((rc = kid_num(c, n, "activation1", &a1)) < 0) return rc;
	if ((rc = kid_num(c, n, "activation2", &a2)) < 0) return rc;
	if (ts > 0 && a1 >= 0 && a2 > 0) {
		mu.tau_act = ts / (a1 + a2);
		mu.tau_deact = ts / a2;
	}
	if (!(mu.f0 >= 0) || !(mu.lopt >= 0) || !(mu.lts >= 0))
		return fail(c, n, MSK_EPARSE, "muscle '%s': negative force or length", mu.name);
	if (!strcmp(mu.base, "patlig") || mu.f0 <= 1) mu.placeholder = 1;
	if ((rc = read_curves(c, n, mu.name, &mu.cv, &also))) return rc;
	/* Schutte 1993: velocities in optimal fibre lengths per time_scale */
	if (mu.cv.family == MSK_CURVES_SCHUTTE && ts > 0) mu.vmax = 1.0 / ts;
	/* OpenSim 2.x Thelen2003Muscle: its activation-scaled Vmax (lib/muscle.c, th2) */
	if (mu.cv.family == MSK_CURVES_THELEN && (rc = kid_num(c, n, "Vmax0", &mu.vmax0)) < 0) return rc;
	if (mu.cv.family == MSK_CURVES_THELEN && !(mu.vmax0 >= 0 && mu.vmax0 <= mu.vmax))
		return fail(c, kid(n, "Vmax0"), MSK_EPARSE, "muscle '%s': Vmax0 %g must be in [0, Vmax = %g]", mu.name, mu.vmax0, mu.vmax);
	/* Millard2012EquilibriumMuscle: a rigid tendon when the file says so */
	if (mu.cv.family == MSK_CURVES_MILLARD && (rc = kid_bool(c, n, "ignore_tendon_compliance", &mu.rigid_tendon)) < 0) return rc;
	{
		/* msk's values (attributes of msk's exporter) */
		double v;
		if ((rc = msk_attr(c, n, "damping", &mu.damping)) < 0) return rc;
		if ((rc = msk_attr(c, n, "slow_frac", &mu.slow_frac)) < 0) return rc;
		if ((rc = msk_attr(c, n, "u_rec", &mu.u_rec)) < 0) return rc;
		if ((rc = msk_attr(c, n, "lmt_max", &mu.lmt_max)) < 0) return rc;
		if ((rc = msk_attr(c, n, "mass", &mu.mass)) < 0) return rc;
		if ((rc = msk_attr(c, n, "pcsa", &mu.pcsa)) < 0) return rc;
		/* msk's time constants and activation floor (the Schutte and
		 * DeGroote classes carry them otherwise or not at all) */
		if ((rc = msk_attr(c, n, "tau_act", &mu.tau_act)) < 0) return rc;
		if ((rc = msk_attr(c, n, "tau_deact", &mu.tau_deact)) < 0) return rc;
		if ((rc = msk_attr(c, n, "amin", &mu.amin)) < 0) return rc;
		/* msk's own law written as its nearest class (msk's exporter) */
		if ((rc = msk_attr(c, n, "paper_law", &v)) < 0) return rc;
		if (!rc && v != 0) msk_mtu_curves_init(&mu.cv, MSK_CURVES_PAPER);
		if ((rc = msk_attr(c, n, "recruit", &v)) < 0) return rc;
		if (!rc) mu.recruit = v != 0 ? MSK_RECRUIT_FES : MSK_RECRUIT_NATURAL;
		if ((rc = msk_attr(c, n, "placeholder", &v)) < 0) return rc;
		if (!rc) mu.placeholder = v != 0;
		if ((rc = msk_attr(c, n, "vmax0", &mu.vmax0)) < 0) return rc;
		if ((rc = msk_attr(c, n, "rigid_tendon", &v)) < 0) return rc;
		if (!rc) mu.rigid_tendon = v != 0;
		if (!(mu.vmax0 >= 0 && mu.vmax0 <= mu.vmax))
			return fail(c, n, MSK_EPARSE, "muscle '%s': msk:vmax0 %g must be in [0, Vmax = %g]", mu.name, mu.vmax0, mu.vmax);
	}
	if ((rc = read_path(c, n, mu.name, &mu.p0, &mu.np, &mu.w0, &mu.nw))) return rc;
	if ((rc = msk_model_add_muscle(c->m, &mu)) < 0) return fail(c, n, rc, "out of memory");
	muscle_unmapped(c, n, also);
	return 0;
}

static int read_ligament(ctx *c, xmlNode *n)
{
	msk_ligament l;
	char nm[256];
	int rc;
	memset(&l, 0, sizeof l);
	attr_name(n, nm, sizeof nm);
	if (!nm[0]) return fail(c, n, MSK_EPARSE, "%s without a name", tag(n));
	if (copy_name(c, n, l.name, nm)) return c->rc;
	if (msk_model_ligament(c->m, l.name) >= 0) return fail(c, n, MSK_EPARSE, "ligament '%s' defined twice", l.name);
	side_base(l.name, l.base, &l.side);
	l.el = 0.03;
	if (tag_is(n, "Blankevoort1991Ligament")) {
		double et = 0.06;
		l.k = 1;
		l.damping = 0.003;  /* OpenSim's defaults */
		if ((rc = kid_num(c, n, "linear_stiffness", &l.k)) < 0) return rc;
		if ((rc = kid_num(c, n, "slack_length", &l.l0)) < 0) return rc;
		if ((rc = kid_num(c, n, "transition_strain", &et)) < 0) return rc;
		if ((rc = kid_num(c, n, "damping_coefficient", &l.damping)) < 0) return rc;
		l.el = et / 2;
		/* OpenSim's damping force is damping_coefficient x strain rate
		 * (Blankevoort1991Ligament::calcDampingForce), msk's damping x
		 * lengthening speed: N s per unit strain -> N s/m */
		if (l.l0 > 0) l.damping /= l.l0;
	} else {
		/* OpenSim Ligament: F = pcsa_force * curve(l / resting_length); k is
		 * the slope of the curve at its last knot times pcsa_force. */
		double pcsa = 0, slope = 1;
		msk_fn f;
		int found = 0;
		if ((rc = kid_num(c, n, "resting_length", &l.l0)) < 0) return rc;
		if ((rc = kid_num(c, n, "pcsa_force", &pcsa)) < 0) return rc;
		memset(&f, 0, sizeof f);
		msk_fn_clear(&f);
		if ((rc = fn_of(c, kid(n, "force_length_curve"), &f, l.name, &found))) { msk_fn_clear(&f); return rc; }
		if (found) {
			double xe = f.x && f.n ? f.x[f.n - 1] : 1;
			msk_fn_eval(&f, xe, &slope, NULL);
		}
		msk_fn_clear(&f);
		l.k = pcsa * slope;
		note(c, n, "Ligament '%s': force-length curve replaced by Blankevoort's with k = %.6g N",
		     l.name, l.k);
	}
	if (!(l.l0 > 0)) return fail(c, n, MSK_EPARSE, "ligament '%s': slack length must be positive", l.name);
	l.er = 0;
	l.lr = l.l0 * (1 + l.er);
	/* msk's reference length and strain, damping (msk's exporter) */
	if ((rc = msk_attr(c, n, "lr", &l.lr)) < 0 || (rc = msk_attr(c, n, "er", &l.er)) < 0 ||
	    (rc = msk_attr(c, n, "damping", &l.damping)) < 0)
		return rc;
	if ((rc = read_path(c, n, l.name, &l.p0, &l.np, &l.w0, &l.nw))) return rc;
	if ((rc = msk_model_add_ligament(c->m, &l)) < 0) return fail(c, n, rc, "out of memory");
	return 0;
}

static int read_groups(ctx *c, xmlNode *fs)
{
	xmlNode *g;
	int *idx = NULL, cap = 0, rc = 0;
	for (g = first_el(kid(fs, "groups")); g; g = next_el(g)) {
		char nm[256], *s, *tok, *sp;
		int n = 0, other = 0;
		if (!tag_is(g, "ObjectGroup")) { unmapped(c, tag(g)); continue; }
		attr_name(g, nm, sizeof nm);
		s = text(kid(g, "members"));
		if (!s) { rc = fail(c, g, MSK_ENOMEM, "out of memory"); break; }
		for (tok = strtok_r(s, " \t\r\n", &sp); tok; tok = strtok_r(NULL, " \t\r\n", &sp)) {
			int q = msk_model_muscle(c->m, tok);
			if (q < 0) { other++; continue; }
			if (n == cap) {
				int *p = realloc(idx, sizeof *p * (size_t)(cap = cap ? 2 * cap : 64));
				if (!p) { free(s); free(idx); return fail(c, g, MSK_ENOMEM, "out of memory"); }
				idx = p;
			}
			idx[n++] = q;
		}
		free(s);
		if (other)
			note(c, g, "group '%s': %d member%s not muscles, left out", nm, other, other == 1 ? " is" : "s are");
		if (!n) { note(c, g, "group '%s' has no muscles: not mapped", nm); continue; }
		if (msk_model_group(c->m, nm) >= 0) { note(c, g, "group '%s' defined twice: second left out", nm); continue; }
		if ((rc = msk_model_add_group(c->m, nm, n, idx)) < 0) { rc = fail(c, g, rc, "out of memory"); break; }
		rc = 0;
	}
	free(idx);
	return rc;
}

/* A SmoothSphereHalfSpaceForce between a ContactSphere and a
 * ContactHalfSpace of the ContactGeometrySet: a contact sphere of the model
 * (msk_csphere) against msk's level floor (lib/contact.c). */
static xmlNode *contact_geom(ctx *c, const char *ref)
{
	xmlNode *g;
	for (g = objects(kid(c->model, "ContactGeometrySet")); g; g = next_el(g)) {
		char nm[256];
		attr_name(g, nm, sizeof nm);
		if (!strcmp(nm, last_comp(ref))) return g;
	}
	return NULL;
}

static int read_contact(ctx *c, xmlNode *n)
{
	msk_csphere sp;
	char nm[256], sref[256], href[256], fr[256];
	xmlNode *gs, *gh;
	double p[3], R[9], v[3], ho[3] = { 0, 0, 0 }, hl[3] = { 0, 0, 0 };
	int b, rc, k, off = 0;
	msk_err e2;
	memset(&sp, 0, sizeof sp);
	attr_name(n, nm, sizeof nm);
	kid_str(n, "socket_sphere", sref, sizeof sref);
	kid_str(n, "socket_half_space", href, sizeof href);
	gs = contact_geom(c, sref);
	gh = contact_geom(c, href);
	if (!gs || !gh || !tag_is(gs, "ContactSphere") || !tag_is(gh, "ContactHalfSpace")) {
		note(c, n, "SmoothSphereHalfSpaceForce '%s': needs a ContactSphere and a ContactHalfSpace of the "
		     "ContactGeometrySet: not mapped", nm);
		unmapped(c, tag(n));
		return 0;
	}
	if ((rc = kid_bool(c, n, "appliesForce", &k)) < 0) return rc;
	if (rc == 0 && !k) { note(c, n, "SmoothSphereHalfSpaceForce '%s' is off: not mapped", nm); return 0; }
	if (kid_bool(c, n, "isDisabled", &off) < 0) return c->rc;
	if (off) { note(c, n, "SmoothSphereHalfSpaceForce '%s' is off: not mapped", nm); return 0; }
	attr_name(gs, nm, sizeof nm);
	if (copy_name(c, gs, sp.name, nm)) return c->rc;
	for (k = 0; k < c->m->nsphere; k++)
		if (!strcmp(c->m->sphere[k].name, sp.name)) {
			note(c, n, "contact sphere '%s' has a second force: left out", sp.name);
			return 0;
		}
	if (!kid_str(gs, "socket_frame", fr, sizeof fr)) kid_str(gs, "body_name", fr, sizeof fr);
	if (!fr[0] || resolve(c, fr, NULL, &b, p, R, NULL, 0)) {
		if (c->rc) return c->rc;
		return fail(c, gs, MSK_EPARSE, "contact sphere '%s': frame '%s' not found", sp.name, fr);
	}
	sp.body = c->b[b].idx;
	if (sp.body <= 0) return fail(c, gs, MSK_EPARSE, "contact sphere '%s' is on ground", sp.name);
	if ((rc = kid_nums(c, gs, "location", sp.loc, 3)) < 0) return rc;
	if ((rc = kid_num(c, gs, "radius", &sp.r)) < 0) return rc;
	if (rc == 1 || !(sp.r > 0)) return fail(c, gs, MSK_EPARSE, "contact sphere '%s': missing or non-positive radius", sp.name);
	mat_vec(R, sp.loc, v);
	for (k = 0; k < 3; k++) sp.loc[k] = p[k] + v[k];
	/* the half space: msk's floor is y = 0 with its normal up, OpenSim's
	 * x > 0 turned -90 deg about z on ground */
	kid_str(gh, "socket_frame", fr, sizeof fr);
	if (kid_nums(c, gh, "location", hl, 3) < 0 || kid_nums(c, gh, "orientation", ho, 3) < 0) return c->rc;
	{
		double Rh[9], nx[3] = { -1, 0, 0 }, nn[3];
		rot_xyz(ho, Rh);
		mat_vec(Rh, nx, nn);
		if (strcmp(last_comp(fr), "ground") || fabs(hl[1]) > 1e-12 || fabs(nn[1] - 1) > 1e-9)
			note(c, gh, "ContactHalfSpace '%s' is not the level floor y = 0 on ground: contact of '%s' "
			     "mapped to msk's floor", last_comp(href), sp.name);
	}
	msk_contact_par_default(&sp.par);
	if (kid_num(c, n, "stiffness", &sp.par.stiffness) < 0 || kid_num(c, n, "dissipation", &sp.par.dissipation) < 0 ||
	    kid_num(c, n, "static_friction", &sp.par.mu_s) < 0 || kid_num(c, n, "dynamic_friction", &sp.par.mu_d) < 0 ||
	    kid_num(c, n, "viscous_friction", &sp.par.mu_v) < 0 || kid_num(c, n, "transition_velocity", &sp.par.vt) < 0 ||
	    kid_num(c, n, "constant_contact_force", &sp.par.cf) < 0 || kid_num(c, n, "hertz_smoothing", &sp.par.bd) < 0 ||
	    kid_num(c, n, "hunt_crossley_smoothing", &sp.par.bv) < 0)
		return c->rc;
	if (msk_contact_par_check(&sp.par, &e2))
		return fail(c, n, MSK_EPARSE, "SmoothSphereHalfSpaceForce of '%s': %s", sp.name, e2.msg);
	if (msk_model_add_sphere(c->m, &sp) < 0) return fail(c, n, MSK_ENOMEM, "out of memory");
	return 0;
}

/* An ExpressionBasedCoordinateForce of msk's exporter (msk:passive 1: the
 * passive joint moment, 2: the joint stops of a coordinate; lib/passive.c)
 * is msk's simulator's own law, which it applies by coordinate name: taken
 * when its expression is msk's for that coordinate (msk_passive_expr),
 * else (or any other expression) reported as not mapped. */
static int read_passive(ctx *c, xmlNode *n)
{
	char q[MSK_NAME + 8], e[1024], want[1024];
	double v = 0;
	int rc = msk_attr(c, n, "passive", &v), ic;
	const msk_coord *co;
	const msk_passive *p;
	if (rc < 0) return rc;
	kid_str(n, "coordinate", q, sizeof q);
	kid_str(n, "expression", e, sizeof e);
	ic = msk_model_coord(c->m, q);
	co = ic >= 0 ? &c->m->coord[ic] : NULL;
	p = msk_passive_find(q);
	want[0] = 0;
	if (!rc && co && ((v == 1 && p) || (v == 2 && co->clamped)))
		msk_passive_expr(v == 1 ? p : NULL, co->lo, co->hi, MSK_PASSIVE_STOP_K, MSK_PASSIVE_STOP_D,
		                 want, sizeof want);
	if (!want[0] || strcmp(e, want)) unmapped(c, tag(n));
	return 0;
}

static int read_forces(ctx *c)
{
	xmlNode *fs = kid(c->model, "ForceSet"), *n;
	int rc;
	for (n = objects(fs); n; n = next_el(n)) {
		const char *t = tag(n);
		if (is_muscle_tag(t)) rc = read_muscle(c, n);
		else if (!strcmp(t, "Ligament") || !strcmp(t, "Blankevoort1991Ligament")) rc = read_ligament(c, n);
		else if (!strcmp(t, "SmoothSphereHalfSpaceForce")) rc = read_contact(c, n);
		else if (!strcmp(t, "ExpressionBasedCoordinateForce")) rc = read_passive(c, n);
		else { unmapped(c, t); rc = 0; }
		if (rc) return rc;
	}
	return fs ? read_groups(c, fs) : 0;
}

/* ---------------------------------------------------------------- model */

/* ---------------------------------------------------------------- markers */

/* One <Marker>: its frame (4.x socket_parent_frame, 2.x body) resolved to a
 * body of the model being read (c->b, offset frames composed) or, when the
 * document is a marker-set file (c->b empty), to a body of c->m by name. */
static int read_marker(ctx *c, xmlNode *n, int replace)
{
	msk_marker mk;
	char ref[256], *s;
	double p[3] = { 0, 0, 0 }, R[9], v[3];
	int k, rc, b, at;
	xmlNode *bn = kid(n, "socket_parent_frame");
	memset(&mk, 0, sizeof mk);
	ident(R);
	if (!bn) bn = kid(n, "body");
	attr_name(n, ref, sizeof ref);
	if (!ref[0]) return fail(c, n, MSK_EPARSE, "marker without a name");
	if ((rc = copy_name(c, n, mk.name, ref))) return rc;
	s = bn ? text(bn) : NULL;
	scpy(ref, sizeof ref, s ? s : "");
	free(s);
	if (!ref[0]) return fail(c, n, MSK_EPARSE, "marker '%s' has no body", mk.name);
	if (c->nb) {
		if (resolve(c, ref, NULL, &b, p, R, NULL, 0)) {
			if (c->rc) return c->rc;
			return fail(c, bn, MSK_EPARSE, "body '%s' of marker '%s' not found", ref, mk.name);
		}
		mk.body = c->b[b].idx;
	} else {
		mk.body = msk_model_body(c->m, last_comp(ref));
		if (mk.body < 0) {
			note(c, bn, "marker '%s': the model has no body '%s': left out", mk.name, last_comp(ref));
			unmapped(c, "Marker");
			return 0;
		}
	}
	if (mk.body <= 0) return fail(c, bn, MSK_EPARSE, "marker '%s' is on ground", mk.name);
	if ((rc = kid_nums(c, n, "location", mk.loc, 3)) < 0) return rc;
	if (rc == 1) return fail(c, n, MSK_EPARSE, "marker '%s' has no location", mk.name);
	mat_vec(R, mk.loc, v);
	for (k = 0; k < 3; k++) mk.loc[k] = p[k] + v[k];
	if (kid(n, "fixed") && (rc = kid_bool(c, n, "fixed", &mk.fixed))) return rc;
	at = msk_model_marker(c->m, mk.name);
	if (at >= 0) {
		if (!replace) return fail(c, n, MSK_EPARSE, "duplicate marker '%s'", mk.name);
		c->m->mark[at] = mk;
		return 0;
	}
	if (msk_model_add_marker(c->m, &mk) < 0) return fail(c, n, MSK_ENOMEM, "out of memory");
	return 0;
}

static int read_markerset(ctx *c, xmlNode *set, int replace)
{
	xmlNode *n;
	int rc;
	for (n = objects(set); n; n = next_el(n)) {
		if (!tag_is(n, "Marker")) { unmapped(c, tag(n)); continue; }
		if ((rc = read_marker(c, n, replace))) return rc;
	}
	return 0;
}

static void count_set(ctx *c, xmlNode *set)
{
	xmlNode *n;
	for (n = objects(set); n; n = next_el(n))
		if (!tag_is(n, "PhysicalOffsetFrame")) unmapped(c, tag(n));  /* frames are used */
}

static int read_model(ctx *c)
{
	static const char *done[] = { "defaults", "credits", "publications", "force_units",
		"gravity", "Ground", "BodySet", "JointSet", "ConstraintSet", "ForceSet",
		"assembly_accuracy", "ModelVisualPreferences", "MarkerSet", "ContactGeometrySet", NULL };
	xmlNode *n;
	char nm[256], u[64];
	int rc, i;
	attr_name(c->model, nm, sizeof nm);
	if (nm[0]) scpy(c->m->name, sizeof c->m->name, nm);
	scpy(c->m->source, sizeof c->m->source, c->path);
	if ((rc = kid_nums(c, c->model, "gravity", c->m->gravity, 3)) < 0) return rc;
	if (kid_str(c->model, "length_units", u, sizeof u) && u[0] && strcasecmp(u, "meters") &&
	    strcasecmp(u, "m"))
		note(c, kid(c->model, "length_units"), "length_units '%s': lengths read as metres", u);
	if (kid_str(c->model, "force_units", u, sizeof u) && u[0] && strcasecmp(u, "N") &&
	    strcasecmp(u, "newtons"))
		note(c, kid(c->model, "force_units"), "force_units '%s': forces read as newtons", u);

	if ((rc = collect_frames(c, c->model, nm))) return rc;
	if ((rc = read_bodies(c))) return rc;
	if ((rc = read_joints(c))) return rc;
	if ((rc = place(c))) return rc;
	if ((rc = read_wraps(c))) return rc;
	if ((rc = read_constraints(c))) return rc;
	if ((rc = read_forces(c))) return rc;
	if (kid(c->model, "MarkerSet") && (rc = read_markerset(c, kid(c->model, "MarkerSet"), 0))) return rc;
	for (n = objects(kid(c->model, "ContactGeometrySet")); n; n = next_el(n)) {
		/* geometry that no mapped SmoothSphereHalfSpaceForce used */
		char gn[256];
		attr_name(n, gn, sizeof gn);
		if (tag_is(n, "ContactSphere")) {
			for (i = 0; i < c->m->nsphere; i++)
				if (!strcmp(c->m->sphere[i].name, gn)) break;
			if (i < c->m->nsphere) continue;
		} else if (tag_is(n, "ContactHalfSpace") && c->m->nsphere) {
			continue;
		}
		unmapped(c, tag(n));
	}

	for (n = first_el(c->model); n; n = next_el(n)) {
		int known = 0;
		for (i = 0; done[i]; i++)
			if (tag_is(n, done[i])) known = 1;
		if (known || tag_is(n, "length_units")) continue;
		if (kid(n, "objects")) count_set(c, n);
		else if (tag_is(n, "components")) {
			xmlNode *k;
			for (k = first_el(n); k; k = next_el(k))
				if (!tag_is(k, "PhysicalOffsetFrame")) unmapped(c, tag(k));
		}
		else unmapped(c, tag(n));
	}
	return c->rc;
}

/* ---------------------------------------------------------------- parsing */

typedef struct xerr { int set, own; long line; char msg[400]; } xerr;

#if LIBXML_VERSION >= 21200
static void on_xml_error(void *data, const xmlError *e)
#else
static void on_xml_error(void *data, xmlErrorPtr e)
#endif
{
	xmlParserCtxtPtr px = data;
	xerr *x = px ? px->_private : NULL;
	size_t l;
	if (!x || x->set || !e || e->level < XML_ERR_ERROR) return;
	x->set = 1;
	x->line = e->line;
	scpy(x->msg, sizeof x->msg, e->message ? e->message : "XML error");
	l = strlen(x->msg);
	while (l && isspace((unsigned char)x->msg[l - 1])) x->msg[--l] = 0;
}

/* Entities.  OpenSim writes no DTD; an internal entity referenced many
 * times is expanded again on every read of the text that holds it (one
 * entity of 2 kB referenced 5000 times took 2 GB), and an external one is
 * a way to read other files (XXE).  So a document that declares an entity,
 * or refers to one other than the five predefined ones (&amp; ...), is
 * refused at that line and the parse stops there.  External DTDs are never
 * loaded (no XML_PARSE_DTDLOAD / NOENT), the network never used (NONET). */
static void refuse_entity(xmlParserCtxtPtr px, const char *what, const xmlChar *name)
{
	xerr *x = px ? px->_private : NULL;
	if (x && !x->set) {
		x->set = x->own = 1;
		x->line = px->input ? px->input->line : 0;
		snprintf(x->msg, sizeof x->msg, "%s '%s': .osim files take no DTD entities", what, name ? (const char *)name : "");
	}
	xmlStopParser(px);
}

static void on_entity_decl(void *ctx, const xmlChar *name, int type, const xmlChar *pub, const xmlChar *sys, xmlChar *content)
{
	(void)type; (void)pub; (void)sys; (void)content;
	refuse_entity(ctx, "entity declaration", name);
}

static xmlEntityPtr on_get_entity(void *ctx, const xmlChar *name)
{
	xmlEntityPtr e = xmlGetPredefinedEntity(name);
	if (!e) refuse_entity(ctx, "entity reference", name);
	return e;
}

static xmlEntityPtr on_get_param_entity(void *ctx, const xmlChar *name)
{
	refuse_entity(ctx, "parameter entity reference", name);
	return NULL;
}

/* One line: newlines inside libxml2's messages become spaces. */
static void one_line(char *s)
{
	for (; *s; s++)
		if (*s == '\n' || *s == '\r') *s = ' ';
}

static int read_file(const char *path, char **buf, size_t *len, msk_err *err)
{
	FILE *fp = fopen(path, "rb");
	size_t cap = 1 << 16, n = 0, k;
	char *b;
	*buf = NULL; *len = 0;
	if (!fp) return msk_err_set(err, MSK_EPARSE, path, 0, 0, "cannot open: %s", strerror(errno));
	b = malloc(cap);
	if (!b) { fclose(fp); return msk_err_set(err, MSK_ENOMEM, path, 0, 0, "out of memory"); }
	while ((k = fread(b + n, 1, cap - n, fp)) > 0) {
		n += k;
		if (n == cap) {
			char *nb = cap > (size_t)1 << 30 ? NULL : realloc(b, cap *= 2);
			if (!nb) { free(b); fclose(fp); return msk_err_set(err, MSK_ENOMEM, path, 0, 0, "out of memory"); }
			b = nb;
		}
	}
	if (ferror(fp)) {
		int e = errno;
		free(b); fclose(fp);
		return msk_err_set(err, MSK_EPARSE, path, 0, 0, "cannot read: %s", strerror(e));
	}
	fclose(fp);
	*buf = b; *len = n;
	return 0;
}

void msk_osim_report_clear(msk_osim_report *rep)
{
	if (!rep) return;
	msk_msgs_clear(&rep->msgs);
	memset(rep, 0, sizeof *rep);
}

/* one line "not mapped: N Tag, ..." for the elements counted by unmapped() */
static void note_unmapped(ctx *c)
{
	char line[1024];
	size_t at;
	int i;
	if (!c->nt) return;
	at = (size_t)snprintf(line, sizeof line, "not mapped:");
	for (i = 0; i < c->nt && at < sizeof line; i++)
		at += (size_t)snprintf(line + at, sizeof line - at, "%s %d %s", i ? "," : "", c->t[i].n, c->t[i].tag);
	note(c, NULL, "%s", line);
}

static void finish_report(ctx *c)
{
	note_unmapped(c);
	c->rep->nbody = c->m->nbody;
	c->rep->njoint = c->m->njoint;
	c->rep->ncoord = c->m->ncoord;
	c->rep->nmus = c->m->nmus;
	c->rep->nwrap = c->m->nwrap;
	c->rep->nlig = c->m->nlig;
	c->rep->nmark = c->m->nmark;
}

/* Parse a document in memory (no network, entities refused, errors caught):
 * 0 or MSK_E* with err set; on success the caller frees *doco and *pxo. */
static int parse_mem(const char *buf, size_t len, const char *path, xmlParserCtxtPtr *pxo,
                     xmlDocPtr *doco, msk_err *err)
{
	xmlParserCtxtPtr px;
	xmlDocPtr doc;
	xerr xe;
	*pxo = NULL; *doco = NULL;
	if (!buf) return msk_err_set(err, MSK_EINVAL, path, 0, 0, "no document");
	if (len > (size_t)0x7fffffff) return msk_err_set(err, MSK_EPARSE, path, 0, 0, "file too large");
	px = xmlNewParserCtxt();
	if (!px) return msk_err_set(err, MSK_ENOMEM, path, 0, 0, "out of memory");
	memset(&xe, 0, sizeof xe);
	px->_private = &xe;
	px->sax->serror = on_xml_error;
	px->sax->entityDecl = on_entity_decl;
	px->sax->getEntity = on_get_entity;
	px->sax->getParameterEntity = on_get_param_entity;
	doc = xmlCtxtReadMemory(px, buf, (int)len, path, NULL,
	                        XML_PARSE_NONET | XML_PARSE_BIG_LINES | XML_PARSE_NOWARNING);
	if (!doc || !px->wellFormed || xe.set) {
		if (!xe.set) {
			const xmlError *e = xmlCtxtGetLastError(px);
			size_t l;
			xe.line = e ? e->line : 0;
			scpy(xe.msg, sizeof xe.msg, e && e->message ? e->message : "not well-formed XML");
			l = strlen(xe.msg);
			while (l && isspace((unsigned char)xe.msg[l - 1])) xe.msg[--l] = 0;
		}
		one_line(xe.msg);
		if (doc) xmlFreeDoc(doc);
		xmlFreeParserCtxt(px);
		return msk_err_set(err, MSK_EPARSE, path, xe.line, 0, "%s%s", xe.own ? "" : "not XML: ", xe.msg);
	}
	px->_private = NULL;
	*pxo = px; *doco = doc;
	return 0;
}

int msk_osim_import(const char *path, msk_model **out, msk_osim_report *rep, msk_err *err)
{
	char *buf = NULL;
	size_t len;
	int rc;
	if (out) *out = NULL;
	if (!path || !out) return msk_err_set(err, MSK_EINVAL, path, 0, 0, "no file or no result");
	if ((rc = read_file(path, &buf, &len, err))) return rc;
	rc = msk_osim_import_buf(buf, len, path, out, rep, err);
	free(buf);
	return rc;
}

int msk_osim_import_buf(const char *buf, size_t len, const char *path, msk_model **out,
                        msk_osim_report *rep, msk_err *err)
{
	ctx c;
	msk_osim_report local;
	xmlParserCtxtPtr px = NULL;
	xmlDocPtr doc = NULL;
	xmlNode *root;
	int rc;
	locale_t cl, old = (locale_t)0;

	if (out) *out = NULL;
	if (!path || !out) return msk_err_set(err, MSK_EINVAL, path, 0, 0, "no file or no result");
	memset(&c, 0, sizeof c);
	memset(&local, 0, sizeof local);
	c.path = path;
	c.err = err;
	c.rep = rep ? rep : &local;
	memset(c.rep, 0, sizeof *c.rep);

	if ((rc = parse_mem(buf, len, path, &px, &doc, err))) return rc;
	root = xmlDocGetRootElement(doc);
	if (!root || !tag_is(root, "OpenSimDocument")) {
		rc = msk_err_set(err, MSK_EPARSE, path, lineno(root), 0, "not an OpenSimDocument (root <%s>)",
		                 root ? tag(root) : "");
		goto done;
	}
	{
		xmlChar *v = xmlGetProp(root, (const xmlChar *)"Version");
		c.rep->version = v ? atoi((const char *)v) : 0;
		if (v) xmlFree(v);
	}
	c.model = kid(root, "Model");
	if (!c.model) {
		rc = msk_err_set(err, MSK_EPARSE, path, lineno(root), 0, "OpenSimDocument without a <Model>");
		goto done;
	}
	c.m = msk_model_new();
	if (!c.m) { rc = msk_err_set(err, MSK_ENOMEM, path, 0, 0, "out of memory"); goto done; }

	/* numbers in the C locale whatever the program's locale */
	cl = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
	if (cl) old = uselocale(cl);
	rc = read_model(&c);
	if (cl) { uselocale(old); freelocale(cl); }
	if (!rc) finish_report(&c);
	if (!rc) rc = c.rc;
done:
	if (rc) {
		msk_model_free(c.m);
		msk_osim_report_clear(c.rep);
	} else {
		*out = c.m;
	}
	if (!rep) msk_osim_report_clear(&local);
	free(c.b); free(c.j); free(c.f); free(c.t);
	if (doc) xmlFreeDoc(doc);
	xmlFreeParserCtxt(px);
	return rc;
}

int msk_osim_markers(const char *path, msk_model *m, msk_osim_report *rep, msk_err *err)
{
	ctx c;
	msk_osim_report local;
	xmlParserCtxtPtr px = NULL;
	xmlDocPtr doc = NULL;
	xmlNode *root, *set;
	int rc;
	locale_t cl, old = (locale_t)0;

	if (!path || !m) return msk_err_set(err, MSK_EINVAL, path, 0, 0, "no file or no model");
	memset(&c, 0, sizeof c);
	memset(&local, 0, sizeof local);
	c.path = path;
	c.err = err;
	c.m = m;
	c.rep = rep ? rep : &local;
	memset(c.rep, 0, sizeof *c.rep);
	{
		char *buf = NULL;
		size_t len;
		if ((rc = read_file(path, &buf, &len, err))) return rc;
		rc = parse_mem(buf, len, path, &px, &doc, err);
		free(buf);
		if (rc) return rc;
	}
	root = xmlDocGetRootElement(doc);
	set = root && tag_is(root, "MarkerSet") ? root : kid(root, "MarkerSet");
	if (!set && root && kid(root, "Model")) set = kid(kid(root, "Model"), "MarkerSet");
	if (!set) {
		rc = msk_err_set(err, MSK_EPARSE, path, lineno(root), 0, "no <MarkerSet> (root <%s>)", root ? tag(root) : "");
		goto done;
	}
	cl = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
	if (cl) old = uselocale(cl);
	rc = read_markerset(&c, set, 1);
	if (cl) { uselocale(old); freelocale(cl); }
	if (!rc) rc = c.rc;
	if (!rc) note_unmapped(&c);
done:
	if (!rep) msk_osim_report_clear(&local);
	free(c.t);
	xmlFreeDoc(doc);
	xmlFreeParserCtxt(px);
	return rc;
}
