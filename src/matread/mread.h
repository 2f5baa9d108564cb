/*
 * mread.h -- a material read from a file, as the meter measures it.
 *
 * A Radiance scene file (read by src/scene) gives plastic, metal,
 * plastic2, metal2, mirror, plasfunc, metfunc or BRTDfunc; the files the
 * glTF, Mitsuba and pbrt writers (src/export) produce give their material
 * in that renderer's model.  Each becomes a brdf_inst the meter reads:
 *
 *   plastic, metal      ward-gmd with C, s and alpha (what Radiance and
 *                       vtrace render: C (1 - s)/pi + S s f_GMD)
 *   plastic2, metal2    anisotropic ward-gmd, urough along the
 *                       orientation vector u and the lobe read in its
 *                       own axes (the plane of incidence along u, as
 *                       glossfit reports the readings it writes);
 *                       mread_rotation says where u points (its strings
 *                       may be expressions of the funcfile, evaluated at
 *                       the origin of a surface facing +z)
 *   mirror              a metal of specularity 1 and the smallest alpha
 *   plasfunc, metfunc   C (1 - s)/pi + s f (metfunc: C s f), f the .cal
 *                       function evaluated at every point the meter asks
 *                       for, as vtrace evaluates it
 *   BRTDfunc            the front diffuse reals / pi plus the three
 *                       functions, weighted by the meter's luminance
 *                       weights (mread_opts.weighting)
 *
 * The sample lies as the meter holds it: normal +z, x in the plane of
 * incidence; a function sees N = (0, 0, 1), P at the origin, D = -v and
 * the light direction (lx, ly, lz) in those coordinates, omega 0.  A
 * function lobe is integrated as it is: it need be neither symmetric nor
 * reciprocal (brdf_model.asymmetric), and its width, which only guides
 * the meter's maps, is probed once at 20 degrees.  Values at or below
 * 1e-6 count as 0 and a compute error as 0, as in the renderer; any other
 * evaluation failure (a limit of the evaluator) also gives 0 and is kept
 * for mread_check: a reading taken before mread_check says ERR_OK is
 * void.
 *
 * Function materials are evaluated in the mread_mat's one cal state: one
 * reading at a time, in a thread with cal_stack_bytes of stack.  The
 * brdf_inst (and copies of it) stays valid until mread_free.
 */
#ifndef GONIO_MREAD_H
#define GONIO_MREAD_H

#include "base/err.h"
#include "models/brdf.h"

typedef struct mread_opts {
	const char *raypath;    /* folders for .cal files, ':'-separated;
	                           NULL or "": the current folder */
	int weighting;          /* enum brdf_weighting of BRTDfunc's lobes */
} mread_opts;

void mread_opts_init(mread_opts *o);

typedef struct mread_mat mread_mat;

/*
 * Read the material called name (NULL: the file's only reflecting
 * material) from path, by its ending: .gltf, .xml (Mitsuba), .pbrt, and
 * anything else as a Radiance scene.  *out is allocated on ERR_OK.
 * Errors name file and line.
 */
int mread_load(const char *path, const char *name, const mread_opts *o,
	mread_mat **out, err_rec *e);
void mread_free(mread_mat *m);
/* mread_load of the file's only material with these .cal folders and
 * luminance weights; *b is its instance (valid until mread_free(*m)). */
int mread_like(const char *path, const char *raypath, int weighting,
	mread_mat **m, brdf_inst *b, err_rec *e);

/* The material the meter reads. */
const brdf_inst *mread_inst(const mread_mat *m);
/* plastic2, metal2: degrees from the x axis to u projected on the xy
 * plane (a sample turned by that much reads as measured along x);
 * 0 for other materials. */
double mread_rotation(const mread_mat *m);
/* "plastic 'tile' (a.rad:3)" */
const char *mread_title(const mread_mat *m);
/* What the reading leaves out ("texture 't' ignored"), or "". */
const char *mread_note(const mread_mat *m);
/* ERR_OK, or the first evaluation failure of a function lobe since the
 * last call (which it clears), with its location. */
int mread_check(mread_mat *m, err_rec *e);

#endif
