/* SPDX-License-Identifier: BSD-2-Clause */
/*
 * scalemodel -- a model scaled to a subject, markers placed on a static trial.
 *
 *   scalemodel [-m MODEL] [-s SETUP.xml] [-K MARKERS.xml] [-B KG] [-U]
 *              [-S BODY=F[:FY:FZ],...] [-t T0:T1] [-T T0:T1] [-n]
 *              [-f FACTORS.tsv] [-a] [-o OUT.msk] [-q] [-v] [STATIC.trc]
 *
 * OpenSim's ScaleTool: scale factors from marker-pair distances over the
 * static trial (or by hand), every length of a body scaled with it, masses
 * to the subject's mass (preserving the mass distribution, or by volume),
 * fibre and tendon slack lengths with the MTU length; then IK on the
 * static trial and the free markers moved onto their measured places.
 */
#include "msk.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PROG "scalemodel"
#include "tool.h"

struct opts {
	const char *model, *setup, *markers, *manual, *range, *prange, *factors, *out, *trc;
	double mass;
	int volume, noplace, allow, quiet, verbose;
};

static void usage(FILE *fp)
{
	fputs("usage: scalemodel [-m MODEL] [-s SETUP.xml] [-K MARKERS.xml] [-B KG] [-U]\n"
	      "                  [-S BODY=F[:FY:FZ],...] [-t T0:T1] [-T T0:T1] [-n] [-f FACTORS.tsv]\n"
	      "                  [-a] [-o OUT.msk|OUT.osim] [-q] [-v] [STATIC.trc]\n", fp);
}

static void help(void)
{
	usage(stdout);
	fputs("\nScale a model to a subject as OpenSim's ScaleTool does: factors from marker-pair\n"
	      "distances on a static trial (the set-up's MeasurementSet) and by hand (its ScaleSet,\n"
	      "or -S), every length in a body scaled with it (COM, joint frames, path points, wrap\n"
	      "surfaces, ligament attachments, markers), masses to the subject's mass, inertias with\n"
	      "them, optimal fibre and tendon slack lengths by the change of MTU length at the\n"
	      "default pose; then IK on the static trial and the free markers moved onto their\n"
	      "measured places (the set-up's MarkerPlacer).\n\n"
	      "  -m MODEL   generic model: name, .msk, table folder or .osim [set-up's, else default]\n"
	      "  -s FILE    OpenSim ScaleTool set-up (.xml); paths relative to it\n"
	      "  -K FILE    OpenSim <MarkerSet> file put on the model first [set-up's marker_set_file] (was -k)\n"
	      "  -B KG      subject body mass, kg [set-up's <mass>, else the model's] (was -M)\n"
	      "  -U         masses by volume change, then to KG (do not preserve the mass (was -d)\n"
	      "             distribution) [set-up's preserve_mass_distribution, else preserve]\n"
	      "  -S LIST    manual factors BODY=F or BODY=FX:FY:FZ, comma-separated, applied last\n"
	      "  -t T0:T1   time range for the measurements, s [set-up's, else the whole trial] (was -r)\n"
	      "  -T T0:T1   time range for marker placement, s [set-up's, else the whole trial] (was -R)\n"
	      "  -n         no marker placement\n"
	      "  -f FILE    write the scale factors and masses (TSV)\n"
	      "  -a         allow placement tasks on markers the model lacks (listed, ignored)\n"
	      "  -o FILE    the scaled model, atomically: .msk, or OpenSim 4 when FILE ends in .osim [stdout]\n"
	      "  -q  quiet;  -v  verbose;  -h  help;  -V  version\n\n"
	      "example:\n"
	      "  scalemodel -m generic.osim -s Setup_Scale.xml -o subject.msk static.trc\n", stdout);
}

static int parse(int argc, char **argv, struct opts *o)
{
	int ch;
	char *end;
	memset(o, 0, sizeof *o);
	o->mass = -1;
	while ((ch = getopt(argc, argv, "m:s:K:k:B:M:UdS:t:r:T:R:nf:ao:qvhV")) != -1) {
		switch (ch) {
		case 'm': o->model = optarg; break;
		case 's': o->setup = optarg; break;
		case 'k': tool_old_letter('k', 'K', "-k is the integration step in msk's tools");
			/* fall through */
		case 'K': o->markers = optarg; break;
		case 'M': tool_old_letter('M', 'B', "-M lists muscles in msk's tools");
			/* fall through */
		case 'B':
			errno = 0;
			o->mass = strtod(optarg, &end);
			if (*end || end == optarg || !(o->mass > 0) || !isfinite(o->mass)) {
				fprintf(stderr, PROG ": -B: mass must be a positive number of kg, not '%s'\n", optarg);
				usage(stderr);
				return 2;
			}
			break;
		case 'd': tool_old_letter('d', 'U', "-d is the output step in msk's tools");
			/* fall through */
		case 'U': o->volume = 1; break;
		case 'S': o->manual = optarg; break;
		case 'r': tool_old_letter('r', 't', "-r is a coordinate range in msk's tools");
			/* fall through */
		case 't': o->range = optarg; break;
		case 'R': tool_old_letter('R', 'T', "-R paces to the clock in msk's tools");
			/* fall through */
		case 'T': o->prange = optarg; break;
		case 'n': o->noplace = 1; break;
		case 'f': o->factors = optarg; break;
		case 'a': o->allow = 1; break;
		case 'o': o->out = optarg; break;
		case 'q': o->quiet = 1; break;
		case 'v': o->verbose = 1; break;
		default: return tool_opt_end(ch, help, usage);
		}
	}
	if (optind < argc) o->trc = argv[optind++];
	if (optind < argc) { fprintf(stderr, PROG ": one static trial only\n"); usage(stderr); return 2; }
	return 0;
}

/* -S BODY=F[:FY:FZ],... onto s; 0, 2 (malformed) or 1 (unknown body) */
static int manual(const msk_model *m, const char *spec, double *s)
{
	char *dup = strdup(spec), *save = NULL, *it;
	int rc = 0;
	if (!dup) return 1;
	for (it = strtok_r(dup, ",", &save); it && !rc; it = strtok_r(NULL, ",", &save)) {
		char *eq = strchr(it, '='), *p, *end;
		double f[3];
		int b, k = 0;
		if (!eq) { fprintf(stderr, PROG ": -S: '%s': expected BODY=F or BODY=FX:FY:FZ\n", it); rc = 2; break; }
		*eq = 0;
		for (p = eq + 1; k < 3; k++) {
			f[k] = strtod(p, &end);
			if (end == p || !(f[k] > 0) || !isfinite(f[k])) break;
			p = end;
			if (*p == ':') p++;
			else { k++; break; }
		}
		if (*p || (k != 1 && k != 3)) { fprintf(stderr, PROG ": -S: '%s': factors must be positive numbers F or FX:FY:FZ\n", eq + 1); rc = 2; break; }
		if (k == 1) f[1] = f[2] = f[0];
		if ((b = msk_model_body(m, it)) < 0) { fprintf(stderr, PROG ": -S: the model has no body '%s'\n", it); rc = 1; break; }
		s[3 * b] = f[0]; s[3 * b + 1] = f[1]; s[3 * b + 2] = f[2];
	}
	free(dup);
	return rc;
}

static int range(const char *opt, const char *spec, double *t0, double *t1)
{
	double step;
	if (msk_cli_range(spec, t0, t1, &step) || !(*t1 >= *t0)) {
		fprintf(stderr, PROG ": %s: time range must be T0:T1 with T0 <= T1, not '%s'\n", opt, spec);
		usage(stderr);
		return 2;
	}
	return 0;
}

/* ---- the run: everything main's steps share ---- */
struct run {
	struct opts o;
	msk_scale_setup *su;
	msk_model *m;
	msk_trc *trc, *ptrc;
	msk_err err;
	msk_msgs warn;
	char mpath[1024], tpath[1024], ppath[1024], kpath[1024];
	double *s, *q, mass0, t0, t1, pt0, pt1;
	int preserve;
};

/* The set-up, the model and its marker set.  0 or 1. */
static int read_model(struct run *r)
{
	const struct opts *o = &r->o;
	int i;
	if (o->setup && msk_scale_setup_read(o->setup, &r->su, &r->err)) { tool_err(&r->err); return 1; }
	if (o->model) snprintf(r->mpath, sizeof r->mpath, "%s", o->model);
	else if (r->su && r->su->model_file[0]) tool_relpath(o->setup, r->su->model_file, r->mpath, sizeof r->mpath);
	else snprintf(r->mpath, sizeof r->mpath, "default");
	if (msk_model_open(r->mpath, &r->m, &r->err)) { tool_err(&r->err); return 1; }
	if (o->markers) snprintf(r->kpath, sizeof r->kpath, "%s", o->markers);
	else if (r->su && r->su->marker_set_file[0]) tool_relpath(o->setup, r->su->marker_set_file, r->kpath, sizeof r->kpath);
	else r->kpath[0] = 0;
	if (r->kpath[0]) {
		msk_osim_report rep;
		if (msk_osim_markers(r->kpath, r->m, &rep, &r->err)) { tool_err(&r->err); return 1; }
		for (i = 0; i < rep.n; i++) fprintf(stderr, PROG ": %s: %s\n", r->kpath, rep.line[i]);
		msk_osim_report_clear(&rep);
	}
	return 0;
}

/* The static trial(s): the measurements' and the placer's.  0 or 1. */
static int read_trials(struct run *r)
{
	const struct opts *o = &r->o;
	const msk_scale_setup *su = r->su;
	int i, need_trc = 0;
	if (o->trc) snprintf(r->tpath, sizeof r->tpath, "%s", o->trc);
	else if (su && su->marker_file[0]) tool_relpath(o->setup, su->marker_file, r->tpath, sizeof r->tpath);
	else r->tpath[0] = 0;
	if (o->trc) snprintf(r->ppath, sizeof r->ppath, "%s", o->trc);
	else if (su && su->placer_marker_file[0]) tool_relpath(o->setup, su->placer_marker_file, r->ppath, sizeof r->ppath);
	else snprintf(r->ppath, sizeof r->ppath, "%s", r->tpath);
	if (su && su->scaler_apply)
		for (i = 0; i < su->norder; i++) if (su->order[i] == 0) need_trc = 1;
	if (need_trc && !r->tpath[0]) { fprintf(stderr, PROG ": measurements need a static trial (operand or the set-up's marker_file)\n"); return 1; }
	if (r->tpath[0] && (need_trc || (!o->noplace && su && su->placer_apply && !strcmp(r->tpath, r->ppath))) &&
	    msk_trc_read(r->tpath, &r->trc, &r->err)) { tool_err(&r->err); return 1; }
	if (!o->range && su && su->has_range) { r->t0 = su->t0; r->t1 = su->t1; }
	return 0;
}

/* The factors (measured, then -M's), applied with the masses.  0, or
 * main's exit status. */
static int scale(struct run *r)
{
	const struct opts *o = &r->o;
	const msk_scale_setup *su = r->su;
	msk_model *m = r->m;
	double M;
	int i, rc;
	if (!(r->s = malloc(sizeof *r->s * 3 * (size_t)m->nbody)) || !(r->q = malloc(sizeof *r->q * (size_t)(m->ncoord + 1)))) { fprintf(stderr, PROG ": out of memory\n"); return 1; }
	for (i = 0; i < 3 * m->nbody; i++) r->s[i] = 1;
	if (su && su->scaler_apply && msk_scale_factors(m, su, r->trc, r->t0, r->t1, r->s, &r->warn, &r->err)) { tool_warnings(&r->warn); tool_err(&r->err); return 1; }
	tool_warnings(&r->warn);
	if (o->manual && (rc = manual(m, o->manual, r->s))) return rc;
	r->mass0 = msk_model_total_mass(m);
	if (su && su->scaler_apply) r->preserve = su->preserve_mass;
	if (o->volume) r->preserve = 0;
	M = o->mass > 0 ? o->mass : su && su->mass > 0 ? su->mass : r->mass0;
	if (msk_scale_apply(m, r->s, &r->err) || msk_scale_mass(m, r->s, M, r->preserve)) { tool_err(&r->err); return 1; }
	if (o->verbose)
		for (i = 1; i < m->nbody; i++)
			fprintf(stderr, PROG ": %s: factors %.6g %.6g %.6g, mass %.6g kg\n", m->body[i].name, r->s[3 * i], r->s[3 * i + 1], r->s[3 * i + 2], m->body[i].mass);
	return 0;
}

/* Marker placement on the placer's static trial.  0 or 1. */
static int place(struct run *r)
{
	const struct opts *o = &r->o;
	const msk_scale_setup *su = r->su;
	const msk_trc *pt;
	long f0, f1;
	msk_ik_frame fr;
	int i, moved;
	if (!o->prange && su && su->placer_has_range) { r->pt0 = su->pt0; r->pt1 = su->pt1; }
	if (!r->trc || strcmp(r->tpath, r->ppath)) {
		if (msk_trc_read(r->ppath, &r->ptrc, &r->err)) { tool_err(&r->err); return 1; }
	}
	pt = r->ptrc ? r->ptrc : r->trc;
	if (msk_trc_frames(pt, r->pt0, r->pt1, &f0, &f1, &r->err)) { tool_err(&r->err); return 1; }
	moved = msk_scale_place(r->m, pt, f0, f1, su ? su->task : NULL, su ? su->ntask : 0, su ? su->file : "", su ? su->max_marker_movement : -1,
	                        r->q, &fr, &r->warn, &r->err);
	for (i = 0; i < r->warn.n; i++) fprintf(stderr, PROG ": %s%s\n", o->allow ? "warning: " : "", r->warn.line[i]);
	if (r->warn.n && !o->allow && moved >= 0) {
		fprintf(stderr, PROG ": %d placement task(s) name what the model lacks (-a ignores them)\n", r->warn.n);
		msk_msgs_clear(&r->warn);
		return 1;
	}
	msk_msgs_clear(&r->warn);
	if (moved < 0) { tool_err(&r->err); return 1; }
	if (!o->quiet)
		fprintf(stderr, PROG ": static pose from %s (%g..%g s, mean of %ld frames): marker RMS %.2f cm, largest %.2f cm (%s); %d markers moved\n",
		        pt->file, pt->time[f0], pt->time[f1], f1 - f0 + 1, 100 * fr.rms, 100 * fr.max, fr.worst >= 0 ? r->m->mark[fr.worst].name : "-", moved);
	return 0;
}

/* -f: the factors table.  0 or 1. */
static int write_factors(struct run *r)
{
	const char *path = r->o.factors;
	const msk_model *m = r->m;
	msk_afile af;
	char b[64];
	int i, k;
	if (msk_afile_open(&af, path, &r->err)) { tool_err(&r->err); return 1; }
	fputs("# body\tsx\tsy\tsz\tmass[kg]\n", af.fp);
	fprintf(af.fp, "## scalemodel -m %s: total mass %s kg\n", r->mpath, (msk_fmt_num(b, sizeof b, msk_model_total_mass(m)), b));
	for (i = 1; i < m->nbody; i++) {
		fprintf(af.fp, "%s", m->body[i].name);
		for (k = 0; k < 3; k++) { msk_fmt_num(b, sizeof b, r->s[3 * i + k]); fprintf(af.fp, "\t%s", b); }
		msk_fmt_num(b, sizeof b, m->body[i].mass);
		fprintf(af.fp, "\t%s\n", b);
	}
	if (ferror(af.fp)) { msk_afile_abort(&af); fprintf(stderr, PROG ": %s: write error\n", path); return 1; }
	if (msk_afile_commit(&af, &r->err)) { tool_err(&r->err); return 1; }
	return 0;
}

/* The scaled model: -o (.osim: OpenSim 4) or stdout.  0 or 1. */
static int write_model(struct run *r)
{
	const struct opts *o = &r->o;
	int i, rc;
	if (o->out && strcmp(o->out, "-")) {
		size_t n = strlen(o->out);
		if (n > 5 && !strcmp(o->out + n - 5, ".osim")) {
			/* OpenSim 4 (lib/osim_export.c); what it cannot hold is listed */
			msk_msgs xr = { 0 };
			rc = msk_osim_export(r->m, o->out, &xr, &r->err);
			if (!rc && !o->quiet)
				for (i = 0; i < xr.n; i++) fprintf(stderr, PROG ": %s: not in OpenSim: %s\n", o->out, xr.line[i]);
			msk_msgs_clear(&xr);
			if (rc) { tool_err(&r->err); return 1; }
		} else if (msk_model_save(r->m, o->out, &r->err)) { tool_err(&r->err); return 1; }
	} else {
		if (msk_model_write(r->m, stdout) || fflush(stdout) || ferror(stdout)) { fprintf(stderr, PROG ": stdout: write error\n"); return 1; }
	}
	if (!o->quiet) fprintf(stderr, PROG ": %s scaled: mass %.6g -> %.6g kg (%s)\n", r->mpath, r->mass0, msk_model_total_mass(r->m), r->preserve ? "mass distribution preserved" : "masses by volume");
	return 0;
}

/* Everything freed; status returned */
static int finish(struct run *r, int status)
{
	msk_msgs_clear(&r->warn);
	msk_scale_setup_free(r->su);
	msk_model_free(r->m);
	msk_trc_free(r->trc);
	msk_trc_free(r->ptrc);
	free(r->s); free(r->q);
	return status;
}

int main(int argc, char **argv)
{
	static struct run run;
	struct run *r = &run;
	const struct opts *o = &r->o;
	int rc;

	r->t0 = r->pt0 = -INFINITY;
	r->t1 = r->pt1 = INFINITY;
	r->preserve = 1;
	msk_prov_set(argc, argv);
	tool_signals();
	if ((rc = parse(argc, argv, &r->o))) return rc;
	if (o->range && (rc = range("-t", o->range, &r->t0, &r->t1))) return rc;
	if (o->prange && (rc = range("-T", o->prange, &r->pt0, &r->pt1))) return rc;
	if ((rc = read_model(r)) || (rc = read_trials(r)) || (rc = scale(r))) return finish(r, rc);
	if (!o->noplace && (!r->su || r->su->placer_apply) && r->ppath[0] && (rc = place(r))) return finish(r, rc);
	if (o->factors && (rc = write_factors(r))) return finish(r, rc);
	return finish(r, write_model(r));
}
