/* SPDX-License-Identifier: BSD-2-Clause */
/*
 * invdyn -- net joint moments and powers from a motion and its ground
 * reactions (inverse dynamics), and what an actuator must deliver (-S).
 *
 *   invdyn [-m MODEL] [-x LOADS.xml [-D DATA] | -y GRF [-G MAP]] [-f HZ]
 *          [-t T0:T1] [-X LIST] [-p C=V,...] [-W] [-n] [-S [-a FRAC] [-B KG]
 *          [-O FILE]] [-o FILE] [-q] [-v] [MOTION]
 *
 * The motion is mapped onto the model (msk_motion: plain names, OpenSim 4
 * state paths, degrees or radians), processed as OpenSim's inverse dynamics
 * tool does and solved by recursive Newton-Euler (msk_invdyn_run).
 */
#include "msk.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PROG "invdyn"
#include "tool.h"

struct opts {
	const char *model, *xml, *data, *grf, *gmap, *neg, *pose, *out, *opfile, *motion;
	double fc, t0, t1, frac, bmass;
	int per_kg, size, weld, quiet, verbose;
};

static void usage(FILE *fp)
{
	fputs("usage: invdyn [-m MODEL] [-x LOADS.xml [-D DATA] | -y GRF [-G MAP]] [-f HZ] [-t T0:T1]\n"
	      "              [-X LIST] [-p C=V,...] [-W] [-n] [-S [-a FRAC] [-B KG] [-O FILE]] [-o FILE]\n"
	      "              [-q] [-v] [MOTION]\n", fp);
}

static void help(void)
{
	usage(stdout);
	fputs("\nInverse dynamics: the generalised force of every coordinate (<coord>_moment [N*m],\n"
	      "<coord>_force [N], OpenSim's names) and its power [W] over a motion, with the\n"
	      "measured external loads; the free pelvis's six generalised forces are the residuals\n"
	      "(RMS and peak on stderr).  Coordinates filtered and differentiated as OpenSim's\n"
	      "inverse dynamics tool does (invdyn(1)).\n\n"
	      "  MOTION     kinematics: .mot/.sto (OpenSim 3 or 4 columns) or TSV [stdin]\n"
	      "  -m MODEL   model name, .msk file, table folder or .osim file [default]\n"
	      "  -x FILE    OpenSim ExternalLoads XML (its <datafile> beside it)\n"
	      "  -D FILE    the loads' data file instead of the XML's <datafile> (was -d)\n"
	      "  -y GRF     ground reactions: a plain table of foot forces (<prefix>ground_force_vx..\n"
	      "             in ground) (was -g)\n"
	      "  -G MAP     prefix to body for -y: PREFIX=BODY,... ('-' = no prefix) [r_, '' -> calcn_r; l_, 1_ -> calcn_l]\n"
	      "  -f HZ      low-pass cut-off of the coordinates, Hz; -1: none [6]\n"
	      "  -t T0:T1   time range, s [the whole motion]\n"
	      "  -X LIST    negate these coordinates of the motion (gait2392's knee_angle on the default model)\n"
	      "  -p C=V,..  hold coordinates the motion lacks at V degrees (metres)\n"
	      "  -W         keep a welded root (no free pelvis, no residuals)\n"
	      "  -n         per kg of the model's mass\n"
	      "  -S         actuator sizing table instead of the time series\n"
	      "  -a FRAC    -S: the actuator's share of the net moment, 0..1 [1]\n"
	      "  -B KG      -S: scale to this body mass [the model's]\n"
	      "  -O FILE    -S: torque-speed operating points (time series) to FILE\n"
	      "  -o FILE    write to FILE atomically; .sto/.mot: OpenSim storage [stdout]\n"
	      "  -q         no residual summary;  -v  verbose;  -h  help;  -V  version\n\n"
	      "example (OpenSim's gait2392 trial, its ID set-up's time range):\n"
	      "  invdyn -m gait2392_thelen2003muscle.osim -x subject01_walk1_grf.xml -t 0.4:1.6 \\\n"
	      "         subject01_walk1_ik.mot > moments.tsv\n", stdout);
}

static int parse(int argc, char **argv, struct opts *o)
{
	int ch;
	memset(o, 0, sizeof *o);
	o->model = "default";
	o->fc = 6;
	o->t0 = 1; o->t1 = 0;
	o->frac = 1;
	while ((ch = getopt(argc, argv, "m:x:D:d:y:g:G:f:t:X:p:WnSa:B:O:o:qvhV")) != -1) {
		switch (ch) {
		case 'm': o->model = optarg; break;
		case 'x': o->xml = optarg; break;
		case 'd': tool_old_letter('d', 'D', "-d is the output step in msk's tools");
			/* fall through */
		case 'D': o->data = optarg; break;
		case 'g': tool_old_letter('g', 'y', "-g is a muscle group in msk's tools");
			/* fall through */
		case 'y': o->grf = optarg; break;
		case 'G': o->gmap = optarg; break;
		case 'f': if (tool_num("-f", optarg, -1e300, 1e300, &o->fc)) { usage(stderr); return 2; }
			if (o->fc == 0) { fprintf(stderr, PROG ": -f: a cut-off > 0 Hz, or -1 for none\n"); usage(stderr); return 2; }
			break;
		case 't': {
			double st;
			if (msk_cli_range(optarg, &o->t0, &o->t1, &st) || !(o->t1 > o->t0)) {
				fprintf(stderr, PROG ": -t: T0:T1 with T0 < T1 expected, found '%s'\n", optarg);
				usage(stderr);
				return 2;
			}
			break;
		}
		case 'X': o->neg = optarg; break;
		case 'p': o->pose = optarg; break;
		case 'W': o->weld = 1; break;
		case 'n': o->per_kg = 1; break;
		case 'S': o->size = 1; break;
		case 'a': if (tool_num("-a", optarg, 0, 1, &o->frac)) { usage(stderr); return 2; } break;
		case 'B': if (tool_num("-B", optarg, 1e-3, 1e4, &o->bmass)) { usage(stderr); return 2; } break;
		case 'O': o->opfile = optarg; break;
		case 'o': o->out = optarg; break;
		case 'q': o->quiet = 1; break;
		case 'v': o->verbose = 1; break;
		default: return tool_opt_end(ch, help, usage);
		}
	}
	if (optind < argc) o->motion = argv[optind++];
	if (optind != argc) { usage(stderr); return 2; }
	if (o->xml && o->grf) { fprintf(stderr, PROG ": -x and -y exclude each other\n"); usage(stderr); return 2; }
	if (o->data && !o->xml) { fprintf(stderr, PROG ": -D goes with -x\n"); usage(stderr); return 2; }
	if (o->gmap && !o->grf) { fprintf(stderr, PROG ": -G goes with -y\n"); usage(stderr); return 2; }
	if (!o->size && (o->frac != 1 || o->bmass > 0 || o->opfile)) { fprintf(stderr, PROG ": -a, -B and -O go with -S\n"); usage(stderr); return 2; }
	if (o->bmass > 0 && o->per_kg) { fprintf(stderr, PROG ": -B and -n exclude each other\n"); usage(stderr); return 2; }
	return 0;
}

static int report(const msk_err *e)
{
	char buf[1024];
	msk_err_format(e, buf, sizeof buf);
	fprintf(stderr, PROG ": %s\n", buf);
	return 1;
}

/* the root joint's coordinates (joint from ground) */
static int is_root(const msk_model *m, int c)
{
	return m->coord[c].joint >= 0 && m->joint[m->coord[c].joint].parent == 0;
}

/* open the output (atomic file or stdout) */
static FILE *open_out(const char *path, msk_afile *af, int *opened)
{
	msk_err e;
	if (!path || !strcmp(path, "-")) return stdout;
	if (msk_afile_open(af, path, &e)) { report(&e); return NULL; }
	*opened = 1;
	return af->fp;
}

static int close_out(msk_afile *af, int opened, int ok)
{
	msk_err e;
	if (!opened) return ok ? 0 : 1;
	if (!ok) { msk_afile_abort(af); return 1; }
	if (msk_afile_commit(af, &e)) return report(&e);
	return 0;
}

static int fmt_of(const char *path)
{
	size_t L = path ? strlen(path) : 0;
	if (L > 4 && !strcmp(path + L - 4, ".sto")) return MSK_FMT_STO;
	if (L > 4 && !strcmp(path + L - 4, ".mot")) return MSK_FMT_MOT;
	return MSK_FMT_TSV;
}

static int write_series(const struct opts *o, const msk_model *m, const msk_invdyn_res *r, const char *prov)
{
	int nc = m->ncoord, c, k, n = 0, ret = 1, opened = 0;
	char **lab = malloc((size_t)(2 * nc + 1) * sizeof *lab), *buf = malloc((size_t)(2 * nc + 1) * 96);
	int *ci = malloc((size_t)(nc + 1) * sizeof *ci);
	double *row = malloc((size_t)(2 * nc + 1) * sizeof *row), mass = msk_model_total_mass(m), s = o->per_kg ? 1 / mass : 1;
	msk_afile af;
	msk_wr *w = NULL;
	FILE *fp;
	long i;
	if (!lab || !buf || !ci || !row) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	lab[n] = buf; snprintf(lab[n], 96, "time[s]"); n++;
	for (c = 0, k = 0; c < nc; c++) {
		int tr = m->coord[c].type == MSK_COORD_TRANS;
		if (m->coord[c].indep >= 0) continue;
		ci[k++] = c;
		lab[n] = buf + 96 * n;
		snprintf(lab[n], 96, "%s_%s[%s%s]", m->coord[c].name, tr ? "force" : "moment", tr ? "N" : "N*m", o->per_kg ? "/kg" : "");
		n++;
	}
	for (c = 0; c < k; c++) {
		lab[n] = buf + 96 * n;
		snprintf(lab[n], 96, "%s_power[W%s]", m->coord[ci[c]].name, o->per_kg ? "/kg" : "");
		n++;
	}
	if (!(fp = open_out(o->out, &af, &opened))) goto out;
	if (!(w = msk_wr_new(fp, fmt_of(o->out), n, (const char *const *)lab, 0))) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	msk_wr_comment(w, prov);
	for (i = 0; i < r->n; i++) {
		const double *tau = r->tau + (size_t)i * nc, *qd = r->qd + (size_t)i * nc;
		row[0] = r->t[i];
		for (c = 0; c < k; c++) { row[1 + c] = s * tau[ci[c]]; row[1 + k + c] = s * tau[ci[c]] * qd[ci[c]]; }
		if (msk_wr_row(w, row)) { fprintf(stderr, PROG ": write error\n"); goto out; }
	}
	ret = 0;
out:
	if (w && msk_wr_close(w) && !ret) { fprintf(stderr, PROG ": write error\n"); ret = 1; }
	if (opened || ret) ret = close_out(&af, opened, !ret);
	free(lab); free(buf); free(ci); free(row);
	return ret;
}

/* the joints an actuator could drive: independent, unlocked, not the root */
static int sized(const msk_model *m, int c)
{
	return m->coord[c].indep < 0 && !m->coord[c].locked && !is_root(m, c);
}

static int write_sizing(const struct opts *o, const msk_model *m, const msk_invdyn_res *r, const char *prov)
{
	double mass = msk_model_total_mass(m), scale = o->per_kg ? 1 / mass : o->bmass > 0 ? o->bmass / mass : 1;
	const char *pk = o->per_kg ? "/kg" : "";
	char num[64], line[512];
	msk_afile af;
	int opened = 0, c, ret = 1;
	FILE *fp;
	if (!(fp = open_out(o->out, &af, &opened))) return 1;
	fprintf(fp, "## %s\n", prov);
	fprintf(fp, "## actuator sizing over %.10g-%.10g s (%ld samples): %.10g %% of the net generalised force, %s\n",
	        r->t[0], r->t[r->n - 1], r->n, 100 * o->frac, o->per_kg ? "per kg of the model's mass" : "");
	if (!o->per_kg)
		fprintf(fp, "## scaled to a body mass of %.10g kg (model %.10g kg)\n", o->bmass > 0 ? o->bmass : mass, mass);
	fprintf(fp, "# coordinate\tpeak_torque[N*m%s]\trms_torque[N*m%s]\tpeak_pos_power[W%s]\tpeak_neg_power[W%s]\tpeak_speed[deg/s]\tpos_work[J%s]\tneg_work[J%s]\n",
	        pk, pk, pk, pk, pk, pk);
	for (c = 0; c < m->ncoord; c++) {
		msk_invdyn_sizing z;
		double v[7];
		int k;
		size_t L;
		if (!sized(m, c)) continue;
		msk_invdyn_size(r, c, o->frac, scale, &z);
		v[0] = z.tpk; v[1] = z.trms; v[2] = z.ppos; v[3] = z.pneg;
		v[4] = z.wpk / (m->coord[c].type == MSK_COORD_ROT ? MSK_RAD_PER_DEG : 1);
		v[5] = z.work_pos; v[6] = z.work_neg;
		L = (size_t)snprintf(line, sizeof line, "%s", m->coord[c].name);
		for (k = 0; k < 7; k++) { msk_fmt_num(num, sizeof num, v[k]); L += (size_t)snprintf(line + L, sizeof line - L, "\t%s", num); }
		fprintf(fp, "%s\n", line);
	}
	ret = ferror(fp) ? 1 : 0;
	if (ret) fprintf(stderr, PROG ": write error\n");
	if (o->opfile && !ret) {
		/* operating points: speed and assisted torque per sized joint */
		msk_afile ao;
		msk_err e;
		int n = 1, k, nc = m->ncoord;
		char **lab = malloc((size_t)(2 * nc + 1) * sizeof *lab), *buf = malloc((size_t)(2 * nc + 1) * 96);
		double *row = malloc((size_t)(2 * nc + 1) * sizeof *row);
		msk_wr *w;
		long i;
		if (!lab || !buf || !row || msk_afile_open(&ao, o->opfile, &e)) {
			if (lab && buf && row) report(&e); else fprintf(stderr, PROG ": out of memory\n");
			free(lab); free(buf); free(row);
			return close_out(&af, opened, 0);
		}
		lab[0] = buf; snprintf(buf, 96, "time[s]");
		for (c = 0; c < nc; c++) {
			if (!sized(m, c)) continue;
			lab[n] = buf + 96 * n; snprintf(lab[n], 96, "%s.speed[deg/s]", m->coord[c].name); n++;
			lab[n] = buf + 96 * n; snprintf(lab[n], 96, "%s.torque[N*m%s]", m->coord[c].name, pk); n++;
		}
		w = msk_wr_new(ao.fp, MSK_FMT_TSV, n, (const char *const *)lab, 0);
		if (w) {
			msk_wr_comment(w, prov);
			for (i = 0; i < r->n && !ret; i++) {
				row[0] = r->t[i];
				for (c = 0, k = 1; c < nc; c++) {
					if (!sized(m, c)) continue;
					row[k++] = r->qd[(size_t)i * nc + c] / (m->coord[c].type == MSK_COORD_ROT ? MSK_RAD_PER_DEG : 1);
					row[k++] = o->frac * scale * r->tau[(size_t)i * nc + c];
				}
				if (msk_wr_row(w, row)) ret = 1;
			}
			if (msk_wr_close(w)) ret = 1;
		} else ret = 1;
		if (ret) { fprintf(stderr, PROG ": %s: write error\n", o->opfile); msk_afile_abort(&ao); }
		else if (msk_afile_commit(&ao, &e)) ret = report(&e);
		free(lab); free(buf); free(row);
	}
	return close_out(&af, opened, !ret);
}

static void residuals(const msk_model *m, const msk_invdyn_res *r, const msk_invdyn_loads *L)
{
	int c, nc = m->ncoord, k;
	double fpk = 0;
	long i;
	if (L) {
		msk_invdyn_load *ld = calloc((size_t)L->n, sizeof *ld);
		for (i = 0; ld && i < r->n; i++) {
			double s[3] = { 0, 0, 0 }, a;
			msk_invdyn_loads_eval(L, r->t[i], ld);
			for (k = 0; k < L->n; k++) { s[0] += ld[k].f[0]; s[1] += ld[k].f[1]; s[2] += ld[k].f[2]; }
			a = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
			if (a > fpk) fpk = a;
		}
		free(ld);
	}
	for (c = 0; c < nc; c++) {
		double s2 = 0, pk = 0, t = 0;
		int tr = m->coord[c].type == MSK_COORD_TRANS;
		if (!is_root(m, c) || m->coord[c].indep >= 0) continue;
		for (i = 0; i < r->n; i++) {
			double v = r->tau[(size_t)i * nc + c];
			s2 += v * v;
			if (fabs(v) > fabs(pk)) { pk = v; t = r->t[i]; }
		}
		fprintf(stderr, PROG ": residual %s_%s: RMS %.4g %s, peak %.4g %s at %.4g s", m->coord[c].name, tr ? "force" : "moment",
		        sqrt(s2 / (double)r->n), tr ? "N" : "N*m", pk, tr ? "N" : "N*m", t);
		if (tr && fpk > 0) fprintf(stderr, " (RMS %.3g %% of the peak external force %.4g N)", 100 * sqrt(s2 / (double)r->n) / fpk, fpk);
		fputc('\n', stderr);
	}
}

/* The model m0 with its root freed unless -W, and -p's coordinates locked
 * where given (when the motion lacks them).  0, or main's exit status. */
static int prepare_model(const struct opts *o, msk_model **m0, msk_model **mp, double **hold, msk_err *err)
{
	msk_model *m;
	int c, rc;
	if (o->weld) { *mp = *m0; *m0 = NULL; }
	else if (msk_invdyn_free_root(*m0, mp, err)) { report(err); return 1; }
	m = *mp;
	if (o->pose) {
		/* hold the given coordinates (when the motion lacks them): lock them there */
		if (!(*hold = malloc((size_t)m->ncoord * sizeof **hold))) { fprintf(stderr, PROG ": out of memory\n"); return 1; }
		for (c = 0; c < m->ncoord; c++) (*hold)[c] = NAN;
		if ((rc = tool_pose(m, o->pose, *hold, 0, 'p'))) return rc;
		for (c = 0; c < m->ncoord; c++) if (!isnan((*hold)[c])) { m->coord[c].locked = 1; m->coord[c].def = (*hold)[c]; }
	}
	return 0;
}

/* The motion, -X's coordinates negated, its range checked.  0 or 1. */
static int read_motion(const struct opts *o, const msk_model *m, msk_motion **mo, msk_msgs *warn, msk_err *err)
{
	int rc, c;
	if ((rc = msk_motion_read(o->motion ? o->motion : "-", m, MSK_MOTION_ALL, mo, warn, err))) {
		tool_warnings(warn);
		report(err);
		if (rc == MSK_ENOTFOUND && strstr(err->msg, "missing coordinate"))
			fprintf(stderr, PROG ": (give the motion that coordinate, or hold it with -p)\n");
		return 1;
	}
	if (o->neg) {
		const char *p = o->neg;
		while (*p) {
			const char *e = strchr(p, ',');
			char nm[MSK_NAME];
			size_t n = e ? (size_t)(e - p) : strlen(p);
			if (n >= sizeof nm) n = sizeof nm - 1;
			memcpy(nm, p, n); nm[n] = 0;
			c = msk_model_coord(m, nm);
			if (c < 0 || msk_motion_negate(*mo, m, c)) {
				fprintf(stderr, PROG ": -X: '%s' is not an independent coordinate of model '%s'\n", nm, m->name);
				return 1;
			}
			p = e ? e + 1 : p + n;
		}
	}
	msk_motion_check_range(*mo, m, warn);
	if (!o->quiet) tool_warnings(warn);
	else msk_msgs_clear(warn);
	return 0;
}

/* -x / -y's external loads and the inverse dynamics run.  0 or 1. */
static int run(const struct opts *o, const msk_model *m, const msk_motion *mo, msk_invdyn_loads **L, msk_invdyn_res **r, msk_err *err)
{
	msk_invdyn_opts io;
	int rc;
	if (o->xml && msk_invdyn_loads_xml(o->xml, o->data, m, L, err)) { report(err); return 1; }
	if (o->grf && msk_invdyn_loads_table(o->grf, o->gmap, m, L, err)) { report(err); return 1; }
	msk_invdyn_opts_default(&io);
	io.fc = o->fc;
	io.t0 = o->t0; io.t1 = o->t1;
	if ((rc = msk_invdyn_run(m, mo, *L, &io, r, err))) {
		if (rc == MSK_ERANGE && strstr(err->msg, "Nyquist")) fprintf(stderr, PROG ": -f %g: %s\n", o->fc, err->msg);
		else report(err);
		return 1;
	}
	return 0;
}

/* The results written (-s: the sizing table, else the series), after the
 * provenance line, -v's summary and the residuals.  main's exit status. */
static int write_out(const struct opts *o, const msk_model *m, const msk_invdyn_loads *L, const msk_invdyn_res *r)
{
	char prov[2048];
	snprintf(prov, sizeof prov, "invdyn -m %s%s%s%s%s -f %g%s%s: %s, recursive Newton-Euler, coordinates %s, quintic spline; %s %s",
	         o->model, o->xml ? " -x " : o->grf ? " -y " : "", o->xml ? o->xml : o->grf ? o->grf : "",
	         o->neg ? " -X " : "", o->neg ? o->neg : "", o->fc, o->weld ? " -W" : "", o->per_kg ? " -n" : "",
	         o->motion ? o->motion : "<stdin>", o->fc > 0 ? "low-pass filtered (3rd-order Butterworth, forward and backward)" : "not filtered",
	         o->weld ? "root as in the model" : "free root", L ? "with external loads" : "without external loads");
	if (o->verbose) fprintf(stderr, PROG ": %ld frames %.6g-%.6g s, model '%s' %.6g kg, %d loads\n", r->n, r->t[0], r->t[r->n - 1], m->name, msk_model_total_mass(m), L ? L->n : 0);
	if (!o->quiet && !o->weld) residuals(m, r, L);
	return o->size ? write_sizing(o, m, r, prov) : write_series(o, m, r, prov);
}

int main(int argc, char **argv)
{
	struct opts o;
	msk_model *m0 = NULL, *m = NULL;
	msk_motion *mo = NULL;
	msk_invdyn_loads *L = NULL;
	msk_invdyn_res *r = NULL;
	msk_msgs warn = { 0, 0, NULL };
	msk_err err;
	double *hold = NULL;
	int rc, ret = 1;

	msk_prov_set(argc, argv);
	tool_signals();
	if ((rc = parse(argc, argv, &o))) return rc;
	if (msk_model_open(o.model, &m0, &err)) return report(&err);
	if ((rc = prepare_model(&o, &m0, &m, &hold, &err))) ret = rc;
	else if (!read_motion(&o, m, &mo, &warn, &err) && !run(&o, m, mo, &L, &r, &err)) ret = write_out(&o, m, L, r);
	ret = tool_stdout_close(ret);
	msk_msgs_clear(&warn);
	free(hold);
	msk_invdyn_res_free(r);
	msk_invdyn_loads_free(L);
	msk_motion_free(mo);
	msk_model_free(m);
	msk_model_free(m0);
	return ret;
}
