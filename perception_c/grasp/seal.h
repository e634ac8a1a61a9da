/* seal.h — will the cup seal here? A check on the cloud (SPEC.md, future
 * work: "check the seal before choosing").
 *
 * The cup's lip is a ring of radius R_g around the contact point in the
 * plane normal to the axis. The ring's points (an annulus [inner, outer]
 * R_g) are fitted with a plane (how the cup seats); the cup seals when
 * their residual is within a tolerance and the lip lies on that plane all
 * the way round: the ring is cut into sectors, each of which must hold
 * mostly points within the height tolerance of the plane. Over a groove a
 * sector's points are off the plane; over an edge or a hole sectors are
 * empty where the local density says points should be. A groove finer
 * than the depth resolution shows only in colour: with a seam map
 * (seam.h) the ring, projected into the image, must not cross a line.
 *
 * A plane cannot tell a ring that follows a cylinder (or a saddle) from one
 * that seats: the ring is also fitted with a quadric h = a x^2 + b xy +
 * c y^2 + d x + e y + f in the plane's frame, and the spread of h round the
 * lip circle (radius R_g, what the world's seal test measures along the
 * axis) must stay within spread_max_m; so must the largest gap under the
 * lip once the cup is pressed on: the cup first touches the highest point
 * of its face (on a dome its centre, with the whole lip still in the air),
 * then is pressed in by press_m.
 *
 * The axis is the quadric's normal at p. One cup-sized disc holds 30-50
 * points of a Kinect cloud at 1.2 m, whose depth noise tilts its normal
 * by about 2 degrees, more than a thin tube's seal allows: the quadric is
 * fitted to the disc, refitted in the frame of the axis it gave on a
 * wider disc (fit_outer, outliers of the previous fit dropped) for the
 * axis, then once more on the cup's disc in that frame for the spread
 * and gap. The roughness test then measures the ring about the quadric
 * (rms_of_quadric): about a plane, a tube's sag looks rough.
 *
 * The height tolerance and the roughness allowed come from the range
 * model (the caller's); with noise_k they widen to the ring's own noise,
 * measured inside the sectors (a dark or shiny top's sensor noise is up
 * to 6 x the model's, and a step shifts whole sectors, not the scatter
 * within one).
 *
 * Where the cloud is too sparse to see the ring (a far object, a coarse
 * sensor), or, with the spread test on, holds too few ring points (12)
 * to fit the quadric, the answer is SEAL_UNKNOWN rather than a guess
 * either way; the caller decides (grasp.c takes such a spot only when no
 * verified one exists).
 */
#ifndef PNC_SEAL_H
#define PNC_SEAL_H

#include <stdint.h>

#include "perception_c/grasp/seam.h"
#include "perception_c/grasp/voxel_index.h"

#define SEAL_SECTORS_MAX 64
#define SEAL_POINTS_MAX 4096

typedef struct {
    float radius_m;         /* R_g */
    float rms_max_m;        /* plane residual allowed over the ring */
    float height_tol_m;     /* a ring point this close to the plane lies on it */
    float ring_inner;       /* the ring spans [inner, outer] R_g */
    float ring_outer;
    int   sectors;
    float sector_on_frac;   /* a sector with points needs this share on the plane */
    float min_expected;     /* an empty sector is an edge when this many points were expected */
    float min_coverage;     /* share of verified sectors for SEAL_OK */
    float spread_max_m;     /* the lip's height spread the cup absorbs: the ring
                               heights of a quadric fitted to the ring, at exactly
                               R_g along the axis (curvature, not just tilt: a
                               plane fit's rms hides a cylinder's 3 mm sag in
                               1 mm); also the largest gap under the pressed lip;
                               0: no curvature test */
    float press_m;          /* how far the cup is pressed on past its first touch */
    /* The axis and the spread from fits of the quadric (zero: the ring
     * only, one fit, as before these existed): */
    int   fit_disc;         /* 1: the points inside the ring join the quadric fits */
    float fit_outer;        /* with fit_disc, above ring_outer: the axis is refined
                               on the wider disc of this x R_g (more points: the
                               axis of one cup-sized disc carries ~2 deg of depth
                               noise), the spread then measured on the cup's own
                               disc in that axis's frame */
    int   fit_iters;        /* refits in the frame of the axis the previous fit
                               gave (the wide disc's from the second fit on) */
    float fit_outlier_k;    /* a refit keeps the points within this x height_tol_m
                               of the previous fit's surface; 0: all */
    float refine_max_deg;   /* the wide disc's axis is taken only within this of
                               the cup disc's axis (else the cup disc's) */
    float agree_max_deg;    /* an axis farther than this from the given one (the
                               mean normal): the data there is no surface the
                               fit can be trusted on (flying pixels at a rim):
                               SEAL_UNKNOWN; 0: no test */
    int   rms_of_quadric;   /* 1: rms_m (the roughness test) is the ring's residual
                               about the quadric when one is fitted, 0: about the plane */
    /* A tube (zeros: off): where the wide disc's quadric curves convexly
     * across with a radius up to tube_radius_max_m and along by at most
     * tube_ratio_max of that, the axis's tilt along the tube comes from
     * a quadric fitted to the strip of +-tube_half_len_m along it and
     * +-fit_outer's cup disc (ring_outer R_g) across: a tube is smooth
     * along over centimetres, and the strip stays off its silhouettes. */
    float tube_radius_max_m;
    float tube_ratio_max;
    float tube_half_len_m;
    /* The ring's own noise (zeros: off, the range model's height_tol_m only): */
    float noise_k;          /* with 12+ ring points, the sector test's height
                               tolerance is at least this x the ring's noise:
                               1.4826 x the median deviation of each point from
                               its own sector's mean (a step or an edge moves
                               whole sectors, so it does not widen it); the
                               roughness allowed takes that noise in too; 0: off */
    float noise_tol_max_m;  /* the noise may widen the tolerance up to this */
} seal_params;

typedef enum { SEAL_OK = 0, SEAL_BAD = -1, SEAL_UNKNOWN = 1 } seal_verdict;

/* Why a verdict is not SEAL_OK (the first reason found). */
typedef enum {
    SEAL_WHY_NONE = 0,
    SEAL_WHY_SPARSE,        /* too few points to judge (SEAL_UNKNOWN) */
    SEAL_WHY_EDGE,          /* sectors empty or off the plane: an edge, a step, a groove in depth */
    SEAL_WHY_ROUGH,         /* the ring's plane residual */
    SEAL_WHY_CURVED,        /* the lip's height spread (curvature) */
    SEAL_WHY_GAP,           /* the gap under the pressed lip (a dome too small for the cup) */
    SEAL_WHY_SEAM,          /* the ring crosses a thin dark line in colour */
    SEAL_WHY_COUNT
} seal_why;

const char *seal_why_name(int why);

typedef struct {
    float rms_m;            /* ring residual about its plane, or the quadric's (rms_of_quadric) */
    float coverage;         /* verified sectors / sectors */
    int   bad_sectors;      /* with points off the plane, or empty where points were expected */
    int   why;              /* seal_why */
    float plane_normal[3];  /* of the ring, oriented like the given axis; with
                               spread_max_m > 0 the quadric's normal at p */
    int   n_ring;           /* points on the ring */
    float height_tol_m;     /* the sector test's tolerance used (noise_k) */
    float spread_m;         /* predicted lip height spread at R_g (quadric fit), NAN if not fitted */
    float gap_m;            /* predicted largest gap under the pressed lip, NAN if not fitted */
    int   tube;             /* 1: the axis took its tilt along a tube from the strip
                               (tube_half_len_m); then: */
    float tube_rise_m;      /* the strip's height at R_g along the tube over the
                               tangent plane (its curvature along: > 0 concave, the
                               lip's along-tube rise), NAN when no tube */
    float tube_dir[3];      /* the tube's direction (unit, robot frame) */
} seal_report;

/* The verdict for a cup at p with axis n (outward, unit). pts are the
 * points vi indexes; density_per_m2 the local point density (points per
 * square metre of surface) that predicts how many points a sector should
 * hold. seam (may be NULL: no colour test) holds the frame's line pixels
 * and the camera. scratch holds SEAL_POINTS_MAX ints. */
seal_verdict seal_check(const seal_params *sp, const voxel_index *vi, const float (*pts)[3],
                        const seam_view *seam, const float p[3], const float n[3],
                        float density_per_m2, int *scratch, seal_report *rep);

#endif
