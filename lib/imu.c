/* SPDX-License-Identifier: BSD-2-Clause */
/* imu.c -- inertial sensors: quaternions, the Madgwick MARG filter,
 * sensor-to-segment calibration, joint angles on the model, heel strikes
 * and synthetic sensor signals.  Declarations and conventions: msk_imu.h. */
#include "msk.h"
#include "msk_imu.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI MSK_PI

/* ------------------------------------------------------------------ */
/* small linear algebra */

/* 3x3 helpers: lib/kin.c */
#define mm msk_m3_mul
#define mtm msk_m3_tmul
#define mv msk_m3_vec
#define mtv msk_m3_tvec
#define cross msk_v3_cross

static double norm3(const double a[3]) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

static int finite3(const double *a)
{
	return a && isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]);
}

/* ------------------------------------------------------------------ */
/* quaternions */

void msk_quat_mul(const double a[4], const double b[4], double ab[4])
{
	double t[4];
	t[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
	t[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
	t[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
	t[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
	memcpy(ab, t, sizeof t);
}

void msk_quat_conj(const double q[4], double qc[4])
{
	qc[0] = q[0]; qc[1] = -q[1]; qc[2] = -q[2]; qc[3] = -q[3];
}

double msk_quat_normalize(double q[4])
{
	double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
	int i;
	if (n > 0 && isfinite(n)) for (i = 0; i < 4; i++) q[i] /= n;
	return n;
}

void msk_quat_to_R(const double q[4], double R[9])
{
	double w = q[0], x = q[1], y = q[2], z = q[3];
	R[0] = 1 - 2 * (y * y + z * z); R[1] = 2 * (x * y - w * z);     R[2] = 2 * (x * z + w * y);
	R[3] = 2 * (x * y + w * z);     R[4] = 1 - 2 * (x * x + z * z); R[5] = 2 * (y * z - w * x);
	R[6] = 2 * (x * z - w * y);     R[7] = 2 * (y * z + w * x);     R[8] = 1 - 2 * (x * x + y * y);
}

void msk_quat_from_R(const double R[9], double q[4])
{
	double tr = R[0] + R[4] + R[8], s;
	if (tr > 0) {
		s = 2 * sqrt(tr + 1);
		q[0] = s / 4; q[1] = (R[7] - R[5]) / s; q[2] = (R[2] - R[6]) / s; q[3] = (R[3] - R[1]) / s;
	} else if (R[0] > R[4] && R[0] > R[8]) {
		s = 2 * sqrt(1 + R[0] - R[4] - R[8]);
		q[0] = (R[7] - R[5]) / s; q[1] = s / 4; q[2] = (R[1] + R[3]) / s; q[3] = (R[2] + R[6]) / s;
	} else if (R[4] > R[8]) {
		s = 2 * sqrt(1 + R[4] - R[0] - R[8]);
		q[0] = (R[2] - R[6]) / s; q[1] = (R[1] + R[3]) / s; q[2] = s / 4; q[3] = (R[5] + R[7]) / s;
	} else {
		s = 2 * sqrt(1 + R[8] - R[0] - R[4]);
		q[0] = (R[3] - R[1]) / s; q[1] = (R[2] + R[6]) / s; q[2] = (R[5] + R[7]) / s; q[3] = s / 4;
	}
	if (q[0] < 0) { q[0] = -q[0]; q[1] = -q[1]; q[2] = -q[2]; q[3] = -q[3]; }
	msk_quat_normalize(q);
}

void msk_quat_rotate(const double q[4], const double v[3], double out[3])
{
	double R[9];
	msk_quat_to_R(q, R);
	mv(R, v, out);
}

void msk_rot_log(const double R[9], double w[3])
{
	double q[4], s, a;
	msk_quat_from_R(R, q);          /* w >= 0: angle in [0, pi] */
	s = sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
	if (s < 1e-12) {                /* small angle: w = 2 v (1 + O(v^2)) */
		w[0] = 2 * q[1]; w[1] = 2 * q[2]; w[2] = 2 * q[3];
		return;
	}
	a = 2 * atan2(s, q[0]);
	w[0] = a * q[1] / s; w[1] = a * q[2] / s; w[2] = a * q[3] / s;
}

void msk_rot_exp(const double w[3], double R[9])
{
	double a = norm3(w);
	if (a == 0) { memset(R, 0, 9 * sizeof *R); R[0] = R[4] = R[8] = 1; return; }
	msk_rot_axis(w, a, R);
}

int msk_quat_mean(const double *q, long n, double out[4])
{
	double s[4] = { 0, 0, 0, 0 };
	long k;
	int i;
	if (n < 1) return MSK_EINVAL;
	for (k = 0; k < n; k++) {
		const double *p = q + 4 * k;
		double d = p[0] * q[0] + p[1] * q[1] + p[2] * q[2] + p[3] * q[3];
		for (i = 0; i < 4; i++) s[i] += d < 0 ? -p[i] : p[i];
	}
	if (!(msk_quat_normalize(s) > 0)) return MSK_EINVAL;
	memcpy(out, s, sizeof s);
	return 0;
}

/* ------------------------------------------------------------------ */
/* Madgwick MARG filter */

void msk_ahrs_init(msk_ahrs *f, double beta, double zeta)
{
	memset(f, 0, sizeof *f);
	f->q[0] = 1;
	f->beta = beta;
	f->zeta = zeta;
}

int msk_ahrs_align(msk_ahrs *f, const double a[3], const double m[3])
{
	double z[3], x[3], y[3], R[9], n, d;
	int i;
	if (!finite3(a) || !((n = norm3(a)) > 0)) return MSK_EINVAL;
	for (i = 0; i < 3; i++) z[i] = a[i] / n;
	if (finite3(m) && norm3(m) > 0) {
		d = m[0] * z[0] + m[1] * z[1] + m[2] * z[2];
		for (i = 0; i < 3; i++) x[i] = m[i] - d * z[i];
	} else {
		x[0] = 1; x[1] = 0; x[2] = 0;
		d = z[0];
		for (i = 0; i < 3; i++) x[i] -= d * z[i];
		if (norm3(x) < 1e-6) { x[0] = 0; x[1] = 1; x[2] = 0; d = z[1]; for (i = 0; i < 3; i++) x[i] -= d * z[i]; }
	}
	if (!((n = norm3(x)) > 1e-9)) return MSK_EINVAL;
	for (i = 0; i < 3; i++) x[i] /= n;
	cross(z, x, y);
	/* world axes in the sensor frame are the rows of R (R maps sensor -> world) */
	for (i = 0; i < 3; i++) { R[i] = x[i]; R[3 + i] = y[i]; R[6 + i] = z[i]; }
	msk_quat_from_R(R, f->q);
	f->aligned = 1;
	return 0;
}

void msk_ahrs_update(msk_ahrs *f, const double g[3], const double a[3], const double m[3],
                     double dt)
{
	double w[3], e[3] = { 0, 0, 0 }, R[9], dq[4], qw[4], n;
	int i, have_a, have_m;
	if (!f->aligned && msk_ahrs_align(f, a, m) == 0) return;
	if (!finite3(g) || !(dt > 0)) return;
	if (!f->have_g) { memcpy(f->g0, g, sizeof f->g0); f->have_g = 1; }
	have_a = finite3(a) && norm3(a) > 0;
	if (have_a && f->gate > 0 && fabs(norm3(a) / MSK_GRAVITY - 1) > f->gate) have_a = 0;
	have_m = have_a && finite3(m) && norm3(m) > 0;
	msk_quat_to_R(f->q, R);
	if (have_a) {
		double ah[3], up[3], t[3];
		n = norm3(a);
		for (i = 0; i < 3; i++) ah[i] = a[i] / n;
		up[0] = R[6]; up[1] = R[7]; up[2] = R[8];     /* R' z */
		cross(up, ah, e);
		if (have_m) {
			double mh[3], h[3], b[3], bs[3];
			n = norm3(m);
			for (i = 0; i < 3; i++) mh[i] = m[i] / n;
			mv(R, mh, h);
			b[0] = sqrt(h[0] * h[0] + h[1] * h[1]); b[1] = 0; b[2] = h[2];
			mtv(R, b, bs);
			cross(bs, mh, t);
			for (i = 0; i < 3; i++) e[i] += t[i];
		}
	}
	n = norm3(e);
	for (i = 0; i < 3; i++) {
		double eh = n > 0 ? e[i] / n : 0;
		f->wb[i] += 2 * f->zeta * eh * dt;
		w[i] = 0.5 * (g[i] + f->g0[i]) - f->wb[i] - 2 * f->beta * eh;
	}
	memcpy(f->g0, g, sizeof f->g0);
	/* q <- q (x) exp(w dt / 2): exact for a rate constant over the step
	 * (equal to Madgwick's q + qdot dt to first order) */
	n = norm3(w) * dt;
	qw[0] = cos(n / 2);
	for (i = 0; i < 3; i++) qw[1 + i] = n > 0 ? sin(n / 2) * w[i] * dt / n : 0;
	msk_quat_mul(f->q, qw, dq);
	memcpy(f->q, dq, sizeof dq);
	msk_quat_normalize(f->q);
}

/* ------------------------------------------------------------------ */
/* sensors on the model */

#define MAXJ 8    /* joints on one chain */
#define MAXQ 6    /* free coordinates on one chain */

struct chain {
	int parent;            /* sensor index, -1: the pelvis held at its calibration pose */
	int child;             /* sensor index */
	int nj, j[MAXJ];       /* joints, from the parent body down to the child */
	int nq, c[MAXQ];       /* free coordinates */
	int solved;            /* solved at least once (else start from q_cal) */
};

struct msk_imu {
	const msk_model *m;
	int ns;
	int *body;             /* body of each sensor */
	double *off;           /* R_off of each sensor, 9 each */
	double Rvp[9];         /* virtual pelvis segment orientation (ground) */
	double Wg[9];          /* sensor world -> model ground */
	int nc;
	struct chain *ch;
	int ncoord, *coord;    /* output coordinates */
	double *qw;            /* working coordinates */
	double *qcal;
	int calibrated;
	int bounded;           /* clamp the coordinates to their ranges (default 1) */
};

static int ends_with(const char *s, const char *suf)
{
	size_t n = strlen(s), k = strlen(suf);
	return n >= k && strcmp(s + n - k, suf) == 0;
}

int msk_imu_sensor_body(const msk_model *m, const char *name, char side)
{
	static const char *const alias[][2] = {
		{ "thigh", "femur" }, { "shank", "tibia" }, { "foot", "calcn" }, { "pelvis", "pelvis" },
		{ "femur", "femur" }, { "tibia", "tibia" }, { "calcn", "calcn" }, { "talus", "talus" },
		{ "toes", "toes" }, { "torso", "torso" }
	};
	char base[MSK_NAME], buf[2 * MSK_NAME + 4];
	size_t n = strlen(name), i;
	char sd = 0;
	int b;
	if (n == 0 || n >= sizeof base) return -1;
	memcpy(base, name, n + 1);
	if (ends_with(base, "_imu")) base[n -= 4] = 0;
	if ((b = msk_model_body(m, base)) >= 0) return b;
	if (n > 2 && base[n - 2] == '_' && (base[n - 1] == 'r' || base[n - 1] == 'l')) {
		sd = base[n - 1];
		base[n - 2] = 0;
	}
	for (i = 0; i < sizeof alias / sizeof alias[0]; i++) {
		if (strcmp(base, alias[i][0]) != 0) continue;
		if (strcmp(alias[i][1], "pelvis") == 0 || strcmp(alias[i][1], "torso") == 0) {
			if (sd) return -1;
			return msk_model_body(m, alias[i][1]);
		}
		snprintf(buf, sizeof buf, "%s_%c", alias[i][1], sd ? sd : side);
		return msk_model_body(m, buf);
	}
	return -1;
}

void msk_imu_free(msk_imu *s)
{
	if (!s) return;
	free(s->body); free(s->off); free(s->ch); free(s->coord); free(s->qw); free(s->qcal);
	free(s);
}

static int driver(const msk_model *m, int c)
{
	int guard = 0;
	while (c >= 0 && m->coord[c].indep >= 0 && guard++ < 16) c = m->coord[c].indep;
	return c;
}

int msk_imu_new(const msk_model *m, int nsens, const char *const *names, char side,
                msk_imu **out, msk_err *err)
{
	msk_imu *s;
	int i, k, pelvis;
	*out = NULL;
	if (!m || nsens < 1) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "no sensors");
	s = calloc(1, sizeof *s);
	if (s) s->bounded = 1;
	if (!s) return MSK_ENOMEM;
	s->m = m;
	s->ns = nsens;
	s->body = calloc((size_t)nsens, sizeof *s->body);
	s->off = calloc((size_t)nsens * 9, sizeof *s->off);
	s->ch = calloc((size_t)nsens, sizeof *s->ch);
	s->coord = calloc((size_t)m->ncoord + 1, sizeof *s->coord);
	s->qw = calloc((size_t)m->ncoord + 1, sizeof *s->qw);
	s->qcal = calloc((size_t)m->ncoord + 1, sizeof *s->qcal);
	if (!s->body || !s->off || !s->ch || !s->coord || !s->qw || !s->qcal) {
		msk_imu_free(s);
		return MSK_ENOMEM;
	}
	for (i = 0; i < nsens; i++) {
		int b = msk_imu_sensor_body(m, names[i], side);
		if (b <= 0) {
			msk_imu_free(s);
			return msk_err_set(err, MSK_ENOTFOUND, "", 0, 0,
			                   "sensor '%s': no body of that name in model %s "
			                   "(names: pelvis, femur_r, tibia_r, calcn_r, thigh_r, shank_r, foot_r, ... with optional _imu)",
			                   names[i], m->name);
		}
		for (k = 0; k < i; k++)
			if (s->body[k] == b) {
				msk_imu_free(s);
				return msk_err_set(err, MSK_EINVAL, "", 0, 0, "sensors '%s' and '%s' are both on body %s",
				                   names[k], names[i], m->body[b].name);
			}
		s->body[i] = b;
	}
	pelvis = msk_model_body(m, "pelvis");
	/* chains: from each sensor's body up to the nearest instrumented body
	 * (or the pelvis) */
	for (i = 0; i < nsens; i++) {
		struct chain c;
		int b = s->body[i], p, sp = -2, jj[MAXJ], nj = 0, guard = 0;
		memset(&c, 0, sizeof c);
		c.child = i;
		while (b > 0 && guard++ < m->nbody) {
			int j = m->body[b].joint;
			if (j < 0) break;
			if (nj == MAXJ) break;
			jj[nj++] = j;
			p = m->joint[j].parent;
			for (k = 0; k < nsens; k++) if (s->body[k] == p) sp = k;
			if (sp >= 0) break;
			if (p == pelvis) { sp = -1; break; }
			b = p;
		}
		if (sp == -2) continue;   /* a root (the pelvis itself, or nothing above) */
		c.parent = sp;
		for (k = 0; k < nj; k++) c.j[k] = jj[nj - 1 - k];
		c.nj = nj;
		for (k = 0; k < nj; k++) {
			const msk_joint *J = &m->joint[c.j[k]];
			int a, r;
			for (a = 0; a < 3; a++) {
				int d = driver(m, J->ax[a].coord);
				if (d < 0 || m->coord[d].locked || m->coord[d].type != MSK_COORD_ROT) continue;
				for (r = 0; r < c.nq; r++) if (c.c[r] == d) break;
				if (r < c.nq) continue;
				if (c.nq == MAXQ) break;
				c.c[c.nq++] = d;
			}
		}
		if (c.nq == 0) continue;
		s->ch[s->nc++] = c;
		for (k = 0; k < c.nq; k++) s->coord[s->ncoord++] = c.c[k];
	}
	if (s->nc == 0) {
		msk_imu_free(s);
		return msk_err_set(err, MSK_EINVAL, "", 0, 0,
		                   "no joint angle follows from these sensors (need two adjacent segments, or a femur)");
	}
	msk_model_default_q(m, s->qcal);
	msk_model_couple(m, s->qcal);
	memcpy(s->qw, s->qcal, sizeof(double) * (size_t)m->ncoord);
	*out = s;
	return 0;
}

int msk_imu_body(const msk_imu *s, int i) { return s && i >= 0 && i < s->ns ? s->body[i] : -1; }
int msk_imu_ncoord(const msk_imu *s) { return s ? s->ncoord : 0; }
int msk_imu_coord(const msk_imu *s, int k) { return s && k >= 0 && k < s->ncoord ? s->coord[k] : -1; }

void msk_rot_space_xyz(const double e[3], double R[9])
{
	static const double ex[3] = { 1, 0, 0 }, ey[3] = { 0, 1, 0 }, ez[3] = { 0, 0, 1 };
	double Rx[9], Ry[9], Rz[9], T[9];
	msk_rot_axis(ex, e[0], Rx);
	msk_rot_axis(ey, e[1], Ry);
	msk_rot_axis(ez, e[2], Rz);
	mm(Ry, Rx, T);
	mm(Rz, T, R);
}

void msk_imu_heading_from(const double qs[4], const double fwd[3], const double S[9], double Wg[9])
{
	static const double ey[3] = { 0, 1, 0 };
	double ang, f[3], fg[3], Ry[9];
	/* the base sensor's forward axis, in the ground, made horizontal */
	msk_quat_rotate(qs, fwd, f);
	mv(S, f, fg);
	ang = atan2(-fg[2], fg[0]);     /* heading of fg about +y (x towards -z) */
	msk_rot_axis(ey, -ang, Ry);
	mm(Ry, S, Wg);
}

void msk_imu_heading(const double qs[4], const double fwd[3], const double up[3], double Wg[9])
{
	static const double ex[3] = { 1, 0, 0 }, ey[3] = { 0, 1, 0 };
	double u[3], n = norm3(up), T[9], ax[3], ang;
	int i;
	for (i = 0; i < 3; i++) u[i] = up[i] / n;
	/* T: the shortest rotation taking u to the ground's y */
	cross(u, ey, ax);
	ang = atan2(norm3(ax), u[1]);
	if (norm3(ax) < 1e-12) {
		if (u[1] > 0) { memset(T, 0, sizeof T); T[0] = T[4] = T[8] = 1; }
		else msk_rot_axis(ex, PI, T);
	} else msk_rot_axis(ax, ang, T);
	msk_imu_heading_from(qs, fwd, T, Wg);
}

int msk_imu_calibrate(msk_imu *s, const double *qs, const double *qcal, const double *Wg)
{
	const msk_model *m = s->m;
	msk_pose *P = malloc(sizeof *P * (size_t)m->nbody);
	int i, pelvis = msk_model_body(m, "pelvis");
	if (!P) return MSK_ENOMEM;
	if (Wg) memcpy(s->Wg, Wg, sizeof s->Wg);
	else { memset(s->Wg, 0, sizeof s->Wg); s->Wg[0] = s->Wg[4] = s->Wg[8] = 1; }
	if (qcal) memcpy(s->qcal, qcal, sizeof(double) * (size_t)m->ncoord);
	else msk_model_default_q(m, s->qcal);
	msk_model_couple(m, s->qcal);
	msk_kin_poses(m, s->qcal, P);
	for (i = 0; i < s->ns; i++) {
		double R[9], WR[9];
		double qn[4];
		memcpy(qn, qs + 4 * i, sizeof qn);
		if (!(msk_quat_normalize(qn) > 0)) { free(P); return MSK_EINVAL; }
		msk_quat_to_R(qn, R);
		mm(s->Wg, R, WR);
		mtm(WR, P[s->body[i]].R, s->off + 9 * i);   /* R_off = (Wg R_s)' G_b */
	}
	if (pelvis >= 0) memcpy(s->Rvp, P[pelvis].R, sizeof s->Rvp);
	else { memset(s->Rvp, 0, sizeof s->Rvp); s->Rvp[0] = s->Rvp[4] = s->Rvp[8] = 1; }
	memcpy(s->qw, s->qcal, sizeof(double) * (size_t)m->ncoord);
	for (i = 0; i < s->nc; i++) s->ch[i].solved = 0;
	s->calibrated = 1;
	free(P);
	return 0;
}

void msk_imu_segment(const msk_imu *s, int i, const double qs[4], double R[9])
{
	double qn[4], Rs[9];
	memcpy(qn, qs, sizeof qn);
	msk_quat_normalize(qn);
	msk_quat_to_R(qn, Rs);
	mm(s->Wg, Rs, Rs);
	mm(Rs, s->off + 9 * i, R);
}

/* rotation parent -> child of chain c at the working coordinates */
static void chain_rot(msk_imu *s, const struct chain *c, double R[9])
{
	int k;
	msk_model_couple(s->m, s->qw);
	memset(R, 0, 9 * sizeof *R);
	R[0] = R[4] = R[8] = 1;
	for (k = 0; k < c->nj; k++) {
		msk_pose X;
		msk_kin_joint(s->m, c->j[k], s->qw, &X);
		mm(R, X.R, R);
	}
}

static void residual(msk_imu *s, const struct chain *c, const double Rm[9], double r[3])
{
	double R[9], E[9];
	chain_rot(s, c, R);
	mtm(R, Rm, E);
	msk_rot_log(E, r);
}

/* Levenberg-Marquardt on the chain's coordinates; with s->bounded each
 * coordinate stays in its range [lo, hi]: a coordinate at a bound whose step
 * points out of the range is held there and the step re-solved without it
 * (active set), the others are clamped to their bounds */
static int solve_chain(msk_imu *s, struct chain *c, const double Rm[9])
{
	const double h = 1e-6;
	double r[3], rp[3], rn[3], J[3 * MAXQ], A[MAXQ * MAXQ], g[MAXQ], cost, x0[MAXQ], lo[MAXQ], hi[MAXQ];
	int it, k, a, b, n = c->nq, held[MAXQ];
	for (k = 0; k < n; k++) {
		const msk_coord *cc = &s->m->coord[c->c[k]];
		lo[k] = s->bounded ? cc->lo : -INFINITY;
		hi[k] = s->bounded ? cc->hi : INFINITY;
	}
	if (!c->solved)
		for (k = 0; k < n; k++) s->qw[c->c[k]] = s->qcal[c->c[k]];
	for (k = 0; k < n; k++) s->qw[c->c[k]] = fmin(fmax(s->qw[c->c[k]], lo[k]), hi[k]);
	residual(s, c, Rm, r);
	cost = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
	for (it = 0; it < 50; it++) {
		double lambda = 1e-12, step = 0, ncost;
		for (k = 0; k < n; k++) {
			double v = s->qw[c->c[k]];
			s->qw[c->c[k]] = v + h; residual(s, c, Rm, rp);
			s->qw[c->c[k]] = v - h; residual(s, c, Rm, rn);
			s->qw[c->c[k]] = v;
			for (a = 0; a < 3; a++) J[a * n + k] = (rp[a] - rn[a]) / (2 * h);
		}
		for (;;) {
			int pass, more = 1;
			for (k = 0; k < n; k++) held[k] = 0;
			for (pass = 0; pass <= n && more; pass++) {
				for (a = 0; a < n; a++) {
					g[a] = 0;
					for (k = 0; k < 3; k++) g[a] -= J[k * n + a] * r[k];
					for (b = 0; b < n; b++) {
						A[a * n + b] = 0;
						for (k = 0; k < 3; k++) A[a * n + b] += J[k * n + a] * J[k * n + b];
					}
					A[a * n + a] += lambda * (1 + A[a * n + a]);
				}
				for (a = 0; a < n; a++)          /* held coordinates: step 0 */
					if (held[a]) {
						for (b = 0; b < n; b++) A[a * n + b] = A[b * n + a] = 0;
						A[a * n + a] = 1;
						g[a] = 0;
					}
				if (msk_linalg_chol_solve(A, g, n)) break;
				more = 0;
				for (k = 0; k < n; k++) {
					double v = s->qw[c->c[k]];
					if (held[k]) continue;
					if ((v <= lo[k] && g[k] < 0) || (v >= hi[k] && g[k] > 0)) { held[k] = 1; more = 1; }
				}
			}
			if (more) { lambda = lambda * 100 + 1e-9; if (lambda > 1e6) return MSK_ECONVERGE; continue; }
			for (k = 0; k < n; k++) {
				x0[k] = s->qw[c->c[k]];
				s->qw[c->c[k]] = x0[k] + g[k];
				if (s->qw[c->c[k]] < lo[k] || s->qw[c->c[k]] > hi[k]) {   /* clamped: the step taken */
					s->qw[c->c[k]] = fmin(fmax(s->qw[c->c[k]], lo[k]), hi[k]);
					g[k] = s->qw[c->c[k]] - x0[k];
				}
			}
			residual(s, c, Rm, rp);
			ncost = rp[0] * rp[0] + rp[1] * rp[1] + rp[2] * rp[2];
			if (ncost <= cost || !(lambda < 1e6)) break;
			for (k = 0; k < n; k++) s->qw[c->c[k]] = x0[k];
			lambda = lambda * 100 + 1e-9;
		}
		if (!(lambda < 1e6)) return MSK_ECONVERGE;
		memcpy(r, rp, sizeof r);
		step = 0;
		for (k = 0; k < n; k++) step = fmax(step, fabs(g[k]));
		cost = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
		if (step < 1e-11) break;
	}
	c->solved = 1;
	return it < 50 ? 0 : MSK_ECONVERGE;
}

void msk_imu_set_bounded(msk_imu *s, int on)
{
	if (s) s->bounded = on != 0;
}

int msk_imu_solve(msk_imu *s, const double *qs, double *q)
{
	int i, k, rc = 0;
	if (!s->calibrated) return MSK_EINVAL;
	for (i = 0; i < s->nc; i++) {
		struct chain *c = &s->ch[i];
		double Rp[9], Rc[9], Rm[9];
		const double *qp = c->parent >= 0 ? qs + 4 * c->parent : NULL;
		const double *qc = qs + 4 * c->child;
		int bad = !(isfinite(qc[0]) && isfinite(qc[1]) && isfinite(qc[2]) && isfinite(qc[3]));
		if (qp) bad |= !(isfinite(qp[0]) && isfinite(qp[1]) && isfinite(qp[2]) && isfinite(qp[3]));
		if (bad) {
			for (k = 0; k < c->nq; k++) q[c->c[k]] = NAN;
			c->solved = 0;
			continue;
		}
		if (qp) msk_imu_segment(s, c->parent, qp, Rp);
		else memcpy(Rp, s->Rvp, sizeof Rp);
		msk_imu_segment(s, c->child, qc, Rc);
		mtm(Rp, Rc, Rm);
		if (solve_chain(s, c, Rm)) rc = MSK_ECONVERGE;
		for (k = 0; k < c->nq; k++) q[c->c[k]] = s->qw[c->c[k]];
	}
	return rc;
}

int msk_imu_sagittal_rate(const double *t, const double *R, long n, double *w)
{
	long k;
	if (!t || !R || !w || n < 1) return MSK_EINVAL;
	for (k = 0; k < n; k++) {
		long a = k > 0 ? k - 1 : 0, b = k + 1 < n ? k + 1 : n - 1;
		double E[9], v[3];
		const double *Ra = R + 9 * a, *Rb = R + 9 * b;
		int i, j;
		for (i = 0; i < 3; i++)
			for (j = 0; j < 3; j++)
				E[3 * i + j] = Ra[i] * Rb[j] + Ra[3 + i] * Rb[3 + j] + Ra[6 + i] * Rb[6 + j];
		msk_rot_log(E, v);
		w[k] = b > a ? v[2] / (t[b] - t[a]) : 0;
	}
	return 0;
}

int msk_imu_quat_cell(const char *c, double q[4])
{
	char *end;
	int k;
	if (!c) return MSK_EPARSE;
	for (k = 0; k < 4; k++) {
		q[k] = strtod(c, &end);
		if (end == c) return MSK_EPARSE;
		c = end;
		if (k < 3) { if (*c != ',') return MSK_EPARSE; c++; }
	}
	while (*c == ' ') c++;
	return *c ? MSK_EPARSE : 0;
}

int msk_imu_read_placement(const char *path, int ns, const char *const *names, double *qs,
                           msk_msgs *warn, msk_err *err)
{
	msk_tab *t = NULL;
	double *qv = NULL;
	int i, c, rc, tc;
	long r;
	if (!path || ns < 1 || !names || !qs) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "placement: bad arguments");
	if ((rc = msk_tab_read(path, &t, err))) return rc;
	if (t->nrow < 1) { rc = msk_err_set(err, MSK_EPARSE, t->file, t->hdr_line, 0, "no orientation rows"); goto out; }
	tc = msk_tab_col(t, "time");
	for (c = 0; c < t->ncol; c++) {          /* columns that name no sensor of the trial */
		int used = c == tc;
		for (i = 0; i < ns && !used; i++) used = !strcmp(t->name[c], names[i]);
		if (!used) msk_msgs_add(warn, "%s:%ld:%d: column '%s': no such sensor in the trial, ignored",
		                        t->file, t->hdr_line, c + 1, t->name[c]);
	}
	if (!(qv = malloc(sizeof *qv * 4 * (size_t)t->nrow))) { rc = msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory"); goto out; }
	for (i = 0; i < ns; i++) {
		if ((c = msk_tab_col(t, names[i])) < 0 || c == tc) {
			rc = msk_err_set(err, MSK_ENOTFOUND, t->file, t->hdr_line, 0,
			                 "no orientation for sensor '%s' of the trial (the calibration needs every sensor)", names[i]);
			goto out;
		}
		for (r = 0; r < t->nrow; r++) {
			double *q = qv + 4 * r, n;
			const char *cell = msk_tab_str(t, r, c);
			if (msk_imu_quat_cell(cell, q)) {
				rc = msk_err_set(err, MSK_EPARSE, t->file, t->line[r], c + 1,
				                 "column '%s': expected a quaternion 'w,x,y,z', found '%s'", names[i], cell ? cell : "");
				goto out;
			}
			n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
			if (!(fabs(n - 1) <= 1e-3)) {
				rc = msk_err_set(err, MSK_ERANGE, t->file, t->line[r], c + 1,
				                 "sensor '%s': quaternion norm %.6g is not 1 (off by more than 1e-3)", names[i], n);
				goto out;
			}
		}
		if ((rc = msk_quat_mean(qv, t->nrow, qs + 4 * i))) {
			rc = msk_err_set(err, MSK_EINVAL, t->file, t->hdr_line, c + 1, "sensor '%s': no mean orientation", names[i]);
			goto out;
		}
	}
	rc = 0;
out:
	free(qv);
	msk_tab_free(t);
	return rc;
}

/* ------------------------------------------------------------------ */
/* gait events */

long msk_imu_heel_strikes(const double *t, const double *w, long n, double min_gap,
                          double *hs, long max)
{
	double wmax = -INFINITY, thr;
	long k, nh = 0, last = -1;
	long *pk;
	long np = 0, p;
	if (!t || !w || n < 3 || !hs) return MSK_EINVAL;
	for (k = 0; k < n; k++) if (isfinite(w[k]) && w[k] > wmax) wmax = w[k];
	if (!(wmax > 0)) return 0;
	thr = 0.5 * wmax;
	pk = malloc(sizeof *pk * (size_t)n);
	if (!pk) return MSK_ENOMEM;
	for (k = 1; k + 1 < n; k++) {
		if (!(w[k] > thr && w[k] >= w[k - 1] && w[k] > w[k + 1])) continue;
		if (last >= 0 && t[k] - t[last] < min_gap) {
			if (w[k] > w[last]) pk[np - 1] = last = k;
			continue;
		}
		pk[np++] = last = k;
	}
	for (p = 0; p < np && nh < max; p++) {
		long end = p + 1 < np ? pk[p + 1] : n - 1;
		for (k = pk[p] + 1; k <= end; k++) {
			if (!(w[k] <= 0 && w[k - 1] > 0)) continue;
			/* linear interpolation of the zero crossing */
			hs[nh++] = t[k - 1] + (t[k] - t[k - 1]) * w[k - 1] / (w[k - 1] - w[k]);
			break;
		}
	}
	free(pk);
	return nh;
}

/* ------------------------------------------------------------------ */
/* synthetic sensors */

int msk_imu_synth(const msk_model *m, int ns, const int *body, const double *pos,
                  const double *mount, double heading, const double *t, const double *q,
                  long n, double *out)
{
	const int S = MSK_IMU_SYNTH_STRIDE;
	double W[9], Rz[9], Rx[9], bE[3], *qq = NULL;
	static const double ex[3] = { 1, 0, 0 }, ez[3] = { 0, 0, 1 };
	msk_pose *P = NULL;
	double *Rw = NULL;     /* world orientation of each sensor at each sample, 9 */
	long k;
	int i, a;
	if (!m || ns < 1 || n < 3) return MSK_EINVAL;
	for (i = 0; i < ns; i++) if (body[i] < 0 || body[i] >= m->nbody) return MSK_EINVAL;
	for (k = 1; k < n; k++) if (!(t[k] > t[k - 1])) return MSK_EINVAL;
	P = malloc(sizeof *P * (size_t)m->nbody);
	qq = malloc(sizeof *qq * (size_t)m->ncoord);
	Rw = malloc(sizeof *Rw * 9 * (size_t)n * (size_t)ns);
	if (!P || !qq || !Rw) { free(P); free(qq); free(Rw); return MSK_ENOMEM; }
	msk_rot_axis(ex, PI / 2, Rx);
	msk_rot_axis(ez, heading, Rz);
	mm(Rz, Rx, W);
	bE[0] = cos(60 * PI / 180); bE[1] = 0; bE[2] = -sin(60 * PI / 180);
	for (k = 0; k < n; k++) {
		memcpy(qq, q + (size_t)k * m->ncoord, sizeof *qq * (size_t)m->ncoord);
		msk_model_couple(m, qq);
		msk_kin_poses(m, qq, P);
		for (i = 0; i < ns; i++) {
			double Rm[9], R[9], pb[3], pw[3], *o = out + ((size_t)k * ns + i) * S;
			const msk_pose *X = &P[body[i]];
			msk_quat_to_R(mount + 4 * i, Rm);
			mm(X->R, Rm, R);
			mm(W, R, Rw + ((size_t)k * ns + i) * 9);
			msk_pose_apply(X, pos + 3 * i, pb);
			mv(W, pb, pw);
			msk_quat_from_R(Rw + ((size_t)k * ns + i) * 9, o);
			memcpy(o + 13, pw, sizeof pw);
		}
	}
	for (k = 0; k < n; k++)
		for (i = 0; i < ns; i++) {
			long k0 = k > 0 ? k - 1 : 0, k1 = k + 1 < n ? k + 1 : n - 1, km = k;
			double E[9], w[3], acc[3], f[3];
			const double *R = Rw + ((size_t)k * ns + i) * 9;
			double *o = out + ((size_t)k * ns + i) * S;
			mtm(Rw + ((size_t)k0 * ns + i) * 9, Rw + ((size_t)k1 * ns + i) * 9, E);
			msk_rot_log(E, w);
			for (a = 0; a < 3; a++) o[4 + a] = w[a] / (t[k1] - t[k0]);
			/* acceleration: second difference on the three nearest samples */
			if (km == 0) km = 1;
			if (km == n - 1) km = n - 2;
			{
				const double *p0 = out + ((size_t)(km - 1) * ns + i) * S + 13;
				const double *p1 = out + ((size_t)km * ns + i) * S + 13;
				const double *p2 = out + ((size_t)(km + 1) * ns + i) * S + 13;
				double h1 = t[km] - t[km - 1], h2 = t[km + 1] - t[km];
				for (a = 0; a < 3; a++)
					acc[a] = 2 * ((p2[a] - p1[a]) / h2 - (p1[a] - p0[a]) / h1) / (h1 + h2);
			}
			acc[2] += MSK_GRAVITY;
			mtv(R, acc, f);
			memcpy(o + 7, f, sizeof f);
			mtv(R, bE, o + 10);
		}
	free(P); free(qq); free(Rw);
	return 0;
}
