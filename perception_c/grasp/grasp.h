/* grasp.h — the second half of pnc-perceive: from the target's clouds to
 * the suction grasp and the pose sent to the robot (SPEC.md steps 4-9).
 *
 *   P_raw, P_extended (camera frame, m)
 *     -> two-cloud filter (thesis Figure 33, the connected variant, or that
 *        seeded with and bounded to the target's object, target.h)
 *     -> statistical outlier removal (E4) -> uniformity filter
 *     -> robot frame (T_robot<-camera, refused unless proper: E1)
 *     -> normals (K-NN covariance, toward the camera, smoothed: E9)
 *     -> suction scores T2 (E6, E8), candidates near the centre (E5)
 *     -> checks: forbidden spots, approach angle, seal (lip ring on the
 *        cloud: plane, sectors, the spread and gap a quadric predicts
 *        under the lip, whose normal becomes the axis; with the colour
 *        image, no seam: the ring must not cross a thin dark line, seam.h,
 *        found once per frame over the target's pixels), reach,
 *        collision (libccd); a candidate that fails is dropped and the
 *        next is taken. Spots whose seal the cloud is too sparse to judge
 *        come after the verified ones, and (seal_required = 0) the best
 *        failing spot after those, reported in result.seal. On a cloud
 *        far noisier than the range model (a black object) with the
 *        frame's support plane, its level top along the plane's normal is
 *        tried before all of them (select.level_*)
 *     -> pose (E2, E3, E10) and the approach point.
 *
 * The parameters are grouped in grasp_params, whose defaults
 * grasp_params_default() sets and docs/parameters.md documents;
 * grasp_params_thesis() is the thesis as written (errata applied where
 * the original would crash or do the opposite of its text), for
 * `--baseline thesis`.
 *
 * Ownership: grasp_ctx_create() sizes every buffer for clouds of up to
 * max_points (about 450 bytes a point: size it for the largest P_extended
 * expected, not the whole image, where memory counts); grasp_run()
 * allocates nothing (tests/grasp/test_grasp_noalloc.c). The result points into the
 * context (the final cloud, its normals), valid until the next run.
 */
#ifndef PNC_GRASP_H
#define PNC_GRASP_H

#include "perception_c/grasp/grasp_params.h"
#include "perception_c/common/rigid3.h"
#include "perception_c/common/status.h"
#include "perception_c/grasp/seal.h"

#include <stddef.h>
#include <stdint.h>

/* grasp_params_default(), grasp_params_thesis(): grasp_params.h.
 * PNC_OK, or PNC_E_CONFIG with a one-line reason naming the [section] key. */
int grasp_params_check(const grasp_params *p, char *err, size_t err_len);

/* A spot the retry protocol forbids: a ball, robot frame, metres. */
typedef struct {
    float c_m[3];
    float r_m;
} grasp_forbid;

/* The registered colour image the clouds came from, for the seam test:
 * the pinhole that back-projected the depth pixels, and the colour as
 * loaded (before the median filter, which erases a one-pixel line). */
typedef struct {
    const uint8_t *rgb;        /* width x height x 3, R G B, row-major */
    int    width, height;
    double fx, fy, cx, cy;
} grasp_image;

typedef struct {
    const float (*raw)[3];     /* P_raw, camera frame, m */
    int n_raw;
    const float (*ext)[3];     /* P_extended, camera frame, m */
    int n_ext;
    const uint8_t *ext_object; /* optional: per ext point, 1 on the object (target.h) */
    const float (*obstacles)[3];   /* optional extra obstacle points, camera frame */
    int n_obstacles;
    const grasp_forbid *forbid;
    int n_forbid;
    int ignore_reach;          /* skip the workspace, reach and approach-angle checks */
    const grasp_image *image;  /* optional: the colour, for the seam test (NULL: none) */
    const float *support_cam;  /* optional: the support plane under the object, camera frame
                                  (n . x + d = 0, unit n toward the camera, target.h);
                                  NULL: the filter fits it to P_extended */
} grasp_input;

typedef enum {
    GRASP_REJ_FORBIDDEN = 0,
    GRASP_REJ_ANGLE,
    GRASP_REJ_REACH,
    GRASP_REJ_SEAL,
    GRASP_REJ_COLLISION,
    GRASP_REJ_COUNT
} grasp_reject;

const char *grasp_reject_name(int r);

/* The token `pnc-perceive grasp` prints for grasp_run's status: ok,
 * bad_configuration, bad_input, empty_cloud, no_grasp. */
const char *grasp_status_name(int status);

typedef enum {
    GRASP_STAGE_FILTER = 0,    /* two-cloud */
    GRASP_STAGE_SOR,
    GRASP_STAGE_UNIFORM,
    GRASP_STAGE_TRANSFORM,
    GRASP_STAGE_NORMALS,
    GRASP_STAGE_SCORE,
    GRASP_STAGE_SEAM,          /* the line pixels of the target, in colour */
    GRASP_STAGE_SELECT,        /* candidates, checks, pose */
    GRASP_STAGE_COUNT
} grasp_stage;

const char *grasp_stage_name(int s);

typedef enum {
    GRASP_SEAL_UNCHECKED = 0,  /* seal_check off */
    GRASP_SEAL_VERIFIED,       /* the ring lies on the surface */
    GRASP_SEAL_UNVERIFIED,     /* the cloud is too sparse there to tell */
    GRASP_SEAL_FAILED          /* no spot passed; the best failing one (seal_required = 0) */
} grasp_seal_state;

const char *grasp_seal_name(int s);

#define GRASP_MAX_RECORDED 64

typedef struct {
    float p_m[3];
    float n[3];
    float score;
    int   reason;              /* grasp_reject */
    float value;               /* what failed: angle deg, distance m, rms m, ... */
} grasp_rejected;

typedef struct {
    int   status;              /* pnc_status, as grasp_run returned */
    char  err[200];

    float contact_m[3];        /* robot frame */
    float approach_m[3];
    float normal[3];           /* outward, unit */
    double quat[4];            /* tool orientation, q1 scalar, q1 >= 0 */
    float score;               /* T2 of the chosen point */
    float centre_m[3];         /* the centre estimate used */
    float centre_dist_m;
    float seal_rms_m;
    float seal_coverage;
    int   seal;                /* grasp_seal_state of the chosen spot */
    float seal_spread_m;       /* its predicted lip spread and gap (NAN: not fitted) */
    float seal_gap_m;
    float seal_tube_rise_m;    /* on a tube, its rise along it at R_g (seal.h), NAN: no tube */
    float seal_tube_dir[3];
    int   n_seal_why[SEAL_WHY_COUNT];  /* seal rejections by reason (pass 0) */
    float cloud_noise_ratio;   /* the cloud's scatter about its local planes over the
                                  range model's (grasp.c cloud_noise_ratio), 0: unknown */

    int   n_tried;             /* candidates looked at, the chosen one included */
    int   n_rejected[GRASP_REJ_COUNT];
    int   n_recorded;
    grasp_rejected rejected[GRASP_MAX_RECORDED];

    int   n_raw, n_ext, n_filtered, n_sor, n_cloud;
    int   have_plane;
    float plane_robot[4];      /* supporting plane, robot frame, normal up */

    const float (*cloud)[3];   /* final cloud, robot frame (context-owned) */
    const float (*normals)[3];
    const float *scores;
    const int   *cloud_src;    /* index into P_extended of each final point */
    int   chosen;              /* index into cloud */

    /* The seam map (context-owned): SEAM_* bits of the pixel box
     * seam_box (x0 y0 x1 y1 inclusive); NULL when there was none. */
    const uint8_t *seam_mask;
    int   seam_box[4];
    int   n_seam_px;           /* line pixels on the target */

    double stage_ms[GRASP_STAGE_COUNT];
} grasp_result;

typedef struct grasp_ctx grasp_ctx;

/* NULL on allocation failure or max_points < 1. */
grasp_ctx *grasp_ctx_create(int max_points);
void grasp_ctx_destroy(grasp_ctx *g);

/* Runs the whole path. Returns res->status, a pnc_status: PNC_OK,
 * PNC_E_CONFIG (parameters that grasp_params_check refuses, an improper
 * T_robot<-camera), PNC_E_INTERNAL (input the context cannot take: no
 * points, more than max_points, a point not finite), PNC_E_EMPTY_CLOUD
 * (nothing left after the filters) or PNC_E_NO_GRASP (every candidate
 * rejected); on an error res->err holds one line. */
int grasp_run(grasp_ctx *g, const grasp_params *p, const rigid3 *T, const grasp_input *in,
              grasp_result *res);

#endif
