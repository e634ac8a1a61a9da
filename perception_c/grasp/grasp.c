/* grasp.c — the pipeline from target clouds to pose; see grasp.h. */
#include "perception_c/grasp/grasp.h"

#include "perception_c/common/attrs.h"
#include "perception_c/common/clock.h"
#include "perception_c/common/status.h"
#include "perception_c/grasp/cloud_filter.h"
#include "perception_c/grasp/collide.h"
#include "perception_c/grasp/normals.h"
#include "perception_c/grasp/pose.h"
#include "perception_c/grasp/seal.h"
#include "perception_c/grasp/seam.h"
#include "perception_c/grasp/voxel_index.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    float key;
    int   idx;
} keyed;

struct grasp_ctx {
    int            cap;
    cloud_filter  *cf;
    voxel_index   *vi;        /* the final cloud */
    voxel_index   *obst;      /* obstacles, robot frame */
    int           *keep1, *keep2, *keep3, *src;   /* keep3: free after the filters, the
                                                     tube scan's points (prefer_tube_flank) */
    float        (*a)[3], (*b)[3], (*cloud)[3];
    float        (*nraw)[3], (*nrm)[3];
    float        (*obst_pts)[3];
    float         *score;
    int           *count;
    seam_map       seam;      /* line pixels of the target's pixel box, once per frame */
    float         *cell_area; /* d(1st) x d(3rd nearest): the surface each point stands for */
    int           *nbr;       /* cap * NORMALS_K_MAX */
    keyed         *order;
    int            scratch[SEAL_POINTS_MAX];
};

#define CHECK(cond, ...) do { if (!(cond)) { snprintf(err, err_len, __VA_ARGS__); return PNC_E_CONFIG; } } while (0)

int grasp_params_check(const grasp_params *p, char *err, size_t err_len)
{
    const grasp_cloud_params *c = &p->cloud;
    const grasp_suction_params *s = &p->suction;
    CHECK(c->filter == GRASP_FILTER_THESIS || c->filter == GRASP_FILTER_CONNECTED ||
          c->filter == GRASP_FILTER_OBJECT,
          "[cloud] filter: must be thesis, connected or object");
    CHECK(isfinite(c->two_cloud_sigma_k), "[cloud] two_cloud_sigma_k: must be finite");
    CHECK(c->plane_dist_m > 0.0f && c->plane_dist_m < 1.0f, "[cloud] plane_dist_m: must be in (0, 1)");
    CHECK(c->plane_iters >= 1 && c->plane_iters <= 100000, "[cloud] plane_iters: must be in [1, 100000]");
    CHECK(c->plane_min_frac >= 0.0f && c->plane_min_frac <= 1.0f, "[cloud] plane_min_frac: must be in [0, 1]");
    CHECK(c->plane_up_max_deg >= 0.0 && c->plane_up_max_deg <= 90.0, "[cloud] plane_up_max_deg: must be in [0, 90]");
    CHECK(c->connect_m > 0.0f && c->connect_m < 1.0f, "[cloud] connect_m: must be in (0, 1)");
    CHECK(c->grow_sigma_k >= 0.0f, "[cloud] grow_sigma_k: must be >= 0");
    CHECK(c->min_points >= 3, "[cloud] min_points: must be >= 3");
    CHECK(c->sor_k >= 1 && c->sor_k <= 63, "[cloud] sor_k: must be in [1, 63]");
    CHECK(c->sor_n_sigma > 0.0f, "[cloud] sor_n_sigma: must be > 0");
    CHECK(c->uniform_dmin_m >= 0.0f && c->uniform_dmin_m < 0.1f, "[cloud] uniform_dmin_m: must be in [0, 0.1)");
    CHECK(c->index_cell_m >= 0.001f && c->index_cell_m <= 0.2f, "[cloud] index_cell_m: must be in [0.001, 0.2]");
    CHECK(p->normals.k >= 3 && p->normals.k <= NORMALS_K_MAX, "[normals] k: must be in [3, %d]", NORMALS_K_MAX);
    CHECK(s->tool.cup_radius_m > 0.001f && s->tool.cup_radius_m < 0.2f, "[grasp] cup_radius_m: must be in (0.001, 0.2)");
    CHECK(s->score.nbhd_factor >= 1.0f && s->score.nbhd_factor <= 5.0f, "[grasp] nbhd_factor: must be in [1, 5]");
    CHECK(s->select.k_best >= 0, "[grasp] k_best: must be >= 0");
    CHECK(s->select.centre == GRASP_CENTRE_CENTROID || s->select.centre == GRASP_CENTRE_BBOX,
          "[grasp] centre: must be centroid or bbox");
    CHECK(s->select.centre_horizontal == 0 || s->select.centre_horizontal == 1, "[grasp] centre_horizontal: must be 0 or 1");
    CHECK(s->seal.spread_max_m >= 0.0 && s->seal.spread_max_m < 0.1, "[grasp] seal_spread_max_m: must be in [0, 0.1)");
    CHECK(s->seal.press_m >= 0.0 && s->seal.press_m < 0.05, "[grasp] seal_press_m: must be in [0, 0.05)");
    CHECK(s->fit.disc == 0 || s->fit.disc == 1, "[grasp] seal_fit_disc: must be 0 or 1");
    CHECK(s->seal.rms_quadric == 0 || s->seal.rms_quadric == 1, "[grasp] seal_rms_quadric: must be 0 or 1");
    CHECK(s->fit.iters >= 0 && s->fit.iters <= 5, "[grasp] seal_fit_iters: must be in [0, 5]");
    CHECK(s->fit.outer >= 0.0 && s->fit.outer <= 3.0, "[grasp] seal_fit_outer: must be in [0, 3]");
    CHECK(s->fit.outlier_k >= 0.0, "[grasp] seal_fit_outlier_k: must be >= 0");
    CHECK(s->fit.refine_max_deg >= 0.0 && s->fit.refine_max_deg <= 90.0,
          "[grasp] seal_fit_refine_max_deg: must be in [0, 90]");
    CHECK(s->fit.tube_radius_max_m >= 0.0 && s->fit.tube_radius_max_m <= 0.1,
          "[grasp] seal_fit_tube_radius_max_m: must be in [0, 0.1]");
    CHECK(s->fit.tube_half_len_m >= 0.0 && s->fit.tube_half_len_m <= 0.1,
          "[grasp] seal_fit_tube_half_len_m: must be in [0, 0.1]");
    CHECK(s->fit.tube_ratio_max >= 0.0 && s->fit.tube_ratio_max <= 1.0, "[grasp] seal_fit_tube_ratio_max: must be in [0, 1]");
    CHECK(s->seal.axis_agree_deg >= 0.0 && s->seal.axis_agree_deg <= 90.0, "[grasp] seal_axis_agree_deg: must be in [0, 90]");
    CHECK(s->select.prefer_m >= 0.0 && s->select.prefer_m <= 0.1, "[grasp] seal_prefer_m: must be in [0, 0.1]");
    CHECK(s->select.prefer_max >= 1, "[grasp] seal_prefer_max: must be >= 1");
    CHECK(s->select.prefer_gain_m >= 0.0 && s->select.prefer_gain_m < 0.05, "[grasp] seal_prefer_gain_m: must be in [0, 0.05)");
    CHECK(s->select.tube_window_m >= 0.0 && s->select.tube_window_m <= 0.1, "[grasp] seal_tube_window_m: must be in [0, 0.1]");
    CHECK(s->select.tube_along_m >= 0.0 && s->select.tube_along_m <= 0.1, "[grasp] seal_tube_along_m: must be in [0, 0.1]");
    CHECK(s->select.tube_gain_m >= 0.0 && s->select.tube_gain_m < 0.01, "[grasp] seal_tube_gain_m: must be in [0, 0.01)");
    CHECK(s->select.level_noise_ratio >= 0.0 && s->select.level_noise_ratio <= 100.0,
          "[grasp] level_noise_ratio: must be in [0, 100]");
    CHECK(s->select.level_band_m > 0.0 && s->select.level_band_m <= 0.05, "[grasp] level_band_m: must be in (0, 0.05]");
    CHECK(s->seam.check == 0 || s->seam.check == 1, "[grasp] seam_check: must be 0 or 1");
    CHECK(s->seam.rel_margin >= 0.0 && s->seam.rel_margin <= 1.0, "[grasp] seam_rel_margin: must be in [0, 1]");
    CHECK(s->seam.abs_margin >= 0.0 && s->seam.abs_margin <= 255.0, "[grasp] seam_abs_margin: must be in [0, 255]");
    CHECK(s->seam.max_width_px >= 1 && s->seam.max_width_px <= 3, "[grasp] seam_max_width_px: must be in [1, 3]");
    CHECK(s->seam.min_len_px >= 1, "[grasp] seam_min_len_px: must be >= 1");
    CHECK(s->seam.gap_px >= 0 && s->seam.gap_px <= 3, "[grasp] seam_gap_px: must be in [0, 3]");
    CHECK(s->seam.band_m >= 0.0 && s->seam.band_m < 0.05, "[grasp] seam_band_m: must be in [0, 0.05)");
    CHECK(s->select.max_candidates >= 1, "[grasp] max_candidates: must be >= 1");
    CHECK(s->pose.approach_m > 0.0f && s->pose.approach_m <= 0.3f, "[grasp] approach_m: must be in (0, 0.3]");
    CHECK(s->ring.sectors >= 1 && s->ring.sectors <= SEAL_SECTORS_MAX, "[grasp] seal_sectors: must be in [1, %d]", SEAL_SECTORS_MAX);
    CHECK(s->ring.inner >= 0.0f && s->ring.inner < s->ring.outer && s->ring.outer <= 3.0f,
          "[grasp] seal_ring_inner, seal_ring_outer: must satisfy 0 <= inner < outer <= 3");
    CHECK(s->angle.max_tilt_deg >= 0.0f && s->angle.max_tilt_deg <= 180.0f, "[grasp] max_tilt_deg: must be in [0, 180]");
    CHECK(s->reach.min_m >= 0.0f && s->reach.min_m < s->reach.max_m, "[grasp] reach_min_m: must be < reach_max_m");
    for (int a = 0; a < 3; a++)
        CHECK(s->reach.ws_min_m[a] < s->reach.ws_max_m[a], "[grasp] workspace_min_%c_m: must be below workspace_max_%c_m", "xyz"[a], "xyz"[a]);
    CHECK(s->collision.voxel_m >= 0.002f && s->collision.voxel_m <= 0.1f, "[grasp] collision_voxel_m: must be in [0.002, 0.1]");
    CHECK(s->tool.cup_length_m > 0.0f && s->tool.tool_length_m >= 0.0f && s->tool.tool_radius_m >= 0.0f,
          "[grasp] cup_length_m, tool_length_m, tool_radius_m: must be positive");
    return PNC_OK;
}

const char *grasp_reject_name(int r)
{
    static const char *names[GRASP_REJ_COUNT] = { "forbidden", "approach_angle", "reach", "seal", "collision" };
    return (r >= 0 && r < GRASP_REJ_COUNT) ? names[r] : "?";
}

const char *grasp_status_name(int status)
{
    switch (status) {
    case PNC_OK:            return "ok";
    case PNC_E_CONFIG:      return "bad_configuration";
    case PNC_E_INTERNAL:    return "bad_input";
    case PNC_E_EMPTY_CLOUD: return "empty_cloud";
    case PNC_E_NO_GRASP:    return "no_grasp";
    default:                return "?";
    }
}

const char *grasp_seal_name(int s)
{
    static const char *names[] = { "unchecked", "verified", "unverified", "failed" };
    return (s >= 0 && s <= GRASP_SEAL_FAILED) ? names[s] : "?";
}

const char *grasp_stage_name(int s)
{
    static const char *names[GRASP_STAGE_COUNT] = { "two_cloud", "sor", "uniform", "transform",
                                                    "normals", "score", "seam", "select" };
    return (s >= 0 && s < GRASP_STAGE_COUNT) ? names[s] : "?";
}

grasp_ctx *grasp_ctx_create(int max_points)
{
    if (max_points < 1 || max_points > (1 << 24))
        return NULL;
    grasp_ctx *g = calloc(1, sizeof *g);
    if (!g)
        return NULL;
    size_t n = (size_t)max_points;
    g->cap = max_points;
    g->cf = cloud_filter_create(max_points);
    g->vi = voxel_index_create(max_points);
    g->obst = voxel_index_create(2 * max_points);
    g->keep1 = malloc(n * sizeof *g->keep1);
    g->keep2 = malloc(n * sizeof *g->keep2);
    g->keep3 = malloc(n * sizeof *g->keep3);
    g->src = malloc(n * sizeof *g->src);
    g->a = malloc(n * sizeof *g->a);
    g->b = malloc(n * sizeof *g->b);
    g->cloud = malloc(n * sizeof *g->cloud);
    g->nraw = malloc(n * sizeof *g->nraw);
    g->nrm = malloc(n * sizeof *g->nrm);
    g->obst_pts = malloc(2 * n * sizeof *g->obst_pts);
    g->score = malloc(n * sizeof *g->score);
    g->count = malloc(n * sizeof *g->count);
    int seam_rc = seam_map_init(&g->seam, max_points);
    g->cell_area = malloc(n * sizeof *g->cell_area);
    g->nbr = malloc(n * NORMALS_K_MAX * sizeof *g->nbr);
    g->order = malloc(n * sizeof *g->order);
    if (!g->cf || !g->vi || !g->obst || !g->keep1 || !g->keep2 || !g->keep3 || !g->src || !g->a ||
        !g->b || !g->cloud || !g->nraw || !g->nrm || !g->obst_pts || !g->score || !g->count ||
        !g->nbr || !g->order || seam_rc != 0 || !g->cell_area) {
        grasp_ctx_destroy(g);
        return NULL;
    }
    return g;
}

void grasp_ctx_destroy(grasp_ctx *g)
{
    if (!g)
        return;
    cloud_filter_destroy(g->cf);
    voxel_index_destroy(g->vi);
    voxel_index_destroy(g->obst);
    free(g->keep1); free(g->keep2); free(g->keep3); free(g->src);
    free(g->a); free(g->b); free(g->cloud); free(g->nraw); free(g->nrm);
    free(g->obst_pts); free(g->score); free(g->count); free(g->cell_area); free(g->nbr); free(g->order);
    seam_map_free(&g->seam);
    free(g);
}

static int all_finite(const float (*p)[3], int n, int *bad)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(p[i][0]) || !isfinite(p[i][1]) || !isfinite(p[i][2])) {
            *bad = i;
            return 0;
        }
    return 1;
}

static int by_key_desc(const void *x, const void *y)
{
    const keyed *a = x, *b = y;
    if (a->key != b->key)
        return a->key < b->key ? 1 : -1;
    return a->idx - b->idx;
}

static int by_key_asc(const void *x, const void *y)
{
    return by_key_desc(y, x);
}

/* In-place heapsort: qsort may allocate (glibc's merge sort), and the
 * per-frame path allocates nothing. */
static void sift_down(keyed *a, size_t root, size_t n, int (*cmp)(const void *, const void *))
{
    for (;;) {
        size_t child = 2 * root + 1;
        if (child >= n)
            return;
        if (child + 1 < n && cmp(&a[child], &a[child + 1]) < 0)
            child++;
        if (cmp(&a[root], &a[child]) >= 0)
            return;
        keyed t = a[root];
        a[root] = a[child];
        a[child] = t;
        root = child;
    }
}

static void sort_keyed(keyed *a, size_t n, int (*cmp)(const void *, const void *))
{
    if (n < 2)
        return;
    for (size_t i = n / 2; i-- > 0;)
        sift_down(a, i, n, cmp);
    for (size_t end = n - 1; end > 0; end--) {
        keyed t = a[0];
        a[0] = a[end];
        a[end] = t;
        sift_down(a, 0, end, cmp);
    }
}

static float dot3(const float a[3], const float b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void record(grasp_result *r, const float p[3], const float n[3], float score, int why, float value)
{
    r->n_rejected[why]++;
    if (r->n_recorded < GRASP_MAX_RECORDED) {
        grasp_rejected *x = &r->rejected[r->n_recorded++];
        memcpy(x->p_m, p, sizeof x->p_m);
        memcpy(x->n, n, sizeof x->n);
        x->score = score;
        x->reason = why;
        x->value = value;
    }
}

/* The obstacle points: P_extended minus the object, plus the caller's. */
static int build_obstacles(grasp_ctx *g, const grasp_params *p, const rigid3 *T,
                           const grasp_input *in, int n_filtered, const float plane[4])
{
    /* keep1 is sorted: mark by a merge walk. */
    int m = 0, k = 0;
    for (int i = 0; i < in->n_ext; i++) {
        if (k < n_filtered && g->keep1[k] == i) {
            k++;
            continue;
        }
        memcpy(g->obst_pts[m++], in->ext[i], sizeof g->obst_pts[0]);
    }
    for (int i = 0; i < in->n_obstacles && m < 2 * g->cap; i++)
        memcpy(g->obst_pts[m++], in->obstacles[i], sizeof g->obst_pts[0]);
    rigid3_apply(T, (const float (*)[3])g->obst_pts, m, g->obst_pts);
    /* With the table as a slab, its points would only inflate it by a
     * voxel: drop them (and the object's foot the plane step cut). */
    if (plane) {
        int w = 0;
        for (int i = 0; i < m; i++) {
            const float *q = g->obst_pts[i];
            if (plane[0] * q[0] + plane[1] * q[1] + plane[2] * q[2] + plane[3] > p->cloud.plane_dist_m)
                memmove(g->obst_pts[w++], q, sizeof g->obst_pts[0]);
        }
        m = w;
    }
    return voxel_index_build(g->obst, (const float (*)[3])g->obst_pts, m, p->suction.collision.voxel_m);
}

/* What the candidate checks need; one per run. */
typedef struct {
    grasp_ctx          *g;
    const grasp_params *p;
    const rigid3       *T;
    const grasp_input  *in;
    grasp_result       *r;
    const float       (*cloud)[3];
    const float       (*nrm)[3];
    float               view[3];       /* the camera, robot frame */
    int                 obst_ready;
    float               cos_tilt;
    int                 check_angle;   /* the angle limit is about the robot's up axis:
                                          meaningless for another set-up (ignore_reach) */
    int                 flattest;      /* pass 0: the candidate (order index) that failed the
                                          seal on its curvature alone with the smallest
                                          predicted spread, -1 none: pass 2 tries it first */
    float               flattest_spread;
    int                 cur;           /* order index of the candidate being tried */
    const seam_view    *seam;          /* the frame's line pixels, NULL: no seam test */
    const float        *fixed_axis;    /* non-NULL: the cup's axis whatever the fits say
                                          (the level top's) */
    int                 scan;          /* the competition among verified spots: pass 0's
                                          test, nothing counted or recorded */
} select_env;

static float tilt_deg(const float axis[3])
{
    return acosf(fmaxf(-1.0f, fminf(1.0f, axis[2]))) * 180.0f / (float)M_PI;
}

/* The cup's axis at point i: the mean normal within R_g (Figure 35 steps
 * 15-17), point i's own normal where they cancel. */
static void mean_normal_axis(const select_env *e, int i, float axis[3])
{
    grasp_ctx *g = e->g;
    int cnt = voxel_index_radius(g->vi, e->cloud[i], (float)e->p->suction.tool.cup_radius_m, g->scratch,
                                 SEAL_POINTS_MAX);
    if (cnt > SEAL_POINTS_MAX)
        cnt = SEAL_POINTS_MAX;
    double s[3] = { 0, 0, 0 };
    for (int t = 0; t < cnt; t++)
        for (int a = 0; a < 3; a++)
            s[a] += e->nrm[g->scratch[t]][a];
    double sl = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    for (int a = 0; a < 3; a++)
        axis[a] = sl > 1e-12 ? (float)(s[a] / sl) : e->nrm[i][a];
}

/* The distance of q to the first forbidden ball that holds it, or -1. */
static float forbidden_dist(const grasp_input *in, const float q[3])
{
    for (int f = 0; f < in->n_forbid; f++) {
        const grasp_forbid *fb = &in->forbid[f];
        float d[3] = { q[0] - fb->c_m[0], q[1] - fb->c_m[1], q[2] - fb->c_m[2] };
        float dist = sqrtf(dot3(d, d));
        if (dist <= fb->r_m)
            return dist;
    }
    return -1.0f;
}

/* The seal test's parameters at q: depth noise grows as z^2, and the
 * tolerances follow it. */
static seal_params seal_params_at(const grasp_suction_params *sp, const float q[3], const float view[3])
{
    float dv[3] = { q[0] - view[0], q[1] - view[1], q[2] - view[2] };
    float sigma = (float)sp->seal.noise_per_m2 * dot3(dv, dv);
    return (seal_params){
        .radius_m = (float)sp->tool.cup_radius_m,
        .rms_max_m = sqrtf((float)(sp->seal.rms_max_m * sp->seal.rms_max_m) + sigma * sigma),
        .height_tol_m = fmaxf((float)sp->seal.height_tol_m, 2.0f * sigma),
        .ring_inner = (float)sp->ring.inner,
        .ring_outer = (float)sp->ring.outer,
        .sectors = sp->ring.sectors,
        .sector_on_frac = (float)sp->ring.sector_on_frac,
        .min_expected = (float)sp->ring.min_expected,
        .min_coverage = (float)sp->ring.min_coverage,
        .spread_max_m = (float)sp->seal.spread_max_m,
        .press_m = (float)sp->seal.press_m,
        .fit_disc = sp->fit.disc,
        .fit_outer = (float)sp->fit.outer,
        .fit_iters = sp->fit.iters,
        .fit_outlier_k = (float)sp->fit.outlier_k,
        .refine_max_deg = (float)sp->fit.refine_max_deg,
        .agree_max_deg = (float)sp->seal.axis_agree_deg,
        .rms_of_quadric = sp->seal.rms_quadric,
        .tube_radius_max_m = (float)sp->fit.tube_radius_max_m,
        .tube_ratio_max = (float)sp->fit.tube_ratio_max,
        .tube_half_len_m = (float)sp->fit.tube_half_len_m,
        .noise_k = (float)sp->ring.noise_k,
        .noise_tol_max_m = (float)sp->ring.noise_tol_max_m,
    };
}

/* Local density at point i from the spacing of its nearest neighbours
 * (not from a count in a ball, which halves at an edge and would make an
 * edge look like sparse data). */
static float local_density(const select_env *e, int i)
{
    const grasp_ctx *g = e->g;
    const grasp_suction_params *sp = &e->p->suction;
    float R = (float)(sp->score.nbhd_factor * sp->tool.cup_radius_m);
    const int *nb = g->nbr + (size_t)i * e->p->normals.k;
    double area = 0.0;
    int na = 0;
    for (int t = 0; t < e->p->normals.k && nb[t] >= 0; t++, na++)
        area += g->cell_area[nb[t]];
    return na > 0 && area > 0.0 ? (float)(na / area) : (float)g->count[i] / ((float)M_PI * R * R);
}

/* Pass 0's record of a candidate that fails the seal only on its curvature
 * or gap: the flattest of them, pass 2's first try. Only near the centre
 * (seal_prefer_m beyond the first candidate): the smallest of many noisy
 * predictions is biased low, and far out it is a flank. */
static void note_flattest(select_env *e, const seal_report *rep)
{
    const grasp_ctx *g = e->g;
    float worst = fmaxf(rep->spread_m, rep->gap_m);
    double prefer_m = e->p->suction.select.prefer_m;
    int near = prefer_m <= 0.0 || g->order[e->cur].key <= g->order[0].key + (float)prefer_m;
    if ((rep->why == SEAL_WHY_CURVED || rep->why == SEAL_WHY_GAP) && isfinite(worst) && near &&
        (e->flattest < 0 || worst < e->flattest_spread)) {
        e->flattest = e->cur;
        e->flattest_spread = worst;
    }
}

/* The seal check (and the axis from the seal disc's plane) at candidate
 * i: *verified gets its grasp_seal_state, axis may turn to the fitted
 * plane's normal. 0: the candidate goes on; -1: rejected in this pass
 * (recorded unless quiet). */
static int check_seal(select_env *e, int i, float axis[3], int pass, int quiet, seal_report *rep,
                      int *verified)
{
    const grasp_suction_params *sp = &e->p->suction;
    grasp_result *r = e->r;
    const float *q = e->cloud[i];
    memset(rep, 0, sizeof *rep);
    rep->spread_m = rep->gap_m = rep->tube_rise_m = NAN;
    *verified = GRASP_SEAL_UNCHECKED;
    if (!sp->seal.check && !sp->fit.axis_from_plane)
        return 0;
    seal_params seal = seal_params_at(sp, q, e->view);
    seal_verdict v = seal_check(&seal, e->g->vi, e->cloud, sp->seal.check ? e->seam : NULL, q, axis,
                                local_density(e, i), e->g->scratch, rep);
    if (sp->fit.axis_from_plane && rep->n_ring >= 6)
        memcpy(axis, rep->plane_normal, 3 * sizeof *axis);
    *verified = v == SEAL_OK ? GRASP_SEAL_VERIFIED
              : v == SEAL_UNKNOWN ? GRASP_SEAL_UNVERIFIED : GRASP_SEAL_FAILED;
    if (!sp->seal.check)
        return 0;
    if (v == SEAL_BAD && pass < 2) {
        if (!quiet) {
            record(r, q, axis, e->g->score[i], GRASP_REJ_SEAL,
                   rep->rms_m > seal.rms_max_m ? rep->rms_m : rep->coverage);
            r->n_seal_why[rep->why]++;
            note_flattest(e, rep);
        }
        return -1;
    }
    if (v == SEAL_UNKNOWN && pass == 0) {
        if (!quiet) {
            record(r, q, axis, e->g->score[i], GRASP_REJ_SEAL, -1.0f);   /* -1: cannot judge */
            r->n_seal_why[rep->why]++;
        }
        return -1;
    }
    return 0;
}

/* The distance from the shoulder of the first of the contact and the
 * approach point that lies outside the workspace or the reach, or -1. */
static float out_of_reach(const grasp_reach_params *rp, const float q[3], const float appr[3])
{
    for (int k = 0; k < 2; k++) {
        const float *x = k == 0 ? q : appr;
        int out = 0;
        for (int a = 0; a < 3; a++)
            if (x[a] < rp->ws_min_m[a] || x[a] > rp->ws_max_m[a])
                out = 1;
        float d[3] = { x[0] - (float)rp->origin_m[0], x[1] - (float)rp->origin_m[1],
                       x[2] - (float)rp->origin_m[2] };
        float dist = sqrtf(dot3(d, d));
        if (out || dist < rp->min_m || dist > rp->max_m)
            return dist;
    }
    return -1.0f;
}

/* COLLIDE_FREE, or what the tool at q along axis hits. The obstacles are
 * built on the first call of a run. */
static int tool_collides(select_env *e, const float q[3], const float axis[3])
{
    const grasp_suction_params *sp = &e->p->suction;
    const float *table = (sp->collision.table_obstacle && e->r->have_plane) ? e->r->plane_robot : NULL;
    if (!e->obst_ready) {
        build_obstacles(e->g, e->p, e->T, e->in, e->r->n_filtered, table);
        e->obst_ready = 1;
    }
    collide_tool tool = {
        .cup_radius_m = (float)sp->tool.cup_radius_m,
        .cup_length_m = (float)sp->tool.cup_length_m,
        .tool_radius_m = (float)sp->tool.tool_radius_m,
        .tool_length_m = (float)sp->tool.tool_length_m,
        .clearance_m = (float)sp->collision.clearance_m,
        .approach_m = (float)sp->pose.approach_m,
        .margin_m = (float)sp->collision.margin_m,
    };
    return collide_tool_check(&tool, q, axis, e->g->obst, table);
}

/* Checks candidate point i; on success fills the pose into r and returns
 * 0, else records the rejection and returns -1. pass 1 accepts a seal the
 * cloud cannot judge, pass 2 one that fails it; later passes record
 * nothing for the candidates pass 0 saw. */
static int try_candidate(select_env *e, int i, float centre_dist, int pass)
{
    const grasp_suction_params *sp = &e->p->suction;
    grasp_result *r = e->r;
    const float *q = e->cloud[i];
    float sc = e->g->score[i];
    int quiet = pass > 0 || e->scan;   /* the first pass recorded this candidate already */
#define REJECT(why, value) do { if (!quiet) record(r, q, axis, sc, (why), (value)); return -1; } while (0)
    if (!quiet)
        r->n_tried++;
    float axis[3];
    if (e->fixed_axis)
        memcpy(axis, e->fixed_axis, sizeof axis);
    else
        mean_normal_axis(e, i, axis);
    float dist = forbidden_dist(e->in, q);
    if (dist >= 0.0f)
        REJECT(GRASP_REJ_FORBIDDEN, dist);
    /* The cheap angle test first, on the mean normal; again below on the
     * axis the seal fit gives. */
    if (e->check_angle && axis[2] < e->cos_tilt)
        REJECT(GRASP_REJ_ANGLE, tilt_deg(axis));
    seal_report rep;
    int verified;
    if (check_seal(e, i, axis, pass, quiet, &rep, &verified) != 0)
        return -1;
    if (e->fixed_axis)
        memcpy(axis, e->fixed_axis, sizeof axis);
    if (e->check_angle && axis[2] < e->cos_tilt)
        REJECT(GRASP_REJ_ANGLE, tilt_deg(axis));
    float appr[3];
    pose_approach_point(q, axis, (float)sp->pose.approach_m, appr);
    if (sp->reach.check && !e->in->ignore_reach && (dist = out_of_reach(&sp->reach, q, appr)) >= 0.0f)
        REJECT(GRASP_REJ_REACH, dist);
    int hit = sp->collision.check ? tool_collides(e, q, axis) : COLLIDE_FREE;
    if (hit != COLLIDE_FREE)
        REJECT(GRASP_REJ_COLLISION, (float)hit);
    double Rt[9];
    if (pose_rotation_from_normal(axis, Rt) != 0)
        REJECT(GRASP_REJ_ANGLE, NAN);
#undef REJECT
    pose_quat_from_rotation(Rt, r->quat);
    memcpy(r->contact_m, q, sizeof r->contact_m);
    memcpy(r->approach_m, appr, sizeof r->approach_m);
    memcpy(r->normal, axis, sizeof r->normal);
    r->score = sc;
    r->seal_rms_m = rep.rms_m;
    r->seal_coverage = rep.coverage;
    r->seal = sp->seal.check ? verified : GRASP_SEAL_UNCHECKED;
    r->seal_spread_m = rep.spread_m;
    r->seal_gap_m = rep.gap_m;
    r->seal_tube_rise_m = rep.tube_rise_m;
    memcpy(r->seal_tube_dir, rep.tube_dir, sizeof r->seal_tube_dir);
    r->centre_dist_m = centre_dist;
    r->chosen = i;
    return 0;
}

/* The frame's seam map: the target is the filtered object cloud (camera
 * frame, before the density filters thin it), projected with the image's
 * pinhole; its pixel box is searched for line pixels. -1: no map (no
 * image, or a box larger than the context holds). */
static int build_seam_map(grasp_ctx *g, const grasp_seam_params *sp, const grasp_image *im,
                          const float (*pts)[3], int n)
{
    int lo[2] = { im->width, im->height }, hi[2] = { -1, -1 };
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 0; i < n; i++) {
            const float *c = pts[i];
            if (!(c[2] > 0.0f))
                continue;
            int u = (int)lround(im->fx * c[0] / c[2] + im->cx), v = (int)lround(im->fy * c[1] / c[2] + im->cy);
            if (u < 0 || v < 0 || u >= im->width || v >= im->height)
                continue;
            if (pass == 1) {
                seam_map_mark(&g->seam, u, v);
                continue;
            }
            if (u < lo[0]) lo[0] = u;
            if (v < lo[1]) lo[1] = v;
            if (u > hi[0]) hi[0] = u;
            if (v > hi[1]) hi[1] = v;
        }
        if (pass == 0 && seam_map_begin(&g->seam, lo[0], lo[1], hi[0], hi[1]) != 0)
            return -1;
    }
    seam_params spp = { .rel_margin = (float)sp->rel_margin, .abs_margin = (float)sp->abs_margin,
                        .max_width_px = sp->max_width_px, .min_len_px = sp->min_len_px,
                        .gap_px = sp->gap_px };
    return seam_map_detect(&g->seam, &spp, im->rgb, im->width);
}

/* What the preference among verified spots compares: the worse of the
 * predicted spread and gap (NAN, not fitted: never preferred). */
static float seal_badness(const grasp_result *r)
{
    float b = fmaxf(r->seal_spread_m, r->seal_gap_m);
    return isfinite(b) ? b : INFINITY;
}

/* After the verified spot at order index j: the verified spots within
 * seal_prefer_m of it and only that much farther from the centre compete
 * on the seal they predict (a tilted axis adds about 2 R_g sin t to the
 * spread, a saddle's flank less than its ridge). The scan counts and
 * records nothing, so the only fields of r it changes are the chosen
 * spot's: the winner's whole result is kept and put back. */
static void prefer_flatter_spot(select_env *e, int j, int limit)
{
    const grasp_select_params *sel = &e->p->suction.select;
    grasp_ctx *g = e->g;
    grasp_result *r = e->r;
    grasp_result best = *r;
    float bb = seal_badness(r), kmax = g->order[j].key + (float)sel->prefer_m;
    const float *p0 = e->cloud[g->order[j].idx];
    e->scan = 1;
    for (int k = j + 1, n = 0; k < limit && n < sel->prefer_max && g->order[k].key <= kmax; k++) {
        /* Near the first spot too, not anywhere on the circle of its
         * distance to the centre. */
        const float *qk = e->cloud[g->order[k].idx];
        float dq[3] = { qk[0] - p0[0], qk[1] - p0[1], qk[2] - p0[2] };
        if (dot3(dq, dq) > (float)(sel->prefer_m * sel->prefer_m))
            continue;
        n++;
        e->cur = k;
        r->chosen = -1;
        if (try_candidate(e, g->order[k].idx, g->order[k].key, 0) == 0 &&
            seal_badness(r) < bb - (float)sel->prefer_gain_m) {
            best = *r;
            bb = seal_badness(r);
        }
    }
    e->scan = 0;
    *r = best;
}

/* The cosine of the angle between r's axis and the direction from its
 * contact to the camera. */
static float view_cos(const select_env *e, const grasp_result *r)
{
    float d[3] = { e->view[0] - r->contact_m[0], e->view[1] - r->contact_m[1], e->view[2] - r->contact_m[2] };
    float l = sqrtf(dot3(d, d));
    return l > 0.0f ? dot3(d, r->normal) / l : 1.0f;
}

/* After the spot chosen (r), when it is on a tube (seal.h): the spots
 * round the tube from it (within tube_window_m, at most tube_along_m
 * along it) that pass the same pass's checks compete on the tube's rise
 * along it at R_g, the lowest winning. The lip's spread on a tube is its
 * sag across plus that rise (a convex along, a negative rise, takes from
 * it); the sag is the same all round, the rise is not: on a bent tube's
 * inner line it is the bend
 * (0.4 mm on a banana's top), on its flanks less (measured with the
 * exact axis: a 15-16.5 mm banana allows 0.6 deg of axis error at the
 * top, 1.1 at 45 deg round, 1.5 at 60), and the strip measures it to a
 * few hundredths of a mm where the cup disc's own fit cannot. Nothing
 * is counted or recorded; the winner's whole result is kept. */
static void prefer_tube_flank(select_env *e, int pass)
{
    const grasp_select_params *sel = &e->p->suction.select;
    grasp_ctx *g = e->g;
    grasp_result *r = e->r;
    if (!(sel->tube_window_m > 0.0) || !isfinite(r->seal_tube_rise_m))
        return;
    grasp_result best = *r;
    float bb = r->seal_tube_rise_m, dir[3];
    memcpy(dir, r->seal_tube_dir, sizeof dir);
    float p0[3];   /* the spot chosen so far (prefer_flatter_spot may have moved it from j) */
    memcpy(p0, r->contact_m, sizeof p0);
    int chosen = r->chosen;
    /* Every point of the band, not only the candidates: on a thin tube the
     * flatness score keeps a few points of the top (a 15 mm banana: 10). */
    int m = voxel_index_radius(g->vi, p0, (float)sel->tube_window_m, g->keep3, g->cap), nb = 0;
    if (m > g->cap)
        m = g->cap;
    for (int t = 0; t < m; t++) {
        const float *qk = e->cloud[g->keep3[t]];
        float dq[3] = { qk[0] - p0[0], qk[1] - p0[1], qk[2] - p0[2] };
        if (g->keep3[t] != chosen && fabsf(dot3(dq, dir)) <= (float)sel->tube_along_m)
            g->keep3[nb++] = g->keep3[t];
    }
    int stride = nb > sel->prefer_max ? (nb + sel->prefer_max - 1) / sel->prefer_max : 1;
    float cos_view = view_cos(e, r);
    e->scan = 1;
    for (int t = 0; t < nb; t += stride) {
        int i = g->keep3[t];
        const float *qk = e->cloud[i];
        float dc[3] = { qk[0] - r->centre_m[0], qk[1] - r->centre_m[1],
                        sel->centre_horizontal ? 0.0f : qk[2] - r->centre_m[2] };
        r->chosen = -1;
        /* Only the side toward the camera: on the far flank the cloud
         * grazes the tube and its axis is worse than the rise gains. */
        if (try_candidate(e, i, sqrtf(dot3(dc, dc)), pass) == 0 && isfinite(r->seal_tube_rise_m) &&
            r->seal_tube_rise_m < bb - (float)sel->tube_gain_m && view_cos(e, r) >= cos_view) {
            best = *r;
            bb = r->seal_tube_rise_m;
        }
    }
    e->scan = 0;
    *r = best;
}

/* r's status and one-line message; returns the status. */
static PNC_PRINTF(3, 4) int fail(grasp_result *r, int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->err, sizeof r->err, fmt, ap);
    va_end(ap);
    r->status = status;
    return status;
}

/* The time since t into stage s; returns now. */
static double lap(grasp_result *r, int s, double t)
{
    double now = pnc_now_ms();
    r->stage_ms[s] = now - t;
    return now;
}

/* The stages of grasp_run, in order. Each reads what the one before left
 * in the context and the result. */

static int check_input(const grasp_ctx *g, const grasp_params *p, const rigid3 *T, const grasp_input *in,
                       grasp_result *r)
{
    char why[120];
    int bad;
    if (grasp_params_check(p, why, sizeof why) != PNC_OK)
        return fail(r, PNC_E_CONFIG, "parameters: %s", why);
    if (rigid3_check(T, why, sizeof why) != 0)
        return fail(r, PNC_E_CONFIG, "calibration: %s", why);
    if (!in->raw || !in->ext || in->n_raw < 1 || in->n_ext < 1)
        return fail(r, PNC_E_INTERNAL, "input: empty target cloud");
    if (in->n_raw > g->cap || in->n_ext > g->cap || in->n_obstacles > g->cap || in->n_obstacles < 0)
        return fail(r, PNC_E_INTERNAL, "input: more points than the context holds (%d)", g->cap);
    if (in->n_forbid < 0 || (in->n_forbid > 0 && !in->forbid))
        return fail(r, PNC_E_INTERNAL, "input: bad forbidden list (%d)", in->n_forbid);
    if (!all_finite(in->raw, in->n_raw, &bad))
        return fail(r, PNC_E_INTERNAL, "P_raw: point %d is not finite", bad);
    if (!all_finite(in->ext, in->n_ext, &bad))
        return fail(r, PNC_E_INTERNAL, "P_extended: point %d is not finite", bad);
    if (in->n_obstacles > 0 && !all_finite(in->obstacles, in->n_obstacles, &bad))
        return fail(r, PNC_E_INTERNAL, "obstacles: point %d is not finite", bad);
    r->n_raw = in->n_raw;
    r->n_ext = in->n_ext;
    return PNC_OK;
}

/* Step 4, camera frame: the object's points of P_extended (g->keep1,
 * g->a), the supporting plane in plane_cam (zero: none). */
static int filter_two_cloud(grasp_ctx *g, const grasp_cloud_params *cp, const rigid3 *T,
                            const grasp_input *in, float plane_cam[4], grasp_result *r)
{
    int n = 0;
    if (cp->filter == GRASP_FILTER_CONNECTED || cp->filter == GRASP_FILTER_OBJECT) {
        cloud_connected_params cc = {
            .plane_dist_m = (float)cp->plane_dist_m,
            .plane_iters = cp->plane_iters,
            .plane_min_frac = (float)cp->plane_min_frac,
            .connect_m = (float)cp->connect_m,
            .radius_sigma_k = (float)cp->grow_sigma_k,
            .view_m = { 0.0f, 0.0f, 0.0f },
            /* Robot +Z in the camera frame: row 2 of R (R^T e_z). */
            .up = { (float)T->R[6], (float)T->R[7], (float)T->R[8] },
            .up_max_deg = (float)cp->plane_up_max_deg,
            .support = in->support_cam,
        };
        const uint8_t *obj = cp->filter == GRASP_FILTER_OBJECT ? in->ext_object : NULL;
        n = obj ? cloud_two_cloud_object(g->cf, in->raw, in->n_raw, in->ext, in->n_ext, obj, &cc, plane_cam,
                                         g->keep1)
                : cloud_two_cloud_connected(g->cf, in->raw, in->n_raw, in->ext, in->n_ext, &cc, plane_cam,
                                            g->keep1);
    }
    if (n < cp->min_points)
        n = cloud_two_cloud_thesis(in->raw, in->n_raw, in->ext, in->n_ext, cp->two_cloud_sigma_k, g->keep1);
    r->n_filtered = n;
    if (n < 3)
        return fail(r, PNC_E_EMPTY_CLOUD, "cloud: %d points left after the two-cloud filter", n);
    cloud_gather(in->ext, g->keep1, n, g->a);
    return PNC_OK;
}

/* Step 5, density (E4): g->a to g->b. */
static void filter_sor(grasp_ctx *g, const grasp_cloud_params *cp, grasp_result *r)
{
    r->n_sor = cloud_sor(g->cf, (const float (*)[3])g->a, r->n_filtered, cp->sor_k, cp->sor_n_sigma,
                         cp->index_cell_m, g->keep2);
    cloud_gather((const float (*)[3])g->a, g->keep2, r->n_sor, g->b);
}

/* Step 5, uniformity: g->b to the final cloud, with each point's index in
 * P_extended. */
static void filter_uniform(grasp_ctx *g, const grasp_cloud_params *cp, grasp_result *r)
{
    int n = cloud_uniform(g->cf, (const float (*)[3])g->b, r->n_sor, cp->uniform_dmin_m, g->keep3);
    cloud_gather((const float (*)[3])g->b, g->keep3, n, g->cloud);
    for (int i = 0; i < n; i++)
        g->src[i] = g->keep1[g->keep2[g->keep3[i]]];
    r->n_cloud = n;
}

/* Step 6: the final cloud and the supporting plane into the robot frame. */
static void to_robot_frame(grasp_ctx *g, const rigid3 *T, const float plane_cam[4], grasp_result *r)
{
    rigid3_apply(T, (const float (*)[3])g->cloud, r->n_cloud, g->cloud);
    if (plane_cam[0] == 0.0f && plane_cam[1] == 0.0f && plane_cam[2] == 0.0f)
        return;
    const double *R = T->R;
    float nr[3];
    for (int a = 0; a < 3; a++)
        nr[a] = (float)(R[a * 3] * plane_cam[0] + R[a * 3 + 1] * plane_cam[1] + R[a * 3 + 2] * plane_cam[2]);
    r->have_plane = 1;
    memcpy(r->plane_robot, nr, sizeof nr);
    r->plane_robot[3] = plane_cam[3] - (float)(nr[0] * T->t[0] + nr[1] * T->t[1] + nr[2] * T->t[2]);
}

/* Step 7: normals toward the camera, and the surface each point stands
 * for, from its neighbour list (nearest first, itself at 0): 1st x 3rd
 * nearest distance. */
static void estimate_normals(grasp_ctx *g, const grasp_params *p, const rigid3 *T, const grasp_result *r)
{
    const float (*cloud)[3] = (const float (*)[3])g->cloud;
    int n = r->n_cloud, k = p->normals.k;
    float view[3] = { (float)T->t[0], (float)T->t[1], (float)T->t[2] };
    voxel_index_build(g->vi, cloud, n, p->cloud.index_cell_m);
    normals_estimate(g->vi, cloud, n, k, view, p->normals.smooth, g->nbr, g->nraw, g->nrm);
    for (int i = 0; i < n; i++) {
        const int *nb = g->nbr + (size_t)i * k;
        float a = 0.0f;
        if (k > 3 && nb[1] >= 0 && nb[3] >= 0) {
            float d1[3], d3[3];
            for (int c = 0; c < 3; c++) {
                d1[c] = cloud[nb[1]][c] - cloud[i][c];
                d3[c] = cloud[nb[3]][c] - cloud[i][c];
            }
            a = sqrtf(dot3(d1, d1)) * sqrtf(dot3(d3, d3));
        }
        g->cell_area[i] = a;
    }
}

/* Step 8: T2 scores (E6: the mean), border points zero (E8). */
static void score_points(grasp_ctx *g, const grasp_suction_params *sp, const grasp_result *r)
{
    const float (*cloud)[3] = (const float (*)[3])g->cloud;
    const float (*nrm)[3] = (const float (*)[3])g->nrm;
    int n = r->n_cloud;
    float R = sp->score.nbhd_factor * sp->tool.cup_radius_m;
    double cs = 0.0, cs2 = 0.0;
    for (int i = 0; i < n; i++) {
        int cnt = voxel_index_radius(g->vi, cloud[i], R, g->scratch, SEAL_POINTS_MAX);
        int m = cnt < SEAL_POINTS_MAX ? cnt : SEAL_POINTS_MAX;
        double t2sum = 0.0;
        for (int t = 0; t < m; t++) {
            float d = dot3(nrm[i], nrm[g->scratch[t]]);
            t2sum += (double)d * d;
        }
        g->count[i] = cnt;
        g->score[i] = m > 0 ? (float)(t2sum / m) : 0.0f;
        cs += cnt;
        cs2 += (double)cnt * cnt;
    }
    double cmu = cs / n, cvar = cs2 / n - cmu * cmu, csd = cvar > 0.0 ? sqrt(cvar) : 0.0;
    double border = cmu - sp->score.border_sigma_k * csd;
    for (int i = 0; i < n; i++)
        if (g->count[i] < border)
            g->score[i] = 0.0f;
}

/* The centre estimate (E5): the centroid, or the bounding box's centre. */
static void estimate_centre(const grasp_ctx *g, const grasp_select_params *sel, grasp_result *r)
{
    const float (*cloud)[3] = (const float (*)[3])g->cloud;
    int n = r->n_cloud;
    double c[3] = { 0, 0, 0 };
    float lo[3] = { INFINITY, INFINITY, INFINITY }, hi[3] = { -INFINITY, -INFINITY, -INFINITY };
    for (int i = 0; i < n; i++)
        for (int a = 0; a < 3; a++) {
            c[a] += cloud[i][a];
            if (cloud[i][a] < lo[a]) lo[a] = cloud[i][a];
            if (cloud[i][a] > hi[a]) hi[a] = cloud[i][a];
        }
    for (int a = 0; a < 3; a++)
        r->centre_m[a] = sel->centre == GRASP_CENTRE_BBOX ? 0.5f * (lo[a] + hi[a]) : (float)(c[a] / n);
}

/* The seam map, once per frame, from the object's points in the camera
 * frame (g->a: the two-cloud filter's output, still intact). Returns the
 * view the seal test uses, or NULL: no seam test. */
static const seam_view *find_seams(grasp_ctx *g, const grasp_suction_params *sp, const rigid3 *T,
                                   const grasp_input *in, grasp_result *r, seam_view *view)
{
    g->seam.w = g->seam.h = 0;
    if (!sp->seal.check || !sp->seam.check || !in->image || !in->image->rgb)
        return NULL;
    const grasp_image *im = in->image;
    *view = (seam_view){ .map = &g->seam, .T = T, .fx = im->fx, .fy = im->fy, .cx = im->cx, .cy = im->cy,
                         .band_m = (float)sp->seam.band_m };
    int nl = build_seam_map(g, &sp->seam, im, (const float (*)[3])g->a, r->n_filtered);
    if (nl < 0)
        return NULL;
    r->seam_mask = g->seam.mask;
    r->seam_box[0] = g->seam.x0;
    r->seam_box[1] = g->seam.y0;
    r->seam_box[2] = g->seam.x0 + g->seam.w - 1;
    r->seam_box[3] = g->seam.y0 + g->seam.h - 1;
    r->n_seam_px = nl;
    return view;
}

/* The candidates in g->order, in the order they are tried: by score; each
 * block of k_best nearest the centre first. Returns how many. */
static int order_candidates(grasp_ctx *g, const grasp_select_params *sel, const grasp_score_params *sc,
                            const grasp_input *in, const grasp_result *r)
{
    const float (*cloud)[3] = (const float (*)[3])g->cloud;
    const float (*nrm)[3] = (const float (*)[3])g->nrm;
    int n = r->n_cloud, nc = 0;
    for (int i = 0; i < n; i++)
        if (g->score[i] > 0.0f && g->score[i] >= sc->min_score)
            g->order[nc++] = (keyed){ .key = g->score[i], .idx = i };
    /* A small or curved object may have no spot that flat: then every
     * scored point, best first, rather than nothing. */
    if (nc == 0) {
        for (int i = 0; i < n; i++)
            if (g->score[i] > 0.0f)
                g->order[nc++] = (keyed){ .key = g->score[i], .idx = i };
        if (nc > 0 && sel->k_best == 0)
            sort_keyed(g->order, (size_t)nc, by_key_desc);
    }
    /* k_best > 0 (the thesis): blocks of the k_best highest scores, each
     * nearest the centre first. k_best = 0: every point scoring at least
     * min_score, nearest the centre first (one block). */
    int block = sel->k_best > 0 ? sel->k_best : (nc > 0 ? nc : 1);
    float tilt_cost = in->ignore_reach ? 0.0f : (float)sel->tilt_cost_m_per_rad;
    int horizontal = sel->centre_horizontal && !in->ignore_reach;
    if (sel->k_best > 0)
        sort_keyed(g->order, (size_t)nc, by_key_desc);
    for (int s = 0; s < nc; s += block) {
        int e = s + block < nc ? s + block : nc;
        for (int j = s; j < e; j++) {
            int i = g->order[j].idx;
            const float *q = cloud[i];
            float d[3] = { q[0] - r->centre_m[0], q[1] - r->centre_m[1], q[2] - r->centre_m[2] };
            /* Horizontally (when up is the robot's): over the centre of
             * mass, the top of a dome rather than its flank halfway up. */
            if (horizontal)
                d[2] = 0.0f;
            g->order[j].key = sqrtf(dot3(d, d));
            /* Beyond the thesis: a steeper face costs distance (a grasp
             * from above holds better), when up is the robot's. */
            if (tilt_cost > 0.0f)
                g->order[j].key += tilt_cost * acosf(fmaxf(-1.0f, fminf(1.0f, nrm[i][2])));
        }
        sort_keyed(g->order + s, (size_t)(e - s), by_key_asc);
    }
    return nc;
}

/* How much noisier the cloud is than the range model: 1.4826 x the
 * median, over up to LEVEL_SAMPLES points spread through it, of each
 * point's offset along its normal from the mean of its neighbours,
 * over the model's sigma at its range (seal_noise_per_m2 x range^2).
 * In pnc-eval's scenes 1.0-2.4 on bright objects at about 1.2 m (the
 * model's sigma there is 0.58 mm; the offset also holds the surface's
 * curvature), 2.2-4.8 on black ones (docs/evaluation.md, "The level
 * top"). Six of the real frames' click targets (structured-light
 * sensors) give 2.0-3.9 on bright ones: the model must be the sensor's
 * (seal_noise_per_m2). 0 when too few points have neighbours. */
#define LEVEL_SAMPLES 512
static float cloud_noise_ratio(const grasp_ctx *g, const grasp_params *p, const rigid3 *T, int n)
{
    const float (*cloud)[3] = (const float (*)[3])g->cloud;
    const float (*nrm)[3] = (const float (*)[3])g->nrm;
    const float view[3] = { (float)T->t[0], (float)T->t[1], (float)T->t[2] };
    int k = p->normals.k, stride = n > LEVEL_SAMPLES ? (n + LEVEL_SAMPLES - 1) / LEVEL_SAMPLES : 1, m = 0;
    keyed s[LEVEL_SAMPLES];
    for (int i = 0; i < n && m < LEVEL_SAMPLES; i += stride) {
        const int *nb = g->nbr + (size_t)i * k;
        double c[3] = { 0, 0, 0 };
        int cnt = 0;
        for (; cnt < k && nb[cnt] >= 0; cnt++)
            for (int a = 0; a < 3; a++)
                c[a] += cloud[nb[cnt]][a];
        if (cnt < 4)
            continue;
        float off = 0.0f, dv[3];
        for (int a = 0; a < 3; a++) {
            off += (cloud[i][a] - (float)(c[a] / cnt)) * nrm[i][a];
            dv[a] = cloud[i][a] - view[a];
        }
        float sigma = (float)p->suction.seal.noise_per_m2 * dot3(dv, dv);
        if (sigma > 0.0f)
            s[m++] = (keyed){ .key = fabsf(off) / sigma, .idx = i };
    }
    if (m < 16)
        return 0.0f;
    sort_keyed(s, (size_t)m, by_key_asc);
    return 1.4826f * s[m / 2].key;
}

/* The level top: the cloud point nearest (along the support plane) the
 * centroid of the points within band_m below the cloud's top, the 95th
 * percentile of the heights above the plane (of up to LEVEL_SAMPLES
 * points: the highest ones are the noise's). -1 when there is none. */
static int level_top_point(grasp_ctx *g, const grasp_suction_params *sp, const grasp_result *r)
{
    double band_m = sp->select.level_band_m;
    const float (*cloud)[3] = (const float (*)[3])g->cloud;
    const float *pl = r->plane_robot;
    int n = r->n_cloud, stride = n > LEVEL_SAMPLES ? (n + LEVEL_SAMPLES - 1) / LEVEL_SAMPLES : 1, m = 0;
    keyed s[LEVEL_SAMPLES];
    for (int i = 0; i < n && m < LEVEL_SAMPLES; i += stride)
        s[m++] = (keyed){ .key = dot3(pl, cloud[i]) + pl[3], .idx = i };
    if (m == 0)
        return -1;
    sort_keyed(s, (size_t)m, by_key_asc);
    float low = s[(m - 1) * 95 / 100].key - (float)band_m;
    double c[3] = { 0, 0, 0 };
    int nb = 0;
    for (int i = 0; i < n; i++)
        if (dot3(pl, cloud[i]) + pl[3] >= low) {
            for (int a = 0; a < 3; a++)
                c[a] += cloud[i][a];
            nb++;
        }
    if (nb == 0)
        return -1;
    float top[3] = { (float)(c[0] / nb), (float)(c[1] / nb), (float)(c[2] / nb) };
    int best = -1;
    float best_d = INFINITY;
    for (int i = 0; i < n; i++) {
        float d[3] = { cloud[i][0] - top[0], cloud[i][1] - top[1], cloud[i][2] - top[2] };
        float h = dot3(d, pl), dd = dot3(d, d) - h * h;
        if (dd < best_d) {
            best_d = dd;
            best = i;
        }
    }
    return best;
}

/* The level top's try (select.level_*), 0 when it gave the pose: on a
 * cloud too noisy for a local normal (a black surface's depth noise is
 * 3.5 x a bright one's and 40 % of its pixels drop out; its local axes
 * are 10-16 deg off, where a 10 mm lip allows 2-5) the object's top is
 * still well placed, and an object at rest on the support plane has a
 * level top: the cup goes there along the plane's normal. Only with the
 * frame's support plane (a calibrated frame: the plane is the whole
 * table's, and up is the robot's). A line in colour under the lip
 * refuses the spot, and so do the forbidden, angle, reach and collision
 * checks; the depth's seal verdict does not (on this noise it refuses
 * level tops that seal), nor does its fitted axis count. */
static int try_level_top(select_env *e, grasp_result *r)
{
    const grasp_select_params *sel = &e->p->suction.select;
    if (!(sel->level_noise_ratio > 0.0) || !e->in->support_cam || !r->have_plane || e->in->ignore_reach ||
        !(r->cloud_noise_ratio >= sel->level_noise_ratio))
        return -1;
    int i = level_top_point(e->g, &e->p->suction, r);
    if (i < 0)
        return -1;
    const float *q = e->cloud[i];
    float d[3] = { q[0] - r->centre_m[0], q[1] - r->centre_m[1], 0.0f };
    if (e->seam && seam_ring_crosses(e->seam, q, r->plane_robot, (float)e->p->suction.tool.cup_radius_m))
        return -1;
    e->fixed_axis = r->plane_robot;
    r->n_tried++;
    int rc = try_candidate(e, i, sqrtf(dot3(d, d)), 2);
    e->fixed_axis = NULL;
    return rc;
}

/* The checks and step 9 over the first max_candidates of the nc ordered
 * candidates. Pass 0: a verified seal. Only when none passed, pass 1: a
 * spot whose seal the cloud is too sparse to judge; then, unless
 * seal_required, pass 2: the best spot that fails the seal check (the
 * thesis would have tried it; the vacuum switch and the retry protocol
 * decide). */
static void select_spot(grasp_ctx *g, const grasp_params *p, const rigid3 *T, const grasp_input *in,
                        const seam_view *seam, int nc, grasp_result *r)
{
    const grasp_suction_params *sp = &p->suction;
    select_env env = {
        .g = g, .p = p, .T = T, .in = in, .r = r,
        .cloud = (const float (*)[3])g->cloud,
        .nrm = (const float (*)[3])g->nrm,
        .view = { (float)T->t[0], (float)T->t[1], (float)T->t[2] },
        .cos_tilt = cosf((float)sp->angle.max_tilt_deg * (float)M_PI / 180.0f),
        .check_angle = sp->angle.check && !in->ignore_reach,
        .flattest = -1,
        .seam = seam,
    };
    if (try_level_top(&env, r) == 0)
        return;
    int limit = nc < sp->select.max_candidates ? nc : sp->select.max_candidates;
    int passes = !sp->seal.check ? 1 : sp->seal.required ? 2 : 3;
    for (int pass = 0; pass < passes && r->chosen < 0; pass++) {
        /* Pass 2 first tries the spot whose only fault is a curvature
         * slightly beyond the lip's (a banana: the world may still seal
         * it), then the rest in order. */
        int f = env.flattest;
        if (pass == 2 && f >= 0 && try_candidate(&env, g->order[f].idx, g->order[f].key, pass) == 0) {
            prefer_tube_flank(&env, pass);
            break;
        }
        for (int j = 0; j < limit; j++) {
            env.cur = j;
            if (try_candidate(&env, g->order[j].idx, g->order[j].key, pass) != 0)
                continue;
            if (pass == 0 && sp->seal.check && sp->select.prefer_m > 0.0)
                prefer_flatter_spot(&env, j, limit);
            prefer_tube_flank(&env, pass);
            break;
        }
    }
}

/* Every candidate rejected: which check, and for the seal why ("too
 * curved for the cup" is an answer, "rejected" is not). */
static int no_grasp(grasp_result *r, int nc)
{
    int len = snprintf(r->err, sizeof r->err, "grasp: all %d candidates rejected (%d of %d scored points)",
                       r->n_tried, nc, r->n_cloud);
    for (int k = 0; k < GRASP_REJ_COUNT && len > 0 && (size_t)len < sizeof r->err; k++)
        if (r->n_rejected[k] > 0)
            len += snprintf(r->err + len, sizeof r->err - (size_t)len, " %s %d", grasp_reject_name(k),
                            r->n_rejected[k]);
    if (r->n_rejected[GRASP_REJ_SEAL] > 0)
        for (int k = SEAL_WHY_SPARSE; k < SEAL_WHY_COUNT && len > 0 && (size_t)len < sizeof r->err; k++)
            if (r->n_seal_why[k] > 0)
                len += snprintf(r->err + len, sizeof r->err - (size_t)len, " %s_%s %d",
                                grasp_reject_name(GRASP_REJ_SEAL), seal_why_name(k), r->n_seal_why[k]);
    r->status = PNC_E_NO_GRASP;
    return r->status;
}

int grasp_run(grasp_ctx *g, const grasp_params *p, const rigid3 *T, const grasp_input *in,
              grasp_result *r)
{
    memset(r, 0, sizeof *r);
    r->chosen = -1;
    int rc = check_input(g, p, T, in, r);
    if (rc != PNC_OK)
        return rc;
    float plane_cam[4] = { 0, 0, 0, 0 };
    double t = pnc_now_ms();
    if ((rc = filter_two_cloud(g, &p->cloud, T, in, plane_cam, r)) != PNC_OK)
        return rc;
    t = lap(r, GRASP_STAGE_FILTER, t);
    filter_sor(g, &p->cloud, r);
    t = lap(r, GRASP_STAGE_SOR, t);
    filter_uniform(g, &p->cloud, r);
    t = lap(r, GRASP_STAGE_UNIFORM, t);
    if (r->n_cloud < 3)
        return fail(r, PNC_E_EMPTY_CLOUD, "cloud: %d points left after the density filters", r->n_cloud);
    to_robot_frame(g, T, plane_cam, r);
    t = lap(r, GRASP_STAGE_TRANSFORM, t);
    estimate_normals(g, p, T, r);
    r->cloud_noise_ratio = cloud_noise_ratio(g, p, T, r->n_cloud);
    t = lap(r, GRASP_STAGE_NORMALS, t);
    score_points(g, &p->suction, r);
    estimate_centre(g, &p->suction.select, r);
    t = lap(r, GRASP_STAGE_SCORE, t);
    seam_view seam;
    const seam_view *seam_p = find_seams(g, &p->suction, T, in, r, &seam);
    t = lap(r, GRASP_STAGE_SEAM, t);
    int nc = order_candidates(g, &p->suction.select, &p->suction.score, in, r);
    select_spot(g, p, T, in, seam_p, nc, r);
    lap(r, GRASP_STAGE_SELECT, t);

    r->cloud = (const float (*)[3])g->cloud;
    r->normals = (const float (*)[3])g->nrm;
    r->scores = g->score;
    r->cloud_src = g->src;
    if (r->chosen < 0)
        return no_grasp(r, nc);
    r->status = PNC_OK;
    return PNC_OK;
}
