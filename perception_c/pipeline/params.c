/* params.c — defaults, the key table and the INI readers (inih) for the
 * parameters file, camera.ini and calibration.ini.
 *
 * Every parameter is one row of `keys`: its section, name, type, place in
 * pnc_params and valid range. The reader, the command-line overrides and
 * params_write() all go through the table, so a key cannot exist in one and
 * not in the others.
 */
#include "perception_c/pipeline/params.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "perception_c/common/ini_file.h"
#include "perception_c/common/status.h"

void params_default(pnc_params *p)
{
    memset(p, 0, sizeof *p);
    p->preprocess.median_color = 5;
    p->preprocess.median_depth = 3;
    p->preprocess.depth_min_m = 0.1;
    p->preprocess.depth_max_m = 8.0;

    p->fh.neighbors = 24;
    p->fh.weights[0] = p->fh.weights[1] = p->fh.weights[2] = 0.3;
    p->fh.weights[3] = 0.7;
    p->fh.k = 0;
    p->fh.k_auto_factor = 10;
    p->fh.sigma = 0.8;
    p->fh.min_size = 30;
    p->fh.small = FH_SMALL_IGNORE;
    p->fh.scale = 1.0;
    p->fh.missing_depth_mm = 100;

    p->target.ray = TARGET_RAY_ARM_DEPTH;   /* docs/perception.md: 0.95 vs 0.885 (arm) target_correct_rate, select nearest */
    p->target.ray_radius_m = 0.05;
    p->target.select = TARGET_SELECT_ANGLE;   /* with arm_depth: 0.975 vs 0.95 (nearest) */
    p->target.select_cone_deg = 3;
    p->target.min_lambda_m = 0.0;
    p->target.body_radius_m = 0.09;
    p->target.hand_radius_m = 0.07;
    p->target.min_tracking = 1;
    p->target.support_fraction = 0.2;
    p->target.skeleton_frame = 0;
    p->target.body_segment_frac = 0.5;
    p->target.body_split_min_px = 30;
    p->target.tip_free_past_m = 0;
    p->target.tip_short_max_m = 0.10;
    p->target.tip_trim_max_m = 0.06;
    p->target.miss_cone_deg = 8;
    p->target.object_step_frac = 0.005;
    p->target.object_max_m = 0.3;
    p->target.object_crease_deg = 20;
    p->target.object_min_grow = 1.5;
    p->target.object_piece_scale = 1.6;   /* docs/perception.md: the tape roll 23 -> 46 % */
    p->target.arm.gather_radius_m = 0.12;
    p->target.arm.torso_radius_m = 0.16;
    p->target.arm.tube_radius_m = 0.06;
    p->target.arm.gap_m = 0.03;
    p->target.arm.taper_ratio = 1.5;
    p->target.arm.iterations = 4;
    p->target.arm.min_points = 150;
    p->target.arm.min_length_m = 0.15;
    p->target.arm.max_dev_deg = 20;
    p->target.arm.section_fit = 1;

    p->support.enable = 1;
    p->support.max_planes = 2;
    p->support.sample_step = 4;
    p->support.iterations = 300;
    p->support.dist_m = 0.006;
    p->support.min_frac = 0.08;
    p->support.up_max_deg = 20;
    p->support.uncalib_planes = 1;
    p->support.merge_step_frac = 0.01;
    p->support.merge_min_px = 30;
    p->support.seed = 1;

    grasp_params_default(&p->grasp);
    gesture_params_default(&p->gesture);

    p->run.retries = 2;
    p->run.forbid_radius_m = 0.02;
    p->run.place_clearance_m = 0.01;
    p->run.reconnect_s = 0.5;
    p->run.link_wait_s = 30.0;

    p->live.max_skew_ms = 50;
    p->live.wait_ms = 200;
    p->live.max_coord_m = 10;
    p->live.lift_radius_px = 3;
    p->live.jpeg_quality = 80;
    p->live.jpeg_max_width = 640;
    preview_params_default(&p->preview);
    view_params_default(&p->view);
}

enum key_type { K_INT, K_DOUBLE, K_DOUBLE4, K_ENUM, K_K };

typedef struct {
    const char *section, *name;
    enum key_type type;
    size_t offset;
    double min, max;
    const char *const *names;   /* K_ENUM: value i is names[i] */
} key_def;

static const char *const small_names[] = { "ignore", "merge", NULL };
static const char *const ray_names[] = { "elbow", "eye", "arm", "arm_depth", NULL };
static const char *const select_names[] = { "nearest", "angle", NULL };

#define PP(f) offsetof(pnc_params, preprocess.f)
#define FH(f) offsetof(pnc_params, fh.f)
#define TG(f) offsetof(pnc_params, target.f)
#define GC(f) offsetof(pnc_params, grasp.cloud.f)
#define GN(f) offsetof(pnc_params, grasp.normals.f)
#define GS(f) offsetof(pnc_params, grasp.suction.f)
#define GE(f) offsetof(pnc_params, gesture.f)
#define RU(f) offsetof(pnc_params, run.f)
#define LV(f) offsetof(pnc_params, live.f)
#define SU(f) offsetof(pnc_params, support.f)
#define PV(f) offsetof(pnc_params, preview.f)
#define VW(f) offsetof(pnc_params, view.f)
static const char *const cloud_filter_names[] = { "thesis", "connected", "object", NULL };
static const char *const grasp_centre_names[] = { "centroid", "bbox", NULL };

static const key_def keys[] = {
    { "preprocess", "median_color", K_INT, PP(median_color), 1, 5, NULL },
    { "preprocess", "median_depth", K_INT, PP(median_depth), 1, 5, NULL },
    { "preprocess", "depth_min_m", K_DOUBLE, PP(depth_min_m), 0, 100, NULL },
    { "preprocess", "depth_max_m", K_DOUBLE, PP(depth_max_m), 0, 100, NULL },

    { "fh", "neighbors", K_INT, FH(neighbors), 4, 24, NULL },
    { "fh", "weights", K_DOUBLE4, FH(weights), 0, 1000, NULL },
    { "fh", "k", K_K, FH(k), 0, 1e9, NULL },
    { "fh", "k_auto_factor", K_DOUBLE, FH(k_auto_factor), 0, 1e6, NULL },
    { "fh", "sigma", K_DOUBLE, FH(sigma), 0, 10, NULL },
    { "fh", "min_size", K_INT, FH(min_size), 0, 1000000, NULL },
    { "fh", "small", K_ENUM, FH(small), 0, 1, small_names },
    { "fh", "scale", K_DOUBLE, FH(scale), 0.5, 1, NULL },
    { "fh", "missing_depth_mm", K_DOUBLE, FH(missing_depth_mm), 0, 100000, NULL },

    { "target", "ray", K_ENUM, TG(ray), 0, 3, ray_names },
    { "target", "ray_radius_m", K_DOUBLE, TG(ray_radius_m), 0.001, 1, NULL },
    { "target", "select", K_ENUM, TG(select), 0, 1, select_names },
    { "target", "select_cone_deg", K_DOUBLE, TG(select_cone_deg), 0, 45, NULL },
    { "target", "min_lambda_m", K_DOUBLE, TG(min_lambda_m), 0, 10, NULL },
    { "target", "body_radius_m", K_DOUBLE, TG(body_radius_m), 0, 1, NULL },
    { "target", "hand_radius_m", K_DOUBLE, TG(hand_radius_m), 0, 1, NULL },
    { "target", "min_tracking", K_INT, TG(min_tracking), 1, 2, NULL },
    { "target", "support_fraction", K_DOUBLE, TG(support_fraction), 0.001, 1, NULL },
    { "target", "skeleton_frame", K_INT, TG(skeleton_frame), 0, 100000000, NULL },
    { "target", "body_segment_frac", K_DOUBLE, TG(body_segment_frac), 0, 1, NULL },
    { "target", "body_split_min_px", K_INT, TG(body_split_min_px), 0, 100000000, NULL },
    { "target", "tip_free_past_m", K_DOUBLE, TG(tip_free_past_m), -1, 1, NULL },
    { "target", "tip_short_max_m", K_DOUBLE, TG(tip_short_max_m), -1, 1, NULL },
    { "target", "tip_trim_max_m", K_DOUBLE, TG(tip_trim_max_m), 0, 0.15, NULL },
    { "target", "miss_cone_deg", K_DOUBLE, TG(miss_cone_deg), 0, 45, NULL },
    { "target", "object_step_frac", K_DOUBLE, TG(object_step_frac), 0, 1, NULL },
    { "target", "object_max_m", K_DOUBLE, TG(object_max_m), 0.01, 10, NULL },
    { "target", "object_crease_deg", K_DOUBLE, TG(object_crease_deg), 0, 90, NULL },
    { "target", "object_min_grow", K_DOUBLE, TG(object_min_grow), 1, 1000, NULL },
    { "target", "object_piece_scale", K_DOUBLE, TG(object_piece_scale), 0, 100, NULL },
    { "target", "arm_gather_radius_m", K_DOUBLE, TG(arm.gather_radius_m), 0.01, 1, NULL },
    { "target", "arm_torso_radius_m", K_DOUBLE, TG(arm.torso_radius_m), 0, 1, NULL },
    { "target", "arm_tube_radius_m", K_DOUBLE, TG(arm.tube_radius_m), 0.005, 1, NULL },
    { "target", "arm_gap_m", K_DOUBLE, TG(arm.gap_m), 0.005, 0.5, NULL },
    { "target", "arm_taper_ratio", K_DOUBLE, TG(arm.taper_ratio), 0, 10, NULL },
    { "target", "arm_iterations", K_INT, TG(arm.iterations), 0, 50, NULL },
    { "target", "arm_min_points", K_INT, TG(arm.min_points), 3, 1000000, NULL },
    { "target", "arm_min_length_m", K_DOUBLE, TG(arm.min_length_m), 0, 2, NULL },
    { "target", "arm_max_dev_deg", K_DOUBLE, TG(arm.max_dev_deg), 0, 90, NULL },
    { "target", "arm_section_fit", K_INT, TG(arm.section_fit), 0, 1, NULL },
    { "support", "enable", K_INT, SU(enable), 0, 1, NULL },
    { "support", "max_planes", K_INT, SU(max_planes), 1, 4, NULL },
    { "support", "sample_step", K_INT, SU(sample_step), 1, 64, NULL },
    { "support", "iterations", K_INT, SU(iterations), 1, 100000, NULL },
    { "support", "dist_m", K_DOUBLE, SU(dist_m), 0.0001, 0.5, NULL },
    { "support", "min_frac", K_DOUBLE, SU(min_frac), 0.001, 1, NULL },
    { "support", "up_max_deg", K_DOUBLE, SU(up_max_deg), 0, 90, NULL },
    { "support", "merge_step_frac", K_DOUBLE, SU(merge_step_frac), 0, 1, NULL },
    { "support", "merge_min_px", K_INT, SU(merge_min_px), 1, 100000000, NULL },
    { "support", "uncalib_planes", K_INT, SU(uncalib_planes), 0, 4, NULL },
    { "support", "seed", K_INT, SU(seed), 0, 2147483647, NULL },
    { "cloud", "filter", K_ENUM, GC(filter), 0, 2, cloud_filter_names },
    { "cloud", "two_cloud_sigma_k", K_DOUBLE, GC(two_cloud_sigma_k), -10, 10, NULL },
    { "cloud", "plane_dist_m", K_DOUBLE, GC(plane_dist_m), 0.0001, 0.999, NULL },
    { "cloud", "plane_iters", K_INT, GC(plane_iters), 1, 100000, NULL },
    { "cloud", "plane_min_frac", K_DOUBLE, GC(plane_min_frac), 0, 1, NULL },
    { "cloud", "plane_up_max_deg", K_DOUBLE, GC(plane_up_max_deg), 0, 90, NULL },
    { "cloud", "connect_m", K_DOUBLE, GC(connect_m), 0.0001, 0.999, NULL },
    { "cloud", "grow_sigma_k", K_DOUBLE, GC(grow_sigma_k), 0, 100, NULL },
    { "cloud", "min_points", K_INT, GC(min_points), 3, 1000000, NULL },
    { "cloud", "sor_k", K_INT, GC(sor_k), 1, 63, NULL },
    { "cloud", "sor_n_sigma", K_DOUBLE, GC(sor_n_sigma), 0.01, 100, NULL },
    { "cloud", "uniform_dmin_m", K_DOUBLE, GC(uniform_dmin_m), 0, 0.099, NULL },
    { "cloud", "index_cell_m", K_DOUBLE, GC(index_cell_m), 0.001, 0.2, NULL },
    { "normals", "k", K_INT, GN(k), 3, 32, NULL },
    { "normals", "smooth", K_INT, GN(smooth), 0, 1, NULL },
    { "grasp", "cup_radius_m", K_DOUBLE, GS(tool.cup_radius_m), 0.0011, 0.199, NULL },
    { "grasp", "nbhd_factor", K_DOUBLE, GS(score.nbhd_factor), 1, 5, NULL },
    { "grasp", "border_sigma_k", K_DOUBLE, GS(score.border_sigma_k), -10, 10, NULL },
    { "grasp", "k_best", K_INT, GS(select.k_best), 0, 1000000, NULL },
    { "grasp", "centre", K_ENUM, GS(select.centre), 0, 1, grasp_centre_names },
    { "grasp", "tilt_cost_m_per_rad", K_DOUBLE, GS(select.tilt_cost_m_per_rad), 0, 10, NULL },
    { "grasp", "centre_horizontal", K_INT, GS(select.centre_horizontal), 0, 1, NULL },
    { "grasp", "axis_from_plane", K_INT, GS(fit.axis_from_plane), 0, 1, NULL },
    { "grasp", "max_candidates", K_INT, GS(select.max_candidates), 1, 10000000, NULL },
    { "grasp", "min_score", K_DOUBLE, GS(score.min_score), 0, 1, NULL },
    { "grasp", "approach_m", K_DOUBLE, GS(pose.approach_m), 0.001, 0.3, NULL },
    { "grasp", "search_past_m", K_DOUBLE, GS(pose.search_past_m), 0, 0.2, NULL },
    { "grasp", "standoff_m", K_DOUBLE, GS(pose.standoff_m), 0.001, 0.3, NULL },
    { "grasp", "seal_check", K_INT, GS(seal.check), 0, 1, NULL },
    { "grasp", "seal_required", K_INT, GS(seal.required), 0, 1, NULL },
    { "grasp", "seal_rms_max_m", K_DOUBLE, GS(seal.rms_max_m), 0, 0.1, NULL },
    { "grasp", "seal_height_tol_m", K_DOUBLE, GS(seal.height_tol_m), 0, 0.1, NULL },
    { "grasp", "seal_noise_per_m2", K_DOUBLE, GS(seal.noise_per_m2), 0, 0.1, NULL },
    { "grasp", "seal_ring_inner", K_DOUBLE, GS(ring.inner), 0, 2.99, NULL },
    { "grasp", "seal_ring_outer", K_DOUBLE, GS(ring.outer), 0.01, 3, NULL },
    { "grasp", "seal_sectors", K_INT, GS(ring.sectors), 1, 64, NULL },
    { "grasp", "seal_sector_on_frac", K_DOUBLE, GS(ring.sector_on_frac), 0, 1, NULL },
    { "grasp", "seal_min_expected", K_DOUBLE, GS(ring.min_expected), 0, 1000, NULL },
    { "grasp", "seal_min_coverage", K_DOUBLE, GS(ring.min_coverage), 0, 1, NULL },
    { "grasp", "seal_ring_noise_k", K_DOUBLE, GS(ring.noise_k), 0, 100, NULL },
    { "grasp", "seal_ring_noise_tol_max_m", K_DOUBLE, GS(ring.noise_tol_max_m), 0, 0.1, NULL },
    { "grasp", "seal_spread_max_m", K_DOUBLE, GS(seal.spread_max_m), 0, 0.099, NULL },
    { "grasp", "seal_press_m", K_DOUBLE, GS(seal.press_m), 0, 0.05, NULL },
    { "grasp", "seal_fit_disc", K_INT, GS(fit.disc), 0, 1, NULL },
    { "grasp", "seal_rms_quadric", K_INT, GS(seal.rms_quadric), 0, 1, NULL },
    { "grasp", "seal_fit_iters", K_INT, GS(fit.iters), 0, 5, NULL },
    { "grasp", "seal_fit_outer", K_DOUBLE, GS(fit.outer), 0, 3, NULL },
    { "grasp", "seal_fit_outlier_k", K_DOUBLE, GS(fit.outlier_k), 0, 100, NULL },
    { "grasp", "seal_fit_refine_max_deg", K_DOUBLE, GS(fit.refine_max_deg), 0, 90, NULL },
    { "grasp", "seal_fit_tube_radius_max_m", K_DOUBLE, GS(fit.tube_radius_max_m), 0, 0.1, NULL },
    { "grasp", "seal_fit_tube_ratio_max", K_DOUBLE, GS(fit.tube_ratio_max), 0, 1, NULL },
    { "grasp", "seal_fit_tube_half_len_m", K_DOUBLE, GS(fit.tube_half_len_m), 0, 0.1, NULL },
    { "grasp", "seal_axis_agree_deg", K_DOUBLE, GS(seal.axis_agree_deg), 0, 90, NULL },
    { "grasp", "seal_prefer_m", K_DOUBLE, GS(select.prefer_m), 0, 0.1, NULL },
    { "grasp", "seal_prefer_max", K_INT, GS(select.prefer_max), 1, 100000, NULL },
    { "grasp", "seal_prefer_gain_m", K_DOUBLE, GS(select.prefer_gain_m), 0, 0.049, NULL },
    { "grasp", "seal_tube_window_m", K_DOUBLE, GS(select.tube_window_m), 0, 0.1, NULL },
    { "grasp", "seal_tube_along_m", K_DOUBLE, GS(select.tube_along_m), 0, 0.1, NULL },
    { "grasp", "seal_tube_gain_m", K_DOUBLE, GS(select.tube_gain_m), 0, 0.0099, NULL },
    { "grasp", "level_noise_ratio", K_DOUBLE, GS(select.level_noise_ratio), 0, 100, NULL },
    { "grasp", "level_band_m", K_DOUBLE, GS(select.level_band_m), 0.0001, 0.05, NULL },
    { "grasp", "seam_check", K_INT, GS(seam.check), 0, 1, NULL },
    { "grasp", "seam_rel_margin", K_DOUBLE, GS(seam.rel_margin), 0, 1, NULL },
    { "grasp", "seam_abs_margin", K_DOUBLE, GS(seam.abs_margin), 0, 255, NULL },
    { "grasp", "seam_max_width_px", K_INT, GS(seam.max_width_px), 1, 3, NULL },
    { "grasp", "seam_min_len_px", K_INT, GS(seam.min_len_px), 1, 1000, NULL },
    { "grasp", "seam_gap_px", K_INT, GS(seam.gap_px), 0, 3, NULL },
    { "grasp", "seam_band_m", K_DOUBLE, GS(seam.band_m), 0, 0.05, NULL },
    { "grasp", "angle_check", K_INT, GS(angle.check), 0, 1, NULL },
    { "grasp", "max_tilt_deg", K_DOUBLE, GS(angle.max_tilt_deg), 0, 180, NULL },
    { "grasp", "reach_check", K_INT, GS(reach.check), 0, 1, NULL },
    { "grasp", "workspace_min_x_m", K_DOUBLE, GS(reach.ws_min_m[0]), -10, 10, NULL },
    { "grasp", "workspace_min_y_m", K_DOUBLE, GS(reach.ws_min_m[1]), -10, 10, NULL },
    { "grasp", "workspace_min_z_m", K_DOUBLE, GS(reach.ws_min_m[2]), -10, 10, NULL },
    { "grasp", "workspace_max_x_m", K_DOUBLE, GS(reach.ws_max_m[0]), -10, 10, NULL },
    { "grasp", "workspace_max_y_m", K_DOUBLE, GS(reach.ws_max_m[1]), -10, 10, NULL },
    { "grasp", "workspace_max_z_m", K_DOUBLE, GS(reach.ws_max_m[2]), -10, 10, NULL },
    { "grasp", "reach_origin_x_m", K_DOUBLE, GS(reach.origin_m[0]), -10, 10, NULL },
    { "grasp", "reach_origin_y_m", K_DOUBLE, GS(reach.origin_m[1]), -10, 10, NULL },
    { "grasp", "reach_origin_z_m", K_DOUBLE, GS(reach.origin_m[2]), -10, 10, NULL },
    { "grasp", "reach_min_m", K_DOUBLE, GS(reach.min_m), 0, 10, NULL },
    { "grasp", "reach_max_m", K_DOUBLE, GS(reach.max_m), 0, 10, NULL },
    { "grasp", "collision_check", K_INT, GS(collision.check), 0, 1, NULL },
    { "grasp", "cup_length_m", K_DOUBLE, GS(tool.cup_length_m), 0.001, 1, NULL },
    { "grasp", "tool_radius_m", K_DOUBLE, GS(tool.tool_radius_m), 0, 1, NULL },
    { "grasp", "tool_length_m", K_DOUBLE, GS(tool.tool_length_m), 0, 2, NULL },
    { "grasp", "clearance_m", K_DOUBLE, GS(collision.clearance_m), 0, 0.1, NULL },
    { "grasp", "collision_margin_m", K_DOUBLE, GS(collision.margin_m), 0, 0.1, NULL },
    { "grasp", "collision_voxel_m", K_DOUBLE, GS(collision.voxel_m), 0.002, 0.1, NULL },
    { "grasp", "table_obstacle", K_INT, GS(collision.table_obstacle), 0, 1, NULL },

    { "gesture", "hold_s", K_DOUBLE, GE(hold_s), 0.05, 10, NULL },
    { "gesture", "steady_max_deg", K_DOUBLE, GE(steady_max_deg), 0.1, 90, NULL },
    { "gesture", "dropout_s", K_DOUBLE, GE(dropout_s), 0, 5, NULL },
    { "gesture", "min_frames", K_INT, GE(min_frames), 1, GESTURE_MAX_WINDOW, NULL },

    { "run", "retries", K_INT, RU(retries), 0, RUN_MAX_RETRIES, NULL },
    { "run", "forbid_radius_m", K_DOUBLE, RU(forbid_radius_m), 0.001, 0.5, NULL },
    { "run", "place_clearance_m", K_DOUBLE, RU(place_clearance_m), 0, 0.2, NULL },
    { "run", "reconnect_s", K_DOUBLE, RU(reconnect_s), 0.01, 60, NULL },
    { "run", "link_wait_s", K_DOUBLE, RU(link_wait_s), 0, 3600, NULL },

    { "live", "max_skew_ms", K_DOUBLE, LV(max_skew_ms), 0, 1000, NULL },
    { "live", "wait_ms", K_DOUBLE, LV(wait_ms), 0, 5000, NULL },
    { "live", "max_coord_m", K_DOUBLE, LV(max_coord_m), 0.1, 100, NULL },
    { "live", "lift_radius_px", K_INT, LV(lift_radius_px), 0, 7, NULL },
    { "live", "jpeg_quality", K_INT, LV(jpeg_quality), 20, 100, NULL },
    { "live", "jpeg_max_width", K_INT, LV(jpeg_max_width), 64, 2048, NULL },
    { "preview", "step_frac", K_DOUBLE, PV(step_frac), 0.0001, 1, NULL },
    { "preview", "colour_max", K_INT, PV(colour_max), 0, 765, NULL },
    { "preview", "colour_region", K_INT, PV(colour_region), 0, 765, NULL },
    { "preview", "min_px", K_INT, PV(min_px), 1, 1000000, NULL },
    { "preview", "support_every", K_INT, PV(support_every), 1, 100000, NULL },

    { "view", "every", K_INT, VW(every), 1, 100000, NULL },
    { "view", "keep", K_INT, VW(keep), 1, 100000, NULL },
    { "view", "outline_px", K_INT, VW(outline_px), 0, 10, NULL },
};

#define N_KEYS (sizeof keys / sizeof keys[0])

static int set_key(pnc_params *p, const key_def *k, const char *value, char *err, size_t err_len)
{
    char *base = (char *)p + k->offset;
    double v;
    switch (k->type) {
    case K_INT:
        if (ini_parse_double(value, &v) || v != floor(v) || v < k->min || v > k->max) {
            snprintf(err, err_len, "[%s] %s: '%s' is not an integer in [%g, %g]",
                     k->section, k->name, value, k->min, k->max);
            return PNC_E_CONFIG;
        }
        *(int *)base = (int)v;
        if (strcmp(k->name, "neighbors") == 0 && v != 4 && v != 8 && v != 24) {
            snprintf(err, err_len, "[fh] neighbors: '%s' is not 4, 8 or 24", value);
            return PNC_E_CONFIG;
        }
        if (strncmp(k->name, "median_", 7) == 0 && ((int)v % 2) == 0) {
            snprintf(err, err_len, "[%s] %s: '%s' is not odd", k->section, k->name, value);
            return PNC_E_CONFIG;
        }
        return PNC_OK;
    case K_DOUBLE:
        if (ini_parse_double(value, &v) || v < k->min || v > k->max) {
            snprintf(err, err_len, "[%s] %s: '%s' is not a number in [%g, %g]",
                     k->section, k->name, value, k->min, k->max);
            return PNC_E_CONFIG;
        }
        if (strcmp(k->name, "scale") == 0 && v != 1.0 && v != 0.5) {
            snprintf(err, err_len, "[fh] scale: '%s' is not 1 or 0.5", value);
            return PNC_E_CONFIG;
        }
        *(double *)base = v;
        return PNC_OK;
    case K_K:
        if (strcasecmp(value, "auto") == 0) { *(double *)base = 0; return PNC_OK; }
        if (ini_parse_double(value, &v) || v <= 0 || v > k->max) {
            snprintf(err, err_len, "[fh] k: '%s' is not 'auto' or a number > 0", value);
            return PNC_E_CONFIG;
        }
        *(double *)base = v;
        return PNC_OK;
    case K_DOUBLE4: {
        double w[4];
        if (ini_parse_doubles(value, w, 4)) {
            snprintf(err, err_len, "[%s] %s: '%s' is not four numbers", k->section, k->name, value);
            return PNC_E_CONFIG;
        }
        for (int i = 0; i < 4; i++)
            if (w[i] < k->min || w[i] > k->max) {
                snprintf(err, err_len, "[%s] %s: %g is outside [%g, %g]",
                         k->section, k->name, w[i], k->min, k->max);
                return PNC_E_CONFIG;
            }
        memcpy(base, w, sizeof w);
        return PNC_OK;
    }
    case K_ENUM:
        for (int i = 0; k->names[i]; i++)
            if (strcasecmp(value, k->names[i]) == 0) { *(int *)base = i; return PNC_OK; }
        snprintf(err, err_len, "[%s] %s: '%s' is not one of", k->section, k->name, value);
        for (int i = 0; k->names[i]; i++) {
            size_t l = strlen(err);
            snprintf(err + l, err_len > l ? err_len - l : 0, " %s", k->names[i]);
        }
        return PNC_E_CONFIG;
    }
    return PNC_E_INTERNAL;
}

int params_set(pnc_params *p, const char *section, const char *key, const char *value,
               char *err, size_t err_len)
{
    for (size_t i = 0; i < N_KEYS; i++)
        if (strcmp(keys[i].section, section) == 0 && strcmp(keys[i].name, key) == 0)
            return set_key(p, &keys[i], value, err, err_len);
    snprintf(err, err_len, "[%s] %s: unknown key", section, key);
    return PNC_E_CONFIG;
}

void params_write(FILE *out, const pnc_params *p)
{
    const char *section = "";
    for (size_t i = 0; i < N_KEYS; i++) {
        const key_def *k = &keys[i];
        const char *base = (const char *)p + k->offset;
        if (strcmp(section, k->section) != 0) {
            fprintf(out, "%s[%s]\n", i ? "\n" : "", k->section);
            section = k->section;
        }
        fprintf(out, "%s = ", k->name);
        switch (k->type) {
        case K_INT: fprintf(out, "%d\n", *(const int *)base); break;
        case K_DOUBLE: fprintf(out, "%.17g\n", *(const double *)base); break;
        case K_K:
            if (*(const double *)base <= 0) fprintf(out, "auto\n");
            else fprintf(out, "%.17g\n", *(const double *)base);
            break;
        case K_DOUBLE4: {
            const double *w = (const double *)base;
            fprintf(out, "%.17g, %.17g, %.17g, %.17g\n", w[0], w[1], w[2], w[3]);
            break;
        }
        case K_ENUM: fprintf(out, "%s\n", k->names[*(const int *)base]); break;
        }
    }
}

static int params_handler(void *user, const char *section, const char *name, const char *value)
{
    ini_file *c = user;
    char msg[256];
    if (c->status) return 1;
    if (params_set(c->target, section, name, value, msg, sizeof msg)) {
        return ini_file_error(c, msg);
    }
    return 1;
}

int params_load(pnc_params *p, const char *path, char *err, size_t err_len)
{
    ini_file c = { .path = path, .err = err, .err_len = err_len, .target = p };
    return ini_file_run(&c, params_handler);
}

