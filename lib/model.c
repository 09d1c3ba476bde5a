/* SPDX-License-Identifier: BSD-2-Clause */
/* model.c -- the in-memory model: creation, growth, look-up, couplers. */
#define _GNU_SOURCE
#include "msk.h"

#include <dlfcn.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef MSK_DEFAULT_SHAREDIR
#define MSK_DEFAULT_SHAREDIR "/usr/local/share/msk"
#endif

static int grow(void **arr, int *cap, int n, size_t size)
{
	if (n < *cap) return 0;
	{
		int nc = *cap ? *cap * 2 : 16;
		void *p = realloc(*arr, (size_t)nc * size);
		if (!p) return MSK_ENOMEM;
		memset((char *)p + (size_t)*cap * size, 0, (size_t)(nc - *cap) * size);
		*arr = p;
		*cap = nc;
	}
	return 0;
}

#define GROW(m, field, count, cap) grow((void **)&(m)->field, &(m)->cap, (m)->count, sizeof *(m)->field)

msk_model *msk_model_new(void)
{
	msk_model *m = calloc(1, sizeof *m);
	msk_body g;
	if (!m) return NULL;
	snprintf(m->name, sizeof m->name, "unnamed");
	m->gravity[1] = -9.80665;
	memset(&g, 0, sizeof g);
	snprintf(g.name, sizeof g.name, "ground");
	g.joint = -1;
	if (msk_model_add_body(m, &g) < 0) { free(m); return NULL; }
	return m;
}

void msk_model_free(msk_model *m)
{
	int i, k;
	if (!m) return;
	for (i = 0; i < m->njoint; i++)
		for (k = 0; k < 6; k++) msk_fn_clear(&m->joint[i].ax[k].fn);
	for (i = 0; i < m->ncoord; i++) msk_fn_clear(&m->coord[i].couple);
	for (i = 0; i < m->npt; i++)
		for (k = 0; k < 3; k++) msk_fn_clear(&m->pt[i].mfn[k]);
	for (i = 0; i < m->ngroup; i++) free(m->group[i].mus);
	free(m->body); free(m->joint); free(m->coord); free(m->mus); free(m->lig);
	free(m->wrap); free(m->pt); free(m->pw); free(m->group);
	free(m->sphere);
	free(m->mark);
	free(m);
}

int msk_model_add_body(msk_model *m, const msk_body *b)
{
	if (GROW(m, body, nbody, cap_body)) return MSK_ENOMEM;
	m->body[m->nbody] = *b;
	return m->nbody++;
}

int msk_model_add_joint(msk_model *m, const msk_joint *j)
{
	msk_joint *d;
	int k;
	if (GROW(m, joint, njoint, cap_joint)) return MSK_ENOMEM;
	d = &m->joint[m->njoint];
	*d = *j;
	for (k = 0; k < 6; k++) {
		memset(&d->ax[k].fn, 0, sizeof d->ax[k].fn);
		if (msk_fn_copy(&d->ax[k].fn, &j->ax[k].fn)) {
			while (k-- > 0) msk_fn_clear(&d->ax[k].fn);
			return MSK_ENOMEM;
		}
	}
	if (j->child > 0 && j->child < m->nbody) m->body[j->child].joint = m->njoint;
	return m->njoint++;
}

int msk_model_add_coord(msk_model *m, const msk_coord *c)
{
	msk_coord *d;
	if (GROW(m, coord, ncoord, cap_coord)) return MSK_ENOMEM;
	d = &m->coord[m->ncoord];
	*d = *c;
	memset(&d->couple, 0, sizeof d->couple);
	if (msk_fn_copy(&d->couple, &c->couple)) return MSK_ENOMEM;
	return m->ncoord++;
}

int msk_model_add_marker(msk_model *m, const msk_marker *k)
{
	if (GROW(m, mark, nmark, cap_mark)) return MSK_ENOMEM;
	m->mark[m->nmark] = *k;
	return m->nmark++;
}

int msk_model_marker(const msk_model *m, const char *name)
{
	int i;
	for (i = 0; i < m->nmark; i++)
		if (!strcmp(m->mark[i].name, name)) return i;
	return -1;
}

int msk_marker_mirror(const char *name, char *out, size_t n)
{
	if ((name[0] == 'R') && (name[1] == '.' || name[1] == '_') && name[2]) {
		snprintf(out, n, "L%s", name + 1);
		return 1;
	}
	return msk_side_mirror(name, out, n);
}

int msk_model_add_wrap(msk_model *m, const msk_wrap *w)
{
	if (GROW(m, wrap, nwrap, cap_wrap)) return MSK_ENOMEM;
	m->wrap[m->nwrap] = *w;
	return m->nwrap++;
}

int msk_model_add_point(msk_model *m, const msk_ppoint *p)
{
	msk_ppoint *d;
	int k;
	if (GROW(m, pt, npt, cap_pt)) return MSK_ENOMEM;
	d = &m->pt[m->npt];
	*d = *p;
	for (k = 0; k < 3; k++) {
		memset(&d->mfn[k], 0, sizeof d->mfn[k]);
		if (msk_fn_copy(&d->mfn[k], &p->mfn[k])) {
			while (k-- > 0) msk_fn_clear(&d->mfn[k]);
			return MSK_ENOMEM;
		}
	}
	return m->npt++;
}

int msk_model_add_pathwrap(msk_model *m, const msk_pathwrap *pw)
{
	if (GROW(m, pw, npw, cap_pw)) return MSK_ENOMEM;
	m->pw[m->npw] = *pw;
	return m->npw++;
}

int msk_model_add_muscle(msk_model *m, const msk_muscle *mu)
{
	if (GROW(m, mus, nmus, cap_mus)) return MSK_ENOMEM;
	m->mus[m->nmus] = *mu;
	return m->nmus++;
}

int msk_model_add_ligament(msk_model *m, const msk_ligament *l)
{
	if (GROW(m, lig, nlig, cap_lig)) return MSK_ENOMEM;
	m->lig[m->nlig] = *l;
	return m->nlig++;
}

int msk_model_add_group(msk_model *m, const char *name, int n, const int *mus)
{
	msk_group *g;
	if (GROW(m, group, ngroup, cap_group)) return MSK_ENOMEM;
	g = &m->group[m->ngroup];
	memset(g, 0, sizeof *g);
	snprintf(g->name, sizeof g->name, "%s", name);
	g->n = n;
	g->mus = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
	if (!g->mus) return MSK_ENOMEM;
	if (n > 0) memcpy(g->mus, mus, sizeof(int) * (size_t)n);
	return m->ngroup++;
}

int msk_model_add_sphere(msk_model *m, const msk_csphere *sp)
{
	if (GROW(m, sphere, nsphere, cap_sphere)) return MSK_ENOMEM;
	m->sphere[m->nsphere] = *sp;
	return m->nsphere++;
}

#define FIND(arr, count) do { int i_; if (!name) return -1; \
	for (i_ = 0; i_ < m->count; i_++) if (!strcmp(m->arr[i_].name, name)) return i_; \
	return -1; } while (0)
int msk_model_body(const msk_model *m, const char *name) { FIND(body, nbody); }
int msk_model_joint(const msk_model *m, const char *name) { FIND(joint, njoint); }
int msk_model_coord(const msk_model *m, const char *name) { FIND(coord, ncoord); }
int msk_model_muscle(const msk_model *m, const char *name) { FIND(mus, nmus); }
int msk_model_ligament(const msk_model *m, const char *name) { FIND(lig, nlig); }
int msk_model_wrapobj(const msk_model *m, const char *name) { FIND(wrap, nwrap); }
int msk_model_group(const msk_model *m, const char *name) { FIND(group, ngroup); }

void msk_muscle_defaults(msk_muscle *mu)
{
	mu->vmax = 10;          /* lopt/s, Thelen 2003; Arnold 2010 files use 10 */
	mu->tau_act = 0.010;    /* s, Thelen 2003 */
	mu->tau_deact = 0.040;  /* s, Thelen 2003 */
	mu->amin = 0.01;
	mu->damping = 0.1;      /* normalised parallel damping (Millard 2013 uses 0.1) */
	mu->slow_frac = 0.5;
	mu->recruit = MSK_RECRUIT_NATURAL;
	mu->u_rec = 0.8;        /* Virtual Muscle: all units recruited at 80 % excitation */
}

void msk_model_default_q(const msk_model *m, double *q)
{
	int i;
	for (i = 0; i < m->ncoord; i++) q[i] = m->coord[i].def;
	msk_model_couple(m, q);
}

void msk_model_couple(const msk_model *m, double *q)
{
	int i;
	for (i = 0; i < m->ncoord; i++) {
		const msk_coord *c = &m->coord[i];
		if (c->indep >= 0) q[i] = msk_fn_eval(&c->couple, q[c->indep], NULL, NULL);
	}
}

double msk_model_total_mass(const msk_model *m)
{
	double s = 0;
	int i;
	for (i = 0; i < m->nbody; i++) s += m->body[i].mass;
	return s;
}

/* The folder of the object (program or shared library) that holds this
 * code: dladdr on one of its functions, /proc/self/exe as a fall-back. */
static int code_dir(char *dir, size_t n)
{
	Dl_info di;
	char *slash;
	size_t k;
	if (dladdr((void *)msk_sharedir, &di) && di.dli_fname && strchr(di.dli_fname, '/')) {
		char *rp = realpath(di.dli_fname, NULL);
		if (rp) {
			k = (size_t)snprintf(dir, n, "%s", rp);
			free(rp);
		} else k = (size_t)snprintf(dir, n, "%s", di.dli_fname);
	} else {
		ssize_t r = readlink("/proc/self/exe", dir, n - 1);
		if (r <= 0) return -1;
		dir[r] = 0;
		k = (size_t)r;
	}
	if (k >= n || !(slash = strrchr(dir, '/'))) return -1;
	*slash = 0;
	return 0;
}

static int is_sharedir(const char *d)
{
	char p[1200];
	struct stat st;
	snprintf(p, sizeof p, "%s/models", d);
	return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

/* $MSK_SHAREDIR; else, from the folder of the code (the program, or
 * libmsk.so when the library is shared): PREFIX/share/msk for PREFIX/bin or
 * PREFIX/lib (an installed tree, wherever it was moved), or share/ of a
 * source tree for its build/bin, build/tests or build/bench; else the folder
 * fixed at build time. */
const char *msk_sharedir(void)
{
	static char rel[1100];
	static int done;
	const char *s = getenv("MSK_SHAREDIR");
	if (s && *s) return s;
	if (!done) {
		char dir[1000], *slash;
		done = 1;
		if (code_dir(dir, sizeof dir) == 0 && (slash = strrchr(dir, '/'))) {
			*slash = 0;                                          /* PREFIX or build */
			snprintf(rel, sizeof rel, "%s/share/msk", dir);
			if (!is_sharedir(rel)) {
				if ((slash = strrchr(dir, '/'))) *slash = 0;     /* the source tree */
				snprintf(rel, sizeof rel, "%s/share", slash ? dir : ".");
				if (!slash || !is_sharedir(rel)) rel[0] = 0;
			}
		}
	}
	return rel[0] ? rel : MSK_DEFAULT_SHAREDIR;
}

int msk_model_resolve(const char *arg, char *path, size_t n)
{
	int k;
	if (!arg || !*arg) return MSK_EINVAL;
	if (strchr(arg, '/')) k = snprintf(path, n, "%s", arg);
	else {
		size_t l = strlen(arg);
		if (l > 4 && !strcmp(arg + l - 4, ".msk"))
			k = snprintf(path, n, "%s/models/%s", msk_sharedir(), arg);
		else
			k = snprintf(path, n, "%s/models/%s.msk", msk_sharedir(), arg);
	}
	return (k < 0 || (size_t)k >= n) ? MSK_ERANGE : 0;
}
