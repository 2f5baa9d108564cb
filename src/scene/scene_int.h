/*
 * scene_int.h -- what the parts of the scene reader share: the reader's
 * state, the lexer (scene_lex.c), the table of primitive types
 * (scene_kinds.c) and "!command" input (scene_cmd.c).  Not for use outside
 * src/scene.
 */
#ifndef GONIO_SCENE_INT_H
#define GONIO_SCENE_INT_H

#include <stddef.h>

#include "scene.h"

/* Nesting of !commands whose output runs more !commands. */
#define SCENE_MAX_DEPTH 8
/* Characters of a word or command quoted in a message. */
#define QUOTE_MAX 60

typedef struct scene_kind_info {
	const char *name;
	scene_kind kind;
	int smin, smax;         /* string count range (-1: no limit) */
	int rmin, rmax;         /* real count range (-1: no limit) */
} scene_kind_info;

typedef struct scene_reader {
	scene *s;
	const scene_opts *o;
	const char *p, *end;
	const char *file;       /* owned by s */
	long line;
	long last;              /* line of the last word read */
	err_rec *e;
} scene_reader;

typedef struct scene_word {
	const char *p;
	size_t len;
	long line;
} scene_word;

/* Lexer (scene_lex.c) */

/* Copy at most QUOTE_MAX characters of text for a message. */
void scene_quote(char *out, size_t outsize, const char *text, size_t len);
/* Grow *arr to hold need elements; 0, or -1 when out of memory. */
int scene_grow(void **arr, int *cap, int need, size_t elsize);
int scene_nomem(scene_reader *r);
/* Skip white space; 1 when input remains.  Binary bytes are an error. */
int scene_skip_space(scene_reader *r, int *rc);
/* Next word; ERR_OK with w->len 0 at the end of input. */
int scene_next_word(scene_reader *r, scene_word *w);
int scene_word_is(const scene_word *w, const char *s);
char *scene_word_dup(const scene_word *w);
/* Read one word that must exist; what names it for the message. */
int scene_need_word(scene_reader *r, scene_word *w, const char *what,
	const char *prim);
int scene_read_count(scene_reader *r, const char *what, const char *prim,
	long *n);
int scene_read_real(scene_reader *r, const char *prim, long i, double *v);

/* Primitive table (scene_kinds.c) */

/* The type a word names, or NULL. */
const scene_kind_info *scene_kind_find(const scene_word *w);
/* 1 when a word names a Radiance type this reader does not render. */
int scene_kind_unsupported(const scene_word *w);
/* Geometry and argument sanity beyond the counts. */
/* Geometry and argument sanity beyond the counts; it sets the kind of a
 * mixfunc (SCENE_MIXFUNC or SCENE_MIXTEX). */
int scene_check_prim(scene_reader *r, scene_prim *p, long line);

/* Input (scene.c, scene_cmd.c) */

/* A copy of a file name the scene owns, or NULL when out of memory. */
const char *scene_add_file(scene *s, const char *name);
/* Primitives, comments and commands up to the end of r's input. */
int scene_read_input(scene_reader *r);
/* A "!command" line from r->p (at the '!'), with backslash continuation. */
int scene_read_command(scene_reader *r);

#endif
