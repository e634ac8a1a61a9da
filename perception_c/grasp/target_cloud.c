/* target_cloud.c — target_result to grasp_input (see target_cloud.h). */
#include "perception_c/grasp/target_cloud.h"

#include <stdlib.h>
#include <string.h>

#include "perception_c/common/status.h"

int target_cloud_reserve(target_cloud *c, size_t n)
{
    if (n <= c->cap) return PNC_OK;
    target_cloud_free(c);
    c->raw = malloc(n * sizeof *c->raw);
    c->ext = malloc(n * sizeof *c->ext);
    if (!c->raw || !c->ext) { target_cloud_free(c); return PNC_E_INTERNAL; }
    c->cap = n;
    return PNC_OK;
}

void target_cloud_free(target_cloud *c)
{
    free(c->raw);
    free(c->ext);
    memset(c, 0, sizeof *c);
}

void target_cloud_fill(target_cloud *c, const target_result *t, const frame *loaded,
                       grasp_input *in)
{
    for (size_t i = 0; i < t->n_raw; i++)
        memcpy(c->raw[i], t->p_raw[i].xyz, sizeof c->raw[i]);
    for (size_t i = 0; i < t->n_extended; i++)
        memcpy(c->ext[i], t->p_extended[i].xyz, sizeof c->ext[i]);
    c->image.rgb = loaded->rgb;
    c->image.width = loaded->width;
    c->image.height = loaded->height;
    c->image.fx = loaded->cam.fx;
    c->image.fy = loaded->cam.fy;
    c->image.cx = loaded->cam.cx;
    c->image.cy = loaded->cam.cy;
    memset(in, 0, sizeof *in);
    in->raw = (const float (*)[3])c->raw;
    in->n_raw = (int)t->n_raw;
    in->ext = (const float (*)[3])c->ext;
    in->n_ext = (int)t->n_extended;
    in->ext_object = t->object;
    in->image = &c->image;
    in->support_cam = t->has_support ? t->support_cam : NULL;
}
