/* camera.c: the render camera (render.h's frame): parsing and primary
 * rays. */
#include <math.h>
#include <string.h>

#include "envmap/num.h"
#include "envmap/render.h"

void em_camera_init(struct em_camera *c)
{
	memset(c, 0, sizeof *c);
	c->kind = EM_CAMERA_ORTHO;
}

enum em_err em_camera_parse(const char *s, struct em_camera *c)
{
	if (strcmp(s, "ortho") == 0) {
		c->kind = EM_CAMERA_ORTHO;
		return EM_OK;
	}
	if (strncmp(s, "persp:", 6) != 0)
		return EM_ERR_INVALID;
	const char *num = s + 6, *e = num + strlen(num);
	double fov;
	if (em_num_scan(num, e, &fov) != e || num == e)
		return EM_ERR_INVALID;
	if (!(fov > 0.0 && fov < 180.0))
		return EM_ERR_RANGE;
	c->kind = EM_CAMERA_PERSP;
	c->fov = fov;
	return EM_OK;
}

enum em_err em_view_init(struct em_view *v, const struct em_camera *c, int w, int h)
{
	bool persp = c->kind == EM_CAMERA_PERSP;
	if (w < 1 || h < 1 || !(c->pitch >= -90.0 && c->pitch <= 90.0) ||
	    !isfinite(c->yaw) || !(c->dist == 0.0 || c->dist > 1.0) || !isfinite(c->dist) ||
	    (persp && !(c->fov > 0.0 && c->fov < 180.0)))
		return EM_ERR_RANGE;
	double y = c->yaw * (EM_PI / 180.0), p = c->pitch * (EM_PI / 180.0);
	double aspect = (double)w / (double)h;
	memset(v, 0, sizeof *v);
	v->width = w;
	v->height = h;
	v->ortho = !persp;
	v->fwd = em_vec3(sin(y) * cos(p), sin(p), -cos(y) * cos(p));
	v->right = em_vec3(cos(y), 0.0, sin(y));
	v->up = em_vec3_cross(v->right, v->fwd);
	if (persp) {
		double half = 0.5 * c->fov * (EM_PI / 180.0);
		double dist = c->dist > 0.0 ? c->dist : 1.0 / sin(half);
		v->eye = em_vec3_scale(v->fwd, -dist);
		v->half_h = tan(half);
	} else {
		/* the eye plane well outside the unit ball: any ray start
		 * before the object will do */
		v->eye = em_vec3_scale(v->fwd, -4.0);
		v->half_h = 1.0;
	}
	v->half_w = v->half_h * aspect;
	return EM_OK;
}

void em_view_ray(const struct em_view *v, double x, double y, struct em_vec3 *org,
		 struct em_vec3 *dir)
{
	double sx = (2.0 * x / v->width - 1.0) * v->half_w;
	double sy = (1.0 - 2.0 * y / v->height) * v->half_h;
	struct em_vec3 off = em_vec3_add(em_vec3_scale(v->right, sx), em_vec3_scale(v->up, sy));
	if (v->ortho) {
		*org = em_vec3_add(v->eye, off);
		*dir = v->fwd;
		return;
	}
	*org = v->eye;
	*dir = em_vec3_add(v->fwd, off);
	em_vec3_normalize(dir);
}
