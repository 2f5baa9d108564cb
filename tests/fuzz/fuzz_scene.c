/*
 * fuzz_scene.c -- the Radiance scene reader (commands refused).
 *
 * What scene.h promises of a scene read without error: every number
 * finite, every modifier index valid and defined before its user, every
 * surface's chain ending in a material.
 */
#include <math.h>
#include <stdlib.h>

#include "fuzz.h"
#include "scene/scene.h"

static void check_prim(const scene_prim *p, int nmat)
{
	if (p->nreal < 0 || p->nstr < 0 || !p->name || !p->loc.file)
		abort();
	for (int i = 0; i < p->nreal; i++)
		if (!isfinite(p->real[i]))
			abort();
	for (int i = 0; i < p->nstr; i++)
		if (!p->str[i])
			abort();
	if (p->modifier < -1 || p->modifier >= nmat)
		abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	scene s;
	scene_opts opts = { 0, "-allow-commands" };
	err_rec e;
	err_clear(&e);
	scene_init(&s);
	int rc = scene_read_text(&s, (const char *)data, size, "fuzz.rad",
		&opts, &e);
	fuzz_check(rc, &e, "scene_read_text");
	if (rc == ERR_OK) {
		for (int i = 0; i < s.nmat; i++) {
			check_prim(&s.mat[i], s.nmat);
			if (s.mat[i].modifier >= i)
				abort();
		}
		for (int i = 0; i < s.nsurf; i++) {
			check_prim(&s.surf[i], s.nmat);
			if (s.surf[i].modifier < 0 ||
			    scene_chain_material(&s, s.surf[i].modifier) < 0)
				abort();
		}
	}
	scene_free(&s);
	return 0;
}
