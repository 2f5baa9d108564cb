/*
 * cal_lib.c -- built-in functions, the preloaded library, rand and the
 * noise functions, all with the values Radiance 6.1a gives.
 */
#include "cal_int.h"

#include <math.h>
#include <string.h>

const cal_builtin_info cal_builtins[] = {
	{ "if", 3, 3, CAL_FN_IF, 0 },
	{ "select", 2, -1, CAL_FN_SELECT, 0 },
	{ "min", 1, -1, CAL_FN_MIN, 0 },
	{ "max", 1, -1, CAL_FN_MAX, 0 },
	{ "sqrt", 1, 1, CAL_FN_SQRT, 0 },
	{ "exp", 1, 1, CAL_FN_EXP, 0 },
	{ "log", 1, 1, CAL_FN_LOG, 0 },
	{ "log10", 1, 1, CAL_FN_LOG10, 0 },
	{ "sin", 1, 1, CAL_FN_SIN, 0 },
	{ "cos", 1, 1, CAL_FN_COS, 0 },
	{ "tan", 1, 1, CAL_FN_TAN, 0 },
	{ "asin", 1, 1, CAL_FN_ASIN, 0 },
	{ "acos", 1, 1, CAL_FN_ACOS, 0 },
	{ "atan", 1, 1, CAL_FN_ATAN, 0 },
	{ "atan2", 2, 2, CAL_FN_ATAN2, 0 },
	{ "floor", 1, 1, CAL_FN_FLOOR, 0 },
	{ "ceil", 1, 1, CAL_FN_CEIL, 0 },
	{ "rand", 1, 1, CAL_FN_RAND, 0 },
	{ "erf", 1, 1, CAL_FN_ERF, 0 },
	{ "erfc", 1, 1, CAL_FN_ERFC, 0 },
	{ "noise3", 3, 3, CAL_FN_NOISE3, 0 },
	{ "noise3x", 3, 3, CAL_FN_NOISE3X, 0 },
	{ "noise3y", 3, 3, CAL_FN_NOISE3Y, 0 },
	{ "noise3z", 3, 3, CAL_FN_NOISE3Z, 0 },
	{ "fnoise3", 3, 3, CAL_FN_FNOISE3, 0 },
	{ "arg", 1, 1, CAL_FN_ARG, 1 },
	{ NULL, 0, 0, 0, 0 }
};

const cal_builtin_info *
cal_builtin_find(const char *name)
{
	int i;

	for (i = 0; cal_builtins[i].name != NULL; i++)
		if (strcmp(cal_builtins[i].name, name) == 0)
			return &cal_builtins[i];
	return NULL;
}

const char *const cal_ray_var_names[] = {
	"Dx", "Dy", "Dz", "Nx", "Ny", "Nz", "Px", "Py", "Pz", "Rdot",
	"NxP", "NyP", "NzP", "RdotP", "CrP", "CgP", "CbP", "T", "S", NULL
};

/*
 * The library every program starts with: what Radiance's rayinit.cal
 * defines, with its values.  Truth values follow if(): a value > 0 is
 * true; not() returns -1 or 1.  Later definitions replace these.  Names
 * with a context mark are helpers no user file can clash with by accident.
 */
const char cal_library_text[] =
	"PI : 3.14159265358979323846;\n"
	"DEGREE : PI/180;\n"
	"FTINY : 1e-7;\n"
	"and(a, b) : if(a, b, a);\n"
	"or(a, b) : if(a, a, b);\n"
	"not(a) : if(a, -1, 1);\n"
	"xor(a, b) : if(a, not(b), b);\n"
	"abs(x) : max(x, -x);\n"
	"sgn(x) : if(x, 1, if(-x, -1, 0));\n"
	"sq(x) : x*x;\n"
	"bound(lo, x, hi) : if(lo - x, lo, if(x - hi, hi, x));\n"
	"inside(lo, x, hi) : and(x - lo, hi - x);\n"
	"frac(x) : x - floor(x);\n"
	"mod(n, d) : n - floor(n/d)*d;\n"
	/* a triangle wave of period 2d: 0 at n = 0, d at n = d */
	"tri(n, d) : abs(d - mod(n - d, 2*d));\n"
	"linterp(t, p0, p1) : (1 - t)*p0 + t*p1;\n"
	/* the filters of colour functions and patterns */
	"noop(v) : v;\n"
	"clip(v) : bound(0, v, 1);\n"
	"noneg(v) : max(v, 0);\n"
	"red(r, g, b) : noneg(r);\n"
	"green(r, g, b) : noneg(g);\n"
	"blue(r, g, b) : noneg(b);\n"
	"grey(r, g, b) : noneg(.265074126*r + .670114631*g + .064811243*b);\n"
	"clip_r(r, g, b) : clip(r);\n"
	"clip_g(r, g, b) : clip(g);\n"
	"clip_b(r, g, b) : clip(b);\n"
	"clipgrey(r, g, b) : min(grey(r, g, b), 1);\n"
	/* the capitalised forms never raise a compute error, except Exp of
	   more than about 709, which overflows as in Radiance */
	"Acos(x) : acos(bound(-1, x, 1));\n"
	"Asin(x) : asin(bound(-1, x, 1));\n"
	"Atan2(y, x) : if(x*x + y*y, atan2(y, x), 0);\n"
	"Exp(x) : if(-100 - x, 0, exp(x));\n"
	"Sqrt(x) : if(x, sqrt(x), 0);\n"
	/* vectors are functions of the component number 1, 2, 3 */
	"dot(v1, v2) : v1(1)*v2(1) + v1(2)*v2(2) + v1(3)*v2(3);\n"
	"cross(i, v1, v2) : select(i, v1(2)*v2(3) - v1(3)*v2(2),\n"
	"	v1(3)*v2(1) - v1(1)*v2(3), v1(1)*v2(2) - v1(2)*v2(1));\n"
	"D(i) = select(i, Dx, Dy, Dz);\n"
	"N(i) = select(i, Nx, Ny, Nz);\n"
	"P(i) = select(i, Px, Py, Pz);\n"
	/* curves: value p1 (at t 0) to p2 (at 1) with end slopes r1 and r2 */
	"hermite(p1, p2, r1, r2, t) : p1*(1 + t*t*(2*t - 3)) + p2*t*t*(3 - 2*t)\n"
	"	+ r1*t*(1 - t)*(1 - t) + r2*t*t*(t - 1);\n"
	"bezier(p1, p2, p3, p4, t) : p1*(1 - t)*(1 - t)*(1 - t)\n"
	"	+ 3*t*(1 - t)*(p2*(1 - t) + p3*t) + p4*t*t*t;\n"
	/* the uniform cubic B-spline segment between p1 and p2 */
	"bspline(p0, p1, p2, p3, t) : (p0*(1 - t)*(1 - t)*(1 - t)\n"
	"	+ p1*(4 - 6*t*t + 3*t*t*t) + p2*(1 + 3*t*(1 + t - t*t))\n"
	"	+ p3*t*t*t)/6;\n"
	/* near at distance 0, towards far as 1/(1 + d^2), far from 16 on */
	"fade(near, far, d) : far + if(16 - d, (near - far)/(1 + d*d), 0);\n"
	"noise3a(x, y, z) : noise3x(x, y, z);\n"
	"noise3b(x, y, z) : noise3y(x, y, z);\n"
	"noise3c(x, y, z) : noise3z(x, y, z);\n"
	"noise3d(i, x, y, z) : select(i, noise3x(x, y, z), noise3y(x, y, z),\n"
	"	noise3z(x, y, z));\n"
	/* octaves of noise at scales s, 2s, .. up to 1 */
	"turbulence(x, y, z, s) : if(s - 1.01, 0,\n"
	"	abs(s*noise3(x/s, y/s, z/s)) + turbulence(x, y, z, 2*s));\n"
	"turbulencex(x, y, z, s) : if(s - 1.01, 0, sgn(noise3(x/s, y/s, z/s))\n"
	"	*noise3x(x/s, y/s, z/s) + turbulencex(x, y, z, 2*s));\n"
	"turbulencey(x, y, z, s) : if(s - 1.01, 0, sgn(noise3(x/s, y/s, z/s))\n"
	"	*noise3y(x/s, y/s, z/s) + turbulencey(x, y, z, 2*s));\n"
	"turbulencez(x, y, z, s) : if(s - 1.01, 0, sgn(noise3(x/s, y/s, z/s))\n"
	"	*noise3z(x/s, y/s, z/s) + turbulencez(x, y, z, 2*s));\n"
	/* the standard normal quantile of p in (0, 1): the rational
	   approximation of Abramowitz and Stegun 26.2.23 */
	"unif2norm(p) : if(.5 - p, -quantile`lib(p), quantile`lib(1 - p));\n"
	"quantile`lib(q) : normtail`lib(sqrt(-2*log(q)));\n"
	"normtail`lib(w) : w - (2.515517 + w*(.802853 + w*.010328))\n"
	"	/(1 + w*(1.432788 + w*(.189269 + w*.001308)));\n"
	"nrand(x) = unif2norm(rand(x));\n"
	/* (U, V): planar surface coordinates, U across the projected z axis */
	"nxy`lib = Nx*Nx + Ny*Ny;\n"
	"U = if(nxy`lib - FTINY, (Py*Nx - Px*Ny)/nxy`lib, Px);\n"
	"V = if(nxy`lib - FTINY, Pz - Nz*(Px*Nx + Py*Ny)/nxy`lib, Py);\n"
	/* the local frame of *func materials: z the perturbed normal, y
	   across the last three real arguments (an up vector) and it, x = y
	   cross z; (Ldx, Ldy, Ldz) a world direction in that frame */
	"upx`lib = arg(AC - 2); upy`lib = arg(AC - 1); upz`lib = arg(AC);\n"
	"yx`lib = upy`lib*NzP - upz`lib*NyP;\n"
	"yy`lib = upz`lib*NxP - upx`lib*NzP;\n"
	"yz`lib = upx`lib*NyP - upy`lib*NxP;\n"
	"ylen`lib = sqrt(yx`lib*yx`lib + yy`lib*yy`lib + yz`lib*yz`lib);\n"
	"Ldx(dx, dy, dz) = (dx*(NyP*yz`lib - NzP*yy`lib) + dy*(NzP*yx`lib\n"
	"	- NxP*yz`lib) + dz*(NxP*yy`lib - NyP*yx`lib))/ylen`lib;\n"
	"Ldy(dx, dy, dz) = (dx*yx`lib + dy*yy`lib + dz*yz`lib)/ylen`lib;\n"
	"Ldz(dx, dy, dz) = dx*NxP + dy*NyP + dz*NzP;\n"
	"Idx = Ldx(-Dx, -Dy, -Dz);\n"
	"Idy = Ldy(-Dx, -Dy, -Dz);\n"
	"Idz = RdotP;\n"
	"AC = arg(0);\n"
	"A1 = arg(1); A2 = arg(2); A3 = arg(3); A4 = arg(4); A5 = arg(5);\n"
	"A6 = arg(6); A7 = arg(7); A8 = arg(8); A9 = arg(9); A10 = arg(10);\n"
	"A11 = arg(11); A12 = arg(12); A13 = arg(13); A14 = arg(14);\n"
	"A15 = arg(15); A16 = arg(16); A17 = arg(17); A18 = arg(18);\n"
	"A19 = arg(19); A20 = arg(20); A21 = arg(21); A22 = arg(22);\n"
	"A23 = arg(23); A24 = arg(24);\n";

/*
 * Radiance's rand(x): the fractional part of 1e5 over a number that x
 * scrambles into [pi/4, 1 + pi/4).  Not finite for |x| beyond about 1e154
 * (x*x overflows and the divisor rounds to 0): the caller reports that.
 */
double
cal_rand(double x)
{
	double q;

	x *= 1.0 / (1.0 + x * x) + 2.71828182845904;
	q = 1e5 / (x + (0.785398163397447 - floor(x)));
	return q - floor(q);
}

/*
 * Perlin's improved noise (Perlin 2002, "Improving noise"), as Radiance's
 * noise3: his published permutation of 0..255, the 12 cube-edge gradients
 * (four repeated to make 16) and the quintic fade.
 */
static const unsigned char perlin_perm[256] = {
	151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225,
	140, 36, 103, 30, 69, 142, 8, 99, 37, 240, 21, 10, 23, 190, 6, 148,
	247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219, 203, 117, 35, 11, 32,
	57, 177, 33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175,
	74, 165, 71, 134, 139, 48, 27, 166, 77, 146, 158, 231, 83, 111, 229, 122,
	60, 211, 133, 230, 220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54,
	65, 25, 63, 161, 1, 216, 80, 73, 209, 76, 132, 187, 208, 89, 18, 169,
	200, 196, 135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173, 186, 3, 64,
	52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212,
	207, 206, 59, 227, 47, 16, 58, 17, 182, 189, 28, 42, 223, 183, 170, 213,
	119, 248, 152, 2, 44, 154, 163, 70, 221, 153, 101, 155, 167, 43, 172, 9,
	129, 22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232, 178, 185, 112, 104,
	218, 246, 97, 228, 251, 34, 242, 193, 238, 210, 144, 12, 191, 179, 162, 241,
	81, 51, 145, 235, 249, 14, 239, 107, 49, 192, 214, 31, 181, 199, 106, 157,
	184, 84, 204, 176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93,
	222, 114, 67, 29, 24, 72, 243, 141, 128, 195, 78, 66, 215, 61, 156, 180
};

static const signed char perlin_grad[16][3] = {
	{ 1, 1, 0 }, { -1, 1, 0 }, { 1, -1, 0 }, { -1, -1, 0 },
	{ 1, 0, 1 }, { -1, 0, 1 }, { 1, 0, -1 }, { -1, 0, -1 },
	{ 0, 1, 1 }, { 0, -1, 1 }, { 0, 1, -1 }, { 0, -1, -1 },
	{ 1, 1, 0 }, { 0, -1, 1 }, { -1, 1, 0 }, { 0, -1, -1 }
};

/* Gradient of lattice corner (i, j, k) (each 0..256) dotted with (x, y, z). */
static double
corner(int i, int j, int k, double x, double y, double z)
{
	int h = perlin_perm[(perlin_perm[(perlin_perm[i & 255] + j) & 255] + k) & 255];
	const signed char *g = perlin_grad[h & 15];

	return g[0] * x + g[1] * y + g[2] * z;
}

static double
fade5(double t)
{
	return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

static double
lerp(double t, double a, double b)
{
	return a + t * (b - a);
}

/*
 * noise3(x, y, z) in about [-1, 1], 0 on the integer lattice, period 256.
 * The cell is the integer part less one below 0 (so a negative integer
 * coordinate sits at the top of the cell below it, as in Radiance); the
 * caller keeps |x|, |y|, |z| below 2^31.
 */
double
cal_noise3(double x, double y, double z)
{
	double cx = trunc(x) - (x < 0), cy = trunc(y) - (y < 0);
	double cz = trunc(z) - (z < 0);
	int i = (int)((long long)cx & 255), j = (int)((long long)cy & 255);
	int k = (int)((long long)cz & 255);
	double u, v, w;

	x -= cx;
	y -= cy;
	z -= cz;
	u = fade5(x);
	v = fade5(y);
	w = fade5(z);
	return lerp(w,
		lerp(v, lerp(u, corner(i, j, k, x, y, z),
				corner(i + 1, j, k, x - 1, y, z)),
			lerp(u, corner(i, j + 1, k, x, y - 1, z),
				corner(i + 1, j + 1, k, x - 1, y - 1, z))),
		lerp(v, lerp(u, corner(i, j, k + 1, x, y, z - 1),
				corner(i + 1, j, k + 1, x - 1, y, z - 1)),
			lerp(u, corner(i, j + 1, k + 1, x, y - 1, z - 1),
				corner(i + 1, j + 1, k + 1, x - 1, y - 1, z - 1))));
}

/* Radiance's step for the noise gradients and the fractal's finest cell. */
#define NOISE_STEP 0.0005

/* noise3x/y/z: Radiance's backward difference of noise3 along one axis. */
double
cal_noise3_partial(double x, double y, double z, int axis)
{
	double f = cal_noise3(x, y, z);
	double b = cal_noise3(x - (axis == 0) * NOISE_STEP,
		y - (axis == 1) * NOISE_STEP, z - (axis == 2) * NOISE_STEP);

	return (f - b) / NOISE_STEP;
}

/*
 * The integer hash of Radiance's fractal noise, in (-1, 1]: a cubic in the
 * seed modulo 2^31 (in 64 bits, as a long on the platforms Radiance is
 * built for), of the lattice point's weighted sum 17x + 23y + 29z.
 */
static double
lattice_rand(const int64_t v[3])
{
	uint64_t s = (uint64_t)(17 * v[0] + 23 * v[1] + 29 * v[2]);

	s ^= s << 13;
	s = (s * (s * s * 15731u + 789221u) + 1376312589u) & 0x7fffffffu;
	return 1.0 - (double)s / 1073741824.0;
}

/*
 * fnoise3: midpoint-displacement fractal noise.  The unit cube (in steps
 * of NOISE_STEP) around the point starts with hashed corner values; each
 * pass halves the cube towards the point, the new corners being the means
 * of the old ones they lie between (8 for the centre, 4 for a face, 2 for
 * an edge) displaced by a hash scaled with the cube's size, until the
 * cube is one step; its corners' mean is the value.
 */
double
cal_fnoise3(double x, double y, double z)
{
	const double p[3] = { x, y, z };
	int64_t s = (int64_t)(1.0 / NOISE_STEP), t[3], lo[3], v[3];
	double val[8];
	int a, c;

	for (a = 0; a < 3; a++) {
		t[a] = (int64_t)(s * p[a]);
		lo[a] = (int64_t)(s * floor(p[a]));
	}
	for (c = 0; c < 8; c++) {
		for (a = 0; a < 3; a++)
			v[a] = lo[a] + ((c >> a & 1) ? s : 0);
		val[c] = lattice_rand(v);
	}
	for (;;) {
		double old[8], mean = 0.0, kick;
		int side = 0;

		for (c = 0; c < 8; c++)
			mean += val[c];
		mean *= 0.125;
		if ((s >>= 1) == 0)
			return mean;
		kick = (double)s * NOISE_STEP;
		for (a = 0; a < 3; a++)
			if (t[a] > lo[a] + s)
				side |= 1 << a;
		memcpy(old, val, sizeof old);
		/* along axis a, corner c of the new cube lies in the middle of
		   the old one when bit a of c differs from bit a of side, else
		   on the old cube's face on the point's side */
		for (c = 0; c < 8; c++) {
			int mid = c ^ side, n = 0, m;
			double sum = 0.0;

			if (mid == 0)
				continue;      /* the old corner the cube keeps */
			for (m = 0; m < 8; m++)
				if (((m ^ side) & ~mid & 7) == 0) {
					sum += old[m];
					n++;
				}
			for (a = 0; a < 3; a++)
				v[a] = lo[a] + ((mid >> a & 1) ? s :
					(side >> a & 1) ? 2 * s : 0);
			val[c] = sum / n + kick * lattice_rand(v);
		}
		for (a = 0; a < 3; a++)
			if (side >> a & 1)
				lo[a] += s;
	}
}
