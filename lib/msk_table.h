/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_table.h -- tables (included by msk.h only).  Format: man/msk-tables.5.
 *
 * TSV: exactly one '#' header line naming the columns, each with its unit in
 * brackets ("# time[s]\thip_flexion_r[deg]"); any number of '##' comment lines
 * (before or after the header); blank lines ignored; cells separated by one
 * TAB; NaN/nan/NA read as NaN.  OpenSim .mot/.sto: a header block ending in
 * "endheader" (with "inDegrees=yes|no", "nRows=", "nColumns=", ...), then a
 * line of column labels, then numeric rows (TAB or spaces).
 * Columns are found by name, with or without the unit: "knee_angle_r" matches
 * "knee_angle_r[deg]".
 */
#ifndef MSK_TABLE_H
#define MSK_TABLE_H

enum { MSK_FMT_TSV = 0, MSK_FMT_STO = 1, MSK_FMT_MOT = 2 };

/* The output format a file name asks for, the one rule every tool uses:
 * a name ending in ".mot" or ".sto" (any case: RUN.STO, x.Mot) is OpenSim
 * storage (MSK_FMT_MOT, MSK_FMT_STO); anything else, "-" (stdout) and NULL
 * is TSV. */
int msk_table_format_for_name(const char *name);

/* A whole table held as text cells, for the model tables (names and numbers
 * mixed) and for any table a tool reads whole.  Each row keeps the line number
 * it came from so that errors can name file:line:column. */
typedef struct msk_tab {
	char file[256];        /* name used in messages */
	int format;            /* MSK_FMT_* it was read as */
	int in_degrees;        /* .mot/.sto inDegrees=yes (1), no (0), absent (-1) */
	int ncol;
	char **name;           /* column names without unit */
	char **unit;           /* units ("" when none) */
	long nrow;
	char ***cell;          /* cell[row][col] */
	long *line;            /* source line of each row */
	long hdr_line;         /* line of the header (for 'missing column' messages) */
	int ncomment;
	char **comment;        /* '##' lines (without the "##"), .sto header lines */
} msk_tab;

/* Read a table from a file ("-" = stdin).  Every row must have ncol cells. */
int msk_tab_read(const char *path, msk_tab **out, msk_err *err);
int msk_tab_read_fp(FILE *fp, const char *name, msk_tab **out, msk_err *err);
void msk_tab_free(msk_tab *t);
/* Column index by name (with or without unit), -1 when absent. */
int msk_tab_col(const msk_tab *t, const char *name);
/* Like msk_tab_col but fails with "file:line: missing column 'name'". */
int msk_tab_need(const msk_tab *t, const char *name, int *col, msk_err *err);
const char *msk_tab_str(const msk_tab *t, long row, int col);
/* Parse a cell as a number; error names file:line:col, column and text.
 * allow_nan = 0 rejects NaN (for model parameters). */
int msk_tab_num(const msk_tab *t, long row, int col, int allow_nan, double *v, msk_err *err);
int msk_tab_int(const msk_tab *t, long row, int col, long *v, msk_err *err);

/* Units.  A column declares the kind of quantity it holds; a unit of that
 * kind converts numbers to SI (and radians) as they are read (ms -> s,
 * cm -> m, deg -> rad, g -> kg, kN -> N ...), a unit of another kind is
 * refused with file:line:column ("unit 'cm' is not a mass").  A column
 * named "time" is declared a time by the readers themselves; a column
 * without a unit is taken as SI. */
enum {
	MSK_Q_ANY = 0,      /* any known unit, converted */
	MSK_Q_TIME, MSK_Q_LENGTH, MSK_Q_ANGLE, MSK_Q_MASS, MSK_Q_FORCE, MSK_Q_AREA,
	MSK_Q_STRESS, MSK_Q_INERTIA, MSK_Q_ACCEL, MSK_Q_ANGVEL, MSK_Q_FIBRESPEED,
	MSK_Q_DAMPING, MSK_Q_FRACTION, MSK_Q_SPEED, MSK_Q_INVSPEED
};
/* Factor from unit to SI for a quantity of kind: 0; MSK_ENOTFOUND for an
 * unknown unit; MSK_EINVAL for a unit of another kind ("" gives 1). */
int msk_unit_factor(const char *unit, int kind, double *factor);
const char *msk_unit_kind_name(int kind);   /* "time", "mass" ... */
/* Declare column col a quantity of kind: msk_tab_num then returns SI. */
int msk_tab_expect(msk_tab *t, int col, int kind, msk_err *err);

/* Numeric stream reader: header first, then one row at a time, so that tools
 * in a pipe process rows as they come.  Handles TSV and .mot/.sto. */
typedef struct msk_rd msk_rd;
int msk_rd_open(FILE *fp, const char *name, msk_rd **out, msk_err *err);
void msk_rd_free(msk_rd *r);       /* does not close fp */
int msk_rd_ncol(const msk_rd *r);
const char *msk_rd_name(const msk_rd *r, int col);
const char *msk_rd_unit(const msk_rd *r, int col);
int msk_rd_col(const msk_rd *r, const char *name);
int msk_rd_in_degrees(const msk_rd *r);   /* as msk_tab.in_degrees */
/* Declare column col a quantity of kind: msk_rd_next then returns SI. */
int msk_rd_expect(msk_rd *r, int col, int kind, msk_err *err);
/* Next row into row[ncol]: returns 1 for a row, 0 at end of input, or a
 * negative MSK_E* (bad number, wrong cell count, truncated last line). */
int msk_rd_next(msk_rd *r, double *row, msk_err *err);
long msk_rd_line(const msk_rd *r);        /* line number of the last row read */
/* Comment lines met before the header ('##' lines, .sto header lines). */
int msk_rd_ncomment(const msk_rd *r);
const char *msk_rd_comment(const msk_rd *r, int i);

/* Numeric table writer: TSV (header "# a[u]\tb[u]") or .sto/.mot. */
typedef struct msk_wr msk_wr;
/* names[i] are full column labels with unit, e.g. "time[s]".  For .sto/.mot
 * the unit is dropped from the label and in_degrees goes in the header.
 * TSV streams row by row.  For .sto/.mot the row count (nRows) is written in
 * the header, so the writer keeps the rows in memory and writes everything at
 * msk_wr_close (that output does not stream). */
msk_wr *msk_wr_new(FILE *fp, int format, int ncol, const char *const *names,
                   int in_degrees);
int msk_wr_comment(msk_wr *w, const char *text);   /* "## text" (TSV), before the first row */
int msk_wr_row(msk_wr *w, const double *row);
void msk_wr_flush_each(msk_wr *w, int on);          /* -u: flush after every row */
/* Finish; returns 0 or MSK_EIO if any write failed.  Frees w. */
int msk_wr_close(msk_wr *w);

/* Write a file atomically: open "path.tmpXXXXXX" in the same folder, and on
 * commit rename it over path; on abort remove it. */
/* A target that exists and is not a regular file (a device such as /dev/null
 * or /dev/full, a FIFO) is written directly: renaming over it would replace
 * the device. */
typedef struct msk_afile { FILE *fp; char path[1024]; char tmp[1040]; int direct; } msk_afile;
int msk_afile_open(msk_afile *a, const char *path, msk_err *err);
int msk_afile_commit(msk_afile *a, msk_err *err);   /* fclose + rename */
void msk_afile_abort(msk_afile *a);                  /* fclose + unlink */
/* Remove the temporary files of every msk_afile open now (not committed or
 * aborted): async-signal-safe (unlink only), for a tool's SIGTERM handler. */
void msk_afile_remove_temps(void);

/* Marker trajectories from a .trc file (PathFileType 4: the header keys
 * line and its values with DataRate, NumFrames, NumMarkers and Units, a
 * "Frame#  Time  name ..." line, an "X1 Y1 Z1 ..." line, then one frame a
 * line).  Positions are converted to metres (Units mm, cm or m; any other
 * unit is an error naming file:line:col); an empty field, a NaN or a frame
 * line that ends early is a gap: the marker's three coordinates are NaN in
 * that frame.  Times must increase. */
typedef struct msk_trc {
	char file[256];
	double rate;           /* DataRate, Hz (0 when absent) */
	char unit[16];         /* Units as written */
	double units;          /* factor to metres */
	long nframe_hdr;       /* NumFrames as written (-1 absent) */
	int nmark_hdr;
	int nmark;
	char **name;           /* marker names */
	long nframe;
	int *frame;            /* Frame# of each frame */
	double *time;          /* s */
	double *xyz;           /* xyz[(f * nmark + k) * 3 + i], m, NaN in a gap */
	long *line;            /* source line of each frame */
} msk_trc;
int msk_trc_read(const char *path, msk_trc **out, msk_err *err);   /* "-" = stdin */
int msk_trc_read_fp(FILE *fp, const char *name, msk_trc **out, msk_err *err);
void msk_trc_free(msk_trc *t);
int msk_trc_marker(const msk_trc *t, const char *name);           /* -1 when absent */
/* Length unit of a .trc header to metres: mm, cm, m; MSK_ENOTFOUND else. */
int msk_trc_unit_factor(const char *u, double *f);
/* Frames f0..f1 (inclusive) of trc inside the time range t0..t1 (a small
 * tolerance of 1e-6 s + 1e-3 frame).  A range that holds no frame fails
 * with MSK_ERANGE naming the file, its first and last times. */
int msk_trc_frames(const msk_trc *trc, double t0, double t1, long *f0, long *f1, msk_err *err);
/* One frame holding each marker's mean over frames f0..f1 (gaps left out;
 * NaN when missing in all), at the middle time (OpenSim's averageFrames). */
int msk_trc_average(const msk_trc *t, long f0, long f1, msk_trc **out);
/* Write marker trajectories as a .trc (PathFileType 4, Units mm): names[k]
 * of nmark markers, x[(f * nmark + k) * 3 + i] in m (NaN: empty fields). */
int msk_trc_write(FILE *fp, const char *fname, double rate, int nmark, const char *const *names, long nframe,
                  const double *time, const double *x);

#endif
