/* light_cos.c: directions over a spherical triangle in exact proportion
 * to the cosine at the shading point (light.h), for the shadow samples of
 * the lights in closed form: with them a shadowed sample takes away
 * exactly the closed form's share, so that a deep shadow next to a lamp
 * is exactly 0, not 0 give or take the noise of a rough cosine warp.
 *
 * Malley's view: a direction w with density cos / pi is a uniform point
 * of the unit disc (w's part in the tangent plane). The triangle's
 * directions, wholly above the horizon, make a convex region of the disc
 * bounded by three arcs of ellipses centred on the disc's centre O (each
 * edge's great circle, projected; a line through O, "radial", when it
 * passes through the pole n), and a uniform point of that region is a
 * direction with density cos / (its area, the projected solid angle).
 * In polar coordinates about O an edge's ellipse is
 *   r(phi)^2 = a^2 / (cos^2 psi + a^2 sin^2 psi),  psi = phi - phi0,
 * a the cosine between its great circle's normal and n, and the area it
 * sweeps, 1/2 of the integral of r^2, is F(psi) = a/2 atan(a tan psi).
 * When O is inside the region, the region is three such sectors; outside,
 * each ray from O crosses it between a near and a far edge. Either way a
 * ray's angle is found by Newton's method on the area swept (monotone,
 * bracketed), and its radius in closed form. */
#include <math.h>
#include <stddef.h>

#include "envmap/warp.h"
#include "light.h"

/* One edge: its ellipse's a and the unit vector (cp, sp) of its phase
 * phi0 (psi in (-pi/2, pi/2) on the half above the horizon), and its
 * ends' angles about O; radial (a ~ 0): no area, no ellipse. */
struct arc {
	double a, cp, sp, from, to;
	bool radial;
};

/* x in (-pi, pi]. */
static double wrap(double x)
{
	return x > EM_PI ? x - 2 * EM_PI : x <= -EM_PI ? x + 2 * EM_PI : x;
}

/* atan2 over the whole circle from warp.h's upper half. */
static double angle(double y, double x)
{
	return y >= 0 ? em_warp_atan2(y, x) : -em_warp_atan2(-y, x);
}

/* A piece of the region: the rays from O between the unit vectors lo
 * and hi (counter-clockwise, less than pi apart), between the arcs near
 * (NULL: O itself) and far. A ray is c + T c_perp, c the bisector, so
 * that cos and sin of an arc's psi are linear in T: no trigonometry in
 * the search. */
struct piece {
	const struct arc *near_arc, *far_arc;
	double c[2], t_lo, t_hi, area;
	double at_lo[2]; /* each arc's sweep at t_lo */
	double k[2][4]; /* per arc: cos psi = k0 + k1 T, sin psi = k2 + k3 T (times a factor) */
};

/* The area swept by arc j (0 near, 1 far) from its phase to ray T, and
 * r^2 there. */
static double sweep(const struct piece *q, int j, double t)
{
	const struct arc *e = j ? q->far_arc : q->near_arc;
	const double *k = q->k[j];
	double c = k[0] + k[1] * t, s = k[2] + k[3] * t;
	return 0.5 * e->a * angle(e->a * s, c > 0 ? c : 0);
}

static double r2(const struct piece *q, int j, double t)
{
	const struct arc *e = j ? q->far_arc : q->near_arc;
	const double *k = q->k[j];
	double c = k[0] + k[1] * t, s = k[2] + k[3] * t, d = c * c + e->a * e->a * s * s;
	return d > 0 ? e->a * e->a * (c * c + s * s) / d : 1;
}

/* The area between the arcs from ray t_lo to ray t. */
static double between(const struct piece *q, double t)
{
	double g = sweep(q, 1, t) - q->at_lo[1];
	return q->near_arc ? g - (sweep(q, 0, t) - q->at_lo[0]) : g;
}

/* q between the rays lo and hi; with `swept`, its arcs' sweeps at lo and
 * its area too (a probe of an arc's radius needs neither). */
static void piece_of(struct piece *q, const struct arc *near_arc, const struct arc *far_arc,
		     const double lo[2], const double hi[2], bool swept)
{
	q->near_arc = near_arc;
	q->far_arc = far_arc;
	double c0 = lo[0] + hi[0], c1 = lo[1] + hi[1], len = sqrt(c0 * c0 + c1 * c1);
	if (len > 1e-9) {
		q->c[0] = c0 / len;
		q->c[1] = c1 / len;
	} else { /* pi apart: a quarter turn from lo */
		q->c[0] = -lo[1];
		q->c[1] = lo[0];
	}
	double cp[2] = { -q->c[1], q->c[0] };
	q->t_lo = (q->c[0] * lo[1] - q->c[1] * lo[0]) / (q->c[0] * lo[0] + q->c[1] * lo[1]);
	q->t_hi = (q->c[0] * hi[1] - q->c[1] * hi[0]) / (q->c[0] * hi[0] + q->c[1] * hi[1]);
	for (int j = 0; j < 2; j++) {
		const struct arc *e = j ? far_arc : near_arc;
		if (!e)
			continue;
		q->k[j][0] = q->c[0] * e->cp + q->c[1] * e->sp;
		q->k[j][1] = cp[0] * e->cp + cp[1] * e->sp;
		q->k[j][2] = e->cp * q->c[1] - e->sp * q->c[0];
		q->k[j][3] = e->cp * cp[1] - e->sp * cp[0];
		q->at_lo[j] = swept ? sweep(q, j, q->t_lo) : 0;
	}
	q->area = swept ? between(q, q->t_hi) : 0;
}

/* The ray T of piece q where the area swept from its first ray is f:
 * Newton's method, kept in its bracket by bisection. */
static double solve(const struct piece *q, double f)
{
	if (!q->near_arc) {
		/* a sector: sweep's inverse in closed form, a S / C = tan
		 * theta, linear in T */
		const double *k = q->k[1];
		double a_ = q->far_arc->a, th = 2 * (f + q->at_lo[1]) / a_, st, ct;
		th = th < -EM_PI / 2 ? -EM_PI / 2 : th > EM_PI / 2 ? EM_PI / 2 : th;
		em_warp_sincos(th < 0 ? th + 2 * EM_PI : th, &st, &ct);
		double den = a_ * k[3] * ct - k[1] * st;
		double x = den != 0 ? (k[0] * st - a_ * k[2] * ct) / den : q->t_hi;
		return x < q->t_lo ? q->t_lo : x > q->t_hi ? q->t_hi : x;
	}
	double tol = 1e-15 * (q->far_arc->a + (q->near_arc ? q->near_arc->a : 0) + q->area);
	double a = q->t_lo, b = q->t_hi, x = a + (b - a) * f / q->area;
	for (int i = 0; i < 40; i++) {
		double g = between(q, x) - f;
		if (fabs(g) <= tol)
			break;
		if (g > 0)
			b = x;
		else
			a = x;
		double d = 0.5 * (r2(q, 1, x) - (q->near_arc ? r2(q, 0, x) : 0)) / (1 + x * x);
		double next = d > 0 ? x - g / d : a - 1;
		next = next > a && next < b ? next : 0.5 * (a + b);
		if (fabs(next - x) <= 1e-15 * (q->t_hi - q->t_lo))
			return next;
		x = next;
	}
	return x;
}

/* Edge x -> y in the frame t, b, n (x, y above the horizon); its ends'
 * angles are the caller's. */
static void arc_of(struct em_vec3 x, struct em_vec3 y, struct em_vec3 t, struct em_vec3 b,
		   struct em_vec3 n, struct arc *e)
{
	struct em_vec3 m = em_vec3_cross(x, y);
	double len = em_vec3_len(m);
	double mt = em_vec3_dot(m, t), mb = em_vec3_dot(m, b), mn = em_vec3_dot(m, n);
	double c = sqrt(mt * mt + mb * mb);
	e->a = len > 0 ? fabs(mn) / len : 0;
	e->radial = !(e->a > 1e-9) || !(c > 0);
	/* the half above the horizon has m . w = 0 where the disc point
	 * is against (mt, mb) when mn > 0, along it when mn < 0 */
	e->cp = c > 0 ? (mn > 0 ? -mt : mt) / c : 1;
	e->sp = c > 0 ? (mn > 0 ? -mb : mb) / c : 0;
}

bool em_light_cos_sample(const struct em_vec3 v[3], struct em_vec3 n, const double u[2],
			 struct em_vec3 *w, double *psa)
{
	*psa = 0;
	struct em_vec3 t, b;
	em_warp_frame(n, &t, &b);
	struct arc e[3];
	double dir[3][2], turn = 0; /* the vertices' unit directions on the disc */
	for (int k = 0; k < 3; k++) {
		double xt = em_vec3_dot(v[k], t), xb = em_vec3_dot(v[k], b), r = sqrt(xt * xt + xb * xb);
		/* below the horizon, or a vertex at the pole: its edges' arcs
		 * then pass through O, radial but not of one angle (a
		 * review measured psa 75% off at 1e-9 from it) */
		if (!(em_vec3_dot(v[k], n) > 0) || !(r > 1e-6))
			return false;
		dir[k][0] = xt / r;
		dir[k][1] = xb / r;
		e[k].from = angle(xb, xt);
	}
	for (int k = 0; k < 3; k++) {
		arc_of(v[k], v[(k + 1) % 3], t, b, n, &e[k]);
		e[k].to = e[(k + 1) % 3].from;
		double span = wrap(e[k].to - e[k].from);
		/* a radial edge through the pole: O on the boundary */
		if (e[k].radial && fabs(span) > EM_PI / 2)
			return false;
		turn += e[k].radial ? 0 : span;
	}
	struct piece pc[3];
	int np = 0;
	if (fabs(turn) > EM_PI) {
		/* O inside (the edges turn once around it): three sectors,
		 * each counter-clockwise */
		for (int k = 0; k < 3; k++)
			if (!e[k].radial)
				piece_of(&pc[np++], NULL, &e[k], dir[turn > 0 ? k : (k + 1) % 3],
					 dir[turn > 0 ? (k + 1) % 3 : k], true);
	} else {
		/* O outside: the vertices' angles from the first; the region
		 * lies between the least and the most, the middle one splits it
		 * into two pieces, each between the direct edge and another */
		double d[3];
		int lo = 0, hi = 0;
		for (int k = 0; k < 3; k++) {
			d[k] = wrap(e[k].from - e[0].from);
			lo = d[k] < d[lo] ? k : lo;
			hi = d[k] > d[hi] ? k : hi;
		}
		int mid = 3 - lo - hi;
		if (lo == hi)
			return false;
		/* edge k joins vertices k and k + 1, either way round */
		const struct arc *direct = &e[(lo + 1) % 3 == hi ? lo : hi];
		const struct arc *side[2] = { &e[(lo + 1) % 3 == mid ? lo : mid],
					      &e[(mid + 1) % 3 == hi ? mid : hi] };
		if (direct->radial)
			return false;
		/* the middle vertex beyond the direct edge, or short of it */
		struct piece probe;
		piece_of(&probe, NULL, direct, dir[lo], dir[hi], false);
		double xt = em_vec3_dot(v[mid], t), xb = em_vec3_dot(v[mid], b);
		double tm = (probe.c[0] * dir[mid][1] - probe.c[1] * dir[mid][0]) /
			    (probe.c[0] * dir[mid][0] + probe.c[1] * dir[mid][1]);
		bool mid_far = xt * xt + xb * xb > r2(&probe, 1, tm);
		const int ends[2][2] = { { lo, mid }, { mid, hi } };
		for (int j = 0; j < 2; j++) {
			double span = d[ends[j][1]] - d[ends[j][0]];
			if (side[j]->radial && span > 1e-9)
				return false; /* a radial edge spanning an angle */
			if (side[j]->radial || !(span > 0))
				continue;
			piece_of(&pc[np++], mid_far ? direct : side[j], mid_far ? side[j] : direct,
				 dir[ends[j][0]], dir[ends[j][1]], true);
		}
	}
	for (int k = 0; k < np; k++)
		*psa += pc[k].area > 0 ? pc[k].area : 0;
	/* a tiny triangle's area is lost in the sweeps' cancellation */
	if (!(*psa > 1e-8))
		return false;
	/* a piece by u[0], the ray by the rest of it */
	double f = u[0] * *psa;
	int k = 0;
	while (k < np - 1 && f >= (pc[k].area > 0 ? pc[k].area : 0)) {
		f -= pc[k].area > 0 ? pc[k].area : 0;
		k++;
	}
	const struct piece *q = &pc[k];
	if (!(q->area > 0))
		return false;
	f = f < q->area ? (f > 0 ? f : 0) : q->area;
	double tr = solve(q, f);
	double rr0 = q->near_arc ? r2(q, 0, tr) : 0, rr1 = r2(q, 1, tr);
	double rho2 = rr0 + u[1] * (rr1 - rr0);
	rho2 = rho2 < 1 ? (rho2 > 0 ? rho2 : 0) : 1;
	/* the ray's unit direction, c + T c_perp normalised, times rho */
	double s = sqrt(rho2 / (1 + tr * tr));
	double x = s * (q->c[0] - tr * q->c[1]), y = s * (q->c[1] + tr * q->c[0]);
	*w = em_warp_to_world(t, b, n, x, y, sqrt(1 - rho2));
	return true;
}
