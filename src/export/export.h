/*
 * export.h -- a fitted material written for other renderers, each in the
 * terms of the model that renderer evaluates (src/models/brdf_layer.c):
 *
 *   gltf     a glTF 2.0 file (JSON) with one material: the
 *            metallic-roughness core (model gltf: metallicFactor 0; model
 *            gltf-metal: 1), KHR_materials_specular's specularFactor and
 *            KHR_materials_ior's ior when they are not their defaults
 *   mitsuba  a Mitsuba 3 scene (XML) with one bsdf: roughplastic (models
 *            mitsuba-ggx, mitsuba-beckmann), roughconductor with material
 *            none (metal-ggx); plastic and conductor when alpha is at the
 *            model's smallest (a mirror-like target)
 *   pbrt     a pbrt-v4 MakeNamedMaterial block: coateddiffuse (model
 *            pbrt-coated) with remaproughness false
 *
 * Colours are written as the instance holds them (linear RGB); the
 * luminance parameter of the model (brdf_model.whole_param) must be the
 * colour's (brdf_inst_finish sets it so), since the file carries only the
 * colour.  Numbers are written with 9 significant digits.  Names must be
 * radw_word_ok words.  A write the stream refuses is ERR_SYSTEM.  No
 * state.
 */
#ifndef GONIO_EXPORT_H
#define GONIO_EXPORT_H

#include <stdio.h>

#include "base/err.h"
#include "fit/fit.h"
#include "models/brdf.h"

enum export_format { EXPORT_RADIANCE, EXPORT_GLTF, EXPORT_MITSUBA,
	EXPORT_PBRT };

/* The formats' names in the order of enum export_format, NULL-ended. */
extern const char *const export_format_names[];

/* The format called name ("radiance", "gltf", "mitsuba", "pbrt"). */
int export_format_find(const char *name, int *fmt, err_rec *e);
const char *export_format_name(int fmt);

/* The model a format's material is fitted with: for a dielectric
 * (metal 0) or a metal; NULL for radiance (any model) and for what the
 * format does not write. */
const char *export_model(int fmt, int metal);

/* ERR_OK when the format writes b's model, else ERR_INPUT naming the
 * models it writes. */
int export_check(int fmt, const brdf_inst *b, err_rec *e);

/*
 * What a fit for format fmt (not radiance) starts from: the format's
 * model for a dielectric or (*metal) a metal replaces *model when
 * model_default (else *model must be one the format writes), *metal is
 * cleared (the model says what is metal), and with two targets and no
 * *fit_list the index of refraction is fitted with the roughness (gltf:
 * KHR_materials_ior's ior; a gloss above what F0 = 0.04 reads needs it).
 */
int export_prepare(int fmt, int model_default, const char **model,
	int *metal, int ntargets, const char **fit_list, err_rec *e);

/* b as the material id of format fmt (not radiance), after the comment
 * (lines separated by '\n'; may be NULL). */
int export_write(FILE *fp, int fmt, const brdf_inst *b, const char *id,
	const char *comment, err_rec *e);

/* The fitted material of sum in format fmt, after comments: the command
 * line cmd and the readings with their targets (fit_summary_line). */
int export_write_fit(FILE *fp, int fmt, const fit_summary *sum,
	const fit_opts *o, const char *id, const char *cmd, err_rec *e);

#endif
