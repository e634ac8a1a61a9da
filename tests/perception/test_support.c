/* test_support.c — the support-plane stage (support.h): a synthetic tilted
 * table with boxes on it, seen by the thesis camera; a frame without a
 * plane; the calibration's up direction; the pipeline's use of the mask. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "perception_c/input/frame.h"
#include "perception_c/pipeline/params.h"
#include "perception_c/pipeline/pipeline.h"
#include "perception_c/common/status.h"
#include "perception_c/segment/support.h"
#include "perception_c/target/target.h"

enum { W = 256, H = 212 };

/* Boxes on the table, robot frame, metres: x0 x1 y0 y1 height. */
static const double boxes[2][5] = {
    { 0.60, 0.70, -0.10, 0.00, 0.06 },
    { 0.75, 0.82, 0.05, 0.15, 0.04 },
};

/* 1 if the camera ray through (u, v) meets a box before the table; *z_mm
 * is the depth (camera z) of the first surface: box, table (robot z = 0)
 * or nothing (0). Ray-marched in 1 mm steps, exact enough for labels. */
static int trace(const frame *f, int u, int v, float *z_mm)
{
    double d_cam[3] = { (u - f->cam.cx) / f->cam.fx, (v - f->cam.cy) / f->cam.fy, 1 }, d[3];
    calib_dir_cam_to_robot(&f->T_robot_cam, d_cam, d);
    const double *o = f->T_robot_cam.t;
    *z_mm = 0;
    if (!(d[2] < 0)) return 0;
    double s_table = -o[2] / d[2];   /* per unit of camera z */
    for (double s = 0.3; s < s_table; s += 0.001) {
        double p[3] = { o[0] + s * d[0], o[1] + s * d[1], o[2] + s * d[2] };
        for (int b = 0; b < 2; b++)
            if (p[0] >= boxes[b][0] && p[0] <= boxes[b][1] && p[1] >= boxes[b][2] &&
                p[1] <= boxes[b][3] && p[2] <= boxes[b][4]) {
                *z_mm = (float)(s * 1000.0);
                return 1;
            }
    }
    if (s_table < 4.0) *z_mm = (float)(s_table * 1000.0);
    return 0;
}

/* The thesis camera (42 degrees down) over a table at robot z = 0 with two
 * boxes; box pixels get 1 in is_box. */
static frame *table_frame(uint8_t *is_box)
{
    frame *f = frame_create();
    ck_assert_int_eq(frame_resize(f, W, H), 0);
    f->cam.fx = f->cam.fy = 365.456 * W / 512.0;
    f->cam.cx = W / 2.0;
    f->cam.cy = H / 2.0;
    f->cam.depth_unit_m = 0.001;
    calib_default(&f->T_robot_cam);
    f->has_calib_file = 1;
    for (int v = 0; v < H; v++)
        for (int u = 0; u < W; u++) {
            size_t i = (size_t)v * W + u;
            is_box[i] = (uint8_t)trace(f, u, v, &f->depth_mm[i]);
            uint8_t c = is_box[i] ? 200 : 120;
            f->rgb[3 * i] = c;
            f->rgb[3 * i + 1] = is_box[i] ? 40 : 120;
            f->rgb[3 * i + 2] = 60;
        }
    return f;
}

START_TEST(tilted_table_inliers_exact_boxes_untouched)
{
    uint8_t *is_box = calloc(W * H, 1), *mask = malloc(W * H);
    frame *f = table_frame(is_box);
    pnc_params P;
    params_default(&P);
    P.support.sample_step = 2;
    P.support.dist_m = 0.003;
    support_detector *s = support_create(W, H);
    support_result r;
    ck_assert_int_eq(support_detect(s, f, &P.support, mask, &r), 0);
    ck_assert_int_eq(r.n_planes, 1);   /* the boxes' tops are too small for a plane */
    /* The plane is robot z = 0: normal = robot +Z in the camera frame (R's
     * third row), turned toward the camera; d = the camera's height. */
    const double *R = f->T_robot_cam.R;
    ck_assert_double_eq_tol(r.planes[0].n_cam[0], R[6], 1e-4);
    ck_assert_double_eq_tol(r.planes[0].n_cam[1], R[7], 1e-4);
    ck_assert_double_eq_tol(r.planes[0].n_cam[2], R[8], 1e-4);
    ck_assert_double_eq_tol(r.planes[0].d_m, f->T_robot_cam.t[2], 1e-4);
    long table = 0, box_px = 0, wrong = 0, box_marked = 0;
    for (int i = 0; i < W * H; i++) {
        if (f->depth_mm[i] <= 0) {
            ck_assert_int_eq(mask[i], 0);
            continue;
        }
        if (is_box[i]) {
            box_px++;
            double q[3];
            frame_backproject(f, i % W, i / W, f->depth_mm[i], q);
            /* A box pixel lies on the table plane only on the box's bottom
             * edge (within dist_m of z = 0). */
            if (mask[i] && fabs(support_plane_dist(&r.planes[0], q)) > P.support.dist_m) wrong++;
            box_marked += mask[i];
        } else {
            table++;
            if (!mask[i]) wrong++;
        }
    }
    ck_assert_int_gt(box_px, 150);
    ck_assert_int_eq(wrong, 0);
    ck_assert_int_eq(r.n_support_px, table + box_marked);
    ck_assert_int_lt(box_marked, box_px / 10);
    /* Deterministic: the same frame gives the same plane. */
    support_result r2;
    uint8_t *mask2 = malloc(W * H);
    support_detect(s, f, &P.support, mask2, &r2);
    ck_assert_mem_eq(mask, mask2, W * H);
    ck_assert(r2.planes[0].d_m == r.planes[0].d_m);
    free(mask2);
    support_destroy(s);
    frame_destroy(f);
    free(is_box);
    free(mask);
}
END_TEST

START_TEST(no_plane_in_a_sphere_frame)
{
    /* Every pixel sees a sphere of radius 1 m around the camera: no plane
     * holds min_frac of the samples. */
    frame *f = frame_create();
    ck_assert_int_eq(frame_resize(f, W, H), 0);
    f->cam.fx = f->cam.fy = 100;
    f->cam.cx = W / 2.0;
    f->cam.cy = H / 2.0;
    calib_default(&f->T_robot_cam);
    f->has_calib_file = 0;
    memset(f->rgb, 128, (size_t)W * H * 3);
    for (int v = 0; v < H; v++)
        for (int u = 0; u < W; u++) {
            double x = (u - f->cam.cx) / f->cam.fx, y = (v - f->cam.cy) / f->cam.fy;
            f->depth_mm[v * W + u] = (float)(1000.0 / sqrt(1 + x * x + y * y));
        }
    pnc_params P;
    params_default(&P);
    P.support.min_frac = 0.3;
    uint8_t *mask = malloc(W * H);
    support_detector *s = support_create(W, H);
    support_result r;
    ck_assert_int_eq(support_detect(s, f, &P.support, mask, &r), 0);
    ck_assert_int_eq(r.n_planes, 0);
    ck_assert_int_eq(r.n_support_px, 0);
    for (int i = 0; i < W * H; i++) ck_assert_int_eq(mask[i], 0);
    /* No depth at all: no plane, no crash. */
    memset(f->depth_mm, 0, (size_t)W * H * sizeof *f->depth_mm);
    ck_assert_int_eq(support_detect(s, f, &P.support, mask, &r), 0);
    ck_assert_int_eq(r.n_planes, 0);
    ck_assert_int_eq(r.n_valid_px, 0);
    /* A frame of another size is refused. */
    support_detector *s2 = support_create(W + 1, H);
    ck_assert_int_eq(support_detect(s2, f, &P.support, mask, &r), PNC_E_USAGE);
    support_destroy(s2);
    support_destroy(s);
    frame_destroy(f);
    free(mask);
}
END_TEST

START_TEST(calibrated_up_rejects_a_wall_disabled_finds_nothing)
{
    /* A fronto-parallel wall at 1.5 m: a perfect plane, but its normal is
     * camera -z, 48 degrees from robot +Z under the thesis calibration. */
    frame *f = frame_create();
    ck_assert_int_eq(frame_resize(f, W, H), 0);
    f->cam.fx = f->cam.fy = 100;
    f->cam.cx = W / 2.0;
    f->cam.cy = H / 2.0;
    calib_default(&f->T_robot_cam);
    memset(f->rgb, 128, (size_t)W * H * 3);
    for (int i = 0; i < W * H; i++) f->depth_mm[i] = 1500;
    pnc_params P;
    params_default(&P);
    uint8_t *mask = malloc(W * H);
    support_detector *s = support_create(W, H);
    support_result r;
    f->has_calib_file = 1;
    ck_assert_int_eq(support_detect(s, f, &P.support, mask, &r), 0);
    ck_assert_int_eq(r.n_planes, 0);
    f->has_calib_file = 0;   /* no calibration: any orientation ... */
    ck_assert_int_eq(support_detect(s, f, &P.support, mask, &r), 0);
    ck_assert_int_eq(r.n_planes, 1);
    ck_assert_int_eq(r.n_support_px, W * H);
    ck_assert_double_eq_tol(r.planes[0].n_cam[2], -1, 1e-9);
    ck_assert_double_eq_tol(r.planes[0].d_m, 1.5, 1e-6);
    P.support.uncalib_planes = 0;   /* ... unless none is allowed */
    ck_assert_int_eq(support_detect(s, f, &P.support, mask, &r), 0);
    ck_assert_int_eq(r.n_planes, 0);
    P.support.uncalib_planes = 1;
    P.support.enable = 0;
    ck_assert_int_eq(support_detect(s, f, &P.support, mask, &r), 0);
    ck_assert_int_eq(r.n_planes, 0);
    ck_assert_int_eq(r.n_support_px, 0);
    support_destroy(s);
    frame_destroy(f);
    free(mask);
}
END_TEST

START_TEST(pipeline_keeps_the_table_out_of_the_boxes)
{
    uint8_t *is_box = calloc(W * H, 1);
    frame *f = table_frame(is_box);
    pnc_params P;
    params_default(&P);
    P.preprocess.median_color = 1;
    P.preprocess.median_depth = 1;
    P.fh.sigma = 0;
    P.fh.min_size = 5;
    char err[256];
    pipeline *pl = pipeline_create(&P);
    ck_assert_int_eq(pipeline_segment(pl, f, err, sizeof err), 0);
    const int32_t *lab = pipeline_labels(pl);
    const uint8_t *sup = pipeline_support(pl);
    ck_assert_int_eq(pipeline_support_planes(pl)->n_planes, 1);
    /* No segment holds both a support pixel and a box pixel off the table. */
    uint8_t *has_sup = calloc(W * H + 1, 1), *has_box = calloc(W * H + 1, 1);
    long box_off = 0;
    for (int i = 0; i < W * H; i++) {
        if (lab[i] <= 0) continue;
        if (sup[i]) has_sup[lab[i]] = 1;
        else if (is_box[i]) {
            has_box[lab[i]] = 1;
            box_off++;
        }
    }
    ck_assert_int_gt(box_off, 300);
    for (int l = 1; l <= W * H; l++)
        ck_assert_msg(!(has_sup[l] && has_box[l]), "segment %d holds table and box pixels", l);
    free(has_sup);
    free(has_box);
    /* A click on the table is background; a click on a box gives the box. */
    int uv[2] = { 2, H - 3 };
    target_result t;
    ck_assert_int_eq(f->depth_mm[uv[1] * W + uv[0]] > 0, 1);
    ck_assert_int_eq(pipeline_target(pl, uv, &t, err, sizeof err), PNC_E_BACKGROUND);
    int bu = -1, bv = -1;
    for (int i = 0; i < W * H && bu < 0; i++)
        if (is_box[i] && !sup[i] && lab[i] > 0) {
            bu = i % W;
            bv = i / W;
        }
    ck_assert_int_ge(bu, 0);
    uv[0] = bu;
    uv[1] = bv;
    ck_assert_int_eq(pipeline_target(pl, uv, &t, err, sizeof err), 0);
    for (size_t k = 0; k < t.n_raw; k++) ck_assert(is_box[t.p_raw[k].v * W + t.p_raw[k].u]);
    /* Thesis mode (support_fraction 1): no plane. */
    P.target.support_fraction = 1.0;
    pipeline *pt = pipeline_create(&P);
    ck_assert_int_eq(pipeline_segment(pt, f, err, sizeof err), 0);
    ck_assert_int_eq(pipeline_support_planes(pt)->n_planes, 0);
    pipeline_destroy(pt);
    pipeline_destroy(pl);
    frame_destroy(f);
    free(is_box);
}
END_TEST

/* A left arm in the robot frame, straight from the shoulder through the
 * hand tip toward aim_robot; the other joints are not tracked (no body
 * capsules). */
static void point_arm(frame *f, const double tip_robot[3], const double aim_robot[3])
{
    double d[3] = { aim_robot[0] - tip_robot[0], aim_robot[1] - tip_robot[1], aim_robot[2] - tip_robot[2] };
    double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int k = 0; k < 3; k++) d[k] /= l;
    memset(&f->skel, 0, sizeof f->skel);
    f->has_skeleton = 1;
    f->skel.n_bodies = 1;
    skel_body *b = &f->skel.bodies[0];
    b->tracking = SKEL_TRACKED;
    static const struct { int j; double back_m; } arm[] = {
        { SKEL_SHOULDER_LEFT, 0.60 }, { SKEL_ELBOW_LEFT, 0.35 }, { SKEL_WRIST_LEFT, 0.10 },
        { SKEL_HAND_LEFT, 0.05 }, { SKEL_HAND_TIP_LEFT, 0 },
    };
    for (size_t a = 0; a < sizeof arm / sizeof arm[0]; a++) {
        double pr[3], pc[3];
        for (int k = 0; k < 3; k++) pr[k] = tip_robot[k] - arm[a].back_m * d[k];
        calib_robot_to_cam(&f->T_robot_cam, pr, pc);
        skel_joint *j = &b->joints[arm[a].j];
        memcpy(j->cam, pc, sizeof pc);
        j->tracking = SKEL_TRACKED;
    }
}

START_TEST(place_ray_on_the_table_returns_the_hit_point)
{
    uint8_t *is_box = calloc(W * H, 1);
    frame *f = table_frame(is_box);
    const double tip[3] = { 0.45, 0.35, 0.30 }, aim[3] = { 0.68, 0.25, 0.0 };
    point_arm(f, tip, aim);
    pnc_params P;
    params_default(&P);
    char err[256];
    pipeline *pl = pipeline_create(&P);
    ck_assert_int_eq(pipeline_segment(pl, f, err, sizeof err), 0);
    target_result r;
    for (int kind = 0; kind <= TARGET_RAY_ARM_FIT; kind += TARGET_RAY_ARM_FIT) {
        P.target.ray = kind;   /* the joints are collinear: both rays agree */
        pipeline_destroy(pl);
        pl = pipeline_create(&P);
        ck_assert_int_eq(pipeline_segment(pl, f, err, sizeof err), 0);
        ck_assert_int_eq(pipeline_target(pl, NULL, &r, err, sizeof err), PNC_E_BACKGROUND);
        ck_assert_int_eq(r.ray_kind, kind);
        ck_assert_int_eq(r.segment, 0);
        /* The hit is on the table (robot z = 0, within the plane's
         * tolerance) within the 5 cm cylinder around the aimed spot. */
        ck_assert_double_eq_tol(r.hit_robot[2], 0, P.support.dist_m);
        double e[3] = { r.hit_robot[0] - aim[0], r.hit_robot[1] - aim[1], 0 };
        ck_assert_double_lt(sqrt(e[0] * e[0] + e[1] * e[1]), 0.08);
        ck_assert_int_eq(is_box[r.hit_v * W + r.hit_u], 0);
    }
    pipeline_destroy(pl);
    frame_destroy(f);
    free(is_box);
}
END_TEST

START_TEST(pointing_at_a_box_gives_the_whole_box)
{
    uint8_t *is_box = calloc(W * H, 1);
    frame *f = table_frame(is_box);
    const double tip[3] = { 0.45, -0.05, 0.35 }, aim[3] = { 0.65, -0.05, 0.06 };
    point_arm(f, tip, aim);
    pnc_params P;
    params_default(&P);
    P.target.ray = TARGET_RAY_ARM_FIT;
    char err[256];
    pipeline *pl = pipeline_create(&P);
    ck_assert_int_eq(pipeline_segment(pl, f, err, sizeof err), 0);
    target_result r;
    int rc = pipeline_target(pl, NULL, &r, err, sizeof err);
    ck_assert_msg(rc == 0, "%d: %s", rc, err);
    ck_assert_int_eq(r.ray_kind, TARGET_RAY_ARM_FIT);
    /* The fitted line of collinear joints is the arm's own line. */
    double tc[3], dr[3] = { aim[0] - tip[0], aim[1] - tip[1], aim[2] - tip[2] }, dc[3];
    calib_robot_to_cam(&f->T_robot_cam, tip, tc);
    calib_dir_robot_to_cam(&f->T_robot_cam, dr, dc);
    double l = sqrt(dc[0] * dc[0] + dc[1] * dc[1] + dc[2] * dc[2]);
    for (int k = 0; k < 3; k++) {
        ck_assert_double_eq_tol(r.ray_origin_cam[k], tc[k], 1e-9);
        ck_assert_double_eq_tol(r.ray_dir_cam[k], dc[k] / l, 1e-9);
    }
    /* P_raw: only pixels of box 1, and all of its pixels off the table. */
    ck_assert_int_eq(is_box[r.hit_v * W + r.hit_u], 1);
    const uint8_t *sup = pipeline_support(pl);
    long box1 = 0;
    for (int i = 0; i < W * H; i++) {
        if (!is_box[i] || sup[i] || f->depth_mm[i] <= 0) continue;
        double q[3], pr[3];
        frame_backproject(f, i % W, i / W, f->depth_mm[i], q);
        calib_cam_to_robot(&f->T_robot_cam, q, pr);
        box1 += pr[0] < 0.72;   /* box 1 spans x 0.60-0.70, box 2 0.75-0.82 */
    }
    for (size_t k = 0; k < r.n_raw; k++) ck_assert(is_box[r.p_raw[k].v * W + r.p_raw[k].u]);
    ck_assert_int_eq((long)r.n_raw, box1);
    /* The plane under the box for the grasp's filter: the table, robot
     * z = 0 — its normal robot +Z in the camera frame (row 2 of R), its
     * offset the camera's height t_z (to the fit's noise-free precision). */
    ck_assert_int_eq(r.has_support, 1);
    const double *R = f->T_robot_cam.R;
    for (int a = 0; a < 3; a++) ck_assert_double_eq_tol(r.support_cam[a], R[6 + a], 1e-4);
    ck_assert_double_eq_tol(r.support_cam[3], f->T_robot_cam.t[2], 1e-4);
    pipeline_destroy(pl);
    frame_destroy(f);
    free(is_box);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("support");
    TCase *tc = tcase_create("support");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, tilted_table_inliers_exact_boxes_untouched);
    tcase_add_test(tc, no_plane_in_a_sphere_frame);
    tcase_add_test(tc, calibrated_up_rejects_a_wall_disabled_finds_nothing);
    tcase_add_test(tc, pipeline_keeps_the_table_out_of_the_boxes);
    tcase_add_test(tc, place_ray_on_the_table_returns_the_hit_point);
    tcase_add_test(tc, pointing_at_a_box_gives_the_whole_box);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
