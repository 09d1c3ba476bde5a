/* SPDX-License-Identifier: BSD-2-Clause */
/*
 * mskview -- see the model move: a motion as one self-contained HTML page
 * (three.js inside), a still image of one frame through headless Chromium,
 * or a live page served on 127.0.0.1 that shows msk_state_t as it arrives.
 *
 *   mskview [-m MODEL] [-o FILE.html] [MOTION]
 *   mskview [-m MODEL] -i FRAME [-W WxH] -o FILE.png [MOTION]
 *   mskview [-m MODEL] -b BODIES [MOTION]
 *   mskview [-m MODEL] -l URL [-c CHAN] [-a ADDR] [-P PORT] [-f HZ] [-Z SEC]
 *
 * Every position in the page comes from lib/view.c (msk_kin_poses,
 * msk_path_eval: the code simulate uses).
 */
#include "msk.h"
#include "msk_view.h"
#include "msk_lcmio.h"

#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define PROG "mskview"
#include "tool.h"

extern char **environ;

struct opts {
	const char *model, *out, *motion, *bodies, *url, *chan, *addr, *title, *scene;
	long frame;
	int width, height, port, quiet, verbose, f32;
	double rate, linger;
};

static void usage(FILE *fp)
{
	fputs("usage: mskview [-m MODEL] [-G SCENE] [-F] [-o FILE.html] [MOTION]\n"
	      "       mskview [-m MODEL] -i FRAME [-W WxH] -o FILE.png [MOTION]\n"
	      "       mskview [-m MODEL] -b BODY,... [MOTION]\n"
	      "       mskview [-m MODEL] -l URL [-c CHAN] [-a ADDR] [-P PORT] [-f HZ] [-Z SEC] [-G SCENE]\n", fp);
}

static void help(void)
{
	usage(stdout);
	fputs("\nThe model in a web browser: a motion as one HTML page that plays offline (three.js,\n"
	      "the frames and the player inside it), a still image of one frame, or a page served\n"
	      "live that shows each msk_state_t as it arrives (Server-Sent Events).  Body poses and\n"
	      "muscle paths are the library's kinematics, the code simulate uses.\n\n"
	      "  MOTION     kinematics (simulate, imu2angles, gaitfit; TSV or .mot/.sto) [stdin]\n"
	      "  -m MODEL   model name, .msk file, table folder or .osim file [default]\n"
	      "  -o FILE    the page (.html) or, with -i, the image (.png) [stdout: the page]\n"
	      "  -i FRAME   a PNG of frame FRAME (0-based; -1 the last) through headless Chromium\n"
	      "  -W WxH     image size in pixels [1000x800]\n"
	      "  -b LIST    print the ground position of these bodies' origins at every frame\n"
	      "             (TSV, m) instead of a page\n"
	      "  -T TITLE   page title [the motion's file name]\n"
	      "  -G SCENE   draw this ground scene (simulate -G's table: floor plane, boxes)\n"
	      "  -F         path points as float32 (a page about 3x larger) [packed: 16-bit\n"
	      "             codes, deflated; within half a step, about 0.01 mm]\n"
	      "  -l URL     live: read msk_state_t from this LCM URL and serve the page\n"
	      "  -c CHAN    LCM channel [MSK_STATE]\n"
	      "  -a ADDR    live: address to serve on [127.0.0.1]\n"
	      "  -P PORT    live: port [8765]\n"
	      "  -f HZ      live: display rate, states beyond it are thinned [60] (was -r)\n"
	      "  -Z SEC     live: stop SEC wall-clock seconds after the input ended (0: at once) [-1: keep serving] (was -t)\n"
	      "  -q quiet;  -v verbose;  -h help;  -V version\n\n"
	      "environment: MSK_THREE_JS (three.min.js), MSK_CHROMIUM (the browser for -i)\n\n"
	      "example (the paper's Fig. 15 run, its page and its final posture):\n"
	      "  fesgen -g hip-flexion | simulate > run.tsv\n"
	      "  mskview -o run.html run.tsv && mskview -i -1 -o pose.png run.tsv\n", stdout);
}

static int report(const msk_err *e)
{
	char buf[900];
	msk_err_format(e, buf, sizeof buf);
	fprintf(stderr, PROG ": %s\n", buf);
	return e->msg[0] && strstr(e->msg, "out of memory") ? 1 : 1;
}

static int parse(int argc, char **argv, struct opts *o)
{
	int ch;
	double v;
	memset(o, 0, sizeof *o);
	o->model = "default";
	o->chan = "MSK_STATE";
	o->addr = "127.0.0.1";
	o->port = 8765;
	o->rate = 60;
	o->linger = -1;
	o->frame = -2;
	o->width = 1000; o->height = 800;
	while ((ch = getopt(argc, argv, "m:o:i:W:b:T:G:Fl:c:a:P:f:r:Z:t:qvhV")) != -1) {
		switch (ch) {
		case 'm': o->model = optarg; break;
		case 'o': o->out = optarg; break;
		case 'i': if (tool_num("-i", optarg, -1, 1e9, &v) || v != floor(v)) { usage(stderr); return 2; }
			o->frame = (long)v; break;
		case 'W': if (sscanf(optarg, "%dx%d", &o->width, &o->height) != 2 || o->width < 16 || o->height < 16
			      || o->width > 8000 || o->height > 8000) {
				fprintf(stderr, PROG ": -W: WIDTHxHEIGHT in pixels (16..8000) expected, found '%s'\n", optarg);
				usage(stderr);
				return 2;
			}
			break;
		case 'b': o->bodies = optarg; break;
		case 'T': o->title = optarg; break;
		case 'G': o->scene = optarg; break;
		case 'F': o->f32 = 1; break;
		case 'l': o->url = optarg; break;
		case 'c': o->chan = optarg; break;
		case 'a': o->addr = optarg; break;
		case 'P': if (tool_num("-P", optarg, 1, 65535, &v) || v != floor(v)) { usage(stderr); return 2; }
			o->port = (int)v; break;
		case 'r': tool_old_letter('r', 'f', "-r is a coordinate range in msk's tools");
			/* fall through */
		case 'f': if (tool_num("-f", optarg, 0.1, 1000, &o->rate)) { usage(stderr); return 2; } break;
		case 't': tool_old_letter('t', 'Z', "-t is the end time in msk's tools");
			/* fall through */
		case 'Z': if (tool_num("-Z", optarg, -1, 1e6, &o->linger)) { usage(stderr); return 2; } break;
		case 'q': o->quiet = 1; break;
		case 'v': o->verbose = 1; break;
		default: return tool_opt_end(ch, help, usage);
		}
	}
	if (optind < argc) o->motion = argv[optind++];
	if (optind < argc) { fprintf(stderr, PROG ": one motion file at most\n"); usage(stderr); return 2; }
	if (o->url && (o->motion || o->frame != -2 || o->bodies)) {
		fprintf(stderr, PROG ": -l (live) takes no motion file, -i or -b\n");
		usage(stderr);
		return 2;
	}
	if (o->frame != -2 && !o->out) { fprintf(stderr, PROG ": -i needs -o FILE.png\n"); usage(stderr); return 2; }
	return 0;
}

static const char *three_js(void)
{
	const char *s = getenv("MSK_THREE_JS");
	return s && *s ? s : "/usr/share/javascript/three/three.min.js";
}

/* the browser for -i: $MSK_CHROMIUM, else the first in PATH */
static int find_browser(char *out, size_t n)
{
	const char *names[] = { "chromium-headless-shell", "chromium", "chromium-browser" };
	const char *env = getenv("MSK_CHROMIUM"), *path = getenv("PATH");
	size_t i;
	if (env && *env) { snprintf(out, n, "%s", env); return access(out, X_OK) == 0; }
	for (i = 0; i < sizeof names / sizeof *names; i++) {
		const char *p = path ? path : "/usr/bin:/bin";
		while (*p) {
			const char *c = strchr(p, ':');
			size_t l = c ? (size_t)(c - p) : strlen(p);
			snprintf(out, n, "%.*s/%s", (int)l, p, names[i]);
			if (l && access(out, X_OK) == 0) return 1;
			p += l + (c ? 1 : 0);
		}
	}
	return 0;
}

static int write_page(const msk_view *v, const char *path, const char *title)
{
	msk_afile af;
	msk_err e;
	int rc;
	if (!path || !strcmp(path, "-")) {
		if ((rc = msk_view_write_html(v, stdout, title, three_js(), 0, &e)) < 0) return report(&e);
		if (fflush(stdout)) { fprintf(stderr, PROG ": write error: %s\n", strerror(errno)); return 1; }
		return 0;
	}
	if (msk_afile_open(&af, path, &e)) return report(&e);
	if ((rc = msk_view_write_html(v, af.fp, title, three_js(), 0, &e)) < 0) {
		msk_afile_abort(&af);
		if (!e.file[0]) snprintf(e.file, sizeof e.file, "%s", path);
		return report(&e);
	}
	if (msk_afile_commit(&af, &e)) return report(&e);
	return 0;
}

/* -i: the page in a temporary folder, Chromium's screenshot of it */
static int still(const msk_view *v, const struct opts *o, const char *title)
{
	char br[1024], dir[] = "/tmp/mskview.XXXXXX", page[1100], png[1100], prof[1100], url[1300];
	char shot[1200], size[64];
	long k = o->frame < 0 ? v->n - 1 : o->frame;
	pid_t pid;
	int st, rc = 1;
	struct stat sb;
	if (k >= v->n) {
		fprintf(stderr, PROG ": -i: frame %ld, the motion has %ld (0..%ld)\n", o->frame, v->n, v->n - 1);
		return 1;
	}
	if (!find_browser(br, sizeof br)) {
		fprintf(stderr, PROG ": -i: no headless Chromium found (install chromium-headless-shell or chromium, or set MSK_CHROMIUM); the page itself needs no browser here: mskview -o FILE.html\n");
		return 1;
	}
	if (!mkdtemp(dir)) { fprintf(stderr, PROG ": %s: %s\n", dir, strerror(errno)); return 1; }
	snprintf(page, sizeof page, "%s/page.html", dir);
	snprintf(png, sizeof png, "%s/shot.png", dir);
	snprintf(prof, sizeof prof, "--user-data-dir=%s/profile", dir);
	if (write_page(v, page, title)) goto done;
	snprintf(url, sizeof url, "file://%s?frame=%ld", page, k);
	snprintf(shot, sizeof shot, "--screenshot=%s", png);
	snprintf(size, sizeof size, "--window-size=%d,%d", o->width, o->height);
	{
		char *argv[] = { br, "--headless", "--no-sandbox", "--disable-gpu", "--use-gl=angle",
		                 "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
		                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
		                 "--no-first-run", "--hide-scrollbars", "--virtual-time-budget=5000",
		                 prof, shot, size, url, NULL };
		posix_spawn_file_actions_t fa;
		posix_spawn_file_actions_init(&fa);
		posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
		if (!o->verbose) posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
		if (posix_spawn(&pid, br, &fa, NULL, argv, environ)) {
			fprintf(stderr, PROG ": -i: cannot run %s: %s\n", br, strerror(errno));
			posix_spawn_file_actions_destroy(&fa);
			goto done;
		}
		posix_spawn_file_actions_destroy(&fa);
	}
	{
		/* bounded: 60 s, then the browser is ended */
		int i, done = 0;
		for (i = 0; i < 600 && !done; i++) {
			pid_t r = waitpid(pid, &st, WNOHANG);
			if (r == pid) done = 1;
			else { struct timespec ts = { 0, 100000000 }; nanosleep(&ts, NULL); }
		}
		if (!done) { kill(pid, SIGKILL); waitpid(pid, &st, 0); fprintf(stderr, PROG ": -i: %s took over 60 s\n", br); goto done; }
	}
	if (stat(png, &sb) || sb.st_size == 0) {
		fprintf(stderr, PROG ": -i: %s wrote no image (exit %d)\n", br, WIFEXITED(st) ? WEXITSTATUS(st) : -1);
		goto done;
	}
	{
		/* into place atomically: copy into a temporary beside -o, rename */
		msk_afile af;
		msk_err e;
		FILE *in = fopen(png, "rb");
		char buf[8192];
		size_t n;
		if (!in) { fprintf(stderr, PROG ": %s: %s\n", png, strerror(errno)); goto done; }
		if (msk_afile_open(&af, o->out, &e)) { fclose(in); report(&e); goto done; }
		while ((n = fread(buf, 1, sizeof buf, in)) > 0) fwrite(buf, 1, n, af.fp);
		fclose(in);
		if (msk_afile_commit(&af, &e)) { report(&e); goto done; }
	}
	rc = 0;
done:
	{
		char cmd[1200];
		/* the folder is ours (mkdtemp) */
		snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
		if (system(cmd)) {}
	}
	return rc;
}

static int bodies_table(const msk_view *v, const msk_model *m, const char *list)
{
	int idx[256], n = 0, i;
	char buf[4096], *tok, *sv;
	snprintf(buf, sizeof buf, "%s", list);
	for (tok = strtok_r(buf, ",", &sv); tok; tok = strtok_r(NULL, ",", &sv)) {
		int b = msk_model_body(m, tok);
		if (b < 0) { fprintf(stderr, PROG ": -b: no body '%s' in model '%s'\n", tok, m->name); return 1; }
		if (n < 256) idx[n++] = b;
	}
	printf("# time[s]");
	for (i = 0; i < n; i++) printf("\t%s.x[m]\t%s.y[m]\t%s.z[m]", m->body[idx[i]].name, m->body[idx[i]].name, m->body[idx[i]].name);
	printf("\n");
	/* from the library's kinematics in double precision, not the page's floats */
	(void)v;
	return 0;
}

static int bodies_rows(const msk_model *m, const msk_motion *mo, const char *list)
{
	int idx[256], n = 0, i, j;
	char buf[4096], *tok, *sv;
	long k;
	msk_pose *pose = malloc((size_t)m->nbody * sizeof *pose);
	if (!pose) { fprintf(stderr, PROG ": out of memory\n"); return 1; }
	snprintf(buf, sizeof buf, "%s", list);
	for (tok = strtok_r(buf, ",", &sv); tok; tok = strtok_r(NULL, ",", &sv))
		if (n < 256) idx[n++] = msk_model_body(m, tok);
	for (k = 0; k < mo->n; k++) {
		msk_kin_poses(m, mo->q + k * m->ncoord, pose);
		msk_print_num(stdout, mo->t[k]);
		for (i = 0; i < n; i++)
			for (j = 0; j < 3; j++) { putchar('\t'); msk_print_num(stdout, pose[idx[i]].p[j]); }
		putchar('\n');
	}
	free(pose);
	if (fflush(stdout)) { fprintf(stderr, PROG ": write error: %s\n", strerror(errno)); return 1; }
	return 0;
}

static int live_main(const struct opts *o, const msk_model *m);

int main(int argc, char **argv)
{
	struct opts o;
	msk_model *m = NULL;
	msk_tab *t = NULL;
	msk_view *v = NULL;
	msk_msgs w = { 0 };
	msk_scene *scene = NULL;
	msk_err e;
	int rc;
	const char *title;
	if ((rc = parse(argc, argv, &o))) return rc;
	if (msk_model_open(o.model, &m, &e)) return report(&e);
	if (o.url) { rc = live_main(&o, m); msk_model_free(m); return rc; }
	if (o.motion && strcmp(o.motion, "-")) rc = msk_tab_read(o.motion, &t, &e);
	else rc = msk_tab_read_fp(stdin, "<stdin>", &t, &e);
	if (rc < 0) { msk_model_free(m); return report(&e); }
	rc = msk_view_from_tab(t, m, &v, &w, &e);
	tool_warnings(&w);
	if (rc < 0) { report(&e); rc = 1; goto out; }
	v->f32_points = o.f32;
	if (o.scene) {
		if (msk_scene_read(o.scene, &scene, &e)) { rc = report(&e); goto out; }
		v->scene = scene;
	}
	if (v->n == 0) { fprintf(stderr, PROG ": %s: no frames\n", t->file); rc = 1; goto out; }
	title = o.title ? o.title : o.motion ? o.motion : "msk";
	if (o.bodies) {
		msk_motion *mo = NULL;
		if (bodies_table(v, m, o.bodies)) { rc = 1; goto out; }
		if (msk_motion_from_tab(t, m, 0, &mo, NULL, &e) < 0) { rc = report(&e); goto out; }
		rc = bodies_rows(m, mo, o.bodies);
		msk_motion_free(mo);
	} else if (o.frame != -2) {
		rc = still(v, &o, title);
	} else {
		rc = write_page(v, o.out, title);
		if (!rc && o.verbose)
			fprintf(stderr, PROG ": %ld frames, %d bodies, %d paths, %ld path points\n", v->n, m->nbody - 1, v->nel, v->npt);
	}
out:
	msk_view_free(v);
	msk_scene_free(scene);
	msk_tab_free(t);
	msk_model_free(m);
	return rc;
}

/* ---- live ---- */
static volatile sig_atomic_t stop;
static void on_signal(int sig) { (void)sig; stop = 1; }

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void nap(double s)
{
	struct timespec ts;
	ts.tv_sec = (time_t)s;
	ts.tv_nsec = (long)((s - (double)ts.tv_sec) * 1e9);
	nanosleep(&ts, NULL);
}

struct pend { int on; double t; long seq; long long utime; double *q, *act, *force; };

/* the pending state as a frame, pushed to every client */
static int push(msk_view *v, msk_view_srv *srv, struct pend *p, msk_err *e)
{
	char *js = NULL, *ev;
	int rc;
	v->n = 0; v->npt = 0;   /* one frame at a time */
	if ((rc = msk_view_add(v, p->t, p->q, p->act, p->force, e)) < 0) return rc;
	if ((rc = msk_view_frame_json(v, 0, p->seq, &js, e)) < 0) return rc;
	ev = malloc(strlen(js) + 40);
	if (!ev) { free(js); return msk_err_set(e, MSK_ENOMEM, "", 0, 0, "out of memory"); }
	sprintf(ev, "{\"utime\":%lld,%s", p->utime, js + 1);
	rc = msk_view_srv_push(srv, ev);
	free(ev); free(js);
	p->on = 0;
	return rc < 0 ? msk_err_set(e, rc, "", 0, 0, "out of memory") : 0;
}

/* one msk_state_t into p: coordinates and muscles by name */
static int take_state(const msk_model *m, const msk_state_t *s, struct pend *p, msk_err *e)
{
	int i;
	msk_model_default_q(m, p->q);
	for (i = 0; i < s->nq; i++) {
		int c = msk_model_coord(m, s->coord[i]);
		if (c < 0) return msk_err_set(e, MSK_ENOTFOUND, "", 0, 0, "coordinate '%s' is not in model '%s'", s->coord[i], m->name);
		if (!isfinite(s->q[i])) return msk_err_set(e, MSK_ERANGE, "", 0, 0, "coordinate '%s': %g", s->coord[i], s->q[i]);
		p->q[c] = s->q[i];
	}
	msk_model_couple(m, p->q);
	for (i = 0; i < m->nmus; i++) p->act[i] = p->force[i] = 0;
	for (i = 0; i < s->nm; i++) {
		int k = msk_model_muscle(m, s->muscle[i]);
		if (k < 0) return msk_err_set(e, MSK_ENOTFOUND, "", 0, 0, "muscle '%s' is not in model '%s'", s->muscle[i], m->name);
		p->act[k] = s->activation[i];
		p->force[k] = s->force[i];
	}
	if (!isfinite(s->t)) return msk_err_set(e, MSK_ERANGE, "", 0, 0, "t = %g", s->t);
	p->t = s->t;
	p->utime = (long long)s->utime;
	p->on = 1;
	return 0;
}

static int live_main(const struct opts *o, const msk_model *m)
{
	msk_lcmio_rx *rx = NULL;
	msk_view_srv *srv = NULL;
	msk_view *v = NULL;
	msk_scene *scene = NULL;
	msk_err e;
	struct pend p = { 0 };
	char *page = NULL;
	size_t npage = 0;
	FILE *mf;
	int rc = 1, isfile = !strncmp(o->url, "file://", 7);
	long nmsg = 0, npush = 0;
	double last = -1e9, t0, tpush = 0, tmax = 0;
	if (msk_lcmio_check_input_url(o->url, &e)) { report(&e); return 2; }
	if (msk_view_new(m, &v, &e) < 0) return report(&e);
	p.q = calloc((size_t)m->ncoord + 1, sizeof *p.q);
	p.act = calloc((size_t)m->nmus + 1, sizeof *p.act);
	p.force = calloc((size_t)m->nmus + 1, sizeof *p.force);
	if (!p.q || !p.act || !p.force || !(mf = open_memstream(&page, &npage))) { fprintf(stderr, PROG ": out of memory\n"); goto out; }
	if (o->scene && msk_scene_read(o->scene, &scene, &e)) { fclose(mf); report(&e); goto out; }
	v->scene = scene;
	if (msk_view_write_html(v, mf, "msk live", three_js(), 1, &e) < 0) { fclose(mf); report(&e); goto out; }
	fclose(mf);
	if (msk_lcmio_rx_open(o->url, o->chan, &rx, &e)) { report(&e); goto out; }
	if (msk_view_srv_open(o->addr, o->port, page, npage, &srv, &e)) { report(&e); goto out; }
	signal(SIGINT, on_signal);
	signal(SIGTERM, on_signal);
	signal(SIGPIPE, SIG_IGN);
	if (!o->quiet) fprintf(stderr, PROG ": serving http://%s:%d/ (%s on %s)\n", o->addr, o->port, o->chan, o->url);
	while (!stop) {
		const void *d;
		size_t n;
		msk_state_t s;
		/* a log ends at its end (a slow replay may be quiet for long) */
		int r = msk_lcmio_rx_next(rx, isfile ? 600 : 1e6, &d, &n, &e);
		if (r < 0) { report(&e); goto out; }
		if (r == 0) break;
		if (msk_lcmio_decode_state(d, n, m->ncoord, m->nmus, &s, &e)) { msk_lcmio_rx_place(rx, &e); report(&e); goto out; }
		r = take_state(m, &s, &p, &e);
		msk_lcmio_free_state(&s);
		if (r < 0) { msk_lcmio_rx_place(rx, &e); report(&e); goto out; }
		p.seq = msk_lcmio_rx_number(rx);
		nmsg++;
		if (isfile && nmsg == 1) {
			/* a log is replayed to a page that watches: its first message
			 * checked, wait for the first client (60 s at most) */
			t0 = now_s();
			while (!stop && msk_view_srv_clients(srv) == 0 && now_s() - t0 < 60) nap(0.01);
			if (!msk_view_srv_clients(srv)) { fprintf(stderr, PROG ": no browser connected to http://%s:%d/ within 60 s\n", o->addr, o->port); goto out; }
			/* LCM's log player paces each event from the one before's
			 * due time: after the wait they would all be overdue and
			 * come at once.  The log again from its start, paced from
			 * now (its first message, already taken, skipped) */
			msk_lcmio_rx_free(rx);
			rx = NULL;
			if (msk_lcmio_rx_open(o->url, o->chan, &rx, &e)) { report(&e); goto out; }
			if ((r = msk_lcmio_rx_next(rx, 1, &d, &n, &e)) <= 0) {
				if (r < 0) report(&e);
				else fprintf(stderr, PROG ": %s: the log changed while it was replayed\n", o->url);
				goto out;
			}
		}
		/* thinned to the display rate: the newest state when one is due */
		if (now_s() - last >= 1 / o->rate) {
			double tp = now_s();
			if (push(v, srv, &p, &e) < 0) { report(&e); goto out; }
			last = now_s();
			tpush += last - tp;
			if (last - tp > tmax) tmax = last - tp;
			npush++;
		}
	}
	if (p.on) {
		if (push(v, srv, &p, &e) < 0) { report(&e); goto out; }
		npush++;
	}
	msk_view_srv_end(srv);
	if (o->verbose)
		fprintf(stderr, PROG ": %ld states received, %ld shown; receipt to event queued (kinematics, paths, JSON): mean %.3f ms, max %.3f ms\n",
		        nmsg, npush, npush ? tpush / npush * 1e3 : 0, tmax * 1e3);
	t0 = now_s();
	while (!stop && (o->linger < 0 || now_s() - t0 < o->linger)) nap(0.02);
	rc = 0;
out:
	msk_view_srv_free(srv);
	msk_lcmio_rx_free(rx);
	msk_view_free(v);
	msk_scene_free(scene);
	free(page); free(p.q); free(p.act); free(p.force);
	return rc;
}
