#include "testutil_render.h"

#include <string.h>

#include "testutil.h"

void
trender_setup(trender *f, const char *text, const render_opts *o)
{
	render_opts def;
	err_rec e;

	if (o == NULL) {
		render_opts_default(&def);
		o = &def;
	}
	scene_init(&f->s);
	if (scene_read_text(&f->s, text, strlen(text), "t.rad", NULL, &e) !=
	    ERR_OK)
		fail_msg("scene: %s:%ld: %s", e.file, e.line, e.msg);
	if (render_new(&f->c, &f->s, o, &e) != ERR_OK)
		fail_msg("render_new: %s:%ld: %s", e.file, e.line, e.msg);
}

void
trender_teardown(trender *f)
{
	render_free(f->c);
	scene_free(&f->s);
}
