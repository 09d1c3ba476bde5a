/* SPDX-License-Identifier: BSD-2-Clause */
/*
 * mkmodel -- build and check an msk model from plain tables (or import an
 * OpenSim .osim file) and write the compiled model file.
 *
 *   mkmodel [-qsc] [-o out.msk] [DIR | NAME]
 *   mkmodel -i model.osim [-qsc] [-o out.msk]
 *   mkmodel -x out.osim [DIR | NAME | FILE.msk | -i model.osim]
 *   mkmodel -P SD[:SD:SD] [-S SEED] ... (Monte Carlo: perturbed F0, lopt, lts)
 */
#include "msk.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define PROG "mkmodel"
#include "tool.h"

struct opts {
	const char *out;      /* -o: compiled model file; stdout when absent */
	const char *osim;     /* -i: import this OpenSim file */
	const char *xosim;    /* -x: export to this OpenSim 4 file */
	int summary;          /* -s */
	int check_only;       /* -n */
	int quiet;            /* -q */
	int verbose;          /* -v */
	int perturb;          /* -P given */
	msk_perturb pert;     /* -P SDs, -S seed [1] */
	int seed_given;       /* -S given */
	const char *dir;      /* operand */
};

static void usage(FILE *fp)
{
	fputs("usage: mkmodel [-nqsv] [-P SD[:SD:SD] [-S SEED]] [-o out.msk] [-x out.osim] [DIR|NAME|FILE.msk]\n"
	      "       mkmodel -i model.osim [-nqsv] [-P SD[:SD:SD] [-S SEED]] [-o out.msk] [-x out.osim]\n", fp);
}

static void help(void)
{
	usage(stdout);
	fputs("\nBuild an msk model from its tables (DIR, or NAME under $MSK_SHAREDIR/models/),\n"
	      "check it, and write the compiled model file.\n\n"
	      "  -o FILE   write the compiled model to FILE (atomically) [stdout]\n"
	      "  -i FILE   import an OpenSim .osim model (2.x or 4.x format) instead of tables\n"
	      "  -x FILE   export the model as an OpenSim 4 model file (.osim, atomically);\n"
	      "            what OpenSim cannot hold is listed on stderr [no export]\n"
	      "  -s        print the model summary (TSV, one row per muscle) to stdout\n"
	      "  -n        check only: write no model (was -c)\n"
	      "  -P F:L:T  perturb every muscle's F0, lopt and lts by these relative SDs, each in\n"
	      "            [0, 0.3] (one value: all three): factor 1 + SD z, z normal truncated to\n"
	      "            |z| <= 3, one draw per muscle for both legs (mkmodel(1)) [no perturbation]\n"
	      "  -S SEED   random seed of -P, 0..4294967295; the same seed, the same model [1] (was -R)\n"
	      "  -q        do not print warnings\n"
	      "  -v        verbose: print what was read\n"
	      "  -h        this help;  -V  version\n\n"
	      "example:\n  mkmodel -o share/models/default.msk share/models/default && mkmodel -s -n default\n", stdout);
}

/* -P SD or SD:SD:SD (F0, lopt, lts); the range is the library's to check */
static int parse_sds(const char *s, msk_perturb *p)
{
	double v[3];
	int n = 0;
	char buf[64], *c;
	if (strlen(s) >= sizeof buf) return -1;
	strcpy(buf, s);
	for (c = strtok(buf, ":"); c; c = strtok(NULL, ":")) {
		if (n == 3 || msk_cli_num(c, -HUGE_VAL, HUGE_VAL, &v[n])) return -1;
		n++;
	}
	if (n == 0 || s[0] == ':' || s[strlen(s) - 1] == ':' || strstr(s, "::")) return -1;
	if (n == 2) return -1;
	if (n == 1) v[1] = v[2] = v[0];
	p->sd_f0 = v[0]; p->sd_lopt = v[1]; p->sd_lts = v[2];
	return 0;
}

/* -S SEED: decimal digits only, 0..4294967295 (as gaitfit -S) */
static int parse_seed(const char *s, unsigned long long *seed)
{
	unsigned long long v = 0;
	if (!*s) return -1;
	for (; *s; s++) {
		if (*s < '0' || *s > '9') return -1;
		v = 10 * v + (unsigned)(*s - '0');
		if (v > 4294967295ULL) return -1;
	}
	*seed = v;
	return 0;
}

static int parse(int argc, char **argv, struct opts *o)
{
	int ch;
	memset(o, 0, sizeof *o);
	o->pert.seed = 1;
	while ((ch = getopt(argc, argv, "o:i:x:sncqvP:S:R:hV")) != -1) {
		switch (ch) {
		case 'P':
			if (parse_sds(optarg, &o->pert)) {
				fprintf(stderr, PROG ": -P: '%s' is not SD or SD:SD:SD (relative SDs of F0, lopt, lts)\n", optarg);
				usage(stderr); return 2;
			}
			o->perturb = 1; break;
		case 'R': tool_old_letter('R', 'S', "-R paces to the clock in msk's tools");
			/* fall through */
		case 'S':
			if (parse_seed(optarg, &o->pert.seed)) {
				fprintf(stderr, PROG ": -S: '%s' is not a seed (an integer 0..4294967295)\n", optarg);
				usage(stderr); return 2;
			}
			o->seed_given = 1; break;
		case 'o': o->out = optarg; break;
		case 'i': o->osim = optarg; break;
		case 'x': o->xosim = optarg; break;
		case 's': o->summary = 1; break;
		case 'c': tool_old_letter('c', 'n', "-c is an LCM channel in msk's tools");
			/* fall through */
		case 'n': o->check_only = 1; break;
		case 'q': o->quiet = 1; break;
		case 'v': o->verbose = 1; break;
		default: return tool_opt_end(ch, help, usage);
		}
	}
	if (o->seed_given && !o->perturb) { fprintf(stderr, PROG ": -S needs -P (the SDs to draw with)\n"); usage(stderr); return 2; }
	if (o->osim && optind < argc) { fprintf(stderr, PROG ": -i takes no table folder\n"); usage(stderr); return 2; }
	if (!o->osim) {
		if (optind + 1 != argc) { usage(stderr); return 2; }
		o->dir = argv[optind];
	}
	return 0;
}

static int is_dir(const char *p)
{
	struct stat st;
	return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

static int is_file(const char *p)
{
	struct stat st;
	return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

/* Does m have a group of the groups table file already (NAME_r or NAME_l)? */
static int groups_present(const msk_model *m, const char *file)
{
	msk_tab *t = NULL;
	msk_err e;
	long r;
	int k, found = 0;
	char nm[MSK_NAME + 4];
	if (msk_tab_read(file, &t, &e) || (k = msk_tab_col(t, "group")) < 0) { msk_tab_free(t); return 0; }
	for (r = 0; r < t->nrow && !found; r++) {
		snprintf(nm, sizeof nm, "%s_r", msk_tab_str(t, r, k));
		found = msk_model_group(m, nm) >= 0;
		snprintf(nm, sizeof nm, "%s_l", msk_tab_str(t, r, k));
		found |= msk_model_group(m, nm) >= 0;
	}
	msk_tab_free(t);
	return found;
}

static int ndof(const msk_model *m, int *coupled, int *locked)
{
	int i, n = 0;
	*coupled = *locked = 0;
	for (i = 0; i < m->ncoord; i++) {
		if (m->coord[i].indep >= 0) (*coupled)++;
		else if (m->coord[i].locked) (*locked)++;
		else n++;
	}
	return n;
}

static void summary(const msk_model *m)
{
	int i, nr = 0, nl = 0, nph = 0, coupled, locked, dof = ndof(m, &coupled, &locked);
	int ligr = 0, ligl = 0;
	for (i = 0; i < m->nmus; i++) {
		if (m->mus[i].placeholder) { nph++; continue; }
		if (m->mus[i].side == 'r') nr++;
		else if (m->mus[i].side == 'l') nl++;
	}
	for (i = 0; i < m->nlig; i++) {
		if (m->lig[i].side == 'r') ligr++;
		else if (m->lig[i].side == 'l') ligl++;
	}
	printf("## %s\n", msk_prov_command());
	printf("## model\t%s\n", m->name);
	printf("## source\t%s\n", m->source);
	printf("## bodies\t%d\n", m->nbody - 1);
	printf("## total_mass[kg]\t%.10g\n", msk_model_total_mass(m));
	printf("## joints\t%d\n", m->njoint);
	printf("## coordinates\t%d (%d free, %d locked, %d coupled)\n", m->ncoord, dof, locked, coupled);
	printf("## dof\t%d\n", dof);
	printf("## muscles\t%d (right %d, left %d)\n", nr + nl + (m->nmus - nph - nr - nl), nr, nl);
	printf("## placeholders\t%d\n", nph);
	printf("## ligaments\t%d (right %d, left %d)\n", m->nlig, ligr, ligl);
	printf("## wrap_surfaces\t%d\n", m->nwrap);
	printf("## groups\t%d\n", m->ngroup);
	printf("## markers\t%d\n", m->nmark);
	printf("# muscle\tside\tf0[N]\tlopt[cm]\tlts[cm]\tpennation[deg]\tlmt_max[cm]\tpoints\twraps\tplaceholder\n");
	for (i = 0; i < m->nmus; i++) {
		const msk_muscle *u = &m->mus[i];
		printf("%s\t%c\t", u->name, u->side ? u->side : '-');
		msk_print_num(stdout, u->f0); putchar('\t');
		msk_print_num(stdout, 100 * u->lopt); putchar('\t');
		msk_print_num(stdout, 100 * u->lts); putchar('\t');
		msk_print_num(stdout, u->alpha0 * MSK_DEG_PER_RAD); putchar('\t');
		msk_print_num(stdout, 100 * u->lmt_max); putchar('\t');
		printf("%d\t%d\t%d\n", u->np, u->nw, u->placeholder);
	}
}

/* ---- the run: everything main's steps share ---- */
struct run {
	struct opts o;
	msk_model *m;
	msk_msgs warn, chk;
	msk_err err;
	char dir[1024], buf[1200];
	int from_tables;
	const char *what;     /* the file or folder named in messages */
};

/* -i: the OpenSim file imported, with the paper's Table 7 groups where its
 * muscles have them.  An msk error code. */
static int import_osim(struct run *r)
{
	const struct opts *o = &r->o;
	msk_osim_report rep;
	int i, rc;
	memset(&rep, 0, sizeof rep);
	rc = msk_osim_import(o->osim, &r->m, &rep, &r->err);
	if (!rc && !o->quiet) {
		fprintf(stderr, PROG ": %s: OpenSim document version %d: %d bodies, %d joints, %d coordinates, "
		        "%d muscles, %d wrap objects, %d constraints, %d ligaments\n", o->osim, rep.version,
		        rep.nbody, rep.njoint, rep.ncoord, rep.nmus, rep.nwrap, rep.nconstraint, rep.nlig);
		for (i = 0; i < rep.n; i++) fprintf(stderr, PROG ": %s: %s\n", o->osim, rep.line[i]);
	}
	msk_osim_report_clear(&rep);
	if (!rc) {
		/* the paper's Table 7 groups (the default model's groups.tsv)
		 * on a model that has every muscle they name (Arnold's names) */
		snprintf(r->dir, sizeof r->dir, "%s/models/default/groups.tsv", msk_sharedir());
		if (is_file(r->dir) && groups_present(r->m, r->dir)) {
			/* a file msk exported (mkmodel -x) carries them already */
			if (!o->quiet)
				fprintf(stderr, PROG ": %s: Table 7 groups already in the file's ForceSet\n", o->osim);
		} else if (is_file(r->dir)) {
			rc = msk_model_read_groups(r->m, r->dir, 1, &r->err);
			if (rc == 1 && !o->quiet)
				fprintf(stderr, PROG ": %s: Table 7 groups not mapped (the model lacks muscles of %s)\n", o->osim, r->dir);
			else if (!rc && !o->quiet)
				fprintf(stderr, PROG ": %s: Table 7 groups mapped by muscle name (%s)\n", o->osim, r->dir);
			if (rc == 1) rc = 0;
		}
	}
	return rc;
}

/* The operand: a table folder (a path, or NAME under $MSK_SHAREDIR/models/),
 * or else any model msk_model_open takes (.msk, .osim).  An msk error code. */
static int read_operand(struct run *r)
{
	const char *d = r->o.dir;
	if (is_dir(d)) snprintf(r->dir, sizeof r->dir, "%s", d);
	else snprintf(r->dir, sizeof r->dir, "%s/models/%s", msk_sharedir(), d);
	if (is_dir(r->dir) && (strchr(d, '/') == NULL || is_dir(d))) {
		r->from_tables = 1;
		return msk_model_build(r->dir, &r->m, &r->warn, &r->err);
	}
	return msk_model_open(d, &r->m, &r->err);
}

/* The model read, validated and perturbed (-P), its warnings and checks
 * shown.  0, or main's exit status. */
static int load(struct run *r)
{
	struct opts *o = &r->o;
	int i, rc, nerr;
	rc = o->osim ? import_osim(r) : read_operand(r);
	r->what = o->osim ? o->osim : r->from_tables ? r->dir : o->dir;
	/* the element rules every reader applies (the .msk reader and
	 * msk_model_open already did) */
	if (!rc && (o->osim || r->from_tables)) rc = msk_model_validate(r->m, r->what, &r->err);
	if (!rc && o->perturb) {
		msk_model *m = r->m;
		size_t k = strlen(m->source);
		rc = msk_model_perturb(m, &o->pert, &r->warn, &r->err);
		if (!rc && k < sizeof m->source)
			snprintf(m->source + k, sizeof m->source - k, " (perturbed: -P %s:%s:%s -S %llu)",
			         msk_num(o->pert.sd_f0).s, msk_num(o->pert.sd_lopt).s, msk_num(o->pert.sd_lts).s, o->pert.seed);
	}
	if (rc) {
		msk_err_format(&r->err, r->buf, sizeof r->buf);
		fprintf(stderr, PROG ": %s\n", r->buf[0] ? r->buf : msk_strerror(rc));
		if (rc == MSK_ERANGE && o->perturb && strstr(r->buf, "perturbation SDs")) return 2;   /* -P out of range */
		return 1;
	}
	if (!o->quiet)
		for (i = 0; i < r->warn.n; i++) fprintf(stderr, PROG ": warning: %s\n", r->warn.line[i]);
	/* left/right mirror differences are errors in our own tables, warnings
	 * in imported models (Arnold's trunk muscles differ slightly by side) */
	nerr = msk_model_check(r->m, r->from_tables, &r->chk);
	for (i = 0; i < r->chk.n; i++)
		if (!o->quiet || !strncmp(r->chk.line[i], "error", 5)) fprintf(stderr, PROG ": %s: %s\n", r->what, r->chk.line[i]);
	if (nerr) {
		fprintf(stderr, PROG ": %s: %d check%s failed; no model written\n", r->what, nerr, nerr > 1 ? "s" : "");
		return 1;
	}
	return 0;
}

/* -v, -s, -x, and the compiled model (-o or stdout).  0 or 1. */
static int write_out(struct run *r)
{
	const struct opts *o = &r->o;
	const msk_model *m = r->m;
	int i, rc;
	if (o->verbose)
		fprintf(stderr, PROG ": %s: %d bodies, %d joints, %d coordinates, %d muscles, %d ligaments, %d wrap surfaces\n",
		        r->what, m->nbody - 1, m->njoint, m->ncoord, m->nmus, m->nlig, m->nwrap);
	if (o->summary) summary(m);
	if (o->xosim && !o->check_only) {
		msk_msgs xr = { 0 };
		rc = msk_osim_export(m, o->xosim, &xr, &r->err);
		if (!rc && !o->quiet)
			for (i = 0; i < xr.n; i++) fprintf(stderr, PROG ": %s: not in OpenSim: %s\n", o->xosim, xr.line[i]);
		msk_msgs_clear(&xr);
		if (rc) {
			msk_err_format(&r->err, r->buf, sizeof r->buf);
			fprintf(stderr, PROG ": %s\n", r->buf[0] ? r->buf : msk_strerror(rc));
			return 1;
		}
	}
	if (!o->check_only) {
		if (o->out) {
			if (msk_model_save(m, o->out, &r->err)) {
				msk_err_format(&r->err, r->buf, sizeof r->buf);
				fprintf(stderr, PROG ": %s\n", r->buf);
				return 1;
			}
		} else if (!o->summary && !o->xosim) {
			msk_model_write(m, stdout);
		}
	}
	return 0;
}

int main(int argc, char **argv)
{
	static struct run run;
	struct run *r = &run;
	int rc, ret;

	msk_prov_set(argc, argv);
	tool_signals();
	if ((rc = parse(argc, argv, &r->o))) return rc;
	if (!(ret = load(r))) ret = write_out(r);
	if (fflush(stdout) || ferror(stdout) || fclose(stdout)) {
		fprintf(stderr, PROG ": write error: %s\n", strerror(errno));
		ret = 1;
	}
	msk_msgs_clear(&r->warn);
	msk_msgs_clear(&r->chk);
	msk_model_free(r->m);
	return ret;
}
