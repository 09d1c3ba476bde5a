/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_iso.h -- maximum isometric joint moments (included by msk.h only).
 *
 * The isometric moment of muscle i about coordinate c at posture q and
 * activation a is
 *     M_i = r_i(q) F^T_i(L_i(q), a)
 * with L_i the MTU path length, r_i the moment arm (msk_path_eval_ma: the
 * moment of a unit tension at the path points, = -dL_i/dq_c wherever the
 * wrapped path is length-stationary) and F^T the
 * tendon force of the static fibre-tendon equilibrium (msk_mtu_isometric:
 * fibre velocity 0, elastic tendon).  M_i is split into its active and
 * passive parts along the tendon (F^T = F_act + F_pas), so
 *     M_i = r_i F_act + r_i F_pas.
 * The sign is that of the coordinate: a positive moment turns the joint
 * towards positive q_c (knee_angle_r: flexion; ankle_angle_r: dorsiflexion;
 * hip_flexion_r: flexion; hip_adduction_r: adduction).
 */
#ifndef MSK_ISO_H
#define MSK_ISO_H

/* Default difference step for the moment arm: 0.5 deg, the half-degree
 * lattice of momentarm. */
#define MSK_ISO_H_DEFAULT (0.5 * 3.14159265358979323846 / 180)

/* Isometric moments of the muscles mus[0..n) about the rotational
 * coordinate c at posture q (coupled coordinates are set here from q; q is
 * not changed), activation a in [0, 1] (clipped; 0 = passive only).  The
 * moment arm is a fourth-order central difference with step h of the path
 * length with its wrap tangent points held on their bodies (h <= 0:
 * MSK_ISO_H_DEFAULT).
 * Per muscle (each array may be NULL): r[i] moment arm (m), L[i] MTU length
 * (m), mact[i] and mpas[i] the active and passive moments (N m).  A muscle
 * whose equilibrium fails gets NaN moments and stat[i] (may be NULL) its
 * MSK_E* code (0 when fine); the call still returns 0 then.  A muscle that
 * does not cross c (msk_path_crosses) has r = 0 exactly.
 * Returns 0, MSK_EINVAL (bad c, n or a muscle index), MSK_ENOMEM, or the
 * code of a failed path evaluation. */
int msk_iso_eval(const msk_model *m, int c, const double *q, double a, double h,
                 int n, const int *mus, double *r, double *L,
                 double *mact, double *mpas, int *stat);

#endif
