/* SPDX-License-Identifier: BSD-2-Clause */
/*
 * markerik -- joint angles from marker trajectories (inverse kinematics).
 *
 *   markerik [-m MODEL] [-s SETUP.xml] [-K TASKS.xml] [-t T0:T1] [-o OUT]
 *            [-e ERRORS.tsv] [-n ITER] [-a] [-u] [-q] [-v] [FILE.trc]
 *
 * Per frame, the weighted least squares of OpenSim's IK (marker tasks,
 * coordinate tasks, clamped ranges, couplers, locked coordinates) solved by
 * msk_ik_solve, each frame warm-started from the one before.  Reads
 * OpenSim's InverseKinematicsTool set-up (its IKTaskSet, time range, marker
 * and output files); options override it.
 */
#include "msk.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define PROG "markerik"
#include "tool.h"

struct opts {
	const char *model, *setup, *tasks, *range, *out, *errfile, *trc, *gen, *init;
	int maxit, allow, flush, quiet, verbose, free_root;
};

static void usage(FILE *fp)
{
	fputs("usage: markerik [-m MODEL] [-s SETUP.xml] [-K TASKS.xml] [-t T0:T1] [-o OUT]\n"
	      "                [-e ERRORS.tsv] [-i MOTION] [-n ITER] [-F] [-a] [-u] [-q] [-v] [FILE.trc]\n"
	      "       markerik -G MOTION [-m MODEL] [-F] [-o OUT.trc]\n", fp);
}

static void help(void)
{
	usage(stdout);
	fputs("\nJoint angles from marker trajectories: per frame, the weighted least squares of\n"
	      "OpenSim's inverse kinematics (marker and coordinate tasks, clamped ranges, couplers,\n"
	      "locked coordinates), Levenberg-Marquardt on the analytic Jacobian, warm-started\n"
	      "from the previous frame.  Marker errors per frame against OpenSim's best practice\n"
	      "(largest under 2 cm, RMS about 1 cm) are summed up on stderr.\n\n"
	      "  -m MODEL   model name, .msk file, table folder or .osim file\n"
	      "             [the set-up's model_file, else default]\n"
	      "  -s FILE    OpenSim InverseKinematicsTool set-up (.xml): IKTaskSet, time_range,\n"
	      "             marker_file, output_motion_file (paths relative to the set-up)\n"
	      "  -K FILE    IKTaskSet file (as OpenSim's Tasks_IK.xml); replaces the set-up's tasks\n"
	      "             [no set-up, no tasks: every model marker, weight 1]\n"
	      "  -t T0:T1   time range, s [the set-up's, else the whole file] (was -r)\n"
	      "  -o FILE    output: .mot/.sto (OpenSim, degrees) or TSV [the set-up's, else stdout]\n"
	      "  -e FILE    marker errors per frame (TSV: time, rms, max, worst marker, flags)\n"
	      "  -i MOTION  start each frame from this motion's pose (nearest time) instead of\n"
	      "             the previous frame's solution; with -n 0 the motion's marker errors\n"
	      "  -n ITER    iterations per frame at most, 0..100000 [100]\n"
	      "  -G MOTION  generate: write the model's markers along MOTION (.mot/.sto/TSV) as a\n"
	      "             .trc (mm) and exit\n"
	      "  -F         free pelvis: the model's root weld to ground (the default model's\n"
	      "             ground_pelvis) becomes a 6-DoF joint, pelvis_tilt, _list, _rotation\n"
	      "             (deg), _tx, _ty, _tz (m), for trials that move through the room\n"
	      "             [the model as it is: pelvis fixed]\n"
	      "  -a         allow tasks on markers or coordinates the model lacks (listed, ignored)\n"
	      "  -u  flush every row;  -q  quiet (no summary);  -v  verbose (every frame's errors)\n"
	      "  -h  help;  -V  version\n\n"
	      "example:\n"
	      "  markerik -m subject.msk -s Setup_IK.xml -o run_ik.mot run.trc\n", stdout);
}

static int parse(int argc, char **argv, struct opts *o)
{
	int ch;
	char *end;
	memset(o, 0, sizeof *o);
	o->maxit = 100;
	while ((ch = getopt(argc, argv, "m:s:K:k:t:r:o:e:n:i:G:FauqvhV")) != -1) {
		switch (ch) {
		case 'm': o->model = optarg; break;
		case 's': o->setup = optarg; break;
		case 'k': tool_old_letter('k', 'K', "-k is the integration step in msk's tools");
			/* fall through */
		case 'K': o->tasks = optarg; break;
		case 'r': tool_old_letter('r', 't', "-r is a coordinate range in msk's tools");
			/* fall through */
		case 't': o->range = optarg; break;
		case 'o': o->out = optarg; break;
		case 'e': o->errfile = optarg; break;
		case 'i': o->init = optarg; break;
		case 'G': o->gen = optarg; break;
		case 'n':
			errno = 0;
			o->maxit = (int)strtol(optarg, &end, 10);
			if (*end || end == optarg || o->maxit < 0 || o->maxit > 100000) {
				fprintf(stderr, PROG ": -n: iterations must be 0..100000, not '%s'\n", optarg);
				usage(stderr);
				return 2;
			}
			break;
		case 'F': o->free_root = 1; break;
		case 'a': o->allow = 1; break;
		case 'u': o->flush = 1; break;
		case 'q': o->quiet = 1; break;
		case 'v': o->verbose = 1; break;
		default: return tool_opt_end(ch, help, usage);
		}
	}
	if (optind < argc) o->trc = argv[optind++];
	if (optind < argc) { fprintf(stderr, PROG ": one marker file only\n"); usage(stderr); return 2; }
	return 0;
}

static int ends(const char *s, const char *e)
{
	size_t a = strlen(s), b = strlen(e);
	return a >= b && !strcmp(s + a - b, e);
}

/* The model at path; with -F its welded root made free (msk_invdyn_free_root). */
static int open_model(const struct opts *o, const char *path, msk_model **m, msk_err *err)
{
	msk_model *f = NULL;
	int rc;
	if ((rc = msk_model_open(path, m, err)) || !o->free_root) return rc;
	if ((rc = msk_invdyn_free_root(*m, &f, err))) return rc;
	msk_model_free(*m);
	*m = f;
	return 0;
}

/* -G: the model's markers along a motion, as a .trc */
static int generate(const struct opts *o)
{
	msk_model *m = NULL;
	msk_err err;
	msk_afile af;
	double *t = NULL, *q = NULL, *x = NULL, rate;
	const char **names = NULL;
	long n, f;
	int nskip, k, status = 1, rc;
	FILE *out = stdout;
	if (open_model(o, o->model ? o->model : "default", &m, &err)) { tool_err(&err); return 1; }
	if (!m->nmark) { fprintf(stderr, PROG ": the model has no markers\n"); goto done; }
	if (msk_ik_motion_read(m, o->gen, &n, &t, &q, &nskip, &err)) { tool_err(&err); goto done; }
	if (n < 1) { fprintf(stderr, PROG ": %s: no rows\n", o->gen); goto done; }
	x = malloc(sizeof *x * 3 * (size_t)m->nmark * (size_t)n);
	names = malloc(sizeof *names * (size_t)m->nmark);
	if (!x || !names) { fprintf(stderr, PROG ": out of memory\n"); goto done; }
	for (k = 0; k < m->nmark; k++) names[k] = m->mark[k].name;
	for (f = 0; f < n; f++) msk_ik_markers(m, q + (size_t)f * (size_t)m->ncoord, x + (size_t)f * 3 * (size_t)m->nmark);
	rate = n > 1 ? (double)(n - 1) / (t[n - 1] - t[0]) : 0;
	if (o->out && strcmp(o->out, "-")) {
		if (msk_afile_open(&af, o->out, &err)) { tool_err(&err); goto done; }
		out = af.fp;
	}
	rc = msk_trc_write(out, o->out ? o->out : "stdout", rate, m->nmark, names, n, t, x);
	if (out != stdout) {
		if (rc) { msk_afile_abort(&af); fprintf(stderr, PROG ": %s: write error\n", o->out); goto done; }
		if (msk_afile_commit(&af, &err)) { tool_err(&err); goto done; }
	} else if (rc || fflush(stdout) || ferror(stdout)) { fprintf(stderr, PROG ": stdout: write error\n"); goto done; }
	status = 0;
done:
	msk_model_free(m);
	free(t); free(q); free(x); free(names);
	return status;
}

/* ---- the solve mode: everything its steps share ---- */
struct solve {
	struct opts o;
	msk_ik_setup *su, *tk;
	msk_model *m;
	msk_trc *trc;
	msk_ik *ik;
	msk_ik_opts io;
	msk_err err;
	msk_msgs un;
	msk_afile af, ae;
	FILE *out, *ef;
	msk_wr *wr;
	char mpath[1024], tpath[1024], opath[1024], cpath[1024];
	msk_ik_cfile *cf;
	const char **names;
	char (*lab)[MSK_NAME + 8];
	double *q, *x, *row, *e, t0, t1, *tinit, *qinit;
	long ninit;
	int *trc_of, have_af, have_ae, format, nfree;
	long f0, f1, nbad, nsparse, nfail, nfr;
	double rms_sum, rms_max, max_max, t_worst;
	int k_worst;
};

/* The set-up and task files, the model, the marker file and the time
 * range.  0, or main's exit status. */
static int solve_inputs(struct solve *S)
{
	const struct opts *o = &S->o;
	if (o->setup && msk_ik_setup_read(o->setup, &S->su, &S->err)) { tool_err(&S->err); return 1; }
	if (o->tasks && msk_ik_setup_read(o->tasks, &S->tk, &S->err)) { tool_err(&S->err); return 1; }
	/* model */
	if (o->model) snprintf(S->mpath, sizeof S->mpath, "%s", o->model);
	else if (S->su && S->su->model_file[0]) tool_relpath(o->setup, S->su->model_file, S->mpath, sizeof S->mpath);
	else snprintf(S->mpath, sizeof S->mpath, "default");
	if (open_model(o, S->mpath, &S->m, &S->err)) { tool_err(&S->err); return 1; }
	if (!S->m->nmark) { fprintf(stderr, PROG ": %s: the model has no markers\n", S->mpath); return 1; }
	/* marker file */
	if (o->trc) snprintf(S->tpath, sizeof S->tpath, "%s", o->trc);
	else if (S->su && S->su->marker_file[0]) tool_relpath(o->setup, S->su->marker_file, S->tpath, sizeof S->tpath);
	else snprintf(S->tpath, sizeof S->tpath, "-");
	if (msk_trc_read(S->tpath, &S->trc, &S->err)) { tool_err(&S->err); return 1; }
	/* time range */
	if (o->range) {
		double step;
		if (msk_cli_range(o->range, &S->t0, &S->t1, &step) || !(S->t1 >= S->t0)) {
			fprintf(stderr, PROG ": -t: time range must be T0:T1 with T0 <= T1, not '%s'\n", o->range);
			usage(stderr);
			return 2;
		}
	} else if (S->su && S->su->has_range) { S->t0 = S->su->t0; S->t1 = S->su->t1; }
	if (msk_trc_frames(S->trc, S->t0, S->t1, &S->f0, &S->f1, &S->err)) {
		if (!o->range && S->su) fprintf(stderr, PROG ": %s: <time_range> %g %g: ", o->setup, S->t0, S->t1);
		tool_err(&S->err);
		return 1;
	}
	if (isfinite(S->t0) && (S->t0 < S->trc->time[0] - 1e-6 || S->t1 > S->trc->time[S->trc->nframe - 1] + 1e-6) && !o->quiet)
		fprintf(stderr, PROG ": warning: time range %g..%g s reaches beyond %s (%g..%g s): frames %g..%g s used\n",
		        S->t0, S->t1, S->tpath, S->trc->time[0], S->trc->time[S->trc->nframe - 1], S->trc->time[S->f0], S->trc->time[S->f1]);
	return 0;
}

/* The solver and its tasks, the markers mapped to the file's.  0 or 1. */
static int solve_tasks(struct solve *S)
{
	const struct opts *o = &S->o;
	msk_model *m = S->m;
	msk_ik_setup *ts = S->tk ? S->tk : S->su;
	int i, k, rc, nt = 0, nmiss = 0;
	msk_ik_opts_default(&S->io);
	S->io.max_iter = o->maxit;
	if (!(S->ik = msk_ik_new(m, &S->io))) { fprintf(stderr, PROG ": out of memory\n"); return 1; }
	if (ts && ts->ntask) {
		rc = msk_ik_apply_tasks(S->ik, m, ts->task, ts->ntask, ts->file, &S->un, &S->err);
		if (rc < 0) { tool_err(&S->err); return 1; }
		for (i = 0; i < S->un.n; i++) fprintf(stderr, PROG ": %s%s\n", o->allow ? "warning: " : "", S->un.line[i]);
		if (rc > 0 && !o->allow) {
			fprintf(stderr, PROG ": %d task(s) name what the model lacks (-a ignores them)\n", rc);
			return 1;
		}
		/* from_file tasks: the set-up's <coordinate_file> */
		S->cpath[0] = 0;
		if (S->su && S->su->coordinate_file[0]) tool_relpath(o->setup, S->su->coordinate_file, S->cpath, sizeof S->cpath);
		if (msk_ik_cfile_new(m, S->cpath, ts->task, ts->ntask, ts->file, &S->cf, &S->err)) { tool_err(&S->err); return 1; }
	}
	S->trc_of = malloc(sizeof *S->trc_of * (size_t)m->nmark);
	if (!S->trc_of) return 1;
	msk_ik_map_trc(m, S->trc, S->trc_of);
	for (k = 0; k < m->nmark; k++) {
		if (!(msk_ik_marker_weight(S->ik, k) > 0)) continue;
		if (S->trc_of[k] >= 0) { nt++; continue; }
		if (!o->quiet && nmiss++ < 10) fprintf(stderr, PROG ": warning: marker task '%s' has no data in %s: not used\n", m->mark[k].name, S->tpath);
	}
	if (!o->quiet && nmiss > 10) fprintf(stderr, PROG ": warning: %d marker tasks in all have no data in %s\n", nmiss, S->tpath);
	if (!nt) { fprintf(stderr, PROG ": %s: none of the marker tasks is in the file\n", S->tpath); return 1; }
	S->nfree = msk_ik_nfree(S->ik);
	return 0;
}

/* The output table, -e's table, the buffers and -I's start motion.  0 or 1. */
static int solve_outputs(struct solve *S)
{
	const struct opts *o = &S->o;
	const msk_model *m = S->m;
	int i;
	if (o->out) snprintf(S->opath, sizeof S->opath, "%s", o->out);
	else if (S->su && S->su->output_file[0]) tool_relpath(o->setup, S->su->output_file, S->opath, sizeof S->opath);
	else S->opath[0] = 0;
	S->format = ends(S->opath, ".mot") ? MSK_FMT_MOT : ends(S->opath, ".sto") ? MSK_FMT_STO : MSK_FMT_TSV;
	if (S->opath[0] && strcmp(S->opath, "-")) {
		if (msk_afile_open(&S->af, S->opath, &S->err)) { tool_err(&S->err); return 1; }
		S->have_af = 1;
		S->out = S->af.fp;
	}
	if (o->errfile) {
		if (msk_afile_open(&S->ae, o->errfile, &S->err)) { tool_err(&S->err); return 1; }
		S->have_ae = 1;
		S->ef = S->ae.fp;
		fputs("# time[s]\trms[m]\tmax[m]\tworst\tmarkers\tcost[m^2]\tflag\n", S->ef);
		fprintf(S->ef, "## markerik: %s on %s; cost: sum of w |error|^2 + W sum of w_c (q - v)^2; flag: best_practice (max < 2 cm, RMS < 1 cm), over, sparse (a body with < 3 markers), failed\n", S->tpath, S->mpath);
	}
	S->names = malloc(sizeof *S->names * (size_t)(m->ncoord + 1));
	S->lab = malloc(sizeof *S->lab * (size_t)(m->ncoord + 1));
	S->row = malloc(sizeof *S->row * (size_t)(m->ncoord + 1));
	S->q = malloc(sizeof *S->q * (size_t)m->ncoord);
	S->x = malloc(sizeof *S->x * 3 * (size_t)m->nmark);
	S->e = malloc(sizeof *S->e * (size_t)m->nmark);
	if (!S->names || !S->lab || !S->row || !S->q || !S->x || !S->e) { fprintf(stderr, PROG ": out of memory\n"); return 1; }
	snprintf(S->lab[0], sizeof S->lab[0], "time[s]");
	for (i = 0; i < m->ncoord; i++)
		snprintf(S->lab[i + 1], sizeof S->lab[i + 1], "%s[%s]", m->coord[i].name, m->coord[i].type == MSK_COORD_TRANS ? "m" : "deg");
	for (i = 0; i <= m->ncoord; i++) S->names[i] = S->lab[i];
	S->wr = msk_wr_new(S->out, S->format, m->ncoord + 1, S->names, 1);
	if (!S->wr) { fprintf(stderr, PROG ": out of memory\n"); return 1; }
	if (S->format == MSK_FMT_TSV) {
		char c[2300];
		snprintf(c, sizeof c, "markerik -m %s %s (frames %ld..%ld, %d free coordinates)", S->mpath, S->tpath, S->f0 + 1, S->f1 + 1, S->nfree);
		msk_wr_comment(S->wr, c);
	}
	msk_wr_flush_each(S->wr, o->flush);
	msk_model_default_q(m, S->q);
	if (o->init) {
		int nskip;
		if (msk_ik_motion_read(m, o->init, &S->ninit, &S->tinit, &S->qinit, &nskip, &S->err)) { tool_err(&S->err); return 1; }
		if (S->ninit < 1) { fprintf(stderr, PROG ": %s: no rows\n", o->init); return 1; }
	}
	return 0;
}

/* -e: frame f's row of the errors table */
static void error_row(struct solve *S, long f, int rc, const msk_ik_frame *fr)
{
	FILE *ef = S->ef;
	char b[64];
	msk_fmt_num(b, sizeof b, S->trc->time[f]); fprintf(ef, "%s\t", b);
	msk_fmt_num(b, sizeof b, rc == MSK_EINVAL ? NAN : fr->rms); fprintf(ef, "%s\t", b);
	msk_fmt_num(b, sizeof b, rc == MSK_EINVAL ? NAN : fr->max); fprintf(ef, "%s\t", b);
	fprintf(ef, "%s\t%d\t", rc == MSK_EINVAL || fr->worst < 0 ? "-" : S->m->mark[fr->worst].name, rc == MSK_EINVAL ? 0 : fr->nused);
	msk_fmt_num(b, sizeof b, rc == MSK_EINVAL ? NAN : fr->cost);
	fprintf(ef, "%s\t%s\n", b,
	        rc ? "failed" : fr->nsparse ? "sparse" : (fr->max >= 0.02 || fr->rms >= 0.01) ? "over" : "best_practice");
}

/* Frame f solved, its row written.  0 or 1. */
static int solve_frame(struct solve *S, long f)
{
	const struct opts *o = &S->o;
	const msk_model *m = S->m;
	const msk_trc *trc = S->trc;
	const char *tpath = S->tpath;
	msk_ik_frame fr;
	int i, rc;
	if (o->init) {   /* nearest row of the start motion */
		long a = 0, b = S->ninit - 1;
		while (b - a > 1) { long c = (a + b) / 2; if (S->tinit[c] <= trc->time[f]) a = c; else b = c; }
		if (fabs(S->tinit[b] - trc->time[f]) < fabs(S->tinit[a] - trc->time[f])) a = b;
		memcpy(S->q, S->qinit + (size_t)a * (size_t)m->ncoord, sizeof *S->q * (size_t)m->ncoord);
	}
	msk_ik_targets(m, trc, S->trc_of, f, S->x);
	if (msk_ik_cfile_set(S->ik, S->cf, trc->time[f], &S->err)) { tool_err(&S->err); return 1; }
	rc = msk_ik_solve(S->ik, S->x, S->q, S->e, &fr);
	S->nfr++;
	if (rc == MSK_EINVAL) {
		if (++S->nfail <= 3)
			fprintf(stderr, PROG ": %s:%ld: frame %d (t = %g s): no marker task present: the frame is written as NaN\n",
			        tpath, trc->line[f], trc->frame[f], trc->time[f]);
		for (i = 0; i < m->ncoord; i++) S->row[i + 1] = NAN;
	} else {
		if (rc == MSK_ECONVERGE && ++S->nfail <= 3) {
			fprintf(stderr, PROG ": %s:%ld: frame %d (t = %g s): too few markers for the free coordinates (singular)\n", tpath, trc->line[f], trc->frame[f], trc->time[f]);
		}
		for (i = 0; i < m->ncoord; i++) S->row[i + 1] = m->coord[i].type == MSK_COORD_TRANS ? S->q[i] : S->q[i] / MSK_RAD_PER_DEG;
		if (fr.nsparse) {
			S->nsparse++;
			if (o->verbose || S->nsparse <= 3)
				fprintf(stderr, PROG ": warning: %s:%ld: frame %d (t = %g s): %d body(ies) with fewer than 3 markers (%s: %d): solved from the rest\n",
				        tpath, trc->line[f], trc->frame[f], trc->time[f], fr.nsparse, m->body[fr.sparse_body].name, fr.sparse_n);
		}
		S->rms_sum += fr.rms;
		if (fr.rms > S->rms_max) S->rms_max = fr.rms;
		if (fr.max > S->max_max) { S->max_max = fr.max; S->k_worst = fr.worst; S->t_worst = trc->time[f]; }
		if (fr.max >= 0.02 || fr.rms >= 0.01) S->nbad++;
		if (o->verbose)
			fprintf(stderr, PROG ": t = %g s: rms %.2f cm, max %.2f cm (%s), %d markers, %d iterations\n", trc->time[f], 100 * fr.rms,
			        100 * fr.max, fr.worst >= 0 ? m->mark[fr.worst].name : "-", fr.nused, fr.iters);
	}
	S->row[0] = trc->time[f];
	if (msk_wr_row(S->wr, S->row)) { fprintf(stderr, PROG ": write error\n"); return 1; }
	if (S->ef) error_row(S, f, rc, &fr);
	if (isatty(2) && !o->quiet && !o->verbose && (S->nfr % 200 == 0))
		fprintf(stderr, "\r" PROG ": frame %ld of %ld", S->nfr, S->f1 - S->f0 + 1);
	return 0;
}

/* The outputs closed and committed, the summary.  0, or main's exit status. */
static int solve_close(struct solve *S)
{
	const struct opts *o = &S->o;
	const msk_trc *trc = S->trc;
	int rc;
	if (isatty(2) && !o->quiet && !o->verbose && S->nfr >= 200) fputc('\n', stderr);
	if (S->nfail > 3)
		fprintf(stderr, PROG ": %ld frames in all failed (no marker present, or too few markers for the free coordinates)\n", S->nfail);
	if (S->nsparse > 3 && !o->verbose)
		fprintf(stderr, PROG ": warning: %ld frames in all had a body with fewer than 3 markers\n", S->nsparse);
	rc = msk_wr_close(S->wr);
	S->wr = NULL;
	if (rc) { fprintf(stderr, PROG ": %s: write error\n", S->opath[0] ? S->opath : "stdout"); return 1; }
	if (S->have_af) { S->have_af = 0; if (msk_afile_commit(&S->af, &S->err)) { tool_err(&S->err); return 1; } }
	else if (fflush(stdout) || ferror(stdout)) { fprintf(stderr, PROG ": stdout: write error\n"); return 1; }
	if (S->have_ae) { S->have_ae = 0; if (msk_afile_commit(&S->ae, &S->err)) { tool_err(&S->err); return 1; } }
	if (!o->quiet) {
		long ok_ = S->nfr - S->nfail;
		fprintf(stderr, PROG ": %ld frames (%.6g..%.6g s), %d free coordinates: marker RMS mean %.2f cm, worst frame %.2f cm;"
		        " largest error %.2f cm (%s at %g s); %ld frame(s) beyond best practice (max 2 cm, RMS 1 cm)%s\n",
		        S->nfr, trc->time[S->f0], trc->time[S->f1], S->nfree, ok_ ? 100 * S->rms_sum / (double)ok_ : 0.0, 100 * S->rms_max, 100 * S->max_max,
		        S->k_worst >= 0 ? S->m->mark[S->k_worst].name : "-", S->t_worst, S->nbad, S->nfail ? "; some frames failed" : "");
	}
	return S->nfail ? 1 : 0;
}

/* Everything the solve mode holds freed (uncommitted outputs removed). */
static int solve_free(struct solve *S, int status)
{
	if (S->wr) msk_wr_close(S->wr);
	if (S->have_af) msk_afile_abort(&S->af);
	if (S->have_ae) msk_afile_abort(&S->ae);
	msk_msgs_clear(&S->un);
	msk_ik_free(S->ik);
	msk_trc_free(S->trc);
	msk_model_free(S->m);
	msk_ik_setup_free(S->su);
	msk_ik_setup_free(S->tk);
	msk_ik_cfile_free(S->cf);
	free(S->trc_of); free(S->names); free(S->lab); free(S->row); free(S->q); free(S->x); free(S->e); free(S->tinit); free(S->qinit);
	return status;
}

/* The solve mode: every frame of the range, warm-started from the one before */
static int solve(const struct opts *o)
{
	static struct solve s;
	struct solve *S = &s;
	long f;
	int rc;
	S->o = *o;
	S->out = stdout;
	S->t0 = -INFINITY;
	S->t1 = INFINITY;
	S->k_worst = -1;
	if ((rc = solve_inputs(S)) || (rc = solve_tasks(S)) || (rc = solve_outputs(S))) return solve_free(S, rc);
	for (f = S->f0; f <= S->f1; f++)
		if (solve_frame(S, f)) return solve_free(S, 1);
	return solve_free(S, solve_close(S));
}

int main(int argc, char **argv)
{
	struct opts o;
	int rc;

	msk_prov_set(argc, argv);
	tool_signals();
	if ((rc = parse(argc, argv, &o))) return rc;
	return o.gen ? generate(&o) : solve(&o);
}
