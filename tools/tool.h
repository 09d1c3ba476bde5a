/* SPDX-License-Identifier: BSD-2-Clause */
/* tool.h -- what the tools share on the printing side (the library never
 * prints): warnings, the -p/-w option.  Include after msk.h and after
 * defining PROG. */
#ifndef MSK_TOOL_H
#define MSK_TOOL_H

#include <signal.h>

/* Print each collected warning as "PROG: warning: ..." and clear the list. */
static inline void tool_warnings(msk_msgs *w)
{
	int i;
	for (i = 0; i < w->n; i++) fprintf(stderr, PROG ": warning: %s\n", w->line[i]);
	msk_msgs_clear(w);
}

/* -p/-w C=V,... into q (msk_cli_pose_ex flags); 0, or the exit status:
 * 2 for a malformed option, 1 for a name or value the model refuses. */
static inline int tool_pose(const msk_model *m, const char *s, double *q, int flags, int opt)
{
	msk_msgs w = { 0 };
	msk_err e;
	int rc = msk_cli_pose_ex(m, s, q, flags, opt, &w, &e);
	tool_warnings(&w);
	if (rc) fprintf(stderr, PROG ": %s\n", e.msg);
	return rc == 0 ? 0 : rc == MSK_EPARSE ? 2 : 1;
}

/* A numeric option in [lo, hi] (msk_cli_num); 0, or 2 after
 * "PROG: -X: a number in [lo, hi] expected, found 'S'". */
static inline int tool_num(const char *opt, const char *s, double lo, double hi, double *v)
{
	if (!msk_cli_num(s, lo, hi, v)) return 0;
	fprintf(stderr, PROG ": %s: a number in [%g, %g] expected, found '%s'\n", opt, lo, hi, s);
	return 2;
}

/* Finish an output table (msk_wr_close); 0, or 1 after "PROG: write error". */
static inline int tool_close_table(msk_wr *w)
{
	if (!msk_wr_close(w)) return 0;
	fprintf(stderr, PROG ": write error: %s\n", strerror(errno ? errno : EIO));
	return 1;

}

/* A file named in an OpenSim set-up: relative to the set-up's folder
 * (absolute names and names without a set-up as they are). */
static inline void tool_relpath(const char *setup, const char *name, char *out, size_t n)
{
	const char *sl = setup ? strrchr(setup, '/') : NULL;
	if (!name[0] || name[0] == '/' || !sl) snprintf(out, n, "%s", name);
	else snprintf(out, n, "%.*s/%s", (int)(sl - setup), setup, name);
}

/* "PROG: file:line:col: message" on stderr. */
static inline void tool_err(const msk_err *e)
{
	char buf[1024];
	msk_err_format(e, buf, sizeof buf);
	fprintf(stderr, PROG ": %s\n", buf);
}

/* SIGTERM, SIGINT, SIGHUP: remove the temporary files of the outputs not
 * yet committed (msk-tables(5): no half-written file), then die of the
 * signal as before.  Called first thing in main. */
static inline void tool_on_signal(int sig)
{
	msk_afile_remove_temps();
	signal(sig, SIG_DFL);
	raise(sig);
}

static inline void tool_signals(void)
{
	static const int sigs[3] = { SIGTERM, SIGINT, SIGHUP };
	struct sigaction sa;
	int i;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = tool_on_signal;
	sigemptyset(&sa.sa_mask);
	for (i = 0; i < 3; i++) {
		struct sigaction old;
		/* a signal ignored by the caller (nohup) stays ignored */
		if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN) continue;
		sigaction(sigs[i], &sa, NULL);
	}
}

/* An option letter given up for msk's one-letter-one-meaning rule (README,
 * "Options"): the old spelling still works, with this note on stderr. */
static inline void tool_old_letter(int old, int now, const char *why)
{
	fprintf(stderr, PROG ": note: -%c is deprecated (%s); use -%c\n", old, why, now);
}

/* The end of every tool's option switch: -h prints the help on stdout and
 * exits 0 (1 when stdout fails), -V the version likewise; any other letter
 * is bad usage: the usage on stderr, 2. */
static inline int tool_opt_end(int ch, void (*help)(void), void (*usage)(FILE *))
{
	if (ch == 'h' || ch == 'V') {
		if (ch == 'h') help();
		else printf(PROG " (msk) %s\n", MSK_VERSION);
		if (msk_cli_stdout_status()) { fprintf(stderr, PROG ": write error\n"); exit(1); }
		exit(0);
	}
	usage(stderr);
	return 2;
}

/* The model of -m and the posture of -p: *mp opened, *qp allocated with the
 * model's defaults, then -p on them; 0, or the exit status after the message
 * (1: the model, or memory; 2: a malformed -p).  The caller frees both. */
static inline int tool_model_pose(const char *model, const char *pose, msk_model **mp, double **qp)
{
	msk_err err;
	memset(&err, 0, sizeof err);
	*qp = NULL;
	if (msk_model_open(model, mp, &err)) { tool_err(&err); return 1; }
	if (!(*qp = malloc(sizeof(double) * (size_t)(*mp)->ncoord))) { fprintf(stderr, PROG ": out of memory\n"); return 1; }
	msk_model_default_q(*mp, *qp);
	return pose ? tool_pose(*mp, pose, *qp, 0, 'p') : 0;
}

/* The end of main: ret, or 1 when stdout cannot be flushed and closed (the
 * message only when ret is 0: a failure before has said its own). */
static inline int tool_stdout_close(int ret)
{
	if (fflush(stdout) || ferror(stdout) || fclose(stdout)) {
		if (ret == 0) fprintf(stderr, PROG ": write error: %s\n", strerror(errno));
		return 1;
	}
	return ret;
}

#endif
