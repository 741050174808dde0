/* truth.c: reference shading by Monte Carlo (truth.h). Every sample's
 * directions come from qmc.h, so an estimate is a pure function of its
 * arguments: the same on any thread and in any shard of the indices. */
#include <string.h>

#include "envmap/dfg.h"
#include "envmap/num.h"
#include "envmap/qmc.h"
#include "envmap/truth.h"
#include "envmap/warp.h"

enum em_err em_mat_parse(const char *s, struct em_mat *out)
{
	struct em_mat m = { EM_MAT_MIRROR, 0.0, { 1.0, 1.0, 1.0 } };
	if (!s)
		return EM_ERR_INVALID;
	if (strcmp(s, "mirror") == 0) {
		m.kind = EM_MAT_MIRROR;
	} else if (strcmp(s, "lambert") == 0) {
		m.kind = EM_MAT_LAMBERT;
	} else if (strncmp(s, "ggx:", 4) == 0) {
		const char *p = s + 4, *e = p + strlen(p);
		double r;
		if (em_num_scan(p, e, &r) != e)
			return EM_ERR_INVALID;
		if (!(r >= 0.0 && r <= 1.0))
			return EM_ERR_RANGE;
		m.kind = EM_MAT_GGX;
		m.roughness = r;
	} else {
		return EM_ERR_INVALID;
	}
	*out = m;
	return EM_OK;
}

/* A GGX normal visible from v (tangent space, v.z > 0) with density
 * G1(v) max(0, v.h) D(h) / v.z (Heitz 2018, "Sampling the GGX
 * Distribution of Visible Normals"), which keeps the weight f n.l / pdf
 * = F G2 / G1 at most F: no fireflies at grazing views. */
static struct em_vec3 ggx_sample_vndf(struct em_vec3 v, double alpha, const double u[2])
{
	struct em_vec3 vh = em_vec3(alpha * v.x, alpha * v.y, v.z);
	em_vec3_unit(&vh);
	double lensq = vh.x * vh.x + vh.y * vh.y;
	struct em_vec3 t1 = lensq > 0.0 ? em_vec3_scale(em_vec3(-vh.y, vh.x, 0.0),
							1.0 / sqrt(lensq))
					: em_vec3(1.0, 0.0, 0.0);
	struct em_vec3 t2 = em_vec3_cross(vh, t1);
	double r = sqrt(u[0]), ph = 2.0 * EM_PI * u[1];
	double p1 = r * cos(ph), p2 = r * sin(ph), s = 0.5 * (1.0 + vh.z);
	p2 = (1.0 - s) * sqrt(fmax(0.0, 1.0 - p1 * p1)) + s * p2;
	struct em_vec3 nh = em_vec3_add(
		em_vec3_add(em_vec3_scale(t1, p1), em_vec3_scale(t2, p2)),
		em_vec3_scale(vh, sqrt(fmax(0.0, 1.0 - p1 * p1 - p2 * p2))));
	struct em_vec3 h = em_vec3(alpha * nh.x, alpha * nh.y, fmax(0.0, nh.z));
	if (!em_vec3_unit(&h))
		h = em_vec3(0.0, 0.0, 1.0);
	return h;
}

/* F G2 / G1(v) per channel for view v and light l about h (tangent
 * space): the microfacet BRDF D G2 F / (4 n.l n.v) times n.l over the
 * VNDF's pdf D G1(v) / (4 n.v), D cancelling. G2 / G1 from dfg.h's
 * visibility V = G2 / (4 n.l n.v) and G1(v) = 2 n.v / (n.v + sqrt(a^2 +
 * (1 - a^2) n.v^2)), the same Smith Lambda. 0 below the horizon. */
static double ggx_weight(struct em_vec3 v, struct em_vec3 l, struct em_vec3 h,
			 double alpha, const double f0[3], double w[3])
{
	double nov = v.z, nol = l.z, voh = em_vec3_dot(v, h);
	if (!(nol > 0.0) || !(voh > 0.0))
		return 0.0;
	double a2 = alpha * alpha;
	double g = 2.0 * nol * em_ggx_vis(nov, nol, alpha) *
		   (nov + sqrt(a2 + (1.0 - a2) * nov * nov));
	double fc = em_schlick_fc(voh);
	for (int k = 0; k < 3; k++)
		w[k] = g * (f0[k] * (1.0 - fc) + fc);
	return g;
}

void em_truth_shade(const struct em_mat *m, em_truth_radiance_fn f, const void *ctx,
		    struct em_vec3 p, struct em_vec3 n, struct em_vec3 wo,
		    uint64_t key, uint32_t index0, uint32_t spp, uint32_t dim0,
		    double out[3])
{
	double sum[3] = { 0.0, 0.0, 0.0 };
	out[0] = out[1] = out[2] = 0.0;
	if (spp == 0)
		return;
	struct em_vec3 t, bt;
	em_warp_frame(n, &t, &bt);
	struct em_vec3 v = em_vec3(em_vec3_dot(wo, t), em_vec3_dot(wo, bt), em_vec3_dot(wo, n));
	double alpha = m->roughness * m->roughness;
	struct em_vec3 r;
	if (m->kind == EM_MAT_MIRROR &&
	    !em_vec3_reflect(em_vec3_scale(wo, -1.0), n, &r))
		return;
	if (m->kind == EM_MAT_GGX && !(v.z > 0.0))
		return; /* seen from behind or edge-on: the BRDF is 0 */
	for (uint32_t i = 0; i < spp; i++) {
		uint32_t index = index0 + i;
		double u[2], L[3], w[3] = { 1.0, 1.0, 1.0 };
		if (m->kind == EM_MAT_MIRROR) {
			f(ctx, p, r, key, index, dim0, L);
		} else if (m->kind == EM_MAT_LAMBERT) {
			/* weight albedo / pi n.l / pdf = albedo, applied below */
			em_qmc_2d(key, index, dim0, u);
			f(ctx, p, em_warp_cosine(n, u), key, index, dim0 + EM_TRUTH_DIMS, L);
		} else {
			em_qmc_2d(key, index, dim0, u);
			struct em_vec3 h = ggx_sample_vndf(v, alpha, u);
			struct em_vec3 l = em_vec3_sub(em_vec3_scale(h, 2.0 * em_vec3_dot(v, h)), v);
			if (ggx_weight(v, l, h, alpha, m->color, w) == 0.0)
				continue;
			f(ctx, p, em_warp_to_world(t, bt, n, l.x, l.y, l.z), key, index,
			  dim0 + EM_TRUTH_DIMS, L);
		}
		for (int k = 0; k < 3; k++)
			sum[k] += w[k] * L[k];
	}
	/* mirror and lambert: the colour is a constant factor */
	for (int k = 0; k < 3; k++)
		out[k] = sum[k] / spp * (m->kind == EM_MAT_GGX ? 1.0 : m->color[k]);
}
