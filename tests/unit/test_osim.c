/* SPDX-License-Identifier: BSD-2-Clause */
/* test_osim.c -- OpenSim .osim import (lib/osim.c).
 *
 * Reads the two small models in tests/data/osim (2.x and 4.x layouts, made up
 * so that every number has a closed form) and checks what comes through:
 * bodies in topological order, masses, joint frames, the six transform axes
 * and their functions at a few points, couplers, path points of each kind,
 * wrap objects (also in an offset frame), a ligament, groups and the report.
 * Then the error cases: missing file, malformed XML (line number, nothing on
 * stderr), not an OpenSimDocument, unknown body, bad number.
 * The data folder: $MSK_TESTDATA, else $MSK_SHAREDIR/../tests/data/osim,
 * else tests/data/osim.
 */
#include "msk.h"
#include "tap.h"

#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char datadir[512];

static const char *data(const char *name)
{
	static char p[1024];
	snprintf(p, sizeof p, "%s/%s", datadir, name);
	return p;
}

static void find_data(void)
{
	const char *e = getenv("MSK_TESTDATA"), *s = getenv("MSK_SHAREDIR");
	if (e) snprintf(datadir, sizeof datadir, "%s", e);
	else if (s) snprintf(datadir, sizeof datadir, "%s/../tests/data/osim", s);
	else snprintf(datadir, sizeof datadir, "tests/data/osim");
}

static int has_line(const msk_osim_report *r, const char *a, const char *b)
{
	int i;
	for (i = 0; i < r->n; i++)
		if (strstr(r->line[i], a) && (!b || strstr(r->line[i], b))) return 1;
	return 0;
}

static double fn(const msk_fn *f, double x) { return msk_fn_eval(f, x, NULL, NULL); }

static double dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static const msk_joint *joint(const msk_model *m, const char *name)
{
	int j = msk_model_joint(m, name);
	return j >= 0 ? &m->joint[j] : NULL;
}

static void test_order(const msk_model *m)
{
	int i, ok_order = 1, ok_link = 1;
	for (i = 0; i < m->njoint; i++) {
		if (!(m->joint[i].parent < m->joint[i].child)) ok_order = 0;
		if (m->joint[i].child != i + 1 || m->body[i + 1].joint != i) ok_link = 0;
	}
	ok(ok_order, "every joint's parent body comes before its child");
	ok(ok_link && m->body[0].joint == -1, "joint k has child body k+1; ground has no joint");
}

static void test_2x(void)
{
	msk_model *m = NULL;
	msk_osim_report r;
	msk_err e;
	const msk_joint *hip, *knee, *pf, *gp;
	int rc = msk_osim_import(data("leg2x.osim"), &m, &r, &e), b, q, k, mi;
	char buf[600];
	msk_err_format(&e, buf, sizeof buf);
	ok(rc == 0 && m, "2.x: imports (%s)", rc ? buf : "ok");
	if (rc) return;
	ok(r.version == 20001, "2.x: version %d", r.version);
	ok(m->nbody == 5 && r.nbody == 5, "2.x: 5 bodies with ground (%d)", m->nbody);
	ok(m->njoint == 4 && m->ncoord == 5 && m->nmus == 1 && m->nwrap == 3 && m->nlig == 0,
	   "2.x: 4 joints, 5 coordinates, 1 muscle, 3 wraps (%d %d %d %d)", m->njoint, m->ncoord, m->nmus, m->nwrap);
	ok(r.nconstraint == 2, "2.x: 2 couplers (%d)", r.nconstraint);
	ok(!strcmp(m->name, "leg2x"), "2.x: model name '%s'", m->name);
	test_order(m);
	ok(msk_model_body(m, "femur_r") < msk_model_body(m, "tibia_r"),
	   "2.x: femur_r placed before tibia_r although listed after it");
	ok(!strcmp(m->body[0].name, "ground"), "2.x: body 0 is ground");
	near(m->gravity[1], -9.80665, 1e-12, "2.x: gravity y");

	b = msk_model_body(m, "femur_r");
	near(m->body[b].mass, 8.54, 1e-12, "2.x: femur mass");
	near(m->body[b].com[1], -0.17, 1e-12, "2.x: femur COM y");
	near(m->body[b].inertia[2], 0.1412, 1e-12, "2.x: femur Izz");
	near(m->body[b].inertia[3], 0.001, 1e-12, "2.x: femur Ixy");
	near(m->body[b].inertia[5], 0.003, 1e-12, "2.x: femur Iyz");
	near(msk_model_total_mass(m), 10.75 + 8.54 + 3.7075 + 0.0862, 1e-12, "2.x: total mass");

	gp = joint(m, "ground_pelvis");
	ok(gp && !strcmp(gp->kind, "weld") && gp->parent == 0, "2.x: ground_pelvis is a weld on ground");
	if (gp) near(gp->p_loc[1], 0.95, 1e-12, "2.x: pelvis 0.95 m above ground");

	hip = joint(m, "hip_r");
	ok(hip && !strcmp(hip->kind, "custom"), "2.x: hip_r custom");
	if (!hip) goto out;
	near(hip->p_loc[2], 0.0835, 1e-12, "2.x: hip location_in_parent z");
	near(hip->p_ori[2], 0.1, 1e-12, "2.x: hip orientation_in_parent z");
	near(hip->c_loc[1], 0.01, 1e-12, "2.x: hip location in child y");
	q = msk_model_coord(m, "hip_flexion_r");
	ok(hip->ax[0].coord == q && q >= 0, "2.x: rotation1 driven by hip_flexion_r");
	near(hip->ax[0].axis[2], 1, 1e-12, "2.x: rotation1 about z");
	/* OpenSim's NaturalCubicSpline uses the Forsythe-Malcolm-Moler end
	 * conditions (its calcCoefficients), which through three knots give the
	 * interpolating parabola: (0,0) (1,1) (2,0) -> 2x - x^2 */
	near(fn(&hip->ax[0].fn, 0.5), 0.75, 1e-12, "2.x: NaturalCubicSpline(0.5) as OpenSim evaluates it");
	{
		double d1;
		msk_fn_eval(&hip->ax[0].fn, 0.5, &d1, NULL);
		near(d1, 1.0, 1e-12, "2.x: NaturalCubicSpline'(0.5) = 2 - 2x");
	}
	near(fn(&hip->ax[1].fn, 0.3), 2 * 0.3 + 0.1, 1e-12, "2.x: LinearFunction 2 0.1 at 0.3");
	ok(hip->ax[2].coord == -1, "2.x: rotation3 has no coordinate");
	near(fn(&hip->ax[2].fn, 0.7), 0.05, 1e-12, "2.x: Constant 0.05");
	/* PolynomialFunction 0.5 -1 2 (highest power first) = 0.5x^2 - x + 2 */
	near(fn(&hip->ax[3].fn, 2), 2, 1e-12, "2.x: polynomial at 2");
	near(fn(&hip->ax[3].fn, 1), 1.5, 1e-12, "2.x: polynomial at 1");
	near(fn(&hip->ax[3].fn, -1), 3.5, 1e-12, "2.x: polynomial at -1");
	near(fn(&hip->ax[4].fn, 0), 0.02, 1e-12, "2.x: Multiplier 2 x Constant 0.01");
	near(fn(&hip->ax[5].fn, 0.4), 0.6, 1e-12, "2.x: Multiplier 1.5 x Linear 1 0 at 0.4");

	knee = joint(m, "knee_r");
	ok(knee != NULL, "2.x: knee_r found");
	if (!knee) goto out;
	ok(knee->parent == msk_model_body(m, "femur_r") && knee->child == msk_model_body(m, "tibia_r"),
	   "2.x: knee femur_r -> tibia_r");
	near(knee->p_loc[1], -0.399, 1e-12, "2.x: knee location_in_parent y");
	near(fn(&knee->ax[0].fn, 0.7), -0.7, 1e-12, "2.x: knee rotation1 = -q");
	near(fn(&knee->ax[3].fn, 1.5), 0.02, 1e-12, "2.x: PiecewiseLinear at 1.5");
	near(fn(&knee->ax[4].fn, 1.5), 0, 0, "2.x: unsupported StepFunction -> 0");
	near(knee->ax[5].axis[2], 1, 1e-12, "2.x: axis 0 0 2 normalised");
	near(fn(&knee->ax[5].fn, 0), 0, 0, "2.x: Multiplier x Constant 0");

	pf = joint(m, "patellofemoral_r");
	ok(pf != NULL, "2.x: patellofemoral_r found");
	if (pf) {
		double n1 = dot(pf->ax[1].axis, pf->ax[1].axis);
		ok(fabs(dot(pf->ax[0].axis, pf->ax[1].axis)) < 1e-12 && fabs(dot(pf->ax[0].axis, pf->ax[2].axis)) < 1e-12 &&
		   fabs(dot(pf->ax[1].axis, pf->ax[2].axis)) < 1e-12 && fabs(n1 - 1) < 1e-12,
		   "2.x: missing rotation axes completed orthonormal");
		ok(pf->ax[4].coord == msk_model_coord(m, "pf_ty"), "2.x: translation2 driven by pf_ty");
	}

	q = msk_model_coord(m, "knee_angle_r");
	ok(q >= 0 && m->coord[q].type == MSK_COORD_ROT && m->coord[q].clamped == 1 && m->coord[q].locked == 0,
	   "2.x: knee_angle_r rotational, clamped");
	if (q >= 0) {
		near(m->coord[q].def, 0.3, 1e-12, "2.x: knee default");
		near(m->coord[q].hi, 2.0944, 1e-12, "2.x: knee range hi");
		ok(m->coord[q].joint == msk_model_joint(m, "knee_r"), "2.x: knee_angle_r belongs to knee_r");
	}
	k = msk_model_coord(m, "hip_adduction_r");
	ok(k >= 0 && m->coord[k].locked == 1, "2.x: hip_adduction_r locked");
	k = msk_model_coord(m, "pf_ty");
	ok(k >= 0 && m->coord[k].type == MSK_COORD_TRANS, "2.x: pf_ty translational");
	/* couplers */
	{
		int r3 = msk_model_coord(m, "pf_r3"), ty = msk_model_coord(m, "pf_ty");
		double qv[8] = { 0 };
		ok(r3 >= 0 && m->coord[r3].indep == q && ty >= 0 && m->coord[ty].indep == q,
		   "2.x: pf_r3 and pf_ty follow knee_angle_r");
		if (r3 >= 0 && ty >= 0 && m->ncoord <= 8) {
			near(fn(&m->coord[r3].couple, 1.0), 2 * (-0.5 * 1.0 + 0.1), 1e-12, "2.x: coupler scale_factor 2 x linear");
			/* (0,-0.4) (1,-0.39) (2,-0.4): parabola -0.4 + 0.01 (2x - x^2) (FMM, as OpenSim) */
			near(fn(&m->coord[ty].couple, 0.5), -0.4 + 0.01 * 0.75, 1e-12, "2.x: coupler spline at 0.5");
			qv[q] = 0.5;
			msk_model_couple(m, qv);
			near(qv[r3], -0.5 + 0.2, 1e-12, "2.x: msk_model_couple sets pf_r3");
		}
	}

	mi = msk_model_muscle(m, "vasint_r");
	ok(mi >= 0, "2.x: muscle vasint_r");
	if (mi >= 0) {
		const msk_muscle *u = &m->mus[mi];
		const msk_ppoint *p = &m->pt[u->p0];
		near(u->f0, 1024.2, 1e-9, "2.x: max_isometric_force");
		near(u->lopt, 0.0993, 1e-12, "2.x: optimal_fiber_length");
		near(u->lts, 0.106, 1e-12, "2.x: tendon_slack_length");
		near(u->alpha0, 0.0785, 1e-12, "2.x: pennation_angle");
		near(u->vmax, 8, 1e-12, "2.x: max_contraction_velocity");
		near(u->damping, 0.05, 1e-12, "2.x: damping");
		/* Schutte: tau_act = time_scale/(a1 + a2), tau_deact = time_scale/a2 */
		near(u->tau_act, 0.1 / (7.6 + 2.5), 1e-12, "2.x: Schutte activation time");
		near(u->tau_deact, 0.1 / 2.5, 1e-12, "2.x: Schutte deactivation time");
		ok(u->side == 'r' && !strcmp(u->base, "vasint") && !u->placeholder, "2.x: side r, base vasint");
		ok(u->np == 3 && u->nw == 1, "2.x: 3 points, 1 wrap (%d %d)", u->np, u->nw);
		ok(p[0].type == MSK_PT_FIXED && p[0].body == b, "2.x: P1 fixed on femur_r");
		near(p[0].loc[1], -0.192, 1e-12, "2.x: P1 y");
		ok(p[1].type == MSK_PT_COND && p[1].coord == q, "2.x: P2 conditional on knee_angle_r");
		near(p[1].lo, 1.4, 1e-12, "2.x: P2 range lo");
		near(p[1].hi, 2.6, 1e-12, "2.x: P2 range hi");
		ok(p[2].type == MSK_PT_MOVING && p[2].body == msk_model_body(m, "tibia_r") &&
		   p[2].mcoord[0] == q && p[2].mcoord[1] == q && p[2].mcoord[2] == q, "2.x: P3 moving on tibia_r");
		/* a SimmSpline through samples of a cubic is that cubic */
		near(fn(&p[2].mfn[0], 1.5), 0.01 * 1.5 * 1.5 * 1.5, 1e-12, "2.x: P3 x SimmSpline at 1.5");
		near(fn(&p[2].mfn[1], 1.0), 0.04, 1e-12, "2.x: P3 y linear at 1");
		near(fn(&p[2].mfn[2], 2.0), 0.0014, 1e-12, "2.x: P3 z constant");
		near(p[2].loc[0], 0.01 * 0.3 * 0.3 * 0.3, 1e-12, "2.x: P3 loc x at the default knee angle");
		if (u->nw == 1) {
			const msk_pathwrap *w = &m->pw[u->w0];
			ok(w->wrap == msk_model_wrapobj(m, "KnExt_at_fem_r") && w->method == 1 &&
			   w->range[0] == 1 && w->range[1] == 2, "2.x: PathWrap KnExt midpoint range 1 2");
		}
	}
	k = msk_model_wrapobj(m, "KnExt_at_fem_r");
	ok(k >= 0 && m->wrap[k].type == MSK_WRAP_CYLINDER && m->wrap[k].body == b, "2.x: WrapCylinder on femur_r");
	if (k >= 0) {
		near(m->wrap[k].dim[0], 0.025, 1e-12, "2.x: cylinder radius");
		near(m->wrap[k].dim[1], 0.1, 1e-12, "2.x: cylinder length");
		near(m->wrap[k].trans[1], -0.38, 1e-12, "2.x: cylinder translation y");
		near(m->wrap[k].rot[2], 0.3, 1e-12, "2.x: cylinder rotation z");
		ok(m->wrap[k].quad_axis == 0 && m->wrap[k].quad_sign == -1 && m->wrap[k].active, "2.x: quadrant -x, active");
	}
	k = msk_model_wrapobj(m, "cond_ell");
	ok(k >= 0 && m->wrap[k].type == MSK_WRAP_ELLIPSOID && !m->wrap[k].active && m->wrap[k].quad_axis == -1,
	   "2.x: inactive WrapEllipsoid, all quadrants");
	if (k >= 0) near(m->wrap[k].dim[2], 0.05, 1e-12, "2.x: ellipsoid rz");
	k = msk_model_wrapobj(m, "ring");
	ok(k >= 0 && m->wrap[k].type == MSK_WRAP_TORUS, "2.x: WrapTorus");
	if (k >= 0) near(m->wrap[k].dim[1], 0.05, 1e-12, "2.x: torus outer radius");
	k = msk_model_group(m, "knee_ext_r");
	ok(k >= 0 && m->group[k].n == 1 && m->group[k].mus[0] == mi, "2.x: group knee_ext_r = {vasint_r}");

	ok(has_line(&r, "line ", "StepFunction"), "2.x: report names the unsupported StepFunction with its line");
	ok(has_line(&r, "group 'knee_ext_r'", "not muscles"), "2.x: report: group member that is no muscle");
	ok(has_line(&r, "not mapped:", "1 PointConstraint") && has_line(&r, "not mapped:", "1 CoordinateActuator") &&
	   !has_line(&r, "not mapped:", "Marker") && has_line(&r, "not mapped:", "1 FooBar"),
	   "2.x: report: not mapped: PointConstraint, CoordinateActuator, FooBar (markers are mapped)");
	k = msk_model_marker(m, "RKNE");
	ok(m->nmark == 2 && k >= 0 && m->mark[k].body == msk_model_body(m, "femur_r") && !m->mark[k].fixed,
	   "2.x: MarkerSet: 2 markers, RKNE on femur_r, free");
	if (k >= 0) near(m->mark[k].loc[1], -0.4, 1e-15, "2.x: RKNE y");
	k = msk_model_marker(m, "RASI");
	if (k >= 0) near(m->mark[k].loc[2], 0.12, 1e-15, "2.x: RASI z");
	ok(!has_line(&r, "Thelen2003Muscle", NULL), "2.x: <defaults> ignored");
out:
	msk_osim_report_clear(&r);
	ok(r.n == 0 && r.line == NULL, "report cleared");
	msk_model_free(m);
}

static void test_4x(void)
{
	msk_model *m = NULL;
	msk_osim_report r;
	msk_err e;
	const msk_joint *hip, *knee, *gp;
	int rc = msk_osim_import(data("leg4x.osim"), &m, &r, &e), k, q, mi, tib, fem;
	char buf[600];
	msk_err_format(&e, buf, sizeof buf);
	ok(rc == 0 && m, "4.x: imports (%s)", rc ? buf : "ok");
	if (rc) return;
	ok(r.version == 40000, "4.x: version %d", r.version);
	ok(m->nbody == 5 && m->njoint == 4 && m->ncoord == 4 && m->nmus == 1 && m->nlig == 1 && m->nwrap == 3,
	   "4.x: 5 bodies, 4 joints, 4 coordinates, 1 muscle, 1 ligament, 3 wraps (%d %d %d %d %d %d)",
	   m->nbody, m->njoint, m->ncoord, m->nmus, m->nlig, m->nwrap);
	ok(r.nconstraint == 1 && r.nlig == 1 && r.nmus == 1, "4.x: report counts");
	test_order(m);
	gp = joint(m, "ground_pelvis");
	ok(gp == &m->joint[0] && gp->parent == 0 && gp->child == msk_model_body(m, "pelvis"),
	   "4.x: ground_pelvis (listed last) is joint 0, ground -> pelvis");
	if (gp) near(gp->p_loc[1], 1, 1e-12, "4.x: ground_offset frame translation");
	tib = msk_model_body(m, "tibia_r");
	fem = msk_model_body(m, "femur_r");
	near(m->body[tib].inertia[3], 0.0001, 1e-15, "4.x: <inertia> Ixy");
	near(m->body[tib].inertia[5], 0.0003, 1e-15, "4.x: <inertia> Iyz");
	near(m->body[tib].inertia[1], 0.005, 1e-15, "4.x: <inertia> Iyy");

	knee = joint(m, "knee_r");
	ok(knee && !strcmp(knee->kind, "pin") && knee->parent == fem && knee->child == tib, "4.x: knee_r PinJoint femur -> tibia");
	if (!knee) goto out;
	q = msk_model_coord(m, "knee_angle_r");
	/* the knee's own femur_r_offset, not hip_r's */
	near(knee->p_loc[1], -0.4, 1e-12, "4.x: parent offset frame translation (joint's own frame)");
	near(knee->p_ori[0], 0.1, 1e-12, "4.x: parent offset orientation x");
	near(knee->p_ori[2], 0.3, 1e-12, "4.x: parent offset orientation z");
	near(knee->c_loc[1], 0.02, 1e-12, "4.x: child offset frame translation");
	ok(knee->ax[0].coord == q && knee->ax[0].axis[2] == 1, "4.x: pin rotates about z by knee_angle_r");
	near(fn(&knee->ax[0].fn, 0.7), 0.7, 1e-12, "4.x: pin axis function is the identity");
	ok(knee->ax[1].coord < 0 && knee->ax[2].coord < 0 && knee->ax[3].coord < 0 && knee->ax[4].coord < 0 &&
	   knee->ax[5].coord < 0, "4.x: other pin axes undriven");
	ok(m->coord[q].type == MSK_COORD_ROT && m->coord[q].joint == msk_model_joint(m, "knee_r"),
	   "4.x: knee_angle_r rotational on knee_r");

	hip = joint(m, "hip_r");
	ok(hip != NULL, "4.x: hip_r");
	if (!hip) goto out;
	near(hip->p_loc[0], -0.07, 1e-12, "4.x: hip parent offset x");
	near(hip->c_loc[1], 0, 0, "4.x: hip child offset (its own femur_r_offset) zero");
	near(fn(&hip->ax[0].fn, 1.5), 3.375, 1e-12, "4.x: SimmSpline through x^3 at 1.5");
	near(fn(&hip->ax[1].fn, 3), 0.05, 1e-12, "4.x: Constant 0.05");
	near(fn(&hip->ax[2].fn, 0.8), 0.4, 1e-12, "4.x: MultiplierFunction 0.5 x Linear at 0.8");
	near(fn(&hip->ax[5].fn, 0.5), 0.01 * 0.75, 1e-12, "4.x: NaturalCubicSpline at 0.5 (FMM parabola, as OpenSim)");
	k = msk_model_coord(m, "hip_tx");
	ok(k >= 0 && m->coord[k].type == MSK_COORD_TRANS && hip->ax[3].coord == k,
	   "4.x: hip_tx inferred translational from translation1");
	ok(m->coord[msk_model_coord(m, "hip_flexion_r")].type == MSK_COORD_ROT, "4.x: hip_flexion_r rotational");
	k = msk_model_coord(m, "pf_ty");
	ok(k >= 0 && m->coord[k].indep == q, "4.x: pf_ty coupled to knee_angle_r");
	if (k >= 0) near(fn(&m->coord[k].couple, 1.5), -0.03375, 1e-12, "4.x: coupler SimmSpline at 1.5");

	mi = msk_model_muscle(m, "recfem_r");
	ok(mi >= 0, "4.x: Millard muscle recfem_r");
	if (mi >= 0) {
		const msk_muscle *u = &m->mus[mi];
		const msk_ppoint *p = &m->pt[u->p0];
		near(u->f0, 848.8, 1e-9, "4.x: max_isometric_force");
		near(u->alpha0, 0.2426, 1e-12, "4.x: pennation_angle_at_optimal");
		near(u->vmax, 12, 1e-12, "4.x: max_contraction_velocity");
		near(u->tau_act, 0.015, 1e-12, "4.x: activation_time_constant");
		near(u->tau_deact, 0.06, 1e-12, "4.x: deactivation_time_constant");
		near(u->amin, 0.02, 1e-12, "4.x: minimum_activation");
		near(u->damping, 0.1, 1e-12, "4.x: fiber_damping");
		ok(u->np == 4 && u->nw == 1, "4.x: 4 points, 1 wrap (%d %d)", u->np, u->nw);
		if (u->np == 4) {
			ok(p[0].body == msk_model_body(m, "pelvis") && p[0].type == MSK_PT_FIXED, "4.x: P1 on pelvis");
			/* P2 in knee_r/femur_r_offset: (0,-0.4,0) + Rx(.1)Ry(.2)Rz(.3) (0.01,0,0) */
			ok(p[1].body == fem, "4.x: P2 resolved into femur_r");
			near(p[1].loc[0], 0.009362933635841992, 1e-12, "4.x: P2 x in the body frame");
			near(p[1].loc[1], -0.39687008174214533, 1e-12, "4.x: P2 y in the body frame");
			near(p[1].loc[2], -0.0015934507930797789, 1e-12, "4.x: P2 z in the body frame");
			ok(p[2].type == MSK_PT_COND && p[2].coord == q, "4.x: P3 conditional on /jointset/knee_r/knee_angle_r");
			near(p[2].lo, 1.46, 1e-12, "4.x: P3 range lo");
			ok(p[3].type == MSK_PT_MOVING && p[3].body == tib && p[3].mcoord[0] == q && p[3].mcoord[1] == q &&
			   p[3].mcoord[2] == -1, "4.x: P4 moving on tibia_r, z fixed");
			near(fn(&p[3].mfn[0], 1.5), 0.03375, 1e-12, "4.x: P4 x SimmSpline at 1.5");
			near(fn(&p[3].mfn[1], 1.0), -0.01 + 0.05 + 0.02, 1e-12, "4.x: P4 y shifted by the offset frame");
			near(p[3].loc[2], 0.0014, 1e-12, "4.x: P4 z");
			near(p[3].loc[1], -0.005 + 0.05 + 0.02, 1e-12, "4.x: P4 y at the default knee angle");
		}
		if (u->nw == 1)
			ok(m->pw[u->w0].wrap == msk_model_wrapobj(m, "gas_cyl") && m->pw[u->w0].method == 2 &&
			   m->pw[u->w0].range[0] == -1, "4.x: PathWrap gas_cyl axial, all points");
	}
	k = msk_model_ligament(m, "MCL_r");
	ok(k >= 0, "4.x: Blankevoort1991Ligament MCL_r");
	if (k >= 0) {
		const msk_ligament *l = &m->lig[k];
		near(l->k, 2000, 1e-9, "4.x: linear_stiffness");
		near(l->l0, 0.1, 1e-12, "4.x: slack_length");
		near(l->lr, 0.1, 1e-12, "4.x: reference length = l0 (er 0)");
		near(l->el, 0.04, 1e-12, "4.x: el = transition_strain / 2");
		near(l->damping, 0.005 / 0.1, 1e-12, "4.x: damping_coefficient 0.005 N s per unit strain rate = 0.05 N s/m over slack 0.1 m");
		ok(l->np == 2 && l->side == 'r' && !strcmp(l->base, "MCL"), "4.x: 2 points, side r, base MCL");
		if (l->np == 2) near(m->pt[l->p0 + 1].loc[1], -0.06, 1e-12, "4.x: ligament point on tibia");
	}
	k = msk_model_wrapobj(m, "gas_cyl");
	ok(k >= 0 && m->wrap[k].body == tib && m->wrap[k].quad_axis == 1 && m->wrap[k].quad_sign == -1,
	   "4.x: WrapCylinder in Body's WrapObjectSet, quadrant -y");
	if (k >= 0) near(m->wrap[k].rot[1], 0.2, 1e-12, "4.x: cylinder rotation kept");
	k = msk_model_wrapobj(m, "cond_sph");
	ok(k >= 0 && m->wrap[k].type == MSK_WRAP_SPHERE && m->wrap[k].quad_axis == 0 && m->wrap[k].quad_sign == 1,
	   "4.x: WrapSphere quadrant +x");
	if (k >= 0) near(m->wrap[k].dim[0], 0.03, 1e-12, "4.x: sphere radius");
	/* tib_ell in frame (0,-0.1,0) rotated 0.5 about z: (0.01 cos .5, -0.1 + 0.01 sin .5, 0), z angle 0.7 */
	k = msk_model_wrapobj(m, "tib_ell");
	ok(k >= 0 && m->wrap[k].body == tib, "4.x: ellipsoid in an offset frame of tibia_r");
	if (k >= 0) {
		near(m->wrap[k].trans[0], 0.01 * cos(0.5), 1e-12, "4.x: ellipsoid x in the body frame");
		near(m->wrap[k].trans[1], -0.1 + 0.01 * sin(0.5), 1e-12, "4.x: ellipsoid y in the body frame");
		near(m->wrap[k].rot[2], 0.7, 1e-12, "4.x: ellipsoid rotation composed");
		near(m->wrap[k].rot[0], 0, 1e-12, "4.x: ellipsoid rotation x");
	}
	ok(m->ngroup == 1 && m->group[0].n == 1 && m->group[0].mus[0] == mi, "4.x: group knee_ext_r");
	ok(has_line(&r, "not mapped:", "1 CoordinateActuator") && has_line(&r, "not mapped:", "1 ExpressionBasedCoordinateForce") &&
	   !has_line(&r, "not mapped:", "Marker") && has_line(&r, "not mapped:", "1 ContactHalfSpace"),
	   "4.x: report: not mapped CoordinateActuator, ExpressionBasedCoordinateForce, ContactHalfSpace (markers are mapped)");
	ok(m->nmark == 1 && m->mark[0].body == msk_model_body(m, "femur_r") && !strcmp(m->mark[0].name, "RKNE"),
	   "4.x: MarkerSet: RKNE on /bodyset/femur_r");
	if (m->nmark == 1) near(m->mark[0].loc[2], 0.05, 1e-15, "4.x: RKNE z");
	ok(r.n == 1, "4.x: nothing else reported (%d lines)", r.n);
out:
	msk_osim_report_clear(&r);
	msk_model_free(m);
}

static int write_file(const char *path, const char *s)
{
	FILE *fp = fopen(path, "w");
	if (!fp) return -1;
	fputs(s, fp);
	return fclose(fp);
}

/* Import path with stderr captured: returns rc, *quiet = nothing printed. */
static int import_quiet(const char *path, msk_model **m, msk_err *e, int *quiet)
{
	int fd = open("stderr.txt", O_RDWR | O_CREAT | O_TRUNC, 0644), saved = dup(2), rc;
	struct stat st;
	fflush(stderr);
	if (fd >= 0) dup2(fd, 2);
	rc = msk_osim_import(path, m, NULL, e);
	fflush(stderr);
	if (saved >= 0) { dup2(saved, 2); close(saved); }
	*quiet = fd >= 0 && fstat(fd, &st) == 0 && st.st_size == 0;
	if (fd >= 0) close(fd);
	return rc;
}

static void test_errors(void)
{
	msk_model *m = (msk_model *)1;
	msk_err e;
	int rc, quiet;
	memset(&e, 0, sizeof e);
	rc = import_quiet("no/such/model.osim", &m, &e, &quiet);
	ok(rc == MSK_EPARSE && m == NULL && strstr(e.msg, "cannot open") && !strcmp(e.file, "no/such/model.osim"),
	   "missing file: EPARSE, '%s'", e.msg);
	ok(quiet, "missing file: nothing on stderr");

	write_file("bad.osim", "<?xml version=\"1.0\"?>\n<OpenSimDocument Version=\"40000\">\n"
	           "<Model name=\"x\">\n<BodySet>\n</Model>\n</OpenSimDocument>\n");
	rc = import_quiet("bad.osim", &m, &e, &quiet);
	ok(rc == MSK_EPARSE && m == NULL, "malformed XML: EPARSE");
	ok(e.line == 5 && strstr(e.msg, "not XML"), "malformed XML: line %ld: %s", e.line, e.msg);
	ok(quiet, "malformed XML: libxml2 printed nothing");

	write_file("notosim.osim", "<?xml version=\"1.0\"?>\n<html>\n</html>\n");
	rc = import_quiet("notosim.osim", &m, &e, &quiet);
	ok(rc == MSK_EPARSE && strstr(e.msg, "not an OpenSimDocument") && e.line == 2,
	   "not an OpenSimDocument: line %ld: %s", e.line, e.msg);

	write_file("nomodel.osim", "<OpenSimDocument Version=\"40000\"/>\n");
	rc = import_quiet("nomodel.osim", &m, &e, &quiet);
	ok(rc == MSK_EPARSE && strstr(e.msg, "Model"), "no <Model>: %s", e.msg);

	write_file("badbody.osim",
	           "<OpenSimDocument Version=\"40000\">\n<Model name=\"x\">\n<Ground name=\"ground\"/>\n"
	           "<BodySet><objects>\n<Body name=\"femur_r\"><mass>1</mass></Body>\n</objects></BodySet>\n"
	           "<JointSet><objects>\n<PinJoint name=\"hip\">\n<socket_parent_frame>/ground</socket_parent_frame>\n"
	           "<socket_child_frame>/bodyset/femur_r</socket_child_frame>\n<coordinates><Coordinate name=\"q\"/></coordinates>\n"
	           "</PinJoint>\n</objects></JointSet>\n<ForceSet><objects>\n<Thelen2003Muscle name=\"bflh_r\">\n"
	           "<GeometryPath><PathPointSet><objects>\n<PathPoint name=\"p1\">\n"
	           "<socket_parent_frame>/bodyset/femur_r</socket_parent_frame><location>0 0 0</location></PathPoint>\n"
	           "<PathPoint name=\"p2\">\n<socket_parent_frame>/bodyset/femur_x</socket_parent_frame>\n"
	           "<location>0 0 0</location></PathPoint>\n</objects></PathPointSet></GeometryPath>\n"
	           "</Thelen2003Muscle>\n</objects></ForceSet>\n</Model>\n</OpenSimDocument>\n");
	rc = import_quiet("badbody.osim", &m, &e, &quiet);
	ok(rc == MSK_EPARSE && m == NULL && e.line == 20 && strstr(e.msg, "femur_x") && strstr(e.msg, "bflh_r") &&
	   strstr(e.msg, "not found"), "unknown body of a path point: line %ld: %s", e.line, e.msg);

	write_file("badparent.osim",
	           "<OpenSimDocument Version=\"20001\">\n<Model name=\"x\">\n<BodySet><objects>\n"
	           "<Body name=\"ground\"><mass>0</mass><Joint/></Body>\n"
	           "<Body name=\"femur_r\"><mass>1</mass>\n<Joint><PinJoint name=\"hip\">\n"
	           "<parent_body> pelvis </parent_body>\n</PinJoint></Joint></Body>\n"
	           "</objects></BodySet>\n</Model>\n</OpenSimDocument>\n");
	rc = import_quiet("badparent.osim", &m, &e, &quiet);
	ok(rc == MSK_EPARSE && e.line == 7 && strstr(e.msg, "pelvis"), "2.x unknown parent body: line %ld: %s", e.line, e.msg);

	write_file("badnum.osim",
	           "<OpenSimDocument Version=\"40000\">\n<Model name=\"x\">\n<Ground name=\"ground\"/>\n"
	           "<BodySet><objects>\n<Body name=\"femur_r\">\n<mass>1.2.3</mass>\n</Body>\n"
	           "</objects></BodySet>\n</Model>\n</OpenSimDocument>\n");
	rc = import_quiet("badnum.osim", &m, &e, &quiet);
	ok(rc == MSK_EPARSE && e.line == 6 && strstr(e.msg, "1.2.3"), "bad number: line %ld: %s", e.line, e.msg);

	/* a body with no joint is welded to ground and reported */
	write_file("nojoint.osim",
	           "<OpenSimDocument Version=\"40000\">\n<Model name=\"x\">\n<Ground name=\"ground\"/>\n"
	           "<BodySet><objects>\n<Body name=\"box\"><mass>2</mass></Body>\n"
	           "</objects></BodySet>\n</Model>\n</OpenSimDocument>\n");
	{
		msk_osim_report r;
		msk_model *mm = NULL;
		rc = msk_osim_import("nojoint.osim", &mm, &r, &e);
		ok(rc == 0 && mm && mm->njoint == 1 && !strcmp(mm->joint[0].kind, "weld") && has_line(&r, "box", "welded"),
		   "body without a joint: welded to ground, reported");
		msk_osim_report_clear(&r);
		msk_model_free(mm);
	}
	unlink("stderr.txt"); unlink("bad.osim"); unlink("notosim.osim"); unlink("nomodel.osim");
	unlink("badbody.osim"); unlink("badparent.osim"); unlink("badnum.osim"); unlink("nojoint.osim");
}

int main(void)
{
	find_data();
	test_2x();
	test_4x();
	test_errors();
	return tap_done();
}
