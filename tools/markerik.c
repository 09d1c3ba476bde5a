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

int main(int argc, char **argv)
{
	struct opts o;
	msk_ik_setup *su = NULL, *tk = NULL;
	msk_model *m = NULL;
	msk_trc *trc = NULL;
	msk_ik *ik = NULL;
	msk_ik_opts io;
	msk_err err;
	msk_msgs un = { 0 };
	msk_afile af, ae;
	FILE *out = stdout, *ef = NULL;
	msk_wr *wr = NULL;
	char mpath[1024], tpath[1024], opath[1024], cpath[1024];
	msk_ik_cfile *cf = NULL;
	const char **names = NULL;
	char (*lab)[MSK_NAME + 8] = NULL;
	double *q = NULL, *x = NULL, *row = NULL, *e = NULL, t0 = -INFINITY, t1 = INFINITY, *tinit = NULL, *qinit = NULL;
	long ninit = 0;
	int *trc_of = NULL, rc, i, k, status = 1, have_af = 0, have_ae = 0, format, nfree;
	long f, f0, f1, nbad = 0, nsparse = 0, nfail = 0, nfr = 0;
	double rms_sum = 0, rms_max = 0, max_max = 0, t_worst = 0;
	int k_worst = -1;

	memset(&err, 0, sizeof err);
	msk_prov_set(argc, argv);
	tool_signals();
	if ((rc = parse(argc, argv, &o))) return rc;
	if (o.gen) return generate(&o);
	if (o.setup && msk_ik_setup_read(o.setup, &su, &err)) { tool_err(&err); goto done; }
	if (o.tasks && msk_ik_setup_read(o.tasks, &tk, &err)) { tool_err(&err); goto done; }
	/* model */
	if (o.model) snprintf(mpath, sizeof mpath, "%s", o.model);
	else if (su && su->model_file[0]) tool_relpath(o.setup, su->model_file, mpath, sizeof mpath);
	else snprintf(mpath, sizeof mpath, "default");
	if (open_model(&o, mpath, &m, &err)) { tool_err(&err); goto done; }
	if (!m->nmark) { fprintf(stderr, PROG ": %s: the model has no markers\n", mpath); goto done; }
	/* marker file */
	if (o.trc) snprintf(tpath, sizeof tpath, "%s", o.trc);
	else if (su && su->marker_file[0]) tool_relpath(o.setup, su->marker_file, tpath, sizeof tpath);
	else snprintf(tpath, sizeof tpath, "-");
	if (msk_trc_read(tpath, &trc, &err)) { tool_err(&err); goto done; }
	/* time range */
	if (o.range) {
		double step;
		if (msk_cli_range(o.range, &t0, &t1, &step) || !(t1 >= t0)) {
			fprintf(stderr, PROG ": -t: time range must be T0:T1 with T0 <= T1, not '%s'\n", o.range);
			usage(stderr);
			status = 2;
			goto done;
		}
	} else if (su && su->has_range) { t0 = su->t0; t1 = su->t1; }
	if (msk_trc_frames(trc, t0, t1, &f0, &f1, &err)) {
		if (!o.range && su) fprintf(stderr, PROG ": %s: <time_range> %g %g: ", o.setup, t0, t1);
		tool_err(&err);
		goto done;
	}
	if (isfinite(t0) && (t0 < trc->time[0] - 1e-6 || t1 > trc->time[trc->nframe - 1] + 1e-6) && !o.quiet)
		fprintf(stderr, PROG ": warning: time range %g..%g s reaches beyond %s (%g..%g s): frames %g..%g s used\n",
		        t0, t1, tpath, trc->time[0], trc->time[trc->nframe - 1], trc->time[f0], trc->time[f1]);
	/* the solver and its tasks */
	msk_ik_opts_default(&io);
	io.max_iter = o.maxit;
	if (!(ik = msk_ik_new(m, &io))) { fprintf(stderr, PROG ": out of memory\n"); goto done; }
	{
		msk_ik_setup *ts = tk ? tk : su;
		if (ts && ts->ntask) {
			rc = msk_ik_apply_tasks(ik, m, ts->task, ts->ntask, ts->file, &un, &err);
			if (rc < 0) { tool_err(&err); goto done; }
			for (i = 0; i < un.n; i++) fprintf(stderr, PROG ": %s%s\n", o.allow ? "warning: " : "", un.line[i]);
			if (rc > 0 && !o.allow) {
				fprintf(stderr, PROG ": %d task(s) name what the model lacks (-a ignores them)\n", rc);
				goto done;
			}
			/* from_file tasks: the set-up's <coordinate_file> */
			cpath[0] = 0;
			if (su && su->coordinate_file[0]) tool_relpath(o.setup, su->coordinate_file, cpath, sizeof cpath);
			if (msk_ik_cfile_new(m, cpath, ts->task, ts->ntask, ts->file, &cf, &err)) { tool_err(&err); goto done; }
		}
	}
	trc_of = malloc(sizeof *trc_of * (size_t)m->nmark);
	if (!trc_of) goto done;
	msk_ik_map_trc(m, trc, trc_of);
	{
		int nt = 0, nmiss = 0;
		for (k = 0; k < m->nmark; k++) {
			if (!(msk_ik_marker_weight(ik, k) > 0)) continue;
			if (trc_of[k] >= 0) { nt++; continue; }
			if (!o.quiet && nmiss++ < 10) fprintf(stderr, PROG ": warning: marker task '%s' has no data in %s: not used\n", m->mark[k].name, tpath);
		}
		if (!o.quiet && nmiss > 10) fprintf(stderr, PROG ": warning: %d marker tasks in all have no data in %s\n", nmiss, tpath);
		if (!nt) { fprintf(stderr, PROG ": %s: none of the marker tasks is in the file\n", tpath); goto done; }
	}
	nfree = msk_ik_nfree(ik);
	/* output */
	if (o.out) snprintf(opath, sizeof opath, "%s", o.out);
	else if (su && su->output_file[0]) tool_relpath(o.setup, su->output_file, opath, sizeof opath);
	else opath[0] = 0;
	format = ends(opath, ".mot") ? MSK_FMT_MOT : ends(opath, ".sto") ? MSK_FMT_STO : MSK_FMT_TSV;
	if (opath[0] && strcmp(opath, "-")) {
		if (msk_afile_open(&af, opath, &err)) { tool_err(&err); goto done; }
		have_af = 1;
		out = af.fp;
	}
	if (o.errfile) {
		if (msk_afile_open(&ae, o.errfile, &err)) { tool_err(&err); goto done; }
		have_ae = 1;
		ef = ae.fp;
		fputs("# time[s]\trms[m]\tmax[m]\tworst\tmarkers\tcost[m^2]\tflag\n", ef);
		fprintf(ef, "## markerik: %s on %s; cost: sum of w |error|^2 + W sum of w_c (q - v)^2; flag: best_practice (max < 2 cm, RMS < 1 cm), over, sparse (a body with < 3 markers), failed\n", tpath, mpath);
	}
	names = malloc(sizeof *names * (size_t)(m->ncoord + 1));
	lab = malloc(sizeof *lab * (size_t)(m->ncoord + 1));
	row = malloc(sizeof *row * (size_t)(m->ncoord + 1));
	q = malloc(sizeof *q * (size_t)m->ncoord);
	x = malloc(sizeof *x * 3 * (size_t)m->nmark);
	e = malloc(sizeof *e * (size_t)m->nmark);
	if (!names || !lab || !row || !q || !x || !e) { fprintf(stderr, PROG ": out of memory\n"); goto done; }
	snprintf(lab[0], sizeof lab[0], "time[s]");
	for (i = 0; i < m->ncoord; i++)
		snprintf(lab[i + 1], sizeof lab[i + 1], "%s[%s]", m->coord[i].name, m->coord[i].type == MSK_COORD_TRANS ? "m" : "deg");
	for (i = 0; i <= m->ncoord; i++) names[i] = lab[i];
	wr = msk_wr_new(out, format, m->ncoord + 1, names, 1);
	if (!wr) { fprintf(stderr, PROG ": out of memory\n"); goto done; }
	if (format == MSK_FMT_TSV) {
		char c[2300];
		snprintf(c, sizeof c, "markerik -m %s %s (frames %ld..%ld, %d free coordinates)", mpath, tpath, f0 + 1, f1 + 1, nfree);
		msk_wr_comment(wr, c);
	}
	msk_wr_flush_each(wr, o.flush);
	msk_model_default_q(m, q);
	if (o.init) {
		int nskip;
		if (msk_ik_motion_read(m, o.init, &ninit, &tinit, &qinit, &nskip, &err)) { tool_err(&err); goto done; }
		if (ninit < 1) { fprintf(stderr, PROG ": %s: no rows\n", o.init); goto done; }
	}
	for (f = f0; f <= f1; f++) {
		msk_ik_frame fr;
		if (o.init) {   /* nearest row of the start motion */
			long a = 0, b = ninit - 1;
			while (b - a > 1) { long c = (a + b) / 2; if (tinit[c] <= trc->time[f]) a = c; else b = c; }
			if (fabs(tinit[b] - trc->time[f]) < fabs(tinit[a] - trc->time[f])) a = b;
			memcpy(q, qinit + (size_t)a * (size_t)m->ncoord, sizeof *q * (size_t)m->ncoord);
		}
		msk_ik_targets(m, trc, trc_of, f, x);
		if (msk_ik_cfile_set(ik, cf, trc->time[f], &err)) { tool_err(&err); goto done; }
		rc = msk_ik_solve(ik, x, q, e, &fr);
		nfr++;
		if (rc == MSK_EINVAL) {
			if (++nfail <= 3)
				fprintf(stderr, PROG ": %s:%ld: frame %d (t = %g s): no marker task present: the frame is written as NaN\n",
				        tpath, trc->line[f], trc->frame[f], trc->time[f]);
			for (i = 0; i < m->ncoord; i++) row[i + 1] = NAN;
		} else {
			if (rc == MSK_ECONVERGE && ++nfail <= 3) {
				fprintf(stderr, PROG ": %s:%ld: frame %d (t = %g s): too few markers for the free coordinates (singular)\n", tpath, trc->line[f], trc->frame[f], trc->time[f]);
			}
			for (i = 0; i < m->ncoord; i++) row[i + 1] = m->coord[i].type == MSK_COORD_TRANS ? q[i] : q[i] / MSK_RAD_PER_DEG;
			if (fr.nsparse) {
				nsparse++;
				if (o.verbose || nsparse <= 3)
					fprintf(stderr, PROG ": warning: %s:%ld: frame %d (t = %g s): %d body(ies) with fewer than 3 markers (%s: %d): solved from the rest\n",
					        tpath, trc->line[f], trc->frame[f], trc->time[f], fr.nsparse, m->body[fr.sparse_body].name, fr.sparse_n);
			}
			rms_sum += fr.rms;
			if (fr.rms > rms_max) rms_max = fr.rms;
			if (fr.max > max_max) { max_max = fr.max; k_worst = fr.worst; t_worst = trc->time[f]; }
			if (fr.max >= 0.02 || fr.rms >= 0.01) nbad++;
			if (o.verbose)
				fprintf(stderr, PROG ": t = %g s: rms %.2f cm, max %.2f cm (%s), %d markers, %d iterations\n", trc->time[f], 100 * fr.rms,
				        100 * fr.max, fr.worst >= 0 ? m->mark[fr.worst].name : "-", fr.nused, fr.iters);
		}
		row[0] = trc->time[f];
		if (msk_wr_row(wr, row)) { fprintf(stderr, PROG ": write error\n"); goto done; }
		if (ef) {
			char b[64];
			msk_fmt_num(b, sizeof b, trc->time[f]); fprintf(ef, "%s\t", b);
			msk_fmt_num(b, sizeof b, rc == MSK_EINVAL ? NAN : fr.rms); fprintf(ef, "%s\t", b);
			msk_fmt_num(b, sizeof b, rc == MSK_EINVAL ? NAN : fr.max); fprintf(ef, "%s\t", b);
			fprintf(ef, "%s\t%d\t", rc == MSK_EINVAL || fr.worst < 0 ? "-" : m->mark[fr.worst].name, rc == MSK_EINVAL ? 0 : fr.nused);
			msk_fmt_num(b, sizeof b, rc == MSK_EINVAL ? NAN : fr.cost);
			fprintf(ef, "%s\t%s\n", b,
			        rc ? "failed" : fr.nsparse ? "sparse" : (fr.max >= 0.02 || fr.rms >= 0.01) ? "over" : "best_practice");
		}
		if (isatty(2) && !o.quiet && !o.verbose && (nfr % 200 == 0))
			fprintf(stderr, "\r" PROG ": frame %ld of %ld", nfr, f1 - f0 + 1);
	}
	if (isatty(2) && !o.quiet && !o.verbose && nfr >= 200) fputc('\n', stderr);
	if (nfail > 3)
		fprintf(stderr, PROG ": %ld frames in all failed (no marker present, or too few markers for the free coordinates)\n", nfail);
	if (nsparse > 3 && !o.verbose)
		fprintf(stderr, PROG ": warning: %ld frames in all had a body with fewer than 3 markers\n", nsparse);
	rc = msk_wr_close(wr);
	wr = NULL;
	if (rc) { fprintf(stderr, PROG ": %s: write error\n", opath[0] ? opath : "stdout"); goto done; }
	if (have_af) { have_af = 0; if (msk_afile_commit(&af, &err)) { tool_err(&err); goto done; } }
	else if (fflush(stdout) || ferror(stdout)) { fprintf(stderr, PROG ": stdout: write error\n"); goto done; }
	if (have_ae) { have_ae = 0; if (msk_afile_commit(&ae, &err)) { tool_err(&err); goto done; } }
	if (!o.quiet) {
		long ok_ = nfr - nfail;
		fprintf(stderr, PROG ": %ld frames (%.6g..%.6g s), %d free coordinates: marker RMS mean %.2f cm, worst frame %.2f cm;"
		        " largest error %.2f cm (%s at %g s); %ld frame(s) beyond best practice (max 2 cm, RMS 1 cm)%s\n",
		        nfr, trc->time[f0], trc->time[f1], nfree, ok_ ? 100 * rms_sum / (double)ok_ : 0.0, 100 * rms_max, 100 * max_max,
		        k_worst >= 0 ? m->mark[k_worst].name : "-", t_worst, nbad, nfail ? "; some frames failed" : "");
	}
	status = nfail ? 1 : 0;
done:
	if (wr) msk_wr_close(wr);
	if (have_af) msk_afile_abort(&af);
	if (have_ae) msk_afile_abort(&ae);
	msk_msgs_clear(&un);
	msk_ik_free(ik);
	msk_trc_free(trc);
	msk_model_free(m);
	msk_ik_setup_free(su);
	msk_ik_setup_free(tk);
	msk_ik_cfile_free(cf);
	free(trc_of); free(names); free(lab); free(row); free(q); free(x); free(e); free(tinit); free(qinit);
	return status;
}
