/* pipeline.c — preprocess, segment, target, with buffers per resolution. */
#include "perception_c/pipeline/pipeline.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "perception_c/common/clock.h"
#include "perception_c/segment/preprocess.h"
#include "perception_c/common/status.h"
#include "perception_c/segment/support.h"

struct pipeline {
    pnc_params     p;
    int            w, h;
    preprocessor  *pre;
    fh_segmenter  *fh;
    target_finder *tf;
    support_detector *sup;
    frame         *work;
    int32_t       *labels;
    uint8_t       *support;    /* w*h: 1 on a support-plane pixel */
    float         *fh_depth;   /* w*h: depth given to FH, support pixels 0 */
    fh_stats       stats;
    support_result sres;
    pipeline_timing timing;
};

pipeline *pipeline_create(const pnc_params *p)
{
    pipeline *pl = calloc(1, sizeof *pl);
    if (!pl) return NULL;
    pl->p = *p;
    /* support_fraction 1 means "nothing is support" (the thesis as written,
     * pnc-eval --baseline thesis): then no plane either. */
    if (pl->p.target.support_fraction >= 1.0) pl->p.support.enable = 0;
    pl->work = frame_create();
    if (!pl->work) {
        free(pl);
        return NULL;
    }
    return pl;
}

static void release_sized(pipeline *pl)
{
    preprocess_destroy(pl->pre);
    fh_destroy(pl->fh);
    target_destroy(pl->tf);
    support_destroy(pl->sup);
    free(pl->labels);
    free(pl->support);
    free(pl->fh_depth);
    pl->pre = NULL;
    pl->fh = NULL;
    pl->tf = NULL;
    pl->sup = NULL;
    pl->labels = NULL;
    pl->support = NULL;
    pl->fh_depth = NULL;
    pl->w = pl->h = 0;
}

void pipeline_destroy(pipeline *pl)
{
    if (!pl) return;
    release_sized(pl);
    frame_destroy(pl->work);
    free(pl);
}

static int size_for(pipeline *pl, int w, int h, char *err, size_t err_len)
{
    if (pl->w == w && pl->h == h) return PNC_OK;
    release_sized(pl);
    pl->pre = preprocess_create(w, h, &pl->p.preprocess);
    pl->fh = fh_create(w, h, &pl->p.fh, err, err_len);
    pl->tf = target_create(w, h);
    pl->sup = support_create(w, h);
    pl->labels = malloc((size_t)w * h * sizeof *pl->labels);
    pl->support = calloc((size_t)w * h, 1);
    pl->fh_depth = malloc((size_t)w * h * sizeof *pl->fh_depth);
    if (!pl->fh) {
        release_sized(pl);
        return PNC_E_CONFIG;
    }
    if (!pl->pre || !pl->tf || !pl->sup || !pl->labels || !pl->support || !pl->fh_depth ||
        frame_resize(pl->work, w, h)) {
        release_sized(pl);
        snprintf(err, err_len, "out of memory for a %dx%d frame", w, h);
        return PNC_E_INTERNAL;
    }
    pl->w = w;
    pl->h = h;
    return PNC_OK;
}

int pipeline_segment(pipeline *pl, const frame *raw, char *err, size_t err_len)
{
    int rc = size_for(pl, raw->width, raw->height, err, err_len);
    if (rc) return rc;
    double t0 = pnc_now_ms();
    if ((rc = preprocess_run(pl->pre, raw, pl->work))) {
        snprintf(err, err_len, "preprocess failed");
        return rc;
    }
    double t1 = pnc_now_ms();
    /* The support planes first. FH then sees their pixels as having no
     * depth: an edge between the table and an object is charged
     * fh.missing_depth_mm, an edge within the table only its colour, so the
     * table stays whole (no bands) and keeps out of the objects' segments. */
    const float *depth = pl->work->depth_mm;
    support_detect(pl->sup, pl->work, &pl->p.support, pl->support, &pl->sres);
    if (pl->sres.n_support_px > 0) {
        const size_t n = (size_t)pl->w * pl->h;
        for (size_t i = 0; i < n; i++) pl->fh_depth[i] = pl->support[i] ? 0.0f : depth[i];
        depth = pl->fh_depth;
    }
    double t2 = pnc_now_ms();
    fh_segment(pl->fh, pl->work->rgb, depth, pl->labels, &pl->stats);
    /* One segment per object off the table. Only under a calibration: then
     * the support is the table and the floor, which part the objects; the
     * largest plane of an uncalibrated frame (a carpet under a laptop and a
     * box side by side) need not. */
    if (pl->sres.n_support_px > 0 && pl->work->has_calib_file)
        support_merge_segments(pl->sup, pl->work, pl->support, &pl->p.support, pl->labels,
                               &pl->stats.n_segments);
    double t3 = pnc_now_ms();
    pl->timing.preprocess_ms = t1 - t0;
    pl->timing.support_ms = t2 - t1;
    pl->timing.segment_ms = t3 - t2;
    return PNC_OK;
}

/* The support plane the hit stands on, for the grasp's filter: of the
 * frame's planes, the nearest under the hit. Only under a calibration
 * file, where the planes are the table and the floor, found over the
 * whole frame; the grasp's own fit sees only the table round the object
 * (a few hundred points beside a banana) and came out tilted: on seed 7
 * more than 3 deg on 115 of 197 grasps (median 3.6, max 24), leaving
 * table points in the object's cloud. */
static void support_under_hit(const pipeline *pl, target_result *r)
{
    r->has_support = 0;
    if (!pl->work->has_calib_file)
        return;
    double best = INFINITY;
    for (int i = 0; i < pl->sres.n_planes; i++) {
        const support_plane *s = &pl->sres.planes[i];
        const double h = support_plane_dist(s, r->hit_cam);
        if (h < -pl->p.support.dist_m || h >= best)
            continue;
        best = h;
        for (int a = 0; a < 3; a++)
            r->support_cam[a] = (float)s->n_cam[a];
        r->support_cam[3] = (float)s->d_m;
        r->has_support = 1;
    }
}

int pipeline_target(pipeline *pl, const int *uv, target_result *r, char *err, size_t err_len)
{
    if (!pl->labels) {
        snprintf(err, err_len, "pipeline_target before pipeline_segment");
        return PNC_E_USAGE;
    }
    double t0 = pnc_now_ms();
    const uint8_t *sup = pl->sres.n_support_px > 0 ? pl->support : NULL;
    int rc = uv ? target_from_pixel(pl->tf, pl->work, pl->labels, sup, uv[0], uv[1],
                                    &pl->p.target, r, err, err_len)
                : target_from_skeleton(pl->tf, pl->work, pl->labels, sup, &pl->p.target, r, err,
                                       err_len);
    if (rc == PNC_OK) support_under_hit(pl, r);
    pl->timing.target_ms = pnc_now_ms() - t0;
    return rc;
}

const frame *pipeline_frame(const pipeline *pl) { return pl->work; }
const int32_t *pipeline_labels(const pipeline *pl) { return pl->labels; }
const uint8_t *pipeline_support(const pipeline *pl) { return pl->support; }
const support_result *pipeline_support_planes(const pipeline *pl) { return &pl->sres; }
const fh_stats *pipeline_stats(const pipeline *pl) { return &pl->stats; }
const pipeline_timing *pipeline_timings(const pipeline *pl) { return &pl->timing; }
fh_segmenter *pipeline_segmenter(pipeline *pl) { return pl->fh; }
