/* dfg.c: the split-sum DFG table (dfg.h), by importance sampling GGX half
 * vectors as cmgen's DFV. */
#include <math.h>

#include "envmap/dfg.h"
#include "envmap/prefilter.h"

void em_dfg(double nov, double r, bool multiscatter, int samples, double out[2])
{
	double a = r * r, x = 0.0, y = 0.0;
	/* v in the xz plane: only n.v matters */
	double vx = sqrt(fmax(0.0, 1.0 - nov * nov)), vz = nov;
	for (int i = 0; i < samples; i++) {
		double u1, u2;
		em_hammersley((uint32_t)i, (uint32_t)samples, &u1, &u2);
		struct em_vec3 h = em_ggx_sample_h(u1, u2, a);
		double voh = vx * h.x + vz * h.z;
		double nol = 2.0 * voh * h.z - vz; /* l = 2 (v.h) h - v */
		if (nol <= 0.0 || voh <= 0.0)
			continue;
		/* f n.l / pdf(l), pdf(l) = D(h) n.h / (4 v.h), over 4 */
		double v = em_ggx_vis(nov, nol, a) * nol * voh / h.z;
		double fc = em_schlick_fc(voh);
		x += v * (multiscatter ? fc : 1.0 - fc);
		y += multiscatter ? v : v * fc;
	}
	out[0] = 4.0 * x / samples;
	out[1] = 4.0 * y / samples;
}

enum em_err em_dfg_table(int size, bool multiscatter, int samples,
			 struct em_image *out)
{
	if (size < 1 || size > 4096)
		return EM_ERR_RANGE;
	enum em_err e = em_image_init(out, size, size, 0);
	if (e != EM_OK)
		return e;
	#pragma omp parallel for schedule(dynamic, 1)
	for (int row = 0; row < size; row++)
		for (int col = 0; col < size; col++) {
			double v[2];
			em_dfg((col + 0.5) / size, 1.0 - (row + 0.5) / size,
			       multiscatter, samples, v);
			float *t = em_image_at(out, col, row);
			t[0] = (float)v[0];
			t[1] = (float)v[1];
			t[2] = 0.0f;
			t[3] = 1.0f;
		}
	return EM_OK;
}
