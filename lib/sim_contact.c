/* SPDX-License-Identifier: BSD-2-Clause */
/* sim_contact.c -- the loads from outside the body in the step: foot-ground
 * contact (the model's contact spheres against a scene, msk_contact.h) and
 * external joint torques (an exoskeleton's actuators, msk_sim_set_torque).
 *
 * Both enter at step 1 of msk_sim_step (lib/sim.c), beside the muscle
 * forces, as loads of the state at t_n: a sphere's force at its contact
 * point on the ODE body that carries the sphere's body (dBodyAddForceAtPos),
 * from the sphere's pose at q_n and the velocity of that point from ODE's
 * body velocities; a hinge torque through the hinge's torque pair
 * (sjoint.tau, applied with the re-aimed axis), a ball joint's as the torque
 * sum Q_k d_k on the child and its reaction on the parent (the dual basis,
 * as the fast mode's joint torques).
 *
 * A contact in touch (normal force above 1 mN) gets three rows that make
 * the force law linearly implicit, as the passive moments are
 * (sim_passive.c, pas_motor): each row's force is solved with the bodies'
 * next velocities,
 *   normal:   lambda = fn(d_n, v_{n-1/2}) - g (vs_{n+1/2} - vs_{n-1/2}),
 *             g = dfn/dvn / 2 + h dfn/dd / 2   (vs the separation speed;
 *             centred damping, the stiffness acting on the speed change:
 *             stable at any step);
 *   friction: lambda = ft(v_{n-1/2}) - c (vt_{n+1/2} - vt_{n-1/2}) along the
 *             slip and across it (c the law's damping, fully implicit:
 *             below the transition velocity the smooth friction is a
 *             damper mu fn / vt, ~200 N s/m per sphere of a standing foot,
 *             which an explicit step does not hold on a light segment: a
 *             1.2 kg block chattered, and the free model's subtalar joint
 *             diverged within 32 ms); where c is ~0 (the Coulomb range)
 *             the friction is applied as it is.
 * The rows of all contacts on one body enter ODE's step as at most three
 * unbounded rows (distance joints, dJointCreateDBall) and a change of the
 * body's inertia for the step, which carry the same linear system
 * (body_rows below: ODE factors the dense matrix of all its rows, O(m^3),
 * so 3 rows per contact, 36 for two standing feet, made a fast-mode step
 * 1.6 x as dear; unbounded rows, because ODE factors them instead of
 * pivoting them in its LCP: ODE's contact joint, with a bounded normal
 * row, measured 1.3-1.8x the contact cost).  The price of unbounded rows:
 * the normal row can pull during the one step in which a sphere leaves the
 * floor (the law is re-linearised every step).
 * After the step each contact's force is its rows' law at the body's new
 * velocity: what ODE applied (sim_contact_after). */
#include "sim_impl.h"

#include <stdlib.h>
#include <string.h>

#define MAXC 8          /* contacts of one sphere (the floor and boxes) */

/* one contact's rows (body_rows): per row (normal, slip, across) its
 * direction, gain, explicit force and the point's speed along it at t_n */
struct crow {
	int host;               /* ODE body (0: none) */
	int imp;                /* bit r: row r is implicit */
	double rho[3];          /* contact point - the body's centre of mass at t_n */
	double d[3][3], g[3], f[3], vel[3];
};

struct sim_ct {
	int n;                  /* spheres (0 without a scene) */
	double (*x)[3], (*f)[3], *fn;
	dJointGroupID jg;       /* this step's contact rows (DBall joints, angular motors) */
	int nc;                 /* contacts of this step */
	int nrow;               /* ODE rows of this step's contacts */
	int *csph;              /* per contact: sphere */
	double (*cx)[3], (*cfe)[3], *cfn;   /* contact point, force (as applied, after the step), normal force */
	double (*cn)[3];        /* normal */
	struct crow *row;       /* per contact: its rows */
	int nh, *hb, *hidx;     /* bodies that carry spheres: count, ODE body; per sphere its index there */
	double (*hD)[36], (*hW)[6];   /* per such body: D and Wc of body_rows */
	double (*hS)[9];        /* per such body: its rotational damping S (world) */
	int *hmod;              /* per such body: ODE holds its step inertia */
	int *hon;               /* per such body: any implicit row this step */
	char *side;             /* per sphere: 'r', 'l' or 0 */
	double *tau;            /* applied external torques [ncoord] */
	int *tj, *tk;           /* per coordinate: joint and axis (-1: cannot take a torque) */
};


static struct sim_ct *ct(const msk_sim *s) { return s->ct; }

int sim_contact_setup(msk_sim *s, msk_err *err)
{
	const msk_model *m = s->m;
	struct sim_ct *c = calloc(1, sizeof *c);
	int i, jj, k;
	if (!c) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	s->ct = c;
	c->tau = calloc((size_t)m->ncoord + 1, sizeof *c->tau);
	c->tj = malloc(sizeof(int) * ((size_t)m->ncoord + 1));
	c->tk = malloc(sizeof(int) * ((size_t)m->ncoord + 1));
	if (!c->tau || !c->tj || !c->tk) return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	for (i = 0; i < m->ncoord; i++) c->tj[i] = c->tk[i] = -1;
	for (jj = 0; jj < m->njoint; jj++) {
		const sjoint *J = &s->j[jj];
		int na = J->kind == J_HINGE ? 1 : J->kind == J_BALL ? 3 : 0;
		for (k = 0; k < na; k++) {
			int q = J->c[k];
			if (q < 0 || !s->cfree[q] || m->coord[q].type != MSK_COORD_ROT) continue;
			c->tj[q] = jj; c->tk[q] = k;
		}
	}
	if (!s->o.scene || !m->nsphere) return 0;
	c->n = m->nsphere;
	c->x = calloc((size_t)c->n, sizeof *c->x);
	c->f = calloc((size_t)c->n, sizeof *c->f);
	c->fn = calloc((size_t)c->n, sizeof *c->fn);
	c->side = calloc((size_t)c->n, 1);
	c->csph = calloc((size_t)c->n * MAXC, sizeof *c->csph);
	c->cx = calloc((size_t)c->n * MAXC, sizeof *c->cx);
	c->cfe = calloc((size_t)c->n * MAXC, sizeof *c->cfe);
	c->cn = calloc((size_t)c->n * MAXC, sizeof *c->cn);
	c->cfn = calloc((size_t)c->n * MAXC, sizeof *c->cfn);
	c->row = calloc((size_t)c->n * MAXC, sizeof *c->row);
	c->hb = calloc((size_t)c->n, sizeof *c->hb);
	c->hidx = calloc((size_t)c->n, sizeof *c->hidx);
	c->hD = calloc((size_t)c->n, sizeof *c->hD);
	c->hW = calloc((size_t)c->n, sizeof *c->hW);
	c->hon = calloc((size_t)c->n, sizeof *c->hon);
	c->hS = calloc((size_t)c->n, sizeof *c->hS);
	c->hmod = calloc((size_t)c->n, sizeof *c->hmod);
	if (!c->x || !c->f || !c->fn || !c->side || !c->csph || !c->cx || !c->cfe || !c->cn || !c->cfn || !c->row ||
	    !c->hb || !c->hidx || !c->hD || !c->hW || !c->hon || !c->hS || !c->hmod ||
	    !(c->jg = dJointGroupCreate(0)))
		return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	for (i = 0; i < c->n; i++) {
		const msk_csphere *sp = &m->sphere[i];
		const char *bn = m->body[sp->body].name;
		size_t L = strlen(bn);
		double x[3];
		msk_contact_pt cp[MAXC];
		int nc, k2;
		c->hidx[i] = -1;
		if (s->b[sp->body].host) {
			int hb = s->b[sp->body].host, h;
			for (h = 0; h < c->nh && c->hb[h] != hb; h++) ;
			if (h == c->nh) c->hb[c->nh++] = hb;
			c->hidx[i] = h;
		}
		if (L > 2 && bn[L - 2] == '_' && (bn[L - 1] == 'r' || bn[L - 1] == 'l')) c->side[i] = bn[L - 1];
		if (s->b[sp->body].kind == B_DRIVEN)
			return msk_err_set(err, MSK_EUNSUP, "", 0, 0, "contact sphere %s: body %s is driven by another coordinate (not supported)", sp->name, bn);
		msk_pose_apply(&s->P[sp->body], sp->loc, x);
		nc = msk_scene_sphere(s->o.scene, x, sp->r, cp, MAXC);
		for (k2 = 0; k2 < nc; k2++)
			if (cp[k2].d > MSK_SIM_START_DEPTH * sp->r) {
				if (cp[k2].obj < 0)
					return msk_err_set(err, MSK_ERANGE, s->o.scene->file, 0, 0,
					                   "contact sphere %s (%s) starts %.4g mm below the floor: raise the model (pelvis_ty) or lower the floor",
					                   sp->name, bn, 1e3 * cp[k2].d);
				return msk_err_set(err, MSK_ERANGE, s->o.scene->file, s->o.scene->box[cp[k2].obj].line, 0,
				                   "contact sphere %s (%s) starts %.4g mm inside box %d", sp->name, bn, 1e3 * cp[k2].d, cp[k2].obj + 1);
			}
		for (k2 = 0; k2 < 3; k2++) c->x[i][k2] = x[k2] - sp->r * s->o.scene->n[k2];
	}
	return 0;
}

void sim_contact_free(msk_sim *s)
{
	struct sim_ct *c = ct(s);
	if (!c) return;
	if (c->jg) dJointGroupDestroy(c->jg);
	free(c->x); free(c->f); free(c->fn); free(c->side);
	free(c->csph); free(c->cx); free(c->cfe); free(c->cn); free(c->cfn); free(c->row);
	free(c->hb); free(c->hidx); free(c->hD); free(c->hW); free(c->hon); free(c->hS); free(c->hmod);
	free(c->tau); free(c->tj); free(c->tk);
	free(c);
	s->ct = NULL;
}

/* ---- the contact rows of one body ----
 * Every implicit row r of the contacts on one ODE body is a force lambda_r
 * along the unit direction d_r at the contact point x_r,
 *   lambda_r = f_r + g_r (a_r . V_n - a_r . V_{n+1}),  a_r = (d_r, rho_r x d_r),
 * V = (v, w) the body's twist (the velocity of its centre of mass p and its
 * angular velocity), rho_r = x_r - p.  Their sum is the body wrench
 *   W = Wc + D (V_n - V_{n+1}),  Wc = sum f_r a_r,  D = sum g_r a_r a_r^T,
 * and that is all the step sees of them: D is 6 x 6, so a few rows whose
 * gains and Jacobians factor D carry exactly the same linear system as
 * the 3 rows per contact.  With D = [A B; B^T C] in 3 x 3 blocks (force /
 * linear velocity first):
 *   D = T diag(A, S) T^T,  T = [I 0; N I],  N = B^T A^+,  S = C - N B
 * (B's columns lie in A's range, so A A^+ B = B).  diag(0, S) is a
 * rotational damping about the centre of mass: it is added to the body's
 * inertia for the step, h S (sim_contact_mass), no row at all.  The rest
 * is the rows (u_k, N u_k) for any u_k with sum u_k u_k^T = A; ODE's
 * one-body rows are lines (a distance joint's (d, r x d): linear and
 * angular part orthogonal), so the u_k are chosen with u_k . N u_k = 0:
 * u_k = Z o_k, A = Z Z^T, o_k an orthonormal basis with a zero diagonal of
 * K = sym(Z^T N Z).  Such a basis exists because trace K = trace B =
 * sum g_r d_r . (rho_r x d_r) = 0 (every contact row is a line), and is
 * built in sym_zero_diag.  So a body in contact costs ODE at most 3 rows
 * (two standing feet 12, not 36).  The explicit parts: Wc = sum_k l_k w_k
 * over the rows' Jacobians l_k plus a plain wrench for the rest.
 * Tested: the spheres' forces against the block's momentum change
 * (test_contact); the cost in bench/README.md. */

/* eigenpairs of the symmetric 3 x 3 matrix A (row-major, destroyed):
 * cyclic Jacobi; w the eigenvalues, V's columns the unit eigenvectors */
static void sym3_eig(double A[9], double w[3], double V[9])
{
	int sweep, p, q, k;
	for (k = 0; k < 9; k++) V[k] = k % 4 == 0;
	for (sweep = 0; sweep < 30; sweep++) {
		double off = fabs(A[1]) + fabs(A[2]) + fabs(A[5]), scale = fabs(A[0]) + fabs(A[4]) + fabs(A[8]);
		if (!(off > 1e-15 * scale)) break;
		for (p = 0; p < 2; p++)
			for (q = p + 1; q < 3; q++) {
				double apq = A[3 * p + q], th, t, cs, sn;
				if (apq == 0) continue;
				th = (A[3 * q + q] - A[3 * p + p]) / (2 * apq);
				t = (th >= 0 ? 1 : -1) / (fabs(th) + sqrt(th * th + 1));
				cs = 1 / sqrt(t * t + 1); sn = t * cs;
				for (k = 0; k < 3; k++) {   /* A <- A G (columns p, q) */
					double akp = A[3 * k + p], akq = A[3 * k + q];
					A[3 * k + p] = cs * akp - sn * akq; A[3 * k + q] = sn * akp + cs * akq;
				}
				for (k = 0; k < 3; k++) {   /* A <- G^T A (rows p, q) */
					double apk = A[3 * p + k], aqk = A[3 * q + k];
					A[3 * p + k] = cs * apk - sn * aqk; A[3 * q + k] = sn * apk + cs * aqk;
				}
				for (k = 0; k < 3; k++) {
					double vkp = V[3 * k + p], vkq = V[3 * k + q];
					V[3 * k + p] = cs * vkp - sn * vkq; V[3 * k + q] = sn * vkp + cs * vkq;
				}
			}
	}
	for (k = 0; k < 3; k++) w[k] = A[4 * k];
}

/* An orthonormal basis O (columns, n x n, n <= 3, row-major 3 x 3) in
 * which the symmetric, trace-free n x n matrix K (in a 3 x 3 array) has a
 * zero diagonal.  n = 2: K = [a b; b -a], a rotation by t with
 * a cos 2t + b sin 2t = 0.  n = 3: K's eigenvalues k_i >= k_m >= k_j
 * (k_i >= 0 >= k_j); x = cos f e_i + sin f e_j with k_i cos^2 f + k_j
 * sin^2 f = 0, then y = -sin f e_i + cos f e_j and z = e_m span the rest,
 * where K = diag(-k_m, k_m), and (y + z, z - y) / sqrt 2 have zero diagonal. */
static void sym_zero_diag(const double K[9], int n, double O[9])
{
	int k;
	for (k = 0; k < 9; k++) O[k] = k % 4 == 0;
	if (n == 2) {
		double t = 0.5 * atan2(K[0], -K[1]), cs = cos(t), sn = sin(t);
		O[0] = cs; O[3] = sn; O[1] = -sn; O[4] = cs;
	} else if (n == 3) {
		double A[9], w[3], V[9], cf, sf;
		int i = 0, j = 0, mm;
		memcpy(A, K, sizeof A);
		sym3_eig(A, w, V);
		for (k = 1; k < 3; k++) { if (w[k] > w[i]) i = k; if (w[k] < w[j]) j = k; }
		if (i == j || !(w[i] - w[j] > 0)) return;
		mm = 3 - i - j;
		cf = sqrt(-w[j] / (w[i] - w[j])); sf = sqrt(w[i] / (w[i] - w[j]));
		if (!(cf <= 1)) cf = 1;
		if (!(sf <= 1)) sf = 1;
		for (k = 0; k < 3; k++) {
			double x = cf * V[3 * k + i] + sf * V[3 * k + j], y = -sf * V[3 * k + i] + cf * V[3 * k + j], z = V[3 * k + mm];
			O[3 * k] = x; O[3 * k + 1] = (y + z) * M_SQRT1_2; O[3 * k + 2] = (z - y) * M_SQRT1_2;
		}
	}
}

/* forward substitution with the n x n lower-triangular Lk (3 x 3 array) */
static void lsolve(const double Lk[9], int n, const double *x, double *y)
{
	int i, k;
	for (i = 0; i < n; i++) {
		double v = x[i];
		for (k = 0; k < i; k++) v -= Lk[3 * i + k] * y[k];
		y[i] = v / Lk[4 * i];
	}
}

/* the rows of the h-th body that carries spheres, from its D and Wc; see
 * above.  A = Z Z^T by a semidefinite Cholesky factor Z (3 x na, the
 * pivots below 1e-12 of A's largest diagonal dropped), G = Z^+ B (na x 3),
 * so N Z = G^T, K = sym(G Z), S = C - G^T G, N F = G^T Z^+ F. */
static void body_rows(msk_sim *s, int h)
{
	struct sim_ct *c = ct(s);
	const double *D = c->hD[h], *Wc = c->hW[h];
	dBodyID id = s->b[c->hb[h]].id;
	const dReal *pc = dBodyGetPosition(id), *v0 = dBodyGetLinearVel(id), *w0 = dBodyGetAngularVel(id);
	double A[9], B[9], Lc[9] = { 0 }, Lk[9] = { 0 }, Z[9] = { 0 }, G[9], K[9], O[9], *S = c->hS[h];
	double F[3], Fr[3], Tr[3], y[3], amax = 0;
	int i, j, k, na = 0, kept[3];
	for (i = 0; i < 3; i++) {
		for (j = 0; j < 3; j++) { A[3 * i + j] = D[6 * i + j]; B[3 * i + j] = D[6 * i + 3 + j]; S[3 * i + j] = D[6 * (3 + i) + 3 + j]; }
		F[i] = Fr[i] = Wc[i]; Tr[i] = Wc[3 + i];
		if (A[4 * i] > amax) amax = A[4 * i];
	}
	/* Z: the kept columns of the semidefinite Cholesky factor */
	for (j = 0; j < 3; j++) {
		double d = A[4 * j];
		for (k = 0; k < j; k++) d -= Lc[3 * j + k] * Lc[3 * j + k];
		if (!(d > 1e-12 * amax)) continue;
		Lc[4 * j] = sqrt(d);
		for (i = j + 1; i < 3; i++) {
			double v = A[3 * i + j];
			for (k = 0; k < j; k++) v -= Lc[3 * i + k] * Lc[3 * j + k];
			Lc[3 * i + j] = v / Lc[4 * j];
		}
		kept[na++] = j;
	}
	for (i = 0; i < 3; i++)
		for (k = 0; k < na; k++) Z[3 * i + k] = Lc[3 * i + kept[k]];
	for (i = 0; i < na; i++)
		for (k = 0; k < na; k++) Lk[3 * i + k] = Z[3 * kept[i] + k];
	/* G = Z^+ B, y = Z^+ F */
	for (j = 0; j < 3; j++) {
		double b[3], g[3];
		for (i = 0; i < na; i++) b[i] = B[3 * kept[i] + j];
		lsolve(Lk, na, b, g);
		for (i = 0; i < na; i++) G[3 * i + j] = g[i];
	}
	{
		double b[3];
		for (i = 0; i < na; i++) b[i] = F[kept[i]];
		lsolve(Lk, na, b, y);
	}
	/* K = sym(G Z) */
	for (i = 0; i < na; i++)
		for (j = 0; j < na; j++) {
			double a = 0, bb = 0;
			for (k = 0; k < 3; k++) { a += G[3 * i + k] * Z[3 * k + j]; bb += G[3 * j + k] * Z[3 * k + i]; }
			K[3 * i + j] = 0.5 * (a + bb);
		}
	sym_zero_diag(K, na, O);
	/* the line rows (u_k, N u_k), gain 1, explicit part w_k = o_k . y */
	for (k = 0; k < na; k++) {
		double u[3], nu[3], d[3], mo[3], r[3], x[3], w = 0, sl, vel, cv, lev;
		dJointID jd;
		for (i = 0; i < 3; i++) {
			u[i] = nu[i] = 0;
			for (j = 0; j < na; j++) { u[i] += Z[3 * i + j] * O[3 * j + k]; nu[i] += G[3 * j + i] * O[3 * j + k]; }
		}
		for (j = 0; j < na; j++) w += O[3 * j + k] * y[j];
		sl = msk_v3_norm(u);
		if (!(sl > 0)) continue;
		for (i = 0; i < 3; i++) { d[i] = u[i] / sl; mo[i] = nu[i] / sl; }
		/* the line's point: r x d = mo (mo . d = 0 to rounding) */
		msk_v3_cross(d, mo, r);
		for (i = 0; i < 3; i++) x[i] = pc[i] + r[i];
		{
			double wv[3] = { w0[0], w0[1], w0[2] };
			msk_v3_cross(wv, r, mo);
		}
		vel = d[0] * v0[0] + d[1] * v0[1] + d[2] * v0[2] + msk_v3_dot(d, mo);
		/* the unit row's force sl lambda_k = sl w + sl^2 (J V_n - J V_{n+1}):
		 * a distance joint to a point lev behind the line, target
		 * distance lev + h cv (ERP 1), CFM 1 / sl^2 */
		cv = vel + w / sl;
		lev = 1 + 2 * s->h * fabs(cv);
		jd = dJointCreateDBall(s->w, c->jg);
		dJointAttach(jd, id, 0);
		dJointSetDBallAnchor1(jd, x[0], x[1], x[2]);
		dJointSetDBallAnchor2(jd, x[0] - lev * d[0], x[1] - lev * d[1], x[2] - lev * d[2]);
		dJointSetDBallDistance(jd, lev + s->h * cv);
		dJointSetDBallParam(jd, dParamERP, 1);
		dJointSetDBallParam(jd, dParamCFM, 1 / (sl * sl));
		for (i = 0; i < 3; i++) { Fr[i] -= w * u[i]; Tr[i] -= w * nu[i]; }
		c->nrow++;
	}
	/* S = C - G^T G: the rotational damping about the centre of mass,
	 * carried by the body's inertia in the step (sim_contact_mass) */
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++) for (k = 0; k < na; k++) S[3 * i + j] -= G[3 * k + i] * G[3 * k + j];
	for (i = 0; i < 3; i++)
		for (j = i + 1; j < 3; j++) S[3 * i + j] = S[3 * j + i] = 0.5 * (S[3 * i + j] + S[3 * j + i]);
	/* the rest of Wc (its rotational part, and rounding) as a plain wrench */
	dBodyAddForce(id, Fr[0], Fr[1], Fr[2]);
	dBodyAddTorque(id, Tr[0], Tr[1], Tr[2]);
}

/* just before dWorldStep: the bodies with contact rows get the inertia
 * I + h R^T S R (body frame), which makes the rotational damping S
 * implicit in ODE's own solve: (M + h diag(0, S)) (V_{n+1} - V_n) is what
 * the step solves for; ODE uses the inertia nowhere else in the step (its
 * gyroscopic term is off; sim_gyro and msk_sim_energy use the real one,
 * sbody.dm).  It stays in ODE's body until the body's next step without
 * contact rows puts the real one back. */
void sim_contact_mass(msk_sim *s)
{
	struct sim_ct *c = ct(s);
	int h, i, j, k, l;
	if (!c) return;
	for (h = 0; h < c->nh; h++) {
		dBodyID id;
		const dReal *R;
		dMass dm;
		id = s->b[c->hb[h]].id;
		if (!c->hon[h]) {
			if (c->hmod[h]) dBodySetMass(id, &s->b[c->hb[h]].dm);
			c->hmod[h] = 0;
			continue;
		}
		R = dBodyGetRotation(id);
		dm = s->b[c->hb[h]].dm;
		for (i = 0; i < 3; i++)
			for (j = 0; j < 3; j++) {
				double v = 0;
				for (k = 0; k < 3; k++) for (l = 0; l < 3; l++) v += R[4 * k + i] * c->hS[h][3 * k + l] * R[4 * l + j];
				dm.I[4 * i + j] += s->h * v;
			}
		dBodySetMass(id, &dm);
		c->hmod[h] = 1;
	}
}

/* step 1: contact forces and external torques of the state at t_n */
void sim_contact_forces(msk_sim *s)
{
	const msk_model *m = s->m;
	struct sim_ct *c = ct(s);
	int i, k, q, h;
	if (!c) return;
	if (c->jg) dJointGroupEmpty(c->jg);
	c->nc = 0;
	c->nrow = 0;
	for (h = 0; h < c->nh; h++) { memset(c->hD[h], 0, sizeof c->hD[h]); memset(c->hW[h], 0, sizeof c->hW[h]); c->hon[h] = 0; }
	for (i = 0; i < c->n; i++) {
		const msk_csphere *sp = &m->sphere[i];
		int host = s->b[sp->body].host, nc, j;
		double x[3];
		msk_contact_pt cp[MAXC];
		msk_pose_apply(&s->P[sp->body], sp->loc, x);
		nc = msk_scene_sphere(s->o.scene, x, sp->r, cp, MAXC);
		for (j = 0; j < nc; j++) {
			double v[3] = { 0, 0, 0 }, t2[3], g;
			msk_contact_lin L;
			int ci = c->nc++, r2, k2, hh = c->hidx[i];
			struct crow *cr = &c->row[ci];
			if (host) {
				dVector3 pv;
				dBodyGetPointVel(s->b[host].id, cp[j].x[0], cp[j].x[1], cp[j].x[2], pv);
				v[0] = pv[0]; v[1] = pv[1]; v[2] = pv[2];
			}
			msk_contact_force_lin(&sp->par, sp->r, cp[j].d, cp[j].n, v, &L);
			c->csph[ci] = i;
			memcpy(c->cx[ci], cp[j].x, sizeof c->cx[ci]);
			memcpy(c->cn[ci], cp[j].n, sizeof c->cn[ci]);
			c->cfn[ci] = L.fn;
			for (k = 0; k < 3; k++) c->cfe[ci][k] = L.fn * cp[j].n[k] + L.ft[k];
			cr->imp = 0;
			if (!host) continue;
			if (!(L.fn > 1e-3) || !c->jg) {
				/* the smooth law's tail above the surface: an explicit force */
				dBodyAddForceAtPos(s->b[host].id, c->cfe[ci][0], c->cfe[ci][1], c->cfe[ci][2], cp[j].x[0], cp[j].x[1], cp[j].x[2]);
				continue;
			}
			/* three rows along the normal, the slip and across it:
			 *   normal:   centred damping, the stiffness on the speed change;
			 *   friction: the law's damping, fully implicit;
			 * a row without damping to make implicit (the Coulomb
			 * range) applies its force as it is */
			msk_v3_cross(cp[j].n, L.t1, t2);
			{
				const dReal *pc = dBodyGetPosition(s->b[host].id);
				for (k2 = 0; k2 < 3; k2++) {
					cr->d[0][k2] = cp[j].n[k2]; cr->d[1][k2] = L.t1[k2]; cr->d[2][k2] = t2[k2];
					cr->rho[k2] = cp[j].x[k2] - pc[k2];
				}
			}
			g = 0.5 * L.dfn_dvn + 0.5 * s->h * L.dfn_dd;
			cr->g[0] = g; cr->g[1] = L.c1; cr->g[2] = L.c2;
			cr->f[0] = L.fn; cr->f[1] = msk_v3_dot(L.ft, L.t1); cr->f[2] = 0;
			cr->host = host;
			for (r2 = 0; r2 < 3; r2++) {
				double a[6], *D = c->hD[hh], *W = c->hW[hh];
				cr->vel[r2] = msk_v3_dot(v, cr->d[r2]);
				if (!(cr->g[r2] >= 1e-3)) {
					const double *dd = cr->d[r2];
					double fr = cr->f[r2];
					dBodyAddForceAtPos(s->b[host].id, fr * dd[0], fr * dd[1], fr * dd[2], cp[j].x[0], cp[j].x[1], cp[j].x[2]);
					continue;
				}
				cr->imp |= 1 << r2;
				memcpy(a, cr->d[r2], 3 * sizeof *a);
				msk_v3_cross(cr->rho, cr->d[r2], a + 3);
				for (k = 0; k < 6; k++) {
					for (k2 = 0; k2 < 6; k2++) D[6 * k + k2] += cr->g[r2] * a[k] * a[k2];
					W[k] += cr->f[r2] * a[k];
				}
				c->hon[hh] = 1;
			}
		}
	}
	for (h = 0; h < c->nh; h++) if (c->hon[h]) body_rows(s, h);
	for (q = 0; q < m->ncoord; q++) {
		double T = c->tau[q];
		int jj = c->tj[q];
		sjoint *J;
		if (T == 0 || jj < 0) continue;
		J = &s->j[jj];
		if (J->kind == J_HINGE) J->tau += T;
		else {
			const msk_joint *jt = &m->joint[jj];
			int hc = s->b[jt->child].host, hp = s->b[jt->parent].host;
			double t[3];
			for (k = 0; k < 3; k++) t[k] = T * J->dual[c->tk[q]][k];
			if (hc) dBodyAddTorque(s->b[hc].id, t[0], t[1], t[2]);
			if (hp) dBodyAddTorque(s->b[hp].id, -t[0], -t[1], -t[2]);
		}
	}
}

/* after dWorldStep: each contact's force as ODE applied it, from its rows
 * and its body's V_{n+1} (the rows' law, body_rows) */
void sim_contact_after(msk_sim *s)
{
	struct sim_ct *c = ct(s);
	int ci, r, k;
	if (!c) return;
	for (ci = 0; ci < c->nc; ci++) {
		const struct crow *cr = &c->row[ci];
		const dReal *lv, *av;
		double vv[3];
		if (!cr->imp) continue;
		lv = dBodyGetLinearVel(s->b[cr->host].id);
		av = dBodyGetAngularVel(s->b[cr->host].id);
		{
			double wr[3], w[3] = { av[0], av[1], av[2] };
			msk_v3_cross(w, cr->rho, wr);
			for (k = 0; k < 3; k++) vv[k] = lv[k] + wr[k];
		}
		for (k = 0; k < 3; k++) c->cfe[ci][k] = 0;
		for (r = 0; r < 3; r++) {
			double lam = cr->f[r];
			if (cr->imp & (1 << r)) lam += cr->g[r] * (cr->vel[r] - msk_v3_dot(cr->d[r], vv));
			for (k = 0; k < 3; k++) c->cfe[ci][k] += lam * cr->d[r][k];
		}
	}
}

int msk_sim_nsphere(const msk_sim *s) { return ct(s) ? ct(s)->n : 0; }

/* the forces of the last step per sphere: the joints' feedback (what ODE
 * applied) or the explicit force; the point weighted by the normal force */
static void gather(const msk_sim *s)
{
	struct sim_ct *c = s->ct;
	int i, k, ci;
	double *w = c->fn;
	for (i = 0; i < c->n; i++) {
		const msk_csphere *sp = &s->m->sphere[i];
		double x[3];
		msk_pose_apply(&s->P[sp->body], sp->loc, x);
		for (k = 0; k < 3; k++) { c->f[i][k] = 0; c->x[i][k] = x[k] - sp->r * s->o.scene->n[k]; }
		w[i] = 0;
	}
	for (ci = 0; ci < c->nc; ci++) {
		int sp = c->csph[ci];
		const double *f = c->cfe[ci];
		double fn = msk_v3_dot(f, c->cn[ci]);
		for (k = 0; k < 3; k++) c->f[sp][k] += f[k];
		w[sp] += fabs(fn);
	}
	for (i = 0; i < c->n; i++) {
		double xs[3] = { 0, 0, 0 }, ws = 0;
		for (ci = 0; ci < c->nc; ci++) {
			const double *f;
			double fn;
			if (c->csph[ci] != i) continue;
			f = c->cfe[ci];
			fn = fabs(msk_v3_dot(f, c->cn[ci]));
			for (k = 0; k < 3; k++) xs[k] += fn * c->cx[ci][k];
			ws += fn;
		}
		if (ws > 0) for (k = 0; k < 3; k++) c->x[i][k] = xs[k] / ws;
		/* the normal component over the sphere's contacts */
		{
			double fnt = 0;
			for (ci = 0; ci < c->nc; ci++)
				if (c->csph[ci] == i) {
					const double *f = c->cfe[ci];
					fnt += msk_v3_dot(f, c->cn[ci]);
				}
			w[i] = fnt;
		}
	}
}

void msk_sim_sphere(const msk_sim *s, int i, double x[3], double f[3], double *fn)
{
	const struct sim_ct *c = ct(s);
	if (!c || i < 0 || i >= c->n) {
		memset(x, 0, 3 * sizeof *x); memset(f, 0, 3 * sizeof *f); *fn = 0;
		return;
	}
	gather(s);
	memcpy(x, c->x[i], 3 * sizeof *x);
	memcpy(f, c->f[i], 3 * sizeof *f);
	*fn = c->fn[i];
}

int msk_sim_grf(const msk_sim *s, char side, double F[3], double P[3], double *T)
{
	const struct sim_ct *c = ct(s);
	double (*x)[3], (*f)[3];
	int i, n = 0;
	F[0] = F[1] = F[2] = P[0] = P[1] = P[2] = 0;
	*T = 0;
	if (!c || !c->n) return 0;
	gather(s);
	x = malloc(sizeof *x * (size_t)c->n);
	f = malloc(sizeof *f * (size_t)c->n);
	if (x && f) {
		for (i = 0; i < c->n; i++)
			if (c->side[i] == side) { memcpy(x[n], c->x[i], sizeof x[n]); memcpy(f[n], c->f[i], sizeof f[n]); n++; }
		if (n) msk_contact_cop(s->o.scene, n, (const double (*)[3])x, (const double (*)[3])f, 1.0, F, P, T);
	}
	free(x); free(f);
	return n;
}

/* ---- external torques ---- */
double msk_sim_act_limit(double tau, double w, double tmax, double wmax, double pmax)
{
	double lim = tmax > 0 ? tmax : HUGE_VAL;
	if (!isfinite(tau)) return 0;
	if (wmax > 0 && tau * w > 0) {
		double r = 1 - fabs(w) / wmax;
		if (r < 0) r = 0;
		lim = tmax > 0 ? tmax * r : (r > 0 ? HUGE_VAL : 0);
	}
	if (pmax > 0 && fabs(w) > 0 && pmax / fabs(w) < lim) lim = pmax / fabs(w);
	return tau > lim ? lim : tau < -lim ? -lim : tau;
}

int msk_sim_torque_ok(const msk_sim *s, int c)
{
	return ct(s) && c >= 0 && c < s->m->ncoord && ct(s)->tj[c] >= 0;
}

int msk_sim_set_torque(msk_sim *s, const double *tau, msk_err *err)
{
	struct sim_ct *c = ct(s);
	const msk_model *m = s->m;
	int q;
	if (!c) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "no simulation");
	for (q = 0; q < m->ncoord; q++) {
		double T = tau ? tau[q] : 0;
		if (T == 0) { c->tau[q] = 0; continue; }
		if (!isfinite(T)) return msk_err_set(err, MSK_EINVAL, "", 0, 0, "torque on %s is not finite", m->coord[q].name);
		if (c->tj[q] < 0)
			return msk_err_set(err, MSK_EINVAL, "", 0, 0, "coordinate %s cannot take a joint torque (%s)", m->coord[q].name,
			                   m->coord[q].indep >= 0 ? "it follows another coordinate" :
			                   m->coord[q].type != MSK_COORD_ROT ? "a translation" :
			                   !s->cfree[q] ? "locked or welded" : "the free root");
		c->tau[q] = msk_sim_act_limit(T, s->qd[q], s->o.act_torque, s->o.act_speed, s->o.act_power);
	}
	return 0;
}

const double *msk_sim_torque(const msk_sim *s) { return ct(s) ? ct(s)->tau : NULL; }

const double *msk_sim_floor_normal(const msk_sim *s)
{
	static const double up[3] = { 0, 1, 0 };
	return s->o.scene ? s->o.scene->n : up;
}

/* ---- the state (lib/sim_state.c): what the last step left that the
 * outputs read (msk_sim_sphere, msk_sim_grf, msk_sim_torque): the applied
 * torques and this step's contacts with their rows' feedback.  The next
 * step reads none of it (sim_contact_forces starts from the bodies), so
 * this is what makes the outputs of a restored state the saved ones. ---- */
void sim_contact_state(msk_sim *s, void (*blk)(void *io, void *x, size_t n), void *io)
{
	struct sim_ct *c = ct(s);
	size_t mc;
	if (!c) return;
	blk(io, c->tau, sizeof *c->tau * (size_t)s->m->ncoord);
	if (!c->n) return;
	mc = (size_t)c->n * MAXC;
	blk(io, &c->nc, sizeof c->nc);
	blk(io, c->csph, sizeof *c->csph * mc);
	blk(io, c->cx, sizeof *c->cx * mc);
	blk(io, c->cfe, sizeof *c->cfe * mc);
	blk(io, c->cn, sizeof *c->cn * mc);
	blk(io, c->cfn, sizeof *c->cfn * mc);
}
