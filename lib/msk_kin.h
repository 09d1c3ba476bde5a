/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_kin.h -- kinematics and muscle paths (included by msk.h only). */
#ifndef MSK_KIN_H
#define MSK_KIN_H

/* A rigid transform: x_out = R x_in + p, R row-major 3x3. */
typedef struct msk_pose { double R[9]; double p[3]; } msk_pose;

/* Small dense 3x3 algebra, row-major; outputs may alias inputs. */
void msk_m3_mul(const double A[9], const double B[9], double C[9]);   /* C = A B */
void msk_m3_tmul(const double A[9], const double B[9], double C[9]);  /* C = A' B */
void msk_m3_vec(const double A[9], const double x[3], double y[3]);   /* y = A x */
void msk_m3_tvec(const double A[9], const double x[3], double y[3]);  /* y = A' x */
void msk_v3_cross(const double a[3], const double b[3], double c[3]); /* c = a x b */

/* R = Rx(a[0]) Ry(a[1]) Rz(a[2]) (OpenSim's xyz body-fixed angles). */
void msk_rot_xyz(const double a[3], double R[9]);
/* Rotation by angle t about unit axis u (Rodrigues). */
void msk_rot_axis(const double u[3], double t, double R[9]);
void msk_pose_identity(msk_pose *X);
void msk_pose_mul(const msk_pose *A, const msk_pose *B, msk_pose *AB);   /* AB = A*B */
void msk_pose_inv(const msk_pose *A, msk_pose *Ai);
void msk_pose_apply(const msk_pose *X, const double x[3], double y[3]);  /* y = R x + p */
void msk_pose_applyT(const msk_pose *X, const double y[3], double x[3]); /* x = R'(y - p) */

/* Transform of joint j's child frame in its parent body frame at q
 * (all coordinates, coupled ones already set: see msk_model_couple):
 * X_PC = X_PF * X_FM(q) * inv(X_CM).  X_FM: rotations r1 r2 r3 about their
 * axes as a body-fixed sequence, then translations along t1 t2 t3 expressed
 * in the parent-side joint frame F (OpenSim CustomJoint / Simbody
 * FunctionBased mobilizer). */
void msk_kin_joint(const msk_model *m, int j, const double *q, msk_pose *X_PC);
/* The same pose and its rate with respect to coordinate c (coordinates
 * coupled to c follow it, msk_model_couple; q must be coupled): w the
 * angular velocity of the child frame relative to the parent, v = dp/dq_c,
 * both in the parent frame, per unit rate of q_c (analytic). */
void msk_kin_joint_rate(const msk_model *m, int j, const double *q, int c, msk_pose *X_PC, double w[3], double v[3]);
/* Poses of every body in ground at q: pose[m->nbody].  q must have its
 * coupled coordinates set. */
void msk_kin_poses(const msk_model *m, const double *q, msk_pose *pose);
/* The same when q differs from the state of the poses base[] only in
 * coordinate c (and the coordinates that follow it): the bodies c does not
 * move are copied from base, the others computed; the result is identical
 * to msk_kin_poses(m, q, pose).  pose and base must not overlap. */
void msk_kin_poses_c(const msk_model *m, const double *q, int c, const msk_pose *base, msk_pose *pose);

/* ---- muscle and ligament paths ---- */
/* Maximum points of a resolved path (points + wrap tangent/arc points). */
#define MSK_PATH_MAX 96

typedef struct msk_path {
	int n;                      /* resolved points */
	double x[MSK_PATH_MAX][3];  /* in ground */
	int body[MSK_PATH_MAX];     /* body each point moves with */
	int wrap[MSK_PATH_MAX];     /* wrap index for a wrap point, -1 for a path point */
	double length;              /* m */
	int nwrapped;               /* wrap objects in contact */
} msk_path;

/* Path of element (kind 0 muscle, 1 ligament) i at q with the body poses
 * from msk_kin_poses.  0 or MSK_E*. */
int msk_path_eval(const msk_model *m, int kind, int i, const double *q,
                  const msk_pose *pose, msk_path *out);
/* MTU length only (convenience; computes the poses itself). */
double msk_path_length(const msk_model *m, int kind, int i, const double *q);
/* Moment arm of element i about coordinate c at q [m per rad, or
 * dimensionless for translations]: the generalised force of a unit tension
 * applied at the resolved path points (OpenSim's definition, what forward
 * dynamics applies), i.e. -dL/dq_c of the path resolved at q with its wrap
 * tangent points held on their bodies.  It equals -dL/dq wherever the wrapped
 * path is length-stationary (straight segments, sphere and cylinder
 * geodesics); over OpenSim's ellipsoid construction (not a shortest path) the
 * two differ by up to ~1 mm.  Fourth-order central difference, step h = 1e-3
 * rad (truncation ~ h^4 L^(5)/30, far below 1e-6 m).  Coupled coordinates
 * follow c when they depend on it. */
double msk_path_moment_arm(const msk_model *m, int kind, int i, int c, const double *q);
/* The path at (q, pose) and its moment arm (as msk_path_moment_arm) from
 * precomputed poses at the four shifted states q_c + (-2, -1, 1, 2) h
 * (qd[k], posed[k]), so that many muscles share one set of poses. */
int msk_path_eval_ma(const msk_model *m, int kind, int i, const double *q,
                     const msk_pose *pose, const double *const qd[4],
                     const msk_pose *const posed[4], double h,
                     msk_path *out, double *r);
/* Does element i's path cross coordinate c (its length depends on it)? */
int msk_path_crosses(const msk_model *m, int kind, int i, int c);

#endif
