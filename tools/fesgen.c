/* SPDX-License-Identifier: BSD-2-Clause */
/*
 * fesgen -- muscle excitation signals: FES pulse trains, gait-cycle
 * profiles (normal or pathological), and the recruitment model.
 *
 *   fesgen [-m MODEL] -g LIST [-a LIST] [-D DELAY] [-p PERIOD] [-w DUTY] [-A AMP]
 *          [-E RISE[:FALL]] [-i mA [-f Hz] [-b us]] [-t END] [-d DT]
 *   fesgen [-m MODEL] -G PROFILE [-n N] [-Y CYCLE] [-A SCALE] [-T DELAY] [-W WIDEN]
 *   fesgen [-m MODEL] -K -M LIST [-N TYPE] [-e APPORTION]
 *
 * Output: "# time[s]	<muscle>.excitation[-] ..." streamed row by row (the
 * input of simulate), or msk_excitation_t messages on LCM with -l.
 * Equations: man/fesgen.1; library: lib/fes.c (msk_fes.h).
 */
#include "msk.h"
#include "msk_fes.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define PROG "fesgen"
#include "tool.h"

enum { RC_NONE = -1, RC_MODEL = -2 };   /* -N: off, per-muscle model field */

struct opts {
	const char *model, *ago, *mus, *anta, *delay, *amp, *ramp, *profile;
	const char *tdelay, *widen, *charge, *f05, *url, *out, *gfile;
	double period, duty, dur, step, ctime, freq, pw_us, cur_ma;
	int cycles, recruit, apportion, curves, sparse, realtime, flush, verbose, quiet;
};

static void usage(FILE *fp)
{
	fputs("usage: fesgen [-m MODEL] -g LIST [-M LIST] [-a LIST] [-D DELAY] [-P PERIOD] [-w DUTY] [-A AMP]\n"
	      "              [-E RISE[:FALL]] [-i mA [-f Hz] [-b us]] [-t END] [-d DT] [-S] [-o FILE | -L URL]\n"
	      "       fesgen [-m MODEL] -G PROFILE [-M LIST] [-n N] [-Y CYCLE] [-A SCALE] [-T DELAY] [-W WIDEN]\n"
	      "       fesgen [-m MODEL] -K -M LIST [-N TYPE] [-e APPORTION] [-i mA]\n", fp);
}

static void help(void)
{
	usage(stdout);
	printf("\nMuscle excitations [0..1] over time, for simulate: FES pulse trains on muscles or\n"
	      "Table 7 groups (a bare group name is the right leg: hip-flexion = hip-flexion_r),\n"
	      "or a gait-cycle profile, optionally through the recruitment model.\n\n"
	      "trains\n"
	      "  -g LIST    agonist groups or muscles, comma-separated\n"
	      "  -M LIST    more muscles (or groups); with -G/-K: the muscles to output\n"
	      "  -a LIST    antagonist groups or muscles: the same train, delayed by -D\n"
	      "  -D DELAY   antagonist delay: fraction of the period, or seconds with 's' (0.3s) [0.5]\n"
	      "  -P PERIOD  train period, s [2] (was -p, which is posture in msk's tools)\n"
	      "  -w DUTY    pulse width, fraction of the period, (0,1] [0.5]\n"
	      "  -A AMP     amplitude = fraction of activation, [0,1]: V, or NAME=V,... in order [1]\n"
	      "             (with -G: scale of the profile, >= 0, result clipped to 1)\n"
	      "  -E R[:F]   rise and fall ramp times (edges), s [0:0; F defaults to R] (was -r)\n"
	      "  -t END     end time (the duration), s [1; one period with -a; -n cycles with -G]\n"
	      "  -d DT      sample step, s [0.001]\n"
	      "  -S         output only the stimulated muscles (for simulate -z) [all 88]\n"
	      "stimulation (real parameters, mapped through FES recruitment)\n"
	      "  -i mA      peak current; the train scales it [off]\n"
	      "  -f Hz      pulse frequency [30];  -b us  pulse width [300] (was -q: quiet in msk's tools)\n"
	      "  -Q TH:SAT  charge per pulse at threshold and at full recruitment, uC [3:30]\n"
	      "  -F S:F     frequency for half force of slow and fast units, Hz [8.5:17]\n"
	      "profiles\n"
	      "  -G PROF    'normal' ($MSK_SHAREDIR/data/gait_excitation_normal.tsv) or a table file\n"
	      "  -n N       number of gait cycles [1] (was -c);  -Y CYCLE  cycle time, s [%g] (was -C)\n"
	      "  -T DELAY   activation delay, %% of the cycle: V or NAME=V,... [0]\n"
	      "  -W WIDEN   prolonged activity, %% of the cycle: V or NAME=V,... [0]\n"
	      "recruitment\n"
	      "  -N TYPE    pass excitations through recruitment: none, model, natural, fes [none]\n"
	      "  -e APP     apportion for natural recruitment: pcsa, equal [pcsa]\n"
	      "  -K         print recruitment curves of the -M muscles (u = 0..1, or 0..-i mA)\n"
	      "common\n"
	      "  -m MODEL   model [default];  -o FILE  write to FILE (.sto/.mot by extension) [stdout]\n"
	      "  -x FILE    more muscle groups: a table of group, muscle (the format of groups.tsv)\n"
	      "  -L URL     publish msk_excitation_t on LCM channel MSK_EXCITATION instead\n"
	      "  -R         pace rows to the wall clock;  -u  flush every row\n"
	      "  -q         quiet: no notes on stderr (deprecated options);  -v  verbose\n"
	      "  -h         help;  -V  version\n\n"
	      "example:\n  fesgen -g hip-flexion | simulate -m default\n", MSK_GAIT_CYCLE);
}

/* a finite number (msk_cli_num); the callers check the ranges */
static int num(const char *s, double *v)
{
	return msk_cli_num(s, -HUGE_VAL, HUGE_VAL, v);
}

static int bad(const char *opt, const char *arg)
{
	fprintf(stderr, PROG ": %s: bad number '%s'\n", opt, arg);
	usage(stderr);
	return 2;
}

static int parse(int argc, char **argv, struct opts *o)
{
	int ch, old_p = 0, old_q = 0, old_c = 0;
	double v;
	memset(o, 0, sizeof *o);
	o->model = "default";
	o->period = 2; o->duty = 0.5; o->dur = NAN; o->step = 0.001;
	o->cycles = 1; o->ctime = MSK_GAIT_CYCLE; o->freq = 30; o->pw_us = 300; o->cur_ma = NAN;
	o->recruit = RC_NONE; o->apportion = MSK_APPORTION_PCSA;
	while ((ch = getopt(argc, argv, "m:g:M:a:D:p:P:w:A:E:r:t:d:Si:f:b:qQ:F:G:c:n:Y:C:T:W:N:k:e:KL:l:Ro:uvhVx:")) != -1) {
		switch (ch) {
		case 'm': o->model = optarg; break;
		case 'x': o->gfile = optarg; break;
		case 'g': o->ago = optarg; break;
		case 'M': o->mus = optarg; break;
		case 'a': o->anta = optarg; break;
		case 'D': o->delay = optarg; break;
		case 'p': old_p = 1;   /* -p PERIOD, deprecated */
			/* fall through */
		case 'P': if (num(optarg, &o->period)) return bad(ch == 'p' ? "-p" : "-P", optarg); break;
		case 'w': if (num(optarg, &o->duty)) return bad("-w", optarg); break;
		case 'A': o->amp = optarg; break;
		case 'r': tool_old_letter('r', 'E', "-r is a coordinate range in msk's tools");
			/* fall through */
		case 'E': o->ramp = optarg; break;
		case 't': if (num(optarg, &o->dur)) return bad("-t", optarg); break;
		case 'd': if (num(optarg, &o->step)) return bad("-d", optarg); break;
		case 'S': o->sparse = 1; break;
		case 'i': if (num(optarg, &o->cur_ma)) return bad("-i", optarg); break;
		case 'f': if (num(optarg, &o->freq)) return bad("-f", optarg); break;
		case 'b': if (num(optarg, &o->pw_us)) return bad("-b", optarg); break;
		case 'q': o->quiet = 1; break;
		case 'Q': o->charge = optarg; break;
		case 'F': o->f05 = optarg; break;
		case 'G': o->profile = optarg; break;
		case 'c': old_c = 1;   /* -c N, deprecated (-c is an LCM channel) */
			/* fall through */
		case 'n':
			if (num(optarg, &v) || v != floor(v) || v < 1 || v > 1e6) {
				fprintf(stderr, PROG ": -%c: need a whole number of cycles >= 1, found '%s'\n", ch, optarg);
				return 2;
			}
			o->cycles = (int)v;
			break;
		case 'C': tool_old_letter('C', 'Y', "-C is the LCM channel of -L in msk's tools");
			/* fall through */
		case 'Y': if (num(optarg, &o->ctime)) return bad("-Y", optarg); break;
		case 'T': o->tdelay = optarg; break;
		case 'W': o->widen = optarg; break;
		case 'k': tool_old_letter('k', 'N', "-k is the integration step in msk's tools");
			/* fall through */
		case 'N':
			if (!strcmp(optarg, "none")) o->recruit = RC_NONE;
			else if (!strcmp(optarg, "model")) o->recruit = RC_MODEL;
			else if (!strcmp(optarg, "natural")) o->recruit = MSK_RECRUIT_NATURAL;
			else if (!strcmp(optarg, "fes")) o->recruit = MSK_RECRUIT_FES;
			else { fprintf(stderr, PROG ": -N: expected none, model, natural or fes, found '%s'\n", optarg); return 2; }
			break;
		case 'e':
			if (!strcmp(optarg, "pcsa")) o->apportion = MSK_APPORTION_PCSA;
			else if (!strcmp(optarg, "equal")) o->apportion = MSK_APPORTION_EQUAL;
			else { fprintf(stderr, PROG ": -e: expected pcsa or equal, found '%s'\n", optarg); return 2; }
			break;
		case 'K': o->curves = 1; break;
		case 'L': o->url = optarg; break;
		case 'l':   /* refused: -l reads from LCM in msk's tools */
			fprintf(stderr, PROG ": -l reads from LCM in msk's tools; fesgen publishes with -L URL\n"); usage(stderr); return 2;
		case 'R': o->realtime = 1; break;
		case 'o': o->out = optarg; break;
		case 'u': o->flush = 1; break;
		case 'v': o->verbose = 1; break;
		default: return tool_opt_end(ch, help, usage);
		}
	}
	/* the old -q US (pulse width): -q is now quiet, so its number is left
	 * as the one operand */
	if (o->quiet && optind == argc - 1 && !num(argv[optind], &v)) {
		o->pw_us = v; o->quiet = 0; old_q = 1; optind++;
	}
	if (optind != argc) { usage(stderr); return 2; }
	if (!o->quiet) {
		if (old_p) fprintf(stderr, PROG ": note: -p PERIOD is deprecated (-p is posture in msk's tools); use -P PERIOD\n");
		if (old_q) fprintf(stderr, PROG ": note: -q US is deprecated (-q is quiet in msk's tools); use -b US for the pulse width\n");
		if (old_c) fprintf(stderr, PROG ": note: -c N is deprecated (-c is an LCM channel in msk's tools); use -n N for the cycles\n");
	}
	if (o->curves && !o->mus && !o->ago) { fprintf(stderr, PROG ": -K needs the muscles: -M LIST\n"); usage(stderr); return 2; }
	if (!o->curves && !o->profile && !o->ago && !o->mus && !o->anta) {
		fprintf(stderr, PROG ": nothing to generate: give -g/-M (trains), -G (profile) or -K (curves)\n");
		usage(stderr);
		return 2;
	}
	if (o->profile && (!isnan(o->cur_ma) || o->sparse || o->curves)) {
		fprintf(stderr, PROG ": -G (profile) takes no %s: -i and -S are for trains, -K prints curves\n",
		        !isnan(o->cur_ma) ? "-i" : o->sparse ? "-S" : "-K");
		usage(stderr); return 2;
	}
	if (o->profile && (o->anta || o->delay || o->ramp)) {
		fprintf(stderr, PROG ": -a, -D and -E are for trains, not with -G\n"); usage(stderr); return 2;
	}
	if (!o->profile && (o->tdelay || o->widen)) {
		fprintf(stderr, PROG ": -T and -W modify a profile: they need -G\n"); usage(stderr); return 2;
	}
	if (o->url && o->out) { fprintf(stderr, PROG ": -L and -o exclude each other\n"); usage(stderr); return 2; }
	if (!(o->step > 0)) { fprintf(stderr, PROG ": -d: sample step must be positive, found %g\n", o->step); return 2; }
	if (!isnan(o->dur) && !(o->dur >= 0)) { fprintf(stderr, PROG ": -t: duration must be >= 0, found %g\n", o->dur); return 2; }
	if (!(o->ctime > 0)) { fprintf(stderr, PROG ": -Y: cycle time must be positive, found %g\n", o->ctime); return 2; }
	return 0;
}

/* name lists: "a,b,c" -> muscle indices (groups expanded) */
static int parse_list(const msk_model *m, const char *opt, const char *list, int *idx, int *n)
{
	char *dup = strdup(list), *save = NULL, *t;
	int rc = 0;
	if (!dup) return MSK_ENOMEM;
	for (t = strtok_r(dup, ",", &save); t && !rc; t = strtok_r(NULL, ",", &save)) {
		int r = msk_fes_resolve(m, t, idx, n);
		if (r == MSK_ENOTFOUND) {
			fprintf(stderr, PROG ": %s: unknown muscle or group '%s' in model %s\n", opt, t, m->name);
			rc = 1;
		} else if (r < 0) rc = 1;
	}
	free(dup);
	return rc;
}

/* per-muscle values "V" or "NAME=V,..." applied in order; lo <= V <= hi */
static int parse_spec(const msk_model *m, const char *opt, const char *s, double *val,
                      double lo, double hi, const char *range)
{
	char *dup = strdup(s), *save = NULL, *t;
	int *idx = malloc(sizeof(int) * (size_t)(m->nmus + 1)), rc = 0, i, n;
	if (!dup || !idx) { free(dup); free(idx); return 1; }
	for (t = strtok_r(dup, ",", &save); t && !rc; t = strtok_r(NULL, ",", &save)) {
		char *eq = strchr(t, '=');
		const char *vs = eq ? eq + 1 : t;
		double v;
		if (num(vs, &v)) { fprintf(stderr, PROG ": %s: bad number '%s'\n", opt, vs); rc = 2; break; }
		if (!(v >= lo && v <= hi)) { fprintf(stderr, PROG ": %s: %s outside %s\n", opt, msk_num(v).s, range); rc = 2; break; }
		if (!eq) { for (i = 0; i < m->nmus; i++) val[i] = v; continue; }
		*eq = 0;
		n = 0;
		if (msk_fes_resolve(m, t, idx, &n) == MSK_ENOTFOUND) {
			fprintf(stderr, PROG ": %s: unknown muscle or group '%s' in model %s\n", opt, t, m->name);
			rc = 1; break;
		}
		for (i = 0; i < n; i++) val[idx[i]] = v;
	}
	free(dup); free(idx);
	return rc;
}

static int parse_pair(const char *opt, const char *s, double *a, double *b)
{
	char *dup = strdup(s), *c;
	int rc = 0;
	if (!dup) return 1;
	if ((c = strchr(dup, ':'))) {
		*c = 0;
		if (num(dup, a) || num(c + 1, b)) rc = 2;
	} else if (num(dup, a)) rc = 2;
	else *b = *a;
	if (rc) fprintf(stderr, PROG ": %s: expected A[:B], found '%s'\n", opt, s);
	free(dup);
	return rc;
}

static void errmsg(const msk_err *err)
{
	char buf[1400];
	msk_err_format(err, buf, sizeof buf);
	fprintf(stderr, PROG ": %s\n", buf);
}

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void pace(double t0, double t)
{
	double w = t0 + t - now_s();
	if (w > 0) {
		struct timespec ts;
		ts.tv_sec = (time_t)w;
		ts.tv_nsec = (long)((w - (double)ts.tv_sec) * 1e9);
		while (nanosleep(&ts, &ts) && errno == EINTR) ;
	}
}

/* What the three modes share: the model, the selections and the parameters
 * read from the options (setup), the output stream. */
struct gen {
	const struct opts *o;
	msk_model *m;
	msk_profile *prof;
	msk_train tr;
	msk_stim st;
	FILE *out;
	int nsel, nout, nag, stim;
	int *sel, *col, *pcol, *role;      /* selected muscles, output columns, profile columns, 1 agonist 2 antagonist */
	double *amp, *tdel, *wid, delay_s, rise, fall;
};

/* selections, parameters, profile and output columns; 0 or the exit status */
static int setup(struct gen *g)
{
	const struct opts *o = g->o;
	msk_model *m = g->m;
	msk_err err;
	char path[1200];
	int i, k, rc;
	memset(&err, 0, sizeof err);
	g->sel = malloc(sizeof(int) * (size_t)(m->nmus + 1));
	g->col = malloc(sizeof(int) * (size_t)(m->nmus + 1));
	g->pcol = malloc(sizeof(int) * (size_t)(m->nmus + 1));
	g->role = calloc((size_t)m->nmus + 1, sizeof(int));
	g->amp = malloc(sizeof(double) * (size_t)(m->nmus + 1));
	g->tdel = calloc((size_t)m->nmus + 1, sizeof(double));
	g->wid = calloc((size_t)m->nmus + 1, sizeof(double));
	if (!g->sel || !g->col || !g->pcol || !g->role || !g->amp || !g->tdel || !g->wid) { fprintf(stderr, PROG ": out of memory\n"); return 1; }
	for (i = 0; i < m->nmus; i++) g->amp[i] = 1;

	/* selections: agonists (-g, -M), antagonists (-a) */
	if (o->ago && parse_list(m, "-g", o->ago, g->sel, &g->nsel)) return 1;
	if (o->mus && parse_list(m, "-M", o->mus, g->sel, &g->nsel)) return 1;
	g->nag = g->nsel;
	if (o->anta) {
		int *tmp = malloc(sizeof(int) * (size_t)(m->nmus + 1)), nt = 0, j;
		if (!tmp) return 1;
		if (parse_list(m, "-a", o->anta, tmp, &nt)) { free(tmp); return 1; }
		for (j = 0; j < nt; j++) {
			for (i = 0; i < g->nag; i++)
				if (g->sel[i] == tmp[j]) {
					fprintf(stderr, PROG ": %s is both agonist and antagonist\n", m->mus[tmp[j]].name);
					free(tmp); return 1;
				}
			g->sel[g->nsel++] = tmp[j];
		}
		free(tmp);
	}
	for (i = 0; i < g->nsel; i++) g->role[g->sel[i]] = i < g->nag ? 1 : 2;

	/* parameters */
	g->stim = !isnan(o->cur_ma);
	msk_stim_defaults(&g->st);
	g->st.freq = o->freq; g->st.pw = o->pw_us * 1e-6; g->st.amp = g->stim ? o->cur_ma * 1e-3 : 0;
	if (o->charge) {
		double a, b;
		if ((rc = parse_pair("-Q", o->charge, &a, &b))) return rc;
		g->st.q_th = a * 1e-6; g->st.q_sat = b * 1e-6;
	}
	if (o->f05 && (rc = parse_pair("-F", o->f05, &g->st.f05_slow, &g->st.f05_fast))) return rc;
	if (g->stim && msk_stim_check(&g->st, &err)) { fprintf(stderr, PROG ": %s\n", err.msg); return 2; }
	if (o->amp && (rc = parse_spec(m, "-A", o->amp, g->amp, 0, o->profile ? 1e9 : 1,
	                               o->profile ? "[0, inf) (profile scale)" : "[0, 1] (amplitude)"))) return rc;
	if (o->tdelay && (rc = parse_spec(m, "-T", o->tdelay, g->tdel, -100, 100, "[-100, 100] %"))) return rc;
	if (o->widen && (rc = parse_spec(m, "-W", o->widen, g->wid, 0, 100, "[0, 100] %"))) return rc;
	if (o->ramp && (rc = parse_pair("-E", o->ramp, &g->rise, &g->fall))) return rc;
	msk_train_defaults(&g->tr);
	g->tr.period = o->period; g->tr.duty = o->duty; g->tr.rise = g->rise; g->tr.fall = g->fall;
	if (o->delay) {
		char *e;
		double v = strtod(o->delay, &e);
		if (e == o->delay || !isfinite(v) || (*e && strcmp(e, "s"))) {
			fprintf(stderr, PROG ": -D: expected a fraction of the period or seconds ('0.3s'), found '%s'\n", o->delay);
			usage(stderr); return 2;
		}
		g->delay_s = *e ? v : v * o->period;
	} else g->delay_s = 0.5 * o->period;
	if (!o->profile && !o->curves) {
		for (i = 0; i < g->nsel; i++) {
			g->tr.amp = g->amp[g->sel[i]];
			g->tr.delay = g->role[g->sel[i]] == 2 ? g->delay_s : 0;
			if (msk_train_check(&g->tr, &err)) { fprintf(stderr, PROG ": %s\n", err.msg); return 2; }
		}
		if (!g->nsel && msk_train_check(&g->tr, &err)) { fprintf(stderr, PROG ": %s\n", err.msg); return 2; }
	}

	/* profile */
	if (o->profile) {
		const char *pp = o->profile;
		if (!strcmp(pp, "normal")) {
			snprintf(path, sizeof path, "%s/data/gait_excitation_normal.tsv", msk_sharedir());
			pp = path;
		}
		if (msk_profile_read(pp, &g->prof, &err)) { errmsg(&err); return 1; }
	}

	/* output columns */
	if ((o->profile && g->nsel) || (!o->profile && o->sparse) || o->curves) {
		for (i = 0; i < m->nmus; i++) if (g->role[i]) g->col[g->nout++] = i;
	} else {
		for (i = 0; i < m->nmus; i++) if (!m->mus[i].placeholder) g->col[g->nout++] = i;
	}
	if (!g->nout) { fprintf(stderr, PROG ": no muscle selected\n"); return 1; }
	if (o->profile)
		for (k = 0; k < g->nout; k++)
			if ((g->pcol[k] = msk_profile_col(g->prof, m->mus[g->col[k]].name)) < 0) {
				fprintf(stderr, PROG ": %s: no column '%s.excitation'\n", g->prof->file, m->mus[g->col[k]].name);
				return 1;
			}
	return 0;
}

/* -K: recruitment curves, 101 rows over the command (or the current); exit status */
static int curves_main(struct gen *g)
{
	const struct opts *o = g->o;
	const msk_model *m = g->m;
	msk_wr *w;
	char lab[3 * MSK_NAME], path[1200];
	int nc = 1 + 3 * g->nout, j, k, bad = 0;
	char **cn = calloc((size_t)nc, sizeof *cn);
	double *r2;
	if (!cn) return 1;
	cn[0] = strdup(g->stim ? "current[mA]" : "u[-]");
	for (k = 0; k < g->nout; k++) {
		snprintf(lab, sizeof lab, "%s.recruited[-]", m->mus[g->col[k]].name); cn[1 + 3 * k] = strdup(lab);
		snprintf(lab, sizeof lab, "%s.slow[-]", m->mus[g->col[k]].name); cn[2 + 3 * k] = strdup(lab);
		snprintf(lab, sizeof lab, "%s.fast[-]", m->mus[g->col[k]].name); cn[3 + 3 * k] = strdup(lab);
	}
	for (j = 0; j < nc; j++) if (!cn[j]) bad = 1;
	w = bad ? NULL : msk_wr_new(g->out, msk_table_format_for_name(o->out), nc, (const char *const *)cn, 0);
	for (j = 0; j < nc; j++) free(cn[j]);
	free(cn);
	if (!w) { fprintf(stderr, PROG ": cannot set up the output table\n"); return 1; }
	if (g->stim) snprintf(path, sizeof path, "fesgen -K: FES recruitment by stimulus charge, %g us at %g Hz", o->pw_us, o->freq);
	else snprintf(path, sizeof path, "fesgen -K: recruitment %s, apportion %s, slow_frac and u_rec of model %s",
	              o->recruit == MSK_RECRUIT_FES ? "fes" : o->recruit == MSK_RECRUIT_NATURAL ? "natural" : "per model",
	              o->apportion == MSK_APPORTION_EQUAL ? "equal" : "pcsa", m->name);
	msk_wr_comment(w, path);
	if (!(r2 = malloc(sizeof(double) * (size_t)nc))) { msk_wr_close(w); return 1; }
	for (j = 0; j <= 100; j++) {
		double u = j / 100.0;
		r2[0] = g->stim ? u * o->cur_ma : u;
		for (k = 0; k < g->nout; k++) {
			const msk_muscle *mu = &m->mus[g->col[k]];
			int type = o->recruit >= 0 ? o->recruit : mu->recruit;
			double sl, f;
			r2[1 + 3 * k] = g->stim ? msk_stim_excitation(&g->st, mu->slow_frac, u, &sl, &f)
			                        : msk_recruit(type, o->apportion, mu->slow_frac, mu->u_rec, u, &sl, &f);
			r2[2 + 3 * k] = sl; r2[3 + 3 * k] = f;
		}
		if (msk_wr_row(w, r2)) break;
	}
	free(r2);
	return tool_close_table(w);
}

/* the excitation of output column k at time t: the profile (-G) or the
 * trains, then through FES stimulation or the recruitment model */
static double excitation_at(struct gen *g, int k, double t)
{
	const struct opts *o = g->o;
	int mi = g->col[k];
	const msk_muscle *mu = &g->m->mus[mi];
	double v;
	if (o->profile) v = msk_profile_eval_mod(g->prof, g->pcol[k], 100 * t / o->ctime, g->amp[mi], g->tdel[mi], g->wid[mi]);
	else if (g->role[mi]) {
		g->tr.amp = g->amp[mi];
		g->tr.delay = g->role[mi] == 2 ? g->delay_s : 0;
		v = msk_train_eval(&g->tr, t);
	} else v = 0;
	if (g->stim) v = (o->profile || g->role[mi]) ? msk_stim_excitation(&g->st, mu->slow_frac, v, NULL, NULL) : 0;
	else if (o->recruit != RC_NONE)
		v = msk_recruit(o->recruit == RC_MODEL ? mu->recruit : o->recruit, o->apportion,
		                mu->slow_frac, mu->u_rec, v, NULL, NULL);
	return v;
}

/* trains (-g/-M/-a) or a profile (-G): excitations over time, to the table
 * or to LCM (-l); exit status */
static int series_main(struct gen *g)
{
	const struct opts *o = g->o;
	const msk_model *m = g->m;
	msk_wr *w = NULL;
	msk_exc_pub *pub = NULL;
	char **names = NULL, path[1200];
	double *row = NULL, dur, t0;
	long nrow;
	int k, rc, ret = 1;

	/* duration */
	if (!isnan(o->dur)) dur = o->dur;
	else if (o->profile) dur = o->cycles * o->ctime;
	else if (o->anta) dur = o->period > 1 ? o->period : 1;
	else dur = 1;
	{
		double n = floor(dur / o->step + 1e-9) + 1;
		if (!isfinite(n) || n > 1e9) {
			fprintf(stderr, PROG ": duration %g s at step %g s makes more than 1e9 rows\n", dur, o->step);
			return 2;
		}
		nrow = (long)n;
	}
	names = calloc((size_t)g->nout + 2, sizeof(char *));
	row = calloc((size_t)g->nout + 2, sizeof(double));
	if (!names || !row) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	if (o->url) {
		if (!(pub = msk_exc_pub_new(o->url, MSK_EXCITATION_CHANNEL))) {
			fprintf(stderr, PROG ": cannot open LCM '%s'\n", o->url);
			goto out;
		}
		for (k = 0; k < g->nout; k++) names[k] = m->mus[g->col[k]].name;
	} else {
		char lab[MSK_NAME + 32];
		int fmt = msk_table_format_for_name(o->out);
		if (!(names[0] = strdup("time[s]"))) goto out;
		for (k = 0; k < g->nout; k++) {
			snprintf(lab, sizeof lab, "%s.excitation[-]", m->mus[g->col[k]].name);
			if (!(names[k + 1] = strdup(lab))) goto out;
		}
		if (!(w = msk_wr_new(g->out, fmt, g->nout + 1, (const char *const *)names, 0))) {
			fprintf(stderr, PROG ": cannot set up the output table\n");
			goto out;
		}
		msk_wr_flush_each(w, o->flush);
		if (o->profile)
			snprintf(path, sizeof path, "fesgen -G %s -n %d -Y %g -d %g%s%s%s%s%s%s%s%s", o->profile, o->cycles, o->ctime, o->step,
			         o->amp ? " -A " : "", o->amp ? o->amp : "", o->tdelay ? " -T " : "", o->tdelay ? o->tdelay : "",
			         o->widen ? " -W " : "", o->widen ? o->widen : "", g->stim ? " (stimulation: current envelope)" : "",
			         o->recruit != RC_NONE ? " (through recruitment)" : "");
		else
			snprintf(path, sizeof path, "fesgen trains: period %g s, duty %g, ramps %g:%g s, antagonist delay %g s, %g s every %g s%s%s",
			         o->period, o->duty, g->rise, g->fall, g->delay_s, dur, o->step,
			         g->stim ? " (stimulation through FES recruitment)" : "", o->recruit != RC_NONE ? " (through recruitment)" : "");
		msk_wr_comment(w, path);
	}
	if (o->verbose)
		fprintf(stderr, PROG ": %d muscles (%d stimulated), %ld rows of %g s\n", g->nout, g->nsel, nrow, o->step);

	t0 = now_s();
	for (long r = 0; r < nrow; r++) {
		double t = (double)r * o->step;
		for (k = 0; k < g->nout; k++) row[k + 1] = excitation_at(g, k, t);
		row[0] = t;
		if (o->realtime) pace(t0, t);
		if (pub) {
			if (msk_exc_pub_send(pub, t, g->nout, (const char *const *)names, row + 1)) {
				fprintf(stderr, PROG ": LCM publish failed at t = %g s\n", t);
				goto out;
			}
		} else if (msk_wr_row(w, row)) {
			fprintf(stderr, PROG ": write error at t = %g s: %s\n", t, strerror(errno ? errno : EIO));
			goto out;
		}
	}
	if (w) {
		rc = tool_close_table(w);
		w = NULL;
		if (rc) goto out;
	}
	ret = 0;
out:
	if (w) msk_wr_close(w);
	if (!o->url && names) for (k = 0; k <= g->nout; k++) free(names[k]);
	free(names); free(row);
	msk_exc_pub_free(pub);
	return ret;
}

int main(int argc, char **argv)
{
	struct opts o;
	struct gen g;
	msk_err err;
	msk_afile af;
	int rc, ret = 1, opened = 0;

	msk_prov_set(argc, argv);
	tool_signals();
	if ((rc = parse(argc, argv, &o))) return rc;
	memset(&err, 0, sizeof err);
	memset(&g, 0, sizeof g);
	g.o = &o;
	g.out = stdout;
	if ((rc = msk_model_open(o.model, &g.m, &err))) { errmsg(&err); return 1; }
	if (o.gfile && msk_model_read_groups(g.m, o.gfile, 0, &err)) { errmsg(&err); msk_model_free(g.m); return 1; }
	if ((rc = setup(&g))) { ret = rc; goto out; }
	if (o.out) {
		if (msk_afile_open(&af, o.out, &err)) { errmsg(&err); goto out; }
		g.out = af.fp;
		opened = 1;
	}
	if ((rc = o.curves ? curves_main(&g) : series_main(&g))) { ret = rc; goto out; }
	if (opened) {
		opened = 0;
		if (msk_afile_commit(&af, &err)) { errmsg(&err); goto out; }
	}
	ret = 0;
out:
	if (opened) msk_afile_abort(&af);
	ret = tool_stdout_close(ret);
	msk_profile_free(g.prof);
	free(g.sel); free(g.col); free(g.pcol); free(g.role); free(g.amp); free(g.tdel); free(g.wid);
	msk_model_free(g.m);
	return ret;
}
