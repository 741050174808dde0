/* light.c: the light sampler (light.h). Sampling a triangle by area
 * makes the estimate's weight 1/d^2 at the shading point, unbounded next
 * to an emitter (a ceiling 2 cm above a lamp); sampling its spherical
 * projection uniformly (Arvo 1995, "Stratified sampling of spherical
 * triangles") makes it the constant solid angle, as Cycles and pbrt-v4
 * do. */
#include <math.h>

#include "bake_impl.h"
#include "envmap/warp.h"
#include "light.h"

/* Triangle v projected on the unit sphere around p: its vertices' unit
 * directions and its area (solid angle). */
struct spherical {
	struct em_vec3 a, b, c;
	double area, triple; /* triple: |a . (b x c)| */
};

/* x clamped into [lo, hi] (fmax and fmin are library calls here). */
static double clamp(double x, double lo, double hi)
{
	return x < lo ? lo : x > hi ? hi : x;
}

/* The unit part of x orthogonal to unit y (zero when x is along y). */
static struct em_vec3 orthogonal(struct em_vec3 x, struct em_vec3 y)
{
	struct em_vec3 o = em_vec3_sub(x, em_vec3_scale(y, em_vec3_dot(x, y)));
	return em_vec3_unit(&o) ? o : em_vec3(0, 0, 0);
}

void em_light_tri_prepare(const struct em_vec3 v[3], struct em_light_tri *t)
{
	for (int k = 0; k < 3; k++)
		t->v[k] = v[k];
	t->e1 = em_vec3_sub(v[1], v[0]);
	t->e2 = em_vec3_sub(v[2], v[0]);
	t->n = em_vec3_cross(t->e1, t->e2);
	t->nn = em_vec3_dot(t->n, t->n);
	struct em_vec3 e3 = em_vec3_sub(v[2], v[1]);
	t->l2max = fmax(em_vec3_dot(t->e1, t->e1),
			fmax(em_vec3_dot(t->e2, t->e2), em_vec3_dot(e3, e3)));
}

/* True when v seen from p is a spherical triangle of a solid angle that
 * direction sampling takes (light.h). The sampler and the pdf both ask
 * here, so the two always choose the same way. */
static bool spherical(struct em_vec3 p, const struct em_light_tri *t, struct spherical *s)
{
	/* farther from its plane than its longest edge, a triangle is taken
	 * by area, as Cycles does: 1/d^2 varies little over it, and on the
	 * lit room the variance was the same at a fifth less time */
	const struct em_vec3 *v = t->v;
	double dn = em_vec3_dot(t->n, em_vec3_sub(v[0], p));
	if (dn * dn >= t->l2max * t->nn)
		return false;
	s->a = em_vec3_sub(v[0], p);
	s->b = em_vec3_sub(v[1], p);
	s->c = em_vec3_sub(v[2], p);
	if (!em_vec3_unit(&s->a) || !em_vec3_unit(&s->b) || !em_vec3_unit(&s->c))
		return false;
	/* Van Oosterom and Strackee's formula: one atan2, accurate for
	 * small triangles too (Girard's angle sum is not) */
	s->triple = fabs(em_vec3_dot(s->a, em_vec3_cross(s->b, s->c)));
	double den = 1 + em_vec3_dot(s->a, s->b) + em_vec3_dot(s->b, s->c) +
		     em_vec3_dot(s->c, s->a);
	s->area = 2 * atan2(s->triple, den);
	return s->area >= EM_LIGHT_SPHERICAL_MIN && s->area <= EM_LIGHT_SPHERICAL_MAX;
}

/* Arvo's construction: u[0] picks the sub-triangle a b c' of area
 * u[0] * area (c' on the arc a c), u[1] the point on the arc b c'. */
static struct em_vec3 arvo(const struct spherical *s, const double u[2])
{
	/* the angle alpha at a, between the planes a b and a c: |(a x b) x
	 * (a x c)| is the triple product */
	struct em_vec3 nab = em_vec3_cross(s->a, s->b), nac = em_vec3_cross(s->a, s->c);
	double norm = em_vec3_len(nab) * em_vec3_len(nac);
	double ca = em_vec3_dot(nab, nac) / norm;
	double sa = s->triple / norm;
	/* sin and cos of A' - alpha */
	double sap, cap;
	em_warp_sincos(u[0] * s->area, &sap, &cap);
	double sn = sap * ca - cap * sa, cs = cap * ca + sap * sa;
	double k1 = cs - ca, k2 = sn + sa * em_vec3_dot(s->a, s->b);
	double q = ((k2 * cs - k1 * sn) * ca - k2) / ((k2 * sn + k1 * cs) * sa);
	q = clamp(q, -1, 1);
	struct em_vec3 cp = em_vec3_add(em_vec3_scale(s->a, q),
					em_vec3_scale(orthogonal(s->c, s->a), sqrt(1 - q * q)));
	double z = 1 - u[1] * (1 - em_vec3_dot(cp, s->b));
	z = clamp(z, -1, 1);
	return em_vec3_add(em_vec3_scale(s->b, z),
			   em_vec3_scale(orthogonal(cp, s->b), sqrt(1 - z * z)));
}

/* Barycentrics of v[1], v[2] where the ray from p along w meets v's
 * plane (Moller-Trumbore), clamped into the triangle against rounding;
 * false when there is none. */
static bool barycentric(struct em_vec3 p, const struct em_light_tri *t, struct em_vec3 w,
			double bary[2])
{
	struct em_vec3 s1 = em_vec3_cross(w, t->e2), sv = em_vec3_sub(p, t->v[0]);
	double div = em_vec3_dot(s1, t->e1);
	double b1 = em_vec3_dot(sv, s1) / div, b2 = em_vec3_dot(w, em_vec3_cross(sv, t->e1)) / div;
	if (!isfinite(b1) || !isfinite(b2))
		return false; /* w along the plane, or a degenerate construction */
	b1 = clamp(b1, 0, 1);
	b2 = clamp(b2, 0, 1);
	double sum = b1 + b2;
	bary[0] = sum > 1 ? b1 / sum : b1;
	bary[1] = sum > 1 ? b2 / sum : b2;
	return true;
}

static struct em_vec3 tri_point(const struct em_vec3 v[3], const double bary[2])
{
	return em_vec3_add(em_vec3_add(em_vec3_scale(v[0], 1 - bary[0] - bary[1]),
				       em_vec3_scale(v[1], bary[0])),
			   em_vec3_scale(v[2], bary[1]));
}

/* Uniform by area, per unit solid angle: d^2 / (cos * area) =
 * 2 |d|^3 / |n . d| with n the edges' cross product (twice the area). */
static double area_pdf(struct em_vec3 p, const struct em_light_tri *t, struct em_vec3 q)
{
	struct em_vec3 d = em_vec3_sub(q, p);
	double nd = fabs(em_vec3_dot(t->n, d)), d2 = em_vec3_dot(d, d);
	return nd > 0 ? 2 * d2 * sqrt(d2) / nd : 0;
}

bool em_light_tri_sample(struct em_vec3 p, const struct em_light_tri *v, const double u[2],
			 double bary[2], double *pdf)
{
	struct spherical s;
	if (spherical(p, v, &s)) {
		if (!barycentric(p, v, arvo(&s, u), bary))
			return false;
		*pdf = 1 / s.area;
		return true;
	}
	double r = sqrt(u[0]);
	double b[2] = { r * (1 - u[1]), r * u[1] };
	double pa = area_pdf(p, v, tri_point(v->v, b));
	if (!(pa > 0))
		return false;
	bary[0] = b[0];
	bary[1] = b[1];
	*pdf = pa;
	return true;
}

double em_light_tri_pdf(struct em_vec3 p, const struct em_light_tri *v, struct em_vec3 q)
{
	struct spherical s;
	return spherical(p, v, &s) ? 1 / s.area : area_pdf(p, v, q);
}

/* ---- the bake's emitters ---- */

/* The probability of picking light i: its share of the power. */
static double pick_probability(const struct em_bake *b, size_t i)
{
	return (b->light_cdf[i] - (i ? b->light_cdf[i - 1] : 0)) / b->light_power;
}

bool em_light_sample(const struct em_bake *b, struct em_vec3 p, double u_pick,
		     const double u[2], struct em_light_sample *s)
{
	if (!b->nlights)
		return false;
	/* the first light whose cumulative power exceeds u_pick's share */
	double x = u_pick * b->light_power;
	size_t lo = 0, hi = b->nlights - 1;
	while (lo < hi) {
		size_t mid = (lo + hi) / 2;
		if (b->light_cdf[mid] <= x)
			lo = mid + 1;
		else
			hi = mid;
	}
	double pdf;
	const struct em_light *l = &b->lights[lo];
	s->tri = l->tri;
	if (!em_light_tri_sample(p, &l->g, u, s->bary, &pdf))
		return false;
	s->q = tri_point(l->g.v, s->bary);
	s->pdf = pick_probability(b, lo) * pdf;
	return true;
}

double em_light_pdf(const struct em_bake *b, struct em_vec3 p, uint32_t tri, struct em_vec3 q)
{
	/* lights[] is in triangle order */
	size_t lo = 0, hi = b->nlights;
	while (lo < hi) {
		size_t mid = (lo + hi) / 2;
		if (b->lights[mid].tri < tri)
			lo = mid + 1;
		else
			hi = mid;
	}
	if (lo == b->nlights || b->lights[lo].tri != tri)
		return 0;
	return pick_probability(b, lo) * em_light_tri_pdf(p, &b->lights[lo].g, q);
}
