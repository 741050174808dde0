/* bake.c: a scene as a radiance source: setup (BVH, textures, the light
 * list) and the source itself. Primary rays of a batch (the texels of a
 * tile, all from the probe point) go to Embree as coherent packets; the
 * integrands are in shade.c; the record of a bake is in bake_meta.c. */
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "bake_impl.h"
#include "envmap/io.h"


static const char *const shade_names[] = { "path", "albedo", "normal", "distance" };
enum { NSHADES = sizeof shade_names / sizeof *shade_names };

enum em_err em_shade_parse(const char *name, enum em_shade *out)
{
	for (int i = 0; name && i < NSHADES; i++)
		if (strcmp(name, shade_names[i]) == 0) {
			*out = (enum em_shade)i;
			return EM_OK;
		}
	return EM_ERR_INVALID;
}

const char *em_shade_name(enum em_shade s)
{
	return (unsigned)s < NSHADES ? shade_names[s] : "?";
}

/* ---- options ---- */

void em_bake_opts_init(struct em_bake_opts *o)
{
	memset(o, 0, sizeof *o);
	o->shade = EM_SHADE_PATH;
	o->max_bounces = 64;
	o->rr_depth = 3;
	o->seed = 1;
}

enum em_err em_bake_opts_check(const struct em_bake_opts *o, struct em_diag *d)
{
	if ((unsigned)o->shade >= NSHADES)
		return em_diag_fail(d, EM_ERR_INVALID, NULL, 0, "unknown shading %d",
				    (int)o->shade);
	if (o->spp != 0 && (o->spp < EM_BAKE_SPP_MIN || o->spp > EM_BAKE_SPP_MAX))
		return em_diag_fail(d, EM_ERR_RANGE, NULL, 0, "spp %d out of range %d..%d",
				    o->spp, EM_BAKE_SPP_MIN, EM_BAKE_SPP_MAX);
	if (o->max_bounces < EM_BAKE_BOUNCES_MIN || o->max_bounces > EM_BAKE_BOUNCES_MAX)
		return em_diag_fail(d, EM_ERR_RANGE, NULL, 0,
				    "max-bounces %d out of range %d..%d", o->max_bounces,
				    EM_BAKE_BOUNCES_MIN, EM_BAKE_BOUNCES_MAX);
	if (o->rr_depth < EM_BAKE_RR_DEPTH_MIN || o->rr_depth > EM_BAKE_RR_DEPTH_MAX)
		return em_diag_fail(d, EM_ERR_RANGE, NULL, 0,
				    "rr-depth %d out of range %d..%d", o->rr_depth,
				    EM_BAKE_RR_DEPTH_MIN, EM_BAKE_RR_DEPTH_MAX);
	return EM_OK;
}

/* ---- textures ---- */

static struct tex *tex_load(const char *path, int64_t cap, struct em_diag *d)
{
	struct tex *t = calloc(1, sizeof *t);
	struct em_image_meta meta;
	struct em_diag io; /* the reader's reason, for the warning */
	if (!t) {
		em_diag_warn(d, path, 0, "out of memory: using the plain colour");
		return NULL;
	}
	/* a texture is a file: a FIFO or a device (/dev/zero, /dev/stdin)
	 * would block or never end */
	struct stat st;
	if (stat(path, &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) {
		em_diag_warn(d, path, 0, "not a regular file: using the plain colour");
		free(t);
		return NULL;
	}
	struct em_read_opts ro;
	em_read_opts_init(&ro);
	ro.max_texels = cap;
	em_diag_init(&io);
	enum em_err e = em_io_load(path, &ro, &t->img, &meta, &io);
	if (e != EM_OK) {
		em_diag_warn(d, path, 0, "%s: using the plain colour",
			     *io.error.text ? io.error.text : em_err_str(e));
		free(t);
		return NULL;
	}
	return t;
}

/* ---- the source ---- */

enum { BATCH = 64 };

static void shade_batch(const struct em_bake *b, int n, const struct em_vec3 *dirs,
			const uint64_t *keys, const uint32_t *index, double *rgb)
{
	struct em_ray rays[BATCH] = { 0 }; /* GCC cannot see n <= BATCH */
	struct em_hit hits[BATCH];
	uint64_t count = (uint64_t)n;
	struct em_vec3 org = b->o.origin;
	for (int i = 0; i < n; i++) {
		em_vec3_to_float(org, rays[i].org);
		em_vec3_to_float(dirs[i], rays[i].dir);
		rays[i].tnear = 0.0f;
		rays[i].tfar = INFINITY;
	}
	em_scene_intersect(b->scene, n, rays, hits, true);
	for (int i = 0; i < n; i++) {
		double *L = rgb + 3 * i;
		L[0] = L[1] = L[2] = 0;
		if (b->o.shade == EM_SHADE_PATH) {
			em_shade_path(b, &rays[i], &hits[i], keys[i], index[i], EM_BAKE_QMC_DIM,
				      L, &count);
		} else if (isinf(hits[i].t)) {
			if (b->o.shade == EM_SHADE_ALBEDO)
				em_shade_background(b, dirs[i], L);
			else if (b->o.shade == EM_SHADE_DISTANCE)
				L[0] = L[1] = L[2] = HUGE_VAL; /* nothing, however far */
		} else {
			struct surf s;
			em_shade_surface(b, org, dirs[i], &hits[i], &s);
			const double nrm[3] = { s.n.x, s.n.y, s.n.z };
			for (int k = 0; k < 3; k++)
				L[k] = b->o.shade == EM_SHADE_ALBEDO ? s.kd[k] + s.ke[k]
				       : b->o.shade == EM_SHADE_NORMAL ? nrm[k]
				       : (double)hits[i].t;
		}
	}
	atomic_fetch_add_explicit(&b->count->rays, count, memory_order_relaxed);
	atomic_fetch_add_explicit(&b->count->primary, (uint64_t)n, memory_order_relaxed);
}

static void bake_radiance(const void *ctx, int n, const struct em_vec3 *dirs,
			  const uint64_t *keys, const uint32_t *index, double *rgb)
{
	const struct em_bake *b = ctx;
	for (int i = 0; i < n; i += BATCH)
		shade_batch(b, n - i < BATCH ? n - i : BATCH, dirs + i, keys + i, index + i,
			    rgb + 3 * i);
}

void em_bake_source(const struct em_bake *b, struct em_keyed_source *src)
{
	src->radiance = bake_radiance;
	src->ctx = b;
}

void em_bake_trace(const struct em_bake *b, struct em_vec3 org, struct em_vec3 dir,
		   uint64_t key, uint32_t index, uint32_t dim0, double L[3])
{
	struct em_ray r;
	struct em_hit h;
	em_vec3_to_float(org, r.org);
	em_vec3_to_float(dir, r.dir);
	r.tnear = 0.0f;
	r.tfar = INFINITY;
	em_scene_intersect(b->scene, 1, &r, &h, false);
	uint64_t count = 1;
	em_shade_path(b, &r, &h, key, index, dim0, L, &count);
	atomic_fetch_add_explicit(&b->count->rays, count, memory_order_relaxed);
}

uint32_t em_bake_opts_spp(const struct em_bake_opts *o)
{
	return (uint32_t)(o->spp ? o->spp : o->shade == EM_SHADE_PATH ? 16 : 4);
}

void em_bake_driver_opts(uint32_t spp, uint64_t seed, struct em_progressive_opts *po)
{
	em_progressive_opts_init(po);
	po->spp = spp;
	po->seed = seed;
	po->centre = spp == 1;
}

void em_bake_progressive_opts(const struct em_bake *b, struct em_progressive_opts *po)
{
	em_bake_driver_opts(em_bake_opts_spp(&b->o), b->o.seed, po);
}

struct em_vec3 em_bake_origin(const struct em_bake *b)
{
	return b->o.origin;
}

/* ---- setup ---- */

static bool emissive(const struct em_bake *b, uint32_t t)
{
	const struct em_material *mat = em_mesh_tri_material(b->m, t);
	int32_t mi = b->m->tri_mat[t];
	return mat->ke[0] > 0 || mat->ke[1] > 0 || mat->ke[2] > 0 ||
	       (mi >= 0 && b->ke_tex[mi]);
}

/* Material i's emitted radiance, the mean of its channels (a map_Ke by
 * its mean texel): a light's power per unit area. */
static double emission(const struct em_bake *b, size_t i)
{
	const struct em_material *mat = &b->m->mats[i];
	const struct tex *t = b->ke_tex[i];
	double e = 0;
	size_t n = t ? (size_t)t->img.width * (size_t)t->img.height : 0;
	for (int k = 0; k < 3; k++) {
		double texel = 0;
		for (size_t j = 0; j < n; j++)
			texel += (double)t->img.px[4 * j + k];
		e += t ? bake_ke_factor(mat, k) * texel / (double)n : (double)mat->ke[k];
	}
	return e / 3;
}

/* The light list, in triangle order, and its cumulative power (area times
 * emission): the sampler picks a light by power, so a small bright lamp
 * gets the samples a big dim panel would take by area; equal emitters are
 * picked by area. Lights of no power are left out (BSDF sampling alone
 * finds them). */
static enum em_err find_lights(struct em_bake *b)
{
	const struct em_mesh *m = b->m;
	size_t n = 0;
	for (size_t t = 0; t < m->ntris; t++)
		n += emissive(b, (uint32_t)t);
	if (n == 0)
		return EM_OK;
	b->lights = malloc(n * sizeof *b->lights);
	b->light_cdf = malloc(n * sizeof *b->light_cdf);
	double *e = calloc(m->nmats ? m->nmats : 1, sizeof *e); /* per material */
	if (!b->lights || !b->light_cdf || !e) {
		free(e);
		return EM_ERR_NOMEM;
	}
	for (size_t i = 0; i < m->nmats; i++)
		e[i] = emission(b, i);
	double acc = 0;
	for (size_t t = 0; t < m->ntris; t++) {
		int32_t mi = m->tri_mat[t];
		if (mi < 0 || !emissive(b, (uint32_t)t))
			continue; /* the default material emits nothing */
		struct em_light *l = &b->lights[b->nlights];
		struct em_vec3 v[3];
		for (int k = 0; k < 3; k++)
			v[k] = bake_vertex(m, m->tri[3 * t + (size_t)k]);
		em_light_tri_prepare(v, &l->g);
		double power = 0.5 * sqrt(l->g.nn) * e[mi];
		if (!(power > 0) || !isfinite(power))
			continue; /* degenerate or dark: cannot be hit or sampled */
		acc += power;
		l->tri = (uint32_t)t;
		l->uniform = !b->ke_tex[mi];
		for (int k = 0; k < 3; k++)
			l->ke[k] = (double)m->mats[mi].ke[k];
		b->light_cdf[b->nlights++] = acc;
	}
	free(e);
	b->light_power = acc;
	return EM_OK;
}

enum em_err em_bake_create(struct em_bake **out, const struct em_mesh *mesh,
			   const struct em_bake_opts *o, struct em_diag *d)
{
	*out = NULL;
	enum em_err e = em_bake_opts_check(o, d);
	if (e != EM_OK)
		return e;
	struct em_bake *b = calloc(1, sizeof *b);
	if (!b)
		return em_diag_fail(d, EM_ERR_NOMEM, NULL, 0, "out of memory");
	b->o = *o;
	b->m = mesh;
	if (!o->origin_set)
		b->o.origin = em_vec3(0.5 * ((double)mesh->bmin[0] + (double)mesh->bmax[0]),
				      0.5 * ((double)mesh->bmin[1] + (double)mesh->bmax[1]),
				      0.5 * ((double)mesh->bmin[2] + (double)mesh->bmax[2]));
	size_t nm = mesh->nmats ? mesh->nmats : 1;
	b->count = calloc(1, sizeof *b->count);
	b->kd_tex = calloc(nm, sizeof *b->kd_tex);
	b->ke_tex = calloc(nm, sizeof *b->ke_tex);
	e = b->count && b->kd_tex && b->ke_tex ? EM_OK : EM_ERR_NOMEM;
	for (size_t i = 0; e == EM_OK && i < mesh->nmats; i++) {
		const char *paths[2] = { mesh->mats[i].map_kd, mesh->mats[i].map_ke };
		for (int k = 0; k < 2; k++)
			if (paths[k])
				(k ? b->ke_tex : b->kd_tex)[i] = tex_load(paths[k], o->max_texels, d);
	}
	char detail[EM_DETAIL_MAX] = "";
	if (e == EM_OK)
		e = em_scene_build(&b->scene, mesh, detail, sizeof detail);
	if (e == EM_OK)
		e = find_lights(b);
	if (e != EM_OK) {
		if (*detail || e == EM_ERR_NOMEM)
			em_diag_fail(d, e, NULL, 0, "%s", *detail ? detail : "out of memory");
		em_bake_free(b);
		return e;
	}
	/* ray offsets: a millionth of the scene, above float rounding */
	double ext = 0;
	for (int k = 0; k < 3; k++)
		ext = fmax(ext, fabs((double)mesh->bmax[k] - (double)mesh->bmin[k]));
	b->eps = fmax(ext * 1e-5, 1e-6);
	*out = b;
	return EM_OK;
}

void em_bake_free(struct em_bake *b)
{
	if (!b)
		return;
	size_t nm = b->m && b->m->nmats ? b->m->nmats : 1;
	for (size_t i = 0; i < nm; i++) {
		if (b->kd_tex && b->kd_tex[i]) {
			em_image_release(&b->kd_tex[i]->img);
			free(b->kd_tex[i]);
		}
		if (b->ke_tex && b->ke_tex[i]) {
			em_image_release(&b->ke_tex[i]->img);
			free(b->ke_tex[i]);
		}
	}
	free(b->kd_tex);
	free(b->ke_tex);
	free(b->lights);
	free(b->light_cdf);
	free(b->count);
	em_scene_free(b->scene);
	free(b);
}

size_t em_bake_emitters(const struct em_bake *b)
{
	return b->nlights;
}

double em_bake_build_seconds(const struct em_bake *b)
{
	return em_scene_build_seconds(b->scene);
}

uint64_t em_bake_rays(const struct em_bake *b)
{
	return atomic_load(&b->count->rays);
}

uint64_t em_bake_primary_rays(const struct em_bake *b)
{
	return atomic_load(&b->count->primary);
}

double em_bake_backface_fraction(const struct em_bake *b, int n)
{
	int back = 0, hit = 0;
	for (int i = 0; i < n; i++) {
		/* a Fibonacci sphere of directions */
		double z = 1 - (2.0 * i + 1) / n, r = sqrt(fmax(0.0, 1 - z * z));
		double ph = i * 2.39996322972865332;
		struct em_ray ray = { { 0 }, { (float)(r * cos(ph)), (float)(r * sin(ph)), (float)z },
				      0.0f, INFINITY };
		em_vec3_to_float(b->o.origin, ray.org);
		struct em_hit h;
		em_scene_intersect(b->scene, 1, &ray, &h, false);
		if (isinf(h.t))
			continue;
		hit++;
		double d = (double)(h.ng[0] * ray.dir[0] + h.ng[1] * ray.dir[1] + h.ng[2] * ray.dir[2]);
		back += d > 0;
	}
	return hit ? (double)back / n : 0.0;
}
