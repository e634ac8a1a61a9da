/* test_geometry.c — the building blocks of the grasp path: the voxel
 * index against brute force, the cloud filters, normals on analytic
 * surfaces, the seal's curvature prediction, the pose and quaternion, and
 * the calibration check. */
#include "perception_c/grasp/cloud_filter.h"
#include "perception_c/grasp/normals.h"
#include "perception_c/grasp/pose.h"
#include "perception_c/common/rigid3.h"
#include "perception_c/grasp/seal.h"
#include "perception_c/grasp/voxel_index.h"
#include "tests/grasp/synth.h"

#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static float d2f(const float a[3], const float b[3])
{
    float dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return dx * dx + dy * dy + dz * dz;
}

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

START_TEST(test_index_matches_brute_force)
{
    enum { N = 3000, K = 12 };
    float (*p)[3] = malloc(N * sizeof *p);
    uint64_t rng = 7;
    for (int i = 0; i < N; i++)
        for (int a = 0; a < 3; a++)
            p[i][a] = (float)(0.1 * synth_gauss(&rng)) - 1.0f;   /* negative cells too */
    voxel_index *vi = voxel_index_create(N);
    ck_assert_ptr_nonnull(vi);
    ck_assert_int_eq(voxel_index_build(vi, (const float (*)[3])p, N, 0.02f), 0);
    int out[N];
    float bd[N];
    for (int q = 0; q < 200; q++) {
        const float *c = p[(q * 37) % N];
        float r = 0.03f;
        int want = 0;
        for (int i = 0; i < N; i++)
            want += d2f(p[i], c) <= r * r;
        int got = voxel_index_radius(vi, c, r, out, N);
        ck_assert_int_eq(got, want);
        for (int t = 0; t < got; t++)
            ck_assert(d2f(p[out[t]], c) <= r * r);
        /* K-NN: the same distances as sorting all of them. */
        for (int i = 0; i < N; i++)
            bd[i] = d2f(p[i], c);
        qsort(bd, N, sizeof bd[0], cmp_float);
        int idx[K];
        float dd[K];
        int m = voxel_index_knn(vi, c, K, 50, idx, dd);
        ck_assert_int_eq(m, K);
        for (int k = 0; k < K; k++) {
            ck_assert_float_eq(dd[k], bd[k]);
            ck_assert_float_eq(d2f(p[idx[k]], c), dd[k]);
        }
    }
    ck_assert_int_eq(voxel_index_build(vi, (const float (*)[3])p, N + 1, 0.02f), -1);
    ck_assert_int_eq(voxel_index_build(vi, (const float (*)[3])p, N, 0.0f), -1);
    voxel_index_destroy(vi);
    free(p);
}
END_TEST

START_TEST(test_two_cloud_thesis_threshold)
{
    /* raw: 4 points at distance 1 and 4 at distance 3 from the origin:
     * mu = 2, sigma = 1, alpha = 1.5. */
    float raw[8][3] = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 },
                        { 3, 0, 0 }, { -3, 0, 0 }, { 0, 3, 0 }, { 0, -3, 0 } };
    float ext[5][3] = { { 0, 0, 1.5f }, { 0, 0, 1.49f }, { 0, 0, 1.51f }, { 0.2f, 0, 0 }, { 0, 2, 0 } };
    int keep[5];
    int n = cloud_two_cloud_thesis((const float (*)[3])raw, 8, (const float (*)[3])ext, 5, 0.5f, keep);
    ck_assert_int_eq(n, 3);
    ck_assert_int_eq(keep[0], 0);
    ck_assert_int_eq(keep[1], 1);
    ck_assert_int_eq(keep[2], 3);
}
END_TEST

START_TEST(test_sor_removes_outliers_e4)
{
    synth_cloud c;
    synth_init(&c, 2000);
    uint64_t rng = 3;
    double o[3] = { 0, 0, 1 }, u[3] = { 0.2, 0, 0 }, v[3] = { 0, 0.2, 0 };
    synth_rect(&c, o, u, v, 0.005, 0.0, &rng);
    int n_plane = c.n;
    const float far[3][3] = { { 0.1f, 0.1f, 1.08f }, { 0.05f, 0.02f, 0.93f }, { 0.3f, 0.3f, 1.0f } };
    for (int i = 0; i < 3; i++)
        memcpy(c.p[c.n++], far[i], sizeof far[i]);
    cloud_filter *cf = cloud_filter_create(c.n);
    int *keep = malloc(c.n * sizeof *keep);
    int n = cloud_sor(cf, (const float (*)[3])c.p, c.n, 10, 3.0f, 0.02f, keep);
    /* E4: the isolated points go, every plane point stays. */
    ck_assert_int_eq(n, n_plane);
    for (int i = 0; i < n; i++)
        ck_assert_int_eq(keep[i], i);
    cloud_filter_destroy(cf);
    free(keep);
    synth_free(&c);
}
END_TEST

START_TEST(test_uniform_filter_spacing)
{
    synth_cloud c;
    synth_init(&c, 5000);
    uint64_t rng = 11;
    double o[3] = { 0, 0, 1 }, u[3] = { 0.1, 0, 0 }, v[3] = { 0, 0.1, 0 };
    synth_rect(&c, o, u, v, 0.002, 0.0005, &rng);
    cloud_filter *cf = cloud_filter_create(c.n);
    int *keep = malloc(c.n * sizeof *keep);
    float dmin = 0.005f;
    int n = cloud_uniform(cf, (const float (*)[3])c.p, c.n, dmin, keep);
    ck_assert_int_lt(n, c.n / 3);
    ck_assert_int_gt(n, 0);
    /* No two kept points closer than d_min; every dropped point is within
     * d_min of a kept one. */
    char *kept = calloc(c.n, 1);
    for (int i = 0; i < n; i++)
        kept[keep[i]] = 1;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            ck_assert(d2f(c.p[keep[i]], c.p[keep[j]]) >= dmin * dmin);
    for (int i = 0; i < c.n; i++) {
        if (kept[i])
            continue;
        int near = 0;
        for (int j = 0; j < n && !near; j++)
            near = d2f(c.p[i], c.p[keep[j]]) < dmin * dmin;
        ck_assert(near);
    }
    free(kept);
    cloud_filter_destroy(cf);
    free(keep);
    synth_free(&c);
}
END_TEST

START_TEST(test_connected_filter_drops_table_and_neighbour)
{
    /* A box on a table with a second box 5 cm away; ext is everything,
     * raw is the first box's top minus a strip (what a segmentation that
     * split a label off would give). */
    rigid3 T;
    rigid3_thesis_default(&T);
    synth_cloud ext, raw;
    synth_init(&ext, 60000);
    synth_init(&raw, 20000);
    uint64_t rng = 5;
    double lo[3] = { 0.95, -0.05, 0.0 }, hi[3] = { 1.05, 0.05, 0.08 };
    synth_box_visible(&ext, lo, hi, 0.004, 0.0, &rng);
    int n_box = ext.n;
    double lo2[3] = { 0.95, 0.10, 0.0 }, hi2[3] = { 1.05, 0.20, 0.06 };
    synth_box_visible(&ext, lo2, hi2, 0.004, 0.0, &rng);
    int n_two = ext.n;
    double to[3] = { 0.85, -0.15, 0.0 }, tu[3] = { 0.3, 0, 0 }, tv[3] = { 0, 0.4, 0 };
    synth_rect(&ext, to, tu, tv, 0.004, 0.0, &rng);
    int n_top = 0;
    for (int i = 0; i < n_box; i++)
        if (ext.p[i][2] > 0.079f) {
            n_top++;
            if (fabsf(ext.p[i][1]) > 0.01f)
                memcpy(raw.p[raw.n++], ext.p[i], sizeof raw.p[0]);
        }
    synth_to_camera(&T, &ext, 0);
    synth_to_camera(&T, &raw, 0);
    cloud_filter *cf = cloud_filter_create(ext.n);
    int *keep = malloc(ext.n * sizeof *keep);
    cloud_connected_params p = { 0.008f, 200, 0.3f, 0.01f, 3.0f, { 0, 0, 0 }, { 0, 0, 0 }, 25.0f, NULL };
    float plane[4];
    int n = cloud_two_cloud_connected(cf, (const float (*)[3])raw.p, raw.n,
                                      (const float (*)[3])ext.p, ext.n, &p, plane, keep);
    int in_box = 0, on_two = 0, top = 0;
    for (int i = 0; i < n; i++) {
        if (keep[i] < n_top) top++;
        if (keep[i] < n_box) in_box++;
        else if (keep[i] < n_two) on_two++;
    }
    /* The split-off strip is back, the other box and the table are not;
     * of the front face, the bottom 8 mm (on the table plane) and the far
     * corners (beyond the growth limit around raw) are lost. */
    ck_assert_int_eq(on_two, 0);
    ck_assert_int_eq(n, in_box);
    ck_assert_int_eq(top, n_top);
    ck_assert_int_ge(in_box, n_box * 8 / 10);
    /* The plane is the table, facing the camera. */
    float cam_up = plane[3];   /* signed distance of the camera origin */
    ck_assert_float_eq_tol(cam_up, 1.0591f, 1e-3f);
    /* The thesis's filter on the same clouds cannot restore the ends of
     * the box's front face it drops. */
    int m = cloud_two_cloud_thesis((const float (*)[3])raw.p, raw.n, (const float (*)[3])ext.p, ext.n, 0.5f, keep);
    ck_assert_int_lt(m, in_box);
    cloud_filter_destroy(cf);
    free(keep);
    synth_free(&ext);
    synth_free(&raw);
}
END_TEST

START_TEST(test_object_filter_stays_on_the_object)
{
    /* Two boxes on a table 5 mm apart, closer than the growth step: the
     * connected filter from the first box's top swallows the second; the
     * object filter, given the first box as the object, does not, unless
     * the second is marked as lying in the segment's box (bit 1). */
    rigid3 T;
    rigid3_thesis_default(&T);
    synth_cloud ext, raw;
    synth_init(&ext, 60000);
    synth_init(&raw, 20000);
    uint64_t rng = 7;
    double lo[3] = { 0.95, -0.05, 0.0 }, hi[3] = { 1.05, 0.05, 0.08 };
    synth_box_visible(&ext, lo, hi, 0.004, 0.0, &rng);
    int n_box = ext.n;
    double lo2[3] = { 0.95, 0.055, 0.0 }, hi2[3] = { 1.05, 0.15, 0.06 };
    synth_box_visible(&ext, lo2, hi2, 0.004, 0.0, &rng);
    int n_two = ext.n;
    double to[3] = { 0.85, -0.15, 0.0 }, tu[3] = { 0.3, 0, 0 }, tv[3] = { 0, 0.4, 0 };
    synth_rect(&ext, to, tu, tv, 0.004, 0.0, &rng);
    int n_top = 0;
    for (int i = 0; i < n_box; i++)
        if (ext.p[i][2] > 0.079f) {
            n_top++;
            memcpy(raw.p[raw.n++], ext.p[i], sizeof raw.p[0]);
        }
    synth_to_camera(&T, &ext, 0);
    synth_to_camera(&T, &raw, 0);
    uint8_t *obj = calloc((size_t)ext.n, 1);
    for (int i = 0; i < n_box; i++) obj[i] = 1;
    cloud_filter *cf = cloud_filter_create(ext.n);
    int *keep = malloc(ext.n * sizeof *keep);
    cloud_connected_params p = { 0.008f, 200, 0.3f, 0.01f, 0.0f, { 0, 0, 0 }, { 0, 0, 0 }, 25.0f, NULL };
    float plane[4];
    int counts[3][3];   /* filter x (box, second box, table) */
    for (int pass = 0; pass < 3; pass++) {
        if (pass == 2)
            for (int i = n_box; i < n_two; i++) obj[i] = 2;
        int n = pass == 0 ? cloud_two_cloud_connected(cf, (const float (*)[3])raw.p, raw.n,
                                                      (const float (*)[3])ext.p, ext.n, &p, plane, keep)
                          : cloud_two_cloud_object(cf, (const float (*)[3])raw.p, raw.n,
                                                   (const float (*)[3])ext.p, ext.n, obj, &p, plane, keep);
        int *c = counts[pass];
        c[0] = c[1] = c[2] = 0;
        for (int i = 0; i < n; i++) c[keep[i] < n_box ? 0 : keep[i] < n_two ? 1 : 2]++;
        ck_assert_int_eq(c[2], 0);
        ck_assert_int_ge(c[0], n_box * 8 / 10);
        ck_assert_float_eq_tol(plane[3], 1.0591f, 1e-3f);   /* the table */
    }
    ck_assert_int_gt(counts[0][1], (n_two - n_box) / 2);   /* connected: the neighbour too */
    ck_assert_int_eq(counts[1][1], 0);                     /* object: not */
    ck_assert_int_eq(counts[1][0], counts[0][0]);
    ck_assert_int_eq(counts[2][1], counts[0][1]);          /* marked free: as connected */
    cloud_filter_destroy(cf);
    free(keep);
    free(obj);
    synth_free(&ext);
    synth_free(&raw);
}
END_TEST

START_TEST(test_object_filter_keeps_grown_points_on_the_plane)
{
    /* A box on a table, the whole box the object: its bottom 8 mm lie in
     * the plane's band and are dropped with it, unless marked as grown
     * (bit 2: the target's growth, already kept off the support, chose
     * them). The table stays out either way. */
    rigid3 T;
    rigid3_thesis_default(&T);
    synth_cloud ext, raw;
    synth_init(&ext, 60000);
    synth_init(&raw, 20000);
    uint64_t rng = 9;
    double lo[3] = { 0.95, -0.05, 0.0 }, hi[3] = { 1.05, 0.05, 0.08 };
    synth_box_visible(&ext, lo, hi, 0.004, 0.0, &rng);
    int n_box = ext.n;
    double to[3] = { 0.85, -0.15, 0.0 }, tu[3] = { 0.3, 0, 0 }, tv[3] = { 0, 0.3, 0 };
    synth_rect(&ext, to, tu, tv, 0.004, 0.0, &rng);
    int n_low = 0;
    uint8_t *obj = calloc((size_t)ext.n, 1);
    for (int i = 0; i < n_box; i++) {
        obj[i] = 1;
        if (ext.p[i][2] > 0.079f) memcpy(raw.p[raw.n++], ext.p[i], sizeof raw.p[0]);
        n_low += ext.p[i][2] <= 0.006f;
    }
    ck_assert_int_gt(n_low, 20);
    synth_to_camera(&T, &ext, 0);
    synth_to_camera(&T, &raw, 0);
    cloud_filter *cf = cloud_filter_create(ext.n);
    int *keep = malloc(ext.n * sizeof *keep);
    cloud_connected_params p = { 0.008f, 200, 0.3f, 0.01f, 0.0f, { 0, 0, 0 }, { 0, 0, 0 }, 25.0f, NULL };
    float plane[4];
    int kept[2], table[2];
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1)
            for (int i = 0; i < n_box; i++) obj[i] |= 4;
        int n = cloud_two_cloud_object(cf, (const float (*)[3])raw.p, raw.n, (const float (*)[3])ext.p, ext.n,
                                       obj, &p, plane, keep);
        kept[pass] = table[pass] = 0;
        for (int i = 0; i < n; i++) {
            kept[pass] += keep[i] < n_box;
            table[pass] += keep[i] >= n_box;
        }
        ck_assert_float_eq_tol(plane[3], 1.0591f, 1e-3f);   /* the table */
    }
    ck_assert_int_eq(table[0], 0);
    ck_assert_int_eq(table[1], 0);
    ck_assert_int_eq(kept[1], n_box);                  /* grown: every box point */
    ck_assert_int_le(kept[0], n_box - n_low);          /* not: the bottom band dropped */
    cloud_filter_destroy(cf);
    free(keep);
    free(obj);
    synth_free(&ext);
    synth_free(&raw);
}
END_TEST

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* A low box (2 cm) on a table seen with 3 mm of depth noise, the table
 * 30 x 30 cm round it. Given the table's plane (the whole frame's, as the
 * pipeline passes it under a calibration), the filter takes it as is: no
 * table point is kept, every point of the box's top is. The control: the
 * plane fitted to this patch alone leaves table points in the cloud. */
START_TEST(test_connected_filter_given_support_plane)
{
    rigid3 T;
    rigid3_thesis_default(&T);
    synth_cloud ext, raw;
    synth_init(&ext, 20000);
    synth_init(&raw, 5000);
    uint64_t rng = 21;
    double lo[3] = { 0.95, -0.03, 0.0 }, hi[3] = { 1.01, 0.03, 0.02 };
    synth_box_visible(&ext, lo, hi, 0.004, 0.003, &rng);
    int n_box = ext.n;
    double to[3] = { 0.83, -0.15, 0.0 }, tu[3] = { 0.30, 0, 0 }, tv[3] = { 0, 0.30, 0 };
    synth_rect(&ext, to, tu, tv, 0.004, 0.003, &rng);
    uint8_t *is_top = calloc((size_t)ext.n, 1);
    int n_top = 0;
    for (int i = 0; i < n_box; i++)
        if (ext.p[i][2] > 0.012f) {
            memcpy(raw.p[raw.n++], ext.p[i], sizeof raw.p[0]);
            is_top[i] = 1;
            n_top++;
        }
    synth_to_camera(&T, &ext, 0);
    synth_to_camera(&T, &raw, 0);
    /* The table z = 0 in the camera frame: n = R^T e_z (toward the camera,
     * which is above it), d = -n . (R^T (0 - t)) = n_robot . t. */
    float support[4] = { (float)T.R[6], (float)T.R[7], (float)T.R[8], (float)T.t[2] };
    cloud_filter *cf = cloud_filter_create(ext.n);
    int *keep = malloc(ext.n * sizeof *keep);
    cloud_connected_params p = { 0.008f, 200, 0.15f, 0.01f, 0.0f, { 0, 0, 0 },
                                 { (float)T.R[6], (float)T.R[7], (float)T.R[8] }, 25.0f, support };
    float plane[4];
    int kept[2];
    for (int given = 1; given >= 0; given--) {
        p.support = given ? support : NULL;
        int n = cloud_two_cloud_connected(cf, (const float (*)[3])raw.p, raw.n,
                                          (const float (*)[3])ext.p, ext.n, &p, plane, keep);
        int top = 0, table = 0;
        for (int i = 0; i < n; i++) {
            top += is_top[keep[i]];
            if (keep[i] >= n_box) table++;
        }
        kept[given] = table;
        if (given) {
            for (int a = 0; a < 4; a++)
                ck_assert_float_eq(plane[a], support[a]);
            ck_assert_int_eq(table, 0);
            ck_assert_int_eq(top, n_top);
        }
    }
    ck_assert_int_gt(kept[0], 0);   /* the control: the patch's own plane leaves table points */
    free(is_top);
    cloud_filter_destroy(cf);
    free(keep);
    synth_free(&ext);
    synth_free(&raw);
}
END_TEST

START_TEST(test_connected_filter_table_not_top_face)
{
    /* The segment is only the box's front face; its top face (20 x 20 cm)
     * outnumbers the strip of table in the box: the most-populated plane
     * is the top, the supporting plane is the table under the object. */
    rigid3 T;
    rigid3_thesis_default(&T);
    synth_cloud ext, raw;
    synth_init(&ext, 60000);
    synth_init(&raw, 20000);
    uint64_t rng = 8;
    double lo[3] = { 0.90, -0.10, 0.0 }, hi[3] = { 1.10, 0.10, 0.06 };
    synth_box_visible(&ext, lo, hi, 0.004, 0.0, &rng);
    int n_box = ext.n;
    double to[3] = { 0.83, -0.10, 0.0 }, tu[3] = { 0.065, 0, 0 }, tv[3] = { 0, 0.2, 0 };
    synth_rect(&ext, to, tu, tv, 0.004, 0.0, &rng);
    int n_top = 0;
    for (int i = 0; i < n_box; i++) {
        if (ext.p[i][2] > 0.059f)
            n_top++;
        else if (ext.p[i][2] > 0.012f)
            memcpy(raw.p[raw.n++], ext.p[i], sizeof raw.p[0]);
    }
    synth_to_camera(&T, &ext, 0);
    synth_to_camera(&T, &raw, 0);
    cloud_filter *cf = cloud_filter_create(ext.n);
    int *keep = malloc(ext.n * sizeof *keep);
    cloud_connected_params p = { 0.008f, 300, 0.15f, 0.01f, 0.0f, { 0, 0, 0 },
                                 { (float)T.R[6], (float)T.R[7], (float)T.R[8] }, 25.0f, NULL };
    float plane[4];
    int n = cloud_two_cloud_connected(cf, (const float (*)[3])raw.p, raw.n,
                                      (const float (*)[3])ext.p, ext.n, &p, plane, keep);
    int top = 0, table = 0;
    for (int i = 0; i < n; i++) {
        if (keep[i] < n_top) top++;
        if (keep[i] >= n_box) table++;
    }
    ck_assert_int_eq(top, n_top);
    ck_assert_int_eq(table, 0);
    ck_assert_float_eq_tol(plane[3], 1.0591f, 1e-3f);   /* the table, 1.0591 m under the camera */
    /* Without up, the top face is taken for the support and lost. */
    cloud_connected_params q = p;
    q.up[0] = q.up[1] = q.up[2] = 0.0f;
    n = cloud_two_cloud_connected(cf, (const float (*)[3])raw.p, raw.n,
                                  (const float (*)[3])ext.p, ext.n, &q, plane, keep);
    top = 0;
    for (int i = 0; i < n; i++)
        if (keep[i] < n_top) top++;
    ck_assert_int_lt(top, n_top / 2);
    cloud_filter_destroy(cf);
    free(keep);
    synth_free(&ext);
    synth_free(&raw);
}
END_TEST

/* Normals of a tilted plane seen from a camera at the origin; returns the
 * median and the worst angular error (degrees) of the smoothed normals. */
static void plane_normals(double sigma, double *median, double *worst)
{
    synth_cloud c;
    synth_init(&c, 10000);
    uint64_t rng = 99;
    double o[3] = { -0.1, -0.1, 1.0 }, u[3] = { 0.2, 0.0, 0.05 }, v[3] = { 0.0, 0.2, 0.08 };
    synth_rect(&c, o, u, v, 0.003, sigma, &rng);
    double n_true[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
    if (n_true[2] > 0)   /* toward the camera at the origin */
        for (int a = 0; a < 3; a++) n_true[a] = -n_true[a];
    voxel_index *vi = voxel_index_create(c.n);
    voxel_index_build(vi, (const float (*)[3])c.p, c.n, 0.01f);
    int *nbr = malloc((size_t)c.n * 16 * sizeof *nbr);
    float (*raw)[3] = malloc(c.n * sizeof *raw), (*sm)[3] = malloc(c.n * sizeof *sm);
    float view[3] = { 0, 0, 0 };
    ck_assert_int_eq(normals_estimate(vi, (const float (*)[3])c.p, c.n, 16, view, 1, nbr, raw, sm), 0);
    double *err = malloc(c.n * sizeof *err);
    *worst = 0.0;
    for (int i = 0; i < c.n; i++) {
        err[i] = synth_angle_deg(sm[i], n_true);
        if (err[i] > *worst) *worst = err[i];
    }
    qsort(err, c.n, sizeof *err, cmp_double);
    *median = err[c.n / 2];
    free(err); free(nbr); free(raw); free(sm);
    voxel_index_destroy(vi);
    synth_free(&c);
}

START_TEST(test_plane_normal_exact)
{
    double med, worst;
    plane_normals(0.0, &med, &worst);
    /* Exact up to float rounding: the points are stored as floats. */
    ck_assert_msg(worst < 0.01, "worst %.6f deg", worst);
}
END_TEST

START_TEST(test_plane_normal_noise)
{
    /* 1 mm noise on a 3 mm grid, 16 neighbours (about 1 cm across) and one
     * smoothing pass: the normal's spread is of order sigma / radius. */
    double med, worst;
    plane_normals(0.001, &med, &worst);
    ck_assert_msg(med < 4.0, "median %.3f deg", med);
    ck_assert_msg(worst < 15.0, "worst %.3f deg", worst);
    double med0, worst0;
    plane_normals(0.0005, &med0, &worst0);
    ck_assert_msg(med0 < med, "half the noise, smaller error: %.3f vs %.3f", med0, med);
}
END_TEST

START_TEST(test_normals_vertical_face_e9)
{
    /* A vertical face seen edge-on by the thesis's z = f(x, y) fit; the
     * eigenvector gets it, facing the camera. */
    synth_cloud c;
    synth_init(&c, 5000);
    uint64_t rng = 1;
    double o[3] = { -0.1, -0.1, 1.0 }, u[3] = { 0.2, 0, 0 }, v[3] = { 0, 0.2, 0 };
    synth_rect(&c, o, u, v, 0.004, 0.0, &rng);
    /* The face is the plane z = 1 seen from a viewpoint off to the side
     * at z = 2, x = 0: normal (0, 0, +1). */
    voxel_index *vi = voxel_index_create(c.n);
    voxel_index_build(vi, (const float (*)[3])c.p, c.n, 0.01f);
    int *nbr = malloc((size_t)c.n * 8 * sizeof *nbr);
    float (*nr)[3] = malloc(c.n * sizeof *nr);
    float view[3] = { 0, 0, 2 };
    normals_estimate(vi, (const float (*)[3])c.p, c.n, 8, view, 0, nbr, nr, nr);
    const double up[3] = { 0, 0, 1 };
    for (int i = 0; i < c.n; i++)
        ck_assert(synth_angle_deg(nr[i], up) < 1e-3);
    free(nbr); free(nr);
    voxel_index_destroy(vi);
    synth_free(&c);
}
END_TEST

static void assert_unit_q1(const double q[4])
{
    double l = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    ck_assert_double_eq_tol(l, 1.0, 1e-6);
    ck_assert(q[0] >= 0.0);
}

/* A height field z = f(x, y) on a 1 mm grid over 50 x 50 mm. */
enum { SEAL_GRID = 51 };
static int height_field(float (*p)[3], int kind, double r_m, double tilt_rad)
{
    int n = 0;
    for (int i = 0; i < SEAL_GRID; i++)
        for (int j = 0; j < SEAL_GRID; j++) {
            double x = (i - SEAL_GRID / 2) * 0.001, y = (j - SEAL_GRID / 2) * 0.001, z;
            if (kind == 0)        /* a tube along x (a banana's body) */
                z = y * y < r_m * r_m ? sqrt(r_m * r_m - y * y) - r_m : -r_m;
            else if (kind == 1)   /* a sphere (a dome's top) */
                z = x * x + y * y < r_m * r_m ? sqrt(r_m * r_m - x * x - y * y) - r_m : -r_m;
            else                  /* a plane tilted about y */
                z = tan(tilt_rad) * x;
            p[n][0] = (float)x;
            p[n][1] = (float)y;
            p[n][2] = (float)z;
            n++;
        }
    return n;
}

START_TEST(test_seal_spread_sees_curvature)
{
    /* The lip (R_g = 1 cm) on an 18 mm tube sags 18 - sqrt(18^2 - 10^2)
     * = 3.03 mm across the tube (the world's gap spread), which a plane
     * fit of the ring hides (rms about 1 mm); on a sphere centred on its
     * normal the lip sees no spread at all, nor on a tilted plane. */
    static float p[SEAL_GRID * SEAL_GRID][3];
    int *scratch = malloc(SEAL_POINTS_MAX * sizeof *scratch);
    voxel_index *vi = voxel_index_create(SEAL_GRID * SEAL_GRID);
    const float up[3] = { 0, 0, 1 }, origin[3] = { 0, 0, 0 };
    /* The ring only, one fit: the fields not named are 0 (off). */
    seal_params sp = { .radius_m = 0.01f, .rms_max_m = 0.01f, .height_tol_m = 0.01f, .ring_inner = 0.7f,
                       .ring_outer = 1.3f, .sectors = 8, .sector_on_frac = 0.8f, .min_expected = 3.0f,
                       .min_coverage = 0.75f, .spread_max_m = 0.0025f };
    const float density = 1.0f / (0.001f * 0.001f);
    for (int kind = 0; kind < 3; kind++) {
        int n = height_field(p, kind, kind == 0 ? 0.018 : 0.030, 20.0 * M_PI / 180.0);
        ck_assert_int_eq(voxel_index_build(vi, (const float (*)[3])p, n, 0.01f), 0);
        float axis[3] = { up[0], up[1], up[2] };
        if (kind == 2) {   /* the tilted plane's normal */
            axis[0] = -sinf(20.0f * (float)M_PI / 180.0f);
            axis[2] = cosf(20.0f * (float)M_PI / 180.0f);
        }
        seal_report rep;
        seal_verdict v = seal_check(&sp, vi, (const float (*)[3])p, NULL, origin, axis, density, scratch, &rep);
        if (kind == 0) {
            /* The quadric's R^2 / 2r = 2.78 mm plus what the annulus out
             * to 13 mm adds of the circle's higher terms. */
            ck_assert_float_ge(rep.spread_m, 0.0027f);
            ck_assert_float_le(rep.spread_m, 0.0034f);
            ck_assert_int_eq(v, SEAL_BAD);
        } else {
            ck_assert_float_le(rep.spread_m, 0.0003f);
            ck_assert_int_eq(v, SEAL_OK);
        }
        /* The gap under the lip once the face touches: on the 30 mm
         * sphere the centre touches first and the lip hangs its sag,
         * 30 - sqrt(30^2 - 10^2) = 1.72 mm, above the surface; on the
         * planes nothing. */
        if (kind == 1)
            ck_assert_msg(rep.gap_m >= 0.0015f && rep.gap_m <= 0.0019f, "gap %.3f mm", rep.gap_m * 1e3);
        else if (kind == 2)
            ck_assert_msg(rep.gap_m <= 0.0003f, "gap %.3f mm", rep.gap_m * 1e3);
        /* Off: the same ring passes the plane tests alone (rms within 1 cm). */
        seal_params off = sp;
        off.spread_max_m = 0.0f;
        ck_assert_int_eq(seal_check(&off, vi, (const float (*)[3])p, NULL, origin, axis, density, scratch, &rep),
                         SEAL_OK);
        ck_assert(isnan(rep.spread_m));
    }
    voxel_index_destroy(vi);
    free(scratch);
}
END_TEST

START_TEST(test_seal_sparse_ring_not_verified)
{
    /* A flat ring the cloud samples with 10 points (one or two in each of
     * the 8 sectors) has too few to fit the quadric the spread test needs
     * (12): its plane alone would verify it, with the axis of 10 points
     * (on the evaluation's box and can tops 10-28 deg off). With the
     * spread test on, such a ring cannot be called sealed; with 16 points
     * the quadric is fitted and the flat ring is verified. */
    static float p[32][3];
    int *scratch = malloc(SEAL_POINTS_MAX * sizeof *scratch);
    voxel_index *vi = voxel_index_create(32);
    const float up[3] = { 0, 0, 1 }, origin[3] = { 0, 0, 0 };
    /* The ring only, one fit: the fields not named are 0 (off). */
    seal_params sp = { .radius_m = 0.01f, .rms_max_m = 0.01f, .height_tol_m = 0.003f, .ring_inner = 0.7f,
                       .ring_outer = 1.3f, .sectors = 8, .sector_on_frac = 0.8f, .min_expected = 3.0f,
                       .min_coverage = 0.75f, .spread_max_m = 0.0035f };
    const float density = 1.0f;   /* no sector expects a point: the coverage decides */
    for (int m = 10; m <= 16; m += 6) {
        for (int k = 0; k < m; k++) {
            /* Two radii across the ring: on one circle the quadric's
             * u^2 + w^2 and constant terms cannot be told apart. */
            double th = 2.0 * M_PI * (k + 0.5) / m, rk = k % 2 ? 0.012 : 0.008;
            p[k][0] = (float)(rk * cos(th));
            p[k][1] = (float)(rk * sin(th));
            p[k][2] = 0.0f;
        }
        ck_assert_int_eq(voxel_index_build(vi, (const float (*)[3])p, m, 0.01f), 0);
        seal_report rep;
        seal_verdict v = seal_check(&sp, vi, (const float (*)[3])p, NULL, origin, up, density, scratch, &rep);
        ck_assert_int_eq(rep.n_ring, m);
        ck_assert_float_eq(rep.coverage, 1.0f);
        if (m < 12) {
            ck_assert(isnan(rep.spread_m));
            ck_assert_int_eq(v, SEAL_UNKNOWN);
        } else {
            ck_assert_float_le(rep.spread_m, 1e-6f);
            ck_assert_int_eq(v, SEAL_OK);
        }
        /* Without the spread test the plane's verdict stands. */
        seal_params off = sp;
        off.spread_max_m = 0.0f;
        ck_assert_int_eq(seal_check(&off, vi, (const float (*)[3])p, NULL, origin, up, density, scratch, &rep),
                         SEAL_OK);
    }
    voxel_index_destroy(vi);
    free(scratch);
}
END_TEST

START_TEST(test_seal_tolerance_follows_ring_noise)
{
    /* A flat top the sensor sees with a dark material's noise: 5 points a
     * sector, heights about 1.5 mm off the plane, and one sector holding
     * two at +-4 mm, beyond the range model's 3 mm tolerance. With that
     * tolerance alone the sector is an "edge" and the face refused; with
     * the tolerance at 2.5 x the ring's robust noise (1.4826 x the median
     * |deviation| within the sectors) the face is verified, and the
     * roughness allowed (1 mm) takes that noise in as the range model's
     * does. Two sectors 9 mm below the rest (a step: every point off by
     * the same, no scatter added) stay an edge. */
    enum { PER = 5, SECT = 8, N = PER * SECT };
    static float p[N][3];
    int *scratch = malloc(SEAL_POINTS_MAX * sizeof *scratch);
    voxel_index *vi = voxel_index_create(N);
    const float up[3] = { 0, 0, 1 }, origin[3] = { 0, 0, 0 };
    /* The plane tests only (no quadric): the fields not named are 0. */
    seal_params sp = { .radius_m = 0.01f, .rms_max_m = 0.001f, .height_tol_m = 0.003f, .ring_inner = 0.7f,
                       .ring_outer = 1.3f, .sectors = SECT, .sector_on_frac = 0.8f, .min_expected = 3.0f,
                       .min_coverage = 0.75f };
    const double noise_mm[PER] = { 1.2, -1.5, 1.8, -1.0, 1.4 };
    const float density = 1.0f;   /* no sector expects a point: the points decide */
    for (int kind = 0; kind < 2; kind++) {
        for (int s = 0; s < SECT; s++)
            for (int k = 0; k < PER; k++) {
                double th = 2.0 * M_PI * (s + (k + 0.5) / PER) / SECT - M_PI, rk = k % 2 ? 0.0115 : 0.0085;
                double h = noise_mm[(k + s) % PER] * 1e-3;
                if (kind == 0 && s == 3 && k >= 3)
                    h = k == 3 ? 0.004 : -0.004;   /* the two noisy points */
                if (kind == 1 && (s == 5 || s == 6))
                    h -= 0.009;                    /* the step */
                p[s * PER + k][0] = (float)(rk * cos(th));
                p[s * PER + k][1] = (float)(rk * sin(th));
                p[s * PER + k][2] = (float)h;
            }
        ck_assert_int_eq(voxel_index_build(vi, (const float (*)[3])p, N, 0.01f), 0);
        seal_report rep;
        seal_params off = sp;
        seal_verdict v = seal_check(&off, vi, (const float (*)[3])p, NULL, origin, up, density, scratch, &rep);
        ck_assert_int_eq(rep.n_ring, N);
        ck_assert_float_eq(rep.height_tol_m, 0.003f);
        ck_assert_int_eq(v, SEAL_BAD);
        ck_assert_int_eq(rep.why, SEAL_WHY_EDGE);
        seal_params on = sp;
        on.noise_k = 2.5f;
        on.noise_tol_max_m = 0.006f;
        v = seal_check(&on, vi, (const float (*)[3])p, NULL, origin, up, density, scratch, &rep);
        ck_assert_float_gt(rep.height_tol_m, 0.004f);
        ck_assert_float_le(rep.height_tol_m, 0.006f);
        if (kind == 0) {
            ck_assert_int_eq(rep.bad_sectors, 0);
            ck_assert_float_gt(rep.rms_m, 0.001f);   /* rough by the range model alone */
            ck_assert_int_eq(v, SEAL_OK);
        } else {
            ck_assert_msg(rep.bad_sectors >= 1, "tol %.2f mm rms %.2f", rep.height_tol_m * 1e3, rep.rms_m * 1e3);
            ck_assert_int_eq(v, SEAL_BAD);
            ck_assert_int_eq(rep.why, SEAL_WHY_EDGE);
        }
    }
    /* A clean flat ring: its noise is below the range model's, which stands. */
    for (int t = 0; t < N; t++)
        p[t][2] = 0.0f;
    ck_assert_int_eq(voxel_index_build(vi, (const float (*)[3])p, N, 0.01f), 0);
    seal_report rep;
    seal_params on = sp;
    on.noise_k = 2.5f;
    on.noise_tol_max_m = 0.006f;
    ck_assert_int_eq(seal_check(&on, vi, (const float (*)[3])p, NULL, origin, up, density, scratch, &rep), SEAL_OK);
    ck_assert_float_eq(rep.height_tol_m, 0.003f);
    voxel_index_destroy(vi);
    free(scratch);
}
END_TEST

START_TEST(test_pose_straight_down)
{
    /* The most common pick, where Equation 29 gives (0, 0, 0, 0) (E2). */
    const float up[3] = { 0, 0, 1 };
    double R[9], q[4];
    ck_assert_int_eq(pose_rotation_from_normal(up, R), 0);
    const double want[9] = { -1, 0, 0, 0, 1, 0, 0, 0, -1 };   /* Ry(pi): alpha = 0 */
    for (int i = 0; i < 9; i++)
        ck_assert_double_eq_tol(R[i], want[i], 1e-15);
    pose_quat_from_rotation(R, q);
    assert_unit_q1(q);
    ck_assert_double_eq_tol(q[0], 0.0, 1e-12);
    ck_assert_double_eq_tol(q[1], 0.0, 1e-12);
    ck_assert_double_eq_tol(q[2], 1.0, 1e-12);
    ck_assert_double_eq_tol(q[3], 0.0, 1e-12);
    double z[3] = { 0, 0, 1 }, out[3];
    pose_quat_rotate(q, z, out);
    ck_assert_double_eq_tol(out[2], -1.0, 1e-12);
    /* Signed zeros do not change it (atan2(-0, -0) would be -pi). */
    const float up2[3] = { -0.0f, -0.0f, 1.0f };
    double R2[9], q2[4];
    pose_rotation_from_normal(up2, R2);
    pose_quat_from_rotation(R2, q2);
    for (int a = 0; a < 4; a++)
        ck_assert_double_eq_tol(q2[a], q[a], 1e-12);
}
END_TEST

START_TEST(test_pose_tool_z_into_surface)
{
    /* E10 and a robust quaternion over the sphere of normals, including
     * the trace = -1 family and near-vertical ones. */
    uint64_t rng = 21;
    for (int k = 0; k < 2000; k++) {
        float n[3];
        if (k < 6) {
            const float fixed[6][3] = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 },
                                        { 0, 0, -1 }, { 1e-7f, 0, 1 } };
            memcpy(n, fixed[k], sizeof n);
        } else {
            for (int a = 0; a < 3; a++)
                n[a] = (float)synth_gauss(&rng);
        }
        double R[9], q[4];
        ck_assert_int_eq(pose_rotation_from_normal(n, R), 0);
        /* R is a rotation. */
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double d = R[i] * R[j] + R[3 + i] * R[3 + j] + R[6 + i] * R[6 + j];
                ck_assert_double_eq_tol(d, i == j ? 1.0 : 0.0, 1e-12);
            }
        pose_quat_from_rotation(R, q);
        assert_unit_q1(q);
        double ln = sqrt((double)n[0] * n[0] + (double)n[1] * n[1] + (double)n[2] * n[2]);
        double z[3] = { 0, 0, 1 }, x[3] = { 1, 0, 0 }, tz[3], tx[3];
        pose_quat_rotate(q, z, tz);
        pose_quat_rotate(q, x, tx);
        for (int a = 0; a < 3; a++) {
            ck_assert_double_eq_tol(tz[a], -n[a] / ln, 1e-9);
            ck_assert_double_eq_tol(tx[a], R[a * 3], 1e-9);
        }
        /* Third Euler angle zero: the tool y axis is horizontal. */
        ck_assert_double_eq_tol(R[7], 0.0, 1e-12);
    }
    const float zero[3] = { 0, 0, 0 }, nan3[3] = { NAN, 0, 1 };
    double R[9];
    ck_assert_int_eq(pose_rotation_from_normal(zero, R), -1);
    ck_assert_int_eq(pose_rotation_from_normal(nan3, R), -1);
}
END_TEST

START_TEST(test_approach_point)
{
    const float p[3] = { 1, 2, 3 }, n[3] = { 0, 0, 2 };
    float a[3];
    pose_approach_point(p, n, 0.05f, a);
    ck_assert_float_eq_tol(a[0], 1.0f, 1e-7f);
    ck_assert_float_eq_tol(a[1], 2.0f, 1e-7f);
    ck_assert_float_eq_tol(a[2], 3.05f, 1e-6f);
}
END_TEST

START_TEST(test_calibration_refused_unless_proper)
{
    char err[160];
    rigid3 T;
    rigid3_thesis_default(&T);
    ck_assert_int_eq(rigid3_check(&T, err, sizeof err), 0);
    /* SPEC.md's convention, matching docs/frames.md's example. */
    ck_assert_double_eq_tol(T.R[2], 0.74314483, 1e-8);
    ck_assert_double_eq_tol(T.R[8], -0.66913061, 1e-8);
    /* Equation 25 as printed: a reflection (E1). */
    rigid3 eq25 = { { 0, 0.6691, 0.7431, -1, 0, 0, 0, 0.7431, -0.6691 }, { 0.09, 0.0603, 1.0591 } };
    ck_assert_int_eq(rigid3_check(&eq25, err, sizeof err), -1);
    /* An exact reflection is refused for its determinant. */
    rigid3 refl = T;
    for (int i = 0; i < 3; i++)
        refl.R[i * 3] = -refl.R[i * 3];
    ck_assert_int_eq(rigid3_check(&refl, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "det"));
    /* The four-digit numbers SPEC.md prints are not orthonormal to 1e-6. */
    rigid3 four = { { 0, -0.6691, 0.7431, -1, 0, 0, 0, -0.7431, -0.6691 }, { 0.09, 0.0603, 1.0591 } };
    ck_assert_int_eq(rigid3_check(&four, err, sizeof err), -1);
    rigid3 nanT = T;
    nanT.t[1] = NAN;
    ck_assert_int_eq(rigid3_check(&nanT, err, sizeof err), -1);
    /* Applying T maps the camera origin to t and the optical axis to
     * 42 degrees below robot +X. */
    float o[2][3] = { { 0, 0, 0 }, { 0, 0, 1 } }, r[2][3];
    rigid3_apply(&T, (const float (*)[3])o, 2, r);
    ck_assert_float_eq_tol(r[0][2], 1.0591f, 1e-6f);
    ck_assert_float_eq_tol(r[1][2] - r[0][2], -(float)sin(42.0 * M_PI / 180.0), 1e-6f);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("grasp_geometry");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_index_matches_brute_force);
    tcase_add_test(tc, test_two_cloud_thesis_threshold);
    tcase_add_test(tc, test_object_filter_stays_on_the_object);
    tcase_add_test(tc, test_object_filter_keeps_grown_points_on_the_plane);
    tcase_add_test(tc, test_sor_removes_outliers_e4);
    tcase_add_test(tc, test_uniform_filter_spacing);
    tcase_add_test(tc, test_connected_filter_drops_table_and_neighbour);
    tcase_add_test(tc, test_connected_filter_table_not_top_face);
    tcase_add_test(tc, test_connected_filter_given_support_plane);
    tcase_add_test(tc, test_plane_normal_exact);
    tcase_add_test(tc, test_plane_normal_noise);
    tcase_add_test(tc, test_normals_vertical_face_e9);
    tcase_add_test(tc, test_seal_spread_sees_curvature);
    tcase_add_test(tc, test_seal_sparse_ring_not_verified);
    tcase_add_test(tc, test_seal_tolerance_follows_ring_noise);
    tcase_add_test(tc, test_pose_straight_down);
    tcase_add_test(tc, test_pose_tool_z_into_surface);
    tcase_add_test(tc, test_approach_point);
    tcase_add_test(tc, test_calibration_refused_unless_proper);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}
