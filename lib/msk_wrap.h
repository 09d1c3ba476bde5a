/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_wrap.h -- wrap-surface geometry (included by msk.h only).
 *
 * One straight path segment P-S may be forced around a wrap surface
 * (struct msk_wrap in msk_model.h).  msk_wrap_path() takes P and S in the
 * wrap object's own frame (msk_wrap_frame) and says whether the segment
 * wraps, where it touches the surface (tangent points t1 near P, t2 near S),
 * and how long the path is.  The decisions follow OpenSim 4.x
 * (WrapSphere, WrapCylinder, WrapEllipsoid) so that imported .osim models
 * give OpenSim's lengths:
 *   - no wrap when P or S is inside the object (with MSK_WRAP_LIFT, an end
 *     inside an ellipsoid is moved to its surface first);
 *   - sphere, ellipsoid: wrap only when the straight segment P-S crosses the
 *     object; a quadrant ("x", "-y", ...) only chooses the side;
 *   - cylinder (axis = frame z): the decision uses the infinite cylinder;
 *     unconstrained, it wraps when P-S crosses it; with a quadrant it also
 *     wraps, around the allowed side, when P-S passes on the forbidden side
 *     or both points lie in the forbidden half-space; and it does not wrap
 *     when both tangent points lie beyond the ends (|z| > length/2).
 * Lengths: sphere and cylinder are exact shortest paths (great-circle arc,
 * helix); the ellipsoid path lies in OpenSim's wrapping plane (hybrid,
 * midpoint or axial method), with exact tangent points and exact (elliptic
 * integral) arc length in that plane, and OpenSim's choice of tangent points
 * and arc (nearest c1; the arc seen under less than pi from OpenSim's a0;
 * the far side when a quadrant forbids that arc).
 * A point on the surface (within a small band) counts as outside: the path
 * wraps from it when the segment heads into the object.  Torus: MSK_EUNSUP.
 */
#ifndef MSK_WRAP_H
#define MSK_WRAP_H

/* msk_pathwrap.method: how the ellipsoid wrapping plane is chosen (OpenSim) */
enum { MSK_WRAP_HYBRID = 0, MSK_WRAP_MIDPOINT = 1, MSK_WRAP_AXIAL = 2 };
/* or-ed into the method: evaluate OpenSim's hybrid fan blade by blade (298
 * closest-point solves, ~30 us) instead of in closed form (a reference for
 * the tests; the same c1 within ~1e-12); with MSK_WRAP_CONT, msk's
 * continuous fan by the composite midpoint rule (2 x 2048 solves) instead
 * of Gauss-Kronrod (a reference for the tests) */
#define MSK_WRAP_SAMPLED 8
/* or-ed into the method by lib/path.c for models with wrap_segments all
 * (msk's default model): an end point inside an ellipsoid is lifted onto
 * its closest surface point instead of OpenSim's "inside: no wrap"; the
 * result then has why = MSK_WRAPR_INSIDE whether it wrapped or not, and
 * when it did not, t1/t2 are the lifted ends (lib/wrap.c, wrap_ellipsoid) */
#define MSK_WRAP_LIFT 16
/* or-ed into the method by lib/path.c for every wrap of a model with
 * wrap_segments all: msk's continuous ellipsoid rules (lib/wrap.c):
 * where OpenSim's Frans point has a branch on either side of its section
 * (no quadrant), the shorter of the two paths, so that the side changes
 * without a step in length (ell_c1); and the hybrid fan as the integral of
 * its blades over the samples' cells, cut at the chord's medial-disk
 * crossing, instead of OpenSim's 298-sample sum, which steps where that
 * crossing passes a sample (fan_cont) */
#define MSK_WRAP_CONT 32

/* msk_wrapres.why */
enum {
	MSK_WRAPR_WRAP = 0,     /* wrapped */
	MSK_WRAPR_MISS = 1,     /* the straight segment does not need the surface */
	MSK_WRAPR_INSIDE = 2,   /* P or S inside the object */
	MSK_WRAPR_ENDS = 3,     /* cylinder: both tangent points beyond the ends */
	MSK_WRAPR_OFF = 4       /* wrap object not active */
};

#define MSK_WRAP_NPTS 16

typedef struct msk_wrapres {
	int wrapped;            /* 1: path is P -> t1 -> (surface) -> t2 -> S */
	int mandatory;          /* 1: OpenSim's "mandatoryWrap" (P-S crosses the
	                         * object): a path takes the first such segment
	                         * instead of the one whose length grows least */
	int why;                /* MSK_WRAPR_* */
	double t1[3], t2[3];    /* tangent points (same frame as P and S) */
	double arc;             /* length on the surface, m (0 when not wrapped) */
	double len;             /* |P-t1| + arc + |t2-S|; |P-S| when not wrapped */
	int npts;               /* points on the surface path, t1 first, t2 last */
	double pts[MSK_WRAP_NPTS][3];
} msk_wrapres;

/* Pose of the wrap frame in its body: x_body = R x_wrap + o.
 * R (row-major 3x3) = Rx(rot[0]) Ry(rot[1]) Rz(rot[2]) (body-fixed XYZ, as
 * OpenSim's xyz_body_rotation), o = trans. */
void msk_wrap_frame(const msk_wrap *w, double R[9], double o[3]);

/* Wrap the segment p-s (both in the wrap frame) over w.  method is
 * MSK_WRAP_HYBRID/MIDPOINT/AXIAL (used by ellipsoids only).  Fills res and
 * returns 0, or MSK_EINVAL (bad arguments or dimensions), MSK_EUNSUP (torus).
 * w->active == 0 gives "not wrapped" (MSK_WRAPR_OFF). */
int msk_wrap_path(const msk_wrap *w, int method, const double p[3],
                  const double s[3], msk_wrapres *res);

/* The same with p, s and the results in the frame of the body w->body. */
int msk_wrap_path_body(const msk_wrap *w, int method, const double p[3],
                       const double s[3], msk_wrapres *res);

#endif
