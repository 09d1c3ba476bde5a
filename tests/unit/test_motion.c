/* SPDX-License-Identifier: BSD-2-Clause */
/* test_motion.c -- the one reading of kinematics column names (lib/motion.c):
 * OpenSim 4 state paths beside msk's plain columns, fibre lengths, the
 * model-less msk_motion_find of gaitfit, and the refusals with their place. */
#include "../../lib/msk.h"
#include "tap.h"

#include <stdlib.h>
#include <unistd.h>

#define DEG (3.14159265358979323846 / 180)

static const char *path_of(const char *name)
{
	static char p[256];
	snprintf(p, sizeof p, "/tmp/test_motion_%ld_%s", (long)getpid(), name);
	return p;
}

static msk_tab *tab(const char *name, const char *text)
{
	msk_tab *t = NULL;
	msk_err e;
	FILE *fp = fopen(path_of(name), "w");
	if (!fp) return NULL;
	fputs(text, fp);
	fclose(fp);
	if (msk_tab_read(path_of(name), &t, &e)) t = NULL;
	unlink(path_of(name));
	return t;
}

#define STO "s\nversion=1\nnRows=1\nnColumns=3\ninDegrees=no\nendheader\n"

int main(void)
{
	msk_model *m = NULL;
	msk_motion *mo = NULL;
	msk_msgs w = { 0, 0, NULL };
	msk_err e;
	msk_tab *t;
	int hf, soleus, col, rc;
	double f, q[256], a[256], lm[256];

	if (msk_model_open("default", &m, &e)) { ok(0, "default model: %s", e.msg); return tap_done(); }
	hf = msk_model_coord(m, "hip_flexion_r");
	soleus = msk_model_muscle(m, "soleus_r");
	ok(hf >= 0 && soleus >= 0 && m->ncoord < 256 && m->nmus < 256, "default model: hip_flexion_r, soleus_r");

	/* fibre lengths: OpenSim 4's normalised (times lopt) and msk's own in cm */
	t = tab("n.sto", STO "time\t/forceset/soleus_r/normalized_fiber_length\t/forceset/soleus_r/normalized_tendon_force\n0\t1.25\t0.3\n");
	rc = t ? msk_motion_from_tab(t, m, 0, &mo, &w, &e) : -1;
	ok(rc == 0 && mo->lm, "normalized_fiber_length maps (%s)", rc ? e.msg : "ok");
	if (!rc) near(mo->lm[soleus], 1.25 * m->mus[soleus].lopt, 1e-15, "normalized_fiber_length x lopt (m)");
	ok(!rc && w.n == 1 && strstr(w.line[0], "normalized_tendon_force"), "another muscle state is listed as not used: %s", w.n ? w.line[0] : "(none)");
	msk_motion_free(mo); mo = NULL; msk_msgs_clear(&w); msk_tab_free(t);
	t = tab("c.tsv", "# time[s]\tsoleus_r.fibre_length[cm]\tsoleus_r.activation\thip_flexion_r[deg]\n0\t4.5\t0.3\t20\n");
	rc = t ? msk_motion_from_tab(t, m, 0, &mo, &w, &e) : -1;
	ok(rc == 0, "simulate's own columns map (%s)", rc ? e.msg : "ok");
	if (!rc) {
		for (col = 0; col < m->nmus; col++) a[col] = lm[col] = -1;
		msk_model_default_q(m, q);
		msk_motion_state(mo, m, 0, q, NULL, a, lm);
		near(lm[soleus], 0.045, 1e-15, "<muscle>.fibre_length[cm] in m");
		near(a[soleus], 0.3, 1e-15, "msk_motion_state: the activation given");
		ok(a[0] == -1 || soleus == 0, "msk_motion_state: a muscle without a column is left as it was");
		near(q[hf], 20 * DEG, 1e-15, "msk_motion_state: the coordinate in rad");
	}
	msk_motion_free(mo); mo = NULL; msk_msgs_clear(&w); msk_tab_free(t);

	/* the same coordinate twice: plain and as a state path */
	t = tab("d.sto", STO "time\thip_flexion_r\t/jointset/hip_r/hip_flexion_r/value\n0\t0.1\t0.1\n");
	rc = t ? msk_motion_from_tab(t, m, 0, &mo, NULL, &e) : 0;
	ok(rc < 0 && e.line == 7 && e.col == 3 && strstr(e.msg, "given twice"), "plain and path of one coordinate: %s:%ld:%d: %s", e.file, e.line, e.col, e.msg);
	rc = t ? msk_motion_find(t, "hip_flexion_r", MSK_COORD_ROT, 0, &col, &f, &e) : 0;
	ok(rc < 0 && e.col == 3 && strstr(e.msg, "given twice"), "msk_motion_find: the same (%s)", e.msg);
	msk_tab_free(t);

	/* msk_motion_find without a model: the state path, radians */
	t = tab("f.sto", STO "time\t/jointset/hip_r/hip_flexion_r/value\t/jointset/hip_r/hip_flexion_r/speed\n0\t0.1\t1\n");
	rc = t ? msk_motion_find(t, "hip_flexion_r", MSK_COORD_ROT, 0, &col, &f, &e) : -1;
	ok(rc == 0 && col == 1 && f == 1, "msk_motion_find: the value path, inDegrees=no: factor 1 (%s)", rc ? e.msg : "ok");
	rc = t ? msk_motion_find(t, "knee_angle_r", MSK_COORD_ROT, 0, &col, &f, &e) : 0;
	ok(rc == MSK_ENOTFOUND && strstr(e.msg, "missing column 'knee_angle_r'"), "msk_motion_find: missing: %s", e.msg);
	msk_tab_free(t);
	/* a TSV without units: degrees for gaitfit (MSK_MOTION_DEG), an error otherwise */
	t = tab("u.tsv", "# time\thip_flexion_r\n0\t10\n");
	rc = t ? msk_motion_find(t, "hip_flexion_r", MSK_COORD_ROT, MSK_MOTION_DEG, &col, &f, &e) : -1;
	ok(rc == 0 && fabs(f - DEG) < 1e-18, "MSK_MOTION_DEG: a unitless TSV angle in degrees");
	rc = t ? msk_motion_find(t, "hip_flexion_r", MSK_COORD_ROT, 0, &col, &f, &e) : 0;
	ok(rc < 0 && strstr(e.msg, "no unit"), "without the flag: %s", e.msg);
	msk_tab_free(t);
	/* a speed in deg/s beside inDegrees=no */
	t = tab("x.sto", STO "time\thip_flexion_r\thip_flexion_r.speed[deg/s]\n0\t0.1\t10\n");
	rc = t ? msk_motion_from_tab(t, m, 0, &mo, NULL, &e) : 0;
	ok(rc < 0 && e.line == 7 && e.col == 3 && strstr(e.msg, "inDegrees=no"), "a speed in deg/s with inDegrees=no: %s:%ld:%d: %s", e.file, e.line, e.col, e.msg);
	msk_tab_free(t);

	msk_model_free(m);
	return tap_done();
}
