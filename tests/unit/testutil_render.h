/*
 * testutil_render.h -- a scene read from text and a renderer made for it,
 * the starting point of the renderer's tests.
 */
#ifndef GONIO_TESTUTIL_RENDER_H
#define GONIO_TESTUTIL_RENDER_H

#include "render/render.h"
#include "scene/scene.h"

typedef struct trender {
	scene s;
	render_ctx *c;
} trender;

/* Read text as the scene "t.rad" and make its renderer with o (NULL: the
 * defaults); a failure fails the test with the located message. */
void trender_setup(trender *f, const char *text, const render_opts *o);
void trender_teardown(trender *f);

#endif
