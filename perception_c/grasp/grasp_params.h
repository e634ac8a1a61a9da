/* grasp_params.h — the parameters of the grasp stages (SPEC.md steps
 * 4-9) and their defaults: the one home of every number the cloud
 * filters, normals, suction grasp, checks and pose use.
 *
 * pnc_params (params.h) embeds a grasp_params and reads it from the INI
 * sections [cloud], [normals] and [grasp] (docs/parameters.md lists the
 * keys); pnc-eval and the tests use the same defaults from here. The
 * defaults are inline so that the parameter reader needs no grasp code.
 *
 * grasp_params_default(): our pipeline. grasp_params_thesis(): the
 * thesis as written (two-cloud filter of Figure 33, K = 25 smoothest
 * points, centroid, mean normal, no seal/seam/angle/reach/collision checks),
 * with the errata that keep it from crashing or inverting its own text
 * (E1, E2, E3, E4, E6, E8, E9, E10).
 */
#ifndef PNC_GRASP_PARAMS_H
#define PNC_GRASP_PARAMS_H

#include <string.h>

/* object: the connected filter seeded with the target's object and grown
 * only over it and the segment's box (target.h; without an object,
 * connected). */
typedef enum { GRASP_FILTER_THESIS = 0, GRASP_FILTER_CONNECTED = 1, GRASP_FILTER_OBJECT = 2 } grasp_filter_kind;
typedef enum { GRASP_CENTRE_CENTROID = 0, GRASP_CENTRE_BBOX = 1 } grasp_centre_kind;

typedef struct {
    int   filter;              /* grasp_filter_kind */
    double two_cloud_sigma_k;   /* thesis: alpha = mu - k sigma, k = 0.5 */
    double plane_dist_m;        /* connected: on the supporting plane within this */
    int   plane_iters;         /* connected: RANSAC hypotheses */
    double plane_up_max_deg;    /* connected: the table's normal within this of robot +Z */
    double plane_min_frac;      /* connected: the plane holds this share of the non-segment points */
    double connect_m;           /* connected: growth step */
    double grow_sigma_k;        /* connected: growth limit mu + k sigma from raw's centroid, 0 none */
    int   min_points;          /* fewer after the filter: fall back to P_raw */
    int   sor_k;               /* SOR neighbours */
    double sor_n_sigma;         /* SOR: keep mean distance <= mu + n sigma */
    double uniform_dmin_m;      /* uniformity filter d_min, 0 off */
    double index_cell_m;        /* cell of the neighbour index */
} grasp_cloud_params;

typedef struct {
    int k;                     /* neighbours per normal */
    int smooth;                /* Equation 9 smoothing */
} grasp_normal_params;

/* The suction tool: the cup at the flange's end and the body behind it. */
typedef struct {
    double cup_radius_m;        /* R_g */
    double cup_length_m;
    double tool_radius_m;
    double tool_length_m;
} grasp_tool_params;

/* The T2 flatness score of every point. */
typedef struct {
    double nbhd_factor;         /* R = factor * R_g (1.5) */
    double border_sigma_k;      /* border: count < mu - k sigma of the counts (E8: 0.5) */
    double min_score;           /* T2 below this is never a candidate */
} grasp_score_params;

/* The order in which candidates are tried. */
typedef struct {
    int   k_best;              /* the K smoothest points (thesis 25); 0: all scoring >= min_score */
    int   centre;              /* grasp_centre_kind */
    double tilt_cost_m_per_rad; /* candidate order: distance to the centre + this x tilt from +Z */
    int   centre_horizontal;   /* candidate order by the distance in the robot's x-y plane
                                  (the top of a dome, over the centre of mass), not in 3-D */
    int   max_candidates;      /* tried at most */
    double prefer_m;            /* after the first verified spot, the verified spots within
                                   this much more distance to the centre compete on their
                                   predicted spread and gap; 0: the first */
    int   prefer_max;          /* candidates looked at for that, at most */
    double prefer_gain_m;       /* a farther spot wins only when it predicts this much less */
    double tube_window_m;       /* on a tube, the spots within this of the chosen one ... */
    double tube_along_m;        /* ... and this along the tube compete on the tube's rise
                                   along it (round the tube, not along it); 0: off */
    double tube_gain_m;         /* a spot wins only with this much less rise */
    double level_noise_ratio;   /* a cloud this many times noisier than the range model
                                   (seal.noise_per_m2) has no trustworthy local normal: the
                                   level top (below) is tried first; 0: off */
    double level_band_m;        /* the level top: the points within this below the cloud's
                                   top (its 95th height percentile above the support plane),
                                   the cup at the point nearest their centroid, its axis the
                                   plane's normal */
} grasp_select_params;

/* The pose sent: where the approach starts and how far the search runs. */
typedef struct {
    double approach_m;          /* approach point this far out along the normal */
    double search_past_m;       /* the robot's search runs this far past the contact point */
    double standoff_m;          /* the PICK sent starts its search this far out from the contact
                                   point: the depth uncertainty there (pick_command.c) */
} grasp_pose_params;

/* Whether the cup's lip seals: the tolerances of the verdict. */
typedef struct {
    int   check;
    int   required;            /* 1: refuse when no spot passes; 0: try the best failing one */
    double rms_max_m;           /* unevenness the cup's lip absorbs (rms over the ring) */
    double height_tol_m;
    double noise_per_m2;        /* depth noise sigma = this x z^2 (z: distance to the camera);
                                   rms allowed = sqrt(rms_max_m^2 + sigma^2),
                                   height tolerance = max(height_tol_m, 2 sigma) */
    double spread_max_m;        /* lip height spread at R_g from a quadric fit of the ring
                                   (curvature the lip must follow), and the largest gap
                                   under the pressed lip; 0 off */
    double press_m;             /* the lip's press past its first touch (the gap test) */
    double axis_agree_deg;      /* fitted axis farther than this from the mean normal:
                                   cannot judge (0 off) */
    int   rms_quadric;         /* the roughness test measures the ring about the
                                  fitted quadric, not its plane */
} grasp_seal_params;

/* The ring of cloud points under the lip, in sectors. */
typedef struct {
    double inner;               /* x R_g */
    double outer;
    int   sectors;
    double sector_on_frac;      /* a sector's points on the plane, at least this share */
    double min_expected;        /* an empty sector where this many points were expected is an edge */
    double min_coverage;        /* share of sectors verified for a verified seal */
    double noise_k;             /* the sector test's height tolerance is at least this x
                                   the ring's noise measured within its sectors (seal.h);
                                   0 off */
    double noise_tol_max_m;     /* ... up to this */
} grasp_seal_ring_params;

/* The quadric fitted under the cup, whose normal can become the axis. */
typedef struct {
    int   axis_from_plane;     /* axis = the seal disc's plane normal, not the mean normal */
    int   disc;                /* the quadric is fitted to the whole disc, not the ring only */
    double outer;               /* the axis from a wider disc of this x R_g (refined from
                                   the cup disc's), the spread from the cup disc in its frame */
    int   iters;               /* refits of the quadric in the frame of the last axis */
    double outlier_k;           /* a refit keeps points within this x the height tolerance */
    double refine_max_deg;      /* the wide disc may move the cup disc's axis this much */
    double tube_radius_max_m;   /* a tube: the wide disc curves across with at most this
                                   radius ... */
    double tube_ratio_max;      /* ... and along by at most this share of that; there the
                                   axis takes its tilt along the tube ... */
    double tube_half_len_m;     /* ... from a strip of +-this along it, the cup disc's
                                   width across (0: off) */
} grasp_seal_fit_params;

/* Seams: the ring must not cross a thin dark line in colour (needs
 * grasp_input.image; part of the seal check). */
typedef struct {
    int   check;
    double rel_margin;          /* a line pixel is darker than both sides by this share */
    double abs_margin;          /* and by this many grey levels */
    int   max_width_px;        /* sides looked for 1 .. this many pixels away */
    int   min_len_px;          /* shorter runs of line pixels are texture corners or noise */
    int   gap_px;              /* a run of line pixels bridges gaps this long (dashed lines) */
    double band_m;              /* the ring is tested over R_g +- this */
} grasp_seam_params;

typedef struct {
    int   check;
    double max_tilt_deg;        /* between the outward normal and robot +Z: side faces (90)
                                   yes, from below no */
} grasp_angle_params;

typedef struct {
    int   check;
    double ws_min_m[3];         /* workspace box, robot frame */
    double ws_max_m[3];
    double origin_m[3];         /* the shoulder */
    double min_m;
    double max_m;
} grasp_reach_params;

typedef struct {
    int   check;
    double clearance_m;
    double margin_m;
    double voxel_m;
    int   table_obstacle;      /* the supporting plane as a slab */
} grasp_collision_params;

/* [grasp]: one sub-struct per concern. A field is named as its INI key
 * without the sub-struct's prefix (seal_rms_max_m: seal.rms_max_m,
 * seal_ring_inner: ring.inner, seal_fit_disc: fit.disc, seal_prefer_m:
 * select.prefer_m, reach_origin_x_m: reach.origin_m[0],
 * workspace_min_x_m: reach.ws_min_m[0], collision_margin_m:
 * collision.margin_m); docs/parameters.md lists the keys. */
typedef struct {
    grasp_tool_params      tool;
    grasp_score_params     score;
    grasp_select_params    select;
    grasp_pose_params      pose;
    grasp_seal_params      seal;
    grasp_seal_ring_params ring;
    grasp_seal_fit_params  fit;
    grasp_seam_params      seam;
    grasp_angle_params     angle;
    grasp_reach_params     reach;
    grasp_collision_params collision;
} grasp_suction_params;

typedef struct {
    grasp_cloud_params   cloud;
    grasp_normal_params  normals;
    grasp_suction_params suction;
} grasp_params;

static inline void grasp_params_default(grasp_params *p)
{
    memset(p, 0, sizeof *p);
    grasp_cloud_params *c = &p->cloud;
    c->filter = GRASP_FILTER_OBJECT;
    c->two_cloud_sigma_k = 0.5;
    c->plane_dist_m = 0.008;
    c->plane_iters = 200;
    c->plane_up_max_deg = 25.0;
    c->plane_min_frac = 0.15;
    c->connect_m = 0.01;
    c->grow_sigma_k = 0.0;
    c->min_points = 30;
    c->sor_k = 10;
    c->sor_n_sigma = 3.0;
    c->uniform_dmin_m = 0.002;
    c->index_cell_m = 0.01;

    p->normals.k = 16;
    p->normals.smooth = 1;

    p->suction = (grasp_suction_params){
        .tool = { .cup_radius_m = 0.01, .cup_length_m = 0.04,
                  .tool_radius_m = 0.03, .tool_length_m = 0.15 },
        .score = { .nbhd_factor = 1.5, .border_sigma_k = 0.5, .min_score = 0.9 },
        .select = { .k_best = 0, .centre = GRASP_CENTRE_BBOX, .tilt_cost_m_per_rad = 0.0,
                    .centre_horizontal = 1, .max_candidates = 20000,
                    .prefer_m = 0.005, .prefer_max = 32, .prefer_gain_m = 0.0003,
                    .tube_window_m = 0.02, .tube_along_m = 0.004, .tube_gain_m = 0.00005,
                    .level_noise_ratio = 2.5, .level_band_m = 0.005 },
        .pose = { .approach_m = 0.05, .search_past_m = 0.02, .standoff_m = 0.015 },
        .seal = { .check = 1, .required = 0, .rms_max_m = 0.001, .height_tol_m = 0.003,
                  .noise_per_m2 = 0.0004, .spread_max_m = 0.0035, .press_m = 0.001,
                  .axis_agree_deg = 6.0, .rms_quadric = 1 },
        .ring = { .inner = 0.7, .outer = 1.3, .sectors = 8, .sector_on_frac = 0.8,
                  .min_expected = 3.0, .min_coverage = 0.75,
                  .noise_k = 2.5, .noise_tol_max_m = 0.0045 },
        .fit = { .axis_from_plane = 1, .disc = 1, .outer = 2.0, .iters = 2, .outlier_k = 1.0,
                 .refine_max_deg = 5.0, .tube_radius_max_m = 0.025, .tube_ratio_max = 0.12,
                 .tube_half_len_m = 0.035 },
        .seam = { .check = 1, .rel_margin = 0.06, .abs_margin = 6.0, .max_width_px = 1,
                  .min_len_px = 3, .gap_px = 1, .band_m = 0.003 },
        .angle = { .check = 1, .max_tilt_deg = 95.0 },
        /* rapid/PncConfig.sys's pnc_ws_min / pnc_ws_max: a pose outside is
         * NACKed by the robot, so it is not worth sending. */
        .reach = { .check = 1, .ws_min_m = { 0.25, -0.50, -0.05 }, .ws_max_m = { 0.95, 0.50, 0.70 },
                   .origin_m = { 0.0, 0.0, 0.3 }, .min_m = 0.15, .max_m = 1.60 },
        .collision = { .check = 1, .clearance_m = 0.008, .margin_m = 0.002, .voxel_m = 0.01,
                       .table_obstacle = 1 },
    };
}

static inline void grasp_params_thesis(grasp_params *p)
{
    grasp_params_default(p);
    p->cloud.filter = GRASP_FILTER_THESIS;
    p->suction.select.k_best = 25;
    p->suction.select.tilt_cost_m_per_rad = 0.0;
    p->suction.select.centre = GRASP_CENTRE_CENTROID;   /* the thesis's "programming oversight" */
    p->suction.select.centre_horizontal = 0;            /* 3-D distance to the centre */
    p->suction.select.level_noise_ratio = 0.0;          /* no level top */
    p->suction.fit.axis_from_plane = 0;                 /* mean normal within R_g */
    p->suction.score.min_score = 0.0;
    p->suction.seal.check = 0;
    p->suction.seam.check = 0;
    p->suction.angle.check = 0;
    p->suction.reach.check = 0;
    p->suction.collision.check = 0;
}

#endif
