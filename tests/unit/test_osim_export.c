/* SPDX-License-Identifier: BSD-2-Clause */
/* test_osim_export.c -- OpenSim 4 export (lib/osim_export.c), checked by the
 * round trip through the importer (lib/osim.c):
 * 1. the default model (share/models/default): exported, the document is an
 *    OpenSimDocument Version 40000 that the importer reads with nothing
 *    reported but the Thelen2003Muscle curve constants; every body, joint
 *    (frames, axes, functions at sampled values), coordinate, coupler, wrap
 *    surface, path point, muscle and ligament parameter, marker, contact
 *    sphere and group comes back equal (bit for bit: 17 digits); the moment
 *    arm of every muscle and ligament about every free coordinate at
 *    random postures equals the original's within 1e-8 m (1e-6 cm);
 * 2. the same for the Arnold 2010 file (../shared/reference/opensim, skipped
 *    without it): import, export, import again against the first import;
 * 3. the exporter's report lists what OpenSim cannot hold (msk's
 *    every-segment wrapping, fibre damping, FES recruitment);
 * 4. bad input: a NaN parameter fails (MSK_ERANGE naming the body) and an
 *    unwritable path fails (MSK_EIO), neither leaving a file.
 */
#include "msk.h"
#include "tap.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define PI 3.14159265358979323846

static int nbad;                /* mismatches found by the comparisons */
static char first[512];         /* the first of them */

static void bad(const char *fmt, const char *a, const char *b)
{
	if (!nbad++) snprintf(first, sizeof first, fmt, a, b);
}

#define SAME(x, y, what, name) do { if (!((x) == (y))) bad("%s: %s differs", name, what); } while (0)

static void same_v(const double *a, const double *b, int n, const char *what, const char *name)
{
	int i;
	for (i = 0; i < n; i++)
		if (!(a[i] == b[i])) { bad("%s: %s differs", name, what); return; }
}

/* two functions agree at 41 points over [-3, 3] and beyond the knots */
static void same_fn(const msk_fn *f, const msk_fn *g, const char *what, const char *name)
{
	int i;
	for (i = 0; i <= 40; i++) {
		double x = -3 + 0.15 * i, a = msk_fn_eval(f, x, NULL, NULL), b = msk_fn_eval(g, x, NULL, NULL);
		if (!(fabs(a - b) <= 1e-12 * (1 + fabs(a)))) { bad("%s: function %s differs", name, what); return; }
	}
}

static const char *bname(const msk_model *m, int b) { return b >= 0 && b < m->nbody ? m->body[b].name : "-"; }
static const char *cname(const msk_model *m, int q) { return q >= 0 && q < m->ncoord ? m->coord[q].name : "-"; }

static void same_points(const msk_model *a, const msk_model *b, int pa, int pb, int n, const char *name)
{
	int i, k;
	for (i = 0; i < n; i++) {
		const msk_ppoint *p = &a->pt[pa + i], *r = &b->pt[pb + i];
		SAME(p->type, r->type, "path point type", name);
		if (strcmp(bname(a, p->body), bname(b, r->body))) bad("%s: path point body %s", name, bname(b, r->body));
		same_v(p->loc, r->loc, 3, "path point location", name);
		if (p->type == MSK_PT_COND) {
			if (strcmp(cname(a, p->coord), cname(b, r->coord))) bad("%s: conditional coordinate %s", name, cname(b, r->coord));
			SAME(p->lo, r->lo, "conditional range", name);
			SAME(p->hi, r->hi, "conditional range", name);
		}
		if (p->type == MSK_PT_MOVING)
			for (k = 0; k < 3; k++) {
				if (p->mcoord[k] >= 0 && strcmp(cname(a, p->mcoord[k]), cname(b, r->mcoord[k])))
					bad("%s: moving point coordinate %s", name, cname(b, r->mcoord[k]));
				same_fn(&p->mfn[k], &r->mfn[k], "of a moving point", name);
			}
	}
}

static void same_wraps(const msk_model *a, const msk_model *b, int wa, int wb, int n, const char *name)
{
	int i;
	for (i = 0; i < n; i++) {
		const msk_pathwrap *p = &a->pw[wa + i], *r = &b->pw[wb + i];
		if (strcmp(a->wrap[p->wrap].name, b->wrap[r->wrap].name)) bad("%s: path wrap %s", name, b->wrap[r->wrap].name);
		SAME(p->method, r->method, "wrap method", name);
		SAME(p->range[0], r->range[0], "wrap range", name);
		SAME(p->range[1], r->range[1], "wrap range", name);
		SAME(p->allseg, r->allseg, "every-segment wrapping", name);
	}
}

/* every element of a found in b by name with equal parameters; returns the
 * mismatches (first one in `first`) */
static int compare(const msk_model *a, const msk_model *b)
{
	int i, k;
	nbad = 0;
	first[0] = 0;
	if (a->nbody != b->nbody || a->njoint != b->njoint || a->ncoord != b->ncoord || a->nmus != b->nmus ||
	    a->nlig != b->nlig || a->nwrap != b->nwrap || a->nmark != b->nmark || a->nsphere != b->nsphere ||
	    a->ngroup != b->ngroup) {
		bad("%s%s: element counts differ", "", "");
		return nbad;
	}
	same_v(a->gravity, b->gravity, 3, "gravity", "model");
	for (i = 0; i < a->nbody; i++) {
		const msk_body *x = &a->body[i];
		int j = msk_model_body(b, x->name);
		if (i == 0) j = 0;
		if (j < 0) { bad("%s: body %s missing", x->name, ""); continue; }
		if (i == 0) continue;   /* ground: no properties in OpenSim */
		SAME(x->mass, b->body[j].mass, "mass", x->name);
		same_v(x->com, b->body[j].com, 3, "mass centre", x->name);
		same_v(x->inertia, b->body[j].inertia, 6, "inertia", x->name);
	}
	for (i = 0; i < a->njoint; i++) {
		const msk_joint *x = &a->joint[i], *y;
		int j = msk_model_joint(b, x->name);
		if (j < 0) { bad("%s: joint %s missing", x->name, ""); continue; }
		y = &b->joint[j];
		if (strcmp(bname(a, x->parent), bname(b, y->parent)) || strcmp(bname(a, x->child), bname(b, y->child)))
			bad("%s: joint bodies differ%s", x->name, "");
		same_v(x->p_loc, y->p_loc, 3, "parent frame location", x->name);
		same_v(x->p_ori, y->p_ori, 3, "parent frame orientation", x->name);
		same_v(x->c_loc, y->c_loc, 3, "child frame location", x->name);
		same_v(x->c_ori, y->c_ori, 3, "child frame orientation", x->name);
		for (k = 0; k < 6; k++) {
			/* an axis that is 0 whatever its direction (weld, unused slot) */
			int zero = x->ax[k].coord < 0 && x->ax[k].fn.type == MSK_FN_CONST && msk_fn_eval(&x->ax[k].fn, 0, NULL, NULL) == 0;
			if (zero) {
				if (!(y->ax[k].coord < 0 && msk_fn_eval(&y->ax[k].fn, 0, NULL, NULL) == 0))
					bad("%s: a zero axis is not zero%s", x->name, "");
				continue;
			}
			same_v(x->ax[k].axis, y->ax[k].axis, 3, "transform axis", x->name);
			if (strcmp(cname(a, x->ax[k].coord), cname(b, y->ax[k].coord)))
				bad("%s: axis coordinate %s", x->name, cname(b, y->ax[k].coord));
			same_fn(&x->ax[k].fn, &y->ax[k].fn, "of a transform axis", x->name);
		}
	}
	for (i = 0; i < a->ncoord; i++) {
		const msk_coord *x = &a->coord[i], *y;
		int j = msk_model_coord(b, x->name);
		if (j < 0) { bad("%s: coordinate %s missing", x->name, ""); continue; }
		y = &b->coord[j];
		SAME(x->type, y->type, "type", x->name);
		SAME(x->lo, y->lo, "range", x->name);
		SAME(x->hi, y->hi, "range", x->name);
		SAME(x->def, y->def, "default", x->name);
		SAME(x->locked, y->locked, "locked", x->name);
		SAME(x->clamped, y->clamped, "clamped", x->name);
		if (strcmp(a->joint[x->joint].name, b->joint[y->joint].name)) bad("%s: joint %s", x->name, b->joint[y->joint].name);
		if (strcmp(cname(a, x->indep), cname(b, y->indep))) bad("%s: follows %s", x->name, cname(b, y->indep));
		if (x->indep >= 0) same_fn(&x->couple, &y->couple, "of the coupler", x->name);
	}
	for (i = 0; i < a->nwrap; i++) {
		const msk_wrap *x = &a->wrap[i], *y;
		int j = msk_model_wrapobj(b, x->name);
		if (j < 0) { bad("%s: wrap %s missing", x->name, ""); continue; }
		y = &b->wrap[j];
		SAME(x->type, y->type, "type", x->name);
		if (strcmp(bname(a, x->body), bname(b, y->body))) bad("%s: body %s", x->name, bname(b, y->body));
		same_v(x->trans, y->trans, 3, "translation", x->name);
		same_v(x->rot, y->rot, 3, "rotation", x->name);
		same_v(x->dim, y->dim, x->type == MSK_WRAP_ELLIPSOID ? 3 : x->type == MSK_WRAP_SPHERE ? 1 : 2, "size", x->name);
		SAME(x->quad_axis, y->quad_axis, "quadrant", x->name);
		if (x->quad_axis >= 0) SAME(x->quad_sign, y->quad_sign, "quadrant", x->name);
		SAME(x->active, y->active, "active", x->name);
	}
	for (i = 0; i < a->nmus; i++) {
		const msk_muscle *x = &a->mus[i], *y;
		int j = msk_model_muscle(b, x->name);
		if (j < 0) { bad("%s: muscle %s missing", x->name, ""); continue; }
		y = &b->mus[j];
		if (strcmp(x->base, y->base) || x->side != y->side) bad("%s: base or side %s", x->name, y->base);
		SAME(x->placeholder, y->placeholder, "placeholder", x->name);
		SAME(x->f0, y->f0, "F0", x->name);
		SAME(x->lopt, y->lopt, "lopt", x->name);
		SAME(x->lts, y->lts, "lts", x->name);
		SAME(x->alpha0, y->alpha0, "pennation", x->name);
		SAME(x->lmt_max, y->lmt_max, "lmt_max", x->name);
		SAME(x->mass, y->mass, "mass", x->name);
		SAME(x->pcsa, y->pcsa, "pcsa", x->name);
		SAME(x->vmax, y->vmax, "vmax", x->name);
		SAME(x->tau_act, y->tau_act, "tau_act", x->name);
		SAME(x->tau_deact, y->tau_deact, "tau_deact", x->name);
		SAME(x->amin, y->amin, "amin", x->name);
		SAME(x->damping, y->damping, "damping", x->name);
		SAME(x->slow_frac, y->slow_frac, "slow_frac", x->name);
		SAME(x->recruit, y->recruit, "recruit", x->name);
		SAME(x->u_rec, y->u_rec, "u_rec", x->name);
		SAME(x->np, y->np, "path point count", x->name);
		SAME(x->nw, y->nw, "path wrap count", x->name);
		if (x->np == y->np) same_points(a, b, x->p0, y->p0, x->np, x->name);
		if (x->nw == y->nw) same_wraps(a, b, x->w0, y->w0, x->nw, x->name);
	}
	for (i = 0; i < a->nlig; i++) {
		const msk_ligament *x = &a->lig[i], *y;
		int j = msk_model_ligament(b, x->name);
		if (j < 0) { bad("%s: ligament %s missing", x->name, ""); continue; }
		y = &b->lig[j];
		SAME(x->k, y->k, "k", x->name);
		SAME(x->lr, y->lr, "lr", x->name);
		SAME(x->er, y->er, "er", x->name);
		SAME(x->l0 > 0 ? x->l0 : msk_lig_l0(x->lr, x->er), y->l0, "l0", x->name);
		SAME(x->el > 0 ? x->el : 0.03, y->el, "el", x->name);
		SAME(x->damping, y->damping, "damping", x->name);
		SAME(x->np, y->np, "path point count", x->name);
		SAME(x->nw, y->nw, "path wrap count", x->name);
		if (x->np == y->np) same_points(a, b, x->p0, y->p0, x->np, x->name);
		if (x->nw == y->nw) same_wraps(a, b, x->w0, y->w0, x->nw, x->name);
	}
	for (i = 0; i < a->nmark; i++) {
		const msk_marker *x = &a->mark[i];
		int j = msk_model_marker(b, x->name);
		if (j < 0) { bad("%s: marker %s missing", x->name, ""); continue; }
		if (strcmp(bname(a, x->body), bname(b, b->mark[j].body))) bad("%s: body %s", x->name, "");
		same_v(x->loc, b->mark[j].loc, 3, "location", x->name);
		SAME(x->fixed, b->mark[j].fixed, "fixed", x->name);
	}
	for (i = 0; i < a->nsphere; i++) {
		const msk_csphere *x = &a->sphere[i], *y = NULL;
		for (k = 0; k < b->nsphere; k++)
			if (!strcmp(b->sphere[k].name, x->name)) y = &b->sphere[k];
		if (!y) { bad("%s: contact sphere %s missing", x->name, ""); continue; }
		if (strcmp(bname(a, x->body), bname(b, y->body))) bad("%s: body %s", x->name, "");
		same_v(x->loc, y->loc, 3, "centre", x->name);
		SAME(x->r, y->r, "radius", x->name);
		if (memcmp(&x->par, &y->par, sizeof x->par)) bad("%s: contact parameters differ%s", x->name, "");
	}
	for (i = 0; i < a->ngroup; i++) {
		const msk_group *x = &a->group[i];
		int j = msk_model_group(b, x->name);
		if (j < 0 || b->group[j].n != x->n) { bad("%s: group %s", x->name, "missing or of another size"); continue; }
		for (k = 0; k < x->n; k++)
			if (strcmp(a->mus[x->mus[k]].name, b->mus[b->group[j].mus[k]].name)) bad("%s: member %s", x->name, "");
	}
	return nbad;
}

/* moment arms of every muscle and ligament about every free coordinate at
 * nposture random postures (inside the ranges, seeded): the largest
 * |difference| in metres, the number compared in *count */
static double ma_diff(const msk_model *a, const msk_model *b, int nposture, long *count)
{
	double *qa = malloc(sizeof *qa * (size_t)a->ncoord), *qb = malloc(sizeof *qb * (size_t)b->ncoord), worst = 0;
	unsigned long s = 12345;
	int p, i, c, kind;
	*count = 0;
	if (!qa || !qb) { free(qa); free(qb); return INFINITY; }
	for (p = 0; p < nposture; p++) {
		msk_model_default_q(a, qa);
		for (i = 0; i < a->ncoord; i++) {
			const msk_coord *co = &a->coord[i];
			double lo = co->lo < -PI ? -PI : co->lo, hi = co->hi > PI ? PI : co->hi;
			s = s * 6364136223846793005UL + 1442695040888963407UL;
			if (co->indep < 0 && !co->locked && p > 0) qa[i] = lo + (hi - lo) * (double)(s >> 11) / 9007199254740992.0;
		}
		msk_model_couple(a, qa);
		for (i = 0; i < b->ncoord; i++) qb[i] = qa[msk_model_coord(a, b->coord[i].name)];
		for (kind = 0; kind < 2; kind++)
			for (i = 0; i < (kind ? a->nlig : a->nmus); i++) {
				const char *nm = kind ? a->lig[i].name : a->mus[i].name;
				int ib = kind ? msk_model_ligament(b, nm) : msk_model_muscle(b, nm);
				for (c = 0; c < a->ncoord; c++) {
					double ra, rb;
					int cb = msk_model_coord(b, a->coord[c].name);
					if (a->coord[c].indep >= 0 || a->coord[c].locked) continue;
					if (!msk_path_crosses(a, kind, i, c)) continue;
					ra = msk_path_moment_arm(a, kind, i, c, qa);
					rb = msk_path_moment_arm(b, kind, ib, cb, qb);
					if (!isfinite(ra) && !isfinite(rb)) continue;   /* NaN in both (OpenSim's too) */
					if (!(fabs(ra - rb) <= worst)) worst = fabs(ra - rb);
					if (isnan(ra - rb)) worst = INFINITY;
					(*count)++;
				}
			}
	}
	free(qa); free(qb);
	return worst;
}

static int only_thelen_notes(const msk_osim_report *r)
{
	int i;
	for (i = 0; i < r->n; i++)
		if (strncmp(r->line[i], "not mapped:", 11) || strstr(r->line[i], "Muscle/") == NULL ||
		    strstr(r->line[i], "Thelen2003Muscle/") == NULL) {
			printf("# importer: %s\n", r->line[i]);
			return 0;
		}
	return 1;
}

static int has(const msk_msgs *w, const char *s)
{
	int i;
	for (i = 0; i < w->n; i++)
		if (strstr(w->line[i], s)) return 1;
	return 0;
}

/* export a, import it back into *b; 0 or the failing code */
static int round_trip(const msk_model *a, msk_model **b, msk_msgs *xrep, msk_osim_report *irep, int *version)
{
	char *buf = NULL;
	size_t len = 0;
	msk_err err;
	int rc = msk_osim_export_buf(a, "export.osim", &buf, &len, xrep, &err);
	*b = NULL;
	if (rc) { printf("# export: %s\n", err.msg); return rc; }
	rc = msk_osim_import_buf(buf, len, "export.osim", b, irep, &err);
	if (rc) printf("# import: %s:%ld: %s\n", err.file, err.line, err.msg);
	*version = irep->version;
	free(buf);
	return rc;
}

static void test_default(void)
{
	char path[1024];
	msk_model *a = NULL, *b = NULL;
	msk_msgs xrep = { 0 };
	msk_osim_report irep;
	msk_err err;
	int rc, version = 0;
	long n = 0;
	double worst;
	memset(&irep, 0, sizeof irep);
	snprintf(path, sizeof path, "%s/models/default", msk_sharedir());
	rc = msk_model_build(path, &a, NULL, &err);
	ok(rc == 0, "default model built (%s)", rc ? err.msg : "ok");
	if (rc) return;
	rc = round_trip(a, &b, &xrep, &irep, &version);
	ok(rc == 0, "default model: exported and imported back");
	if (!rc) {
		ok(version == 40000, "OpenSimDocument Version 40000 (got %d)", version);
		ok(only_thelen_notes(&irep), "the importer reports only the Thelen2003Muscle curve constants (%d lines)", irep.n);
		ok(compare(a, b) == 0, "default model: every parameter equal after the round trip (%d differ%s%s)",
		   nbad, nbad ? ": " : "", first);
		ok(a->nsphere == 12 && b->nsphere == 12 && a->nmark > 0, "12 contact spheres and %d markers carried", a->nmark);
		worst = ma_diff(a, b, 8, &n);
		ok(n > 1000 && worst <= 1e-8, "default model: %ld moment arms (every muscle and ligament x free coordinate it "
		   "crosses, 8 postures) within 1e-6 cm: worst %.3g cm", n, worst * 100);
		ok(has(&xrep, "wrapping of every crossing segment") && has(&xrep, "fibre damping") &&
		   has(&xrep, "FES recruitment") && has(&xrep, "passive joint moments"),
		   "exporter reports what OpenSim cannot hold (%d lines)", xrep.n);
	}
	msk_model_free(b);
	msk_osim_report_clear(&irep);
	msk_msgs_clear(&xrep);

	/* bad input: NaN parameter, unwritable path */
	{
		double keep = a->body[3].mass;
		char dir[] = "/tmp/msk_export_XXXXXX", file[64];
		struct stat st;
		a->body[3].mass = NAN;
		memset(&err, 0, sizeof err);
		rc = msk_osim_export(a, "/tmp/never_written.osim", NULL, &err);
		ok(rc == MSK_ERANGE && strstr(err.msg, a->body[3].name) && stat("/tmp/never_written.osim", &st) != 0,
		   "NaN body mass: MSK_ERANGE naming the body, no file (%s)", err.msg);
		a->body[3].mass = keep;
		if (mkdtemp(dir)) {
			snprintf(file, sizeof file, "%s/no/such/dir.osim", dir);
			rc = msk_osim_export(a, file, NULL, &err);
			ok(rc < 0 && stat(file, &st) != 0, "unwritable path: error %d (%s), no file", rc, err.msg);
			snprintf(file, sizeof file, "%s/ok.osim", dir);
			rc = msk_osim_export(a, file, NULL, &err);
			ok(rc == 0 && stat(file, &st) == 0 && st.st_size > 100000, "written to a file (%ld bytes)", (long)st.st_size);
			unlink(file);
			rmdir(dir);
		}
	}
	msk_model_free(a);
}

/* an .osim file: import, export, import again, against the first import */
static void test_file(const char *path, const char *label, int nposture)
{
	msk_model *a = NULL, *b = NULL;
	msk_msgs xrep = { 0 };
	msk_osim_report r1, r2;
	msk_err err;
	struct stat st;
	int rc, version = 0;
	long n = 0;
	double worst;
	memset(&r1, 0, sizeof r1);
	memset(&r2, 0, sizeof r2);
	if (stat(path, &st)) {
		printf("ok %d - # SKIP no %s (%s round trip)\n", ++tap_n, path, label);
		return;
	}
	rc = msk_osim_import(path, &a, &r1, &err);
	ok(rc == 0, "%s imported", label);
	if (rc) return;
	rc = round_trip(a, &b, &xrep, &r2, &version);
	ok(rc == 0 && version == 40000, "%s: exported (Version 40000) and imported back", label);
	if (!rc) {
		ok(compare(a, b) == 0, "%s: every parameter equal after import, export, import (%d differ%s%s)",
		   label, nbad, nbad ? ": " : "", first);
		worst = ma_diff(a, b, nposture, &n);
		ok(n > 20 && worst <= 1e-8, "%s: %ld moment arms within 1e-6 cm of the first import: worst %.3g cm",
		   label, n, worst * 100);
	}
	msk_model_free(a);
	msk_model_free(b);
	msk_osim_report_clear(&r1);
	msk_osim_report_clear(&r2);
	msk_msgs_clear(&xrep);
}

/* the project's small 4.x test model: offset frames, moving points, a
 * Millard muscle, a Blankevoort ligament, a cylinder in an offset frame */
static void test_leg4x(void)
{
	const char *e = getenv("MSK_TESTDATA");
	char path[1024];
	if (e) snprintf(path, sizeof path, "%s/leg4x.osim", e);
	else snprintf(path, sizeof path, "%s/../tests/data/osim/leg4x.osim", msk_sharedir());
	test_file(path, "leg4x.osim", 20);
}

static void test_shared(void)
{
	char path[1024];
	snprintf(path, sizeof path, "%s/../../shared/reference/opensim/Arnold2010_pelvisFixed.osim", msk_sharedir());
	test_file(path, "Arnold 2010", 8);
	snprintf(path, sizeof path, "%s/../../shared/reference/opensim/gait2392_thelen2003muscle.osim", msk_sharedir());
	test_file(path, "gait2392 (moving and conditional points)", 8);
}

int main(void)
{
	test_default();
	test_leg4x();
	test_shared();
	return tap_done();
}
