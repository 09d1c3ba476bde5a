/* SPDX-License-Identifier: BSD-2-Clause */
/*
 * imu2angles -- inertial sensors to joint angles of the model.
 *
 *   imu2angles [-m MODEL] [-s T0:T1] [-p C=V,..] [-b BETA] [-z ZETA] [-H SENSOR:AXIS]
 *              [-w UP | -O X,Y,Z] [-x r|l] [-n] [-e SENSOR] [-t END] [-l URL [-c CHAN] [-W SEC]]
 *              [-P URL] [-L URL [-C CHAN]] [-o FILE] [-u] [FILE]
 *
 * Input: per-sensor orientation quaternions (<s>.qw <s>.qx <s>.qy <s>.qz),
 * OpenSense .sto quaternion tables (one "w,x,y,z" cell per sensor), or raw
 * 9-axis samples (<s>.gx gy gz [rad/s], <s>.ax ay az [m/s^2], <s>.mx my mz)
 * fused by the Madgwick MARG filter; or the same as msk_imu_t messages on
 * LCM (-l: one message per time sample of all sensors; a file:// log ends
 * at its last event, a live URL after -W seconds without a message); -P
 * publishes the samples read as msk_imu_t (tables to LCM logs).
 * Calibration on a still window, joint angles by least squares on the
 * model's joints (lib/imu.c), optional gait cycle normalisation from the
 * shank's sagittal angular velocity.
 */
#include "msk.h"
#include "msk_imu.h"
#include "msk_lcmio.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/time.h>

#define PROG "imu2angles"
#include "tool.h"
#define MAXS 16
#define NDT 50        /* sample intervals for the median dt */

struct opts {
	const char *model, *win, *pose, *heading, *up, *events, *lcm_out, *out, *in;
	const char *lcm_in, *chan, *chan_out, *lcm_pub;
	const char *calfile;   /* -S: calibration orientations (OpenSense placement .sto) */
	double beta, zeta, tend, idle;
	double rot[3];         /* -O: sensor-to-model rotation, space-fixed XYZ, rad */
	char side;
	int norm, flush, verbose, has_rot, unbounded;
};

static void usage(FILE *fp)
{
	fputs("usage: imu2angles [-m MODEL] [-s T0:T1 | -S FILE] [-p C=V,..] [-b BETA] [-z ZETA] [-H SENSOR:AXIS]\n"
	      "                  [-w UP | -O X,Y,Z] [-x r|l] [-U] [-n] [-e SENSOR] [-t END] [-l URL [-c CHAN] [-W SEC]]\n"
	      "                  [-P URL] [-L URL [-C CHAN]] [-o FILE] [-u] [FILE]\n", fp);
}

static void help(void)
{
	usage(stdout);
	fputs("\nJoint angles [deg] from inertial sensors on the segments (quaternions, OpenSense\n"
	      ".sto quaternion tables, or raw gyroscope/accelerometer/magnetometer samples).\n\n"
	      "  -m MODEL    model name, .msk file, table folder or .osim file [default]\n"
	      "  -s T0:T1    still calibration window, s [the first second]\n"
	      "  -S FILE     calibration orientations from FILE instead of a window (OpenSense's\n"
	      "              placement_orientations.sto: one \"w,x,y,z\" cell per sensor, one row or more)\n"
	      "  -p C=V,..   coordinates of the calibration pose, deg [the model's defaults: 0]\n"
	      "  -b BETA     Madgwick filter gain, rad/s [0.01]\n"
	      "  -z ZETA     gyroscope bias gain, rad/s^2 [0]\n"
	      "  -H S:AXIS   sensor S's axis (x, -x, y, -y, z, -z) points forward at calibration\n"
	      "              [the pelvis sensor, else the first sensor: x]\n"
	      "  -w UP       the sensors' world up axis: z, y, -z, -y [z]\n"
	      "  -O X,Y,Z    sensor-to-model rotation (orientation) as OpenSense's sensor_to_opensim_rotations\n"
	      "              (space-fixed XYZ Euler angles, rad; e.g. -1.5708,0,0), instead of -w\n"
	      "  -x r|l      side of sensor names without _r/_l (thigh, shank, foot) [r] (was -d)\n"
	      "  -U          unbounded: let angles leave the model's coordinate ranges [bounded]\n"
	      "  -n          gait-cycle normalise: 101 rows per cycle between heel strikes\n"
	      "  -e SENSOR   sensor for heel strikes [the tibia sensor of side -x]\n"
	      "  -t END      stop after the sample at END s [the end of the input]\n"
	      "  -l URL      read msk_imu_t messages from LCM instead of FILE (file://LOG reads\n"
	      "              a log as fast as it can unless the URL gives speed=)\n"
	      "  -c CHAN     msk_imu_t channel of -l and -P [MSK_IMU]\n"
	      "  -W SEC      -l: end the input after SEC s without a message [2]\n"
	      "  -P URL      also publish every input sample as msk_imu_t (file://LOG?mode=w\n"
	      "              records a table as an LCM log)\n"
	      "  -L URL      also publish msk_state_t (q in rad)\n"
	      "  -C CHAN     msk_state_t channel of -L [MSK_STATE]\n"
	      "  -o FILE     write to FILE (atomically; .mot/.sto: OpenSim, inDegrees=yes) [stdout]\n"
	      "  -u          flush every row;  -v  verbose;  -h  help;  -V  version\n\n"
	      "examples:\n  imu2angles -s 0:2 -n walk_imu.tsv > cycles.tsv\n"
	      "  imu2angles -S placement_orientations.sto -H torso_imu:z -O -1.5708,0,0 walking_orientations.sto\n"
	      "  imu2angles -s 0:2 -l file://walk.lcmlog > angles.tsv\n", stdout);
}

struct src;
static int heading_sensor(const char *h, const struct src *in, double fwd[3]);

static int parse(int argc, char **argv, struct opts *o)
{
	int ch;
	char *end;
	memset(o, 0, sizeof *o);
	o->model = "default";
	o->beta = 0.01;
	o->side = 'r';
	o->up = "z";
	o->chan = "MSK_IMU";
	o->chan_out = "MSK_STATE";
	o->tend = NAN;
	o->idle = 2;
	while ((ch = getopt(argc, argv, "m:s:S:p:b:z:H:w:O:R:x:d:Une:t:l:c:W:P:L:C:o:uvhV")) != -1) {
		switch (ch) {
		case 'm': o->model = optarg; break;
		case 's': o->win = optarg; break;
		case 'p': o->pose = optarg; break;
		case 'b': case 'z':
			errno = 0;
			*(ch == 'b' ? &o->beta : &o->zeta) = strtod(optarg, &end);
			if (*end || end == optarg || !(*(ch == 'b' ? &o->beta : &o->zeta) >= 0)) {
				fprintf(stderr, PROG ": -%c: expected a number >= 0, found '%s'\n", ch, optarg);
				usage(stderr);
				return 2;
			}
			break;
		case 'H': o->heading = optarg; break;
		case 'w': o->up = optarg; break;
		case 'S': o->calfile = optarg; break;
		case 'd': tool_old_letter('d', 'x', "-d is the output step in msk's tools");
			/* fall through */
		case 'x':
			if (strcmp(optarg, "r") && strcmp(optarg, "l")) {
				fprintf(stderr, PROG ": -x: expected r or l\n"); usage(stderr); return 2;
			}
			o->side = optarg[0];
			break;
		case 'U': o->unbounded = 1; break;
		case 'R': tool_old_letter('R', 'O', "-R paces to the clock in msk's tools");
			/* fall through */
		case 'O': {
			const char *p = optarg;
			int k;
			for (k = 0; k < 3; k++) {
				errno = 0;
				o->rot[k] = strtod(p, &end);
				if (end == p || errno || !isfinite(o->rot[k]) || (k < 2 && *end != ',' && *end != ' ') || (k == 2 && *end)) {
					fprintf(stderr, PROG ": -O: expected three angles X,Y,Z in rad, found '%s'\n", optarg);
					usage(stderr);
					return 2;
				}
				p = end + 1;
			}
			o->has_rot = 1;
			break;
		}
		case 'n': o->norm = 1; break;
		case 'e': o->events = optarg; break;
		case 't': case 'W': {
			double v;
			errno = 0;
			v = strtod(optarg, &end);
			if (*end || end == optarg || errno || !isfinite(v) || (ch == 'W' && !(v > 0))) {
				fprintf(stderr, PROG ": -%c: expected a number%s, found '%s'\n", ch, ch == 'W' ? " > 0" : "", optarg);
				usage(stderr);
				return 2;
			}
			*(ch == 't' ? &o->tend : &o->idle) = v;
			break;
		}
		case 'l': o->lcm_in = optarg; break;
		case 'c': o->chan = optarg; break;
		case 'P': o->lcm_pub = optarg; break;
		case 'L': o->lcm_out = optarg; break;
		case 'C': o->chan_out = optarg; break;
		case 'o': o->out = optarg; break;
		case 'u': o->flush = 1; break;
		case 'v': o->verbose = 1; break;
		default: return tool_opt_end(ch, help, usage);
		}
	}
	if (optind + 1 < argc) { usage(stderr); return 2; }
	if (o->lcm_in && optind < argc) {
		fprintf(stderr, PROG ": give either FILE or -l URL\n");
		usage(stderr);
		return 2;
	}
	if (o->lcm_in) {
		msk_err e;
		if (msk_lcmio_check_input_url(o->lcm_in, &e)) { fprintf(stderr, PROG ": -l %s\n", e.msg); usage(stderr); return 2; }
	}
	if (!*o->chan || !*o->chan_out) { fprintf(stderr, PROG ": -c/-C: empty channel name\n"); usage(stderr); return 2; }
	if (o->calfile && o->win) { fprintf(stderr, PROG ": give either -s T0:T1 or -S FILE\n"); usage(stderr); return 2; }
	if (o->heading) {
		double fwd[3];
		if (heading_sensor(o->heading, NULL, fwd) < 0) {
			fprintf(stderr, PROG ": -H %s: expected SENSOR:AXIS with AXIS one of x, y, z, -x, -y, -z\n", o->heading);
			usage(stderr);
			return 2;
		}
	}
	o->in = optind < argc ? argv[optind] : "-";
	return 0;
}

static int axis_vec(const char *s, double v[3])
{
	int sg = 1;
	v[0] = v[1] = v[2] = 0;
	if (*s == '-') { sg = -1; s++; } else if (*s == '+') s++;
	if (s[0] < 'x' || s[0] > 'z' || s[1]) return -1;
	v[s[0] - 'x'] = sg;
	return 0;
}

/* ---- input: rows of time + per-sensor data ---- */
enum { MODE_QUAT = 0, MODE_RAW = 1 };

struct src {
	const char *file;
	msk_rd *rd;            /* streaming numeric reader, or */
	msk_tab *tab;          /* a whole .sto table of "w,x,y,z" cells */
	long row;              /* next tab row */
	FILE *fp;
	int mode, ns, tcol;
	char name[MAXS][MSK_NAME];
	int col[MAXS][9];      /* quat: 4 (tab: 1 cell); raw: g a m (m: -1 when absent) */
	double gscale[MAXS];   /* deg/s -> rad/s */
	double *rowbuf;
	long line;
	/* -l: msk_imu_t messages on LCM (file = "LCM <channel>", x.line = the
	 * message's number); the first is read at open to learn the sensors */
	msk_lcmio_rx *rx;
	double idle;               /* -W */
	struct sample *first;
};

struct sample { double t; double v[MAXS][9]; long line; };

static int finite_n(const double *v, int n)
{
	int k;
	for (k = 0; k < n; k++) if (!isfinite(v[k])) return 0;
	return 1;
}

static int sensor_of(struct src *s, const char *base)
{
	int i;
	for (i = 0; i < s->ns; i++) if (strcmp(s->name[i], base) == 0) return i;
	if (s->ns == MAXS) return -1;
	snprintf(s->name[s->ns], MSK_NAME, "%s", base);
	for (i = 0; i < 9; i++) s->col[s->ns][i] = -1;
	s->gscale[s->ns] = 1;
	return s->ns++;
}

static int src_open(struct src *s, const char *path, msk_err *err)
{
	int i, c, ncol;
	memset(s, 0, sizeof *s);
	s->file = strcmp(path, "-") ? path : "<stdin>";
	if (msk_table_format_for_name(path) != MSK_FMT_TSV) {
		int rc = msk_tab_read(path, &s->tab, err);
		if (rc) return rc;
		s->mode = MODE_QUAT;
		if (msk_tab_need(s->tab, "time", &s->tcol, err)) return MSK_ENOTFOUND;
		for (c = 0; c < s->tab->ncol; c++) {
			if (c == s->tcol) continue;
			if ((i = sensor_of(s, s->tab->name[c])) < 0)
				return msk_err_set(err, MSK_ERANGE, s->file, s->tab->hdr_line, 0, "more than %d sensors", MAXS);
			s->col[i][0] = c;
		}
		return 0;
	}
	s->fp = strcmp(path, "-") ? fopen(path, "r") : stdin;
	if (!s->fp) return msk_err_set(err, MSK_EIO, path, 0, 0, "%s", strerror(errno));
	{ int rc = msk_rd_open(s->fp, s->file, &s->rd, err); if (rc) return rc; }
	ncol = msk_rd_ncol(s->rd);
	s->rowbuf = calloc((size_t)ncol + 1, sizeof *s->rowbuf);
	if (!s->rowbuf) return MSK_ENOMEM;
	if ((s->tcol = msk_rd_col(s->rd, "time")) < 0)
		return msk_err_set(err, MSK_ENOTFOUND, s->file, 1, 0, "missing column 'time'");
	s->mode = -1;
	for (c = 0; c < ncol; c++) {
		const char *nm = msk_rd_name(s->rd, c), *dot = strrchr(nm, '.');
		if (dot && strcmp(dot, ".qw") == 0) s->mode = MODE_QUAT;
	}
	if (s->mode < 0) s->mode = MODE_RAW;
	for (c = 0; c < ncol; c++) {
		const char *nm = msk_rd_name(s->rd, c), *dot = strrchr(nm, '.');
		char base[MSK_NAME];
		static const char *const qk[] = { "qw", "qx", "qy", "qz" };
		static const char *const rk[] = { "gx", "gy", "gz", "ax", "ay", "az", "mx", "my", "mz" };
		int k, kk = -1;
		if (!dot || (size_t)(dot - nm) >= sizeof base) continue;
		if (s->mode == MODE_QUAT) { for (k = 0; k < 4; k++) if (!strcmp(dot + 1, qk[k])) kk = k; }
		else for (k = 0; k < 9; k++) if (!strcmp(dot + 1, rk[k])) kk = k;
		if (kk < 0) continue;
		memcpy(base, nm, (size_t)(dot - nm));
		base[dot - nm] = 0;
		if ((i = sensor_of(s, base)) < 0)
			return msk_err_set(err, MSK_ERANGE, s->file, 0, 0, "more than %d sensors", MAXS);
		s->col[i][kk] = c;
		if (kk < 3 && s->mode == MODE_RAW) {
			const char *u = msk_rd_unit(s->rd, c);
			if (u && strcmp(u, "deg/s") == 0) s->gscale[i] = MSK_RAD_PER_DEG;
		}
	}
	if (s->ns == 0)
		return msk_err_set(err, MSK_ENOTFOUND, s->file, 0, 0,
		                   "no sensor columns (<sensor>.qw qx qy qz, or <sensor>.gx gy gz ax ay az [mx my mz])");
	for (i = 0; i < s->ns; i++) {
		static const char *const qk[] = { "qw", "qx", "qy", "qz" };
		static const char *const rk[] = { "gx", "gy", "gz", "ax", "ay", "az", "mx", "my", "mz" };
		int need = s->mode == MODE_QUAT ? 4 : 6, k, nm = 0;
		for (k = 0; k < need; k++)
			if (s->col[i][k] < 0)
				return msk_err_set(err, MSK_ENOTFOUND, s->file, 0, 0, "missing column '%s.%s'", s->name[i],
				                   s->mode == MODE_QUAT ? qk[k] : rk[k]);
		if (s->mode == MODE_RAW) {
			for (k = 6; k < 9; k++) nm += s->col[i][k] >= 0;
			if (nm != 0 && nm != 3)
				for (k = 6; k < 9; k++)
					if (s->col[i][k] < 0)
						return msk_err_set(err, MSK_ENOTFOUND, s->file, 0, 0, "missing column '%s.%s'",
						                   s->name[i], rk[k]);
		}
	}
	return 0;
}

/* ---- -l: msk_imu_t messages ---- */

/* the message: check it against the first one, the sample into x */
static int take_imu(struct src *s, const msk_imu_t *msg, long no, struct sample *x, msk_err *err)
{
	int i, k;
	if (msg->n < 1 || msg->n > MAXS)
		return msk_err_set(err, MSK_ERANGE, s->file, no, 0, "%d sensors (expected 1 to %d)", (int)msg->n, MAXS);
	if (s->ns == 0) {           /* the first message: the sensors and the kind of input */
		int hq = 0, hr = 0;
		for (i = 0; i < msg->n; i++) {
			const char *nm = msg->name[i] ? msg->name[i] : "";
			if (!*nm || strlen(nm) >= MSK_NAME)
				return msk_err_set(err, MSK_EPARSE, s->file, no, 0, "sensor %d: bad name '%.40s'", i + 1, nm);
			for (k = 0; k < i; k++)
				if (!strcmp(s->name[k], nm))
					return msk_err_set(err, MSK_EPARSE, s->file, no, 0, "sensor '%s' appears twice", nm);
			snprintf(s->name[i], MSK_NAME, "%s", nm);
			for (k = 0; k < 9; k++) s->col[i][k] = -1;
			s->gscale[i] = 1;
			hq |= finite_n(msg->q[i], 4);
			hr |= finite_n(msg->gyro[i], 3) && finite_n(msg->accel[i], 3);
		}
		if (!hq && !hr)
			return msk_err_set(err, MSK_EPARSE, s->file, no, 0,
			                   "the first message has no sensor with an orientation q or with gyro and accel");
		s->mode = hq ? MODE_QUAT : MODE_RAW;
		s->ns = msg->n;
	} else {
		if (msg->n != s->ns)
			return msk_err_set(err, MSK_EPARSE, s->file, no, 0, "%d sensors; the first message had %d",
			                   (int)msg->n, s->ns);
		for (i = 0; i < s->ns; i++)
			if (!msg->name[i] || strcmp(msg->name[i], s->name[i]))
				return msk_err_set(err, MSK_EPARSE, s->file, no, 0,
				                   "sensor %d is '%.40s'; the first message had '%s'", i + 1,
				                   msg->name[i] ? msg->name[i] : "", s->name[i]);
	}
	x->t = msg->t;
	x->line = no;
	for (i = 0; i < s->ns; i++) {
		double *v = x->v[i];
		if (s->mode == MODE_QUAT) {
			for (k = 0; k < 4; k++) v[k] = msg->q[i][k];
			for (k = 4; k < 9; k++) v[k] = NAN;
		} else
			for (k = 0; k < 3; k++) {
				v[k] = msg->gyro[i][k];
				v[3 + k] = msg->accel[i][k];
				v[6 + k] = msg->mag[i][k];
			}
	}
	return 0;
}

/* -l: the next message, decoded and checked, into x: 1, 0 at the end of the
 * input (the log's end, or -W s without a message), or MSK_E* */
static int lcm_read(struct src *s, struct sample *x, msk_err *err)
{
	msk_imu_t msg;
	const void *d;
	size_t n;
	int rc = msk_lcmio_rx_next(s->rx, s->idle, &d, &n, err);
	if (rc <= 0) return rc;
	if ((rc = msk_lcmio_decode_imu(d, n, MAXS, &msg, err))) { msk_lcmio_rx_place(s->rx, err); return rc; }
	rc = take_imu(s, &msg, msk_lcmio_rx_number(s->rx), x, err);
	msk_lcmio_free_imu(&msg);
	return rc ? rc : 1;
}

/* -l: open the URL and read the first message (it names the sensors) */
static int src_open_lcm(struct src *s, const struct opts *o, msk_err *err)
{
	int rc;
	memset(s, 0, sizeof *s);
	s->tcol = -1;
	s->idle = o->idle;
	s->file = "LCM";
	if ((rc = msk_lcmio_rx_open(o->lcm_in, o->chan, &s->rx, err))) return rc;
	s->file = msk_lcmio_rx_label(s->rx);
	if (!(s->first = malloc(sizeof *s->first))) return MSK_ENOMEM;
	if ((rc = lcm_read(s, s->first, err)) < 0) return rc;
	if (rc == 0) return msk_err_set(err, MSK_ENOTFOUND, s->file, 0, 0, "no msk_imu_t message within %g s (-W)", s->idle);
	return 0;
}

/* -l: the next sample: 1, 0 at the end, or MSK_E* */
static int lcm_next(struct src *s, struct sample *x, msk_err *err)
{
	if (s->first) {
		*x = *s->first;
		free(s->first);
		s->first = NULL;
		return 1;
	}
	return lcm_read(s, x, err);
}

/* -P: one input sample as msk_imu_t (raw gyroscope in rad/s) */
static int publish_sample(lcm_t *l, const char *chan, const struct src *s, const struct sample *x)
{
	double qa[MAXS][4], ga[MAXS][3], aa[MAXS][3], ma[MAXS][3];
	double *qp[MAXS], *gp[MAXS], *ap[MAXS], *mp[MAXS];
	char *nm[MAXS];
	msk_imu_t msg;
	struct timeval tv;
	int i, k;
	for (i = 0; i < s->ns; i++) {
		const double *v = x->v[i];
		for (k = 0; k < 4; k++) qa[i][k] = s->mode == MODE_QUAT ? v[k] : NAN;
		for (k = 0; k < 3; k++) {
			ga[i][k] = s->mode == MODE_RAW ? v[k] : NAN;
			aa[i][k] = s->mode == MODE_RAW ? v[3 + k] : NAN;
			ma[i][k] = s->mode == MODE_RAW ? v[6 + k] : NAN;
		}
		qp[i] = qa[i]; gp[i] = ga[i]; ap[i] = aa[i]; mp[i] = ma[i];
		nm[i] = (char *)s->name[i];
	}
	gettimeofday(&tv, NULL);
	memset(&msg, 0, sizeof msg);
	msg.utime = (int64_t)tv.tv_sec * 1000000 + tv.tv_usec;
	msg.t = x->t;
	msg.n = s->ns;
	msg.name = nm;
	msg.q = qp;
	msg.gyro = gp;
	msg.accel = ap;
	msg.mag = mp;
	return msk_imu_t_publish(l, chan, &msg);
}

static void src_close(struct src *s)
{
	msk_lcmio_rx_free(s->rx);
	free(s->first);
	msk_rd_free(s->rd);
	msk_tab_free(s->tab);
	if (s->fp && s->fp != stdin) fclose(s->fp);
	free(s->rowbuf);
}

/* next sample: 1, 0 at end, or MSK_E*; checks unit quaternions */
static int src_next(struct src *s, struct sample *x, msk_err *err)
{
	int i, k;
	if (s->rx) {
		int rc = lcm_next(s, x, err);
		if (rc <= 0) return rc;
	} else if (s->tab) {
		double v;
		if (s->row >= s->tab->nrow) return 0;
		x->line = s->tab->line[s->row];
		if (msk_tab_num(s->tab, s->row, s->tcol, 0, &v, err)) return MSK_EPARSE;
		x->t = v;
		for (i = 0; i < s->ns; i++) {
			const char *c = msk_tab_str(s->tab, s->row, s->col[i][0]);
			if (msk_imu_quat_cell(c, x->v[i]))
				return msk_err_set(err, MSK_EPARSE, s->file, x->line, s->col[i][0] + 1,
				                   "column '%s': expected a quaternion 'w,x,y,z', found '%s'", s->name[i], c ? c : "");
		}
		s->row++;
	} else {
		int rc = msk_rd_next(s->rd, s->rowbuf, err);
		if (rc <= 0) return rc;
		x->line = msk_rd_line(s->rd);
		x->t = s->rowbuf[s->tcol];
		for (i = 0; i < s->ns; i++)
			for (k = 0; k < 9; k++) {
				int c = s->col[i][k];
				x->v[i][k] = c >= 0 ? s->rowbuf[c] : NAN;
				if (k < 3 && s->mode == MODE_RAW) x->v[i][k] *= s->gscale[i];
			}
	}
	if (!isfinite(x->t))
		return msk_err_set(err, MSK_EPARSE, s->file, x->line, s->tcol + 1, "time is not a number");
	if (s->mode == MODE_QUAT)
		for (i = 0; i < s->ns; i++) {
			double *q = x->v[i], n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
			if (isnan(n)) continue;
			if (fabs(n - 1) > 1e-3)
				return msk_err_set(err, MSK_ERANGE, s->file, x->line, (s->tab ? s->col[i][0] : s->col[i][0]) + 1,
				                   "sensor '%s': quaternion norm %.6g is not 1 (off by more than 1e-3)", s->name[i], n);
			msk_quat_normalize(q);
		}
	return 1;
}

/* ---- output ---- */
struct outp {
	msk_wr *w;
	lcm_t *lcm;
	const char *chan;
	const msk_model *m;
	int nc, *coord;
	double *row, *qprev, tprev;
	int have_prev, pubfail;   /* pubfail: -L publishing failed at tprev */
	char **cname;
	/* -n: the whole record */
	double *allt, *allq, *allR;
	long nall, acap;
};

static int emit(struct outp *o, double t, const double *q)
{
	int k;
	o->row[0] = t;
	for (k = 0; k < o->nc; k++) o->row[1 + k] = q[o->coord[k]] / MSK_RAD_PER_DEG;
	if (msk_wr_row(o->w, o->row)) return MSK_EIO;
	if (o->lcm) {
		double *qq = malloc(sizeof *qq * (size_t)o->nc), *qd = malloc(sizeof *qd * (size_t)o->nc);
		int rc;
		if (!qq || !qd) { free(qq); free(qd); return MSK_ENOMEM; }
		for (k = 0; k < o->nc; k++) {
			qq[k] = q[o->coord[k]];
			qd[k] = o->have_prev && t > o->tprev ? (qq[k] - o->qprev[k]) / (t - o->tprev) : 0;
		}
		rc = msk_lcmio_publish_state(o->lcm, o->chan, o->m, t, o->nc, o->coord, qq, qd, 0, NULL, NULL, NULL);
		memcpy(o->qprev, qq, sizeof *qq * (size_t)o->nc);
		o->tprev = t;
		o->have_prev = 1;
		free(qq); free(qd);
		if (rc) { o->pubfail = 1; return rc; }
	}
	return 0;
}

static int cmpd(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

/* solve one sample (orientations in v[i][0..3]) and emit or keep it */
static int handle(struct outp *o, msk_imu *im, const struct sample *x, int ns, double *q, int norm, int evs)
{
	double qs[4 * MAXS];
	int i;
	for (i = 0; i < ns; i++) memcpy(qs + 4 * i, x->v[i], 4 * sizeof(double));
	msk_imu_solve(im, qs, q);
	if (!norm) return emit(o, x->t, q);
	if (o->nall == o->acap) {
		long c2 = o->acap ? 2 * o->acap : 1024;
		double *a = realloc(o->allt, sizeof *a * (size_t)c2), *b, *c;
		if (a) o->allt = a;
		b = realloc(o->allq, sizeof *b * (size_t)c2 * (size_t)o->nc);
		if (b) o->allq = b;
		c = realloc(o->allR, sizeof *c * (size_t)c2 * 9);
		if (c) o->allR = c;
		if (!a || !b || !c) return MSK_ENOMEM;
		o->acap = c2;
	}
	o->allt[o->nall] = x->t;
	for (i = 0; i < o->nc; i++) o->allq[o->nall * o->nc + i] = q[o->coord[i]];
	msk_imu_segment(im, evs, qs + 4 * evs, o->allR + 9 * o->nall);
	o->nall++;
	return 0;
}

/* -n: heel strikes from the event segment's sagittal angular velocity
 * (msk_imu_sagittal_rate), then 101 rows per cycle, angles linear in time
 * (msk_gait_cycles_linear) */
static int cycles(struct outp *o, int verbose)
{
	long n = o->nall, nh, j;
	double *w = malloc(sizeof *w * (size_t)(n + 1)), *hs = malloc(sizeof *hs * (size_t)(n + 1));
	double *row = malloc(sizeof *row * (size_t)(o->nc + 3)), *tau = NULL, *y = NULL;
	int rc = 0, c, p;
	if (!w || !hs || !row) { rc = MSK_ENOMEM; goto done; }
	if ((rc = msk_imu_sagittal_rate(o->allt, o->allR, n, w))) goto done;
	nh = msk_imu_heel_strikes(o->allt, w, n, 0.5, hs, n);
	if (nh < 0) { rc = (int)nh; goto done; }
	if (verbose) fprintf(stderr, PROG ": %ld heel strikes\n", nh);
	if (nh < 2) { rc = MSK_ENOTFOUND; goto done; }
	tau = malloc(sizeof *tau * (size_t)(nh - 1) * 101);
	y = malloc(sizeof *y * (size_t)(nh - 1) * 101 * (size_t)o->nc);
	if (!tau || !y) { rc = MSK_ENOMEM; goto done; }
	if ((rc = msk_gait_cycles_linear(o->allt, o->allq, n, o->nc, hs, (int)nh, 101, tau, y))) goto done;
	for (j = 0; j + 1 < nh; j++)
		for (p = 0; p <= 100; p++) {
			size_t k = (size_t)j * 101 + (size_t)p;
			row[0] = (double)(j + 1);
			row[1] = p;
			row[2] = tau[k];
			for (c = 0; c < o->nc; c++) row[3 + c] = y[k * (size_t)o->nc + (size_t)c] / MSK_RAD_PER_DEG;
			if (msk_wr_row(o->w, row)) { rc = MSK_EIO; goto done; }
		}
done:
	free(w); free(hs); free(row); free(tau); free(y);
	return rc;
}

/* -H SENSOR:AXIS: the sensor's index in in (-1 for none, or when in is
 * NULL: 0 if the form and the axis are right) and the axis into fwd */
static int heading_sensor(const char *h, const struct src *in, double fwd[3])
{
	char nm[MSK_NAME];
	const char *c = strrchr(h, ':');
	size_t l = c ? (size_t)(c - h) : 0;
	int i, hs = -1;
	if (!c || l == 0 || l >= sizeof nm || axis_vec(c + 1, fwd)) return -1;
	if (!in) return 0;
	memcpy(nm, h, l); nm[l] = 0;
	for (i = 0; i < in->ns; i++) if (!strcmp(in->name[i], nm)) hs = i;
	return hs;
}

/* calibration on the buffered window: gyro bias (raw), the filter over the
 * buffer, mean orientations, heading, offsets */
static int calibrate(const struct opts *o, struct src *in, msk_imu *im, const msk_model *m, msk_ahrs *f,
                     struct sample *buf, long nbuf, double t0, double t1, const double *qcal, int *ret)
{
	double qs[4 * MAXS], Wg[9], up[3], fwd[3] = { 1, 0, 0 };
	long nw = 0, k;
	int i, hs = 0, ns = in->ns;
	if (o->calfile) {              /* -S: the orientations of a calibration file */
		const char *names[MAXS];
		msk_msgs w = { 0 };
		msk_err e;
		int rc;
		if (in->mode == MODE_RAW) {
			fprintf(stderr, PROG ": -S %s: a calibration file needs orientation input (quaternions); "
			        "raw samples calibrate on a still window (-s)\n", o->calfile);
			return 1;
		}
		for (i = 0; i < ns; i++) names[i] = in->name[i];
		memset(&e, 0, sizeof e);
		rc = msk_imu_read_placement(o->calfile, ns, names, qs, &w, &e);
		tool_warnings(&w);
		if (rc) {
			char msg[1400];
			msk_err_format(&e, msg, sizeof msg);
			fprintf(stderr, PROG ": %s\n", msg);
			return 1;
		}
		goto heading;
	}
	for (k = 0; k < nbuf; k++) if (buf[k].t >= t0 && buf[k].t <= t1) nw++;
	if (nw == 0) { fprintf(stderr, PROG ": %s: no samples in the calibration window %g:%g s\n", in->file, t0, t1); return 1; }
	for (i = 0; i < ns; i++) {
		double *qw = malloc(sizeof *qw * 4 * (size_t)nw);
		long j = 0;
		if (!qw) return 1;
		if (in->mode == MODE_RAW) {
			int a;
			double gb[3] = { 0, 0, 0 };
			long ng = 0;
			for (k = 0; k < nbuf; k++)
				if (buf[k].t >= t0 && buf[k].t <= t1 && isfinite(buf[k].v[i][0])) {
					for (a = 0; a < 3; a++) gb[a] += buf[k].v[i][a];
					ng++;
				}
			if (ng) for (a = 0; a < 3; a++) f[i].wb[a] = gb[a] / ng;
			for (k = 0; k < nbuf; k++) {
				double *v = buf[k].v[i];
				if (!f[i].aligned) msk_ahrs_align(&f[i], v + 3, v + 6);
				else msk_ahrs_update(&f[i], v, v + 3, v + 6, buf[k].t - buf[k - 1].t);
				if (f[i].aligned) memcpy(v, f[i].q, sizeof f[i].q);   /* the orientation goes to v[0..3] */
				else v[0] = v[1] = v[2] = v[3] = NAN;
			}
		}
		for (k = 0; k < nbuf; k++)
			if (buf[k].t >= t0 && buf[k].t <= t1 && isfinite(buf[k].v[i][0]))
				memcpy(qw + 4 * j++, buf[k].v[i], 4 * sizeof *qw);
		if (j == 0 || msk_quat_mean(qw, j, qs + 4 * i)) {
			free(qw);
			fprintf(stderr, PROG ": %s: sensor '%s' has no valid sample in the calibration window\n", in->file, in->name[i]);
			return 1;
		}
		free(qw);
	}
heading:
	axis_vec(o->up, up);
	for (i = 0; i < ns; i++) if (msk_imu_body(im, i) == msk_model_body(m, "pelvis")) hs = i;
	if (o->heading) {
		if ((hs = heading_sensor(o->heading, in, fwd)) < 0) {
			fprintf(stderr, PROG ": -H %s: expected SENSOR:AXIS with a sensor of %s\n", o->heading, in->file);
			*ret = 2;
			return 1;
		}
	}
	if (o->has_rot) {              /* -O: OpenSense's sensor_to_opensim_rotations */
		double S[9];
		msk_rot_space_xyz(o->rot, S);
		msk_imu_heading_from(qs + 4 * hs, fwd, S, Wg);
	} else msk_imu_heading(qs + 4 * hs, fwd, up, Wg);
	if (msk_imu_calibrate(im, qs, qcal, Wg)) {
		fprintf(stderr, PROG ": %s: calibration failed (a zero orientation)\n", o->calfile ? o->calfile : in->file);
		return 1;
	}
	return 0;
}

/* the sensor for heel strikes (-e, or the tibia sensor of side -x); -1 for
 * none, -2 (message printed) when -n needs one and there is none */
static int event_sensor(const struct opts *o, const msk_model *m, const msk_imu *im, int ns)
{
	char tb[16];
	int want, i, evs = -1;
	snprintf(tb, sizeof tb, "tibia_%c", o->side);
	want = o->events ? msk_imu_sensor_body(m, o->events, o->side) : msk_model_body(m, tb);
	for (i = 0; i < ns; i++) if (msk_imu_body(im, i) == want && want >= 0) evs = i;
	if (o->norm && evs < 0) {
		fprintf(stderr, PROG ": -n: no %s sensor for heel strikes%s\n", o->events ? o->events : tb,
		        o->events ? "" : " (use -e SENSOR)");
		return -2;
	}
	return evs;
}

/* the output table: labels, format by the -o name, provenance; 0 or 1 */
static int out_table(const struct opts *o, struct outp *op, const struct src *in, FILE *out)
{
	int fmt, nc = op->nc + 1 + (o->norm ? 2 : 0), j = 0, k;
	const char **lab = calloc((size_t)nc, sizeof *lab);
	char (*lb)[MSK_NAME + 16] = calloc((size_t)nc, sizeof *lb), msg[1400];
	if (!lab || !lb) { free(lab); free(lb); return 1; }
	fmt = msk_table_format_for_name(o->out);
	if (o->norm) { snprintf(lb[j++], sizeof lb[0], "cycle"); snprintf(lb[j++], sizeof lb[0], "gait_cycle[%%]"); }
	snprintf(lb[j++], sizeof lb[0], "time[s]");
	for (k = 0; k < op->nc; k++) snprintf(lb[j++], sizeof lb[0], "%s[deg]", op->cname[k]);
	for (j = 0; j < nc; j++) lab[j] = lb[j];
	op->w = msk_wr_new(out, fmt, nc, lab, 1);
	free(lab); free(lb);
	if (!op->w) return 1;
	if (o->flush) msk_wr_flush_each(op->w, 1);
	snprintf(msg, sizeof msg, "imu2angles -m %s: %s input, %d sensors; joint angles by least squares on the model's joints",
	         o->model, in->mode == MODE_RAW ? "raw 9-axis (Madgwick MARG)" : "quaternion", in->ns);
	msk_wr_comment(op->w, msg);
	if (o->norm) msk_wr_comment(op->w, "cycles between heel strikes (shank sagittal angular velocity, terminal-swing zero crossing)");
	return 0;
}

/* the median of the first NDT sample intervals of the buffer, and no gap of
 * more than 5 of them in it; 0 or MSK_ERANGE (err: the place) */
static int median_dt(const struct src *in, const struct sample *buf, long nbuf, double *mdt, msk_err *err)
{
	double d[NDT];
	int nd = 0;
	long k;
	for (k = 1; k < nbuf && nd < NDT; k++) d[nd++] = buf[k].t - buf[k - 1].t;
	qsort(d, (size_t)nd, sizeof *d, cmpd);
	*mdt = d[nd / 2];
	for (k = 1; k < nbuf; k++)
		if (buf[k].t - buf[k - 1].t > 5 * *mdt)
			return msk_err_set(err, MSK_ERANGE, in->file, buf[k].line, in->tcol + 1,
			                   "time gap of %.6g s after %.10g (more than 5 x the median interval %.6g s)",
			                   buf[k].t - buf[k - 1].t, buf[k - 1].t, *mdt);
	return 0;
}

/* ---- the run: its state, set-up, loop and clean-up ---- */
struct run {
	struct opts o;
	struct src in;
	struct outp op;
	msk_model *m;
	msk_imu *im;
	msk_err err;
	msk_afile af;
	msk_ahrs f[MAXS];
	FILE *out;
	lcm_t *pub;
	struct sample *buf;
	long nbuf, cap, nout;
	int ret, opened, calibrated, ns, evs, stop;
	double *q, *qcal, t0, t1, mdt, tlast;
};

/* how a step ended: on, or to the exit with the message printed (R_OUT),
 * the message in err (R_FAIL), or the code rc of a row (R_HFAIL) */
enum { R_ON = 0, R_OUT, R_FAIL, R_HFAIL };

/* -s and -w, checked before anything is read; 0 or 2 */
static int check_window(struct run *r)
{
	double v[3];
	r->t0 = r->t1 = NAN;
	if (r->o.win) {
		char *e1, *e2;
		r->t0 = strtod(r->o.win, &e1);
		if (e1 == r->o.win || *e1 != ':' || (r->t1 = strtod(e1 + 1, &e2), e2 == e1 + 1 || *e2) || !(r->t1 > r->t0)) {
			fprintf(stderr, PROG ": -s: expected T0:T1 with T1 > T0, found '%s'\n", r->o.win);
			usage(stderr);
			return 2;
		}
	}
	if (axis_vec(r->o.up, v)) { fprintf(stderr, PROG ": -w: expected x, y, z, -x, -y or -z\n"); usage(stderr); return 2; }
	return 0;
}

/* the model, the input, the solver, the calibration pose, the output table
 * and the LCM publishers */
static int setup(struct run *r)
{
	const struct opts *o = &r->o;
	struct outp *op = &r->op;
	const char *names[MAXS];
	char msg[1400];
	int rc, i;
	long k;
	if ((rc = msk_model_open(o->model, &r->m, &r->err))) return R_FAIL;
	if ((rc = o->lcm_in ? src_open_lcm(&r->in, o, &r->err) : src_open(&r->in, o->in, &r->err))) return R_FAIL;
	r->ns = r->in.ns;
	for (i = 0; i < r->ns; i++) names[i] = r->in.name[i];
	if ((rc = msk_imu_new(r->m, r->ns, names, o->side, &r->im, &r->err))) {
		msk_err_format(&r->err, msg, sizeof msg);
		fprintf(stderr, PROG ": %s: %s\n", r->in.file, msg);
		return R_OUT;
	}
	msk_imu_set_bounded(r->im, !o->unbounded);
	r->q = calloc((size_t)r->m->ncoord, sizeof *r->q);
	r->qcal = calloc((size_t)r->m->ncoord, sizeof *r->qcal);
	if (!r->q || !r->qcal) return R_OUT;
	msk_model_default_q(r->m, r->qcal);
	if (o->pose && (rc = tool_pose(r->m, o->pose, r->qcal, 0, 'p'))) { r->ret = rc; return R_OUT; }
	if ((r->evs = event_sensor(o, r->m, r->im, r->ns)) == -2) return R_OUT;
	for (i = 0; i < r->ns; i++) msk_ahrs_init(&r->f[i], o->beta, o->zeta);
	op->m = r->m;
	op->nc = msk_imu_ncoord(r->im);
	op->coord = calloc((size_t)op->nc, sizeof *op->coord);
	op->row = calloc((size_t)op->nc + 3, sizeof *op->row);
	op->qprev = calloc((size_t)op->nc, sizeof *op->qprev);
	op->cname = calloc((size_t)op->nc, sizeof *op->cname);
	if (!op->coord || !op->row || !op->qprev || !op->cname) return R_OUT;
	for (k = 0; k < op->nc; k++) { op->coord[k] = msk_imu_coord(r->im, (int)k); op->cname[k] = r->m->coord[op->coord[k]].name; }
	if (o->heading) {
		/* -H names one of the input's sensors: checked before any output */
		double fwd[3];
		if (heading_sensor(o->heading, &r->in, fwd) < 0) {
			fprintf(stderr, PROG ": -H %s: expected SENSOR:AXIS with a sensor of %s\n", o->heading, r->in.file);
			r->ret = 2;
			return R_OUT;
		}
	}
	if (o->out) {
		if (msk_afile_open(&r->af, o->out, &r->err)) return R_FAIL;
		r->out = r->af.fp;
		r->opened = 1;
	}
	op->chan = o->chan_out;
	if (o->lcm_out && !(op->lcm = lcm_create(o->lcm_out))) {
		fprintf(stderr, PROG ": -L %s: cannot open LCM\n", o->lcm_out);
		return R_OUT;
	}
	if (o->lcm_pub && !(r->pub = lcm_create(o->lcm_pub))) {
		fprintf(stderr, PROG ": -P %s: cannot open LCM\n", o->lcm_pub);
		return R_OUT;
	}
	return out_table(o, op, &r->in, r->out) ? R_OUT : R_ON;
}

/* a new sample: its time after the last, no gap once calibrated, the
 * default window from the first one; published with -P */
static int take(struct run *r, const struct sample *x)
{
	if (r->nbuf + r->nout > 0 && !(x->t > r->tlast)) {
		msk_err_set(&r->err, MSK_EPARSE, r->in.file, x->line, r->in.tcol + 1,
		            "time %.10g is not after the previous %.10g", x->t, r->tlast);
		return R_FAIL;
	}
	if (r->calibrated && x->t - r->tlast > 5 * r->mdt) {
		msk_err_set(&r->err, MSK_ERANGE, r->in.file, x->line, r->in.tcol + 1,
		            "time gap of %.6g s after %.10g (more than 5 x the median interval %.6g s)",
		            x->t - r->tlast, r->tlast, r->mdt);
		return R_FAIL;
	}
	if (isnan(r->t0)) { r->t0 = x->t; r->t1 = x->t + 1.0; }
	if (r->pub && publish_sample(r->pub, r->o.chan, &r->in, x)) {
		fprintf(stderr, PROG ": -P %s: LCM publish failed at t = %.10g s\n", r->o.lcm_pub, x->t);
		return R_OUT;
	}
	return R_ON;
}

/* after calibration: filter (raw input), solve and emit one sample */
static int stream(struct run *r, struct sample *x, int *rc)
{
	int i, hr;
	if (r->in.mode == MODE_RAW)
		for (i = 0; i < r->ns; i++) {
			msk_ahrs_update(&r->f[i], x->v[i], x->v[i] + 3, x->v[i] + 6, x->t - r->tlast);
			memcpy(x->v[i], r->f[i].q, sizeof r->f[i].q);
		}
	r->tlast = x->t;
	if ((hr = handle(&r->op, r->im, x, r->ns, r->q, r->o.norm, r->evs))) { *rc = hr; return R_HFAIL; }
	r->nout++;
	return R_ON;
}

/* before calibration: keep the sample; 1 when the window is complete */
static int keep(struct run *r, const struct sample *x, int *full)
{
	r->tlast = x->t;
	if (r->nbuf == r->cap) {
		long nc2 = r->cap ? 2 * r->cap : 256;
		struct sample *nb = realloc(r->buf, sizeof *nb * (size_t)nc2);
		if (!nb) return R_OUT;
		r->buf = nb; r->cap = nc2;
	}
	r->buf[r->nbuf++] = *x;
	*full = x->t > r->t1 && r->nbuf > NDT;
	return R_ON;
}

/* the window is in: median interval and gaps, calibration, then the
 * buffered samples solved and emitted */
static int calibrate_buffer(struct run *r, int *rc)
{
	long k;
	if (r->nbuf < 2) { fprintf(stderr, PROG ": %s: fewer than 2 samples\n", r->in.file); return R_OUT; }
	if (median_dt(&r->in, r->buf, r->nbuf, &r->mdt, &r->err)) return R_FAIL;
	if (calibrate(&r->o, &r->in, r->im, r->m, r->f, r->buf, r->nbuf, r->t0, r->t1, r->qcal, &r->ret)) return R_OUT;
	r->calibrated = 1;
	for (k = 0; k < r->nbuf; k++) {
		int hr = handle(&r->op, r->im, &r->buf[k], r->ns, r->q, r->o.norm, r->evs);
		if (hr) { *rc = hr; return R_HFAIL; }   /* *rc (the input's state) only on failure */
		r->nout++;
	}
	r->nbuf = 0;
	return R_ON;
}

/* the loop: buffer the calibration window, calibrate, then stream; -n
 * writes the cycles at the end */
static int run_loop(struct run *r, int *rc)
{
	struct sample x;
	int s, full;
	for (;;) {
		*rc = r->stop ? 0 : src_next(&r->in, &x, &r->err);
		if (*rc < 0) return R_FAIL;
		if (*rc == 1 && x.t > r->o.tend) *rc = 0;        /* -t: a sample past END ends the input */
		if (*rc == 1 && x.t >= r->o.tend) r->stop = 1;   /* -t: END reached, read no further */
		if (*rc == 1 && (s = take(r, &x))) return s;
		if (r->calibrated) {
			if (*rc == 0) break;
			if ((s = stream(r, &x, rc))) return s;
			continue;
		}
		if (*rc == 1) {
			if ((s = keep(r, &x, &full))) return s;
			if (!full) continue;
		}
		if ((s = calibrate_buffer(r, rc))) return s;
		if (*rc == 0) break;
	}
	if (r->o.verbose && r->in.rx)
		fprintf(stderr, PROG ": %s: %ld messages, %s\n", r->in.file, msk_lcmio_rx_number(r->in.rx),
		        r->stop ? "-t reached" : msk_lcmio_rx_end(r->in.rx) == MSK_LCMIO_LOG_END ? "end of the log" : "no message for -W s");
	if (r->o.norm && (*rc = cycles(&r->op, r->o.verbose))) return R_HFAIL;
	r->ret = 0;
	return R_ON;
}

/* the message of how the run ended */
static void report(const struct run *r, int how, int rc)
{
	char msg[1400];
	if (how == R_HFAIL) {
		if (r->op.pubfail) fprintf(stderr, PROG ": -L %s: LCM publish failed at t = %.10g s\n", r->o.lcm_out, r->op.tprev);
		else if (rc == MSK_EIO) fprintf(stderr, PROG ": write error\n");
		else if (rc == MSK_ENOTFOUND) fprintf(stderr, PROG ": %s: -n: fewer than two heel strikes found on sensor '%s'\n", r->in.file, r->in.name[r->evs]);
		else fprintf(stderr, PROG ": %s\n", msk_strerror(rc));
	} else if (how == R_FAIL) {
		msk_err_format(&r->err, msg, sizeof msg);
		fprintf(stderr, PROG ": %s\n", msg);
	}
}

/* close the table and commit (or drop) the output file; release it all;
 * the exit status */
static int finish(struct run *r)
{
	struct outp *op = &r->op;
	char msg[1400];
	int ret = r->ret;
	if (op->w) { if (msk_wr_close(op->w) && ret == 0) { fprintf(stderr, PROG ": write error: %s\n", strerror(errno)); ret = 1; } }
	if (r->opened) {
		if (ret == 0) {
			if (msk_afile_commit(&r->af, &r->err)) { msk_err_format(&r->err, msg, sizeof msg); fprintf(stderr, PROG ": %s\n", msg); ret = 1; }
		} else msk_afile_abort(&r->af);
	}
	ret = tool_stdout_close(ret);
	if (op->lcm) lcm_destroy(op->lcm);
	if (r->pub) lcm_destroy(r->pub);
	free(op->coord); free(op->row); free(op->qprev); free(op->cname);
	free(r->buf); free(r->q); free(r->qcal); free(op->allt); free(op->allq); free(op->allR);
	src_close(&r->in);
	msk_imu_free(r->im);
	msk_model_free(r->m);
	return ret;
}

int main(int argc, char **argv)
{
	static struct run r;   /* static: the filters and buffers are large */
	int rc = 0, how;

	r.out = stdout;
	r.ret = 1;
	r.evs = -1;
	r.mdt = r.tlast = NAN;
	msk_prov_set(argc, argv);
	tool_signals();
	if ((rc = parse(argc, argv, &r.o))) return rc;
	if ((rc = check_window(&r))) return rc;
	how = setup(&r);
	if (how == R_ON) how = run_loop(&r, &rc);
	report(&r, how, rc);
	return finish(&r);
}
