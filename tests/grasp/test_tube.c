/* test_tube.c — the cup's axis and spot on a tube (a banana's body), seen
 * by a camera like the eval's: the thesis set-up, Kinect v2 intrinsics,
 * depth noise along the camera ray.
 *
 * On a tube of radius 15-20 mm the lip (R_g = 10 mm) already sags 2.7-3.8
 * mm of the world's 4 mm seal tolerance with the axis on the true normal;
 * a tilt t adds about R_g t, so the axis must be right to a degree or two
 * (docs/parameters.md, seal_fit_*). These tests measure the axis the seal
 * check gives against the true normal, the spot grasp_run picks against
 * the ridge, and that a ring partly out of view is not called sealed. */
#include "perception_c/grasp/grasp.h"
#include "perception_c/grasp/seal.h"
#include "perception_c/grasp/voxel_index.h"
#include "tests/grasp/synth.h"

#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { CAP = 200000, SEEDS = 24 };

/* The eval's camera (docs/evaluation.md): 512 x 424, the nominal Kinect v2
 * intrinsics, at the thesis calibration. */
static const double FX = 365.456, FY = 365.456, CX = 254.878, CY = 205.395;
enum { W = 512, H = 424 };
static const double GRAZING_DEG = 80.0;

/* A tube of radius r lying on the table z = 0 along robot y (|y| <= len/2)
 * at x = x0, as the camera of T sees it: the depth image of the tube
 * alone (depth along the optical axis plus Gaussian noise sigma_m, whole
 * millimetres as depth.png holds them), with median the pipeline's 3x3
 * median over valid readings, back-projected (SPEC.md) into the robot frame. */
static float depth_img[W * H], depth_med[W * H];

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return x < y ? -1 : x > y;
}

static void tube_cloud(synth_cloud *c, const rigid3 *T, double x0, double r, double len, double sigma_m,
                       int median, uint64_t *rng)
{
    for (int v = 0; v < H; v++)
        for (int u = 0; u < W; u++) {
            double dc[3] = { (u - CX) / FX, (v - CY) / FY, 1.0 }, d[3];
            for (int a = 0; a < 3; a++)
                d[a] = T->R[a * 3] * dc[0] + T->R[a * 3 + 1] * dc[1] + T->R[a * 3 + 2] * dc[2];
            /* (ox + s dx - x0)^2 + (oz + s dz - r)^2 = r^2, nearest s > 0 */
            double ox = T->t[0] - x0, oz = T->t[2] - r;
            double A = d[0] * d[0] + d[2] * d[2], B = 2.0 * (ox * d[0] + oz * d[2]),
                   C = ox * ox + oz * oz - r * r, disc = B * B - 4.0 * A * C;
            depth_img[v * W + u] = 0.0f;
            if (A <= 0.0 || disc < 0.0)
                continue;
            double s = (-B - sqrt(disc)) / (2.0 * A);
            if (s <= 0.0 || fabs(T->t[1] + s * d[1]) > 0.5 * len)
                continue;
            /* No reading beyond 80 degrees of incidence (the sensor
             * model's grazing limit). */
            double hx = ox + s * d[0], hz = oz + s * d[2], dl = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            if (-(hx * d[0] + hz * d[2]) / (r * dl) < cos(GRAZING_DEG * M_PI / 180.0))
                continue;
            s += sigma_m * synth_gauss(rng);
            depth_img[v * W + u] = (float)(round(s * 1000.0) / 1000.0);
        }
    for (int v = 0; v < H; v++)
        for (int u = 0; u < W; u++) {
            float win[9];
            int m = 0;
            depth_med[v * W + u] = 0.0f;
            if (depth_img[v * W + u] <= 0.0f)
                continue;
            if (!median) {
                depth_med[v * W + u] = depth_img[v * W + u];
                continue;
            }
            for (int dv = -1; dv <= 1; dv++)
                for (int du = -1; du <= 1; du++) {
                    int uu = u + du, vv = v + dv;
                    if (uu >= 0 && vv >= 0 && uu < W && vv < H && depth_img[vv * W + uu] > 0.0f)
                        win[m++] = depth_img[vv * W + uu];
                }
            qsort(win, (size_t)m, sizeof win[0], cmp_float);
            depth_med[v * W + u] = m % 2 ? win[m / 2] : 0.5f * (win[m / 2 - 1] + win[m / 2]);
        }
    c->n = 0;
    for (int v = 0; v < H; v++)
        for (int u = 0; u < W; u++) {
            double z = depth_med[v * W + u];
            if (z <= 0.0 || c->n >= c->cap)
                continue;
            double pc[3] = { (u - CX) * z / FX, (v - CY) * z / FY, z };
            for (int a = 0; a < 3; a++)
                c->p[c->n][a] = (float)(T->R[a * 3] * pc[0] + T->R[a * 3 + 1] * pc[1] + T->R[a * 3 + 2] * pc[2] + T->t[a]);
            c->n++;
        }
}

/* The tube's outward normal at q (the direction from its axis). */
static void tube_normal(const float q[3], double x0, double r, double n[3])
{
    double dx = q[0] - x0, dz = q[2] - r, l = sqrt(dx * dx + dz * dz);
    n[0] = dx / l;
    n[1] = 0.0;
    n[2] = dz / l;
}

/* The seal check's parameters as grasp.c builds them from gp at a point
 * dist_m from the camera. */
static seal_params seal_from(const grasp_suction_params *sp, float dist_m)
{
    float sigma = (float)sp->seal.noise_per_m2 * dist_m * dist_m;
    seal_params s = { (float)sp->tool.cup_radius_m,
                      sqrtf((float)(sp->seal.rms_max_m * sp->seal.rms_max_m) + sigma * sigma),
                      fmaxf((float)sp->seal.height_tol_m, 2.0f * sigma),
                      (float)sp->ring.inner, (float)sp->ring.outer,
                      sp->ring.sectors, (float)sp->ring.sector_on_frac,
                      (float)sp->ring.min_expected, (float)sp->ring.min_coverage,
                      (float)sp->seal.spread_max_m, (float)sp->seal.press_m,
                      sp->fit.disc, (float)sp->fit.outer, sp->fit.iters,
                      (float)sp->fit.outlier_k, (float)sp->fit.refine_max_deg,
                      (float)sp->seal.axis_agree_deg, sp->seal.rms_quadric,
                      (float)sp->fit.tube_radius_max_m, (float)sp->fit.tube_ratio_max,
                      (float)sp->fit.tube_half_len_m, (float)sp->ring.noise_k,
                      (float)sp->ring.noise_tol_max_m };
    return s;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The cloud point nearest the ridge line (x0, y, 2r) at y = 0. */
static int ridge_point(const synth_cloud *c, double x0, double r)
{
    int best = -1;
    double bd = INFINITY;
    for (int i = 0; i < c->n; i++) {
        double dx = c->p[i][0] - x0, dy = c->p[i][1], dz = c->p[i][2] - 2.0 * r;
        double d = dx * dx + dy * dy + dz * dz;
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    return best;
}

/* The median (over SEEDS noise draws) of the angle between the axis the
 * seal check gives at the ridge point and the true normal there, with the
 * default parameters (*med_new) and with the ring-only single fit of
 * before (*med_old); the check starts 3 degrees off (what the mean
 * normals give). */
static void ridge_axis_errors(int median, int strip, double *med_new, double *med_old, double *worst_new)
{
    const double x0 = 0.70, r = 0.016, len = 0.15, sigma = 0.0013;
    rigid3 T;
    rigid3_thesis_default(&T);
    synth_cloud c;
    synth_init(&c, CAP);
    voxel_index *vi = voxel_index_create(CAP);
    int *scratch = malloc(SEAL_POINTS_MAX * sizeof *scratch);
    ck_assert_ptr_nonnull(vi);
    ck_assert_ptr_nonnull(scratch);
    grasp_params gp;
    grasp_params_default(&gp);
    if (!strip)
        gp.suction.fit.tube_half_len_m = 0.0;   /* the tilt along the tube from the wide disc */
    grasp_suction_params old = gp.suction;
    old.fit.disc = 0;
    old.fit.outer = 0.0;
    old.fit.iters = 0;
    old.fit.outlier_k = 0.0;
    old.fit.refine_max_deg = 0.0;
    old.seal.axis_agree_deg = 0.0;
    old.seal.rms_quadric = 0;
    double err_new[SEEDS], err_old[SEEDS];
    uint64_t rng = 7;
    for (int k = 0; k < SEEDS; k++) {
        tube_cloud(&c, &T, x0, r, len, sigma, median, &rng);
        ck_assert_int_gt(c.n, 500);
        ck_assert_int_eq(voxel_index_build(vi, (const float (*)[3])c.p, c.n, 0.01f), 0);
        const float *q = c.p[ridge_point(&c, x0, r)];
        double nt[3];
        tube_normal(q, x0, r, nt);
        /* 3 degrees off, about robot y or x, alternating in sign. */
        double t = (k & 1 ? 3.0 : -3.0) * M_PI / 180.0;
        float n0[3] = { (float)(nt[0] * cos(t) + nt[2] * sin(t)), 0.0f, (float)(-nt[0] * sin(t) + nt[2] * cos(t)) };
        if (k & 2) {
            n0[0] = (float)nt[0];
            n0[1] = (float)sin(t);
            n0[2] = (float)(nt[2] * cos(t));
        }
        float nl = sqrtf(n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]);
        for (int a = 0; a < 3; a++)
            n0[a] /= nl;
        float dv[3] = { q[0] - (float)T.t[0], q[1] - (float)T.t[1], q[2] - (float)T.t[2] };
        float dist = sqrtf(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]);
        const float density = 1.0f / (0.003f * 0.003f);
        seal_report rep;
        seal_params sn = seal_from(&gp.suction, dist), so = seal_from(&old, dist);
        seal_check(&sn, vi, (const float (*)[3])c.p, NULL, q, n0, density, scratch, &rep);
        err_new[k] = synth_angle_deg(rep.plane_normal, nt);
        seal_check(&so, vi, (const float (*)[3])c.p, NULL, q, n0, density, scratch, &rep);
        err_old[k] = synth_angle_deg(rep.plane_normal, nt);
    }
    qsort(err_new, SEEDS, sizeof err_new[0], cmp_double);
    qsort(err_old, SEEDS, sizeof err_old[0], cmp_double);
    *med_new = 0.5 * (err_new[SEEDS / 2 - 1] + err_new[SEEDS / 2]);
    *med_old = 0.5 * (err_old[SEEDS / 2 - 1] + err_old[SEEDS / 2]);
    *worst_new = err_new[SEEDS - 1];
    free(scratch);
    voxel_index_destroy(vi);
    synth_free(&c);
}

START_TEST(test_tube_axis_white_noise)
{
    /* A 16 mm tube 0.70 m out (1.2 m from the camera), 1.3 mm of white
     * depth noise, no median. Measured: median 0.88 degrees against 1.81
     * for the ring-only fit, worst 2.2 (1.30 and 2.3 before the strip
     * along the tube, test_tube_axis_strip_along). */
    double med_new, med_old, worst;
    ridge_axis_errors(0, 1, &med_new, &med_old, &worst);
    ck_assert_msg(med_new <= 1.5, "median axis error %.2f deg (ring only %.2f)", med_new, med_old);
    ck_assert_msg(med_new <= 0.85 * med_old, "median axis error %.2f deg, ring only %.2f", med_new, med_old);
    ck_assert_msg(worst < 3.0, "worst axis error %.2f deg", worst);
}
END_TEST

START_TEST(test_tube_axis_strip_along)
{
    /* The same white noise, with and without the strip along the tube
     * (seal_fit_tube_half_len_m): the tilt along a tube from +-35 mm of
     * it instead of the wide disc's +-20 mm. Measured: median 0.88
     * degrees against 1.30 without the strip. */
    double med_strip, med_disc, med_old, worst;
    ridge_axis_errors(0, 1, &med_strip, &med_old, &worst);
    ridge_axis_errors(0, 0, &med_disc, &med_old, &worst);
    ck_assert_msg(med_strip <= 0.8 * med_disc, "median axis error %.2f deg with the strip, %.2f without",
                  med_strip, med_disc);
}
END_TEST

/* A bent tube without noise or taper: the centre line an arc of radius
 * Rb in the x-z plane, lowest at the origin (a banana's), its surface
 * sampled every ~2 mm over +-0.4 rad of arc and all round (the seal
 * check's cylinder of +-2 R_g about the normal never reaches the far
 * side). */
static void bent_tube_cloud(synth_cloud *c, double Rb, double r)
{
    c->n = 0;
    double step = 0.002;
    for (double a = -0.4; a <= 0.4; a += step / Rb)
        for (double ph = -M_PI; ph < M_PI; ph += step / r) {
            if (c->n >= c->cap)
                return;
            double in[3] = { -sin(a), 0.0, cos(a) };
            c->p[c->n][0] = (float)(Rb * sin(a) + r * cos(ph) * in[0]);
            c->p[c->n][1] = (float)(r * sin(ph));
            c->p[c->n][2] = (float)(Rb - Rb * cos(a) + r * cos(ph) * in[2]);
            c->n++;
        }
}

START_TEST(test_tube_rise_round_bent_tube)
{
    /* What prefer_tube_flank compares: the strip's rise along the tube at
     * R_g, R_g^2 / 2 x the normal curvature along it, which on a torus at
     * phi from the inner line is cos(phi) / (Rb - r cos(phi)). Rb = 150
     * mm, r = 15 mm: 0.370 mm on the inner line (the top), 0.175 mm at 60
     * degrees round. Measured: 0.37 and 0.12 mm (at 60 degrees the
     * strip's +-1.3 R_g across spans 10-110 degrees round, over which the
     * curvature along falls; the order round the tube, which is what
     * the choice uses, holds). */
    const double Rb = 0.15, r = 0.015, Rg = 0.01;
    synth_cloud c;
    synth_init(&c, CAP);
    bent_tube_cloud(&c, Rb, r);
    voxel_index *vi = voxel_index_create(CAP);
    int *scratch = malloc(SEAL_POINTS_MAX * sizeof *scratch);
    ck_assert_ptr_nonnull(vi);
    ck_assert_ptr_nonnull(scratch);
    ck_assert_int_eq(voxel_index_build(vi, (const float (*)[3])c.p, c.n, 0.01f), 0);
    grasp_params gp;
    grasp_params_default(&gp);
    seal_params sp = seal_from(&gp.suction, 0.0f);
    float rise[2];
    for (int k = 0; k < 2; k++) {
        double ph = k == 0 ? 0.0 : 60.0 * M_PI / 180.0;
        float n[3] = { 0.0f, (float)sin(ph), (float)cos(ph) };
        float q[3] = { 0.0f, (float)(r * sin(ph)), (float)(r * cos(ph)) };
        seal_report rep;
        seal_check(&sp, vi, (const float (*)[3])c.p, NULL, q, n, 1.0f / (0.002f * 0.002f), scratch, &rep);
        double want = 0.5 * Rg * Rg * cos(ph) / (Rb - r * cos(ph));
        ck_assert_msg(rep.tube == 1, "phi %.0f deg: not seen as a tube", ph * 180.0 / M_PI);
        rise[k] = rep.tube_rise_m;
        if (k == 0)
            ck_assert_msg(fabs(rep.tube_rise_m - want) <= 0.03e-3, "top: rise %.3f mm, want %.3f",
                          rep.tube_rise_m * 1e3, want * 1e3);
        ck_assert_msg(fabs(rep.tube_dir[0]) > 0.99f, "tube direction %.3f %.3f %.3f", rep.tube_dir[0],
                      rep.tube_dir[1], rep.tube_dir[2]);
    }
    ck_assert_msg(rise[1] > 0.0f && rise[1] < rise[0] - 0.1e-3f, "rise %.3f mm at 60 deg, %.3f at the top",
                  rise[1] * 1e3, rise[0] * 1e3);
    free(scratch);
    voxel_index_destroy(vi);
    synth_free(&c);
}
END_TEST

START_TEST(test_tube_axis_median_silhouette)
{
    /* The same through the pipeline's 3x3 depth median. The camera sees
     * the tube's top at 31 degrees of incidence and its far silhouette 8
     * mm beyond: the far side of the lip ring is out of view, and the
     * last row before the silhouette, whose window is one-sided, lies 1.3
     * mm off the surface even without noise. That row tilts every fit
     * that reaches it: measured median 4.3 degrees against 6.0 for the
     * ring only (the remaining bias, docs/parameters.md seal_fit_outer;
     * the strip along the tube leaves it: 4.4 without). */
    double med_new, med_old, worst;
    ridge_axis_errors(1, 1, &med_new, &med_old, &worst);
    ck_assert_msg(med_new <= 0.8 * med_old, "median axis error %.2f deg, ring only %.2f", med_new, med_old);
    ck_assert_msg(med_new <= 5.0, "median axis error %.2f deg (ring only %.2f)", med_new, med_old);
}
END_TEST

START_TEST(test_tube_grasp_on_ridge)
{
    /* The whole grasp path on the tube (and the table round it), through
     * the depth median: the chosen contact lies on the ridge, where the
     * lip sits symmetric on the tube, the axis near the true normal
     * there, and the seal verified. */
    const double x0 = 0.70, r = 0.016, len = 0.15, sigma = 0.0013;
    rigid3 T;
    rigid3_thesis_default(&T);
    synth_cloud raw, ext;
    synth_init(&raw, CAP);
    synth_init(&ext, CAP);
    grasp_params gp;
    grasp_params_default(&gp);
    grasp_ctx *g = grasp_ctx_create(CAP);
    ck_assert_ptr_nonnull(g);
    uint64_t rng = 11;
    double worst_err = 0.0, worst_off = 0.0;
    int verified = 0;
    enum { RUNS = 6 };
    for (int k = 0; k < RUNS; k++) {
        tube_cloud(&raw, &T, x0, r, len, sigma, 1, &rng);
        memcpy(ext.p, raw.p, (size_t)raw.n * sizeof raw.p[0]);
        ext.n = raw.n;
        double to[3] = { x0 - 0.08, -0.12, 0.0 }, tu[3] = { 0.16, 0, 0 }, tv[3] = { 0, 0.24, 0 };
        synth_rect(&ext, to, tu, tv, 0.003, sigma, &rng);
        synth_to_camera(&T, &raw, 0);
        synth_to_camera(&T, &ext, 0);
        grasp_input in;
        memset(&in, 0, sizeof in);
        in.raw = (const float (*)[3])raw.p;
        in.n_raw = raw.n;
        in.ext = (const float (*)[3])ext.p;
        in.n_ext = ext.n;
        grasp_result res;
        ck_assert_int_eq(grasp_run(g, &gp, &T, &in, &res), PNC_OK);
        double nt[3];
        tube_normal(res.contact_m, x0, r, nt);
        /* Distance from the ridge along the tube's surface. */
        double off = r * acos(fmin(1.0, nt[2]));
        double err = synth_angle_deg(res.normal, nt);
        if (off > worst_off) worst_off = off;
        if (err > worst_err) worst_err = err;
        verified += res.seal == GRASP_SEAL_VERIFIED;
    }
    /* Measured: at most 5.6 mm from the ridge, axis at most 3.7 degrees
     * off (the median's silhouette bias, test_tube_axis_median_silhouette;
     * 3.8 without the strip along the tube). */
    ck_assert_msg(worst_off <= 0.007, "contact %.1f mm from the ridge", worst_off * 1e3);
    ck_assert_msg(worst_err <= 4.5, "axis %.2f deg from the true normal", worst_err);
    ck_assert_int_ge(verified, RUNS / 2);
    grasp_ctx_destroy(g);
    synth_free(&raw);
    synth_free(&ext);
}
END_TEST

START_TEST(test_tube_ring_out_of_view_not_verified)
{
    /* The tube seen on its near side only (every point beyond 2 mm past
     * the ridge dropped: the far flank out of view), the cup 6 mm before
     * the ridge: a quarter or more of its ring has no points. With the
     * density the cloud has, that is an edge; with a density too low to
     * expect points there, it cannot be judged. Neither is a seal. */
    const double x0 = 0.70, r = 0.016, len = 0.15;
    rigid3 T;
    rigid3_thesis_default(&T);
    synth_cloud c;
    synth_init(&c, CAP);
    uint64_t rng = 3;
    tube_cloud(&c, &T, x0, r, len, 0.0013, 1, &rng);
    int m = 0;
    for (int i = 0; i < c.n; i++)
        if (c.p[i][0] < x0 + 0.002)
            memcpy(c.p[m++], c.p[i], sizeof c.p[0]);
    c.n = m;
    voxel_index *vi = voxel_index_create(CAP);
    int *scratch = malloc(SEAL_POINTS_MAX * sizeof *scratch);
    ck_assert_int_eq(voxel_index_build(vi, (const float (*)[3])c.p, c.n, 0.01f), 0);
    /* The cloud point nearest the spot 6 mm before the ridge. */
    double a = asin(0.006 / r), want[3] = { x0 - r * sin(a), 0.0, r + r * cos(a) };
    int best = 0;
    double bd = INFINITY;
    for (int i = 0; i < c.n; i++) {
        double dx = c.p[i][0] - want[0], dy = c.p[i][1], dz = c.p[i][2] - want[2];
        if (dx * dx + dy * dy + dz * dz < bd) {
            bd = dx * dx + dy * dy + dz * dz;
            best = i;
        }
    }
    const float *q = c.p[best];
    double nt[3];
    tube_normal(q, x0, r, nt);
    float n0[3] = { (float)nt[0], (float)nt[1], (float)nt[2] };
    grasp_params gp;
    grasp_params_default(&gp);
    seal_params sp = seal_from(&gp.suction, 1.2f);
    seal_report rep;
    seal_verdict v = seal_check(&sp, vi, (const float (*)[3])c.p, NULL, q, n0, 1.0f / (0.003f * 0.003f), scratch, &rep);
    ck_assert_msg(v != SEAL_OK, "dense: verdict %d (%s), coverage %.2f", v, seal_why_name(rep.why), rep.coverage);
    v = seal_check(&sp, vi, (const float (*)[3])c.p, NULL, q, n0, 1.0f, scratch, &rep);
    ck_assert_msg(v != SEAL_OK, "sparse: verdict %d (%s), coverage %.2f", v, seal_why_name(rep.why), rep.coverage);
    /* The whole tube at the same spot: the ring is seen all round. */
    rng = 3;
    tube_cloud(&c, &T, x0, r, len, 0.0013, 1, &rng);
    ck_assert_int_eq(voxel_index_build(vi, (const float (*)[3])c.p, c.n, 0.01f), 0);
    seal_check(&sp, vi, (const float (*)[3])c.p, NULL, q, n0, 1.0f / (0.003f * 0.003f), scratch, &rep);
    ck_assert_msg(rep.coverage >= 0.75f, "whole tube: coverage %.2f", rep.coverage);
    free(scratch);
    voxel_index_destroy(vi);
    synth_free(&c);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("grasp_tube");
    TCase *tc = tcase_create("tube");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_tube_axis_white_noise);
    tcase_add_test(tc, test_tube_axis_strip_along);
    tcase_add_test(tc, test_tube_rise_round_bent_tube);
    tcase_add_test(tc, test_tube_axis_median_silhouette);
    tcase_add_test(tc, test_tube_grasp_on_ridge);
    tcase_add_test(tc, test_tube_ring_out_of_view_not_verified);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    SRunner *sr = srunner_create(suite());
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
