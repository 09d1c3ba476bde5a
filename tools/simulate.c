/*
 * simulate -- muscle-driven forward dynamics of the model on ODE.
 *
 *   fesgen ... | simulate [-m MODEL] [-t END] [-k STEP] [-d DT] [-FzrRPxfuv] [-j DAMP]
 *                         [-p C=V,...] [-w C=V,...] [-K C,...] [-s LIST] [-l URL] [-L URL]
 *                         [-o FILE] [FILE]
 *
 * Reads muscle excitations (TSV/.sto: time[s], <muscle>.excitation, one per
 * muscle; linear interpolation in time) row by row, integrates the model
 * (lib/sim.c) and writes the state every DT seconds.  See man/simulate.1.
 */
#include "msk.h"
#include "msk_sim.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lcm/lcm.h>
#include "msk_excitation_t.h"
#include "msk_state_t.h"

#define PROG "simulate"
#include "tool.h"
#define PI MSK_PI
#define DEG MSK_RAD_PER_DEG

struct opts {
	const char *model, *pose, *speeds, *lock, *sel, *out, *in, *lcm_in, *lcm_out, *chan_in, *chan_out;
	double tend, step, dt, damp;
	int free_pelvis, zero, rigid, realtime, flush, verbose, no_passive, exact, fast, step_set;
};

static void usage(FILE *fp)
{
	fputs("usage: simulate [-m MODEL] [-t END] [-k STEP] [-d DT] [-FzrRPxfuv] [-j DAMP] [-p C=V,...]\n"
	      "                [-w C=V,...] [-K C,...] [-s LIST] [-l URL [-c CHAN]] [-L URL [-C CHAN]]\n"
	      "                [-o FILE] [FILE]\n", fp);
}

static void help(void)
{
	usage(stdout);
	fputs("\nForward dynamics of the model (ODE rigid bodies, Hill muscles, ligaments) driven\n"
	      "by muscle excitations read from FILE or stdin (time[s], <muscle>.excitation columns).\n\n"
	      "  -m MODEL   model name, .msk file, table folder or .osim file [default]\n"
	      "  -t END     stop at END s [when the input ends]\n"
	      "  -k STEP    integration step, s [0.001; with -f 0.005]\n"
	      "  -d DT      output interval, s (a multiple of STEP) [0.01]\n"
	      "  -F         free pelvis (6 DoF body) [pelvis welded to ground]\n"
	      "  -z         muscles missing from the input get zero excitation [error]\n"
	      "  -r         rigid tendons [elastic tendons, fibre length as a state]\n"
	      "  -P         no passive joint moments [literature passive moments + damping]\n"
	      "  -j DAMP    viscous damping of every free joint coordinate, N m s/rad\n"
	      "             [table: 0.1, mtp 2]\n"
	      "  -x         exact muscle paths every step [held between 0.5 deg of motion]\n"
	      "  -f         fast mode: fitted MTU lengths and moment arms, muscle forces as\n"
	      "             joint torques, second-order start and fibres [forces at path points]\n"
	      "  -p C=V,..  initial coordinates C at V degrees (metres) [model defaults]\n"
	      "  -w C=V,..  initial speeds of coordinates C, V deg/s (m/s) [0]\n"
	      "  -K C,...   lock coordinates C at their initial values (-p or default) [none]\n"
	      "  -s LIST    output only the columns whose names start with one of the\n"
	      "             comma-separated prefixes (time always) [all]\n"
	      "  -R         pace the run to the wall clock (real time)\n"
	      "  -l URL     read excitations from LCM (msk_excitation_t) instead of a table\n"
	      "  -c CHAN    LCM input channel [MSK_EXCITATION]\n"
	      "  -L URL     also publish each output row on LCM (msk_state_t)\n"
	      "  -C CHAN    LCM output channel [MSK_STATE]\n"
	      "  -o FILE    write to FILE atomically; .sto/.mot: OpenSim storage (inDegrees=yes) [stdout]\n"
	      "  -u         flush every row;  -v  progress on stderr;  -h  help;  -V  version\n\n"
	      "example:\n  fesgen -g hip-flexion_r -t 1 | simulate -s time,hip_flexion_r > run.tsv\n", stdout);
}

static int num_arg(const char *s, double *v)
{
	char *e;
	errno = 0;
	*v = strtod(s, &e);
	return e == s || *e || errno || !isfinite(*v) ? -1 : 0;
}

static int parse(int argc, char **argv, struct opts *o)
{
	int ch;
	memset(o, 0, sizeof *o);
	o->model = "default";
	o->tend = -1;
	o->step = MSK_SIM_STEP;
	o->dt = 0.01;
	o->damp = -1;
	o->chan_in = "MSK_EXCITATION";
	o->chan_out = "MSK_STATE";
	while ((ch = getopt(argc, argv, "m:t:k:d:j:p:w:K:s:l:c:L:C:o:FzrRPxfuvhV")) != -1) {
		switch (ch) {
		case 'm': o->model = optarg; break;
		case 't': if (num_arg(optarg, &o->tend) || o->tend < 0) { fprintf(stderr, PROG ": -t: bad time '%s'\n", optarg); return 2; } break;
		case 'k': if (num_arg(optarg, &o->step) || !(o->step > 0) || o->step > 0.1) { fprintf(stderr, PROG ": -k: step must be in (0, 0.1] s, found '%s'\n", optarg); return 2; } o->step_set = 1; break;
		case 'd': if (num_arg(optarg, &o->dt) || !(o->dt > 0)) { fprintf(stderr, PROG ": -d: bad interval '%s'\n", optarg); return 2; } break;
		case 'j': if (num_arg(optarg, &o->damp) || o->damp < 0) { fprintf(stderr, PROG ": -j: damping must be >= 0 N m s/rad, found '%s'\n", optarg); return 2; } break;
		case 'P': o->no_passive = 1; break;
		case 'x': o->exact = 1; break;
		case 'f': o->fast = 1; break;
		case 'p': o->pose = optarg; break;
		case 'w': o->speeds = optarg; break;
		case 'K': o->lock = optarg; break;
		case 's': o->sel = optarg; break;
		case 'l': o->lcm_in = optarg; break;
		case 'c': o->chan_in = optarg; break;
		case 'L': o->lcm_out = optarg; break;
		case 'C': o->chan_out = optarg; break;
		case 'o': o->out = optarg; break;
		case 'F': o->free_pelvis = 1; break;
		case 'z': o->zero = 1; break;
		case 'r': o->rigid = 1; break;
		case 'R': o->realtime = 1; break;
		case 'u': o->flush = 1; break;
		case 'v': o->verbose = 1; break;
		case 'h': help();
			if (msk_cli_stdout_status()) { fprintf(stderr, PROG ": write error\n"); exit(1); }
			exit(0);
		case 'V': printf("simulate (msk) %s\n", MSK_VERSION); exit(0);
		default: usage(stderr); return 2;
		}
	}
	if (optind < argc - 1) { usage(stderr); return 2; }
	if (optind == argc - 1) o->in = argv[optind];
	if (o->in && o->lcm_in) { fprintf(stderr, PROG ": give either FILE or -l URL\n"); usage(stderr); return 2; }
	if (o->fast && o->exact) { fprintf(stderr, PROG ": -f and -x exclude each other\n"); usage(stderr); return 2; }
	if (o->fast && !o->step_set) o->step = MSK_SIM_FAST_STEP;
	{
		double r = o->dt / o->step;
		long n;
		if (fabs(r - floor(r + 0.5)) > 1e-6 || r < 0.5) {
			fprintf(stderr, PROG ": -d %g is not a multiple of the step %g\n", o->dt, o->step);
			return 2;
		}
		if (msk_step_count(o->dt, o->step, 0.5, MSK_SIM_MAX_STEPS, &n)) {
			fprintf(stderr, PROG ": -d %g: more than %ld steps of %g s between output rows\n", o->dt, MSK_SIM_MAX_STEPS, o->step);
			return 2;
		}
		if (o->tend >= 0 && msk_step_count(o->tend, o->step, 1e-9, MSK_SIM_MAX_STEPS, &n)) {
			fprintf(stderr, PROG ": -t %g: more than %ld steps of %g s\n", o->tend, MSK_SIM_MAX_STEPS, o->step);
			return 2;
		}
	}
	return 0;
}

static double unit_of(const msk_coord *c) { return c->type == MSK_COORD_ROT ? DEG : 1; }

/* -K C,...: lock the coordinates at their initial values q[] (the model's
 * own mechanism, as gaitfit locks the coordinates it does not fit: locked
 * coordinates are welded in lib/sim.c, held at coord.def) */
static int parse_lock(msk_model *m, const char *s, const double *q, char *klock)
{
	char *dup = strdup(s), *save = NULL, *t;
	int rc = 0;
	if (!dup) return 1;
	for (t = strtok_r(dup, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
		int c = msk_model_coord(m, t);
		if (c < 0) { fprintf(stderr, PROG ": -K: unknown coordinate '%s' in model %s\n", t, m->name); rc = 1; break; }
		if (m->coord[c].indep >= 0) { fprintf(stderr, PROG ": -K: %s is not a free coordinate (it follows %s)\n", t, m->coord[m->coord[c].indep].name); rc = 1; break; }
		klock[c] = 1;
		if (m->coord[c].locked) continue;      /* locked by the model already, at its default */
		m->coord[c].locked = 1;
		m->coord[c].def = q[c];
	}
	free(dup);
	return rc;
}

/* ---- output columns ---- */
enum { C_TIME, C_Q, C_QD, C_QDD, C_ROOT, C_JF, C_JM, C_MU, C_MA, C_MLM, C_MLT, C_MF, C_LL, C_LS, C_LF };
typedef struct ocol { int kind, idx, k; char label[160]; } ocol;

static int selected(const char *sel, const char *label)
{
	const char *p = sel;
	if (!sel) return 1;
	while (*p) {
		const char *e = strchr(p, ',');
		size_t n = e ? (size_t)(e - p) : strlen(p);
		if (n && !strncmp(label, p, n)) return 1;
		if (!e) break;
		p = e + 1;
	}
	return 0;
}

static int add_col(ocol **v, int *n, const char *sel, int kind, int idx, int k, const char *fmt, const char *a, const char *b)
{
	ocol c, *p;
	c.kind = kind; c.idx = idx; c.k = k;
	snprintf(c.label, sizeof c.label, fmt, a, b);
	if (kind != C_TIME && !selected(sel, c.label)) return 0;
	if (!(p = realloc(*v, sizeof *p * (size_t)(*n + 1)))) return -1;
	*v = p;
	p[(*n)++] = c;
	return 0;
}

static int make_cols(const msk_model *m, const msk_sim *s, const char *sel, const char *klock, ocol **v, int *n)
{
	int c, j, i, k, rc = 0;
	static const char *ax = "xyz";
	static const char *rootn[6] = { "tilt", "list", "rotation", "tx", "ty", "tz" };
	rc |= add_col(v, n, sel, C_TIME, 0, 0, "time[s]%s%s", "", "");
	for (c = 0; c < m->ncoord; c++) {
		const char *u = m->coord[c].type == MSK_COORD_ROT ? "deg" : "m";
		if (!msk_sim_coord_free(s, c) && !klock[c]) continue;    /* -K: shown, constant */
		rc |= add_col(v, n, sel, C_Q, c, 0, "%s[%s]", m->coord[c].name, u);
		rc |= add_col(v, n, sel, C_QD, c, 0, "%s.speed[%s/s]", m->coord[c].name, u);
		rc |= add_col(v, n, sel, C_QDD, c, 0, "%s.accel[%s/s^2]", m->coord[c].name, u);
	}
	for (i = 1; i < m->nbody; i++)
		if (msk_sim_body_free(s, i))
			for (k = 0; k < 6; k++) {
				char nm[MSK_NAME + 16];
				snprintf(nm, sizeof nm, "%s_%s", m->body[i].name, rootn[k]);
				rc |= add_col(v, n, sel, C_ROOT, i, k, "%s[%s]", nm, k < 3 ? "deg" : "m");
			}
	for (j = 0; j < m->njoint; j++) {
		double f[3], mo[3];
		if (!msk_sim_reaction(s, j, f, mo)) continue;
		for (k = 0; k < 3; k++) {
			char a[2] = { ax[k], 0 }, nm[MSK_NAME + 16];
			snprintf(nm, sizeof nm, "%s.force_%s", m->joint[j].name, a);
			rc |= add_col(v, n, sel, C_JF, j, k, "%s[%s]", nm, "N");
		}
		for (k = 0; k < 3; k++) {
			char a[2] = { ax[k], 0 }, nm[MSK_NAME + 16];
			snprintf(nm, sizeof nm, "%s.moment_%s", m->joint[j].name, a);
			rc |= add_col(v, n, sel, C_JM, j, k, "%s[%s]", nm, "N*m");
		}
	}
	for (i = 0; i < m->nmus; i++) {
		const char *nm = m->mus[i].name;
		if (m->mus[i].placeholder) continue;
		rc |= add_col(v, n, sel, C_MU, i, 0, "%s.excitation%s", nm, "");
		rc |= add_col(v, n, sel, C_MA, i, 0, "%s.activation%s", nm, "");
		rc |= add_col(v, n, sel, C_MLM, i, 0, "%s.fibre_length%s", nm, "[cm]");
		rc |= add_col(v, n, sel, C_MLT, i, 0, "%s.mtu_length%s", nm, "[cm]");
		rc |= add_col(v, n, sel, C_MF, i, 0, "%s.force%s", nm, "[N]");
	}
	for (i = 0; i < m->nlig; i++) {
		const char *nm = m->lig[i].name;
		rc |= add_col(v, n, sel, C_LL, i, 0, "%s.length%s", nm, "[cm]");
		rc |= add_col(v, n, sel, C_LS, i, 0, "%s.strain%s", nm, "");
		rc |= add_col(v, n, sel, C_LF, i, 0, "%s.force%s", nm, "[N]");
	}
	return rc ? -1 : 0;
}

static void fill_row(const msk_model *m, const msk_sim *s, double t, const ocol *cols, int nc, double *row)
{
	const double *q = msk_sim_q(s), *qd = msk_sim_qd(s), *qdd = msk_sim_qdd(s);
	int i;
	for (i = 0; i < nc; i++) {
		const ocol *c = &cols[i];
		double v = 0, f[3], mo[3], l, e, fl;
		msk_sim_mus mu;
		switch (c->kind) {
		case C_TIME: v = t; break;
		case C_Q: v = q[c->idx] / unit_of(&m->coord[c->idx]); break;
		case C_QD: v = qd[c->idx] / unit_of(&m->coord[c->idx]); break;
		case C_QDD: v = qdd[c->idx] / unit_of(&m->coord[c->idx]); break;
		case C_ROOT: {
			msk_pose X;
			double a[3];
			msk_sim_body_pose(s, c->idx, &X);
			msk_sim_angles_zxy(X.R, a);
			v = c->k < 3 ? a[c->k] / DEG : X.p[c->k - 3];
			break;
		}
		case C_JF: msk_sim_reaction(s, c->idx, f, mo); v = f[c->k]; break;
		case C_JM: msk_sim_reaction(s, c->idx, f, mo); v = mo[c->k]; break;
		case C_MU: case C_MA: case C_MLM: case C_MLT: case C_MF:
			msk_sim_muscle(s, c->idx, &mu);
			v = c->kind == C_MU ? mu.u : c->kind == C_MA ? mu.a : c->kind == C_MLM ? 100 * mu.lm :
			    c->kind == C_MLT ? 100 * mu.lmt : mu.ft;
			break;
		default:
			msk_sim_ligament(s, c->idx, &l, &e, &fl);
			v = c->kind == C_LL ? 100 * l : c->kind == C_LS ? e : fl;
		}
		row[i] = v;
	}
}

/* ---- excitation input: a table stream or LCM ---- */
typedef struct input {
	msk_rd *rd;
	const char *name;
	int ncol, tcol;
	int *map;               /* column -> muscle, -1 for time */
	double *row;
	double t0, t1;          /* times of the two rows held */
	double *u0, *u1;        /* excitations of those rows [nmus] */
	int have1, eof;
	/* LCM */
	lcm_t *lcm;
	msk_excitation_t_subscription_t *sub;
	int got;
	double lt, lt0;         /* newest and first message time */
	double *lu;
	int lerr;
	char lmsg[256];
	const msk_model *m;
	double tfirst;          /* time of the first row */
	double step;            /* integration step: input times more than MSK_SIM_MAX_STEPS steps after the first are refused */
} input;

static int check_row(input *in, const msk_model *m, double *u, double *t, msk_err *err)
{
	int c;
	long line = msk_rd_line(in->rd);
	for (c = 0; c < in->ncol; c++) {
		double v = in->row[c];
		if (isnan(v))
			return msk_err_set(err, MSK_EPARSE, in->name, line, c + 1, "column '%s': NaN", msk_rd_name(in->rd, c));
		if (c == in->tcol) {
			long n;
			if (in->have1 && v > in->tfirst && msk_step_count(v - in->tfirst, in->step, 0, MSK_SIM_MAX_STEPS, &n))
				return msk_err_set(err, MSK_ERANGE, in->name, line, c + 1, "column 'time': time %.10g s is more than %ld steps of %g s after the first row (%.10g s)",
				                   v, MSK_SIM_MAX_STEPS, in->step, in->tfirst);
			if (!isfinite(v))
				return msk_err_set(err, MSK_ERANGE, in->name, line, c + 1, "column 'time': time %g is not finite", v);
			*t = v; continue;
		}
		if (in->map[c] < 0) continue;
		if (v < 0 || v > 1)
			return msk_err_set(err, MSK_ERANGE, in->name, line, c + 1, "column '%s': excitation %g outside [0, 1]", msk_rd_name(in->rd, c), v);
		u[in->map[c]] = v;
	}
	(void)m;
	return 0;
}

/* next row into (t1, u1) after moving (t1, u1) to (t0, u0); 1 row, 0 end, <0 error */
static int next_row(input *in, const msk_model *m, msk_err *err)
{
	int rc;
	double t = 0;
	double *sw = in->u0;
	rc = msk_rd_next(in->rd, in->row, err);
	if (rc <= 0) { if (rc == 0) in->eof = 1; return rc; }
	in->u0 = in->u1; in->u1 = sw;
	memcpy(in->u1, in->u0, sizeof(double) * (size_t)m->nmus);
	in->t0 = in->t1;
	if ((rc = check_row(in, m, in->u1, &t, err))) return rc;
	if (in->have1 && !(t > in->t1))
		return msk_err_set(err, MSK_EPARSE, in->name, msk_rd_line(in->rd), in->tcol + 1,
		                   "column 'time': time %g does not increase (previous row %g)", t, in->t1);
	in->t1 = t;
	if (!in->have1) { in->tfirst = in->t0 = t; memcpy(in->u0, in->u1, sizeof(double) * (size_t)m->nmus); }
	in->have1 = 1;
	return 1;
}

static int open_table(input *in, FILE *fp, const msk_model *m, int zero, msk_err *err)
{
	int c, i, *seen = calloc((size_t)m->nmus, sizeof(int)), rc;
	if (!seen) return MSK_ENOMEM;
	if ((rc = msk_rd_open(fp, in->name, &in->rd, err))) { free(seen); return rc; }
	in->ncol = msk_rd_ncol(in->rd);
	in->map = malloc(sizeof(int) * (size_t)(in->ncol + 1));
	in->row = malloc(sizeof(double) * (size_t)(in->ncol + 1));
	if (!in->map || !in->row) { free(seen); return MSK_ENOMEM; }
	in->tcol = msk_rd_col(in->rd, "time");
	if (in->tcol < 0) { free(seen); return msk_err_set(err, MSK_EPARSE, in->name, 0, 0, "missing column 'time'"); }
	for (c = 0; c < in->ncol; c++) {
		const char *nm = msk_rd_name(in->rd, c), *dot;
		char base[MSK_NAME * 2];
		int mi;
		in->map[c] = -1;
		if (c == in->tcol) continue;
		dot = strrchr(nm, '.');
		if (!dot || strcmp(dot, ".excitation")) {
			free(seen);
			return msk_err_set(err, MSK_EPARSE, in->name, 0, c + 1, "column '%s': not '<muscle>.excitation'", nm);
		}
		snprintf(base, sizeof base, "%.*s", (int)(dot - nm), nm);
		mi = msk_model_muscle(m, base);
		if (mi < 0 || m->mus[mi].placeholder) {
			free(seen);
			return msk_err_set(err, MSK_ENOTFOUND, in->name, 0, c + 1, "column '%s': no muscle '%s' in model %s", nm, base, m->name);
		}
		if (seen[mi]) { free(seen); return msk_err_set(err, MSK_EPARSE, in->name, 0, c + 1, "column '%s' appears twice", nm); }
		seen[mi] = 1;
		in->map[c] = mi;
	}
	if (!zero)
		for (i = 0; i < m->nmus; i++)
			if (!m->mus[i].placeholder && !seen[i]) {
				int nmiss = 0, k;
				for (k = 0; k < m->nmus; k++) if (!m->mus[k].placeholder && !seen[k]) nmiss++;
				free(seen);
				return msk_err_set(err, MSK_ENOTFOUND, in->name, 0, 0, "missing column '%s.excitation' (%d muscles missing; -z sets them to 0)", m->mus[i].name, nmiss);
			}
	free(seen);
	return 0;
}

/* LCM input: messages give (t, names, u) */
static void on_exc(const lcm_recv_buf_t *rb, const char *ch, const msk_excitation_t *msg, void *user)
{
	input *in = user;
	int i;
	(void)rb; (void)ch;
	if (in->lerr) return;
	for (i = 0; i < msg->n; i++) {
		int mi = msk_model_muscle(in->m, msg->name[i]);
		if (mi < 0 || in->m->mus[mi].placeholder) { in->lerr = 1; snprintf(in->lmsg, sizeof in->lmsg, "LCM message at t = %g: no muscle '%s' in model %s", msg->t, msg->name[i], in->m->name); return; }
		if (!(msg->u[i] >= 0 && msg->u[i] <= 1)) { in->lerr = 1; snprintf(in->lmsg, sizeof in->lmsg, "LCM message at t = %g: %s excitation %g outside [0, 1]", msg->t, msg->name[i], msg->u[i]); return; }
		in->lu[mi] = msg->u[i];
	}
	if (!isfinite(msg->t) || (in->got && !(msg->t > in->lt))) { in->lerr = 1; snprintf(in->lmsg, sizeof in->lmsg, "LCM message: time %g does not increase", msg->t); return; }
	{
		long n;
		if (in->got && msk_step_count(msg->t - in->lt0, in->step, 0, MSK_SIM_MAX_STEPS, &n)) {
			in->lerr = 1;
			snprintf(in->lmsg, sizeof in->lmsg, "LCM message: time %.10g s is more than %ld steps of %g s after the first message (%.10g s)", msg->t, MSK_SIM_MAX_STEPS, in->step, in->lt0);
			return;
		}
		if (!in->got) in->lt0 = msg->t;
	}
	in->lt = msg->t;
	in->got++;
}

static double wall(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void pace(double start, double simt)
{
	double d = start + simt - wall();
	if (d > 0) {
		struct timespec ts;
		ts.tv_sec = (time_t)d;
		ts.tv_nsec = (long)((d - (double)ts.tv_sec) * 1e9);
		nanosleep(&ts, NULL);
	}
}

static int publish(lcm_t *lc, const char *chan, const msk_model *m, const msk_sim *s, double t)
{
	msk_state_t st;
	int c, i, nq = 0, nm = 0, rc;
	char **cn = malloc(sizeof(char *) * (size_t)(m->ncoord + 1)), **mn = malloc(sizeof(char *) * (size_t)(m->nmus + 1));
	double *q = malloc(sizeof(double) * (size_t)(m->ncoord + 1)), *qd = malloc(sizeof(double) * (size_t)(m->ncoord + 1));
	double *a = malloc(sizeof(double) * (size_t)(m->nmus + 1)), *f = malloc(sizeof(double) * (size_t)(m->nmus + 1));
	if (!cn || !mn || !q || !qd || !a || !f) { rc = -1; goto out; }
	for (c = 0; c < m->ncoord; c++)
		if (msk_sim_coord_free(s, c)) { cn[nq] = (char *)m->coord[c].name; q[nq] = msk_sim_q(s)[c]; qd[nq] = msk_sim_qd(s)[c]; nq++; }
	for (i = 0; i < m->nmus; i++) {
		msk_sim_mus mu;
		if (m->mus[i].placeholder) continue;
		msk_sim_muscle(s, i, &mu);
		mn[nm] = (char *)m->mus[i].name; a[nm] = mu.a; f[nm] = mu.ft; nm++;
	}
	st.utime = (int64_t)(wall() * 1e6);
	st.t = t;
	st.nq = nq; st.coord = cn; st.q = q; st.qd = qd;
	st.nm = nm; st.muscle = mn; st.activation = a; st.force = f;
	rc = msk_state_t_publish(lc, chan, &st);
out:
	free(cn); free(mn); free(q); free(qd); free(a); free(f);
	return rc;
}

int main(int argc, char **argv)
{
	struct opts o;
	msk_model *m = NULL;
	msk_sim *s = NULL;
	msk_sim_opts so;
	msk_err err;
	msk_afile af;
	msk_wr *wr = NULL;
	FILE *out = stdout, *fin = NULL;
	input in;
	ocol *cols = NULL;
	int ncols = 0, rc, ret = 1, opened = 0, i, fmt = MSK_FMT_TSV;
	char *klock = NULL;
	double *q0 = NULL, *qd0 = NULL, *u = NULL, *row = NULL, t0 = 0, start;
	long n = 0, nstep = -1, per = 1;
	lcm_t *lout = NULL;
	char buf[1400], prov[2048];
	const char **labels = NULL;

	memset(&in, 0, sizeof in);
	memset(&err, 0, sizeof err);
	if ((rc = parse(argc, argv, &o))) return rc;
	if ((rc = msk_model_open(o.model, &m, &err))) {
		msk_err_format(&err, buf, sizeof buf);
		fprintf(stderr, PROG ": %s\n", buf);
		return 1;
	}
	in.m = m;
	in.step = o.step;
	q0 = malloc(sizeof(double) * (size_t)m->ncoord);
	qd0 = calloc((size_t)m->ncoord + 1, sizeof(double));
	klock = calloc((size_t)m->ncoord + 1, 1);
	u = calloc((size_t)m->nmus + 1, sizeof(double));
	in.u0 = calloc((size_t)m->nmus + 1, sizeof(double));
	in.u1 = calloc((size_t)m->nmus + 1, sizeof(double));
	in.lu = calloc((size_t)m->nmus + 1, sizeof(double));
	if (!q0 || !qd0 || !klock || !u || !in.u0 || !in.u1 || !in.lu) goto out;
	msk_model_default_q(m, q0);
	if (o.pose && (rc = tool_pose(m, o.pose, q0, MSK_CLI_STRICT, 'p'))) { ret = rc; goto out; }
	if (o.lock && (rc = parse_lock(m, o.lock, q0, klock))) { ret = rc; goto out; }
	if (o.speeds && (rc = tool_pose(m, o.speeds, qd0, MSK_CLI_SPEED, 'w'))) { ret = rc; goto out; }

	/* input */
	if (o.lcm_in) {
		if (!(in.lcm = lcm_create(o.lcm_in))) { fprintf(stderr, PROG ": cannot open LCM '%s'\n", o.lcm_in); goto out; }
		in.sub = msk_excitation_t_subscribe(in.lcm, o.chan_in, on_exc, &in);
		/* the first message starts the run */
		while (!in.got && !in.lerr) {
			int r = lcm_handle_timeout(in.lcm, 2000);
			if (r <= 0) { fprintf(stderr, PROG ": no message on LCM channel %s within 2 s\n", o.chan_in); goto out; }
		}
		if (in.lerr) { fprintf(stderr, PROG ": %s\n", in.lmsg); goto out; }
		t0 = in.lt;
		memcpy(u, in.lu, sizeof(double) * (size_t)m->nmus);
	} else {
		in.name = o.in && strcmp(o.in, "-") ? o.in : "<stdin>";
		if (o.in && strcmp(o.in, "-")) {
			if (!(fin = fopen(o.in, "r"))) { fprintf(stderr, PROG ": %s: %s\n", o.in, strerror(errno)); goto out; }
		}
		if ((rc = open_table(&in, fin ? fin : stdin, m, o.zero, &err))) {
			msk_err_format(&err, buf, sizeof buf); fprintf(stderr, PROG ": %s\n", buf); goto out;
		}
		rc = next_row(&in, m, &err);
		if (rc < 0) { msk_err_format(&err, buf, sizeof buf); fprintf(stderr, PROG ": %s\n", buf); goto out; }
		if (rc == 0) { fprintf(stderr, PROG ": %s: no data rows\n", in.name); goto out; }
		t0 = in.t1;
		memcpy(u, in.u1, sizeof(double) * (size_t)m->nmus);
	}

	msk_sim_opts_default(&so);
	so.step = o.step;
	so.free_pelvis = o.free_pelvis;
	so.rigid_tendon = o.rigid;
	so.q0 = q0;
	so.qd0 = qd0;
	so.no_passive = o.no_passive;
	so.damping = o.damp;
	if (o.exact) so.path_tol = 0;
	so.fast = o.fast;
	if ((rc = msk_sim_new(m, &so, &s, &err)) || (rc = msk_sim_start(s, u, &err))) {
		msk_err_format(&err, buf, sizeof buf); fprintf(stderr, PROG ": %s\n", buf); goto out;
	}
	if (make_cols(m, s, o.sel, klock, &cols, &ncols)) goto out;
	if (!(labels = malloc(sizeof(char *) * (size_t)ncols)) || !(row = malloc(sizeof(double) * (size_t)ncols))) goto out;
	for (i = 0; i < ncols; i++) labels[i] = cols[i].label;
	if (o.out) {
		size_t L = strlen(o.out);
		if (L > 4 && (!strcmp(o.out + L - 4, ".sto") || !strcmp(o.out + L - 4, ".mot"))) fmt = !strcmp(o.out + L - 4, ".sto") ? MSK_FMT_STO : MSK_FMT_MOT;
		if (msk_afile_open(&af, o.out, &err)) { msk_err_format(&err, buf, sizeof buf); fprintf(stderr, PROG ": %s\n", buf); goto out; }
		out = af.fp;
		opened = 1;
	}
	if (!(wr = msk_wr_new(out, fmt, ncols, labels, 1))) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	if (o.flush) msk_wr_flush_each(wr, 1);
	{
		char *c = prov;
		char dj[1100] = "";
		size_t L = 0;
		if (o.damp >= 0) L += (size_t)snprintf(dj + L, sizeof dj - L, " -j %g", o.damp);
		if (o.pose && L < sizeof dj) L += (size_t)snprintf(dj + L, sizeof dj - L, " -p %s", o.pose);
		if (o.speeds && L < sizeof dj) L += (size_t)snprintf(dj + L, sizeof dj - L, " -w %s", o.speeds);
		if (o.lock && L < sizeof dj) snprintf(dj + L, sizeof dj - L, " -K %s", o.lock);
		snprintf(c, sizeof prov, "simulate -m %s -k %g -d %g%s%s%s%s%s%s%s: ODE forward dynamics, %s tendons, pelvis %s, passive joint moments %s, muscle paths %s",
		         o.model, o.step, o.dt, o.free_pelvis ? " -F" : "", o.rigid ? " -r" : "", o.zero ? " -z" : "",
		         o.no_passive ? " -P" : "", o.exact ? " -x" : "", o.fast ? " -f" : "", dj,
		         o.rigid ? "rigid" : "elastic", o.free_pelvis ? "free" : "fixed", o.no_passive ? "off" : "on",
		         o.exact ? "exact every step" : o.fast ? "fitted (lengths and moment arms), forces as joint torques" : "held within 0.5 deg");
		msk_wr_comment(wr, c);
	}
	if (o.lcm_out && !(lout = lcm_create(o.lcm_out))) { fprintf(stderr, PROG ": cannot open LCM '%s'\n", o.lcm_out); goto out; }

	msk_step_count(o.dt, o.step, 0.5, MSK_SIM_MAX_STEPS, &per);   /* bounded in parse() */
	if (o.tend >= 0 && msk_step_count(o.tend - t0, o.step, 1e-9, MSK_SIM_MAX_STEPS, &nstep)) {
		if (o.tend < t0) fprintf(stderr, PROG ": -t %g is before the input's first time %.10g s\n", o.tend, t0);
		else fprintf(stderr, PROG ": -t %g: more than %ld steps of %g s after the input's first time %.10g s\n", o.tend, MSK_SIM_MAX_STEPS, o.step, t0);
		goto out;
	}
	fill_row(m, s, t0, cols, ncols, row);
	if (msk_wr_row(wr, row)) { fprintf(stderr, PROG ": write error\n"); goto out; }
	if (lout && publish(lout, o.chan_out, m, s, t0)) { fprintf(stderr, PROG ": LCM publish failed\n"); goto out; }
	start = wall();
	for (n = 1; nstep < 0 || n <= nstep; n++) {
		double t = t0 + n * o.step, tm = t0 + msk_sim_input_time(s);
		/* excitations over the step [t - h, t]: the input at its midpoint
		 * (the step holds it; the midpoint keeps the step second order in
		 * the input, msk_sim_set_excitation); LCM: the newest up to t */
		if (in.lcm) {
			while (in.lt < t - 1e-12 && !in.lerr) {
				int r = lcm_handle_timeout(in.lcm, o.realtime ? 1000 : 200);
				if (r <= 0) break;
			}
			if (in.lerr) { fprintf(stderr, PROG ": %s\n", in.lmsg); goto out; }
			if (in.lt < t - 1e-12) {
				if (nstep >= 0) fprintf(stderr, PROG ": LCM input stopped at t = %g s before -t %g\n", in.lt, o.tend);
				break;
			}
			memcpy(u, in.lu, sizeof(double) * (size_t)m->nmus);
		} else {
			while (!in.eof && in.t1 < tm - 1e-9) {
				rc = next_row(&in, m, &err);
				if (rc < 0) { msk_err_format(&err, buf, sizeof buf); fprintf(stderr, PROG ": %s\n", buf); goto out; }
			}
			if (in.t1 < tm - 1e-9) {
				if (nstep >= 0) {
					fprintf(stderr, PROG ": %s: input ends at t = %g s, before -t %g\n", in.name, in.t1, o.tend);
					goto out;
				}
				break;
			}
			msk_sim_input_at(tm, in.t0, in.u0, in.t1 - in.t0, in.u1, m->nmus, NULL, u);
		}
		msk_sim_set_excitation(s, u);
		if ((rc = msk_sim_step(s, &err))) {
			msk_err_format(&err, buf, sizeof buf);
			fprintf(stderr, PROG ": %s\n", buf);
			goto out;
		}
		if (n % per == 0) {
			fill_row(m, s, t, cols, ncols, row);
			for (i = 0; i < ncols; i++)
				if (!isfinite(row[i])) { fprintf(stderr, PROG ": diverged at t = %g s: column %s is not finite\n", t, cols[i].label); goto out; }
			if (msk_wr_row(wr, row)) { fprintf(stderr, PROG ": write error\n"); goto out; }
			if (lout && publish(lout, o.chan_out, m, s, t)) { fprintf(stderr, PROG ": LCM publish failed\n"); goto out; }
			if (o.realtime) pace(start, t - t0);
		}
		if (o.verbose && n % (long)floor(1.0 / o.step + 0.5) == 0)
			fprintf(stderr, PROG ": t = %g s, %.1fx real time\n", t, (t - t0) / (wall() - start + 1e-12));
	}
	ret = 0;
out:
	if (wr) {
		if (msk_wr_close(wr) && ret == 0) { fprintf(stderr, PROG ": write error\n"); ret = 1; }
		wr = NULL;
	}
	if (opened) {
		if (ret == 0) {
			if (msk_afile_commit(&af, &err)) { msk_err_format(&err, buf, sizeof buf); fprintf(stderr, PROG ": %s\n", buf); ret = 1; }
		} else msk_afile_abort(&af);
	}
	if (fflush(stdout) || ferror(stdout) || fclose(stdout)) {
		if (ret == 0) fprintf(stderr, PROG ": write error: %s\n", strerror(errno));
		ret = 1;
	}
	if (fin) fclose(fin);
	if (in.lcm) {
		if (in.sub) msk_excitation_t_unsubscribe(in.lcm, in.sub);
		lcm_destroy(in.lcm);
	}
	if (lout) lcm_destroy(lout);
	msk_rd_free(in.rd);
	free(in.map); free(in.row); free(in.u0); free(in.u1); free(in.lu);
	free(q0); free(qd0); free(klock); free(u); free(row); free(cols); free(labels);
	msk_sim_free(s);
	msk_model_free(m);
	return ret;
}
