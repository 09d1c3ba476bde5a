/* SPDX-License-Identifier: BSD-2-Clause */
/* msk_osim.h -- OpenSim .osim import (included by msk.h only). */
#ifndef MSK_OSIM_H
#define MSK_OSIM_H

/* What the importer met and could not map, one line per item: an msk_msgs
 * (msgs; filled by msk_msgs_add, freed by msk_msgs_clear), whose n and line
 * are also reachable as rep.n and rep.line. */
typedef struct msk_osim_report {
	union {
		msk_msgs msgs;
		struct { int n, cap; char **line; };   /* = msgs.n, msgs.cap, msgs.line */
	};
	/* counts of what was imported */
	int nbody, njoint, ncoord, nmus, nwrap, nconstraint, nlig;
	int version;            /* OpenSimDocument Version */
	int nmark;              /* markers */
} msk_osim_report;

/* Import an OpenSim model (format 2.x, Version 2xxxx, or 4.x, 3xxxx/4xxxx).
 * rep may be NULL; when given it is filled and must be released with
 * msk_osim_report_clear(). */
int msk_osim_import(const char *path, msk_model **out, msk_osim_report *rep, msk_err *err);
/* The same from a document in memory (len bytes; path names it in messages). */
int msk_osim_import_buf(const char *buf, size_t len, const char *path, msk_model **out,
                        msk_osim_report *rep, msk_err *err);
void msk_osim_report_clear(msk_osim_report *rep);
/* Read the markers of an OpenSim <MarkerSet> file (root <MarkerSet>, or an
 * OpenSimDocument holding one, or a model's) onto model m: bodies by name;
 * a marker of the same name is replaced, others added; a marker on a body
 * m lacks is left out with a line in rep.  0 or MSK_EPARSE with file:line. */
int msk_osim_markers(const char *path, msk_model *m, msk_osim_report *rep, msk_err *err);

/* msk's own values that OpenSim has no property for (a muscle's damping,
 * FES recruitment, Table 4 data; a ligament's reference length and strain;
 * msk's wrapping of every crossing segment) travel in the exported file as
 * attributes in this namespace (prefix msk:), which OpenSim ignores and the
 * importer reads back, so an export then import is the same model. */
#define MSK_OSIM_NS "urn:msk:osim:1"

/* Export model m as an OpenSim 4 document (OpenSimDocument Version 40000:
 * BodySet, JointSet, ConstraintSet, ForceSet with Thelen2003Muscle and
 * Blankevoort1991Ligament, MarkerSet, ContactGeometrySet; lib/osim_export.c)
 * to path, atomically (a temporary file renamed on success: no partial
 * file).  What OpenSim cannot represent is listed in rep (may be NULL), one
 * line per item.  The model is checked first (msk_model_validate): a NaN or
 * out-of-range parameter fails with MSK_ERANGE naming the element.
 * 0, MSK_ERANGE, MSK_EIO (path not writable) or MSK_ENOMEM, err filled. */
int msk_osim_export(const msk_model *m, const char *path, msk_msgs *rep, msk_err *err);
/* The same into memory: *buf (malloc'd, NUL-terminated, the caller frees
 * it) of *len bytes; name names the document in messages. */
int msk_osim_export_buf(const msk_model *m, const char *name, char **buf, size_t *len,
                        msk_msgs *rep, msk_err *err);

#endif
