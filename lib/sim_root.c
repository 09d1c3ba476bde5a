/* SPDX-License-Identifier: BSD-2-Clause */
/* sim_root.c -- the free root's start: its pose and twist from the six
 * coordinates of OpenSim's free pelvis joint (msk_sim.h, msk_sim_root_place),
 * and the residual wrench on it (msk_sim_root_wrench). */
#include "msk.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* the welded root joint of m (parent ground, no coordinate), or -1 */
static int root_joint(const msk_model *m)
{
	int j, k, r = -1;
	for (j = 0; j < m->njoint; j++) {
		int has = 0;
		for (k = 0; k < 6; k++) has |= m->joint[j].ax[k].coord >= 0;
		if (m->joint[j].parent == 0 && !has) r = j;
	}
	return r;
}

/* is body b carried rigidly by the root body (joints with no free coordinate)? */
static int on_root(const msk_model *m, int b, int root)
{
	while (b > 0 && b != root) {
		const msk_joint *jt = &m->joint[m->body[b].joint];
		int k;
		for (k = 0; k < 6; k++) {
			int c = jt->ax[k].coord;
			if (c >= 0 && !m->coord[c].locked && !(m->coord[c].indep >= 0 && m->coord[m->coord[c].indep].locked)) return 0;
		}
		b = jt->parent;
	}
	return b == root;
}

int msk_sim_root_pose(const msk_model *m, double q6[6])
{
	int j = root_joint(m), k;
	double R[9], x[3];
	const msk_joint *jt;
	if (j < 0) return MSK_EINVAL;
	jt = &m->joint[j];
	/* ground <- child: p_loc + R_p (x - c_loc) R_c^T, with the child frame's origin c_loc */
	{
		double Rp[9], Rc[9], Rct[9];
		msk_rot_xyz(jt->p_ori, Rp);
		msk_rot_xyz(jt->c_ori, Rc);
		for (k = 0; k < 9; k++) Rct[k] = Rc[(k % 3) * 3 + k / 3];
		msk_m3_mul(Rp, Rct, R);
		msk_m3_vec(R, jt->c_loc, x);
	}
	msk_sim_angles_zxy(R, q6);
	for (k = 0; k < 3; k++) q6[3 + k] = jt->p_loc[k] - x[k];
	return 0;
}

int msk_sim_root_place(msk_model *m, const msk_model *skel, const double *qs, const double *qds, double v0[6], msk_err *err)
{
	static const double z[3] = { 0, 0, 1 }, x[3] = { 1, 0, 0 }, yv[3] = { 0, 1, 0 };
	int j = root_joint(m), nc = m->ncoord, b, k, pb = -1, rc = 0;
	double R[9], Rz[9], Rx[9], Ry[9], T1[9], a[3], M = 0, v[3] = { 0, 0, 0 };
	const double *q6 = qs + nc;
	msk_joint *jt;
	msk_model *own = NULL;
	msk_pose *P = NULL;
	double *w = NULL, *vc = NULL, *qdd = NULL;
	if (j < 0) return msk_err_set(err, MSK_EINVAL, m->source, 0, 0, "model %s has no welded root joint to free", m->name);
	for (k = 0; k < 6; k++)
		if (!isfinite(q6[k]) || (qds && !isfinite(qds[nc + k])))
			return msk_err_set(err, MSK_ERANGE, m->source, 0, 0, "free root: coordinate %d of 6 is not finite", k + 1);
	jt = &m->joint[j];
	/* the pose: z-x-y body-fixed rotations, the origin at the translation */
	msk_rot_axis(z, q6[0], Rz);
	msk_rot_axis(x, q6[1], Rx);
	msk_rot_axis(yv, q6[2], Ry);
	msk_m3_mul(Rz, Rx, T1);
	msk_m3_mul(T1, Ry, R);
	msk_sim_angles_xyz(R, a);
	for (k = 0; k < 3; k++) { jt->p_ori[k] = a[k]; jt->p_loc[k] = q6[3 + k]; }
	memset(jt->c_loc, 0, sizeof jt->c_loc);
	memset(jt->c_ori, 0, sizeof jt->c_ori);
	if (!v0) return 0;
	/* the twist: the root body's angular velocity and the velocity of the
	 * centre of mass of the bodies it carries rigidly */
	if (!skel) {
		memset(jt->p_ori, 0, sizeof jt->p_ori);
		memset(jt->p_loc, 0, sizeof jt->p_loc);
		rc = msk_invdyn_free_root(m, &own, err);
		for (k = 0; k < 3; k++) { jt->p_ori[k] = a[k]; jt->p_loc[k] = q6[3 + k]; }
		if (rc) return rc;
		skel = own;
	}
	if (skel->ncoord != nc + 6) { rc = msk_err_set(err, MSK_EINVAL, m->source, 0, 0, "free root: the skeleton does not match model %s", m->name); goto out; }
	for (b = 1; b < skel->nbody; b++) if (skel->joint[skel->body[b].joint].parent == 0) pb = b;
	P = malloc(sizeof *P * (size_t)skel->nbody);
	w = calloc(3 * (size_t)skel->nbody, sizeof *w);
	vc = calloc(3 * (size_t)skel->nbody, sizeof *vc);
	qdd = calloc((size_t)skel->ncoord, sizeof *qdd);
	if (!P || !w || !vc || !qdd) { rc = msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); goto out; }
	if (pb < 0) { rc = msk_err_set(err, MSK_EINVAL, m->source, 0, 0, "free root: no root body"); goto out; }
	if (qds) {
		double *qz = qdd;   /* zeros: the accelerations do not enter the velocities */
		if ((rc = msk_invdyn_kin(skel, qs, qds, qz, P, w, NULL, vc, NULL))) goto out;
	}
	for (b = 1; b < skel->nbody; b++)
		if (on_root(skel, b, pb)) {
			for (k = 0; k < 3; k++) v[k] += skel->body[b].mass * vc[3 * b + k];
			M += skel->body[b].mass;
		}
	for (k = 0; k < 3; k++) { v0[k] = w[3 * pb + k]; v0[3 + k] = M > 0 ? v[k] / M : 0; }
out:
	free(P); free(w); free(vc); free(qdd);
	msk_model_free(own);
	return rc;
}

void msk_sim_root_wrench(const double ang[3], const double r6[6], double f[3], double t[3])
{
	double c0 = cos(ang[0]), s0 = sin(ang[0]), c1 = cos(ang[1]), s1 = sin(ang[1]);
	double e[3][3] = { { 0, 0, 1 }, { c0, s0, 0 }, { -s0 * c1, c0 * c1, s1 } }, Ei[3][3], det;
	int k, i;
	/* E: ground angular velocity per unit rate of the z-x-y angles (columns
	 * e[k]); the generalised moments r are E^T t, so t = E^-T r */
	msk_v3_cross(e[1], e[2], Ei[0]);
	msk_v3_cross(e[2], e[0], Ei[1]);
	msk_v3_cross(e[0], e[1], Ei[2]);
	det = msk_v3_dot(e[0], Ei[0]);
	for (k = 0; k < 3; k++) { Ei[k][0] /= det; Ei[k][1] /= det; Ei[k][2] /= det; }
	for (i = 0; i < 3; i++) t[i] = 0;
	for (k = 0; k < 3; k++) for (i = 0; i < 3; i++) t[i] += r6[k] * Ei[k][i];
	for (k = 0; k < 3; k++) f[k] = r6[3 + k];
}
