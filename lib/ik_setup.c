/* SPDX-License-Identifier: BSD-2-Clause */
/* ik_setup.c -- OpenSim InverseKinematicsTool and ScaleTool set-up files
 * (msk_ik.h, msk_scale.h), read with libxml2 (no network; its errors are
 * caught, never printed). */
#include "msk.h"

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <ctype.h>
#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static int is_el(const xmlNode *n) { return n && n->type == XML_ELEMENT_NODE; }
static int tag_is(const xmlNode *n, const char *t) { return is_el(n) && !strcmp((const char *)n->name, t); }
static xmlNode *first(xmlNode *n) { for (n = n ? n->children : NULL; n && !is_el(n); n = n->next) ; return n; }
static xmlNode *next(xmlNode *n) { for (n = n ? n->next : NULL; n && !is_el(n); n = n->next) ; return n; }
static xmlNode *kid(xmlNode *n, const char *t) { for (n = first(n); n && !tag_is(n, t); n = next(n)) ; return n; }
static long lineno(const xmlNode *n) { return n ? xmlGetLineNo(n) : 0; }

/* text of child t, trimmed; "" when absent */
static void str(xmlNode *n, const char *t, char *buf, size_t sz)
{
	xmlNode *k = kid(n, t);
	xmlChar *s = k ? xmlNodeGetContent(k) : NULL;
	const char *p = s ? (const char *)s : "";
	size_t l;
	while (isspace((unsigned char)*p)) p++;
	snprintf(buf, sz, "%s", p);
	l = strlen(buf);
	while (l && isspace((unsigned char)buf[l - 1])) buf[--l] = 0;
	if (s) xmlFree(s);
}

static void fname(xmlNode *n, const char *t, char *buf, size_t sz)
{
	str(n, t, buf, sz);
	if (!strcmp(buf, "Unassigned")) buf[0] = 0;
}

static void attr_name(xmlNode *n, char *buf, size_t sz)
{
	xmlChar *v = xmlGetProp(n, (const xmlChar *)"name");
	snprintf(buf, sz, "%s", v ? (const char *)v : "");
	if (v) xmlFree(v);
}

/* numbers of child t: count read (0 when absent), or MSK_EPARSE */
static int nums(const char *file, xmlNode *n, const char *t, double *v, int want, msk_err *err)
{
	char buf[1024], *p, *e;
	int k = 0;
	str(n, t, buf, sizeof buf);
	if (!buf[0]) return 0;
	for (p = buf; *p && k < want; ) {
		while (isspace((unsigned char)*p)) p++;
		if (!*p) break;
		errno = 0;
		if (!strncasecmp(p, "Inf", 3)) { v[k++] = INFINITY; p += 3; continue; }
		v[k] = strtod(p, &e);
		if (e == p || !isfinite(v[k]))
			return msk_err_set(err, MSK_EPARSE, file, lineno(kid(n, t)), 0, "<%s>: bad number in '%s'", t, buf);
		k++; p = e;
	}
	while (isspace((unsigned char)*p)) p++;
	if (*p) return msk_err_set(err, MSK_EPARSE, file, lineno(kid(n, t)), 0, "<%s>: more than %d numbers", t, want);
	if (k != want) return msk_err_set(err, MSK_EPARSE, file, lineno(kid(n, t)), 0, "<%s>: %d numbers, want %d", t, k, want);
	return k;
}

static int boolean(const char *file, xmlNode *n, const char *t, int *v, msk_err *err)
{
	char b[32];
	str(n, t, b, sizeof b);
	if (!b[0]) return 0;
	if (!strcasecmp(b, "true") || !strcmp(b, "1")) *v = 1;
	else if (!strcasecmp(b, "false") || !strcmp(b, "0")) *v = 0;
	else return msk_err_set(err, MSK_EPARSE, file, lineno(kid(n, t)), 0, "<%s>: bad boolean '%s'", t, b);
	return 0;
}

#if LIBXML_VERSION >= 21200
static void quiet(void *data, const xmlError *e) { (void)data; (void)e; }
#else
static void quiet(void *data, xmlErrorPtr e) { (void)data; (void)e; }
#endif

static int parse(const char *path, xmlDocPtr *doc, msk_err *err)
{
	FILE *fp = fopen(path, "rb");
	char *buf = NULL;
	size_t n = 0, cap = 0, k;
	xmlParserCtxtPtr px;
	*doc = NULL;
	if (!fp) return msk_err_set(err, MSK_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
	for (;;) {
		if (n == cap) {
			char *nb = cap > (size_t)1 << 28 ? NULL : realloc(buf, cap = cap ? 2 * cap : 65536);
			if (!nb) { free(buf); fclose(fp); return msk_err_set(err, MSK_ENOMEM, path, 0, 0, "out of memory or file too large"); }
			buf = nb;
		}
		k = fread(buf + n, 1, cap - n, fp);
		if (!k) break;
		n += k;
	}
	fclose(fp);
	px = xmlNewParserCtxt();
	if (!px) { free(buf); return msk_err_set(err, MSK_ENOMEM, path, 0, 0, "out of memory"); }
	px->sax->serror = quiet;
	*doc = xmlCtxtReadMemory(px, buf, (int)n, path, NULL, XML_PARSE_NONET | XML_PARSE_BIG_LINES | XML_PARSE_NOWARNING | XML_PARSE_NOERROR);
	free(buf);
	if (!*doc || !px->wellFormed) {
		const xmlError *e = xmlCtxtGetLastError(px);
		char msg[300];
		size_t l;
		snprintf(msg, sizeof msg, "%s", e && e->message ? e->message : "not well-formed XML");
		for (l = 0; msg[l]; l++) if (msg[l] == '\n') msg[l] = ' ';
		while (l && isspace((unsigned char)msg[l - 1])) msg[--l] = 0;
		msk_err_set(err, MSK_EPARSE, path, e ? e->line : 0, 0, "not XML: %s", msg);
		if (*doc) xmlFreeDoc(*doc);
		*doc = NULL;
		xmlFreeParserCtxt(px);
		return MSK_EPARSE;
	}
	xmlFreeParserCtxt(px);
	return 0;
}

/* the element named t: the root, or a child of the root (OpenSimDocument) */
static xmlNode *tool(xmlDocPtr doc, const char *t)
{
	xmlNode *r = xmlDocGetRootElement(doc);
	if (tag_is(r, t)) return r;
	return kid(r, t);
}

static int read_tasks(const char *file, xmlNode *set, msk_ik_task **out, int *nout, msk_err *err)
{
	xmlNode *o = kid(set, "objects"), *n;
	int cnt = 0, rc;
	msk_ik_task *t;
	for (n = first(o); n; n = next(n)) cnt++;
	t = calloc((size_t)cnt + 1, sizeof *t);
	if (!t) return MSK_ENOMEM;
	*out = t; *nout = 0;
	for (n = first(o); n; n = next(n)) {
		msk_ik_task *k = &t[*nout];
		char vt[64];
		double v[1];
		if (!tag_is(n, "IKMarkerTask") && !tag_is(n, "IKCoordinateTask"))
			return msk_err_set(err, MSK_EPARSE, file, lineno(n), 0, "<%s> in an IKTaskSet: not an IKMarkerTask or IKCoordinateTask", (const char *)n->name);
		attr_name(n, k->name, sizeof k->name);
		if (!k->name[0]) return msk_err_set(err, MSK_EPARSE, file, lineno(n), 0, "task without a name");
		k->coord = tag_is(n, "IKCoordinateTask");
		k->apply = 1;
		k->weight = 1;
		k->line = lineno(n);
		if ((rc = boolean(file, n, "apply", &k->apply, err))) return rc;
		if ((rc = nums(file, n, "weight", v, 1, err)) < 0) return rc;
		if (rc == 1) k->weight = v[0];
		if (!(k->weight >= 0) || isinf(k->weight))
			return msk_err_set(err, MSK_EPARSE, file, lineno(kid(n, "weight")), 0, "task '%s': weight must be finite and >= 0", k->name);
		if (k->coord) {
			str(n, "value_type", vt, sizeof vt);
			if (!vt[0] || !strcmp(vt, "default_value")) k->value_type = 0;
			else if (!strcmp(vt, "manual_value")) k->value_type = 1;
			else if (!strcmp(vt, "from_file")) k->value_type = 2;
			else return msk_err_set(err, MSK_EPARSE, file, lineno(kid(n, "value_type")), 0, "task '%s': value_type '%s' (default_value, manual_value or from_file)", k->name, vt);
			if ((rc = nums(file, n, "value", v, 1, err)) < 0) return rc;
			if (rc == 1) k->value = v[0];
		}
		(*nout)++;
	}
	return 0;
}

void msk_ik_setup_free(msk_ik_setup *s)
{
	if (!s) return;
	free(s->task);
	free(s);
}

static int locale_run(int (*fn)(void *), void *arg)
{
	locale_t cl = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0), old = (locale_t)0;
	int rc;
	if (cl) old = uselocale(cl);
	rc = fn(arg);
	if (cl) { uselocale(old); freelocale(cl); }
	return rc;
}

typedef struct ikjob { const char *path; xmlNode *t; msk_ik_setup *s; msk_err *err; } ikjob;

static int ik_read(void *arg)
{
	ikjob *j = arg;
	msk_ik_setup *s = j->s;
	xmlNode *t = j->t, *ts;
	double v[2];
	int rc;
	if (tag_is(t, "IKTaskSet")) return read_tasks(j->path, t, &s->task, &s->ntask, j->err);
	attr_name(t, s->name, sizeof s->name);
	fname(t, "model_file", s->model_file, sizeof s->model_file);
	fname(t, "marker_file", s->marker_file, sizeof s->marker_file);
	fname(t, "coordinate_file", s->coordinate_file, sizeof s->coordinate_file);
	fname(t, "output_motion_file", s->output_file, sizeof s->output_file);
	if ((rc = nums(j->path, t, "time_range", v, 2, j->err)) < 0) return rc;
	if (rc == 2) {
		if (v[1] < v[0]) return msk_err_set(j->err, MSK_EPARSE, j->path, lineno(kid(t, "time_range")), 0, "<time_range>: end %g before start %g", v[1], v[0]);
		s->t0 = v[0]; s->t1 = v[1]; s->has_range = 1;
	}
	if ((rc = nums(j->path, t, "accuracy", v, 1, j->err)) < 0) return rc;
	if (rc == 1) s->accuracy = v[0];
	ts = kid(t, "IKTaskSet");
	if (ts) return read_tasks(j->path, ts, &s->task, &s->ntask, j->err);
	return 0;
}

int msk_ik_setup_read(const char *path, msk_ik_setup **out, msk_err *err)
{
	xmlDocPtr doc;
	ikjob j;
	int rc;
	*out = NULL;
	if ((rc = parse(path, &doc, err))) return rc;
	memset(&j, 0, sizeof j);
	j.path = path; j.err = err;
	j.t = tool(doc, "InverseKinematicsTool");
	if (!j.t) j.t = tool(doc, "IKTaskSet");
	if (!j.t) {
		rc = msk_err_set(err, MSK_EPARSE, path, lineno(xmlDocGetRootElement(doc)), 0,
		                 "no <InverseKinematicsTool> or <IKTaskSet> (root <%s>)", (const char *)xmlDocGetRootElement(doc)->name);
		xmlFreeDoc(doc);
		return rc;
	}
	if (!(j.s = calloc(1, sizeof *j.s))) { xmlFreeDoc(doc); return MSK_ENOMEM; }
	snprintf(j.s->file, sizeof j.s->file, "%s", path);
	j.s->t0 = 1; j.s->t1 = 0;
	rc = locale_run(ik_read, &j);
	xmlFreeDoc(doc);
	if (rc) { msk_ik_setup_free(j.s); return rc; }
	*out = j.s;
	return 0;
}

/* ---- ScaleTool ---- */

void msk_scale_setup_free(msk_scale_setup *s)
{
	int i;
	if (!s) return;
	for (i = 0; i < s->nmeas; i++) { free(s->meas[i].pair); free(s->meas[i].body); free(s->meas[i].axes); }
	free(s->meas); free(s->manual); free(s->task);
	free(s);
}

typedef struct scjob { const char *path; xmlNode *t; msk_scale_setup *s; msk_err *err; } scjob;

static int count(xmlNode *set) { int c = 0; xmlNode *n; for (n = first(kid(set, "objects")); n; n = next(n)) c++; return c; }

static int read_meas(scjob *j, xmlNode *ms)
{
	msk_scale_setup *s = j->s;
	xmlNode *n;
	int rc;
	s->meas = calloc((size_t)count(ms) + 1, sizeof *s->meas);
	if (!s->meas) return MSK_ENOMEM;
	for (n = first(kid(ms, "objects")); n; n = next(n)) {
		msk_scale_meas *m = &s->meas[s->nmeas++];
		xmlNode *ps = kid(n, "MarkerPairSet"), *bs = kid(n, "BodyScaleSet"), *k;
		attr_name(n, m->name, sizeof m->name);
		m->apply = 1;
		m->line = lineno(n);
		if ((rc = boolean(j->path, n, "apply", &m->apply, j->err))) return rc;
		m->pair = calloc((size_t)count(ps) + 1, sizeof *m->pair);
		m->body = calloc((size_t)count(bs) + 1, sizeof *m->body);
		m->axes = calloc((size_t)count(bs) + 1, sizeof *m->axes);
		if (!m->pair || !m->body || !m->axes) return MSK_ENOMEM;
		for (k = first(kid(ps, "objects")); k; k = next(k)) {
			char buf[2 * MSK_NAME + 8], extra[8] = "";
			msk_scale_pair *p = &m->pair[m->npair];
			str(k, "markers", buf, sizeof buf);
			if (sscanf(buf, "%63s %63s %7s", p->a, p->b, extra) != 2)
				return msk_err_set(j->err, MSK_EPARSE, j->path, lineno(k), 0, "measurement '%s': <markers> needs two marker names, found '%s'", m->name, buf);
			m->npair++;
		}
		for (k = first(kid(bs, "objects")); k; k = next(k)) {
			char ax[64], *p;
			attr_name(k, m->body[m->nbody], MSK_NAME);
			str(k, "axes", ax, sizeof ax);
			if (!ax[0]) strcpy(ax, "X Y Z");
			for (p = ax; *p; p++) {
				if (*p == 'X' || *p == 'x') m->axes[m->nbody][0] = 1;
				else if (*p == 'Y' || *p == 'y') m->axes[m->nbody][1] = 1;
				else if (*p == 'Z' || *p == 'z') m->axes[m->nbody][2] = 1;
				else if (!isspace((unsigned char)*p))
					return msk_err_set(j->err, MSK_EPARSE, j->path, lineno(kid(k, "axes")), 0, "<axes>: '%s' (X, Y and Z)", ax);
			}
			m->nbody++;
		}
		if (m->apply && (!m->npair || !m->nbody))
			return msk_err_set(j->err, MSK_EPARSE, j->path, m->line, 0, "measurement '%s' has no marker pair or no body", m->name);
	}
	return 0;
}

static int sc_read(void *arg)
{
	scjob *j = arg;
	msk_scale_setup *s = j->s;
	xmlNode *t = j->t, *g = kid(t, "GenericModelMaker"), *ms = kid(t, "ModelScaler"), *mp = kid(t, "MarkerPlacer");
	double v[3];
	int rc;
	char ord[128], *w, *save = NULL;
	attr_name(t, s->name, sizeof s->name);
	if ((rc = nums(j->path, t, "mass", v, 1, j->err)) < 0) return rc;
	s->mass = rc == 1 ? v[0] : -1;
	if ((rc = nums(j->path, t, "height", v, 1, j->err)) < 0) return rc;
	if (rc == 1) s->height = v[0];
	if (g) { fname(g, "model_file", s->model_file, sizeof s->model_file); fname(g, "marker_set_file", s->marker_set_file, sizeof s->marker_set_file); }
	if (ms) {
		xmlNode *set;
		s->scaler_apply = 1;
		if ((rc = boolean(j->path, ms, "apply", &s->scaler_apply, j->err))) return rc;
		str(ms, "scaling_order", ord, sizeof ord);
		for (w = strtok_r(ord, " \t\n", &save); w; w = strtok_r(NULL, " \t\n", &save)) {
			if (s->norder == 2) return msk_err_set(j->err, MSK_EPARSE, j->path, lineno(kid(ms, "scaling_order")), 0, "<scaling_order>: more than two steps");
			if (!strcmp(w, "measurements")) s->order[s->norder++] = 0;
			else if (!strcmp(w, "manualScale")) s->order[s->norder++] = 1;
			else return msk_err_set(j->err, MSK_EPARSE, j->path, lineno(kid(ms, "scaling_order")), 0, "<scaling_order>: '%s' (measurements or manualScale)", w);
		}
		fname(ms, "marker_file", s->marker_file, sizeof s->marker_file);
		if ((rc = nums(j->path, ms, "time_range", v, 2, j->err)) < 0) return rc;
		if (rc == 2) {
			if (v[1] < v[0]) return msk_err_set(j->err, MSK_EPARSE, j->path, lineno(kid(ms, "time_range")), 0, "<time_range>: end before start");
			s->t0 = v[0]; s->t1 = v[1]; s->has_range = 1;
		}
		s->preserve_mass = 1;
		if ((rc = boolean(j->path, ms, "preserve_mass_distribution", &s->preserve_mass, j->err))) return rc;
		fname(ms, "output_model_file", s->output_model_file, sizeof s->output_model_file);
		fname(ms, "output_scale_file", s->output_scale_file, sizeof s->output_scale_file);
		if ((set = kid(ms, "MeasurementSet")) && (rc = read_meas(j, set))) return rc;
		if ((set = kid(ms, "ScaleSet"))) {
			xmlNode *n;
			s->manual = calloc((size_t)count(set) + 1, sizeof *s->manual);
			if (!s->manual) return MSK_ENOMEM;
			for (n = first(kid(set, "objects")); n; n = next(n)) {
				msk_scale_manual *k = &s->manual[s->nmanual];
				k->apply = 1;
				k->line = lineno(n);
				str(n, "segment", k->body, sizeof k->body);
				if ((rc = boolean(j->path, n, "apply", &k->apply, j->err))) return rc;
				if ((rc = nums(j->path, n, "scales", k->s, 3, j->err)) < 0) return rc;
				if (rc != 3) return msk_err_set(j->err, MSK_EPARSE, j->path, k->line, 0, "<Scale> for '%s' without <scales>", k->body);
				if (!(k->s[0] > 0 && k->s[1] > 0 && k->s[2] > 0))
					return msk_err_set(j->err, MSK_EPARSE, j->path, lineno(kid(n, "scales")), 0, "<scales> of '%s' must be positive", k->body);
				s->nmanual++;
			}
		}
	}
	if (mp) {
		xmlNode *ts;
		s->placer_apply = 1;
		if ((rc = boolean(j->path, mp, "apply", &s->placer_apply, j->err))) return rc;
		fname(mp, "marker_file", s->placer_marker_file, sizeof s->placer_marker_file);
		if ((rc = nums(j->path, mp, "time_range", v, 2, j->err)) < 0) return rc;
		if (rc == 2) {
			if (v[1] < v[0]) return msk_err_set(j->err, MSK_EPARSE, j->path, lineno(kid(mp, "time_range")), 0, "<time_range>: end before start");
			s->pt0 = v[0]; s->pt1 = v[1]; s->placer_has_range = 1;
		}
		fname(mp, "output_model_file", s->placer_model_file, sizeof s->placer_model_file);
		fname(mp, "output_motion_file", s->placer_motion_file, sizeof s->placer_motion_file);
		s->max_marker_movement = -1;
		if ((rc = nums(j->path, mp, "max_marker_movement", v, 1, j->err)) < 0) return rc;
		if (rc == 1) s->max_marker_movement = v[0];
		if ((ts = kid(mp, "IKTaskSet")) && (rc = read_tasks(j->path, ts, &s->task, &s->ntask, j->err))) return rc;
	}
	return 0;
}

int msk_scale_setup_read(const char *path, msk_scale_setup **out, msk_err *err)
{
	xmlDocPtr doc;
	scjob j;
	int rc;
	*out = NULL;
	if ((rc = parse(path, &doc, err))) return rc;
	memset(&j, 0, sizeof j);
	j.path = path; j.err = err;
	j.t = tool(doc, "ScaleTool");
	if (!j.t) {
		rc = msk_err_set(err, MSK_EPARSE, path, lineno(xmlDocGetRootElement(doc)), 0, "no <ScaleTool> (root <%s>)",
		                 (const char *)xmlDocGetRootElement(doc)->name);
		xmlFreeDoc(doc);
		return rc;
	}
	if (!(j.s = calloc(1, sizeof *j.s))) { xmlFreeDoc(doc); return MSK_ENOMEM; }
	snprintf(j.s->file, sizeof j.s->file, "%s", path);
	rc = locale_run(sc_read, &j);
	xmlFreeDoc(doc);
	if (rc) { msk_scale_setup_free(j.s); return rc; }
	*out = j.s;
	return 0;
}
