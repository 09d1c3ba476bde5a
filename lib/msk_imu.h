/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_imu.h -- inertial sensors to joint angles (included by msk.h; until it
 * is, include it after msk.h).  Tool: imu2angles(1).
 *
 * Quaternions are (w, x, y, z), Hamilton product, unit norm.  A sensor's
 * orientation q maps sensor-frame vectors to the world frame:
 * v_world = q v_sensor q*, i.e. R(q) has the sensor axes as its columns.
 * The world frame of the fusion filter is z up, x towards horizontal
 * magnetic north (y west).  Angular velocities are in the sensor (body)
 * frame, rad/s.
 */
#ifndef MSK_IMU_H
#define MSK_IMU_H

/* ---- quaternions and rotations ---- */
void msk_quat_mul(const double a[4], const double b[4], double ab[4]);
void msk_quat_conj(const double q[4], double qc[4]);
/* Normalise in place; returns the norm before (0: q left unchanged). */
double msk_quat_normalize(double q[4]);
void msk_quat_to_R(const double q[4], double R[9]);        /* R row-major */
void msk_quat_from_R(const double R[9], double q[4]);      /* w >= 0 */
void msk_quat_rotate(const double q[4], const double v[3], double out[3]);
/* Rotation vector (axis * angle, |angle| <= pi) of R, and back. */
void msk_rot_log(const double R[9], double w[3]);
void msk_rot_exp(const double w[3], double R[9]);
/* Mean orientation of n quaternions q[4*i]: the normalised sum after
 * flipping each onto the hemisphere of the first (a good mean for the
 * spread of a static pose).  0, or MSK_EINVAL for n < 1 or a zero sum. */
int msk_quat_mean(const double *q, long n, double out[4]);

/* ---- orientation filter: Madgwick (2011) MARG gradient descent ----
 * qdot = 1/2 q (x) (0, w - wb) - beta * grad/|grad|, with the gradient of
 * 1/2|R'z - a^|^2 + 1/2|R'b - m^|^2 (a^, m^ the normalised accelerometer
 * and magnetometer readings, b = (|h_xy|, 0, h_z) the earth field from the
 * current estimate h = R m^, Madgwick eq. 45-46), written in its equivalent
 * body form grad = q (x) (0, e), e = (R'z) x a^ + (R'b) x m^.  Gyroscope
 * bias (Madgwick eq. 47-48): wb += 2 zeta e/|e| dt.  Without a
 * magnetometer reading (NaN or zero) the IMU form (accelerometer only) runs;
 * without an accelerometer reading the gyroscope is integrated alone.
 * Integration over [t_{k-1}, t_k]: q <- q (x) exp(w dt / 2) with w the
 * mean of the two gyroscope readings, minus the bias and the correction
 * (trapezoidal rate; exact for a constant rate; Madgwick's q + qdot dt
 * to first order).  Accelerometer gating (an addition to Madgwick): with
 * gate > 0 a reading whose norm is off g by more than gate * g is left out
 * (the step then uses the gyroscope alone). */
typedef struct msk_ahrs {
	double q[4];
	double wb[3];      /* gyroscope bias estimate, rad/s */
	double beta;       /* rad/s; Madgwick's recommended 0.041 (sqrt(3/4) * 2.7 deg/s) */
	double zeta;       /* rad/s^2; 0 = no bias estimation */
	double gate;       /* skip the accelerometer when ||a|/g - 1| > gate (0: never) */
	double g0[3];      /* previous gyroscope reading */
	int aligned, have_g;
} msk_ahrs;

void msk_ahrs_init(msk_ahrs *f, double beta, double zeta);
/* Orientation from one accelerometer (specific force, points up at rest)
 * and magnetometer reading (TRIAD: z = a^, x = horizontal part of m).
 * m may be NULL (heading 0).  0, or MSK_EINVAL for a zero/NaN a. */
int msk_ahrs_align(msk_ahrs *f, const double a[3], const double m[3]);
/* One step of length dt with gyro g [rad/s], accelerometer a, magnetometer
 * m (any units; m may be NULL).  The first call aligns if not aligned. */
void msk_ahrs_update(msk_ahrs *f, const double g[3], const double a[3], const double m[3],
                     double dt);

/* ---- sensors on the model: calibration and joint angles ----
 * Each sensor sits on one body.  Sensor names map to bodies by: dropping a
 * trailing "_imu" (OpenSense: pelvis_imu, femur_r_imu, tibia_r_imu,
 * calcn_r_imu); the aliases thigh -> femur, shank -> tibia, foot -> calcn;
 * a name without "_r"/"_l" takes the side given (the paper's three-sensor
 * set-up: thigh, shank, foot).  The segment orientation is
 * R_seg(t) = R_sensor(t) R_off with R_off constant, computed at calibration
 * so that the model's body orientations equal those at the calibration
 * posture q_cal, given how the sensor world sits in the model's ground
 * (msk_imu_heading).  Between two instrumented bodies (or the pelvis and an
 * instrumented femur) the joint angles are the free rotational
 * coordinates of the joints on the chain between them, found by
 * Gauss-Newton least squares on the rotation error
 * |log(R_model(q)' R_parent' R_child)|^2 (coupled coordinates follow their
 * driver; for the hip, a z-x-y sequence, this is the Euler decomposition;
 * tibia to calcn gives ankle_angle and subtalar_angle).  Without a pelvis
 * sensor the pelvis is held at its calibration orientation: hip angles are
 * then the thigh's orientation relative to its calibration pose. */
typedef struct msk_imu msk_imu;

/* Body of a sensor name (see above), side 'r' or 'l'; -1 when none. */
int msk_imu_sensor_body(const msk_model *m, const char *name, char side);
/* New solver for nsens sensors named names[] on model m (m must outlive
 * it).  Fails with MSK_ENOTFOUND (unknown sensor) or MSK_EINVAL (two
 * sensors on one body, or no joint between instrumented bodies). */
int msk_imu_new(const msk_model *m, int nsens, const char *const *names, char side,
                msk_imu **out, msk_err *err);
void msk_imu_free(msk_imu *s);
int msk_imu_body(const msk_imu *s, int sensor);
/* Output coordinates, in chain order (model coordinate indices). */
int msk_imu_ncoord(const msk_imu *s);
int msk_imu_coord(const msk_imu *s, int k);
/* Ground from world: Wg maps sensor-world vectors to the model's ground
 * (y up, x forward).  up: the world's up axis (z for the fusion filter and
 * most vendors); fwd: the axis of the base sensor (orientation qs) that
 * points forward in the calibration pose (OpenSense's base heading axis);
 * the heading is set so that fwd, made horizontal, lies along ground +x. */
void msk_imu_heading(const double qs[4], const double fwd[3], const double up[3], double Wg[9]);
/* The same from a given world -> ground rotation S (instead of the shortest
 * one taking up to y): Wg = R_y(heading) S.  OpenSense's IMUPlacer does this
 * with S from its sensor_to_opensim_rotations (msk_rot_space_xyz) and the
 * heading of its base IMU's base_heading_axis. */
void msk_imu_heading_from(const double qs[4], const double fwd[3], const double S[9], double Wg[9]);
/* Space-fixed X-Y-Z Euler angles e (rad) to R = R_z(e2) R_y(e1) R_x(e0):
 * OpenSim's sensor_to_opensim_rotations ("-1.5707963 0 0": the IMU world's
 * z up becomes the ground's y). */
void msk_rot_space_xyz(const double e[3], double R[9]);
/* Calibration orientations from a file: OpenSense's placement_orientations.sto
 * (or any table with one "w,x,y,z" cell per sensor column, one row or more;
 * the mean of the rows, msk_quat_mean).  qs[4 i] gets sensor names[i]'s.
 * A sensor of the trial missing from the file: MSK_ENOTFOUND naming the
 * file and its header line; a bad cell or a norm off 1 by more than 1e-3:
 * MSK_EPARSE / MSK_ERANGE with file:line:column; a column that names no
 * sensor of the trial goes to warn (may be NULL). */
int msk_imu_read_placement(const char *path, int ns, const char *const *names, double *qs,
                           msk_msgs *warn, msk_err *err);
/* Parse an OpenSense quaternion cell "w,x,y,z"; 0 or MSK_EPARSE. */
int msk_imu_quat_cell(const char *cell, double q[4]);
/* Calibrate: qs[4*i] sensor orientations in the static pose, qcal the
 * model coordinates of that pose (NULL: the defaults), Wg ground from
 * world (NULL: identity).  R_off = (Wg R_sensor)' G_body(qcal). */
int msk_imu_calibrate(msk_imu *s, const double *qs, const double *qcal, const double *Wg);
/* Segment orientation in the ground of sensor i from its orientation qs:
 * Wg R(qs) R_off. */
void msk_imu_segment(const msk_imu *s, int i, const double qs[4], double R[9]);
/* Joint angles: q (length m->ncoord) gets the output coordinates (the
 * others are left as they are; seed them with the previous solution to
 * speed up).  A NaN sensor orientation gives NaN in the coordinates that
 * depend on it.  Returns 0, or MSK_ECONVERGE if a chain did not converge
 * (q is still the best found). */
int msk_imu_solve(msk_imu *s, const double *qs, double *q);
/* Bounds (default on): every output coordinate stays in the model's range
 * [lo, hi] (a knee never below its lower limit), by an active-set
 * Levenberg-Marquardt; off: unbounded least squares. */
void msk_imu_set_bounded(msk_imu *s, int on);

/* ---- gait events ----
 * Heel strikes from the sagittal angular velocity w[k] (rad/s, positive
 * when the shank swings forward: about +z of the OpenSim tibia frame) at
 * times t[k]: swing peaks are local maxima above half the largest value,
 * at least min_gap s apart (the larger wins); each strike is the first
 * downward zero crossing after a peak (terminal-swing reversal of the
 * shank), interpolated linearly.  On OpenSim's subject01_walk1 (IK and
 * force plates) it came 17-21 ms before the force-plate contact; the
 * minimum after the crossing (Aminian 2002) came 75-80 ms after it on
 * those smoothed kinematics.  Writes up to max strike times to hs and
 * returns their count (or MSK_EINVAL). */
/* Sagittal angular velocity of a segment from its orientations R[9 k]
 * (ground, row-major) at times t[k]: the z component of
 * log(R_{k-1}' R_{k+1}) / (t_{k+1} - t_{k-1}) (one-sided at the ends), the
 * input of msk_imu_heel_strikes.  0 or MSK_EINVAL. */
int msk_imu_sagittal_rate(const double *t, const double *R, long n, double *w);
long msk_imu_heel_strikes(const double *t, const double *w, long n, double min_gap,
                          double *hs, long max);

/* ---- synthetic sensors (tests/unit/test_imu.c) ----
 * Sensor i is on body body[i] at position pos[3i] (m, body frame) with
 * orientation mount[4i] (quaternion sensor -> body).  World = model ground
 * turned so that its y (up) becomes z: R_wg = Rx(+90 deg), then turned by
 * heading about z.  Gravity 9.80665 m/s^2 along -z; earth field
 * (cos 60 deg, 0, -sin 60 deg) (inclination 60 deg, unit strength).
 * From coordinates q[k*ncoord] at times t[k] (k = 0..n-1, coupled ones set
 * here): out[k*16*ns + 16*i + ...] = qw qx qy qz gx gy gz ax ay az mx my mz
 * followed by the sensor position in the world (3), for sensor i.
 * Angular velocity: central difference of the orientation
 * (log(R_{k-1}' R_{k+1}) / (t_{k+1} - t_{k-1})); acceleration: second
 * difference of the position on the non-uniform grid; one-sided at the
 * ends. */
int msk_imu_synth(const msk_model *m, int ns, const int *body, const double *pos,
                  const double *mount, double heading, const double *t, const double *q,
                  long n, double *out);
#define MSK_IMU_SYNTH_STRIDE 16
#define MSK_GRAVITY 9.80665

#endif
