/*
 * render_shade.h -- what the shaders of render_shade.c share with the
 * material files (render_glass.c: glass and trans): the point being
 * shaded, the plastic-like reflection data, and the direct, ambient and
 * child-ray steps.
 */
#ifndef GONIO_RENDER_SHADE_H
#define GONIO_RENDER_SHADE_H

#include "render_int.h"

/* A point being shaded. */
typedef struct shade_pt {
	vec3 p;                 /* hit point */
	vec3 d;                 /* ray direction (unit, eye to surface) */
	vec3 ng;                /* surface normal as the scene defines it */
	vec3 n;                 /* normal turned toward the ray */
	vec3 pert;              /* sum of the textures' perturbations */
	double pcol[3];         /* product of the patterns' colours */
	double rod;             /* -d . ng: negative for a back hit */
	double pdot;            /* -d . n >= 0 */
	double t;               /* ray length */
	int prim;
	int flat;
	int bent;               /* a texture perturbed the normal */
} shade_pt;

/* Coefficient (times omega) of a source sample in direction l. */
typedef void (*dir_fn)(rt_thread *t, void *ctx, vec3 l, double omega,
	double coef[3]);

/* Radiance's normal.c data for plastic, metal, plastic2, metal2, trans. */
typedef struct normal_dat {
	const shade_pt *sp;
	double mcol[3];         /* C */
	double scol[3];         /* S s */
	double rdiff, rspec;
	double tdiff, tspec;    /* trans: diffuse and specular transmission */
	double trans;           /* trans: all transmission */
	vec3 prdir;             /* trans: the transmitted direction */
	double au2, av2;        /* lobe roughness^2 along u and v */
	int refl, pure;
	int fresnel;            /* pure, with the Fresnel estimate */
	vec3 u, v;              /* tangent frame about n (the lobe's axes) */
} normal_dat;

/* A child ray of this depth and weight may be traced (-lr, -lw). */
int rt_child_ok(const render_ctx *c, int depth, double weight);
/* out += a b s, channel by channel. */
void rt_add_scaled(double out[3], const double a[3], const double b[3],
	double s);
/* The prim a child ray from sp must skip (flat surfaces), or -1. */
int rt_spawn_skip(const shade_pt *sp);
/* The mirror direction about sp's shading normal (pdot its cosine). */
vec3 rt_mirror_dir(const shade_pt *sp, double pdot);

/* Every light source's samples, weighted by fn, into out. */
void rt_direct(rt_thread *t, const shade_pt *sp, dir_fn fn, void *ctx,
	double out[3]);
/* Diffuse interreflection about n, times coef, into out. */
void rt_ambient(rt_thread *t, const shade_pt *sp, vec3 n,
	const double coef[3], int depth, double weight, int crtype,
	int abdepth, double out[3]);
/* Mirror, glossy, ambient and direct parts of a prepared normal_dat. */
void rt_shade_lobe(rt_thread *t, normal_dat *nd, const shade_pt *sp,
	double pdot, int depth, double weight, int crtype, int abdepth,
	double out[3]);

/* glass and trans (render_glass.c) */
void rt_shade_glass(rt_thread *t, const rt_mat *m, const shade_pt *sp,
	int depth, double weight, int crtype, int abdepth, double out[3]);
void rt_shade_trans(rt_thread *t, const rt_mat *m, const shade_pt *sp,
	int depth, double weight, int crtype, int abdepth, double out[3]);
/* What a shadow ray keeps passing sp on glass or trans m (tr, 0 to 1 a
 * channel); 0 when it is blocked. */
int rt_shadow_glass(const rt_mat *m, const shade_pt *sp, double tr[3]);

#endif
