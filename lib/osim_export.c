/* SPDX-License-Identifier: BSD-2-Clause */
/* osim_export.c -- write an msk_model as an OpenSim 4 model (.osim, XML,
 * OpenSimDocument Version 40000), through libxml2's text writer.
 *
 * The model's structure is OpenSim's already (msk_model.h), so the mapping
 * is one element per record:
 *   bodies       <Ground> (body 0) and <BodySet><Body>: mass, mass_center,
 *                inertia (Ixx Iyy Izz Ixy Ixz Iyz, both orders the same), the
 *                body's wrap surfaces in its <WrapObjectSet>;
 *   joints       <JointSet>: WeldJoint (no coordinate, every axis 0),
 *                PinJoint (kind "pin" in OpenSim's own layout), else a
 *                CustomJoint with its six TransformAxes (r1 r2 r3 in body-fixed
 *                order, then t1 t2 t3) and their functions; the joint frames
 *                are PhysicalOffsetFrames held by the joint (left out when a
 *                frame is the body's own);
 *   coordinates  in their joint (range, default, clamped, locked), ordered by
 *                first use in the SpatialTransform;
 *   coupled      <ConstraintSet><CoordinateCouplerConstraint>: the coupling
 *                function of the independent coordinate (the patella of the
 *                default model, paper eq. 6-8, is three coordinates of a
 *                CustomJoint coupled to knee_angle by PolynomialFunctions,
 *                which is how OpenSim's own knee models carry a patella);
 *   muscles      <ForceSet>, each in the OpenSim class of its curves
 *                (muscle_class below: Thelen2003Muscle, Schutte1993Muscle_
 *                Deprecated, Millard2012EquilibriumMuscle, DeGrooteFregly2016
 *                Muscle; msk's own law as Thelen2003Muscle with the constants
 *                of lib/muscle.c), GeometryPath with PathPoint,
 *                ConditionalPathPoint, MovingPathPoint and the PathWrapSet;
 *   passive      the passive joint moments and joint stops of msk's
 *                simulator (msk_passive.h) as ExpressionBasedCoordinateForce;
 *   ligaments    Blankevoort1991Ligament: OpenSim's class for the paper's
 *                eq. 4-5 (Blankevoort 1991), the same curve exactly
 *                (transition_strain = 2 el, slack_length = l0; OpenSim's
 *                damping_coefficient is per unit strain rate and linear
 *                stiffness, msk's damping in N s/m: c = damping l0 / k);
 *   groups       <ForceSet><groups><ObjectGroup>;
 *   markers      <MarkerSet><Marker>;
 *   contact      <ContactGeometrySet>: a ContactHalfSpace "floor" (the
 *                level floor y = 0 of lib/contact.c: Simbody's half space is
 *                x > 0 of its frame, outward normal -x; turned -90 deg about
 *                z it is y < 0 with normal +y, as OpenSim's models write
 *                it) and a ContactSphere per sphere,
 *                each with its SmoothSphereHalfSpaceForce.
 * Numbers are written with 17 significant digits, so every double reads
 * back bit for bit.  What OpenSim cannot hold (msk-only muscle fields such
 * as the FES recruitment, wrapping of every crossing segment, functions of
 * another joint's coordinate, how msk's own muscle law differs from
 * Thelen2003Muscle) is listed in rep, one line per kind, never dropped
 * silently.
 */
#include "msk.h"

#include <libxml/xmlwriter.h>

#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define PI MSK_PI

typedef struct wctx {
	xmlTextWriterPtr w;
	const msk_model *m;
	msk_msgs *rep;
	msk_err *err;
	const char *path;
	int rc;
	int nallseg;            /* paths with msk's every-segment wrapping */
	char what[160];         /* the element being written, for messages */
} wctx;

/* ---------------------------------------------------------------- writer */

static int xfail(wctx *c, int code, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 3, 4)))
#endif
	;
static int xfail(wctx *c, int code, const char *fmt, ...)
{
	char msg[400];
	va_list ap;
	if (c->rc) return c->rc;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	c->rc = code;
	msk_err_set(c->err, code, c->path, 0, 0, "%s", msg);
	return code;
}

static void report(wctx *c, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 2, 3)))
#endif
	;
static void report(wctx *c, const char *fmt, ...)
{
	char msg[480];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	if (c->rep && msk_msgs_add(c->rep, "%s", msg)) xfail(c, MSK_ENOMEM, "out of memory");
}

static void xchk(wctx *c, int r)
{
	if (r < 0) xfail(c, MSK_ENOMEM, "XML writer failed");
}

static void open_el(wctx *c, const char *tag, const char *name)
{
	if (c->rc) return;
	xchk(c, xmlTextWriterStartElement(c->w, (const xmlChar *)tag));
	if (name) xchk(c, xmlTextWriterWriteAttribute(c->w, (const xmlChar *)"name", (const xmlChar *)name));
}

/* an msk: attribute (MSK_OSIM_NS) on the element just opened */
static void msk_attr(wctx *c, const char *name, double v)
{
	char b[32];
	if (c->rc) return;
	if (!isfinite(v)) { xfail(c, MSK_ERANGE, "%s: msk:%s is not finite", c->what, name); return; }
	snprintf(b, sizeof b, "%.17g", v + 0.0);
	xchk(c, xmlTextWriterWriteAttributeNS(c->w, (const xmlChar *)"msk", (const xmlChar *)name, NULL,
	                                      (const xmlChar *)b));
}

static void close_el(wctx *c)
{
	if (c->rc) return;
	xchk(c, xmlTextWriterEndElement(c->w));
}

static void str_el(wctx *c, const char *tag, const char *s)
{
	if (c->rc) return;
	xchk(c, xmlTextWriterWriteElement(c->w, (const xmlChar *)tag, (const xmlChar *)s));
}

static void empty_el(wctx *c, const char *tag)
{
	open_el(c, tag, NULL);
	close_el(c);
}

/* "objects" then "groups" of an OpenSim Set: open_set ... close_set */
static void open_set(wctx *c, const char *tag, const char *name)
{
	open_el(c, tag, name);
	open_el(c, "objects", NULL);
}

static void close_set(wctx *c)
{
	close_el(c);            /* objects */
	empty_el(c, "groups");
	close_el(c);
}

/* n numbers, 17 significant digits (every double reads back exactly); a
 * number that is not finite fails the export naming the element */
static void nums_el(wctx *c, const char *tag, const double *v, int n)
{
	char *buf;
	size_t at = 0, cap = (size_t)n * 26 + 2;
	int i;
	if (c->rc) return;
	for (i = 0; i < n; i++)
		if (!isfinite(v[i])) {
			xfail(c, MSK_ERANGE, "%s: <%s> is %s: no OpenSim file written", c->what, tag,
			      isnan(v[i]) ? "NaN" : "infinite");
			return;
		}
	buf = malloc(cap);
	if (!buf) { xfail(c, MSK_ENOMEM, "out of memory"); return; }
	buf[0] = 0;
	for (i = 0; i < n; i++)
		at += (size_t)snprintf(buf + at, cap - at, "%s%.17g", i ? " " : "", v[i] + 0.0);
	str_el(c, tag, buf);
	free(buf);
}

static void num_el(wctx *c, const char *tag, double v) { nums_el(c, tag, &v, 1); }

static void int_el(wctx *c, const char *tag, int v)
{
	char b[24];
	snprintf(b, sizeof b, "%d", v);
	str_el(c, tag, b);
}

static void bool_el(wctx *c, const char *tag, int v) { str_el(c, tag, v ? "true" : "false"); }

static void what(wctx *c, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 2, 3)))
#endif
	;
static void what(wctx *c, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(c->what, sizeof c->what, fmt, ap);
	va_end(ap);
}

/* component path of a body's frame */
static void body_path(const msk_model *m, int b, char *buf, size_t n)
{
	if (b <= 0) snprintf(buf, n, "/ground");
	else snprintf(buf, n, "/bodyset/%s", m->body[b].name);
}

static void coord_path(const msk_model *m, int q, char *buf, size_t n)
{
	const msk_coord *co = &m->coord[q];
	if (co->joint >= 0 && co->joint < m->njoint)
		snprintf(buf, n, "/jointset/%s/%s", m->joint[co->joint].name, co->name);
	else
		snprintf(buf, n, "%s", co->name);
}

/* ---------------------------------------------------------------- functions */

/* One msk_fn as its OpenSim Function element (name: its property name, or
 * NULL).  with_scale: a scale other than 1 as a MultiplierFunction around
 * it (a coupler carries its scale in scale_factor instead). */
static void fn_el(wctx *c, const msk_fn *f, const char *name, int with_scale)
{
	int i;
	if (c->rc) return;
	if (with_scale && f->scale != 1) {
		open_el(c, "MultiplierFunction", name);
		open_el(c, "function", NULL);
		fn_el(c, f, NULL, 0);
		close_el(c);
		num_el(c, "scale", f->scale);
		close_el(c);
		return;
	}
	switch (f->type) {
	case MSK_FN_CONST:
		open_el(c, "Constant", name);
		num_el(c, "value", f->n ? f->y[0] : 0);
		close_el(c);
		break;
	case MSK_FN_LINEAR: {
		double k[2] = { f->n > 0 ? f->y[0] : 0, f->n > 1 ? f->y[1] : 0 };
		open_el(c, "LinearFunction", name);
		nums_el(c, "coefficients", k, 2);
		close_el(c);
		break;
	}
	case MSK_FN_POLY: {
		/* OpenSim: highest power first */
		double *k = malloc(sizeof *k * (size_t)(f->n ? f->n : 1));
		if (!k) { xfail(c, MSK_ENOMEM, "out of memory"); return; }
		for (i = 0; i < f->n; i++) k[i] = f->y[f->n - 1 - i];
		if (!f->n) k[0] = 0;
		open_el(c, "PolynomialFunction", name);
		nums_el(c, "coefficients", k, f->n ? f->n : 1);
		close_el(c);
		free(k);
		break;
	}
	case MSK_FN_SIMM:
	case MSK_FN_SPLINE:
	case MSK_FN_PWLINEAR:
		open_el(c, f->type == MSK_FN_SIMM ? "SimmSpline" : f->type == MSK_FN_SPLINE ? "GCVSpline"
		        : "PiecewiseLinearFunction", name);
		if (f->type == MSK_FN_SPLINE) {
			/* GCVSpline of half order 2 without smoothing: the natural
			 * cubic interpolating spline (Woltring 1986) */
			int_el(c, "half_order", 2);
			num_el(c, "error_variance", 0);
		}
		nums_el(c, "x", f->x, f->n);
		nums_el(c, "y", f->y, f->n);
		close_el(c);
		break;
	default:
		xfail(c, MSK_EUNSUP, "%s: function type %d has no OpenSim form", c->what, f->type);
	}
}

static int fn_is_const(const msk_fn *f, double v)
{
	return f->type == MSK_FN_CONST && (f->n ? f->y[0] : 0) * f->scale == v;
}

static int fn_is_identity(const msk_fn *f)
{
	return f->type == MSK_FN_LINEAR && f->n == 2 && f->y[0] * f->scale == 1 && f->y[1] == 0;
}

/* ---------------------------------------------------------------- bodies */

static const char *wrap_tag(int type)
{
	switch (type) {
	case MSK_WRAP_SPHERE: return "WrapSphere";
	case MSK_WRAP_CYLINDER: return "WrapCylinder";
	case MSK_WRAP_ELLIPSOID: return "WrapEllipsoid";
	default: return "WrapTorus";
	}
}

static void wrapset(wctx *c, int b)
{
	const msk_model *m = c->m;
	int i;
	open_set(c, "WrapObjectSet", "wrapobjectset");
	for (i = 0; i < m->nwrap; i++) {
		const msk_wrap *w = &m->wrap[i];
		char q[8];
		if (w->body != b) continue;
		what(c, "wrap object '%s'", w->name);
		open_el(c, wrap_tag(w->type), w->name);
		nums_el(c, "xyz_body_rotation", w->rot, 3);
		nums_el(c, "translation", w->trans, 3);
		bool_el(c, "active", w->active);
		if (w->quad_axis < 0) snprintf(q, sizeof q, "all");
		else snprintf(q, sizeof q, "%c%c", w->quad_sign < 0 ? '-' : '+', 'x' + w->quad_axis);
		str_el(c, "quadrant", q);
		switch (w->type) {
		case MSK_WRAP_SPHERE: num_el(c, "radius", w->dim[0]); break;
		case MSK_WRAP_CYLINDER: num_el(c, "radius", w->dim[0]); num_el(c, "length", w->dim[1]); break;
		case MSK_WRAP_ELLIPSOID: nums_el(c, "dimensions", w->dim, 3); break;
		default: num_el(c, "inner_radius", w->dim[0]); num_el(c, "outer_radius", w->dim[1]);
		}
		close_el(c);
	}
	close_set(c);
}

static void bodies(wctx *c)
{
	const msk_model *m = c->m;
	const msk_body *g = &m->body[0];
	int i;
	if (strcmp(g->name, "ground"))
		report(c, "ground body '%s': written as OpenSim's <Ground name=\"ground\">", g->name);
	if (g->mass != 0)
		report(c, "ground body '%s': its mass %s kg has no place in OpenSim's Ground: left out",
		       g->name, msk_num(g->mass).s);
	open_el(c, "Ground", "ground");
	wrapset(c, 0);
	close_el(c);
	open_set(c, "BodySet", "bodyset");
	for (i = 1; i < m->nbody; i++) {
		const msk_body *b = &m->body[i];
		what(c, "body '%s'", b->name);
		open_el(c, "Body", b->name);
		num_el(c, "mass", b->mass);
		nums_el(c, "mass_center", b->com, 3);
		nums_el(c, "inertia", b->inertia, 6);
		wrapset(c, i);
		close_el(c);
	}
	close_set(c);
}

/* ---------------------------------------------------------------- joints */

static int zero3(const double v[3]) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }

/* the coordinates of joint j, ordered by first use in its axes r1..t3, then
 * those no axis uses; returns the count */
static int joint_coords(const msk_model *m, int j, int *out, int cap)
{
	int n = 0, k, q;
	for (k = 0; k < 6; k++) {
		int a = m->joint[j].ax[k].coord, seen = 0;
		if (a < 0 || a >= m->ncoord || m->coord[a].joint != j) continue;
		for (q = 0; q < n; q++) seen |= out[q] == a;
		if (!seen && n < cap) out[n++] = a;
	}
	for (q = 0; q < m->ncoord; q++) {
		int seen = 0;
		if (m->coord[q].joint != j) continue;
		for (k = 0; k < n; k++) seen |= out[k] == q;
		if (!seen && n < cap) out[n++] = q;
	}
	return n;
}

static int is_weld(const msk_joint *jt, int nc)
{
	int k;
	if (nc) return 0;
	for (k = 0; k < 6; k++)
		if (jt->ax[k].coord >= 0 || !fn_is_const(&jt->ax[k].fn, 0)) return 0;
	return 1;
}

/* PinJoint: one coordinate turning about the joint frame's z (OpenSim's
 * layout, lib/osim.c's JT table) and nothing else */
static int is_pin(const msk_joint *jt, int nc, int q)
{
	int k;
	if (strcmp(jt->kind, "pin") || nc != 1) return 0;
	if (jt->ax[0].coord != q || !fn_is_identity(&jt->ax[0].fn)) return 0;
	if (jt->ax[0].axis[0] != 0 || jt->ax[0].axis[1] != 0 || jt->ax[0].axis[2] != 1) return 0;
	for (k = 1; k < 6; k++)
		if (jt->ax[k].coord >= 0 || !fn_is_const(&jt->ax[k].fn, 0)) return 0;
	return 1;
}

static void coordinate(wctx *c, int q)
{
	const msk_coord *co = &c->m->coord[q];
	double r[2] = { co->lo, co->hi };
	what(c, "coordinate '%s'", co->name);
	open_el(c, "Coordinate", co->name);
	num_el(c, "default_value", co->def);
	num_el(c, "default_speed_value", 0);
	nums_el(c, "range", r, 2);
	bool_el(c, "clamped", co->clamped);
	bool_el(c, "locked", co->locked);
	empty_el(c, "prescribed_function");
	bool_el(c, "prescribed", 0);
	bool_el(c, "is_free_to_satisfy_constraints", 0);
	close_el(c);
}

/* the frame a joint names: the body itself, or an offset frame it holds */
static void frame_ref(wctx *c, const char *socket, int body, const double loc[3], const double ori[3],
                      char *ofs, size_t n)
{
	char bp[MSK_NAME + 16];
	body_path(c->m, body, bp, sizeof bp);
	if (zero3(loc) && zero3(ori)) {
		ofs[0] = 0;
		str_el(c, socket, bp);
	} else {
		snprintf(ofs, n, "%s_offset", body > 0 ? c->m->body[body].name : "ground");
		str_el(c, socket, ofs);
	}
}

static void offset_frame(wctx *c, const char *name, int body, const double loc[3], const double ori[3])
{
	char bp[MSK_NAME + 16];
	body_path(c->m, body, bp, sizeof bp);
	open_el(c, "PhysicalOffsetFrame", name);
	str_el(c, "socket_parent", bp);
	nums_el(c, "translation", loc, 3);
	nums_el(c, "orientation", ori, 3);
	close_el(c);
}

static void joint(wctx *c, int j)
{
	static const char *sn[6] = { "rotation1", "rotation2", "rotation3",
	                             "translation1", "translation2", "translation3" };
	const msk_model *m = c->m;
	const msk_joint *jt = &m->joint[j];
	int qs[64], nc = joint_coords(m, j, qs, 64), k, weld = is_weld(jt, nc), pin = !weld && is_pin(jt, nc, nc ? qs[0] : -1);
	char pofs[MSK_NAME + 8], cofs[MSK_NAME + 8];
	const char *cls = weld ? "WeldJoint" : pin ? "PinJoint" : "CustomJoint";
	what(c, "joint '%s'", jt->name);
	if (strcmp(jt->kind, "custom") && strcmp(jt->kind, "weld") && strcmp(jt->kind, "pin") && jt->kind[0])
		report(c, "joint '%s' (%s): written as a %s with the same transform axes", jt->name, jt->kind, cls);
	open_el(c, cls, jt->name);
	frame_ref(c, "socket_parent_frame", jt->parent, jt->p_loc, jt->p_ori, pofs, sizeof pofs);
	frame_ref(c, "socket_child_frame", jt->child, jt->c_loc, jt->c_ori, cofs, sizeof cofs);
	if (nc) {
		open_el(c, "coordinates", NULL);
		for (k = 0; k < nc; k++) coordinate(c, qs[k]);
		close_el(c);
	}
	what(c, "joint '%s'", jt->name);
	if (pofs[0] || cofs[0]) {
		open_el(c, "frames", NULL);
		if (pofs[0]) offset_frame(c, pofs, jt->parent, jt->p_loc, jt->p_ori);
		if (cofs[0]) offset_frame(c, cofs, jt->child, jt->c_loc, jt->c_ori);
		close_el(c);
	}
	if (!weld && !pin) {
		open_el(c, "SpatialTransform", NULL);
		for (k = 0; k < 6; k++) {
			const msk_taxis *a = &jt->ax[k];
			int q = a->coord;
			what(c, "joint '%s' %s", jt->name, sn[k]);
			open_el(c, "TransformAxis", sn[k]);
			if (q >= 0 && q < m->ncoord && m->coord[q].joint != j) {
				/* OpenSim's axes take their own joint's coordinates only */
				double v = msk_fn_eval(&a->fn, m->coord[q].def, NULL, NULL);
				msk_fn f;
				report(c, "joint '%s' %s: function of coordinate '%s' of another joint: written as "
				       "its value at that coordinate's default (%s)", jt->name, sn[k], m->coord[q].name,
				       msk_num(v).s);
				str_el(c, "coordinates", "");
				nums_el(c, "axis", a->axis, 3);
				memset(&f, 0, sizeof f);
				msk_fn_clear(&f);
				if (msk_fn_set(&f, MSK_FN_CONST, 1, NULL, &v)) xfail(c, MSK_ENOMEM, "out of memory");
				fn_el(c, &f, "function", 1);
				msk_fn_clear(&f);
			} else {
				str_el(c, "coordinates", q >= 0 && q < m->ncoord ? m->coord[q].name : "");
				nums_el(c, "axis", a->axis, 3);
				fn_el(c, &a->fn, "function", 1);
			}
			close_el(c);
		}
		close_el(c);
	}
	close_el(c);
}

static void joints(wctx *c)
{
	int j;
	open_set(c, "JointSet", "jointset");
	for (j = 0; j < c->m->njoint; j++) joint(c, j);
	close_set(c);
}

static void constraints(wctx *c)
{
	const msk_model *m = c->m;
	int q;
	open_set(c, "ConstraintSet", "constraintset");
	for (q = 0; q < m->ncoord; q++) {
		const msk_coord *co = &m->coord[q];
		char nm[MSK_NAME + 16];
		if (co->indep < 0 || co->indep >= m->ncoord) continue;
		snprintf(nm, sizeof nm, "%s_coupler", co->name);
		what(c, "coupler of coordinate '%s'", co->name);
		open_el(c, "CoordinateCouplerConstraint", nm);
		bool_el(c, "isEnforced", 1);
		open_el(c, "coupled_coordinates_function", NULL);
		fn_el(c, &co->couple, NULL, 0);
		close_el(c);
		str_el(c, "independent_coordinate_names", m->coord[co->indep].name);
		str_el(c, "dependent_coordinate_name", co->name);
		num_el(c, "scale_factor", co->couple.scale);
		close_el(c);
	}
	close_set(c);
}

/* ---------------------------------------------------------------- paths */

static const char *wrap_method(int me)
{
	return me == 1 ? "midpoint" : me == 2 ? "axial" : "hybrid";
}

static void path(wctx *c, const char *who, int p0, int np, int w0, int nw)
{
	const msk_model *m = c->m;
	int i, k, allseg = 0;
	open_el(c, "GeometryPath", "geometrypath");
	open_set(c, "PathPointSet", "pathpointset");
	for (i = 0; i < np; i++) {
		const msk_ppoint *p = &m->pt[p0 + i];
		char nm[MSK_NAME + 16], bp[MSK_NAME + 16], cp[2 * MSK_NAME + 16];
		snprintf(nm, sizeof nm, "%s-P%d", who, i + 1);
		body_path(m, p->body, bp, sizeof bp);
		what(c, "path point %d of '%s'", i + 1, who);
		if (p->type == MSK_PT_MOVING) {
			static const char *loc[3] = { "x_location", "y_location", "z_location" };
			static const char *soc[3] = { "socket_x_coordinate", "socket_y_coordinate", "socket_z_coordinate" };
			int any = -1;
			for (k = 0; k < 3; k++)
				if (p->mcoord[k] >= 0 && p->mcoord[k] < m->ncoord) any = p->mcoord[k];
			open_el(c, "MovingPathPoint", nm);
			str_el(c, "socket_parent_frame", bp);
			for (k = 0; k < 3; k++) {
				int q = p->mcoord[k] >= 0 && p->mcoord[k] < m->ncoord ? p->mcoord[k] : -1;
				open_el(c, loc[k], NULL);
				if (q >= 0) {
					fn_el(c, &p->mfn[k], NULL, 1);
				} else {
					/* fixed along this axis: a constant (of any coordinate:
					 * OpenSim wants each socket connected) */
					msk_fn f;
					double v = msk_fn_eval(&p->mfn[k], 0, NULL, NULL);
					memset(&f, 0, sizeof f);
					msk_fn_clear(&f);
					if (msk_fn_set(&f, MSK_FN_CONST, 1, NULL, &v)) xfail(c, MSK_ENOMEM, "out of memory");
					fn_el(c, &f, NULL, 1);
					msk_fn_clear(&f);
				}
				close_el(c);
			}
			for (k = 0; k < 3; k++) {
				int q = p->mcoord[k] >= 0 && p->mcoord[k] < m->ncoord ? p->mcoord[k] : any;
				if (q < 0) continue;
				coord_path(m, q, cp, sizeof cp);
				str_el(c, soc[k], cp);
			}
			if (any < 0)
				report(c, "path point %d of '%s': moving point without a coordinate: its sockets are "
				       "left unconnected", i + 1, who);
			close_el(c);
		} else if (p->type == MSK_PT_COND && p->coord >= 0 && p->coord < m->ncoord) {
			double r[2] = { p->lo, p->hi };
			open_el(c, "ConditionalPathPoint", nm);
			str_el(c, "socket_parent_frame", bp);
			nums_el(c, "location", p->loc, 3);
			coord_path(m, p->coord, cp, sizeof cp);
			str_el(c, "socket_coordinate", cp);
			nums_el(c, "range", r, 2);
			close_el(c);
		} else {
			open_el(c, "PathPoint", nm);
			str_el(c, "socket_parent_frame", bp);
			nums_el(c, "location", p->loc, 3);
			close_el(c);
		}
	}
	close_set(c);
	open_set(c, "PathWrapSet", "pathwrapset");
	for (i = 0; i < nw; i++) {
		const msk_pathwrap *pw = &m->pw[w0 + i];
		char nm[32];
		double r[2] = { pw->range[0], pw->range[1] };
		if (pw->wrap < 0 || pw->wrap >= m->nwrap) continue;
		snprintf(nm, sizeof nm, "pathwrap%d", i + 1);
		what(c, "path wrap %d of '%s'", i + 1, who);
		open_el(c, "PathWrap", nm);
		if (pw->allseg) msk_attr(c, "all_segments", 1);
		str_el(c, "wrap_object", m->wrap[pw->wrap].name);
		str_el(c, "method", wrap_method(pw->method));
		nums_el(c, "range", r, 2);
		close_el(c);
		allseg |= pw->allseg;
	}
	close_set(c);
	close_el(c);
	c->nallseg += allseg != 0;
}

/* ---------------------------------------------------------------- forces */

/* The OpenSim muscle class of a muscle, and the parameters of its force
 * law: each imported curve family is written as its own class with the
 * curve parameters the importer read (lib/osim.c read_curves), so export
 * then import gives the same family and every parameter back:
 *   thelen    Thelen2003Muscle (KshapeActive ... Flen);
 *   schutte   Schutte1993Muscle_Deprecated: its splines (SimmSpline, the
 *             algorithm of OpenSim's NaturalCubicSpline), damping, and the
 *             activation constants (time_scale, activation1, activation2)
 *             that the importer turns back into tau_act and tau_deact;
 *   millard   Millard2012EquilibriumMuscle: the four curve objects with the
 *             22 parameters, fiber_damping;
 *   degroote  DeGrooteFregly2016Muscle: its three curve parameters,
 *             fiber_damping.
 * msk's own law (lib/muscle.c, paper eq. 1-3; family 0) has no OpenSim
 * class: it is Thelen 2003's curve family with the Thelen2003Muscle
 * constants of OpenSim's gait2392 model (KshapeActive 0.5, KshapePassive 4,
 * FmaxMuscleStrain 0.6, FmaxTendonStrain 0.033 = the paper's 3.3 %, Af 0.3,
 * Flen 1.8, fv_linear_extrap_threshold 0.95), so it is written as that
 * class; what differs is reported with numbers (paper_vs_thelen). */
enum { CLASS_THELEN = 0, CLASS_SCHUTTE, CLASS_MILLARD, CLASS_DEGROOTE };

static int muscle_class(const msk_muscle *u)
{
	switch (u->cv.family) {
	case MSK_CURVES_SCHUTTE: return CLASS_SCHUTTE;
	case MSK_CURVES_MILLARD: return CLASS_MILLARD;
	case MSK_CURVES_DEGROOTE: return CLASS_DEGROOTE;
	}
	return CLASS_THELEN;
}

/* OpenSim's Thelen2003Muscle curves with the paper law's constants
 * (opensim-core Thelen2003Muscle.cpp calcfpe, calcfse, and the force-
 * velocity curve its calcdlceN inverts, at full activation), against
 * msk's: the largest differences (x f0) of the passive curve over
 * l = 1..1.6 lopt, the tendon over strain 0..0.05 and the force-velocity
 * multiplier over v = -1..0.7 vmax (below OpenSim's linear extrapolation)
 * into d[0..2].  The active force-length curve is the same Gaussian. */
static void paper_vs_thelen(double d[3])
{
	const double kpe = 4, e0m = 0.6, e0t = 0.033, af = 0.3, flen = 1.8;
	const double etoe = 99 * e0t * exp(3.0) / (166 * exp(3.0) - 67), ftoe = 0.33, klin = 1.712 / e0t;
	const double kv = (2 + 2 / af) / (flen - 1);
	int i;
	d[0] = d[1] = d[2] = 0;
	for (i = 0; i <= 600; i++) {
		double l = 1 + i * 0.001, e = i * 0.05 / 600, v = -1 + i * 1.7 / 600, f;
		f = (exp(kpe * (l - 1) / e0m) - 1) / (exp(kpe) - 1);
		d[0] = fmax(d[0], fabs(f - msk_mtu_fpe(l, NULL)));
		f = e > etoe ? klin * (e - etoe) + ftoe : e > 0 ? ftoe / (exp(3.0) - 1) * (exp(3 * e / etoe) - 1) : 0;
		d[1] = fmax(d[1], fabs(f - msk_mtu_ft(e, NULL)));
		f = v <= 0 ? (1 + v) / (1 - v / af) : (1 + kv * flen * v) / (1 + kv * v);
		d[2] = fmax(d[2], fabs(f - msk_mtu_fv(v, NULL)));
	}
}

/* the muscle fields no OpenSim class holds, as msk: attributes */
static void msk_attrs_muscle(wctx *c, const msk_muscle *u)
{
	msk_attr(c, "damping", u->damping);
	msk_attr(c, "slow_frac", u->slow_frac);
	msk_attr(c, "recruit", u->recruit == MSK_RECRUIT_FES);
	msk_attr(c, "u_rec", u->u_rec);
	msk_attr(c, "lmt_max", u->lmt_max);
	msk_attr(c, "mass", u->mass);
	msk_attr(c, "pcsa", u->pcsa);
	msk_attr(c, "placeholder", u->placeholder);
	/* the time constants and the floor of the activation as msk has them
	 * (the Schutte class's constants are derived; DeGroote has no floor) */
	msk_attr(c, "tau_act", u->tau_act);
	msk_attr(c, "tau_deact", u->tau_deact);
	msk_attr(c, "amin", u->amin);
	if (u->cv.family == MSK_CURVES_PAPER) msk_attr(c, "paper_law", 1);
	if (u->vmax0 > 0) msk_attr(c, "vmax0", u->vmax0);
	if (u->rigid_tendon) msk_attr(c, "rigid_tendon", 1);
}

/* a Schutte curve (knots x, y) as its SimmSpline */
static void spline_el(wctx *c, const char *tag, const msk_curve *k)
{
	open_el(c, tag, NULL);
	if (k->n) {
		open_el(c, "SimmSpline", "function");
		nums_el(c, "x", k->x, k->n);
		nums_el(c, "y", k->y, k->n);
		close_el(c);
	}
	close_el(c);
}

/* the parameters of family fam held by element elem (NULL: the muscle) */
static void curve_pars(wctx *c, const msk_mcurves *cv, const char *elem)
{
	int i, np = msk_mtu_curves_npar(cv->family);
	for (i = 0; i < np; i++) {
		const char *el, *nm = msk_mtu_curves_par(cv->family, i, &el, NULL);
		if (nm && (el ? elem && !strcmp(el, elem) : !elem)) num_el(c, nm, cv->par[i]);
	}
}

static void muscle(wctx *c, const msk_muscle *u)
{
	static const char *tag[] = { "Thelen2003Muscle", "Schutte1993Muscle_Deprecated",
		"Millard2012EquilibriumMuscle", "DeGrooteFregly2016Muscle" };
	int k = muscle_class(u);
	what(c, "muscle '%s'", u->name);
	open_el(c, tag[k], u->name);
	msk_attrs_muscle(c, u);
	bool_el(c, "appliesForce", 1);
	path(c, u->name, u->p0, u->np, u->w0, u->nw);
	what(c, "muscle '%s'", u->name);
	if (k != CLASS_DEGROOTE) num_el(c, "optimal_force", 1);  /* DeGroote refuses it */
	num_el(c, "max_isometric_force", u->f0);
	num_el(c, "optimal_fiber_length", u->lopt);
	num_el(c, "tendon_slack_length", u->lts);
	num_el(c, "pennation_angle_at_optimal", u->alpha0);
	num_el(c, "max_contraction_velocity", u->vmax);
	switch (k) {
	case CLASS_SCHUTTE: {
		/* Schutte 1993: da/dt = (u - a)(a1 u + a2) / time_scale; the
		 * importer's tau_act = ts/(a1 + a2), tau_deact = ts/a2 */
		double ts = 0.1, a2 = ts / u->tau_deact;
		num_el(c, "time_scale", ts);
		num_el(c, "activation1", fmax(0, ts / u->tau_act - a2));
		num_el(c, "activation2", a2);
		num_el(c, "damping", u->damping);
		spline_el(c, "tendon_force_length_curve", &u->cv.ft);
		spline_el(c, "active_force_length_curve", &u->cv.fl);
		spline_el(c, "passive_force_length_curve", &u->cv.fpe);
		spline_el(c, "force_velocity_curve", &u->cv.fv);
		break;
	}
	case CLASS_MILLARD: {
		static const char *el[] = { "ActiveForceLengthCurve", "ForceVelocityCurve",
			"FiberForceLengthCurve", "TendonForceLengthCurve" };
		int i;
		num_el(c, "fiber_damping", u->damping);
		num_el(c, "activation_time_constant", u->tau_act);
		num_el(c, "deactivation_time_constant", u->tau_deact);
		num_el(c, "minimum_activation", u->amin);
		if (u->rigid_tendon) bool_el(c, "ignore_tendon_compliance", 1);
		for (i = 0; i < 4; i++) {
			char nm[MSK_NAME + 32];
			snprintf(nm, sizeof nm, "%s_%s", u->name, el[i]);
			open_el(c, el[i], nm);
			curve_pars(c, &u->cv, el[i]);
			close_el(c);
		}
		break;
	}
	case CLASS_DEGROOTE:
		num_el(c, "activation_time_constant", u->tau_act);
		num_el(c, "deactivation_time_constant", u->tau_deact);
		num_el(c, "fiber_damping", u->damping);
		curve_pars(c, &u->cv, NULL);
		break;
	case CLASS_THELEN:
	default:
		if (u->cv.family == MSK_CURVES_THELEN) {
			curve_pars(c, &u->cv, NULL);
		} else {
			/* the paper law's constants (above) */
			num_el(c, "FmaxTendonStrain", 0.033);
			num_el(c, "FmaxMuscleStrain", 0.6);
			num_el(c, "KshapeActive", 0.5);
			num_el(c, "KshapePassive", 4);
			num_el(c, "Af", 0.3);
			num_el(c, "Flen", 1.8);
		}
		num_el(c, "fv_linear_extrap_threshold", 0.95);
		num_el(c, "activation_time_constant", u->tau_act);
		num_el(c, "deactivation_time_constant", u->tau_deact);
		num_el(c, "minimum_activation", u->amin);
		break;
	}
	close_el(c);
}

static void ligament(wctx *c, const msk_ligament *l)
{
	double l0 = l->l0 > 0 ? l->l0 : msk_lig_l0(l->lr, l->er), el = l->el > 0 ? l->el : 0.03;
	what(c, "ligament '%s'", l->name);
	open_el(c, "Blankevoort1991Ligament", l->name);
	msk_attr(c, "lr", l->lr);
	msk_attr(c, "er", l->er);
	msk_attr(c, "damping", l->damping);
	bool_el(c, "appliesForce", 1);
	path(c, l->name, l->p0, l->np, l->w0, l->nw);
	what(c, "ligament '%s'", l->name);
	num_el(c, "linear_stiffness", l->k);
	num_el(c, "transition_strain", 2 * el);
	num_el(c, "damping_coefficient", l->damping * l0);
	num_el(c, "slack_length", l0);
	close_el(c);
	if (l->damping > 0)
		report(c, "ligament '%s': OpenSim damps only while lengthening, phased in over 1 %% strain; msk "
		       "while stretched", l->name);
}

static void contact_forces(wctx *c)
{
	const msk_model *m = c->m;
	int i;
	for (i = 0; i < m->nsphere; i++) {
		const msk_csphere *s = &m->sphere[i];
		char nm[MSK_NAME + 16], ref[MSK_NAME + 32];
		snprintf(nm, sizeof nm, "%s_floor", s->name);
		what(c, "contact sphere '%s'", s->name);
		open_el(c, "SmoothSphereHalfSpaceForce", nm);
		bool_el(c, "appliesForce", 1);
		snprintf(ref, sizeof ref, "/contactgeometryset/%s", s->name);
		str_el(c, "socket_sphere", ref);
		str_el(c, "socket_half_space", "/contactgeometryset/floor");
		num_el(c, "stiffness", s->par.stiffness);
		num_el(c, "dissipation", s->par.dissipation);
		num_el(c, "static_friction", s->par.mu_s);
		num_el(c, "dynamic_friction", s->par.mu_d);
		num_el(c, "viscous_friction", s->par.mu_v);
		num_el(c, "transition_velocity", s->par.vt);
		num_el(c, "constant_contact_force", s->par.cf);
		num_el(c, "hertz_smoothing", s->par.bd);
		num_el(c, "hunt_crossley_smoothing", s->par.bv);
		close_el(c);
	}
}

/* The passive joint moments and the joint stops msk's simulator applies
 * (msk_passive.h; lib/sim_passive.c) as ExpressionBasedCoordinateForce:
 * OpenSim evaluates the same law exactly (msk_passive_expr; Lepton's exp,
 * min, max and step).  CoordinateLimitForce is not used: its stops ramp
 * in over a transition and its damping acts whichever way the joint moves,
 * where msk's stop is a spring-damper that only pushes.  Written for the
 * free rotational coordinates (not locked, not coupled); msk's importer
 * recognises them by msk:passive (lib/osim.c). */
static void passive_forces(wctx *c)
{
	const msk_model *m = c->m;
	int i, k, npas = 0, nstop = 0;
	char expr[640], nm[MSK_NAME + 16];
	for (i = 0; i < m->ncoord; i++) {
		const msk_coord *co = &m->coord[i];
		const msk_passive *p = msk_passive_find(co->name);
		if (co->type != MSK_COORD_ROT || co->locked || co->indep >= 0) continue;
		for (k = 0; k < 2; k++) {
			if (k == 0 ? !p : !co->clamped) continue;
			what(c, "coordinate '%s'", co->name);
			if (!(k == 0 || (isfinite(co->lo) && isfinite(co->hi)))) {
				xfail(c, MSK_ERANGE, "%s: range not finite: no OpenSim file written", c->what);
				return;
			}
			msk_passive_expr(k == 0 ? p : NULL, co->lo, co->hi, MSK_PASSIVE_STOP_K, MSK_PASSIVE_STOP_D,
			                 expr, sizeof expr);
			snprintf(nm, sizeof nm, "%s_%s", co->name, k == 0 ? "passive" : "stop");
			open_el(c, "ExpressionBasedCoordinateForce", nm);
			msk_attr(c, "passive", k == 0 ? 1 : 2);
			bool_el(c, "appliesForce", 1);
			str_el(c, "coordinate", co->name);
			str_el(c, "expression", expr);
			close_el(c);
			if (k == 0) npas++; else nstop++;
		}
	}
	if (npas + nstop)
		report(c, "%d passive joint moments and %d joint stops of msk's simulator written as "
		       "ExpressionBasedCoordinateForce (the same law; OpenSim applies them whatever simulate -P "
		       "or its stop options say)", npas, nstop);
}

static void forces(wctx *c)
{
	const msk_model *m = c->m;
	int i, k, nrec = 0, nmeta = 0, ndamp = 0;
	double damp = 0;
	open_set(c, "ForceSet", "forceset");
	for (i = 0; i < m->nmus; i++) muscle(c, &m->mus[i]);
	{
		/* what each class does not carry as msk has it */
		int k, npaper = 0, nschutte = 0, ndeg = 0;
		for (i = 0; i < m->nmus; i++) {
			int f = m->mus[i].cv.family;
			npaper += f == MSK_CURVES_PAPER;
			nschutte += f == MSK_CURVES_SCHUTTE;
			ndeg += f == MSK_CURVES_DEGROOTE && m->mus[i].amin != 0;
		}
		if (npaper) {
			double d[3];
			paper_vs_thelen(d);
			report(c, "%d muscle%s: msk's Hill law (paper eq. 1-3) has no OpenSim class: written as Thelen2003Muscle "
			       "with its constants, whose curves differ from msk's by at most %.2g f0 (passive force-length, "
			       "1-1.6 lopt), %.2g f0 (tendon, strain 0-5 %%) and %.2g (force-velocity multiplier, -1 to 0.7 vmax: "
			       "Thelen's lengthening slope is twice msk's), the active force-length is the same; OpenSim's Thelen "
			       "also scales vmax by 0.25 + 0.75 a", npaper, npaper == 1 ? "" : "s", d[0], d[1], d[2]);
		}
		if (nschutte)
			report(c, "%d muscle%s: Schutte1993Muscle_Deprecated's activation law is (u - a)(a1 u + a2)/time_scale, "
			       "msk's Thelen's: written with the same rise and decay time constants at u = 1 and u = 0 "
			       "(msk's kept as msk:tau_act, msk:tau_deact)", nschutte, nschutte == 1 ? "" : "s");
		if (ndeg)
			report(c, "%d muscle%s: DeGrooteFregly2016Muscle has no minimum activation (kept as msk:amin)",
			       ndeg, ndeg == 1 ? "" : "s");
		/* what OpenSim 4's Thelen2003Muscle has no property for */
		for (k = 0, i = 0; i < m->nmus; i++) k += m->mus[i].vmax0 > 0;
		if (k) report(c, "%d muscles' OpenSim 2.x Vmax0 (their force-velocity law; OpenSim 4's Thelen2003Muscle scales Vmax by 0.25 + 0.75 a; kept as msk:vmax0, which OpenSim ignores)", k);
		for (k = 0, i = 0; i < m->nmus; i++) k += m->mus[i].rigid_tendon;
		if (k) report(c, "%d muscles' rigid tendons (ignore_tendon_compliance; written as ignore_tendon_compliance on Millard2012EquilibriumMuscle, elastic in the other classes; kept as msk:rigid_tendon)", k);
	}
	for (i = 0; i < m->nlig; i++) ligament(c, &m->lig[i]);
	contact_forces(c);
	passive_forces(c);
	close_el(c);            /* objects */
	open_el(c, "groups", NULL);
	for (i = 0; i < m->ngroup; i++) {
		const msk_group *g = &m->group[i];
		size_t cap = 1, at = 0;
		char *s;
		for (k = 0; k < g->n; k++) cap += strlen(m->mus[g->mus[k]].name) + 1;
		s = malloc(cap);
		if (!s) { xfail(c, MSK_ENOMEM, "out of memory"); break; }
		s[0] = 0;
		for (k = 0; k < g->n; k++)
			at += (size_t)snprintf(s + at, cap - at, "%s%s", k ? " " : "", m->mus[g->mus[k]].name);
		open_el(c, "ObjectGroup", g->name);
		str_el(c, "members", s);
		close_el(c);
		free(s);
	}
	close_el(c);            /* groups */
	close_el(c);            /* ForceSet */
	/* what the muscle classes cannot hold */
	for (i = 0; i < m->nmus; i++) {
		const msk_muscle *u = &m->mus[i];
		msk_muscle d;
		memset(&d, 0, sizeof d);
		msk_muscle_defaults(&d);
		if (u->recruit != d.recruit || u->u_rec != d.u_rec || u->slow_frac != d.slow_frac) nrec++;
		if (u->lmt_max != 0 || u->mass != 0 || u->pcsa != 0) nmeta++;
		if (u->damping != 0 && muscle_class(u) == CLASS_THELEN) { ndamp++; damp = u->damping; }
	}
	if (ndamp)
		report(c, "%d muscle%s: the parallel fibre damping (normalised, e.g. %s; Millard 2013's, used by "
		       "msk's forward dynamics) has no Thelen2003Muscle property (kept as msk:damping, which OpenSim ignores)", ndamp,
		       ndamp == 1 ? "" : "s", msk_num(damp).s);
	if (nrec)
		report(c, "%d muscle%s: FES recruitment (slow_frac, recruit, u_rec) has no OpenSim property (kept as msk: attributes)",
		       nrec, nrec == 1 ? "" : "s");
	if (nmeta)
		report(c, "%d muscle%s: lmt_max, mass and PCSA (Table 4 data, not used by the force law) have no "
		       "OpenSim property (kept as msk: attributes)", nmeta, nmeta == 1 ? "" : "s");
	for (i = 0; i < m->nlig; i++)
		if (m->lig[i].er != 0) {
			report(c, "ligaments: the reference length and strain (lr, er; Table 5) are written as the "
			       "zero-load length l0 = lr/(1+er) (OpenSim's slack_length; lr, er kept as msk: attributes): the force is the same");
			break;
		}
}

static void markers(wctx *c)
{
	const msk_model *m = c->m;
	int i;
	open_set(c, "MarkerSet", "markerset");
	for (i = 0; i < m->nmark; i++) {
		const msk_marker *k = &m->mark[i];
		char bp[MSK_NAME + 16];
		body_path(m, k->body, bp, sizeof bp);
		what(c, "marker '%s'", k->name);
		open_el(c, "Marker", k->name);
		str_el(c, "socket_parent_frame", bp);
		nums_el(c, "location", k->loc, 3);
		bool_el(c, "fixed", k->fixed);
		close_el(c);
	}
	close_set(c);
}

static void contact_geometry(wctx *c)
{
	const msk_model *m = c->m;
	static const double zero[3] = { 0, 0, 0 }, floor_ori[3] = { 0, 0, -PI / 2 };
	int i;
	if (!m->nsphere) return;
	open_set(c, "ContactGeometrySet", "contactgeometryset");
	what(c, "contact half space 'floor'");
	open_el(c, "ContactHalfSpace", "floor");
	str_el(c, "socket_frame", "/ground");
	nums_el(c, "location", zero, 3);
	nums_el(c, "orientation", floor_ori, 3);
	close_el(c);
	for (i = 0; i < m->nsphere; i++) {
		const msk_csphere *s = &m->sphere[i];
		char bp[MSK_NAME + 16];
		body_path(m, s->body, bp, sizeof bp);
		what(c, "contact sphere '%s'", s->name);
		open_el(c, "ContactSphere", s->name);
		str_el(c, "socket_frame", bp);
		nums_el(c, "location", s->loc, 3);
		nums_el(c, "orientation", zero, 3);
		num_el(c, "radius", s->r);
		close_el(c);
	}
	close_set(c);
}

static void document(wctx *c)
{
	const msk_model *m = c->m;
	char cr[512];
	xchk(c, xmlTextWriterSetIndent(c->w, 1));
	xchk(c, xmlTextWriterSetIndentString(c->w, (const xmlChar *)"\t"));
	xchk(c, xmlTextWriterStartDocument(c->w, "1.0", "UTF-8", NULL));
	open_el(c, "OpenSimDocument", NULL);
	if (!c->rc) xchk(c, xmlTextWriterWriteAttribute(c->w, (const xmlChar *)"Version", (const xmlChar *)"40000"));
	if (!c->rc) xchk(c, xmlTextWriterWriteAttribute(c->w, (const xmlChar *)"xmlns:msk", (const xmlChar *)MSK_OSIM_NS));
	open_el(c, "Model", m->name[0] ? m->name : "msk");
	snprintf(cr, sizeof cr, "Exported by msk %s from %s", MSK_VERSION, m->source[0] ? m->source : m->name);
	str_el(c, "credits", cr);
	str_el(c, "length_units", "meters");
	str_el(c, "force_units", "N");
	what(c, "model gravity");
	nums_el(c, "gravity", m->gravity, 3);
	bodies(c);
	joints(c);
	constraints(c);
	forces(c);
	markers(c);
	contact_geometry(c);
	close_el(c);            /* Model */
	close_el(c);            /* OpenSimDocument */
	if (!c->rc) xchk(c, xmlTextWriterEndDocument(c->w));
	if (c->nallseg)
		report(c, "%d path%s: msk's wrapping of every crossing segment (model.tsv wrap_segments all, with "
		       "points inside an ellipsoid lifted onto it) has no OpenSim form: OpenSim wraps the first "
		       "crossing segment (kept as msk:all_segments for msk)", c->nallseg, c->nallseg == 1 ? "" : "s");
}

/* ---------------------------------------------------------------- entry points */

int msk_osim_export_buf(const msk_model *m, const char *name, char **buf, size_t *len,
                        msk_msgs *rep, msk_err *err)
{
	wctx c;
	xmlBufferPtr xb;
	locale_t cl, old = (locale_t)0;
	int rc;
	if (buf) *buf = NULL;
	if (len) *len = 0;
	if (!m || !buf || !len || m->nbody < 1)
		return msk_err_set(err, MSK_EINVAL, name, 0, 0, "no model or no result");
	/* the element rules of every reader: a NaN or out-of-range parameter
	 * is refused before anything is written */
	if ((rc = msk_model_validate(m, name, err))) return rc;
	memset(&c, 0, sizeof c);
	c.m = m;
	c.rep = rep;
	c.err = err;
	c.path = name;
	xb = xmlBufferCreate();
	if (!xb) return msk_err_set(err, MSK_ENOMEM, name, 0, 0, "out of memory");
	c.w = xmlNewTextWriterMemory(xb, 0);
	if (!c.w) { xmlBufferFree(xb); return msk_err_set(err, MSK_ENOMEM, name, 0, 0, "out of memory"); }
	cl = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
	if (cl) old = uselocale(cl);
	document(&c);
	if (cl) { uselocale(old); freelocale(cl); }
	xmlFreeTextWriter(c.w);     /* flushes into xb */
	if (!c.rc) {
		size_t n = (size_t)xmlBufferLength(xb);
		*buf = malloc(n + 1);
		if (!*buf) c.rc = msk_err_set(err, MSK_ENOMEM, name, 0, 0, "out of memory");
		else { memcpy(*buf, xmlBufferContent(xb), n); (*buf)[n] = 0; *len = n; }
	}
	xmlBufferFree(xb);
	return c.rc;
}

int msk_osim_export(const msk_model *m, const char *path, msk_msgs *rep, msk_err *err)
{
	char *buf = NULL;
	size_t len = 0;
	msk_afile a;
	int rc = msk_osim_export_buf(m, path, &buf, &len, rep, err);
	if (rc) return rc;
	if ((rc = msk_afile_open(&a, path, err))) { free(buf); return rc; }
	if (fwrite(buf, 1, len, a.fp) != len) {
		int e = errno;
		msk_afile_abort(&a);
		free(buf);
		return msk_err_set(err, MSK_EIO, path, 0, 0, "write failed: %s", strerror(e));
	}
	free(buf);
	return msk_afile_commit(&a, err);
}
