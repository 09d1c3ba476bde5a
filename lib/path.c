/* SPDX-License-Identifier: BSD-2-Clause */
/* path.c -- muscle and ligament paths: points in ground, wrapping, length,
 * moment arms.
 *
 * The wrapping pass follows OpenSim's GeometryPath so that imported models
 * give OpenSim's lengths: wrap objects are applied in the order the path
 * lists them; each is tried on every segment of its point range (skipping a
 * segment whose two ends are tangent points of one same earlier wrap), and
 * of the segments that wrap, the one whose length grows least is kept; its
 * two tangent points are inserted into the path, where later wrap objects
 * see them as ordinary points.  Length = straight segments + arcs on the
 * surfaces between each wrap's tangent points.  A wrap that OpenSim calls
 * "mandatory" (msk_wrapres.mandatory) takes the first segment that crosses
 * the object instead.  Moment arms are OpenSim's (msk_path_eval_ma).
 *
 * msk's continuous rules (msk_pathwrap.allseg, model.tsv wrap_segments
 * all; imported models keep OpenSim's): every segment of the range that
 * crosses the object wraps over it, and a path point inside an ellipsoid
 * is lifted onto it (MSK_WRAP_LIFT, lib/wrap.c).  A lifted point X is drawn
 * and pulled at its closest surface point X~ (carried by X's body): the
 * path runs to X~, wrapped or straight, and the stretch X~ -> X under the
 * surface adds u . (X - X~), u the path's unit direction at X~ (towards X
 * for an end, away from X for a start).  X - X~ is along the surface
 * normal, so that term is 0 when the path wraps (u tangent), and it is the
 * first-order length of the straight line into X otherwise.  Length and
 * its slope are then continuous where X crosses the surface (OpenSim's
 * length jumps there: glmax1 of the default model, +0.81 mm at hip
 * rotation -35.9 deg).  Where X is under the surface and the path stops
 * touching the surface, length is continuous with a corner in its slope
 * of at most depth x the rate of turn of u.
 */
#include "msk.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>


static double dist(const double a[3], const double b[3])
{
	double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
	return sqrt(dx * dx + dy * dy + dz * dz);
}

/* working path: points with their origin */
typedef struct wpt {
	double x[3];    /* ground */
	int body;
	int wrap;       /* -1: path point; else wrap index (tangent point) */
	int orig;       /* index of the original path point (0-based), -1 for wrap points */
	int first;      /* 1 for the first tangent point of a wrap */
	double arc;     /* for the first tangent point: arc length to the second */
	int nsurf;      /* surface points following (between t1 and t2), for drawing/forces */
	double surf[MSK_WRAP_NPTS][3];
	/* lifted onto a wrap surface (path points only, msk's rule): lift[0] for
	 * the segment ending here, lift[1] for the one starting here */
	int lift[2];    /* 0 no; 1 straight link; 2 the link to a coincident tangent point */
	int lwrap;      /* the lifting wrap (index into model->wrap) */
	int lbody;      /* its body (u[] rotates with it) */
	double xs[3];   /* surface point X~, ground */
	double xl[3];   /* X~ in the point's body frame */
	double u[2][3]; /* path direction at X~, in the frame of lbody */
	double under[2];/* u . (X - X~) (end) or u . (X~ - X) (start), m */
} wpt;

static void elem(const msk_model *m, int kind, int i, int *p0, int *np, int *w0, int *nw)
{
	if (kind == 0) { *p0 = m->mus[i].p0; *np = m->mus[i].np; *w0 = m->mus[i].w0; *nw = m->mus[i].nw; }
	else { *p0 = m->lig[i].p0; *np = m->lig[i].np; *w0 = m->lig[i].w0; *nw = m->lig[i].nw; }
}

static void point_local(const msk_ppoint *p, const double *q, double loc[3])
{
	int k;
	memcpy(loc, p->loc, 3 * sizeof(double));
	if (p->type == MSK_PT_MOVING)
		for (k = 0; k < 3; k++)
			if (p->mcoord[k] >= 0) loc[k] = msk_fn_eval(&p->mfn[k], q[p->mcoord[k]], NULL, NULL);
}

/* Insert the tangent points of wrap result res (body frame of wo) after
 * working point j. */
static int insert_wrap(wpt *pts, int *n, int j, const msk_wrap *wo, int wi,
                       const msk_wrapres *res, const msk_pose *pose)
{
	int k, s;
	if (*n + 2 > MSK_PATH_MAX) return MSK_ERANGE;
	memmove(&pts[j + 3], &pts[j + 1], sizeof(wpt) * (size_t)(*n - j - 1));
	for (k = 0; k < 2; k++) {
		wpt *t = &pts[j + 1 + k];
		msk_pose_apply(&pose[wo->body], k ? res->t2 : res->t1, t->x);
		t->body = wo->body;
		t->wrap = wi;
		t->orig = -1;
		t->arc = k ? 0 : res->arc;
		t->first = !k;
		t->nsurf = 0;
		t->lift[0] = t->lift[1] = 0;
	}
	for (s = 1; s + 1 < res->npts && pts[j + 1].nsurf < MSK_WRAP_NPTS; s++)
		msk_pose_apply(&pose[wo->body], res->pts[s], pts[j + 1].surf[pts[j + 1].nsurf++]);
	*n += 2;
	return 0;
}

/* Would lib/wrap.c lift x (body frame of wo), i.e. is it inside the
 * ellipsoid wo?  (The degenerate segment x-x answers with why =
 * MSK_WRAPR_INSIDE.) */
static int inside(const msk_wrap *wo, int method, const double x[3])
{
	msk_wrapres r;
	return msk_wrap_path_body(wo, method | MSK_WRAP_LIFT, x, x, &r) == 0 && r.why == MSK_WRAPR_INSIDE;
}

/* Unit direction of travel of a wrapped arc (res, body frame of wo) at its
 * end k (0: leaving t1, 1: arriving at t2): in the wrapping plane and
 * tangent to the surface, i.e. along (plane normal) x (surface normal).
 * An arc too short to give its plane: along the straight line from (k 1)
 * or to (k 0) the other end e of the segment. */
static void arc_dir(const msk_wrap *wo, const msk_wrapres *res, int k, const double e[3], double u[3])
{
	const double *t = k ? res->pts[res->npts - 1] : res->pts[0];
	const double *nb = k ? res->pts[res->npts - 2] : res->pts[1];
	double R[9], o[3], d[3], y[3], nw[3], ns[3], a[3], b[3], np[3], ch[3], la, lb, ln;
	int i, mid = res->npts / 2;
	for (i = 0; i < 3; i++) ch[i] = k ? t[i] - nb[i] : nb[i] - t[i];   /* chord, travel sense */
	for (i = 0; i < 3; i++) {
		a[i] = res->pts[mid][i] - res->pts[0][i];
		b[i] = res->pts[res->npts - 1][i] - res->pts[mid][i];
	}
	msk_v3_cross(a, b, np);
	la = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
	lb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
	ln = sqrt(np[0] * np[0] + np[1] * np[1] + np[2] * np[2]);
	if (res->npts < 3 || !(ln > 1e-9 * la * lb)) {
		for (i = 0; i < 3; i++) u[i] = k ? t[i] - e[i] : e[i] - t[i];
		msk_v3_unit(u);
		return;
	}
	msk_wrap_frame(wo, R, o);
	for (i = 0; i < 3; i++) d[i] = t[i] - o[i];
	for (i = 0; i < 3; i++) y[i] = R[i] * d[0] + R[3 + i] * d[1] + R[6 + i] * d[2];
	for (i = 0; i < 3; i++) nw[i] = y[i] / (wo->dim[i] * wo->dim[i]);
	for (i = 0; i < 3; i++) ns[i] = R[3 * i] * nw[0] + R[3 * i + 1] * nw[1] + R[3 * i + 2] * nw[2];
	msk_v3_cross(np, ns, u);
	if (u[0] * ch[0] + u[1] * ch[1] + u[2] * ch[2] < 0)
		for (i = 0; i < 3; i++) u[i] = -u[i];
	msk_v3_unit(u);
}

/* Mark working point x as lifted onto wrap wo at xs (body frame of wo):
 * side 0 = end of the segment arriving, 1 = start of the one leaving; ub:
 * unit direction of travel at xs (body frame of wo); tan: the link is to a
 * tangent point at xs. */
static void set_lift(wpt *x, int side, int tan, const msk_wrap *wo, int wi, const double xsb[3],
                     const double ub[3], const msk_pose *pose)
{
	double g[3], dx[3], ug[3];
	int i;
	msk_pose_apply(&pose[wo->body], xsb, g);
	x->lift[side] = tan ? 2 : 1;
	x->lwrap = wi;
	x->lbody = wo->body;
	memcpy(x->xs, g, sizeof g);
	msk_pose_applyT(&pose[x->body], g, x->xl);
	memcpy(x->u[side], ub, sizeof x->u[side]);
	for (i = 0; i < 3; i++)     /* direction to ground */
		ug[i] = pose[wo->body].R[3 * i] * ub[0] + pose[wo->body].R[3 * i + 1] * ub[1] + pose[wo->body].R[3 * i + 2] * ub[2];
	for (i = 0; i < 3; i++) dx[i] = side ? g[i] - x->x[i] : x->x[i] - g[i];
	x->under[side] = ug[0] * dx[0] + ug[1] * dx[1] + ug[2] * dx[2];
}

/* May working point x be lifted by wrap wi on side (0 end, 1 start)?  A
 * path point, once per side, by one wrap only. */
static int liftable(const wpt *x, int side, int wi)
{
	return x->orig >= 0 && x->wrap < 0 && !x->lift[side] && !(x->lift[!side] && x->lwrap != wi);
}

/* The working path at q: points (with their origin) and wrap points, in
 * pts[0..*np_out).  (wrap2: split out of msk_path_eval so that the moment
 * arm can re-evaluate the same resolved path at nearby q.) */
static int resolve(const msk_model *m, int kind, int i, const double *q,
                   const msk_pose *pose, wpt *pts, int *n_out, int *nwrapped)
{
	int n = 0, p0, np, w0, nw, j, w;
	if (kind == 0 ? (i < 0 || i >= m->nmus) : (i < 0 || i >= m->nlig)) return MSK_EINVAL;
	elem(m, kind, i, &p0, &np, &w0, &nw);
	for (j = 0; j < np; j++) {
		const msk_ppoint *p = &m->pt[p0 + j];
		double loc[3];
		if (p->type == MSK_PT_COND) {
			double v = q[p->coord];
			if (v < p->lo || v > p->hi) continue;
		}
		if (n >= MSK_PATH_MAX) return MSK_ERANGE;
		point_local(p, q, loc);
		msk_pose_apply(&pose[p->body], loc, pts[n].x);
		pts[n].body = p->body;
		pts[n].wrap = -1;
		pts[n].orig = j;
		pts[n].arc = 0;
		pts[n].first = 0;
		pts[n].nsurf = 0;
		pts[n].lift[0] = pts[n].lift[1] = 0;
		n++;
	}
	if (n < 2) return MSK_EINVAL;
	*nwrapped = 0;
	for (w = w0; w < w0 + nw; w++) {
		const msk_pathwrap *pw = &m->pw[w];
		const msk_wrap *wo = &m->wrap[pw->wrap];
		int lo = pw->range[0] >= 1 ? pw->range[0] - 1 : 0;
		int hi = pw->range[1] >= 1 ? pw->range[1] - 1 : np - 1;
		int start = -1, end = -1, best = -1, rc;
		double bestd = INFINITY;
		msk_wrapres res, bres;
		if (!wo->active) continue;
		/* range of the working path covering original points lo..hi */
		for (j = 0; j < n; j++) {
			if (pts[j].orig >= 0 && pts[j].orig >= lo && start < 0) start = j;
			if (pts[j].orig >= 0 && pts[j].orig <= hi) end = j;
		}
		if (start < 0 || end <= start) continue;
		if (pw->allseg) {
			/* every segment of the range that crosses the object wraps over
			 * it: the total length is then continuous when the crossing
			 * moves from one segment to the next (each segment's extra
			 * length is 0 at tangency), where OpenSim's one-segment rule
			 * jumps */
			/* A path point inside an ellipsoid is lifted onto it (see the
			 * top of the file); a tangent point of another wrap inside it
			 * keeps OpenSim's rule. */
			int hit = 0;
			for (j = start; j < end; j++) {
				double a[3], b[3], ub[3];
				int meth = pw->method | MSK_WRAP_CONT, la = 0, lb = 0, k;
				if (pts[j].wrap >= 0 && pts[j].wrap == pts[j + 1].wrap) continue;
				if (pts[j].lift[1] == 2 || pts[j + 1].lift[0] == 2) continue;   /* lifted onto a tangent point */
				msk_pose_applyT(&pose[wo->body], pts[j].x, a);
				msk_pose_applyT(&pose[wo->body], pts[j + 1].x, b);
				if (wo->type == MSK_WRAP_ELLIPSOID) {
					int ia = inside(wo, meth, a), ib = inside(wo, meth, b);
					la = ia && liftable(&pts[j], 1, pw->wrap);
					lb = ib && liftable(&pts[j + 1], 0, pw->wrap);
					if ((ia && !la) || (ib && !lb)) la = lb = 0;   /* OpenSim's rule */
					if (la || lb) meth |= MSK_WRAP_LIFT;
				}
				if ((rc = msk_wrap_path_body(wo, meth, a, b, &res))) return rc;
				if ((la || lb) && res.why == MSK_WRAPR_INSIDE) {
					if (res.wrapped) {
						if (la) { arc_dir(wo, &res, 0, b, ub); set_lift(&pts[j], 1, 1, wo, pw->wrap, res.t1, ub, pose); }
						if (lb) { arc_dir(wo, &res, 1, a, ub); set_lift(&pts[j + 1], 0, 1, wo, pw->wrap, res.t2, ub, pose); }
					} else {
						for (k = 0; k < 3; k++) ub[k] = res.t2[k] - res.t1[k];
						msk_v3_unit(ub);
						if (la) set_lift(&pts[j], 1, 0, wo, pw->wrap, res.t1, ub, pose);
						if (lb) set_lift(&pts[j + 1], 0, 0, wo, pw->wrap, res.t2, ub, pose);
						hit = 1;
						continue;
					}
				}
				if (!res.wrapped) continue;
				if ((rc = insert_wrap(pts, &n, j, wo, pw->wrap, &res, pose))) return rc;
				j += 2;       /* past the two tangent points just inserted */
				end += 2;
				hit = 1;
			}
			if (hit) (*nwrapped)++;
			continue;
		}
		for (j = start; j < end; j++) {
			double a[3], b[3];
			if (pts[j].wrap >= 0 && pts[j].wrap == pts[j + 1].wrap) continue;
			if (pts[j].lift[1] == 2 || pts[j + 1].lift[0] == 2) continue;
			msk_pose_applyT(&pose[wo->body], pts[j].x, a);
			msk_pose_applyT(&pose[wo->body], pts[j + 1].x, b);
			rc = msk_wrap_path_body(wo, pw->method, a, b, &res);
			if (rc) return rc;
			if (res.wrapped && res.mandatory) {
				/* OpenSim's "mandatoryWrap" (GeometryPath::applyWrapObjects):
				 * the first segment that crosses the object wins, whatever
				 * the length change of the others (wrap2: e.g. grac_r, whose
				 * tibial segment P2-P3 always crosses GR_at_condyles_r). */
				best = j; bres = res;
				break;
			}
			if (res.wrapped) {
				double d = res.len - dist(a, b);
				if (d < bestd) { bestd = d; best = j; bres = res; }
			}
		}
		if (best < 0) continue;
		if ((rc = insert_wrap(pts, &n, best, wo, pw->wrap, &bres, pose))) return rc;
		(*nwrapped)++;
	}
	*n_out = n;
	return 0;
}

/* Length of the straight link from working point A to B with A and B at
 * xa, xb (ground) and, for a lifted side, their surface points X~ at
 * sa, sb, and ua, ub the directions there (ground): |X~b - X~a| plus the
 * stretches under the surface, or, for a link to a coincident tangent point
 * (lift 2), the component of X~b - X~a along the path direction (0 at q,
 * its change the moment arm of the tension at X~). */
static double link_len(const wpt *A, const wpt *B, const double xa[3], const double xb[3],
                       const double sa[3], const double sb[3], const double ua[3],
                       const double ub[3])
{
	const double *pa = A->lift[1] ? sa : xa, *pb = B->lift[0] ? sb : xb;
	double d[3], l;
	int i;
	for (i = 0; i < 3; i++) d[i] = pb[i] - pa[i];
	if (B->lift[0] == 2) l = ub[0] * d[0] + ub[1] * d[1] + ub[2] * d[2];
	else if (A->lift[1] == 2) l = ua[0] * d[0] + ua[1] * d[1] + ua[2] * d[2];
	else l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
	if (B->lift[0]) l += B->under[0];
	if (A->lift[1]) l += A->under[1];
	return l;
}

static void rot(const msk_pose *X, const double v[3], double y[3])
{
	int i;
	for (i = 0; i < 3; i++) y[i] = X->R[3 * i] * v[0] + X->R[3 * i + 1] * v[1] + X->R[3 * i + 2] * v[2];
}

/* The resolved path into *out, with its length.  A lifted point is drawn
 * at its surface point, and a tangent point coincident with it is left
 * out (no zero-length link). */
static void emit(const wpt *pts, int n, const msk_pose *pose, msk_path *out)
{
	int j;
	double len = 0;
	out->n = 0;
	for (j = 0; j < n; j++) {
		int s, skip = 0;
		if (j > 0) {
			if (pts[j - 1].first && pts[j].wrap == pts[j - 1].wrap)
				len += pts[j - 1].arc;                 /* over the wrap surface */
			else if (pts[j - 1].lift[1] || pts[j].lift[0]) {
				double ua[3] = {0, 0, 0}, ub[3] = {0, 0, 0};
				if (pts[j - 1].lift[1]) rot(&pose[pts[j - 1].lbody], pts[j - 1].u[1], ua);
				if (pts[j].lift[0]) rot(&pose[pts[j].lbody], pts[j].u[0], ub);
				len += link_len(&pts[j - 1], &pts[j], pts[j - 1].x, pts[j].x,
				                pts[j - 1].xs, pts[j].xs, ua, ub);
			} else
				len += dist(pts[j - 1].x, pts[j].x);
		}
		if (pts[j].wrap >= 0 && ((j + 1 < n && pts[j + 1].lift[0] == 2) || (j > 0 && pts[j - 1].lift[1] == 2)))
			skip = 1;
		if (!skip && out->n < MSK_PATH_MAX) {
			memcpy(out->x[out->n], pts[j].lift[0] || pts[j].lift[1] ? pts[j].xs : pts[j].x, sizeof pts[j].x);
			out->body[out->n] = pts[j].body;
			out->wrap[out->n] = pts[j].wrap;
			out->n++;
		}
		for (s = 0; s < pts[j].nsurf && out->n < MSK_PATH_MAX; s++) {
			memcpy(out->x[out->n], pts[j].surf[s], sizeof pts[j].surf[s]);
			out->body[out->n] = pts[j].body;
			out->wrap[out->n] = pts[j].wrap;
			out->n++;
		}
	}
	out->length = len;
}

int msk_path_eval(const msk_model *m, int kind, int i, const double *q,
                  const msk_pose *pose, msk_path *out)
{
	wpt pts[MSK_PATH_MAX];
	int n, rc;
	if ((rc = resolve(m, kind, i, q, pose, pts, &n, &out->nwrapped))) return rc;
	emit(pts, n, pose, out);
	return 0;
}

double msk_path_length(const msk_model *m, int kind, int i, const double *q)
{
	msk_pose *pose = malloc(sizeof *pose * (size_t)m->nbody);
	msk_path p;
	double L = NAN;
	if (!pose) return NAN;
	msk_kin_poses(m, q, pose);
	if (msk_path_eval(m, kind, i, q, pose, &p) == 0) L = p.length;
	free(pose);
	return L;
}

/* Lengths at the four states (qd[k], posed[k]) of the path resolved at
 * another state: path points (moving ones too) follow q, wrap tangent points
 * stay where they were on their bodies (loc: their body-frame positions),
 * arcs keep their length.  A lifted point's surface point moves with the
 * point's body, its path direction with the wrap's body, and the stretch
 * under the surface keeps its length.  One pass over the points for all
 * four states (a fixed point's body-frame position is the same in each). */
static void frozen_lengths(const msk_model *m, int kind, int i, const wpt *pts, int n,
                           double (*loc)[3], const double *const qd[4],
                           const msk_pose *const posed[4], double L[4])
{
	int p0, np, w0, nw, j, k;
	double prev[4][3], prevs[4][3], x[3], xs[3] = {0, 0, 0};
	elem(m, kind, i, &p0, &np, &w0, &nw);
	for (k = 0; k < 4; k++) L[k] = 0;
	for (j = 0; j < n; j++) {
		const msk_ppoint *p = pts[j].orig >= 0 ? &m->pt[p0 + pts[j].orig] : NULL;
		int arc = j > 0 && pts[j - 1].first && pts[j].wrap == pts[j - 1].wrap;
		int lifted = j > 0 && (pts[j - 1].lift[1] || pts[j].lift[0]);
		for (k = 0; k < 4; k++) {
			if (p) {
				double l[3];
				point_local(p, qd[k], l);
				msk_pose_apply(&posed[k][p->body], l, x);
			} else {
				msk_pose_apply(&posed[k][pts[j].body], loc[j], x);
			}
			if (pts[j].lift[0] || pts[j].lift[1]) msk_pose_apply(&posed[k][pts[j].body], pts[j].xl, xs);
			if (j > 0) {
				if (arc) L[k] += pts[j - 1].arc;
				else if (lifted) {
					double ua[3] = {0, 0, 0}, ub[3] = {0, 0, 0};
					if (pts[j - 1].lift[1]) rot(&posed[k][pts[j - 1].lbody], pts[j - 1].u[1], ua);
					if (pts[j].lift[0]) rot(&posed[k][pts[j].lbody], pts[j].u[0], ub);
					L[k] += link_len(&pts[j - 1], &pts[j], prev[k], x, prevs[k], xs, ua, ub);
				} else L[k] += dist(prev[k], x);
			}
			memcpy(prev[k], x, sizeof x);
			memcpy(prevs[k], xs, sizeof xs);
		}
	}
}

/* Moment arm as OpenSim defines it (MomentArmSolver: the generalised force
 * of a unit tension applied at the resolved path points), i.e. -dL/dq_c of
 * the path resolved at q with its wrap tangent points held fixed on their
 * bodies.  That equals -dL/dq where the wrapped path is length-stationary
 * (straight paths, sphere and cylinder geodesics), but not for OpenSim's
 * ellipsoid path, whose wrapping plane (through OpenSim's c1) is not:
 * there -dL/dq differs from OpenSim's moment arms by up to 1.3 mm on
 * Arnold's hamstrings.  (wrap2: OpenSim comparison, tests/momentarm.) */
int msk_path_eval_ma(const msk_model *m, int kind, int i, const double *q,
                     const msk_pose *pose, const double *const qd[4],
                     const msk_pose *const posed[4], double h, msk_path *out, double *r)
{
	wpt pts[MSK_PATH_MAX];
	double loc[MSK_PATH_MAX][3], L[4];
	int n, j, rc;
	if ((rc = resolve(m, kind, i, q, pose, pts, &n, &out->nwrapped))) return rc;
	emit(pts, n, pose, out);
	for (j = 0; j < n; j++)
		if (pts[j].orig < 0) msk_pose_applyT(&pose[pts[j].body], pts[j].x, loc[j]);
	frozen_lengths(m, kind, i, pts, n, loc, qd, posed, L);
	*r = -(L[0] - 8 * L[1] + 8 * L[2] - L[3]) / (12 * h);
	return 0;
}

double msk_path_moment_arm(const msk_model *m, int kind, int i, int c, const double *q)
{
	double *qq = malloc(sizeof(double) * (size_t)m->ncoord * 5), h = 1e-3, r = NAN;
	msk_pose *pose = malloc(sizeof *pose * (size_t)m->nbody * 5);
	static const double off[4] = { -2, -1, 1, 2 };
	const double *qd[4];
	const msk_pose *pd[4];
	msk_path p;
	int k;
	if (!qq || !pose) { free(qq); free(pose); return NAN; }
	for (k = 0; k < 5; k++) {
		double *x = qq + (size_t)k * m->ncoord;
		memcpy(x, q, sizeof(double) * (size_t)m->ncoord);
		if (k < 4) x[c] = q[c] + off[k] * h;
		msk_model_couple(m, x);
		msk_kin_poses(m, x, pose + (size_t)k * m->nbody);
		if (k < 4) { qd[k] = x; pd[k] = pose + (size_t)k * m->nbody; }
	}
	if (msk_path_eval_ma(m, kind, i, qq + (size_t)4 * m->ncoord, pose + (size_t)4 * m->nbody,
	                     qd, pd, h, &p, &r)) r = NAN;
	free(qq); free(pose);
	return r;
}

static int in_subtree(const msk_model *m, int b, int root)
{
	int d;
	for (d = 0; b > 0 && b < m->nbody && d <= m->nbody; d++) {  /* bounded: no loop on a bad model */
		int j = m->body[b].joint;
		if (b == root) return 1;
		if (j < 0 || j >= m->njoint) return 0;
		b = m->joint[j].parent;
	}
	return root == 0;
}

int msk_path_crosses(const msk_model *m, int kind, int i, int c)
{
	int p0, np, w0, nw, j, k, a;
	elem(m, kind, i, &p0, &np, &w0, &nw);
	for (j = 0; j < m->njoint; j++) {
		int moved = 0, inside = 0, outside = 0;
		for (a = 0; a < 6; a++) {
			int ac = m->joint[j].ax[a].coord;
			if (ac >= 0 && (ac == c || m->coord[ac].indep == c)) moved = 1;
		}
		if (!moved) continue;
		for (k = 0; k < np + nw; k++) {
			int b = k < np ? m->pt[p0 + k].body : m->wrap[m->pw[w0 + k - np].wrap].body;
			if (k < np && m->pt[p0 + k].type == MSK_PT_MOVING) {
				int d;
				for (d = 0; d < 3; d++) {
					int mc = m->pt[p0 + k].mcoord[d];
					if (mc >= 0 && (mc == c || m->coord[mc].indep == c)) return 1;
				}
			}
			if (in_subtree(m, b, m->joint[j].child)) inside = 1; else outside = 1;
		}
		if (inside && outside) return 1;
	}
	return 0;
}
