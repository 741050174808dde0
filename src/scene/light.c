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
	t->centre = em_vec3_scale(em_vec3_add(em_vec3_add(v[0], v[1]), v[2]), 1.0 / 3);
}

/* The unit directions from p to v's vertices when p is near v, nearer
 * its plane than its longest edge; false when not (or p is a vertex).
 * Farther, a triangle is taken by area, as Cycles does: 1/d^2 varies
 * little over it, and on the lit room the variance was the same at a
 * fifth less time. */
static bool nearby(struct em_vec3 p, const struct em_light_tri *t, struct spherical *s)
{
	const struct em_vec3 *v = t->v;
	double dn = em_vec3_dot(t->n, em_vec3_sub(v[0], p));
	if (dn * dn >= t->l2max * t->nn)
		return false;
	s->a = em_vec3_sub(v[0], p);
	s->b = em_vec3_sub(v[1], p);
	s->c = em_vec3_sub(v[2], p);
	return em_vec3_unit(&s->a) && em_vec3_unit(&s->b) && em_vec3_unit(&s->c);
}

/* Of a near triangle s: whether its solid angle (set here) is one that
 * direction sampling takes (light.h). The sampler and the pdf both ask
 * here, so the two always choose the same way. */
/* The solid angle of the spherical triangle of unit a, b, c, and in
 * *triple |a . (b x c)|: Van Oosterom and Strackee's formula, one atan2,
 * accurate for small triangles too (Girard's angle sum is not). */
static double solid_angle(struct em_vec3 a, struct em_vec3 b, struct em_vec3 c, double *triple)
{
	*triple = fabs(em_vec3_dot(a, em_vec3_cross(b, c)));
	double den = 1 + em_vec3_dot(a, b) + em_vec3_dot(b, c) + em_vec3_dot(c, a);
	return 2 * em_warp_atan2(*triple, den);
}

static bool by_direction(struct spherical *s)
{
	s->area = solid_angle(s->a, s->b, s->c, &s->triple);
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

/* ---- the cosine at p (pbrt-v4's warp product sampling) ---- */

/* Next to an emitter the receiver's cosine varies most over the light:
 * seen from a ceiling 2 cm above a lamp, the lamp fills the lower
 * hemisphere from the nadir (cosine 1) to the horizon (0), and uniform
 * directions would mostly land where it is small. So arvo()'s square is
 * first warped by a bilinear density with the cosine at the corners it
 * maps to: (0,0) and (1,0) to b, (0,1) to a, (1,1) to c (pbrt-v4,
 * Triangle::Sample). The floor keeps every part of the triangle
 * reachable; below the horizon it is the caller's to refuse. */
static void cos_weights(const struct spherical *s, struct em_vec3 n, double w[4])
{
	double cb = em_vec3_dot(n, s->b), ca = em_vec3_dot(n, s->a), cc = em_vec3_dot(n, s->c);
	w[0] = w[1] = cb > 0.01 ? cb : 0.01;
	w[2] = ca > 0.01 ? ca : 0.01;
	w[3] = cc > 0.01 ? cc : 0.01;
}

static double lerp(double t, double a, double b)
{
	return (1 - t) * a + t * b;
}

/* x in [0, 1) with density proportional to lerp(x, a, b), a, b > 0: the
 * inverse of its cdf, in the form without cancellation. */
static double sample_linear(double u, double a, double b)
{
	double x = u * (a + b) / (a + sqrt(lerp(u, a * a, b * b)));
	return x < 0x1.fffffffffffffp-1 ? x : 0x1.fffffffffffffp-1;
}

static double bilinear_pdf(const double p[2], const double w[4])
{
	return 4 * ((1 - p[0]) * (1 - p[1]) * w[0] + p[0] * (1 - p[1]) * w[1] +
		    (1 - p[0]) * p[1] * w[2] + p[0] * p[1] * w[3]) /
	       (w[0] + w[1] + w[2] + w[3]);
}

/* u warped to the bilinear density w: its marginal in y, then x given y. */
static void sample_bilinear(const double u[2], const double w[4], double p[2])
{
	p[1] = sample_linear(u[1], w[0] + w[1], w[2] + w[3]);
	p[0] = sample_linear(u[0], lerp(p[1], w[0], w[2]), lerp(p[1], w[1], w[3]));
}

/* The point of arvo()'s square that gives unit direction w (pbrt-v4's
 * InvertSphericalTriangleSample): c' where the arc b w meets a c, then
 * the sub-triangle a b c' as a share of the whole, and w's place along
 * the arc b c'. */
static void arvo_invert(const struct spherical *s, struct em_vec3 w, double u[2])
{
	u[0] = u[1] = 0;
	struct em_vec3 cp = em_vec3_cross(em_vec3_cross(s->b, w), em_vec3_cross(s->c, s->a));
	if (!em_vec3_unit(&cp))
		return; /* w is b: every u[0] gives it, at u[1] = 0 */
	if (em_vec3_dot(cp, em_vec3_add(s->a, s->c)) < 0)
		cp = em_vec3_scale(cp, -1.0);
	/* the sub-triangle's area (pbrt's angle sum needs a cut-off) */
	double cpb = em_vec3_dot(cp, s->b), triple;
	u[0] = clamp(solid_angle(s->a, s->b, cp, &triple) / s->area, 0, 1);
	u[1] = 1 - cpb > 0 ? clamp((1 - em_vec3_dot(w, s->b)) / (1 - cpb), 0, 1) : 0;
}

static bool nonzero(struct em_vec3 n)
{
	return n.x != 0 || n.y != 0 || n.z != 0;
}

/* ---- the unshadowed part in closed form ---- */

/* Whether p sees all of v's spherical triangle s above both planes, the
 * shading normal's and the geometric normal's (ng zero: the first only):
 * then the light's unshadowed irradiance has a closed form. */
static bool above(const struct spherical *s, struct em_vec3 n, struct em_vec3 ng)
{
	return em_vec3_dot(n, s->a) > 0 && em_vec3_dot(n, s->b) > 0 && em_vec3_dot(n, s->c) > 0 &&
	       em_vec3_dot(ng, s->a) >= 0 && em_vec3_dot(ng, s->b) >= 0 &&
	       em_vec3_dot(ng, s->c) >= 0;
}

/* The integral of n . w over s, wholly above n's plane: Lambert's polygon
 * formula, half the sum over the edges of the angle each subtends times
 * n . the unit normal of its great circle. */
static double projected_solid_angle(const struct spherical *s, struct em_vec3 n)
{
	const struct em_vec3 *v[3] = { &s->a, &s->b, &s->c };
	double e = 0;
	for (int i = 0; i < 3; i++) {
		struct em_vec3 g = em_vec3_cross(*v[i], *v[(i + 1) % 3]);
		double len = em_vec3_len(g);
		if (len > 0)
			e += em_warp_atan2(len, em_vec3_dot(*v[i], *v[(i + 1) % 3])) *
			     em_vec3_dot(n, g) / len;
	}
	return fabs(e) / 2;
}

/* em_light_tri_sample, with v's near directions s from p already found
 * (near s true) or not (near_known false: found here). */
static bool sample_tri(struct em_vec3 p, struct em_vec3 n, const struct em_light_tri *v,
		       struct spherical *s, bool near_known, bool is_near, const double u[2],
		       double bary[2], double *pdf)
{
	if (!near_known)
		is_near = nearby(p, v, s);
	if (is_near && by_direction(s)) {
		double uw[2] = { u[0], u[1] }, pw = 1, w[4];
		if (nonzero(n)) {
			cos_weights(s, n, w);
			sample_bilinear(u, w, uw);
			pw = bilinear_pdf(uw, w);
		}
		if (!barycentric(p, v, arvo(s, uw), bary))
			return false;
		*pdf = pw / s->area;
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

bool em_light_tri_sample(struct em_vec3 p, struct em_vec3 n, const struct em_light_tri *v,
			 const double u[2], double bary[2], double *pdf)
{
	struct spherical s;
	return sample_tri(p, n, v, &s, false, false, u, bary, pdf);
}

/* em_light_tri_pdf, with v's near directions s as in sample_tri. */
static double tri_pdf(struct em_vec3 p, struct em_vec3 n, const struct em_light_tri *v,
		      struct spherical *s, bool near_known, bool is_near, struct em_vec3 q)
{
	if (!near_known)
		is_near = nearby(p, v, s);
	if (!is_near || !by_direction(s))
		return area_pdf(p, v, q);
	if (!nonzero(n))
		return 1 / s->area;
	double w[4], uw[2];
	struct em_vec3 d = em_vec3_sub(q, p);
	if (!em_vec3_unit(&d))
		return 0;
	cos_weights(s, n, w);
	arvo_invert(s, d, uw);
	return bilinear_pdf(uw, w) / s->area;
}

double em_light_tri_pdf(struct em_vec3 p, struct em_vec3 n, const struct em_light_tri *v,
			struct em_vec3 q)
{
	struct spherical s;
	return tri_pdf(p, n, v, &s, false, false, q);
}

double em_light_tri_psa(struct em_vec3 p, struct em_vec3 n, struct em_vec3 ng,
			const struct em_light_tri *v)
{
	struct spherical s;
	return nearby(p, v, &s) && above(&s, n, ng) ? projected_solid_angle(&s, n) : 0;
}

/* ---- the bake's emitters ---- */

/* The probability of picking light i: its share of the power. */
static double pick_probability(const struct em_bake *b, size_t i)
{
	return (b->light_cdf[i] - (i ? b->light_cdf[i - 1] : 0)) / b->light_power;
}


/* The light of triangle tri (lights[] is in triangle order), or NULL. */
static const struct em_light *find(const struct em_bake *b, uint32_t tri, size_t *index)
{
	size_t lo = 0, hi = b->nlights;
	while (lo < hi) {
		size_t mid = (lo + hi) / 2;
		if (b->lights[mid].tri < tri)
			lo = mid + 1;
		else
			hi = mid;
	}
	*index = lo;
	return lo < b->nlights && b->lights[lo].tri == tri ? &b->lights[lo] : NULL;
}

/* Whether light l has its closed form at p (normals n, ng): both the
 * sampler and the hit weight ask here, so that they always agree. The
 * cheap tests first; *near_known says whether s got l's directions from
 * p (then *is_near, as nearby() says). */
static bool closed_at(const struct em_bake *b, const struct em_light *l, struct em_vec3 p,
		      struct em_vec3 n, struct em_vec3 ng, struct spherical *s, bool *near_known,
		      bool *is_near)
{
	struct em_vec3 d = em_vec3_sub(l->g.centre, p);
	*near_known = b->nlights <= EM_LIGHT_CLOSED_MAX && l->uniform &&
		      em_vec3_dot(d, d) < EM_LIGHT_CLOSED_REACH * EM_LIGHT_CLOSED_REACH * l->g.l2max;
	if (!*near_known)
		return false;
	*is_near = nearby(p, &l->g, s);
	return *is_near && above(s, n, ng);
}

bool em_light_sample(const struct em_bake *b, struct em_vec3 p, struct em_vec3 n,
		     struct em_vec3 ng, double u_pick, const double u[2], struct em_light_sample *s)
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
	double pick = pick_probability(b, lo);
	s->closed_form[0] = s->closed_form[1] = s->closed_form[2] = 0;
	s->closed = false;
	s->tri = b->lights[lo].tri;
	s->pdf = 0;
	s->ke = NULL;
	/* the lights' directions from p, where closed_at found them */
	struct spherical sp[EM_LIGHT_CLOSED_MAX];
	bool near_known[EM_LIGHT_CLOSED_MAX] = { false }, is_near[EM_LIGHT_CLOSED_MAX];
	bool exact = false;
	double psa_lo = 0; /* Lambert's, to check the exact sampler's against */
	if (b->nlights <= EM_LIGHT_CLOSED_MAX) {
		/* the closed form of every light that has one here, summed:
		 * one light's alone, over its pick's probability, would be as
		 * noisy as the pick (two triangles of a quad seen very
		 * differently) */
		double share[EM_LIGHT_CLOSED_MAX], psa[EM_LIGHT_CLOSED_MAX], total = 0, mass = 0,
		       before = 0;
		bool closed[EM_LIGHT_CLOSED_MAX];
		for (size_t i = 0; i < b->nlights; i++) {
			const struct em_light *li = &b->lights[i];
			share[i] = 0;
			closed[i] = closed_at(b, li, p, n, ng, &sp[i], &near_known[i], &is_near[i]);
			if (!closed[i])
				continue;
			psa[i] = projected_solid_angle(&sp[i], n);
			for (int k = 0; k < 3; k++)
				s->closed_form[k] += psa[i] * li->ke[k];
			share[i] = psa[i] * (li->ke[0] + li->ke[1] + li->ke[2]);
			total += share[i];
			double power = pick_probability(b, i);
			mass += power;
			before += i < lo ? power : 0;
		}
		s->closed = closed[lo];
		if (closed[lo] && total > 0) {
			/* the closed lights keep their power's share of the
			 * picks, but among them a light is picked by its share
			 * of the closed form: a shadowed sample then takes away
			 * about what the light gave, and a texel stays near 0
			 * in a shadow, not far below it. u_pick's place among
			 * them, kept in order (stratified), picks. */
			double start = b->light_cdf[lo] / b->light_power - pick;
			double y = (before + u_pick - start) / mass * total;
			size_t j = 0, last = lo;
			for (double acc = 0; j < b->nlights; j++) {
				if (!(share[j] > 0))
					continue;
				last = j;
				acc += share[j];
				if (y < acc)
					break;
			}
			lo = j < b->nlights ? j : last;
			exact = psa[lo] >= EM_LIGHT_EXACT_PSA;
			psa_lo = psa[lo];
			pick = mass * share[lo] / total;
			s->tri = b->lights[lo].tri;
		}
	}
	const struct em_light *l = &b->lights[lo];
	double pdf;
	bool drawn;
	if (exact) {
		/* a shadow sample of a light seen large: in proportion to the
		 * cosine exactly, so that it takes away just the closed form's
		 * share (seen small, the rough cosine costs less and the
		 * light's shadows weigh little) */
		const struct em_vec3 dirs[3] = { sp[lo].a, sp[lo].b, sp[lo].c };
		struct em_vec3 w;
		double psa;
		drawn = em_light_cos_sample(dirs, n, u, &w, &psa) &&
			fabs(psa - psa_lo) <= 1e-6 * psa_lo && barycentric(p, &l->g, w, s->bary);
		if (drawn)
			pdf = em_vec3_dot(n, w) / psa;
		else /* ill-conditioned there: the cosine roughly */
			drawn = sample_tri(p, n, &l->g, &sp[lo], true, true, u, s->bary, &pdf);
	} else {
		bool known = lo < EM_LIGHT_CLOSED_MAX && near_known[lo];
		struct spherical own;
		drawn = sample_tri(p, n, &l->g, known ? &sp[lo] : &own, known,
				   known && is_near[lo], u, s->bary, &pdf);
	}
	s->ke = l->uniform ? l->ke : NULL;
	if (!drawn)
		return s->closed_form[0] > 0 || s->closed_form[1] > 0 || s->closed_form[2] > 0;
	s->q = tri_point(l->g.v, s->bary);
	s->pdf = pick * pdf;
	return true;
}

double em_light_pdf(const struct em_bake *b, struct em_vec3 p, struct em_vec3 n, uint32_t tri,
		    struct em_vec3 q)
{
	size_t i;
	const struct em_light *l = find(b, tri, &i);
	return l ? pick_probability(b, i) * em_light_tri_pdf(p, n, &l->g, q) : 0;
}

double em_light_hit_weight(const struct em_bake *b, struct em_vec3 p, struct em_vec3 n,
			   struct em_vec3 ng, uint32_t tri, struct em_vec3 q, double pdf_bsdf)
{
	size_t i;
	const struct em_light *l = find(b, tri, &i);
	if (!l)
		return 1; /* no light sample finds it: all of it is the BSDF's */
	struct spherical s;
	bool near_known, is_near = false;
	if (closed_at(b, l, p, n, ng, &s, &near_known, &is_near))
		return 0; /* the closed form has counted it */
	double pl = pick_probability(b, i) * tri_pdf(p, n, &l->g, &s, near_known, is_near, q);
	return pdf_bsdf * pdf_bsdf / (pdf_bsdf * pdf_bsdf + pl * pl);
}
