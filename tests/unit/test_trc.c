/* SPDX-License-Identifier: BSD-2-Clause */
/* test_trc.c -- .trc marker files (lib/table.c): header, units, gaps, errors;
 * and markers of OpenSim <MarkerSet> files (lib/osim.c). */
#include "msk.h"
#include "tap.h"

#include <stdlib.h>

static const char *HDR =
	"PathFileType\t4\t(X/Y/Z)\twalk.trc\n"
	"DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
	"100.00\t100.00\t3\t2\t%s\t100.00\t1\t3\n"
	"Frame#\tTime\tR.ASIS\t\t\tR.Heel\t\t\n"
	"\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
	"\n";

static int rd(const char *units, const char *body, msk_trc **t, msk_err *err)
{
	char buf[4096];
	FILE *fp;
	int rc, n = snprintf(buf, sizeof buf, HDR, units);
	snprintf(buf + n, sizeof buf - (size_t)n, "%s", body);
	fp = fmemopen(buf, strlen(buf), "r");
	if (!fp) return MSK_EIO;
	rc = msk_trc_read_fp(fp, "walk.trc", t, err);
	fclose(fp);
	return rc;
}

static double X(const msk_trc *t, long f, int k, int i) { return t->xyz[((size_t)f * (size_t)t->nmark + (size_t)k) * 3 + (size_t)i]; }

static void bad(const char *units, const char *body, long line, int col, const char *what)
{
	msk_trc *t = NULL;
	msk_err err;
	int rc;
	memset(&err, 0, sizeof err);
	rc = rd(units, body, &t, &err);
	ok(rc == MSK_EPARSE && t == NULL && err.line == line && (col < 0 || err.col == col) && strstr(err.msg, what),
	   "error: %s (walk.trc:%ld:%d: %s)", what, err.line, err.col, err.msg);
	msk_trc_free(t);
}

int main(void)
{
	msk_trc *t = NULL;
	msk_err err;
	int rc;

	rc = rd("mm", "1\t0.00\t10\t20\t30\t1000\t-2000\t3.5\t\n"
	              "2\t0.01\t11\t21\t31\t\t\t\t\n"
	              "3\t0.02\t12\t22\t\n", &t, &err);
	ok(rc == 0 && t, "reads a 3-frame, 2-marker file in mm (%s)", rc ? err.msg : "");
	if (t) {
		ok(t->nmark == 2 && !strcmp(t->name[0], "R.ASIS") && !strcmp(t->name[1], "R.Heel"), "marker names");
		ok(t->nframe == 3 && t->nframe_hdr == 3 && t->frame[2] == 3, "3 frames, Frame# kept");
		near(t->rate, 100, 0, "DataRate");
		near(t->time[1], 0.01, 0, "time of frame 2");
		near(X(t, 0, 0, 0), 0.010, 1e-15, "10 mm -> 0.010 m");
		near(X(t, 0, 1, 1), -2.0, 1e-15, "-2000 mm -> -2 m");
		near(X(t, 0, 1, 2), 0.0035, 1e-15, "3.5 mm");
		ok(isnan(X(t, 1, 1, 0)) && isnan(X(t, 1, 1, 2)), "empty fields: a gap (NaN)");
		ok(isnan(X(t, 2, 0, 0)) && isnan(X(t, 2, 0, 2)) && isnan(X(t, 2, 1, 1)),
		   "a frame line that ends early: its missing markers are gaps, a half-given marker too");
		ok(t->line[0] == 7 && t->line[2] == 9, "source line of each frame");
		ok(msk_trc_marker(t, "R.Heel") == 1 && msk_trc_marker(t, "L.Heel") == -1, "marker look-up");
	}
	msk_trc_free(t); t = NULL;
	rc = rd("m", "1\t0\t0.5\t1\t1.5\tNaN\tnan\tNaN\n", &t, &err);
	ok(rc == 0 && t && X(t, 0, 0, 2) == 1.5 && isnan(X(t, 0, 1, 0)), "Units m kept as metres; NaN fields are gaps");
	msk_trc_free(t); t = NULL;
	rc = rd("cm", "1\t0\t1\t2\t3\t4\t5\t6\n", &t, &err);
	ok(rc == 0 && t && fabs(X(t, 0, 1, 2) - 0.06) < 1e-15, "Units cm");
	msk_trc_free(t); t = NULL;

	{
		/* a libFuzzer finding: NumFrames beyond a long was converted anyway */
		static const char big[] = "PathFileType\t4\t(X/Y/Z)\twalk.trc\n"
			"DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t5.5e119\t2\tmm\n";
		FILE *fp = fmemopen((void *)big, strlen(big), "r");
		memset(&err, 0, sizeof err);
		rc = fp ? msk_trc_read_fp(fp, "walk.trc", &t, &err) : MSK_EIO;
		ok(rc == MSK_EPARSE && !t && err.line == 3 && err.col == 3 && strstr(err.msg, "NumFrames: bad count"),
		   "NumFrames 5.5e119 refused (walk.trc:%ld:%d: %s)", err.line, err.col, err.msg);
		if (fp) fclose(fp);
		msk_trc_free(t); t = NULL;
	}
	bad("inch", "1\t0\t1\t2\t3\t4\t5\t6\n", 3, 5, "Units 'inch': unknown");
	bad("mm", "1\t0\t1\t2\tx3\t4\t5\t6\n", 7, 5, "marker R.ASIS Z: bad number 'x3'");
	bad("mm", "1\t0\t1\t2\t3\t4\t5\t6\n2\t0\t1\t2\t3\t4\t5\t6\n", 8, 2, "does not increase");
	bad("mm", "1\tNaN\t1\t2\t3\t4\t5\t6\n", 7, 2, "bad time");
	bad("mm", "1\t0\t1\t2\t3\t4\t5\t6\t7\n", 7, 9, "more than Frame#, Time and 3 x 2 markers");
	bad("mm", "", 6, 0, "no frames");
	bad("mm", "1\t0\t1\tinf\t3\t4\t5\t6\n", 7, 4, "bad number 'inf'");
	{
		const char *txt = "PathFileType\t4\n" "DataRate\tNumMarkers\tUnits\n" "60\t3\tmm\n" "Frame#\tTime\tA\t\t\tB\t\t\n";
		FILE *fp = fmemopen((void *)txt, strlen(txt), "r");
		rc = msk_trc_read_fp(fp, "x.trc", &t, &err);
		fclose(fp);
		ok(rc == MSK_EPARSE && err.line == 4 && strstr(err.msg, "2 marker names, NumMarkers says 3"), "NumMarkers and names disagree (%s)", err.msg);
		txt = "# time[s]\n0\n";
		fp = fmemopen((void *)txt, strlen(txt), "r");
		rc = msk_trc_read_fp(fp, "x.trc", &t, &err);
		fclose(fp);
		ok(rc == MSK_EPARSE && err.line == 1 && strstr(err.msg, "not a .trc file"), "a TSV is not a .trc (%s)", err.msg);
	}

	/* an OpenSim <MarkerSet> file onto the default model */
	{
		char path[1024];
		msk_model *m = NULL;
		msk_osim_report rep;
		FILE *fp;
		int k, n0;
		snprintf(path, sizeof path, "%s/models/default", msk_sharedir());
		if (msk_model_build(path, &m, NULL, &err)) { ok(0, "build default: %s", err.msg); return tap_done(); }
		n0 = m->nmark;
		ok(n0 == 39, "default model has 39 markers (%d)", n0);
		fp = fopen("ms.xml", "w");
		fputs("<?xml version=\"1.0\"?>\n<OpenSimDocument Version=\"30000\">\n<MarkerSet>\n<objects>\n"
		      "<Marker name=\"R.Heel\"><body>calcn_r</body><location>-0.02 0.01 0.005</location><fixed>true</fixed></Marker>\n"
		      "<Marker name=\"RTHI\"><socket_parent_frame>/bodyset/femur_r</socket_parent_frame><location>0 -0.2 0.08</location></Marker>\n"
		      "<Marker name=\"RELB\"><body>humerus_r</body><location>0 -0.3 0</location></Marker>\n"
		      "</objects>\n</MarkerSet>\n</OpenSimDocument>\n", fp);
		fclose(fp);
		rc = msk_osim_markers("ms.xml", m, &rep, &err);
		ok(rc == 0, "MarkerSet file read (%s)", rc ? err.msg : "");
		k = msk_model_marker(m, "R.Heel");
		ok(k >= 0 && m->mark[k].fixed && fabs(m->mark[k].loc[0] + 0.02) < 1e-15 && m->nmark == n0 + 1,
		   "R.Heel replaced (fixed, new place), RTHI added");
		k = msk_model_marker(m, "RTHI");
		ok(k >= 0 && m->mark[k].body == msk_model_body(m, "femur_r"), "RTHI on /bodyset/femur_r");
		ok(msk_model_marker(m, "RELB") < 0 && rep.n >= 1 && strstr(rep.line[0], "line 7") && strstr(rep.line[0], "humerus_r"),
		   "a marker on a body the model lacks is left out and reported (%s)", rep.n ? rep.line[0] : "");
		msk_osim_report_clear(&rep);
		fp = fopen("ms.xml", "w");
		fputs("<MarkerSet><objects>\n<Marker name=\"X\"><body>tibia_r</body><location>0 0.1</location></Marker>\n</objects></MarkerSet>\n", fp);
		fclose(fp);
		rc = msk_osim_markers("ms.xml", m, NULL, &err);
		ok(rc == MSK_EPARSE && err.line == 2, "a short location: ms.xml:2 (%s)", err.msg);
		remove("ms.xml");
		msk_model_free(m);
	}
	return tap_done();
}
