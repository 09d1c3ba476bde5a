/* SPDX-License-Identifier: BSD-2-Clause */
/*
 * momentarm -- muscle moment arms (and MTU lengths) versus a joint coordinate.
 *
 *   momentarm [-m MODEL] -j COORD [-r LO:HI:STEP] [-M LIST] [-p C=V,...] [-S]
 *   momentarm [-m MODEL] -A [-M LIST] [-p C=V,...]
 *
 * Moment arm r = -dL/dq by a fourth-order central difference on a lattice of
 * half-degree samples (h = 0.5 deg), shared between neighbouring angles.
 */
#include "msk.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PROG "momentarm"
#include "tool.h"
#define H (0.5 * MSK_RAD_PER_DEG)

struct opts {
	const char *model;
	const char *coord;
	const char *range;
	const char *list;
	const char *pose;
	const char *out;
	int lengths, all, flush, verbose, dl;
};

static void usage(FILE *fp)
{
	fputs("usage: momentarm [-m MODEL] -j COORD [-r LO:HI:STEP] [-M LIST] [-p C=V,...] [-SD] [-o FILE]\n"
	      "       momentarm [-m MODEL] -A [-M LIST] [-p C=V,...] [-o FILE]\n", fp);
}

static void help(void)
{
	usage(stdout);
	fputs("\nMoment arms [cm] of muscles about a coordinate, swept over a range: the moment\n"
	      "of a unit tension applied at the path points (OpenSim's definition; = -dL/dq\n"
	      "except over OpenSim-style ellipsoid wraps), or -dL/dq with -D,\n"
	      "the other coordinates held at their defaults or at the values of -p.\n\n"
	      "  -m MODEL   model name, .msk file, table folder or .osim file [default]\n"
	      "  -j COORD   coordinate to sweep (e.g. knee_angle_r) (was -c)\n"
	      "  -r L:H:S   range and step, degrees (metres for translations) [the coordinate's range, 1]\n"
	      "             a range beyond the coordinate's limits is clipped to them, with a warning\n"
	      "  -M LIST    comma-separated muscles, ligaments or groups [every muscle crossing COORD]\n"
	      "  -p C=V,..  hold coordinates C at V degrees (metres) [defaults]\n"
	      "  -S         add MTU lengths [cm] (was -L)\n"
	      "  -D         moment arm = -dL/dq (difference of lengths, h = 0.5 deg)\n"
	      "  -A         every muscle over every free coordinate it crosses (long table)\n"
	      "  -o FILE    write to FILE (atomically; .mot/.sto, any case: OpenSim storage) [stdout]\n"
	      "  -u         flush every row;  -v  verbose;  -h  help;  -V  version\n\n"
	      "example:\n  momentarm -j knee_angle_r -r 0:120:1 -M bflh_r,bfsh_r -p hip_flexion_r=70\n", stdout);
}

static int parse(int argc, char **argv, struct opts *o)
{
	int ch;
	memset(o, 0, sizeof *o);
	o->model = "default";
	while ((ch = getopt(argc, argv, "m:j:c:r:M:p:o:SLADuvhV")) != -1) {
		switch (ch) {
		case 'm': o->model = optarg; break;
		case 'c': tool_old_letter('c', 'j', "-c is an LCM channel in msk's tools");
			/* fall through */
		case 'j': o->coord = optarg; break;
		case 'r': o->range = optarg; break;
		case 'M': o->list = optarg; break;
		case 'p': o->pose = optarg; break;
		case 'o': o->out = optarg; break;
		case 'L': tool_old_letter('L', 'S', "-L publishes on LCM in msk's tools");
			/* fall through */
		case 'S': o->lengths = 1; break;
		case 'A': o->all = 1; break;
		case 'D': o->dl = 1; break;
		case 'u': o->flush = 1; break;
		case 'v': o->verbose = 1; break;
		default: return tool_opt_end(ch, help, usage);
		}
	}
	if (optind != argc) { usage(stderr); return 2; }
	if (!o->all && !o->coord) { fprintf(stderr, PROG ": -j COORD (or -A) is required\n"); usage(stderr); return 2; }
	if (o->all && (o->lengths || o->dl)) {
		fprintf(stderr, PROG ": -A takes no %s (-S and -D are for one coordinate's sweep, -j)\n", o->lengths ? "-S" : "-D");
		usage(stderr); return 2;
	}
	if (o->all && (o->coord || o->range)) { fprintf(stderr, PROG ": -A takes no -j or -r\n"); usage(stderr); return 2; }
	if (o->all && msk_table_format_for_name(o->out) != MSK_FMT_TSV) {
		fprintf(stderr, PROG ": -o %s: -A writes a long table with names, TSV only (not OpenSim .mot/.sto)\n", o->out);
		usage(stderr);
		return 2;
	}
	return 0;
}

typedef struct elem { int kind, idx; } elem;

static const char *ename(const msk_model *m, elem e)
{
	return e.kind ? m->lig[e.idx].name : m->mus[e.idx].name;
}

static int add_elem(elem **v, int *n, int kind, int idx)
{
	int i;
	elem *p;
	for (i = 0; i < *n; i++) if ((*v)[i].kind == kind && (*v)[i].idx == idx) return 0;
	p = realloc(*v, sizeof *p * (size_t)(*n + 1));
	if (!p) return MSK_ENOMEM;
	*v = p;
	p[*n].kind = kind; p[*n].idx = idx;
	(*n)++;
	return 0;
}

/* -M list: muscle, ligament or group names */
static int parse_list(const msk_model *m, const char *list, elem **v, int *n)
{
	char *dup = strdup(list), *save = NULL, *t;
	int rc = 0;
	if (!dup) return MSK_ENOMEM;
	for (t = strtok_r(dup, ",", &save); t && !rc; t = strtok_r(NULL, ",", &save)) {
		int i = msk_model_muscle(m, t), g;
		if (i >= 0) { rc = add_elem(v, n, 0, i); continue; }
		if ((i = msk_model_ligament(m, t)) >= 0) { rc = add_elem(v, n, 1, i); continue; }
		if ((g = msk_model_group(m, t)) >= 0) {
			for (i = 0; i < m->group[g].n && !rc; i++) rc = add_elem(v, n, 0, m->group[g].mus[i]);
			continue;
		}
		fprintf(stderr, PROG ": unknown muscle, ligament or group '%s' in model %s\n", t, m->name);
		rc = MSK_ENOTFOUND;
	}
	free(dup);
	return rc;
}

static double unit_of(const msk_coord *c) { return c->type == MSK_COORD_ROT ? MSK_RAD_PER_DEG : 1; }

/* -D: moment arms r = -dL/dq and lengths of elements e[0..ne) about
 * coordinate c at the angles lo + k*step (k = 0..nk-1); r[k*ne + i],
 * L[k*ne + i]; lengths on a half-degree lattice shared between angles */
static int sweep_dl(const msk_model *m, int c, double lo, double step, int nk, const elem *e, int ne,
                 const double *q0, double *r, double *L)
{
	double h = H * (m->coord[c].type == MSK_COORD_ROT ? 1 : 0.0005 / H);  /* 0.5 deg or 0.5 mm */
	int lattice = fabs(step / h - floor(step / h + 0.5)) < 1e-9 && step > 0;
	int per = lattice ? (int)floor(step / h + 0.5) : 0;
	int ns = lattice ? (nk - 1) * per + 5 : 4 * nk + nk;
	double *q = malloc(sizeof(double) * (size_t)m->ncoord);
	double *S = malloc(sizeof(double) * (size_t)ns * (size_t)ne);
	msk_pose *P = malloc(sizeof *P * (size_t)m->nbody);
	int s, i, k, rc = 0;
	if (!q || !S || !P) { rc = MSK_ENOMEM; goto out; }
	for (s = 0; s < ns; s++) {
		double x;
		if (lattice) x = lo + (s - 2) * h;
		else { k = s / 5; x = lo + k * step + ((s % 5) - 2) * h; }
		memcpy(q, q0, sizeof(double) * (size_t)m->ncoord);
		q[c] = x;
		msk_model_couple(m, q);
		msk_kin_poses(m, q, P);
		for (i = 0; i < ne; i++) {
			msk_path p;
			if ((rc = msk_path_eval(m, e[i].kind, e[i].idx, q, P, &p))) goto out;
			S[(size_t)s * ne + i] = p.length;
		}
	}
	for (k = 0; k < nk; k++) {
		int c0 = lattice ? k * per + 2 : 5 * k + 2;
		for (i = 0; i < ne; i++) {
			double l2 = S[(size_t)(c0 - 2) * ne + i], l1 = S[(size_t)(c0 - 1) * ne + i];
			double u1 = S[(size_t)(c0 + 1) * ne + i], u2 = S[(size_t)(c0 + 2) * ne + i];
			r[(size_t)k * ne + i] = -(l2 - 8 * l1 + 8 * u1 - u2) / (12 * h);
			L[(size_t)k * ne + i] = S[(size_t)c0 * ne + i];
		}
	}
out:
	free(q); free(S); free(P);
	return rc;
}

/* default: the moment arm of the path's force (msk_path_eval_ma: a unit
 * tension applied at the path points, OpenSim's definition), fourth-order
 * difference of the body poses with step h = 1e-4 rad (1e-5 m), the poses
 * computed once per angle for all the elements */
static int sweep_ma(const msk_model *m, int c, double lo, double step, int nk, const elem *e, int ne,
                    const double *q0, double *r, double *L)
{
	double h = m->coord[c].type == MSK_COORD_ROT ? 1e-4 : 1e-5;
	static const double off[5] = { 0, -2, -1, 1, 2 };
	size_t nc = (size_t)m->ncoord, nb = (size_t)m->nbody;
	double *q = malloc(sizeof(double) * nc * 5);
	msk_pose *P = malloc(sizeof *P * nb * 5);
	const double *qd[4];
	const msk_pose *Pd[4];
	int s, i, k, rc = 0;
	if (!q || !P) { rc = MSK_ENOMEM; goto out; }
	for (s = 0; s < 4; s++) { qd[s] = q + (s + 1) * nc; Pd[s] = P + (s + 1) * nb; }
	for (k = 0; k < nk; k++) {
		for (s = 0; s < 5; s++) {
			double *x = q + s * nc;
			memcpy(x, q0, sizeof(double) * nc);
			x[c] = lo + k * step + off[s] * h;
			msk_model_couple(m, x);
			/* only the bodies that c moves change: the centre from the
			 * last step's poses, the shifted states from the centre */
			if (s == 0 && k == 0) msk_kin_poses(m, x, P);
			else msk_kin_poses_c(m, x, c, s == 0 ? P + nb : P, P + s * nb);
		}
		for (i = 0; i < ne; i++) {
			msk_path p;
			if ((rc = msk_path_eval_ma(m, e[i].kind, e[i].idx, q, P, qd, Pd, h, &p, &r[(size_t)k * ne + i]))) goto out;
			L[(size_t)k * ne + i] = p.length;
		}
	}
out:
	free(q); free(P);
	return rc;
}

static int sweep(const msk_model *m, int dl, int c, double lo, double step, int nk, const elem *e, int ne,
                 const double *q0, double *r, double *L)
{
	return dl ? sweep_dl(m, c, lo, step, nk, e, ne, q0, r, L) : sweep_ma(m, c, lo, step, nk, e, ne, q0, r, L);
}

/* s and then c at row + n (s shorter than MSK_NAME): the new length */
static size_t cat(char *row, size_t n, const char *s, char c)
{
	size_t l = strlen(s);
	memcpy(row + n, s, l);
	row[n + l] = c;
	return n + l + 1;
}

/* -A: the 1-degree grid over coordinate cc's range, under -r's cap of
 * MSK_CLI_MAXGRID points; 0 with *nk, or 1 after a message */
static int a_grid(const msk_coord *cc, int *nk)
{
	long n;
	if (!isfinite(cc->lo) || !isfinite(cc->hi) || msk_step_count(cc->hi - cc->lo, MSK_RAD_PER_DEG, 1e-9, MSK_CLI_MAXGRID - 1, &n)) {
		fprintf(stderr, PROG ": -A: coordinate %s: range %g:%g rad: not a finite range of at most %d points of 1 deg\n",
		        cc->name, cc->lo, cc->hi, MSK_CLI_MAXGRID);
		return 1;
	}
	*nk = (int)n + 1;
	return 0;
}

/* the state both modes share */
struct run {
	const struct opts *o;
	const msk_model *m;
	const double *q;      /* the pose the other coordinates are held at */
	elem *e;              /* -M elements (or, in the sweep, those crossing -j) */
	int ne;
	FILE *out;
};

/* -j COORD: one coordinate swept over -r; a wide table through msk_wr (TSV,
 * or OpenSim storage for a .mot/.sto -o).  Returns the exit status. */
static int sweep_main(struct run *x)
{
	const struct opts *o = x->o;
	const msk_model *m = x->m;
	const msk_coord *cc;
	msk_wr *w = NULL;
	char **lab = NULL, line[600];
	double lo, st, u, *r = NULL, *L = NULL, *row = NULL;
	int nk, c, i, k, nc = 0, rc, ret = 1;
	if ((c = msk_model_coord(m, o->coord)) < 0) {
		fprintf(stderr, PROG ": unknown coordinate '%s' in model %s\n", o->coord, m->name);
		return 1;
	}
	cc = &m->coord[c];
	if (cc->indep >= 0) {
		fprintf(stderr, PROG ": coordinate '%s' follows '%s': sweep that one\n", o->coord, m->coord[cc->indep].name);
		return 1;
	}
	u = unit_of(cc);
	{
		msk_msgs wm = { 0 };
		msk_err e;
		int gr = msk_cli_grid(cc, o->range, &lo, &st, &nk, &wm, &e);
		tool_warnings(&wm);
		if (gr) {
			fprintf(stderr, PROG ": %s\n", e.msg);
			if (gr == MSK_EPARSE) usage(stderr);
			return gr != MSK_EINVAL ? 2 : 1;
		}
	}
	if (!o->list) {
		for (i = 0; i < m->nmus; i++)
			if (!m->mus[i].placeholder && msk_path_crosses(m, 0, i, c)) add_elem(&x->e, &x->ne, 0, i);
		if (x->ne == 0) { fprintf(stderr, PROG ": no muscle crosses %s\n", cc->name); return 1; }
	}
	r = malloc(sizeof(double) * (size_t)nk * (size_t)x->ne);
	L = malloc(sizeof(double) * (size_t)nk * (size_t)x->ne);
	nc = 1 + x->ne * (o->lengths ? 2 : 1);
	lab = calloc((size_t)nc, sizeof *lab);
	row = malloc(sizeof(double) * (size_t)nc);
	if (!r || !L || !lab || !row) goto out;
	if ((rc = sweep(m, o->dl, c, lo * u, st * u, nk, x->e, x->ne, x->q, r, L))) {
		fprintf(stderr, PROG ": path evaluation failed: %s\n", msk_strerror(rc));
		goto out;
	}
	for (i = 0; i < nc; i++) if (!(lab[i] = malloc(MSK_NAME + 16))) goto out;
	snprintf(lab[0], MSK_NAME + 16, "%s[%s]", cc->name, cc->type == MSK_COORD_ROT ? "deg" : "m");
	for (i = 0; i < x->ne; i++) {
		snprintf(lab[1 + i], MSK_NAME + 16, "%s[cm]", ename(m, x->e[i]));
		if (o->lengths) snprintf(lab[1 + x->ne + i], MSK_NAME + 16, "%s.length[cm]", ename(m, x->e[i]));
	}
	if (!(w = msk_wr_new(x->out, msk_table_format_for_name(o->out), nc, (const char *const *)lab,
	                     cc->type == MSK_COORD_ROT))) {
		fprintf(stderr, PROG ": cannot set up the output table (duplicate elements in -M?)\n");
		goto out;
	}
	msk_wr_flush_each(w, o->flush);
	snprintf(line, sizeof line, "momentarm -m %s -j %s -r %g:%g:%g", o->model, cc->name, lo, lo + (nk - 1) * st, st);
	msk_wr_comment(w, line);
	if (o->dl)
		snprintf(line, sizeof line, "moment arm r = -dL/dq in cm%s, fourth-order central difference, h = 0.5 %s",
		         cc->type == MSK_COORD_ROT ? " (q in rad)" : " per m (x 100, dimensionless)", cc->type == MSK_COORD_ROT ? "deg" : "mm");
	else
		snprintf(line, sizeof line, "moment arm: moment of a unit tension at the path points (wrap tangent points fixed on their bodies), cm%s",
		         cc->type == MSK_COORD_ROT ? "" : " per m (x 100)");
	msk_wr_comment(w, line);
	for (k = 0; k < nk; k++) {
		row[0] = lo + k * st;
		for (i = 0; i < x->ne; i++) {
			row[1 + i] = 100 * r[(size_t)k * x->ne + i];
			if (o->lengths) row[1 + x->ne + i] = 100 * L[(size_t)k * x->ne + i];
		}
		if (msk_wr_row(w, row)) break;
	}
	rc = tool_close_table(w);
	w = NULL;
	if (rc) goto out;
	ret = 0;
out:
	if (w) msk_wr_close(w);
	if (lab) for (i = 0; i < nc; i++) free(lab[i]);
	free(lab); free(row); free(r); free(L);
	return ret;
}

/* -A: every muscle (or -M element) over every free rotational coordinate it
 * crosses, 1 deg grid; a long table with names (TSV only).  Exit status. */
static int all_main(struct run *x)
{
	const struct opts *o = x->o;
	const msk_model *m = x->m;
	elem *all = NULL;
	double *r = NULL, *L = NULL;
	int na = 0, c, i, k, rc, ret = 1;
	/* every grid first, so that a range no sweep can cover ends the run
	 * before any output */
	for (c = 0; c < m->ncoord; c++) {
		const msk_coord *cc = &m->coord[c];
		int nk;
		if (cc->indep >= 0 || cc->locked || cc->type != MSK_COORD_ROT) continue;
		if (a_grid(cc, &nk)) goto out;
	}
	fprintf(x->out, "## %s\n", msk_prov_command());
	fprintf(x->out, "## momentarm -m %s -A: every muscle over every free coordinate it crosses, 1 deg grid\n", o->model);
	fprintf(x->out, "# coordinate\tangle[deg]\tmuscle\tmoment_arm[cm]\tlength[cm]\n");
	for (c = 0; c < m->ncoord; c++) {
		const msk_coord *cc = &m->coord[c];
		int nk;
		if (cc->indep >= 0 || cc->locked || cc->type != MSK_COORD_ROT) continue;
		na = 0;
		for (i = 0; i < (o->list ? x->ne : m->nmus); i++) {
			elem e = o->list ? x->e[i] : (elem){ 0, i };
			if (e.kind == 0 && m->mus[e.idx].placeholder) continue;
			if (msk_path_crosses(m, e.kind, e.idx, c)) add_elem(&all, &na, e.kind, e.idx);
		}
		if (!na) continue;
		if (a_grid(cc, &nk)) goto out;
		free(r); free(L);
		r = malloc(sizeof(double) * (size_t)nk * (size_t)na);
		L = malloc(sizeof(double) * (size_t)nk * (size_t)na);
		if (!r || !L) goto out;
		if ((rc = sweep(m, o->dl, c, cc->lo, MSK_RAD_PER_DEG, nk, all, na, x->q, r, L))) {
			fprintf(stderr, PROG ": path evaluation failed: %s\n", msk_strerror(rc));
			goto out;
		}
		for (k = 0; k < nk; k++) {
			char ang[40];
			msk_fmt_num(ang, sizeof ang, cc->lo / MSK_RAD_PER_DEG + k);
			for (i = 0; i < na; i++) {
				char row[400];
				size_t n = 0;
				n = cat(row, n, cc->name, '\t');
				n = cat(row, n, ang, '\t');
				n = cat(row, n, ename(m, all[i]), '\t');
				n += (size_t)msk_fmt_num(row + n, 40, 100 * r[(size_t)k * na + i]);
				row[n++] = '\t';
				n += (size_t)msk_fmt_num(row + n, 40, 100 * L[(size_t)k * na + i]);
				row[n++] = '\n';
				fwrite(row, 1, n, x->out);
				if (o->flush) fflush(x->out);
			}
		}
	}
	ret = 0;
out:
	free(all); free(r); free(L);
	return ret;
}

int main(int argc, char **argv)
{
	struct opts o;
	struct run x;
	msk_model *m = NULL;
	msk_err err;
	msk_afile af;
	int rc, ret = 1, opened = 0;
	double *q = NULL;
	char buf[1400];

	msk_prov_set(argc, argv);
	tool_signals();
	if ((rc = parse(argc, argv, &o))) return rc;
	if (!o.flush) setvbuf(stdout, NULL, _IOFBF, 1 << 16);
	memset(&err, 0, sizeof err);
	memset(&x, 0, sizeof x);
	if ((rc = tool_model_pose(o.model, o.pose, &m, &q))) { ret = rc; goto out; }
	x.o = &o; x.m = m; x.q = q; x.out = stdout;
	if (o.list && parse_list(m, o.list, &x.e, &x.ne)) goto out;
	if (o.out) {
		if (msk_afile_open(&af, o.out, &err)) { msk_err_format(&err, buf, sizeof buf); fprintf(stderr, PROG ": %s\n", buf); goto out; }
		x.out = af.fp;
		opened = 1;
	}
	if ((ret = o.all ? all_main(&x) : sweep_main(&x))) goto out;
	ret = 1;
	if (opened) {
		opened = 0;
		if (msk_afile_commit(&af, &err)) { msk_err_format(&err, buf, sizeof buf); fprintf(stderr, PROG ": %s\n", buf); goto out; }
	}
	ret = 0;
out:
	if (opened) msk_afile_abort(&af);
	ret = tool_stdout_close(ret);
	free(q); free(x.e);
	msk_model_free(m);
	return ret;
}
