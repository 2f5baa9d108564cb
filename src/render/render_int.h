/* render_int.h -- the renderer's internals, shared by its files and tests. */
#ifndef GONIO_RENDER_INT_H
#define GONIO_RENDER_INT_H

#include <stdint.h>
#include <string.h>

#include "render.h"
#include "models/brdf.h"

/* Radiance's FTINY: below it a coefficient or cosine counts as zero. */
#define RT_FTINY 1e-6
/* Radiance's Fresnel estimate for pure specular plastic and metal. */
#define RT_FRESNEL(c) (exp(-5.85 * (c)) - 0.00287989916)
#define RT_FRESNEL_MIN_SPEC 0.017999
/* Distant sources wider than this (radians) are sampled over their cone,
 * narrower ones at the centre (rpict -ds .25 -dj 0). */
#define RT_DISTANT_SPLIT 0.25
/* Ray start offset for curved surfaces, relative to the scene's size. */
#define RT_EPS_REL 1e-9

/* ---- random numbers: a counter-based generator, one stream a pixel ---- */

typedef struct rt_rng {
	uint64_t state;
} rt_rng;

static inline uint64_t
rt_mix64(uint64_t z)
{
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
	return z ^ (z >> 31);
}

static inline void
rt_rng_seed(rt_rng *r, uint64_t seed, uint64_t stream)
{
	r->state = rt_mix64(seed * 0x9e3779b97f4a7c15ULL + rt_mix64(stream + 1));
}

/* Uniform in [0, 1). */
static inline double
rt_rand(rt_rng *r)
{
	r->state += 0x9e3779b97f4a7c15ULL;
	return (double)(rt_mix64(r->state) >> 11) * (1.0 / 9007199254740992.0);
}

/* A stream of its own for the rays from point p with normal n, derived
 * from r without advancing it: what they draw leaves r's later draws (the
 * direct light's samples) as they would be without them. */
static inline void
rt_rng_fork(rt_rng *r, vec3 p, vec3 n)
{
	const double v[6] = { p.x, p.y, p.z, n.x, n.y, n.z };
	uint64_t h = r->state, bits;
	int i;

	for (i = 0; i < 6; i++) {
		memcpy(&bits, &v[i], sizeof bits);
		h = rt_mix64(h ^ bits);
	}
	r->state = h;
}

/* ---- geometry ------------------------------------------------------------ */

enum rt_prim_kind { RT_SPHERE, RT_POLYGON, RT_CONE, RT_RING };

typedef struct rt_prim {
	int kind;
	int surf;               /* scene surface */
	int mat;                /* scene material (= render material) */
	int textured;           /* textures perturb its normal */
	int inward;             /* bubble, cup, tube: normal toward the axis */
	int flat;               /* polygon or ring */
	vec3 c;                 /* centre; cone: p0; polygon: first vertex */
	vec3 n;                 /* ring, polygon: unit normal; cone: unit axis */
	double r;               /* sphere radius */
	double r0, r1;          /* ring radii (r0 < r1); cone radii at p0, p1 */
	double len;             /* cone length */
	vec3 u, v;              /* polygon: in-plane axes */
	int vfirst, nv;         /* polygon: 2-D vertices in ctx->pv */
	double umin, umax, vmin, vmax;  /* polygon: 2-D bounds */
	double area;
	vec3 lo, hi;            /* bounds */
} rt_prim;

typedef struct rt_bvh_node {
	vec3 lo, hi;
	int first;              /* leaf: first index into order; inner: left child */
	int count;              /* leaf: prims (> 0); inner: 0 */
} rt_bvh_node;

typedef struct rt_bvh {
	rt_bvh_node *nodes;
	int nnodes;
	int *order;             /* prim indices, leaves' ranges */
	int nprims;
} rt_bvh;

typedef struct rt_hit {
	double t;
	int prim;
} rt_hit;

/* Nearest intersection of one primitive in (tmin, tmax); 1 when found. */
int rt_prim_intersect(const rt_prim *p, const double *pv, vec3 o, vec3 d,
	double tmin, double tmax, double *t);
/* Surface normal at p as the scene defines it (inward for bubble, cup,
 * tube); for solids' boundaries rt_prim_outward gives the side away from
 * the solid. */
vec3 rt_prim_normal(const rt_prim *p, vec3 x);
vec3 rt_prim_outward(const rt_prim *p, vec3 x);
/* Point-in-polygon (even-odd) of 2-D point (x, y). */
int rt_poly_inside(const double *pv, int nv, double x, double y);

int rt_bvh_build(rt_bvh *b, const rt_prim *prims, int n);
void rt_bvh_free(rt_bvh *b);
/* Closest hit in (tmin, tmax), skipping prim skip (-1: none). */
int rt_bvh_closest(const rt_bvh *b, const rt_prim *prims, const double *pv,
	vec3 o, vec3 d, double tmin, double tmax, int skip, rt_hit *h);
/* Any hit in (tmin, tmax), skipping two prims. */
int rt_bvh_any(const rt_bvh *b, const rt_prim *prims, const double *pv,
	vec3 o, vec3 d, double tmin, double tmax, int skip1, int skip2);

/* Orthonormal u, v completing unit n. */
void rt_frame(vec3 n, vec3 *u, vec3 *v);

/* ---- materials, sources, context --------------------------------------- */

enum rt_mat_kind {
	RT_PLASTIC, RT_METAL, RT_MIRROR, RT_LIGHT, RT_GLOW, RT_PLASFUNC,
	RT_METFUNC, RT_BRTDFUNC, RT_TEXFUNC, RT_PLASTIC2, RT_METAL2, RT_GLASS,
	RT_TRANS, RT_COLORFUNC, RT_BRIGHTFUNC, RT_ILLUM, RT_MIXFUNC, RT_MIXTEX,
	RT_BRIGHTDATA, RT_COLORDATA, RT_COLORPICT
};

/* Modifiers that are no material: the texture, the patterns and their
 * mixtures. */
static inline int
rt_is_texture(int kind)
{
	return kind == RT_TEXFUNC || kind == RT_COLORFUNC ||
		kind == RT_BRIGHTFUNC || kind == RT_MIXTEX ||
		kind == RT_BRIGHTDATA || kind == RT_COLORDATA ||
		kind == RT_COLORPICT;
}

struct rt_func;

typedef struct rt_mat {
	int kind;
	const scene_prim *def;
	double col[3];
	double spec, alpha2;
	double au, av;          /* plastic2, metal2: roughness along u, v */
	double rindex;          /* glass: refractive index */
	double trans, tspec;    /* trans: transmissivity, transmitted
				   specularity (fractions of what is not
				   reflected specularly) */
	double emit[3];         /* light, glow */
	double maxrad;          /* glow */
	int side[2];            /* mixfunc: foreground and background
				   modifiers, -1 void */
	int alt;                /* illum: the material for every ray but
				   those aimed at it as a source, -1 void
				   (the ray passes on) */
	int spot;               /* a spotlight (kind RT_LIGHT) */
	vec3 aim;               /* spotlight: unit aim */
	double spot_cos;        /* spotlight: cosine of the half cone angle */
	double flen;            /* spotlight: length of the aim vector */
	int used;               /* some surface uses it */
	struct rt_func *func;   /* plasfunc, metfunc, BRTDfunc, texfunc;
				   plastic2, metal2: the orientation */
} rt_mat;

enum rt_src_kind { RT_SRC_SPHERE, RT_SRC_POLYGON, RT_SRC_RING, RT_SRC_CYLINDER,
	RT_SRC_DISTANT };

typedef struct rt_source {
	int kind;
	int prim;               /* -1 for distant */
	int surf;               /* scene surface */
	int mat;
	int patterned;          /* patterns modify its emission */
	const scene_prim *def;
	vec3 centre;            /* for glow radii */
	double maxrad;          /* > 0: only points this near are lit */
	vec3 dir;               /* distant: unit direction */
	double cos_half;        /* distant: cosine of the half angle */
	double omega;           /* distant: solid angle */
	int centre_only;        /* distant: one sample along dir */
	/* shadow rays are not needed: toward any point (2), only from prim
	 * skip_from when the light leaves it outward (1), or needed (0) */
	int no_shadow;
	int skip_from;
} rt_source;

/* Ray kinds, cumulative along a path as in Radiance's crtype. */
enum { RT_CR_AMBIENT = 1, RT_CR_GLOSSY = 2 };

#define RT_PLAN_MAX 32

/* ---- the irradiance cache (render_ambient.c) ---------------------------- */

typedef struct rt_amb_rec {
	vec3 p, n;              /* where, and the surface's normal there */
	double val[3];          /* cosine-weighted mean radiance (E / pi) */
	double rad;             /* harmonic mean distance of its rays, clamped */
	vec3 grot[3];           /* per channel: change for a turn of n */
	vec3 gpos[3];           /* per channel: change for a move of p */
	int level;              /* ambient bounce it was made at */
} rt_amb_rec;

typedef struct rt_amb_cache rt_amb_cache;

#define RT_AMB_RMAX_FACTOR 64.0 /* largest record radius / smallest */
#define RT_AMB_TILE 16          /* pixels a side of a tile of a wave */

/* A cache for points in the cube [lo, lo + size]^3 (others are kept too,
 * at its root); NULL when out of memory. */
rt_amb_cache *rt_amb_new(vec3 lo, double size);
/* An empty cache for the same cube. */
rt_amb_cache *rt_amb_new_like(const rt_amb_cache *a);
void rt_amb_free(rt_amb_cache *a);
int rt_amb_count(const rt_amb_cache *a);
const rt_amb_rec *rt_amb_get(const rt_amb_cache *a, int i);
/* Keep rec, reaching acc * rec->rad; -1 when out of memory. */
int rt_amb_insert(rt_amb_cache *a, const rt_amb_rec *rec, double acc);
int rt_amb_merge(rt_amb_cache *dst, const rt_amb_cache *src, double acc);
/* Add the weighted, extrapolated values of the records that apply at x
 * with normal n (made at bounce level or nearer the eye) to sum, their
 * weights to *wsum. */
void rt_amb_lookup(const rt_amb_cache *a, vec3 x, vec3 n, int level,
	double acc, double sum[3], double *wsum);

struct render_ctx {
	const scene *s;
	render_opts o;
	rt_prim *prims;
	int nprims;
	double *pv;             /* polygon 2-D vertices */
	rt_bvh bvh;
	rt_mat *mats;
	int nmats;
	rt_source *srcs;
	int nsrcs;
	rt_source *distant;     /* every distant source, narrowest first: what
	                           escaping rays see */
	int ndistant;
	double eps;             /* ray start offset for curved surfaces */
	const brdf_model *gmd;
	int do_specular, do_glossy, do_ambient, do_direct, do_func;
	int has_trans;          /* some BRTDfunc, glass or trans transmits:
				   shadow rays look through */
	char *plan[RT_PLAN_MAX];
	int nplan;
	char *warn[RT_PLAN_MAX];
	int nwarn;
	render_stats st;
	err_rec func_err;       /* the first fatal function error */
	int func_failed;        /* func_err is set */
	int amb_on;             /* ambient values come from the cache */
	double amb_rmin, amb_rmax;      /* record radius range */
	rt_amb_cache *amb;      /* records of earlier waves and calls */
};

/* Per-thread tracing state. */
typedef struct rt_thread {
	const render_ctx *c;
	rt_rng rng;
	render_stats st;
	void *func_state;
	int func_failed;        /* a function error other than a compute error */
	int pixel_failed;       /* ... in the pixel being rendered */
	err_rec func_err;       /* the first of them */
	const rt_amb_cache *amb_read;   /* records to use, or NULL */
	rt_amb_cache *amb_write;        /* where new records go, or NULL */
} rt_thread;

void rt_trace(rt_thread *t, vec3 org, vec3 dir, int depth, double weight,
	int crtype, int abdepth, int skip, double out[3]);
/* Seconds on a monotonic clock (render_report.c). */
double rt_clock_seconds(void);
/* rt_trace that also gives the distance to the first hit (HUGE_VAL when
 * the ray escapes). */
void rt_trace_dist(rt_thread *t, vec3 org, vec3 dir, int depth,
	double weight, int crtype, int abdepth, int skip, double out[3],
	double *dist);

/* Sample the hemisphere about n at p with ndiv rays (bounce level, ray
 * depth, weight and kind of the ray asking) into rec, radius unclamped;
 * -1 when out of memory. */
int rt_amb_record(rt_thread *t, vec3 p, vec3 n, int level, int ndiv,
	int depth, double weight, int crtype, int skip, rt_amb_rec *rec);
/* The cosine-weighted mean radiance at p about n: interpolated from the
 * records that apply, or from a new record, kept in t->amb_write. */
void rt_amb_value(rt_thread *t, vec3 p, vec3 n, int depth, double weight,
	int crtype, int level, int skip, double val[3]);

/* Function materials (render_func.c). */
int rt_func_prepare(render_ctx *c, err_rec *e);
void rt_func_free(render_ctx *c);
void *rt_func_thread_new(const render_ctx *c);
void rt_func_thread_free(void *state);

/* Transform arguments of a function file (render_xf.c): p -> A p + b,
 * A = sca times an orthogonal matrix. */
typedef struct rt_xf {
	double a[3][3];
	double b[3];
	double sca;
} rt_xf;

/* Parse Radiance's transform arguments; ERR_INPUT with a message. */
int rt_xf_parse(rt_xf *x, int argc, char **argv, err_rec *e);
/* Directions through the rotation part, and back; points back. */
vec3 rt_xf_dir(const rt_xf *x, vec3 d);
vec3 rt_xf_inv_dir(const rt_xf *x, vec3 d);
vec3 rt_xf_inv_point(const rt_xf *x, vec3 p);

static inline double
rt_bright(const double c[3])
{
	return 0.265 * c[0] + 0.670 * c[1] + 0.065 * c[2];
}

#endif
