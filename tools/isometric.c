/* SPDX-License-Identifier: BSD-2-Clause */
/*
 * isometric -- maximum isometric joint moment versus joint angle for a muscle
 * group (or a list of muscles) at a given activation and posture.
 *
 *   isometric [-m MODEL] [-j COORD] [-r LO:HI:STEP] [-g GROUP | -M LIST]
 *             [-a ACT] [-p C=V,...] [-o FILE] [-u] [-v]
 *
 * At every angle: static fibre-tendon equilibrium of each MTU at its path
 * length (msk_mtu_isometric), times its moment arm (the moment of a unit
 * tension along the path, as momentarm; h = 0.5 deg), through msk_iso_eval.
 * Moments are about the coordinate's positive direction (flexion positive).
 */
#include "msk.h"
#include "msk_iso.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PROG "isometric"
#include "tool.h"

struct opts {
	const char *model;
	const char *coord;
	const char *range;
	const char *group;
	const char *list;
	const char *pose;
	const char *out;
	double act;
	int flush, verbose;
};

static void usage(FILE *fp)
{
	fputs("usage: isometric [-m MODEL] [-j COORD] [-r LO:HI:STEP] [-g GROUP | -M LIST] [-a ACT]\n"
	      "                 [-p C=V,...] [-o FILE] [-u] [-v]\n", fp);
}

static void help(void)
{
	usage(stdout);
	fputs("\nMaximum isometric joint moment [N*m] of a muscle group about a coordinate, swept\n"
	      "over a range: fibre-tendon equilibrium force of every muscle times its moment arm,\n"
	      "split into active and passive parts, plus each muscle's moment.  Positive moments\n"
	      "turn the joint towards the coordinate's positive direction (flexion, dorsiflexion,\n"
	      "adduction).\n\n"
	      "  -m MODEL   model name, .msk file, table folder or .osim file [default]\n"
	      "  -j COORD   coordinate to sweep [the group's joint: knee-* -> knee_angle_r, ...] (was -c)\n"
	      "  -r L:H:S   range and step, degrees [the coordinate's range, 1]\n"
	      "             a range beyond the coordinate's limits is clipped to them, with a warning\n"
	      "  -g GROUP   muscle group (Table 7): hip-flexion, knee-flexion_r, ankle-plantarflexion_l ...\n"
	      "             a name without side means the right leg\n"
	      "  -M LIST    comma-separated muscles or groups [every muscle crossing COORD]\n"
	      "  -a ACT     activation of every muscle, 0..1; 0 = passive moments only [1]\n"
	      "  -p C=V,..  hold coordinates C at V degrees [defaults]\n"
	      "  -o FILE    write to FILE (atomically; .mot/.sto, any case: OpenSim storage) [stdout]\n"
	      "  -u         flush every row;  -v  verbose;  -h  help;  -V  version\n\n"
	      "example (the paper's Fig. 13 set-up):\n"
	      "  isometric -g knee-flexion -r 0:120:1 -p hip_flexion_r=70,ankle_angle_r=0\n", stdout);
}

static int parse(int argc, char **argv, struct opts *o)
{
	int ch;
	char *end;
	memset(o, 0, sizeof *o);
	o->model = "default";
	o->act = 1;
	while ((ch = getopt(argc, argv, "m:j:c:r:g:M:a:p:o:uvhV")) != -1) {
		switch (ch) {
		case 'm': o->model = optarg; break;
		case 'c': tool_old_letter('c', 'j', "-c is an LCM channel in msk's tools");
			/* fall through */
		case 'j': o->coord = optarg; break;
		case 'r': o->range = optarg; break;
		case 'g': o->group = optarg; break;
		case 'M': o->list = optarg; break;
		case 'a':
			errno = 0;
			o->act = strtod(optarg, &end);
			if (end == optarg || *end || errno || !(o->act >= 0 && o->act <= 1)) {
				fprintf(stderr, PROG ": -a: activation must be a number in [0, 1], found '%s'\n", optarg);
				usage(stderr);
				return 2;
			}
			break;
		case 'p': o->pose = optarg; break;
		case 'o': o->out = optarg; break;
		case 'u': o->flush = 1; break;
		case 'v': o->verbose = 1; break;
		default: return tool_opt_end(ch, help, usage);
		}
	}
	if (optind != argc) { usage(stderr); return 2; }
	if (o->group && o->list) { fprintf(stderr, PROG ": -g and -M exclude each other\n"); usage(stderr); return 2; }
	if (!o->coord && !o->group) {
		fprintf(stderr, PROG ": -j COORD or -g GROUP is required\n");
		usage(stderr);
		return 2;
	}
	return 0;
}

static int add_mus(int **v, int *n, int idx)
{
	int i, *p;
	for (i = 0; i < *n; i++) if ((*v)[i] == idx) return 0;
	p = realloc(*v, sizeof *p * (size_t)(*n + 1));
	if (!p) return MSK_ENOMEM;
	*v = p;
	p[(*n)++] = idx;
	return 0;
}

/* a group by name; a name without side marker means the right leg */
static int find_group(const msk_model *m, const char *name)
{
	char buf[MSK_NAME + 4];
	int g = msk_model_group(m, name);
	size_t n = strlen(name);
	if (g >= 0) return g;
	if (n + 3 > sizeof buf) return -1;
	if (n > 2 && name[n - 2] == '_' && (name[n - 1] == 'r' || name[n - 1] == 'l')) return -1;
	memcpy(buf, name, n);
	memcpy(buf + n, "_r", 3);
	return msk_model_group(m, buf);
}

static int add_group(const msk_model *m, int g, int **v, int *n, int *skipped)
{
	int i, rc = 0;
	for (i = 0; i < m->group[g].n && !rc; i++) {
		int k = m->group[g].mus[i];
		if (m->mus[k].placeholder) { (*skipped)++; continue; }
		rc = add_mus(v, n, k);
	}
	return rc;
}

/* -M list: muscles or groups */
static int parse_list(const msk_model *m, const char *list, int **v, int *n, int *skipped)
{
	char *dup = strdup(list), *save = NULL, *t;
	int rc = 0;
	if (!dup) return MSK_ENOMEM;
	for (t = strtok_r(dup, ",", &save); t && !rc; t = strtok_r(NULL, ",", &save)) {
		int i = msk_model_muscle(m, t), g;
		if (i >= 0) { rc = add_mus(v, n, i); continue; }
		if ((g = find_group(m, t)) >= 0) { rc = add_group(m, g, v, n, skipped); continue; }
		fprintf(stderr, PROG ": unknown muscle or group '%s' in model %s\n", t, m->name);
		rc = MSK_ENOTFOUND;
	}
	free(dup);
	return rc;
}

/* the coordinate a group acts on, from its name: hip-flexion_r -> hip_flexion_r */
static int group_coord(const msk_model *m, const char *gname)
{
	static const struct { const char *pre, *coord; } map[] = {
		{ "hip-flexion", "hip_flexion" }, { "hip-extension", "hip_flexion" },
		{ "hip-abduction", "hip_adduction" }, { "hip-adduction", "hip_adduction" },
		{ "hip-internal-rotation", "hip_rotation" }, { "hip-external-rotation", "hip_rotation" },
		{ "knee-", "knee_angle" }, { "ankle-", "ankle_angle" },
	};
	size_t n = strlen(gname), k;
	char buf[MSK_NAME + 8];
	char side = 'r';
	if (n > 2 && gname[n - 2] == '_') side = gname[n - 1];
	for (k = 0; k < sizeof map / sizeof map[0]; k++)
		if (!strncmp(gname, map[k].pre, strlen(map[k].pre))) {
			snprintf(buf, sizeof buf, "%s_%c", map[k].coord, side);
			return msk_model_coord(m, buf);
		}
	return -1;
}


/* the muscles (-g, -M) and the coordinate (-j, or the group's joint) to
 * sweep; 0, or 1 with the message printed */
static int select_work(const struct opts *o, const msk_model *m, int **mus, int *nm, int *skipped, int *c, int *g)
{
	const msk_coord *cc;
	int i;
	if (o->group) {
		if ((*g = find_group(m, o->group)) < 0) {
			fprintf(stderr, PROG ": unknown group '%s' in model %s (groups:", o->group, m->name);
			for (i = 0; i < m->ngroup; i++) fprintf(stderr, " %s", m->group[i].name);
			fprintf(stderr, ")\n");
			return 1;
		}
		if (add_group(m, *g, mus, nm, skipped)) return 1;
	}
	if (o->list && parse_list(m, o->list, mus, nm, skipped)) return 1;
	if (o->coord) {
		if ((*c = msk_model_coord(m, o->coord)) < 0) {
			fprintf(stderr, PROG ": unknown coordinate '%s' in model %s\n", o->coord, m->name);
			return 1;
		}
	} else if ((*c = group_coord(m, m->group[*g].name)) < 0) {
		fprintf(stderr, PROG ": group '%s' names no joint I know: give -j COORD\n", m->group[*g].name);
		return 1;
	}
	cc = &m->coord[*c];
	if (cc->indep >= 0) {
		fprintf(stderr, PROG ": coordinate '%s' follows '%s': sweep that one\n", cc->name, m->coord[cc->indep].name);
		return 1;
	}
	if (cc->type != MSK_COORD_ROT) {
		fprintf(stderr, PROG ": coordinate '%s' is a translation: joint moments need a rotation\n", cc->name);
		return 1;
	}
	return 0;
}

/* What to sweep: the muscles (-g, -M, or every one crossing the
 * coordinate) and the coordinate c with its grid lo, st, nk (-r).  0, or
 * the exit status after the message. */
static int iso_setup(const struct opts *o, const msk_model *m, int **mus, int *nm, int *c, int *g,
                     double *lo, double *st, int *nk)
{
	const msk_coord *cc;
	int i, skipped = 0;
	if (select_work(o, m, mus, nm, &skipped, c, g)) return 1;
	cc = &m->coord[*c];
	{
		msk_msgs w = { 0 };
		msk_err e;
		int gr = msk_cli_grid(cc, o->range, lo, st, nk, &w, &e);
		tool_warnings(&w);
		if (gr) {
			fprintf(stderr, PROG ": %s\n", e.msg);
			if (gr == MSK_EPARSE) usage(stderr);
			return gr != MSK_EINVAL ? 2 : 1;
		}
	}
	if (!o->group && !o->list) {
		for (i = 0; i < m->nmus; i++)
			if (!m->mus[i].placeholder && msk_path_crosses(m, 0, i, *c) && add_mus(mus, nm, i)) return 1;
		if (*nm == 0) { fprintf(stderr, PROG ": no muscle crosses %s\n", cc->name); return 1; }
	}
	if (*nm == 0) { fprintf(stderr, PROG ": no muscle to evaluate\n"); return 1; }
	for (i = 0; i < *nm; i++)
		if (!msk_path_crosses(m, 0, (*mus)[i], *c))
			fprintf(stderr, PROG ": warning: %s does not cross %s (moment 0)\n", m->mus[(*mus)[i]].name, cc->name);
	if (skipped && o->verbose)
		fprintf(stderr, PROG ": %d placeholder element(s) left out (patlig: 1 N, not a muscle)\n", skipped);
	return 0;
}

/* The sweep's table on out: per angle the total, active and passive moments
 * and each muscle's.  0, or 1 after the message. */
static int iso_sweep(const struct opts *o, const msk_model *m, double *q, const int *mus, int nm, int c, int g,
                     double lo, double st, int nk, FILE *out)
{
	const msk_coord *cc = &m->coord[c];
	int *stat = NULL, *warned = NULL;
	int rc, ret = 1, i, k, nc = 4 + nm, n;
	double *mact = NULL, *mpas = NULL, *row = NULL;
	char **lab = NULL, buf[1400];
	msk_wr *w = NULL;

	mact = malloc(sizeof(double) * (size_t)nm);
	mpas = malloc(sizeof(double) * (size_t)nm);
	stat = malloc(sizeof(int) * (size_t)nm);
	warned = calloc((size_t)nm, sizeof(int));
	if (!mact || !mpas || !stat || !warned) goto out;
	if (!(lab = calloc((size_t)nc, sizeof *lab)) || !(row = malloc(sizeof(double) * (size_t)nc))) goto out;
	for (i = 0; i < nc; i++) if (!(lab[i] = malloc(MSK_NAME + 16))) goto out;
	snprintf(lab[0], MSK_NAME + 16, "%s[deg]", cc->name);
	snprintf(lab[1], MSK_NAME + 16, "moment[N*m]");
	snprintf(lab[2], MSK_NAME + 16, "active[N*m]");
	snprintf(lab[3], MSK_NAME + 16, "passive[N*m]");
	for (i = 0; i < nm; i++) snprintf(lab[4 + i], MSK_NAME + 16, "%s[N*m]", m->mus[mus[i]].name);
	if (!(w = msk_wr_new(out, msk_table_format_for_name(o->out), nc, (const char *const *)lab, 1))) {
		fprintf(stderr, PROG ": cannot set up the output table (a muscle named twice in -M?)\n");
		goto out;
	}
	msk_wr_flush_each(w, o->flush);
	n = snprintf(buf, sizeof buf, "isometric -m %s -j %s -r %g:%g:%g -a %g", o->model, cc->name, lo, lo + (nk - 1) * st, st, o->act);
	if (o->group && n < (int)sizeof buf) n += snprintf(buf + n, sizeof buf - (size_t)n, " -g %s", m->group[g].name);
	if (o->pose && n < (int)sizeof buf) snprintf(buf + n, sizeof buf - (size_t)n, " -p %s", o->pose);
	msk_wr_comment(w, buf);
	snprintf(buf, sizeof buf, "moment = sum over muscles of r F^T (static fibre-tendon equilibrium), about +%s; "
	        "r = moment of a unit tension along the path (tangent points held), h = 0.5 deg", cc->name);
	msk_wr_comment(w, buf);
	msk_wr_comment(w, "active/passive: the parts of F^T from a F^L and F^PE at the equilibrium fibre length");
	for (k = 0; k < nk; k++) {
		double x = lo + k * st, ta = 0, tp = 0;
		q[c] = x * MSK_RAD_PER_DEG;
		if ((rc = msk_iso_eval(m, c, q, o->act, 0, nm, mus, NULL, NULL, mact, mpas, stat))) {
			fprintf(stderr, PROG ": path evaluation failed at %s = %g deg: %s\n", cc->name, x, msk_strerror(rc));
			goto out;
		}
		for (i = 0; i < nm; i++) {
			if (stat[i] && !warned[i]) {
				fprintf(stderr, PROG ": warning: %s: fibre-tendon equilibrium failed at %s = %g deg (%s): NaN\n",
				        m->mus[mus[i]].name, cc->name, x, msk_strerror(stat[i]));
				warned[i] = 1;
			}
			ta += mact[i];
			tp += mpas[i];
		}
		row[0] = x; row[1] = ta + tp; row[2] = ta; row[3] = tp;
		for (i = 0; i < nm; i++) row[4 + i] = mact[i] + mpas[i];
		if (msk_wr_row(w, row)) break;
		if (o->verbose && (k % 20 == 0 || k == nk - 1))
			fprintf(stderr, PROG ": %d/%d angles\n", k + 1, nk);
	}
	rc = tool_close_table(w);
	w = NULL;
	if (!rc) ret = 0;
out:
	if (w) msk_wr_close(w);
	if (lab) for (i = 0; i < nc; i++) free(lab[i]);
	free(lab); free(row);
	free(mact); free(mpas); free(stat); free(warned);
	return ret;
}

int main(int argc, char **argv)
{
	struct opts o;
	msk_model *m = NULL;
	msk_err err;
	msk_afile af;
	FILE *out = stdout;
	int *mus = NULL;
	int nm = 0, rc, ret = 1, nk, c = -1, g = -1, opened = 0;
	double *q = NULL, lo, st;

	msk_prov_set(argc, argv);
	tool_signals();
	if ((rc = parse(argc, argv, &o))) return rc;
	memset(&err, 0, sizeof err);
	if ((rc = tool_model_pose(o.model, o.pose, &m, &q))) { ret = rc; goto out; }
	if ((rc = iso_setup(&o, m, &mus, &nm, &c, &g, &lo, &st, &nk))) { ret = rc; goto out; }
	if (o.out) {
		if (msk_afile_open(&af, o.out, &err)) { tool_err(&err); goto out; }
		out = af.fp;
		opened = 1;
	}
	if (iso_sweep(&o, m, q, mus, nm, c, g, lo, st, nk, out)) goto out;
	if (opened) {
		opened = 0;
		if (msk_afile_commit(&af, &err)) { tool_err(&err); goto out; }
	}
	ret = 0;
out:
	if (opened) msk_afile_abort(&af);
	ret = tool_stdout_close(ret);
	free(q); free(mus);
	msk_model_free(m);
	return ret;
}
