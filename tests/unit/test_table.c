/* SPDX-License-Identifier: BSD-2-Clause */
/* test_table.c -- lib/table.c: TSV and .mot/.sto reading and writing,
 * streaming reader, write errors, atomic files.  Runs in a temp dir. */
#include "msk.h"
#include "tap.h"

#include <dirent.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

static void put(const char *path, const char *text)
{
	FILE *fp = fopen(path, "w");
	if (!fp) { perror(path); exit(1); }
	fputs(text, fp);
	fclose(fp);
}

static int exists(const char *path) { return access(path, F_OK) == 0; }

/* any file in . whose name starts with prefix */
static int any_with_prefix(const char *prefix)
{
	DIR *d = opendir(".");
	struct dirent *e;
	int n = 0;
	if (!d) return -1;
	while ((e = readdir(d)))
		if (strncmp(e->d_name, prefix, strlen(prefix)) == 0) n++;
	closedir(d);
	return n;
}

static char *slurp(const char *path)
{
	FILE *fp = fopen(path, "r");
	char *b;
	long n;
	if (!fp) return NULL;
	fseek(fp, 0, SEEK_END);
	n = ftell(fp);
	rewind(fp);
	b = calloc(1, (size_t)n + 1);
	if (b && fread(b, 1, (size_t)n, fp) != (size_t)n) { free(b); b = NULL; }
	fclose(fp);
	return b;
}

static int read_str(const char *text, const char *name, msk_tab **t, msk_err *err)
{
	put(name, text);
	return msk_tab_read(name, t, err);
}

static int same10(double a, double b)
{
	char x[48], y[48];
	msk_fmt_num(x, sizeof x, a);
	msk_fmt_num(y, sizeof y, b);
	return strcmp(x, y) == 0;
}

static void alarm_fail(int sig)
{
	(void)sig;
	static const char m[] = "not ok - streaming reader blocked (read ahead)\n";
	if (write(1, m, sizeof m - 1) < 0) _exit(2);
	_exit(1);
}

static void test_header_units_lookup(void)
{
	msk_tab *t;
	msk_err err = {0};
	int rc, c;
	double v;
	rc = read_str("## made by hand\n\n## second\n# time[s]\tbflh_r.force[N]\tknee_angle_r[deg]\tname\n"
	              "0\t12.5\t-3\tbflh_r\n\n0.01\t13\t-2.5\t semimem_r \n",
	              "units.tsv", &t, &err);
	ok(rc == 0, "header with units: read (%s)", err.msg);
	if (rc) return;
	ok(t->format == MSK_FMT_TSV && t->in_degrees == -1, "format TSV, in_degrees -1");
	ok(t->ncol == 4 && t->nrow == 2, "4 columns, 2 rows (got %d, %ld)", t->ncol, t->nrow);
	ok(!strcmp(t->name[0], "time") && !strcmp(t->unit[0], "s"), "time[s] -> time, s");
	ok(!strcmp(t->name[1], "bflh_r.force") && !strcmp(t->unit[1], "N"), "bflh_r.force[N]");
	ok(!strcmp(t->name[3], "name") && !strcmp(t->unit[3], ""), "no unit -> \"\"");
	ok(msk_tab_col(t, "knee_angle_r") == 2, "lookup without unit");
	ok(msk_tab_col(t, "knee_angle_r[deg]") == 2, "lookup with unit");
	ok(msk_tab_col(t, "knee_angle_r[rad]") == -1, "lookup with the wrong unit fails");
	ok(msk_tab_col(t, "knee_angle") == -1, "no prefix match");
	ok(msk_tab_col(t, "name") == 3 && msk_tab_col(t, "name[]") == 3, "unitless column");
	ok(msk_tab_col(t, "time[s]") == 0, "time[s]");
	rc = msk_tab_need(t, "hip_flexion_r", &c, &err);
	ok(rc == MSK_ENOTFOUND && c == -1, "need: missing column -> ENOTFOUND");
	ok(!strcmp(err.file, "units.tsv") && err.line == 4 && err.col == 0,
	   "need: error at the header line 4 (got %s:%ld:%d)", err.file, err.line, err.col);
	ok(!strcmp(err.msg, "missing column 'hip_flexion_r'"), "need: message '%s'", err.msg);
	{
		char buf[600];
		msk_err_format(&err, buf, sizeof buf);
		ok(!strcmp(buf, "units.tsv:4: missing column 'hip_flexion_r'"), "formatted: %s", buf);
	}
	ok(msk_tab_need(t, "bflh_r.force", &c, &err) == 0 && c == 1, "need: found");
	ok(t->ncomment == 2 && !strcmp(t->comment[0], "made by hand") &&
	   !strcmp(t->comment[1], "second"), "comments before the header kept");
	ok(t->line[0] == 5 && t->line[1] == 7, "rows remember physical lines 5, 7 (got %ld, %ld)",
	   t->line[0], t->line[1]);
	ok(msk_tab_num(t, 1, 2, 0, &v, &err) == 0 && v == -2.5, "cell (1,2) = -2.5");
	ok(!strcmp(msk_tab_str(t, 1, 3), "semimem_r"), "text cell trimmed of spaces: '%s'",
	   msk_tab_str(t, 1, 3));
	ok(msk_tab_str(t, 2, 0) == NULL && msk_tab_str(t, 0, 4) == NULL, "out of range -> NULL");
	ok(msk_tab_num(t, 5, 0, 1, &v, &err) == MSK_EINVAL, "num out of range -> EINVAL");
	msk_tab_free(t);
	msk_tab_free(NULL);

	/* "#name" without the space */
	rc = read_str("#a[m]\tb\n1\t2\n", "nospace.tsv", &t, &err);
	ok(rc == 0 && t->ncol == 2 && !strcmp(t->name[0], "a") && !strcmp(t->unit[0], "m"),
	   "'#a[m]' header without space");
	msk_tab_free(t);
}

static void test_comments_nan_crlf(void)
{
	msk_tab *t;
	msk_err err = {0};
	double v[8];
	int rc, i;
	long k;
	rc = read_str("## first\n# a\tb\n## after header\n1\t2\n## between rows\n3\t4\n",
	              "comm.tsv", &t, &err);
	ok(rc == 0 && t->ncomment == 3, "three comments (got %d)", rc ? -1 : t->ncomment);
	if (!rc) {
		ok(!strcmp(t->comment[0], "first") && !strcmp(t->comment[1], "after header") &&
		   !strcmp(t->comment[2], "between rows"), "comment texts without '## '");
		ok(t->nrow == 2 && t->line[1] == 6, "comment lines counted: row 2 at line 6");
	}
	msk_tab_free(t);

	rc = read_str("# x[m]\n NaN\nnan\nNA\n-nan\ninf\n-Inf\n1e-320\n2.5\n", "nan.tsv", &t, &err);
	ok(rc == 0 && t->nrow == 8, "NaN file read");
	if (!rc) {
		for (i = 0; i < 8; i++) msk_tab_num(t, i, 0, 1, &v[i], &err);
		ok(isnan(v[0]) && isnan(v[1]) && isnan(v[2]) && isnan(v[3]), "NaN nan NA -nan -> NaN");
		ok(isinf(v[4]) && v[4] > 0 && isinf(v[5]) && v[5] < 0, "inf, -Inf read as numbers");
		ok(v[6] > 0 && v[6] < 1e-300, "denormal 1e-320 accepted (%g)", v[6]);
		ok(v[7] == 2.5, "2.5");
		rc = msk_tab_num(t, 2, 0, 0, &v[0], &err);
		ok(rc == MSK_ERANGE && err.line == 4 && err.col == 1, "allow_nan=0 rejects NA (line 4)");
		ok(strstr(err.msg, "column 'x[m]'") && strstr(err.msg, "'NA'"), "message: %s", err.msg);
		ok(msk_tab_num(t, 4, 0, 0, &v[0], &err) == MSK_ERANGE, "allow_nan=0 rejects inf");
		ok(msk_tab_num(t, 7, 0, 0, &v[0], &err) == 0 && v[0] == 2.5, "allow_nan=0 takes 2.5");
	}
	msk_tab_free(t);

	rc = read_str("## c\r\n# a[m]\tb[s]\r\n1.5\t2\r\n\r\n3\t4e1\r\n", "crlf.tsv", &t, &err);
	ok(rc == 0, "CRLF file read (%s)", err.msg);
	if (!rc) {
		ok(!strcmp(t->unit[1], "s") && !strcmp(t->comment[0], "c"), "CR stripped from header, comment");
		ok(t->nrow == 2 && msk_tab_num(t, 1, 1, 0, &v[0], &err) == 0 && v[0] == 40,
		   "last cell 4e1 = 40 (no CR)");
	}
	msk_tab_free(t);

	/* integers */
	rc = read_str("# n\tm\n42\t4.5\n-7\t9999999999999999999999\n", "int.tsv", &t, &err);
	ok(rc == 0, "int table");
	if (!rc) {
		ok(msk_tab_int(t, 0, 0, &k, &err) == 0 && k == 42, "int 42");
		ok(msk_tab_int(t, 1, 0, &k, &err) == 0 && k == -7, "int -7");
		rc = msk_tab_int(t, 0, 1, &k, &err);
		ok(rc == MSK_EPARSE && err.line == 2 && err.col == 2 &&
		   !strcmp(err.msg, "column 'm': bad integer '4.5'"), "bad integer: %s", err.msg);
		ok(msk_tab_int(t, 1, 1, &k, &err) == MSK_ERANGE, "integer overflow -> ERANGE");
	}
	msk_tab_free(t);
}

static void test_errors(void)
{
	msk_tab *t = (msk_tab *)1;
	msk_err err = {0};
	double v;
	int rc;

	rc = read_str("## x\n# time[s]\tmass[kg]\n0\t1\n1\t1.5x\n2\t\n", "bad.tsv", &t, &err);
	ok(rc == 0, "table with a bad number reads as text");
	if (!rc) {
		rc = msk_tab_num(t, 1, 1, 1, &v, &err);
		ok(rc == MSK_EPARSE, "bad number -> EPARSE");
		ok(!strcmp(err.file, "bad.tsv") && err.line == 4 && err.col == 2,
		   "bad number at bad.tsv:4:2 (got %s:%ld:%d)", err.file, err.line, err.col);
		ok(!strcmp(err.msg, "column 'mass[kg]': bad number '1.5x'"), "message: %s", err.msg);
		rc = msk_tab_num(t, 2, 1, 1, &v, &err);
		ok(rc == MSK_EPARSE && err.line == 5 && !strcmp(err.msg, "column 'mass[kg]': bad number ''"),
		   "empty cell: %s", err.msg);
		ok(msk_tab_num(t, 1, 0, 1, &v, &err) == 0 && v == 1, "good cell on the same row");
		msk_tab_free(t);
	}
	rc = read_str("# a\tb\n1\t1e999\n", "big.tsv", &t, &err);
	if (!rc) {
		ok(msk_tab_num(t, 0, 1, 1, &v, &err) == MSK_ERANGE && strstr(err.msg, "out of range"),
		   "1e999 -> out of range: %s", err.msg);
		msk_tab_free(t);
	}

	t = (msk_tab *)1;
	rc = read_str("# a\tb\n1\t2\n\n3\n", "count.tsv", &t, &err);
	ok(rc == MSK_EPARSE && t == NULL, "wrong cell count -> EPARSE, *out NULL");
	ok(err.line == 4 && !strcmp(err.msg, "expected 2 cells, found 1"), "count.tsv:%ld: %s",
	   err.line, err.msg);
	rc = read_str("# a\tb\n1\t2\t\n", "trail.tsv", &t, &err);
	ok(rc == MSK_EPARSE && err.line == 2 && !strcmp(err.msg, "expected 2 cells, found 3"),
	   "trailing TAB is an extra cell: %s", err.msg);

	rc = read_str("1\t2\n3\t4\n", "nohdr.tsv", &t, &err);
	ok(rc == MSK_EPARSE && !strcmp(err.msg, "no '#' header line") && !strcmp(err.file, "nohdr.tsv"),
	   "no header: %s", err.msg);
	rc = read_str("", "empty.tsv", &t, &err);
	ok(rc == MSK_EPARSE && !strcmp(err.msg, "no '#' header line"), "empty file: %s", err.msg);
	rc = read_str("## only a comment\n", "conly.tsv", &t, &err);
	ok(rc == MSK_EPARSE && !strcmp(err.msg, "no '#' header line"), "comments only: %s", err.msg);
	rc = read_str("hello\n# a\n1\n", "text.tsv", &t, &err);
	ok(rc == MSK_EPARSE && err.line == 1 && strstr(err.msg, "before the '#' header"),
	   "text before header: %s", err.msg);

	rc = read_str("# a[m]\tb\ta[s]\n1\t2\t3\n", "dup.tsv", &t, &err);
	ok(rc == MSK_EPARSE && err.line == 1 && err.col == 3, "duplicate column -> EPARSE at 1:3");
	ok(strstr(err.msg, "duplicate column 'a'") != NULL, "message: %s", err.msg);
	rc = read_str("# a\t\tb\n", "emptyname.tsv", &t, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "empty column name"), "empty name: %s", err.msg);
	rc = read_str("# \n", "emptyhdr.tsv", &t, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "empty '#' header"), "empty header: %s", err.msg);
	rc = read_str("# a\n1\n# a\n2\n", "two.tsv", &t, &err);
	ok(rc == MSK_EPARSE && err.line == 3 && strstr(err.msg, "second '#' header"),
	   "second header (cat a b): %s", err.msg);
	rc = msk_tab_read("no/such/file.tsv", &t, &err);
	ok(rc == MSK_EIO && !strcmp(err.file, "no/such/file.tsv") && strstr(err.msg, "cannot open"),
	   "missing file: %s", err.msg);
}

static void test_sto_read(void)
{
	msk_tab *t;
	msk_err err = {0};
	msk_rd *r;
	double v, row[4];
	int rc;
	FILE *fp;
	const char *ik =
		"Coordinates\nversion=1\nnRows=2\nnColumns=3\ninDegrees=yes\n\n"
		"Units are S.I. units (second, meters, Newtons, ...)\n\nendheader\n"
		"time\tknee_angle_r\thip_flexion_r\n"
		"      0.50000000\t     -13.07686087\t      19.18693645\n"
		"      0.51000000\t     -12.5\t      NaN\t\n";
	rc = read_str(ik, "ik.sto", &t, &err);
	ok(rc == 0, ".sto read (%s)", err.msg);
	if (!rc) {
		ok(t->format == MSK_FMT_STO && t->in_degrees == 1, "format STO, inDegrees=yes -> 1");
		ok(t->ncol == 3 && t->nrow == 2, "3 columns, 2 rows");
		ok(msk_tab_col(t, "knee_angle_r") == 1 && !strcmp(t->unit[1], ""), "labels, no units");
		ok(msk_tab_num(t, 0, 1, 0, &v, &err) == 0 && v == -13.07686087, "value -13.07686087");
		ok(msk_tab_num(t, 1, 2, 1, &v, &err) == 0 && isnan(v), "NaN in .sto");
		ok(t->line[0] == 11 && t->line[1] == 12, "row lines 11, 12");
		ok(t->ncomment == 6 && !strcmp(t->comment[0], "Coordinates") &&
		   !strcmp(t->comment[4], "inDegrees=yes"), "header lines kept as comments (%d)",
		   t->ncomment);
		ok(msk_tab_need(t, "pelvis_tx", NULL, &err) == MSK_ENOTFOUND && err.line == 10,
		   "missing column names the labels line 10");
	}
	msk_tab_free(t);

	/* old .mot style: tabs after the header words, spaces before labels */
	rc = read_str("name grf.mot\t\t\ndatacolumns 2\t\t\ninDegrees = no \nendheader\t\t\n"
	              "      time\t ground_force_vy\n0\t745.4661142\n0.0017 743.0973413\n",
	              "grf.mot", &t, &err);
	ok(rc == 0, "old-style .mot read (%s)", err.msg);
	if (!rc) {
		ok(t->format == MSK_FMT_MOT && t->in_degrees == 0, "format MOT, inDegrees = no -> 0");
		ok(msk_tab_col(t, "ground_force_vy") == 1 &&
		   msk_tab_num(t, 1, 1, 0, &v, &err) == 0 && v == 743.0973413, "space-separated row");
	}
	msk_tab_free(t);

	rc = read_str("x\nversion=1\nendheader\ntime\ta\n0\t1\n", "plain.sto", &t, &err);
	ok(rc == 0 && t->in_degrees == -1, "inDegrees absent -> -1");
	msk_tab_free(t);
	rc = read_str("x\ninDegrees=maybe\nendheader\ntime\n0\n", "maybe.sto", &t, &err);
	ok(rc == MSK_EPARSE && err.line == 2 && strstr(err.msg, "inDegrees"), "inDegrees=maybe: %s",
	   err.msg);
	rc = read_str("x\nendheader\n\n", "nolabels.sto", &t, &err);
	ok(rc == MSK_EPARSE && strstr(err.msg, "no column labels"), "no labels: %s", err.msg);
	rc = read_str("x\nendheader\ntime\ta\n0\t1\t2\n", "cnt.sto", &t, &err);
	ok(rc == MSK_EPARSE && err.line == 4 && strstr(err.msg, "expected 2 cells, found 3"),
	   ".sto wrong count: %s", err.msg);

	/* the stream reader on the same .sto text */
	fp = fmemopen((void *)ik, strlen(ik), "r");
	rc = msk_rd_open(fp, "ik.sto", &r, &err);
	ok(rc == 0 && msk_rd_ncol(r) == 3 && msk_rd_in_degrees(r) == 1, "msk_rd on .sto");
	if (!rc) {
		ok(!strcmp(msk_rd_name(r, 2), "hip_flexion_r") && !strcmp(msk_rd_unit(r, 2), "") &&
		   msk_rd_name(r, 3) == NULL, "msk_rd names");
		ok(msk_rd_next(r, row, &err) == 1 && row[0] == 0.5 && row[2] == 19.18693645 &&
		   msk_rd_line(r) == 11, "first .sto row");
		ok(msk_rd_next(r, row, &err) == 1 && row[1] == -12.5 && isnan(row[2]), "second .sto row");
		ok(msk_rd_next(r, row, &err) == 0 && msk_rd_next(r, row, &err) == 0, "end, and stays at end");
	}
	msk_rd_free(r);
	fclose(fp);
}

static void test_write_roundtrip(void)
{
	const char *names[] = { "time[s]", "knee_angle_r[deg]", "bflh_r.force[N]" };
	double vals[4][3] = {
		{ 0, 1.0 / 3.0, 1234.5678901234 },
		{ 0.001, -2.5e7, 1e-12 },
		{ 0.002, 3.14159265358979323846, NAN },
		{ 0.003, -0.0, 6.02214076e23 },
	};
	FILE *fp;
	msk_wr *w;
	msk_tab *t;
	msk_rd *r;
	msk_err err = {0};
	double row[3];
	int rc, i, j, same = 1;
	char *text;

	fp = fopen("rt.mot", "w");
	w = msk_wr_new(fp, MSK_FMT_MOT, 3, names, 1);
	ok(w != NULL, "mot writer");
	ok(msk_wr_comment(w, "simulate -m default") == 0, "comment into the header block");
	ok(msk_wr_comment(w, "nRows=7") == MSK_EINVAL && msk_wr_comment(w, " endheader") == MSK_EINVAL,
	   "comments that would break the header are refused");
	for (i = 0; i < 4; i++) msk_wr_row(w, vals[i]);
	ok(msk_wr_close(w) == 0, "mot close");
	fclose(fp);
	text = slurp("rt.mot");
	ok(text && !strncmp(text, "msk\nversion=1\nnRows=4\nnColumns=3\ninDegrees=yes\n"
	                    "simulate -m default\nendheader\ntime\tknee_angle_r\tbflh_r.force\n"
	                    "0\t0.3333333333\t1234.56789\n", strlen("msk\nversion=1\nnRows=4\nnColumns=3\n"
	                    "inDegrees=yes\nsimulate -m default\nendheader\ntime\tknee_angle_r\t"
	                    "bflh_r.force\n0\t0.3333333333\t1234.56789\n")),
	   "mot text: header block, labels without units, %%.10g rows");
	free(text);
	rc = msk_tab_read("rt.mot", &t, &err);
	ok(rc == 0 && t->format == MSK_FMT_MOT && t->in_degrees == 1 && t->nrow == 4 && t->ncol == 3,
	   "mot read back (%s)", err.msg);
	if (!rc) {
		ok(!strcmp(t->name[1], "knee_angle_r") && !strcmp(t->name[2], "bflh_r.force"), "labels");
		for (i = 0; i < 4; i++)
			for (j = 0; j < 3; j++) {
				double v;
				if (msk_tab_num(t, i, j, 1, &v, &err) || !same10(v, vals[i][j])) same = 0;
			}
		ok(same, "all 12 values identical at %%.10g");
	}
	msk_tab_free(t);

	/* TSV round trip through the stream reader */
	fp = fopen("rt.tsv", "w");
	w = msk_wr_new(fp, MSK_FMT_TSV, 3, names, -1);
	msk_wr_comment(w, "line one\nline two");
	for (i = 0; i < 4; i++) msk_wr_row(w, vals[i]);
	ok(msk_wr_close(w) == 0, "tsv close");
	fclose(fp);
	text = slurp("rt.tsv");
	ok(text && !strncmp(text, "## line one line two\n# time[s]\tknee_angle_r[deg]\tbflh_r.force[N]\n"
	                    "0\t0.3333333333\t1234.56789\n0.001\t-25000000\t1e-12\n"
	                    "0.002\t3.141592654\tNaN\n0.003\t0\t6.02214076e+23\n", 1000),
	   "tsv text exact");
	free(text);
	fp = fopen("rt.tsv", "r");
	rc = msk_rd_open(fp, "rt.tsv", &r, &err);
	ok(rc == 0 && msk_rd_col(r, "bflh_r.force") == 2 && !strcmp(msk_rd_unit(r, 1), "deg"),
	   "tsv stream open");
	same = 1;
	i = 0;
	while (rc == 0 && i < 5 && msk_rd_next(r, row, &err) == 1) {
		for (j = 0; j < 3; j++)
			if (i >= 4 || !same10(row[j], vals[i][j])) same = 0;
		i++;
	}
	ok(rc == 0 && i == 4 && same, "4 rows streamed back, identical at %%.10g");
	msk_rd_free(r);
	fclose(fp);

	/* empty table still gets its header; bad writer arguments */
	fp = fopen("empty.sto", "w");
	w = msk_wr_new(fp, MSK_FMT_STO, 1, names, 0);
	ok(msk_wr_close(w) == 0, "empty sto");
	fclose(fp);
	rc = msk_tab_read("empty.sto", &t, &err);
	ok(rc == 0 && t->nrow == 0 && t->in_degrees == 0 && !strcmp(t->name[0], "time"),
	   "empty sto reads back: 0 rows, inDegrees=no");
	msk_tab_free(t);
	{
		const char *dup[] = { "a[m]", "a[s]" }, *tab[] = { "a\tb" }, *sp[] = { "a b" };
		ok(msk_wr_new(stdout, MSK_FMT_TSV, 2, dup, -1) == NULL, "duplicate names refused");
		ok(msk_wr_new(stdout, MSK_FMT_TSV, 1, tab, -1) == NULL, "TAB in a name refused");
		ok(msk_wr_new(stdout, MSK_FMT_STO, 1, sp, -1) == NULL, "space in a .sto label refused");
		ok(msk_wr_new(stdout, 7, 1, names, -1) == NULL && msk_wr_new(stdout, 0, 0, names, -1) == NULL,
		   "bad format / ncol refused");
		ok(msk_wr_close(NULL) == 0, "close(NULL)");
	}
}

static void test_stream(void)
{
	msk_rd *r;
	msk_err err = {0};
	double row[3];
	FILE *fp;
	int rc;
	static char trunc[] = "# a\tb\tc\n1\t2\t3\n4\t5";
	static char full[] = "## c\n# a\tb\tc\n1\t2\t3\n\n4\t5\t6";
	static char badn[] = "# t[s]\tq[rad]\n0\t1\n1\tx1\n";
	static char more[] = "# a\n1\n2\t3\n";

	fp = fmemopen(trunc, strlen(trunc), "r");
	rc = msk_rd_open(fp, "trunc.tsv", &r, &err);
	ok(rc == 0 && msk_rd_next(r, row, &err) == 1 && row[2] == 3, "first row");
	rc = msk_rd_next(r, row, &err);
	ok(rc == MSK_EPARSE && err.line == 3 && strstr(err.msg, "truncated row"),
	   "truncated last row: %s:%ld: %s", err.file, err.line, err.msg);
	msk_rd_free(r);
	fclose(fp);

	fp = fmemopen(full, strlen(full), "r");
	rc = msk_rd_open(fp, "full.tsv", &r, &err);
	ok(rc == 0 && msk_rd_next(r, row, &err) == 1 && msk_rd_line(r) == 3, "row at line 3");
	rc = msk_rd_next(r, row, &err);
	ok(rc == 1 && row[0] == 4 && row[2] == 6 && msk_rd_line(r) == 5,
	   "complete last row without newline accepted (line 5)");
	ok(msk_rd_next(r, row, &err) == 0, "then end");
	msk_rd_free(r);
	fclose(fp);

	fp = fmemopen(badn, strlen(badn), "r");
	msk_rd_open(fp, "badn.tsv", &r, &err);
	ok(msk_rd_next(r, row, &err) == 1, "good row");
	rc = msk_rd_next(r, row, &err);
	ok(rc == MSK_EPARSE && err.line == 3 && err.col == 2 &&
	   !strcmp(err.msg, "column 'q[rad]': bad number 'x1'"), "stream bad number %ld:%d: %s",
	   err.line, err.col, err.msg);
	msk_rd_free(r);
	fclose(fp);

	fp = fmemopen(more, strlen(more), "r");
	msk_rd_open(fp, "more.tsv", &r, &err);
	msk_rd_next(r, row, &err);
	rc = msk_rd_next(r, row, &err);
	ok(rc == MSK_EPARSE && err.line == 3 && !strcmp(err.msg, "expected 1 cells, found 2"),
	   "stream wrong count: %s", err.msg);
	msk_rd_free(r);
	fclose(fp);

	/* no read-ahead: header + one row through a pipe whose writer stays open */
	{
		int p[2];
		FILE *in;
		const char *msg = "# t[s]\tx[m]\n0.5\t7\n";
		if (pipe(p) == 0 && write(p[1], msg, strlen(msg)) == (ssize_t)strlen(msg)) {
			in = fdopen(p[0], "r");
			signal(SIGALRM, alarm_fail);
			alarm(5);
			rc = msk_rd_open(in, "<pipe>", &r, &err);
			ok(rc == 0 && msk_rd_next(r, row, &err) == 1 && row[0] == 0.5 && row[1] == 7,
			   "pipe: header and first row returned while the writer is still open");
			alarm(0);
			if (write(p[1], "1\t8\n", 4) != 4) perror("write");
			close(p[1]);
			ok(msk_rd_next(r, row, &err) == 1 && row[1] == 8 && msk_rd_next(r, row, &err) == 0,
			   "pipe: second row, then end");
			msk_rd_free(r);
			fclose(in);
		} else {
			ok(0, "pipe");
		}
	}

	/* long lines: 5000 columns */
	{
		const int n = 5000;
		char **nm = malloc(n * sizeof *nm);
		double *v = malloc(n * sizeof *v), *back = malloc(n * sizeof *back);
		msk_wr *w;
		int i, same = 1;
		for (i = 0; i < n; i++) {
			nm[i] = malloc(32);
			snprintf(nm[i], 32, "column_number_%d[m]", i);
			v[i] = i * 1.25 - 3;
		}
		fp = fopen("wide.tsv", "w");
		w = msk_wr_new(fp, MSK_FMT_TSV, n, (const char *const *)nm, -1);
		msk_wr_row(w, v);
		ok(msk_wr_close(w) == 0, "wide write");
		fclose(fp);
		fp = fopen("wide.tsv", "r");
		rc = msk_rd_open(fp, "wide.tsv", &r, &err);
		ok(rc == 0 && msk_rd_ncol(r) == n && msk_rd_col(r, "column_number_4999") == 4999,
		   "5000 columns read");
		if (!rc && msk_rd_next(r, back, &err) == 1) {
			for (i = 0; i < n; i++) if (back[i] != v[i]) same = 0;
		} else same = 0;
		ok(same, "5000 values back");
		msk_rd_free(r);
		fclose(fp);
		for (i = 0; i < n; i++) free(nm[i]);
		free(nm);
		free(v);
		free(back);
	}
}

static void test_write_errors(void)
{
	const char *names[] = { "t[s]", "x[m]" };
	double row[2] = { 1, 2 };
	FILE *fp;
	msk_wr *w;
	int i, rc;

	fp = fopen("/dev/full", "w");
	if (!fp) { ok(0, "/dev/full"); return; }
	w = msk_wr_new(fp, MSK_FMT_TSV, 2, names, -1);
	for (i = 0; i < 3; i++) msk_wr_row(w, row);
	ok(msk_wr_close(w) == MSK_EIO, "TSV to /dev/full -> EIO at close");
	fclose(fp);

	fp = fopen("/dev/full", "w");
	w = msk_wr_new(fp, MSK_FMT_TSV, 2, names, -1);
	msk_wr_flush_each(w, 1);
	rc = msk_wr_row(w, row);
	ok(rc == MSK_EIO, "flush_each: the row itself reports EIO");
	ok(msk_wr_close(w) == MSK_EIO, "and close too");
	fclose(fp);

	fp = fopen("/dev/full", "w");
	w = msk_wr_new(fp, MSK_FMT_STO, 2, names, 0);
	for (i = 0; i < 3; i++) ok(msk_wr_row(w, row) == 0, "sto row %d buffered", i);
	ok(msk_wr_close(w) == MSK_EIO, "STO to /dev/full -> EIO at close");
	fclose(fp);
}

/* msk_afile_remove_temps (a tool's signal handler): the temporary files of
 * the open afiles go, a committed file stays, an afile aborted afterwards is
 * quiet about its missing temp */
static void test_afile_signal(void)
{
	msk_afile a, b, c;
	msk_err err = {0};
	int ra = msk_afile_open(&a, "sa.tsv", &err), rb = msk_afile_open(&b, "sb.tsv", &err), rc = msk_afile_open(&c, "sc.tsv", &err);
	ok(ra == 0 && rb == 0 && rc == 0 && exists(a.tmp) && exists(b.tmp) && exists(c.tmp), "three afiles open, their temps exist");
	fputs("1\n", c.fp);
	ok(msk_afile_commit(&c, &err) == 0 && exists("sc.tsv"), "sc.tsv committed");
	msk_afile_remove_temps();
	ok(!exists(a.tmp) && !exists(b.tmp) && any_with_prefix("sa.tsv.tmp") == 0 && any_with_prefix("sb.tsv.tmp") == 0,
	   "remove_temps: the two open temps are gone");
	ok(exists("sc.tsv") && !exists("sa.tsv") && !exists("sb.tsv"), "remove_temps: the committed file stays, no target made");
	msk_afile_abort(&a);
	msk_afile_abort(&b);
	msk_afile_remove_temps();
	ok(exists("sc.tsv"), "remove_temps after every afile is closed removes nothing");
	unlink("sc.tsv");
}

static void test_afile(void)
{
	msk_afile a;
	msk_err err = {0};
	char *text;
	int rc;

	rc = msk_afile_open(&a, "out.tsv", &err);
	ok(rc == 0 && a.fp && strncmp(a.tmp, "out.tsv.tmp", 11) == 0 && exists(a.tmp),
	   "afile open: temp '%s' in the same folder", a.tmp);
	ok(!exists("out.tsv"), "target absent before commit");
	fputs("# a\n1\n", a.fp);
	rc = msk_afile_commit(&a, &err);
	ok(rc == 0 && exists("out.tsv") && any_with_prefix("out.tsv.tmp") == 0,
	   "commit: file present, no temp left");
	text = slurp("out.tsv");
	ok(text && !strcmp(text, "# a\n1\n"), "committed content");
	free(text);
	msk_afile_abort(&a);   /* after commit: harmless */
	ok(exists("out.tsv"), "abort after commit leaves the file");

	rc = msk_afile_open(&a, "out.tsv", &err);
	fputs("# a\n2\n", a.fp);
	text = slurp("out.tsv");
	ok(rc == 0 && text && !strcmp(text, "# a\n1\n"), "old file untouched while writing");
	free(text);
	msk_afile_commit(&a, &err);
	text = slurp("out.tsv");
	ok(text && !strcmp(text, "# a\n2\n"), "commit replaces the old file");
	free(text);

	rc = msk_afile_open(&a, "gone.tsv", &err);
	fputs("half", a.fp);
	msk_afile_abort(&a);
	ok(rc == 0 && !exists("gone.tsv") && any_with_prefix("gone.tsv") == 0,
	   "abort: no file, no temp");
	msk_afile_abort(&a);

	rc = msk_afile_open(&a, "out.tsv", &err);
	msk_afile_abort(&a);
	text = slurp("out.tsv");
	ok(text && !strcmp(text, "# a\n2\n"), "abort keeps the previous file");
	free(text);

	rc = msk_afile_open(&a, "-", &err);
	ok(rc == 0 && a.fp == stdout && a.tmp[0] == 0 && msk_afile_commit(&a, &err) == 0 &&
	   a.fp == NULL, "\"-\" is stdout: commit only flushes");
	msk_afile_abort(&a);

	rc = msk_afile_open(&a, "no_such_dir/x.tsv", &err);
	ok(rc == MSK_EIO && a.fp == NULL && !strcmp(err.file, "no_such_dir/x.tsv"),
	   "open in a missing folder: %s", err.msg);
	msk_afile_abort(&a);
}

/* one rule for the output format by name: .mot/.sto in any case -> OpenSim */
static void test_format_for_name(void)
{
	static const struct { const char *name; int fmt; } c[] = {
		{ "run.sto", MSK_FMT_STO }, { "RUN.STO", MSK_FMT_STO }, { "a.Sto", MSK_FMT_STO },
		{ "x.mot", MSK_FMT_MOT }, { "X.MOT", MSK_FMT_MOT }, { "dir.sto/x.mOt", MSK_FMT_MOT },
		{ ".sto", MSK_FMT_STO },
		{ "x.tsv", MSK_FMT_TSV }, { "x.motion", MSK_FMT_TSV }, { "xmot", MSK_FMT_TSV },
		{ "x.sto.tsv", MSK_FMT_TSV }, { "mot", MSK_FMT_TSV }, { "-", MSK_FMT_TSV }, { "", MSK_FMT_TSV },
	};
	size_t i;
	for (i = 0; i < sizeof c / sizeof *c; i++)
		ok(msk_table_format_for_name(c[i].name) == c[i].fmt, "format for '%s': %d", c[i].name, c[i].fmt);
	ok(msk_table_format_for_name(NULL) == MSK_FMT_TSV, "format for NULL (stdout): TSV");
}

/* units: one conversion for every table; time columns converted by the
 * readers themselves (time[ms] used to be read as seconds by every tool) */
static void test_units(void)
{
	static const char ms[] = "# time[ms]\tx[mm]\ty\n0\t1\t2\n250\t3\t4\n";
	msk_tab *t = NULL;
	msk_rd *r = NULL;
	msk_err err;
	double f, row[3], v;
	FILE *fp;
	int rc;
	ok(msk_unit_factor("ms", MSK_Q_TIME, &f) == 0 && f == 1e-3, "ms is 1e-3 s");
	ok(msk_unit_factor("deg", MSK_Q_ANGLE, &f) == 0 && fabs(f - 3.14159265358979323846 / 180) < 1e-18, "deg is pi/180 rad");
	ok(msk_unit_factor("g", MSK_Q_MASS, &f) == 0 && f == 1e-3, "g is 1e-3 kg");
	ok(msk_unit_factor("kN", MSK_Q_FORCE, &f) == 0 && f == 1e3, "kN is 1e3 N");
	ok(msk_unit_factor("cm", MSK_Q_LENGTH, &f) == 0 && f == 0.01, "cm is 0.01 m");
	ok(msk_unit_factor("cm", MSK_Q_MASS, &f) == MSK_EINVAL, "cm is not a mass");
	ok(msk_unit_factor("kg", MSK_Q_FORCE, &f) == MSK_EINVAL, "kg is not a force");
	ok(msk_unit_factor("ms", MSK_Q_LENGTH, &f) == MSK_EINVAL, "ms is not a length");
	ok(msk_unit_factor("furlong", MSK_Q_ANY, &f) == MSK_ENOTFOUND, "unknown unit");
	ok(msk_unit_factor("", MSK_Q_MASS, &f) == 0 && f == 1, "no unit: SI");
	/* the stream reader: time in ms read as seconds, x only once declared */
	fp = fmemopen((void *)ms, strlen(ms), "r");
	rc = msk_rd_open(fp, "ms.tsv", &r, &err);
	ok(rc == 0, "stream reader opens time[ms]");
	if (!rc) {
		ok(msk_rd_expect(r, 1, MSK_Q_LENGTH, &err) == 0, "x[mm] declared a length");
		ok(msk_rd_expect(r, 1, MSK_Q_MASS, &err) == MSK_EPARSE && err.line == 1 && err.col == 2 &&
		   strstr(err.msg, "unit 'mm' is not a mass"), "x[mm] is not a mass: ms.tsv:%ld:%d: %s", err.line, err.col, err.msg);
		ok(msk_rd_next(r, row, &err) == 1 && msk_rd_next(r, row, &err) == 1, "two rows");
		near(row[0], 0.25, 1e-15, "time 250 ms read as 0.25 s");
		near(row[1], 0.003, 1e-18, "x 3 mm read as 0.003 m");
		near(row[2], 4, 0, "y without a unit unchanged");
	}
	msk_rd_free(r);
	fclose(fp);
	/* the whole-table reader */
	fp = fmemopen((void *)ms, strlen(ms), "r");
	rc = msk_tab_read_fp(fp, "ms.tsv", &t, &err);
	fclose(fp);
	ok(rc == 0 && msk_tab_num(t, 1, 0, 0, &v, &err) == 0 && v == 0.25, "table: time 250 ms read as 0.25 s");
	ok(rc == 0 && msk_tab_expect(t, 1, MSK_Q_LENGTH, &err) == 0 && msk_tab_num(t, 1, 1, 0, &v, &err) == 0 &&
	   fabs(v - 0.003) < 1e-18, "table: x[mm] as a length: 0.003 m");
	msk_tab_free(t);
	/* a time column in a unit that is not a time: refused at the header */
	{
		static const char bad[] = "## a comment\n# a\ttime[m]\n0\t1\n";
		fp = fmemopen((void *)bad, strlen(bad), "r");
		rc = msk_rd_open(fp, "bad.tsv", &r, &err);
		ok(rc == MSK_EPARSE && err.line == 2 && err.col == 2 && strstr(err.msg, "column 'time[m]': unit 'm' is not a time"),
		   "time[m] refused at bad.tsv:2:2 (%ld:%d: %s)", err.line, err.col, err.msg);
		msk_rd_free(r);
		r = NULL;
		fclose(fp);
		fp = fmemopen((void *)bad, strlen(bad), "r");
		rc = msk_tab_read_fp(fp, "bad.tsv", &t, &err);
		ok(rc == MSK_EPARSE && t == NULL && strstr(err.msg, "not a time"), "table: time[m] refused");
		fclose(fp);
	}
}

int main(void)
{
	test_format_for_name();
	test_header_units_lookup();
	test_comments_nan_crlf();
	test_errors();
	test_sto_read();
	test_write_roundtrip();
	test_stream();
	test_write_errors();
	test_afile();
	test_afile_signal();
	test_units();
	return tap_done();
}
