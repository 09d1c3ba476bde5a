/* SPDX-License-Identifier: BSD-2-Clause */
/*
 * gaitfit -- compare simulated joint angles with reference gait kinematics.
 *
 *   gaitfit -f REF [-j LIST] [-e T,..] [-E T,..] [-H COL[:THR]] [-N KIND] [-T CASE]
 *           [-b FILE] [-D K] [-X LIST] [-o FILE] [SIM ...]
 *   gaitfit [-j LIST] [-e T,..] [-H COL[:THR]] [-D K] [-o FILE] SIM ...   (bands only)
 *   gaitfit -F [-m MODEL] -f REF -o FILE [-Q FILE] [-i FILE] [-n MAXEVAL] ... (fit mode)
 *
 * Report mode: every table is brought to % gait cycle (a cycle[%] column, or
 * heel strikes given or detected on a time[s] table), the simulated cycles of
 * all SIM tables are pooled and compared per joint with the reference curve
 * (RMSE, NMSE, R^2, peak error; definitions in lib/msk_gait.h); -b writes the
 * mean +- K SD band of the simulated cycles.  Tables with neither cycle[%]
 * nor heel strikes are compared row by row and must have the same length.
 *
 * Fit mode (-F): muscle excitations of the swinging right leg (pelvis fixed)
 * optimised (lib/fit.c: static-optimisation first guess, NLopt global then
 * local stage) so that the simulation tracks REF; writes the excitation
 * table (-o) and prints the report for the fitted simulation.  Exit 1 when
 * the fit does not converge (the best result is still written).
 */
#include "msk.h"
#include "msk_gait.h"   /* until msk.h includes it */
#include "msk_sim.h"
#include "msk_fit.h"    /* until msk.h includes it */

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define PROG "gaitfit"
#include "tool.h"
#define NP MSK_GAIT_NPTS
#define MAXHS 4096
#define MIN_GAP 0.4     /* s between detected heel strikes */

#define MAXT10 16

/* one row of the paper's Table 10 (share/data/paper_table10.tsv) */
struct t10 { char mov[16], base[MSK_NAME]; double rmse, nmse; };

struct opts {
	struct t10 t10[MAXT10];   /* -T: the rows of that case */
	int nt10;
	const char *ref, *joints, *hs_sim, *hs_ref, *hs_col, *band, *out, *table10, *flip, *model, *gfile;
	double thr, k;
	int nmse, fit, verbose, quiet;
	char **sim;
	int nsim;
	/* fit mode */
	const char *init, *curves_out, *groups;
	double accept_deg;
	int zero;
	msk_fit_opts fo;
	/* walking mode (-W) */
	int walk;
	const char *grf, *prefix, *model_out;
	char model_def[1100];   /* -W without -M: the model beside -o */
	double wstep, ulo, uhi;
};

static void usage(FILE *fp)
{
	fputs("usage: gaitfit [-f REF] [-j LIST] [-e T,..] [-E T,..] [-H COL[:THR]] [-N KIND] [-T CASE]\n"
	      "               [-b FILE] [-D K] [-X LIST] [-o FILE] [SIM ...]\n"
	      "       gaitfit -F [-m MODEL] -f REF|-T CASE -o FILE [-Q FILE] [-i FILE] [-z] [-Y CYCLE] [-k STEP]\n"
	      "               [-g LIST] [-K N] [-B BOUND] [-w W,W,W] [-a EFFORT] [-n MAXEVAL] [-G N] [-s N]\n"
	      "               [-Z SEC] [-A DEG] [-S SEED] [-N KIND] [-v] [-q]\n"
	      "       gaitfit -W [-m MODEL] -f REF [-y GRF] [-E T0,T1] [-X LIST] -o FILE [-Q FILE] [-O PREFIX]\n"
	      "               [-J FILE] [-k STEP] [-U LO:HI] [-Z SEC] [-A DEG] [-q]\n", fp);
}

static void help(void)
{
	usage(stdout);
	printf("\nGoodness of fit of simulated joint angles against reference gait kinematics, per joint,\n"
	      "after normalising every table to 0..100 %% of the gait cycle; mean +- SD bands of many cycles.\n\n"
	      "  -f REF     reference table (TSV, .mot, .sto); 'normal' or 'ms' = $MSK_SHAREDIR/data/gait_NAME.tsv\n"
	      "  -j LIST    joints (columns) to compare [hip_flexion_r,knee_angle_r,ankle_angle_r]\n"
	      "  -e T,T,..  heel-strike times [s] for the SIM tables (cycles between consecutive strikes)\n"
	      "  -E T,T,..  heel-strike times [s] for a time-based REF\n"
	      "  -H COL[:THR]  detect heel strikes where column COL rises through THR [20] (e.g. a vertical\n"
	      "             ground reaction force in N), in tables without -e/-E\n"
	      "             (tables with a cycle[%%] column are already normalised; tables with neither are\n"
	      "             compared row by row and must have the same number of rows)\n"
	      "  -N KIND    NMSE definition in the report: var, energy, range or nrmse [var]\n"
	      "  -T CASE    Table 10 of the paper (CASE normal or ms) beside msk's values, every NMSE kind;\n"
	      "             REF defaults to the shipped gait_CASE.tsv\n"
	      "  -b FILE    write the mean +- K SD band of the simulated cycles to FILE\n"
	      "  -D K       band half-width in SDs (deviations) [1] (was -k)\n"
	      "  -X LIST    negate these joints in the SIM tables (e.g. gait2392's knee_angle, negative in flexion)\n"
	      "  -o FILE    write the report (or, without REF, the band) to FILE (atomically) [stdout]\n"
	      "  -v verbose;  -h help;  -V version\n\n"
	      "fit mode (-F): excitations that make the swinging right leg (pelvis fixed) track REF,\n"
	      "static optimisation first guess, NLopt GN_DIRECT_L then LN_BOBYQA; report on stdout\n"
	      "  -m MODEL   model [default]\n"
	      "  -x FILE    more muscle groups: a table of group, muscle (the format of groups.tsv)\n"
	      "  -o FILE    write the fitted excitation table (time[s], <muscle>.excitation) [required]\n"
	      "  -Q FILE    also write the fitted simulation's joint angles q (cycle[%%], deg) (was -c)\n"
	      "  -i FILE    base excitation from FILE (e.g. an earlier fit) instead of static optimisation\n"
	      "  -z         base excitation zero instead of static optimisation\n"
	      "  -Y CYCLE   cycle duration, s [%g] (was -C)\n"
	      "  -k STEP    integration step, s [0.002] (was -S)\n"
	      "  -g LIST    parameter channels G+/G- or G (groups or muscles) [hip, knee, ankle antagonist pairs]\n"
	      "  -K N       nodes per channel over the cycle [8]\n"
	      "  -B BOUND   node values in [-BOUND, BOUND], 0 < BOUND <= 1 [0.3]\n"
	      "  -w W,W,W   weights of the joints' squared errors [1,1,1]\n"
	      "  -a EFFORT  weight of the mean squared excitation, deg^2 [1]\n"
	      "  -n MAXEVAL simulations in all (0: evaluate the start only) [800]\n"
	      "  -G N       simulations of the global stage [100];  -s N  local starts [2]\n"
	      "  -Z SEC     wall-clock time limit, s [none] (was -t);  -S SEED  random seed [1] (was -R)\n"
	      "  -A DEG     accept as converged at a weighted RMS error <= DEG when the evaluations run out [2]\n"
	      "  -q         no progress line (on stderr when it is a terminal: simulations done of -n, time left)\n\n"
	      "walking mode (-W): excitations of all muscles that make the model with a free pelvis and\n"
	      "foot contact track every free coordinate of REF (computed muscle control, lib/track.c)\n"
	      "  -y GRF     ground reactions: OpenSim ExternalLoads .xml or a foot-force table\n"
	      "  -E T0,T1   the cycle [the first two right heel strikes of GRF]\n"
	      "  -X LIST    negate these reference coordinates (gait2392's knee_angle_r,knee_angle_l)\n"
	      "  -o FILE    excitation table [required];  -Q FILE  states;  -J FILE  the simulated model\n"
	      "  -O PREFIX  PREFIX.ref.tsv, .muscles.tsv, .grf.tsv, .residuals.tsv\n"
	      "  -k STEP    integration step [0.0005];  -U LO:HI  excitation bounds [0:1]\n\n"
	      "examples:\n  gaitfit -f normal -e 0.62,1.85,3.08 sim.tsv\n"
	      "  gaitfit -F -v -f normal -o fit_excitation.tsv -Q fit_angles.tsv > fit_report.tsv\n", MSK_GAIT_CYCLE);
}

static int fnum(const char *opt, const char *s, double lo, double hi, int open_lo, double *v)
{
	char *end;
	errno = 0;
	*v = strtod(s, &end);
	if (end == s || *end || errno || !isfinite(*v) || *v < lo || *v > hi || (open_lo && *v == lo)) {
		fprintf(stderr, PROG ": %s: expected a number in %s%g, %g], found '%s'\n", opt, open_lo ? "(" : "[", lo, hi, s);
		return 2;
	}
	return 0;
}

static int inum(const char *opt, const char *s, long lo, long hi, int *v)
{
	char *end;
	long x;
	errno = 0;
	x = strtol(s, &end, 10);
	if (end == s || *end || errno || x < lo || x > hi) {
		fprintf(stderr, PROG ": %s: expected an integer in [%ld, %ld], found '%s'\n", opt, lo, hi, s);
		return 2;
	}
	*v = (int)x;
	return 0;
}

/* two output names for one file: the same name, or two names of one existing file */
static int same_file(const char *a, const char *b)
{
	struct stat sa, sb;
	if (!strcmp(a, b)) return 1;
	return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

/* -W: the options that apply, the outputs distinct */
static int walk_check(struct opts *o, int nfit)
{
	const char *outs[4], opt[4] = { 'o', 'Q', 'J', 'O' };
	int a, b;
	if (o->fit) { fprintf(stderr, PROG ": give either -F or -W\n"); usage(stderr); return 2; }
	if (!o->ref) { fprintf(stderr, PROG ": -W needs a reference (-f REF)\n"); usage(stderr); return 2; }
	if (!o->out) { fprintf(stderr, PROG ": -W needs -o FILE for the fitted excitation table\n"); usage(stderr); return 2; }
	if (o->nsim) { fprintf(stderr, PROG ": -W takes no SIM operands\n"); usage(stderr); return 2; }
	if (nfit && !strchr("QkZA", nfit)) { fprintf(stderr, PROG ": -%c does not apply to -W\n", nfit); usage(stderr); return 2; }
	if (o->hs_sim || o->band || o->hs_col || o->table10 || o->init || o->groups) { fprintf(stderr, PROG ": -e, -b, -H, -T, -i and -g do not apply to -W\n"); usage(stderr); return 2; }
	o->wstep = o->fo.step == 0.002 ? 0 : o->fo.step;   /* -k given: the walking step [0.0005] */
	if (!o->model_out) {
		/* the fit's model beside the table (the table's msk-state line names it) */
		const char *sl = strrchr(o->out, '/'), *base = sl ? sl + 1 : o->out, *dot = strrchr(base, '.');
		size_t n = dot && dot > base ? (size_t)(dot - o->out) : strlen(o->out);
		snprintf(o->model_def, sizeof o->model_def, "%.*s.msk", (int)n, o->out);
		o->model_out = o->model_def;
	}
	outs[0] = o->out; outs[1] = o->curves_out; outs[2] = o->model_out; outs[3] = o->prefix;
	for (a = 0; a < 4; a++)
		for (b = a + 1; b < 4; b++)
			if (outs[a] && outs[b] && same_file(outs[a], outs[b])) {
				fprintf(stderr, PROG ": -%c and -%c name the same file (%s)\n", opt[a], opt[b], outs[b]);
				usage(stderr); return 2;
			}
	return 0;
}

/* the letters given up for msk's one-letter-one-meaning rule (README,
 * "Options"): the old spelling still works, with a note (-k and -S changed
 * meaning: see gaitfit(1), HISTORY) */
static int old_letter(int ch)
{
	static const struct { char old, now; const char *why; } t[] = {
		{ 'r', 'f', "-r is a coordinate range in msk's tools" },
		{ 'c', 'Q', "-c is an LCM channel in msk's tools" },
		{ 'C', 'Y', "-C is the LCM channel of -L in msk's tools" },
		{ 't', 'Z', "-t is the end time in msk's tools" },
		{ 'M', 'J', "-M lists muscles in msk's tools" },
		{ 'R', 'S', "-R paces to the clock in msk's tools" },
	};
	size_t i;
	for (i = 0; i < sizeof t / sizeof t[0]; i++)
		if (ch == t[i].old) { tool_old_letter(t[i].old, t[i].now, t[i].why); return t[i].now; }
	return ch;
}

static int parse(int argc, char **argv, struct opts *o)
{
	int ch, r = 0, nfit = 0;
	char *end;
	double v;
	memset(o, 0, sizeof *o);
	msk_fit_opts_default(&o->fo);
	o->accept_deg = 2;
	o->joints = "hip_flexion_r,knee_angle_r,ankle_angle_r";
	o->model = "default";
	o->thr = 20;
	o->k = 1;
	o->nmse = MSK_NMSE_VAR;
	o->uhi = 1;
	while ((ch = getopt(argc, argv, "f:r:j:e:E:H:N:T:b:D:k:X:o:FQ:m:c:i:zY:C:S:g:K:B:w:a:n:G:s:Z:t:A:R:vqhVx:Wy:O:J:M:U:")) != -1) {
		ch = old_letter(ch);
		if (strchr("QizYkgKBwanGsZAS", ch)) nfit = ch;
		switch (ch) {
		case 'Q': o->curves_out = optarg; break;
		case 'i': o->init = optarg; break;
		case 'z': o->zero = 1; break;
		case 'Y': r = fnum("-Y", optarg, 0, 100, 1, &o->fo.cycle); break;
		case 'k': r = fnum("-k", optarg, 0, 0.1, 1, &o->fo.step); break;
		case 'g': o->groups = optarg; break;
		case 'K': r = inum("-K", optarg, 1, 64, &o->fo.nodes); break;
		case 'B': r = fnum("-B", optarg, 0, 1, 1, &o->fo.bound); break;
		case 'w': {
			const char *p = optarg;
			int k;
			for (k = 0; k < 3 && !r; k++) {
				o->fo.w[k] = strtod(p, &end);
				if (end == p || !isfinite(o->fo.w[k]) || o->fo.w[k] < 0 || (k < 2 && *end != ',') || (k == 2 && *end)) {
					fprintf(stderr, PROG ": -w: expected three weights W,W,W >= 0, found '%s'\n", optarg);
					r = 2;
				}
				p = end + 1;
			}
			if (!r && o->fo.w[0] + o->fo.w[1] + o->fo.w[2] <= 0) { fprintf(stderr, PROG ": -w: the weights are all zero\n"); r = 2; }
			break;
		}
		case 'a': r = fnum("-a", optarg, 0, 1e9, 0, &o->fo.effort); break;
		case 'n': r = inum("-n", optarg, 0, 100000000, &o->fo.maxeval); break;
		case 'G': r = inum("-G", optarg, 0, 100000000, &o->fo.global); break;
		case 's': r = inum("-s", optarg, 0, 1000, &o->fo.starts); break;
		case 'Z': r = fnum("-Z", optarg, 0, 1e9, 0, &o->fo.maxtime); break;
		case 'A': r = fnum("-A", optarg, 0, 180, 0, &o->accept_deg); break;
		case 'S':   /* an integer: the old -S STEP (now -k) is refused, not taken as a seed */
			r = fnum("-S", optarg, 0, 4294967295.0, 0, &v);
			if (!r && v != floor(v)) { fprintf(stderr, PROG ": -S: the seed is a whole number, found '%s' (the step is -k)\n", optarg); r = 2; }
			o->fo.seed = (unsigned long)v; break;
		case 'f': o->ref = optarg; break;
		case 'j': o->joints = optarg; break;
		case 'e': o->hs_sim = optarg; break;
		case 'E': o->hs_ref = optarg; break;
		case 'H': o->hs_col = optarg; break;
		case 'N':
			if ((o->nmse = msk_gait_nmse_kind(optarg)) < 0) {
				fprintf(stderr, PROG ": -N: unknown NMSE kind '%s' (var, energy, range, nrmse)\n", optarg);
				usage(stderr); return 2;
			}
			break;
		case 'T':
			if (strcmp(optarg, "normal") && strcmp(optarg, "ms")) {
				fprintf(stderr, PROG ": -T: CASE is 'normal' or 'ms', not '%s'\n", optarg);
				usage(stderr); return 2;
			}
			o->table10 = optarg; break;
		case 'b': o->band = optarg; break;
		case 'D':
			o->k = strtod(optarg, &end);
			if (end == optarg || *end || !isfinite(o->k) || o->k < 0) {
				fprintf(stderr, PROG ": -D: expected a number >= 0, found '%s'\n", optarg);
				usage(stderr); return 2;
			}
			break;
		case 'X': o->flip = optarg; break;
		case 'o': o->out = optarg; break;
		case 'F': o->fit = 1; break;
		case 'W': o->walk = 1; break;
		case 'y': o->grf = optarg; break;
		case 'O': o->prefix = optarg; break;
		case 'J': o->model_out = optarg; break;
		case 'U':
			if (sscanf(optarg, "%lf:%lf", &o->ulo, &o->uhi) != 2 || !isfinite(o->ulo) || !isfinite(o->uhi)) {
				fprintf(stderr, PROG ": -U: expected LO:HI, found '%s'\n", optarg);
				r = 2;
			}
			break;
		case 'm': o->model = optarg; break;
		case 'x': o->gfile = optarg; break;
		case 'v': o->verbose = 1; break;
		case 'q': o->quiet = 1; break;
		default: return tool_opt_end(ch, help, usage);
		}
		if (r) { usage(stderr); return r; }
	}
	o->sim = argv + optind;
	o->nsim = argc - optind;
	if (o->hs_col) {
		char *c = strrchr(o->hs_col, ':');
		if (c) {
			o->thr = strtod(c + 1, &end);
			if (end == c + 1 || *end || !isfinite(o->thr)) {
				fprintf(stderr, PROG ": -H: expected COL[:THRESHOLD], found '%s'\n", o->hs_col);
				usage(stderr); return 2;
			}
		}
	}
	if (o->walk) return walk_check(o, nfit);
	if (o->fit) {
		if (!o->ref && !o->table10) { fprintf(stderr, PROG ": -F needs a reference (-f REF or -T CASE)\n"); usage(stderr); return 2; }
		if (!o->out) { fprintf(stderr, PROG ": -F needs -o FILE for the fitted excitation table\n"); usage(stderr); return 2; }
		if (o->nsim) { fprintf(stderr, PROG ": -F takes no SIM operands\n"); usage(stderr); return 2; }
		if (o->init && o->zero) { fprintf(stderr, PROG ": give either -i FILE or -z\n"); usage(stderr); return 2; }
		if (o->hs_sim || o->band || o->flip || o->hs_col) { fprintf(stderr, PROG ": -e, -b, -X and -H do not apply to -F\n"); usage(stderr); return 2; }
		o->fo.accept = o->accept_deg * o->accept_deg;
		o->fo.groups = o->groups;
	} else if (nfit) {
		fprintf(stderr, PROG ": -%c applies to the fit mode only (-F)%s\n", nfit,
		        nfit == 'k' ? " (the band's half-width, once -k, is -D)" : "");
		usage(stderr); return 2;
	}
	if (!o->fit && (o->ref || o->table10) && msk_table_format_for_name(o->out) != MSK_FMT_TSV) {
		fprintf(stderr, PROG ": -o %s: the report has text columns, TSV only (not OpenSim .mot/.sto)\n", o->out);
		usage(stderr); return 2;
	}
	{
		const char *outs[3] = { o->out, o->band, o->curves_out }, opt[3] = { 'o', 'b', 'Q' };
		int a, b;
		for (a = 0; a < 3; a++)
			for (b = a + 1; b < 3; b++)
				if (outs[a] && outs[b] && strcmp(outs[a], "-") && same_file(outs[a], outs[b])) {
					fprintf(stderr, PROG ": -%c and -%c name the same file (%s): one output would overwrite the other\n", opt[a], opt[b], outs[b]);
					usage(stderr); return 2;
				}
	}
	if (!o->ref && !o->table10 && o->band) {
		fprintf(stderr, PROG ": -b needs a reference (-f); without one the band goes to stdout or -o\n");
		usage(stderr); return 2;
	}
	return 0;
}

/* split a comma list into strings (in a copy) */
static int split(const char *s, char ***out, int *n)
{
	char *dup = strdup(s), *save = NULL, *t, **v = NULL;
	int m = 0;
	if (!dup) return MSK_ENOMEM;
	for (t = strtok_r(dup, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
		char **p = realloc(v, sizeof *v * (size_t)(m + 2));
		if (!p) { free(v); free(dup); return MSK_ENOMEM; }
		v = p;
		v[m++] = t;
	}
	if (!m) { free(dup); *out = NULL; *n = 0; return 0; }
	v[m] = dup;   /* keep the buffer to free it */
	*out = v; *n = m;
	return 0;
}

static void free_split(char **v, int n) { if (v) { free(v[n]); free(v); } }

static int parse_times(const char *opt, const char *s, double *hs, int *n)
{
	char *end;
	const char *p = s;
	*n = 0;
	for (;;) {
		double v = strtod(p, &end);
		if (end == p || !isfinite(v) || (*end && *end != ',')) {
			fprintf(stderr, PROG ": %s: expected times T,T,... in s, found '%s'\n", opt, s);
			return 2;
		}
		if (*n >= MAXHS) { fprintf(stderr, PROG ": %s: too many heel strikes\n", opt); return 2; }
		if (*n && !(v > hs[*n - 1])) {
			fprintf(stderr, PROG ": %s: heel strikes must increase (%g after %g)\n", opt, v, hs[*n - 1]);
			return 2;
		}
		hs[(*n)++] = v;
		if (!*end) break;
		p = end + 1;
	}
	if (*n < 2) { fprintf(stderr, PROG ": %s: need at least two heel strikes (one cycle)\n", opt); return 2; }
	return 0;
}

/* The curves of one table: y[(j*ncyc + c)*n + i]. */
struct curves {
	char file[256];
	int cyc;            /* 1: % cycle; 0: rows as read */
	int ncyc;
	long n;
	double *y;
};

static void err_out(const msk_err *e)
{
	char buf[1400];
	msk_err_format(e, buf, sizeof buf);
	fprintf(stderr, PROG ": %s\n", buf);
}

/* a finite number from a cell, with the place of a NaN or a bad cell */
static int cell(const msk_tab *t, long r, int c, double *v)
{
	msk_err e;
	memset(&e, 0, sizeof e);
	if (msk_tab_num(t, r, c, 1, v, &e)) { err_out(&e); return 1; }
	if (!isfinite(*v)) {
		const char *u = t->unit[c];
		fprintf(stderr, PROG ": %s:%ld:%d: column '%s%s%s%s': '%s': gaitfit needs complete curves (no NaN)\n",
		        t->file, t->line[r], c + 1, t->name[c], *u ? "[" : "", u, *u ? "]" : "", msk_tab_str(t, r, c));
		return 1;
	}
	return 0;
}

static int column(const msk_tab *t, int c, double *v)
{
	long r;
	for (r = 0; r < t->nrow; r++) if (cell(t, r, c, v + r)) return 1;
	return 0;
}

static int increasing(const msk_tab *t, int c, const double *v)
{
	long r;
	for (r = 1; r < t->nrow; r++)
		if (!(v[r] > v[r - 1])) {
			fprintf(stderr, PROG ": %s:%ld:%d: column '%s' must increase (%g after %g)\n",
			        t->file, t->line[r], c + 1, t->name[c], v[r], v[r - 1]);
			return 1;
		}
	return 0;
}

static int in_list(char **v, int n, const char *s)
{
	int i;
	for (i = 0; i < n; i++) if (!strcmp(v[i], s)) return 1;
	return 0;
}

/* Read a table and bring the joints to curves.  hs/nhs: given heel strikes
 * (nhs = 0: none).  Returns 0 or 1 (message printed). */
static int load(const char *path, char **joint, int nj, const double *hs_given, int nhs_given,
                const struct opts *o, char **flip, int nflip, struct curves *cv)
{
	msk_tab *t = NULL;
	msk_err e;
	int *jc = NULL, j, ccol, tcol, rc = 1, nhs = 0;
	double *x = NULL, *y = NULL, *hs = NULL;
	long r, nr;

	memset(cv, 0, sizeof *cv);
	memset(&e, 0, sizeof e);
	if (msk_tab_read(path, &t, &e)) { err_out(&e); return 1; }
	snprintf(cv->file, sizeof cv->file, "%s", t->file);
	nr = t->nrow;
	if (nr < 1) { fprintf(stderr, PROG ": %s: no data rows\n", t->file); goto out; }
	jc = malloc(sizeof *jc * (size_t)nj);
	x = malloc(sizeof *x * (size_t)nr);
	y = malloc(sizeof *y * (size_t)nr * (size_t)nj);
	hs = malloc(sizeof *hs * MAXHS);
	if (!jc || !x || !y || !hs) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	for (j = 0; j < nj; j++) {
		double f = 1;
		/* plain or OpenSim 4 state-path columns, units: msk_motion.h */
		if (msk_motion_find(t, joint[j], MSK_COORD_ROT, MSK_MOTION_DEG, &jc[j], &f, &e)) { err_out(&e); goto out; }
		f *= MSK_DEG_PER_RAD;
		if (in_list(flip, nflip, joint[j])) f = -f;
		if (column(t, jc[j], y + (size_t)j * (size_t)nr)) goto out;
		for (r = 0; r < nr; r++) y[(size_t)j * (size_t)nr + (size_t)r] *= f;
	}
	ccol = msk_tab_col(t, "cycle");
	tcol = msk_tab_col(t, "time");
	if (ccol >= 0) {                          /* already in % cycle */
		if (column(t, ccol, x) || increasing(t, ccol, x)) goto out;
		if (nr < 2 || x[0] > 1e-9 || x[nr - 1] < 100 - 1e-9) {
			fprintf(stderr, PROG ": %s: column 'cycle' must cover 0..100 %% (found %g..%g)\n",
			        t->file, x[0], x[nr - 1]);
			goto out;
		}
		cv->cyc = 1; cv->ncyc = 1; cv->n = NP;
		if (!(cv->y = malloc(sizeof(double) * NP * (size_t)nj))) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
		for (j = 0; j < nj; j++)
			if (msk_gait_regrid(x, y + (size_t)j * (size_t)nr, nr, 0, 100, NP, cv->y + (size_t)j * NP)) {
				fprintf(stderr, PROG ": %s: cannot resample %s\n", t->file, joint[j]);
				goto out;
			}
	} else if (nhs_given || o->hs_col) {     /* time table cut into cycles */
		if (tcol < 0) { if (msk_tab_need(t, "time", &tcol, &e)) { err_out(&e); goto out; } }
		if (column(t, tcol, x) || increasing(t, tcol, x)) goto out;
		if (nhs_given) {
			int i;
			for (i = 0; i < nhs_given; i++)
				if (hs_given[i] < x[0] - 1e-9 || hs_given[i] > x[nr - 1] + 1e-9) {
					fprintf(stderr, PROG ": %s: heel strike %g s is outside the record (%g..%g s)\n",
					        t->file, hs_given[i], x[0], x[nr - 1]);
					goto out;
				}
			for (i = 0; i < nhs_given && i < MAXHS; i++) hs[i] = hs_given[i];
			nhs = i;
		} else {
			char name[MSK_NAME];
			int hc;
			double *f;
			const char *colon = strrchr(o->hs_col, ':');
			size_t len = colon ? (size_t)(colon - o->hs_col) : strlen(o->hs_col);
			snprintf(name, sizeof name, "%.*s", (int)len, o->hs_col);
			if (msk_tab_need(t, name, &hc, &e)) { err_out(&e); goto out; }
			if (!(f = malloc(sizeof *f * (size_t)nr))) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
			if (column(t, hc, f)) { free(f); goto out; }
			msk_gait_strikes(x, f, nr, o->thr, MIN_GAP, hs, MAXHS, &nhs);
			free(f);
			if (nhs > MAXHS) nhs = MAXHS;
			if (o->verbose) {
				int i;
				fprintf(stderr, PROG ": %s: heel strikes (%s rising through %g):", t->file, name, o->thr);
				for (i = 0; i < nhs; i++) fprintf(stderr, " %.4f", hs[i]);
				fputc('\n', stderr);
			}
		}
		if (nhs < 2) {
			fprintf(stderr, PROG ": %s: fewer than two heel strikes in the record (%g..%g s): no complete cycle\n",
			        t->file, x[0], x[nr - 1]);
			goto out;
		}
		if (nr < 2) { fprintf(stderr, PROG ": %s: one row is not a cycle\n", t->file); goto out; }
		cv->cyc = 1; cv->ncyc = nhs - 1; cv->n = NP;
		if (!(cv->y = malloc(sizeof(double) * NP * (size_t)cv->ncyc * (size_t)nj))) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
		for (j = 0; j < nj; j++)
			if (msk_gait_cycles(x, y + (size_t)j * (size_t)nr, nr, hs, nhs, NP,
			                    cv->y + (size_t)j * (size_t)cv->ncyc * NP)) {
				fprintf(stderr, PROG ": %s: cannot resample %s\n", t->file, joint[j]);
				goto out;
			}
	} else {                                  /* rows as they are */
		cv->cyc = 0; cv->ncyc = 1; cv->n = nr;
		cv->y = y; y = NULL;
	}
	rc = 0;
out:
	msk_tab_free(t);
	free(jc); free(x); free(y); free(hs);
	if (rc) { free(cv->y); cv->y = NULL; }
	return rc;
}

/* The paper's Table 10 rows of case o->table10 (RMSE [deg], NMSE [%]; NaN =
 * not given), from $MSK_SHAREDIR/data/paper_table10.tsv; 0 or 1 (message
 * printed). */
static int t10_load(struct opts *o)
{
	msk_tab *t = NULL;
	msk_err e;
	char path[1100];
	int cc, cm, cj, cr, cn, rc = 1;
	long r;
	memset(&e, 0, sizeof e);
	snprintf(path, sizeof path, "%s/data/paper_table10.tsv", msk_sharedir());
	if (msk_tab_read(path, &t, &e) || msk_tab_need(t, "case", &cc, &e) || msk_tab_need(t, "movement", &cm, &e) ||
	    msk_tab_need(t, "joint", &cj, &e) || msk_tab_need(t, "rmse", &cr, &e) || msk_tab_need(t, "nmse", &cn, &e)) {
		err_out(&e);
		goto out;
	}
	o->nt10 = 0;
	for (r = 0; r < t->nrow; r++) {
		struct t10 *x = &o->t10[o->nt10];
		if (strcmp(msk_tab_str(t, r, cc), o->table10)) continue;
		if (o->nt10 == MAXT10) {
			fprintf(stderr, PROG ": %s:%ld: more than %d rows for case '%s'\n", t->file, t->line[r], MAXT10, o->table10);
			goto out;
		}
		if (msk_tab_num(t, r, cr, 1, &x->rmse, &e) || msk_tab_num(t, r, cn, 1, &x->nmse, &e)) { err_out(&e); goto out; }
		snprintf(x->mov, sizeof x->mov, "%s", msk_tab_str(t, r, cm));
		snprintf(x->base, sizeof x->base, "%s", msk_tab_str(t, r, cj));
		o->nt10++;
	}
	if (o->nt10 == 0) { fprintf(stderr, PROG ": %s: no rows for case '%s'\n", t->file, o->table10); goto out; }
	rc = 0;
out:
	msk_tab_free(t);
	return rc;
}

/* the Table 10 row of a joint (its name without the side suffix), -1 when none */
static int t10_row(const struct opts *o, const char *joint)
{
	int i;
	size_t l;
	for (i = 0; i < o->nt10; i++) {
		l = strlen(o->t10[i].base);
		if (!strncmp(joint, o->t10[i].base, l) && (joint[l] == 0 || joint[l] == '_')) return i;
	}
	return -1;
}

static void num(FILE *fp, double v) { fputc('\t', fp); msk_print_num(fp, v); }

/* The band over the pooled cycles: TSV, or OpenSim storage when the name
 * ends in .mot/.sto (msk_table_format_for_name). */
static int write_band(FILE *fp, const char *name, const struct opts *o, char **joint, int nj, const double *all,
                      int ncyc, int nfile)
{
	double *mean = malloc(sizeof(double) * NP), *sd = malloc(sizeof(double) * NP * (size_t)nj);
	double *mn = malloc(sizeof(double) * NP * (size_t)nj), *row = malloc(sizeof(double) * (size_t)(1 + 4 * nj));
	char **lab = calloc((size_t)(1 + 4 * nj), sizeof *lab), line[400];
	int j, k, rc = 1, nc = 1 + 4 * nj;
	msk_wr *w = NULL;
	if (!mean || !sd || !mn || !row || !lab) goto nomem;
	for (j = 0; j < nc; j++) if (!(lab[j] = malloc(MSK_NAME + 16))) goto nomem;
	for (j = 0; j < nj; j++) {
		msk_gait_band(all + (size_t)j * (size_t)ncyc * NP, ncyc, NP, mean, sd + (size_t)j * NP);
		memcpy(mn + (size_t)j * NP, mean, sizeof(double) * NP);
	}
	snprintf(lab[0], MSK_NAME + 16, "cycle[%%]");
	for (j = 0; j < nj; j++) {
		snprintf(lab[1 + 4 * j], MSK_NAME + 16, "%s[deg]", joint[j]);
		snprintf(lab[2 + 4 * j], MSK_NAME + 16, "%s.sd[deg]", joint[j]);
		snprintf(lab[3 + 4 * j], MSK_NAME + 16, "%s.lo[deg]", joint[j]);
		snprintf(lab[4 + 4 * j], MSK_NAME + 16, "%s.hi[deg]", joint[j]);
	}
	if (!(w = msk_wr_new(fp, msk_table_format_for_name(name), nc, (const char *const *)lab, 1))) {
		fprintf(stderr, PROG ": cannot set up the band table (a joint named twice in -j?)\n");
		goto out;
	}
	snprintf(line, sizeof line, "gaitfit band: mean and sample SD (n-1) over %d cycle%s from %d table%s; lo, hi = mean -+ %g SD",
	         ncyc, ncyc == 1 ? "" : "s", nfile, nfile == 1 ? "" : "s", o->k);
	msk_wr_comment(w, line);
	for (k = 0; k < NP; k++) {
		row[0] = 100.0 * k / (NP - 1);
		for (j = 0; j < nj; j++) {
			double m = mn[(size_t)j * NP + (size_t)k], s = sd[(size_t)j * NP + (size_t)k];
			row[1 + 4 * j] = m; row[2 + 4 * j] = s; row[3 + 4 * j] = m - o->k * s; row[4 + 4 * j] = m + o->k * s;
		}
		if (msk_wr_row(w, row)) break;
	}
	rc = msk_wr_close(w) ? 1 : 0;
	if (rc) fprintf(stderr, PROG ": write error\n");
	goto out;
nomem:
	fprintf(stderr, PROG ": out of memory\n");
out:
	if (lab) for (j = 0; j < nc; j++) free(lab[j]);
	free(lab); free(row); free(mean); free(sd); free(mn);
	return rc;
}

/* The report of the pooled simulated curves all[(j ncyc + c) n + i] against
 * the reference; what = the first '##' line.  0 or 1 (message printed). */
static int write_report(FILE *out, const struct opts *o, char **joint, int nj, const struct curves *rf,
                        const double *all, int ncyc, long n, double *phase, const char *what)
{
	const struct curves ref = *rf;
	int i, j;
	double *refc = malloc(sizeof(double) * (size_t)n);
	if (!refc) { fprintf(stderr, PROG ": out of memory\n"); return 1; }
	/* compare every joint first, so that a failure leaves no partial report */
	for (j = 0; j < nj; j++) {
		msk_gait_fit f;
		if (ref.ncyc > 1) msk_gait_band(ref.y + (size_t)j * ref.ncyc * (size_t)n, ref.ncyc, (int)n, refc, NULL);
		else memcpy(refc, ref.y + (size_t)j * (size_t)n, sizeof(double) * (size_t)n);
		if (msk_gait_compare(refc, all + (size_t)j * ncyc * (size_t)n, n, ncyc, phase, &f) ||
		    !isfinite(f.rmse)) {
			fprintf(stderr, PROG ": %s: comparison failed: the errors are not finite numbers "
			        "(values too large)\n", joint[j]);
			free(refc);
			return 1;
		}
	}
	fprintf(out, "## %s\n", msk_prov_command());
	fprintf(out, "%s\n", what);
	if (ref.ncyc > 1) fprintf(out, "## reference: mean of its %d cycles\n", ref.ncyc);
	if (o->table10) {
		fprintf(out, "## paper: Cardona & Garcia Cena 2019, Table 10, %s gait; NaN = not given "
		        "(the PwMS ankle RMSE is missing from the text)\n", o->table10);
		fprintf(out, "## nmse.var = 100 sum(e^2)/sum((ref-mean)^2); nmse.energy = 100 sum(e^2)/sum(ref^2); "
		        "nmse.range = 100 mse/range^2; nmse.nrmse = 100 rmse/range\n");
		fprintf(out, "## implied.KIND = the NMSE of KIND that an error of the paper's RMSE (a constant offset) "
		        "has against this reference: the kind whose implied value is nearest paper_nmse is the "
		        "definition the paper's numbers are consistent with\n");
		fputs("# movement\tjoint\tpaper_rmse[deg]\trmse[deg]\tpaper_nmse[%]\tnmse.var[%]\tnmse.energy[%]"
		      "\tnmse.range[%]\tnmse.nrmse[%]\tr2\tn_cycles\timplied.var[%]\timplied.energy[%]"
		      "\timplied.range[%]\timplied.nrmse[%]\n", out);
	} else {
		fprintf(out, "## nmse[%%] = %s\n",
		        o->nmse == MSK_NMSE_VAR ? "100 sum((ref-sim)^2) / sum((ref-mean(ref))^2) (variance-normalised)" :
		        o->nmse == MSK_NMSE_ENERGY ? "100 sum((ref-sim)^2) / sum(ref^2) (energy-normalised)" :
		        o->nmse == MSK_NMSE_RANGE ? "100 mean((ref-sim)^2) / (max(ref)-min(ref))^2 (range-normalised)" :
		        "100 rmse / (max(ref)-min(ref)) (range-normalised RMSE)");
		fputs("## r2 = 1 - sum((ref-sim)^2)/sum((ref-mean(ref))^2); peak_error = max |sim-ref|\n", out);
		fputs("# joint\trmse[deg]\tnmse[%]\tr2\tpeak_error[deg]\tpeak_phase[%]\tn_cycles\n", out);
	}
	for (j = 0; j < nj; j++) {
		msk_gait_fit f;
		if (ref.ncyc > 1) msk_gait_band(ref.y + (size_t)j * ref.ncyc * (size_t)n, ref.ncyc, (int)n, refc, NULL);
		else memcpy(refc, ref.y + (size_t)j * (size_t)n, sizeof(double) * (size_t)n);
		if (msk_gait_compare(refc, all + (size_t)j * ncyc * (size_t)n, n, ncyc, phase, &f)) {
			fprintf(stderr, PROG ": %s: comparison failed\n", joint[j]);
			free(refc); return 1;
		}
		if (o->table10) {
			int r = t10_row(o, joint[j]);
			fprintf(out, "%s\t%s", r >= 0 ? o->t10[r].mov : "-", joint[j]);
			num(out, r >= 0 ? o->t10[r].rmse : NAN); num(out, f.rmse);
			num(out, r >= 0 ? o->t10[r].nmse : NAN);
			for (i = 0; i < MSK_NMSE_N; i++) num(out, f.nmse[i]);
			num(out, f.r2);
			fprintf(out, "\t%d", ncyc);
			{
				msk_gait_fit g;
				double pr = r >= 0 ? o->t10[r].rmse : NAN;
				long q;
				for (q = 0; q < n; q++) phase[q] = refc[q] + (isfinite(pr) ? pr : 0);
				msk_gait_compare(refc, phase, n, 1, NULL, &g);
				for (q = 0; q < n; q++) phase[q] = n > 1 ? 100.0 * q / (n - 1) : 0;
				for (i = 0; i < MSK_NMSE_N; i++) num(out, isfinite(pr) ? g.nmse[i] : NAN);
			}
			fputc('\n', out);
		} else {
			fputs(joint[j], out);
			num(out, f.rmse); num(out, f.nmse[o->nmse]); num(out, f.r2);
			num(out, f.peak); num(out, f.peak_phase);
			fprintf(out, "\t%d\n", ncyc);
		}
	}
	free(refc);
	return 0;
}

/* ---------------- fit mode ---------------- */
static msk_progress prog;
static int prog_shown;
static void progress(void *ctx, const char *line)
{
	(void)ctx;
	if (prog_shown) { fputc('\n', stderr); prog_shown = 0; }
	fprintf(stderr, PROG ": %s\n", line);
}
/* the progress line (a terminal only): simulations of the budget, time left */
static void tick(void *ctx, int nev, int maxeval)
{
	const char *l = msk_progress_line(&prog, nev);
	(void)ctx; (void)maxeval;
	if (l) { fprintf(stderr, "\r%s  ", l); prog_shown = 1; }
}

/* The "msk-state:" line (msk_cli_state_read, msk-tables(5)) that makes
 * simulate start where the fit's simulations start: the step, every free
 * coordinate of the model at its initial value (the fitted ones and those
 * the fit locks), the fitted ones' speeds, the locked ones as -K.  0 or -1
 * (out of memory). */
static int state_line(const msk_model *m, const msk_fit *F, double step, char **out)
{
	static const char *const opt[3] = { " -p ", " -w ", " -K " };
	const double *q0, *qd0;
	const msk_model *fm = msk_fit_model(F);
	size_t cap = 256, len;
	char *s = malloc(cap), piece[MSK_NAME + 64];
	int pass, c, first;
	if (!s) return -1;
	msk_fit_initial(F, &q0, &qd0, NULL, NULL);
	len = (size_t)snprintf(s, cap, MSK_CLI_STATE " -k %.17g -d %.17g", step, step);
	for (pass = 0; pass < 3; pass++) {
		first = 1;
		for (c = 0; c < m->ncoord; c++) {
			const msk_coord *mc = &m->coord[c];
			double u = mc->type == MSK_COORD_ROT ? MSK_DEG_PER_RAD : 1;
			size_t k;
			if (mc->indep >= 0 || mc->locked) continue;             /* not a free coordinate of the model */
			if (pass == 1 && fm->coord[c].locked) continue;          /* -w: the fitted ones */
			if (pass == 2 && !fm->coord[c].locked) continue;         /* -K: those the fit locks */
			if (pass == 2) k = (size_t)snprintf(piece, sizeof piece, "%s%s", first ? opt[pass] : ",", mc->name);
			else k = (size_t)snprintf(piece, sizeof piece, "%s%s=%.17g", first ? opt[pass] : ",", mc->name,
			                          (pass ? qd0[c] : q0[c]) * u);
			if (len + k + 1 > cap) {
				char *p = realloc(s, cap = 2 * (len + k + 1));
				if (!p) { free(s); return -1; }
				s = p;
			}
			memcpy(s + len, piece, k + 1);
			len += k;
			first = 0;
		}
	}
	*out = s;
	return 0;
}

static void ref_path(const char *arg, char *path, size_t n)
{
	if (!strchr(arg, '/') && !strchr(arg, '.')) snprintf(path, n, "%s/data/gait_%s.tsv", msk_sharedir(), arg);
	else snprintf(path, n, "%s", arg);
}

/* -i FILE: excitations (time[s] or cycle[%], <muscle>.excitation) linear in
 * time at the nf frame times into u[f nmus + i]; 0 or 1 (message printed) */
static int read_init(const char *path, const msk_model *m, double T, int nf, double *u)
{
	msk_tab *t = NULL;
	msk_err e;
	int tc, cc, c, rc = 1, f;
	long r;
	double *x = NULL, *y = NULL;
	memset(&e, 0, sizeof e);
	if (msk_tab_read(path, &t, &e)) { err_out(&e); return 1; }
	tc = msk_tab_col(t, "time");
	cc = msk_tab_col(t, "cycle");
	if (tc < 0 && cc < 0) { fprintf(stderr, PROG ": %s:%ld: missing column 'time' (or 'cycle')\n", t->file, t->hdr_line); goto out; }
	if (t->nrow < 2) { fprintf(stderr, PROG ": %s: needs at least two rows\n", t->file); goto out; }
	x = malloc(sizeof *x * (size_t)t->nrow);
	y = malloc(sizeof *y * (size_t)t->nrow);
	if (!x || !y) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	if (column(t, tc >= 0 ? tc : cc, x) || increasing(t, tc >= 0 ? tc : cc, x)) goto out;
	if (tc < 0) for (r = 0; r < t->nrow; r++) x[r] *= T / 100;
	if (x[0] > 1e-9 || x[t->nrow - 1] < T - 1e-9) {
		fprintf(stderr, PROG ": %s: the excitations cover %g..%g s, not the cycle 0..%g s\n", t->file, x[0], x[t->nrow - 1], T);
		goto out;
	}
	memset(u, 0, sizeof(double) * (size_t)nf * (size_t)m->nmus);
	for (c = 0; c < t->ncol; c++) {
		const char *nm = t->name[c], *dot = strrchr(nm, '.');
		char base[MSK_NAME * 2];
		int mi;
		long k = 0;
		if (c == tc || c == cc) continue;
		if (!dot || strcmp(dot, ".excitation")) {
			fprintf(stderr, PROG ": %s:%ld:%d: column '%s': not '<muscle>.excitation'\n", t->file, t->hdr_line, c + 1, nm);
			goto out;
		}
		snprintf(base, sizeof base, "%.*s", (int)(dot - nm), nm);
		if ((mi = msk_model_muscle(m, base)) < 0 || m->mus[mi].placeholder) {
			fprintf(stderr, PROG ": %s:%ld:%d: column '%s': no muscle '%s' in model %s\n", t->file, t->hdr_line, c + 1, nm, base, m->name);
			goto out;
		}
		if (column(t, c, y)) goto out;
		for (r = 0; r < t->nrow; r++)
			if (y[r] < 0 || y[r] > 1) {
				fprintf(stderr, PROG ": %s:%ld:%d: column '%s': excitation %s outside [0, 1]\n", t->file, t->line[r], c + 1, nm, msk_num(y[r]).s);
				goto out;
			}
		for (f = 0; f < nf; f++) {
			double tf = T * f / (nf - 1), w;
			while (k + 2 < t->nrow && x[k + 1] < tf) k++;
			w = (tf - x[k]) / (x[k + 1] - x[k]);
			if (w < 0) w = 0;
			if (w > 1) w = 1;
			u[f * m->nmus + mi] = (1 - w) * y[k] + w * y[k + 1];
		}
	}
	rc = 0;
out:
	msk_tab_free(t);
	free(x); free(y);
	return rc;
}

/* -F: the reference as the fit wants it: refr[f nj + j] the mean of its
 * cycles in rad, qfix[c] the locked coordinates at its 0 % where it has them
 * (NaN otherwise); 0 or 1 (message printed) */
static int fit_reference(const struct opts *o, const msk_model *m, const char *path, char **joint, int nj,
                         const double *hs_ref, int nhs_ref, const struct curves *ref, double *refr, double *qfix)
{
	msk_tab *rt = NULL;
	struct curves fixc;
	msk_err err;
	char **fix = malloc(sizeof(char *) * (size_t)(m->ncoord + 1));
	int i, j, f, nfix = 0, ret = 1;
	memset(&fixc, 0, sizeof fixc);
	if (!fix) { fprintf(stderr, PROG ": out of memory\n"); return 1; }
	for (j = 0; j < nj; j++) {
		double mean[NP];
		msk_gait_band(ref->y + (size_t)j * ref->ncyc * NP, ref->ncyc, NP, mean, NULL);
		for (f = 0; f < NP; f++) refr[f * nj + j] = mean[f] / MSK_DEG_PER_RAD;
	}
	for (i = 0; i < m->ncoord; i++) qfix[i] = NAN;
	memset(&err, 0, sizeof err);
	if (msk_tab_read(path, &rt, &err)) { err_out(&err); goto out; }
	for (i = 0; i < m->ncoord; i++) {
		const msk_coord *c = &m->coord[i];
		if (c->indep >= 0 || c->locked || c->type != MSK_COORD_ROT || in_list(joint, nj, c->name)) continue;
		if (msk_tab_col(rt, c->name) >= 0) fix[nfix++] = (char *)c->name;
	}
	if (nfix) {
		if (load(path, fix, nfix, hs_ref, nhs_ref, o, NULL, 0, &fixc)) goto out;
		for (j = 0; j < nfix; j++) {
			double v = 0;
			int c;
			for (c = 0; c < fixc.ncyc; c++) v += fixc.y[((size_t)j * fixc.ncyc + c) * NP];
			qfix[msk_model_coord(m, fix[j])] = v / fixc.ncyc / MSK_DEG_PER_RAD;
		}
	}
	ret = 0;
out:
	msk_tab_free(rt);
	free(fixc.y); free(fix);
	return ret;
}

/* -F -o FILE: the fitted excitation table with its provenance, into af (open
 * on o->out; the caller commits it once every output is written); rc the
 * fit's status (nonzero: not converged); 0 or 1 (message printed) */
static int write_excitation(const struct opts *o, const msk_model *m, const msk_fit *F, char **joint, int nj,
                            const msk_fit_result *res, int rc, const double *u, msk_afile *afp)
{
	msk_afile af = *afp;
	msk_wr *wr = NULL;
	char line[4096], **labels = NULL;
	double *row = NULL, T = o->fo.cycle;
	const double *q0, *qd0;
	const int *use;
	int i, j, f, nm = m->nmus, ncol = 1, nuse, ret = 1;
	size_t len;
	msk_fit_initial(F, &q0, &qd0, &nuse, &use);
	for (i = 0; i < nm; i++) if (!m->mus[i].placeholder) ncol++;
	labels = calloc((size_t)ncol, sizeof(char *));
	row = malloc(sizeof(double) * (size_t)ncol);
	if (!labels || !row) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	labels[0] = strdup("time[s]");
	for (i = 0, j = 1; i < nm; i++)
		if (!m->mus[i].placeholder) {
			char b[MSK_NAME + 16];
			snprintf(b, sizeof b, "%s.excitation", m->mus[i].name);
			labels[j++] = strdup(b);
		}
	for (j = 0; j < ncol; j++) if (!labels[j]) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	if (!(wr = msk_wr_new(af.fp, msk_table_format_for_name(o->out), ncol, (const char *const *)labels, 1))) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	snprintf(line, sizeof line, "gaitfit (msk " MSK_VERSION ") -F -m %s -f %s -Y %g -k %g -K %d -B %g -n %d -G %d -s %d -S %lu: muscle excitations "
	         "fitted so that the %s leg (pelvis welded to the ground) tracks the reference; rows at the reference's "
	         "frames (1 %% of the cycle), linear in time between rows", o->model, o->ref ? o->ref : o->table10, T, o->fo.step, o->fo.nodes,
	         o->fo.bound, o->fo.maxeval, o->fo.global, o->fo.starts, o->fo.seed,
	         strstr(joint[0], "_l") ? "left" : "right");
	msk_wr_comment(wr, line);
	len = (size_t)snprintf(line, sizeof line, "initial state (the smoothed reference at 0 %%):");
	for (j = 0; j < nj && len < sizeof line; j++) {
		int c = msk_model_coord(m, joint[j]);
		len += (size_t)snprintf(line + len, sizeof line - len, " %s=%.6g deg, %.6g deg/s;", joint[j], q0[c] * MSK_DEG_PER_RAD, qd0[c] * MSK_DEG_PER_RAD);
	}
	if (len < sizeof line) snprintf(line + len, sizeof line - len, " all other coordinates locked (reference's values at 0 %% where it has them, else defaults)");
	msk_wr_comment(wr, line);
	{
		char *st = NULL;
		if (state_line(m, F, o->fo.step, &st)) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
		msk_wr_comment(wr, st);
		free(st);
	}
	len = (size_t)snprintf(line, sizeof line, "base excitation: %s; %d muscles fitted (the others 0)",
	                       o->init ? o->init : o->zero ? "zero" : "static optimisation (minimum sum of squared activations, activation dynamics inverted)", nuse);
	msk_wr_comment(wr, line);
	len = (size_t)snprintf(line, sizeof line, "result: cost %.6g deg^2 (start %.6g), rmse", res->cost, res->cost0);
	for (j = 0; j < nj && j < 8 && len < sizeof line; j++)
		len += (size_t)snprintf(line + len, sizeof line - len, " %s %.4f deg%s", joint[j], res->rmse[j], j + 1 < nj ? "," : "");
	if (len < sizeof line)
		snprintf(line + len, sizeof line - len, "; %d simulations, %.1f s; %s", res->nevals, res->seconds,
		         rc ? "NOT CONVERGED (best result found)" : "converged");
	msk_wr_comment(wr, line);
	for (f = 0; f < NP; f++) {
		row[0] = msk_fit_time(F, f);
		for (i = 0, j = 1; i < nm; i++) if (!m->mus[i].placeholder) row[j++] = u[f * nm + i];
		if (msk_wr_row(wr, row)) break;
	}
	i = msk_wr_close(wr);
	wr = NULL;
	if (i) { fprintf(stderr, PROG ": %s: write error\n", o->out); goto out; }
	ret = 0;
out:
	if (wr) msk_wr_close(wr);
	if (labels) for (j = 0; j < ncol; j++) free(labels[j]);
	free(labels); free(row);
	return ret;
}

/* -F -Q FILE: the fitted simulation's angles all[j NP + f] in deg, into cf
 * (open on o->curves_out; the caller commits it); 0 or 1 */
static int write_fit_angles(const struct opts *o, char **joint, int nj, const double *all, msk_afile *cfp)
{
	msk_afile cf = *cfp;
	msk_wr *wr = NULL;
	char line[400], **clab = NULL;
	double *crow = NULL;
	int j, f, ret = 1;
	if (!(clab = calloc((size_t)nj + 1, sizeof *clab)) || !(crow = malloc(sizeof(double) * ((size_t)nj + 1)))) {
		fprintf(stderr, PROG ": out of memory\n");
		goto out;
	}
	for (j = 0; j <= nj; j++) {
		char b[MSK_NAME + 16];
		if (j == 0) snprintf(b, sizeof b, "cycle[%%]");
		else snprintf(b, sizeof b, "%s[deg]", joint[j - 1]);
		if (!(clab[j] = strdup(b))) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	}
	if (!(wr = msk_wr_new(cf.fp, msk_table_format_for_name(o->curves_out), nj + 1, (const char *const *)clab, 1))) {
		fprintf(stderr, PROG ": cannot set up the -Q table (a joint named twice in -j?)\n");
		goto out;
	}
	snprintf(line, sizeof line, "gaitfit -F: the fitted simulation's joint angles, 0..100 %% of the %g s cycle", o->fo.cycle);
	msk_wr_comment(wr, line);
	for (f = 0; f < NP; f++) {
		crow[0] = 100.0 * f / (NP - 1);
		for (j = 0; j < nj; j++) crow[1 + j] = all[(size_t)j * NP + f];
		if (msk_wr_row(wr, crow)) break;
	}
	j = msk_wr_close(wr);
	wr = NULL;
	if (j) { fprintf(stderr, PROG ": %s: write error\n", o->curves_out); goto out; }
	ret = 0;
out:
	if (wr) msk_wr_close(wr);
	if (clab) for (j = 0; j <= nj; j++) free(clab[j]);
	free(clab); free(crow);
	return ret;
}

static int fit_main(struct opts *o, char **joint, int nj, const double *hs_ref, int nhs_ref)
{
	msk_model *m = NULL;
	msk_fit *F = NULL;
	msk_err err;
	struct curves ref;
	msk_fit_result res;
	char path[1100], what[2048];
	double *refr = NULL, *qfix = NULL, *x = NULL, *sim = NULL, *all = NULL, *u = NULL, phase[NP], T;
	int ret = 1, rc, j, f, np, nm, aopen = 0, copen = 0;
	msk_afile af, cf;

	memset(&ref, 0, sizeof ref);
	memset(&err, 0, sizeof err);
	memset(&res, 0, sizeof res);
	ref_path(o->ref ? o->ref : o->table10, path, sizeof path);
	if (load(path, joint, nj, hs_ref, nhs_ref, o, NULL, 0, &ref)) goto out;
	if (!ref.cyc) {
		fprintf(stderr, PROG ": %s: the fit needs the reference over one gait cycle: a cycle[%%] column, or a time[s] "
		        "column with heel strikes (-E, -H)\n", ref.file);
		goto out;
	}
	if ((rc = msk_model_open(o->model, &m, &err))) { err_out(&err); goto out; }
	if (o->gfile && (rc = msk_model_read_groups(m, o->gfile, 0, &err))) { err_out(&err); goto out; }
	T = o->fo.cycle;
	refr = malloc(sizeof(double) * NP * (size_t)nj);
	qfix = malloc(sizeof(double) * (size_t)m->ncoord);
	if (!refr || !qfix) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	if (fit_reference(o, m, path, joint, nj, hs_ref, nhs_ref, &ref, refr, qfix)) goto out;
	o->fo.so = !o->init && !o->zero;
	if (o->verbose) { o->fo.progress = progress; o->fo.ctx = NULL; }
	if (!o->quiet && isatty(2)) {
		msk_progress_start(&prog, PROG " -F", "simulations", o->fo.maxeval, 0.5);
		o->fo.tick = tick;
	}
	if ((rc = msk_fit_new(m, nj, (const char *const *)joint, NP, refr, qfix, &o->fo, &F, &err))) {
		fprintf(stderr, PROG ": fit setup: %s\n", err.msg);
		goto out;
	}
	nm = m->nmus;
	np = msk_fit_nparams(F);
	x = calloc((size_t)np + 1, sizeof(double));
	u = malloc(sizeof(double) * NP * (size_t)nm);
	sim = malloc(sizeof(double) * NP * (size_t)nj);
	all = malloc(sizeof(double) * NP * (size_t)nj);
	if (!x || !u || !sim || !all) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	if (o->init) {
		if (read_init(o->init, m, T, NP, u)) goto out;
		msk_fit_set_base(F, u);
	}
	if (o->verbose) {
		msk_so_info si;
		msk_fit_so(F, NULL, NULL, NULL, &si);
		fprintf(stderr, PROG ": static optimisation over %d frames: %d active-set solves, %s, max relative moment residual %.3g\n",
		        NP, si.iter, si.converged ? "KKT conditions met" : "KKT conditions NOT met", si.resid);
	}
	memset(&err, 0, sizeof err);
	rc = msk_fit_run(F, x, &res, &err);
	if (prog_shown) { fputc('\n', stderr); prog_shown = 0; }
	if (rc && rc != MSK_ECONVERGE) { fprintf(stderr, PROG ": fit: %s\n", err.msg); goto out; }
	/* the fitted simulation */
	{
		int failed = 0;
		msk_err e2;
		memset(&e2, 0, sizeof e2);
		msk_fit_eval(F, x, sim, NULL, &failed, &e2);
		if (failed) { fprintf(stderr, PROG ": the fitted simulation fails: %s\n", e2.msg); rc = MSK_ECONVERGE; }
		for (j = 0; j < nj; j++)
			for (f = 0; f < NP; f++) all[(size_t)j * NP + f] = failed ? 0 : sim[f * nj + j] * MSK_DEG_PER_RAD;
	}
	msk_fit_excitation(F, x, u);
	/* all outputs or none: both written (and flushed) before either is committed */
	if (msk_afile_open(&af, o->out, &err)) { err_out(&err); goto out; }
	aopen = 1;
	if (o->curves_out) {
		if (msk_afile_open(&cf, o->curves_out, &err)) { err_out(&err); goto out; }
		copen = 1;
	}
	if (write_excitation(o, m, F, joint, nj, &res, rc, u, &af)) goto out;
	if (o->curves_out && write_fit_angles(o, joint, nj, all, &cf)) goto out;
	aopen = 0;
	if (msk_afile_commit(&af, &err)) { err_out(&err); goto out; }
	if (copen) {
		copen = 0;
		if (msk_afile_commit(&cf, &err)) { err_out(&err); goto out; }
	}
	/* report */
	for (f = 0; f < NP; f++) phase[f] = 100.0 * f / (NP - 1);
	snprintf(what, sizeof what, "## gaitfit -F -f %s: the fitted simulation (msk forward dynamics, pelvis fixed, %s) "
	         "against the reference, 0..100 %% cycle (101 points); excitations in %s",
	         ref.file, rc ? "NOT converged" : "converged", o->out);
	if (write_report(stdout, o, joint, nj, &ref, all, 1, NP, phase, what)) goto out;
	if (rc) {
		fprintf(stderr, PROG ": %s; the best result found is written to %s\n", err.msg[0] ? err.msg : "the fit did not converge", o->out);
		goto out;
	}
	ret = 0;
out:
	if (aopen) msk_afile_abort(&af);
	if (copen) msk_afile_abort(&cf);
	msk_fit_free(F);
	msk_model_free(m);
	free(ref.y); free(refr); free(qfix); free(x); free(sim); free(all); free(u);
	return ret;
}

/* ---- walking mode (-W): both legs, free pelvis, foot contact (lib/track.c) ---- */

static void walk_progress(void *ctx, double done, double total)
{
	const struct opts *o = ctx;
	static msk_progress p;
	static int started;
	const char *l;
	if (o->quiet || !isatty(2)) return;
	if (!started) { msk_progress_start(&p, PROG, "s", total, 0.5); started = 1; }
	if ((l = msk_progress_line(&p, done))) { fprintf(stderr, "\r%s  ", l); prog_shown = 1; }
}

/* a TSV table of frames: time plus ncol columns from get(f, k) */
typedef double (*walk_get)(const msk_track_res *r, int f, int k, const void *ctx);
static int walk_write(const char *path, const char *what, int ncol, const char *const *names, const msk_track_res *r,
                      walk_get get, const void *ctx, const char *state, msk_afile *af, int *opened)
{
	msk_err e;
	msk_wr *w;
	double *row = malloc(sizeof(double) * (size_t)(ncol + 1));
	const char **lab = malloc(sizeof(char *) * (size_t)(ncol + 1));
	int f, k, rc = 1;
	memset(&e, 0, sizeof e);
	if (!row || !lab) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	if (msk_afile_open(af, path, &e)) { err_out(&e); goto out; }
	*opened = 1;
	lab[0] = "time[s]";
	for (k = 0; k < ncol; k++) lab[k + 1] = names[k];
	if (!(w = msk_wr_new(af->fp, msk_table_format_for_name(path), ncol + 1, lab, 1))) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	msk_wr_comment(w, what);
	if (state) msk_wr_comment(w, state);
	for (f = 0; f < r->nfr; f++) {
		row[0] = r->t[f];
		for (k = 0; k < ncol; k++) row[k + 1] = get(r, f, k, ctx);
		if (msk_wr_row(w, row)) { msk_wr_close(w); fprintf(stderr, PROG ": %s: write error\n", path); goto out; }
	}
	if (msk_wr_close(w) || fflush(af->fp) || ferror(af->fp)) { fprintf(stderr, PROG ": %s: write error\n", path); goto out; }
	rc = 0;
out:
	free(row); free(lab);
	return rc;
}

struct wcol { int kind, idx; double scale; };   /* kind: 0 q, 1 qref, 2 a, 3 f, 4 grf, 5 grf_ref, 6 res, 7 rsv, 8 tau, 9 u */
static double walk_cell(const msk_track_res *r, int f, int k, const void *ctx)
{
	const struct wcol *c = (const struct wcol *)ctx + k;
	size_t nc = (size_t)r->nc, nm = (size_t)r->nm;
	switch (c->kind) {
	case 0: return r->q[f * nc + c->idx] * c->scale;
	case 1: return r->qref[f * nc + c->idx] * c->scale;
	case 2: return r->a[f * nm + c->idx];
	case 3: return r->f[f * nm + c->idx];
	case 4: return r->grf[6 * f + c->idx];
	case 5: return r->grf_ref[6 * f + c->idx];
	case 6: return r->res[6 * f + c->idx];
	case 7: return r->rsv[f * nc + c->idx];
	case 8: return r->tau[f * nc + c->idx];
	default: return r->u[f * nm + c->idx];
	}
}

/* the excitation table simulate re-runs: the initial activations at t0, then
 * each control interval's excitation at its first and last step midpoints
 * (simulate holds the input at the step midpoint, linear between rows); the
 * joint reserves as <coord>.torque[N*m] and the pelvis residuals as the
 * wrench the fit applied (msk_sim_root_wrench at the interval's start:
 * force at the pelvis origin and moment, ground axes), held the same way */
static int walk_excitation(const char *path, const msk_track_res *r, double step, int sub, const char *state, msk_afile *af, int *opened)
{
	static const char *const wn[6] = { "force_x[N]", "force_y[N]", "force_z[N]", "moment_x[N*m]", "moment_y[N*m]", "moment_z[N*m]" };
	const msk_model *m = r->sim;
	const char *root = r->skel->body[r->skel->joint[r->skel->coord[r->nc - 6].joint].child].name;
	msk_err e;
	msk_wr *w;
	int nm = r->nm, nc = r->nc, ncm = r->nc - 6, i, f, k, nu, nt, rc = 1;
	char (*nm_)[MSK_NAME + 24] = malloc(sizeof *nm_ * (size_t)(nm + nc + 6));
	int *idx = malloc(sizeof(int) * (size_t)(nm + nc + 7));
	const char **lab = malloc(sizeof(char *) * (size_t)(nm + nc + 7));
	double *row = malloc(sizeof(double) * (size_t)(nm + nc + 7));
	memset(&e, 0, sizeof e);
	if (!nm_ || !lab || !row || !idx) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	lab[0] = "time[s]";
	for (i = 0, k = 0; i < nm; i++) if (!m->mus[i].placeholder) { snprintf(nm_[k], sizeof nm_[k], "%s.excitation", m->mus[i].name); lab[k + 1] = nm_[k]; idx[k++] = i; }
	nu = k;
	for (i = 0; i < ncm; i++) if (r->free[i]) { snprintf(nm_[k], sizeof nm_[k], "%s.torque[N*m]", r->skel->coord[i].name); lab[k + 1] = nm_[k]; idx[k++] = i; }
	nt = k - nu;
	for (i = 0; i < 6; i++) { snprintf(nm_[k], sizeof nm_[k], "%s.%s", root, wn[i]); lab[k + 1] = nm_[k]; idx[k++] = i; }
	if (msk_afile_open(af, path, &e)) { err_out(&e); goto out; }
	*opened = 1;
	if (!(w = msk_wr_new(af->fp, msk_table_format_for_name(path), k + 1, lab, 1))) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	msk_wr_comment(w, "gaitfit -W: fitted excitations of the whole cycle (computed muscle control, lib/track.c), the joint reserves "
	               "(<coord>.torque) and the pelvis residuals as a wrench at the pelvis origin, ground axes; re-run: simulate this.tsv "
	               "(the msk-state line names the fit's model, the floor, -F -f -T and the initial state, pelvis included)");
	if (state) msk_wr_comment(w, state);
	for (f = -1; f + 1 < r->nfr; f++) {
		int pass, g = f < 0 ? 0 : f;
		double wr[6];
		msk_sim_root_wrench(r->q + (size_t)g * nc + ncm, r->res + 6 * g, wr, wr + 3);
		for (pass = f < 0; pass < 2; pass++) {
			row[0] = f < 0 ? r->t[0] : r->t[f] + (pass ? sub - 0.5 : 0.5) * step;
			for (k = 0; k < nu; k++) row[k + 1] = f < 0 ? (idx[k] < 512 ? r->u0[idx[k]] : 0) : r->u[(size_t)f * nm + idx[k]];
			for (k = nu; k < nu + nt; k++) row[k + 1] = r->rsv[(size_t)g * nc + idx[k]];
			for (k = 0; k < 6; k++) row[nu + nt + k + 1] = wr[k];
			if (msk_wr_row(w, row)) goto werr;
		}
	}
	if (msk_wr_close(w) || fflush(af->fp) || ferror(af->fp)) { fprintf(stderr, PROG ": %s: write error\n", path); goto out; }
	rc = 0;
	goto out;
werr:
	msk_wr_close(w);
	fprintf(stderr, PROG ": %s: write error\n", path);
out:
	free(nm_); free(lab); free(row); free(idx);
	return rc;
}

/* the summary against the bounds of issue 10 on stdout */
static void walk_report(const msk_track_res *r, const struct opts *o)
{
	const msk_model *s = r->skel;
	int c;
	double fb = 0.02 * r->fext, mb = 0.01 * r->com_h * r->fext;
	printf("# quantity\tvalue\tunit\tbound\tmet\n");
	printf("## gaitfit -W: cycle %.6g..%.6g s, %d frames, %.3g s wall time; body weight %.6g N (mass x %.4g), "
	       "reference pelvis height %+.4g m (RMS %.3g m about that)\n", r->t0, r->t1, r->nfr, r->seconds, r->bw, r->mass_scale, r->ty_offset, r->ty_dev);
	for (c = 0; c < r->nc && c < 64; c++) {
		const msk_coord *cd = &s->coord[c];
		int rot = cd->type == MSK_COORD_ROT, sag = strstr(cd->name, "flexion") || strstr(cd->name, "knee") || strstr(cd->name, "ankle") || strstr(cd->name, "tilt");
		double v = rot ? r->rmse[c] * MSK_DEG_PER_RAD : r->rmse[c], b = rot ? (sag ? 1 : 2) : 0.01;
		if (!r->free[c]) continue;
		printf("rmse.%s\t%.4g\t%s\t%g\t%s\n", cd->name, v, rot ? "deg" : "m", b, v <= b ? "yes" : "no");
	}
	if (r->fext > 0) {
		printf("grf_rmse.fore_aft\t%.4g\t%%BW\t5\t%s\n", r->grf_rmse[0], r->grf_rmse[0] <= 5 ? "yes" : "no");
		printf("grf_rmse.vertical\t%.4g\t%%BW\t10\t%s\n", r->grf_rmse[1], r->grf_rmse[1] <= 10 ? "yes" : "no");
		printf("grf_rmse.medio_lateral\t%.4g\t%%BW\t-\t-\n", r->grf_rmse[2]);
		printf("residual_force.rms\t%.4g\tN\t%.4g\t%s\n", r->res_f_rms, fb, r->res_f_rms <= fb ? "yes" : "no");
		printf("residual_force.peak\t%.4g\tN\t%.4g\t%s\n", r->res_f_peak, 2.5 * fb, r->res_f_peak <= 2.5 * fb ? "yes" : "no");
		printf("residual_moment.rms\t%.4g\tN*m\t%.4g\t%s\n", r->res_m_rms, mb, r->res_m_rms <= mb ? "yes" : "no");
		printf("residual_moment.peak\t%.4g\tN*m\t-\t-\n", r->res_m_peak);
	} else {
		printf("residual_force.rms\t%.4g\tN\t-\t-\n", r->res_f_rms);
		printf("residual_moment.rms\t%.4g\tN*m\t-\t-\n", r->res_m_rms);
	}
	printf("reserve.peak_ratio\t%.4g\t%%\t10\t%s\n", 100 * r->rsv_ratio, r->rsv_ratio <= 0.1 ? "yes" : "no");
	if (r->rsv_worst >= 0) printf("## largest reserve share at %s\n", s->coord[r->rsv_worst].name);
	printf("seconds\t%.4g\ts\t60\t%s\n", r->seconds, r->seconds <= 60 ? "yes" : "no");
	(void)o;
}

/* the model file as the excitation table names it: relative to the
 * table's folder when both are in one, else absolute */
static void walk_model_ref(const char *out, const char *model, char *buf, size_t n)
{
	const char *so = strrchr(out, '/'), *sm = strrchr(model, '/');
	size_t lo = so ? (size_t)(so - out) : 0, lm = sm ? (size_t)(sm - model) : 0;
	char cwd[900];
	if (model[0] == '/') snprintf(buf, n, "%s", model);
	else if (lo == lm && !strncmp(out, model, lo)) snprintf(buf, n, "./%s", sm ? sm + 1 : model);
	else if (getcwd(cwd, sizeof cwd)) snprintf(buf, n, "%s/%s", cwd, model);
	else snprintf(buf, n, "%s", model);
}

/* "msk-state:" for simulate: step, model, floor, the flags of the fit's
 * simulation, the locked coordinates, and the initial coordinates and speeds of the joints and the
 * pelvis (its six as the free-root skeleton names them) */
static char *walk_state(const msk_track_res *r, double step, const char *model)
{
	const msk_model *m = r->sim, *sk = r->skel;
	size_t cap = 4096, len;
	char *s = malloc(cap);
	int pass, c, first, ncm = r->nc - 6;
	if (!s) return NULL;
	len = (size_t)snprintf(s, cap, MSK_CLI_STATE " -k %.17g -d %.17g -F -f -T -G floor -m %s", step, step, model);
	/* the locks (in the model already, at the fit's values: listed so that
	 * the line says which coordinates the fit held) */
	for (c = 0, first = 1; c < ncm; c++) {
		if (m->coord[c].indep >= 0 || !m->coord[c].locked) continue;
		if (len + 16 + strlen(m->coord[c].name) > cap) { char *p = realloc(s, cap *= 2); if (!p) { free(s); return NULL; } s = p; }
		len += (size_t)snprintf(s + len, cap - len, "%s%s", first ? " -K " : ",", m->coord[c].name);
		first = 0;
	}
	for (pass = 0; pass < 2; pass++) {
		first = 1;
		for (c = 0; c < r->nc && c < 64; c++) {
			const msk_coord *cd = c < ncm ? &m->coord[c] : &sk->coord[c];
			double u = cd->type == MSK_COORD_ROT ? MSK_DEG_PER_RAD : 1;
			if (cd->indep >= 0 || cd->locked) continue;
			if (len + 128 + strlen(cd->name) > cap) { char *p = realloc(s, cap *= 2); if (!p) { free(s); return NULL; } s = p; }
			len += (size_t)snprintf(s + len, cap - len, "%s%s=%.17g", first ? (pass ? " -w " : " -p ") : ",", cd->name,
			                        (pass ? r->qd0[c] : r->q0[c]) * u);
			first = 0;
		}
	}
	return s;
}

static int walk_main(struct opts *o, const double *hs, int nhs)
{
	msk_model *m = NULL, *sk = NULL;
	msk_motion *mo = NULL;
	msk_invdyn_loads *L = NULL;
	msk_track *T = NULL;
	msk_track_opts to;
	msk_err e;
	msk_msgs warn;
	char path[1100], *state = NULL, mref[2048];
	int rc, ret = 1, i, k, c, nout = 0, opened[8] = { 0 };
	msk_afile af[8];
	const msk_track_res *r;
	struct wcol *cols = NULL;
	char (*names)[MSK_NAME + 24] = NULL;
	const char **np = NULL;

	memset(&e, 0, sizeof e);
	memset(&warn, 0, sizeof warn);
	if ((rc = msk_model_open(o->model, &m, &e))) { err_out(&e); return 1; }
	if ((rc = msk_track_skeleton(m, &sk, &e))) { err_out(&e); goto out; }
	ref_path(o->ref, path, sizeof path);
	if ((rc = msk_motion_read(path, sk, MSK_MOTION_ALL, &mo, &warn, &e))) { err_out(&e); goto out; }
	if (o->flip) {
		char **fl = NULL;
		int nfl = 0;
		if (split(o->flip, &fl, &nfl)) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
		for (i = 0; i < nfl; i++) {
			c = msk_model_coord(sk, fl[i]);
			if (c < 0 || msk_motion_negate(mo, sk, c)) { fprintf(stderr, PROG ": -X: '%s' is not an independent coordinate of model %s\n", fl[i], m->name); free_split(fl, nfl); ret = 2; goto out; }
		}
		free_split(fl, nfl);
	}
	if (o->grf) {
		size_t n = strlen(o->grf);
		rc = n > 4 && !strcmp(o->grf + n - 4, ".xml") ? msk_invdyn_loads_xml(o->grf, NULL, sk, &L, &e)
		                                               : msk_invdyn_loads_table(o->grf, NULL, sk, &L, &e);
		if (rc) { err_out(&e); goto out; }
	}
	msk_track_opts_default(&to);
	if (nhs >= 2) { to.t0 = hs[0]; to.t1 = hs[1]; }
	else if (!L) { fprintf(stderr, PROG ": -W without ground reactions (-y) needs the cycle's start and end (-E T0,T1)\n"); ret = 2; goto out; }
	if (o->wstep > 0) to.step = o->wstep;
	to.maxtime = o->fo.maxtime;
	to.accept = o->accept_deg * MSK_RAD_PER_DEG;
	to.umin = o->ulo;
	to.umax = o->uhi;
	to.progress = walk_progress;
	to.ctx = o;
	if ((rc = msk_track_new(m, mo, L, &to, &T, &e))) { err_out(&e); goto out; }
	rc = msk_track_run(T, &e);
	if (prog_shown) fputc('\n', stderr);
	r = msk_track_result(T);
	if (rc && rc != MSK_ECONVERGE) { err_out(&e); goto out; }
	if (rc) err_out(&e);
	/* outputs: all written before any is committed */
	walk_model_ref(o->out, o->model_out, mref, sizeof mref);
	state = walk_state(r, to.step, mref);
	if (!state) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	if (walk_excitation(o->out, r, to.step, to.sub, state, &af[nout], &opened[nout])) goto out;
	nout++;
	cols = malloc(sizeof *cols * (size_t)(2 * r->nc + 2 * r->nm + 32));
	names = malloc(sizeof *names * (size_t)(2 * r->nc + 2 * r->nm + 32));
	np = malloc(sizeof *np * (size_t)(2 * r->nc + 2 * r->nm + 32));
	if (!cols || !names || !np) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	for (i = 0; i < 2 * r->nc + 2 * r->nm + 32; i++) np[i] = names[i];
	if (o->curves_out) {
		/* states: coordinates and activations */
		int n = 0;
		for (c = 0; c < r->nc; c++) {
			const msk_coord *cd = &r->skel->coord[c];
			cols[n] = (struct wcol){ 0, c, cd->type == MSK_COORD_ROT ? MSK_DEG_PER_RAD : 1 };
			snprintf(names[n++], sizeof names[0], "%s[%s]", cd->name, cd->type == MSK_COORD_ROT ? "deg" : "m");
		}
		for (i = 0; i < r->nm; i++) if (!r->sim->mus[i].placeholder) { cols[n] = (struct wcol){ 2, i, 1 }; snprintf(names[n++], sizeof names[0], "%s.activation", r->sim->mus[i].name); }
		if (walk_write(o->curves_out, "gaitfit -W: the tracked simulation's states", n, np, r, walk_cell, cols, NULL, &af[nout], &opened[nout])) goto out;
		nout++;
	}
	if (o->prefix) {
		static const char *gn[6] = { "ground_force_vx[N]", "ground_force_vy[N]", "ground_force_vz[N]", "1_ground_force_vx[N]", "1_ground_force_vy[N]", "1_ground_force_vz[N]" };
		static const char *rn[6] = { "tilt_moment[N*m]", "list_moment[N*m]", "rotation_moment[N*m]", "tx_force[N]", "ty_force[N]", "tz_force[N]" };
		char p2[1100];
		int n = 0;
		/* reference (adjusted, filtered) */
		for (c = 0; c < r->nc; c++) {
			const msk_coord *cd = &r->skel->coord[c];
			cols[n] = (struct wcol){ 1, c, cd->type == MSK_COORD_ROT ? MSK_DEG_PER_RAD : 1 };
			snprintf(names[n++], sizeof names[0], "%s[%s]", cd->name, cd->type == MSK_COORD_ROT ? "deg" : "m");
		}
		snprintf(p2, sizeof p2, "%s.ref.tsv", o->prefix);
		if (walk_write(p2, "gaitfit -W: the reference the fit tracked (low-pass filtered, pelvis height shifted)", n, np, r, walk_cell, cols, NULL, &af[nout], &opened[nout])) goto out;
		nout++;
		n = 0;
		for (i = 0; i < r->nm; i++) if (!r->sim->mus[i].placeholder) { cols[n] = (struct wcol){ 3, i, 1 }; snprintf(names[n++], sizeof names[0], "%s.force[N]", r->sim->mus[i].name); }
		for (i = 0; i < r->nm; i++) if (!r->sim->mus[i].placeholder) { cols[n] = (struct wcol){ 9, i, 1 }; snprintf(names[n++], sizeof names[0], "%s.excitation", r->sim->mus[i].name); }
		snprintf(p2, sizeof p2, "%s.muscles.tsv", o->prefix);
		if (walk_write(p2, "gaitfit -W: tendon forces and excitations per frame", n, np, r, walk_cell, cols, NULL, &af[nout], &opened[nout])) goto out;
		nout++;
		n = 0;
		for (k = 0; k < 6; k++) { cols[n] = (struct wcol){ 4, k, 1 }; snprintf(names[n++], sizeof names[0], "%s", gn[k]); }
		for (k = 0; k < 6; k++) { cols[n] = (struct wcol){ 5, k, 1 }; snprintf(names[n++], sizeof names[0], "plate_%s", gn[k]); }
		snprintf(p2, sizeof p2, "%s.grf.tsv", o->prefix);
		if (walk_write(p2, "gaitfit -W: ground reactions, ground axes: the model's contact (right, 1_ left) and the force plates (plate_)", n, np, r, walk_cell, cols, NULL, &af[nout], &opened[nout])) goto out;
		nout++;
		n = 0;
		for (k = 0; k < 6; k++) { cols[n] = (struct wcol){ 6, k, 1 }; snprintf(names[n++], sizeof names[0], "%s_%s", r->skel->body[r->skel->joint[r->skel->coord[r->nc - 6].joint].child].name, rn[k]); }
		for (c = 0; c < r->nc - 6; c++) {
			if (!r->free[c]) continue;
			cols[n] = (struct wcol){ 7, c, 1 }; snprintf(names[n++], sizeof names[0], "%s_reserve[N*m]", r->skel->coord[c].name);
			cols[n] = (struct wcol){ 8, c, 1 }; snprintf(names[n++], sizeof names[0], "%s_moment[N*m]", r->skel->coord[c].name);
		}
		snprintf(p2, sizeof p2, "%s.residuals.tsv", o->prefix);
		if (walk_write(p2, "gaitfit -W: pelvis residuals (generalised forces), joint reserves and net joint moments per frame", n, np, r, walk_cell, cols, NULL, &af[nout], &opened[nout])) goto out;
		nout++;
	}
	if (o->model_out && msk_model_save(r->sim, o->model_out, &e)) { err_out(&e); goto out; }
	for (i = 0; i < nout; i++) {
		opened[i] = 0;
		if (msk_afile_commit(&af[i], &e)) { err_out(&e); goto out; }
	}
	walk_report(r, o);
	ret = rc ? 1 : 0;
out:
	for (i = 0; i < nout + 1 && i < 8; i++) if (opened[i]) msk_afile_abort(&af[i]);
	free(state); free(cols); free(names); free(np);
	msk_track_free(T);
	msk_invdyn_loads_free(L);
	msk_motion_free(mo);
	msk_model_free(sk);
	msk_model_free(m);
	msk_msgs_clear(&warn);
	return ret;
}

/* Report mode: the reference (if any) and the SIM tables, every one in
 * % cycle or all row by row, of one length; into *ref, *simp (o->nsim of
 * them), *n points, *ncyc cycles pooled.  0, or 1 after the message. */
static int load_tables(struct opts *o, char **joint, int nj, const double *hs_sim, int nhs_sim,
                       const double *hs_ref, int nhs_ref, char **flip, int nflip,
                       struct curves *ref, struct curves **simp, long *np, int *ncycp)
{
	char refpath[1100];
	const char *refarg = o->ref ? o->ref : o->table10;
	struct curves *sim;
	long n = 0;
	int i, ncyc = 0;

	if (refarg) {
		if (!strchr(refarg, '/') && !strchr(refarg, '.'))
			snprintf(refpath, sizeof refpath, "%s/data/gait_%s.tsv", msk_sharedir(), refarg);
		else
			snprintf(refpath, sizeof refpath, "%s", refarg);
		if (load(refpath, joint, nj, hs_ref, nhs_ref, o, NULL, 0, ref)) return 1;
	}
	if (!(sim = *simp = calloc((size_t)o->nsim, sizeof *sim))) { fprintf(stderr, PROG ": out of memory\n"); return 1; }
	for (i = 0; i < o->nsim; i++) {
		if (load(o->sim[i], joint, nj, hs_sim, nhs_sim, o, flip, nflip, &sim[i])) return 1;
		if (i == 0) n = sim[0].n;
		if (sim[i].cyc != sim[0].cyc || sim[i].n != n) {
			fprintf(stderr, PROG ": %s has %ld %s, %s %ld %s: tables of different lengths cannot be compared "
			        "without cycle normalisation (a cycle[%%] column, -e or -H)\n",
			        sim[i].file, sim[i].n, sim[i].cyc ? "cycle points" : "rows", sim[0].file, n,
			        sim[0].cyc ? "cycle points" : "rows");
			return 1;
		}
		ncyc += sim[i].ncyc;
	}
	if (refarg && (ref->cyc != sim[0].cyc || ref->n != n)) {
		if (ref->cyc != sim[0].cyc)
			fprintf(stderr, PROG ": %s is %s but %s is %s: give heel strikes (-e, -E) or -H so that both are in %% cycle\n",
			        ref->file, ref->cyc ? "in % cycle" : "not normalised", sim[0].file,
			        sim[0].cyc ? "in % cycle" : "not normalised");
		else
			fprintf(stderr, PROG ": reference %s has %ld rows, %s has %ld: tables of different lengths cannot be "
			        "compared without cycle normalisation (a cycle[%%] column, -e or -H)\n",
			        ref->file, ref->n, sim[0].file, n);
		return 1;
	}
	if (!refarg && !sim[0].cyc) {
		fprintf(stderr, PROG ": %s: a band needs cycles: give heel strikes (-e) or -H, or a cycle[%%] column\n", sim[0].file);
		return 1;
	}
	*np = n; *ncycp = ncyc;
	return 0;
}

/* Report mode's outputs: the report (with a reference) and the band, or
 * the band alone; all of them or none.  0, or 1 after the message. */
static int write_outputs(const struct opts *o, char **joint, int nj, const struct curves *ref,
                         const struct curves *sim, const double *all, int ncyc, long n, double *phase)
{
	msk_err err;
	msk_afile af, bf;
	FILE *out = stdout;
	int opened = 0, bopened = 0, ret = 1;

	memset(&err, 0, sizeof err);
	if (o->out) {
		if (msk_afile_open(&af, o->out, &err)) { err_out(&err); goto out; }
		out = af.fp; opened = 1;
	}
	if (!o->ref && !o->table10) {
		if (write_band(out, o->out, o, joint, nj, all, ncyc, o->nsim)) goto out;
	} else {
		char what[1400];
		snprintf(what, sizeof what, "## gaitfit -f %s: %d simulated cycle%s from %d table%s, %s", ref->file, ncyc,
		         ncyc == 1 ? "" : "s", o->nsim, o->nsim == 1 ? "" : "s",
		         sim[0].cyc ? "normalised to 0..100 % cycle (101 points)" : "compared row by row");
		if (write_report(out, o, joint, nj, ref, all, ncyc, n, phase, what)) goto out;
		if (o->band) {
			if (!sim[0].cyc) { fprintf(stderr, PROG ": -b: a band needs cycle-normalised tables (-e, -H or cycle[%%])\n"); goto out; }
			if (msk_afile_open(&bf, o->band, &err)) { err_out(&err); goto out; }
			bopened = 1;
			if (write_band(bf.fp, o->band, o, joint, nj, all, ncyc, o->nsim)) goto out;
		}
	}
	/* all outputs or none: every one written before any is committed */
	if (opened && out == af.fp && (fflush(out) || ferror(out))) { fprintf(stderr, PROG ": %s: write error: %s\n", o->out, strerror(errno ? errno : EIO)); goto out; }
	if (bopened && (fflush(bf.fp) || ferror(bf.fp))) { fprintf(stderr, PROG ": %s: write error: %s\n", o->band, strerror(errno ? errno : EIO)); goto out; }
	if (opened) {
		opened = 0;
		if (msk_afile_commit(&af, &err)) { err_out(&err); goto out; }
	}
	if (bopened) {
		bopened = 0;
		if (msk_afile_commit(&bf, &err)) { err_out(&err); goto out; }
	}
	ret = 0;
out:
	if (bopened) msk_afile_abort(&bf);
	if (opened) msk_afile_abort(&af);
	return ret;
}

/* Report mode: SIM tables (stdin without operands) against the reference,
 * or their band without one.  The exit status. */
static int compare_main(struct opts *o, char **joint, int nj, const double *hs_sim, int nhs_sim,
                        const double *hs_ref, int nhs_ref)
{
	char **flip = NULL, defsim[] = "-";
	char *stdin_only[1];
	int nflip = 0, ret = 1, i, j, c, ncyc = 0;
	double *all = NULL, *phase = NULL;
	struct curves ref, *sim = NULL;
	long n = 0;

	memset(&ref, 0, sizeof ref);
	if (o->flip && split(o->flip, &flip, &nflip)) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	for (i = 0; i < nflip; i++)
		if (!in_list(joint, nj, flip[i])) {
			fprintf(stderr, PROG ": -X %s: '%s' is not one of the compared joints (-j %s)\n", o->flip, flip[i], o->joints);
			usage(stderr); ret = 2; goto out;
		}
	if (o->nsim == 0) { stdin_only[0] = defsim; o->sim = stdin_only; o->nsim = 1; }
	if (load_tables(o, joint, nj, hs_sim, nhs_sim, hs_ref, nhs_ref, flip, nflip, &ref, &sim, &n, &ncyc)) goto out;
	/* pool: all[(j*ncyc + c)*n + i] */
	all = malloc(sizeof(double) * (size_t)nj * (size_t)ncyc * (size_t)n);
	phase = malloc(sizeof(double) * (size_t)n);
	if (!all || !phase) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	for (j = 0; j < nj; j++) {
		int cc = 0;
		for (i = 0; i < o->nsim; i++)
			for (c = 0; c < sim[i].ncyc; c++, cc++)
				memcpy(all + ((size_t)j * ncyc + cc) * (size_t)n,
				       sim[i].y + ((size_t)j * sim[i].ncyc + c) * (size_t)n, sizeof(double) * (size_t)n);
	}
	for (i = 0; i < n; i++) phase[i] = n > 1 ? 100.0 * i / (n - 1) : 0;
	ret = write_outputs(o, joint, nj, &ref, sim, all, ncyc, n, phase);
out:
	if (sim) for (i = 0; i < o->nsim; i++) free(sim[i].y);
	free(sim); free(ref.y); free(all); free(phase);
	free_split(flip, nflip);
	return ret;
}

int main(int argc, char **argv)
{
	struct opts o;
	char **joint = NULL;
	int nj = 0, rc, ret, nhs_sim = 0, nhs_ref = 0;
	double hs_sim[MAXHS], hs_ref[MAXHS];

	msk_prov_set(argc, argv);
	tool_signals();
	if ((rc = parse(argc, argv, &o))) return rc;
	if (o.hs_sim && (rc = parse_times("-e", o.hs_sim, hs_sim, &nhs_sim))) { usage(stderr); return rc; }
	if (o.hs_ref && (rc = parse_times("-E", o.hs_ref, hs_ref, &nhs_ref))) { usage(stderr); return rc; }
	if (split(o.joints, &joint, &nj) || !nj) { fprintf(stderr, PROG ": -j: no joints\n"); usage(stderr); return 2; }
	if (o.table10 && t10_load(&o)) ret = 1;
	else if (o.fit) ret = fit_main(&o, joint, nj, hs_ref, nhs_ref);
	else if (o.walk) ret = walk_main(&o, hs_ref, nhs_ref);
	else ret = compare_main(&o, joint, nj, hs_sim, nhs_sim, hs_ref, nhs_ref);
	if (fflush(stdout) || ferror(stdout) || fclose(stdout)) {
		fprintf(stderr, PROG ": write error: %s\n", strerror(errno));
		ret = 1;
	}
	free_split(joint, nj);
	return ret;
}
