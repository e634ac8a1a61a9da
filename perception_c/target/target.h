/* target.h — what the person points at (thesis 3.1.1 Figure 18, 3.2.2.3
 * Figure 30, erratum E7).
 *
 * The ray starts at HandTipLeft and runs along WristLeft - ElbowLeft (the
 * thesis), or along HandTipLeft - Head (eye–finger). Candidates are the
 * frame's valid depth pixels within ray_radius_m of the ray, in front of
 * the fingertip (lambda > min_lambda_m), outside the body (spheres at the
 * hands, capsules of body_radius_m around every bone), not in segment 0,
 * not on a pixel of a support plane (support.h: the table or floor found
 * by RANSAC) and not in a support segment (more than support_fraction of
 * the valid pixels: the older rule, the fallback when no plane is found).
 * The hit is the candidate
 * nearest the fingertip (select = nearest, the thesis) or, with select =
 * angle, the nearest within select_cone_deg of the ray, else the one of
 * smallest angle to it; its segment is the target, unless the segment lies
 * mostly in the body's capsules away from the hands (body_segment_frac: a
 * finger the body model missed, joined with its arm), when the next
 * candidate is taken. With miss_cone_deg, a cylinder holding only
 * background gives way to the non-support point of smallest angle to the
 * ray. The third ray kind, arm, is the least-squares line through the five
 * joints of the left arm; the fourth, arm_depth, the axis of that arm's own
 * depth points (arm_depth.h), starting at their hand end, with the arm
 * line as its fallback. A clicked pixel
 * replaces the ray by the camera ray through that pixel (the hit is the
 * pixel itself).
 *
 * P_raw: every valid pixel of the segment, back-projected; P_extended:
 * every valid pixel of the segment's pixel bounding box (SPEC.md step 3).
 * Points are camera frame, metres, each with its pixel.
 *
 * The object (object_step_frac > 0): FH cuts a printed or shiny object
 * into colour pieces, and the segment is then one piece. The object is
 * the segment grown over the pixel grid through 8-neighbours (a gap of
 * one missing pixel bridged) whose depths differ by at most
 * object_step_frac of the depth per pixel of separation — a Euclidean
 * clustering whose radius grows with depth as the sensor's spacing does —
 * never onto a support pixel, never farther than object_max_m from the
 * hit; where the step crosses from one FH segment into another it must
 * also not fold inward by more than object_crease_deg (two objects that
 * touch meet in a concave crease; a print on one face does not). A growth
 * that reaches object_max_m has leaked into what the object stands in or
 * on; it is retried within half the radius, and after the third the
 * object is the segment and the FH segments reached from it (the same
 * steps) that lie wholly within object_piece_scale x the segment's own
 * reach from the hit (its pieces: a rim, a shaded side, a wrap), or, when
 * that growth leaks too, the segment alone. The segment also stays the object when the
 * growth adds less than object_min_grow x its pixels (it was whole: the
 * rest is the rim at the table). P_extended is then the valid pixels of
 * the object's and the segment's bounding box, and object marks which of
 * them are the object, which lie in the segment's box (where the grasp's
 * connected filter may still grow, as without an object; not after a
 * leak), and which the growth added.
 *
 * The object at the fingertip (ray = arm_depth): the ray's origin is the
 * measured end of the arm's points, so a point more than tip_free_past_m
 * past it is not in the pointing arm's capsules and hand spheres (only the
 * rest of the body excludes it), when that end lies at most
 * tip_short_max_m short of the HandTipLeft joint. A segment other than the
 * arm's that holds the last tip_trim_max_m (at most) of the arm's points
 * along the axis is an object no wider than the finger that the arm's fit
 * ran into: the origin moves back to its start (tip_trim_m).
 *
 * A ray or clicked pixel that meets a hole (no depth, or a speck of
 * segment 0) takes the object point nearest to it in angle within
 * miss_cone_deg; snapped and snap_deg say so.
 *
 * A target finder owns the point buffers (sized once per resolution);
 * results point into them and stay valid until its next call.
 */
#ifndef PNC_TARGET_H
#define PNC_TARGET_H

#include <stddef.h>
#include <stdint.h>

#include "perception_c/input/frame.h"

enum target_ray_kind {
    TARGET_RAY_ELBOW_WRIST = 0,  /* thesis: HandTipLeft + l (WristLeft - ElbowLeft) */
    TARGET_RAY_EYE_FINGER  = 1,  /* Head to HandTipLeft */
    TARGET_RAY_ARM_FIT     = 2,  /* least-squares line through the left arm's
                                    joints, shoulder to hand tip (target.c) */
    TARGET_RAY_ARM_DEPTH   = 3   /* the axis of the left arm's own depth points,
                                    found near its joints (arm_depth.h); the
                                    arm_fit ray when too few are seen */
};

enum target_select {
    TARGET_SELECT_NEAREST = 0,   /* thesis: the candidate nearest the fingertip */
    TARGET_SELECT_ANGLE   = 1    /* the candidate nearest the fingertip within
                                    select_cone_deg of the ray, else the one of
                                    smallest angle to it */
};

/* [target] arm_*: the fit of the pointing arm's depth points (arm_depth.h);
 * a field is its key without arm_. */
typedef struct {
    double gather_radius_m;     /* arm points lie within this of the joint chain
                                   ShoulderLeft..HandTipLeft (0.12) */
    double torso_radius_m;      /* and farther than this from the spine, neck and
                                   head bones (0.16) */
    double tube_radius_m;       /* refits keep the points within this of the
                                   fitted axis (0.06) */
    double gap_m;               /* a stretch this long without points along the
                                   axis ends the arm (0.03) */
    double taper_ratio;         /* from the wrist on, a cross-section wider than this
                                   x the narrowest before it ends the arm; 0 = off (1.5) */
    int    iterations;          /* refits of the axis (4) */
    int    min_points;          /* fewer arm points: the arm_fit ray (150) */
    double min_length_m;        /* arm points spanning less: the arm_fit ray (0.15) */
    double max_dev_deg;         /* an axis farther than this from the joints'
                                   line: the arm_fit ray (20) */
    int    section_fit;         /* 1: refit the axis through the centres of circles
                                   fitted to the arm's cross-sections (1) */
} target_arm_params;

/* [target] thesis 3.1.1, 3.2.2.3, erratum E7 */
typedef struct {
    int    ray;               /* enum target_ray_kind (arm_depth) */
    double ray_radius_m;      /* candidate points within this of the ray (0.05) */
    int    select;            /* enum target_select: which candidate is the hit (angle) */
    double select_cone_deg;   /* select = angle: the cone of the first surface (3) */
    double min_lambda_m;      /* candidates this far in front of the fingertip (0) */
    double body_radius_m;     /* capsules around the bones of the body (0.09) */
    double hand_radius_m;     /* spheres around hands, tips, thumbs (0.07) */
    int    min_tracking;      /* joint tracking state accepted: 1 inferred, 2 tracked (1) */
    double support_fraction;  /* a segment with more than this fraction of the
                                 frame's valid pixels is the table/floor (0.2) */
    int    skeleton_frame;    /* which frame of skeleton.skeleton (0) */
    double body_segment_frac; /* a hit segment with more than this share of its
                                 pixels in the body's capsules away from the
                                 hands is the person: rejected, the next
                                 candidate taken (0.5); first it is cut down to
                                 its pixels off the body connected to the hit */
    int    body_split_min_px; /* that part is the target when it has at least this
                                 many pixels; 0 = never cut, reject (30) */
    double tip_free_past_m;   /* ray = arm_depth: a point more than this past the measured
                                 end of the pointing arm (the ray's origin) is not in that
                                 arm's capsules and hand spheres; < 0 = off (0) */
    double tip_short_max_m;   /* only when that end lies at most this short of the
                                 HandTipLeft joint along the ray (0.03) */
    double tip_trim_max_m;    /* ray = arm_depth: a segment other than the arm's holding
                                 at most this much of the arm's end along the axis is an
                                 object at the fingertip, cut off; 0 = off (0.06) */
    double miss_cone_deg;     /* when the ray's cylinder holds only background,
                                 the non-support point of smallest angle to the
                                 ray within this cone is the hit; 0 = off (8) */
    double object_step_frac;  /* the object's growth: neighbours whose depths differ by at
                                 most this share of the depth per pixel apart; 0 = off,
                                 P_extended the segment's box only (0.005) */
    double object_max_m;      /* the object lies within this of the hit (0.3) */
    double object_crease_deg; /* across an FH boundary, a fold inward sharper than this
                                 parts two objects (20) */
    double object_min_grow;   /* the grown object replaces the segment only when it has
                                 at least this many times its pixels: the segment was a
                                 fragment (1.5) */
    double object_piece_scale; /* when every growth leaked, the object is the segment and the
                                 FH segments reached from it that lie wholly within this x
                                 the segment's farthest pixel from the hit (its pieces);
                                 0 = off, the segment alone (1.6) */
    target_arm_params arm;    /* ray = arm_depth: the arm_* keys (arm_depth.h) */
} target_params;

typedef struct {
    float xyz[3];   /* camera frame, metres */
    int   u, v;     /* pixel */
} target_point;

#define TARGET_FROM_PIXEL (-1)

typedef struct {
    int    segment;            /* label of the target segment (>= 1) */
    int    ray_kind;           /* enum target_ray_kind, or TARGET_FROM_PIXEL: the
                                  ray used, after any fallback */
    char   ray_note[160];      /* why the asked-for ray was not used (a joint not
                                  tracked, too few arm points), or empty */
    int    arm_points;         /* ray arm_depth: depth points of the arm's fit */
    double ray_origin_cam[3];  /* fingertip (or camera centre), metres */
    double ray_dir_cam[3];     /* unit */
    int    hit_u, hit_v;       /* the hit pixel */
    double hit_cam[3];         /* the hit point, camera frame, metres */
    double hit_robot[3];       /* the same in the robot frame (frame's calibration) */
    double lambda_m;           /* distance from the ray origin along the ray */
    int    bbox[4];            /* segment bounding box x0 y0 x1 y1, inclusive */
    int    object_bbox[4];     /* P_extended's box: the segment's and the object's */
    const target_point *p_raw;      size_t n_raw;
    const target_point *p_extended; size_t n_extended;
    const uint8_t *object;     /* per P_extended point: bit 0 on the object, bit 1 inside the
                                  segment's box, bit 2 on the object but not the segment
                                  (added by the growth) (NULL: not grown) */
    size_t n_object;           /* points with bit 0 */
    int    object_tries;       /* growths leaked (reached object_max_m) before the one kept,
                                  each within half the last radius; 3: all leaked, the
                                  object is the segment's pieces (object_piece_scale); -1:
                                  those leaked too, the object is the segment */
    int    snapped;            /* the ray or pixel met a hole: the hit is the nearest
                                  object pixel within miss_cone_deg of it */
    double snap_deg;           /* the angle from the asked-for ray to the hit */
    double tip_trim_m;         /* > 0: an object at the fingertip continued the arm's points;
                                  the ray's origin moved back this far, to its start */
    long   split_px;           /* > 0: the hit segment was joined to the person; the
                                  target is its part off the body, this many pixels */
    int    has_support;        /* support_cam holds the support plane under the hit */
    float  support_cam[4];     /* n . x + d = 0, camera frame, unit n toward the camera:
                                  the whole frame's plane (support.h) the object stands
                                  on, set by pipeline_target under a calibration file */
} target_result;

typedef struct target_finder target_finder;

target_finder *target_create(int width, int height);
void           target_destroy(target_finder *t);

/* From the frame's skeleton (f->skel). labels: the segmentation of f;
 * support: 1 on the pixels of the table/floor planes (support.h), or NULL.
 * Returns 0, or PNC_E_NO_BODY, PNC_E_NO_ARM, PNC_E_NO_HIT, PNC_E_BACKGROUND
 * (ray hits only segment 0 or the table) with the reason in err. On
 * PNC_E_BACKGROUND the ray, hit_u/hit_v, hit_cam, hit_robot and lambda_m
 * are still set (the nearest background point: where to place), with
 * segment 0 and no points. */
int target_from_skeleton(target_finder *t, const frame *f, const int32_t *labels,
                         const uint8_t *support, const target_params *p, target_result *r,
                         char *err, size_t err_len);

/* From a clicked pixel (u, v). PNC_E_USAGE if outside the image,
 * PNC_E_NO_HIT if the pixel has no depth, PNC_E_BACKGROUND if it lies in
 * segment 0, on a support pixel or in a support segment. */
int target_from_pixel(target_finder *t, const frame *f, const int32_t *labels,
                      const uint8_t *support, int u, int v, const target_params *p,
                      target_result *r, char *err, size_t err_len);

/* Whether camera-frame point p lies inside the body model of b (E7). */
int target_inside_body(const skel_body *b, const target_params *p, const double p_cam[3]);

#endif
