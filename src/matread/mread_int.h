/* mread_int.h -- what the readers of mread share. */
#ifndef GONIO_MREAD_INT_H
#define GONIO_MREAD_INT_H

#include "cal/cal.h"
#include "mread.h"
#include "scene/scene.h"

/* A function lobe: its program, the one state, and what it sees. */
typedef struct mread_func {
	cal_prog *prog;
	cal_state *st;
	int fn[3];              /* per channel, -1 for "0" */
	int same[3];            /* channel whose value this one copies */
	int var[19];            /* Dx .. S */
	int brtd;               /* three channels, luminance weighted */
	double col[3];          /* CrP CgP CbP */
	double wt[3];           /* luminance weights (BRTDfunc) */
	double scale;           /* BRTDfunc: 1 / the instance's spec */
	const double *args;     /* the material's reals */
	int nargs;
	int failed;             /* err holds the first failure */
	err_rec err;
} mread_func;

struct mread_mat {
	brdf_model model;       /* function materials: their own model */
	brdf_inst b;
	mread_func fn;
	double rotation;
	char title[400];
	char note[400];
	scene sc;               /* Radiance files: owns the strings fn uses */
	int have_scene;
};

/* The lobe of a function material (brdf_model.lobe_ctx). */
double mread_func_lobe(void *ctx, const double *p, vec3 l, vec3 v);

/* Build m->fn from a plasfunc, metfunc or BRTDfunc primitive. */
int mread_func_make(mread_mat *m, const scene_prim *d, const mread_opts *o,
	err_rec *e);
void mread_func_free(mread_func *f);

/* Values of the orientation strings ux uy uz of plastic2/metal2 d,
 * evaluated with its funcfile at the origin. */
int mread_func_vector(const scene_prim *d, const mread_opts *o,
	double u[3], err_rec *e);

/* Read the material of a glTF (.gltf), Mitsuba (.xml) or pbrt (.pbrt)
 * file into m; 1 when path has none of those endings. */
int mread_format(mread_mat *m, const char *path, const char *name,
	err_rec *e);

/* Read a Radiance scene file's material into m. */
int mread_radiance(mread_mat *m, const char *path, const char *name,
	const mread_opts *o, err_rec *e);

#endif
