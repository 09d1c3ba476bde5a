/* SPDX-License-Identifier: BSD-2-Clause */
/* test_surrogate.c -- the fit cache (msk_surr_cached, lib/surrogate.c): a
 * cold start stores, a warm one loads a fit identical to a fresh build (every
 * element, every bit, at random postures); a damaged file (a flipped byte, a
 * truncation, garbage) is rebuilt; another model content gets its own file;
 * a folder that cannot be written still gives a fit; two processes building
 * at once both succeed and leave one valid file.  A coarse grid keeps the
 * builds short (the cache keys on the options too). */
#include "msk.h"
#include "msk_surrogate.h"
#include "tap.h"

#include <dirent.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define DEG (3.14159265358979323846 / 180)

static int count_files(const char *dir, char *last, size_t n)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	int k = 0;
	if (!d) return -1;
	while ((e = readdir(d)))
		if (e->d_name[0] != '.') { k++; snprintf(last, n, "%s/%s", dir, e->d_name); }
	closedir(d);
	return k;
}

/* the two fits give the same bits at 40 random postures (all elements) */
static int same_fit(const msk_model *m, const msk_surr *a, const msk_surr *b)
{
	int ne = m->nmus + m->nlig, t, c, same = 1;
	double *q = malloc(sizeof(double) * (size_t)m->ncoord);
	double *v1 = calloc((size_t)ne * (2 + 2 * MSK_SURR_MAXD), sizeof(double));
	double *v2 = calloc((size_t)ne * (2 + 2 * MSK_SURR_MAXD), sizeof(double));
	srand(7);
	for (t = 0; t < 40 && same; t++) {
		size_t nm = (size_t)m->nmus, nl = (size_t)m->nlig;
		msk_model_default_q(m, q);
		for (c = 0; c < m->ncoord; c++)
			if (!m->coord[c].locked && m->coord[c].indep < 0)
				q[c] = m->coord[c].lo + (m->coord[c].hi - m->coord[c].lo) * rand() / (double)RAND_MAX;
		msk_surr_eval_all(a, q, v1, v1 + nm, v1 + nm * (1 + MSK_SURR_MAXD), v1 + nm * (1 + MSK_SURR_MAXD) + nl);
		msk_surr_eval_all(b, q, v2, v2 + nm, v2 + nm * (1 + MSK_SURR_MAXD), v2 + nm * (1 + MSK_SURR_MAXD) + nl);
		same = !memcmp(v1, v2, sizeof(double) * (size_t)ne * (1 + MSK_SURR_MAXD));
	}
	free(q); free(v1); free(v2);
	return same;
}

static int damage(const char *file, int how)
{
	FILE *fp = fopen(file, "r+b");
	struct stat st;
	int r = 0;
	if (!fp || stat(file, &st)) { if (fp) fclose(fp); return -1; }
	if (how == 0) {                       /* flip one byte in the middle */
		int c;
		fseek(fp, st.st_size / 2, SEEK_SET);
		c = fgetc(fp);
		fseek(fp, st.st_size / 2, SEEK_SET);
		fputc(c ^ 0x10, fp);
	} else if (how == 1) r = ftruncate(fileno(fp), st.st_size - 100);   /* truncated */
	else { rewind(fp); fputs("not a cache file\n", fp); r = ftruncate(fileno(fp), 17); }
	fclose(fp);
	return r;
}

int main(void)
{
	msk_model *m = NULL;
	msk_err err;
	msk_surr_opts o;
	msk_surr *fresh = NULL, *s = NULL;
	char dir[] = "/tmp/msk-surr-test.XXXXXX", file[1200], file2[1200], bad[1300];
	int st = -1, k, rc;
	static const char *const dmg[] = { "a flipped byte", "a truncated file", "garbage" };

	memset(&err, 0, sizeof err);
	if (msk_model_open("default", &m, &err)) { printf("Bail out! %s\n", err.msg); return 1; }
	if (!mkdtemp(dir)) { printf("Bail out! mkdtemp\n"); return 1; }
	msk_surr_opts_default(&o);
	o.h12 = 10 * DEG; o.h3 = 20 * DEG; o.h4 = 40 * DEG;       /* coarse: quick builds */
	ok(msk_surr_new(m, &o, &fresh, &err) == 0, "fresh build (%ld nodes)", fresh ? msk_surr_nodes(fresh) : 0L);

	rc = msk_surr_cached(m, &o, dir, &s, &st, &err);
	ok(rc == 0 && s && st == MSK_SURR_STORED, "cold: built and stored (status %d)", st);
	ok(count_files(dir, file, sizeof file) == 1, "one cache file: %s", file);
	ok(s && same_fit(m, s, fresh), "the stored build = a fresh build");
	msk_surr_free(s); s = NULL;
	rc = msk_surr_cached(m, &o, dir, &s, &st, &err);
	ok(rc == 0 && s && st == MSK_SURR_LOADED, "warm: loaded (status %d)", st);
	ok(s && same_fit(m, s, fresh), "the loaded fit = a fresh build, bit for bit");
	ok(s && msk_surr_nodes(s) == msk_surr_nodes(fresh), "node count kept");
	msk_surr_free(s); s = NULL;

	for (k = 0; k < 3; k++) {
		ok(damage(file, k) == 0, "damage the file: %s", dmg[k]);
		rc = msk_surr_cached(m, &o, dir, &s, &st, &err);
		ok(rc == 0 && s && st == MSK_SURR_REBUILT, "%s: rebuilt (status %d)", dmg[k], st);
		ok(s && same_fit(m, s, fresh), "%s: the rebuilt fit = a fresh build", dmg[k]);
		msk_surr_free(s); s = NULL;
		rc = msk_surr_cached(m, &o, dir, &s, &st, &err);
		ok(rc == 0 && st == MSK_SURR_LOADED, "%s: the rewritten file loads", dmg[k]);
		msk_surr_free(s); s = NULL;
	}

	/* another model content (a path point moved 1 mm): its own file, another fit */
	{
		msk_surr *s2 = NULL;
		m->pt[m->mus[msk_model_muscle(m, "bflh_r")].p0].loc[0] += 0.001;
		rc = msk_surr_cached(m, &o, dir, &s2, &st, &err);
		ok(rc == 0 && st == MSK_SURR_STORED, "a changed model is a miss (status %d)", st);
		ok(count_files(dir, file2, sizeof file2) == 2, "two cache files");
		ok(s2 && !same_fit(m, s2, fresh), "the changed model's fit differs from the old one");
		msk_surr_free(s2);
		m->pt[m->mus[msk_model_muscle(m, "bflh_r")].p0].loc[0] -= 0.001;
		rc = msk_surr_cached(m, &o, dir, &s, &st, &err);
		ok(rc == 0 && st == MSK_SURR_LOADED && same_fit(m, s, fresh), "the original model loads its own file again");
		msk_surr_free(s); s = NULL;
	}

	/* a cache folder that cannot be made: still a fit, status BUILT */
	snprintf(bad, sizeof bad, "%s/sub", file);
	rc = msk_surr_cached(m, &o, bad, &s, &st, &err);
	ok(rc == 0 && s && st == MSK_SURR_BUILT && same_fit(m, s, fresh), "unusable folder: built, not stored (status %d)", st);
	msk_surr_free(s); s = NULL;

	/* two processes building at once into an empty folder */
	{
		char d2[1100];
		pid_t p[2];
		int i, okc = 1, status;
		snprintf(d2, sizeof d2, "%s/par", dir);
		for (i = 0; i < 2; i++) {
			if ((p[i] = fork()) == 0) {
				msk_surr *c = NULL;
				int cs;
				_exit(msk_surr_cached(m, &o, d2, &c, &cs, NULL) == 0 && c && (cs == MSK_SURR_STORED || cs == MSK_SURR_LOADED) ? 0 : 1);
			}
		}
		for (i = 0; i < 2; i++) okc &= p[i] > 0 && waitpid(p[i], &status, 0) == p[i] && WIFEXITED(status) && WEXITSTATUS(status) == 0;
		ok(okc, "two processes building at once both succeed");
		ok(count_files(d2, file2, sizeof file2) == 1, "one file left (no temporary)");
		rc = msk_surr_cached(m, &o, d2, &s, &st, &err);
		ok(rc == 0 && st == MSK_SURR_LOADED && same_fit(m, s, fresh), "it loads and equals a fresh build");
		msk_surr_free(s); s = NULL;
		unlink(file2);
		rmdir(d2);
	}
	count_files(dir, file, sizeof file);
	{
		char f[1200];
		while (count_files(dir, f, sizeof f) > 0) unlink(f);
		rmdir(dir);
	}
	msk_surr_free(fresh);
	msk_model_free(m);
	return tap_done();
}
