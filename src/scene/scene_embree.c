/* scene_embree.c: the only user of Embree 3: one device and one triangle
 * geometry per scene, closest-hit queries in 16-wide packets for coherent
 * primary rays (measured here 2-3x faster than single rays for a probe's
 * texels), single rays otherwise, rtcOccluded1 for shadow rays. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <xmmintrin.h>
#include <pmmintrin.h>

#include <embree3/rtcore.h>

#include "envmap/clock.h"
#include "envmap/libs.h"
#include "envmap/scene.h"

struct em_scene {
	RTCDevice device;
	RTCScene scene;
	double build_seconds;
	char error[160]; /* the last message of Embree's error callback */
};

const char *em_embree_version(void)
{
	return RTC_VERSION_STRING;
}

/* Embree reports through a callback; keep the message for the caller. */
static void on_error(void *user, enum RTCError code, const char *str)
{
	struct em_scene *s = user;
	snprintf(s->error, sizeof s->error, "embree: %s (error %d)",
		 str ? str : "unknown error", (int)code);
}

/* Embree wants flush-to-zero and denormals-are-zero in every thread that
 * traces: set once per thread. */
static void ftz_daz(void)
{
	static _Thread_local bool done;
	if (!done) {
		_MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
		_MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
		done = true;
	}
}

enum em_err em_scene_build(struct em_scene **out, const struct em_mesh *m,
			   char *detail, size_t n)
{
	*out = NULL;
	if (!m || m->ntris == 0 || m->nverts == 0) {
		em_detail(detail, n, "no triangles");
		return EM_ERR_INVALID;
	}
	if (m->ntris > UINT32_MAX / 3 || m->nverts > UINT32_MAX) {
		em_detail(detail, n, "too many triangles for one geometry");
		return EM_ERR_RANGE;
	}
	struct em_scene *s = calloc(1, sizeof *s);
	if (!s) {
		em_detail(detail, n, "out of memory");
		return EM_ERR_NOMEM;
	}
	double t0 = em_clock_now();
	ftz_daz();
	s->device = rtcNewDevice(NULL);
	if (!s->device) {
		em_detail(detail, n, "embree: cannot create a device (error %d)",
			  (int)rtcGetDeviceError(NULL));
		free(s);
		return EM_ERR_FORMAT;
	}
	rtcSetDeviceErrorFunction(s->device, on_error, s);
	s->scene = rtcNewScene(s->device);
	RTCGeometry geom = s->scene ? rtcNewGeometry(s->device, RTC_GEOMETRY_TYPE_TRIANGLE) : NULL;
	float *v = geom ? rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
						  RTC_FORMAT_FLOAT3, 3 * sizeof(float),
						  m->nverts) : NULL;
	unsigned *ix = v ? rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
						   RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
						   m->ntris) : NULL;
	if (!ix) {
		if (geom)
			rtcReleaseGeometry(geom);
		em_detail(detail, n, "%s", s->error[0] ? s->error : "out of memory");
		em_scene_free(s);
		return EM_ERR_NOMEM;
	}
	memcpy(v, m->pos, m->nverts * 3 * sizeof(float));
	memcpy(ix, m->tri, m->ntris * 3 * sizeof(unsigned));
	/* MEDIUM (binned SAH), not HIGH (spatial splits): on a 1M-triangle
	 * sphere it builds in a third of the time (2.5 -> 0.8 s) and traces
	 * as fast, the same hits; a bake's BVH is used once */
	rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_MEDIUM);
	rtcCommitGeometry(geom);
	rtcAttachGeometry(s->scene, geom);
	rtcReleaseGeometry(geom);
	rtcSetSceneBuildQuality(s->scene, RTC_BUILD_QUALITY_MEDIUM);
	rtcCommitScene(s->scene);
	if (s->error[0] || rtcGetDeviceError(s->device) != RTC_ERROR_NONE) {
		em_detail(detail, n, "%s", s->error[0] ? s->error : "embree: scene build failed");
		em_scene_free(s);
		return EM_ERR_FORMAT;
	}
	s->build_seconds = em_clock_now() - t0;
	*out = s;
	return EM_OK;
}

void em_scene_free(struct em_scene *s)
{
	if (!s)
		return;
	if (s->scene)
		rtcReleaseScene(s->scene);
	if (s->device)
		rtcReleaseDevice(s->device);
	free(s);
}

double em_scene_build_seconds(const struct em_scene *s)
{
	return s->build_seconds;
}

static void miss(struct em_hit *h)
{
	h->t = INFINITY;
	h->tri = 0;
	h->u = h->v = 0.0f;
	h->ng[0] = h->ng[1] = h->ng[2] = 0.0f;
}

static void trace16(const struct em_scene *s, struct RTCIntersectContext *ctx,
		    int n, const struct em_ray *rays, struct em_hit *hits)
{
	/* Embree loads the packet and its valid mask with 64-byte aligned
	 * vector loads: both must be aligned (on the stack it was luck) */
	struct RTCRayHit16 rh;
	_Alignas(64) int valid[16];
	for (int k = 0; k < 16; k++) {
		valid[k] = k < n ? -1 : 0;
		const struct em_ray *r = &rays[k < n ? k : 0];
		rh.ray.org_x[k] = r->org[0];
		rh.ray.org_y[k] = r->org[1];
		rh.ray.org_z[k] = r->org[2];
		rh.ray.dir_x[k] = r->dir[0];
		rh.ray.dir_y[k] = r->dir[1];
		rh.ray.dir_z[k] = r->dir[2];
		rh.ray.tnear[k] = r->tnear;
		rh.ray.tfar[k] = r->tfar;
		rh.ray.time[k] = 0.0f;
		rh.ray.mask[k] = UINT32_MAX;
		rh.ray.id[k] = (unsigned)k;
		rh.ray.flags[k] = 0;
		rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
		rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
	}
	rtcIntersect16(valid, s->scene, ctx, &rh);
	for (int k = 0; k < n; k++) {
		struct em_hit *h = &hits[k];
		if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
			miss(h);
			continue;
		}
		h->t = rh.ray.tfar[k];
		h->tri = rh.hit.primID[k];
		h->u = rh.hit.u[k];
		h->v = rh.hit.v[k];
		h->ng[0] = rh.hit.Ng_x[k];
		h->ng[1] = rh.hit.Ng_y[k];
		h->ng[2] = rh.hit.Ng_z[k];
	}
}

/* Embree's single ray; from scalars, so that a caller's doubles reach
 * it without a float copy in memory between (em_scene_intersect1). */
static void ray_set(struct RTCRay *ray, float ox, float oy, float oz, float dx, float dy,
		    float dz, float tnear, float tfar)
{
	ray->org_x = ox;
	ray->org_y = oy;
	ray->org_z = oz;
	ray->dir_x = dx;
	ray->dir_y = dy;
	ray->dir_z = dz;
	ray->tnear = tnear;
	ray->tfar = tfar;
	ray->time = 0.0f;
	ray->mask = UINT32_MAX;
	ray->id = 0;
	ray->flags = 0;
}

static void trace1(const struct em_scene *s, struct RTCIntersectContext *ctx,
		   struct RTCRayHit *rh, struct em_hit *h)
{
	rh->hit.geomID = RTC_INVALID_GEOMETRY_ID;
	rh->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
	rtcIntersect1(s->scene, ctx, rh);
	if (rh->hit.geomID == RTC_INVALID_GEOMETRY_ID) {
		miss(h);
		return;
	}
	h->t = rh->ray.tfar;
	h->tri = rh->hit.primID;
	h->u = rh->hit.u;
	h->v = rh->hit.v;
	h->ng[0] = rh->hit.Ng_x;
	h->ng[1] = rh->hit.Ng_y;
	h->ng[2] = rh->hit.Ng_z;
}

/* A context for rays of one kind (flags), with denormals flushed. */
static void context(struct RTCIntersectContext *ctx, enum RTCIntersectContextFlags flags)
{
	ftz_daz();
	rtcInitIntersectContext(ctx);
	ctx->flags = flags;
}

void em_scene_intersect(const struct em_scene *s, int n,
			const struct em_ray *rays, struct em_hit *hits,
			bool coherent)
{
	struct RTCIntersectContext ctx;
	if (coherent) {
		context(&ctx, RTC_INTERSECT_CONTEXT_FLAG_COHERENT);
		for (int i = 0; i < n; i += 16)
			trace16(s, &ctx, n - i < 16 ? n - i : 16, rays + i, hits + i);
		return;
	}
	context(&ctx, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
	for (int i = 0; i < n; i++) {
		const struct em_ray *r = &rays[i];
		struct RTCRayHit rh;
		ray_set(&rh.ray, r->org[0], r->org[1], r->org[2], r->dir[0], r->dir[1],
			r->dir[2], r->tnear, r->tfar);
		trace1(s, &ctx, &rh, &hits[i]);
	}
}

void em_scene_intersect1(const struct em_scene *s, struct em_vec3 org, struct em_vec3 dir,
			 struct em_hit *h)
{
	struct RTCIntersectContext ctx;
	struct RTCRayHit rh;
	context(&ctx, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
	ray_set(&rh.ray, (float)org.x, (float)org.y, (float)org.z, (float)dir.x, (float)dir.y,
		(float)dir.z, 0.0f, INFINITY);
	trace1(s, &ctx, &rh, h);
}

bool em_scene_occluded(const struct em_scene *s, const struct em_ray *r)
{
	struct RTCIntersectContext ctx;
	struct RTCRay ray;
	context(&ctx, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
	ray_set(&ray, r->org[0], r->org[1], r->org[2], r->dir[0], r->dir[1], r->dir[2],
		r->tnear, r->tfar);
	rtcOccluded1(s->scene, &ctx, &ray);
	return ray.tfar < 0.0f; /* Embree sets tfar to -inf on a hit */
}
