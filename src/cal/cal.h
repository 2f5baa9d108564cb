/*
 * cal.h -- the .cal expression language of Radiance function files.
 *
 * A program (cal_prog) collects definitions from files and strings:
 *     x = expr;        variable, evaluated at most once per ray
 *     x : expr;        constant, folded when the program is linked
 *     f(a, b) = expr;  function (also "f(a, b) : expr;")
 * A later definition of a name replaces an earlier one.  cal_prog_link
 * compiles the program -- every name resolved to an index, constant
 * subexpressions folded -- and freezes it.  A linked program is immutable:
 * any number of evaluation states (cal_state), one per thread, may use it at
 * the same time.  A state holds everything evaluation changes: the values of
 * externals, the per-ray variable caches and the argument stack.
 *
 *     cal_prog *p = cal_prog_new(NULL, &err);     library preloaded
 *     cal_prog_set_path(p, raypath, &err);         optional, "dir:dir"
 *     cal_prog_add_ray_vars(p, &err);              Dx .. S for materials
 *     cal_prog_load_file(p, "aspecular.cal", &err);
 *     cal_prog_link(p, &err);
 *     int f  = cal_prog_function(p, "aspec", 4, &err);
 *     int dx = cal_prog_external(p, "Dx", &err);
 *     cal_state *s = cal_state_new(p, &err);       one per thread
 *       per ray:    cal_state_set(s, dx, ...); cal_state_set_args(s, a, n);
 *       per sample: cal_call(s, f, l, 4, &brdf, &err);
 *     cal_state_free(s); cal_prog_free(p);
 *
 * An expression given as text (BRTDfunc's coefficient strings, genrev's
 * z(t) and r(t)) becomes a variable or function of the program before
 * linking: cal_prog_load_string(p, "arg 1", "rrefl_expr = 0.1*Rdot;", ..).
 * A name the caller supplies per evaluation (genrev's t) is an external.
 *
 * Names resolve in this order: function parameters, definitions, externals
 * declared by the caller, built-in functions.  A reference to an undefined
 * name is reported when a handle whose evaluation can reach it is requested
 * (cal_prog_function, cal_prog_variable, cal_eval_expr) or by
 * cal_prog_check; unused definitions may stay broken, as in Radiance.
 *
 * Built-in functions: if(c, a, b) (a when c > 0; only the chosen branch is
 * evaluated), select(n, a1, a2, ..) (n rounded; select(0, ..) is the number
 * of alternatives), min max (any number of arguments), sqrt exp log log10
 * sin cos tan asin acos atan atan2 (atan2(0, 0) = 0) floor ceil erf erfc,
 * rand(x) (Radiance's: a value in [0, 1) that depends only on x),
 * noise3(x, y, z) (Radiance's: Perlin's improved noise, about [-1, 1], 0 at
 * integer points), noise3x/y/z (its gradient as Radiance takes it, a
 * backward difference of step 0.0005), fnoise3 (Radiance's fractal noise)
 * and arg(n) (arg(0) = count, arg(n) = nth real argument set by
 * cal_state_set_args).  The preloaded library, written in the language
 * itself and replaceable by later definitions, gives every name of
 * Radiance's rayinit.cal with its values: PI DEGREE FTINY and or not xor
 * abs sgn sq bound inside frac mod tri linterp noop clip noneg red green
 * blue grey clip_r clip_g clip_b clipgrey Acos Asin Atan2 Exp (0 below
 * -100) Sqrt dot(v1, v2) cross(i, v1, v2) D N P hermite bezier bspline fade
 * noise3a/b/c/d turbulence turbulencex/y/z unif2norm nrand U V Ldx Ldy Ldz
 * Idx Idy Idz, and AC A1..A24.
 *
 * A parameter called with arguments takes a function: dot(v1, v2) :
 * v1(1)*v2(1) + .. is called as dot(N, P), with the name of a function
 * (or a parameter that takes one, passed on).  Such a function cannot be
 * called from C.  Names may carry Radiance's context mark '`': a program
 * is one context, the global one, so an outer mark at either end is
 * dropped ("`x" and "x`" are x) and inner ones are part of the name.
 * Input channels $1..$12 are the ray variables Dx .. S, as in Radiance's
 * renderers; output channels ("$1 = ..", rcalc's) are refused.  The last
 * definition of an input needs no ';'.  A definition that replaces a
 * different one from an earlier file or string (not the library's) adds a
 * warning, as Radiance warns of a redefined constant or variable.
 *
 * Function arguments are evaluated lazily and at most once per call, so a
 * user function can guard an argument the way if() does.  A ':' definition
 * that depends on an external or arg() fails to link ("ray parameter used
 * in constant expression").  Evaluation allocates nothing and looks up no
 * names; cal_eval_expr parses and allocates, so it is for tests and tools.
 *
 * Work and stack are bounded per top-level evaluation (cal_call,
 * cal_eval_var, cal_eval_expr): entering a body adds its node count to the
 * work done, which may not pass max_eval_work (so f(n) = if(n, f(n-1) +
 * f(n-1), 1) with f(40) stops after about 10^7 nodes, not 2^40 calls), and
 * its height to the frames in use, which may not pass max_eval_frames.  An
 * evaluation never needs more C stack than cal_stack_bytes(lim): a thread
 * that evaluates should have that much on top of its own needs (the
 * renderer's threads do; tools run their evaluating work in such a thread).
 *
 * Statuses: ERR_OK; ERR_INPUT syntax or reference errors; ERR_LIMIT a limit
 * of cal_limits (nesting, recursion, size, work), located at the definition
 * that was being entered; ERR_NOMEM; ERR_SYSTEM file
 * errors; CAL_ERR_COMPUTE a math domain error during evaluation (sqrt of a
 * negative number, log of 0, acos(2), division by 0, select or arg index
 * out of range, exp overflow, rand of more than about 1e154, a noise
 * coordinate beyond 2^31, a result that is not finite) -- Radiance's "compute error",
 * after which a renderer skips the sample.  Errors in parsed input carry
 * file:line; run-time errors carry the file:line of the failing operation.
 *
 * Ownership: cal_prog_new/cal_prog_free and cal_state_new/cal_state_free
 * pair up; a state must be freed before its program.  Strings passed in are
 * copied.  The array given to cal_state_set_args is not copied and must stay
 * valid while the state evaluates.  Building a program (load, declare, link,
 * handle look-ups) is not thread-safe; evaluation in distinct states is.
 */
#ifndef GONIO_CAL_H
#define GONIO_CAL_H

#include <stddef.h>

#include "base/err.h"

/* A math domain error during evaluation ("compute error"); exit status 1. */
#define CAL_ERR_COMPUTE (-16)

typedef struct cal_prog cal_prog;
typedef struct cal_state cal_state;

typedef struct cal_limits {
	int max_depth;         /* expression nesting in the source (1000) */
	int max_call_depth;    /* nested calls, variables, arguments (1024) */
	long max_eval_frames;  /* evaluation stack budget in expression levels
	                          (10000; cal_stack_bytes says what C stack
	                          they need) */
	long max_eval_work;    /* expression nodes visited in one top-level
	                          evaluation (10000000) */
	int max_name;          /* identifier length in bytes (255) */
	long max_file_bytes;   /* size of one file or string (32 MiB) */
	long max_nodes;        /* expression nodes in one program (1000000) */
} cal_limits;

/* What a name denotes in a linked program (cal_prog_lookup). */
enum cal_kind {
	CAL_UNDEFINED = 0,
	CAL_VARIABLE,          /* x = expr; */
	CAL_CONSTANT,          /* x : expr; */
	CAL_FUNCTION,          /* f(a, ..) = expr;  *nparams set */
	CAL_EXTERNAL,          /* declared with cal_prog_external */
	CAL_BUILTIN            /* sqrt, if, ... */
};

typedef struct cal_stats {
	unsigned long var_evals;   /* variable bodies evaluated (cache misses) */
	unsigned long calls;       /* user function calls */
} cal_stats;

void cal_limits_default(cal_limits *lim);

/*
 * The most C stack one evaluation under lim (NULL: the defaults) can use:
 * max_eval_frames times a bound on the bytes of one expression level in
 * this build (CAL_FRAME_BYTES, checked by the unit tests in a thread of
 * exactly this size), plus room for the error path.
 */
size_t cal_stack_bytes(const cal_limits *lim);

/* A new program with the library loaded; lim NULL = defaults. */
cal_prog *cal_prog_new(const cal_limits *lim, err_rec *err);
void cal_prog_free(cal_prog *prog);

/*
 * Folders searched by cal_prog_load_file, separated by ':' (an empty entry
 * is the current folder).  Names starting with '/', "./" or "../" are not
 * searched.  The caller passes its RAYPATH; the library reads no environment.
 */
int cal_prog_set_path(cal_prog *prog, const char *dirs, err_rec *err);

/* Load definitions; on error nothing of that input is kept. */
int cal_prog_load_file(cal_prog *prog, const char *name, err_rec *err);
int cal_prog_load_string(cal_prog *prog, const char *name, const char *text,
	err_rec *err);
/* The same for text of len bytes that may contain NUL bytes. */
int cal_prog_load_mem(cal_prog *prog, const char *name, const char *text,
	size_t len, err_rec *err);

/*
 * Declare an external (before cal_prog_link) or look one up (after): its
 * value is set per state with cal_state_set.  Returns a handle >= 0 or a
 * negative status.  Declaring a name twice returns the same handle.
 */
int cal_prog_external(cal_prog *prog, const char *name, err_rec *err);

/*
 * Declare the ray variables of Radiance materials: Dx Dy Dz Nx Ny Nz Px Py
 * Pz Rdot NxP NyP NzP RdotP CrP CgP CbP T S.  (AC and A1.. come from arg().)
 */
int cal_prog_add_ray_vars(cal_prog *prog, err_rec *err);

/* Compile and freeze; warnings (cal_prog_warning) are collected here. */
int cal_prog_link(cal_prog *prog, err_rec *err);

/* Report the first reference error in any definition of the inputs
 * loaded (strict check; the library's ray functions may lack their ray
 * variables, and a branch folded away no longer counts). */
int cal_prog_check(const cal_prog *prog, err_rec *err);

/*
 * Handle of function name for calls with nargs arguments; fails when the
 * function is undefined, takes more than nargs arguments or reaches a
 * reference error.  More arguments than declared add a warning.
 */
int cal_prog_function(cal_prog *prog, const char *name, int nargs, err_rec *err);

/* Handle of a variable or constant. */
int cal_prog_variable(const cal_prog *prog, const char *name, err_rec *err);

/* enum cal_kind of name; *nparams (may be NULL) for functions. */
int cal_prog_lookup(const cal_prog *prog, const char *name, int *nparams);

/* Warnings with file:line (extra arguments, definitions hiding externals). */
size_t cal_prog_warning_count(const cal_prog *prog);
const err_rec *cal_prog_warning(const cal_prog *prog, size_t i);

/* A state for one thread; externals start at 0, no arguments. */
cal_state *cal_state_new(const cal_prog *prog, err_rec *err);
void cal_state_free(cal_state *st);

/* Forget cached variables (setting an external or the arguments does too). */
void cal_state_new_ray(cal_state *st);
void cal_state_set(cal_state *st, int ext, double value);
void cal_state_set_args(cal_state *st, const double *args, int nargs);
void cal_state_stats(const cal_state *st, cal_stats *out);

/* Call function handle fn with nargs >= its parameter count values. */
int cal_call(cal_state *st, int fn, const double *args, int nargs,
	double *result, err_rec *err);

/* Value of variable handle var (cached until the next ray). */
int cal_eval_var(cal_state *st, int var, double *result, err_rec *err);

/* Parse and evaluate one expression against prog in st (slow; for tests). */
int cal_eval_expr(const cal_prog *prog, cal_state *st, const char *text,
	double *result, err_rec *err);

#endif
