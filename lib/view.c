/* SPDX-License-Identifier: BSD-2-Clause */
/* view.c -- the viewer's frames and page (msk_view.h): body transforms and
 * resolved paths from the library's kinematics, written into one HTML file
 * with three.js and the player (view_page.h) inside it. */
#include "msk_view.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "view_page.h"   /* view_page_js: lib/view_page.js as a C string (Makefile) */

static const char view_page_head[] =
	"<style>html,body{margin:0;height:100%;overflow:hidden;font:13px sans-serif}"
	"#view{position:absolute;inset:0}"
	"#bar{position:absolute;left:0;right:0;bottom:0;padding:6px;background:rgba(255,255,255,.85);"
	"display:flex;gap:8px;align-items:center;flex-wrap:wrap}"
	"#scrub{flex:1;min-width:200px}#info{position:absolute;left:8px;top:6px;background:rgba(255,255,255,.8)}"
	"#status{display:none}</style>\n";
static const char view_page_body[] =
	"<div id=\"view\"></div><div id=\"info\"><span id=\"time\"></span> <span id=\"fps\"></span>"
	"<div id=\"picked\"></div></div>\n"
	"<div id=\"bar\"><button id=\"play\">play</button><input id=\"scrub\" type=\"range\" min=\"0\" value=\"0\">"
	"<label>speed <select id=\"speed\"><option>0.1</option><option>0.25</option><option>0.5</option>"
	"<option selected>1</option><option>2</option><option>4</option></select></label>"
	"<label>colour <select id=\"colour\"><option value=\"act\">activation</option>"
	"<option value=\"force\">force / F0</option><option value=\"none\">none</option></select></label>"
	"<label><input id=\"axes\" type=\"checkbox\"> joint frames</label>"
	"<label>muscle <select id=\"muscle\"><option value=\"-1\">(pick)</option></select></label></div>\n"
	"<pre id=\"status\">{}</pre>\n";

#define PI MSK_PI

static double nrm3(const double a[3]) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

int msk_view_shapes(const msk_model *m, msk_view_shape *s, int max)
{
	int b, j, n = 0;
	const double rho = 1000;
	for (b = 1; b < m->nbody; b++) {
		int nch = 0;
		double mass = m->body[b].mass > 0 ? m->body[b].mass : 0.1;
		for (j = 0; j < m->njoint; j++)
			if (m->joint[j].parent == b && nrm3(m->joint[j].p_loc) > 1e-3) nch++;
		if (nch) {
			for (j = 0; j < m->njoint; j++) {
				double L = nrm3(m->joint[j].p_loc), r;
				if (m->joint[j].parent != b || L <= 1e-3) continue;
				r = 0.45 * sqrt(mass / nch / (rho * PI * L));
				if (r > 0.3 * L) r = 0.3 * L;
				if (r < 0.008) r = 0.008;
				if (n < max) {
					s[n].body = b;
					memset(s[n].a, 0, sizeof s[n].a);
					memcpy(s[n].b, m->joint[j].p_loc, sizeof s[n].b);
					s[n].r = r;
				}
				n++;
			}
		} else {
			double L = 2 * nrm3(m->body[b].com), r;
			if (n < max) {
				s[n].body = b;
				memset(s[n].a, 0, sizeof s[n].a);
				if (L > 0.02) {
					for (j = 0; j < 3; j++) s[n].b[j] = 2 * m->body[b].com[j];
					r = 0.45 * sqrt(mass / (rho * PI * L));
					if (r > 0.3 * L) r = 0.3 * L;
				} else {
					memset(s[n].b, 0, sizeof s[n].b);
					r = 0.6 * cbrt(3 * mass / (4 * PI * rho));
				}
				s[n].r = r < 0.008 ? 0.008 : r;
			}
			n++;
		}
	}
	return n < max ? n : max;
}

void msk_view_free(msk_view *v)
{
	if (!v) return;
	free(v->t); free(v->X); free(v->np); free(v->P); free(v->len);
	free(v->act); free(v->force); free(v->shape); free(v->grf);
	free(v);
}

int msk_view_new(const msk_model *m, msk_view **out, msk_err *err)
{
	msk_view *v = calloc(1, sizeof *v);
	*out = NULL;
	if (!v) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	v->m = m;
	v->nel = m->nmus + m->nlig;
	{
		/* count: shapes per body is at most njoint + 1 */
		int max = m->nbody + m->njoint + 1;
		v->shape = calloc((size_t)max, sizeof *v->shape);
		if (!v->shape) { free(v); return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); }
		v->nshape = msk_view_shapes(m, v->shape, max);
	}
	*out = v;
	return 0;
}

static int grow(void **p, long *cap, long need, size_t elem, long per)
{
	void *q;
	long c = *cap ? *cap : 64;
	if (need <= *cap) return 0;
	while (c < need) c *= 2;
	(void)per;
	q = realloc(*p, (size_t)c * elem);
	if (!q) return -1;
	*p = q;
	return 0;
}

int msk_view_add(msk_view *v, double t, const double *q, const double *act,
                 const double *force, msk_err *err)
{
	return msk_view_add_root(v, t, q, -1, NULL, act, force, err);
}

int msk_view_add_root(msk_view *v, double t, const double *q, int root, const msk_pose *X_root,
                      const double *act, const double *force, msk_err *err)
{
	const msk_model *m = v->m;
	msk_pose *pose;
	msk_path path;
	long k = v->n;
	int b, e, i, rc;
	if (k >= v->cap) {
		long c = v->cap ? 2 * v->cap : 64;
		double *nt = realloc(v->t, (size_t)c * sizeof *nt);
		float *nX, *nl, *na, *nf;
		unsigned short *nn;
		if (!nt) goto oom;
		v->t = nt;
		if (!(nX = realloc(v->X, (size_t)c * m->nbody * 12 * sizeof *nX))) goto oom;
		v->X = nX;
		if (!(nn = realloc(v->np, (size_t)c * (v->nel ? v->nel : 1) * sizeof *nn))) goto oom;
		v->np = nn;
		if (!(nl = realloc(v->len, (size_t)c * (v->nel ? v->nel : 1) * sizeof *nl))) goto oom;
		v->len = nl;
		if (!(na = realloc(v->act, (size_t)c * (m->nmus ? m->nmus : 1) * sizeof *na))) goto oom;
		v->act = na;
		if (!(nf = realloc(v->force, (size_t)c * (m->nmus ? m->nmus : 1) * sizeof *nf))) goto oom;
		v->force = nf;
		v->cap = c;
	}
	pose = malloc((size_t)m->nbody * sizeof *pose);
	if (!pose) goto oom;
	msk_kin_poses(m, q, pose);
	if (root > 0 && root < m->nbody && X_root) {
		/* the whole skeleton moved rigidly so that the root is at X_root */
		msk_pose Wi, C, Y;
		msk_pose_inv(&pose[root], &Wi);
		msk_pose_mul(X_root, &Wi, &C);
		for (b = 1; b < m->nbody; b++) { msk_pose_mul(&C, &pose[b], &Y); pose[b] = Y; }
	}
	v->t[k] = t;
	for (b = 0; b < m->nbody; b++) {
		float *X = v->X + (k * m->nbody + b) * 12;
		for (i = 0; i < 9; i++) X[i] = (float)pose[b].R[i];
		for (i = 0; i < 3; i++) X[9 + i] = (float)pose[b].p[i];
	}
	for (e = 0; e < v->nel; e++) {
		int kind = e < m->nmus ? 0 : 1, idx = e < m->nmus ? e : e - m->nmus;
		if ((rc = msk_path_eval(m, kind, idx, q, pose, &path)) < 0) {
			free(pose);
			return msk_err_set(err, rc, "", 0, 0, "path of %s '%s': evaluation failed at t = %g s",
			                   kind ? "ligament" : "muscle", kind ? m->lig[idx].name : m->mus[idx].name, t);
		}
		if (grow((void **)&v->P, &v->cappt, v->npt + path.n, 3 * sizeof *v->P, 3)) { free(pose); goto oom; }
		for (i = 0; i < path.n; i++) {
			v->P[(v->npt + i) * 3 + 0] = (float)path.x[i][0];
			v->P[(v->npt + i) * 3 + 1] = (float)path.x[i][1];
			v->P[(v->npt + i) * 3 + 2] = (float)path.x[i][2];
		}
		v->npt += path.n;
		v->np[k * v->nel + e] = (unsigned short)path.n;
		v->len[k * v->nel + e] = (float)path.length;
	}
	for (i = 0; i < m->nmus; i++) {
		v->act[k * m->nmus + i] = act ? (float)act[i] : 0;
		v->force[k * m->nmus + i] = force ? (float)force[i] : 0;
	}
	v->n++;
	free(pose);
	return 0;
oom:
	return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
}

int msk_view_set_grf(msk_view *v, const double *grf, msk_err *err)
{
	long k = v->n - 1;
	int i;
	if (k < 0) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "no frame");
	if (!v->grf || v->ngrf_cap < v->cap) {
		float *g = realloc(v->grf, (size_t)v->cap * 12 * sizeof *g);
		if (!g) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
		v->grf = g;
		v->ngrf_cap = v->cap;
	}
	for (i = 0; i < 12; i++) v->grf[k * 12 + i] = (float)grf[i];
	v->has_grf = 1;
	return 0;
}

static int model_element(const msk_model *m, const char *el)
{
	int i;
	for (i = 0; i < m->nsphere; i++)
		if (!strcmp(m->sphere[i].name, el)) return 1;
	return msk_model_coord(m, el) >= 0 || msk_model_muscle(m, el) >= 0 || msk_model_ligament(m, el) >= 0
	       || msk_model_joint(m, el) >= 0 || msk_model_body(m, el) >= 0;
}

/* OpenSim's external-load column of a foot (simulate -G): "r_ground_force_vx"
 * -> 0..2, "..._force_px" -> 3..5, "..._torque_x" -> 6..8, side 0 r / 1 l;
 * -1 when nm is none of them */
static int grf_column(const char *nm, int *side)
{
	static const char *kind[3] = { "ground_force_v", "ground_force_p", "ground_torque_" };
	int k;
	if ((nm[0] != 'r' && nm[0] != 'l') || nm[1] != '_') return -1;
	*side = nm[0] == 'l';
	for (k = 0; k < 3; k++) {
		size_t l = strlen(kind[k]);
		if (!strncmp(nm + 2, kind[k], l) && nm[2 + l] >= 'x' && nm[2 + l] <= 'z' && !nm[3 + l])
			return 3 * k + nm[2 + l] - 'x';
	}
	return -1;
}

/* column c of t belongs to an element of m: "<name>.<what>" or a state path */
static int model_column(const msk_tab *t, const msk_model *m, int c)
{
	const char *nm = t->name[c], *d = strrchr(nm, '.');
	char el[MSK_NAME];
	int side;
	if (!strcmp(nm, "time") || msk_model_coord(m, nm) >= 0 || grf_column(nm, &side) >= 0) return 1;
	{
		/* a free root's coordinates: <body>_tilt ... _tz */
		static const char *suf[6] = { "_tilt", "_list", "_rotation", "_tx", "_ty", "_tz" };
		int j;
		for (j = 0; j < 6; j++) {
			size_t l = strlen(nm), ls = strlen(suf[j]);
			if (l > ls && l - ls < sizeof el && !strcmp(nm + l - ls, suf[j])) {
				memcpy(el, nm, l - ls);
				el[l - ls] = 0;
				if (msk_model_body(m, el) > 0) return 1;
			}
		}
	}
	if (d && d > nm && (size_t)(d - nm) < sizeof el) {
		memcpy(el, nm, (size_t)(d - nm));
		el[d - nm] = 0;
		if (model_element(m, el)) return 1;
	}
	if (!strncmp(nm, "/jointset/", 10) || !strncmp(nm, "/forceset/", 10)) {
		const char *e = strrchr(nm, '/'), *b = e;
		while (b > nm && b[-1] != '/') b--;
		if (e > b && (size_t)(e - b) < sizeof el) {
			memcpy(el, b, (size_t)(e - b));
			el[e - b] = 0;
			if (model_element(m, el)) return 1;
		}
	}
	return 0;
}

int msk_view_from_tab(const msk_tab *t, const msk_model *m, msk_view **out,
                      msk_msgs *warn, msk_err *err)
{
	msk_motion *mo = NULL;
	msk_view *v = NULL;
	int c, i, nun = 0, *fcol = NULL, rc, gcol[12], ng = 0, root = -1, rcol[6];
	double rfac[6];
	char list[400] = "";
	double *force = NULL, *act = NULL;
	long k;
	*out = NULL;
	for (c = 0; c < t->ncol; c++) {
		if (model_column(t, m, c)) continue;
		if (nun < 12 && strlen(list) + strlen(t->name[c]) + 6 < sizeof list)
			snprintf(list + strlen(list), sizeof list - strlen(list), "%s'%s'", nun ? ", " : "", t->name[c]);
		nun++;
	}
	if (nun)
		return msk_err_set(err, MSK_ENOTFOUND, t->file, t->hdr_line, 0,
		                   "%d column%s match%s nothing in model '%s': %s%s", nun, nun > 1 ? "s" : "",
		                   nun > 1 ? "" : "es", m->name, list, nun > 12 ? ", ..." : "");
	if ((rc = msk_motion_from_tab(t, m, 0, &mo, warn, err)) < 0) return rc;
	{
		int any = 0;
		for (i = 0; i < m->ncoord; i++) any |= mo->col[i] >= 0;
		if (!any) {
			msk_motion_free(mo);
			return msk_err_set(err, MSK_ENOTFOUND, t->file, t->hdr_line, 0,
			                   "no column is a coordinate of model '%s'", m->name);
		}
	}
	/* msk_motion's warning lists the output columns (.force, ...) it does not
	 * use; they are the viewer's (checked above), so drop that line */
	if (warn && warn->n) {
		for (i = 0; i < warn->n; i++)
			if (strstr(warn->line[i], "not in the model, not used")) {
				free(warn->line[i]);
				memmove(warn->line + i, warn->line + i + 1, (size_t)(warn->n - i - 1) * sizeof *warn->line);
				warn->n--;
				i--;
			}
	}
	fcol = malloc((size_t)(m->nmus + 1) * sizeof *fcol);
	force = calloc((size_t)m->nmus + 1, sizeof *force);
	act = calloc((size_t)m->nmus + 1, sizeof *act);
	if (!fcol || !force || !act) { rc = msk_err_set(err, MSK_ENOMEM, t->file, 0, 0, "out of memory"); goto done; }
	if ((rc = msk_view_new(m, &v, err)) < 0) goto done;
	for (i = 0; i < m->nmus; i++) {
		char nm[MSK_NAME + 16];
		snprintf(nm, sizeof nm, "%s.force", m->mus[i].name);
		fcol[i] = msk_tab_col(t, nm);
		if (fcol[i] < 0) {
			snprintf(nm, sizeof nm, "/forceset/%s/force", m->mus[i].name);
			fcol[i] = msk_tab_col(t, nm);
		}
		if (fcol[i] >= 0) v->has_force = 1;
	}
	v->has_act = mo->act != NULL;
	/* the feet's ground reactions: force and centre of pressure, both feet */
	for (i = 0; i < 12; i++) gcol[i] = -1;
	for (c = 0; c < t->ncol; c++) {
		int side, g = grf_column(t->name[c], &side);
		if (g >= 0 && g < 6 && gcol[side * 6 + g] < 0) { gcol[side * 6 + g] = c; ng++; }
	}
	if (ng && ng < 12 && warn)
		msk_msgs_add(warn, "%s: %d of the 12 ground-reaction columns (r_/l_ground_force_v*, _p*): the arrows are not drawn",
		             t->file, ng);
	/* a free root (simulate -F): <body>_tilt, _list, _rotation (z-x-y
	 * body-fixed, msk_sim_angles_zxy), _tx, _ty, _tz (ground) */
	for (c = 1; c < m->nbody && root < 0; c++) {
		static const char *suf[6] = { "tilt", "list", "rotation", "tx", "ty", "tz" };
		int j, n6 = 0;
		for (j = 0; j < 6; j++) {
			char nm[MSK_NAME + 16];
			snprintf(nm, sizeof nm, "%s_%s", m->body[c].name, suf[j]);
			rcol[j] = msk_tab_col(t, nm);
			if (rcol[j] >= 0 && msk_unit_factor(t->unit[rcol[j]], MSK_Q_ANY, &rfac[j]) < 0) rfac[j] = 1;
			n6 += rcol[j] >= 0;
		}
		if (n6 == 6) root = c;
		else if (n6)
			{ rc = msk_err_set(err, MSK_ENOTFOUND, t->file, t->hdr_line, 0, "%d of the 6 columns of %s's free root (%s_tilt ... _tz)", n6, m->body[c].name, m->body[c].name); goto done; }
	}
	for (k = 0; k < mo->n; k++) {
		msk_pose XR;
		if (root > 0) {
			double a[6], Rz[9], Rx[9], Ry[9], T[9];
			static const double ez[3] = { 0, 0, 1 }, ex[3] = { 1, 0, 0 }, ey[3] = { 0, 1, 0 };
			int j;
			for (j = 0; j < 6; j++) {
				if ((rc = msk_tab_num(t, k, rcol[j], 0, &a[j], err)) < 0) goto done;
				a[j] *= rfac[j];
			}
			msk_rot_axis(ez, a[0], Rz); msk_rot_axis(ex, a[1], Rx); msk_rot_axis(ey, a[2], Ry);
			msk_m3_mul(Rz, Rx, T);
			msk_m3_mul(T, Ry, XR.R);
			for (j = 0; j < 3; j++) XR.p[j] = a[3 + j];
		}
		for (i = 0; i < m->nmus; i++) {
			force[i] = 0;
			if (fcol[i] >= 0 && (rc = msk_tab_num(t, k, fcol[i], 0, &force[i], err)) < 0) goto done;
			act[i] = mo->act ? mo->act[k * m->nmus + i] : 0;
		}
		if ((rc = msk_view_add_root(v, mo->t[k], mo->q + k * m->ncoord, root, root > 0 ? &XR : NULL, act, force, err)) < 0) {
			err->line = mo->line[k];
			snprintf(err->file, sizeof err->file, "%s", t->file);
			goto done;
		}
		if (ng == 12) {
			double g[12];
			for (i = 0; i < 12; i++)
				if ((rc = msk_tab_num(t, k, gcol[i], 0, &g[i], err)) < 0) goto done;
			if ((rc = msk_view_set_grf(v, g, err)) < 0) goto done;
		}
	}
	rc = 0;
done:
	free(fcol); free(force); free(act);
	msk_motion_free(mo);
	if (rc < 0) { msk_view_free(v); return rc; }
	*out = v;
	return 0;
}

/* ---- path points packed (msk_view.h) ---- */
void msk_view_pack_free(msk_view_pack *pk)
{
	if (!pk) return;
	free(pk->org); free(pk->d);
	pk->org = NULL; pk->d = NULL;
}

int msk_view_pack_points(const msk_view *v, msk_view_pack *pk, msk_err *err)
{
	long k, p = 0, i;
	int e, a, nel = v->nel;
	long *poff = NULL, *pn = NULL;
	unsigned short *code = NULL;
	double ext = 0;
	memset(pk, 0, sizeof *pk);
	pk->org = malloc(((size_t)v->n * 3 + 1) * sizeof *pk->org);
	pk->d = malloc(((size_t)v->npt * 3 + 1) * sizeof *pk->d);
	code = malloc(((size_t)v->npt * 3 + 1) * sizeof *code);
	poff = calloc((size_t)nel + 1, sizeof *poff);
	pn = calloc((size_t)nel + 1, sizeof *pn);
	if (!pk->org || !pk->d || !code || !poff || !pn) {
		free(code); free(poff); free(pn);
		msk_view_pack_free(pk);
		return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	}
	/* each frame's origin and extent */
	for (k = 0; k < v->n; k++) {
		long np = 0;
		for (e = 0; e < nel; e++) np += v->np[k * nel + e];
		for (a = 0; a < 3; a++) {
			float lo = 0, hi = 0;
			for (i = 0; i < np; i++) {
				float x = v->P[(p + i) * 3 + a];
				if (!i || x < lo) lo = x;
				if (!i || x > hi) hi = x;
			}
			pk->org[k * 3 + a] = lo;
			if ((double)hi - lo > ext) ext = (double)hi - lo;
		}
		p += np;
	}
	pk->step = ext > 0 ? ext / 65534 : 1e-6;
	/* codes, their differences from the previous frame, the decoding error */
	p = 0;
	for (k = 0; k < v->n; k++) {
		for (e = 0; e < nel; e++) {
			long n = v->np[k * nel + e];
			for (i = 0; i < n; i++)
				for (a = 0; a < 3; a++) {
					long j = (p + i) * 3 + a;
					double o = pk->org[k * 3 + a], c = floor(((double)v->P[j] - o) / pk->step + 0.5), dx;
					unsigned short cs;
					if (c < 0) c = 0;
					if (c > 65534) c = 65534;
					cs = (unsigned short)c;
					code[j] = cs;
					pk->d[j] = k > 0 && i < pn[e] ? (unsigned short)(cs - code[(poff[e] + i) * 3 + a]) : cs;
					dx = fabs((double)(float)(o + cs * pk->step) - (double)v->P[j]);
					if (dx > pk->err) pk->err = dx;
				}
			poff[e] = p;
			pn[e] = n;
			p += n;
		}
	}
	free(code); free(poff); free(pn);
	return 0;
}

/* ---- page ---- */
static const char B64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/* n bytes as base64 in a JS string "..." */
static void put_b64(FILE *fp, const unsigned char *p, size_t n)
{
	size_t i;
	char q[4];
	fputc('"', fp);
	for (i = 0; i + 2 < n; i += 3) {
		unsigned v = (unsigned)p[i] << 16 | (unsigned)p[i + 1] << 8 | p[i + 2];
		q[0] = B64[v >> 18 & 63]; q[1] = B64[v >> 12 & 63]; q[2] = B64[v >> 6 & 63]; q[3] = B64[v & 63];
		fwrite(q, 1, 4, fp);
	}
	if (n - i == 1) {
		unsigned v = (unsigned)p[i] << 16;
		fprintf(fp, "%c%c==", B64[v >> 18 & 63], B64[v >> 12 & 63]);
	} else if (n - i == 2) {
		unsigned v = (unsigned)p[i] << 16 | (unsigned)p[i + 1] << 8;
		fprintf(fp, "%c%c%c=", B64[v >> 18 & 63], B64[v >> 12 & 63], B64[v >> 6 & 63]);
	}
	fputc('"', fp);
}

/* float32 array as little-endian bytes in base64 */
static void put_f32(FILE *fp, const float *x, size_t n)
{
	unsigned char buf[3 * 1024];
	size_t i, k = 0;
	/* chunks of 3072 bytes (a multiple of 3), joined by '+' in the page */
	for (i = 0; i < n; i++) {
		uint32_t u;
		memcpy(&u, &x[i], 4);
		buf[k++] = (unsigned char)u; buf[k++] = (unsigned char)(u >> 8);
		buf[k++] = (unsigned char)(u >> 16); buf[k++] = (unsigned char)(u >> 24);
		if (k == sizeof buf || i + 1 == n) {
			put_b64(fp, buf, k);
			k = 0;
			if (i + 1 < n) fputs("+", fp);
		}
	}
	if (n == 0) fputs("\"\"", fp);
}

static void put_u16(FILE *fp, const unsigned short *x, size_t n)
{
	unsigned char buf[3 * 1024];
	size_t i, k = 0;
	for (i = 0; i < n; i++) {
		buf[k++] = (unsigned char)x[i]; buf[k++] = (unsigned char)(x[i] >> 8);
		if (k == sizeof buf || i + 1 == n) {
			put_b64(fp, buf, k);
			k = 0;
			if (i + 1 < n) fputs("+", fp);
		}
	}
	if (n == 0) fputs("\"\"", fp);
}

static void put_str(FILE *fp, const char *s)
{
	fputc('"', fp);
	for (; *s; s++) {
		if (*s == '"' || *s == '\\') fprintf(fp, "\\%c", *s);
		else if (*s == '<') fputs("\\u003c", fp);
		else if ((unsigned char)*s < 32) fprintf(fp, "\\u%04x", *s);
		else fputc(*s, fp);
	}
	fputc('"', fp);
}

static void put_num(FILE *fp, double x)
{
	char b[40];
	msk_fmt_num(b, sizeof b, x);
	fputs(b, fp);
}

static int put_file(FILE *fp, const char *path, msk_err *err)
{
	FILE *in = fopen(path, "rb");
	char buf[8192];
	size_t n;
	if (!in) return msk_err_set(err, MSK_EIO, path, 0, 0, "cannot read three.js (Debian's libjs-three)");
	while ((n = fread(buf, 1, sizeof buf, in)) > 0) fwrite(buf, 1, n, fp);
	fclose(in);
	return 0;
}

/* the path points packed (msk_view_pack_points): the origins as float32,
 * the differences deflated (zlib; the page inflates them with the
 * browser's DecompressionStream) as their low bytes, then their high bytes */
static int put_packed(FILE *fp, const msk_view *v, msk_err *err)
{
	msk_view_pack pk;
	size_t n = (size_t)v->npt * 3, i;
	unsigned char *raw, *z;
	uLongf nz;
	int rc;
	char b[40];
	if ((rc = msk_view_pack_points(v, &pk, err)) < 0) return rc;
	raw = malloc(2 * n);
	nz = compressBound((uLong)(2 * n));
	z = malloc(nz);
	if (!raw || !z) {
		free(raw); free(z); msk_view_pack_free(&pk);
		return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	}
	for (i = 0; i < n; i++) { raw[i] = (unsigned char)pk.d[i]; raw[n + i] = (unsigned char)(pk.d[i] >> 8); }
	if (compress2(z, &nz, raw, (uLong)(2 * n), 6) != Z_OK) {
		free(raw); free(z); msk_view_pack_free(&pk);
		return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "zlib: out of memory");
	}
	/* the step with every digit: the page decodes with this very double */
	snprintf(b, sizeof b, "%.17g", pk.step);
	fprintf(fp, ",\npk:{step:%s,err:", b);
	put_num(fp, pk.err);
	fputs(",org:", fp);
	put_f32(fp, pk.org, (size_t)v->n * 3);
	fputs(",z:", fp);
	{
		/* in chunks of 3072 bytes joined by '+', as put_f32 */
		size_t o;
		for (o = 0; o < nz; o += 3072) {
			if (o) fputc('+', fp);
			put_b64(fp, z + o, nz - o < 3072 ? nz - o : 3072);
		}
	}
	fputc('}', fp);
	free(raw); free(z); msk_view_pack_free(&pk);
	return 0;
}

int msk_view_write_html(const msk_view *v, FILE *fp, const char *title, const char *three_js,
                        int live, msk_err *err)
{
	const msk_model *m = v->m;
	char orbit[1200];
	const char *sl;
	int i, rc;
	long k;
	double fmax = 0;
	snprintf(orbit, sizeof orbit, "%s", three_js);
	sl = strrchr(orbit, '/');
	snprintf(orbit + (sl ? sl - orbit + 1 : 0), sizeof orbit - (size_t)(sl ? sl - orbit + 1 : 0),
	         "examples/js/controls/OrbitControls.js");
	fputs("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>", fp);
	for (sl = title; *sl; sl++) {
		if (*sl == '<') fputs("&lt;", fp);
		else if (*sl == '&') fputs("&amp;", fp);
		else fputc(*sl, fp);
	}
	fputs("</title>\n", fp);
	fputs(view_page_head, fp);
	fputs("</head><body>\n", fp);
	fputs(view_page_body, fp);
	fputs("<script>\n", fp);
	if ((rc = put_file(fp, three_js, err)) < 0) return rc;
	fputs("\n</script>\n<script>\n", fp);
	{
		FILE *t = fopen(orbit, "rb");
		if (t) { fclose(t); if ((rc = put_file(fp, orbit, err)) < 0) return rc; }
	}
	fputs("\n</script>\n<script>\nvar MSK = {", fp);
	fprintf(fp, "live:%d,model:", live);
	put_str(fp, m->name);
	fputs(",bodies:[", fp);
	for (i = 0; i < m->nbody; i++) { if (i) fputc(',', fp); put_str(fp, m->body[i].name); }
	fputs("],muscles:[", fp);
	for (i = 0; i < m->nmus; i++) { if (i) fputc(',', fp); put_str(fp, m->mus[i].name); }
	fputs("],ligaments:[", fp);
	for (i = 0; i < m->nlig; i++) { if (i) fputc(',', fp); put_str(fp, m->lig[i].name); }
	fputs("],f0:[", fp);
	for (i = 0; i < m->nmus; i++) { if (i) fputc(',', fp); put_num(fp, m->mus[i].f0); }
	fputs("],joints:[", fp);
	for (i = 0; i < m->njoint; i++) {
		if (i) fputc(',', fp);
		fprintf(fp, "[%d,%d]", m->joint[i].parent, m->joint[i].child);
	}
	fputs("],shapes:[", fp);
	for (i = 0; i < v->nshape; i++) {
		const msk_view_shape *s = &v->shape[i];
		int j;
		if (i) fputc(',', fp);
		fprintf(fp, "[%d", s->body);
		for (j = 0; j < 3; j++) { fputc(',', fp); put_num(fp, s->a[j]); }
		for (j = 0; j < 3; j++) { fputc(',', fp); put_num(fp, s->b[j]); }
		fputc(',', fp);
		put_num(fp, s->r);
		fputc(']', fp);
	}
	/* contact spheres: body, centre in its frame, radius */
	fputs("],spheres:[", fp);
	for (i = 0; i < m->nsphere; i++) {
		const msk_csphere *c = &m->sphere[i];
		int j;
		if (i) fputc(',', fp);
		fputc('[', fp);
		put_str(fp, c->name);
		fprintf(fp, ",%d", c->body);
		for (j = 0; j < 3; j++) { fputc(',', fp); put_num(fp, c->loc[j]); }
		fputc(',', fp);
		put_num(fp, c->r);
		fputc(']', fp);
	}
	fputs("],scene:", fp);
	if (v->scene) {
		/* the floor: a point and its normal; each box: centre, edge
		 * lengths, its axes in ground (the columns of R, row-major) */
		const msk_scene *sc = v->scene;
		int j;
		fputs("{p0:[", fp);
		for (j = 0; j < 3; j++) { if (j) fputc(',', fp); put_num(fp, sc->p0[j]); }
		fputs("],n:[", fp);
		for (j = 0; j < 3; j++) { if (j) fputc(',', fp); put_num(fp, sc->n[j]); }
		fputs("],boxes:[", fp);
		for (i = 0; i < sc->nbox; i++) {
			const msk_scene_box *bx = &sc->box[i];
			if (i) fputc(',', fp);
			fputc('[', fp);
			for (j = 0; j < 3; j++) { if (j) fputc(',', fp); put_num(fp, bx->c[j]); }
			for (j = 0; j < 3; j++) { fputc(',', fp); put_num(fp, bx->size[j]); }
			for (j = 0; j < 9; j++) { fputc(',', fp); put_num(fp, bx->R[j]); }
			fputc(']', fp);
		}
		fputs("]}", fp);
	} else
		fputs("null", fp);
	fprintf(fp, ",hasAct:%d,hasForce:%d,hasGrf:%d,n:%ld,nel:%d,\nt:[", v->has_act, v->has_force,
	        v->has_grf, v->n, v->nel);
	for (k = 0; k < v->n; k++) { if (k) fputc(',', fp); put_num(fp, v->t[k]); }
	for (k = 0; k < v->n * m->nmus; k++) if (v->force[k] > fmax) fmax = v->force[k];
	fputs("],fmax:", fp);
	put_num(fp, fmax);
	fputs(",\nX:", fp);
	put_f32(fp, v->X, (size_t)v->n * m->nbody * 12);
	fputs(",\nnp:", fp);
	put_u16(fp, v->np, (size_t)v->n * v->nel);
	if (v->f32_points || !v->npt) {
		fputs(",\nP:", fp);
		put_f32(fp, v->P, (size_t)v->npt * 3);
	} else if ((rc = put_packed(fp, v, err)) < 0)
		return rc;
	fputs(",\nlen:", fp);
	put_f32(fp, v->len, (size_t)v->n * v->nel);
	fputs(",\nact:", fp);
	put_f32(fp, v->act, v->has_act ? (size_t)v->n * m->nmus : 0);
	fputs(",\nforce:", fp);
	put_f32(fp, v->force, v->has_force ? (size_t)v->n * m->nmus : 0);
	fputs(",\ngrf:", fp);
	put_f32(fp, v->grf, v->has_grf ? (size_t)v->n * 12 : 0);
	fputs("};\n</script>\n<script>\n", fp);
	fputs(view_page_js, fp);
	fputs("\n</script>\n</body></html>\n", fp);
	if (ferror(fp)) return msk_err_set(err, MSK_EIO, "", 0, 0, "write error");
	return 0;
}

/* ---- one live frame as JSON ---- */
typedef struct sbuf { char *s; size_t n, cap; int bad; } sbuf;

static void sb_put(sbuf *b, const char *s)
{
	size_t l = strlen(s);
	if (b->bad) return;
	if (b->n + l + 1 > b->cap) {
		size_t c = b->cap ? b->cap : 4096;
		char *q;
		while (c < b->n + l + 1) c *= 2;
		if (!(q = realloc(b->s, c))) { b->bad = 1; return; }
		b->s = q;
		b->cap = c;
	}
	memcpy(b->s + b->n, s, l + 1);
	b->n += l;
}

static void sb_num(sbuf *b, double x, int comma)
{
	char t[48];
	if (comma) sb_put(b, ",");
	msk_fmt_num(t, sizeof t, x);
	sb_put(b, t);
}

int msk_view_frame_json(const msk_view *v, long k, long seq, char **out, msk_err *err)
{
	const msk_model *m = v->m;
	sbuf b = { 0 };
	long i, p0 = 0, np = 0;
	char t[64];
	*out = NULL;
	if (k < 0 || k >= v->n) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "no frame %ld", k);
	for (i = 0; i < k * v->nel; i++) p0 += v->np[i];
	for (i = 0; i < v->nel; i++) np += v->np[k * v->nel + i];
	snprintf(t, sizeof t, "{\"seq\":%ld,\"t\":", seq);
	sb_put(&b, t);
	sb_num(&b, v->t[k], 0);
	sb_put(&b, ",\"X\":[");
	for (i = 0; i < m->nbody * 12; i++) sb_num(&b, v->X[k * m->nbody * 12 + i], i > 0);
	sb_put(&b, "],\"np\":[");
	for (i = 0; i < v->nel; i++) sb_num(&b, v->np[k * v->nel + i], i > 0);
	sb_put(&b, "],\"P\":[");
	for (i = 0; i < np * 3; i++) sb_num(&b, v->P[p0 * 3 + i], i > 0);
	sb_put(&b, "],\"len\":[");
	for (i = 0; i < v->nel; i++) sb_num(&b, v->len[k * v->nel + i], i > 0);
	sb_put(&b, "],\"act\":[");
	for (i = 0; i < m->nmus; i++) sb_num(&b, v->act[k * m->nmus + i], i > 0);
	sb_put(&b, "],\"force\":[");
	for (i = 0; i < m->nmus; i++) sb_num(&b, v->force[k * m->nmus + i], i > 0);
	sb_put(&b, "]}");
	if (b.bad) { free(b.s); return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); }
	*out = b.s;
	return 0;
}
