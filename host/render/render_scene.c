/* irid: render_scene.c -- a parsed scene (host/scene.h) resolved into a
 * render job (host/render.h): world-space patches, lights, environment and
 * stacks; features the renderer does not have yet are refused with the
 * scene position of the key that asks for them. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render/render_scene.h"

#include "base/log.h"
#include "kernels/render_layout.h"
#include "scene/env_map.h"
#include "render/specialize.h"

static irid_spec spec_of(const irid_scene_spectrum *s)
{
    irid_spec o;
    o.kind = s->kind == IRID_SPECTRUM_D65         ? IRID_RSPEC_D65
             : s->kind == IRID_SPECTRUM_BLACKBODY ? IRID_RSPEC_BLACKBODY
                                                  : IRID_RSPEC_CONSTANT;
    o.value = s->kind == IRID_SPECTRUM_D65 ? 1.0 : s->value;
    return o;
}

int irid_render_job_from_scene(const irid_scene *sc, irid_render_job *job, irid_err *err)
{
    memset(job, 0, sizeof *job);
    const irid_scene_camera *c = &sc->camera;
    memcpy(job->from, c->from, sizeof job->from);
    memcpy(job->at, c->at, sizeof job->at);
    memcpy(job->up, c->up, sizeof job->up);
    job->fov_deg = c->fov_deg;
    job->width = c->width;
    job->height = c->height;
    if (sc->nlights > IRID_RENDER_MAX_LIGHTS)
        return irid_scene_fail_at(sc, err, "lights", "%d lights; at most %d are supported",
                                  sc->nlights, IRID_RENDER_MAX_LIGHTS);
    for (int i = 0; i < sc->nlights; i++) {
        const irid_scene_light *l = &sc->lights[i];
        irid_render_light *o = &job->lights[job->nlights++];
        o->spectrum = spec_of(&l->spectrum);
        o->intensity = l->intensity;
        o->radius = l->radius;
        if (l->type == IRID_LIGHT_RECT) { /* radiance intensity x spectrum, as given */
            o->type = IRID_RLIGHT_RECT;
            memcpy(o->pos, l->position, sizeof o->pos);
            memcpy(o->edge_u, l->edge_u, sizeof o->edge_u);
            memcpy(o->edge_v, l->edge_v, sizeof o->edge_v);
            o->two_sided = l->two_sided;
        } else if (l->type == IRID_LIGHT_DIRECTIONAL) {
            o->type = IRID_RLIGHT_DIRECTIONAL; /* the kernel wants the direction towards the light */
            for (int k = 0; k < 3; k++)
                o->pos[k] = -l->direction[k];
        } else {
            o->type = l->type == IRID_LIGHT_SPHERE ? IRID_RLIGHT_SPHERE : IRID_RLIGHT_POINT;
            memcpy(o->pos, l->position, sizeof o->pos);
            if (o->type == IRID_RLIGHT_SPHERE) /* radiance on the sphere: seen from afar, intensity L pi r^2 */
                o->intensity = l->intensity * 3.14159265358979323846 * l->radius * l->radius;
        }
    }
    const irid_scene_environment *e = &sc->environment;
    if (e->present && e->has_map) {
        irid_env_map map;
        if (irid_env_map_load(e->map, &map, err) != 0) {
            char why[sizeof err->msg];
            snprintf(why, sizeof why, "%s", err->msg);
            return irid_scene_fail_at(sc, err, "environment.map", "%s", why);
        }
        if (map.clipped || map.negative)
            irid_logf(IRID_LOG_WARN,
                      "%s: %d texels with negative values read as 0, %d too saturated for the "
                      "RGB-to-spectrum uplift (their spectra are clipped at 0; docs/renderer.md)",
                      e->map, map.negative, map.clipped);
        job->env_map = map.coef;
        job->env_map_w = map.width;
        job->env_map_h = map.height;
        job->env_map_intensity = e->map_intensity;
    }
    job->env_intensity = e->present ? e->intensity : 0.0;
    job->env_type = e->type == IRID_ENV_GRADIENT ? IRID_RENV_GRADIENT
                    : e->type == IRID_ENV_SKY    ? IRID_RENV_SKY
                                                 : IRID_RENV_UNIFORM;
    memcpy(job->env_up, e->up, sizeof job->env_up);
    job->env_zenith = spec_of(job->env_type == IRID_RENV_GRADIENT ? &e->zenith : &e->spectrum);
    job->env_horizon = spec_of(job->env_type == IRID_RENV_GRADIENT ? &e->horizon : &e->spectrum);
    if (e->present && e->type == IRID_ENV_SKY) {
        job->sky_turbidity = e->turbidity;
        job->sky_sun_disc = e->sun;
        job->sky_ground_albedo = e->ground_albedo;
        if (e->has_sun_direction) {
            memcpy(job->sky_sun, e->sun_direction, sizeof job->sky_sun);
        } else { /* elevation and azimuth in the frame that takes +y to up (as the map's) */
            const double dr = 3.14159265358979323846 / 180.0;
            double el = e->sun_elevation_deg * dr, az = e->sun_azimuth_deg * dr, rt[9];
            double m[3] = {cos(el) * sin(az), sin(el), -cos(el) * cos(az)};
            irid_env_map_frame(e->up, rt); /* rows of R^T: world = R m */
            for (int k = 0; k < 3; k++)
                job->sky_sun[k] = rt[k] * m[0] + rt[3 + k] * m[1] + rt[6 + k] * m[2];
        }
        if (sc->nlights + (e->sun ? 1 : 0) > IRID_RENDER_MAX_LIGHTS)
            return irid_scene_fail_at(sc, err, "lights", "%d lights and the sky's sun; at most %d in all",
                                      sc->nlights, IRID_RENDER_MAX_LIGHTS);
    }

    if (sc->nobjects > IRID_RENDER_MAX_STACKS)
        return irid_scene_fail_at(sc, err, "objects", "%d objects; at most %d are supported",
                                  sc->nobjects, IRID_RENDER_MAX_STACKS);
    job->objects = calloc((size_t)(sc->nobjects > 0 ? sc->nobjects : 1), sizeof *job->objects);
    if (!job->objects)
        return irid_fail_code(err, IRID_E_NOMEM, "out of memory");
    for (int i = 0; i < sc->nobjects; i++) {
        const irid_scene_object *so = &sc->objects[i];
        irid_render_object *o = &job->objects[job->nobjects++];
        irid_patches_init(&o->patches);
        irid_patch_model m;
        irid_patches_init(&m);
        if (irid_scene_object_patches(sc, i, &m, err) != 0)
            return -1;
        for (int p = 0; p < m.count; p++) {
            int du = m.deg[2 * p], dv = m.deg[2 * p + 1], np = (du + 1) * (dv + 1);
            double *pts = malloc(sizeof(double) * 3 * (size_t)np);
            if (!pts) {
                irid_patches_free(&m);
                return irid_fail_code(err, IRID_E_NOMEM, "out of memory");
            }
            for (int q = 0; q < np; q++)
                irid_scene_transform_point(so->transform, m.pts + 3 * (m.first[p] + q), pts + 3 * q);
            int rc = irid_patches_add(&o->patches, du, dv, pts, err);
            free(pts);
            if (rc != 0) {
                irid_patches_free(&m);
                return -1;
            }
        }
        irid_patches_free(&m);
        const irid_scene_material *mt = &so->material;
        job->stacks[job->nstacks] = (irid_stack *)&mt->stack;
        o->stack = job->nstacks++;
        o->base = mt->base.type == IRID_BASE_DIFFUSE      ? IRID_RBASE_DIFFUSE
                  : mt->base.type == IRID_BASE_DIELECTRIC ? IRID_RBASE_DIELECTRIC
                                                          : IRID_RBASE_BLACK;
        o->albedo = spec_of(&mt->base.albedo);
        o->base_n = mt->base.n;
        o->roughness = mt->roughness;
        o->one_sided = mt->one_sided;
    }
    const irid_scene_render *r = &sc->render;
    char *film_code = NULL, *shape_code = NULL;
    if (irid_specialize_scene(sc, job, &film_code, &shape_code, err) != 0)
        return -1;
    job->modulation_code = film_code;
    job->shape_code = shape_code;
    job->march_max_steps = r->march_max_steps;
    for (int o = 0; o < job->nobjects; o++) /* render.march.split: absent automatic, 0 off */
        job->objects[o].split_extent = r->march_split < 0 ? 0.0 : r->march_split == 0 ? -1.0 : r->march_split;
    job->normal_method = r->normal == IRID_NORMAL_CHAIN     ? 2
                         : r->normal == IRID_NORMAL_CENTRAL ? 1
                                                            : 0;
    job->march_relax = r->march_relax;
    job->march_hint = r->march_distance == IRID_MARCH_DIST_CLIP       ? 0
                      : r->march_distance == IRID_MARCH_DIST_VERIFIED ? 2
                                                                      : 1;
    job->spp = r->spp;
    job->wavelengths = r->wavelengths;
    job->max_depth = r->max_depth;
    job->tile = r->tile;
    job->seed = r->seed;
    job->independent_samples = r->sampler == IRID_SAMPLER_INDEPENDENT;
    job->film_direct = r->film_direct;
    job->mis = r->mis;
    job->branches = r->branches == IRID_BRANCHES_ONE     ? IRID_RENDER_BRANCHES_ONE
                    : r->branches == IRID_BRANCHES_PROBE ? IRID_RENDER_BRANCHES_PROBE
                                                         : IRID_RENDER_BRANCHES_SPLIT;
    job->exact_split_off = r->split_off;
    job->lam_observer = r->lam_observer;
    job->adaptive_error = r->adaptive_error;
    job->adaptive_min_spp = r->adaptive_min_spp;
    return 0;
}

void irid_render_job_free(irid_render_job *job)
{
    free((char *)job->modulation_code);
    free((char *)job->shape_code);
    for (int i = 0; i < job->nobjects; i++)
        irid_patches_free(&job->objects[i].patches);
    free(job->objects);
    free(job->env_map);
    job->env_map = NULL;
}

