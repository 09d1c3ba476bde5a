/* SPDX-License-Identifier: BSD-2-Clause */
/* sim_build.c -- the ODE world of a simulation built from the model
 * (lib/sim.c): joint kinds, body hosts, composite masses, ODE joints. */
#include "sim_impl.h"

#include <stdlib.h>
#include <string.h>

static int fn_const(const msk_fn *f) { return f->type == MSK_FN_CONST; }
static int fn_identity(const msk_fn *f)
{
	return fabs(msk_fn_eval(f, 0, NULL, NULL)) < 1e-14 && fabs(msk_fn_eval(f, 1, NULL, NULL) - 1) < 1e-14 &&
	       fabs(msk_fn_eval(f, -0.7, NULL, NULL) + 0.7) < 1e-14;
}
/* +1: f(x) = x; -1: f(x) = -x (a rotation about -axis, as OpenSim's
 * mirrored left hips write it); 0: neither */
static int fn_sign(const msk_fn *f)
{
	if (fn_identity(f)) return 1;
	return fabs(msk_fn_eval(f, 0, NULL, NULL)) < 1e-14 && fabs(msk_fn_eval(f, 1, NULL, NULL) + 1) < 1e-14 &&
	       fabs(msk_fn_eval(f, -0.7, NULL, NULL) - 0.7) < 1e-14 ? -1 : 0;
}
static int root_coord(const msk_model *m, int c) { return m->coord[c].indep >= 0 ? m->coord[c].indep : c; }
static double det3(const double a[3], const double b[3], const double c[3])
{
	double x[3];
	msk_v3_cross(b, c, x);
	return msk_v3_dot(a, x);
}
/* A joint from ground whose six axes are each an identity (or negated)
 * function of its own independent coordinate, rotations about three
 * independent axes by rotational coordinates, translations along three
 * independent directions by translational ones (OpenSim's ground_pelvis
 * CustomJoint, pelvis_tilt/list/rotation, tx/ty/tz): a free body whose
 * six coordinates are a chart of its pose.  fc: the coordinates by axis. */
static int root_chart(const msk_model *m, int jj, int fc[6])
{
	const msk_joint *jt = &m->joint[jj];
	int k, i;
	if (jt->parent != 0) return 0;
	for (k = 0; k < 6; k++) {
		const msk_taxis *ax = &jt->ax[k];
		int c = ax->coord;
		if (c < 0 || m->coord[c].joint != jj || m->coord[c].indep >= 0 || m->coord[c].locked || !fn_sign(&ax->fn) || msk_v3_norm(ax->axis) == 0) return 0;
		if ((m->coord[c].type == MSK_COORD_ROT) != (k < 3)) return 0;
		for (i = 0; i < k; i++) if (fc[i] == c) return 0;
		fc[k] = c;
	}
	if (fabs(det3(jt->ax[0].axis, jt->ax[1].axis, jt->ax[2].axis)) < 1e-6 * msk_v3_norm(jt->ax[0].axis) * msk_v3_norm(jt->ax[1].axis) * msk_v3_norm(jt->ax[2].axis)
	    || fabs(det3(jt->ax[3].axis, jt->ax[4].axis, jt->ax[5].axis)) < 1e-6 * msk_v3_norm(jt->ax[3].axis) * msk_v3_norm(jt->ax[4].axis) * msk_v3_norm(jt->ax[5].axis))
		return 0;
	return 1;
}

static int classify(msk_sim *s, msk_err *err)
{
	const msk_model *m = s->m;
	int jj, k;
	for (jj = 0; jj < m->njoint; jj++) {
		const msk_joint *jt = &m->joint[jj];
		sjoint *J = &s->j[jj];
		int roots[6], nr = 0, other = -1, own = 0;
		J->c[0] = J->c[1] = J->c[2] = -1;
		J->drv = J->drvj = -1;
		J->fc[0] = -1;
		for (k = 0; k < 6; k++) {
			int ac = jt->ax[k].coord, r, i;
			if (ac < 0 || fn_const(&jt->ax[k].fn)) continue;
			r = root_coord(m, ac);
			if (m->coord[r].locked) continue;
			if (m->coord[r].joint != jj) { other = r; continue; }
			for (i = 0; i < nr; i++) if (roots[i] == r) break;
			if (i == nr) roots[nr++] = r;
			own = 1;
		}
		if (!own && other < 0) {
			J->kind = J_WELD;
			if (s->o.free_pelvis && jt->parent == 0) J->kind = J_FREE;
			continue;
		}
		if (other >= 0) {
			if (own) return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "joint %s: mixes its own coordinates with ones of another joint", jt->name);
			J->kind = J_DRIVEN;
			J->drv = other;
			J->drvj = m->coord[other].joint;
			continue;
		}
		if (nr == 6 && root_chart(m, jj, J->fc)) {
			/* without free_pelvis: welded at its coordinates' initial values */
			if (s->o.free_pelvis) J->kind = J_FREE;
			else { J->kind = J_WELD; J->fc[0] = -1; }
			continue;
		}
		if (nr == 1) {
			if (m->coord[roots[0]].type != MSK_COORD_ROT)
				return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "joint %s: a single translational coordinate (%s) is not supported", jt->name, m->coord[roots[0]].name);
			J->kind = J_HINGE;
			J->c[0] = roots[0];
			{
				int nmov = 0, rot = -1;
				for (k = 0; k < 6; k++) {
					const msk_taxis *ax = &jt->ax[k];
					if (ax->coord < 0 || fn_const(&ax->fn)) {
						if (msk_fn_eval(&ax->fn, 0, NULL, NULL) != 0) nmov += 10;   /* constant offsets: general path */
						continue;
					}
					nmov++;
					if (k < 3 && ax->coord == roots[0] && fn_identity(&ax->fn)) rot = k;
				}
				J->exact = nmov == 1 && rot >= 0;
			}
			continue;
		}
		if (nr == 3) {
			double a[3][3], x[3];
			int ok = 1;
			for (k = 0; k < 3 && ok; k++) {
				const msk_taxis *ax = &jt->ax[k];
				double n = msk_v3_norm(ax->axis);
				int i, sg = ax->coord < 0 ? 0 : fn_sign(&ax->fn);
				if (ax->coord < 0 || m->coord[ax->coord].indep >= 0 || !sg || n == 0) ok = 0;
				else {
					J->c[k] = ax->coord;
					for (i = 0; i < 3; i++) a[k][i] = sg * ax->axis[i] / n;
				}
			}
			for (k = 3; k < 6 && ok; k++) {
				const msk_taxis *ax = &jt->ax[k];
				if (!(ax->coord < 0 || fn_const(&ax->fn)) || msk_fn_eval(&ax->fn, 0, NULL, NULL) != 0) ok = 0;
			}
			if (ok) {
				if (fabs(msk_v3_dot(a[0], a[1])) > 1e-9 || fabs(msk_v3_dot(a[1], a[2])) > 1e-9 || fabs(msk_v3_dot(a[0], a[2])) > 1e-9) ok = 0;
			}
			if (ok) {
				for (k = 0; k < 3; k++) { J->B[k] = a[0][k]; J->B[3 + k] = a[1][k]; J->B[6 + k] = a[2][k]; }
				/* stored as rows: B[row k] = axis k; columns form the basis when transposed */
				msk_v3_cross(a[2], a[0], x);
				J->sig2 = msk_v3_dot(a[1], x);
				J->kind = J_BALL;
				continue;
			}
			return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "joint %s: three rotations are supported only as identity (or negated) functions of independent coordinates about orthonormal axes with no translation", jt->name);
		}
		if (jt->parent == 0 && nr == 6)
			return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "joint %s: 6 free coordinates from ground: supported as the free root only when each axis is an identity (or negated) function of its own coordinate, three rotations about independent axes, three translations along independent directions", jt->name);
		if (jt->parent == 0 && nr > 1 && nr < 6)
			return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "joint %s: %d free coordinates from ground: not supported (a free root needs all six, or lock them all)", jt->name, nr);
		return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "joint %s: %d free coordinates: not supported", jt->name, nr);
	}
	return 0;
}

static void add_inertia(double I[9], const double R[9], const double Ib[6], double m, const double d[3])
{
	double Bm[9] = { Ib[0], Ib[3], Ib[4], Ib[3], Ib[1], Ib[5], Ib[4], Ib[5], Ib[2] }, T[9], Rt[9];
	int i, k;
	for (i = 0; i < 3; i++) for (k = 0; k < 3; k++) Rt[3 * i + k] = R[3 * k + i];
	msk_m3_mul(R, Bm, T);
	msk_m3_mul(T, Rt, T);
	for (i = 0; i < 9; i++) I[i] += T[i];
	for (i = 0; i < 3; i++)
		for (k = 0; k < 3; k++) I[3 * i + k] += m * ((i == k ? msk_v3_dot(d, d) : 0) - d[i] * d[k]);
}

int sim_build(msk_sim *s, msk_err *err)
{
	const msk_model *m = s->m;
	int b, jj, i, rc;
	double *qref;
	if ((rc = classify(s, err))) return rc;
	/* body kinds and hosts */
	s->b[0].kind = B_STATIC;
	s->b[0].host = 0;
	msk_pose_identity(&s->b[0].off);
	for (b = 1; b < m->nbody; b++) {
		int j = m->body[b].joint, p;
		sbody *B = &s->b[b];
		if (j < 0) return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "body %s has no joint", m->body[b].name);
		p = m->joint[j].parent;
		if (s->b[p].kind == B_DRIVEN)
			return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "body %s hangs from the driven body %s: not supported", m->body[b].name, m->body[p].name);
		switch (s->j[j].kind) {
		case J_WELD:
			B->kind = s->b[p].kind == B_STATIC ? B_STATIC : B_WELD;
			B->host = s->b[p].host;
			break;
		case J_DRIVEN:
			if (s->j[s->j[j].drvj].kind != J_HINGE)
				return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "joint %s follows %s, which is not a one-coordinate joint", m->joint[j].name, m->coord[s->j[j].drv].name);
			B->kind = B_DRIVEN;
			B->host = s->b[p].host;
			break;
		default:
			B->kind = B_DYN;
			B->host = b;
		}
	}
	/* posture for construction: ball coordinates at 0 (AMotor Euler reference) */
	qref = malloc(sizeof(double) * (size_t)m->ncoord);
	if (!qref) return MSK_ENOMEM;
	memcpy(qref, s->q, sizeof(double) * (size_t)m->ncoord);
	for (jj = 0; jj < m->njoint; jj++)
		if (s->j[jj].kind == J_BALL) for (i = 0; i < 3; i++) qref[s->j[jj].c[i]] = 0;
	msk_model_couple(m, qref);
	sim_poses(s, qref, &(msk_pose){ { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, { 0, 0, 0 } }, s->P);
	/* the free root starts where its weld put it */
	for (b = 1; b < m->nbody; b++) {
		int j = m->body[b].joint;
		if (s->j[j].kind == J_FREE) {
			msk_pose X;
			msk_kin_joint(m, j, qref, &X);
			msk_pose_mul(&s->P[m->joint[j].parent], &X, &s->P[b]);
		}
	}
	if (m->nbody > 1) {
		/* recompute children of a free root */
		for (b = 1; b < m->nbody; b++) {
			int j = m->body[b].joint;
			msk_pose X;
			if (s->j[j].kind == J_FREE) continue;
			msk_kin_joint(m, j, qref, &X);
			msk_pose_mul(&s->P[m->joint[j].parent], &X, &s->P[b]);
		}
	}
	for (b = 1; b < m->nbody; b++) {
		sbody *B = &s->b[b];
		msk_pose Hi;
		if (B->kind == B_WELD || B->kind == B_DRIVEN) {
			msk_pose_inv(&s->P[B->host], &Hi);
			msk_pose_mul(&Hi, &s->P[b], &B->off);
		} else msk_pose_identity(&B->off);
	}
	/* composite masses */
	for (b = 1; b < m->nbody; b++) {
		sbody *B = &s->b[b];
		double M = 0, c[3] = { 0, 0, 0 }, I[9] = { 0 };
		dMass dm;
		int k;
		if (B->kind != B_DYN) continue;
		for (k = 1; k < m->nbody; k++) {
			double x[3];
			if (s->b[k].host != b || s->b[k].kind == B_STATIC) continue;
			msk_pose_apply(&s->b[k].off, m->body[k].com, x);
			M += m->body[k].mass;
			for (i = 0; i < 3; i++) c[i] += m->body[k].mass * x[i];
		}
		if (!(M > 0)) { free(qref); return msk_err_set(err, MSK_EINVAL, "", 0, 0, "body %s has no mass", m->body[b].name); }
		for (i = 0; i < 3; i++) c[i] /= M;
		for (k = 1; k < m->nbody; k++) {
			double x[3], d[3];
			if (s->b[k].host != b || s->b[k].kind == B_STATIC) continue;
			msk_pose_apply(&s->b[k].off, m->body[k].com, x);
			for (i = 0; i < 3; i++) d[i] = x[i] - c[i];
			add_inertia(I, s->b[k].off.R, m->body[k].inertia, m->body[k].mass, d);
		}
		memcpy(B->c, c, sizeof c);
		B->mass = M;
		B->id = dBodyCreate(s->w);
		dMassSetParameters(&dm, M, 0, 0, 0, I[0], I[4], I[8], I[1], I[2], I[5]);
		if (!dMassCheck(&dm)) { free(qref); return msk_err_set(err, MSK_EINVAL, "", 0, 0, "body %s: inertia is not physical", m->body[b].name); }
		dBodySetMass(B->id, &dm);
		B->dm = dm;
		/* the gyroscopic torque -w x (I w) is sim.c's (sim_gyro, second
		 * order): ODE's implicit form of it damps rotation (the 3-D chain
		 * of test_sim: 0.30 % energy error in 10 s at 0.25 ms, 0.054 %
		 * with sim_gyro) */
		dBodySetGyroscopicMode(B->id, 0);
	}
	/* place bodies at the construction posture, then joints */
	{
		double *qsave = s->q, z[3] = { 0, 0, 0 }, *qdsave = s->qd, *zero = calloc((size_t)m->ncoord, sizeof(double));
		if (!zero) { free(qref); return MSK_ENOMEM; }
		s->q = qref; s->qd = zero;
		sim_set_bodies(s, 1, z, z);
		s->q = qsave; s->qd = qdsave;
		free(zero);
	}
	for (jj = 0; jj < m->njoint; jj++) {
		sjoint *J = &s->j[jj];
		const msk_joint *jt = &m->joint[jj];
		dBodyID bc = s->b[jt->child].id, bp = s->b[s->b[jt->parent].host].id;
		if (s->b[jt->parent].host == 0) bp = 0;
		if (J->kind == J_HINGE) {
			J->id = dJointCreateHinge(s->w, 0);
			dJointAttach(J->id, bc, bp);
			if (J->exact) {
				const msk_coord *co = &m->coord[J->c[0]];
				J->qref = qref[J->c[0]];
				sim_hinge_axis(s, jj);
				dJointSetHingeAnchor(J->id, J->xa[0], J->xa[1], J->xa[2]);
				dJointSetHingeAxis(J->id, J->u[0], J->u[1], J->u[2]);
				if (co->clamped) {
					dJointSetHingeParam(J->id, dParamLoStop, fmax(-MSK_PI, co->lo - J->qref));
					dJointSetHingeParam(J->id, dParamHiStop, fmin(MSK_PI, co->hi - J->qref));
				}
			}
		} else if (J->kind == J_BALL) {
			double xo[3], RF[9], a1[3], a3[3], ax[3], PFR[9];
			msk_pose PF;
			const msk_coord *c1 = &m->coord[J->c[0]], *c2 = &m->coord[J->c[1]], *c3 = &m->coord[J->c[2]];
			msk_rot_xyz(jt->p_ori, PFR);
			memcpy(PF.R, PFR, sizeof PFR);
			memcpy(PF.p, jt->p_loc, sizeof PF.p);
			msk_pose_apply(&s->P[jt->parent], jt->p_loc, xo);
			J->id = dJointCreateBall(s->w, 0);
			dJointAttach(J->id, bc, bp);
			dJointSetBallAnchor(J->id, xo[0], xo[1], xo[2]);
			/* Euler AMotor with body1 = child: axis 0 = r3 (child), axis 2 = r1
			 * (parent); ODE's angles are then (q3, -sig2 q2, q1) (measured) */
			msk_m3_mul(s->P[jt->parent].R, PFR, RF);
			for (i = 0; i < 3; i++) ax[i] = J->B[i];
			msk_m3_vec(RF, ax, a1);
			for (i = 0; i < 3; i++) ax[i] = J->B[6 + i];
			msk_m3_vec(RF, ax, a3);          /* at the construction posture M = F */
			J->am = dJointCreateAMotor(s->w, 0);
			dJointAttach(J->am, bc, bp);
			dJointSetAMotorMode(J->am, dAMotorEuler);
			dJointSetAMotorAxis(J->am, 0, 1, a3[0], a3[1], a3[2]);
			dJointSetAMotorAxis(J->am, 2, 2, a1[0], a1[1], a1[2]);
			if (c3->clamped && !s->pstop) { dJointSetAMotorParam(J->am, dParamLoStop, c3->lo); dJointSetAMotorParam(J->am, dParamHiStop, c3->hi); }
			if (c2->clamped && !s->pstop) {
				double lo = J->sig2 > 0 ? -c2->hi : c2->lo, hi = J->sig2 > 0 ? -c2->lo : c2->hi;
				dJointSetAMotorParam(J->am, dParamLoStop2, lo);
				dJointSetAMotorParam(J->am, dParamHiStop2, hi);
			}
			if (c1->clamped && !s->pstop) { dJointSetAMotorParam(J->am, dParamLoStop3, c1->lo); dJointSetAMotorParam(J->am, dParamHiStop3, c1->hi); }
			dJointSetFeedback(J->am, &J->fbm);
			(void)PF;
		}
		if (J->id) dJointSetFeedback(J->id, &J->fb);
	}
	free(qref);
	return 0;
}
