/* SPDX-License-Identifier: BSD-2-Clause */
/* scale.c -- scaling a model to a subject (msk_scale.h). */
#include "msk.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int msk_scale_measure(const msk_model *m, const double *q0, const msk_trc *trc, double t0, double t1,
                      const msk_scale_meas *meas, double *factor, msk_err *err)
{
	double *x, sum = 0;
	long f0, f1, f;
	int p, rc;
	if ((rc = msk_trc_frames(trc, t0, t1, &f0, &f1, err))) return rc;
	if (meas->npair < 1) return msk_err_set(err, MSK_EINVAL, NULL, meas->line, 0, "measurement '%s' has no marker pair", meas->name);
	if (!(x = malloc(sizeof *x * 3 * (size_t)(m->nmark ? m->nmark : 1)))) return MSK_ENOMEM;
	msk_ik_markers(m, q0, x);
	for (p = 0; p < meas->npair; p++) {
		const msk_scale_pair *pr = &meas->pair[p];
		int ma = msk_model_marker(m, pr->a), mb = msk_model_marker(m, pr->b);
		int ta = msk_trc_marker(trc, pr->a), tb = msk_trc_marker(trc, pr->b);
		double dm, de = 0;
		long n = 0;
		if (ma < 0 || mb < 0) {
			rc = msk_err_set(err, MSK_ENOTFOUND, NULL, meas->line, 0, "measurement '%s': the model has no marker '%s'", meas->name, ma < 0 ? pr->a : pr->b);
			goto out;
		}
		if (ta < 0 || tb < 0) {
			rc = msk_err_set(err, MSK_ENOTFOUND, trc->file, 0, 0, "measurement '%s': no marker '%s' in the trial", meas->name, ta < 0 ? pr->a : pr->b);
			goto out;
		}
		dm = sqrt((x[3 * ma] - x[3 * mb]) * (x[3 * ma] - x[3 * mb]) + (x[3 * ma + 1] - x[3 * mb + 1]) * (x[3 * ma + 1] - x[3 * mb + 1]) +
		          (x[3 * ma + 2] - x[3 * mb + 2]) * (x[3 * ma + 2] - x[3 * mb + 2]));
		if (!(dm > 1e-9)) {
			rc = msk_err_set(err, MSK_EINVAL, NULL, meas->line, 0, "measurement '%s': markers %s and %s coincide on the model", meas->name, pr->a, pr->b);
			goto out;
		}
		for (f = f0; f <= f1; f++) {
			const double *a = trc->xyz + ((size_t)f * (size_t)trc->nmark + (size_t)ta) * 3;
			const double *b = trc->xyz + ((size_t)f * (size_t)trc->nmark + (size_t)tb) * 3;
			if (isnan(a[0]) || isnan(b[0])) continue;
			de += sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
			n++;
		}
		if (!n) {
			rc = msk_err_set(err, MSK_EINVAL, trc->file, trc->line[f0], 0,
			                 "measurement '%s': marker pair %s - %s is missing in every frame of %g..%g s", meas->name, pr->a, pr->b,
			                 trc->time[f0], trc->time[f1]);
			goto out;
		}
		sum += de / (double)n / dm;
	}
	*factor = sum / meas->npair;
	rc = 0;
out:
	free(x);
	return rc;
}

/* factor of body scaling s along unit direction u (in the body frame) */
static double along(const double s[3], const double u[3])
{
	double a = u[0] * s[0], b = u[1] * s[1], c = u[2] * s[2];
	return sqrt(a * a + b * b + c * c);
}

static void mul3(double v[3], const double s[3]) { v[0] *= s[0]; v[1] *= s[1]; v[2] *= s[2]; }

/* inertia about the COM of a body scaled by s per axis: the second moments
 * J_ii = (I_jj + I_kk - I_ii) / 2 scale by s_i^2, products by s_i s_j
 * (exact for an affine scaling of the mass distribution; for equal factors
 * it is OpenSim's I s^2) */
static void scale_inertia(double I[6], const double s[3])
{
	double J[3];
	J[0] = (I[1] + I[2] - I[0]) / 2;
	J[1] = (I[0] + I[2] - I[1]) / 2;
	J[2] = (I[0] + I[1] - I[2]) / 2;
	J[0] *= s[0] * s[0]; J[1] *= s[1] * s[1]; J[2] *= s[2] * s[2];
	I[0] = J[1] + J[2]; I[1] = J[0] + J[2]; I[2] = J[0] + J[1];
	I[3] *= s[0] * s[1]; I[4] *= s[0] * s[2]; I[5] *= s[1] * s[2];
}

int msk_scale_apply(msk_model *m, const double *s, msk_err *err)
{
	double *q, *l0;
	int i, k, n = m->nmus + m->nlig;
	for (i = 0; i < 3 * m->nbody; i++)
		if (!(s[i] > 0) || !isfinite(s[i])) return msk_err_set(err, MSK_EINVAL, NULL, 0, 0, "scale factor %g of body %s must be positive", s[i], m->body[i / 3].name);
	q = malloc(sizeof *q * (size_t)(m->ncoord + 1));
	l0 = malloc(sizeof *l0 * (size_t)(n + 1));
	if (!q || !l0) { free(q); free(l0); return MSK_ENOMEM; }
	msk_model_default_q(m, q);
	msk_model_couple(m, q);
	for (i = 0; i < n; i++) l0[i] = i < m->nmus ? msk_path_length(m, 0, i, q) : msk_path_length(m, 1, i - m->nmus, q);
	for (i = 1; i < m->nbody; i++) {
		mul3(m->body[i].com, s + 3 * i);
		scale_inertia(m->body[i].inertia, s + 3 * i);
	}
	for (i = 0; i < m->njoint; i++) {
		msk_joint *j = &m->joint[i];
		double R[9];
		mul3(j->p_loc, s + 3 * j->parent);
		mul3(j->c_loc, s + 3 * j->child);
		/* translations along the axes, in the parent-side frame F */
		msk_rot_xyz(j->p_ori, R);
		for (k = 3; k < 6; k++) {
			double u[3];
			msk_m3_vec(R, j->ax[k].axis, u);
			j->ax[k].fn.scale *= along(s + 3 * j->parent, u);
		}
	}
	for (i = 0; i < m->nwrap; i++) {
		msk_wrap *w = &m->wrap[i];
		const double *sb = s + 3 * w->body;
		double R[9], u[3][3];
		mul3(w->trans, sb);
		msk_rot_xyz(w->rot, R);
		for (k = 0; k < 3; k++) { u[k][0] = R[k]; u[k][1] = R[3 + k]; u[k][2] = R[6 + k]; }   /* wrap axes in the body */
		switch (w->type) {
		case MSK_WRAP_SPHERE: w->dim[0] *= (sb[0] + sb[1] + sb[2]) / 3; break;
		case MSK_WRAP_TORUS: { double f = (sb[0] + sb[1] + sb[2]) / 3; w->dim[0] *= f; w->dim[1] *= f; } break;
		case MSK_WRAP_CYLINDER:   /* radius across its z axis, length along it */
			w->dim[0] *= (along(sb, u[0]) + along(sb, u[1])) / 2;
			w->dim[1] *= along(sb, u[2]);
			break;
		case MSK_WRAP_ELLIPSOID:
			for (k = 0; k < 3; k++) w->dim[k] *= along(sb, u[k]);
			break;
		}
	}
	for (i = 0; i < m->npt; i++) {
		msk_ppoint *p = &m->pt[i];
		mul3(p->loc, s + 3 * p->body);
		if (p->type == MSK_PT_MOVING)
			for (k = 0; k < 3; k++) p->mfn[k].scale *= s[3 * p->body + k];
	}
	for (i = 0; i < m->nmark; i++) mul3(m->mark[i].loc, s + 3 * m->mark[i].body);
	/* contact spheres move with their body (centres scaled like markers; radii kept, as OpenSim keeps a ContactSphere's radius) */
	for (i = 0; i < m->nsphere; i++) mul3(m->sphere[i].loc, s + 3 * m->sphere[i].body);
	/* muscle and ligament lengths by the change of the path length at the default pose */
	for (i = 0; i < n; i++) {
		double l1 = i < m->nmus ? msk_path_length(m, 0, i, q) : msk_path_length(m, 1, i - m->nmus, q), r = l1 / l0[i];
		if (!(r > 0) || !isfinite(r)) continue;
		if (i < m->nmus) {
			msk_muscle *u = &m->mus[i];
			u->lopt *= r; u->lts *= r;
			if (u->lmt_max > 0) u->lmt_max *= r;
		} else {
			msk_ligament *l = &m->lig[i - m->nmus];
			l->lr *= r; l->l0 *= r;
		}
	}
	free(q); free(l0);
	return 0;
}

int msk_scale_mass(msk_model *m, const double *s, double M, int preserve)
{
	double tot = 0, f;
	int i, k;
	if (!preserve)
		for (i = 1; i < m->nbody; i++) {
			double v = fabs(s[3 * i] * s[3 * i + 1] * s[3 * i + 2]);
			m->body[i].mass *= v;
			for (k = 0; k < 6; k++) m->body[i].inertia[k] *= v;
		}
	if (!(M > 0)) return 0;
	tot = msk_model_total_mass(m);
	if (!(tot > 0)) return MSK_EINVAL;
	f = M / tot;
	for (i = 1; i < m->nbody; i++) {
		m->body[i].mass *= f;
		for (k = 0; k < 6; k++) m->body[i].inertia[k] *= f;
	}
	return 0;
}

int msk_scale_place_markers(msk_model *m, const msk_trc *trc, const long *frames, int nf,
                            const int *trc_of, const double *q, double max_move)
{
	msk_pose *pose = malloc(sizeof *pose * (size_t)m->nbody);
	double *acc = calloc((size_t)m->nmark * 3 + 1, sizeof *acc);
	int *cnt = calloc((size_t)m->nmark + 1, sizeof *cnt), f, k, moved = 0;
	if (!pose || !acc || !cnt) { free(pose); free(acc); free(cnt); return MSK_ENOMEM; }
	for (f = 0; f < nf; f++) {
		msk_kin_poses(m, q + (size_t)f * (size_t)m->ncoord, pose);
		for (k = 0; k < m->nmark; k++) {
			const double *x;
			double b[3];
			if (m->mark[k].fixed || trc_of[k] < 0) continue;
			x = trc->xyz + ((size_t)frames[f] * (size_t)trc->nmark + (size_t)trc_of[k]) * 3;
			if (isnan(x[0])) continue;
			msk_pose_applyT(&pose[m->mark[k].body], x, b);
			acc[3 * k] += b[0]; acc[3 * k + 1] += b[1]; acc[3 * k + 2] += b[2];
			cnt[k]++;
		}
	}
	for (k = 0; k < m->nmark; k++) {
		double d[3], len;
		int i;
		if (!cnt[k]) continue;
		for (i = 0; i < 3; i++) d[i] = acc[3 * k + i] / cnt[k] - m->mark[k].loc[i];
		len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
		if (max_move >= 0 && len > max_move) for (i = 0; i < 3; i++) d[i] *= max_move / len;
		for (i = 0; i < 3; i++) m->mark[k].loc[i] += d[i];
		moved++;
	}
	free(pose); free(acc); free(cnt);
	return moved;
}

int msk_scale_factors(const msk_model *m, const msk_scale_setup *su, const msk_trc *trc, double t0, double t1,
                      double *s, msk_msgs *warn, msk_err *err)
{
	double *q;
	int i, k, st, rc = 0;
	for (i = 0; i < 3 * m->nbody; i++) s[i] = 1;
	if (!(q = malloc(sizeof *q * (size_t)(m->ncoord + 1)))) return MSK_ENOMEM;
	msk_model_default_q(m, q);
	msk_model_couple(m, q);
	for (st = 0; st < su->norder && !rc; st++) {
		if (su->order[st] == 0) {
			for (i = 0; i < su->nmeas && !rc; i++) {
				const msk_scale_meas *me = &su->meas[i];
				double f;
				if (!me->apply) continue;
				if (!trc) { rc = msk_err_set(err, MSK_EINVAL, su->file, me->line, 0, "measurement '%s' needs a marker file", me->name); break; }
				if ((rc = msk_scale_measure(m, q, trc, t0, t1, me, &f, err))) {
					if (!err->file[0] || err->line == me->line) snprintf(err->file, sizeof err->file, "%s", su->file);
					break;
				}
				for (k = 0; k < me->nbody; k++) {
					int b = msk_model_body(m, me->body[k]), a;
					if (b < 0) { msk_msgs_add(warn, "%s:%ld: measurement '%s': the model has no body '%s': skipped", su->file, me->line, me->name, me->body[k]); continue; }
					for (a = 0; a < 3; a++) if (me->axes[k][a]) s[3 * b + a] = f;
				}
			}
		} else {
			for (i = 0; i < su->nmanual; i++) {
				const msk_scale_manual *ms = &su->manual[i];
				int b;
				if (!ms->apply) continue;
				b = msk_model_body(m, ms->body);
				if (b < 0) { msk_msgs_add(warn, "%s:%ld: <Scale> for '%s': the model has no such body: skipped", su->file, ms->line, ms->body); continue; }
				for (k = 0; k < 3; k++) s[3 * b + k] = ms->s[k];
			}
		}
	}
	free(q);
	return rc;
}

int msk_scale_place(msk_model *m, const msk_trc *trc, long f0, long f1, const msk_ik_task *task, int ntask,
                    const char *file, double max_move, double *q, msk_ik_frame *res, msk_msgs *warn, msk_err *err)
{
	msk_trc *avg = NULL;
	msk_ik *ik = NULL;
	double *x = NULL;
	int *trc_of = NULL, rc;
	long zero = 0;
	if ((rc = msk_trc_average(trc, f0, f1, &avg))) return rc;
	ik = msk_ik_new(m, NULL);
	x = malloc(sizeof *x * 3 * (size_t)(m->nmark + 1));
	trc_of = malloc(sizeof *trc_of * (size_t)(m->nmark + 1));
	if (!ik || !x || !trc_of) { rc = MSK_ENOMEM; goto out; }
	if (ntask && (rc = msk_ik_apply_tasks(ik, m, task, ntask, file, warn, err)) < 0) goto out;
	msk_ik_map_trc(m, avg, trc_of);
	msk_ik_targets(m, avg, trc_of, 0, x);
	msk_model_default_q(m, q);
	if ((rc = msk_ik_solve(ik, x, q, NULL, res))) {
		rc = msk_err_set(err, rc, trc->file, trc->line[f0], 0, "static pose: %s", rc == MSK_EINVAL ? "no marker task in the trial" : "too few markers for the free coordinates");
		goto out;
	}
	rc = msk_scale_place_markers(m, avg, &zero, 1, trc_of, q, max_move);
out:
	msk_trc_free(avg);
	msk_ik_free(ik);
	free(x); free(trc_of);
	return rc;
}
