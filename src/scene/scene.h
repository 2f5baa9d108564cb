/*
 * scene.h -- Radiance scene descriptions read into memory.
 *
 * A scene file is a list of primitives
 *
 *	modifier type identifier
 *	nS s1 .. sN        string arguments, count first
 *	nI i1 .. iN        integer arguments (0 for every type read here)
 *	nR r1 .. rN        real arguments
 *
 * with "# ..." comments and "!command" lines (the command's standard
 * output is read as more scene input) where a primitive may start.  A
 * modifier must be defined before it is used ("void" is none) and the
 * latest definition of a name wins.  Types read (anything else is an error
 * naming file and line):
 *
 *	materials  plastic metal (5 reals), mirror (3), light (3), glow (4),
 *	           plasfunc metfunc (2+ strings, 4+ reals),
 *	           BRTDfunc (10+ strings, 9+ reals),
 *	           plastic2 metal2 (4+ strings: ux uy uz funcfile [transform],
 *	           6 reals, both roughnesses above 1e-6),
 *	           glass (3 reals, or 4 with a refractive index >= 1),
 *	           trans (7 reals, the last two in [0, 1]),
 *	           spotlight (7 reals: colour, cone angle in (0, 360]
 *	           degrees, a non-zero aim vector),
 *	           illum (0 or 1 string: a modifier defined before it, or
 *	           void, whose chain ends in a material or void; 3 reals)
 *	textures   texfunc (4+ strings, any reals): a normal perturbation
 *	patterns   colorfunc (4+ strings), brightfunc (2+ strings), any
 *	           reals: a colour factor; brightdata (4+ strings),
 *	           colordata (8+), colorpict (7+): a colour factor from data
 *	           files or a picture
 *	mixtures   mixfunc (4+ strings: foreground, background, each void or
 *	           a modifier defined before it, the coefficient, the
 *	           function file, transform; any reals): a material
 *	           (SCENE_MIXFUNC, with no modifier of its own) when either
 *	           side leads to a material, else a texture (SCENE_MIXTEX)
 *	surfaces   sphere bubble (4), polygon (3n, n >= 3), cone cup (8),
 *	           cylinder tube (7), ring (8), source (4)
 *
 * Materials and textures share one list of modifiers.  A texture's
 * modifier is void or another modifier, a material's is void or a texture
 * (a material modifying a material is refused), and a surface's chain of
 * modifiers must end in a material: its textures apply to it, surface side
 * first, then those modifying the material, as in Radiance.
 *
 * Every number is parsed strictly (whole token, finite); argument counts
 * and geometric sanity (positive radii, non-degenerate polygons) are
 * checked while reading, so later stages can trust what they get.
 *
 * Ownership: a scene owns all its strings and arrays; scene_free releases
 * them.  Pointers into a scene (names, locations) stay valid until then.
 * Every call returns ERR_OK or a negative err_status and explains failures
 * in the err_rec with file and line.  A failed read may leave primitives
 * read before the error in the scene; free it.
 */
#ifndef GONIO_SCENE_H
#define GONIO_SCENE_H

#include <stddef.h>

#include "base/err.h"

typedef enum scene_kind {
	/* materials */
	SCENE_PLASTIC, SCENE_METAL, SCENE_MIRROR, SCENE_LIGHT, SCENE_GLOW,
	SCENE_PLASFUNC, SCENE_METFUNC, SCENE_BRTDFUNC, SCENE_PLASTIC2,
	SCENE_METAL2, SCENE_GLASS, SCENE_TRANS, SCENE_SPOTLIGHT, SCENE_ILLUM,
	SCENE_MIXFUNC,          /* a mixture of materials */
	/* textures and patterns (in the modifiers' list) */
	SCENE_TEXFUNC, SCENE_COLORFUNC, SCENE_BRIGHTFUNC, SCENE_BRIGHTDATA,
	SCENE_COLORDATA, SCENE_COLORPICT,
	SCENE_MIXTEX,           /* mixfunc of textures and patterns */
	/* surfaces */
	SCENE_SPHERE, SCENE_BUBBLE, SCENE_POLYGON, SCENE_CONE, SCENE_CUP,
	SCENE_CYLINDER, SCENE_TUBE, SCENE_RING, SCENE_SOURCE,
	SCENE_NKINDS
} scene_kind;

#define SCENE_FIRST_SURFACE SCENE_SPHERE

typedef struct scene_loc {
	const char *file;       /* owned by the scene */
	long line;
} scene_loc;

/* One primitive, material or surface. */
typedef struct scene_prim {
	scene_kind kind;
	char *name;
	int modifier;           /* index into the scene's modifiers (mat), -1
				   void */
	scene_loc loc;
	int nstr;
	char **str;
	int nreal;
	double *real;
} scene_prim;

typedef struct scene {
	scene_prim *mat;        /* materials in order of definition */
	int nmat;
	scene_prim *surf;       /* surfaces in order of definition */
	int nsurf;
	/* private */
	int capmat, capsurf;
	char **files;
	int nfiles, capfiles;
	char **words;           /* quoted words without their quotes */
	int nwords, capwords;
	int depth;              /* nesting of !commands */
} scene;

typedef struct scene_opts {
	int allow_commands;     /* run !command lines (popen) */
	/* Option that permits commands, named in the refusal ("-allow-commands"),
	 * or NULL. */
	const char *command_option;
} scene_opts;

/* Largest input file or command output accepted (bytes). */
#define SCENE_MAX_INPUT  ((size_t)1 << 30)
/* Largest argument count accepted. */
#define SCENE_MAX_ARGS   100000000L

void scene_init(scene *s);
void scene_free(scene *s);

/* Read a file ("-" is standard input) and add its primitives. */
int scene_read_file(scene *s, const char *path, const scene_opts *o,
	err_rec *e);

/* Read len bytes of text named name (for messages). */
int scene_read_text(scene *s, const char *text, size_t len,
	const char *name, const scene_opts *o, err_rec *e);

/* Type name as written in scene files ("plastic"). */
const char *scene_kind_name(scene_kind k);
/* A modifier: a material or a texture (kept in the scene's mat list);
 * "texture" covers every modifier that is not a material (texfunc and the
 * patterns). */
int scene_kind_is_material(scene_kind k);
int scene_kind_is_texture(scene_kind k);

/* The material that ends the modifier chain starting at mat index m (the
 * first entry that is not a texture), or -1 when it ends in void. */
int scene_chain_material(const scene *s, int m);

/* Index of the latest material called name, or -1. */
int scene_find_material(const scene *s, const char *name);

/*
 * Find a file as Radiance does: a name with a '/' as given, else in each
 * ':'-separated folder of raypath (NULL or "" means "."), first match wins.
 * Writes the path into out and returns ERR_OK, or ERR_INPUT when absent.
 */
int scene_find_file(const char *name, const char *raypath, char *out,
	size_t outsize, err_rec *e);

#endif
