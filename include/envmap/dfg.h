/* dfg.h: the split-sum DFG table (Karis 2013): the specular BRDF's
 * directional albedo as two terms of the Fresnel reflectance at normal
 * incidence f0, for GGX with the height-correlated Smith visibility
 * (Heitz 2014) and Schlick's Fresnel, as Filament's cmgen computes it.
 *
 * Single scattering: Er = f0 x + y (x the scale, y the bias; f90 = 1).
 * Multiple scattering (cmgen --ibl-dfg-multiscatter, Filament's DFG1 and
 * DFG2): x = int Fc f, y = int f (Fc = (1 - v.h)^5, f the BRDF without
 * Fresnel times n.l), so that Er = mix(x, y, f0) and the energy
 * compensation is 1 + f0 (1 / y - 1). */
#ifndef ENVMAP_DFG_H
#define ENVMAP_DFG_H

#include <math.h>
#include <stdbool.h>

#include "envmap/err.h"
#include "envmap/image.h"

/* The BRDF's terms besides D (prefilter.h's em_ggx_d), the one copy of
 * each: em_dfg integrates them, truth.h shades with them. */

/* Height-correlated Smith visibility G / (4 n.l n.v) (Heitz 2014) at
 * alpha a, for n.v = nov and n.l = nol in (0, 1]. */
static inline double em_ggx_vis(double nov, double nol, double a)
{
	double a2 = a * a;
	double gl = nov * sqrt((nol - nol * a2) * nol + a2);
	double gv = nol * sqrt((nov - nov * a2) * nov + a2);
	return 0.5 / (gv + gl);
}

/* Schlick's Fresnel weight Fc = (1 - v.h)^5: F = f0 (1 - Fc) + f90 Fc,
 * f90 = 1 here. */
static inline double em_schlick_fc(double voh)
{
	return pow(1.0 - voh, 5.0);
}

/* Light directions per texel by default (cmgen uses 1024); within 2e-3
 * of a brute-force quadrature (tests/test_dfg.c). */
#define EM_DFG_SAMPLES 4096

/* out[0], out[1] (x, y above) at n.v = nov (0..1) and perceptual
 * roughness r (0..1, alpha = r^2), by importance sampling the GGX half
 * vectors of a Hammersley set of `samples`. */
void em_dfg(double nov, double r, bool multiscatter, int samples, double out[2]);

/* The table as an image (allocated here, size x size, released with
 * em_image_release): texel (x, y) holds (x, y of em_dfg, 0, 1) at
 * n.v = (x + 1/2) / size to the right and roughness = 1 - (y + 1/2) / size,
 * rough at the top (row 0) as cmgen's images; uploaded bottom row first
 * (OpenGL's order) it is sampled at (n.v, roughness). Threads over rows.
 * EM_ERR_RANGE (size outside 1..4096), EM_ERR_NOMEM. */
enum em_err em_dfg_table(int size, bool multiscatter, int samples,
			 struct em_image *out);

#endif
