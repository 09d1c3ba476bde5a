/* SPDX-License-Identifier: BSD-2-Clause */
/*
 * simulate -- muscle-driven forward dynamics of the model on ODE.
 *
 *   fesgen ... | simulate [-m MODEL] [-t END] [-k STEP] [-d DT] [-FzTRPxfuvq] [-j DAMP]
 *                         [-p C=V,...] [-w C=V,...] [-K C,...] [-I FILE] [-s LIST] [-l URL] [-L URL]
 *                         [-G SCENE] [-U TMAX[:WMAX[:PMAX]]] [-E URL] [-o FILE] [FILE]
 *
 * Reads muscle excitations (TSV/.sto: time[s], <muscle>.excitation, one per
 * muscle; linear interpolation in time) row by row, integrates the model
 * (lib/sim.c) and writes the state every DT seconds.  See man/simulate.1.
 */
#include "msk.h"
#include "msk_sim.h"
#include "msk_surrogate.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <lcm/lcm.h>
#include "msk_lcmio.h"
#include "msk_torque_t.h"

#define PROG "simulate"
#include "tool.h"
#define STR(x) #x
#define XSTR(x) STR(x)
#define DT_OUT 0.01     /* output interval the default -d is nearest to, s */

struct opts {
	const char *init;       /* -I FILE: initial state from a states table */
	const char *model, *pose, *speeds, *lock, *sel, *out, *in, *lcm_in, *lcm_out, *chan_in, *chan_out;
	double tend, step, dt, damp;
	int free_pelvis, zero, rigid, realtime, flush, verbose, quiet, no_passive, exact, fast, step_set, dt_set, model_set;
	const char *scene, *lcm_tau, *act;      /* -G, -E, -U */
	double act_t, act_w, act_p;
};

static void usage(FILE *fp)
{
	fputs("usage: simulate [-m MODEL] [-t END] [-k STEP] [-d DT] [-FzTRPxfuv] [-j DAMP] [-p C=V,...]\n"
	      "                [-w C=V,...] [-K C,...] [-s LIST] [-l URL [-c CHAN]] [-L URL [-C CHAN]]\n"
	      "                [-G SCENE] [-U TMAX[:WMAX[:PMAX]]] [-E URL] [-o FILE] [FILE]\n", fp);
}

/* the default output interval: the multiple of the step nearest DT_OUT,
 * rounding up (0.01 s at 1 or 2 ms, 0.012 s at the fast mode's 4 ms) */
static double default_dt(double step)
{
	double k = ceil(DT_OUT / step - 1e-9);
	return (k < 1 ? 1 : k) * step;
}

static void help(void)
{
	usage(stdout);
	fputs("\nForward dynamics of the model (ODE rigid bodies, Hill muscles, ligaments) driven\n"
	      "by muscle excitations read from FILE or stdin (time[s], <muscle>.excitation columns).\n\n"
	      "  -m MODEL   model name, .msk file, table folder or .osim file [default]\n"
	      "  -t END     stop at END s [when the input ends]\n"
	      "  -k STEP    integration step, s [" XSTR(MSK_SIM_STEP) "; with -f " XSTR(MSK_SIM_FAST_STEP) "]\n", stdout);
	printf("  -d DT      output interval, s: a multiple of STEP [the multiple of STEP nearest\n"
	       "             %g s, rounding up: %g s; with -f %g s]\n", DT_OUT, default_dt(MSK_SIM_STEP),
	       default_dt(MSK_SIM_FAST_STEP));
	fputs(
	      "  -F         free pelvis (6 DoF body) [pelvis welded to ground]\n"
	      "  -z         muscles missing from the input get zero excitation [error]\n"
	      "  -T         rigid tendons [elastic tendons, fibre length as a state] (was -r)\n"
	      "  -P         no passive joint moments [literature passive moments + damping]\n"
	      "  -j DAMP    viscous damping of every free joint coordinate, N m s/rad\n"
	      "             [table: 0.1, mtp 2]\n"
	      "  -x         exact muscle paths every step [held between 0.5 deg of motion]\n"
	      "  -f         fast mode: fitted MTU lengths and moment arms, muscle forces as\n"
	      "             joint torques, second-order start and fibres [forces at path points]\n"
	      "  -p C=V,..  initial coordinates C at V degrees (metres) [model defaults]\n"
	      "  -w C=V,..  initial speeds of coordinates C, V deg/s (m/s) [0]\n"
	      "  -K C,...   lock coordinates C at their initial values (-p or default) [none]\n"
	      "  -I FILE    initial state from the first row of FILE: coordinates, speeds,\n"
	      "             activations, fibre lengths (msk or OpenSim 3/4 columns, e.g. a\n"
	      "             Moco states file); -p and -w still win [defaults, equilibrium]\n"
	      "             (the input's '## msk-state:' lines give -k, -d, -p, -w, -K, and -m,\n"
	      "             -G, -F, -f, -T defaults; gaitfit -F and -W write them; options given\n"
	      "             here win)\n"
	      "             with -F, -p, -w and -I also take the pelvis's six coordinates\n"
	      "             (pelvis_tilt, _list, _rotation deg, _tx, _ty, _tz m: OpenSim's free joint)\n"
	      "  -s LIST    output only the columns whose names start with one of the\n"
	      "             comma-separated prefixes (time always) [all]\n"
	      "  -R         pace the run to the wall clock (real time)\n"
	      "  -l URL     read excitations from LCM (msk_excitation_t) instead of a table\n"
	      "  -c CHAN    LCM input channel [MSK_EXCITATION]\n"
	      "  -L URL     also publish each output row on LCM (msk_state_t)\n"
	      "  -C CHAN    LCM output channel [MSK_STATE]\n"
	      "  -G SCENE   ground contact: the model's contact spheres against the floor\n"
	      "             and boxes of the table SCENE (kind x y z sx sy sz rz rx; a name\n"
	      "             without '/' or '.': share/data/scene_NAME.tsv, e.g. floor); per-foot\n"
	      "             ground reactions in OpenSim's external-load columns [no contact]\n"
	      "  -U T[:W[:P]] actuator bounds of the external joint torques: N m, deg/s, W\n"
	      "             [none]; torques come from <coord>.torque[N*m] input columns; with -F\n"
	      "             <pelvis>.force_x[N] .. .moment_z[N*m] columns: a wrench on the pelvis\n"
	      "             (force at its origin, ground axes: gaitfit -W's residuals)\n"
	      "  -E URL     also read joint torques from LCM (msk_torque_t, channel MSK_TORQUE)\n"
	      "  -o FILE    write to FILE atomically; .sto/.mot: OpenSim storage (inDegrees=yes) [stdout]\n"
	      "  -u         flush every row;  -v  details on stderr (speed, the path cache)\n"
	      "  -q         no progress line (shown on stderr when it is a terminal);  -h  help;  -V  version\n\n"
	      "example:\n  fesgen -g hip-flexion_r -t 1 | simulate -s time,hip_flexion_r > run.tsv\n", stdout);
}

/* a finite number (msk_cli_num); the callers check the ranges */
static int num_arg(const char *s, double *v)
{
	return msk_cli_num(s, -HUGE_VAL, HUGE_VAL, v);
}

/* the output interval: given (a multiple of the step) or the default */
static int check_dt(struct opts *o)
{
	double r;
	if (!o->dt_set) o->dt = default_dt(o->step);
	r = o->dt / o->step;
	if (fabs(r - floor(r + 0.5)) > 1e-6 || r < 0.5) {
		fprintf(stderr, PROG ": -d %g is not a multiple of the step %g\n", o->dt, o->step);
		return 2;
	}
	{
		long n;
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

static int parse(int argc, char **argv, struct opts *o)
{
	int ch;
	memset(o, 0, sizeof *o);
	o->model = "default";
	o->tend = -1;
	o->step = MSK_SIM_STEP;
	o->dt = -1;
	o->damp = -1;
	o->chan_in = "MSK_EXCITATION";
	o->chan_out = "MSK_STATE";
	while ((ch = getopt(argc, argv, "m:t:k:d:j:p:w:K:I:s:l:c:L:C:o:G:U:E:FzTrRPxfuvqhV")) != -1) {
		switch (ch) {
		case 'm': o->model = optarg; o->model_set = 1; break;
		case 't': if (num_arg(optarg, &o->tend) || o->tend < 0) { fprintf(stderr, PROG ": -t: bad time '%s'\n", optarg); return 2; } break;
		case 'k': if (num_arg(optarg, &o->step) || !(o->step > 0) || o->step > 0.1) { fprintf(stderr, PROG ": -k: step must be in (0, 0.1] s, found '%s'\n", optarg); return 2; } o->step_set = 1; break;
		case 'd': if (num_arg(optarg, &o->dt) || !(o->dt > 0)) { fprintf(stderr, PROG ": -d: bad interval '%s'\n", optarg); return 2; } o->dt_set = 1; break;
		case 'j': if (num_arg(optarg, &o->damp) || o->damp < 0) { fprintf(stderr, PROG ": -j: damping must be >= 0 N m s/rad, found '%s'\n", optarg); return 2; } break;
		case 'P': o->no_passive = 1; break;
		case 'x': o->exact = 1; break;
		case 'f': o->fast = 1; break;
		case 'p': o->pose = optarg; break;
		case 'w': o->speeds = optarg; break;
		case 'I': o->init = optarg; break;
		case 'K': o->lock = optarg; break;
		case 's': o->sel = optarg; break;
		case 'l': o->lcm_in = optarg; break;
		case 'c': o->chan_in = optarg; break;
		case 'L': o->lcm_out = optarg; break;
		case 'C': o->chan_out = optarg; break;
		case 'o': o->out = optarg; break;
		case 'G': o->scene = optarg; break;
		case 'E': o->lcm_tau = optarg; break;
		case 'U': {
			double v[3] = { 0, 0, 0 };
			char *dup = strdup(optarg), *save = NULL, *t;
			int k = 0, bad = !dup;
			for (t = dup ? strtok_r(dup, ":", &save) : NULL; t && !bad; t = strtok_r(NULL, ":", &save), k++)
				if (k >= 3 || num_arg(t, &v[k]) || !(v[k] >= 0)) bad = 1;
			free(dup);
			if (bad || k == 0) { fprintf(stderr, PROG ": -U: want TMAX[:WMAX[:PMAX]], numbers >= 0 (N m, deg/s, W; 0: none), found '%s'\n", optarg); return 2; }
			o->act = optarg; o->act_t = v[0]; o->act_w = v[1] * MSK_RAD_PER_DEG; o->act_p = v[2];
			break;
		}
		case 'F': o->free_pelvis = 1; break;
		case 'z': o->zero = 1; break;
		case 'r': tool_old_letter('r', 'T', "-r is a coordinate range in msk's tools");
			/* fall through */
		case 'T': o->rigid = 1; break;
		case 'R': o->realtime = 1; break;
		case 'u': o->flush = 1; break;
		case 'v': o->verbose = 1; break;
		case 'q': o->quiet = 1; break;
		default: return tool_opt_end(ch, help, usage);
		}
	}
	if (optind < argc - 1) { usage(stderr); return 2; }
	if (optind == argc - 1) o->in = argv[optind];
	if (o->in && o->lcm_in) { fprintf(stderr, PROG ": give either FILE or -l URL\n"); usage(stderr); return 2; }
	if (o->lcm_in) {
		msk_err e;
		if (msk_lcmio_check_input_url(o->lcm_in, &e)) { fprintf(stderr, PROG ": -l %s\n", e.msg); usage(stderr); return 2; }
	}
	if (o->fast && o->exact) { fprintf(stderr, PROG ": -f and -x exclude each other\n"); usage(stderr); return 2; }
	if (o->fast && !o->step_set) o->step = MSK_SIM_FAST_STEP;
	return check_dt(o);
}

static double unit_of(const msk_coord *c) { return c->type == MSK_COORD_ROT ? MSK_RAD_PER_DEG : 1; }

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
enum { C_TIME, C_Q, C_QD, C_QDD, C_ROOT, C_JF, C_JM, C_MU, C_MA, C_MLM, C_MLT, C_MF, C_LL, C_LS, C_LF,
       C_GRF, C_TAU, C_POW, C_SPH };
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

/* -G: per foot OpenSim's external-load columns (r_ground_force_vx ...,
 * r_ground_force_px ..., then r_ground_torque_x ...), and per sphere (only
 * when -s names them) its force and point; torque input: the applied torque
 * and its power per coordinate that has one (tsel) */
static int ext_cols(const msk_model *m, const msk_sim *s, const char *sel, const char *tsel, ocol **v, int *n)
{
	static const char *ax = "xyz", sides[2] = { 'r', 'l' };
	int rc = 0, k, i, c;
	for (c = 0; c < m->ncoord; c++) {
		if (!tsel[c]) continue;
		rc |= add_col(v, n, sel, C_TAU, c, 0, "%s.torque%s", m->coord[c].name, "[N*m]");
		rc |= add_col(v, n, sel, C_POW, c, 0, "%s.power%s", m->coord[c].name, "[W]");
	}
	if (!msk_sim_nsphere(s)) return rc;
	for (i = 0; i < 2; i++) {
		char pre[3] = { sides[i], '_', 0 };
		for (k = 0; k < 3; k++) { char a[2] = { ax[k], 0 }; rc |= add_col(v, n, sel, C_GRF, i, k, "%sground_force_v%s[N]", pre, a); }
		for (k = 0; k < 3; k++) { char a[2] = { ax[k], 0 }; rc |= add_col(v, n, sel, C_GRF, i, 3 + k, "%sground_force_p%s[m]", pre, a); }
	}
	for (i = 0; i < 2; i++) {
		char pre[3] = { sides[i], '_', 0 };
		for (k = 0; k < 3; k++) { char a[2] = { ax[k], 0 }; rc |= add_col(v, n, sel, C_GRF, i, 6 + k, "%sground_torque_%s[N*m]", pre, a); }
	}
	if (sel)
		for (i = 0; i < m->nsphere; i++)
			for (k = 0; k < 6; k++) {
				char a[16];
				snprintf(a, sizeof a, "%s_%c[%s]", k < 3 ? "force" : "point", ax[k % 3], k < 3 ? "N" : "m");
				rc |= add_col(v, n, sel, C_SPH, i, k, "%s.%s", m->sphere[i].name, a);
			}
	return rc;
}

static double ext_value(const msk_model *m, const msk_sim *s, const ocol *c)
{
	double F[3], P[3], T, x[3], f[3], fn;
	switch (c->kind) {
	case C_TAU: return msk_sim_torque(s)[c->idx];
	case C_POW: return msk_sim_torque(s)[c->idx] * msk_sim_qd(s)[c->idx];
	case C_GRF: {
		/* the free moment along the floor normal, as a vector */
		if (!msk_sim_grf(s, c->idx ? 'l' : 'r', F, P, &T)) return 0;
		if (c->k < 3) return F[c->k];
		if (c->k < 6) return P[c->k - 3];
		return T * msk_sim_floor_normal(s)[c->k - 6];
	}
	default:
		msk_sim_sphere(s, c->idx, x, f, &fn);
		return c->k < 3 ? f[c->k] : x[c->k - 3];
	}
	(void)m;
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
		if (msk_sim_body_free(s, i) == 1)      /* 2: its own coordinates above */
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
			v = c->k < 3 ? a[c->k] / MSK_RAD_PER_DEG : X.p[c->k - 3];
			break;
		}
		case C_JF: msk_sim_reaction(s, c->idx, f, mo); v = f[c->k]; break;
		case C_JM: msk_sim_reaction(s, c->idx, f, mo); v = mo[c->k]; break;
		case C_MU: case C_MA: case C_MLM: case C_MLT: case C_MF:
			msk_sim_muscle(s, c->idx, &mu);
			v = c->kind == C_MU ? mu.u : c->kind == C_MA ? mu.a : c->kind == C_MLM ? 100 * mu.lm :
			    c->kind == C_MLT ? 100 * mu.lmt : mu.ft;
			break;
		case C_GRF: case C_TAU: case C_POW: case C_SPH: v = ext_value(m, s, c); break;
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
	double *u0, *u1;        /* excitations of those rows [nmus], then joint torques [ncoord] */
	int have1, eof;
	/* LCM: the newest message's time and excitations */
	msk_lcmio_rx *rx;
	int got;
	double lt, lt0;         /* newest and first message time */
	double *lu;
	const msk_model *m;
	char *tsel;             /* per coordinate: has a torque input (table column or -E) */
	/* -E: joint torques from LCM */
	lcm_t *tlcm;
	lcm_subscription_t *tsub;
	int tgot, terr;
	long tn;                /* torque messages received */
	double tt, *ltau;
	char tmsg[640];
	double tfirst;          /* time of the first row */
	int nin;                /* inputs: nmus excitations, ncoord torques, 6 root wrench (force, moment) */
	int wsel;               /* a root wrench column was given */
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
		if (in->map[c] >= m->nmus) { u[in->map[c]] = v; continue; }     /* a joint torque, N m */
		if (v < 0 || v > 1)
			return msk_err_set(err, MSK_ERANGE, in->name, line, c + 1, "column '%s': excitation %s outside [0, 1]", msk_rd_name(in->rd, c), msk_num(v).s);
		u[in->map[c]] = v;
	}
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
	memcpy(in->u1, in->u0, sizeof(double) * (size_t)in->nin);
	in->t0 = in->t1;
	if ((rc = check_row(in, m, in->u1, &t, err))) return rc;
	if (in->have1 && !(t > in->t1))
		return msk_err_set(err, MSK_EPARSE, in->name, msk_rd_line(in->rd), in->tcol + 1,
		                   "column 'time': time %g does not increase (previous row %g)", t, in->t1);
	in->t1 = t;
	if (!in->have1) { in->tfirst = in->t0 = t; memcpy(in->u0, in->u1, sizeof(double) * (size_t)in->nin); }
	in->have1 = 1;
	return 1;
}

/* The table's header and its msk-state lines (into st), before the model is
 * opened (the lines may name it). */
static int open_header(input *in, FILE *fp, msk_cli_state *st, msk_err *err)
{
	int rc;
	if ((rc = msk_rd_open(fp, in->name, &in->rd, err))) return rc;
	{
		int k, nc = msk_rd_ncomment(in->rd);
		const char **cv = malloc(sizeof(char *) * (size_t)(nc + 1));
		if (!cv) return MSK_ENOMEM;
		for (k = 0; k < nc; k++) cv[k] = msk_rd_comment(in->rd, k);
		rc = msk_cli_state_read(in->name, cv, nc, st, err);
		free(cv);
		if (rc) return rc;
	}
	return 0;
}

/* the child body of m's welded root joint (the body -F frees), or -1 */
static int root_body(const msk_model *m)
{
	int j, k, b = -1;
	for (j = 0; j < m->njoint; j++) {
		int has = 0;
		for (k = 0; k < 6; k++) has |= m->joint[j].ax[k].coord >= 0;
		if (m->joint[j].parent == 0 && !has) b = m->joint[j].child;
	}
	return b;
}

/* The columns of the table opened by open_header. */
static int open_table(input *in, const msk_model *m, const struct opts *o, msk_err *err)
{
	int c, i, *seen, zero = o->zero, rb = root_body(m);
	if (!(seen = calloc((size_t)m->nmus + 1, sizeof(int)))) return MSK_ENOMEM;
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
		if (dot && !strcmp(dot, ".torque")) {
			/* <coord>.torque[N*m]: an external joint torque (-U bounds it) */
			const char *un = msk_rd_unit(in->rd, c);
			int ci;
			snprintf(base, sizeof base, "%.*s", (int)(dot - nm), nm);
			ci = msk_model_coord(m, base);
			if (ci < 0) { free(seen); return msk_err_set(err, MSK_ENOTFOUND, in->name, 0, c + 1, "column '%s': no coordinate '%s' in model %s", nm, base, m->name); }
			if (un && *un && strcmp(un, "N*m")) { free(seen); return msk_err_set(err, MSK_EPARSE, in->name, 0, c + 1, "column '%s': unit '%s' (want N*m)", nm, un); }
			if (in->tsel[ci]) { free(seen); return msk_err_set(err, MSK_EPARSE, in->name, 0, c + 1, "column '%s' appears twice", nm); }
			in->tsel[ci] = 1;
			in->map[c] = m->nmus + ci;
			continue;
		}
		if (dot && rb >= 0 && (size_t)(dot - nm) == strlen(m->body[rb].name) && !strncmp(nm, m->body[rb].name, (size_t)(dot - nm))) {
			/* <root>.force_x[N] ... <root>.moment_z[N*m]: a wrench on the free root */
			static const char *const wn[6] = { ".force_x", ".force_y", ".force_z", ".moment_x", ".moment_y", ".moment_z" };
			const char *un = msk_rd_unit(in->rd, c);
			int k;
			for (k = 0; k < 6 && strcmp(dot, wn[k]); k++) ;
			if (k == 6) { free(seen); return msk_err_set(err, MSK_EPARSE, in->name, 0, c + 1, "column '%s': not '%s.force_x' .. '%s.moment_z'", nm, m->body[rb].name, m->body[rb].name); }
			if (un && *un && strcmp(un, k < 3 ? "N" : "N*m")) { free(seen); return msk_err_set(err, MSK_EPARSE, in->name, 0, c + 1, "column '%s': unit '%s' (want %s)", nm, un, k < 3 ? "N" : "N*m"); }
			if (!o->free_pelvis) { free(seen); return msk_err_set(err, MSK_EINVAL, in->name, 0, c + 1, "column '%s': a wrench on the pelvis needs a free pelvis (-F)", nm); }
			for (i = 0; i < c; i++) if (in->map[i] == m->nmus + m->ncoord + k) { free(seen); return msk_err_set(err, MSK_EPARSE, in->name, 0, c + 1, "column '%s' appears twice", nm); }
			in->map[c] = m->nmus + m->ncoord + k;
			in->wsel = 1;
			continue;
		}
		if (!dot || strcmp(dot, ".excitation")) {
			free(seen);
			return msk_err_set(err, MSK_EPARSE, in->name, 0, c + 1, "column '%s': not '<muscle>.excitation', '<coord>.torque' or '<pelvis>.force_x' .. '.moment_z'", nm);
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

/* LCM input: the next message (its time and the excitations it names) into
 * (lt, lu); 1, 0 at the end of the input, or MSK_E* with err at the message */
static int lcm_take(input *in, double idle, msk_err *err)
{
	msk_excitation_t msg;
	const void *d;
	size_t n;
	const char *w;
	long no;
	double t;
	int i, rc = msk_lcmio_rx_next(in->rx, idle, &d, &n, err);
	if (rc <= 0) return rc;
	if ((rc = msk_lcmio_decode_excitation(d, n, in->m->nmus, &msg, err))) { msk_lcmio_rx_place(in->rx, err); return rc; }
	w = msk_lcmio_rx_label(in->rx);
	no = msk_lcmio_rx_number(in->rx);
	t = msg.t;
	for (i = 0; i < msg.n && !rc; i++) {
		int mi = msk_model_muscle(in->m, msg.name[i]);
		if (mi < 0 || in->m->mus[mi].placeholder)
			rc = msk_err_set(err, MSK_ENOTFOUND, w, no, 0, "no muscle '%s' in model %s (t = %.10g s)", msg.name[i], in->m->name, t);
		else if (!(msg.u[i] >= 0 && msg.u[i] <= 1))
			rc = msk_err_set(err, MSK_ERANGE, w, no, 0, "%s excitation %.10g outside [0, 1] (t = %.10g s)", msg.name[i], msg.u[i], t);
		else in->lu[mi] = msg.u[i];
	}
	if (!rc && !isfinite(t)) rc = msk_err_set(err, MSK_EPARSE, w, no, 0, "time %g is not a number", t);
	if (!rc && in->got && !(t > in->lt)) rc = msk_err_set(err, MSK_EPARSE, w, no, 0, "time %.10g does not increase (previous message %.10g)", t, in->lt);
	msk_lcmio_free_excitation(&msg);
	if (rc) return rc;
	in->lt = t;
	in->got++;
	return 1;
}

/* -E: torque commands (t, coord names, tau), raw bytes through the checked
 * decoder (lcm-gen's trusts the lengths on the wire) */
static void on_tau(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
	input *in = user;
	msk_torque_t tm, *msg = &tm;
	msk_err e;
	int i;
	(void)ch;
	if (in->terr) return;
	in->tn++;
	memset(&e, 0, sizeof e);
	if (msk_lcmio_decode_torque(rb->data, rb->data_size, in->m->ncoord, &tm, &e)) {
		in->terr = 1;
		snprintf(in->tmsg, sizeof in->tmsg, "LCM MSK_TORQUE message %ld: %s", in->tn, e.msg);
		return;
	}
	for (i = 0; i < msg->n; i++) {
		int ci = msk_model_coord(in->m, msg->coord[i]);
		if (ci < 0) { in->terr = 1; snprintf(in->tmsg, sizeof in->tmsg, "LCM torque message at t = %g: no coordinate '%s' in model %s", msg->t, msg->coord[i], in->m->name); break; }
		if (!isfinite(msg->tau[i])) { in->terr = 1; snprintf(in->tmsg, sizeof in->tmsg, "LCM torque message at t = %g: %s torque is not finite", msg->t, msg->coord[i]); break; }
		in->ltau[ci] = msg->tau[i];
	}
	if (!in->terr && (!isfinite(msg->t) || (in->tgot && !(msg->t > in->tt)))) { in->terr = 1; snprintf(in->tmsg, sizeof in->tmsg, "LCM torque message: time %g does not increase", msg->t); }
	if (!in->terr) {
		in->tt = msg->t;
		in->tgot++;
	}
	msk_lcmio_free_torque(&tm);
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

/* -L: the free coordinates and the muscles as msk_state_t */
static int publish(lcm_t *lc, const char *chan, const msk_model *m, const msk_sim *s, double t)
{
	int c, i, nq = 0, nm = 0, rc = MSK_ENOMEM;
	int *ci = malloc(sizeof(int) * (size_t)(m->ncoord + 1)), *mi = malloc(sizeof(int) * (size_t)(m->nmus + 1));
	double *q = malloc(sizeof(double) * (size_t)(m->ncoord + 1)), *qd = malloc(sizeof(double) * (size_t)(m->ncoord + 1));
	double *a = malloc(sizeof(double) * (size_t)(m->nmus + 1)), *f = malloc(sizeof(double) * (size_t)(m->nmus + 1));
	if (!ci || !mi || !q || !qd || !a || !f) goto out;
	for (c = 0; c < m->ncoord; c++)
		if (msk_sim_coord_free(s, c)) { ci[nq] = c; q[nq] = msk_sim_q(s)[c]; qd[nq] = msk_sim_qd(s)[c]; nq++; }
	for (i = 0; i < m->nmus; i++) {
		msk_sim_mus mu;
		if (m->mus[i].placeholder) continue;
		msk_sim_muscle(s, i, &mu);
		mi[nm] = i; a[nm] = mu.a; f[nm] = mu.ft; nm++;
	}
	rc = msk_lcmio_publish_state(lc, chan, m, t, nq, ci, q, qd, nm, mi, a, f);
out:
	free(ci); free(mi); free(q); free(qd); free(a); free(f);
	return rc;
}

/* ---- the run: everything main's steps share ---- */
struct run {
	struct opts o;
	msk_model *m, *sk;
	const msk_model *pm;    /* the names -p, -w, -I use: the free-root skeleton or the model */
	msk_sim *s;
	msk_surr *surr;
	msk_sim_opts so;
	msk_err err;
	msk_afile af;
	msk_wr *wr;
	FILE *out, *fin;
	input in;
	ocol *cols;
	int ncols, opened, fmt, rootb, shown;
	char *klock;
	double *a0, *lm0;
	msk_motion *imo, *imo2;
	double *q0, *qd0, *u, *row, *tau, t0;
	long nstep, per;
	lcm_t *lout;
	char buf[1400], prov[2048], mpath[1100], spath[1100];
	double root_q6[6], root_v0[6];
	const double *so_root;
	const char **labels;
	msk_scene *scene;
	msk_cli_state st;
};

/* The table's header first: its msk-state lines set defaults, the model
 * among them.  0, or main's exit status. */
static int table_header(struct run *r)
{
	struct opts *o = &r->o;
	msk_cli_state *st = &r->st;
	r->in.name = o->in && strcmp(o->in, "-") ? o->in : "<stdin>";
	if (o->in && strcmp(o->in, "-")) {
		if (!(r->fin = fopen(o->in, "r"))) { fprintf(stderr, PROG ": %s: %s\n", o->in, strerror(errno)); return 1; }
	}
	if (open_header(&r->in, r->fin ? r->fin : stdin, st, &r->err)) { tool_err(&r->err); return 1; }
	if (st->model && !o->model_set) {
		/* a path relative to the table's folder */
		tool_relpath(r->fin ? o->in : NULL, st->model, r->mpath, sizeof r->mpath);
		if (!strchr(st->model, '/')) snprintf(r->mpath, sizeof r->mpath, "%s", st->model);
		o->model = r->mpath;
	}
	if (st->scene && !o->scene) {
		/* a path relative to the table's folder, or a shipped scene's name */
		if (strchr(st->scene, '/')) tool_relpath(r->fin ? o->in : NULL, st->scene, r->spath, sizeof r->spath);
		else snprintf(r->spath, sizeof r->spath, "%s", st->scene);
		o->scene = r->spath;
	}
	if (st->free_pelvis) o->free_pelvis = 1;
	if (st->rigid) o->rigid = 1;
	if (st->fast && !o->fast && !o->exact) {
		o->fast = 1;
		if (!o->step_set && !(st->step > 0)) { o->step = MSK_SIM_FAST_STEP; if (check_dt(o)) return 2; }
	}
	if ((st->step > 0 && !o->step_set) || (st->dt > 0 && !o->dt_set)) {
		if (st->step > 0 && !o->step_set) o->step = st->step;
		if (st->dt > 0 && !o->dt_set) { o->dt = st->dt; o->dt_set = 1; }
		if (check_dt(o)) { fprintf(stderr, PROG ": %s: (-k, -d of its msk-state line)\n", r->in.name); return 1; }
	}
	return 0;
}

/* The model, the scene, the buffers, the free root's skeleton and the
 * table's columns.  0, or main's exit status. */
static int load_model(struct run *r)
{
	struct opts *o = &r->o;
	msk_model *m;
	if (o->scene && !strchr(o->scene, '/') && !strchr(o->scene, '.')) {
		/* a shipped scene by name: share/data/scene_NAME.tsv */
		char nm[256];
		snprintf(nm, sizeof nm, "%s", o->scene);
		snprintf(r->spath, sizeof r->spath, "%s/data/scene_%s.tsv", msk_sharedir(), nm);
		o->scene = r->spath;
	}
	if (msk_model_open(o->model, &r->m, &r->err)) { tool_err(&r->err); return 1; }
	m = r->m;
	r->in.m = m;
	r->in.step = o->step;
	r->in.nin = m->nmus + m->ncoord + 6;
	r->q0 = calloc((size_t)m->ncoord + 7, sizeof(double));
	r->qd0 = calloc((size_t)m->ncoord + 7, sizeof(double));
	r->klock = calloc((size_t)m->ncoord + 1, 1);
	r->u = calloc((size_t)r->in.nin + 1, sizeof(double));
	r->in.u0 = calloc((size_t)r->in.nin + 1, sizeof(double));
	r->in.u1 = calloc((size_t)r->in.nin + 1, sizeof(double));
	r->in.lu = calloc((size_t)m->nmus + 1, sizeof(double));
	r->in.tsel = calloc((size_t)m->ncoord + 1, 1);
	r->in.ltau = calloc((size_t)m->ncoord + 1, sizeof(double));
	r->tau = calloc((size_t)m->ncoord + 1, sizeof(double));
	if (!r->q0 || !r->qd0 || !r->klock || !r->u || !r->in.u0 || !r->in.u1 || !r->in.lu || !r->in.tsel || !r->in.ltau || !r->tau) return 1;
	if (o->scene && msk_scene_read(o->scene, &r->scene, &r->err)) { tool_err(&r->err); return 1; }
	if (o->scene && !m->nsphere) { fprintf(stderr, PROG ": -G: model %s has no contact spheres (contact.tsv)\n", m->name); return 1; }
	msk_model_default_q(m, r->q0);
	if (o->free_pelvis && root_body(m) >= 0) {
		/* -p, -w, -I name the pelvis's six coordinates too: the free-root skeleton's names */
		if (msk_invdyn_free_root(m, &r->sk, &r->err)) { tool_err(&r->err); return 1; }
		msk_sim_root_pose(m, r->q0 + m->ncoord);
		memcpy(r->root_q6, r->q0 + m->ncoord, sizeof r->root_q6);
	}
	r->pm = r->sk ? r->sk : m;
	if (!o->lcm_in && open_table(&r->in, m, o, &r->err)) { tool_err(&r->err); return 1; }
	return 0;
}

/* -I: the first row of a states table (msk_motion.h: plain or OpenSim 4
 * columns).  0, or main's exit status. */
static int read_init(struct run *r)
{
	const msk_model *m = r->m;
	msk_msgs w = { 0 };
	int i, rc;
	if (!(r->a0 = malloc(sizeof(double) * ((size_t)m->nmus + 1))) || !(r->lm0 = malloc(sizeof(double) * ((size_t)m->nmus + 1)))) return 1;
	for (i = 0; i < m->nmus; i++) r->a0[i] = r->lm0[i] = NAN;
	rc = msk_motion_read(r->o.init, m, 0, &r->imo, &w, &r->err);
	if (!rc && r->sk) {
		/* the pelvis's columns through the free-root skeleton (the
		 * muscles' through the model): the model's "not used" list
		 * is shown when more than those are left */
		msk_msgs w2 = { 0 };
		int c, np = 0;
		rc = msk_motion_read(r->o.init, r->sk, 0, &r->imo2, &w2, &r->err);
		msk_msgs_clear(&w2);
		for (c = m->ncoord; !rc && c < r->sk->ncoord; c++) np += (r->imo2->col && r->imo2->col[c] >= 0) + (r->imo2->scol && r->imo2->scol[c] >= 0);
		if (!rc && r->imo->nunmapped <= np) msk_msgs_clear(&w);
	}
	tool_warnings(&w);
	if (rc) { msk_err_format(&r->err, r->buf, sizeof r->buf); fprintf(stderr, PROG ": -I %s\n", r->buf); return 1; }
	msk_motion_state(r->imo, m, 0, r->q0, NULL, r->a0, r->lm0);
	if (r->imo2) msk_motion_state(r->imo2, r->sk, 0, r->q0, NULL, NULL, NULL);
	return 0;
}

/* The initial state: the header's and the options' pose, locks and speeds,
 * -I, the free pelvis placed.  0, or main's exit status. */
static int initial_state(struct run *r)
{
	const struct opts *o = &r->o;
	msk_model *m = r->m;
	const msk_model *pm = r->pm;
	int rc;
	if (r->st.pose && tool_pose(pm, r->st.pose, r->q0, MSK_CLI_STRICT, 'p')) return 1;
	if (o->init && (rc = read_init(r))) return rc;
	if (o->pose && (rc = tool_pose(pm, o->pose, r->q0, MSK_CLI_STRICT, 'p'))) { if (!r->sk && strstr(o->pose, "pelvis_")) fprintf(stderr, PROG ": (the pelvis's six coordinates need a free pelvis: -F)\n"); return rc; }
	if (r->st.lock && parse_lock(r->m, r->st.lock, r->q0, r->klock)) return 1;
	if (o->lock && (rc = parse_lock(r->m, o->lock, r->q0, r->klock))) return rc;
	if (r->st.speeds && tool_pose(pm, r->st.speeds, r->qd0, MSK_CLI_SPEED, 'w')) return 1;
	if (r->imo) msk_motion_state(r->imo2 ? r->imo2 : r->imo, r->imo2 ? r->sk : m, 0, NULL, r->qd0, NULL, NULL);
	if (o->speeds && (rc = tool_pose(pm, o->speeds, r->qd0, MSK_CLI_SPEED, 'w'))) { if (!r->sk && strstr(o->speeds, "pelvis_")) fprintf(stderr, PROG ": (the pelvis's six coordinates need a free pelvis: -F)\n"); return rc; }
	if (r->sk) {
		/* the pelvis placed and moving as given (the model's weld as it is otherwise) */
		int k, moved = 0;
		for (k = 0; k < 6; k++) moved |= r->q0[m->ncoord + k] != r->root_q6[k] || r->qd0[m->ncoord + k] != 0;
		if (moved && msk_sim_root_place(m, NULL, r->q0, r->qd0, r->root_v0, &r->err)) { tool_err(&r->err); return 1; }
		if (moved) r->so_root = r->root_v0;
	}
	return 0;
}

/* LCM input: the first message starts the run.  0 or 1. */
static int first_message(struct run *r)
{
	int rc;
	if (msk_lcmio_rx_open(r->o.lcm_in, r->o.chan_in, &r->in.rx, &r->err) || (rc = lcm_take(&r->in, 2, &r->err)) < 0) { tool_err(&r->err); return 1; }
	if (rc == 0) { fprintf(stderr, PROG ": no message on LCM channel %s within 2 s\n", r->o.chan_in); return 1; }
	r->t0 = r->in.lt;
	memcpy(r->u, r->in.lu, sizeof(double) * (size_t)r->m->nmus);
	return 0;
}

/* Table input: the first row starts the run.  0 or 1. */
static int first_row(struct run *r)
{
	int rc = next_row(&r->in, r->m, &r->err);
	if (rc < 0) { tool_err(&r->err); return 1; }
	if (rc == 0) { fprintf(stderr, PROG ": %s: no data rows\n", r->in.name); return 1; }
	r->t0 = r->in.t1;
	memcpy(r->u, r->in.u1, sizeof(double) * (size_t)r->m->nmus);
	return 0;
}

/* The simulation (with -f's fitted paths), -E's subscription, the checks of
 * the torque and wrench inputs and the output columns.  0 or 1. */
static int start_sim(struct run *r)
{
	const struct opts *o = &r->o;
	const msk_model *m = r->m;
	msk_sim_opts *so = &r->so;
	int c, i;
	msk_sim_opts_default(so);
	so->step = o->step;
	so->free_pelvis = o->free_pelvis;
	so->rigid_tendon = o->rigid;
	so->q0 = r->q0;
	so->qd0 = r->qd0;
	so->no_passive = o->no_passive;
	so->damping = o->damp;
	if (o->exact) so->path_tol = 0;
	so->fast = o->fast;
	so->scene = r->scene;
	so->root_v0 = r->so_root;
	so->act_torque = o->act_t; so->act_speed = o->act_w; so->act_power = o->act_p;
	if (o->fast) {
		/* the fitted paths: built once per model, then from the cache */
		static const char *const what[] = { "loaded from the cache", "built and cached", "built (the cached one was damaged or stale) and cached", "built (no cache folder)" };
		int cst;
		double t1 = wall();
		if (msk_surr_cached(m, NULL, NULL, &r->surr, &cst, &r->err)) { tool_err(&r->err); return 1; }
		so->surr = r->surr;
		if (o->verbose) fprintf(stderr, PROG ": fitted paths %s in %.3f s\n", what[cst], wall() - t1);
	}
	if (msk_sim_new(m, so, &r->s, &r->err) || msk_sim_start_state(r->s, r->u, r->a0, r->lm0, &r->err)) { tool_err(&r->err); return 1; }
	if (o->lcm_tau) {
		/* -E: torques on every coordinate that can take one; the first
		 * command is needed before the first step */
		for (c = 0; c < m->ncoord; c++) if (msk_sim_torque_ok(r->s, c)) r->in.tsel[c] = 1;
		if (!(r->in.tlcm = lcm_create(o->lcm_tau))) { fprintf(stderr, PROG ": cannot open LCM '%s'\n", o->lcm_tau); return 1; }
		r->in.tsub = lcm_subscribe(r->in.tlcm, "MSK_TORQUE", on_tau, &r->in);
	}
	for (c = 0; c < m->ncoord; c++)
		if (r->in.tsel[c] && !msk_sim_torque_ok(r->s, c) && !o->lcm_tau) {
			fprintf(stderr, PROG ": %s: column '%s.torque': coordinate %s cannot take a joint torque (locked, coupled, a translation or the free root)\n", r->in.name, m->coord[c].name, m->coord[c].name);
			return 1;
		}
	for (i = 1; i < m->nbody; i++) if (msk_sim_body_free(r->s, i)) r->rootb = i;
	if (r->in.wsel && r->rootb < 0) { fprintf(stderr, PROG ": %s: the pelvis wrench columns need a free pelvis (-F)\n", r->in.name); return 1; }
	if (make_cols(m, r->s, o->sel, r->klock, &r->cols, &r->ncols) || ext_cols(m, r->s, o->sel, r->in.tsel, &r->cols, &r->ncols)) return 1;
	if (!(r->labels = malloc(sizeof(char *) * (size_t)r->ncols)) || !(r->row = malloc(sizeof(double) * (size_t)r->ncols))) return 1;
	for (i = 0; i < r->ncols; i++) r->labels[i] = r->cols[i].label;
	return 0;
}

/* The provenance line: the command that reproduces the run */
static void provenance(struct run *r)
{
	const struct opts *o = &r->o;
	char *c = r->prov;
	char dj[1100] = "";
	size_t L = 0;
	if (o->damp >= 0) L += (size_t)snprintf(dj + L, sizeof dj - L, " -j %g", o->damp);
	if (o->pose && L < sizeof dj) L += (size_t)snprintf(dj + L, sizeof dj - L, " -p %s", o->pose);
	if (o->speeds && L < sizeof dj) L += (size_t)snprintf(dj + L, sizeof dj - L, " -w %s", o->speeds);
	if (o->lock && L < sizeof dj) L += (size_t)snprintf(dj + L, sizeof dj - L, " -K %s", o->lock);
	if (o->init && L < sizeof dj) L += (size_t)snprintf(dj + L, sizeof dj - L, " -I %s", o->init);
	if (o->scene && L < sizeof dj) L += (size_t)snprintf(dj + L, sizeof dj - L, " -G %s", o->scene);
	if (o->act && L < sizeof dj) L += (size_t)snprintf(dj + L, sizeof dj - L, " -U %s", o->act);
	if (o->lcm_tau && L < sizeof dj) snprintf(dj + L, sizeof dj - L, " -E %s", o->lcm_tau);
	snprintf(c, sizeof r->prov, "simulate -m %s -k %g -d %g%s%s%s%s%s%s%s: ODE forward dynamics, %s tendons, pelvis %s, passive joint moments %s, muscle paths %s",
	         o->model, o->step, o->dt, o->free_pelvis ? " -F" : "", o->rigid ? " -T" : "", o->zero ? " -z" : "",
	         o->no_passive ? " -P" : "", o->exact ? " -x" : "", o->fast ? " -f" : "", dj,
	         o->rigid ? "rigid" : "elastic", o->free_pelvis ? "free" : "fixed", o->no_passive ? "off" : "on",
	         o->exact ? "exact every step" : o->fast ? "fitted (lengths and moment arms), forces as joint torques" : "held within 0.5 deg");
	msk_wr_comment(r->wr, c);
}

/* The output table (-o or stdout), its provenance line and -L.  0 or 1. */
static int open_output(struct run *r)
{
	const struct opts *o = &r->o;
	if (o->out) {
		r->fmt = msk_table_format_for_name(o->out);
		if (msk_afile_open(&r->af, o->out, &r->err)) { tool_err(&r->err); return 1; }
		r->out = r->af.fp;
		r->opened = 1;
	}
	if (!(r->wr = msk_wr_new(r->out, r->fmt, r->ncols, r->labels, 1))) { fprintf(stderr, PROG ": out of memory\n"); return 1; }
	if (o->flush) msk_wr_flush_each(r->wr, 1);
	provenance(r);
	if (o->lcm_out && !(r->lout = lcm_create(o->lcm_out))) { fprintf(stderr, PROG ": cannot open LCM '%s'\n", o->lcm_out); return 1; }
	return 0;
}

/* The excitations of the step ending at t from LCM: the newest up to t.
 * 0 go on, 1 the input has ended (a normal end), -1 an error. */
static int step_lcm(struct run *r, double t)
{
	input *in = &r->in;
	int rc;
	while (in->lt < t - 1e-12) {
		rc = lcm_take(in, r->o.realtime ? 1 : 0.2, &r->err);
		if (rc < 0) { tool_err(&r->err); return -1; }
		if (rc == 0) break;
	}
	if (in->lt < t - 1e-12) {
		if (r->nstep >= 0) fprintf(stderr, PROG ": LCM input stopped at t = %g s before -t %g\n", in->lt, r->o.tend);
		return 1;
	}
	memcpy(r->u, in->lu, sizeof(double) * (size_t)r->m->nmus);
	return 0;
}

/* The inputs of the step from the table: at the input time tm.  0 go on,
 * 1 the table has ended (a normal end), -1 an error. */
static int step_table(struct run *r, double tm)
{
	input *in = &r->in;
	while (!in->eof && in->t1 < tm - 1e-9) {
		if (next_row(in, r->m, &r->err) < 0) { tool_err(&r->err); return -1; }
	}
	if (in->t1 < tm - 1e-9) {
		if (r->nstep >= 0) {
			fprintf(stderr, PROG ": %s: input ends at t = %g s, before -t %g\n", in->name, in->t1, r->o.tend);
			return -1;
		}
		return 1;
	}
	msk_sim_input_at(tm, in->t0, in->u0, in->t1 - in->t0, in->u1, in->nin, NULL, r->u);
	return 0;
}

/* -E: the command for the step's start (t - h).  0 go on, 1 a normal end,
 * -1 an error. */
static int step_torque_lcm(struct run *r, double t)
{
	input *in = &r->in;
	const double h = r->o.step;
	while (!in->terr && (!in->tgot || in->tt < t - h - 1e-12)) {
		int k = lcm_handle_timeout(in->tlcm, r->o.realtime ? 1000 : 200);
		if (k <= 0) break;
	}
	if (in->terr) { fprintf(stderr, PROG ": %s\n", in->tmsg); return -1; }
	if (!in->tgot || in->tt < t - h - 1e-12) {
		if (r->nstep >= 0 || !in->tgot) { fprintf(stderr, PROG ": LCM torque input (-E) stopped at t = %g s\n", in->tgot ? in->tt : r->t0); return -1; }
		return 1;
	}
	return 0;
}

/* The step ending at t: joint torques, the pelvis wrench, excitations, the
 * step.  0 or -1. */
static int step_sim(struct run *r, double t)
{
	const msk_model *m = r->m;
	input *in = &r->in;
	int i;
	for (i = 0; i < m->ncoord; i++) r->tau[i] = (in->tsel[i] ? r->u[m->nmus + i] : 0) + (in->tlcm ? in->ltau[i] : 0);
	if (msk_sim_set_torque(r->s, r->tau, &r->err)) {
		msk_err_format(&r->err, r->buf, sizeof r->buf); fprintf(stderr, PROG ": t = %g s: %s\n", t - r->o.step, r->buf); return -1;
	}
	if (in->wsel) {
		/* the pelvis wrench: the force at the pelvis's origin, ground axes */
		msk_pose X;
		const double *w6 = r->u + m->nmus + m->ncoord;
		msk_sim_body_pose(r->s, r->rootb, &X);
		if (msk_sim_add_root_wrench(r->s, w6, X.p, w6 + 3, &r->err)) {
			msk_err_format(&r->err, r->buf, sizeof r->buf); fprintf(stderr, PROG ": t = %g s: %s\n", t - r->o.step, r->buf); return -1;
		}
	}
	msk_sim_set_excitation(r->s, r->u);
	if (msk_sim_step(r->s, &r->err)) { tool_err(&r->err); return -1; }
	return 0;
}

/* The state at t: a row of the table and an LCM message.  0 or -1. */
static int emit(struct run *r, double t, int check)
{
	int i;
	fill_row(r->m, r->s, t, r->cols, r->ncols, r->row);
	for (i = 0; check && i < r->ncols; i++)
		if (!isfinite(r->row[i])) { fprintf(stderr, PROG ": diverged at t = %g s: column %s is not finite\n", t, r->cols[i].label); return -1; }
	if (msk_wr_row(r->wr, r->row)) { fprintf(stderr, PROG ": write error\n"); return -1; }
	if (r->lout && publish(r->lout, r->o.chan_out, r->m, r->s, t)) { fprintf(stderr, PROG ": LCM publish failed\n"); return -1; }
	return 0;
}

/* The run from t0: to -t, or to the input's end.  0 or 1. */
static int run_loop(struct run *r)
{
	const struct opts *o = &r->o;
	msk_progress prog;
	const char *pl;
	double start;
	long n;
	int rc, show;
	msk_step_count(o->dt, o->step, 0.5, MSK_SIM_MAX_STEPS, &r->per);   /* bounded in parse() */
	if (o->tend >= 0 && msk_step_count(o->tend - r->t0, o->step, 1e-9, MSK_SIM_MAX_STEPS, &r->nstep)) {
		if (o->tend < r->t0) fprintf(stderr, PROG ": -t %g is before the input's first time %.10g s\n", o->tend, r->t0);
		else fprintf(stderr, PROG ": -t %g: more than %ld steps of %g s after the input's first time %.10g s\n", o->tend, MSK_SIM_MAX_STEPS, o->step, r->t0);
		return 1;
	}
	if (emit(r, r->t0, 0)) return 1;
	start = wall();
	show = !o->quiet && isatty(2);
	msk_progress_start(&prog, PROG, "s", r->nstep >= 0 ? r->nstep * o->step : 0, 0.5);
	for (n = 1; r->nstep < 0 || n <= r->nstep; n++) {
		double t = r->t0 + n * o->step, tm = r->t0 + msk_sim_input_time(r->s);
		/* excitations over the step [t - h, t]: the input at its midpoint
		 * (the step holds it; the midpoint keeps the step second order in
		 * the input, msk_sim_set_excitation); LCM: the newest up to t */
		rc = r->in.rx ? step_lcm(r, t) : step_table(r, tm);
		if (!rc && r->in.tlcm) rc = step_torque_lcm(r, t);
		if (rc < 0) return 1;
		if (rc > 0) break;
		if (step_sim(r, t)) return 1;
		if (n % r->per == 0) {
			if (emit(r, t, 1)) return 1;
			if (o->realtime) pace(start, t - r->t0);
		}
		if (show && (pl = msk_progress_line(&prog, n * o->step))) { fprintf(stderr, "\r%s  ", pl); r->shown = 1; }
		if (o->verbose && n % (long)floor(1.0 / o->step + 0.5) == 0)
			fprintf(stderr, PROG ": t = %g s, %.1fx real time\n", t, (t - r->t0) / (wall() - start + 1e-12));
	}
	return 0;
}

/* The end: the output committed (ret 0) or removed, everything freed.
 * main's exit status. */
static int finish(struct run *r, int ret)
{
	input *in = &r->in;
	if (r->shown) fputc('\n', stderr);
	if (r->wr) {
		if (msk_wr_close(r->wr) && ret == 0) { fprintf(stderr, PROG ": write error\n"); ret = 1; }
		r->wr = NULL;
	}
	if (r->opened) {
		if (ret == 0) {
			if (msk_afile_commit(&r->af, &r->err)) { tool_err(&r->err); ret = 1; }
		} else msk_afile_abort(&r->af);
	}
	ret = tool_stdout_close(ret);
	if (r->fin) fclose(r->fin);
	msk_lcmio_rx_free(in->rx);
	if (r->lout) lcm_destroy(r->lout);
	if (in->tlcm) {
		if (in->tsub) lcm_unsubscribe(in->tlcm, in->tsub);
		lcm_destroy(in->tlcm);
	}
	free(in->tsel); free(in->ltau); free(r->tau);
	msk_rd_free(in->rd);
	free(in->map); free(in->row); free(in->u0); free(in->u1); free(in->lu);
	free(r->a0); free(r->lm0); msk_motion_free(r->imo); msk_motion_free(r->imo2);
	free(r->q0); free(r->qd0); free(r->klock); free(r->u); free(r->row); free(r->cols); free(r->labels);
	msk_sim_free(r->s);
	msk_scene_free(r->scene);
	msk_surr_free(r->surr);
	msk_model_free(r->m);
	msk_model_free(r->sk);
	msk_cli_state_free(&r->st);
	return ret;
}

int main(int argc, char **argv)
{
	static struct run run;
	struct run *r = &run;
	int rc;

	r->out = stdout;
	r->fmt = MSK_FMT_TSV;
	r->nstep = -1;
	r->per = 1;
	r->rootb = -1;
	msk_prov_set(argc, argv);
	tool_signals();
	if ((rc = parse(argc, argv, &r->o))) return rc;
	if (!r->o.lcm_in && (rc = table_header(r))) return finish(r, rc);
	if ((rc = load_model(r)) || (rc = initial_state(r))) return finish(r, rc);
	if ((rc = r->o.lcm_in ? first_message(r) : first_row(r))) return finish(r, rc);
	if ((rc = start_sim(r)) || (rc = open_output(r)) || (rc = run_loop(r))) return finish(r, rc);
	return finish(r, 0);
}
