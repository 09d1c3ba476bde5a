/* SPDX-License-Identifier: BSD-2-Clause */
/*
 * msk_view.h -- the viewer's edge module (lib/view.c, lib/view_srv.c): the
 * frames of a motion as the library's kinematics puts them (body transforms,
 * resolved muscle and ligament paths, activations and forces), written into
 * one self-contained HTML page drawn by three.js, and the live server that
 * serves that page and pushes frames by Server-Sent Events (GNU libmicrohttpd).
 *
 * An edge module: the tools include it; nothing in lib/ does, and msk.h does
 * not.  The page re-implements no model geometry: every position it draws is
 * a number written here (msk_kin_poses, msk_path_eval); the shapes are
 * capsules from each body's origin to its child joints (msk_view_shapes).
 */
#ifndef MSK_VIEW_H
#define MSK_VIEW_H

#include "msk.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A body's drawn shape: a capsule from a to b (body frame, m) of radius r;
 * a == b draws a sphere. */
typedef struct msk_view_shape { int body; double a[3], b[3], r; } msk_view_shape;

/* Frames in compact form (float32: the page's own arrays). */
typedef struct msk_view {
	const msk_model *m;
	long n, cap;            /* frames, capacity */
	int nel;                /* drawn paths: the muscles, then the ligaments */
	int has_act, has_force; /* activation / force columns present */
	double *t;              /* [n] s */
	float *X;               /* [n][nbody][12]: R row-major, then p (ground) */
	unsigned short *np;     /* [n][nel] points of each path */
	long npt, cappt;        /* points stored, capacity */
	float *P;               /* [npt][3] the points, frame after frame */
	float *len;             /* [n][nel] path length, m */
	float *act, *force;     /* [n][nmus] (0 where absent) */
	int nshape;
	msk_view_shape *shape;
	int f32_points;         /* 1: the page carries P as float32, not packed */
	/* ground contact (drawn when present): the scene (-G; NULL: none) and
	 * per frame each foot's ground reaction (simulate -G's r_/l_ground_force
	 * columns): force (N) at the centre of pressure (m), ground axes */
	const msk_scene *scene;
	int has_grf;
	long ngrf_cap;
	float *grf;             /* [n][2][6] r then l: fx fy fz px py pz */
} msk_view;

/* Path points packed for the page (msk_view_pack_points): per frame an
 * origin o (per axis the least coordinate of its points, float32), one step
 * s (m) for the file (the largest per-frame extent / 65534), and per point
 * and axis a code c = round((x - o) / s) in 0..65534, stored as its
 * difference (mod 2^16) from the code of the same point of the same path in
 * the previous frame when that path had that point, else as it is.  The
 * page decodes x = o + c s in double precision, then float32; err is the
 * largest |decoded - P| over every point (about s / 2). */
typedef struct msk_view_pack {
	double step, err;
	float *org;             /* [n][3] */
	unsigned short *d;      /* [npt][3] the stored differences */
} msk_view_pack;
int msk_view_pack_points(const msk_view *v, msk_view_pack *pk, msk_err *err);
void msk_view_pack_free(msk_view_pack *pk);

/* An empty set of frames for m (its shapes computed).  0 or MSK_ENOMEM. */
int msk_view_new(const msk_model *m, msk_view **out, msk_err *err);
void msk_view_free(msk_view *v);
/* Append the frame at coordinates q (coupled ones set), time t; act and
 * force [nmus] may be NULL.  0, MSK_ENOMEM, or the path error. */
int msk_view_add(msk_view *v, double t, const double *q, const double *act,
                 const double *force, msk_err *err);
/* The same with the skeleton moved rigidly so that body root (> 0) is at
 * X_root (a free root: simulate -F's <root>_tilt ... _tz); root < 0: as
 * msk_view_add. */
int msk_view_add_root(msk_view *v, double t, const double *q, int root, const msk_pose *X_root,
                      const double *act, const double *force, msk_err *err);
/* The ground reaction of the frame last added (grf [2][6] as msk_view.grf;
 * sets has_grf).  0 or MSK_ENOMEM. */
int msk_view_set_grf(msk_view *v, const double *grf, msk_err *err);
/* The shapes of m's bodies (capsules along each body's child joint
 * offsets; a leaf body along twice its COM offset, or a sphere), radius from
 * the mass at 1000 kg/m^3.  Returns the count written (at most max). */
int msk_view_shapes(const msk_model *m, msk_view_shape *s, int max);

/* A motion table mapped onto m (msk_motion_from_tab) as frames, with the
 * "<muscle>.force" columns when present.  Every column must be the time or
 * belong to the model (a coordinate, its speed, an output "<name>.<what>" of a
 * coordinate, muscle, ligament, joint or body, an OpenSim state path of one):
 * otherwise
 * MSK_ENOTFOUND naming the file, the header line and every such column. */
int msk_view_from_tab(const msk_tab *t, const msk_model *m, msk_view **out,
                      msk_msgs *warn, msk_err *err);

/* The page: three.js from three_js (a file: Debian's
 * /usr/share/javascript/three/three.min.js) and OrbitControls when a file
 * orbit_js is given (else the page's own orbit control), the model's
 * names and shapes, the frames (base64 float32), and the player.  live = 1:
 * the page reads frames from /stream (Server-Sent Events) instead.  0,
 * MSK_EIO (a file unreadable, or a write error) with err set. */
int msk_view_write_html(const msk_view *v, FILE *fp, const char *title, const char *three_js,
                        int live, msk_err *err);
/* One frame (the last one added) as the JSON text of one live event:
 * {"seq":..,"t":..,"X":[..],"np":[..],"P":[..],"act":[..],"force":[..]}.
 * The text is malloc'd into *out.  0 or MSK_ENOMEM. */
int msk_view_frame_json(const msk_view *v, long k, long seq, char **out, msk_err *err);

/* ---- the live server (lib/view_srv.c, GNU libmicrohttpd) ---- */
typedef struct msk_view_srv msk_view_srv;
/* Serve page (copied) at / and the event stream at /stream on addr:port
 * (IPv4 dotted quad); every other path is 404.  0, MSK_EINVAL (bad address)
 * or MSK_EIO (the port is in use, or the daemon would not start). */
int msk_view_srv_open(const char *addr, int port, const char *page, size_t npage,
                      msk_view_srv **out, msk_err *err);
/* Push one event (its data: a line of text without a newline) to every
 * connected client; a client that is too slow loses old events, never the
 * newest.  0 or MSK_ENOMEM. */
int msk_view_srv_push(msk_view_srv *s, const char *data);
/* The input ended: each client gets the newest event, then an "end" event,
 * and its stream is closed (the page keeps its last pose). */
void msk_view_srv_end(msk_view_srv *s);
/* clients connected to /stream now, and events taken by clients so far */
int msk_view_srv_clients(msk_view_srv *s);
long msk_view_srv_served(msk_view_srv *s);
void msk_view_srv_free(msk_view_srv *s);

#ifdef __cplusplus
}
#endif
#endif
